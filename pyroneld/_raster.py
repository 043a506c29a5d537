"""Thick open polylines on a mask in numpy, pixel for pixel as OpenCV draws them.

The lane metrics draw lanes with ``cv2.polylines(mask, [points], isClosed=False, color=1,
thickness=t)`` (8-connected lines, integer points). This module draws exactly the same
pixels without OpenCV, by following OpenCV's ``imgproc/src/drawing.cpp`` step by step:

* ``PolyLine`` draws every segment with ``ThickLine``; an open polyline puts a round cap on
  its first point and on the end of every segment.
* ``ThickLine`` with ``t > 1`` fills the segment's rectangle (``FillConvexPoly``, corners in
  16-bit fixed point, ``XY_SHIFT``), after ``FillConvexPoly`` has outlined it with ``Line2``,
  and draws a filled ``Circle`` of radius ``(t + 1) // 2`` (rounded down) at the caps.
* ``t <= 1`` is one 8-connected Bresenham line per segment (``LineIterator``).

Integer arithmetic is done on Python/numpy int64 values with C semantics (``>>`` is an
arithmetic shift, ``/`` truncates towards zero); the double-precision steps (the rectangle's
half-width, ``clipLine``'s intersections) are the same IEEE operations in the same order.
``tests/metrics/test_numpy_backend.py`` compares the result with OpenCV on random polylines.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import numpy.typing as npt

__all__ = ["polyline_mask"]

#: Fixed-point fraction bits of OpenCV's drawing code (drawing.cpp ``XY_SHIFT``).
XY_SHIFT = 16
#: One pixel in fixed point (drawing.cpp ``XY_ONE``).
XY_ONE = 1 << XY_SHIFT
#: Half a pixel in fixed point (the rounding offset used throughout drawing.cpp).
XY_HALF = XY_ONE >> 1

IntArray = npt.NDArray[np.int64]
Spans = list[tuple[IntArray, IntArray, IntArray]]
Pixels = list[tuple[IntArray, IntArray]]


def _cdiv(numerator: int, denominator: int) -> int:
    """C integer division: the quotient truncated towards zero."""
    quotient = abs(numerator) // abs(denominator)
    return quotient if (numerator < 0) == (denominator < 0) else -quotient


def _clip_line(
    width: int, height: int, p1: tuple[int, int], p2: tuple[int, int]
) -> tuple[bool, tuple[int, int], tuple[int, int]]:
    """drawing.cpp ``clipLine(Size2l, Point2l&, Point2l&)``: Cohen-Sutherland on [0, size)."""
    right, bottom = width - 1, height - 1
    x1, y1 = p1
    x2, y2 = p2
    if width <= 0 or height <= 0:
        return False, p1, p2
    c1 = (x1 < 0) + (x1 > right) * 2 + (y1 < 0) * 4 + (y1 > bottom) * 8
    c2 = (x2 < 0) + (x2 > right) * 2 + (y2 < 0) * 4 + (y2 > bottom) * 8
    if (c1 & c2) == 0 and (c1 | c2) != 0:
        if c1 & 12:
            a = 0 if c1 < 8 else bottom
            x1 += int(float(a - y1) * float(x2 - x1) / float(y2 - y1))
            y1 = a
            c1 = (x1 < 0) + (x1 > right) * 2
        if c2 & 12:
            a = 0 if c2 < 8 else bottom
            x2 += int(float(a - y2) * float(x2 - x1) / float(y2 - y1))
            y2 = a
            c2 = (x2 < 0) + (x2 > right) * 2
        if (c1 & c2) == 0 and (c1 | c2) != 0:
            if c1:
                a = 0 if c1 == 1 else right
                y1 += int(float(a - x1) * float(y2 - y1) / float(x2 - x1))
                x1 = a
                c1 = 0
            if c2:
                a = 0 if c2 == 1 else right
                y2 += int(float(a - x2) * float(y2 - y1) / float(x2 - x1))
                x2 = a
                c2 = 0
    return (c1 | c2) == 0, (x1, y1), (x2, y2)


def _line2(
    pixels: Pixels, width: int, height: int, p1: tuple[int, int], p2: tuple[int, int]
) -> None:
    """drawing.cpp ``Line2``: a 1 px line between fixed-point points (the polygon's outline)."""
    inside, (x1, y1), (x2, y2) = _clip_line(width << XY_SHIFT, height << XY_SHIFT, p1, p2)
    if not inside:
        return
    dx, dy = x2 - x1, y2 - y1
    ax, ay = abs(dx), abs(dy)
    if ax > ay:
        if dx < 0:
            dy = -dy
            x1, y1, x2, y2 = x2, y2, x1, y1
        y_step = _cdiv(dy << XY_SHIFT, ax | 1)
        count = (x2 - x1) >> XY_SHIFT
    else:
        if dy < 0:
            dx = -dx
            x1, y1, x2, y2 = x2, y2, x1, y1
        x_step = _cdiv(dx << XY_SHIFT, ay | 1)
        count = (y2 - y1) >> XY_SHIFT
    x1 += XY_HALF
    y1 += XY_HALF
    steps = np.arange(count + 1, dtype=np.int64)
    if ax > ay:
        xs = (x1 >> XY_SHIFT) + steps
        ys = (y1 + steps * y_step) >> XY_SHIFT
    else:
        xs = (x1 + steps * x_step) >> XY_SHIFT
        ys = (y1 >> XY_SHIFT) + steps
    end = np.array([(x2 + XY_HALF) >> XY_SHIFT, (y2 + XY_HALF) >> XY_SHIFT], dtype=np.int64)
    pixels.append((np.append(xs, end[0]), np.append(ys, end[1])))


def _fill_convex_poly(
    spans: Spans, pixels: Pixels, width: int, height: int, v: list[tuple[int, int]]
) -> None:
    """drawing.cpp ``FillConvexPoly`` for 8-connected lines, vertices in fixed point."""
    npts = len(v)
    delta = XY_HALF  # 1 << shift >> 1 with shift == XY_SHIFT
    p0 = v[-1]
    imin = 0
    xmin = xmax = v[0][0]
    ymin = ymax = v[0][1]
    for i, p in enumerate(v):
        if p[1] < ymin:
            ymin, imin = p[1], i
        ymax = max(ymax, p[1])
        xmax = max(xmax, p[0])
        xmin = min(xmin, p[0])
        _line2(pixels, width, height, p0, p)
        p0 = p
    xmin, xmax = (xmin + delta) >> XY_SHIFT, (xmax + delta) >> XY_SHIFT
    ymin, ymax = (ymin + delta) >> XY_SHIFT, (ymax + delta) >> XY_SHIFT
    if npts < 3 or xmax < 0 or ymax < 0 or xmin >= width or ymin >= height:
        return
    ymax = min(ymax, height - 1)
    # two edges walk down the polygon, one each way round: index, step, x, dx, end row
    idx = [imin, imin]
    di = [1, npts - 1]
    x = [-XY_ONE, -XY_ONE]
    dx = [0, 0]
    ye = [ymin, ymin]
    edges = npts
    y = ymin
    while True:
        for i in (0, 1):
            if y < ye[i]:
                continue
            idx0 = idx[i]
            nxt = (idx0 + di[i]) % npts
            while True:
                edges -= 1
                if edges < 0:
                    break
                ty = (v[nxt][1] + delta) >> XY_SHIFT
                if ty > y:
                    xs, xe = v[idx0][0], v[nxt][0]
                    ye[i] = ty
                    dx[i] = _cdiv((xe - xs) * 2 + (ty - y), 2 * (ty - y))
                    x[i] = xs
                    idx[i] = nxt
                    break
                idx0 = nxt
                nxt = (nxt + di[i]) % npts
        if edges < 0:
            return
        stop = min(ye[0], ye[1], ymax + 1)  # rows until an edge ends: x moves linearly
        steps = np.arange(stop - y, dtype=np.int64)
        xa = x[0] + steps * dx[0]
        xb = x[1] + steps * dx[1]
        left = (np.minimum(xa, xb) + XY_HALF) >> XY_SHIFT
        right = (np.maximum(xa, xb) + XY_HALF) >> XY_SHIFT
        rows = y + steps
        keep = (rows >= 0) & (right >= 0) & (left < width)
        spans.append((rows[keep], np.maximum(left[keep], 0), np.minimum(right[keep], width - 1)))
        x[0] += (stop - y) * dx[0]
        x[1] += (stop - y) * dx[1]
        y = stop
        if y > ymax:
            return


@lru_cache(maxsize=64)
def _disc(radius: int) -> tuple[IntArray, IntArray]:
    """drawing.cpp ``Circle`` (filled): each row offset and the half-width drawn on it."""
    half = np.full(2 * radius + 1, -1, dtype=np.int64)
    err, dx, dy, plus, minus = 0, radius, 0, 1, (radius << 1) - 1
    while dx >= dy:
        for offset, extent in ((dy, dx), (-dy, dx), (dx, dy), (-dx, dy)):
            half[offset + radius] = max(half[offset + radius], extent)
        dy += 1
        err += plus
        plus += 2
        mask = -1 if err > 0 else 0  # (err <= 0) - 1
        err -= minus & mask
        dx += mask
        minus -= mask & 2
    offsets = np.arange(-radius, radius + 1, dtype=np.int64)
    drawn = half >= 0
    return offsets[drawn], half[drawn]


def _circle(spans: Spans, width: int, height: int, cx: int, cy: int, radius: int) -> None:
    """A filled ``Circle`` at an integer centre, clipped to the mask."""
    offsets, half = _disc(radius)
    rows = cy + offsets
    left = cx - half
    right = cx + half
    keep = (rows >= 0) & (rows < height) & (right >= 0) & (left < width)
    spans.append((rows[keep], np.maximum(left[keep], 0), np.minimum(right[keep], width - 1)))


def _inside(point: tuple[int, int], width: int, height: int) -> bool:
    """Whether a pixel lies on the mask."""
    return 0 <= point[0] < width and 0 <= point[1] < height


def _thick_segment(
    spans: Spans,
    pixels: Pixels,
    size: tuple[int, int],
    p0: tuple[int, int],
    p1: tuple[int, int],
    thickness: int,
    caps: tuple[bool, bool],
) -> None:
    """drawing.cpp ``ThickLine`` for ``thickness > 1``, 8-connected, integer end points."""
    width, height = size
    if not (_inside(p0, width, height) and _inside(p1, width, height)):
        # OpenCV 4.9+ first clips a thick segment to the image grown by the thickness
        # on every side (clipLine's intersections, truncated), then draws what is left
        m = thickness
        _, q0, q1 = _clip_line(
            width + 2 * m, height + 2 * m, (p0[0] + m, p0[1] + m), (p1[0] + m, p1[1] + m)
        )
        p0, p1 = (q0[0] - m, q0[1] - m), (q1[0] - m, q1[1] - m)
    f0 = (p0[0] << XY_SHIFT, p0[1] << XY_SHIFT)
    f1 = (p1[0] << XY_SHIFT, p1[1] << XY_SHIFT)
    dx = (f0[0] - f1[0]) * (1.0 / XY_ONE)
    dy = (f1[1] - f0[1]) * (1.0 / XY_ONE)
    r = dx * dx + dy * dy
    odd = thickness & 1
    fixed = thickness << (XY_SHIFT - 1)
    if math.fabs(r) > np.finfo(np.float64).eps:
        r = (fixed + odd * XY_ONE * 0.5) / math.sqrt(r)
        dpx = round(dy * r)  # cvRound: nearest, halves to even
        dpy = round(dx * r)
        corners = [
            (f0[0] + dpx, f0[1] + dpy),
            (f0[0] - dpx, f0[1] - dpy),
            (f1[0] - dpx, f1[1] - dpy),
            (f1[0] + dpx, f1[1] + dpy),
        ]
        _fill_convex_poly(spans, pixels, width, height, corners)
    radius = (fixed + XY_HALF) >> XY_SHIFT
    for point, cap in zip((p0, p1), caps, strict=True):
        if cap:
            _circle(spans, width, height, point[0], point[1], radius)


def _bresenham(
    pixels: Pixels, size: tuple[int, int], p0: tuple[int, int], p1: tuple[int, int]
) -> None:
    """drawing.cpp ``Line`` (``LineIterator``, 8-connected, left to right) for thickness 1."""
    width, height = size
    inside_x = 0 <= p0[0] < width and 0 <= p1[0] < width
    if not (inside_x and 0 <= p0[1] < height and 0 <= p1[1] < height):
        inside, p0, p1 = _clip_line(width, height, p0, p1)
        if not inside:
            return
    (x0, y0), (x1, y1) = p0, p1
    if x1 < x0:
        x0, y0, x1, y1 = x1, y1, x0, y0
    dx, dy = x1 - x0, y1 - y0
    ystep = -1 if dy < 0 else 1
    dy = abs(dy)
    steep = dy > dx
    major, minor = (dy, dx) if steep else (dx, dy)
    # LineIterator: every step moves along the major axis, and along the minor one too when
    # the error term (before its update) is negative
    steps = np.arange(major + 1, dtype=np.int64)
    moved = np.zeros(major + 1, dtype=np.int64)
    error = major - 2 * minor
    for k in range(major):
        moved[k + 1] = moved[k] + (error < 0)
        error += -2 * minor + (2 * major if error < 0 else 0)
    if steep:
        xs, ys = x0 + moved, y0 + ystep * steps
    else:
        xs, ys = x0 + steps, y0 + ystep * moved
    pixels.append((xs, ys))


def polyline_mask(
    points: npt.ArrayLike, size: tuple[int, int], thickness: int
) -> npt.NDArray[np.bool_]:
    """Draw an open polyline as ``cv2.polylines(..., isClosed=False, thickness=thickness)``.

    Parameters
    ----------
    points : array-like
        (N, 2) integer (x, y) pixels; fewer than two points draw nothing. Coordinates must
        fit 32-bit integers (as OpenCV's points).
    size : (int, int)
        The mask's (width, height) in pixels.
    thickness : int
        Line thickness in pixels, 1 to 32767 (OpenCV's ``MAX_THICKNESS``).

    Returns
    -------
    numpy.ndarray
        (height, width) bool mask, True where OpenCV would draw.
    """
    width, height = int(size[0]), int(size[1])
    vertices = np.asarray(points, dtype=np.int64).reshape(-1, 2)
    mask = np.zeros((height, width), dtype=np.bool_)
    if vertices.shape[0] < 2 or width <= 0 or height <= 0:
        return mask
    spans: Spans = []
    pixels: Pixels = []
    corners = [(int(x), int(y)) for x, y in vertices]
    for i in range(1, len(corners)):
        if thickness <= 1:
            _bresenham(pixels, (width, height), corners[i - 1], corners[i])
        else:
            caps = (i == 1, True)
            _thick_segment(
                spans, pixels, (width, height), corners[i - 1], corners[i], thickness, caps
            )
    _paint_spans(mask, spans)
    for xs, ys in pixels:
        keep = (xs >= 0) & (xs < width) & (ys >= 0) & (ys < height)
        mask[ys[keep], xs[keep]] = True
    return mask


def _paint_spans(mask: npt.NDArray[np.bool_], spans: Spans) -> None:
    """Set every pixel of the (row, first, last) spans, last included."""
    if not spans:
        return
    rows = np.concatenate([s[0] for s in spans])
    first = np.concatenate([s[1] for s in spans])
    last = np.concatenate([s[2] for s in spans])
    height, width = mask.shape
    edges = np.zeros((height, width + 1), dtype=np.int32)
    np.add.at(edges, (rows, first), 1)
    np.add.at(edges, (rows, last + 1), -1)
    mask |= np.cumsum(edges[:, :width], axis=1, dtype=np.int32) > 0
