"""Running a CULane clip in frame order: good frames in, bad files reported, lanes out.

:class:`ClipReader` walks a clip folder (spec section 5) frame by frame in name order,
decodes each frame's maps, and skips a frame whose files are missing, corrupt or of a
different size, recording one message per skipped frame that names the file. Dataset runs
(:mod:`pyroneld.evaluate`), ``pyroneld track`` and the benchmark all read clips through it.

:func:`tracked_lanes` turns a tracker result into the ego lanes the active-lane metric uses
(left lane first, ``lane.polyline()`` in map pixels). :func:`slotted_lanes` gives every lane
the tracker drew its place relative to the ego lanes (and its CULane slot where it has one), and
the two outputs of ``pyroneld track`` are written over such lists of lanes:

- :func:`write_lanes_json`: ``lanes.json``, schema :data:`LANES_SCHEMA` (see its docstring),
  in map pixels with the map and image sizes recorded;
- :func:`write_culane_lines`: one CULane ``.lines.txt`` per frame in image pixels, lanes left
  to right, which the CULane evaluators (and :func:`pyroneld.detections.read_culane_lines`) read.
"""

from __future__ import annotations

import json
import os
from collections import Counter
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from pyroneld import atomic, culane
from pyroneld._core import Result
from pyroneld.detections import CULANE_LINES_SUFFIX, CULANE_SLOT_NAMES
from pyroneld.errors import InvalidInputError
from pyroneld.optional import require

Image = require("PIL.Image", "io")

__all__ = [
    "CULANE_POSITIONS",
    "JSON_DECIMALS",
    "LANES_SCHEMA",
    "ClipFrame",
    "ClipReader",
    "SlottedLane",
    "TrackedFrame",
    "frame_names",
    "lanes_as_lists",
    "slotted_lanes",
    "tracked_lanes",
    "write_culane_lines",
    "write_lanes_json",
]

#: A map file is ``NNNNN_k_avg.png`` (spec section 5).
MAP_SUFFIX = "_avg.png"
#: Decimals kept for lane coordinates in ``lanes.json``: 1/1000 px, far below the metric's
#: rounding to whole pixels (spec section 4).
JSON_DECIMALS = 3

#: Schema of ``lanes.json``; the number changes whenever a reader would need to.
LANES_SCHEMA = "pyroneld.lanes/2"
#: The place of each CULane slot (far-left, ego-left, ego-right, far-right) relative to the
#: ego lanes, as ``Lane.slot`` gives it: -1 the ego-left lane, -2 the next lane to its left,
#: +1 the ego-right lane, +2 the next to its right.
CULANE_POSITIONS = (-2, -1, 1, 2)
#: Decimals kept for image-pixel coordinates in ``.lines.txt`` files.
LINES_DECIMALS = 2

LanePoints = npt.NDArray[np.floating]


@dataclass(frozen=True, eq=False)
class ClipFrame:
    """One readable frame of a clip: its files (:class:`culane.Frame`) and decoded maps."""

    frame: culane.Frame
    maps: npt.NDArray[np.uint8]

    @property
    def map_size(self) -> culane.ImageSize:
        """The probability maps' (width, height)."""
        return culane.map_size(self.maps)


def frame_names(
    clip_dir: str | os.PathLike[str], num_maps: int = culane.CULANE_NUM_MAPS
) -> list[str]:
    """Stems of every frame in a clip folder that has any of its maps, sorted.

    Parameters
    ----------
    clip_dir : path-like
        The clip folder.
    num_maps : int, optional
        Probability maps per frame (CULane: 4).

    Returns
    -------
    list of str
        E.g. ``["00000", "00030", ...]``; a frame missing some (not all) maps is listed, so
        that reading it reports the missing file.

    Raises
    ------
    culane.ClipFormatError
        The folder cannot be listed (missing, not a folder, no permission).
    """
    return culane.frame_stems(clip_dir, num_maps)


def _header_size(paths: Sequence[Path]) -> tuple[int, int] | None:
    """(width, height) from the header of the first of a frame's maps that has one."""
    for path in paths:
        try:
            with Image.open(path) as image:
                width, height = image.size
        except OSError:  # missing, unreadable or not an image: this map does not vote
            continue
        return int(width), int(height)
    return None


def clip_geometry(
    clip_dir: Path, names: Sequence[str], num_maps: int = culane.CULANE_NUM_MAPS
) -> tuple[tuple[int, int] | None, int]:
    """The map size most of a clip's frames have, from the PNG headers only.

    Returns
    -------
    (width, height) or None, int
        The size held by the most frames (ties: the one met first in name order), None
        when no header can be read; and the number of frames that have it.
    """
    votes: Counter[tuple[int, int]] = Counter()
    for name in names:
        size = _header_size([clip_dir / f"{name}_{k}{MAP_SUFFIX}" for k in range(1, num_maps + 1)])
        if size is not None:
            votes[size] += 1
    if not votes:
        return None, 0
    size, count = votes.most_common(1)[0]  # most_common keeps first-seen order on ties
    return size, count


