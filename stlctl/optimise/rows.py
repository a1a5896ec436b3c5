"""The linear rows of problem (22) on the positions: the corridor (22c) and the pairs (22d).

Every row reads ``A @ p_j <= b``.  Corridor rows put both ends of every segment in its cell
(decision 3 of docs/design.md); pair rows come from :func:`stlctl.corridor.pair_constraints`.
Axis-aligned rows become variable bounds (:func:`split_rows`), which IPOPT treats far more
cheaply; the others stay one constant sparse matrix.  On a coarse grid (the coarse-to-fine
start) a row may hold between two points (:func:`coarse_rows`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from stlctl.optimise.problem import OptimiseProblem

Rows = tuple[np.ndarray, np.ndarray, np.ndarray]  # (point index (N,), A (N, 2), b (N,))


def unique(a: np.ndarray) -> np.ndarray:
    """Sorted distinct values (``np.unique`` without its lazy ``numpy.ma`` import, ~25 ms)."""
    a = np.sort(a, kind="stable")
    return a[np.r_[True, a[1:] != a[:-1]]] if len(a) else a


def unique_rows(m: np.ndarray) -> np.ndarray:
    """The distinct rows of ``m (N, C)``, sorted lexicographically (``np.unique(m, axis=0)``
    without its ``numpy.ma`` import)."""
    if not len(m):
        return m
    m = m[np.lexsort(m.T[::-1])]
    return m[np.r_[True, np.any(m[1:] != m[:-1], axis=1)]]


def linear_rows(problem: OptimiseProblem) -> Rows:
    """All rows of (22c) and (22d) as ``(point index (N,), A (N, 2), b (N,))``.

    Corridor rows: point ``j`` lies in the cells of segments ``j-1`` and ``j`` (each pair
    ``(j, cell)`` once); then the pair rows.
    """
    cor, K = problem.corridor, problem.K
    if K > 0:
        seg = np.arange(K)
        cell = np.asarray(cor.segment_cell, dtype=np.int64)
        j = np.r_[seg, seg + 1]
        c = np.r_[cell, cell]
        key = unique(j * max(cor.M, 1) + c)
        j, c = key // max(cor.M, 1), key % max(cor.M, 1)
        cj = np.repeat(j, 4)
        cA = cor.A[c].reshape(-1, 2)
        cb = cor.b[c].reshape(-1)
    else:
        cj, cA, cb = np.empty(0, np.int64), np.empty((0, 2)), np.empty(0)
    pr = problem.pairs
    return (
        np.r_[cj, np.asarray(pr.rows_k, dtype=np.int64)],
        np.vstack([cA, np.asarray(pr.rows_A, dtype=float).reshape(-1, 2)]),
        np.r_[cb, np.asarray(pr.rows_b, dtype=float)],
    )


@dataclass(frozen=True, eq=False)
class Split:
    """Rows of (22c)-(22d) on ``p_1..p_K``: axis-aligned ones as position bounds, others kept.

    ``lo``/``hi`` ``(K+1, 2)`` bound ``(px, py)`` per step (row 0 unused: ``p_0`` is fixed);
    the remaining general rows read ``A[i] @ p_{j[i]} + A2[i] @ p_{j2[i]} <= b[i]`` (``A2``
    is zero but on a coarse grid, where a row may hold between two points).
    """

    lo: np.ndarray
    hi: np.ndarray
    j: np.ndarray
    A: np.ndarray
    b: np.ndarray
    j2: np.ndarray
    A2: np.ndarray


def split_rows(
    rows: Rows,
    K: int,
    second: tuple[np.ndarray, np.ndarray] | None = None,
) -> Split:
    """Axis-aligned rows become variable bounds, which IPOPT treats far more cheaply.

    ``second`` ``(j2 (N,), A2 (N, 2))`` adds a second point to each row (zeros for none).
    """
    j, A, b = rows
    j2, A2 = second if second is not None else (j, np.zeros_like(A))
    one = ~np.any(A2 != 0.0, axis=1)
    free = (j > 0) | ~one  # p_0 is fixed; its one-point rows are checked in numpy
    j, A, b, j2, A2, one = j[free], A[free], b[free], j2[free], A2[free], one[free]
    lo = np.full((K + 1, 2), -np.inf)
    hi = np.full((K + 1, 2), np.inf)
    general = np.ones(len(j), dtype=bool)
    for axis in (0, 1):
        on = one & (np.abs(A[:, 1 - axis]) <= 1e-12) & (np.abs(np.abs(A[:, axis]) - 1.0) <= 1e-12)
        up = on & (A[:, axis] > 0)
        down = on & (A[:, axis] < 0)
        np.minimum.at(hi[:, axis], j[up], b[up] / A[up, axis])
        np.maximum.at(lo[:, axis], j[down], b[down] / A[down, axis])
        general &= ~on
    g = general
    return Split(lo=lo, hi=hi, j=j[g], A=A[g], b=b[g], j2=j2[g], A2=A2[g])


def coarse_grid(K: int, stride: int) -> np.ndarray:
    """Fine step index of each coarse point: ``0, s, 2s, ..., K`` (the last step may be short)."""
    return unique(np.r_[np.arange(0, K + 1, max(1, stride)), K])


def _row_ids(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The same id for equal rows ``(A[i], b[i])``, ids ``0..n-1`` in sorted order."""
    if len(b) == 0:
        return np.empty(0, dtype=np.int64)
    order = np.lexsort((b, A[:, 1], A[:, 0]))
    M = np.c_[A, b][order]
    ids = np.empty(len(b), dtype=np.int64)
    ids[order] = np.cumsum(np.r_[True, np.any(M[1:] != M[:-1], axis=1)]) - 1
    return ids


