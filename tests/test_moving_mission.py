"""Moving obstacles in the mission (issue 25): the ``moving_obstacles`` key and
``robot.sensing``, check's findings at and between samples, solve around every one (known or
revealed: solve is offline), teams."""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from stlctl.check import check_trajectory, self_check
from stlctl.cli import app
from stlctl.corridor.moving import obstacle_rows
from stlctl.errors import MissionError
from stlctl.mission import load_mission, load_mission_file, mission_to_dict
from stlctl.moving import MovingObstacle, clearance
from stlctl.pipeline import solve

ROOT = Path(__file__).resolve().parents[1]
CROSSING = ROOT / "missions" / "corridor-crossing.yaml"
PERSON = ROOT / "missions" / "corridor-person.yaml"
runner = CliRunner()


def base() -> dict[str, Any]:
    return {
        "workspace": {"box": [0, 0, 10, 4]},
        "tau": 0.5,
        "robot": {"start": [1.0, 2.0, 0.0], "radius": 0.2},
        "regions": {"goal": {"box": [8, 1.5, 9, 2.5]}},
        "spec": "F[0,10] goal",
        "moving_obstacles": [
            {"name": "p", "radius": 0.3, "start": [5.0, 0.0], "velocity": [0.0, 0.5]},
            {"radius": 0.2, "waypoints": [[0, 2, 3.5], [4, 6, 3.5]], "revealed": True},
        ],
    }


def with_sensing(d: dict[str, Any]) -> dict[str, Any]:
    d["robot"]["sensing"] = 3.0
    return d


# ------------------------------------------------------------------------------ the loader


def test_both_kinds_load_with_default_names_and_sensing() -> None:
    m = load_mission(with_sensing(base()))
    p, m2 = m.moving_obstacles
    assert (p.name, m2.name) == ("p", "m2")
    np.testing.assert_allclose(p.position(2.0), [[5.0, 1.0]])
    np.testing.assert_allclose(m2.position([-1.0, 2.0, 9.0]), [[2, 3.5], [4, 3.5], [6, 3.5]])
    assert p.sensing is None and m2.sensing == 3.0
    again = load_mission(mission_to_dict(m))  # the normalised mission reads back the same
    assert [mission_to_dict(again)["moving_obstacles"]] == [mission_to_dict(m)["moving_obstacles"]]


@pytest.mark.parametrize(
    ("edit", "path", "phrase"),
    [
        (lambda d: d["robot"].pop("sensing"), "moving_obstacles[1].revealed", "robot.sensing"),
        (lambda d: d["robot"].update(sensing=0), "robot.sensing", "sensing range > 0"),
        (lambda d: d["moving_obstacles"][0].update(radius=0), "moving_obstacles[0].radius", "> 0"),
        (
            lambda d: d["moving_obstacles"][1]["waypoints"].append([3, 1, 1]),
            "moving_obstacles[1].waypoints[2]",
            "times increasing",
        ),
        (
            lambda d: d["moving_obstacles"][1]["waypoints"].append([9, 1]),
            "moving_obstacles[1].waypoints[2]",
            "[t, x, y]",
        ),
        (
            lambda d: d["moving_obstacles"][0].pop("start"),
            "moving_obstacles[0]",
            "'start'",
        ),
        (
            lambda d: d["moving_obstacles"][0].update(waypoints=[[0, 1, 1]]),
            "moving_obstacles[0]",
            "either 'velocity'",
        ),
        (
            lambda d: d["moving_obstacles"][1].update(revealed="yes"),
            "moving_obstacles[1].revealed",
            "true or false",
        ),
        (
            lambda d: d["moving_obstacles"][1].update(name="p"),
            "moving_obstacles[1].name",
            "already",
        ),
        (
            lambda d: d["moving_obstacles"][0].update(speed=1),
            "moving_obstacles[0].speed",
            "unknown",
        ),
        (lambda d: d.update(moving_obstacles={"radius": 1}), "moving_obstacles", "a list"),
        (
            lambda d: d["moving_obstacles"][0].update(start=[1.2, 2.0]),
            "moving_obstacles[0]",
            "robot's start",
        ),
    ],
)
def test_bad_moving_obstacles_name_the_key(edit: Any, path: str, phrase: str) -> None:
    d = with_sensing(base())
    edit(d)
    with pytest.raises(MissionError) as info:
        load_mission(d)
    assert info.value.path == path, str(info.value)
    assert phrase in str(info.value)


