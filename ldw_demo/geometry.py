"""Tracked lanes in map pixels -> lane markings on the road, in metres (one frame, no state).

Each ego lane from the tracker is back-projected onto flat ground with the one camera model of
the project (:class:`pyroneld.camera.CameraModel`, at map resolution) and fitted with the
common camera convention of lane-marking sensors::

    y(x) = c0 + c1 * x + c2 * x**2 / 2

in the vehicle frame of ISO 8855 (x forward, y to the left, origin on the ground below the
centre of the front axle): ``c0`` is the lateral position of the marking centre at the axle (m),
``c1`` its heading relative to the vehicle (slope, ~rad), ``c2`` its curvature (1/m).

From the two markings follow, normal to the lane: the perpendicular distance of each marking
from the vehicle reference point, the lane width (marking centre to centre), the vehicle's
lateral offset from the lane centre, its heading relative to the lane and, for each side, the
distance from the outer edge of the front tyre to the inner edge of the marking (DLC, positive
inside the lane). :mod:`ldw_demo.motion` adds the time filtering (rate of departure, TLC).
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple, Protocol

import numpy as np
from numpy.typing import NDArray

from ldw_demo._ground_fit import NO_FIT, GroundFit
from pyroneld.camera import CameraModel

FloatArray = NDArray[np.float64]

# Fit range ahead of the front axle (m). The nearest map row of the CULane-like camera sees the
# road about 2 m ahead; beyond ~40 m one map pixel spans more than 10 cm across the lane at
# 976 px width (X / fx with fx ~ 300 px), so far points add little but perspective error.
MIN_FIT_RANGE_M = 0.0
MAX_FIT_RANGE_M = 40.0
# A quadratic (curvature) term is only fitted over at least this span of distances (m) and
# this many points; shorter fits keep c2 = 0 (a straight line), as curvature is not observable
# over a few metres.
CURVE_FIT_MIN_SPAN_M = 12.0
CURVE_FIT_MIN_POINTS = 5
MIN_FIT_POINTS = 2
# Lateral noise of a point: its ridge sigma (px, spec section 2.5) times the ground footprint of
# a pixel, X / fx metres at distance X; sigmas below this floor (sub-pixel fits, or the RONELD
# preset without variances) are raised to it (px).
MIN_POINT_SIGMA_PX = 0.5

# Default paint width of a lane marking (m): normal line width of MUTCD section 3A.05
# (4-6 in.), the synthetic road's default (pyroneld.synth.road.DEFAULT_MARKING_WIDTH_M).
DEFAULT_MARKING_WIDTH_M = 0.15


class LaneLike(Protocol):
    """What the geometry reads from a tracked lane (:class:`pyroneld.Lane` has it all)."""

    @property
    def seen(self) -> bool: ...
    @property
    def points(self) -> NDArray[np.float32]: ...
    @property
    def point_sigma(self) -> NDArray[np.float32]: ...
    def polyline(self, row_step: float = ...) -> NDArray[np.float32]: ...


@dataclass(frozen=True)
class MarkingFit:
    """One marking on the road: ``y(x) = c0 + c1 x + c2 x^2 / 2`` (m, vehicle frame).

    ``x_min``/``x_max``: distances ahead covered by the fitted points (m); ``n_points``: points
    used; ``rms``: RMS lateral residual of the fit (m); ``seen``: fitted from this frame's
    detection (False: from the tracker's carried lane).

    Derived, as the filter reads them many times per frame: ``distance``, the perpendicular
    distance of the marking centre from the vehicle reference point, signed like y (m,
    positive left): ``c0 / sqrt(1 + c1^2)``; ``heading``, the heading of the marking relative to
    the vehicle's x axis at the axle (rad): ``atan(c1)``.
    """

    c0: float
    c1: float
    c2: float
    x_min: float
    x_max: float
    n_points: int
    rms: float
    seen: bool
    distance: float = field(init=False, repr=False, compare=False)
    heading: float = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # computed once, when made (functools.cached_property costs several times as much)
        object.__setattr__(self, "distance", self.c0 / math.hypot(1.0, self.c1))
        object.__setattr__(self, "heading", math.atan(self.c1))

    def lateral(self, x: FloatArray | float) -> FloatArray:
        """``y(x)`` of the fitted marking (m)."""
        xa = np.asarray(x, dtype=np.float64)
        return self.c0 + self.c1 * xa + 0.5 * self.c2 * xa * xa


@dataclass(frozen=True)
class _GroundProjection:
    """:meth:`CameraModel.image_to_ground` of one camera as plain floats: the same operations
    in the same order, point by point (a lane has about ten points, where numpy's per-call cost
    is most of the time)."""

    cx: float
    cy: float
    fx: float
    fy: float
    rot: tuple[float, ...]  # the camera's rotation, row by row
    height: float
    forward: float
    lateral: float

    @classmethod
    def of(cls, camera: CameraModel) -> _GroundProjection:
        return cls(
            float(camera.cx),
            float(camera.cy),
            float(camera.fx),
            float(camera.fy),
            tuple(float(v) for v in camera.rotation.reshape(-1)),
            float(camera.mount_height),
            float(camera.mount_forward),
            float(camera.mount_lateral),
        )


_EPS = float(np.finfo(np.float64).eps)


class _CameraCache(NamedTuple):
    """What is made once per camera: its projection's doubles and the compiled fit."""

    camera: CameraModel
    projection: _GroundProjection
    kernel: GroundFit


# The last camera's cache: a run uses one camera for thousands of frames.
_last_camera: _CameraCache | None = None


def _cached(camera: CameraModel) -> _CameraCache:
    global _last_camera
    last = _last_camera
    if last is not None and last.camera is camera:
        return last
    proj = _GroundProjection.of(camera)
    limits = (
        MIN_FIT_RANGE_M,
        MIN_POINT_SIGMA_PX,
        MIN_FIT_POINTS,
        CURVE_FIT_MIN_POINTS,
        CURVE_FIT_MIN_SPAN_M,
        MIN_NORMAL_DET,
        ROUNDING_GUARD_STEPS,
    )
    kernel = GroundFit(
        proj.cx,
        proj.cy,
        proj.fx,
        proj.fy,
        proj.rot,
        proj.height,
        proj.forward,
        proj.lateral,
        limits,
    )
    entry = _CameraCache(camera, proj, kernel)
    _last_camera = entry
    return entry


def _projection_of(camera: CameraModel) -> _GroundProjection:
    return _cached(camera).projection


def _kernel_of(camera: CameraModel) -> GroundFit:
    """The compiled per-cycle fit (:class:`ldw_demo._ground_fit.GroundFit`) of ``camera``:
    its projection's doubles and this module's limits."""
    return _cached(camera).kernel


# A closed-form fit (fit_lanes with ``rounding``) is within about 1e-11 (relative) of polyfit's;
# a fit with a coefficient within this fraction of a rounding step of a boundary is polyfit's,
# so that it rounds as polyfit's does: over 4 orders of magnitude more than the largest
# difference seen (6e-8 of a step, in 45 329 fits of 31 drives; 0.5 % of the fits fell within
# the guard, 15 of which would have rounded one step off without it).
ROUNDING_GUARD_STEPS = 1e-3
# The normal equations are not solved when their determinant is below this fraction of the
# product of their diagonal (clustered points): polyfit's SVD then.
MIN_NORMAL_DET = 1e-9

# numpy's least-squares kernel (the gufunc behind ``numpy.linalg.lstsq``, numpy 2): the same
# LAPACK call on the same matrix, without lstsq's argument handling, which costs about as much
# as the SVD of a ten-point fit. numpy 1 names it differently; lstsq itself is used there.
# It is private, so its absence (an ImportError or no such name) falls back to lstsq itself.
_LSTSQ_KERNEL: np.ufunc | None
try:
    from numpy.linalg import _umath_linalg
except ImportError:  # pragma: no cover - numpy without the private module
    _LSTSQ_KERNEL = None
else:
    _LSTSQ_KERNEL = getattr(_umath_linalg, "lstsq", None)


def _lstsq(a: FloatArray, b: FloatArray, rcond: float) -> list[list[float]]:
    """``numpy.linalg.lstsq(a[k], b[k], rcond)[0]`` of each matrix of the stack ``a`` (numpy's
    own kernel where it has one, which takes the stack in one call)."""
    if _LSTSQ_KERNEL is not None:
        x = _LSTSQ_KERNEL(a, b[..., np.newaxis], rcond, signature="ddd->ddid")[0]
        out: list[list[float]] = x[..., 0].tolist()
        if all(math.isfinite(v) for row in out for v in row):
            return out
        # The SVD did not converge (the kernel then gives NaN): lstsq raises for it.
    return [np.linalg.lstsq(ak, bk, rcond)[0].tolist() for ak, bk in zip(a, b, strict=True)]


class _Samples(NamedTuple):
    """A marking's points on the road: distances ahead ``x`` and lateral positions ``y`` (m),
    and their weights in the fit (1 / lateral sigma, 1/m)."""

    x: list[float]
    y: list[float]
    w: list[float]

    @property
    def degree(self) -> int | None:
        """Degree of the fitted polynomial: 2 over a long enough span, else 1; None when the
        points give no fit (too few, or all at one distance)."""
        n = len(self.x)
        if n < MIN_FIT_POINTS:
            return None
        span = max(self.x) - min(self.x)
        if n >= CURVE_FIT_MIN_POINTS and span >= CURVE_FIT_MIN_SPAN_M:
            return 2
        return 1 if span > 0.0 else None


def _weighted_polyfits(
    samples: Sequence[_Samples], degree: int
) -> list[tuple[float, float, float]]:
    """Coefficients (c0, c1, c2) of ``c0 + c1 x + c2 x^2`` (c2 = 0 for ``degree`` 1)
    minimising ``sum((w (y - p(x)))^2)`` for each of ``samples`` (all of one length):
    ``numpy.polynomial.polynomial.polyfit(x, y, degree, w=w)`` to the last bit, its own steps
    (column-scaled Vandermonde matrix, SVD least squares with rcond ``len(x) * eps``) without
    its argument checks; the weighted columns are made in plain floats (elementwise products,
    as numpy's), the column norms and the least squares by numpy, for all the fits at once.

    Not a closed form on purpose: a fitted heading on a CAN signal's rounding boundary (the
    lane-output detector's quantised points give such slopes) must round as it always has.
    """
    # the weighted Vandermonde matrices, column by column: 1 * w, x * w, (x * x) * w
    cols = []
    for x, _, w in samples:
        cols.append([w, [xi * wi for xi, wi in zip(x, w, strict=True)]])
        if degree == 2:
            cols[-1].append([(xi * xi) * wi for xi, wi in zip(x, w, strict=True)])
    lhs = np.array(cols)
    rhs = np.array([[yi * wi for yi, wi in zip(y, w, strict=True)] for _, y, w in samples])
    scl = np.sqrt(np.square(lhs).sum(2))
    if not scl.all():
        scl[scl == 0] = 1
    coefs = _lstsq(lhs.transpose(0, 2, 1) / scl[:, np.newaxis, :], rhs, len(samples[0].x) * _EPS)
    out = []
    for coef, norms in zip(coefs, scl.tolist(), strict=True):
        c = [ci / s for ci, s in zip(coef, norms, strict=True)]
        out.append((c[0], c[1], c[2] if degree == 2 else 0.0))
    return out


def _ground_samples(
    points_px: NDArray[np.floating],
    camera: CameraModel,
    sigma_px: NDArray[np.floating] | None,
    max_range_m: float,
) -> _Samples:
    """(x, y) map pixels back-projected to the road, with their weights; points off the road
    or out of the fit range are left out."""
    proj = _projection_of(camera)
    cx, cy, fx, fy = proj.cx, proj.cy, proj.fx, proj.fy
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = proj.rot
    height, forward, lateral = proj.height, proj.forward, proj.lateral
    # tolist() turns float32 into the same doubles numpy's conversion gives
    pts = np.asarray(points_px).reshape(-1, 2).tolist()
    sig = [1.0] * len(pts) if sigma_px is None else np.asarray(sigma_px).reshape(-1).tolist()
    isfinite = math.isfinite
    big = sys.float_info.max
    # A distance inside [x_lo, x_hi] is finite: the range check keeps no inf and no NaN.
    x_lo, x_hi = MIN_FIT_RANGE_M, min(max_range_m, big)
    sigma_floor = MIN_POINT_SIGMA_PX
    out = _Samples([], [], [])
    xs, ys, ws = out
    for (u, v), s in zip(pts, sig, strict=True):
        # CameraModel.image_to_ground, one point
        a = (u - cx) / fx
        b = (v - cy) / fy
        dz = r02 * a + r12 * b + r22
        if not dz < 0.0:  # the ray does not meet the road in front of the camera
            continue
        t = -height / dz
        gx = forward + t * (r00 * a + r10 * b + r20)
        gy = lateral + t * (r01 * a + r11 * b + r21)
        # Distance ahead of the front axle: the camera's own x is relative to the axle already.
        if not (x_lo <= gx <= x_hi and isfinite(gy)):
            continue
        # The sigma floor, which NaN and -inf fall to; +inf is the largest float (as numpy's
        # nan_to_num makes it).
        if not s >= sigma_floor:
            s = sigma_floor
        elif s > big:
            s = big
        # the pixel's footprint grows with the distance from the camera, from its height on
        depth = gx - forward
        if depth < height:
            depth = height
        xs.append(gx)
        ys.append(gy)
        ws.append(1.0 / (s * depth / fx))
    return out


def _marking(samples: _Samples, coef: tuple[float, float, float], seen: bool) -> MarkingFit:
    """The fit of ``samples`` with polynomial coefficients ``coef`` (of x^0, x^1, x^2)."""
    c0, c1, c2 = coef[0], coef[1], 2.0 * coef[2]
    xs, ys = samples.x, samples.y
    half_c2 = 0.5 * c2
    sq = 0.0
    for xi, yi in zip(xs, ys, strict=True):
        r = yi - (c0 + c1 * xi + half_c2 * xi * xi)
        sq += r * r
    n = len(xs)
    return MarkingFit(c0, c1, c2, min(xs), max(xs), n, math.sqrt(sq / n), seen)


def _closed_form_polyfit(samples: _Samples, degree: int) -> tuple[float, float, float] | None:
    """The weighted least squares of :func:`_weighted_polyfits` from its normal equations, on
    x scaled to [-1, 1] (a few hundred float operations; within about 1e-11, relative, of
    polyfit's SVD); None where they are too ill-conditioned to trust (MIN_NORMAL_DET)."""
    x, y, w = samples
    lo, hi = min(x), max(x)
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    s0 = s1 = s2 = s3 = s4 = t0 = t1 = t2 = 0.0
    for xi, yi, wi in zip(x, y, w, strict=True):
        v0 = wi * wi  # the squared weight times t^k, t the scaled x
        t = (xi - mid) / half
        v1 = v0 * t
        v2 = v1 * t
        s0 += v0
        s1 += v1
        s2 += v2
        s3 += v2 * t
        s4 += v2 * t * t
        t0 += v0 * yi
        t1 += v1 * yi
        t2 += v2 * yi
    r = mid / half  # back from t to x
    if degree == 1:
        det = s0 * s2 - s1 * s1
        if not abs(det) > MIN_NORMAL_DET * s0 * s2:
            return None
        b0 = (t0 * s2 - s1 * t1) / det
        b1 = (s0 * t1 - s1 * t0) / det
        return b0 - b1 * r, b1 / half, 0.0
    # the symmetric 3 x 3 system by its cofactors
    m00, m01, m02 = s2 * s4 - s3 * s3, s2 * s3 - s1 * s4, s1 * s3 - s2 * s2
    m11, m12, m22 = s0 * s4 - s2 * s2, s1 * s2 - s0 * s3, s0 * s2 - s1 * s1
    det = s0 * m00 + s1 * m01 + s2 * m02
    if not abs(det) > MIN_NORMAL_DET * s0 * s2 * s4:
        return None
    b0 = (m00 * t0 + m01 * t1 + m02 * t2) / det
    b1 = (m01 * t0 + m11 * t1 + m12 * t2) / det
    b2 = (m02 * t0 + m12 * t1 + m22 * t2) / det
    return b0 - b1 * r + b2 * r * r, (b1 - 2.0 * b2 * r) / half, b2 / (half * half)


def _near_rounding(coef: tuple[float, float, float], steps: tuple[float, float, float]) -> bool:
    """Whether c0, c1 or c2 (= 2 coef[2]) lies within ROUNDING_GUARD_STEPS of a step of the
    boundary between two multiples of ``steps`` (where rounding to them could go either way)."""
    for value, step in zip((coef[0], coef[1], 2.0 * coef[2]), steps, strict=True):
        q = value / step
        if abs(q - math.floor(q) - 0.5) < ROUNDING_GUARD_STEPS:
            return True
    return False


def _fit_all(
    markings: Sequence[tuple[_Samples, int, bool] | None],
    rounding: tuple[float, float, float] | None = None,
) -> list[MarkingFit | None]:
    """Each (samples, degree, seen) fitted, or None for None; the fits of one length and degree
    in one least-squares call. With ``rounding`` (see :func:`fit_lanes`), in closed form
    where that rounds as polyfit."""
    out: list[MarkingFit | None] = [None] * len(markings)
    groups: dict[tuple[int, int], list[tuple[int, _Samples, bool]]] = {}
    for k, job in enumerate(markings):
        if job is None:
            continue
        samples, degree, seen = job
        if rounding is not None:
            coef = _closed_form_polyfit(samples, degree)
            if coef is not None and not _near_rounding(coef, rounding):
                out[k] = _marking(samples, coef, seen)
                continue
        groups.setdefault((len(samples.x), degree), []).append((k, samples, seen))
    for (_, degree), members in groups.items():
        coefs = _weighted_polyfits([samples for _, samples, _ in members], degree)
        for (k, samples, seen), coef in zip(members, coefs, strict=True):
            out[k] = _marking(samples, coef, seen)
    return out


def fit_marking(
    points_px: NDArray[np.floating],
    camera: CameraModel,
    sigma_px: NDArray[np.floating] | None = None,
    *,
    seen: bool = True,
    max_range_m: float = MAX_FIT_RANGE_M,
) -> MarkingFit | None:
    """Back-project (x, y) map pixels to the road and fit the marking; None if too few points.

    ``camera`` must be the camera at the maps' resolution (``CameraModel.scaled_to``).
    ``sigma_px``: per-point ridge sigma (px) for the weights, or None for equal pixel noise.
    """
    samples = _ground_samples(points_px, camera, sigma_px, max_range_m)
    degree = samples.degree
    return None if degree is None else _fit_all([(samples, degree, seen)])[0]


def _lane_samples(lane: LaneLike, camera: CameraModel) -> tuple[_Samples, int, bool] | None:
    """What :func:`fit_lane` fits: (samples, degree, seen), or None when there is no fit."""
    points = lane.points if lane.seen else None
    if points is not None and len(points) >= MIN_FIT_POINTS:
        samples = _ground_samples(points, camera, lane.point_sigma, MAX_FIT_RANGE_M)
        degree = samples.degree
        if degree is not None:
            return samples, degree, True
    samples = _ground_samples(lane.polyline(), camera, None, MAX_FIT_RANGE_M)
    degree = samples.degree
    return None if degree is None else (samples, degree, False)


def fit_lanes(
    lanes: Sequence[LaneLike | None],
    camera: CameraModel,
    *,
    rounding: tuple[float, float, float] | None = None,
    compiled: bool = True,
) -> list[MarkingFit | None]:
    """:func:`fit_lane` of each lane, their least squares in one numpy call where they have
    as many points and the same degree (the two ego lanes of a frame, mostly): the same fits,
    for half the calls.

    ``rounding``: the steps (m, rad, 1/m) the caller rounds c0, c1 and c2 to (the CAN
    signals' scaling). With it, a fit comes from its normal equations in closed form (an
    order of magnitude faster than numpy's SVD, within about 1e-11 of it), except where a
    coefficient lies within ROUNDING_GUARD_STEPS of a rounding boundary: that fit is numpy's
    polyfit, as without ``rounding``. So the rounded coefficients are always polyfit's (a
    heading on a boundary, which the lane-output detector's quantised points give, rounds as
    it always has); the unrounded ones differ in their last digits.

    With ``rounding``, each lane's back-projection, closed form, guard and residual run in the
    compiled kernel (:mod:`ldw_demo._ground_fit`: the same double operations in the same
    order, so the same fits to the bit); ``compiled=False`` runs their Python, the kernel's
    reference.
    """
    if rounding is None or not compiled:
        return _fit_all(
            [None if lane is None else _lane_samples(lane, camera) for lane in lanes], rounding
        )
    kernel = _kernel_of(camera)
    out: list[MarkingFit | None] = []
    reference: list[tuple[int, LaneLike]] = []
    for k, lane in enumerate(lanes):
        fit = None if lane is None else _compiled_lane_fit(kernel, lane, rounding)
        if fit is _REFERENCE_FIT and lane is not None:
            reference.append((k, lane))
            fit = None
        out.append(fit)
    if reference:
        # the lanes the closed form does not decide, as the Python reference fits them
        jobs = [_lane_samples(lane, camera) for _, lane in reference]
        for (k, _), fit in zip(reference, _fit_all(jobs, rounding), strict=True):
            out[k] = fit
    return out


# What _compiled_lane_fit returns for a lane it leaves to the Python reference.
_REFERENCE_FIT = MarkingFit(0.0, 0.0, 0.0, 0.0, 0.0, 0, 0.0, False)


def _compiled_lane_fit(
    kernel: GroundFit, lane: LaneLike, rounding: tuple[float, float, float]
) -> MarkingFit | None:
    """:func:`_lane_samples` and :func:`_fit_all` of one lane with ``rounding``, in the
    compiled kernel: the marking, None without one, or _REFERENCE_FIT where the closed form
    does not decide it (its points or polyline are then fitted by the reference)."""
    if lane.seen:
        points = lane.points
        if len(points) >= MIN_FIT_POINTS:
            fit = kernel.fit(points, lane.point_sigma, MAX_FIT_RANGE_M, rounding)
            if type(fit) is tuple:
                return MarkingFit(*fit, True)
            if fit != NO_FIT:
                return _REFERENCE_FIT
    fit = kernel.fit(lane.polyline(), None, MAX_FIT_RANGE_M, rounding)
    if type(fit) is tuple:
        return MarkingFit(*fit, False)
    return None if fit == NO_FIT else _REFERENCE_FIT


def fit_lane(lane: LaneLike | None, camera: CameraModel) -> MarkingFit | None:
    """The marking of one tracked lane.

    A lane detected in this frame is fitted from its own points (weighted by their ridge
    sigmas): they carry no tracking lag. A lane the tracker carries over from earlier frames
    (``seen`` false) is fitted from its drawn polyline.
    """
    return fit_lanes([lane], camera)[0]


class MeasuredPosition(NamedTuple):
    """Where the vehicle is between two markings (m, rad), normal to the lane, as measured from
    the tracked lanes (the simulator's truth of it is :class:`pyroneld.synth.truth.LanePosition`).

    ``offset``: vehicle reference point relative to the lane centre (positive left);
    ``lane_width``: marking centre to marking centre; ``heading``: vehicle heading relative to
    the lane (positive left); ``dlc_left``/``dlc_right``: outer edge of the front tyre to the
    inner edge of the marking, positive inside.
    """

    offset: float
    lane_width: float
    heading: float
    dlc_left: float
    dlc_right: float


def dlc(
    marking_distance: float,
    heading: float,
    track_width: float,
    marking_width: float = DEFAULT_MARKING_WIDTH_M,
) -> float:
    """Distance to line crossing of one side (m, positive inside).

    ``marking_distance``: perpendicular distance of that side's marking centre from the vehicle
    reference point, positive while the marking lies on its own side (left marking to the left,
    right marking to the right). The outer tyre edge lies ``track_width / 2`` along the axle,
    i.e. ``track_width / 2 * cos(heading)`` across the lane.
    """
    return float(marking_distance - marking_width / 2.0 - track_width / 2.0 * math.cos(heading))


def lane_position(
    left_distance: float,
    right_distance: float,
    heading: float,
    track_width: float,
    marking_width: float = DEFAULT_MARKING_WIDTH_M,
) -> MeasuredPosition:
    """Offset, lane width and DLCs from the two markings' perpendicular distances (m)."""
    if not left_distance > right_distance:
        raise ValueError(
            f"the left marking must lie left of the right one, got distances "
            f"{left_distance:+.3f} m and {right_distance:+.3f} m"
        )
    width = left_distance - right_distance
    offset = -(left_distance + right_distance) / 2.0
    return MeasuredPosition(
        offset=float(offset),
        lane_width=float(width),
        heading=float(heading),
        dlc_left=dlc(width / 2.0 - offset, heading, track_width, marking_width),
        dlc_right=dlc(width / 2.0 + offset, heading, track_width, marking_width),
    )
