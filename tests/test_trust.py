"""Issue 20, part 1: ``infeasible`` means proved (a certificate on the original spec);
every other failure is ``unsolved`` with a reason.

- missions with a witness that ``stlctl check`` accepts never end ``infeasible``
  (tests/data/trust/: a response with a doorway, a charger patrol team, a one-robot case
  walled off by a strengthening);
- the certifier (:mod:`stlctl.planner.certify`) on small cases, at the edges where a wrong
  certificate would come from: closed boundaries, the planner's margins, walls that end
  early, the speed margin;
- ``report.json``'s ``certificate``; ``expect:`` in missions, batch and JUnit.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from stlctl.cli.app import app
from stlctl.errors import MissionError, Reason, Status
from stlctl.mission import load_mission, load_mission_file
from stlctl.planner.certify import certify
from stlctl.team.mission import load_any
from stlctl.team.steps import certify_team, solve_any

from .conftest import INFEASIBLE, ROOT

TRUST = Path(__file__).parent / "data" / "trust"
CASES = ["response-doorway", "charger-team", "charger-one"]
runner = CliRunner()


# ----------------------------------------------------------------------------- witnesses


@pytest.mark.parametrize("name", CASES)
def test_the_witness_is_accepted_by_check(name: str) -> None:
    from tests.data.trust.witness import WITNESSES

    csv = TRUST / f"{name}.csv"
    assert csv.read_text() == WITNESSES[name]()  # the committed file is the generator's
    res = runner.invoke(app, ["check", str(csv), "-m", str(TRUST / f"{name}.yaml"), "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["satisfied"] is True


@pytest.mark.parametrize("name", CASES)
def test_a_mission_with_a_witness_is_never_infeasible(name: str) -> None:
    """Solved, or unsolved with a reason that is not a proof; never infeasible."""
    res = solve_any(TRUST / f"{name}.yaml", time_limit=2.5)
    assert res.status in (Status.SOLVED, Status.UNSOLVED), (res.status, res.message)
    assert res.certificate is None
    rep = res.report()
    assert rep["status"] == res.status.value and rep["certificate"] is None
    if res.status == Status.UNSOLVED:
        assert res.reason in (
            Reason.PLANNER_BUDGET,
            Reason.TIME_LIMIT,
            Reason.OPTIMISER_FAILED,
            Reason.SELF_CHECK_FAILED,
            Reason.UNSCHEDULABLE,
        ), res.reason
        assert res.message.startswith("no "), res.message  # "no trajectory/team plan found"


def test_the_certifier_finds_nothing_in_the_witnessed_missions() -> None:
    for name in CASES:
        m = load_any(TRUST / f"{name}.yaml")
        cert = certify_team(m) if hasattr(m, "robots") else certify(m)
        assert cert is None, (name, cert)


# ----------------------------------------------------------------------------- the two in missions/


@pytest.mark.parametrize("path", INFEASIBLE, ids=lambda p: p.stem)
def test_the_infeasible_missions_carry_a_certificate(path: Path, tmp_path: Path) -> None:
    m = load_mission_file(path)
    assert m.expect == "infeasible"
    out = tmp_path / "out"
    res = runner.invoke(app, ["solve", str(path), "-o", str(out), "-q"])
    assert res.exit_code == 1
    rep = json.loads((out / "report.json").read_text())
    assert rep["status"] == "infeasible" and rep["reason"] == "unreachable"
    cert = rep["certificate"]
    assert cert["kind"] in ("disconnected", "too_far") and cert["subtask"] and cert["message"]
    assert cert["subtask"] in rep["message"]


# ----------------------------------------------------------------------------- the certifier


def _mission(spec: str, **kw: Any) -> Any:
    data: dict[str, Any] = {
        "workspace": {"box": [0, 0, 10, 6]},
        "tau": 0.1,
        "robot": {"start": [1.0, 1.0, 0.0], "v": [-1, 1], "omega": [-1, 1], "radius": 0.2},
        "regions": {
            "p": {"box": [4.0, 0.0, 6.0, 6.0]},  # a strip across the workspace
            "goal": {"box": [8.0, 0.5, 9.0, 1.5]},
            "a": {"box": [0.5, 0.5, 1.5, 1.5]},
            "b": {"box": [3.0, 3.0, 4.0, 4.0]},
            "q": {"box": [2.0, 0.5, 3.0, 1.5]},
        },
        "spec": spec,
    }
    data.update(kw)
    return load_mission(data)


def test_a_target_out_of_reach_in_time_is_too_far() -> None:
    cert = certify(_mission("F[0,5] goal"))  # 7 m at 1 m/s
    assert cert is not None and cert.kind == "too_far" and cert.subtask == "F[0,5] goal"
    assert certify(_mission("F[0,8] goal")) is None  # 7.0 m in 8 s is fine


def test_too_far_prints_the_distance_and_the_reach_apart() -> None:
    """A goal 10.02 m away with 10 m of reach said "it is 10 m ..., further than v_max x
    20 s = 10 m" (3 significant digits each): the numbers must show the gap."""
    cert = certify(
        load_mission(
            {
                "workspace": {"box": [0, 0, 12, 2]},
                "tau": 0.1,
                "robot": {"start": [0.5, 1.0, 0.0], "v": [-0.5, 0.5], "omega": [-1, 1]},
                "regions": {"goal": {"box": [10.52, 0.5, 11.9, 1.5]}},
                "spec": "F[0,20] goal",
            }
        )
    )
    assert cert is not None and cert.kind == "too_far"
    assert "it is 10.02 m from the start" in cert.message
    assert "v_max x 20 s = 10 m" in cert.message


