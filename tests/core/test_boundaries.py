"""Boundary, tie and non-default tests of the decisions in the spec and docs/ALGORITHM.md.

Every expected value here is worked out by hand from the rule (or is an exact edge built on
purpose); none comes from the library's stage functions. Maps are hand-made: single 8-bit
dots where the exact positions matter (the RONELD preset does not move points, so the lanes'
points are the dots), Gaussian ridges where sigma matters. Only the public API is used.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import pyroneld
from pyroneld import stages

H, W = 200, 320  # block height H / 20 = 10 rows, so points are 11 rows apart
STEP = 11


def blank(h: int = H, w: int = W, k: int = 4) -> np.ndarray:
    return np.zeros((k, h, w), np.uint8)


def put(maps: np.ndarray, m: int, xy, value: int = 255) -> np.ndarray:
    for x, y in xy:
        maps[m, y, x] = value
    return maps


def ridge(maps: np.ndarray, m: int, x_of_y, sigma: float, peak: float = 0.95, top: int = 0):
    """A ridge of horizontal Gaussian profile (std ``sigma`` px) centred on x_of_y(y)."""
    h, w = maps.shape[1:]
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float64)
    img = peak * np.exp(-0.5 * ((xx - x_of_y(yy)) / sigma) ** 2)
    img[:top] = 0.0
    maps[m] = np.maximum(maps[m], np.round(img * 255.0).astype(np.uint8))
    return maps


def track_rows(lane: pyroneld.Lane) -> list[float]:
    return [float(y) for y in lane.points[:, 1]]


def roneld(**knobs) -> pyroneld.Tracker:
    return pyroneld.Tracker(preset="roneld", **knobs)


# ---------------------------------------------------------------------------- 2.1, 2.2
def test_row_test_takes_a_value_equal_to_the_threshold() -> None:
    """T = 255 // 3 = 85: dots of exactly 85 are lane points, dots of 84 are not."""
    dots = [(100, y) for y in range(0, 5 * STEP, STEP)]
    for value, expect_lane in ((85, True), (84, False)):
        maps = put(blank(), 0, dots, value)
        maps[3, 150, 300] = 255  # sets the maximum; a single dot is no lane
        tracker = roneld()
        tracker.update(maps)
        assert (len(tracker.tracks) == 1) is expect_lane, value


def test_threshold_is_at_least_one() -> None:
    """max = 2 gives 2 // 3 = 0, raised to 1: only the dots are points, not the zero rows."""
    rows = [0, 50, 100, 150, 190]
    maps = put(blank(), 0, [(100, y) for y in rows], 1)
    maps[3, 10, 300] = 2
    tracker = roneld()
    tracker.update(maps)
    (lane,) = tracker.tracks
    # 5 points, trunc(0.2 * 5) + 1 = 2 dropped: all on the line, ties drop the later ones
    assert track_rows(lane) == [0.0, 50.0, 100.0]


def test_block_maximum_ties_go_to_the_first_in_row_major_order() -> None:
    """Two 255 pixels in the first block: the one in the earlier row is the point."""
    maps = put(blank(), 0, [(100, 2), (90, 5)])
    put(maps, 0, [(100, y) for y in range(STEP, 6 * STEP, STEP)])
    tracker = roneld()
    tracker.update(maps)
    (lane,) = tracker.tracks
    assert tuple(lane.points[0]) == (100.0, 2.0)


# ---------------------------------------------------------------------------- 2.3
def test_outlier_ties_drop_the_later_point() -> None:
    """x = 100, 102, 102, 100 on four rows: the fit is x = 101 and all residuals are 1; one
    point goes (trunc(0.8) + 1 = 1) and the tie drops the later one, the bottom point."""
    rows = [0, STEP, 2 * STEP, 3 * STEP]
    maps = put(blank(), 0, list(zip([100, 102, 102, 100], rows, strict=True)))
    tracker = roneld()
    tracker.update(maps)
    (lane,) = tracker.tracks
    assert track_rows(lane) == [0.0, 11.0, 22.0]
    # refit over (100, 0), (102, 11), (102, 22): a = 22 / 242 = 1/11, b = 304/3 - 1 = 301/3
    assert lane.a == pytest.approx(1.0 / 11.0, abs=1e-6)
    assert lane.b == pytest.approx(301.0 / 3.0, abs=1e-4)


def _curve_test_dots(n: int) -> list[tuple[int, int]]:
    # the top three points off to the right, the others on x = 100 (var x = 0 there)
    xs = [130, 120, 110] + [100] * (n - 3)
    return [(x, i * STEP) for i, x in enumerate(xs)]


