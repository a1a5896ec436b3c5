"""Problem (22) in CasADi + IPOPT: the unicycle (23) through the corridor and the pairs.

Decision variables are the states ``x_k = (px, py, theta)``, ``k = 0..K``, and the controls
``u_k = (v, omega)``, ``k = 0..K-1`` (multiple shooting over the Euler unicycle, eq. 23).
The cost is eq. (22a) with squared weighted norms (DESIGN decision 6), the input bounds of
(5b)-(5e) are variable bounds, the heading is free.  The corridor (22c: both ends of every
segment in its cell, decision 3) and the pairs (22d) are linear rows on the positions:
axis-aligned rows become variable bounds, the others one constant sparse matrix.

IPOPT calls back into numpy (:class:`NLPOracle`): f, g and their derivatives are written
out by hand over all steps at once, so building is a few index computations (linear in K,
no symbolic graph) and every evaluation is vectorised.  From ``COARSE_MIN_K`` steps on, the
warm start comes from the same problem solved on a grid ``COARSE_STRIDE`` times coarser
(coarse-to-fine), which saves about two thirds of the fine IPOPT iterations.  The result's
states are re-simulated from the returned controls so they follow eq. (23) exactly, and
every constraint is checked again in numpy.  CasADi is imported lazily.
"""

from __future__ import annotations

import contextlib
import math
import re
import signal
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from stlctl.corridor import Corridor, PairConstraints
from stlctl.errors import MissionError

if TYPE_CHECKING:
    from stlctl.mission import Mission

SUCCESS_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
FEAS_TOL = 1e-6  # constraint tolerance for IPOPT's own solution
RESIM_TOL = 1e-5  # corridor / pair tolerance on the re-simulated states
COARSE_MIN_K = 2000  # from here on the coarse-to-fine start pays (benchmarks/README.md)
COARSE_STRIDE = 10  # fine steps per coarse step
FINE_MU_INIT = 1e-5  # IPOPT's first barrier parameter when started from the coarse solution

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
    runs: int = 1
    coarse: dict[str, Any] = field(default_factory=dict)
    history: tuple[dict[str, Any], ...] = ()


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