def test_validate_exits_2_with_file_line_and_key(tmp_path: Path) -> None:
    d = with_sensing(base())
    d["moving_obstacles"][1]["waypoints"] = [[0, 2, 3.5], [4, 6, 3.5], [4, 7, 3.5]]
    f = tmp_path / "m.yaml"
    f.write_text(yaml.safe_dump(d, sort_keys=False))
    r = runner.invoke(app, ["validate", str(f)])
    assert r.exit_code == 2
    assert "m.yaml:" in r.output and "moving_obstacles[1].waypoints[2]" in r.output
    assert "Traceback" not in r.output


def test_validate_summary_lists_them(tmp_path: Path) -> None:
    r = runner.invoke(app, ["validate", str(PERSON)])
    assert r.exit_code == 0, r.output
    assert "person: disc r = 0.3 m" in r.output and "revealed within 3 m" in r.output
    r = runner.invoke(app, ["validate", str(CROSSING), "--json"])
    got = json.loads(r.stdout)
    assert got["moving_obstacles"] == ["person: disc r = 0.3 m, 3 waypoints, t = 0..12 s, known"]


def test_a_team_takes_the_same_key() -> None:
    from stlctl.team.mission import load_any, team_mission_to_dict

    d = base()
    d.pop("robot")
    d["moving_obstacles"].pop()
    d["version"] = 2
    d["robots"] = {"a": {"start": [1.0, 2.0, 0.0]}, "b": {"start": [1.0, 0.8, 0.0]}}
    d["spec"] = "F[0,10] a.goal & F[0,10] b.goal"
    team = load_any(d)
    assert [o.name for o in team.moving_obstacles] == ["p"]
    assert [o.name for o in team.robot_mission("a").moving_obstacles] == ["p"]
    assert team_mission_to_dict(team)["moving_obstacles"][0]["velocity"] == [0.0, 0.5]


# ------------------------------------------------------------------------------ check


def _through_between_samples() -> tuple[Any, np.ndarray, np.ndarray]:
    """A straight run at 1 m/s past a disc (6 m/s) crossing its line between two samples:
    both are at (17/3, 2) at t = 14/3 s."""
    d = base()
    d["moving_obstacles"] = [
        {"name": "p", "radius": 0.3, "start": [17 / 3, 30.0], "velocity": [0.0, -6.0]}
    ]
    m = load_mission(d)
    t = np.arange(21) * 0.5
    x = np.minimum(1.0 + t, 8.5)
    states = np.c_[x, np.full_like(x, 2.0), np.zeros_like(x)]
    return m, t, states


def test_a_collision_between_samples_is_a_finding() -> None:
    m, t, states = _through_between_samples()
    ob = m.moving_obstacles[0]
    at_samples = np.hypot(*(ob.position(t) - states[:, :2]).T) - 0.5
    assert at_samples.min() > 0  # every sample is clear
    res = check_trajectory(m, t, states)
    assert res.verdict == "violated" and res.collisions == ()
    (hit,) = res.moving_collisions
    assert hit["obstacle"] == "p" and hit["segment"] == 9
    assert hit["t"] == pytest.approx(14 / 3, abs=1e-6)
    assert hit["depth"] == pytest.approx(0.5, abs=1e-6)
    assert any("moving obstacle" in r and "p at t = 4.67 s" in r for r in res.reasons)
    assert res.to_dict()["moving_collisions"][0]["obstacle"] == "p"


def test_check_cli_names_it_in_json_table_and_plot(tmp_path: Path) -> None:
    m, t, states = _through_between_samples()
    folder = tmp_path / "run"
    folder.mkdir()
    (folder / "mission.yaml").write_text(yaml.safe_dump(mission_to_dict(m)))
    rows = [
        {"t": float(a), "x": float(b[0]), "y": float(b[1])} for a, b in zip(t, states, strict=True)
    ]
    traj = folder / "traj.json"
    traj.write_text(json.dumps(rows))
    mission = folder / "mission.yaml"
    r = runner.invoke(app, ["check", str(traj), "--mission", str(mission), "--json"])
    assert r.exit_code == 1, r.output
    got = json.loads(r.stdout)
    assert got["moving_collisions"][0]["obstacle"] == "p"
    png = tmp_path / "check.png"
    r = runner.invoke(app, ["check", str(traj), "--mission", str(mission), "--plot", str(png)])
    assert r.exit_code == 1
    assert "moving obstacles (at and between samples)" in r.output and "p at t = 4.667" in r.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_self_check_judges_revealed_ones_as_check_does() -> None:
    """Decision 7: solve's self-check judges the obstacles ``stlctl check`` judges, a
    revealed one included (it once left revealed ones out, so solve said ``solved`` for a
    trajectory that check rejected)."""
    m, t, states = _through_between_samples()
    revealed = replace(m.moving_obstacles[0], sensing=3.0)
    m = replace(m, moving_obstacles=(revealed,))
    judged = check_trajectory(m, t, states)
    assert judged.moving_collisions and judged.verdict == "violated"
    own = self_check(m, t, states)
    assert own.verdict == judged.verdict and own.moving_collisions == judged.moving_collisions