def test_nine_points_with_a_constant_x_below_the_top_three_make_a_curve() -> None:
    """n = 9 >= 9, r^2 of all points < 1, r^2 without the top three = 1 (var x = 0): a curve."""
    tracker = roneld()
    tracker.update(put(blank(), 0, _curve_test_dots(9)))
    (lane,) = tracker.tracks
    assert lane.n_points == 9
    assert lane.is_curve


def test_eight_points_never_make_a_curve() -> None:
    tracker = roneld()
    tracker.update(put(blank(), 0, _curve_test_dots(8)))
    (lane,) = tracker.tracks
    assert not lane.is_curve


# ---------------------------------------------------------------------------- 2.5
def _vertical_ridge_sigma(sigma_px: float, **knobs) -> float:
    h, w = 351, 976
    # from row 5: a walk from a point on row 0 leaves the image at once when the fitted
    # line is not exactly vertical (the 8-bit plateau of a wide ridge tilts it slightly)
    maps = ridge(blank(h, w), 0, lambda y: 400.0 + 0.0 * y, sigma_px, top=5)
    tracker = pyroneld.Tracker(**knobs)
    tracker.update(maps)
    (lane,) = tracker.tracks
    return lane.sigma


def test_variance_search_limit_is_w_over_32() -> None:
    """W = 976: the limit is 30 px (not H / 32 = 10 px), so a 14 px ridge measures ~14 px."""
    assert 13.0 < _vertical_ridge_sigma(14.0) < 15.0


def test_a_walk_that_reaches_the_limit_records_the_limit() -> None:
    """limit = 976 / 64 = 15.25 -> 15 unit steps; a 25 px ridge is still at 0.84 of its peak
    there on both sides, so every point's sigma is the limit, 15 px exactly."""
    assert _vertical_ridge_sigma(25.0, search_limit_ratio=1.0 / 64.0) == pytest.approx(
        15.0, abs=1e-3
    )


@pytest.mark.parametrize("nx", [1.0, -1.0])
def test_the_hill_climb_stops_at_the_search_limit(nx: float) -> None:
    """Spec 2.5: the point moves to a higher sample only within the search limit of where it
    was. On a ramp rising to the right (50 + 2x, peak at the map edge x = 99) a point at
    x = 20 with limit 10 climbs to x = 30 and stops there, whichever way the normal points;
    both sides then reach the limit (sigma = 10)."""
    maps = np.zeros((1, 20, 100), np.uint8)
    maps[0] = (50 + 2 * np.arange(100)).astype(np.uint8)[None, :]
    x, y, conf, sigma = stages.point_sigma(
        maps, 0, 20.0, 10.0, nx, 0.0, 10.0, move=True, subpixel=False
    )
    assert (x, y) == (30.0, 10.0)
    assert conf == pytest.approx(110.0 / 255.0, abs=1e-6)
    assert sigma == pytest.approx(10.0, abs=1e-6)


