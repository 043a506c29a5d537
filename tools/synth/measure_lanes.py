#!/usr/bin/env python3
"""Measurements behind two decisions of the lanes-in entry and the all-lanes output
(docs/ALGORITHM.md, "Lanes in" and "Every tracked lane out"), on a CULane clip.

    python tools/synth/measure_lanes.py sigma  CLIP_DIR LINES_DIR
    python tools/synth/measure_lanes.py report CLIP_DIR [LINES_DIR]
    python tools/synth/measure_lanes.py synth

``sigma``: lanes-in tracking of the ``.lines.txt`` lanes in LINES_DIR (the stand-in detector:
``pyroneld track CLIP_DIR --preset original --lines-out LINES_DIR``) with each candidate rule
for the sigma of a lane given without per-point sigmas, fed to the library as per-point
sigmas, and the library's own rule (sigmas=None). ``report``: which tracked lanes to report,
replayed in Python over the cache after each frame (coasting limit K frames, duplicate
distance D * W), from the maps, or from LINES_DIR's lanes when given. Both print the
active-lane accuracy / precision at IoU 0.5 of the ego pair and CULane F1 of all lanes.
``synth``: the sigma rules on a noisy point-lane detector over a synthetic drive with
known truth (four lanes weaving 150 px, per-point noise of 3, 10 and 25 px, lanes dropped,
false lanes, tops cut early): CULane F1 of all lanes and of the ego pair.
``scenarios``: the simulated lane-output detector (pyroneld.synth.lane_detector) on every
named scenario of pyroneld.synth (or those named), untracked and tracked through the
lanes-in entry by RONELDv2 and RONELD, with and without its slot hints; every frame is
tracked, every K-th scored (default 10: 2 frames/s of a 20 frames/s drive) against the
simulator's truth with CULane F1 of all lanes (the four slots' markings) and the papers'
active-lane accuracy / precision of the ego pair; pooled over seeds 0..N-1 per scenario
family (the drifts, the curve drifts, the lane changes, the missed-marking lane changes, and
each other scenario on its own).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pyroneld import Tracker
from pyroneld.clip import ClipFrame, ClipReader
from pyroneld.culane import ImageSize
from pyroneld.culane_f1 import CulaneF1
from pyroneld.detections import read_culane_lines
from pyroneld.image_lanes import map_to_image
from pyroneld.lanes_in import detector_lanes
from pyroneld.lanes_out import tracked_lanes
from pyroneld.methods import detector_ego
from pyroneld.metrics import LaneMetric
from pyroneld.stages import lane_distance
from pyroneld.synth import make_scenario, scenario_names
from pyroneld.synth.lane_detector import LANE_DETECTOR_LEVELS, SimulatedLaneDetector
from pyroneld.synth.truth import FrameTruth

Rule = Callable[[np.ndarray, int], float] | None


def _scatter(points: np.ndarray) -> float:
    """RMS distance along the normal of the points from their least-squares line."""
    y, x = points[:, 1], points[:, 0]
    a, b = np.polyfit(y, x, 1)
    d = x - (a * y + b)
    return float(np.sqrt(np.mean(d * d) / (1 + a * a)))


RULES: dict[str, Rule] = {
    "library (2 x scatter of the kept points, floor W/200)": None,
    "constant W/800": lambda p, w: w / 800,
    "constant W/400": lambda p, w: w / 400,
    "constant W/200": lambda p, w: w / 200,
    "constant W/100": lambda p, w: w / 100,
    "constant W/50": lambda p, w: w / 50,
    "scatter, floor W/800": lambda p, w: max(_scatter(p), w / 800),
    "scatter, floor W/400": lambda p, w: max(_scatter(p), w / 400),
    "scatter, floor W/100": lambda p, w: max(_scatter(p), w / 100),
    "scatter x 2, floor W/200": lambda p, w: max(2 * _scatter(p), w / 200),
}


def _row(label: str, metric: LaneMetric, f1: CulaneF1) -> str:
    acc, prec = metric.accuracy(0.5), metric.precision(0.5)
    return (
        f"| {label} | {acc:.3f} | {prec:.3f} | {f1.f1:.3f} | {f1.precision:.3f} | {f1.recall:.3f} |"
    )


def _frame_lanes(lines: Path, item: ClipFrame) -> tuple[list[np.ndarray], list[int | None] | None]:
    """A clip frame's detector lanes from ``lines``/NAME.lines.txt (none without the file),
    made acceptable to the tracker, and their slot hints (None when no lane has one)."""
    cam = item.frame.camera_size
    path = lines / (item.frame.name + ".lines.txt")
    det = read_culane_lines(path) if path.is_file() else None
    lanes, slots = (
        detector_lanes(det.lanes, det.slots, width=cam.width, height=cam.height)
        if det is not None
        else ([], [])
    )
    return lanes, slots if any(s is not None for s in slots) else None


def run_sigma(clip: Path, lines: Path) -> None:
    print("| sigma rule | acc@0.5 | prec@0.5 | F1 | F1 prec | F1 recall |")
    print("|---|---|---|---|---|---|")
    items = list(ClipReader(clip))
    for label, rule in RULES.items():
        tracker = Tracker()
        metric, f1 = LaneMetric(), CulaneF1()
        for item in items:
            cam = item.frame.camera_size
            lanes, hinted = _frame_lanes(lines, item)
            sigmas = None
            if rule is not None:
                sigmas = [np.full(len(p), min(rule(p, cam.width), 255.0)) for p in lanes]
            res = tracker.update_lanes(
                lanes, width=cam.width, height=cam.height, slots=hinted, sigmas=sigmas
            )
            ego = map_to_image(tracked_lanes(res), map_size=cam, image_size=item.map_size)
            metric.add_frame(item.frame.lanes, ego, camera_size=cam, map_size=item.map_size)
            f1.add_frame([lane.polyline() for lane in res.lanes], item.frame.lanes)
        print(_row(label, metric, f1))


def _report_lanes(
    tracker: Tracker,
    res,
    unseen: dict[int, int],
    coast: int,
    dup: float,
    width: int,
    height: int,
    confirm: int = 0,
    share: float = 0.0,
) -> list[np.ndarray]:
    """The all-lanes rule of roneld_lanes_out.c replayed on the cache (ego pair always)."""
    picks = [lane for lane in (res.left, res.right) if lane is not None]
    out = [lane.polyline() for lane in picks]
    if coast < 0:
        return out
    centre = width / 2
    lim_l = res.left.x_at(height - 1) if res.left is not None else centre
    lim_r = res.right.x_at(height - 1) if res.right is not None else centre
    ego_ids = {lane.track_id for lane in picks}
    tracks = [t for t in tracker.tracks if t.track_id not in ego_ids and t.n_points > 0]
    order = sorted(range(len(tracks)), key=lambda i: (-tracks[i].weight, i))
    chosen = list(picks)
    for i in order:
        t = tracks[i]
        if len(chosen) >= 6 or unseen[t.track_id] > coast or t.frames_tracked < confirm:
            continue
        if picks and t.weight < share * max(p.weight for p in picks):
            continue
        xb = t.x_at(height - 1)
        if lim_l <= xb <= lim_r:
            continue
        if any(lane_distance(t.a, t.b, c.a, c.b, height) < dup * width for c in chosen):
            continue
        chosen.append(t)
        ys = np.linspace(min(t.top_y, height - 1), height - 1, 20)
        out.append(np.c_[t.x_at(ys), ys])
    return out


def run_report(clip: Path, lines: Path | None) -> None:
    variants: list[tuple[str, int, float, int, float]] = [("ego pair only", -1, 0.0, 0, 0.0)]
    for coast in (0, 2, 5):
        for dup in (1 / 40, 1 / 20):
            variants.append((f"coast <= {coast}, dup < W/{round(1 / dup)}", coast, dup, 0, 0.0))
    for confirm in (2, 3, 5):
        variants.append((f"coast <= 0, dup < W/20, tracked >= {confirm}", 0, 1 / 20, confirm, 0.0))
    for share in (0.0, 0.02, 0.05, 0.1, 0.25):
        variants.append((f"coast <= 0, dup < W/20, weight >= {share} ego", 0, 1 / 20, 0, share))
    items = list(ClipReader(clip))
    print("| reported lanes | acc@0.5 | prec@0.5 | F1 | F1 prec | F1 recall |")
    print("|---|---|---|---|---|---|")
    for label, coast, dup, confirm, share in variants:
        tracker = Tracker()
        unseen: dict[int, int] = {}
        metric, f1 = LaneMetric(), CulaneF1()
        for item in items:
            cam = item.frame.camera_size
            if lines is None:
                res = tracker.update(item.maps)
                size = item.map_size
            else:
                lanes, hinted = _frame_lanes(lines, item)
                res = tracker.update_lanes(lanes, width=cam.width, height=cam.height, slots=hinted)
                size = cam
            for t in tracker.tracks:
                unseen[t.track_id] = 0 if t.seen else unseen.get(t.track_id, 0) + 1
            drawn = _report_lanes(
                tracker, res, unseen, coast, dup, size.width, size.height, confirm, share
            )
            ego = tracked_lanes(res)
            if lines is not None:
                ego = map_to_image(ego, map_size=cam, image_size=item.map_size)
                image = drawn
            else:
                image = map_to_image(drawn, map_size=size, image_size=cam)
            metric.add_frame(item.frame.lanes, ego, camera_size=cam, map_size=item.map_size)
            f1.add_frame(image, item.frame.lanes)
        print(_row(label, metric, f1))


SYN_W, SYN_H = 1640, 590
SYN_VP = (820.0, 250.0)  # vanishing point
SYN_ROWS = np.arange(260.0, 590.0, 10.0)
SYN_BOTTOMS = (150.0, 600.0, 1040.0, 1490.0)


def _syn_lane(x_bottom: float, rows: np.ndarray) -> np.ndarray:
    vx, vy = SYN_VP
    x = vx + (x_bottom - vx) * (rows - vy) / (SYN_H - 1 - vy)
    return np.c_[x, rows]


def _syn_frames(noise: float, frames: int, seed: int):
    """(truth lanes, detected lanes) per frame of the synthetic drive."""
    rng = np.random.default_rng(seed)
    for f in range(frames):
        shift = 150.0 * np.sin(2 * np.pi * f / 150.0)
        truth = [_syn_lane(xb + shift, SYN_ROWS) for xb in SYN_BOTTOMS]
        det = []
        for lane in truth:
            if rng.random() < 0.15:
                continue  # dropped
            pts = lane.copy()
            if rng.random() < 0.3:
                pts = pts[pts[:, 1] >= rng.uniform(300, 420)]  # top cut early
            pts[:, 0] += rng.normal(0, noise / 2) + rng.normal(0, noise, len(pts))
            det.append(pts)
        if rng.random() < 0.1:  # a false lane
            det.append(_syn_lane(rng.uniform(0, SYN_W), SYN_ROWS[SYN_ROWS >= 400]))
        yield truth, det


def run_synth() -> None:
    print("| sigma rule | noise px | F1 all lanes | F1 ego pair |")
    print("|---|---|---|---|")
    rules = {"untracked detector": "detector", **RULES}
    for noise in (3.0, 10.0, 25.0):
        for label, rule in rules.items():
            tracker = Tracker()
            f1_all, f1_ego = CulaneF1(), CulaneF1()
            for truth, det in _syn_frames(noise, 150, seed=7):
                lanes, slots = detector_lanes(det, None, width=SYN_W, height=SYN_H)
                if rule == "detector":
                    drawn = lanes
                    ego = [
                        min(
                            (p for p in lanes if p[-1, 0] < SYN_W / 2),
                            key=lambda p: -p[-1, 0],
                            default=None,
                        ),
                        min(
                            (p for p in lanes if p[-1, 0] > SYN_W / 2),
                            key=lambda p: p[-1, 0],
                            default=None,
                        ),
                    ]
                    ego = [p for p in ego if p is not None]
                else:
                    sigmas = None
                    if rule is not None:
                        sigmas = [np.full(len(p), min(rule(p, SYN_W), 255.0)) for p in lanes]
                    res = tracker.update_lanes(lanes, width=SYN_W, height=SYN_H, sigmas=sigmas)
                    drawn = [lane.polyline() for lane in res.lanes]
                    ego = [lane.polyline() for lane in (res.left, res.right) if lane is not None]
                f1_all.add_frame(drawn, truth)
                f1_ego.add_frame(ego, truth[1:3])
            print(f"| {label} | {noise:g} | {f1_all.f1:.3f} | {f1_ego.f1:.3f} |")


# --- the simulated lane-output detector on the named scenarios ------------------------------

#: What ``scenarios`` scores: the detector's lanes untracked (its ego pair: the lanes it puts
#: in the ego slots), and tracked by each preset with its slot hints and without them (ego
#: lanes then chosen by position, the lanes-in entry's rule without hints).
LANE_METHODS: tuple[tuple[str, str | None, bool], ...] = (
    ("detector", None, True),
    ("roneldv2", "roneldv2", True),
    ("roneldv2, no slots", "roneldv2", False),
    ("roneld", "roneld", True),
    ("roneld, no slots", "roneld", False),
)
LANE_METHOD_NAMES = tuple(m[0] for m in LANE_METHODS)
#: CULane F1 only: RONELDv2's (with slots) reporting rule replayed over its cache with far
#: lanes admitted from this share of the ego lane's weight, the library's before the full-truth
#: measurement (tools/synth/measure_report_share.py) set RONELD_REPORT_WEIGHT_SHARE to 0.02;
#: the replay at the library's share gives the library's own counts.
REPLAY_SHARE = 0.1
REPLAY = f"roneldv2, far lanes >= {REPLAY_SHARE:g} ego (replay)"
F1_METHOD_NAMES = (*LANE_METHOD_NAMES, REPLAY)
SHORT_NAMES = {
    "detector": "det",
    "roneldv2": "v2",
    "roneldv2, no slots": "v2 ns",
    "roneld": "rn",
    "roneld, no slots": "rn ns",
    REPLAY: f"v2 {REPLAY_SHARE:g}",
}
#: Active-lane IoU thresholds printed (spec section 4 reports 0.3, 0.4 and 0.5).
LANE_THRESHOLDS = (0.3, 0.5)
DEFAULT_SCORE_STEP = 10


def scenario_family(name: str) -> str:
    """The row a scenario is pooled into: drifts, curve drifts and the two kinds of lane
    change each form one family, every other scenario is its own."""
    if name.startswith("drift_"):
        return "drift"
    if name.startswith("curve_"):
        return "curve_drift"
    if name.startswith("lane_change_"):
        return "lane_change_missed" if name.endswith("_missed") else "lane_change"
    return name


@dataclass
class LaneRun:
    """One scenario, seed and detector level: each method's two scores."""

    name: str
    seed: int
    level: str
    f1: dict[str, CulaneF1] = field(default_factory=dict)
    active: dict[str, LaneMetric] = field(default_factory=dict)

    @property
    def family(self) -> str:
        return scenario_family(self.name)


