"""The numpy drawing, spline and matching give OpenCV's pixels and SciPy's numbers.

Hypothesis draws random integer polylines (lane widths 16/30 px at 800 px scaled to the
maps used, CULane's 30 px at 1640 x 590, end points on and off the image), random
assignment matrices (many with ties) and random lanes; each is compared exactly with the
installed OpenCV or SciPy (300 examples each here; the backends were first held to 5000
random polylines, 20000 matrices and 1500 lanes, docs/EVALUATION.md). The first frames of
the CULane sample are then scored with both backends.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.interpolate import splev, splprep
from scipy.optimize import linear_sum_assignment

from pyroneld import Tracker, _metric_backend
from pyroneld._assignment import linear_sum_assignment as numpy_assignment
from pyroneld._raster import polyline_mask
from pyroneld._spline import interpolating_spline
from pyroneld.clip import ClipReader
from pyroneld.culane_f1 import CulaneF1
from pyroneld.image_lanes import map_to_image
from pyroneld.metrics import LaneMetric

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


@settings(max_examples=300, deadline=None)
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


@settings(max_examples=300, deadline=None)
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


# Found by hypothesis on 24 Dec 2026: a Givens rotation's (ww / piv) ** 2 through the C
# library's pow came out one ulp off the product Fortran computes, and so did the samples.
_POW_ULP_LANE = np.array(
    [[820, 540], [820, 530], [820, 510], [820, 500], [820, 410], [820, 400], [823, 330]],
    dtype=np.float64,
)


@settings(max_examples=300, deadline=None)
@given(lanes())
@example(lane=_POW_ULP_LANE)
def test_the_numpy_spline_is_scipys_bit_for_bit(lane: np.ndarray) -> None:
    degree = min(3, lane.shape[0] - 1)
    samples = 5 * (lane.shape[0] - 1) + 1
    tck, _ = splprep([lane[:, 0], lane[:, 1]], s=0, k=degree)
    expected = np.asarray(splev(np.linspace(0.0, 1.0, samples), tck)).T
    np.testing.assert_array_equal(interpolating_spline(lane, degree, samples), expected)


#: Frames of the CULane sample scored with both backends (the first of its 90: every kind of
#: frame the metrics meet there, far lanes and empty truth included, in a few seconds).
SAMPLE_FRAMES = 24


def _score_sample(sample_dir: Path) -> tuple:
    """CULane F1 of every lane and the papers' metric of the ego pair, RONELDv2 on the first
    SAMPLE_FRAMES frames: the counts and every matched IoU, compared exactly."""
    tracker = Tracker(preset="roneldv2")
    f1 = CulaneF1()
    active = LaneMetric()
    for k, item in enumerate(ClipReader(sample_dir)):
        if k == SAMPLE_FRAMES:
            break
        res = tracker.update(item.maps)
        cam = item.frame.camera_size
        every = [np.asarray(lane.polyline(), np.float64) for lane in res.lanes]
        f1.add_frame(map_to_image(every, map_size=item.map_size, image_size=cam), item.frame.lanes)
        ego = [np.asarray(x.polyline(), np.float64) for x in (res.left, res.right) if x is not None]
        active.add_frame(item.frame.lanes, ego, camera_size=cam, map_size=item.map_size)
    ious = tuple(active.accuracy(t) for t in (0.3, 0.4, 0.5))
    precs = tuple(active.precision(t) for t in (0.3, 0.4, 0.5))
    return (f1.tp, f1.fp, f1.fn), ious, precs


@pytest.mark.sample
def test_the_sample_scores_the_same_with_both_backends(
    sample_dir: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(_metric_backend.BACKEND_ENV, raising=False)
    assert _metric_backend.backend() == "reference"
    reference = _score_sample(sample_dir)
    assert reference[0][0] > 0  # lanes were matched: the comparison is not of empty scores
    monkeypatch.setenv(_metric_backend.BACKEND_ENV, "numpy")
    assert _metric_backend.backend() == "numpy"
    assert _score_sample(sample_dir) == reference
