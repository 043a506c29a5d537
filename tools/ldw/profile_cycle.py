"""Where one LDW cycle's time goes: maps in to the cycle's last CAN frame out, stage by stage.

    python tools/ldw/profile_cycle.py                        # the default drive (make demo)
    python tools/ldw/profile_cycle.py --runs 3               # + 3 plain runs: the latency alone
    python tools/ldw/profile_cycle.py --scenario smoke --cprofile 25
    python tools/ldw/profile_cycle.py --json out/profile.json

The drive runs through the demo's own frame loop (``ldw_demo.runner.run``: python-can's virtual
bus, the candump log, no video, no plot), so a cycle is exactly what summary.json's
``latency_ms`` measures: from the maps going into the tracker to the last frame leaving
``bus.send``. Timing wrappers on the stage boundaries (``STAGES``) take each stage's exclusive
time per cycle (a stage's time excludes the stages called inside it), and print one markdown
row per stage: median, p95 and mean (us) over the cycles, and the share of the mean cycle.
``other`` is the cycle (as the wrappers see it) less every stage: the pipeline's and the frame
loop's own glue. The wrappers cost about a microsecond per call, so the instrumented cycle is
a little longer than a plain one; ``--runs N`` adds N plain runs (no wrapper) whose latency is
the figure to quote. ``--cprofile N`` profiles the cycles (only them, not the rendering) with
cProfile and prints its N costliest functions by internal time.

Stages: ``tracker`` the C call (``Tracker.update``: maps check, ``roneld_process``, the
Result); ``result`` the Lane objects and their point tables; ``geometry`` the markings on the
road (``fit_lanes``); ``gate``; ``filter`` (``LaneFilter.update``, or the compiled filter's);
``rules`` (``WarningRules.step``); ``codec`` the three messages' signal values and their
``can.Message``; ``dbc encode`` the DBC packing (cantools' ``Message.encode``, or
``codec.MessagePacker``, or the compiled packer, which also does the E2E counter and CRC);
``e2e`` the Profile 2 CRC (in Python); ``can_output`` stamping the frame; ``bus.send``
python-can's virtual bus; ``log`` the candump line (``can.Logger``), written once the cycle's
last frame is out: it is shown, but not counted in ``cycle``, as ``latency_ms`` does not count
it. The compiled filter and packer are timed through the factories that make them
(``FACTORIES``).
"""

from __future__ import annotations

import argparse
import cProfile
import functools
import importlib
import json
import pstats
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ldw_demo import runner
from ldw_demo.drive import segments_for
from ldw_demo.runner import RunOptions, run

# (stage, module, attribute path inside it): the callables timed. A path that does not exist
# (another version of the code) is skipped, and said so.
STAGES: tuple[tuple[str, str, str], ...] = (
    ("tracker", "pyroneld.tracker", "Tracker.update"),
    ("tracker", "pyroneld.tracker", "Tracker.update_lanes"),
    ("geometry", "ldw_demo.pipeline", "fit_lane"),
    ("geometry", "ldw_demo.pipeline", "fit_lanes"),
    ("gate", "ldw_demo.gating", "MeasurementGate.select"),
    ("filter", "ldw_demo.motion", "LaneFilter.update"),
    ("rules", "ldw_demo.rules", "WarningRules.step"),
    ("codec", "ldw_demo.pipeline", "LdwPipeline._messages"),
    ("dbc encode", "cantools.database.can.message", "Message.encode"),
    ("dbc encode", "ldw_demo.codec", "MessagePacker.encode"),
    ("e2e", "ldw_demo.e2e", "protect"),
    ("e2e", "ldw_demo.e2e", "Protector.__call__"),
    ("can_output", "ldw_demo.can_output", "CanOutput.send"),
    ("bus.send", "can.interfaces.virtual", "VirtualBus.send"),
    ("log", "ldw_demo.can_output", "CanOutput.log"),
    ("log", "can.io.canutils", "CanutilsLogWriter.on_message_received"),
)
# Compiled objects (extension types, whose methods cannot be wrapped in place), timed through
# the factory that makes them: (stage, module, factory, methods). The factory's product is
# wrapped in a proxy that times those methods (about a microsecond per call, as a wrapper).
FACTORIES: tuple[tuple[str, str, str, tuple[str, ...]], ...] = (
    ("filter", "ldw_demo.pipeline", "compiled_lane_filter", ("update",)),
    ("dbc encode", "ldw_demo.codec", "frame_packer", ("pack",)),
)
# Stages the frame loop runs after the cycle's last frame is out (not in latency_ms).
AFTER_CYCLE = frozenset({"log"})
# Printed in this order; "other" is what no stage covers.
STAGE_ORDER = (
    "tracker",
    "result",
    "geometry",
    "gate",
    "filter",
    "rules",
    "codec",
    "dbc encode",
    "e2e",
    "can_output",
    "bus.send",
    "log",
    "other",
)


