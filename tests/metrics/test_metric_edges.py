"""Edges of the papers' metric (spec section 4) that decide a count: strictly above the IoU
threshold per frame, the rounded line widths at W = 976, NaN for an empty ratio."""

from __future__ import annotations

import math

import numpy as np

from pyroneld.metrics import FrameResult, LaneMetric, line_widths


def test_a_frame_counts_a_lane_only_strictly_above_the_threshold() -> None:
    frame = FrameResult(np.array([0.3, 0.5]), num_predicted=2)
    assert frame.true_positives(0.3) == 1
    assert frame.true_positives(0.5) == 0
    assert frame.true_positives(0.29) == 2


def test_line_widths_are_rounded_not_truncated() -> None:
    # 16 * 976 / 800 = 19.52 -> 20 and 30 * 976 / 800 = 36.6 -> 37 (spec section 4)
    assert line_widths(976) == (20, 37)


def test_an_empty_metric_has_no_accuracy() -> None:
    assert math.isnan(LaneMetric().accuracy(0.5))
