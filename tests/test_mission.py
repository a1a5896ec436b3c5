"""Mission loading and validation (design §1), the shipped missions, the JSON Schema."""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import itertools
import json
import math
import re
import warnings
from pathlib import Path
from typing import Any

import pytest
import shapely
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.ops import unary_union

from stlctl.errors import MissionError, SpecError, SpecSyntaxError, StlctlError, StlctlWarning
from stlctl.mission import (
    STL_KEYWORDS,
    Mission,
    OptimizerOptions,
    PlannerOptions,
    load_mission,
    load_mission_file,
    mission_schema,
    mission_to_dict,
)
from stlctl.mission.table import MODEL_KEYS
from stlctl.robots import Unicycle
from stlctl.stl.ast import Always, And, Atom, Eventually, Interval

ROOT = Path(__file__).resolve().parents[1]
MISSIONS = sorted((ROOT / "missions").glob("*.yaml"))
DATA = ROOT / "tests" / "data"


def base() -> dict[str, Any]:
    """A small valid mission as a plain dict (a fresh copy each call)."""
    return {
        "name": "base",
        "workspace": {"box": [0, 0, 10, 6]},
        "tau": 0.1,
        "robot": {
            "model": "unicycle",
            "start": [0.5, 0.5, 0.0],
            "v": [-4, 4],
            "omega": [-1.0, 1.0],
            "radius": 0.0,
        },
        "obstacles": [
            {"box": [3, 3, 4, 4]},
            {"polygon": [[6, 1], [7, 1], [6.5, 2]]},
            {"circle": {"center": [8, 4], "radius": 0.5}},
        ],
        "regions": {
            "p1": {"box": [1, 4, 2, 5]},
            "p2": {"circle": {"center": [5, 5], "radius": 0.6}},
            "p3": {"polygon": [[8, 0.5], [9.5, 0.5], [9.5, 2]]},
        },
        "spec": "F[0,10] p1 & G[0,20] !p2 & F[10,20] p3",
        "planner": {"seed": 3, "goal_bias": 0.2},
        "optimizer": {"margin": 0.1, "Q": [1, 2], "ipopt": {"print_level": 0}},
    }


def expect_error(data: Any, path: str, phrase: str, cls: type[Exception] = MissionError) -> Any:
    with pytest.raises(cls) as info:
        load_mission(data)
    err = info.value
    if cls is MissionError:
        assert err.path == path, str(err)
    assert phrase in str(err), str(err)
    return err


def with_(path: str, value: Any) -> dict[str, Any]:
    """``base()`` with the value at a dotted path (``robot.v``, ``obstacles.1``) replaced."""
    d = base()
    *head, last = path.split(".")
    node: Any = d
    for k in head:
        node = node[int(k)] if isinstance(node, list) else node[k]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return d


def without(path: str) -> dict[str, Any]:
    d = base()
    *head, last = path.split(".")
    node: Any = d
    for k in head:
        node = node[k]
    del node[last]
    return d


# --------------------------------------------------------------------------------------------
# a valid mission


def test_base_mission_loads_into_typed_values() -> None:
    m = load_mission(base())
    assert isinstance(m, Mission)
    assert m.name == "base" and m.tau == 0.1 and m.source is None
    assert m.robot.start == (0.5, 0.5, 0.0) and m.robot.v == (-4.0, 4.0)
    assert [o.kind for o in m.obstacles] == ["box", "polygon", "circle"]
    assert m.regions["p2"].kind == "circle" and m.regions["p2"].radius == 0.6
    assert m.regions["p1"].geom.bounds == (1.0, 4.0, 2.0, 5.0)
    assert m.workspace.geom.area == 60.0
    assert m.planner == PlannerOptions(seed=3, goal_bias=0.2)
    assert m.optimizer == OptimizerOptions(margin=0.1, Q=(1.0, 2.0), ipopt={"print_level": 0})
    assert isinstance(m.formula, And)
    assert m.formula.children[0] == Eventually(Interval(0, 10), Atom("p1"))
    assert m.horizon == 20.0 and m.K == 200


def test_defaults_fill_optional_keys() -> None:
    d = base()
    for key in ("name", "obstacles", "planner", "optimizer"):
        del d[key]
    for key in ("model", "v", "omega", "radius"):
        del d["robot"][key]
    m = load_mission(d)
    assert m.name == "mission" and m.obstacles == ()
    assert m.planner == PlannerOptions() and m.optimizer == OptimizerOptions()
    assert m.robot.v == (-4.0, 4.0) and m.robot.omega[1] == pytest.approx(math.pi / 3)
    assert m.robot.radius == 0.0 and m.robot.model == "unicycle"
    assert load_mission(d, source="dir/my-task.yaml").name == "my-task"


def test_round_trip_through_mission_to_dict() -> None:
    m = load_mission(base())
    d = mission_to_dict(m)
    json.dumps(d)  # JSON friendly
    assert yaml.safe_load(yaml.safe_dump(d)) == d  # YAML friendly
    m2 = load_mission(d)
    assert mission_to_dict(m2) == d
    assert m2.formula == m.formula
    assert d["planner"]["step"] is None and d["planner"]["seed"] == 3
    assert d["robot"]["radius"] == 0.0 and d["obstacles"][2]["circle"]["radius"] == 0.5


def test_version_key_accepted_only_as_1() -> None:
    assert load_mission(with_("version", 1)).name == "base"
    expect_error(with_("version", 2), "version", "version 1")


# --------------------------------------------------------------------------------------------
# the missions shipped in missions/


def test_there_are_paper_and_own_missions() -> None:
    names = {p.stem for p in MISSIONS}
    assert {"paper-scenario-1", "paper-scenario-2", "paper-scenario-3"} <= names
    assert len(names) >= 7


@pytest.mark.parametrize("path", MISSIONS, ids=lambda p: p.stem)
def test_every_mission_loads_cleanly_and_round_trips(path: Path) -> None:
    m = load_mission_file(path)  # no warnings allowed (filterwarnings = error)
    assert m.name == path.stem and m.source == str(path)
    assert m.K > 0 and m.regions
    assert path.read_text().startswith("#"), "each mission starts with a comment header"
    d = mission_to_dict(m)
    assert mission_to_dict(load_mission(d)) == d
    assert mission_to_dict(load_mission(json.loads(json.dumps(d)))) == d


