"""Spec 2.10-2.12: ego lane selection, curve-mode hysteresis, output extent, polylines."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

import pyroneld
from pyroneld import stages

H, W = 120, 320


def _four_lanes(maps_of, ridge, **overrides):
    """Far-left, ego-left, ego-right and far-right lanes meeting near the horizon."""
    bottoms = {0: 40.0, 1: 130.0, 2: 190.0, 3: 280.0}
    lanes = []
    for k, xb in bottoms.items():
        a = (160.0 - xb) / (H - 1)  # all lines pass through (160, 0)
        a = -a if k in overrides.get("flip", ()) else a
        lanes.append(ridge(k, a=-a, b=xb + a * (H - 1)))
    return maps_of(lanes, h=H, w=W)


def test_ego_lanes_are_the_highest_weight_lanes_on_each_side(maps_of, ridge) -> None:
    r = pyroneld.Tracker().update(_four_lanes(maps_of, ridge))
    assert (r.left.map_index, r.right.map_index) == (1, 2)  # psi = e^2 on the ego maps
    assert r.left.x_at(H - 1) < 0.5 * W < r.right.x_at(H - 1)
    # without the ego factor, the lane with the larger weight wins on each side
    t = pyroneld.Tracker(ego_maps=(None, None))
    r = t.update(_four_lanes(maps_of, ridge))
    tracks = t.tracks
    left = [tr for tr in tracks if tr.x_at(H - 1) < 0.5 * W]
    right = [tr for tr in tracks if tr.x_at(H - 1) > 0.5 * W]
    assert r.left.track_id == max(left, key=lambda tr: tr.weight).track_id
    assert r.right.track_id == max(right, key=lambda tr: tr.weight).track_id


def test_lean_test_rejects_lanes_leaning_the_wrong_way(maps_of, ridge) -> None:
    # ego-left lane that leans left going up (top x < bottom x): not an ego-left lane
    wrong = ridge(1, a=0.5, b=100.0)  # x grows downwards: leans left going up
    right = ridge(2, a=-0.0, b=250.0)
    r = pyroneld.Tracker().update(maps_of([wrong, right], h=H, w=W))
    assert r.left is None
    assert r.right is not None and r.right.map_index == 2  # vertical: top x == bottom x


def test_center_ratio_moves_the_dividing_line(maps_of, ridge) -> None:
    maps = maps_of([ridge(1, a=-0.5, b=150.0 + 0.5 * (H - 1))], h=H, w=W)  # bottom x = 150
    assert pyroneld.Tracker().update(maps).left is not None  # 150 < 160
    assert pyroneld.Tracker(center_ratio=0.4).update(maps).left is None  # 150 > 128


def _straight_frame(maps_of, ridge) -> np.ndarray:
    # a = +-1 through integer pixels: exactly collinear points, never a curve
    return maps_of([ridge(1, a=-1.0, b=259.0), ridge(2, a=1.0, b=61.0)], h=H, w=W)


def test_curve_mode_turns_on_and_off_with_hysteresis(maps_of, ridge, curve_frame) -> None:
    t = pyroneld.Tracker()
    curve, straight = curve_frame(H, W), _straight_frame(maps_of, ridge)
    modes = []
    for frame in range(1, 21):
        r = t.update(curve if frame <= 10 else straight)
        n_curves = sum(lane.is_curve for lane in r.ego_lanes if lane is not None)
        assert n_curves == (2 if frame <= 10 else 0)
        modes.append(r.curve_mode)
    # the sum of curve lanes over the last 10 frames: 2 per frame up to frame 10, then
    # 18, 16, ... : on at >= 15 (frame 8), off at <= 10 (frame 15)
    expected = [False] * 7 + [True] * 7 + [False] * 6
    assert modes == expected


def test_curve_mode_draws_lanes_of_more_than_nine_points_as_curves(
    maps_of, ridge, curve_frame
) -> None:
    t = pyroneld.Tracker()
    curve = curve_frame(H, W)
    for _ in range(8):
        r = t.update(curve)
    assert r.curve_mode
    lane = r.left
    assert lane.n_points >= 10 and lane.drawn_as_curve
    # drawn between its own top and bottom points, through them (PCHIP, as scipy's)
    assert (lane.top_y, lane.bottom_y) == (lane.points[0, 1], lane.points[-1, 1])
    poly = lane.polyline(row_step=2.0)
    assert poly[0, 1] == lane.bottom_y and poly[-1, 1] == lane.top_y
    ref = PchipInterpolator(lane.points[:, 1].astype(np.float64), lane.points[:, 0])
    np.testing.assert_allclose(poly[:, 0], ref(poly[:, 1]), atol=2e-3)


def test_output_extent_runs_to_the_higher_top_point(maps_of, ridge) -> None:
    # a = +-1 through integer pixels: each block's maximum is its first row
    left = ridge(1, a=-1.0, b=259.0, top=30)
    right = ridge(2, a=1.0, b=61.0, top=50)
    maps = maps_of([left, right], h=H, w=W)
    r = pyroneld.Tracker(preset="roneld").update(maps)  # RONELD does not move points
    assert (r.left.points[0, 1], r.right.points[0, 1]) == (30.0, 50.0)
    for lane in r.ego_lanes:
        assert (lane.top_y, lane.bottom_y) == (30.0, H - 1.0)  # the same row for both lanes
        poly = lane.polyline()
        assert poly[0, 1] == H - 1 and poly[-1, 1] == 30.0  # bottom to top
        np.testing.assert_allclose(poly[:, 0], lane.a * poly[:, 1] + lane.b, rtol=1e-6)
        assert np.all(np.diff(poly[:, 1]) < 0)
        assert np.all(np.abs(np.diff(poly[:-1, 1]) + 5.0) < 1e-4)  # every 5 rows
    # lane_ratio: lanes are drawn at least up to the horizon, H * (1 - 0.75) = row 30,
    # even when their points start lower (row 70 here)
    low = maps_of([ridge(1, a=-1.0, b=259.0, top=70), ridge(2, a=1.0, b=61.0, top=70)], h=H, w=W)
    r = pyroneld.Tracker(preset="roneld", lane_ratio=0.75).update(low)
    assert r.left.points[0, 1] == 70.0
    assert r.left.top_y == pytest.approx(H * 0.25) == r.right.top_y


def test_polyline_row_step_and_bad_arguments(ego_frame) -> None:
    r = pyroneld.Tracker().update(ego_frame()[0])
    lane = r.left
    span = lane.bottom_y - lane.top_y
    poly = lane.polyline(row_step=1.0)
    assert len(poly) == int(span) + 1 + (span != int(span))
    with pytest.raises(pyroneld.InvalidInputError, match="row_step"):
        lane.polyline(row_step=0.0)
    with pytest.raises(pyroneld.InvalidInputError, match="out of range"):
        lane.polyline(row_step=float("inf"))  # reaches the C check: RONELD_ERR_ARG


def test_stage_lane_build_equals_the_tracker_detection(ego_frame) -> None:
    maps = ego_frame()[0]
    _, raw = stages.threshold(maps)
    r = pyroneld.Tracker().update(maps)
    det = stages.lane_build(maps, 1, raw, pyroneld.TrackerConfig.preset())
    assert det.a == pytest.approx(r.left.a, abs=1e-5)
    assert det.weight == pytest.approx(r.left.weight / 0.5, rel=1e-6)  # new lane: alpha * w_f
