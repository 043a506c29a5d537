"""Sending the LDW frames with python-can, with a fallback, failure counting and a candump log.

:class:`CanOutput` is a context manager around ``can.Bus(interface=..., channel=...)``: the
interface and channel go to python-can unchanged, so socketcan, pcan, kvaser, ... all work.
When the bus cannot be opened (no vcan0, or, as on kernels without CAN, no CAN sockets at all),
one line on stderr says so and how to create vcan0, and python-can's virtual bus takes its place
so the run still completes. A send that fails mid-run (interface down, transmit buffer full) is
counted, the run goes on, and the next cycle simply sends again. Every frame that was sent is
also written, in candump's log format, with python-can's ``can.Logger`` (a ``.log`` file).

A frame is stamped by the output's clock when it is sent. A run paced in real time uses the
wall clock; one that is not (it computes cycles as fast as it can) uses a
:class:`SimulatedClock`, which stamps cycle ``k`` at ``t0 + k x cycle``, so the log carries the
DBC's ``GenMsgCycleTime`` and a replay (``can.MessageSync``) reproduces it.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import TextIO

import can

DEFAULT_INTERFACE = "socketcan"
DEFAULT_CHANNEL = "vcan0"
FALLBACK_INTERFACE = "virtual"
VCAN_HOWTO = "sudo ip link add dev vcan0 type vcan && sudo ip link set up vcan0"
# Longest a send may block (s): a fifth of the 50 ms cycle; a full transmit queue then shows up
# as a failed send instead of stalling the warning cycle.
SEND_TIMEOUT_S = 0.01
# Errors python-can raises when a bus cannot be opened: OSError from the kernel (no device, no
# AF_CAN), CanError (unknown interface, initialisation failed), ValueError (bad settings),
# ImportError (a backend's driver library is missing).
OPEN_ERRORS: tuple[type[BaseException], ...] = (OSError, can.CanError, ValueError, ImportError)
# Errors of a send: python-can wraps them in CanError (CanOperationError); OSError for the rest.
SEND_ERRORS: tuple[type[BaseException], ...] = (can.CanError, OSError)
# A backend can raise anything else too (python-can's socketcand interface opened without its
# host: TypeError); opening and shutting down the bus, and a send, catch every Exception so a
# finished run's outputs never depend on what a driver raises. KeyboardInterrupt still stops.


class SimulatedClock:
    """The time of the simulated cycle: ``t0 + cycle x cycle_s`` (s, on the Unix epoch).

    ``t0``: the first cycle's time (default: the wall clock when made). Call :meth:`advance`
    once per cycle; every frame of one cycle carries the same stamp.
    """

    def __init__(self, cycle_s: float, t0: float | None = None) -> None:
        if not cycle_s > 0.0:
            raise ValueError(f"cycle time must be positive, got {cycle_s} s")
        self.cycle_s = cycle_s
        self.t0 = time.time() if t0 is None else t0
        self.cycle = 0

    def __call__(self) -> float:
        return self.t0 + self.cycle * self.cycle_s

    def advance(self) -> None:
        """On to the next cycle."""
        self.cycle += 1


@dataclass
class SendCounts:
    """Frames sent and failed so far; the first and the last failure's message."""

    sent: int = 0
    failed: int = 0
    first_error: str | None = None
    last_error: str | None = None


def fallback_message(interface: str, channel: str, error: BaseException) -> str:
    """The one line printed when the bus cannot be opened."""
    hint = (
        f"create vcan0 with `{VCAN_HOWTO}`"
        if interface == "socketcan"
        else "check --interface and --channel"
    )
    return (
        f"ldw-demo: cannot open CAN interface {interface!r} channel {channel!r} ({error}); "
        f"{hint}; falling back to python-can's virtual bus"
    )


