"""Team trajectory files (stlctl.trajectory/2, CSV t, robot, x, y[, theta]) and `stlctl check`."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from stlctl.cli import app
from stlctl.errors import TrajectoryError
from stlctl.team.mission import TeamMission, load_team_mission, team_mission_to_dict
from stlctl.team.trajio import (
    FORMAT,
    load_team_trajectory,
    sniff_team,
    team_trajectory_dict,
    write_team_trajectory,
)

runner = CliRunner()

TEAM = {
    "name": "duo",
    "workspace": {"box": [0, 0, 10, 6]},
    "tau": 0.5,
    "robots": {
        "r1": {"start": [1, 2, 0], "v": [-2, 2], "omega": [-1, 1], "radius": 0.2},
        "r2": {"start": [9, 2, math.pi], "v": [-2, 2], "omega": [-1, 1], "radius": 0.2},
    },
    "separation": 0.1,
    "regions": {"east": {"box": [6, 0, 10, 6]}, "west": {"box": [0, 0, 4, 6]}},
    "spec": "F[0,3] r1.east & F[0,3] r2.west",
}


def team(y2: float = 2.0) -> TeamMission:
    data = json.loads(json.dumps(TEAM))
    data["robots"]["r2"]["start"][1] = y2
    return load_team_mission(data)


def rollout(y2: float = 2.0, steps: int = 6) -> tuple[np.ndarray, dict, dict]:
    """r1 drives east along y = 2, r2 west along ``y2`` (eq. 23, v = 2 m/s, tau 0.5)."""
    t = 0.5 * np.arange(steps + 1)
    s1 = np.c_[1 + 1.0 * np.arange(steps + 1), np.full(steps + 1, 2.0), np.zeros(steps + 1)]
    s2 = np.c_[9 - 1.0 * np.arange(steps + 1), np.full(steps + 1, y2), np.full(steps + 1, math.pi)]
    u = np.tile([2.0, 0.0], (steps, 1))
    return t, {"r1": s1, "r2": s2}, {"r1": u, "r2": u.copy()}


def write(tmp_path: Path, data: Any, name: str = "traj.json") -> Path:
    p = tmp_path / name
    p.write_text(json.dumps(data) if not isinstance(data, str) else data)
    return p


def test_format_2_round_trip(tmp_path: Path) -> None:
    m = team()
    t, states, controls = rollout()
    p = write_team_trajectory(tmp_path / "trajectory.json", m, t, states, controls)
    data = json.loads(p.read_text())
    assert data["format"] == FORMAT and set(data["robots"]) == {"r1", "r2"}
    assert data["mission"] == team_mission_to_dict(m)
    assert sniff_team(p)
    back, t2, s2, u2 = load_team_trajectory(p)
    assert back.names == m.names and back.formula == m.formula
    assert np.array_equal(t2, t)
    assert u2 is not None
    for r in m.names:
        assert np.allclose(s2[r], states[r]) and np.allclose(u2[r], controls[r])
    assert not list(tmp_path.glob(".trajectory-*"))  # written aside, then renamed


def test_csv_rows_in_any_order_with_theta(tmp_path: Path) -> None:
    t, states, _ = rollout()
    lines = ["# a team from another tool", "robot,t,x,y,theta"]
    for k in reversed(range(len(t))):
        for r in ("r2", "r1"):
            x, y, th = states[r][k]
            lines.append(f"{r},{t[k]},{x},{y},{th}")
    p = write(tmp_path, "\n".join(lines) + "\n", "team.csv")
    assert sniff_team(p)
    _, t2, s2, u2 = load_team_trajectory(p, team())
    assert u2 is None and np.allclose(t2, t)
    assert list(s2) == ["r2", "r1"] and np.allclose(s2["r1"], states["r1"])
    with pytest.raises(TrajectoryError, match="carries no mission"):
        load_team_trajectory(p)


@pytest.mark.parametrize(
    ("text", "pattern"),
    [
        ("t,x,y\n0,1,2\n", "missing column 'robot'"),
        ("t,robot,x,y\n0,r1,1,2\n0.5,r1,1,2\n0,r2,9,2\n", "every robot needs the same times"),
        ("t,robot,x,y\n0,r1,1,2\n0,r2,oops,2\n", r"team\.csv:3, column 'x': expected a number"),
        ("t,robot,x,y\n0,r1,1,2\n0,r2,9,2\n0,r3,5,5\n", r"r3 are not in the team"),
        ("t,robot,x,y\n0,r1,1,2\n", "no samples for robot.*r2"),
        (
            "t,robot,x,y\n0,r1,1,2\n0.5,r1,1,2\n1.5,r1,1,2\n0,r2,1,2\n0.5,r2,1,2\n1.5,r2,1,2\n",
            "breaks uniform sampling",
        ),
        ("t,robot,x,y,theta\n0,r1,1,2,0\n0,r2,9,2,\n", "column 'theta': expected a number"),
        ("t,robot,x,y\n0,,1,2\n", "empty robot name"),
        ("t,robot,x,y\n", "no data rows"),
    ],
)
def test_csv_errors_name_file_line_and_column(tmp_path: Path, text: str, pattern: str) -> None:
    p = write(tmp_path, text, "team.csv")
    with pytest.raises(TrajectoryError, match=pattern):
        load_team_trajectory(p, team())


def test_json_rows_with_a_robot_key(tmp_path: Path) -> None:
    t, states, _ = rollout()
    rows = [
        {"t": float(t[k]), "robot": r, "x": float(states[r][k, 0]), "y": float(states[r][k, 1])}
        for r in ("r1", "r2")
        for k in range(len(t))
    ]
    p = write(tmp_path, rows)
    assert sniff_team(p)
    _, _, s2, _ = load_team_trajectory(p, team())
    assert s2["r2"].shape == (len(t), 2)


@pytest.mark.parametrize(
    ("mutate", "pattern"),
    [
        (lambda d: d.update(format="stlctl.trajectory/3"), "expected 'stlctl.trajectory/2'"),
        (lambda d: d.pop("robots"), "missing key 'robots'"),
        (lambda d: d["robots"]["r1"]["states"].pop(), r"robots\.r1\.states': expected 7 rows"),
        (lambda d: d["robots"]["r2"].pop("controls"), "controls given for some robots only"),
        (lambda d: d["robots"]["r1"]["controls"][2].append(1), r"controls\[2\]'"),
        (lambda d: d.update(tau=0.25), "does not match the period"),
        (lambda d: d.pop("mission"), "no embedded 'mission'"),
        (lambda d: d["mission"].update(separation=-1), "at 'separation'"),
    ],
)
def test_format_2_errors(tmp_path: Path, mutate: Any, pattern: str) -> None:
    t, states, controls = rollout()
    data = team_trajectory_dict(team(), t, states, controls)
    mutate(data)
    with pytest.raises(Exception, match=pattern) as err:
        load_team_trajectory(write(tmp_path, data))
    from stlctl.errors import StlctlError

    assert isinstance(err.value, StlctlError)


def test_sniff_leaves_one_robot_files_alone(tmp_path: Path) -> None:
    assert not sniff_team(write(tmp_path, {"format": "stlctl.trajectory/1"}))
    assert not sniff_team(write(tmp_path, [[0, 1, 2]]))
    assert not sniff_team(write(tmp_path, "t,x,y\n0,1,2\n", "a.csv"))
    assert not sniff_team(write(tmp_path, "{not json", "b.json"))
    assert not sniff_team(tmp_path / "missing.json")


# ------------------------------------------------------------------------------ the CLI


def test_cli_check_judges_a_format_2_file(tmp_path: Path) -> None:
    t, states, controls = rollout(y2=2.5)  # they pass 0.5 m apart; 0.5 needed
    p = write_team_trajectory(tmp_path / "trajectory.json", team(2.5), t, states, controls)
    res = runner.invoke(app, ["check", str(p)])
    assert res.exit_code == 0, res.output
    assert "r1-r2" in res.output and "satisfied" in res.output
    res = runner.invoke(app, ["check", str(p), "--json"])
    assert res.exit_code == 0
    out = json.loads(res.stdout)
    assert out["satisfied"] and out["mission"] == "duo"
    assert out["closest"]["pair"] == ["r1", "r2"] and out["closest"]["distance"] == 0.5


def test_cli_check_names_the_pair_and_time_of_a_collision(tmp_path: Path) -> None:
    t, states, controls = rollout(y2=2.0)  # head on: they meet at t = 2 (x = 5)
    p = write_team_trajectory(tmp_path / "trajectory.json", team(), t, states, controls)
    res = runner.invoke(app, ["check", str(p), "--json"])
    assert res.exit_code == 1
    out = json.loads(res.stdout)
    assert not out["satisfied"]
    assert out["closest"]["t"] == 2.0 and out["closest"]["distance"] == 0.0
    assert any("'r1' and 'r2' come 0 m apart at t = 2" in r for r in out["reasons"])


def test_cli_check_reads_team_csv_with_a_team_mission(tmp_path: Path) -> None:
    t, states, _ = rollout(y2=3.0)
    lines = ["t,robot,x,y"] + [
        f"{t[k]},{r},{states[r][k, 0]},{states[r][k, 1]}" for r in ("r1", "r2") for k in range(7)
    ]
    p = write(tmp_path, "\n".join(lines) + "\n", "team.csv")
    mission = tmp_path / "duo.yaml"
    mission.write_text(yaml.safe_dump(TEAM))
    res = runner.invoke(app, ["check", str(p), "--mission", str(mission)])
    assert res.exit_code == 0, res.output
    res = runner.invoke(app, ["check", str(p)])
    assert res.exit_code == 2 and "carries no mission" in res.output
    one = tmp_path / "one.csv"
    one.write_text("t,x,y\n0,1,2\n")
    res = runner.invoke(app, ["check", str(one), "--mission", str(mission)])
    assert res.exit_code == 2 and "is a team mission" in res.output


def test_cli_check_refuses_a_team_file_against_a_one_robot_mission(tmp_path: Path) -> None:
    t, states, controls = rollout()
    p = write_team_trajectory(tmp_path / "trajectory.json", team(), t, states, controls)
    root = Path(__file__).resolve().parents[1]
    res = runner.invoke(
        app, ["check", str(p), "--mission", str(root / "missions" / "either-or.yaml")]
    )
    assert res.exit_code == 2 and "needs a team mission" in res.output


def test_team_summary_for_validate(capsys: pytest.CaptureFixture[str]) -> None:
    from stlctl.team.cli import print_team_summary, team_summary
    from stlctl.team.mission import load_any

    m = load_any(Path(__file__).resolve().parents[1] / "missions" / "teams" / "cover-sites-3.yaml")
    s = team_summary(m)
    json.dumps(s)
    assert s["K"] == 700 and set(s["robots"]) == {"r1", "r2", "r3"}  # type: ignore[arg-type]
    print_team_summary(m)
    out = capsys.readouterr().out
    assert "ok cover-sites-3 (team)" in out and "allocate" in out and "task r3" in out
