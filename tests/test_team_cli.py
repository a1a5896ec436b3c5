"""Team missions through the CLI habits of one-robot missions: ``-`` for stdin, ``--set``, and
``decompose`` (the team's split, then each robot's local tasks)."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from stlctl.cli import app

ROOT = Path(__file__).resolve().parents[1]
DOOR = ROOT / "missions" / "teams" / "door-swap.yaml"
MEET = ROOT / "missions" / "teams" / "patrol-meet.yaml"
runner = CliRunner()


def test_team_from_stdin_solves(tmp_path: Path) -> None:
    out = tmp_path / "o"
    r = runner.invoke(
        app, ["solve", "-", "-o", str(out), "--no-plots", "-q"], input=DOOR.read_text()
    )
    assert r.exit_code == 0, r.output
    report = json.loads((out / "report.json").read_text())
    assert report["status"] == "solved"
    assert json.loads((out / "trajectory.json").read_text())["format"] == "stlctl.trajectory/2"


def test_team_set_override_reaches_the_solve(tmp_path: Path) -> None:
    out = tmp_path / "o"
    r = runner.invoke(
        app,
        ["solve", str(DOOR), "--set", "separation=0.2", "-o", str(out), "--no-plots", "-q"],
    )
    assert r.exit_code == 0, r.output
    mission = (out / "mission.yaml").read_text()
    assert "separation: 0.2" in mission


def test_team_set_bad_value_names_the_robot_and_the_set() -> None:
    r = runner.invoke(app, ["validate", str(DOOR), "--set", "robots.r1.radius=-1"])
    assert r.exit_code == 2
    assert "robots.r1.radius" in r.output and "robot 'r1'" in r.output
    assert "--set robots.r1.radius=-1" in r.output


def test_team_validate_from_stdin() -> None:
    r = runner.invoke(app, ["validate", "-"], input=DOOR.read_text())
    assert r.exit_code == 0, r.output
    assert "(team)" in r.output and "<stdin>" in r.output


def test_team_decompose_shows_joint_task_and_each_robot() -> None:
    r = runner.invoke(app, ["decompose", str(MEET)])
    assert r.exit_code == 0, r.output
    assert "joint task F[26,40] G[0,3] (r1.hall & r2.hall)" in r.output
    assert "robot r1" in r.output and "robot r2" in r.output
    assert "local tasks" in r.output
    j = runner.invoke(app, ["decompose", "--json", str(MEET)])
    data = json.loads(j.output)
    assert set(data["robots"]) == {"r1", "r2"}
    assert data["team"]["joints"][0]["robots"] == ["r1", "r2"]
    assert all(d["local_tasks"] for d in data["robots"].values())


def test_team_batch_set_and_resume(tmp_path: Path) -> None:
    out = tmp_path / "b"
    args = ["batch", str(DOOR), "-o", str(out), "-j", "1", "--json"]
    first = runner.invoke(app, [*args, "--set", "separation=0.15"])
    assert first.exit_code == 0, first.output
    (folder,) = (out / "door-swap").glob("seed-*")
    assert "separation: 0.15" in (folder / "mission.yaml").read_text()
    again = runner.invoke(app, [*args, "--set", "separation=0.15", "--resume"])
    assert again.exit_code == 0, again.output
    assert json.loads(again.stdout)["runs"][0]["resumed"] is True
    changed = runner.invoke(app, [*args, "--resume"])  # another mission: solved again
    assert changed.exit_code == 0, changed.output
    assert json.loads(changed.stdout)["runs"][0]["resumed"] is False


def test_team_failure_keeps_only_a_solved_result_of_the_same_mission(tmp_path: Path) -> None:
    """issue 20, part 4: a failed team solve keeps the earlier solved folder for the same
    mission (its report goes to last-failure.json) and replaces it for another one."""
    out = tmp_path / "o"
    base = ["solve", str(DOOR), "-o", str(out), "--no-plots", "-q"]
    assert runner.invoke(app, base).exit_code == 0
    before = (out / "trajectory.json").read_bytes()
    same = runner.invoke(app, [*base, "--time-limit", "1e-6"])
    assert same.exit_code == 1
    assert (out / "trajectory.json").read_bytes() == before
    assert json.loads((out / "report.json").read_text())["status"] == "solved"
    assert json.loads((out / "last-failure.json").read_text())["status"] != "solved"
    other = runner.invoke(app, [*base, "--time-limit", "1e-6", "--set", "separation=0.2"])
    assert other.exit_code == 1
    assert json.loads((out / "report.json").read_text())["status"] != "solved"
    assert not (out / "trajectory.json").exists() and not (out / "last-failure.json").exists()
    assert "separation: 0.2" in (out / "mission.yaml").read_text()
