"""A named synthetic drive: frames at a fixed rate, plus the events the tests check against.

A :class:`Scenario` wraps a :class:`~pyroneld.synth.simulator.Simulator` with a frame rate and a
duration, and works out from the trajectory when each line crossing happens (the outer edge of
a front tyre reaching the inner edge of a marking) and when the vehicle changes lanes, so that a
lane-departure warning can be checked against them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np
from numpy.typing import DTypeLike, NDArray

from pyroneld.camera import CameraModel
from pyroneld.optional import require
from pyroneld.synth.nuisances import MarkingMiss
from pyroneld.synth.simulator import Simulator, SynthFrame
from pyroneld.synth.truth import FrameTruth, lane_position
from pyroneld.synth.vehicle import Trajectory
from pyroneld.vehicle import TurnSignal

brentq = require("scipy.optimize", "tools").brentq

# Default frame rate (Hz): one frame per cycle of the LDW status message (50 ms).
DEFAULT_FPS = 20.0
# Events are searched on a grid this many times finer than the frame period, then refined.
EVENT_GRID_PER_FRAME = 4
# Root-finding tolerance of event times (s).
EVENT_TIME_TOL_S = 1e-6


@dataclass(frozen=True)
class LineCrossing:
    """The outer edge of a front tyre reaches the inner edge of a marking (DLC = 0).

    ``side``: "left" or "right"; ``t_start``: when the motion towards the line began (s, the
    last time the rate of departure on that side was <= 0 before the crossing); ``t_cross``: time
    of the crossing (s); ``rate``: rate of departure at the crossing (m/s); ``speed``: vehicle
    speed (m/s); ``turn_signal``: the indicator at the crossing; ``curvature``: road curvature
    at the vehicle (1/m); ``frame``: the first frame whose ground truth has DLC <= 0.
    """

    side: str
    t_start: float
    t_cross: float
    rate: float
    speed: float
    turn_signal: TurnSignal
    curvature: float
    frame: int

    @property
    def intentional(self) -> bool:
        """True when the turn signal showed this side at the crossing (a lane change)."""
        return self.turn_signal.value == self.side

    def to_dict(self) -> dict[str, Any]:
        return {
            "side": self.side,
            "t_start": self.t_start,
            "t_cross": self.t_cross,
            "rate": self.rate,
            "speed": self.speed,
            "turn_signal": self.turn_signal.value,
            "curvature": self.curvature,
            "intentional": self.intentional,
            "frame": self.frame,
        }


@dataclass(frozen=True)
class LaneChange:
    """The vehicle centre crosses a marking at ``t`` (s), from lane ``from_lane`` to ``to_lane``
    (0 = leftmost); from this moment the maps show the new lane's markings as ego lanes.
    ``frame`` is the first frame in the new lane."""

    t: float
    from_lane: int
    to_lane: int
    frame: int

    def to_dict(self) -> dict[str, Any]:
        return {
            "t": self.t,
            "from_lane": self.from_lane,
            "to_lane": self.to_lane,
            "frame": self.frame,
        }


@dataclass
class Scenario:
    """A synthetic drive of ``duration`` s at ``fps`` frames per second."""

    name: str
    description: str
    simulator: Simulator
    duration: float
    fps: float = DEFAULT_FPS
    seed: int = 0
    tags: frozenset[str] = frozenset()
    crossings: tuple[LineCrossing, ...] = field(init=False)
    lane_changes: tuple[LaneChange, ...] = field(init=False)

    def __post_init__(self) -> None:
        if not self.fps > 0.0:
            raise ValueError(f"fps must be positive, got {self.fps}")
        if not self.duration > 0.0:
            raise ValueError(f"duration must be positive, got {self.duration}")
        self.crossings, self.lane_changes = _find_events(self.simulator, self.duration, self.fps)

    # ------------------------------------------------------------------ timing
    @property
    def dt(self) -> float:
        """Time step between frames (s)."""
        return 1.0 / self.fps

    @property
    def n_frames(self) -> int:
        return int(np.floor(self.duration * self.fps + 1e-9)) + 1

    def __len__(self) -> int:
        return self.n_frames

    def time(self, index: int) -> float:
        """Time of frame ``index`` (s)."""
        if not 0 <= index < self.n_frames:
            raise IndexError(f"frame index {index} outside 0..{self.n_frames - 1}")
        return index / self.fps

    @property
    def marking_misses(self) -> tuple[MarkingMiss, ...]:
        """Intervals in which the network misses a whole road marking (e.g. the crossed marking
        of a lane change, ``pyroneld.synth.crossing_miss``)."""
        return self.simulator.nuisances.missed_markings

    @property
    def departures(self) -> tuple[LineCrossing, ...]:
        """Crossings without the turn signal on that side: the ones an LDW should warn about
        (when the speed is above its gate)."""
        return tuple(c for c in self.crossings if not c.intentional)

    # ------------------------------------------------------------------ geometry
    @property
    def camera(self) -> CameraModel:
        """The camera at its own resolution (1640 x 590 by default)."""
        return self.simulator.camera

    @property
    def map_camera(self) -> CameraModel:
        """The camera at map resolution (976 x 351 by default)."""
        return self.simulator.map_camera

    @property
    def map_size(self) -> tuple[int, int]:
        """(width, height) of the maps."""
        return self.simulator.renderer.map_size

    # ------------------------------------------------------------------ frames
    def frame(self, index: int, dtype: DTypeLike = np.uint8, rgb: bool = False) -> SynthFrame:
        """Maps, ground truth (and the RGB image if asked) of frame ``index``."""
        return self.simulator.frame(index, self.time(index), dtype=dtype, rgb=rgb)

    def maps(self, index: int, dtype: DTypeLike = np.uint8) -> NDArray[np.generic]:
        """Only the (K, H, W) maps of frame ``index``."""
        return self.simulator.maps(index, self.time(index), dtype=dtype)

    def truth(self, index: int) -> FrameTruth:
        """Only the ground truth of frame ``index``."""
        return self.simulator.truth(index, self.time(index))

    def frames(self, dtype: DTypeLike = np.uint8, rgb: bool = False) -> Iterator[SynthFrame]:
        """All frames in order."""
        for i in range(self.n_frames):
            yield self.frame(i, dtype=dtype, rgb=rgb)

    def __iter__(self) -> Iterator[SynthFrame]:
        return self.frames()

    def to_dict(self) -> dict[str, Any]:
        """Scenario metadata for JSON sidecars and reports."""
        return {
            "name": self.name,
            "description": self.description,
            "seed": self.seed,
            "fps": self.fps,
            "dt": self.dt,
            "duration": self.duration,
            "n_frames": self.n_frames,
            "tags": sorted(self.tags),
            "camera": self.camera.to_dict(),
            "map_size": list(self.map_size),
            "track_width": self.simulator.vehicle.track_width,
            "crossings": [c.to_dict() for c in self.crossings],
            "lane_changes": [c.to_dict() for c in self.lane_changes],
            "marking_misses": [
                {
                    "marking": m.marking,
                    "t_start": m.t_start,
                    "t_end": m.t_end,
                    "first_frame_after": m.first_frame_after(self.fps),
                }
                for m in self.marking_misses
            ],
        }


def _find_events(
    sim: Simulator, duration: float, fps: float
) -> tuple[tuple[LineCrossing, ...], tuple[LaneChange, ...]]:
    road = sim.road
    traj = sim.trajectory
    params = sim.vehicle
    n = int(np.ceil(duration * fps * EVENT_GRID_PER_FRAME)) + 1
    ts = np.linspace(0.0, duration, n)

    def dlc(t: float, side: str, lane: int) -> float:
        st = traj.state(t)
        half = params.track_width / 2.0 * np.cos(st.heading)
        offsets = road.marking_offsets()
        if side == "left":
            inner = offsets[lane] - road.styles[lane].width / 2.0
            return float(inner - (st.d + half))
        inner = offsets[lane + 1] + road.styles[lane + 1].width / 2.0
        return float((st.d - half) - inner)

    positions = [lane_position(road, traj.state(float(t)), params) for t in ts]
    crossings: list[LineCrossing] = []
    changes: list[LaneChange] = []
    for i in range(1, n):
        a, b = positions[i - 1], positions[i]
        t0, t1 = float(ts[i - 1]), float(ts[i])
        if a.lane_index != b.lane_index:
            left = b.lane_index < a.lane_index
            j = a.lane_index if left else a.lane_index + 1
            d_mark = float(road.marking_offsets()[j])
            tc = _centre_crossing(traj, d_mark, t0, t1)
            first = _first_frame(float(tc), fps, partial(_in_lane, traj=traj, lane=b.lane_index))
            changes.append(LaneChange(float(tc), a.lane_index, b.lane_index, first))
            continue
        for side in ("left", "right"):
            before = a.dlc_left if side == "left" else a.dlc_right
            after = b.dlc_left if side == "left" else b.dlc_right
            if before > 0.0 >= after:
                lane = a.lane_index
                tc = brentq(dlc, t0, t1, args=(side, lane), xtol=EVENT_TIME_TOL_S)
                st = traj.state(float(tc))
                rate = st.lateral_velocity if side == "left" else -st.lateral_velocity
                crossings.append(
                    LineCrossing(
                        side=side,
                        t_start=_motion_start(positions, ts, i, side),
                        t_cross=float(tc),
                        rate=float(rate),
                        speed=st.speed,
                        turn_signal=st.turn_signal,
                        curvature=st.curvature,
                        frame=_first_frame(float(tc), fps, partial(_past, dlc, side, lane)),
                    )
                )
    return tuple(crossings), tuple(changes)


def _first_frame(t_event: float, fps: float, reached: Callable[[float], bool]) -> int:
    """First frame index at or after ``t_event`` whose time satisfies ``reached``."""
    i = max(int(np.floor(t_event * fps)), 0)
    while not reached(i / fps):
        i += 1
    return i


def _in_lane(t: float, traj: Trajectory, lane: int) -> bool:
    return traj.road.lane_of(traj.profile.offset(t)) == lane


def _past(dlc: Callable[[float, str, int], float], side: str, lane: int, t: float) -> bool:
    return dlc(t, side, lane) <= 0.0


def _centre_gap(t: float, traj: Trajectory, d_mark: float) -> float:
    return traj.profile.offset(t) - d_mark


def _centre_crossing(traj: Trajectory, d_mark: float, t0: float, t1: float) -> float:
    """Time in ``t0 .. t1`` at which the vehicle centre is on the marking at ``d_mark``.

    ``Road.lane_of`` rounds: with the centre within rounding of the marking at a grid time, the
    lane index can change there while the gap keeps its sign; the root is then that end.
    """
    g0, g1 = _centre_gap(t0, traj, d_mark), _centre_gap(t1, traj, d_mark)
    if g0 * g1 > 0.0:
        return t0 if abs(g0) <= abs(g1) else t1
    return float(brentq(_centre_gap, t0, t1, args=(traj, d_mark), xtol=EVENT_TIME_TOL_S))


def _motion_start(positions: list[Any], ts: NDArray[np.float64], i: int, side: str) -> float:
    for j in range(i, -1, -1):
        p = positions[j]
        rate = p.departure_rate_left if side == "left" else p.departure_rate_right
        if rate <= 0.0:
            return float(ts[j])
    return float(ts[0])
