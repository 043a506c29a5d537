"""Type stubs of the compiled extension pyroneld._bench (see _bench.pyx)."""

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from pyroneld._core import _TrackerCore
from pyroneld.config import Layout

def stream_max(maps: npt.ArrayLike, layout: Layout = "chw") -> float: ...
def time_core(
    tracker: _TrackerCore,
    maps: npt.ArrayLike,
    layout: Layout = "chw",
    repeats: int = 1,
    *,
    scale: float | tuple[float, float] | None = None,
    offset: float | tuple[float, float] | None = None,
) -> npt.NDArray[np.float64]: ...
def time_stream(
    maps: npt.ArrayLike, layout: Layout = "chw", repeats: int = 1
) -> npt.NDArray[np.float64]: ...
def time_core_walk(
    tracker: _TrackerCore, frames: Sequence[npt.ArrayLike], layout: Layout = "chw"
) -> npt.NDArray[np.float64]: ...
def time_stream_walk(
    frames: Sequence[npt.ArrayLike], layout: Layout = "chw"
) -> npt.NDArray[np.float64]: ...
