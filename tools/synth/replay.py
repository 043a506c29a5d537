"""Drawing rules replayed over RONELDv2's output: the runs, the tables and the command line that
measure_absent.py and measure_top.py share (docs/EVALUATION.md, "The robust preset: what we
tried").

A rule is a label and a factory of drawers; a drawer turns one frame's :class:`Result` into
the ego lanes the rule draws (map-pixel polylines) and may keep state across the frames of
one clip, so each clip gets a fresh drawer. The tracker itself runs RONELDv2 unchanged.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from pyroneld import Result, Tracker, TrackerConfig
from pyroneld.clip import ClipReader
from pyroneld.culane import ImageSize
from pyroneld.culane_f1 import CulaneF1
from pyroneld.image_lanes import map_to_image
from pyroneld.metrics import LaneMetric
from pyroneld.synth import make_scenario, scenario_names
from synth.measure_lanes import scenario_family  # tools/ on the path, as its scripts put it

DEFAULT_CLIP = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "culane-sample"
#: The IoU thresholds of the sample table (the papers' 0.3 / 0.4 / 0.5).
SAMPLE_IOUS = (0.3, 0.4, 0.5)

#: One frame's lanes under a rule, as (N, 2) map-pixel polylines, left first.
Drawer = Callable[[Result], list[np.ndarray]]
#: A rule: its label and a factory of drawers (one per clip).
Rule = tuple[str, Callable[[], Drawer]]


def run_sample(clip: Path, rules: Sequence[Rule]) -> list[str]:
    """The sample table: accuracy and precision at 0.3 / 0.4 / 0.5 and ego-pair CULane F1."""
    tracker = Tracker(config=TrackerConfig.preset("roneldv2"))
    drawers = {label: factory() for label, factory in rules}
    metric = {label: LaneMetric() for label, _ in rules}
    f1 = {label: CulaneF1() for label, _ in rules}
    for item in ClipReader(clip):
        res = tracker.update(item.maps)
        cam = item.frame.camera_size
        for label, _ in rules:
            ego = drawers[label](res)
            metric[label].add_frame(item.frame.lanes, ego, camera_size=cam, map_size=item.map_size)
            f1[label].add_frame(
                map_to_image(ego, map_size=item.map_size, image_size=cam), item.frame.lanes
            )
    out = [
        "| rule | acc@0.3 / 0.4 / 0.5 | prec@0.3 / 0.4 / 0.5 | ego-pair F1 (TP / FP / FN) |",
        "|---|---|---|---|",
    ]
    for label, _ in rules:
        m, f = metric[label], f1[label]
        acc = " / ".join(f"{m.accuracy(t):.3f}" for t in SAMPLE_IOUS)
        prec = " / ".join(f"{m.precision(t):.3f}" for t in SAMPLE_IOUS)
        out.append(f"| {label} | {acc} | {prec} | {f.f1:.3f} ({f.tp} / {f.fp} / {f.fn}) |")
    return out


def run_synth(names: Sequence[str], seeds: Sequence[int], rules: Sequence[Rule]) -> list[str]:
    """The family table: accuracy and precision at 0.3 / 0.5, scenarios pooled per family."""
    families: dict[str, list[dict[str, LaneMetric]]] = {}
    for name in names:
        for seed in seeds:
            sc = make_scenario(name, seed=seed)
            camera, size = ImageSize(sc.camera.width, sc.camera.height), ImageSize(*sc.map_size)
            tracker = Tracker(config=TrackerConfig.preset("roneldv2"))
            drawers = {label: factory() for label, factory in rules}
            metric = {label: LaneMetric() for label, _ in rules}
            for fr in sc.frames():
                res = tracker.update(fr.maps)
                truth = [t for t in fr.truth.ego_lanes if len(t) >= 2]
                for label, _ in rules:
                    metric[label].add_frame(
                        truth, drawers[label](res), camera_size=camera, map_size=size
                    )
            families.setdefault(scenario_family(name), []).append(metric)
    head = " | ".join(label for label, _ in rules)
    out = [
        f"| family (acc@0.3 / 0.5; prec@0.3 / 0.5) | {head} |",
        "| --- |" + " --- |" * len(rules),
    ]
    for family, runs in families.items():
        cells = []
        for label, _ in rules:
            m = LaneMetric.merged(r[label] for r in runs)
            cells.append(
                f"{m.accuracy(0.3):.3f} / {m.accuracy(0.5):.3f}; "
                f"{m.precision(0.3):.3f} / {m.precision(0.5):.3f}"
            )
        out.append(f"| {family} | " + " | ".join(cells) + " |")
    return out


def main(argv: Sequence[str] | None, *, prog: str, description: str, rules: Sequence[Rule]) -> int:
    """``PROG sample [CLIP_DIR]`` or ``PROG synth [SCENARIO ...] [--seeds N]``."""
    ap = argparse.ArgumentParser(prog=prog, description=description)
    sub = ap.add_subparsers(dest="what", required=True)
    sp = sub.add_parser("sample", help="the CULane sample (or another clip)")
    sp.add_argument("clip", nargs="?", type=Path, default=DEFAULT_CLIP)
    sy = sub.add_parser("synth", help="the named synthetic scenarios")
    sy.add_argument("names", nargs="*", help="scenarios (default: every named one)")
    sy.add_argument("--seeds", type=int, default=2, help="seeds 0..N-1 (default %(default)s)")
    args = ap.parse_args(argv)
    if args.what == "sample":
        if not args.clip.is_dir():
            ap.error(f"no clip folder at {args.clip}")
        print("\n".join(run_sample(args.clip, rules)))
        return 0
    known = scenario_names()
    unknown = [n for n in args.names if n not in known]
    if unknown:
        ap.error(f"unknown scenarios {unknown}; known: {', '.join(known)}")
    if args.seeds < 1:
        ap.error("--seeds must be at least 1")
    print("\n".join(run_synth(args.names or known, range(args.seeds), rules)))
    return 0
