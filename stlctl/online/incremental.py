"""Incremental replanning: repair the plan held instead of solving the remaining task anew.

A plan that broke by drift (or by a moving obstacle it did not know) usually still has a
path that serves the remaining task: its corridor (22c) and satisfaction pairs (22d) were
made for the same spec, shifted in time.  :func:`repair` keeps them and re-solves only
problem (22) from the measured state, with no decomposition, no RRT and no corridor build:

- the plan's corridor cells and pair rows from sample ``k`` on (indices shifted by the
  samples executed), plus the separating rows of every moving obstacle the plan did not know
  (:func:`stlctl.corridor.moving.obstacle_rows`, on the plan's own positions);
- the cells of the first :data:`RELAX` segments widened by how far drift left the robot
  outside its cell (:func:`relaxed_start`; safety is then check's to judge, below);
- a *window*: only the first ``N`` steps are solved, and the state at step ``N`` is fixed to
  the plan's, so that the plan's tail (its controls, unchanged) continues the repaired head
  (``N`` covers every new obstacle row and :data:`WINDOW` steps at least; the whole horizon
  when that is all of it).  Problem (22) on ``N`` steps instead of ``K - k`` costs IPOPT
  about ``N/(K-k)`` per iteration;
- warm start: the plan's states and controls from ``k`` (primal only), the start's offset
  faded out along the window; IPOPT's first barrier parameter :data:`MU_INIT` (the start is
  near a solution) and an iteration cap :data:`MAX_ITER` and wall time per repair.

The repaired continuation (head + tail) is re-simulated from the measured state under the
clipped controls and accepted only when every pair row and the corridor (but at the measured
start, which drift may have left outside its cell) hold to the pipeline's tolerance and
:func:`stlctl.check.check_trajectory` accepts it on the remaining mission (the remaining
task by progression, static and known moving obstacles at and between samples, bounds, the
model's step).  Otherwise :func:`repair` says why and the replanner solves the remaining
mission whole (the RRT re-plans the path).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from stlctl.check import check_trajectory
from stlctl.corridor import Corridor, PairConstraints
from stlctl.corridor.moving import with_moving_rows
from stlctl.errors import Reason, Status
from stlctl.interrupt import catch_sigint
from stlctl.mission import Mission
from stlctl.moving import MovingObstacle
from stlctl.optimise import ipopt
from stlctl.optimise.problem import RESIM_TOL, OptimiseProblem, weights
from stlctl.optimise.rows import linear_rows, split_rows
from stlctl.result import Result
from stlctl.robots import from_robot

WINDOW = 40
"""Steps re-solved at least (4 s at tau = 0.1 s) before the plan's tail takes over."""
REJOIN = 20
"""Steps past the last new obstacle row before the window may rejoin the plan."""
MAX_ITER = 60
"""IPOPT iterations one repair may take."""
MU_INIT = 1e-4
"""IPOPT's first barrier parameter from the shifted plan (near a solution: small)."""
WALL = 0.5
"""Default seconds of IPOPT one repair may take."""
RELAX = 10
"""Segments over which a start outside its corridor cell is led back in
(:func:`relaxed_start`).  20 was tried on Scenario 1 with two crossing discs at σ = 0.02 and
was no better: 64 of 70 seeds accepted, against 94 of 100 with 10."""


@dataclass(frozen=True, eq=False)
class Repair:
    """What :func:`repair` did: the repaired ``result`` (``None`` when it failed, ``message``
    says why), the ``steps`` re-solved (``window`` of ``horizon``), IPOPT's ``iterations``
    and ``status``, and the wall ``seconds``."""

    result: Result | None
    message: str
    window: int
    horizon: int
    iterations: int
    status: str
    seconds: float


def shifted_corridor(corridor: Corridor, j: int, n: int | None = None) -> Corridor:
    """``corridor`` for the segments ``j..j+n-1`` (the plan from sample ``j``), the same
    cells."""
    cells = np.asarray(corridor.segment_cell)[j : None if n is None else j + n]
    unsafe = tuple(s - j for s in corridor.unsafe_segments if j <= s < j + len(cells))
    return Corridor(corridor.A, corridor.b, cells, corridor.polygons, unsafe)


