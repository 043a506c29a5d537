"""The public tracker: RONELDv2 (default) or RONELD over numpy probability maps.

:class:`Tracker` is the Cython core (which owns libroneld's C tracker struct by
value and calls it without the GIL) with a Pythonic constructor: a preset name
plus keyword arguments for every knob of :class:`~pyroneld.config.TrackerConfig`.
"""

from __future__ import annotations

from typing import Any

from pyroneld._core import _TrackerCore
from pyroneld.config import Preset, TrackerConfig


class Tracker(_TrackerCore):
    """Lane tracker over the frames of one clip at a time.

    Parameters
    ----------
    preset : {"roneldv2", "roneld"}
        RONELDv2 (sigma-weighted fit, k-sigma matching, EWMA weights, lane
        merging) or RONELD (confidence fit, W/200 matching, linear weights).
    config : TrackerConfig, optional
        A full configuration instead of a preset.
    **knobs
        Any field of :class:`TrackerConfig` (alpha, match_sigma, use_variance,
        use_merge, weighting, center_ratio, lane_ratio, ego_maps, ...).

    Examples
    --------
    >>> t = Tracker(preset="roneld")
    >>> t = Tracker(alpha=0.25, use_merge=False)
    """

    def __init__(
        self, preset: Preset = "roneldv2", *, config: TrackerConfig | None = None, **knobs: Any
    ) -> None:
        base = config if config is not None else TrackerConfig.preset(preset)
        if not isinstance(base, TrackerConfig):
            raise TypeError(f"config must be a TrackerConfig; got {type(base).__name__}")
        if knobs:
            base = base.replace(**knobs)  # validates
        else:
            base.validate()
        self._init(base)

    def __repr__(self) -> str:
        return f"Tracker(frame={self.frame}, config={self.config!r})"
