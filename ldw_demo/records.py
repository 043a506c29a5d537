"""Per-cycle records of a run: what the LDW estimated and sent, next to the ground truth.

A :class:`FrameRecord` is the flat, JSON-friendly trace of one cycle that the summary, the
report plot and the tests read; :func:`record_cycle` makes it from a pipeline
:class:`~ldw_demo.pipeline.Cycle`. A :class:`WarningRecord` is a warning onset with the truth
at that moment (synthetic inputs).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from ldw_demo.pipeline import Cycle


@dataclass(frozen=True)
class FrameRecord:
    """One cycle (m, m/s, s; None where there is no estimate or no truth: the truth is the
    simulator's, or on a real clip the one derived from its lane annotations)."""

    segment: int
    index: int
    t: float
    t_drive: float
    state: str
    warning_left: bool
    warning_right: bool
    status_left: str
    status_right: str
    quality_left: int
    quality_right: int
    offset: float | None
    lane_width: float | None
    dlc_left: float | None
    dlc_right: float | None
    rate_left: float | None
    tlc_left: float | None
    tlc_right: float | None
    lane_shift: int | None
    speed: float | None
    turn_signal: str
    fault: str | None
    frames_sent: int
    frames_failed: int
    latency_ms: float
    truth_offset: float | None = None
    truth_lane_width: float | None = None
    truth_dlc_left: float | None = None
    truth_dlc_right: float | None = None
    truth_rate_left: float | None = None
    truth_lane_index: int | None = None
    annotated: bool = False
    annotated_marking: bool = False

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(frozen=True)
class WarningRecord:
    """A warning onset: the values that triggered it and, when known, the truth then."""

    segment: int
    side: str
    t: float
    dlc: float
    rate: float
    tlc: float | None
    reason: str
    truth_dlc: float | None
    truth_rate: float | None

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def record_cycle(
    cycle: Cycle, segment: int, t_drive: float, sent: int, failed: int, latency_ms: float
) -> FrameRecord:
    """The record of one cycle (see :class:`FrameRecord`)."""
    fr, lane, out, truth = cycle.frame, cycle.lane, cycle.rules, cycle.frame.truth
    ann = fr.annotation  # a real clip's truth from its lane annotations
    ann_offset = None if ann is None else ann.offset
    ann_width = None if ann is None else ann.lane_width
    ann_dlc_left = None if ann is None else ann.dlc_left
    ann_dlc_right = None if ann is None else ann.dlc_right
    return FrameRecord(
        segment=segment,
        index=fr.index,
        t=fr.t,
        t_drive=t_drive,
        state=out.state.name,
        warning_left=out.warning["left"],
        warning_right=out.warning["right"],
        status_left=out.status["left"].value,
        status_right=out.status["right"].value,
        quality_left=cycle.quality[0],
        quality_right=cycle.quality[1],
        offset=None if lane is None else lane.offset,
        lane_width=None if lane is None else lane.lane_width,
        dlc_left=None if lane is None else lane.left.dlc,
        dlc_right=None if lane is None else lane.right.dlc,
        rate_left=None if lane is None else lane.left.rate,
        tlc_left=None if lane is None else lane.left.tlc,
        tlc_right=None if lane is None else lane.right.tlc,
        lane_shift=None if lane is None else lane.lane_shift,
        speed=fr.speed,
        turn_signal=fr.turn_signal,
        fault=cycle.fault,
        frames_sent=sent,
        frames_failed=failed,
        latency_ms=latency_ms,
        truth_offset=truth.lateral_offset if truth is not None else ann_offset,
        truth_lane_width=truth.lane_width if truth is not None else ann_width,
        truth_dlc_left=truth.dlc_left if truth is not None else ann_dlc_left,
        truth_dlc_right=truth.dlc_right if truth is not None else ann_dlc_right,
        truth_rate_left=None if truth is None else truth.departure_rate_left,
        truth_lane_index=None if truth is None else truth.lane_index,
        annotated=fr.annotated,
        annotated_marking=ann is not None,
    )


def warning_records(cycle: Cycle, segment: int) -> list[WarningRecord]:
    """The warning onsets of one cycle, with the frame's truth."""
    truth = cycle.frame.truth
    out = []
    for o in cycle.rules.onsets:
        if truth is None:
            t_dlc = t_rate = None
        elif o.side == "left":
            t_dlc, t_rate = truth.dlc_left, truth.departure_rate_left
        else:
            t_dlc, t_rate = truth.dlc_right, truth.departure_rate_right
        out.append(
            WarningRecord(segment, o.side, o.t, o.dlc, o.rate, o.tlc, o.reason, t_dlc, t_rate)
        )
    return out
