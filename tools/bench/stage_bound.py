#!/usr/bin/env python3
"""What the stages after the threshold pass cost hot, by subtraction (docs/BENCHMARKS.md,
"What hot can reach, by subtraction").

    python tools/bench/stage_bound.py [FRAMES_FILE] [--rounds 9] [--f32]

Builds the C driver (tools/bench/roneld_bench.c, flags as ``make bench``) against the
library as it is and against copies of libroneld/src patched in a temporary directory: one
whose ``roneld_process`` returns after the pass (2.1), one that returns after the lanes
(2.2-2.5), one that builds the lanes twice in a row and one that runs the point extraction
(2.2) twice (the second run finds the maps' rows, the code and the state warm), and the
driver with the ``roneld`` preset (no variance walk). The builds run alternated, ``--rounds``
times each, in the driver's hot walk without the cold walks; it prints each build's median
ratio to the floor and its range. The copies' results are wrong on purpose (a cleared
result, a repeated stage): they time work, they are never tests. FRAMES_FILE is the driver's
input, written by tools/bench/dump_frames.py (default build/bench/sample.raw).
"""

from __future__ import annotations

import argparse
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DRIVER = ROOT / "tools" / "bench" / "roneld_bench.c"
CFLAGS = ["-std=c99", "-O3", "-fno-math-errno", "-DRONELD_X86_DISPATCH=1"]
RATIO = re.compile(r"ratio ([0-9.]+)")
PROCESS_CHECKED = "    /* nothing can fail from here on */\n"
DETECT = "    tracker_detect(tracker, maps, &scan, n_points, side_points);"
FINISH = "    roneld_tracker_finish(tracker, side_points"
EXTRACT = "    uint32_t n = roneld_extract_points_unchecked(maps, map, scan, work);\n"
STOP = "    (void)memset(result, 0, sizeof(*result));\n    return RONELD_OK;\n"


@dataclass(frozen=True)
class Patch:
    """Text inserted into one library file before or after an anchor that occurs there."""

    file: str
    anchor: str
    text: str
    after: bool = False


@dataclass(frozen=True)
class Build:
    """One build: the library's patches and the driver's (its preset)."""

    name: str
    lib: tuple[Patch, ...] = ()
    driver: tuple[tuple[str, str], ...] = ()


BUILDS = (
    Build("main"),
    Build("stops after the pass (2.1)", (Patch("roneld_tracker.c", PROCESS_CHECKED, STOP),)),
    Build("stops after the lanes (2.2-2.5)", (Patch("roneld_tracker.c", FINISH, STOP),)),
    Build(
        "the lanes (2.2-2.5) run twice",
        (Patch("roneld_tracker.c", DETECT, "\n" + DETECT, after=True),),
    ),
    Build(
        "the extraction (2.2) run twice",
        (
            Patch(
                "roneld_lane.c",
                EXTRACT,
                "    n = roneld_extract_points_unchecked(maps, map, scan, work);\n",
                after=True,
            ),
        ),
    ),
    Build(
        "the roneld preset (no variance walk)",
        driver=(("RONELD_PRESET_RONELDV2)", "RONELD_PRESET_RONELD)"),),
    ),
)


def _require_once(text: str, anchor: str, where: str) -> None:
    """Exit with a message unless ``anchor`` occurs exactly once in ``text`` (the code moved)."""
    if text.count(anchor) != 1:
        sys.exit(f"stage_bound: {where}: the anchor {anchor.strip()!r} is not there once")


def _patched(text: str, anchor: str, insert: str, after: bool, where: str) -> str:
    """``text`` with ``insert`` before or after ``anchor``, which must occur exactly once."""
    _require_once(text, anchor, where)
    cut = text.index(anchor) + (len(anchor) if after else 0)
    return text[:cut] + insert + text[cut:]


def build(spec: Build, work: Path) -> Path:
    """Compile the driver for one build in its own directory of ``work``; the binary's path."""
    here = work / f"b{BUILDS.index(spec)}"
    shutil.copytree(ROOT / "libroneld", here / "libroneld")
    for p in spec.lib:
        path = here / "libroneld" / "src" / p.file
        path.write_text(_patched(path.read_text(), p.anchor, p.text, p.after, p.file))
    driver = DRIVER.read_text()
    for old, new in spec.driver:
        _require_once(driver, old, DRIVER.name)
        driver = driver.replace(old, new)
    (here / "roneld_bench.c").write_text(driver)
    out = here / "roneld_bench"
    sources = sorted(str(s) for s in (here / "libroneld" / "src").glob("*.c"))
    cmd = ["gcc", *CFLAGS, f"-I{here / 'libroneld' / 'include'}", f"-I{ROOT / 'pyroneld'}"]
    cmd += [f"-I{ROOT / 'tools' / 'bench'}", *sources, str(ROOT / "pyroneld" / "_floor.c")]
    subprocess.run([*cmd, str(here / "roneld_bench.c"), "-lm", "-o", str(out)], check=True)
    return out


def hot_ratio(binary: Path, frames: Path, f32: bool) -> float:
    """One hot walk of the driver (20 repeats, no cold walks): core / floor."""
    args = [str(binary), str(frames), "20", *(["f32"] if f32 else []), "cold=0"]
    text = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    found = RATIO.search(text)
    if found is None:
        sys.exit(f"stage_bound: no ratio in the driver's output: {text!r}")
    return float(found.group(1))


def main(argv: Sequence[str] | None = None) -> int:
    """Build, run alternated, print a markdown table."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("frames", nargs="?", type=Path, default=ROOT / "build/bench/sample.raw")
    parser.add_argument("--rounds", type=int, default=9, help="runs of each build (9)")
    parser.add_argument("--f32", action="store_true", help="the maps as float32")
    args = parser.parse_args(argv)
    if not args.frames.is_file():
        parser.error(f"{args.frames}: no such file (make bench, or tools/bench/dump_frames.py)")
    if args.rounds < 1:
        parser.error("--rounds must be at least 1")
    with tempfile.TemporaryDirectory(prefix="stage_bound-") as tmp:
        binaries = [build(spec, Path(tmp)) for spec in BUILDS]
        ratios: list[list[float]] = [[] for _ in BUILDS]
        for _ in range(args.rounds):
            for i, binary in enumerate(binaries):
                ratios[i].append(hot_ratio(binary, args.frames, args.f32))
    print(f"| build | {'float32' if args.f32 else 'uint8'} hot, core / floor |")
    print("| --- | ---: |")
    for spec, r in zip(BUILDS, ratios, strict=True):
        print(f"| {spec.name} | {statistics.median(r):.2f} ({min(r):.2f}-{max(r):.2f}) |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
