"""CasADi's side of problem (22): the oracle's numpy as CasADi Functions, IPOPT options, runs.

:func:`nlp_functions` wraps an :class:`~stlctl.optimise.oracle.NLPOracle` in CasADi
``Callback`` objects with the signatures ``nlpsol`` expects; :func:`run_ipopt` builds one
IPOPT solver on them and runs it once.  A Ctrl-C during the run is recorded
(:func:`stlctl.interrupt.catch_sigint`); the next callback then fails, which ends IPOPT
(``eval_errors_fatal``), and the run raises ``KeyboardInterrupt``.  CasADi is imported
lazily, on the first build.
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from stlctl.deadline import Deadline
from stlctl.errors import MissionError
from stlctl.interrupt import Interrupt, catch_sigint
from stlctl.optimise.oracle import NLPOracle, colind
from stlctl.optimise.problem import SUCCESS_STATUSES
from stlctl.optimise.rows import Split

if TYPE_CHECKING:
    from stlctl.optimise.problem import OptimiseProblem

MIN_WALL_TIME = 0.05  # s: IPOPT's max_wall_time is never set below this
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


_CALLBACK: Any = None


def _callback_type() -> Any:
    """A CasADi ``Callback`` evaluating numpy code on CasADi's buffers (defined on first use,
    so that importing this module does not import CasADi)."""
    global _CALLBACK
    if _CALLBACK is not None:
        return _CALLBACK
    import casadi as ca

    class NumpyFunction(ca.Callback):  # type: ignore[misc]
        """``fn(inputs, outputs)`` on numpy views of the nonzeros; ``rev`` the same for the
        reverse derivative (inputs, outputs, output seeds) -> input sensitivities."""

        def __init__(
            self,
            name: str,
            sp_in: list[Any],
            sp_out: list[Any],
            fn: Any,
            rev: Any = None,
            stop: Interrupt | None = None,
        ):
            ca.Callback.__init__(self)
            self._sp_in, self._sp_out, self._fn, self._rev = sp_in, sp_out, fn, rev
            self._stop = stop if stop is not None else Interrupt()
            self._keep: list[Any] = []
            self.construct(name, {})

        def get_n_in(self) -> int:
            return len(self._sp_in)

        def get_n_out(self) -> int:
            return len(self._sp_out)

        def get_sparsity_in(self, i: int) -> Any:
            return self._sp_in[i]

        def get_sparsity_out(self, i: int) -> Any:
            return self._sp_out[i]

        def has_eval_buffer(self) -> bool:
            return True

        def eval_buffer(self, arg: list[Any], res: list[Any]) -> int:
            ins = [
                np.frombuffer(a, dtype=np.float64) if a is not None else np.zeros(sp.nnz())
                for a, sp in zip(arg, self._sp_in, strict=True)
            ]
            outs = [
                np.frombuffer(r, dtype=np.float64) if r is not None else np.empty(sp.nnz())
                for r, sp in zip(res, self._sp_out, strict=True)
            ]
            if self._stop:
                return 1
            try:
                with np.errstate(all="ignore"):  # IPOPT itself rejects non-finite values
                    self._fn(ins, outs)
            except KeyboardInterrupt:  # a Ctrl-C handler raised in here: stop IPOPT too
                self._stop.set()
                return 1
            return 0

        def has_reverse(self, nadj: int) -> bool:
            return self._rev is not None and nadj == 1

        def get_reverse(self, nadj: int, name: str, inames: Any, onames: Any, opts: Any) -> Any:
            sp = [*self._sp_in, *self._sp_out, *self._sp_out]
            fn = NumpyFunction(name, sp, list(self._sp_in), self._rev, stop=self._stop)
            self._keep.append(fn)  # CasADi holds the C++ side only
            return fn

    _CALLBACK = NumpyFunction
    return _CALLBACK


def nlp_functions(
    problem: OptimiseProblem, split: Split, steps: np.ndarray | None = None
) -> dict[str, Any]:
    """Problem (22) as CasADi Functions evaluated by an :class:`NLPOracle`.

    Returns ``fg`` (x) -> (f, g) (with a reverse derivative), and ``grad_f`` (x, p) -> (f, ∇f),
    ``jac_g`` (x, p) -> (g, ∂g/∂x) and ``hess_lag`` (x, p, lam_f, lam_g) -> triu ∇²L, the
    signatures nlpsol expects, plus the ``oracle`` and ``interrupted``, an
    :class:`~stlctl.interrupt.Interrupt` set once a Ctrl-C arrived (every later evaluation
    then fails, which stops IPOPT: ``eval_errors_fatal``).  Nothing is symbolic: building is
    a few numpy index computations, linear in K, and evaluations are vectorised numpy.
    """
    import casadi as ca

    K = problem.K
    o = NLPOracle(problem, split, np.full(K, problem.tau) if steps is None else steps)
    cb = _callback_type()
    dense = ca.Sparsity.dense
    x_sp, p_sp, s_sp, g_sp = dense(o.n_w, 1), ca.Sparsity(0, 1), dense(1, 1), dense(o.n_g, 1)
    order = o._jac_order
    jac_sp = ca.Sparsity(o.n_g, o.n_w, colind(o.jac_cols[order], o.n_w), o.jac_rows[order].tolist())
    hess_sp = ca.Sparsity(o.n_w, o.n_w, colind(o.hess_cols, o.n_w), o.hess_rows.tolist())

    def fg(i: list[np.ndarray], r: list[np.ndarray]) -> None:
        r[0][0] = o.f(i[0])
        o.g(i[0], r[1])

    def fg_rev(i: list[np.ndarray], r: list[np.ndarray]) -> None:
        o.vjp(i[0], float(i[3][0]), i[4], r[0])

    def grad_f(i: list[np.ndarray], r: list[np.ndarray]) -> None:
        r[0][0] = o.f(i[0])
        o.grad_f(i[0], r[1])

    def jac_g(i: list[np.ndarray], r: list[np.ndarray]) -> None:
        o.g(i[0], r[0])
        o.jac_g(i[0], r[1])

    def hess_lag(i: list[np.ndarray], r: list[np.ndarray]) -> None:
        o.hess_lag(i[0], float(i[2][0]), i[3], r[0])

    stop = Interrupt()  # set once a Ctrl-C arrived (the SIGINT handler or a callback)
    return {
        "oracle": o,
        "interrupted": stop,
        "fg": cb("fg_22", [x_sp], [s_sp, g_sp], fg, fg_rev, stop=stop),
        "grad_f": cb("grad_f", [x_sp, p_sp], [s_sp, x_sp], grad_f, stop=stop),
        "jac_g": cb("jac_g", [x_sp, p_sp], [g_sp, jac_sp], jac_g, stop=stop),
        "hess_lag": cb("hess_lag", [x_sp, p_sp, s_sp, g_sp], [hess_sp], hess_lag, stop=stop),
    }


@dataclass(frozen=True, eq=False)
class _Solver:
    """An nlpsol instance and the Python callbacks it calls (they must outlive it)."""

    nlpsol: Any
    functions: dict[str, Any]


def _build(
    problem: OptimiseProblem,
    split: Split,
    steps: np.ndarray | None = None,
    overrides: dict[str, Any] | None = None,
) -> _Solver:
    """The IPOPT solver of problem (22) on the oracle's callbacks."""
    import casadi as ca

    fn = nlp_functions(problem, split, steps)
    opts = {"eval_errors_fatal": True, **ipopt_options(problem), **(overrides or {})}
    for name in ("grad_f", "jac_g", "hess_lag"):
        opts.setdefault(name, fn[name])
    x = ca.MX.sym("w", fn["oracle"].n_w)
    f, g = fn["fg"](x)
    try:
        return _Solver(ca.nlpsol("stlctl_22", "ipopt", {"x": x, "f": f, "g": g}, opts), fn)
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
    """One IPOPT run: status, iterations, final states ``(K+1, 3)`` and controls ``(K, 2)``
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
        return self.status in SUCCESS_STATUSES and not self.message


def _bounds(problem: OptimiseProblem, split: Split) -> dict[str, np.ndarray]:
    """``lbx``/``ubx`` (positions from the split rows, free headings, input bounds 5b-5e,
    ``x_0`` fixed) and ``lbg``/``ubg`` (eq. 23 as equalities, general rows ``<= b``)."""
    K = problem.K
    ulo, uhi = problem.robot.control_bounds()
    lo, hi = split.lo, np.maximum(split.hi, split.lo)
    lbx = np.r_[np.c_[lo, np.full(K + 1, -np.inf)].reshape(-1), np.tile(ulo, K)]
    ubx = np.r_[np.c_[hi, np.full(K + 1, np.inf)].reshape(-1), np.tile(uhi, K)]
    lbx[:3] = ubx[:3] = problem.start  # x_0 = start
    lbg = np.r_[np.zeros(3 * K), np.full(len(split.j), -np.inf)]
    ubg = np.r_[np.zeros(3 * K), split.b]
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
    solver = _build(problem, split, steps, overrides)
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
    nX = 3 * (K + 1)
    X, U = w[:nX].reshape(K + 1, 3), w[nX:].reshape(K, 2)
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


__all__ = [
    "MIN_WALL_TIME",
    "IpoptRun",
    "ipopt_options",
    "nlp_functions",
    "run_ipopt",
    "sets_option",
    "wall_time",
]
