"""Compare the frames a sender logged with what each receiver captured (candump -L logs).

Read with python-can's can.LogReader. Two frames are the same frame on the bus when their
identifier (and its format), frame kind (data, remote, error, FD) and payload are equal;
timestamps, channel names and the R/T direction mark are not compared (each side stamps and
marks frames itself). A capture matches when it holds exactly the sent frames, in order.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import can

#: A check of one sent frame beyond bus identity (e.g. DBC decode and E2E check); it gets the
#: frame's index in the sender's log and the frame, and raises AssertionError to reject it.
FrameValidator = Callable[[int, can.Message], None]

FrameKey = tuple[bool, int, bool, bool, bool, int, bytes]


class CaptureMismatch(AssertionError):
    """A capture differs from the sender's log; the message names the first difference."""


def frame_key(msg: can.Message) -> FrameKey:
    """What identifies a frame on the bus (see the module docstring)."""
    return (
        msg.is_extended_id,
        msg.arbitration_id,
        msg.is_remote_frame,
        msg.is_error_frame,
        msg.is_fd,
        msg.dlc,
        bytes(msg.data),
    )


def describe(msg: can.Message) -> str:
    ident = f"{msg.arbitration_id:08X}" if msg.is_extended_id else f"{msg.arbitration_id:03X}"
    body = "R" if msg.is_remote_frame else bytes(msg.data).hex().upper()
    return f"{ident}#{body}"


def read_log(path: Path) -> list[can.Message]:
    """The frames of a log file python-can can read (.log: candump -L format)."""
    if not path.exists():
        raise CaptureMismatch(f"log file missing: {path}")
    return list(can.LogReader(path))


def compare(sent: list[can.Message], captured: list[can.Message], name: str) -> None:
    """Raise CaptureMismatch unless captured is exactly sent, frame by frame, in order."""
    for index, (want, got) in enumerate(zip(sent, captured, strict=False)):
        if frame_key(want) != frame_key(got):
            raise CaptureMismatch(
                f"{name}: frame {index} differs: sent {describe(want)}, captured {describe(got)}"
            )
    if len(captured) < len(sent):
        missing = ", ".join(describe(m) for m in sent[len(captured) :][:5])
        raise CaptureMismatch(
            f"{name}: captured {len(captured)} of {len(sent)} sent frames; first missing: {missing}"
        )
    if len(captured) > len(sent):
        extra = ", ".join(describe(m) for m in captured[len(sent) :][:5])
        raise CaptureMismatch(
            f"{name}: captured {len(captured) - len(sent)} frames never sent: {extra}"
        )


def check_bus_capture(
    sender_log: Path,
    captures: dict[str, Path],
    validate_frame: FrameValidator | None = None,
) -> list[can.Message]:
    """Check every capture against the sender's log, and each sent frame with validate_frame.

    Returns the sent frames. Raises CaptureMismatch (an AssertionError) on any difference.
    """
    sent = read_log(sender_log)
    if validate_frame is not None:
        for index, msg in enumerate(sent):
            validate_frame(index, msg)
    for name, path in captures.items():
        compare(sent, read_log(path), name)
    return sent
