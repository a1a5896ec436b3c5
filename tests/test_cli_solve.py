"""End to end through the CLI: solve every mission, then check agrees (issue 4)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner, Result

from stlctl.cli import app
from stlctl.mission import load_mission_file

from .conftest import DATA, MISSIONS, ROOT

runner = CliRunner()


def _solve(*args: str | Path) -> Result:
    return runner.invoke(app, ["solve", *map(str, args)])


@pytest.mark.parametrize("path", MISSIONS, ids=lambda p: p.stem)
def test_solve_then_check(path, tmp_path):
    out = tmp_path / "out"
    r = runner.invoke(app, ["solve", str(path), "-o", str(out), "--no-plots", "-q", "--seed", "1"])
    assert r.exit_code == 0, r.output
    report = json.loads((out / "report.json").read_text())
    assert report["status"] == "solved" and report["robustness"] >= 0
    assert report["seed"] == 1 and report["path_length"] > 0
    for name in ("mission.yaml", "decomposition.json", "plan.json", "trajectory.json"):
        assert (out / name).is_file()
    traj = json.loads((out / "trajectory.json").read_text())
    assert traj["format"] == "stlctl.trajectory/1"
    K = max(report["K"], load_mission_file(path).K)  # the spec's horizon, held to if shorter
    assert len(traj["t"]) == len(traj["states"]) == K + 1 and len(traj["controls"]) == K
    r = runner.invoke(app, ["check", str(out / "trajectory.json"), "--json"])
    verdict = json.loads(r.stdout)
    assert r.exit_code == 0, r.output  # revealed moving obstacles too: solve plans around all
    assert verdict["satisfied"] is True and verdict["moving_collisions"] == []
    assert verdict["collisions"] == []
    assert abs(verdict["robustness"] - report["robustness"]) < 1e-6


def test_demo_mission_with_plots_and_json(tmp_path):
    out = tmp_path / "s1"
    r = _solve(ROOT / "missions" / "paper-scenario-1.yaml", "-o", out, "--json")
    assert r.exit_code == 0, r.output
    report = json.loads(r.stdout)
    assert report["status"] == "solved"
    assert set(report["seconds"]) >= {"decompose", "sample", "stitch", "corridor", "optimise"}
    for png in ("plan.png", "controls.png", "trajectory.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    plan = json.loads((out / "plan.json").read_text())
    assert len(plan["waypoints"]) == 601 and plan["waypoints"][0][0] == 0
    assert all(len(p) == 2 and isinstance(p[0], int) for p in plan["pairs"])


def test_stop_after_stitch(tmp_path):
    out = tmp_path / "st"
    r = _solve(
        ROOT / "missions" / "paper-scenario-3.yaml", "-o", out, "--stop-after", "stitch", "-q"
    )
    assert r.exit_code == 0, r.output
    names = {p.name for p in out.iterdir()}
    assert {"decomposition.json", "report.json", "plan.json", "plan.png"} <= names
    assert "trajectory.json" not in names
    plan = json.loads((out / "plan.json").read_text())
    assert len(plan["waypoints"]) == 501 and plan["local_tasks"]
    assert json.loads((out / "report.json").read_text())["stopped_after"] == "stitch"


def test_infeasible_exit_1_names_the_subtask_and_certificate(tmp_path):
    out = tmp_path / "inf"
    r = _solve(DATA / "infeasible-out-of-reach.yaml", "-o", out, "--time-limit", "5")
    assert r.exit_code == 1
    report = json.loads((out / "report.json").read_text())
    assert report["status"] == "infeasible" and report["reason"] == "unreachable"
    assert report["failed_subtasks"] == ["F[0,2] goal"]
    assert report["certificate"]["kind"] == "too_far"
    assert report["certificate"]["subtask"] == "F[0,2] goal"
    assert "infeasible (certificate: too_far): F[0,2] goal cannot be met" in r.output


def test_failed_run_keeps_an_earlier_solved_result_of_the_same_mission(tmp_path):
    out, reach = tmp_path / "keep", DATA / "batch" / "reach.yaml"
    ok = _solve(reach, "-o", out, "--no-plots", "-q")
    assert ok.exit_code == 0, ok.output
    before = (out / "trajectory.json").read_bytes()
    bad = _solve(reach, "-o", out, "-q", "--time-limit", "0.000001")  # same mission, no time
    assert bad.exit_code == 1
    assert "->" in bad.stderr and "last-failure.json" in bad.stderr  # -q still says why
    assert (out / "trajectory.json").read_bytes() == before
    assert json.loads((out / "report.json").read_text())["status"] == "solved"
    assert json.loads((out / "last-failure.json").read_text())["status"] != "solved"


def test_failed_run_replaces_a_solved_result_of_another_mission(tmp_path):
    """A solved result stays only for its own mission: another file, or the same file with
    another spec, replaces the folder with the failure (issue 20, part 4)."""
    out, reach = tmp_path / "replace", DATA / "batch" / "reach.yaml"
    assert _solve(reach, "-o", out, "--no-plots", "-q").exit_code == 0
    bad = _solve(DATA / "infeasible-out-of-reach.yaml", "-o", out, "-q")
    assert bad.exit_code == 1
    report = json.loads((out / "report.json").read_text())
    assert report["status"] == "infeasible" and report["mission"] == "infeasible-out-of-reach"
    assert not (out / "trajectory.json").exists() and not (out / "last-failure.json").exists()
    assert "infeasible-out-of-reach" in (out / "mission.yaml").read_text()

    assert _solve(reach, "-o", out, "--no-plots", "-q").exit_code == 0
    spec = _solve(reach, "-o", out, "-q", "--set", "spec=F[0,3] goal", "--time-limit", "1e-6")
    assert spec.exit_code == 1
    assert json.loads((out / "report.json").read_text())["status"] != "solved"
    assert not (out / "trajectory.json").exists() and not (out / "last-failure.json").exists()
    assert "F[0,3] goal" in (out / "mission.yaml").read_text()


def test_same_seed_byte_identical_trajectory(tmp_path):
    m = str(ROOT / "missions" / "paper-scenario-2.yaml")
    for d in ("a", "b"):
        r = _solve(m, "-o", tmp_path / d, "--no-plots", "-q", "--seed", "5")
        assert r.exit_code == 0
    a = (tmp_path / "a" / "trajectory.json").read_bytes()
    assert a == (tmp_path / "b" / "trajectory.json").read_bytes()


def test_bad_stage_and_bad_file_exit_2(tmp_path):
    r = runner.invoke(app, ["solve", str(MISSIONS[0]), "--stop-after", "nope"])
    assert r.exit_code == 2
    r = runner.invoke(app, ["solve", str(tmp_path / "missing.yaml")])
    assert r.exit_code == 2 and "Traceback" not in r.output


def test_decompose_json_and_table():
    path = str(ROOT / "missions" / "paper-scenario-1.yaml")
    r = runner.invoke(app, ["decompose", path, "--json"])
    assert r.exit_code == 0
    d = json.loads(r.stdout)
    assert d["breakpoints"] == [0, 20, 30, 50, 60] and d["K"] == 600 and d["horizon"] == 60
    assert [lt["interval"] for lt in d["local_tasks"]] == [[0, 20], [20, 30], [30, 50], [50, 60]]
    assert d["local_tasks"][1]["subtasks"] == ["!p4 U[0,30] p3 on [20,30]"]
    r = runner.invoke(app, ["decompose", path])
    assert r.exit_code == 0 and "local tasks" in r.stdout and "G[30,46] F[0,4] p5" in r.stdout


def test_decompose_refuses_outside_fragment(tmp_path):
    src = (ROOT / "missions" / "paper-scenario-3.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(src.replace('spec: "', 'spec: "!(p1 U[0,2] p2) & ', 1))
    r = runner.invoke(app, ["decompose", str(bad)])
    assert r.exit_code == 2 and "no known strengthening" in r.output
    r = runner.invoke(app, ["solve", str(bad), "-q", "-o", str(tmp_path / "o")])
    assert r.exit_code == 2


def test_python_api_returns_values():
    import stlctl

    r = stlctl.solve(ROOT / "missions" / "paper-scenario-3.yaml", seed=3)
    assert r.solved and r.states.shape == (501, 3) and r.controls.shape == (500, 2)
    assert r.check.satisfied and r.report()["status"] == "solved"
    m = stlctl.load_mission_file(ROOT / "missions" / "paper-scenario-3.yaml")
    again = stlctl.solve(m, seed=3)
    assert (again.states == r.states).all()


def test_set_planner_time_limit_zero_is_no_limit_like_the_option(tmp_path):
    """issue 20, part 5: ``--time-limit 0`` meant no limit, ``--set planner.time_limit=0`` was
    refused."""
    out = tmp_path / "o"
    reach = DATA / "batch" / "reach.yaml"
    r = _solve(reach, "--set", "planner.time_limit=0", "-o", out, "--no-plots", "-q")
    assert r.exit_code == 0, r.output
    assert json.loads((out / "report.json").read_text())["status"] == "solved"
    v = runner.invoke(app, ["validate", str(reach), "--set", "planner.time_limit=0", "--json"])
    assert v.exit_code == 0, v.output
