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

import functools
import math
import sys
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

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
    """

    c0: float
    c1: float
    c2: float
    x_min: float
    x_max: float
    n_points: int
    rms: float
    seen: bool

    # Both read many times per frame by the filter: computed once.
    @functools.cached_property
    def distance(self) -> float:
        """Perpendicular distance of the marking centre from the vehicle reference point,
        signed like y (m, positive left): ``c0 / sqrt(1 + c1^2)``."""
        return self.c0 / math.hypot(1.0, self.c1)

    @functools.cached_property
    def heading(self) -> float:
        """Heading of the marking relative to the vehicle's x axis at the axle (rad)."""
        return math.atan(self.c1)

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


# The last camera's projection: a run uses one camera for thousands of frames.
_projection: tuple[CameraModel, _GroundProjection] | None = None
_EPS = float(np.finfo(np.float64).eps)


def _projection_of(camera: CameraModel) -> _GroundProjection:
    global _projection
    last = _projection
    if last is not None and last[0] is camera:
        return last[1]
    proj = _GroundProjection.of(camera)
    _projection = (camera, proj)
    return proj


def _weighted_polyfit(
    x: list[float], y: list[float], w: list[float], deg: int
) -> tuple[float, float, float]:
    """Coefficients (c0, c1, c2) of ``c0 + c1 x + c2 x^2`` (c2 = 0 for ``deg`` 1) minimising
    ``sum((w (y - p(x)))^2)``: ``numpy.polynomial.polynomial.polyfit(x, y, deg, w=w)`` to the
    last bit, its own steps (column-scaled Vandermonde matrix, SVD least squares with rcond
    ``len(x) * eps``) without its argument checks.

    Not a closed form on purpose: a fitted heading on a CAN signal's rounding boundary (the
    lane-output detector's quantised points give such slopes) must round as it always has.
    """
    xa = np.array(x)
    v = np.empty((deg + 1, xa.size))
    v[0] = 1.0
    v[1] = xa
    if deg == 2:
        v[2] = v[1] * xa
    wa = np.array(w)
    lhs = v * wa
    rhs = np.array(y) * wa
    scl = np.sqrt(np.square(lhs).sum(1))
    scl[scl == 0] = 1
    c = np.linalg.lstsq(lhs.T / scl, rhs, xa.size * _EPS)[0] / scl
    return float(c[0]), float(c[1]), float(c[2]) if deg == 2 else 0.0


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
    proj = _projection_of(camera)
    cx, cy, fx, fy = proj.cx, proj.cy, proj.fx, proj.fy
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = proj.rot
    height, forward, lateral = proj.height, proj.forward, proj.lateral
    # tolist() turns float32 into the same doubles numpy's conversion gives
    pts = np.asarray(points_px).reshape(-1, 2).tolist()
    sig = [1.0] * len(pts) if sigma_px is None else np.asarray(sigma_px).reshape(-1).tolist()
    isfinite = math.isfinite
    big = sys.float_info.max
    xs: list[float] = []
    ys: list[float] = []
    ws: list[float] = []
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
        if not (MIN_FIT_RANGE_M <= gx <= max_range_m and isfinite(gx) and isfinite(gy)):
            continue
        # The sigma floor, which NaN and -inf fall to; +inf is the largest float (as numpy's
        # nan_to_num makes it).
        if not s >= MIN_POINT_SIGMA_PX:
            s = MIN_POINT_SIGMA_PX
        elif s > big:
            s = big
        xs.append(gx)
        ys.append(gy)
        ws.append(1.0 / (s * max(gx - forward, height) / fx))
    n = len(xs)
    if n < MIN_FIT_POINTS:
        return None
    x_min, x_max = min(xs), max(xs)
    span = x_max - x_min
    if n >= CURVE_FIT_MIN_POINTS and span >= CURVE_FIT_MIN_SPAN_M:
        c0, c1, coef2 = _weighted_polyfit(xs, ys, ws, 2)
        c2 = 2.0 * coef2
    elif span > 0.0:
        c0, c1, _ = _weighted_polyfit(xs, ys, ws, 1)
        c2 = 0.0
    else:
        return None
    half_c2 = 0.5 * c2
    sq = 0.0
    for xi, yi in zip(xs, ys, strict=True):
        r = yi - (c0 + c1 * xi + half_c2 * xi * xi)
        sq += r * r
    return MarkingFit(c0, c1, c2, x_min, x_max, n, math.sqrt(sq / n), seen)


def fit_lane(lane: LaneLike | None, camera: CameraModel) -> MarkingFit | None:
    """The marking of one tracked lane.

    A lane detected in this frame is fitted from its own points (weighted by their ridge
    sigmas): they carry no tracking lag. A lane the tracker carries over from earlier frames
    (``seen`` false) is fitted from its drawn polyline.
    """
    if lane is None:
        return None
    if lane.seen and len(lane.points) >= MIN_FIT_POINTS:
        fit = fit_marking(lane.points, camera, lane.point_sigma, seen=True)
        if fit is not None:
            return fit
    return fit_marking(lane.polyline(), camera, None, seen=False)


@dataclass(frozen=True)
class MeasuredPosition:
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
