"""``pyroneld eval`` end to end on hand-made clips: the table, CSV, JSON and plots.

The expected figures are worked out by hand in conftest.py (STANDARD_TRUTH): every method
finds both ego lanes in every frame, 3 of the 4 truth lanes are hit, 6 lanes predicted.
"""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import cv2
import numpy as np
import pytest

from pyroneld.cli import main

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
METHODS = ("original", "roneld", "roneldv2")
THRESHOLDS = ("0.3", "0.4", "0.5")


def _run_eval(data: Path, out: Path, *extra: str) -> dict:
    status = main(["eval", str(data), "--out", str(out), "--no-progress", *extra])
    assert status == 0
    return json.loads((out / "results.json").read_text())


def _by_label(results: dict) -> dict[str, dict]:
    return {entry["label"]: entry for entry in results["methods"]}


def _assert_png(path: Path) -> None:
    assert path.read_bytes()[:8] == PNG_SIGNATURE, path
    image = cv2.imread(str(path))
    assert image is not None and image.shape[0] > 100 and image.shape[1] > 100


def test_eval_table_matches_the_hand_computed_figures(
    tmp_path: Path, make_clip, kit: ModuleType, capsys: pytest.CaptureFixture[str]
) -> None:
    clip = make_clip(tmp_path / "data" / "clip")
    results = _run_eval(clip.parent, tmp_path / "out", "--jobs", "1")
    expected = kit.STANDARD
    accuracy = expected["tp"] / expected["truth"]  # 0.75
    precision = expected["tp"] / expected["predicted"]  # 0.5
    rows = _by_label(results)
    assert list(rows) == list(METHODS)
    for label in METHODS:
        row = rows[label]
        assert row["accuracy"] == {t: pytest.approx(accuracy) for t in THRESHOLDS}, label
        assert row["precision"] == {t: pytest.approx(precision) for t in THRESHOLDS}, label
        assert row["truth_lanes"] == expected["truth"]
        assert row["predicted_lanes"] == expected["predicted"]
        assert row["frames_scored"] == expected["scored"]
        assert row["frames_no_truth"] == expected["no_truth"]
        assert row["accuracy_curve"] == [pytest.approx(accuracy)] * 21
    assert results["frames"] == {"total": 4, "processed": 4, "no_ground_truth": 1, "bad_file": 0}
    assert results["issues"] == []

    printed = capsys.readouterr().out
    for label in METHODS:
        line = next(x for x in printed.splitlines() if x.split()[0] == label)
        assert line.split()[1:7] == ["0.750"] * 3 + ["0.500"] * 3
    assert "1 without ground truth" in printed and "0 skipped for a bad file" in printed

    with (tmp_path / "out" / "results.csv").open(newline="") as handle:
        table = list(csv.DictReader(handle))
    assert [r["method"] for r in table] == list(METHODS)
    for r in table:
        assert float(r["accuracy@0.5"]) == pytest.approx(accuracy)
        assert float(r["precision@0.3"]) == pytest.approx(precision)
        assert (r["frames_no_truth"], r["frames_bad_file"]) == ("1", "0")
    _assert_png(tmp_path / "out" / "accuracy.png")


def test_a_lane_missing_from_the_maps_is_a_miss_for_every_method(
    tmp_path: Path, kit: ModuleType
) -> None:
    # only the ego-left ridge: every method predicts 1 lane, truth has 2 -> 1 TP of 2
    clip = tmp_path / "data" / "clip"
    kit.write_frame(clip, "00000", kit.ridge_maps((kit.LEFT, None)), [kit.LEFT, kit.RIGHT])
    rows = _by_label(_run_eval(clip.parent, tmp_path / "out"))
    for label in METHODS:
        assert rows[label]["accuracy"]["0.5"] == pytest.approx(0.5), label
        assert rows[label]["precision"]["0.5"] == pytest.approx(1.0), label
        assert rows[label]["predicted_lanes"] == 1


