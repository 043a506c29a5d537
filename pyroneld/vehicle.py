"""The ego vehicle as the LDW application and the simulator both see it: its front track and its
direction indicator.

The vehicle's reference point is the centre of the front axle on the ground (the origin of
:mod:`pyroneld.camera`'s vehicle frame). The simulator's trajectories live in
:mod:`pyroneld.synth.vehicle`.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

__all__ = ["DEFAULT_TRACK_WIDTH_M", "TurnSignal", "VehicleParams"]

# Front track measured across the outer edges of the front tyres (m): a compact car, e.g. a
# 1.55 m track (tyre centre to centre) with 205 mm tyres gives 1.55 + 0.205 = 1.755 m.
DEFAULT_TRACK_WIDTH_M = 1.755


class TurnSignal(Enum):
    """State of the direction indicator."""

    OFF = "off"
    LEFT = "left"
    RIGHT = "right"


@dataclass(frozen=True)
class VehicleParams:
    """Dimensions of the ego vehicle.

    ``track_width``: distance between the outer edges of the two front tyres (m); the
    distance-to-line of each side is measured from that edge.
    """

    track_width: float = DEFAULT_TRACK_WIDTH_M

    def __post_init__(self) -> None:
        if not 0.5 <= self.track_width <= 3.0:
            raise ValueError(f"track_width must be within 0.5-3.0 m, got {self.track_width}")
