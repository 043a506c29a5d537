"""vcan_vm: boot Debian's stock kernel in QEMU on this machine's own root and run a command
against a real kernel's vcan0.

Host side: kernel (fetch + unpack + depmod + vmlinux), initramfs (busybox + virtio/9p modules),
qemu (command line and accelerator choice), vm (one run, end to end), run_vm (the CLI).
Guest side: init.sh (the initramfs /init), guest_runner (CAN setup, receivers, the command),
can_receiver (python-can socketcan receiver), can_sender (a small python-can sender).
Shared: procnet (parsing /proc/net/can/rcvlist_all), job (the host-guest job file).
"""
