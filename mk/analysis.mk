# mk/analysis.mk - static analysis of libroneld/src (docs/EMBEDDED.md).
#   make static-analysis  cppcheck with the MISRA C 2012 addon, and clang-tidy

.PHONY: static-analysis

CPPCHECK_FLAGS := --addon=misra --std=c99 --enable=warning,style,performance,portability \
  --error-exitcode=1 --inline-suppr --quiet --platform=arm32-wchar_t4 -URONELD_USER_CONFIG_FILE \
  --suppressions-list=tools/embedded/cppcheck-suppressions.txt

ARM_NEWLIB_INC ?= /usr/lib/arm-none-eabi/include
DSP_SRCS := libroneld/src/roneld_threshold.c libroneld/src/roneld_extract.c

static-analysis:
	@command -v cppcheck >/dev/null || { echo "static-analysis: cppcheck not found (Debian: cppcheck)"; exit 1; }
	@command -v clang-tidy >/dev/null || { echo "static-analysis: clang-tidy not found (Debian: clang-tidy)"; exit 1; }
	cppcheck $(CPPCHECK_FLAGS) $(LIB_CPPFLAGS) -Ilibroneld/src $(LIB_SRCS)
	clang-tidy --config-file=tools/embedded/clang-tidy.yaml --quiet $(LIB_SRCS) -- -std=c99 $(LIB_CPPFLAGS) 2>&1 \
	  | grep -v -E '^[0-9]+ warnings? generated\.$$'; test $${PIPESTATUS[0]} -eq 0
	@# the Armv7E-M SIMD scan (RONELD_USE_DSP) is compiled only for Cortex-M: its two files again,
	@# for that target, when newlib's headers are there
	if [ -d $(ARM_NEWLIB_INC) ]; then \
	  clang-tidy --config-file=tools/embedded/clang-tidy.yaml --quiet $(DSP_SRCS) -- -std=c99 \
	    $(LIB_CPPFLAGS) --target=arm-none-eabi -mcpu=cortex-m7 -mthumb -mfloat-abi=hard \
	    -isystem $(ARM_NEWLIB_INC) -DRONELD_USE_DSP=1 2>&1 \
	    | grep -v -E '^[0-9]+ warnings? generated\.$$'; test $${PIPESTATUS[0]} -eq 0; \
	else echo "static-analysis: $(ARM_NEWLIB_INC) missing, DSP scan not checked by clang-tidy"; fi
	@echo "static-analysis: cppcheck (MISRA C:2012 addon) and clang-tidy clean on $(words $(LIB_SRCS)) files"
