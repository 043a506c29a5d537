# mk/worst_case.mk - the worst-case cost of roneld_process() per frame (docs/EMBEDDED.md).
#   make worst-case       callgrind instructions per frame, typical vs adversarial, against the bound;
#                         first the same frames through a build with RONELD_DEBUG and ASan + UBSan
#                         (the library's invariant checks on its stress frames)

.PHONY: worst-case worst-case-asserts

WC_PY := $(if $(wildcard $(VPY)),$(VPY),$(PYTHON))

build/worst/worst_case: tools/embedded/worst_case.c $(TESTSUPPORT)/synth_maps.c \
		$(TESTSUPPORT)/synth_maps.h build/host/libroneld.a
	@mkdir -p $(@D)
	$(CC) -std=c99 -O2 -g -Wall -Wextra -Werror $(LIB_CPPFLAGS) -I$(TESTSUPPORT) \
	  tools/embedded/worst_case.c $(TESTSUPPORT)/synth_maps.c build/host/libroneld.a -lm -o $@

# The stress frames with the library's own assertions on: every kind at the callgrind run's
# geometry for 45 frames (enough to fill the lane cache), and at the CULane sample's for 5.
WC_KINDS := drive all255 saltpepper checkerboard rowsabove scattered ramp
WC_DEBUG_FLAGS := -std=c99 -g -O1 -DRONELD_DEBUG -fsanitize=address,undefined -fno-sanitize-recover=all

build/worst/worst_case_debug: tools/embedded/worst_case.c $(TESTSUPPORT)/synth_maps.c \
		$(TESTSUPPORT)/synth_maps.h $(LIB_SRCS) $(LIB_HDRS)
	@mkdir -p $(@D)
	$(CC) $(WC_DEBUG_FLAGS) $(LIB_CPPFLAGS) -I$(TESTSUPPORT) tools/embedded/worst_case.c \
	  $(TESTSUPPORT)/synth_maps.c $(LIB_SRCS) -lm -o $@

worst-case-asserts: build/worst/worst_case_debug
	@for kind in $(WC_KINDS); do for run in "4 176 488 40 5" "4 351 976 3 2"; do \
	  $< $$kind $$run 1 >/dev/null \
	    || { echo "worst-case: $$kind ($$run) failed with RONELD_DEBUG"; exit 1; }; \
	done; done; echo "worst-case: $(words $(WC_KINDS)) frame kinds pass with RONELD_DEBUG, ASan, UBSan"

worst-case: build/worst/worst_case worst-case-asserts
	@command -v valgrind >/dev/null || { echo "worst-case: valgrind not found (Debian: valgrind)"; exit 1; }
	$(WC_PY) tools/embedded/worst_case.py --driver $< --outdir build/worst
