"""The camera the LDW measures with: from a calibration file, or auto-calibrated from the lanes.

A calibration is the project's one camera model (:class:`pyroneld.camera.CameraModel`,
at the camera image's resolution) plus the vehicle's front track width and the markings' paint
width. Two sources:

- a TOML or JSON file (:func:`load_calibration`; keys carry their units)::

      [camera]
      image_width_px = 1640
      image_height_px = 590
      focal_length_px = 500.0          # or fx_px and fy_px
      principal_point_px = [819.5, 305.0]
      mount_height_m = 1.15
      pitch_deg = 0.0                  # positive: looking down
      yaw_deg = 0.0                    # positive: looking left
      mount_lateral_m = 0.0            # positive: left of the vehicle centre line
      mount_forward_m = 0.0            # ahead of the front axle
      [vehicle]
      track_width_m = 1.755            # outer edges of the front tyres
      [road]
      marking_width_m = 0.15           # optional

- auto-calibration (:func:`auto_calibrate`, for CULane-style clips without one): the tracker
  runs over the clip; the median vanishing point of the two ego lanes gives the pitch and yaw
  (the vehicle drives along its lane on average), and the median lane width, which scales
  linearly with the mounting height, gives the height for an assumed lane width (3.6 m). The
  focal length and the principal point cannot be told from lanes alone: the focal length of
  the CULane-fitted camera (scaled to the image width) and the image centre are assumed, and
  the result says so. Lateral positions on flat ground do not depend on the focal length
  (``y = h (u - cx) / (v - cy)`` at zero pitch); headings and distances ahead scale with it.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ldw_demo.geometry import DEFAULT_MARKING_WIDTH_M, fit_lane
from ldw_demo.lane_input import LaneInput
from pyroneld import Lane, Tracker, atomic
from pyroneld.camera import CULANE_FOCAL_PX, CULANE_IMAGE_WIDTH, CameraModel
from pyroneld.config import Preset
from pyroneld.vehicle import DEFAULT_TRACK_WIDTH_M

# Assumed lane width of the auto-calibration: 3.6 m, the synthetic road's default
# (EU motorways 3.5-3.75 m, US Interstates 12 ft).
DEFAULT_ASSUMED_LANE_WIDTH_M = 3.6
# Frames with both ego lanes detected that an auto-calibration needs at least.
MIN_CALIBRATION_FRAMES = 5
# Height iterations: the fit range in metres depends on the height itself, so refit once.
HEIGHT_ITERATIONS = 2
# Height the first back-projection assumes (m); any positive value works (linear scaling).
UNIT_HEIGHT_M = 1.0
# Accepted vehicle and paint widths (m): pyroneld.vehicle.VehicleParams' track range, and
# up to 0.5 m of paint (MUTCD 3A.05 wide lines are 8 in.; road-works lines wider still).
TRACK_WIDTH_RANGE_M = (0.5, 3.0)
# Plausible camera mounts and images: a car's or truck's windscreen camera, a camera image a
# frame buffer can hold; values beyond these are typos or hostile files, not cameras.
MAX_MOUNT_HEIGHT_M = 10.0
MAX_IMAGE_SIDE_PX = 16384
MARKING_WIDTH_RANGE_M = (0.0, 0.5)

_CAMERA_KEYS = {
    "image_width_px",
    "image_height_px",
    "focal_length_px",
    "fx_px",
    "fy_px",
    "principal_point_px",
    "mount_height_m",
    "pitch_deg",
    "yaw_deg",
    "mount_lateral_m",
    "mount_forward_m",
}
_SECTIONS = {"camera": _CAMERA_KEYS, "vehicle": {"track_width_m"}, "road": {"marking_width_m"}}
_REQUIRED = ("image_width_px", "image_height_px", "principal_point_px", "mount_height_m")


class CalibrationError(ValueError):
    """A calibration file or an auto-calibration failed; the message says what and where."""


@dataclass(frozen=True)
class Calibration:
    """Camera (image resolution), front track width (m), marking width (m) and provenance."""

    camera: CameraModel
    track_width: float = DEFAULT_TRACK_WIDTH_M
    marking_width: float = DEFAULT_MARKING_WIDTH_M
    source: str = "scenario"
    assumptions: tuple[str, ...] = ()
    details: dict[str, float] = field(default_factory=dict)

    def map_camera(self, width: int, height: int) -> CameraModel:
        """The camera at the probability maps' resolution (plain scaling, spec section 5)."""
        return self.camera.scaled_to(width, height)

    def describe(self) -> str:
        """One line for the terminal: what the camera is and what was assumed."""
        cam = self.camera
        text = (
            f"camera ({self.source}): {cam.width}x{cam.height} px, f {cam.fx:.0f} px, "
            f"horizon row {cam.horizon_row():.1f}, height {cam.mount_height:.3f} m, "
            f"pitch {math.degrees(cam.pitch):+.2f} deg, yaw {math.degrees(cam.yaw):+.2f} deg, "
            f"track {self.track_width:.3f} m"
        )
        if self.assumptions:
            text += "; assuming " + ", ".join(self.assumptions)
        return text

    def to_dict(self) -> dict[str, Any]:
        return {
            "source": self.source,
            "camera": self.camera.to_dict(),
            "track_width_m": self.track_width,
            "marking_width_m": self.marking_width,
            "assumptions": list(self.assumptions),
            "details": dict(self.details),
        }

    def to_file_dict(self) -> dict[str, Any]:
        """The calibration-file form of this calibration (see the module docstring)."""
        cam = self.camera
        return {
            "camera": {
                "image_width_px": cam.width,
                "image_height_px": cam.height,
                "fx_px": cam.fx,
                "fy_px": cam.fy,
                "principal_point_px": [cam.cx, cam.cy],
                "mount_height_m": cam.mount_height,
                "pitch_deg": math.degrees(cam.pitch),
                "yaw_deg": math.degrees(cam.yaw),
                "mount_lateral_m": cam.mount_lateral,
                "mount_forward_m": cam.mount_forward,
            },
            "vehicle": {"track_width_m": self.track_width},
            "road": {"marking_width_m": self.marking_width},
        }


