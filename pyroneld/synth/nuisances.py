"""What makes a network's maps hard to track, each with its own knob.

- per-pixel (or per-cell) additive noise (fresh per frame, or for fine cells windows of a
  per-drive bank, :class:`NoiseBank`), a Gaussian blur, frame-to-frame flicker of the ridges;
- worn paint (missed dashes, road-fixed: the same dash is missed in every frame) and per-frame
  dropouts of stretches of a ridge;
- spurious blobs, and false lines on the road: arrows and text in the lane, tar seams, the old
  markings left visible in road works;
- occlusion by a vehicle ahead;
- a marking missed over an interval of time (:class:`MarkingMiss`): the crossed marking of a
  lane change while it passes under the camera (``pyroneld.synth.crossing_miss``);
- the response of the network itself (peak, ridge width, far field) through
  :class:`~pyroneld.synth.render.ResponseModel`; :func:`unfamiliar_response` and
  :func:`night_response` are the degraded ones.

Randomness is deterministic: per-frame effects draw from ``numpy.random.default_rng((seed,
frame, salt))`` and road-fixed ones hash ``(seed, object, index)``, so a frame can be rendered
on its own, in any order, and comes out the same.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pyroneld.camera import CameraModel
from pyroneld.synth.render import PROFILE_EXTENT_SIGMA, Blob, Box, ResponseModel
from pyroneld.synth.road import Marking, MarkingKind, MarkingStyle, Road
from pyroneld.synth.scene import MarkingRows, world_to_vehicle
from pyroneld.synth.vehicle import VehicleState

FloatArray = NDArray[np.float64]

# Length of the road-fixed stretches in which solid paint is worn or not (m): one dash period of
# the default broken line (MUTCD 3.05 m + 9.14 m).
WORN_STRETCH_M = 12.19
# Road-works paint: temporary markings are wide, 0.30 m (the upper bound of the marking widths
# covered; cf. MUTCD 3A.05 wide lines, at least twice the normal width).
THICK_MARKING_M = 0.30
# Painted arrows and text are about 5 m long (MUTCD figure 3B-24: 7.5 m arrows on freeways;
# shorter in towns) and are drawn as a ~0.5 m wide response in the lane centre.
ARROW_LENGTH_M = 5.0
ARROW_WIDTH_M = 0.30
# Tar seams: crack sealant lines tens of metres long, slightly askew to the lane.
SEAM_LENGTH_M = 60.0
SEAM_MAX_SLOPE = 0.03
# A false line more than this many lane widths outside the outermost marking is taken as the
# marking of a lane beyond the road's edge (false_line_map).
OUTSIDE_ROAD_LANES = 0.75
# Salts that keep the random streams of different effects apart.
_SALT_FRAME = 0x5EED
_SALT_WORN = 0x3011
_SALT_ARROW = 0xA770
_SALT_SEAM = 0x5EA3
_SALT_NOISE = 0x4015E
# Cells of a noise bank down and across relative to one frame's grid (NoiseBank): three times,
# so that a frame's window is one of (2 grid rows + 1) x (2 grid columns + 1).
NOISE_BANK_SCALE = 3
# Most normal deviates drawn fresh for one frame's noise: 50 000 take numpy ~0.5 ms on this
# machine (10 ns each, docs/SYNTH.md), an eighth of a frame at 230 frames/s. More (small cells)
# come from a NoiseBank.
FRESH_NOISE_MAX_VALUES = 50_000


@dataclass(frozen=True)
class Occluder:
    """A vehicle ahead: its rear at ``gap`` m (+ ``gap_amplitude`` sin(2 pi t / ``period``)),
    centred ``lateral`` m left of the centre of the lane the ego vehicle started in (+
    ``lateral_amplitude`` sin(pi t / ``period``)); ``width`` x ``height`` m (a compact car)."""

    gap: float = 12.0
    gap_amplitude: float = 4.0
    lateral: float = 0.0
    lateral_amplitude: float = 1.2
    period: float = 11.0
    width: float = 1.8
    height: float = 1.5

    def position(self, t: float) -> tuple[float, float]:
        """Gap (m) and lateral offset (m) at time ``t``."""
        gap = self.gap + self.gap_amplitude * np.sin(2.0 * np.pi * t / self.period)
        lat = self.lateral + self.lateral_amplitude * np.sin(np.pi * t / self.period)
        return float(gap), float(lat)


@dataclass(frozen=True)
class MarkingMiss:
    """The network misses road marking ``marking`` (0 = leftmost) from ``t_start`` to
    ``t_end`` (s, start inclusive, end exclusive), over its whole length, in whichever map it
    falls into; ``pyroneld.synth.crossing_miss`` works the interval out for a lane change."""

    marking: int
    t_start: float
    t_end: float

    def __post_init__(self) -> None:
        if self.marking < 0:
            raise ValueError(f"missed marking index must be >= 0, got {self.marking}")
        if not self.t_end > self.t_start:
            raise ValueError(
                f"marking miss must end after it starts, got {self.t_start} .. {self.t_end} s"
            )

    def covers(self, t: float) -> bool:
        """True when the marking is missed at time ``t`` (s)."""
        return self.t_start <= t < self.t_end

    def first_frame_after(self, fps: float) -> int:
        """Index of the first frame (frame i at i / ``fps`` s) in which the marking is seen
        again."""
        i = max(int(np.floor(self.t_end * fps)), 0)
        while i / fps < self.t_end:
            i += 1
        return i


@dataclass(frozen=True)
class MarkingGap:
    """A stretch of road ``s_start .. s_end`` (m) where road markings are not painted (an
    intersection, a crosswalk, a lane opening): the markings ``markings`` (0 = leftmost; empty:
    all of them) give no response there at all."""

    s_start: float
    s_end: float
    markings: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        if not self.s_end > self.s_start:
            raise ValueError(
                f"marking gap must end after it starts, got {self.s_start} .. {self.s_end} m"
            )

    def covers(self, marking_id: int, s: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Where along ``s`` (m) marking ``marking_id`` is unpainted."""
        if self.markings and marking_id not in self.markings:
            return np.zeros(np.shape(s), dtype=bool)
        return (s >= self.s_start) & (s <= self.s_end)


