"""Memory promises: no heap function and no double-precision libm call in libroneld,
and the tracker's size with the default limits (the firmware budget is 8 KiB)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

import pyroneld
from pyroneld import _core

REPO = Path(__file__).resolve().parents[2]
SOURCES = sorted((REPO / "libroneld" / "src").glob("*.c"))
HEAP = {"malloc", "calloc", "realloc", "free", "aligned_alloc", "posix_memalign"}
# double-precision libm functions whose float versions (sqrtf, ...) the library must use
DOUBLE_MATH = {"sqrt", "exp", "log", "atan2", "cos", "sin", "tan", "fabs", "floor", "pow"}
TRACKER_BUDGET = 8 * 1024  # bytes: the firmware budget with the default limits


@pytest.fixture(scope="module")
def undefined_symbols(tmp_path_factory) -> set[str]:
    cc = shutil.which("cc") or shutil.which("gcc")
    nm = shutil.which("nm")
    if cc is None or nm is None:
        pytest.skip("no C compiler or nm on PATH")
    out = tmp_path_factory.mktemp("objs")
    symbols: set[str] = set()
    for src in SOURCES:
        obj = out / (src.stem + ".o")
        subprocess.run(
            [
                cc,
                "-std=c99",
                "-O2",
                "-I",
                str(REPO / "libroneld" / "include"),
                "-c",
                str(src),
                "-o",
                str(obj),
            ],
            check=True,
        )
        listing = subprocess.run([nm, "-u", str(obj)], check=True, capture_output=True, text=True)
        symbols |= {line.split()[-1] for line in listing.stdout.splitlines() if line.strip()}
    return symbols


def test_library_objects_reference_no_heap_function(undefined_symbols: set[str]) -> None:
    assert not (undefined_symbols & HEAP), undefined_symbols & HEAP


def test_library_objects_use_only_single_precision_math(undefined_symbols: set[str]) -> None:
    assert not (undefined_symbols & DOUBLE_MATH), undefined_symbols & DOUBLE_MATH
    assert undefined_symbols & {"sqrtf", "atan2f"}  # the float versions are what it calls


def test_tracker_struct_size_with_default_limits() -> None:
    print(f"sizeof(roneld_tracker_t) = {_core.TRACKER_SIZE} bytes")
    assert (pyroneld.MAX_MAPS, pyroneld.MAX_TRACKS, pyroneld.MAX_POINTS) == (4, 32, 20)
    assert _core.TRACKER_SIZE <= TRACKER_BUDGET
