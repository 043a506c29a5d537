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

from ldw_demo.codec import NO_CROSSING, LaneValues, LdwCodec, StatusValues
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
                   "QualityRight", "LDW_Status_CRC", "LDW_Status_Counter"):  # fmt: skip
        status.get_signal_by_name(signal)
    states = status.get_signal_by_name("SystemState").choices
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
            assert str(decoded["SystemState"]) in {"Active", "Standby", "Unavailable"}
    # The package's own receiver agrees, frame by frame.
    assert len(check_log(log)) == len(frames)
    # The warning the drive must give is on the bus.
    status_id = db.get_message_by_name("LDW_Status").frame_id
    warned = [_decode(db, f)["WarningRight"] for f in frames if f.arbitration_id == status_id]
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
    v = StatusValues(SystemState.STANDBY, True, False, 1, 0, 0.473, -3.9, 0.87, 12.0, -0.31, 3.58)
    got = codec.decode(codec.status_frame(v))
    assert str(got["SystemState"]) == "Standby"
    assert str(got["WarningLeft"]) == "Warning" and str(got["WarningRight"]) == "NoWarning"
    assert str(got["QualityLeft"]) == "Low" and str(got["QualityRight"]) == "Unavailable"
    assert got["DLCLeft"] == pytest.approx(0.47, abs=0.005 + 1e-9)
    assert got["DLCRight"] == pytest.approx(-2.56)  # saturated to the signal range
    assert got["TLCLeft"] == pytest.approx(0.9, abs=0.05 + 1e-9)
    assert str(got["TLCRight"]) == NO_CROSSING  # beyond 3 s
    assert got["LateralOffset"] == pytest.approx(-0.31, abs=0.01 + 1e-9)
    assert got["LaneWidth"] == pytest.approx(3.58, abs=0.0125 + 1e-9)
    lane = codec.decode(codec.lane_frame("left", LaneValues(1.83, -0.012, 1.0 / 600, 3, True, 31)))
    assert lane["C0"] == pytest.approx(1.83, abs=0.0025 + 1e-9)
    assert lane["C1"] == pytest.approx(-0.012, abs=0.000125 + 1e-9)
    assert lane["C2"] == pytest.approx(1.0 / 600, abs=2.5e-6 + 1e-12)
    assert lane["ViewRange"] == 31 and str(lane["Seen"]) == "Detected"
