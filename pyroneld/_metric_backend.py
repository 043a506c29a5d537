"""Which implementation the lane metrics draw, fit and match with: OpenCV/SciPy or numpy.

The metrics need three primitives: thick 8-connected polylines on a mask (OpenCV
``cv2.polylines``), the CULane lane interpolation (SciPy ``splprep``/``splev``) and the
one-to-one matching (SciPy ``linear_sum_assignment``). When OpenCV and SciPy are installed
(the ``metrics`` extra) they are used, so published numbers come from the benchmark's own
code; otherwise the numpy versions (:mod:`pyroneld._raster`, :mod:`pyroneld._spline`,
:mod:`pyroneld._assignment`), which give the same pixels, samples and assignments (the
tests compare them on random inputs and on the CULane sample).

Setting the environment variable ``PYRONELD_METRICS_BACKEND=numpy`` forces the numpy path
(the tests use it to score without OpenCV and SciPy); it is read on every call.
"""

from __future__ import annotations

import importlib
import os
from typing import Any

import numpy as np
import numpy.typing as npt

from pyroneld import _assignment, _raster, _spline

__all__ = ["BACKEND_ENV", "assign", "backend", "draw_polyline", "spline_samples"]

#: Environment variable that forces the numpy path when set to ``"numpy"``.
BACKEND_ENV = "PYRONELD_METRICS_BACKEND"

FloatArray = npt.NDArray[np.float64]


def _installed(module: str) -> bool:
    """Whether ``module`` imports (an installed but broken one counts as missing)."""
    try:
        importlib.import_module(module)
    except ImportError:
        return False
    return True


def backend() -> str:
    """``"reference"`` (OpenCV and SciPy importable, not overridden) or ``"numpy"``."""
    if os.environ.get(BACKEND_ENV, "").strip().lower() == "numpy":
        return "numpy"
    return "reference" if _installed("cv2") and _installed("scipy") else "numpy"


def draw_polyline(points: npt.NDArray[np.int32], size: tuple[int, int], thickness: int) -> Any:
    """(height, width) bool mask of ``cv2.polylines(points, isClosed=False, thickness)``."""
    if backend() == "numpy":
        return _raster.polyline_mask(points, size, thickness)
    import cv2

    mask = np.zeros((size[1], size[0]), dtype=np.uint8)
    cv2.polylines(mask, [points.reshape(-1, 1, 2)], isClosed=False, color=1, thickness=thickness)
    return mask.view(np.bool_)


def spline_samples(points: FloatArray, degree: int, samples: int) -> FloatArray:
    """``splev(linspace(0, 1, samples), splprep(points.T, s=0, k=degree))`` as (samples, 2)."""
    if backend() == "numpy":
        return _spline.interpolating_spline(points, degree, samples)
    from scipy.interpolate import splev, splprep

    tck, _ = splprep([points[:, 0], points[:, 1]], s=0, k=degree)
    return np.asarray(splev(np.linspace(0.0, 1.0, num=samples), tck), dtype=np.float64).T


def assign(matrix: FloatArray, maximize: bool = False) -> tuple[Any, Any]:
    """``linear_sum_assignment(matrix, maximize)``: (rows, cols)."""
    if backend() == "numpy":
        return _assignment.linear_sum_assignment(matrix, maximize=maximize)
    from scipy.optimize import linear_sum_assignment

    result: tuple[Any, Any] = linear_sum_assignment(matrix, maximize=maximize)
    return result
