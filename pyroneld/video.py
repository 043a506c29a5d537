"""Annotated MP4 of a tracked clip: the camera frame with three sets of lanes drawn on it.

Tracked lanes (the tracker's ``lane.polyline()``), the raw network lanes (the original
prob2lines baseline, :func:`pyroneld.baseline.original_lanes`) and the ground truth
(``.lines.txt``) in distinct colours, with a legend. Tracked and raw lanes are in map
pixels and are scaled to camera pixels (CULane maps are the camera frame resized:
spec section 5); ground truth is already in camera pixels.

:class:`Mp4Writer` is the one MP4 writer of the package (the LDW demo's overlay video builds on
it too). It writes H.264 (yuv420p) with PyAV, which browsers and code hosts' previews play;
when PyAV is not installed it says so in one line and writes MPEG-4 Part 2 (``mp4v``) with
OpenCV's ``VideoWriter`` instead, which every opencv-python build carries. It writes into a
temporary file renamed to the destination when the video is closed
(:class:`pyroneld.atomic.PendingFile`): a run that fails half-way leaves no half video.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path
from types import TracebackType
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from pyroneld.atomic import PendingFile
from pyroneld.culane import CULANE_CAMERA_SIZE, ClipFormatError, Frame, ImageSize, read_image
from pyroneld.optional import MissingDependencyError, require

cv2 = require("cv2", "video")

__all__ = [
    "DEFAULT_FPS",
    "FALLBACK_FOURCC",
    "H264_CODEC",
    "MAX_FPS",
    "RAW_COLOUR",
    "TRACKED_COLOUR",
    "TRUTH_COLOUR",
    "AnnotatedVideo",
    "Mp4Writer",
    "annotate_frame",
    "drawable_text",
]

#: The codec written with PyAV: H.264 in 4:2:0 (what browsers decode), default quality.
H264_CODEC = "h264"
H264_PIXEL_FORMAT = "yuv420p"
#: x264's "veryfast" preset: about as fast as mp4v and smaller than the default "medium" preset
#: on these overlays (LDW smoke drive, 976x472, 121 frames: 140 KB at 43 frames/s against
#: 166 KB at 13 frames/s; mp4v 892 KB at 49 frames/s), at the default quality (CRF 23).
H264_OPTIONS = {"preset": "veryfast"}
#: The codec written with OpenCV when PyAV is missing: MPEG-4 Part 2, in every opencv-python.
FALLBACK_FOURCC = "mp4v"
#: Playback rate. The CULane sample keeps every 30th frame of its 30 fps drive, so the
#: clip's real rate is 1 fps; a faster default makes it watchable.
DEFAULT_FPS = 5.0
#: Highest playback rate accepted: far above any camera, and well inside what the encoder
#: takes (an infinite rate hangs OpenCV's writer, 1e9 fps cannot be opened).
MAX_FPS = 1000.0
#: Colours in OpenCV's BGR order, from the Okabe-Ito palette, which readers with any common
#: colour-vision deficiency tell apart: tracked lanes orange (230, 159, 0), raw network lanes
#: reddish purple (204, 121, 167), ground truth sky blue (86, 180, 233).
TRACKED_COLOUR = (0, 159, 230)
RAW_COLOUR = (167, 121, 204)
TRUTH_COLOUR = (233, 180, 86)
#: Tracked-lane thickness in camera pixels per 1000 px of frame width (4 px on CULane's
#: 1640). The raw lanes are drawn twice and the truth three times as thick, under it, so
#: coinciding lanes show as nested stripes: blue, then purple, then orange.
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


def _load_av() -> Any:
    """PyAV, or None (after one line on stderr) when the ``video`` extra's PyAV is missing."""
    try:
        return require("av", "video")
    except MissingDependencyError as error:
        print(
            f"pyroneld: {error}; writing MPEG-4 Part 2 ({FALLBACK_FOURCC}) instead", file=sys.stderr
        )
        return None


