"""AUTOSAR E2E Profile 2 protection of the LDW messages, through cantools' end-to-end helpers.

The DBC (ldw.dbc) says which messages are protected (attribute ``E2E_Profile`` = ``"P02"``)
and with which data IDs (``E2E_DataIDList``: 16 values, one per counter value, as Profile 2
prescribes). :func:`configure` copies them into each cantools message's
``autosar.e2e`` properties, so that ``cantools.autosar.apply_profile2_crc`` and
``check_profile2_crc`` find the data ID of a frame from its counter themselves. Layout of a
protected frame: byte 0 the CRC-8 (AUTOSAR polynomial 0x2F), the low nibble of byte 1 the
counter; the CRC covers bytes 1..7 and the data ID.

The CRC is cantools' (``compute_profile2_crc``, CRC-8H2F), asked once per byte value for a
256-entry table when this module loads: the sender (:func:`protect`) then looks each of a
frame's bytes up instead of running crccheck's bit-by-bit loop (64 steps of Python per frame).
The receiver checks with cantools' ``check_profile2_crc`` itself.

:class:`E2EReceiver` is the receiving side's check (AUTOSAR E2E_P02Check, simplified): a frame
passes when its CRC is right and its counter is the previous one + 1 (mod 16); a repeated
counter, a jump of more than ``E2E_MaxDeltaCounter`` (1 here: any lost frame is reported) and a
wrong CRC fail.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import cantools
from cantools.autosar.end_to_end import check_profile2_crc, compute_profile2_crc
from cantools.database.can.formats.arxml.end_to_end_properties import AutosarEnd2EndProperties
from cantools.database.can.formats.arxml.message_specifics import AutosarMessageSpecifics
from cantools.database.can.message import Message

PROFILE_2 = "P02"
# Profile 2: 16 counter values, one data ID each; CRC in byte 0, counter in bits 8..11.
COUNTER_MODULO = 16
CRC_START_BIT, CRC_LENGTH = 0, 8
COUNTER_START_BIT, COUNTER_LENGTH = 8, 4
CRC_SUFFIX = "_CRC"
COUNTER_SUFFIX = "_Counter"
CATEGORY = "PROFILE_02"
# CRC-8H2F (AUTOSAR Crc_CalculateCRC8H2F): start value and final XOR value.
CRC_START = 0xFF
CRC_XOR = 0xFF


class E2EError(ValueError):
    """The DBC's E2E description is missing or inconsistent; the message says where."""


def _crc_table() -> tuple[int, ...]:
    """The CRC-8H2F register after byte ``b`` from a zero register, for b = 0..255, from
    cantools: its CRC of the two bytes (0xFF, b) (payload byte 1 0xFF, data ID b) is
    ``table[b] ^ CRC_XOR``, as the start value 0xFF and the first byte cancel (table[0] = 0)."""
    table = []
    for b in range(256):
        crc = compute_profile2_crc(bytes((0, 0xFF)), b)
        if crc is None:
            raise E2EError("cantools computes no Profile 2 CRC of a 2-byte payload")
        table.append(crc ^ CRC_XOR)
    return tuple(table)


_CRC_TABLE = _crc_table()


def crc_table() -> tuple[int, ...]:
    """The CRC-8H2F table the sender uses (see :func:`_crc_table`): 256 register values."""
    return _CRC_TABLE


def profile2_crc(data: bytes, data_id: int) -> int:
    """CRC-8H2F over ``data`` followed by ``data_id``: cantools' ``compute_profile2_crc`` of a
    payload whose bytes 1.. are ``data``, one table look-up per byte."""
    table = _CRC_TABLE
    crc = CRC_START
    for byte in data:
        crc = table[crc ^ byte]
    return table[crc ^ data_id] ^ CRC_XOR


class E2EStatus(Enum):
    """Result of checking one received frame."""

    OK = "ok"
    INITIAL = "initial"  # first frame of this message: CRC right, no counter to compare yet
    WRONG_CRC = "wrong_crc"
    REPEATED = "repeated"
    WRONG_SEQUENCE = "wrong_sequence"
    NOT_PROTECTED = "not_protected"
    WRONG_LENGTH = "wrong_length"  # the data length is not the DBC's (a wrong DLC)
    UNKNOWN_ID = "unknown_id"  # not a message of the DBC

    @property
    def passed(self) -> bool:
        return self in (E2EStatus.OK, E2EStatus.INITIAL)


def _attribute(msg: Message, name: str) -> object | None:
    if msg.dbc is None or name not in msg.dbc.attributes:
        return None
    return msg.dbc.attributes[name].value


