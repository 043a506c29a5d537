"""Spec 2.3-2.5: fits, the curve test, outlier removal and point variance."""

from __future__ import annotations

import math

import numpy as np
import pytest

import pyroneld
from pyroneld import TrackerConfig, stages

V2 = TrackerConfig.preset("roneldv2")
RONELD = TrackerConfig.preset("roneld")


def test_fit_recovers_exact_line_with_any_weights() -> None:
    y = np.arange(0, 200, 11, dtype=np.float32)
    x = 0.7 * y + 12.0
    for w in (np.ones_like(y), np.linspace(0.1, 5.0, len(y), dtype=np.float32)):
        a, b = stages.fit_line(x, y, w)
        assert a == pytest.approx(0.7, abs=1e-5)
        assert b == pytest.approx(12.0, abs=1e-3)


def test_fit_is_weighted_least_squares() -> None:
    rng = np.random.default_rng(3)
    y = np.arange(20, dtype=np.float32) * 10
    x = (0.3 * y + 5 + rng.normal(0, 2, 20)).astype(np.float32)
    w = rng.uniform(0.2, 1.0, 20).astype(np.float32)
    # oracle: numpy's weighted polyfit minimises sum (sqrt(w) * residual)^2
    a_ref, b_ref = np.polyfit(y.astype(np.float64), x.astype(np.float64), 1, w=np.sqrt(w))
    a, b = stages.fit_line(x, y, w)
    assert a == pytest.approx(a_ref, rel=1e-4)
    assert b == pytest.approx(b_ref, abs=1e-2)


def test_fit_of_equal_rows_is_vertical_through_weighted_mean() -> None:
    a, b = stages.fit_line([10, 20], [5, 5], [1, 3])
    assert (a, b) == (0.0, pytest.approx(17.5))


def test_r2_population_moments_and_degenerate_cases() -> None:
    x = np.array([1, 2, 4, 3, 7], np.float32)
    y = np.array([0, 1, 2, 3, 4], np.float32)
    ref = np.corrcoef(x, y)[0, 1] ** 2
    assert stages.r2(x, y) == pytest.approx(ref, rel=1e-5)
    assert stages.r2([5, 5, 5], [0, 1, 2]) == 1.0  # var x = 0
    assert stages.r2([0, 1, 2], [3, 3, 3]) == 1.0  # var y = 0


def test_hesse_form_round_trip_and_convention() -> None:
    for a, b in [(0.0, 100.0), (0.9, -20.0), (-1.7, 500.0)]:
        r, theta = stages.line_to_hesse(a, b)
        assert -math.pi / 2 < theta < math.pi / 2
        # a point of the line satisfies x cos(theta) + y sin(theta) = r
        y = 37.0
        x = a * y + b
        assert x * math.cos(theta) + y * math.sin(theta) == pytest.approx(r, abs=1e-3)
        a2, b2 = stages.hesse_to_line(r, theta)
        assert (a2, b2) == (pytest.approx(a, abs=1e-5), pytest.approx(b, abs=1e-3))


def _parabola_maps(h: int = 200, w: int = 400) -> np.ndarray:
    """A lane leaning right that bends further right towards the top:
    x = 60 + 0.8 u + 0.004 u^2 with u = rows above the bottom (px)."""
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float64)
    u = h - 1 - yy
    centre = 60 + 0.8 * u + 0.004 * u**2
    img = 0.98 * np.exp(-0.5 * ((xx - centre) / 3.0) ** 2)
    return np.round(img * 255)[None].astype(np.uint8)


def test_curve_test_flags_a_parabola_and_keeps_its_points() -> None:
    m = _parabola_maps()
    _, raw = stages.threshold(m)
    pts = stages.extract_points(m, 0, raw)
    assert len(pts) >= 9
    r2_all = stages.r2(pts[:, 0], pts[:, 1])
    r2_low = stages.r2(pts[3:, 0], pts[3:, 1])
    assert r2_all < r2_low  # the condition of spec 2.3
    lane = stages.lane_build(m, 0, raw, RONELD)
    assert lane is not None and lane.is_curve
    assert lane.n_points == len(pts)  # curves keep every point (no outlier removal)


def test_exact_straight_lane_is_not_a_curve(maps_of, ridge) -> None:
    # a = 1: the ridge passes through integer pixels, so the points are exactly collinear
    m = maps_of([ridge(0, a=1.0, b=10.0)], h=200, w=300)
    _, raw = stages.threshold(m)
    lane = stages.lane_build(m, 0, raw, RONELD)
    assert lane is not None and not lane.is_curve


