"""Lanes in pixels -> markings in metres, and the per-side distances, against known answers.

Oracles: markings defined on the ground (y = c0 + c1 x + c2 x^2 / 2) are projected into the map
with the camera model and must come back; DLC and offset are worked out by hand.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ldw_demo.geometry import MarkingFit, dlc, fit_lane, fit_lanes, fit_marking, lane_position
from pyroneld.camera import CameraModel

TRACK = 1.755
MARKING = 0.15


def _project(cam: CameraModel, c0: float, c1: float, c2: float) -> np.ndarray:
    x = np.linspace(3.0, 35.0, 40)
    y = c0 + c1 * x + 0.5 * c2 * x * x
    u, v = cam.ground_to_image(x, y)
    return np.column_stack([u, v])


@pytest.mark.parametrize(
    "camera",
    [
        CameraModel.culane().scaled_to(976, 351),
        CameraModel(pitch=0.04, yaw=-0.02, mount_height=1.4, mount_lateral=0.3).scaled_to(976, 351),
    ],
    ids=["culane", "pitched-yawed-offset"],
)
@pytest.mark.parametrize(
    ("c0", "c1", "c2"), [(1.8, 0.0, 0.0), (-1.65, 0.02, 0.0), (1.7, -0.01, 1.0 / 600)]
)
def test_a_projected_ground_marking_is_recovered(
    camera: CameraModel, c0: float, c1: float, c2: float
) -> None:
    fit = fit_marking(_project(camera, c0, c1, c2), camera)
    assert fit is not None
    assert fit.c0 == pytest.approx(c0, abs=1e-6)
    assert fit.c1 == pytest.approx(c1, abs=1e-7)
    assert fit.c2 == pytest.approx(c2, abs=1e-8)
    assert fit.distance == pytest.approx(c0 / np.hypot(1.0, c1), abs=1e-6)
    assert fit.x_max == pytest.approx(35.0, abs=1e-6)


def test_a_short_marking_is_fitted_as_a_straight_line() -> None:
    cam = CameraModel.culane().scaled_to(976, 351)
    x = np.linspace(3.0, 8.0, 6)
    u, v = cam.ground_to_image(x, 1.8 + 0.01 * x + x * x / 1200.0)
    fit = fit_marking(np.column_stack([u, v]), cam)
    assert fit is not None and fit.c2 == 0.0


def test_points_above_the_horizon_are_not_enough() -> None:
    cam = CameraModel.culane().scaled_to(976, 351)
    sky = np.array([[400.0, 10.0], [420.0, 20.0], [440.0, 30.0]])
    assert fit_marking(sky, cam) is None


def test_lane_position_by_hand() -> None:
    centred = lane_position(1.8, -1.8, 0.0, TRACK, MARKING)
    # 1.8 - 0.15/2 - 1.755/2 = 0.8475 on each side.
    assert centred.offset == pytest.approx(0.0)
    assert centred.lane_width == pytest.approx(3.6)
    assert centred.dlc_left == pytest.approx(0.8475)
    assert centred.dlc_right == pytest.approx(0.8475)
    left = lane_position(1.3, -2.3, 0.0, TRACK, MARKING)
    assert left.offset == pytest.approx(0.5)
    assert left.dlc_left == pytest.approx(0.3475)
    assert left.dlc_right == pytest.approx(1.3475)
    # Heading 0.1 rad: the tyre edge is 1.755/2 cos(0.1) across the lane.
    turned = lane_position(1.8, -1.8, 0.1, TRACK, MARKING)
    assert turned.dlc_left == pytest.approx(1.8 - 0.075 - 0.8775 * np.cos(0.1))
    assert dlc(-0.2, 0.0, TRACK, MARKING) == pytest.approx(-0.2 - 0.075 - 0.8775)


def test_lane_position_rejects_swapped_markings() -> None:
    with pytest.raises(ValueError, match="left marking must lie left"):
        lane_position(-1.8, 1.8, 0.0, TRACK)


# ---------------------------------------------------------------- the float geometry against numpy
# fit_marking back-projects point by point in plain floats and fits with polyfit's own steps;
# the oracle is the vectorised camera model and numpy's polyfit over the same points.


def _numpy_fit(points: np.ndarray, cam: CameraModel, sigma: np.ndarray | None) -> tuple | None:
    gx, gy = cam.image_to_ground(points[:, 0].astype(np.float64), points[:, 1].astype(np.float64))
    keep = np.isfinite(gx) & np.isfinite(gy) & (gx >= 0.0) & (gx <= 40.0)
    if np.count_nonzero(keep) < 2:
        return None
    x, y = gx[keep], gy[keep]
    spx = np.ones_like(x) if sigma is None else sigma.astype(np.float64)[keep]
    spx = np.maximum(np.nan_to_num(spx, nan=0.5), 0.5)
    w = 1.0 / (spx * np.maximum(x - cam.mount_forward, cam.mount_height) / cam.fx)
    span = float(x.max() - x.min())
    if x.size >= 5 and span >= 12.0:
        c = np.polynomial.polynomial.polyfit(x, y, 2, w=w)
        return float(c[0]), float(c[1]), float(2.0 * c[2]), x.size, x.min(), x.max()
    if span > 0.0:
        c = np.polynomial.polynomial.polyfit(x, y, 1, w=w)
        return float(c[0]), float(c[1]), 0.0, x.size, x.min(), x.max()
    return None


CAMERAS = (
    CameraModel.culane().scaled_to(976, 351),
    CameraModel(
        pitch=0.04, yaw=-0.02, mount_height=1.4, mount_lateral=0.3, mount_forward=0.6
    ).scaled_to(976, 351),
)


@settings(max_examples=300, deadline=None)
@given(
    cam=st.sampled_from(CAMERAS),
    c0=st.floats(-4.0, 4.0),
    c1=st.floats(-0.08, 0.08),
    c2=st.floats(-1.0 / 250.0, 1.0 / 250.0),
    x=st.lists(st.floats(0.5, 60.0), min_size=1, max_size=25, unique=True),
    noise=st.lists(st.floats(-0.2, 0.2), min_size=25, max_size=25),
    sigma=st.one_of(
        st.none(),
        st.lists(st.one_of(st.floats(0.0, 4.0), st.just(float("nan"))), min_size=25, max_size=25),
    ),
)
def test_the_fit_is_numpys_polyfit_to_the_last_bit(
    cam: CameraModel,
    c0: float,
    c1: float,
    c2: float,
    x: list[float],
    noise: list[float],
    sigma: list[float] | None,
) -> None:
    xa = np.asarray(x)
    y = c0 + c1 * xa + 0.5 * c2 * xa * xa + np.asarray(noise[: len(x)])
    u, v = cam.ground_to_image(xa, y)
    pts = np.column_stack([u, v]).astype(np.float32)  # as the tracker's points are
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    sig = None if sigma is None else np.asarray(sigma[: len(pts)], dtype=np.float32)
    want = _numpy_fit(pts, cam, sig)
    got = fit_marking(pts, cam, sig)
    if want is None:
        assert got is None
        return
    assert got is not None
    assert (got.n_points, got.x_min, got.x_max) == (want[3], want[4], want[5])
    # to the last bit: a coefficient on a CAN signal's rounding boundary must round the same
    assert (got.c0, got.c1, got.c2) == want[:3]


@dataclass
class _FakeLane:
    """A tracked lane as fit_lane reads it (pyroneld.Lane's fields)."""

    points: np.ndarray
    point_sigma: np.ndarray
    seen: bool = True

    def polyline(self, row_step: float = 1.0) -> np.ndarray:
        return self.points[::-1]


def _lane(cam: CameraModel, c0: float, c1: float, c2: float, n: int, seed: int) -> _FakeLane:
    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(2.0, 45.0, n))
    y = c0 + c1 * x + 0.5 * c2 * x * x + rng.normal(0.0, 0.05, n)
    u, v = cam.ground_to_image(x, y)
    sigma = rng.uniform(0.0, 3.0, n).astype(np.float32)
    return _FakeLane(np.column_stack([u, v]).astype(np.float32), sigma, seen=bool(seed % 5))


