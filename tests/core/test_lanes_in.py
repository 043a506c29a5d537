"""Lanes in (Tracker.update_lanes / roneld_process_lanes) and every tracked lane out.

Oracles: hand-made lanes with known lines; a twin tracker that never saw the bad input
(nothing changed on error); the lane's own scatter about its least-squares line, computed
with NumPy, for the sigma rule.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import pyroneld
from pyroneld import _core, errors
from pyroneld._core import Status

W, H = 1640, 590
ROWS = np.arange(250.0, 590.0, 10.0)  # top to bottom
#: x at the bottom row and slope (px per row) of four CULane-like lanes, far-left first;
#: left lanes lean right going up, right lanes lean left.
LINES = ((150.0, -1.6), (600.0, -0.9), (1040.0, 0.9), (1490.0, 1.6))


def lane(x_bottom: float, slope: float, rows: np.ndarray = ROWS, noise: float = 0.0, seed=0):
    """(N, 2) points of x = x_bottom + slope * (y - (H - 1)), top to bottom."""
    x = x_bottom + slope * (rows - (H - 1))
    if noise:
        x = x + np.random.default_rng(seed).normal(0.0, noise, len(rows))
    return np.c_[x, rows]


def four(**kw) -> list[np.ndarray]:
    return [lane(xb, a, **kw) for xb, a in LINES]


def state(t: pyroneld.Tracker) -> tuple:
    """Everything a caller can read of the tracker's state."""
    return (t.frame, tuple(repr(sorted(lane_.as_dict().items())) for lane_ in t.tracks))


def result_key(r: pyroneld.Result) -> tuple:
    return (
        r.frame,
        r.n_detected,
        r.n_tracked,
        r.curve_mode,
        tuple(repr(sorted(lane_.as_dict().items())) for lane_ in r.lanes),
    )


# ---------------------------------------------------------------- validation


BAD_INPUTS = {
    "nan x": lambda: ([np.r_[four()[0][:-1], [[np.nan, 589.0]]]], {}),
    "infinite y": lambda: ([np.r_[four()[0][:-1], [[100.0, np.inf]]]], {}),
    "x left of the frame": lambda: ([np.r_[four()[0][:-1], [[-0.5, 589.0]]]], {}),
    "x right of the frame": lambda: ([np.r_[four()[0][:-1], [[W, 589.0]]]], {}),
    "y below the frame": lambda: ([np.r_[four()[0][:-1], [[100.0, H]]]], {}),
    "unsorted rows": lambda: ([four()[1][[0, 2, 1, 3, 4, 5]]], {}),
    "duplicate row": lambda: ([np.r_[four()[1][:3], four()[1][2:3] + [5, 0]]], {}),
    "no points": lambda: ([np.zeros((0, 2))], {}),
    # numbers numpy would change on conversion (pyroneld.real_numbers)
    "complex points": lambda: ([four()[0] + 1j], {}),
    "points as text": lambda: ([four()[0].astype(str)], {}),
    "boolean points": lambda: ([four()[0] > 100], {}),
    "a point that is None": lambda: ([[*four()[0][:-1].tolist(), [100.0, None]]], {}),
    "complex confidences": lambda: (four()[:1], {"confidences": [np.full(len(ROWS), 0.5 + 0j)]}),
    "four columns": lambda: ([np.zeros((5, 4))], {}),
    "too many lanes": lambda: (
        [lane(100.0 + 50 * i, 0.0) for i in range(_core.MAX_INPUT_LANES + 1)],
        {},
    ),
    "too many points": lambda: (
        [
            np.c_[
                np.full(_core.MAX_INPUT_POINTS + 1, 10.0),
                np.linspace(0, H - 1, _core.MAX_INPUT_POINTS + 1),
            ]
        ],
        {},
    ),
    "slot 4": lambda: (four()[:1], {"slots": [4]}),
    "slot -2": lambda: (four()[:1], {"slots": [-2]}),
    "slot not an int": lambda: (four()[:1], {"slots": ["ego-left"]}),
    "two lanes in one slot": lambda: (four()[:2], {"slots": [1, 1]}),
    "slots of another length": lambda: (four()[:2], {"slots": [1]}),
    "confidence 0": lambda: (four()[:1], {"confidences": [np.zeros(len(ROWS))]}),
    "confidence above 1": lambda: (four()[:1], {"confidences": [np.full(len(ROWS), 1.5)]}),
    "confidence twice": lambda: (
        [np.c_[four()[0], np.ones(len(ROWS))]],
        {"confidences": [np.ones(len(ROWS))]},
    ),
    "third-column confidence nan": lambda: ([np.c_[four()[0], np.full(len(ROWS), np.nan)]], {}),
    "sigma 0": lambda: (four()[:1], {"sigmas": [np.zeros(len(ROWS))]}),
    "sigma too large": lambda: (four()[:1], {"sigmas": [np.full(len(ROWS), 300.0)]}),
    "sigma of the wrong length": lambda: (four()[:1], {"sigmas": [np.ones(3)]}),
}


