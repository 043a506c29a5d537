"""CAN frames of the LDW from ldw.dbc: every bit packed by cantools, every CRC by its E2E helpers.

:class:`LdwCodec` loads the DBC shipped with the package, keeps one E2E Profile 2 counter per
message (+1 per frame built, as AUTOSAR's E2E_P02Protect does, whether or not the frame then
reaches the bus) and turns a cycle's values into ``can.Message`` objects: ``LDW_Status`` and
one ``LDW_LaneLeft`` / ``LDW_LaneRight`` per side. Signal names carry their message's name as
a prefix (``LDW_Status_DLCLeft``), so the DBC merges into a vehicle database without clashes.

Values outside a signal's range are saturated to it; a TLC beyond the signal's last step is
sent as the DBC's ``NoCrossing`` value. "Not available" has one path: a side whose quality is
``Unavailable`` (0) has all its estimates dropped, and every estimate that is None is sent as
its signal's reserved ``NotAvailable`` raw value (the DBC's value tables); so is the lane
position (offset, width) when both sides are unavailable. A TLC of None with the side available
means not departing: ``NoCrossing``.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from typing import Any

import can
import cantools
from cantools.database.can.message import Message
from cantools.database.can.signal import Signal

from ldw_demo import e2e
from ldw_demo.rules import SystemState

DBC_NAME = "ldw.dbc"
STATUS_MESSAGE = "LDW_Status"
LANE_MESSAGES = {"left": "LDW_LaneLeft", "right": "LDW_LaneRight"}
# The DBC's name of the TLC value meaning "no crossing predicted" (VAL_ of the TLC signals).
NO_CROSSING = "NoCrossing"
# The DBC's name of every physical signal's reserved raw value: no estimate.
NOT_AVAILABLE = "NotAvailable"
# The quality level of an unavailable side (VAL_ of the Quality signals).
QUALITY_UNAVAILABLE = 0


def signal_name(message: str, signal: str) -> str:
    """The DBC's name of ``signal`` in ``message``: ``LDW_Status`` + ``DLCLeft``."""
    return f"{message}_{signal}"


def load_database() -> cantools.database.can.Database:
    """ldw.dbc from the installed package, with the E2E properties attached."""
    text = resources.files("ldw_demo").joinpath(DBC_NAME).read_text(encoding="utf-8")
    db = cantools.database.load_string(text, database_format="dbc")
    assert isinstance(db, cantools.database.can.Database)
    e2e.configure(db)
    return db


@dataclass(frozen=True)
class StatusValues:
    """Everything LDW_Status carries (m, s; None where there is no estimate)."""

    state: SystemState
    warning_left: bool
    warning_right: bool
    quality_left: int
    quality_right: int
    dlc_left: float | None
    dlc_right: float | None
    tlc_left: float | None
    tlc_right: float | None
    lateral_offset: float | None
    lane_width: float | None


@dataclass(frozen=True)
class LaneValues:
    """One marking for LDW_LaneLeft / LDW_LaneRight (m, rad, 1/m); None: no marking."""

    c0: float | None
    c1: float | None
    c2: float | None
    quality: int
    seen: bool
    view_range: float | None


def _estimate(value: float | None, available: bool) -> float | None:
    """The value to send for an estimate: None (NotAvailable) when the side is unavailable."""
    return float(value) if value is not None and available else None


def _saturate(sig: Signal, value: float) -> float:
    lo = sig.minimum if sig.minimum is not None else value
    hi = sig.maximum if sig.maximum is not None else value
    return float(min(max(value, lo), hi))


