"""The synthetic road's real-road stretches, and the LDW through them at low frame rates.

Intersections and crosswalks (markings end, stripes and clutter, markings resume offset), a
lane opening, a stop in traffic, and any scenario rendered at another frame rate. Oracles: the
road's own geometry (where paint is), the stop's speed profile integrated numerically, and the
simulator's truth.
"""

from __future__ import annotations

import numpy as np
import pytest

from ldw_demo.drive import segments_for
from pyroneld.synth.nuisances import MarkingGap, crosswalk_lines, lane_opening
from pyroneld.synth.road import Road, straight
from pyroneld.synth.scenarios import (
    INTERSECTION_LENGTH_M,
    INTERSECTION_S_M,
    INTERSECTION_SPEED_KMH,
    make_scenario,
    with_fps,
)
from pyroneld.synth.vehicle import Stop

from .conftest import run_drive

KMH = 1.0 / 3.6


def test_a_marking_gap_unpaints_only_its_stretch_and_markings() -> None:
    gap = MarkingGap(100.0, 140.0, (3,))
    s = np.array([99.0, 100.0, 120.0, 140.0, 141.0])
    assert gap.covers(3, s).tolist() == [False, True, True, True, False]
    assert not gap.covers(1, s).any()
    with pytest.raises(ValueError, match="end after it starts"):
        MarkingGap(5.0, 5.0)


def test_crosswalk_bars_span_the_road_at_their_pitch() -> None:
    road = Road(straight(500.0), n_lanes=3)
    bars = crosswalk_lines(road, 50.0)
    offsets = sorted(b.marking.offset for b in bars)
    assert len(bars) == 11  # 10.8 m of road at 1 m pitch
    assert np.allclose(np.diff(offsets), 1.0)
    assert all(b.marking.s_start == 50.0 and b.marking.s_end == 53.0 for b in bars)


def test_a_lane_opening_tapers_the_edge_out_by_one_lane() -> None:
    road = Road(straight(500.0), n_lanes=3)
    gap, (taper, outer) = lane_opening(road, 100.0, 60.0)
    edge = float(road.marking_offsets()[-1])
    assert gap.markings == (3,) and (gap.s_start, gap.s_end) == (100.0, 160.0)
    assert float(taper.marking.lateral(100.0)) == pytest.approx(edge)
    assert float(taper.marking.lateral(160.0)) == pytest.approx(edge - road.lane_width)
    assert outer.marking.offset == pytest.approx(edge - road.lane_width)


def test_a_stop_brakes_to_standstill_and_its_distance_is_the_integral() -> None:
    stop = Stop(2.0, 4.0, 20.0, 6.0)
    t = np.linspace(0.0, 40.0, 400001)
    f = np.array([stop.factor(x) for x in t[::1000]])
    assert f[0] == 1.0 and min(f) == 0.0 and f[-1] == 1.0
    dense = np.array([stop.factor(x) for x in t])
    lost_numeric = np.cumsum(1.0 - dense) * (t[1] - t[0])
    for x in (3.0, 6.0, 15.0, 28.0, 35.0):
        k = int(round(x / (t[1] - t[0])))
        assert stop.time_lost(x) == pytest.approx(lost_numeric[k], abs=1e-3)
    assert stop.time_lost(40.0) == pytest.approx(0.5 * 4.0 + 20.0 + 0.5 * 6.0)


@pytest.mark.parametrize("fps", [1.0, 5.0, 10.0])
def test_any_scenario_renders_at_another_frame_rate(fps: float) -> None:
    base = make_scenario("drift_left_0.5mps_100kmh")
    sc = with_fps(base, fps)
    assert sc.fps == fps
    assert sc.n_frames == int(np.floor(base.duration * fps + 1e-9)) + 1
    k = sc.n_frames // 2
    assert sc.truth(k).lateral_offset == pytest.approx(
        base.simulator.truth(0, k / fps).lateral_offset
    )
    assert [c.side for c in sc.crossings] == [c.side for c in base.crossings]
    with pytest.raises(ValueError, match="frame rate"):
        with_fps(base, 0.5)


@pytest.mark.parametrize("fps", [1.0, 5.0])
def test_through_an_intersection_no_warning_and_unavailable_without_markings(
    fps: float, tmp_path_factory: pytest.TempPathFactory
) -> None:
    result = run_drive(segments_for("intersection", 0, fps), tmp_path_factory.mktemp("x"))
    (s,) = result.segments
    assert s.warnings_issued == 0 and s.false_warnings == 0
    speed = INTERSECTION_SPEED_KMH * KMH
    # From the coasting limit after the last marking left the view (the camera sees from 2 m
    # ahead) until the vehicle is back on painted road, the LDW sends nothing as valid.
    t_dark = (INTERSECTION_S_M - 2.0) / speed + 0.6
    t_back = (INTERSECTION_S_M + INTERSECTION_LENGTH_M) / speed
    dark = [r for r in result.records if t_dark <= r.t <= t_back]
    assert dark
    assert all(r.quality_left == 0 and r.quality_right == 0 for r in dark)
    assert all(r.state == "UNAVAILABLE" for r in dark)
    # ... and it comes back on the resumed markings, 0.5 m off where it went in.
    after = [r for r in result.records if r.t > t_back + 3.0 and r.state == "ACTIVE"]
    assert after
    assert all(abs(r.offset - r.truth_offset) < 0.05 for r in after if r.offset is not None)


def test_a_lane_opening_gives_no_warning_at_5_hz(tmp_path_factory: pytest.TempPathFactory) -> None:
    result = run_drive(segments_for("lane_opening", 0, 5.0), tmp_path_factory.mktemp("o"))
    (s,) = result.segments
    assert s.warnings_issued == 0


def test_a_stop_in_traffic_is_standby_at_standstill(
    tmp_path_factory: pytest.TempPathFactory,
) -> None:
    result = run_drive(segments_for("stop_in_traffic", 0, 5.0), tmp_path_factory.mktemp("s"))
    (s,) = result.segments
    assert s.warnings_issued == 0
    still = [r for r in result.records if r.speed is not None and r.speed < 1.0]
    assert len(still) >= 5 * 19
    assert all(r.state == "STANDBY" for r in still)
    assert result.records[-1].state == "ACTIVE"
