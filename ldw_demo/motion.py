"""The vehicle's lateral motion in its lane over time: offset, rate of departure, lane width, TLC.

A three-state Kalman filter (:class:`LaneFilter`) tracks the lateral offset ``o`` of the vehicle
from the centre of its lane (m, positive left), its rate ``v = do/dt`` (m/s) and the lane width
``W`` (m). The road is a grid of parallel markings: marking ``j`` lies ``(j + 1/2) W - o`` to the
left of the vehicle (``j = 0`` the ego-left marking, ``j = -1`` the ego-right one, ``j = 1`` the
next one to the left, ...). Each marking detected in a frame (:mod:`ldw_demo.geometry`) is
associated with the grid marking the filter predicts nearest, whatever the tracker called it,
and measures ``-o + (j + 1/2) W``; the vehicle's heading relative to the lane, times its speed,
measures ``v`` directly (``v = speed * sin(heading)``), which keeps the rate of departure free
of the lag a differentiated offset would have. A marking the tracker merely carries over from
earlier frames adds nothing new and is not used.

Robustness:

- start-up: the filter starts from the tracker's two ego lanes once they have given a plausible,
  steady lane for a few frames (a single frame can pair a marking with a false line);
- outliers: a marking farther from every grid marking than the gate is not used (nor is the
  heading it gives); two markings on one grid marking keep the nearer; a marking that keeps
  disagreeing for ``REINIT_AFTER_REJECTED_S`` restarts the filter (as at start-up) - the
  filter itself may have been wrong;
- lane changes: when the vehicle centre crosses a grid marking (``|o| > W/2`` by a small
  hysteresis), the lane it is in changes: ``o -= W`` (left) or ``o += W`` (right) and
  ``lane_shift`` counts it. This needs no help from the tracker, whose ego lanes swap over a
  few frames around the crossing, and works when the network misses the crossed marking while
  it passes under the vehicle;
- implausible lane widths (two markings implying a width outside ``LANE_WIDTH_RANGE_M``): the
  marking that disagrees more with the prediction is dropped.

Rates of departure are ``v`` towards the left marking and ``-v`` towards the right one (the
markings are parallel near the vehicle); the time to line crossing is ``DLC / rate`` while
departing.

:class:`LaneFilter` is the filter in Python; :func:`compiled_lane_filter` makes the same filter
in compiled code (:mod:`ldw_demo._lane_filter`, the same double operations in the same order:
the same LaneStates to the bit), which the pipeline runs every cycle; both take their constants
from this module.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple, Protocol

from ldw_demo import timing
from ldw_demo._lane_filter import LaneFilterCore
from ldw_demo.geometry import DEFAULT_MARKING_WIDTH_M, MarkingFit, lane_position
from ldw_demo.timing import FrameClock, frames_for

# The filter's state and covariance as plain floats: at three states numpy's per-call cost is
# most of the time, and the arithmetic is written out below.
Vector = list[float]
Matrix = list[list[float]]

# Process noise: white lateral acceleration (m/s^2, 1 sigma). The scripted drifts ramp their
# lateral velocity up along a 1 s cosine (pyroneld.synth.scenarios.DRIFT_RAMP_S): peak
# acceleration pi/2 * 0.8 m/s / 1 s = 1.3 m/s^2 at the fastest rate of departure.
LATERAL_ACCEL_SIGMA = 1.0
# Lane width random walk (m / sqrt(s)): widths change over tens of metres at most.
LANE_WIDTH_WALK = 0.05
# Measurement noise of a detected ego marking's distance (m, 1 sigma): a few pixels of the map
# at 10-20 m; the clean synthetic drives show ~3 mm RMS, noisy ones a few cm. Markings farther
# out are seen smaller and count (1 + |j + 1/2| - 1/2) times noisier.
MARKING_SIGMA_M = 0.03
# Heading noise (rad, 1 sigma) for the rate-from-heading measurement speed * sin(heading).
# Tuned on the synthetic drives: 0.004 rad gives 0.02-0.04 m/s RMS rate error on the clean ones
# and the lowest on the noisy ones (0.07-0.08 m/s); 0.002 rad halves the first, but the noisy
# ones get worse (0.10-0.12 m/s).
HEADING_SIGMA_RAD = 0.004
# Below this speed (m/s) the heading measurement's noise is taken at this speed.
MIN_HEADING_SPEED_MPS = 1.0
# Initial uncertainties (1 sigma): offset (m), rate (m/s), lane width (m); and both offset and
# width when the filter starts from one marking.
INIT_OFFSET_SIGMA = 0.1
INIT_RATE_SIGMA = 0.3
INIT_WIDTH_SIGMA = 0.1
ONE_SIDED_WIDTH_SIGMA = 0.5
# Lane width assumed before both markings were seen together (m): the 3.6 m lane of the
# synthetic road and of the auto-calibration (pyroneld.synth.road.DEFAULT_LANE_WIDTH_M).
DEFAULT_LANE_WIDTH_M = 3.6
# Plausible lane widths (m): narrow road-works lanes (2.5 m) to wide rural lanes (5 m).
LANE_WIDTH_RANGE_M = (2.5, 5.0)
# Association gate (m): a marking farther than this from its grid marking is an outlier. The
# gate is fixed: it does not widen with the filter's uncertainty (after a 2 s gap on real road
# a 4-sigma gate had grown to 6.4 m and took an intersection's clutter for the marking); it
# only adds what an unmodelled lateral acceleration of up to MAX_LATERAL_ACCEL_MPS2 can move
# the vehicle in one frame interval, 0.5 a dt^2 (2 mm at 20 frames/s, 0.65 m at 1 frame/s: the
# largest step of a drift without a lane change).
OUTLIER_GATE_M = 0.35
# The drifts' cosine ramps peak at 1.3 m/s^2 (see LATERAL_ACCEL_SIGMA).
MAX_LATERAL_ACCEL_MPS2 = 1.3
# Gate of the rate-from-heading measurement (m/s), plus MAX_LATERAL_ACCEL_MPS2 * dt.
RATE_GATE_MPS = 0.3
# The filtered rate changes by at most this many times MAX_LATERAL_ACCEL_MPS2 * dt per frame.
RATE_STEP_MARGIN = 2.0
# Two parallel markings whose headings differ by more than this (rad, 2.5 heading sigmas) do
# not both give the vehicle's heading.
HEADING_AGREEMENT_RAD = 0.01
# A marking more than this off the expected heading (rad, 7.5 heading sigmas) is an outlier:
# a 0.9 m/s lane change at 100 km/h turns the vehicle only 32 mrad, and the rate the filter
# predicts follows it within a few mrad. Fixed as the offset gate, plus the heading change
# MAX_LATERAL_ACCEL_MPS2 * dt / speed one frame interval can bring.
HEADING_GATE_RAD = 0.03
# The heading noise is learnt, with this time constant (s), never below HEADING_SIGMA_RAD: from
# how far the two ego markings' headings disagree (each one measurement of the same heading:
# variance (h_left - h_right)^2 / 2) and from how far the frame's heading is off the one the
# filter predicts (its squared error less the prediction's own variance). On the CULane sample
# the network's headings are off by 10-30 mrad; taken for 4 mrad, they made the rate flip by
# +-0.4 m/s at one frame a second, where the offsets a second apart tell the rate far better.
HEADING_NOISE_MEMORY_S = 5.0
# Grid markings considered: the ego lane's two and this many more on each side.
OUTER_MARKINGS = 2
# The vehicle has changed lanes once its centre is this far past the marking (m): no flicker
# while it drives along a line.
REINDEX_HYSTERESIS_M = 0.05
# Every count of frames below is a time (s) converted for the frame interval the filter sees
# (ldw_demo.timing; 20 frames/s gives the counts in brackets), and never fewer than
# MIN_CONFIRM_FRAMES frames: one frame confirms nothing.
MIN_CONFIRM_FRAMES = 2
# Time a detected marking may disagree with the filter before the filter restarts (10 frames);
# with nothing at all accepted, it then restarts from one marking.
REINIT_AFTER_REJECTED_S = 0.5
# A start needs both ego markings over this long in a row (3 frames), their lane width and the
# offset each within START_CONSISTENCY_M (m) over them, and the two markings parallel within
# START_PARALLEL_RAD in each frame (a marking paired with clutter, a crosswalk stripe or a line
# invented in an intersection is not: on the CULane sample such pairs disagree by 30-60 mrad,
# its markings by 3-25 mrad). With only one marking in view, the filter starts from it after
# ONE_SIDED_START_S (10 frames), and no fewer than ONE_SIDED_MIN_FRAMES frames.
START_CONFIRM_S = 0.15
START_CONSISTENCY_M = 0.2
START_PARALLEL_RAD = 0.025
# ... and, with the speed known, a heading that means at most this rate of departure (m/s): a
# lane change's 0.9 m/s, not the 2 m/s a pair of lines askew across an intersection gives.
MAX_START_RATE_MPS = 1.0
ONE_SIDED_START_S = 0.5
ONE_SIDED_MIN_FRAMES = 5
# Coasting limit (s): with no marking accepted for longer, the lane estimate is dropped (the
# LDW unavailable, nothing sent as valid) and the filter restarts as at start-up: dead
# reckoning for 2 s on real road carried a stale rate into a phantom lane change.
COAST_LIMIT_S = 0.5
# Once both ego markings have been accepted together for WIDTH_MEMORY_MIN_S (20 frames), a
# restart must come within RESTART_WIDTH_TOL_M (m) of the lane width remembered over
# WIDTH_MEMORY_S (s, time constant): a marking and an old, parallel line beside the next one
# (road works) also make a plausible lane, just not this road's. Only the ego pair teaches
# the lane width: a marking further out measures the offset with the width as it is.
WIDTH_MEMORY_MIN_S = 1.0
# ... and in no fewer frames than this (at 1-2 frames/s).
WIDTH_MEMORY_MIN_FRAMES = 3
WIDTH_MEMORY_S = 10.0
RESTART_WIDTH_TOL_M = 0.4
# Below this rate of departure (m/s) no time to line crossing is predicted.
MIN_TLC_RATE_MPS = 0.02
# Grid indices of the ego markings.
EGO_LEFT, EGO_RIGHT = 0, -1


class SideState(NamedTuple):
    """One side of the lane after a frame: DLC (m, positive inside), rate of departure (m/s,
    positive towards the marking), TLC (s; None when not departing), whether the tracker's lane
    of that side was detected in this frame and whether this side's marking was measured."""

    dlc: float
    rate: float
    tlc: float | None
    detected: bool
    accepted: bool