def test_points_stay_ordered_by_row_after_the_walk_moves_one_past_others() -> None:
    """Spec 2.5 with the paper's walk along the normal (use_row_walk False, the default):
    a point's move changes its row, and the lane keeps its points ordered top to bottom,
    its extent their first and last rows.

    H = 60: blocks of 3 rows, a point every 4 rows on the line x = 200 + y (a = 1, so the
    normal is (1, -1) / sqrt 2); W = 640: search limit W / 32 = 20 px. Rows 4, 16 and 28 are
    shifted 2 px so that outlier removal (int(0.2 * 11) + 1 = 3 points) drops those and keeps
    the bottom point (240, 40) on the line. That point is dim (0.5), and a ramp rising from it
    along the normal (0.5 + 0.02 u, u <= 21 px, still below the ridge's 0.95 so it never
    changes a row maximum) makes it climb to the limit: 20 px along the normal is 14.1 rows
    up, to row 25.9 (26.2 after the sub-pixel step of at most half a sample), past the points
    of rows 36 and 32."""
    h, w = 60, 640
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float64)
    centre = 200.0 + yy
    centre[[4, 16, 28]] += 2.0
    img = 0.95 * np.exp(-0.5 * ((xx - centre) / 2.0) ** 2)
    img[41:] = 0.0
    img[40] *= 0.5 / 0.95
    u = ((xx - 240.0) - (yy - 40.0)) / math.sqrt(2.0)
    v = ((xx - 240.0) + (yy - 40.0)) / math.sqrt(2.0)
    on = (u > 0.0) & (u <= 21.0) & (np.abs(v) <= 1.5) & (yy < 40.0)
    img[on] = np.maximum(img[on], 0.5 + 0.02 * u[on])
    maps = np.round(img * 255.0).astype(np.uint8)[None]
    _, raw = stages.threshold(maps)
    pts = stages.extract_points(maps, 0, raw)
    assert pts[:, 1].tolist() == [float(4 * i) for i in range(11)]
    assert tuple(pts[-1, :2]) == (240.0, 40.0)
    cfg = pyroneld.TrackerConfig.preset("roneldv2")
    assert cfg.use_row_walk is False and cfg.use_variance
    lane = stages.lane_build(maps, 0, raw, cfg)
    assert lane is not None
    rows = track_rows(lane)
    assert rows == sorted(rows)
    moved = [i for i, y in enumerate(rows) if y != int(y)]
    assert len(moved) == 1
    (mx, my) = lane.points[moved[0], :2]
    limit_row = 40.0 - 20.0 / math.sqrt(2.0)
    assert limit_row - 1e-3 <= my <= limit_row + 0.5 / math.sqrt(2.0) + 1e-3
    assert mx == pytest.approx(240.0 + (40.0 - my), abs=1e-3)  # along the normal
    assert [y for y in rows if y > my] == [32.0, 36.0]
    assert lane.top_y == rows[0] == 0.0
    assert lane.bottom_y == rows[-1] == 36.0


# ---------------------------------------------------------------------------- 2.6
def _slanted(maps, m, shift, sigma):
    return ridge(maps, m, lambda y: 60.0 + shift + 0.5 * (H - 1 - y), sigma)


@pytest.mark.parametrize(
    ("first", "second", "matched"),
    [
        # 6 px apart: within 2 sigma of the wide detection (10 px), not of the narrow one (3 px)
        (1.5, 5.0, True),
        (5.0, 1.5, False),
    ],
)
def test_k_sigma_uses_the_detections_sigma(first: float, second: float, matched: bool) -> None:
    tracker = pyroneld.Tracker(ego_maps=(None, None))
    tracker.update(_slanted(blank(), 0, 0.0, first))
    (old,) = tracker.tracks
    assert old.sigma == pytest.approx(first, rel=0.15)
    tracker.update(_slanted(blank(), 0, 6.0, second))
    seen = [t for t in tracker.tracks if t.seen]
    assert len(seen) == 1
    # a track's points are the detection's: their RMS sigma is the detection's sigma
    det_sigma = float(np.sqrt(np.mean(seen[0].point_sigma ** 2)))
    assert det_sigma == pytest.approx(second, rel=0.15)
    assert (seen[0].track_id == old.track_id) is matched


def test_k_sigma_edge_is_inclusive() -> None:
    """k = 0 and no merging: the same frame again is at distance exactly 0 <= 0 * sigma."""
    maps = _slanted(blank(), 0, 0.0, 2.0)
    tracker = pyroneld.Tracker(match_sigma=0.0, use_merge=False, ego_maps=(None, None))
    tracker.update(maps)
    tracker.update(maps)
    (lane,) = tracker.tracks
    assert lane.track_id == 1 and lane.frames_tracked == 2


# ---------------------------------------------------------------------------- 2.9
def _dot_lane(x0: int, n: int = 8, slope: int = 2, row0: int = 0) -> list[tuple[int, int]]:
    """n dots on a lane leaning right going up: x = x0 - slope * k on row row0 + 11 k."""
    return [(x0 - slope * k, row0 + STEP * k) for k in range(n)]


def test_weight_floor_keeps_a_lane_exactly_at_the_floor() -> None:
    """EWMA alpha = 0.5 halves an unseen weight exactly; with the floor at W1 / 8 the lane is
    at the floor after three empty frames (kept: removal is below the floor) and goes on the
    fourth."""
    maps = put(blank(), 0, _dot_lane(100))
    probe = pyroneld.Tracker(ego_maps=(None, None))
    probe.update(maps)
    w1 = probe.tracks[0].weight
    floor = float(np.float32(w1) * np.float32(0.125))
    assert 0.0 < floor <= 1.0
    tracker = pyroneld.Tracker(ego_maps=(None, None), weight_floor=floor)
    tracker.update(maps)
    for _ in range(3):
        tracker.update(blank())
    (lane,) = tracker.tracks
    assert lane.weight == floor
    tracker.update(blank())
    assert tracker.tracks == []


