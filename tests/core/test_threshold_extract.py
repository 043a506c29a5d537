"""Spec 2.1 (adaptive threshold) and 2.2 (lane point extraction) on hand-made maps."""

from __future__ import annotations

import numpy as np
import pytest

from pyroneld import RoneldError, Tracker, stages


def test_threshold_is_max_over_all_maps_integer_divided_by_3() -> None:
    maps = np.zeros((4, 10, 12), np.uint8)
    maps[3, 5, 5] = 254  # the maximum sits on one map only; T applies to all
    maps[0, 1, 1] = 100
    norm, raw = stages.threshold(maps)
    assert raw == 84.0  # 254 // 3, integer division
    assert norm == pytest.approx(84 / 255, abs=1e-7)


@pytest.mark.parametrize("peak", [0, 1, 2])
def test_threshold_is_at_least_one(peak: int) -> None:
    maps = np.zeros((2, 8, 8), np.uint8)
    maps[0, 0, 0] = peak
    _, raw = stages.threshold(maps)
    assert raw == 1.0


def test_float_threshold_follows_the_8bit_rule() -> None:
    maps8 = np.zeros((4, 10, 12), np.uint8)
    maps8[2, 4, 4] = 254
    norm8, _ = stages.threshold(maps8)
    normf, rawf = stages.threshold(maps8.astype(np.float32) / 255)
    assert normf == norm8  # an 8-bit map divided by 255 gets exactly the same threshold
    assert rawf == np.float32(84) / np.float32(255)
    # a genuinely float map: round(255 * 0.5) = 128 -> 128 // 3 = 42
    mapsf = np.zeros((1, 4, 4), np.float32)
    mapsf[0, 0, 0] = 0.5
    assert stages.threshold(mapsf)[0] == pytest.approx(42 / 255, abs=1e-7)


def _extraction_map() -> np.ndarray:
    """H = 60 (block of 60 // 20 = 3 rows), W = 80 (window +- 20 columns)."""
    m = np.zeros((1, 60, 80), np.uint8)
    m[0, 5, 10] = 200  # opens the first block, rows 5..7
    m[0, 6, 12] = 220  # the block's maximum: the first point (12, 6)
    m[0, 8, 14] = 250  # row 8 is skipped after the block: never seen
    m[0, 12, 50] = 255  # outside the window [0, 32): ignored (but sets T = 85)
    m[0, 14, 30] = 100  # next row with a value >= T inside the window: block rows 14..16
    m[0, 16, 31] = 100  # a tie later in row-major order: the first one wins
    m[0, 20, 49] = 90  # window now [10, 50): inside, a point
    m[0, 30, 28] = 200  # window now [29, 69): outside, ignored
    return m


def test_row_scan_blocks_and_window_recentring() -> None:
    m = _extraction_map()
    _, raw = stages.threshold(m)
    assert raw == 85.0
    pts = stages.extract_points(m, 0, raw)
    np.testing.assert_array_equal(pts[:, :2], [[12, 6], [30, 14], [49, 20]])
    np.testing.assert_allclose(pts[:, 2], np.float32([220, 100, 90]) / np.float32(255))


def test_extraction_is_the_same_for_float_maps() -> None:
    m = _extraction_map()
    _, raw8 = stages.threshold(m)
    f = m.astype(np.float32) / 255
    _, rawf = stages.threshold(f)
    np.testing.assert_array_equal(
        stages.extract_points(m, 0, raw8), stages.extract_points(f, 0, rawf)
    )


def test_window_reaches_image_edges() -> None:
    # a point at column 2: the window becomes [max(0, 2 - 20), 2 + 20) = [0, 22)
    m = np.zeros((1, 60, 80), np.uint8)
    m[0, 0, 2] = 255
    m[0, 10, 21] = 255  # inside [0, 22)
    m[0, 20, 42] = 255  # window after (21, 10) is [1, 41): outside
    pts = stages.extract_points(m, 0, 85)
    np.testing.assert_array_equal(pts[:, :2], [[2, 0], [21, 10]])