@dataclass(frozen=True)
class FalseLine:
    """A line on the road that the network responds to although it is not a lane marking.

    It is drawn, with relative gain ``gain``, into the map of the road marking it lies closest
    to (seen from the vehicle's current lane).
    """

    marking: Marking
    gain: float


@dataclass(frozen=True)
class Nuisances:
    """Knobs, all off by default.

    Parameters
    ----------
    pixel_noise
        Standard deviation of additive noise (probability units).
    noise_cell_px
        Side of the square cells that share one noise value (px); 1 = independent pixels.
    flicker
        Standard deviation of a per-frame random gain of each ridge (relative).
    worn_prob
        Probability that a dash (dashed lines) or a 12 m stretch (solid lines) is missed by the
        network in every frame (worn paint).
    dropout_prob
        Probability per frame and ridge that a stretch of ``dropout_length_m`` m is missed.
    miss_gain
        Response left on a missed stretch (relative).
    blobs_per_map
        Mean number of spurious blobs per map and frame (Poisson).
    blob_gain
        Range of blob peaks relative to the response peak.
    blur_sigma
        Gaussian blur of the maps (px, 0 = off).
    arrow_spacing_m
        Distance between arrows/text painted in the lane centre (m, 0 = none).
    arrow_gain
        Range of the network's response to them (relative).
    seams_per_km
        Tar seams per km (0 = none).
    seam_gain
        Range of the response to seams (relative).
    ghost_offset_m
        Road works: old markings left ``ghost_offset_m`` to the right of every real one (m, 0 =
        none), drawn with ``ghost_gain``; real markings become ``THICK_MARKING_M`` wide.
    occluders
        Vehicles ahead that hide the markings behind them.
    missed_markings
        Road markings the network misses over an interval of time (drawn with ``miss_gain``),
        e.g. the crossed marking of a lane change while it passes under the camera.
    marking_gaps
        Stretches of road without painted markings (intersections, crosswalks, lane openings).
    extra_lines
        Further lines the network responds to, placed on the road: crosswalk stripes, lines
        invented inside an intersection, the taper line of an opening lane
        (:func:`intersection_lines`, :func:`lane_opening`).
    """

    pixel_noise: float = 0.0
    noise_cell_px: int = 1
    flicker: float = 0.0
    worn_prob: float = 0.0
    dropout_prob: float = 0.0
    dropout_length_m: tuple[float, float] = (4.0, 20.0)
    miss_gain: float = 0.05
    blobs_per_map: float = 0.0
    blob_gain: tuple[float, float] = (0.3, 0.8)
    blur_sigma: float = 0.0
    arrow_spacing_m: float = 0.0
    arrow_gain: tuple[float, float] = (0.4, 0.8)
    seams_per_km: float = 0.0
    seam_gain: tuple[float, float] = (0.3, 0.6)
    ghost_offset_m: float = 0.0
    ghost_gain: float = 0.55
    occluders: tuple[Occluder, ...] = ()
    missed_markings: tuple[MarkingMiss, ...] = ()
    marking_gaps: tuple[MarkingGap, ...] = ()
    extra_lines: tuple[FalseLine, ...] = ()

    def __post_init__(self) -> None:
        for name in ("worn_prob", "dropout_prob"):
            p = getattr(self, name)
            if not 0.0 <= p <= 1.0:
                raise ValueError(f"{name} must be a probability in [0, 1], got {p}")
        for name in ("pixel_noise", "flicker", "blobs_per_map", "blur_sigma", "arrow_spacing_m"):
            if getattr(self, name) < 0.0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)}")
        if self.seams_per_km < 0.0:
            raise ValueError(f"seams_per_km must be >= 0, got {self.seams_per_km}")
        if self.noise_cell_px < 1:
            raise ValueError(f"noise_cell_px must be >= 1, got {self.noise_cell_px}")

    @property
    def roadworks(self) -> bool:
        return self.ghost_offset_m != 0.0


