"""Which of the tracker's ego lanes the LDW measures with, frame by frame.

The tracker reports a lane on each side whenever it has one, also one it only carries over
from earlier frames, and in an intersection also the clutter, crosswalk stripes and lines the
network invents there. A lane is used as a measurement of its marking only when

- the tracker detected it in this frame (``seen``; a carried lane adds nothing new);
- its fit on the road has at least MIN_MARKING_POINTS points;
- its confidence (mean point probability) is at least MIN_LANE_CONFIDENCE and at least
  RELATIVE_CONFIDENCE of the confidence this clip's accepted markings have shown (a network's
  level differs by road and light: 0.95 on the CULane sample, 0.4 on the synthetic night);
- the network's existence output for the lane's map, where it has one (CULane's
  ``.exist.txt``), says the lane exists.

:class:`MeasurementGate` holds the clip's confidence level; ``reset`` it between clips.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ldw_demo.geometry import MarkingFit
from pyroneld import Lane

# Fewest fitted points of a marking that is measured (the synthetic drives' detections have at
# least 3; the CULane sample's 4-10).
MIN_MARKING_POINTS = 3
# Confidence floor (probability): below the synthetic night's 1st percentile (0.27).
MIN_LANE_CONFIDENCE = 0.25
# A lane less confident than this fraction of the clip's level is not measured: on the CULane
# sample the clutter of its intersection scores 0.46-0.77 against 0.95 for its markings; the
# synthetic night's markings flicker down to 0.66 of their median.
RELATIVE_CONFIDENCE = 0.7
# The level follows the accepted markings' confidence with this gain per accepted marking.
LEVEL_GAIN = 0.05


@dataclass
class MeasurementGate:
    """Decides per frame which ego lanes are measurements (see the module docstring)."""

    level: float | None = None

    def reset(self) -> None:
        self.level = None

    def reason(
        self, lane: Lane | None, fit: MarkingFit | None, exist: Sequence[bool] | None
    ) -> str | None:
        """Why ``lane`` (with its ``fit``) is not a measurement, or None when it is."""
        if lane is None or fit is None:
            return "no lane"
        if not (lane.seen and fit.seen):
            return "not detected in this frame"
        if fit.n_points < MIN_MARKING_POINTS:
            return f"{fit.n_points} points"
        if exist is not None and 0 <= lane.map_index < len(exist) and not exist[lane.map_index]:
            return "the network says the lane does not exist"
        conf = float(lane.confidence)
        if conf < MIN_LANE_CONFIDENCE:
            return f"confidence {conf:.2f}"
        if self.level is not None and conf < RELATIVE_CONFIDENCE * self.level:
            return f"confidence {conf:.2f} against the clip's {self.level:.2f}"
        return None

    def select(
        self,
        lanes: tuple[Lane | None, Lane | None],
        fits: tuple[MarkingFit | None, MarkingFit | None],
        exist: Sequence[bool] | None,
    ) -> tuple[MarkingFit | None, MarkingFit | None]:
        """The fits to measure with (None for a side that is not), updating the level."""
        out: list[MarkingFit | None] = []
        for lane, fit in zip(lanes, fits, strict=True):
            if self.reason(lane, fit, exist) is None:
                assert lane is not None
                conf = float(lane.confidence)
                self.level = (
                    conf if self.level is None else self.level + LEVEL_GAIN * (conf - self.level)
                )
                out.append(fit)
            else:
                out.append(None)
        return out[0], out[1]
