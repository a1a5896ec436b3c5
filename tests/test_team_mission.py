"""Team missions (version 2): loading, validation errors naming the robot, load_any, schema."""

from __future__ import annotations

import copy
import json
import re
import warnings
from pathlib import Path
from typing import Any

import pytest
import yaml

from stlctl.errors import MissionError, SpecError, SpecSyntaxError, StlctlWarning
from stlctl.mission import Mission, load_mission_file, mission_to_dict
from stlctl.stl.ast import Atom
from stlctl.stl.parser import parse, tokenize
from stlctl.team.mission import (
    TeamMission,
    is_team_file,
    load_any,
    load_team_mission,
    team_mission_schema,
    team_mission_to_dict,
)
from tests.test_mission import schema_errors

ROOT = Path(__file__).resolve().parents[1]
TEAMS = sorted((ROOT / "missions" / "teams").glob("*.yaml"))


def team() -> dict[str, Any]:
    return {
        "name": "duo",
        "workspace": {"box": [0, 0, 12, 6]},
        "tau": 0.1,
        "robots": {
            "r1": {"start": [2, 3, 0], "v": [-1, 1], "omega": [-1, 1], "radius": 0.25},
            "r2": {"start": [10, 3, 3.14159], "v": [-1, 1], "omega": [-1, 1], "radius": 0.25},
        },
        "separation": 0.1,
        "obstacles": [{"box": [5.8, 0, 6.2, 2.5]}],
        "regions": {
            "east": {"box": [9, 1, 11, 5]},
            "west": {"box": [1, 1, 3, 5]},
            "dock": {"box": [5, 4, 7, 5]},
        },
        "spec": "F[5,40] r1.east & F[5,40] r2.west & F[0,30] (r1.dock | r2.dock)",
    }


# -------------------------------------------------------------------------------- parser


def test_parser_reads_dotted_atoms_as_one_name() -> None:
    toks = tokenize("F[0,3] (r1.hall & r2.hall)")
    assert [t.text for t in toks if t.kind == "ident"] == ["r1.hall", "r2.hall"]
    f = parse("r1.hall", regions=["r1.hall"])
    assert f == Atom("r1.hall")
    with pytest.raises(SpecError, match=r"unknown region 'r1\.hal'; did you mean 'r1\.hall'"):
        parse("F[0,1] r1.hal", regions=["r1.hall"])
    with pytest.raises(SpecSyntaxError, match=r"unknown character '\.'"):
        parse("F[0,1] r1.")  # a dot must be followed by a region name


def test_one_robot_mission_refuses_a_dotted_atom_as_an_unknown_region() -> None:
    data = yaml.safe_load((ROOT / "missions" / "either-or.yaml").read_text())
    data["spec"] = "F[0,20] r1.a"
    with pytest.raises(SpecError, match=r"unknown region 'r1\.a'"):
        load_any(data)


# -------------------------------------------------------------------------------- loading


def test_team_loads_with_shared_values_and_robots_in_order() -> None:
    m = load_team_mission(team())
    assert isinstance(m, TeamMission)
    assert m.names == ("r1", "r2")
    assert m.robots["r2"].start == (10.0, 3.0, 3.14159)
    assert m.separation == 0.1
    assert m.required_distance("r1", "r2") == pytest.approx(0.6)
    assert m.K == 400
    assert str(m.formula) == team()["spec"]


def test_robot_mission_is_a_version_1_mission_of_that_robot() -> None:
    m = load_team_mission(team())
    one = m.robot_mission("r2", "F[5,40] west")
    assert isinstance(one, Mission)
    assert one.robot == m.robots["r2"]
    assert one.obstacles[0].geom.equals(m.obstacles[0].geom)
    assert set(one.regions) == set(m.regions)
    assert one.name == "duo.r2"
    assert str(one.formula) == "F[5,40] west"
    with pytest.raises(SpecError, match=r"unknown region 'r2\.west'"):
        m.robot_mission("r2", "F[5,40] r2.west")  # one-robot missions take bare names


def test_round_trip_through_the_normalised_dict() -> None:
    m = load_team_mission(team())
    d = team_mission_to_dict(m)
    json.dumps(d)
    back = load_team_mission(d)
    assert team_mission_to_dict(back) == d
    assert back.robots == m.robots and back.formula == m.formula