class ClipReader:
    """Iterate over a clip's readable frames in name order, skipping and recording bad ones.

    Parameters
    ----------
    clip_dir : path-like
        The clip folder.
    num_maps : int, optional
        Probability maps per frame (CULane: 4).

    Attributes
    ----------
    clip_dir : pathlib.Path
        The folder.
    names : list of str
        Every frame stem found (see :func:`frame_names`).
    issues : list of str
        One message per skipped frame, naming the bad file; filled while iterating.
    handled : int
        Frames iterated over so far, readable or not (for progress bars).
    geometry : tuple of int or None
        The clip's map size (width, height): the size most frames' map headers give (see
        :func:`clip_geometry`); None when no header can be read.

    Raises
    ------
    culane.ClipFormatError
        The folder cannot be listed.

    Notes
    -----
    A frame is skipped when :func:`culane.read_frame` or :func:`culane.load_maps` raises
    :class:`culane.ClipFormatError` (missing, unreadable or undecodable map, maps of
    different sizes within the frame, unreadable or malformed text file or camera frame),
    or when its maps differ in size from the clip's geometry (a tracker keeps one geometry
    per clip). The geometry is the majority's, so one odd or oversized frame, first or
    not, is skipped alone instead of deciding for the whole clip (docs/RELIABILITY.md).

    Examples
    --------
    >>> reader = ClipReader("clip")            # doctest: +SKIP
    >>> for item in reader:                    # doctest: +SKIP
    ...     tracker.update(item.maps)
    >>> reader.issues                          # doctest: +SKIP
    ['clip/00060_3_avg.png: probability map is missing']
    """

    def __init__(
        self, clip_dir: str | os.PathLike[str], num_maps: int = culane.CULANE_NUM_MAPS
    ) -> None:
        self.clip_dir = Path(clip_dir)
        self.num_maps = num_maps
        self.names = frame_names(self.clip_dir, num_maps)
        self.issues: list[str] = []
        self.handled = 0
        self.geometry, self._geometry_votes = clip_geometry(self.clip_dir, self.names, num_maps)

    def __len__(self) -> int:
        return len(self.names)

    def __iter__(self) -> Iterator[ClipFrame]:
        for name in self.names:
            self.handled += 1
            try:
                frame = culane.read_frame(self.clip_dir, name, self.num_maps)
                item = ClipFrame(frame=frame, maps=culane.load_maps(frame))
            except culane.ClipFormatError as error:
                self.issues.append(str(error))
                continue
            size = item.map_size
            if self.geometry is not None and tuple(size) != self.geometry:
                width, height = self.geometry
                self.issues.append(
                    f"{frame.map_paths[0]}: maps are {size.width}x{size.height} but the clip's "
                    f"are {width}x{height} ({self._geometry_votes} of {len(self.names)} frames)"
                )
                continue
            yield item

    def reject(self, item: ClipFrame, error: InvalidInputError) -> None:
        """Record that ``item`` was skipped because a tracker rejected its maps."""
        self.issues.append(f"{item.frame.map_paths[0]}: the tracker rejected the maps ({error})")


def tracked_lanes(result: Result) -> list[LanePoints]:
    """A tracker result's ego lanes, left lane first, as (N, 2) (x, y) map-pixel polylines."""
    return [lane.polyline() for lane in result.ego_lanes if lane is not None]


@dataclass(frozen=True, eq=False)
class SlottedLane:
    """One tracked lane: its place relative to the ego lanes and its polyline in map pixels.

    Attributes
    ----------
    position : int
        ``Lane.slot``: -1 the ego-left lane, -2 the next lane to its left, ...; +1 the
        ego-right lane, +2 the next to its right, ... (never 0).
    points : numpy.ndarray
        (N, 2) (x, y) map pixels, as ``lane.polyline()`` gives them.
    """

    position: int
    points: LanePoints

    @property
    def side(self) -> str:
        """``"left"`` or ``"right"`` of the vehicle."""
        return "left" if self.position < 0 else "right"

    @property
    def slot(self) -> int | None:
        """CULane slot, 0 far-left .. 3 far-right (:data:`pyroneld.detections.CULANE_SLOT_NAMES`),
        or None for a lane beyond the four CULane annotates."""
        return CULANE_POSITIONS.index(self.position) if self.position in CULANE_POSITIONS else None

    @property
    def slot_name(self) -> str:
        """E.g. ``"ego-left"``; ``"left-3"`` / ``"right-3"`` beyond CULane's four slots."""
        slot = self.slot
        return CULANE_SLOT_NAMES[slot] if slot is not None else f"{self.side}-{abs(self.position)}"


@dataclass(frozen=True, eq=False)
class TrackedFrame:
    """A frame's tracked lanes (left to right) and the sizes that place them in the image."""

    lanes: tuple[SlottedLane, ...]
    map_size: culane.ImageSize
    image_size: culane.ImageSize