def test_the_real_v_max_not_the_speed_margin() -> None:
    """7 m in 7.5 s needs 0.93 m/s: out of the planner's 0.6 v_max, but not of v_max."""
    m = _mission("F[0,7.5] goal", planner={"speed_margin": 0.6})
    assert certify(m) is None


def test_a_wall_of_the_spec_walls_off_only_while_it_holds() -> None:
    walled = certify(_mission("G[0,20] !p & F[0,20] goal"))
    assert walled is not None and walled.kind == "disconnected"
    assert "walled off" in walled.message and walled.subtask == "F[0,20] goal"
    assert certify(_mission("G[0,10] !p & F[0,20] goal")) is None  # the wall ends first


def test_touching_a_forbidden_region_is_allowed() -> None:
    """Closed boundaries: on p's edge both p and !p hold, so the robot may sit on it."""
    assert certify(_mission("G[0,10] !q & F[2,5] q")) is None


def test_g_from_zero_with_the_start_outside() -> None:
    cert = certify(_mission("G[0,5] b"))
    assert cert is not None and cert.kind == "start_outside"
    assert certify(_mission("G[0,5] a")) is None  # the start is inside a
    assert certify(_mission("G[3,5] b")) is None  # 3 s is enough to get there (2.83 m)


def test_two_stays_in_disjoint_regions_at_once_are_empty() -> None:
    cert = certify(_mission("G[0,10] a & G[5,8] b"))
    assert cert is not None and cert.kind == "empty" and cert.subtask == "G[5,8] b"


def test_negations_implications_and_responses_give_no_obligation() -> None:
    for spec in ("G[0,10] !goal", "G[0,5] (a -> F[0,1] goal)", "!F[0,3] goal"):
        assert certify(_mission(spec)) is None, spec


def test_a_disjunction_is_proved_only_when_every_branch_fails() -> None:
    assert certify(_mission("F[0,3] goal | F[0,3] b")) is None  # b is 2.83 m away
    cert = certify(_mission("F[0,2] goal | F[0,1] b"))
    assert cert is not None and cert.kind == "too_far"


def test_an_until_holds_its_left_side_from_zero() -> None:
    cert = certify(_mission("!p U[0,20] goal"))  # goal is behind the strip p
    assert cert is not None and cert.kind == "disconnected"
    assert certify(_mission("!p U[0,20] q")) is None


def test_a_gap_the_planner_margin_closes_is_not_a_proof() -> None:
    """A 0.5 m doorway: the robot (radius 0.2) fits, the planner's free space (radius +
    margin 0.1) has no gap: the planner's quick test says unreachable, the certifier does not,
    so solve says unsolved (planner_budget), not infeasible."""
    m = _mission(
        "F[0,30] goal",
        obstacles=[{"box": [5.0, 0.0, 5.2, 2.75]}, {"box": [5.0, 3.25, 5.2, 6.0]}],
        optimizer={"margin": 0.1},
    )
    assert certify(m) is None
    from stlctl.pipeline import solve

    res = solve(m, time_limit=5)
    assert res.status in (Status.SOLVED, Status.UNSOLVED), res.message
    if res.status == Status.UNSOLVED:
        assert res.reason != Reason.UNREACHABLE and res.certificate is None
        assert "planner's free space" in res.message
    closed = _mission(
        "F[0,30] goal", obstacles=[{"box": [5.0, 0.0, 5.2, 2.85]}, {"box": [5.0, 3.15, 5.2, 6.0]}]
    )
    cert = certify(closed)  # 0.3 m: the robot itself does not fit
    assert cert is not None and cert.kind == "disconnected"


