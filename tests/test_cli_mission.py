"""``stlctl validate`` and ``stlctl schema`` through Typer's CliRunner (DESIGN §5)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from stlctl.cli import app
from stlctl.mission import load_mission_file, mission_schema, mission_to_dict

ROOT = Path(__file__).resolve().parents[1]
MISSIONS = sorted((ROOT / "missions").glob("*.yaml"))
runner = CliRunner()


def test_validate_prints_a_summary() -> None:
    path = ROOT / "missions" / "paper-scenario-1.yaml"
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.output
    out = result.stdout
    assert "ok paper-scenario-1" in out
    assert "box [0, 0, 10, 6]" in out
    assert "tau        0.1 s" in out
    assert "K = 600 steps" in out
    assert "obstacles  5" in out
    assert "regions    6: p1, p2, p3, p4, p5, p6" in out
    assert "G[0,10] F[0,10] (p1 & p2) & !p4 U[0,30] p3 & G[30,46] F[0,4] p5 & F[0,60] p6" in out
    assert result.stderr == ""


@pytest.mark.parametrize("path", MISSIONS, ids=lambda p: p.stem)
def test_validate_every_mission(path: Path) -> None:
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.output
    assert f"ok {path.stem}" in result.stdout and "warning" not in result.stderr


def test_validate_json_is_one_object_with_the_normalised_mission() -> None:
    path = ROOT / "missions" / "mixed-shapes.yaml"
    result = runner.invoke(app, ["validate", str(path), "--json"])
    assert result.exit_code == 0, result.output
    obj = json.loads(result.stdout)
    assert obj["valid"] is True and obj["name"] == "mixed-shapes" and obj["K"] == 450
    assert obj["regions"] == ["well", "pond", "dock", "home"] and obj["obstacles"] == 4
    assert obj["mission"] == mission_to_dict(load_mission_file(path))


def test_validate_bad_file_exits_2_with_file_line_and_key(tmp_path: Path) -> None:
    p = tmp_path / "bad.yaml"
    p.write_text(
        "workspace: {box: [0, 0, 10, 6]}\ntau: 0.1\nrobot:\n  start: [0.5, 0.5]\n"
        "regions: {p1: {box: [1, 1, 2, 2]}}\nspec: F[0,10] p1\n"
    )
    result = runner.invoke(app, ["validate", str(p)])
    assert result.exit_code == 2
    assert f"error: {p}:4 at 'robot.start': expected a list of 3 numbers" in result.stderr
    assert "Traceback" not in result.output and result.stdout == ""


def test_validate_spec_error_shows_the_caret(tmp_path: Path) -> None:
    p = tmp_path / "bad.yaml"
    p.write_text(
        "workspace: {box: [0, 0, 10, 6]}\ntau: 0.1\nrobot: {start: [0.5, 0.5, 0]}\n"
        "regions: {p1: {box: [1, 1, 2, 2]}}\nspec: 'F[0,10] (p1 |'\n"
    )
    result = runner.invoke(app, ["validate", str(p)])
    assert result.exit_code == 2
    assert f"{p}:5 at 'spec': STL syntax error" in result.stderr
    assert "\n  F[0,10] (p1 |\n" in result.stderr and "^" in result.stderr


def test_validate_missing_file_exits_2(tmp_path: Path) -> None:
    result = runner.invoke(app, ["validate", str(tmp_path / "none.yaml")])
    assert result.exit_code == 2 and "no such file" in result.stderr


def test_validate_warnings_go_to_stderr_and_exit_0(tmp_path: Path) -> None:
    p = tmp_path / "warn.yaml"
    p.write_text(
        "workspace: {box: [0, 0, 10, 6]}\ntau: 0.1\nrobot: {start: [0.5, 0.5, 0]}\n"
        "regions: {p1: {box: [9, 5, 11, 7]}}\nspec: F[0,10.05] p1\n"
    )
    result = runner.invoke(app, ["validate", str(p)])
    assert result.exit_code == 0, result.output
    assert "warning:" in result.stderr and "region 'p1' lies partly outside" in result.stderr
    assert "rounded to [0,10]" in result.stderr
    assert "ok warn" in result.stdout


def test_schema_prints_the_json_schema() -> None:
    result = runner.invoke(app, ["schema"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout) == mission_schema()
