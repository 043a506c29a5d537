"""Annotated MP4 of a tracked clip: the camera frame with three sets of lanes drawn on it.

Tracked lanes (the tracker's ``lane.polyline()``), the raw network lanes (the original
prob2lines baseline, :func:`pyroneld.baseline.original_lanes`) and the ground truth
(``.lines.txt``) in distinct colours, with a legend. Tracked and raw lanes are in map
pixels and are scaled to camera pixels (CULane maps are the camera frame resized:
spec section 5); ground truth is already in camera pixels. Written with OpenCV's
``VideoWriter`` (MPEG-4 part 2, ``mp4v``, which the opencv-python wheels always carry),
into a temporary file renamed to the destination when the video is closed
(:class:`pyroneld.atomic.PendingFile`): a run that fails half-way leaves no half video.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from types import TracebackType
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from pyroneld.atomic import PendingFile
from pyroneld.culane import CULANE_CAMERA_SIZE, ClipFormatError, Frame, ImageSize, read_image
from pyroneld.optional import require

cv2 = require("cv2", "video")

__all__ = [
    "DEFAULT_FPS",
    "FOURCC",
    "MAX_FPS",
    "RAW_COLOUR",
    "TRACKED_COLOUR",
    "TRUTH_COLOUR",
    "AnnotatedVideo",
    "Mp4Writer",
    "annotate_frame",
    "drawable_text",
]

#: Codec of the MP4 container: MPEG-4 part 2, encodable by every opencv-python build.
FOURCC = "mp4v"
#: Playback rate. The CULane sample keeps every 30th frame of its 30 fps drive, so the
#: clip's real rate is 1 fps; a faster default makes it watchable.
DEFAULT_FPS = 5.0
#: Highest playback rate accepted: far above any camera, and well inside what the encoder
#: takes (an infinite rate hangs OpenCV's writer, 1e9 fps cannot be opened).
MAX_FPS = 1000.0
#: Colours in OpenCV's BGR order: tracked lanes red, raw network lanes yellow, truth green.
TRACKED_COLOUR = (0, 0, 255)
RAW_COLOUR = (0, 220, 255)
TRUTH_COLOUR = (0, 200, 0)
#: Tracked-lane thickness in camera pixels per 1000 px of frame width (4 px on CULane's
#: 1640). The raw lanes are drawn twice and the truth three times as thick, under it, so
#: coinciding lanes show as nested stripes: green, then yellow, then red.
_THICKNESS_PER_1000_PX = 2.5
_RAW_THICKNESS_FACTOR = 2
_TRUTH_THICKNESS_FACTOR = 3
#: Legend text at font scale 1 on a CULane-wide frame, scaled with the frame's width;
#: one legend line per 30 px there, never under 12 px.
_FONT_REFERENCE_WIDTH = CULANE_CAMERA_SIZE.width
_LINE_HEIGHT_AT_REFERENCE = 30
_MIN_LINE_HEIGHT = 12
#: The frame name is printed this many legend lines from the right edge.
_NAME_INSET_LINES = 5
_NAME_COLOUR = (255, 255, 255)
_LEGEND = (("tracked", TRACKED_COLOUR), ("raw network", RAW_COLOUR), ("ground truth", TRUTH_COLOUR))
_FONT = cv2.FONT_HERSHEY_SIMPLEX

LanePoints = npt.NDArray[np.floating]
Image = npt.NDArray[np.uint8]


def _camera_image(frame: Frame) -> Image:
    """The frame's camera image (BGR), or a black canvas of its size when unreadable."""
    if frame.image_path.is_file():
        try:
            return read_image(frame.image_path, cv2.IMREAD_COLOR, "camera frame")
        except ClipFormatError:
            pass
    return np.zeros((frame.camera_size.height, frame.camera_size.width, 3), dtype=np.uint8)


def drawable_text(text: str) -> str:
    """``text`` as OpenCV's Hershey fonts can draw it: printable ASCII, the rest escaped.

    A file name that is not valid UTF-8 holds surrogate escapes, which crash
    ``cv2.putText``; they become ``\\udcff``-style escapes here.
    """
    escaped = text.encode("ascii", "backslashreplace").decode("ascii")
    return "".join(c if c.isprintable() else "?" for c in escaped)


def _draw(
    image: Image,
    lanes: Sequence[LanePoints],
    scale: tuple[float, float],
    colour: tuple[int, int, int],
    thickness: int,
) -> None:
    for lane in lanes:
        points = np.asarray(lane, dtype=np.float64).reshape(-1, 2) * np.asarray(scale)
        if len(points) >= 2:
            pixels = np.round(points).astype(np.int32).reshape(-1, 1, 2)
            cv2.polylines(image, [pixels], False, colour, thickness, cv2.LINE_AA)