def test_the_planner_keeps_clear_of_revealed_ones_too() -> None:
    """solve is offline: its planning space has every moving disc of the mission."""
    from stlctl.planner.space import moving_discs

    m = load_mission(with_sensing(base()))
    assert [o.sensing is None for o in m.moving_obstacles] == [True, False]
    discs = moving_discs(m)
    assert len(discs) == 2
    for ob, disc in zip(m.moving_obstacles, discs, strict=True):
        np.testing.assert_allclose(disc.positions, ob.steps(m.tau, m.K + 1))


def test_team_check_names_the_robot_and_the_obstacle() -> None:
    from stlctl.team.check import check_team
    from stlctl.team.mission import load_any

    m, t, states = _through_between_samples()
    d = mission_to_dict(m)
    d.pop("robot")
    d["version"] = 2
    d["robots"] = {"a": {"start": [1.0, 2.0, 0.0]}, "b": {"start": [1.0, 0.5, 0.0]}}
    d["spec"] = "F[0,10] a.goal"
    team = load_any(d)
    other = np.c_[np.full(len(t), 1.0), np.full(len(t), 0.5), np.zeros(len(t))]
    res = check_team(team, t, {"a": states, "b": other})
    assert res.verdict == "violated"
    assert res.robots["a"].moving_collisions and not res.robots["b"].moving_collisions
    assert any(r.startswith("robot 'a': the robot hits moving obstacle(s): p") for r in res.reasons)


# ------------------------------------------------------------------------------ solve


def test_rows_keep_the_robot_clear_between_samples() -> None:
    """Positions that keep the separating rows stay clear of the disc at and between samples,
    a waypoint of the disc inside a step included."""
    ob = MovingObstacle(
        "p", 0.3, np.array([0.0, 1.25, 5.0]), np.array([[3.0, -1.0], [3.0, 0.6], [3.0, -1.0]])
    )
    t = np.arange(11) * 0.5
    plan = np.c_[np.linspace(0, 6, 11), np.full(11, 1.6)]
    rows = obstacle_rows(plan, ob, 0.5, 0.25)
    assert rows.P > 0 and rows.violation(plan) == 0.0
    rng = np.random.default_rng(0)
    kept = 0
    for _ in range(300):
        p = plan + rng.normal(scale=0.2, size=plan.shape)
        if rows.violation(p) > 0:
            continue
        kept += 1
        gap, _ = clearance(ob, t, p, 0.25)
        assert gap.min() >= -1e-9
    assert kept > 10


def test_solve_plans_around_a_crossing_person() -> None:
    """The unobstructed plan walks into the person; with it known, solve keeps clear."""
    m = load_mission_file(CROSSING)
    person = m.moving_obstacles[0]
    blind = solve(replace(m, moving_obstacles=()), seed=0)
    assert blind.status.value == "solved"
    gap, _ = clearance(person, blind.t, blind.states[:, :2], m.robot.radius)
    assert gap.min() < 0  # it would hit them
    res = solve(m, seed=0)
    assert res.status.value == "solved", res.message
    gap, _ = clearance(person, res.t, res.states[:, :2], m.robot.radius)
    assert gap.min() >= 0
    assert check_trajectory(m, res.t, res.states, res.controls).satisfied


