"""Tracker settings: the presets of libroneld and the knobs of each ablation.

The defaults come from the C library itself (``roneld_config_default``), and
the C range check (``roneld_config_check``) decides what is valid, so Python
and C cannot drift apart; this module only adds names, types and messages.
"""

from __future__ import annotations

import dataclasses
import numbers
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from pyroneld import _core
from pyroneld.errors import ConfigError

Weighting = Literal["ewma", "linear"]
#: Memory order of a maps array: (K, H, W) or (H, W, K).
Layout = Literal["chw", "hwc"]
#: Element type of a raw maps buffer (``Tracker.update_raw``).
DType = Literal["uint8", "float32"]
#: What happened to a lane in a frame (spec 2.7, ``stages.weight_next``).
WeightEvent = Literal["new", "matched", "unseen"]
#: The tracker presets: the papers' defaults of RONELDv2 and of RONELD, and "robust" (RONELDv2
#: with the project's fixes, docs/ALGORITHM.md section 7).
Preset = Literal["roneldv2", "roneld", "robust"]

PRESETS: dict[str, int] = {
    "roneldv2": _core.PRESET_RONELDV2,
    "roneld": _core.PRESET_RONELD,
    "robust": _core.PRESET_ROBUST,
}

# Human-readable ranges for error messages (the C check is the authority).
_RANGES: dict[str, str] = {
    "alpha": "(0, 1]",
    "match_sigma": "[0, 100] sigmas",
    "match_width_ratio": "(0, 1] of the map width",
    "center_ratio": "[0, 1] of the map width",
    "lane_ratio": "[0, 1) of the map height",
    "weight_floor": "(0, 1]",
    "ego_psi": "[1, 1000]",
    "search_limit_ratio": "(0, 1] of the map width",
    "merge_gate": "0 (merge every match) or (0, 100] sigmas",
    "weighting": "'ewma' or 'linear'",
    "ego_maps": f"pairs of map indices 0..{_core.MAX_MAPS - 1} or None",
    "cache_capacity": f"1..{_core.MAX_TRACKS} (RONELD_MAX_TRACKS)",
    "coast_limit": "0 (none) or 1..255 frames",
    "absent_points": "0 (always drawn) or 1..255 points",
}
_FLAGS = (
    "use_variance",
    "use_subpixel",
    "use_sigma_match",
    "use_merge",
    "use_row_walk",
    "use_own_top",
    "use_bias_correction",
)
for _flag in _FLAGS:
    _RANGES[_flag] = "True or False"
_REALS = (
    "alpha",
    "match_sigma",
    "match_width_ratio",
    "center_ratio",
    "lane_ratio",
    "weight_floor",
    "ego_psi",
    "search_limit_ratio",
    "merge_gate",
)
_COUNTS = ("cache_capacity", "coast_limit", "absent_points")
_FIELD_NAMES = (*_REALS, "weighting", *_FLAGS, "ego_maps", *_COUNTS)


def _is_int(value: Any) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def _type_error(name: str, value: Any) -> str | None:
    """Why ``value`` cannot be setting ``name`` without coercion, or None."""
    if name in _FLAGS:
        return None if isinstance(value, (bool, np.bool_)) else "must be a bool"
    if name in _REALS:
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
            return "must be a real number"
        return None
    if name == "weighting":
        return None if isinstance(value, str) else "must be a string"
    if name in _COUNTS:
        return None if _is_int(value) else "must be an int"
    if name == "ego_maps":
        if not isinstance(value, (tuple, list)) or len(value) != 2:
            return "must be a pair (left, right)"
        for v in value:
            if v is not None and not (_is_int(v) and 0 <= v < _core.MAX_MAPS):
                return f"each must be None or a map index 0..{_core.MAX_MAPS - 1}"
        return None
    return None


