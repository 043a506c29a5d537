"""CULane's benchmark metric: F1 of every lane, drawn 30 px wide at 1640 x 590.

This is the metric the lane-detection literature reports on CULane (SCNN's
``lane_evaluation`` and the Python evaluators that UFLD, LaneATT and CLRNet ship), computed
as those Python evaluators compute it:

1. Lanes with fewer than two points are dropped (the evaluators' loader does so).
2. Each lane is interpolated by a parametric spline through its points (SciPy ``splprep``
   with ``s=0`` and degree ``min(3, N - 1)``), sampled at ``5 (N - 1) + 1`` parameter values
   evenly spaced in [0, 1] (five samples per gap between points).
3. The samples are truncated to integers and joined by ``cv2.line`` segments ``width`` px
   thick (30 by default) on an empty image of the frame's size (1640 x 590 on CULane);
   one ``cv2.polylines`` call draws the same pixels.
4. Every (prediction, truth) pair gets the IoU of its two masks; predictions and truths
   are matched one to one so that the summed IoU is largest (Hungarian method); a matched
   pair whose IoU exceeds the threshold (0.5) is a true positive. Unmatched or weaker
   predictions are false positives, unmatched or weaker truths false negatives.
5. Precision, recall and F1 come from the true / false positives and false negatives summed
   over all frames; all three are 0 when there is no true positive (as the evaluators
   report them).

Two cases where the evaluators would fail are given a defined result: repeated
consecutive points (the spline cannot be fitted through them) are dropped before the fit,
and a pair of lanes that both lie wholly outside the image has IoU 0.

Drawing, interpolation and matching use OpenCV and SciPy when they are installed (the
``metrics`` extra) and otherwise numpy versions that give the same pixels, samples and
assignments (:mod:`pyroneld._metric_backend`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from pyroneld._metric_backend import assign, draw_polyline, spline_samples
from pyroneld.real_numbers import real_array

__all__ = [
    "CULANE_F1_IMAGE_SIZE",
    "CULANE_F1_IOU_THRESHOLD",
    "CULANE_F1_SAMPLES_PER_SEGMENT",
    "CULANE_F1_WIDTH",
    "CulaneF1",
    "FrameF1",
    "culane_f1",
    "culane_frame_f1",
    "culane_ious",
    "draw_lane",
    "spline_lane",
]

#: Lane width in pixels at which lanes are drawn (CULane evaluation: ``-w 30``).
CULANE_F1_WIDTH = 30
#: IoU a matched pair must exceed to count as a true positive (CULane evaluation: ``-t 0.5``).
CULANE_F1_IOU_THRESHOLD = 0.5
#: Image (width, height) in pixels on which lanes are drawn (CULane frames: 1640 x 590).
CULANE_F1_IMAGE_SIZE: tuple[int, int] = (1640, 590)
#: Spline samples per gap between consecutive points (the evaluators' ``interp(..., n=5)``).
CULANE_F1_SAMPLES_PER_SEGMENT = 5
#: Fewest points a lane needs to be scored (the evaluators' loader drops shorter lanes).
MIN_LANE_POINTS = 2
#: Largest spline degree (cubic).
MAX_SPLINE_DEGREE = 3

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
LaneLike = npt.ArrayLike

#: Pixel coordinates must fit OpenCV's 32-bit points.
_INT32_LIMIT = 2.0**31


def _check_image_size(image_size: Sequence[int]) -> tuple[int, int]:
    if len(image_size) != 2:
        raise ValueError(f"image size must be (width, height), got {image_size!r}")
    width, height = int(image_size[0]), int(image_size[1])
    if width <= 0 or height <= 0:
        raise ValueError(f"image size must be positive, got {width}x{height}")
    return width, height


def _check_options(width: int, iou_threshold: float) -> None:
    if int(width) != width or width < 1:
        raise ValueError(f"lane width must be a positive whole number of pixels, got {width}")
    if not 0.0 <= iou_threshold < 1.0:
        raise ValueError(f"IoU threshold must be in [0, 1), got {iou_threshold}")


def _as_lane(lane: LaneLike, what: str) -> FloatArray:
    """An (N, 2) float64 array of finite (x, y); raises ValueError naming ``what``."""
    points = real_array(lane, what)
    if points.size == 0:
        return np.zeros((0, 2), dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 2:
        raise ValueError(f"{what}: expected an (N, 2) array of (x, y), got shape {points.shape}")
    if not np.all(np.isfinite(points)):
        raise ValueError(f"{what}: has a non-finite coordinate")
    return points


def _distinct_points(points: FloatArray) -> FloatArray:
    """``points`` without points equal to the one before them."""
    if points.shape[0] < 2:
        return points
    keep = np.ones(points.shape[0], dtype=bool)
    keep[1:] = np.any(points[1:] != points[:-1], axis=1)
    return points[keep]


def spline_lane(
    points: LaneLike, samples_per_segment: int = CULANE_F1_SAMPLES_PER_SEGMENT
) -> FloatArray:
    """Interpolate a lane as the CULane evaluators do.

    Parameters
    ----------
    points : array-like
        (N, 2) (x, y) image pixels, N >= 2, in the lane's order (repeated consecutive
        points are dropped first).
    samples_per_segment : int, optional
        Samples per gap between consecutive points (5).

    Returns
    -------
    numpy.ndarray
        (samples_per_segment * (N - 1) + 1, 2) float64 points on the interpolating spline
        of degree ``min(3, N - 1)`` (SciPy ``splprep``, ``s=0``), parameter evenly spaced in
        [0, 1]; the first and last are the lane's end points.

    Raises
    ------
    ValueError
        Fewer than two distinct points, a non-finite value, or a fit SciPy rejects.
    """
    lane = _distinct_points(_as_lane(points, "lane"))
    if lane.shape[0] < MIN_LANE_POINTS:
        raise ValueError(f"lane: needs at least {MIN_LANE_POINTS} distinct points")
    if samples_per_segment < 1:
        raise ValueError(f"samples per segment must be at least 1, got {samples_per_segment}")
    degree = min(MAX_SPLINE_DEGREE, lane.shape[0] - 1)
    try:
        return spline_samples(lane, degree, (lane.shape[0] - 1) * samples_per_segment + 1)
    except (ValueError, TypeError, np.linalg.LinAlgError, ZeroDivisionError) as error:
        raise ValueError(f"lane: the spline fit failed ({error})") from None


def draw_lane(
    samples: LaneLike,
    image_size: Sequence[int] = CULANE_F1_IMAGE_SIZE,
    width: int = CULANE_F1_WIDTH,
) -> BoolArray:
    """Draw an interpolated lane as the evaluators do: thick lines between integer points.

    Parameters
    ----------
    samples : array-like
        (M, 2) (x, y) image pixels (as from :func:`spline_lane`), truncated towards zero.
    image_size : (int, int), optional
        The mask's (width, height) (1640 x 590).
    width : int, optional
        Line thickness in pixels (30).

    Returns
    -------
    numpy.ndarray
        (height, width) bool mask; a single point draws nothing.
    """
    image_width, image_height = _check_image_size(image_size)
    points = _as_lane(samples, "lane samples")
    if np.any(np.abs(points) >= _INT32_LIMIT):
        raise ValueError("lane samples: a coordinate does not fit a 32-bit pixel index")
    corners = points.astype(np.int32)  # truncation towards zero, as the evaluators do
    if corners.shape[0] < 2:
        return np.zeros((image_height, image_width), dtype=np.bool_)
    # one open polyline draws the same pixels as the evaluators' cv2.line per segment
    # (each segment a thick line with round ends; tests compare the two), in one call
    return np.asarray(draw_polyline(corners, (image_width, image_height), int(width)))


def culane_ious(
    preds: Sequence[LaneLike],
    truths: Sequence[LaneLike],
    *,
    width: int = CULANE_F1_WIDTH,
    image_size: Sequence[int] = CULANE_F1_IMAGE_SIZE,
) -> FloatArray:
    """IoU of every (prediction, truth) pair, each lane splined and drawn ``width`` px wide.

    Parameters
    ----------
    preds, truths : sequence of array-like
        Lanes as (N, 2) (x, y) image pixels, each with at least two distinct points.
    width : int, optional
        Line thickness (30).
    image_size : (int, int), optional
        (width, height) of the image (1640 x 590).

    Returns
    -------
    numpy.ndarray
        (len(preds), len(truths)) float64 IoUs in [0, 1].
    """
    pred_masks = [_Mask(draw_lane(spline_lane(lane), image_size, width)) for lane in preds]
    truth_masks = [_Mask(draw_lane(spline_lane(lane), image_size, width)) for lane in truths]
    ious = np.zeros((len(pred_masks), len(truth_masks)), dtype=np.float64)
    for i, pred_mask in enumerate(pred_masks):
        for j, truth_mask in enumerate(truth_masks):
            ious[i, j] = pred_mask.iou(truth_mask)
    return ious


class _Mask:
    """A drawn lane with its pixel count and the rows it covers, for fast pairwise IoU."""

    def __init__(self, mask: BoolArray) -> None:
        self.mask = mask
        rows = np.flatnonzero(mask.any(axis=1))
        self.count = int(np.count_nonzero(mask))
        self.first = int(rows[0]) if rows.size else 0
        self.stop = int(rows[-1]) + 1 if rows.size else 0

    def iou(self, other: _Mask) -> float:
        """|A & B| / |A | B|, counting the intersection only on the rows both cover."""
        first, stop = max(self.first, other.first), min(self.stop, other.stop)
        inter = 0
        if first < stop:
            inter = int(np.count_nonzero(self.mask[first:stop] & other.mask[first:stop]))
        union = self.count + other.count - inter
        return inter / union if union else 0.0


@dataclass(frozen=True, eq=False)
class FrameF1:
    """One scored frame.

    Attributes
    ----------
    tp, fp, fn : int
        True positives, false positives, false negatives.
    ious : numpy.ndarray
        (P, T) IoU of every scored prediction with every scored truth lane.
    pred_iou : numpy.ndarray
        (P,) each scored prediction's IoU with its matched truth lane (0 when unmatched).
    pred_index, truth_index : tuple of int
        Positions in the caller's lists of the lanes scored (those with two distinct points
        or more); rows and columns of ``ious`` follow them.
    """

    tp: int
    fp: int
    fn: int
    ious: FloatArray
    pred_iou: FloatArray
    pred_index: tuple[int, ...]
    truth_index: tuple[int, ...]


def _scored(lanes: Sequence[LaneLike], what: str) -> tuple[list[FloatArray], tuple[int, ...]]:
    """The lanes with at least two distinct points, and their positions."""
    kept: list[FloatArray] = []
    index: list[int] = []
    for i, lane in enumerate(lanes):
        points = _distinct_points(_as_lane(lane, f"{what} {i}"))
        if points.shape[0] >= MIN_LANE_POINTS:
            kept.append(points)
            index.append(i)
    return kept, tuple(index)


def culane_frame_f1(
    preds: Sequence[LaneLike],
    truths: Sequence[LaneLike],
    *,
    width: int = CULANE_F1_WIDTH,
    iou_threshold: float = CULANE_F1_IOU_THRESHOLD,
    image_size: Sequence[int] = CULANE_F1_IMAGE_SIZE,
) -> FrameF1:
    """Score one frame with CULane's metric (see the module docstring).

    Parameters
    ----------
    preds, truths : sequence of array-like
        The frame's predicted and ground-truth lanes, (N, 2) (x, y) image pixels.
    width : int, optional
        Line thickness (30).
    iou_threshold : float, optional
        A matched pair is a true positive when its IoU exceeds this (0.5).
    image_size : (int, int), optional
        (width, height) of the image (1640 x 590).

    Returns
    -------
    FrameF1
        The counts, the IoU matrix and each prediction's matched IoU.
    """
    _check_options(width, iou_threshold)
    _check_image_size(image_size)
    pred_lanes, pred_index = _scored(preds, "predicted lane")
    truth_lanes, truth_index = _scored(truths, "truth lane")
    pred_iou = np.zeros(len(pred_lanes), dtype=np.float64)
    if not pred_lanes or not truth_lanes:
        return FrameF1(
            tp=0,
            fp=len(pred_lanes),
            fn=len(truth_lanes),
            ious=np.zeros((len(pred_lanes), len(truth_lanes)), dtype=np.float64),
            pred_iou=pred_iou,
            pred_index=pred_index,
            truth_index=truth_index,
        )
    ious = culane_ious(pred_lanes, truth_lanes, width=width, image_size=image_size)
    rows, cols = assign(1.0 - ious)
    pred_iou[rows] = ious[rows, cols]
    tp = int(np.count_nonzero(ious[rows, cols] > iou_threshold))
    return FrameF1(
        tp=tp,
        fp=len(pred_lanes) - tp,
        fn=len(truth_lanes) - tp,
        ious=ious,
        pred_iou=pred_iou,
        pred_index=pred_index,
        truth_index=truth_index,
    )


@dataclass
class CulaneF1:
    """CULane F1 over a set of frames; frames can be added one at a time and runs merged.

    Attributes
    ----------
    width : int
        Line thickness used (30).
    iou_threshold : float
        True-positive IoU threshold used (0.5).
    image_size : (int, int)
        Image (width, height) used (1640 x 590).
    frames : list of FrameF1
        Every scored frame, in the order added.
    num_skipped : int
        Frames skipped because they have no ground truth.

    Examples
    --------
    >>> lane = [[800.0, 590.0], [760.0, 400.0], [740.0, 300.0]]
    >>> score = culane_f1([[lane]], [[lane]])
    >>> score.tp, score.fp, score.fn, score.f1
    (1, 0, 0, 1.0)
    """

    width: int = CULANE_F1_WIDTH
    iou_threshold: float = CULANE_F1_IOU_THRESHOLD
    image_size: tuple[int, int] = CULANE_F1_IMAGE_SIZE
    frames: list[FrameF1] = field(default_factory=list)
    num_skipped: int = 0

    def __post_init__(self) -> None:
        _check_options(self.width, self.iou_threshold)
        self.image_size = _check_image_size(self.image_size)

    def add_frame(
        self, preds: Sequence[LaneLike], truths: Sequence[LaneLike] | None
    ) -> FrameF1 | None:
        """Score a frame and add it; a frame without ground truth (None) is counted, not scored."""
        if truths is None:
            self.num_skipped += 1
            return None
        frame = culane_frame_f1(
            preds,
            truths,
            width=self.width,
            iou_threshold=self.iou_threshold,
            image_size=self.image_size,
        )
        self.frames.append(frame)
        return frame

    def _same_settings(self, other: CulaneF1) -> None:
        mine = (self.width, self.iou_threshold, tuple(self.image_size))
        theirs = (other.width, other.iou_threshold, tuple(other.image_size))
        if mine != theirs:
            raise ValueError(f"cannot merge CULane F1 scored with {theirs} into one with {mine}")

    def merge(self, other: CulaneF1) -> None:
        """Add another run's frames (same settings) to this one."""
        self._same_settings(other)
        self.frames.extend(other.frames)
        self.num_skipped += other.num_skipped

    @classmethod
    def merged(cls, parts: Iterable[CulaneF1], **settings: Any) -> CulaneF1:
        """A new score holding the frames of all ``parts`` (``settings`` as for the class)."""
        total = cls(**settings)
        for part in parts:
            total.merge(part)
        return total

    @property
    def num_frames(self) -> int:
        """Frames scored."""
        return len(self.frames)

    @property
    def tp(self) -> int:
        """True positives over all frames."""
        return sum(frame.tp for frame in self.frames)

    @property
    def fp(self) -> int:
        """False positives over all frames."""
        return sum(frame.fp for frame in self.frames)

    @property
    def fn(self) -> int:
        """False negatives over all frames."""
        return sum(frame.fn for frame in self.frames)

    @property
    def precision(self) -> float:
        """TP / (TP + FP); 0 without a true positive."""
        tp = self.tp
        return tp / (tp + self.fp) if tp else 0.0

    @property
    def recall(self) -> float:
        """TP / (TP + FN); 0 without a true positive."""
        tp = self.tp
        return tp / (tp + self.fn) if tp else 0.0

    @property
    def f1(self) -> float:
        """Harmonic mean of precision and recall; 0 without a true positive."""
        precision, recall = self.precision, self.recall
        if not precision + recall > 0.0:
            return 0.0
        value = 2.0 * precision * recall / (precision + recall)
        return value if math.isfinite(value) else 0.0

    def as_dict(self) -> dict[str, Any]:
        """Counts, ratios and settings, JSON-friendly."""
        return {
            "tp": self.tp,
            "fp": self.fp,
            "fn": self.fn,
            "precision": self.precision,
            "recall": self.recall,
            "f1": self.f1,
            "frames_scored": self.num_frames,
            "frames_no_truth": self.num_skipped,
            "width": self.width,
            "iou_threshold": self.iou_threshold,
            "image_size": list(self.image_size),
        }


