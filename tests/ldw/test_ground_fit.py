"""The compiled per-cycle fit (ldw_demo._ground_fit) against its Python reference, to the bit.

Oracle: ldw_demo.geometry's Python (``fit_lanes(..., compiled=False)``: _ground_samples, the
closed form, the rounding guard and numpy's polyfit), which tests/ldw/test_geometry.py holds
against numpy's own polyfit and the rounding of polyfit's coefficients. The compiled fit must
give the same MarkingFit (every float equal, ``==`` on the dataclass) or None where the
reference does, on lanes with points off the road, out of range, NaN and infinite sigmas,
coefficients on rounding boundaries, and on the real drives' lanes.
"""

from __future__ import annotations

import math
from dataclasses import astuple, dataclass

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ldw_demo._ground_fit import NO_FIT, REFERENCE
from ldw_demo.codec import LdwCodec
from ldw_demo.geometry import (
    MAX_FIT_RANGE_M,
    MarkingFit,
    _ground_samples,
    _kernel_of,
    fit_lanes,
)
from pyroneld.camera import CameraModel

STEPS = LdwCodec().lane_steps
CAMERAS = (
    CameraModel.culane().scaled_to(976, 351),
    CameraModel(
        pitch=0.04, yaw=-0.02, mount_height=1.4, mount_lateral=0.3, mount_forward=0.6
    ).scaled_to(976, 351),
    CameraModel(pitch=-0.3, mount_height=0.05).scaled_to(100, 50),  # looks up, low
)


@dataclass
class _FakeLane:
    """A tracked lane as the geometry reads it (pyroneld.Lane's fields)."""

    points: np.ndarray
    point_sigma: np.ndarray
    seen: bool = True
    line: np.ndarray | None = None

    def polyline(self, row_step: float = 1.0) -> np.ndarray:
        return self.points[::-1] if self.line is None else self.line


def _bits(fit: MarkingFit | None) -> tuple[object, ...] | None:
    """Every field, floats by their bits (so -0.0 and 0.0, and NaNs, are told apart)."""
    if fit is None:
        return None
    return tuple(v.hex() if isinstance(v, float) else v for v in astuple(fit))


def _same(lanes: list[_FakeLane | None], cam: CameraModel, steps: tuple[float, ...]) -> None:
    want = fit_lanes(lanes, cam, rounding=steps, compiled=False)  # type: ignore[arg-type]
    got = fit_lanes(lanes, cam, rounding=steps)  # type: ignore[arg-type]
    assert [_bits(f) for f in got] == [_bits(f) for f in want]
    for a, b in zip(got, want, strict=True):
        if a is not None and b is not None:
            assert (a.distance, a.heading) == (b.distance, b.heading)