def _first_of_each(keys: np.ndarray) -> np.ndarray:
    """Indices of the first occurrence of each distinct value of sorted ``keys``."""
    return np.flatnonzero(np.r_[True, keys[1:] != keys[:-1]]) if len(keys) else keys


def coarse_rows(
    problem: OptimiseProblem,
    grid: np.ndarray,
    rows: Rows | None = None,
) -> tuple[Rows, tuple[np.ndarray, np.ndarray]]:
    """The rows of (22c)-(22d) for the coarse points ``grid``, as ``(j, A, b), (j2, A2)``
    for :func:`split_rows`.

    A corridor row stays when its point is a coarse point (the cells of the two fine segments
    that meet there).  A pair row of fine step ``k`` between coarse points ``m`` and ``m+1``
    holds on the interpolated point ``(1-α) P_m + α P_{m+1}`` that :func:`refine` puts
    there, so the pairs hold exactly on the refined start.  The row is linear in α: per coarse
    step only its smallest and largest α are kept, and none when the row already holds at
    both ends (a ``G`` sub-task pins every step).  Only the fine problem's warm start is
    solved on these rows, never the answer.  ``rows`` are ``linear_rows(problem)`` when the
    caller has them already.
    """
    j, A, b = rows if rows is not None else linear_rows(problem)
    n_cor = len(j) - len(problem.pairs.rows_k)
    M = len(grid) - 1
    at = np.full(problem.K + 1, -1)
    at[grid] = np.arange(M + 1)
    keep = at[j[:n_cor]] >= 0
    cj, cA, cb = at[j[:n_cor][keep]], A[:n_cor][keep], b[:n_cor][keep]
    pk, pA, pb = j[n_cor:], A[n_cor:], b[n_cor:]
    ids = _row_ids(pA, pb)
    n_id = int(ids.max()) + 1 if len(ids) else 1
    on = at[pk] >= 0
    held = np.sort(at[pk[on]] * n_id + ids[on])  # (coarse point, row) pairs that hold
    m = np.clip(np.searchsorted(grid, pk, side="right") - 1, 0, max(M - 1, 0))
    alpha = (pk - grid[m]) / np.maximum(grid[np.minimum(m + 1, M)] - grid[m], 1)

    def holds(key: np.ndarray) -> np.ndarray:
        i = np.clip(np.searchsorted(held, key), 0, max(len(held) - 1, 0))
        return held[i] == key if len(held) else np.zeros(len(key), dtype=bool)

    two = ~on & ~(holds(m * n_id + ids) & holds((m + 1) * n_id + ids))
    t = np.flatnonzero(two)
    key = m[t] * n_id + ids[t]
    order = np.lexsort((alpha[t], key))
    t, key = t[order], key[order]
    first = _first_of_each(key)
    last = np.r_[first[1:] - 1, len(t) - 1] if len(t) else first
    t = t[unique(np.r_[first, last])] if len(t) else t
    one_j = np.r_[cj, at[pk[on]]]
    one = np.c_[one_j, np.vstack([cA, pA[on]]), np.r_[cb, pb[on]]]
    one = one[np.lexsort(one.T[::-1])] if len(one) else one
    one = one[np.r_[True, np.any(one[1:] != one[:-1], axis=1)]] if len(one) else one
    a_t = alpha[t][:, None]
    j_all = np.r_[one[:, 0].astype(np.int64), m[t]]
    A_all = np.vstack([one[:, 1:3], (1.0 - a_t) * pA[t]])
    j2_all = np.r_[one[:, 0].astype(np.int64), m[t] + 1]
    A2_all = np.vstack([np.zeros((len(one), 2)), a_t * pA[t]])
    return (j_all, A_all, np.r_[one[:, 3], pb[t]]), (j2_all, A2_all)


__all__ = [
    "Rows",
    "Split",
    "coarse_grid",
    "coarse_rows",
    "linear_rows",
    "split_rows",
    "unique",
]
