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

    @property
    def distance(self) -> float:
        """Perpendicular distance of the marking centre from the vehicle reference point,
        signed like y (m, positive left): ``c0 / sqrt(1 + c1^2)``."""
        return float(self.c0 / np.hypot(1.0, self.c1))

    @property
    def heading(self) -> float:
        """Heading of the marking relative to the vehicle's x axis at the axle (rad)."""
        return float(np.arctan(self.c1))

    def lateral(self, x: FloatArray | float) -> FloatArray:
        """``y(x)`` of the fitted marking (m)."""
        xa = np.asarray(x, dtype=np.float64)
        return self.c0 + self.c1 * xa + 0.5 * self.c2 * xa * xa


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
    pts = np.asarray(points_px, dtype=np.float64).reshape(-1, 2)
    gx, gy = camera.image_to_ground(pts[:, 0], pts[:, 1])
    # Distance ahead of the front axle: the camera's own x is relative to the axle already.
    keep = np.isfinite(gx) & np.isfinite(gy) & (gx >= MIN_FIT_RANGE_M) & (gx <= max_range_m)
    if np.count_nonzero(keep) < MIN_FIT_POINTS:
        return None
    x, y = gx[keep], gy[keep]
    if sigma_px is None:
        spx = np.ones_like(x)
    else:
        spx = np.asarray(sigma_px, dtype=np.float64).reshape(-1)[keep]
    spx = np.maximum(np.nan_to_num(spx, nan=MIN_POINT_SIGMA_PX), MIN_POINT_SIGMA_PX)
    sigma_m = spx * np.maximum(x - camera.mount_forward, camera.mount_height) / camera.fx
    weights = 1.0 / sigma_m
    span = float(x.max() - x.min())
    if x.size >= CURVE_FIT_MIN_POINTS and span >= CURVE_FIT_MIN_SPAN_M:
        coef = np.polynomial.polynomial.polyfit(x, y, 2, w=weights)
        c0, c1, c2 = float(coef[0]), float(coef[1]), float(2.0 * coef[2])
    elif span > 0.0:
        coef = np.polynomial.polynomial.polyfit(x, y, 1, w=weights)
        c0, c1, c2 = float(coef[0]), float(coef[1]), 0.0
    else:
        return None
    fit = MarkingFit(c0, c1, c2, float(x.min()), float(x.max()), int(x.size), 0.0, seen)
    resid = y - fit.lateral(x)
    return MarkingFit(
        c0, c1, c2, fit.x_min, fit.x_max, fit.n_points, float(np.sqrt(np.mean(resid**2))), seen
    )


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
    return float(marking_distance - marking_width / 2.0 - track_width / 2.0 * np.cos(heading))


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
