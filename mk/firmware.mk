# mk/firmware.mk - the Cortex-M builds of libroneld and their runs (docs/EMBEDDED.md).
#   make firmware         cross-build build/cortex-m4f/libroneld.a and build/cortex-m7/libroneld.a
#                         and fail on heap use, double precision, .text > 16 KiB,
#                         sizeof(roneld_tracker_t) > 8 KiB or stack > 1 KiB; prints a footprint table
#   make test-m7          golden frames on QEMU mps2-an500 (Cortex-M7) and mps2-an386 (Cortex-M4F);
#                         skips with a message when arm-none-eabi-gcc or qemu-system-arm is missing
#   make m7-cost          instructions per frame counted by QEMU (-icount) on the Cortex-M7 image
#                         (COST_ARCH=cortex-m4f: the M4F image), uint8 and float32, whole frame and
#                         threshold pass
# The host side of the golden data (tools/embedded/golden_gen.c) is built here too. Fuzzing,
# static analysis and the worst-case check have their own fragments (fuzz.mk, analysis.mk,
# worst_case.mk).

ARM_PREFIX ?= arm-none-eabi-
ARM_CC := $(ARM_PREFIX)gcc
ARM_AR := $(ARM_PREFIX)ar
QEMU_ARM ?= qemu-system-arm
QEMU_TIMEOUT ?= 120
FW_HAVE_ARM := $(shell command -v $(ARM_CC) >/dev/null 2>&1 && echo yes)
FW_HAVE_QEMU := $(shell command -v $(QEMU_ARM) >/dev/null 2>&1 && echo yes)

