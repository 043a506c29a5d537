"""python-can's socketcan path on a real kernel's vcan0, in a QEMU VM (issue 6).

Boots Debian's stock kernel on this machine's root (tools/vcan_vm), runs a sender against
vcan0 while candump and a python-can receiver listen, and checks on the host that every frame
the sender logged was seen by both, in order, with the same id and data, that each sent frame
passes the scenario's own check, and that the sender reported no send failure.

Seam for the LDW demo (issue 5): add a BusScenario whose command is
`ldw-demo --interface socketcan --channel vcan0 ...`, whose sender_log is its ldw_can.log,
whose send_failures reads its summary.json, and whose validate_frame decodes the frame with the
DBC and runs the E2E check.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import can
import pytest
from vcan_vm import can_sender
from vcan_vm.capture import FrameValidator, check_bus_capture, frame_key
from vcan_vm.job import CAPTURE_FILES, Timeouts
from vcan_vm.vm import SENDER_SCRIPT, VmError, VmRun, run_in_vm

CHANNEL = "vcan0"
#: Frames the stand-in sender sends: enough to show loss or reordering, quick under TCG.
SENDER_FRAMES = 50


@dataclass(frozen=True)
class BusScenario:
    """A command that sends on CHANNEL in the guest, and how to judge what it sent."""

    name: str
    command: Callable[[Path], list[str]]  # results folder -> argv run in the guest
    sender_log: Callable[[Path], Path]  # results folder -> its log of sent frames
    send_failures: Callable[[VmRun], int]  # sends the command itself reported as failed
    validate_frame: FrameValidator  # raises AssertionError for a bad frame


def _sender_command(results: Path) -> list[str]:
    return [
        sys.executable, str(SENDER_SCRIPT), "--interface", "socketcan", "--channel", CHANNEL,
        "--count", str(SENDER_FRAMES), "--log", str(results / "sender.log"),
    ]  # fmt: skip


def _sender_failures(run: VmRun) -> int:
    report = json.loads(run.stdout().strip().splitlines()[-1])
    assert report["sent"] + report["failed"] == SENDER_FRAMES, report
    return int(report["failed"])


def _validate_sender_frame(index: int, msg: can.Message) -> None:
    """Oracle: the sender's frames are a pure function of their index (can_sender.frame)."""
    assert frame_key(msg) == frame_key(can_sender.frame(index)), f"sent frame {index}: {msg}"


SCENARIOS = [
    BusScenario(
        name="can_sender",
        command=_sender_command,
        sender_log=lambda results: results / "sender.log",
        send_failures=_sender_failures,
        validate_frame=_validate_sender_frame,
    ),
]


@pytest.mark.slow
@pytest.mark.parametrize("scenario", SCENARIOS, ids=lambda s: s.name)
def test_frames_cross_a_real_vcan0(
    vm_available: None, run_dir: Path, scenario: BusScenario
) -> None:
    run = run_in_vm(scenario.command(run_dir), run_dir, channel=CHANNEL)
    problem = run.problem()
    assert problem is None, problem
    result = run.result
    # It really was Debian's kernel with the CAN modules, not the host's CAN-less one.
    assert result.kernel_release == run.kernel.release
    assert {"can", "can_raw", "vcan"} <= set(result.modules), result.modules
    assert result.command_exit_code == 0, f"{scenario.name} failed: {run.stderr()}"
    assert scenario.send_failures(run) == 0
    sent = check_bus_capture(
        scenario.sender_log(run_dir),
        {name: run.capture(name) for name in CAPTURE_FILES},
        scenario.validate_frame,
    )
    assert len(sent) > 0, "the command logged no frame"
    # Independent count: the kernel's own tx counter of the interface.
    assert len(sent) == result.tx_packets


@pytest.mark.slow
def test_command_status_and_output_come_back(vm_available: None, run_dir: Path) -> None:
    run = run_in_vm(["/bin/sh", "-c", "echo to-stdout; echo to-stderr >&2; exit 3"], run_dir)
    assert run.result.error is None, run.problem()
    assert run.result.command_exit_code == 3
    assert run.stdout() == "to-stdout\n"
    assert run.stderr() == "to-stderr\n"
    assert run.result.tx_packets == 0
    assert run.result.captured == {name: 0 for name in CAPTURE_FILES}


@pytest.mark.slow
def test_a_command_that_hangs_is_stopped_and_reported(vm_available: None, run_dir: Path) -> None:
    run = run_in_vm(["/bin/sleep", "600"], run_dir, timeouts=Timeouts(command_s=2.0))
    assert run.result.command_timed_out
    assert run.result.command_exit_code is None
    problem = run.problem()
    assert problem is not None and "timed out" in problem and str(run.console_log) in problem


@pytest.mark.slow
def test_a_guest_that_does_not_power_off_fails_with_its_console_log(
    vm_available: None, run_dir: Path
) -> None:
    with pytest.raises(VmError, match=r"did not power off within 5 s .*console log: .*console"):
        run_in_vm(["/bin/sleep", "600"], run_dir, host_timeout_s=5.0)
