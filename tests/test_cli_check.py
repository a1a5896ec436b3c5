"""``stlctl check`` through Typer's CliRunner: exit codes 0/1/2, the table, ``--json``."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import Result
from typer.testing import CliRunner

from stlctl.cli import app

runner = CliRunner()

MISSION = {
    "name": "cli-check",
    "workspace": {"box": [0, 0, 10, 6]},
    "tau": 0.5,
    "robot": {"start": [0.5, 1.0, 0.0], "v": [-4, 4], "omega": [-1, 1]},
    "obstacles": [{"box": [4.0, 2.0, 5.0, 4.0]}],
    "regions": {
        "goal": {"polygon": [[6, 0], [9, 0], [9, 2], [7.5, 3], [6, 2]]},
        "hazard": {"box": [2, 4, 3, 5]},
    },
    "spec": "F[0,3] goal & G[0,3] !hazard",
}

MISSION_YAML = """\
name: cli-check
workspace: {box: [0, 0, 10, 6]}
tau: 0.5
robot: {start: [0.5, 1.0, 0.0], v: [-4, 4], omega: [-1, 1]}
obstacles:
  - {box: [4.0, 2.0, 5.0, 4.0]}
regions:
  goal: {polygon: [[6, 0], [9, 0], [9, 2], [7.5, 3], [6, 2]]}
  hazard: {box: [2, 4, 3, 5]}
spec: "F[0,3] goal & G[0,3] !hazard"
"""


def rollout(v: float, w: float = 0.0, steps: int = 6) -> dict[str, object]:
    """A trajectory.json dict following eq. (23) from the mission's start."""
    s = np.array([0.5, 1.0, 0.0])
    states = [s]
    for _ in range(steps):
        s = s + 0.5 * np.array([v * math.cos(s[2]), v * math.sin(s[2]), w])
        states.append(s)
    return {
        "format": "stlctl.trajectory/1",
        "tau": 0.5,
        "t": [0.5 * k for k in range(steps + 1)],
        "states": np.asarray(states).tolist(),
        "controls": [[v, w]] * steps,
        "mission": MISSION,
    }


def write(tmp_path: Path, name: str, content: str | dict | list) -> Path:
    p = tmp_path / name
    p.write_text(content if isinstance(content, str) else json.dumps(content), encoding="utf-8")
    return p


def run(*args: str | Path) -> Result:
    return runner.invoke(app, ["check", *map(str, args)])


def no_traceback(result: Result) -> None:
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)


def test_satisfied_table_exit_0(tmp_path: Path) -> None:
    p = write(tmp_path, "trajectory.json", rollout(2.0))
    result = run(p)
    assert result.exit_code == 0, result.output
    out = result.stdout
    assert "F[0,3] goal" in out and "G[0,3] !hazard" in out
    assert "satisfied" in out and "NOT satisfied" not in out
    assert "collisions: none" in out


