"""Incremental replanning (issue 25): the repair of the plan held on its shifted corridor and
pair rows, the start led back into its cell, the fallback to a whole solve, and the feedback
law when reversing.

No outcome here depends on the machine's speed: solves without a wall-time limit, repairs
capped by iterations only (``wall=None``, ``budget=None``)."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from stlctl.check import check_trajectory
from stlctl.corridor import Corridor, PairConstraints
from stlctl.mission import Mission, load_mission_file
from stlctl.moving import MovingObstacle, clearance
from stlctl.online import Replanner, remaining_formula, remaining_mission
from stlctl.online import replanner as replanner_module
from stlctl.online.incremental import (
    Repair,
    relaxed_start,
    repair,
    shifted_corridor,
    shifted_pairs,
)
from stlctl.online.tracking import feedback_control
from stlctl.result import Result
from stlctl.robots import from_robot

from .conftest import ROOT


@pytest.fixture(scope="module")
def mission() -> Mission:
    m = load_mission_file(ROOT / "missions" / "paper-scenario-1.yaml")
    return replace(m, planner=replace(m.planner, time_limit=0.0))


@pytest.fixture(scope="module")
def first(mission: Mission) -> Result:
    from stlctl.pipeline import solve

    res = solve(mission, seed=0)
    assert res.solved
    return res


def _left(mission: Mission, first: Result, k: int, x: np.ndarray) -> Mission:
    assert first.states is not None
    return remaining_mission(mission, remaining_formula(mission, first.states[:k]), x, k)


def test_a_drift_is_repaired_in_a_window_that_rejoins_the_plan(
    mission: Mission, first: Result
) -> None:
    """0.15 m off at sample 4: the first steps are re-solved, the plan's tail is kept (its
    controls unchanged), and check accepts the continuation on the remaining mission."""
    assert first.states is not None and first.controls is not None
    assert first.corridor is not None and first.pair_rows is not None
    k = 4
    x = first.states[k].copy()
    x[:2] += [0.1, -0.11]
    left = _left(mission, first, k, x)
    rep = repair(left, first.states[k:], first.controls[k:],
                 shifted_corridor(first.corridor, k), shifted_pairs(first.pair_rows, k),
                 wall=None)  # fmt: skip
    assert rep.result is not None, rep.message
    assert rep.window < rep.horizon == mission.K - k
    res = rep.result
    assert res.states is not None and res.controls is not None and res.t is not None
    np.testing.assert_allclose(res.states[0], x)
    n = rep.window
    np.testing.assert_allclose(res.controls[n:], first.controls[k + n :])
    np.testing.assert_allclose(res.states[n:], first.states[k + n :], atol=1e-5)
    assert check_trajectory(left, res.t, res.states, res.controls).satisfied


def test_a_new_disc_on_the_plan_is_repaired_around(mission: Mission, first: Result) -> None:
    """A disc the plan did not know, crossing it 4 s ahead at 0.5 m/s (as the bench's
    crossing missions place theirs): the repair's window covers its rows and the repaired
    plan keeps clear of it at and between samples."""
    assert first.states is not None and first.controls is not None and first.t is not None
    assert first.corridor is not None and first.pair_rows is not None
    k, at = 220, 260  # the plan's slow walk from p3 down to p5 (x ~ 8.6)
    xy = first.states[:, :2]
    d = (xy[at + 1] - xy[at - 1]) / np.hypot(*(xy[at + 1] - xy[at - 1]))
    v = 0.5 * np.array([d[1], -d[0]])  # from the plan's left
    disc = MovingObstacle.constant_velocity("walker", 0.3, tuple(xy[at] - v * at * 0.1), tuple(v))
    left = replace(
        _left(mission, first, k, first.states[k]), moving_obstacles=(disc.shifted(k * 0.1),)
    )
    gap, _ = clearance(left.moving_obstacles[0], first.t[k:] - k * 0.1, first.states[k:, :2], 0.0)
    assert gap.min() < 0  # the plan walks into it
    rep = repair(left, first.states[k:], first.controls[k:],
                 shifted_corridor(first.corridor, k), shifted_pairs(first.pair_rows, k),
                 left.moving_obstacles, wall=None)  # fmt: skip
    assert rep.result is not None, rep.message
    assert rep.window >= at - k  # its rows lie ~40 steps ahead
    res = rep.result
    assert res.t is not None and res.states is not None
    gap, _ = clearance(left.moving_obstacles[0], res.t, res.states[:, :2], 0.0)
    assert gap.min() >= 0


def _box_corridor() -> Corridor:
    from shapely.geometry import box

    A = np.array([[[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]]] * 2)
    b = np.array([[1.0, 0.0, 1.0, 0.0], [2.0, -1.0, 1.0, 0.0]])
    polys = (box(0, 0, 1, 1), box(1, 0, 2, 1))
    return Corridor(A, b, np.array([0] * 12 + [1] * 8), polys)


def test_a_start_outside_its_cell_widens_the_first_cells_only() -> None:
    cor = _box_corridor()
    inside = relaxed_start(cor, np.array([0.5, 0.5]))
    assert inside is cor
    out = relaxed_start(cor, np.array([0.5, -0.2]), steps=10)
    assert out.M == cor.M + 10
    assert bool(out.contains(int(out.segment_cell[0]), np.array([0.5, -0.2]))[0])
    widen = [float(out.b[int(out.segment_cell[j]), 3]) for j in range(10)]
    assert widen[0] == pytest.approx(0.2, abs=1e-5) and all(np.diff(widen) < 0)
    np.testing.assert_array_equal(out.segment_cell[10:], cor.segment_cell[10:])


def test_shifted_rows_keep_the_later_samples_renumbered() -> None:
    rows = PairConstraints(
        k=np.array([2, 5, 9]),
        labels=("a", "b", "c"),
        rows_k=np.array([2, 2, 5, 9]),
        rows_A=np.eye(2)[[0, 1, 0, 1]],
        rows_b=np.array([1.0, 2.0, 3.0, 4.0]),
        rows_pair=np.array([0, 0, 1, 2]),
    )
    s = shifted_pairs(rows, 4)
    assert s.labels == ("b", "c")
    np.testing.assert_array_equal(s.rows_k, [1, 5])
    np.testing.assert_array_equal(s.rows_pair, [0, 1])
    np.testing.assert_array_equal(s.rows_b, [3.0, 4.0])
    w = shifted_pairs(rows, 4, last=3)
    assert w.labels == ("b",)
    cor = shifted_corridor(_box_corridor(), 10)
    np.testing.assert_array_equal(cor.segment_cell, [0, 0] + [1] * 8)


def test_a_drift_replan_is_a_repair(mission: Mission) -> None:
    rp = Replanner(mission, seed=0, budget=None)  # iteration caps only
    x = np.asarray(mission.robot.dynamics.x0, dtype=float)
    rp.step(0.0, x)
    assert rp.plan is not None
    rp.step(mission.tau, rp.plan.states[1])
    off = rp.plan.states[2].copy()
    off[:2] += [0.0, 0.15]
    rp.step(2 * mission.tau, off)
    assert [(r.why, r.how) for r in rp.replans] == [("start", "solve"), ("drift", "repair")]
    assert rp.plan.k0 == 2 and rp.replans[-1].cpu_seconds > 0
    assert rp.replans[-1].to_dict()["how"] == "repair"


def test_a_failed_repair_falls_back_to_a_whole_solve(
    mission: Mission, monkeypatch: pytest.MonkeyPatch
) -> None:
    calls: list[int] = []
    from stlctl.pipeline import solve

    def counted(m: Mission, **kw: Any) -> Result:
        calls.append(1)
        return solve(m, **kw)

    def broken(*a: Any, **kw: Any) -> Repair:
        return Repair(None, "no room", 40, 598, 3, "Infeasible_Problem_Detected", 0.01)

    monkeypatch.setattr(replanner_module, "repair", broken)
    rp = Replanner(mission, seed=0, solve=counted, budget=None)
    x = np.asarray(mission.robot.dynamics.x0, dtype=float)
    rp.step(0.0, x)
    assert rp.plan is not None
    rp.step(mission.tau, rp.plan.states[1])
    off = rp.plan.states[2].copy()
    off[:2] += [0.0, 0.15]
    rp.step(2 * mission.tau, off)
    assert len(calls) == 2
    last = rp.replans[-1]
    assert last.how == "solve" and last.repair == "no room" and "repair" in last.stages


def test_feedback_brings_a_reversing_robot_back_to_its_heading(mission: Mission) -> None:
    """Reversing along the x axis (v_r = -1) with a 0.3 rad heading error and 0.1 m off:
    the law with |v_r| in the heading term converges (v_r itself turned the robot away)."""
    dyn = from_robot(mission.robot)
    tau = 0.1
    ref = np.array([0.0, 0.0, 0.0])
    u_ref = np.array([-1.0, 0.0])
    x = np.array([0.0, 0.1, 0.3])
    for _ in range(60):
        u = feedback_control(dyn, x, ref, u_ref)
        x = dyn.step(x, u, tau)[0]
        ref = dyn.step(ref, u_ref, tau)[0]
    assert abs(x[2]) < 0.05 and float(np.hypot(*(x[:2] - ref[:2]))) < 0.05
