"""The C library drops a tracked lane whose weight is not finite (NaN or +inf).

Not reachable through pyroneld (it validates the maps and owns the tracker), so a small C
program pokes the caller-owned tracker struct and checks the next frame's cache; it is
compiled here from the library's sources with the system C compiler.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SOURCE = Path(__file__).resolve().parent / "c" / "cache_nonfinite_weight.c"


def test_nonfinite_weight_leaves_the_cache(tmp_path: Path) -> None:
    cc = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    if cc is None:
        pytest.skip("no C compiler (cc, gcc or clang) on PATH")
    library = sorted((REPO / "libroneld" / "src").glob("*.c"))
    exe = tmp_path / "cache_nonfinite_weight"
    subprocess.run(
        [
            cc,
            "-std=c99",
            "-O1",
            f"-I{REPO / 'libroneld' / 'include'}",
            *map(str, library),
            str(SOURCE),
            "-lm",
            "-o",
            str(exe),
        ],
        check=True,
    )
    run = subprocess.run([str(exe)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