def shifted_pairs(rows: PairConstraints, j: int, last: int | None = None) -> PairConstraints:
    """The rows of ``rows`` on samples ``j..j+last`` (all from ``j`` when ``last`` is None),
    their sample indices shifted by ``-j``; a pair is kept when any of its rows is."""
    rk = np.asarray(rows.rows_k, dtype=int) - j
    keep = rk >= 0 if last is None else (rk >= 0) & (rk <= last)
    pair = np.asarray(rows.rows_pair, dtype=int)[keep]
    used = np.unique(pair)
    renum = np.full(max(rows.P, 1), -1, dtype=int)
    renum[used] = np.arange(len(used))
    polys = tuple(rows.polygons[i] for i in used if i < len(rows.polygons))
    return PairConstraints(
        k=np.asarray(rows.k, dtype=int)[used] - j,
        labels=tuple(rows.labels[i] for i in used),
        rows_k=rk[keep],
        rows_A=np.asarray(rows.rows_A, dtype=float).reshape(-1, 2)[keep],
        rows_b=np.asarray(rows.rows_b, dtype=float)[keep],
        rows_pair=renum[pair],
        polygons=polys if len(polys) == len(used) else (),
    )


def relaxed_start(corridor: Corridor, x: np.ndarray, steps: int = RELAX) -> Corridor:
    """``corridor`` (from now) with the cells of its first ``steps`` segments widened by how
    far the measured position ``x`` lies outside the first one, the widening falling
    linearly to 0 at segment ``steps`` (drift may leave the robot outside its cell, and a
    unicycle cannot step back in sideways); the other segments keep their cells."""
    cells = np.asarray(corridor.segment_cell, dtype=int)
    if len(cells) == 0:
        return corridor
    c0 = int(cells[0])
    out = float(np.max(corridor.A[c0] @ np.asarray(x, dtype=float)[:2] - corridor.b[c0]))
    if out <= 0.0:
        return corridor
    n = min(steps, len(cells))
    widen = (out + 1e-6) * (1.0 - np.arange(n) / steps)
    A = np.concatenate([corridor.A, corridor.A[cells[:n]]])
    b = np.concatenate([corridor.b, corridor.b[cells[:n]] + widen[:, None]])
    seg = cells.copy()
    seg[:n] = corridor.M + np.arange(n)
    polys = corridor.polygons + tuple(corridor.polygons[c] for c in cells[:n])
    return Corridor(A, b, seg, polys, corridor.unsafe_segments)


def _faded(states: np.ndarray, x: np.ndarray, n: int) -> np.ndarray:
    """The plan's states with sample 0 at ``x`` and the offset faded out over ``n`` steps."""
    X = np.array(states, dtype=float)
    off = np.asarray(x, dtype=float) - X[0]
    w = np.clip(1.0 - np.arange(len(X)) / max(n, 1), 0.0, 1.0)
    X += w[:, None] * off[None, :]
    return X


