"""Shared set-up of the vcan VM tests: import path for tools/vcan_vm and the VM gate.

tools/vcan_vm is not an installed package; its parent folder goes on sys.path so the tests
import it as `vcan_vm`. `vm_available` skips a test, with the reason, when this host lacks a
program the VM needs (qemu-system-x86_64, candump, a static busybox, ...).
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tools"))

from vcan_vm.vm import DEFAULT_CACHE, missing_host_tools  # noqa: E402

#: Where the VM tests keep their results folders, to be looked at after a failure (build/ is
#: not in git).
RUNS_DIR = DEFAULT_CACHE / "runs"


@pytest.fixture
def vm_available() -> None:
    missing = missing_host_tools()
    if missing:
        pytest.skip(
            "vcan VM needs " + ", ".join(missing) + " (Debian: apt-get install qemu-system-x86 "
            "can-utils busybox-static kmod cpio xz-utils iproute2)"
        )


@pytest.fixture
def run_dir(request: pytest.FixtureRequest) -> Path:
    """A results folder for this test under build/vcan-vm/runs/ (kept after the run)."""
    name = request.node.name.replace("[", "-").replace("]", "").replace("/", "-")
    return RUNS_DIR / f"pytest-{name}"
