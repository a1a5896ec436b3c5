"""The IPOPT adapter of the solver seam (:mod:`stlctl.optimise.solver`): options, one run.

:data:`IPOPT` is the :class:`~stlctl.optimise.solver.NLPSolver` of ``optimizer.solver:
ipopt``; it maps IPOPT's return statuses to :class:`~stlctl.optimise.solver.SolveStatus`
(:data:`STATUS`), and every IPOPT word stays in this module.  :func:`run_ipopt` builds one
IPOPT solver on :func:`~stlctl.optimise.casadi_bridge.nlp_functions`
and runs it once from a warm start.  A Ctrl-C during the run is recorded
(:func:`stlctl.interrupt.catch_sigint`); the next callback then fails, which ends IPOPT
(``eval_errors_fatal``), and the run raises ``KeyboardInterrupt``.  The time budget reaches
IPOPT as its ``max_wall_time`` (:func:`wall_time`).
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from stlctl.errors import MissionError
from stlctl.interrupt import catch_sigint
from stlctl.optimise import casadi_bridge
from stlctl.optimise.rows import Split
from stlctl.optimise.solver import MIN_RUN_SECONDS, Program, SolverRun, SolveStatus, Start

if TYPE_CHECKING:
    from stlctl.deadline import Deadline
    from stlctl.optimise.problem import OptimiseProblem

MIN_WALL_TIME = MIN_RUN_SECONDS  # s: IPOPT's max_wall_time is never set below this
COARSE_MIN_K = 2000  # from here on the coarse-to-fine start pays with IPOPT (benchmarks/README)
FINE_MU_INIT = 1e-5  # IPOPT's first barrier parameter when started from a coarse solution
FINE_ACCEPTABLE: dict[str, Any] = {"acceptable_tol": 1e-2, "acceptable_iter": 5}
"""IPOPT's acceptable-level stop for a fine run from a coarse solution (defaults 1e-6 and
15; ``acceptable_constr_viol_tol`` stays 1e-7): at K >= 2000 such runs can crawl for 100+
iterations with the dual infeasibility at 1e-3-1e-2 while the cost (22a) drops < 1 % (wide
random seed 331, K = 3011: 217 fine iterations, the cost 3.415 -> 3.393 after iteration 35).
The smooth cost is no requirement and every answer is verified by the monitor; measured in
benchmarks/README.md ("Long horizons")."""
SETTLE_ACCEPTABLE: dict[str, Any] = {
    "acceptable_tol": 1e6,
    "acceptable_dual_inf_tol": 1e6,
    "acceptable_obj_change_tol": 1e-4,
    "acceptable_constr_viol_tol": 1e-6,
    "acceptable_iter": 5,
}
"""IPOPT's acceptable-level stop for a piece of a longer problem (``OptimiseProblem.settle``,
:mod:`stlctl.optimise.pieces` for one robot from ``pipeline.PIECES_MIN_K`` steps): five
iterations in a row feasible to 1e-6 (the driver's own ``FEAS_TOL``) with the cost (22a)
changing by less than 1e-4 relative, whatever the dual infeasibility.  The joined pieces are
re-simulated and checked against every row of the whole problem, then by the monitor.  Wide
random seed 106 (K = 2801, 0.2 m/s, 0.47 rad/s): a piece of 609 steps crawled to the 500-
iteration limit (cost 0.3602 at iteration 75, 0.3595 at 500, dual infeasibility 1e-2),
17 s CPU before the whole problem solved in 23 iterations; with the stop 105 iterations,
3.8 s, the pieces' answer kept.  Seed 919: a piece of 221 iterations took 45.  Seed 113
(K = 3675): a piece of 378 steps took 453 iterations with the primal infeasibility between
1e-7 and 2e-6 from iteration 30 on (cost 5.0262 -> 5.0251); 38 with the feasibility of
1e-6 (which the re-simulation then checks to 1e-5)."""
COARSE_MAX_ITER = 150
"""IPOPT's ``max_iter`` on the coarse grid (at most the mission's): the coarse run is only a
warm start, and one that needs more costs more than the fine run from Γ it replaces (wide
seeds 342 and 398, K = 4565 and 3493: the coarse run hit 500 iterations after 9-10 s CPU,
then the run from Γ solved in 26 and 44 iterations, 2-4 s; benchmarks/README.md)."""
EXPECT_INFEASIBLE_FROM_K = 800
"""From this many steps a run from Γ uses IPOPT's ``expect_infeasible_problem``: measured on
random missions of K = 1016 and 1180 whose plans IPOPT cannot follow, the verdict came after
55 and 38 iterations instead of 146 and 214 (the re-plan then has the time); on 10 feasible
random missions the iterations were the same with it as without.  Below it (the paper's
K = 500-600) a run costs little either way and Scenario 1 took 51 iterations with it, 42
without."""

STATUS: dict[str, SolveStatus] = {
    "Solve_Succeeded": SolveStatus.CONVERGED,
    "Solved_To_Acceptable_Level": SolveStatus.CONVERGED,
    "Infeasible_Problem_Detected": SolveStatus.INFEASIBLE,
    "Maximum_WallTime_Exceeded": SolveStatus.TIME_LIMIT,
    "Maximum_CpuTime_Exceeded": SolveStatus.TIME_LIMIT,
}
"""IPOPT's return statuses that are not a plain failure; every other one (the iteration
limit, a failed restoration, an evaluation error, an exception) is ``failed``."""


def neutral_status(status: str) -> SolveStatus:
    """The :class:`SolveStatus` of IPOPT's ``return_status``."""
    return STATUS.get(status, SolveStatus.FAILED)


