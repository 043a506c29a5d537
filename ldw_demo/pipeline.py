"""One LDW cycle: maps in, CAN frames out (tracker -> geometry -> filter -> rules -> codec).

A frame may instead carry a lane-output detector's point lanes (``FrameInput.lanes``): the
tracker then runs its lanes-in entry (``Tracker.update_lanes``) and the lanes are in camera
pixels; everything after the tracker is the same.

:class:`LdwPipeline` owns the per-clip state (the RONELD tracker, the lane filter, the rule
state machine, the E2E counters) and turns one :class:`~ldw_demo.sources.FrameInput` into a
:class:`Cycle`: the tracked lanes, the markings in metres, the filtered lane position, the rule
decision and the three frames to send (LDW_Status, LDW_LaneLeft, LDW_LaneRight). A frame the
tracker rejects (bad maps) is not silent: the cycle reports FAULT and still sends.
"""

from __future__ import annotations

from typing import NamedTuple

import can

from ldw_demo.calibration import Calibration
from ldw_demo.codec import LaneValues, LdwCodec, StatusValues
from ldw_demo.gating import MeasurementGate
from ldw_demo.geometry import MarkingFit, fit_lanes
from ldw_demo.motion import LaneFilterLike, LaneState, compiled_lane_filter
from ldw_demo.rules import RuleConfig, RuleOutput, SideInput, WarningRules
from ldw_demo.sources import FrameInput
from pyroneld import Lane, RoneldError, Tracker
from pyroneld.camera import CameraModel
from pyroneld.config import Preset

# Quality levels of ldw.dbc (QualityLeft/QualityRight, Quality).
QUALITY_UNAVAILABLE, QUALITY_LOW, QUALITY_MEDIUM, QUALITY_HIGH = 0, 1, 2, 3
# A marking detected and accepted counts as high quality with at least this mean point
# confidence (probability) and this many fitted points; otherwise medium.
HIGH_QUALITY_CONFIDENCE = 0.8
HIGH_QUALITY_POINTS = 5


class Cycle(NamedTuple):
    """Everything one cycle computed (see the module docstring)."""

    frame: FrameInput
    lanes: tuple[Lane | None, Lane | None]
    fits: tuple[MarkingFit | None, MarkingFit | None]
    lane: LaneState | None
    rules: RuleOutput
    quality: tuple[int, int]
    messages: tuple[can.Message, ...]
    fault: str | None


def side_quality(available: bool, lane: Lane | None, fit: MarkingFit | None, accepted: bool) -> int:
    """Quality of one side for ldw.dbc: 0 unavailable .. 3 high."""
    if not available:
        return QUALITY_UNAVAILABLE
    if lane is None or fit is None or not (fit.seen and accepted):
        return QUALITY_LOW
    if lane.confidence >= HIGH_QUALITY_CONFIDENCE and fit.n_points >= HIGH_QUALITY_POINTS:
        return QUALITY_HIGH
    return QUALITY_MEDIUM


class LdwPipeline:
    """The LDW of one clip at a time; :meth:`reset` between clips."""

    def __init__(
        self,
        calibration: Calibration,
        rules: RuleConfig | None = None,
        *,
        preset: Preset = "roneldv2",
        codec: LdwCodec | None = None,
    ) -> None:
        self.calibration = calibration
        self.preset = preset
        self.tracker = Tracker(preset=preset)
        self.filter: LaneFilterLike = compiled_lane_filter(
            calibration.track_width, calibration.marking_width
        )
        self.rules = WarningRules(rules or RuleConfig())
        self.codec = codec or LdwCodec()
        self.gate = MeasurementGate()
        self._map_camera: CameraModel | None = None
        # the markings' coefficients are sent rounded to the lane messages' steps
        self._rounding = self.codec.lane_steps

    def reset(self, calibration: Calibration | None = None) -> None:
        """Start a new clip (optionally with another calibration); E2E counters run on."""
        if calibration is not None:
            self.calibration = calibration
            self.filter = compiled_lane_filter(calibration.track_width, calibration.marking_width)
            self._map_camera = None
        self.tracker.reset()
        self.filter.reset()
        self.rules.reset()
        self.gate.reset()

    def map_camera(self, width: int, height: int) -> CameraModel:
        cam = self._map_camera
        if cam is None or (cam.width, cam.height) != (width, height):
            cam = self.calibration.map_camera(width, height)
            self._map_camera = cam
        return cam

    def step(self, frame: FrameInput) -> Cycle:
        fault: str | None = None
        lanes: tuple[Lane | None, Lane | None] = (None, None)
        fits: tuple[MarkingFit | None, MarkingFit | None] = (None, None)
        lane: LaneState | None = None
        try:
            if frame.lanes is not None:
                res = frame.lanes.track(self.tracker)
            elif frame.maps is not None:
                res = self.tracker.update(frame.maps)
            else:
                raise ValueError(f"frame {frame.index} has neither maps nor lanes")
            w, h = frame.size
            cam = self.map_camera(w, h)
            lanes = (res.left, res.right)
            fit_left, fit_right = fit_lanes((res.left, res.right), cam, rounding=self._rounding)
            fits = (fit_left, fit_right)
            measured = self.gate.select(lanes, fits, frame.exist)
            lane = self.filter.update(frame.t, measured[0], measured[1], frame.speed)
        except (RoneldError, ValueError) as error:
            fault = f"{type(error).__name__}: {error}"
        sides = None
        if lane is not None:
            sides = {
                name: SideInput(st.dlc, st.rate, st.tlc, st.accepted)
                for name, st in (("left", lane.left), ("right", lane.right))
            }
        out = self.rules.step(frame.t, frame.speed, frame.turn_signal, sides, fault is not None)
        left_accepted = lane is not None and lane.left.accepted
        right_accepted = lane is not None and lane.right.accepted
        q = (
            side_quality(out.available["left"], lanes[0], fits[0], left_accepted),
            side_quality(out.available["right"], lanes[1], fits[1], right_accepted),
        )
        messages = self._messages(out, lane, fits, q)
        return Cycle(frame, lanes, fits, lane, out, q, messages, fault)

    def _messages(
        self,
        out: RuleOutput,
        lane: LaneState | None,
        fits: tuple[MarkingFit | None, MarkingFit | None],
        quality: tuple[int, int],
    ) -> tuple[can.Message, ...]:
        # A side of quality 0 is unavailable: its values go out as not available (None), and
        # so do offset and lane width when neither side is available.
        valid = (quality[0] > QUALITY_UNAVAILABLE, quality[1] > QUALITY_UNAVAILABLE)
        left = None if lane is None or not valid[0] else lane.left
        right = None if lane is None or not valid[1] else lane.right
        both = None if lane is None or not any(valid) else lane
        status = StatusValues(
            state=out.state,
            warning_left=out.warning["left"],
            warning_right=out.warning["right"],
            quality_left=quality[0],
            quality_right=quality[1],
            dlc_left=None if left is None else left.dlc,
            dlc_right=None if right is None else right.dlc,
            tlc_left=None if left is None else left.tlc,
            tlc_right=None if right is None else right.tlc,
            lateral_offset=None if both is None else both.offset,
            lane_width=None if both is None else both.lane_width,
        )
        left_lane, right_lane = (
            LaneValues(None, None, None, q, False, None)
            if fit is None or not ok
            else LaneValues(fit.c0, fit.c1, fit.c2, q, fit.seen, fit.x_max)
            for fit, ok, q in zip(fits, valid, quality, strict=True)
        )
        return self.codec.cycle_frames(status, left_lane, right_lane)
