"""The LDW on lanes-in input: a lane-output detector's point lanes instead of maps.

- The default drive and a slow departure seen by the simulated lane-output detector
  (``--detector lanes``, its noisy level) give the same warnings as from the maps: every
  departure warned once, on its side, inside the ISO 17361 zone, within a few frames of the
  maps' warning, and no false warning.
- A CULane-layout clip run on ``.lines.txt`` predictions (``--clip DIR --lanes DIR``) warns as
  the same clip run on its maps; a bad prediction file skips its frame with a message.
- The command line: ``--detector lanes`` is recorded in summary.json; ``--lanes`` without
  ``--clip``, ``--detector`` with ``--clip`` and ``--detector-level`` without ``--detector
  lanes`` are usage errors.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from ldw_demo.cli import main
from ldw_demo.drive import segments_for
from ldw_demo.lane_input import LaneInput
from ldw_demo.pipeline import LdwPipeline
from ldw_demo.runner import RunResult
from ldw_demo.sources import FrameInput, clip_segment, synthetic_segment
from pyroneld.synth import make_scenario, write_culane_clip
from pyroneld.synth.lane_detector import SimulatedLaneDetector

from .conftest import ISO_LATEST_M, iso_earliest_m, run_drive

# The lanes' warning may come a few frames (50 ms each) from the maps': they are other
# measurements of the same markings (noisy level: 4 px per point, 4 px per lane).
WARNING_TIME_TOL_S = 0.3
LEVEL = "noisy"

Run = Callable[[str], RunResult]


def _events(result: RunResult) -> list[tuple[int, str, int | None, bool]]:
    """(segment, side, departure, false) of every warning, in order."""
    return [
        (k, w["side"], w["departure"], w["false"])
        for k, s in enumerate(result.segments)
        for w in s.warnings
    ]


def _assert_same_warnings(maps: RunResult, lanes: RunResult) -> None:
    assert [s.name for s in lanes.segments] == [s.name for s in maps.segments]
    assert _events(lanes) == _events(maps)
    for m, s in zip(maps.segments, lanes.segments, strict=True):
        assert s.departures_expected == m.departures_expected
        assert s.departures_warned == s.departures_expected and s.missed_departures == 0
        assert s.false_warnings == 0 and s.warnings_issued == s.departures_expected
        for wm, wl in zip(m.warnings, s.warnings, strict=True):
            assert abs(wl["t"] - wm["t"]) <= WARNING_TIME_TOL_S, (wm, wl)
            assert ISO_LATEST_M <= wl["truth_dlc"] <= iso_earliest_m(wl["truth_rate"]), wl


@pytest.mark.slow
def test_the_default_drive_warns_the_same_from_lanes_as_from_maps(tmp_path: Path) -> None:
    maps = run_drive(segments_for(None), tmp_path / "maps")
    lanes = run_drive(segments_for(None, detector=LEVEL), tmp_path / "lanes")
    assert maps.summary["totals"]["departures_expected"] == 3
    _assert_same_warnings(maps, lanes)
    assert lanes.summary["totals"]["frames"] == maps.summary["totals"]["frames"]
    assert lanes.summary["totals"]["frames_failed"] == 0
    # the tracker ran on the lanes: no frame was a fault, and the offset follows the truth
    assert all(r.fault is None for r in lanes.records)
    for s in lanes.segments:
        assert s.rms["offset_m"] is not None and s.rms["offset_m"] < 0.05


@pytest.mark.slow
def test_a_slow_drift_warns_the_same_from_lanes(scenario_run: Run, tmp_path: Path) -> None:
    name = "drift_left_0.1mps_72kmh"
    lanes = run_drive(segments_for(name, detector=LEVEL), tmp_path)
    _assert_same_warnings(scenario_run(name), lanes)


def test_a_lane_frame_is_tracked_in_camera_pixels() -> None:
    sc = make_scenario("lane_keeping")
    seg = synthetic_segment(sc, max_seconds=1.0, detector="clean")
    pipeline = LdwPipeline(seg.calibration)
    cycles = [pipeline.step(fr) for fr in seg.frames(False)]
    first = next(iter(seg.frames(False)))
    assert first.maps is None and first.lanes is not None
    assert first.size == (sc.camera.width, sc.camera.height)
    last = cycles[-1]
    assert last.fault is None
    left, right = last.lanes
    assert left is not None and right is not None
    # the ego lanes at the bottom row sit on the true ego markings (camera pixels)
    truth = sc.truth(len(cycles) - 1)
    y = sc.camera.height - 1
    for lane, true in ((left, truth.ego_left), (right, truth.ego_right)):
        x_true = np.interp(y, true[::-1, 1], true[::-1, 0])
        assert abs(lane.x_at(y) - x_true) < 5.0
    assert last.lane is not None and abs(last.lane.offset - truth.lateral_offset) < 0.05


def test_the_video_frame_of_a_lane_cycle_has_the_camera_size() -> None:
    pytest.importorskip("cv2")
    from ldw_demo.video import PANEL_HEIGHT, render_frame

    sc = make_scenario("lane_keeping")
    seg = synthetic_segment(sc, max_seconds=0.2, detector="clean")
    pipeline = LdwPipeline(seg.calibration)
    cycle = [pipeline.step(fr) for fr in seg.frames(False)][-1]
    image = render_frame(cycle, None, "lanes", seg.calibration.track_width)
    assert image.shape == (sc.camera.height + PANEL_HEIGHT, sc.camera.width, 3)


def test_a_frame_without_maps_or_lanes_is_a_fault_not_a_crash() -> None:
    seg = synthetic_segment(make_scenario("lane_keeping"), max_seconds=0.0)
    fr = next(iter(seg.frames(False)))
    empty = FrameInput(fr.index, fr.t, None, fr.speed, fr.turn_signal, fr.truth, fr.image)
    cycle = LdwPipeline(seg.calibration).step(empty)
    assert cycle.fault is not None and "neither maps nor lanes" in cycle.fault
    assert len(cycle.messages) == 3


def _write_lines(folder: Path, name: str, lanes: tuple[np.ndarray, ...]) -> None:
    text = "".join(" ".join(f"{x:.3f} {y:.3f}" for x, y in lane) + "\n" for lane in lanes)
    (folder / f"{name}.lines.txt").write_text(text)


@pytest.fixture(scope="module")
def clip_with_predictions(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """The smoke drive's departure as a synthetic CULane clip, and the simulated lane-output
    detector's predictions for its frames as .lines.txt files."""
    sc = make_scenario("drift_right_0.8mps_72kmh")
    frames = range(0, 121)
    root = tmp_path_factory.mktemp("lanes-clip")
    clip = write_culane_clip(sc, root / "clip", frames=frames)
    preds = root / "preds"
    preds.mkdir()
    detector = SimulatedLaneDetector(sc.camera, LEVEL, seed=sc.seed)
    for i in frames:
        name = sorted(clip.glob("*.jpg"))[i].stem
        _write_lines(preds, name, detector.detect(sc.truth(i)).lanes)
    return clip, preds


