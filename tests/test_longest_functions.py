"""``tools/dev/longest_functions.py``: function lengths counted by hand on small sources."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
_SPEC = importlib.util.spec_from_file_location(
    "longest_functions", REPO / "tools" / "dev" / "longest_functions.py"
)
assert _SPEC is not None and _SPEC.loader is not None
lf = importlib.util.module_from_spec(_SPEC)
sys.modules["longest_functions"] = lf
_SPEC.loader.exec_module(lf)

PY = '''"""Module docstring."""


def outer(a):
    """Two lines
    of docstring."""
    # a comment

    def inner():
        return a

    return inner


class Box:
    @property
    def size(self):
        return 1
'''

C = """/* file comment { not a brace } */
#include <stddef.h>
static const int table[] = {1, 2, 3};
struct point {
    int x;
};

static int add(int a,
               int b)
{
    /* "}" in a comment */
    const char *s = "{";
    return a + b + (s != NULL);
}

int main(void)
{
    return add(1, 2);
}
"""


def test_python_lengths_and_code_lines() -> None:
    found = {f.name: f for f in lf.python_functions(PY, "m.py")}
    assert sorted(found) == ["Box.size", "outer", "outer.inner"]
    outer = found["outer"]
    # def at line 4, return at line 12: 9 lines; less 2 docstring, 1 comment, 2 blank lines
    assert (outer.line, outer.lines, outer.code) == (4, 9, 4)
    assert (found["outer.inner"].lines, found["outer.inner"].code) == (2, 2)
    assert (found["Box.size"].line, found["Box.size"].lines) == (17, 2)  # decorator not counted


def test_c_brace_scan() -> None:
    found = {f.name: f for f in lf.c_functions(C, "m.c")}
    # the array initialiser and the struct are not functions; braces in comments and
    # strings do not count
    assert sorted(found) == ["add", "main"]
    add = found["add"]
    # signature at line 8 to the closing brace at line 14: 7 lines, 1 of them a comment only
    assert (add.line, add.lines, add.code) == (8, 7, 6)
    assert (found["main"].line, found["main"].lines) == (16, 4)


def test_longest_orders_by_length_then_place() -> None:
    fs = [lf.Function(3, 3, "b.py", 1, "x"), lf.Function(5, 5, "a.py", 9, "y")]
    fs.append(lf.Function(3, 2, "a.py", 4, "z"))
    assert [f.name for f in lf.longest(iter(fs), 2)] == ["y", "z"]
