"""Rendered maps: markings land where the camera model says, maps look like the sample's.

The oracle for positions is the pinhole formula written out by hand for a level camera
(u = cx - f * y / x, x = f * h / (v - cy)), not the camera module.
"""

from __future__ import annotations

import numpy as np
import pytest

from pyroneld.camera import CameraModel
from pyroneld.synth import make_scenario
from pyroneld.synth.nuisances import Nuisances
from pyroneld.synth.render import MapRenderer, Ridge
from pyroneld.synth.road import Road, straight
from pyroneld.synth.simulator import Simulator
from pyroneld.synth.vehicle import LateralProfile, Trajectory

from .conftest import ridge_centre

MAP_W, MAP_H = 976, 351
CROP_ROW = 143  # 240 camera rows of 590, at 351 map rows
LANE_WIDTH = 3.6
OFFSET = 0.5  # vehicle centre left of the lane centre (m)


def _offset_drive(offset: float, nuisances: Nuisances | None = None) -> Simulator:
    road = Road(straight(2000.0), n_lanes=3, lane_width=LANE_WIDTH)
    profile = LateralProfile(road.lane_centre(1) + offset)
    traj = Trajectory(road, profile, speed=25.0)
    return Simulator(traj, MapRenderer(CameraModel()), nuisances=nuisances or Nuisances())


def _hand_u(cam: CameraModel, rows: np.ndarray, lateral: float) -> np.ndarray:
    sx, sy = MAP_W / cam.width, MAP_H / cam.height
    f_x, f_y, cx, cy = cam.fx * sx, cam.fy * sy, cam.cx * sx, cam.cy * sy
    distance = f_y * cam.mount_height / (rows - cy)
    return cx - f_x * lateral / distance


def test_vehicle_half_a_metre_left_puts_the_markings_where_the_camera_says() -> None:
    sim = _offset_drive(OFFSET)
    maps = sim.maps(0, 0.0, dtype=np.float32)
    cam = sim.camera
    horizon = cam.cy * MAP_H / cam.height
    rows = np.arange(int(horizon) + 15, MAP_H - 6, 7).astype(np.float64)
    for k, lateral in ((1, LANE_WIDTH / 2 - OFFSET), (2, -LANE_WIDTH / 2 - OFFSET)):
        expect = _hand_u(cam, rows, lateral)
        got = np.array(
            [ridge_centre(maps[k, int(r)], e) for r, e in zip(rows, expect, strict=True)]
        )
        inside = (expect > 10) & (expect < MAP_W - 10)
        assert np.count_nonzero(inside) > 10
        assert np.abs(got - expect)[inside].max() < 0.15, (k, np.abs(got - expect).max())


def test_ego_maps_follow_the_current_lane_and_swap_in_a_lane_change() -> None:
    sc = make_scenario("lane_change_left")
    change = sc.lane_changes[0]
    i = change.frame
    before, after = sc.truth(i - 1), sc.truth(i)
    assert (before.lane_index, after.lane_index) == (1, 0)
    assert before.map_markings == (0, 1, 2, 3)
    assert after.map_markings == (None, 0, 1, 2)
    # The marking crossed is ego-left just before and ego-right just after: the two ridges at
    # the bottom of the image are one frame of motion apart.
    row = MAP_H - 20
    m0, m1 = sc.maps(i - 1), sc.maps(i)
    x0 = float(np.argmax(m0[1, row]))
    x1 = float(np.argmax(m1[2, row]))
    assert abs(x1 - x0) < 15.0
    assert m1[0].max() == 0  # no marking left of the leftmost lane's left edge


def test_nothing_above_the_crop_row_even_with_noise() -> None:
    sc = make_scenario("noisy")
    for i in (0, 37, 111):
        maps = sc.maps(i)
        assert maps[:, :CROP_ROW].max() == 0
        assert maps[:, CROP_ROW:].max() > 0


def test_clean_ridges_peak_near_250_and_dtypes_agree() -> None:
    sim = _offset_drive(0.0)
    m8 = sim.maps(0, 0.0, dtype=np.uint8)
    mf = np.asarray(sim.maps(0, 0.0, dtype=np.float32), dtype=np.float32)
    assert m8.shape == mf.shape == (4, MAP_H, MAP_W)
    peaks = m8.reshape(4, -1).max(axis=1)
    assert np.all((peaks >= 240) & (peaks <= 252)), peaks
    assert np.abs(mf * 255.0 - m8.astype(np.float32)).max() <= 0.5 + 1e-3
    assert mf.min() >= 0.0 and mf.max() <= 1.0


def test_ridge_is_several_pixels_wide_like_the_sample() -> None:
    # The sample's ego ridges are 11.5-13 px wide at half maximum, normal to the ridge
    # (docs/SYNTH.md); measure one synthetic ridge the same way.
    sim = _offset_drive(0.0)
    maps = sim.maps(0, 0.0, dtype=np.float32)
    row = 260
    prof = maps[1, row].astype(np.float64)
    x = int(np.argmax(prof))
    above = np.nonzero(prof >= prof[x] / 2.0)[0]
    above = above[np.abs(above - x) < 40]
    slope = np.polyfit([250, 270], [np.argmax(maps[1, 250]), np.argmax(maps[1, 270])], 1)[0]
    fwhm_normal = (above.max() - above.min() + 1) / np.sqrt(1 + slope**2)
    assert 10.0 < fwhm_normal < 14.5


def test_unknown_dtype_and_map_index_are_rejected() -> None:
    rend = MapRenderer(CameraModel())
    with pytest.raises(ValueError, match="uint8 or float32"):
        rend.render([], dtype=np.int16)
    sim = _offset_drive(0.0)
    state = sim.state(0.0)
    rows = sim.project(state)[1].rows(*rend.scale, rend.crop_row, rend.height)
    with pytest.raises(ValueError, match="map_index must be 0..3"):
        rend.render([Ridge(4, rows)])
