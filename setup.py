"""Build of pyroneld's extension modules (metadata lives in pyproject.toml).

libroneld's C sources are compiled once into a static helper library with the
library's own C99 flags (setuptools build_clib) and linked into each Cython
extension, so the Python package runs exactly the code the firmware runs. Each
module takes from the archive only the objects it calls; libroneld has no static
mutable data, so the copies in two modules cannot disagree (a tracker struct made
by _core is processed by _bench's copy of roneld_process).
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

# One extension per module, each a .pyx of pyroneld/ (plus C sources of its own):
# _header (the header's values), _core (the structs and the tracker), _stages (the pipeline
# stages), _bench (the timers and the floor pass) and _testhooks (the test suite's hook).
MODULES = {
    "_header": [],
    "_core": [],
    "_stages": [],
    "_bench": ["pyroneld/_floor.c"],
    "_testhooks": [],
}
# The LDW's per-cycle kernels, one per .pyx of ldw_demo/ (they use no libroneld): _packing (a
# message's bytes, counter and CRC), _ground_fit (a lane's points on the road and its fit) and
# _lane_filter (the Kalman filter of the lane position, its gates and start rules).
LDW_MODULES = ["_packing", "_ground_fit", "_lane_filter"]
# They repeat the Python reference's double arithmetic operation for operation, so that every
# float and every CAN byte is the same: no fused multiply-add (contracting a * b + c rounds
# once instead of twice), no fast-math, and the C library's pow, sin, cos, asin and sqrt
# called as Python's math and ** call them (as builtins the compiler turns pow(x, 2.0) into
# x * x, which the library's pow does not always round alike).
LDW_CFLAGS = ["-O3", "-ffp-contract=off", "-fno-builtin"]
extensions = [
    Extension(
        f"pyroneld.{name}",
        sources=[f"pyroneld/{name}.pyx", *extra],
        include_dirs=INCLUDE + ["pyroneld"],
        extra_compile_args=["-O3"],
    )
    for name, extra in MODULES.items()
] + [
    Extension(f"ldw_demo.{name}", sources=[f"ldw_demo/{name}.pyx"], extra_compile_args=LDW_CFLAGS)
    for name in LDW_MODULES
]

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
        extensions,
        language_level=3,
        compiler_directives={"boundscheck": False, "wraparound": False, "embedsignature": True},
    ),
)
