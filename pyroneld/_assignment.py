"""Linear sum assignment in numpy, step for step as SciPy's ``linear_sum_assignment``.

The lane metrics match truth and predicted lanes one to one so that the summed IoU is
largest. SciPy solves this with the shortest augmenting path method (Crouse, "On
implementing 2D rectangular assignment algorithms", IEEE TAES 52(4), 2016; SciPy's
``optimize/rectangular_lsap/rectangular_lsap.cpp``). This module follows that code
operation for operation (same transposition of tall matrices, same negation to maximise,
same reverse scan order and tie rule), so it returns not only an optimal assignment
but the same one SciPy returns when several are optimal: the matched IoU of each lane, and
so the true-positive counts, cannot differ. The matrices here are small (a frame has about
ten lanes), so plain Python loops are fast enough.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

__all__ = ["linear_sum_assignment"]

IntArray = npt.NDArray[np.intp]


def _augmenting_path(
    cost: list[list[float]],
    u: list[float],
    v: list[float],
    path: list[int],
    row4col: list[int],
    shortest: list[float],
    row: int,
    sr: list[bool],
    sc: list[bool],
) -> tuple[int, float]:
    """One shortest augmenting path from ``row``: (sink column or -1, its length)."""
    nc = len(v)
    min_val = 0.0
    remaining = [nc - it - 1 for it in range(nc)]  # reverse order, as SciPy fills it
    sr[:] = [False] * len(sr)
    sc[:] = [False] * nc
    shortest[:] = [math.inf] * nc
    i = row
    sink = -1
    while sink == -1:
        index = -1
        lowest = math.inf
        sr[i] = True
        for it, j in enumerate(remaining):
            r = min_val + cost[i][j] - u[i] - v[j]
            if r < shortest[j]:
                path[j] = i
                shortest[j] = r
            if shortest[j] < lowest or (shortest[j] == lowest and row4col[j] == -1):
                lowest = shortest[j]
                index = it
        min_val = lowest
        if min_val == math.inf:
            return -1, min_val
        j = remaining[index]
        if row4col[j] == -1:
            sink = j
        else:
            i = row4col[j]
        sc[j] = True
        remaining[index] = remaining[-1]
        remaining.pop()
    return sink, min_val


def linear_sum_assignment(
    cost_matrix: npt.ArrayLike, maximize: bool = False
) -> tuple[IntArray, IntArray]:
    """Solve the linear sum assignment problem as ``scipy.optimize.linear_sum_assignment``.

    Parameters
    ----------
    cost_matrix : array-like
        (R, C) finite costs.
    maximize : bool, optional
        Maximise the summed cost instead of minimising it.

    Returns
    -------
    rows, cols : numpy.ndarray
        ``min(R, C)`` row and column indices of the assignment, rows increasing.

    Raises
    ------
    ValueError
        The matrix is not 2-D or holds a NaN or an infinite value.
    """
    matrix = np.asarray(cost_matrix, dtype=np.float64)
    if matrix.ndim != 2:
        raise ValueError(f"expected a matrix (2-D array), got a {matrix.ndim}-D array")
    if not np.all(np.isfinite(matrix)):
        raise ValueError("cost matrix is infeasible or holds a NaN")
    nr, nc = matrix.shape
    if nr == 0 or nc == 0:
        return np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp)
    transpose = nc < nr
    work = matrix.T if transpose else matrix
    if maximize:
        work = -work
    nr, nc = work.shape
    cost = work.tolist()
    u = [0.0] * nr
    v = [0.0] * nc
    shortest = [math.inf] * nc
    path = [-1] * nc
    col4row = [-1] * nr
    row4col = [-1] * nc
    sr = [False] * nr
    sc = [False] * nc
    for cur in range(nr):
        sink, min_val = _augmenting_path(cost, u, v, path, row4col, shortest, cur, sr, sc)
        if sink < 0:
            raise ValueError("cost matrix is infeasible")
        u[cur] += min_val
        for i in range(nr):
            if sr[i] and i != cur:
                u[i] += min_val - shortest[col4row[i]]
        for j in range(nc):
            if sc[j]:
                v[j] -= min_val - shortest[j]
        j = sink
        while True:
            i = path[j]
            row4col[j] = i
            col4row[i], j = j, col4row[i]
            if i == cur:
                break
    if transpose:
        order = sorted(range(nr), key=lambda r: col4row[r])
        return (
            np.array([col4row[r] for r in order], dtype=np.intp),
            np.array(order, dtype=np.intp),
        )
    return np.arange(nr, dtype=np.intp), np.array(col4row, dtype=np.intp)
