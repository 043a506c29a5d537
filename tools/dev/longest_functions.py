"""The N longest functions of the repository's Python and C code, as a markdown table.

    python tools/dev/longest_functions.py                  # ten longest Python and C functions
    python tools/dev/longest_functions.py --most 20 --lang py pyroneld
    python tools/dev/longest_functions.py --root /tmp/base # another checkout (e.g. a worktree)

A function's length is its lines from the ``def`` (or the first line of a C function's
signature) to its last line, docstring, comments and blank lines inside it included; decorators
and the comment above it are not. Its code lines are those less the blank lines, the
comment-only lines and the docstrings (a numpydoc docstring can be most of a function).

Python functions come from ``ast`` (methods and nested functions count on their own, and their
lines count in the enclosing function too). C functions come from a brace scan: comments and
literals blanked, a brace opened at file level after a header with a parenthesis and no ``=``
starts a function, its matching brace ends it (enough for libroneld's clang-format style, not a
C parser). Cython (``.pyx``) is not scanned.
"""

from __future__ import annotations

import argparse
import ast
import re
import sys
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

DEFAULT_PY_PATHS = ("pyroneld", "ldw_demo", "tools")
DEFAULT_C_PATHS = ("libroneld",)
DEFAULT_MOST = 10
SKIPPED_DIRS = {".venv", "build", "__pycache__", ".git"}
# A comment, or a string or character literal (escapes included).
_C_BLANKED = re.compile(r"/\*.*?\*/|//[^\n]*|\"(?:\\.|[^\"\\\n])*\"|'(?:\\.|[^'\\\n])*'", re.S)
_C_NAME_BEFORE_PAREN = re.compile(r"([A-Za-z_]\w*)\s*\(")
_C_NOT_FUNCTION = re.compile(r"^\s*(typedef|struct|union|enum)\b|=")


@dataclass(frozen=True)
class Function:
    lines: int
    code: int
    path: str
    line: int
    name: str


def source_files(root: Path, paths: Sequence[str], suffix: str) -> Iterator[Path]:
    """Every file below the paths (relative to root) that ends in suffix, in sorted order."""
    for rel in paths:
        top = root / rel
        found = [top] if top.is_file() else sorted(top.rglob(f"*{suffix}"))
        for path in found:
            if path.suffix == suffix and not SKIPPED_DIRS & set(path.relative_to(root).parts):
                yield path


def _docstring_lines(tree: ast.AST) -> set[int]:
    """The line numbers of every docstring in a module (its own, its classes', functions')."""
    found: set[int] = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr):
            value = body[0].value
            if isinstance(value, ast.Constant) and isinstance(value.value, str):
                found.update(range(value.lineno, (value.end_lineno or value.lineno) + 1))
    return found


def python_functions(source: str, path: str) -> Iterator[Function]:
    """Every function and method of one Python file, named Class.method where it has a class."""
    tree = ast.parse(source, filename=path)
    lines = source.splitlines()
    prose = _docstring_lines(tree)

    def code_lines(first: int, last: int) -> int:
        return sum(
            1
            for number in range(first, last + 1)
            if number not in prose and lines[number - 1].strip().partition("#")[0].strip()
        )

    def visit(node: ast.AST, prefix: str) -> Iterator[Function]:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                name = prefix + child.name
                end = child.end_lineno or child.lineno
                code = code_lines(child.lineno, end)
                yield Function(end - child.lineno + 1, code, path, child.lineno, name)
                yield from visit(child, name + ".")
            elif isinstance(child, ast.ClassDef):
                yield from visit(child, prefix + child.name + ".")
            else:
                yield from visit(child, prefix)

    yield from visit(tree, "")


def _blank_c(source: str) -> str:
    """The source with comments and literals turned into spaces (newlines kept)."""
    return _C_BLANKED.sub(lambda m: re.sub(r"[^\n]", " ", m.group()), source)


def c_functions(source: str, path: str) -> Iterator[Function]:
    """Every function definition of one C file (a brace scan, see the module docstring)."""
    text = _blank_c(source)
    depth = 0
    header_start = 0  # offset where the current file-level declaration starts
    opened_at = 0  # offset of the header of the function being read
    name = ""
    for i, ch in enumerate(text):
        if depth == 0 and ch == "\n" and text[header_start:i].lstrip().startswith("#"):
            header_start = i + 1  # a preprocessor line is a declaration of its own
        elif ch == "{":
            if depth == 0:
                header = text[header_start:i]
                found = _C_NAME_BEFORE_PAREN.search(header)
                name = found.group(1) if found and not _C_NOT_FUNCTION.search(header) else ""
                opened_at = header_start + len(header) - len(header.lstrip())
            depth += 1
        elif ch == "}":
            depth -= 1
            if depth == 0:
                if name:
                    first = text.count("\n", 0, opened_at) + 1
                    last = text.count("\n", 0, i) + 1
                    body = text[opened_at : i + 1].splitlines()
                    code = sum(1 for line in body if line.strip())
                    yield Function(last - first + 1, code, path, first, name)
                header_start = i + 1
        elif ch == ";" and depth == 0:
            header_start = i + 1


def longest(functions: Iterator[Function], most: int) -> list[Function]:
    """The `most` longest, longest first (ties in path and line order)."""
    return sorted(functions, key=lambda f: (-f.lines, f.path, f.line))[:most]


def table(title: str, functions: Sequence[Function]) -> str:
    rows = [f"| {title} | lines | code | where |", "| --- | ---: | ---: | --- |"]
    rows += [f"| `{f.name}` | {f.lines} | {f.code} | {f.path}:{f.line} |" for f in functions]
    return "\n".join(rows)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "paths",
        nargs="*",
        help="files or folders relative to --root (default: "
        f"{' '.join(DEFAULT_PY_PATHS)} for Python, {' '.join(DEFAULT_C_PATHS)} for C)",
    )
    p.add_argument(
        "--root", type=Path, default=Path("."), help="the checkout (default %(default)s)"
    )
    p.add_argument(
        "--most", type=int, default=DEFAULT_MOST, help="how many per language (default %(default)s)"
    )
    p.add_argument(
        "--lang", choices=("py", "c", "both"), default="both", help="(default %(default)s)"
    )
    return p


def _scan(root: Path, paths: Sequence[str], suffix: str) -> Iterator[Function]:
    scan = python_functions if suffix == ".py" else c_functions
    for path in source_files(root, paths, suffix):
        yield from scan(path.read_text(encoding="utf-8"), path.relative_to(root).as_posix())


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    tables = []
    if args.lang in ("py", "both"):
        found = _scan(args.root, args.paths or DEFAULT_PY_PATHS, ".py")
        tables.append(table("Python function", longest(found, args.most)))
    if args.lang in ("c", "both"):
        found = _scan(args.root, args.paths or DEFAULT_C_PATHS, ".c")
        tables.append(table("C function", longest(found, args.most)))
    print("\n\n".join(tables))
    return 0


if __name__ == "__main__":
    sys.exit(main())
