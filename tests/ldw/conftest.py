"""Shared helpers of the LDW tests: running drives on python-can's virtual bus, and oracles.

- ``run_drive`` runs segments through ``ldw_demo.runner.run`` on a virtual bus (no video, no
  plot, no progress bar) into a temporary folder.
- ``scenario_run`` runs a named scenario once per test session and caches the result, since
  several tests judge the same drive.
- The ISO 17361 zone and the AUTOSAR CRC-8H2F are written out here independently of ldw_demo,
  from the standards' numbers, as oracles.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import can
import pytest

from ldw_demo.drive import segments_for
from ldw_demo.rules import RuleConfig
from ldw_demo.runner import RunOptions, RunResult, run
from ldw_demo.sources import InputSegment

# ISO 17361 warning threshold placement zone, passenger cars: the earliest warning
# line is 0.75 m inside the lane boundary up to 0.5 m/s, 1.5 s x rate from 0.5 to 1.0 m/s,
# 1.5 m above; the latest warning line 0.3 m outside.
ISO_LATEST_M = -0.3


def iso_earliest_m(rate: float) -> float:
    if rate <= 0.5:
        return 0.75
    if rate <= 1.0:
        return 1.5 * rate
    return 1.5


# AUTOSAR CRC-8H2F (SWS CRC Library): polynomial 0x2F, initial value 0xFF, final XOR 0xFF,
# check value 0xDF over the ASCII bytes "123456789".
CRC8H2F_POLY = 0x2F
CRC8H2F_INIT = 0xFF
CRC8H2F_XOR = 0xFF
CRC8H2F_CHECK = 0xDF


def crc8h2f(data: bytes) -> int:
    """Bitwise reference CRC-8H2F (the test's own oracle; ldw_demo uses cantools')."""
    crc = CRC8H2F_INIT
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ CRC8H2F_POLY) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ CRC8H2F_XOR


def run_drive(
    segments: Sequence[InputSegment],
    out_dir: Path,
    *,
    bus: can.BusABC | None = None,
    rules: RuleConfig | None = None,
    channel: str = "ldw-test",
) -> RunResult:
    options = RunOptions(
        out_dir=out_dir,
        interface="virtual",
        channel=channel,
        video=False,
        plot=False,
        progress=False,
        rules=rules or RuleConfig(),
    )
    return run(segments, options, bus=bus)


_CACHE: dict[str, RunResult] = {}


@pytest.fixture(scope="session")
def scenario_run(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], RunResult]:
    """``scenario_run(name)``: the named scenario (or "smoke") run once, cached."""

    def get(name: str) -> RunResult:
        if name not in _CACHE:
            out = tmp_path_factory.mktemp(f"ldw-{name}")
            _CACHE[name] = run_drive(segments_for(name), out)
        return _CACHE[name]

    return get
