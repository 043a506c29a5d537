"""Per-frame timing of the tracker against the memory-bandwidth floor (``pyroneld bench``).

For every frame of a clip, warm cache (each measurement repeated ``repeats`` times on the
same frame, the per-frame figure is the median of the repeats), for uint8 maps and for
float32 maps (``maps.astype(np.float32) / 255``):

- **C core**: ``roneld_process`` alone, timed in C (:func:`pyroneld._bench.time_core`);
- **Python call**: ``Tracker.update`` timed with :func:`time.perf_counter`, and its excess
  over the C core (what the wrapper adds), measured paired: each repeat times the core and
  then the call on the same frame, and the excess is the median of the repeats'
  differences (not a difference of two medians taken in separate runs). A difference
  below zero is timing noise; the report then says the call adds no measurable time;
- **floor**: one streaming pass over the same maps, the least any method that looks at
  every pixel can cost, measured two ways: a C pass compiled like the core
  (:func:`pyroneld._bench.time_stream`) and numpy's ``maps.max()``; the faster is "the floor";
- **PNG decoding**: :func:`pyroneld.culane.load_maps` (the same for both inputs).

Then **cold**, as a camera delivers a clip: the frames, decoded beforehand, are walked in
order, each read once per round by the C core (one tracker tracking the clip) and once by
the C streaming pass, so that each frame comes from memory rather than from the cache its
previous reading filled. A clip smaller than twice :data:`COLD_EVICT_BYTES` is walked as
fresh copies of itself, enough for half of them to be that many bytes (each copy a new clip
for the tracker). The core and the pass take turns copy by copy, the pass half the walk
behind, so that both see the machine as it is at the time and only one of them runs through
a copy: between two frames only the walk itself runs, and the tracker's code stays cached, as
it does in a camera loop.

Then **evicted**: the clip once per round, the core and the pass taking turns frame by frame,
each reading after an untimed read of an eviction buffer of :data:`COLD_EVICT_BYTES`, so
that the tracker's code, its state and the page tables are cold as well: a frame after other
work has flushed every cache.

The per-frame cold and evicted figures are medians over ``cold_rounds`` rounds (and over
the copies).

The report gives the median and 95th percentile over frames of the per-frame figures and
the ratio of each median to the floor's median. Timing lives here, never in the tests.
"""

from __future__ import annotations

import json
import os
import platform
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from pyroneld import _bench, atomic, culane
from pyroneld.clip import ClipReader
from pyroneld.config import Preset
from pyroneld.optional import require
from pyroneld.tracker import Tracker

tqdm = require("tqdm", "tools").tqdm

__all__ = [
    "COLD_CORE",
    "COLD_EVICT_BYTES",
    "COLD_STREAM",
    "DEFAULT_COLD_ROUNDS",
    "DEFAULT_DECODE_REPEATS",
    "DEFAULT_REPEATS",
    "DTYPES",
    "BenchResult",
    "Stat",
    "format_bench",
    "run_bench",
    "write_bench_json",
]

#: Repeats per frame and measurement (the median of these is the frame's warm-cache figure).
DEFAULT_REPEATS = 20
#: Repeats of PNG decoding per frame (milliseconds each, so fewer are enough).
DEFAULT_DECODE_REPEATS = 3
#: The inputs timed: 8-bit maps as read from the PNGs, and float32 probabilities in [0, 1].
DTYPES = ("uint8", "float32")
#: Full scale of 8-bit maps, to make float32 probabilities of them.
_UINT8_FULL_SCALE = 255.0
#: Rounds of the cold walk (each round reads every frame once; 0: no cold walk).
DEFAULT_COLD_ROUNDS = 5
#: Bytes the cold walk reads at least between two readings of one frame (a smaller clip is
#: walked as copies of itself), and the size of the evicted walk's eviction buffer. 256 MiB
#: is larger than the last-level cache of any desktop or server processor we know of (AMD's
#: 3D V-Cache parts: 96-128 MiB of L3 per socket in 2024).
COLD_EVICT_BYTES = 256 * 1024 * 1024
#: The percentile reported next to the median.
TAIL_PERCENTILE = 95.0
_US = 1e6

