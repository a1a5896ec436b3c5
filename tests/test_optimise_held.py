"""Problem (22) up to where Γ comes to rest, the robot held after it (stlctl.optimise.held).

- the short problem is the full one with zero inputs after its end: on any positions held
  after ``k'`` its rows are broken exactly as much as the full problem's;
- ``optimise`` returns the whole horizon (zero inputs in the tail), checked against the full
  problem's rows; it falls back to the full problem when the short one fails;
- only a long rest (``HOLD_MIN_TAIL``) and a model that zero inputs keep still are held.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from shapely.geometry import box

from stlctl.corridor import build_corridor, pair_constraints
from stlctl.geometry import Shape
from stlctl.optimise import OptimiseProblem, SolveStatus, driver, linear_rows, optimise, simulate
from stlctl.optimise.held import HOLD_MIN_TAIL, held_problem, holds_still, rest_step
from stlctl.robots.double_integrator import DoubleIntegrator
from stlctl.robots.unicycle import Unicycle
from stlctl.stitch import SatisfactionPair
from stlctl.stl.ast import Atom

MARGIN = 0.05


def _resting(moving: int, rest: int) -> np.ndarray:
    """Γ: around an obstacle in ``moving`` steps, then ``rest`` steps at the end point."""
    pts = np.array([(1.0, 1.0), (3.0, 1.0), (3.0, 3.0), (6.0, 3.0)])
    s = np.r_[0.0, np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]
    t = np.linspace(0.0, s[-1], moving + 1)
    P = np.c_[np.interp(t, s, pts[:, 0]), np.interp(t, s, pts[:, 1])]
    return np.vstack([P, np.repeat(P[-1:], rest, axis=0)])


def _problem(moving: int = 120, rest: int = HOLD_MIN_TAIL + 200) -> OptimiseProblem:
    ws = box(0, 0, 8, 4)
    obstacles = Shape.make_box(3.6, 0.0, 4.2, 2.4).outer(MARGIN)
    P = _resting(moving, rest)
    goal, stay = box(5.5, 2.5, 6.5, 3.5), box(4.8, 2.2, 7.0, 3.8)
    pairs = [SatisfactionPair(moving, Atom("goal"), goal)]
    pairs += [SatisfactionPair(k, Atom("stay"), stay) for k in range(moving + 50, len(P), 97)]
    return OptimiseProblem(
        robot=Unicycle((1.0, 1.0, 0.0), (-1.0, 1.0), (-math.pi / 2, math.pi / 2)),
        tau=0.1,
        waypoints=P,
        corridor=build_corridor(P, obstacles, ws),
        pairs=pair_constraints(pairs, P, ws, MARGIN),
    )


def _worst(rows: tuple[np.ndarray, np.ndarray, np.ndarray], P: np.ndarray) -> float:
    j, A, b = rows
    return float(np.max(np.einsum("ij,ij->i", A, P[j]) - b))


def test_the_short_problem_is_the_full_one_held_after_its_end() -> None:
    prob = _problem()
    short = held_problem(prob)
    assert short is not None
    assert rest_step(prob) == 120 and short.K == 130  # HOLD_SLACK_S = 1 s after the rest
    assert int(short.pairs.rows_k.max()) == short.K  # the later pairs are at its end
    full_rows, short_rows = linear_rows(prob), linear_rows(short)
    rng = np.random.default_rng(3)
    for _ in range(20):  # any positions, held after k': the same worst breach of the rows
        Ps = short.waypoints + rng.normal(0.0, 0.4, short.waypoints.shape)
        Pf = np.vstack([Ps, np.repeat(Ps[-1:], prob.K - short.K, axis=0)])
        assert _worst(short_rows, Ps) == _worst(full_rows, Pf)


def test_optimise_holds_the_robot_after_the_short_problem() -> None:
    prob = _problem()
    res = optimise(prob)
    assert res.success, res.message
    assert res.held_from == 130 and res.status == SolveStatus.CONVERGED
    assert res.states.shape == (prob.K + 1, 3) and res.controls.shape == (prob.K, 2)
    assert np.all(res.controls[130:] == 0.0)
    assert np.array_equal(res.states, simulate(prob.start, res.controls, prob.tau))
    assert prob.corridor.violation(res.states[:, :2]) <= 1e-5
    assert prob.pairs.violation(res.states[:, :2]) <= 1e-5


def test_a_failed_short_problem_falls_back_to_the_full_one(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    prob = _problem()
    real = driver._optimise
    seen: list[int] = []

    def short_fails(problem, deadline):  # type: ignore[no-untyped-def]
        seen.append(problem.K)
        res = real(problem, deadline)
        if problem.K < prob.K:
            return replace(res, success=False, message="told to")
        return res

    monkeypatch.setattr(driver, "_optimise", short_fails)
    res = optimise(prob)
    assert seen == [130, prob.K]
    assert res.success and res.held_from is None and res.runs >= 2


def test_a_short_rest_or_a_model_that_drifts_is_not_held() -> None:
    assert held_problem(_problem(rest=HOLD_MIN_TAIL - 20)) is None
    prob = _problem()
    assert holds_still(prob)
    di = DoubleIntegrator(start=(1.0, 1.0), v=(-1.0, 1.0), a=(-1.0, 1.0))
    assert not holds_still(replace(prob, robot=di, R=di.default_R, Q=di.default_Q))
