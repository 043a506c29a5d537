"""The maps argument of pyroneld's extension: what a numpy maps array must be, its conversion
to an array libroneld can read in place, and the words of every error about the maps.

``Tracker.update``, the stage functions and the benchmark timers take their maps through
:func:`as_maps_array` before the extension fills a strided ``roneld_maps_t`` over the array.
When libroneld's own check rejects the maps, the extension passes the status and the
numbers it has to :func:`rejected_maps_error`, which words them. ``update()``'s scale and
offset (where the maps lie in the camera image) are read by :func:`scale_pair` and
:func:`offset_pair`.

The extension imports this module, so it imports nothing of pyroneld's but :mod:`errors`
and ``_header`` (the header's values), never the extension itself.
"""

from __future__ import annotations

import numbers

import numpy as np
import numpy.typing as npt

from pyroneld import errors
from pyroneld._header import (
    MAP_OFFSET_MAX,
    MAP_SCALE_MAX,
    MAP_SCALE_MIN,
    MAX_HEIGHT,
    MAX_MAPS,
    MAX_WIDTH,
    Status,
    status_str,
)

__all__ = ["as_maps_array", "offset_pair", "rejected_maps_error", "scale_pair"]

_U8 = np.dtype(np.uint8)
_F32 = np.dtype(np.float32)


def as_maps_array(maps: npt.ArrayLike, layout: str) -> np.ndarray:
    """``maps`` as a 3-D uint8 or float32 array whose strides libroneld can use.

    The array itself when it is one (read in place); a C-ordered copy only for negative,
    misaligned or odd strides (not a multiple of the element size).

    Raises
    ------
    ArgumentError
        ``layout`` is neither ``"chw"`` nor ``"hwc"``.
    MapShapeError, MapDtypeError
        Not 3-D; neither uint8 nor float32.
    """
    # Runs on every frame: the common case (a 3-D, aligned, forward-strided uint8 or
    # float32 array) takes one attribute read and one comparison per condition.
    arr = maps if isinstance(maps, np.ndarray) else np.asarray(maps)
    if layout != "chw" and layout != "hwc":
        raise errors.ArgumentError(
            f"layout must be 'chw' (K, H, W) or 'hwc' (H, W, K); got {layout!r}", Status.ERR_ARG
        )
    if arr.ndim != 3:
        raise errors.MapShapeError(
            f"maps must be a 3-D array, (K, H, W) for layout 'chw' or (H, W, K) for 'hwc'; "
            f"got a {arr.ndim}-D array of shape {arr.shape}",
            Status.ERR_MAP_COUNT,
        )
    dt = arr.dtype
    # builtin dtypes are singletons: identity first, equality for an equal dtype object
    if dt is not _U8 and dt is not _F32 and dt != _U8 and dt != _F32:
        raise errors.MapDtypeError(
            f"maps must be uint8 (0..255) or float32 (probabilities in [0, 1]); got {dt}. "
            f"Convert with maps.astype(np.float32) for probabilities",
            Status.ERR_DTYPE,
        )
    s0, s1, s2 = arr.strides
    item = dt.itemsize
    if (
        s0 < 0
        or s1 < 0
        or s2 < 0
        or (item != 1 and (s0 % item or s1 % item or s2 % item))
        or not arr.flags.aligned
    ):
        # the only case where the maps are copied; np.ascontiguousarray would hand
        # back a misaligned but C-contiguous array as it is, so copy explicitly
        arr = np.array(arr, dtype=dt, order="C", copy=True)
    return arr


def _xy_pair(v: object, name: str) -> tuple[float, float]:
    """A number or an (x, y) pair of numbers as two floats."""
    # plain floats and ints first: isinstance against numbers.Real is an ABC check
    if type(v) is float or type(v) is int:
        return float(v), float(v)  # type: ignore[arg-type]
    if isinstance(v, (tuple, list)) or (isinstance(v, np.ndarray) and v.ndim == 1):
        pair = tuple(v)  # type: ignore[arg-type]
        if len(pair) == 2:
            x, y = pair
            if (type(x) is float or isinstance(x, numbers.Real)) and (
                type(y) is float or isinstance(y, numbers.Real)
            ):
                return float(x), float(y)
    elif isinstance(v, numbers.Real):
        return float(v), float(v)
    raise errors.ArgumentError(
        f"{name} must be a number or an (x, y) pair of numbers; got {v!r}", Status.ERR_ARG
    )


