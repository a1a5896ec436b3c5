"""Team missions with a hand-written witness (tests/data/teams/witness.py): the committed
CSV is the generator's, ``stlctl check`` accepts it, and the certifier never calls the
mission infeasible."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from stlctl.cli.app import app
from stlctl.team.mission import load_any
from stlctl.team.steps import certify_team

ROOT = Path(__file__).resolve().parents[1]
DATA = Path(__file__).parent / "data" / "teams"
CASES = {"corridor-3": ROOT / "missions" / "teams" / "corridor-3.yaml"}
runner = CliRunner()


@pytest.mark.parametrize("name", sorted(CASES))
def test_the_team_witness_is_accepted_by_check(name: str) -> None:
    from tests.data.teams.witness import WITNESSES

    csv = DATA / f"{name}.csv"
    assert csv.read_text() == WITNESSES[name]()  # the committed file is the generator's
    res = runner.invoke(app, ["check", str(csv), "-m", str(CASES[name]), "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["satisfied"] is True


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_team_mission_with_a_witness_is_not_certified_infeasible(name: str) -> None:
    assert certify_team(load_any(CASES[name])) is None


def test_the_corridor_takes_one_robot_at_a_time() -> None:
    """The witness's claim: two robots cannot pass side by side in the corridor (the centres'
    band there is narrower than the distance two robots need)."""
    team = load_any(CASES["corridor-3"])
    band = (2.9 - 2.1) - 2 * (team.robots["r1"].radius + team.optimizer.margin)
    assert band < team.required_distance("r1", "r2")
