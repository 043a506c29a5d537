"""python-can receiver for the vcan VM: log every frame on a channel in candump -L format.

Runs in the guest next to `candump -L`, so the frames on vcan0 are seen through python-can's
socketcan backend as well as through can-utils. It writes with python-can's own candump-format
writer (can.CanutilsLogWriter, the one can.Logger picks for a .log name) and flushes after
every frame, so the guest runner can count the lines while it waits for the receivers to catch
up. SIGTERM or SIGINT stops it after it has read every frame already queued on its socket.

Usage: can_receiver.py --interface socketcan --channel vcan0 --log OUT.log
"""

from __future__ import annotations

import argparse
import signal
import socket
import sys
from types import FrameType

import can

#: Receive buffer forced on the socket (SO_RCVBUFFORCE, root only): room for tens of thousands
#: of frames, so a receiver slowed by TCG emulation queues frames instead of dropping them.
RCVBUF_BYTES = 8 * 1024 * 1024
#: SO_RCVBUFFORCE from Linux include/uapi/asm-generic/socket.h (Python's socket lacks it).
SO_RCVBUFFORCE = 33
#: How long one recv() blocks before the stop flag is checked again (s); a latency, not a limit.
RECV_POLL_S = 0.2


class StopFlag:
    """Set by SIGTERM or SIGINT (it is the signal handler): finish after draining the socket."""

    requested = False

    def __call__(self, signum: int, frame: FrameType | None) -> None:
        self.requested = True


def receive(bus: can.BusABC, log_path: str, stop: StopFlag) -> int:
    """Log frames until stop is requested, then drain what is queued; return frames logged."""
    count = 0
    writer = can.CanutilsLogWriter(log_path)  # what can.Logger picks for .log, typed as such
    try:
        while True:
            msg = bus.recv(timeout=0.0 if stop.requested else RECV_POLL_S)
            if msg is None:
                if stop.requested:
                    return count
                continue
            writer.on_message_received(msg)
            writer.file.flush()
            count += 1
    finally:
        writer.stop()


def _enlarge_receive_buffer(bus: can.BusABC) -> None:
    """Force a large socket receive buffer when the bus has a socket and we may (root)."""
    sock = getattr(bus, "socket", None)
    if not isinstance(sock, socket.socket):
        return
    try:
        sock.setsockopt(socket.SOL_SOCKET, SO_RCVBUFFORCE, RCVBUF_BYTES)
    except PermissionError:
        print("can_receiver: not root, keeping the default receive buffer", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--interface", default="socketcan", help="python-can interface")
    parser.add_argument("--channel", default="vcan0", help="python-can channel")
    parser.add_argument("--log", required=True, help="output file (.log: candump -L format)")
    args = parser.parse_args(argv)
    stop = StopFlag()
    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    # fd=True: also receive CAN FD frames, so the receiver sees whatever the command sends.
    with can.Bus(interface=args.interface, channel=args.channel, fd=True) as bus:
        _enlarge_receive_buffer(bus)
        count = receive(bus, args.log, stop)
    print(f"can_receiver: logged {count} frames on {args.channel} to {args.log}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
