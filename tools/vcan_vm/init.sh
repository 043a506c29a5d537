#!/bin/busybox sh
# /init of the vcan VM's initramfs (tools/vcan_vm/initramfs.py packs it with a static busybox
# and the virtio, 9p and overlay modules listed in /modules.order).
#
# It loads those modules, mounts the host's root read-only over virtio-9p (tag hostroot) as
# /newroot, mounts the writable results share (tag results) at the same path the results folder
# has on the host, gives the guest fresh proc/sys/dev, a writable /tmp and a tmpfs /run, then
# runs the guest runner chrooted into the host root, and powers off whatever happened. It stays
# PID 1, so the power-off cannot be skipped. The job comes from the kernel command line, which hands
# unknown key=value parameters to /init as environment variables:
#   vcanvm_results  absolute path of the results folder (host and guest alike)
#   vcanvm_python   the Python interpreter that runs the guest runner
#   vcanvm_runner   the guest runner script (tools/vcan_vm/guest_runner.py)
#   vcanvm_job      the job file (JSON) the runner reads
bb=/bin/busybox
$bb mount -t devtmpfs dev /dev
exec </dev/console >/dev/console 2>&1
$bb mount -t proc proc /proc

say() { echo "[$($bb cut -d' ' -f1 /proc/uptime)] vcan-vm init: $*"; }
fail() { say "FAILED: $*"; $bb poweroff -f; }

[ -n "$vcanvm_results" ] && [ -n "$vcanvm_python" ] && [ -n "$vcanvm_runner" ] \
    && [ -n "$vcanvm_job" ] || fail "vcanvm_* parameters missing from the kernel command line"

for mod in $($bb cat /modules.order); do
    $bb insmod "/lib/modules/$mod" || fail "insmod $mod"
done

# msize: 9p payload per request (512000 is the virtio transport's cap, 125 pages); it cuts round trips for reading Python's many files.
# cache=loose on the read-only root caches metadata and pages (nothing changes it meanwhile).
$bb mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000,cache=loose,ro hostroot /newroot \
    || fail "mount the host root over 9p"
n=/newroot
$bb mount -t proc proc $n/proc || fail "mount proc"
$bb mount -t sysfs sys $n/sys || fail "mount sysfs"
$bb mount -t devtmpfs dev $n/dev || fail "mount devtmpfs"
$bb mkdir -p $n/dev/pts $n/dev/shm
$bb mount -t devpts devpts $n/dev/pts
$bb mount -t tmpfs shm $n/dev/shm
# /tmp: the host's /tmp, read-only, under a tmpfs overlay: writable, and a repository, venv or
# results folder that lives in the host's /tmp stays visible.
$bb mkdir -p /overlay && $bb mount -t tmpfs overlay /overlay && $bb mkdir /overlay/up /overlay/work
$bb mount -t overlay -o lowerdir=$n/tmp,upperdir=/overlay/up,workdir=/overlay/work tmp $n/tmp \
    || fail "mount the /tmp overlay"
[ -d $n/run ] && $bb mount -t tmpfs run $n/run
# The results folder exists on the host, so in the 9p root too (run_vm refuses /run, /proc, ...).
# cache=none: every write reaches the host at once, so a crash loses nothing written so far.
$bb mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000,cache=none results \
    "$n$vcanvm_results" || fail "mount the results share at $vcanvm_results"

say "root mounted; running the guest runner"
$bb chroot $n /usr/bin/env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    HOME=/tmp TMPDIR=/tmp PYTHONDONTWRITEBYTECODE=1 LANG=C.UTF-8 \
    "$vcanvm_python" "$vcanvm_runner" "$vcanvm_job"
say "guest runner exited with status $?"
$bb sync
$bb umount "$n$vcanvm_results"
$bb poweroff -f
