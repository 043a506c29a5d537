"""The LDW's rules for real camera data: fixed gates, coasting limit, restart, frame rates.

Each behaviour on hand-made markings (a straight lane of known width and offset, the oracle),
then on the frames the CAN bus carries.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from ldw_demo.gating import MeasurementGate
from ldw_demo.geometry import MarkingFit
from ldw_demo.motion import (
    COAST_LIMIT_S,
    MIN_CONFIRM_FRAMES,
    START_CONFIRM_S,
    LaneFilter,
)
from ldw_demo.rules import SideInput, WarningRules
from ldw_demo.timing import frames_for

WIDTH = 3.6
SPEED = 27.8  # m/s
TRACK = 1.755


def marking(distance: float, heading: float = 0.0, seen: bool = True) -> MarkingFit:
    """A straight marking ``distance`` m to the left (negative: right), ``heading`` rad off
    the vehicle's axis (the marking's own direction, c1)."""
    return MarkingFit(distance, math.tan(heading), 0.0, 2.0, 30.0, 8, 0.0, seen)


def pair(
    offset: float, width: float = WIDTH, heading: float = 0.0
) -> tuple[MarkingFit, MarkingFit]:
    return marking(width / 2.0 - offset, heading), marking(-width / 2.0 - offset, heading)


def started_filter(dt: float, frames: int = 40, offset: float = 0.0) -> LaneFilter:
    f = LaneFilter(TRACK)
    for k in range(frames):
        f.update(k * dt, *pair(offset), SPEED)
    assert f.started
    return f


@pytest.mark.parametrize("dt", [0.05, 0.2, 1.0])
def test_start_takes_the_same_time_at_any_frame_rate(dt: float) -> None:
    need = frames_for(START_CONFIRM_S, dt, MIN_CONFIRM_FRAMES)
    f = LaneFilter(TRACK)
    states = [f.update(k * dt, *pair(0.1), SPEED) for k in range(need)]
    assert all(s is None for s in states[:-1])
    assert states[-1] is not None and states[-1].offset == pytest.approx(0.1, abs=1e-9)
    assert need == (3 if dt == 0.05 else 2)


def test_a_start_needs_parallel_markings() -> None:
    f = LaneFilter(TRACK)
    for k in range(10):
        left, right = pair(0.0)
        right = marking(right.distance, heading=0.05)  # a crosswalk stripe, 50 mrad askew
        assert f.update(k * 0.05, left, right, SPEED) is None


def test_the_gate_does_not_grow_while_coasting() -> None:
    # 0.4 s without markings (within the coasting limit): a 4-sigma gate would have grown with
    # the prediction's uncertainty; the fixed one still rejects a marking 0.6 m off.
    dt = 0.05
    f = started_filter(dt)
    t = 40 * dt
    for k in range(8):
        assert f.update(t + k * dt, None, None, SPEED) is not None
    t += 8 * dt
    left, right = pair(-0.6)
    state = f.update(t, left, right, SPEED)
    assert state is not None
    assert not state.left.accepted and not state.right.accepted
    assert abs(state.lateral_velocity) < 0.05
    assert state.offset == pytest.approx(0.0, abs=0.02)


def test_a_jump_is_rejected_not_turned_into_speed_at_1_hz() -> None:
    f = started_filter(1.0, frames=10)
    # 1.2 m in one second with no lane change: more than the gate's 0.35 + 0.65 m. At one
    # frame a second a frame without an accepted marking is past the coasting limit: the
    # estimate is dropped, and the new position is taken up by a restart, at rate 0.
    assert f.update(10.0, *pair(1.2), SPEED) is None
    state = f.update(11.0, *pair(1.2), SPEED)
    assert state is not None
    assert state.offset == pytest.approx(1.2, abs=1e-9)
    assert state.lateral_velocity == 0.0


def test_a_jump_within_the_coasting_limit_is_rejected_at_20_hz() -> None:
    f = started_filter(0.05)
    state = f.update(2.0, *pair(0.5), SPEED)
    assert state is not None and not state.left.accepted and not state.right.accepted
    assert abs(state.lateral_velocity) < 0.01


@pytest.mark.parametrize("dt", [0.05, 1.0])
def test_coasting_past_the_limit_drops_the_estimate_and_restarts(dt: float) -> None:
    f = started_filter(dt, frames=20)
    t = 20 * dt
    n = int(COAST_LIMIT_S / dt) + 1
    states = [f.update(t + k * dt, None, None, SPEED) for k in range(n)]
    assert states[-1] is None and not f.started
    t += n * dt
    # A restart from a new offset needs the start's consecutive frames again, at rate 0.
    need = frames_for(START_CONFIRM_S, dt, MIN_CONFIRM_FRAMES)
    again = [f.update(t + k * dt, *pair(0.5), SPEED) for k in range(need)]
    assert all(s is None for s in again[:-1])
    last = again[-1]
    assert last is not None
    assert last.offset == pytest.approx(0.5, abs=1e-9)
    assert last.lateral_velocity == 0.0


def test_outer_markings_do_not_teach_the_lane_width() -> None:
    dt = 0.05
    f = started_filter(dt)
    t = 40 * dt
    # The ego-left marking and, on the right, a far edge that would make the lane 2.72 m wide
    # as the next marking out (j = -2): its lane width must not be learnt.
    for k in range(40):
        left = marking(WIDTH / 2.0)
        far = marking(-1.5 * 2.72 + 0.0)
        state = f.update(t + k * dt, left, far if k % 2 else None, SPEED)
    assert state is not None
    assert state.lane_width == pytest.approx(WIDTH, abs=0.02)


def test_noisy_headings_do_not_flip_the_rate_at_1_hz() -> None:
    # Lane keeping at 1 frame/s; the two markings' headings disagree by +-20 mrad (the CULane
    # sample's network): the rate stays near zero instead of flipping by 0.4-0.5 m/s.
    f = LaneFilter(TRACK)
    rates = []
    rng = np.random.default_rng(1)
    for k in range(40):
        left, right = pair(0.0)
        hl, hr = rng.normal(0.0, 0.014, 2)
        state = f.update(float(k), marking(left.distance, hl), marking(right.distance, hr), SPEED)
        if state is not None and k > 10:
            rates.append(state.lateral_velocity)
    assert max(abs(r) for r in rates) < 0.2


@dataclass
class FakeLane:
    seen: bool = True
    confidence: float = 0.95
    map_index: int = 1


def test_measurement_gate_by_hand() -> None:
    gate = MeasurementGate()
    fit = marking(1.8)
    lane = FakeLane()
    assert gate.reason(lane, fit, None) is None  # type: ignore[arg-type]
    assert gate.reason(FakeLane(seen=False), fit, None) is not None  # type: ignore[arg-type]
    few = MarkingFit(1.8, 0.0, 0.0, 2.0, 5.0, 2, 0.0, True)
    assert gate.reason(lane, few, None) is not None  # type: ignore[arg-type]
    assert "does not exist" in str(gate.reason(lane, fit, (True, False, True, True)))  # type: ignore[arg-type]
    assert gate.reason(lane, fit, (False, True, True, True)) is None  # type: ignore[arg-type]
    assert gate.reason(FakeLane(confidence=0.2), fit, None) is not None  # type: ignore[arg-type]
    for _ in range(20):
        gate.select((lane, lane), (fit, fit), None)  # type: ignore[arg-type]
    assert gate.level == pytest.approx(0.95)
    # Against a clip level of 0.95, clutter at 0.6 is not a marking; at the night's level it
    # would be.
    assert gate.reason(FakeLane(confidence=0.6), fit, None) is not None  # type: ignore[arg-type]
    gate.level = 0.45
    assert gate.reason(FakeLane(confidence=0.4), fit, None) is None  # type: ignore[arg-type]


@pytest.mark.parametrize("dt", [0.05, 0.2, 1.0])
def test_a_side_comes_back_only_after_consecutive_frames(dt: float) -> None:
    rules = WarningRules()
    seen = SideInput(1.0, 0.0, None, True)
    unseen = SideInput(1.0, 0.0, None, False)
    need = frames_for(0.15, dt, MIN_CONFIRM_FRAMES)
    t = 0.0
    for _ in range(need):
        out = rules.step(t, SPEED, "off", {"left": seen, "right": seen})
        t += dt
    assert out.available["left"]
    # A gap longer than the unseen timeout, then one seen frame: not yet available.
    for _ in range(int(0.6 / dt) + 1):
        out = rules.step(t, SPEED, "off", {"left": unseen, "right": seen})
        t += dt
    assert not out.available["left"] and out.available["right"]
    for k in range(need):
        out = rules.step(t, SPEED, "off", {"left": seen, "right": seen})
        t += dt
        assert out.available["left"] == (k == need - 1)


def test_no_speed_is_standby() -> None:
    rules = WarningRules()
    seen = SideInput(0.1, 0.5, 0.2, True)
    for k in range(5):
        out = rules.step(k * 0.05, None, "off", {"left": seen, "right": seen})
    assert out.state.name == "STANDBY"
    assert not any(out.warning.values())


def test_an_offset_step_inside_the_gate_is_not_read_as_speed() -> None:
    # 5 frames/s: one marking 0.25 m off (inside the 0.35 m gate) moves the rate by no more
    # than the lateral acceleration allows in one frame (2 x 1.3 m/s^2 x 0.2 s).
    dt = 0.2
    f = started_filter(dt)
    before = f.update(40 * dt, *pair(0.0), SPEED)
    assert before is not None
    left, _ = pair(0.25)
    state = f.update(41 * dt, left, None, SPEED)
    assert state is not None and state.left.accepted
    assert abs(state.lateral_velocity - before.lateral_velocity) <= 2.0 * 1.3 * dt + 1e-9