@pytest.mark.parametrize("top", [0, 60, 120, 150, 160])
def test_outlier_removal_count(maps_of, ridge, top: int) -> None:
    m = maps_of([ridge(0, a=1.0, b=10.0, top=top)], h=200, w=300)
    _, raw = stages.threshold(m)
    n = len(stages.extract_points(m, 0, raw))
    lane = stages.lane_build(m, 0, raw, RONELD)
    if n <= 3:
        assert lane is None  # lanes of 3 points or fewer are discarded
        return
    expected = n - min(int(0.2 * n) + 1, n - 3)
    assert lane is not None and lane.n_points == expected


def test_outlier_removal_drops_the_farthest_points(maps_of, ridge) -> None:
    # H = 100: blocks of 5 rows, a point every 6 rows; W = 300: window +- 75 columns
    m = maps_of([ridge(0, a=1.0, b=100.0, sigma=1.0)], h=100, w=300)
    # brighter than the ridge (250): the maxima of block rows 30..34 and 60..64, inside
    # the windows [49, 199) and [79, 229) there (and below the top three points, so the
    # lane stays straight for the curve test)
    m[0, 32, 180] = 255
    m[0, 62, 200] = 255
    _, raw = stages.threshold(m)
    pts = stages.extract_points(m, 0, raw)
    assert len(pts) == 17
    assert {(180, 32), (200, 62)} <= {tuple(p) for p in pts[:, :2].astype(int).tolist()}
    lane = stages.lane_build(m, 0, raw, RONELD)
    assert lane is not None
    assert lane.n_points == 17 - (int(0.2 * 17) + 1)
    kept = {tuple(p) for p in lane.points.astype(int).tolist()}
    assert (180, 32) not in kept and (200, 62) not in kept
    # every kept point lies on the true line x = y + 100
    np.testing.assert_allclose(lane.points[:, 0], lane.points[:, 1] + 100.0)
    assert lane.a == pytest.approx(1.0, abs=1e-4)


@pytest.mark.parametrize("angle_deg", [0.0, 15.0, 30.0, 45.0])
@pytest.mark.parametrize("sigma", [2.0, 4.0, 6.0])
def test_sigma_of_a_gaussian_ridge_within_3_5_percent(
    maps_of, ridge, angle_deg: float, sigma: float
) -> None:
    a = math.tan(math.radians(angle_deg))  # lane direction (a, 1) in (x, y)
    h, w = 200, 400
    r = ridge(0, a=a, b=150.0, sigma=sigma, peak=0.95)
    maps = maps_of([r], h=h, w=w, dtype=np.float32)
    norm = math.hypot(1.0, a)
    nx, ny = 1.0 / norm, -a / norm
    for y in (40.0, 100.0, 160.0):
        x = round(a * y + 150.0)
        _, _, _, s = stages.point_sigma(maps, 0, float(x), y, nx, ny, limit=30.0, move=False)
        # measured worst over this grid: 1.13 % (the linear interpolation of the crossing)
        assert s == pytest.approx(sigma, rel=0.035), (angle_deg, sigma, y)


def test_hill_climb_moves_a_point_to_the_ridge(maps_of, ridge) -> None:
    r = ridge(0, a=0.0, b=100.0, sigma=4.0, peak=0.9)
    maps = maps_of([r], h=100, w=200, dtype=np.float32)
    x, y, c, s = stages.point_sigma(maps, 0, 95.0, 50.0, 1.0, 0.0, limit=20.0, subpixel=False)
    assert (x, y) == (100.0, 50.0)  # moved 5 px along the normal onto the ridge
    assert c == pytest.approx(0.9, abs=1e-6)  # its confidence becomes c_d
    # without moving, the point stays and keeps its confidence
    x0, y0, _, _ = stages.point_sigma(maps, 0, 95.0, 50.0, 1.0, 0.0, limit=20.0, move=False)
    assert (x0, y0) == (95.0, 50.0)


def test_subpixel_refinement_finds_an_off_grid_ridge(maps_of, ridge) -> None:
    r = ridge(0, a=0.0, b=100.3, sigma=3.0, peak=0.9)
    maps = maps_of([r], h=60, w=200, dtype=np.float32)
    x, _, _, s_sub = stages.point_sigma(maps, 0, 97.0, 30.0, 1.0, 0.0, limit=20.0, subpixel=True)
    assert x == pytest.approx(100.3, abs=0.05)  # a Gaussian is exact for the log-parabola
    _, _, _, s_int = stages.point_sigma(maps, 0, 97.0, 30.0, 1.0, 0.0, limit=20.0, subpixel=False)
    assert s_sub == s_int  # refinement does not change sigma