@pytest.mark.parametrize(
    "path", [p for p in MISSIONS if not p.stem.startswith("infeasible-")], ids=lambda p: p.stem
)
def test_every_mission_is_feasible_by_design(path: Path) -> None:
    """Start free, shapes inside, regions wide enough, corridors >= 0.6 m (design §6)."""
    m = load_mission_file(path)
    ws = m.workspace.geom
    r = m.robot.radius
    grown = [o.outer(r) for o in m.obstacles]
    start = shapely.Point(m.robot.start[:2])
    assert ws.covers(start)
    assert all(g.distance(start) > 0.2 for g in grown)
    for name, reg in m.regions.items():
        assert ws.covers(reg.geom), name
        assert not shapely.buffer(reg.geom, -0.25).is_empty, f"region {name} narrower than 0.5"
        for g in grown:
            assert reg.geom.intersection(g).area == 0, f"region {name} overlaps an obstacle"
    for a, b in itertools.combinations(grown, 2):
        d = a.distance(b)
        assert d == 0 or d >= 0.6, f"corridor of {d:.2f} m between obstacles"
    # every region can be reached from the start through corridors 0.6 m wide
    free = ws.difference(unary_union([*grown, ws.exterior.buffer(1e-9)]).buffer(0.3))
    if free.geom_type == "MultiPolygon":
        home = next(p for p in free.geoms if p.distance(start) < 0.3)
    else:
        home = free
    for name, reg in m.regions.items():
        assert home.intersects(reg.geom), f"region {name} not reachable"


def test_paper_scenarios_follow_section_4() -> None:
    s1, s2, s3 = (
        load_mission_file(ROOT / "missions" / f"paper-scenario-{i}.yaml") for i in (1, 2, 3)
    )
    for m in (s1, s2, s3):
        assert m.workspace.geom.bounds == (0.0, 0.0, 10.0, 6.0) and m.tau == 0.1
        assert m.robot.v == (-4.0, 4.0)
        assert m.robot.omega == pytest.approx((-math.pi / 3, math.pi / 3))
    assert s1.robot.start == pytest.approx((0.5, 0.5, math.pi / 3))
    assert s2.robot.start == pytest.approx((1, 1, math.pi / 2))
    assert s3.robot.start == pytest.approx((1, 1, 0))
    assert len(s1.obstacles) == 5 and sorted(s1.regions) == [f"p{i}" for i in range(1, 7)]
    assert s1.spec == (
        "G[0,10] F[0,10] (p1 & p2) & (!p4 U[0,30] p3) & G[30,46] F[0,4] p5 & F[0,60] p6"
    )
    assert s1.regions["p1"].geom.intersection(s1.regions["p2"].geom).area >= 0.25
    assert s2.spec == "(!p4 U[0,20] p1) & (!p5 U[20,40] p2) & F[0,60] p3"
    assert s3.spec == "F[0,10] G[0,5] p1 & F[0,25] p2 & F[30,40] G[0,5] p3 & F[30,50] p4"
    assert s1.K == 600 and s2.K == 600 and s3.K == 500
    assert isinstance(s3.formula, And) and isinstance(s3.formula.children[0], Eventually)
    assert isinstance(s3.formula.children[0].child, Always)


def test_own_missions_cover_the_features() -> None:
    ms = [load_mission_file(p) for p in MISSIONS]
    kinds = {s.kind for m in ms for s in (*m.obstacles, *m.regions.values())}
    assert {"box", "polygon", "circle"} <= kinds
    assert any(m.workspace.kind == "polygon" for m in ms)
    assert any(m.robot.radius > 0 for m in ms)
    assert any(re.search(r"\([^()]*\|", m.spec) for m in ms)  # '|' inside a state formula
    big = [m for m in ms if m.workspace.geom.area >= 20 * 12 and m.horizon >= 120]
    assert big and all(k in big[0].spec for k in ("G[", "F[", "U["))


def test_infeasible_test_mission_is_valid_but_out_of_reach() -> None:
    m = load_mission_file(DATA / "infeasible-out-of-reach.yaml")
    goal = m.regions["goal"].geom
    dist = goal.distance(shapely.Point(m.robot.start[:2]))
    assert dist / m.robot.v_max > m.horizon


# --------------------------------------------------------------------------------------------
# errors, one per kind


def test_unknown_key_suggests_the_close_one() -> None:
    d = base()
    d["tua"] = d.pop("tau")
    err = expect_error(d, "tua", "did you mean 'tau'?")
    assert "expected one of" in str(err)
    expect_error(with_("robot.strat", [0, 0, 0]), "robot.strat", "did you mean 'start'?")
    expect_error(with_("planner.goal_bais", 0.1), "planner.goal_bais", "'goal_bias'")
    expect_error(
        with_("obstacles.0", {"boxx": [0, 0, 1, 1]}), "obstacles[0].boxx", "did you mean 'box'?"
    )


def test_missing_required_key() -> None:
    expect_error(without("tau"), "", "missing required key 'tau'")
    expect_error(without("robot.start"), "robot", "missing required key 'start'")
    expect_error(
        with_("regions.p1", {"circle": {"radius": 1}}),
        "regions.p1.circle",
        "missing required key 'center'",
    )