@dataclass(frozen=True)
class TrackerConfig:
    """Every setting of a tracker (see docs/ALGORITHM.md for what each does).

    Attributes
    ----------
    alpha : EWMA smoothing coefficient of RONELDv2 weights, (0, 1].
    match_sigma : k of RONELDv2's k-sigma lane matching.
    match_width_ratio : RONELD's match distance as a share of the map width (1/200).
    center_ratio : where the camera's centre line meets the bottom row, share of W.
    lane_ratio : horizon height as a share of H from the bottom (0 for CULane).
    weight_floor : tracked lanes below this weight are dropped (e^-10).
    ego_psi : weight factor of the ego maps (e^2).
    search_limit_ratio : variance walk limit as a share of the map width (1/32).
    weighting : "ewma" (RONELDv2) or "linear" (RONELD).
    use_variance : hill-climb points and fit with c / sigma^2 (RONELDv2).
    use_subpixel : refine points to sub-pixel along the normal (needs use_variance).
    use_sigma_match : k-sigma matching (RONELDv2) instead of the fixed W/200.
    use_merge : merge matched lanes' (r, theta) (RONELDv2).
    use_row_walk : walk along rows in the variance step (libroneld's decision; False: along
        the lane's normal, the paper's exact method).
    use_own_top : draw a straight ego lane up to its own top point, not the higher of the two
        lanes' tops (robust preset; docs/ALGORITHM.md 7.1).
    use_bias_correction : select ego lanes by EWMA weights divided by 1 - (1 - alpha)^n, n the
        frames a track was seen (robust preset; docs/ALGORITHM.md 7.2).
    merge_gate : 0, or merge only matches within this many sigmas of the detection (a lane
        that moved farther keeps the detection's line; docs/ALGORITHM.md 7.5).
    coast_limit : 0, or frames N after which an unseen track is no longer selected as an ego
        lane (1: seen tracks only; docs/ALGORITHM.md 7.3).
    absent_points : 0, or points N: an ego lane not seen in this frame is not drawn when its
        side shows fewer than N points (maps: the ego map's points above the threshold; lanes
        in: the points of that side's ego lane); the track is kept (docs/ALGORITHM.md 7.6).
    ego_maps : (ego-left, ego-right) map indices, or None for "no map".
    cache_capacity : tracked lanes kept.
    """

    alpha: float
    match_sigma: float
    match_width_ratio: float
    center_ratio: float
    lane_ratio: float
    weight_floor: float
    ego_psi: float
    search_limit_ratio: float
    weighting: Weighting
    use_variance: bool
    use_subpixel: bool
    use_sigma_match: bool
    use_merge: bool
    use_row_walk: bool
    ego_maps: tuple[int | None, int | None]
    cache_capacity: int
    use_own_top: bool = False
    use_bias_correction: bool = False
    coast_limit: int = 0
    merge_gate: float = 0.0
    absent_points: int = 0

    @classmethod
    def preset(cls, name: Preset = "roneldv2") -> TrackerConfig:
        """The documented defaults of a preset: ``"roneldv2"``, ``"roneld"`` or ``"robust"``."""
        key = name.lower() if isinstance(name, str) else name
        if key not in PRESETS:
            raise ConfigError(f"unknown preset {name!r}; choose one of {sorted(PRESETS)}")
        return cls(**_core.default_config(PRESETS[key]))

    def replace(self, **knobs: Any) -> TrackerConfig:
        """A copy with some settings changed; unknown names and bad values raise."""
        names = {f.name for f in dataclasses.fields(self)}
        unknown = sorted(set(knobs) - names)
        if unknown:
            raise TypeError(f"unknown tracker setting(s) {unknown}; valid: {sorted(names)}")
        new = dataclasses.replace(self, **knobs)
        new.validate()
        return new

    def validate(self) -> None:
        """Raise :class:`ConfigError` naming every setting of the wrong type or out of range.

        Types are checked first and strictly, so nothing is coerced on the way
        to C: a flag must be a bool (not 0.5), a count an int (not 2.9), a
        real-valued setting an int or float (not the string "0.5"), ego_maps a
        pair of map indices or None. Ranges are then the C library's check.
        """
        wrong = [
            (name, why)
            for name in _FIELD_NAMES
            if (why := _type_error(name, getattr(self, name))) is not None
        ]
        if wrong:
            details = "; ".join(
                f"{name}={getattr(self, name)!r} ({why}; valid: {_RANGES[name]})"
                for name, why in wrong
            )
            raise ConfigError(f"invalid tracker setting: {details}", _core.Status.ERR_CONFIG)
        bad = _core.config_field_errors(self.as_dict())
        if bad:
            details = "; ".join(
                f"{name}={getattr(self, name)!r} (valid: {_RANGES.get(name, '?')})" for name in bad
            )
            raise ConfigError(f"invalid tracker setting: {details}", _core.Status.ERR_CONFIG)

    def as_dict(self) -> dict[str, Any]:
        """The settings as a plain dict (JSON-friendly)."""
        return dataclasses.asdict(self)