@pytest.mark.parametrize("case", sorted(BAD_INPUTS))
def test_bad_lanes_raise_and_change_nothing(case: str) -> None:
    t, twin = pyroneld.Tracker(), pyroneld.Tracker()
    for tr in (t, twin):
        tr.update_lanes(four(), width=W, height=H)
    before = state(t)
    lanes, kw = BAD_INPUTS[case]()
    with pytest.raises(errors.ArgumentError) as info:
        t.update_lanes(lanes, width=W, height=H, **kw)
    assert info.value.status == Status.ERR_ARG
    assert str(info.value)  # a message, naming the lane where there is one
    assert state(t) == before
    # and the next good frame gives exactly what the twin that never saw the bad one gives
    assert result_key(t.update_lanes(four(), width=W, height=H)) == result_key(
        twin.update_lanes(four(), width=W, height=H)
    )


@pytest.mark.parametrize(
    "width,height", [(0, H), (W, 0), (_core.MAX_FRAME_SIDE + 1, H), (W, _core.MAX_FRAME_SIDE + 1)]
)
def test_bad_frame_size_raises_map_shape_error(width: int, height: int) -> None:
    t = pyroneld.Tracker()
    with pytest.raises(errors.MapShapeError, match="width|height"):
        t.update_lanes([], width=width, height=height)
    assert t.frame == 0


def test_another_frame_size_within_a_clip_is_a_geometry_error() -> None:
    t = pyroneld.Tracker()
    t.update_lanes(four(), width=W, height=H)
    before = state(t)
    with pytest.raises(errors.GeometryError):
        t.update_lanes([], width=W + 1, height=H)
    assert state(t) == before
    t.reset()
    assert t.update_lanes([], width=W + 1, height=H).frame == 1


def _c_call(t: pyroneld.Tracker, xy: np.ndarray, slot: int = -1, conf=None, sigma=None):
    """Straight to the C entry, past the Python checks."""
    f32 = lambda v: None if v is None else np.ascontiguousarray(v, dtype=np.float32)  # noqa: E731
    return t._update_lanes(
        [np.ascontiguousarray(xy, dtype=np.float32)], [f32(conf)], [f32(sigma)], [slot], W, H
    )


@pytest.mark.parametrize(
    "xy,slot,conf,sigma",
    [
        (lane(600.0, -0.9)[::-1], -1, None, None),  # rows decreasing
        (np.r_[lane(600.0, -0.9)[:3], lane(600.0, -0.9)[2:3]], -1, None, None),  # repeated row
        (np.r_[lane(600.0, -0.9)[:3], [[np.nan, 589.0]]], -1, None, None),
        (np.r_[lane(600.0, -0.9)[:3], [[W + 1.0, 589.0]]], -1, None, None),
        (lane(600.0, -0.9), 7, None, None),
        (lane(600.0, -0.9), -1, np.full(len(ROWS), np.nan), None),
        (lane(600.0, -0.9), -1, None, np.full(len(ROWS), -1.0)),
        (np.zeros((0, 2)), -1, None, None),
    ],
)
def test_the_c_library_checks_every_input_itself(xy, slot, conf, sigma) -> None:
    t = pyroneld.Tracker()
    t.update_lanes(four(), width=W, height=H)
    before = state(t)
    with pytest.raises((errors.ArgumentError, errors.NullPointerError)):
        _c_call(t, xy, slot, conf, sigma)
    assert state(t) == before


