"""Tests of the active-lane metric (spec section 4) on hand-made lanes.

The hand-computed answers use full-height vertical lanes, whose masks are plain column
bands. OpenCV draws a line of thickness t as a band of 2 * round(t / 2) + 1 pixels
(half-width round(t / 2) either side of the centre pixel): at W = 976 the truth
(thickness 20) covers x - 10 .. x + 10 (21 columns) and a prediction (thickness 37)
covers x - 19 .. x + 19 (39 columns); ``test_band_widths`` checks this first. Two bands
overlapping by k columns then have IoU k / (21 + 39 - k).
"""

from __future__ import annotations

import math
import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import numpy.typing as npt
import pytest

from pyroneld.culane import ImageSize
from pyroneld.metrics import (
    CURVE_THRESHOLDS,
    FrameResult,
    LaneMetric,
    iou_matrix,
    lane_mask,
    line_widths,
    match_lanes,
    score_frame,
    truth_to_map,
)

MAP = ImageSize(width=976, height=60)
TRUTH_BAND = 21  # columns covered by a truth lane at W = 976 (thickness 20)
PREDICTION_BAND = 39  # columns covered by a prediction at W = 976 (thickness 37)
# Vertical lanes reach past the top and bottom so every row is a full band (no line caps).
OVERHANG = 50


def vertical(x: float, height: int = MAP.height) -> npt.NDArray[np.float64]:
    """A lane along column ``x`` from above the map's top to below its bottom."""
    return np.array([[x, height + OVERHANG], [x, -OVERHANG]], dtype=np.float64)


Points = npt.NDArray[np.float64]
FrameCase = tuple[list[Points] | None, list[Points]]  # (truth or None, predictions)


def band_iou(overlap: int) -> float:
    """IoU of a truth band and a prediction band that share ``overlap`` columns."""
    return overlap / (TRUTH_BAND + PREDICTION_BAND - overlap)


def test_line_widths_follow_the_spec() -> None:
    # round(16 * 976 / 800) = round(19.52) = 20, round(30 * 976 / 800) = round(36.6) = 37
    assert line_widths(976) == (20, 37)
    assert line_widths(800) == (16, 30)
    # round(16 * 100 / 800) = 2, round(30 * 100 / 800) = round(3.75) = 4
    assert line_widths(100) == (2, 4)
    with pytest.raises(ValueError, match="map width must be positive"):
        line_widths(0)


def test_band_widths() -> None:
    truth_width, prediction_width = line_widths(MAP.width)
    truth = lane_mask(vertical(100), MAP, truth_width)
    prediction = lane_mask(vertical(100), MAP, prediction_width)
    assert truth.shape == (MAP.height, MAP.width)
    for mask, band in ((truth, TRUTH_BAND), (prediction, PREDICTION_BAND)):
        half = band // 2
        expected = np.zeros(MAP.width, dtype=bool)
        expected[100 - half : 100 + half + 1] = True
        assert np.array_equal(mask, np.broadcast_to(expected, mask.shape))


def test_identical_lane_scores_the_ratio_of_the_widths() -> None:
    ious = iou_matrix([vertical(300)], [vertical(300)], MAP)
    assert ious.shape == (1, 1)
    assert ious[0, 0] == pytest.approx(TRUTH_BAND / PREDICTION_BAND)  # 21 / 39 = 0.538


def test_disjoint_lanes_score_zero() -> None:
    ious = iou_matrix([vertical(100)], [vertical(400)], MAP)
    assert ious[0, 0] == 0.0


def test_partial_overlap() -> None:
    # truth 90..110, prediction at 118 covers 99..137: 12 shared columns, IoU 12/48
    ious = iou_matrix([vertical(100)], [vertical(118)], MAP)
    assert ious[0, 0] == pytest.approx(band_iou(12)) == pytest.approx(0.25)


def test_lane_points_are_rounded_to_the_nearest_pixel() -> None:
    ious = iou_matrix([vertical(100.4)], [vertical(99.6)], MAP)
    assert ious[0, 0] == pytest.approx(TRUTH_BAND / PREDICTION_BAND)


