"""Every output is written atomically: a write that fails half-way (a file-size limit, a
full disk, an error while saving) leaves the previous file whole and no temporary file.

Before, lanes.json, bench --json, eval's results and the LDW demo's files were rewritten in
place, so a failed write left the previous good file truncated to invalid JSON.
"""

from __future__ import annotations

import json
import os
import resource
import signal
from pathlib import Path
from types import ModuleType

import cv2
import numpy as np
import pytest

#: File-size limit of the failing runs: a small lanes.json fits, the clip's does not.
LIMIT_BYTES = 1500


def _limit_file_size() -> None:
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # the write fails with EFBIG instead
    resource.setrlimit(resource.RLIMIT_FSIZE, (LIMIT_BYTES, LIMIT_BYTES))


def _leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if ".part" in p.name)


def test_write_text_keeps_the_old_file_when_the_write_fails(tmp_path: Path) -> None:
    from pyroneld import atomic

    target = tmp_path / "out.json"
    atomic.write_text(target, '{"good": true}\n')
    code = (
        "import resource, signal, sys\n"
        "from pyroneld import atomic\n"
        "signal.signal(signal.SIGXFSZ, signal.SIG_IGN)\n"
        f"resource.setrlimit(resource.RLIMIT_FSIZE, ({LIMIT_BYTES}, {LIMIT_BYTES}))\n"
        "try:\n"
        f"    atomic.write_text(sys.argv[1], 'x' * {4 * LIMIT_BYTES})\n"
        "except OSError as error:\n"
        "    print(error.errno)\n"
    )
    import subprocess
    import sys

    run = subprocess.run(
        [sys.executable, "-c", code, str(target)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert run.returncode == 0 and run.stdout.strip() == "27", run.stderr  # EFBIG
    assert json.loads(target.read_text()) == {"good": True}
    assert _leftovers(tmp_path) == []


def test_a_new_file_gets_the_usual_permissions(tmp_path: Path) -> None:
    from pyroneld import atomic

    mask = os.umask(0o022)
    try:
        path = atomic.write_text(tmp_path / "a.txt", "x")
    finally:
        os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o644


@pytest.mark.parametrize("command", ["track", "bench", "eval"])
def test_a_failed_cli_write_keeps_the_previous_output(
    command: str, tmp_path: Path, kit: ModuleType
) -> None:
    small = kit.make_clip(tmp_path / "small" / "clip", kit.NAMES[:1])
    clip = kit.make_clip(tmp_path / "data" / "clip")
    out = tmp_path / "o"
    argv = {
        "track": (["track", "CLIP", "--out", str(out / "lanes.json")], out / "lanes.json"),
        "bench": (
            [
                "bench",
                "CLIP",
                "--repeats",
                "1",
                "--decode-repeats",
                "1",
                "--json",
                str(out / "bench.json"),
            ],
            out / "bench.json",
        ),
        "eval": (
            ["eval", "DATA", "--jobs", "1", "--methods", "roneldv2", "--out", str(out)],
            out / "results.json",
        ),
    }[command]
    args, target = argv

    def run(c: Path, preexec=None):  # type: ignore[no-untyped-def]
        real = [str(c) if a == "CLIP" else str(c.parent) if a == "DATA" else a for a in args]
        return kit.run_cli(["pyroneld", *real, "--no-progress"], tmp_path, preexec=preexec)

    first = run(small)
    assert first.returncode == 0, first.stderr
    before = target.read_bytes()
    json.loads(before)
    # the same command on the bigger clip under a file-size limit the new output exceeds
    # (bench: the figures of 8 frames are not bigger, so it is limited below the old size)
    failed = run(clip, preexec=_limit_file_size if command != "bench" else _tiny_limit)
    assert failed.returncode == 1, failed.stderr
    assert "Traceback" not in failed.stderr
    assert target.read_bytes() == before
    assert _leftovers(out) == []


def _tiny_limit() -> None:
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (200, 200))


def _fail_rename(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(*args: object, **kwargs: object) -> None:
        raise OSError(28, "No space left on device (simulated)")

    monkeypatch.setattr(os, "replace", refuse)


def test_camera_json_is_kept_whole(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from ldw_demo.calibration import load_calibration, write_calibration
    from ldw_demo.drive import segments_for

    calibration = segments_for("smoke")[0].calibration
    target = write_calibration(calibration, tmp_path / "camera.json")
    before = target.read_bytes()
    _fail_rename(monkeypatch)
    with pytest.raises(OSError, match="simulated"):
        write_calibration(calibration, target)
    assert target.read_bytes() == before and _leftovers(tmp_path) == []
    monkeypatch.undo()
    load_calibration(target)


def test_the_report_plots_are_kept_whole(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from pyroneld.plots import plot_accuracy

    target = tmp_path / "accuracy.png"
    target.write_bytes(b"previous")
    curves = {"m": np.linspace(0.5, 0.9, 21)}
    _fail_rename(monkeypatch)
    with pytest.raises(OSError, match="simulated"):
        plot_accuracy(curves, target)
    assert target.read_bytes() == b"previous" and _leftovers(tmp_path) == []


@pytest.mark.parametrize("which", ["pyroneld", "ldw_demo"])
def test_a_video_appears_only_when_closed(
    which: str, tmp_path: Path, kit: ModuleType, monkeypatch: pytest.MonkeyPatch
) -> None:
    import ldw_demo.video
    from pyroneld.culane import ImageSize, read_frame
    from pyroneld.video import AnnotatedVideo

    target = tmp_path / "v.mp4"
    target.write_bytes(b"previous")
    clip = kit.make_clip(tmp_path / "clip", kit.NAMES[:1])
    frame = read_frame(clip, kit.NAMES[0])
    # the LDW overlay needs a pipeline cycle: draw a plain frame (the file is what is tested)
    monkeypatch.setattr(ldw_demo.video, "render_frame", lambda *a: np.zeros((64, 96, 3), np.uint8))

    def open_video():  # type: ignore[no-untyped-def]
        if which == "pyroneld":
            video = AnnotatedVideo(target, fps=5.0)
            return video, lambda: video.add(frame, ImageSize(kit.MAP_W, kit.MAP_H), [], [])
        video = ldw_demo.video.VideoWriter(target, 10.0, 1.6)
        return video, lambda: video.write(None, None, "t")  # type: ignore[arg-type]

    video, add = open_video()
    add()
    add()
    assert target.read_bytes() == b"previous" and len(_leftovers(tmp_path)) == 1
    video.discard()  # a failed run: the previous file stays, the partial one goes
    assert target.read_bytes() == b"previous" and _leftovers(tmp_path) == []
    video, add = open_video()
    add()
    video.close()
    capture = cv2.VideoCapture(str(target))
    assert capture.isOpened() and int(capture.get(cv2.CAP_PROP_FRAME_COUNT)) == 1
    capture.release()
    assert _leftovers(tmp_path) == []
