"""Fetch and prepare Debian's stock kernel for the vcan VM, in a cache folder, never in /boot.

Steps: resolve the linux-image-amd64 metapackage to its real
package with apt-cache, `apt-get download` it, `dpkg -x` it into the cache, `depmod -b` the
unpacked tree (the .deb ships no modules.dep), and extract the uncompressed ELF vmlinux from the
bzImage (QEMU boots an ELF with a PVH note directly, skipping the real-mode decompressor).
"""

from __future__ import annotations

import lzma
import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

#: Debian's metapackage that always depends on the current stock amd64 kernel image.
DEFAULT_KERNEL_METAPACKAGE = "linux-image-amd64"

#: The xz stream header magic (xz file format spec 1.0.4, section 2.1.1.1: FD 37 7A 58 5A 00).
XZ_MAGIC = b"\xfd7zXZ\x00"
#: The ELF identification magic (System V ABI, e_ident[EI_MAG0..3]).
ELF_MAGIC = b"\x7fELF"

#: Timeout for apt-get download of one kernel .deb (about 70 MB); generous for slow mirrors.
DOWNLOAD_TIMEOUT_S = 600.0
#: Timeout for local tools (apt-cache, dpkg -x of ~400 MB, depmod, modprobe --show-depends).
LOCAL_TOOL_TIMEOUT_S = 300.0

_STAMP = ".prepared"


class KernelError(RuntimeError):
    """The kernel could not be fetched or prepared; the message says which step failed."""


@dataclass(frozen=True)
class Kernel:
    """A prepared kernel in the cache.

    root: the dpkg -x tree (contains boot/ and lib/modules/<release>/), usable as `modprobe -d`.
    release: the kernel release (uname -r inside the guest), e.g. 6.1.0-58-amd64.
    package: the Debian package name; version: its Debian version, e.g. 6.1.194-1.
    vmlinux: the uncompressed ELF kernel; bzimage: the original compressed kernel.
    """

    root: Path
    release: str
    package: str
    version: str
    vmlinux: Path
    bzimage: Path

    @property
    def modules_dir(self) -> Path:
        return self.root / "lib" / "modules" / self.release


#: Where Debian keeps the admin tools (depmod, modprobe) that a user's PATH may lack.
SBIN_DIRS = "/usr/local/sbin:/usr/sbin:/sbin"


def find_tool(name: str) -> str | None:
    """The path of a host program, looking on PATH and then in the sbin folders."""
    return shutil.which(name) or shutil.which(name, path=SBIN_DIRS)


def _run(argv: list[str], *, cwd: Path | None = None, timeout: float = LOCAL_TOOL_TIMEOUT_S) -> str:
    """Run a host tool, returning stdout; raise KernelError naming the tool and its stderr."""
    tool = find_tool(argv[0])
    if tool is None:
        raise KernelError(f"{argv[0]} not found: install it (see tools/vcan_vm/README.md)")
    try:
        proc = subprocess.run(
            [tool, *argv[1:]], cwd=cwd, capture_output=True, text=True, timeout=timeout, check=False
        )
    except subprocess.TimeoutExpired as exc:
        raise KernelError(f"{' '.join(argv)} timed out after {timeout:.0f} s") from exc
    if proc.returncode != 0:
        raise KernelError(
            f"{' '.join(argv)} failed with exit status {proc.returncode}: {proc.stderr.strip()}"
        )
    return proc.stdout


def resolve_image_package(metapackage: str = DEFAULT_KERNEL_METAPACKAGE) -> str:
    """The real kernel image package a metapackage depends on (apt-cache, no network)."""
    if not metapackage.startswith("linux-image-"):
        raise KernelError(f"not a kernel image package name: {metapackage!r}")
    out = _run(["apt-cache", "depends", "--important", metapackage])
    match = re.search(r"^\s*Depends:\s*(linux-image-\S+)\s*$", out, flags=re.MULTILINE)
    if match is None:
        # Already a real image package (it ships boot/vmlinuz-*), not a metapackage.
        return metapackage
    return match.group(1)


