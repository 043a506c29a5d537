"""Property-based checks (hypothesis) over random maps, sizes and settings: the tracker
never fails on valid input, its output is always well-formed, and uint8 and float32/255
input always agree."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import pyroneld

presets = st.sampled_from(["roneldv2", "roneld"])


@st.composite
def frames(draw) -> list[np.ndarray]:
    k = draw(st.integers(1, pyroneld.MAX_MAPS))
    h = draw(st.integers(1, 64))
    w = draw(st.integers(1, 96))
    n = draw(st.integers(1, 4))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    kind = draw(st.sampled_from(["noise", "sparse", "lines"]))
    out = []
    for _ in range(n):
        if kind == "noise":
            m = rng.integers(0, 256, size=(k, h, w), dtype=np.uint8)
        elif kind == "sparse":
            m = np.where(rng.random((k, h, w)) < 0.02, 255, 0).astype(np.uint8)
        else:
            yy, xx = np.mgrid[0:h, 0:w]
            m = np.zeros((k, h, w), np.uint8)
            for j in range(k):
                a, b = rng.uniform(-2, 2), rng.uniform(0, w)
                m[j] = (200 * np.exp(-0.5 * ((xx - a * yy - b) / rng.uniform(0.5, 5)) ** 2)).astype(
                    np.uint8
                )
        out.append(m)
    return out


def _check_result(r: pyroneld.Result, h: int, w: int) -> None:
    assert 0.0 < r.threshold <= 1.0
    for lane in r.ego_lanes:
        if lane is None:
            continue
        pts = lane.points
        assert 3 <= len(pts) <= pyroneld.MAX_POINTS  # >= 4 found, >= 3 kept
        assert np.all((pts[:, 0] >= 0) & (pts[:, 0] <= w - 1))
        assert np.all((pts[:, 1] >= 0) & (pts[:, 1] <= h - 1))
        assert np.all(np.diff(pts[:, 1]) >= 0)  # top to bottom
        assert np.all((lane.point_confidence > 0) & (lane.point_confidence <= 1))
        assert np.all(lane.point_sigma >= 0)
        assert lane.top_y <= lane.bottom_y and lane.weight > 0 and lane.track_id >= 1
        poly = lane.polyline()
        assert len(poly) >= 1 and np.all(np.isfinite(poly))
        assert poly[0, 1] == lane.bottom_y and poly[-1, 1] == lane.top_y


@settings(max_examples=150, deadline=None)
@given(frames(), presets)
def test_random_frames_give_well_formed_results(seq: list[np.ndarray], preset: str) -> None:
    t = pyroneld.Tracker(preset=preset)
    for m in seq:
        _check_result(t.update(m), m.shape[1], m.shape[2])
    assert len(t.tracks) <= pyroneld.MAX_TRACKS


@settings(max_examples=60, deadline=None)
@given(frames(), presets)
def test_uint8_and_float_agree_on_random_frames(seq: list[np.ndarray], preset: str) -> None:
    a, b = pyroneld.Tracker(preset=preset), pyroneld.Tracker(preset=preset)
    for m in seq:
        ra, rb = a.update(m), b.update(m.astype(np.float32) / np.float32(255))
        for la, lb in zip(ra.lanes, rb.lanes, strict=True):
            assert (la is None) == (lb is None)
            if la is not None:
                assert la.as_dict() == lb.as_dict()