CORE = "C core (roneld_process)"
PYTHON = "Python call (Tracker.update)"
OVERHEAD = "Python call - C core"
STREAM = "floor: C streaming pass"
NUMPY = "floor: numpy maps.max()"
DECODE = "PNG decoding (load_maps)"
#: The two cold measures (keys of :attr:`BenchResult.cold`).
COLD_CORE = "C core, cold"
COLD_STREAM = "floor: C streaming pass, cold"
#: How the report prints the two measures of the evicted walk.
EVICTED_LABELS = {COLD_CORE: "C core, evicted", COLD_STREAM: "floor: C streaming pass, evicted"}


@dataclass(frozen=True)
class Stat:
    """Median and tail over frames of per-frame figures, in microseconds."""

    median_us: float
    p95_us: float

    @classmethod
    def of(cls, seconds: npt.ArrayLike) -> Stat:
        """From per-frame figures in seconds."""
        values = np.asarray(seconds, dtype=np.float64) * _US
        return cls(float(np.median(values)), float(np.percentile(values, TAIL_PERCENTILE)))


@dataclass
class BenchResult:
    """What ``pyroneld bench`` measured.

    Attributes
    ----------
    clip : pathlib.Path
        The clip timed.
    frames : int
        Frames timed.
    maps_shape : tuple of int
        (K, H, W) of the maps.
    repeats, decode_repeats : int
        Repeats per frame.
    preset : str
        The tracker preset.
    stats : dict
        dtype name (or ``"png"``) -> measure name -> :class:`Stat`.
    floor : dict
        dtype name -> the measure taken as the floor (the faster streaming pass).
    cold_rounds : int
        Rounds of the cold walk (0: none was made).
    cold : dict
        dtype name -> :data:`COLD_CORE` / :data:`COLD_STREAM` -> :class:`Stat`, the clip
        walked cold as a stream; empty without a cold walk.
    evicted : dict
        The same for the walk with every cache evicted before each frame; empty without a
        cold walk.
    issues : list of str
        Frames skipped for a bad file.
    """

    clip: Path
    frames: int
    maps_shape: tuple[int, ...]
    repeats: int
    decode_repeats: int
    preset: Preset
    stats: dict[str, dict[str, Stat]] = field(default_factory=dict)
    floor: dict[str, str] = field(default_factory=dict)
    cold_rounds: int = 0
    cold: dict[str, dict[str, Stat]] = field(default_factory=dict)
    evicted: dict[str, dict[str, Stat]] = field(default_factory=dict)
    issues: list[str] = field(default_factory=list)

    def floor_us(self, dtype: str) -> float:
        """The floor's median for an input type."""
        return self.stats[dtype][self.floor[dtype]].median_us

    def ratio(self, dtype: str, measure: str) -> float:
        """A measure's median over the floor's median."""
        return self.stats[dtype][measure].median_us / self.floor_us(dtype)

    def cold_ratio(self, dtype: str) -> float:
        """The cold C core's median over the cold streaming pass's median."""
        return _walk_ratio(self.cold[dtype])

    def evicted_ratio(self, dtype: str) -> float:
        """The same for the walk with every cache evicted before each frame."""
        return _walk_ratio(self.evicted[dtype])

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly form (microseconds)."""
        return {
            "clip": str(self.clip),
            "frames": self.frames,
            "maps_shape": list(self.maps_shape),
            "repeats": self.repeats,
            "decode_repeats": self.decode_repeats,
            "preset": self.preset,
            "machine": {"processor": platform.processor(), "cpus": os.cpu_count()},
            "stats": {
                dtype: {name: vars(stat) for name, stat in measures.items()}
                for dtype, measures in self.stats.items()
            },
            "floor": self.floor,
            "core_to_floor": {dtype: self.ratio(dtype, CORE) for dtype in self.floor},
            "cold_rounds": self.cold_rounds,
            "cold": {
                dtype: {name: vars(stat) for name, stat in measures.items()}
                for dtype, measures in self.cold.items()
            },
            "core_to_floor_cold": {dtype: self.cold_ratio(dtype) for dtype in self.cold},
            "evicted": {
                dtype: {name: vars(stat) for name, stat in measures.items()}
                for dtype, measures in self.evicted.items()
            },
            "core_to_floor_evicted": {dtype: self.evicted_ratio(dtype) for dtype in self.evicted},
            "issues": self.issues,
        }


def _walk_ratio(measures: dict[str, Stat]) -> float:
    """A walk's C core median over its streaming pass's median."""
    return measures[COLD_CORE].median_us / measures[COLD_STREAM].median_us


def _median_seconds(fn: Callable[[], object], repeats: int) -> float:
    """Median wall time of ``fn()`` over ``repeats`` calls, by :func:`time.perf_counter`."""
    samples = np.empty(repeats, dtype=np.float64)
    for i in range(repeats):
        start = time.perf_counter()
        fn()
        samples[i] = time.perf_counter() - start
    return float(np.median(samples))


def _paired_seconds(
    tracker: Tracker, maps: npt.NDArray[np.generic], repeats: int
) -> tuple[float, float, float]:
    """Medians of the C core, the Python call and their paired difference, in seconds.

    Each repeat times ``roneld_process`` in C and then ``Tracker.update`` on the same frame,
    back to back, so both see the same cache and clock state.
    """
    core = np.empty(repeats, dtype=np.float64)
    call = np.empty(repeats, dtype=np.float64)
    for i in range(repeats):
        core[i] = float(_bench.time_core(tracker, maps, repeats=1)[0])
        start = time.perf_counter()
        tracker.update(maps)
        call[i] = time.perf_counter() - start
    return float(np.median(core)), float(np.median(call)), float(np.median(call - core))


def _as_input(maps: npt.NDArray[np.uint8], dtype: str) -> npt.NDArray[np.generic]:
    if dtype == "uint8":
        return maps
    return maps.astype(np.float32) / np.float32(_UINT8_FULL_SCALE)


def run_bench(
    clip_dir: str | os.PathLike[str],
    *,
    repeats: int = DEFAULT_REPEATS,
    decode_repeats: int = DEFAULT_DECODE_REPEATS,
    max_frames: int | None = None,
    preset: Preset = "roneldv2",
    dtypes: Sequence[str] = DTYPES,
    progress: bool = True,
    cold_rounds: int = DEFAULT_COLD_ROUNDS,
) -> BenchResult:
    """Time the tracker, the wrapper, PNG decoding and the floor on a clip's frames.

    Parameters
    ----------
    clip_dir : path-like
        A CULane-layout clip.
    repeats, decode_repeats : int, optional
        Repeats per frame (warm cache: the per-frame figure is their median).
    max_frames : int, optional
        Time only the first frames.
    preset : str, optional
        The tracker preset.
    dtypes : sequence of str, optional
        Inputs to time, among :data:`DTYPES`.
    progress : bool, optional
        Show a tqdm progress bar on stderr.
    cold_rounds : int, optional
        Rounds of the cold walk (each frame read once per round by the core, and once by
        the streaming pass); 0 for none.

    Returns
    -------
    BenchResult

    Raises
    ------
    ValueError
        Bad repeats, cold rounds or dtypes, or no readable frame.
    """
    _check_bench_args(repeats, decode_repeats, dtypes)
    if cold_rounds < 0:
        raise ValueError(f"cold rounds must be 0 or more, got {cold_rounds}")
    reader = ClipReader(clip_dir)
    trackers = {dtype: Tracker(preset=preset) for dtype in dtypes}
    figures: dict[str, dict[str, list[float]]] = {
        dtype: {name: [] for name in (CORE, PYTHON, OVERHEAD, STREAM, NUMPY)} for dtype in dtypes
    }
    decode: list[float] = []
    inputs: dict[str, list[npt.NDArray[np.generic]]] = {dtype: [] for dtype in dtypes}
    shape: tuple[int, ...] = ()
    total = len(reader) if max_frames is None else min(len(reader), max_frames)
    with tqdm(total=total, desc="bench", unit="frame", disable=not progress) as bar:
        for item in reader:
            if len(decode) >= total:
                break
            decode.append(_median_seconds(partial(culane.load_maps, item.frame), decode_repeats))
            shape = item.maps.shape
            for dtype in dtypes:
                maps = _as_input(item.maps, dtype)
                _time_frame(figures[dtype], trackers[dtype], maps, repeats)
                if cold_rounds:
                    inputs[dtype].append(maps)
            bar.update(1)
    if not decode:
        raise ValueError(f"{reader.clip_dir}: no readable frame to time")
    result = BenchResult(
        clip=reader.clip_dir,
        frames=len(decode),
        maps_shape=tuple(shape),
        repeats=repeats,
        decode_repeats=decode_repeats,
        preset=preset,
        cold_rounds=cold_rounds,
        issues=reader.issues,
    )
    _add_stats(result, figures, decode)
    for dtype in dtypes if cold_rounds else ():
        result.cold[dtype] = _cold_walk(_stream_copies(inputs[dtype]), preset, cold_rounds)
        result.evicted[dtype] = _cold_walk([inputs[dtype]], preset, cold_rounds, evict=True)
    return result


def _stream_copies(
    frames: list[npt.NDArray[np.generic]],
) -> list[list[npt.NDArray[np.generic]]]:
    """The clip and, when it is under twice :data:`COLD_EVICT_BYTES`, fresh copies of it,
    enough for half of them to be that many bytes."""
    clip_bytes = sum(f.nbytes for f in frames)
    copies = max(1, -(-2 * COLD_EVICT_BYTES // max(clip_bytes, 1)))
    return [frames] + [[f.copy() for f in frames] for _ in range(copies - 1)]


def _cold_walk(
    clips: Sequence[Sequence[npt.NDArray[np.generic]]],
    preset: Preset,
    rounds: int,
    *,
    evict: bool = False,
) -> dict[str, Stat]:
    """Clips of the same frames walked cold: per frame, the median over rounds and clips of
    one cold reading by the C core and by the streaming pass.

    The two take turns often, so that both see the machine as it is at the time. Without
    ``evict``, clip by clip: the core tracks clip ``c`` (a reset tracker), then the pass
    reads clip ``c + len(clips) // 2``, half the walk away, so that only one of them runs
    through a clip and each reading finds its frame evicted by the rest of the walk. With
    ``evict``, frame by frame, each reading after an untimed read of an eviction buffer that
    evicts everything else as well.
    """
    buffer = np.ones(COLD_EVICT_BYTES, dtype=np.uint8) if evict else None
    n = len(clips[0])
    core = np.empty((rounds, len(clips), n), dtype=np.float64)
    stream = np.empty_like(core)
    tracker = Tracker(preset=preset)
    for r in range(rounds):
        for c, frames in enumerate(clips):
            tracker.reset()
            if buffer is None:  # clip by clip, each walked in C: no Python between frames
                other = (c + len(clips) // 2) % len(clips)
                core[r, c] = _bench.time_core_walk(tracker, frames)
                stream[r, other] = _bench.time_stream_walk(clips[other])
                continue
            for i, maps in enumerate(frames):  # frame by frame, each after the eviction read
                buffer.max()
                core[r, c, i] = _bench.time_core_walk(tracker, [maps])[0]
                buffer.max()
                stream[r, c, i] = _bench.time_stream_walk([maps])[0]
    return {
        COLD_CORE: Stat.of(np.median(core.reshape(-1, n), axis=0)),
        COLD_STREAM: Stat.of(np.median(stream.reshape(-1, n), axis=0)),
    }


def _check_bench_args(repeats: int, decode_repeats: int, dtypes: Sequence[str]) -> None:
    """ValueError for repeats below 1 or an unknown input type."""
    if repeats < 1 or decode_repeats < 1:
        raise ValueError(f"repeats must be at least 1, got {repeats} and {decode_repeats}")
    unknown = sorted(set(dtypes) - set(DTYPES))
    if unknown or not dtypes:
        raise ValueError(f"unknown input type(s) {unknown}; choose from {list(DTYPES)}")


def _time_frame(
    out: dict[str, list[float]], tracker: Tracker, maps: npt.NDArray[np.generic], repeats: int
) -> None:
    """Add one frame's medians (C core, Python call, overhead, streaming pass, numpy max)."""
    core, call, overhead = _paired_seconds(tracker, maps, repeats)
    out[CORE].append(core)
    out[PYTHON].append(call)
    out[OVERHEAD].append(overhead)
    out[STREAM].append(float(np.median(_bench.time_stream(maps, repeats=repeats))))
    out[NUMPY].append(_median_seconds(maps.max, repeats))


