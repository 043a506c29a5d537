"""Maps at the network's own resolution: ``Tracker.update(maps, scale=..., offset=...)``.

The tracker runs in map pixels and moves only its reported lanes to image pixels,
x_img = sx * x + ox, y_img = sy * y + oy (libroneld's roneld_maps_t map-to-image
fields). Oracles: the same frames tracked without a transform and moved by hand in
float32 (exact for points, extent and sigmas; the line within rounding), the
identity bit for bit, and a frame downsampled by area averaging against the
full-resolution frame, within a few image pixels.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import pyroneld
from pyroneld import _core

H, W = 120, 320
F32 = np.float32


def _frames(ego_frame, n: int = 6) -> list[np.ndarray]:
    """A short drive: the ego pair drifting sideways, one px per frame."""
    return [ego_frame(h=H, w=W, shift=float(i))[0] for i in range(n)]


def _all_lanes(r: pyroneld.Result) -> list[pyroneld.Lane]:
    return [lane for lane in r.ego_lanes if lane is not None] + list(r.lanes)


def _check_moved(m: pyroneld.Lane, i: pyroneld.Lane, sx, sy, ox, oy) -> None:
    """Lane `i` is lane `m` (map pixels) moved to the image, as libroneld computes it."""
    sx, sy, ox, oy = F32(sx), F32(sy), F32(ox), F32(oy)
    # points, extent, sigmas: one multiply and one add in float32, exactly
    np.testing.assert_array_equal(i.points[:, 0], sx * m.points[:, 0] + ox)
    np.testing.assert_array_equal(i.points[:, 1], sy * m.points[:, 1] + oy)
    np.testing.assert_array_equal(i.point_sigma, m.point_sigma * sx)
    assert F32(i.top_y) == sy * F32(m.top_y) + oy
    assert F32(i.bottom_y) == sy * F32(m.bottom_y) + oy
    assert F32(i.sigma) == F32(m.sigma) * sx
    # the line: x_img = (a sx/sy) y_img + sx b + ox - (a sx/sy) oy, then its Hesse form
    a = F32(m.a) * (sx / sy)
    assert F32(i.a) == a
    assert F32(i.b) == (sx * F32(m.b) + ox) - a * oy
    assert i.theta == pytest.approx(math.atan2(-i.a, 1.0), abs=1e-6)
    assert i.r == pytest.approx(i.b / math.sqrt(1.0 + i.a * i.a), rel=1e-6, abs=1e-4)
    # the rest is the tracker's, untouched
    for name in (
        "confidence",
        "weight",
        "track_id",
        "frames_tracked",
        "is_curve",
        "drawn_as_curve",
        "seen",
        "map_index",
        "n_points",
        "slot",
    ):
        assert getattr(i, name) == getattr(m, name), name
    np.testing.assert_array_equal(i.point_confidence, m.point_confidence)


@pytest.mark.parametrize(
    "scale, offset",
    [
        (2.0, 0.5),
        ((8.0, 4.0), (3.5, -100.0)),
        ((0.5, 3.0), (-7.25, 1000.0)),
        (_core.MAP_SCALE_MAX, _core.MAP_OFFSET_MAX),
    ],
)
def test_lanes_are_the_map_lanes_moved_to_the_image(ego_frame, scale, offset) -> None:
    sx, sy = scale if isinstance(scale, tuple) else (scale, scale)
    ox, oy = offset if isinstance(offset, tuple) else (offset, offset)
    plain, moved = pyroneld.Tracker(), pyroneld.Tracker()
    for maps in _frames(ego_frame):
        rm = plain.update(maps)
        ri = moved.update(maps, scale=scale, offset=offset)
        assert (
            ri.frame,
            ri.threshold,
            ri.curve_mode,
            ri.n_detected,
            ri.n_tracked,
            ri.n_points,
        ) == (rm.frame, rm.threshold, rm.curve_mode, rm.n_detected, rm.n_tracked, rm.n_points)
        assert (ri.left is None, ri.right is None) == (rm.left is None, rm.right is None)
        assert len(ri.lanes) == len(rm.lanes) and rm.left is not None
        for m, i in zip(_all_lanes(rm), _all_lanes(ri), strict=True):
            _check_moved(m, i, sx, sy, ox, oy)


def test_curves_and_polylines_move_with_the_lanes(curve_frame) -> None:
    # PCHIP commutes with a scale and offset per axis: the image lane's polyline at a
    # row step is the map lane's polyline at row_step / sy, moved
    sx, sy, ox, oy = 4.0, 2.0, 1.5, 0.5
    plain, moved = pyroneld.Tracker(), pyroneld.Tracker()
    curve = curve_frame(H, W)
    for _ in range(8):
        rm = plain.update(curve)
        ri = moved.update(curve, scale=(sx, sy), offset=(ox, oy))
    assert ri.curve_mode and ri.left is not None and ri.left.drawn_as_curve
    for m, i in zip(_all_lanes(rm), _all_lanes(ri), strict=True):
        _check_moved(m, i, sx, sy, ox, oy)
        pm = m.polyline(row_step=2.0 / sy)
        pi = i.polyline(row_step=2.0)
        assert pm.shape == pi.shape
        np.testing.assert_allclose(pi[:, 0], sx * pm[:, 0] + ox, rtol=1e-5, atol=2e-3)
        np.testing.assert_allclose(pi[:, 1], sy * pm[:, 1] + oy, rtol=1e-5, atol=2e-3)


def test_identity_is_bit_for_bit_the_plain_call(ego_frame) -> None:
    plain, ident = pyroneld.Tracker(), pyroneld.Tracker()
    for maps in _frames(ego_frame):
        rm = plain.update(maps)
        ri = ident.update(maps, scale=1.0, offset=(0.0, -0.0))
        assert [lane.as_dict() for lane in _all_lanes(ri)] == [
            lane.as_dict() for lane in _all_lanes(rm)
        ]
        for m, i in zip(_all_lanes(rm), _all_lanes(ri), strict=True):
            assert (F32(i.r).tobytes(), F32(i.theta).tobytes(), F32(i.b).tobytes()) == (
                F32(m.r).tobytes(),
                F32(m.theta).tobytes(),
                F32(m.b).tobytes(),
            )


def _area_mean(maps: np.ndarray, f: int) -> np.ndarray:
    """Area averaging by f x f blocks (cv2.INTER_AREA for whole factors), rounded to uint8."""
    k, h, w = maps.shape
    blocks = maps[:, : h - h % f, : w - w % f].astype(np.float64)
    mean = blocks.reshape(k, h // f, f, w // f, f).mean(axis=(2, 4))
    return np.round(mean).astype(np.uint8)


def test_maps_downsampled_by_two_give_the_full_resolution_lanes(ego_frame) -> None:
    # the full-size frame and its half-size maps, tracked with scale 2, offset 0.5:
    # the ego lanes agree within a few image pixels over their drawn rows
    h, w = 2 * H, 2 * W
    full, half = pyroneld.Tracker(), pyroneld.Tracker()
    for i in range(4):
        maps = ego_frame(h=h, w=w, shift=2.0 * i, sigma=4.0)[0]
        rf = full.update(maps)
        rh = half.update(_area_mean(maps, 2), scale=2.0, offset=0.5)
    for lf, lh in zip(rf.ego_lanes, rh.ego_lanes, strict=True):
        assert lf is not None and lh is not None
        assert lh.bottom_y == pytest.approx(lf.bottom_y, abs=1.0)  # row H-1 of each
        ys = np.linspace(max(lf.top_y, lh.top_y), lf.bottom_y, 20)
        assert np.max(np.abs(lh.x_at(ys) - lf.x_at(ys))) < 3.0
        assert lh.sigma == pytest.approx(lf.sigma, rel=0.5)


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"scale": 0.0}, "scale out of range"),
        ({"scale": -2.0}, "scale out of range"),
        ({"scale": float("nan")}, "scale out of range"),
        ({"scale": float("inf")}, "scale out of range"),
        ({"scale": (2.0, 65.0)}, "scale out of range"),
        ({"scale": (2.0, 1e-3)}, "scale out of range"),
        ({"scale": (1.0, 2.0, 3.0)}, "pair of numbers"),
        ({"scale": "2"}, "pair of numbers"),
        ({"scale": None, "offset": float("nan")}, "offset out of range"),
        ({"offset": (0.0, -1e9)}, "offset out of range"),
        ({"offset": [1.0]}, "pair of numbers"),
        ({"offset": object()}, "pair of numbers"),
    ],
)
def test_bad_scale_or_offset_is_an_argument_error(ego_frame, kwargs, words) -> None:
    maps = ego_frame(h=H, w=W)[0]
    t = pyroneld.Tracker()
    t.update(maps)
    with pytest.raises(pyroneld.ArgumentError, match=words) as err:
        t.update(maps, **kwargs)
    assert err.value.status == pyroneld.Status.ERR_ARG
    assert t.update(maps).frame == 2  # the bad frame changed nothing


def test_update_raw_takes_the_transform_too(ego_frame) -> None:
    maps = ego_frame(h=H, w=W)[0]
    a = pyroneld.Tracker().update(maps, scale=3.0, offset=1.0)
    b = pyroneld.Tracker().update_raw(
        maps.tobytes(), "uint8", 4, H, W, H * W, W, 1, scale=3.0, offset=1.0
    )
    assert a.left.as_dict() == b.left.as_dict()
    with pytest.raises(pyroneld.ArgumentError, match="offset out of range"):
        pyroneld.Tracker().update_raw(maps.tobytes(), "uint8", 4, H, W, H * W, W, 1, offset=1e7)


def test_the_clip_geometry_stays_the_map_size(ego_frame) -> None:
    t = pyroneld.Tracker()
    t.update(ego_frame(h=H, w=W)[0], scale=2.0)
    with pytest.raises(pyroneld.GeometryError, match=f"clip's are {H}x{W}"):
        t.update(ego_frame(h=2 * H, w=2 * W)[0])