def test_small_maps_use_a_block_of_one_row() -> None:
    # H = 10 < 20: H // 20 = 0 -> stride 1; a point every second row at most
    m = np.zeros((1, 10, 8), np.uint8)
    m[0, :, 4] = 255
    pts = stages.extract_points(m, 0, 85)
    np.testing.assert_array_equal(pts[:, 1], [0, 2, 4, 6, 8])


def test_extraction_never_exceeds_twenty_points() -> None:
    rng = np.random.default_rng(1)
    for h in (20, 39, 40, 59, 351, 384):
        m = rng.integers(200, 256, size=(1, h, 16), dtype=np.uint8)
        assert len(stages.extract_points(m, 0, 1)) <= 20


# Row widths around the host scan's vector steps (32 bytes, 8 floats): below one step, whole
# steps, and whole steps plus a remainder, which the scan reads as an overlapping last step.
_SCAN_WIDTHS = (1, 7, 8, 9, 31, 32, 33, 40, 63, 64, 65, 100, 257)


@pytest.mark.parametrize("dtype", [np.uint8, np.float32])
@pytest.mark.parametrize("width", _SCAN_WIDTHS)
def test_the_maximum_is_found_in_every_column(dtype: type, width: int) -> None:
    """The pass's maximum (2.1) and the extraction's row and block maxima (2.2) see every
    element of a row, whatever its width and wherever the maximum sits in it."""
    rng = np.random.default_rng(width)
    peak = 200
    for col in range(width):
        m = rng.integers(0, peak // 3, size=(1, 3, width)).astype(np.uint8)
        m[0, 1, col] = peak  # the only value >= T = peak // 3: the lane point is here
        maps = m if dtype == np.uint8 else m.astype(np.float32) / np.float32(255)
        norm, raw = stages.threshold(maps)
        assert norm == pytest.approx(float(peak // 3) / 255, abs=1e-6)
        pts = stages.extract_points(maps, 0, raw)
        np.testing.assert_array_equal(pts[:, :2], [[col, 1]])


# The tracker's pass (roneld_process) reads the maps together, a chunk of each in turn, a pair
# of rows longer than 2 KiB in equal chunks: a pair of these rows is 2200 bytes of uint8 (two
# chunks of 1100) and 8800 bytes of float32 (five of 440). H = 5: pairs 0-1 and 2-3, then row 4,
# which the pass reads alone.
_WIDE = 1100
_CHUNK_EDGES = (0, 1, 439, 440, 659, 660, 1099)
_ROWS = (0, 1, 3, 4)


def _assert_the_pixel_is_found(
    dtype: type, count: int, width: int, k: int, row: int, col: int
) -> None:
    """A frame of `count` maps 5 rows high whose one pixel is at (k, row, col): the pass finds
    it (T = 201 // 3) and its pair's bound lets the extraction find it as map k's only point."""
    m = np.zeros((count, 5, width), np.uint8)
    m[k, row, col] = 201
    maps = m if dtype == np.uint8 else m.astype(np.float32) / np.float32(255)
    res = Tracker().update(maps)
    assert res.threshold == pytest.approx(67 / 255, abs=1e-6), (k, row, col)
    assert res.n_points[k] == 1 and sum(res.n_points) == 1, (k, row, col)


@pytest.mark.parametrize("dtype", [np.uint8, np.float32])
def test_the_tracker_pass_reads_every_chunk_of_every_map(dtype: type) -> None:
    """Wherever the one pixel of a frame of three maps sits, the pass and the extraction find it."""
    for k in range(3):
        for row in _ROWS:
            for col in _CHUNK_EDGES:
                _assert_the_pixel_is_found(dtype, 3, _WIDE, k, row, col)


# Four maps are read in one loop: uint8 a 32-byte step of each map's pair of rows in turn,
# float32 eight 8-float steps (a run) of each in turn, then each pair's last step again
# (overlapping). Pairs of 2 x 3 and 2 x 10 elements (below one step of either), 2 x 100
# (uint8: six steps and an overlapping seventh; float32: three runs and a step), 2 x 101
# (float32: an overlapping last step) and 2 x 976 (the sample's maps).
_FOUR_WIDTHS = (3, 10, 100, 101, 976)


def _four_map_cols(width: int) -> list[int]:
    """Columns at the steps' and runs' edges of a pair of rows of this width."""
    edges = (0, 1, 7, 8, 31, 32, 63, 64, width // 2, width - 33, width - 9, width - 2, width - 1)
    return sorted({c for c in edges if 0 <= c < width})


@pytest.mark.parametrize("dtype", [np.uint8, np.float32])
@pytest.mark.parametrize("width", _FOUR_WIDTHS)
def test_the_tracker_pass_reads_four_maps_together(dtype: type, width: int) -> None:
    """With four maps, the one pixel of a frame is found wherever it sits and counted for its
    own map only (each map has its own running maximum)."""
    for k in range(4):
        for row in _ROWS:
            for col in _four_map_cols(width):
                _assert_the_pixel_is_found(dtype, 4, width, k, row, col)


@pytest.mark.parametrize("bad", [np.nan, -0.25, 1.5, np.inf, -0.0])
@pytest.mark.parametrize("width", (10, 101))
def test_the_tracker_pass_checks_every_float_of_four_maps(bad: float, width: int) -> None:
    """An invalid float anywhere in four maps read together is found (-0.0 is valid: the
    frame goes through)."""
    tracker = Tracker()
    for k in range(4):
        for row in _ROWS:
            for col in _four_map_cols(width):
                maps = np.full((4, 5, width), 0.5, np.float32)
                maps[k, row, col] = bad
                if bad == 0.0:
                    tracker.update(maps)
                    continue
                with pytest.raises(RoneldError, match="value"):
                    tracker.update(maps)


@pytest.mark.parametrize("bad", [np.nan, -0.25, 1.5, np.inf])
def test_the_tracker_pass_checks_every_chunk_of_float_maps(bad: float) -> None:
    """An invalid float anywhere is found, whichever chunk of which map it falls in."""
    tracker = Tracker()
    for k in range(3):
        for row in _ROWS:
            for col in _CHUNK_EDGES:
                maps = np.full((3, 5, _WIDE), 0.5, np.float32)
                maps[k, row, col] = bad
                with pytest.raises(RoneldError, match="value"):
                    tracker.update(maps)


def _ulp_ridges(seed: int) -> np.ndarray:
    """Two float maps, each a slanted ridge whose peak per row is k / 255 nudged by one ulp up
    or down (or not): the rows of a block differ in the last bit only, so an 8-bit bound that
    fell one ulp short of a row's maximum would let the extraction skip that row."""
    rng = np.random.default_rng(seed)
    h, w = 100, 64
    maps = np.zeros((2, h, w), np.float32)
    for k in range(2):
        level = np.float32(rng.integers(120, 250)) / np.float32(255)
        for r in range(h):
            c = 10 + 20 * k + r // 10
            nudge = rng.integers(-1, 2)
            v = level
            if nudge:
                v = np.nextafter(level, np.float32(nudge * 2), dtype=np.float32)
            maps[k, r, c] = v
            maps[k, r, c - 1] = maps[k, r, c + 1] = v * np.float32(0.5)
    return maps


@pytest.mark.parametrize("seed", range(8))
def test_float_row_bounds_never_skip_a_row_that_holds_the_maximum(seed: int) -> None:
    """The tracker's extraction, which skips rows by the pass's 8-bit bounds, finds the same
    points as the stage function, which reads every row (2.2 on float maps)."""
    maps = _ulp_ridges(seed)
    tracker = Tracker()
    tracker.update(maps)
    _, raw = stages.threshold(maps)
    assert len(tracker.tracks) == 2
    for lane in tracker.tracks:
        det = stages.lane_build(maps, lane.map_index, raw, tracker.config)
        assert det is not None
        np.testing.assert_allclose(lane.points, det.points, atol=1 / 32)
