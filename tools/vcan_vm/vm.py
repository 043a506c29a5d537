"""One run of a command in the vcan VM, end to end, from the host: the Python API.

run_in_vm() prepares the kernel and initramfs (cached under build/vcan-vm/), writes the job
into the results folder, boots QEMU under a timeout, and returns what the guest runner reported.
A guest that does not power off in time is killed and reported with its console log's path.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from vcan_vm.initramfs import build_initramfs, find_static_busybox
from vcan_vm.job import CAPTURE_FILES, JOB_FILE, RESULT_FILE, GuestResult, Job, Timeouts
from vcan_vm.kernel import DEFAULT_KERNEL_METAPACKAGE, Kernel, find_tool, prepare_kernel
from vcan_vm.qemu import QEMU, VmSpec, check_safe, choose_accel, qemu_argv

REPO = Path(__file__).resolve().parents[2]
DEFAULT_CACHE = REPO / "build" / "vcan-vm"
TOOLS_DIR = Path(__file__).resolve().parent
RECEIVER_SCRIPT = TOOLS_DIR / "can_receiver.py"
RUNNER_SCRIPT = TOOLS_DIR / "guest_runner.py"
SENDER_SCRIPT = TOOLS_DIR / "can_sender.py"

#: The CAN modules the guest loads (kernel names; modprobe pulls in can-dev for vcan).
CAN_MODULES = ["can", "can-raw", "vcan"]
#: Time allowed for the kernel to boot and mount its root, and for power-off (s); under TCG
#: the boot itself took about 2 s here, so this covers a machine many times slower.
BOOT_MARGIN_S = 60.0
#: Host folders the guest mounts anew (init.sh), so a results folder there would be hidden.
#: (/tmp is not one: the guest overlays the host's /tmp, which stays visible.)
_GUEST_MOUNTS = [Path(p) for p in ("/run", "/proc", "/sys", "/dev")]
#: Lines of the console log quoted in an error message.
CONSOLE_TAIL_LINES = 25
#: Host programs the VM needs (packages: README.md).
HOST_TOOLS = [QEMU, "candump", "ip", "modprobe", "depmod", "cpio", "apt-get", "apt-cache", "dpkg"]


class VmError(RuntimeError):
    """The VM run failed as a whole (no result from the guest); the message says where to look."""


def missing_host_tools() -> list[str]:
    """What is missing on this host to run the VM (empty when everything is there)."""
    missing = [tool for tool in HOST_TOOLS if find_tool(tool) is None]
    try:
        find_static_busybox()
    except RuntimeError:
        missing.append("busybox (static)")
    return missing


@dataclass(frozen=True)
class VmRun:
    """A finished run: the guest's result, where its files are, and how long it took."""

    result: GuestResult
    results_dir: Path
    console_log: Path
    kernel: Kernel
    accel: str
    wall_s: float

    def capture(self, name: str) -> Path:
        return self.results_dir / CAPTURE_FILES[name]

    def stdout(self) -> str:
        return Path(self.result.stdout_path).read_text()

    def stderr(self) -> str:
        return Path(self.result.stderr_path).read_text()

    def problem(self) -> str | None:
        """None when every guest stage ran to its end, else what went wrong and where."""
        r = self.result
        if r.error is not None:
            issue = r.error
        elif r.command_timed_out:
            issue = "the command timed out"
        elif not r.drain_complete:
            issue = f"receivers did not catch up: {r.captured} of {r.tx_packets} frames"
        else:
            return None
        return f"{issue} (console log: {self.console_log}, results: {self.results_dir})"


def console_tail(path: Path, lines: int = CONSOLE_TAIL_LINES) -> str:
    if not path.exists():
        return "(no console output)"
    return "\n".join(path.read_text(errors="replace").splitlines()[-lines:])


def prepare_results_dir(results_dir: Path) -> Path:
    """Validate and empty the results folder (only one this tool made or an empty one)."""
    results_dir = Path(os.path.abspath(results_dir))
    check_safe("results folder", str(results_dir))
    for mount in _GUEST_MOUNTS:
        if results_dir == mount or mount in results_dir.parents:
            raise ValueError(
                f"results folder {results_dir} is under {mount}, which the guest "
                "mounts anew: choose one elsewhere (default: build/vcan-vm/runs/)"
            )
    if results_dir.exists():
        entries = list(results_dir.iterdir())
        if entries and not (results_dir / JOB_FILE).exists():
            raise ValueError(
                f"results folder {results_dir} is not empty and was not made by "
                "vcan_vm (no job.json): refusing to clear it"
            )
        shutil.rmtree(results_dir)
    results_dir.mkdir(parents=True)
    return results_dir


