"""One frame of a lane-output detector as the LDW's tracker takes it (lanes-in input)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pyroneld import Result, Tracker
from pyroneld.detections import DetectedFrame
from pyroneld.lanes_in import detector_lanes


@dataclass(frozen=True)
class LaneInput:
    """One frame of a lane-output detector, ready for ``Tracker.update_lanes``: lanes as
    (N, 2) (x, y) pixels of the ``width`` x ``height`` frame, rows increasing, and their CULane
    slots (None: the detector gives none, ego lanes are then chosen by position)."""

    lanes: tuple[NDArray[np.float64], ...]
    slots: tuple[int | None, ...] | None
    width: int
    height: int

    @classmethod
    def from_detected(cls, frame: DetectedFrame, width: int, height: int) -> LaneInput:
        """What the detector wrote, made acceptable to the tracker
        (:func:`pyroneld.lanes_in.detector_lanes`)."""
        lanes, slots = detector_lanes(frame.lanes, frame.slots, width=width, height=height)
        hinted = tuple(slots) if any(s is not None for s in slots) else None
        return cls(tuple(lanes), hinted, int(width), int(height))

    def track(self, tracker: Tracker) -> Result:
        """This frame through ``tracker``'s lanes-in entry (``Tracker.update_lanes``)."""
        return tracker.update_lanes(
            self.lanes, width=self.width, height=self.height, slots=self.slots
        )
