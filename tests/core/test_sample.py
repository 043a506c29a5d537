"""The tracker on the real CULane sample (90 frames of one clip, ENet-SAD maps).

Skips with a clear message when the sample is absent. Reference figures with
this metric on these frames: raw network output 0.994 / 0.987 / 0.904,
the published Python RONELD implementation 0.994 / 0.994 / 0.962 at IoU
0.3 / 0.4 / 0.5. The trackers run with the papers' defaults (not tuned here).
"""

from __future__ import annotations

from pathlib import Path

import pytest

import pyroneld
from pyroneld import baseline, culane, metrics

THRESHOLDS = (0.3, 0.4, 0.5)
PUBLISHED_RONELD = (0.994, 0.994, 0.962)


@pytest.fixture(scope="module")
def sample() -> list[tuple[culane.Frame, object]]:
    found = culane.default_sample_dir()
    if found is None:
        pytest.skip(
            f"CULane sample not found: set ${culane.SAMPLE_DIR_ENV} or place it at "
            "<repo>/../shared/data/culane-sample"
        )
    frames = culane.read_clip(Path(found))
    return [(f, culane.load_maps(f)) for f in frames]


def _score(sample, method: str) -> tuple[metrics.LaneMetric, int]:
    metric = metrics.LaneMetric()
    tracker = None if method == "original" else pyroneld.Tracker(preset=method)
    lanes_missing = 0
    for frame, maps in sample:
        if tracker is None:
            preds = baseline.original_lanes(maps, frame.exist, frame.camera_size)
        else:
            r = tracker.update(maps)
            preds = [lane.polyline() for lane in r.ego_lanes if lane is not None]
        if frame.lanes and len(preds) < len(frame.lanes):
            lanes_missing += 1
        metric.add_frame(
            frame.lanes, preds, camera_size=frame.camera_size, map_size=culane.map_size(maps)
        )
    return metric, lanes_missing


@pytest.mark.sample
def test_sample_has_the_expected_shape(sample) -> None:
    assert len(sample) == 90
    assert sample[0][1].shape == (4, 351, 976)


@pytest.mark.sample
@pytest.mark.parametrize("preset", ["roneldv2", "roneld"])
def test_tracker_on_the_sample_beats_the_raw_network(sample, preset: str) -> None:
    original, _ = _score(sample, "original")
    tracked, missing = _score(sample, preset)
    assert missing == 0  # every frame with ground truth yields as many lanes as it has
    for t in THRESHOLDS:
        assert tracked.accuracy(t) >= original.accuracy(t), t


@pytest.mark.sample
def test_roneldv2_does_at_least_as_well_as_the_published_roneld(sample) -> None:
    tracked, _ = _score(sample, "roneldv2")
    for t, ref in zip(THRESHOLDS, PUBLISHED_RONELD, strict=True):
        assert round(tracked.accuracy(t), 3) >= ref, t