class LdwCodec:
    """Builds and decodes the LDW frames (see the module docstring)."""

    def __init__(self, db: cantools.database.can.Database | None = None) -> None:
        self.db = db if db is not None else load_database()
        self.status = self.db.get_message_by_name(STATUS_MESSAGE)
        self.lanes = {side: self.db.get_message_by_name(n) for side, n in LANE_MESSAGES.items()}
        self._counters: dict[int, int] = {m.frame_id: 0 for m in self.db.messages}

    @property
    def cycle_time_s(self) -> float:
        """GenMsgCycleTime of LDW_Status (s)."""
        if self.status.cycle_time is None:
            raise e2e.E2EError(f"{self.status.name} has no GenMsgCycleTime in {DBC_NAME}")
        return self.status.cycle_time / 1000.0

    def reset_counters(self) -> None:
        for key in self._counters:
            self._counters[key] = 0

    # ------------------------------------------------------------------ encoding
    def _frame(self, msg: Message, values: dict[str, Any]) -> can.Message:
        counter = self._counters[msg.frame_id]
        self._counters[msg.frame_id] = (counter + 1) % e2e.COUNTER_MODULO
        signals: dict[str, Any] = {e2e.crc_signal(msg): 0, e2e.counter_signal(msg): counter}
        for short, value in values.items():
            name = signal_name(msg.name, short)
            sig = msg.get_signal_by_name(name)
            if value is None:
                value = NOT_AVAILABLE
                if sig.choices is None or NOT_AVAILABLE not in {
                    str(c) for c in sig.choices.values()
                }:
                    raise KeyError(f"{name} has no {NOT_AVAILABLE} value in {DBC_NAME}")
            signals[name] = _saturate(sig, value) if isinstance(value, float) else value
        payload = e2e.protect(msg, msg.encode(signals, strict=True))
        return can.Message(arbitration_id=msg.frame_id, data=payload, is_extended_id=False)

    def _tlc(self, msg: Message, short: str, tlc: float | None) -> float | str:
        sig = msg.get_signal_by_name(signal_name(msg.name, short))
        last_value = sig.maximum or 0.0  # NotAvailable and NoCrossing are the raw steps above
        if tlc is None or tlc > last_value + sig.scale / 2.0:
            return NO_CROSSING
        return max(float(tlc), 0.0)

    def status_frame(self, v: StatusValues) -> can.Message:
        msg = self.status
        left = v.quality_left != QUALITY_UNAVAILABLE
        right = v.quality_right != QUALITY_UNAVAILABLE
        return self._frame(
            msg,
            {
                "SystemState": int(v.state),
                "WarningLeft": int(v.warning_left),
                "WarningRight": int(v.warning_right),
                "QualityLeft": int(v.quality_left),
                "QualityRight": int(v.quality_right),
                "DLCLeft": _estimate(v.dlc_left, left),
                "DLCRight": _estimate(v.dlc_right, right),
                "TLCLeft": self._tlc(msg, "TLCLeft", v.tlc_left) if left else None,
                "TLCRight": self._tlc(msg, "TLCRight", v.tlc_right) if right else None,
                "LateralOffset": _estimate(v.lateral_offset, left or right),
                "LaneWidth": _estimate(v.lane_width, left or right),
            },
        )

    def lane_frame(self, side: str, v: LaneValues) -> can.Message:
        available = v.quality != QUALITY_UNAVAILABLE
        return self._frame(
            self.lanes[side],
            {
                "Quality": int(v.quality),
                "Seen": int(v.seen),
                "C0": _estimate(v.c0, available),
                "C1": _estimate(v.c1, available),
                "C2": _estimate(v.c2, available),
                "ViewRange": _estimate(v.view_range, available),
            },
        )

    # ------------------------------------------------------------------ decoding
    def decode(self, frame: can.Message) -> dict[str, Any]:
        """Signals of a received frame by their DBC names (choices as names, e.g.
        ``"NotAvailable"``); KeyError for an unknown id."""
        msg = self.db.get_message_by_frame_id(frame.arbitration_id)
        decoded = msg.decode(bytes(frame.data))
        if not isinstance(decoded, dict):
            raise ValueError(f"{msg.name}: not a plain message (container frames are not used)")
        return dict(decoded)
