"""A camera-like colour image of the synthetic road, for overlays and the CULane ``.jpg`` files.

Sky above the horizon, textured asphalt below, the painted markings (each dash as its own
quadrilateral, projected with the camera model) and, if present, the vehicle ahead. It is an
illustration, not an input to the trackers: the maps are rendered directly (render.py).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from pyroneld.camera import CameraModel
from pyroneld.optional import require
from pyroneld.synth.road import MarkingKind, Road
from pyroneld.synth.scene import ProjectedMarking, world_to_vehicle
from pyroneld.synth.vehicle import VehicleState

cv2 = require("cv2", "tools")

# Colours (BGR, as OpenCV writes them).
SKY_TOP = np.array([235.0, 205.0, 170.0])
SKY_HORIZON = np.array([225.0, 225.0, 220.0])
ASPHALT = np.array([88.0, 90.0, 92.0])
PAINT = (235, 240, 240)
CAR_BODY = (45, 40, 40)
TAIL_LIGHT = (30, 30, 200)
# Night: everything darker, with the headlights lighting the road up to ~40 m.
NIGHT_GAIN = 0.25
HEADLIGHT_REACH_M = 40.0
# Fixed-point precision of cv2.fillPoly coordinates (4 bits = 1/16 px).
SUBPIXEL_BITS = 4
TEXTURE_NOISE = 9.0


@dataclass
class RgbRenderer:
    """Draws the road seen by ``camera`` (its own resolution)."""

    camera: CameraModel
    night: bool = False
    seed: int = 0
    _background: NDArray[np.uint8] = field(init=False, repr=False)
    _light: NDArray[np.float32] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        cam = self.camera
        h, w = cam.height, cam.width
        horizon = cam.horizon_row()
        rows = np.arange(h, dtype=np.float64)[:, None]
        up = np.clip((horizon - rows) / max(horizon, 1.0), 0.0, 1.0)
        sky = SKY_HORIZON + (SKY_TOP - SKY_HORIZON) * up[..., None]
        rng = np.random.default_rng(self.seed)
        tex = rng.normal(0.0, TEXTURE_NOISE, size=(h, w, 1))
        road = np.broadcast_to(ASPHALT, (h, w, 3)) + tex
        img = np.where((rows > horizon)[..., None], road, np.broadcast_to(sky, (h, w, 3)))
        light = np.ones((h, w), np.float32)
        if self.night:
            dist, _ = cam.image_to_ground(np.full(h, cam.cx), np.arange(h, dtype=np.float64))
            lit = np.where(
                np.isfinite(dist), np.exp(-np.nan_to_num(dist, nan=1e9) / HEADLIGHT_REACH_M), 0.0
            )
            light = (NIGHT_GAIN + (1.0 - NIGHT_GAIN) * lit[:, None] * np.ones((1, w))).astype(
                np.float32
            )
            img = img * light[..., None]
        self._background = np.clip(img, 0, 255).astype(np.uint8)
        self._light = light

    def render(
        self,
        road: Road,
        state: VehicleState,
        projected: Sequence[ProjectedMarking],
        occluders: Sequence[NDArray[np.float64]] = (),
        faint: Sequence[tuple[ProjectedMarking, float]] = (),
    ) -> NDArray[np.uint8]:
        """The image (H, W, 3) uint8, BGR. ``occluders``: for each vehicle ahead, its four image
        corners (u, v), bottom pair first, as returned by nuisances.occluder_box; ``faint``:
        false lines (old markings, arrows, seams) with their paint opacity (0..1)."""
        img = self._background.copy()
        paint = np.zeros(img.shape[:2], np.uint8)
        for pm, opacity in faint:
            level = int(round(255 * min(max(opacity, 0.0), 1.0)))
            for poly in self._paint_polygons(road, state, pm):
                cv2.fillPoly(paint, [poly], level, lineType=cv2.LINE_AA, shift=SUBPIXEL_BITS)
        for pm in projected:
            for poly in self._paint_polygons(road, state, pm):
                cv2.fillPoly(paint, [poly], 255, lineType=cv2.LINE_AA, shift=SUBPIXEL_BITS)
        alpha = paint.astype(np.float32) / 255.0
        if self.night:
            alpha *= self._light
        col = np.array(PAINT, np.float32)
        blend = img.astype(np.float32) * (1.0 - alpha[..., None]) + col * alpha[..., None]
        img = blend.astype(np.uint8)
        # Farther vehicles first (their bottom edge is higher in the image).
        for occ in sorted(occluders, key=lambda c: float(np.max(c[:, 1]))):
            if np.all(np.isfinite(occ)):
                _draw_car(img, occ)
        return img

    def _paint_polygons(
        self, road: Road, state: VehicleState, pm: ProjectedMarking
    ) -> list[NDArray[np.int32]]:
        scale = float(1 << SUBPIXEL_BITS)
        style = pm.style
        if style.kind is MarkingKind.SOLID:
            ok = np.isfinite(pm.u_left) & np.isfinite(pm.u_right)
            if np.count_nonzero(ok) < 2:
                return []
            left = np.column_stack([pm.u_left[ok], pm.v_left[ok]])
            right = np.column_stack([pm.u_right[ok], pm.v_right[ok]])
            poly = np.vstack([left, right[::-1]])
            return [np.round(np.clip(poly, -1e4, 1e4) * scale).astype(np.int32)]
        # Dashed: one quadrilateral per dash, from its exact start and end on the road.
        s_lo, s_hi = float(pm.s.min()), float(pm.s.max())
        first = int(np.floor((s_lo - style.phase) / style.period))
        last = int(np.ceil((s_hi - style.phase) / style.period))
        n = np.arange(first, last + 1)
        s0 = np.maximum(style.phase + n * style.period, s_lo)
        s1 = np.minimum(s0 + style.dash_length, s_hi)
        keep = s1 > s0
        s0, s1 = s0[keep], s1[keep]
        if s0.size == 0:
            return []
        half = style.width / 2.0
        corners = []
        for s_arr, dd in ((s0, half), (s1, half), (s1, -half), (s0, -half)):
            d = pm.marking.lateral(s_arr) + dd
            wx, wy = road.point(s_arr, d)
            vx, vy = world_to_vehicle(state, wx, wy)
            u, v = self.camera.ground_to_image(vx, vy)
            corners.append(np.column_stack([u, v]))
        quads = np.stack(corners, axis=1)  # (n, 4, 2)
        good = np.all(np.isfinite(quads), axis=(1, 2))
        return [np.round(np.clip(q, -1e4, 1e4) * scale).astype(np.int32) for q in quads[good]]


def _draw_car(img: NDArray[np.uint8], corners: NDArray[np.float64]) -> None:
    x0, y0 = corners.min(axis=0)
    x1, y1 = corners.max(axis=0)
    p0 = (int(round(x0)), int(round(y0)))
    p1 = (int(round(x1)), int(round(y1)))
    cv2.rectangle(img, p0, p1, CAR_BODY, thickness=-1)
    lh = max(int((y1 - y0) * 0.12), 1)
    lw = max(int((x1 - x0) * 0.15), 1)
    ly = int(round(y0 + (y1 - y0) * 0.45))
    cv2.rectangle(img, (p0[0], ly), (p0[0] + lw, ly + lh), TAIL_LIGHT, thickness=-1)
    cv2.rectangle(img, (p1[0] - lw, ly), (p1[0], ly + lh), TAIL_LIGHT, thickness=-1)
