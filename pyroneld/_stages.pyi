"""Type stubs of the compiled extension pyroneld._stages (see _stages.pyx)."""

import numpy as np
import numpy.typing as npt

from pyroneld._core import Lane
from pyroneld.config import Layout, TrackerConfig, WeightEvent

_F32Array = npt.NDArray[np.float32]

def threshold(maps: npt.ArrayLike, layout: Layout = "chw") -> tuple[float, float]: ...
def extract_points(
    maps: npt.ArrayLike, map: int, threshold_raw: float, layout: Layout = "chw", capacity: int = ...
) -> _F32Array: ...
def fit_line(x: npt.ArrayLike, y: npt.ArrayLike, w: npt.ArrayLike) -> tuple[float, float]: ...
def r2(x: npt.ArrayLike, y: npt.ArrayLike) -> float: ...
def line_to_hesse(a: float, b: float) -> tuple[float, float]: ...
def hesse_to_line(r: float, theta: float) -> tuple[float, float]: ...
def point_sigma(
    maps: npt.ArrayLike,
    map: int,
    x: float,
    y: float,
    nx: float,
    ny: float,
    limit: float,
    move: bool = True,
    subpixel: bool = True,
    rows: bool = False,
    layout: Layout = "chw",
) -> tuple[float, float, float, float]: ...
def lane_build(
    maps: npt.ArrayLike,
    map: int,
    threshold_raw: float,
    config: TrackerConfig,
    layout: Layout = "chw",
) -> Lane | None: ...
def lane_distance(a1: float, b1: float, a2: float, b2: float, height: float) -> float: ...
def weight_next(
    config: TrackerConfig, event: WeightEvent, prev: float, frame_weight: float
) -> float: ...
def merge_zeta(
    frame_weight: float, sigma: float, prev_weight: float, prev_sigma: float
) -> float: ...
