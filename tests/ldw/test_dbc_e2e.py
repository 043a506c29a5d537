"""ldw.dbc and the E2E Profile 2 protection: every sent frame decodes and passes; damage fails.

Oracles: the DBC file is loaded here with cantools directly from the source tree, its data ID
lists are read from the file's text, and the CRC is recomputed with the test's own bitwise
CRC-8H2F (conftest.crc8h2f, checked against the AUTOSAR check value).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import can
import cantools
import pytest
from cantools.autosar.end_to_end import apply_profile2_crc, compute_profile2_crc
from cantools.database.errors import EncodeError
from hypothesis import given, settings
from hypothesis import strategies as st

from ldw_demo import e2e
from ldw_demo.codec import (
    NO_CROSSING,
    NOT_AVAILABLE,
    LaneValues,
    LdwCodec,
    MessagePacker,
    StatusValues,
)
from ldw_demo.e2e import E2EReceiver, E2EStatus
from ldw_demo.rules import SystemState
from ldw_demo.runner import RunResult
from ldw_demo.verify import FrameChecker, check_log

from .conftest import CRC8H2F_CHECK, crc8h2f

DBC_PATH = Path(__file__).resolve().parents[2] / "ldw_demo" / "ldw.dbc"
CYCLE_TIME_MS = 50


def _db() -> cantools.database.can.Database:
    db = cantools.database.load_file(str(DBC_PATH))
    assert isinstance(db, cantools.database.can.Database)
    return db


def _decode(db: cantools.database.can.Database, frame: can.Message) -> dict[str, Any]:
    decoded = db.decode_message(frame.arbitration_id, bytes(frame.data))
    assert isinstance(decoded, dict)
    return decoded


def _data_ids_from_text() -> dict[int, list[int]]:
    text = DBC_PATH.read_text()
    out = {}
    for frame_id, ids in re.findall(r'BA_ "E2E_DataIDList" BO_ (\d+) "([^"]+)"', text):
        out[int(frame_id)] = [int(tok, 16) for tok in ids.split()]
    return out


def _expected_crc(frame: can.Message, data_ids: dict[int, list[int]]) -> int:
    data = bytes(frame.data)
    counter = data[1] & 0x0F
    return crc8h2f(data[1:] + bytes([data_ids[frame.arbitration_id][counter]]))


def test_reference_crc_matches_the_autosar_check_value() -> None:
    assert crc8h2f(b"123456789") == CRC8H2F_CHECK


def test_dbc_messages_cycle_times_and_data_ids() -> None:
    db = _db()
    names = {m.name for m in db.messages}
    assert names == {"LDW_Status", "LDW_LaneLeft", "LDW_LaneRight"}
    ids = _data_ids_from_text()
    for msg in db.messages:
        assert msg.cycle_time == CYCLE_TIME_MS
        assert msg.length == 8
        assert len(ids[msg.frame_id]) == 16
    status = db.get_message_by_name("LDW_Status")
    for signal in ("WarningLeft", "WarningRight", "SystemState", "DLCLeft", "DLCRight",
                   "TLCLeft", "TLCRight", "LateralOffset", "LaneWidth", "QualityLeft",
                   "QualityRight", "CRC", "Counter"):  # fmt: skip
        status.get_signal_by_name(f"LDW_Status_{signal}")
    states = status.get_signal_by_name("LDW_Status_SystemState").choices
    assert states is not None
    assert {str(v) for v in states.values()} == {
        "Off", "Standby", "Active", "Unavailable", "Fault"
    }  # fmt: skip
    # Every data ID used once across the three messages (no masquerading between them).
    all_ids = [i for lst in ids.values() for i in lst]
    assert len(set(all_ids)) == len(all_ids)


def test_every_sent_frame_decodes_and_passes_e2e(
    scenario_run: Callable[[str], RunResult],
) -> None:
    result = scenario_run("smoke")
    log = result.out_dir / "ldw_can.log"
    frames = list(can.LogReader(str(log)))
    n_cycles = len(result.records)
    assert len(frames) == 3 * n_cycles == result.summary["can"]["frames_sent"]
    db = _db()
    ids = _data_ids_from_text()
    counters: dict[int, int] = {}
    for frame in frames:
        decoded = _decode(db, frame)
        assert frame.data[0] == _expected_crc(frame, ids)
        counter = frame.data[1] & 0x0F
        if frame.arbitration_id in counters:
            assert counter == (counters[frame.arbitration_id] + 1) % 16
        counters[frame.arbitration_id] = counter
        if frame.arbitration_id == db.get_message_by_name("LDW_Status").frame_id:
            assert str(decoded["LDW_Status_SystemState"]) in {"Active", "Standby", "Unavailable"}
    # The package's own receiver agrees, frame by frame.
    assert len(check_log(log)) == len(frames)
    # The warning the drive must give is on the bus.
    status_id = db.get_message_by_name("LDW_Status").frame_id
    warned = [
        _decode(db, f)["LDW_Status_WarningRight"] for f in frames if f.arbitration_id == status_id
    ]
    assert any(str(w) == "Warning" for w in warned)


def _sequence(n: int) -> tuple[LdwCodec, list[can.Message]]:
    codec = LdwCodec()
    values = StatusValues(SystemState.ACTIVE, False, True, 3, 2, 0.5, -0.1, None, 0.4, 0.1, 3.6)
    return codec, [codec.status_frame(values) for _ in range(n)]


def test_a_flipped_bit_fails_the_check_in_every_position() -> None:
    codec, frames = _sequence(2)
    good = bytes(frames[1].data)
    for bit in range(64):
        receiver = E2EReceiver(codec.db)
        assert receiver.check(frames[0].arbitration_id, bytes(frames[0].data)).passed
        bad = bytearray(good)
        bad[bit // 8] ^= 1 << (bit % 8)
        status = receiver.check(frames[1].arbitration_id, bytes(bad))
        if bit // 8 == 1 and bit % 8 < 4:
            # A flipped counter bit may also be caught as a sequence error; either way it fails.
            assert not status.passed, bit
        else:
            assert status is E2EStatus.WRONG_CRC, bit


def test_a_repeated_counter_fails() -> None:
    codec, frames = _sequence(3)
    receiver = E2EReceiver(codec.db)
    fid = frames[0].arbitration_id
    assert receiver.check(fid, bytes(frames[0].data)) is E2EStatus.INITIAL
    assert receiver.check(fid, bytes(frames[1].data)) is E2EStatus.OK
    assert receiver.check(fid, bytes(frames[1].data)) is E2EStatus.REPEATED


def test_a_skipped_counter_fails() -> None:
    codec, frames = _sequence(4)
    receiver = E2EReceiver(codec.db)
    fid = frames[0].arbitration_id
    assert receiver.check(fid, bytes(frames[0].data)).passed
    assert receiver.check(fid, bytes(frames[2].data)) is E2EStatus.WRONG_SEQUENCE
    # ... and the sequence goes on from the frame received.
    assert receiver.check(fid, bytes(frames[3].data)) is E2EStatus.OK


def test_the_counter_wraps_after_15() -> None:
    codec, frames = _sequence(40)
    counters = [f.data[1] & 0x0F for f in frames]
    assert counters == [i % 16 for i in range(40)]
    receiver = E2EReceiver(codec.db)
    assert all(receiver.check(f.arbitration_id, bytes(f.data)).passed for f in frames)


def test_the_frame_checker_names_the_bad_frame() -> None:
    codec, frames = _sequence(2)
    check = FrameChecker()
    check(0, frames[0])
    with pytest.raises(AssertionError, match=r"frame 1 .*repeated"):
        check(1, frames[0])
    with pytest.raises(AssertionError, match="not an LDW message"):
        check(2, can.Message(arbitration_id=0x123, data=bytes(8), is_extended_id=False))


def test_signal_values_round_trip_within_resolution_and_saturate() -> None:
    codec = LdwCodec()
    v = StatusValues(SystemState.STANDBY, True, False, 1, 2, 0.473, -3.9, 0.87, 12.0, -0.31, 3.58)
    got = codec.decode(codec.status_frame(v))
    got = {name.removeprefix("LDW_Status_"): value for name, value in got.items()}
    assert str(got["SystemState"]) == "Standby"
    assert str(got["WarningLeft"]) == "Warning" and str(got["WarningRight"]) == "NoWarning"
    assert str(got["QualityLeft"]) == "Low" and str(got["QualityRight"]) == "Medium"
    assert got["DLCLeft"] == pytest.approx(0.47, abs=0.005 + 1e-9)
    assert got["DLCRight"] == pytest.approx(-2.55)  # saturated to the range, not NotAvailable
    assert got["TLCLeft"] == pytest.approx(0.9, abs=0.05 + 1e-9)
    assert str(got["TLCRight"]) == NO_CROSSING  # beyond 3 s
    assert got["LateralOffset"] == pytest.approx(-0.31, abs=0.01 + 1e-9)
    assert got["LaneWidth"] == pytest.approx(3.58, abs=0.0125 + 1e-9)
    lane = codec.decode(codec.lane_frame("left", LaneValues(1.83, -0.012, 1.0 / 600, 3, True, 31)))
    lane = {name.removeprefix("LDW_LaneLeft_"): value for name, value in lane.items()}
    assert lane["C0"] == pytest.approx(1.83, abs=0.0025 + 1e-9)
    assert lane["C1"] == pytest.approx(-0.012, abs=0.000125 + 1e-9)
    assert lane["C2"] == pytest.approx(1.0 / 600, abs=2.5e-6 + 1e-12)
    assert lane["ViewRange"] == 31 and str(lane["Seen"]) == "Detected"
    # the far ends of the ranges stay clear of the reserved raw values
    far = LaneValues(-99.0, -9.0, -1.0, 3, True, 500.0)
    lane = codec.decode(codec.lane_frame("right", far))
    assert lane["LDW_LaneRight_C0"] == pytest.approx(-10.235)
    assert lane["LDW_LaneRight_C1"] == pytest.approx(-0.51175)
    assert lane["LDW_LaneRight_C2"] == pytest.approx(-0.010235)
    assert lane["LDW_LaneRight_ViewRange"] == 126


def _physical_signals(db: cantools.database.can.Database) -> list[tuple[str, str]]:
    """(message, signal) of every signal with a unit: the physical quantities."""
    return [(m.name, s.name) for m in db.messages for s in m.signals if s.unit]


def test_every_physical_signal_reserves_a_not_available_raw_value() -> None:
    db = _db()
    physical = _physical_signals(db)
    assert len(physical) == 6 + 2 * 4  # DLC x2, TLC x2, offset, width; C0, C1, C2, view range
    for message, name in physical:
        sig = db.get_message_by_name(message).get_signal_by_name(name)
        assert name.startswith(message + "_")
        assert sig.choices is not None, name
        raws = [raw for raw, text in sig.choices.items() if str(text) == NOT_AVAILABLE]
        assert len(raws) == 1, name
        # the reserved raw value is outside the physical range the encoder saturates to
        physical_value = raws[0] * sig.scale + sig.offset
        assert not (sig.minimum - 1e-9 <= physical_value <= sig.maximum + 1e-9), name


def test_signal_names_are_unique_across_messages_and_the_bus_type_is_can() -> None:
    db = _db()
    names = [s.name for m in db.messages for s in m.signals]
    assert len(names) == len(set(names))
    assert db.dbc is not None
    assert db.dbc.attributes["BusType"].value == "CAN"


def test_an_unavailable_side_sends_not_available() -> None:
    codec = LdwCodec()
    # the right side unavailable (quality 0) though estimates were given; the left side fine
    v = StatusValues(SystemState.ACTIVE, False, False, 3, 0, 0.4, 0.6, None, 1.2, 0.1, 3.5)
    got = codec.decode(codec.status_frame(v))
    assert got["LDW_Status_DLCLeft"] == pytest.approx(0.4)
    assert str(got["LDW_Status_TLCLeft"]) == NO_CROSSING  # available, not departing
    assert str(got["LDW_Status_DLCRight"]) == NOT_AVAILABLE
    assert str(got["LDW_Status_TLCRight"]) == NOT_AVAILABLE
    assert got["LDW_Status_LaneWidth"] == pytest.approx(3.5)  # one side still seen
    # no lane at all: every estimate NotAvailable
    none = StatusValues(SystemState.UNAVAILABLE, False, False, 0, 0, *[None] * 6)
    got = codec.decode(codec.status_frame(none))
    for short in ("DLCLeft", "DLCRight", "TLCLeft", "TLCRight", "LateralOffset", "LaneWidth"):
        assert str(got[f"LDW_Status_{short}"]) == NOT_AVAILABLE, short
    # a lane message: quality 0 or no estimate gives NotAvailable, whatever the numbers
    for values in (
        LaneValues(1.8, 0.01, 0.001, 0, True, 40.0),
        LaneValues(*[None] * 3, 2, False, None),
    ):
        got = codec.decode(codec.lane_frame("left", values))
        for short in ("C0", "C1", "C2", "ViewRange"):
            assert str(got[f"LDW_LaneLeft_{short}"]) == NOT_AVAILABLE, short
    # raw values, as a receiver without value tables sees them
    frame = codec.lane_frame("left", LaneValues(None, None, None, 0, False, None))
    raw = codec.db.decode_message(
        frame.arbitration_id, bytes(frame.data), decode_choices=False, scaling=False
    )
    assert (raw["LDW_LaneLeft_C0"], raw["LDW_LaneLeft_C1"], raw["LDW_LaneLeft_C2"]) == (-2048,) * 3
    assert raw["LDW_LaneLeft_ViewRange"] == 127


def test_a_plain_cantools_user_checks_e2e_from_the_attributes(
    scenario_run: Callable[[str], RunResult],
) -> None:
    """What docs/LDW.md shows: the E2E parameters read as DBC attributes with cantools alone."""
    from cantools.autosar.end_to_end import compute_profile2_crc

    db = _db()
    frames = list(can.LogReader(str(scenario_run("smoke").out_dir / "ldw_can.log")))
    previous: dict[int, int] = {}
    for frame in frames:
        attrs = db.get_message_by_frame_id(frame.arbitration_id).dbc.attributes
        assert attrs["E2E_Profile"].value == "P02"
        data_ids = [int(tok, 16) for tok in attrs["E2E_DataIDList"].value.split()]
        max_delta = attrs["E2E_MaxDeltaCounter"].value
        data = bytes(frame.data)
        counter = data[1] & 0x0F
        assert data[0] == compute_profile2_crc(data, data_ids[counter])
        if frame.arbitration_id in previous:
            assert 1 <= (counter - previous[frame.arbitration_id]) % 16 <= max_delta
        previous[frame.arbitration_id] = counter


# ---------------------------------------------------------------- the sender's fast paths
# The codec packs with cantools' compiled bit layout and the sender's CRC comes from a table
# taken from cantools; the oracles are cantools' own Message.encode(strict=True) and
# apply_profile2_crc, on random values of every signal.


def _signal_value(sig: Any) -> st.SearchStrategy[Any]:
    """Anything the codec may hand the packer for ``sig``: a number in its range (a float for
    a scaled signal), a value-table name, None where it has NotAvailable."""
    names = [str(text) for text in (sig.choices or {}).values()]
    if sig.conversion.scale == 1 and sig.conversion.offset == 0 and not sig.unit:
        numbers = st.integers(int(sig.minimum), int(sig.maximum))  # enums, flags, CRC, counter
    else:
        numbers = st.floats(sig.minimum, sig.maximum)
    options = [numbers]
    if names:
        options.append(st.sampled_from(names))
    if NOT_AVAILABLE in names:
        options.append(st.none())
    return st.one_of(options)


@st.composite
def _message_values(draw: st.DrawFn) -> tuple[Any, dict[str, Any]]:
    msg = draw(st.sampled_from(LdwCodec().db.messages))
    values = {sig.name: draw(_signal_value(sig)) for sig in msg.signals}
    return msg, values


@settings(max_examples=400, deadline=None)
@given(_message_values())
def test_the_packer_gives_the_bytes_of_cantools_encode(case: tuple[Any, dict[str, Any]]) -> None:
    msg, values = case
    packer = MessagePacker(msg)
    short = {name.removeprefix(msg.name + "_"): value for name, value in values.items()}
    plain = {name: NOT_AVAILABLE if value is None else value for name, value in values.items()}
    assert packer.encode(short) == msg.encode(plain, strict=True)


@settings(max_examples=400, deadline=None)
@given(
    index=st.integers(0, 2),
    payload=st.binary(min_size=8, max_size=8),
)
def test_the_sender_crc_is_cantools_profile2_crc(index: int, payload: bytes) -> None:
    msg = LdwCodec().db.messages[index]
    assert e2e.protect(msg, payload) == bytes(apply_profile2_crc(payload, msg))
    counter = payload[1] & 0x0F
    data_id = msg.autosar.e2e.data_ids[counter]
    assert e2e.profile2_crc(payload[1:], data_id) == compute_profile2_crc(payload, data_id)
    assert e2e.profile2_crc(payload[1:], data_id) == crc8h2f(payload[1:] + bytes([data_id]))


def test_the_sender_crc_has_the_autosar_check_value() -> None:
    assert e2e.profile2_crc(b"12345678", ord("9")) == CRC8H2F_CHECK


def test_the_packer_refuses_what_a_strict_encode_refuses() -> None:
    packer = MessagePacker(LdwCodec().status)
    good = {sig.name.removeprefix("LDW_Status_"): sig.minimum for sig in packer.msg.signals}
    assert packer.encode(good) == packer.msg.encode(
        {sig.name: sig.minimum for sig in packer.msg.signals}, strict=True
    )
    for short, bad in (("SystemState", 5), ("QualityLeft", -1), ("DLCLeft", float("nan"))):
        with pytest.raises(EncodeError):
            packer.encode({**good, short: bad})
    with pytest.raises(EncodeError, match="no value"):
        packer.encode({**good, "TLCLeft": "Soon"})
    with pytest.raises(EncodeError, match="missing"):
        packer.encode({k: v for k, v in good.items() if k != "LaneWidth"})
    with pytest.raises(KeyError, match="NotAvailable"):
        packer.encode({**good, "SystemState": None})


# A message ldw.dbc does not have: Motorola (big-endian) and IEEE float signals.
MIXED_DBC = """VERSION ""

