"""The frame interval the LDW runs at, and time constants turned into frame counts for it.

The LDW's timeouts and confirmations are defined in seconds and, where a count of frames is
needed, converted for the frame interval actually observed: a 20 frames/s camera, a 10 Hz
network, or a CULane clip at one frame a second. :class:`FrameClock` follows the interval from
the frames' time stamps; :func:`frames_for` rounds a duration to frames with a floor (a single
frame never confirms anything).
"""

from __future__ import annotations

from dataclasses import dataclass

# Interval assumed before two frames have been seen (s): the DBC's 50 ms cycle, 20 frames/s.
NOMINAL_FRAME_INTERVAL_S = 0.05
# Intervals the LDW is specified for (s): 30 frames/s to one frame a second. Longer gaps (a
# dropped stretch of frames) do not change the interval the counts are taken for.
FRAME_INTERVAL_RANGE_S = (1.0 / 30.0, 1.0)


def frames_for(seconds: float, interval: float, minimum: int) -> int:
    """Frames that span ``seconds`` at ``interval`` s per frame, at least ``minimum``."""
    return max(minimum, int(round(seconds / interval)))


@dataclass
class FrameClock:
    """The frame interval (s) from successive time stamps; :meth:`tick` once per frame."""

    interval: float = NOMINAL_FRAME_INTERVAL_S
    t_last: float | None = None

    def reset(self) -> None:
        self.interval = NOMINAL_FRAME_INTERVAL_S
        self.t_last = None

    def tick(self, t: float) -> float:
        """Take frame time ``t`` (s); returns the time since the previous frame (0 for the
        first). The interval follows each step within FRAME_INTERVAL_RANGE_S."""
        dt = 0.0 if self.t_last is None else max(t - self.t_last, 0.0)
        self.t_last = t
        lo, hi = FRAME_INTERVAL_RANGE_S
        if dt > 0.0:
            self.interval = min(max(dt, lo), hi)
        return dt