def candidate_version(package: str) -> str:
    """The version apt would download for package (apt-cache policy's Candidate line)."""
    out = _run(["apt-cache", "policy", package])
    match = re.search(r"^\s*Candidate:\s*(\S+)\s*$", out, flags=re.MULTILINE)
    if match is None or match.group(1) == "(none)":
        raise KernelError(f"apt knows no candidate for {package}: run apt-get update first")
    return match.group(1)


def extract_vmlinux(bzimage: bytes) -> bytes:
    """The ELF vmlinux inside an xz-compressed bzImage.

    Like the kernel's scripts/extract-vmlinux: try each xz header in the file until one
    decompresses to an ELF image (the magic can also occur by chance in the setup code).
    """
    start = bzimage.find(XZ_MAGIC)
    while start >= 0:
        decompressor = lzma.LZMADecompressor(format=lzma.FORMAT_XZ)
        try:
            image = decompressor.decompress(bzimage[start:])
        except lzma.LZMAError:
            image = b""
        if decompressor.eof and image.startswith(ELF_MAGIC):
            return image
        start = bzimage.find(XZ_MAGIC, start + 1)
    raise KernelError("no xz-compressed ELF payload found in the bzImage (is it CONFIG_KERNEL_XZ?)")


def parse_show_depends(text: str) -> list[Path]:
    """The .ko paths, in load order, from `modprobe --show-depends` output.

    Built-in modules appear as `builtin NAME` lines and need no loading.
    """
    paths: list[Path] = []
    for line in text.splitlines():
        fields = line.split()
        if not fields or fields[0] == "builtin":
            continue
        if fields[0] != "insmod" or len(fields) < 2:
            raise KernelError(f"unexpected modprobe --show-depends line: {line!r}")
        paths.append(Path(fields[1]))
    return paths


def module_load_order(kernel: Kernel, modules: list[str]) -> list[Path]:
    """The .ko files to insmod, dependencies first, each once, to load all of modules."""
    ordered: list[Path] = []
    for name in modules:
        # One name per call: modprobe reads further arguments as module parameters.
        out = _run(
            ["modprobe", "-d", str(kernel.root), "-S", kernel.release, "--show-depends", name]
        )
        for path in parse_show_depends(out):
            if path not in ordered:
                ordered.append(path)
    return ordered


def _unpacked_release(root: Path) -> str:
    releases = sorted(p.name for p in (root / "lib" / "modules").iterdir() if p.is_dir())
    if len(releases) != 1:
        raise KernelError(f"expected one kernel release under {root}/lib/modules, got {releases}")
    return releases[0]


def prepare_kernel(cache_dir: Path, metapackage: str = DEFAULT_KERNEL_METAPACKAGE) -> Kernel:
    """Fetch, unpack, depmod and extract the kernel into cache_dir (reused when present)."""
    package = resolve_image_package(metapackage)
    version = candidate_version(package)
    root = cache_dir / f"{package}_{version}"
    vmlinux = root / "vmlinux"
    if not (root / _STAMP).exists():
        if root.exists():
            shutil.rmtree(root)  # a half-prepared tree from an interrupted run
        download_dir = cache_dir / "debs"
        download_dir.mkdir(parents=True, exist_ok=True)
        deb = download_dir / f"{package}_{version.replace(':', '%3a')}_amd64.deb"
        if not deb.exists():
            _run(
                ["apt-get", "download", f"{package}={version}"],
                cwd=download_dir,
                timeout=DOWNLOAD_TIMEOUT_S,
            )
        if not deb.exists():
            raise KernelError(f"apt-get download did not produce {deb}")
        root.mkdir(parents=True)
        _run(["dpkg", "-x", str(deb), str(root)])
        release = _unpacked_release(root)
        _run(["depmod", "-b", str(root), release])
        bzimage = root / "boot" / f"vmlinuz-{release}"
        vmlinux.write_bytes(extract_vmlinux(bzimage.read_bytes()))
        (root / _STAMP).write_text(f"{package} {version} {release}\n")
        deb.unlink()  # unpacked and stamped: the 70 MB archive is not needed again
    release = _unpacked_release(root)
    return Kernel(
        root=root,
        release=release,
        package=package,
        version=version,
        vmlinux=vmlinux,
        bzimage=root / "boot" / f"vmlinuz-{release}",
    )
