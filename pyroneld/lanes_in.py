"""Checking and converting one frame of detected lanes for :meth:`Tracker.update_lanes`.

A lane-output detector (UFLD, LaneATT, CLRNet, ...) gives each lane as points in the pixels
of its W x H frame. :func:`prepare_lanes` checks everything libroneld's
``roneld_process_lanes()`` checks, with a message that names the lane and the point, and
converts the lanes into the C-contiguous float32 arrays the Cython kernel passes on without
a copy. Lanes listed bottom to top (CULane's ``.lines.txt`` order) are reversed to the
library's top-to-bottom order.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pyroneld import _core, errors
from pyroneld._core import Status
from pyroneld.real_numbers import real_array

__all__ = ["PreparedLanes", "SLOT_NAMES", "detector_lanes", "prepare_lanes"]

#: The slot hints in CULane's order (SCNN's maps, UFLD's lanes, CULane's files).
SLOT_NAMES = ("far-left", "ego-left", "ego-right", "far-right")
#: The C library's "no slot hint".
SLOT_UNKNOWN = -1

F32Array = npt.NDArray[np.float32]


@dataclass(frozen=True)
class PreparedLanes:
    """Lanes ready for the C call: top-to-bottom float32 arrays and int slots."""

    xys: list[F32Array]
    confidences: list[F32Array | None]
    sigmas: list[F32Array | None]
    slots: list[int]


def _arg_error(message: str) -> errors.ArgumentError:
    return errors.ArgumentError(message, Status.ERR_ARG)


def _numbers(value: object, what: str) -> npt.NDArray[np.float64]:
    """``value`` as float64 when it holds real numbers (:func:`real_array`), else the
    ArgumentError of every other bad lane."""
    try:
        return real_array(value, what)
    except ValueError as error:
        raise _arg_error(str(error)) from None


def _per_lane(values: Sequence[object] | None, count: int, what: str) -> list[object | None]:
    if values is None:
        return [None] * count
    if isinstance(values, (str, bytes)) or not isinstance(values, Sequence):
        raise _arg_error(f"{what} must be a sequence with one entry per lane or None")
    if len(values) != count:
        raise _arg_error(f"{len(values)} {what} entries for {count} lanes")
    return list(values)


def _check_size(name: str, value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise errors.MapShapeError(
            f"{name} must be an int (px), got {value!r}", Status.ERR_MAP_SIZE
        )
    if not 1 <= int(value) <= _core.MAX_FRAME_SIDE:
        raise errors.MapShapeError(
            f"{name} must be in 1..{_core.MAX_FRAME_SIDE} px, got {value}", Status.ERR_MAP_SIZE
        )
    return int(value)


def _slot(value: object, i: int) -> int:
    if value is None:
        return SLOT_UNKNOWN
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise _arg_error(f"lane {i}: slot must be an int 0..3 or None, got {value!r}")
    slot = int(value)
    if slot == SLOT_UNKNOWN:
        return slot
    if not 0 <= slot < len(SLOT_NAMES):
        raise _arg_error(
            f"lane {i}: slot must be 0..3 (far-left, ego-left, ego-right, far-right) or None, "
            f"got {slot}"
        )
    return slot


def _column(value: object, n: int, i: int, what: str, low_open: float, high: float) -> F32Array:
    arr = _numbers(value, f"lane {i}: {what}")
    if arr.shape != (n,):
        raise _arg_error(f"lane {i}: {what} must have shape ({n},), got {arr.shape}")
    bad = ~(np.isfinite(arr) & (arr > low_open) & (arr <= high))
    if bad.any():
        j = int(np.argmax(bad))
        raise _arg_error(f"lane {i} point {j}: {what} {arr[j]} is outside ({low_open:g}, {high:g}]")
    return np.ascontiguousarray(arr, dtype=np.float32)


def prepare_lanes(
    lanes: Sequence[npt.ArrayLike],
    *,
    width: int,
    height: int,
    slots: Sequence[int | None] | None = None,
    confidences: Sequence[npt.ArrayLike | None] | None = None,
    sigmas: Sequence[npt.ArrayLike | None] | None = None,
) -> PreparedLanes:
    """Check one frame's lanes and convert them for the C library.

    Parameters
    ----------
    lanes : sequence of array-like
        Each (N, 2) (x, y) or (N, 3) (x, y, confidence), px of the W x H frame, every point
        inside [0, W-1] x [0, H-1], rows strictly increasing or strictly decreasing.
    width, height : int
        The frame's size, 1..MAX_FRAME_SIDE px.
    slots : sequence of int or None, optional
        Per lane 0..3 in CULane order (far-left, ego-left, ego-right, far-right) or None
        (unknown); two lanes cannot share a slot.
    confidences : sequence, optional
        Per lane None or (N,) values in (0, 1] (instead of a third column).
    sigmas : sequence, optional
        Per lane None (the tracker decides) or (N,) values in (0, MAX_POINT_SIGMA] px.

    Returns
    -------
    PreparedLanes

    Raises
    ------
    ArgumentError
        A lane, a point, a slot, a confidence or a sigma is wrong, or there are more than
        MAX_INPUT_LANES lanes; the message names the lane and point.
    MapShapeError
        width or height is out of range.
    """
    w = _check_size("width", width)
    h = _check_size("height", height)
    count = _lane_count(lanes)
    slot_list = _slot_list(slots, count)
    conf_list = _per_lane(confidences, count, "confidences")
    sigma_list = _per_lane(sigmas, count, "sigmas")
    out = PreparedLanes(xys=[], confidences=[], sigmas=[], slots=slot_list)
    for i, lane in enumerate(lanes):
        pts = _lane_points(lane, i, w, h)
        n = pts.shape[0]
        c = _lane_confidence(pts, conf_list[i], i)
        sig = sigma_list[i]
        s = None if sig is None else _column(sig, n, i, "sigma", 0.0, _core.MAX_POINT_SIGMA)
        order = _row_order(pts[:, 1], i)
        out.xys.append(np.ascontiguousarray(pts[order, :2], dtype=np.float32))
        out.confidences.append(None if c is None else np.ascontiguousarray(c[order]))
        out.sigmas.append(None if s is None else np.ascontiguousarray(s[order]))
    return out


def _lane_count(lanes: Sequence[npt.ArrayLike]) -> int:
    """How many lanes: ``lanes`` must be a sequence of lanes, at most MAX_INPUT_LANES."""
    if isinstance(lanes, np.ndarray) and lanes.ndim == 2:
        raise _arg_error("lanes must be a sequence of (N, 2) or (N, 3) arrays, not one array")
    if isinstance(lanes, (str, bytes)) or not isinstance(lanes, (Sequence, np.ndarray)):
        raise _arg_error(f"lanes must be a sequence of (N, 2) or (N, 3) arrays, got {lanes!r}")
    count = len(lanes)
    if count > _core.MAX_INPUT_LANES:
        raise _arg_error(f"{count} lanes, at most {_core.MAX_INPUT_LANES} (MAX_INPUT_LANES)")
    return count


def _slot_list(slots: Sequence[int | None] | None, count: int) -> list[int]:
    """The lanes' slots as the library's ints, no slot given twice."""
    slot_list = [_slot(v, i) for i, v in enumerate(_per_lane(slots, count, "slots"))]
    used = [s for s in slot_list if s != SLOT_UNKNOWN]
    if len(used) != len(set(used)):
        dup = next(s for s in used if used.count(s) > 1)
        raise _arg_error(f"two lanes have slot {dup} ({SLOT_NAMES[dup]})")
    return slot_list


def _lane_points(lane: npt.ArrayLike, i: int, w: int, h: int) -> npt.NDArray[np.float64]:
    """Lane ``i``'s (N, 2) or (N, 3) points, checked as the float32 values the library will
    see: at least one, at most MAX_INPUT_POINTS, finite, inside the w x h frame."""
    pts = _numbers(lane, f"lane {i}").astype(np.float32).astype(np.float64)
    if pts.ndim != 2 or pts.shape[1] not in (2, 3):
        raise _arg_error(f"lane {i}: expected an (N, 2) or (N, 3) array, got shape {pts.shape}")
    n = pts.shape[0]
    if n == 0:
        raise _arg_error(f"lane {i}: has no points")
    if n > _core.MAX_INPUT_POINTS:
        raise _arg_error(f"lane {i}: {n} points, at most {_core.MAX_INPUT_POINTS}")
    bad = ~np.isfinite(pts[:, :2]).all(axis=1)
    if bad.any():
        raise _arg_error(f"lane {i} point {int(np.argmax(bad))}: x or y is not finite")
    x, y = pts[:, 0], pts[:, 1]
    outside = (x < 0) | (x > w - 1) | (y < 0) | (y > h - 1)
    if outside.any():
        j = int(np.argmax(outside))
        raise _arg_error(
            f"lane {i} point {j}: ({x[j]}, {y[j]}) is outside the {w}x{h} frame "
            f"[0, {w - 1}] x [0, {h - 1}]"
        )
    return pts


def _lane_confidence(pts: npt.NDArray[np.float64], conf: object, i: int) -> F32Array | None:
    """Lane ``i``'s confidences, from its third column or ``conf`` (not both), checked."""
    if pts.shape[1] == 3:
        if conf is not None:
            raise _arg_error(f"lane {i}: confidence given twice (third column and confidences)")
        conf = pts[:, 2]
    return None if conf is None else _column(conf, pts.shape[0], i, "confidence", 0.0, 1.0)


