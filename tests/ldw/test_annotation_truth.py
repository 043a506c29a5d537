"""Truth from lane annotations: against the simulator's own truth, and verdicts by hand.

A clip written by pyroneld.synth carries both its annotations (``.lines.txt``, the ego lanes
in camera pixels) and the simulator's truth (``synth_truth.json``); with the scenario's camera
as the calibration, the truth derived from the annotations must agree with the simulator's.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from ldw_demo.annotation_eval import NOT_JUDGEABLE, REFUTED, SUPPORTED, judge_warning
from ldw_demo.annotation_truth import annotation_truth, horizon_check
from ldw_demo.calibration import Calibration, write_calibration
from ldw_demo.sources import clip_segment
from pyroneld.culane import read_clip
from pyroneld.synth import CameraModel, make_scenario, write_culane_clip

from .conftest import run_drive

CLIP_FRAMES = 40
# The annotations are the simulator's marking centres sampled every 10 camera rows, re-fitted:
# offset, lane width and DLC within 2 cm of the simulator's truth.
TRUTH_TOL_M = 0.02


@pytest.fixture(scope="module")
def synthetic_clip(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    scenario = make_scenario("drift_left_0.5mps_100kmh")
    folder = tmp_path_factory.mktemp("annot")
    clip = write_culane_clip(scenario, folder / "clip", frames=range(40, 40 + CLIP_FRAMES))
    # One frame as a clip of real road shows it in an intersection: nothing annotated.
    empty = sorted(clip.glob("*.lines.txt"))[CLIP_FRAMES // 2]
    empty.write_text("")
    sim = scenario.simulator
    cal = Calibration(
        scenario.camera,
        track_width=sim.vehicle.track_width,
        marking_width=sim.road.styles[0].width,
        source="file",
    )
    camera_file = write_calibration(cal, folder / "camera.json")
    return clip, camera_file


def test_annotation_truth_matches_the_simulators(synthetic_clip: tuple[Path, Path]) -> None:
    clip, camera_file = synthetic_clip
    seg = clip_segment(clip, camera_file=camera_file)
    compared = 0
    for fr in seg.frames(False):
        assert fr.annotated
        if fr.annotation is None:
            continue
        truth, ann = fr.truth, fr.annotation
        assert truth is not None and ann.both
        assert ann.offset == pytest.approx(truth.lateral_offset, abs=TRUTH_TOL_M)
        assert ann.lane_width == pytest.approx(truth.lane_width, abs=TRUTH_TOL_M)
        assert ann.dlc_left == pytest.approx(truth.dlc_left, abs=TRUTH_TOL_M)
        assert ann.dlc_right == pytest.approx(truth.dlc_right, abs=TRUTH_TOL_M)
        compared += 1
    assert compared == CLIP_FRAMES - 1


def test_one_side_annotated_gives_that_sides_dlc_only() -> None:
    cam = CameraModel.culane()
    # A marking 1.8 m to the left, straight ahead: project it, annotate it, derive it back.
    x = np.linspace(3.0, 30.0, 20)
    u, v = cam.ground_to_image(x, np.full_like(x, 1.8))
    ann = annotation_truth([np.column_stack([u, v])], cam, 1.755, 0.15)
    assert ann is not None
    assert ann.right is None and ann.offset is None and ann.dlc_right is None
    assert ann.dlc_left == pytest.approx(1.8 - 0.075 - 1.755 / 2.0, abs=1e-6)
    assert annotation_truth([], cam, 1.755, 0.15) is None


def test_horizon_check_finds_a_pitch_error(synthetic_clip: tuple[Path, Path]) -> None:
    clip, _ = synthetic_clip
    lines = [f.lanes for f in read_clip(clip)]
    cam = make_scenario("lane_keeping").camera
    same = horizon_check(lines, cam)
    assert same["frames"] == CLIP_FRAMES - 1
    assert same["rows_lower"] == pytest.approx(0.0, abs=0.5)
    # A calibration pitched 10 mrad further down puts its horizon f * tan(0.01) rows higher.
    down = CameraModel.culane(pitch=cam.pitch + 0.01)
    off = horizon_check(lines, down)
    assert off["rows_lower"] == pytest.approx(cam.fy * math.tan(0.01), abs=0.5)
    assert off["pitch_diff_mrad"] == pytest.approx(10.0, abs=0.3)


def test_a_clip_run_reports_estimate_against_annotation_truth(
    synthetic_clip: tuple[Path, Path], tmp_path: Path
) -> None:
    clip, camera_file = synthetic_clip
    result = run_drive([clip_segment(clip, camera_file=camera_file)], tmp_path)
    saved = json.loads((tmp_path / "summary.json").read_text())
    (judged,) = saved["annotation_truth"]
    assert judged == json.loads(json.dumps(result.summary["annotation_truth"][0]))
    assert judged["frames_annotated"] == CLIP_FRAMES
    assert judged["frames_without_marking"]["count"] == 1
    assert judged["errors_m"]["offset"]["frames"] > 0
    assert judged["errors_m"]["offset"]["p95"] < 0.05
    assert judged["horizon_check"]["rows_lower"] == pytest.approx(0.0, abs=0.5)


@pytest.mark.parametrize(
    ("dlc", "rate", "verdict"),
    [
        (0.30, 0.40, SUPPORTED),  # departing, inside the zone (earliest 0.75 m)
        (-0.10, 0.20, SUPPORTED),  # on the line
        (0.40, -0.30, REFUTED),  # moving away
        (1.20, 0.30, REFUTED),  # well before the earliest line for 0.3 m/s
        (-0.60, 0.30, REFUTED),  # far past the latest line
        (0.05, -0.30, NOT_JUDGEABLE),  # near the line, moving away: within the truth's margin
        (0.40, 0.02, NOT_JUDGEABLE),  # rate not resolved
        (0.80, 0.40, NOT_JUDGEABLE),  # within 0.1 m of the earliest line
        (None, None, NOT_JUDGEABLE),  # no annotated marking
    ],
)
def test_warning_verdicts_by_hand(dlc: float | None, rate: float | None, verdict: str) -> None:
    assert judge_warning("left", dlc, rate, True)[0] == verdict


def test_a_clip_without_speed_stays_in_standby(
    synthetic_clip: tuple[Path, Path], tmp_path: Path
) -> None:
    clip, camera_file = synthetic_clip
    bare = tmp_path / "bare"
    bare.mkdir()
    for f in clip.iterdir():
        if f.name != "synth_truth.json":
            (bare / f.name).symlink_to(f)
    quiet = run_drive([clip_segment(bare, camera_file=camera_file)], tmp_path / "a")
    assert {r.state for r in quiet.records} == {"STANDBY"}
    assert all(r.speed is None for r in quiet.records)
    given = run_drive(
        [clip_segment(bare, camera_file=camera_file, speed_kmh=100.0)], tmp_path / "b"
    )
    assert "ACTIVE" in {r.state for r in given.records}