@settings(max_examples=200, deadline=None)
@given(
    cam=st.sampled_from(CAMERAS),
    n=st.tuples(st.integers(1, 30), st.integers(1, 30)),
    same_n=st.booleans(),
    seeds=st.tuples(st.integers(0, 2**32 - 1), st.integers(0, 2**32 - 1)),
    c2=st.floats(-1.0 / 250.0, 1.0 / 250.0),
)
def test_lanes_fitted_together_fit_as_each_alone(
    cam: CameraModel, n: tuple[int, int], same_n: bool, seeds: tuple[int, int], c2: float
) -> None:
    """fit_lanes takes the least squares of lanes of one length and degree in one numpy call
    (a stack of matrices): each fit must be bit for bit the one numpy's polyfit gives it alone."""
    left = _lane(cam, 1.8, 0.01, c2, n[0], seeds[0])
    right = _lane(cam, -1.8, 0.01, c2, n[0] if same_n else n[1], seeds[1])
    together = fit_lanes([left, None, right], cam)
    assert together[1] is None
    for lane, got in ((left, together[0]), (right, together[2])):
        alone = fit_lane(lane, cam)
        assert got == alone
        if lane.seen and got is not None and got.seen:
            want = _numpy_fit(lane.points, cam, lane.point_sigma)
            assert want is not None
            assert (got.c0, got.c1, got.c2) == want[:3]


