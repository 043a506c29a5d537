"""CAN frames of the LDW from ldw.dbc: every bit packed by cantools, every CRC by its E2E helpers.

:class:`LdwCodec` loads the DBC shipped with the package, keeps one E2E Profile 2 counter per
message (+1 per frame built, as AUTOSAR's E2E_P02Protect does, whether or not the frame then
reaches the bus) and turns a cycle's values into ``can.Message`` objects: ``LDW_Status`` and
one ``LDW_LaneLeft`` / ``LDW_LaneRight`` per side. Values outside a signal's range are
saturated to it; a missing TLC (not departing) and any TLC beyond the signal's last step are
sent as the DBC's ``NoCrossing`` value.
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
# The DBC's name of the TLC value meaning "no crossing predicted" (VAL_ of TLCLeft/TLCRight).
NO_CROSSING = "NoCrossing"
# What a value that is not available (None: an unavailable side, no estimate) is sent as. The
# DBC has no raw invalid values for these signals yet; the side's Quality 0 (Unavailable) says
# that its values carry no meaning, and they are sent as 0 (physical). Every not-available
# value goes through _physical, so reserving an invalid raw value is a change here only.
NOT_AVAILABLE_PHYSICAL = 0.0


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
        for name, value in values.items():
            sig = msg.get_signal_by_name(name)
            signals[name] = _saturate(sig, value) if isinstance(value, float) else value
        payload = e2e.protect(msg, msg.encode(signals, strict=True))
        return can.Message(arbitration_id=msg.frame_id, data=payload, is_extended_id=False)

    @staticmethod
    def _physical(value: float | None) -> float:
        """A signal's physical value; None (not available) as NOT_AVAILABLE_PHYSICAL."""
        return NOT_AVAILABLE_PHYSICAL if value is None else float(value)

    def _tlc(self, msg: Message, name: str, tlc: float | None) -> float | str:
        sig = msg.get_signal_by_name(name)
        last_value = (sig.maximum or 0.0) - sig.scale  # the step below NoCrossing
        if tlc is None or tlc > last_value + sig.scale / 2.0:
            return NO_CROSSING
        return max(float(tlc), 0.0)

    def status_frame(self, v: StatusValues) -> can.Message:
        msg = self.status
        return self._frame(
            msg,
            {
                "SystemState": int(v.state),
                "WarningLeft": int(v.warning_left),
                "WarningRight": int(v.warning_right),
                "QualityLeft": int(v.quality_left),
                "QualityRight": int(v.quality_right),
                "DLCLeft": self._physical(v.dlc_left),
                "DLCRight": self._physical(v.dlc_right),
                "TLCLeft": self._tlc(msg, "TLCLeft", v.tlc_left),
                "TLCRight": self._tlc(msg, "TLCRight", v.tlc_right),
                "LateralOffset": self._physical(v.lateral_offset),
                "LaneWidth": self._physical(v.lane_width),
            },
        )

    def lane_frame(self, side: str, v: LaneValues) -> can.Message:
        return self._frame(
            self.lanes[side],
            {
                "Quality": int(v.quality),
                "Seen": int(v.seen),
                "C0": self._physical(v.c0),
                "C1": self._physical(v.c1),
                "C2": self._physical(v.c2),
                "ViewRange": self._physical(v.view_range),
            },
        )

    # ------------------------------------------------------------------ decoding
    def decode(self, frame: can.Message) -> dict[str, Any]:
        """Signals of a received frame (choices as names); KeyError for an unknown id."""
        msg = self.db.get_message_by_frame_id(frame.arbitration_id)
        decoded = msg.decode(bytes(frame.data))
        if not isinstance(decoded, dict):
            raise ValueError(f"{msg.name}: not a plain message (container frames are not used)")
        return dict(decoded)
