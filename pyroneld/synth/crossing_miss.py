"""When a lane change's crossed marking is missed by the network, worked out from the trajectory.

Why: a CULane-trained network labels markings by where they are relative to the ego lane
(far-left, ego-left, ego-right, far-right). While the vehicle straddles the marking it crosses,
that marking's image is a near-vertical line at the bottom centre of the image, between the
places where the ego-left and ego-right maps expect their lines, and neither map claims it
reliably: the network's response there weakens or vanishes until the marking is clearly on the
other side. After the change it then comes back as a *new* track on the other side, while the
old line on that side (the previous ego-right line, now far-right, for a left change) is still
in view with the weight it has accumulated: the case the RONELDv2 paper's EWMA weights are for
(its section on weighing tracked lanes; spec section 2.7).

The model: the crossed marking is missed from the moment the outer edge of the leading front
tyre reaches the marking's near paint edge (DLC = 0 in the old lane, the scenario's line
crossing) until
the outer edge of the trailing front tyre is ``margin`` m past its far paint edge (DLC =
``margin`` in the new lane), over its whole length. With the defaults (1.755 m track, 0.15 m
paint, ``CROSSED_MISS_MARGIN_M`` = 0.5 m) the vehicle covers 2.4 m sideways in that time, 2.7 s
of a 0.9 m/s lane change.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.optimize import brentq

from pyroneld.synth.nuisances import MarkingMiss
from pyroneld.synth.vehicle import Trajectory
from pyroneld.vehicle import VehicleParams

# How far past the trailing tyre the crossed marking must be before the network sees it again
# (m). Not measured (no real lane change with maps is on this machine): a modelling choice that
# puts the marking 1.45 m from the camera axis when it comes back, 0.44 of the way from the
# image centre to the edge at the bottom map row with the default camera (docs/SYNTH.md).
CROSSED_MISS_MARGIN_M = 0.5
# Events are bracketed on a grid of this step, then refined (s).
SEARCH_STEP_S = 0.01
TIME_TOL_S = 1e-6


def crossing_miss(
    trajectory: Trajectory,
    params: VehicleParams,
    side: str,
    duration: float,
    margin: float = CROSSED_MISS_MARGIN_M,
) -> MarkingMiss:
    """The interval in which the marking crossed by the first lane change to ``side`` within
    ``duration`` s is missed (see the module docstring)."""
    if side not in ("left", "right"):
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")
    if not margin >= 0.0:
        raise ValueError(f"margin must be >= 0 m, got {margin}")
    road = trajectory.road
    lane = road.lane_of(trajectory.profile.offset(0.0))
    marking = lane if side == "left" else lane + 1
    if side == "left" and lane == 0 or side == "right" and lane == road.n_lanes - 1:
        raise ValueError(f"no lane to the {side} of lane {lane}: nothing to cross")
    centre = float(road.marking_offsets()[marking])
    half_paint = road.styles[marking].width / 2.0
    sign = 1.0 if side == "left" else -1.0

    def tyre(t: float, leading: bool) -> float:
        """Lateral position of a front tyre's outer edge, measured towards ``side`` (m)."""
        st = trajectory.state(t)
        half = params.track_width / 2.0 * np.cos(st.heading)
        return sign * st.d + (half if leading else -half)

    def reached(t: float) -> float:  # > 0 once the leading tyre is on the near paint edge
        return tyre(t, True) - (sign * centre - half_paint)

    def cleared(t: float) -> float:  # > 0 once the trailing tyre is margin past the far edge
        return tyre(t, False) - (sign * centre + half_paint + margin)

    t_start = _first_root(reached, 0.0, duration)
    t_end = None if t_start is None else _first_root(cleared, t_start, duration)
    if t_start is None or t_end is None:
        raise ValueError(
            f"the vehicle does not cross marking {marking} to the {side} and clear it by "
            f"{margin} m within {duration} s"
        )
    return MarkingMiss(marking, t_start, t_end)


def _first_root(f: Callable[[float], float], t0: float, t1: float) -> float | None:
    """First time in ``t0 .. t1`` at which ``f`` turns from <= 0 to > 0 (None: never)."""
    ts = np.arange(t0, t1 + SEARCH_STEP_S, SEARCH_STEP_S)
    if f(float(ts[0])) > 0.0:
        return float(ts[0])
    for a, b in zip(ts[:-1], ts[1:], strict=True):
        if f(float(b)) > 0.0:
            return float(brentq(f, float(a), float(b), xtol=TIME_TOL_S))
    return None
