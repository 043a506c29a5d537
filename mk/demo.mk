# mk/demo.mk - the lane departure warning demo (docs/LDW.md).
#   make demo          the default drive (~1 minute through pyroneld.synth's named scenarios)
#                      into $(DEMO_OUT)/: ldw_demo.mp4, ldw_report.png, ldw_can.log, summary.json
#                      and camera.json, with the summary table in the terminal. CAN frames go to
#                      socketcan vcan0, or to python-can's virtual bus when vcan0 cannot be opened
#                      (one line says so and how to create it).
#   make demo-smoke    a few seconds with one departure, no video (a quick check)
# DEMO_ARGS adds ldw-demo options, e.g. DEMO_ARGS='--realtime', DEMO_ARGS='--clip DIR' or
# DEMO_ARGS='--interface virtual'. `venv` rebuilds the package only when its C, Cython or
# packaging files changed (the stamp in the Makefile), so a second run goes straight to the demo.

DEMO_OUT ?= out
DEMO_ARGS ?=
LDW_DEMO := $(VENV)/bin/ldw-demo

.PHONY: demo demo-smoke

demo: venv
	$(LDW_DEMO) --out $(DEMO_OUT) $(DEMO_ARGS)

demo-smoke: venv
	$(LDW_DEMO) --scenario smoke --no-video --out $(DEMO_OUT)/smoke $(DEMO_ARGS)
