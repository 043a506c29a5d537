"""CULane's F1 metric (pyroneld.culane_f1): hand-worked cases, properties, an oracle.

Hand-worked geometry: ``cv2.line`` with thickness 30 between integer points covers, on a row
crossed by a vertical segment at column x, the columns x - 15 .. x + 15 (31 px), and adds
round caps of radius 15 at the ends. Two long vertical lanes ``s`` columns apart therefore
overlap on 31 - s of 31 + s columns in every row between their caps: IoU close to
(31 - s) / (31 + s).
"""

from __future__ import annotations

import sys

import cv2
import numpy as np
import pytest
from scipy.interpolate import splev, splprep
from scipy.optimize import linear_sum_assignment

from pyroneld import metrics
from pyroneld.culane_f1 import (
    CULANE_F1_IMAGE_SIZE,
    CulaneF1,
    culane_f1,
    culane_frame_f1,
    culane_ious,
    draw_lane,
    spline_lane,
)

TOP, BOTTOM = 60.0, 560.0


def vertical(x: float, top: float = TOP, bottom: float = BOTTOM, n: int = 11) -> np.ndarray:
    """A straight vertical lane at column x, n points bottom to top."""
    ys = np.linspace(bottom, top, n)
    return np.column_stack([np.full(n, float(x)), ys])


def band_iou(shift: int) -> float:
    """IoU of two 31-px bands ``shift`` columns apart (caps left out)."""
    return max(31 - shift, 0) / (31 + shift)


# ---------------------------------------------------------------- interpolation and drawing


def test_two_points_interpolate_to_a_straight_line_in_five_steps() -> None:
    samples = spline_lane([[100.0, 500.0], [150.0, 300.0]])
    expected = np.column_stack([np.linspace(100, 150, 6), np.linspace(500, 300, 6)])
    np.testing.assert_allclose(samples, expected, atol=1e-9)


def test_evenly_spaced_collinear_points_are_hit_every_fifth_sample() -> None:
    points = np.column_stack([np.linspace(200, 400, 7), np.linspace(580, 280, 7)])
    samples = spline_lane(points)
    assert samples.shape == (5 * 6 + 1, 2)
    np.testing.assert_allclose(samples[::5], points, atol=1e-6)


def test_the_cubic_spline_passes_through_the_end_points_of_a_curve() -> None:
    ys = np.linspace(590, 250, 9)
    points = np.column_stack([800 + 0.002 * (590 - ys) ** 2, ys])
    samples = spline_lane(points)
    np.testing.assert_allclose(samples[[0, -1]], points[[0, -1]], atol=1e-6)
    assert samples.shape == (41, 2)


def test_a_30_px_line_covers_15_px_each_side_of_its_centre() -> None:
    mask = draw_lane(spline_lane(vertical(400)))
    assert mask.shape == (590, 1640)
    row = mask[300]
    assert np.flatnonzero(row).tolist() == list(range(385, 416))
    # round caps: the end points' discs reach 15 rows beyond them
    assert mask[int(BOTTOM) + 15, 400] and not mask[int(BOTTOM) + 17, 400]


def test_drawing_matches_cv2_line_segment_by_segment() -> None:
    # the evaluators call cv2.line per pair of consecutive samples
    rng = np.random.default_rng(3)
    for _ in range(60):
        n = int(rng.integers(2, 60))
        xs = np.linspace(rng.uniform(-100, 1740), rng.uniform(-100, 1740), n) + rng.normal(0, 20, n)
        samples = np.column_stack([xs, np.linspace(600, rng.uniform(100, 500), n)])
        expected = np.zeros((590, 1640), dtype=np.uint8)
        for a, b in zip(samples[:-1].astype(np.int32), samples[1:].astype(np.int32), strict=True):
            cv2.line(expected, (int(a[0]), int(a[1])), (int(b[0]), int(b[1])), 1, 30)
        assert np.array_equal(draw_lane(samples), expected > 0)


