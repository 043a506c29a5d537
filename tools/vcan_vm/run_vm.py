"""Command line: run a command in the vcan VM (a stock Debian kernel with vcan0 in QEMU).

Examples (from the repository root):
  .venv/bin/python tools/vcan_vm/run_vm.py --demo-sender
  .venv/bin/python tools/vcan_vm/run_vm.py -- ldw-demo --interface socketcan --channel vcan0
The command runs in the guest after vcan0 is up and candump and the python-can receiver are
bound; it sees this machine's root read-only and the results folder read-write at its own
path. Prints a summary; exit status: the command's, or 2 when the VM itself failed.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make `vcan_vm` importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from vcan_vm.capture import CaptureMismatch, check_bus_capture  # noqa: E402
from vcan_vm.job import CAPTURE_FILES, Timeouts  # noqa: E402
from vcan_vm.kernel import DEFAULT_KERNEL_METAPACKAGE  # noqa: E402
from vcan_vm.vm import DEFAULT_CACHE, SENDER_SCRIPT, VmError, run_in_vm  # noqa: E402

#: Exit status when the VM run failed as a whole (the command's own status otherwise).
EXIT_VM_FAILED = 2


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        description=__doc__.splitlines()[0],
        epilog="Put the guest command after --. Paths must be absolute or relative to here.",
    )
    parser.add_argument("command", nargs="*", help="command (argv) to run in the guest")
    parser.add_argument(
        "--demo-sender", action="store_true",
        help="run the built-in python-can sender (can_sender.py) as the command",
    )  # fmt: skip
    parser.add_argument("--count", type=int, default=50, help="frames for --demo-sender")
    parser.add_argument(
        "--results", type=Path, default=DEFAULT_CACHE / "runs" / "cli",
        help="results folder (emptied first; default %(default)s)",
    )  # fmt: skip
    parser.add_argument("--channel", default="vcan0", help="vcan interface to create")
    parser.add_argument("--accel", choices=["auto", "kvm", "tcg"], default="auto")
    parser.add_argument("--cache", type=Path, default=DEFAULT_CACHE, help="kernel cache folder")
    parser.add_argument("--kernel-package", default=DEFAULT_KERNEL_METAPACKAGE)
    parser.add_argument(
        "--command-timeout", type=float, default=Timeouts().command_s,
        help="seconds the command may run in the guest (default %(default)s)",
    )  # fmt: skip
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    results = Path(args.results).absolute()
    command: list[str] = list(args.command)
    if args.demo_sender:
        if command:
            parser.error("give either --demo-sender or a command, not both")
        command = [
            sys.executable, str(SENDER_SCRIPT), "--interface", "socketcan",
            "--channel", args.channel, "--count", str(args.count),
            "--log", str(results / "sender.log"),
        ]  # fmt: skip
    if not command:
        parser.error("no command: give one after -- or use --demo-sender")
    try:
        run = run_in_vm(
            command, results, channel=args.channel, cache_dir=args.cache.absolute(),
            metapackage=args.kernel_package, accel=args.accel,
            timeouts=Timeouts(command_s=args.command_timeout),
        )  # fmt: skip
    except (VmError, ValueError, RuntimeError) as exc:
        print(f"run_vm: {exc}", file=sys.stderr)
        return EXIT_VM_FAILED
    r = run.result
    print(f"kernel      {run.kernel.package} {run.kernel.version} (uname -r {r.kernel_release})")
    print(f"accel       {run.accel}; wall {run.wall_s:.1f} s, guest uptime {r.uptime_end_s:.1f} s")
    print(f"receivers   bound after {r.bind_wait_s:.1f} s; CAN modules loaded: {r.modules}")
    print(f"command     exit status {r.command_exit_code} after {r.command_duration_s:.1f} s")
    print(f"frames      sent on {args.channel}: {r.tx_packets}; captured: {r.captured}")
    print(f"results     {run.results_dir} (console log {run.console_log})")
    sys.stdout.write(run.stdout())
    problem = run.problem()
    if problem is not None:
        print(f"run_vm: {problem}", file=sys.stderr)
        return EXIT_VM_FAILED
    if args.demo_sender:
        captures = {name: run.capture(name) for name in CAPTURE_FILES}
        try:
            sent = check_bus_capture(results / "sender.log", captures)
        except CaptureMismatch as exc:
            print(f"run_vm: {exc}", file=sys.stderr)
            return EXIT_VM_FAILED
        print(f"check       all {len(sent)} sent frames seen by {', '.join(captures)}, in order")
    return r.command_exit_code if r.command_exit_code is not None else EXIT_VM_FAILED


if __name__ == "__main__":
    sys.exit(main())
