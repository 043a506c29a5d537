"""The oracle's modules (roneld_ref, agreement) are plain modules beside the tests: put
this folder on sys.path so the tests import them by name under --import-mode=importlib."""

from __future__ import annotations

import sys
from pathlib import Path

_HERE = str(Path(__file__).resolve().parent)
if _HERE not in sys.path:
    sys.path.insert(0, _HERE)
