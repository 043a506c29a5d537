"""Type stubs of the compiled extension ldw_demo._lane_filter (see _lane_filter.pyx)."""

from collections.abc import Callable
from typing import Any

from typing_extensions import disjoint_base

from ldw_demo.geometry import MarkingFit
from ldw_demo.motion import LaneState

@disjoint_base
class LaneFilterCore:
    started: bool
    lane_shift: int
    heading: float
    @property
    def track_width(self) -> float: ...
    @property
    def marking_width(self) -> float: ...
    def __init__(
        self,
        track_width: float,
        marking_width: float,
        constants: dict[str, Any],
        types: tuple[type, type],
        lane_position: Callable[..., Any],
    ) -> None: ...
    def reset(self) -> None: ...
    @property
    def x_state(self) -> list[float]: ...
    @property
    def p_state(self) -> list[list[float]]: ...
    def update(
        self, t: float, left: MarkingFit | None, right: MarkingFit | None, speed: float | None
    ) -> LaneState | None: ...
