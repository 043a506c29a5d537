"""The files through which host and guest talk: job.json (host -> guest) and result.json back.

Both live in the results folder, which has the same absolute path on the host and in the guest
(the guest mounts the writable results share over that path of the read-only host root), so
every path in them means the same file on both sides.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field, fields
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
        """The job of ``path``; :class:`JobError` names what is missing or of the wrong type."""
        try:
            raw = json.loads(path.read_bytes())
        except (OSError, ValueError, RecursionError) as error:
            raise JobError(
                f"{path}: cannot read the job ({type(error).__name__}: {error})"
            ) from None
        return Job.from_dict(raw, path)

    @staticmethod
    def from_dict(raw: Any, path: Path | str = "<job>") -> Job:
        if not isinstance(raw, dict):
            raise JobError(f"{path}: the job must be a JSON object")
        known = {f.name for f in fields(Job)}
        unknown = sorted(set(raw) - known)
        missing = sorted(
            f.name for f in fields(Job) if f.name not in raw and f.name not in ("env", "timeouts")
        )
        if unknown or missing:
            raise JobError(f"{path}: unknown keys {unknown}, missing keys {missing}")
        for key in ("results_dir", "channel", "python", "receiver_script"):
            if not isinstance(raw[key], str) or not raw[key] or "\0" in raw[key]:
                raise JobError(f"{path}: {key} must be a non-empty string, got {raw[key]!r}")
        if not _is_argv(raw["command"]):
            raise JobError(f"{path}: command must be a non-empty list of strings")
        if not isinstance(raw["setup"], list) or not all(_is_argv(a) for a in raw["setup"]):
            raise JobError(f"{path}: setup must be a list of non-empty lists of strings")
        env = raw.get("env", {})
        if not isinstance(env, dict) or not all(
            isinstance(k, str) and isinstance(v, str) and k and "=" not in k and "\0" not in k + v
            for k, v in env.items()
        ):
            raise JobError(f"{path}: env must map variable names to strings")
        limits = raw.get("timeouts", {})
        names = {f.name for f in fields(Timeouts)}
        if not isinstance(limits, dict) or set(limits) - names:
            raise JobError(f"{path}: timeouts must be an object with keys from {sorted(names)}")
        for key, value in limits.items():
            if (
                isinstance(value, bool)
                or not isinstance(value, int | float)
                or not 0 < value <= MAX_TIMEOUT_S
            ):
                raise JobError(
                    f"{path}: timeouts.{key} must be in (0, {MAX_TIMEOUT_S:g}] s, got {value!r}"
                )
        return Job(**{**raw, "env": dict(env), "timeouts": Timeouts(**limits)})


#: Longest any guest-side limit may be (s): a VM run is bounded by the host's own timeout.
MAX_TIMEOUT_S = 3600.0


class JobError(ValueError):
    """job.json cannot be used (unreadable, not JSON, a key missing or of the wrong type)."""


def _is_argv(value: Any) -> bool:
    return (
        isinstance(value, list)
        and len(value) > 0
        and all(isinstance(a, str) and "\0" not in a for a in value)
    )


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