class LaneState(NamedTuple):
    """The filtered lane position after a frame.

    ``lane_shift``: lanes changed since the start (+1 per change to the left);
    ``lane_changed``: +1 / -1 when a change to the left / right happened in this frame.
    """

    offset: float
    lateral_velocity: float
    lane_width: float
    heading: float
    left: SideState
    right: SideState
    lane_shift: int
    lane_changed: int


def time_to_line_crossing(dlc_m: float, rate_mps: float) -> float | None:
    """``DLC / rate`` while departing (s); 0 once the line is reached; None otherwise."""
    if rate_mps < MIN_TLC_RATE_MPS:
        return None
    return max(dlc_m, 0.0) / rate_mps


class _Obs(NamedTuple):
    """A marking detected in this frame: the tracker's side, the fit, and (once associated)
    its grid marking and the observation row of [offset, rate, width]. (A named tuple: a few
    are made per frame, and a frozen dataclass costs several times as much to make.)"""

    side: str
    fit: MarkingFit
    grid: int = 0  # grid marking j

    @property
    def ego(self) -> bool:
        return self.grid in (EGO_LEFT, EGO_RIGHT)

    @property
    def row(self) -> tuple[float, float, float]:
        """Observation row of [offset, rate, width]: only the ego markings measure the width."""
        return (-1.0, 0.0, self.grid + 0.5 if self.ego else 0.0)

    @property
    def variance(self) -> float:
        return (MARKING_SIGMA_M * (1.0 + abs(self.grid + 0.5) - 0.5)) ** 2