FW_ARCHS := cortex-m4f cortex-m7
# Cortex-M7 is built for its single-precision FPU (fpv5-sp-d16): a double would show up as
# a call to a helper instead of hiding in the double-precision unit some M7 parts have.
FW_CPU_cortex-m4f := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
FW_CPU_cortex-m7 := -mcpu=cortex-m7 -mthumb -mfpu=fpv5-sp-d16 -mfloat-abi=hard
FW_BOARD_cortex-m4f := mps2-an386
FW_BOARD_cortex-m7 := mps2-an500
# The boards' 16 MiB PSRAM (QEMU hw/arm/mps2.c), outside the linker map: m7-cost keeps its
# float32 maps (5.5 MB) there.
FW_PSRAM_cortex-m4f := 0x21000000U
FW_PSRAM_cortex-m7 := 0x60000000U
# FW_LIB_DEFS=-DRONELD_USE_DSP=0 builds the portable scan instead of the Armv7E-M SIMD one
# (the objects do not depend on it: rm -rf build/cortex-m*/obj first).
FW_LIB_DEFS ?=
FW_OPT := -Os -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su
FW_LDFLAGS := -T firmware/mps2.ld -nostartfiles -nostdlib -Wl,--gc-sections
FW_LDLIBS := -lm -lc -lgcc
FW_INC := $(LIB_CPPFLAGS) -Ifirmware -I$(TESTSUPPORT) -Ibuild/golden
FW_HARNESS := firmware/startup.c firmware/semihost.c
FW_TEST_SRCS := $(FW_HARNESS) firmware/stack_meter.c firmware/test_main.c
FW_HARNESS_HDRS := $(wildcard firmware/*.h) $(TESTSUPPORT_HDRS)
# Budgets of an ECU integration (docs/EMBEDDED.md keeps the table).
FW_BUDGET_TEXT := 16384
FW_BUDGET_TRACKER := 8192
FW_BUDGET_STACK := 1024

# Golden data: synthetic drive frames, K x H x W at half the CULane sample's 4 x 351 x 976.
GOLDEN_DIMS := 4 176 488
GOLDEN_FRAMES := 8
GOLDEN_SEED := 1
GOLDEN_DIR := build/golden

.PHONY: firmware test-m7 fw-require-arm m7-cost

fw-require-arm:
	@if [ "$(FW_HAVE_ARM)" != yes ]; then \
	  echo "firmware: $(ARM_CC) not found (Debian: apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi)"; \
	  exit 1; fi

define FW_ARCH_RULES
build/$(1)/obj/%.o: libroneld/src/%.c $$(LIB_HDRS) | fw-require-arm
	@mkdir -p $$(@D)
	$$(ARM_CC) $$(FW_CPU_$(1)) $$(STRICT_CFLAGS) $$(FW_OPT) $$(FW_LIB_DEFS) $$(LIB_CPPFLAGS) -c $$< -o $$@

build/$(1)/libroneld.a: $$(patsubst libroneld/src/%.c,build/$(1)/obj/%.o,$$(LIB_SRCS))
	@rm -f $$@
	$$(ARM_AR) rcs $$@ $$^

build/$(1)/harness/%.o: firmware/%.c $$(FW_HARNESS_HDRS) $$(LIB_HDRS) | fw-require-arm
	@mkdir -p $$(@D)
	$$(ARM_CC) $$(FW_CPU_$(1)) $$(STRICT_CFLAGS) -Os -ffunction-sections -fdata-sections $$(FW_INC) \
	  -DCOST_F32_BASE=$$(FW_PSRAM_$(1)) -c $$< -o $$@

build/$(1)/harness/%.o: tools/embedded/%.c $$(LIB_HDRS) | fw-require-arm
	@mkdir -p $$(@D)
	$$(ARM_CC) $$(FW_CPU_$(1)) $$(STRICT_CFLAGS) -Os -ffunction-sections -fdata-sections $$(FW_INC) -c $$< -o $$@

build/$(1)/harness/%.o: $$(TESTSUPPORT)/%.c $$(TESTSUPPORT_HDRS) $$(LIB_HDRS) | fw-require-arm
	@mkdir -p $$(@D)
	$$(ARM_CC) $$(FW_CPU_$(1)) $$(STRICT_CFLAGS) -Os -ffunction-sections -fdata-sections $$(FW_INC) -c $$< -o $$@

build/$(1)/harness/golden_data.o: $$(GOLDEN_DIR)/golden_data.c $$(TESTSUPPORT)/golden.h | fw-require-arm
	@mkdir -p $$(@D)
	$$(ARM_CC) $$(FW_CPU_$(1)) -std=c99 -Os -fdata-sections $$(FW_INC) -c $$< -o $$@

build/$(1)/link_probe.elf: build/$(1)/harness/link_probe.o build/$(1)/harness/startup.o \
		build/$(1)/harness/semihost.o build/$(1)/libroneld.a firmware/mps2.ld
	$$(ARM_CC) $$(FW_CPU_$(1)) $$(FW_LDFLAGS) -Wl,-Map=$$@.map $$(filter %.o %.a,$$^) $$(FW_LDLIBS) -o $$@

# The checks: footprint.py exits non-zero past a budget, and the stamp is not written.
build/$(1)/footprint.txt: build/$(1)/libroneld.a build/$(1)/link_probe.elf \
		build/$(1)/harness/sizeof_probe.o tools/embedded/footprint.py
	$$(PYTHON) tools/embedded/footprint.py --arch $(1) --tool-prefix $$(ARM_PREFIX) \
	  --lib build/$(1)/libroneld.a --objdir build/$(1)/obj --elf build/$(1)/link_probe.elf \
	  --sizeof-obj build/$(1)/harness/sizeof_probe.o --headers libroneld/include \
	  --max-text $$(FW_BUDGET_TEXT) --max-tracker $$(FW_BUDGET_TRACKER) \
	  --max-stack $$(FW_BUDGET_STACK) --out $$@.tmp
	@mv $$@.tmp $$@

build/$(1)/cost.elf: build/$(1)/harness/cost_main.o build/$(1)/harness/synth_maps.o \
		build/$(1)/harness/synth_lanes.o \
		build/$(1)/harness/startup.o build/$(1)/harness/semihost.o build/$(1)/libroneld.a firmware/mps2.ld
	$$(ARM_CC) $$(FW_CPU_$(1)) $$(FW_LDFLAGS) $$(filter %.o %.a,$$^) $$(FW_LDLIBS) -o $$@

build/$(1)/test.elf: $$(patsubst firmware/%.c,build/$(1)/harness/%.o,$$(FW_TEST_SRCS)) \
		build/$(1)/harness/golden_run.o build/$(1)/harness/golden_data.o build/$(1)/libroneld.a \
		firmware/mps2.ld
	$$(ARM_CC) $$(FW_CPU_$(1)) $$(FW_LDFLAGS) -Wl,-Map=$$@.map $$(filter %.o %.a,$$^) $$(FW_LDLIBS) -o $$@
endef
$(foreach a,$(FW_ARCHS),$(eval $(call FW_ARCH_RULES,$(a))))

firmware: $(foreach a,$(FW_ARCHS),build/$(a)/footprint.txt)
	@for a in $(FW_ARCHS); do cat build/$$a/footprint.txt; echo; done

# ---------------------------------------------------------------- golden data (host build)
$(GOLDEN_DIR)/golden_gen: tools/embedded/golden_gen.c $(TESTSUPPORT)/synth_maps.c \
		$(TESTSUPPORT)/golden_run.c $(TESTSUPPORT_HDRS) build/host/libroneld.a
	@mkdir -p $(@D)
	$(CC) -std=c99 -O2 -Wall -Wextra -Werror $(LIB_CPPFLAGS) -I$(TESTSUPPORT) \
	  tools/embedded/golden_gen.c $(TESTSUPPORT)/synth_maps.c $(TESTSUPPORT)/golden_run.c \
	  build/host/libroneld.a -lm -o $@

$(GOLDEN_DIR)/golden_data.c: $(GOLDEN_DIR)/golden_gen
	$< $@.tmp $(GOLDEN_DIMS) $(GOLDEN_FRAMES) $(GOLDEN_SEED)
	@mv $@.tmp $@

# ---------------------------------------------------------------- QEMU runs
QEMU_ARGS := -nographic -semihosting-config enable=on,target=native -monitor none -serial none

test-m7:
ifeq ($(FW_HAVE_ARM)$(FW_HAVE_QEMU),yesyes)
	@$(MAKE) --no-print-directory firmware build/cortex-m7/test.elf build/cortex-m4f/test.elf
	@for a in $(FW_ARCHS); do \
	  case $$a in cortex-m7) board=$(FW_BOARD_cortex-m7);; *) board=$(FW_BOARD_cortex-m4f);; esac; \
	  echo "test-m7: $$a on QEMU $$board"; \
	  timeout $(QEMU_TIMEOUT) $(QEMU_ARM) -M $$board $(QEMU_ARGS) -kernel build/$$a/test.elf \
	    </dev/null 2>&1 | sed "s/^/  [$$a] /"; \
	  rc=$${PIPESTATUS[0]}; \
	  if [ $$rc -ne 0 ]; then echo "test-m7: FAILED on $$a (exit status $$rc)"; exit 1; fi; \
	done; echo "test-m7: PASS on cortex-m7 (mps2-an500) and cortex-m4f (mps2-an386)"
else
	@echo "test-m7: SKIPPED: needs $(ARM_CC) and $(QEMU_ARM)" \
	  "(Debian: gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm)"
endif

# Instructions per frame on the Cortex-M7 image: QEMU's -icount shift=0 runs one
# instruction per virtual ns (docs/EMBEDDED.md, "Per-frame cost on a Cortex-M7").
# COST_ARCH=cortex-m4f runs the same frames on the Cortex-M4F image.
COST_ARCH ?= cortex-m7
m7-cost: fw-require-arm build/$(COST_ARCH)/cost.elf
	@command -v $(QEMU_ARM) >/dev/null || { echo "m7-cost: $(QEMU_ARM) not found"; exit 1; }
	timeout 1200 $(QEMU_ARM) -M $(FW_BOARD_$(COST_ARCH)) $(QEMU_ARGS) -icount shift=0 \
	  -kernel build/$(COST_ARCH)/cost.elf </dev/null
