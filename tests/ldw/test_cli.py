"""``ldw-demo`` end to end: outputs, the summary's figures, the fallback line, bad input.

The command runs in-process (``main(argv)``) on the short smoke drive; one run renders the
video to check it holds every frame.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import can
import cv2
import pytest

from ldw_demo.cli import main
from ldw_demo.verify import check_log

SMOKE = ["--scenario", "smoke", "--no-progress"]


def test_the_smoke_drive_writes_every_output(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "out"
    assert main([*SMOKE, "--interface", "virtual", "--channel", "cli", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "drift_right_0.8mps_72kmh" in printed and "total" in printed
    assert "latency maps -> CAN out" in printed
    summary = json.loads((out / "summary.json").read_text())
    can_info = summary["can"]
    assert can_info["interface"] == "virtual" and not can_info["fell_back_to_virtual"]
    assert can_info["frames_failed"] == 0
    (scenario,) = summary["scenarios"]
    n = scenario["frames"]
    assert can_info["frames_sent"] == 3 * n == scenario["frames_sent"]
    assert scenario["departures_expected"] == 1 and scenario["departures_warned"] == 1
    assert scenario["false_warnings"] == 0
    assert scenario["warnings"][0]["in_iso_zone"] is True
    assert scenario["rms"]["offset_m"] < 0.05
    assert summary["latency_ms"]["median"] > 0.0
    assert len(check_log(out / "ldw_can.log")) == 3 * n
    assert (out / "ldw_report.png").stat().st_size > 0
    video = cv2.VideoCapture(str(out / "ldw_demo.mp4"))
    frames = 0
    while video.read()[0]:
        frames += 1
    video.release()
    assert frames == n


def test_a_missing_vcan_falls_back_with_one_line_and_completes(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    out = tmp_path / "out"
    argv = [*SMOKE, "--no-video", "--no-plot", "--channel", "ldwtest_nosuch0", "--out", str(out)]
    assert main(argv) == 0
    err = capsys.readouterr().err.splitlines()
    fallback = [line for line in err if "falling back" in line]
    assert len(fallback) == 1 and "ip link add dev vcan0 type vcan" in fallback[0]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["can"]["fell_back_to_virtual"] is True
    assert summary["can"]["interface"] == "virtual"
    assert summary["can"]["interface_requested"] == "socketcan"
    frames = list(can.LogReader(str(out / "ldw_can.log")))
    assert len(frames) == summary["can"]["frames_sent"] > 0
    assert not (out / "ldw_demo.mp4").exists() and not (out / "ldw_report.png").exists()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--clip", "/no/such/clip"], "/no/such/clip: not a directory"),
        (["--camera", "/no/such/camera.toml"], "cannot read the calibration file"),
    ],
)
def test_bad_input_exits_1_with_a_message(
    argv: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    assert main([*argv, "--out", str(tmp_path)]) == 1
    assert message in capsys.readouterr().err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--scenario", "no_such_drive"], "unknown scenario 'no_such_drive'; choose one of: smoke"),
        (["--tlc", "0"], "argument --tlc: must be positive, got 0"),
    ],
)
def test_usage_errors_exit_2_with_a_message(
    argv: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    assert main([*argv, "--out", str(tmp_path)]) == 2
    assert message in capsys.readouterr().err


def test_list_and_module_entry_point(tmp_path: Path) -> None:
    # cwd away from the repository root: `python -m` puts the cwd first on sys.path, and the
    # source tree there (without the compiled extension) would shadow the installed package
    listed = subprocess.run(
        [sys.executable, "-m", "ldw_demo", "--list-scenarios"],
        capture_output=True,
        text=True,
        check=True,
        cwd=tmp_path,
    ).stdout.split()
    assert listed[0] == "smoke" and "lane_keeping" in listed and "below_speed_gate" in listed