@pytest.mark.parametrize(
    ("path", "value", "where", "phrase"),
    [
        ("tau", "0.1", "tau", "got a string '0.1'"),
        ("tau", True, "tau", "got a boolean"),
        ("tau", None, "tau", "got null"),
        (
            "robot.start",
            "home",
            "robot.start",
            "expected a list of 3 numbers [x, y, theta], got a string",
        ),
        (
            "robot.start",
            [1, 2],
            "robot.start",
            "expected a list of 3 numbers [x, y, theta], got a list of 2",
        ),
        ("robot.start", [1, 2, False], "robot.start[2]", "got a boolean"),
        ("robot", [1, 2], "robot", "expected a mapping"),
        ("obstacles", {"box": [0, 0, 1, 1]}, "obstacles", "expected a list of shapes"),
        ("obstacles.1", [1, 2], "obstacles[1]", "expected a shape"),
        ("regions", ["p1"], "regions", "expected a mapping of region names"),
        ("spec", 42, "spec", "expected the STL task as a non-empty string"),
        ("spec", "  ", "spec", "non-empty string"),
        ("planner", "fast", "planner", "expected a mapping"),
        ("planner.tree_budget", 10.5, "planner.tree_budget", "expected an integer"),
        ("planner.seed", True, "planner.seed", "got a boolean"),
        ("optimizer.max_iter", "many", "optimizer.max_iter", "expected an integer"),
        ("optimizer.ipopt", {"print_time": True}, "optimizer.ipopt.print_time", "'yes'/'no'"),
        ("optimizer.ipopt", [1], "optimizer.ipopt", "expected a mapping of IPOPT"),
        ("name", 7, "name", "expected a name"),
        ("name", "a/b", "name", "output folder"),
        ("robot.model", "car", "robot.model", "expected one of 'bicycle', 'double_integrator'"),
    ],
)
def test_wrong_types(path: str, value: Any, where: str, phrase: str) -> None:
    expect_error(with_(path, value), where, phrase)


def test_non_string_keys() -> None:
    d = base()
    d["regions"][3] = {"box": [0, 0, 1, 1]}
    expect_error(d, "regions.3", "not an identifier")
    d = base()
    d["robot"][1] = 2
    expect_error(d, "robot", "keys must be strings")


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_nan_and_inf_are_refused(bad: float) -> None:
    expect_error(with_("tau", bad), "tau", "finite")
    expect_error(with_("regions.p1", {"box": [0, 0, bad, 1]}), "regions.p1.box[2]", "finite")
    expect_error(with_("robot.start", [1, 1, bad]), "robot.start[2]", "finite")


def test_huge_integer_is_refused() -> None:
    expect_error(with_("tau", 10**400), "tau", "too large")


def test_swapped_and_bad_bounds() -> None:
    expect_error(with_("robot.v", [4, -4]), "robot.v", "swapped")
    expect_error(with_("robot.omega", [1, 1]), "robot.omega", "omega_min < omega_max")
    expect_error(with_("robot.v", [1, 4]), "robot.v", "containing 0")
    expect_error(with_("robot.v", [-4, 0]), "robot.v", "v_max > 0")
    expect_error(with_("regions.p1", {"box": [2, 4, 1, 5]}), "regions.p1.box", "xmin < xmax")
    expect_error(with_("workspace", {"box": [0, 6, 10, 0]}), "workspace.box", "swapped")


def test_empty_or_non_mapping_mission() -> None:
    expect_error(None, "", "the mission is empty")
    expect_error([1, 2, 3], "", "expected a mapping of mission keys")
    expect_error("workspace", "", "got a string")


def test_polygons_need_three_points_and_no_crossing() -> None:
    expect_error(
        with_("obstacles.1", {"polygon": [[0, 0], [1, 1]]}),
        "obstacles[1].polygon",
        "at least 3 points",
    )
    expect_error(
        with_("obstacles.1", {"polygon": [[0, 0], [1, 1], [0, 0]]}),
        "obstacles[1].polygon",
        "got 2 points",
    )
    bowtie = {"polygon": [[6, 1], [7, 2], [7, 1], [6, 2]]}
    err = expect_error(with_("obstacles.1", bowtie), "obstacles[1].polygon", "self-intersection")
    assert "(6.5, 1.5)" in str(err)
    expect_error(
        with_("obstacles.1", {"polygon": [[0, 0], [1, 1], [2, 2]]}),
        "obstacles[1].polygon",
        "non-zero area",
    )
    expect_error(
        with_("obstacles.1", {"polygon": [[0, 0], [1, "a"], [2, 2]]}),
        "obstacles[1].polygon[1][1]",
        "got a string",
    )
    # a closed ring written out is fine
    ring = {"polygon": [[6, 1], [7, 1], [6.5, 2], [6, 1]]}
    assert load_mission(with_("obstacles.1", ring)).obstacles[1].geom.area == pytest.approx(0.5)


def test_shape_needs_exactly_one_kind() -> None:
    both = {"box": [0, 0, 1, 1], "circle": {"center": [0, 0], "radius": 1}}
    expect_error(with_("regions.p1", both), "regions.p1", "exactly one shape key")
    expect_error(with_("regions.p1", {}), "regions.p1", "got none")
    expect_error(
        with_("workspace", {"circle": {"center": [5, 3], "radius": 3}}),
        "workspace.circle",
        "unknown key 'circle'",
    )


def test_tau_must_be_positive() -> None:
    expect_error(with_("tau", 0), "tau", "> 0")
    expect_error(with_("tau", -0.1), "tau", "> 0")


