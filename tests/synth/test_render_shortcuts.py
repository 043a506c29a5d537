"""The renderer's shortcuts against the plain computations they stand for.

The renderer blurs and filters only the rectangle of a map that can be non-zero, stretches noise
cells by a block copy, and takes fine-celled noise from a per-drive bank (docs/SYNTH.md,
"Speed"). The oracles here are the plain operations written out with OpenCV: a Gaussian blur
and the 9 x 9 zero-padded mean filter over the whole network region, noise stretched over the
map by ``cv2.resize``, clipping and 8-bit rounding.
"""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np
import pytest
from numpy.typing import NDArray

from pyroneld.camera import CameraModel
from pyroneld.synth.nuisances import (
    FRESH_NOISE_MAX_VALUES,
    NoiseBank,
    Nuisances,
    frame_rng,
    noise_values,
    uses_noise_bank,
)
from pyroneld.synth.render import Blob, Box, MapEffects, MapRenderer, ResponseModel
from pyroneld.synth.road import Marking, MarkingStyle, lateral_offsets

MAP_W, MAP_H = 976, 351
CROP_ROW = 143  # 240 camera rows of 590, at 351 map rows
NET_ROWS = MAP_H - CROP_ROW
BOX = 9  # the ENet-SAD test script's mean filter

# Blobs anywhere in the network region, at its edges too (left, right, crop row, bottom row), in
# two maps at once and overlapping in one; one map is left empty.
BLOBS = (
    Blob(0, 3.0, 200.0, 6.0, 9.0, 0.7),
    Blob(0, 970.0, 348.0, 12.0, 5.0, 0.5),
    Blob(1, 488.0, 146.0, 4.0, 4.0, 0.9),
    Blob(1, 500.0, 150.0, 8.0, 6.0, 0.6),
    Blob(3, 250.0, 300.0, 20.0, 30.0, 0.8),
)


def _render(box: int, effects: MapEffects, dtype: type = np.float32) -> NDArray[Any]:
    rend = MapRenderer(CameraModel(), response=ResponseModel(box=box))
    return np.asarray(rend.render([], effects, dtype))


def _mean_filter(maps: NDArray[np.float32]) -> NDArray[np.float32]:
    """The whole network region of each map through the zero-padded 9 x 9 mean filter."""
    out = np.zeros_like(maps)
    for k in range(maps.shape[0]):
        out[k, CROP_ROW:] = cv2.blur(
            np.ascontiguousarray(maps[k, CROP_ROW:]), (BOX, BOX), borderType=cv2.BORDER_CONSTANT
        )
    return out


def _stretched(grid: NDArray[np.float32], rows: int) -> NDArray[np.float32]:
    return np.stack(
        [cv2.resize(g, (MAP_W, rows), interpolation=cv2.INTER_NEAREST) for g in grid]
    ).astype(np.float32)


def test_filtering_only_what_can_be_non_zero_is_filtering_the_whole_map() -> None:
    # Blobs are drawn the same whatever the filter (unlike ridges, whose peak is compensated
    # for it), so the renderer without its mean filter gives the drawing itself.
    drawn = _render(1, MapEffects(blobs=BLOBS))
    got = _render(BOX, MapEffects(blobs=BLOBS))
    assert np.abs(got - _mean_filter(drawn)).max() < 1e-6
    assert got[2].max() == 0.0 and got[0].max() > 0.0