def _slot_truth(truth: FrameTruth) -> list[np.ndarray]:
    """The true lanes of the four slots (what the simulated detector reports on)."""
    return [truth.lanes[m] for m in truth.map_markings if m is not None]


def run_lane_scenario(name: str, seed: int, level: str, step: int = DEFAULT_SCORE_STEP) -> LaneRun:
    """Track the simulated detector's lanes over every frame of scenario ``name`` (``seed``
    for the drive and the detector), scoring every ``step``-th frame from frame 0."""
    if step < 1:
        raise ValueError(f"step must be >= 1, got {step}")
    sc = make_scenario(name, seed=seed)
    detector = SimulatedLaneDetector(sc.camera, level, seed=seed)
    w, h = sc.camera.width, sc.camera.height
    camera, map_size = ImageSize(w, h), ImageSize(*sc.map_size)
    trackers = {label: Tracker(preset=preset) for label, preset, _ in LANE_METHODS if preset}
    run = LaneRun(name, seed, level)
    run.f1 = {label: CulaneF1() for label in F1_METHOD_NAMES}
    run.active = {label: LaneMetric() for label in LANE_METHOD_NAMES}
    unseen: dict[int, int] = {}
    for index in range(sc.n_frames):
        truth = sc.truth(index)
        det = detector.detect(truth)
        lanes, slots = detector_lanes(det.lanes, det.slots, width=w, height=h)
        scored = index % step == 0
        for label, _, hinted in LANE_METHODS:
            if label in trackers:
                tracker = trackers[label]
                res = tracker.update_lanes(
                    lanes, width=w, height=h, slots=slots if hinted else None
                )
                if label == "roneldv2":
                    for t in tracker.tracks:
                        unseen[t.track_id] = 0 if t.seen else unseen.get(t.track_id, 0) + 1
                if not scored:
                    continue
                if label == "roneldv2":
                    replay = _report_lanes(tracker, res, unseen, 0, 1 / 20, w, h, 0, REPLAY_SHARE)
                    run.f1[REPLAY].add_frame(replay, _slot_truth(truth))
                drawn = [lane.polyline() for lane in res.lanes]
                ego = tracked_lanes(res)
            elif scored:
                drawn = list(lanes)
                ego = detector_ego(lanes, slots, w, h)
            else:
                continue
            run.f1[label].add_frame(drawn, _slot_truth(truth))
            run.active[label].add_frame(
                [t for t in truth.ego_lanes if len(t) >= 2],
                map_to_image(ego, map_size=camera, image_size=map_size),
                camera_size=camera,
                map_size=map_size,
            )
    return run


