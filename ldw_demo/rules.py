"""The warning rules: when the LDW is active, and when each side warns (docs/LDW.md).

Per cycle, :class:`WarningRules` takes the vehicle's speed and turn signal and, per side, the
filtered distance to line crossing (DLC), rate of departure and TLC, and decides:

- the system state: FAULT (the frame could not be processed), STANDBY (below the speed gate,
  with a small hysteresis), UNAVAILABLE (neither marking seen recently), else ACTIVE;
- per side: UNAVAILABLE (that marking not seen within ``unseen_timeout_s``, the coasting
  limit, or not yet seen again in consecutive frames spanning RECONFIRM_S since: no warning
  there, and the status says so), SUPPRESSED (turn signal on that side, and for
  ``turn_signal_cooldown_s`` after it goes off), LATCHED (warned; waiting to re-arm), ARMED, or
  WARNING;
- a warning starts when an armed side departs (rate > 0) and either the time to line crossing
  falls to ``tlc_threshold_s`` while the DLC is inside the ISO 17361 warning threshold placement
  zone (not earlier than the earliest warning line), or the tyre reaches the line (DLC <= 0) -
  well before the latest warning line 0.3 m outside;
- a warning lasts at least ``warning_min_s`` and at most ``warning_max_s``, and ends earlier
  than the maximum once the vehicle stops departing;
- one warning per departure: the side stays LATCHED until the vehicle is back well inside the
  lane (DLC >= ``rearm_dlc_m``) and no longer about to cross (not departing, or TLC at least
  ``REARM_TLC_FACTOR`` times the threshold).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from enum import Enum, IntEnum
from typing import NamedTuple

from ldw_demo.timing import FrameClock, frames_for

KMH = 1.0 / 3.6  # m/s per km/h

# ISO 17361:2017 warning threshold placement zone for passenger cars (between the earliest and
# the latest warning lines; distances relative to the lane boundary, positive inside):
# earliest line 0.75 m inside for a rate of departure up to 0.5 m/s, 1.5 s x rate for
# 0.5-1.0 m/s, 1.5 m above 1.0 m/s; latest line 0.3 m outside.
EARLIEST_LINE_SLOW_M = 0.75
EARLIEST_LINE_SLOW_MAX_RATE = 0.5
EARLIEST_LINE_RATE_FACTOR_S = 1.5
EARLIEST_LINE_FAST_MIN_RATE = 1.0
EARLIEST_LINE_FAST_M = 1.5
LATEST_WARNING_LINE_M = -0.3
# The tyre reaching the line triggers a warning whatever the TLC (DLC <= this, m).
LINE_REACHED_DLC_M = 0.0

# Defaults, as the LDW requirements set them: speed gate 60 km/h, TLC threshold 1 s.
DEFAULT_SPEED_GATE_KMH = 60.0
DEFAULT_TLC_THRESHOLD_S = 1.0
# The gate opens at the speed gate and closes this much below it (km/h): no flicker at a
# steady speed near the gate (design choice).
SPEED_GATE_HYSTERESIS_KMH = 2.0
# openpilot selfdrive/controls/lib/ldw.py: 5 s blinker cooldown.
DEFAULT_TURN_SIGNAL_COOLDOWN_S = 5.0
# A marking not seen for longer than this makes its side unavailable (s): 10 frames at 20 Hz,
# longer than the gap between two dashes at highway speed (9.14 m at 27.8 m/s: 0.33 s).
DEFAULT_UNSEEN_TIMEOUT_S = 0.5
# Re-arm when back this far inside the lane (m): more than the lane keeping weave of the
# synthetic drive takes from a 3.6 m lane's 0.85 m, well inside the 0.75 m earliest line.
DEFAULT_REARM_DLC_M = 0.3
# ... and no longer about to cross: TLC at least this many times the threshold.
REARM_TLC_FACTOR = 2.0
# A side that was unavailable comes back only once its marking has been seen in consecutive
# frames spanning this long (3 frames at 20 frames/s), and in no fewer than
# MIN_CONFIRM_FRAMES frames: one frame after a gap (an intersection) arms nothing.
RECONFIRM_S = 0.15
MIN_CONFIRM_FRAMES = 2
# Warning duration (s): long enough to be seen on the 50 ms status stream and in the cluster;
# at most 2.5 s, as production systems do (e.g. BMW/MINI lane departure warning manual).
DEFAULT_WARNING_MIN_S = 1.0
DEFAULT_WARNING_MAX_S = 2.5

SIDES = ("left", "right")
TURN_SIGNALS = ("off", *SIDES)


class SystemState(IntEnum):
    """LDW_Status.SystemState of ldw.dbc (the values are the DBC's)."""

    OFF = 0
    STANDBY = 1
    ACTIVE = 2
    UNAVAILABLE = 3
    FAULT = 4


class SideStatus(Enum):
    """What one side is doing after a cycle."""

    INACTIVE = "inactive"  # the system is not active
    UNAVAILABLE = "unavailable"
    SUPPRESSED = "suppressed"
    ARMED = "armed"
    WARNING = "warning"
    LATCHED = "latched"


def earliest_warning_line(rate: float) -> float:
    """ISO 17361 earliest warning line for passenger cars (m inside the lane boundary)."""
    if rate <= EARLIEST_LINE_SLOW_MAX_RATE:
        return EARLIEST_LINE_SLOW_M
    if rate <= EARLIEST_LINE_FAST_MIN_RATE:
        return EARLIEST_LINE_RATE_FACTOR_S * rate
    return EARLIEST_LINE_FAST_M


@dataclass(frozen=True)
class RuleConfig:
    """The knobs of the rules (units in the names)."""

    speed_gate_kmh: float = DEFAULT_SPEED_GATE_KMH
    tlc_threshold_s: float = DEFAULT_TLC_THRESHOLD_S
    turn_signal_cooldown_s: float = DEFAULT_TURN_SIGNAL_COOLDOWN_S
    unseen_timeout_s: float = DEFAULT_UNSEEN_TIMEOUT_S
    rearm_dlc_m: float = DEFAULT_REARM_DLC_M
    warning_min_s: float = DEFAULT_WARNING_MIN_S
    warning_max_s: float = DEFAULT_WARNING_MAX_S

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not isinstance(value, int | float) or not value == value or value < 0.0:
                raise ValueError(f"LDW rule setting {f.name} must be >= 0, got {value!r}")
        if self.tlc_threshold_s <= 0.0:
            raise ValueError(f"tlc_threshold_s must be positive, got {self.tlc_threshold_s}")
        if self.warning_max_s < self.warning_min_s:
            raise ValueError(
                f"warning_max_s ({self.warning_max_s}) must be >= warning_min_s "
                f"({self.warning_min_s})"
            )

    def to_dict(self) -> dict[str, float]:
        return {f.name: float(getattr(self, f.name)) for f in fields(self)}


class SideInput(NamedTuple):
    """One side for one cycle: DLC (m), rate of departure (m/s), TLC (s or None) and whether
    the marking was seen (detected and accepted) in this frame."""

    dlc: float
    rate: float
    tlc: float | None
    seen: bool


@dataclass(frozen=True)
class Onset:
    """A warning that started this cycle, with the values that triggered it."""

    side: str
    t: float
    dlc: float
    rate: float
    tlc: float | None
    reason: str  # "tlc" or "line"


class RuleOutput(NamedTuple):
    """The decision of one cycle."""

    state: SystemState
    warning: dict[str, bool]
    status: dict[str, SideStatus]
    available: dict[str, bool]
    onsets: tuple[Onset, ...]


@dataclass
class _Side:
    last_seen: float | None = None
    signal_off_at: float | None = None  # when the turn signal on this side last went off
    signal_on: bool = False
    warning_since: float | None = None
    latched: bool = False
    seen_run: int = 0  # consecutive frames seen
    confirmed: bool = False  # seen in enough consecutive frames since it was last unavailable


@dataclass
class WarningRules:
    """The rule state machine; :meth:`step` once per cycle."""

    config: RuleConfig = field(default_factory=RuleConfig)
    _sides: dict[str, _Side] = field(default_factory=lambda: {s: _Side() for s in SIDES})
    _gate_open: bool = False
    _clock: FrameClock = field(default_factory=FrameClock)

    def reset(self) -> None:
        self._sides = {s: _Side() for s in SIDES}
        self._gate_open = False
        self._clock.reset()

    def step(
        self,
        t: float,
        speed_mps: float | None,
        turn_signal: str,
        sides: dict[str, SideInput] | None,
        fault: bool = False,
    ) -> RuleOutput:
        """One cycle at time ``t`` (s); ``sides`` None when there is no lane estimate yet;
        ``speed_mps`` None without a speed signal (standby)."""
        if turn_signal not in TURN_SIGNALS:
            raise ValueError(f"turn_signal must be 'off', 'left' or 'right', got {turn_signal!r}")
        cfg = self.config
        self._clock.tick(t)
        n_confirm = frames_for(RECONFIRM_S, self._clock.interval, MIN_CONFIRM_FRAMES)
        available: dict[str, bool] = {}
        for name, side in self._sides.items():
            on = turn_signal == name
            if side.signal_on and not on:
                side.signal_off_at = t
            side.signal_on = on
            if sides is not None and sides[name].seen:
                side.last_seen = t
                side.seen_run += 1
            else:
                side.seen_run = 0
            recent = side.last_seen is not None and t - side.last_seen <= cfg.unseen_timeout_s
            if not recent:
                side.confirmed = False
            elif side.seen_run >= n_confirm:
                side.confirmed = True
            available[name] = recent and side.confirmed
        self._update_gate(speed_mps)
        if fault:
            state = SystemState.FAULT
        elif not self._gate_open:
            state = SystemState.STANDBY
        elif sides is None or not any(available.values()):
            state = SystemState.UNAVAILABLE
        else:
            state = SystemState.ACTIVE
        warning: dict[str, bool] = {}
        status: dict[str, SideStatus] = {}
        onsets: list[Onset] = []
        for name, side in self._sides.items():
            if state is not SystemState.ACTIVE or sides is None:
                side.warning_since = None
                warning[name] = False
                status[name] = (
                    SideStatus.UNAVAILABLE
                    if state is SystemState.UNAVAILABLE
                    else SideStatus.INACTIVE
                )
                continue
            inp = sides[name]
            status[name], onset = self._side_step(t, name, side, inp, available[name])
            warning[name] = status[name] is SideStatus.WARNING
            if onset is not None:
                onsets.append(onset)
        return RuleOutput(state, warning, status, available, tuple(onsets))

    # ------------------------------------------------------------------ pieces
    def _update_gate(self, speed_mps: float | None) -> None:
        if speed_mps is None:
            # No speed signal: the gate cannot be judged open (standby).
            self._gate_open = False
            return
        kmh = speed_mps / KMH
        gate = self.config.speed_gate_kmh
        if self._gate_open:
            self._gate_open = kmh >= gate - SPEED_GATE_HYSTERESIS_KMH
        else:
            self._gate_open = kmh >= gate

    def _suppressed(self, t: float, side: _Side) -> bool:
        if side.signal_on:
            return True
        off = side.signal_off_at
        return off is not None and t - off < self.config.turn_signal_cooldown_s

    def _side_step(
        self, t: float, name: str, side: _Side, inp: SideInput, available: bool
    ) -> tuple[SideStatus, Onset | None]:
        cfg = self.config
        if side.warning_since is not None:
            age = t - side.warning_since
            departing = inp.rate > 0.0 and inp.dlc < cfg.rearm_dlc_m
            if age < cfg.warning_min_s or (departing and age < cfg.warning_max_s):
                return SideStatus.WARNING, None
            side.warning_since = None
        if side.latched and self._rearmed(inp):
            side.latched = False
        if not available:
            return SideStatus.UNAVAILABLE, None
        if self._suppressed(t, side):
            return SideStatus.SUPPRESSED, None
        if side.latched:
            return SideStatus.LATCHED, None
        reason = self._trigger(inp)
        if reason is None:
            return SideStatus.ARMED, None
        side.warning_since = t
        side.latched = True
        return SideStatus.WARNING, Onset(name, t, inp.dlc, inp.rate, inp.tlc, reason)

    def _trigger(self, inp: SideInput) -> str | None:
        if not inp.rate > 0.0:
            return None
        if inp.dlc <= LINE_REACHED_DLC_M:
            return "line"
        tlc = inp.tlc
        in_zone = inp.dlc <= earliest_warning_line(inp.rate)
        if in_zone and tlc is not None and tlc <= self.config.tlc_threshold_s:
            return "tlc"
        return None

    def _rearmed(self, inp: SideInput) -> bool:
        cfg = self.config
        if inp.dlc < cfg.rearm_dlc_m:
            return False
        return inp.tlc is None or inp.tlc >= REARM_TLC_FACTOR * cfg.tlc_threshold_s