# ---------------------------------------------------------------------- network responses
def unfamiliar_response(base: ResponseModel | None = None) -> ResponseModel:
    """The "unfamiliar road" degradation: lower peaks, wider ridges, a weaker far field.

    The RONELDv2 paper's cross-dataset test (CULane-trained models on TuSimple, its Fig. of
    probability maps) is where tracking helped most; these factors make the synthetic maps
    similarly weak: peak 0.55, ridges twice as wide, response halved every ~25 m.
    """
    b = base or ResponseModel()
    return ResponseModel(
        peak=0.55 * b.peak,
        sigma_px=2.0 * b.sigma_px,
        far_fade_rows=4.0 * b.far_fade_rows,
        far_decay_m=35.0,
        gap_fill=0.85 * b.gap_fill,
        box=b.box,
    )


def night_response(base: ResponseModel | None = None) -> ResponseModel:
    """Night: low confidence (peak 0.45), ridges a little wider, little beyond the headlights."""
    b = base or ResponseModel()
    return ResponseModel(
        peak=0.45 * b.peak,
        sigma_px=1.3 * b.sigma_px,
        far_fade_rows=3.0 * b.far_fade_rows,
        far_decay_m=45.0,
        gap_fill=0.8 * b.gap_fill,
        box=b.box,
    )


# ---------------------------------------------------------------------- road-fixed objects
def hash_uniform(seed: int, stream: int, index: NDArray[np.int64] | int) -> FloatArray:
    """Uniform numbers in [0, 1) that depend only on (seed, stream, index) (splitmix64)."""
    idx = np.asarray(index, dtype=np.int64).astype(np.uint64)
    with np.errstate(over="ignore"):
        z = (
            idx * np.uint64(0x9E3779B97F4A7C15)
            + np.uint64(seed & 0xFFFFFFFF) * np.uint64(0xBF58476D1CE4E5B9)
            + np.uint64(stream & 0xFFFFFFFF) * np.uint64(0x94D049BB133111EB)
        )
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        z = z ^ (z >> np.uint64(31))
    return (z >> np.uint64(11)).astype(np.float64) / float(1 << 53)


