"""The ego vehicle: its dimensions, and the trajectory a scenario drives it along.

The vehicle's reference point is the centre of the front axle on the ground (the origin of the
camera module's vehicle frame). Its lateral motion is scripted as a smooth function of time (a
:class:`LateralProfile` in road coordinates: gentle weaving plus cosine-ramped changes of the
lateral velocity), so positions and velocities are known exactly at any time and the ground
truth's rate of departure is the analytic derivative of the offset.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pyroneld.synth.road import Road
from pyroneld.vehicle import TurnSignal


@dataclass(frozen=True)
class Weave:
    """Sinusoidal lateral weaving: ``amplitude * (sin(2 pi t / period + phase) - sin(phase))``."""

    amplitude: float
    period: float
    phase: float = 0.0

    def __post_init__(self) -> None:
        if not self.period > 0.0:
            raise ValueError(f"weave period must be positive, got {self.period}")


@dataclass(frozen=True)
class VelocityStep:
    """A change of lateral velocity by ``delta`` (m/s, positive = to the left) that starts at
    ``t_start`` (s) and is completed, along a cosine ramp, after ``duration`` (s)."""

    t_start: float
    duration: float
    delta: float

    def __post_init__(self) -> None:
        if not self.duration > 0.0:
            raise ValueError(f"velocity step duration must be positive, got {self.duration}")

    def ramp(self, t: float) -> float:
        """Share of the step completed at time ``t`` (0..1)."""
        x = (t - self.t_start) / self.duration
        if x <= 0.0:
            return 0.0
        if x >= 1.0:
            return 1.0
        return 0.5 * (1.0 - np.cos(np.pi * x))

    def displacement(self, t: float) -> float:
        """Lateral distance covered by the step's velocity change up to time ``t`` (m)."""
        x = (t - self.t_start) / self.duration
        if x <= 0.0:
            return 0.0
        if x >= 1.0:
            return self.delta * self.duration * (x - 0.5)
        return self.delta * self.duration * (0.5 * x - np.sin(np.pi * x) / (2.0 * np.pi))

    def distance(self) -> float:
        """Lateral distance covered during the ramp itself (m): ``delta * duration / 2``."""
        return 0.5 * self.delta * self.duration


@dataclass(frozen=True)
class LateralProfile:
    """Lateral offset ``d(t)`` of the vehicle reference point from the road centre line (m)."""

    d0: float
    weaves: tuple[Weave, ...] = ()
    steps: tuple[VelocityStep, ...] = ()

    def offset(self, t: float) -> float:
        d = self.d0
        for w in self.weaves:
            arg = 2.0 * np.pi * t / w.period + w.phase
            d += w.amplitude * (np.sin(arg) - np.sin(w.phase))
        for st in self.steps:
            d += st.displacement(t)
        return float(d)

    def velocity(self, t: float) -> float:
        """``d'(t)`` (m/s, positive = to the left)."""
        v = 0.0
        for w in self.weaves:
            arg = 2.0 * np.pi * t / w.period + w.phase
            v += w.amplitude * 2.0 * np.pi / w.period * np.cos(arg)
        for st in self.steps:
            v += st.delta * st.ramp(t)
        return float(v)


@dataclass(frozen=True)
class SignalInterval:
    """The turn signal shows ``side`` from ``t_on`` to ``t_off`` (s)."""

    side: TurnSignal
    t_on: float
    t_off: float


