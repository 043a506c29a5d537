"""Shared helpers of the pyroneld.synth tests: ridge-centre measurement on rendered maps.

``ridge_centre`` finds a ridge's centre in one map row independently of the renderer: the
sub-pixel peak of a parabola through the logarithms of the three samples around the arg-max
(exact for a Gaussian profile), restricted to a window around an expected column.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt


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
