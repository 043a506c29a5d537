"""The synthetic road: a centre line made of clothoid segments, lanes and their markings.

World frame: x east, y north (m); headings in rad counter-clockwise from x. A point on the road
is given by its arc length ``s`` along the centre line (m) and its lateral offset ``d`` from it
(m, positive to the left of the direction of travel). Curvature is positive for a left turn.

Markings are numbered from the left: marking ``j`` lies at ``d = (n_lanes / 2 - j) * lane_width``
and lane ``i`` (0 = leftmost) lies between markings ``i`` and ``i + 1``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import Enum

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

# Default lane width: 3.6 m, e.g. EU motorways (3.5-3.75 m) and US Interstates (12 ft).
DEFAULT_LANE_WIDTH_M = 3.6
# Marking widths, 0.10-0.30 m (the range the scenarios must cover). Normal line 0.15 m: MUTCD
# section 3A.05 (4-6 in.).
DEFAULT_MARKING_WIDTH_M = 0.15
MIN_MARKING_WIDTH_M = 0.10
MAX_MARKING_WIDTH_M = 0.30
# Broken lines: 10 ft segments with 30 ft gaps, MUTCD section 3A.05 (3.05 m / 9.14 m).
DEFAULT_DASH_LENGTH_M = 3.05
DEFAULT_GAP_LENGTH_M = 9.14
# Sampling step of the centre-line table (m); positions between samples are interpolated
# linearly, which is off the true curve by at most step^2 * curvature / 8 (1e-5 m at R = 600 m).
TABLE_STEP_M = 0.25
MIN_LANES = 2
MAX_LANES = 4


class MarkingKind(Enum):
    """How a marking is painted."""

    SOLID = "solid"
    DASHED = "dashed"


@dataclass(frozen=True)
class MarkingStyle:
    """Paint of one marking: kind, width and, for dashed lines, dash and gap lengths (m)."""

    kind: MarkingKind = MarkingKind.SOLID
    width: float = DEFAULT_MARKING_WIDTH_M
    dash_length: float = DEFAULT_DASH_LENGTH_M
    gap_length: float = DEFAULT_GAP_LENGTH_M
    phase: float = 0.0

    def __post_init__(self) -> None:
        if not MIN_MARKING_WIDTH_M <= self.width <= MAX_MARKING_WIDTH_M:
            raise ValueError(
                f"marking width must be within {MIN_MARKING_WIDTH_M}-{MAX_MARKING_WIDTH_M} m, "
                f"got {self.width}"
            )
        if self.kind is MarkingKind.DASHED and (self.dash_length <= 0.0 or self.gap_length <= 0.0):
            raise ValueError(
                "dash and gap lengths must be positive, "
                f"got {self.dash_length} and {self.gap_length}"
            )

    @property
    def period(self) -> float:
        """Length of one dash plus one gap (m); infinite for solid lines."""
        if self.kind is MarkingKind.SOLID:
            return float("inf")
        return self.dash_length + self.gap_length

    def painted(self, s: ArrayLike) -> BoolArray:
        """Whether arc length ``s`` (m) lies on paint."""
        sa = np.asarray(s, dtype=np.float64)
        if self.kind is MarkingKind.SOLID:
            return np.ones(sa.shape, dtype=bool)
        return np.mod(sa - self.phase, self.period) < self.dash_length

    def dash_index(self, s: ArrayLike) -> NDArray[np.int64]:
        """Index of the dash period that ``s`` falls in (0 for solid lines)."""
        sa = np.asarray(s, dtype=np.float64)
        if self.kind is MarkingKind.SOLID:
            return np.zeros(sa.shape, dtype=np.int64)
        return np.floor((sa - self.phase) / self.period).astype(np.int64)


SOLID = MarkingStyle(MarkingKind.SOLID)
DASHED = MarkingStyle(MarkingKind.DASHED)


@dataclass(frozen=True)
class Marking:
    """A line on the road: lateral offset ``d(s) = offset + slope * (s - s_start)`` over
    ``s_start <= s <= s_end`` (m); ``slope`` is dimensionless (m of lateral per m of road)."""

    offset: float
    style: MarkingStyle = SOLID
    s_start: float = -np.inf
    s_end: float = np.inf
    slope: float = 0.0

    def lateral(self, s: ArrayLike) -> FloatArray:
        """Lateral offset of the marking centre at arc length ``s`` (m)."""
        sa = np.asarray(s, dtype=np.float64)
        if self.slope == 0.0:
            return np.full(sa.shape, self.offset)
        base = 0.0 if not np.isfinite(self.s_start) else self.s_start
        return self.offset + self.slope * (sa - base)


def lateral_offsets(markings: Sequence[Marking], s: ArrayLike) -> FloatArray:
    """Lateral offsets (m) of the centres of ``markings`` at arc lengths ``s``, shape
    (len(markings), *s.shape): :meth:`Marking.lateral` of each (the same arithmetic, so the
    same values), in one vectorised expression for a frame's projection."""
    sa = np.asarray(s, dtype=np.float64)
    offset = np.array([mk.offset for mk in markings], dtype=np.float64)
    slope = np.array([mk.slope for mk in markings], dtype=np.float64)
    base = np.array([mk.s_start if np.isfinite(mk.s_start) else 0.0 for mk in markings])
    grid = (1,) * sa.ndim
    out = np.broadcast_to(offset.reshape(-1, *grid), (len(markings), *sa.shape)).copy()
    tilted = slope != 0.0
    if tilted.any():
        # Markings parallel to the centre line keep their offset exactly.
        t = slope[tilted].reshape(-1, *grid)
        out[tilted] += t * (sa - base[tilted].reshape(-1, *grid))
    return out