@pytest.mark.parametrize("cell", [1, 2, 3, 4])
@pytest.mark.parametrize("dtype", [np.float32, np.uint8])
def test_noise_is_added_after_the_filter_then_clipped_and_rounded(cell: int, dtype: type) -> None:
    first_row = 180
    rows = MAP_H - first_row
    rng = np.random.default_rng(5)
    grid = 0.2 * rng.standard_normal((4, -(-rows // cell), -(-MAP_W // cell)), dtype=np.float32)
    effects = MapEffects(blobs=BLOBS, noise=grid, noise_first_row=first_row)
    expect = _mean_filter(_render(1, MapEffects(blobs=BLOBS)))
    expect[:, first_row:] += _stretched(grid, rows)
    np.clip(expect, 0.0, 1.0, out=expect)
    got = _render(BOX, effects, dtype)
    if dtype is np.uint8:
        diff = np.abs(got.astype(np.int16) - np.rint(expect * 255.0).astype(np.int16))
        assert diff.max() <= 1 and np.count_nonzero(diff) < 1e-4 * diff.size
    else:
        assert np.abs(got - expect).max() < 1e-6
    assert np.count_nonzero(got[2, :first_row]) == 0 and np.count_nonzero(got[2, first_row:]) > 0


@pytest.mark.parametrize("boxes", [(), (Box(400.0, 250.0, 600.0, 351.0, keep=0.0),)])
def test_blur_is_a_gaussian_blur_of_the_whole_maps_then_the_filter(boxes: tuple[Box, ...]) -> None:
    sigma = 1.5
    drawn = _render(1, MapEffects(blobs=BLOBS, boxes=boxes))
    blurred = np.zeros_like(drawn)
    for k in range(4):
        blurred[k, CROP_ROW:] = cv2.GaussianBlur(
            np.ascontiguousarray(drawn[k, CROP_ROW:]), (0, 0), sigma
        )
    got = _render(BOX, MapEffects(blobs=BLOBS, boxes=boxes, blur_sigma=sigma))
    assert np.abs(got - _mean_filter(blurred)).max() < 1e-6


def test_noise_bank_is_the_seeds_and_every_window_is_a_grid_of_gaussian_cells() -> None:
    knobs = Nuisances(pixel_noise=0.05, noise_cell_px=2)
    width, rows = 976, 172
    a, b = NoiseBank(knobs, 3, width, rows), NoiseBank(knobs, 3, width, rows)
    assert np.array_equal(a.bank, b.bank)
    assert not np.array_equal(a.bank, NoiseBank(knobs, 4, width, rows).bank)
    # One frame's grid is 86 x 488 cells of 2 px (as noise_field draws it); the bank holds
    # three times as many down and across.
    assert a.bank.shape == (4, 3 * 86, 3 * 488)
    assert abs(float(a.bank.std()) - 0.05) < 0.001 and abs(float(a.bank.mean())) < 0.001
    # The four maps' banks are independent.
    corr = np.corrcoef(a.bank.reshape(4, -1))
    assert np.abs(corr - np.eye(4)).max() < 0.01
    # A frame's window depends on its own random stream only.
    w0, w0_again = a.window(frame_rng(3, 0)), b.window(frame_rng(3, 0))
    w1 = a.window(frame_rng(3, 1))
    assert w0.shape == (4, 86, 488)
    assert np.array_equal(w0, w0_again) and not np.array_equal(w0, w1)


def test_fine_cells_use_the_bank_and_coarse_ones_fresh_noise() -> None:
    # noisy: 2 px cells over 976 x 172 px, 4 maps: 4 * 86 * 488 = 167 872 values a frame.
    fine = Nuisances(pixel_noise=0.05, noise_cell_px=2)
    coarse = Nuisances(pixel_noise=0.04, noise_cell_px=4)
    assert noise_values(fine, 976, 172) == 4 * 86 * 488
    assert noise_values(coarse, 976, 172) == 4 * 43 * 244
    assert 4 * 43 * 244 <= FRESH_NOISE_MAX_VALUES < 4 * 86 * 488
    assert uses_noise_bank(fine, 976, 172) and not uses_noise_bank(coarse, 976, 172)
    assert not uses_noise_bank(Nuisances(), 976, 172)


def test_a_noise_bank_needs_noise() -> None:
    with pytest.raises(ValueError, match="needs pixel_noise > 0"):
        NoiseBank(Nuisances(), 0, 976, 172)
    with pytest.raises(ValueError, match="at least 1 x 1 px"):
        NoiseBank(Nuisances(pixel_noise=0.1), 0, 976, 0)


def test_lateral_offsets_are_each_markings_lateral() -> None:
    markings = (
        Marking(1.8),
        Marking(-5.4, MarkingStyle(width=0.3)),
        Marking(0.7, s_start=120.0, s_end=180.0, slope=0.02),
        Marking(-1.1, slope=-0.01),
    )
    s = np.linspace(100.0, 400.0, 37)
    got = lateral_offsets(markings, s)
    assert got.shape == (4, 37)
    for mk, row in zip(markings, got, strict=True):
        assert np.array_equal(row, mk.lateral(s))
