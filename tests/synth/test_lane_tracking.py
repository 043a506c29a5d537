"""``python tools/synth/measure_lanes.py scenarios``: the simulated lane-output detector tracked
through the lanes-in entry on the named scenarios, against the same lanes untracked.

- On lane keeping with the noisy detector (seed 0, every 10th frame scored), tracking the
  lanes gives a better ego pair than the detector's own on the papers' active-lane metric, by
  a wide margin at IoU 0.5.
- On CULane F1 of all lanes it wins too: the far lanes (slots 0 and 3) leave the image at
  its sides, so their tracks weigh about 0.05 of the ego lane's, above the all-lanes output's
  weight share (RONELD_REPORT_WEIGHT_SHARE, 0.02). Replayed with the earlier share of 0.1
  over the same cache the far lanes are left out and the tracker loses to the detector;
  replayed with the library's share it gives the library's own counts.
- The table pools each family's scenarios and seeds at one level, and only those.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pyroneld._core", reason="the compiled tracker extension is not built")

from synth.measure_lanes import (  # noqa: E402
    F1_METHOD_NAMES,
    LANE_METHOD_NAMES,
    REPLAY,
    REPLAY_SHARE,
    LaneRun,
    _report_lanes,
    lane_table,
    main,
    pooled_lanes,
    run_lane_scenario,
    scenario_family,
)

from pyroneld import Tracker  # noqa: E402
from pyroneld._core import REPORT_WEIGHT_SHARE  # noqa: E402
from pyroneld.culane_f1 import CulaneF1  # noqa: E402
from pyroneld.lanes_in import detector_lanes  # noqa: E402
from pyroneld.metrics import FrameResult, LaneMetric  # noqa: E402
from pyroneld.synth import make_scenario, scenario_names  # noqa: E402
from pyroneld.synth.lane_detector import SimulatedLaneDetector  # noqa: E402


@pytest.fixture(scope="module")
def keeping_noisy() -> LaneRun:
    return run_lane_scenario("lane_keeping", seed=0, level="noisy", step=10)


def test_every_frame_is_tracked_every_tenth_scored(keeping_noisy: LaneRun) -> None:
    n = make_scenario("lane_keeping").n_frames
    for label in F1_METHOD_NAMES:
        assert keeping_noisy.f1[label].num_frames == len(range(0, n, 10))
    for label in LANE_METHOD_NAMES:
        assert keeping_noisy.active[label].num_frames == len(range(0, n, 10))


@pytest.mark.slow
def test_tracking_gives_a_better_ego_pair_than_the_detector(keeping_noisy: LaneRun) -> None:
    det = keeping_noisy.active["detector"]
    for label in ("roneldv2", "roneld"):
        tracked = keeping_noisy.active[label]
        assert tracked.accuracy(0.5) > det.accuracy(0.5) + 0.1
        assert tracked.precision(0.5) > det.precision(0.5) + 0.03
        assert tracked.accuracy(0.3) >= det.accuracy(0.3)


@pytest.mark.slow
def test_all_lanes_f1_beats_the_detector_where_the_earlier_share_lost_the_far_lanes(
    keeping_noisy: LaneRun,
) -> None:
    det, v2, replay = (keeping_noisy.f1[m] for m in ("detector", "roneldv2", REPLAY))
    # the library's share admits the far lanes: the tracker beats the detector
    assert v2.f1 > det.f1 + 0.02
    assert v2.recall > det.recall
    # admitting them only from 0.1 of the ego weight loses recall, not precision
    assert replay.f1 < det.f1
    assert replay.recall < det.recall - 0.2
    assert replay.precision >= det.precision


@pytest.mark.slow
def test_the_replay_at_the_library_share_gives_the_librarys_counts() -> None:
    sc = make_scenario("lane_keeping", seed=0)
    detector = SimulatedLaneDetector(sc.camera, "noisy", seed=0)
    w, h = sc.camera.width, sc.camera.height
    tracker = Tracker(preset="roneldv2")
    unseen: dict[int, int] = {}
    library, replay = CulaneF1(), CulaneF1()
    far_shares = []
    for i in range(0, 200):
        truth = sc.truth(i)
        lanes, slots = detector_lanes(
            detector.detect(truth).lanes, detector.detect(truth).slots, width=w, height=h
        )
        res = tracker.update_lanes(lanes, width=w, height=h, slots=slots)
        for t in tracker.tracks:
            unseen[t.track_id] = 0 if t.seen else unseen.get(t.track_id, 0) + 1
        if i % 5:
            continue
        ref = [truth.lanes[m] for m in truth.map_markings if m is not None]
        library.add_frame([lane.polyline() for lane in res.lanes], ref)
        drawn = _report_lanes(tracker, res, unseen, 0, 1 / 20, w, h, 0, REPORT_WEIGHT_SHARE)
        replay.add_frame(drawn, ref)
        ego = [lane for lane in (res.left, res.right) if lane is not None]
        ids = {lane.track_id for lane in ego}
        heavy = max(lane.weight for lane in ego)
        far_shares += [t.weight / heavy for t in tracker.tracks if t.seen and t.track_id not in ids]
    assert (replay.tp, replay.fp, replay.fn) == (library.tp, library.fp, library.fn)
    # the seen far tracks mostly weigh between the library's share and the earlier 0.1
    assert far_shares
    assert REPORT_WEIGHT_SHARE < float(np.median(far_shares)) < REPLAY_SHARE


def test_scenarios_fall_into_families() -> None:
    assert scenario_family("drift_left_0.1mps_72kmh") == "drift"
    assert scenario_family("curve_r600_drift_right") == "curve_drift"
    assert scenario_family("lane_change_left") == "lane_change"
    assert scenario_family("lane_change_right_missed") == "lane_change_missed"
    assert scenario_family("night") == "night"
    families = {scenario_family(n) for n in scenario_names()}
    assert {"drift", "curve_drift", "lane_change", "lane_change_missed"} <= families
    assert not any(f.startswith(("drift_", "curve_r")) for f in families)


def _fake_run(name: str, seed: int, level: str, tp: int) -> LaneRun:
    """A run whose every method has ``tp`` true positives of ``tp + 1`` truth lanes (F1) and
    matched IoUs of 0.9 for ``tp`` lanes, 0 for one (active lanes)."""
    lane = np.array([[800.0, 589.0], [760.0, 400.0], [740.0, 300.0]])
    far = np.array([[100.0, 589.0], [300.0, 400.0], [400.0, 300.0]])
    run = LaneRun(name, seed, level)
    for label in F1_METHOD_NAMES:
        f1 = CulaneF1()
        for _ in range(tp):
            f1.add_frame([lane], [lane])
        f1.add_frame([], [far])
        run.f1[label] = f1
    for label in LANE_METHOD_NAMES:
        metric = LaneMetric()
        metric.add_result(FrameResult(np.array([0.9] * tp + [0.0]), num_predicted=tp))
        run.active[label] = metric
    return run


def test_pooling_takes_every_seed_of_the_family_at_that_level_only() -> None:
    runs = [
        _fake_run("drift_left_0.1mps_72kmh", 0, "noisy", 1),
        _fake_run("drift_right_0.8mps_100kmh", 1, "noisy", 2),
        _fake_run("drift_left_0.1mps_72kmh", 0, "degraded", 5),
        _fake_run("night", 0, "noisy", 7),
    ]
    f1, active = pooled_lanes(runs, "drift", "noisy", "roneldv2")
    assert (f1.tp, f1.fp, f1.fn) == (3, 0, 2)
    assert f1.num_frames == 2 + 3
    assert active is not None and active.num_truth == 2 + 3
    assert active.true_positives(0.5) == 3
    f1_replay, none = pooled_lanes(runs, "drift", "degraded", REPLAY)
    assert (f1_replay.tp, f1_replay.fn) == (5, 1) and none is None
    table = lane_table(runs)
    rows = [r for r in table if r.startswith("| drift")]
    assert [r.split(" | ")[1] for r in rows] == ["noisy", "degraded"]
    assert rows[0].startswith("| drift (2, 5) |")
    night = next(r for r in table if r.startswith("| night"))
    assert night.startswith("| night (1, 8) | noisy |")
    # F1 of the drifts at noisy: tp 3, fn 2 -> precision 1, recall 0.6 -> 0.75 for each method
    f1_cell = rows[0].split(" | ")[2]
    assert f1_cell == " / ".join(["0.750"] * len(F1_METHOD_NAMES))


def test_bad_arguments_are_refused(capsys: pytest.CaptureFixture) -> None:
    with pytest.raises(SystemExit):
        main(["scenarios", "--levels", "perfect"])
    assert "unknown ['perfect']" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["scenarios", "no_such_drive"])
    assert "unknown scenarios" in capsys.readouterr().err