def _observations(left: MarkingFit | None, right: MarkingFit | None) -> list[_Obs]:
    out = []
    for side, fit, index in (("left", left, EGO_LEFT), ("right", right, EGO_RIGHT)):
        if fit is not None and fit.seen:
            out.append(_Obs(side, fit, index))
    return out


def _diagonal(a: float, b: float, c: float) -> Matrix:
    return [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]]


def _side(dlc_m: float, rate: float, detected: bool, accepted: bool) -> SideState:
    return SideState(dlc_m, rate, time_to_line_crossing(dlc_m, rate), detected, accepted)


@dataclass
class LaneFilter:
    """Kalman filter of [offset, rate, lane width]; see the module docstring.

    ``track_width``: outer edges of the front tyres (m); ``marking_width``: paint width of the
    markings (m), for their inner edges.
    """

    track_width: float
    marking_width: float = DEFAULT_MARKING_WIDTH_M
    x: Vector = field(default_factory=lambda: [0.0, 0.0, 0.0])
    p: Matrix = field(default_factory=lambda: _diagonal(1.0, 1.0, 1.0))
    started: bool = False
    lane_shift: int = 0
    heading: float = 0.0
    t_last: float | None = None
    _rejected: dict[str, int] = field(default_factory=lambda: {"left": 0, "right": 0})
    _nothing_run: int = 0
    _waiting: int = 0
    _candidates: list[tuple[float, float]] = field(default_factory=list)
    _width_memory: float = DEFAULT_LANE_WIDTH_M
    _width_frames: int = 0
    _clock: FrameClock = field(default_factory=FrameClock)
    _t_accepted: float | None = None
    _heading_var: float = HEADING_SIGMA_RAD**2
    _single_last: tuple[str, float] | None = None
    _single_run: int = 0

    def _frames(self, seconds: float, minimum: int = MIN_CONFIRM_FRAMES) -> int:
        return frames_for(seconds, self._clock.interval, minimum)

    def reset(self) -> None:
        """Forget the lane (a new clip)."""
        self.started = False
        self.lane_shift = 0
        self.heading = 0.0
        self.t_last = None
        self._rejected = {"left": 0, "right": 0}
        self._nothing_run = 0
        self._waiting = 0
        self._candidates.clear()
        self._width_memory = DEFAULT_LANE_WIDTH_M
        self._width_frames = 0
        self._clock.reset()
        self._t_accepted = None
        self._heading_var = HEADING_SIGMA_RAD**2
        self._single_last = None
        self._single_run = 0

    # ------------------------------------------------------------------ one frame
    def update(
        self,
        t: float,
        left: MarkingFit | None,
        right: MarkingFit | None,
        speed: float | None,
    ) -> LaneState | None:
        """Advance to time ``t`` (s) and take this frame's markings; ``speed`` (m/s) or None.

        Returns None until the filter has started (START_CONFIRM_S of consistent frames of
        both ego markings, or ONE_SIDED_START_S with only one), and again from the frame in
        which it has coasted COAST_LIMIT_S without an accepted marking until it restarts.
        """
        obs = _observations(left, right)
        detected = {o.side for o in obs}
        self._clock.tick(t)
        if not self.started:
            self.t_last = t
            one_sided_after = self._frames(ONE_SIDED_START_S, ONE_SIDED_MIN_FRAMES)
            if not self._try_start(obs, one_sided=self._waiting >= one_sided_after, speed=speed):
                self._waiting += 1
                return None
            self._t_accepted = t
            self._take_heading(obs, speed, start=True)
            return self._state(detected, obs, 0)
        dt = 0.0 if self.t_last is None else max(t - self.t_last, 0.0)
        self.t_last = t
        self._predict(dt)
        rate_predicted = float(self.x[1])
        kept = self._associate(obs, speed, dt)
        kept_sides = {o.side for o in kept}
        for side in detected:
            self._rejected[side] = 0 if side in kept_sides else self._rejected[side] + 1
        self._nothing_run = self._nothing_run + 1 if obs and not kept else 0
        reinit_after = self._frames(REINIT_AFTER_REJECTED_S)
        if max(self._rejected.values()) >= reinit_after:
            # A marking disagrees frame after frame: the filter itself may be wrong (a false
            # start, a lane width taken from a wrong line). Restart once the markings agree.
            one_sided = self._nothing_run >= reinit_after
            if self._try_start(obs, one_sided=one_sided, speed=speed):
                self._t_accepted = t
                self._take_heading(obs, speed, start=True)
                return self._state(detected, obs, 0)
        else:
            self._candidates.clear()
        if kept:
            self._t_accepted = t
        elif self._t_accepted is not None and t - self._t_accepted > COAST_LIMIT_S:
            # Coasted too long: no estimate until the filter has restarted from the markings
            # (this frame's pair, if any, counts towards the restart).
            self._lost()
            self._try_start(obs, one_sided=False, speed=speed)
            self._waiting += 1
            return None
        for o in kept:
            self._measure(o)
        self._remember_width(kept, dt)
        self._learn_heading_noise(kept, speed, dt)
        self._take_heading(kept, speed, dt)
        # The rate cannot change faster than the lateral acceleration allows (with a margin of
        # RATE_STEP_MARGIN): a marking off by a few decimetres, inside the gate, moves the
        # offset but is not read as a lateral speed of a metre a second.
        step = RATE_STEP_MARGIN * MAX_LATERAL_ACCEL_MPS2 * dt
        self.x[1] = min(max(self.x[1], rate_predicted - step), rate_predicted + step)
        changed = self._reindex()
        if changed:
            kept = [_Obs(o.side, o.fit, o.grid - changed) for o in kept]
        return self._state(detected, kept, changed)

    # ------------------------------------------------------------------ pieces
    def _try_start(self, obs: list[_Obs], *, one_sided: bool, speed: float | None = None) -> bool:
        """(Re)start from the tracker's ego lanes once they are plausible and consistent.

        Both markings: parallel (START_PARALLEL_RAD) and, with the ``speed`` (m/s), along
        the lane (MAX_START_RATE_MPS), a lane width in LANE_WIDTH_RANGE_M, the
        same (within START_CONSISTENCY_M) for START_CONFIRM_S in a row, and so the offset.
        ``one_sided``: with no such pair, start from the single marking that best fits a lane
        of the current (or default) width.
        """
        lo, hi = LANE_WIDTH_RANGE_M
        sides = {o.side: o.fit for o in obs}
        n_confirm = self._frames(START_CONFIRM_S)
        if "left" in sides and "right" in sides:
            d_left, d_right = sides["left"].distance, sides["right"].distance
            width = d_left - d_right
            h_left, h_right = sides["left"].heading, sides["right"].heading
            parallel = abs(h_left - h_right) <= START_PARALLEL_RAD
            if speed is not None:
                rate = speed * abs(math.sin((h_left + h_right) / 2.0))
                parallel = parallel and rate <= MAX_START_RATE_MPS
            known = self._width_frames >= self._frames(WIDTH_MEMORY_MIN_S, WIDTH_MEMORY_MIN_FRAMES)
            if (
                parallel
                and lo <= width <= hi
                and (not known or abs(width - self._width_memory) <= RESTART_WIDTH_TOL_M)
            ):
                self._candidates.append((d_left, d_right))
                del self._candidates[:-n_confirm]
            else:
                self._candidates.clear()
        else:
            self._candidates.clear()
        if len(self._candidates) >= n_confirm:
            widths = [d_l - d_r for d_l, d_r in self._candidates]
            offsets = [-(d_l + d_r) / 2.0 for d_l, d_r in self._candidates]
            if (
                max(widths) - min(widths) <= START_CONSISTENCY_M
                and max(offsets) - min(offsets) <= START_CONSISTENCY_M
            ):
                self.x = [offsets[-1], 0.0, widths[-1]]
                self.p = _diagonal(INIT_OFFSET_SIGMA**2, INIT_RATE_SIGMA**2, INIT_WIDTH_SIGMA**2)
                self._started()
                return True
        if not obs:
            self._single_run = 0
            return False
        # The lane width remembered from the ego pair (the default before one was seen).
        width = self.x[2] if self.started else self._width_memory
        one = min(obs, key=lambda o: abs(abs(o.fit.distance) - width / 2.0))
        # A single marking must itself be steady over the start's frames and lie along the
        # lane, as a pair must.
        last = self._single_last
        steady = (
            last is not None
            and last[0] == one.side
            and abs(last[1] - one.fit.distance) <= START_CONSISTENCY_M
        )
        along = speed is None or speed * abs(math.sin(one.fit.heading)) <= MAX_START_RATE_MPS
        self._single_run = self._single_run + 1 if steady and along else int(along)
        self._single_last = (one.side, one.fit.distance)
        if not one_sided or self._single_run < n_confirm:
            return False
        sign = 1.0 if one.side == "left" else -1.0
        self.x = [sign * width / 2.0 - one.fit.distance, 0.0, width]
        self.p = _diagonal(ONE_SIDED_WIDTH_SIGMA**2, INIT_RATE_SIGMA**2, ONE_SIDED_WIDTH_SIGMA**2)
        self._started()
        return True

    def _remember_width(self, kept: list[_Obs], dt: float) -> None:
        """Slow memory of the lane width from frames with both ego markings accepted."""
        sides = {o.grid: o.fit.distance for o in kept}
        if EGO_LEFT in sides and EGO_RIGHT in sides:
            width = sides[EGO_LEFT] - sides[EGO_RIGHT]
            if self._width_frames == 0:
                self._width_memory = width
            else:
                gain = min(dt / WIDTH_MEMORY_S, 1.0)
                self._width_memory += gain * (width - self._width_memory)
            self._width_frames += 1

    def _lost(self) -> None:
        """Coasted too long: drop the estimate and start again as at start-up (the lane width
        remembered from the ego pair stays, the rate does not)."""
        self.started = False
        self._candidates.clear()
        self._waiting = 0
        self._t_accepted = None

    def _learn_heading_noise(self, kept: list[_Obs], speed: float | None, dt: float) -> None:
        """The heading noise of one marking, learnt over HEADING_NOISE_MEMORY_S."""
        if not kept:
            return
        heads = {o.grid: -o.fit.heading for o in kept}
        var = 0.0
        if EGO_LEFT in heads and EGO_RIGHT in heads:
            var = (heads[EGO_LEFT] - heads[EGO_RIGHT]) ** 2 / 2.0
        if speed is not None and speed >= MIN_HEADING_SPEED_MPS:
            predicted = math.asin(min(max(self.x[1] / speed, -1.0), 1.0))
            err = sum(heads.values()) / len(heads) - predicted
            var = max(var, err * err - self.p[1][1] / speed**2)
        gain = min(dt / HEADING_NOISE_MEMORY_S, 1.0)
        self._heading_var += gain * (var - self._heading_var)

    @property
    def heading_sigma(self) -> float:
        """Heading noise of one marking (rad): learnt, at least HEADING_SIGMA_RAD."""
        return max(HEADING_SIGMA_RAD, math.sqrt(self._heading_var))

    def _started(self) -> None:
        self.started = True
        self._candidates.clear()
        self._rejected = {"left": 0, "right": 0}
        self._nothing_run = 0
        self._waiting = 0

    def _predict(self, dt: float) -> None:
        # x = F x, P = F P F' + Q with F = [[1, dt, 0], [0, 1, 0], [0, 0, 1]] and Q the white
        # lateral acceleration's (offset, rate) block and the lane width's random walk.
        qa = LATERAL_ACCEL_SIGMA**2
        q01 = qa * dt**3 / 2.0
        x, p = self.x, self.p
        self.x = [x[0] + dt * x[1], x[1], x[2]]
        (p00, p01, p02), (p10, p11, p12), (p20, p21, p22) = p
        fp0 = [p00 + dt * p10, p01 + dt * p11, p02 + dt * p12]  # first row of F P
        self.p = [
            [fp0[0] + dt * fp0[1] + qa * dt**4 / 4.0, fp0[1] + q01, fp0[2]],
            [p10 + dt * p11 + q01, p11 + qa * dt**2, p12],
            [p20 + dt * p21, p21, p22 + LANE_WIDTH_WALK**2 * dt],
        ]

    def _innovation(self, o: _Obs) -> float:
        return o.fit.distance - self._predicted(o)

    def _predicted(self, o: _Obs) -> float:
        """Where the filter expects grid marking ``o.grid`` (m)."""
        return -self.x[0] + (o.grid + 0.5) * self.x[2]

    def _measure(self, o: _Obs) -> None:
        """Correct with a marking: an ego marking measures offset and width, one further out
        the offset with the width as it is (its uncertainty added to the noise)."""
        if o.ego:
            self._correct(o.fit.distance, o.row, o.variance)
            return
        k = o.grid + 0.5
        z = o.fit.distance - k * self.x[2]
        self._correct(z, o.row, o.variance + k * k * self.p[2][2])

    def _associate(self, obs: list[_Obs], speed: float | None, dt: float) -> list[_Obs]:
        """The detected markings on their nearest grid marking, outliers dropped.

        With the speed known, a marking whose direction is further off the heading the filter's
        rate implies than the heading gate is no lane marking either (a tar seam, a merged
        false line). Both gates are fixed (OUTLIER_GATE_M, HEADING_GATE_RAD) but for what one
        frame interval ``dt`` (s) of lateral acceleration can add.
        """
        offset, width = self.x[0], self.x[2]
        expected_heading = heading_gate = None
        if speed is not None and speed >= MIN_HEADING_SPEED_MPS:
            expected_heading = math.asin(min(max(self.x[1] / speed, -1.0), 1.0))
            heading_gate = HEADING_GATE_RAD + MAX_LATERAL_ACCEL_MPS2 * dt / speed
        gate = OUTLIER_GATE_M + 0.5 * MAX_LATERAL_ACCEL_MPS2 * dt * dt
        kept: dict[int, _Obs] = {}
        for o in obs:
            if expected_heading is not None and heading_gate is not None:
                if abs(-o.fit.heading - expected_heading) > heading_gate:
                    continue
            index = round((o.fit.distance + offset) / width - 0.5)
            index = min(max(index, EGO_RIGHT - OUTER_MARKINGS), EGO_LEFT + OUTER_MARKINGS)
            cand = _Obs(o.side, o.fit, index)
            nu = abs(self._innovation(cand))
            if nu > gate:
                continue
            other = kept.get(index)
            if other is None or nu < abs(self._innovation(other)):
                kept[index] = cand
        out = sorted(kept.values(), key=lambda o: -o.grid)
        if len(out) == 2:
            lo, hi = LANE_WIDTH_RANGE_M
            implied = (out[0].fit.distance - out[1].fit.distance) / (out[0].grid - out[1].grid)
            if not lo <= implied <= hi:
                out.sort(key=lambda o: abs(self._innovation(o)))
                out = out[:1]
        return out

    def _take_heading(
        self, kept: list[_Obs], speed: float | None, dt: float = 0.0, *, start: bool = False
    ) -> None:
        """Heading from the accepted markings; with the speed, a measurement of the rate.

        The markings are parallel: two headings further apart than HEADING_AGREEMENT_RAD mean
        one of them is off (a thick or worn line, a false line nearby), and only the one that
        agrees better with the filter's rate is used.
        """
        if not kept:
            return
        headings = [-o.fit.heading for o in kept]
        if speed is not None and len(headings) == 2:
            if abs(headings[0] - headings[1]) > HEADING_AGREEMENT_RAD:
                rate = self.x[1]
                headings = [min(headings, key=lambda h: abs(speed * math.sin(h) - rate))]
        self.heading = sum(headings) / len(headings)
        if speed is None:
            return
        v_meas = speed * math.sin(self.heading)
        row = (0.0, 1.0, 0.0)
        r = (max(speed, MIN_HEADING_SPEED_MPS) * self.heading_sigma) ** 2 / len(headings)
        # At a (re)start the rate is unknown: the heading gives it, ungated.
        if start or abs(v_meas - self.x[1]) <= RATE_GATE_MPS + MAX_LATERAL_ACCEL_MPS2 * dt:
            self._correct(v_meas, row, r)

    def _correct(self, z: float, h: tuple[float, float, float], r: float) -> None:
        """Kalman update with the scalar measurement ``z = h x`` of variance ``r`` (written
        out element by element: no loops, no temporaries)."""
        x = self.x
        (p00, p01, p02), (p10, p11, p12), (p20, p21, p22) = self.p
        h0, h1, h2 = h
        # h' P (a row) and P h (a column)
        a0 = h0 * p00 + h1 * p10 + h2 * p20
        a1 = h0 * p01 + h1 * p11 + h2 * p21
        a2 = h0 * p02 + h1 * p12 + h2 * p22
        s = a0 * h0 + a1 * h1 + a2 * h2 + r
        k0 = (p00 * h0 + p01 * h1 + p02 * h2) / s
        k1 = (p10 * h0 + p11 * h1 + p12 * h2) / s
        k2 = (p20 * h0 + p21 * h1 + p22 * h2) / s
        nu = z - (h0 * x[0] + h1 * x[1] + h2 * x[2])
        lo, hi = LANE_WIDTH_RANGE_M
        self.x = [x[0] + k0 * nu, x[1] + k1 * nu, min(max(x[2] + k2 * nu, lo), hi)]
        # P = (I - k h') P
        self.p = [
            [p00 - k0 * a0, p01 - k0 * a1, p02 - k0 * a2],
            [p10 - k1 * a0, p11 - k1 * a1, p12 - k1 * a2],
            [p20 - k2 * a0, p21 - k2 * a1, p22 - k2 * a2],
        ]

    def _reindex(self) -> int:
        """Move into the neighbouring lane once the centre is past a marking (+1 left)."""
        half = self.x[2] / 2.0 + REINDEX_HYSTERESIS_M
        if self.x[0] > half:
            direction = 1
        elif self.x[0] < -half:
            direction = -1
        else:
            return 0
        self.x[0] -= direction * self.x[2]
        self.lane_shift += direction
        return direction

    def _state(self, detected: set[str], kept: list[_Obs], changed: int) -> LaneState:
        offset, rate, width = self.x
        pos = lane_position(
            width / 2.0 - offset,
            -width / 2.0 - offset,
            self.heading,
            self.track_width,
            self.marking_width,
        )
        measured = {o.grid for o in kept}
        return LaneState(
            offset=offset,
            lateral_velocity=rate,
            lane_width=width,
            heading=self.heading,
            left=_side(pos.dlc_left, rate, "left" in detected, EGO_LEFT in measured),
            right=_side(pos.dlc_right, -rate, "right" in detected, EGO_RIGHT in measured),
            lane_shift=self.lane_shift,
            lane_changed=changed,
        )