@dataclass(frozen=True)
class Stop:
    """A stop in traffic: from ``t_start`` (s) the speed falls to zero along a cosine ramp of
    ``brake_s``, stays zero for ``hold_s`` and comes back along a ramp of ``pull_away_s``."""

    t_start: float
    brake_s: float
    hold_s: float
    pull_away_s: float

    def __post_init__(self) -> None:
        if not (self.brake_s > 0.0 and self.hold_s >= 0.0 and self.pull_away_s > 0.0):
            raise ValueError(
                f"a stop needs positive ramps and a hold >= 0 s, got {self.brake_s}, "
                f"{self.hold_s}, {self.pull_away_s}"
            )

    @property
    def t_end(self) -> float:
        return self.t_start + self.brake_s + self.hold_s + self.pull_away_s

    def factor(self, t: float) -> float:
        """Speed as a fraction of the cruising speed at time ``t``."""
        t1 = self.t_start + self.brake_s
        t2 = t1 + self.hold_s
        if t <= self.t_start or t >= self.t_end:
            return 1.0
        if t < t1:
            return 0.5 * (1.0 + np.cos(np.pi * (t - self.t_start) / self.brake_s))
        if t < t2:
            return 0.0
        return 0.5 * (1.0 - np.cos(np.pi * (t - t2) / self.pull_away_s))

    def time_lost(self, t: float) -> float:
        """Time (s) of cruising the stop has cost by ``t``: the integral of 1 - factor."""
        t1 = self.t_start + self.brake_s
        t2 = t1 + self.hold_s
        if t <= self.t_start:
            return 0.0
        lost = 0.0
        tb = min(t, t1) - self.t_start
        # 1 - (1 + cos(pi u / B)) / 2 = (1 - cos) / 2, integrated over 0..tb.
        lost += 0.5 * tb - 0.5 * self.brake_s / np.pi * np.sin(np.pi * tb / self.brake_s)
        if t > t1:
            lost += min(t, t2) - t1
        if t > t2:
            tp = min(t, self.t_end) - t2
            lost += 0.5 * tp + 0.5 * self.pull_away_s / np.pi * np.sin(
                np.pi * tp / self.pull_away_s
            )
        return float(lost)


@dataclass(frozen=True)
class VehicleState:
    """Where the vehicle is at time ``t``.

    ``s``/``d``: road coordinates of the reference point (m); ``lateral_velocity``: ``d'`` (m/s,
    positive = left); ``heading``: yaw relative to the road direction (rad, positive = left);
    ``speed``: ground speed (m/s); ``x``, ``y``, ``yaw``: world pose (m, rad).
    """

    t: float
    s: float
    d: float
    lateral_velocity: float
    heading: float
    speed: float
    x: float
    y: float
    yaw: float
    curvature: float
    turn_signal: TurnSignal


@dataclass(frozen=True)
class Trajectory:
    """The scripted drive: constant progress along the road (but for ``stops``) plus a lateral
    profile.

    The reference point advances along the road at ``ds/dt = speed`` (m/s) from ``s0`` and has
    lateral offset ``profile.offset(t)``; the heading follows from the two velocities.
    """

    road: Road
    profile: LateralProfile
    speed: float
    s0: float = 0.0
    signals: tuple[SignalInterval, ...] = ()
    stops: tuple[Stop, ...] = ()

    def __post_init__(self) -> None:
        if not self.speed > 0.0:
            raise ValueError(f"trajectory speed must be positive, got {self.speed} m/s")

    def speed_factor(self, t: float) -> float:
        """Speed at ``t`` as a fraction of ``speed`` (1 except in a stop)."""
        f = 1.0
        for stop in self.stops:
            f *= stop.factor(t)
        return float(f)

    def turn_signal(self, t: float) -> TurnSignal:
        for sig in self.signals:
            if sig.t_on <= t < sig.t_off:
                return sig.side
        return TurnSignal.OFF

    def state(self, t: float) -> VehicleState:
        if self.stops:
            lost = sum(stop.time_lost(t) for stop in self.stops)
            s = self.s0 + self.speed * (t - lost)
            speed = self.speed * self.speed_factor(t)
        else:
            s = self.s0 + self.speed * t
            speed = self.speed
        d = self.profile.offset(t)
        d_dot = self.profile.velocity(t)
        kappa = float(self.road.curvature(s))
        # Along the road, a point at lateral offset d moves (1 - kappa d) times as fast as the
        # centre line.
        forward = speed * (1.0 - kappa * d)
        heading = float(np.arctan2(d_dot, forward))
        x, y = self.road.point(s, d)
        _, _, road_heading = self.road.pose(s)
        return VehicleState(
            t=t,
            s=s,
            d=d,
            lateral_velocity=d_dot,
            heading=heading,
            speed=float(np.hypot(forward, d_dot)),
            x=float(x),
            y=float(y),
            yaw=float(road_heading) + heading,
            curvature=kappa,
            turn_signal=self.turn_signal(t),
        )
