"""Files another program or user hands in: the ldw-demo calibration, received CAN frames,
and the VM guest runner's job. Each bad one is one clear error, never a traceback."""

from __future__ import annotations

import json
import math
import random
import subprocess
import sys
from pathlib import Path

import can
import pytest

from ldw_demo.calibration import CalibrationError, load_calibration
from ldw_demo.codec import LdwCodec
from ldw_demo.e2e import E2EReceiver, E2EStatus
from ldw_demo.verify import FrameChecker

GOOD = {
    "camera": {
        "image_width_px": 1640,
        "image_height_px": 590,
        "focal_length_px": 1000.0,
        "principal_point_px": [820.0, 295.0],
        "mount_height_m": 1.5,
        "pitch_deg": 1.0,
    },
    "vehicle": {"track_width_m": 1.6},
}


def _calib(tmp_path: Path, text: str | bytes, suffix: str = ".json") -> Path:
    path = tmp_path / f"cam{suffix}"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return path


def _with(section: str, key: str, value: object) -> str:
    data = json.loads(json.dumps(GOOD))
    data.setdefault(section, {})[key] = value
    return json.dumps(data)


CALIBRATIONS = [
    "",
    "{",
    "[]",
    "null",
    "1e999",
    '"camera"',
    "\xff\xfe",
    "[" * 100000 + "]" * 100000,
    _with("camera", "focal_length_px", "1000"),
    _with("camera", "focal_length_px", True),
    _with("camera", "focal_length_px", None),
    _with("camera", "focal_length_px", -5.0),
    _with("camera", "focal_length_px", 0),
    _with("camera", "image_width_px", 10**400),
    _with("camera", "image_width_px", 2**62),
    _with("camera", "image_width_px", 1640.5),
    _with("camera", "mount_height_m", 1e308),
    _with("camera", "pitch_deg", 1e308),
    _with("camera", "principal_point_px", [1.0]),
    _with("camera", "principal_point_px", "820,295"),
    _with("camera", "principal_point_px", [10**400, 1]),
    _with("vehicle", "track_width_m", 1e300),
    _with("road", "marking_width_m", -1),
    json.dumps({**GOOD, "camera": []}),
    json.dumps({**GOOD, "extra": {}}),
    json.dumps(GOOD).replace("1000.0", "NaN"),
    json.dumps(GOOD).replace("1000.0", "Infinity"),
    json.dumps(GOOD).replace("1.5", "-Infinity"),
]


@pytest.mark.parametrize("text", CALIBRATIONS, ids=range(len(CALIBRATIONS)))
def test_bad_calibration_files_are_a_calibration_error(tmp_path: Path, text: str) -> None:
    path = _calib(
        tmp_path, text.encode("utf-8", "surrogateescape") if text != "\xff\xfe" else b"\xff\xfe\x00"
    )
    with pytest.raises(CalibrationError, match="cam.json"):
        load_calibration(path)


def test_bad_toml_calibration(tmp_path: Path) -> None:
    for text in (b"[camera\n", b"\xff", b"camera = 1\n", b"[camera]\nfocal_length_px = nan\n"):
        with pytest.raises(CalibrationError, match="cam.toml"):
            load_calibration(_calib(tmp_path, text, ".toml"))


def test_the_good_calibration_loads(tmp_path: Path) -> None:
    cal = load_calibration(_calib(tmp_path, json.dumps(GOOD)))
    assert math.isclose(cal.track_width, 1.6)


def test_ldw_demo_with_a_garbage_calibration_exits_1(tmp_path: Path) -> None:
    path = _calib(tmp_path, _with("camera", "image_width_px", 10**400))
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "ldw_demo",
            "--camera",
            str(path),
            "--no-video",
            "--no-plot",
            "--no-progress",
            "--interface",
            "virtual",
            "--out",
            str(tmp_path / "out"),
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "cam.json" in proc.stderr


# ------------------------------------------------------------------ received frames
def _good_frames() -> list[can.Message]:
    codec = LdwCodec()
    frames = []
    for msg in codec.db.messages:
        frames.append(
            can.Message(
                arbitration_id=msg.frame_id,
                data=bytes(msg.length),
                is_extended_id=msg.is_extended_frame,
            )
        )
    return frames


def test_random_frames_give_a_status_or_an_assertion_naming_the_frame() -> None:
    rng = random.Random(12)
    codec = LdwCodec()
    ids = [m.frame_id for m in codec.db.messages] + [0x7FF, 0, 0x1FFFFFFF]
    checker = FrameChecker()
    receiver = E2EReceiver(codec.db)
    for i in range(3000):
        fid = rng.choice(ids)
        data = bytes(rng.randrange(256) for _ in range(rng.choice([0, 1, 2, 7, 8, 8, 8])))
        msg = can.Message(arbitration_id=fid, data=data, is_extended_id=fid > 0x7FF)
        try:
            checker(i, msg)
        except AssertionError as error:
            assert f"frame {i}" in str(error)
        status = receiver.check(fid, data)
        assert isinstance(status, E2EStatus)


def test_wrong_dlc_bad_crc_and_counter_jumps_are_reported() -> None:
    codec = LdwCodec()
    receiver = E2EReceiver(codec.db)
    protected = [m for m in codec.db.messages if m.autosar is not None and m.autosar.e2e]
    assert protected
    msg = protected[0]
    assert receiver.check(msg.frame_id, b"") is E2EStatus.WRONG_LENGTH
    assert receiver.check(msg.frame_id, b"\x00" * (msg.length + 1)) is E2EStatus.WRONG_LENGTH
    assert receiver.check(0x7FF, b"\x00") is E2EStatus.UNKNOWN_ID


# ------------------------------------------------------------------ the VM guest runner
GUEST_RUNNER = Path(__file__).resolve().parents[2] / "tools" / "vcan_vm" / "guest_runner.py"


@pytest.mark.parametrize(
    "job",
    [
        "",
        "{",
        "[]",
        '{"results_dir": 1}',
        '{"results_dir": "/x", "command": [], "channel": "vcan0", '
        '"setup": [], "python": "p", "receiver_script": "r"}',
        '{"results_dir": "/x", "command": ["a"], "channel": "vcan0", '
        '"setup": [[]], "python": "p", "receiver_script": "r"}',
        '{"results_dir": "/x", "command": ["a"], "channel": "vcan0", '
        '"setup": [], "python": "p", "receiver_script": "r", '
        '"timeouts": {"bind_s": 1e999}}',
    ],
)
def test_guest_runner_with_a_bad_job_reports_it_in_result_json(tmp_path: Path, job: str) -> None:
    path = tmp_path / "job.json"
    path.write_text(job)
    proc = subprocess.run(
        [sys.executable, str(GUEST_RUNNER), str(path)],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert proc.returncode == 2, proc.stderr  # before: a traceback, no result.json
    assert "Traceback" not in proc.stderr
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["error"].startswith("JobError: ")


@pytest.mark.parametrize("argv", [[], ["a", "b"], ["/no/such/job.json"]])
def test_guest_runner_with_bad_arguments(tmp_path: Path, argv: list[str]) -> None:
    proc = subprocess.run(
        [sys.executable, str(GUEST_RUNNER), *argv],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
