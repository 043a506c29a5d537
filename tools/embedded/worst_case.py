#!/usr/bin/env python3
"""Worst-case cost of roneld_process() per frame, in instructions, against its bound.

Runs ``tools/embedded/worst_case.c`` under ``valgrind --tool=callgrind`` on
typical frames (synthetic drives, and the CULane sample when present) and on
adversarial ones (synth_maps.h), for two map geometries. For every measured
frame it splits the instruction count into three stages and checks each
against its term of the bound stated in docs/EMBEDDED.md:

    scan      (roneld_threshold_unchecked, roneld_extract_points_unchecked)
                                                   <= C_PIX * K*H*W
    variance  (roneld_point_sigma_unchecked)       <= C_WALK * K*P*S(L)
    other     (the rest of roneld_process)         <= C_FIXED + C_TRACK * (K+T)*T

with P = RONELD_MAX_POINTS, T = the cache capacity, L = floor(W / 32) the
variance search limit (spec 2.5) and S(L) = 4L^2 + 4L + 2 the most bilinear
samples one point can take (hill-climb: at most 2L+1 moves of at most 2L
samples each; two crossings of at most L; two sub-pixel samples). It also
checks that the most expensive adversarial frame costs at most MAX_RATIO
times the mean typical frame. Exit status 1 when a check fails, with the
callgrind_annotate listing of the offending frame.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

# Bound constants: x86-64 instructions (gcc -O2, callgrind Ir) per unit. C_PIX is about
# 1.3x the most expensive frame measured when the bound was written down (6.3 per element
# since the one-pass scan, docs/EMBEDDED.md "Worst-case cost"), so a slower scan trips it;
# C_WALK prices one bilinear sample with its walk bookkeeping; S(L) is the structural maximum.
C_PIX = 8  # per map element (threshold pass + point extraction)
C_WALK = 60  # per bilinear sample the variance walk may take
C_FIXED = 100_000  # fits, curve test, weights, output: per frame
C_TRACK = 50  # per (detection or track) x track pair: matching, cache, selection
MAX_RATIO = 3.0  # adversarial frames within 3x of a typical frame
MAX_POINTS = 20  # RONELD_MAX_POINTS default (roneld_limits.h)
CACHE = 32  # RONELD_MAX_TRACKS default = cache capacity of the default config
LIMIT_DIVISOR = 32  # search limit W / 32 (spec 2.5, roneld_config_t.search_limit_ratio)

TYPICAL = ("drive", "sample")
ADVERSARIAL = ("all255", "saltpepper", "checkerboard", "rowsabove", "scattered", "ramp")
GEOMETRIES = ((4, 351, 976), (4, 176, 488))  # CULane sample maps, and half of them
WARMUP = {"scattered": 40}  # frames before measuring: 40 fill the 32-lane cache
DEFAULT_WARMUP = 3
MEASURED = 4
SAMPLE_FRAMES = 12
SCAN_FUNCS = ("roneld_threshold_unchecked", "roneld_extract_points_unchecked")
WALK_FUNCS = ("roneld_point_sigma_unchecked",)
ANNOTATE_RE = re.compile(r"^\s*([\d,]+)\s+\([\s\d.]+%\)\s+\S*:(\w+)(\s|$)")


@dataclass
class Frame:
    """Instruction counts of one measured frame."""

    kind: str
    geometry: tuple[int, int, int]
    total: int
    scan: int
    walk: int
    tracks: int
    listing: str

    @property
    def other(self) -> int:
        """Instructions outside the scan and the variance walk."""
        return self.total - self.scan - self.walk


def bound_terms(k: int, h: int, w: int) -> tuple[int, int, int]:
    """The three terms of the stated bound for K maps of H x W."""
    limit = w // LIMIT_DIVISOR
    samples = 4 * limit * limit + 4 * limit + 2
    return (
        C_PIX * k * h * w,
        C_WALK * k * MAX_POINTS * samples,
        C_FIXED + C_TRACK * (k + CACHE) * CACHE,
    )


def inclusive(listing: str) -> dict[str, int]:
    """Inclusive instructions per function from callgrind_annotate --inclusive=yes."""
    costs: dict[str, int] = {}
    for line in listing.splitlines():
        m = ANNOTATE_RE.match(line)
        if m:
            costs[m.group(2)] = max(costs.get(m.group(2), 0), int(m.group(1).replace(",", "")))
    return costs


def measure(
    driver: Path, outdir: Path, kind: str, geometry: tuple[int, int, int], raw: Path | None
) -> list[Frame]:
    """Run the driver under callgrind; one Frame per measured frame."""
    k, h, w = geometry
    tag = f"{kind}-{k}x{h}x{w}"
    for old in outdir.glob(f"cg.{tag}.out*"):
        old.unlink()
    warmup = WARMUP.get(kind, DEFAULT_WARMUP)
    measured = SAMPLE_FRAMES if kind == "sample" else MEASURED
    cmd = [
        "valgrind",
        "--tool=callgrind",
        "--collect-atstart=no",
        f"--callgrind-out-file={outdir / f'cg.{tag}.out'}",
        str(driver),
        "raw" if kind == "sample" else kind,
        str(k),
        str(h),
        str(w),
        str(0 if kind == "sample" else warmup),
        str(measured),
        "1",
    ]
    if raw is not None:
        cmd.append(str(raw))
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        sys.exit(f"worst-case: {' '.join(cmd)} failed:\n{proc.stderr[-2000:]}")
    tracks = [int(m.group(1)) for m in re.finditer(r"tracks (\d+)", proc.stdout)]
    parts = sorted(outdir.glob(f"cg.{tag}.out.*"), key=lambda p: int(p.suffix[1:]))
    frames = []
    for part, n_tracks in zip(parts, tracks, strict=True):
        listing = subprocess.run(
            ["callgrind_annotate", "--inclusive=yes", "--threshold=100", str(part)],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        costs = inclusive(listing)
        frames.append(
            Frame(
                kind,
                geometry,
                costs.get("roneld_process", 0),
                sum(costs.get(f, 0) for f in SCAN_FUNCS),
                sum(costs.get(f, 0) for f in WALK_FUNCS),
                n_tracks,
                listing,
            )
        )
    return frames


def sample_raw(sample_dir: Path, out: Path, geometry: tuple[int, int, int]) -> Path | None:
    """The sample's first frames as raw CHW uint8 (read in place, written under build/)."""
    k, h, w = geometry
    pngs = sorted(sample_dir.glob("*_1_avg.png"))[:SAMPLE_FRAMES]
    if not pngs:
        return None
    try:
        import cv2  # the sample's maps are PNGs; OpenCV is a project dependency
        import numpy as np
    except ImportError:
        print("worst-case: numpy/OpenCV not importable; sample frames skipped")
        return None
    frames = []
    for png in pngs:
        maps = [
            cv2.imread(str(png).replace("_1_avg", f"_{i + 1}_avg"), cv2.IMREAD_GRAYSCALE)
            for i in range(k)
        ]
        if any(m is None or m.shape != (h, w) for m in maps):
            return None  # other geometry than this run's
        frames.append(np.stack(maps))
    np.stack(frames).astype(np.uint8).tofile(out)
    return out


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--driver", type=Path, required=True, help="the built worst_case driver")
    ap.add_argument("--outdir", type=Path, required=True, help="folder for callgrind output")
    default_sample = Path(__file__).resolve().parents[2].parent / "shared/data/culane-sample"
    ap.add_argument(
        "--sample-dir", type=Path, default=Path(os.environ.get("RONELD_SAMPLE_DIR", default_sample))
    )
    return ap


