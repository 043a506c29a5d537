"""The warning rules on hand-made cycles: gate, zone, TLC, turn signal, availability, re-arm.

Oracle: the LDW requirements' numbers (docs/LDW.md) and ISO 17361 (conftest.iso_earliest_m),
worked out per case.
"""

from __future__ import annotations

import pytest

from ldw_demo.rules import (
    KMH,
    MIN_CONFIRM_FRAMES,
    RECONFIRM_S,
    RuleConfig,
    RuleOutput,
    SideInput,
    SideStatus,
    SystemState,
    WarningRules,
    earliest_warning_line,
)
from ldw_demo.timing import frames_for

from .conftest import iso_earliest_m

DT = 0.05
FAST = 100.0 * KMH
CENTRED = SideInput(dlc=0.85, rate=0.0, tlc=None, seen=True)


def side(dlc: float, rate: float, seen: bool = True) -> SideInput:
    tlc = None if rate < 0.02 else max(dlc, 0.0) / rate
    return SideInput(dlc=dlc, rate=rate, tlc=tlc, seen=seen)


def step(
    rules: WarningRules,
    t: float,
    left: SideInput = CENTRED,
    right: SideInput = CENTRED,
    speed: float = FAST,
    signal: str = "off",
) -> RuleOutput:
    return rules.step(t, speed, signal, {"left": left, "right": right})


def primed(rules: WarningRules, speed: float = FAST) -> WarningRules:
    """``rules`` after both markings were seen in the frames a side needs to become available
    (RECONFIRM_S at 20 frames/s), ending one cycle before t = 0."""
    n = frames_for(RECONFIRM_S, DT, MIN_CONFIRM_FRAMES)
    for k in range(n, 0, -1):
        step(rules, -k * DT, speed=speed)
    return rules


def departure(
    rules: WarningRules, t0: float, rate: float, dlc0: float, signal: str = "off"
) -> list[tuple[float, RuleOutput]]:
    """Drive the left side towards its line at ``rate`` from DLC ``dlc0`` down to -0.3 m."""
    out = []
    t, d = t0, dlc0
    while d > -0.3:
        out.append(
            (d, step(rules, t, left=side(d, rate), right=side(1.7 - d, -rate), signal=signal))
        )
        t += DT
        d -= rate * DT
    return out


@pytest.mark.parametrize("rate", [0.1, 0.3, 0.5, 0.6, 0.9, 1.0, 1.2, 2.0])
def test_earliest_warning_line_is_iso_17361s(rate: float) -> None:
    assert earliest_warning_line(rate) == pytest.approx(iso_earliest_m(rate))


@pytest.mark.parametrize("rate", [0.1, 0.3, 0.5, 0.8])
def test_one_warning_per_departure_at_the_tlc_threshold(rate: float) -> None:
    rules = primed(WarningRules())
    trace = departure(rules, 0.0, rate, 0.85)
    onsets = [(dlc_now, onset) for dlc_now, out in trace for onset in out.onsets]
    assert len(onsets) == 1
    dlc_at = onsets[0][0]
    # TLC <= 1 s first holds at DLC <= rate * 1 s; one cycle of movement at most before that.
    assert rate * 1.0 - rate * DT - 1e-9 <= dlc_at <= rate * 1.0 + 1e-9
    assert -0.3 <= dlc_at <= iso_earliest_m(rate)
    assert onsets[0][1].side == "left" and onsets[0][1].reason == "tlc"


def test_never_earlier_than_the_earliest_line() -> None:
    # A 5 s TLC threshold would warn at DLC 1.0 for 0.2 m/s; the zone holds it to 0.75 m.
    rules = primed(WarningRules(RuleConfig(tlc_threshold_s=5.0)))
    trace = departure(rules, 0.0, 0.2, 1.2)
    first = next(d for d, out in trace if out.onsets)
    assert first <= 0.75 + 1e-9
    assert first > 0.75 - 0.2 * DT - 1e-9


def test_reaching_the_line_warns_whatever_the_tlc() -> None:
    # 0.015 m/s: too slow for a TLC (below 0.02 m/s); the line itself triggers.
    rules = primed(WarningRules())
    trace = departure(rules, 0.0, 0.015, 0.05)
    first = next((d, out) for d, out in trace if out.onsets)
    assert first[0] <= 0.0 + 1e-9 and first[1].onsets[0].reason == "line"


def test_below_the_speed_gate_nothing_warns_and_the_gate_has_hysteresis() -> None:
    rules = primed(WarningRules(), speed=59.0 * KMH)
    out = step(rules, 0.0, left=side(-0.2, 0.5), speed=59.0 * KMH)
    assert out.state is SystemState.STANDBY and not out.warning["left"]
    assert out.status["left"] is SideStatus.INACTIVE
    assert step(rules, DT, speed=61.0 * KMH).state is SystemState.ACTIVE
    assert step(rules, 2 * DT, speed=58.5 * KMH).state is SystemState.ACTIVE  # within 2 km/h
    assert step(rules, 3 * DT, speed=57.5 * KMH).state is SystemState.STANDBY