# ---------------------------------------------------------------------- calibration files
def _read(path: Path) -> dict[str, Any]:
    suffix = path.suffix.lower()
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise CalibrationError(f"{path}: cannot read the calibration file ({error})") from None
    except UnicodeDecodeError as error:
        raise CalibrationError(f"{path}: not UTF-8 text ({error})") from None
    if suffix == ".toml":
        try:
            import tomllib
        except ModuleNotFoundError:  # Python 3.10
            raise CalibrationError(
                f"{path}: TOML calibration files need Python 3.11 (tomllib); use JSON"
            ) from None
        try:
            return tomllib.loads(text)
        except RecursionError:
            raise CalibrationError(f"{path}: nested too deeply") from None
        except tomllib.TOMLDecodeError as error:
            raise CalibrationError(f"{path}: not valid TOML ({error})") from None
    if suffix == ".json":
        try:
            data = json.loads(text)
        except RecursionError:
            raise CalibrationError(f"{path}: nested too deeply") from None
        except json.JSONDecodeError as error:
            raise CalibrationError(f"{path}: not valid JSON ({error})") from None
        if not isinstance(data, dict):
            raise CalibrationError(f"{path}: the top level must be an object")
        return data
    raise CalibrationError(f"{path}: calibration files are .toml or .json, got {suffix!r}")


def _number(path: Path, section: str, key: str, value: Any) -> float:
    # an int beyond the float range (10**400) is not a usable number either
    usable = not isinstance(value, bool) and (
        (isinstance(value, float) and math.isfinite(value))
        or (isinstance(value, int) and abs(value) <= _MAX_INT)
    )
    if not usable:
        shown = (
            f"an integer of {len(str(abs(value)))} digits"
            if isinstance(value, int)
            else repr(value)
        )
        raise CalibrationError(f"{path}: [{section}] {key} must be a number, got {shown}")
    return float(value)