def measure_all(driver: Path, outdir: Path, sample_dir: Path) -> list[Frame]:
    """Every kind of frame at every geometry (the sample's only where it is found)."""
    frames: list[Frame] = []
    for geometry in GEOMETRIES:
        for kind in TYPICAL + ADVERSARIAL:
            raw = None
            if kind == "sample":
                raw = sample_raw(sample_dir, outdir / "sample.u8", geometry)
                if raw is None:
                    if geometry == GEOMETRIES[0]:
                        print(
                            f"worst-case: CULane sample not found at {sample_dir} "
                            "(set RONELD_SAMPLE_DIR); typical = synthetic drives only"
                        )
                    continue
            frames.extend(measure(driver, outdir, kind, geometry, raw))
    return frames


def check_kind(
    kind: str,
    geometry: tuple[int, int, int],
    mine: list[Frame],
    terms: tuple[int, int, int],
    typ_mean: float,
) -> list[str]:
    """Print one kind's row at one geometry; the terms of the bound its frames break."""
    failures = []
    k, h, w = geometry
    worst = max(mine, key=lambda f: f.total)
    mean = sum(f.total for f in mine) / len(mine)
    print(
        f"{kind:<14}{f'{k}x{h}x{w}':>12}{mean:>12,.0f}{worst.total:>12,}"
        f"{worst.scan:>11,}{worst.walk:>10,}{worst.other:>10,}{worst.tracks:>7}"
        f"{sum(terms):>12,}{worst.total / typ_mean:>7.2f}"
    )
    for f in mine:
        for name, got, limit in (
            ("scan", f.scan, terms[0]),
            ("walk", f.walk, terms[1]),
            ("other", f.other, terms[2]),
            ("total", f.total, sum(terms)),
        ):
            if got > limit:
                failures.append(f"{kind} {k}x{h}x{w}: {name} {got:,} > bound {limit:,}")
                print(f.listing[:6000])
    return failures


