"""The core needs numpy only; a module of an extra names that extra when it is missing.

Each case runs in a fresh interpreter whose import system refuses the optional dependencies
(as if they were not installed), so the installed environment, which has them all, proves
what an environment without them would see.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import tomllib

from pyroneld.optional import MissingDependencyError, require

ROOT = Path(__file__).resolve().parents[2]

#: Every third-party module the package may import, except numpy.
OPTIONAL = ("cv2", "PIL", "scipy", "matplotlib", "tqdm", "can", "cantools", "av")

BLOCKER = textwrap.dedent(
    """
    import sys
    from importlib.abc import MetaPathFinder

    class Blocked(MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            if name.partition(".")[0] in BLOCKED:
                raise ModuleNotFoundError(f"No module named {name!r}", name=name)
            return None

    BLOCKED = set(sys.argv[1].split(","))
    sys.meta_path.insert(0, Blocked())
    """
)


def run_without(blocked: tuple[str, ...], code: str) -> subprocess.CompletedProcess[str]:
    """Run ``code`` in a new interpreter (outside the repository) that cannot import ``blocked``."""
    return subprocess.run(
        [sys.executable, "-c", BLOCKER + textwrap.dedent(code), ",".join(blocked)],
        capture_output=True,
        text=True,
        cwd=Path(sys.executable).parent,
    )


def test_tracker_runs_with_numpy_alone() -> None:
    done = run_without(
        OPTIONAL,
        """
        import numpy as np
        import pyroneld
        maps = np.zeros((4, 64, 200), np.uint8)
        maps[1, 20:, 60:63] = 250
        result = pyroneld.Tracker().update(maps)
        loaded = sorted(m for m in sys.modules if m.partition(".")[0] in BLOCKED)
        print(result.frame, loaded)
        """,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["1", "[]"]


def test_the_metrics_score_with_numpy_alone() -> None:
    done = run_without(
        OPTIONAL,
        """
        from pyroneld.metrics import LaneMetric, culane_f1
        from pyroneld.image_size import ImageSize
        lane = [[800.0, 590.0], [760.0, 400.0], [740.0, 300.0]]
        f1 = culane_f1([[lane]], [[lane]])
        metric = LaneMetric()
        metric.add_frame([lane], [[[200.0, 288.0], [190.0, 188.0]]],
                         camera_size=ImageSize(1640, 590), map_size=ImageSize(800, 288))
        loaded = sorted(m for m in sys.modules if m.partition(".")[0] in BLOCKED)
        print(f1.tp, f1.fp, f1.fn, len(metric.matched_ious), loaded)
        """,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["1", "0", "0", "1", "[]"]


@pytest.mark.parametrize(
    ("module", "extra"),
    [
        ("pyroneld.culane", "io"),
        ("pyroneld.clip", "io"),
        ("pyroneld.lanes_out", "io"),
        ("pyroneld.video", "io"),
        ("pyroneld.evaluate", "io"),
        ("pyroneld.synth", "tools"),
        ("ldw_demo.cli", "ldw"),
    ],
)
def test_a_module_of_an_extra_names_it(module: str, extra: str) -> None:
    done = run_without(OPTIONAL, f"import {module}")
    assert done.returncode == 1
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("pyroneld.optional.MissingDependencyError:"), done.stderr
    assert f"pip install 'pyroneld[{extra}]'" in last


@pytest.mark.parametrize(
    ("module", "blocked", "extra", "dist"),
    [
        ("pyroneld.plots", ("matplotlib",), "tools", "matplotlib"),
        ("pyroneld.evaluate", ("tqdm",), "tools", "tqdm"),
        ("pyroneld.cli", ("tqdm",), "tools", "tqdm"),
        ("ldw_demo", ("can",), "ldw", "python-can"),
        ("ldw_demo.codec", ("cantools",), "ldw", "cantools"),
    ],
)
def test_each_missing_dependency_is_named(
    module: str, blocked: tuple[str, ...], extra: str, dist: str
) -> None:
    done = run_without(blocked, f"import {module}")
    assert done.returncode == 1
    last = done.stderr.strip().splitlines()[-1]
    assert f"the {dist} package" in last, done.stderr
    assert f"pip install 'pyroneld[{extra}]'" in last


def test_require_returns_the_module_or_raises_an_import_error() -> None:
    import numpy

    assert require("numpy", "core") is numpy
    with pytest.raises(MissingDependencyError) as caught:
        require("no_such_module_for_roneld.sub", "tools")
    assert isinstance(caught.value, ImportError)
    assert (caught.value.module, caught.value.extra) == ("no_such_module_for_roneld.sub", "tools")
    assert "pip install 'pyroneld[tools]'" in str(caught.value)


def test_the_core_requirement_is_numpy_alone() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert [d.split(">")[0] for d in project["dependencies"]] == ["numpy"]
    extras = project["optional-dependencies"]
    assert {"io", "metrics", "tools", "video", "ldw", "test"} <= set(extras)
    assert "pyroneld[ldw]" in extras["test"]