_CASADI_KEYS = {"expand", "print_time", "error_on_fail", "record_time", "verbose", "jit"}


def ipopt_options(problem: OptimiseProblem) -> dict[str, Any]:
    """IPOPT and nlpsol options: the defaults, then the mission's ``optimizer.ipopt``."""
    opts: dict[str, Any] = {
        "print_time": False,
        "error_on_fail": False,
        "ipopt.print_level": 0,
        "ipopt.sb": "yes",
        "ipopt.max_iter": int(problem.max_iter),
        "ipopt.tol": float(problem.tol),
        "ipopt.constr_viol_tol": 1e-9,
        "ipopt.acceptable_constr_viol_tol": 1e-7,
        "ipopt.linear_solver": "mumps",
        "ipopt.hessian_approximation": "exact",
        "ipopt.mu_strategy": "monotone",  # measured: fewer linear solves than adaptive
        "ipopt.jac_d_constant": "yes",
    }
    for key, value in problem.ipopt_options.items():
        if key.startswith("casadi."):
            opts[key[len("casadi.") :]] = value
        elif key.startswith("ipopt.") or key in _CASADI_KEYS:
            opts[key] = value
        else:
            opts[f"ipopt.{key}"] = value
    return opts


@dataclass(frozen=True, eq=False)
class Solver:
    """An nlpsol instance and the Python callbacks it calls (they must outlive it)."""

    nlpsol: Any
    functions: dict[str, Any]


def build_solver(
    problem: OptimiseProblem,
    split: Split,
    steps: np.ndarray | None = None,
    overrides: dict[str, Any] | None = None,
) -> Solver:
    """The IPOPT solver of problem (22) on the oracle's callbacks."""
    import casadi as ca

    fn = casadi_bridge.nlp_functions(problem, split, steps)
    opts = {"eval_errors_fatal": True, **ipopt_options(problem), **(overrides or {})}
    for name in ("grad_f", "jac_g", "hess_lag"):
        opts.setdefault(name, fn[name])
    x = ca.MX.sym("w", fn["oracle"].n_w)
    f, g = fn["fg"](x)
    try:
        return Solver(ca.nlpsol("stlctl_22", "ipopt", {"x": x, "f": f, "g": g}, opts), fn)
    except RuntimeError as exc:
        msg = f"IPOPT/CasADi refused the options: {_casadi_reason(exc)}"
        raise MissionError(msg, path="optimizer.ipopt") from exc


def _casadi_reason(exc: Exception) -> str:
    """The line of a CasADi error that says what is wrong (without source locations)."""
    found = re.search(r"(No such IPOPT option: \S+|Unknown option: \S+)", str(exc))
    if found:
        return found.group(1)
    lines = [ln.split(": ", 1)[-1].strip() for ln in str(exc).splitlines() if ln.strip()]
    return lines[-1] if lines else type(exc).__name__


