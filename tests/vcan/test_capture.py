"""The capture check of the vcan VM, and the sender and receiver, on python-can's virtual bus.

No VM needed: the sender and the receiver's loop run here over a virtual bus, and the check
must accept an exact copy and reject a lost, reordered, altered or extra frame.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from pathlib import Path

import can
import pytest
from vcan_vm import can_receiver, can_sender
from vcan_vm.capture import CaptureMismatch, check_bus_capture, compare, frame_key, read_log

FRAMES = 20


def write_log(path: Path, frames: list[can.Message]) -> Path:
    with can.Logger(path) as writer:
        for msg in frames:
            writer.on_message_received(msg)
    return path


def sender_frames(count: int = FRAMES) -> list[can.Message]:
    return [can_sender.frame(i) for i in range(count)]


def test_sender_sequence_covers_both_id_formats_and_every_classic_length() -> None:
    frames = sender_frames(2 * (can_sender.CAN_MAX_DLEN + 1))
    assert {len(m.data) for m in frames} == set(range(can_sender.CAN_MAX_DLEN + 1))
    assert {m.is_extended_id for m in frames} == {False, True}
    for msg in frames:
        limit = can_sender.CAN_EFF_MASK if msg.is_extended_id else can_sender.CAN_SFF_MASK
        assert 0 <= msg.arbitration_id <= limit
    # Hand-computed: frame 1 is 0x100 + 0x1D = 0x11D with one byte 7*1 = 0x07; frame 4 is the
    # first extended one, 0x18DAF100 + 4*0x101 = 0x18DAF504, data (28 + 31k) for k < 4.
    assert (frames[1].arbitration_id, bytes(frames[1].data)) == (0x11D, b"\x07")
    assert frames[4].is_extended_id and frames[4].arbitration_id == 0x18DAF504
    assert bytes(frames[4].data) == bytes([0x1C, 0x3B, 0x5A, 0x79])


def test_log_round_trip_keeps_every_frame(tmp_path: Path) -> None:
    frames = sender_frames()
    back = read_log(write_log(tmp_path / "x.log", frames))
    assert [frame_key(m) for m in back] == [frame_key(m) for m in frames]


def test_exact_copy_passes_and_validator_sees_every_frame(tmp_path: Path) -> None:
    frames = sender_frames()
    sent_log = write_log(tmp_path / "sent.log", frames)
    copy_log = write_log(tmp_path / "copy.log", frames)
    seen: list[int] = []
    sent = check_bus_capture(sent_log, {"copy": copy_log}, lambda i, m: seen.append(i))
    assert len(sent) == FRAMES and seen == list(range(FRAMES))


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        (lambda f: f[1:], r"frame 0 differs: sent 100#, captured 11D#07"),
        (lambda f: f[:-3], r"captured 17 of 20 sent frames; first missing: 2ED#7796B5D4F3123150"),
        (lambda f: [f[1], f[0], *f[2:]], r"frame 0 differs"),
        (lambda f: [*f, f[0]], r"captured 1 frames never sent: 100#"),
    ],
    ids=["first-lost", "tail-lost", "reordered", "extra"],
)
def test_damaged_capture_is_rejected_with_the_difference(
    damage: Callable[[list[can.Message]], list[can.Message]], message: str
) -> None:
    frames = sender_frames()
    with pytest.raises(CaptureMismatch, match=message):
        compare(frames, damage(frames), "candump")


def test_altered_payload_is_rejected() -> None:
    frames = sender_frames()
    bad = list(frames)
    bad[5] = can.Message(arbitration_id=frames[5].arbitration_id, data=b"\x00\x00\x00\x00\x00")
    with pytest.raises(CaptureMismatch, match=r"frame 5 differs"):
        compare(frames, bad, "python-can")


def test_missing_capture_file_is_named(tmp_path: Path) -> None:
    sent_log = write_log(tmp_path / "sent.log", sender_frames())
    with pytest.raises(CaptureMismatch, match=r"log file missing: .*nothing\.log"):
        check_bus_capture(sent_log, {"candump": tmp_path / "nothing.log"})


def test_sender_and_receiver_agree_over_the_virtual_bus(tmp_path: Path) -> None:
    channel = f"vcan-vm-test-{id(tmp_path)}"
    stop = can_receiver.StopFlag()
    received: list[int] = []
    with (
        can.Bus(interface="virtual", channel=channel) as rx_bus,
        can.Bus(interface="virtual", channel=channel) as tx_bus,
    ):
        thread = threading.Thread(
            target=lambda: received.append(
                can_receiver.receive(rx_bus, str(tmp_path / "rx.log"), stop)
            )
        )
        thread.start()
        sent, failed = can_sender.send_all(tx_bus, channel, FRAMES, str(tmp_path / "tx.log"))
        stop.requested = True
        thread.join(timeout=30)
    assert not thread.is_alive()
    assert (sent, failed, received) == (FRAMES, 0, [FRAMES])
    check_bus_capture(tmp_path / "tx.log", {"python-can": tmp_path / "rx.log"})


class _FailingBus(can.BusABC):
    """A bus whose every third send raises, like a full buffer or a bus that went down."""

    def __init__(self) -> None:
        super().__init__(channel="failing")
        self.calls = 0

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        self.calls += 1
        if self.calls % 3 == 0:
            raise can.CanOperationError("no buffer space")

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
        return None, False


def test_sender_counts_failed_sends_and_logs_only_the_sent(tmp_path: Path) -> None:
    sent, failed = can_sender.send_all(_FailingBus(), "failing", 9, str(tmp_path / "tx.log"))
    assert (sent, failed) == (6, 3)
    logged = read_log(tmp_path / "tx.log")
    expected = [can_sender.frame(i) for i in range(9) if (i + 1) % 3 != 0]
    assert [frame_key(m) for m in logged] == [frame_key(m) for m in expected]