def slotted_lanes(result: Result) -> list[SlottedLane]:
    """Every lane a tracker result drew, left to right, with its place (``Lane.slot``)."""
    return [SlottedLane(lane.slot, lane.polyline()) for lane in result.lanes]


def _image_points(lane: SlottedLane, frame: TrackedFrame) -> npt.NDArray[np.float64]:
    scale = (
        frame.image_size.width / frame.map_size.width,
        frame.image_size.height / frame.map_size.height,
    )
    return np.asarray(lane.points, dtype=np.float64).reshape(-1, 2) * np.asarray(scale)


def lanes_as_lists(lanes: Sequence[LanePoints]) -> list[list[list[float]]]:
    """Lanes as nested lists ``[[[x, y], ...], ...]`` rounded to :data:`JSON_DECIMALS`."""
    return [
        [[round(float(x), JSON_DECIMALS), round(float(y), JSON_DECIMALS)] for x, y in lane]
        for lane in lanes
    ]


def _size(size: culane.ImageSize) -> dict[str, int]:
    return {"width": int(size.width), "height": int(size.height)}


def write_lanes_json(
    path: str | os.PathLike[str], frames: Mapping[str, TrackedFrame], **meta: object
) -> Path:
    """Write ``lanes.json``: every frame's lanes, each with its side and slot, in map pixels.

    The file is one JSON object::

        {"schema": "pyroneld.lanes/2",
         "coordinates": "map pixels: x right, y down, origin top left of the map",
         ...meta (e.g. "preset")...,
         "frames": {"00000": {"map_size": {"width": 820, "height": 295},
                              "image_size": {"width": 1640, "height": 590},
                              "lanes": [{"position": -1, "slot": 1, "slot_name": "ego-left",
                                         "side": "left",
                                         "points": [[x, y], ...]}, ...]}, ...}}

    A point in image pixels is ``(x * image.width / map.width, y * image.height / map.height)``
    (CULane's maps are the camera frame resized; for lane-detector input both sizes are the
    frame's). Lanes run left to right; ``position`` is the lane's place relative to the ego
    lanes (:attr:`SlottedLane.position`), ``slot`` its CULane slot 0..3 or null beyond them. A
    lane that is not tracked is absent, and the others keep their places.

    Parameters
    ----------
    path : path-like
        The output file; its folder is created.
    frames : mapping
        Frame stem -> :class:`TrackedFrame`.
    **meta
        Further top-level entries (JSON-serialisable).

    Returns
    -------
    pathlib.Path
        The file written (atomically: a failed write leaves the previous file whole).
    """
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    head = {
        "schema": LANES_SCHEMA,
        "coordinates": "map pixels: x right, y down, origin top left of the map",
        **meta,
    }
    # one frame per line: readable, and still a plain JSON object
    rows = []
    for name, frame in frames.items():
        entry = {
            "map_size": _size(frame.map_size),
            "image_size": _size(frame.image_size),
            "lanes": [
                {
                    "position": lane.position,
                    "slot": lane.slot,
                    "slot_name": lane.slot_name,
                    "side": lane.side,
                    "points": lanes_as_lists([lane.points])[0],
                }
                for lane in frame.lanes
            ],
        }
        rows.append(f"{json.dumps(name)}: {json.dumps(entry)}")
    text = json.dumps(head, indent=1)[:-2] + ',\n "frames": {\n' + ",\n".join(rows) + "\n}}\n"
    return atomic.write_text(out, text)


def write_culane_lines(
    directory: str | os.PathLike[str], frames: Mapping[str, TrackedFrame]
) -> list[Path]:
    """Write one CULane ``.lines.txt`` per frame into ``directory`` (created), in image pixels.

    Each file holds one lane per line, ``x y x y ...`` bottom to top, the lanes left to right
    (CULane's slot order) with empty slots skipped, as SCNN's ``prob2lines`` writes them: the
    CULane evaluators read it, and :func:`pyroneld.detections.read_culane_lines` with the
    frame's existence flags gives the slots back. A frame without lanes gets an empty file
    (the evaluators count its ground-truth lanes as missed).

    Returns
    -------
    list of pathlib.Path
        The files written, in frame order.
    """
    root = Path(directory)
    written = []
    for name, frame in frames.items():
        lines = []
        for lane in sorted(frame.lanes, key=lambda item: item.position):
            points = _image_points(lane, frame)
            points = points[np.argsort(-points[:, 1], kind="stable")]
            lines.append(
                " ".join(f"{x:.{LINES_DECIMALS}f} {y:.{LINES_DECIMALS}f}" for x, y in points)
            )
        file = root / (name + CULANE_LINES_SUFFIX)
        file.parent.mkdir(parents=True, exist_ok=True)
        atomic.write_text(file, "".join(line + "\n" for line in lines))
        written.append(file)
    return written
