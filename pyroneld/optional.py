"""Optional dependencies: import one, or say which extra of the package provides it.

The tracker itself (:class:`pyroneld.Tracker`) needs only numpy. Everything else is grouped
into extras named after what they are for (pyproject.toml, ``[project.optional-dependencies]``):

``io``       OpenCV and Pillow: CULane clips, probability-map PNGs, video files
``metrics``  ``io`` plus SciPy: the reference backends of the lane metrics (OpenCV masks,
             SciPy spline and matching); without them the metrics use numpy versions that
             give the same pixels and numbers (pyroneld._metric_backend)
``tools``    ``metrics`` plus Matplotlib and tqdm: ``pyroneld track/eval/bench``, plots, synth
``video``    OpenCV and PyAV: annotated MP4 output (H.264)
``ldw``      ``tools`` plus python-can and cantools: the ``ldw-demo`` application
``test``     all of the above plus the test and packaging tools

A module that needs one of them imports it with :func:`require` instead of ``import``, so a
missing extra fails at import with one clear message instead of a bare ``No module named``.
"""

from __future__ import annotations

import importlib
from types import ModuleType

__all__ = ["MissingDependencyError", "require"]

#: Top-level module -> the distribution that provides it (for the message).
_DISTRIBUTIONS = {
    "cv2": "opencv-python-headless",
    "PIL": "pillow",
    "scipy": "scipy",
    "matplotlib": "matplotlib",
    "tqdm": "tqdm",
    "can": "python-can",
    "cantools": "cantools",
    "av": "av",
}


class MissingDependencyError(ImportError):
    """An optional dependency is not installed; the message names the extra to install.

    Attributes
    ----------
    module : str
        The module that could not be imported, e.g. ``"cv2"``.
    extra : str
        The extra of the ``pyroneld`` distribution that provides it, e.g. ``"io"``.
    """

    def __init__(self, module: str, extra: str, cause: ImportError) -> None:
        top = module.partition(".")[0]
        dist = _DISTRIBUTIONS.get(top, top)
        super().__init__(
            f"this feature needs {top} (the {dist} package), which is not installed "
            f"({cause}); install the '{extra}' extra: pip install 'pyroneld[{extra}]'",
            name=top,
        )
        self.module = module
        self.extra = extra


def require(module: str, extra: str) -> ModuleType:
    """Import ``module`` and return it, or raise :class:`MissingDependencyError`.

    Parameters
    ----------
    module : str
        Dotted module name, e.g. ``"cv2"`` or ``"scipy.optimize"``.
    extra : str
        The extra that provides it (see this module's docstring).

    Returns
    -------
    module
        The imported module.

    Raises
    ------
    MissingDependencyError
        When the module (or a module it imports) is not installed.
    """
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as error:
        raise MissingDependencyError(module, extra, error) from error
