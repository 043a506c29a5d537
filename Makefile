# Top-level build of roneld. The two set-up commands of the README:
#   make demo   - the LDW demo on its built-in synthetic drive, into out/
#   make test   - every test (creates .venv in the repo on first use)
# Other targets: lib, lib-clang, firmware, test-m7, test-vcan, fuzz, bench, dist-check, cmake-check,
# format, lint, clean.
# Feature fragments live in mk/*.mk and are included at the end.

SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
VPIP := $(VENV)/bin/pip

LIB_SRCS := $(sort $(wildcard libroneld/src/*.c))
LIB_HDRS := $(wildcard libroneld/include/*.h) $(wildcard libroneld/src/*.h)
# C test support shared by firmware/ and tools/embedded/ (it includes only libroneld/include).
TESTSUPPORT := tools/testsupport
TESTSUPPORT_HDRS := $(wildcard $(TESTSUPPORT)/*.h)

# Strict flags: the library must build warning-free with gcc and clang.
STRICT_CFLAGS := -std=c99 -Wall -Wextra -pedantic -Wconversion -Wdouble-promotion -Wshadow \
                 -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wvla -Werror
HOST_CFLAGS ?= -O2 -g
LIB_CPPFLAGS := -Ilibroneld/include

.PHONY: all lib lib-clang test demo clean venv dist-check cmake-check check-heap sizeof format lint \
	bench py-checks
all: lib

# ---------------------------------------------------------------- host library
build/host/obj/%.o: libroneld/src/%.c $(LIB_HDRS)
	@mkdir -p $(@D)
	$(CC) $(STRICT_CFLAGS) $(HOST_CFLAGS) $(LIB_CPPFLAGS) -c $< -o $@

build/host/libroneld.a: $(patsubst libroneld/src/%.c,build/host/obj/%.o,$(LIB_SRCS))
	@rm -f $@
	$(AR) rcs $@ $^

lib: build/host/libroneld.a

build/host-clang/obj/%.o: libroneld/src/%.c $(LIB_HDRS)
	@mkdir -p $(@D)
	clang $(STRICT_CFLAGS) $(HOST_CFLAGS) $(LIB_CPPFLAGS) -c $< -o $@

build/host-clang/libroneld.a: $(patsubst libroneld/src/%.c,build/host-clang/obj/%.o,$(LIB_SRCS))
	@rm -f $@
	$(AR) rcs $@ $^

lib-clang: build/host-clang/libroneld.a

# ---------------------------------------------------------------- memory report
build/host/roneld_sizeof: tools/roneld_sizeof.c $(LIB_HDRS)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror $(LIB_CPPFLAGS) $< -o $@

sizeof: build/host/roneld_sizeof
	@$<

# No heap, ever: the library's objects must not reference an allocator.
check-heap: lib
	@if nm -u build/host/obj/*.o | grep -E '\b(malloc|calloc|realloc|free)$$'; then \
	    echo "libroneld references a heap function" >&2; exit 1; \
	else echo "check-heap: libroneld references no heap function"; fi

# ---------------------------------------------------------------- Python
# .venv holds an editable install of the package with every extra ([test]): the extension is
# built in place (pyroneld/_*.so, one per .pyx), so `import pyroneld` works from the repository root as
# well as from anywhere else. It is rebuilt only when a file the build reads changes (the
# stamp); `make dist-check` proves what `pip install` builds from the source release.
VENV_STAMP := $(VENV)/.roneld-installed
# pyroneld's extension modules and the LDW's compiled kernels (ldw_demo/_*.pyx).
PYX_SRCS := $(shell find pyroneld ldw_demo -name '*.pyx')
PKG_BUILD_SRCS := pyproject.toml setup.py MANIFEST.in $(LIB_SRCS) $(LIB_HDRS) $(PYX_SRCS) \
  $(filter-out $(PYX_SRCS:.pyx=.c),$(shell find pyroneld ldw_demo -name '*.pxd' -o -name '*.pxi' -o -name '*.c' -o -name '*.h'))

$(VPY):
	$(PYTHON) -m venv $(VENV)
	$(VPIP) install --quiet --upgrade pip

$(VENV_STAMP): $(PKG_BUILD_SRCS) | $(VPY)
	$(VPIP) install --quiet 'setuptools>=77' 'Cython>=3.0'
	$(VPIP) install --quiet --no-build-isolation --editable '.[test]'
	@touch $@

venv: $(VENV_STAMP)

# The source release: sdist and wheel built, checked (check-manifest, twine, contents) and the
# sdist installed into a fresh venv outside the repository for a smoke test (tools/dist_check.py).
dist-check: venv
	$(VPY) tools/dist_check.py --outdir build/dist

# libroneld's CMake project as an integrator uses it (tools/cmake_check.sh).
cmake-check:
	tools/cmake_check.sh

# clang is part of the promise (warning-free with gcc and clang); CI installs it.
CLANG := $(shell command -v clang 2>/dev/null)

# In CI (CI=true) every check below is required; elsewhere a check whose tools
# are missing is skipped with a message.
define optional_step
	@if $(2); then $(MAKE) --no-print-directory $(3); \
	elif [ "$$CI" = true ]; then echo "$(1): required in CI but its tools are missing" >&2; exit 1; \
	else echo "$(1): skipped (tools missing: $(4))"; fi
endef

HAVE_CLANG := command -v clang >/dev/null
HAVE_ARM := command -v arm-none-eabi-gcc >/dev/null && command -v qemu-system-arm >/dev/null
HAVE_ANALYZERS := command -v cppcheck >/dev/null && command -v clang-tidy >/dev/null
HAVE_FUZZER := command -v clang >/dev/null && echo 'int LLVMFuzzerTestOneInput(const char*d,long n){return 0;}' \
	| clang -x c -fsanitize=fuzzer -o /dev/null - >/dev/null 2>&1
HAVE_VALGRIND := command -v valgrind >/dev/null
HAVE_CMAKE := command -v cmake >/dev/null && command -v pkg-config >/dev/null \
	&& command -v arm-none-eabi-gcc >/dev/null

# The suite runs on every core (pytest-xdist); a test file stays on one worker, so its
# module fixtures (the synthetic drives, the VM) are built once; the longest files start first
# (tests/conftest.py) and the ten slowest tests are listed. The VM runner's own tests
# (vm_harness: four VM boots) are left to `make test-vcan`. PYTEST_PARALLEL= runs it all serially.
PYTEST_PARALLEL ?= -n auto --dist loadfile --durations=10 -m "not vm_harness"

# The README's test command: every test and every check of the project's promises. The
# suite first, then the other checks side by side on every core (TEST_JOBS; each writes its
# own build/ folder, and its output is printed whole when it ends); the longest go first.
TEST_JOBS ?= $(shell nproc 2>/dev/null || echo 2)
TEST_CHECKS := check-dist check-mutation check-fuzz check-static check-worst-case \
  check-cmake check-m7 check-py
.PHONY: test $(TEST_CHECKS)

test: lib check-heap sizeof venv
	$(call optional_step,clang build,$(HAVE_CLANG),lib-clang,clang)
	$(VENV)/bin/pytest $(PYTEST_PARALLEL)
	$(MAKE) --no-print-directory -j$(TEST_JOBS) --output-sync=target $(TEST_CHECKS)

check-py:
	$(MAKE) --no-print-directory py-checks
check-dist:
	$(MAKE) --no-print-directory dist-check
check-mutation:
	$(MAKE) --no-print-directory mutation-ci
check-cmake:
	$(call optional_step,cmake-check,$(HAVE_CMAKE),cmake-check,cmake pkg-config arm-none-eabi-gcc)
check-m7:
	$(call optional_step,test-m7,$(HAVE_ARM),test-m7,arm-none-eabi-gcc qemu-system-arm)
check-static:
	$(call optional_step,static-analysis,$(HAVE_ANALYZERS),static-analysis,cppcheck clang-tidy)
check-fuzz:
	$(MAKE) --no-print-directory fuzz-regress
	$(call optional_step,fuzz,$(HAVE_FUZZER),fuzz,clang with libFuzzer)
check-worst-case:
	$(call optional_step,worst-case,$(HAVE_VALGRIND),worst-case,valgrind)

# Benchmarks (docs/BENCHMARKS.md): never part of `make test`.
SAMPLE ?= ../shared/data/culane-sample
bench: venv
	$(VENV)/bin/pyroneld bench $(SAMPLE) --repeats 50
	$(VPY) tools/bench/dump_frames.py $(SAMPLE) build/bench/sample.raw
	$(CC) -std=c99 -O3 -fno-math-errno -DRONELD_X86_DISPATCH=1 $(LIB_CPPFLAGS) -Ipyroneld $(LIB_SRCS) \
	  pyroneld/_floor.c tools/bench/roneld_bench.c -o build/bench/roneld_bench -lm
	build/bench/roneld_bench build/bench/sample.raw 20
	build/bench/roneld_bench build/bench/sample.raw 20 f32
	$(CC) -std=c99 -O2 $(LIB_CPPFLAGS) -I$(TESTSUPPORT) tools/bench/bench_lanes_in.c \
	  $(TESTSUPPORT)/synth_lanes.c $(LIB_SRCS) -o build/bench/bench_lanes_in -lm
	build/bench/bench_lanes_in
	$(CC) -std=c99 -O3 tools/bench/streams.c -o build/bench/streams
	build/bench/streams

# Every C file of the repository, in one style (.clang-format).
C_FORMAT_FILES = $(wildcard libroneld/include/*.h libroneld/src/*.[ch] firmware/*.[ch] fuzz/*.c \
	tools/*.c tools/embedded/*.c tools/testsupport/*.[ch] tools/bench/*.[ch] pyroneld/_floor.[ch])

format:
	clang-format -i $(C_FORMAT_FILES)
	$(VENV)/bin/ruff format pyroneld ldw_demo tests tools setup.py

lint:
	clang-format --dry-run --Werror $(C_FORMAT_FILES)
	$(VENV)/bin/ruff check pyroneld ldw_demo tests tools setup.py
	$(MAKE) --no-print-directory py-checks

# The Python layers' dependency rule (import-linter, pyproject.toml), mypy, and stubtest so that
# the stubs (pyroneld/_*.pyi, ldw_demo/_*.pyi) cannot drift from the built extension modules,
# one per .pyx (docs/ARCHITECTURE.md). The stubtest script (not `python -m`, which would put the source tree
# first) imports the installed extensions.
EXT_MODULES := $(sort $(subst /,.,$(PYX_SRCS:.pyx=)))
py-checks:
	$(VENV)/bin/lint-imports
	$(VENV)/bin/mypy pyroneld ldw_demo
	$(VENV)/bin/stubtest $(EXT_MODULES) --allowlist tools/stubtest_allowlist.txt

clean:
	rm -rf build out $(PYX_SRCS:.pyx=.c) pyroneld/*.so ldw_demo/*.so *.egg-info $(VENV_STAMP)

-include mk/*.mk
