""":func:`optimise`: problem (22) from Γ to a trajectory that follows eq. (23) exactly.

The order of work: the warm start from Γ; the rows of (22c)-(22d), of which a clash is
infeasible at once; the time budget (:func:`solver_deadline`); from the solver's
``coarse_min_k`` steps on the coarse-to-fine start; the run from Γ when that start gave no
answer every check accepts (and time is left); then the result's states are re-simulated from
its controls and every constraint checked again in numpy.  The solver is the mission's
``optimizer.solver`` behind the seam of :mod:`stlctl.optimise.solver`; nothing here knows a
solver's words.  Every outcome is an :class:`OptimiseResult` with the fine problem's shapes;
only Ctrl-C (``KeyboardInterrupt``) and solver options it rejects (:class:`MissionError`)
raise.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any

import numpy as np

from stlctl.deadline import Deadline
from stlctl.deferred import deferred
from stlctl.optimise import coarse, held, ipopt
from stlctl.optimise.problem import (
    BUILD_SECONDS_PER_STEP,
    FEAS_TOL,
    RESIM_TOL,
    OptimiseProblem,
    OptimiseResult,
    cost_22a,
)
from stlctl.optimise.rows import Rows, linear_rows, split_rows
from stlctl.optimise.solver import (
    MIN_RUN_SECONDS,
    SOLVERS,
    NLPSolver,
    Program,
    SolverRun,
    SolveStatus,
    Start,
)
from stlctl.optimise.warm import warm_start

fatrop = deferred("stlctl.optimise.fatrop")  # imported for `optimizer.solver: fatrop` only


def solver_for(name: str) -> NLPSolver:
    """The adapter of ``optimizer.solver`` ``name`` (one of :data:`SOLVERS`)."""
    if name == "ipopt":
        return ipopt.IPOPT
    if name == "fatrop":
        return fatrop.FATROP  # type: ignore[no-any-return]
    raise ValueError(f"unknown NLP solver {name!r} (expected one of: {', '.join(SOLVERS)})")


def solver_deadline(problem: OptimiseProblem, deadline: Deadline | None) -> Deadline:
    """When the solver's runs must end: ``deadline`` less the build cost of problem (22)
    (:data:`BUILD_SECONDS_PER_STEP` per step), or the mission's own time limit of its solver
    (IPOPT's ``max_wall_time``) from now, whichever comes first; never without either."""
    wall = solver_for(problem.solver).wall_limit(problem)
    clock = deadline.clock if deadline is not None else time.monotonic
    own = Deadline.after(wall, clock)
    if deadline is None:
        return own
    left = deadline.share(reserve=BUILD_SECONDS_PER_STEP * problem.K)
    return left if left.at <= own.at else own


ipopt_deadline = solver_deadline  # the old name


def optimise(problem: OptimiseProblem, deadline: Deadline | None = None) -> OptimiseResult:
    """Solve problem (22) with the mission's solver, warm-started from Γ; never raises for a
    solver failure.

    When Γ rests for :data:`~stlctl.optimise.held.HOLD_MIN_TAIL` steps or more at its end
    (and the model holds still under zero inputs), the problem up to the rest is solved
    first, the robot held after it (:mod:`stlctl.optimise.held`); its answer counts only
    when the whole horizon, re-simulated, keeps every row of the full problem.  Otherwise,
    time left, the full problem is solved as below.

    From the solver's ``coarse_min_k`` steps on, the warm start is first improved
    coarse-to-fine (:mod:`stlctl.optimise.coarse`).  Should that give no answer every check
    accepts, the fine problem is solved from Γ after all, unless the time is spent.
    ``deadline`` bounds the whole call (the coarse run at most half); a time limit in the
    solver's own options (IPOPT's ``max_wall_time``) does the same from the call on.
    Raises :class:`MissionError` only for options the solver or CasADi do not accept, and
    ``KeyboardInterrupt`` on Ctrl-C.
    """
    short = held.held_problem(problem) if problem.end is None else None
    if short is None:
        return _optimise(problem, deadline)
    t0 = time.perf_counter()
    first = _optimise(short, deadline)
    res = _held_result(problem, short, first, t0)
    if res.success:
        return res
    no_time = deadline is not None and (
        deadline.expired() or solver_deadline(problem, deadline).remaining() < MIN_RUN_SECONDS
    )
    if first.status == SolveStatus.TIME_LIMIT or no_time:
        return res
    full = _optimise(problem, deadline)
    return replace(full, seconds=time.perf_counter() - t0, runs=first.runs + full.runs,
                   history=first.history + full.history)  # fmt: skip


def _held_result(
    problem: OptimiseProblem, short: OptimiseProblem, res: OptimiseResult, t0: float
) -> OptimiseResult:
    """The short problem's result on the whole horizon: its inputs, zero after its end,
    re-simulated and checked against the full problem's rows (and the model's state
    bounds); a failed one keeps its message."""
    U = held.held_controls(problem, res.controls)
    X = problem.robot.simulate(problem.start, U, problem.tau)
    viol = max(problem.corridor.violation(X[:, :2]), problem.pairs.violation(X[:, :2]))
    viol = max(viol, problem.robot.bound_violation(np.empty((0, U.shape[1])), X))
    ok, message = res.success, res.message
    if ok and viol > RESIM_TOL:
        ok = False
        message = f"held after step {short.K}, the trajectory breaks a constraint by {viol:.3g}"
        message += _worst(problem, X, U, ": ")
    return replace(
        res,
        success=ok,
        states=X,
        controls=U,
        cost=cost_22a(X, U, problem.Q, problem.R),
        seconds=time.perf_counter() - t0,
        violation=viol,
        message=message,
        held_from=short.K,
    )


def _optimise(problem: OptimiseProblem, deadline: Deadline | None) -> OptimiseResult:
    """:func:`optimise` on the problem as given (no held tail)."""
    t0 = time.perf_counter()
    K = problem.K
    solver = solver_for(problem.solver)
    # reverse-aware headings: over 7 missions x 15 seeds this never lost a solve against the
    # forward-only guess, rescued U-turn plans IPOPT otherwise called infeasible, and often
    # found a cheaper local optimum
    X0, U0 = warm_start(problem, reverse=True)
    rows = linear_rows(problem)
    if K == 0:
        return _finish(
            problem, np.empty((0, problem.robot.n_control)), SolveStatus.CONVERGED, [], t0
        )
    split = split_rows(rows, K)
    clash = np.flatnonzero(np.any(split.lo > split.hi + 1e-12, axis=1))
    if len(clash):
        msg = f"the corridor and pair constraints at step {int(clash[0])} leave no room"
        return _failed(problem, X0, U0, SolveStatus.INFEASIBLE, msg, [], t0)
    if problem.end is not None and problem.solver != "ipopt":
        msg = f"a fixed end state needs IPOPT, not {problem.solver}"
        return _failed(problem, X0, U0, SolveStatus.FAILED, msg, [], t0)
    budget = solver_deadline(problem, deadline)
    if budget.remaining() <= 0.0:
        msg = f"the time limit left no time to build and solve problem (22) with K = {K}"
        return _failed(problem, X0, U0, SolveStatus.TIME_LIMIT, msg, [], t0)
    runs: list[SolverRun] = []
    info: dict[str, Any] = {}
    c2f = (
        coarse.coarse_to_fine(problem, split, rows, budget, solver)
        if coarse.use_coarse(problem, solver) and problem.end is None
        else None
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
        no_time = budget.remaining() < MIN_RUN_SECONDS
        if last.status == SolveStatus.TIME_LIMIT or no_time:  # no time for Γ
            if fine is not None:
                return _judge(problem, rows, fine, runs, t0, info)
            msg = f"{last.message} on the coarse grid; no time left for a run"
            return _failed(problem, c2f.states, c2f.controls, last.status, msg, runs, t0, info)
    doubtful = c2f is not None and c2f.infeasible
    start = Start(X0, U0, "plan", doubtful=doubtful)
    runs.append(solver.solve(Program(problem, split), start, budget))
    return _judge(problem, rows, runs[-1], runs, t0, info)


def _judge(
    problem: OptimiseProblem,
    rows: Rows,
    run: SolverRun,
    runs: list[SolverRun],
    t0: float,
    info: dict[str, Any],
) -> OptimiseResult:
    """The result of the fine ``run``: failed unless the solver converged and its iterate
    holds every constraint; then re-simulated and checked again (:func:`_finish`)."""
    X, U, status = run.states, run.controls, run.status
    if not run.converged:
        msg = run.message or f"the solver ended with {status}"
        if status != SolveStatus.TIME_LIMIT:
            msg += _worst(problem, X, U, "; at its last iterate ")
        return _failed(problem, X, U, status, msg, runs, t0, info)
    own = _own_violation(problem, rows, run)
    if own > FEAS_TOL:
        said = f" ({run.solver_status})" if run.solver_status else ""
        msg = f"the solver said it converged{said} but a constraint is off by {own:.3g}"
        msg += _worst(problem, X, U, ": ")
        return _failed(problem, X, U, status, msg, runs, t0, info)
    return _finish(problem, U, status, runs, t0, info)


def _worst(problem: OptimiseProblem, X: np.ndarray, U: np.ndarray, lead: str) -> str:
    """``lead`` and the worst-violated constraint at ``(X, U)`` in words (issue 15), or ""."""
    from stlctl.optimise.diagnose import worst_violation

    v = worst_violation(problem, X, U)
    return "" if v is None else lead + str(v)


def _own_violation(problem: OptimiseProblem, rows: Rows, run: SolverRun) -> float:
    """The largest breach of the model's step, its bounds and (22c)-(22d) by the solver's
    iterate."""
    X, U = run.states, run.controls
    j, A, b = rows
    dyn = np.abs(problem.robot.residual(X, U, problem.tau))
    return max(
        float(dyn.max()) if dyn.size else 0.0,
        problem.robot.bound_violation(U, X[1:]),
        float(np.max(np.r_[np.einsum("ij,ij->i", A, X[j, :2]) - b, 0.0])),
    )


def _result(
    problem: OptimiseProblem,
    X: np.ndarray,
    U: np.ndarray,
    status: SolveStatus,
    runs: list[SolverRun],
    t0: float,
    info: dict[str, Any] | None,
    *,
    ok: bool | None,
    message: str = "",
) -> OptimiseResult:
    """An OptimiseResult for states ``X`` ``(K+1, NS)`` and controls ``U`` ``(K, NC)``;
    ``ok=None`` means: success when (22c)-(22d) hold on ``X`` to RESIM_TOL."""
    viol = max(problem.corridor.violation(X[:, :2]), problem.pairs.violation(X[:, :2]))
    if len(X) == len(U) + 1:  # the model's state bounds (a double integrator's velocities)
        viol = max(
            viol, problem.robot.bound_violation(np.empty((0, len(U[0]) if len(U) else 0)), X)
        )
    t2 = time.perf_counter()
    if ok is None:
        ok = viol <= RESIM_TOL
        message = "" if ok else f"re-simulated trajectory breaks a constraint by {viol:.3g}"
        if not ok:
            message += _worst(problem, X, U, ": ")
    build = sum(r.build_seconds for r in runs)
    return OptimiseResult(
        success=ok,
        return_status=runs[-1].solver_status if runs else "",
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
        status=status,
        solver=problem.solver,
    )


def _finish(
    problem: OptimiseProblem,
    controls: np.ndarray,
    status: SolveStatus,
    runs: list[SolverRun],
    t0: float,
    info: dict[str, Any] | None = None,
) -> OptimiseResult:
    """Re-simulate the model under the clipped controls and check (22c)-(22d) once more (and
    the model's state bounds, which the re-simulation may break by rounding)."""
    U = problem.robot.clip(controls)
    X = problem.robot.simulate(problem.start, U, problem.tau)
    return _result(problem, X, U, status, runs, t0, info, ok=None)


def _failed(
    problem: OptimiseProblem,
    states: np.ndarray,
    controls: np.ndarray,
    status: SolveStatus,
    message: str,
    runs: list[SolverRun],
    t0: float,
    info: dict[str, Any] | None = None,
) -> OptimiseResult:
    """A failed solve: the last iterate (on the fine grid) as is, with the reason."""
    X, U = np.asarray(states, dtype=float), np.asarray(controls, dtype=float)
    return _result(problem, X, U, status, runs, t0, info, ok=False, message=message)


__all__ = ["ipopt_deadline", "optimise", "solver_deadline", "solver_for"]