def check_geometry(geometry: tuple[int, int, int], frames: list[Frame]) -> list[str]:
    """Print the rows of one geometry and its adversarial/typical ratio; what breaks."""
    k, h, w = geometry
    terms = bound_terms(k, h, w)
    here = [f for f in frames if f.geometry == geometry]
    typical = [f.total for f in here if f.kind in TYPICAL]
    typ_mean = sum(typical) / len(typical)
    failures = []
    for kind in TYPICAL + ADVERSARIAL:
        mine = [f for f in here if f.kind == kind]
        if mine:
            failures += check_kind(kind, geometry, mine, terms, typ_mean)
    adversarial = [f for f in here if f.kind in ADVERSARIAL]
    worst_adv = max(adversarial, key=lambda f: f.total)
    ratio = worst_adv.total / typ_mean
    print(
        f"{k}x{h}x{w}: typical mean {typ_mean:,.0f}, worst adversarial "
        f"{worst_adv.total:,} ({worst_adv.kind}), ratio {ratio:.2f} (limit {MAX_RATIO})"
    )
    if ratio > MAX_RATIO:
        failures.append(f"{k}x{h}x{w}: adversarial/typical {ratio:.2f} > {MAX_RATIO}")
        print(worst_adv.listing[:6000])
    return failures


def main(argv: list[str] | None = None) -> int:
    """Measure, print the table, check the bound; exit 1 on a broken bound."""
    args = build_parser().parse_args(argv)
    args.outdir.mkdir(parents=True, exist_ok=True)
    frames = measure_all(args.driver, args.outdir, args.sample_dir)
    failures: list[str] = []
    print(
        f"{'frames':<14}{'K x H x W':>12}{'mean':>12}{'max':>12}{'scan':>11}{'walk':>10}"
        f"{'other':>10}{'tracks':>7}{'bound':>12}{'x typ':>7}"
    )
    for geometry in GEOMETRIES:
        failures += check_geometry(geometry, frames)
    print("worst-case: " + ("PASS" if not failures else "FAIL"))
    for f in failures:
        print(f"worst-case: FAIL: {f}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
