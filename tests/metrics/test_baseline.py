"""Tests of the "original" prob2lines baseline on hand-made maps and on the CULane sample."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pyroneld.baseline import original_ego_lanes, original_lanes, prob2lines, sample_rows
from pyroneld.culane import ImageSize, load_maps, map_size, read_clip
from pyroneld.metrics import LaneMetric

HEIGHT, WIDTH = 351, 976  # the sample's map size
CAMERA = ImageSize(width=1640, height=590)

# getLane.m's 1-based row uint16(351 - 20 k / 590 * 351), minus 1, worked out by hand:
# k = 0: 351 -> 350; k = 1: 339.10 -> 338; k = 2: 327.20 -> 326; k = 3: 315.31 -> 314;
# k = 4: 303.41 -> 302; k = 5: 291.51 -> 291 (rounded up); ... k = 17: 148.73 -> 148.
SAMPLE_ROWS = [350, 338, 326, 314, 302, 291, 279, 267, 255, 243, 231, 219, 207, 195, 183, 172]
SAMPLE_ROWS += [160, 148]

#: The reference accuracies of the raw network output on the sample (brief / issue text)
REFERENCE_ACCURACY = {0.3: 0.994, 0.4: 0.987, 0.5: 0.904}


def test_sample_rows() -> None:
    assert sample_rows(HEIGHT, CAMERA.height) == SAMPLE_ROWS
    # on SCNN's own 288-row maps: 288 -> 287, 278.24 -> 277, 268.47 -> 267, 258.71 -> 258
    assert sample_rows(288)[:4] == [287, 277, 267, 258]
    # camera rows above the map's top are dropped: a 100-row camera frame has 5 rows left
    assert sample_rows(10, 100) == [9, 7, 5, 3, 1]
    with pytest.raises(ValueError, match="must be positive"):
        sample_rows(0)


def hand_made_maps() -> np.ndarray:
    """Maps with a known answer on the ego-left map (index 1)."""
    maps = np.zeros((4, HEIGHT, WIDTH), dtype=np.uint8)
    left = maps[1]
    left[350, 300] = 200
    left[338, 310] = 255
    left[338, 600] = 255  # a tie: the first column wins
    left[326, 10] = 76  # 76 / 255 = 0.298: not above 0.3
    left[314, 20] = 77  # 77 / 255 = 0.302: a point
    left[313, 500] = 255  # not a sampled row
    left[148, 700] = 90
    maps[0, 350, 5] = maps[3, 350, 5] = 255  # the far maps are never read
    maps[2, 291, 400] = 255  # ego-right: a single point is not a lane
    return maps


EXPECTED_LEFT = np.array([[300.0, 350.0], [310.0, 338.0], [20.0, 314.0], [700.0, 148.0]])


def test_prob2lines_on_a_hand_made_map() -> None:
    maps = hand_made_maps()
    np.testing.assert_array_equal(prob2lines(maps[1], CAMERA.height), EXPECTED_LEFT)
    assert prob2lines(maps[2], CAMERA.height) is None
    # float maps in [0, 1] give the same lane
    as_float = maps[1].astype(np.float32) / np.float32(255)
    np.testing.assert_array_equal(prob2lines(as_float, CAMERA.height), EXPECTED_LEFT)
    with pytest.raises(TypeError, match="uint8 or floating point"):
        prob2lines(maps[1].astype(np.int32))
    with pytest.raises(ValueError, match=r"\(H, W\)"):
        prob2lines(maps)


def test_ego_lanes_follow_the_existence_flags() -> None:
    maps = hand_made_maps()
    maps[2, SAMPLE_ROWS[0], 640] = 255
    maps[2, SAMPLE_ROWS[1], 630] = 255
    right = np.array([[640.0, 350.0], [630.0, 338.0], [400.0, 291.0]])
    left, found_right = original_ego_lanes(maps, (True, True, True, True), CAMERA)
    np.testing.assert_array_equal(left, EXPECTED_LEFT)
    np.testing.assert_array_equal(found_right, right)
    lanes = original_lanes(maps, None, CAMERA)  # no exist.txt: both ego maps are read
    assert len(lanes) == 2
    np.testing.assert_array_equal(lanes[0], EXPECTED_LEFT)
    np.testing.assert_array_equal(lanes[1], right)
    only_right = original_lanes(maps, (True, False, True, True), CAMERA)
    assert len(only_right) == 1
    np.testing.assert_array_equal(only_right[0], right)
    assert original_ego_lanes(maps, (True, True, False, True), CAMERA)[1] is None
    assert original_lanes(maps, (False, False, False, False), CAMERA) == []
    with pytest.raises(ValueError, match="3 existence flags for 4 maps"):
        original_lanes(maps, (True, True, True), CAMERA)
    with pytest.raises(ValueError, match="K >= 3"):
        original_lanes(maps[:2], None, CAMERA)


@pytest.mark.sample
def test_reference_accuracies_on_the_sample(sample_dir: Path) -> None:
    metric = LaneMetric()
    for frame in read_clip(sample_dir):
        maps = load_maps(frame)
        lanes = original_lanes(maps, frame.exist, frame.camera_size)
        metric.add_frame(frame.lanes, lanes, camera_size=frame.camera_size, map_size=map_size(maps))
    assert metric.num_frames == 90 and metric.num_skipped == 0
    for threshold, reference in REFERENCE_ACCURACY.items():
        assert round(metric.accuracy(threshold), 3) == reference, threshold
