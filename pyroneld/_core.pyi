"""Type stubs of the compiled extension pyroneld._core (see _core.pyx)."""

import enum
from typing import Any

import numpy as np
import numpy.typing as npt
from typing_extensions import disjoint_base

from pyroneld.config import DType, Layout, TrackerConfig, WeightEvent

MAX_MAPS: int
MAX_WIDTH: int
MAX_HEIGHT: int
MAX_POINTS: int
MAX_TRACKS: int
TRACKER_SIZE: int
PRESET_RONELDV2: int
PRESET_RONELD: int
PRESET_ROBUST: int
POLYLINE_ROW_STEP: float
POLYLINE_MAX_POINTS: int

class Status(enum.IntEnum):
    OK = 0
    ERR_NULL = -1
    ERR_CONFIG = -2
    ERR_MAP_COUNT = -3
    ERR_MAP_SIZE = -4
    ERR_STRIDE = -5
    ERR_DTYPE = -6
    ERR_MAP_VALUE = -7
    ERR_GEOMETRY = -8
    ERR_STATE = -9
    ERR_BUFFER = -10
    ERR_ARG = -11

MAX_INPUT_LANES: int
MAX_INPUT_POINTS: int
MAX_OUTPUT_LANES: int
MAX_FRAME_SIDE: int
MAX_POINT_SIGMA: float
MAP_SCALE_MIN: float
MAP_SCALE_MAX: float
MAP_OFFSET_MAX: float
REPORT_WEIGHT_SHARE: float
STATUS_CODES: dict[str, int]
WEIGHT_EVENTS: dict[str, int]

_F32Array = npt.NDArray[np.float32]

def status_str(status: int) -> str: ...
def default_config(preset: int) -> dict[str, Any]: ...
def config_field_errors(settings: dict[str, Any]) -> list[str]: ...

@disjoint_base
class Lane:
    def __init__(self, /, *args: Any, **kwargs: Any) -> None: ...
    @property
    def r(self) -> float: ...
    @property
    def theta(self) -> float: ...
    @property
    def a(self) -> float: ...
    @property
    def b(self) -> float: ...
    @property
    def top_y(self) -> float: ...
    @property
    def bottom_y(self) -> float: ...
    @property
    def sigma(self) -> float: ...
    @property
    def confidence(self) -> float: ...
    @property
    def weight(self) -> float: ...
    @property
    def track_id(self) -> int: ...
    @property
    def frames_tracked(self) -> int: ...
    @property
    def is_curve(self) -> bool: ...
    @property
    def drawn_as_curve(self) -> bool: ...
    @property
    def seen(self) -> bool: ...
    @property
    def map_index(self) -> int: ...
    @property
    def n_points(self) -> int: ...
    @property
    def slot(self) -> int: ...
    @property
    def points(self) -> _F32Array: ...
    @property
    def point_confidence(self) -> _F32Array: ...
    @property
    def point_sigma(self) -> _F32Array: ...
    def x_at(self, y: npt.ArrayLike) -> Any: ...
    def polyline(self, row_step: float = ...) -> _F32Array: ...
    def as_dict(self) -> dict[str, Any]: ...

@disjoint_base
class Result:
    def __init__(self, /, *args: Any, **kwargs: Any) -> None: ...
    @property
    def left(self) -> Lane | None: ...
    @property
    def right(self) -> Lane | None: ...
    @property
    def ego_lanes(self) -> tuple[Lane | None, Lane | None]: ...
    @property
    def lanes(self) -> tuple[Lane, ...]: ...
    @property
    def curve_mode(self) -> bool: ...
    @property
    def frame(self) -> int: ...
    @property
    def threshold(self) -> float: ...
    @property
    def n_detected(self) -> int: ...
    @property
    def n_tracked(self) -> int: ...
    @property
    def n_points(self) -> tuple[int, ...]: ...

@disjoint_base
class _TrackerCore:
    config: TrackerConfig
    def _init(self, config: TrackerConfig) -> None: ...
    def update(
        self,
        maps: npt.ArrayLike,
        layout: Layout = "chw",
        *,
        scale: float | tuple[float, float] | None = None,
        offset: float | tuple[float, float] | None = None,
    ) -> Result: ...
    def update_raw(
        self,
        buffer: Any,
        dtype: DType,
        count: int,
        height: int,
        width: int,
        map_stride: int,
        row_stride: int,
        col_stride: int,
        *,
        scale: float | tuple[float, float] | None = None,
        offset: float | tuple[float, float] | None = None,
    ) -> Result: ...
    def _update_lanes(
        self,
        xys: list[_F32Array],
        confidences: list[_F32Array | None],
        sigmas: list[_F32Array | None],
        slots: list[int],
        width: int,
        height: int,
    ) -> Result: ...
    def reset(self) -> None: ...
    @property
    def frame(self) -> int: ...
    @property
    def tracks(self) -> list[Lane]: ...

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
def _null_pointer_statuses() -> dict[str, int]: ...
