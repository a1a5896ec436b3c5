"""Minimum-cost assignment (the Hungarian method, shortest augmenting paths with potentials).

Teams allocate a handful of sub-tasks to at most a few dozen robots (issue 23): an
``O(n^2 m)`` solver on a dense cost matrix is instant there, so it is written here rather
than adding SciPy (``scipy.optimize.linear_sum_assignment`` solves the same problem) as a
dependency of every install.
"""

from __future__ import annotations

import math
from collections.abc import Sequence


def assignment(cost: Sequence[Sequence[float]]) -> list[int]:
    """Column of each row in a minimum-total-cost assignment of an ``n x m`` matrix with
    ``n <= m`` (each row one column, each column at most one row).

    Costs must be finite (use a large number for a pair that must not be chosen).  Raises
    ``ValueError`` on a ragged matrix, more rows than columns or a non-finite cost.
    """
    n = len(cost)
    if n == 0:
        return []
    m = len(cost[0])
    if any(len(row) != m for row in cost):
        raise ValueError("cost matrix rows differ in length")
    if n > m:
        raise ValueError(f"{n} rows but {m} columns: every row needs a column of its own")
    if any(not math.isfinite(c) for row in cost for c in row):
        raise ValueError("cost matrix holds a non-finite cost")
    # 1-based arrays as in the classical formulation; column 0 is the virtual start.
    u = [0.0] * (n + 1)
    v = [0.0] * (m + 1)
    match = [0] * (m + 1)  # match[j]: row of column j (0: free)
    way = [0] * (m + 1)
    for i in range(1, n + 1):
        match[0] = i
        j0 = 0
        minv = [math.inf] * (m + 1)
        used = [False] * (m + 1)
        while True:
            used[j0] = True
            i0, delta, j1 = match[j0], math.inf, 0
            for j in range(1, m + 1):
                if used[j]:
                    continue
                cur = cost[i0 - 1][j - 1] - u[i0] - v[j]
                if cur < minv[j]:
                    minv[j], way[j] = cur, j0
                if minv[j] < delta:
                    delta, j1 = minv[j], j
            for j in range(m + 1):
                if used[j]:
                    u[match[j]] += delta
                    v[j] -= delta
                else:
                    minv[j] -= delta
            j0 = j1
            if match[j0] == 0:
                break
        while j0:  # augment along the path back to the virtual column
            j1 = way[j0]
            match[j0] = match[j1]
            j0 = j1
    out = [-1] * n
    for j in range(1, m + 1):
        if match[j]:
            out[match[j] - 1] = j - 1
    return out


__all__ = ["assignment"]
