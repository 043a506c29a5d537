"""Type stubs of the compiled extension ldw_demo._ground_fit (see _ground_fit.pyx)."""

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray
from typing_extensions import disjoint_base

NO_FIT: int
REFERENCE: int

@disjoint_base
class GroundFit:
    def __init__(
        self,
        cx: float,
        cy: float,
        fx: float,
        fy: float,
        rot: Sequence[float],
        height: float,
        forward: float,
        lateral: float,
        limits: tuple[float, float, int, int, float, float, float],
    ) -> None: ...
    def samples(
        self, points: NDArray[np.float32], sigma: NDArray[np.float32] | None, max_range: float
    ) -> tuple[list[float], list[float], list[float]]: ...
    def fit(
        self,
        points: NDArray[np.float32],
        sigma: NDArray[np.float32] | None,
        max_range: float,
        steps: tuple[float, float, float],
    ) -> tuple[float, float, float, float, float, int, float] | int: ...