@dataclass
class StageClock:
    """Exclusive time per stage within the current cycle (s), and every finished cycle's."""

    current: dict[str, float] = field(default_factory=dict)
    cycles: list[dict[str, float]] = field(default_factory=list)
    totals: list[float] = field(default_factory=list)
    profile: cProfile.Profile | None = None
    _stack: list[float] = field(default_factory=list)  # time spent in children, per level
    _t0: float | None = None

    def begin_cycle(self) -> None:
        self.current = {}
        self._t0 = time.perf_counter()
        if self.profile is not None:
            self.profile.enable()

    def end_cycle(self) -> None:
        if self._t0 is None:
            return
        total = time.perf_counter() - self._t0
        if self.profile is not None:
            self.profile.disable()
        self._t0 = None
        self.current["other"] = total - sum(self.current.values())
        self.cycles.append(self.current)
        self.totals.append(total)

    def add(self, stage: str, seconds: float) -> None:
        self.current[stage] = self.current.get(stage, 0.0) + seconds

    def timed(self, stage: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        """``fn`` with its exclusive time added to ``stage``."""

        @functools.wraps(fn)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            if self._t0 is None:  # outside a cycle (the run's set-up): not timed
                return fn(*args, **kwargs)
            self._stack.append(0.0)
            t = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                elapsed = time.perf_counter() - t
                children = self._stack.pop()
                self.add(stage, elapsed - children)
                if self._stack:
                    self._stack[-1] += elapsed

        return wrapper

    def timed_tracker(self, fn: Callable[..., Any]) -> Callable[..., Any]:
        """The tracker's update, then its Result's ego lanes and their point tables ("result",
        built once and kept by the Result, as the pipeline reads them)."""
        inner = self.timed("tracker", fn)

        @functools.wraps(fn)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            res = inner(*args, **kwargs)
            if self._t0 is None:
                return res
            t = time.perf_counter()
            for lane in (res.left, res.right):
                if lane is not None and lane.seen:
                    _ = lane.points, lane.point_sigma
            elapsed = time.perf_counter() - t
            self.add("result", elapsed)
            if self._stack:
                self._stack[-1] += elapsed
            return res

        return wrapper


class _TimedProxy:
    """``target`` with the methods ``timed`` (name -> timed callable) replaced."""

    def __init__(self, target: Any, timed: dict[str, Callable[..., Any]]) -> None:
        self._target = target
        self.__dict__.update(timed)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._target, name)


def _resolve(module: str, path: str) -> tuple[Any, str] | None:
    obj: Any = importlib.import_module(module)
    *owners, attr = path.split(".")
    for name in owners:
        obj = getattr(obj, name, None)
        if obj is None:
            return None
    return (obj, attr) if hasattr(obj, attr) else None


class Instrumented:
    """The stage wrappers installed for the duration of a ``with`` block."""

    def __init__(self, clock: StageClock) -> None:
        self.clock = clock
        self._undo: list[tuple[Any, str, Any]] = []
        self.skipped: list[str] = []

    def _patch(self, owner: Any, attr: str, new: Any) -> None:
        self._undo.append((owner, attr, owner.__dict__[attr] if attr in vars(owner) else None))
        setattr(owner, attr, new)

    def __enter__(self) -> Instrumented:
        for stage, module, path in STAGES:
            found = _resolve(module, path)
            if found is None:
                self.skipped.append(f"{module}.{path}")
                continue
            owner, attr = found
            fn = getattr(owner, attr)
            wrapped = self.clock.timed_tracker(fn) if stage == "tracker" else None
            self._patch(owner, attr, wrapped or self.clock.timed(stage, fn))
        for stage, module, path, methods in FACTORIES:
            found = _resolve(module, path)
            if found is None:
                self.skipped.append(f"{module}.{path}")
                continue
            owner, attr = found
            self._patch(owner, attr, self._timed_factory(stage, getattr(owner, attr), methods))
        # A cycle starts when the pipeline's step is called and ends when the frame loop
        # records it (right after it took the latency).
        from ldw_demo.pipeline import LdwPipeline

        step = LdwPipeline.step
        clock = self.clock

        @functools.wraps(step)
        def step_wrapper(*args: Any, **kwargs: Any) -> Any:
            clock.begin_cycle()
            return step(*args, **kwargs)

        record = runner.record_cycle

        @functools.wraps(record)
        def record_wrapper(*args: Any, **kwargs: Any) -> Any:
            clock.end_cycle()
            return record(*args, **kwargs)

        self._patch(LdwPipeline, "step", step_wrapper)
        self._patch(runner, "record_cycle", record_wrapper)
        return self

    def _timed_factory(
        self, stage: str, factory: Callable[..., Any], methods: tuple[str, ...]
    ) -> Callable[..., Any]:
        clock = self.clock

        @functools.wraps(factory)
        def make(*args: Any, **kwargs: Any) -> Any:
            made = factory(*args, **kwargs)
            if made is None:
                return None
            return _TimedProxy(made, {m: clock.timed(stage, getattr(made, m)) for m in methods})

        return make

    def __exit__(self, *exc: object) -> None:
        for owner, attr, old in reversed(self._undo):
            if old is None:
                delattr(owner, attr)
            else:
                setattr(owner, attr, old)
        self._undo.clear()


