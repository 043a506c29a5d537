"""The crossed marking of a lane change, missed while it passes under the vehicle.

Oracles: the ground truth's tyre-to-line distances (``FrameTruth``, computed by truth.py, not by
crossing_miss.py), the crossing events of ``Scenario`` (its own root finding), and the same
drive rendered without the miss.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from pyroneld.synth import make_scenario
from pyroneld.synth.crossing_miss import CROSSED_MISS_MARGIN_M, crossing_miss
from pyroneld.synth.nuisances import MarkingMiss, Nuisances
from pyroneld.synth.render import DEFAULT_PEAK, U8_SCALE
from pyroneld.synth.scenarios import (
    MISSED_LANE_CHANGE_AFTER_S,
    MISSED_LANE_CHANGE_SPEED_MPS,
    lane_change,
)
from pyroneld.vehicle import VehicleParams

# Root-finding tolerance of the interval's ends, seen as a distance (m): 1e-6 s at 0.5 m/s.
DISTANCE_TOL_M = 1e-5


@pytest.mark.parametrize("side", ["left", "right"])
def test_the_miss_runs_from_the_leading_tyre_on_the_line_to_the_trailing_tyre_half_a_metre_past(
    side: str,
) -> None:
    sc = make_scenario(f"lane_change_{side}_missed")
    (miss,) = sc.marking_misses
    (change,) = sc.lane_changes
    # The crossed marking: the ego lane's left one for a left change, its right one otherwise.
    assert miss.marking == (change.from_lane if side == "left" else change.to_lane)
    start = sc.simulator.truth(0, miss.t_start)
    end = sc.simulator.truth(0, miss.t_end)
    assert start.lane_index == change.from_lane and end.lane_index == change.to_lane
    leading = start.dlc_left if side == "left" else start.dlc_right
    trailing = end.dlc_right if side == "left" else end.dlc_left
    assert leading == pytest.approx(0.0, abs=DISTANCE_TOL_M)
    assert trailing == pytest.approx(CROSSED_MISS_MARGIN_M, abs=DISTANCE_TOL_M)
    # The miss starts at the line crossing the scenario finds on its own.
    (crossing,) = sc.crossings
    assert crossing.side == side and crossing.t_cross == pytest.approx(miss.t_start, abs=1e-5)
    assert miss.t_start < change.t < miss.t_end


@pytest.mark.parametrize("side", ["left", "right"])
def test_only_the_crossed_marking_is_missed_and_only_within_the_interval(side: str) -> None:
    missed = make_scenario(f"lane_change_{side}_missed")
    seen = lane_change(
        side,
        missed_crossing=False,
        lateral_speed=MISSED_LANE_CHANGE_SPEED_MPS,
        after_s=MISSED_LANE_CHANGE_AFTER_S,
    )
    (miss,) = missed.marking_misses
    first = int(np.ceil(miss.t_start * missed.fps))
    back = miss.first_frame_after(missed.fps)
    residual = Nuisances().miss_gain * DEFAULT_PEAK * U8_SCALE
    for i in (first - 1, first, (first + back) // 2, back - 1, back):
        a, b = missed.frame(i), seen.frame(i)
        k = a.truth.map_markings.index(miss.marking)
        others = [j for j in range(4) if j != k]
        assert np.array_equal(a.maps[others], b.maps[others]), i
        if first <= i < back:
            assert a.maps[k].max() <= residual + 1 < 0.2 * b.maps[k].max(), i
        else:
            assert np.array_equal(a.maps[k], b.maps[k]), i


def test_first_frame_after_the_miss_by_hand() -> None:
    # 20 frames/s: frame i at i / 20 s; the miss ends at 2.01 s (frame 40.2) or exactly at
    # 2.0 s (frame 40, end exclusive: seen again).
    assert MarkingMiss(1, 1.0, 2.01).first_frame_after(20.0) == 41
    assert MarkingMiss(1, 1.0, 2.0).first_frame_after(20.0) == 40
    m = MarkingMiss(2, 1.0, 2.0)
    assert m.covers(1.0) and m.covers(1.999) and not m.covers(2.0) and not m.covers(0.99)


def test_a_lane_change_at_a_speed_where_the_centre_meets_the_line_on_the_event_grid() -> None:
    # At 0.7 m/s to the right the centre reaches the marking (d = -1.8 m) within rounding at a
    # time of the event grid; the event must still be found, at that time.
    sc = lane_change("right", lateral_speed=0.7)
    (change,) = sc.lane_changes
    assert sc.simulator.trajectory.profile.offset(change.t) == pytest.approx(-1.8, abs=1e-9)


def test_the_miss_needs_a_lane_to_cross_into_and_time_to_clear_it() -> None:
    sc = make_scenario("lane_keeping")
    traj, params = sc.simulator.trajectory, VehicleParams()
    with pytest.raises(ValueError, match="does not cross marking 1 to the left"):
        crossing_miss(traj, params, "left", sc.duration)
    edge = lane_change("left", seed=0)
    in_left_lane = replace(
        edge.simulator.trajectory,
        profile=replace(edge.simulator.trajectory.profile, d0=edge.simulator.road.lane_centre(0)),
    )
    with pytest.raises(ValueError, match="no lane to the left of lane 0"):
        crossing_miss(in_left_lane, params, "left", edge.duration)
    with pytest.raises(ValueError, match="side must be 'left' or 'right'"):
        crossing_miss(traj, params, "up", sc.duration)
    # lane_change_left crosses at 8.7 s and clears the line by 0.5 m at 11.4 s.
    with pytest.raises(ValueError, match="clear it by 0.5 m within 10.0 s"):
        crossing_miss(edge.simulator.trajectory, params, "left", 10.0)
    with pytest.raises(ValueError, match="margin must be >= 0 m"):
        crossing_miss(edge.simulator.trajectory, params, "left", edge.duration, margin=-0.1)