def culane_f1(
    preds: Sequence[Sequence[LaneLike]],
    truths: Sequence[Sequence[LaneLike] | None],
    *,
    width: int = CULANE_F1_WIDTH,
    iou_threshold: float = CULANE_F1_IOU_THRESHOLD,
    image_size: Sequence[int] = CULANE_F1_IMAGE_SIZE,
) -> CulaneF1:
    """CULane's F1 over frames: per frame a list of predicted and of ground-truth lanes.

    Parameters
    ----------
    preds : sequence of sequence of array-like
        Per frame, the predicted lanes, each (N, 2) (x, y) image pixels.
    truths : sequence of (sequence of array-like or None)
        Per frame, the ground-truth lanes in the same pixels; None for a frame without
        ground truth (counted in ``num_skipped``, not scored).
    width : int, optional
        Line thickness in pixels (30).
    iou_threshold : float, optional
        True-positive IoU threshold (0.5; a pair counts when its IoU exceeds it).
    image_size : (int, int), optional
        (width, height) of the image lanes are drawn on (1640 x 590).

    Returns
    -------
    CulaneF1
        ``.tp``, ``.fp``, ``.fn``, ``.precision``, ``.recall``, ``.f1`` and ``.frames``.

    Raises
    ------
    ValueError
        Different numbers of frames, a lane that is not (N, 2) finite values, bad options.
    """
    if len(preds) != len(truths):
        raise ValueError(f"{len(preds)} frames of predictions but {len(truths)} of ground truth")
    score = CulaneF1(
        width=width, iou_threshold=iou_threshold, image_size=_check_image_size(image_size)
    )
    for frame_preds, frame_truths in zip(preds, truths, strict=True):
        score.add_frame(frame_preds, frame_truths)
    return score
