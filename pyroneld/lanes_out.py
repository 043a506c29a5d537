"""Lanes out of a tracked clip: the ego pair for the metric, every lane with its place, and
the two files ``pyroneld track`` writes.

:func:`tracked_lanes` turns a tracker result into the ego lanes the active-lane metric uses
(left lane first, ``lane.polyline()`` in map pixels). :func:`slotted_lanes` gives every lane
the tracker drew its place relative to the ego lanes (and its CULane slot where it has one), and
the two outputs are written over such lists of lanes, each atomically (a temporary file renamed
into place, :mod:`pyroneld.atomic`):

- :func:`write_lanes_json`: ``lanes.json``, schema :data:`LANES_SCHEMA` (see its docstring),
  in map pixels with the map and image sizes recorded;
- :func:`write_culane_lines`: one CULane ``.lines.txt`` per frame in image pixels, lanes left
  to right, which the CULane evaluators (and :func:`pyroneld.detections.read_culane_lines`) read.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from pyroneld import atomic, culane
from pyroneld._core import Result
from pyroneld.detections import CULANE_LINES_SUFFIX, CULANE_SLOT_NAMES

__all__ = [
    "CULANE_POSITIONS",
    "JSON_DECIMALS",
    "LANES_SCHEMA",
    "SlottedLane",
    "TrackedFrame",
    "lanes_as_lists",
    "slotted_lanes",
    "tracked_lanes",
    "write_culane_lines",
    "write_lanes_json",
]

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
