"""Forward-only and slow-turning robots (issue 22): plans that leave time to turn in place.

A robot that cannot reverse (``v: [0, v_max]``), or that turns slowly and cannot reverse at
the planner's cap, must turn towards every edge of a plan before it drives it, from its start
heading on; plans that do not leave that time are ones IPOPT cannot follow.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from stlctl.check import check_trajectory
from stlctl.mission import load_mission_file
from stlctl.planner import planning_space as _planning_space
from stlctl.planner.rrt import turned
from stlctl.planner.space import PlanningSpace

MISSIONS = Path(__file__).resolve().parents[1] / "missions"

# the witness's waypoints (stop-and-turn, forward only) for each new mission
WITNESSES = {
    "forward-only-30": [(1.8, 0.8), (3.0, 2.5), (7.0, 2.5), (10.0, 1.5), (8.5, 4.0), (10.0, 6.5),
                        (6.0, 5.5), (2.0, 6.5)],
    "slow-turning-30": [(3.5, 5.5), (7.5, 4.0), (10.5, 1.3), (9.0, 4.5), (10.5, 6.7),
                        (5.5, 6.0), (3.0, 4.0), (1.0, 4.0)],
}  # fmt: skip


def _stop_and_turn(
    start: tuple[float, float, float],
    waypoints: list[tuple[float, float]],
    v_max: float,
    omega: float,
    tau: float,
    k: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Eq. (23) driven forward only: at each waypoint turn on the spot at 0.8 omega, then
    drive straight to it at 0.5 v_max; then stand still up to step ``k``."""
    s = np.array(start, dtype=float)
    states, controls = [s.copy()], []

    def step(v: float, w: float) -> None:
        nonlocal s
        s = s + tau * np.array([v * math.cos(s[2]), v * math.sin(s[2]), w])
        states.append(s.copy())
        controls.append((v, w))

    for wx, wy in waypoints:
        want = math.atan2(wy - s[1], wx - s[0])
        while abs(d := math.remainder(want - s[2], 2 * math.pi)) > 1e-9:
            step(0.0, float(np.clip(d / tau, -0.8 * omega, 0.8 * omega)))
        while (dist := math.hypot(wx - s[0], wy - s[1])) > 1e-9:
            step(min(0.5 * v_max, dist / tau), 0.0)
    assert len(controls) <= k, f"the witness needs {len(controls)} steps, the mission has {k}"
    while len(controls) < k:
        step(0.0, 0.0)
    return np.array(states), np.array(controls)


def planning_space(m) -> PlanningSpace:  # type: ignore[no-untyped-def]
    """The space as the pipeline plans in it (turn time at corners, TURN_TIME_ALWAYS)."""
    space = _planning_space(m)
    return space.with_cap(space.v_cap, turn_time=True)


@pytest.mark.parametrize("stem", sorted(WITNESSES))
def test_new_missions_are_feasible_for_a_forward_only_witness(stem: str) -> None:
    """`check` accepts a stop-and-turn witness that never reverses (inputs, eq. 23, start)."""
    m = load_mission_file(MISSIONS / f"{stem}.yaml")
    assert len(m.obstacles) == 30
    states, controls = _stop_and_turn(
        m.robot.start, WITNESSES[stem], m.robot.v[1], m.robot.omega[1], m.tau, m.K
    )
    assert (controls[:, 0] >= 0).all()
    r = check_trajectory(m, m.tau * np.arange(m.K + 1), states, controls)
    assert r.satisfied, r.reasons


def test_which_robots_turn_in_place_before_every_edge() -> None:
    m = load_mission_file(MISSIONS / "forward-only-30.yaml")
    space = planning_space(m)
    assert space.steer_turns  # v_min = 0, 0.5 rad/s
    assert not planning_space(replace_robot(m, omega=(-1.9, 1.9))).steer_turns  # turns fast
    slow = planning_space(load_mission_file(MISSIONS / "slow-turning-30.yaml"))
    assert slow.steer_turns  # 0.4 rad/s, reverses at 0.2 < the cap 0.3 m/s
    turtle = planning_space(replace_robot(m, v=(-0.26, 0.5), omega=(-1.5, 1.5)))
    assert not turtle.steer_turns  # turns fast enough to round corners
    fast_back = planning_space(replace_robot(m, v=(-0.5, 0.5), omega=(-0.9, 0.9)))
    assert not fast_back.steer_turns  # reverses at the cap: a half-turn is driving backwards
    # ... but below 0.7 rad/s even a quarter turn takes too long to round (wide seed 223)
    slow_back = planning_space(replace_robot(m, v=(-0.5, 0.5), omega=(-0.4, 0.4)))
    assert slow_back.steer_turns
    assert not space.with_cap(space.v_cap, turn_time=False).steer_turns


def replace_robot(m, **kw):  # type: ignore[no-untyped-def]
    from dataclasses import replace

    return replace(m, robot=replace(m.robot, **kw))