def false_lines(
    road: Road, knobs: Nuisances, seed: int, s_from: float, s_to: float
) -> list[FalseLine]:
    """Arrows, tar seams and road-works ghost lines on the stretch ``s_from .. s_to`` (m)."""
    out: list[FalseLine] = []
    if knobs.arrow_spacing_m > 0.0:
        first = int(np.floor(s_from / knobs.arrow_spacing_m))
        last = int(np.ceil(s_to / knobs.arrow_spacing_m))
        style = MarkingStyle(MarkingKind.SOLID, width=ARROW_WIDTH_M)
        for n in range(first, last + 1):
            u = hash_uniform(seed, _SALT_ARROW, np.array([2 * n, 2 * n + 1]))
            lane = int(u[0] * road.n_lanes)
            s0 = n * knobs.arrow_spacing_m
            lo, hi = knobs.arrow_gain
            mk = Marking(road.lane_centre(lane), style, s_start=s0, s_end=s0 + ARROW_LENGTH_M)
            out.append(FalseLine(mk, float(lo + (hi - lo) * u[1])))
    if knobs.seams_per_km > 0.0:
        n_seams = int(np.ceil((s_to - s_from) * knobs.seams_per_km / 1000.0))
        half_road = road.n_lanes * road.lane_width / 2.0
        style = MarkingStyle(MarkingKind.SOLID, width=0.10)
        for n in range(n_seams):
            u = hash_uniform(seed, _SALT_SEAM, np.arange(4 * n, 4 * n + 4))
            s0 = s_from + u[0] * (s_to - s_from)
            d0 = (2.0 * u[1] - 1.0) * half_road
            slope = (2.0 * u[2] - 1.0) * SEAM_MAX_SLOPE
            lo, hi = knobs.seam_gain
            mk = Marking(d0, style, s_start=s0, s_end=s0 + SEAM_LENGTH_M, slope=slope)
            out.append(FalseLine(mk, float(lo + (hi - lo) * u[3])))
    if knobs.roadworks:
        style = MarkingStyle(MarkingKind.SOLID)
        for d in road.marking_offsets():
            mk = Marking(float(d - knobs.ghost_offset_m), style, s_start=s_from, s_end=s_to)
            out.append(FalseLine(mk, knobs.ghost_gain))
    out.extend(
        fl for fl in knobs.extra_lines if fl.marking.s_end >= s_from and fl.marking.s_start <= s_to
    )
    return out


# Zebra crossings: bars along the direction of travel, 0.3 m wide here (the synthetic marking
# maximum; real bars are 0.4-0.6 m, MUTCD 3B.18 12-24 in.) at 1.0 m pitch, 3 m long (the
# crossing's width).
CROSSWALK_BAR_M = 0.30
CROSSWALK_PITCH_M = 1.0
CROSSWALK_LENGTH_M = 3.0
# The network's response to crosswalk bars and to the lines it invents inside an intersection
# (relative): as strong as to worn paint, enough for the tracker to call a lane.
CROSSWALK_GAIN = 0.7
INVENTED_LINE_GAIN = (0.4, 0.7)
# Lines invented inside an intersection run askew across it (slope, m per m).
INVENTED_LINE_MAX_SLOPE = 0.08
_SALT_INTERSECTION = 0x1A7E


def crosswalk_lines(road: Road, s_start: float) -> tuple[FalseLine, ...]:
    """The bars of a zebra crossing over the whole road from ``s_start`` (m)."""
    half = road.n_lanes * road.lane_width / 2.0
    style = MarkingStyle(MarkingKind.SOLID, width=CROSSWALK_BAR_M)
    offsets = np.arange(-half + CROSSWALK_PITCH_M / 2.0, half, CROSSWALK_PITCH_M)
    return tuple(
        FalseLine(
            Marking(float(d), style, s_start=s_start, s_end=s_start + CROSSWALK_LENGTH_M),
            CROSSWALK_GAIN,
        )
        for d in offsets
    )