def test_a_team_robot_alone_is_certified_for_its_own_task() -> None:
    data = {
        "version": 2,
        "workspace": {"box": [0, 0, 12, 4]},
        "tau": 0.1,
        "robots": {
            "a": {"start": [1, 2, 0], "v": [-1, 1], "omega": [-1, 1], "radius": 0.25},
            "b": {"start": [9, 2, 0], "v": [-1, 1], "omega": [-1, 1], "radius": 0.25},
        },
        "regions": {"far": {"box": [10, 1, 11, 3]}},
        "spec": "F[0,2] a.far & F[0,20] b.far",
    }
    cert = certify_team(load_any(data))
    assert cert is not None and cert.robot == "a" and cert.subtask == "F[0,2] a.far"
    data["spec"] = "F[0,2] (a.far | b.far)"  # b can: no proof
    assert certify_team(load_any(data)) is None


# ----------------------------------------------------------------------------- expect:


def test_expect_is_a_mission_key(tmp_path: Path) -> None:
    from stlctl.mission.schema import mission_schema, mission_to_dict

    m = _mission("F[0,8] goal", expect="infeasible")
    assert m.expect == "infeasible" and mission_to_dict(m)["expect"] == "infeasible"
    assert load_mission(mission_to_dict(m)).expect == "infeasible"
    assert "expect" not in mission_to_dict(_mission("F[0,8] goal"))
    assert mission_schema()["properties"]["expect"]["pattern"] == "^(?:solved|infeasible)$"
    with pytest.raises(MissionError, match="at 'expect': expected 'solved' or 'infeasible'"):
        _mission("F[0,8] goal", expect="maybe")
    team = yaml_team(tmp_path, "expect: infeasible\n")
    assert team.expect == "infeasible"


def yaml_team(tmp_path: Path, extra: str) -> Any:
    text = (ROOT / "missions" / "teams" / "door-swap.yaml").read_text() + extra
    p = tmp_path / "team.yaml"
    p.write_text(text)
    return load_any(p)


def _outcome(status: Status, expect: str | None, reason: str = "none") -> Any:
    from stlctl.batch import Outcome, Run

    mission = {"name": "m"} if expect is None else {"name": "m", "expect": expect}
    run = Run(0, Path("m.yaml"), "m", 0, mission, None, None)
    return Outcome(run, status, reason, f"{status.value} message")


def test_junit_passes_an_expected_infeasible_and_fails_the_rest() -> None:
    from stlctl.batch import exit_code, junit_xml, summary

    outs = [
        _outcome(Status.INFEASIBLE, "infeasible", "unreachable"),  # passes
        _outcome(Status.UNSOLVED, "infeasible", "time_limit"),  # fails
        _outcome(Status.SOLVED, "infeasible"),  # fails
        _outcome(Status.SOLVED, None),  # passes
        _outcome(Status.UNSOLVED, None, "planner_budget"),  # fails
        _outcome(Status.INFEASIBLE, None, "unreachable"),  # fails: not expected
    ]
    root = ET.fromstring(junit_xml(outs, seconds=1.0))
    (suite,) = root.findall("testsuite")
    assert (suite.get("failures"), suite.get("errors")) == ("4", "0")
    cases = suite.findall("testcase")
    kinds = [
        (c.find("failure").get("type") if c.find("failure") is not None else None) for c in cases
    ]
    assert kinds == [
        None,
        "expected-infeasible.unsolved",
        "expected-infeasible.solved",
        None,
        "unsolved.planner_budget",
        "infeasible.unreachable",
    ]
    assert "infeasible as expected" in (cases[0].findtext("system-out") or "")
    assert exit_code(outs[:1]) == 0 and exit_code(outs[:2]) == 1 and exit_code(outs[3:4]) == 0
    s = summary(outs)
    assert (s["infeasible"], s["unsolved"], s["solved"], s["passed"], s["failed"]) == (
        2,
        2,
        2,
        2,
        4,
    )


def test_batch_of_the_infeasible_missions_passes(tmp_path: Path) -> None:
    junit = tmp_path / "j.xml"
    res = runner.invoke(
        app,
        ["batch", *map(str, INFEASIBLE), "-o", str(tmp_path / "o"), "-j", "1", "--junit",
         str(junit), "--json", "-q"],
    )  # fmt: skip
    assert res.exit_code == 0, res.output
    obj = json.loads(res.stdout)
    assert obj["summary"]["infeasible"] == len(INFEASIBLE) and obj["summary"]["failed"] == 0
    (suite,) = ET.parse(junit).getroot().iter("testsuite")
    assert suite.get("failures") == "0" and suite.get("errors") == "0"