def test_a_tau_that_swallows_a_window_is_refused() -> None:
    """issue 20, part 5: ``tau: 100`` turned ``F[0,10] p1`` into ``F[0,0] p1`` (horizon 0 s,
    K = 0) and the solve failed with advice about moving the start."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StlctlWarning)  # the rounding warnings, if any
        err = expect_error(with_("tau", 100), "tau", "tau = 100 s swallows the window [0,10]")
        assert "'F' in the spec (F[0,10] p1)" in str(err) and "instant [0,0]" in str(err)
        assert "choose tau <= 5 s" in str(err)
        # a window with no multiple of tau left in it: [1,3] with tau 100
        d = with_("spec", "F[1,3] p1")
        d["tau"] = 100
        err = expect_error(d, "tau", "swallows the window [1,3]")
        assert "shrinks to nothing" in str(err) and "choose tau <= 1 s" in str(err)
    # with tau 0.1 the mission loads; tau 4 rounds [10,20] to [12,20] (still a window)
    assert load_mission(with_("spec", "G[0,30] !p2 & F[10,20] p3")).K == 300
    d = with_("spec", "G[0,30] !p2 & F[10,20] p3")
    d["tau"] = 12
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StlctlWarning)
        expect_error(d, "tau", "swallows the window [10,20] of 'F' in the spec (F[10,20] p3)")
        d["tau"] = 4
        assert load_mission(d).K == 7  # G[0,30] -> [0,28]
    # an instant written as one is not swallowed
    d = with_("spec", "F[4,4] p1")
    d["tau"] = 2
    assert load_mission(d).K == 2


def test_negative_radius() -> None:
    expect_error(with_("robot.radius", -0.1), "robot.radius", ">= 0")
    expect_error(
        with_("regions.p2", {"circle": {"center": [5, 5], "radius": 0}}),
        "regions.p2.circle.radius",
        "radius > 0",
    )


def test_start_outside_workspace_or_in_obstacle() -> None:
    expect_error(with_("robot.start", [11, 3, 0]), "robot.start", "outside the workspace")
    expect_error(with_("robot.start", [3.5, 3.5, 0]), "robot.start", "inside obstacles[0]")
    expect_error(with_("robot.start", [8.2, 4, 0]), "robot.start", "inside obstacles[2]")
    # free for a point robot, but not for one of radius 0.5
    d = with_("robot.start", [4.3, 3.5, 0])
    assert load_mission(d).robot.start[0] == 4.3
    d["robot"]["radius"] = 0.5
    expect_error(d, "robot.start", "grown by the robot radius 0.5")


@pytest.mark.parametrize("name", ["2p", "p-1", "p 1", "", "pé"])
def test_region_name_must_be_an_identifier(name: str) -> None:
    d = base()
    d["regions"][name] = {"box": [0, 0, 1, 1]}
    expect_error(d, f"regions.{name}", "not an identifier")


@pytest.mark.parametrize("name", sorted(STL_KEYWORDS))
def test_region_name_must_not_be_a_keyword(name: str) -> None:
    d = base()
    d["regions"][name] = {"box": [0, 0, 1, 1]}
    expect_error(d, f"regions.{name}", "STL keyword")


def test_spec_syntax_error_keeps_class_and_caret_and_names_the_file() -> None:
    with pytest.raises(SpecSyntaxError) as info:
        load_mission(with_("spec", "F[0,10] (p1 &"), source="m.yaml")
    text = str(info.value)
    assert text.startswith("m.yaml at 'spec': STL syntax error")
    assert "\n  F[0,10] (p1 &\n" in text and text.rstrip().endswith("^")
    assert info.value.column == 14


def test_spec_unknown_region_is_a_spec_error() -> None:
    err = expect_error(with_("spec", "F[0,10] p9"), "spec", "unknown region 'p9'", SpecError)
    assert str(err).startswith("mission at 'spec': ")


@pytest.mark.parametrize("spec", ["F[0,10] p1 & \u00b9", "F[0,\u0663] p1"])
def test_spec_with_unicode_digits_is_a_named_error(spec: str) -> None:
    """'\u00b9'.isdigit() is True in Python: the tokenizer must still refuse it cleanly."""
    with pytest.raises(SpecSyntaxError, match="at 'spec'"):
        load_mission(with_("spec", spec))


def test_spec_bound_rounding_warns_with_the_file() -> None:
    with pytest.warns(StlctlWarning, match=r"m\.yaml: .*rounded to \[0,10\]"):
        m = load_mission(with_("spec", "F[0,10.05] p1"), source="m.yaml")
    assert m.formula == Eventually(Interval(0, 10), Atom("p1"))


def test_spec_empty_interval_after_rounding_is_an_error() -> None:
    # a window tau swallows names tau (issue 20); an instant off the grid stays the spec's
    expect_error(with_("spec", "F[0.01,0.09] p1"), "tau", "shrinks to nothing")
    expect_error(with_("spec", "F[0.05,0.05] p1"), "spec", "no multiple of tau", SpecError)


def test_shapes_outside_the_workspace_warn() -> None:
    d = with_("regions.p1", {"box": [9, 5, 11, 7]})
    with pytest.warns(StlctlWarning, match="region 'p1' lies partly outside the workspace"):
        load_mission(d)
    d = with_("obstacles.2", {"circle": {"center": [20, 20], "radius": 1}})
    with pytest.warns(StlctlWarning, match=r"obstacles\[2\] lies entirely outside"):
        load_mission(d)
    d = with_("regions.p2", {"circle": {"center": [9.8, 3], "radius": 0.5}})
    with pytest.warns(StlctlWarning, match="'p2' lies partly"):
        load_mission(d)
    inside = with_("regions.p2", {"circle": {"center": [9.5, 3], "radius": 0.5}})
    load_mission(inside)  # tangent to the wall: no warning


@pytest.mark.parametrize(
    ("path", "value", "where", "phrase"),
    [
        ("planner.goal_bias", 1.5, "planner.goal_bias", "<= 1"),
        ("planner.speed_margin", 0, "planner.speed_margin", "> 0"),
        ("planner.seed", -1, "planner.seed", ">= 0"),
        ("planner.step", -0.1, "planner.step", "> 0"),
        ("optimizer.Q", [1, 0], "optimizer.Q[1]", "weight > 0 on omega"),
        ("optimizer.Q", [1], "optimizer.Q", "a list of 2 numbers [v, omega]"),
        ("optimizer.R", [1, 0, 0], "optimizer.R[1]", "weight > 0 on y"),
        ("optimizer.R", [1, 1, -1], "optimizer.R[2]", "weight >= 0 on theta"),
        ("optimizer.margin", -0.01, "optimizer.margin", ">= 0"),
        ("optimizer.max_iter", 0, "optimizer.max_iter", ">= 1"),
        ("optimizer.tol", 0, "optimizer.tol", "> 0"),
        ("optimizer.retries", -1, "optimizer.retries", ">= 0"),
        ("optimizer.ipopt", {"tol": math.nan}, "optimizer.ipopt.tol", "finite"),
    ],
)
def test_option_ranges(path: str, value: Any, where: str, phrase: str) -> None:
    expect_error(with_(path, value), where, phrase)


def test_options_accept_null_and_theta_weight_zero() -> None:
    d = with_("planner.step", None)
    d["optimizer"]["R"] = [1, 1, 0]
    m = load_mission(d)
    assert m.planner.step is None and m.optimizer.R == (1.0, 1.0, 0.0)


# --------------------------------------------------------------------------------------------
# files: names, lines, YAML problems


def write(tmp_path: Path, text: str, name: str = "m.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


GOOD = """\
workspace: {box: [0, 0, 10, 6]}
tau: 0.1
robot:
  start: [0.5, 0.5, 0]
  v: [-4, 4]