def intersection_lines(
    road: Road, s_start: float, length: float, seed: int, n_invented: int = 3
) -> tuple[MarkingGap, tuple[FalseLine, ...]]:
    """An intersection ``length`` m long from ``s_start``: no markings over it, a crosswalk at
    either end, and ``n_invented`` lines askew inside it (what a network reports there)."""
    gap = MarkingGap(s_start, s_start + length)
    lines = list(crosswalk_lines(road, s_start))
    lines += crosswalk_lines(road, s_start + length - CROSSWALK_LENGTH_M)
    half = road.n_lanes * road.lane_width / 2.0
    style = MarkingStyle(MarkingKind.SOLID)
    lo, hi = INVENTED_LINE_GAIN
    for n in range(n_invented):
        u = hash_uniform(seed, _SALT_INTERSECTION, np.arange(4 * n, 4 * n + 4))
        s0 = s_start + CROSSWALK_LENGTH_M + u[0] * length / 2.0
        d0 = (2.0 * u[1] - 1.0) * half
        slope = (2.0 * u[2] - 1.0) * INVENTED_LINE_MAX_SLOPE
        mk = Marking(float(d0), style, s_start=s0, s_end=s_start + length, slope=float(slope))
        lines.append(FalseLine(mk, float(lo + (hi - lo) * u[3])))
    return gap, tuple(lines)


def lane_opening(
    road: Road, s_start: float, taper: float
) -> tuple[MarkingGap, tuple[FalseLine, ...]]:
    """A lane opening on the right from ``s_start`` (m): the right edge line turns off along a
    ``taper`` m taper to one lane width further right and carries on there, and the old edge
    line is not painted over the taper (it resumes after it as the new lane's line)."""
    edge = road.n_markings - 1
    d_edge = float(road.marking_offsets()[edge])
    gap = MarkingGap(s_start, s_start + taper, (edge,))
    style = road.styles[edge]
    slope = -road.lane_width / taper
    diverging = Marking(d_edge, style, s_start=s_start, s_end=s_start + taper, slope=slope)
    outer = Marking(d_edge - road.lane_width, style, s_start=s_start + taper)
    return gap, (FalseLine(diverging, 1.0), FalseLine(outer, 1.0))


def roadworks_road(road: Road) -> Road:
    """The same road with every marking painted THICK_MARKING_M wide (road-works paint)."""
    styles = tuple(
        MarkingStyle(st.kind, THICK_MARKING_M, st.dash_length, st.gap_length, st.phase)
        for st in road.styles
    )
    return Road(road.segments, road.n_lanes, road.lane_width, styles)


def false_line_map(road: Road, state: VehicleState, lane: int, line: FalseLine) -> int | None:
    """Map (0..3) that a false line falls into, seen from ``lane``; None if outside all four.

    Between the ego lane's markings it goes to ego-left when it is left of the vehicle centre and
    to ego-right otherwise; outside, to the map of the nearest road marking.
    """
    s_ref = max(state.s, line.marking.s_start)
    d = float(line.marking.lateral(s_ref))
    offsets = road.marking_offsets()
    left, right = offsets[lane], offsets[lane + 1]
    if right <= d <= left:
        return 1 if d > state.d else 2
    j = int(np.argmin(np.abs(offsets - d)))
    # A line well beyond an edge of the road (the new edge of an opening lane) belongs to the
    # marking the road would have there, one lane width further out.
    beyond = max(d - offsets[0], offsets[-1] - d)
    if beyond > OUTSIDE_ROAD_LANES * road.lane_width:
        j = int(round((offsets[0] - d) / road.lane_width))
    k = j - lane + 1
    return k if 0 <= k <= 3 else None


# ---------------------------------------------------------------------- per-frame effects
def frame_rng(seed: int, frame: int) -> np.random.Generator:
    """The random stream of one frame."""
    return np.random.default_rng((seed & 0xFFFFFFFF, frame, _SALT_FRAME))


