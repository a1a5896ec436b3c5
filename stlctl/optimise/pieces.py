"""Problem (22) solved piece by piece between the plan's long holds (teams, issue 23).

A team robot's plan Γ waits much of the horizon: at a goal for its next window, parked at the
end (Sequence-8: 60-85 % of the 900 steps).  Problem (22) over the whole horizon spends most
of its variables and separating rows on those waits.  Here the trajectory is cut at every
*hold* of Γ, a run of at least :data:`MIN_HOLD` + 2 ``m`` equal waypoints: the robot drives
a piece of problem (22) up to ``m`` steps past the hold's start, stays still there (zero
input) until ``m`` steps before the hold's end, then the next piece starts from that state
(``m`` steps to turn on the spot before it leaves, :func:`margin_steps`).  Every row of the
held steps (its corridor cells, pairs, separating lines, deduplicated) is a row on the
piece's last point, which is where the robot stands for all of them, so the stay keeps every
constraint of those steps exactly.  Each piece is a smaller problem (22) (``optimise``,
warm-started from Γ, its start the last piece's final state).

This narrows what the optimiser may do (it does not move while held), so it is sound: the
joined controls are re-simulated from the start and every row of the whole problem checked
again.  When a piece fails, or the joined trajectory breaks a row, the whole problem is
solved as before.  Only for a model that zero input keeps still (:func:`rests`: the
unicycle, a car) with zero inside its input bounds.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from stlctl.corridor import PairConstraints
from stlctl.deadline import Deadline
from stlctl.optimise.driver import optimise
from stlctl.optimise.problem import RESIM_TOL, OptimiseProblem, OptimiseResult, cost_22a
from stlctl.optimise.rows import unique, unique_rows
from stlctl.optimise.status import SolveStatus
from stlctl.robots.base import Dynamics

MIN_HOLD = 20
"""Held steps (beyond the two margins) a hold must keep for the problem to be cut there."""

STILL = 1e-7
"""m: a waypoint this close to the one before is held there (a refined trajectory's stays,
when it is the warm start of a repair, are still only to the solver's tolerance)."""

HOLD_BOX = 0.01
"""m: a held robot stands within this of Γ's hold point (each axis).  The rows of the later
steps come from Γ; standing elsewhere in the hold's rows, 0.2 m off, left a later piece
(Sequence-8 seed 0, robot r0) no way out along them."""

TURN_SLACK = 1.0
"""Seconds beyond a half-turn (a quarter-turn for a robot that reverses) in the margin."""


BARRIER_TOL_FACTOR = 100.0
"""IPOPT's ``barrier_tol_factor`` (its default 10) for the problems solved here, unless the
mission sets it: a barrier problem is solved to 100 mu, not 10 mu, before mu falls (the
final tolerances are the same).  Measured on the 113 problems (22) of 12 team solves (Cover-8
seeds 1-3, Sequence-8 seeds 1 and 3, patrol-meet, pillar-swap-8, room-cross-4, door-swap,
Branch-8, cover-sites-3, car-swap-2): 2321 -> 1931 IPOPT iterations, the same 111 solved."""


def tuned(problem: OptimiseProblem) -> OptimiseProblem:
    """``problem`` with :data:`BARRIER_TOL_FACTOR` among its IPOPT options (the mission's own
    value first)."""
    opts = problem.ipopt_options
    if any(k.split(".")[-1] == "barrier_tol_factor" for k in opts):
        return problem
    return replace(problem, ipopt_options={"barrier_tol_factor": BARRIER_TOL_FACTOR, **opts})


def rests(model: Dynamics) -> bool:
    """Whether zero input is allowed and keeps every state of ``model`` still (a unicycle's
    pose; not a double integrator's position, which its velocity moves)."""
    lo, hi = model.control_bounds()
    if np.any(lo > 0.0) or np.any(hi < 0.0):
        return False
    rng = np.random.default_rng(0)
    X = rng.uniform(-3.0, 3.0, (4, model.n_state))
    slo, shi = model.state_bounds()
    X = np.clip(X, np.where(np.isfinite(slo), slo, -3.0), np.where(np.isfinite(shi), shi, 3.0))
    nxt = model.step(X, np.zeros((4, model.n_control)), 0.1)
    return bool(np.allclose(nxt, X, rtol=0.0, atol=1e-12))


def margin_steps(model: Dynamics, tau: float) -> int:
    """Steps a piece reaches into a hold at either end: time to turn on the spot to any
    heading (a quarter-turn for a robot that reverses at full speed, else a half-turn) plus
    :data:`TURN_SLACK`; a robot without a heading only the slack.

    A robot that reverses slower than Γ may drive must turn round to drive on at Γ's speed
    (wide random seed 541, v in [-0.84, 1.69] at 0.567 rad/s: a piece that started facing
    away from Γ's next drive, at 1.0 m/s, with 3.8 s to turn, IPOPT called infeasible; a
    half-turn takes 5.5 s)."""
    turn = 0.0
    if model.heading is not None:
        w = max(model.omega_max, 1e-6)
        quarter = model.can_reverse and model.v_reverse >= model.v_max
        turn = (0.5 if quarter else 1.0) * math.pi / w
    return math.ceil((turn + TURN_SLACK) / tau)


def holds(waypoints: np.ndarray, margin: int, min_hold: int = MIN_HOLD) -> list[tuple[int, int]]:
    """The stays cut out of the problem: ``(first, last)`` steps the robot is held still
    (``first`` = a hold's start + ``margin``, ``last`` = its end - ``margin``, or ``K`` for a
    hold to the end), for every run of equal waypoints long enough."""
    W = np.asarray(waypoints, dtype=float)
    K = len(W) - 1
    same = np.r_[False, np.all(np.abs(W[1:] - W[:-1]) <= STILL, axis=1)]  # k stays at k-1
    out: list[tuple[int, int]] = []
    k = 1
    while k <= K:
        if not same[k]:
            k += 1
            continue
        a = k - 1
        while k <= K and same[k]:
            k += 1
        b = k - 1  # W[a..b] equal
        first = a + margin
        last = K if b == K else b - margin
        if first > 0 and last - first >= min_hold:
            out.append((first, last))
    return out


def _rows_at(problem: OptimiseProblem, lo: int, hi: int) -> tuple[np.ndarray, np.ndarray]:
    """Every row on the points ``lo..hi`` (corridor cells of segments ``lo..hi-1`` and pair
    rows), deduplicated: ``A (N, 2)``, ``b (N,)``."""
    cor, pr = problem.corridor, problem.pairs
    cells = np.asarray(cor.segment_cell, dtype=np.int64)[lo:hi]
    cells = unique(cells)
    A = [cor.A[cells].reshape(-1, 2)]
    b = [cor.b[cells].reshape(-1)]
    rk = np.asarray(pr.rows_k, dtype=np.int64)
    on = (rk >= lo) & (rk <= hi)
    A.append(np.asarray(pr.rows_A, dtype=float).reshape(-1, 2)[on])
    b.append(np.asarray(pr.rows_b, dtype=float)[on])
    M = np.c_[np.vstack(A), np.concatenate(b)]
    if len(M):
        M = unique_rows(np.round(M, 12))
    return M[:, :2], M[:, 2]


def piece_problem(
    problem: OptimiseProblem, s: int, e: int, x0: np.ndarray, held: tuple[int, int] | None
) -> OptimiseProblem:
    """Problem (22) of steps ``s..e`` from state ``x0``; with ``held = (e, last)`` every row
    of steps ``e..last`` also on its last point (the robot stays there), within
    :data:`HOLD_BOX` of Γ's point there."""
    pr = problem.pairs
    rk = np.asarray(pr.rows_k, dtype=np.int64)
    on = (rk >= s) & (rk <= e)
    rows_k = [rk[on] - s]
    rows_A = [np.asarray(pr.rows_A, dtype=float).reshape(-1, 2)[on]]
    rows_b = [np.asarray(pr.rows_b, dtype=float)[on]]
    rows_pair = [np.asarray(pr.rows_pair, dtype=np.int64)[on]]
    if held is not None:
        A, b = _rows_at(problem, held[0], held[1])
        box = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
        ph = np.asarray(problem.waypoints[e], dtype=float)
        A = np.vstack([A, box])
        b = np.r_[b, box @ ph + HOLD_BOX]
        rows_k.append(np.full(len(b), e - s, dtype=np.int64))
        rows_A.append(A)
        rows_b.append(b)
        rows_pair.append(np.zeros(len(b), dtype=np.int64))
    pairs = PairConstraints(
        k=np.zeros(1, dtype=np.int64),
        labels=("piece",),
        rows_k=np.concatenate(rows_k),
        rows_A=np.vstack(rows_A),
        rows_b=np.concatenate(rows_b),
        rows_pair=np.zeros(sum(len(r) for r in rows_k), dtype=np.int64),
    )
    wp = np.array(problem.waypoints[s : e + 1], dtype=float)
    x0 = np.asarray(x0, dtype=float)
    if s > 0:  # the piece leaves from where the robot stands: Γ's hold there is x0's point
        same = np.all(np.abs(wp - wp[0]) <= STILL, axis=1)
        lead = len(same) if same.all() else int(np.argmin(same))
        wp[:lead] = x0[:2]
    corridor = replace(
        problem.corridor,
        segment_cell=np.asarray(problem.corridor.segment_cell)[s:e],
        unsafe_segments=(),
    )
    headings = None if problem.headings is None else problem.headings[s : e + 1]
    return replace(
        problem,
        robot=replace(problem.robot, start=x0),  # type: ignore[type-var]
        waypoints=wp,
        corridor=corridor,
        pairs=pairs,
        headings=headings,
        end=problem.end if e == problem.K else None,
    )


def optimise_pieces(
    problem: OptimiseProblem,
    deadline: Deadline | None = None,
    *,
    whole: bool = True,
    settle: bool = False,
) -> OptimiseResult:
    """Problem (22) in pieces between Γ's long holds (module doc), else (no such hold, a
    model that zero input does not keep still, a piece that fails, a joined trajectory that
    breaks a row) :func:`~stlctl.optimise.driver.optimise` of the whole problem; without
    ``whole``, a failed piece (or joined trajectory) is the result (a repair that has other
    ways to go).  With ``settle`` each piece may stop once its cost settles
    (``OptimiseProblem.settle``; the joined answer is checked whole all the same), and a
    settled piece that fails is solved once more in full before the pieces give up (wide
    random seed 77, K = 2717: a settled piece of 1367 steps broke a row once re-simulated,
    and the whole problem then took 15 s CPU).  Without ``settle`` (a team's pieces) the
    problem is :func:`tuned` first; one robot's settled pieces were measured without it."""
    if not settle:
        problem = tuned(problem)
    model = problem.robot
    if problem.K < 2 or not rests(model) or problem.end is not None:
        return optimise(problem, deadline)
    cut = holds(problem.waypoints, margin_steps(model, problem.tau))
    if not cut:
        return optimise(problem, deadline)
    t0 = time.perf_counter()
    K, NC = problem.K, model.n_control
    U = np.zeros((K, NC))
    x = model.x0
    s = 0
    parts: list[OptimiseResult] = []
    for i in range(len(cut) + 1):
        if i < len(cut):
            e, last = cut[i]
            held: tuple[int, int] | None = (e, last)
        else:
            e, last, held = K, K, None
        if e > s:
            piece = piece_problem(problem, s, e, x, held)
            res = optimise(replace(piece, settle=True) if settle else piece, deadline)
            if settle and not res.success and res.status != SolveStatus.TIME_LIMIT:
                parts.append(res)  # settled too early (its re-simulation breaks a row): in full
                res = optimise(piece, deadline)
            parts.append(res)
            if not res.success:
                if not whole:
                    return res
                return _whole(problem, deadline, parts, res, U)
            U[s:e] = res.controls
            x = res.states[-1]
        s = last
        if s >= K:
            break
    X = model.simulate(model.x0, U, problem.tau)
    viol = max(problem.corridor.violation(X[:, :2]), problem.pairs.violation(X[:, :2]))
    if viol > RESIM_TOL or model.bound_violation(U, X[1:]) > RESIM_TOL:
        if not whole:
            return replace(parts[-1], success=False, status=SolveStatus.FAILED)
        return _whole(problem, deadline, parts, None, U)
    seconds = time.perf_counter() - t0
    build = sum(p.build_seconds for p in parts)
    return OptimiseResult(
        success=True,
        return_status=parts[-1].return_status,
        states=X,
        controls=U,
        cost=cost_22a(X, U, problem.Q, problem.R),
        iterations=sum(p.iterations for p in parts),
        seconds=seconds,
        build_seconds=build,
        solve_seconds=seconds - build,
        violation=viol,
        runs=sum(p.runs for p in parts),
        history=tuple(h for p in parts for h in p.history),
        status=SolveStatus.CONVERGED,
        solver=problem.solver,
    )


def optimise_window(
    problem: OptimiseProblem,
    states: np.ndarray,
    controls: np.ndarray,
    lo: int,
    hi: int,
    deadline: Deadline | None = None,
) -> OptimiseResult:
    """Problem (22) solved again on steps ``lo..hi`` only: from ``states[lo]`` to
    ``states[hi]`` (fixed, unless ``hi`` is ``K``) with ``controls`` (a trajectory of the
    same problem, ``(K+1, NS)`` and ``(K, NC)``) kept outside the window (a team repair whose
    new rows are all on a few steps, :meth:`stlctl.team.steps.TeamSteps.check`).  The rows at
    a fixed end are left out of the window's problem (the end does not move); the joined
    controls are re-simulated from the start and every row of the whole problem checked
    again, so a window that does not join is a failure.  IPOPT only."""
    problem = tuned(problem)
    K = problem.K
    lo, hi = max(0, int(lo)), min(K, int(hi))
    X = np.asarray(states, dtype=float)[: K + 1]
    U = np.array(controls, dtype=float)[:K]
    t0 = time.perf_counter()
    win = piece_problem(problem, lo, hi, X[lo], None)
    if hi < K:
        pr = win.pairs
        keep = np.asarray(pr.rows_k) < hi - lo
        pairs = replace(pr, rows_k=pr.rows_k[keep], rows_A=np.asarray(pr.rows_A)[keep],
                        rows_b=np.asarray(pr.rows_b)[keep],
                        rows_pair=np.asarray(pr.rows_pair)[keep])  # fmt: skip
        win = replace(win, pairs=pairs, end=X[hi].copy())
    res = optimise(win, deadline)
    if not res.success:
        return res
    U[lo:hi] = res.controls
    model = problem.robot
    Xn = model.simulate(model.x0, U, problem.tau)
    viol = max(problem.corridor.violation(Xn[:, :2]), problem.pairs.violation(Xn[:, :2]))
    if viol > RESIM_TOL or model.bound_violation(U, Xn[1:]) > RESIM_TOL:
        msg = f"the window {lo}..{hi} solved again does not join: a row is off by {viol:.3g}"
        return replace(res, success=False, status=SolveStatus.FAILED, message=msg)
    seconds = time.perf_counter() - t0
    return replace(
        res,
        states=Xn,
        controls=U,
        cost=cost_22a(Xn, U, problem.Q, problem.R),
        seconds=seconds,
        solve_seconds=seconds - res.build_seconds,
        violation=viol,
    )


def _whole(
    problem: OptimiseProblem,
    deadline: Deadline | None,
    parts: list[OptimiseResult],
    failed: OptimiseResult | None,
    controls: np.ndarray,
) -> OptimiseResult:
    """The whole problem (22) after the pieces gave nothing (the pieces' runs count too); a
    piece that ran out of time ends it all (its controls so far, re-simulated)."""
    if failed is not None and failed.status == SolveStatus.TIME_LIMIT:
        X = problem.robot.simulate(problem.start, controls, problem.tau)
        return replace(failed, states=X, controls=controls)
    res = optimise(problem, deadline)
    return replace(
        res,
        iterations=res.iterations + sum(p.iterations for p in parts),
        runs=res.runs + sum(p.runs for p in parts),
        history=(*(h for p in parts for h in p.history), *res.history),
    )


__all__ = [
    "BARRIER_TOL_FACTOR",
    "MIN_HOLD",
    "holds",
    "margin_steps",
    "optimise_pieces",
    "optimise_window",
    "piece_problem",
    "rests",
    "tuned",
]