@pytest.mark.parametrize("seed", [0, 3])
def test_solve_plans_around_a_revealed_person_and_check_agrees(seed: int, tmp_path: Path) -> None:
    """corridor-person: solve is offline, so it keeps clear of the revealed person too, and
    ``stlctl check`` in another process accepts what it calls solved (it once rejected it
    on every seed: 0.48 m into the person at t = 6 s)."""
    out = tmp_path / "cp"
    r = runner.invoke(app, ["solve", str(PERSON), "-o", str(out), "-q", "--no-plots",
                            "--seed", str(seed)])  # fmt: skip
    assert r.exit_code == 0, r.output
    report = json.loads((out / "report.json").read_text())
    assert report["status"] == "solved"
    assert not any("not judged" in n for n in report["check"]["notes"])
    done = subprocess.run(
        [sys.executable, "-m", "stlctl", "check", str(out / "trajectory.json"), "--json"],
        capture_output=True, text=True, check=False, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    verdict = json.loads(done.stdout)
    assert verdict["verdict"] == "satisfied" and verdict["moving_collisions"] == []


def test_the_team_plans_around_a_known_disc() -> None:
    from stlctl.team.steps import solve_team

    d = yaml.safe_load(CROSSING.read_text())
    d = copy.deepcopy(d)
    d.pop("robot")
    d["version"] = 2
    d["robots"] = {
        "a": {"start": [1.0, 3.0, 0.0], "v": [-2, 2], "omega": [-1.5, 1.5], "radius": 0.2},
        "b": {"start": [1.0, 1.2, 0.0], "v": [-2, 2], "omega": [-1.5, 1.5], "radius": 0.2},
    }
    d["spec"] = "F[0,20] G[0,2] a.goal"
    res = solve_team(d, seed=0, time_limit=60)
    assert res.status.value == "solved", res.message
    person = load_mission_file(CROSSING).moving_obstacles[0]
    gap, _ = clearance(person, res.t, res.states["a"][:, :2], 0.2)
    assert gap.min() >= 0


def test_the_team_plans_around_a_revealed_disc_too() -> None:
    """Teams as one robot: solve keeps every robot clear of a revealed disc, and the team
    check (the self-check's own judge) finds no collision."""
    from stlctl.team.check import check_team
    from stlctl.team.mission import load_any
    from stlctl.team.steps import solve_team

    d = copy.deepcopy(yaml.safe_load(PERSON.read_text()))
    d.pop("robot")
    d["version"] = 2
    robot = {"v": [-2, 2], "omega": [-1.5, 1.5], "radius": 0.2, "sensing": 3.0}
    d["robots"] = {
        "a": {"start": [1.0, 3.0, 0.0], **robot},
        "b": {"start": [1.0, 1.2, 0.0], **robot},
    }
    d["spec"] = "F[0,20] G[0,2] a.goal"
    res = solve_team(d, seed=0, time_limit=60)
    assert res.status.value == "solved", res.message
    person = load_mission_file(PERSON).moving_obstacles[0]
    assert person.sensing == 3.0
    gap, _ = clearance(person, res.t, res.states["a"][:, :2], 0.2)
    assert gap.min() >= 0
    again = check_team(load_any(d), res.t, res.states, res.controls)
    assert again.verdict == "satisfied", again.reasons


# ------------------------------------------------------------------------------ figures


def test_figures_and_animation_show_the_moving_obstacles(tmp_path: Path) -> None:
    from stlctl.animate.frames import Animator
    from stlctl.animate.track import load_track
    from stlctl.plot.figures import plan_figure, trajectory_figure
    from stlctl.plot.moving import disc_times

    out = tmp_path / "run"
    r = runner.invoke(app, ["solve", str(CROSSING), "-o", str(out), "-q", "--seed", "0"])
    assert r.exit_code == 0, r.output
    assert (out / "plan.png").is_file() and (out / "trajectory.png").is_file()
    m = load_mission_file(out / "mission.yaml")
    person = m.moving_obstacles[0]
    times = disc_times(m, person)
    assert len(times) >= 3 and times[0] == 0.0 and times[-1] == pytest.approx(12.0)
    traj = json.loads((out / "trajectory.json").read_text())
    plan = json.loads((out / "plan.json").read_text())
    for fig in (
        trajectory_figure(m, np.array(traj["t"]), np.array(traj["states"])),
        plan_figure(m, np.array(plan["waypoints"]), [], None),
    ):
        ax = fig.axes[0]
        labels = [t.get_text() for t in fig.legends[0].get_texts()]
        assert "moving obstacle (path, times)" in labels
        stamps = [t.get_text() for t in ax.texts]
        assert "person 0 s" in stamps and "12 s" in stamps
        centres = [tuple(np.round(p.center, 6)) for p in ax.patches if hasattr(p, "center")]
        for t in times:
            assert tuple(np.round(person.position(t)[0], 6)) in centres
    anim = Animator(load_track(out))
    ((ob, disc),) = anim.others
    assert ob is person or ob.name == "person"
    for k in (0, 50, 120):
        anim.draw(k)
        np.testing.assert_allclose(disc.center, person.position(anim.track.t[k])[0])


def test_the_schema_holds_the_loaders_rules() -> None:
    from .test_mission import validate_schema

    assert validate_schema(with_sensing(base())) == []
    assert validate_schema(base())  # a revealed one without robot.sensing
    d = with_sensing(base())
    d["moving_obstacles"][0]["waypoints"] = [[0, 1, 1]]  # both kinds at once
    assert validate_schema(d)
    d = with_sensing(base())
    d["moving_obstacles"][1].pop("waypoints")  # neither
    assert validate_schema(d)
    d = with_sensing(base())
    d["moving_obstacles"][1]["revealed"] = 1
    assert validate_schema(d)