def test_samples_are_truncated_not_rounded() -> None:
    a = draw_lane([[400.9, 100.0], [400.9, 500.0]])
    b = draw_lane([[400.0, 100.0], [400.0, 500.0]])
    assert np.array_equal(a, b)


# ---------------------------------------------------------------- IoU: properties


def test_a_lane_against_itself_has_iou_one() -> None:
    lane = np.column_stack([np.linspace(300, 700, 12), np.linspace(590, 260, 12)])
    assert culane_ious([lane], [lane])[0, 0] == pytest.approx(1.0)


@pytest.mark.parametrize("shift", [2, 5, 10, 20])
def test_shifted_lanes_have_the_iou_of_their_overlapping_bands(shift: int) -> None:
    iou = culane_ious([vertical(400)], [vertical(400 + shift)])[0, 0]
    # the caps add the same area to both lanes: a few per cent at most
    assert iou == pytest.approx(band_iou(shift), abs=0.02)


@pytest.mark.parametrize("shift", [1, 3, 7, 12, 25])
def test_integer_shifts_match_the_shifted_mask(shift: int) -> None:
    # drawing between integer points commutes with integer translation
    lane = np.column_stack([np.linspace(500, 900, 9), np.linspace(580, 270, 9)]).round()
    mask = draw_lane(spline_lane(lane))
    moved = np.roll(mask, shift, axis=1)
    inter = np.count_nonzero(mask & moved)
    union = np.count_nonzero(mask | moved)
    iou = culane_ious([lane], [lane + [shift, 0]])[0, 0]
    assert iou == pytest.approx(inter / union, abs=1e-12)


def test_a_lane_shifted_by_its_width_scores_about_zero() -> None:
    assert culane_ious([vertical(400)], [vertical(430)])[0, 0] < 0.05
    # 32 px apart the bands and the caps (radius 15) are disjoint, even where OpenCV's
    # rounding at a segment joint widens a line by a pixel
    assert culane_ious([vertical(400)], [vertical(432)])[0, 0] == 0.0


def test_lanes_outside_the_image_have_iou_zero() -> None:
    outside = vertical(-500)
    assert culane_ious([outside], [outside])[0, 0] == 0.0


def test_iou_is_symmetric() -> None:
    a = np.column_stack([np.linspace(300, 650, 8), np.linspace(590, 300, 8)])
    b = np.column_stack([np.linspace(320, 640, 6), np.linspace(580, 320, 6)])
    assert culane_ious([a], [b])[0, 0] == pytest.approx(culane_ious([b], [a])[0, 0])


# ---------------------------------------------------------------- counts, hand-worked


def test_one_hit_one_miss_one_false_lane() -> None:
    frame = culane_frame_f1([vertical(400), vertical(1200)], [vertical(405), vertical(800)])
    assert (frame.tp, frame.fp, frame.fn) == (1, 1, 1)
    assert frame.pred_iou[0] == pytest.approx(band_iou(5), abs=0.02)
    score = culane_f1([[vertical(400), vertical(1200)]], [[vertical(405), vertical(800)]])
    assert (score.precision, score.recall, score.f1) == (0.5, 0.5, 0.5)


def test_counts_are_summed_over_frames_before_the_ratios() -> None:
    frames_pred = [[vertical(300), vertical(900)], [vertical(1500)]]
    frames_truth = [[vertical(300), vertical(900)], [vertical(300), vertical(900)]]
    score = culane_f1(frames_pred, frames_truth)
    assert (score.tp, score.fp, score.fn) == (2, 1, 2)
    assert score.precision == pytest.approx(2 / 3)
    assert score.recall == pytest.approx(2 / 4)
    assert score.f1 == pytest.approx(4 / 7)
    assert [(f.tp, f.fp, f.fn) for f in score.frames] == [(2, 0, 0), (0, 1, 2)]


