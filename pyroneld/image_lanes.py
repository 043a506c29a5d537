"""Each method's lanes in camera-image pixels, as CULane's F1 metric scores them.

CULane's benchmark metric (:mod:`pyroneld.culane_f1`) scores every lane in the camera frame's
pixels (1640 x 590), where the active-lane metric (:mod:`pyroneld.metrics`) scores the ego pair
at map resolution. For a dataset run with ``--metric culane-f1`` the methods' lanes become:

- the raw network output (``original``): SCNN's ``prob2lines`` on *every* map whose existence
  flag is set, as SCNN's ``tools/prob2lines/main.m`` writes the CULane prediction files
  (far-left to far-right, all maps when there are no flags), not only the ego pair;
- a tracker: the lanes it reports (today the ego pair), as for the active-lane metric.

Map pixels become image pixels by scaling, ``x * W_image / W_map`` and ``y * H_image /
H_map``, the inverse of how the active-lane metric brings truth to the map.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from pyroneld.baseline import prob2lines
from pyroneld.culane import ImageSize

__all__ = ["map_to_image", "raw_output_lanes", "raw_output_lanes_by_map"]

FloatArray = npt.NDArray[np.float64]


def map_to_image(
    lanes: Sequence[npt.ArrayLike], *, map_size: ImageSize, image_size: ImageSize
) -> list[FloatArray]:
    """Scale lanes from map to image pixels.

    Parameters
    ----------
    lanes : sequence of array-like
        (N, 2) (x, y) map pixels.
    map_size, image_size : ImageSize
        The probability map's and the camera frame's sizes.

    Returns
    -------
    list of numpy.ndarray
        (N, 2) float64 (x, y) image pixels.
    """
    if min(map_size.width, map_size.height, image_size.width, image_size.height) <= 0:
        raise ValueError(f"sizes must be positive, got {map_size} and {image_size}")
    scale = np.array(
        [image_size.width / map_size.width, image_size.height / map_size.height],
        dtype=np.float64,
    )
    out: list[FloatArray] = []
    for i, lane in enumerate(lanes):
        points = np.asarray(lane, dtype=np.float64)
        if points.size == 0:
            out.append(np.zeros((0, 2), dtype=np.float64))
            continue
        if points.ndim != 2 or points.shape[1] != 2:
            raise ValueError(f"lane {i}: expected an (N, 2) array of (x, y), got {points.shape}")
        if not np.all(np.isfinite(points)):
            raise ValueError(f"lane {i}: has a non-finite coordinate")
        out.append(points * scale)
    return out


def raw_output_lanes(
    maps: npt.ArrayLike, exist: Sequence[bool] | None, camera_size: ImageSize
) -> list[FloatArray]:
    """The raw network output's lanes: ``prob2lines`` on every map whose flag is set.

    Parameters
    ----------
    maps : array-like
        (K, H, W) probability maps, far-left first, uint8 or float in [0, 1].
    exist : sequence of bool or None
        One existence flag per map; None (no ``.exist.txt``) reads every map.
    camera_size : ImageSize
        The camera frame's size (its height sets the rows ``prob2lines`` samples).

    Returns
    -------
    list of numpy.ndarray
        The lanes found, far-left first, each (N, 2) float64 (x, y) image pixels, bottom
        to top.
    """
    return [lane for _, lane in raw_output_lanes_by_map(maps, exist, camera_size)]


def raw_output_lanes_by_map(
    maps: npt.ArrayLike, exist: Sequence[bool] | None, camera_size: ImageSize
) -> list[tuple[int, FloatArray]]:
    """:func:`raw_output_lanes` with the index of the map each lane came from.

    Returns
    -------
    list of (int, numpy.ndarray)
        (map index k, lane) far-left first, the lane as in :func:`raw_output_lanes`.
    """
    stack = np.asarray(maps)
    if stack.ndim != 3 or 0 in stack.shape:
        raise ValueError(f"maps must be a non-empty (K, H, W) array, got shape {stack.shape}")
    if exist is not None and len(exist) != stack.shape[0]:
        raise ValueError(f"{len(exist)} existence flags for {stack.shape[0]} maps")
    map_size = ImageSize(width=int(stack.shape[2]), height=int(stack.shape[1]))
    found: list[tuple[int, FloatArray]] = []
    for k in range(stack.shape[0]):
        if exist is not None and not exist[k]:
            continue
        lane = prob2lines(stack[k], camera_size.height)
        if lane is not None:
            found.append((k, lane))
    image = map_to_image([lane for _, lane in found], map_size=map_size, image_size=camera_size)
    return [(k, lane) for (k, _), lane in zip(found, image, strict=True)]
