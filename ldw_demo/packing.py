"""The compiled packer of one LDW message (:class:`ldw_demo._packing.FramePacker`), set up from
cantools' reading of the DBC.

:func:`frame_packer` takes, once per message, what the compiled packer needs from each signal:
its Intel bit field, signedness, cantools' conversion (scale and offset of an identity or a
linear conversion of an integer signal), the physical range, the value table and the
``NotAvailable`` raw value, plus the message's E2E Profile 2 data IDs and the CRC table of
:mod:`ldw_demo.e2e`. Per cycle the packer then turns a tuple of values into the protected
payload, byte for byte what :class:`ldw_demo.codec.MessagePacker` and
:class:`ldw_demo.e2e.Protector` give (``tests/ldw/test_packing.py``); for a value outside its
common case it returns None and the codec packs that frame with them.

A message the compiled packer does not handle (Motorola byte order, float signals, cantools'
integer-only linear conversion, more than 8 bytes, no E2E protection) gets None here, and the
codec packs it with the Python reference on every cycle.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from cantools.database.can.message import Message
from cantools.database.can.signal import Signal
from cantools.database.conversion import BaseConversion, IdentityConversion, LinearConversion

from ldw_demo import e2e
from ldw_demo._packing import KIND_IDENTITY, KIND_LINEAR, FramePacker

# The DBC's name of every physical signal's reserved raw value: no estimate (ldw_demo.codec
# sends it for every None).
NOT_AVAILABLE = "NotAvailable"
# A classic CAN frame's payload (bytes): the compiled packer's limit.
MAX_PAYLOAD_BYTES = 8
# The signal spec FramePacker takes for one signal.
SignalSpec = tuple[int, int, bool, int, float, float, float, float, int | None, dict[str, int]]


def _kind(sig: Signal) -> int | None:
    """The compiled packer's conversion kind of ``sig``, or None where it has none: the raw
    number cantools computes (``numeric_scaled_to_raw``, which a value-table signal takes from
    the plain conversion of its scale and offset) is ``round(value)`` or
    ``round((value - offset) / scale)``."""
    conv = sig.conversion
    if sig.is_float or conv.is_float:
        return None
    plain = BaseConversion.factory(scale=conv.scale, offset=conv.offset, is_float=False)
    if type(plain) is IdentityConversion:
        return KIND_IDENTITY
    if type(plain) is LinearConversion:
        return KIND_LINEAR
    return None  # LinearIntegerConversion: its divmod is left to the reference


def _spec(sig: Signal, kind: int) -> SignalSpec:
    choices = {str(text): int(raw) for raw, text in (sig.choices or {}).items()}
    lo = -math.inf if sig.minimum is None else float(sig.minimum)
    hi = math.inf if sig.maximum is None else float(sig.maximum)
    conv = sig.conversion
    return (
        sig.start,
        sig.length,
        bool(sig.is_signed),
        kind,
        float(conv.scale),
        float(conv.offset),
        lo,
        hi,
        choices.get(NOT_AVAILABLE),
        choices,
    )


def frame_packer(msg: Message, order: Sequence[str]) -> FramePacker | None:
    """The compiled packer of ``msg`` taking its signals' values in ``order`` (short names,
    without the message's prefix; every signal but the E2E CRC and counter), or None where the
    message is not one it packs (see the module docstring)."""
    if msg.is_container or msg.is_multiplexed() or not 2 <= msg.length <= MAX_PAYLOAD_BYTES:
        return None
    props = msg.autosar.e2e if msg.autosar is not None else None
    if props is None or props.data_ids is None or len(props.data_ids) != e2e.COUNTER_MODULO:
        return None
    if props.payload_length != msg.length:
        return None
    prefix = msg.name + "_"
    by_short = {sig.name.removeprefix(prefix): sig for sig in msg.signals}
    e2e_names = {e2e.crc_signal(msg), e2e.counter_signal(msg)}
    if sorted(order) != sorted(s for s, sig in by_short.items() if sig.name not in e2e_names):
        raise ValueError(f"{msg.name}: the order {list(order)} does not name its signals")
    specs: list[SignalSpec] = []
    for short in order:
        sig = by_short[short]
        kind = _kind(sig)
        if kind is None or sig.byte_order != "little_endian":
            return None
        specs.append(_spec(sig, kind))
    counter = msg.get_signal_by_name(e2e.counter_signal(msg))
    return FramePacker(
        msg.length,
        specs,
        (counter.start, counter.length),
        props.data_ids,
        e2e.crc_table(),
        e2e.CRC_START,
        e2e.CRC_XOR,
    )
