"""A small python-can sender: the stand-in command for the vcan VM until ldw-demo exists.

Sends a deterministic sequence of frames through can.Bus (by default socketcan on vcan0),
covering standard and extended ids and every classic payload length 0-8, logs each frame that
was sent with can.Logger (candump -L format), and prints a one-line JSON report
{"sent": N, "failed": M, "log": PATH} on stdout. A send that raises can.CanError is counted as a
failure and the run goes on, like the LDW demo must do.

Usage: can_sender.py --interface socketcan --channel vcan0 --count 50 --log OUT.log
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import can

#: Largest payload of a classic CAN data frame (ISO 11898-1: DLC 0..8).
CAN_MAX_DLEN = 8
#: Largest 11-bit and 29-bit identifiers (ISO 11898-1 base and extended formats).
CAN_SFF_MASK = 0x7FF
CAN_EFF_MASK = 0x1FFFFFFF
#: Default number of frames: enough to see loss or reordering, quick under TCG.
DEFAULT_COUNT = 50
#: Every EXTENDED_EVERY-th frame uses a 29-bit id, so both formats cross the bus.
EXTENDED_EVERY = 5
#: Ids start in the middle of each range and step by an odd amount, so they differ frame to frame.
SFF_BASE, SFF_STEP = 0x100, 0x1D
EFF_BASE, EFF_STEP = 0x18DA_F100, 0x101


def frame(index: int) -> can.Message:
    """The index-th frame of the sequence (a pure function of index)."""
    extended = index % EXTENDED_EVERY == EXTENDED_EVERY - 1
    if extended:
        arbitration_id = (EFF_BASE + index * EFF_STEP) & CAN_EFF_MASK
    else:
        arbitration_id = (SFF_BASE + index * SFF_STEP) & CAN_SFF_MASK
    length = index % (CAN_MAX_DLEN + 1)
    data = bytes((index * 7 + k * 31) & 0xFF for k in range(length))
    return can.Message(arbitration_id=arbitration_id, is_extended_id=extended, data=data)


def send_all(bus: can.BusABC, channel: str, count: int, log_path: str) -> tuple[int, int]:
    """Send count frames, logging the ones sent; return (sent, failed)."""
    sent = failed = 0
    with can.Logger(log_path) as writer:
        for index in range(count):
            msg = frame(index)
            try:
                bus.send(msg)
            except can.CanError as exc:
                failed += 1
                print(f"can_sender: frame {index} not sent: {exc}", file=sys.stderr)
                continue
            msg.timestamp = time.time()
            msg.is_rx = False  # logged as sent ("T"), the way candump -x marks own frames
            msg.channel = channel
            writer.on_message_received(msg)
            sent += 1
    return sent, failed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--interface", default="socketcan", help="python-can interface")
    parser.add_argument("--channel", default="vcan0", help="python-can channel")
    parser.add_argument("--count", type=int, default=DEFAULT_COUNT, help="frames to send")
    parser.add_argument("--log", required=True, help="log of sent frames (.log: candump -L)")
    args = parser.parse_args(argv)
    if args.count < 0:
        parser.error(f"--count must be 0 or more, got {args.count}")
    with can.Bus(interface=args.interface, channel=args.channel) as bus:
        sent, failed = send_all(bus, args.channel, args.count, args.log)
    print(json.dumps({"sent": sent, "failed": failed, "log": args.log}))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
