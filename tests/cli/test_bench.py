"""``pyroneld bench`` on a hand-made clip: the report's structure and its arithmetic.

No timing threshold here (house rule): the checks are that every measure is reported for
both inputs, that the floor is the faster streaming pass, and that the ratios are the
reported medians divided, i.e. the table says what it measured.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from pyroneld import bench
from pyroneld.cli import main


@pytest.fixture(autouse=True)
def _small_eviction(monkeypatch: pytest.MonkeyPatch) -> None:
    """The walks' structure is under test here, not how well they evict: 32 MiB instead of
    256 MiB keeps the copies and the eviction reads of the hand-made clip small."""
    monkeypatch.setattr(bench, "COLD_EVICT_BYTES", 32 * 1024 * 1024)


def test_bench_reports_every_measure_and_the_floor(
    tmp_path: Path, make_clip, capsys: pytest.CaptureFixture[str]
) -> None:
    clip = make_clip(tmp_path / "clip")
    out = tmp_path / "bench.json"
    args = ["bench", str(clip), "--repeats", "3", "--decode-repeats", "1", "--json", str(out)]
    assert main([*args, "--cold-rounds", "2", "--no-progress"]) == 0
    printed = capsys.readouterr().out
    data = json.loads(out.read_text())
    assert data["frames"] == 4 and data["maps_shape"] == [4, 288, 800]
    measures = {bench.CORE, bench.PYTHON, bench.OVERHEAD, bench.STREAM, bench.NUMPY}
    for dtype in bench.DTYPES:
        stats = data["stats"][dtype]
        assert set(stats) == measures
        for stat in stats.values():
            assert stat["p95_us"] >= stat["median_us"]
        assert all(stats[m]["median_us"] > 0 for m in measures - {bench.OVERHEAD})
        floor = min(bench.STREAM, bench.NUMPY, key=lambda m: stats[m]["median_us"])
        assert data["floor"][dtype] == floor
        ratio = stats[bench.CORE]["median_us"] / stats[floor]["median_us"]
        assert data["core_to_floor"][dtype] == pytest.approx(ratio)
        assert f"{dtype}: C core / floor = {ratio:.2f}" in printed
    assert data["stats"]["png"][bench.DECODE]["median_us"] > 0
    assert bench.DECODE in printed
    # the two cold walks: both measures per input, the ratio their medians' quotient, printed
    assert data["cold_rounds"] == 2
    walks = (("cold", "the clip walked once per round"), ("evicted", "every cache evicted"))
    for walk, words in walks:
        assert set(data[walk]) == set(bench.DTYPES)
        for dtype, cold in data[walk].items():
            assert set(cold) == {bench.COLD_CORE, bench.COLD_STREAM}
            assert all(0 < s["median_us"] <= s["p95_us"] for s in cold.values())
            ratio = cold[bench.COLD_CORE]["median_us"] / cold[bench.COLD_STREAM]["median_us"]
            assert data[f"core_to_floor_{walk}"][dtype] == pytest.approx(ratio)
            assert f"{dtype} {walk} ({words}" in printed
            assert f"C core / floor = {ratio:.2f}" in printed
    for label in bench.EVICTED_LABELS.values():
        assert label in printed


def test_bench_cold_walk_rounds(tmp_path: Path, make_clip) -> None:
    """Every input gets its cold figures; 0 rounds makes no cold walk; fewer is an error."""
    clip = make_clip(tmp_path / "clip")
    result = bench.run_bench(clip, repeats=1, decode_repeats=1, progress=False, cold_rounds=1)
    assert result.cold_rounds == 1 and set(result.cold) == set(bench.DTYPES)
    assert "cold" in bench.format_bench(result)
    none = bench.run_bench(clip, repeats=1, decode_repeats=1, progress=False, cold_rounds=0)
    assert none.cold == {} and none.as_dict()["core_to_floor_cold"] == {}
    assert none.evicted == {} and none.as_dict()["core_to_floor_evicted"] == {}
    assert " cold (" not in bench.format_bench(none)
    assert " evicted (" not in bench.format_bench(none)
    with pytest.raises(ValueError, match="cold rounds must be 0 or more, got -1"):
        bench.run_bench(clip, repeats=1, decode_repeats=1, progress=False, cold_rounds=-1)


def test_bench_options_and_errors(
    tmp_path: Path, make_clip, capsys: pytest.CaptureFixture[str]
) -> None:
    clip = make_clip(tmp_path / "clip")
    args = ["bench", str(clip), "--repeats", "1", "--decode-repeats", "1", "--no-progress"]
    assert main([*args, "--frames", "2", "--dtypes", "float32"]) == 0
    printed = capsys.readouterr().out
    assert printed.startswith("2 frames of 4x288x800") and "uint8 " not in printed
    assert main([*args, "--dtypes", "float16"]) == 2
    assert "--dtypes 'float16'" in capsys.readouterr().err
    assert main([*args, "--repeats", "0"]) == 2
    assert main([*args, "--cold-rounds", "-1"]) == 2
    (tmp_path / "empty").mkdir()
    assert main(["bench", str(tmp_path / "empty"), "--no-progress"]) == 1
    assert "no readable frame" in capsys.readouterr().err


def test_cold_walk_of_a_small_clip_reads_fresh_copies(monkeypatch: pytest.MonkeyPatch) -> None:
    """A clip under twice COLD_EVICT_BYTES is walked with copies of itself in memory of their
    own, enough for half of them to be that many bytes; a larger one alone."""
    monkeypatch.setattr(bench, "COLD_EVICT_BYTES", 5_000)
    frames = [np.full((4, 10, 30), i, np.uint8) for i in range(3)]  # 3 x 1200 bytes
    clips = bench._stream_copies(frames)
    assert len(clips) == 3  # ceil(10 000 / 3600)
    assert clips[0] is frames and sum(f.nbytes for c in clips for f in c) >= 10_000
    for copy in clips[1:]:
        for original, again in zip(frames, copy, strict=True):
            np.testing.assert_array_equal(again, original)
            assert not np.shares_memory(again, original)
    big = [np.zeros((4, 50, 50), np.uint8)]  # 10 000 bytes: no copy needed
    assert bench._stream_copies(big) == [big]