def repair(
    left: Mission,
    states: np.ndarray,
    controls: np.ndarray,
    corridor: Corridor,
    pair_rows: PairConstraints,
    new: tuple[MovingObstacle, ...] = (),
    *,
    seed: int = 0,
    window: int = WINDOW,
    max_iter: int = MAX_ITER,
    wall: float | None = WALL,
) -> Repair:
    """Repair a plan for the remaining mission ``left`` (robot at its start, the clock at
    0): ``states`` ``(n+1, NS)``/``controls`` ``(n, NC)`` the plan from now on, ``corridor``
    and ``pair_rows`` already shifted to now, ``new`` the moving obstacles (shifted to now)
    the plan did not know (module doc).  ``wall`` caps IPOPT's seconds (``None``: only
    ``max_iter``, an outcome that does not depend on the machine's speed)."""
    t0 = time.perf_counter()
    K = len(controls)
    x = np.asarray(left.robot.start, dtype=float)

    def fail(msg: str, n: int = 0, it: int = 0, status: str = "") -> Repair:
        return Repair(None, msg, n, K, it, status, time.perf_counter() - t0)

    if K == 0 or len(states) != K + 1:
        return fail("no plan ahead to repair")
    if left.optimizer.solver != "ipopt":
        return fail(f"repair runs IPOPT, the mission solves with {left.optimizer.solver}")
    robot = from_robot(left.robot)
    corridor = relaxed_start(corridor, x)
    clear = left.robot.radius + left.optimizer.margin
    full_rows = with_moving_rows(pair_rows, states[:, :2], new, left.tau, clear)
    added = np.asarray(full_rows.rows_k[len(pair_rows.rows_k) :], dtype=int)
    n = max(window, int(added.max()) + REJOIN if len(added) else 0)
    n = K if n >= K - 5 else n  # a rejoin a few steps before the end buys nothing
    Q, R = weights(robot, left.optimizer.Q, left.optimizer.R)
    problem = OptimiseProblem(
        robot=robot,
        tau=left.tau,
        waypoints=states[: n + 1, :2],
        corridor=shifted_corridor(corridor, 0, n),
        pairs=shifted_pairs(full_rows, 0, n),
        Q=Q,
        R=R,
        max_iter=int(left.optimizer.max_iter),
        tol=float(left.optimizer.tol),
        ipopt_options=dict(left.optimizer.ipopt),
    )
    split = split_rows(linear_rows(problem), n)
    if np.any(split.lo > split.hi + 1e-12):
        return fail("the plan's corridor and pair rows leave no room", n)
    over: dict[str, float | int] = {"ipopt.max_iter": int(max_iter)}
    if wall is not None:
        over["ipopt.max_wall_time"] = max(ipopt.MIN_WALL_TIME, float(wall))
    if not ipopt.sets_option(problem, "mu_init"):
        over["ipopt.mu_init"] = MU_INIT
    solver = ipopt.build_solver(problem, split, overrides=over)
    bounds = ipopt._bounds(problem, split)
    NS = robot.n_state
    if n < K:  # rejoin the plan's tail: the state at step n is the plan's
        bounds["lbx"][NS * n : NS * (n + 1)] = states[n]
        bounds["ubx"][NS * n : NS * (n + 1)] = states[n]
    X0 = _faded(states[: n + 1], x, n)
    if n < K:
        X0[n] = states[n]
    w0 = np.r_[X0.reshape(-1), np.asarray(controls[:n], dtype=float).reshape(-1)]
    with catch_sigint(solver.functions["interrupted"]):
        try:
            sol = solver.nlpsol(x0=w0, **bounds)
            stats = solver.nlpsol.stats()
        except RuntimeError as exc:
            return fail(f"CasADi/IPOPT raised: {exc}", n)
    status = str(stats.get("return_status", "unknown"))
    iters = max(0, int(stats.get("iter_count", 0)))
    if ipopt.neutral_status(status).value != "converged":
        return fail(f"IPOPT ended with {status}", n, iters, status)
    w = np.asarray(sol["x"], dtype=float).reshape(-1)
    head = w[NS * (n + 1) :].reshape(n, robot.n_control)
    U = robot.clip(np.r_[head, np.asarray(controls[n:], dtype=float).reshape(-1, head.shape[1])])
    X = robot.simulate(x, U, left.tau)
    cor = shifted_corridor(corridor, 0)
    later = shifted_pairs(full_rows, 1)  # the measured start is what it is (check judges it)
    viol = max(
        cor.violation(X[:, :2]) if K < 2 else shifted_corridor(cor, 1).violation(X[1:, :2]),
        later.violation(X[1:, :2]),
        robot.bound_violation(U, X[1:]),
    )
    if viol > RESIM_TOL:
        return fail(f"the repaired plan breaks a row by {viol:.3g}", n, iters, status)
    t = left.tau * np.arange(K + 1)
    chk = check_trajectory(left, t, X, U)
    if not chk.satisfied:
        why = "; ".join(chk.reasons) or "robustness < 0"
        return fail(f"check rejects the repaired plan: {why}", n, iters, status)
    secs = time.perf_counter() - t0
    how = "the whole horizon" if n == K else f"{n} of {K} steps"
    res = Result(
        replace(left), Status.SOLVED, Reason.NONE,
        f"plan repaired ({how}, {iters} IPOPT iterations)", seed,
        corridor=cor, pair_rows=full_rows, t=t, states=X, controls=U, check=chk,
        seconds={"repair": secs, "total": secs},
        optimiser={"iterations": iters, "return_status": status, "window": n},
    )  # fmt: skip
    return Repair(res, res.message, n, K, iters, status, secs)


__all__ = [
    "MAX_ITER",
    "MU_INIT",
    "REJOIN",
    "RELAX",
    "WALL",
    "WINDOW",
    "Repair",
    "relaxed_start",
    "repair",
    "shifted_corridor",
    "shifted_pairs",
]