def test_the_turn_signal_suppresses_its_side_and_a_cooldown_follows() -> None:
    cooldown = 5.0
    rules = primed(WarningRules(RuleConfig(turn_signal_cooldown_s=cooldown)))
    on = step(rules, 0.0, left=side(0.1, 0.5), right=side(0.1, 0.5), signal="left")
    assert on.status["left"] is SideStatus.SUPPRESSED and not on.warning["left"]
    assert on.warning["right"]  # the other side still warns
    off_at = DT
    assert step(rules, off_at, left=side(0.1, 0.5)).status["left"] is SideStatus.SUPPRESSED
    late = step(rules, off_at + cooldown - DT, left=side(0.1, 0.5))
    assert late.status["left"] is SideStatus.SUPPRESSED
    after = step(rules, off_at + cooldown + DT, left=side(0.1, 0.5))
    assert after.warning["left"] and after.onsets[0].side == "left"


def test_a_side_not_seen_recently_is_unavailable_not_silent() -> None:
    rules = primed(WarningRules(RuleConfig(unseen_timeout_s=0.5)))
    step(rules, 0.0)
    t = 0.0
    for _ in range(10):  # left not seen for 0.5 s: still available
        t += DT
        out = step(rules, t, left=side(0.85, 0.0, seen=False))
    assert out.available["left"]
    t += DT
    out = step(rules, t, left=side(0.1, 0.5, seen=False))
    assert out.status["left"] is SideStatus.UNAVAILABLE and not out.available["left"]
    assert not out.warning["left"]
    assert out.state is SystemState.ACTIVE  # the right side still works
    for _ in range(11):
        t += DT
        out = step(rules, t, left=side(0.85, 0.0, seen=False), right=side(0.85, 0.0, seen=False))
    assert out.state is SystemState.UNAVAILABLE
    assert rules.step(t + DT, FAST, "off", None).state is SystemState.UNAVAILABLE


def test_rearm_only_back_well_inside_and_then_a_new_departure_warns() -> None:
    rules = primed(WarningRules())
    trace = departure(rules, 0.0, 0.5, 0.85)
    assert sum(len(o.onsets) for _, o in trace) == 1
    t = len(trace) * DT
    # Back in, slowly: latched until DLC >= 0.3 m while not departing.
    d = -0.3
    statuses = []
    while d < 0.85:
        out = step(rules, t, left=side(d, -0.4), right=side(1.7 - d, 0.4))
        statuses.append((d, out.status["left"]))
        t += DT
        d += 0.4 * DT
    latched = [d for d, s in statuses if s is SideStatus.LATCHED]
    armed = [d for d, s in statuses if s is SideStatus.ARMED]
    assert latched and max(latched) < 0.3 <= min(armed)
    second = departure(rules, t, 0.5, 0.85)
    assert sum(len(o.onsets) for _, o in second) == 1


def test_a_warning_lasts_between_its_minimum_and_maximum() -> None:
    cfg = RuleConfig(warning_min_s=1.0, warning_max_s=2.5)
    rules = primed(WarningRules(cfg))
    out = step(rules, 0.0, left=side(0.4, 0.5))
    assert out.warning["left"]
    # Moving back at once: the warning still lasts 1 s.
    assert step(rules, 0.95, left=side(0.5, -0.2)).warning["left"]
    assert not step(rules, 1.05, left=side(0.5, -0.2)).warning["left"]
    # Still departing: on until 2.5 s.
    rules = primed(WarningRules(cfg))
    step(rules, 0.0, left=side(0.4, 0.5))
    assert step(rules, 2.45, left=side(-0.2, 0.1)).warning["left"]
    assert not step(rules, 2.55, left=side(-0.25, 0.1)).warning["left"]


def test_a_fault_is_reported() -> None:
    rules = primed(WarningRules())
    out = rules.step(0.0, FAST, "off", None, fault=True)
    assert out.state is SystemState.FAULT and not any(out.warning.values())


def test_bad_settings_and_inputs_are_named() -> None:
    with pytest.raises(ValueError, match="tlc_threshold_s"):
        RuleConfig(tlc_threshold_s=0.0)
    with pytest.raises(ValueError, match="speed_gate_kmh"):
        RuleConfig(speed_gate_kmh=-1.0)
    with pytest.raises(ValueError, match="warning_max_s"):
        RuleConfig(warning_min_s=3.0, warning_max_s=2.0)
    with pytest.raises(ValueError, match="turn_signal"):
        WarningRules().step(0.0, FAST, "hazard", None)
