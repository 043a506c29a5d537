"""Build of the pyroneld._core extension (metadata lives in pyproject.toml).

libroneld's C sources are compiled into a static helper library with the
library's own C99 flags (setuptools build_clib) and linked into the Cython
extension, so the Python package runs exactly the code the firmware runs.
"""

import platform
from pathlib import Path

from Cython.Build import cythonize
from setuptools import Extension, setup

ROOT = Path(__file__).parent
LIB_SOURCES = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "libroneld" / "src").glob("*.c"))
INCLUDE = ["libroneld/include"]

# -O3 lets the compiler vectorise the map scans; -std=c99 as on the firmware.
LIB_CFLAGS = ["-std=c99", "-O3", "-fno-math-errno"]
# On x86-64 the scanning kernels also get an AVX2 version, chosen at load time
# (libroneld/src/roneld_internal.h, RONELD_KERNEL): the wheel still runs anywhere.
LIB_MACROS = [("RONELD_X86_DISPATCH", "1")] if platform.machine() in ("x86_64", "AMD64") else []

extension = Extension(
    "pyroneld._core",
    sources=["pyroneld/_core.pyx", "pyroneld/_floor.c"],
    include_dirs=INCLUDE + ["pyroneld"],
    extra_compile_args=["-O3"],
)

setup(
    libraries=[
        (
            "roneld",
            {
                "sources": LIB_SOURCES,
                "include_dirs": INCLUDE,
                "cflags": LIB_CFLAGS,
                "macros": LIB_MACROS,
            },
        )
    ],
    ext_modules=cythonize(
        [extension],
        language_level=3,
        compiler_directives={"boundscheck": False, "wraparound": False, "embedsignature": True},
    ),
)
