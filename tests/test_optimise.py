"""Tests for stlctl.optimise: problem (22) on small synthetic problems (K <= 200)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import shapely
from shapely.geometry import box

from stlctl.corridor import build_corridor, pair_constraints
from stlctl.errors import MissionError
from stlctl.geometry import Shape
from stlctl.optimise import (
    OptimiseProblem,
    OptimiseResult,
    SolveStatus,
    coarse_grid,
    coarse_rows,
    cost_22a,
    linear_rows,
    optimise,
    refine,
    simulate,
    split_rows,
    warm_start,
)
from stlctl.optimise.warm import MIN_WAIT, spread_waits
from stlctl.robots.unicycle import Unicycle, residual
from stlctl.stitch import SatisfactionPair
from stlctl.stl.ast import Atom

MARGIN = 0.05
V = (-4.0, 4.0)
W = (-math.pi / 3, math.pi / 3)


def polyline(points: list[tuple[float, float]], n: int) -> np.ndarray:
    pts = np.asarray(points, dtype=float)
    s = np.r_[0.0, np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]
    t = np.linspace(0.0, s[-1], n + 1)
    return np.c_[np.interp(t, s, pts[:, 0]), np.interp(t, s, pts[:, 1])]


def problem(P, obstacles, ws, pairs=(), start_heading=0.0, tau=0.1, **kw) -> OptimiseProblem:
    cor = build_corridor(P, obstacles, ws)
    pc = pair_constraints(list(pairs), P, ws, MARGIN)
    return OptimiseProblem(
        robot=Unicycle((P[0, 0], P[0, 1], start_heading), V, W),
        tau=tau,
        waypoints=P,
        corridor=cor,
        pairs=pc,
        **kw,
    )


def assert_valid(res: OptimiseResult, prob: OptimiseProblem) -> None:
    """A solved result: follows eq. (23) exactly, respects bounds, corridor and pairs."""
    K = prob.K
    assert res.success, res.message
    assert res.status == SolveStatus.CONVERGED
    assert res.states.shape == (K + 1, 3) and res.controls.shape == (K, 2)
    assert np.array_equal(res.states, simulate(prob.start, res.controls, prob.tau))
    assert np.abs(residual(res.states, res.controls, prob.tau)).max() <= 1e-12
    assert np.array_equal(res.states[0], prob.start)
    v, w = res.controls.T
    assert v.min() >= V[0] and v.max() <= V[1] and w.min() >= W[0] and w.max() <= W[1]
    assert prob.corridor.violation(res.states[:, :2]) <= 1e-5
    assert prob.pairs.violation(res.states[:, :2]) <= 1e-5
    assert res.violation <= 1e-5
    assert res.cost == pytest.approx(cost_22a(res.states, res.controls, prob.Q, prob.R))
    assert res.iterations > 0 and res.seconds >= res.solve_seconds > 0


def test_straight_run_in_a_free_box() -> None:
    ws = box(0, 0, 6, 2)
    P = polyline([(1, 1), (4, 1)], 40)
    prob = problem(P, None, ws)
    res = optimise(prob)
    assert_valid(res, prob)
    # the cheapest way is straight along y = 1 with a steady speed
    assert np.abs(res.states[:, 1] - 1.0).max() < 1e-3
    assert np.abs(res.states[:, 2]).max() < 1e-3


def test_detour_around_an_obstacle_with_pairs() -> None:
    ws = box(0, 0, 6, 4)
    raw = Shape.make_box(2.5, 0, 3.5, 2.5)
    grown = raw.outer(MARGIN)
    P = polyline([(0.5, 0.5), (1.5, 3.2), (4.5, 3.2), (4.5, 1.0)], 120)
    assert not shapely.intersects(grown, shapely.linestrings(P))
    goal = box(4.0, 0.5, 5.0, 1.5)
    via = box(*(P[60] - 0.3), *(P[60] + 0.3))
    pairs = [SatisfactionPair(60, Atom("via"), via), SatisfactionPair(120, Atom("goal"), goal)]
    prob = problem(P, grown, ws, pairs, start_heading=math.pi / 2)
    assert prob.pairs.problems == ()
    res = optimise(prob)
    assert_valid(res, prob)
    xy = res.states[:, :2]
    d = raw.segment_distance(xy[:-1], xy[1:])
    assert d.min() >= MARGIN - 1e-5  # whole segments clear of the obstacle (decision 3)
    assert shapely.contains_xy(shapely.buffer(goal, -MARGIN + 1e-5), *xy[120])
    assert shapely.contains_xy(shapely.buffer(via, -MARGIN + 1e-5), *xy[60])
    assert shapely.contains_xy(ws, xy[:, 0], xy[:, 1]).all()


def test_infeasible_pair_far_away_at_k1_in_the_same_cell() -> None:
    ws = box(0, 0, 10, 10)
    P = polyline([(1, 1), (2, 1)], 20)
    far = box(8, 8, 9, 9)
    fake = P.copy()
    fake[1] = (8.5, 8.5)  # rows are built where Γ(1) would be inside the far region
    pc = pair_constraints([SatisfactionPair(1, Atom("far"), far)], fake, ws, MARGIN)
    cor = build_corridor(P, None, ws, max_half_size=20.0)  # one cell holds both
    prob = OptimiseProblem(
        robot=Unicycle((1.0, 1.0, 0.0), V, W),
        tau=0.1,
        waypoints=P,
        corridor=cor,
        pairs=pc,
        max_iter=200,
    )
    res = optimise(prob)
    assert not res.success
    assert res.status != SolveStatus.CONVERGED
    assert "IPOPT ended with" in res.message
    assert res.states.shape == (21, 3) and res.controls.shape == (20, 2)


def test_infeasible_pair_outside_its_cell_is_caught_before_ipopt() -> None:
    ws = box(0, 0, 10, 10)
    P = polyline([(1, 1), (2, 1)], 20)
    fake = P.copy()
    fake[1] = (8.5, 8.5)
    pc = pair_constraints([SatisfactionPair(1, Atom("far"), box(8, 8, 9, 9))], fake, ws, MARGIN)
    cor = build_corridor(P, None, ws, max_half_size=1.0)
    prob = OptimiseProblem(Unicycle((1.0, 1.0, 0.0), V, W), 0.1, P, cor, pc)
    res = optimise(prob)
    assert not res.success and res.status == SolveStatus.INFEASIBLE
    assert "step 1" in res.message and res.iterations == 0


def test_unmet_start_pair_fails() -> None:
    ws = box(0, 0, 6, 2)
    P = polyline([(1, 1), (4, 1)], 30)
    fake = P.copy()
    fake[0] = (5.5, 1.0)
    pc = pair_constraints([SatisfactionPair(0, Atom("g"), box(5, 0.5, 6, 1.5))], fake, ws, 0)
    cor = build_corridor(P, None, ws)
    prob = OptimiseProblem(Unicycle((1.0, 1.0, 0.0), V, W), 0.1, P, cor, pc)
    res = optimise(prob)
    assert not res.success and res.violation > 1.0


def test_solver_failure_is_a_status() -> None:
    ws = box(0, 0, 6, 2)
    P = polyline([(1, 1), (4, 1)], 40)
    res = optimise(problem(P, None, ws, ipopt_options={"max_iter": 1}))
    assert not res.success and res.status == SolveStatus.FAILED
    assert res.return_status == "Maximum_Iterations_Exceeded"  # IPOPT's word, for the report
    assert "Maximum_Iterations_Exceeded" in res.message


def test_bad_ipopt_option_is_a_mission_error() -> None:
    ws = box(0, 0, 6, 2)
    P = polyline([(1, 1), (2, 1)], 10)
    with pytest.raises(MissionError, match=r"optimizer\.ipopt.*no_such_option"):
        optimise(problem(P, None, ws, ipopt_options={"no_such_option": 1}))
    with pytest.raises(MissionError, match=r"optimizer\.ipopt"):
        optimise(problem(P, None, ws, ipopt_options={"linear_solver": "no_such_solver"}))


def test_warm_start_headings_and_speeds() -> None:
    ang = np.linspace(0, 4 * math.pi, 81)  # twice round a circle of radius 1
    P = np.c_[np.cos(ang), np.sin(ang)] + 3.0
    P = np.vstack([P[:10], P[9:10], P[10:]])  # a zero-length step at k = 9
    prob = OptimiseProblem(
        robot=Unicycle((P[0, 0], P[0, 1], 1.5), v=(0.0, 1.0), omega=(-2.0, 2.0)),
        tau=0.1,
        waypoints=P,
        corridor=build_corridor(P, None, box(0, 0, 6, 6)),
        pairs=pair_constraints([], P, box(0, 0, 6, 6), MARGIN),
    )
    X, U = warm_start(prob)
    assert X.shape == (len(P), 3) and U.shape == (len(P) - 1, 2)
    assert X[0, 2] == 1.5 and np.array_equal(X[1:, :2], P[1:])
    assert X[-1, 2] > 4 * math.pi  # unwrapped: it keeps turning
    assert X[9, 2] == X[8, 2]  # heading carried over the zero-length segment 9
    assert np.all(np.diff(X[1:, 2]) >= -1e-12)
    assert U[:, 0].min() >= 0.0 and U[:, 0].max() <= 1.0
    assert np.abs(U[:, 1]).max() <= 2.0


def _wait_then_drive(wait_steps: int, back: bool = True) -> np.ndarray:
    """East at 0.3 m/s for 10 steps, a stand of ``wait_steps``, then 20 steps back west
    (``back``) or on east."""
    go = [np.array([1.0 + 0.03 * i, 1.0]) for i in range(11)]
    stand = [go[-1]] * wait_steps
    sign = -1.0 if back else 1.0
    on = [go[-1] + [sign * 0.03 * i, 0.0] for i in range(1, 21)]
    return np.array(go + stand + on)


def test_spread_waits_drives_slowly_through_a_wait() -> None:
    n = int(MIN_WAIT / 0.1) + 10
    P = _wait_then_drive(n)
    prob = problem(P, None, box(0, 0, 6, 2))
    S = spread_waits(prob)
    a, c = 10, 10 + n + 20  # the stand's first step and the drive's last
    assert np.array_equal(S[: a + 1], P[: a + 1]) and np.array_equal(S[c:], P[c:])
    steps = np.hypot(*np.diff(S[a : c + 1], axis=0).T)
    assert steps == pytest.approx(np.full(n + 20, 0.6 / (n + 20)))  # one slow speed
    assert np.abs(S[:, 1] - 1.0).max() == 0.0  # along the same polyline
    X, _ = warm_start(prob)
    assert np.array_equal(X[1:, :2], S[1:])
    res = optimise(prob)
    assert_valid(res, prob)


def test_spread_waits_keeps_short_stands_straight_drives_and_the_rows_needs() -> None:
    ws = box(0, 0, 6, 2)
    short = _wait_then_drive(int(MIN_WAIT / 0.1) - 2)  # a turn in place, not a wait
    assert np.array_equal(spread_waits(problem(short, None, ws)), short)
    n = int(MIN_WAIT / 0.1) + 10
    on = _wait_then_drive(n, back=False)  # a wait before driving straight on
    assert np.array_equal(spread_waits(problem(on, None, ws)), on)
    P = _wait_then_drive(n)
    stay = box(1.2, 0.8, 1.4, 1.2)  # a G stay over the stand: its pairs pin the wait
    pairs = [SatisfactionPair(k, Atom("stay"), stay) for k in range(11, 11 + n)]
    assert np.array_equal(spread_waits(problem(P, None, ws, pairs)), P)


def test_split_rows_turns_boxes_into_bounds() -> None:
    ws = box(0, 0, 6, 2)
    P = polyline([(1, 1), (4, 1)], 10)
    goal = box(3.5, 0.5, 4.5, 1.5)
    prob = problem(P, None, ws, [SatisfactionPair(10, Atom("g"), goal)])
    split = split_rows(linear_rows(prob), prob.K)
    assert len(split.j) == 0
    assert split.lo[10, 0] == pytest.approx(3.55) and split.hi[10, 0] == pytest.approx(4.45)
    assert np.isinf(split.lo[0]).all()  # p_0 is fixed, not bounded
    assert (split.lo[1:] <= P[1:] + 1e-9).all() and (P[1:] <= split.hi[1:] + 1e-9).all()


def test_for_mission_takes_robot_and_optimizer_options() -> None:
    from stlctl.mission import Mission, OptimizerOptions, Robot
    from stlctl.stl.ast import Const

    mission = Mission(
        name="m",
        workspace=Shape.make_box(0, 0, 6, 2),
        tau=0.1,
        robot=Robot(start=(1.0, 1.0, 0.3), v=(-1.0, 2.0), omega=(-0.5, 0.5)),
        obstacles=(),
        regions={},
        spec="true",
        formula=Const(True),
        optimizer=OptimizerOptions(Q=(2.0, 3.0), R=(4.0, 5.0, 6.0), max_iter=77, ipopt={"a": 1}),
    )
    P = polyline([(1, 1), (2, 1)], 10)
    gamma = np.c_[np.arange(11) * 0.1, P]  # rows [t, x, y] as GlobalPlan.waypoints
    ws = mission.workspace.geom
    prob = OptimiseProblem.for_mission(
        mission, gamma, build_corridor(P, None, ws), pair_constraints([], P, ws, MARGIN)
    )
    assert np.array_equal(prob.waypoints, P) and np.array_equal(prob.start, [1.0, 1.0, 0.3])
    assert prob.robot.v == (-1.0, 2.0) and prob.robot.omega == (-0.5, 0.5)
    assert prob.Q == (2.0, 3.0) and prob.R == (4.0, 5.0, 6.0) and prob.max_iter == 77
    assert prob.ipopt_options == {"a": 1} and prob.tau == 0.1
    assert prob.robot == Unicycle((1.0, 1.0, 0.3), v=(-1.0, 2.0), omega=(-0.5, 0.5))


def test_build_takes_the_values_it_needs_without_a_mission() -> None:
    from types import SimpleNamespace

    ipopt = {"print_level": 0}
    options = SimpleNamespace(Q=(2, 3), R=(4, 5, 6), max_iter=77, tol=1e-7, ipopt=ipopt)
    robot = Unicycle((1.0, 1.0, 0.3), v=(-1.0, 2.0), omega=(-0.5, 0.5), radius=0.2)
    P = polyline([(1, 1), (2, 1)], 10)
    ws = box(0, 0, 6, 2)
    cor, pc = build_corridor(P, None, ws), pair_constraints([], P, ws, MARGIN)
    prob = OptimiseProblem.build(robot, 0.1, options, P, cor, pc)
    assert prob.robot is robot and prob.K == 10 and np.array_equal(prob.waypoints, P)
    assert prob.Q == (2.0, 3.0) and prob.R == (4.0, 5.0, 6.0)
    assert prob.max_iter == 77 and prob.tol == 1e-7 and prob.ipopt_options == {"print_level": 0}
    options.ipopt["b"] = 2  # the problem holds its own copy
    assert prob.ipopt_options == {"print_level": 0}
    assert_valid(optimise(prob), prob)


def test_reverse_warm_start_drives_backwards_through_a_u_turn() -> None:
    P = polyline([(1, 1), (3, 1), (1, 1)], 40)
    ws = box(0, 0.6, 6, 1.4)
    far_end = SatisfactionPair(20, Atom("end"), box(2.6, 0.6, 3.4, 1.4))
    prob = problem(P, None, ws, [far_end])
    X, U = warm_start(prob, reverse=True)
    assert np.abs(X[:, 2]).max() < 1e-9  # facing +x all along
    assert (U[:19, 0] > 0).all() and (U[21:, 0] < 0).all()
    Xf, Uf = warm_start(prob)
    assert Xf[-1, 2] == pytest.approx(math.pi) and (Uf[:, 0] >= 0).all()
    forward_only = dataclasses.replace(
        prob, robot=dataclasses.replace(prob.robot, v=(0.0, 4.0))
    )  # no reversing allowed
    Xo, Uo = warm_start(forward_only, reverse=True)
    assert (Uo[:, 0] >= 0).all() and Xo[-1, 2] == pytest.approx(math.pi)
    res = optimise(prob)
    assert_valid(res, prob)
    assert res.states[20, 0] >= 2.65 - 1e-6  # it did go out to the far end


# --------------------------------------------------------------------- coarse-to-fine start
def test_coarse_grid_ends_on_the_last_step() -> None:
    assert coarse_grid(20, 10).tolist() == [0, 10, 20]
    assert coarse_grid(25, 10).tolist() == [0, 10, 20, 25]
    assert coarse_grid(3, 1).tolist() == [0, 1, 2, 3]


def test_coarse_rows_are_the_fine_rows_on_the_refined_points() -> None:
    """On any coarse positions, the coarse rows hold exactly when every fine pair row holds on
    the interpolated positions and every fine corridor row on the coarse points."""
    ws = box(0, 0, 6, 2)
    P = polyline([(1, 1), (4, 1)], 40)
    stay = box(1.5, 0.5, 3.0, 1.5)
    pairs = [SatisfactionPair(k, Atom("stay"), stay) for k in range(8, 19)]  # a G sub-task
    disc = Shape.make_circle(*P[33], 0.4).geom  # general rows
    pairs.append(SatisfactionPair(33, Atom("end"), disc))
    prob = problem(P, None, ws, pairs)
    grid = coarse_grid(prob.K, 10)
    (j, A, b), (j2, A2) = coarse_rows(prob, grid)
    fj, fA, fb = linear_rows(prob)
    n_cor = len(fj) - len(prob.pairs.rows_k)
    on_grid = np.isin(fj[:n_cor], grid)
    at = {int(k): i for i, k in enumerate(grid)}
    assert len({(*r,) for r in np.c_[j, A, j2, A2, b]}) == len(j)  # no row twice
    # the G rows: two-point rows only where a coarse step is not pinned at both ends
    two = np.any(A2 != 0, axis=1)
    assert set(zip(j[two].tolist(), j2[two].tolist(), strict=True)) == {(0, 1), (1, 2), (3, 4)}
    rng = np.random.default_rng(0)
    for _ in range(50):
        Pc = P[grid] + rng.normal(scale=0.3, size=(len(grid), 2))
        coarse = np.max(np.einsum("ij,ij->i", A, Pc[j]) + np.einsum("ij,ij->i", A2, Pc[j2]) - b)
        Xf, _ = refine(grid, np.c_[Pc, np.zeros(len(grid))], np.zeros((len(grid) - 1, 2)), 40)
        pj, pA, pb = fj[n_cor:], fA[n_cor:], fb[n_cor:]
        fine_pairs = np.max(np.einsum("ij,ij->i", pA, Xf[pj, :2]) - pb)
        cj = np.array([at[int(k)] for k in fj[:n_cor][on_grid]])
        cor = np.max(np.einsum("ij,ij->i", fA[:n_cor][on_grid], Pc[cj]) - fb[:n_cor][on_grid])
        assert coarse == pytest.approx(max(fine_pairs, cor), abs=1e-12)


def test_refine_reproduces_linear_motion() -> None:
    grid = coarse_grid(25, 10)
    t = grid.astype(float)
    X = np.c_[0.1 * t, 2.0 - 0.05 * t, 0.01 * t]
    U = np.c_[np.full(3, 1.5), np.full(3, 0.2)]
    Xf, Uf = refine(grid, X, U, 25)
    k = np.arange(26.0)
    assert np.allclose(Xf, np.c_[0.1 * k, 2.0 - 0.05 * k, 0.01 * k])
    assert Uf.shape == (25, 2) and np.allclose(Uf, [1.5, 0.2])
