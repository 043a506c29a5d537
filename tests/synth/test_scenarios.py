"""Named scenarios: the list, determinism per seed, the events they expose, bad names."""

from __future__ import annotations

import numpy as np
import pytest

from pyroneld.synth import make_scenario, scenario_names
from pyroneld.synth.scenarios import DRIFT_RATES_MPS, DRIFT_SPEEDS_KMH

REQUIRED = [
    "lane_keeping",
    "curve_r600_drift_left",
    "curve_r1200_drift_right",
    "lane_change_left",
    "lane_change_right",
    "below_speed_gate",
    "night",
    "roadworks",
    "occlusion",
    "noisy",
    "unfamiliar_road",
]


def test_every_issue_scenario_is_named() -> None:
    names = scenario_names()
    for name in REQUIRED:
        assert name in names
    for side in ("left", "right"):
        for speed in DRIFT_SPEEDS_KMH:
            for rate in DRIFT_RATES_MPS:
                assert f"drift_{side}_{rate:g}mps_{speed:g}kmh" in names


@pytest.mark.parametrize("name", ["noisy", "unfamiliar_road", "occlusion", "roadworks"])
def test_same_seed_same_frames_in_any_order(name: str) -> None:
    a, b = make_scenario(name, seed=7), make_scenario(name, seed=7)
    frames = [0, 55, 13]
    first = [a.maps(i) for i in frames]
    second = [b.maps(i) for i in reversed(frames)][::-1]
    for x, y in zip(first, second, strict=True):
        assert np.array_equal(x, y)
    assert a.to_dict() == b.to_dict()


def test_other_seed_other_frames() -> None:
    a, b = make_scenario("noisy", seed=1), make_scenario("noisy", seed=2)
    assert not np.array_equal(a.maps(10), b.maps(10))


def test_clean_scenario_frames_are_the_same_for_any_seed_but_the_dash_phase() -> None:
    # The seed moves only the dash phase and weaving phase of a clean drift; the crossing is
    # scripted, so it happens at the same time for every seed.
    a, b = (
        make_scenario("drift_left_0.5mps_100kmh", 1),
        make_scenario("drift_left_0.5mps_100kmh", 2),
    )
    assert a.crossings[0].t_cross == pytest.approx(b.crossings[0].t_cross, abs=1e-6)


@pytest.mark.parametrize(
    "name", ["drift_right_0.3mps_72kmh", "curve_r600_drift_left", "below_speed_gate"]
)
def test_departures_are_exposed_with_time_rate_and_speed(name: str) -> None:
    sc = make_scenario(name)
    assert sc.departures
    for dep in sc.departures:
        assert 0.0 < dep.t_start < dep.t_cross < sc.duration
        assert 0.1 <= dep.rate <= 0.8
        assert 0 < dep.frame < sc.n_frames
    assert sc.dt == pytest.approx(1.0 / sc.fps)
    meta = sc.to_dict()
    assert meta["crossings"][0]["t_cross"] == sc.crossings[0].t_cross


def test_curve_scenarios_are_on_their_radius_at_the_crossing() -> None:
    for name, radius, sign in (
        ("curve_r600_drift_right", 600.0, 1.0),
        ("curve_r1200_drift_left", 1200.0, -1.0),
    ):
        c = make_scenario(name).crossings[0]
        assert c.curvature == pytest.approx(sign / radius, rel=1e-6)


def test_below_the_speed_gate_is_slow_and_lane_keeping_never_crosses() -> None:
    slow = make_scenario("below_speed_gate")
    assert all(d.speed < 60.0 / 3.6 for d in slow.departures)
    assert make_scenario("lane_keeping").crossings == ()


def test_unknown_scenario_names_the_known_ones() -> None:
    with pytest.raises(ValueError, match="unknown scenario 'highway'.*lane_keeping"):
        make_scenario("highway")


def test_frame_index_out_of_range() -> None:
    sc = make_scenario("lane_keeping")
    with pytest.raises(IndexError, match="outside 0.."):
        sc.frame(sc.n_frames)
