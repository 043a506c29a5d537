"""Shared helpers of the pyroneld.synth tests: ridge-centre measurement on rendered maps, and
the import path of the simulator's research drivers (tools/synth, not an installed package).

``ridge_centre`` finds a ridge's centre in one map row independently of the renderer: the
sub-pixel peak of a parabola through the logarithms of the three samples around the arg-max
(exact for a Gaussian profile), restricted to a window around an expected column.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import numpy.typing as npt

# tools/synth is imported as the package ``synth`` (tests/vcan does the same for vcan_vm).
TOOLS = Path(__file__).resolve().parents[2] / "tools"
if str(TOOLS) not in sys.path:
    sys.path.insert(0, str(TOOLS))


def ridge_centre(row: npt.NDArray[np.floating], near: float, window: int = 25) -> float:
    """Sub-pixel column of the highest ridge within ``window`` px of column ``near``."""
    lo = max(int(near) - window, 1)
    hi = min(int(near) + window + 1, row.size - 1)
    seg = np.asarray(row[lo:hi], dtype=np.float64)
    i = int(np.argmax(seg)) + lo
    a, b, c = (float(v) for v in row[i - 1 : i + 2])
    if min(a, b, c) <= 0.0:
        return float(i)
    la, lb, lc = np.log(a), np.log(b), np.log(c)
    denom = la - 2.0 * lb + lc
    if denom >= 0.0:
        return float(i)
    return float(i + 0.5 * (la - lc) / denom)
