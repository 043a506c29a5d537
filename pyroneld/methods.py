"""The methods a dataset run compares: the raw network baseline, the trackers, ablations.

A :class:`MethodSpec` is picklable (it travels to the worker processes) and knows how to
turn one frame's maps into lanes: ``"original"`` is the networks' own post-processing
(:func:`pyroneld.baseline.original_lanes`, spec section 4), ``"roneld"`` and
``"roneldv2"`` are :class:`pyroneld.Tracker` presets. An ablation ``KNOB=V1,V2,...``
gives one RONELDv2 variant per value (the paper's ablation studies vary RONELDv2:
roneldv2.tex, "Ablation study"); ``KNOB`` is any :class:`pyroneld.TrackerConfig` field or
one of the short names of :data:`KNOB_ALIASES`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, cast

import numpy as np
import numpy.typing as npt

from pyroneld import baseline
from pyroneld.clip import ClipFrame
from pyroneld.config import PRESETS, Preset, TrackerConfig
from pyroneld.detections import DetectedFrame
from pyroneld.errors import ConfigError
from pyroneld.image_lanes import map_to_image, raw_output_lanes
from pyroneld.lanes_in import detector_lanes
from pyroneld.lanes_out import tracked_lanes
from pyroneld.tracker import Tracker

__all__ = [
    "ABLATION_PRESET",
    "DETECTOR",
    "KNOB_ALIASES",
    "ORIGINAL",
    "MethodError",
    "MethodRunner",
    "MethodSpec",
    "all_methods",
    "parse_ablation",
    "parse_methods",
]

#: The raw network output, post-processed as SCNN's prob2lines does (spec section 4).
ORIGINAL = "original"
#: A lane-output detector's own lanes, untracked (the baseline of lanes-in runs).
DETECTOR = "detector"
#: The preset that ablations vary (the paper's ablation studies are of RONELDv2).
ABLATION_PRESET: Preset = "roneldv2"
#: Short names accepted by ``--ablate`` (the issue's spelling) for TrackerConfig fields.
KNOB_ALIASES: dict[str, str] = {"merge": "use_merge"}
#: Spellings of booleans accepted in ablation values.
_TRUE = ("on", "true", "yes", "1")
_FALSE = ("off", "false", "no", "0")

LanePoints = npt.NDArray[np.floating]


class MethodError(ValueError):
    """A method name or ablation is not understood; the message says what is accepted."""


@dataclass(frozen=True)
class MethodSpec:
    """One row of the tables.

    Attributes
    ----------
    label : str
        The row's name, e.g. ``"roneldv2"`` or ``"roneldv2 merge=off"``.
    preset : str or None
        The tracker preset, None for the original baseline.
    knobs : tuple of (str, value) pairs
        TrackerConfig settings changed from the preset.
    ablation : str or None
        The ablated knob as the user spelled it (``"merge"``), None for a plain method.
    """

    label: str
    preset: Preset | None
    knobs: tuple[tuple[str, Any], ...] = ()
    ablation: str | None = None

    def make_runner(self) -> MethodRunner:
        """A fresh runner (a new tracker: state is per clip)."""
        return MethodRunner(self)

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly description."""
        return {
            "label": self.label,
            "preset": self.preset,
            "knobs": dict(self.knobs),
            "ablation": self.ablation,
        }


def _x_bottom(lane: LanePoints, height: float) -> float:
    """x of a lane's least-squares line at the bottom row (its only x for a vertical one)."""
    pts = np.asarray(lane, dtype=np.float64)
    if len(pts) < 2 or np.ptp(pts[:, 1]) == 0:
        return float(pts[:, 0].mean())
    a, b = np.polyfit(pts[:, 1], pts[:, 0], 1)
    return float(a * (height - 1) + b)


def detector_ego(
    lanes: Sequence[LanePoints], slots: Sequence[int | None], width: int, height: int
) -> list[LanePoints]:
    """An untracked detector's ego pair, left first: the lanes with the ego slots when the
    detector gives slots, else those nearest the camera centre line (x = W/2) at the bottom
    row on each side, as the tracker's lanes-in entry chooses without slot hints."""
    if any(s is not None for s in slots):
        return [lane for want in (1, 2) for lane, s in zip(lanes, slots, strict=True) if s == want]
    left: tuple[float, LanePoints] | None = None
    right: tuple[float, LanePoints] | None = None
    for lane in lanes:
        d = _x_bottom(lane, height) - width / 2
        if d < 0 and (left is None or -d < left[0]):
            left = (-d, lane)
        elif d > 0 and (right is None or d < right[0]):
            right = (d, lane)
    return [pair[1] for pair in (left, right) if pair is not None]


