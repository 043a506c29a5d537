"""The CAN side: the fallback to the virtual bus, failed sends mid-run, what reaches the bus.

A bus that cannot be opened (a channel that does not exist; on this machine's kernel there is
no CAN at all) must give one clear line and the virtual bus; a bus whose sends raise for a
while must cost frames, counted, and nothing else: the tracking and the warnings of the run are
those of a run without failures, and sending resumes.
"""

from __future__ import annotations

import io
from collections.abc import Callable
from pathlib import Path

import can
import pytest

from ldw_demo.can_output import CanOutput
from ldw_demo.drive import segments_for
from ldw_demo.e2e import E2EReceiver, E2EStatus
from ldw_demo.runner import RunResult
from ldw_demo.verify import FrameChecker

from .conftest import run_drive

MISSING_CHANNEL = "ldwtest_nosuch0"
FRAMES_PER_CYCLE = 3
FAIL_CYCLES = (30, 60)  # send calls of these cycles raise


class FlakyBus(can.BusABC):
    """python-can's virtual bus, except that send calls number ``fail_from`` to ``fail_to - 1``
    raise CanOperationError (a bus going down and coming back)."""

    def __init__(self, channel: str, fail_from: int, fail_to: int) -> None:
        self._inner = can.Bus(interface="virtual", channel=channel)
        self.fail_from, self.fail_to = fail_from, fail_to
        self.calls = 0
        super().__init__(channel=channel)

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        k = self.calls
        self.calls += 1
        if self.fail_from <= k < self.fail_to:
            raise can.CanOperationError("transmit failed: network is down (test)")
        self._inner.send(msg, timeout)

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
        return None, False

    def shutdown(self) -> None:
        self._inner.shutdown()
        super().shutdown()


def _drain(bus: can.BusABC) -> list[can.Message]:
    out = []
    while (msg := bus.recv(timeout=0.0)) is not None:
        out.append(msg)
    return out


def test_a_missing_channel_gives_one_clear_line_and_the_virtual_bus(tmp_path: Path) -> None:
    warn = io.StringIO()
    with CanOutput("socketcan", MISSING_CHANNEL, tmp_path / "x.log", warn=warn) as out:
        assert out.fell_back and out.interface_used == "virtual"
        assert out.send(can.Message(arbitration_id=0x2A0, data=bytes(8), is_extended_id=False))
    lines = warn.getvalue().splitlines()
    assert len(lines) == 1
    assert MISSING_CHANNEL in lines[0] and "socketcan" in lines[0]
    assert "ip link add dev vcan0 type vcan && sudo ip link set up vcan0" in lines[0]
    assert "falling back to python-can's virtual bus" in lines[0]
    assert out.counts.sent == 1 and out.counts.failed == 0


def test_an_unknown_interface_falls_back_too(tmp_path: Path) -> None:
    warn = io.StringIO()
    with CanOutput("no_such_interface", "x", None, warn=warn) as out:
        assert out.fell_back
    assert "check --interface and --channel" in warn.getvalue()


def test_without_fallback_the_error_propagates() -> None:
    with (
        pytest.raises((OSError, can.CanError)),
        CanOutput("socketcan", MISSING_CHANNEL, fallback=False),
    ):
        pass


def test_send_outside_the_context_is_an_error() -> None:
    with pytest.raises(RuntimeError, match="outside its `with` block"):
        CanOutput().send(can.Message(arbitration_id=1, data=b""))


def test_a_frame_sent_unlogged_is_logged_when_asked(tmp_path: Path) -> None:
    """The run sends a cycle's frames first and logs them after its last one is out."""
    frames = [can.Message(arbitration_id=k, data=bytes([k])) for k in (1, 2, 3)]
    log = tmp_path / "x.log"
    with CanOutput("virtual", "ldw-unlogged", log) as out:
        assert all(out.send(m, log=False) for m in frames)
        out.log(frames[0])
        out.send(frames[1])
    logged = [(m.arbitration_id, bytes(m.data)) for m in can.LogReader(str(log))]
    assert logged == [(1, b"\x01"), (2, b"\x02")]
    assert out.counts.sent == 4


def test_failed_sends_are_counted_and_cost_no_tracking(
    tmp_path: Path, scenario_run: Callable[[str], RunResult]
) -> None:
    clean = scenario_run("smoke")
    channel = "ldw-flaky"
    receiver = can.Bus(interface="virtual", channel=channel)
    first, last = (c * FRAMES_PER_CYCLE for c in FAIL_CYCLES)
    bus = FlakyBus(channel, first, last)
    try:
        flaky = run_drive(segments_for("smoke"), tmp_path, bus=bus)
        received = _drain(receiver)
    finally:
        bus.shutdown()
        receiver.shutdown()
    n_failed = last - first
    total = FRAMES_PER_CYCLE * len(flaky.records)
    can_info = flaky.summary["can"]
    assert can_info["frames_failed"] == n_failed
    assert can_info["frames_sent"] == total - n_failed
    assert "network is down" in can_info["first_failure"]
    assert flaky.segments[0].frames_failed == n_failed
    # Tracking and warnings exactly as without failures.
    keys = ("offset", "dlc_left", "dlc_right", "rate_left", "state", "warning_left",
            "warning_right", "quality_left", "quality_right")  # fmt: skip
    for a, b in zip(clean.records, flaky.records, strict=True):
        assert all(getattr(a, k) == getattr(b, k) for k in keys), (a, b)
    assert [w.to_dict() for w in clean.warnings] == [w.to_dict() for w in flaky.warnings]
    failed_cycles = [r.index for r in flaky.records if r.frames_failed]
    assert failed_cycles == list(range(*FAIL_CYCLES))
    # Sending resumed: the log holds what was sent, and the bus got exactly that, in order.
    logged = list(can.LogReader(str(tmp_path / "ldw_can.log")))
    assert len(logged) == total - n_failed == len(received)
    for sent, got in zip(logged, received, strict=True):
        assert (sent.arbitration_id, bytes(sent.data)) == (got.arbitration_id, bytes(got.data))
    # A receiver sees the gap once per message (the counter ran on while the bus was down).
    e2e = E2EReceiver(FrameChecker().codec.db)
    statuses = [e2e.check(m.arbitration_id, bytes(m.data)) for m in received]
    assert statuses.count(E2EStatus.WRONG_SEQUENCE) == FRAMES_PER_CYCLE
    assert all(s.passed or s is E2EStatus.WRONG_SEQUENCE for s in statuses)
