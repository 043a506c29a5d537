"""Readers for what lane-output detectors write: point lanes in image pixels, per frame.

Three inputs, each turned into :class:`DetectedFrame` objects (lanes as (N, 2) float64
arrays of (x, y) image pixels, sorted bottom to top, with each lane's CULane slot when the
input tells it):

- CULane ``.lines.txt`` prediction files (:func:`read_culane_lines`,
  :func:`read_culane_lines_dir`): one lane per line, ``x y x y ...``. This is what every
  CULane evaluation script reads (SCNN's ``prob2lines``, UFLD, LaneATT, CLRNet, ...).
  SCNN and UFLD write the lanes in slot order (far-left, ego-left, ego-right, far-right),
  skipping the slots without a lane; LaneATT and CLRNet write them in no particular order.
- TuSimple-format JSON predictions (:func:`read_tusimple`): one JSON object per line with
  ``raw_file``, ``h_samples`` (rows) and ``lanes`` (one x per row, negative for no point;
  TuSimple's ``lane.py`` treats every ``x < 0`` as missing, ``-2`` by convention).
- Ultra Fast Lane Detection's row-anchor output tensor (:func:`decode_ufld`), decoded with
  the paper's expectation over grid cells.

Bad input raises :class:`DetectionFormatError` (a ``ValueError``) naming the file and line;
nothing is returned for a file that has any bad line.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = [
    "CULANE_LINES_SUFFIX",
    "CULANE_NUM_SLOTS",
    "CULANE_SLOT_NAMES",
    "TUSIMPLE_IMAGE_SIZE",
    "UFLD_CULANE_ROW_ANCHORS",
    "UFLD_INPUT_SIZE",
    "UFLD_MIN_POINTS",
    "UFLD_TUSIMPLE_ROW_ANCHORS",
    "DetectedFrame",
    "DetectionFormatError",
    "decode_ufld",
    "parse_culane_lines",
    "read_culane_lines",
    "read_culane_lines_dir",
    "read_tusimple",
]

#: File suffix of CULane lane files (ground truth and predictions alike).
CULANE_LINES_SUFFIX = ".lines.txt"
#: Lane slots of a CULane model, left to right (SCNN, UFLD: four lanes per frame).
CULANE_NUM_SLOTS = 4
#: Names of the slots, in order.
CULANE_SLOT_NAMES: tuple[str, ...] = ("far-left", "ego-left", "ego-right", "far-right")
#: Fewest points a lane needs to be returned (CULane's evaluators drop shorter lanes).
DEFAULT_MIN_POINTS = 2
#: TuSimple's frame size (width, height).
TUSIMPLE_IMAGE_SIZE: tuple[int, int] = (1280, 720)
#: UFLD v1's network input (width, height): images are resized to 800 x 288
#: (cfzd/Ultra-Fast-Lane-Detection, demo.py: ``transforms.Resize((288, 800))``).
UFLD_INPUT_SIZE: tuple[int, int] = (800, 288)
#: UFLD v1's CULane row anchors, rows of the 288-high input, top to bottom
#: (cfzd/Ultra-Fast-Lane-Detection, data/constant.py: ``culane_row_anchor``).
UFLD_CULANE_ROW_ANCHORS: tuple[int, ...] = (
    121, 131, 141, 150, 160, 170, 180, 189, 199, 209, 219, 228, 238, 248, 258, 267, 277, 287,
)  # fmt: skip
#: UFLD v1's TuSimple row anchors (data/constant.py: ``tusimple_row_anchor``): 64 .. 284.
UFLD_TUSIMPLE_ROW_ANCHORS: tuple[int, ...] = tuple(range(64, 288, 4))
#: UFLD keeps a lane with more than two points (demo.py: ``np.sum(out_j[:, i] != 0) > 2``).
UFLD_MIN_POINTS = 3

FloatArray = npt.NDArray[np.float64]


class DetectionFormatError(ValueError):
    """A detector's output file or tensor is malformed; the message says where."""


