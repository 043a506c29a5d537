"""Trackers and the raw-network baseline on the synthetic scenarios: accuracy and lane changes.

For every frame of a scenario the maps go to a RONELDv2 tracker, a RONELD tracker and the
networks' own post-processing (``pyroneld.baseline``, the "original" of the papers); their ego
lanes are scored against the frame's ground-truth ego lanes with the papers' metric
(``pyroneld.metrics``, spec section 4). After a lane change, the number of frames until a
tracker's ego-left and ego-right lanes are the new lane's markings is counted.

When the network misses the crossed marking (``*_missed`` scenarios), the frames are also
counted from the marking's return to the maps.

``python tools/synth/evaluate.py [--seeds N] [--lane-change-speeds V,...] [--ablate KNOB=V,...]
[--per-seed] [NAME ...]`` prints the tables that docs/EVALUATION.md ("Synthetic scenarios")
quotes. ``--ablate`` adds RONELDv2 variants, spelled as for ``pyroneld eval``
(:func:`pyroneld.methods.parse_ablation`), e.g. ``--ablate weighting=linear``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from pyroneld import Tracker
from pyroneld.baseline import original_ego_lanes
from pyroneld.culane import ImageSize
from pyroneld.methods import MethodError, MethodSpec, parse_ablation
from pyroneld.metrics import REPORT_THRESHOLDS, LaneMetric, iou_matrix, truth_to_map
from pyroneld.synth.culane_writer import exist_flags
from pyroneld.synth.scenario import Scenario
from pyroneld.synth.scenarios import MISSED_LANE_CHANGE_AFTER_S, lane_change, make_scenario

PRESETS = ("roneldv2", "roneld", "robust")
METHODS = (*PRESETS, "original")
# Scenarios on which the trackers should beat the raw output (the requirement names
# "the noisy and degraded scenarios").
HARD_SCENARIOS = ("noisy", "night", "roadworks", "occlusion", "unfamiliar_road")
LANE_CHANGE_SCENARIOS = ("lane_change_left", "lane_change_right")
# Lane changes in which the network misses the crossed marking while it passes under the
# vehicle, so that it comes back as a new track (pyroneld.synth.crossing_miss).
MISSED_LANE_CHANGE_SCENARIOS = ("lane_change_left_missed", "lane_change_right_missed")
# A tracker has adopted the new ego lanes when its ego-left lane overlaps the new ego-left
# truth and its ego-right lane the new ego-right truth, each with IoU above the loosest
# reported threshold (spec section 4: 0.3), for ADOPT_HOLD_FRAMES frames in a row.
ADOPT_IOU = min(REPORT_THRESHOLDS)
ADOPT_HOLD_FRAMES = 5
# The window around a lane change in which frames without both correct ego lanes are counted
# (s before and after the first frame in the new lane): the crossed line passes under the
# camera before the swap, and a tracker can lose it then.
DISRUPTION_BEFORE_S = 1.0
DISRUPTION_AFTER_S = 3.0


@dataclass
class ScenarioResult:
    """Per-method metrics of one scenario run; ``side_iou[method]``: (frames, 2) IoU of the
    ego-left and ego-right predictions with the truth of the same side."""

    name: str
    seed: int
    fps: float
    metrics: dict[str, LaneMetric] = field(default_factory=dict)
    side_iou: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    lane_change_frame: int | None = None
    # First frame in which the network sees the crossed marking again (None: it was not missed).
    marking_back_frame: int | None = None

    def accuracy(self, method: str, threshold: float) -> float:
        return self.metrics[method].accuracy(threshold)

    def adoption_frames(self, method: str, since: int | None = None) -> int | None:
        """Frames from the lane change (or from frame ``since``) until ``method`` holds the new
        ego lanes (None: never, or no lane change)."""
        if self.lane_change_frame is None:
            return None
        ok = np.all(self.side_iou[method] > ADOPT_IOU, axis=1)
        f0 = self.lane_change_frame if since is None else since
        for f in range(f0, ok.size - ADOPT_HOLD_FRAMES + 1):
            if np.all(ok[f : f + ADOPT_HOLD_FRAMES]):
                return f - f0
        return None

    def adoption_frames_after_return(self, method: str) -> int | None:
        """Frames from the crossed marking's return to the maps until ``method`` holds the new
        ego lanes (None: never, or the marking was not missed)."""
        if self.marking_back_frame is None:
            return None
        return self.adoption_frames(method, since=self.marking_back_frame)

    def disruption_frames(self, method: str) -> int | None:
        """Frames within DISRUPTION_BEFORE_S before to DISRUPTION_AFTER_S after the lane change
        in which ``method``'s ego-left or ego-right lane misses the truth of its side."""
        if self.lane_change_frame is None:
            return None
        ok = np.all(self.side_iou[method] > ADOPT_IOU, axis=1)
        lo = max(self.lane_change_frame - round(DISRUPTION_BEFORE_S * self.fps), 0)
        hi = min(self.lane_change_frame + round(DISRUPTION_AFTER_S * self.fps), ok.size)
        return int(np.count_nonzero(~ok[lo:hi]))


