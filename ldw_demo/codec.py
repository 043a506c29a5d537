"""CAN frames of the LDW from ldw.dbc: packed with cantools' layout of it, CRCs cantools' Profile 2.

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

Each message is packed by a :class:`MessagePacker` made once from its cantools message: the
values are saturated and checked against the DBC's ranges and value tables here, turned into
raw numbers by each signal's own cantools conversion and packed with the bit layout cantools
compiles for the message (``create_encode_decode_formats``), the bytes ``Message.encode`` gives
(``tests/ldw/test_dbc_e2e.py`` holds the two equal), without ``encode``'s per-call checks,
name look-ups and dictionaries, which cost several times the packing at 20 frames/s. The
E2E protection of each message (:class:`ldw_demo.e2e.Protector`) is also made once.

Per cycle a frame is packed and protected in one call of the compiled packer
(:func:`ldw_demo.packing.frame_packer`: the same saturation, scaling and rounding in C doubles,
the same bit layout and CRC); the two above are its reference, and they pack any frame the
compiled packer hands back (a NaN, a value-table name it does not know, a value out of range),
so their checks and errors are the codec's as before. :meth:`LdwCodec.cycle_frames` builds the
cycle's three frames in one compiled call (:class:`ldw_demo._packing.CyclePacker`: the values
of :meth:`LdwCodec.status_frame` and :meth:`LdwCodec.lane_frame` by the same Python operations,
then the packers), the frames and counters of those two called one after the other.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from typing import Any, NamedTuple

import can
import cantools
from cantools.database.can.message import Message
from cantools.database.conversion import BaseConversion
from cantools.database.errors import EncodeError
from cantools.database.utils import create_encode_decode_formats

from ldw_demo import e2e
from ldw_demo._packing import CyclePacker, FramePacker
from ldw_demo.packing import NOT_AVAILABLE, frame_packer
from ldw_demo.rules import SystemState

DBC_NAME = "ldw.dbc"
STATUS_MESSAGE = "LDW_Status"
LANE_MESSAGES = {"left": "LDW_LaneLeft", "right": "LDW_LaneRight"}
# The DBC's name of the TLC value meaning "no crossing predicted" (VAL_ of the TLC signals).
NO_CROSSING = "NoCrossing"
# The quality level of an unavailable side (VAL_ of the Quality signals).
QUALITY_UNAVAILABLE = 0
# The signals the codec fills, by short name, in the order it hands their values to the packer
# (the E2E CRC and counter come last, from the protection).
STATUS_SIGNALS = (
    "SystemState",
    "WarningLeft",
    "WarningRight",
    "QualityLeft",
    "QualityRight",
    "DLCLeft",
    "DLCRight",
    "TLCLeft",
    "TLCRight",
    "LateralOffset",
    "LaneWidth",
)
LANE_SIGNALS = ("Quality", "Seen", "C0", "C1", "C2", "ViewRange")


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


class StatusValues(NamedTuple):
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


class LaneValues(NamedTuple):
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


@dataclass(frozen=True)
class _SignalPlan:
    """One signal of a message, as the packer needs it (taken from the DBC once)."""

    name: str  # the DBC's name
    conversion: BaseConversion  # cantools' physical -> raw scaling of the signal
    minimum: float | None  # physical range: floats are saturated to it, integers checked
    maximum: float | None
    choices: dict[str, int]  # value-table names -> raw values
    lo: float  # the range with -inf / +inf where the DBC gives no bound
    hi: float
    identity: bool  # raw = physical for integers (scale 1, offset 0, not a float signal)


class MessagePacker:
    """Packs one plain (not multiplexed, not container) message of the DBC from its signals'
    values, byte for byte as ``Message.encode(values, strict=True)`` after saturating floats.

    :meth:`encode` takes every signal by its short name (without the message's prefix): a float
    (saturated to the signal's range), an int (checked against it), a value-table name, or None
    for the signal's ``NotAvailable`` value. It raises cantools' ``EncodeError`` where a strict
    ``encode`` would (a NaN, an integer out of range, an unknown name), and KeyError for a None
    where the signal has no ``NotAvailable``.
    """

    def __init__(self, msg: Message) -> None:
        if msg.is_container or msg.is_multiplexed():
            raise ValueError(f"{msg.name}: only plain messages are packed here")
        self.msg = msg
        self.length = msg.length
        self._formats = create_encode_decode_formats(msg.signals, msg.length)
        prefix = msg.name + "_"
        self._plans: dict[str, _SignalPlan] = {}
        for sig in msg.signals:
            short = sig.name[len(prefix) :] if sig.name.startswith(prefix) else sig.name
            choices = {str(text): int(raw) for raw, text in (sig.choices or {}).items()}
            lo = -math.inf if sig.minimum is None else float(sig.minimum)
            hi = math.inf if sig.maximum is None else float(sig.maximum)
            # unscaled: cantools' conversion of an integer is the integer (its round())
            conv = sig.conversion
            identity = conv.scale == 1 and conv.offset == 0 and not sig.is_float
            self._plans[short] = _SignalPlan(
                sig.name, sig.conversion, sig.minimum, sig.maximum, choices, lo, hi, identity
            )

    def _raw(self, plan: _SignalPlan, value: float | int | str | None) -> int | float:
        if value is None:
            raw = plan.choices.get(NOT_AVAILABLE)
            if raw is None:
                raise KeyError(f"{plan.name} has no {NOT_AVAILABLE} value in {DBC_NAME}")
            return raw
        if isinstance(value, str):
            raw = plan.choices.get(value)
            if raw is None:
                raise EncodeError(f"{plan.name}: no value {value!r} in its value table")
            return raw
        if isinstance(value, float):
            if math.isnan(value):
                raise EncodeError(f"{plan.name}: NaN cannot be sent")
            value = min(max(value, plan.lo), plan.hi)
        elif not plan.lo <= value <= plan.hi:
            raise EncodeError(f"{plan.name}: {value} is outside [{plan.minimum}, {plan.maximum}]")
        return plan.conversion.numeric_scaled_to_raw(value)

    def encode(self, values: dict[str, float | int | str | None]) -> bytes:
        """The message's data bytes (see the class docstring)."""
        plans = self._plans
        if len(values) != len(plans):
            missing = sorted(set(plans) - set(values))
            raise EncodeError(f"{self.msg.name}: signals missing: {missing}")
        raw: dict[str, int | float] = {}
        for short, value in values.items():
            plan = plans[short]
            # the common cases inline: a float in range, an integer of an unscaled signal
            if type(value) is float and plan.lo <= value <= plan.hi:
                raw[plan.name] = plan.conversion.numeric_scaled_to_raw(value)
            elif type(value) is int and plan.identity and plan.lo <= value <= plan.hi:
                raw[plan.name] = value
            else:
                raw[plan.name] = self._raw(plan, value)
        big, little = self._formats.big_endian, self._formats.little_endian
        packed = int.from_bytes(big.pack(raw), "big") | int.from_bytes(little.pack(raw), "little")
        return packed.to_bytes(self.length, "big")

    def tlc_limit(self, short: str) -> float:
        """The largest TLC (s) a TLC signal carries as a number; above it, ``NoCrossing``:
        half a step above the signal's maximum (NotAvailable and NoCrossing are the raw
        values above it)."""
        plan = self._plans[short]
        return (plan.maximum or 0.0) + float(plan.conversion.scale) / 2.0


class LdwCodec:
    """Builds and decodes the LDW frames (see the module docstring).

    ``compiled=False``: every frame from the Python packer and protector, the compiled
    packer's reference (the same bytes; tests compare the two).
    """

    def __init__(
        self, db: cantools.database.can.Database | None = None, *, compiled: bool = True
    ) -> None:
        self.db = db if db is not None else load_database()
        self.status = self.db.get_message_by_name(STATUS_MESSAGE)
        self.lanes = {side: self.db.get_message_by_name(n) for side, n in LANE_MESSAGES.items()}
        self._counters: dict[int, int] = {m.frame_id: 0 for m in self.db.messages}
        self._packers = {m.frame_id: MessagePacker(m) for m in (self.status, *self.lanes.values())}
        self._protectors = {
            m.frame_id: e2e.Protector(m) for m in (self.status, *self.lanes.values())
        }
        self._crc_counter = {
            m.frame_id: (
                e2e.crc_signal(m)[len(m.name) + 1 :],
                e2e.counter_signal(m)[len(m.name) + 1 :],
            )
            for m in (self.status, *self.lanes.values())
        }
        status = self._packers[self.status.frame_id]
        self._tlc_limits = {short: status.tlc_limit(short) for short in ("TLCLeft", "TLCRight")}
        self._orders: dict[int, tuple[str, ...]] = {self.status.frame_id: STATUS_SIGNALS}
        self._orders.update({m.frame_id: LANE_SIGNALS for m in self.lanes.values()})
        self._compiled: dict[int, FramePacker | None] = {
            frame_id: frame_packer(self.db.get_message_by_frame_id(frame_id), order)
            if compiled
            else None
            for frame_id, order in self._orders.items()
        }
        ids = (self.status.frame_id, self.lanes["left"].frame_id, self.lanes["right"].frame_id)
        status_packer, left_packer, right_packer = (self._compiled[i] for i in ids)
        self._cycle: CyclePacker | None = (
            CyclePacker(
                ids,
                (status_packer, left_packer, right_packer),
                (self._tlc_limits["TLCLeft"], self._tlc_limits["TLCRight"]),
                NO_CROSSING,
                QUALITY_UNAVAILABLE,
                self._counters,
                e2e.COUNTER_MODULO,
                self._reference_payload,
                can.Message,
            )
            if status_packer is not None and left_packer is not None and right_packer is not None
            else None
        )

    @property
    def lane_steps(self) -> tuple[float, float, float]:
        """The steps (scale) C0, C1 and C2 are sent in (m, rad, 1/m), the same for both lane
        messages."""
        steps = {
            tuple(
                float(msg.get_signal_by_name(signal_name(msg.name, short)).scale)
                for short in ("C0", "C1", "C2")
            )
            for msg in self.lanes.values()
        }
        if len(steps) != 1:
            raise ValueError(f"{DBC_NAME}: the lane messages scale C0, C1, C2 differently")
        c0, c1, c2 = steps.pop()
        return c0, c1, c2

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
    def _frame(self, msg: Message, values: tuple[float | int | str | None, ...]) -> can.Message:
        """The frame of ``msg`` with ``values`` (its signals in the codec's order) and the next
        E2E counter."""
        frame_id = msg.frame_id
        counter = self._counters[frame_id]
        self._counters[frame_id] = (counter + 1) % e2e.COUNTER_MODULO
        compiled = self._compiled[frame_id]
        payload = None if compiled is None else compiled.pack(values, counter)
        if payload is None:
            payload = self._reference_payload(frame_id, values, counter)
        return can.Message(arbitration_id=frame_id, data=payload, is_extended_id=False)

    def _reference_payload(
        self, frame_id: int, values: tuple[float | int | str | None, ...], counter: int
    ) -> bytes:
        """The protected payload from the Python packer and protector (the compiled packer's
        reference; it raises where a strict ``Message.encode`` would)."""
        named: dict[str, float | int | str | None] = dict(
            zip(self._orders[frame_id], values, strict=True)
        )
        crc_name, counter_name = self._crc_counter[frame_id]
        named[crc_name] = 0
        named[counter_name] = counter
        return self._protectors[frame_id](self._packers[frame_id].encode(named))

    def _tlc(self, short: str, tlc: float | None) -> float | str:
        if tlc is None or tlc > self._tlc_limits[short]:
            return NO_CROSSING
        return max(float(tlc), 0.0)

    def status_frame(self, v: StatusValues) -> can.Message:
        left = v.quality_left != QUALITY_UNAVAILABLE
        right = v.quality_right != QUALITY_UNAVAILABLE
        # in the order of STATUS_SIGNALS
        return self._frame(
            self.status,
            (
                int(v.state),
                int(v.warning_left),
                int(v.warning_right),
                int(v.quality_left),
                int(v.quality_right),
                _estimate(v.dlc_left, left),
                _estimate(v.dlc_right, right),
                self._tlc("TLCLeft", v.tlc_left) if left else None,
                self._tlc("TLCRight", v.tlc_right) if right else None,
                _estimate(v.lateral_offset, left or right),
                _estimate(v.lane_width, left or right),
            ),
        )

    def lane_frame(self, side: str, v: LaneValues) -> can.Message:
        available = v.quality != QUALITY_UNAVAILABLE
        # in the order of LANE_SIGNALS
        return self._frame(
            self.lanes[side],
            (
                int(v.quality),
                int(v.seen),
                _estimate(v.c0, available),
                _estimate(v.c1, available),
                _estimate(v.c2, available),
                _estimate(v.view_range, available),
            ),
        )

    def cycle_frames(
        self, status: StatusValues, left: LaneValues, right: LaneValues
    ) -> tuple[can.Message, can.Message, can.Message]:
        """The cycle's three frames: :meth:`status_frame`, then :meth:`lane_frame` of each
        side, the same frames and counters, in one compiled call where the packers are
        compiled (:class:`ldw_demo._packing.CyclePacker`)."""
        if self._cycle is not None:
            return self._cycle.frames(status, left, right)
        return (
            self.status_frame(status),
            self.lane_frame("left", left),
            self.lane_frame("right", right),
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
