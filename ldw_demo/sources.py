"""Where the frames come from: a synthetic scenario of pyroneld.synth, or a CULane-layout clip.

A :class:`InputSegment` is a stretch of input the tracker runs through without a reset: its frames
(probability maps, time, the vehicle's speed and turn signal, ground truth when known, and the
camera image on demand for the video), the calibration to measure with, and the line
crossings a lane-departure warning is judged against (synthetic scenarios only).

- :func:`synthetic_segment`: a named scenario (optionally cut after ``max_seconds``); speed and
  turn signal come from the scenario, as a vehicle bus would give them. With ``detector`` (a
  level of :mod:`pyroneld.synth.lane_detector`) the frames carry the simulated lane-output
  detector's point lanes (:class:`LaneInput`, camera pixels) instead of maps, and the tracker
  runs its lanes-in entry on them.
- :func:`clip_segment`: a CULane clip folder (spec section 5); a calibration file or the
  auto-calibration gives the camera; frame times follow from the frame numbers (CULane names
  frames by their index in a 30 frames/s video). A clip written by pyroneld.synth carries its
  ground truth, speed and turn signal in ``synth_truth.json``; they are used when present,
  otherwise the speed is ``speed_kmh`` and the turn signal off. A frame whose files cannot be
  read or decoded (a truncated JPEG, an unreadable ``.exist.txt``, a corrupt map) or whose maps
  are not of the clip's size (the majority's, as :class:`pyroneld.clip.ClipReader` decides
  it) is skipped and recorded in :attr:`InputSegment.skipped`, as ``pyroneld track`` skips it.
  With ``lanes_dir`` the tracker runs on a lane-output detector's CULane ``.lines.txt``
  predictions (``NAME.lines.txt`` per frame, camera pixels; no file: nothing detected)
  instead of the maps, which then only list the frames and, without a calibration file,
  give the auto-calibration its lanes.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from ldw_demo.annotation_truth import AnnotationTruth, annotation_truth, horizon_check
from ldw_demo.calibration import (
    DEFAULT_ASSUMED_LANE_WIDTH_M,
    Calibration,
    auto_calibrate,
    load_calibration,
)
from ldw_demo.lane_input import LaneInput
from pyroneld.clip import clip_geometry
from pyroneld.config import Preset
from pyroneld.culane import ClipFormatError, Frame, frame_stems, load_maps, read_frame, read_image
from pyroneld.detections import (
    CULANE_LINES_SUFFIX,
    DetectedFrame,
    DetectionFormatError,
    read_culane_lines,
)
from pyroneld.synth import SIDECAR_NAME, FrameTruth, LineCrossing, Scenario, read_truth_sidecar
from pyroneld.synth.lane_detector import LaneDetectorNoise, SimulatedLaneDetector
from pyroneld.vehicle import TurnSignal

KMH = 1.0 / 3.6  # m/s per km/h
# CULane frames are numbered by their index in the 30 frames/s source video (the sample's
# names step by 30: one frame per second).
CULANE_VIDEO_FPS = 30.0
# A clip without a vehicle bus has no speed: the LDW stays in standby unless one is given
# (``--speed``); assuming one kept the LDW active while the car stood in traffic.
DEFAULT_CLIP_SPEED_KMH: float | None = None

Image = NDArray[np.uint8]


@dataclass(frozen=True)
class FrameInput:
    """One frame: ``index`` within its segment, time ``t`` (s from the segment start), the
    (K, H, W) maps, the vehicle's speed (m/s) and turn signal ("off", "left", "right"), the
    ground truth if known, and ``image()`` rendering or loading the camera image (BGR).

    Real clips add ``annotated`` (the frame has human lane annotations, possibly none),
    ``annotation`` (the truth derived from them, :mod:`ldw_demo.annotation_truth`) and
    ``exist`` (the network's lane-existence flags, one per map, when it gives them). ``speed``
    is None when the clip has no speed signal and none was given. A lane-output detector's
    frame has ``lanes`` (camera pixels) and no maps."""

    index: int
    t: float
    maps: NDArray[np.generic] | None
    speed: float | None
    turn_signal: str
    truth: FrameTruth | None
    image: Callable[[], Image | None]
    annotated: bool = False
    annotation: AnnotationTruth | None = None
    exist: tuple[bool, ...] | None = None
    lanes: LaneInput | None = None

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) of the pixels the tracker's lanes are in: the maps', or the
        detector's frame."""
        if self.lanes is not None:
            return self.lanes.width, self.lanes.height
        if self.maps is None:
            raise ValueError(f"frame {self.index} has neither maps nor lanes")
        h, w = self.maps.shape[-2:]
        return int(w), int(h)


@dataclass
class InputSegment:
    """A stretch of frames with one calibration (see the module docstring)."""

    name: str
    description: str
    fps: float
    n_frames: int
    calibration: Calibration
    frames: Callable[[bool], Iterator[FrameInput]]
    crossings: tuple[LineCrossing, ...] = ()
    synthetic: bool = False
    info: dict[str, object] = field(default_factory=dict)
    #: One message per frame skipped for a bad file (clips only), filled while reading.
    skipped: list[str] = field(default_factory=list)

    @property
    def duration(self) -> float:
        return self.n_frames / self.fps


def _constant(image: Image | None) -> Callable[[], Image | None]:
    def get() -> Image | None:
        return image

    return get


def synthetic_segment(
    scenario: Scenario,
    max_seconds: float | None = None,
    name: str | None = None,
    detector: str | LaneDetectorNoise | None = None,
) -> InputSegment:
    """A segment over ``scenario``'s frames (the first ``max_seconds`` of it, if given).

    ``detector``: None for the network's maps, or a level of the simulated lane-output
    detector (``"clean"``, ``"noisy"``, ``"degraded"``, or explicit settings; seeded with the
    scenario's seed) whose point lanes the frames then carry instead.
    """
    n = scenario.n_frames
    if max_seconds is not None:
        n = min(n, int(np.floor(max_seconds * scenario.fps + 1e-9)) + 1)
    t_end = (n - 1) / scenario.fps
    crossings = tuple(c for c in scenario.crossings if c.t_cross <= t_end)
    calibration = Calibration(
        scenario.camera,
        track_width=scenario.simulator.vehicle.track_width,
        marking_width=scenario.simulator.road.styles[0].width,
        source="scenario",
    )
    info: dict[str, object] = {"seed": scenario.seed, "tags": sorted(scenario.tags)}
    frames = _map_frames(scenario, n)
    if detector is not None:
        lane_detector = SimulatedLaneDetector(scenario.camera, detector, seed=scenario.seed)
        info["detector"] = {
            "kind": "simulated lane-output detector",
            "level": detector if isinstance(detector, str) else "custom",
        }
        frames = _lane_frames(scenario, n, lane_detector)
    return InputSegment(
        name=name or scenario.name,
        description=scenario.description,
        fps=scenario.fps,
        n_frames=n,
        calibration=calibration,
        frames=frames,
        crossings=crossings,
        synthetic=True,
        info=info,
    )


def _map_frames(scenario: Scenario, n: int) -> Callable[[bool], Iterator[FrameInput]]:
    """The scenario's first ``n`` frames with the network's maps (and the rendered image)."""

    def map_frames(with_images: bool) -> Iterator[FrameInput]:
        for i in range(n):
            fr = scenario.frame(i, rgb=with_images)
            yield FrameInput(
                index=i,
                t=scenario.time(i),
                maps=fr.maps,
                speed=fr.truth.speed,
                turn_signal=fr.truth.turn_signal.value,
                truth=fr.truth,
                image=_constant(fr.rgb),
            )

    return map_frames


def _lane_frames(
    scenario: Scenario, n: int, lane_detector: SimulatedLaneDetector
) -> Callable[[bool], Iterator[FrameInput]]:
    """The scenario's first ``n`` frames with the simulated detector's point lanes instead of
    maps (a frame is rendered only for its camera image)."""
    width, height = lane_detector.image_size

    def lane_frames(with_images: bool) -> Iterator[FrameInput]:
        for i in range(n):
            rgb = None
            if with_images:  # the camera image only comes with a rendered frame
                fr = scenario.frame(i, rgb=True)
                truth, rgb = fr.truth, fr.rgb
            else:
                truth = scenario.truth(i)
            lanes = LaneInput.from_detected(lane_detector.detect(truth), width, height)
            yield FrameInput(
                index=i,
                t=scenario.time(i),
                maps=None,
                speed=truth.speed,
                turn_signal=truth.turn_signal.value,
                truth=truth,
                image=_constant(rgb),
                lanes=lanes,
            )

    return lane_frames


def _crossing(d: dict[str, Any]) -> LineCrossing:
    """A LineCrossing from its ``to_dict`` form in a synthetic clip's sidecar."""
    return LineCrossing(
        side=str(d["side"]),
        t_start=float(d["t_start"]),
        t_cross=float(d["t_cross"]),
        rate=float(d["rate"]),
        speed=float(d["speed"]),
        turn_signal=TurnSignal(d["turn_signal"]),
        curvature=float(d["curvature"]),
        frame=int(d["frame"]),
    )


def _frame_time(frame: Frame, index: int, fps: float) -> float:
    return (int(frame.name) if frame.name.isdigit() else index) / fps


def _readable_frames(folder: Path, skipped: list[str]) -> list[Frame]:
    """The clip's frames whose text files and camera frame read; the others go to ``skipped``."""
    if not folder.is_dir():
        raise ClipFormatError(f"{folder}: not a directory")
    names = frame_stems(folder)
    if not names:
        raise ClipFormatError(f"{folder}: no probability maps (*_avg.png) in this folder")
    frames = []
    for name in names:
        try:
            frames.append(read_frame(folder, name))
        except ClipFormatError as error:
            skipped.append(str(error))
    if not frames:
        raise ClipFormatError(f"{folder}: no readable frame ({len(names)} skipped)")
    return frames


def _skip_once(skipped: list[str], message: str) -> None:
    """Record why a frame is skipped, once (auto-calibration may have read the frame already)."""
    if message not in skipped:
        skipped.append(message)


def _clip_maps(
    frame: Frame, geometry: tuple[int, int] | None, skipped: list[str]
) -> NDArray[np.uint8] | None:
    """The frame's maps, or None (recorded in ``skipped``) when unreadable or of another size."""
    try:
        maps = load_maps(frame)
    except ClipFormatError as error:
        _skip_once(skipped, str(error))
        return None
    size = (int(maps.shape[-1]), int(maps.shape[-2]))
    if geometry is not None and size != geometry:
        message = (
            f"{frame.map_paths[0]}: maps are {size[0]}x{size[1]} but the clip's are "
            f"{geometry[0]}x{geometry[1]}"
        )
        _skip_once(skipped, message)
        return None
    return maps


def _clip_lanes(
    frame: Frame, lanes_dir: Path, size: tuple[int, int], skipped: list[str]
) -> LaneInput | None:
    """The detector's lanes of ``frame`` (none without a file), or None (recorded in
    ``skipped``) when its file cannot be read or parsed."""
    path = lanes_dir / (frame.name + CULANE_LINES_SUFFIX)
    if not path.is_file():
        detected = DetectedFrame(name=frame.name, lanes=(), slots=())
    else:
        try:
            detected = read_culane_lines(path)
        except DetectionFormatError as error:
            _skip_once(skipped, str(error))
            return None
    return LaneInput.from_detected(detected, *size)


@dataclass(frozen=True)
class _ClipFiles:
    """A clip's readable frames and what the tracker reads of each: its maps, or with a lanes
    folder a lane-output detector's lanes (camera pixels, ``lane_size``)."""

    folder: Path
    frames: list[Frame]
    geometry: tuple[int, int] | None
    lanes_folder: Path | None
    lane_size: tuple[int, int]
    skipped: list[str]

    def read(self, frame: Frame) -> NDArray[np.generic] | LaneInput | None:
        """The tracker's input of ``frame``, or None (recorded in ``skipped``)."""
        if self.lanes_folder is None:
            return _clip_maps(frame, self.geometry, self.skipped)
        return _clip_lanes(frame, self.lanes_folder, self.lane_size, self.skipped)


def _open_clip(clip_dir: str | Path, lanes_dir: str | Path | None) -> _ClipFiles:
    """The clip's readable frames, its geometry and the lanes folder, checked."""
    folder = Path(clip_dir)
    skipped: list[str] = []
    frames_meta = _readable_frames(folder, skipped)
    lanes_folder = None if lanes_dir is None else Path(lanes_dir)
    if lanes_folder is not None and not lanes_folder.is_dir():
        raise ClipFormatError(f"{lanes_folder}: not a directory (--lanes)")
    geometry, _ = clip_geometry(folder, [f.name for f in frames_meta])
    image_size = frames_meta[0].camera_size
    lane_size = (image_size.width, image_size.height)  # a detector's lanes are camera pixels
    return _ClipFiles(folder, frames_meta, geometry, lanes_folder, lane_size, skipped)


def _clip_sidecar(
    folder: Path, fps: float
) -> tuple[float, dict[str, FrameTruth], tuple[LineCrossing, ...]]:
    """A synthetic clip's frame rate, ground truth and line crossings (``synth_truth.json``);
    without the file ``fps``, no truth and no crossings."""
    if not (folder / SIDECAR_NAME).is_file():
        return fps, {}, ()
    meta, truths = read_truth_sidecar(folder)
    crossings = tuple(_crossing(c) for c in meta.get("crossings", []))
    return float(meta.get("fps", fps)), truths, crossings


def _clip_calibration(
    files: _ClipFiles, camera_file: str | Path | None, lane_width: float, preset: Preset
) -> Calibration:
    """The calibration file's, checked against the clip's image size, or the
    auto-calibration on the clip's readable frames."""
    if camera_file is None:
        readable = (files.read(f) for f in files.frames)
        return auto_calibrate(
            (item for item in readable if item is not None),
            files.lane_size,
            lane_width=lane_width,
            preset=preset,
        )
    calibration = load_calibration(camera_file)
    image_size = files.frames[0].camera_size
    if (calibration.camera.width, calibration.camera.height) != tuple(image_size):
        raise ClipFormatError(
            f"{camera_file}: calibrated for {calibration.camera.width}x"
            f"{calibration.camera.height} px images, but {files.folder} has "
            f"{image_size.width}x{image_size.height} px frames"
        )
    return calibration


def _clip_annotations(
    frames_meta: list[Frame], calibration: Calibration
) -> dict[str, AnnotationTruth | None]:
    """The truth derived from each annotated frame's lanes (None: no marking)."""
    cam = calibration.camera
    return {
        f.name: annotation_truth(f.lanes, cam, calibration.track_width, calibration.marking_width)
        for f in frames_meta
        if f.lanes is not None
    }


def _clip_info(
    files: _ClipFiles,
    truths: dict[str, FrameTruth],
    annotations: dict[str, AnnotationTruth | None],
    calibration: Calibration,
) -> dict[str, object]:
    """The segment's ``info``: the clip, its lanes folder, the annotations and their horizon."""
    info: dict[str, object] = {"clip": str(files.folder), "ground_truth": bool(truths)}
    if files.lanes_folder is not None:
        info["lanes"] = str(files.lanes_folder)
    if annotations:
        info["annotations"] = {
            "frames_annotated": len(annotations),
            "frames_without_marking": sum(1 for a in annotations.values() if a is None),
        }
        info["horizon_check"] = horizon_check([f.lanes for f in files.frames], calibration.camera)
    return info


def _camera_image(path: Path) -> Callable[[], Image | None]:
    """Loads the camera frame at ``path``; None when it is missing or cannot be decoded."""

    def image() -> Image | None:
        if not path.is_file():
            return None
        try:
            return read_image(path, cv2.IMREAD_COLOR, "camera frame")
        except ClipFormatError:  # drawn on a blank frame, like a missing image
            return None

    return image


def _clip_frames(
    files: _ClipFiles,
    truths: dict[str, FrameTruth],
    annotations: dict[str, AnnotationTruth | None],
    fps: float,
    speed_kmh: float | None,
) -> Callable[[bool], Iterator[FrameInput]]:
    """The segment's frames: each readable frame with its time, speed and turn signal (the
    sidecar's truth, else from the frame number and ``speed_kmh``) and its annotation."""
    first_t = _frame_time(files.frames[0], 0, fps)

    def frames(with_images: bool) -> Iterator[FrameInput]:
        for i, fr in enumerate(files.frames):
            item = files.read(fr)
            if item is None:
                continue
            maps: NDArray[np.generic] | None = None
            lanes: LaneInput | None = None
            if isinstance(item, LaneInput):
                lanes = item
            else:
                maps = item
            truth = truths.get(fr.name)
            speed: float | None
            if truth is not None:
                t, speed, signal = truth.t, truth.speed, truth.turn_signal.value
            else:
                t = _frame_time(fr, i, fps) - first_t
                speed = None if speed_kmh is None else speed_kmh * KMH
                signal = "off"
            yield FrameInput(
                i,
                t,
                maps,
                speed,
                signal,
                truth,
                _camera_image(fr.image_path),
                annotated=fr.lanes is not None,
                annotation=annotations.get(fr.name),
                exist=fr.exist if lanes is None else None,
                lanes=lanes,
            )

    return frames


def clip_segment(
    clip_dir: str | Path,
    *,
    camera_file: str | Path | None = None,
    lane_width: float = DEFAULT_ASSUMED_LANE_WIDTH_M,
    speed_kmh: float | None = DEFAULT_CLIP_SPEED_KMH,
    fps: float = CULANE_VIDEO_FPS,
    preset: Preset = "roneldv2",
    lanes_dir: str | Path | None = None,
) -> InputSegment:
    """A segment over a CULane-layout clip; auto-calibrated unless ``camera_file`` is given.

    ``speed_kmh``: the vehicle's speed for a clip without one (None: no speed, standby).
    Frames with ``.lines.txt`` carry the truth derived from it with the calibration's camera.
    ``lanes_dir``: a lane-output detector's ``.lines.txt`` predictions for the clip's frames
    (camera pixels), tracked instead of the maps.
    """
    files = _open_clip(clip_dir, lanes_dir)
    fps, truths, crossings = _clip_sidecar(files.folder, fps)
    calibration = _clip_calibration(files, camera_file, lane_width, preset)
    annotations = _clip_annotations(files.frames, calibration)
    return InputSegment(
        name=files.folder.name,
        description=f"CULane clip {files.folder}",
        fps=fps,
        n_frames=len(files.frames),
        calibration=calibration,
        frames=_clip_frames(files, truths, annotations, fps, speed_kmh),
        crossings=crossings,
        synthetic=False,
        info=_clip_info(files, truths, annotations, calibration),
        skipped=files.skipped,
    )
