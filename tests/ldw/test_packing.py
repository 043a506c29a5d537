"""The compiled packer (ldw_demo._packing via ldw_demo.packing) against its Python reference.

Oracle: the codec's Python packer and protector (``LdwCodec(compiled=False)``: MessagePacker
and e2e.Protector, which tests/ldw/test_dbc_e2e.py holds equal to cantools' strict encode and
apply_profile2_crc). For any values, the compiled packer gives the reference's bytes or hands
the frame back (None); the codecs give the same frames, and raise the same errors.
"""

from __future__ import annotations

import math
from typing import Any

import cantools
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ldw_demo.codec import (
    LANE_SIGNALS,
    NO_CROSSING,
    NOT_AVAILABLE,
    STATUS_SIGNALS,
    LaneValues,
    LdwCodec,
    StatusValues,
)
from ldw_demo.packing import frame_packer
from ldw_demo.rules import SystemState

CODEC = LdwCodec()
REFERENCE = LdwCodec(compiled=False)
ORDERS = {CODEC.status.frame_id: STATUS_SIGNALS}
ORDERS.update({m.frame_id: LANE_SIGNALS for m in CODEC.lanes.values()})


def _signal(frame_id: int, short: str) -> Any:
    msg = CODEC.db.get_message_by_frame_id(frame_id)
    return msg.get_signal_by_name(f"{msg.name}_{short}")


def _boundaries(sig: Any) -> st.SearchStrategy[float]:
    """Physical values whose raw number lies exactly half a step between two integers (or a
    last bit either side of it), where the rounding is decided."""
    conv = sig.conversion
    lo, hi = (round((b - conv.offset) / conv.scale) for b in (sig.minimum, sig.maximum))

    def at(raw: int, nudge: int) -> float:
        value = (raw + 0.5) * conv.scale + conv.offset
        for _ in range(abs(nudge)):
            value = math.nextafter(value, math.copysign(math.inf, nudge))
        return float(value)

    return st.builds(at, st.integers(lo - 1, hi), st.integers(-2, 2))


def _value(frame_id: int, short: str) -> st.SearchStrategy[Any]:
    """Anything a caller may hand the packer for one signal: in and out of range, at rounding
    boundaries, infinities and NaN, None, value-table names known and unknown, integers in and
    out of range, booleans."""
    sig = _signal(frame_id, short)
    names = [str(text) for text in (sig.choices or {}).values()]
    span = max(abs(sig.minimum), abs(sig.maximum))
    options: list[st.SearchStrategy[Any]] = [
        st.floats(sig.minimum, sig.maximum),
        st.floats(-3.0 * span - 1.0, 3.0 * span + 1.0),
        st.sampled_from([math.inf, -math.inf, math.nan, 0.0, -0.0, sig.minimum, sig.maximum]),
        _boundaries(sig),
        st.none(),
        st.integers(int(sig.minimum) - 2, int(sig.maximum) + 2),
        st.integers(-(2**70), 2**70),
        st.booleans(),
        st.sampled_from([*names, "NoSuchValue"]),
    ]
    return st.one_of(options)


@st.composite
def _frame_values(draw: st.DrawFn) -> tuple[int, tuple[Any, ...], int]:
    frame_id = draw(st.sampled_from(sorted(ORDERS)))
    values = tuple(draw(_value(frame_id, short)) for short in ORDERS[frame_id])
    return frame_id, values, draw(st.integers(0, 15))


def _reference(frame_id: int, values: tuple[Any, ...], counter: int) -> bytes | str:
    try:
        return REFERENCE._reference_payload(frame_id, values, counter)
    except Exception as error:  # noqa: BLE001 - the error is what is compared
        return type(error).__name__


@settings(max_examples=1500, deadline=None)
@given(_frame_values())
def test_the_compiled_packer_gives_the_reference_bytes_or_hands_back(
    case: tuple[int, tuple[Any, ...], int],
) -> None:
    frame_id, values, counter = case
    packer = CODEC._compiled[frame_id]
    assert packer is not None
    got = packer.pack(values, counter)
    if got is not None:
        assert got == _reference(frame_id, values, counter)


@settings(max_examples=500, deadline=None)
@given(
    frame_id=st.sampled_from(sorted(ORDERS)),
    counter=st.integers(0, 15),
    data=st.data(),
)
def test_the_compiled_packer_packs_every_value_the_codec_sends(
    frame_id: int, counter: int, data: st.DataObject
) -> None:
    """The common case is compiled: floats of any size (saturated), None where the signal has
    NotAvailable, value-table names, integers in range of the unscaled signals."""
    values = []
    for short in ORDERS[frame_id]:
        sig = _signal(frame_id, short)
        names = [str(text) for text in (sig.choices or {}).values()]
        if sig.conversion.scale == 1 and sig.conversion.offset == 0 and not sig.unit:
            options = [st.integers(int(sig.minimum), int(sig.maximum))]
        else:
            options = [st.floats(allow_nan=False), _boundaries(sig)]
        if names:
            options.append(st.sampled_from(names))
        if NOT_AVAILABLE in names:
            options.append(st.none())
        values.append(data.draw(st.one_of(options)))
    got = CODEC._compiled[frame_id].pack(tuple(values), counter)  # type: ignore[union-attr]
    assert got is not None
    assert got == REFERENCE._reference_payload(frame_id, tuple(values), counter)


