"""Tests for stlctl.optimise.pieces: problem (22) piece by piece between a plan's long holds."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import pytest
from shapely.geometry import box

from stlctl.corridor import PairConstraints
from stlctl.optimise import OptimiseProblem, optimise
from stlctl.optimise.pieces import (
    BARRIER_TOL_FACTOR,
    HOLD_BOX,
    MIN_HOLD,
    holds,
    margin_steps,
    optimise_pieces,
    optimise_window,
    piece_problem,
    rests,
    tuned,
)
from stlctl.robots.double_integrator import DoubleIntegrator
from stlctl.robots.unicycle import Unicycle
from stlctl.team.separation import stack

from .test_optimise import assert_valid, polyline, problem

WS = box(0, 0, 6, 2)


def waits(drive: int = 30, hold: int = 100, end: int = 60) -> np.ndarray:
    """(1, 1) -> (3, 1) in ``drive`` steps, held ``hold`` steps, -> (5, 1), held ``end``."""
    a = polyline([(1, 1), (3, 1)], drive)
    b = polyline([(3, 1), (5, 1)], drive)
    return np.vstack([a, np.repeat(a[-1:], hold, axis=0), b[1:], np.repeat(b[-1:], end, axis=0)])


def rows_at(k: int, A: tuple[float, float], b: float) -> PairConstraints:
    """One extra row ``A @ p_k <= b``."""
    return PairConstraints(
        k=np.array([k]),
        labels=("extra",),
        rows_k=np.array([k]),
        rows_A=np.array([A], dtype=float),
        rows_b=np.array([b], dtype=float),
        rows_pair=np.array([0]),
    )


def test_holds_are_long_runs_of_equal_waypoints_less_the_margins() -> None:
    P = waits()
    K = len(P) - 1
    m = 10
    # the first hold is steps 30..130, the last 160..K
    assert holds(P, m) == [(30 + m, 130 - m), (160 + m, K)]
    assert MIN_HOLD == 20
    assert holds(P, 38) == [(68, 92), (198, K)]
    assert holds(P, 42) == []  # 16 and 18 steps held: not worth a cut
    assert holds(polyline([(1, 1), (5, 1)], 80), m) == []


def test_rests_and_margins() -> None:
    uni = Unicycle((1.0, 1.0, 0.0), (-1.0, 1.0), (-1.5, 1.5))
    assert rests(uni)
    assert not rests(Unicycle((1.0, 1.0, 0.0), (0.1, 1.0), (-1.5, 1.5)))  # cannot stop
    assert not rests(DoubleIntegrator((1.0, 1.0, 0.0, 0.0)))  # zero input keeps it moving
    # a quarter-turn at 1.5 rad/s plus a second, at tau = 0.1
    assert margin_steps(uni, 0.1) == math.ceil((0.5 * math.pi / 1.5 + 1.0) / 0.1)
    fwd = Unicycle((1.0, 1.0, 0.0), (0.0, 1.0), (-1.5, 1.5))
    assert margin_steps(fwd, 0.1) == math.ceil((math.pi / 1.5 + 1.0) / 0.1)


def test_a_piece_carries_the_held_steps_rows_on_its_last_point() -> None:
    P = waits()
    prob = problem(P, None, WS)
    prob = dataclasses.replace(prob, pairs=stack([prob.pairs, rows_at(100, (1.0, 0.0), 2.995)]))
    sub = piece_problem(prob, 0, 50, prob.start, (50, 110))
    assert sub.K == 50 and np.array_equal(sub.start, prob.start)
    last = sub.pairs.rows_k == 50
    A, b = sub.pairs.rows_A[last], sub.pairs.rows_b[last]
    assert any(np.allclose(a, (1.0, 0.0)) and bb == 2.995 for a, bb in zip(A, b, strict=True))
    # the box round the hold point (3, 1)
    assert np.isclose(b[np.all(A == (1.0, 0.0), axis=1)].min(), 2.995)
    assert np.isclose(b[np.all(A == (-1.0, 0.0), axis=1)].min(), -3.0 + HOLD_BOX)


def test_pieces_solve_a_plan_with_waits_and_hold_still() -> None:
    P = waits()
    prob = problem(P, None, WS, start_heading=0.0)
    prob = dataclasses.replace(prob, pairs=stack([prob.pairs, rows_at(100, (1.0, 0.0), 2.995)]))
    res = optimise_pieces(prob)
    assert_valid(res, prob)
    assert res.runs == 2  # two pieces (the second ends held to K), no run of the whole
    m = margin_steps(prob.robot, prob.tau)
    (a, b), _ = holds(P, m)
    X = res.states
    assert np.all(X[a : b + 1] == X[a]) and np.all(res.controls[a:b] == 0.0)
    assert X[100, 0] <= 2.995 + 1e-9 and abs(X[a, 0] - 3.0) <= HOLD_BOX + 1e-9
    whole = optimise(prob)
    assert whole.success and whole.iterations > 0


def test_a_piece_that_fails_leaves_the_whole_problem() -> None:
    """A row at a held step the hold's box cannot keep: the piece is infeasible, the whole
    problem (the robot may leave the spot for that step) is solved instead."""
    P = waits()
    prob = problem(P, None, WS)
    prob = dataclasses.replace(prob, pairs=stack([prob.pairs, rows_at(80, (1.0, 0.0), 2.9)]))
    res = optimise_pieces(prob)
    assert_valid(res, prob)
    assert res.states[80, 0] <= 2.9 + 1e-6
    (a, b), _ = holds(P, margin_steps(prob.robot, prob.tau))
    assert a < 80 < b and np.ptp(res.states[a : b + 1, 0]) > HOLD_BOX  # not held: whole


def test_without_holds_or_rest_it_is_the_whole_problem() -> None:
    P = polyline([(1, 1), (5, 1)], 80)
    prob = problem(P, None, WS)
    res = optimise_pieces(prob)
    assert_valid(res, prob)
    assert res.runs == 1
    model = DoubleIntegrator((1.0, 1.0, 0.0, 0.0))
    held = problem(waits(), None, WS)
    di = OptimiseProblem(
        robot=model,
        tau=0.1,
        waypoints=waits(),
        corridor=held.corridor,
        pairs=held.pairs,
        Q=model.default_Q,
        R=model.default_R,
    )
    assert not rests(di.robot)
    out = optimise_pieces(di)
    assert out.success and out.runs == 1


def test_a_robot_that_reverses_slowly_turns_round_in_the_margin() -> None:
    """Reversing slower than it drives forward, a robot facing away from the next drive must
    turn round to keep Γ's speed (wide random seed 541: a quarter-turn's margin left a piece
    IPOPT called infeasible): the margin is a half-turn's."""
    slow_back = Unicycle((1.0, 1.0, 0.0), (-0.5, 1.0), (-0.6, 0.6))
    assert margin_steps(slow_back, 0.1) == math.ceil((math.pi / 0.6 + 1.0) / 0.1)
    full_back = Unicycle((1.0, 1.0, 0.0), (-1.0, 1.0), (-0.6, 0.6))
    assert margin_steps(full_back, 0.1) == math.ceil((0.5 * math.pi / 0.6 + 1.0) / 0.1)


