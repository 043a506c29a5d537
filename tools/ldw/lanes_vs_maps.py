"""The LDW on one drive seen by the maps and by the simulated lane-output detector: same warnings?

    python tools/ldw/lanes_vs_maps.py                          # the default drive (make demo)
    python tools/ldw/lanes_vs_maps.py --levels clean,noisy,degraded
    python tools/ldw/lanes_vs_maps.py --scenario drift_left_0.1mps_72kmh --scenario ...

Each input runs the whole LDW (``ldw_demo.runner.run``, python-can's virtual bus, no video):
"maps" is the network's probability maps tracked with ``Tracker.update``, "lanes LEVEL" the
simulated lane-output detector of pyroneld.synth at that level (seeded like the drive) tracked
with the lanes-in entry ``Tracker.update_lanes`` (``ldw-demo --detector lanes
--detector-level LEVEL``). One markdown row per segment and input: departures expected /
warned, false warnings, each warning (side, time, true DLC, inside the ISO 17361 zone or not),
and the lateral offset's error against the truth, RMS and 95th percentile of its magnitude,
over the frames whose lane the estimate agrees with (as summary.json's RMS).
"""

from __future__ import annotations

import argparse
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ldw_demo.drive import segments_for
from ldw_demo.runner import RunOptions, RunResult, run
from ldw_demo.summary import aligned_records
from pyroneld.synth.lane_detector import LANE_DETECTOR_LEVELS


def run_input(scenario: str | None, seed: int, level: str | None) -> RunResult:
    """The drive (None: the default one) from the maps (``level`` None) or the lanes."""
    with tempfile.TemporaryDirectory() as out:
        options = RunOptions(
            out_dir=Path(out),
            interface="virtual",
            channel="lanes-vs-maps",
            video=False,
            plot=False,
            progress=False,
        )
        return run(segments_for(scenario, seed, detector=level), options)


def offset_errors(result: RunResult, segment: int) -> np.ndarray:
    """|estimated - true| lateral offset (m) over the segment's aligned frames."""
    records = aligned_records([r for r in result.records if r.segment == segment])
    return np.array(
        [
            abs(r.offset - r.truth_offset)
            for r in records
            if r.offset is not None and r.truth_offset is not None
        ],
        dtype=np.float64,
    )


def rows(label: str, result: RunResult) -> list[str]:
    out = []
    for k, s in enumerate(result.segments):
        warns = ", ".join(
            f"{w['side'][0].upper()} {w['t']:.2f} s {w['truth_dlc']:+.2f} m"
            + ("" if w.get("in_iso_zone") else " (outside zone)")
            + (" FALSE" if w["false"] else "")
            for w in s.warnings
        )
        err = offset_errors(result, k)
        rms = float(np.sqrt(np.mean(err**2))) if err.size else float("nan")
        p95 = float(np.percentile(err, 95)) if err.size else float("nan")
        out.append(
            f"| {s.name} | {label} | {s.departures_expected} / {s.departures_warned} | "
            f"{s.false_warnings} | {warns or '-'} | {100 * rms:.2f} | {100 * p95:.2f} |"
        )
    return out


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", action="append", help="scenario or smoke (repeatable)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--levels", default="noisy", help="detector levels (default %(default)s)")
    args = p.parse_args(argv)
    levels = [v.strip() for v in args.levels.split(",") if v.strip()]
    bad = [v for v in levels if v not in LANE_DETECTOR_LEVELS]
    if bad:
        p.error(f"--levels: unknown {bad}; choose from {sorted(LANE_DETECTOR_LEVELS)}")
    print(
        "| segment | input | departures / warned | false | warnings (side, t, true DLC) "
        "| offset RMS (cm) | offset p95 (cm) |"
    )
    print("| --- | --- | --- | --- | --- | ---: | ---: |")
    for scenario in args.scenario or [None]:
        inputs: list[tuple[str, str | None]] = [("maps", None)]
        inputs += [(f"lanes {lv}", lv) for lv in levels]
        for label, level in inputs:
            print("\n".join(rows(label, run_input(scenario, args.seed, level))), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
