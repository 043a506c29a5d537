"""The exact edges of the LDW warning rules (ldw_demo.rules), one per rule.

Each case sits on a threshold of the rule and states by hand which side of it counts:
the line reached at DLC = 0, the TLC at exactly the threshold, the zone at exactly the
earliest warning line, the speed gate's hysteresis, the turn-signal cooldown at exactly 5 s,
the unseen timeout at exactly 0.5 s, the warning's maximum length, the re-arm TLC factor.
Each case starts from rules whose markings are already confirmed (seen in the consecutive
frames a side needs to become available), so only the edge under test decides.
"""

from __future__ import annotations

from ldw_demo.rules import (
    KMH,
    MIN_CONFIRM_FRAMES,
    RECONFIRM_S,
    SideInput,
    SideStatus,
    SystemState,
    WarningRules,
)
from ldw_demo.timing import NOMINAL_FRAME_INTERVAL_S, frames_for

FAST = 100.0 * KMH
CENTRED = SideInput(dlc=0.85, rate=0.0, tlc=None, seen=True)


def step(rules, t, left=CENTRED, speed=FAST, signal="off"):
    return rules.step(t, speed, signal, {"left": left, "right": CENTRED})


def primed(t0: float = 0.0, speed: float = FAST) -> WarningRules:
    """New rules after both markings were seen, centred, in the frames that confirm them
    (RECONFIRM_S at 20 frames/s), the last one a frame before ``t0``."""
    rules = WarningRules()
    dt = NOMINAL_FRAME_INTERVAL_S
    for k in range(frames_for(RECONFIRM_S, dt, MIN_CONFIRM_FRAMES), 0, -1):
        step(rules, t0 - k * dt, speed=speed)
    return rules


def test_the_line_is_reached_at_dlc_zero() -> None:
    out = step(primed(), 0.0, SideInput(dlc=0.0, rate=0.1, tlc=None, seen=True))
    assert out.warning["left"] and out.onsets[0].reason == "line"


def test_tlc_at_exactly_the_threshold_warns() -> None:
    # rate 0.3 m/s: the zone reaches 0.75 m; DLC 0.3 m is inside, TLC = 1.0 s = threshold
    out = step(primed(), 0.0, SideInput(dlc=0.3, rate=0.3, tlc=1.0, seen=True))
    assert out.warning["left"] and out.onsets[0].reason == "tlc"


def test_dlc_at_exactly_the_earliest_warning_line_is_in_the_zone() -> None:
    out = step(primed(), 0.0, SideInput(dlc=0.75, rate=0.3, tlc=0.5, seen=True))
    assert out.warning["left"] and out.onsets[0].reason == "tlc"


def test_speed_gate_has_2_kmh_of_hysteresis() -> None:
    rules = primed(speed=60.0 * KMH)
    assert step(rules, 0.0, speed=60.0 * KMH).state is SystemState.ACTIVE
    assert step(rules, 0.1, speed=59.0 * KMH).state is SystemState.ACTIVE  # >= 60 - 2
    assert step(rules, 0.2, speed=57.0 * KMH).state is SystemState.STANDBY
    assert step(rules, 0.3, speed=59.0 * KMH).state is SystemState.STANDBY  # < 60 to reopen


def test_turn_signal_cooldown_ends_at_exactly_5_s() -> None:
    rules = primed(1.0)
    departing = SideInput(dlc=0.3, rate=0.3, tlc=1.0, seen=True)
    step(rules, 1.0, signal="left")
    step(rules, 2.0)  # the signal goes off at t = 2 s
    assert step(rules, 6.5, departing).status["left"] is SideStatus.SUPPRESSED
    assert step(rules, 7.0, departing).warning["left"]  # 7 - 2 = 5 s: no longer suppressed


def test_a_side_stays_available_for_exactly_the_unseen_timeout() -> None:
    rules = primed(1.0)
    step(rules, 1.0)
    unseen = SideInput(dlc=0.85, rate=0.0, tlc=None, seen=False)
    assert step(rules, 1.5, unseen).available["left"]  # 0.5 s <= 0.5 s
    assert not step(rules, 1.55, unseen).available["left"]


def test_a_warning_ends_at_warning_max_s_even_while_departing() -> None:
    rules = primed()
    departing = SideInput(dlc=0.1, rate=0.2, tlc=0.5, seen=True)
    assert step(rules, 0.0, departing).warning["left"]
    assert step(rules, 2.4, departing).warning["left"]
    assert not step(rules, 2.5, departing).warning["left"]


def test_rearming_needs_tlc_of_twice_the_threshold() -> None:
    rules = primed()
    step(rules, 0.0, SideInput(dlc=0.0, rate=0.1, tlc=None, seen=True))  # warns, latches
    back = SideInput(dlc=0.5, rate=0.2, tlc=1.5, seen=True)  # DLC ok, TLC 1.5 s < 2 x 1 s
    assert step(rules, 3.0, back).status["left"] is SideStatus.LATCHED
    away = SideInput(dlc=0.5, rate=0.2, tlc=2.0, seen=True)
    assert step(rules, 3.1, away).status["left"] is SideStatus.ARMED
