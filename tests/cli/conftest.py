"""Shared helpers of the CLI tests: tiny CULane-layout clips with known lanes and truth.

The maps are hand-made: each ego lane is a Gaussian ridge along a known straight line
(map 2 the ego-left lane, map 3 the ego-right lane, as CULane models assign them: spec
section 1), from :data:`LANE_TOP` down to the bottom row. Ground truth is written in
camera pixels, the camera frame being the map scaled by :data:`CAMERA_SCALE`, so the
readers' camera-to-map scaling is exercised.

With the metric's widths at W = 800 (truth 16 px, predictions 30 px: spec section 4) a
predicted lane drawn over its truth lane scores IoU about 16/30 = 0.53, a true positive at
every reported threshold (0.3, 0.4, 0.5), and a truth lane more than 30 px from every
prediction scores 0, a miss. That gives the hand-computed tables of the tests.
Tests reach the constants and writers through the ``kit`` fixture.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import cv2
import numpy as np
import numpy.typing as npt
import pytest

#: Map size: SCNN's 800x288, the width at which the metric's line widths are defined.
MAP_W, MAP_H = 800, 288
#: Camera pixels per map pixel (CULane's 1640x590 frames are about 1.68x ENet-SAD's maps).
CAMERA_SCALE = 2
CAMERA_W, CAMERA_H = MAP_W * CAMERA_SCALE, MAP_H * CAMERA_SCALE
#: First row of the lanes (the horizon of the hand-made road).
LANE_TOP = 110
#: Ridge shape: std across the lane in px and peak probability, like the sample's maps.
RIDGE_SIGMA = 3.0
RIDGE_PEAK = 0.98
#: Ground-truth points every this many map rows, as CULane labels do every 10 camera rows.
TRUTH_ROW_STEP = 10
#: A truth lane this far right (map x) is more than 100 px from either ego lane: a miss.
FAR_X = 790.0
#: The camera image's grey level (a plain frame, so drawn lanes are easy to find).
CAMERA_GREY = 128


@dataclass(frozen=True)
class Line:
    """A straight lane through (x_bottom, bottom row) and (x_top, LANE_TOP), map pixels."""

    x_bottom: float
    x_top: float

    def x_at(self, y: npt.ArrayLike) -> npt.NDArray[np.float64]:
        t = (np.asarray(y, dtype=np.float64) - (MAP_H - 1)) / (LANE_TOP - (MAP_H - 1))
        return self.x_bottom + t * (self.x_top - self.x_bottom)


LEFT = Line(x_bottom=150.0, x_top=370.0)
RIGHT = Line(x_bottom=650.0, x_top=430.0)
FAR = Line(x_bottom=FAR_X, x_top=FAR_X)


def ridge_maps(lines: tuple[Line | None, Line | None] = (LEFT, RIGHT)) -> npt.NDArray[np.uint8]:
    """(4, H, W) uint8 maps: the ego-left line on map 2, the ego-right line on map 3."""
    yy, xx = np.mgrid[0:MAP_H, 0:MAP_W].astype(np.float64)
    maps = np.zeros((4, MAP_H, MAP_W), dtype=np.float64)
    for index, line in zip((1, 2), lines, strict=True):
        if line is None:
            continue
        slope = (line.x_top - line.x_bottom) / (LANE_TOP - (MAP_H - 1))
        distance = (xx - line.x_at(yy)) / np.sqrt(1.0 + slope**2)
        ridge = RIDGE_PEAK * np.exp(-0.5 * (distance / RIDGE_SIGMA) ** 2)
        ridge[:LANE_TOP] = 0.0
        maps[index] = ridge
    return np.round(maps * 255.0).astype(np.uint8)


def truth_text(lines: list[Line]) -> str:
    """A ``.lines.txt``: one lane per line, ``x y x y ...`` in camera pixels, bottom up."""
    rows = np.arange(MAP_H - 1, LANE_TOP - 1, -TRUTH_ROW_STEP, dtype=np.float64)
    out = []
    for line in lines:
        points = np.stack([line.x_at(rows), rows], axis=1) * CAMERA_SCALE
        out.append(" ".join(f"{x:.3f} {y:.3f}" for x, y in points))
    return "\n".join(out) + ("\n" if out else "")


def write_frame(
    clip: Path,
    name: str,
    maps: npt.NDArray[np.uint8],
    truth: list[Line] | None,
    exist: str = "0 1 1 0\n",
) -> None:
    """Write one frame: maps, existence flags, a grey camera jpg and (unless None) truth."""
    clip.mkdir(parents=True, exist_ok=True)
    for k, image in enumerate(maps, start=1):
        assert cv2.imwrite(str(clip / f"{name}_{k}_avg.png"), image)
    (clip / f"{name}.exist.txt").write_text(exist)
    camera = np.full((CAMERA_H, CAMERA_W, 3), CAMERA_GREY, dtype=np.uint8)
    assert cv2.imwrite(str(clip / f"{name}.jpg"), camera)
    if truth is not None:
        (clip / f"{name}.lines.txt").write_text(truth_text(truth))


#: The standard clip: frame name -> ground truth (None: no .lines.txt). With both ego lanes
#: in every frame's maps, every method predicts 2 lanes per frame, and the table is
#:   truth lanes 2 + 2 + 0 = 4, true positives 2 + 1 + 0 = 3 at 0.3, 0.4 and 0.5,
#:   predictions 2 per scored frame x 3 scored frames = 6, one frame without truth:
#:   accuracy 3/4 = 0.75, precision 3/6 = 0.5.
STANDARD_TRUTH: dict[str, list[Line] | None] = {
    "00000": [LEFT, RIGHT],  # both predictions on their truth: 2 TP
    "00010": [LEFT, FAR],  # the right truth far from every prediction: 1 TP, 1 miss
    "00020": None,  # no ground truth: not scored, counted
    "00030": [],  # empty ground truth: scored, no truth lanes, 2 predictions
}
STANDARD = {"truth": 4, "tp": 3, "predicted": 6, "scored": 3, "no_truth": 1}


@pytest.fixture
def kit() -> ModuleType:
    """This module: the tests read its lines, constants and writers through it (test
    modules cannot import a conftest under pytest's importlib mode)."""
    return sys.modules[__name__]


@pytest.fixture
def make_clip() -> Callable[..., Path]:
    """``make_clip(folder, truth=STANDARD_TRUTH) -> folder``: a clip with both ego lanes."""

    def make(folder: Path, truth: dict[str, list[Line] | None] | None = None) -> Path:
        maps = ridge_maps()
        for name, lanes in (STANDARD_TRUTH if truth is None else truth).items():
            write_frame(folder, name, maps, lanes)
        return folder

    return make