def test_the_threshold_is_strict_and_adjustable() -> None:
    pred, truth = vertical(400), vertical(409)  # IoU about 22/40 = 0.55
    iou = culane_ious([pred], [truth])[0, 0]
    assert 0.5 < iou < 0.6
    assert culane_f1([[pred]], [[truth]]).tp == 1
    assert culane_f1([[pred]], [[truth]], iou_threshold=iou).tp == 0
    assert culane_f1([[pred]], [[truth]], iou_threshold=0.6).tp == 0


def test_a_wider_line_forgives_a_larger_offset() -> None:
    pred, truth = vertical(400), vertical(420)
    assert culane_f1([[pred]], [[truth]]).tp == 0
    assert culane_f1([[pred]], [[truth]], width=90).tp == 1  # about 71 / 111 = 0.64


def test_a_smaller_image_clips_the_lanes() -> None:
    inside, outside = vertical(100, top=60, bottom=200), vertical(700, top=60, bottom=200)
    assert culane_f1([[outside]], [[outside]], image_size=(640, 360)).tp == 0
    assert culane_f1([[inside]], [[inside]], image_size=(640, 360)).tp == 1


# ---------------------------------------------------------------- empty sets


def test_no_predictions_makes_every_truth_a_false_negative() -> None:
    score = culane_f1([[]], [[vertical(300), vertical(900)]])
    assert (score.tp, score.fp, score.fn) == (0, 0, 2)
    assert (score.precision, score.recall, score.f1) == (0.0, 0.0, 0.0)


def test_no_truth_makes_every_prediction_a_false_positive() -> None:
    score = culane_f1([[vertical(300), vertical(900), vertical(1200)]], [[]])
    assert (score.tp, score.fp, score.fn) == (0, 3, 0)
    assert score.f1 == 0.0


def test_both_empty_counts_nothing() -> None:
    score = culane_f1([[], []], [[], []])
    assert (score.tp, score.fp, score.fn, score.num_frames) == (0, 0, 0, 2)
    assert score.f1 == 0.0


def test_a_frame_without_truth_is_counted_not_scored() -> None:
    score = culane_f1([[vertical(300)], [vertical(300)]], [None, [vertical(300)]])
    assert (score.tp, score.fp, score.fn) == (1, 0, 0)
    assert (score.num_frames, score.num_skipped) == (1, 1)


def test_lanes_of_fewer_than_two_distinct_points_are_not_scored() -> None:
    dot = np.array([[500.0, 400.0]])
    repeated = np.array([[500.0, 400.0], [500.0, 400.0]])
    frame = culane_frame_f1([dot, vertical(300), repeated], [vertical(300), np.zeros((0, 2))])
    assert (frame.tp, frame.fp, frame.fn) == (1, 0, 0)
    assert frame.pred_index == (1,) and frame.truth_index == (0,)


def test_repeated_points_inside_a_lane_are_dropped_before_the_fit() -> None:
    lane = vertical(300)
    doubled = np.repeat(lane, 2, axis=0)
    assert culane_ious([doubled], [lane])[0, 0] == pytest.approx(1.0)


# ---------------------------------------------------------------- one-to-one assignment


def test_two_predictions_on_one_truth_give_one_hit_and_one_false_positive() -> None:
    frame = culane_frame_f1([vertical(400), vertical(402)], [vertical(401)])
    assert (frame.tp, frame.fp, frame.fn) == (1, 1, 0)
    assert np.count_nonzero(frame.pred_iou) == 1


def test_one_prediction_between_two_truths_hits_at_most_one() -> None:
    frame = culane_frame_f1([vertical(404)], [vertical(400), vertical(408)])
    assert (frame.tp, frame.fp, frame.fn) == (1, 0, 1)


