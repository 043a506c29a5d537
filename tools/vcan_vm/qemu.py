"""The QEMU command line of the vcan VM, and the choice of accelerator.

KVM only where the CPU has hardware virtualisation (vmx or svm among /proc/cpuinfo's flags):
A machine can have a /dev/kvm without it that cannot run a stock kernel. Otherwise TCG with QEMU's
"max" CPU model and one vCPU (two were slower under TCG): the guest runs this machine's own
Python stack, and numpy 2.x needs x86-64-v2 instructions that the plain qemu64 model lacks
(`import numpy` dies on an illegal instruction there). Firmware: QEMU's small qboot, which
boots the uncompressed vmlinux through its PVH entry; SeaBIOS (QEMU's default) when qboot is not
installed.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

QEMU = "qemu-system-x86_64"
QBOOT_ROM = Path("/usr/share/qemu/qboot.rom")
#: Guest memory (MiB): the host's Python with python-can under a 1 GiB guest.
MEMORY_MIB = 1024
#: 9p mount tags, the names /init (init.sh) mounts.
ROOT_TAG = "hostroot"
RESULTS_TAG = "results"
#: CPU flags that mean hardware virtualisation (Intel VT-x, AMD-V).
HW_VIRT_FLAGS = frozenset({"vmx", "svm"})
#: Kernel command line: serial console; panic=-1 reboots at once on a panic and -no-reboot
#: turns that reboot into QEMU's exit; loglevel=4 keeps the console to warnings and worse.
BASE_CMDLINE = ["console=ttyS0", "panic=-1", "loglevel=4"]
#: Characters a kernel command-line value or a -virtfs path cannot carry unquoted.
_UNSAFE = frozenset(" \t\n\"',=")


#: TCG CPU model: "max" emulates every instruction set extension QEMU knows (numpy needs
#: x86-64-v2; see the module docstring).
TCG_CPU = "max"


def has_hw_virtualisation(cpuinfo: str) -> bool:
    """True when a "flags" line of /proc/cpuinfo text lists vmx or svm."""
    for line in cpuinfo.splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "flags" and HW_VIRT_FLAGS & set(value.split()):
            return True
    return False


def choose_accel(requested: str, cpuinfo_path: Path = Path("/proc/cpuinfo")) -> str:
    """kvm or tcg. requested is auto, kvm or tcg; auto picks kvm only when it can work."""
    if requested not in ("auto", "kvm", "tcg"):
        raise ValueError(f"accelerator must be auto, kvm or tcg, not {requested!r}")
    if requested != "auto":
        return requested
    usable_kvm = os.access("/dev/kvm", os.R_OK | os.W_OK)
    return "kvm" if usable_kvm and has_hw_virtualisation(cpuinfo_path.read_text()) else "tcg"


def check_safe(what: str, value: str) -> str:
    """value, or ValueError when it holds a character the command line cannot pass."""
    bad = sorted(set(value) & _UNSAFE)
    if bad:
        raise ValueError(f"{what} {value!r} contains {bad}: use a path without them")
    return value


@dataclass(frozen=True)
class VmSpec:
    """Everything one boot needs."""

    kernel: Path
    initramfs: Path
    results_dir: Path
    console_log: Path
    params: dict[str, str]  # key=value handed to /init as environment variables
    accel: str = "tcg"


def kernel_cmdline(params: dict[str, str]) -> str:
    items = [f"{check_safe('kernel parameter', k)}={check_safe(k, v)}" for k, v in params.items()]
    return " ".join([*BASE_CMDLINE, *items])


def qemu_argv(spec: VmSpec) -> list[str]:
    """The full QEMU command line for spec."""
    if spec.accel == "kvm":
        cpu = ["-accel", "kvm", "-cpu", "host", "-smp", "1"]
    else:
        cpu = ["-accel", "tcg", "-cpu", TCG_CPU, "-smp", "1"]
    firmware = ["-bios", str(QBOOT_ROM)] if QBOOT_ROM.exists() else []
    results = check_safe("results folder", str(spec.results_dir))
    console = check_safe("console log", str(spec.console_log))
    return [
        QEMU, *cpu, "-m", str(MEMORY_MIB), *firmware,
        "-nodefaults", "-no-reboot", "-display", "none",
        "-kernel", str(spec.kernel), "-initrd", str(spec.initramfs),
        "-append", kernel_cmdline(spec.params),
        "-serial", f"file:{console}",
        # multidevs=remap: the host root spans several file systems; keep inode numbers unique.
        "-virtfs",
        f"local,path=/,mount_tag={ROOT_TAG},security_model=none,readonly=on,multidevs=remap",
        "-virtfs",
        f"local,path={results},mount_tag={RESULTS_TAG},security_model=none,multidevs=remap",
    ]  # fmt: skip