regions:
  p1: {box: [1, 1, 2, 2]}
spec: "F[0,10] p1"
"""


def file_error(tmp_path: Path, text: str, cls: type[Exception] = MissionError) -> Any:
    p = write(tmp_path, text)
    with pytest.raises(cls) as info:
        load_mission_file(p)
    assert str(info.value).startswith(str(p)), str(info.value)
    return info.value


def test_file_loads_with_name_from_the_stem(tmp_path: Path) -> None:
    m = load_mission_file(write(tmp_path, GOOD, "corner-run.yaml"))
    assert m.name == "corner-run" and m.source == str(tmp_path / "corner-run.yaml")


def test_file_error_names_file_line_and_key(tmp_path: Path) -> None:
    err = file_error(tmp_path, GOOD.replace("[0.5, 0.5, 0]", '[0.5, 0.5, "up"]'))
    assert err.line == 4 and err.path == "robot.start[2]"
    assert "m.yaml:4 at 'robot.start[2]': expected a number" in str(err)
    assert "got a string 'up'" in str(err)


def test_file_error_line_of_swapped_bounds(tmp_path: Path) -> None:
    err = file_error(tmp_path, GOOD.replace("v: [-4, 4]", "v: [4, -4]"))
    assert (err.line, err.path) == (5, "robot.v") and "swapped" in str(err)


def test_file_error_line_of_unknown_key(tmp_path: Path) -> None:
    err = file_error(tmp_path, GOOD + "planer: {seed: 1}\n")
    assert (err.line, err.path) == (9, "planer") and "did you mean 'planner'" in str(err)


def test_file_error_line_of_a_polygon(tmp_path: Path) -> None:
    text = GOOD + "obstacles:\n  - {box: [3, 3, 4, 4]}\n  - polygon: [[6,1],[7,2],[7,1],[6,2]]\n"
    err = file_error(tmp_path, text)
    assert (err.line, err.path) == (11, "obstacles[1].polygon")
    assert "m.yaml:11 at 'obstacles[1].polygon'" in str(err)


def test_file_error_missing_key_uses_parent_line(tmp_path: Path) -> None:
    err = file_error(tmp_path, GOOD.replace("  start: [0.5, 0.5, 0]\n", ""))
    assert err.line == 3 and "missing required key 'start'" in str(err)
    err = file_error(tmp_path, GOOD.replace("tau: 0.1\n", ""))
    assert err.line is None and "missing required key 'tau'" in str(err)


def test_file_spec_error_names_file_and_line(tmp_path: Path) -> None:
    err = file_error(tmp_path, GOOD.replace("F[0,10] p1", "F[0,10] p1 &"), SpecSyntaxError)
    assert str(err).startswith(f"{tmp_path / 'm.yaml'}:8 at 'spec': STL syntax error")
    assert err.line == 8 and "^" in str(err)
    err = file_error(tmp_path, GOOD.replace("F[0,10] p1", "F[0,10] p7"), SpecError)
    assert ":8 at 'spec': " in str(err) and "unknown region 'p7'" in str(err)


def test_file_warnings_name_file_and_line(tmp_path: Path) -> None:
    p = write(tmp_path, GOOD.replace("[1, 1, 2, 2]", "[9, 5, 11, 7]"))
    with pytest.warns(StlctlWarning, match=r"m\.yaml:7: region 'p1' lies partly outside"):
        load_mission_file(p)


def test_yaml_syntax_error_has_line_and_column(tmp_path: Path) -> None:
    err = file_error(tmp_path, "workspace: {box: [0, 0, 10, 6]\ntau: 0.1\n")
    assert err.line == 2 and err.column == 1 and "invalid YAML" in str(err)
    assert "m.yaml:2:1" in str(err)
    err = file_error(tmp_path, GOOD + "  bad indent: [\n")
    assert err.line is not None and "invalid YAML" in str(err)


@pytest.mark.skipif(not hasattr(yaml, "CSafeLoader"), reason="PyYAML without libyaml")
def test_libyaml_reads_every_mission_as_pyyaml_does() -> None:
    """The same values and (line, column) marks from libyaml as from PyYAML's own loader, on
    every YAML file of the repository (missions, field scenarios, maps, test fixtures)."""
    from stlctl.mission.files import _parse

    root = Path(__file__).resolve().parent.parent
    files = [f for d in ("missions", "benchmarks", "tests") for f in (root / d).rglob("*.yaml")]
    assert len(files) > 50
    for f in files:
        text = f.read_text(encoding="utf-8")
        assert _parse(text, yaml.CSafeLoader) == _parse(text, yaml.SafeLoader), f


def test_a_file_libyaml_refuses_gets_pyyamls_words(tmp_path: Path) -> None:
    """libyaml says "control characters", PyYAML "special characters": the message is
    PyYAML's, as before libyaml read the files."""
    err = file_error(tmp_path, GOOD.replace("tau: 0.1", "tau: \x07"))
    assert "special characters are not allowed" in str(err) and "invalid YAML" in str(err)


def test_yaml_duplicate_key(tmp_path: Path) -> None:
    err = file_error(tmp_path, GOOD + "tau: 0.2\n")
    assert err.line == 9 and "duplicate key 'tau' (first given on line 2)" in str(err)


def test_yaml_not_a_mapping_or_empty(tmp_path: Path) -> None:
    assert "the mission is empty" in str(file_error(tmp_path, ""))
    assert "the mission is empty" in str(file_error(tmp_path, "# just a comment\n"))
    err = file_error(tmp_path, "- workspace\n- tau\n")
    assert "expected a mapping of mission keys" in str(err) and "got a list" in str(err)
    assert "got the number 3.5" in str(file_error(tmp_path, "3.5\n"))


def test_yaml_unsafe_tags_and_bad_values(tmp_path: Path) -> None:
    err = file_error(tmp_path, "a: !!python/object:os.system {}\n")
    assert "invalid YAML" in str(err) and err.line == 1
    err = file_error(tmp_path, GOOD.replace("tau: 0.1", "tau: 2020-13-45"))
    assert "invalid YAML value" in str(err)
    err = file_error(tmp_path, GOOD.replace("tau: 0.1", "tau: 2020-01-02"))
    assert "got a date" in str(err)
    err = file_error(tmp_path, "a: 1\n---\nb: 2\n")
    assert "invalid YAML" in str(err)


