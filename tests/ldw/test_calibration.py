"""Calibration files and the auto-calibration, against cameras known by construction.

Tolerances of the auto-calibration (stated in docs/LDW.md): the horizon row within 1 px, the
pitch within 2 mrad (when the principal point really is at the image centre), the mounting
height within 2 %, the yaw within 5 mrad (the vehicle's mean heading over the calibration
frames: the lane-keeping weave reaches 5 mrad), and the demo's lateral offset on the
auto-calibrated clip within the 5 cm RMS goal of the truth.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

from ldw_demo.calibration import (
    CalibrationError,
    auto_calibrate,
    camera_from_vanishing_point,
    load_calibration,
    vanishing_point,
    write_calibration,
)
from ldw_demo.sources import clip_segment
from pyroneld.culane import default_sample_dir, load_maps, read_clip
from pyroneld.synth import CameraModel, MapRenderer, Scenario, make_scenario, write_culane_clip

from .conftest import run_drive

TOML = """
[camera]
image_width_px = 1280
image_height_px = 720
focal_length_px = 900.0
principal_point_px = [640.5, 350.0]
mount_height_m = 1.3
pitch_deg = 1.5
yaw_deg = -0.5
mount_lateral_m = 0.1
mount_forward_m = -0.4

[vehicle]
track_width_m = 1.80
"""
CLIP_FRAMES = 100
HORIZON_TOL_PX = 1.0
PITCH_TOL_RAD = 0.002
YAW_TOL_RAD = 0.005
HEIGHT_TOL = 0.02
OFFSET_RMS_GOAL_M = 0.05


def _with_camera(scenario: Scenario, camera: CameraModel) -> Scenario:
    sim = scenario.simulator
    r = sim.renderer
    renderer = MapRenderer(camera, r.map_size, r.response, r.crop_rows)
    return Scenario(
        name=scenario.name,
        description=scenario.description,
        simulator=dataclasses.replace(sim, renderer=renderer),
        duration=scenario.duration,
        fps=scenario.fps,
        seed=scenario.seed,
        tags=scenario.tags,
    )


def test_a_toml_file_gives_its_camera(tmp_path: Path) -> None:
    path = tmp_path / "cam.toml"
    path.write_text(TOML)
    cal = load_calibration(path)
    cam = cal.camera
    assert (cam.width, cam.height) == (1280, 720)
    assert cam.fx == cam.fy == 900.0
    assert (cam.cx, cam.cy) == (640.5, 350.0)
    assert cam.mount_height == 1.3
    assert cam.pitch == pytest.approx(math.radians(1.5))
    assert cam.yaw == pytest.approx(math.radians(-0.5))
    assert (cam.mount_lateral, cam.mount_forward) == (0.1, -0.4)
    assert cal.track_width == 1.80 and cal.marking_width == 0.15
    # Written back as JSON and read again: the same calibration.
    again = load_calibration(write_calibration(cal, tmp_path / "cam.json"))
    for key, value in cam.to_dict().items():
        assert getattr(again.camera, key) == pytest.approx(value, rel=1e-12), key
    assert again.track_width == cal.track_width


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"camera": {"image_width_px": 10, "colour": 1}}, r"unknown key\(s\) \['colour'\]"),
        ({"lens": {}}, r"unknown section\(s\) \['lens'\]"),
        ({"camera": {"mount_height_m": None}}, "missing mount_height_m"),
        ({"camera": {"pitch_deg": "up"}}, "pitch_deg must be a number"),
        ({"camera": {"mount_height_m": -1.0}}, "mount_height must be above the road"),
        ({"vehicle": {"track_width_m": 9.0}}, "track_width_m must be"),
        ({"camera": {"principal_point_px": [1.0]}}, r"principal_point_px must be \[cx, cy\]"),
    ],
)
def test_bad_calibration_files_are_named(tmp_path: Path, change: dict, message: str) -> None:
    base = {
        "camera": {
            "image_width_px": 1640,
            "image_height_px": 590,
            "focal_length_px": 500.0,
            "principal_point_px": [819.5, 305.0],
            "mount_height_m": 1.15,
        }
    }
    for section, values in change.items():
        part = base.setdefault(section, {})
        for key, value in values.items():
            if value is None:
                part.pop(key, None)
            else:
                part[key] = value
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(base))
    with pytest.raises(CalibrationError, match=message):
        load_calibration(path)


def test_unreadable_files_are_named(tmp_path: Path) -> None:
    (tmp_path / "a.toml").write_text("[camera\n")
    with pytest.raises(CalibrationError, match="not valid TOML"):
        load_calibration(tmp_path / "a.toml")
    (tmp_path / "a.yaml").write_text("x: 1")
    with pytest.raises(CalibrationError, match=r"\.toml or \.json"):
        load_calibration(tmp_path / "a.yaml")
    with pytest.raises(CalibrationError, match="cannot read"):
        load_calibration(tmp_path / "missing.json")


def test_vanishing_point_by_hand() -> None:
    # x = -1.5 y + 800 and x = 1.5 y - 100 meet at y = 300, x = 350.
    assert vanishing_point(-1.5, 800.0, 1.5, -100.0) == pytest.approx((350.0, 300.0))
    with pytest.raises(CalibrationError, match="parallel"):
        vanishing_point(1.0, 0.0, 1.0, 5.0)


@pytest.mark.parametrize(("u", "v"), [(819.5, 294.5), (900.0, 250.0), (700.0, 330.0)])
def test_camera_from_vanishing_point_projects_forward_onto_it(u: float, v: float) -> None:
    cam = camera_from_vanishing_point(u, v, 1640, 590, 500.0, 1.2)
    # A point far straight ahead of the vehicle lands on the vanishing point.
    pu, pv = cam.ground_to_image(1e7, 0.0)
    assert float(pu) == pytest.approx(u, abs=1e-3)
    assert float(pv) == pytest.approx(v, abs=1e-3)


@pytest.mark.slow
@pytest.mark.parametrize(
    "camera",
    [
        CameraModel(pitch=0.03, yaw=0.01, mount_height=1.35, cy=(590 - 1) / 2.0),
        CameraModel.culane(),
    ],
    ids=["pitched-yawed-1.35m", "culane-default"],
)
def test_auto_calibration_on_a_synthetic_clip(tmp_path: Path, camera: CameraModel) -> None:
    scenario = _with_camera(make_scenario("lane_keeping"), camera)
    clip = write_culane_clip(scenario, tmp_path / "clip", frames=range(CLIP_FRAMES))
    seg = clip_segment(clip)
    est = seg.calibration.camera
    assert seg.calibration.source == "auto"
    assert "lane width 3.6 m" in seg.calibration.assumptions
    assert est.horizon_row() == pytest.approx(camera.horizon_row(), abs=HORIZON_TOL_PX)
    assert est.mount_height == pytest.approx(camera.mount_height, rel=HEIGHT_TOL)
    assert est.yaw == pytest.approx(camera.yaw, abs=YAW_TOL_RAD)
    if camera.cy == (camera.height - 1) / 2.0:  # identifiable only with the centre assumed
        assert est.pitch == pytest.approx(camera.pitch, abs=PITCH_TOL_RAD)
    result = run_drive([seg], tmp_path / "out")
    (summary,) = result.segments
    assert summary.rms["offset_m"] is not None
    assert summary.rms["offset_m"] <= OFFSET_RMS_GOAL_M, summary.rms
    assert summary.frames == CLIP_FRAMES


def test_auto_calibration_needs_both_lanes() -> None:
    empty = (np.zeros((4, 351, 976), np.uint8) for _ in range(10))
    with pytest.raises(CalibrationError, match="at least 5 frames with both ego lanes"):
        auto_calibrate(empty, (1640, 590))


def _ground_truth_vanishing_point(frames: list) -> tuple[float, float]:
    """Median crossing of straight-line fits x = a y + b to each frame's outermost two
    ground-truth lanes (camera pixels): the oracle, independent of the maps and the tracker."""
    points = []
    for f in frames:
        if not f.lanes or len(f.lanes) < 2:
            continue
        fits = sorted(
            ((np.polyfit(lane[:, 1], lane[:, 0], 1), float(lane[:, 0].mean())) for lane in f.lanes),
            key=lambda fit: fit[1],
        )
        (a1, b1), (a2, b2) = fits[0][0], fits[-1][0]
        y = (b2 - b1) / (a1 - a2)
        points.append((a1 * y + b1, y))
    u, v = np.median(np.asarray(points), axis=0)
    return float(u), float(v)


# On the real sample the tracked lanes' vanishing point lies 11 px above the ground truth's
# (the network's ridges are not the annotators' lines; measured: (752, 294) vs (749, 305)).
SAMPLE_VP_TOL_PX = 15.0
# pyroneld.synth fitted the CULane camera height to the sample's ground truth: 1.15 m for a
# 3.6 m lane (pyroneld.camera.CULANE_MOUNT_HEIGHT_M).
SAMPLE_HEIGHT_M = 1.15
SAMPLE_HEIGHT_TOL = 0.1


@pytest.mark.sample
def test_auto_calibration_on_the_culane_sample_agrees_with_its_ground_truth() -> None:
    sample = default_sample_dir()
    if sample is None:
        pytest.skip("CULane sample not found (set RONELD_SAMPLE_DIR or see tests/conftest.py)")
    frames = read_clip(sample)
    cal = auto_calibrate((load_maps(f) for f in frames), (1640, 590))
    u, v = _ground_truth_vanishing_point(frames)
    assert cal.details["vanishing_point_u_px"] == pytest.approx(u, abs=SAMPLE_VP_TOL_PX)
    assert cal.details["vanishing_point_v_px"] == pytest.approx(v, abs=SAMPLE_VP_TOL_PX)
    assert cal.camera.mount_height == pytest.approx(SAMPLE_HEIGHT_M, rel=SAMPLE_HEIGHT_TOL)
