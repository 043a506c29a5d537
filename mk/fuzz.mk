# mk/fuzz.mk - fuzzing of libroneld's public API (docs/EMBEDDED.md).
#   make fuzz             libFuzzer run of FUZZ_SECONDS (default 60) and the regression inputs
#   make fuzz-regress     replay fuzz/regressions/ and fuzz/corpus/ (ASan + UBSan build, no
#                         libFuzzer needed)
#   make fuzz-campaign    the long campaign (docs/RELIABILITY.md): FUZZ_CAMPAIGN_SECONDS on
#                         FUZZ_JOBS cores, growing build/fuzz/campaign/; then merged (minimised)
#                         into fuzz/corpus/, the CI seed corpus, by make fuzz-corpus
# Both builds define RONELD_DEBUG, so the library's own invariant checks (RONELD_ASSERT) run.

.PHONY: fuzz fuzz-regress fuzz-campaign fuzz-corpus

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

# The campaign build keeps edge coverage but drops -fsanitize=fuzzer's comparison tracing
# (trace-cmp): perf put it at 60 % of a run, so this build runs about 3x the executions per
# second; the short CI run keeps it, to solve comparisons the campaign's mutations miss.
build/fuzz/fuzz_campaign: fuzz/fuzz_roneld.c $(LIB_SRCS) $(LIB_HDRS)
	@mkdir -p $(@D)
	$(FUZZ_CC) -std=c99 -g -O1 -fsanitize=fuzzer -fno-sanitize-coverage=trace-cmp $(FUZZ_SAN) \
	  $(FUZZ_DEFS) $(LIB_CPPFLAGS) fuzz/fuzz_roneld.c $(LIB_SRCS) -lm -o $@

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

FUZZ_CAMPAIGN_SECONDS ?= 6600
FUZZ_JOBS ?= 2
# Each job logs to build/fuzz/campaign-N.log; their "stat::number_of_executed_units" lines
# sum to the campaign's executions.
fuzz-campaign: build/fuzz/fuzz_campaign
	@mkdir -p build/fuzz/campaign build/fuzz/artifacts
	cp -n fuzz/corpus/* build/fuzz/campaign/
	cd build/fuzz && ./fuzz_campaign -jobs=$(FUZZ_JOBS) -workers=$(FUZZ_JOBS) \
	  -max_total_time=$(FUZZ_CAMPAIGN_SECONDS) -max_len=$(FUZZ_MAX_LEN) -timeout=10 \
	  -rss_limit_mb=2048 -artifact_prefix=artifacts/ -print_final_stats=1 campaign \
	  >campaign.log 2>&1; for f in fuzz-*.log; do mv $$f campaign-$${f#fuzz-}; done
	@cat build/fuzz/campaign-*.log | awk '/number_of_executed_units/ {n += $$2} \
	  END {print "fuzz-campaign: " n " executions"}'

# Add to fuzz/corpus/ the inputs of a grown corpus (FUZZ_GROWN, default the campaign's) that
# bring a feature it lacks: libFuzzer's merge into a fresh copy of fuzz/corpus/, new inputs
# named by their SHA-1 as libFuzzer names them. The inputs already there all stay, so the CI
# replay never loses one (a merge into an empty directory would re-minimise the lot).
FUZZ_GROWN ?= build/fuzz/campaign
fuzz-corpus: build/fuzz/fuzz_roneld
	rm -rf build/fuzz/merged && mkdir -p build/fuzz/merged && cp fuzz/corpus/* build/fuzz/merged/
	$< -merge=1 -max_len=$(FUZZ_MAX_LEN) -timeout=10 -rss_limit_mb=2048 build/fuzz/merged \
	  $(FUZZ_GROWN)
	cp -n build/fuzz/merged/* fuzz/corpus/ && ls fuzz/corpus | wc -l