@dataclass(frozen=True, eq=False)
class IpoptRun:
    """One IPOPT run: status, iterations, final states ``(K+1, NS)`` and controls ``(K, NC)``
    (on the run's own grid), seconds spent building the solver and in IPOPT."""

    status: str
    iterations: int
    states: np.ndarray
    controls: np.ndarray
    build_seconds: float = 0.0
    solve_seconds: float = 0.0
    message: str = ""
    start: str = "plan"  # what the run started from: "plan" (Γ) or "coarse" (a coarse solution)

    @property
    def steps(self) -> int:
        return len(self.controls)

    def summary(self) -> dict[str, Any]:
        return {
            "steps": self.steps,
            "start": self.start,
            "status": self.status,
            "iterations": self.iterations,
        }

    @property
    def converged(self) -> bool:
        return neutral_status(self.status) == SolveStatus.CONVERGED and not self.message

    def neutral(self) -> SolverRun:
        """This run on the seam: the neutral status, IPOPT's own word beside it."""
        status = SolveStatus.FAILED if self.message else neutral_status(self.status)
        message = self.message
        if not message and status != SolveStatus.CONVERGED:
            message = f"IPOPT ended with {self.status}"
        return SolverRun(
            status=status,
            iterations=self.iterations,
            states=self.states,
            controls=self.controls,
            solver_status=self.status,
            build_seconds=self.build_seconds,
            solve_seconds=self.solve_seconds,
            message=message,
            start=self.start,
        )


def _bounds(problem: OptimiseProblem, split: Split) -> dict[str, np.ndarray]:
    """``lbx``/``ubx`` (positions from the split rows, the model's other state bounds (free
    headings, a double integrator's velocities), its input bounds, ``x_0`` fixed, and
    ``x_K`` when the problem has an ``end``) and
    ``lbg``/``ubg`` (the step defects as equalities, general rows ``<= b``)."""
    K, model = problem.K, problem.robot
    NS = model.n_state
    ulo, uhi = model.control_bounds()
    slo, shi = model.state_bounds()
    lo, hi = split.lo, np.maximum(split.hi, split.lo)
    lbx = np.r_[np.c_[lo, np.tile(slo[2:], (K + 1, 1))].reshape(-1), np.tile(ulo, K)]
    ubx = np.r_[np.c_[hi, np.tile(shi[2:], (K + 1, 1))].reshape(-1), np.tile(uhi, K)]
    lbx[:NS] = ubx[:NS] = problem.start  # x_0 = start
    if problem.end is not None:  # x_K = end
        lbx[NS * K : NS * (K + 1)] = ubx[NS * K : NS * (K + 1)] = problem.end
    lbg = np.r_[np.zeros(NS * K), np.full(len(split.j), -np.inf)]
    ubg = np.r_[np.zeros(NS * K), split.b]
    return {"lbx": lbx, "ubx": ubx, "lbg": lbg, "ubg": ubg}


def run_ipopt(
    problem: OptimiseProblem,
    split: Split,
    X0: np.ndarray,
    U0: np.ndarray,
    *,
    steps: np.ndarray | None = None,
    overrides: dict[str, Any] | None = None,
    start: str = "plan",
) -> IpoptRun:
    """Solve problem (22) on ``split``'s rows once with IPOPT from ``(X0, U0)`` (``start``
    says what they are, for the report); ``overrides`` are nlpsol options on top.

    Raises ``KeyboardInterrupt`` on Ctrl-C, :class:`MissionError` for options IPOPT rejects.
    """
    t0 = time.perf_counter()
    K = problem.K
    solver = build_solver(problem, split, steps, overrides)
    bounds = _bounds(problem, split)
    w0 = np.r_[X0.reshape(-1), U0.reshape(-1)]
    t1 = time.perf_counter()
    with catch_sigint(solver.functions["interrupted"]):
        try:
            sol = solver.nlpsol(x0=w0, **bounds)
            stats = solver.nlpsol.stats()
        except RuntimeError as exc:  # an evaluation error inside IPOPT (or a Ctrl-C)
            msg = f"CasADi/IPOPT raised: {exc}"
            return IpoptRun("Exception", 0, X0, U0, t1 - t0, time.perf_counter() - t1, msg, start)
    t2 = time.perf_counter()
    w = np.asarray(sol["x"], dtype=float).reshape(-1)
    status = str(stats.get("return_status", "unknown"))
    if status == "Invalid_Option":  # e.g. a linear solver this IPOPT build does not have
        raise MissionError(
            "IPOPT rejected an option value (see optimizer.ipopt)", path="optimizer.ipopt"
        )
    iters = max(0, int(stats.get("iter_count", 0)))  # garbage when IPOPT did not start
    NS, NC = problem.robot.n_state, problem.robot.n_control
    nX = NS * (K + 1)
    X, U = w[:nX].reshape(K + 1, NS), w[nX:].reshape(K, NC)
    return IpoptRun(status, iters, X, U, t1 - t0, t2 - t1, start=start)