def test_load_any_keeps_one_robot_missions_exactly(tmp_path: Path) -> None:
    p = ROOT / "missions" / "paper-scenario-1.yaml"
    a, b = load_any(p), load_mission_file(p)
    assert isinstance(a, Mission)
    assert mission_to_dict(a) == mission_to_dict(b)
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: [1, 2\n")
    with pytest.raises(MissionError, match="invalid YAML"):
        load_any(bad)  # errors of one-robot files are version 1's own
    assert not is_team_file(bad) and not is_team_file(tmp_path / "missing.yaml")


def test_load_any_reads_a_team_file_with_lines_in_errors(tmp_path: Path) -> None:
    data = team()
    data["robots"]["r2"]["start"] = [2.3, 3, 0]
    p = tmp_path / "duo.yaml"
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    assert is_team_file(p)
    with pytest.raises(MissionError) as err:
        load_any(p)
    msg = str(err.value)
    assert msg.startswith(f"{p}:") and err.value.line is not None
    assert "robots.r2.start" in msg and "'r1' and 'r2'" in msg


@pytest.mark.parametrize(
    ("mutate", "path", "pattern"),
    [
        (
            lambda d: d.update(spec="F[0,30] dock"),
            "spec",
            r"bare region atom 'dock'.*write "
            r"r1\.dock or r2\.dock",
        ),
        (
            lambda d: d.update(spec="F[0,30] r11.dock"),
            "spec",
            r"unknown robot 'r11' in atom "
            r"'r11\.dock'; did you mean 'r1'\? \(robots: r1, r2\)",
        ),
        (
            lambda d: d.update(spec="F[0,30] r1.dok"),
            "spec",
            r"unknown region 'dok' in atom "
            r"'r1\.dok'; did you mean 'r1\.dock'",
        ),
        (lambda d: d.update(spec="F[0,30] r1"), "spec", r"'r1' is a robot, not a region"),
        (
            lambda d: d["robots"]["r2"].update(start=[2.4, 3.2, 0]),
            "robots.r2.start",
            r"robots 'r1' and 'r2' start 0\.4472 m apart, closer than .* = 0\.6 m",
        ),
        (
            lambda d: d["robots"]["r1"].update(start=[6.0, 1.0, 0]),
            "robots.r1.start",
            r"robot 'r1': start \(6, 1\) is inside obstacles\[0\] grown by the robot radius",
        ),
        (lambda d: d["robots"]["r2"].update(v=[1, -1]), "robots.r2.v", r"robot 'r2': "),
        (lambda d: d["robots"]["r1"].update(speed=3), "robots.r1.speed", r"unknown key 'speed'"),
        (lambda d: d["robots"].update({"2x": d["robots"]["r1"]}), "robots.2x", "not an identifier"),
        (lambda d: d["robots"].update({"F": d["robots"]["r1"]}), "robots.F", "STL keyword"),
        (lambda d: d.update(robots={}), "robots", "non-empty mapping"),
        (lambda d: d.update(separation=-0.1), "separation", "separation >= 0"),
        (lambda d: d.update(separation="far"), "separation", "a number >= 0"),
        (lambda d: d.update(robot={"start": [0, 0, 0]}), "robot", "either 'robot:'"),
        (lambda d: d.update(version=1), "version", "version 2"),
        (lambda d: d.update(seperation=0.1), "seperation", "did you mean 'separation'"),
        (lambda d: d.pop("regions"), "", "missing required key 'regions'"),
        (lambda d: d.update(tau=-1), "tau", "sampling period > 0"),
    ],
)
def test_errors_name_the_key_and_the_robot(mutate: Any, path: str, pattern: str) -> None:
    data = team()
    mutate(data)
    with pytest.raises((MissionError, SpecError)) as err:
        load_team_mission(data, source="duo.yaml")
    assert err.value.path == path  # type: ignore[union-attr]
    assert str(err.value).startswith("duo.yaml")
    assert re.search(pattern, str(err.value)), str(err.value)


def test_spec_errors_show_the_caret_under_the_atom() -> None:
    data = team()
    data["spec"] = "F[5,40] r1.east & F[0,30] dock"
    with pytest.raises(SpecError) as err:
        load_team_mission(data)
    assert err.value.column == data["spec"].index("dock") + 1
    assert "^" in str(err.value)


def test_shared_warnings_are_said_once_not_per_robot() -> None:
    data = team()
    data["spec"] = "F[0,10.05] r1.east"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        load_team_mission(data, source="duo.yaml")
    texts = [str(w.message) for w in caught if issubclass(w.category, StlctlWarning)]
    assert sum("rounded to [0,10]" in t for t in texts) == 1, texts


def test_schema_covers_version_2_and_accepts_the_team_missions() -> None:
    s = team_mission_schema()
    json.dumps(s)
    assert "robot" not in s["properties"]
    assert {"robots", "separation"} <= set(s["properties"]) and "robots" in s["required"]
    for path in TEAMS:
        data = yaml.safe_load(path.read_text())
        assert schema_errors(data, s, s) == [], path.name
    bad = copy.deepcopy(team())
    bad["robots"]["r1"]["speed"] = 1
    assert schema_errors(bad, s, s)


@pytest.mark.parametrize("path", TEAMS, ids=lambda p: p.stem)
def test_team_missions_load(path: Path) -> None:
    m = load_any(path)
    assert isinstance(m, TeamMission)
    assert len(m.robots) >= 2
    for r in m.names:
        m.robot_mission(r)  # every robot passes version-1 validation on its own


def test_build_team_takes_set_overrides_and_names_the_key_with_its_line(tmp_path: Path) -> None:
    from stlctl.cli.common import apply_overrides, parse_overrides
    from stlctl.mission.files import parse_yaml
    from stlctl.team.mission import build_team

    path = ROOT / "missions" / "teams" / "door-swap.yaml"
    data, marks = parse_yaml(path.read_text(), str(path))
    sets = parse_overrides(["robots.r2.radius=0.3", "planner.seed=7"])
    team = build_team(apply_overrides(data, sets, str(path)), str(path), marks)
    assert team.robots["r2"].radius == 0.3 and team.planner.seed == 7
    assert team.robots["r1"].radius == 0.25  # the file, untouched
    bad = apply_overrides(data, parse_overrides(["robots.r2.start=[2.2, 3.0, 0]"]), str(path))
    with pytest.raises(MissionError, match=r"robots 'r1' and 'r2' start 0\.2 m apart") as exc:
        build_team(bad, str(path), marks)
    assert exc.value.path == "robots.r2.start" and exc.value.line is not None


def test_solve_team_command_takes_a_loaded_team(tmp_path: Path) -> None:
    from stlctl.team.cli import solve_team_command

    team = load_any(ROOT / "missions" / "teams" / "door-swap.yaml")
    assert isinstance(team, TeamMission)
    code = solve_team_command(
        team, out=tmp_path / "o", seed=0, time_limit=30, stop_after="decompose", plots=False,
        formats=("png",), dpi=80, as_json=False, quiet=True,
    )  # fmt: skip
    assert code == 0
    report = json.loads((tmp_path / "o" / "report.json").read_text())
    assert report["status"] == "stopped"
