"""ldw-demo's bus failing at the end or in odd ways: the finished run's outputs are written.

Fake buses stand in for drivers: one whose shutdown() raises CanError, one whose send()
raises something other than CanError/OSError, python-can's socketcand interface opened
without its host (TypeError), and a log that cannot be opened (the bus must still be shut
down).
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import can
import pytest

from ldw_demo import can_output
from ldw_demo.can_output import CanOutput
from ldw_demo.drive import segments_for
from ldw_demo.runner import CAMERA_NAME, SUMMARY_NAME, RunOptions, run


class FakeBus(can.BusABC):
    """A bus that sends nowhere; ``send_error`` / ``shutdown_error`` are raised when set."""

    instances: list[FakeBus] = []

    def __init__(
        self,
        channel: str = "fake",
        send_error: BaseException | None = None,
        shutdown_error: BaseException | None = None,
    ) -> None:
        self.send_error, self.shutdown_error = send_error, shutdown_error
        self.shut_down = False
        self.sent = 0
        FakeBus.instances.append(self)
        super().__init__(channel=channel)

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        if self.send_error is not None:
            raise self.send_error
        self.sent += 1

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
        return None, False

    def shutdown(self) -> None:
        self.shut_down = True
        super().shutdown()
        if self.shutdown_error is not None:
            raise self.shutdown_error


@pytest.fixture
def fake_interface(monkeypatch: pytest.MonkeyPatch):  # type: ignore[no-untyped-def]
    """``can.Bus(interface="fake", ...)`` opens a FakeBus with the kwargs set by the test."""
    real = can.Bus
    settings: dict[str, Any] = {}
    FakeBus.instances = []

    def bus(*args: Any, interface: str | None = None, **kw: Any) -> can.BusABC:
        if interface == "fake":
            return FakeBus(kw.get("channel", "fake"), **settings)
        return real(*args, interface=interface, **kw)

    monkeypatch.setattr(can_output.can, "Bus", bus)
    return settings


def _run(out: Path, interface: str = "fake") -> dict[str, Any]:
    options = RunOptions(
        out_dir=out,
        interface=interface,
        channel="ldw-hostile",
        video=False,
        plot=False,
        progress=False,
    )
    run(segments_for("smoke"), options)
    assert (out / CAMERA_NAME).is_file()
    return json.loads((out / SUMMARY_NAME).read_text())


def test_shutdown_raising_can_error_loses_nothing(
    fake_interface,
    tmp_path: Path,  # type: ignore[no-untyped-def]
    capsys: pytest.CaptureFixture[str],
) -> None:
    fake_interface["shutdown_error"] = can.CanOperationError("bus-off while closing (test)")
    summary = _run(tmp_path)  # before: CanError traceback, no summary.json, no camera.json
    can_info = summary["can"]
    assert can_info["frames_failed"] == 0 and can_info["frames_sent"] > 0
    assert "CanOperationError: bus-off while closing" in can_info["shutdown_error"]
    err = capsys.readouterr().err.splitlines()
    assert sum("shutting down CAN interface" in line for line in err) == 1
    assert FakeBus.instances[0].shut_down


def test_send_raising_another_exception_is_a_counted_failure(
    fake_interface,  # type: ignore[no-untyped-def]
    tmp_path: Path,
) -> None:
    fake_interface["send_error"] = RuntimeError("driver bug (test)")
    summary = _run(tmp_path)  # before: RuntimeError traceback, the run lost
    can_info = summary["can"]
    assert can_info["frames_sent"] == 0
    assert can_info["frames_failed"] == summary["totals"]["frames_failed"] > 0
    assert can_info["first_failure"] == "RuntimeError: driver bug (test)"
    assert can_info["shutdown_error"] is None


def test_socketcand_without_a_host_falls_back_with_one_line(tmp_path: Path) -> None:
    warn = io.StringIO()
    # before: an uncaught TypeError (socketcand's bus wants host and port)
    with CanOutput("socketcand", "vcan0", tmp_path / "x.log", warn=warn) as out:
        assert out.fell_back and out.interface_used == "virtual"
        assert out.send(can.Message(arbitration_id=0x2A0, data=bytes(8), is_extended_id=False))
    lines = warn.getvalue().splitlines()
    assert len(lines) == 1 and "'socketcand'" in lines[0] and "falling back" in lines[0]


def test_socketcand_run_completes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    summary = _run(tmp_path, interface="socketcand")
    assert summary["can"]["fell_back_to_virtual"] is True
    assert "TypeError" in summary["can"]["fallback_reason"]


def test_a_log_that_cannot_be_opened_still_shuts_the_bus_down(
    fake_interface,  # type: ignore[no-untyped-def]
    tmp_path: Path,
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(OSError), CanOutput("fake", "x", blocker / "ldw_can.log"):
        pass
    assert len(FakeBus.instances) == 1 and FakeBus.instances[0].shut_down  # before: left open


def test_a_given_bus_is_never_shut_down(tmp_path: Path) -> None:
    bus = FakeBus(shutdown_error=can.CanError("must not be called"))
    with CanOutput("fake", "x", tmp_path / "x.log", bus=bus) as out:
        assert out.send(can.Message(arbitration_id=1, data=b"\x00"))
    assert not bus.shut_down and out.shutdown_error is None
