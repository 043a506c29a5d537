"""A frame whose file names are not valid UTF-8 (bytes ``a\\xff``) is read like any other.

Before, OpenCV's ``imread`` got the path with its surrogate escapes and crashed the
interpreter (SIGSEGV) in ``pyroneld track``, ``eval``, ``bench`` and ``ldw-demo --clip``.
Each command runs in a subprocess, so a crash is a failed test, not a dead test run.
"""

from __future__ import annotations

import json
import os
import signal
from pathlib import Path
from types import ModuleType

import pytest

#: os.fsdecode(b"a\xff") on a UTF-8 system: the undecodable byte as a surrogate escape.
ODD_NAME = os.fsdecode(b"00015a\xff")


@pytest.fixture
def odd_clip(tmp_path: Path, kit: ModuleType) -> Path:
    try:
        os.fsencode(ODD_NAME)
    except UnicodeEncodeError:  # pragma: no cover - a file system encoding without escapes
        pytest.skip("the file system encoding cannot hold an undecodable byte")
    clip = kit.make_clip(tmp_path / "data" / "clip", kit.NAMES[:4])
    kit.write_frame(clip, ODD_NAME)
    return clip


def _no_signal(run) -> None:  # type: ignore[no-untyped-def]
    assert run.returncode >= 0, f"killed by {signal.Signals(-run.returncode).name}: {run.stderr}"
    assert "Traceback" not in run.stderr, run.stderr


def test_track_reads_the_odd_frame(odd_clip: Path, tmp_path: Path, kit: ModuleType) -> None:
    out = tmp_path / "lanes.json"
    run = kit.run_cli(
        [
            "pyroneld",
            "track",
            str(odd_clip),
            "--out",
            str(out),
            "--video",
            str(tmp_path / "v.mp4"),
            "--no-progress",
        ],
        tmp_path,
    )
    _no_signal(run)
    assert run.returncode == 0
    lanes = json.loads(out.read_text())["frames"]
    assert ODD_NAME in lanes and len(lanes) == 5 and len(lanes[ODD_NAME]["lanes"]) == 2


def test_eval_in_workers_reads_the_odd_frame(
    odd_clip: Path, tmp_path: Path, kit: ModuleType
) -> None:
    kit.make_clip(odd_clip.parent / "other", kit.NAMES[:2])
    out = tmp_path / "eval"
    run = kit.run_cli(
        [
            "pyroneld",
            "eval",
            str(odd_clip.parent),
            "--jobs",
            "2",
            "--methods",
            "roneldv2",
            "--out",
            str(out),
            "--no-progress",
        ],
        tmp_path,
    )
    _no_signal(run)
    assert run.returncode == 0
    frames = json.loads((out / "results.json").read_text())["frames"]
    assert frames["total"] == 7 and frames["processed"] == 7 and frames["bad_file"] == 0


def test_bench_reads_the_odd_frame(odd_clip: Path, tmp_path: Path, kit: ModuleType) -> None:
    run = kit.run_cli(
        [
            "pyroneld",
            "bench",
            str(odd_clip),
            "--repeats",
            "1",
            "--decode-repeats",
            "1",
            "--no-progress",
        ],
        tmp_path,
    )
    _no_signal(run)
    assert run.returncode == 0 and "5 frames of 4x288x800 maps" in run.stdout


def test_ldw_demo_clip_reads_the_odd_frame(odd_clip: Path, tmp_path: Path, kit: ModuleType) -> None:
    out = tmp_path / "ldw"
    run = kit.run_cli(
        [
            "ldw_demo",
            "--clip",
            str(odd_clip),
            "--interface",
            "virtual",
            "--no-plot",
            "--no-progress",
            "--out",
            str(out),
        ],
        tmp_path,
    )
    _no_signal(run)
    assert run.returncode == 0, run.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["totals"]["frames"] == 5