def _row_order(y: npt.NDArray[np.float64], i: int) -> slice:
    """Lane ``i``'s points top to bottom: rows must be strictly monotonic (listed bottom to
    top, as CULane's files list them, they are reversed)."""
    n = y.shape[0]
    dy = np.diff(y)
    if n > 1 and (dy < 0).all():
        return slice(None, None, -1)  # bottom to top, as CULane's files list them
    if (dy > 0).all():
        return slice(None)
    j = int(np.argmax(dy <= 0)) if (dy <= 0).any() else 0
    raise _arg_error(
        f"lane {i} point {j + 1}: rows must be strictly increasing or strictly "
        f"decreasing (y {y[j]} then {y[j + 1]})"
    )


def detector_lanes(
    lanes: Sequence[npt.ArrayLike],
    slots: Sequence[int | None] | None,
    *,
    width: int,
    height: int,
) -> tuple[list[npt.NDArray[np.float64]], list[int | None]]:
    """A detector's lanes made acceptable to :meth:`Tracker.update_lanes`.

    What detectors write is looser than what the tracker accepts: points a little outside
    the frame (a lane extrapolated past the image edge), several points on one row, more
    lanes than the library's limit. This keeps the points inside [0, W-1] x [0, H-1] and
    the first point of each row, sorted top to bottom; drops lanes left with fewer than two
    points; and keeps at most MAX_INPUT_LANES lanes, the longest (ties: the earlier ones),
    in their order. Slots follow their lanes.

    Parameters
    ----------
    lanes : sequence of array-like
        (N, 2) (x, y) frame pixels, any order.
    slots : sequence of int or None, or None
        Per lane its CULane slot or None.
    width, height : int
        The frame's size.

    Returns
    -------
    (lanes, slots)
        (N, 2) float64 arrays, rows strictly increasing, and their slots.
    """
    kept: list[tuple[npt.NDArray[np.float64], int | None]] = []
    slot_list = list(slots) if slots is not None else [None] * len(lanes)
    for lane, slot in zip(lanes, slot_list, strict=True):
        pts = np.asarray(lane, dtype=np.float64).reshape(-1, 2)
        pts = pts[np.isfinite(pts).all(axis=1)]
        inside = (
            (pts[:, 0] >= 0)
            & (pts[:, 0] <= width - 1)
            & (pts[:, 1] >= 0)
            & (pts[:, 1] <= height - 1)
        )
        pts = pts[inside]
        pts = pts[np.argsort(pts[:, 1], kind="stable")]
        if len(pts) > 1:
            pts = pts[np.r_[True, np.diff(pts[:, 1].astype(np.float32)) > 0]]
        if len(pts) >= 2:
            kept.append((pts, slot))
    if len(kept) > _core.MAX_INPUT_LANES:
        order = sorted(range(len(kept)), key=lambda i: (-len(kept[i][0]), i))
        chosen = sorted(order[: _core.MAX_INPUT_LANES])
        kept = [kept[i] for i in chosen]
    return [k[0] for k in kept], [k[1] for k in kept]