_MAX_INT = 10**15


def parse_calibration(data: dict[str, Any], path: Path = Path("<calibration>")) -> Calibration:
    """A :class:`Calibration` from the file's parsed content (see the module docstring)."""
    _check_keys(data, path)
    camera = _parse_camera(data.get("camera", {}), path)
    vehicle, road = data.get("vehicle", {}), data.get("road", {})
    assumptions: list[str] = []
    if "track_width_m" in vehicle:
        track = _number(path, "vehicle", "track_width_m", vehicle["track_width_m"])
    else:
        track = DEFAULT_TRACK_WIDTH_M
        assumptions.append(f"track width {track:g} m")
    marking = _number(
        path, "road", "marking_width_m", road.get("marking_width_m", DEFAULT_MARKING_WIDTH_M)
    )
    lo, hi = TRACK_WIDTH_RANGE_M
    if not lo <= track <= hi:
        raise CalibrationError(
            f"{path}: [vehicle] track_width_m must be {lo:g}-{hi:g} m, got {track}"
        )
    lo, hi = MARKING_WIDTH_RANGE_M
    if not lo <= marking <= hi:
        raise CalibrationError(
            f"{path}: [road] marking_width_m must be {lo:g}-{hi:g} m, got {marking}"
        )
    return Calibration(
        camera, track, marking, source=f"file {path}", assumptions=tuple(assumptions)
    )


def _check_keys(data: dict[str, Any], path: Path) -> None:
    """CalibrationError for an unknown section or key, a section that is not a table, or a
    [camera] without its required keys."""
    unknown_sections = sorted(set(data) - set(_SECTIONS))
    if unknown_sections:
        raise CalibrationError(
            f"{path}: unknown section(s) {unknown_sections}; known: {sorted(_SECTIONS)}"
        )
    for section, keys in _SECTIONS.items():
        part = data.get(section, {})
        if not isinstance(part, dict):
            raise CalibrationError(f"{path}: [{section}] must be a table of keys")
        unknown = sorted(set(part) - keys)
        if unknown:
            raise CalibrationError(
                f"{path}: unknown key(s) {unknown} in [{section}]; known: {sorted(keys)}"
            )
    cam = data.get("camera", {})
    missing = [k for k in _REQUIRED if k not in cam]
    if "focal_length_px" not in cam and not ("fx_px" in cam and "fy_px" in cam):
        missing.append("focal_length_px (or fx_px and fy_px)")
    if missing:
        raise CalibrationError(f"{path}: [camera] is missing {', '.join(missing)}")


def _parse_camera(cam: dict[str, Any], path: Path) -> CameraModel:
    """The [camera] table (its keys checked by :func:`_check_keys`) as a CameraModel."""
    pp = cam["principal_point_px"]
    if not isinstance(pp, list) or len(pp) != 2:
        raise CalibrationError(f"{path}: [camera] principal_point_px must be [cx, cy], got {pp!r}")

    def num(key: str, default: float | None = None) -> float:
        if key not in cam and default is not None:
            return default
        return _number(path, "camera", key, cam[key])

    if "focal_length_px" in cam:
        fx = fy = num("focal_length_px")
    else:
        fx, fy = num("fx_px"), num("fy_px")
    width, height = num("image_width_px"), num("image_height_px")
    if not (width.is_integer() and height.is_integer()):
        raise CalibrationError(f"{path}: [camera] image size must be whole pixels")
    # the lower bounds (a positive size, a camera above the road) are CameraModel's checks
    if width > MAX_IMAGE_SIDE_PX or height > MAX_IMAGE_SIDE_PX:
        raise CalibrationError(
            f"{path}: [camera] image_width_px and image_height_px must be at most "
            f"{MAX_IMAGE_SIDE_PX} px, got {width:g}x{height:g}"
        )
    if "mount_height_m" in cam and num("mount_height_m") > MAX_MOUNT_HEIGHT_M:
        raise CalibrationError(
            f"{path}: [camera] mount_height_m must be at most {MAX_MOUNT_HEIGHT_M:g} m, "
            f"got {num('mount_height_m')}"
        )
    try:
        return CameraModel(
            width=int(width),
            height=int(height),
            fx=fx,
            fy=fy,
            cx=_number(path, "camera", "principal_point_px[0]", pp[0]),
            cy=_number(path, "camera", "principal_point_px[1]", pp[1]),
            mount_height=num("mount_height_m"),
            pitch=math.radians(num("pitch_deg", 0.0)),
            yaw=math.radians(num("yaw_deg", 0.0)),
            mount_lateral=num("mount_lateral_m", 0.0),
            mount_forward=num("mount_forward_m", 0.0),
        )
    except ValueError as error:
        raise CalibrationError(f"{path}: {error}") from None