def _side_iou(
    truth: tuple[NDArray[np.float64], NDArray[np.float64]],
    pred: tuple[NDArray[np.float64] | None, NDArray[np.float64] | None],
    camera: ImageSize,
    size: ImageSize,
) -> tuple[float, float]:
    out = []
    for t, p in zip(truth, pred, strict=True):
        if p is None or len(t) < 2:
            out.append(0.0)
            continue
        tm = truth_to_map([t], camera_size=camera, map_size=size)
        out.append(float(iou_matrix(tm, [p], size)[0, 0]))
    return out[0], out[1]


def run(
    scenario: Scenario,
    methods: Sequence[str] = METHODS,
    variants: Sequence[MethodSpec] = (),
) -> ScenarioResult:
    """Feed every frame of ``scenario`` to each method and to each tracker variant (scored
    under the variant's label) and score it."""
    unknown = sorted(set(methods) - set(METHODS))
    if unknown:
        raise ValueError(f"unknown methods {unknown}; known: {list(METHODS)}")
    camera = ImageSize(scenario.camera.width, scenario.camera.height)
    size = ImageSize(*scenario.map_size)
    trackers = {m: Tracker(preset=m) for m in methods if m in PRESETS}
    for v in variants:
        if v.preset is None or v.label in trackers:
            raise ValueError(f"variant {v.label!r}: not a tracker, or a duplicate label")
        trackers[v.label] = Tracker(preset=v.preset, **dict(v.knobs))
    methods = [*methods, *(v.label for v in variants)]
    res = ScenarioResult(scenario.name, scenario.seed, scenario.fps)
    res.metrics = {m: LaneMetric() for m in methods}
    sides: dict[str, list[tuple[float, float]]] = {m: [] for m in methods}
    if scenario.lane_changes:
        change = scenario.lane_changes[0]
        res.lane_change_frame = change.frame
        crossed = min(change.from_lane, change.to_lane) + 1
        back = [
            m.first_frame_after(scenario.fps)
            for m in scenario.marking_misses
            if m.marking == crossed and m.t_start <= change.t < m.t_end
        ]
        res.marking_back_frame = back[0] if back else None
    for fr in scenario.frames():
        truth = fr.truth.ego_lanes
        truth_list = [t for t in truth if len(t) >= 2]
        for m in methods:
            if m in trackers:
                out = trackers[m].update(fr.maps)
                left = None if out.left is None else np.asarray(out.left.polyline(), np.float64)
                right = None if out.right is None else np.asarray(out.right.polyline(), np.float64)
            else:
                flags = [bool(f) for f in exist_flags(fr.maps)]
                left, right = original_ego_lanes(fr.maps, flags, camera)
            pred = [p for p in (left, right) if p is not None]
            res.metrics[m].add_frame(truth_list, pred, camera_size=camera, map_size=size)
            sides[m].append(_side_iou(truth, (left, right), camera, size))
    res.side_iou = {m: np.array(v, dtype=np.float64).reshape(-1, 2) for m, v in sides.items()}
    return res


def evaluate(
    names: Sequence[str], seeds: Sequence[int], variants: Sequence[MethodSpec] = ()
) -> list[ScenarioResult]:
    """Run every named scenario for every seed (the three methods and any ``variants``)."""
    return [run(make_scenario(n, seed=s), variants=variants) for n in names for s in seeds]


def pooled(results: Sequence[ScenarioResult], name: str, method: str) -> LaneMetric:
    """One metric over all seeds of scenario ``name``."""
    return LaneMetric.merged(r.metrics[method] for r in results if r.name == name)


def lateral_speed_sweep(
    speeds: Sequence[float], seeds: Sequence[int], after_s: float = MISSED_LANE_CHANGE_AFTER_S
) -> list[tuple[float, ScenarioResult]]:
    """Both presets on lane changes with the crossed marking missed, at each lateral speed
    (m/s), to the left and to the right, for every seed."""
    return [
        (
            v,
            run(
                lane_change(
                    side, seed=seed, missed_crossing=True, lateral_speed=v, after_s=after_s
                ),
                PRESETS,
            ),
        )
        for v in speeds
        for side in ("left", "right")
        for seed in seeds
    ]


def _print_sweep(sweep: Sequence[tuple[float, ScenarioResult]]) -> None:
    print(
        "\nlane changes with the crossed marking missed, by lateral speed: frames from the "
        "marking's return until the new ego lanes are held (None: not within the drive)"
    )
    for v in sorted({v for v, _ in sweep}):
        runs = [r for w, r in sweep if w == v]
        cells = [
            f"{m}=" + ",".join(str(r.adoption_frames_after_return(m)) for r in runs)
            for m in PRESETS
        ]
        print(f"  {v:g} m/s ({', '.join(f'{r.name} {r.seed}' for r in runs)}): {'; '.join(cells)}")


