"""The "original" baseline: the networks' standard probability-map post-processing.

This is SCNN's ``prob2lines`` tool (``tools/prob2lines/getLane.m`` and ``main.m`` in
XingangPan/SCNN, reused unchanged by ENet-SAD in cardwing/Codes-for-Lane-Detection),
which turns the raw network output into lanes for the CULane evaluation. It is the
raw-output baseline that RONELD and RONELDv2 are compared against (spec section 4).

For each ego map (0-based indices 1 and 2, files ``_2_avg`` / ``_3_avg``) whose existence
flag is 1, sample 18 rows from the bottom of the camera frame up, 20 camera pixels apart
(590, 570, ..., 250 on CULane). ``getLane.m`` maps camera row ``590 - 20 k`` to the map's
1-based row ``uint16(H - 20 k / 590 * H)`` (MATLAB's ``uint16`` rounds to nearest), that is
0-based row ``round(H - 20 k H / 590) - 1``; in that row the arg-max column is a lane point
when its value exceeds 0.3 of full scale; a lane needs at least 2 points. Points are the
(column, row) map pixels sampled, bottom to top.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from pyroneld.culane import CULANE_CAMERA_SIZE, ImageSize

__all__ = [
    "EGO_MAP_INDICES",
    "PROB2LINES_MIN_POINTS",
    "PROB2LINES_NUM_ROWS",
    "PROB2LINES_ROW_STEP",
    "PROB2LINES_THRESHOLD",
    "original_ego_lanes",
    "original_lanes",
    "prob2lines",
    "sample_rows",
]

#: Rows sampled per lane (SCNN ``tools/prob2lines/main.m``: ``pts = 18``).
PROB2LINES_NUM_ROWS = 18
#: Spacing of the sampled rows in camera pixels (``getLane.m``: rows ``590 - (i-1)*20``).
PROB2LINES_ROW_STEP = 20
#: A row's arg-max is a lane point when it exceeds this fraction of full scale
#: (``getLane.m``: ``thr = 0.3``, compared with ``value / 255``).
PROB2LINES_THRESHOLD = 0.3
#: Fewest points of a lane (``getLane.m`` clears a lane with ``sum(coordinate > 0) < 2``).
PROB2LINES_MIN_POINTS = 2
#: The maps a CULane model assigns to the ego lanes, left then right (files ``_2_avg`` and
#: ``_3_avg``; spec sections 1 and 2.7).
EGO_MAP_INDICES: tuple[int, int] = (1, 2)
#: Full scale of 8-bit maps (``getLane.m`` divides by 255).
_UINT8_FULL_SCALE = 255.0

LanePoints = npt.NDArray[np.float64]


def sample_rows(map_height: int, camera_height: int = CULANE_CAMERA_SIZE.height) -> list[int]:
    """The 0-based map rows that ``getLane.m`` samples, bottom first.

    Parameters
    ----------
    map_height : int
        The probability map's height H.
    camera_height : int, optional
        The camera frame's height (CULane: 590).

    Returns
    -------
    list of int
        ``round(H - 20 k H / camera_height) - 1`` (halves rounded up, as MATLAB's
        ``uint16``) for k = 0 .. 17, dropping rows above the map's top.
        At H = 351, camera height 590: 350, 338, 326, ..., 160, 148.
    """
    if map_height <= 0 or camera_height <= 0:
        raise ValueError(
            f"map and camera heights must be positive, got {map_height} and {camera_height}"
        )
    rows: list[int] = []
    for k in range(PROB2LINES_NUM_ROWS):
        one_based = math.floor(
            map_height - k * PROB2LINES_ROW_STEP / camera_height * map_height + 0.5
        )
        if one_based >= 1:
            rows.append(one_based - 1)
    return rows


def _full_scale(dtype: np.dtype[np.generic]) -> float:
    """Full-scale value of a map's dtype: 255 for uint8, 1 for floating point."""
    if dtype == np.uint8:
        return _UINT8_FULL_SCALE
    if np.issubdtype(dtype, np.floating):
        return 1.0
    raise TypeError(f"probability maps must be uint8 or floating point, got {dtype}")


def prob2lines(
    prob_map: npt.ArrayLike, camera_height: int = CULANE_CAMERA_SIZE.height
) -> LanePoints | None:
    """Extract one lane from one probability map as ``getLane.m`` does.

    Parameters
    ----------
    prob_map : array-like
        (H, W) map, uint8 (0..255) or float in [0, 1].
    camera_height : int, optional
        The camera frame's height, which sets the sampled rows (CULane: 590).

    Returns
    -------
    numpy.ndarray or None
        (N, 2) float64 (x, y) map pixels (arg-max column, sampled row), bottom to top,
        or None when fewer than 2 rows pass the threshold.
    """
    score = np.asarray(prob_map)
    if score.ndim != 2 or score.shape[0] == 0 or score.shape[1] == 0:
        raise ValueError(f"probability map must be a non-empty (H, W) array, got {score.shape}")
    limit = PROB2LINES_THRESHOLD * _full_scale(score.dtype)
    points: list[tuple[float, float]] = []
    for row in sample_rows(score.shape[0], camera_height):
        column = int(np.argmax(score[row]))
        if float(score[row, column]) > limit:
            points.append((float(column), float(row)))
    if len(points) < PROB2LINES_MIN_POINTS:
        return None
    return np.array(points, dtype=np.float64)


def original_ego_lanes(
    maps: npt.ArrayLike,
    exist: Sequence[bool] | None,
    camera_size: ImageSize = CULANE_CAMERA_SIZE,
) -> tuple[LanePoints | None, LanePoints | None]:
    """The baseline's ego-left and ego-right lanes for one frame.

    Parameters
    ----------
    maps : array-like
        (K, H, W) probability maps, far-left first, uint8 or float in [0, 1]; K >= 3.
    exist : sequence of bool or None
        The model's existence flags, one per map; a lane is read only from an ego map
        whose flag is set. None (no ``.exist.txt``) reads both ego maps.
    camera_size : ImageSize, optional
        The camera frame's size (its height sets the sampled rows).

    Returns
    -------
    tuple
        ``(left, right)``, each an (N, 2) float64 array of (x, y) map pixels or None.
    """
    stack = np.asarray(maps)
    if stack.ndim != 3 or stack.shape[0] <= max(EGO_MAP_INDICES):
        raise ValueError(
            f"maps must be (K, H, W) with K >= {max(EGO_MAP_INDICES) + 1}, got {stack.shape}"
        )
    if exist is not None and len(exist) != stack.shape[0]:
        raise ValueError(f"{len(exist)} existence flags for {stack.shape[0]} maps")
    left_index, right_index = EGO_MAP_INDICES

    def lane_of(index: int) -> LanePoints | None:
        if exist is not None and not exist[index]:
            return None
        return prob2lines(stack[index], camera_size.height)

    return lane_of(left_index), lane_of(right_index)


def original_lanes(
    maps: npt.ArrayLike,
    exist: Sequence[bool] | None,
    camera_size: ImageSize = CULANE_CAMERA_SIZE,
) -> list[LanePoints]:
    """The baseline's lanes for one frame as a list, left lane first.

    Parameters
    ----------
    maps, exist, camera_size
        As for :func:`original_ego_lanes`.

    Returns
    -------
    list of numpy.ndarray
        The lanes found (0, 1 or 2), each (N, 2) float64 (x, y) map pixels.
    """
    return [lane for lane in original_ego_lanes(maps, exist, camera_size) if lane is not None]
