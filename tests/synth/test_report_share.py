"""``python tools/synth/measure_report_share.py``: the all-lanes report share judged on a drive
whose truth holds every lane (docs/ALGORITHM.md section 6).

On the `noisy` scenario (seed 0, maps in, every 10th frame scored) the library's own lanes are
the replay at the library's share, count for count; with them tracking beats the raw network
output on CULane F1 of all lanes; and the share the library had before (0.1) leaves out the far
lanes, so its recall falls to about the ego pair's half of the truth.
"""

from __future__ import annotations

import pytest

pytest.importorskip("pyroneld._core", reason="the compiled tracker extension is not built")

from synth.measure_report_share import (  # noqa: E402
    COLUMNS,
    ShareRun,
    main,
    run_share_scenario,
    share_table,
)

from pyroneld._core import REPORT_WEIGHT_SHARE  # noqa: E402

LIBRARY_SHARE = f"share {REPORT_WEIGHT_SHARE:g}"


@pytest.fixture(scope="module")
def noisy() -> ShareRun:
    return run_share_scenario("noisy", seed=0)


def _counts(run: ShareRun, column: str) -> tuple[int, int, int]:
    f1 = run.f1[column]
    return f1.tp, f1.fp, f1.fn


@pytest.mark.slow
def test_the_replay_at_the_library_share_is_the_library(noisy: ShareRun) -> None:
    assert LIBRARY_SHARE in COLUMNS
    assert _counts(noisy, "library") == _counts(noisy, LIBRARY_SHARE)
    assert noisy.f1["library"].num_frames > 40


@pytest.mark.slow
def test_tracking_beats_the_raw_output_on_full_truth(noisy: ShareRun) -> None:
    assert noisy.f1["library"].f1 > noisy.f1["raw"].f1 + 0.05
    assert noisy.f1["library"].precision > noisy.f1["raw"].precision


@pytest.mark.slow
def test_the_earlier_share_left_out_the_far_lanes(noisy: ShareRun) -> None:
    before, now = noisy.f1["share 0.1"], noisy.f1["library"]
    assert before.recall < now.recall - 0.2
    assert before.recall < 0.55  # the ego pair is half of the four slots' truth
    assert before.f1 < noisy.f1["raw"].f1


@pytest.mark.slow
def test_the_table_has_one_row_per_family(noisy: ShareRun) -> None:
    table = share_table([noisy])
    assert table[0].startswith("| family (scenarios, frames scored) | raw | library |")
    assert len(table) == 3 and table[2].startswith("| noisy (1, ")


def test_bad_arguments_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(["no_such_scenario"])
    assert exit_.value.code == 2
    assert "unknown scenarios" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["--seeds", "0"])
