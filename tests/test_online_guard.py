"""The tracking guard (issue 25): a step's segment keeps its distance from the static
obstacles and the walls, down to an honest stop, whatever plan (or none) is tracked."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from stlctl.errors import Reason, Status
from stlctl.mission import Mission, load_mission_file
from stlctl.online import Replanner
from stlctl.online.tracking import Guard
from stlctl.result import Result
from stlctl.robots import from_robot

from .conftest import ROOT


@pytest.fixture(scope="module")
def mission() -> Mission:
    m = load_mission_file(ROOT / "missions" / "paper-scenario-1.yaml")
    return replace(m, planner=replace(m.planner, time_limit=0.0))


def _guard(mission: Mission, distance: float) -> Guard:
    dyn = from_robot(mission.robot)
    return Guard(dyn, mission.tau, mission.obstacles, mission.workspace.geom, 0.0, distance)


def test_the_guard_shortens_a_step_into_an_obstacle(mission: Mission) -> None:
    """0.2 m left of the box [1.2, 1.4, 2.6, 2.6], heading at it at 4 m/s (0.4 m a step):
    a quarter of the step keeps 0.1 m >= 0.08 m; driving away is left alone."""
    g = _guard(mission, 0.08)
    x = np.array([1.0, 2.0, 0.0])
    u, alpha = g(x, np.array([4.0, 0.5]))
    assert alpha == 0.25
    np.testing.assert_allclose(u, [1.0, 0.125])
    away, alpha = g(x, np.array([-4.0, 0.0]))
    assert alpha == 1.0 and away[0] == -4.0


def test_the_guard_stops_where_no_step_keeps_the_distance(mission: Mission) -> None:
    """0.09 m from the box, heading at it at 4 m/s: even a quarter step (0.1 m) would touch
    it, so the robot stops (zero inputs); a wall is judged as an obstacle is."""
    g = _guard(mission, 0.08)
    u, alpha = g(np.array([1.11, 2.0, 0.0]), np.array([4.0, 0.3]))
    assert alpha == 0.0 and not np.any(u)
    u, alpha = g(np.array([9.9, 0.5, 0.0]), np.array([2.0, 0.0]))  # the wall x = 10
    assert alpha == 0.0 and not np.any(u)
    assert g.clearance(np.array([1.15, 2.0])) == pytest.approx(0.05)


def test_a_replanner_with_no_way_left_stops_short_of_the_obstacle(mission: Mission) -> None:
    """A held plan that drives into an obstacle (as the old plan did when drift left the
    robot outside its cell and neither the repair nor the whole solve found a way): the
    guarded replanner stops, the unguarded one drives in."""
    dyn = from_robot(mission.robot)
    K = mission.K
    U = np.zeros((K, 2))
    U[:10, 0] = 2.0  # straight along +x from (0.5, 2.0): into the box at x = 1.2
    x0 = np.array([0.5, 2.0, 0.0])
    X = dyn.simulate(x0, U, mission.tau)

    def into(m: Mission, **kw: Any) -> Result:
        return Result(m, Status.SOLVED, Reason.NONE, "straight on", kw["seed"],
                      t=mission.tau * np.arange(K + 1), states=X, controls=U)  # fmt: skip

    def run(guard: float | None) -> np.ndarray:
        rp = Replanner(mission, solve=into, budget=None, incremental=False, guard=guard,
                       tolerance=10.0, heading_tolerance=3.0)  # fmt: skip
        x = x0.copy()
        for k in range(10):
            x = dyn.step(x, rp.step(k * mission.tau, x), mission.tau)[0]
        return x

    assert run(None)[0] > 1.2  # into the box
    held = run(0.05)
    assert 1.2 - 0.05 - 1e-9 <= held[0] < 1.2


def test_a_robot_pushed_nearer_escapes_rather_than_stands(mission: Mission) -> None:
    """0.05 m from the box's left side, heading away from it (theta = pi) but asked to back
    into it: standing still would leave noise to walk it in; the guard drives forward, away,
    the slowest escape that ends 0.08 m clear (Scenario 1, seed 5 before the fix: stopped at
    0.09 m, walked in by noise within 8 steps)."""
    g = _guard(mission, 0.08)
    x = np.array([1.15, 2.0, np.pi])
    u, alpha = g(x, np.array([-2.0, 0.3]))
    assert alpha < 0 and u[0] > 0  # forward along theta = pi: away from the box
    nxt = g.next(x, u)
    assert g.clearance(nxt) >= 0.08 and g.clearance(x, nxt) >= g.clearance(x) - 1e-9
    # heading along the side (theta = pi/2): no escape gains, a stop
    side = np.array([1.15, 2.0, np.pi / 2])
    u, alpha = g(side, np.array([0.5, 0.0]))
    assert g.clearance(g.next(side, u)) >= 0.05 - 1e-9


def test_a_guard_of_zero_still_refuses_a_step_into_an_obstacle(mission: Mission) -> None:
    """Distance 0: a full step (0.4 m) from 0.2 m would enter the box; a quarter is taken."""
    g = _guard(mission, 0.0)
    x = np.array([1.0, 2.0, 0.0])
    u, alpha = g(x, np.array([4.0, 0.0]))
    assert alpha == 0.25 and g.clearance(x, g.next(x, u)) > 0
    _, alpha = g(np.array([0.5, 0.5, 0.0]), np.array([1.0, 0.0]))
    assert alpha == 1.0


def test_a_disc_the_failing_replans_leave_on_the_plan_is_dodged(mission: Mission) -> None:
    """Scenario 3 crossing, seed 9 (at load 17): a disc revealed on the plan ahead, every
    replan after it unsolved, the old plan tracked into the disc (0.26 m deep).  Here: a plan
    straight along y = 3 at 1 m/s, a disc crossing it at x = 4 from below at t = 3 s, every
    replan unsolved.  Unguarded the robot drives into the disc; guarded it keeps clear of it
    at and between samples, and the run's verdict stays the replans' ``unsolved``."""
    from stlctl.moving import MovingObstacle, clearance

    dyn = from_robot(mission.robot)
    K = 60
    U = np.zeros((K, 2))
    U[:, 0] = 1.0
    x0 = np.array([1.0, 3.0, 0.0])
    X = dyn.simulate(x0, U, mission.tau)
    disc = MovingObstacle.constant_velocity("disc", 0.3, (4.0, 1.5), (0.0, 0.5), sensing=3.0)
    calls = {"n": 0}

    def once(m: Mission, **kw: Any) -> Result:
        calls["n"] += 1
        if calls["n"] == 1:
            return Result(m, Status.SOLVED, Reason.NONE, "straight on", kw["seed"],
                          t=mission.tau * np.arange(K + 1), states=X, controls=U)  # fmt: skip
        return Result(m, Status.UNSOLVED, Reason.PLANNER_BUDGET, "no way", kw["seed"])

    def run(guard: float | None) -> tuple[np.ndarray, Replanner]:
        calls["n"] = 0
        rp = Replanner(mission, solve=once, budget=None, incremental=False, guard=guard,
                       tolerance=10.0, heading_tolerance=3.0)  # fmt: skip
        x = x0.copy()
        out = [x]
        for k in range(K):
            seen = (disc,) if k >= 5 else ()  # revealed after the first plan
            x = dyn.step(x, rp.step(k * mission.tau, x, seen), mission.tau)[0]
            out.append(x)
        return np.asarray(out), rp

    T = mission.tau * np.arange(K + 1)
    r = mission.robot.radius
    free, _ = run(None)
    assert float(clearance(disc, T, free[:, :2], r)[0].min()) < 0  # into the disc
    held, rp = run(0.08)
    assert float(clearance(disc, T, held[:, :2], r)[0].min()) >= 0.08 - 1e-9
    assert rp.dodged and rp.verdict is not None and rp.verdict.status == Status.UNSOLVED
    assert calls["n"] > 2  # the replans were tried again meanwhile
