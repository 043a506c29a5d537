"""The LDW on every named scenario at several frame rates: one markdown table row per rate.

    python tools/ldw/rate_table.py                       # every scenario at 1, 5, 10, 20 Hz
    python tools/ldw/rate_table.py --fps 5 --scenario intersection --scenario crosswalk
    python tools/ldw/rate_table.py --json out/rates.json # also every run's figures

Per rate: the scenarios run, departures expected and warned, warnings with the true DLC inside
the ISO 17361 zone, false warnings, and the worst offset RMS (cm) over the scenarios; then one
line per scenario with anything missed or false. Runs on python-can's virtual bus, no video.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

from ldw_demo.drive import segments_for
from ldw_demo.runner import RunOptions, run
from pyroneld.synth.scenarios import scenario_names

DEFAULT_RATES = (1.0, 5.0, 10.0, 20.0)


def run_one(name: str, fps: float, seed: int) -> dict:
    with tempfile.TemporaryDirectory() as out:
        options = RunOptions(
            out_dir=Path(out),
            interface="virtual",
            channel=f"rates-{name}-{fps}",
            video=False,
            plot=False,
            progress=False,
        )
        result = run(segments_for(name, seed, fps), options)
    (s,) = result.segments
    zone = [w.get("in_iso_zone") for w in s.warnings if not w["false"]]
    return {
        "scenario": name,
        "fps": fps,
        "frames": s.frames,
        "expected": s.departures_expected,
        "warned": s.departures_warned,
        "in_zone": sum(1 for z in zone if z),
        "false": s.false_warnings,
        "offset_rms_m": s.rms.get("offset_m"),
        "warnings": [
            (w["side"], w.get("truth_dlc"), w.get("truth_rate"), w["false"]) for w in s.warnings
        ],
    }


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--fps", type=float, action="append", help="frame rate (repeatable)")
    p.add_argument("--scenario", action="append", help="scenario name (repeatable)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", type=Path, help="write every run's figures here")
    args = p.parse_args(argv)
    rates = args.fps or list(DEFAULT_RATES)
    names = args.scenario or scenario_names()
    rows = []
    print(
        "| frame rate | scenarios | frames | departures | warned | in ISO zone | false | "
        "worst offset RMS (cm) |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    notes = []
    for fps in rates:
        runs = [run_one(n, fps, args.seed) for n in names]
        rows.extend(runs)
        rms = [r["offset_rms_m"] for r in runs if r["offset_rms_m"] is not None]
        worst = max(rms) * 100.0 if rms else float("nan")
        print(
            f"| {fps:g} Hz | {len(runs)} | {sum(r['frames'] for r in runs)} | "
            f"{sum(r['expected'] for r in runs)} | {sum(r['warned'] for r in runs)} | "
            f"{sum(r['in_zone'] for r in runs)} | {sum(r['false'] for r in runs)} | {worst:.1f} |",
            flush=True,
        )
        for r in runs:
            if r["warned"] < r["expected"] or r["false"] or r["in_zone"] < r["warned"]:
                notes.append(f"{fps:g} Hz {r['scenario']}: {r}")
    for n in notes:
        print(n)
    if args.json is not None:
        args.json.write_text(json.dumps(rows, indent=1) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