# The lane messages' steps of C0, C1, C2 (ldw.dbc), which the pipeline rounds the fits to.
STEPS = (0.005, 0.00025, 5e-6)


def _raw(fit: MarkingFit, steps: tuple[float, float, float]) -> tuple[int, ...]:
    return tuple(round(v / s) for v, s in zip((fit.c0, fit.c1, fit.c2), steps, strict=True))


@settings(max_examples=300, deadline=None)
@given(
    cam=st.sampled_from(CAMERAS),
    n=st.integers(1, 30),
    seed=st.integers(0, 2**32 - 1),
    c0=st.floats(-4.0, 4.0),
    c1=st.floats(-0.08, 0.08),
    c2=st.floats(-1.0 / 250.0, 1.0 / 250.0),
)
def test_a_fit_for_rounding_rounds_as_polyfit(
    cam: CameraModel, n: int, seed: int, c0: float, c1: float, c2: float
) -> None:
    """With ``rounding`` the fit comes from the normal equations: its coefficients round to
    the steps as polyfit's do, and differ from them by a tiny fraction of a step."""
    lane = _lane(cam, c0, c1, c2, n, seed)
    (exact,) = fit_lanes([lane], cam)
    (fast,) = fit_lanes([lane], cam, rounding=STEPS)
    if exact is None:
        assert fast is None
        return
    assert fast is not None
    assert (fast.x_min, fast.x_max, fast.n_points, fast.seen) == (
        exact.x_min,
        exact.x_max,
        exact.n_points,
        exact.seen,
    )
    assert _raw(fast, STEPS) == _raw(exact, STEPS)
    got, want = (fast.c0, fast.c1, fast.c2), (exact.c0, exact.c1, exact.c2)
    for a, b, step in zip(got, want, STEPS, strict=True):
        assert abs(a - b) <= 1e-6 * step


@pytest.mark.parametrize("seed", range(5))
def test_a_coefficient_on_a_rounding_boundary_is_polyfits_to_the_last_bit(seed: int) -> None:
    """Steps chosen so that polyfit's c0, c1 and c2 each lie on a rounding boundary (half a
    step between two multiples), where a difference in the last bit decides the rounding:
    the fit must then be polyfit's itself."""
    cam = CAMERAS[seed % 2]
    lane = _lane(cam, 1.7, -0.02, 1.0 / 600.0, 12, seed)
    (exact,) = fit_lanes([lane], cam)
    assert exact is not None
    steps = (exact.c0 / 340.5, exact.c1 / -80.5, exact.c2 / 333.5)
    (fast,) = fit_lanes([lane], cam, rounding=steps)
    assert fast == exact
