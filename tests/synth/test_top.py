"""``python tools/synth/measure_top.py``: a top row tracked per track, replayed over RONELDv2's
output (docs/EVALUATION.md, "A top row tracked per track").

The replay's "own top" must draw what the library's ``use_own_top`` knob draws (so the other
rules are measured against the same reference), a tracked row never draws a lane past
RONELDv2's shared top, and the row rules do the arithmetic they are named for.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pyroneld._core", reason="the compiled tracker extension is not built")

from synth.measure_top import RULES, TopReplay, _ewma, _rise_at_once, cut_at, own_top  # noqa: E402

from pyroneld import Tracker, TrackerConfig  # noqa: E402
from pyroneld.synth import make_scenario  # noqa: E402

FRAMES = 40


def test_the_replayed_own_top_is_the_librarys_use_own_top() -> None:
    sc = make_scenario("noisy", seed=0)
    shared = Tracker(config=TrackerConfig.preset("roneldv2"))
    own = Tracker(config=TrackerConfig.preset("roneldv2").replace(use_own_top=True))
    replay = TopReplay(dict(RULES)["own top"])
    compared = 0
    for k, fr in enumerate(sc.frames()):
        if k == FRAMES:
            break
        a, b = shared.update(fr.maps), own.update(fr.maps)
        drawn = replay.drawn(a)
        library = [lane for lane in (b.left, b.right) if lane is not None]
        assert len(drawn) == len(library)
        for line, lane in zip(drawn, library, strict=True):
            if lane.drawn_as_curve:
                continue
            assert line[-1, 1] == pytest.approx(lane.top_y, abs=1e-4)
            np.testing.assert_allclose(line[-1], lane.polyline()[-1], atol=2e-3)
            compared += 1
    assert compared >= FRAMES  # straight ego lanes were compared in most frames


def test_a_tracked_row_never_draws_past_the_shared_top() -> None:
    sc = make_scenario("lane_keeping", seed=0)
    tracker = Tracker(config=TrackerConfig.preset("roneldv2"))
    fr = next(iter(sc.frames()))
    res = tracker.update(fr.maps)
    lane = res.left
    assert lane is not None and not lane.drawn_as_curve
    line = np.asarray(lane.polyline(), dtype=np.float64)
    np.testing.assert_array_equal(cut_at(lane, lane.top_y - 50.0), line)  # higher: unchanged
    lower = lane.top_y + 0.5 * (lane.bottom_y - lane.top_y)
    cut = cut_at(lane, lower)
    assert cut[-1, 1] == lower and np.all(cut[:, 1] >= lower)
    assert cut[-1, 0] == pytest.approx(float(lane.x_at(lower)))
    assert own_top(lane) == pytest.approx(float(np.min(lane.points[:, 1])))


def test_the_row_rules_arithmetic() -> None:
    ewma = _ewma(0.25)
    assert ewma(None, 40.0) == 40.0  # a new track starts at its own top
    assert ewma(40.0, 80.0) == pytest.approx(50.0)
    rise = _rise_at_once(2.0)
    assert rise(None, 40.0) == 40.0
    assert rise(40.0, 30.0) == 30.0  # a top that reaches further is followed at once
    assert rise(40.0, 80.0) == 42.0  # one that recedes, by at most 2 rows a frame
