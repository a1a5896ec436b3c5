"""The coarse-to-fine start of problem (22): a warm start from the problem on a coarser grid.

From :data:`COARSE_MIN_K` steps on, problem (22) is first solved on every
:data:`COARSE_STRIDE`-th step (:func:`~stlctl.optimise.rows.coarse_rows`), the solution
interpolated onto all steps (:func:`refine`), and the fine problem started from there with a
small barrier parameter.  That takes about a third of the fine IPOPT iterations a start from
Γ takes (benchmarks/README.md).  Only the fine problem's warm start comes from the coarse
grid, never the answer.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from stlctl.optimise import ipopt
from stlctl.optimise.ipopt import IpoptRun, sets_option, wall_time
from stlctl.optimise.problem import warm_start
from stlctl.optimise.rows import Rows, Split, coarse_grid, coarse_rows, split_rows

if TYPE_CHECKING:
    from stlctl.deadline import Deadline
    from stlctl.optimise.problem import OptimiseProblem

COARSE_MIN_K = 2000  # from here on the coarse-to-fine start pays (benchmarks/README.md)
COARSE_STRIDE = 10  # fine steps per coarse step
FINE_MU_INIT = 1e-5  # IPOPT's first barrier parameter when started from the coarse solution


def use_coarse(problem: OptimiseProblem) -> bool:
    """Whether :func:`optimise` starts coarse-to-fine (read at call time, so tests may lower
    :data:`COARSE_MIN_K`)."""
    return problem.K >= COARSE_MIN_K and COARSE_STRIDE > 1


def refine(
    grid: np.ndarray, states: np.ndarray, controls: np.ndarray, K: int
) -> tuple[np.ndarray, np.ndarray]:
    """Coarse states ``(M+1, 3)`` and controls ``(M, 2)`` on ``grid`` onto all ``K`` steps,
    interpolated linearly (a control between the middles of its coarse steps)."""
    k = np.arange(K + 1)
    X = np.stack([np.interp(k, grid, states[:, i]) for i in range(3)], axis=1)
    mid, c = (grid[1:] + grid[:-1]) / 2.0, k[:-1] + 0.5
    return X, np.stack([np.interp(c, mid, controls[:, i]) for i in range(2)], axis=1)


def coarse_run(
    problem: OptimiseProblem,
    stride: int,
    fine_rows: Rows,
    overrides: dict[str, Any] | None = None,
) -> tuple[IpoptRun, np.ndarray] | None:
    """Problem (22) on every ``stride``-th step and its grid (None when its rows clash)."""
    grid = coarse_grid(problem.K, stride)
    coarse = replace(problem, waypoints=np.asarray(problem.waypoints)[grid])
    steps = np.diff(grid) * problem.tau
    rows, second = coarse_rows(problem, grid, fine_rows)
    split = split_rows(rows, coarse.K, second)
    if np.any(split.lo > split.hi + 1e-12):
        return None
    X0, U0 = warm_start(coarse, reverse=True, steps=steps)
    run = ipopt.run_ipopt(coarse, split, X0, U0, steps=steps, overrides=overrides, start="plan")
    return run, grid


@dataclass(frozen=True, eq=False)
class CoarseStart:
    """What the coarse-to-fine start did: its ``runs`` (the coarse one, then the fine one
    from it when the coarse run converged), ``info`` for the report (coarse steps, status,
    iterations), and the last iterate on the fine grid, ``states`` ``(K+1, 3)`` and
    ``controls`` ``(K, 2)`` (the coarse one refined when no fine run was made)."""

    runs: tuple[IpoptRun, ...]
    info: dict[str, Any]
    states: np.ndarray
    controls: np.ndarray

    @property
    def fine(self) -> IpoptRun | None:
        """The fine run from the coarse solution, if there was one."""
        return self.runs[-1] if len(self.runs) > 1 else None

    @property
    def infeasible(self) -> bool:
        """Whether IPOPT called the coarse problem infeasible."""
        return self.info.get("status") == "Infeasible_Problem_Detected"


def coarse_to_fine(
    problem: OptimiseProblem, split: Split, rows: Rows, deadline: Deadline
) -> CoarseStart | None:
    """The coarse run (at most half of the time to ``deadline``), then, if it converged, the
    fine run from its refined solution; None when the coarse rows clash (no run at all)."""
    first = coarse_run(problem, COARSE_STRIDE, rows, wall_time(deadline.share(0.5)))
    if first is None:
        return None
    crun, grid = first
    info = {"steps": len(grid) - 1, "status": crun.status, "iterations": crun.iterations}
    Xc, Uc = refine(grid, crun.states, crun.controls, problem.K)
    if not crun.converged:
        return CoarseStart((crun,), info, Xc, Uc)
    fine = wall_time(deadline)
    if not sets_option(problem, "mu_init"):
        fine["ipopt.mu_init"] = FINE_MU_INIT
    frun = ipopt.run_ipopt(problem, split, Xc, Uc, overrides=fine, start="coarse")
    return CoarseStart((crun, frun), info, frun.states, frun.controls)


__all__ = [
    "COARSE_MIN_K",
    "COARSE_STRIDE",
    "FINE_MU_INIT",
    "CoarseStart",
    "coarse_run",
    "coarse_to_fine",
    "refine",
    "use_coarse",
]
