"""``ldw-demo --clip``: a frame with a bad file (a truncated JPEG, an unreadable map) is a
skipped frame, reported and counted in summary.json, as ``pyroneld track`` skips it; before,
one truncated JPEG aborted the run with nothing written."""

from __future__ import annotations

import json
from pathlib import Path
from types import ModuleType

import pytest

from ldw_demo.cli import main

BAD = "00090"


@pytest.mark.parametrize("damage", ["truncated jpg", "corrupt map", "odd-size frame"])
def test_a_bad_frame_is_skipped_and_the_run_completes(
    damage: str, tmp_path: Path, kit: ModuleType, capsys: pytest.CaptureFixture[str]
) -> None:
    clip = kit.make_clip(tmp_path / "clip")
    if damage == "truncated jpg":
        path = clip / f"{BAD}.jpg"
        path.write_bytes(path.read_bytes()[:20])
    elif damage == "corrupt map":
        path = clip / f"{BAD}_3_avg.png"
        path.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\0" * 40)
    else:
        kit.write_frame(clip, BAD, kit.ridge_maps(400, 144))
        path = clip / f"{BAD}_1_avg.png"
    out = tmp_path / "out"
    argv = [
        "--clip",
        str(clip),
        "--interface",
        "virtual",
        "--no-plot",
        "--no-progress",
        "--out",
        str(out),
    ]
    assert main(argv) == 0
    err = capsys.readouterr().err
    assert f"skipped frame: {path}" in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["totals"]["frames"] == len(kit.NAMES) - 1
    skipped = summary["input"]["frames_skipped"]
    assert len(skipped) == 1 and skipped[0].startswith(str(path))