def test_turned_holds_to_turn_from_the_start_heading_and_at_each_corner() -> None:
    """0.5 rad/s at tau 0.2: 0.1 rad a step; the start faces west (pi), the first edge goes
    east (a half-turn, 32 steps), the second north (a quarter turn, 16 steps); each edge is
    1.2 m, 20 steps at the cap of 0.3 m/s."""
    m = load_mission_file(MISSIONS / "forward-only-30.yaml")
    space = planning_space(m)
    root = (np.array(m.robot.start[:2]), 0)
    a, b = np.array([2.0, 0.8]), np.array([2.0, 2.0])
    path = [(a, 10), (b, 20)]  # the tree's times: too fast for the turns
    out = turned(space, root, path, [], m.robot.start[2], 0, 200)
    assert out is not None
    assert [k for _, k in out] == [32, 52, 68, 88]
    assert np.allclose(out[0][0], root[0]) and np.allclose(out[2][0], a)
    assert turned(space, root, path, [], m.robot.start[2], 0, 87) is None  # arrives at 88
    # unknown heading at the root: no turn there, the corner still turns; held to k_early
    out = turned(space, root, path, [], math.nan, 100, 200)
    assert out is not None and [k for _, k in out] == [20, 36, 56, 100]


def _moves(P: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) step of each straight run of moving steps of a plan."""
    d = np.diff(P, axis=0)
    moving = np.hypot(d[:, 0], d[:, 1]) > 1e-9
    runs: list[tuple[int, int]] = []
    for k in np.flatnonzero(moving):
        ang = math.atan2(d[k, 1], d[k, 0])
        if runs and runs[-1][1] == k - 1:
            a0 = math.atan2(d[k - 1, 1], d[k - 1, 0])
            if abs(math.remainder(ang - a0, 2 * math.pi)) < 1e-6:
                runs[-1] = (runs[-1][0], k)
                continue
        runs.append((k, k))
    return runs


@pytest.mark.parametrize("seed", [0, 1])
def test_forward_only_plans_hold_long_enough_to_turn_before_each_edge(seed: int) -> None:
    """Every straight run of the plan starts after a hold at least as long as turning there
    takes at omega_max, from the heading of the run before (the start heading first)."""
    from stlctl.pipeline import solve

    m = load_mission_file(MISSIONS / "forward-only-30.yaml")
    res = solve(m, seed=seed, stop_after="stitch")
    assert res.plan is not None
    P = res.plan.positions
    d = np.diff(P, axis=0)
    w = m.robot.omega[1] * m.tau
    heading, end = m.robot.start[2], 0
    runs = _moves(P)
    assert len(runs) >= 3
    for first, last in runs:
        ang = math.atan2(d[first, 1], d[first, 0])
        need = math.ceil(abs(math.remainder(ang - heading, 2 * math.pi)) / w - 1e-6)
        assert first - end >= need - 1, (first, end, need)
        heading, end = ang, last + 1


def test_warm_start_reverses_only_where_the_robot_can_reverse_that_fast() -> None:
    """A plan that doubles back at 0.3 m/s: a robot reversing at 0.2 m/s is warm-started
    forward (a half-turn), one reversing at 0.5 m/s backwards (heading kept)."""
    from stlctl.robots.unicycle import Unicycle, warm_start

    P = np.array([[0.0, 0.0], [0.03, 0.0], [0.06, 0.0], [0.03, 0.0], [0.0, 0.0]])
    slow = Unicycle((0.0, 0.0, 0.0), v=(-0.2, 0.5), omega=(-0.4, 0.4))
    X, U = warm_start(slow, P, 0.1, reverse=True)
    assert abs(abs(X[3, 2]) - math.pi) < 1e-9 and (U[:, 0] >= 0).all()
    fast = Unicycle((0.0, 0.0, 0.0), v=(-0.5, 0.5), omega=(-0.4, 0.4))
    X, U = warm_start(fast, P, 0.1, reverse=True)
    assert abs(X[3, 2]) < 1e-9 and U[2, 0] < 0


def test_the_committed_witness_is_accepted_by_check() -> None:
    """tests/data/issue22/forward-only-30.csv: ``stlctl check`` accepts it, and it never
    drives backwards (each step's displacement is along the heading)."""
    from tests.cli_checks import assert_witness_accepted
    from tests.data.issue22.witness import HERE, forward_only_30

    witness = HERE / "forward-only-30.csv"
    assert_witness_accepted(witness, MISSIONS / "forward-only-30.yaml", forward_only_30())
    rows = np.loadtxt(witness, delimiter=",", skiprows=1)
    step = np.diff(rows[:, 1:3], axis=0)
    along = step[:, 0] * np.cos(rows[:-1, 3]) + step[:, 1] * np.sin(rows[:-1, 3])
    assert (along >= -1e-9).all()
