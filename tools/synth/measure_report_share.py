#!/usr/bin/env python3
"""The measurement behind RONELD_REPORT_WEIGHT_SHARE (docs/ALGORITHM.md section 6): which far
lanes the all-lanes output reports, judged on drives whose truth holds every lane.

    python tools/synth/measure_report_share.py [SCENARIO ...] [--seeds N] [--jobs J]

Every named scenario of pyroneld.synth (or those named), seeds 0..N-1, through the maps-in
entry (RONELDv2); every 10th frame scored with CULane F1 of all lanes against the markings of
the four map slots (the simulator's truth, every lane annotated, where the CULane sample's
truth holds the ego pair only). Columns: the raw network output (SCNN's prob2lines on every
map whose existence flag is set), the library's own ``Result.lanes``, and the library's
reporting rule replayed in Python over the tracker's cache with far lanes admitted from each
share of the heavier ego lane's weight (tools/synth/measure_lanes.py ``_report_lanes``; at the
library's share the replay gives the library's own counts). Pooled per scenario family.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from pyroneld import Tracker
from pyroneld.baseline import prob2lines
from pyroneld.culane import ImageSize
from pyroneld.culane_f1 import CulaneF1
from pyroneld.image_lanes import map_to_image
from pyroneld.synth import make_scenario, scenario_names
from pyroneld.synth.culane_writer import exist_flags

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tools/, run as a script
from synth.measure_lanes import (  # noqa: E402
    DEFAULT_SCORE_STEP,
    _report_lanes,
    _slot_truth,
    scenario_family,
)

#: The shares replayed: the library's before this measurement (0.1), between, and none at all.
SHARES = (0.1, 0.05, 0.03, 0.02, 0.01, 0.0)
#: Duplicate distance of the replay, as RONELD_REPORT_DUP_RATIO (W/20).
DUP_RATIO = 1 / 20
COLUMNS = ("raw", "library", *(f"share {s:g}" for s in SHARES))


@dataclass
class ShareRun:
    """One scenario and seed: CULane F1 of every column."""

    name: str
    seed: int
    f1: dict[str, CulaneF1] = field(default_factory=dict)


def run_share_scenario(name: str, seed: int, step: int = DEFAULT_SCORE_STEP) -> ShareRun:
    """Track scenario ``name`` (``seed``) from its maps, scoring every ``step``-th frame."""
    sc = make_scenario(name, seed=seed)
    camera, size = ImageSize(sc.camera.width, sc.camera.height), ImageSize(*sc.map_size)
    tracker = Tracker(preset="roneldv2")
    unseen: dict[int, int] = {}
    run = ShareRun(name, seed, {c: CulaneF1() for c in COLUMNS})
    for index, fr in enumerate(sc.frames()):
        res = tracker.update(fr.maps)
        for t in tracker.tracks:
            unseen[t.track_id] = 0 if t.seen else unseen.get(t.track_id, 0) + 1
        if index % step:
            continue
        truth = _slot_truth(fr.truth)

        def score(column: str, lanes: list, truth: list = truth) -> None:
            run.f1[column].add_frame(map_to_image(lanes, map_size=size, image_size=camera), truth)

        score("library", [lane.polyline() for lane in res.lanes])
        for s in SHARES:
            drawn = _report_lanes(tracker, res, unseen, 0, DUP_RATIO, size.width, size.height, 0, s)
            score(f"share {s:g}", drawn)
        flags = exist_flags(fr.maps)
        raw = [prob2lines(fr.maps[k], camera.height) for k in range(len(flags)) if flags[k]]
        score("raw", [lane for lane in raw if lane is not None and len(lane) >= 2])
    return run


def _job(job: tuple[str, int]) -> ShareRun:
    return run_share_scenario(*job)


def share_table(runs: Sequence[ShareRun]) -> list[str]:
    """Markdown: per family, F1 (precision / recall) of every column, seeds pooled."""
    out = [
        "| family (scenarios, frames scored) | " + " | ".join(COLUMNS) + " |",
        "| --- |" + " ---: |" * len(COLUMNS),
    ]
    for family in dict.fromkeys(scenario_family(r.name) for r in runs):
        chosen = [r for r in runs if scenario_family(r.name) == family]
        cells = [CulaneF1.merged(r.f1[c] for r in chosen) for c in COLUMNS]
        label = f"{family} ({len({r.name for r in chosen})}, {cells[0].num_frames})"
        out.append(
            f"| {label} | "
            + " | ".join(f"{c.f1:.3f} ({c.precision:.2f} / {c.recall:.2f})" for c in cells)
            + " |"
        )
    return out


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="measure_report_share.py",
        description="the all-lanes report share on full-truth synthetic drives (maps in)",
    )
    ap.add_argument("names", nargs="*", help="scenarios (default: every named one)")
    ap.add_argument("--seeds", type=int, default=1, help="seeds 0..N-1 (default %(default)s)")
    ap.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    args = ap.parse_args(argv)
    known = scenario_names()
    unknown = [n for n in args.names if n not in known]
    if unknown:
        ap.error(f"unknown scenarios {unknown}; known: {', '.join(known)}")
    if args.seeds < 1 or args.jobs < 1:
        ap.error("--seeds and --jobs must be at least 1")
    work = [(n, s) for n in (args.names or known) for s in range(args.seeds)]
    if args.jobs == 1:
        runs = [_job(j) for j in work]
    else:
        with ProcessPoolExecutor(max_workers=args.jobs) as pool:
            runs = list(pool.map(_job, work))
    print("\n".join(share_table(runs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
