"""Problem (22) in CasADi + IPOPT: the unicycle (23) through the corridor and the pairs.

Decision variables are the states ``x_k = (px, py, theta)``, ``k = 0..K``, and the controls
``u_k = (v, omega)``, ``k = 0..K-1`` (multiple shooting over the Euler unicycle, eq. 23).
The cost is eq. (22a) with squared weighted norms (DESIGN decision 6), the input bounds of
(5b)-(5e) are variable bounds, the heading is free.  The corridor (22c: both ends of every
segment in its cell, decision 3) and the pairs (22d) are linear rows on the positions:
axis-aligned rows become variable bounds, the others one constant sparse matrix times the
variable vector.  Derivatives are written out by hand over all steps at once, so building
is linear in K.  The result's states are re-simulated from the returned controls so they
follow eq. (23) exactly, and every constraint is checked again in numpy.  CasADi is
imported lazily.
"""

from __future__ import annotations

import math
import re
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from stlctl.corridor import Corridor, PairConstraints
from stlctl.errors import MissionError

if TYPE_CHECKING:
    from stlctl.mission import Mission

SUCCESS_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
FEAS_TOL = 1e-6  # constraint tolerance for IPOPT's own solution
RESIM_TOL = 1e-5  # corridor / pair tolerance on the re-simulated states

_CASADI_KEYS = {"expand", "print_time", "error_on_fail", "record_time", "verbose", "jit"}


@dataclass(frozen=True, eq=False)
class OptimiseProblem:
    """The data of problem (22).

    ``start`` ``(3,)`` is ``x_0``; ``waypoints`` ``(K+1, 2)`` are Γ's positions (warm start);
    ``Q`` ``(2,)`` weighs ``Δu`` and ``R`` ``(3,)`` weighs ``Δx`` in eq. (22a);
    ``ipopt_options`` are IPOPT options (``"mu_strategy"``) or, prefixed ``"casadi."``,
    options of CasADi's ``nlpsol``; they override the defaults.
    """

    tau: float
    start: np.ndarray
    waypoints: np.ndarray
    corridor: Corridor
    pairs: PairConstraints
    v_bounds: tuple[float, float]
    omega_bounds: tuple[float, float]
    Q: tuple[float, float] = (1.0, 1.0)
    R: tuple[float, float, float] = (10.0, 10.0, 0.1)
    max_iter: int = 500
    tol: float = 1e-6
    ipopt_options: dict[str, Any] = field(default_factory=dict)

    @property
    def K(self) -> int:
        return len(self.waypoints) - 1

    @staticmethod
    def for_mission(
        mission: Mission, waypoints: np.ndarray, corridor: Corridor, pairs: PairConstraints
    ) -> OptimiseProblem:
        """Problem (22) with the mission's tau, start, input bounds and optimizer options."""
        opt = mission.optimizer
        robot = mission.robot
        return OptimiseProblem(
            tau=mission.tau,
            start=np.asarray(robot.start, dtype=float),
            waypoints=np.asarray(waypoints, dtype=float)[:, -2:],
            corridor=corridor,
            pairs=pairs,
            v_bounds=(float(robot.v[0]), float(robot.v[1])),
            omega_bounds=(float(robot.omega[0]), float(robot.omega[1])),
            Q=tuple(opt.Q),  # type: ignore[arg-type]
            R=tuple(opt.R),  # type: ignore[arg-type]
            max_iter=opt.max_iter,
            tol=opt.tol,
            ipopt_options=dict(opt.ipopt),
        )


@dataclass(frozen=True, eq=False)
class OptimiseResult:
    """The outcome of problem (22).

    ``states`` ``(K+1, 3)`` follow eq. (23) from ``start`` under ``controls`` ``(K, 2)``
    exactly; ``success`` only when IPOPT converged and every constraint holds (``violation``
    is the largest one found); ``message`` says why not otherwise.
    """

    success: bool
    return_status: str
    states: np.ndarray
    controls: np.ndarray
    cost: float
    iterations: int
    seconds: float
    build_seconds: float = 0.0
    solve_seconds: float = 0.0
    violation: float = 0.0
    message: str = ""


# --------------------------------------------------------------------------- numpy helpers
def simulate(start: np.ndarray, controls: np.ndarray, tau: float) -> np.ndarray:
    """States ``(K+1, 3)`` of the Euler unicycle, eq. (23), from ``start`` under ``controls``."""
    U = np.asarray(controls, dtype=float).reshape(-1, 2)
    X = np.empty((len(U) + 1, 3))
    X[0] = start
    for k in range(len(U)):  # sequential by nature; K <= 10^4 steps
        x, y, th = X[k]
        v, w = U[k]
        X[k + 1, 0] = x + tau * v * math.cos(th)
        X[k + 1, 1] = y + tau * v * math.sin(th)
        X[k + 1, 2] = th + tau * w
    return X


