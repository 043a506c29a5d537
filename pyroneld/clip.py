"""Reading a CULane clip in frame order: good frames in, bad files reported and skipped.

:class:`ClipReader` walks a clip folder (spec section 5) frame by frame in name order,
decodes each frame's maps, and skips a frame whose files are missing, corrupt or of a
different size than the clip's (:func:`clip_geometry`: the majority of the frames' headers),
recording one message per skipped frame that names the file. Dataset runs
(:mod:`pyroneld.evaluate`), ``pyroneld track``, the benchmark and ``ldw-demo --clip`` all read
clips through it. What is written from the tracked frames is :mod:`pyroneld.lanes_out`'s job.
"""

from __future__ import annotations

import os
from collections import Counter
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from pyroneld import culane
from pyroneld.errors import InvalidInputError
from pyroneld.optional import require

Image = require("PIL.Image", "io")

__all__ = ["MAP_SUFFIX", "ClipFrame", "ClipReader", "clip_geometry", "frame_names"]

#: A map file is ``NNNNN_k_avg.png`` (spec section 5).
MAP_SUFFIX = "_avg.png"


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
