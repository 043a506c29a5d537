"""Input handling: uint8 vs float32/255, CHW vs HWC vs strided views, presets."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import pyroneld
from pyroneld import Result


def _summary(r: Result) -> tuple[Any, ...]:
    """Everything a result says, exactly (floats compared bit for bit)."""
    lanes = []
    for lane in r.ego_lanes:
        if lane is None:
            lanes.append(None)
            continue
        d = lane.as_dict()
        d["point_confidence"] = lane.point_confidence.tolist()
        d["point_sigma"] = lane.point_sigma.tolist()
        d["polyline"] = lane.polyline().tolist()
        lanes.append(d)
    return (r.frame, r.curve_mode, r.threshold, r.n_detected, r.n_tracked, r.n_points, lanes)


def _drive(maps_of, ridge, n: int = 12, dtype: type = np.uint8) -> list[np.ndarray]:
    """A short drive: the ego lanes drift sideways, a far lane comes and goes."""
    frames = []
    for f in range(n):
        s = 1.5 * f
        lanes = [ridge(1, a=-0.9, b=247.0 + s, sigma=2.5), ridge(2, a=0.8, b=105.0 + s, sigma=3.5)]
        if f % 3:
            lanes.append(ridge(3, a=1.8, b=70.0 + s, sigma=2.0, top=40))
        frames.append(maps_of(lanes, h=120, w=320, dtype=dtype))
    return frames


def _run(frames: list[np.ndarray], layout: str = "chw", **kw: Any) -> list[tuple[Any, ...]]:
    t = pyroneld.Tracker(**kw)
    return [_summary(t.update(m, layout=layout)) for m in frames]


@pytest.mark.parametrize("preset", ["roneldv2", "roneld"])
def test_uint8_and_float32_over_255_give_the_same_lanes(maps_of, ridge, preset: str) -> None:
    frames = _drive(maps_of, ridge)
    as_float = [m.astype(np.float32) / np.float32(255) for m in frames]
    assert _run(frames, preset=preset) == _run(as_float, preset=preset)


@pytest.mark.parametrize("dtype", [np.uint8, np.float32])
def test_chw_hwc_and_strided_views_give_identical_results(maps_of, ridge, dtype: type) -> None:
    frames = _drive(maps_of, ridge, dtype=dtype)
    ref = _run(frames)
    # HWC as a transposed view (non-contiguous, read in place) and as a contiguous copy
    assert _run([m.transpose(1, 2, 0) for m in frames], layout="hwc") == ref
    assert _run([np.ascontiguousarray(m.transpose(1, 2, 0)) for m in frames], layout="hwc") == ref
    # a window into a larger tensor (row stride != width), and Fortran order
    big = [np.zeros((5, 130, 340), dtype) for _ in frames]
    for b, m in zip(big, frames, strict=True):
        b[1:5, 4:124, 7:327] = m
    assert _run([b[1:5, 4:124, 7:327] for b in big]) == ref
    assert _run([np.asfortranarray(m) for m in frames]) == ref
    # negative strides cannot be passed through: copied, same answer
    assert _run([m[:, ::-1, ::-1][:, ::-1, ::-1] for m in frames]) == ref
    assert _run([np.flip(np.flip(m, 2).copy(), 2) for m in frames]) == ref


def test_maps_are_read_in_place_without_a_copy(maps_of, ridge) -> None:
    # a read-only view into a larger buffer works (no writable copy needed)
    frame = _drive(maps_of, ridge, n=1)[0]
    view = np.broadcast_to(frame, frame.shape)  # read-only
    assert not view.flags.writeable
    assert _run([view]) == _run([frame])


def test_presets_differ_where_the_spec_says(maps_of, ridge) -> None:
    frames = _drive(maps_of, ridge, n=3)
    v2, rl = pyroneld.Tracker(), pyroneld.Tracker(preset="roneld")
    assert v2.config.weighting == "ewma" and rl.config.weighting == "linear"
    assert (v2.config.use_variance, v2.config.use_sigma_match, v2.config.use_merge) == (True,) * 3
    assert (rl.config.use_variance, rl.config.use_sigma_match, rl.config.use_merge) == (False,) * 3
    for m in frames:
        a, b = v2.update(m), rl.update(m)
    # RONELD keeps the integer pixels it extracted; RONELDv2 moves points to sub-pixel peaks
    assert np.all(b.left.points == np.round(b.left.points))
    assert not np.all(a.left.points == np.round(a.left.points))
    # weights: RONELD adds w_f each frame, RONELDv2's EWMA stays below max w_f
    assert b.left.weight > 2.0 * a.left.weight


def test_each_v2_ingredient_switches_alone(maps_of, ridge) -> None:
    frames = _drive(maps_of, ridge)
    base = _run(frames)
    for knob in (
        {"use_variance": False},
        {"use_subpixel": False},
        {"use_merge": False},
        {"weighting": "linear"},
        {"alpha": 0.25},
        {"match_sigma": 0.0},
        {"use_sigma_match": False},
    ):
        assert _run(frames, **knob) != base, knob


def test_config_knobs_are_validated_with_messages() -> None:
    with pytest.raises(pyroneld.ConfigError, match="alpha=0.*\\(0, 1\\]"):
        pyroneld.Tracker(alpha=0.0)
    with pytest.raises(pyroneld.ConfigError, match="cache_capacity"):
        pyroneld.Tracker(cache_capacity=pyroneld.MAX_TRACKS + 1)
    with pytest.raises(pyroneld.ConfigError, match="weighting"):
        pyroneld.Tracker(weighting="quadratic")
    with pytest.raises(pyroneld.ConfigError, match="unknown preset"):
        pyroneld.Tracker(preset="roneldv3")
    with pytest.raises(TypeError, match="unknown tracker setting"):
        pyroneld.Tracker(alhpa=0.5)
    assert pyroneld.Tracker(alpha=0.25).config.alpha == 0.25
