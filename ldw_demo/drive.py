"""The built-in drives: the default run through pyroneld.synth's named scenarios, and "smoke".

The default drive (``make demo``) strings together, each from its own start (the tracker and
the LDW are reset between them, like separate clips), about a minute of driving that shows
every rule: lane keeping with weaving (no warning), a drift out to the left at 0.5 m/s and
100 km/h, a drift out to the right in a 600 m curve, a lane change to the left with the turn
signal (no warning), a fast drift out to the right at 0.8 m/s and 72 km/h, and drifts below the
speed gate at 50 km/h (no warning). Each entry is cut once its manoeuvre is over.

``smoke`` is a few seconds of one departure, for quick checks (the vcan VM test).

Every drive can be seen by the network's maps (the default) or by the simulated lane-output
detector of pyroneld.synth at one of its levels (``detector``), tracked through the lanes-in
entry.
"""

from __future__ import annotations

from dataclasses import dataclass

from ldw_demo.sources import InputSegment, synthetic_segment
from pyroneld.synth.scenario import DEFAULT_FPS
from pyroneld.synth.scenarios import FPS_RANGE, make_scenario, scenario_names, with_fps

SMOKE = "smoke"
# The frame rates a drive renders at (frames/s): by default the scenarios' own, any in range.
DRIVE_FPS = DEFAULT_FPS
DRIVE_FPS_RANGE = FPS_RANGE


@dataclass(frozen=True)
class DriveEntry:
    """A named scenario of pyroneld.synth, cut after ``seconds`` (None: its full length)."""

    scenario: str
    seconds: float | None = None


# Cut times (s): each manoeuvre is over by then (pyroneld.synth.scenarios: 3 s lead-in, then
# the drift out, a 1 s pause and the drift back; the lane change's signal goes off at 13.5 s;
# the first drift below the gate is back by 12 s).
DEFAULT_DRIVE: tuple[DriveEntry, ...] = (
    DriveEntry("lane_keeping", 6.0),
    DriveEntry("drift_left_0.5mps_100kmh", 14.0),
    DriveEntry("curve_r600_drift_right", 14.0),
    DriveEntry("lane_change_left", 14.0),
    DriveEntry("drift_right_0.8mps_72kmh", 12.0),
    DriveEntry("below_speed_gate", 12.0),
)
# A few seconds with one departure: lock-on (3 s lead-in), drift out right at 0.8 m/s, the
# warning about 1 s before the crossing at 4.6 s.
SMOKE_DRIVE: tuple[DriveEntry, ...] = (DriveEntry("drift_right_0.8mps_72kmh", 6.0),)


def drive_names() -> list[str]:
    """Everything ``--scenario`` accepts."""
    return [SMOKE, *scenario_names()]


def build_drive(
    entries: tuple[DriveEntry, ...],
    seed: int = 0,
    fps: float | None = None,
    detector: str | None = None,
) -> list[InputSegment]:
    """The entries' scenarios, rendered at ``fps`` frames/s (None: their own 20), seen by the
    maps or, with ``detector`` (a level of pyroneld.synth.lane_detector), by the simulated
    lane-output detector."""
    out = []
    for e in entries:
        sc = make_scenario(e.scenario, seed)
        sc = sc if fps is None else with_fps(sc, fps)
        out.append(synthetic_segment(sc, e.seconds, detector=detector))
    return out


def segments_for(
    scenario: str | None,
    seed: int = 0,
    fps: float | None = None,
    detector: str | None = None,
) -> list[InputSegment]:
    """The default drive (None), the smoke drive, or one named scenario in full; at ``fps``
    frames/s when given; ``detector`` as for :func:`build_drive`."""
    if scenario is None:
        return build_drive(DEFAULT_DRIVE, seed, fps, detector)
    if scenario == SMOKE:
        return build_drive(SMOKE_DRIVE, seed, fps, detector)
    if scenario not in scenario_names():
        raise ValueError(
            f"unknown scenario {scenario!r}; choose one of: {', '.join(drive_names())}"
        )
    return build_drive((DriveEntry(scenario),), seed, fps, detector)