@pytest.mark.slow
def test_a_clip_warns_the_same_from_its_predictions(
    clip_with_predictions: tuple[Path, Path], tmp_path: Path
) -> None:
    clip, preds = clip_with_predictions
    maps = run_drive([clip_segment(clip)], tmp_path / "maps")
    seg = clip_segment(clip, lanes_dir=preds)
    assert seg.info["lanes"] == str(preds)
    lanes = run_drive([seg], tmp_path / "lanes")
    assert maps.segments[0].departures_expected == 1
    _assert_same_warnings(maps, lanes)
    assert not seg.skipped


@pytest.mark.slow
def test_a_bad_prediction_file_skips_its_frame(
    clip_with_predictions: tuple[Path, Path], tmp_path: Path
) -> None:
    clip, preds = clip_with_predictions
    bad = tmp_path / "preds"
    bad.mkdir()
    files = sorted(preds.glob("*.lines.txt"))
    for f in files:
        (bad / f.name).write_bytes(f.read_bytes())
    (bad / files[50].name).write_text("12.5 300 nonsense\n")
    missing = files[60].name
    (bad / missing).unlink()  # no file: the detector found nothing, not an error
    seg = clip_segment(clip, lanes_dir=bad)
    result = run_drive([seg], tmp_path / "out")
    assert result.summary["totals"]["frames"] == len(files) - 1
    assert len(seg.skipped) == 1 and files[50].name in seg.skipped[0]


def test_a_missing_predictions_folder_is_a_clear_error(
    clip_with_predictions: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    clip, _ = clip_with_predictions
    args = ["--clip", str(clip), "--lanes", str(tmp_path / "nowhere"), "--no-progress"]
    assert main([*args, "--no-video", "--no-plot", "--out", str(tmp_path / "o")]) == 1
    assert "nowhere: not a directory" in capsys.readouterr().err


def test_the_command_line_runs_the_lane_detector(tmp_path: Path) -> None:
    out = tmp_path / "out"
    argv = ["--scenario", "smoke", "--detector", "lanes", "--detector-level", "degraded"]
    argv += ["--interface", "virtual", "--no-video", "--no-plot", "--no-progress"]
    assert main([*argv, "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["input"]["detector"] == {
        "kind": "simulated lane-output detector",
        "level": "degraded",
    }
    assert summary["totals"]["departures_warned"] == 1
    assert summary["totals"]["false_warnings"] == 0


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--lanes", "x"], "--lanes DIR goes with --clip"),
        (["--clip", "x", "--detector", "lanes"], "--detector is for the synthetic drive"),
        (["--detector-level", "noisy"], "--detector-level needs --detector lanes"),
        (["--detector", "lidar"], "invalid choice"),
    ],
)
def test_lane_input_usage_errors(
    argv: list[str], message: str, capsys: pytest.CaptureFixture
) -> None:
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_lane_input_keeps_the_detectors_slots() -> None:
    sc = make_scenario("lane_keeping")
    det = SimulatedLaneDetector(sc.camera, "clean", seed=0).detect(sc.truth(0))
    li = LaneInput.from_detected(det, sc.camera.width, sc.camera.height)
    assert li.slots == det.slots and len(li.lanes) == len(det.lanes)
    assert all(np.all(np.diff(lane[:, 1]) > 0) for lane in li.lanes)  # rows increasing
    unhinted = LaneInput.from_detected(
        type(det)(name="0", lanes=det.lanes, slots=(None,) * len(det.lanes)), 1640, 590
    )
    assert unhinted.slots is None