def warm_start(
    problem: OptimiseProblem, *, reverse: bool = False, steps: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """States ``(K+1, 3)`` and controls ``(K, 2)`` guessed from Γ.

    Positions are Γ; the heading of step k follows segment k (kept over zero-length steps,
    ``theta_0`` is the start's), unwrapped; speeds are the segment lengths over tau projected
    on the heading, turn rates the heading changes over tau, both clipped to the bounds.
    With ``reverse`` (and a negative speed bound) headings are unwrapped modulo pi instead:
    a turn sharper than 90 degrees becomes driving backwards, as a unicycle may.
    ``steps`` ``(K,)`` are the steps' durations when they are not all tau (a coarse grid).
    """
    P = np.asarray(problem.waypoints, dtype=float)
    K = problem.K
    tau = problem.tau if steps is None else np.asarray(steps, dtype=float)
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
    the remaining general rows read ``A[i] @ p_{j[i]} + A2[i] @ p_{j2[i]} <= b[i]`` (``A2``
    is zero but on a coarse grid, where a row may hold between two points).
    """

    lo: np.ndarray
    hi: np.ndarray
    j: np.ndarray
    A: np.ndarray
    b: np.ndarray
    j2: np.ndarray
    A2: np.ndarray


def split_rows(
    rows: tuple[np.ndarray, np.ndarray, np.ndarray],
    K: int,
    second: tuple[np.ndarray, np.ndarray] | None = None,
) -> _Split:
    """Axis-aligned rows become variable bounds, which IPOPT treats far more cheaply.

    ``second`` ``(j2 (N,), A2 (N, 2))`` adds a second point to each row (zeros for none).
    """
    j, A, b = rows
    j2, A2 = second if second is not None else (j, np.zeros_like(A))
    one = ~np.any(A2 != 0.0, axis=1)
    free = (j > 0) | ~one  # p_0 is fixed; its one-point rows are checked in numpy
    j, A, b, j2, A2, one = j[free], A[free], b[free], j2[free], A2[free], one[free]
    lo = np.full((K + 1, 2), -np.inf)
    hi = np.full((K + 1, 2), np.inf)
    general = np.ones(len(j), dtype=bool)
    for axis in (0, 1):
        on = one & (np.abs(A[:, 1 - axis]) <= 1e-12) & (np.abs(np.abs(A[:, axis]) - 1.0) <= 1e-12)
        up = on & (A[:, axis] > 0)
        down = on & (A[:, axis] < 0)
        np.minimum.at(hi[:, axis], j[up], b[up] / A[up, axis])
        np.maximum.at(lo[:, axis], j[down], b[down] / A[down, axis])
        general &= ~on
    g = general
    return _Split(lo=lo, hi=hi, j=j[g], A=A[g], b=b[g], j2=j2[g], A2=A2[g])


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


def _colind(cols: np.ndarray, ncol: int) -> list[int]:
    """Compressed column starts of column-sorted entries (CasADi's CCS layout)."""
    return np.r_[0, np.cumsum(np.bincount(cols, minlength=ncol))].astype(np.int64).tolist()


class NLPOracle:
    """Problem (22) in numpy, over all steps at once, with hand-derived derivatives.

    The variables are ``w = (x_0, ..., x_K, u_0, ..., u_{K-1})`` (``3(K+1) + 2K``), the
    constraints ``g = (eq. 23 residuals, interleaved per step (3K), general rows (n))``.
    ``steps`` ``(K,)`` are the steps' durations (all tau except on a coarse grid).  Eq. (23)'s
    Jacobian has 11 nonzeros per step and its Hessian 2 (θθ and θv); the cost (22a) is
    quadratic with a constant Hessian; the general rows are constant.  The sparsity patterns
    are ``jac_rows``/``jac_cols`` and ``hess_rows``/``hess_cols`` (upper triangle); values
    are written as nonzeros in CasADi's column-major order.
    """

    def __init__(self, problem: OptimiseProblem, split: _Split, steps: np.ndarray) -> None:
        K = problem.K
        self.K, self.tau = K, np.asarray(steps, dtype=float).reshape(K)
        self.R, self.Q = np.asarray(problem.R, dtype=float), np.asarray(problem.Q, dtype=float)
        self.nX = 3 * (K + 1)
        self.n_w = self.nX + 2 * K
        self.gj, self.gA, self.gj2, self.gA2 = split.j, split.A, split.j2, split.A2
        self._two = bool(np.any(split.A2 != 0.0))
        self.n_g = 3 * K + len(split.j)
        k = np.arange(K)
        nX = self.nX
        r0, r1, r2 = 3 * k, 3 * k + 1, 3 * k + 2
        jr = [r0, r0, r0, r0, r1, r1, r1, r1, r2, r2, r2]
        jc = [3 * k + 3, 3 * k, 3 * k + 2, nX + 2 * k]  # d/d(px_{k+1}, px_k, th_k, v_k)
        jc += [3 * k + 4, 3 * k + 1, 3 * k + 2, nX + 2 * k]  # d/d(py_{k+1}, py_k, th_k, v_k)
        jc += [3 * k + 5, 3 * k + 2, nX + 2 * k + 1]  # d/d(th_{k+1}, th_k, omega_k)
        n = len(split.j)
        gv = np.c_[split.A, split.A2].reshape(-1)
        gc = np.c_[3 * split.j, 3 * split.j + 1, 3 * split.j2, 3 * split.j2 + 1].reshape(-1)
        gr = 3 * K + np.repeat(np.arange(n), 4)
        nz = gv != 0.0
        gr, gc, gv = gr[nz], gc[nz], gv[nz]
        if len(gv):  # a row's two points may be one: sum such entries
            key = _unique(gr * self.n_w + gc)
            at = np.searchsorted(key, gr * self.n_w + gc)
            gv = np.bincount(at, weights=gv, minlength=len(key))
            gr, gc = key // self.n_w, key % self.n_w
        self._g_vals = gv
        self.jac_rows = np.concatenate([*jr, gr])
        self.jac_cols = np.concatenate([*jc, gc])
        self._jac_order = np.lexsort((self.jac_rows, self.jac_cols))
        hr, hc, hv = _cost_hessian(problem)
        up = hr <= hc  # the upper triangle, as nlpsol's hess_lag
        hr, hc = hr[up], hc[up]
        self._h_cost = hv[up]
        r = np.r_[hr, 3 * k + 2, 3 * k + 2]
        c = np.r_[hc, 3 * k + 2, nX + 2 * k]  # (θ_k, θ_k) and (θ_k, v_k)
        key = c * self.n_w + r
        ukey = _unique(key)
        self._h_inv = np.searchsorted(ukey, key)
        self.hess_rows, self.hess_cols = ukey % self.n_w, ukey // self.n_w

    def _parts(self, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return w[: self.nX].reshape(self.K + 1, 3), w[self.nX :].reshape(self.K, 2)

    def f(self, w: np.ndarray) -> float:
        """Eq. (22a), squared norms."""
        X, U = self._parts(w)
        return float(
            (np.diff(X, axis=0) ** 2 @ self.R).sum() + (np.diff(U, axis=0) ** 2 @ self.Q).sum()
        )

    def g(self, w: np.ndarray, out: np.ndarray) -> None:
        """Eq. (23) residuals, then the general rows ``A p_j + A2 p_j2``, into ``out`` (n_g,)."""
        X, U = self._parts(w)
        K, tau = self.K, self.tau
        dyn = out[: 3 * K].reshape(K, 3)
        dyn[:] = X[1:] - X[:-1]
        th, v = X[:-1, 2], U[:, 0]
        dyn[:, 0] -= tau * v * np.cos(th)
        dyn[:, 1] -= tau * v * np.sin(th)
        dyn[:, 2] -= tau * U[:, 1]
        if len(self.gj):
            out[3 * K :] = np.einsum("ij,ij->i", self.gA, X[self.gj, :2])
            if self._two:
                out[3 * K :] += np.einsum("ij,ij->i", self.gA2, X[self.gj2, :2])

    def grad_f(self, w: np.ndarray, out: np.ndarray) -> None:
        """∇f into ``out`` ``(n_w,)``."""
        X, U = self._parts(w)
        dX = np.diff(X, axis=0) * (2.0 * self.R)
        dU = np.diff(U, axis=0) * (2.0 * self.Q)
        gX = out[: self.nX].reshape(self.K + 1, 3)
        gU = out[self.nX :].reshape(self.K, 2)
        gX[:] = 0.0
        gU[:] = 0.0
        gX[1:] += dX
        gX[:-1] -= dX
        gU[1:] += dU
        gU[:-1] -= dU

    def _jac_triplet_values(self, w: np.ndarray) -> np.ndarray:
        X, U = self._parts(w)
        tau, th, v = self.tau, X[:-1, 2], U[:, 0]
        c, s = np.cos(th), np.sin(th)
        one = np.ones(self.K)
        return np.concatenate(
            [
                *(one, -one, tau * v * s, -tau * c),
                *(one, -one, -tau * v * c, -tau * s),
                *(one, -one, -tau),
                self._g_vals,
            ]
        )

    def jac_g(self, w: np.ndarray, out: np.ndarray) -> None:
        """∂g/∂w's nonzeros (column-major) into ``out``."""
        out[:] = self._jac_triplet_values(w)[self._jac_order]

    def hess_lag(self, w: np.ndarray, lam_f: float, lam_g: np.ndarray, out: np.ndarray) -> None:
        """The upper triangle of ∇²(lam_f f + lam_g·g)'s nonzeros (column-major) into ``out``."""
        X, U = self._parts(w)
        tau, th, v = self.tau, X[:-1, 2], U[:, 0]
        c, s = np.cos(th), np.sin(th)
        K = self.K
        lx, ly = lam_g[0 : 3 * K : 3], lam_g[1 : 3 * K : 3]
        vals = np.r_[lam_f * self._h_cost, tau * v * (lx * c + ly * s), tau * (lx * s - ly * c)]
        out[:] = np.bincount(self._h_inv, weights=vals, minlength=len(self.hess_rows))

    def vjp(self, w: np.ndarray, f_bar: float, g_bar: np.ndarray, out: np.ndarray) -> None:
        """``f_bar ∇f + (∂g/∂w)ᵀ g_bar`` into ``out`` (nlpsol's reverse mode, for multipliers)."""
        self.grad_f(w, out)
        out *= f_bar
        vals = self._jac_triplet_values(w) * g_bar[self.jac_rows]
        out += np.bincount(self.jac_cols, weights=vals, minlength=self.n_w)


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
            stop: list[bool] | None = None,
        ):
            ca.Callback.__init__(self)
            self._sp_in, self._sp_out, self._fn, self._rev = sp_in, sp_out, fn, rev
            self._stop = stop if stop is not None else []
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
                self._stop.append(True)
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
    problem: OptimiseProblem, split: _Split, steps: np.ndarray | None = None
) -> dict[str, Any]:
    """Problem (22) as CasADi Functions evaluated by an :class:`NLPOracle`.

    Returns ``fg`` (x) -> (f, g) (with a reverse derivative), and ``grad_f`` (x, p) -> (f, ∇f),
    ``jac_g`` (x, p) -> (g, ∂g/∂x) and ``hess_lag`` (x, p, lam_f, lam_g) -> triu ∇²L, the
    signatures nlpsol expects, plus the ``oracle`` and ``interrupted``, a list that is not
    empty once a Ctrl-C arrived in a callback (every later evaluation then fails, which
    stops IPOPT: ``eval_errors_fatal``).  Nothing is symbolic: building is a few
    numpy index computations, linear in K, and evaluations are vectorised numpy.
    """
    import casadi as ca

    K = problem.K
    o = NLPOracle(problem, split, np.full(K, problem.tau) if steps is None else steps)
    cb = _callback_type()
    dense = ca.Sparsity.dense
    x_sp, p_sp, s_sp, g_sp = dense(o.n_w, 1), ca.Sparsity(0, 1), dense(1, 1), dense(o.n_g, 1)
    order = o._jac_order
    jac_sp = ca.Sparsity(
        o.n_g, o.n_w, _colind(o.jac_cols[order], o.n_w), o.jac_rows[order].tolist()
    )
    hess_sp = ca.Sparsity(o.n_w, o.n_w, _colind(o.hess_cols, o.n_w), o.hess_rows.tolist())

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

    stop: list[bool] = []  # not empty once a Ctrl-C was caught in a callback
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
    split: _Split,
    steps: np.ndarray | None = None,
    overrides: dict[str, Any] | None = None,
) -> _Solver:
    """The IPOPT solver of problem (22) on the oracle's callbacks."""
    import casadi as ca

    fn = nlp_functions(problem, split, steps)
    opts = {"eval_errors_fatal": True, **_ipopt_options(problem), **(overrides or {})}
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