def _print_rows(
    results: Sequence[ScenarioResult], names: Sequence[str], methods: Sequence[str], per_seed: bool
) -> None:
    """One row per scenario and method (pooled over the seeds, then each seed if asked):
    accuracy and precision at each reported threshold."""
    thresholds = "".join(f"acc@{t:g}".rjust(9) for t in REPORT_THRESHOLDS)
    thresholds += "".join(f"prec@{t:g}".rjust(10) for t in REPORT_THRESHOLDS)
    print(f"\n{'scenario':26s} {'method':34s} {'seed':>6s}{thresholds}")
    for n in names:
        for m in methods:
            runs = [("all", pooled(results, n, m))]
            if per_seed:
                runs += [(str(r.seed), r.metrics[m]) for r in results if r.name == n]
            for seed, met in runs:
                cells = "".join(f"{met.accuracy(t):9.3f}" for t in REPORT_THRESHOLDS)
                cells += "".join(f"{met.precision(t):10.3f}" for t in REPORT_THRESHOLDS)
                print(f"{n:26s} {m:34s} {seed:>6s}{cells}")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "names",
        nargs="*",
        help="scenarios (default: the hard ones, lane keeping and the four lane changes)",
    )
    ap.add_argument("--seeds", type=int, default=3, help="seeds 0..N-1 per scenario")
    ap.add_argument(
        "--lane-change-speeds",
        default="",
        help="also sweep lane changes with the crossed marking missed over these lateral "
        "speeds (m/s, comma-separated, e.g. 0.5,0.7,0.9)",
    )
    ap.add_argument(
        "--ablate",
        action="append",
        default=[],
        metavar="KNOB=V1,V2",
        help="also run RONELDv2 with KNOB set to each value (repeatable; e.g. use_variance=off, "
        "weighting=linear, alpha=0.25,1)",
    )
    ap.add_argument("--per-seed", action="store_true", help="also print the accuracy of every seed")
    return ap


def _print_table(results: Sequence[ScenarioResult], names: Sequence[str]) -> None:
    """Each scenario's pooled accuracy per method and IoU threshold."""
    head = " ".join(f"{m}@{t:g}".rjust(14) for m in METHODS for t in REPORT_THRESHOLDS)
    print(f"{'scenario':26s} {head}")
    for n in names:
        cells = []
        for m in METHODS:
            met = pooled(results, n, m)
            cells += [f"{met.accuracy(t):14.3f}" for t in REPORT_THRESHOLDS]
        print(f"{n:26s} {' '.join(cells)}")


def _print_lane_changes(results: Sequence[ScenarioResult]) -> None:
    """Per lane-change run: how soon each method holds the new ego lanes, and for how many
    frames around the swap it does not have both."""
    changes = [r for r in results if r.lane_change_frame is not None]
    if not changes:
        return
    print(
        "\nlane changes: frames from the swap until the new ego lanes are held, and frames "
        f"within {DISRUPTION_BEFORE_S:g} s before / {DISRUPTION_AFTER_S:g} s after it "
        "without both correct ego lanes"
    )
    for r in changes:
        adopt = " ".join(f"{m}={r.adoption_frames(m)}" for m in METHODS)
        miss = " ".join(f"{m}={r.disruption_frames(m)}" for m in METHODS)
        print(f"  {r.name} seed {r.seed}: adopted after {adopt}; frames without both: {miss}")
        if r.marking_back_frame is not None:
            back = " ".join(f"{m}={r.adoption_frames_after_return(m)}" for m in METHODS)
            print(
                f"    crossed marking back at frame {r.marking_back_frame} "
                f"({r.marking_back_frame - (r.lane_change_frame or 0)} after the swap): "
                f"adopted {back} frames after it"
            )


def main(argv: Sequence[str] | None = None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    try:
        variants = [v for text in args.ablate for v in parse_ablation(text)]
    except MethodError as error:
        ap.error(str(error))
    try:
        speeds = [float(v) for v in args.lane_change_speeds.split(",") if v.strip()]
    except ValueError:
        ap.error(
            "--lane-change-speeds: not a comma-separated list of numbers: "
            f"{args.lane_change_speeds!r}"
        )
    names = args.names or [
        *HARD_SCENARIOS,
        "lane_keeping",
        *LANE_CHANGE_SCENARIOS,
        *MISSED_LANE_CHANGE_SCENARIOS,
    ]
    seeds = list(range(args.seeds))
    results = evaluate(names, seeds, variants)
    _print_table(results, names)
    if variants or args.per_seed:
        _print_rows(results, names, [*METHODS, *(v.label for v in variants)], args.per_seed)
    _print_lane_changes(results)
    if speeds:
        _print_sweep(lateral_speed_sweep(speeds, seeds))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
