"""The lane filter on scripted marking measurements: rate, lane changes, outliers, TLC.

Oracle: a vehicle moving with a known lateral velocity in a 3.6 m lane; the markings it would
measure are computed here from that motion (perpendicular distances, zero heading noise).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ldw_demo.geometry import MarkingFit
from ldw_demo.motion import (
    LANE_WIDTH_RANGE_M,
    LANE_WIDTH_WALK,
    LATERAL_ACCEL_SIGMA,
    MIN_CONFIRM_FRAMES,
    START_CONFIRM_S,
    LaneFilter,
    LaneState,
    time_to_line_crossing,
)
from ldw_demo.timing import frames_for

W = 3.6
TRACK = 1.755
DT = 0.05
SPEED = 27.8  # m/s
START_CONFIRM_FRAMES = frames_for(START_CONFIRM_S, DT, MIN_CONFIRM_FRAMES)


def _marking(distance: float, heading: float = 0.0, seen: bool = True) -> MarkingFit:
    # A straight marking at a perpendicular distance, in the vehicle frame: c1 = tan(-heading).
    c1 = np.tan(-heading)
    return MarkingFit(distance * np.hypot(1.0, c1), c1, 0.0, 2.0, 30.0, 20, 0.0, seen)


def _grid(offset: float, heading: float) -> tuple[MarkingFit, MarkingFit]:
    """Ego markings for a vehicle ``offset`` m left of its lane centre (positive left)."""
    return _marking(W / 2 - offset, heading), _marking(-W / 2 - offset, heading)


def _drive(
    velocity: float, seconds: float, start: float = 0.0
) -> tuple[LaneFilter, list[LaneState]]:
    f = LaneFilter(TRACK)
    states = []
    heading = float(np.arcsin(velocity / SPEED))
    for k in range(round(seconds / DT) + 1):
        t = k * DT
        o = start + velocity * t
        left, right = _grid(o, heading)
        st = f.update(t, left, right, SPEED)
        if k < START_CONFIRM_FRAMES - 1:
            assert st is None  # the start waits for a steady pair of markings
            continue
        assert st is not None
        states.append(st)
    return f, states


def test_constant_drift_gives_its_rate_and_dlc() -> None:
    _, states = _drive(0.4, 2.0)
    last = states[-1]
    assert last.lateral_velocity == pytest.approx(0.4, abs=0.01)
    assert last.left.rate == pytest.approx(0.4, abs=0.01)
    assert last.right.rate == pytest.approx(-0.4, abs=0.01)
    o = 0.4 * 2.0
    assert last.offset == pytest.approx(o, abs=0.005)
    assert last.left.dlc == pytest.approx(W / 2 - o - 0.075 - TRACK / 2, abs=0.005)
    assert last.left.tlc == pytest.approx(last.left.dlc / last.left.rate, rel=1e-9)
    assert last.right.tlc is None  # moving away from the right marking


@pytest.mark.parametrize("missed", [False, True], ids=["swapped", "crossed-marking-missed"])
def test_a_lane_change_moves_into_the_next_lane_and_counts_it(missed: bool) -> None:
    # 0.9 m/s to the left for 3 s from the centre: the centre crosses the left marking at 2 s.
    f = LaneFilter(TRACK)
    heading = float(np.arcsin(0.9 / SPEED))
    shifts, offsets = [], []
    for k in range(61):
        t = k * DT
        o = 0.9 * t
        lane = 1 if o > W / 2 else 0
        local = o - lane * W  # offset in the lane the centre is in
        left: MarkingFit | None
        right: MarkingFit | None
        left, right = _grid(local, heading)
        if missed and 1.6 < t < 2.4:
            # The crossed marking is missed while under the vehicle; the tracker then reports
            # the next line out on that side (before the crossing) or nothing (after).
            if lane == 0:
                left = _marking(3 * W / 2 - local, heading)
            else:
                right = None
        st = f.update(t, left, right, SPEED)
        if st is None:
            assert k < START_CONFIRM_FRAMES - 1
            continue
        shifts.append(st.lane_shift)
        offsets.append(st.offset + st.lane_shift * W)
    assert shifts[0] == 0 and shifts[-1] == 1
    # Continuous in road coordinates (no jump of a lane width).
    assert np.max(np.abs(np.diff(offsets))) < 0.1
    assert offsets[-1] == pytest.approx(0.9 * 3.0, abs=0.02)


def test_one_outlier_does_not_move_the_estimate() -> None:
    f, states = _drive(0.0, 1.0)
    before = states[-1].offset
    left, right = _grid(0.0, 0.0)
    wrong = _marking(left.distance + 1.0)
    st = f.update(1.05, wrong, right, SPEED)
    assert st is not None
    assert st.offset == pytest.approx(before, abs=0.005)
    assert not st.left.accepted and st.right.accepted


def test_carried_markings_are_not_measurements() -> None:
    f, states = _drive(0.0, 1.0)
    left, right = _grid(0.0, 0.0)
    stale = _marking(left.distance + 0.2, seen=False)
    st = f.update(1.05, stale, right, SPEED)
    assert st is not None
    assert st.offset == pytest.approx(states[-1].offset, abs=0.005)
    assert not st.left.detected and not st.left.accepted


def test_a_false_line_at_the_start_is_not_taken_for_the_lane() -> None:
    # First frame: the left "marking" is a false line 0.5 m left of the vehicle (a 2.3 m lane:
    # implausible); the filter starts from the steady pair that follows.
    f = LaneFilter(TRACK)
    left, right = _grid(0.0, 0.0)
    assert f.update(0.0, _marking(0.5), right, SPEED) is None
    states = [f.update(k * DT, left, right, SPEED) for k in range(1, START_CONFIRM_FRAMES + 1)]
    last = states[-1]
    assert last is not None
    assert last.offset == pytest.approx(0.0, abs=1e-6)
    assert last.lane_width == pytest.approx(W, abs=1e-6)


def test_a_wrong_start_is_recovered_from() -> None:
    # Three frames pair the right marking with a line 3.1 m to the left (a plausible 4.9 m
    # lane); then the true left marking keeps disagreeing and the filter restarts on the true
    # lane.
    f = LaneFilter(TRACK)
    left, right = _grid(0.0, 0.0)
    wide = _marking(3.1)
    for k in range(START_CONFIRM_FRAMES):
        st = f.update(k * DT, wide, right, SPEED)
    assert st is not None and st.lane_width == pytest.approx(4.9, abs=1e-6)
    for k in range(START_CONFIRM_FRAMES, 40):
        st = f.update(k * DT, left, right, SPEED)
    assert st is not None
    assert st.lane_width == pytest.approx(W, abs=0.01)
    assert st.offset == pytest.approx(0.0, abs=0.01)


def test_nothing_seen_means_no_state() -> None:
    assert LaneFilter(TRACK).update(0.0, None, None, SPEED) is None


def test_tlc_by_hand() -> None:
    assert time_to_line_crossing(0.5, 0.5) == pytest.approx(1.0)
    assert time_to_line_crossing(-0.2, 0.5) == 0.0
    assert time_to_line_crossing(0.5, 0.0) is None
    assert time_to_line_crossing(0.5, -0.3) is None


# ---------------------------------------------------------------- the float Kalman steps
# The filter's prediction and update are written out in plain floats; the oracle is the
# textbook matrix form in numpy: x = F x, P = F P F' + Q; k = P h / (h' P h + r),
# x += k (z - h' x), P = (I - k h') P (and the lane width clipped to its range).

finite = st.floats(-3.0, 3.0)


@st.composite
def covariances(draw: st.DrawFn) -> np.ndarray:
    a = np.asarray(draw(st.lists(finite, min_size=9, max_size=9))).reshape(3, 3)
    return a @ a.T + 1e-3 * np.eye(3)


@settings(max_examples=200, deadline=None)
@given(
    x=st.lists(finite, min_size=3, max_size=3),
    p=covariances(),
    dt=st.floats(0.0, 1.5),
    h=st.sampled_from([(-1.0, 0.0, 0.5), (-1.0, 0.0, -0.5), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]),
    z=finite,
    r=st.floats(1e-6, 1.0),
)
def test_the_float_kalman_steps_are_the_matrix_form(
    x: list[float],
    p: np.ndarray,
    dt: float,
    h: tuple[float, float, float],
    z: float,
    r: float,
) -> None:
    x[2] = 2.5 + abs(x[2])  # a lane width in range
    f = LaneFilter(TRACK)
    f.x, f.p = list(x), p.tolist()
    f._predict(dt)
    fm = np.array([[1.0, dt, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    q = np.array(
        [
            [dt**4 / 4.0, dt**3 / 2.0, 0.0],
            [dt**3 / 2.0, dt**2, 0.0],
            [0.0, 0.0, LANE_WIDTH_WALK**2 * dt],
        ]
    )
    xm = fm @ np.asarray(x)
    pm = fm @ p @ fm.T + LATERAL_ACCEL_SIGMA**2 * q
    np.testing.assert_allclose(f.x, xm, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(f.p, pm, rtol=1e-12, atol=1e-12)
    f._correct(z, h, r)
    hv = np.asarray(h)
    k = pm @ hv / (hv @ pm @ hv + r)
    xm = xm + k * (z - hv @ xm)
    xm[2] = np.clip(xm[2], *LANE_WIDTH_RANGE_M)
    pm = (np.eye(3) - np.outer(k, hv)) @ pm
    np.testing.assert_allclose(f.x, xm, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(f.p, pm, rtol=1e-10, atol=1e-10)