def test_yaml_anchors_and_merge_keys_work(tmp_path: Path) -> None:
    text = GOOD.replace(
        "regions:\n  p1: {box: [1, 1, 2, 2]}",
        "regions:\n  p1: &sq {box: [1, 1, 2, 2]}\n  p2: *sq\n  p3: {<<: *sq}",
    )
    m = load_mission_file(write(tmp_path, text))
    assert m.regions["p2"].geom.equals(m.regions["p1"].geom)
    assert m.regions["p3"].geom.equals(m.regions["p1"].geom)
    # an error inside a merged mapping is reported at the mapping's line
    bad = text.replace("&sq {box: [1, 1, 2, 2]}", "&sq {box: [2, 1, 1, 2]}")
    err = file_error(tmp_path, bad)
    assert err.path == "regions.p1.box" and err.line == 7 and "xmin < xmax" in str(err)


def test_missing_file_and_directory(tmp_path: Path) -> None:
    with pytest.raises(MissionError, match=r"nope\.yaml: no such file"):
        load_mission_file(tmp_path / "nope.yaml")
    with pytest.raises(MissionError, match="is a directory"):
        load_mission_file(tmp_path)
    (tmp_path / "bin.yaml").write_bytes(b"\xff\xfe\x00bad")
    with pytest.raises(MissionError, match="not UTF-8"):
        load_mission_file(tmp_path / "bin.yaml")


def test_deep_nesting_is_a_mission_error(tmp_path: Path) -> None:
    err = file_error(tmp_path, "a: " + "[" * 5000 + "]" * 5000 + "\n")
    assert "invalid YAML" in str(err)


# --------------------------------------------------------------------------------------------
# JSON Schema


def _resolve(schema: dict[str, Any], root: dict[str, Any]) -> dict[str, Any]:
    while "$ref" in schema:
        ref = schema["$ref"]
        assert ref.startswith("#/$defs/")
        extra = {k: v for k, v in schema.items() if k != "$ref"}
        schema = {**root["$defs"][ref.removeprefix("#/$defs/")], **extra}
    return schema


_TYPES = {
    "object": lambda v: isinstance(v, dict),
    "array": lambda v: isinstance(v, list),
    "string": lambda v: isinstance(v, str),
    "number": lambda v: isinstance(v, int | float) and not isinstance(v, bool),
    "integer": lambda v: isinstance(v, int) and not isinstance(v, bool),
    "boolean": lambda v: isinstance(v, bool),
    "null": lambda v: v is None,
}


def schema_errors(
    value: Any, schema: dict[str, Any], root: dict[str, Any], at: str = "$"
) -> list[str]:
    """A small draft 2020-12 validator for the keywords mission_schema() uses."""
    s = _resolve(schema, root)
    known = {
        "$schema",
        "$id",
        "$defs",
        "title",
        "description",
        "default",
        "deprecated",
        "type",
        "properties",
        "required",
        "additionalProperties",
        "items",
        "prefixItems",
        "minItems",
        "maxItems",
        "oneOf",
        "const",
        "enum",
        "minimum",
        "exclusiveMinimum",
        "maximum",
        "pattern",
        "propertyNames",
        "not",
        "minLength",
        "allOf",
        "anyOf",
        "if",
        "then",
        "contains",
    }
    assert set(s) <= known, set(s) - known
    errs: list[str] = []
    if "type" in s:
        types = s["type"] if isinstance(s["type"], list) else [s["type"]]
        if not any(_TYPES[t](value) for t in types):
            return [f"{at}: not {types}"]
    if "const" in s and value != s["const"]:
        errs.append(f"{at}: not {s['const']!r}")
    if "enum" in s and value not in s["enum"]:
        errs.append(f"{at}: not in enum")
    if "not" in s and not schema_errors(value, s["not"], root, at):
        errs.append(f"{at}: matches 'not'")
    for sub in s.get("allOf", []):
        errs += schema_errors(value, sub, root, at)
    if "anyOf" in s and all(schema_errors(value, sub, root, at) for sub in s["anyOf"]):
        errs.append(f"{at}: matches none of anyOf")
    if "if" in s and not schema_errors(value, s["if"], root, at):
        errs += schema_errors(value, s.get("then", {}), root, at)
    contains = s.get("contains")
    matched = contains is None or not isinstance(value, list)
    matched = matched or any(not schema_errors(v, contains, root, at) for v in value)
    if not matched:
        errs.append(f"{at}: no item matches 'contains'")
    if "oneOf" in s:
        ok = [sub for sub in s["oneOf"] if not schema_errors(value, sub, root, at)]
        if len(ok) != 1:
            errs.append(f"{at}: matches {len(ok)} of oneOf")
    if _TYPES["number"](value):
        if "minimum" in s and value < s["minimum"]:
            errs.append(f"{at}: < minimum")
        if "exclusiveMinimum" in s and value <= s["exclusiveMinimum"]:
            errs.append(f"{at}: <= exclusiveMinimum")
        if "maximum" in s and value > s["maximum"]:
            errs.append(f"{at}: > maximum")
    if isinstance(value, str):
        if "pattern" in s and not re.search(s["pattern"], value):
            errs.append(f"{at}: pattern")
        if "minLength" in s and len(value) < s["minLength"]:
            errs.append(f"{at}: too short")
    if isinstance(value, list):
        if "minItems" in s and len(value) < s["minItems"]:
            errs.append(f"{at}: too few items")
        if "maxItems" in s and len(value) > s["maxItems"]:
            errs.append(f"{at}: too many items")
        prefix = s.get("prefixItems", [])
        for i, item in enumerate(value):
            sub = prefix[i] if i < len(prefix) else s.get("items", True)
            if sub is False:
                errs.append(f"{at}[{i}]: no more items allowed")
            elif sub is not True:
                errs += schema_errors(item, sub, root, f"{at}[{i}]")
    if isinstance(value, dict):
        props = s.get("properties", {})
        for key in s.get("required", []):
            if key not in value:
                errs.append(f"{at}: missing {key}")
        for key, item in value.items():
            if "propertyNames" in s:
                errs += schema_errors(key, s["propertyNames"], root, f"{at}.{key}(name)")
            if key in props:
                errs += schema_errors(item, props[key], root, f"{at}.{key}")
            elif s.get("additionalProperties", True) is False:
                errs.append(f"{at}: unknown key {key}")
            elif isinstance(s.get("additionalProperties"), dict):
                errs += schema_errors(item, s["additionalProperties"], root, f"{at}.{key}")
    return errs


