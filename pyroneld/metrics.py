"""The papers' active-lane metric: lane IoU, one-to-one matching, accuracy and precision.

Spec section 4. Ground truth (camera pixels, scaled to the map and rounded to the nearest
pixel) and predictions (map pixels, rounded) are drawn as open polylines with OpenCV's
default 8-connected lines (OpenCV when installed, else numpy drawing the same pixels:
:mod:`pyroneld._metric_backend`) on masks of the probability map's size, truth
``round(16 * W / 800)`` px wide and predictions ``round(30 * W / 800)`` px wide. Each
(truth, prediction) pair gets the IoU of its two masks; truth and predictions are matched
one to one so that the summed IoU is largest (Hungarian method); a truth lane is a true
positive at threshold ``t`` when its matched IoU exceeds ``t``.

A dataset run feeds every frame to a :class:`LaneMetric`, which keeps each truth lane's
matched IoU so that any threshold can be read off afterwards; metrics from worker
processes are combined with :meth:`LaneMetric.merge`.

CULane's benchmark metric (F1 over all lanes at 1640 x 590) lives in
:mod:`pyroneld.culane_f1` and is re-exported here: :func:`culane_f1`, :class:`CulaneF1`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from pyroneld._metric_backend import assign, draw_polyline
from pyroneld.culane_f1 import CulaneF1, FrameF1, culane_f1, culane_frame_f1
from pyroneld.culane_f1 import _as_lane as _as_points  # one check of an (N, 2) lane
from pyroneld.image_size import ImageSize

__all__ = [
    "CURVE_THRESHOLDS",
    "PREDICTION_WIDTH_AT_REFERENCE",
    "REFERENCE_MAP_WIDTH",
    "REPORT_THRESHOLDS",
    "TRUTH_WIDTH_AT_REFERENCE",
    "CulaneF1",
    "FrameF1",
    "FrameResult",
    "LaneMetric",
    "culane_f1",
    "culane_frame_f1",
    "iou_matrix",
    "lane_mask",
    "line_widths",
    "match_lanes",
    "score_frame",
    "truth_to_map",
]

#: Map width at which the papers' lane widths are given: SCNN's 800x288 network input, on
#: which the CULane evaluation draws lanes 30 px wide (Pan et al., AAAI 2018; spec section 4).
REFERENCE_MAP_WIDTH = 800
#: Ground-truth line width at :data:`REFERENCE_MAP_WIDTH` (spec section 4).
TRUTH_WIDTH_AT_REFERENCE = 16
#: Predicted line width at :data:`REFERENCE_MAP_WIDTH` (spec section 4).
PREDICTION_WIDTH_AT_REFERENCE = 30
#: IoU thresholds the papers report (spec section 4).
REPORT_THRESHOLDS: tuple[float, ...] = (0.3, 0.4, 0.5)
#: The accuracy curve of spec section 4: 0.3 to 0.5 in steps of 0.01 (21 thresholds).
CURVE_THRESHOLDS: tuple[float, ...] = tuple(round(0.3 + 0.01 * i, 2) for i in range(21))

FloatArray = npt.NDArray[np.float64]
Lane = npt.ArrayLike


def _round_half_up(value: float) -> int:
    """Round to the nearest integer, halves away from zero for positive values."""
    return int(math.floor(value + 0.5))


def line_widths(map_width: int) -> tuple[int, int]:
    """Line widths for a map of the given width.

    Parameters
    ----------
    map_width : int
        The probability map's width W in pixels.

    Returns
    -------
    tuple of int
        ``(truth, prediction)`` widths, ``round(16 W / 800)`` and ``round(30 W / 800)``,
        at least 1 px (20 and 37 px at W = 976).
    """
    if map_width <= 0:
        raise ValueError(f"map width must be positive, got {map_width}")
    truth = _round_half_up(TRUTH_WIDTH_AT_REFERENCE * map_width / REFERENCE_MAP_WIDTH)
    prediction = _round_half_up(PREDICTION_WIDTH_AT_REFERENCE * map_width / REFERENCE_MAP_WIDTH)
    return max(truth, 1), max(prediction, 1)


def _check_size(size: ImageSize, what: str) -> None:
    """Check that an image size is positive."""
    if size.width <= 0 or size.height <= 0:
        raise ValueError(f"{what} must be positive, got {size.width}x{size.height}")


def truth_to_map(
    lanes: Sequence[Lane], *, camera_size: ImageSize, map_size: ImageSize
) -> list[FloatArray]:
    """Scale ground-truth lanes from camera to map pixels.

    Parameters
    ----------
    lanes : sequence of array-like
        Lanes as (N, 2) arrays of (x, y) camera pixels.
    camera_size, map_size : ImageSize
        The camera frame's and the probability map's sizes.

    Returns
    -------
    list of numpy.ndarray
        The lanes as (N, 2) float arrays of (x, y) map pixels, ``x * W_map / W_camera``
        and ``y * H_map / H_camera`` (rounding happens when the lane is drawn).
    """
    _check_size(camera_size, "camera size")
    _check_size(map_size, "map size")
    scale = np.array(
        [map_size.width / camera_size.width, map_size.height / camera_size.height],
        dtype=np.float64,
    )
    return [_as_points(lane, f"truth lane {i}") * scale for i, lane in enumerate(lanes)]


def lane_mask(points: Lane, map_size: ImageSize, width: int) -> npt.NDArray[np.bool_]:
    """Draw a lane as an open polyline on an empty mask.

    Parameters
    ----------
    points : array-like
        (N, 2) (x, y) map pixels, rounded to the nearest pixel before drawing.
    map_size : ImageSize
        The mask's size.
    width : int
        Line width in pixels (OpenCV thickness).

    Returns
    -------
    numpy.ndarray
        (H, W) bool mask. A lane of fewer than two points draws nothing (OpenCV's
        ``polylines`` draws no segment for it).
    """
    _check_size(map_size, "map size")
    vertices = _as_points(points, "lane")
    if vertices.shape[0] < 2:
        return np.zeros((map_size.height, map_size.width), dtype=np.bool_)
    pixels = np.rint(vertices).astype(np.int32)
    return np.array(draw_polyline(pixels, (map_size.width, map_size.height), int(width)))


def iou_matrix(
    truth: Sequence[Lane], predictions: Sequence[Lane], map_size: ImageSize
) -> FloatArray:
    """IoU of every (truth, prediction) pair of lanes drawn at map resolution.

    Parameters
    ----------
    truth : sequence of array-like
        Ground-truth lanes, (N, 2) (x, y) map pixels (see :func:`truth_to_map`).
    predictions : sequence of array-like
        Predicted lanes, (N, 2) (x, y) map pixels.
    map_size : ImageSize
        The probability map's size; it sets the masks and the line widths.

    Returns
    -------
    numpy.ndarray
        (len(truth), len(predictions)) float64 IoUs in [0, 1] (0 when both masks are empty).
    """
    truth_width, prediction_width = line_widths(map_size.width)
    truth_masks = [lane_mask(lane, map_size, truth_width) for lane in truth]
    prediction_masks = [lane_mask(lane, map_size, prediction_width) for lane in predictions]
    ious = np.zeros((len(truth_masks), len(prediction_masks)), dtype=np.float64)
    for i, truth_mask in enumerate(truth_masks):
        for j, prediction_mask in enumerate(prediction_masks):
            union = np.count_nonzero(truth_mask | prediction_mask)
            if union:
                ious[i, j] = np.count_nonzero(truth_mask & prediction_mask) / union
    return ious


def match_lanes(ious: npt.ArrayLike) -> FloatArray:
    """Match truth to predictions one to one, maximising the summed IoU.

    Parameters
    ----------
    ious : array-like
        (T, P) IoU matrix (see :func:`iou_matrix`).

    Returns
    -------
    numpy.ndarray
        (T,) float64: each truth lane's IoU with its matched prediction, 0 when it is left
        unmatched (more truth lanes than predictions).
    """
    matrix = np.asarray(ious, dtype=np.float64)
    if matrix.ndim != 2:
        raise ValueError(f"IoU matrix must be 2-D, got shape {matrix.shape}")
    matched = np.zeros(matrix.shape[0], dtype=np.float64)
    if matrix.size:
        rows, cols = assign(matrix, maximize=True)
        matched[rows] = matrix[rows, cols]
    return matched


@dataclass(frozen=True, eq=False)
class FrameResult:
    """One scored frame.

    Attributes
    ----------
    matched_iou : numpy.ndarray
        (T,) each truth lane's matched IoU (0 when unmatched).
    num_predicted : int
        Number of predicted lanes in the frame.
    """

    matched_iou: FloatArray
    num_predicted: int

    def true_positives(self, threshold: float) -> int:
        """Truth lanes whose matched IoU exceeds ``threshold`` (strictly)."""
        return int(np.count_nonzero(self.matched_iou > threshold))


def score_frame(
    truth: Sequence[Lane],
    predictions: Sequence[Lane],
    *,
    camera_size: ImageSize,
    map_size: ImageSize,
) -> FrameResult:
    """Score one frame that has ground truth.

    Parameters
    ----------
    truth : sequence of array-like
        Ground-truth lanes, (N, 2) (x, y) camera pixels (as read from ``.lines.txt``).
    predictions : sequence of array-like
        Predicted lanes, (N, 2) (x, y) map pixels (e.g. ``lane.polyline()``).
    camera_size, map_size : ImageSize
        The camera frame's and the probability map's sizes.

    Returns
    -------
    FrameResult
        The truth lanes' matched IoUs and the number of predictions.
    """
    truth_map = truth_to_map(truth, camera_size=camera_size, map_size=map_size)
    prediction_points = [
        _as_points(lane, f"predicted lane {i}") for i, lane in enumerate(predictions)
    ]
    ious = iou_matrix(truth_map, prediction_points, map_size)
    return FrameResult(matched_iou=match_lanes(ious), num_predicted=len(prediction_points))


def _ratio(numerator: int, denominator: int) -> float:
    """``numerator / denominator``, NaN when the denominator is 0."""
    return numerator / denominator if denominator else math.nan


@dataclass
class LaneMetric:
    """Accumulates matched IoUs over a dataset; read accuracy and precision at any threshold.

    Attributes
    ----------
    matched_ious : list of float
        Every scored truth lane's matched IoU (0 when unmatched), in the order added.
    num_predicted : int
        Predicted lanes in scored frames.
    num_frames : int
        Frames scored (those with ground truth, including empty ground truth).
    num_skipped : int
        Frames skipped because they have no ground truth (no ``.lines.txt``).

    Examples
    --------
    >>> metric = LaneMetric()
    >>> metric.add_result(FrameResult(np.array([0.45, 0.2]), num_predicted=3))
    >>> metric.accuracy(0.3), metric.precision(0.4)
    (0.5, 0.3333333333333333)
    """

    matched_ious: list[float] = field(default_factory=list)
    num_predicted: int = 0
    num_frames: int = 0
    num_skipped: int = 0

    def add_frame(
        self,
        truth: Sequence[Lane] | None,
        predictions: Sequence[Lane],
        *,
        camera_size: ImageSize,
        map_size: ImageSize,
    ) -> FrameResult | None:
        """Score a frame and add it; a frame without ground truth is skipped and counted.

        Parameters
        ----------
        truth : sequence of array-like or None
            Ground-truth lanes in camera pixels, or None for a frame without ground truth.
        predictions : sequence of array-like
            Predicted lanes in map pixels.
        camera_size, map_size : ImageSize
            The camera frame's and the probability map's sizes.

        Returns
        -------
        FrameResult or None
            The frame's score, None when it was skipped.
        """
        if truth is None:
            self.num_skipped += 1
            return None
        result = score_frame(truth, predictions, camera_size=camera_size, map_size=map_size)
        self.add_result(result)
        return result

    def add_result(self, result: FrameResult) -> None:
        """Add a frame already scored with :func:`score_frame`."""
        self.matched_ious.extend(float(iou) for iou in result.matched_iou)
        self.num_predicted += result.num_predicted
        self.num_frames += 1

    def merge(self, other: LaneMetric) -> None:
        """Add another metric's frames to this one (e.g. from a worker process)."""
        self.matched_ious.extend(other.matched_ious)
        self.num_predicted += other.num_predicted
        self.num_frames += other.num_frames
        self.num_skipped += other.num_skipped

    @classmethod
    def merged(cls, parts: Iterable[LaneMetric]) -> LaneMetric:
        """A new metric holding the frames of all ``parts``."""
        total = cls()
        for part in parts:
            total.merge(part)
        return total

    @property
    def num_truth(self) -> int:
        """Truth lanes in scored frames."""
        return len(self.matched_ious)

    def true_positives(self, threshold: float) -> int:
        """Truth lanes whose matched IoU exceeds ``threshold`` (strictly)."""
        return int(np.count_nonzero(np.asarray(self.matched_ious, dtype=np.float64) > threshold))

    def accuracy(self, threshold: float) -> float:
        """True positives / truth lanes at ``threshold`` (NaN without truth lanes)."""
        return _ratio(self.true_positives(threshold), self.num_truth)

    def precision(self, threshold: float) -> float:
        """True positives / predicted lanes at ``threshold`` (NaN without predictions)."""
        return _ratio(self.true_positives(threshold), self.num_predicted)

    def accuracy_curve(self, thresholds: Sequence[float] = CURVE_THRESHOLDS) -> FloatArray:
        """Accuracy at each threshold (default: 0.3 to 0.5 in steps of 0.01)."""
        return np.array([self.accuracy(t) for t in thresholds], dtype=np.float64)

    def precision_curve(self, thresholds: Sequence[float] = CURVE_THRESHOLDS) -> FloatArray:
        """Precision at each threshold (default: 0.3 to 0.5 in steps of 0.01)."""
        return np.array([self.precision(t) for t in thresholds], dtype=np.float64)