class Mp4Writer:
    """An MP4 being written image by image (BGR uint8); use as a context manager.

    The file is opened with the first image (its folder is created) and has that image's size
    (rounded up to even numbers with black, as 4:2:0 needs); later images of another size are
    resized to it. H.264 with PyAV, or ``mp4v`` with OpenCV when PyAV is not installed (see the
    module docstring). ``pyroneld track --video`` builds on it (:class:`AnnotatedVideo`), and so
    does the LDW demo's overlay video.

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
    codec : str or None
        ``"h264"`` or ``"mp4v"``, once the first image is written.
    """

    def __init__(self, path: str | os.PathLike[str], fps: float = DEFAULT_FPS) -> None:
        if not (math.isfinite(fps) and 0 < fps <= MAX_FPS):
            raise ValueError(f"fps must be in (0, {MAX_FPS:g}], got {fps}")
        self.path = Path(path)
        self.fps = fps
        self.frames_written = 0
        self.codec: str | None = None
        self._av: Any = None  # the PyAV module when writing H.264
        self._container: Any = None  # av container, or a cv2.VideoWriter, once opened
        self._stream: Any = None  # the av video stream (None with OpenCV)
        self._size: tuple[int, int] | None = None  # the images' (width, height)
        self._padded: tuple[int, int] | None = None  # the video's (width, height), even
        self._pending: PendingFile | None = None  # the temporary file until close()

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

    def _open(self, width: int, height: int) -> None:
        self._size = (width, height)
        self._padded = (width + width % 2, height + height % 2)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        pending = self._pending = PendingFile(self.path)
        av = self._av = _load_av()
        if av is not None:
            container = av.open(str(pending.temp), mode="w", format="mp4")
            stream = container.add_stream(
                H264_CODEC, rate=Fraction(self.fps).limit_denominator(1001)
            )
            stream.width, stream.height = self._padded
            stream.pix_fmt = H264_PIXEL_FORMAT
            if stream.codec_context.name == "libx264":  # other H.264 encoders lack the preset
                stream.options = dict(H264_OPTIONS)
            self._container, self._stream, self.codec = container, stream, H264_CODEC
            return
        writer = cv2.VideoWriter(
            str(pending.temp), cv2.VideoWriter.fourcc(*FALLBACK_FOURCC), self.fps, self._padded
        )
        if not writer.isOpened():
            pending.discard()
            self._pending = None
            raise OSError(f"{self.path}: OpenCV cannot open an {FALLBACK_FOURCC} video for writing")
        self._container, self.codec = writer, FALLBACK_FOURCC

    def write_image(self, image: Image) -> None:
        """Append one BGR image."""
        if self._container is None:
            self._open(image.shape[1], image.shape[0])
        assert self._size is not None and self._padded is not None
        if (image.shape[1], image.shape[0]) != self._size:
            image = np.asarray(
                cv2.resize(image, self._size, interpolation=cv2.INTER_AREA), np.uint8
            )
        if self._padded != self._size:
            padded = np.zeros((self._padded[1], self._padded[0], 3), np.uint8)
            padded[: image.shape[0], : image.shape[1]] = image
            image = padded
        if self._stream is None:
            self._container.write(image)
        else:
            frame = self._av.VideoFrame.from_ndarray(np.ascontiguousarray(image), format="bgr24")
            for packet in self._stream.encode(frame):
                self._container.mux(packet)
        self.frames_written += 1

    def close(self) -> None:
        """Finish the file and rename it into place (idempotent)."""
        if self._container is None:
            return
        if self._stream is None:
            self._container.release()
        else:
            for packet in self._stream.encode():  # flush the encoder's delayed frames
                self._container.mux(packet)
            self._container.close()
        self._container = self._stream = None
        if self._pending is not None:
            self._pending.commit()
            self._pending = None

    def discard(self) -> None:
        """Stop writing and remove the unfinished file; ``path`` stays as it was."""
        if self._container is not None:
            if self._stream is None:
                self._container.release()
            else:
                self._container.close()
        self._container = self._stream = None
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