def validate_schema(value: Any) -> list[str]:
    root = mission_schema()
    errs = schema_errors(value, root, root)
    try:
        import jsonschema  # type: ignore[import-untyped]
    except ImportError:
        return errs
    other = sorted(e.message for e in jsonschema.Draft202012Validator(root).iter_errors(value))
    assert bool(errs) == bool(other), (errs, other)
    return errs


def test_schema_is_draft_2020_12_and_closed() -> None:
    s = mission_schema()
    assert s["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    json.dumps(s)

    def walk(node: Any, at: str) -> None:
        if isinstance(node, dict):
            if node.get("type") == "object" and "properties" in node:
                assert node.get("additionalProperties") is False, at
                for key, sub in node["properties"].items():
                    assert "description" in sub or "$ref" in sub, f"{at}.{key}"
            for k, v in node.items():
                walk(v, f"{at}.{k}")
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, f"{at}[{i}]")

    walk(s, "$")
    assert set(s["properties"]) == {
        "version",
        "name",
        "workspace",
        "tau",
        "robot",
        "obstacles",
        "regions",
        "spec",
        "planner",
        "optimizer",
        "expect",
        "moving_obstacles",
    }


def test_schema_defaults_match_the_dataclasses() -> None:
    s = mission_schema()

    def live(block: str) -> dict[str, Any]:
        props = s["properties"][block]["properties"]
        return {k: v["default"] for k, v in props.items() if not v.get("deprecated")}

    planner, optimizer = live("planner"), live("optimizer")
    assert planner == mission_to_dict(load_mission(without("planner")))["planner"]
    assert optimizer == mission_to_dict(load_mission(without("optimizer")))["optimizer"]


@pytest.mark.parametrize("path", MISSIONS, ids=lambda p: p.stem)
def test_every_mission_validates_against_the_schema(path: Path) -> None:
    data = yaml.safe_load(path.read_text())
    assert validate_schema(data) == []
    assert validate_schema(mission_to_dict(load_mission_file(path))) == []


@pytest.mark.parametrize(
    "mutate",
    [
        lambda d: d.update(tua=1),
        lambda d: d.update(tau=True),
        lambda d: d.update(tau=0),
        lambda d: d.pop("spec"),
        lambda d: d["robot"].update(start=[1, 2]),
        lambda d: d["robot"].update(model="car"),
        lambda d: d["robot"].update(model="bicycle", omega=[-1, 1]),
        lambda d: d["robot"].update(model="double_integrator", start=[1, 2]),  # needs a
        lambda d: d["robot"].update(model="double_integrator", start=[1, 2, 0], a=[-1, 1]),
        lambda d: d["optimizer"].update(R=[1, 1, 1, 1]),
        lambda d: d["regions"].update(F={"box": [0, 0, 1, 1]}),
        lambda d: d["regions"].update({"2p": {"box": [0, 0, 1, 1]}}),
        lambda d: d["regions"]["p1"].update(circle={"center": [0, 0], "radius": 1}),
        lambda d: d["obstacles"].append({"polygon": [[0, 0], [1, 1]]}),
        lambda d: d["planner"].update(goal_bias=2),
        lambda d: d["optimizer"].update(R=[1, 0, 1]),
        lambda d: d["optimizer"].update(ipopt={"print_level": [0]}),
    ],
)
def test_schema_rejects_what_the_loader_rejects(mutate: Any) -> None:
    d = base()
    assert validate_schema(d) == []
    mutate(d)
    assert validate_schema(d) != []
    with pytest.raises(StlctlError):
        load_mission(d)


# the validator and the schema come from one table: the same keys, defaults accepted back

# schema location of every object node -> a key path of base() where the validator checks it
PROBES = {
    "$": "",
    "$.properties.robot": "robot",
    "$.properties.planner": "planner",
    "$.properties.optimizer": "optimizer",
    "$.properties.workspace": "workspace",
    "$.properties.obstacles.items": "obstacles.0",
    "$.properties.regions.additionalProperties": "regions.p1",
    "$.$defs.circle.properties.circle": "regions.p2.circle",
    "$.properties.moving_obstacles.items": "moving_obstacles.0",
}


def probe_base() -> dict[str, Any]:
    """:func:`base` with one moving obstacle (for the probes that reach into it)."""
    d = base()
    d["moving_obstacles"] = [{"radius": 0.2, "start": [9.5, 5.5], "velocity": [0.0, 0.0]}]
    return d


def _objects(node: Any, at: str, out: dict[str, Any]) -> None:
    """Every schema node that lists keys (``properties``, or a ``oneOf`` of shapes)."""
    if isinstance(node, dict):
        if "properties" in node or "oneOf" in node:
            out[at] = node
        for k, v in node.items():
            _objects(v, f"{at}.{k}", out)


def _schema_keys(node: dict[str, Any], root: dict[str, Any]) -> set[str]:
    if "oneOf" in node:
        return set().union(*(_schema_keys(_resolve(v, root), root) for v in node["oneOf"]))
    return set(node["properties"])


def _validator_keys(path: str) -> set[str]:
    """The keys the validator accepts at ``path``, read from its unknown-key message."""
    d = probe_base()
    node: Any = d
    for k in path.split(".") if path else []:
        node = node[int(k)] if isinstance(node, list) else node[k]
    node["zz_not_a_key"] = 1
    with pytest.raises(MissionError) as info:
        load_mission(d)
    where = re.sub(r"\.(\d+)", r"[\1]", path)
    assert info.value.path == (f"{where}." if where else "") + "zz_not_a_key", str(info.value)
    listed = re.search(r"expected one of: ([^)]*)\)", str(info.value))
    assert listed, str(info.value)
    return set(listed.group(1).split(", "))