def scale_pair(scale: object) -> tuple[float, float]:
    """``update()``'s scale as (x, y): image px per map px, each in [MAP_SCALE_MIN,
    MAP_SCALE_MAX]; a number is both."""
    sx, sy = _xy_pair(scale, "scale")
    if not (MAP_SCALE_MIN <= sx <= MAP_SCALE_MAX and MAP_SCALE_MIN <= sy <= MAP_SCALE_MAX):
        raise errors.ArgumentError(
            f"scale out of range: image px per map px, x and y each in "
            f"[{MAP_SCALE_MIN:g}, {MAP_SCALE_MAX:g}] (maps downsampled f times: f); "
            f"got {scale!r}",
            Status.ERR_ARG,
        )
    return sx, sy


def offset_pair(offset: object) -> tuple[float, float]:
    """``update()``'s offset as (x, y): image px of map pixel (0, 0), each at most
    MAP_OFFSET_MAX in magnitude; a number is both."""
    ox, oy = _xy_pair(offset, "offset")
    if not (-MAP_OFFSET_MAX <= ox <= MAP_OFFSET_MAX and -MAP_OFFSET_MAX <= oy <= MAP_OFFSET_MAX):
        raise errors.ArgumentError(
            f"offset out of range: image px of map pixel (0, 0), x and y each in "
            f"[{-MAP_OFFSET_MAX:g}, {MAP_OFFSET_MAX:g}] (maps downsampled f times by area "
            f"averaging: (f - 1) / 2); got {offset!r}",
            Status.ERR_ARG,
        )
    return ox, oy


def rejected_maps_error(
    status: int,
    array: np.ndarray,
    layout: str,
    count: int,
    height: int,
    width: int,
    clip: tuple[int, int] | None = None,
) -> errors.RoneldError:
    """The exception for maps that libroneld rejected with ``status``.

    ``count``, ``height`` and ``width`` are the descriptor's (what the C check saw);
    ``clip`` is the tracker's clip geometry (rows, columns), for a map size that changed
    within a clip.
    """
    st = Status(status)
    context = _context(st, array, layout, count, height, width, clip)
    return errors.error_for(st, f"{status_str(status)}: {context}")


def _context(
    st: Status,
    arr: np.ndarray,
    layout: str,
    count: int,
    height: int,
    width: int,
    clip: tuple[int, int] | None,
) -> str:
    """What to tell the user about maps the C library rejected."""
    if st == Status.ERR_GEOMETRY and clip is not None:
        return (
            f"maps of {height}x{width} (rows x columns) but this clip's are "
            f"{clip[0]}x{clip[1]}; call reset() to start a new clip"
        )
    if st == Status.ERR_MAP_COUNT:
        return (
            f"got K={count} maps (array shape {arr.shape}, layout {layout!r}); this build "
            f"handles 1..{MAX_MAPS} (RONELD_MAX_MAPS)"
        )
    if st == Status.ERR_MAP_SIZE:
        return (
            f"maps of {height} rows x {width} columns (array shape {arr.shape}, layout "
            f"{layout!r}); this build handles 1..{MAX_HEIGHT} rows (RONELD_MAX_HEIGHT) "
            f"and 1..{MAX_WIDTH} columns (RONELD_MAX_WIDTH)"
        )
    if st == Status.ERR_MAP_VALUE:
        a = np.asarray(arr)
        bad = np.argwhere(~((a >= 0) & (a <= 1)))
        where = ""
        if len(bad):
            idx = tuple(int(i) for i in bad[0])
            where = f"; first at index {idx} (value {a[idx]!r})"
        return (
            f"{len(bad)} bad value(s) in float32 maps, which must hold probabilities in "
            f"[0, 1]{where}"
        )
    return f"array shape {arr.shape}, dtype {arr.dtype}, layout {layout!r}"
