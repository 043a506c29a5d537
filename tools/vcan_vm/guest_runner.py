"""Guest side of the vcan VM: set up the CAN interface, start the receivers, run the command.

Started by the initramfs /init (init.sh), chrooted into the host's read-only root, as
`PYTHON guest_runner.py JOB.json`. In order, each step under its own timeout (job.Timeouts):
  1. the setup steps (modprobe can, can-raw, vcan from the kernel cache; ip link add/up),
  2. `candump -L CHANNEL` and the python-can receiver (can_receiver.py), each into its capture
     file in the results folder,
  3. wait until both are bound (their sockets listed in /proc/net/can/rcvlist_all),
  4. the command, its stdout and stderr into the results folder,
  5. wait until both receivers logged as many frames as the interface sent (tx_packets),
  6. stop the receivers and write result.json; /init then powers off.
Progress lines go to the console (the host keeps it as console.log).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

if __package__ in (None, ""):  # run as a script in the guest: make `vcan_vm` importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from vcan_vm.job import (  # noqa: E402
    CANDUMP,
    CAPTURE_FILES,
    PYTHON_CAN,
    GuestResult,
    Job,
    JobError,
    StepResult,
)
from vcan_vm.procnet import interface_counter, receivers_on  # noqa: E402

#: How often the waits poll /proc and the capture files (s); a latency, not a limit.
POLL_S = 0.05
#: Receive buffer asked of candump (-r, bytes): see can_receiver.RCVBUF_BYTES for the reason.
CANDUMP_RCVBUF_BYTES = 8 * 1024 * 1024
#: The kernel modules whose presence result.json reports (names as /proc/modules spells them).
CAN_MODULES = ("can", "can_raw", "can_dev", "vcan")


def uptime_s() -> float:
    return float(Path("/proc/uptime").read_text().split()[0])


def say(message: str) -> None:
    """A progress line on the console, stamped with the guest's uptime like the kernel's."""
    print(f"[{uptime_s():8.2f}] vcan-vm runner: {message}", flush=True)


def loaded_modules(names: tuple[str, ...] = CAN_MODULES) -> list[str]:
    loaded = {line.split()[0] for line in Path("/proc/modules").read_text().splitlines()}
    return [name for name in names if name in loaded]


def run_step(argv: list[str], timeout_s: float) -> StepResult:
    try:
        proc = subprocess.run(argv, capture_output=True, text=True, timeout=timeout_s, check=False)
    except FileNotFoundError:
        return StepResult(argv, None, f"{argv[0]}: not found")
    except subprocess.TimeoutExpired:
        return StepResult(argv, None, f"timed out after {timeout_s:.0f} s")
    return StepResult(argv, proc.returncode, (proc.stdout + proc.stderr).strip())


def wait_for(condition: Callable[[], bool], timeout_s: float) -> bool:
    """Poll condition until it holds (True) or timeout_s passes (False)."""
    deadline = time.monotonic() + timeout_s
    while True:
        if condition():
            return True
        if time.monotonic() >= deadline:
            return False
        time.sleep(POLL_S)


def count_lines(path: Path) -> int:
    try:
        return path.read_bytes().count(b"\n")
    except FileNotFoundError:
        return 0


class Receivers:
    """candump and the python-can receiver, each writing its capture file."""

    def __init__(self, job: Job, results: Path) -> None:
        self.captures = {name: results / file for name, file in CAPTURE_FILES.items()}
        argvs = {
            CANDUMP: ["candump", "-L", "-r", str(CANDUMP_RCVBUF_BYTES), job.channel],
            PYTHON_CAN: [
                job.python, job.receiver_script, "--interface", "socketcan",
                "--channel", job.channel, "--log", str(self.captures[PYTHON_CAN]),
            ],
        }  # fmt: skip
        self.procs: dict[str, subprocess.Popen[bytes]] = {}
        for name, argv in argvs.items():
            stdout = self.captures[name].open("wb") if name == CANDUMP else subprocess.DEVNULL
            stderr = (results / f"{name}.stderr").open("wb")
            self.procs[name] = subprocess.Popen(argv, stdout=stdout, stderr=stderr)

    def dead(self) -> list[str]:
        return [name for name, proc in self.procs.items() if proc.poll() is not None]

    def counts(self) -> dict[str, int]:
        return {name: count_lines(path) for name, path in self.captures.items()}

    def stop(self, timeout_s: float) -> dict[str, int | None]:
        """SIGINT candump and SIGTERM the receiver (both drain and exit); kill laggards."""
        self.procs[CANDUMP].send_signal(signal.SIGINT)
        self.procs[PYTHON_CAN].send_signal(signal.SIGTERM)
        codes: dict[str, int | None] = {}
        for name, proc in self.procs.items():
            try:
                codes[name] = proc.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
                codes[name] = None
        return codes


def run_command(job: Job, results: Path, result: GuestResult) -> None:
    stdout_path, stderr_path = results / "command.stdout", results / "command.stderr"
    result.stdout_path, result.stderr_path = str(stdout_path), str(stderr_path)
    env = {**os.environ, **job.env}
    started = time.monotonic()
    with stdout_path.open("wb") as out, stderr_path.open("wb") as err:
        try:
            proc = subprocess.Popen(
                job.command, stdout=out, stderr=err, env=env, start_new_session=True
            )
        except OSError as exc:
            err.write(f"vcan-vm runner: cannot start {job.command[0]}: {exc}\n".encode())
            result.command_exit_code = 127  # the shell's "command not found" status
            return
        try:
            result.command_exit_code = proc.wait(timeout=job.timeouts.command_s)
        except subprocess.TimeoutExpired:
            result.command_timed_out = True
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    result.command_duration_s = time.monotonic() - started


def run(job: Job, result: GuestResult) -> None:
    results = Path(job.results_dir)
    for argv in job.setup:
        step = run_step(argv, job.timeouts.setup_s)
        result.setup.append(step)
        say(f"{' '.join(argv)} -> {step.exit_code}")
        if step.exit_code != 0:
            raise RuntimeError(f"setup step failed: {' '.join(argv)}: {step.output}")
    result.modules = loaded_modules()

    baseline = len(receivers_on(job.channel))
    receivers = Receivers(job, results)
    try:
        started = time.monotonic()
        bound = wait_for(
            lambda: (
                bool(receivers.dead())
                or len(receivers_on(job.channel)) >= baseline + len(receivers.procs)
            ),
            job.timeouts.bind_s,
        )
        result.bind_wait_s = time.monotonic() - started
        if receivers.dead():
            raise RuntimeError(f"receiver exited before binding: {receivers.dead()}")
        if not bound:
            raise RuntimeError(f"receivers not bound after {job.timeouts.bind_s:.0f} s")
        result.receivers_bound = True
        result.rcvlist_all_bound = Path("/proc/net/can/rcvlist_all").read_text()
        say(f"receivers bound after {result.bind_wait_s:.1f} s; running {job.command}")

        tx_before = interface_counter(job.channel, "tx_packets")
        run_command(job, results, result)
        result.tx_packets = interface_counter(job.channel, "tx_packets") - tx_before
        say(
            f"command exit status {result.command_exit_code}"
            f"{' (timed out)' if result.command_timed_out else ''}"
            f" after {result.command_duration_s:.1f} s; {result.tx_packets} frames sent"
        )
        result.drain_complete = wait_for(
            lambda: all(n >= result.tx_packets for n in receivers.counts().values()),
            job.timeouts.drain_s,
        )
    finally:
        result.receiver_exit_codes = receivers.stop(job.timeouts.stop_s)
        result.captured = receivers.counts()
        say(f"captured {result.captured}, receivers exited {result.receiver_exit_codes}")


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print("usage: guest_runner.py JOB.json", file=sys.stderr)
        return 2
    try:
        job = Job.read(Path(argv[1]))
    except JobError as error:
        # result.json still reaches the host: next to the job file, its results folder
        result = GuestResult(kernel_release=os.uname().release, error=f"JobError: {error}")
        say(f"FAILED: {result.error}")
        try:
            result.write(Path(argv[1]).parent)
        except OSError:
            pass
        return 2
    result = GuestResult(kernel_release=os.uname().release, uptime_start_s=uptime_s())
    say(f"kernel {result.kernel_release}, started at uptime {result.uptime_start_s:.1f} s")
    try:
        run(job, result)
    except Exception as exc:  # every failure must reach result.json, then power-off
        result.error = f"{type(exc).__name__}: {exc}"
        say(f"FAILED: {result.error}")
    result.uptime_end_s = uptime_s()
    result.write(Path(job.results_dir))
    return 0 if result.error is None else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
