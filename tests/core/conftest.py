"""Shared fixtures of the core tests: hand-made probability maps with known lanes.

The maps are drawn analytically (Gaussian ridges along known lines), so each
test knows the answer the tracker should find.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pytest

# Sample map size of ENet-SAD's CULane output (../shared/data/culane-sample).
SAMPLE_H, SAMPLE_W = 351, 976


@dataclass(frozen=True)
class Ridge:
    """A straight lane x = a*y + b drawn as a Gaussian ridge of std `sigma` px across
    its normal, peak `peak` (in [0, 1]), from row `top` down to the bottom."""

    map_index: int
    a: float
    b: float
    sigma: float = 3.0
    peak: float = 0.98
    top: int = 0


def ridge_image(h: int, w: int, ridge: Ridge) -> npt.NDArray[np.float64]:
    """One map holding one ridge (float64 in [0, 1])."""
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float64)
    # perpendicular distance from the line x - a*y - b = 0
    d = (xx - ridge.a * yy - ridge.b) / np.sqrt(1.0 + ridge.a**2)
    img = ridge.peak * np.exp(-0.5 * (d / ridge.sigma) ** 2)
    img[: ridge.top] = 0.0
    return img


def make_maps(
    ridges: Sequence[Ridge],
    h: int = 120,
    w: int = 320,
    k: int = 4,
    dtype: type = np.uint8,
) -> npt.NDArray[np.generic]:
    """(K, H, W) maps with the given ridges (several ridges on one map add up, clipped)."""
    out = np.zeros((k, h, w), dtype=np.float64)
    for r in ridges:
        out[r.map_index] = np.maximum(out[r.map_index], ridge_image(h, w, r))
    if dtype == np.uint8:
        return np.round(out * 255.0).astype(np.uint8)
    return out.astype(np.float32)


def ego_pair(h: int = 120, w: int = 320, dtype: type = np.uint8, shift: float = 0.0, **kw: float):
    """A typical frame: ego-left lane leaning right, ego-right lane leaning left."""
    left = Ridge(1, a=-0.9, b=0.5 * w - 20 + 0.9 * (h - 1) + shift, **kw)
    right = Ridge(2, a=0.9, b=0.5 * w + 20 - 0.9 * (h - 1) + shift, **kw)
    return make_maps([left, right], h=h, w=w, dtype=dtype), left, right


def curve_pair(h: int = 120, w: int = 320) -> npt.NDArray[np.uint8]:
    """Two lanes leaning inwards and bending outwards at the top (both pass the curve test,
    curve mode after a few frames), over the lower 75 rows of (4, h, w) uint8 maps: 11
    points each at h = 120."""
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float64)
    u = h - 1 - yy
    maps = np.zeros((4, h, w))
    for k, sign, x0 in ((1, 1, 120.0), (2, -1, 200.0)):
        centre = x0 + sign * (0.9 * u - 0.008 * u**2)
        img = 0.9 * np.exp(-0.5 * ((xx - centre) / 2.0) ** 2)
        img[: h - 75] = 0.0
        maps[k] = img
    return np.round(maps * 255).astype(np.uint8)


@pytest.fixture
def curve_frame() -> Callable[..., npt.NDArray[np.uint8]]:
    return curve_pair


@pytest.fixture
def maps_of() -> Callable[..., npt.NDArray[np.generic]]:
    return make_maps


@pytest.fixture
def ridge() -> type[Ridge]:
    return Ridge


@pytest.fixture
def ego_frame() -> Callable[..., tuple]:
    return ego_pair
