"""ldw_can.log replays at the DBC's cycle time: a run that is not paced in real time stamps
its frames on the simulated clock, so python-can's ``MessageSync`` reproduces GenMsgCycleTime.

The replay runs on a fake clock (``MessageSync``'s sleeps advance it instead of waiting), so the
test measures when the replay would release each frame without any wall-clock timing.
"""

from __future__ import annotations

from collections.abc import Callable
from types import SimpleNamespace

import can
import can.io.player
import numpy as np
import pytest

from ldw_demo.can_output import SimulatedClock
from ldw_demo.codec import LdwCodec
from ldw_demo.runner import RunResult

FRAMES_PER_CYCLE = 3
# The candump log writes stamps with six decimals (python-can's CanutilsLogWriter): each is
# rounded to half a microsecond, so a difference of two is good to a microsecond, and read back
# as float64 on the Unix epoch (~1.8e9 s) each carries half a spacing (2.4e-7 s) more.
LOG_RESOLUTION_S = 1e-6


class FakeClock:
    """``time.perf_counter`` and ``time.sleep`` for MessageSync: sleeping advances the clock."""

    def __init__(self) -> None:
        self.now = 1000.0

    def perf_counter(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        assert seconds >= 0.0
        self.now += seconds


def test_simulated_clock_counts_cycles() -> None:
    clock = SimulatedClock(0.05, t0=100.0)
    assert clock() == 100.0
    clock.advance()
    clock.advance()
    assert clock() == pytest.approx(100.1)
    with pytest.raises(ValueError, match="cycle time"):
        SimulatedClock(0.0)


def test_log_replays_at_the_dbc_cycle_time(
    scenario_run: Callable[[str], RunResult], monkeypatch: pytest.MonkeyPatch
) -> None:
    result = scenario_run("smoke")
    cycle_s = LdwCodec().cycle_time_s
    frames = list(can.LogReader(str(result.out_dir / "ldw_can.log")))
    assert len(frames) == FRAMES_PER_CYCLE * len(result.records)
    # In the log: the frames of one cycle share a stamp, consecutive cycles one cycle apart.
    stamps = np.array([f.timestamp for f in frames]).reshape(-1, FRAMES_PER_CYCLE)
    tolerance = LOG_RESOLUTION_S + 2.0 * float(np.spacing(stamps.max()))
    assert np.ptp(stamps, axis=1).max() <= tolerance
    np.testing.assert_allclose(np.diff(stamps[:, 0]), cycle_s, atol=tolerance)
    # In a replay: MessageSync releases the cycles one cycle time apart.
    fake = FakeClock()
    monkeypatch.setattr(
        can.io.player, "time", SimpleNamespace(perf_counter=fake.perf_counter, sleep=fake.sleep)
    )
    status_id = LdwCodec().status.frame_id
    released = [
        fake.now
        for msg in can.MessageSync(frames, timestamps=True)
        if msg.arbitration_id == status_id
    ]
    assert len(released) == len(result.records)
    # MessageSync does not sleep for less than its 0.1 ms granularity
    np.testing.assert_allclose(np.diff(released), cycle_s, atol=1e-4)
    assert released[-1] - released[0] == pytest.approx(cycle_s * (len(released) - 1), abs=1e-4)
