# _header.pyx - libroneld's public header as Python values: the limits, the presets and the
# status enum with its texts, taken from the header's own constants so that Python cannot
# drift from C. Its own extension module, apart from _core, so that the Python modules the
# extension calls (pyroneld.maps_input, pyroneld.messages) can use these values without
# importing the extension that imports them; _core re-exports every name.
# cython: language_level=3

from pyroneld._roneld cimport *

import enum

MAX_MAPS = RONELD_MAX_MAPS
MAX_WIDTH = RONELD_MAX_WIDTH
MAX_HEIGHT = RONELD_MAX_HEIGHT
MAX_POINTS = RONELD_MAX_POINTS
MAX_TRACKS = RONELD_MAX_TRACKS
TRACKER_SIZE = sizeof(roneld_tracker_t)
PRESET_RONELDV2 = RONELD_PRESET_RONELDV2
PRESET_RONELD = RONELD_PRESET_RONELD
PRESET_ROBUST = RONELD_PRESET_ROBUST
POLYLINE_ROW_STEP = RONELD_POLYLINE_ROW_STEP
#: Most points Lane.polyline() returns (a row every 1/64 px of the tallest map).
POLYLINE_MAX_POINTS = 64 * RONELD_MAX_HEIGHT + 3

MAX_INPUT_LANES = RONELD_MAX_INPUT_LANES
MAX_INPUT_POINTS = RONELD_MAX_INPUT_POINTS
MAX_OUTPUT_LANES = RONELD_MAX_OUTPUT_LANES
MAX_FRAME_SIDE = RONELD_MAX_FRAME_SIDE
MAX_POINT_SIGMA = RONELD_MAX_POINT_SIGMA
#: Range of Tracker.update()'s scale (image px per map px) and of |offset| (image px).
MAP_SCALE_MIN = RONELD_MAP_SCALE_MIN
MAP_SCALE_MAX = RONELD_MAP_SCALE_MAX
MAP_OFFSET_MAX = RONELD_MAP_OFFSET_MAX
#: Another lane than the ego pair is reported from this share of the ego lane's weight.
REPORT_WEIGHT_SHARE = RONELD_REPORT_WEIGHT_SHARE


class Status(enum.IntEnum):
    """roneld_status_t of libroneld/include/roneld.h: 0 for success, negative for errors.

    The values are the header's own constants, so the two cannot drift.
    """

    OK = RONELD_OK
    ERR_NULL = RONELD_ERR_NULL
    ERR_CONFIG = RONELD_ERR_CONFIG
    ERR_MAP_COUNT = RONELD_ERR_MAP_COUNT
    ERR_MAP_SIZE = RONELD_ERR_MAP_SIZE
    ERR_STRIDE = RONELD_ERR_STRIDE
    ERR_DTYPE = RONELD_ERR_DTYPE
    ERR_MAP_VALUE = RONELD_ERR_MAP_VALUE
    ERR_GEOMETRY = RONELD_ERR_GEOMETRY
    ERR_STATE = RONELD_ERR_STATE
    ERR_BUFFER = RONELD_ERR_BUFFER
    ERR_ARG = RONELD_ERR_ARG


#: {name: value} of :class:`Status` (for code that wants plain ints).
STATUS_CODES = {member.name: int(member) for member in Status}

WEIGHT_EVENTS = {"new": RONELD_WEIGHT_NEW, "matched": RONELD_WEIGHT_MATCHED,
                 "unseen": RONELD_WEIGHT_UNSEEN}


def status_str(int status):
    """libroneld's description of a status code."""
    return roneld_status_str(<roneld_status_t>status).decode("ascii")
