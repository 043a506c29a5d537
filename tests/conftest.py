"""Suite-wide set-up: point the tests at the CULane sample beside this checkout.

The tests import the installed package (``make test`` installs this checkout in
editable mode; a regular install works as well), whose location need not say
where the repository is, so the sample is located from this file instead: ``<repo>/../shared/data/culane-sample``, unless
``$RONELD_SAMPLE_DIR`` is already set. Tests that need it skip when it is absent.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

_SAMPLE = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "culane-sample"

if "RONELD_SAMPLE_DIR" not in os.environ and _SAMPLE.is_dir():
    os.environ["RONELD_SAMPLE_DIR"] = str(_SAMPLE)


@pytest.fixture
def sample_dir() -> Path:
    """The CULane sample folder; skips the test, saying where to put it, when it is absent."""
    from pyroneld.culane import SAMPLE_DIR_ENV, default_sample_dir

    found = default_sample_dir()
    if found is None:
        pytest.skip(
            f"CULane sample not found: set ${SAMPLE_DIR_ENV} or place it at "
            "<repo>/../shared/data/culane-sample"
        )
    return found