@dataclass(frozen=True, eq=False)
class DetectedFrame:
    """One frame of a detector's output.

    Attributes
    ----------
    name : str
        The frame's name: the file's path without ``.lines.txt`` (relative to the folder
        read), TuSimple's ``raw_file``, or what the caller gave.
    lanes : tuple of numpy.ndarray
        (N, 2) float64 (x, y) image pixels, N >= 1, sorted bottom to top (y decreasing;
        points on one row keep the input's order).
    slots : tuple of (int or None)
        Per lane, its CULane slot (0 far-left, 1 ego-left, 2 ego-right, 3 far-right), or
        None where the input does not say.
    source : str
        Where the frame came from (file and line), for messages.
    """

    name: str
    lanes: tuple[FloatArray, ...]
    slots: tuple[int | None, ...]
    source: str = ""

    def __post_init__(self) -> None:
        if len(self.slots) != len(self.lanes):
            raise ValueError(f"{len(self.slots)} slots for {len(self.lanes)} lanes")

    @property
    def has_slots(self) -> bool:
        """True when every lane's slot is known."""
        return all(slot is not None for slot in self.slots)

    def __len__(self) -> int:
        return len(self.lanes)


def _bottom_to_top(points: FloatArray) -> FloatArray:
    """Points sorted by decreasing y, ties kept in order."""
    order = np.argsort(-points[:, 1], kind="stable")
    return np.ascontiguousarray(points[order])


def _check_min_points(min_points: int) -> None:
    if min_points < 1:
        raise ValueError(f"min_points must be at least 1, got {min_points}")


def _slots_for(
    count: int, in_slot_order: bool, exist: Sequence[bool] | None, where: str
) -> list[int | None]:
    """The slot of each of ``count`` lanes of a ``.lines.txt`` (see :func:`parse_culane_lines`)."""
    if exist is not None:
        if len(exist) != CULANE_NUM_SLOTS:
            raise DetectionFormatError(
                f"{where}: {len(exist)} existence flags, expected {CULANE_NUM_SLOTS}"
            )
        present = [slot for slot, flag in enumerate(exist) if flag]
        if in_slot_order and len(present) == count:
            return list(present)
        return [None] * count
    if in_slot_order and count == CULANE_NUM_SLOTS:
        return list(range(CULANE_NUM_SLOTS))
    return [None] * count


def parse_culane_lines(
    text: str,
    source: str = "<text>",
    *,
    name: str = "",
    in_slot_order: bool = True,
    exist: Sequence[bool] | None = None,
    min_points: int = DEFAULT_MIN_POINTS,
) -> DetectedFrame:
    """Parse the text of a CULane ``.lines.txt`` file.

    Parameters
    ----------
    text : str
        One lane per non-blank line, ``x y x y ...`` (image pixels).
    source : str, optional
        The file's name, for messages.
    name : str, optional
        The frame's name.
    in_slot_order : bool, optional
        The lanes are written in slot order, empty slots skipped (SCNN's ``prob2lines``,
        UFLD). Then the slots are known when the file has four lanes, or when ``exist`` is
        given and has as many flags set as the file has lanes. False (LaneATT, CLRNet):
        slots unknown.
    exist : sequence of bool, optional
        The model's four existence flags for the frame (``.exist.txt``).
    min_points : int, optional
        Lanes with fewer points are left out (2, as CULane's evaluators do); slots are
        assigned before.

    Returns
    -------
    DetectedFrame

    Raises
    ------
    DetectionFormatError
        A token is not a number, a line has an odd number of values, a value is not
        finite; the message names ``source`` and the line.
    """
    _check_min_points(min_points)
    parsed: list[tuple[FloatArray, int]] = []
    for number, line in enumerate(text.splitlines(), start=1):
        tokens = line.split()
        if not tokens:
            continue
        try:
            values = np.array([float(token) for token in tokens], dtype=np.float64)
        except ValueError as error:
            raise DetectionFormatError(f"{source}, line {number}: not a number ({error})") from None
        if values.size % 2:
            raise DetectionFormatError(
                f"{source}, line {number}: odd number of values ({values.size}); expected x y pairs"
            )
        if not np.all(np.isfinite(values)):
            raise DetectionFormatError(f"{source}, line {number}: non-finite coordinate")
        parsed.append((values.reshape(-1, 2), number))
    slots = _slots_for(len(parsed), in_slot_order, exist, source)
    lanes: list[FloatArray] = []
    kept_slots: list[int | None] = []
    for (points, _), slot in zip(parsed, slots, strict=True):
        if points.shape[0] >= min_points:
            lanes.append(_bottom_to_top(points))
            kept_slots.append(slot)
    return DetectedFrame(name=name, lanes=tuple(lanes), slots=tuple(kept_slots), source=source)


