"""The dependency rule of docs/ARCHITECTURE.md that import-linter cannot check.

import-linter (the contracts in pyproject.toml, run by ``make lint`` and ``make test``) sees only
Python source, so it cannot see the compiled ``pyroneld._core``. This test reads ldw_demo's
imports from its source (its Python modules and its Cython kernels) and asserts it names no
private module of pyroneld (``pyroneld._x`` or ``pyroneld.y._x``): the LDW application is a
client of pyroneld's public modules only.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def _imported_modules(path: Path) -> list[str]:
    names: list[str] = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            names.extend(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.append(node.module)
            names.extend(f"{node.module}.{alias.name}" for alias in node.names)
    return names


def _is_private_pyroneld(module: str) -> bool:
    parts = module.split(".")
    return parts[0] == "pyroneld" and any(p.startswith("_") for p in parts[1:])


def test_the_oracle_tells_private_from_public() -> None:
    assert _is_private_pyroneld("pyroneld._core")
    assert _is_private_pyroneld("pyroneld.synth._x")
    assert not _is_private_pyroneld("pyroneld.camera")
    assert not _is_private_pyroneld("pyroneld.synth.scenarios")


def test_ldw_demo_imports_only_public_pyroneld_modules() -> None:
    files = sorted((REPO / "ldw_demo").glob("*.py"))
    assert files
    private = [
        f"{path.relative_to(REPO)}: {name}"
        for path in files
        for name in _imported_modules(path)
        if _is_private_pyroneld(name)
    ]
    assert not private, private


def _pyx_imports(path: Path) -> list[str]:
    """The modules a Cython source imports or cimports (``import x``, ``from x import``,
    ``cimport x``, ``from x cimport``)."""
    pattern = re.compile(r"^\s*(?:from\s+([\w.]+)\s+c?import\b|c?import\s+([\w.]+))", re.M)
    return [a or b for a, b in pattern.findall(path.read_text(encoding="utf-8"))]


def test_ldw_demo_compiled_kernels_import_only_public_pyroneld_modules() -> None:
    """The same rule for ldw_demo's Cython sources (the LDW's compiled kernels)."""
    files = sorted((REPO / "ldw_demo").glob("*.pyx"))
    assert files
    assert any("libc.math" in _pyx_imports(p) for p in files)  # the parser sees cimports
    private = [
        f"{path.relative_to(REPO)}: {name}"
        for path in files
        for name in _pyx_imports(path)
        if _is_private_pyroneld(name)
    ]
    assert not private, private
