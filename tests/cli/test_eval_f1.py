"""``pyroneld eval --metric``: CULane F1 next to the active-lane tables, on hand-made clips.

The standard clip (conftest.py) scored with CULane's F1 (all lanes, image pixels): every
method predicts both ego lanes in every frame; frame 00000 hits both truths (2 TP), 00010
hits one, misses the far truth and draws a lane with no truth (1 TP, 1 FN, 1 FP), 00030 has
empty truth (2 FP), 00020 has none (not scored): TP 3, FP 3, FN 1, precision 0.5, recall
0.75, F1 0.6.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path
from types import ModuleType

import pytest

from pyroneld.cli import main

METHODS = ("original", "roneld", "roneldv2")


def _eval(data: Path, out: Path, *extra: str) -> dict:
    status = main(["eval", str(data), "--out", str(out), "--no-progress", "--jobs", "1", *extra])
    assert status == 0
    return json.loads((out / "results.json").read_text())


def _csv(out: Path) -> list[dict[str, str]]:
    with (out / "results.csv").open(newline="") as handle:
        return list(csv.DictReader(handle))


def test_both_metrics_give_both_tables_and_both_in_the_files(
    tmp_path: Path, make_clip, capsys: pytest.CaptureFixture[str]
) -> None:
    clip = make_clip(tmp_path / "data" / "clip")
    results = _eval(clip.parent, tmp_path / "out", "--metric", "active,culane-f1")
    assert results["metrics"] == ["active", "culane-f1"]
    assert results["culane_f1_settings"] == {
        "width": 30,
        "iou_threshold": 0.5,
        "image_size": [1640, 590],
    }
    for entry in results["methods"]:
        assert entry["accuracy"]["0.5"] == pytest.approx(0.75)
        f1 = entry["culane_f1"]
        assert (f1["tp"], f1["fp"], f1["fn"]) == (3, 3, 1), entry["label"]
        assert f1["precision"] == pytest.approx(0.5)
        assert f1["recall"] == pytest.approx(0.75)
        assert f1["f1"] == pytest.approx(0.6)
        assert (f1["frames_scored"], f1["frames_no_truth"]) == (3, 1)

    printed = capsys.readouterr().out
    assert "acc@0.5" in printed and "CULane F1" in printed
    f1_rows = printed.split("CULane F1")[1].splitlines()
    for label in METHODS:
        line = next(x for x in f1_rows if x.split() and x.split()[0] == label)
        assert line.split()[1:] == ["0.600", "0.500", "0.750", "3", "3", "1"]

    rows = _csv(tmp_path / "out")
    assert [r["method"] for r in rows] == list(METHODS)
    for r in rows:
        assert float(r["accuracy@0.5"]) == pytest.approx(0.75)
        assert float(r["culane_f1"]) == pytest.approx(0.6)
        assert (r["culane_tp"], r["culane_fp"], r["culane_fn"]) == ("3", "3", "1")
    assert (tmp_path / "out" / "accuracy.png").is_file()


def test_the_default_run_is_unchanged_by_the_new_metric(tmp_path: Path, make_clip) -> None:
    clip = make_clip(tmp_path / "data" / "clip")
    default = _eval(clip.parent, tmp_path / "a")
    both = _eval(clip.parent, tmp_path / "b", "--metric", "active,culane-f1")
    assert "metrics" not in default and "culane_f1_settings" not in default
    assert all("culane_f1" not in entry for entry in default["methods"])
    assert not any(key.startswith("culane") for key in _csv(tmp_path / "a")[0])
    for plain, extended in zip(default["methods"], both["methods"], strict=True):
        extended = {key: value for key, value in extended.items() if key != "culane_f1"}
        assert plain == extended


def test_f1_alone_leaves_the_active_lane_outputs_out(
    tmp_path: Path, make_clip, capsys: pytest.CaptureFixture[str]
) -> None:
    clip = make_clip(tmp_path / "data" / "clip")
    results = _eval(clip.parent, tmp_path / "out", "--metric", "culane-f1")
    assert results["metrics"] == ["culane-f1"]
    assert all("accuracy" not in entry for entry in results["methods"])
    assert all(entry["culane_f1"]["tp"] == 3 for entry in results["methods"])
    assert "acc@0.5" not in capsys.readouterr().out
    assert not any(key.startswith("accuracy") for key in _csv(tmp_path / "out")[0])
    assert not (tmp_path / "out" / "accuracy.png").exists()


def test_the_raw_output_reads_every_map_with_its_flag_set(tmp_path: Path, kit: ModuleType) -> None:
    # a third lane on map 4 (far-right), flagged, and in the truth: the raw output (which
    # reads every flagged map) finds it where its flag is set; the trackers report every
    # lane they track (maps-in reads all K maps), in both frames
    maps = kit.ridge_maps()
    maps[3] = kit.ridge_maps((kit.FAR, None))[1]
    clip = tmp_path / "data" / "clip"
    truth = [kit.LEFT, kit.RIGHT, kit.FAR]
    kit.write_frame(clip, "00000", maps, truth, exist="0 1 1 1\n")
    kit.write_frame(clip, "00010", maps, truth, exist="0 1 1 0\n")  # flag off: not read
    results = _eval(clip.parent, tmp_path / "out", "--metric", "active,culane-f1")
    scores = {e["label"]: e["culane_f1"] for e in results["methods"]}
    assert (scores["original"]["tp"], scores["original"]["fn"]) == (5, 1)
    for label in ("roneld", "roneldv2"):
        assert (scores[label]["tp"], scores[label]["fn"]) == (6, 0), label
    # the active-lane metric still takes the raw output's ego pair only
    active = {e["label"]: e for e in results["methods"]}
    assert active["original"]["predicted_lanes"] == 4


def test_two_jobs_give_the_same_f1_as_one(tmp_path: Path, make_clip) -> None:
    data = tmp_path / "data"
    make_clip(data / "a")
    make_clip(data / "b")
    one = _eval(data, tmp_path / "one", "--metric", "culane-f1")
    status = main(
        ["eval", str(data), "--out", str(tmp_path / "two"), "--no-progress", "--jobs", "2"]
        + ["--metric", "culane-f1"]
    )
    assert status == 0
    two = json.loads((tmp_path / "two" / "results.json").read_text())
    assert [e["culane_f1"] for e in one["methods"]] == [e["culane_f1"] for e in two["methods"]]
    assert one["methods"][0]["culane_f1"]["tp"] == 6


@pytest.mark.parametrize("value", ["f1", "active,bogus", ""])
def test_an_unknown_metric_is_a_usage_error(
    tmp_path: Path, make_clip, value: str, capsys: pytest.CaptureFixture[str]
) -> None:
    clip = make_clip(tmp_path / "data" / "clip")
    status = main(["eval", str(clip.parent), "--out", str(tmp_path / "o"), "--metric", value])
    assert status == 2
    assert "unknown metric" in capsys.readouterr().err


#: The CULane sample's figures in docs/EVALUATION.md ("CULane F1"): (TP, FP, FN), every lane
#: each method draws. The sample's truth holds the ego lanes only, so far lanes count as false
#: positives: the raw output draws 95 far lanes (every flagged far map's), the tracker 99 (the
#: far tracks seen in the frame), and 29 ego lanes off their truth against the raw output's 20.
SAMPLE_F1 = {"original": (152, 115, 4), "roneldv2": (151, 128, 5)}


@pytest.mark.sample
def test_the_sample_scores_as_documented(sample_dir: Path, tmp_path: Path) -> None:
    args = ["--methods", "original,roneldv2", "--metric", "active,culane-f1"]
    results = _eval(sample_dir, tmp_path / "out", *args)
    rows = {m["label"]: m for m in results["methods"]}
    for label, counts in SAMPLE_F1.items():
        f1 = rows[label]["culane_f1"]
        assert (f1["tp"], f1["fp"], f1["fn"]) == counts, label
    # the active-lane figures are those of the default run
    assert round(rows["original"]["accuracy"]["0.5"], 3) == 0.904
    assert round(rows["roneldv2"]["accuracy"]["0.5"], 3) == 0.968
