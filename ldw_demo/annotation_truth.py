"""Ground truth of a real clip from its human lane annotations (CULane ``.lines.txt``).

CULane annotates the ego (active) lane markings of a frame as polylines in camera pixels. With
the camera the LDW measures with (the same calibration, so that a camera error shows in the
horizon check below and not as a difference between estimate and truth), each annotated line
is projected to the road and fitted exactly as a detected marking is
(:func:`ldw_demo.geometry.fit_marking`); the annotated ego pair then gives the true lateral
offset, lane width and the DLC of each side (:func:`ldw_demo.geometry.lane_position`).

- :func:`annotation_truth`: one frame's truth, or None when nothing usable is annotated (the
  frame has no annotated marking: an intersection, a crosswalk, a gap in the paint).
- :func:`horizon_check`: the vanishing point of the annotated ego pairs against the horizon
  row of the calibration, in image rows and as a pitch difference.

The rate of departure is not annotated; :mod:`ldw_demo.annotation_eval` differentiates the
true offset over neighbouring annotated frames.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ldw_demo.geometry import MarkingFit, fit_marking, lane_position
from pyroneld.camera import CameraModel

# An annotated line is fitted over the same range as a detected one and needs at least this
# many annotated points on the road (CULane annotates one point per 10 rows).
MIN_ANNOTATION_POINTS = 4
# Annotated lines nearer than this to the vehicle's centre line (m) cannot be an ego marking of
# a passenger car (half its track width); such a line is not used.
MIN_EGO_DISTANCE_M = 0.5
# Points of an annotated line below this fraction of the way from the horizon to the image
# bottom are used for its image-space line in the horizon check (the near, straight part).
HORIZON_FIT_NEAR_FRACTION = 0.25


@dataclass(frozen=True)
class AnnotationTruth:
    """One annotated frame: the ego markings on the road and what follows from them.

    ``left`` / ``right``: the annotated ego markings (None when that side is not annotated);
    ``offset``, ``lane_width`` (m; None unless both sides are annotated), ``dlc_left``,
    ``dlc_right`` (m, positive inside; None for a side not annotated), ``heading`` (rad,
    vehicle relative to the lane).
    """

    left: MarkingFit | None
    right: MarkingFit | None
    offset: float | None
    lane_width: float | None
    dlc_left: float | None
    dlc_right: float | None
    heading: float

    @property
    def both(self) -> bool:
        return self.left is not None and self.right is not None


def _fits(lines_px: Sequence[NDArray[np.floating]], camera: CameraModel) -> list[MarkingFit]:
    out = []
    for line in lines_px:
        pts = np.asarray(line, dtype=np.float64).reshape(-1, 2)
        if len(pts) < MIN_ANNOTATION_POINTS:
            continue
        fit = fit_marking(pts, camera, None, seen=True)
        if fit is not None and fit.n_points >= MIN_ANNOTATION_POINTS:
            out.append(fit)
    return out


def annotation_truth(
    lines_px: Sequence[NDArray[np.floating]] | None,
    camera: CameraModel,
    track_width: float,
    marking_width: float,
) -> AnnotationTruth | None:
    """The truth of one frame from its annotated lines (camera pixels, ``camera``'s size).

    The ego pair is the nearest annotated line on each side of the vehicle. None when no line
    is annotated (or none lies on the road).
    """
    if not lines_px:
        return None
    fits = _fits(lines_px, camera)
    lefts = [f for f in fits if f.distance >= MIN_EGO_DISTANCE_M]
    rights = [f for f in fits if f.distance <= -MIN_EGO_DISTANCE_M]
    left = min(lefts, key=lambda f: f.distance) if lefts else None
    right = max(rights, key=lambda f: f.distance) if rights else None
    if left is None and right is None:
        return None
    used = [f for f in (left, right) if f is not None]
    heading = float(np.mean([-f.heading for f in used]))
    if left is not None and right is not None:
        pos = lane_position(left.distance, right.distance, heading, track_width, marking_width)
        return AnnotationTruth(
            left, right, pos.offset, pos.lane_width, pos.dlc_left, pos.dlc_right, heading
        )
    half_track = track_width / 2.0 * math.cos(heading)
    dlc_left = None if left is None else left.distance - marking_width / 2.0 - half_track
    dlc_right = None if right is None else -right.distance - marking_width / 2.0 - half_track
    return AnnotationTruth(left, right, None, None, dlc_left, dlc_right, heading)


def _image_line(line: NDArray[np.floating], horizon: float, height: int) -> tuple[float, float]:
    """Least-squares ``u = a v + b`` over the near part of an annotated line (camera px)."""
    pts = np.asarray(line, dtype=np.float64).reshape(-1, 2)
    near = pts[pts[:, 1] >= horizon + HORIZON_FIT_NEAR_FRACTION * (height - horizon)]
    if len(near) < 2:
        near = pts
    a, b = np.polyfit(near[:, 1], near[:, 0], 1)
    return float(a), float(b)


def horizon_check(
    annotated: Sequence[Sequence[NDArray[np.floating]] | None], camera: CameraModel
) -> dict[str, float | int | None]:
    """Vanishing point of the annotated ego pairs against the calibration's horizon.

    For each frame with an annotated pair (one line either side of the image centre column),
    the straight near parts of the two lines are intersected; the median over the frames is
    compared with ``camera``'s horizon row. ``rows_lower`` > 0: the annotations converge
    below the calibration's horizon, i.e. the calibration's camera looks down
    ``pitch_diff_mrad`` more than the annotations imply.
    """
    horizon = camera.horizon_row()
    vps = []
    for lines in annotated:
        if not lines or len(lines) < 2:
            continue
        fitted = [_image_line(ln, horizon, camera.height) for ln in lines if len(ln) >= 2]
        # The ego pair: the nearest line on each side of the centre column at the bottom row.
        bottom = camera.height - 1.0
        lefts = [f for f in fitted if f[0] * bottom + f[1] < camera.cx]
        rights = [f for f in fitted if f[0] * bottom + f[1] >= camera.cx]
        if not lefts or not rights:
            continue
        al, bl = max(lefts, key=lambda f: f[0] * bottom + f[1])
        ar, br = min(rights, key=lambda f: f[0] * bottom + f[1])
        if al == ar:
            continue
        v = (br - bl) / (al - ar)
        vps.append((al * v + bl, v))
    if not vps:
        return {
            "frames": 0,
            "annotated_vp_u_px": None,
            "annotated_vp_v_px": None,
            "calibration_horizon_px": horizon,
            "rows_lower": None,
            "pitch_diff_mrad": None,
        }
    u, v = (float(x) for x in np.median(np.asarray(vps), axis=0))
    pitch_annot = math.atan((camera.cy - v) / camera.fy)
    return {
        "frames": len(vps),
        "annotated_vp_u_px": u,
        "annotated_vp_v_px": v,
        "calibration_horizon_px": horizon,
        "rows_lower": v - horizon,
        "pitch_diff_mrad": (camera.pitch - pitch_annot) * 1000.0,
    }