def test_zero_lanes_is_a_frame_without_detections() -> None:
    t = pyroneld.Tracker()
    first = t.update_lanes(four(), width=W, height=H)
    r = t.update_lanes([], width=W, height=H)
    assert r.frame == 2 and r.n_detected == 0 and r.n_tracked == 4
    # the ego lanes coast; other lanes are reported only in frames that detect them
    assert [ln.track_id for ln in r.lanes] == [first.left.track_id, first.right.track_id]
    assert not any(ln.seen for ln in r.lanes)


# ---------------------------------------------------------------- tracking


def test_steady_lanes_keep_their_tracks_and_lines() -> None:
    t = pyroneld.Tracker()
    for f in range(5):
        r = t.update_lanes(four(noise=2.0, seed=f), width=W, height=H)
    assert r.n_tracked == 4 and [ln.track_id for ln in r.lanes] == [1, 2, 3, 4]
    assert all(ln.seen and ln.frames_tracked == 5 for ln in r.lanes)
    for got, (xb, a) in zip(r.lanes, LINES, strict=True):
        assert got.a == pytest.approx(a, abs=0.05)
        assert got.x_at(H - 1) == pytest.approx(xb, abs=4.0)
    assert r.left.track_id == 2 and r.right.track_id == 3
    assert r.threshold == 0.0


def test_rows_given_bottom_to_top_are_the_same_lanes() -> None:
    a, b = pyroneld.Tracker(), pyroneld.Tracker()
    ra = a.update_lanes(four(), width=W, height=H)
    rb = b.update_lanes([p[::-1] for p in four()], width=W, height=H)
    assert result_key(ra) == result_key(rb)


def test_a_lane_missing_for_a_frame_coasts_and_comes_back_with_its_id() -> None:
    t = pyroneld.Tracker()
    for _ in range(3):
        t.update_lanes(four(), width=W, height=H)
    r = t.update_lanes([four()[0], four()[2], four()[3]], width=W, height=H)
    coasting = [ln for ln in t.tracks if not ln.seen]
    assert [ln.track_id for ln in coasting] == [2]
    r = t.update_lanes(four(), width=W, height=H)
    assert r.left.track_id == 2 and r.left.seen


def test_long_lanes_keep_at_most_max_points_evenly_spaced_with_both_ends() -> None:
    rows = np.arange(100.0, 590.0, 1.0)
    t = pyroneld.Tracker()
    r = t.update_lanes([lane(600.0, -0.9, rows=rows)], width=W, height=H)
    (got,) = t.tracks
    assert got.n_points <= _core.MAX_POINTS
    # a straight lane loses its outliers (spec 2.3); the kept rows come from the even grid
    grid = np.round(np.arange(_core.MAX_POINTS) * (len(rows) - 1) / (_core.MAX_POINTS - 1))
    assert set(got.points[:, 1].astype(int)) <= set((rows[0] + grid).astype(int))
    assert r.n_points[0] == _core.MAX_POINTS


