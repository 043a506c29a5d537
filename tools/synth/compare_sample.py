"""Measure the real CULane sample's maps and the synthetic ones the same way, side by side.

``python tools/synth/compare_sample.py [--sample DIR] [--scenario NAME]`` prints, for the
ego-lane maps: the first row with any response (the network's crop), ridge peaks, the peak near
the horizon, the ridge width normal to the ridge (full width at half maximum) in three bands of
rows, where the ridges end relative to the horizon and how much background there is. The
figures in docs/SYNTH.md come from this script.

The sample is read by path (never copied): ``--sample``, else ``$RONELD_SAMPLE_DIR``, else
``<repo>/../shared/data/culane-sample``.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from numpy.typing import NDArray

from pyroneld.synth.scenarios import make_scenario

REPO = Path(__file__).resolve().parents[2]
DEFAULT_SAMPLE = REPO.parent / "shared" / "data" / "culane-sample"
# Rows of the bands in which ridge widths are measured, as rows below the horizon (map px).
BANDS = ((15, 50), (50, 110), (110, 160))
# Rows sampled for widths within a band, and the least peak that counts as a ridge (8-bit).
ROW_STEP = 5
MIN_RIDGE_PEAK = 150
# Pixels farther than this from a row's ridge count as background (px).
BACKGROUND_DISTANCE_PX = 40
# Camera rows used to fit straight lines to the sample's ground truth for its horizon.
GT_FIT_MIN_ROW = 400.0
CAMERA_HEIGHT_PX = 590.0


@dataclass
class Frame:
    """Two ego maps (uint8) and the horizon row (map px)."""

    ego: tuple[NDArray[np.generic], NDArray[np.generic]]
    all_maps: NDArray[np.generic]
    horizon: float


def sample_dir(arg: str | None) -> Path:
    if arg:
        return Path(arg)
    env = os.environ.get("RONELD_SAMPLE_DIR")
    return Path(env) if env else DEFAULT_SAMPLE


def read_sample(folder: Path) -> list[Frame]:
    """The sample's frames with two ground-truth lanes (their crossing gives the horizon)."""
    frames = []
    for lines in sorted(folder.glob("*.lines.txt")):
        stem = lines.name[: -len(".lines.txt")]
        maps = np.stack([_read_map(folder / f"{stem}_{k}_avg.png") for k in range(1, 5)])
        lanes = [np.array(r.split(), float).reshape(-1, 2) for r in lines.read_text().splitlines()]
        lanes = [p for p in lanes if p.size]
        if len(lanes) != 2:
            continue
        fits = []
        for p in lanes:
            q = p[p[:, 1] >= GT_FIT_MIN_ROW]
            fits.append(np.polyfit(q[:, 1], q[:, 0], 1))
        (a1, c1), (a2, c2) = fits
        y = (c2 - c1) / (a1 - a2)
        frames.append(Frame((maps[1], maps[2]), maps, y * maps.shape[1] / CAMERA_HEIGHT_PX))
    return frames


def _read_map(path: Path) -> NDArray[np.uint8]:
    img = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    if img is None:
        raise FileNotFoundError(f"cannot read probability map {path}")
    return np.asarray(img, dtype=np.uint8)


def synthetic(name: str, n: int) -> list[Frame]:
    sc = make_scenario(name)
    horizon = sc.map_camera.horizon_row()
    idx = np.linspace(0, sc.n_frames - 1, n).astype(int)
    out = []
    for i in idx:
        m = sc.maps(int(i))
        out.append(Frame((m[1], m[2]), m, horizon))
    return out


def _width(row: NDArray[np.float64], x: int, level: float) -> int:
    left = x
    while left > 0 and row[left - 1] >= level:
        left -= 1
    right = x
    while right < row.size - 1 and row[right + 1] >= level:
        right += 1
    return right - left + 1


def measure(frames: Iterable[Frame]) -> dict[str, float]:
    first_rows, peaks, near_peaks, tops, bg = [], [], [], [], []
    widths: dict[int, list[float]] = {i: [] for i in range(len(BANDS))}
    for fr in frames:
        nz = np.nonzero(fr.all_maps.max(axis=(0, 2)))[0]
        if nz.size:
            first_rows.append(int(nz[0]))
        for m in fr.ego:
            mf = m.astype(np.float64)
            peaks.append(float(m.max()))
            r9 = int(round(fr.horizon + 9))
            near_peaks.append(float(mf[r9].max()))
            strong = np.nonzero(mf.max(axis=1) >= mf.max() / 3.0)[0]
            if strong.size:
                tops.append(strong[0] - fr.horizon)
            for b, (lo, hi) in enumerate(BANDS):
                ys = np.arange(
                    int(fr.horizon + lo), min(int(fr.horizon + hi), m.shape[0] - 5), ROW_STEP
                )
                xs = mf[ys].argmax(axis=1)
                pk = mf[ys].max(axis=1)
                ok = pk >= MIN_RIDGE_PEAK
                if np.count_nonzero(ok) < 3:
                    continue
                slope = np.polyfit(ys[ok], xs[ok], 1)[0]
                for y, x, p in zip(ys[ok], xs[ok], pk[ok], strict=True):
                    w = _width(mf[y], int(x), p / 2.0)
                    widths[b].append(w / np.sqrt(1.0 + slope * slope))
            rows = np.arange(int(fr.horizon + 5), m.shape[0], ROW_STEP)
            xs = mf[rows].argmax(axis=1)
            cols = np.arange(m.shape[1])
            for y, x in zip(rows, xs, strict=True):
                far = np.abs(cols - x) > BACKGROUND_DISTANCE_PX
                bg.append(float(np.mean(mf[y, far] > 10)))
    out = {
        "first nonzero row (min)": float(np.min(first_rows)),
        "ego peak (median)": float(np.median(peaks)),
        "peak 9 rows below horizon (median)": float(np.median(near_peaks)),
        "ridge top - horizon, rows (median, at max/3)": float(np.median(tops)),
        "background > 10 far from ridge (share)": float(np.mean(bg)),
    }
    for b, (lo, hi) in enumerate(BANDS):
        key = f"normal FWHM px, rows {lo}-{hi} below horizon (median)"
        out[key] = float(np.median(widths[b])) if widths[b] else float("nan")
    return out


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--sample", help="CULane sample folder (default: $RONELD_SAMPLE_DIR or ../shared)"
    )
    ap.add_argument("--scenario", default="lane_keeping", help="synthetic scenario to compare")
    ap.add_argument("--frames", type=int, default=60, help="synthetic frames to measure")
    args = ap.parse_args(argv)
    folder = sample_dir(args.sample)
    if not folder.is_dir():
        print(f"CULane sample not found at {folder} (set RONELD_SAMPLE_DIR)", file=sys.stderr)
        return 2
    real = measure(read_sample(folder))
    synth = measure(synthetic(args.scenario, args.frames))
    print(f"{'quantity':58s} {'sample':>9s} {'synthetic':>10s}")
    for key in real:
        print(f"{key:58s} {real[key]:9.3f} {synth[key]:10.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
