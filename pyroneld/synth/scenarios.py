"""The named scenarios: each a function of the seed, deterministic for a given seed.

``scenario_names()`` lists them, ``make_scenario(name, seed)`` builds one. The parametric
builders (:func:`drift`, :func:`curve_drift`, :func:`lane_change`) are public too, for tests that
need other rates, speeds or radii. All drives use the CULane-like default camera, 976 x 351 maps,
a three-lane road with 3.6 m lanes (the vehicle in the middle lane unless said otherwise) and
20 frames/s. The seed moves the dash phase and the weaving phase and drives every nuisance.

- ``lane_keeping``: 30 s at 100 km/h, gentle weaving (0.2 m, 9 s and 0.05 m, 3.7 s).
- ``drift_{left,right}_{0.1,0.3,0.5,0.8}mps_{72,100}kmh``: from the lane centre, out over the
  line at the given steady rate of departure until the tyre is 0.4 m past it, then a stop
  (which goes rate * 0.5 s further) and back to the centre.
- ``curve_r600_drift_{left,right}``, ``curve_r1200_drift_{left,right}``: the same at 0.5 m/s and
  100 km/h in a left-hand curve of 600 m and a right-hand curve of 1200 m radius.
- ``lane_change_left``, ``lane_change_right``: a lane change with the turn signal on.
- ``lane_change_left_missed``, ``lane_change_right_missed``: a slow lane change (0.5 m/s) with
  the crossed marking missed by the network while it passes under the vehicle
  (``pyroneld.synth.crossing_miss``), and 20 s in the new lane.
- ``below_speed_gate``: 50 km/h, a drift out left and one out right at 0.5 m/s.
- ``night``: low confidence, noise and flicker; weaving and a 0.4 m/s drift out left.
- ``roadworks``: thick markings, old markings 0.9 m to the right, tar seams; weaving.
- ``occlusion``: a vehicle ahead weaving across the lane, hiding parts of the markings.
- ``noisy``: per-cell noise, blur, worn dashes, dropouts, spurious blobs, arrows and seams.
- ``unfamiliar_road``: the degraded network response (lower peaks, wider ridges, weak far
  field) with its nuisances; weaving and a 0.3 m/s drift out right.
- ``intersection``: 70 km/h through a 40 m intersection: the markings end, crosswalk stripes at
  both ends, lines the network invents inside it and blobs; the vehicle comes out 0.5 m left
  of where it went in (the markings resume offset) and steers back.
- ``crosswalk``: 70 km/h over a mid-block zebra crossing: the markings end for 8 m around its
  stripes and resume.
- ``lane_opening``: 80 km/h in the right lane while a turn lane opens on the right: the edge
  line tapers away over 60 m and the lane line of the new lane starts behind the taper.
- ``stop_in_traffic``: 100 km/h down to a standstill behind a vehicle for 20 s, and away again.

:func:`with_fps` renders any of them at another frame rate (1 to 30 frames/s).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from functools import partial

import numpy as np

from pyroneld.camera import CameraModel
from pyroneld.synth.crossing_miss import crossing_miss
from pyroneld.synth.nuisances import (
    Nuisances,
    Occluder,
    intersection_lines,
    lane_opening,
    night_response,
    roadworks_road,
    unfamiliar_response,
)
from pyroneld.synth.render import MapRenderer, ResponseModel
from pyroneld.synth.road import DASHED, SOLID, MarkingStyle, Road, curve, straight
from pyroneld.synth.scenario import DEFAULT_FPS, Scenario
from pyroneld.synth.simulator import Simulator
from pyroneld.synth.vehicle import (
    LateralProfile,
    SignalInterval,
    Stop,
    Trajectory,
    VelocityStep,
    Weave,
)
from pyroneld.vehicle import TurnSignal, VehicleParams

KMH = 1.0 / 3.6  # m/s per km/h
# Required coverage: departures at 0.1-0.8 m/s at 72 and 100 km/h; the LDW speed gate test at
# 50 km/h.
DRIFT_RATES_MPS = (0.1, 0.3, 0.5, 0.8)
DRIFT_SPEEDS_KMH = (72.0, 100.0)
CURVE_RADII_M = (600.0, 1200.0)
CURVE_DRIFT_RATE_MPS = 0.5
HIGHWAY_SPEED_KMH = 100.0
BELOW_GATE_SPEED_KMH = 50.0
# Lead-in of steady driving before the first manoeuvre, so that a tracker has locked on (s).
LEAD_IN_S = 3.0
# Cosine ramp of the lateral velocity at the start and end of a drift (s).
DRIFT_RAMP_S = 1.0
# How far past the line a drift goes before the driver steers back (m beyond DLC = 0): beyond
# ISO 17361's latest warning line (0.3 m outside the lane boundary for passenger cars).
DRIFT_OVERSHOOT_M = 0.4
# With weaving on top (night, unfamiliar road) the weave is halved and a drift goes 0.3 m past
# the line: more than the weave can take back (so the line is always crossed) and, with the
# stop and the weave, not enough to take the vehicle centre out of its lane.
WEAVING_DRIFT_OVERSHOOT_M = 0.3
WEAVE_WITH_DRIFT_SCALE = 0.5
# Pause at the farthest point of a drift before coming back (s), and quiet time at the end.
DRIFT_PAUSE_S = 1.0
TAIL_S = 3.0
# A lane change: 3.6 m sideways with a 1.5 s ramp up, a 0.9 m/s hold and a 1.5 s ramp down;
# the indicator goes on 2 s before and off 1 s after.
LANE_CHANGE_SPEED_MPS = 0.9
LANE_CHANGE_RAMP_S = 1.5
SIGNAL_LEAD_S = 2.0
SIGNAL_TRAIL_S = 1.0
LANE_CHANGE_AFTER_S = 7.0
# The lane changes with the crossed marking missed (the paper's case for EWMA weights) are slow
# ones: 0.5 m/s, 8.7 s of lateral motion, 1.2 standard deviations above the mean of 7192 single
# lane changes in a VTTI/NHTSA naturalistic study of 16 commuters (6.28 s, s.d. 2.0 s). Faster,
# RONELD's W/200 matching often loses the lines' tracks while they move sideways at 20 frames/s,
# and its old weights are gone before the change ends (docs/EVALUATION.md).
MISSED_LANE_CHANGE_SPEED_MPS = 0.5
# Long enough in the new lane for RONELD's linear weights to give the old line up: they need
# about e^2 / (e^2 - 1) = 1.16 times the frames the old line was an ego lane (spec section
# 2.7), 13 s here (docs/EVALUATION.md).
MISSED_LANE_CHANGE_AFTER_S = 20.0
ROAD_LENGTH_M = 6000.0


# ---------------------------------------------------------------------- building blocks
def _road(seed: int, n_lanes: int = 3, segments: tuple = (), styles: tuple = ()) -> Road:
    rng = np.random.default_rng((seed & 0xFFFFFFFF, 0xD45))
    phase = float(rng.uniform(0.0, DASHED.period))
    inner = MarkingStyle(DASHED.kind, DASHED.width, DASHED.dash_length, DASHED.gap_length, phase)
    st = styles or (SOLID, *([inner] * (n_lanes - 1)), SOLID)
    return Road(segments or straight(ROAD_LENGTH_M), n_lanes=n_lanes, styles=st)


def _weave_phase(seed: int) -> float:
    rng = np.random.default_rng((seed & 0xFFFFFFFF, 0x3EA))
    return float(rng.uniform(0.0, 2.0 * np.pi))


def _gentle_weave(seed: int, scale: float = 1.0) -> tuple[Weave, ...]:
    phase = _weave_phase(seed)
    return (Weave(0.2 * scale, 9.0, phase), Weave(0.05 * scale, 3.7, 2.0 * phase))


def _excursion(
    road: Road, params: VehicleParams, lane: int, overshoot: float = DRIFT_OVERSHOOT_M
) -> float:
    """Lateral distance from the lane centre to ``overshoot`` m past the line (m)."""
    left, right = road.styles[lane], road.styles[lane + 1]
    inner = road.lane_width - 0.5 * (left.width + right.width)
    return (inner - params.track_width) / 2.0 + overshoot


def _drift_steps(t0: float, side: str, rate: float, distance: float) -> tuple[VelocityStep, ...]:
    """Out from rest at ``t0`` at ``rate``, steady until ``distance`` m from the start, then
    stop, pause and come back at the same rate.

    Each cosine ramp covers ``rate * ramp / 2``; the ramp down starts once ``distance`` is
    covered, so the rate is steady through any crossing before that point.
    """
    sign = 1.0 if side == "left" else -1.0
    v = sign * rate
    t_out = distance / rate + DRIFT_RAMP_S / 2.0
    t1 = t0 + t_out
    t2 = t1 + DRIFT_RAMP_S + DRIFT_PAUSE_S
    t3 = t2 + t_out
    return (
        VelocityStep(t0, DRIFT_RAMP_S, v),
        VelocityStep(t1, DRIFT_RAMP_S, -v),
        VelocityStep(t2, DRIFT_RAMP_S, -v),
        VelocityStep(t3, DRIFT_RAMP_S, v),
    )


def _drift_end(steps: tuple[VelocityStep, ...]) -> float:
    return steps[-1].t_start + steps[-1].duration


def _scenario(
    name: str,
    description: str,
    seed: int,
    road: Road,
    profile: LateralProfile,
    speed_kmh: float,
    duration: float,
    *,
    s0: float = 0.0,
    signals: tuple[SignalInterval, ...] = (),
    nuisances: Nuisances | None = None,
    response: ResponseModel | None = None,
    night: bool = False,
    tags: frozenset[str] = frozenset(),
    camera: CameraModel | None = None,
    stops: tuple[Stop, ...] = (),
) -> Scenario:
    traj = Trajectory(road, profile, speed_kmh * KMH, s0=s0, signals=signals, stops=stops)
    renderer = MapRenderer(camera or CameraModel.culane(), response=response or ResponseModel())
    sim = Simulator(
        trajectory=traj,
        renderer=renderer,
        nuisances=nuisances or Nuisances(),
        seed=seed,
        night=night,
        duration=duration,
    )
    return Scenario(
        name=name,
        description=description,
        simulator=sim,
        duration=duration,
        fps=DEFAULT_FPS,
        seed=seed,
        tags=tags,
    )


# ---------------------------------------------------------------------- parametric builders
def drift(side: str, rate: float, speed_kmh: float, seed: int = 0) -> Scenario:
    """Drift out of the middle lane of a straight road at ``rate`` m/s and back."""
    _check_side(side)
    if not rate > 0.0:
        raise ValueError(f"drift rate must be positive, got {rate} m/s")
    road = _road(seed)
    params = VehicleParams()
    lane = 1
    steps = _drift_steps(LEAD_IN_S, side, rate, _excursion(road, params, lane))
    profile = LateralProfile(road.lane_centre(lane), steps=steps)
    name = f"drift_{side}_{rate:g}mps_{speed_kmh:g}kmh"
    return _scenario(
        name,
        f"straight road, {speed_kmh:g} km/h, drift out {side} at {rate:g} m/s and back",
        seed,
        road,
        profile,
        speed_kmh,
        _drift_end(steps) + TAIL_S,
        tags=frozenset({"clean", "departure"}),
    )


def curve_drift(
    radius: float,
    side: str,
    *,
    turn: str = "left",
    rate: float = CURVE_DRIFT_RATE_MPS,
    speed_kmh: float = HIGHWAY_SPEED_KMH,
    seed: int = 0,
) -> Scenario:
    """Drift out ``side`` at ``rate`` m/s in a ``turn``-hand curve of ``radius`` m.

    The vehicle starts on the entry spiral and is on the arc from 2 s on; the drift starts at
    LEAD_IN_S + 1 s.
    """
    _check_side(side)
    lead_in, transition = 100.0, 100.0
    road = _road(
        seed, segments=curve(radius, turn=turn, lead_in=lead_in, transition=transition, arc=4000.0)
    )
    params = VehicleParams()
    lane = 1
    speed = speed_kmh * KMH
    s0 = lead_in + transition - 2.0 * speed
    steps = _drift_steps(LEAD_IN_S + 1.0, side, rate, _excursion(road, params, lane))
    profile = LateralProfile(road.lane_centre(lane), steps=steps)
    return _scenario(
        f"curve_r{radius:g}_drift_{side}",
        f"{turn}-hand curve of {radius:g} m radius, {speed_kmh:g} km/h, "
        f"drift out {side} at {rate:g} m/s",
        seed,
        road,
        profile,
        speed_kmh,
        _drift_end(steps) + TAIL_S,
        s0=s0,
        tags=frozenset({"clean", "departure", "curve"}),
    )


def _lane_change_manoeuvre(
    road: Road, side: str, lateral_speed: float
) -> tuple[LateralProfile, SignalInterval, float]:
    """From the middle lane one lane width to ``side``: two LANE_CHANGE_RAMP_S ramps around a steady
    ``lateral_speed`` (m/s), the turn signal on from SIGNAL_LEAD_S before to SIGNAL_TRAIL_S
    after; the lateral profile, the signal and the time the manoeuvre ends (s)."""
    lane = 1
    sign = 1.0 if side == "left" else -1.0
    t0 = LEAD_IN_S + 2.0 + SIGNAL_LEAD_S
    hold = road.lane_width / lateral_speed - LANE_CHANGE_RAMP_S
    t1 = t0 + LANE_CHANGE_RAMP_S + hold
    steps = (
        VelocityStep(t0, LANE_CHANGE_RAMP_S, sign * lateral_speed),
        VelocityStep(t1, LANE_CHANGE_RAMP_S, -sign * lateral_speed),
    )
    t_end = t1 + LANE_CHANGE_RAMP_S
    signal = SignalInterval(
        TurnSignal.LEFT if side == "left" else TurnSignal.RIGHT,
        t0 - SIGNAL_LEAD_S,
        t_end + SIGNAL_TRAIL_S,
    )
    return LateralProfile(road.lane_centre(lane), steps=steps), signal, t_end


def lane_change(
    side: str,
    seed: int = 0,
    speed_kmh: float = HIGHWAY_SPEED_KMH,
    *,
    missed_crossing: bool = False,
    lateral_speed: float = LANE_CHANGE_SPEED_MPS,
    after_s: float = LANE_CHANGE_AFTER_S,
) -> Scenario:
    """Change from the middle lane to the ``side`` lane with the turn signal on.

    ``missed_crossing``: the network misses the crossed marking while it passes under the
    vehicle (``pyroneld.synth.crossing_miss``); ``lateral_speed``: the steady lateral speed
    between the two 1.5 s ramps (m/s); ``after_s``: time in the new lane after the manoeuvre (s).
    """
    _check_side(side)
    road = _road(seed)
    max_speed = road.lane_width / LANE_CHANGE_RAMP_S
    if not 0.0 < lateral_speed <= max_speed:
        raise ValueError(
            f"lateral_speed must be in (0, {max_speed:g}] m/s (one lane width within the two "
            f"ramps at most), got {lateral_speed}"
        )
    if not after_s > 0.0:
        raise ValueError(f"after_s must be positive, got {after_s} s")
    profile, signal, t_end = _lane_change_manoeuvre(road, side, lateral_speed)
    duration = t_end + after_s
    name = f"lane_change_{side}"
    description = (
        f"straight road, {speed_kmh:g} km/h, lane change to the {side} with the turn signal on"
    )
    if lateral_speed != LANE_CHANGE_SPEED_MPS:
        description += f", {lateral_speed:g} m/s sideways"
    tags = {"clean", "lane_change"}
    knobs = None
    if missed_crossing:
        traj = Trajectory(road, profile, speed_kmh * KMH, signals=(signal,))
        miss = crossing_miss(traj, VehicleParams(), side, duration)
        knobs = Nuisances(missed_markings=(miss,))
        name += "_missed"
        description += "; the network misses the crossed marking while it passes under the vehicle"
        tags = {"lane_change", "missed_marking"}
    return _scenario(
        name,
        description,
        seed,
        road,
        profile,
        speed_kmh,
        duration,
        signals=(signal,),
        nuisances=knobs,
        tags=frozenset(tags),
    )


# ---------------------------------------------------------------------- named scenarios
def lane_keeping(seed: int = 0) -> Scenario:
    road = _road(seed)
    profile = LateralProfile(road.lane_centre(1), weaves=_gentle_weave(seed))
    return _scenario(
        "lane_keeping",
        "straight road, 100 km/h, lane keeping with gentle weaving",
        seed,
        road,
        profile,
        HIGHWAY_SPEED_KMH,
        30.0,
        tags=frozenset({"clean", "no_departure"}),
    )


def below_speed_gate(seed: int = 0) -> Scenario:
    road = _road(seed)
    params = VehicleParams()
    dist = _excursion(road, params, 1)
    left = _drift_steps(LEAD_IN_S, "left", 0.5, dist)
    right = _drift_steps(_drift_end(left) + 2.0, "right", 0.5, dist)
    profile = LateralProfile(road.lane_centre(1), steps=left + right)
    return _scenario(
        "below_speed_gate",
        "straight road, 50 km/h (below the LDW speed gate), drifts out left and right at 0.5 m/s",
        seed,
        road,
        profile,
        BELOW_GATE_SPEED_KMH,
        _drift_end(right) + TAIL_S,
        tags=frozenset({"clean", "departure", "below_gate"}),
    )


def night(seed: int = 0) -> Scenario:
    road = _road(seed)
    params = VehicleParams()
    steps = _drift_steps(10.0, "left", 0.4, _excursion(road, params, 1, WEAVING_DRIFT_OVERSHOOT_M))
    weave = _gentle_weave(seed, WEAVE_WITH_DRIFT_SCALE)
    profile = LateralProfile(road.lane_centre(1), weaves=weave, steps=steps)
    knobs = Nuisances(
        pixel_noise=0.04,
        noise_cell_px=4,
        flicker=0.2,
        worn_prob=0.1,
        dropout_prob=0.15,
        blobs_per_map=0.5,
        blob_gain=(0.2, 0.5),
    )
    return _scenario(
        "night",
        "night, 100 km/h: low confidence, noise and flicker; weaving and a drift out left "
        "at 0.4 m/s",
        seed,
        road,
        profile,
        HIGHWAY_SPEED_KMH,
        _drift_end(steps) + TAIL_S + 5.0,
        nuisances=knobs,
        response=night_response(),
        night=True,
        tags=frozenset({"noisy", "departure"}),
    )


def roadworks(seed: int = 0) -> Scenario:
    road = roadworks_road(_road(seed))
    profile = LateralProfile(road.lane_centre(1), weaves=_gentle_weave(seed))
    knobs = Nuisances(ghost_offset_m=0.9, ghost_gain=0.55, seams_per_km=6.0, worn_prob=0.1)
    return _scenario(
        "roadworks",
        "road works, 80 km/h: thick markings, old markings 0.9 m to the right, tar seams",
        seed,
        road,
        profile,
        80.0,
        25.0,
        nuisances=knobs,
        tags=frozenset({"noisy", "no_departure"}),
    )


def occlusion(seed: int = 0) -> Scenario:
    road = _road(seed)
    profile = LateralProfile(road.lane_centre(1), weaves=_gentle_weave(seed))
    # One car ahead in the lane, weaving across it, and one in the lane to the right.
    ahead = Occluder()
    beside = Occluder(gap=7.0, gap_amplitude=3.0, lateral=-3.6, lateral_amplitude=0.8, period=7.0)
    knobs = Nuisances(occluders=(ahead, beside))
    return _scenario(
        "occlusion",
        "100 km/h behind a vehicle that weaves across the lane and beside one in the next lane, "
        "both hiding parts of the markings",
        seed,
        road,
        profile,
        HIGHWAY_SPEED_KMH,
        25.0,
        nuisances=knobs,
        tags=frozenset({"noisy", "no_departure"}),
    )


def noisy(seed: int = 0) -> Scenario:
    road = _road(seed)
    profile = LateralProfile(road.lane_centre(1), weaves=_gentle_weave(seed))
    knobs = Nuisances(
        pixel_noise=0.05,
        noise_cell_px=2,
        blur_sigma=1.5,
        flicker=0.1,
        worn_prob=0.2,
        dropout_prob=0.2,
        blobs_per_map=1.0,
        arrow_spacing_m=60.0,
        seams_per_km=4.0,
    )
    return _scenario(
        "noisy",
        "100 km/h lane keeping with every generic nuisance: noise, blur, worn dashes, dropouts, "
        "blobs, arrows, tar seams",
        seed,
        road,
        profile,
        HIGHWAY_SPEED_KMH,
        25.0,
        nuisances=knobs,
        tags=frozenset({"noisy", "no_departure"}),
    )


def unfamiliar_road(seed: int = 0) -> Scenario:
    road = _road(seed)
    params = VehicleParams()
    steps = _drift_steps(10.0, "right", 0.3, _excursion(road, params, 1, WEAVING_DRIFT_OVERSHOOT_M))
    profile = LateralProfile(road.lane_centre(1), weaves=_gentle_weave(seed), steps=steps)
    knobs = Nuisances(
        pixel_noise=0.03,
        noise_cell_px=4,
        flicker=0.15,
        worn_prob=0.15,
        dropout_prob=0.1,
        blobs_per_map=1.5,
        blob_gain=(0.2, 0.5),
    )
    return _scenario(
        "unfamiliar_road",
        "the degraded network of an unfamiliar road (lower peaks, wider ridges, weak far field); "
        "weaving and a drift out right at 0.3 m/s",
        seed,
        road,
        profile,
        HIGHWAY_SPEED_KMH,
        _drift_end(steps) + TAIL_S + 5.0,
        nuisances=knobs,
        response=unfamiliar_response(),
        tags=frozenset({"degraded", "departure"}),
    )


# Intersections and crosswalks (urban-rural roads; above the 60 km/h LDW gate so that the LDW
# is active through them).
INTERSECTION_SPEED_KMH = 70.0
INTERSECTION_LENGTH_M = 40.0
CROSSWALK_GAP_M = 8.0
# Where the markings end (m along the road, at the lead-in's end at 70 km/h plus a few s).
INTERSECTION_S_M = 150.0
# The markings resume this far off the vehicle's line (m): it drifts 0.5 m left while it
# crosses (0.3 m/s), then steers back to the lane centre after 2 s (0.3 m/s).
INTERSECTION_DRIFT_M = 0.5
INTERSECTION_DRIFT_RATE_MPS = 0.3
# The turn lane's taper (m): 60 m (MUTCD 3B.10 tapers for turn lanes, 50-100 ft per lane at low
# speeds, much longer on rural roads; short enough to see here).
LANE_OPENING_TAPER_M = 60.0
LANE_OPENING_SPEED_KMH = 80.0
# Stop in traffic: 4 s of braking, 20 s standing, 6 s pulling away.
STOP_BRAKE_S = 4.0
STOP_HOLD_S = 20.0
STOP_PULL_AWAY_S = 6.0
# Frame rates a scenario can be rendered at (frames/s): the CULane clips' 1 Hz to 30 Hz video.
FPS_RANGE = (1.0, 30.0)


def _offset_steps(t0: float, distance: float, rate: float) -> tuple[VelocityStep, ...]:
    """A lateral move of ``distance`` m (signed, + left) at ``rate`` m/s starting at ``t0``."""
    v = float(np.sign(distance)) * rate
    hold = abs(distance) / rate - DRIFT_RAMP_S
    t1 = t0 + DRIFT_RAMP_S + max(hold, 0.0)
    return (VelocityStep(t0, DRIFT_RAMP_S, v), VelocityStep(t1, DRIFT_RAMP_S, -v))


def _through_gap(
    name: str,
    description: str,
    seed: int,
    gap_length: float,
    n_invented: int,
    drift_m: float,
) -> Scenario:
    road = _road(seed)
    speed = INTERSECTION_SPEED_KMH * KMH
    gap, lines = intersection_lines(road, INTERSECTION_S_M, gap_length, seed, n_invented)
    t_in = INTERSECTION_S_M / speed
    t_out = (INTERSECTION_S_M + gap_length) / speed
    steps: tuple[VelocityStep, ...] = ()
    if drift_m:
        steps = _offset_steps(t_in, drift_m, INTERSECTION_DRIFT_RATE_MPS)
        steps += _offset_steps(t_out + 2.0, -drift_m, INTERSECTION_DRIFT_RATE_MPS)
    profile = LateralProfile(road.lane_centre(1), weaves=_gentle_weave(seed, 0.5), steps=steps)
    knobs = Nuisances(marking_gaps=(gap,), extra_lines=lines, blobs_per_map=1.0)
    return _scenario(
        name,
        description,
        seed,
        road,
        profile,
        INTERSECTION_SPEED_KMH,
        t_out + 12.0,
        nuisances=knobs,
        tags=frozenset({"urban", "no_departure", "markings_end"}),
    )


def intersection(seed: int = 0) -> Scenario:
    return _through_gap(
        "intersection",
        f"{INTERSECTION_SPEED_KMH:g} km/h through a {INTERSECTION_LENGTH_M:g} m intersection: "
        "markings end, crosswalks, invented lines, blobs; out 0.5 m left, then back",
        seed,
        INTERSECTION_LENGTH_M,
        3,
        INTERSECTION_DRIFT_M,
    )


def crosswalk(seed: int = 0) -> Scenario:
    return _through_gap(
        "crosswalk",
        f"{INTERSECTION_SPEED_KMH:g} km/h over a zebra crossing: markings end for "
        f"{CROSSWALK_GAP_M:g} m around its stripes",
        seed,
        CROSSWALK_GAP_M,
        0,
        0.0,
    )


def lane_opening_scenario(seed: int = 0) -> Scenario:
    road = _road(seed)
    speed = LANE_OPENING_SPEED_KMH * KMH
    s_open = speed * (LEAD_IN_S + 4.0)
    gap, lines = lane_opening(road, s_open, LANE_OPENING_TAPER_M)
    lane = road.n_lanes - 1
    profile = LateralProfile(road.lane_centre(lane), weaves=_gentle_weave(seed, 0.5))
    knobs = Nuisances(marking_gaps=(gap,), extra_lines=lines)
    return _scenario(
        "lane_opening",
        f"{LANE_OPENING_SPEED_KMH:g} km/h in the right lane while a turn lane opens on the "
        f"right ({LANE_OPENING_TAPER_M:g} m taper)",
        seed,
        road,
        profile,
        LANE_OPENING_SPEED_KMH,
        (s_open + LANE_OPENING_TAPER_M) / speed + 8.0,
        nuisances=knobs,
        tags=frozenset({"no_departure", "markings_end"}),
    )


def stop_in_traffic(seed: int = 0) -> Scenario:
    road = _road(seed)
    stop = Stop(LEAD_IN_S + 3.0, STOP_BRAKE_S, STOP_HOLD_S, STOP_PULL_AWAY_S)
    profile = LateralProfile(road.lane_centre(1), weaves=_gentle_weave(seed, 0.5))
    ahead = Occluder(gap=9.0, gap_amplitude=1.0, lateral=0.0, lateral_amplitude=0.2, period=13.0)
    return _scenario(
        "stop_in_traffic",
        f"{HIGHWAY_SPEED_KMH:g} km/h, a stop behind a vehicle for {STOP_HOLD_S:g} s, and away "
        "again",
        seed,
        road,
        profile,
        HIGHWAY_SPEED_KMH,
        stop.t_end + 6.0,
        nuisances=Nuisances(occluders=(ahead,)),
        stops=(stop,),
        tags=frozenset({"no_departure", "standstill"}),
    )


def with_fps(scenario: Scenario, fps: float) -> Scenario:
    """The same drive rendered at ``fps`` frames per second (FPS_RANGE)."""
    lo, hi = FPS_RANGE
    if not lo <= fps <= hi:
        raise ValueError(f"frame rate must be within {lo:g}-{hi:g} frames/s, got {fps}")
    if fps == scenario.fps:
        return scenario
    return replace(scenario, fps=float(fps))


def _check_side(side: str) -> None:
    if side not in ("left", "right"):
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")


def _registry() -> dict[str, Callable[[int], Scenario]]:
    reg: dict[str, Callable[[int], Scenario]] = {"lane_keeping": lane_keeping}
    for side in ("left", "right"):
        for speed in DRIFT_SPEEDS_KMH:
            for rate in DRIFT_RATES_MPS:
                name = f"drift_{side}_{rate:g}mps_{speed:g}kmh"
                reg[name] = partial(_drift_named, side, rate, speed)
    for radius, turn in zip(CURVE_RADII_M, ("left", "right"), strict=True):
        for side in ("left", "right"):
            reg[f"curve_r{radius:g}_drift_{side}"] = partial(_curve_named, radius, side, turn)
    reg["lane_change_left"] = partial(_lane_change_named, "left")
    reg["lane_change_right"] = partial(_lane_change_named, "right")
    reg["lane_change_left_missed"] = partial(_missed_lane_change_named, "left")
    reg["lane_change_right_missed"] = partial(_missed_lane_change_named, "right")
    reg["below_speed_gate"] = below_speed_gate
    reg["night"] = night
    reg["roadworks"] = roadworks
    reg["occlusion"] = occlusion
    reg["noisy"] = noisy
    reg["unfamiliar_road"] = unfamiliar_road
    reg["intersection"] = intersection
    reg["crosswalk"] = crosswalk
    reg["lane_opening"] = lane_opening_scenario
    reg["stop_in_traffic"] = stop_in_traffic
    return reg


def _drift_named(side: str, rate: float, speed: float, seed: int = 0) -> Scenario:
    return drift(side, rate, speed, seed=seed)


def _curve_named(radius: float, side: str, turn: str, seed: int = 0) -> Scenario:
    return curve_drift(radius, side, turn=turn, seed=seed)


def _lane_change_named(side: str, seed: int = 0) -> Scenario:
    return lane_change(side, seed=seed)


def _missed_lane_change_named(side: str, seed: int = 0) -> Scenario:
    return lane_change(
        side,
        seed=seed,
        missed_crossing=True,
        lateral_speed=MISSED_LANE_CHANGE_SPEED_MPS,
        after_s=MISSED_LANE_CHANGE_AFTER_S,
    )


SCENARIOS: dict[str, Callable[[int], Scenario]] = _registry()


def scenario_names(tag: str | None = None) -> list[str]:
    """Names of the named scenarios (with ``tag`` among their tags, if given)."""
    if tag is None:
        return list(SCENARIOS)
    return [n for n in SCENARIOS if tag in make_scenario(n).tags]


def make_scenario(name: str, seed: int = 0) -> Scenario:
    """Build the named scenario for ``seed``."""
    try:
        factory = SCENARIOS[name]
    except KeyError:
        raise ValueError(
            f"unknown scenario {name!r}; known scenarios: {', '.join(SCENARIOS)}"
        ) from None
    return factory(seed)


def with_response(scenario: Scenario, response: ResponseModel) -> Scenario:
    """The same drive seen by another network response (e.g. ``unfamiliar_response()``)."""
    sim = scenario.simulator
    renderer = MapRenderer(
        sim.renderer.camera, sim.renderer.map_size, response, sim.renderer.crop_rows
    )
    new_sim = replace(sim, renderer=renderer)
    return Scenario(
        name=scenario.name,
        description=scenario.description,
        simulator=new_sim,
        duration=scenario.duration,
        fps=scenario.fps,
        seed=scenario.seed,
        tags=scenario.tags,
    )
