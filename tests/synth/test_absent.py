"""``python tools/synth/measure_absent.py``: the lane-absent rule replayed over RONELDv2's output
(docs/EVALUATION.md, "A lane-absent decision").

A coasting ego lane is dropped from the drawing when its side's ego map shows fewer than N
points; a lane seen in the frame, or one whose map still shows something, is kept; N = 0 is
RONELDv2 itself. The sample's figures are those of the docs.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pyroneld._core", reason="the compiled tracker extension is not built")

from synth.measure_absent import RULES, drawn_ego, main, run_sample  # noqa: E402

from pyroneld import Tracker, TrackerConfig  # noqa: E402

H, W = 120, 300


def _maps(left: bool, right: bool, speck: bool = False) -> np.ndarray:
    maps = np.zeros((4, H, W), np.uint8)
    rows = np.arange(40, H)
    for k, x0, slope, on in ((1, 120, -0.6, left), (2, 180, 0.6, right)):
        if on:
            cols = np.round(x0 + slope * (rows - (H - 1))).astype(int)
            for d in (-1, 0, 1):
                maps[k, rows, cols + d] = 250 if d == 0 else 180
    if speck:
        maps[1, 60, 10] = 250  # one bright point on the ego-left map: not empty
    return maps


def _coasting_left(speck: bool):
    config = TrackerConfig.preset("roneldv2")
    tracker = Tracker(config=config)
    for _ in range(3):
        tracker.update(_maps(True, True))
    res = tracker.update(_maps(False, True, speck))
    return config, res


def test_a_coasting_lane_over_an_empty_map_is_not_drawn() -> None:
    config, res = _coasting_left(speck=False)
    assert res.left is not None and not res.left.seen and res.right.seen
    assert res.n_points[1] == 0
    assert len(drawn_ego(res, config, 0)) == 2  # RONELDv2 draws it
    assert len(drawn_ego(res, config, 1)) == 1  # the seen right lane stays
    np.testing.assert_array_equal(drawn_ego(res, config, 1)[0], res.right.polyline())


def test_a_map_that_shows_something_keeps_the_coasting_lane_under_n_1_only() -> None:
    config, res = _coasting_left(speck=True)
    assert not res.left.seen and 1 <= res.n_points[1] < 4
    assert len(drawn_ego(res, config, 1)) == 2
    assert len(drawn_ego(res, config, 4)) == 1


def test_the_rules_start_with_roneldv2_itself() -> None:
    assert RULES[0] == ("RONELDv2", 0)
    assert [n for _, n in RULES] == sorted(n for _, n in RULES)


@pytest.mark.sample
def test_the_sample_figures_are_the_documented_ones(sample_dir) -> None:
    rows = run_sample(sample_dir)
    assert rows[2].endswith("| 0.899 (151 / 29 / 5) |")  # RONELDv2
    assert rows[3].endswith("| 0.910 (151 / 25 / 5) |")  # N = 1
    assert rows[4].endswith("| 0.918 (151 / 22 / 5) |")  # N = 4


def test_bad_arguments_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(["synth", "no_such_scenario"])
    assert exit_.value.code == 2
    assert "unknown scenarios" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["sample", "/no/such/clip"])
