"""Ground truth is self-consistent and agrees with the trajectory it came from."""

from __future__ import annotations

import numpy as np
import pytest

from pyroneld.synth import make_scenario
from pyroneld.synth.scenarios import drift
from pyroneld.synth.truth import FrameTruth

SCENARIOS = ["drift_left_0.5mps_100kmh", "curve_r600_drift_right", "lane_change_right", "night"]
# Rate of departure vs -d(DLC)/dt by central differences over one frame (50 ms): the
# difference is the tyre edge's turn about the axle centre (track / 2 * sin(heading) *
# heading rate, under 2 mm/s here) plus the differencing error (under 1 mm/s).
RATE_TOL_MPS = 5e-3


def _truths(name: str, step: int = 1) -> list[FrameTruth]:
    sc = make_scenario(name)
    return [sc.truth(i) for i in range(0, sc.n_frames, step)]


@pytest.mark.parametrize("name", SCENARIOS)
def test_offset_distances_and_track_width_add_up_to_the_lane(name: str) -> None:
    for tr in _truths(name, step=3):
        across = tr.track_width * np.cos(tr.heading)
        assert tr.dlc_left + tr.dlc_right + across == pytest.approx(tr.lane_width_inner, abs=1e-9)
        # Equal marking widths: the offset is half the difference of the two distances.
        assert tr.lateral_offset == pytest.approx((tr.dlc_right - tr.dlc_left) / 2.0, abs=1e-9)
        assert tr.lane_width == pytest.approx(3.6)
        assert tr.lane_width_inner == pytest.approx(3.6 - 0.15)


@pytest.mark.parametrize("name", SCENARIOS)
def test_rate_of_departure_is_the_derivative_of_the_distance_to_line(name: str) -> None:
    sc = make_scenario(name)
    tr = [sc.truth(i) for i in range(sc.n_frames)]
    checked = 0
    for i in range(1, len(tr) - 1):
        a, b, c = tr[i - 1], tr[i], tr[i + 1]
        if not a.lane_index == b.lane_index == c.lane_index:
            continue  # the distances refer to another lane's markings across a lane change
        dt = c.t - a.t
        assert -(c.dlc_left - a.dlc_left) / dt == pytest.approx(
            b.departure_rate_left, abs=RATE_TOL_MPS
        )
        assert -(c.dlc_right - a.dlc_right) / dt == pytest.approx(
            b.departure_rate_right, abs=RATE_TOL_MPS
        )
        checked += 1
    assert checked > 0.9 * len(tr)


@pytest.mark.parametrize(("side", "rate", "speed"), [("left", 0.1, 72.0), ("right", 0.8, 100.0)])
def test_crossing_happens_at_zero_distance_at_the_scripted_rate(
    side: str, rate: float, speed: float
) -> None:
    sc = drift(side, rate, speed)
    assert len(sc.crossings) == 1 and sc.departures == sc.crossings
    c = sc.crossings[0]
    assert c.side == side and not c.intentional
    assert c.rate == pytest.approx(rate, rel=1e-9)
    assert c.speed == pytest.approx(speed / 3.6, rel=1e-3)
    at = sc.simulator.truth(0, c.t_cross)
    dlc = at.dlc_left if side == "left" else at.dlc_right
    assert dlc == pytest.approx(0.0, abs=1e-5)
    # The first frame at or past the line, and the one before it.
    before, first = sc.truth(c.frame - 1), sc.truth(c.frame)
    key = "dlc_left" if side == "left" else "dlc_right"
    assert getattr(before, key) > 0.0 >= getattr(first, key)
    assert c.t_start == pytest.approx(3.0, abs=sc.dt)


def test_lane_change_is_an_intentional_crossing_and_moves_the_lane_index() -> None:
    sc = make_scenario("lane_change_left")
    assert len(sc.lane_changes) == 1 and sc.departures == ()
    assert all(c.intentional for c in sc.crossings)
    ch = sc.lane_changes[0]
    assert (ch.from_lane, ch.to_lane) == (1, 0)
    assert sc.truth(ch.frame - 1).lane_index == 1 and sc.truth(ch.frame).lane_index == 0
    assert sc.truth(ch.frame).turn_signal.value == "left"


def test_image_lanes_are_the_markings_projected_by_the_camera() -> None:
    sc = make_scenario("lane_keeping")
    tr = sc.truth(0)
    cam = sc.camera
    assert len(tr.lanes) == 4 and tr.ego_left is tr.lanes[1] and tr.ego_right is tr.lanes[2]
    # Back-project the ego polylines: on a straight road they lie on lines at the markings'
    # lateral offsets from the vehicle, turned by its heading: x sin(h) + y cos(h) = offset
    # (CULane rows every 10 px, from the bottom edge up).
    assert tr.heading != 0.0
    for poly, lateral in ((tr.ego_left, 1.8), (tr.ego_right, -1.8)):
        assert poly[0, 1] == cam.height and np.all(np.diff(poly[:, 1]) == -10.0)
        gx, gy = cam.image_to_ground(poly[:, 0], poly[:, 1])
        across = gx * np.sin(tr.heading) + gy * np.cos(tr.heading)
        assert across == pytest.approx(lateral - tr.lateral_offset, abs=1e-3)


def test_truth_round_trips_through_its_dict() -> None:
    tr = make_scenario("curve_r1200_drift_left").truth(40)
    back = FrameTruth.from_dict(tr.to_dict())
    assert back.dlc_left == tr.dlc_left and back.turn_signal is tr.turn_signal
    assert np.allclose(back.ego_left, tr.ego_left, atol=5e-4)
