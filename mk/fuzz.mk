# mk/fuzz.mk - fuzzing of libroneld's public API (docs/EMBEDDED.md).
#   make fuzz             libFuzzer run of FUZZ_SECONDS (default 60) and the regression inputs
#   make fuzz-regress     replay fuzz/regressions/ and fuzz/corpus/ (ASan + UBSan build, no
#                         libFuzzer needed)
# Both builds define RONELD_DEBUG, so the library's own invariant checks (RONELD_ASSERT) run.

.PHONY: fuzz fuzz-regress

FUZZ_SECONDS ?= 60
FUZZ_CC ?= clang
FUZZ_MAX_LEN := 16384
# float-cast-overflow: part of clang's "undefined" but not of gcc's, so named explicitly
FUZZ_SAN := -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
FUZZ_DEFS := -DRONELD_DEBUG
FUZZ_INPUTS = $(shell find fuzz/regressions fuzz/corpus -type f ! -name '*.md' | sort)

build/fuzz/fuzz_roneld: fuzz/fuzz_roneld.c $(LIB_SRCS) $(LIB_HDRS)
	@mkdir -p $(@D)
	$(FUZZ_CC) -std=c99 -g -O1 -fsanitize=fuzzer $(FUZZ_SAN) $(FUZZ_DEFS) $(LIB_CPPFLAGS) \
	  fuzz/fuzz_roneld.c $(LIB_SRCS) -lm -o $@

build/fuzz/replay: fuzz/fuzz_roneld.c fuzz/replay_main.c $(LIB_SRCS) $(LIB_HDRS)
	@mkdir -p $(@D)
	$(CC) -std=c99 -g -O1 $(FUZZ_SAN) $(FUZZ_DEFS) $(LIB_CPPFLAGS) fuzz/replay_main.c fuzz/fuzz_roneld.c \
	  $(LIB_SRCS) -lm -o $@

fuzz-regress: build/fuzz/replay
	$< $(FUZZ_INPUTS)

fuzz: build/fuzz/fuzz_roneld
	@mkdir -p build/fuzz/corpus build/fuzz/artifacts
	$< $(FUZZ_INPUTS) 2>&1 | tail -3; test $${PIPESTATUS[0]} -eq 0 \
	  || { echo "fuzz: FAILED: a regression or seed input fails (see above)"; exit 1; }
	$< -max_total_time=$(FUZZ_SECONDS) -max_len=$(FUZZ_MAX_LEN) -timeout=10 -rss_limit_mb=2048 \
	  -artifact_prefix=build/fuzz/artifacts/ -print_final_stats=1 build/fuzz/corpus fuzz/corpus \
	  || { echo "fuzz: FAILED: crash input in build/fuzz/artifacts/; copy it to fuzz/regressions/"; exit 1; }
