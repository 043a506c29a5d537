"""Shared helpers of the hostile-input tests: small CULane-layout clips and a CLI runner.

The clips hold two straight ego lanes drawn as Gaussian ridges on maps 2 and 3 (as the
CLI tests' clips do), so every tracker finds lanes in every good frame; each test then
damages one thing. Commands that could crash the interpreter (a signal) or must be seen
from outside (exit status, a closed pipe, a file-size limit) run in a subprocess.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from types import ModuleType

import cv2
import numpy as np
import numpy.typing as npt
import pytest

MAP_W, MAP_H = 800, 288
CAMERA_W, CAMERA_H = 1600, 576
LANE_TOP = 110
#: Ego-left and ego-right lanes: (x at the bottom row, x at LANE_TOP), map pixels.
LEFT, RIGHT = (150.0, 370.0), (650.0, 430.0)
#: Frames of the standard clip, named as CULane names them (steps of 30).
NAMES = tuple(f"{30 * i:05d}" for i in range(8))
#: Seconds a subprocess may take before the test fails as a hang.
TIMEOUT_S = 300


def ridge_maps(width: int = MAP_W, height: int = MAP_H) -> npt.NDArray[np.uint8]:
    """(4, H, W) uint8 maps with the two ego lanes on maps 2 and 3 (scaled to the size)."""
    sx, sy = width / MAP_W, height / MAP_H
    yy, xx = np.mgrid[0:height, 0:width].astype(np.float64)
    maps = np.zeros((4, height, width), dtype=np.float64)
    top = LANE_TOP * sy
    for index, (bottom_x, top_x) in zip((1, 2), (LEFT, RIGHT), strict=True):
        t = (yy - (height - 1)) / (top - (height - 1))
        x_line = (bottom_x + t * (top_x - bottom_x)) * sx
        ridge = 0.98 * np.exp(-0.5 * ((xx - x_line) / 3.0) ** 2)
        ridge[yy < top] = 0.0
        maps[index] = ridge
    return np.round(maps * 255.0).astype(np.uint8)


def write_frame(clip: Path, name: str, maps: npt.NDArray[np.uint8] | None = None) -> None:
    """One frame: maps, existence flags, a grey camera jpg and ground truth for both lanes.

    ``name`` may hold any characters the file system takes (it is passed through
    :func:`os.fsencode`), so a file name that is not valid UTF-8 can be written.
    """
    clip.mkdir(parents=True, exist_ok=True)
    maps = ridge_maps() if maps is None else maps
    for k, image in enumerate(maps, start=1):
        ok, png = cv2.imencode(".png", image)
        assert ok
        (clip / f"{name}_{k}_avg.png").write_bytes(png.tobytes())
    (clip / f"{name}.exist.txt").write_text("0 1 1 0\n")
    ok, jpg = cv2.imencode(".jpg", np.full((CAMERA_H, CAMERA_W, 3), 128, np.uint8))
    assert ok
    (clip / f"{name}.jpg").write_bytes(jpg.tobytes())
    rows = np.arange(MAP_H - 1, LANE_TOP - 1, -10, dtype=np.float64)
    lines = []
    for bottom_x, top_x in (LEFT, RIGHT):
        t = (rows - (MAP_H - 1)) / (LANE_TOP - (MAP_H - 1))
        xs = (bottom_x + t * (top_x - bottom_x)) * 2
        lines.append(" ".join(f"{x:.1f} {y * 2:.1f}" for x, y in zip(xs, rows, strict=True)))
    (clip / f"{name}.lines.txt").write_text("\n".join(lines) + "\n")


def make_clip(clip: Path, names: Sequence[str] = NAMES) -> Path:
    for name in names:
        write_frame(clip, name)
    return clip


def run_cli(
    args: Sequence[str],
    cwd: Path,
    preexec: Callable[[], None] | None = None,
    stdout: int | None = subprocess.PIPE,
) -> subprocess.CompletedProcess[str]:
    """``python -m ARGS`` in a subprocess (cwd away from the source tree, which would shadow
    the installed package); a hang fails the test by the timeout."""
    return subprocess.run(
        [sys.executable, "-m", *args],
        cwd=cwd,
        stdout=stdout,
        stderr=subprocess.PIPE,
        text=True,
        errors="backslashreplace",
        timeout=TIMEOUT_S,
        preexec_fn=preexec,
        env={**os.environ, "PYTHONFAULTHANDLER": "1"},
    )


@pytest.fixture
def kit() -> ModuleType:
    """This module (test modules cannot import a conftest under pytest's importlib mode)."""
    return sys.modules[__name__]
