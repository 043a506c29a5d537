"""python-can's socketcan path on a real kernel's vcan0, in a QEMU VM.

Boots Debian's stock kernel on this machine's root (tools/vcan_vm), runs a sender against
vcan0 while candump and a python-can receiver listen, and checks on the host that every frame
the sender logged was seen by both, in order, with the same id and data, that each sent frame
passes the scenario's own check, and that the sender reported no send failure.

Two senders: a stand-in python-can sender (tools/vcan_vm/can_sender.py) and the LDW demo
itself, `ldw-demo --interface socketcan --channel vcan0` on its short smoke drive,
whose frames must each decode with ldw.dbc and pass the AUTOSAR E2E Profile 2 check, and whose
summary.json must say that it used socketcan (not the virtual-bus fallback) and lost nothing.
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
    validator: Callable[[], FrameValidator]  # a fresh validator per run (it may keep state)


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


def _ldw_command(results: Path) -> list[str]:
    # the console script of this venv (the guest sees the host's root, so the same path)
    ldw_demo = Path(sys.executable).parent / "ldw-demo"
    return [
        str(ldw_demo), "--scenario", "smoke", "--interface", "socketcan", "--channel", CHANNEL,
        "--no-video", "--no-plot", "--no-progress", "--out", str(results / "ldw"),
    ]  # fmt: skip


def _ldw_failures(run: VmRun) -> int:
    summary = json.loads((run.results_dir / "ldw" / "summary.json").read_text())
    can_report = summary["can"]
    # it really sent on the kernel's vcan0, not on python-can's in-process fallback
    assert can_report["interface"] == "socketcan" and not can_report["fell_back_to_virtual"], (
        can_report
    )
    assert can_report["frames_sent"] > 0, can_report
    return int(can_report["frames_failed"])


def _ldw_validator() -> FrameValidator:
    from ldw_demo.verify import FrameChecker  # DBC decode + E2E check, stateful per run

    return FrameChecker()


SCENARIOS = [
    BusScenario(
        name="can_sender",
        command=_sender_command,
        sender_log=lambda results: results / "sender.log",
        send_failures=_sender_failures,
        validator=lambda: _validate_sender_frame,
    ),
    BusScenario(
        name="ldw_demo",
        command=_ldw_command,
        sender_log=lambda results: results / "ldw" / "ldw_can.log",
        send_failures=_ldw_failures,
        validator=_ldw_validator,
    ),
]


@pytest.mark.slow
#: The stand-in sender is a check of the harness (the LDW demo's run proves the product's
#: path), so like the runner's own tests below it runs in ``make test-vcan``, not ``make test``.
@pytest.mark.parametrize(
    "scenario",
    [
        pytest.param(s, marks=pytest.mark.vm_harness) if s.name == "can_sender" else s
        for s in SCENARIOS
    ],
    ids=lambda s: s.name,
)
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
        scenario.validator(),
    )
    assert len(sent) > 0, "the command logged no frame"
    # Independent count: the kernel's own tx counter of the interface.
    assert len(sent) == result.tx_packets


@pytest.mark.slow
@pytest.mark.vm_harness
def test_command_status_and_output_come_back(vm_available: None, run_dir: Path) -> None:
    run = run_in_vm(["/bin/sh", "-c", "echo to-stdout; echo to-stderr >&2; exit 3"], run_dir)
    assert run.result.error is None, run.problem()
    assert run.result.command_exit_code == 3
    assert run.stdout() == "to-stdout\n"
    assert run.stderr() == "to-stderr\n"
    assert run.result.tx_packets == 0
    assert run.result.captured == {name: 0 for name in CAPTURE_FILES}


@pytest.mark.slow
@pytest.mark.vm_harness
def test_a_command_that_hangs_is_stopped_and_reported(vm_available: None, run_dir: Path) -> None:
    run = run_in_vm(["/bin/sleep", "600"], run_dir, timeouts=Timeouts(command_s=2.0))
    assert run.result.command_timed_out
    assert run.result.command_exit_code is None
    problem = run.problem()
    assert problem is not None and "timed out" in problem and str(run.console_log) in problem


@pytest.mark.slow
@pytest.mark.vm_harness
def test_a_guest_that_does_not_power_off_fails_with_its_console_log(
    vm_available: None, run_dir: Path
) -> None:
    with pytest.raises(VmError, match=r"did not power off within 5 s .*console log: .*console"):
        run_in_vm(["/bin/sleep", "600"], run_dir, host_timeout_s=5.0)
