"""pyroneld: RONELDv2 lane tracking from Python.

The tracker is libroneld (fixed-memory C99) compiled into ``pyroneld._core``;
this package adds numpy input, typed results and the tools around it: CULane
clip reading (:mod:`pyroneld.culane`), the papers' metric
(:mod:`pyroneld.metrics`), the raw-network baseline (:mod:`pyroneld.baseline`),
the pipeline stages one by one (:mod:`pyroneld.stages`) and a synthetic drive
(:mod:`pyroneld.synth`).

>>> import numpy as np, pyroneld
>>> tracker = pyroneld.Tracker()                 # RONELDv2 defaults
>>> result = tracker.update(np.zeros((4, 351, 976), np.uint8))
>>> result.left is None
True
"""

from pyroneld._core import (
    MAX_HEIGHT,
    MAX_MAPS,
    MAX_POINTS,
    MAX_TRACKS,
    MAX_WIDTH,
    Lane,
    Result,
    Status,
)
from pyroneld.config import TrackerConfig
from pyroneld.errors import (
    ArgumentError,
    ConcurrentUseError,
    ConfigError,
    GeometryError,
    InvalidInputError,
    MapDtypeError,
    MapShapeError,
    MapValueError,
    RoneldError,
    StateError,
    StrideError,
)
from pyroneld.tracker import Tracker

__version__ = "0.1.0"

__all__ = [
    "ArgumentError",
    "MAX_HEIGHT",
    "MAX_MAPS",
    "MAX_POINTS",
    "MAX_TRACKS",
    "MAX_WIDTH",
    "ConcurrentUseError",
    "ConfigError",
    "GeometryError",
    "InvalidInputError",
    "Lane",
    "MapDtypeError",
    "MapShapeError",
    "MapValueError",
    "Result",
    "RoneldError",
    "StateError",
    "Status",
    "StrideError",
    "Tracker",
    "TrackerConfig",
    "__version__",
]