def annotate_frame(
    frame: Frame,
    map_size: ImageSize,
    tracked: Sequence[LanePoints],
    raw: Sequence[LanePoints],
) -> Image:
    """The camera frame with the tracked, raw and ground-truth lanes and a legend.

    Parameters
    ----------
    frame : Frame
        The frame (its ``.jpg`` and ground truth).
    map_size : ImageSize
        The probability maps' size, to scale map pixels to camera pixels.
    tracked, raw : sequence of (N, 2) arrays
        Lanes in map pixels.

    Returns
    -------
    numpy.ndarray
        (H, W, 3) uint8 BGR image of the camera frame's size.
    """
    image = _camera_image(frame)
    height, width = image.shape[:2]
    scale = (width / map_size.width, height / map_size.height)
    thickness = max(1, round(_THICKNESS_PER_1000_PX * width / 1000))
    _draw(image, frame.lanes or [], (1.0, 1.0), TRUTH_COLOUR, thickness * _TRUTH_THICKNESS_FACTOR)
    _draw(image, raw, scale, RAW_COLOUR, thickness * _RAW_THICKNESS_FACTOR)
    _draw(image, tracked, scale, TRACKED_COLOUR, thickness)
    font_scale = width / _FONT_REFERENCE_WIDTH
    line_height = max(_MIN_LINE_HEIGHT, round(_LINE_HEIGHT_AT_REFERENCE * font_scale))
    text_thickness = max(1, thickness // 2)
    for i, (text, colour) in enumerate(_LEGEND):
        origin = (line_height // 2, line_height * (i + 1))
        cv2.putText(image, text, origin, _FONT, font_scale, colour, text_thickness, cv2.LINE_AA)
    name_origin = (width - _NAME_INSET_LINES * line_height, line_height)
    cv2.putText(
        image,
        drawable_text(frame.name),
        name_origin,
        _FONT,
        font_scale,
        _NAME_COLOUR,
        text_thickness,
        cv2.LINE_AA,
    )
    return image


_Writer = TypeVar("_Writer", bound="Mp4Writer")


class Mp4Writer:
    """An MP4 being written image by image (BGR uint8); use as a context manager.

    The file is opened with the first image (its folder is created) and has that image's size;
    later images of another size are resized to it. ``pyroneld track --video`` builds on it
    (:class:`AnnotatedVideo`), and so does the LDW demo's overlay video.

    Parameters
    ----------
    path : path-like
        The MP4 file.
    fps : float, optional
        Playback rate, in (0, :data:`MAX_FPS`].

    Attributes
    ----------
    frames_written : int
        Images written so far.

    Notes
    -----
    The video has the size of the first frame added; later frames of another size are
    resized to it. It is written to a temporary file in the destination's folder and
    renamed to ``path`` by :meth:`close`; :meth:`discard` (or leaving the ``with`` block
    by an exception) removes it instead.
    """

    def __init__(self, path: str | os.PathLike[str], fps: float = DEFAULT_FPS) -> None:
        if not (math.isfinite(fps) and 0 < fps <= MAX_FPS):
            raise ValueError(f"fps must be in (0, {MAX_FPS:g}], got {fps}")
        self.path = Path(path)
        self.fps = fps
        self.frames_written = 0
        self._writer: Any = None  # cv2.VideoWriter once the first frame is written
        self._pending: PendingFile | None = None
        self._size: tuple[int, int] | None = None

    def __enter__(self: _Writer) -> _Writer:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        if exc_type is None:
            self.close()
        else:
            self.discard()

    def write_image(self, image: Image) -> None:
        """Append one BGR image."""
        if self._writer is None:
            self._size = (image.shape[1], image.shape[0])
            pending = PendingFile(self.path)
            writer = cv2.VideoWriter(
                str(pending.temp), cv2.VideoWriter.fourcc(*FOURCC), self.fps, self._size
            )
            if not writer.isOpened():
                pending.discard()
                raise OSError(f"{self.path}: OpenCV cannot open an {FOURCC} video for writing")
            self._writer, self._pending = writer, pending
        if (image.shape[1], image.shape[0]) != self._size:
            image = np.asarray(
                cv2.resize(image, self._size, interpolation=cv2.INTER_AREA), np.uint8
            )
        self._writer.write(image)
        self.frames_written += 1

    def close(self) -> None:
        """Finish the file and rename it into place (idempotent)."""
        if self._writer is not None:
            self._writer.release()
            self._writer = None
        if self._pending is not None:
            self._pending.commit()
            self._pending = None

    def discard(self) -> None:
        """Stop writing and remove the unfinished file; ``path`` stays as it was."""
        if self._writer is not None:
            self._writer.release()
            self._writer = None
        if self._pending is not None:
            self._pending.discard()
            self._pending = None


class AnnotatedVideo(Mp4Writer):
    """The video of ``pyroneld track --video``: each frame annotated by :func:`annotate_frame`."""

    def add(
        self,
        frame: Frame,
        map_size: ImageSize,
        tracked: Sequence[LanePoints],
        raw: Sequence[LanePoints],
    ) -> None:
        """Annotate one frame (see :func:`annotate_frame`) and append it to the video."""
        self.write_image(annotate_frame(frame, map_size, tracked, raw))