def _lane(cam: CameraModel, c: tuple[float, float, float], x: list[float], seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    xa = np.asarray(x)
    y = c[0] + c[1] * xa + 0.5 * c[2] * xa * xa + rng.normal(0.0, 0.05, xa.size)
    u, v = cam.ground_to_image(xa, y)
    return np.column_stack([u, v]).astype(np.float32)


SIGMAS = st.one_of(
    st.floats(0.0, 4.0, width=32),
    st.sampled_from([math.nan, math.inf, -math.inf, -1.0, 0.0, 0.5, 1e-30, 3.4e38]),
)


@settings(max_examples=600, deadline=None)
@given(
    cam=st.sampled_from(CAMERAS),
    coefs=st.lists(
        st.tuples(st.floats(-4.0, 4.0), st.floats(-0.08, 0.08), st.floats(-0.004, 0.004)),
        min_size=2,
        max_size=2,
    ),
    xs=st.lists(st.lists(st.floats(-5.0, 80.0), min_size=0, max_size=30), min_size=2, max_size=2),
    sigmas=st.lists(st.lists(SIGMAS, min_size=30, max_size=30), min_size=2, max_size=2),
    seen=st.lists(st.booleans(), min_size=2, max_size=2),
    absent=st.sampled_from([None, 0, 1]),
    seed=st.integers(0, 2**32 - 1),
)
def test_the_compiled_fit_is_the_reference_to_the_bit(
    cam: CameraModel,
    coefs: list[tuple[float, float, float]],
    xs: list[list[float]],
    sigmas: list[list[float]],
    seen: list[bool],
    absent: int | None,
    seed: int,
) -> None:
    lanes: list[_FakeLane | None] = []
    for k in range(2):
        pts = _lane(cam, coefs[k], xs[k], seed + k)
        sig = np.asarray(sigmas[k][: len(pts)], dtype=np.float32)
        lanes.append(None if absent == k else _FakeLane(pts, sig, seen[k]))
    _same(lanes, cam, STEPS)


@settings(max_examples=300, deadline=None)
@given(
    cam=st.sampled_from(CAMERAS[:2]),
    coef=st.tuples(st.floats(-4.0, 4.0), st.floats(-0.08, 0.08), st.floats(-0.004, 0.004)),
    n=st.integers(2, 30),
    seed=st.integers(0, 2**32 - 1),
    which=st.integers(0, 2),
    nudge=st.floats(-2e-3, 2e-3),
)
def test_a_coefficient_near_a_rounding_boundary_is_decided_as_the_reference(
    cam: CameraModel,
    coef: tuple[float, float, float],
    n: int,
    seed: int,
    which: int,
    nudge: float,
) -> None:
    """Steps chosen so that one coefficient lies within a few guard widths of a rounding
    boundary: inside the guard both leave it to polyfit, outside both take the closed form."""
    rng = np.random.default_rng(seed)
    pts = _lane(cam, coef, sorted(rng.uniform(2.0, 45.0, n)), seed)
    lane = _FakeLane(pts, rng.uniform(0.0, 3.0, n).astype(np.float32))
    (fit,) = fit_lanes([lane], cam, rounding=STEPS, compiled=False)
    if fit is None:
        return
    value = (fit.c0, fit.c1, fit.c2)[which]
    if value == 0.0:
        return
    steps = list(STEPS)
    steps[which] = value / (round(value / STEPS[which]) + 0.5 + nudge)
    _same([lane], cam, tuple(steps))


def test_the_kernels_samples_are_the_references() -> None:
    rng = np.random.default_rng(3)
    for cam in CAMERAS:
        pts = rng.uniform(-50.0, 1000.0, (40, 2)).astype(np.float32)
        sig = rng.uniform(-1.0, 4.0, 40).astype(np.float32)
        sig[::7] = np.nan
        kernel = _kernel_of(cam)
        for sigma in (sig, None):
            for max_range in (MAX_FIT_RANGE_M, 10.0, math.inf, math.nan):
                want = _ground_samples(pts, cam, sigma, max_range)
                got = kernel.samples(pts, sigma, max_range)
                assert got == (want.x, want.y, want.w)


def test_points_of_another_dtype_or_shape_go_to_the_reference() -> None:
    cam = CAMERAS[0]
    kernel = _kernel_of(cam)
    pts = _lane(cam, (1.8, 0.0, 0.0), list(np.linspace(3.0, 30.0, 10)), 0)
    sig = np.ones(10, dtype=np.float32)
    assert isinstance(kernel.fit(pts, sig, MAX_FIT_RANGE_M, STEPS), tuple)
    assert kernel.fit(pts.astype(np.float64), sig, MAX_FIT_RANGE_M, STEPS) == REFERENCE
    assert kernel.fit(pts, sig.astype(np.float64), MAX_FIT_RANGE_M, STEPS) == REFERENCE
    assert kernel.fit(pts[:, :1], sig, MAX_FIT_RANGE_M, STEPS) == REFERENCE
    assert kernel.fit(pts, sig[:5], MAX_FIT_RANGE_M, STEPS) == REFERENCE
    assert kernel.fit(pts[:1], sig[:1], MAX_FIT_RANGE_M, STEPS) == NO_FIT
    lane = _FakeLane(pts.astype(np.float64), sig)
    _same([lane, None], cam, STEPS)


def test_a_lane_with_too_few_points_is_fitted_from_its_polyline_as_the_reference() -> None:
    cam = CAMERAS[0]
    pts = _lane(cam, (1.8, 0.01, 0.0), [5.0], 0)
    line = _lane(cam, (1.8, 0.01, 0.0), list(np.linspace(3.0, 30.0, 12)), 1)
    for seen in (True, False):
        lane = _FakeLane(pts, np.ones(1, dtype=np.float32), seen, line)
        _same([lane], cam, STEPS)
        (fit,) = fit_lanes([lane], cam, rounding=STEPS)
        assert fit is not None and not fit.seen


@pytest.mark.parametrize("seed", range(3))
def test_the_tracker_lanes_of_a_drive_fit_as_the_reference(seed: int) -> None:
    """Real tracker output: the smoke drive's lanes, frame by frame."""
    from ldw_demo.drive import segments_for
    from pyroneld import Tracker

    (segment,) = segments_for("smoke", seed)
    tracker = Tracker()
    checked = 0
    for frame in segment.frames(False):
        assert frame.maps is not None
        res = tracker.update(frame.maps)
        cam = segment.calibration.map_camera(*frame.size)
        _same([res.left, res.right], cam, STEPS)  # type: ignore[list-item]
        checked += 1
    assert checked > 50
