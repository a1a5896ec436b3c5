"""Online replanning (issue 25): the remaining mission, when the replanner replans, and
``stlctl simulate`` end to end (a folder ``check`` accepts, bad options exit 2).

No outcome here depends on how fast the machine runs (a shared CI machine under load): the
missions solve with ``planner.time_limit = 0`` and every replanner runs with ``budget=None``
(iteration caps only, no wall-time limit)."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from stlctl.check import check_trajectory
from stlctl.cli import app
from stlctl.mission import Mission, load_mission_file
from stlctl.moving import MovingObstacle
from stlctl.online import Replanner, remaining_formula, remaining_mission, simulate
from stlctl.online.simulate import Simulation, least_clearance
from stlctl.result import Result
from stlctl.stl.ast import Const, format_formula, horizon

from .conftest import ROOT

runner = CliRunner()
SCENARIO = ROOT / "missions" / "paper-scenario-1.yaml"


def unlimited(mission: Mission) -> Mission:
    """``mission`` with no wall-time limit on its solves (iteration caps only)."""
    return replace(mission, planner=replace(mission.planner, time_limit=0.0))


@pytest.fixture(scope="module")
def mission() -> Mission:
    return unlimited(load_mission_file(SCENARIO))


@pytest.fixture(scope="module")
def exact(mission: Mission) -> Simulation:
    """The closed loop without noise (one plan, followed exactly)."""
    return simulate(mission, noise=0.0, seed=0, budget=None)


def test_the_continuation_meets_the_remaining_task(mission: Mission, exact: Simulation) -> None:
    """The executed run, cut at k: its continuation from x_k satisfies the remaining mission
    (progressed over samples 0..k-1) as check judges it."""
    X = exact.states
    for k in (1, 50, 333):
        left = remaining_mission(mission, remaining_formula(mission, X[:k]), X[k], k)
        n = left.K + 1
        chk = check_trajectory(
            left, mission.tau * np.arange(n), X[k : k + n], exact.controls[k : k + n - 1]
        )
        assert chk.satisfied, (k, chk.reasons)
    # a prefix that enters p4 before p3 has lost !p4 U p3: the task is decided false
    in_p4 = np.repeat(np.array([[5.8, 0.9, 0.0]]), 3, axis=0)
    assert remaining_formula(mission, in_p4) == Const(False)


def test_a_met_subtask_drops_out_of_the_remaining_mission(mission: Mission) -> None:
    """20 samples in p6 meet F[0,60] p6: the remaining spec has no p6; the rest shifts by 2 s
    (its horizon is the patrol's, G[30,46] F[0,4] p5: 50 s, now 48 s)."""
    centre = np.array([5.3, 2.6, 0.0])
    prefix = np.repeat(centre[None], 20, axis=0)
    rem = remaining_formula(mission, prefix)
    text = format_formula(rem)
    assert "p6" not in text and "p3" in text and "p5" in text
    assert horizon(rem) == pytest.approx(48.0)
    disc = MovingObstacle.constant_velocity("walker", 0.3, (1.0, 1.0), (0.5, 0.0))
    left = remaining_mission(mission, rem, centre, 20, [disc])
    assert left.robot.start == tuple(centre)
    assert left.formula is rem and left.spec == text
    assert left.obstacles == mission.obstacles and left.regions == mission.regions
    np.testing.assert_allclose(left.moving_obstacles[0].position(0.0), disc.position(2.0))
    assert left.K == 480


def test_a_prefix_that_stays_away_keeps_every_subtask(mission: Mission) -> None:
    prefix = np.repeat(np.array([[0.5, 0.5, 0.0]]), 5, axis=0)
    text = format_formula(remaining_formula(mission, prefix))
    assert all(p in text for p in ("p1", "p3", "p5", "p6"))


def test_no_replan_while_tracking_without_noise(exact: Simulation) -> None:
    sim = exact
    assert [r.why for r in sim.replans] == ["start"]
    assert sim.accepted, sim.result.message
    np.testing.assert_allclose(sim.states, sim.replanner.plans[0].states, atol=1e-9)


def test_a_drift_past_the_tolerance_replans(mission: Mission) -> None:
    rp = Replanner(mission, rate=5.0, tolerance=0.1, seed=0, budget=None)
    x = np.asarray(mission.robot.dynamics.x0, dtype=float)
    u = rp.step(0.0, x)
    assert len(rp.replans) == 1 and rp.plan is not None
    x1 = mission.robot.dynamics.step(x, u, mission.tau)[0]
    rp.step(mission.tau, x1)  # on the plan, not a tick
    x2 = rp.plan.states[2].copy()
    x2[:2] += [0.0, 0.3]  # 0.3 m off the plan at a tick (every 2 samples at 5 Hz)
    rp.step(2 * mission.tau, x2)
    assert [r.why for r in rp.replans] == ["start", "drift"]
    assert rp.plan.k0 == 2
    np.testing.assert_allclose(rp.plan.states[0], x2)


def test_within_tolerance_no_replan(mission: Mission) -> None:
    rp = Replanner(mission, tolerance=0.1, seed=0, budget=None)
    x = np.asarray(mission.robot.dynamics.x0, dtype=float)
    rp.step(0.0, x)
    assert rp.plan is not None
    rp.step(mission.tau, rp.plan.states[1])
    near = rp.plan.states[2].copy()
    near[0] += 0.05
    rp.step(2 * mission.tau, near)
    assert len(rp.replans) == 1


def _crossing(mission, plan_states: np.ndarray, k: int, sensing: float) -> MovingObstacle:
    """A disc that sits on the plan at sample ``k`` and walks across it (1 m/s)."""
    p = plan_states[k, :2]
    t = k * mission.tau
    return MovingObstacle.constant_velocity(
        "walker", 0.25, (p[0] - t * 0.0, p[1] - 1.0 * t), (0.0, 1.0), sensing=sensing
    )


def test_a_revealed_obstacle_on_the_plan_replans(mission: Mission, exact: Simulation) -> None:
    first = exact.replanner.plans[0].states
    walker = _crossing(mission, first, 150, sensing=3.0)
    assert least_clearance(replace(mission, moving_obstacles=(walker,)), np.arange(601) * 0.1,
                           first[:, :2]) < 0  # fmt: skip
    rp = Replanner(replace(mission, moving_obstacles=(walker,)), seed=0, budget=None)
    x = np.asarray(mission.robot.dynamics.x0, dtype=float)
    rp.step(0.0, x)
    assert rp.plan is not None and "walker" not in rp.plan.known  # not known yet
    rp.step(mission.tau, rp.plan.states[1], (walker,))  # revealed: off-tick, at once
    assert [r.why for r in rp.replans] == ["start", "obstacle"]
    assert rp.plan.k0 == 1 and "walker" in rp.plan.known


def test_simulate_keeps_clear_of_a_disc_standing_on_the_plan(
    mission: Mission, exact: Simulation
) -> None:
    """A person (0.4 m) who stands on the first plan's sample 100 from 5 s to 15 s, seen at
    3 m: the replans keep clear of her (with solve ignoring her, the robot walks into her)."""
    first = exact.replanner.plans[0].states
    p = first[100, :2]
    walker = MovingObstacle("walker", 0.4, np.array([0.0, 5.0, 15.0]), np.array([p, p, p]),
                            sensing=3.0)  # fmt: skip
    sim = simulate(replace(mission, moving_obstacles=(walker,)), noise=0.0, seed=0, budget=None)
    assert "walker" in sim.revealed
    assert sim.moving_clearance is not None and sim.moving_clearance >= 0
    assert sim.accepted


def test_simulate_writes_a_folder_check_accepts(tmp_path: Path) -> None:
    out = tmp_path / "sim"
    r = runner.invoke(
        app,
        ["simulate", str(SCENARIO), "-o", str(out), "--noise", "0.01", "--no-plots",
         "--budget", "0", "--set", "planner.time_limit=0"],
    )  # fmt: skip
    assert r.exit_code == 0, r.output
    assert {"trajectory.json", "replans.json", "report.json", "mission.yaml"} <= {
        p.name for p in out.iterdir()
    }
    rep = json.loads((out / "replans.json").read_text())
    assert rep["replans"][0]["why"] == "start" and rep["replans"][0]["status"] == "solved"
    assert len(rep["applied_controls"]) == 600
    assert rep["options"]["guard"] == pytest.approx(0.04) and isinstance(rep["guarded"], list)
    traj = json.loads((out / "trajectory.json").read_text())
    assert traj["controls"] is None and len(traj["states"]) == 601
    c = runner.invoke(app, ["check", str(out / "trajectory.json"), "--json"])
    assert c.exit_code == 0, c.output
    assert json.loads(c.output)["satisfied"] is True


@pytest.mark.parametrize(
    "args",
    [
        ["--rate", "0"],
        ["--budget", "-1"],
        ["--noise", "-0.1"],
        ["--delay", "-1"],
        ["--guard", "-0.1"],
        ["--tracking", "pid"],
        ["--seeds", "0"],
    ],
    ids=lambda a: a[0],
)
def test_bad_options_exit_2(tmp_path: Path, args: list[str]) -> None:
    out = tmp_path / "o"
    r = runner.invoke(app, ["simulate", str(SCENARIO), "-o", str(out), *args])
    assert r.exit_code == 2, r.output
    assert not out.exists()


def test_a_missing_mission_exits_2(tmp_path: Path) -> None:
    r = runner.invoke(app, ["simulate", str(tmp_path / "nope.yaml"), "-o", str(tmp_path / "o")])
    assert r.exit_code == 2 and "Traceback" not in r.output


def test_feedback_is_for_the_unicycle() -> None:
    di = load_mission_file(ROOT / "missions" / "di-scenario-1.yaml")
    with pytest.raises(ValueError, match="unicycle"):
        Replanner(di, tracking="feedback")


def test_a_team_mission_is_refused_with_exit_2(tmp_path: Path) -> None:
    team = ROOT / "missions" / "teams" / "cover-sites-3.yaml"
    r = runner.invoke(app, ["simulate", str(team), "-o", str(tmp_path / "o")])
    assert r.exit_code == 2 and "not a team" in r.output


def test_a_remaining_task_the_planner_refuses_is_an_unsolved_replan(mission: Mission) -> None:
    """A solve that raises a named error on the remaining mission is recorded as an
    ``unsolved`` replan (the old plan kept), never a crash of the loop."""
    from stlctl.errors import FragmentError, Status
    from stlctl.pipeline import solve

    calls: list[int] = []

    def flaky(m: Mission, **kw: Any) -> Result:
        calls.append(1)
        if len(calls) > 1:
            raise FragmentError("not in the fragment")
        return solve(m, **kw)

    rp = Replanner(mission, seed=0, solve=flaky, incremental=False, budget=None)
    x = np.asarray(mission.robot.dynamics.x0, dtype=float)
    rp.step(0.0, x)
    first = rp.plan
    rp.step(mission.tau, first.states[1])
    off = first.states[2].copy()
    off[1] += 0.5
    rp.step(2 * mission.tau, off)
    assert rp.plan is first
    assert rp.verdict is not None and rp.verdict.status == Status.UNSOLVED
    assert "not in the fragment" in rp.verdict.message


def test_an_unsolved_first_plan_is_retried_at_the_rate_not_every_sample(mission: Mission) -> None:
    from stlctl.errors import Reason, Status

    def never(m: Mission, **kw: Any) -> Result:
        return Result(m, Status.UNSOLVED, Reason.PLANNER_BUDGET, "no plan", kw["seed"])

    rp = Replanner(mission, rate=5.0, solve=never)
    x = np.asarray(mission.robot.dynamics.x0, dtype=float)
    for k in range(7):
        u = rp.step(k * mission.tau, x)
        assert np.all(u == 0)  # no plan: the robot is held
    assert [(r.k, r.why) for r in rp.replans] == [(0, "start"), (2, "retry"), (4, "retry"),
                                                   (6, "retry")]  # fmt: skip
    assert rp.verdict is not None and rp.verdict.status == Status.UNSOLVED


def test_noise_keeps_a_speed_reserve(mission: Mission) -> None:
    """Under noise the replanner plans slower than v_max by 3 sigma of the apparent speed one
    step's noise adds, so that the executed positions stay within the speed bound."""
    from stlctl.online.simulate import speed_reserved

    assert speed_reserved(mission, 0.0) is mission
    slow = speed_reserved(mission, 0.01)
    lo, hi = mission.robot.v
    reserve = 3.0 * 2**0.5 * 0.01 / mission.tau
    assert slow.robot.v == pytest.approx((min(lo + reserve, lo / 2), max(hi - reserve, hi / 2)))
    assert slow.robot.dynamics.v_max < mission.robot.dynamics.v_max


def test_no_budget_sets_no_wall_time_limit(
    mission: Mission, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``budget=None``: the repair runs without a wall-time cap and the whole solve without a
    time limit (0), so that a replan's outcome depends on iteration caps only."""
    from stlctl.online import replanner as replanner_module
    from stlctl.online.incremental import Repair
    from stlctl.pipeline import solve

    walls: list[Any] = []
    limits: list[Any] = []

    def no_repair(*a: Any, **kw: Any) -> Repair:
        walls.append(kw["wall"])
        return Repair(None, "no room", 40, 598, 3, "Infeasible_Problem_Detected", 0.0)

    def recorded(m: Mission, **kw: Any) -> Result:
        limits.append(kw["time_limit"])
        return solve(m, **kw)

    monkeypatch.setattr(replanner_module, "repair", no_repair)
    rp = Replanner(mission, seed=0, solve=recorded, budget=None)
    x = np.asarray(mission.robot.dynamics.x0, dtype=float)
    rp.step(0.0, x)
    assert rp.plan is not None
    rp.step(mission.tau, rp.plan.states[1])
    off = rp.plan.states[2].copy()
    off[:2] += [0.0, 0.15]
    rp.step(2 * mission.tau, off)
    assert walls == [None] and limits == [None, 0.0]  # first: the mission's own (here 0)
    with pytest.raises(ValueError, match="budget"):
        Replanner(mission, budget=0.0)
