"""The CULane evaluators' lane interpolation in numpy: SciPy ``splprep(s=0)`` + ``splev``.

``splprep([x, y], s=0, k=k)`` fits FITPACK's parametric interpolating spline (Dierckx,
"Curve and Surface Fitting with Splines", 1993; routines ``parcur``/``fppara``): the
parameter of each point is its cumulative chord length divided by the total (``u[0] = 0``,
``u[-1] = 1``); for ``s = 0`` the knots are ``k + 1`` copies of 0 and of 1 with the interior
knots at the data parameters ``u[j]``, ``j = k // 2 + 1 ..`` (odd ``k``; none for ``k = 2``,
which only three points get). The coefficients come from FITPACK's own least-squares pass
(Givens rotations of each observation row, ``fpgivs``/``fprota``, then ``fpback``) and the
samples from ``splev``'s ``fpbspl`` sum, in the same floating-point operations and order:
the result is bit for bit SciPy's, which matters because the metric truncates the samples to
integers and FITPACK's end points can land a hair below a whole pixel (589.9999999999999).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

__all__ = ["chord_parameters", "interpolating_spline"]

FloatArray = npt.NDArray[np.float64]


def chord_parameters(points: FloatArray) -> FloatArray:
    """FITPACK ``parcur``'s parameters: cumulative chord length over the total, in [0, 1]."""
    steps = np.sqrt(np.sum(np.diff(points, axis=0) ** 2, axis=1))
    u = np.concatenate([[0.0], np.cumsum(steps)])
    u[1:] = u[1:] / u[-1]
    u[-1] = 1.0
    return u


def _knots(u: FloatArray, degree: int) -> FloatArray:
    """FITPACK's knots of the interpolating spline (``fpcurf``/``fppara`` with s = 0)."""
    m = u.shape[0]
    interior_count = m - degree - 1
    if interior_count <= 0:
        interior = np.zeros(0)
    elif degree % 2:
        start = degree // 2 + 1
        interior = u[start : start + interior_count]
    else:
        start = degree // 2 + 1
        interior = (
            u[start : start + interior_count] + u[start - 1 : start - 1 + interior_count]
        ) / 2
    return np.concatenate([np.zeros(degree + 1), interior, np.ones(degree + 1)])


def _fpbspl(t: list[float], k: int, x: float, span: int) -> list[float]:
    """FITPACK ``fpbspl``: the k + 1 B-splines non-zero at ``x``, ``t[span] <= x < t[span + 1]``."""
    h = [1.0] + [0.0] * k
    for j in range(1, k + 1):
        hh = h[:j]
        h[0] = 0.0
        for i in range(1, j + 1):
            li = span + i
            lj = li - j
            if t[li] == t[lj]:
                h[i] = 0.0
                continue
            f = hh[i - 1] / (t[li] - t[lj])
            h[i - 1] = h[i - 1] + f * (t[li] - x)
            h[i] = f * (x - t[lj])
    return h


def _givens(piv: float, ww: float) -> tuple[float, float, float]:
    """FITPACK ``fpgivs``: (cos, sin, new diagonal) of the rotation that zeroes ``piv``."""
    store = abs(piv)
    # Fortran's ``(ww/piv)**2`` is one multiplication; Python's ``** 2`` calls the C
    # library's pow, which is not always the correctly rounded square (one ulp off now and
    # then, and that ulp reaches the samples)
    if store >= ww:
        r = ww / piv
        dd = store * math.sqrt(1.0 + r * r)
    else:
        r = piv / ww
        dd = ww * math.sqrt(1.0 + r * r)
    return ww / dd, piv / dd, dd


def _fit(t: list[float], k: int, u: list[float], xs: list[list[float]]) -> list[list[float]]:
    """FITPACK ``fppara``'s least-squares pass (Givens rotations) and ``fpback``, weights 1."""
    n = len(t)
    k1 = k + 1
    nk1 = n - k1
    idim = len(xs[0])
    a = [[0.0] * k1 for _ in range(nk1)]
    z = [[0.0] * nk1 for _ in range(idim)]
    span = k  # 0-based: t[span] <= ui < t[span + 1]
    for ui, point in zip(u, xs, strict=True):
        xi = list(point)
        while not (ui < t[span + 1] or span == nk1 - 1):
            span += 1
        h = _fpbspl(t, k, ui, span)
        j = span - k1
        for i in range(k1):
            j += 1
            piv = h[i]
            if piv == 0.0:
                continue
            cos, sin, a[j][0] = _givens(piv, a[j][0])
            for d in range(idim):
                xi[d], z[d][j] = cos * xi[d] - sin * z[d][j], cos * z[d][j] + sin * xi[d]
            if i == k:
                break
            i2 = 0
            for i1 in range(i + 1, k1):
                i2 += 1
                h[i1], a[j][i2] = cos * h[i1] - sin * a[j][i2], cos * a[j][i2] + sin * h[i1]
    coefficients = []
    for d in range(idim):
        c = [0.0] * nk1
        c[nk1 - 1] = z[d][nk1 - 1] / a[nk1 - 1][0]
        i = nk1 - 2
        for jj in range(2, nk1 + 1):
            store = z[d][i]
            i1 = k if jj > k else jj - 1
            m = i
            for ll in range(i1):
                m += 1
                store = store - c[m] * a[i][ll + 1]
            c[i] = store / a[i][0]
            i -= 1
        coefficients.append(c)
    return coefficients


def _evaluate(t: list[float], k: int, c: list[float], x: float) -> float:
    """FITPACK ``splev`` at one parameter inside [t[k], t[n - k - 1]]."""
    n = len(t)
    k1 = k + 1
    nk1 = n - k1
    span = k
    while not (x < t[span + 1] or span == nk1 - 1):
        span += 1
    h = _fpbspl(t, k, x, span)
    sp = 0.0
    ll = span - k1
    for j in range(k1):
        ll += 1
        sp = sp + c[ll] * h[j]
    return sp


def interpolating_spline(points: FloatArray, degree: int, samples: int) -> FloatArray:
    """``splev(linspace(0, 1, samples), splprep(points.T, s=0, k=degree)[0])`` in numpy.

    Parameters
    ----------
    points : numpy.ndarray
        (m, 2) distinct consecutive points, ``m > degree``.
    degree : int
        Spline degree, 1 to 3.
    samples : int
        Number of parameter values evenly spaced in [0, 1].

    Returns
    -------
    numpy.ndarray
        (samples, 2) points on the spline.
    """
    u = chord_parameters(points)
    knots = _knots(u, degree).tolist()
    coefficients = _fit(knots, degree, u.tolist(), points.tolist())
    return np.array(
        [
            [_evaluate(knots, degree, c, float(x)) for c in coefficients]
            for x in np.linspace(0.0, 1.0, num=samples)
        ],
        dtype=np.float64,
    )
