"""The public tracker: RONELDv2 (default) or RONELD over numpy probability maps.

:class:`Tracker` is the Cython core (which owns libroneld's C tracker struct by
value and calls it without the GIL) with a Pythonic constructor: a preset name
plus keyword arguments for every knob of :class:`~pyroneld.config.TrackerConfig`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy.typing as npt

from pyroneld._core import Result, _TrackerCore
from pyroneld.config import Preset, TrackerConfig
from pyroneld.lanes_in import prepare_lanes


class Tracker(_TrackerCore):
    """Lane tracker over the frames of one clip at a time.

    Parameters
    ----------
    preset : {"roneldv2", "roneld", "robust"}
        RONELDv2 (sigma-weighted fit, k-sigma matching, EWMA weights, lane
        merging), RONELD (confidence fit, W/200 matching, linear weights), or
        "robust": RONELDv2 with the project's fixes (docs/ALGORITHM.md section 7).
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

    def update_lanes(
        self,
        lanes: Sequence[npt.ArrayLike],
        *,
        width: int,
        height: int,
        slots: Sequence[int | None] | None = None,
        confidences: Sequence[npt.ArrayLike | None] | None = None,
        sigmas: Sequence[npt.ArrayLike | None] | None = None,
    ) -> Result:
        """Process one frame of a lane-output detector; return its Result.

        The same tracker as :meth:`update`, fed with detected lanes instead of maps
        (libroneld's ``roneld_process_lanes()``). Coordinates in the results are the
        frame's pixels.

        Parameters
        ----------
        lanes : sequence of array-like
            At most MAX_INPUT_LANES lanes, each (N, 2) (x, y) or (N, 3) (x, y, confidence),
            px of the ``width`` x ``height`` frame, every point inside it, rows strictly
            increasing or decreasing. An empty sequence is a frame without detections.
        width, height : int
            The frame's size (px); one size per clip.
        slots : sequence of int or None, optional
            Per lane 0..3 in CULane order (far-left, ego-left, ego-right, far-right) or None;
            without hints the ego lanes are found by position (camera centre line).
        confidences : sequence, optional
            Per lane None or (N,) values in (0, 1] (default 1).
        sigmas : sequence, optional
            Per lane None or (N,) values in (0, MAX_POINT_SIGMA] px; without them the
            tracker uses the lane's own scatter about its fit (docs/ALGORITHM.md).

        Raises
        ------
        ArgumentError, MapShapeError, GeometryError
            Bad input; the tracker is unchanged.
        """
        p = prepare_lanes(
            lanes,
            width=width,
            height=height,
            slots=slots,
            confidences=confidences,
            sigmas=sigmas,
        )
        return self._update_lanes(p.xys, p.confidences, p.sigmas, p.slots, width, height)

    def __repr__(self) -> str:
        return f"Tracker(frame={self.frame}, config={self.config!r})"