def test_satisfied_json_exit_0(tmp_path: Path) -> None:
    p = write(tmp_path, "trajectory.json", rollout(2.0))
    result = run(p, "--json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)  # exactly one JSON object on stdout
    assert data["satisfied"] is True
    assert data["robustness"] == pytest.approx(0.5)
    assert [s["spec"] for s in data["subtasks"]] == ["F[0,3] goal", "G[0,3] !hazard"]
    assert data["collisions"] == [] and data["dynamics_error"] == pytest.approx(0, abs=1e-12)
    assert data["mission"] == "cli-check"


def test_violation_exit_1(tmp_path: Path) -> None:
    p = write(tmp_path, "trajectory.json", rollout(1.0))  # stops at x = 3.5
    result = run(p, "--json")
    assert result.exit_code == 1
    data = json.loads(result.stdout)
    assert data["satisfied"] is False and data["robustness"] == pytest.approx(-2.5)
    table = run(p)
    assert table.exit_code == 1 and "NOT satisfied" in table.stdout


def test_collision_and_bounds_and_dynamics_exit_1(tmp_path: Path) -> None:
    traj = rollout(2.0)
    # a straight line at y = 3 crossing the obstacle between samples
    traj["states"] = [[0.5 + k, 3.0, 0.0] for k in range(7)]
    traj["mission"] = {**MISSION, "robot": {**MISSION["robot"], "start": [0.5, 3.0, 0.0]}}
    result = run(write(tmp_path, "hit.json", traj), "--json")
    assert result.exit_code == 1
    data = json.loads(result.stdout)
    assert [c["segment"] for c in data["collisions"]] == [3, 4]  # x 3.5-4.5 and 4.5-5.5
    fast = rollout(2.0)
    fast["controls"] = [[5.0, 0.0]] * 6
    data = json.loads(run(write(tmp_path, "fast.json", fast), "--json").stdout)
    assert data["bound_violations"][0]["input"] == "v"
    assert data["dynamics_error"] > 1e-6
    table = run(write(tmp_path, "fast2.json", fast))
    assert table.exit_code == 1
    assert "input bounds" in table.stdout and "eq. (23) broken" in table.stdout


def test_csv_with_mission_file(tmp_path: Path) -> None:
    m = write(tmp_path, "m.yaml", MISSION_YAML)
    csv = "t,x,y\n" + "".join(f"{0.5 * k},{0.5 + k},1\n" for k in range(7))
    result = run(write(tmp_path, "traj.csv", csv), "--mission", m, "--json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["satisfied"] is True and data["dynamics_error"] is None
    short = "t,x,y\n" + "".join(f"{0.5 * k},{0.5 + k},1\n" for k in range(3))
    result = run(write(tmp_path, "short.csv", short), "--mission", m)
    assert result.exit_code == 1
    assert "before the spec's horizon" in result.stderr


def test_json_rows_with_mission_and_override(tmp_path: Path) -> None:
    m = write(tmp_path, "m.yaml", MISSION_YAML.replace("F[0,3] goal", "F[0,3] hazard"))
    rows = [{"t": 0.5 * k, "x": 0.5 + k, "y": 1.0} for k in range(7)]
    result = run(write(tmp_path, "rows.json", rows), "-m", m, "--json")
    assert result.exit_code == 1  # hazard never reached, and !hazard
    # --mission overrides the embedded one
    p = write(tmp_path, "trajectory.json", rollout(2.0))
    assert run(p).exit_code == 0
    assert run(p, "--mission", m).exit_code == 1


BAD = [
    ("nope.json", None, "no such file"),
    ("empty.csv", "", "empty"),
    ("bad.json", '{"format": "stlctl.trajectory/1", "t": [0, 0.5,', "invalid JSON"),
    ("rows.csv", "t,x,y\n0,1,1\n", "--mission"),
    ("cols.csv", "t,x\n0,1\n", "missing column 'y'"),
    ("nan.csv", "t,x,y\n0,1,nan\n", "finite"),
    ("fmt.json", '{"format": "x"}', "unsupported"),
    (
        "nomission.json",
        {"format": "stlctl.trajectory/1", "tau": 0.5, "t": [0], "states": [[0, 0]]},
        "--mission",
    ),
    ("weird.json", "42", "expected a JSON object"),
]


@pytest.mark.parametrize(("name", "content", "fragment"), BAD)
def test_bad_input_exit_2(
    tmp_path: Path, name: str, content: str | dict | None, fragment: str
) -> None:
    p = tmp_path / name if content is None else write(tmp_path, name, content)
    for extra in ([], ["--json"]):
        result = run(p, *extra)
        assert result.exit_code == 2, result.output
        assert fragment in result.stderr
        assert result.stdout == ""
        no_traceback(result)


def test_bad_embedded_mission_and_bad_mission_file_exit_2(tmp_path: Path) -> None:
    traj = rollout(2.0)
    traj["mission"] = {**MISSION, "spec": "F[0,3] goall"}
    result = run(write(tmp_path, "t.json", traj))
    assert result.exit_code == 2 and "goall" in result.stderr
    no_traceback(result)
    csv = write(tmp_path, "t.csv", "t,x,y\n0,1,1\n")
    result = run(csv, "--mission", tmp_path / "missing.yaml")
    assert result.exit_code == 2 and "missing.yaml" in result.stderr
    no_traceback(result)
    bad_times = rollout(2.0)
    bad_times["t"] = [0, 0.5, 1.0, 1.2, 2.0, 2.5, 3.0]
    result = run(write(tmp_path, "times.json", bad_times))
    assert result.exit_code == 2 and "'t[3]'" in result.stderr
    no_traceback(result)
