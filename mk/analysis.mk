# mk/analysis.mk - static analysis of libroneld/src (docs/EMBEDDED.md).
#   make static-analysis  cppcheck with the MISRA C 2012 addon, and clang-tidy

.PHONY: static-analysis

CPPCHECK_FLAGS := --addon=misra --std=c99 --enable=warning,style,performance,portability \
  --error-exitcode=1 --inline-suppr --quiet --platform=arm32-wchar_t4 -URONELD_USER_CONFIG_FILE \
  --suppressions-list=tools/embedded/cppcheck-suppressions.txt

static-analysis:
	@command -v cppcheck >/dev/null || { echo "static-analysis: cppcheck not found (Debian: cppcheck)"; exit 1; }
	@command -v clang-tidy >/dev/null || { echo "static-analysis: clang-tidy not found (Debian: clang-tidy)"; exit 1; }
	cppcheck $(CPPCHECK_FLAGS) $(LIB_CPPFLAGS) -Ilibroneld/src $(LIB_SRCS)
	clang-tidy --config-file=tools/embedded/clang-tidy.yaml --quiet $(LIB_SRCS) -- -std=c99 $(LIB_CPPFLAGS) 2>&1 \
	  | grep -v -E '^[0-9]+ warnings? generated\.$$'; test $${PIPESTATUS[0]} -eq 0
	@echo "static-analysis: cppcheck (MISRA C:2012 addon) and clang-tidy clean on $(words $(LIB_SRCS)) files"