def _add_stats(
    result: BenchResult, figures: dict[str, dict[str, list[float]]], decode: list[float]
) -> None:
    """The per-frame figures as statistics, each input's floor the faster streaming pass."""
    for dtype, measures in figures.items():
        result.stats[dtype] = {name: Stat.of(values) for name, values in measures.items()}
        stream, numpy_max = result.stats[dtype][STREAM], result.stats[dtype][NUMPY]
        result.floor[dtype] = STREAM if stream.median_us <= numpy_max.median_us else NUMPY
    result.stats["png"] = {DECODE: Stat.of(decode)}


def format_bench(result: BenchResult) -> str:
    """The printed table: per input and measure, median and p95 (us) and x floor."""
    k, h, w = result.maps_shape
    lines = [
        f"{result.frames} frames of {k}x{h}x{w} maps from {result.clip}, preset "
        f"{result.preset}; per frame: median of {result.repeats} warm-cache repeats "
        f"(decoding: {result.decode_repeats}); cold: median of {result.cold_rounds} walks",
        f"{'input':<8}  {'measure':<32}  {'median us':>10}  {'p95 us':>10}  {'x floor':>8}",
    ]
    for dtype in result.floor:
        floor = result.floor_us(dtype)
        for name, stat in result.stats[dtype].items():
            mark = " *" if name == result.floor[dtype] else ""
            ratio = f"{stat.median_us / floor:8.2f}" if name != OVERHEAD else f"{'':>8}"
            lines.append(
                f"{dtype:<8}  {name + mark:<32}  {stat.median_us:10.1f}  {stat.p95_us:10.1f}  "
                f"{ratio}"
            )
    for walk, walks in (("cold", result.cold), ("evicted", result.evicted)):
        for dtype, measures in walks.items():
            floor = measures[COLD_STREAM].median_us
            for name, stat in measures.items():
                label = name if walk == "cold" else EVICTED_LABELS[name]
                lines.append(
                    f"{dtype:<8}  {label:<32}  {stat.median_us:10.1f}  {stat.p95_us:10.1f}  "
                    f"{stat.median_us / floor:8.2f}"
                )
    decode = result.stats["png"][DECODE]
    lines.append(f"{'png':<8}  {DECODE:<32}  {decode.median_us:10.1f}  {decode.p95_us:10.1f}")
    lines.append("* the floor: the faster of the two streaming passes")
    for dtype in result.floor:
        lines.append(
            f"{dtype}: C core / floor = {result.ratio(dtype, CORE):.2f}, "
            + _overhead_text(result.stats[dtype][OVERHEAD].median_us)
        )
    for dtype in result.cold:
        lines.append(
            f"{dtype} cold (the clip walked once per round, {result.cold_rounds} rounds): "
            f"C core / floor = {result.cold_ratio(dtype):.2f}"
        )
    for dtype in result.evicted:
        lines.append(
            f"{dtype} evicted (every cache evicted before each frame, {result.cold_rounds} "
            f"rounds): C core / floor = {result.evicted_ratio(dtype):.2f}"
        )
    return "\n".join(lines)


def _overhead_text(median_us: float) -> str:
    """What the wrapper adds, in words: a negative paired difference is timing noise."""
    if median_us < 0.0:
        return (
            f"Python call adds no measurable time (paired difference {median_us:.1f} us "
            "median, below zero: within the timing noise)"
        )
    return f"Python call adds {median_us:.1f} us (median of paired differences)"


def write_bench_json(result: BenchResult, path: str | os.PathLike[str]) -> Path:
    """Write :meth:`BenchResult.as_dict` as JSON (atomically: a failed write leaves a previous
    file whole)."""
    return atomic.write_text(path, json.dumps(result.as_dict(), indent=1) + "\n")