def load_calibration(path: str | Path) -> Calibration:
    """Read a TOML or JSON calibration file; :class:`CalibrationError` names any problem."""
    p = Path(path)
    return parse_calibration(_read(p), p)


def write_calibration(calibration: Calibration, path: str | Path) -> Path:
    """Write ``calibration`` as a JSON calibration file (readable by :func:`load_calibration`);
    atomically: a failed write leaves a previous file whole."""
    return atomic.write_text(path, json.dumps(calibration.to_file_dict(), indent=2) + "\n")


# ---------------------------------------------------------------------- auto-calibration
def vanishing_point(
    a_left: float, b_left: float, a_right: float, b_right: float
) -> tuple[float, float]:
    """Intersection (x, y) of the lines x = a y + b of two lanes (map pixels)."""
    if a_left == a_right:
        raise CalibrationError("the two lanes are parallel in the image: no vanishing point")
    y = (b_right - b_left) / (a_left - a_right)
    return a_left * y + b_left, y


def camera_from_vanishing_point(
    u_vp: float,
    v_vp: float,
    width: int,
    height: int,
    focal_px: float,
    mount_height: float,
) -> CameraModel:
    """The camera, principal point at the image centre, whose forward vanishing point is
    (u_vp, v_vp): ``v = cy - f tan(pitch)`` and ``u = cx + f tan(yaw) / cos(pitch)``."""
    cx, cy = (width - 1) / 2.0, (height - 1) / 2.0
    pitch = math.atan((cy - v_vp) / focal_px)
    yaw = math.atan((u_vp - cx) * math.cos(pitch) / focal_px)
    return CameraModel(
        width=width,
        height=height,
        fx=focal_px,
        fy=focal_px,
        cx=cx,
        cy=cy,
        mount_height=mount_height,
        pitch=pitch,
        yaw=yaw,
    )


def assumed_focal_px(image_width: int) -> float:
    """The CULane-fitted camera's focal length scaled to ``image_width`` (same field of view)."""
    return CULANE_FOCAL_PX * image_width / CULANE_IMAGE_WIDTH


