#!/usr/bin/env python3
"""A lane-absent decision for the robust preset (docs/EVALUATION.md, "The robust preset: what
we tried"), replayed in Python over RONELDv2's output before it is built into the library.

    python tools/synth/measure_absent.py sample [CLIP_DIR]
    python tools/synth/measure_absent.py synth [SCENARIO ...] [--seeds N]

The rule: an ego lane the tracker did not see in this frame (it coasts) is not drawn when its
side's ego map shows nothing, that is fewer than N points above the frame's threshold
(``Result.n_points``, spec 2.2, before outlier removal): N = 1, an empty map; N = 4, too few
for a lane (a lane needs more than RONELD_MIN_STRAIGHT = 3 points, spec 2.3). The tracker's
state is not touched, so the replay is what a drawing-only knob would give. ``sample``: the
papers' active-lane accuracy and precision at IoU 0.3 / 0.4 / 0.5 of the ego pair and CULane
F1 of the ego pair on a CULane clip; ``synth``: accuracy and precision at 0.3 / 0.5 on every
named scenario (or those named), seeds 0..N-1, pooled per family.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from pyroneld import Result, Tracker, TrackerConfig
from pyroneld.clip import ClipReader
from pyroneld.culane import ImageSize
from pyroneld.culane_f1 import CulaneF1
from pyroneld.image_lanes import map_to_image
from pyroneld.metrics import LaneMetric
from pyroneld.synth import make_scenario, scenario_names

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tools/, run as a script
from synth.measure_lanes import scenario_family  # noqa: E402

#: Each rule: label and the fewest points an ego map must show for its coasting lane to be
#: drawn (0: always drawn, RONELDv2 itself).
RULES: tuple[tuple[str, int], ...] = (
    ("RONELDv2", 0),
    ("not drawn when its map is empty (N = 1)", 1),
    ("not drawn when its map has too few points for a lane (N = 4)", 4),
)
DEFAULT_CLIP = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "culane-sample"


def drawn_ego(res: Result, config: TrackerConfig, min_points: int) -> list[np.ndarray]:
    """The ego lanes drawn under the rule (left first), as (N, 2) map-pixel polylines."""
    out = []
    for lane, ego_map in ((res.left, config.ego_maps[0]), (res.right, config.ego_maps[1])):
        if lane is None:
            continue
        shows_nothing = ego_map is not None and res.n_points[ego_map] < min_points
        if not lane.seen and shows_nothing:
            continue
        out.append(np.asarray(lane.polyline(), dtype=np.float64))
    return out


def run_sample(clip: Path) -> list[str]:
    config = TrackerConfig.preset("roneldv2")
    tracker = Tracker(config=config)
    metric = {label: LaneMetric() for label, _ in RULES}
    f1 = {label: CulaneF1() for label, _ in RULES}
    for item in ClipReader(clip):
        res = tracker.update(item.maps)
        cam = item.frame.camera_size
        for label, n in RULES:
            ego = drawn_ego(res, config, n)
            metric[label].add_frame(item.frame.lanes, ego, camera_size=cam, map_size=item.map_size)
            f1[label].add_frame(
                map_to_image(ego, map_size=item.map_size, image_size=cam), item.frame.lanes
            )
    out = [
        "| rule | acc@0.3 / 0.4 / 0.5 | prec@0.3 / 0.4 / 0.5 | ego-pair F1 (TP / FP / FN) |",
        "|---|---|---|---|",
    ]
    for label, _ in RULES:
        m, f = metric[label], f1[label]
        acc = " / ".join(f"{m.accuracy(t):.3f}" for t in (0.3, 0.4, 0.5))
        prec = " / ".join(f"{m.precision(t):.3f}" for t in (0.3, 0.4, 0.5))
        out.append(f"| {label} | {acc} | {prec} | {f.f1:.3f} ({f.tp} / {f.fp} / {f.fn}) |")
    return out


def run_synth(names: Sequence[str], seeds: Sequence[int]) -> list[str]:
    config = TrackerConfig.preset("roneldv2")
    families: dict[str, list[dict[str, LaneMetric]]] = {}
    for name in names:
        for seed in seeds:
            sc = make_scenario(name, seed=seed)
            camera, size = ImageSize(sc.camera.width, sc.camera.height), ImageSize(*sc.map_size)
            tracker = Tracker(config=config)
            metric = {label: LaneMetric() for label, _ in RULES}
            for fr in sc.frames():
                res = tracker.update(fr.maps)
                truth = [t for t in fr.truth.ego_lanes if len(t) >= 2]
                for label, n in RULES:
                    ego = drawn_ego(res, config, n)
                    metric[label].add_frame(truth, ego, camera_size=camera, map_size=size)
            families.setdefault(scenario_family(name), []).append(metric)
    head = " | ".join(f"{label}: acc@0.3 / 0.5; prec@0.3 / 0.5" for label, _ in RULES)
    out = [f"| family | {head} |", "| --- |" + " --- |" * len(RULES)]
    for family, runs in families.items():
        cells = []
        for label, _ in RULES:
            m = LaneMetric.merged(r[label] for r in runs)
            cells.append(
                f"{m.accuracy(0.3):.3f} / {m.accuracy(0.5):.3f}; "
                f"{m.precision(0.3):.3f} / {m.precision(0.5):.3f}"
            )
        out.append(f"| {family} | " + " | ".join(cells) + " |")
    return out


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="measure_absent.py", description=__doc__.split("\n")[0])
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
        print("\n".join(run_sample(args.clip)))
        return 0
    known = scenario_names()
    unknown = [n for n in args.names if n not in known]
    if unknown:
        ap.error(f"unknown scenarios {unknown}; known: {', '.join(known)}")
    if args.seeds < 1:
        ap.error("--seeds must be at least 1")
    print("\n".join(run_synth(args.names or known, range(args.seeds))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
