"""The compiled lane filter (ldw_demo._lane_filter) against its Python reference, to the bit.

Oracle: ldw_demo.motion.LaneFilter, whose behaviour tests/ldw/test_motion.py and
test_real_data_rules.py check. Fed the same frames, the compiled filter must return the same
LaneState (every float by its bits) or None after every frame, and keep the same state (x, P,
started, lane index, heading): over random marking sequences built to start, restart, coast,
change lanes, gate outliers and disagree, at 1-30 frames/s and with time stamps that repeat or
go back, and over the tracker's markings of real drives.
"""

from __future__ import annotations

import math
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ldw_demo.geometry import MarkingFit
from ldw_demo.motion import LaneFilter, compiled_lane_filter

TRACK = 1.755


def _bits(value: Any) -> Any:
    """A value with every float by its bits (-0.0 and 0.0 differ; NaNs compare equal)."""
    if isinstance(value, float):
        return value.hex()
    if isinstance(value, tuple | list):
        return tuple(_bits(v) for v in value)
    return value


def _state(f: Any) -> Any:
    if isinstance(f, LaneFilter):
        return _bits((f.x, f.p, f.started, f.lane_shift, f.heading))
    return _bits((f.x_state, f.p_state, f.started, f.lane_shift, f.heading))


Frame = tuple[float, MarkingFit | None, MarkingFit | None, float | None]


def _same(frames: list[Frame], track: float = TRACK, marking: float = 0.15) -> int:
    """Run both filters over ``frames``; the number of frames with a LaneState."""
    ref, fast = LaneFilter(track, marking), compiled_lane_filter(track, marking)
    states = 0
    for k, (t, left, right, speed) in enumerate(frames):
        try:
            want = _bits(ref.update(t, left, right, speed))
        except (ValueError, OverflowError, ZeroDivisionError) as error:
            with pytest.raises(type(error)):
                fast.update(t, left, right, speed)
            return states
        got = _bits(fast.update(t, left, right, speed))
        assert got == want, f"frame {k}"
        assert _state(fast) == _state(ref), f"frame {k}"
        states += want is not None
    return states


def _marking(distance: float, heading: float, seen: bool = True) -> MarkingFit:
    return MarkingFit(
        distance * math.hypot(1.0, math.tan(heading)),
        math.tan(heading),
        0.0,
        2.0,
        30.0,
        8,
        0.0,
        seen,
    )


@st.composite
def _drives(draw: st.DrawFn) -> list[Frame]:
    """A drive: a lane of some width, the vehicle drifting and changing lanes, markings missed,
    carried, jumping, askew or replaced by clutter; frame intervals of 1-30 frames/s with some
    repeated or backwards stamps; the speed known, low or missing."""
    n = draw(st.integers(1, 120))
    width = draw(st.floats(2.3, 5.3))
    rate = draw(st.floats(-1.2, 1.2))
    dt = draw(st.sampled_from([1.0 / 30.0, 0.05, 0.1, 0.2, 1.0]))
    speed = draw(st.sampled_from([None, 0.5, 13.9, 27.8]))
    jitter = st.floats(-0.4, 0.4)
    frames: list[Frame] = []
    t, offset = draw(st.floats(0.0, 100.0)), draw(st.floats(-1.0, 1.0))
    for _ in range(n):
        step = draw(st.sampled_from([dt, dt, dt, dt, 0.0, -dt, 2.5 * dt]))
        t += step
        offset += rate * max(step, 0.0)
        if offset > width / 2.0:  # over the left marking: the next lane
            offset -= width
        elif offset < -width / 2.0:
            offset += width
        heading = math.asin(max(-1.0, min(1.0, rate / speed))) if speed else 0.0
        sides = []
        for sign in (1.0, -1.0):
            kind = draw(st.sampled_from(["good", "good", "good", "none", "carried", "odd"]))
            distance = sign * width / 2.0 - offset
            if kind == "none":
                sides.append(None)
                continue
            if kind == "odd":  # a jump, a far line, clutter, or a marking askew
                distance += draw(st.sampled_from([0.0, width, -width])) + draw(jitter)
                heading_k = -heading + draw(st.floats(-0.08, 0.08))
            else:
                distance += draw(st.floats(-0.02, 0.02))
                heading_k = -heading + draw(st.floats(-0.005, 0.005))
            sides.append(_marking(distance, heading_k, seen=kind != "carried"))
        frames.append((t, sides[0], sides[1], speed))
    return frames


@settings(max_examples=400, deadline=None)
@given(_drives(), st.sampled_from([TRACK, 1.5, 2.1]), st.sampled_from([0.15, 0.1, 0.3]))
def test_the_compiled_filter_is_the_reference_to_the_bit(
    frames: list[Frame], track: float, marking: float
) -> None:
    _same(frames, track, marking)


def test_a_steady_lane_starts_and_gives_states() -> None:
    frames: list[Frame] = [
        (0.05 * k, _marking(1.8, 0.0), _marking(-1.8, 0.0), 27.8) for k in range(40)
    ]
    assert _same(frames) > 30


def test_reset_forgets_the_lane_as_the_reference() -> None:
    ref, fast = LaneFilter(TRACK), compiled_lane_filter(TRACK)
    for f in (ref, fast):
        for k in range(20):
            f.update(0.05 * k, _marking(1.8, 0.0), _marking(-1.8, 0.0), 27.8)
        f.reset()
    assert _state(fast) == _state(ref)
    for k in range(20):
        t = 5.0 + 0.05 * k
        a = ref.update(t, _marking(1.7, 0.01), _marking(-1.9, 0.01), None)
        b = fast.update(t, _marking(1.7, 0.01), _marking(-1.9, 0.01), None)
        assert _bits(a) == _bits(b)


@pytest.mark.parametrize(
    ("scenario", "seed"),
    [
        ("smoke", 0),
        ("smoke", 4),
        # the default drive at seed 1: a frame where the C compiler's pow(x, 2.0) -> x * x
        # (a builtin, now off) rounded one covariance element a bit off the C library's pow
        pytest.param(None, 1, marks=pytest.mark.slow),
    ],
)
def test_the_markings_of_a_drive_filter_as_the_reference(scenario: str | None, seed: int) -> None:
    """Real tracker output: the drive's gated markings, frame by frame, segment by segment."""
    from ldw_demo.drive import segments_for
    from ldw_demo.pipeline import LdwPipeline

    class Recorder:
        def __init__(self) -> None:
            self.frames: list[Frame] = []

        def update(self, t: float, left: Any, right: Any, speed: Any) -> None:
            self.frames.append((t, left, right, speed))

        def reset(self) -> None: ...

    segments = segments_for(scenario, seed)
    pipeline = LdwPipeline(segments[0].calibration)
    states = 0
    for segment in segments:
        pipeline.reset(segment.calibration)
        recorder = Recorder()
        pipeline.filter = recorder
        for frame in segment.frames(False):
            pipeline.step(frame)
        cal = segment.calibration
        states += _same(recorder.frames, cal.track_width, cal.marking_width)
    assert states > 50
