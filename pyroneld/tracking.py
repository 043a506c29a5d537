"""Running a CULane clip in frame order: good frames in, bad files reported, lanes out.

:class:`ClipReader` walks a clip folder (spec section 5) frame by frame in name order,
decodes each frame's maps, and skips a frame whose files are missing, corrupt or of a
different size, recording one message per skipped frame that names the file. Dataset runs
(:mod:`pyroneld.evaluate`), ``pyroneld track`` and the benchmark all read clips through it.

:func:`tracked_lanes` turns a tracker result into the ego lanes the active-lane metric uses
(left lane first, ``lane.polyline()`` in map pixels), :func:`write_lanes_json` writes
``{frame: [[[x, y], ...], ...]}`` and :func:`write_lines_txt` one frame's CULane
``.lines.txt``.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from pyroneld import culane
from pyroneld._core import Result
from pyroneld.errors import InvalidInputError

__all__ = [
    "JSON_DECIMALS",
    "ClipFrame",
    "ClipReader",
    "frame_names",
    "lanes_as_lists",
    "tracked_lanes",
    "write_lanes_json",
    "write_lines_txt",
]

#: A map file is ``NNNNN_k_avg.png`` (spec section 5).
MAP_SUFFIX = "_avg.png"
#: Decimals kept for lane coordinates in ``lanes.json``: 1/1000 px, far below the metric's
#: rounding to whole pixels (spec section 4).
JSON_DECIMALS = 3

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
    """
    folder = Path(clip_dir)
    names: set[str] = set()
    for k in range(1, num_maps + 1):
        tail = f"_{k}{MAP_SUFFIX}"
        names.update(path.name[: -len(tail)] for path in folder.glob("*" + tail))
    return sorted(names)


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

    Notes
    -----
    A frame is skipped when :func:`culane.read_frame` or :func:`culane.load_maps` raises
    :class:`culane.ClipFormatError` (missing or undecodable map, maps of different sizes
    within the frame, malformed text file or camera frame), or when its maps differ in size
    from the clip's first readable frame (a tracker keeps one geometry per clip).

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

    def __len__(self) -> int:
        return len(self.names)

    def __iter__(self) -> Iterator[ClipFrame]:
        first: ClipFrame | None = None
        for name in self.names:
            self.handled += 1
            try:
                frame = culane.read_frame(self.clip_dir, name, self.num_maps)
                item = ClipFrame(frame=frame, maps=culane.load_maps(frame))
            except culane.ClipFormatError as error:
                self.issues.append(str(error))
                continue
            if first is not None and item.maps.shape != first.maps.shape:
                size, size0 = item.map_size, first.map_size
                self.issues.append(
                    f"{frame.map_paths[0]}: maps are {size.width}x{size.height} but the clip's "
                    f"first frame {first.frame.name} has {size0.width}x{size0.height}"
                )
                continue
            first = first or item
            yield item

    def reject(self, item: ClipFrame, error: InvalidInputError) -> None:
        """Record that ``item`` was skipped because a tracker rejected its maps."""
        self.issues.append(f"{item.frame.map_paths[0]}: the tracker rejected the maps ({error})")


def tracked_lanes(result: Result) -> list[LanePoints]:
    """A tracker result's ego lanes, left lane first, as (N, 2) (x, y) map-pixel polylines."""
    return [lane.polyline() for lane in result.ego_lanes if lane is not None]


def lanes_as_lists(lanes: Sequence[LanePoints]) -> list[list[list[float]]]:
    """Lanes as nested lists ``[[[x, y], ...], ...]`` rounded to :data:`JSON_DECIMALS`."""
    return [
        [[round(float(x), JSON_DECIMALS), round(float(y), JSON_DECIMALS)] for x, y in lane]
        for lane in lanes
    ]


def write_lanes_json(
    path: str | os.PathLike[str], lanes: Mapping[str, Sequence[LanePoints]]
) -> Path:
    """Write ``{frame: [[[x, y], ...], ...]}`` (map pixels, left lane first) to ``path``.

    Parameters
    ----------
    path : path-like
        The output file; its folder is created.
    lanes : mapping
        Frame stem -> that frame's lanes (as from :func:`tracked_lanes`).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    # one frame per line: readable, and still a plain JSON object
    rows = [
        f"{json.dumps(name)}: {json.dumps(lanes_as_lists(frame_lanes))}"
        for name, frame_lanes in lanes.items()
    ]
    out.write_text("{\n" + ",\n".join(rows) + "\n}\n", encoding="utf-8")
    return out


def write_lines_txt(path: str | os.PathLike[str], lanes: Sequence[LanePoints]) -> Path:
    """Write one frame's lanes as a CULane ``.lines.txt``: one lane per line, ``x y x y ...``
    (the prediction format every CULane evaluator reads), coordinates to
    :data:`JSON_DECIMALS` decimals; lanes with fewer than two points are left out.

    Parameters
    ----------
    path : path-like
        The file; its folder is created.
    lanes : sequence of (N, 2) arrays
        (x, y) camera-image pixels.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    rows = [
        " ".join(str(v) for point in lane for v in point)
        for lane in lanes_as_lists(lanes)
        if len(lane) >= 2
    ]
    out.write_text("".join(row + "\n" for row in rows), encoding="utf-8")
    return out
