"""Type stubs of the compiled extension pyroneld._core (see _core.pyx); the header's values
it re-exports are typed in _header.pyi."""

from typing import Any

import numpy as np
import numpy.typing as npt
from typing_extensions import disjoint_base

from pyroneld._header import MAP_OFFSET_MAX as MAP_OFFSET_MAX
from pyroneld._header import MAP_SCALE_MAX as MAP_SCALE_MAX
from pyroneld._header import MAP_SCALE_MIN as MAP_SCALE_MIN
from pyroneld._header import MAX_FRAME_SIDE as MAX_FRAME_SIDE
from pyroneld._header import MAX_HEIGHT as MAX_HEIGHT
from pyroneld._header import MAX_INPUT_LANES as MAX_INPUT_LANES
from pyroneld._header import MAX_INPUT_POINTS as MAX_INPUT_POINTS
from pyroneld._header import MAX_MAPS as MAX_MAPS
from pyroneld._header import MAX_OUTPUT_LANES as MAX_OUTPUT_LANES
from pyroneld._header import MAX_POINT_SIGMA as MAX_POINT_SIGMA
from pyroneld._header import MAX_POINTS as MAX_POINTS
from pyroneld._header import MAX_TRACKS as MAX_TRACKS
from pyroneld._header import MAX_WIDTH as MAX_WIDTH
from pyroneld._header import POLYLINE_MAX_POINTS as POLYLINE_MAX_POINTS
from pyroneld._header import POLYLINE_ROW_STEP as POLYLINE_ROW_STEP
from pyroneld._header import PRESET_ROBUST as PRESET_ROBUST
from pyroneld._header import PRESET_RONELD as PRESET_RONELD
from pyroneld._header import PRESET_RONELDV2 as PRESET_RONELDV2
from pyroneld._header import REPORT_WEIGHT_SHARE as REPORT_WEIGHT_SHARE
from pyroneld._header import STATUS_CODES as STATUS_CODES
from pyroneld._header import TRACKER_SIZE as TRACKER_SIZE
from pyroneld._header import WEIGHT_EVENTS as WEIGHT_EVENTS
from pyroneld._header import Status as Status
from pyroneld._header import status_str as status_str
from pyroneld.config import DType, Layout, TrackerConfig

_F32Array = npt.NDArray[np.float32]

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
