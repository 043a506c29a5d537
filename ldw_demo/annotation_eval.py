"""Judging a run on a real clip against the truth from its lane annotations.

Per segment with annotated frames (:func:`evaluate_annotations`):

- errors of the estimate against the truth (:mod:`ldw_demo.annotation_truth`): median, p95 and
  max of the absolute error of the lateral offset, lane width, DLC of each side and the rate of
  departure, over the annotated frames in which the LDW sent that value as valid (the side's
  quality above 0; offset and lane width with either side); the true rate of departure is the
  true DLC differentiated over the neighbouring annotated frames;
- each warning judged against the truth at its onset: ``supported`` (the truth departs towards
  that line and the true DLC lies in the ISO 17361 warning zone for the true rate, or on the
  line), ``refuted`` (the truth moves away from the line, or the true DLC is well before the
  earliest warning line), or ``not judgeable`` (no annotated marking then, or the truth too
  close to a bound to tell), each with the reason;
- the frames with no annotated marking (an empty ``.lines.txt``: intersections, crosswalks):
  the LDW's state in each, whether it warned and whether it sent valid lane values.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ldw_demo.records import FrameRecord, WarningRecord
from ldw_demo.rules import LATEST_WARNING_LINE_M, LINE_REACHED_DLC_M, earliest_warning_line

# Uncertainty of the annotation truth (m): the annotators' lines and the one-camera projection
# put the true DLC within about this of the paint; a warning this close to a zone bound cannot
# be judged. 0.1 m is the p95 of the estimate's own offset error on clean road.
TRUTH_DLC_MARGIN_M = 0.1
# The true rate of departure comes from DLC differences one or two frames apart (1 s on the
# CULane sample): below this magnitude (m/s) it cannot tell approaching from moving away.
TRUTH_RATE_MARGIN_MPS = 0.05
SUPPORTED, REFUTED, NOT_JUDGEABLE = "supported", "refuted", "not judgeable"
# The earliest warning line for the fastest departures (m).
EARLIEST_FAST_M = earliest_warning_line(float("inf"))
QUANTITIES = ("offset", "lane_width", "dlc_left", "dlc_right", "rate_left")


def _true_rates(records: Sequence[FrameRecord], side: str) -> list[float | None]:
    """Rate of departure towards ``side`` from the true DLC (central difference where both
    neighbours are annotated, else one-sided; None without an annotated neighbour)."""
    key = f"truth_dlc_{side}"
    dlc = [getattr(r, key) for r in records]
    t = [r.t for r in records]
    out: list[float | None] = []
    for k in range(len(records)):
        lo = k - 1 if k > 0 and dlc[k - 1] is not None else k
        hi = k + 1 if k + 1 < len(records) and dlc[k + 1] is not None else k
        if dlc[k] is None or lo == hi or t[hi] <= t[lo]:
            out.append(None)
            continue
        d_hi, d_lo = dlc[hi], dlc[lo]
        assert d_hi is not None and d_lo is not None
        out.append(-(d_hi - d_lo) / (t[hi] - t[lo]))
    return out


def _stats(errors: list[float]) -> dict[str, float | int | None]:
    if not errors:
        return {"frames": 0, "median": None, "p95": None, "max": None}
    a = np.abs(np.asarray(errors, dtype=np.float64))
    return {
        "frames": int(a.size),
        "median": float(np.median(a)),
        "p95": float(np.percentile(a, 95)),
        "max": float(a.max()),
        "mean_signed": float(np.mean(np.asarray(errors))),
    }


def _valid(r: FrameRecord, quantity: str) -> bool:
    if quantity in ("dlc_left", "rate_left"):
        return r.quality_left > 0
    if quantity == "dlc_right":
        return r.quality_right > 0
    return r.quality_left > 0 or r.quality_right > 0


def judge_warning(
    side: str, dlc_true: float | None, rate_true: float | None, annotated: bool
) -> tuple[str, str]:
    """Verdict and reason for a warning on ``side`` given the truth at its onset."""
    if dlc_true is None:
        why = "no annotated marking" if annotated else "frame not annotated"
        return NOT_JUDGEABLE, f"{why} on the {side} at the onset"
    if rate_true is None:
        if dlc_true > EARLIEST_FAST_M + TRUTH_DLC_MARGIN_M:
            return REFUTED, f"true DLC {dlc_true:+.2f} m, beyond any earliest warning line"
        return NOT_JUDGEABLE, "no true rate (no annotated neighbouring frame)"
    earliest = earliest_warning_line(max(rate_true, 0.0))
    if dlc_true <= LINE_REACHED_DLC_M and dlc_true >= LATEST_WARNING_LINE_M:
        if rate_true >= -TRUTH_RATE_MARGIN_MPS:
            return SUPPORTED, f"on the line (true DLC {dlc_true:+.2f} m)"
    if rate_true < -TRUTH_RATE_MARGIN_MPS:
        if dlc_true <= TRUTH_DLC_MARGIN_M:
            return NOT_JUDGEABLE, (
                f"near the line (true DLC {dlc_true:+.2f} m) but moving away at "
                f"{-rate_true:.2f} m/s"
            )
        return REFUTED, f"moving away from the line at {-rate_true:.2f} m/s"
    if dlc_true > earliest + TRUTH_DLC_MARGIN_M:
        return REFUTED, (
            f"true DLC {dlc_true:+.2f} m: earlier than the earliest warning line "
            f"({earliest:.2f} m at {max(rate_true, 0.0):.2f} m/s)"
        )
    if dlc_true < LATEST_WARNING_LINE_M - TRUTH_DLC_MARGIN_M:
        return REFUTED, f"true DLC {dlc_true:+.2f} m: later than the latest warning line"
    if rate_true <= TRUTH_RATE_MARGIN_MPS:
        return NOT_JUDGEABLE, (
            f"true rate {rate_true:+.2f} m/s: approach not resolved (true DLC {dlc_true:+.2f} m)"
        )
    if abs(dlc_true - earliest) <= TRUTH_DLC_MARGIN_M or (
        abs(dlc_true - LATEST_WARNING_LINE_M) <= TRUTH_DLC_MARGIN_M
    ):
        return NOT_JUDGEABLE, f"true DLC {dlc_true:+.2f} m within the truth's margin of a bound"
    return SUPPORTED, (
        f"departing at {rate_true:.2f} m/s, true DLC {dlc_true:+.2f} m inside the zone "
        f"(earliest {earliest:.2f} m)"
    )


def evaluate_annotations(
    records: Sequence[FrameRecord], warnings: Sequence[WarningRecord]
) -> dict[str, Any] | None:
    """The annotation-truth evaluation of one segment; None when no frame is annotated."""
    if not any(r.annotated for r in records):
        return None
    rates = {side: _true_rates(records, side) for side in ("left", "right")}
    judged = [_judge(records, w, rates) for w in warnings]
    no_marking = _frames_without_marking(records)
    states: dict[str, int] = {}
    for item in no_marking:
        states[str(item["state"])] = states.get(str(item["state"]), 0) + 1
    annotated = [r for r in records if r.annotated]
    errors = _errors(records, rates["left"])
    return {
        "frames": len(records),
        "frames_annotated": len(annotated),
        "frames_with_marking": len(annotated) - len(no_marking),
        "errors_m": {q: _stats(errors[q]) for q in QUANTITIES},
        "warnings": judged,
        "verdicts": {
            v: sum(1 for j in judged if j["verdict"] == v)
            for v in (SUPPORTED, REFUTED, NOT_JUDGEABLE)
        },
        "frames_without_marking": {
            "count": len(no_marking),
            "states": states,
            "warned": sum(1 for i in no_marking if i["warning"]),
            "valid_values_sent": sum(1 for i in no_marking if i["valid_values_sent"]),
            "frames": no_marking,
        },
    }


def _errors(
    records: Sequence[FrameRecord], rates_left: Sequence[float | None]
) -> dict[str, list[float]]:
    """Per quantity, the errors (estimate - truth) of the frames where both are valid."""
    errors: dict[str, list[float]] = {q: [] for q in QUANTITIES}
    for k, r in enumerate(records):
        truth = {
            "offset": r.truth_offset,
            "lane_width": r.truth_lane_width,
            "dlc_left": r.truth_dlc_left,
            "dlc_right": r.truth_dlc_right,
            "rate_left": rates_left[k],
        }
        est = {
            "offset": r.offset,
            "lane_width": r.lane_width,
            "dlc_left": r.dlc_left,
            "dlc_right": r.dlc_right,
            "rate_left": r.rate_left,
        }
        for q in QUANTITIES:
            e, t = est[q], truth[q]
            if e is not None and t is not None and _valid(r, q):
                errors[q].append(e - t)
    return errors


def _judge(
    records: Sequence[FrameRecord],
    w: WarningRecord,
    rates: dict[str, list[float | None]],
) -> dict[str, Any]:
    """One warning with the truth at its onset cycle and the verdict of :func:`judge_warning`."""
    k = _cycle_at(records, w.t)
    r = records[k]
    dlc_true = getattr(r, f"truth_dlc_{w.side}")
    verdict, reason = judge_warning(w.side, dlc_true, rates[w.side][k], r.annotated)
    return {
        "side": w.side,
        "t": w.t,
        "frame": r.index,
        "reason": w.reason,
        "dlc": w.dlc,
        "rate": w.rate,
        "tlc": w.tlc,
        "truth_dlc": dlc_true,
        "truth_rate": rates[w.side][k],
        "verdict": verdict,
        "why": reason,
    }


def _frames_without_marking(records: Sequence[FrameRecord]) -> list[dict[str, Any]]:
    """The annotated frames whose truth has no marking: what the system did on each."""
    return [
        {
            "frame": r.index,
            "t": r.t,
            "state": r.state,
            "status_left": r.status_left,
            "status_right": r.status_right,
            "quality_left": r.quality_left,
            "quality_right": r.quality_right,
            "warning": r.warning_left or r.warning_right,
            "valid_values_sent": r.quality_left > 0 or r.quality_right > 0,
        }
        for r in records
        if r.annotated and not r.annotated_marking
    ]


def _cycle_at(records: Sequence[FrameRecord], t: float) -> int:
    """Position in ``records`` of the cycle at time ``t`` (a warning's onset cycle)."""
    return min(range(len(records)), key=lambda k: abs(records[k].t - t))


def annotation_table(result: dict[str, Any]) -> str:
    """Plain-text lines for the terminal: errors, verdicts, frames without marking."""
    lines = ["estimate vs annotation truth (|error|, valid frames):"]
    lines.append(f"  {'quantity':<11} {'frames':>6} {'median':>8} {'p95':>8} {'max':>8}")
    for q, st in result["errors_m"].items():
        if st["frames"]:
            unit = "m/s" if q.startswith("rate") else "m"
            lines.append(
                f"  {q:<11} {st['frames']:>6} {st['median']:>8.3f} {st['p95']:>8.3f} "
                f"{st['max']:>8.3f} {unit}"
            )
        else:
            lines.append(f"  {q:<11} {0:>6}        -        -        -")
    v = result["verdicts"]
    lines.append(
        f"warnings: {len(result['warnings'])} ({v['supported']} supported, {v['refuted']} "
        f"refuted, {v['not judgeable']} not judgeable)"
    )
    for w in result["warnings"]:
        lines.append(
            f"  {w['side']} t={w['t']:.1f} s frame {w['frame']}: {w['verdict']}, {w['why']}"
        )
    nm = result["frames_without_marking"]
    states = ", ".join(f"{k} {n}" for k, n in sorted(nm["states"].items()))
    lines.append(
        f"frames without annotated marking: {nm['count']} ({states or '-'}); warned in "
        f"{nm['warned']}, valid lane values sent in {nm['valid_values_sent']}"
    )
    hc = result.get("horizon_check")
    if hc and hc.get("frames"):
        lines.append(
            f"horizon: annotated lines converge at row {hc['annotated_vp_v_px']:.1f} over "
            f"{hc['frames']} frames, the calibration's horizon is row "
            f"{hc['calibration_horizon_px']:.1f} ({hc['rows_lower']:+.1f} rows, pitch "
            f"{hc['pitch_diff_mrad']:+.1f} mrad)"
        )
    return "\n".join(lines)
