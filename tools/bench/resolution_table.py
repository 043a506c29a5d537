#!/usr/bin/env python3
"""Accuracy and time of the tracker on maps at a fraction of their size (docs/BENCHMARKS.md,
"Maps at the network's own resolution").

    python tools/bench/resolution_table.py [CLIP_DIR] [--factors 1 2 4 8] [--repeats 20]

Each frame's maps (CULane: four 976 x 351 maps) are downsampled f times by area averaging
(``cv2.resize`` with ``INTER_AREA`` to round(W / f) x round(H / f), rounded back to uint8 as a
network's 8-bit output would be) and tracked with the matching map-to-image transform
(``Tracker.update(maps, scale=(sx, sy), offset=((sx - 1) / 2, (sy - 1) / 2))``, sx = W / w,
sy = H / h: OpenCV's resize keeps pixel centres aligned), so the lanes come out in the pixels
of the full-size maps and are scored exactly as at f = 1: the papers' active-lane accuracy and
precision at IoU 0.3 / 0.4 / 0.5 (``pyroneld.metrics``, drawn at the full map size) and the
ego pair's CULane F1 in camera pixels (``pyroneld.culane_f1``), RONELDv2 defaults. Time: the
C core per frame (``pyroneld._bench.time_core``, ``roneld_process`` timed in C), each frame
``--repeats`` times on a tracker running through the clip, the frame's median, then the
median over the frames; uint8 and float32 (probabilities = uint8 / 255). Bytes: the map
elements the one threshold pass reads per frame (K h w, times 4 for float32). The CULane
sample is third-party data: it is read where it lies, never copied.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import numpy.typing as npt

from pyroneld import Result, Tracker, TrackerConfig, _bench
from pyroneld.clip import ClipReader
from pyroneld.culane_f1 import CulaneF1
from pyroneld.image_lanes import map_to_image
from pyroneld.metrics import LaneMetric

DEFAULT_CLIP = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "culane-sample"
IOUS = (0.3, 0.4, 0.5)


@dataclass(frozen=True)
class Downsampled:
    """One frame's maps at 1/f of their size and where they lie in the full-size maps."""

    maps: npt.NDArray[np.uint8]
    scale: tuple[float, float]
    offset: tuple[float, float]


def downsample(maps: npt.NDArray[np.uint8], factor: int) -> Downsampled:
    """(K, H, W) uint8 maps area-averaged to about (K, H / f, W / f), with their transform."""
    k, h, w = maps.shape
    if factor == 1:
        return Downsampled(maps, (1.0, 1.0), (0.0, 0.0))
    ws, hs = max(1, round(w / factor)), max(1, round(h / factor))
    small = np.stack([cv2.resize(m, (ws, hs), interpolation=cv2.INTER_AREA) for m in maps])
    sx, sy = w / ws, h / hs
    return Downsampled(np.ascontiguousarray(small), (sx, sy), ((sx - 1) / 2, (sy - 1) / 2))


def ego_polylines(res: Result) -> list[np.ndarray]:
    """The drawn ego lanes (left first) as (N, 2) polylines in full-size map pixels."""
    return [np.asarray(lane.polyline(), np.float64) for lane in res.ego_lanes if lane is not None]


@dataclass(frozen=True)
class Row:
    """One factor's line of the table."""

    factor: int
    shape: tuple[int, ...]
    acc: list[float]
    prec: list[float]
    f1: CulaneF1
    us_u8: float
    us_f32: float


def run_factor(clip: Path, factor: int, repeats: int) -> Row:
    config = TrackerConfig.preset("roneldv2")
    tracker = Tracker(config=config)
    timed = {"uint8": Tracker(config=config), "float32": Tracker(config=config)}
    times: dict[str, list[float]] = {"uint8": [], "float32": []}
    metric, f1 = LaneMetric(), CulaneF1()
    shape: tuple[int, ...] = (0, 0, 0)
    for item in ClipReader(clip):
        d = downsample(item.maps, factor)
        shape = d.maps.shape
        res = tracker.update(d.maps, scale=d.scale, offset=d.offset)
        ego = ego_polylines(res)
        cam = item.frame.camera_size
        metric.add_frame(item.frame.lanes, ego, camera_size=cam, map_size=item.map_size)
        f1.add_frame(map_to_image(ego, map_size=item.map_size, image_size=cam), item.frame.lanes)
        if repeats > 0:
            for name, maps in (("uint8", d.maps), ("float32", d.maps.astype(np.float32) / 255)):
                t = _bench.time_core(
                    timed[name], maps, repeats=repeats, scale=d.scale, offset=d.offset
                )
                times[name].append(float(np.median(t)))

    def us(name: str) -> float:
        return 1e6 * float(np.median(times[name])) if times[name] else float("nan")

    return Row(
        factor=factor,
        shape=shape,
        acc=[metric.accuracy(t) for t in IOUS],
        prec=[metric.precision(t) for t in IOUS],
        f1=f1,
        us_u8=us("uint8"),
        us_f32=us("float32"),
    )


def table(rows: Sequence[Row]) -> list[str]:
    out = [
        "| factor | maps (K x H x W) | map bytes per frame (uint8 / float32) "
        "| acc@0.3 / 0.4 / 0.5 | prec@0.3 / 0.4 / 0.5 | ego-pair F1 (TP / FP / FN) "
        "| C core us per frame (uint8 / float32) |",
        "| ---: | --- | ---: | --- | --- | --- | ---: |",
    ]
    for r in rows:
        acc = " / ".join(f"{v:.3f}" for v in r.acc)
        prec = " / ".join(f"{v:.3f}" for v in r.prec)
        k, h, w = r.shape
        b = k * h * w
        f = r.f1
        out.append(
            f"| {r.factor} | {k} x {h} x {w} | {b:,} / {4 * b:,} | {acc} | {prec} "
            f"| {f.f1:.3f} ({f.tp} / {f.fp} / {f.fn}) | {r.us_u8:.1f} / {r.us_f32:.1f} |"
        )
    return out


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("clip", nargs="?", type=Path, default=DEFAULT_CLIP, help="CULane clip folder")
    ap.add_argument("--factors", type=int, nargs="+", default=[1, 2, 4, 8])
    ap.add_argument("--repeats", type=int, default=20, help="timed calls per frame (0: no timing)")
    args = ap.parse_args(argv)
    if not args.clip.is_dir():
        print(f"resolution_table: no clip folder at {args.clip}", file=sys.stderr)
        return 2
    if any(f < 1 for f in args.factors):
        print("resolution_table: factors must be >= 1", file=sys.stderr)
        return 2
    rows = [run_factor(args.clip, f, args.repeats) for f in args.factors]
    print("\n".join(table(rows)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
