"""The trackers on the synthetic scenarios (issue 4): accuracy against the raw network output,
RONELDv2 against RONELD, and lane changes.

The numbers these tests see are the ones docs/EVALUATION.md ("Synthetic scenarios") reports,
from ``python -m pyroneld.synth.evaluate``. The oracle is the ground truth the simulator knows.
"""

from __future__ import annotations

import pytest

pytest.importorskip("pyroneld._core", reason="the compiled tracker extension is not built")

from pyroneld.metrics import REPORT_THRESHOLDS  # noqa: E402
from pyroneld.synth import make_scenario  # noqa: E402
from pyroneld.synth.evaluate import HARD_SCENARIOS, PRESETS, ScenarioResult, run  # noqa: E402
from pyroneld.synth.scenarios import lane_change  # noqa: E402

pytestmark = pytest.mark.slow

# The strictest threshold the papers report: where the raw output's lanes fall short most.
STRICT = max(REPORT_THRESHOLDS)
LANE_CHANGE_SEEDS = range(3)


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


@pytest.mark.parametrize("name", HARD_SCENARIOS)
def test_both_trackers_beat_the_raw_network_output(
    hard: dict[str, ScenarioResult], name: str
) -> None:
    r = hard[name]
    for preset in PRESETS:
        assert r.accuracy(preset, STRICT) > r.accuracy("original", STRICT), (name, preset)


# Where RONELDv2 is at least as accurate as RONELD at every reported threshold, for every seed
# measured (docs/EVALUATION.md): the degraded network of an unfamiliar road (where the paper
# finds tracking helps most, its cross-dataset test), night, and road works. On `noisy` and, at
# IoU 0.5, on `occlusion`, RONELD is ahead (the merge step lags lanes that move sideways);
# docs/EVALUATION.md reports those figures too.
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
