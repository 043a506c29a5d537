"""The reference (roneld_ref) and pyroneld.Tracker side by side: how far apart they are.

Both see the same 8-bit maps frame by frame. Structural facts must be equal (which tracks
exist, their ids, point counts, curve flags, the ego lanes chosen, the curve mode); the
continuous ones are reported as the largest difference over the clip:

- ``line_px``: |x_lib - x_ref| at the top (row 0) and bottom (row H - 1) rows, px;
- ``point_px``: lane point coordinates, px (the library's cache holds them in 1/16 px);
- ``sigma_px``: lane sigma, px;
- ``conf``: lane confidence, in [0, 1];
- ``weight_rel``: relative weight difference;
- ``top_px``: the drawn top row of the ego lanes.

Only the public API of pyroneld is used: Tracker, TrackerConfig and the Result / Lane fields.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
import roneld_ref

import pyroneld

#: One frame of a lane-output detector: its lanes ((N, 2) x, y, rows increasing), slots,
#: and per lane None or (N,) point confidences and point sigmas.
LaneFrame = tuple[
    list[npt.NDArray[np.float64]],
    list[int | None],
    list[npt.NDArray[np.float64] | None],
    list[npt.NDArray[np.float64] | None],
]

FIELDS = ("line_px", "point_px", "sigma_px", "conf", "weight_rel", "top_px")


@dataclass
class Agreement:
    frames: int = 0
    lanes: int = 0  # track comparisons: every track in the cache, every frame
    reported: int = 0  # lanes of Result.lanes compared
    # lanes in: the smallest outlier-cut gap (px) and curve-test r^2 gap met (see run_lanes)
    cut_margin: float = math.inf
    curve_margin: float = math.inf
    worst: dict[str, float] = field(default_factory=lambda: dict.fromkeys(FIELDS, 0.0))
    mismatches: list[str] = field(default_factory=list)

    def note(self, name: str, value: float) -> None:
        if value > self.worst[name]:
            self.worst[name] = float(value)


def _lane_diff(
    out: Agreement, where: str, lib: pyroneld.Lane, ref: roneld_ref.Lane, h: int, *, track=True
) -> None:
    out.lanes += 1 if track else 0
    for name, lv, rv in (
        ("n_points", lib.n_points, ref.n_points),
        ("is_curve", lib.is_curve, ref.is_curve),
        ("track_id", lib.track_id, ref.track_id),
        ("map_index", lib.map_index, ref.map_index),
        ("seen", lib.seen, ref.seen),
    ):
        if lv != rv:
            out.mismatches.append(f"{where}: {name} lib={lv} ref={rv}")
            return
    for y in (0.0, h - 1.0):
        out.note("line_px", abs((lib.a * y + lib.b) - ref.x_at(y)))
    out.note("point_px", float(np.max(np.abs(np.asarray(lib.points, np.float64) - ref.points))))
    out.note("sigma_px", abs(lib.sigma - ref.sigma))
    out.note("conf", abs(lib.confidence - ref.confidence))
    out.note("weight_rel", abs(lib.weight - ref.weight) / max(abs(ref.weight), 1e-12))


def run(
    frames: Iterable[npt.NDArray[np.uint8]],
    config: pyroneld.TrackerConfig,
    *,
    max_mismatches: int = 5,
) -> Agreement:
    """Feed every frame to both trackers; stop after ``max_mismatches`` structural mismatches."""
    lib = pyroneld.Tracker(config=config)
    ref = roneld_ref.Reference(config)
    out = Agreement()
    for f, maps in enumerate(frames):
        h = maps.shape[1]
        res = lib.update(maps)
        exp = ref.update(maps)
        out.frames += 1
        if res.curve_mode != exp.curve_mode:
            out.mismatches.append(
                f"frame {f}: curve_mode lib={res.curve_mode} ref={exp.curve_mode}"
            )
        tracks = lib.tracks
        if len(tracks) != len(exp.tracks):
            out.mismatches.append(
                f"frame {f}: {len(tracks)} tracks in the library, {len(exp.tracks)} in the ref"
                f" (ids {[t.track_id for t in tracks]} vs {[t.track_id for t in exp.tracks]})"
            )
        else:
            for q, (lt, rt) in enumerate(zip(tracks, exp.tracks, strict=True)):
                _lane_diff(out, f"frame {f} track {q}", lt, rt, h)
        for side, lv, rv, drawn, top in (
            ("left", res.left, exp.left, exp.drawn_as_curve[0], exp.top_y[0]),
            ("right", res.right, exp.right, exp.drawn_as_curve[1], exp.top_y[1]),
        ):
            if (lv is None) != (rv is None):
                out.mismatches.append(
                    f"frame {f}: {side} lib={lv is not None} ref={rv is not None}"
                )
                continue
            if lv is None:
                continue
            if lv.track_id != rv.track_id or lv.drawn_as_curve != drawn:
                out.mismatches.append(
                    f"frame {f}: {side} track {lv.track_id} curve={lv.drawn_as_curve}, "
                    f"ref track {rv.track_id} curve={drawn}"
                )
                continue
            if not drawn:
                out.note("top_px", abs(lv.top_y - top))
        _all_lanes_diff(out, f"frame {f}", res, exp, h)
        if len(out.mismatches) >= max_mismatches:
            break
    return out


def _all_lanes_diff(
    out: Agreement, where: str, res: pyroneld.Result, exp: roneld_ref.Output, h: int
) -> None:
    """Every reported lane (Result.lanes, ALGORITHM.md 6): the same tracks, left to right,
    the same slots, drawn the same way; their values as for the tracks."""
    lib_lanes, ref_lanes = res.lanes, exp.lanes
    got = [(lane.track_id, lane.slot) for lane in lib_lanes]
    want = [(r.lane.track_id, r.slot) for r in ref_lanes]
    if got != want:
        out.mismatches.append(f"{where}: lanes (id, slot) lib={got} ref={want}")
        return
    out.reported += len(got)
    ego = {res.left.track_id if res.left else None, res.right.track_id if res.right else None}
    for lv, rv in zip(lib_lanes, ref_lanes, strict=True):
        if lv.drawn_as_curve != rv.drawn_as_curve:
            out.mismatches.append(
                f"{where}: lane {lv.track_id} curve lib={lv.drawn_as_curve} ref={rv.drawn_as_curve}"
            )
            continue
        if lv.track_id in ego:
            side = res.left if res.left and res.left.track_id == lv.track_id else res.right
            same = (lv.a, lv.b, lv.top_y, lv.weight, lv.n_points) == (
                side.a,
                side.b,
                side.top_y,
                side.weight,
                side.n_points,
            )
            if not same:
                out.mismatches.append(f"{where}: ego lane {lv.track_id} differs from lanes[]")
        _lane_diff(out, f"{where} lane {lv.track_id}", lv, rv.lane, h, track=False)
        if rv.top_y is not None:
            out.note("top_px", abs(lv.top_y - rv.top_y))


HINTS = {
    "none": lambda slots: None,
    "all": list,
    "ego": lambda slots: [s if s in (1, 2) else None for s in slots],
}


def run_lanes(
    frames: Iterable[LaneFrame],
    config: pyroneld.TrackerConfig,
    *,
    width: int,
    height: int,
    hints: str,
    max_mismatches: int = 5,
) -> Agreement:
    """:func:`run` for the lanes-in entry: each frame a list of (lanes, slots), the lanes
    (N, 2) x, y rows increasing. ``hints``: "none" (no slots passed), "all" (every lane's
    slot) or "ego" (only the ego slots 1 and 2, the far lanes' slots unknown)."""
    lib = pyroneld.Tracker(config=config)
    ref = roneld_ref.Reference(config)
    out = Agreement()

    def f32(values):
        return None if values is None else np.asarray(values, np.float32).astype(np.float64)

    for f, (lanes, slots, confs, sigmas) in enumerate(frames):
        # the library reads float32 values: give the reference the same ones
        lanes32 = [f32(p) for p in lanes]
        confs32 = [f32(c) for c in confs]
        sigmas32 = [f32(s) for s in sigmas]
        hint = HINTS[hints](slots)
        res = lib.update_lanes(
            lanes32, width=width, height=height, slots=hint, confidences=confs32, sigmas=sigmas32
        )
        exp = ref.update_lanes(lanes32, width, height, hint, confs32, sigmas32)
        out.frames += 1
        for d in exp.detections:
            out.cut_margin = min(out.cut_margin, d.cut_margin)
            out.curve_margin = min(out.curve_margin, d.curve_margin)
        if res.curve_mode != exp.curve_mode:
            out.mismatches.append(
                f"frame {f}: curve_mode lib={res.curve_mode} ref={exp.curve_mode}"
            )
        tracks = lib.tracks
        if len(tracks) != len(exp.tracks):
            out.mismatches.append(
                f"frame {f}: {len(tracks)} tracks in the library, {len(exp.tracks)} in the ref"
                f" (ids {[t.track_id for t in tracks]} vs {[t.track_id for t in exp.tracks]})"
            )
        else:
            for q, (lt, rt) in enumerate(zip(tracks, exp.tracks, strict=True)):
                _lane_diff(out, f"frame {f} track {q}", lt, rt, height)
        for side, lv, rv in (("left", res.left, exp.left), ("right", res.right, exp.right)):
            if (lv is None) != (rv is None) or (lv is not None and lv.track_id != rv.track_id):
                out.mismatches.append(
                    f"frame {f}: {side} lib={lv and lv.track_id} ref={rv and rv.track_id}"
                )
        _all_lanes_diff(out, f"frame {f}", res, exp, height)
        if len(out.mismatches) >= max_mismatches:
            break
    return out


# ----------------------------------------------------------------------------- the grid
# Synthetic drives: (scenario, frames taken, evenly spread over the drive).
DRIVES = {
    "straight": ("lane_keeping", 30),
    "curve": ("curve_r600_drift_left", 30),
    "change": ("lane_change_left", 30),
    "noisy": ("noisy", 30),
}
SAMPLE_SHORT = 30  # frames of the CULane sample used by the single-knob configs


@dataclass(frozen=True)
class Case:
    name: str
    preset: str
    knobs: tuple[tuple[str, object], ...]
    data: tuple[str, ...]  # "sample", "sample30" or a DRIVES key

    def config(self) -> pyroneld.TrackerConfig:
        return pyroneld.TrackerConfig.preset(self.preset).replace(**dict(self.knobs))


def _case(name: str, preset: str, data: str, **knobs: object) -> Case:
    return Case(name, preset, tuple(sorted(knobs.items())), tuple(data.split()))


ALL_DATA = "sample straight curve change noisy"
GRID: tuple[Case, ...] = (
    _case("v2", "roneldv2", ALL_DATA),
    _case("roneld", "roneld", ALL_DATA),
    _case("v2 alpha=0.25", "roneldv2", "sample30 curve change", alpha=0.25),
    _case("v2 alpha=0.75", "roneldv2", "sample30 curve change", alpha=0.75),
    _case("v2 alpha=1", "roneldv2", "sample30 curve change", alpha=1.0),
    _case("v2 k=0", "roneldv2", "sample30 change noisy", match_sigma=0.0),
    _case("v2 k=1", "roneldv2", "sample30 change noisy", match_sigma=1.0),
    _case("v2 k=3", "roneldv2", "sample30 change noisy", match_sigma=3.0),
    _case("v2 merge off", "roneldv2", "sample30 curve change", use_merge=False),
    _case("v2 variance off", "roneldv2", "sample30 curve noisy", use_variance=False),
    _case("v2 subpixel off", "roneldv2", "sample30 straight curve", use_subpixel=False),
    _case("v2 capacity 2", "roneldv2", "sample30 noisy", cache_capacity=2),
    _case("v2 capacity 4", "roneldv2", "sample30 noisy", cache_capacity=4),
    _case("roneld capacity 3", "roneld", "sample30 noisy", cache_capacity=3),
    _case(
        "roneld + k-sigma, merge", "roneld", "sample30 change", use_sigma_match=True, use_merge=True
    ),
    _case(
        "v2 lane_ratio=0.4 center=0.45",
        "roneldv2",
        "sample30 curve",
        lane_ratio=0.4,
        center_ratio=0.45,
    ),
    _case("v2 psi=1, floor=1e-3", "roneldv2", "sample30 noisy", ego_psi=1.0, weight_floor=1e-3),
    _case("v2 limit=W/64", "roneldv2", "sample30 noisy", search_limit_ratio=1.0 / 64.0),
    # the robust preset and each of its fixes alone (ALGORITHM.md 7)
    _case("robust", "robust", ALL_DATA),
    _case("v2 own top", "roneldv2", "sample30 curve change", use_own_top=True),
    _case("v2 bias correction", "roneldv2", "sample30 change noisy", use_bias_correction=True),
    _case(
        "v2 bias correction alpha=0.25",
        "roneldv2",
        "sample30 noisy",
        use_bias_correction=True,
        alpha=0.25,
    ),
    _case("v2 coast 1", "roneldv2", "sample30 noisy", coast_limit=1),
    _case("v2 merge gate 1", "roneldv2", ALL_DATA, merge_gate=1.0),
    _case("v2 merge gate 0.25", "roneldv2", "sample30 change noisy", merge_gate=0.25),
    _case("v2 coast 3", "roneldv2", "sample30 change noisy", coast_limit=3),
    _case("v2 absent 4", "roneldv2", "sample30 noisy", absent_points=4),
    _case("roneld absent 1", "roneld", "sample", absent_points=1),
    _case(
        "roneld + bias correction, coast 2",
        "roneld",
        "sample30 noisy",
        use_bias_correction=True,
        coast_limit=2,
    ),
)


def load_data(name: str, sample: list[npt.NDArray[np.uint8]] | None):
    """The frames of one data set; None when it needs the CULane sample and that is absent."""
    if name == "sample":
        return sample
    if name == "sample30":
        return None if sample is None else sample[:SAMPLE_SHORT]
    from pyroneld.synth import make_scenario

    scenario, n = DRIVES[name]
    sc = make_scenario(scenario, seed=0)
    step = max(1, sc.n_frames // n)
    return [sc.maps(i) for i in range(0, step * n, step)]


# ----------------------------------------------------------------------------- lanes in
# Lane-output data: the CULane sample's raw output as the stand-in detector (every flagged
# map's prob2lines lane in camera pixels, docs/EVALUATION.md), and the simulated lane
# detector on synthetic drives: (scenario, detector level, seed, frames from the start).
LANE_DRIVES = {
    "det straight clean": ("lane_keeping", "clean", 1, 60, 20.0),
    "det straight noisy": ("lane_keeping", "noisy", 2, 60, 20.0),
    "det curve clean": ("curve_r600_drift_left", "clean", 3, 60, 20.0),
    "det change noisy": ("lane_change_left", "noisy", 5, 60, 20.0),
    "det curve degraded": ("curve_r600_drift_left", "degraded", 5, 60, 20.0),
    # a point every 4 rows: up to ~70 points a lane, so the 20 kept are a subsample
    "det dense noisy": ("lane_change_left", "noisy", 6, 40, 4.0),
}
# "+cs": the same lanes with per-point confidences in [0.3, 1] and sigmas in [1, 30] px,
# drawn from a generator seeded with the frame index (the detector does not give them).
WITH_POINT_VALUES = "+cs"


@dataclass(frozen=True)
class LaneCase:
    name: str
    preset: str
    knobs: tuple[tuple[str, object], ...]
    data: tuple[str, ...]  # "sample lanes" or a LANE_DRIVES key
    hints: str  # a HINTS key

    def config(self) -> pyroneld.TrackerConfig:
        return pyroneld.TrackerConfig.preset(self.preset).replace(**dict(self.knobs))


def _lane_case(name: str, preset: str, data: list[str], hints: str, **knobs: object) -> LaneCase:
    return LaneCase(name, preset, tuple(sorted(knobs.items())), tuple(data), hints)


_DET = list(LANE_DRIVES)
LANE_GRID: tuple[LaneCase, ...] = (
    _lane_case("lanes v2", "roneldv2", ["sample lanes", *_DET], hints="none"),
    _lane_case("lanes v2 + slots", "roneldv2", ["sample lanes", *_DET], hints="all"),
    _lane_case(
        "lanes v2 + ego slots only",
        "roneldv2",
        ["sample lanes", "det straight noisy", "det change noisy"],
        hints="ego",
    ),
    _lane_case("lanes roneld", "roneld", ["sample lanes", "det change noisy"], hints="none"),
    _lane_case("lanes roneld + slots", "roneld", ["sample lanes", "det curve clean"], hints="all"),
    _lane_case(
        "lanes v2 + conf, sigma",
        "roneldv2",
        ["sample lanes+cs", "det change noisy+cs", "det dense noisy+cs"],
        hints="none",
    ),
    _lane_case(
        "lanes v2 variance off + conf, sigma",
        "roneldv2",
        ["det change noisy+cs"],
        hints="all",
        use_variance=False,
    ),
    _lane_case(
        "lanes v2 alpha=0.25 k=1",
        "roneldv2",
        ["det change noisy"],
        hints="all",
        alpha=0.25,
        match_sigma=1.0,
    ),
    _lane_case(
        "lanes v2 lane_ratio=0.4 center=0.45",
        "roneldv2",
        ["sample lanes", "det curve degraded"],
        hints="none",
        lane_ratio=0.4,
        center_ratio=0.45,
    ),
    _lane_case("lanes robust", "robust", ["sample lanes", "det change noisy"], hints="none"),
    _lane_case(
        "lanes v2 absent 8 + ego slots",
        "roneldv2",
        ["sample lanes", "det curve degraded"],
        hints="ego",
        absent_points=8,
    ),
)


def _with_point_values(frames: list[LaneFrame]) -> list[LaneFrame]:
    out: list[LaneFrame] = []
    for f, (lanes, slots, _, _) in enumerate(frames):
        rng = np.random.default_rng([0x5EED, f])
        confs = [rng.uniform(0.3, 1.0, len(p)) for p in lanes]
        sigmas = [rng.uniform(1.0, 30.0, len(p)) for p in lanes]
        out.append((lanes, slots, confs, sigmas))
    return out


def load_lane_data(name: str, sample_dir) -> tuple[list[LaneFrame], int, int] | None:
    """(frames, width, height) of one lane data set; None without the CULane sample."""
    from pyroneld.lanes_in import detector_lanes

    if name.endswith(WITH_POINT_VALUES):
        base = load_lane_data(name[: -len(WITH_POINT_VALUES)], sample_dir)
        return None if base is None else (_with_point_values(base[0]), base[1], base[2])
    frames: list[LaneFrame] = []
    if name == "sample lanes":
        if sample_dir is None:
            return None
        from pyroneld import culane
        from pyroneld.image_lanes import raw_output_lanes_by_map

        width = height = 0
        for fr in culane.read_clip(sample_dir):
            width, height = fr.camera_size.width, fr.camera_size.height
            found = raw_output_lanes_by_map(culane.load_maps(fr), fr.exist, fr.camera_size)
            lanes, slots = detector_lanes(
                [lane for _, lane in found], [k for k, _ in found], width=width, height=height
            )
            frames.append((lanes, slots, [None] * len(lanes), [None] * len(lanes)))
        return frames, width, height
    from pyroneld.synth import make_scenario
    from pyroneld.synth.lane_detector import SimulatedLaneDetector

    scenario, level, seed, n, row_step = LANE_DRIVES[name]
    sc = make_scenario(scenario, seed=seed)
    det = SimulatedLaneDetector(sc.camera, level, seed=seed, row_step_px=row_step)
    width, height = det.image_size
    for i in range(min(n, sc.n_frames)):
        d = det.detect(sc.truth(i))
        lanes, slots = detector_lanes(d.lanes, d.slots, width=width, height=height)
        frames.append((lanes, slots, [None] * len(lanes), [None] * len(lanes)))
    return frames, width, height


def _row(name: str, data: str, out: Agreement, worst: dict[str, float]) -> None:
    for k in FIELDS:
        worst[k] = max(worst[k], out.worst[k])
    cells = " | ".join(f"{out.worst[k]:.1e}" for k in FIELDS)
    print(
        f"| {name} | {data} | {out.frames} | {out.lanes} | {out.reported} | {cells} | "
        f"{len(out.mismatches)} |",
        flush=True,
    )
    for m in out.mismatches:
        print("    ", m)


def _header() -> None:
    print("| config | data | frames | lanes | reported | " + " | ".join(FIELDS) + " | mismatches |")
    print("|---" * (len(FIELDS) + 6) + "|")


def main(argv: list[str] | None = None) -> int:
    """Print the agreement tables of the grids (docs/TESTING.md): ``maps``, ``lanes`` or both."""
    import sys
    import time

    from pyroneld import culane

    which = (argv if argv is not None else sys.argv[1:]) or ["maps", "lanes"]
    found = culane.default_sample_dir()
    if "maps" in which:
        sample = None if found is None else [culane.load_maps(f) for f in culane.read_clip(found)]
        cache: dict[str, list] = {}
        worst = dict.fromkeys(FIELDS, 0.0)
        _header()
        t0 = time.process_time()
        for case in GRID:
            for data in case.data:
                if data not in cache:
                    cache[data] = load_data(data, sample)
                frames = cache[data]
                if frames is None:
                    continue
                _row(case.name, data, run(frames, case.config()), worst)
        print("| **worst** | | | | | " + " | ".join(f"{worst[k]:.1e}" for k in FIELDS) + " | |")
        print(f"cpu {time.process_time() - t0:.1f} s")
    if "lanes" in which:
        lane_cache: dict[str, tuple[list[LaneFrame], int, int] | None] = {}
        worst = dict.fromkeys(FIELDS, 0.0)
        _header()
        t0 = time.process_time()
        for lcase in LANE_GRID:
            for data in lcase.data:
                if data not in lane_cache:
                    lane_cache[data] = load_lane_data(data, found)
                got = lane_cache[data]
                if got is None:
                    continue
                frames, width, height = got
                out = run_lanes(
                    frames, lcase.config(), width=width, height=height, hints=lcase.hints
                )
                _row(lcase.name, data, out, worst)
        print("| **worst** | | | | | " + " | ".join(f"{worst[k]:.1e}" for k in FIELDS) + " | |")
        print(f"cpu {time.process_time() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