class CanOutput:
    """The bus, the candump log and the counts of one run (see the module docstring).

    ``bus``: an already open bus to use instead of opening one (tests, embedding); it is not
    shut down on exit. ``fallback``: open python-can's virtual bus when the real one fails
    (otherwise the error propagates). ``warn``: where the fallback line goes. ``clock``: what
    stamps each frame (s): the wall clock, or a :class:`SimulatedClock`.
    """

    def __init__(
        self,
        interface: str = DEFAULT_INTERFACE,
        channel: str = DEFAULT_CHANNEL,
        log_path: str | Path | None = None,
        *,
        bus: can.BusABC | None = None,
        fallback: bool = True,
        warn: TextIO | None = None,
        clock: Callable[[], float] = time.time,
    ) -> None:
        self.interface = interface
        self.channel = channel
        self.log_path = Path(log_path) if log_path is not None else None
        self.counts = SendCounts()
        self.interface_used = interface
        self.channel_used = channel
        self.fallback_reason: str | None = None
        self._given_bus = bus
        self._fallback = fallback
        self._warn = warn
        self._clock = clock
        self._bus: can.BusABC | None = None
        self._logger: can.io.generic.MessageWriter | None = None
        #: "Type: message" of an exception the bus's shutdown() raised, else None.
        self.shutdown_error: str | None = None

    @property
    def fell_back(self) -> bool:
        return self.fallback_reason is not None

    # ------------------------------------------------------------------ context
    def __enter__(self) -> CanOutput:
        if self._given_bus is not None:
            self._bus = self._given_bus
            self.interface_used = type(self._given_bus).__name__
        else:
            self._bus = self._open()
        if self.log_path is not None:
            try:
                self.log_path.parent.mkdir(parents=True, exist_ok=True)
                self._logger = can.Logger(str(self.log_path))
            except BaseException:
                self._shutdown()  # the `with` body never runs, so __exit__ would not
                raise
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        try:
            if self._logger is not None:
                self._logger.stop()
                self._logger = None
        finally:
            self._shutdown()

    def _shutdown(self) -> None:
        """Shut down the bus this object opened; a failure is one line and shutdown_error."""
        bus, self._bus = self._bus, None
        if bus is None or self._given_bus is not None:
            return
        try:
            bus.shutdown()
        except Exception as error:  # noqa: BLE001 - any driver error; the run is complete
            self.shutdown_error = f"{type(error).__name__}: {error}"
            print(
                f"ldw-demo: shutting down CAN interface {self.interface_used!r} channel "
                f"{self.channel_used!r} failed ({self.shutdown_error}); the run's frames were "
                f"sent and logged",
                file=self._warn if self._warn is not None else sys.stderr,
                flush=True,
            )

    def _open(self) -> can.BusABC:
        try:
            return can.Bus(interface=self.interface, channel=self.channel)
        except Exception as error:  # noqa: BLE001 - OPEN_ERRORS and whatever a backend raises
            if not self._fallback:
                raise
            line = fallback_message(self.interface, self.channel, error)
            print(line, file=self._warn if self._warn is not None else sys.stderr, flush=True)
            self.fallback_reason = f"{type(error).__name__}: {error}"
            self.interface_used = FALLBACK_INTERFACE
            return can.Bus(interface=FALLBACK_INTERFACE, channel=self.channel)

    # ------------------------------------------------------------------ sending
    def send(self, msg: can.Message, *, log: bool = True) -> bool:
        """Send one frame; True when it went out (and was logged), False when the send failed.

        ``log=False``: not logged yet; :meth:`log` it once the cycle's frames are all out, so
        that writing the log never delays a frame.
        """
        if self._bus is None:
            raise RuntimeError("CanOutput.send() outside its `with` block")
        msg.timestamp = self._clock()
        msg.channel = self.channel_used
        msg.is_rx = False
        try:
            self._bus.send(msg, timeout=SEND_TIMEOUT_S)
        except Exception as error:  # noqa: BLE001 - SEND_ERRORS and whatever a backend raises
            self.counts.failed += 1
            text = f"{type(error).__name__}: {error}"
            if self.counts.first_error is None:
                self.counts.first_error = text
            self.counts.last_error = text
            return False
        self.counts.sent += 1
        if log:
            self.log(msg)
        return True

    def log(self, msg: can.Message) -> None:
        """Write a sent frame to the candump log (if there is one)."""
        if self._logger is not None:
            self._logger(msg)
