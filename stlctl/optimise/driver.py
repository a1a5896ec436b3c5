""":func:`optimise`: problem (22) from Γ to a trajectory that follows eq. (23) exactly.

The order of work: the warm start from Γ; the rows of (22c)-(22d), of which a clash is
infeasible at once; the time budget (:func:`ipopt_deadline`); from
:data:`~stlctl.optimise.coarse.COARSE_MIN_K` steps on the coarse-to-fine start; the run from
Γ when that start gave no answer every check accepts (and time is left); then the result's
states are re-simulated from its controls and every constraint checked again in numpy.
Every outcome is an :class:`OptimiseResult` with the fine problem's shapes; only Ctrl-C
(``KeyboardInterrupt``) and IPOPT options it rejects (:class:`MissionError`) raise.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from stlctl.deadline import Deadline
from stlctl.optimise import coarse, ipopt
from stlctl.optimise.ipopt import (
    MIN_WALL_TIME,
    IpoptRun,
    ipopt_options,
    sets_option,
    wall_time,
)
from stlctl.optimise.problem import (
    BUILD_SECONDS_PER_STEP,
    FEAS_TOL,
    RESIM_TOL,
    TIME_UP,
    OptimiseProblem,
    OptimiseResult,
    cost_22a,
    warm_start,
)
from stlctl.optimise.rows import Rows, linear_rows, split_rows
from stlctl.robots import unicycle

EXPECT_INFEASIBLE_FROM_K = 800
"""From this many steps the run from Γ uses IPOPT's ``expect_infeasible_problem``: measured on
random missions of K = 1016 and 1180 whose plans IPOPT cannot follow, the verdict came after
55 and 38 iterations instead of 146 and 214 (the re-plan then has the time); on 10 feasible
random missions the iterations were the same with it as without.  Below it (the paper's
K = 500-600) a run costs little either way and Scenario 1 took 51 iterations with it, 42
without."""


def ipopt_deadline(problem: OptimiseProblem, deadline: Deadline | None) -> Deadline:
    """When IPOPT's runs must end: ``deadline`` less the build cost of problem (22)
    (:data:`BUILD_SECONDS_PER_STEP` per step), or ``max_wall_time`` of ``ipopt_options``
    from now, whichever comes first; never without either."""
    wall = ipopt_options(problem).get("ipopt.max_wall_time")
    clock = deadline.clock if deadline is not None else time.monotonic
    own = Deadline.after(None if wall is None else float(wall), clock)
    if deadline is None:
        return own
    left = deadline.share(reserve=BUILD_SECONDS_PER_STEP * problem.K)
    return left if left.at <= own.at else own


def optimise(problem: OptimiseProblem, deadline: Deadline | None = None) -> OptimiseResult:
    """Solve problem (22) with IPOPT, warm-started from Γ; never raises for a solver failure.

    From ``COARSE_MIN_K`` steps on, the warm start is first improved coarse-to-fine
    (:mod:`stlctl.optimise.coarse`).  Should that give no answer every check accepts, the
    fine problem is solved from Γ after all, unless the time is spent.  ``deadline`` bounds
    the whole call (IPOPT's ``max_wall_time`` per run, the coarse run at most half); a
    ``max_wall_time`` in ``problem.ipopt_options`` does the same from the call on.
    Raises :class:`MissionError` only for IPOPT options CasADi or IPOPT do not accept, and
    ``KeyboardInterrupt`` on Ctrl-C.
    """
    t0 = time.perf_counter()
    K = problem.K
    # reverse-aware headings: over 7 missions x 15 seeds this never lost a solve against the
    # forward-only guess, rescued U-turn plans IPOPT otherwise called infeasible, and often
    # found a cheaper local optimum
    X0, U0 = warm_start(problem, reverse=True)
    rows = linear_rows(problem)
    if K == 0:
        return _finish(problem, np.empty((0, 2)), "Solve_Succeeded", [], t0)
    split = split_rows(rows, K)
    clash = np.flatnonzero(np.any(split.lo > split.hi + 1e-12, axis=1))
    if len(clash):
        msg = f"the corridor and pair constraints at step {int(clash[0])} leave no room"
        return _failed(problem, X0, U0, "Infeasible_Bounds", msg, [], t0)
    budget = ipopt_deadline(problem, deadline)
    if budget.remaining() <= 0.0:
        msg = f"the time limit left no time to build and solve problem (22) with K = {K}"
        return _failed(problem, X0, U0, TIME_UP, msg, [], t0)
    runs: list[IpoptRun] = []
    info: dict[str, Any] = {}
    c2f = (
        coarse.coarse_to_fine(problem, split, rows, budget) if coarse.use_coarse(problem) else None
    )
    if c2f is not None:
        runs += c2f.runs
        info = c2f.info
        fine = c2f.fine
        if fine is not None and fine.converged and _own_violation(problem, rows, fine) <= FEAS_TOL:
            res = _finish(problem, fine.controls, fine.status, runs, t0, info)
            if res.success:  # else the plan's turn: re-simulation broke a constraint
                return res
        last = runs[-1]
        if last.status == TIME_UP or budget.remaining() < MIN_WALL_TIME:  # no time for Γ
            if fine is not None:
                return _judge(problem, rows, fine, runs, t0, info)
            msg = f"IPOPT ended with {last.status} on the coarse grid; no time left for a run"
            return _failed(problem, c2f.states, c2f.controls, last.status, msg, runs, t0, info)
    left = wall_time(budget)
    expect = (c2f is not None and c2f.infeasible) or K >= EXPECT_INFEASIBLE_FROM_K
    if expect and not sets_option(problem, "expect_"):
        # measured: IPOPT's infeasibility heuristics then give up on an infeasible plan in
        # ~40 % fewer iterations, and cost a feasible one (the coarse grid misled) nothing
        left["ipopt.expect_infeasible_problem"] = "yes"
    runs.append(ipopt.run_ipopt(problem, split, X0, U0, overrides=left))
    return _judge(problem, rows, runs[-1], runs, t0, info)


def _judge(
    problem: OptimiseProblem,
    rows: Rows,
    run: IpoptRun,
    runs: list[IpoptRun],
    t0: float,
    info: dict[str, Any],
) -> OptimiseResult:
    """The result of the fine ``run``: failed unless IPOPT converged and its iterate holds
    every constraint; then re-simulated and checked again (:func:`_finish`)."""
    X, U, status = run.states, run.controls, run.status
    if run.message or not run.converged:
        msg = run.message or f"IPOPT ended with {status}"
        if status != TIME_UP and not run.message:
            msg += _worst(problem, X, U, "; at its last iterate ")
        return _failed(problem, X, U, status, msg, runs, t0, info)
    own = _own_violation(problem, rows, run)
    if own > FEAS_TOL:
        msg = f"IPOPT said {status} but a constraint is off by {own:.3g}"
        msg += _worst(problem, X, U, ": ")
        return _failed(problem, X, U, status, msg, runs, t0, info)
    return _finish(problem, U, status, runs, t0, info)


def _worst(problem: OptimiseProblem, X: np.ndarray, U: np.ndarray, lead: str) -> str:
    """``lead`` and the worst-violated constraint at ``(X, U)`` in words (issue 15), or ""."""
    from stlctl.optimise.diagnose import worst_violation

    v = worst_violation(problem, X, U)
    return "" if v is None else lead + str(v)


def _own_violation(problem: OptimiseProblem, rows: Rows, run: IpoptRun) -> float:
    """The largest breach of eq. (23), the input bounds and (22c)-(22d) by IPOPT's iterate."""
    X, U = run.states, run.controls
    j, A, b = rows
    dyn = np.abs(unicycle.residual(X, U, problem.tau))
    return max(
        float(dyn.max()) if dyn.size else 0.0,
        problem.robot.bound_violation(U),
        float(np.max(np.r_[np.einsum("ij,ij->i", A, X[j, :2]) - b, 0.0])),
    )


def _result(
    problem: OptimiseProblem,
    X: np.ndarray,
    U: np.ndarray,
    status: str,
    runs: list[IpoptRun],
    t0: float,
    info: dict[str, Any] | None,
    *,
    ok: bool | None,
    message: str = "",
) -> OptimiseResult:
    """An OptimiseResult for states ``X`` ``(K+1, 3)`` and controls ``U`` ``(K, 2)``;
    ``ok=None`` means: success when (22c)-(22d) hold on ``X`` to RESIM_TOL."""
    viol = max(problem.corridor.violation(X[:, :2]), problem.pairs.violation(X[:, :2]))
    t2 = time.perf_counter()
    if ok is None:
        ok = viol <= RESIM_TOL
        message = "" if ok else f"re-simulated trajectory breaks a constraint by {viol:.3g}"
        if not ok:
            message += _worst(problem, X, U, ": ")
    build = sum(r.build_seconds for r in runs)
    return OptimiseResult(
        success=ok,
        return_status=status,
        states=X,
        controls=U,
        cost=cost_22a(X, U, problem.Q, problem.R),
        iterations=runs[-1].iterations if runs else 0,
        seconds=t2 - t0,
        build_seconds=build,
        solve_seconds=t2 - t0 - build,
        violation=viol,
        message=message,
        runs=len(runs),
        coarse=dict(info or {}),
        history=tuple(r.summary() for r in runs),
    )


def _finish(
    problem: OptimiseProblem,
    controls: np.ndarray,
    status: str,
    runs: list[IpoptRun],
    t0: float,
    info: dict[str, Any] | None = None,
) -> OptimiseResult:
    """Re-simulate eq. (23) under the clipped controls and check (22c)-(22d) once more."""
    U = problem.robot.clip(controls)
    X = unicycle.simulate(problem.start, U, problem.tau)
    return _result(problem, X, U, status, runs, t0, info, ok=None)


def _failed(
    problem: OptimiseProblem,
    states: np.ndarray,
    controls: np.ndarray,
    status: str,
    message: str,
    runs: list[IpoptRun],
    t0: float,
    info: dict[str, Any] | None = None,
) -> OptimiseResult:
    """A failed solve: the last iterate (on the fine grid) as is, with the reason."""
    X, U = np.asarray(states, dtype=float), np.asarray(controls, dtype=float)
    return _result(problem, X, U, status, runs, t0, info, ok=False, message=message)


__all__ = ["ipopt_deadline", "optimise"]