def test_assignment_maximises_the_summed_iou_not_the_best_pair() -> None:
    # truths at 400 and 410; A at 403 is nearest truth 400, B at 396 only fits truth 400.
    # Greedy (best pair first) would take A-400 and leave B-410 (IoU < 0.5): one hit.
    # The Hungarian method takes A-410 + B-400 (larger sum): two hits.
    truths = [vertical(400), vertical(410)]
    preds = [vertical(403), vertical(396)]
    frame = culane_frame_f1(preds, truths)
    assert np.unravel_index(np.argmax(frame.ious), frame.ious.shape) == (0, 0)
    assert frame.ious[1, 1] < 0.5
    assert frame.ious[0, 1] + frame.ious[1, 0] > frame.ious[0, 0] + frame.ious[1, 1]
    assert (frame.tp, frame.fp, frame.fn) == (2, 0, 0)


# ---------------------------------------------------------------- an oracle


def _reference_frame(pred: list, anno: list, width: int = 30) -> tuple[int, int, int, np.ndarray]:
    """The published evaluator, step by step (lucastabelini/LaneATT utils/culane_metric.py,
    ``culane_metric`` with ``official=True``; Turoad/CLRNet clrnet/utils/culane_metric.py is
    the same): spline each lane with splprep(s=0, k=min(3, n-1)) sampled at (n-1)*5+1 evenly
    spaced parameters, cast to int32, cv2.line each consecutive pair on a 590x1640x3 image,
    IoU of the > 0 masks, linear_sum_assignment(1 - ious), TP where the IoU > 0.5."""
    if len(pred) == 0:
        return 0, 0, len(anno), np.zeros((0, len(anno)))
    if len(anno) == 0:
        return 0, len(pred), 0, np.zeros((len(pred), 0))

    def sampled(points: np.ndarray) -> np.ndarray:
        tck, u = splprep([points[:, 0], points[:, 1]], s=0, k=min(3, len(points) - 1))
        return np.array(splev(np.linspace(0.0, 1.0, (len(u) - 1) * 5 + 1), tck)).T

    def image(points: np.ndarray) -> np.ndarray:
        canvas = np.zeros((590, 1640, 3), dtype=np.uint8)
        corners = sampled(points).astype(np.int32)
        for a, b in zip(corners[:-1], corners[1:], strict=True):
            cv2.line(
                canvas, tuple(int(v) for v in a), tuple(int(v) for v in b), (255, 255, 255), width
            )
        return canvas > 0

    pi, ai = [image(p) for p in pred], [image(a) for a in anno]
    with np.errstate(invalid="ignore"):
        ious = np.array([[(x & y).sum() / (x | y).sum() for y in ai] for x in pi])
    # two lanes wholly outside the image: 0 / 0 here, IoU 0 in pyroneld (its docstring)
    ious = np.nan_to_num(ious, nan=0.0)
    rows, cols = linear_sum_assignment(1 - ious)
    tp = int((ious[rows, cols] > 0.5).sum())
    return tp, len(pred) - tp, len(anno) - tp, ious


def _random_lane(rng: np.random.Generator) -> np.ndarray:
    """A CULane-like lane: rows every 10 or 20 px from near the bottom up, a smooth curve."""
    step = float(rng.choice([10.0, 20.0]))
    n = int(rng.integers(2, 30))
    bottom = 589.0 - step * int(rng.integers(0, 5))
    ys = bottom - step * np.arange(n)
    ys = ys[ys > 200]
    x0 = rng.uniform(-200, 1840)
    slope = rng.uniform(-3.0, 3.0)
    bend = rng.uniform(-0.004, 0.004)
    xs = x0 + slope * (bottom - ys) + bend * (bottom - ys) ** 2
    return np.column_stack([xs, ys]) if ys.size >= 2 else np.array([[x0, 589.0], [x0, 400.0]])