def test_a_fixed_end_state_is_kept() -> None:
    P = polyline([(1, 1), (5, 1)], 80)
    prob = problem(P, None, WS, start_heading=0.0)
    head = piece_problem(prob, 0, 60, prob.start, None)
    end = np.array([4.0, 1.05, 0.3])
    assert head.end is None
    res = optimise(dataclasses.replace(head, end=end))
    assert res.success
    assert np.allclose(res.states[-1], end, atol=1e-6)


def test_a_window_solved_again_keeps_the_rest_and_joins() -> None:
    """A row added on a few steps of a solved trajectory: only the window around them is
    solved again, from its state at the window's start to its state at the window's end."""
    P = polyline([(1, 1), (5, 1)], 80)
    prob = problem(P, None, WS, start_heading=0.0)
    first = optimise(prob)
    assert first.success
    y = float(first.states[40, 1])
    extra = dataclasses.replace(prob, pairs=stack([prob.pairs, rows_at(40, (0.0, 1.0), y - 0.1)]))
    res = optimise_window(extra, first.states, first.controls, 25, 55)
    assert_valid(res, extra)
    assert res.states[40, 1] <= y - 0.1 + 1e-6
    assert np.array_equal(res.controls[:25], first.controls[:25])
    assert np.array_equal(res.controls[55:], first.controls[55:])
    assert np.allclose(res.states[55:], first.states[55:], atol=1e-6)
    # a row outside the window that the kept trajectory breaks: the window does not join
    far = dataclasses.replace(prob, pairs=stack([prob.pairs, rows_at(70, (0.0, 1.0), 0.5)]))
    bad = optimise_window(far, first.states, first.controls, 25, 55)
    assert not bad.success and "does not join" in bad.message


