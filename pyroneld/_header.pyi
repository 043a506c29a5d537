"""Type stubs of the compiled extension pyroneld._header (see _header.pyx)."""

import enum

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

def status_str(status: int) -> str: ...