def data_id_list(msg: Message) -> list[int]:
    """The 16 data IDs of a Profile 2 message, parsed from its E2E_DataIDList attribute."""
    raw = _attribute(msg, "E2E_DataIDList")
    if not isinstance(raw, str) or not raw.strip():
        raise E2EError(f"{msg.name}: no E2E_DataIDList attribute in the DBC")
    try:
        ids = [int(tok, 0) for tok in raw.replace(",", " ").split()]
    except ValueError:
        raise E2EError(f"{msg.name}: E2E_DataIDList {raw!r} is not a list of integers") from None
    if len(ids) != COUNTER_MODULO or not all(0 <= i <= 0xFF for i in ids):
        raise E2EError(
            f"{msg.name}: E2E_DataIDList must hold {COUNTER_MODULO} byte values, got {ids}"
        )
    return ids


def is_protected(msg: Message) -> bool:
    return _attribute(msg, "E2E_Profile") == PROFILE_2


def crc_signal(msg: Message) -> str:
    return msg.name + CRC_SUFFIX


def counter_signal(msg: Message) -> str:
    return msg.name + COUNTER_SUFFIX


def max_delta_counter(msg: Message) -> int:
    value = _attribute(msg, "E2E_MaxDeltaCounter")
    return int(value) if isinstance(value, int) else 1


def configure(db: cantools.database.can.Database) -> None:
    """Attach the Profile 2 properties to every protected message of ``db``."""
    for msg in db.messages:
        if not is_protected(msg):
            continue
        for name, start, length in (
            (crc_signal(msg), CRC_START_BIT, CRC_LENGTH),
            (counter_signal(msg), COUNTER_START_BIT, COUNTER_LENGTH),
        ):
            try:
                sig = msg.get_signal_by_name(name)
            except KeyError:
                raise E2EError(f"{msg.name}: Profile 2 needs a signal {name}") from None
            if sig.start != start or sig.length != length or sig.byte_order != "little_endian":
                raise E2EError(
                    f"{msg.name}.{name}: Profile 2 needs bits {start}..{start + length - 1} "
                    f"(Intel), the DBC has start {sig.start}, length {sig.length}"
                )
        props = AutosarEnd2EndProperties()
        props.category = CATEGORY
        props.data_ids = data_id_list(msg)
        props.payload_length = msg.length
        specifics = AutosarMessageSpecifics()
        specifics.e2e = props
        msg.autosar = specifics


class Protector:
    """The sender's Profile 2 protection of one configured message (its data IDs and payload
    length read once): ``protector(payload)`` is :func:`protect` of that message."""

    def __init__(self, msg: Message) -> None:
        props = msg.autosar.e2e if msg.autosar is not None else None
        if props is None or props.data_ids is None or len(props.data_ids) != COUNTER_MODULO:
            raise E2EError(f"{msg.name} is not configured for E2E Profile 2 (call configure())")
        self.name = msg.name
        self.data_ids = tuple(props.data_ids)
        self.payload_length = props.payload_length

    def __call__(self, payload: bytes) -> bytes:
        if len(payload) < 2:
            raise E2EError(f"{self.name}: a Profile 2 payload has at least 2 bytes")
        crc = profile2_crc(payload[1 : self.payload_length], self.data_ids[payload[1] & 0x0F])
        return bytes((crc,)) + payload[1:]


def protect(msg: Message, payload: bytes) -> bytes:
    """The payload with its Profile 2 CRC in byte 0 (the counter must be encoded already), as
    cantools' ``apply_profile2_crc(payload, msg)`` gives it."""
    return Protector(msg)(payload)


@dataclass
class E2EReceiver:
    """Checks received frames of the protected messages of ``db`` (one counter per message)."""

    db: cantools.database.can.Database
    _last: dict[int, int] = field(default_factory=dict)

    def reset(self) -> None:
        self._last.clear()

    def check(self, frame_id: int, data: bytes) -> E2EStatus:
        try:
            msg = self.db.get_message_by_frame_id(frame_id)
        except KeyError:
            return E2EStatus.UNKNOWN_ID
        if msg.autosar is None or msg.autosar.e2e is None:
            return E2EStatus.NOT_PROTECTED
        if len(data) != msg.length:
            return E2EStatus.WRONG_LENGTH
        if not check_profile2_crc(bytes(data), msg):
            return E2EStatus.WRONG_CRC
        decoded = msg.decode(bytes(data), decode_choices=False)
        if not isinstance(decoded, dict):
            raise E2EError(f"{msg.name}: cannot decode the counter")
        value = decoded[counter_signal(msg)]
        if not isinstance(value, int | float):
            raise E2EError(f"{msg.name}: the counter signal has a value table")
        counter = int(value)
        last = self._last.get(frame_id)
        self._last[frame_id] = counter
        if last is None:
            return E2EStatus.INITIAL
        delta = (counter - last) % COUNTER_MODULO
        if delta == 0:
            return E2EStatus.REPEATED
        if delta > max_delta_counter(msg):
            return E2EStatus.WRONG_SEQUENCE
        return E2EStatus.OK