def run_drive(scenario: str | None, seed: int) -> runner.RunResult:
    """One run of the drive as ``ldw-demo --interface virtual --no-video --no-plot``."""
    with tempfile.TemporaryDirectory() as out:
        options = RunOptions(
            out_dir=Path(out),
            interface="virtual",
            channel="profile-cycle",
            video=False,
            plot=False,
            progress=False,
        )
        return run(segments_for(scenario, seed), options)


def _stats_us(values: Sequence[float]) -> dict[str, float]:
    arr = np.asarray(values, dtype=np.float64) * 1e6
    return {
        "median_us": float(np.median(arr)),
        "p95_us": float(np.percentile(arr, 95)),
        "mean_us": float(arr.mean()),
    }


def stage_table(clock: StageClock) -> dict[str, dict[str, float]]:
    """Per stage: median, p95 and mean exclusive time (us) over the cycles."""
    out: dict[str, dict[str, float]] = {}
    for stage in STAGE_ORDER:
        values = [c.get(stage, 0.0) for c in clock.cycles]
        if any(values):
            out[stage] = _stats_us(values)
    after = [sum(c.get(stage, 0.0) for stage in AFTER_CYCLE) for c in clock.cycles]
    out["cycle"] = _stats_us([t - a for t, a in zip(clock.totals, after, strict=True)])
    return out


def print_table(table: dict[str, dict[str, float]]) -> None:
    mean_cycle = table["cycle"]["mean_us"]
    print("| stage | median us | p95 us | mean us | share of mean |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for stage, s in table.items():
        share = "100 %" if stage == "cycle" else f"{100.0 * s['mean_us'] / mean_cycle:.0f} %"
        if stage in AFTER_CYCLE:
            share = "after the cycle"
        print(
            f"| {stage} | {s['median_us']:.1f} | {s['p95_us']:.1f} | {s['mean_us']:.1f} | {share} |"
        )


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", help="a drive of ldw-demo --scenario (default: the default one)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--runs", type=int, default=0, help="plain runs after the profiled one")
    p.add_argument("--cprofile", type=int, metavar="N", default=0, help="print cProfile's top N")
    p.add_argument("--json", type=Path, help="write the table and the latencies here")
    args = p.parse_args(argv)

    clock = StageClock(profile=cProfile.Profile() if args.cprofile else None)
    with Instrumented(clock) as inst:
        result = run_drive(args.scenario, args.seed)
    for path in inst.skipped:
        print(f"(not in this version: {path})", file=sys.stderr)
    table = stage_table(clock)
    lat = result.summary["latency_ms"]
    print(
        f"{len(clock.cycles)} cycles, instrumented; summary.json latency_ms (with wrappers): "
        f"median {lat['median']:.3f}, p95 {lat['p95']:.3f}, max {lat['max']:.3f}"
    )
    print_table(table)
    plain: list[dict[str, float]] = []
    for k in range(args.runs):
        lat = run_drive(args.scenario, args.seed).summary["latency_ms"]
        plain.append({q: lat[q] for q in ("median", "p95", "max")})
        print(
            f"plain run {k + 1}: latency median {lat['median']:.3f} ms, p95 {lat['p95']:.3f} ms, "
            f"max {lat['max']:.3f} ms"
        )
    if clock.profile is not None:
        pstats.Stats(clock.profile).sort_stats("tottime").print_stats(args.cprofile)
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(
            json.dumps({"stages_us": table, "plain_runs_ms": plain}, indent=1) + "\n"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