def _run_job(job: tuple[str, int, str, int]) -> LaneRun:
    return run_lane_scenario(*job)


def run_lane_scenarios(
    names: Sequence[str],
    seeds: Sequence[int],
    levels: Sequence[str],
    step: int = DEFAULT_SCORE_STEP,
    jobs: int = 1,
) -> list[LaneRun]:
    """Every (scenario, seed, level), in that order (``jobs`` worker processes)."""
    work = [(n, s, lv, step) for lv in levels for n in names for s in seeds]
    if jobs <= 1:
        return [_run_job(j) for j in work]
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(_run_job, work))


def pooled_lanes(
    runs: Sequence[LaneRun], family: str, level: str, method: str
) -> tuple[CulaneF1, LaneMetric | None]:
    """Both scores of ``method`` over every run of ``family`` at ``level`` (all seeds; no
    active-lane score for the replay, whose ego pair is RONELDv2's)."""
    chosen = [r for r in runs if r.family == family and r.level == level]
    active = None
    if method in LANE_METHOD_NAMES:
        active = LaneMetric.merged(r.active[method] for r in chosen)
    return CulaneF1.merged(r.f1[method] for r in chosen), active


def lane_table(runs: Sequence[LaneRun]) -> list[str]:
    """The markdown table of ``scenarios``: per family and level, F1 and active-lane
    accuracy / precision of every method, pooled over the seeds."""
    families = list(dict.fromkeys(r.family for r in runs))
    levels = list(dict.fromkeys(r.level for r in runs))
    f1_head = " / ".join(SHORT_NAMES[m] for m in F1_METHOD_NAMES)
    act_head = " / ".join(SHORT_NAMES[m] for m in LANE_METHOD_NAMES)
    heads = [f"F1 {f1_head}"] + [
        f"{what}@{t:g} {act_head}" for t in LANE_THRESHOLDS for what in ("acc", "prec")
    ]
    out = [
        f"| family (scenarios, frames scored) | level | {' | '.join(heads)} |",
        "| --- | --- |" + " --- |" * len(heads),
    ]
    for family in families:
        for level in levels:
            chosen = [r for r in runs if r.family == family and r.level == level]
            if not chosen:
                continue
            f1s = [pooled_lanes(runs, family, level, m)[0] for m in F1_METHOD_NAMES]
            acts = [pooled_lanes(runs, family, level, m)[1] for m in LANE_METHOD_NAMES]
            cells = [" / ".join(f"{f1.f1:.3f}" for f1 in f1s)]
            for t in LANE_THRESHOLDS:
                for read in (LaneMetric.accuracy, LaneMetric.precision):
                    cells.append(" / ".join(f"{read(a, t):.3f}" for a in acts if a is not None))
            n_names = len({r.name for r in chosen})
            label = f"{family} ({n_names}, {f1s[0].num_frames})"
            out.append(f"| {label} | {level} | {' | '.join(cells)} |")
    return out


