"""The numpy drawing, spline and matching give OpenCV's pixels and SciPy's numbers.

Hypothesis draws random integer polylines (lane widths 16/30 px at 800 px scaled to the
maps used, CULane's 30 px at 1640 x 590, end points on and off the image), random
assignment matrices (many with ties) and random lanes; each is compared exactly with the
installed OpenCV or SciPy. The CULane sample is then scored with both backends.
"""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import splev, splprep
from scipy.optimize import linear_sum_assignment

from pyroneld import _metric_backend
from pyroneld._assignment import linear_sum_assignment as numpy_assignment
from pyroneld._raster import polyline_mask
from pyroneld._spline import interpolating_spline
from pyroneld.cli import main

#: (width, height) of the masks drawn: SCNN's 800 x 288 map, the 976 x 352 map, CULane.
SIZES = ((800, 288), (976, 352), (1640, 590))
#: Thicknesses used: round(16 W / 800) and round(30 W / 800) at those widths, 1, and 2.
THICKNESSES = (1, 2, 16, 20, 30, 37, 62)


@st.composite
def polylines(draw: st.DrawFn) -> tuple[np.ndarray, tuple[int, int], int]:
    width, height = draw(st.sampled_from(SIZES))
    margin = draw(st.sampled_from((0, 80, 400)))
    n = draw(st.integers(2, 8))
    xs = draw(st.lists(st.integers(-margin, width - 1 + margin), min_size=n, max_size=n))
    ys = draw(st.lists(st.integers(-margin, height - 1 + margin), min_size=n, max_size=n))
    return np.array([xs, ys], dtype=np.int32).T, (width, height), draw(st.sampled_from(THICKNESSES))


@settings(max_examples=1500, deadline=None)
@given(polylines())
def test_the_numpy_rasteriser_draws_opencvs_pixels(case: tuple) -> None:
    points, (width, height), thickness = case
    expected = np.zeros((height, width), dtype=np.uint8)
    cv2.polylines(
        expected, [points.reshape(-1, 1, 2)], isClosed=False, color=1, thickness=thickness
    )
    np.testing.assert_array_equal(polyline_mask(points, (width, height), thickness), expected > 0)


@st.composite
def cost_matrices(draw: st.DrawFn) -> np.ndarray:
    rows, cols = draw(st.integers(1, 10)), draw(st.integers(1, 10))
    values = st.one_of(
        st.sampled_from((0.0, 0.25, 1 / 3, 0.5, 1.0)),  # ties
        st.floats(0.0, 1.0, allow_nan=False),
    )
    cells = draw(st.lists(values, min_size=rows * cols, max_size=rows * cols))
    return np.array(cells, dtype=np.float64).reshape(rows, cols)


@settings(max_examples=1500, deadline=None)
@given(cost_matrices(), st.booleans())
def test_the_numpy_assignment_is_scipys_even_with_ties(matrix: np.ndarray, maximize: bool) -> None:
    expected = linear_sum_assignment(matrix, maximize=maximize)
    got = numpy_assignment(matrix, maximize=maximize)
    np.testing.assert_array_equal(got[0], expected[0])
    np.testing.assert_array_equal(got[1], expected[1])


@st.composite
def lanes(draw: st.DrawFn) -> np.ndarray:
    rows = draw(st.lists(st.integers(0, 59), min_size=2, max_size=40, unique=True))
    ys = 590.0 - 10.0 * np.sort(np.array(rows, dtype=np.float64))
    steps = draw(st.lists(st.floats(-30, 30), min_size=len(ys), max_size=len(ys)))
    xs = 820.0 + np.cumsum(steps)
    if draw(st.booleans()):
        xs = np.round(xs)
    return np.stack([xs, ys], axis=1)


@settings(max_examples=800, deadline=None)
@given(lanes())
def test_the_numpy_spline_is_scipys_bit_for_bit(lane: np.ndarray) -> None:
    degree = min(3, lane.shape[0] - 1)
    samples = 5 * (lane.shape[0] - 1) + 1
    tck, _ = splprep([lane[:, 0], lane[:, 1]], s=0, k=degree)
    expected = np.asarray(splev(np.linspace(0.0, 1.0, samples), tck)).T
    np.testing.assert_array_equal(interpolating_spline(lane, degree, samples), expected)


def _eval_sample(sample_dir: Path, out: Path) -> dict:
    """Both metrics of the raw output and the tracker on the sample, as ``pyroneld eval``."""
    args = ["--methods", "original,roneldv2", "--metric", "active,culane-f1"]
    assert (
        main(["eval", str(sample_dir), "--out", str(out), "--no-progress", "--jobs", "1", *args])
        == 0
    )
    results = json.loads((out / "results.json").read_text())
    return {m["label"]: (m["culane_f1"], m["accuracy"], m["precision"]) for m in results["methods"]}


@pytest.mark.sample
def test_the_sample_scores_the_same_with_both_backends(
    sample_dir: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(_metric_backend.BACKEND_ENV, raising=False)
    assert _metric_backend.backend() == "reference"
    reference = _eval_sample(sample_dir, tmp_path / "reference")
    monkeypatch.setenv(_metric_backend.BACKEND_ENV, "numpy")
    assert _metric_backend.backend() == "numpy"
    assert _eval_sample(sample_dir, tmp_path / "numpy") == reference
