"""The files through which host and guest talk: job.json (host -> guest) and result.json back.

Both live in the results folder, which has the same absolute path on the host and in the guest
(the guest mounts the writable results share over that path of the read-only host root), so
every path in them means the same file on both sides.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

JOB_FILE = "job.json"
RESULT_FILE = "result.json"

#: The receivers the guest runner starts on the channel, and their capture files (candump -L
#: format both). The host compares every frame the command logged against each of them.
CANDUMP = "candump"
PYTHON_CAN = "python-can"
CAPTURE_FILES = {CANDUMP: "candump.log", PYTHON_CAN: "python-can-receiver.log"}


@dataclass(frozen=True)
class Timeouts:
    """Guest-side limits in seconds; each one, when hit, is reported in result.json.

    Under TCG `import can` alone takes about 4 s, so the limits are tens of seconds.
    """

    setup_s: float = 30.0  # each modprobe / ip step
    bind_s: float = 60.0  # both receivers bound (their sockets in rcvlist_all)
    command_s: float = 180.0  # the command itself
    drain_s: float = 15.0  # receivers caught up with the interface's tx_packets
    stop_s: float = 10.0  # receivers exit after SIGINT/SIGTERM


@dataclass(frozen=True)
class Job:
    """What the guest runner does, in order: setup steps, receivers, command, drain, stop."""

    results_dir: str
    command: list[str]
    channel: str
    setup: list[list[str]]
    python: str  # interpreter for the python-can receiver (the host's venv Python)
    receiver_script: str
    env: dict[str, str] = field(default_factory=dict)  # added to the command's environment
    timeouts: Timeouts = field(default_factory=Timeouts)

    def write(self, results_dir: Path) -> Path:
        path = results_dir / JOB_FILE
        path.write_text(json.dumps(asdict(self), indent=2) + "\n")
        return path

    @staticmethod
    def read(path: Path) -> Job:
        raw: dict[str, Any] = json.loads(path.read_text())
        raw["timeouts"] = Timeouts(**raw.get("timeouts", {}))
        return Job(**raw)


@dataclass
class StepResult:
    """One setup step: its argv, exit status (None: timed out or not found) and output."""

    argv: list[str]
    exit_code: int | None
    output: str


@dataclass
class GuestResult:
    """What happened in the guest. error is None when every stage ran to its end.

    tx_packets: frames sent on the channel while the command ran (the interface's counter in
    /sys/class/net/CHANNEL/statistics); captured: frames each receiver wrote to its log.
    """

    kernel_release: str = ""
    modules: list[str] = field(default_factory=list)  # CAN modules loaded, from /proc/modules
    setup: list[StepResult] = field(default_factory=list)
    receivers_bound: bool = False
    bind_wait_s: float = 0.0
    rcvlist_all_bound: str = ""  # /proc/net/can/rcvlist_all once both receivers were bound
    command_exit_code: int | None = None
    command_timed_out: bool = False
    command_duration_s: float = 0.0
    stdout_path: str = ""
    stderr_path: str = ""
    tx_packets: int = 0
    captured: dict[str, int] = field(default_factory=dict)
    drain_complete: bool = False
    receiver_exit_codes: dict[str, int | None] = field(default_factory=dict)
    uptime_start_s: float = 0.0  # guest uptime when the runner started
    uptime_end_s: float = 0.0
    error: str | None = None

    def write(self, results_dir: Path) -> None:
        partial = results_dir / (RESULT_FILE + ".partial")
        partial.write_text(json.dumps(asdict(self), indent=2) + "\n")
        partial.replace(results_dir / RESULT_FILE)

    @staticmethod
    def read(path: Path) -> GuestResult:
        raw: dict[str, Any] = json.loads(path.read_text())
        raw["setup"] = [StepResult(**step) for step in raw.get("setup", [])]
        return GuestResult(**raw)