def setup_steps(kernel: Kernel, channel: str) -> list[list[str]]:
    """Load the CAN modules from the kernel cache, then create and raise the vcan channel."""
    steps = [["modprobe", "-d", str(kernel.root), "-S", kernel.release, m] for m in CAN_MODULES]
    steps.append(["ip", "link", "add", "dev", channel, "type", "vcan"])
    steps.append(["ip", "link", "set", "up", channel])
    return steps


def guest_path_env() -> dict[str, str]:
    """PATH for the command: this Python's bin folder (the venv's) first, then the system's."""
    system = "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"
    return {"PATH": f"{Path(sys.executable).parent}:{system}"}


def run_in_vm(
    command: list[str],
    results_dir: Path,
    *,
    channel: str = "vcan0",
    cache_dir: Path = DEFAULT_CACHE,
    metapackage: str = DEFAULT_KERNEL_METAPACKAGE,
    accel: str = "auto",
    timeouts: Timeouts | None = None,
    env: dict[str, str] | None = None,
    host_timeout_s: float | None = None,
) -> VmRun:
    """Boot the VM, run command (argv) in it against channel, and return the guest's result.

    host_timeout_s bounds the whole boot; by default the sum of the guest's own timeouts plus
    BOOT_MARGIN_S, so the guest's limits fire first and are reported in its result.
    """
    if not command:
        raise ValueError("no command given to run in the guest")
    check_safe("channel", channel)
    timeouts = timeouts or Timeouts()
    results_dir = prepare_results_dir(results_dir)
    cache_dir.mkdir(parents=True, exist_ok=True)
    kernel = prepare_kernel(cache_dir / "kernel", metapackage)
    initramfs = build_initramfs(kernel, cache_dir)
    job = Job(
        results_dir=str(results_dir),
        command=command,
        channel=channel,
        setup=setup_steps(kernel, channel),
        python=sys.executable,
        receiver_script=str(RECEIVER_SCRIPT),
        env={**guest_path_env(), **(env or {})},
        timeouts=timeouts,
    )
    job_path = job.write(results_dir)
    console_log = results_dir / "console.log"
    chosen = choose_accel(accel)
    spec = VmSpec(
        kernel=kernel.vmlinux,
        initramfs=initramfs,
        results_dir=results_dir,
        console_log=console_log,
        params={
            "vcanvm_results": str(results_dir),
            "vcanvm_python": sys.executable,
            "vcanvm_runner": str(RUNNER_SCRIPT),
            "vcanvm_job": str(job_path),
        },
        accel=chosen,
    )
    limit = host_timeout_s or host_limit(timeouts, len(job.setup))
    result_path, wall_s = boot(spec, limit)
    return VmRun(
        result=GuestResult.read(result_path),
        results_dir=results_dir,
        console_log=console_log,
        kernel=kernel,
        accel=chosen,
        wall_s=wall_s,
    )


def host_limit(timeouts: Timeouts, n_setup: int) -> float:
    """The whole boot's default bound: the guest's own timeouts plus BOOT_MARGIN_S."""
    return (
        timeouts.setup_s * n_setup + timeouts.bind_s + timeouts.command_s
        + timeouts.drain_s + 2 * timeouts.stop_s + BOOT_MARGIN_S
    )  # fmt: skip


def boot(spec: VmSpec, limit: float) -> tuple[Path, float]:
    """Run QEMU on ``spec`` until the guest powers off (at most ``limit`` s); the guest's
    result file and the boot's wall time (s). VmError when it does not power off in time or
    leaves no result."""
    results_dir, console_log = spec.results_dir, spec.console_log
    started = time.monotonic()
    with (results_dir / "qemu.stderr").open("wb") as qemu_err:
        try:
            proc = subprocess.run(
                qemu_argv(spec), stdin=subprocess.DEVNULL, stdout=qemu_err, stderr=qemu_err,
                timeout=limit, check=False,
            )  # fmt: skip
        except subprocess.TimeoutExpired as exc:
            raise VmError(
                f"the guest did not power off within {limit:.0f} s (killed); console log: "
                f"{console_log}\n{console_tail(console_log)}"
            ) from exc
    wall_s = time.monotonic() - started
    result_path = results_dir / RESULT_FILE
    if proc.returncode != 0 or not result_path.exists():
        qemu_stderr = (results_dir / "qemu.stderr").read_text(errors="replace").strip()
        raise VmError(
            f"no result from the guest (QEMU exit status {proc.returncode}"
            f"{', stderr: ' + qemu_stderr if qemu_stderr else ''}); console log: "
            f"{console_log}\n{console_tail(console_log)}"
        )
    return result_path, wall_s
