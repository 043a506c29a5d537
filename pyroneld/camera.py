"""The one camera model of the project: a pinhole camera looking at flat ground.

Both directions of the pixel <-> metre geometry live here, for the synthetic drive and for the
lane-departure warning (which back-projects tracked lanes to the road with the same model).

Frames and conventions
----------------------
- Vehicle frame (ISO 8855): x forward, y to the left, z up, in metres, origin on the ground below
  the centre of the front axle.
- Camera: mounted at ``(mount_forward, mount_lateral, mount_height)`` in the vehicle frame,
  yawed by ``yaw`` (rad, positive = looking to the left) and pitched by ``pitch`` (rad, positive
  = looking down); no roll.
- Image: ``u`` columns to the right, ``v`` rows downwards, in pixels, origin at the centre of the
  top-left pixel (the convention of libroneld's ``roneld.h``). ``u = fx * x_c / z_c + cx``,
  ``v = fy * y_c / z_c + cy``.

The same camera at probability-map resolution is :meth:`CameraModel.scaled_to`; ground truth in
camera pixels maps to map pixels by the same plain scaling the evaluation uses (spec section 4).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

# The CULane camera frame is 1640 x 590 px (spec section 5).
CULANE_IMAGE_WIDTH = 1640
CULANE_IMAGE_HEIGHT = 590
# Fitted to ../shared/data/culane-sample (docs/SYNTH.md, "The default camera"): the horizon of
# the ground-truth ego lanes lies at row 305 (median over the 90 frames); a 3.6 m lane is 892 px
# wide 285 rows below it, which puts the camera 3.6 * 285 / 892 = 1.15 m above the road; the
# focal length is not observable from widths, 500 px (117 deg horizontal field of view, a
# dash-camera lens) is the value that a car's wheelbase and the dash period in the sample suggest.
CULANE_FOCAL_PX = 500.0
CULANE_HORIZON_ROW = 305.0
CULANE_MOUNT_HEIGHT_M = 1.15
# Points closer than this to the camera plane are treated as not visible (m).
MIN_DEPTH_M = 0.1


@dataclass(frozen=True)
class CameraModel:
    """A pinhole camera at a known pose above flat ground.

    Parameters
    ----------
    width, height
        Image size (px).
    fx, fy
        Focal lengths (px); equal for square pixels, different after a non-uniform rescale.
    cx, cy
        Principal point (px), origin at the centre of the top-left pixel.
    mount_height
        Height of the optical centre above the road (m, > 0).
    pitch
        Downward tilt of the optical axis (rad, positive = looking down, |pitch| < pi/2).
    yaw
        Leftward pan of the optical axis relative to the vehicle's x axis (rad, positive = left).
    mount_lateral
        Lateral position of the camera relative to the vehicle centre line (m, positive = left).
    mount_forward
        Longitudinal position of the camera relative to the front axle (m, positive = ahead).
    """

    width: int = CULANE_IMAGE_WIDTH
    height: int = CULANE_IMAGE_HEIGHT
    fx: float = CULANE_FOCAL_PX
    fy: float = CULANE_FOCAL_PX
    cx: float = (CULANE_IMAGE_WIDTH - 1) / 2.0
    cy: float = CULANE_HORIZON_ROW
    mount_height: float = CULANE_MOUNT_HEIGHT_M
    pitch: float = 0.0
    yaw: float = 0.0
    mount_lateral: float = 0.0
    mount_forward: float = 0.0
    _rot: FloatArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if int(self.width) != self.width or int(self.height) != self.height:
            raise ValueError(
                f"camera image size must be whole pixels, got {self.width}x{self.height}"
            )
        if self.width < 1 or self.height < 1:
            raise ValueError(f"camera image size must be positive, got {self.width}x{self.height}")
        for name in ("fx", "fy", "cx", "cy", "mount_height", "pitch", "yaw"):
            value = float(getattr(self, name))
            if not np.isfinite(value):
                raise ValueError(f"camera {name} must be finite, got {value}")
        for name in ("mount_lateral", "mount_forward"):
            if not np.isfinite(float(getattr(self, name))):
                raise ValueError(f"camera {name} must be finite, got {getattr(self, name)}")
        if self.fx <= 0.0 or self.fy <= 0.0:
            raise ValueError(
                f"camera focal lengths must be positive, got fx={self.fx} fy={self.fy}"
            )
        if self.mount_height <= 0.0:
            raise ValueError(
                f"camera mount_height must be above the road (> 0 m), got {self.mount_height}"
            )
        if abs(self.pitch) >= np.pi / 2.0:
            raise ValueError(f"camera pitch must be within (-pi/2, pi/2) rad, got {self.pitch}")
        object.__setattr__(self, "_rot", _rotation(self.pitch, self.yaw))

    # ------------------------------------------------------------------ construction
    @classmethod
    def culane(cls, **overrides: Any) -> CameraModel:
        """The default camera, fitted to the CULane sample (1640 x 590 px); see module constants."""
        return cls(**overrides)

    def scaled(self, sx: float, sy: float) -> CameraModel:
        """The same camera with the image scaled by ``sx`` horizontally and ``sy`` vertically."""
        if sx <= 0.0 or sy <= 0.0:
            raise ValueError(f"scale factors must be positive, got sx={sx} sy={sy}")
        width = round(self.width * sx)
        height = round(self.height * sy)
        return CameraModel(
            width=width,
            height=height,
            fx=self.fx * sx,
            fy=self.fy * sy,
            cx=self.cx * sx,
            cy=self.cy * sy,
            mount_height=self.mount_height,
            pitch=self.pitch,
            yaw=self.yaw,
            mount_lateral=self.mount_lateral,
            mount_forward=self.mount_forward,
        )

    def scaled_to(self, width: int, height: int) -> CameraModel:
        """The same camera seen at another image size, e.g. the network's 976 x 351 maps.

        Coordinates scale by ``width / self.width`` and ``height / self.height``, exactly as
        ground-truth points are scaled to map resolution for the evaluation (spec section 4).
        """
        if width < 1 or height < 1:
            raise ValueError(f"target image size must be positive, got {width}x{height}")
        cam = self.scaled(width / self.width, height / self.height)
        return _replace_size(cam, width, height)

    def to_dict(self) -> dict[str, float]:
        """Plain values for JSON (the calibration-file fields)."""
        out = asdict(self)
        out.pop("_rot", None)
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> CameraModel:
        """Inverse of :meth:`to_dict`; unknown keys are an error naming them."""
        known = {f for f in cls.__dataclass_fields__ if not f.startswith("_")}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ValueError(f"unknown camera fields {unknown}; known fields are {sorted(known)}")
        return cls(**data)

    # ------------------------------------------------------------------ geometry
    @property
    def rotation(self) -> FloatArray:
        """3x3 matrix taking vehicle-frame directions to camera axes (right, down, forward)."""
        return self._rot.copy()

    @property
    def position(self) -> FloatArray:
        """Optical centre in the vehicle frame (m)."""
        return np.array([self.mount_forward, self.mount_lateral, self.mount_height])

    def horizon_row(self) -> float:
        """Image row of the flat ground's horizon (px); without roll, the same in every column."""
        return float(self.cy - self.fy * np.tan(self.pitch))

    def vehicle_to_image(
        self, x: ArrayLike, y: ArrayLike, z: ArrayLike = 0.0
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Project vehicle-frame points to the image.

        Returns ``(u, v, depth)``; ``u`` and ``v`` are NaN where the point is less than
        ``MIN_DEPTH_M`` in front of the camera (depth is the camera z coordinate, m).
        """
        px, py, pz = np.broadcast_arrays(
            np.asarray(x, dtype=np.float64),
            np.asarray(y, dtype=np.float64),
            np.asarray(z, dtype=np.float64),
        )
        r = self._rot
        dx = px - self.mount_forward
        dy = py - self.mount_lateral
        dz = pz - self.mount_height
        xc = r[0, 0] * dx + r[0, 1] * dy + r[0, 2] * dz
        yc = r[1, 0] * dx + r[1, 1] * dy + r[1, 2] * dz
        zc = r[2, 0] * dx + r[2, 1] * dy + r[2, 2] * dz
        visible = zc >= MIN_DEPTH_M
        safe = np.where(visible, zc, 1.0)
        u = np.where(visible, self.fx * xc / safe + self.cx, np.nan)
        v = np.where(visible, self.fy * yc / safe + self.cy, np.nan)
        return u, v, zc

    def ground_to_image(self, x: ArrayLike, y: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Project points on the road (vehicle frame, z = 0, m) to image pixels (u, v).

        Vectorised over any broadcastable shapes; NaN where a point is not in front of the camera.
        """
        u, v, _ = self.vehicle_to_image(x, y, 0.0)
        return u, v

    def image_to_ground(self, u: ArrayLike, v: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Back-project image pixels to flat ground: the inverse of :meth:`ground_to_image`.

        Returns vehicle-frame ``(x, y)`` in metres; NaN where the pixel's ray does not meet the
        road in front of the camera (at or above the horizon).
        """
        pu, pv = np.broadcast_arrays(
            np.asarray(u, dtype=np.float64), np.asarray(v, dtype=np.float64)
        )
        a = (pu - self.cx) / self.fx
        b = (pv - self.cy) / self.fy
        r = self._rot  # rows are camera axes in the vehicle frame; the inverse is r.T
        dx = r[0, 0] * a + r[1, 0] * b + r[2, 0]
        dy = r[0, 1] * a + r[1, 1] * b + r[2, 1]
        dz = r[0, 2] * a + r[1, 2] * b + r[2, 2]
        hits = dz < 0.0
        t = np.where(hits, -self.mount_height / np.where(hits, dz, -1.0), np.nan)
        gx = self.mount_forward + t * dx
        gy = self.mount_lateral + t * dy
        return gx, gy

    def row_of_distance(self, forward_m: ArrayLike) -> FloatArray:
        """Image row where ground straight ahead of the camera at ``forward_m`` metres appears."""
        x = np.asarray(forward_m, dtype=np.float64) + self.mount_forward
        _, v = self.ground_to_image(x, self.mount_lateral)
        return v


def _rotation(pitch: float, yaw: float) -> FloatArray:
    """Rows: camera right, down and forward axes expressed in the vehicle frame."""
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    forward = np.array([cp * cy, cp * sy, -sp])
    right = np.array([sy, -cy, 0.0])
    down = np.cross(forward, right)
    return np.vstack([right, down, forward])


def _replace_size(cam: CameraModel, width: int, height: int) -> CameraModel:
    return replace(cam, width=int(width), height=int(height))