def test_walk_records_the_distance_reached_at_the_limit(maps_of, ridge) -> None:
    wide = ridge(0, a=0.0, b=100.0, sigma=40.0, peak=0.9)
    maps = maps_of([wide], h=60, w=200, dtype=np.float32)
    _, _, _, s = stages.point_sigma(maps, 0, 100.0, 30.0, 1.0, 0.0, limit=6.0, move=False)
    assert s == 6.0
    # at the image edge the walk stops at the last pixel: 3 px to the left, limit to the right
    _, _, _, s_edge = stages.point_sigma(maps, 0, 3.0, 30.0, 1.0, 0.0, limit=6.0, move=False)
    assert s_edge == pytest.approx((3.0 + 6.0) / 2)


def test_v2_lane_fit_uses_sigma_weights(maps_of, ridge) -> None:
    # lower half of the lane sharp, upper half blurred and offset: the sigma-weighted fit
    # follows the sharp points more closely than the confidence-weighted one
    h, w = 200, 300
    sharp = ridge(0, a=0.0, b=150.0, sigma=2.0, peak=0.95)
    img = maps_of([sharp], h=h, w=w, dtype=np.float32)
    blurred = maps_of([ridge(0, a=0.0, b=154.0, sigma=8.0, peak=0.95)], h=h, w=w, dtype=np.float32)
    img[0, :100] = blurred[0, :100]
    _, raw = stages.threshold(img)
    lane_v2 = stages.lane_build(img, 0, raw, V2.replace(use_subpixel=False))
    lane_conf = stages.lane_build(img, 0, raw, V2.replace(use_variance=False))
    assert lane_v2 is not None and lane_conf is not None
    err_v2 = abs(lane_v2.x_at(150.0) - 150.0)
    err_conf = abs(lane_conf.x_at(150.0) - 150.0)
    assert err_v2 < err_conf


def test_hesse_to_line_is_accurate_over_the_lane_angle_range() -> None:
    # libroneld's own sin/cos (no libm argument reduction): compare with numpy
    for theta in np.linspace(-1.5, 1.5, 301):
        a, b = stages.hesse_to_line(100.0, float(theta))
        t32 = float(np.float32(theta))
        assert a == pytest.approx(-math.tan(t32), rel=2e-6, abs=1e-6)
        assert b == pytest.approx(100.0 / math.cos(t32), rel=2e-6)


@pytest.mark.parametrize("angle_deg", [0.0, 20.0, 40.0, 60.0])
def test_row_walk_recovers_sigma_along_the_normal(maps_of, ridge, angle_deg: float) -> None:
    # walking along the row, distances are converted to the normal: the same sigma
    a = math.tan(math.radians(angle_deg))
    maps = maps_of([ridge(0, a=a, b=150.0, sigma=3.0, peak=0.95)], h=200, w=400, dtype=np.float32)
    norm = math.hypot(1.0, a)
    for y in (60.0, 140.0):
        x = round(a * y + 150.0)
        _, _, _, s = stages.point_sigma(
            maps, 0, float(x), y, 1.0 / norm, -a / norm, limit=30.0, move=False, rows=True
        )
        # measured worst over this grid: 0.75 %
        assert s == pytest.approx(3.0, rel=0.025), (angle_deg, y)


def test_row_walk_is_immune_to_fading_along_the_lane(maps_of, ridge) -> None:
    # a 45-degree lane whose confidence fades upwards (perspective, or the network's border
    # filter): walking along the normal climbs the fade and leaves the point's row; walking
    # along the row finds the ridge centre on the same row
    h, w = 120, 300
    a = 1.0
    maps = maps_of([ridge(0, a=a, b=40.0, sigma=3.0, peak=1.0)], h=h, w=w, dtype=np.float32)
    fade = np.linspace(0.3, 1.0, h, dtype=np.float32)[:, None]  # brighter downwards
    maps[0] *= fade
    y = 60.0
    x_true = a * y + 40.0
    n = (1 / math.sqrt(2.0), -1 / math.sqrt(2.0))
    x_row, y_row, _, _ = stages.point_sigma(maps, 0, x_true + 2.0, y, *n, limit=20.0, rows=True)
    x_nrm, y_nrm, _, _ = stages.point_sigma(maps, 0, x_true + 2.0, y, *n, limit=20.0, rows=False)
    assert y_row == y and x_row == pytest.approx(x_true, abs=0.1)
    assert y_nrm != y  # moved along the normal, so off the row it started on


def test_row_walk_option_of_the_tracker(ego_frame) -> None:
    maps = ego_frame()[0]
    assert pyroneld.Tracker().config.use_row_walk is False  # the paper's walk by default
    r = pyroneld.Tracker(use_row_walk=True).update(maps)
    # points stay on the rows the extraction found them on
    assert np.all(r.left.points[:, 1] == np.round(r.left.points[:, 1]))
