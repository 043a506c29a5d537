"""Hand-made frames that sit on a decision of the method, checked against the reference.

The agreement grid runs real and synthetic maps, where some rules never bite; these frames
are built so that one rule decides the result, and each test first checks (with the
reference alone) that the rule really changes the answer on its frame, so that agreement is
a statement about that rule.
"""

from __future__ import annotations

import agreement
import numpy as np
import roneld_ref
from test_agreement import TOL

import pyroneld

H, W, STEP = 200, 320, 11


def _sigma_floor_frame() -> np.ndarray:
    """Single dots (sigma ~0.39 px) and two-pixel dots (sigma ~0.89 px) on one lane: the
    median sigma is below the 0.5 px floor, so the floor sets the singles' weights."""
    maps = np.zeros((4, H, W), np.uint8)
    for k in range(7):
        y = STEP * k
        if k % 2 == 0:
            maps[0, y, 100] = 255
        else:
            maps[0, y, 103:105] = 255
    return maps


def test_sigma_floor_of_the_refit() -> None:
    maps = _sigma_floor_frame()
    cfg = pyroneld.TrackerConfig.preset("roneldv2").replace(ego_maps=(None, None))
    (det,) = roneld_ref.Reference(cfg).update(maps).detections
    sig = det.point_sigma
    med = roneld_ref.median(list(sig))
    assert med < roneld_ref.SIGMA_FLOOR < sig.max()
    # sensitivity: a floor of 1 px would give another line
    s = np.maximum(np.maximum(sig, med), 1.0)
    x, y = det.points[:, 0], det.points[:, 1]
    a1, b1 = roneld_ref.fit(x, y, det.point_confidence / (s * s))
    assert max(abs(a1 * yy + b1 - det.x_at(yy)) for yy in (0.0, H - 1.0)) > 50 * TOL["line_px"]
    out = agreement.run([maps, maps], cfg)
    assert not out.mismatches, out.mismatches
    assert out.worst["line_px"] <= TOL["line_px"]
    assert out.worst["sigma_px"] <= TOL["sigma_px"]
