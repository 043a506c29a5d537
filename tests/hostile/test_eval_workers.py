"""``eval --jobs 2``: a worker that dies (a signal) loses only its own clip, reported and
counted; every other clip's result is kept."""

from __future__ import annotations

from pathlib import Path
from types import ModuleType

import pytest

from pyroneld.evaluate import evaluate_dataset

HERE = Path(__file__).resolve().parent


@pytest.fixture
def crashing_spec(monkeypatch: pytest.MonkeyPatch):
    # spawned workers import the spec's module by name: put its folder on their sys.path
    monkeypatch.syspath_prepend(str(HERE))
    module = __import__("crashing_method")
    return module.CrashingSpec(label="roneldv2", preset="roneldv2"), module.CRASH_CLIP


def test_a_dead_worker_costs_only_its_clip(tmp_path: Path, kit: ModuleType, crashing_spec) -> None:
    spec, crash = crashing_spec
    root = tmp_path / "data"
    for name in ("a_good", crash, "z_good"):
        kit.make_clip(root / name, kit.NAMES[:3])
    result = evaluate_dataset(root, [spec], jobs=2, progress=False)
    by_name = {outcome.clip.name: outcome for outcome in result.clips}
    assert sorted(by_name) == ["a_good", crash, "z_good"]
    assert by_name["a_good"].frames_processed == by_name["z_good"].frames_processed == 3
    dead = by_name[crash]
    assert dead.frames_processed == 0 and dead.frames_bad == 3
    assert len(dead.issues) == 1 and "worker process died" in dead.issues[0]
    assert result.frames_total == 9 and result.frames_bad == 3
    assert result.metrics["roneldv2"].num_frames == 6


def test_an_exception_in_one_clip_is_reported_not_raised(
    tmp_path: Path, kit: ModuleType, monkeypatch: pytest.MonkeyPatch
) -> None:
    from pyroneld import evaluate
    from pyroneld.methods import parse_methods

    root = tmp_path / "data"
    for name in ("a", "b"):
        kit.make_clip(root / name, kit.NAMES[:2])
    real = evaluate.evaluate_clip

    def failing(clip, methods, on_progress=None, **kwargs):  # type: ignore[no-untyped-def]
        if clip.name == "a":
            raise MemoryError("simulated")
        return real(clip, methods, on_progress=on_progress, **kwargs)

    monkeypatch.setattr(evaluate, "evaluate_clip", failing)
    result = evaluate.evaluate_dataset(root, parse_methods("roneldv2"), jobs=1, progress=False)
    assert [c.frames_processed for c in result.clips] == [0, 2]
    assert "MemoryError: simulated" in result.clips[0].issues[0]
    assert result.frames_bad == 2
