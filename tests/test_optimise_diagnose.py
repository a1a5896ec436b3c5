"""The worst-violated constraint of problem (22), named in words (issue 15 point 5)."""

from __future__ import annotations

import numpy as np
from shapely.geometry import box

from stlctl.corridor import build_corridor, pair_constraints
from stlctl.optimise import OptimiseProblem, SolveStatus, optimise, simulate
from stlctl.optimise.diagnose import worst_violation
from stlctl.robots.unicycle import Unicycle
from stlctl.stitch import SatisfactionPair
from stlctl.stl.ast import Atom

V = (-4.0, 4.0)
W = (-1.0, 1.0)


def far_pair_problem() -> OptimiseProblem:
    """Γ runs 1 m along y = 1, but a pair wants step 1 in a box 10 m away: infeasible."""
    ws = box(0, 0, 10, 10)
    P = np.c_[np.linspace(1, 2, 21), np.ones(21)]
    fake = P.copy()
    fake[1] = (8.5, 8.5)  # rows built as if Γ(1) were inside the far region
    pc = pair_constraints([SatisfactionPair(1, Atom("far"), box(8, 8, 9, 9))], fake, ws, 0.05)
    cor = build_corridor(P, None, ws, max_half_size=20.0)
    robot = Unicycle((1.0, 1.0, 0.0), V, W)
    return OptimiseProblem(robot, 0.1, P, cor, pc, max_iter=200)


def test_a_broken_pair_row_is_named_with_its_region_and_step() -> None:
    prob = far_pair_problem()
    U = np.zeros((prob.K, 2))
    X = simulate(prob.start, U, prob.tau)  # the model holds; the robot stays at the start
    v = worst_violation(prob, X, U)
    assert v is not None
    assert v.k == 1 and "R(far)" in v.what and v.unit == "m"
    # the robot at (1, 1) is 7 m left of x >= 8 + margin, the worst row of the box
    assert 6.9 < v.amount < 7.2
    assert str(v).startswith("at step k = 1 (t = 0.1 s) the satisfaction pair p_k in R(far)")


def test_a_broken_model_step_names_the_row_that_pins_the_robot() -> None:
    prob = far_pair_problem()
    U = np.zeros((prob.K, 2))
    X = simulate(prob.start, U, prob.tau)
    X[1, :2] = (8.5, 8.5)  # the pair holds, but the robot jumped there: eq. (23) breaks
    v = worst_violation(prob, X, U)
    assert v is not None and v.k == 0 and "unicycle model" in v.what
    assert "R(far)" in v.pinned_by
    assert v.amount > 9.0


def test_a_feasible_iterate_has_no_violation() -> None:
    prob = far_pair_problem()
    P = prob.waypoints
    U = np.c_[np.full(prob.K, 0.5), np.zeros(prob.K)]
    X = simulate(prob.start, U, prob.tau)
    nopairs = pair_constraints([], P, box(0, 0, 10, 10), 0.05)
    free = OptimiseProblem(prob.robot, prob.tau, P, prob.corridor, nopairs)
    assert worst_violation(free, X, U) is None
    U[3, 1] = 2.0  # the turn rate bound is 1 rad/s
    v = worst_violation(free, simulate(prob.start, U, prob.tau), U)
    assert v is not None and v.what == "the turn-rate bound" and v.k == 3
    assert abs(v.amount - 1.0) < 1e-12 and v.unit == "rad/s"


def test_ipopt_infeasible_names_the_constraint_in_its_message() -> None:
    res = optimise(far_pair_problem())
    assert not res.success
    assert res.status != SolveStatus.CONVERGED
    assert "; at its last iterate at step k = " in res.message
    assert "R(far)" in res.message
