"""The clip's map size is the one most of its frames have (decided from the PNG headers),
not the first readable frame's: an oversized or odd-sized first frame is skipped alone.

Before, a first frame too large for the library made every good frame be skipped, and an
odd-size first frame dropped the rest of the clip, with exit status 0 both times.
"""

from __future__ import annotations

import json
from pathlib import Path
from types import ModuleType

import pytest

import pyroneld
from pyroneld.cli import main
from pyroneld.clip import ClipReader

FIRST = "00000"


@pytest.mark.parametrize(
    ("width", "height", "why"),
    [
        (pyroneld.MAX_WIDTH + 8, 288, f"maps are {pyroneld.MAX_WIDTH + 8}x288 but the clip's"),
        (401, 145, "maps are 401x145 but the clip's are 800x288"),  # odd size
    ],
    ids=["too-large first frame", "odd-size first frame"],
)
def test_one_odd_first_frame_is_skipped_alone(
    width: int,
    height: int,
    why: str,
    tmp_path: Path,
    kit: ModuleType,
    capsys: pytest.CaptureFixture[str],
) -> None:
    clip = kit.make_clip(tmp_path / "clip")
    kit.write_frame(clip, FIRST, kit.ridge_maps(width, height))
    out = tmp_path / "lanes.json"
    assert main(["track", str(clip), "--out", str(out), "--no-progress"]) == 0
    captured = capsys.readouterr()
    assert "1 skipped for a bad file" in captured.out
    lanes = json.loads(out.read_text())["frames"]
    assert sorted(lanes) == list(kit.NAMES[1:])
    assert all(len(frame["lanes"]) == 2 for frame in lanes.values())
    assert f"skipped frame: {clip / (FIRST + '_1_avg.png')}: {why}" in captured.err


def test_the_majority_decides_even_when_it_is_not_first(tmp_path: Path, kit: ModuleType) -> None:
    clip = kit.make_clip(tmp_path / "clip", kit.NAMES[:5])
    for name in kit.NAMES[5:]:
        kit.write_frame(clip, name, kit.ridge_maps(400, 144))
    reader = ClipReader(clip)
    assert reader.geometry == (800, 288)
    assert [item.frame.name for item in reader] == list(kit.NAMES[:5])
    assert len(reader.issues) == 3 and all("(5 of 8 frames)" in i for i in reader.issues)


def test_a_tie_goes_to_the_size_met_first(tmp_path: Path, kit: ModuleType) -> None:
    clip = kit.make_clip(tmp_path / "clip", kit.NAMES[:2])
    for name in kit.NAMES[2:4]:
        kit.write_frame(clip, name, kit.ridge_maps(400, 144))
    assert ClipReader(clip).geometry == (800, 288)
