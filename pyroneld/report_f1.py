"""CULane F1 in a dataset run's outputs: its printed table, its CSV columns, its JSON entries.

:mod:`pyroneld.report` writes the run's outputs; when the run asked for ``culane-f1``
(:data:`pyroneld.evaluate.METRIC_CULANE_F1`) it adds these: one row per method with F1,
precision and recall (three decimals, as CULane papers give F1 in percent to one or two
decimals) and the TP / FP / FN counts behind them, and the metric's settings (lane width,
IoU threshold, image size) in the JSON.
"""

from __future__ import annotations

from typing import Any

from pyroneld.culane_f1 import CulaneF1
from pyroneld.evaluate import DatasetResult

__all__ = ["F1_COLUMNS", "f1_columns", "f1_json", "f1_settings", "format_f1_table"]

#: CSV columns (and JSON keys) of the metric, in order.
F1_COLUMNS: tuple[str, ...] = (
    "culane_f1",
    "culane_precision",
    "culane_recall",
    "culane_tp",
    "culane_fp",
    "culane_fn",
)
_DECIMALS = 3


def f1_columns(score: CulaneF1) -> dict[str, Any]:
    """One method's CSV columns (:data:`F1_COLUMNS`)."""
    return {
        "culane_f1": score.f1,
        "culane_precision": score.precision,
        "culane_recall": score.recall,
        "culane_tp": score.tp,
        "culane_fp": score.fp,
        "culane_fn": score.fn,
    }


def f1_json(score: CulaneF1) -> dict[str, Any]:
    """One method's JSON entry: counts, precision, recall, F1 and frames scored."""
    return {
        "tp": score.tp,
        "fp": score.fp,
        "fn": score.fn,
        "precision": score.precision,
        "recall": score.recall,
        "f1": score.f1,
        "frames_scored": score.num_frames,
        "frames_no_truth": score.num_skipped,
    }


def f1_settings(result: DatasetResult) -> dict[str, Any]:
    """The metric's settings (the same for every method)."""
    first = next(iter(result.f1.values()), None) or CulaneF1()
    return {
        "width": first.width,
        "iou_threshold": first.iou_threshold,
        "image_size": list(first.image_size),
    }


def format_f1_table(result: DatasetResult) -> str:
    """The printed CULane F1 table, one row per method."""
    settings = f1_settings(result)
    width, height = settings["image_size"]
    labels = [spec.label for spec in result.methods]
    name_width = max([len("method"), *(len(label) for label in labels)])
    heads = ("F1", "prec", "recall", "TP", "FP", "FN")
    lines = [
        f"CULane F1 (all lanes, {settings['width']} px wide at {width}x{height}, "
        f"TP at IoU > {settings['iou_threshold']})",
        "  ".join([f"{'method':<{name_width}}", *(f"{h:>8}" for h in heads)]),
    ]
    for label in labels:
        score = result.f1[label]
        ratios = (score.f1, score.precision, score.recall)
        counts = (score.tp, score.fp, score.fn)
        lines.append(
            "  ".join(
                [
                    f"{label:<{name_width}}",
                    *(f"{value:>8.{_DECIMALS}f}" for value in ratios),
                    *(f"{value:>8}" for value in counts),
                ]
            )
        )
    return "\n".join(lines)
