"""Suite-wide set-up: point the tests at the CULane sample beside this checkout.

The tests import the installed package (``make test`` installs this checkout in
editable mode; a regular install works as well), whose location need not say
where the repository is, so the sample is located from this file instead:
``<repo>/../shared/data/culane-sample``, unless ``$RONELD_SAMPLE_DIR`` is already
set. Tests that need it skip when it is absent,
except under ``CI=true``: CI has the sample, so a missing sample there is a broken
set-up and the tests fail instead of skipping quietly. The hook below turns every
skip whose reason starts with "CULane sample not found" (this fixture's message and
the few tests that locate the sample themselves) into a failure under ``CI=true``.

Under ``CI=true`` the property tests run derandomized (hypothesis's ``ci`` profile below): the
same examples on every run, so that CI's verdict on a commit does not depend on the draw.
Elsewhere each run draws new examples (and keeps any failure in ``.hypothesis/``), which is
where the properties look for new counterexamples; ``make fuzz`` does the same for the C library.

It also puts the longest test files first: ``make test`` runs the suite with pytest-xdist,
which hands out whole files in collection order, so a long file collected last would leave
the other worker idle at the end.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import settings

_SAMPLE = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "culane-sample"

if "RONELD_SAMPLE_DIR" not in os.environ and _SAMPLE.is_dir():
    os.environ["RONELD_SAMPLE_DIR"] = str(_SAMPLE)


SAMPLE_MISSING = "CULane sample not found"

settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI") == "true":
    settings.load_profile("ci")

#: The files that take longest (``pytest --durations``: the VM boots under TCG, the synthetic
#: drives), run first; the other files keep their order.
LONGEST_FIRST = (
    "tests/vcan/test_vcan_vm.py",
    "tests/synth/test_tracking.py",
    "tests/ldw/test_scenarios.py",
    "tests/ldw/test_lanes_input.py",
    "tests/synth/test_lane_tracking.py",
    "tests/synth/test_report_share.py",
)


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Longest files first (see the module docstring); a stable sort, so tests within a file
    and the other files keep their order."""
    root = Path(__file__).resolve().parents[1]

    def rank(item: pytest.Item) -> int:
        path = item.path.resolve()
        rel = path.relative_to(root).as_posix() if root in path.parents else ""
        return LONGEST_FIRST.index(rel) if rel in LONGEST_FIRST else len(LONGEST_FIRST)

    items.sort(key=rank)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo[None]):  # type: ignore[no-untyped-def]
    """Under CI=true a test skipped for a missing CULane sample is reported as failed."""
    outcome = yield
    report = outcome.get_result()
    if not report.skipped or os.environ.get("CI") != "true":
        return
    reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
    if reason.startswith("Skipped: "):
        reason = reason[len("Skipped: ") :]
    if reason.startswith(SAMPLE_MISSING):
        report.outcome = "failed"
        report.longrepr = f"{reason} -- the sample is required under CI=true"


@pytest.fixture
def sample_dir() -> Path:
    """The CULane sample folder; skips the test, saying where to put it, when it is absent."""
    from pyroneld.culane import SAMPLE_DIR_ENV, default_sample_dir

    found = default_sample_dir()
    if found is None:
        message = (
            f"CULane sample not found: set ${SAMPLE_DIR_ENV} or place it at "
            "<repo>/../shared/data/culane-sample"
        )
        pytest.skip(message)
    return found