def test_sigma_without_per_point_sigmas_is_twice_the_scatter_about_the_fit_with_a_floor() -> None:
    t = pyroneld.Tracker()
    t.update_lanes([lane(600.0, -0.9)], width=W, height=H)
    assert t.tracks[0].sigma == pytest.approx(W / 200.0)  # a perfect line: the floor
    t = pyroneld.Tracker()
    noisy = lane(600.0, -0.9, noise=20.0, seed=3)
    t.update_lanes([noisy], width=W, height=H)
    (got,) = t.tracks
    pts = got.points.astype(np.float64)  # the points kept after outlier removal
    a, b = np.polyfit(pts[:, 1], pts[:, 0], 1)
    scatter = math.sqrt(np.mean((pts[:, 0] - a * pts[:, 1] - b) ** 2) / (1 + a * a))
    assert 2 * scatter > W / 200.0
    assert got.sigma == pytest.approx(2 * scatter, rel=2e-3)
    np.testing.assert_allclose(got.point_sigma, 2 * scatter, rtol=5e-3)


def test_given_sigmas_are_used() -> None:
    t = pyroneld.Tracker()
    t.update_lanes([lane(600.0, -0.9)], width=W, height=H, sigmas=[np.full(len(ROWS), 3.0)])
    assert t.tracks[0].sigma == pytest.approx(3.0, abs=1e-2)


def test_third_column_is_the_confidence() -> None:
    t = pyroneld.Tracker()
    conf = np.full(len(ROWS), 0.25)
    t.update_lanes([np.c_[lane(600.0, -0.9), conf]], width=W, height=H)
    assert t.tracks[0].confidence == pytest.approx(0.25, abs=1e-4)


# ---------------------------------------------------------------- slots


def test_ego_slot_hints_give_the_ego_factor() -> None:
    plain = pyroneld.Tracker()
    hinted = pyroneld.Tracker()
    far = [four()[0]]
    w_plain = plain.update_lanes(far, width=W, height=H, slots=[0]).lanes[0].weight
    w_ego = hinted.update_lanes(far, width=W, height=H, slots=[1]).lanes[0].weight
    assert w_ego / w_plain == pytest.approx(math.e**2, rel=1e-5)


def test_without_hints_the_lanes_nearest_the_centre_line_get_the_ego_factor() -> None:
    t = pyroneld.Tracker()
    r = t.update_lanes(four(), width=W, height=H)
    # confidence 1 everywhere: weight per point differs only by psi
    weights = [ln.weight / ln.n_points for ln in r.lanes]
    assert weights[1] / weights[0] == pytest.approx(math.e**2, rel=1e-5)
    assert weights[2] / weights[3] == pytest.approx(math.e**2, rel=1e-5)


def test_without_hints_ego_lanes_are_chosen_by_position() -> None:
    # both lanes left of the centre line: the nearer one is the ego-left lane, no ego-right
    t = pyroneld.Tracker()
    r = t.update_lanes([lane(150.0, -1.6), lane(600.0, -0.9)], width=W, height=H)
    assert r.left is not None and r.left.x_at(H - 1) == pytest.approx(600.0, abs=1.0)
    assert r.right is None
    assert [ln.slot for ln in r.lanes] == [-2, -1]


def test_hints_and_position_may_disagree_the_hint_decides_the_weight() -> None:
    t = pyroneld.Tracker()
    r = t.update_lanes(four(), width=W, height=H, slots=[1, 0, 3, 2])
    w = {round(ln.x_at(H - 1)): ln.weight / ln.n_points for ln in t.tracks}
    assert w[150] / w[600] == pytest.approx(math.e**2, rel=1e-5)
    assert w[1490] / w[1040] == pytest.approx(math.e**2, rel=1e-5)
    # the heavier lane on each side is the ego lane; the lanes between it and the centre
    # line are not reported
    assert round(r.left.x_at(H - 1)) == 150 and round(r.right.x_at(H - 1)) == 1490
    assert [ln.slot for ln in r.lanes] == [-1, 1]