def auto_calibrate(
    maps: Iterable[NDArray[np.generic] | LaneInput],
    image_size: tuple[int, int],
    *,
    lane_width: float = DEFAULT_ASSUMED_LANE_WIDTH_M,
    focal_px: float | None = None,
    track_width: float = DEFAULT_TRACK_WIDTH_M,
    marking_width: float = DEFAULT_MARKING_WIDTH_M,
    preset: Preset = "roneldv2",
) -> Calibration:
    """Calibrate from the ego lanes the tracker finds in ``maps`` (a clip's (K, H, W) maps,
    or its lane-output detector's frames, :class:`~ldw_demo.lane_input.LaneInput`).

    ``image_size``: (width, height) of the camera frames; ``focal_px``: known focal length, or
    None to assume :func:`assumed_focal_px`. Raises :class:`CalibrationError` when fewer than
    MIN_CALIBRATION_FRAMES frames show both ego lanes.
    """
    if not lane_width > 0.0:
        raise CalibrationError(f"assumed lane width must be positive, got {lane_width}")
    width, height = image_size
    vps, pairs, (map_w, map_h) = _seen_ego_pairs(maps, preset)
    if len(vps) < MIN_CALIBRATION_FRAMES:
        raise CalibrationError(
            f"auto-calibration needs at least {MIN_CALIBRATION_FRAMES} frames with both ego "
            f"lanes detected, found {len(vps)}; give a calibration file with --camera"
        )
    sx, sy = width / map_w, height / map_h
    vp = np.median(np.asarray(vps), axis=0)
    u_vp, v_vp = float(vp[0] * sx), float(vp[1] * sy)
    focal = assumed_focal_px(width) if focal_px is None else float(focal_px)
    assumptions = [f"lane width {lane_width:g} m", "principal point at the image centre"]
    if focal_px is None:
        assumptions.append(f"focal length {focal:.0f} px")
    if track_width == DEFAULT_TRACK_WIDTH_M:
        assumptions.append(f"track width {track_width:g} m")
    mount_height = UNIT_HEIGHT_M
    for _ in range(HEIGHT_ITERATIONS):
        cam = camera_from_vanishing_point(u_vp, v_vp, width, height, focal, mount_height)
        mount_height *= lane_width / _median_lane_width(cam.scaled_to(map_w, map_h), pairs)
    cam = camera_from_vanishing_point(u_vp, v_vp, width, height, focal, mount_height)
    return Calibration(
        cam,
        track_width,
        marking_width,
        source="auto",
        assumptions=tuple(assumptions),
        details={
            "vanishing_point_u_px": u_vp,
            "vanishing_point_v_px": v_vp,
            "frames_used": float(len(vps)),
            "assumed_lane_width_m": lane_width,
        },
    )


def _seen_ego_pairs(
    maps: Iterable[NDArray[np.generic] | LaneInput], preset: Preset
) -> tuple[list[tuple[float, float]], list[tuple[Lane, Lane]], tuple[int, int]]:
    """Track ``maps``; for every frame whose two ego lanes were both seen and meet: their
    vanishing point (map pixels) and the pair, with the maps' (width, height)."""
    tracker = Tracker(preset=preset)
    vps: list[tuple[float, float]] = []
    pairs: list[tuple[Lane, Lane]] = []
    map_w = map_h = 0
    for frame_maps in maps:
        if isinstance(frame_maps, LaneInput):
            map_w, map_h = frame_maps.width, frame_maps.height
            res = frame_maps.track(tracker)
        else:
            map_h, map_w = frame_maps.shape[-2:]
            res = tracker.update(frame_maps)
        left, right = res.left, res.right
        if left is None or right is None or not (left.seen and right.seen):
            continue
        try:
            vps.append(vanishing_point(left.a, left.b, right.a, right.b))
        except CalibrationError:
            continue
        pairs.append((left, right))
    return vps, pairs, (map_w, map_h)


def _median_lane_width(map_cam: CameraModel, pairs: Sequence[tuple[Lane, Lane]]) -> float:
    """The median distance (m) between the two markings of ``pairs`` on the road seen by
    ``map_cam``; CalibrationError when no pair gives both or the median is not positive."""
    widths = []
    for left, right in pairs:
        fl, fr = fit_lane(left, map_cam), fit_lane(right, map_cam)
        if fl is not None and fr is not None:
            widths.append(fl.distance - fr.distance)
    if not widths:
        raise CalibrationError("auto-calibration: no frame gave both markings on the road")
    measured = float(np.median(widths))
    if not measured > 0.0:
        raise CalibrationError(
            f"auto-calibration: the lanes cross below the horizon (width {measured:.3f} m)"
        )
    return measured
