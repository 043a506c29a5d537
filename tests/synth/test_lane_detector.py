"""The simulated lane-output detector (pyroneld.synth.lane_detector).

Checked against the simulator's own ground truth: the clean level reproduces it (CULane F1
1.0, x within a few px), each spoiling knob does what it says at the rate it says (counted
over many frames, with binomial margins), and every frame depends only on the seed.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pyroneld.culane_f1 import culane_f1
from pyroneld.synth import make_scenario
from pyroneld.synth.lane_detector import (
    DEFAULT_ROW_STEP_PX,
    LANE_DETECTOR_LEVELS,
    LaneDetectorNoise,
    SimulatedLaneDetector,
    scenario_detections,
)

FRAMES = 120


@pytest.fixture(scope="module")
def scenario():
    return make_scenario("lane_keeping", seed=0)


@pytest.fixture(scope="module")
def truths(scenario):
    return [scenario.truth(i) for i in range(FRAMES)]


def _slot_truth(truth) -> dict[int, np.ndarray]:
    return {s: truth.lanes[m] for s, m in enumerate(truth.map_markings) if m is not None}


def _x_errors(frame, truth) -> np.ndarray:
    """x of each detected point minus the truth's x on its row."""
    lanes = _slot_truth(truth)
    errors = []
    for lane, slot in zip(frame.lanes, frame.slots, strict=True):
        ref = lanes[slot]
        order = np.argsort(ref[:, 1])
        errors.append(lane[:, 0] - np.interp(lane[:, 1], ref[order, 1], ref[order, 0]))
    return np.concatenate(errors) if errors else np.zeros(0)


def test_clean_detections_are_the_truth_on_the_output_rows(scenario, truths) -> None:
    detector = SimulatedLaneDetector(scenario.camera, "clean", seed=3)
    frames = [detector.detect(t) for t in truths]
    for frame, truth in zip(frames, truths, strict=True):
        assert frame.slots == tuple(s for s in range(4) if truth.map_markings[s] is not None)
        for lane in frame.lanes:
            assert np.all(np.diff(lane[:, 1]) == -DEFAULT_ROW_STEP_PX)  # bottom to top
            assert lane[0, 1] <= scenario.camera.height - 1
            assert np.all((lane[:, 0] >= 0) & (lane[:, 0] <= scenario.camera.width - 1))
    errors = np.concatenate([_x_errors(f, t) for f, t in zip(frames, truths, strict=True)])
    assert np.std(errors) == pytest.approx(1.0, rel=0.1)  # the clean level's 1 px jitter
    assert abs(np.mean(errors)) < 0.1
    score = culane_f1(
        [list(f.lanes) for f in frames[:40]], [list(_slot_truth(t).values()) for t in truths[:40]]
    )
    assert (score.fp, score.fn, score.f1) == (0, 0, 1.0)


def test_a_frame_depends_only_on_the_seed_and_its_index(scenario, truths) -> None:
    a = SimulatedLaneDetector(scenario.camera, "degraded", seed=5)
    b = SimulatedLaneDetector(scenario.camera, "degraded", seed=5)
    forward = [a.detect(t) for t in truths[:30]]
    backward = [b.detect(t) for t in reversed(truths[:30])][::-1]
    for x, y in zip(forward, backward, strict=True):
        assert x.slots == y.slots
        assert all(np.array_equal(p, q) for p, q in zip(x.lanes, y.lanes, strict=True))
    other = SimulatedLaneDetector(scenario.camera, "degraded", seed=6)
    assert any(
        not np.array_equal(f.lanes[0], other.detect(t).lanes[0])
        for f, t in zip(forward, truths[:30], strict=True)
        if f.lanes and other.detect(t).lanes
    )


def _binomial_margin(p: float, n: int) -> float:
    return 4.0 * np.sqrt(p * (1.0 - p) / n) + 1.0 / n


def test_lanes_are_dropped_at_the_set_rate(scenario, truths) -> None:
    noise = LaneDetectorNoise(drop_prob=0.3)
    detector = SimulatedLaneDetector(scenario.camera, noise, seed=1)
    present = sum(len(detector.detect(t)) for t in truths)
    expected = sum(len(_slot_truth(t)) for t in truths)
    assert 1.0 - present / expected == pytest.approx(0.3, abs=_binomial_margin(0.3, expected))


def test_position_noise_has_the_set_spread_per_point_and_per_lane(scenario, truths) -> None:
    noise = LaneDetectorNoise(point_sigma_px=3.0, lane_sigma_px=6.0)
    detector = SimulatedLaneDetector(scenario.camera, noise, seed=2)
    per_lane_mean, residual = [], []
    for truth in truths:
        frame = detector.detect(truth)
        lanes = _slot_truth(truth)
        for lane, slot in zip(frame.lanes, frame.slots, strict=True):
            ref = lanes[slot]
            order = np.argsort(ref[:, 1])
            error = lane[:, 0] - np.interp(lane[:, 1], ref[order, 1], ref[order, 0])
            if error.size >= 8:  # clipping at the image edge would bias short lanes
                per_lane_mean.append(error.mean())
                residual.append(error - error.mean())
    residuals = np.concatenate(residual)
    sizes = np.array([r.size for r in residual])
    # residuals about a lane's own mean: point noise with (n - 1) / n of its variance
    assert np.sqrt(np.sum(residuals**2) / np.sum(sizes - 1)) == pytest.approx(3.0, rel=0.05)
    # lane means: lane offset plus the mean of the point noise
    expected = np.sqrt(6.0**2 + np.mean(3.0**2 / sizes))
    assert np.std(per_lane_mean) == pytest.approx(expected, rel=0.1)