def test_every_schema_object_is_probed() -> None:
    root = mission_schema()
    found: dict[str, Any] = {}
    _objects(root, "$", found)
    shapes = {f"$.$defs.{k}" for k in root["$defs"]}  # the variants, probed through their users
    assert set(found) - shapes == set(PROBES)


@pytest.mark.parametrize(("where", "path"), PROBES.items())
def test_validator_accepts_exactly_the_schema_keys(where: str, path: str) -> None:
    root = mission_schema()
    found: dict[str, Any] = {}
    _objects(root, "$", found)
    assert _validator_keys(path) == _schema_keys(found[where], root)


@pytest.mark.parametrize(("where", "path"), PROBES.items())
def test_every_schema_default_is_accepted_and_kept(where: str, path: str) -> None:
    root = mission_schema()
    found: dict[str, Any] = {}
    _objects(root, "$", found)
    node = found[where]
    props = node.get("properties", {})
    for key, sub in props.items():
        if "default" not in sub or sub.get("deprecated"):
            continue
        if path == "robot" and key in MODEL_KEYS and key not in Unicycle.mission_keys:
            continue  # another model's key (tests/test_mission_models.py)
        d = probe_base()
        target: Any = d
        for k in path.split(".") if path else []:
            target = target[int(k)] if isinstance(target, list) else target[k]
        target[key] = copy.deepcopy(sub["default"])
        assert validate_schema(d) == []
        normal = mission_to_dict(load_mission(d))
        if path in ("robot", "planner", "optimizer"):
            assert normal[path][key] == sub["default"], key
        elif path == "" and not isinstance(sub["default"], dict):  # blocks: checked above
            assert normal[key] == sub["default"], key


def test_planner_replans_and_the_deprecated_optimizer_retries() -> None:
    m = load_mission(with_("planner.replans", 5))
    assert m.planner.replans == 5 and m.optimizer.retries == 5
    assert mission_to_dict(m)["planner"]["replans"] == 5
    assert "retries" not in mission_to_dict(m)["optimizer"]
    with pytest.warns(StlctlWarning, match=r"optimizer\.retries is deprecated.*planner\.replans"):
        old = load_mission(with_("optimizer.retries", 2))
    assert old.planner.replans == 2 and old.optimizer.retries == 2
    both = with_("optimizer.retries", 2)
    both["planner"]["replans"] = 1
    expect_error(both, "optimizer.retries", "give only planner.replans")
    again = dataclasses.replace(m, planner=dataclasses.replace(m.planner, replans=7))
    assert again.optimizer.retries == 7
    assert load_mission(base()).optimizer.retries == PlannerOptions().replans == 3
    with pytest.raises(AttributeError):
        m.optimizer.retries = 1  # type: ignore[misc]


def test_heading_beyond_two_pi_warns_degrees() -> None:
    with pytest.warns(StlctlWarning, match=r"heading 180 rad is beyond ±2π \(likely degrees"):
        load_mission(with_("robot.start", [0.5, 0.5, 180]))
    load_mission(with_("robot.start", [0.5, 0.5, -6.2]))  # within ±2π: no warning


def test_region_inside_an_obstacle_warns_and_outside_the_workspace_is_refused() -> None:
    d = with_("regions.p1", {"box": [3.2, 3.2, 3.8, 3.8]})  # inside obstacles[0]
    with pytest.warns(StlctlWarning, match="region 'p1' lies wholly inside obstacles"):
        load_mission(d)
    d = with_("regions.p3", {"circle": {"center": [6.5, 1.3], "radius": 0.05}})  # in the triangle
    with pytest.warns(StlctlWarning, match="region 'p3' lies wholly inside"):
        load_mission(d)
    expect_error(
        with_("regions.p1", {"box": [20, 20, 21, 21]}),
        "regions.p1",
        "entirely outside the workspace",
    )


# --------------------------------------------------------------------------------------------
# fuzz: mutations of a valid mission never raise anything but StlctlError


_leaf = (
    st.none()
    | st.booleans()
    | st.integers(min_value=-(10**20), max_value=10**400)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=12)
    | st.sampled_from(["F[0,1] p1", "p1 U[0,2] p2", "!", "box", "polygon", "circle", "1e309"])
)
_values = st.recursive(
    _leaf,
    lambda inner: (
        st.lists(inner, max_size=5)
        | st.dictionaries(
            st.text(max_size=6) | st.sampled_from(["box", "polygon", "circle", "center", "radius"]),
            inner,
            max_size=4,
        )
    ),
    max_leaves=12,
)


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_fuzzed_missions_raise_only_named_errors(data: st.DataObject) -> None:
    d: Any = base()
    for _ in range(data.draw(st.integers(1, 4))):
        paths = _paths(d)
        path = data.draw(st.sampled_from(paths))
        op = data.draw(st.sampled_from(["replace", "delete", "add"]))
        if not path:
            if op == "replace":
                d = data.draw(_values)
            continue
        parent: Any = d
        for k in path[:-1]:
            parent = parent[k]
        key = path[-1]
        if op == "delete":
            del parent[key]
        elif op == "replace":
            parent[key] = data.draw(_values)
        elif isinstance(parent, dict):
            parent[data.draw(st.text(max_size=8))] = data.draw(_values)
        else:
            parent.append(data.draw(_values))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StlctlWarning)
        try:
            m = load_mission(copy.deepcopy(d))
        except StlctlError:
            return
    # what loads must survive the round trip
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StlctlWarning)
        again = mission_to_dict(load_mission(mission_to_dict(m)))
    assert again == mission_to_dict(m)


@settings(max_examples=150, deadline=None)
@given(st.data())
def test_fuzzed_yaml_text_raises_only_named_errors(data: st.DataObject) -> None:
    import tempfile

    text = GOOD
    for _ in range(data.draw(st.integers(1, 3))):
        i = data.draw(st.integers(0, len(text)))
        j = data.draw(st.integers(i, min(len(text), i + 8)))
        text = (
            text[:i]
            + data.draw(st.text(max_size=6) | st.sampled_from(list(":-[]{}&*!#'\"\n")))
            + text[j:]
        )
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "fuzz.yaml"
        p.write_text(text)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", StlctlWarning)
            with contextlib.suppress(StlctlError):
                load_mission_file(p)
