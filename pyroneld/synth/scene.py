"""Per-frame geometry: where each road marking appears in the image, row by row.

For one vehicle state, every marking is sampled on the road ahead, moved into the vehicle frame,
projected with the camera model and resampled at whole image rows. The renderer draws the
network's response from these rows; the ground truth takes its lane polylines (camera pixels)
from the same projection.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pyroneld.camera import CameraModel
from pyroneld.synth.road import Marking, MarkingStyle, Road, lateral_offsets
from pyroneld.synth.vehicle import VehicleState

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

# Distances ahead of the vehicle at which markings are sampled (m): dense near the camera, where
# one metre spans many image rows, sparse far away. Between samples the image polyline is
# linear; on a 600 m radius that is off the true curve by under 0.01 px at every distance.
NEAR_STEP_M = 0.25
NEAR_LIMIT_M = 10.0
MID_STEP_M = 1.0
MID_LIMIT_M = 60.0
FAR_STEP_M = 4.0
START_AHEAD_M = 0.5
# Farthest road distance drawn in the maps (m). In the CULane sample the network's ridges reach
# the vanishing point (docs/SYNTH.md); 300 m is within 1.2 rows of the horizon at map scale.
DEFAULT_MAX_DISTANCE_M = 300.0
# Steepest flatness drawn, as |dx/dy| (px per row; 8 = 7 degrees from horizontal). Lane lines
# in the CULane sample stay below 3 px per row; lines two lanes away reach about 5.
MAX_SLOPE_PX_PER_ROW = 8.0
# CULane annotations stop short of the horizon: in the sample the ground-truth lines end a median
# of 18 camera rows below the vanishing point (docs/SYNTH.md).
GT_TOP_MARGIN_ROWS = 18.0
# CULane ground truth holds one point every 10 camera rows, from the bottom edge (row = height).
GT_ROW_STEP = 10.0


@dataclass(frozen=True)
class MarkingRows:
    """One marking resampled at whole rows of an image.

    ``rows``: row indices (top to bottom); ``x``: column of the marking centre; ``paint``:
    horizontal width of the paint (px); ``slope``: dx/dy of the centre line (px per row);
    ``s``: road arc length of the marking point (m); ``distance``: distance ahead of the
    vehicle (m). All arrays have the length of ``rows``.
    """

    rows: IntArray
    x: FloatArray
    paint: FloatArray
    slope: FloatArray
    s: FloatArray
    distance: FloatArray

    @property
    def empty(self) -> bool:
        return self.rows.size == 0


@dataclass(frozen=True)
class ProjectedMarking:
    """A marking sampled ahead of the vehicle and projected into camera pixels."""

    marking: Marking
    u: FloatArray  # camera column of the centre line
    v: FloatArray  # camera row of the centre line
    u_left: FloatArray  # camera column of the left paint edge
    v_left: FloatArray
    u_right: FloatArray
    v_right: FloatArray
    s: FloatArray  # arc length of the samples (m)
    forward: FloatArray  # distance ahead of the vehicle reference point (m)

    @property
    def style(self) -> MarkingStyle:
        return self.marking.style

    def rows(self, scale_x: float, scale_y: float, first_row: int, height: int) -> MarkingRows:
        """Resample at whole rows of an image scaled by (scale_x, scale_y) from the camera's.

        Only rows ``first_row .. height - 1`` that the marking's visible part covers are kept.
        """
        run = _visible_run(self.v)
        if run.stop - run.start < 2:
            return _no_rows()
        # Samples run near to far (rows decreasing); np.interp needs increasing rows.
        v = self.v[run][::-1] * scale_y
        u = self.u[run][::-1] * scale_x
        s = self.s[run][::-1]
        fwd = self.forward[run][::-1]
        lo = max(int(np.ceil(v[0])), first_row)
        hi = min(int(np.floor(v[-1])), height - 1)
        if hi < lo:
            return _no_rows()
        rows = np.arange(lo, hi + 1, dtype=np.int64)
        rf = rows.astype(np.float64)
        x = np.interp(rf, v, u)
        xl = _edge(self.u_left, self.v_left, run, rf, scale_x, scale_y)
        xr = _edge(self.u_right, self.v_right, run, rf, scale_x, scale_y)
        paint = np.abs(xr - xl)
        slope = _gradient(x)
        # Drop the far part where the line lies flatter than MAX_SLOPE_PX_PER_ROW (e.g. a curve
        # bending away near the horizon): one centre per row cannot draw it.
        flat = np.nonzero(np.abs(slope) > MAX_SLOPE_PX_PER_ROW)[0]
        keep = slice(int(flat[-1]) + 1 if flat.size else 0, None)
        return MarkingRows(
            rows=rows[keep],
            x=x[keep],
            paint=paint[keep],
            slope=slope[keep],
            s=np.interp(rf, v, s)[keep],
            distance=np.interp(rf, v, fwd)[keep],
        )

    def polyline(
        self, max_forward: float, row_step: float = GT_ROW_STEP, bottom: float | None = None
    ) -> FloatArray:
        """Camera-pixel points (x, y) of the centre line every ``row_step`` rows, from ``bottom``
        upwards, for the part at most ``max_forward`` m ahead; shape (N, 2)."""
        run = _visible_run(self.v)
        v = self.v[run]
        u = self.u[run]
        near = self.forward[run] <= max_forward
        v, u = v[near][::-1], u[near][::-1]
        if v.size < 2:
            return np.zeros((0, 2))
        start = v[-1] if bottom is None else min(bottom, v[-1])
        ys = np.arange(start, v[0], -row_step)
        if ys.size == 0:
            return np.zeros((0, 2))
        xs = np.interp(ys, v, u)
        return np.column_stack([xs, ys])


def sample_distances(max_distance: float) -> FloatArray:
    """Distances ahead (m) at which markings are sampled."""
    near = np.arange(START_AHEAD_M, NEAR_LIMIT_M, NEAR_STEP_M)
    mid = np.arange(NEAR_LIMIT_M, MID_LIMIT_M, MID_STEP_M)
    far = np.arange(MID_LIMIT_M, max_distance + FAR_STEP_M, FAR_STEP_M)
    return np.concatenate([near, mid, far])


def world_to_vehicle(
    state: VehicleState, x: FloatArray, y: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """World points (m) in the vehicle frame of ``state`` (x forward, y left)."""
    dx = x - state.x
    dy = y - state.y
    c, s = np.cos(state.yaw), np.sin(state.yaw)
    return dx * c + dy * s, -dx * s + dy * c


def project_markings(
    road: Road,
    state: VehicleState,
    camera: CameraModel,
    markings: Sequence[Marking],
    max_distance: float = DEFAULT_MAX_DISTANCE_M,
) -> list[ProjectedMarking]:
    """Sample and project ``markings`` (road markings or false lines) for one vehicle state.

    Every marking is sampled on one grid of the road ahead and projected in one vectorised
    call over (markings, 3 lines, samples); limited ones (false lines, road-works paint) keep
    the samples within their own extent and are left out with fewer than two.
    """
    if not markings:
        return []
    ahead = sample_distances(max_distance)
    s_grid = state.s + ahead
    cx, cy, heading = road.pose(s_grid)
    d = _three_lines(markings, s_grid)
    u, v, fwd = _project(state, camera, cx, cy, np.sin(heading), np.cos(heading), d)
    out: list[ProjectedMarking] = []
    for i, mk in enumerate(markings):
        if not (np.isfinite(mk.s_start) or np.isfinite(mk.s_end)):
            out.append(_projected(mk, u[i], v[i], fwd[i], s_grid))
            continue
        sel = (s_grid >= mk.s_start) & (s_grid <= mk.s_end)
        if np.count_nonzero(sel) < 2:
            continue
        out.append(_projected(mk, u[i][:, sel], v[i][:, sel], fwd[i][:, sel], s_grid[sel]))
    return out


def _three_lines(markings: Sequence[Marking], s: FloatArray) -> FloatArray:
    """Lateral offsets of each marking's centre line and left and right paint edges, shape
    (markings, 3, N)."""
    d = lateral_offsets(markings, s)[:, None, :]
    half = np.array([0.5 * mk.style.width for mk in markings])[:, None, None]
    return np.concatenate([d, d + half, d - half], axis=1)


def _project(
    state: VehicleState,
    camera: CameraModel,
    cx: FloatArray,
    cy: FloatArray,
    sin_h: FloatArray,
    cos_h: FloatArray,
    d: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    wx, wy = world_to_vehicle(state, cx - d * sin_h, cy + d * cos_h)
    u, v = camera.ground_to_image(wx, wy)
    return u, v, wx


def _projected(
    mk: Marking, u: FloatArray, v: FloatArray, fwd: FloatArray, s: FloatArray
) -> ProjectedMarking:
    return ProjectedMarking(
        marking=mk,
        u=u[0],
        v=v[0],
        u_left=u[1],
        v_left=v[1],
        u_right=u[2],
        v_right=v[2],
        s=s,
        forward=fwd[0],
    )


def map_markings(road: Road, lane: int) -> tuple[int | None, int | None, int | None, int | None]:
    """Road-marking index shown by each of the K = 4 maps for a vehicle in ``lane``.

    Maps are far-left, ego-left, ego-right, far-right relative to the current lane (spec
    section 1): the ego lane's markings are ``lane`` and ``lane + 1``; None where the road has
    no such marking.
    """
    out: list[int | None] = []
    for j in (lane - 1, lane, lane + 1, lane + 2):
        out.append(j if 0 <= j < road.n_markings else None)
    return out[0], out[1], out[2], out[3]


def _visible_run(v: FloatArray) -> slice:
    """The first run of samples (near to far) that are visible and climb the image.

    On the roads this package builds a marking never turns back towards the camera within the
    drawn range; the cut only guards against degenerate geometry.
    """
    if v.size > 1 and (np.diff(v) < 0.0).all():
        return slice(0, v.size)  # the usual case: all visible, climbing all the way
    finite = np.isfinite(v)
    if not finite.any():
        return slice(0, 0)
    first = int(np.argmax(finite))
    tail = v[first:]
    bad = ~np.isfinite(tail[1:]) | (np.diff(tail) >= 0.0)
    stop = int(np.argmax(bad)) + 1 if np.any(bad) else tail.size
    return slice(first, first + stop)


def _edge(
    u: FloatArray, v: FloatArray, run: slice, rows: FloatArray, scale_x: float, scale_y: float
) -> FloatArray:
    vv = v[run][::-1] * scale_y
    uu = u[run][::-1] * scale_x
    if vv.size > 1 and (np.diff(vv) > 0.0).all():
        return np.interp(rows, vv, uu)  # the usual case: finite and climbing
    ok = np.isfinite(vv)
    if not ok.all():
        if np.count_nonzero(ok) < 2:
            return np.full(rows.shape, np.nan)
        vv, uu = vv[ok], uu[ok]
    if np.any(np.diff(vv) <= 0.0):
        order = np.argsort(vv, kind="stable")
        vv, uu = vv[order], uu[order]
    return np.interp(rows, vv, uu)


def _gradient(x: FloatArray) -> FloatArray:
    """``np.gradient(x)`` for unit spacing (central differences, one-sided at the ends), without
    its generic-argument overhead; zeros for fewer than two values."""
    g = np.zeros_like(x)
    if x.size > 1:
        g[1:-1] = (x[2:] - x[:-2]) / 2.0
        g[0] = x[1] - x[0]
        g[-1] = x[-1] - x[-2]
    return g


def _no_rows() -> MarkingRows:
    empty_f = np.zeros(0)
    return MarkingRows(
        rows=np.zeros(0, dtype=np.int64),
        x=empty_f,
        paint=empty_f,
        slope=empty_f,
        s=empty_f,
        distance=empty_f,
    )
