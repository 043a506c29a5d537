# mk/vcan.mk - python-can's socketcan path on a real kernel's vcan0, in QEMU
# (tools/vcan_vm/README.md). This machine's kernel has no CAN, so Debian's stock kernel boots
# under QEMU on this machine's own root (read-only over virtio-9p).
#   make test-vcan            the VM tests (tests/vcan): frames sent on vcan0 by a stand-in
#                             python-can sender and by ldw-demo (socketcan)
#                             must reach candump and a python-can receiver, in order; skips
#                             with a message when qemu-system-x86_64 or another tool is missing
#   make vcan-demo            one VM run of the built-in python-can sender, with a summary
#   make vcan-run CMD='...'   run CMD in the VM, e.g.
#                             CMD='ldw-demo --interface socketcan --channel vcan0'
#                             (VCAN_ARGS adds run_vm options, e.g. VCAN_ARGS='--accel tcg')
#   make vcan-kernel          only fetch and prepare the kernel and initramfs (build/vcan-vm/)
#   make vcan-clean           remove build/vcan-vm/ (the kernel cache and the runs)

VCAN_DIR := build/vcan-vm
VCAN_RUN_VM := $(VPY) tools/vcan_vm/run_vm.py
VCAN_ARGS ?=

.PHONY: test-vcan vcan-demo vcan-run vcan-kernel vcan-clean

test-vcan: venv
	$(VENV)/bin/pytest tests/vcan -v

vcan-demo: $(VPY)
	$(VCAN_RUN_VM) $(VCAN_ARGS) --demo-sender

vcan-run: $(VPY)
	@if [ -z "$(CMD)" ]; then echo "vcan-run: give the guest command, e.g. make vcan-run CMD='ip -d link show vcan0'" >&2; exit 2; fi
	$(VCAN_RUN_VM) $(VCAN_ARGS) -- $(CMD)

vcan-kernel: $(VPY)
	PYTHONPATH=tools $(VPY) -c 'from pathlib import Path; from vcan_vm.kernel import prepare_kernel; \
	from vcan_vm.initramfs import build_initramfs; d = Path("$(VCAN_DIR)").absolute(); \
	k = prepare_kernel(d / "kernel"); print(k.package, k.version, k.vmlinux, build_initramfs(k, d))'

vcan-clean:
	rm -rf $(VCAN_DIR)
