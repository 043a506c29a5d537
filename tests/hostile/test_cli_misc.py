"""Smaller CLI faults: bench's negative "Python call adds -1.5 us", a pipe closed by its
reader, an unknown scenario's exit status."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import ldw_demo.cli
from pyroneld import bench


def _result(overhead_us: float) -> bench.BenchResult:
    stat = bench.Stat(median_us=10.0, p95_us=12.0)
    result = bench.BenchResult(
        clip=Path("clip"),
        frames=1,
        maps_shape=(4, 288, 800),
        repeats=1,
        decode_repeats=1,
        preset="roneldv2",
    )
    result.stats["uint8"] = {
        bench.CORE: stat,
        bench.PYTHON: stat,
        bench.STREAM: stat,
        bench.NUMPY: stat,
        bench.OVERHEAD: bench.Stat(median_us=overhead_us, p95_us=overhead_us),
    }
    result.floor["uint8"] = bench.STREAM
    result.stats["png"] = {bench.DECODE: stat}
    return result


def test_bench_never_says_the_call_adds_a_negative_time() -> None:
    text = bench.format_bench(_result(-1.5))
    assert "adds -" not in text
    assert "Python call adds no measurable time (paired difference -1.5 us" in text
    assert "Python call adds 2.0 us (median of paired differences)" in bench.format_bench(
        _result(2.0)
    )


def test_bench_measures_the_overhead_paired(tmp_path: Path, kit) -> None:  # type: ignore[no-untyped-def]
    clip = kit.make_clip(tmp_path / "clip", kit.NAMES[:2])
    result = bench.run_bench(clip, repeats=3, decode_repeats=1, dtypes=["uint8"], progress=False)
    stats = result.stats["uint8"]
    # the overhead is the median of paired differences, not the difference of the medians
    assert stats[bench.PYTHON].median_us > 0 and stats[bench.CORE].median_us > 0
    assert stats[bench.OVERHEAD].median_us < stats[bench.PYTHON].median_us


def _closed_pipe_run(argv: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    """Run with stdout a pipe whose reader is gone before anything is written."""
    reader, writer = os.pipe()
    os.close(reader)
    try:
        return subprocess.run(
            [sys.executable, "-m", *argv],
            stdout=writer,
            stderr=subprocess.PIPE,
            text=True,
            cwd=cwd,
            timeout=300,
        )
    finally:
        os.close(writer)


def test_list_scenarios_into_a_closed_pipe_ends_quietly(tmp_path: Path) -> None:
    run = _closed_pipe_run(["ldw_demo", "--list-scenarios"], tmp_path)
    assert "Traceback" not in run.stderr and "BrokenPipeError" not in run.stderr, run.stderr
    assert run.returncode == 141


def test_pyroneld_into_a_closed_pipe_ends_quietly(tmp_path: Path, kit) -> None:  # type: ignore[no-untyped-def]
    clip = kit.make_clip(tmp_path / "clip", kit.NAMES[:1])
    run = _closed_pipe_run(
        ["pyroneld", "track", str(clip), "--out", str(tmp_path / "l.json"), "--no-progress"],
        tmp_path,
    )
    assert "Traceback" not in run.stderr, run.stderr
    assert run.returncode == 141
    assert (tmp_path / "l.json").is_file()  # the output was written before the report line


def test_an_unknown_scenario_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert ldw_demo.cli.main(["--scenario", "no_such_drive"]) == 2
    err = capsys.readouterr().err
    assert "unknown scenario 'no_such_drive'; choose one of: smoke" in err
    assert "usage: ldw-demo" in err