def run_scenarios(argv: Sequence[str]) -> int:
    ap = argparse.ArgumentParser(
        prog="measure_lanes.py scenarios",
        description="the simulated lane-output detector, untracked and tracked (lanes in), "
        "on the named scenarios",
    )
    ap.add_argument("names", nargs="*", help="scenarios (default: every named one)")
    ap.add_argument("--seeds", type=int, default=3, help="seeds 0..N-1 (default %(default)s)")
    ap.add_argument(
        "--levels",
        default="clean,noisy,degraded",
        help="detector levels, comma-separated (default %(default)s)",
    )
    ap.add_argument(
        "--step",
        type=int,
        default=DEFAULT_SCORE_STEP,
        help="score every K-th frame (all are tracked; default %(default)s)",
    )
    ap.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    args = ap.parse_args(argv)
    levels = [v.strip() for v in args.levels.split(",") if v.strip()]
    bad = [v for v in levels if v not in LANE_DETECTOR_LEVELS]
    if bad or not levels:
        ap.error(f"--levels: unknown {bad}; choose from {sorted(LANE_DETECTOR_LEVELS)}")
    known = scenario_names()
    unknown = [n for n in args.names if n not in known]
    if unknown:
        ap.error(f"unknown scenarios {unknown}; known: {', '.join(known)}")
    if args.seeds < 1 or args.step < 1 or args.jobs < 1:
        ap.error("--seeds, --step and --jobs must be at least 1")
    runs = run_lane_scenarios(args.names or known, range(args.seeds), levels, args.step, args.jobs)
    print("\n".join(lane_table(runs)))
    return 0


def main(argv: Sequence[str]) -> int:
    if argv[:1] == ["scenarios"]:
        return run_scenarios(argv[1:])
    if argv[:1] == ["synth"]:
        run_synth()
        return 0
    if len(argv) < 2 or argv[0] not in ("sigma", "report"):
        print(__doc__, file=sys.stderr)
        return 2
    if argv[0] == "sigma":
        run_sigma(Path(argv[1]), Path(argv[2]))
    else:
        run_report(Path(argv[1]), Path(argv[2]) if len(argv) > 2 else None)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