def test_lane_of_one_point_draws_nothing() -> None:
    assert not lane_mask(np.array([[10.0, 10.0]]), MAP, 20).any()
    assert iou_matrix([np.array([[10.0, 10.0]])], [vertical(10)], MAP)[0, 0] == 0.0


def test_bad_lane_shape_is_rejected() -> None:
    with pytest.raises(ValueError, match=r"expected an \(N, 2\) array"):
        iou_matrix([np.zeros((3, 3))], [vertical(10)], MAP)
    with pytest.raises(ValueError, match="non-finite"):
        iou_matrix([vertical(10)], [np.array([[np.nan, 1.0], [2.0, 3.0]])], MAP)


def test_matching_maximises_summed_iou_not_greedy() -> None:
    # T0 at 100 (90..110), T1 at 130 (120..140); P0 at 113 (94..132), P1 at 80 (61..99).
    # T0-P0 share 17 columns (IoU 17/43 = 0.395, the largest entry), T0-P1 10 (10/50),
    # T1-P0 13 (13/47), T1-P1 none. Greedy takes T0-P0 and leaves T1 with P1 (sum 0.395);
    # the best one-to-one matching is T0-P1 + T1-P0 (sum 0.477).
    ious = iou_matrix([vertical(100), vertical(130)], [vertical(113), vertical(80)], MAP)
    expected = np.array([[band_iou(17), band_iou(10)], [band_iou(13), 0.0]])
    np.testing.assert_allclose(ious, expected)
    np.testing.assert_allclose(match_lanes(ious), [band_iou(10), band_iou(13)])


def test_matching_of_a_hand_made_matrix() -> None:
    np.testing.assert_allclose(match_lanes([[0.9, 0.8], [0.7, 0.0]]), [0.8, 0.7])
    # more truth than predictions: the unmatched truth lane scores 0
    np.testing.assert_allclose(match_lanes([[0.2], [0.6], [0.1]]), [0.0, 0.6, 0.0])
    # more predictions than truth lanes
    np.testing.assert_allclose(match_lanes([[0.1, 0.5, 0.3]]), [0.5])
    assert match_lanes(np.zeros((2, 0))).tolist() == [0.0, 0.0]
    assert match_lanes(np.zeros((0, 3))).shape == (0,)


def test_threshold_must_be_exceeded() -> None:
    # truth 90..110, prediction at 110 covers 91..129: 20 shared columns, IoU 20/40 = 0.5
    result = score_frame([vertical(100)], [vertical(110)], camera_size=MAP, map_size=MAP)
    assert result.matched_iou[0] == pytest.approx(0.5)
    metric = LaneMetric()
    metric.add_result(result)
    assert metric.accuracy(0.5) == 0.0
    assert metric.accuracy(0.49) == 1.0
    exact = LaneMetric()
    exact.add_result(FrameResult(np.array([0.3, 0.4]), num_predicted=2))
    assert exact.true_positives(0.3) == 1
    assert exact.true_positives(0.4) == 0


def test_truth_is_scaled_from_camera_to_map_pixels() -> None:
    camera = ImageSize(width=1640, height=590)
    lane_map = ImageSize(width=976, height=351)
    truth = np.array([[820.0, 700.0], [820.0, -100.0]])
    scaled = truth_to_map([truth], camera_size=camera, map_size=lane_map)
    np.testing.assert_allclose(scaled[0], [[488.0, 700 * 351 / 590], [488.0, -100 * 351 / 590]])
    # camera x 820.7 is map x 488.4166..., drawn at 488; 821.3 is 488.77..., drawn at 489
    for camera_x, map_x in ((820.7, 488), (821.3, 489)):
        lane = np.array([[camera_x, 700.0], [camera_x, -100.0]])
        result = score_frame([lane], [vertical(map_x, 351)], camera_size=camera, map_size=lane_map)
        assert result.matched_iou[0] == pytest.approx(TRUTH_BAND / PREDICTION_BAND)