BO_ 100 Mixed: 8 LDW
 SG_ Mixed_Motorola : 7|12@0- (0.5,-3) [-1000|1000] "" CLUSTER
 SG_ Mixed_Intel : 16|9@1+ (0.25,1) [1|128] "" CLUSTER
 SG_ Mixed_Float : 32|32@1- (1,0) [-1e6|1e6] "" CLUSTER

SIG_VALTYPE_ 100 Mixed_Float : 1;
"""


@settings(max_examples=200, deadline=None)
@given(
    motorola=st.floats(-1000.0, 1000.0),
    intel=st.floats(1.0, 128.0),
    value=st.floats(-1e6, 1e6, width=32),
)
def test_the_packer_gives_cantools_bytes_for_other_layouts(
    motorola: float, intel: float, value: float
) -> None:
    db = cantools.database.load_string(MIXED_DBC, database_format="dbc")
    assert isinstance(db, cantools.database.can.Database)
    msg = db.get_message_by_name("Mixed")
    values = {"Motorola": motorola, "Intel": intel, "Float": value}
    assert MessagePacker(msg).encode(values) == msg.encode(
        {f"Mixed_{k}": v for k, v in values.items()}, strict=True
    )


def test_a_protector_is_protect_of_its_message() -> None:
    for msg in LdwCodec().db.messages:
        protector = e2e.Protector(msg)
        for counter in range(16):
            payload = bytes([0, counter, 1, 2, 3, 4, 5, 6])
            assert protector(payload) == bytes(apply_profile2_crc(payload, msg))
