"""Judging a run: warnings against the scenario's line crossings, geometry against the truth.

Per segment (:func:`evaluate_segment`):

- departures expected: line crossings without the turn signal on that side, at or above the
  speed gate (a crossing below the gate, or with the signal, must not be warned);
- each warning onset is matched to the first unmatched crossing on its side whose approach had
  begun (``t_start``) and which the vehicle had not passed the latest warning line of by more
  than MATCH_SLACK_S; a warning matched to an expected departure counts as issued for it, any
  other warning (none to match, a repeat, an intentional or a below-gate crossing) is false;
- each warning's DLC (estimated, and true) and whether the true DLC lay inside the ISO 17361
  warning threshold placement zone for the true rate of departure;
- RMS errors against the truth of the lateral offset, lane width, DLCs and rate of departure,
  over the frames whose lane the estimate agrees with (around a lane change the truth and the
  estimate switch lanes a frame or two apart; those frames are counted separately);
- frames sent and failed.

:func:`summary_table` renders the terminal table.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ldw_demo.records import FrameRecord, WarningRecord
from ldw_demo.rules import KMH, LATEST_WARNING_LINE_M, RuleConfig, earliest_warning_line
from ldw_demo.sources import InputSegment

# A warning still belongs to a crossing this long after the vehicle passed its latest warning
# line (s); later ones are false.
MATCH_SLACK_S = 0.5
# Crossings slower than this (m/s) are taken at this rate to time the latest warning line.
MIN_CROSSING_RATE_MPS = 0.01


@dataclass
class SegmentSummary:
    """The figures of one segment (see the module docstring)."""

    name: str
    description: str
    frames: int
    duration_s: float
    departures_expected: int
    departures_warned: int
    missed_departures: int
    warnings_issued: int
    false_warnings: int
    warnings: list[dict[str, Any]] = field(default_factory=list)
    departures: list[dict[str, Any]] = field(default_factory=list)
    rms: dict[str, float | None] = field(default_factory=dict)
    lane_mismatch_frames: int = 0
    frames_sent: int = 0
    frames_failed: int = 0
    fault_frames: int = 0

    def to_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


def _rms(est: Sequence[float | None], truth: Sequence[float | None]) -> float | None:
    pairs = [(e, t) for e, t in zip(est, truth, strict=True) if e is not None and t is not None]
    if not pairs:
        return None
    err = np.array([e - t for e, t in pairs], dtype=np.float64)
    return float(np.sqrt(np.mean(err * err)))


def _latest_time(t_cross: float, rate: float) -> float:
    """When the vehicle passes the latest warning line after crossing at ``rate`` (s)."""
    return t_cross + abs(LATEST_WARNING_LINE_M) / max(rate, MIN_CROSSING_RATE_MPS)


def aligned_records(records: Sequence[FrameRecord]) -> list[FrameRecord]:
    """The records whose estimated lane is the true one (the RMS errors are taken over them):
    the estimate's lane shift since the start equals the truth's."""
    lane0 = next((r.truth_lane_index for r in records if r.truth_lane_index is not None), None)
    return [
        r
        for r in records
        if r.lane_shift is not None
        and r.truth_lane_index is not None
        and lane0 is not None
        and lane0 - r.truth_lane_index == r.lane_shift
    ]


def evaluate_segment(
    segment: InputSegment,
    records: Sequence[FrameRecord],
    warnings: Sequence[WarningRecord],
    rules: RuleConfig,
) -> SegmentSummary:
    gate_mps = rules.speed_gate_kmh * KMH
    departures: list[dict[str, Any]] = []
    for c in segment.crossings:
        due = not c.intentional and c.speed >= gate_mps
        departures.append(
            {
                **c.to_dict(),
                "expected": due,
                "why_not_expected": None
                if due
                else ("turn signal" if c.intentional else "below the speed gate"),
                "warning": None,
            }
        )
    warned: list[dict[str, Any]] = []
    false_count = 0
    for w in warnings:
        match = None
        for k, c in enumerate(segment.crossings):
            if departures[k]["warning"] is not None or c.side != w.side:
                continue
            if c.t_start <= w.t <= _latest_time(c.t_cross, c.rate) + MATCH_SLACK_S:
                match = k
                break
        item: dict[str, Any] = w.to_dict()
        item.pop("segment")
        if w.truth_rate is not None and w.truth_dlc is not None:
            earliest = earliest_warning_line(max(w.truth_rate, 0.0))
            item["earliest_line_m"] = earliest
            item["latest_line_m"] = LATEST_WARNING_LINE_M
            item["in_iso_zone"] = bool(LATEST_WARNING_LINE_M <= w.truth_dlc <= earliest)
        item["departure"] = match
        if match is None or not departures[match]["expected"]:
            item["false"] = True
            false_count += 1
        else:
            item["false"] = False
        if match is not None:
            departures[match]["warning"] = len(warned)
        warned.append(item)
    expected = [d for d in departures if d["expected"]]
    n_warned = sum(1 for d in expected if d["warning"] is not None)
    aligned = aligned_records(records)
    with_both = [r for r in records if r.lane_shift is not None and r.truth_lane_index is not None]
    rms = {
        "offset_m": _rms([r.offset for r in aligned], [r.truth_offset for r in aligned]),
        "lane_width_m": _rms(
            [r.lane_width for r in aligned], [r.truth_lane_width for r in aligned]
        ),
        "dlc_left_m": _rms([r.dlc_left for r in aligned], [r.truth_dlc_left for r in aligned]),
        "dlc_right_m": _rms([r.dlc_right for r in aligned], [r.truth_dlc_right for r in aligned]),
        "rate_of_departure_mps": _rms(
            [r.rate_left for r in aligned], [r.truth_rate_left for r in aligned]
        ),
    }
    return SegmentSummary(
        name=segment.name,
        description=segment.description,
        frames=len(records),
        duration_s=segment.duration,
        departures_expected=len(expected),
        departures_warned=n_warned,
        missed_departures=len(expected) - n_warned,
        warnings_issued=len(warned),
        false_warnings=false_count,
        warnings=warned,
        departures=departures,
        rms=rms,
        lane_mismatch_frames=len(with_both) - len(aligned),
        frames_sent=sum(r.frames_sent for r in records),
        frames_failed=sum(r.frames_failed for r in records),
        fault_frames=sum(1 for r in records if r.fault is not None),
    )


def _cm(value: float | None) -> str:
    return "-" if value is None else f"{value * 100:.1f}"


def summary_table(summaries: Sequence[SegmentSummary]) -> str:
    """A plain-text table of the segments, one row each, and a total row."""
    head = (
        "scenario",
        "frames",
        "depart",
        "warned",
        "missed",
        "false",
        "true DLC at warning (m)",
        "offset RMS (cm)",
        "sent/failed",
    )
    rows = []
    for s in summaries:
        dlcs = ", ".join(
            f"{w['side'][0].upper()}{w['truth_dlc']:+.2f}"
            if w.get("truth_dlc") is not None
            else f"{w['side'][0].upper()}{w['dlc']:+.2f}?"
            for w in s.warnings
        )
        rows.append(
            (
                s.name,
                str(s.frames),
                str(s.departures_expected),
                str(s.departures_warned),
                str(s.missed_departures),
                str(s.false_warnings),
                dlcs or "-",
                _cm(s.rms.get("offset_m")),
                f"{s.frames_sent}/{s.frames_failed}",
            )
        )
    rows.append(
        (
            "total",
            str(sum(s.frames for s in summaries)),
            str(sum(s.departures_expected for s in summaries)),
            str(sum(s.departures_warned for s in summaries)),
            str(sum(s.missed_departures for s in summaries)),
            str(sum(s.false_warnings for s in summaries)),
            "",
            "",
            f"{sum(s.frames_sent for s in summaries)}/{sum(s.frames_failed for s in summaries)}",
        )
    )
    widths = [max(len(r[i]) for r in (head, *rows)) for i in range(len(head))]
    line = "  ".join("-" * w for w in widths)

    def fmt(r: Sequence[str]) -> str:
        return "  ".join(
            c.ljust(w) if i in (0, 6) else c.rjust(w)
            for i, (c, w) in enumerate(zip(r, widths, strict=True))
        )

    return "\n".join([fmt(head), line, *(fmt(r) for r in rows[:-1]), line, fmt(rows[-1])])
