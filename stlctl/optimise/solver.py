"""The NLP solver seam of problem (22): one :class:`NLPSolver` per solver, neutral results.

:func:`~stlctl.optimise.driver.optimise` and the coarse-to-fine start
(:mod:`~stlctl.optimise.coarse`) talk to a solver only through
``solve(program, start, deadline) -> SolverRun``.  A run's :class:`SolveStatus` is neutral
(converged, infeasible, time limit, failed); the solver's own status text travels beside it
for the report only (``report.json``'s ``optimiser.return_status`` and ``history``), and no
code outside an adapter branches on it.  The adapters are :mod:`~stlctl.optimise.ipopt` and
:mod:`~stlctl.optimise.fatrop`; ``optimizer.solver`` picks one
(:func:`~stlctl.optimise.driver.solver_for`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from stlctl.optimise.status import SolveStatus

if TYPE_CHECKING:
    from stlctl.deadline import Deadline
    from stlctl.optimise.problem import OptimiseProblem
    from stlctl.optimise.rows import Split

MIN_RUN_SECONDS = 0.05  # a run is never started with less time than this
SOLVERS = ("ipopt", "fatrop")  # the values of optimizer.solver


@dataclass(frozen=True, eq=False)
class Program:
    """Problem (22) as a solver receives it: ``problem`` (robot, weights, options, K),
    its rows of (22c)-(22d) ``split`` into position bounds and general rows, and ``steps``
    ``(K,)``, the steps' durations (all tau but on a coarse grid; None for all tau)."""

    problem: OptimiseProblem
    split: Split
    steps: np.ndarray | None = None

    @property
    def K(self) -> int:
        return self.problem.K

    def durations(self) -> np.ndarray:
        """``(K,)`` step durations."""
        if self.steps is None:
            return np.full(self.K, self.problem.tau)
        return np.asarray(self.steps, dtype=float).reshape(self.K)


@dataclass(frozen=True, eq=False)
class Start:
    """A warm start: states ``(K+1, 3)``, controls ``(K, 2)``; ``origin`` says what they
    are (``"plan"``: guessed from Γ, ``"coarse"``: a refined coarse-grid solution) and
    ``doubtful`` that an earlier run on the same plan found it infeasible.  Adapters may tune
    themselves to either (IPOPT: a small first barrier parameter from a coarse solution)."""

    states: np.ndarray
    controls: np.ndarray
    origin: str = "plan"
    doubtful: bool = False


@dataclass(frozen=True, eq=False)
class SolverRun:
    """One solver run: the neutral ``status``, ``iterations``, the last iterate (states
    ``(K+1, 3)``, controls ``(K, 2)`` on the run's own grid), seconds spent building the
    solver and in it; ``solver_status`` is the solver's own word for the report, ``message``
    says in words why a run did not converge (empty when it did), ``start`` is the
    :attr:`Start.origin` it started from."""

    status: SolveStatus
    iterations: int
    states: np.ndarray
    controls: np.ndarray
    solver_status: str = ""
    build_seconds: float = 0.0
    solve_seconds: float = 0.0
    message: str = ""
    start: str = "plan"

    @property
    def steps(self) -> int:
        return len(self.controls)

    @property
    def converged(self) -> bool:
        return self.status == SolveStatus.CONVERGED and not self.message

    def summary(self) -> dict[str, Any]:
        """The run for ``report.json``'s ``optimiser.history``."""
        return {
            "steps": self.steps,
            "start": self.start,
            "status": self.solver_status,
            "iterations": self.iterations,
        }


class NLPSolver(Protocol):
    """A solver of problem (22).

    ``name`` is its ``optimizer.solver`` value, ``label`` its name in messages,
    ``coarse_min_k`` the K from which :func:`~stlctl.optimise.driver.optimise` starts
    coarse-to-fine with it (None: never).  :meth:`solve` never raises for a solver failure;
    only Ctrl-C (``KeyboardInterrupt``) and options the solver rejects
    (:class:`~stlctl.errors.MissionError`) raise.
    """

    name: str
    label: str

    @property
    def coarse_min_k(self) -> int | None: ...

    def solve(self, program: Program, start: Start, deadline: Deadline) -> SolverRun: ...

    def wall_limit(self, problem: OptimiseProblem) -> float | None:
        """The mission's own time limit for one run of this solver (s), if it sets one."""
        ...


__all__ = [
    "MIN_RUN_SECONDS",
    "SOLVERS",
    "NLPSolver",
    "Program",
    "SolveStatus",
    "SolverRun",
    "Start",
]