class MethodRunner:
    """A method's state over one clip: feed frames in order, get each frame's lanes.

    After each :meth:`lanes` call, :attr:`image_lanes` holds every lane the method reports
    for that frame in camera-image pixels (what CULane's F1 scores): the raw output's
    ``prob2lines`` lanes of every map with its existence flag set, a detector's lanes, or
    every lane a tracker draws (``Result.lanes``).
    """

    def __init__(self, spec: MethodSpec) -> None:
        self.spec = spec
        self._tracker = (
            None if spec.preset is None else Tracker(preset=spec.preset, **dict(spec.knobs))
        )
        self.image_lanes: Sequence[npt.NDArray[np.floating]] = []

    @property
    def config(self) -> TrackerConfig | None:
        """The tracker's settings (None for the original baseline)."""
        return None if self._tracker is None else self._tracker.config

    def lanes(self, item: ClipFrame, detected: DetectedFrame | None = None) -> Sequence[LanePoints]:
        """The frame's ego lanes in map pixels, left lane first (the active-lane metric's).

        Parameters
        ----------
        item : ClipFrame
            The frame (its maps, truth and sizes).
        detected : DetectedFrame, optional
            A lane-output detector's lanes for this frame (camera-image pixels): trackers
            then run on them (``Tracker.update_lanes``) instead of the maps, and the
            untracked baseline is these lanes.

        Raises
        ------
        pyroneld.errors.InvalidInputError
            The tracker rejected the maps or lanes (e.g. larger than the library's limits).
        """
        frame = item.frame
        camera = frame.camera_size
        if detected is None:
            if self._tracker is None:
                self.image_lanes = raw_output_lanes(item.maps, frame.exist, camera)
                return baseline.original_lanes(item.maps, frame.exist, camera)
            result = self._tracker.update(item.maps)
            self.image_lanes = map_to_image(
                [lane.polyline() for lane in result.lanes],
                map_size=item.map_size,
                image_size=camera,
            )
            return tracked_lanes(result)
        lanes, slots = detector_lanes(
            detected.lanes, detected.slots, width=camera.width, height=camera.height
        )
        if self._tracker is None:
            self.image_lanes = list(lanes)
            ego = detector_ego(lanes, slots, camera.width, camera.height)
        else:
            hinted = slots if any(s is not None for s in slots) else None
            result = self._tracker.update_lanes(
                lanes, width=camera.width, height=camera.height, slots=hinted
            )
            self.image_lanes = [lane.polyline() for lane in result.lanes]
            ego = tracked_lanes(result)
        return map_to_image(ego, map_size=camera, image_size=item.map_size)


def parse_methods(text: str) -> list[MethodSpec]:
    """Parse ``--methods``: comma-separated names among ``original`` and the presets.

    Raises
    ------
    MethodError
        An unknown or empty name.
    """
    names = [name.strip().lower() for name in text.split(",")]
    valid = [ORIGINAL, *sorted(PRESETS)]
    specs: list[MethodSpec] = []
    for name in names:
        if name not in valid:
            raise MethodError(f"unknown method {name!r} in --methods {text!r}; choose from {valid}")
        if all(spec.label != name for spec in specs):
            specs.append(
                MethodSpec(label=name, preset=None if name == ORIGINAL else cast(Preset, name))
            )
    return specs


def _parse_value(knob: str, field: str, raw: str, current: Any) -> Any:
    """Convert one ablation value to the type of the field's preset value."""
    text = raw.strip().lower()
    if isinstance(current, bool):
        if text in _TRUE:
            return True
        if text in _FALSE:
            return False
        raise MethodError(f"--ablate {knob}: {raw!r} is not a boolean; use one of {_TRUE + _FALSE}")
    if isinstance(current, int | float):
        kind = int if isinstance(current, int) else float
        try:
            return kind(text)
        except ValueError:
            raise MethodError(
                f"--ablate {knob}: {raw!r} is not a number ({field} takes {kind.__name__})"
            ) from None
    if isinstance(current, str):
        return text
    raise MethodError(f"--ablate {knob}: {field} cannot be ablated from the command line")


def parse_ablation(text: str) -> list[MethodSpec]:
    """Parse one ``--ablate KNOB=V1,V2,...`` into one RONELDv2 variant per value.

    Parameters
    ----------
    text : str
        E.g. ``"alpha=0.25,0.5,0.75,1"`` or ``"merge=off,on"``.

    Returns
    -------
    list of MethodSpec
        Labelled ``"roneldv2 KNOB=V"`` in the user's spelling.

    Raises
    ------
    MethodError
        Bad syntax, an unknown knob, a value of the wrong type or out of range.
    """
    knob, sep, values = text.partition("=")
    knob = knob.strip()
    if not sep or not knob or not values.strip():
        raise MethodError(f"--ablate {text!r}: expected KNOB=VALUE[,VALUE...]")
    field = KNOB_ALIASES.get(knob, knob)
    base = TrackerConfig.preset(ABLATION_PRESET)
    fields = {f.name for f in dataclasses.fields(base)}
    if field not in fields:
        raise MethodError(
            f"--ablate {text!r}: unknown knob {knob!r}; choose a TrackerConfig field "
            f"({', '.join(sorted(fields))}) or an alias ({', '.join(sorted(KNOB_ALIASES))})"
        )
    specs: list[MethodSpec] = []
    for raw in values.split(","):
        value = _parse_value(knob, field, raw, getattr(base, field))
        try:
            base.replace(**{field: value})
        except ConfigError as error:
            raise MethodError(f"--ablate {knob}={raw.strip()}: {error}") from None
        specs.append(
            MethodSpec(
                label=f"{ABLATION_PRESET} {knob}={raw.strip()}",
                preset=ABLATION_PRESET,
                knobs=((field, value),),
                ablation=knob,
            )
        )
    return specs


def all_methods(methods: str, ablations: Sequence[str]) -> list[MethodSpec]:
    """The rows of a run: ``--methods`` then every ``--ablate`` value, duplicates dropped."""
    specs = parse_methods(methods)
    for text in ablations:
        for spec in parse_ablation(text):
            if all(other.label != spec.label for other in specs):
                specs.append(spec)
    return specs