def _read_text(path: Path) -> str:
    try:
        data = path.read_bytes()
    except OSError as error:
        raise DetectionFormatError(f"{path}: cannot read ({error.strerror or error})") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise DetectionFormatError(f"{path}: not a text file ({error})") from None


def read_culane_lines(
    path: str | os.PathLike[str],
    *,
    name: str | None = None,
    in_slot_order: bool = True,
    exist: Sequence[bool] | None = None,
    min_points: int = DEFAULT_MIN_POINTS,
) -> DetectedFrame:
    """Read one CULane ``.lines.txt`` prediction file.

    Parameters
    ----------
    path : path-like
        The file.
    name : str, optional
        The frame's name (default: the file name without ``.lines.txt``).
    in_slot_order, exist, min_points
        As for :func:`parse_culane_lines`.

    Returns
    -------
    DetectedFrame

    Raises
    ------
    DetectionFormatError
        The file cannot be read or is malformed (the message names file and line).
    """
    file = Path(path)
    stem = (
        file.name[: -len(CULANE_LINES_SUFFIX)]
        if file.name.endswith(CULANE_LINES_SUFFIX)
        else file.stem
    )
    return parse_culane_lines(
        _read_text(file),
        str(file),
        name=stem if name is None else name,
        in_slot_order=in_slot_order,
        exist=exist,
        min_points=min_points,
    )


def read_culane_lines_dir(
    directory: str | os.PathLike[str],
    *,
    in_slot_order: bool = True,
    min_points: int = DEFAULT_MIN_POINTS,
) -> dict[str, DetectedFrame]:
    """Read every ``.lines.txt`` under a folder (CULane's prediction tree, any depth).

    Parameters
    ----------
    directory : path-like
        The folder; the frame names are the files' paths relative to it without
        ``.lines.txt``, with ``/`` separators (e.g. ``driver_37/clip/00000``).
    in_slot_order, min_points
        As for :func:`parse_culane_lines` (no existence flags are read: in a CULane clip
        folder the ``.exist.txt`` belongs to the maps, not to these lanes).

    Returns
    -------
    dict of str to DetectedFrame
        In sorted name order.

    Raises
    ------
    FileNotFoundError
        ``directory`` is not a folder.
    DetectionFormatError
        A file is malformed (the message names it).
    """
    root = Path(directory)
    if not root.is_dir():
        raise FileNotFoundError(f"{root}: no such directory")
    frames: dict[str, DetectedFrame] = {}
    for file in sorted(root.rglob("*" + CULANE_LINES_SUFFIX)):
        relative = file.relative_to(root).as_posix()[: -len(CULANE_LINES_SUFFIX)]
        frames[relative] = read_culane_lines(
            file, name=relative, in_slot_order=in_slot_order, min_points=min_points
        )
    return frames


def _number_list(value: Any, what: str, where: str) -> list[float]:
    if not isinstance(value, list):
        raise DetectionFormatError(f"{where}: {what} must be a list of numbers")
    numbers: list[float] = []
    for item in value:
        if isinstance(item, bool) or not isinstance(item, int | float):
            raise DetectionFormatError(f"{where}: {what} holds {item!r}, not a number")
        if not math.isfinite(item):
            raise DetectionFormatError(f"{where}: {what} holds a non-finite value")
        numbers.append(float(item))
    return numbers


def _tusimple_frame(record: Any, where: str, min_points: int) -> DetectedFrame:
    if not isinstance(record, dict):
        raise DetectionFormatError(f"{where}: expected a JSON object")
    for key in ("raw_file", "h_samples", "lanes"):
        if key not in record:
            raise DetectionFormatError(f"{where}: no {key!r}")
    raw_file = record["raw_file"]
    if not isinstance(raw_file, str) or not raw_file:
        raise DetectionFormatError(f"{where}: 'raw_file' must be a non-empty string")
    rows = np.array(_number_list(record["h_samples"], "'h_samples'", where), dtype=np.float64)
    lanes_value = record["lanes"]
    if not isinstance(lanes_value, list):
        raise DetectionFormatError(f"{where}: 'lanes' must be a list of lanes")
    lanes: list[FloatArray] = []
    for i, lane_value in enumerate(lanes_value):
        xs = np.array(_number_list(lane_value, f"lane {i}", where), dtype=np.float64)
        if xs.size != rows.size:
            raise DetectionFormatError(
                f"{where}: lane {i} has {xs.size} values for {rows.size} h_samples"
            )
        present = xs >= 0.0
        if np.count_nonzero(present) >= min_points:
            lanes.append(_bottom_to_top(np.column_stack([xs[present], rows[present]])))
    return DetectedFrame(
        name=raw_file, lanes=tuple(lanes), slots=(None,) * len(lanes), source=where
    )


