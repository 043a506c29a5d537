"""The LDW on pyroneld.synth's named scenarios, judged against their ground truth.

- Every departure at 0.1-0.8 m/s, at 72 and 100 km/h, straight and in the curves, gets exactly
  one warning, on its side, with the true DLC at the warning inside the ISO 17361 warning
  threshold placement zone for the true rate of departure (conftest's oracle of the zone).
- No warning at all in lane keeping, the lane changes with the turn signal and below the
  speed gate.
- The lateral offset's RMS error against the truth on the clean drives is within the 5 cm goal.

Each scenario runs in full on python-can's virtual bus (conftest.scenario_run).
"""

from __future__ import annotations

from collections.abc import Callable

import pytest

from ldw_demo.runner import RunResult
from pyroneld.synth import scenario_names
from pyroneld.synth.scenarios import CURVE_RADII_M, DRIFT_RATES_MPS, DRIFT_SPEEDS_KMH

from .conftest import ISO_LATEST_M, iso_earliest_m

DRIFTS = [
    f"drift_{side}_{rate:g}mps_{speed:g}kmh"
    for side in ("left", "right")
    for speed in DRIFT_SPEEDS_KMH
    for rate in DRIFT_RATES_MPS
]
CURVES = [f"curve_r{r:g}_drift_{side}" for r in CURVE_RADII_M for side in ("left", "right")]
QUIET = ["lane_keeping", "below_speed_gate", *scenario_names(tag="lane_change")]
# The required accuracy of the lateral offset on the clean drive (m RMS).
OFFSET_RMS_GOAL_M = 0.05

Run = Callable[[str], RunResult]


@pytest.mark.slow
@pytest.mark.parametrize("name", DRIFTS + CURVES)
def test_every_departure_is_warned_once_inside_the_iso_zone(name: str, scenario_run: Run) -> None:
    result = scenario_run(name)
    (seg,) = result.segments
    side = "left" if "_drift_left" in name or name.startswith("drift_left") else "right"
    assert seg.departures_expected == 1
    assert seg.departures_warned == 1 and seg.missed_departures == 0
    assert seg.warnings_issued == 1 and seg.false_warnings == 0
    (warning,) = seg.warnings
    assert warning["side"] == side
    rate = warning["truth_rate"]
    assert rate > 0.0
    assert ISO_LATEST_M <= warning["truth_dlc"] <= iso_earliest_m(rate), warning
    # The warning is on the bus: LDW_Status carried it in the cycle of the onset.
    onset = next(r for r in result.records if abs(r.t - warning["t"]) < 1e-9 and r.segment == 0)
    assert getattr(onset, f"warning_{side}")
    assert onset.frames_failed == 0 and onset.frames_sent == 3


@pytest.mark.slow
@pytest.mark.parametrize("name", QUIET)
def test_no_warning_where_none_is_due(name: str, scenario_run: Run) -> None:
    result = scenario_run(name)
    (seg,) = result.segments
    assert seg.warnings_issued == 0, seg.warnings
    assert not any(r.warning_left or r.warning_right for r in result.records)
    if name == "below_speed_gate":
        assert seg.departures_expected == 0 and len(seg.departures) == 2
        assert all(r.state == "STANDBY" for r in result.records)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["lane_keeping", *DRIFTS[::3], *CURVES, *QUIET[2:]])
def test_offset_rms_error_on_clean_drives(name: str, scenario_run: Run) -> None:
    (seg,) = scenario_run(name).segments
    rms = seg.rms["offset_m"]
    assert rms is not None and rms <= OFFSET_RMS_GOAL_M, seg.rms
    # The lane the estimate is in agrees with the truth but for a few frames at a lane change.
    assert seg.lane_mismatch_frames <= 5