@contextlib.contextmanager
def _sigint_stops(stop: list[bool]) -> Iterator[None]:
    """While IPOPT runs, Ctrl-C only appends to ``stop``: the next callback then fails, which
    ends IPOPT (``eval_errors_fatal``), and the caller raises ``KeyboardInterrupt``.  (Raised
    inside a callback, CasADi would log it as a failed evaluation and IPOPT would go on.)"""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    try:
        old = signal.getsignal(signal.SIGINT)
    except ValueError:  # pragma: no cover - embedded interpreters
        old = None
    if old is None or old is signal.SIG_IGN:
        yield
        return
    signal.signal(signal.SIGINT, lambda signum, frame: stop.append(True))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)
        if stop and callable(old) and old is not signal.default_int_handler:
            old(signal.SIGINT, None)  # let an outer handler record it too


@dataclass(frozen=True, eq=False)
class _Run:
    """One IPOPT run: status, iterations, final states ``(K+1, 3)`` and controls ``(K, 2)``,
    seconds spent building the solver and in IPOPT."""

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


def _run(
    problem: OptimiseProblem,
    split: _Split,
    X0: np.ndarray,
    U0: np.ndarray,
    *,
    steps: np.ndarray | None = None,
    overrides: dict[str, Any] | None = None,
    start: str = "plan",
) -> _Run:
    """Solve problem (22) on ``split``'s rows once with IPOPT from ``(X0, U0)`` (``start``
    says what they are, for the report)."""
    t0 = time.perf_counter()
    K = problem.K
    vlo, vhi = problem.v_bounds
    wlo, whi = problem.omega_bounds
    lo, hi = split.lo, np.maximum(split.hi, split.lo)
    solver = _build(problem, split, steps, overrides)
    lbx = np.r_[np.c_[lo, np.full(K + 1, -np.inf)].reshape(-1), np.tile([vlo, wlo], K)]
    ubx = np.r_[np.c_[hi, np.full(K + 1, np.inf)].reshape(-1), np.tile([vhi, whi], K)]
    lbx[:3] = ubx[:3] = problem.start  # x_0 = start
    lbg = np.r_[np.zeros(3 * K), np.full(len(split.j), -np.inf)]
    ubg = np.r_[np.zeros(3 * K), split.b]
    w0 = np.r_[X0.reshape(-1), U0.reshape(-1)]
    t1 = time.perf_counter()
    stop = solver.functions["interrupted"]
    try:
        with _sigint_stops(stop):
            sol = solver.nlpsol(x0=w0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
            stats = solver.nlpsol.stats()
    except RuntimeError as exc:  # an evaluation error inside IPOPT
        if stop:
            raise KeyboardInterrupt from None
        t2 = time.perf_counter()
        msg = f"CasADi/IPOPT raised: {exc}"
        return _Run("Exception", 0, X0, U0, t1 - t0, t2 - t1, msg, start)
    if stop:
        raise KeyboardInterrupt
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
    return _Run(status, iters, X, U, t1 - t0, t2 - t1, start=start)


def coarse_grid(K: int, stride: int) -> np.ndarray:
    """Fine step index of each coarse point: ``0, s, 2s, ..., K`` (the last step may be short)."""
    return _unique(np.r_[np.arange(0, K + 1, max(1, stride)), K])


def _row_ids(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The same id for equal rows ``(A[i], b[i])``, ids ``0..n-1`` in sorted order."""
    if len(b) == 0:
        return np.empty(0, dtype=np.int64)
    order = np.lexsort((b, A[:, 1], A[:, 0]))
    M = np.c_[A, b][order]
    ids = np.empty(len(b), dtype=np.int64)
    ids[order] = np.cumsum(np.r_[True, np.any(M[1:] != M[:-1], axis=1)]) - 1
    return ids


def _first_of_each(keys: np.ndarray) -> np.ndarray:
    """Indices of the first occurrence of each distinct value of sorted ``keys``."""
    return np.flatnonzero(np.r_[True, keys[1:] != keys[:-1]]) if len(keys) else keys


def coarse_rows(
    problem: OptimiseProblem,
    grid: np.ndarray,
    rows: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """The rows of (22c)-(22d) for the coarse points ``grid``, as ``(j, A, b), (j2, A2)``
    for :func:`split_rows`.

    A corridor row stays when its point is a coarse point (the cells of the two fine segments
    that meet there).  A pair row of fine step ``k`` between coarse points ``m`` and ``m+1``
    holds on the interpolated point ``(1-α) P_m + α P_{m+1}`` that :func:`refine` puts
    there, so the pairs hold exactly on the refined start.  The row is linear in α: per coarse
    step only its smallest and largest α are kept, and none when the row already holds at
    both ends (a ``G`` sub-task pins every step).  Only the fine problem's warm start is
    solved on these rows, never the answer.  ``rows`` are ``linear_rows(problem)`` when the
    caller has them already.
    """
    j, A, b = rows if rows is not None else linear_rows(problem)
    n_cor = len(j) - len(problem.pairs.rows_k)
    M = len(grid) - 1
    at = np.full(problem.K + 1, -1)
    at[grid] = np.arange(M + 1)
    keep = at[j[:n_cor]] >= 0
    cj, cA, cb = at[j[:n_cor][keep]], A[:n_cor][keep], b[:n_cor][keep]
    pk, pA, pb = j[n_cor:], A[n_cor:], b[n_cor:]
    ids = _row_ids(pA, pb)
    n_id = int(ids.max()) + 1 if len(ids) else 1
    on = at[pk] >= 0
    held = np.sort(at[pk[on]] * n_id + ids[on])  # (coarse point, row) pairs that hold
    m = np.clip(np.searchsorted(grid, pk, side="right") - 1, 0, max(M - 1, 0))
    alpha = (pk - grid[m]) / np.maximum(grid[np.minimum(m + 1, M)] - grid[m], 1)

    def holds(key: np.ndarray) -> np.ndarray:
        i = np.clip(np.searchsorted(held, key), 0, max(len(held) - 1, 0))
        return held[i] == key if len(held) else np.zeros(len(key), dtype=bool)

    two = ~on & ~(holds(m * n_id + ids) & holds((m + 1) * n_id + ids))
    t = np.flatnonzero(two)
    key = m[t] * n_id + ids[t]
    order = np.lexsort((alpha[t], key))
    t, key = t[order], key[order]
    first = _first_of_each(key)
    last = np.r_[first[1:] - 1, len(t) - 1] if len(t) else first
    t = t[_unique(np.r_[first, last])] if len(t) else t
    one_j = np.r_[cj, at[pk[on]]]
    one = np.c_[one_j, np.vstack([cA, pA[on]]), np.r_[cb, pb[on]]]
    one = one[np.lexsort(one.T[::-1])] if len(one) else one
    one = one[np.r_[True, np.any(one[1:] != one[:-1], axis=1)]] if len(one) else one
    a_t = alpha[t][:, None]
    j_all = np.r_[one[:, 0].astype(np.int64), m[t]]
    A_all = np.vstack([one[:, 1:3], (1.0 - a_t) * pA[t]])
    j2_all = np.r_[one[:, 0].astype(np.int64), m[t] + 1]
    A2_all = np.vstack([np.zeros((len(one), 2)), a_t * pA[t]])
    return (j_all, A_all, np.r_[one[:, 3], pb[t]]), (j2_all, A2_all)


def refine(
    grid: np.ndarray, states: np.ndarray, controls: np.ndarray, K: int
) -> tuple[np.ndarray, np.ndarray]:
    """Coarse states ``(M+1, 3)`` and controls ``(M, 2)`` on ``grid`` onto all ``K`` steps,
    interpolated linearly (a control between the middles of its coarse steps)."""
    k = np.arange(K + 1)
    X = np.stack([np.interp(k, grid, states[:, i]) for i in range(3)], axis=1)
    mid, c = (grid[1:] + grid[:-1]) / 2.0, k[:-1] + 0.5
    return X, np.stack([np.interp(c, mid, controls[:, i]) for i in range(2)], axis=1)


def _coarse_run(
    problem: OptimiseProblem,
    stride: int,
    fine_rows: tuple[np.ndarray, np.ndarray, np.ndarray],
    overrides: dict[str, Any] | None = None,
) -> tuple[_Run, np.ndarray] | None:
    """Problem (22) on every ``stride``-th step (None when its coarse rows clash)."""
    grid = coarse_grid(problem.K, stride)
    coarse = replace(problem, waypoints=np.asarray(problem.waypoints)[grid])
    steps = np.diff(grid) * problem.tau
    rows, second = coarse_rows(problem, grid, fine_rows)
    split = split_rows(rows, coarse.K, second)
    if np.any(split.lo > split.hi + 1e-12):
        return None
    X0, U0 = warm_start(coarse, reverse=True, steps=steps)
    return _run(coarse, split, X0, U0, steps=steps, overrides=overrides, start="plan"), grid


def _set(problem: OptimiseProblem, prefix: str) -> bool:
    """Whether the mission sets an IPOPT option whose name starts with ``prefix``."""
    return any(key.split(".")[-1].startswith(prefix) for key in problem.ipopt_options)


def _no_time(budget: Any, t0: float) -> bool:
    return budget is not None and float(budget) - (time.perf_counter() - t0) < 0.05


def _time_left(budget: Any, t0: float) -> dict[str, Any]:
    if budget is None:
        return {}
    return {"ipopt.max_wall_time": max(0.05, float(budget) - (time.perf_counter() - t0))}


def optimise(problem: OptimiseProblem) -> OptimiseResult:
    """Solve problem (22) with IPOPT, warm-started from Γ; never raises for a solver failure.

    From ``COARSE_MIN_K`` steps on, the warm start is first improved coarse-to-fine: the same
    problem solved on every ``COARSE_STRIDE``-th step (:func:`coarse_rows`), interpolated onto
    all steps (:func:`refine`), and the fine solve started with a small barrier parameter.
    That takes about a third of the fine iterations a start from Γ takes.  Should the coarse
    run fail, or the fine one not give an answer every check accepts, the fine problem is
    solved from Γ after all (unless the time budget, ``max_wall_time``, is spent; the coarse
    run gets at most half of it).
    Raises :class:`MissionError` only for IPOPT options CasADi or IPOPT do not accept.
    """
    t0 = time.perf_counter()
    K = problem.K
    start = np.asarray(problem.start, dtype=float).reshape(3)
    # reverse-aware headings: over 7 missions x 15 seeds this never lost a solve against the
    # forward-only guess, rescued U-turn plans IPOPT otherwise called infeasible, and often
    # found a cheaper local optimum
    X0, U0 = warm_start(problem, reverse=True)
    rows = linear_rows(problem)
    if K == 0:
        return _finish(problem, start[None, :], np.empty((0, 2)), "Solve_Succeeded", [], t0)
    split = split_rows(rows, K)
    clash = np.flatnonzero(np.any(split.lo > split.hi + 1e-12, axis=1))
    if len(clash):
        msg = f"the corridor and pair constraints at step {int(clash[0])} leave no room"
        return _failed(problem, X0, U0, "Infeasible_Bounds", msg, [], t0)
    budget = _ipopt_options(problem).get("ipopt.max_wall_time")
    runs: list[_Run] = []
    coarse: dict[str, Any] = {}
    if K >= COARSE_MIN_K and COARSE_STRIDE > 1:
        half = None if budget is None else 0.5 * float(budget)  # leave time for the fine run
        first = _coarse_run(problem, COARSE_STRIDE, rows, _time_left(half, t0))
        if first is not None:
            crun, grid = first
            runs.append(crun)
            coarse = {"steps": len(grid) - 1, "status": crun.status, "iterations": crun.iterations}
            if crun.converged:
                Xc, Uc = refine(grid, crun.states, crun.controls, K)
                fine = _time_left(budget, t0)
                if not _set(problem, "mu_init"):
                    fine["ipopt.mu_init"] = FINE_MU_INIT
                runs.append(_run(problem, split, Xc, Uc, overrides=fine, start="coarse"))
                fine_run = runs[-1]
                if fine_run.converged and _own_violation(problem, rows, fine_run) <= FEAS_TOL:
                    res = _finish(
                        problem, None, fine_run.controls, fine_run.status, runs, t0, coarse
                    )
                    if res.success:  # else the plan's turn: re-simulation broke a constraint
                        return res
    timed_out = bool(runs) and runs[-1].status == "Maximum_WallTime_Exceeded"
    if not runs or not (timed_out or _no_time(budget, t0)):
        left = _time_left(budget, t0)
        if coarse.get("status") == "Infeasible_Problem_Detected" and not _set(problem, "expect_"):
            # measured: IPOPT's infeasibility heuristics then give up on an infeasible plan in
            # ~40 % fewer iterations, and cost a feasible one (the coarse grid misled) nothing
            left["ipopt.expect_infeasible_problem"] = "yes"
        runs.append(_run(problem, split, X0, U0, overrides=left))
    run = runs[-1]
    X, U, status = run.states, run.controls, run.status
    if run.message or not run.converged:
        msg = run.message or f"IPOPT ended with {status}"
        return _failed(problem, X, U, status, msg, runs, t0, coarse)
    own = _own_violation(problem, rows, run)
    if own > FEAS_TOL:
        msg = f"IPOPT said {status} but a constraint is off by {own:.3g}"
        return _failed(problem, X, U, status, msg, runs, t0, coarse)
    return _finish(problem, None, U, status, runs, t0, coarse)


def _own_violation(
    problem: OptimiseProblem, rows: tuple[np.ndarray, np.ndarray, np.ndarray], run: _Run
) -> float:
    """The largest breach of eq. (23), the input bounds and (22c)-(22d) by IPOPT's iterate."""
    X, U = run.states, run.controls
    vlo, vhi = problem.v_bounds
    wlo, whi = problem.omega_bounds
    j, A, b = rows
    return max(
        dynamics_residual(X, U, problem.tau),
        float(np.max(np.r_[U[:, 0] - vhi, vlo - U[:, 0], U[:, 1] - whi, wlo - U[:, 1], 0.0])),
        float(np.max(np.r_[np.einsum("ij,ij->i", A, X[j, :2]) - b, 0.0])),
    )


def _result(
    problem: OptimiseProblem,
    X: np.ndarray,
    U: np.ndarray,
    status: str,
    runs: list[_Run],
    t0: float,
    coarse: dict[str, Any] | None,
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
        coarse=dict(coarse or {}),
        history=tuple(r.summary() for r in runs),
    )


def _finish(
    problem: OptimiseProblem,
    states: np.ndarray | None,
    controls: np.ndarray,
    status: str,
    runs: list[_Run],
    t0: float,
    coarse: dict[str, Any] | None = None,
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
    return _result(problem, X, U, status, runs, t0, coarse, ok=None)


def _failed(
    problem: OptimiseProblem,
    states: np.ndarray,
    controls: np.ndarray,
    status: str,
    message: str,
    runs: list[_Run],
    t0: float,
    coarse: dict[str, Any] | None = None,
) -> OptimiseResult:
    """A failed solve: IPOPT's last iterate as is, with the reason."""
    X, U = np.asarray(states, dtype=float), np.asarray(controls, dtype=float)
    return _result(problem, X, U, status, runs, t0, coarse, ok=False, message=message)


__all__ = [
    "COARSE_MIN_K",
    "COARSE_STRIDE",
    "NLPOracle",
    "OptimiseProblem",
    "OptimiseResult",
    "coarse_grid",
    "coarse_rows",
    "cost_22a",
    "dynamics_residual",
    "linear_rows",
    "nlp_functions",
    "optimise",
    "refine",
    "simulate",
    "split_rows",
    "warm_start",
]