def read_tusimple(
    path: str | os.PathLike[str], *, min_points: int = DEFAULT_MIN_POINTS
) -> list[DetectedFrame]:
    """Read TuSimple-format predictions: one JSON object per line.

    Parameters
    ----------
    path : path-like
        The file. Each non-blank line holds ``{"raw_file": str, "h_samples": [y, ...],
        "lanes": [[x, ...], ...], ...}`` with one x per row; a negative x (``-2`` by
        convention) is no point. Other keys (``run_time``) are ignored.
    min_points : int, optional
        Lanes with fewer points are left out (2).

    Returns
    -------
    list of DetectedFrame
        In file order, named by ``raw_file``; slots unknown (TuSimple lists lanes in no
        fixed order).

    Raises
    ------
    DetectionFormatError
        The file cannot be read, a line is not JSON or lacks a key, a lane's length differs
        from ``h_samples``, a value is not a finite number, or a ``raw_file`` repeats; the
        message names the file and line.
    """
    _check_min_points(min_points)
    file = Path(path)
    frames: list[DetectedFrame] = []
    seen: dict[str, int] = {}
    for number, line in enumerate(_read_text(file).splitlines(), start=1):
        if not line.strip():
            continue
        where = f"{file}, line {number}"
        try:
            record = json.loads(line)
        except json.JSONDecodeError as error:
            raise DetectionFormatError(f"{where}: not JSON ({error.msg})") from None
        frame = _tusimple_frame(record, where, min_points)
        if frame.name in seen:
            raise DetectionFormatError(
                f"{where}: raw_file {frame.name!r} already given on line {seen[frame.name]}"
            )
        seen[frame.name] = number
        frames.append(frame)
    return frames


def _softmax(logits: FloatArray, axis: int) -> FloatArray:
    shifted = logits - np.max(logits, axis=axis, keepdims=True)
    exp = np.exp(shifted)
    return np.asarray(exp / np.sum(exp, axis=axis, keepdims=True), dtype=np.float64)


def decode_ufld(
    output: npt.ArrayLike,
    *,
    row_anchors: Sequence[float] = UFLD_CULANE_ROW_ANCHORS,
    image_size: Sequence[int] = (1640, 590),
    input_size: Sequence[int] = UFLD_INPUT_SIZE,
    min_points: int = UFLD_MIN_POINTS,
    integer: bool = False,
    name: str = "",
) -> DetectedFrame:
    """Decode Ultra Fast Lane Detection's (v1) row-anchor output into lanes.

    The decoding is UFLD's own (cfzd/Ultra-Fast-Lane-Detection, ``demo.py`` and
    ``evaluation/eval_wrapper.py``, ``localization_type='rel'``): per lane and row anchor,
    a softmax over the first ``griding_num`` cells gives the location as the expectation of
    the cell index (1-based); when the arg-max over all cells is the last one ("no lane"),
    the row has no point. A lane is kept when it has at least ``min_points`` points (UFLD:
    more than two). Its points are, in image pixels, ``x = loc * w_cell * W / input_w - 1``
    with ``w_cell = (input_w - 1) / (griding_num - 1)``, and ``y = H * anchor / input_h - 1``.

    Parameters
    ----------
    output : array-like
        The network's output for one image, (griding_num + 1, num_anchors, num_lanes)
        logits, row anchors top to bottom as the network emits them (a leading batch
        axis of size 1 is accepted).
    row_anchors : sequence of float, optional
        The anchors' rows in the network input, top to bottom (CULane's 18 by default;
        :data:`UFLD_TUSIMPLE_ROW_ANCHORS` for TuSimple models).
    image_size : (int, int), optional
        (width, height) of the camera image the lanes are given in (1640 x 590).
    input_size : (int, int), optional
        (width, height) of the network input (800 x 288).
    min_points : int, optional
        Fewest points of a lane (3).
    integer : bool, optional
        Truncate as UFLD's scripts do when they write ``.lines.txt``
        (``int(x_scaled) - 1``, ``int(y_scaled) - 1``); False keeps the exact values.
    name : str, optional
        The frame's name.

    Returns
    -------
    DetectedFrame
        Lanes bottom to top; each lane's slot is its index in the tensor (CULane models:
        far-left, ego-left, ego-right, far-right).

    Raises
    ------
    DetectionFormatError
        Wrong shape, fewer than two grid cells, anchors that do not match, non-finite logits.
    """
    _check_min_points(min_points)
    logits = _ufld_logits(output)
    cells, num_anchors, num_lanes = logits.shape
    griding_num = cells - 1
    anchors = np.asarray(row_anchors, dtype=np.float64)
    if anchors.ndim != 1 or anchors.size != num_anchors:
        raise DetectionFormatError(
            f"UFLD output has {num_anchors} row anchors but {anchors.size} anchor rows were given"
        )
    if not np.all(np.isfinite(logits)):
        raise DetectionFormatError("UFLD output: has a non-finite logit")
    image_w, image_h = (float(v) for v in image_size)
    input_w, input_h = (float(v) for v in input_size)
    if min(image_w, image_h, input_w, input_h) <= 0:
        raise ValueError(f"sizes must be positive, got {image_size} and {input_size}")
    prob = _softmax(logits[:-1], axis=0)
    cell_index = np.arange(1, griding_num + 1, dtype=np.float64).reshape(-1, 1, 1)
    loc = np.sum(prob * cell_index, axis=0)  # (num_anchors, num_lanes), in [1, griding_num]
    present = np.argmax(logits, axis=0) != griding_num
    x_image, y_image = _ufld_pixels(
        loc, anchors, griding_num, (image_w, image_h), (input_w, input_h), integer
    )
    return _ufld_frame(present, x_image, y_image, min_points, name)