def dynamics_residual(states: np.ndarray, controls: np.ndarray, tau: float) -> float:
    """Largest ``|x_{k+1} - x_k - tau f(x_k, u_k)|`` over k (eq. 23)."""
    X, U = np.asarray(states, dtype=float), np.asarray(controls, dtype=float)
    if len(U) == 0:
        return 0.0
    th = X[:-1, 2]
    f = np.c_[U[:, 0] * np.cos(th), U[:, 0] * np.sin(th), U[:, 1]]
    return float(np.abs(X[1:] - X[:-1] - tau * f).max())


def cost_22a(
    states: np.ndarray, controls: np.ndarray, Q: tuple[float, ...], R: tuple[float, ...]
) -> float:
    """Eq. (22a) with squared norms: ``Σ ||u_{k+1}-u_k||²_Q + Σ ||x_{k+1}-x_k||²_R``."""
    dU = np.diff(np.asarray(controls, dtype=float), axis=0)
    dX = np.diff(np.asarray(states, dtype=float), axis=0)
    return float((dU**2 @ np.asarray(Q, dtype=float)).sum() + (dX**2 @ np.asarray(R)).sum())


def warm_start(problem: OptimiseProblem, *, reverse: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """States ``(K+1, 3)`` and controls ``(K, 2)`` guessed from Γ.

    Positions are Γ; the heading of step k follows segment k (kept over zero-length steps,
    ``theta_0`` is the start's), unwrapped; speeds are the segment lengths over tau projected
    on the heading, turn rates the heading changes over tau, both clipped to the bounds.
    With ``reverse`` (and a negative speed bound) headings are unwrapped modulo pi instead:
    a turn sharper than 90 degrees becomes driving backwards, as a unicycle may.
    """
    P = np.asarray(problem.waypoints, dtype=float)
    K, tau = problem.K, problem.tau
    d = np.diff(P, axis=0)
    L = np.hypot(d[:, 0], d[:, 1])
    ang = np.arctan2(d[:, 1], d[:, 0])
    th = np.empty(K + 1)
    th[0] = problem.start[2]
    for k in range(1, K + 1):  # heading of x_k is the direction of segment k
        th[k] = ang[k] if k < K and L[k] > 1e-12 else th[k - 1]
    period = math.pi if reverse and problem.v_bounds[0] < 0 else 2 * math.pi
    th = np.unwrap(th, period=period)  # keeps th[0], removes jumps after it
    X = np.c_[P, th]
    X[0] = problem.start
    v = np.clip((d[:, 0] * np.cos(th[:-1]) + d[:, 1] * np.sin(th[:-1])) / tau, *problem.v_bounds)
    w = np.clip(np.diff(th) / tau, *problem.omega_bounds)
    return X, np.c_[v, w]


def _unique(a: np.ndarray) -> np.ndarray:
    """Sorted distinct values (``np.unique`` without its lazy ``numpy.ma`` import, ~25 ms)."""
    a = np.sort(a, kind="stable")
    return a[np.r_[True, a[1:] != a[:-1]]] if len(a) else a


def linear_rows(problem: OptimiseProblem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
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
        key = _unique(j * max(cor.M, 1) + c)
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


def _ipopt_options(problem: OptimiseProblem) -> dict[str, Any]:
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


# --------------------------------------------------------------------------- problem (22)
@dataclass(frozen=True, eq=False)
class _Split:
    """Rows of (22c)-(22d) on ``p_1..p_K``: axis-aligned ones as position bounds, others kept.

    ``lo``/``hi`` ``(K+1, 2)`` bound ``(px, py)`` per step (row 0 unused: ``p_0`` is fixed);
    ``j, A, b`` are the remaining general rows ``A[i] @ p_{j[i]} <= b[i]``.
    """

    lo: np.ndarray
    hi: np.ndarray
    j: np.ndarray
    A: np.ndarray
    b: np.ndarray


def split_rows(rows: tuple[np.ndarray, np.ndarray, np.ndarray], K: int) -> _Split:
    """Axis-aligned rows become variable bounds, which IPOPT treats far more cheaply."""
    j, A, b = rows
    free = j > 0  # p_0 is fixed; its rows are checked in numpy
    j, A, b = j[free], A[free], b[free]
    lo = np.full((K + 1, 2), -np.inf)
    hi = np.full((K + 1, 2), np.inf)
    general = np.ones(len(j), dtype=bool)
    for axis in (0, 1):
        on = (np.abs(A[:, 1 - axis]) <= 1e-12) & (np.abs(np.abs(A[:, axis]) - 1.0) <= 1e-12)
        up = on & (A[:, axis] > 0)
        down = on & (A[:, axis] < 0)
        np.minimum.at(hi[:, axis], j[up], b[up] / A[up, axis])
        np.maximum.at(lo[:, axis], j[down], b[down] / A[down, axis])
        general &= ~on
    return _Split(lo=lo, hi=hi, j=j[general], A=A[general], b=b[general])


def _cost_hessian(problem: OptimiseProblem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The constant Hessian of eq. (22a) (squared norms) as summed triplets ``(r, c, v)``."""
    K = problem.K
    nX = 3 * (K + 1)
    rows, cols, vals = [], [], []
    blocks = [(3 * np.arange(K) + c, 3, problem.R[c]) for c in range(3)]
    blocks += [(nX + 2 * np.arange(K - 1) + c, 2, problem.Q[c]) for c in range(2)]
    for a, stride, weight in blocks:
        b = a + stride
        for i, j, sign in ((a, a, 1.0), (b, b, 1.0), (a, b, -1.0), (b, a, -1.0)):
            rows.append(i)
            cols.append(j)
            vals.append(np.full(len(a), 2.0 * weight * sign))
    r, c, v = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
    nw = nX + 2 * K
    flat = r * nw + c
    key = _unique(flat)
    inv = np.searchsorted(key, flat)
    return key // nw, key % nw, np.bincount(inv, weights=v, minlength=len(key))


def _sx_sparse(ca: Any, shape: tuple[int, int], r: np.ndarray, c: np.ndarray, nz: Any) -> Any:
    """An SX matrix from unique triplets; ``nz`` is an SX column in the triplets' order."""
    order = np.lexsort((r, c))  # CasADi stores nonzeros column by column
    sp = ca.Sparsity.triplet(shape[0], shape[1], r[order].tolist(), c[order].tolist())
    return ca.SX(sp, nz[order.tolist()])


def nlp_functions(problem: OptimiseProblem, split: _Split) -> dict[str, Any]:
    """Problem (22) as CasADi SX expressions plus hand-derived derivative functions.

    Returns ``x``, ``f``, ``g`` and the Functions ``grad_f`` (x, p) -> (f, ∇f), ``jac_g``
    (x, p) -> (g, ∂g/∂x) and ``hess_lag`` (x, p, lam_f, lam_g) -> triu ∇²L, the signatures
    CasADi's nlpsol expects.  Everything is built over all steps at once: eq. (23)'s Jacobian
    has 11 nonzeros per step and its Hessian 2 (θθ and θv); the cost (22a) is quadratic with
    a constant Hessian; the corridor/pair rows are one constant sparse matrix.  Writing the
    derivatives out keeps building linear in K and cheap (no symbolic AD, no colouring).
    """
    import casadi as ca

    K, tau = problem.K, problem.tau
    nX, nU = 3 * (K + 1), 2 * K
    nw = nX + nU
    w = ca.SX.sym("w", nw)
    k = np.arange(K)
    px, py, th = (w[(3 * k + i).tolist()] for i in range(3))
    pxn, pyn, thn = (w[(3 * k + 3 + i).tolist()] for i in range(3))
    v, om = w[(nX + 2 * k).tolist()], w[(nX + 2 * k + 1).tolist()]
    cos, sin = ca.cos(th), ca.sin(th)
    # eq. (23) residuals, interleaved per step: row 3k+i is component i of step k
    dyn = ca.reshape(
        ca.horzcat(pxn - px - tau * v * cos, pyn - py - tau * v * sin, thn - th - tau * om).T,
        3 * K,
        1,
    )
    n = len(split.j)
    gr = np.repeat(np.arange(n), 2)
    gc = np.c_[3 * split.j, 3 * split.j + 1].reshape(-1)
    gv = split.A.reshape(-1)
    nzg = gv != 0.0
    G = ca.DM.triplet(gr[nzg].tolist(), gc[nzg].tolist(), ca.DM(gv[nzg]), n, nw)
    g = ca.vertcat(dyn, ca.mtimes(G, w)) if n else dyn

    one = ca.SX(ca.DM.ones(K))
    r0, r1, r2 = 3 * k, 3 * k + 1, 3 * k + 2
    jr = np.concatenate([r0, r0, r0, r0, r1, r1, r1, r1, r2, r2, r2])
    jc = np.concatenate(
        [
            *(3 * k + 3, 3 * k, 3 * k + 2, nX + 2 * k),  # d/d(px_{k+1}, px_k, th_k, v_k)
            *(3 * k + 4, 3 * k + 1, 3 * k + 2, nX + 2 * k),  # d/d(py_{k+1}, py_k, th_k, v_k)
            *(3 * k + 5, 3 * k + 2, nX + 2 * k + 1),  # d/d(th_{k+1}, th_k, omega_k)
        ]
    )
    jnz = ca.vertcat(
        *(one, -one, tau * v * sin, -tau * cos),
        *(one, -one, -tau * v * cos, -tau * sin),
        *(one, -one, -tau * one),
    )
    J = _sx_sparse(ca, (3 * K, nw), jr, jc, jnz)
    if n:
        J = ca.vertcat(J, ca.SX(G))

    hr, hc, hv = _cost_hessian(problem)
    H_cost = ca.DM.triplet(hr.tolist(), hc.tolist(), ca.DM(hv), nw, nw)
    dX = (pxn - px, pyn - py, thn - th)
    dU = (v[1:] - v[:-1], om[1:] - om[:-1]) if K > 1 else ()
    f = ca.SX(0)
    for weight, d in zip((*problem.R, *problem.Q), (*dX, *dU), strict=False):
        f += weight * ca.sumsqr(d)  # eq. (22a), squared norms

    lam_f = ca.SX.sym("lam_f")
    lam_g = ca.SX.sym("lam_g", g.shape[0])
    lx, ly = lam_g[r0.tolist()], lam_g[r1.tolist()]
    hd = _sx_sparse(
        ca,
        (nw, nw),
        np.r_[3 * k + 2, 3 * k + 2],
        np.r_[3 * k + 2, nX + 2 * k],
        ca.vertcat(tau * v * (lx * cos + ly * sin), tau * (lx * sin - ly * cos)),
    )
    H = lam_f * ca.SX(ca.triu(H_cost)) + hd
    p = ca.SX.sym("p", 0, 1)
    return {
        "x": w,
        "f": f,
        "g": g,
        "grad_f": ca.Function("grad_f", [w, p], [f, ca.mtimes(H_cost, w)]),
        "jac_g": ca.Function("jac_g", [w, p], [g, J]),
        "hess_lag": ca.Function("hess_lag", [w, p, lam_f, lam_g], [H]),
    }


def _build(problem: OptimiseProblem, split: _Split) -> Any:
    """The IPOPT solver of problem (22) with the hand-derived derivatives."""
    import casadi as ca

    fn = nlp_functions(problem, split)
    opts = _ipopt_options(problem)
    for name in ("grad_f", "jac_g", "hess_lag"):
        opts.setdefault(name, fn[name])
    # f and g as one SX function called from a thin MX graph: nlpsol's own helper (the
    # gradient of the Lagrangian, for the multipliers) is then cheap to generate
    fg = ca.Function("fg_22", [fn["x"]], [fn["f"], fn["g"]])
    x = ca.MX.sym("w", fn["x"].shape[0])
    f, g = fg(x)
    nlp = {"x": x, "f": f, "g": g}
    try:
        return ca.nlpsol("stlctl_22", "ipopt", nlp, opts)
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


def optimise(problem: OptimiseProblem) -> OptimiseResult:
    """Solve problem (22) with IPOPT, warm-started from Γ; never raises for a solver failure.

    Raises :class:`MissionError` only for IPOPT options CasADi or IPOPT do not accept.
    """
    t0 = time.perf_counter()
    K, tau = problem.K, problem.tau
    start = np.asarray(problem.start, dtype=float).reshape(3)
    vlo, vhi = problem.v_bounds
    wlo, whi = problem.omega_bounds
    # reverse-aware headings: over 7 missions x 15 seeds this never lost a solve against the
    # forward-only guess, rescued U-turn plans IPOPT otherwise called infeasible, and often
    # found a cheaper local optimum
    X0, U0 = warm_start(problem, reverse=True)
    rows = linear_rows(problem)
    if K == 0:
        return _finish(problem, start[None, :], np.empty((0, 2)), "Solve_Succeeded", 0, t0, t0)
    split = split_rows(rows, K)
    lo, hi = split.lo, split.hi
    clash = np.flatnonzero(np.any(lo > hi + 1e-12, axis=1))
    if len(clash):
        t1 = time.perf_counter()
        msg = f"the corridor and pair constraints at step {int(clash[0])} leave no room"
        return _failed(problem, X0, U0, "Infeasible_Bounds", msg, 0, t0, t1)
    hi = np.maximum(hi, lo)
    solver = _build(problem, split)
    nX = 3 * (K + 1)
    lbx = np.r_[np.c_[lo, np.full(K + 1, -np.inf)].reshape(-1), np.tile([vlo, wlo], K)]
    ubx = np.r_[np.c_[hi, np.full(K + 1, np.inf)].reshape(-1), np.tile([vhi, whi], K)]
    lbx[:3] = ubx[:3] = start  # x_0 = start
    n_dyn = 3 * K
    lbg = np.r_[np.zeros(n_dyn), np.full(len(split.j), -np.inf)]
    ubg = np.r_[np.zeros(n_dyn), split.b]
    w0 = np.r_[X0.reshape(-1), U0.reshape(-1)]
    t1 = time.perf_counter()
    try:
        sol = solver(x0=w0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
        stats = solver.stats()
    except RuntimeError as exc:  # an evaluation error inside IPOPT
        return _failed(problem, X0, U0, "Exception", f"CasADi/IPOPT raised: {exc}", 0, t0, t1)
    w_opt = np.asarray(sol["x"], dtype=float).reshape(-1)
    status = str(stats.get("return_status", "unknown"))
    if status == "Invalid_Option":  # e.g. a linear solver this IPOPT build does not have
        raise MissionError(
            "IPOPT rejected an option value (see optimizer.ipopt)", path="optimizer.ipopt"
        )
    iters = max(0, int(stats.get("iter_count", 0)))  # garbage when IPOPT did not start
    X = w_opt[:nX].reshape(K + 1, 3)
    U = w_opt[nX:].reshape(K, 2)
    if status not in SUCCESS_STATUSES:
        return _failed(problem, X, U, status, f"IPOPT ended with {status}", iters, t0, t1)
    j, A, b = rows
    own = max(
        dynamics_residual(X, U, tau),
        float(np.max(np.r_[U[:, 0] - vhi, vlo - U[:, 0], U[:, 1] - whi, wlo - U[:, 1], 0.0])),
        float(np.max(np.r_[np.einsum("ij,ij->i", A, X[j, :2]) - b, 0.0])),
    )
    if own > FEAS_TOL:
        msg = f"IPOPT said {status} but a constraint is off by {own:.3g}"
        return _failed(problem, X, U, status, msg, iters, t0, t1)
    return _finish(problem, None, U, status, iters, t0, t1)


def _result(
    problem: OptimiseProblem,
    X: np.ndarray,
    U: np.ndarray,
    status: str,
    iters: int,
    t0: float,
    t1: float,
    *,
    ok: bool | None,
    message: str = "",
) -> OptimiseResult:
    """An OptimiseResult for states ``X`` and controls ``U``; ``ok=None`` means: success when
    (22c)-(22d) hold on ``X`` to RESIM_TOL."""
    viol = max(problem.corridor.violation(X[:, :2]), problem.pairs.violation(X[:, :2]))
    t2 = time.perf_counter()
    if ok is None:
        ok = viol <= RESIM_TOL
        message = "" if ok else f"re-simulated trajectory breaks a constraint by {viol:.3g}"
    return OptimiseResult(
        success=ok,
        return_status=status,
        states=X,
        controls=U,
        cost=cost_22a(X, U, problem.Q, problem.R),
        iterations=iters,
        seconds=t2 - t0,
        build_seconds=t1 - t0,
        solve_seconds=t2 - t1,
        violation=viol,
        message=message,
    )


def _finish(
    problem: OptimiseProblem,
    states: np.ndarray | None,
    controls: np.ndarray,
    status: str,
    iters: int,
    t0: float,
    t1: float,
) -> OptimiseResult:
    """Re-simulate eq. (23) under the clipped controls and check (22c)-(22d) once more."""
    U = np.c_[
        np.clip(controls[:, 0], *problem.v_bounds), np.clip(controls[:, 1], *problem.omega_bounds)
    ].reshape(-1, 2)
    X = (
        simulate(np.asarray(problem.start, dtype=float), U, problem.tau)
        if states is None
        else states
    )
    return _result(problem, X, U, status, iters, t0, t1, ok=None)


def _failed(
    problem: OptimiseProblem,
    states: np.ndarray,
    controls: np.ndarray,
    status: str,
    message: str,
    iters: int,
    t0: float,
    t1: float,
) -> OptimiseResult:
    """A failed solve: IPOPT's last iterate as is, with the reason."""
    X, U = np.asarray(states, dtype=float), np.asarray(controls, dtype=float)
    return _result(problem, X, U, status, iters, t0, t1, ok=False, message=message)


__all__ = [
    "OptimiseProblem",
    "OptimiseResult",
    "cost_22a",
    "dynamics_residual",
    "linear_rows",
    "optimise",
    "simulate",
    "warm_start",
]
