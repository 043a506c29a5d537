"""The module tables a newcomer reads first name every module: each Python and Cython module
of pyroneld and ldw_demo appears in docs/ARCHITECTURE.md ("Which module owns what"), each of
pyroneld.synth in docs/SYNTH.md, so a new file cannot land without its line."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
#: The package files every package has; their job is the package's, said in its docstring.
PACKAGE_FILES = {"__init__.py", "__main__.py"}
TABLES = {
    "pyroneld": "docs/ARCHITECTURE.md",
    "ldw_demo": "docs/ARCHITECTURE.md",
    "pyroneld/synth": "docs/SYNTH.md",
}


def _table_names(doc: str) -> set[str]:
    """Every `name` in the first cell of a markdown table row of ``doc``."""
    names: set[str] = set()
    for line in (REPO / doc).read_text(encoding="utf-8").splitlines():
        if line.startswith("| "):
            names.update(re.findall(r"`([^`]+)`", line.split("|")[1]))
    return names


@pytest.mark.parametrize("package", sorted(TABLES))
def test_every_module_has_a_line_in_its_table(package: str) -> None:
    names = _table_names(TABLES[package])
    files = sorted(
        p.name
        for p in (REPO / package).iterdir()
        if p.suffix in (".py", ".pyx") and p.name not in PACKAGE_FILES
    )
    assert files, f"no modules found in {package}"
    missing = [f for f in files if f not in names and f"{package}/{f}" not in names]
    assert not missing, f"{TABLES[package]} has no table line for {missing} of {package}/"
