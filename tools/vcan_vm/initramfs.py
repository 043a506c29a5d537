"""Build the vcan VM's tiny initramfs: a static busybox, the modules, and init.sh as /init.

Debian's kernel has virtio and 9p as modules, so they must be loaded before the host
root can be mounted. The archive is an uncompressed newc cpio (the kernel's initramfs format,
Documentation/driver-api/early-userspace/buffer-format.rst), written by GNU cpio, and is cached
by a digest of everything that goes into it.
"""

from __future__ import annotations

import hashlib
import shutil
import struct
import subprocess
import tempfile
from pathlib import Path

from vcan_vm.kernel import Kernel, find_tool, module_load_order

#: Modules /init loads, in this order after dependency expansion: the virtio PCI transport,
#: the 9p transport over virtio, and the 9p file system; and
#: overlayfs, for a writable /tmp over the host's read-only one.
BOOT_MODULES = ["virtio_pci", "9pnet_virtio", "9p", "overlay"]

#: Where busybox-static installs its binary on Debian (the first that is static wins).
BUSYBOX_CANDIDATES = [Path("/bin/busybox"), Path("/usr/bin/busybox")]

INIT_SCRIPT = Path(__file__).with_name("init.sh")

#: ELF64 header fields (System V ABI / ELF spec): e_phoff at byte 32 (8 bytes), e_phentsize
#: and e_phnum at bytes 54 and 56 (2 bytes each); program header p_type is its first 4 bytes.
_ELF64_PHOFF = struct.Struct("<Q")
_ELF64_PH_SIZES = struct.Struct("<HH")
_ELF_CLASS64 = 2
_PT_INTERP = 3
#: Timeout for cpio writing a ~3 MB archive.
CPIO_TIMEOUT_S = 60.0


class InitramfsError(RuntimeError):
    """The initramfs could not be built; the message says why."""


def is_static_elf(path: Path) -> bool:
    """True when path is a 64-bit little-endian ELF without a PT_INTERP (dynamic loader)."""
    data = path.read_bytes()
    if data[:4] != b"\x7fELF" or data[4] != _ELF_CLASS64 or data[5] != 1:
        return False
    (phoff,) = _ELF64_PHOFF.unpack_from(data, 32)
    phentsize, phnum = _ELF64_PH_SIZES.unpack_from(data, 54)
    for index in range(phnum):
        (p_type,) = struct.unpack_from("<I", data, phoff + index * phentsize)
        if p_type == _PT_INTERP:
            return False
    return True


def find_static_busybox() -> Path:
    """The static busybox binary, or InitramfsError saying which package to install."""
    for candidate in BUSYBOX_CANDIDATES:
        if candidate.is_file() and is_static_elf(candidate):
            return candidate
    raise InitramfsError(
        "no static busybox found (looked at "
        + ", ".join(str(p) for p in BUSYBOX_CANDIDATES)
        + "): apt-get install busybox-static"
    )


def _digest(busybox: Path, modules: list[Path]) -> str:
    sha = hashlib.sha256()
    for path in [INIT_SCRIPT, busybox, *modules]:
        sha.update(str(path).encode())
        sha.update(path.read_bytes())
    return sha.hexdigest()[:16]


def build_initramfs(kernel: Kernel, cache_dir: Path) -> Path:
    """The initramfs for kernel, built into cache_dir unless an identical one is there."""
    busybox = find_static_busybox()
    cpio = find_tool("cpio")
    if cpio is None:
        raise InitramfsError("cpio not found: apt-get install cpio")
    modules = module_load_order(kernel, BOOT_MODULES)
    out = cache_dir / f"initramfs-{kernel.release}-{_digest(busybox, modules)}.cpio"
    if out.exists():
        return out
    with tempfile.TemporaryDirectory(dir=cache_dir) as tmp:
        stage = Path(tmp) / "root"
        for sub in ["bin", "dev", "proc", "newroot", "lib/modules"]:
            (stage / sub).mkdir(parents=True)
        shutil.copy2(busybox, stage / "bin" / "busybox")
        for module in modules:
            shutil.copy2(module, stage / "lib" / "modules" / module.name)
        (stage / "modules.order").write_text("".join(f"{m.name}\n" for m in modules))
        shutil.copy2(INIT_SCRIPT, stage / "init")
        (stage / "init").chmod(0o755)
        names = sorted(str(p.relative_to(stage)) for p in stage.rglob("*"))
        partial = Path(tmp) / "initramfs.cpio"
        with partial.open("wb") as archive:
            proc = subprocess.run(
                [cpio, "--create", "--format=newc", "--owner=0:0", "--quiet"],
                cwd=stage,
                input="\n".join(names).encode() + b"\n",
                stdout=archive,
                stderr=subprocess.PIPE,
                timeout=CPIO_TIMEOUT_S,
                check=False,
            )
        if proc.returncode != 0:
            raise InitramfsError(f"cpio failed: {proc.stderr.decode(errors='replace').strip()}")
        partial.replace(out)
    for stale in cache_dir.glob(f"initramfs-{kernel.release}-*.cpio"):
        if stale != out:
            stale.unlink()  # built from an older init.sh or module set
    return out