def ridge_gain(
    knobs: Nuisances,
    rows: MarkingRows,
    style: MarkingStyle,
    marking_id: int,
    seed: int,
    rng: np.random.Generator,
) -> FloatArray:
    """Per-row gain of one real marking's ridge: flicker, worn paint, a per-frame dropout."""
    gain = np.ones(rows.rows.shape)
    if rows.empty:
        return gain
    if knobs.flicker > 0.0:
        gain *= max(0.0, 1.0 + knobs.flicker * float(rng.standard_normal()))
    if knobs.worn_prob > 0.0:
        if style.kind is MarkingKind.DASHED:
            index = style.dash_index(rows.s)
        else:
            index = np.floor(rows.s / WORN_STRETCH_M).astype(np.int64)
        u = hash_uniform(seed, _SALT_WORN + marking_id, index)
        gain = np.where(u < knobs.worn_prob, knobs.miss_gain * gain, gain)
    for gap in knobs.marking_gaps:
        gain = np.where(gap.covers(marking_id, rows.s), 0.0, gain)
    if knobs.dropout_prob > 0.0 and rng.random() < knobs.dropout_prob:
        lo, hi = knobs.dropout_length_m
        length = lo + (hi - lo) * rng.random()
        start = float(rows.distance.min()) + rng.random() * 40.0
        hit = (rows.distance >= start) & (rows.distance <= start + length)
        gain = np.where(hit, knobs.miss_gain * gain, gain)
    return gain


def marking_missed(knobs: Nuisances, marking_id: int, t: float) -> bool:
    """True when road marking ``marking_id`` is missed by the network at time ``t`` (s)."""
    return any(m.marking == marking_id and m.covers(t) for m in knobs.missed_markings)


def spurious_blobs(
    knobs: Nuisances,
    rng: np.random.Generator,
    width: int,
    first_row: float,
    height: int,
    sigma_px: float,
) -> list[Blob]:
    """Random compact activations wholly below ``first_row`` (the horizon or the crop row)."""
    blobs: list[Blob] = []
    if knobs.blobs_per_map <= 0.0:
        return blobs
    counts = rng.poisson(knobs.blobs_per_map, size=4)
    lo, hi = knobs.blob_gain
    for k, n in enumerate(counts):
        for _ in range(int(n)):
            x = rng.uniform(0.0, width - 1.0)
            sx = sigma_px * rng.uniform(1.0, 3.0)
            sy = sigma_px * rng.uniform(1.0, 4.0)
            # Below the horizon by its whole extent: networks do not fire in the sky.
            top = first_row + PROFILE_EXTENT_SIGMA * sy
            y = rng.uniform(min(top, height - 1.0), height - 1.0)
            blobs.append(Blob(k, x, y, sx, sy, float(rng.uniform(lo, hi))))
    return blobs


