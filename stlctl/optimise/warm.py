"""The optimiser's start (problem (22)'s initial guess): states and controls from Γ, with
waits spread into the drive after them where that helps IPOPT (:func:`spread_waits`)."""

from __future__ import annotations

import math

import numpy as np

from stlctl.optimise.problem import OptimiseProblem
from stlctl.optimise.rows import linear_rows


def warm_start(
    problem: OptimiseProblem, *, reverse: bool = False, steps: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """States ``(K+1, NS)`` and controls ``(K, NC)`` guessed from Γ and, for a car, the
    planned headings (the model's ``warm_start_planned``); ``steps`` ``(K,)`` are the steps'
    durations when they are not all tau (a coarse grid)."""
    tau = problem.tau if steps is None else np.asarray(steps, dtype=float)
    positions = problem.waypoints
    if steps is None and problem.headings is None:
        positions = spread_waits(problem, MIN_WAIT)
    return problem.robot.warm_start_planned(
        positions, tau, headings=problem.headings, reverse=reverse
    )


MIN_WAIT = 2.0
"""Seconds a stand of Γ lasts at least for :func:`spread_waits` to spread it (shorter ones
are the planner's turns in place at corners)."""


MIN_TURN = math.pi / 2
"""Radians the drive after a wait turns from the drive before it, more than which
:func:`spread_waits` spreads the wait (a wait before a drive straight on is left: measured on
``missions/paper-scenario-2.yaml``, spreading those took 29-34 iterations to 46-55 on two
seeds of five, to a dearer optimum)."""


def _turn(d0: np.ndarray, d1: np.ndarray) -> float:
    """The angle (rad, 0..pi) between two directions."""
    return abs(math.atan2(d0[0] * d1[1] - d0[1] * d1[0], d0[0] * d1[0] + d0[1] * d1[1]))


def spread_waits(problem: OptimiseProblem, min_wait: float = MIN_WAIT) -> np.ndarray:
    """Γ's positions ``(K+1, 2)`` with each wait spread into the drive after it: a stand of
    ``min_wait`` s or more (steps ``a..b-1`` that do not move) whose next drive turns back
    by more than ``MIN_TURN`` from the last (or that starts the plan) and the moving steps
    ``b..c-1`` after it become one drive along the same polyline at one speed over steps
    ``a..c`` — where every row of (22c)-(22d) at those steps still holds (else that stretch
    is kept).

    The cost (22a) sums squared steps, so its optimum never waits and then drives: it drives
    slowly through the wait.  From Γ's wait IPOPT must find that drive itself, a large move
    along an almost flat cost (issue 22: ``missions/response-doorway.yaml`` took 28-133
    iterations by seed, stalling in tiny steps while the turn after the printer's wait moved
    through it); from the spread start it took 21-24 (seeds 0-5)."""
    W = np.array(problem.waypoints, dtype=float)
    K = len(W) - 1
    if K < 2:
        return W
    L = np.hypot(*np.diff(W, axis=0).T)
    still = L <= 1e-12
    j, A, b = linear_rows(problem)
    order = np.argsort(j, kind="stable")
    j, A, b = j[order], A[order], b[order]
    k = 0
    while k < K:
        if not still[k]:
            k += 1
            continue
        a = k
        while k < K and still[k]:
            k += 1
        if k >= K or (k - a) * problem.tau < min_wait - 1e-9:
            continue
        c = k
        while c < K and not still[c]:
            c += 1
        if a > 0 and _turn(W[a] - W[a - 1], W[k + 1] - W[k]) <= MIN_TURN:
            k = c
            continue
        seg = W[k : c + 1]
        d = np.concatenate([[0.0], np.cumsum(L[k:c])])
        at = np.linspace(0.0, d[-1], c - a + 1)
        new = np.c_[np.interp(at, d, seg[:, 0]), np.interp(at, d, seg[:, 1])]
        lo, hi = np.searchsorted(j, a), np.searchsorted(j, c, side="right")
        rows = slice(lo, hi)
        if np.all(np.einsum("ij,ij->i", A[rows], new[j[rows] - a]) <= b[rows] + 1e-9):
            W[a : c + 1] = new
        k = c
    return W


__all__ = ["MIN_TURN", "MIN_WAIT", "spread_waits", "warm_start"]
