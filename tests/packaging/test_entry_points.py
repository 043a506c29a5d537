"""The console scripts report the installed version, and the checkout imports from its root."""

from __future__ import annotations

import importlib.metadata
import re
import subprocess
import sys
from pathlib import Path

import pytest

from pyroneld.cli import main

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent


def test_pyroneld_version_is_the_distribution_version(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"pyroneld {importlib.metadata.version('pyroneld')}"


@pytest.mark.parametrize("script", ["pyroneld", "ldw-demo"])
def test_console_scripts_print_the_version(script: str) -> None:
    done = subprocess.run([str(BIN / script), "--version"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == f"{script} {importlib.metadata.version('pyroneld')}"


def readme_python_example() -> str:
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)
    assert blocks, "README.md has no python example"
    return blocks[0]


def test_readme_python_example_runs_from_the_repository_root() -> None:
    """`make test` / `make demo` leave a checkout whose source tree imports as the package."""
    # The example iterates over `frames`, the network's output, and tracks `lanes`, a lane
    # detector's: give it two synthetic frames and four straight lanes of a CULane frame.
    prelude = (
        "import numpy as np\n"
        "frames = [np.zeros((4, 351, 976), np.uint8) for _ in range(2)]\n"
        "for f in frames:\n"
        "    f[1, 120:, 300:303] = 250\n"
        "rows = 300.0 + 10.0 * np.arange(29)\n"
        "lanes = [np.column_stack([x + k * (rows - 300.0), rows])\n"
        "         for x, k in ((600.0, -1.5), (760.0, -0.5), (880.0, 0.5), (1040.0, 1.5))]\n"
    )
    check = (
        "\nimport pathlib\n"
        "print(pathlib.Path(pyroneld.__file__).resolve().parent)\n"
        "print(result.frame)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", prelude + readme_python_example() + check],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.strip().splitlines()
    assert lines[-2] == str(ROOT / "pyroneld")
    assert lines[-1] == "1"  # the lanes-in frame, the first after reset()
    # before it, the four lanes left to right with their places around the ego lanes
    assert [line.split()[0] for line in lines[-6:-2]] == ["-2", "-1", "1", "2"]
