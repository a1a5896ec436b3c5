"""The coarse-to-fine start of problem (22): a warm start from the problem on a coarser grid.

From the solver's ``coarse_min_k`` steps on (IPOPT: 2000), problem (22) is first solved on
every :func:`coarse_stride`-th step (10, fewer for a fast robot;
:func:`~stlctl.optimise.rows.coarse_rows`), the solution interpolated onto all steps
(:func:`refine`), and the fine problem started from there (a
:class:`~stlctl.optimise.solver.Start` of origin ``"coarse"``: IPOPT then takes a small
barrier parameter and may stop at its acceptable level, ``ipopt.FINE_ACCEPTABLE``).  With
IPOPT that takes about a third of the fine iterations a start from Γ takes
(benchmarks/README.md).  Only the fine problem's warm start comes from the coarse
grid, never the answer.  Any :class:`~stlctl.optimise.solver.NLPSolver` runs both grids.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from stlctl.optimise.rows import Rows, Split, coarse_grid, coarse_rows, split_rows
from stlctl.optimise.solver import NLPSolver, Program, SolverRun, SolveStatus, Start
from stlctl.optimise.warm import warm_start

if TYPE_CHECKING:
    from stlctl.deadline import Deadline
    from stlctl.optimise.problem import OptimiseProblem

COARSE_STRIDE = 10  # fine steps per coarse step (at most; see coarse_stride)
COARSE_STEP_M = 1.5
"""The longest coarse step (m) at ``v_max``: the stride is cut so that ``stride x tau x v_max``
stays within it.  On door puzzle 2 (v_max = 3 m/s, tau = 0.1 s) every 10th step is 3 m
through 1 m doorways and around 0.5 m keys: IPOPT called that coarse problem infeasible (34
iterations) and the fine run then started from Γ (72 iterations, 10.7 s CPU in all); on
every 5th step (1.5 m) the coarse run converged and the fine run from it took 30 iterations
(4.6 s CPU in all; smooth cost 49.9 against 45.2, another local optimum).  A wide random
mission of K = 3261 (2.25 m/s, tau = 0.08): every 8th step instead of every 10th, 76 + 23
iterations and 1.2 s CPU instead of 62 + 103 and 5.7 s.  The paper's robots (~1 m/s) at
tau <= 0.1 keep the stride of 10."""


def coarse_stride(problem: OptimiseProblem) -> int:
    """Fine steps per coarse step: :data:`COARSE_STRIDE`, cut to :data:`COARSE_STEP_M` of
    travel at ``v_max`` (never below 2)."""
    step = problem.tau * float(problem.robot.speed_max)
    if not step > 0.0:
        return COARSE_STRIDE
    return int(max(2, min(COARSE_STRIDE, math.floor(COARSE_STEP_M / step + 1e-9))))


def use_coarse(problem: OptimiseProblem, solver: NLPSolver) -> bool:
    """Whether :func:`optimise` starts coarse-to-fine with ``solver`` (its ``coarse_min_k``,
    read at call time, so tests may lower it)."""
    at = solver.coarse_min_k
    return at is not None and at <= problem.K and COARSE_STRIDE > 1


def refine(
    grid: np.ndarray, states: np.ndarray, controls: np.ndarray, K: int
) -> tuple[np.ndarray, np.ndarray]:
    """Coarse states ``(M+1, NS)`` and controls ``(M, NC)`` on ``grid`` onto all ``K`` steps,
    interpolated linearly (a control between the middles of its coarse steps)."""
    k = np.arange(K + 1)
    X = np.stack([np.interp(k, grid, states[:, i]) for i in range(states.shape[1])], axis=1)
    mid, c = (grid[1:] + grid[:-1]) / 2.0, k[:-1] + 0.5
    U = [np.interp(c, mid, controls[:, i]) for i in range(controls.shape[1])]
    return X, np.stack(U, axis=1)


def coarse_run(
    problem: OptimiseProblem,
    stride: int,
    fine_rows: Rows,
    solver: NLPSolver,
    deadline: Deadline,
) -> tuple[SolverRun, np.ndarray] | None:
    """Problem (22) on every ``stride``-th step and its grid (None when its rows clash)."""
    grid = coarse_grid(problem.K, stride)
    heads = None if problem.headings is None else problem.headings[grid]
    coarse = replace(problem, waypoints=np.asarray(problem.waypoints)[grid], headings=heads)
    steps = np.diff(grid) * problem.tau
    rows, second = coarse_rows(problem, grid, fine_rows)
    split = split_rows(rows, coarse.K, second)
    if np.any(split.lo > split.hi + 1e-12):
        return None
    X0, U0 = warm_start(coarse, reverse=True, steps=steps)
    run = solver.solve(Program(coarse, split, steps), Start(X0, U0, "plan"), deadline)
    return run, grid


@dataclass(frozen=True, eq=False)
class CoarseStart:
    """What the coarse-to-fine start did: its ``runs`` (the coarse one, then the fine one
    from it when the coarse run converged), ``info`` for the report (coarse steps, status,
    iterations), and the last iterate on the fine grid, ``states`` ``(K+1, 3)`` and
    ``controls`` ``(K, 2)`` (the coarse one refined when no fine run was made)."""

    runs: tuple[SolverRun, ...]
    info: dict[str, Any]
    states: np.ndarray
    controls: np.ndarray

    @property
    def fine(self) -> SolverRun | None:
        """The fine run from the coarse solution, if there was one."""
        return self.runs[-1] if len(self.runs) > 1 else None

    @property
    def infeasible(self) -> bool:
        """Whether the solver called the coarse problem infeasible."""
        return self.runs[0].status == SolveStatus.INFEASIBLE


def coarse_to_fine(
    problem: OptimiseProblem, split: Split, rows: Rows, deadline: Deadline, solver: NLPSolver
) -> CoarseStart | None:
    """The coarse run (at most half of the time to ``deadline``), then, if it converged, the
    fine run from its refined solution; None when the coarse rows clash (no run at all)."""
    first = coarse_run(problem, coarse_stride(problem), rows, solver, deadline.share(0.5))
    if first is None:
        return None
    crun, grid = first
    info = {"steps": len(grid) - 1, "status": crun.solver_status, "iterations": crun.iterations}
    Xc, Uc = refine(grid, crun.states, crun.controls, problem.K)
    if not crun.converged:
        return CoarseStart((crun,), info, Xc, Uc)
    frun = solver.solve(Program(problem, split), Start(Xc, Uc, "coarse"), deadline)
    return CoarseStart((crun, frun), info, frun.states, frun.controls)


__all__ = [
    "COARSE_STEP_M",
    "COARSE_STRIDE",
    "CoarseStart",
    "coarse_run",
    "coarse_stride",
    "coarse_to_fine",
    "refine",
    "use_coarse",
]