def sets_option(problem: OptimiseProblem, prefix: str) -> bool:
    """Whether the mission sets an IPOPT option whose name starts with ``prefix``."""
    return any(key.split(".")[-1].startswith(prefix) for key in problem.ipopt_options)


def wall_time(deadline: Deadline) -> dict[str, Any]:
    """IPOPT's ``max_wall_time`` for a run that should end by ``deadline`` (at least
    :data:`MIN_WALL_TIME`; nothing without a limit)."""
    if deadline.unlimited:
        return {}
    return {"ipopt.max_wall_time": max(MIN_WALL_TIME, deadline.remaining())}


class Ipopt:
    """IPOPT behind the seam: today's options, its time budget as ``max_wall_time``, a small
    first barrier parameter from a coarse solution, ``expect_infeasible_problem`` on long or
    doubtful plans, and coarse-to-fine from :data:`COARSE_MIN_K` steps."""

    name = "ipopt"
    label = "IPOPT"

    @property
    def coarse_min_k(self) -> int | None:
        return COARSE_MIN_K  # read at call time, so tests may lower it

    def wall_limit(self, problem: OptimiseProblem) -> float | None:
        wall = ipopt_options(problem).get("ipopt.max_wall_time")
        return None if wall is None else float(wall)

    def solve(self, program: Program, start: Start, deadline: Deadline) -> SolverRun:
        """One IPOPT run of ``program`` from ``start`` that ends by ``deadline``."""
        problem = program.problem
        over = wall_time(deadline)
        if start.origin == "coarse" and not sets_option(problem, "mu_init"):
            over["ipopt.mu_init"] = FINE_MU_INIT
        if program.steps is not None and not sets_option(problem, "max_iter"):
            over["ipopt.max_iter"] = min(int(problem.max_iter), COARSE_MAX_ITER)
        if problem.settle and start.origin == "plan" and program.steps is None:
            for key, value in SETTLE_ACCEPTABLE.items():
                if not sets_option(problem, key):
                    over[f"ipopt.{key}"] = value
        if start.origin == "coarse":
            for key, value in FINE_ACCEPTABLE.items():
                if not sets_option(problem, key):
                    over[f"ipopt.{key}"] = value
        expect = start.doubtful or problem.K >= EXPECT_INFEASIBLE_FROM_K
        plan = start.origin == "plan" and program.steps is None
        if plan and expect and not sets_option(problem, "expect_"):
            # measured: IPOPT's infeasibility heuristics then give up on an infeasible plan in
            # ~40 % fewer iterations, and cost a feasible one (the coarse grid misled) nothing
            over["ipopt.expect_infeasible_problem"] = "yes"
        run = run_ipopt(
            problem,
            program.split,
            start.states,
            start.controls,
            steps=program.steps,
            overrides=over,
            start=start.origin,
        )
        return run.neutral()


IPOPT = Ipopt()


__all__ = [
    "COARSE_MAX_ITER",
    "COARSE_MIN_K",
    "EXPECT_INFEASIBLE_FROM_K",
    "FINE_ACCEPTABLE",
    "FINE_MU_INIT",
    "IPOPT",
    "MIN_WALL_TIME",
    "SETTLE_ACCEPTABLE",
    "STATUS",
    "Ipopt",
    "IpoptRun",
    "build_solver",
    "ipopt_options",
    "neutral_status",
    "run_ipopt",
    "sets_option",
    "wall_time",
]