def test_a_hinted_ego_lane_keeps_the_ego_factor_whatever_the_order_of_the_lanes() -> None:
    """Only the ego slots hinted (a detector that knows its ego pair): unhinted lanes on the
    same side, one before the hinted lane and one after it nearer the centre line, do not
    take the factor from it, in either order."""
    far, ego, near = lane(150.0, -1.6), lane(400.0, -1.2), lane(600.0, -0.9)
    for lanes, slots in (([far, ego, near], [None, 1, None]), ([near, ego, far], [None, 1, None])):
        t = pyroneld.Tracker()
        t.update_lanes(lanes, width=W, height=H, slots=slots)
        w = {round(ln.x_at(H - 1)): ln.weight / ln.n_points for ln in t.tracks}
        assert w[400] / w[600] == pytest.approx(math.e**2, rel=1e-5)
        assert w[150] == pytest.approx(w[600], rel=1e-5)


# ---------------------------------------------------------------- every lane out


def test_all_lanes_are_ordered_left_to_right_with_slots_around_the_ego_pair() -> None:
    t = pyroneld.Tracker()
    r = t.update_lanes([four()[i] for i in (2, 0, 3, 1)], width=W, height=H)
    xs = [ln.x_at(H - 1) for ln in r.lanes]
    assert xs == sorted(xs)
    assert [ln.slot for ln in r.lanes] == [-2, -1, 1, 2]
    assert r.lanes[1].track_id == r.left.track_id and r.lanes[2].track_id == r.right.track_id
    assert r.left.slot == -1 and r.right.slot == 1
    for got in r.lanes:
        poly = got.polyline()
        assert poly.ndim == 2 and poly.shape[1] == 2
        assert poly[0, 1] == pytest.approx(H - 1) and np.all(np.diff(poly[:, 1]) < 0)
    assert r.ego_lanes == (r.left, r.right)
    assert len(r.lanes) <= _core.MAX_OUTPUT_LANES


def test_the_ego_lanes_in_the_list_are_the_ego_lanes() -> None:
    t = pyroneld.Tracker()
    r = t.update_lanes(four(), width=W, height=H)
    for ego, listed in ((r.left, r.lanes[1]), (r.right, r.lanes[2])):
        assert ego.as_dict() == listed.as_dict()


def test_a_duplicate_of_a_reported_lane_is_not_reported_twice() -> None:
    t = pyroneld.Tracker()
    for _ in range(3):
        t.update_lanes(four(), width=W, height=H)
    # the ego-right detection jumps 30 px (beyond 2 sigma): a new track starts next to the
    # old, now coasting one
    moved = four()
    moved[2] = lane(1070.0, 0.9)
    r = t.update_lanes(moved, width=W, height=H)
    assert r.n_tracked == 5
    near = [ln for ln in r.lanes if 1000 < ln.x_at(H - 1) < 1100]
    assert len(near) == 1


def test_stale_tracks_are_dropped_from_the_list() -> None:
    t = pyroneld.Tracker()
    t.update_lanes(four(), width=W, height=H)
    shown = []
    for _ in range(8):
        r = t.update_lanes(four()[1:3], width=W, height=H)
        shown.append(len(r.lanes))
    assert any(not ln.seen for ln in t.tracks)  # the outer lanes are still in the cache
    assert shown[-1] == 2  # but no longer reported


def test_maps_in_reports_every_maps_lane(ridge, maps_of) -> None:
    h, w = 120, 320
    ridges = [
        ridge(0, a=-2.0, b=40 + 2.0 * (h - 1)),
        ridge(1, a=-0.9, b=140 + 0.9 * (h - 1)),
        ridge(2, a=0.9, b=180 - 0.9 * (h - 1)),
        ridge(3, a=2.0, b=280 - 2.0 * (h - 1)),
    ]
    t = pyroneld.Tracker()
    for _ in range(2):
        r = t.update(maps_of(ridges, h=h, w=w))
    assert [ln.map_index for ln in r.lanes] == [0, 1, 2, 3]
    assert [ln.slot for ln in r.lanes] == [-2, -1, 1, 2]
    assert r.lanes[1].track_id == r.left.track_id and r.lanes[2].track_id == r.right.track_id
