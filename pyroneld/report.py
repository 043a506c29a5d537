"""The outputs of a dataset run: printed table, CSV, JSON and the accuracy plots.

One row per method (``--methods``, then each ``--ablate`` value): accuracy and precision
at the papers' IoU thresholds 0.3 / 0.4 / 0.5 (spec section 4), the lane counts behind
them, and the frame counts (scored, without ground truth, skipped for a bad file).
The JSON holds the same plus the accuracy and precision curves (0.3 to 0.5 in steps of
0.01) and every bad-file message; the PNGs plot the curves (:mod:`pyroneld.plots`).
A run with ``--metric`` holding ``culane-f1`` adds CULane's F1 table, columns and entries
(:mod:`pyroneld.report_f1`); one without ``active`` leaves the active-lane ones out.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from pyroneld import atomic, report_f1
from pyroneld.evaluate import METRIC_ACTIVE, METRIC_CULANE_F1, DatasetResult
from pyroneld.metrics import CURVE_THRESHOLDS, REPORT_THRESHOLDS
from pyroneld.plots import plot_accuracy

__all__ = [
    "CSV_NAME",
    "JSON_NAME",
    "PLOT_NAME",
    "TABLE_DECIMALS",
    "format_table",
    "method_rows",
    "result_json",
    "write_outputs",
]

CSV_NAME = "results.csv"
JSON_NAME = "results.json"
PLOT_NAME = "accuracy.png"
#: The papers' tables give accuracy to three decimals (roneldv2.tex, Tables 2-6).
TABLE_DECIMALS = 3
_FORMAT = "pyroneld.eval/1"


def _key(kind: str, threshold: float) -> str:
    return f"{kind}@{threshold:.1f}"


def _number(value: float) -> float | None:
    """NaN (no lanes to divide by) as None, so the JSON stays standard."""
    return None if math.isnan(value) else value


def method_rows(result: DatasetResult) -> list[dict[str, Any]]:
    """One flat dict per method: label, preset, knobs, accuracy/precision at 0.3/0.4/0.5,
    truth and predicted lanes, frames scored / without ground truth / with a bad file."""
    rows: list[dict[str, Any]] = []
    active = METRIC_ACTIVE in result.metric_names
    for spec in result.methods:
        metric = result.metrics[spec.label]
        row: dict[str, Any] = {
            "method": spec.label,
            "preset": spec.preset or "",
            "knobs": " ".join(f"{name}={value}" for name, value in spec.knobs),
        }
        if active:
            for t in REPORT_THRESHOLDS:
                row[_key("accuracy", t)] = metric.accuracy(t)
            for t in REPORT_THRESHOLDS:
                row[_key("precision", t)] = metric.precision(t)
            row["truth_lanes"] = metric.num_truth
            row["predicted_lanes"] = metric.num_predicted
        if METRIC_CULANE_F1 in result.metric_names:
            row.update(report_f1.f1_columns(result.f1[spec.label]))
        row["frames_scored"] = metric.num_frames
        row["frames_no_truth"] = metric.num_skipped
        row["frames_bad_file"] = result.frames_bad
        rows.append(row)
    return rows


def _cell(value: float) -> str:
    return "-" if math.isnan(value) else f"{value:.{TABLE_DECIMALS}f}"


def format_table(result: DatasetResult) -> str:
    """The printed tables (each metric asked for) and a summary of the frames behind them."""
    tables = []
    if METRIC_ACTIVE in result.metric_names:
        tables.append(_active_table(result))
    if METRIC_CULANE_F1 in result.metric_names:
        tables.append(report_f1.format_f1_table(result))
    summary = (
        f"{len(result.clips)} clip(s), {result.frames_total} frames: "
        f"{result.frames_processed} processed, {result.frames_no_truth} without ground truth "
        f"(not scored), {result.frames_bad} skipped for a bad file"
    )
    return "\n\n".join(tables) + "\n" + summary


def _active_table(result: DatasetResult) -> str:
    """The active-lane table: accuracy and precision at 0.3 / 0.4 / 0.5, lane counts."""
    rows = method_rows(result)
    width = max([len("method"), *(len(row["method"]) for row in rows)])
    metric_keys = [_key(kind, t) for kind in ("accuracy", "precision") for t in REPORT_THRESHOLDS]
    heads = [key.replace("accuracy", "acc").replace("precision", "prec") for key in metric_keys]
    lines = [
        "  ".join([f"{'method':<{width}}", *(f"{h:>8}" for h in heads), "   truth", "    pred"])
    ]
    for row in rows:
        cells = [f"{_cell(row[key]):>8}" for key in metric_keys]
        lines.append(
            "  ".join(
                [
                    f"{row['method']:<{width}}",
                    *cells,
                    f"{row['truth_lanes']:>8}",
                    f"{row['predicted_lanes']:>8}",
                ]
            )
        )
    return "\n".join(lines)


def _write_csv(rows: Sequence[dict[str, Any]], path: Path) -> None:
    with atomic.atomic_path(path) as temp, temp.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]) if rows else ["method"])
        writer.writeheader()
        for row in rows:
            writer.writerow(
                {
                    key: ("" if isinstance(value, float) and math.isnan(value) else value)
                    for key, value in row.items()
                }
            )


def result_json(result: DatasetResult, command: Sequence[str] | None = None) -> dict[str, Any]:
    """Everything a run produced, JSON-friendly (NaN as null)."""
    methods = []
    active = METRIC_ACTIVE in result.metric_names
    for spec, row in zip(result.methods, method_rows(result), strict=True):
        metric = result.metrics[spec.label]
        entry: dict[str, Any] = spec.as_dict()
        if active:
            entry["accuracy"] = {f"{t:.1f}": _number(metric.accuracy(t)) for t in REPORT_THRESHOLDS}
            entry["precision"] = {
                f"{t:.1f}": _number(metric.precision(t)) for t in REPORT_THRESHOLDS
            }
            entry["accuracy_curve"] = [_number(v) for v in metric.accuracy_curve()]
            entry["precision_curve"] = [_number(v) for v in metric.precision_curve()]
            for key in ("truth_lanes", "predicted_lanes"):
                entry[key] = row[key]
        for key in ("frames_scored", "frames_no_truth"):
            entry[key] = row[key]
        if METRIC_CULANE_F1 in result.metric_names:
            entry["culane_f1"] = report_f1.f1_json(result.f1[spec.label])
        methods.append(entry)
    data = {
        "format": _FORMAT,
        "command": list(command) if command is not None else None,
        "data_dir": str(result.data_dir),
        "clips": [str(c.clip) for c in result.clips],
        "curve_thresholds": list(CURVE_THRESHOLDS),
        "frames": {
            "total": result.frames_total,
            "processed": result.frames_processed,
            "no_ground_truth": result.frames_no_truth,
            "bad_file": result.frames_bad,
        },
        "methods": methods,
        "issues": result.issues,
    }
    if METRIC_CULANE_F1 in result.metric_names:
        data["metrics"] = list(result.metric_names)
        data["culane_f1_settings"] = report_f1.f1_settings(result)
    return data


def _plot_groups(result: DatasetResult) -> dict[str, list[str]]:
    """Plot file name -> the labels it shows: the methods, then one plot per ablation."""
    groups: dict[str, list[str]] = {
        PLOT_NAME: [spec.label for spec in result.methods if spec.ablation is None]
    }
    for spec in result.methods:
        if spec.ablation is not None:
            groups.setdefault(f"accuracy_{spec.ablation}.png", []).append(spec.label)
    return {name: labels for name, labels in groups.items() if labels}


def write_outputs(
    result: DatasetResult, out_dir: str | Path, command: Sequence[str] | None = None
) -> list[Path]:
    """Write the CSV, the JSON and the accuracy plots into ``out_dir`` (created), each
    atomically (a failed write leaves the previous file whole).

    Returns
    -------
    list of pathlib.Path
        The files written: CSV, JSON, then the plots (``accuracy.png`` for the methods,
        ``accuracy_KNOB.png`` for each ablation).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = [out / CSV_NAME, out / JSON_NAME]
    _write_csv(method_rows(result), written[0])
    atomic.write_text(written[1], json.dumps(result_json(result, command), indent=1) + "\n")
    groups = _plot_groups(result) if METRIC_ACTIVE in result.metric_names else {}
    for name, labels in groups.items():
        curves = {label: result.metrics[label].accuracy_curve() for label in labels}
        title = "methods" if name == PLOT_NAME else name[len("accuracy_") : -len(".png")]
        written.append(plot_accuracy(curves, out / name, title=f"Accuracy vs IoU: {title}"))
    return written
