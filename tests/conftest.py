"""Suite-wide set-up: point the tests at the CULane sample beside this checkout.

The tests import the installed package (``make test`` does a regular install),
whose location says nothing about where the repository is, so the sample is
located from this file instead: ``<repo>/../shared/data/culane-sample``, unless
``$RONELD_SAMPLE_DIR`` is already set. Tests that need it skip when it is absent.
"""

from __future__ import annotations

import os
from pathlib import Path

_SAMPLE = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "culane-sample"

if "RONELD_SAMPLE_DIR" not in os.environ and _SAMPLE.is_dir():
    os.environ["RONELD_SAMPLE_DIR"] = str(_SAMPLE)