def test_precision_counts_extra_predictions() -> None:
    metric = LaneMetric()
    metric.add_frame(
        [vertical(100), vertical(600)],
        [vertical(100), vertical(350), vertical(800)],
        camera_size=MAP,
        map_size=MAP,
    )
    assert metric.num_truth == 2
    assert metric.num_predicted == 3
    # only the lane at 100 is found (IoU 21/39 > 0.5); the one at 600 is matched to a
    # prediction it does not touch
    for threshold in (0.3, 0.4, 0.5):
        assert metric.accuracy(threshold) == 0.5
        assert metric.precision(threshold) == pytest.approx(1 / 3)
    assert metric.accuracy(0.55) == 0.0


def test_frames_without_ground_truth_are_skipped_and_counted() -> None:
    metric = LaneMetric()
    assert metric.add_frame(None, [vertical(100)], camera_size=MAP, map_size=MAP) is None
    assert (metric.num_skipped, metric.num_frames, metric.num_predicted) == (1, 0, 0)
    assert math.isnan(metric.accuracy(0.3))
    assert math.isnan(metric.precision(0.3))
    # an empty lines.txt is ground truth with no lanes: its predictions are false positives
    result = metric.add_frame([], [vertical(100)], camera_size=MAP, map_size=MAP)
    assert result is not None and result.matched_iou.shape == (0,)
    assert (metric.num_skipped, metric.num_frames, metric.num_predicted) == (1, 1, 1)
    assert metric.precision(0.3) == 0.0


def test_curve_thresholds() -> None:
    assert len(CURVE_THRESHOLDS) == 21
    assert CURVE_THRESHOLDS[0] == 0.3 and CURVE_THRESHOLDS[-1] == 0.5
    assert CURVE_THRESHOLDS[10] == 0.4
    np.testing.assert_allclose(np.diff(CURVE_THRESHOLDS), 0.01)
    metric = LaneMetric()
    metric.add_result(FrameResult(np.array([0.305, 0.45, 0.6, 0.0]), num_predicted=4))
    expected = [sum(iou > t for iou in (0.305, 0.45, 0.6, 0.0)) / 4 for t in CURVE_THRESHOLDS]
    np.testing.assert_allclose(metric.accuracy_curve(), expected)
    np.testing.assert_allclose(metric.precision_curve(), expected)


def _frames(seed: int, count: int) -> list[FrameCase]:
    """Deterministic frames of slanted truth and prediction lanes (or no truth)."""
    rng = np.random.default_rng(seed)
    frames = []
    for index in range(count):

        def lane(x: float) -> npt.NDArray[np.float64]:
            top = x + rng.uniform(-40, 40)
            return np.array([[x, MAP.height - 1.0], [top, rng.uniform(0, 30)]])

        truth = [lane(rng.uniform(50, 900)) for _ in range(rng.integers(0, 3))]
        predictions = [lane(t[0, 0] + rng.uniform(-25, 25)) for t in truth]
        predictions += [lane(rng.uniform(50, 900)) for _ in range(rng.integers(0, 2))]
        frames.append((truth if index % 5 else None, predictions))
    return frames


def _run(frames: list[FrameCase]) -> LaneMetric:
    metric = LaneMetric()
    for truth, predictions in frames:
        metric.add_frame(truth, predictions, camera_size=MAP, map_size=MAP)
    return metric


def test_merge_equals_a_single_run() -> None:
    frames = _frames(seed=7, count=40)
    single = _run(frames)
    assert single.num_skipped == 8 and single.num_frames == 32
    # the frames give a mix of hits and misses, so a lost or doubled part would show
    assert 0 < single.true_positives(0.5) < single.true_positives(0.3) < single.num_truth
    parts = [_run(frames[:13]), _run(frames[13:29]), _run(frames[29:])]
    merged = LaneMetric.merged(parts)
    assert merged == single
    in_place = _run(frames[:13])
    in_place.merge(_run(frames[13:]))
    assert in_place == single
    np.testing.assert_array_equal(merged.accuracy_curve(), single.accuracy_curve())
    np.testing.assert_array_equal(merged.precision_curve(), single.precision_curve())


def test_merge_across_processes_equals_a_single_run() -> None:
    frames = _frames(seed=11, count=20)
    single = _run(frames)
    assert pickle.loads(pickle.dumps(single)) == single
    with ProcessPoolExecutor(max_workers=2) as pool:
        parts = list(pool.map(_run, [frames[:10], frames[10:]]))
    assert LaneMetric.merged(parts) == single