def _status(draw: st.DrawFn) -> StatusValues:
    def estimate() -> float | None:
        return draw(st.one_of(st.none(), st.floats(-10.0, 10.0), st.just(math.nan)))

    return StatusValues(
        state=draw(st.sampled_from(list(SystemState))),
        warning_left=draw(st.booleans()),
        warning_right=draw(st.booleans()),
        quality_left=draw(st.integers(0, 3)),
        quality_right=draw(st.integers(0, 3)),
        dlc_left=estimate(),
        dlc_right=estimate(),
        tlc_left=draw(st.one_of(st.none(), st.floats(-1.0, 10.0))),
        tlc_right=draw(st.one_of(st.none(), st.floats(-1.0, 10.0))),
        lateral_offset=estimate(),
        lane_width=estimate(),
    )


@st.composite
def _cycles(draw: st.DrawFn) -> list[tuple[StatusValues, LaneValues, LaneValues]]:
    def lane() -> LaneValues:
        coef = st.one_of(st.none(), st.floats(-20.0, 20.0), st.floats(-0.02, 0.02))
        return LaneValues(
            draw(coef),
            draw(coef),
            draw(coef),
            draw(st.integers(0, 3)),
            draw(st.booleans()),
            draw(st.one_of(st.none(), st.floats(0.0, 200.0))),
        )

    return [(_status(draw), lane(), lane()) for _ in range(draw(st.integers(1, 20)))]


def _frames(codec: LdwCodec, cycle: tuple[StatusValues, LaneValues, LaneValues]) -> Any:
    status, left, right = cycle
    out = []
    for build in (
        lambda: codec.status_frame(status),
        lambda: codec.lane_frame("left", left),
        lambda: codec.lane_frame("right", right),
    ):
        try:
            frame = build()
        except Exception as error:  # noqa: BLE001 - the error is what is compared
            out.append(type(error).__name__)
        else:
            out.append((frame.arbitration_id, bytes(frame.data), frame.is_extended_id))
    return out


@settings(max_examples=300, deadline=None)
@given(_cycles())
def test_the_codec_sends_the_reference_frames(
    cycles: list[tuple[StatusValues, LaneValues, LaneValues]],
) -> None:
    """Cycle after cycle (the E2E counters running on, also past a refused frame), the
    compiled codec's frames and errors are the reference codec's."""
    fast, slow = LdwCodec(), LdwCodec(compiled=False)
    for cycle in cycles:
        assert _frames(fast, cycle) == _frames(slow, cycle)


def _one_by_one(codec: LdwCodec, cycle: tuple[StatusValues, LaneValues, LaneValues]) -> Any:
    """The cycle's frames as the pipeline built them before cycle_frames: status, then each
    side, stopping at the first error (whose frame's counter has run on, as the codec's)."""
    status, left, right = cycle
    out: list[Any] = []
    try:
        for build in (
            lambda: codec.status_frame(status),
            lambda: codec.lane_frame("left", left),
            lambda: codec.lane_frame("right", right),
        ):
            frame = build()
            out.append((frame.arbitration_id, bytes(frame.data), frame.is_extended_id))
    except Exception as error:  # noqa: BLE001 - the error is what is compared
        out.append(type(error).__name__)
    return out


def _in_one_call(codec: LdwCodec, cycle: tuple[StatusValues, LaneValues, LaneValues]) -> Any:
    try:
        frames = codec.cycle_frames(*cycle)
    except Exception as error:  # noqa: BLE001 - the error is what is compared
        return ["error", type(error).__name__]
    return [(f.arbitration_id, bytes(f.data), f.is_extended_id) for f in frames]


@st.composite
def _odd_cycles(draw: st.DrawFn) -> list[tuple[StatusValues, LaneValues, LaneValues]]:
    """Cycles whose values are also of other types than the pipeline's: integers, numpy
    floats, booleans, strings (float() refuses them in both codecs alike)."""
    value = st.one_of(
        st.none(),
        st.floats(-50.0, 50.0),
        st.sampled_from([math.nan, math.inf, -math.inf, -0.0]),
        st.integers(-5, 5),
        st.booleans(),
        st.floats(-5.0, 5.0).map(np.float64),
        st.sampled_from(["1.5", "x"]),
    )
    cycles = []
    for _ in range(draw(st.integers(1, 8))):
        status = StatusValues(
            draw(st.sampled_from(list(SystemState))),
            draw(st.booleans()),
            draw(st.booleans()),
            draw(st.integers(0, 3)),
            draw(st.integers(0, 3)),
            *(draw(value) for _ in range(6)),
        )
        lanes = [
            LaneValues(
                draw(value),
                draw(value),
                draw(value),
                draw(st.integers(0, 3)),
                draw(st.booleans()),
                draw(value),
            )
            for _ in range(2)
        ]
        cycles.append((status, lanes[0], lanes[1]))
    return cycles