def test_ablations_give_one_row_and_one_plot_each(
    tmp_path: Path, make_clip, kit: ModuleType
) -> None:
    clip = make_clip(tmp_path / "data" / "clip")
    out = tmp_path / "out"
    results = _run_eval(
        clip.parent, out, "--methods", "roneldv2", "--ablate", "merge=off,on",
        "--ablate", "alpha=0.25,1", "--ablate", "match_sigma=1,3",
    )  # fmt: skip
    rows = _by_label(results)
    assert list(rows) == [
        "roneldv2",
        "roneldv2 merge=off",
        "roneldv2 merge=on",
        "roneldv2 alpha=0.25",
        "roneldv2 alpha=1",
        "roneldv2 match_sigma=1",
        "roneldv2 match_sigma=3",
    ]
    assert rows["roneldv2 merge=off"]["knobs"] == {"use_merge": False}
    assert rows["roneldv2 alpha=1"]["knobs"] == {"alpha": 1.0}
    # a static, clean road: every variant finds both lanes, so the hand-computed table holds
    accuracy = kit.STANDARD["tp"] / kit.STANDARD["truth"]
    for label, row in rows.items():
        assert row["accuracy"]["0.5"] == pytest.approx(accuracy), label
    for name in ("accuracy.png", "accuracy_merge.png", "accuracy_alpha.png"):
        _assert_png(out / name)
    _assert_png(out / "accuracy_match_sigma.png")


def test_two_jobs_give_the_same_numbers_as_one(tmp_path: Path, make_clip, kit: ModuleType) -> None:
    data = tmp_path / "data"
    make_clip(data / "a")
    b = make_clip(data / "b", truth={"00000": [kit.LEFT, kit.RIGHT]})  # 2 truth lanes, 2 TP
    kit.write_frame(b, "00001", kit.ridge_maps(), [kit.LEFT])
    (b / "00001_2_avg.png").write_bytes(b"not a png")  # reported from the worker
    one = _run_eval(data, tmp_path / "one", "--jobs", "1", "--ablate", "merge=off")
    two = _run_eval(data, tmp_path / "two", "--jobs", "2", "--ablate", "merge=off")
    assert one["methods"] == two["methods"]
    assert (
        one["frames"]
        == two["frames"]
        == {
            "total": 6,
            "processed": 5,
            "no_ground_truth": 1,
            "bad_file": 1,
        }
    )
    assert (
        one["issues"]
        == two["issues"]
        == [f"{b / '00001_2_avg.png'}: cannot decode the probability map (corrupt or not a PNG)"]
    )
    # the two clips merged: truth 4 + 2, true positives 3 + 2, predictions 6 + 2
    for row in one["methods"]:
        assert row["accuracy"]["0.4"] == pytest.approx(5 / 6)
        assert row["precision"]["0.4"] == pytest.approx(5 / 8)
    assert one["clips"] == two["clips"] == [str(data / "a"), str(b)]


def test_the_module_runs_as_a_subprocess(tmp_path: Path, make_clip) -> None:
    # cwd=tmp_path: the source tree must not shadow the installed package
    clip = make_clip(tmp_path / "data" / "clip")
    done = subprocess.run(
        [sys.executable, "-m", "pyroneld", "eval", str(clip.parent), "--out", "res",
         "--jobs", "2", "--no-progress"],
        cwd=tmp_path, capture_output=True, text=True, timeout=300, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    results = json.loads((tmp_path / "res" / "results.json").read_text())
    assert [m["label"] for m in results["methods"]] == list(METHODS)
    assert results["methods"][2]["accuracy"]["0.3"] == pytest.approx(0.75)
    assert "roneldv2" in done.stdout


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--methods", "original,magic"], "unknown method 'magic'"),
        (["--ablate", "alpha"], "expected KNOB=VALUE"),
        (["--ablate", "speed=1,2"], "unknown knob 'speed'"),
        (["--ablate", "alpha=2"], "alpha=2.0"),
        (["--ablate", "merge=maybe"], "'maybe' is not a boolean"),
        (["--ablate", "match_sigma=x"], "'x' is not a number"),
        (["--jobs", "0"], "must be at least 1"),
    ],
)
def test_usage_errors_exit_2_with_a_clear_message(
    tmp_path: Path, make_clip, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    clip = make_clip(tmp_path / "clip")
    assert main(["eval", str(clip), "--out", str(tmp_path / "out"), *args]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_a_missing_data_dir_is_a_usage_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["eval", str(tmp_path / "nowhere")]) == 2
    assert f"{tmp_path / 'nowhere'}: no such directory" in capsys.readouterr().err


def test_a_data_dir_without_clips_processes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "empty").mkdir()
    assert main(["eval", str(tmp_path / "empty"), "--out", str(tmp_path / "o")]) == 1
    assert "no clip" in capsys.readouterr().err


def test_no_subcommand_is_a_usage_error_and_help_is_not(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main([]) == 2
    assert main(["--help"]) == 0
    assert "track" in capsys.readouterr().out
    np.testing.assert_equal(main(["eval", "--help"]), 0)
