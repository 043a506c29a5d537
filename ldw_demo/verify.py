"""Checking frames the LDW sent, as a receiver would: DBC decode and the E2E Profile 2 check.

:class:`FrameChecker` takes frames in the order they were sent (e.g. read back from
ldw_can.log with ``can.LogReader``, or captured from the bus) and raises AssertionError, naming
the frame, for one that is not an LDW message, does not decode with ldw.dbc or fails the E2E
check (wrong CRC, repeated or skipped counter). It is the frame validator of the vcan VM test
(tools/vcan_vm): ``check_bus_capture(log, captures, FrameChecker())``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import can

from ldw_demo.codec import LdwCodec
from ldw_demo.e2e import E2EReceiver, E2EStatus


@dataclass
class FrameChecker:
    """Stateful check of a frame sequence (one E2E counter per message)."""

    codec: LdwCodec = field(default_factory=LdwCodec)
    receiver: E2EReceiver = field(init=False)
    decoded: list[dict[str, Any]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.receiver = E2EReceiver(self.codec.db)

    def __call__(self, index: int, msg: can.Message) -> None:
        try:
            signals = self.codec.decode(msg)
        except KeyError:
            raise AssertionError(
                f"frame {index}: id 0x{msg.arbitration_id:X} is not an LDW message"
            ) from None
        except Exception as error:  # cantools raises several types for undecodable data
            raise AssertionError(f"frame {index}: does not decode with ldw.dbc ({error})") from None
        status = self.receiver.check(msg.arbitration_id, bytes(msg.data))
        if not status.passed:
            raise AssertionError(
                f"frame {index} (id 0x{msg.arbitration_id:X}, data {bytes(msg.data).hex()}): "
                f"E2E check failed: {status.value}"
            )
        self.decoded.append(signals)


def check_log(path: str | Path) -> list[dict[str, Any]]:
    """Check every frame of a candump log the demo wrote; returns their decoded signals."""
    checker = FrameChecker()
    for i, msg in enumerate(can.LogReader(str(path))):
        checker(i, msg)
    return checker.decoded


__all__ = ["E2EStatus", "FrameChecker", "check_log"]
