"""Lanes in camera-image pixels for CULane F1 (pyroneld.image_lanes)."""

from __future__ import annotations

import numpy as np
import pytest

from pyroneld.baseline import prob2lines
from pyroneld.culane import ImageSize
from pyroneld.image_lanes import map_to_image, raw_output_lanes

MAP = ImageSize(width=976, height=351)
CAMERA = ImageSize(width=1640, height=590)


def _ridge_map(column: int) -> np.ndarray:
    prob = np.zeros((MAP.height, MAP.width), dtype=np.uint8)
    prob[150:, column] = 250
    return prob


def test_map_pixels_scale_to_image_pixels() -> None:
    lanes = map_to_image([[[976.0, 351.0], [488.0, 0.0]], []], map_size=MAP, image_size=CAMERA)
    np.testing.assert_allclose(lanes[0], [[1640.0, 590.0], [820.0, 0.0]])
    assert lanes[1].shape == (0, 2)


@pytest.mark.parametrize("lane", [[[1.0, np.inf]], [1.0, 2.0, 3.0]])
def test_a_malformed_lane_is_rejected(lane: list) -> None:
    with pytest.raises(ValueError, match="lane 0"):
        map_to_image([lane], map_size=MAP, image_size=CAMERA)


def test_the_raw_output_reads_every_flagged_map_far_left_first() -> None:
    maps = np.stack([_ridge_map(c) for c in (100, 300, 600, 900)])
    lanes = raw_output_lanes(maps, (True, False, True, True), CAMERA)
    assert [round(lane[0, 0]) for lane in lanes] == [round(c * 1640 / 976) for c in (100, 600, 900)]
    expected = prob2lines(maps[0], CAMERA.height) * [1640 / 976, 590 / 351]
    np.testing.assert_allclose(lanes[0], expected)
    assert len(raw_output_lanes(maps, None, CAMERA)) == 4
    assert raw_output_lanes(np.zeros_like(maps), None, CAMERA) == []


def test_flags_must_match_the_maps() -> None:
    with pytest.raises(ValueError, match="3 existence flags for 4 maps"):
        raw_output_lanes(np.zeros((4, 10, 10), np.uint8), (True, True, True), CAMERA)
    with pytest.raises(ValueError, match="non-empty"):
        raw_output_lanes(np.zeros((0, 10, 10), np.uint8), None, CAMERA)