def test_team_problems_get_a_looser_barrier_tolerance_unless_the_mission_sets_one() -> None:
    prob = problem(polyline([(1, 1), (5, 1)], 80), None, WS)
    assert tuned(prob).ipopt_options["barrier_tol_factor"] == BARRIER_TOL_FACTOR
    own = dataclasses.replace(prob, ipopt_options={"ipopt.barrier_tol_factor": 5.0})
    assert tuned(own).ipopt_options == {"ipopt.barrier_tol_factor": 5.0}


def test_settled_pieces_tell_the_solver_and_the_whole_problem_does_not(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """With ``settle`` every piece is a problem whose solver may stop once its cost settles
    (IPOPT: SETTLE_ACCEPTABLE on its run from Γ); the joined answer is checked whole; the
    whole problem and a plain call never settle."""
    import stlctl.optimise.ipopt as ipopt_mod

    seen: list[tuple[int, bool, dict[str, Any]]] = []
    real = ipopt_mod.run_ipopt

    def spy(problem: OptimiseProblem, *a: Any, **kw: Any) -> Any:
        seen.append((problem.K, problem.settle, dict(kw.get("overrides") or {})))
        return real(problem, *a, **kw)

    monkeypatch.setattr(ipopt_mod, "run_ipopt", spy)
    P = waits()
    prob = problem(P, None, WS, start_heading=0.0)
    res = optimise_pieces(prob, settle=True)
    assert_valid(res, prob)
    assert len(seen) == 2 and all(s for _, s, _ in seen)
    for _, _, over in seen:
        for key, value in ipopt_mod.SETTLE_ACCEPTABLE.items():
            assert over[f"ipopt.{key}"] == value
    seen.clear()
    assert_valid(optimise_pieces(prob), prob)
    assert seen and not any(s for _, s, _ in seen)
    assert all("ipopt.acceptable_obj_change_tol" not in over for _, _, over in seen)
    # the user's own acceptable options win
    mine = dataclasses.replace(prob, ipopt_options={"acceptable_iter": 7})
    seen.clear()
    optimise_pieces(mine, settle=True)
    assert all(over.get("ipopt.acceptable_iter") is None for _, _, over in seen)


def test_a_settled_piece_that_fails_is_solved_in_full_before_the_whole(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A settled piece whose answer fails (wide random seed 77: its re-simulation broke a
    row) is solved once more unsettled; the pieces' answer stands, no run of the whole."""
    import stlctl.optimise.pieces as pieces_mod
    from stlctl.optimise.status import SolveStatus

    real = pieces_mod.optimise
    seen: list[tuple[int, bool]] = []

    def settled_fails(problem: OptimiseProblem, deadline: Any = None) -> Any:
        seen.append((problem.K, problem.settle))
        res = real(problem, deadline)
        if problem.settle:
            return dataclasses.replace(res, success=False, status=SolveStatus.FAILED)
        return res

    monkeypatch.setattr(pieces_mod, "optimise", settled_fails)
    P = waits()
    prob = problem(P, None, WS, start_heading=0.0)
    res = optimise_pieces(prob, settle=True)
    assert_valid(res, prob)
    assert prob.K not in [k for k, _ in seen]  # never the whole problem
    assert [s for _, s in seen] == [True, False, True, False]
    assert res.runs == 4
