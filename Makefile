# Top-level build of roneld. The two set-up commands of the README:
#   make demo   - the LDW demo on its built-in synthetic drive, into out/
#   make test   - every test (creates .venv in the repo on first use)
# Other targets: lib, lib-clang, firmware, test-m7, test-vcan, fuzz, bench, format, lint, clean.
# Feature fragments live in mk/*.mk and are included at the end.

SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
VPIP := $(VENV)/bin/pip

LIB_SRCS := $(sort $(wildcard libroneld/src/*.c))
LIB_HDRS := $(wildcard libroneld/include/*.h) $(wildcard libroneld/src/*.h)

# Strict flags: the library must build warning-free with gcc and clang (issue 2).
STRICT_CFLAGS := -std=c99 -Wall -Wextra -pedantic -Wconversion -Wdouble-promotion -Wshadow \
                 -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wvla -Werror
HOST_CFLAGS ?= -O2 -g
LIB_CPPFLAGS := -Ilibroneld/include

.PHONY: all lib lib-clang test demo clean venv check-heap sizeof format lint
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

clean:
	rm -rf build out pyroneld/_core.c pyroneld/*.so *.egg-info

-include mk/*.mk