def _ufld_pixels(
    loc: FloatArray,
    anchors: FloatArray,
    griding_num: int,
    image_size: tuple[float, float],
    input_size: tuple[float, float],
    integer: bool,
) -> tuple[FloatArray, FloatArray]:
    """The image pixels of the expected cells ``loc`` (num_anchors, num_lanes) and of the
    anchor rows (see :func:`decode_ufld`)."""
    image_w, image_h = image_size
    input_w, input_h = input_size
    # the same floating-point steps as UFLD's scripts, so that ``integer=True`` truncates
    # exactly as they do
    columns = np.linspace(0.0, input_w - 1.0, griding_num)
    cell_width = float(columns[1] - columns[0])
    x_scaled = loc * cell_width * image_w / input_w
    y_scaled = image_h * (anchors / input_h)
    if integer:
        return np.trunc(x_scaled) - 1.0, np.trunc(y_scaled) - 1.0
    return x_scaled - 1.0, y_scaled - 1.0


def _ufld_logits(output: npt.ArrayLike) -> FloatArray:
    """UFLD's (griding_num + 1, num_anchors, num_lanes) logits as float64 (a leading batch
    axis of size 1 dropped), with at least two location cells."""
    logits = np.asarray(output, dtype=np.float64)
    if logits.ndim == 4 and logits.shape[0] == 1:
        logits = logits[0]
    if logits.ndim != 3:
        raise DetectionFormatError(
            "UFLD output: expected (griding_num + 1, num_anchors, num_lanes), "
            f"got shape {np.shape(output)}"
        )
    cells = logits.shape[0]
    if cells - 1 < 2:
        raise DetectionFormatError(
            f"UFLD output: {cells} cells along the first axis; need at least 3 "
            "(griding_num >= 2 location cells plus the no-lane cell)"
        )
    return logits


def _ufld_frame(
    present: npt.NDArray[np.bool_],
    x_image: FloatArray,
    y_image: FloatArray,
    min_points: int,
    name: str,
) -> DetectedFrame:
    """The lanes with at least ``min_points`` present rows, bottom to top, each in the slot
    of its index in the tensor."""
    lanes: list[FloatArray] = []
    slots: list[int | None] = []
    for lane in range(present.shape[1]):
        rows = np.flatnonzero(present[:, lane])
        if rows.size < min_points:
            continue
        points = np.column_stack([x_image[rows, lane], y_image[rows]])
        lanes.append(_bottom_to_top(points))
        slots.append(lane)
    return DetectedFrame(name=name, lanes=tuple(lanes), slots=tuple(slots), source="UFLD output")
