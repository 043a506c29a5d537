"""``python tools/synth/evaluate.py --ablate``: RONELDv2 variants scored beside the methods.

The oracle for a variant that changes nothing is the plain RONELDv2 run of the same drive; a
variant that changes the weighting must change what is scored; bad ablations are refused with
the message of ``pyroneld eval``'s parser.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pyroneld._core", reason="the compiled tracker extension is not built")

from synth.evaluate import main, run  # noqa: E402

from pyroneld.methods import parse_ablation  # noqa: E402
from pyroneld.metrics import REPORT_THRESHOLDS  # noqa: E402
from pyroneld.synth import make_scenario  # noqa: E402

pytestmark = pytest.mark.slow


def test_a_variant_is_scored_under_its_label_with_its_own_tracker() -> None:
    # alpha=0.5 is RONELDv2's default: the same tracker. Linear weights are RONELD's: a
    # different one, which on this drive keeps different lines.
    same, linear = parse_ablation("alpha=0.5")[0], parse_ablation("weighting=linear")[0]
    r = run(make_scenario("noisy", seed=0), methods=("roneldv2",), variants=(same, linear))
    assert set(r.metrics) == {"roneldv2", same.label, linear.label}
    for t in REPORT_THRESHOLDS:
        assert r.metrics[same.label].true_positives(t) == r.metrics["roneldv2"].true_positives(t)
    np.testing.assert_array_equal(r.side_iou[same.label], r.side_iou["roneldv2"])
    assert not np.array_equal(r.side_iou[linear.label], r.side_iou["roneldv2"])


def test_a_duplicate_variant_is_refused() -> None:
    v = parse_ablation("merge=off")[0]
    with pytest.raises(ValueError, match="duplicate"):
        run(make_scenario("lane_keeping"), methods=("roneldv2",), variants=(v, v))


@pytest.mark.parametrize(
    ("arg", "message"),
    [("nosuchknob=1", "unknown knob 'nosuchknob'"), ("alpha=high", "not a number")],
)
def test_a_bad_ablation_exits_with_the_parsers_message(
    arg: str, message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["--ablate", arg, "noisy"])
    assert stop.value.code == 2
    assert message in capsys.readouterr().err
