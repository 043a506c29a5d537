"""Numeric options that are not finite or outside their stated range are usage errors
(exit status 2, a message naming the option), before anything runs: ``--fps inf`` hung the
video writer, ``--fps 1e9`` lost the lanes behind a misleading message, ``--clip-fps 0`` was
a ZeroDivisionError, ``--speed nan`` silently disabled every warning, a 21-digit
``--repeats`` was an OverflowError."""

from __future__ import annotations

from pathlib import Path
from types import ModuleType

import pytest

import ldw_demo.cli
import pyroneld.cli

HUGE = "1" + "0" * 20  # 1e20 written out: an integer too large for any C size

PYRONELD_BAD = (
    [
        ["track", "CLIP", "--out", "l.json", "--fps", value]
        for value in ("inf", "nan", "0", "-5", "1e9")
    ]
    + [["bench", "CLIP", "--repeats", value] for value in (HUGE, "0", "-1", "1e20", "2.5")]
    + [
        ["bench", "CLIP", "--decode-repeats", HUGE],
        ["bench", "CLIP", "--frames", HUGE],
        ["eval", "DATA", "--jobs", HUGE],
        ["eval", "DATA", "--jobs", "0"],
    ]
)


@pytest.mark.parametrize("argv", PYRONELD_BAD, ids=" ".join)
def test_pyroneld_rejects_the_value_before_running(
    argv: list[str], tmp_path: Path, kit: ModuleType, capsys: pytest.CaptureFixture[str]
) -> None:
    clip = kit.make_clip(tmp_path / "data" / "clip", kit.NAMES[:1])
    args = [{"CLIP": str(clip), "DATA": str(clip.parent)}.get(a, a) for a in argv]
    args = [str(tmp_path / a) if a == "l.json" else a for a in args]
    with pytest.raises(SystemExit) as stop:  # first at the parser: on a bad build, no hang
        pyroneld.cli.build_parser().parse_args(args)
    assert stop.value.code == 2
    assert pyroneld.cli.main(args) == 2
    err = capsys.readouterr().err
    assert f"argument {argv[-2]}" in err and "Traceback" not in err
    assert not (tmp_path / "l.json").exists()


LDW_BAD = [
    ["--clip-fps", "0"],
    ["--clip-fps", "-30"],
    ["--clip-fps", "nan"],
    ["--speed", "nan"],
    ["--speed", "-10"],
    ["--speed", "inf"],
    ["--lane-width", "0"],
    ["--lane-width", "inf"],
    ["--speed-gate", "nan"],
    ["--tlc", "0"],
    ["--tlc", "inf"],
    ["--cooldown", "-1"],
    ["--seed", "-1"],
    ["--fps", "0.5"],
    ["--fps", "31"],
    ["--fps", "nan"],
]


@pytest.mark.parametrize("argv", LDW_BAD, ids=" ".join)
def test_ldw_demo_rejects_the_value_before_running(
    argv: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as stop:
        ldw_demo.cli.build_parser().parse_args([*argv, "--clip", str(tmp_path)])
    assert stop.value.code == 2
    assert ldw_demo.cli.main([*argv, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert f"argument {argv[0]}" in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("argv", "value"),
    [
        (["--speed", "0"], 0.0),
        (["--clip-fps", "25"], 25.0),
        (["--tlc", "10"], 10.0),
        (["--fps", "1"], 1.0),
        (["--fps", "30"], 30.0),
    ],
)
def test_ldw_demo_takes_the_ends_of_its_ranges(argv: list[str], value: float) -> None:
    args = ldw_demo.cli.build_parser().parse_args(argv)
    assert getattr(args, argv[0][2:].replace("-", "_")) == value


def test_the_video_writer_refuses_a_rate_it_cannot_write(tmp_path: Path) -> None:
    from pyroneld.video import AnnotatedVideo

    for fps in (float("inf"), float("nan"), 0.0, 1e9):
        with pytest.raises(ValueError, match="fps must be in"):
            AnnotatedVideo(tmp_path / "v.mp4", fps=fps)
