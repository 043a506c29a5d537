"""Benchmark: synthetic frames per second at 976 x 351 x 4 (required: >= 200).

``python tools/synth/bench.py [--scenario NAME ...] [--frames N] [--dtype uint8|float32]``
renders N frames of each scenario (maps only, and maps with ground truth) and prints the rate.
Timing lives here, not in the tests (house rule: no timing thresholds in tests).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Sequence

import numpy as np

from pyroneld.synth.scenarios import make_scenario

DEFAULT_SCENARIOS = ("lane_keeping", "curve_r600_drift_left", "lane_change_left", "noisy")
DEFAULT_FRAMES = 400
WARM_UP_FRAMES = 5


def frames_per_second(name: str, frames: int, dtype: str, with_truth: bool) -> float:
    """Rate of rendering ``frames`` frames of scenario ``name`` (after a short warm-up)."""
    sc = make_scenario(name)
    n = min(frames, sc.n_frames)
    dt = np.dtype(dtype)
    for i in range(WARM_UP_FRAMES):
        sc.maps(i, dt)
    start = time.perf_counter()
    for i in range(n):
        if with_truth:
            sc.frame(i, dt)
        else:
            sc.maps(i, dt)
    return n / (time.perf_counter() - start)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", action="append", help="scenario name (repeatable)")
    ap.add_argument("--frames", type=int, default=DEFAULT_FRAMES, help="frames per scenario")
    ap.add_argument("--dtype", choices=("uint8", "float32"), default="uint8")
    args = ap.parse_args(argv)
    names = args.scenario or list(DEFAULT_SCENARIOS)
    print(f"{'scenario':28s} {'maps fps':>9s} {'maps+truth fps':>15s}   ({args.dtype})")
    for name in names:
        maps_only = frames_per_second(name, args.frames, args.dtype, with_truth=False)
        with_truth = frames_per_second(name, args.frames, args.dtype, with_truth=True)
        print(f"{name:28s} {maps_only:9.0f} {with_truth:15.0f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
