"""The steps of the RONELD/RONELDv2 pipeline one by one (libroneld's roneld_stages.h).

``Tracker.update`` is built from exactly these C functions; calling them on a
frame shows the intermediate values it uses. Maps arguments take numpy arrays
as ``Tracker.update`` does (``layout="chw"`` or ``"hwc"``, uint8 or float32).
Section numbers refer to docs/ALGORITHM.md.
"""

from pyroneld._bench import stream_max
from pyroneld._stages import (
    extract_points,
    fit_line,
    hesse_to_line,
    lane_build,
    lane_distance,
    line_to_hesse,
    merge_zeta,
    point_sigma,
    r2,
    threshold,
    weight_next,
)

__all__ = [
    "extract_points",
    "fit_line",
    "hesse_to_line",
    "lane_build",
    "lane_distance",
    "line_to_hesse",
    "merge_zeta",
    "point_sigma",
    "r2",
    "stream_max",
    "threshold",
    "weight_next",
]