def test_eviction_ties_go_to_the_oldest_track() -> None:
    """Capacity 2, two lanes of identical weight, then a third lane: the older one goes."""
    tracker = roneld(ego_maps=(None, None), cache_capacity=2)
    maps = put(blank(), 0, _dot_lane(100))
    put(maps, 1, _dot_lane(140))
    tracker.update(maps)
    a, b = tracker.tracks
    assert a.weight == b.weight and (a.track_id, b.track_id) == (1, 2)
    tracker.update(put(blank(), 2, _dot_lane(300, slope=-2)))
    assert [t.track_id for t in tracker.tracks] == [2, 3]


def test_eviction_spares_lanes_inserted_in_the_same_frame() -> None:
    """Capacity 2: a heavy old track and two light new lanes. The second new lane evicts the
    old track (the only one from before this frame), even though the first new lane weighs
    less."""
    tracker = roneld(ego_maps=(None, None), cache_capacity=2)
    tracker.update(put(blank(), 0, _dot_lane(100, n=18, slope=1)))
    (heavy,) = tracker.tracks
    maps = put(blank(), 1, _dot_lane(250, n=5, slope=-2))
    put(maps, 2, _dot_lane(300, n=5, slope=-2))
    tracker.update(maps)
    ids = [t.track_id for t in tracker.tracks]
    assert ids == [2, 3]
    # the evicted one was heavier than the new lane that stayed: W / e > w_f
    assert heavy.weight / math.e > tracker.tracks[0].weight


# ---------------------------------------------------------------------------- 2.10
def test_ego_selection_ties_go_to_the_older_track() -> None:
    """Two left lanes of identical weight: the older track (the lower map) is ego-left,
    whichever of the two is nearer the centre."""
    for near_map in (0, 1):
        maps = blank()
        put(maps, near_map, _dot_lane(140))
        put(maps, 1 - near_map, _dot_lane(100))
        tracker = roneld(ego_maps=(None, None))
        res = tracker.update(maps)
        a, b = tracker.tracks
        assert a.weight == b.weight
        assert res.left is not None and res.left.map_index == 0 and res.left.track_id == 1


def test_ego_side_is_decided_at_row_h_minus_1() -> None:
    """x = b - 2 y: with b = 559 the line meets row 199 (H - 1) at 161 > 160 = W / 2 (not
    left; it leans right, so not right either) and row 200 at 159; with b = 557 at 159."""
    for b, is_left in ((559, False), (557, True)):
        rows = range(121, 200, STEP)
        maps = put(blank(), 0, [(b - 2 * y, y) for y in rows])
        res = roneld(ego_maps=(None, None)).update(maps)
        assert (res.left is not None) is is_left, b
        assert res.right is None


# ---------------------------------------------------------------------------- 2.11
def _curve_frame(left_curve: bool, right_curve: bool) -> np.ndarray:
    """Ego lanes from row 40 down: parabolas (curves) or straight lines."""
    maps = blank()

    def t(y):
        return H - 1 - y

    if left_curve:
        ridge(maps, 1, lambda y: 100 + 0.15 * t(y) + 0.0008 * t(y) ** 2, 2.0, top=40)
    else:
        ridge(maps, 1, lambda y: 85 + 0.35 * t(y), 2.0, top=40)
    if right_curve:
        ridge(maps, 2, lambda y: 220 - 0.15 * t(y) - 0.0008 * t(y) ** 2, 2.0, top=40)
    else:  # from row 57: 13 points, 10 after outlier removal (the drawing edge of 2.12)
        ridge(maps, 2, lambda y: 235 - 0.35 * t(y), 2.0, top=57)
    return maps


def test_curve_mode_turns_on_at_15_and_off_at_10() -> None:
    """Curve counts 2 x 7, 1 x 2, then 0: the 10-frame sums run 2 .. 14, 15, 16, 16, 14, 12,
    10, 8, so the mode is on from the 8th frame (sum 15) to the 12th (12) and off again at
    the 13th (sum 10). alpha = 0.75 lets a new straight lane outweigh the decaying curve.
    In curve mode the 10-point straight right lane is drawn as a curve (more than 9)."""
    counts = [2] * 7 + [1] * 2 + [0] * 5
    frames = [_curve_frame(c >= 1, c >= 2) for c in counts]
    tracker = pyroneld.Tracker(alpha=0.75)
    history: list[int] = []
    mode = False
    for i, (count, maps) in enumerate(zip(counts, frames, strict=True)):
        res = tracker.update(maps)
        assert res.left is not None and res.right is not None, i
        assert int(res.left.is_curve) + int(res.right.is_curve) == count, i
        history = (history + [count])[-10:]
        mode = True if sum(history) >= 15 else False if sum(history) <= 10 else mode
        assert res.curve_mode is mode, (i, sum(history))
        if count == 1:  # the straight right lane: the 10-point edge case, in curve mode
            assert res.right.n_points == 10 and mode is True
        # 2.12: in curve mode a lane with more than 9 points is drawn as a curve
        for lane in (res.left, res.right):
            assert lane.drawn_as_curve is (mode and lane.n_points > 9), (i, lane.n_points)

    assert [sum(([0] * 10 + counts)[i + 1 : i + 11]) for i in range(len(counts))][7] == 15