@settings(max_examples=300, deadline=None)
@given(st.one_of(_cycles(), _odd_cycles()))
def test_cycle_frames_are_the_frames_one_by_one(
    cycles: list[tuple[StatusValues, LaneValues, LaneValues]],
) -> None:
    """The compiled cycle (CyclePacker) sends what status_frame and the two lane_frame calls
    send one after the other, from the reference codec: the same bytes, the same counters
    running on from cycle to cycle, the same error where one is raised."""
    fast, slow = LdwCodec(), LdwCodec(compiled=False)
    assert fast._cycle is not None and slow._cycle is None
    for cycle in cycles:
        want = _one_by_one(slow, cycle)
        got = _in_one_call(fast, cycle)
        if isinstance(want[-1], str):  # an error: cycle_frames raises it, no frames
            assert got == ["error", want[-1]]
        else:
            assert got == want
    assert fast._counters == slow._counters


def test_cycle_frames_without_the_compiled_packers_is_the_codec_calls() -> None:
    slow, reference = LdwCodec(compiled=False), LdwCodec(compiled=False)
    cycle = (
        StatusValues(SystemState.ACTIVE, True, False, 3, 2, 0.4, 0.9, 1.2, None, 0.05, 3.5),
        LaneValues(1.7, 0.01, 0.001, 3, True, 40.0),
        LaneValues(None, None, None, 0, False, None),
    )
    for _ in range(3):
        assert _in_one_call(slow, cycle) == _one_by_one(reference, cycle)


def test_a_tlc_beyond_the_signal_is_no_crossing_in_both() -> None:
    status = StatusValues(SystemState.ACTIVE, False, False, 3, 3, 0.5, 0.5, 7.0, None, 0.0, 3.6)
    fast, slow = LdwCodec(), LdwCodec(compiled=False)
    assert bytes(fast.status_frame(status).data) == bytes(slow.status_frame(status).data)
    decoded = fast.decode(fast.status_frame(status))
    assert decoded["LDW_Status_TLCLeft"] == NO_CROSSING
    assert decoded["LDW_Status_TLCRight"] == NO_CROSSING


# Messages the compiled packer does not take: they go to the reference on every cycle.
OTHER_DBC = """VERSION ""

BO_ 100 Motorola: 8 LDW
 SG_ Motorola_CRC : 0|8@1+ (1,0) [0|255] "" CLUSTER
 SG_ Motorola_Counter : 8|4@1+ (1,0) [0|15] "" CLUSTER
 SG_ Motorola_Value : 23|12@0- (0.5,-3) [-1000|1000] "" CLUSTER

BO_ 101 Unprotected: 8 LDW
 SG_ Unprotected_Value : 16|9@1+ (0.25,1) [1|128] "" CLUSTER

BO_ 102 IntegerScaled: 8 LDW
 SG_ IntegerScaled_CRC : 0|8@1+ (1,0) [0|255] "" CLUSTER
 SG_ IntegerScaled_Counter : 8|4@1+ (1,0) [0|15] "" CLUSTER
 SG_ IntegerScaled_Value : 16|9@1+ (2,1) [1|128] "" CLUSTER

BA_DEF_ BO_ "E2E_Profile" STRING ;
BA_DEF_ BO_ "E2E_DataIDList" STRING ;
BA_ "E2E_Profile" BO_ 100 "P02";
BA_ "E2E_DataIDList" BO_ 100 "0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15";
BA_ "E2E_Profile" BO_ 102 "P02";
BA_ "E2E_DataIDList" BO_ 102 "0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15";
"""


@pytest.mark.parametrize("name", ["Motorola", "Unprotected", "IntegerScaled"])
def test_a_message_the_compiled_packer_does_not_take_has_none(name: str) -> None:
    from ldw_demo import e2e

    db = cantools.database.load_string(OTHER_DBC, database_format="dbc")
    assert isinstance(db, cantools.database.can.Database)
    e2e.configure(db)
    assert frame_packer(db.get_message_by_name(name), ["Value"]) is None


def test_the_order_must_name_every_signal() -> None:
    with pytest.raises(ValueError, match="does not name"):
        frame_packer(CODEC.status, STATUS_SIGNALS[:-1])
