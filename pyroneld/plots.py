"""Accuracy against IoU threshold, one line per method, as in the RONELDv2 paper's figure.

The curve runs from 0.3 to 0.5 in steps of 0.01 (spec section 4; roneldv2.tex, figure
``graphFig``). Drawn with matplotlib's Agg canvas directly (no pyplot state, no display),
so it is safe in worker processes and on headless machines.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt

from pyroneld import atomic
from pyroneld.metrics import CURVE_THRESHOLDS
from pyroneld.optional import require

FigureCanvasAgg = require("matplotlib.backends.backend_agg", "tools").FigureCanvasAgg
Figure = require("matplotlib.figure", "tools").Figure

__all__ = ["FIGURE_DPI", "FIGURE_SIZE_IN", "plot_accuracy"]

#: Figure size in inches and resolution: 960 x 600 px, legible in a document.
FIGURE_SIZE_IN = (6.4, 4.0)
FIGURE_DPI = 150
_MARKERS = ("o", "s", "^", "v", "D", "x", "+", "*", "<", ">")


def plot_accuracy(
    curves: Mapping[str, npt.ArrayLike],
    path: str | os.PathLike[str],
    *,
    thresholds: Sequence[float] = CURVE_THRESHOLDS,
    title: str = "Accuracy vs IoU threshold",
) -> Path:
    """Plot accuracy curves and save them as a PNG.

    Parameters
    ----------
    curves : mapping of str to array-like
        Method label -> accuracy at each of ``thresholds`` (NaN points are not drawn).
    path : path-like
        The PNG to write (its folder must exist).
    thresholds : sequence of float, optional
        The x values (default: 0.3 to 0.5 in steps of 0.01).
    title : str, optional
        The plot title.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    x = np.asarray(thresholds, dtype=np.float64)
    figure = Figure(figsize=FIGURE_SIZE_IN, dpi=FIGURE_DPI)
    FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    for i, (label, values) in enumerate(curves.items()):
        y = np.asarray(values, dtype=np.float64)
        if y.shape != x.shape:
            raise ValueError(f"curve {label!r} has {y.size} values for {x.size} thresholds")
        axes.plot(x, y, marker=_MARKERS[i % len(_MARKERS)], markersize=3, label=label)
    axes.set_xlabel("IoU threshold")
    axes.set_ylabel("accuracy")
    axes.set_title(title)
    axes.set_xlim(float(x.min()), float(x.max()))
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize="small")
    figure.tight_layout()
    out = Path(path)
    with atomic.atomic_path(out) as temp:  # a failed save leaves no half PNG
        figure.savefig(temp, format="png")
    return out