class LaneFilterLike(Protocol):
    """What the pipeline calls of a lane filter: :class:`LaneFilter` or its compiled twin."""

    def update(
        self, t: float, left: MarkingFit | None, right: MarkingFit | None, speed: float | None
    ) -> LaneState | None: ...
    def reset(self) -> None: ...


# The constants the compiled filter takes from this module (and from ldw_demo.timing), by name.
_COMPILED_CONSTANTS = (
    "LATERAL_ACCEL_SIGMA",
    "LANE_WIDTH_WALK",
    "MARKING_SIGMA_M",
    "HEADING_SIGMA_RAD",
    "MIN_HEADING_SPEED_MPS",
    "INIT_OFFSET_SIGMA",
    "INIT_RATE_SIGMA",
    "INIT_WIDTH_SIGMA",
    "ONE_SIDED_WIDTH_SIGMA",
    "DEFAULT_LANE_WIDTH_M",
    "LANE_WIDTH_RANGE_M",
    "OUTLIER_GATE_M",
    "MAX_LATERAL_ACCEL_MPS2",
    "RATE_GATE_MPS",
    "RATE_STEP_MARGIN",
    "HEADING_AGREEMENT_RAD",
    "HEADING_GATE_RAD",
    "HEADING_NOISE_MEMORY_S",
    "OUTER_MARKINGS",
    "REINDEX_HYSTERESIS_M",
    "MIN_CONFIRM_FRAMES",
    "REINIT_AFTER_REJECTED_S",
    "START_CONFIRM_S",
    "START_CONSISTENCY_M",
    "START_PARALLEL_RAD",
    "MAX_START_RATE_MPS",
    "ONE_SIDED_START_S",
    "ONE_SIDED_MIN_FRAMES",
    "COAST_LIMIT_S",
    "WIDTH_MEMORY_MIN_S",
    "WIDTH_MEMORY_MIN_FRAMES",
    "WIDTH_MEMORY_S",
    "RESTART_WIDTH_TOL_M",
    "MIN_TLC_RATE_MPS",
)


def compiled_lane_filter(
    track_width: float, marking_width: float = DEFAULT_MARKING_WIDTH_M
) -> LaneFilterCore:
    """:class:`LaneFilter` in compiled code: ``update`` gives the same LaneStates to the bit
    (tests/ldw/test_lane_filter.py), for a tenth of the time."""
    constants: dict[str, object] = {name: globals()[name] for name in _COMPILED_CONSTANTS}
    constants["NOMINAL_FRAME_INTERVAL_S"] = timing.NOMINAL_FRAME_INTERVAL_S
    constants["FRAME_INTERVAL_RANGE_S"] = timing.FRAME_INTERVAL_RANGE_S
    return LaneFilterCore(
        track_width, marking_width, constants, (SideState, LaneState), lane_position
    )