@dataclass(frozen=True)
class Segment:
    """A clothoid piece of the centre line: curvature goes linearly from ``curvature_start`` to
    ``curvature_end`` (1/m, positive = left) over ``length`` (m). Equal ends give an arc or a
    straight."""

    length: float
    curvature_start: float = 0.0
    curvature_end: float = 0.0

    def __post_init__(self) -> None:
        if not self.length > 0.0:
            raise ValueError(f"segment length must be positive, got {self.length}")


@dataclass(frozen=True)
class Road:
    """A road of ``n_lanes`` lanes along a clothoid centre line.

    Parameters
    ----------
    segments
        The centre line, from ``s = 0`` on.
    n_lanes
        2 to 4 lanes.
    lane_width
        Distance between neighbouring marking centres (m).
    styles
        One style per marking (``n_lanes + 1``, left to right); default solid outer lines and
        dashed lines between lanes.
    """

    segments: tuple[Segment, ...]
    n_lanes: int = 3
    lane_width: float = DEFAULT_LANE_WIDTH_M
    styles: tuple[MarkingStyle, ...] = ()
    _table: tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray] = field(
        init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        if not self.segments:
            raise ValueError("a road needs at least one segment")
        if not MIN_LANES <= self.n_lanes <= MAX_LANES:
            raise ValueError(f"n_lanes must be {MIN_LANES} to {MAX_LANES}, got {self.n_lanes}")
        if not self.lane_width > 0.0:
            raise ValueError(f"lane_width must be positive, got {self.lane_width}")
        styles = self.styles or default_styles(self.n_lanes)
        if len(styles) != self.n_lanes + 1:
            raise ValueError(
                f"a road of {self.n_lanes} lanes needs {self.n_lanes + 1} marking styles, "
                f"got {len(styles)}"
            )
        object.__setattr__(self, "styles", tuple(styles))
        object.__setattr__(self, "_table", _centre_line_table(self.segments))

    @property
    def length(self) -> float:
        """Total length of the centre line (m)."""
        return float(self._table[0][-1])

    @property
    def n_markings(self) -> int:
        return self.n_lanes + 1

    def marking_offsets(self) -> FloatArray:
        """Lateral offsets of the marking centres, left to right (m)."""
        j = np.arange(self.n_markings, dtype=np.float64)
        return (self.n_lanes / 2.0 - j) * self.lane_width

    def markings(self) -> tuple[Marking, ...]:
        """The lane markings, left to right."""
        return tuple(
            Marking(float(d), style)
            for d, style in zip(self.marking_offsets(), self.styles, strict=True)
        )

    def lane_centre(self, lane: int) -> float:
        """Lateral offset of the centre of lane ``lane`` (0 = leftmost) (m)."""
        if not 0 <= lane < self.n_lanes:
            raise ValueError(f"lane index must be 0..{self.n_lanes - 1}, got {lane}")
        return (self.n_lanes / 2.0 - lane - 0.5) * self.lane_width

    def lane_of(self, d: float) -> int:
        """Index of the lane containing lateral offset ``d`` (clamped to the road's lanes)."""
        lane = int(np.floor(self.n_lanes / 2.0 - d / self.lane_width))
        return min(max(lane, 0), self.n_lanes - 1)

    def curvature(self, s: ArrayLike) -> FloatArray:
        """Centre-line curvature at ``s`` (1/m, positive = left)."""
        table_s, _, _, _, table_k = self._table
        return np.interp(np.asarray(s, dtype=np.float64), table_s, table_k)

    def pose(self, s: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Centre-line position ``(x, y)`` (m) and heading (rad) at arc length ``s``.

        Beyond either end the road continues straight along its end heading.
        """
        table_s, table_x, table_y, table_h, _ = self._table
        sa = np.asarray(s, dtype=np.float64)
        x = np.interp(sa, table_s, table_x)
        y = np.interp(sa, table_s, table_y)
        h = np.interp(sa, table_s, table_h)
        before = sa < 0.0
        after = sa > table_s[-1]
        if np.any(before) or np.any(after):
            extra = np.where(before, sa, np.where(after, sa - table_s[-1], 0.0))
            x = x + extra * np.cos(h)
            y = y + extra * np.sin(h)
        return x, y, h

    def point(self, s: ArrayLike, d: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """World position (m) of the point at arc length ``s`` and lateral offset ``d``."""
        x, y, h = self.pose(s)
        da = np.asarray(d, dtype=np.float64)
        return x - da * np.sin(h), y + da * np.cos(h)


def default_styles(n_lanes: int) -> tuple[MarkingStyle, ...]:
    """Solid edge lines and dashed lines between lanes."""
    inner = (DASHED,) * (n_lanes - 1)
    return (SOLID, *inner, SOLID)


def straight(length: float) -> tuple[Segment, ...]:
    """A straight centre line of ``length`` m."""
    return (Segment(length),)


def curve(
    radius: float,
    *,
    turn: str = "left",
    lead_in: float = 100.0,
    transition: float = 100.0,
    arc: float = 1500.0,
) -> tuple[Segment, ...]:
    """A straight lead-in, a clothoid transition into an arc of ``radius`` m, and the arc.

    ``turn`` is ``"left"`` or ``"right"``; the transition's curvature rate is 1 / (radius *
    transition) per metre, as in a road design spiral.
    """
    if radius <= 0.0:
        raise ValueError(f"curve radius must be positive, got {radius}")
    if turn not in ("left", "right"):
        raise ValueError(f"turn must be 'left' or 'right', got {turn!r}")
    k = (1.0 if turn == "left" else -1.0) / radius
    return (Segment(lead_in), Segment(transition, 0.0, k), Segment(arc, k, k))


def _centre_line_table(
    segments: Sequence[Segment],
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Arc length, x, y, heading and curvature sampled every TABLE_STEP_M along the centre line."""
    s_parts: list[FloatArray] = []
    k_parts: list[FloatArray] = []
    h_parts: list[FloatArray] = []
    s0 = 0.0
    h0 = 0.0
    for seg in segments:
        n = max(int(np.ceil(seg.length / TABLE_STEP_M)), 1)
        local = np.linspace(0.0, seg.length, n + 1)
        rate = (seg.curvature_end - seg.curvature_start) / seg.length
        heading = h0 + seg.curvature_start * local + 0.5 * rate * local**2
        first = 0 if not s_parts else 1
        s_parts.append(s0 + local[first:])
        k_parts.append(seg.curvature_start + rate * local[first:])
        h_parts.append(heading[first:])
        s0 += seg.length
        h0 = float(heading[-1])
    s = np.concatenate(s_parts)
    k = np.concatenate(k_parts)
    h = np.concatenate(h_parts)
    ds = np.diff(s)
    h_mid = 0.5 * (h[1:] + h[:-1])
    k_mid = 0.5 * (k[1:] + k[:-1])
    # Chord of an arc of length ds and curvature k: ds * sinc(k ds / 2), along the mid heading.
    chord = ds * np.sinc(k_mid * ds / (2.0 * np.pi))
    x = np.concatenate([[0.0], np.cumsum(chord * np.cos(h_mid))])
    y = np.concatenate([[0.0], np.cumsum(chord * np.sin(h_mid))])
    return s, x, y, h, k
