"""The trackers on the synthetic scenarios: accuracy against the raw network output,
RONELDv2 against RONELD, and lane changes, also with the crossed marking missed.

The numbers these tests see are the ones docs/EVALUATION.md ("Synthetic scenarios") reports,
from ``python tools/synth/evaluate.py``. The oracle is the ground truth the simulator knows.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pyroneld._core", reason="the compiled tracker extension is not built")

from synth.evaluate import (  # noqa: E402
    HARD_SCENARIOS,
    MISSED_LANE_CHANGE_SCENARIOS,
    PRESETS,
    ScenarioResult,
    run,
)

from pyroneld.metrics import REPORT_THRESHOLDS  # noqa: E402
from pyroneld.synth import make_scenario  # noqa: E402
from pyroneld.synth.scenarios import lane_change  # noqa: E402

pytestmark = pytest.mark.slow

# The strictest threshold the papers report: where the raw output's lanes fall short most.
STRICT = max(REPORT_THRESHOLDS)
LANE_CHANGE_SEEDS = range(3)
# Spec section 2.7, linear weights: an old track that was in an ego map for T frames has weight
# about T e^2 c N; a new ego-map track gains e^2 c N per frame while the old one, now in a far
# map, gains c N, so the new one overtakes after k = T e^2 / (e^2 - 1) = 1.16 T frames.
LINEAR_OVERTAKE_PER_EGO_FRAME = np.e**2 / (np.e**2 - 1.0)
# The per-frame weights are not quite equal (the far-right line has fewer points than an ego
# line; the old line's weight grows a little more while the crossed marking is missed): within
# 10 % of that figure.
LINEAR_OVERTAKE_TOL = 0.1


@pytest.fixture(scope="module")
def hard() -> dict[str, ScenarioResult]:
    return {name: run(make_scenario(name, seed=0)) for name in HARD_SCENARIOS}


@pytest.fixture(scope="module")
def lane_changes() -> list[ScenarioResult]:
    return [
        run(lane_change(side, seed=seed), PRESETS)
        for side in ("left", "right")
        for seed in LANE_CHANGE_SEEDS
    ]


@pytest.fixture(scope="module")
def missed_lane_changes() -> list[ScenarioResult]:
    return [
        run(make_scenario(name, seed=seed), PRESETS)
        for name in MISSED_LANE_CHANGE_SCENARIOS
        for seed in LANE_CHANGE_SEEDS
    ]


@pytest.mark.parametrize("name", HARD_SCENARIOS)
def test_both_trackers_beat_the_raw_network_output(
    hard: dict[str, ScenarioResult], name: str
) -> None:
    r = hard[name]
    for preset in PRESETS:
        assert r.accuracy(preset, STRICT) > r.accuracy("original", STRICT), (name, preset)


# Where RONELDv2 is at least as accurate as RONELD at every reported threshold, for every seed
# measured (docs/EVALUATION.md): the degraded network of an unfamiliar road (where the paper
# finds tracking helps most, its cross-dataset test), night, and road works. On `noisy` the sign
# changes from seed to seed and at IoU 0.5 on `occlusion` RONELD is ahead; docs/EVALUATION.md
# reports those figures and, for `occlusion`, the cause (lanes left at IoU 0.50 by a car hiding
# their far end, tipped below it by the variance step's hill climb at the map's dimmed bottom
# rows).
V2_AT_LEAST_AS_ACCURATE = ("unfamiliar_road", "night", "roadworks")


@pytest.mark.parametrize("name", V2_AT_LEAST_AS_ACCURATE)
def test_roneldv2_is_at_least_as_accurate_as_roneld(
    hard: dict[str, ScenarioResult], name: str
) -> None:
    r = hard[name]
    for t in REPORT_THRESHOLDS:
        assert r.accuracy("roneldv2", t) >= r.accuracy("roneld", t), (name, t)


def test_roneldv2_is_without_the_ego_lanes_for_fewer_frames_around_a_lane_change(
    lane_changes: list[ScenarioResult],
) -> None:
    v2 = [r.disruption_frames("roneldv2") for r in lane_changes]
    old = [r.disruption_frames("roneld") for r in lane_changes]
    assert all(a is not None and b is not None and a <= b for a, b in zip(v2, old, strict=True))
    assert sum(a for a in v2 if a is not None) < sum(b for b in old if b is not None)


def test_both_trackers_adopt_the_new_ego_lanes_within_a_second(
    lane_changes: list[ScenarioResult],
) -> None:
    for r in lane_changes:
        for preset in PRESETS:
            frames = r.adoption_frames(preset)
            assert frames is not None and frames <= r.fps, (r.name, r.seed, preset, frames)


def test_roneldv2_adopts_the_new_ego_lanes_in_fewer_frames_when_the_crossed_marking_returns(
    missed_lane_changes: list[ScenarioResult],
) -> None:
    # The paper's case for EWMA weights: the crossed marking, missed while under the vehicle,
    # comes back as a new track next to the old line still in view. Counted from the maps' swap
    # and from the marking's return.
    for r in missed_lane_changes:
        assert r.marking_back_frame is not None and r.lane_change_frame is not None
        assert r.marking_back_frame > r.lane_change_frame
        for since in (r.lane_change_frame, r.marking_back_frame):
            v2 = r.adoption_frames("roneldv2", since=since)
            old = r.adoption_frames("roneld", since=since)
            assert v2 is not None and old is not None and v2 < old, (r.name, r.seed, since, v2, old)


def test_linear_weights_keep_the_old_line_for_1_16_times_its_frames_as_an_ego_line(
    missed_lane_changes: list[ScenarioResult],
) -> None:
    # Seeds 0-2 keep RONELD's track of the old line through the change (35 of seeds 0-19 do; in
    # the other 5 it restarts as a far-right line leaving the image and RONELD adopts after 4-8
    # frames, docs/EVALUATION.md): the figures are deterministic per seed.
    for r in missed_lane_changes:
        assert r.lane_change_frame is not None
        # The old line was in an ego map from frame 0 until the swap.
        expect = LINEAR_OVERTAKE_PER_EGO_FRAME * r.lane_change_frame
        got = r.adoption_frames_after_return("roneld")
        assert got is not None and abs(got - expect) <= LINEAR_OVERTAKE_TOL * expect, (
            r.name,
            r.seed,
            got,
            expect,
        )
        # EWMA (alpha 0.5): after the swap the old line's weight falls to its far-map per-frame
        # weight c N within a few frames; the returning marking starts at 0.5 e^2 c N, ahead at
        # once.
        assert r.adoption_frames_after_return("roneldv2") == 0, (r.name, r.seed)