def _jittered(lane: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    return lane + np.column_stack(
        [rng.normal(0, 8, len(lane)) + rng.normal(0, 10), np.zeros(len(lane))]
    )


def test_agrees_with_a_transcription_of_the_published_evaluator() -> None:
    rng = np.random.default_rng(20260)
    totals = np.zeros(3, dtype=int)
    reference_totals = np.zeros(3, dtype=int)
    for _ in range(30):
        truth = [_random_lane(rng) for _ in range(int(rng.integers(0, 5)))]
        pred = [_jittered(lane, rng) for lane in truth if rng.random() < 0.8]
        pred += [_random_lane(rng) for _ in range(int(rng.integers(0, 2)))]
        frame = culane_frame_f1(pred, truth)
        tp, fp, fn, ious = _reference_frame(pred, truth)
        assert (frame.tp, frame.fp, frame.fn) == (tp, fp, fn)
        np.testing.assert_allclose(frame.ious, ious, atol=1e-12)
        totals += (frame.tp, frame.fp, frame.fn)
        reference_totals += (tp, fp, fn)
    assert totals.tolist() == reference_totals.tolist()
    assert totals[0] > 10 and totals[1] > 0 and totals[2] > 0  # the cases were mixed


# ---------------------------------------------------------------- the accumulator


def test_merging_runs_adds_their_frames() -> None:
    a = culane_f1([[vertical(300)]], [[vertical(300)]])
    b = culane_f1([[]], [[vertical(300)]])
    merged = CulaneF1.merged([a, b])
    assert (merged.tp, merged.fp, merged.fn, merged.num_frames) == (1, 0, 1, 2)
    with pytest.raises(ValueError, match="cannot merge"):
        a.merge(CulaneF1(width=20))


def test_as_dict_holds_counts_ratios_and_settings() -> None:
    data = culane_f1([[vertical(300)]], [[vertical(300)]]).as_dict()
    assert data["tp"] == 1 and data["f1"] == 1.0
    assert data["width"] == 30 and data["iou_threshold"] == 0.5
    assert data["image_size"] == list(CULANE_F1_IMAGE_SIZE)


def test_pyroneld_metrics_re_exports_it() -> None:
    assert metrics.culane_f1 is culane_f1
    assert metrics.CulaneF1 is CulaneF1


# ---------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    ("lane", "message"),
    [
        (np.array([[1.0, np.nan], [2.0, 3.0]]), "non-finite"),
        (np.array([1.0, 2.0, 3.0]), r"\(N, 2\)"),
        (np.zeros((3, 3)), r"\(N, 2\)"),
        (vertical(300) + 1j, "expected real numbers, got complex"),
        (vertical(300).astype(str), "expected real numbers"),
        ([[1.0, 2.0], [3.0, None]], "expected real numbers, got None"),
    ],
)
def test_a_malformed_lane_is_a_clear_error(lane: np.ndarray, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        culane_f1([[lane]], [[vertical(300)]])
    with pytest.raises(ValueError, match="truth lane 1"):
        culane_f1([[vertical(300)]], [[vertical(300), lane]])


def test_frame_counts_must_agree() -> None:
    with pytest.raises(ValueError, match="2 frames of predictions but 1"):
        culane_f1([[], []], [[]])


@pytest.mark.parametrize(
    "options",
    [{"width": 0}, {"width": 2.5}, {"iou_threshold": 1.0}, {"iou_threshold": -0.1},
     {"image_size": (0, 590)}, {"image_size": (1640,)}],
)  # fmt: skip
def test_bad_options_are_rejected(options: dict) -> None:
    with pytest.raises(ValueError):
        culane_f1([[]], [[]], **options)


def test_without_opencv_the_numpy_path_scores_the_same(monkeypatch: pytest.MonkeyPatch) -> None:
    expected = culane_f1([[vertical(300)]], [[vertical(300), vertical(900)]]).as_dict()
    # None in sys.modules makes any import of cv2 fail, as when it is not installed.
    monkeypatch.setitem(sys.modules, "cv2", None)
    assert culane_f1([[vertical(300)]], [[vertical(300), vertical(900)]]).as_dict() == expected
