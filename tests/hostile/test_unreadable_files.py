"""A per-frame file that exists but cannot be read (permissions, an I/O error) is a skipped,
reported and counted frame, never an aborted run; an unreadable clip folder is reported as
unreadable, not as "no probability maps".

The tests run as any user (root reads a chmod-000 file), so the refusal is simulated: the
named file's read raises the OSError the system would give.
"""

from __future__ import annotations

import errno
import json
import os
from pathlib import Path
from types import ModuleType

import pytest

from pyroneld.cli import main
from pyroneld.culane import read_clip

BAD = "00060"


def _refuse_reading(monkeypatch: pytest.MonkeyPatch, victim: Path) -> None:
    real_read_text, real_read_bytes = Path.read_text, Path.read_bytes

    def check(path: Path) -> None:
        if os.fspath(path) == os.fspath(victim):
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), os.fspath(path))

    def read_text(self: Path, *args: object, **kwargs: object) -> str:
        check(self)
        return real_read_text(self, *args, **kwargs)  # type: ignore[arg-type]

    def read_bytes(self: Path) -> bytes:
        check(self)
        return real_read_bytes(self)

    monkeypatch.setattr(Path, "read_text", read_text)
    monkeypatch.setattr(Path, "read_bytes", read_bytes)


@pytest.mark.parametrize("suffix", [".exist.txt", ".lines.txt", "_2_avg.png"])
@pytest.mark.parametrize("command", ["track", "eval"])
def test_an_unreadable_frame_file_skips_only_its_frame(
    suffix: str,
    command: str,
    tmp_path: Path,
    kit: ModuleType,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    clip = kit.make_clip(tmp_path / "data" / "clip")
    victim = clip / f"{BAD}{suffix}"
    _refuse_reading(monkeypatch, victim)
    out = tmp_path / "out"
    if command == "track":
        argv = ["track", str(clip), "--out", str(out / "lanes.json"), "--no-progress"]
    else:
        argv = [
            "eval",
            str(clip.parent),
            "--jobs",
            "1",
            "--methods",
            "roneldv2",
            "--out",
            str(out),
            "--no-progress",
        ]
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert f"skipped frame: {victim}: cannot read" in captured.err
    assert "Permission denied" in captured.err
    if command == "track":
        lanes = json.loads((out / "lanes.json").read_text())["frames"]
        assert sorted(lanes) == sorted(set(kit.NAMES) - {BAD})
        assert "1 skipped for a bad file" in captured.out
    else:
        frames = json.loads((out / "results.json").read_text())["frames"]
        assert frames["total"] == 8 and frames["processed"] == 7 and frames["bad_file"] == 1


def test_read_clip_names_the_unreadable_file(
    tmp_path: Path, kit: ModuleType, monkeypatch: pytest.MonkeyPatch
) -> None:
    from pyroneld.culane import ClipFormatError

    clip = kit.make_clip(tmp_path / "clip", kit.NAMES[:2])
    _refuse_reading(monkeypatch, clip / f"{kit.NAMES[1]}.exist.txt")
    with pytest.raises(ClipFormatError, match="exist.txt: cannot read the file"):
        read_clip(clip)


@pytest.mark.parametrize("command", ["track", "bench"])
def test_an_unreadable_clip_folder_is_reported_as_such(
    command: str,
    tmp_path: Path,
    kit: ModuleType,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    clip = kit.make_clip(tmp_path / "clip", kit.NAMES[:2])
    real_listdir, real_scandir = os.listdir, os.scandir

    def refuse(real):  # type: ignore[no-untyped-def]
        def call(path=".", *args):  # type: ignore[no-untyped-def]
            if os.fspath(path) == os.fspath(clip):
                raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), os.fspath(path))
            return real(path, *args)

        return call

    monkeypatch.setattr(os, "listdir", refuse(real_listdir))
    monkeypatch.setattr(os, "scandir", refuse(real_scandir))
    argv = [command, str(clip), "--no-progress"]
    argv += ["--out", str(tmp_path / "l.json")] if command == "track" else ["--repeats", "1"]
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert "cannot list the folder (Permission denied)" in err
    assert "no probability maps" not in err