# ---------------------------------------------------------------------------- 2.6 ties, edges
def _vertical(x: int, n: int = 6) -> list[tuple[int, int]]:
    return [(x, STEP * k) for k in range(n)]


def test_roneld_match_edge_is_strict() -> None:
    """Vertical dot lanes are exact lines (a = 0, b = x); W / 64 = 5 px exactly: a lane 5 px
    from the track is not matched (distance < W / 64 fails), 4 px is."""
    for shift, matched in ((5, False), (4, True)):
        tracker = roneld(ego_maps=(None, None), match_width_ratio=1.0 / 64.0)
        tracker.update(put(blank(), 0, _vertical(100)))
        tracker.update(put(blank(), 0, _vertical(100 + shift)))
        seen = [t.track_id for t in tracker.tracks if t.seen]
        assert (seen == [1]) is matched, shift


def test_closest_track_ties_go_to_the_older_track() -> None:
    """Tracks at x = 96 and 104, a detection at 100: 4 px from both; the older one takes it."""
    tracker = roneld(ego_maps=(None, None), match_width_ratio=1.0 / 32.0)
    maps = put(blank(), 0, _vertical(96))
    put(maps, 1, _vertical(104))
    tracker.update(maps)
    tracker.update(put(blank(), 2, _vertical(100)))
    assert [(t.track_id, t.seen) for t in tracker.tracks] == [(1, True), (2, False)]


def test_a_track_takes_only_its_closest_detection_ties_to_the_lower_map() -> None:
    """A track at x = 100, detections at 96 (map 0) and 104 (map 1), 4 px each: the track
    takes map 0's; map 1's starts a new track."""
    tracker = roneld(ego_maps=(None, None), match_width_ratio=1.0 / 32.0)
    tracker.update(put(blank(), 0, _vertical(100)))
    maps = put(blank(), 0, _vertical(96))
    put(maps, 1, _vertical(104))
    tracker.update(maps)
    first, second = tracker.tracks
    assert (first.track_id, first.map_index, second.track_id, second.map_index) == (1, 0, 2, 1)
    assert set(first.points[:, 0].tolist()) == {96.0}


# ---------------------------------------------------------------------------- 3 presets
SPEC_PRESETS = {
    "roneldv2": dict(
        weighting="ewma", use_variance=True, use_subpixel=True, use_sigma_match=True, use_merge=True
    ),
    "roneld": dict(weighting="linear", use_variance=False, use_sigma_match=False, use_merge=False),
}


@pytest.mark.parametrize("preset", sorted(SPEC_PRESETS))
def test_presets_are_the_documented_ones(preset: str) -> None:
    """The values of the spec and docs/ALGORITHM.md section 3, typed in by hand (the oracle
    reads its settings from TrackerConfig, so this pins what it is given)."""
    cfg = pyroneld.TrackerConfig.preset(preset)
    for name, value in SPEC_PRESETS[preset].items():
        assert getattr(cfg, name) == value, name
    assert cfg.alpha == pytest.approx(0.5)
    assert cfg.match_sigma == pytest.approx(2.0)
    assert cfg.match_width_ratio == pytest.approx(1.0 / 200.0)
    assert cfg.center_ratio == pytest.approx(0.5)
    assert cfg.lane_ratio == 0.0
    assert cfg.weight_floor == pytest.approx(math.exp(-10.0), rel=1e-6)
    assert cfg.ego_psi == pytest.approx(math.exp(2.0), rel=1e-6)
    assert cfg.search_limit_ratio == pytest.approx(1.0 / 32.0)
    assert cfg.use_row_walk is False
    assert tuple(cfg.ego_maps) == (1, 2)
    assert cfg.cache_capacity == pyroneld.MAX_TRACKS == 32