def test_tops_are_cut_at_the_set_rate_and_at_most_the_set_share(scenario, truths) -> None:
    clean = SimulatedLaneDetector(scenario.camera, LaneDetectorNoise(), seed=4)
    cutter = SimulatedLaneDetector(
        scenario.camera, LaneDetectorNoise(cut_top_prob=0.5, cut_top_max_share=0.6), seed=4
    )
    cut, total = 0, 0
    for truth in truths:
        full, shortened = clean.detect(truth), cutter.detect(truth)
        assert full.slots == shortened.slots
        for a, b in zip(full.lanes, shortened.lanes, strict=True):
            np.testing.assert_array_equal(b, a[: len(b)])  # the bottom stays, the top goes
            assert len(b) >= max(2, len(a) - int(0.6 * len(a)))
            cut += len(b) < len(a)
            total += 1
    # a cut of zero points happens (share drawn near 0): the rate is at most 0.5
    assert 0.3 < cut / total <= 0.5 + _binomial_margin(0.5, total)


def test_false_lanes_fill_free_slots_on_their_side(scenario, truths) -> None:
    noise = LaneDetectorNoise(drop_prob=1.0, false_lane_prob=1.0)
    detector = SimulatedLaneDetector(scenario.camera, noise, seed=7)
    centre = scenario.camera.width / 2.0
    slots = set()
    for truth in truths[:60]:
        frame = detector.detect(truth)
        assert len(frame) == 1  # every true lane dropped, one false lane in their place
        lane, slot = frame.lanes[0], frame.slots[0]
        slots.add(slot)
        assert len(lane) >= 2 and np.all(np.diff(lane[:, 1]) < 0)
        assert (lane[0, 0] < centre) == (slot < 2)
    assert slots == {0, 1, 2, 3}
    rare = SimulatedLaneDetector(
        scenario.camera, LaneDetectorNoise(drop_prob=1.0, false_lane_prob=0.25), seed=7
    )
    count = sum(len(rare.detect(t)) for t in truths)
    assert count / len(truths) == pytest.approx(0.25, abs=_binomial_margin(0.25, len(truths)))


def test_no_false_lane_without_a_free_slot(scenario, truths) -> None:
    # lane keeping on three lanes: all four slots hold a marking
    detector = SimulatedLaneDetector(scenario.camera, LaneDetectorNoise(false_lane_prob=1.0))
    assert all(len(detector.detect(t)) == len(_slot_truth(t)) for t in truths[:40])


def test_the_named_levels_get_worse_in_order(scenario, truths) -> None:
    some = truths[:60]
    reference = [list(_slot_truth(t).values()) for t in some]
    scores = {}
    for level in ("clean", "noisy", "degraded"):
        detector = SimulatedLaneDetector(scenario.camera, level, seed=0)
        scores[level] = culane_f1([list(detector.detect(t).lanes) for t in some], reference).f1
    assert scores["clean"] == 1.0
    assert scores["clean"] > scores["noisy"] > scores["degraded"] > 0.2


def test_scenario_detections_walks_every_frame_with_the_scenarios_seed() -> None:
    scenario = make_scenario("lane_keeping", seed=2)
    scenario = dataclasses.replace(scenario, duration=1.0)
    pairs = list(scenario_detections(scenario, "noisy"))
    assert len(pairs) == scenario.n_frames
    detector = SimulatedLaneDetector(scenario.camera, "noisy", seed=2)
    for truth, frame in pairs:
        again = detector.detect(truth)
        assert frame.slots == again.slots
        assert all(np.array_equal(p, q) for p, q in zip(frame.lanes, again.lanes, strict=True))


@pytest.mark.parametrize(
    "settings",
    [
        {"point_sigma_px": -1.0},
        {"lane_sigma_px": float("nan")},
        {"drop_prob": 1.5},
        {"false_lane_prob": -0.1},
        {"cut_top_prob": 2.0},
        {"cut_top_max_share": 1.0},
    ],
)
def test_bad_settings_are_rejected(settings: dict) -> None:
    with pytest.raises(ValueError):
        LaneDetectorNoise(**settings)


def test_bad_detector_arguments_are_rejected(scenario) -> None:
    with pytest.raises(ValueError, match="unknown lane detector level 'awful'"):
        SimulatedLaneDetector(scenario.camera, "awful")
    with pytest.raises(ValueError, match="row_step_px"):
        SimulatedLaneDetector(scenario.camera, row_step_px=0.0)
    with pytest.raises(ValueError, match="seed"):
        SimulatedLaneDetector(scenario.camera, seed=-1)
    assert set(LANE_DETECTOR_LEVELS) == {"clean", "noisy", "degraded"}
