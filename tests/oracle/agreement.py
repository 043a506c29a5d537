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

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
import roneld_ref

import pyroneld

FIELDS = ("line_px", "point_px", "sigma_px", "conf", "weight_rel", "top_px")


@dataclass
class Agreement:
    frames: int = 0
    lanes: int = 0
    worst: dict[str, float] = field(default_factory=lambda: dict.fromkeys(FIELDS, 0.0))
    mismatches: list[str] = field(default_factory=list)

    def note(self, name: str, value: float) -> None:
        if value > self.worst[name]:
            self.worst[name] = float(value)


def _lane_diff(
    out: Agreement, where: str, lib: pyroneld.Lane, ref: roneld_ref.Lane, h: int
) -> None:
    out.lanes += 1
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
        for side, lv, rv, drawn in (
            ("left", res.left, exp.left, exp.drawn_as_curve[0]),
            ("right", res.right, exp.right, exp.drawn_as_curve[1]),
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
                out.note("top_px", abs(lv.top_y - exp.top_y))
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


def main() -> int:
    """Print the agreement table of the whole grid (docs/TESTING.md)."""
    import time

    from pyroneld import culane

    found = culane.default_sample_dir()
    sample = None if found is None else [culane.load_maps(f) for f in culane.read_clip(found)]
    cache: dict[str, list] = {}
    worst = dict.fromkeys(FIELDS, 0.0)
    print("| config | data | frames | lanes | " + " | ".join(FIELDS) + " | mismatches |")
    print("|---" * (len(FIELDS) + 5) + "|")
    t0 = time.process_time()
    for case in GRID:
        for data in case.data:
            if data not in cache:
                cache[data] = load_data(data, sample)
            frames = cache[data]
            if frames is None:
                continue
            out = run(frames, case.config())
            for k in FIELDS:
                worst[k] = max(worst[k], out.worst[k])
            cells = " | ".join(f"{out.worst[k]:.1e}" for k in FIELDS)
            print(
                f"| {case.name} | {data} | {out.frames} | {out.lanes} | {cells} | "
                f"{len(out.mismatches)} |",
                flush=True,
            )
            for m in out.mismatches:
                print("    ", m)
    print("| **worst** | | | | " + " | ".join(f"{worst[k]:.1e}" for k in FIELDS) + " | |")
    print(f"cpu {time.process_time() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
