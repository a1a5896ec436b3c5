"""A plan that comes to rest early: problem (22) up to there, the robot held after it.

A long horizon is often mostly waiting: door puzzle 2 (``F[0,1000] goal`` and six untils,
K = 10,000) has Γ at the goal from step 230 on.  When Γ's positions (and a car's planned
headings) are constant from step ``k`` to ``K`` and zero inputs keep every state of the
model (eq. 23's unicycle, the car), fixing the inputs after ``k' = k + HOLD_SLACK_S / tau``
to zero turns problem (22) into problem (22) on steps ``0..k'`` with every row (22c)-(22d)
of a later step moved to step ``k'`` (the position no longer changes): the corridor cells of
the later segments and the later pairs all hold on ``p_k'``.  The cost (22a) is the same but
for the one term ``||u_{k'-1}||²_Q`` (the step down to rest), which the short problem does
not see.  :func:`held_problem` builds the short problem; :func:`held_controls` puts the held
inputs back, so that the driver re-simulates and checks the whole horizon against the full
problem's rows (nothing is assumed of the tail).  The driver falls back to the full problem
when the short one gives no answer and time is left.

Only from :data:`HOLD_MIN_TAIL` held steps on: shorter tails cost IPOPT little, and the
paper's missions keep their full problems (and their measured iteration counts).
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from stlctl.optimise.rows import unique

if TYPE_CHECKING:
    from stlctl.optimise.problem import OptimiseProblem

HOLD_MIN_TAIL = 1000
"""Steps of rest in Γ's tail from which problem (22) is solved up to the rest only (door
puzzle 2: 9,760 of 10,000 steps; a solve there went from 39 fine + 70 coarse IPOPT
iterations, 8.4 s CPU, to a problem of 240 steps)."""
HOLD_SLACK_S = 1.0
"""Seconds after Γ comes to rest that the short problem still covers (room to slow down)."""
REST_TOL = 1e-9  # m (rad): Γ is at rest where it moves less than this


def rest_step(problem: OptimiseProblem) -> int:
    """The first step from which Γ's positions (and planned headings) stay the same."""
    W = np.asarray(problem.waypoints, dtype=float)
    moving = np.any(np.abs(W - W[-1]) > REST_TOL, axis=1)
    if problem.headings is not None:
        h = np.asarray(problem.headings, dtype=float)
        moving |= np.abs(h - h[-1]) > REST_TOL
    idx = np.flatnonzero(moving)
    return int(idx[-1]) + 1 if len(idx) else 0


def holds_still(problem: OptimiseProblem) -> bool:
    """Whether zero inputs are allowed and keep every state of the model where it is (probed
    at the start and at states shifted from it: a double integrator's velocity moves it)."""
    robot = problem.robot
    lo, hi = robot.control_bounds()
    if np.any(np.asarray(lo) > 0.0) or np.any(np.asarray(hi) < 0.0):
        return False
    x0 = np.asarray(problem.start, dtype=float)
    probes = np.stack([x0, x0 + 1.0, x0 - 0.5])
    after = robot.step(probes, np.zeros((len(probes), robot.n_control)), problem.tau)
    return bool(np.allclose(after, probes, rtol=0.0, atol=1e-12))


def held_problem(problem: OptimiseProblem) -> OptimiseProblem | None:
    """Problem (22) on steps ``0..k'`` with the later rows moved to ``k'`` (module docstring),
    or ``None`` when Γ does not rest for :data:`HOLD_MIN_TAIL` steps or the model cannot
    hold still."""
    K = problem.K
    k = rest_step(problem)
    end = min(K, max(1, k + round(HOLD_SLACK_S / problem.tau)))
    if K - end < HOLD_MIN_TAIL or not holds_still(problem):
        return None
    cor, pr = problem.corridor, problem.pairs
    cells = np.asarray(cor.segment_cell, dtype=np.int64)
    tail = unique(cells[end:])
    tail = tail[tail != cells[end - 1]]  # the last kept segment's cell holds p_end already
    n_lab = len(pr.labels)
    labels = (
        *pr.labels,
        *(f"corridor cell {int(c)} (the robot held from step {end})" for c in tail),
    )
    extra_k = np.full(4 * len(tail), end, dtype=np.int64)
    pairs = replace(
        pr,
        k=np.minimum(np.asarray(pr.k, dtype=np.int64), end),
        labels=labels,
        rows_k=np.r_[np.minimum(np.asarray(pr.rows_k, dtype=np.int64), end), extra_k],
        rows_A=np.vstack(
            [np.asarray(pr.rows_A, dtype=float).reshape(-1, 2), cor.A[tail].reshape(-1, 2)]
        ),
        rows_b=np.r_[np.asarray(pr.rows_b, dtype=float), cor.b[tail].reshape(-1)],
        rows_pair=np.r_[
            np.asarray(pr.rows_pair, dtype=np.int64), np.repeat(n_lab + np.arange(len(tail)), 4)
        ],
    )
    corridor = replace(
        cor,
        segment_cell=cells[:end],
        unsafe_segments=tuple(s for s in cor.unsafe_segments if s < end),
    )
    heads = None if problem.headings is None else np.asarray(problem.headings)[: end + 1]
    return replace(
        problem,
        waypoints=np.asarray(problem.waypoints)[: end + 1],
        corridor=corridor,
        pairs=pairs,
        headings=heads,
    )


def held_controls(problem: OptimiseProblem, controls: np.ndarray) -> np.ndarray:
    """The short problem's ``controls`` ``(k', NC)`` with zero inputs up to ``problem.K``."""
    U = np.asarray(controls, dtype=float).reshape(-1, problem.robot.n_control)
    return np.vstack([U, np.zeros((problem.K - len(U), problem.robot.n_control))])


__all__ = [
    "HOLD_MIN_TAIL",
    "HOLD_SLACK_S",
    "held_controls",
    "held_problem",
    "holds_still",
    "rest_step",
]
