#!/usr/bin/env python3
"""A top row tracked per track for the robust preset (docs/EVALUATION.md, "The robust preset:
what we tried"), replayed in Python over RONELDv2's output before anything is built into the
library.

    python tools/synth/measure_top.py sample [CLIP_DIR]
    python tools/synth/measure_top.py synth [SCENARIO ...] [--seeds N]

RONELDv2 draws both straight ego lanes up to the shared top (the higher of the two lanes' top
points, spec 2.12), so the lane whose marking ends lower is drawn too far. The library's
``use_own_top`` draws each up to its own top point instead, which fails where a degraded
network loses a lane's far end for a frame while the marking runs on (docs/EVALUATION.md).
The rules replayed here keep, per track (``Lane.track_id``), a top row that follows the
track's own top over the frames it is seen, and draw the lane up to the lower of that row and
the shared top (never past what RONELDv2 draws):

- ``own top``: the track's own top point this frame (what ``use_own_top`` draws; the replay
  checks it against the library's knob, tests/synth/test_top.py);
- ``EWMA a``: an exponentially weighted mean of the own top over the frames the track is seen,
  weight ``a`` for the newest;
- ``rise at once, recede k``: the row follows a top that rises (reaches further) at once and
  one that recedes by at most ``k`` map rows per seen frame.

Curve-drawn lanes (drawn between their own top and bottom points already) are not changed.
``sample``: the papers' active-lane accuracy and precision at IoU 0.3 / 0.4 / 0.5 of the ego
pair and its CULane F1 on a CULane clip; ``synth``: accuracy and precision at 0.3 / 0.5 on
every named scenario (or those named), seeds 0..N-1, pooled per family.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from pyroneld import Lane, Result, Tracker, TrackerConfig
from pyroneld.clip import ClipReader
from pyroneld.culane import ImageSize
from pyroneld.culane_f1 import CulaneF1
from pyroneld.image_lanes import map_to_image
from pyroneld.metrics import LaneMetric
from pyroneld.synth import make_scenario, scenario_names

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tools/, run as a script
from synth.measure_lanes import scenario_family  # noqa: E402

DEFAULT_CLIP = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "culane-sample"

#: One frame's update of a track's top row: (the row so far or None, the own top) -> row.
TopUpdate = Callable[[float | None, float], float]


def _ewma(weight: float) -> TopUpdate:
    return lambda row, own: own if row is None else weight * own + (1.0 - weight) * row


def _rise_at_once(recede_rows: float) -> TopUpdate:
    return lambda row, own: own if row is None else min(own, row + recede_rows)


#: Each rule: label and its update (None: RONELDv2's shared top).
RULES: tuple[tuple[str, TopUpdate | None], ...] = (
    ("RONELDv2 (shared top)", None),
    ("own top", lambda row, own: own),
    ("EWMA 0.5", _ewma(0.5)),
    ("EWMA 0.25", _ewma(0.25)),
    ("rise at once, recede 0.5", _rise_at_once(0.5)),
    ("rise at once, recede 1", _rise_at_once(1.0)),
    ("rise at once, recede 2", _rise_at_once(2.0)),
    ("rise at once, recede 8", _rise_at_once(8.0)),
)


def own_top(lane: Lane) -> float:
    """The row of the track's top point (its points run bottom to top by row)."""
    return float(np.min(lane.points[:, 1]))


def cut_at(lane: Lane, top: float) -> np.ndarray:
    """The lane's polyline (map pixels, bottom to top) drawn up to row ``top`` instead."""
    line = np.asarray(lane.polyline(), dtype=np.float64)
    if top <= lane.top_y:
        return line
    kept = line[line[:, 1] > top]
    end = np.array([[float(lane.x_at(top)), top]])
    return np.vstack([kept, end])


class TopReplay:
    """One rule over one clip: the tracks' top rows and the ego lanes drawn under it."""

    def __init__(self, update: TopUpdate | None) -> None:
        self.update = update
        self.rows: dict[int, float] = {}

    def drawn(self, res: Result) -> list[np.ndarray]:
        out = []
        for lane in (res.left, res.right):
            if lane is None:
                continue
            if self.update is None or lane.drawn_as_curve:
                out.append(np.asarray(lane.polyline(), dtype=np.float64))
                continue
            row = self.rows.get(lane.track_id)
            if lane.seen or row is None:
                row = self.update(row, own_top(lane))
                self.rows[lane.track_id] = row
            out.append(cut_at(lane, max(row, lane.top_y)))
        return out


def run_sample(clip: Path) -> list[str]:
    tracker = Tracker(config=TrackerConfig.preset("roneldv2"))
    replays = {label: TopReplay(update) for label, update in RULES}
    metric = {label: LaneMetric() for label, _ in RULES}
    f1 = {label: CulaneF1() for label, _ in RULES}
    for item in ClipReader(clip):
        res = tracker.update(item.maps)
        cam = item.frame.camera_size
        for label, _ in RULES:
            ego = replays[label].drawn(res)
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
    families: dict[str, list[dict[str, LaneMetric]]] = {}
    for name in names:
        for seed in seeds:
            sc = make_scenario(name, seed=seed)
            camera, size = ImageSize(sc.camera.width, sc.camera.height), ImageSize(*sc.map_size)
            tracker = Tracker(config=TrackerConfig.preset("roneldv2"))
            replays = {label: TopReplay(update) for label, update in RULES}
            metric = {label: LaneMetric() for label, _ in RULES}
            for fr in sc.frames():
                res = tracker.update(fr.maps)
                truth = [t for t in fr.truth.ego_lanes if len(t) >= 2]
                for label, _ in RULES:
                    ego = replays[label].drawn(res)
                    metric[label].add_frame(truth, ego, camera_size=camera, map_size=size)
            families.setdefault(scenario_family(name), []).append(metric)
    head = " | ".join(label for label, _ in RULES)
    out = [
        f"| family (acc@0.3 / 0.5; prec@0.3 / 0.5) | {head} |",
        "| --- |" + " --- |" * len(RULES),
    ]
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
    ap = argparse.ArgumentParser(prog="measure_top.py", description=__doc__.split("\n")[0])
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
