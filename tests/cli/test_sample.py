"""``pyroneld eval`` on the real CULane sample (90 ENet-SAD frames of one clip).

Skips with a clear message when the sample is absent. Reference figures (as in
tests/core/test_sample.py): the raw network output with this metric scores
0.994 / 0.987 / 0.904 at IoU 0.3 / 0.4 / 0.5, the published Python RONELD
0.994 / 0.994 / 0.962, which RONELDv2 must match or beat.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pyroneld.cli import main

ORIGINAL = {"0.3": 0.994, "0.4": 0.987, "0.5": 0.904}
PUBLISHED_RONELD = {"0.3": 0.994, "0.4": 0.994, "0.5": 0.962}
#: The sample's figures are quoted to three decimals, as in the papers' tables.
DECIMALS = 3


@pytest.mark.sample
def test_eval_reproduces_the_sample_figures(sample_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    args = ["eval", str(sample_dir), "--methods", "original,roneldv2", "--out", str(out)]
    assert main([*args, "--no-progress", "--jobs", "1"]) == 0
    results = json.loads((out / "results.json").read_text())
    assert results["frames"] == {"total": 90, "processed": 90, "no_ground_truth": 0, "bad_file": 0}
    rows = {m["label"]: m for m in results["methods"]}
    assert {t: round(v, DECIMALS) for t, v in rows["original"]["accuracy"].items()} == ORIGINAL
    for t, reference in PUBLISHED_RONELD.items():
        assert round(rows["roneldv2"]["accuracy"][t], DECIMALS) >= reference, t
