"""A simulated lane-output detector: point lanes in image pixels from a synthetic frame's truth.

Detectors such as UFLD, LaneATT or CLRNet output lanes as points, not probability maps. This
module stands in for one on the synthetic drives: for each of a CULane model's four slots
(far-left, ego-left, ego-right, far-right: the road markings ``FrameTruth.map_markings``
assigns to the maps) it samples the true marking on fixed image rows, bottom to top, and
spoils it the ways such detectors fail:

- position noise: a per-lane offset plus independent per-point noise in x (px, Gaussian),
- dropped lanes: a slot's lane missing from the frame,
- false lanes: a lane where there is no marking, in a free slot (no marking there, or its
  lane dropped), running from the bottom edge towards the horizon on that slot's side of
  the image,
- early-cut tops: the far end of a lane cut off (a random share of its points).

Everything random is drawn from a generator seeded with ``(seed, frame index)``, so a frame's
detections depend on nothing but the seed, the frame and the settings, whatever order frames
are asked for in. Named settings are in :data:`LANE_DETECTOR_LEVELS`.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pyroneld.camera import CameraModel
from pyroneld.detections import CULANE_NUM_SLOTS, DetectedFrame
from pyroneld.synth.scenario import Scenario
from pyroneld.synth.truth import FrameTruth

__all__ = [
    "DEFAULT_ROW_STEP_PX",
    "LANE_DETECTOR_LEVELS",
    "LaneDetectorNoise",
    "SimulatedLaneDetector",
    "scenario_detections",
]

#: Rows between a lane's output points (px): CULane's prediction files sample every 20 rows
#: from the bottom (SCNN ``prob2lines``, UFLD's 18 row anchors).
DEFAULT_ROW_STEP_PX = 20.0
#: Fewest points of an output lane (CULane's evaluators drop shorter lanes).
MIN_LANE_POINTS = 2
#: A false lane starts on the bottom row this far from the centre column, on its slot's side
#: (share of the image width, drawn uniformly) ...
_FALSE_BOTTOM_SPAN = (0.05, 0.5)
#: ... heads for a point at most this far from the centre column (share of the width) ...
_FALSE_TOP_SPREAD = 0.08
#: ... and covers this share of the output rows from the bottom (drawn uniformly).
_FALSE_TOP_SPAN = (0.35, 0.9)
#: Salt that keeps this module's random streams apart from the renderer's (same seed).
_STREAM_SALT = 0x1A4E

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class LaneDetectorNoise:
    """How a simulated lane-output detector spoils the true lanes.

    Attributes
    ----------
    point_sigma_px : float
        Standard deviation of independent x noise per point (px, >= 0).
    lane_sigma_px : float
        Standard deviation of one x offset shared by a lane's points (px, >= 0).
    drop_prob : float
        Probability that a slot's true lane is missing from a frame, in [0, 1].
    false_lane_prob : float
        Probability that a frame with a free slot (no marking there, or its lane dropped)
        holds one false lane in it, in [0, 1].
    cut_top_prob : float
        Probability that a lane's far end is cut, in [0, 1].
    cut_top_max_share : float
        Largest share of a lane's points a cut removes from its top, in [0, 1); at least
        two points always stay.
    """

    point_sigma_px: float = 0.0
    lane_sigma_px: float = 0.0
    drop_prob: float = 0.0
    false_lane_prob: float = 0.0
    cut_top_prob: float = 0.0
    cut_top_max_share: float = 0.0

    def __post_init__(self) -> None:
        for name in ("point_sigma_px", "lane_sigma_px"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be finite and >= 0, got {value}")
        for name in ("drop_prob", "false_lane_prob", "cut_top_prob"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{name} must be in [0, 1], got {value}")
        if not 0.0 <= self.cut_top_max_share < 1.0:
            raise ValueError(f"cut_top_max_share must be in [0, 1), got {self.cut_top_max_share}")


#: Named settings. ``clean``: a good detector on a clear road (1 px jitter, nothing else);
#: ``noisy``: a usable detector on a hard road; ``degraded``: one that fails often.
LANE_DETECTOR_LEVELS: dict[str, LaneDetectorNoise] = {
    "clean": LaneDetectorNoise(point_sigma_px=1.0),
    "noisy": LaneDetectorNoise(
        point_sigma_px=4.0,
        lane_sigma_px=4.0,
        drop_prob=0.1,
        false_lane_prob=0.1,
        cut_top_prob=0.2,
        cut_top_max_share=0.5,
    ),
    "degraded": LaneDetectorNoise(
        point_sigma_px=8.0,
        lane_sigma_px=10.0,
        drop_prob=0.3,
        false_lane_prob=0.3,
        cut_top_prob=0.5,
        cut_top_max_share=0.7,
    ),
}


def _noise_of(level: str | LaneDetectorNoise) -> LaneDetectorNoise:
    if isinstance(level, LaneDetectorNoise):
        return level
    try:
        return LANE_DETECTOR_LEVELS[level]
    except KeyError:
        raise ValueError(
            f"unknown lane detector level {level!r}; choose from {sorted(LANE_DETECTOR_LEVELS)}"
        ) from None


class SimulatedLaneDetector:
    """Point lanes, as a lane-output detector writes them, from synthetic ground truth.

    Parameters
    ----------
    camera : CameraModel
        The camera the truth is given in (its width, height and horizon).
    level : str or LaneDetectorNoise, optional
        A name from :data:`LANE_DETECTOR_LEVELS` (``"clean"``, ``"noisy"``, ``"degraded"``)
        or explicit settings (default ``"noisy"``).
    seed : int, optional
        Seed of the random draws (with each frame's index).
    row_step_px : float, optional
        Rows between output points, from the bottom row up (20 px).

    Examples
    --------
    >>> from pyroneld.synth import make_scenario
    >>> sc = make_scenario("lane_keeping")                    # doctest: +SKIP
    >>> det = SimulatedLaneDetector(sc.camera, "noisy", seed=1)  # doctest: +SKIP
    >>> frame = det.detect(sc.truth(0))                       # doctest: +SKIP
    >>> frame.lanes[0].shape, frame.slots                     # doctest: +SKIP
    ((16, 2), (0, 1, 2, 3))
    """

    def __init__(
        self,
        camera: CameraModel,
        level: str | LaneDetectorNoise = "noisy",
        *,
        seed: int = 0,
        row_step_px: float = DEFAULT_ROW_STEP_PX,
    ) -> None:
        if not (np.isfinite(row_step_px) and row_step_px > 0.0):
            raise ValueError(f"row_step_px must be positive, got {row_step_px}")
        if seed < 0:
            raise ValueError(f"seed must be >= 0, got {seed}")
        self.camera = camera
        self.noise = _noise_of(level)
        self.seed = int(seed)
        self.row_step_px = float(row_step_px)

    @property
    def image_size(self) -> tuple[int, int]:
        """(width, height) of the image the lanes are given in."""
        return int(self.camera.width), int(self.camera.height)

    def _rows(self) -> FloatArray:
        """Output rows, bottom up to the horizon (the bottom row is height - 1)."""
        height = float(self.camera.height)
        top = max(self.camera.horizon_row(), 0.0)
        rows = np.arange(height - 1.0, top, -self.row_step_px)
        return rows.astype(np.float64)

    def _resample(self, lane: FloatArray, rows: FloatArray) -> FloatArray:
        """The lane's x on ``rows`` within its own extent, points inside the image columns."""
        if lane.shape[0] < 2:
            return np.zeros((0, 2), dtype=np.float64)
        order = np.argsort(lane[:, 1])
        ys, xs = lane[order, 1], lane[order, 0]
        inside = (rows >= ys[0]) & (rows <= ys[-1])
        return np.column_stack([np.interp(rows[inside], ys, xs), rows[inside]])

    def _spoil(self, points: FloatArray, rng: np.random.Generator) -> FloatArray:
        noise = self.noise
        n = points.shape[0]
        out = points.copy()
        out[:, 0] += rng.normal(0.0, noise.lane_sigma_px) if noise.lane_sigma_px > 0 else 0.0
        if noise.point_sigma_px > 0:
            out[:, 0] += rng.normal(0.0, noise.point_sigma_px, size=n)
        if noise.cut_top_prob > 0 and rng.random() < noise.cut_top_prob:
            cut = int(np.floor(rng.random() * noise.cut_top_max_share * n))
            out = out[: max(n - cut, MIN_LANE_POINTS)]
        return out

    def _inside(self, points: FloatArray) -> FloatArray:
        width = float(self.camera.width)
        keep = (points[:, 0] >= 0.0) & (points[:, 0] <= width - 1.0)
        return points[keep]

    def _false_lane(self, slot: int, rows: FloatArray, rng: np.random.Generator) -> FloatArray:
        """A straight false lane on ``slot``'s side: bottom edge towards the horizon."""
        width = float(self.camera.width)
        centre = width / 2.0
        side = -1.0 if slot < CULANE_NUM_SLOTS // 2 else 1.0
        bottom_x = centre + side * rng.uniform(*_FALSE_BOTTOM_SPAN) * width
        top_x = centre + side * rng.uniform(0.0, _FALSE_TOP_SPREAD) * width
        reach = rng.uniform(*_FALSE_TOP_SPAN)
        count = max(int(round(reach * rows.size)), MIN_LANE_POINTS)
        ys = rows[:count]
        share = (rows[0] - ys) / max(rows[0] - rows[-1], 1.0)
        xs = bottom_x + (top_x - bottom_x) * share
        if self.noise.point_sigma_px > 0:
            xs = xs + rng.normal(0.0, self.noise.point_sigma_px, size=ys.size)
        return np.column_stack([xs, ys])

    def detect(self, truth: FrameTruth) -> DetectedFrame:
        """The detector's lanes for one frame.

        Parameters
        ----------
        truth : FrameTruth
            The frame's ground truth (camera pixels).

        Returns
        -------
        DetectedFrame
            Lanes in slot order (slots known), each (N, 2) float64 (x, y) image pixels
            bottom to top on the output rows, N >= 2; named by the frame index.
        """
        rng = np.random.default_rng([_STREAM_SALT, self.seed, int(truth.index)])
        rows = self._rows()
        lanes: list[FloatArray] = []
        slots: list[int | None] = []
        free: list[int] = []
        for slot, marking in enumerate(truth.map_markings):
            # one draw per slot and decision whatever happens, so that changing one
            # probability does not reshuffle the others
            dropped = rng.random() < self.noise.drop_prob
            spoil_rng = np.random.default_rng(rng.integers(0, 2**63))
            if marking is None or dropped:
                free.append(slot)
                continue
            points = self._inside(self._resample(truth.lanes[marking], rows))
            if points.shape[0] < MIN_LANE_POINTS:
                free.append(slot)
                continue
            points = self._inside(self._spoil(points, spoil_rng))
            if points.shape[0] >= MIN_LANE_POINTS:
                lanes.append(points)
                slots.append(slot)
        false_draw = rng.random()
        false_rng = np.random.default_rng(rng.integers(0, 2**63))
        if free and rows.size >= MIN_LANE_POINTS and false_draw < self.noise.false_lane_prob:
            slot = free[int(false_rng.integers(0, len(free)))]
            points = self._inside(self._false_lane(slot, rows, false_rng))
            if points.shape[0] >= MIN_LANE_POINTS:
                at = int(np.searchsorted(np.array(slots, dtype=np.int64), slot))
                lanes.insert(at, points)
                slots.insert(at, slot)
        return DetectedFrame(
            name=str(truth.index),
            lanes=tuple(lanes),
            slots=tuple(slots),
            source=f"simulated lane detector, frame {truth.index}",
        )


def scenario_detections(
    scenario: Scenario,
    level: str | LaneDetectorNoise = "noisy",
    *,
    seed: int | None = None,
    row_step_px: float = DEFAULT_ROW_STEP_PX,
) -> Iterator[tuple[FrameTruth, DetectedFrame]]:
    """Every frame of a scenario with the simulated detector's lanes, in order.

    Parameters
    ----------
    scenario : Scenario
        The drive (only its ground truth is computed, no maps are rendered).
    level : str or LaneDetectorNoise, optional
        As for :class:`SimulatedLaneDetector`.
    seed : int, optional
        The detector's seed (default: the scenario's).
    row_step_px : float, optional
        Rows between output points (20 px).

    Yields
    ------
    (FrameTruth, DetectedFrame)
    """
    detector = SimulatedLaneDetector(
        scenario.camera,
        level,
        seed=scenario.seed if seed is None else seed,
        row_step_px=row_step_px,
    )
    for index in range(scenario.n_frames):
        truth = scenario.truth(index)
        yield truth, detector.detect(truth)