def noise_field(
    knobs: Nuisances, rng: np.random.Generator, width: int, rows: int
) -> NDArray[np.float32] | None:
    """Additive noise for ``rows`` x ``width`` px of each of the four maps, as a grid of one
    value per ``noise_cell_px`` cell (the renderer stretches it), or None when the knob is off.

    The renderer adds it below the horizon only: networks do not fire in the sky (the sample's
    maps are zero down to the horizon, docs/SYNTH.md).
    """
    if knobs.pixel_noise <= 0.0 or rows <= 0:
        return None
    c = knobs.noise_cell_px
    grid = rng.standard_normal((4, -(-rows // c), -(-width // c)), dtype=np.float32)
    grid *= np.float32(knobs.pixel_noise)
    return grid


def noise_values(knobs: Nuisances, width: int, rows: int) -> int:
    """How many normal deviates one frame's noise takes (four maps, one per cell)."""
    c = knobs.noise_cell_px
    return 4 * -(-rows // c) * -(-width // c)


def uses_noise_bank(knobs: Nuisances, width: int, rows: int) -> bool:
    """True when a frame's noise is too dear to draw fresh (FRESH_NOISE_MAX_VALUES) and comes
    from the drive's :class:`NoiseBank` instead; False without noise."""
    return knobs.pixel_noise > 0.0 and noise_values(knobs, width, rows) > FRESH_NOISE_MAX_VALUES


class NoiseBank:
    """Additive noise for ``rows`` x ``width`` px of each of the four maps, drawn once per drive.

    Fresh noise costs numpy about 10 ns per normal deviate on this machine: 1.6 ms a frame for
    ``noisy``'s 2 px cells (168 000 values), more than all its drawing. Above
    FRESH_NOISE_MAX_VALUES per frame the drive draws, once and from its seed, one bank of
    independent Gaussian cell values (standard deviation ``pixel_noise``) per map,
    NOISE_BANK_SCALE times as many cells down and across as one frame's grid; each frame takes
    the grid-sized window at an offset drawn from its own random stream (one offset for the four
    maps, whose banks are independent), and the renderer stretches it over the map as it does
    fresh noise. Every frame's noise has the distribution of fresh noise, with its cells in the
    same places; the maps' noise is independent of each other; a frame still depends only on
    (seed, frame). Frames are shifted windows of one field: one of (2 grid rows + 1) x (2 grid
    columns + 1), 169 000 for ``noisy``'s maps, against at most a few thousand frames in a
    drive. The trackers see every frame on its own, and the field's values at a fixed pixel
    differ from frame to frame.

    The renderer adds the noise below the horizon only: networks do not fire in the sky (the
    sample's maps are zero down to the horizon, docs/SYNTH.md).
    """

    def __init__(self, knobs: Nuisances, seed: int, width: int, rows: int) -> None:
        if knobs.pixel_noise <= 0.0:
            raise ValueError("a noise bank needs pixel_noise > 0")
        if width < 1 or rows < 1:
            raise ValueError(f"noise region must be at least 1 x 1 px, got {width}x{rows}")
        self.width, self.rows = int(width), int(rows)
        c = knobs.noise_cell_px
        # One frame's grid, as noise_field draws it.
        self.grid_rows, self.grid_cols = -(-rows // c), -(-width // c)
        rng = np.random.default_rng((seed & 0xFFFFFFFF, _SALT_NOISE))
        shape = (4, NOISE_BANK_SCALE * self.grid_rows, NOISE_BANK_SCALE * self.grid_cols)
        self.bank = rng.standard_normal(shape, dtype=np.float32)
        self.bank *= np.float32(knobs.pixel_noise)

    def window(self, rng: np.random.Generator) -> NDArray[np.float32]:
        """The noise grid of one frame: a (4, grid rows, grid columns) view of the bank at a
        random offset."""
        bank_rows, bank_cols = self.bank.shape[1:]
        oy = int(rng.integers(0, bank_rows - self.grid_rows + 1))
        ox = int(rng.integers(0, bank_cols - self.grid_cols + 1))
        return self.bank[:, oy : oy + self.grid_rows, ox : ox + self.grid_cols]


def occluder_box(
    occ: Occluder,
    t: float,
    road: Road,
    state: VehicleState,
    lane0: int,
    camera: CameraModel,
) -> tuple[Box, FloatArray] | None:
    """The occluder's rear face as a map-space box (``camera`` at map resolution) and its four
    corners in that image; None when it is not in front of the camera."""
    gap, lat = occ.position(t)
    s_rear = state.s + gap
    d_c = road.lane_centre(lane0) + lat
    half = occ.width / 2.0
    xs, ys = road.point(np.array([s_rear, s_rear]), np.array([d_c + half, d_c - half]))
    vx, vy = world_to_vehicle(state, xs, ys)
    u0, v0, _ = camera.vehicle_to_image(vx, vy, np.zeros(2))
    u1, v1, _ = camera.vehicle_to_image(vx, vy, np.full(2, occ.height))
    us = np.concatenate([u0, u1])
    vs = np.concatenate([v0, v1])
    if not np.all(np.isfinite(us)):
        return None
    box = Box(float(us.min()), float(vs.min()), float(us.max()), float(vs.max()), keep=0.0)
    return box, np.column_stack([us, vs])
