"""Bad files in a clip: a clear message naming the file, the frame skipped and counted,
the rest of the clip processed exactly as if the bad frame were not there."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import cv2
import numpy as np
import pytest

from pyroneld.cli import main

#: A frame between the standard clip's 00000 and 00010, so frames follow it.
BAD = "00005"


def _corrupt_png(clip: Path) -> Path:
    path = clip / f"{BAD}_2_avg.png"
    path.write_bytes(b"\x89PNG\r\n\x1a\nthis is not the rest of a PNG file")
    return path


def _missing_map(clip: Path) -> Path:
    path = clip / f"{BAD}_3_avg.png"
    path.unlink()
    return path


def _mismatched_map(clip: Path) -> Path:
    path = clip / f"{BAD}_4_avg.png"
    assert cv2.imwrite(str(path), np.zeros((100, 200), dtype=np.uint8))
    return path


def _frame_of_another_size(clip: Path) -> Path:
    for k in range(1, 5):
        assert cv2.imwrite(str(clip / f"{BAD}_{k}_avg.png"), np.zeros((144, 400), np.uint8))
    return clip / f"{BAD}_1_avg.png"


DAMAGE: dict[str, tuple[Callable[[Path], Path], str]] = {
    "corrupt png": (_corrupt_png, "cannot decode the probability map"),
    "missing map": (_missing_map, "probability map is missing"),
    "mismatched map sizes": (_mismatched_map, "map is 200x100 but 00005_1_avg.png is 800x288"),
    "frame of another size": (
        _frame_of_another_size,
        "maps are 400x144 but the clip's are 800x288",
    ),
}


@pytest.fixture
def damaged(request: pytest.FixtureRequest, tmp_path: Path, make_clip, kit: ModuleType):
    """A standard clip plus frame BAD (ground truth: both lanes) damaged one way."""
    damage, message = DAMAGE[request.param]
    clip = make_clip(tmp_path / "data" / "clip")
    kit.write_frame(clip, BAD, kit.ridge_maps(), [kit.LEFT, kit.RIGHT])
    return clip, damage(clip), message


@pytest.mark.parametrize("damaged", list(DAMAGE), indirect=True)
def test_eval_skips_and_counts_the_bad_frame(
    damaged, tmp_path: Path, kit: ModuleType, capsys: pytest.CaptureFixture[str]
) -> None:
    clip, bad_path, message = damaged
    out = tmp_path / "out"
    assert main(["eval", str(clip.parent), "--out", str(out), "--no-progress"]) == 0
    err = capsys.readouterr()
    assert f"skipped frame: {bad_path}: " in err.err and message in err.err
    assert "1 skipped for a bad file" in err.out
    results = json.loads((out / "results.json").read_text())
    assert results["frames"] == {"total": 5, "processed": 4, "no_ground_truth": 1, "bad_file": 1}
    assert len(results["issues"]) == 1 and results["issues"][0].startswith(str(bad_path))
    # the other frames scored exactly as in the clean clip (conftest's hand-computed table)
    for row in results["methods"]:
        assert row["truth_lanes"] == kit.STANDARD["truth"]
        assert row["accuracy"]["0.5"] == pytest.approx(kit.STANDARD["tp"] / kit.STANDARD["truth"])
        assert row["frames_scored"] == kit.STANDARD["scored"]
    assert "frames_bad_file" in (out / "results.csv").read_text().splitlines()[0]
    assert all(line.endswith(",1") for line in (out / "results.csv").read_text().splitlines()[1:])


@pytest.mark.parametrize("damaged", ["corrupt png", "missing map"], indirect=True)
def test_track_skips_the_bad_frame_and_goes_on(
    damaged, tmp_path: Path, kit: ModuleType, capsys: pytest.CaptureFixture[str]
) -> None:
    clip, bad_path, message = damaged
    out = tmp_path / "lanes.json"
    assert main(["track", str(clip), "--out", str(out), "--no-progress"]) == 0
    captured = capsys.readouterr()
    assert str(bad_path) in captured.err and message in captured.err
    assert "1 skipped for a bad file" in captured.out
    assert list(json.loads(out.read_text())["frames"]) == list(kit.STANDARD_TRUTH)


def test_a_malformed_text_file_names_the_file(
    tmp_path: Path, make_clip, kit: ModuleType, capsys: pytest.CaptureFixture[str]
) -> None:
    clip = make_clip(tmp_path / "data" / "clip")
    kit.write_frame(clip, BAD, kit.ridge_maps(), [kit.LEFT])
    (clip / f"{BAD}.lines.txt").write_text("100 200 300\n")
    assert main(["eval", str(clip.parent), "--out", str(tmp_path / "o"), "--no-progress"]) == 0
    assert f"{clip / (BAD + '.lines.txt')}, line 1: odd number of coordinates" in (
        capsys.readouterr().err
    )


def test_a_clip_of_bad_files_only_processes_nothing(
    tmp_path: Path, kit: ModuleType, capsys: pytest.CaptureFixture[str]
) -> None:
    clip = tmp_path / "data" / "clip"
    kit.write_frame(clip, "00000", kit.ridge_maps(), [kit.LEFT])
    (clip / "00000_2_avg.png").write_bytes(b"garbage")
    out = tmp_path / "out"
    assert main(["eval", str(clip.parent), "--out", str(out), "--no-progress"]) == 1
    assert "no frame could be processed" in capsys.readouterr().err
    assert json.loads((out / "results.json").read_text())["frames"]["bad_file"] == 1
    assert main(["track", str(clip), "--out", str(tmp_path / "l.json")]) == 1
    assert not (tmp_path / "l.json").exists()
