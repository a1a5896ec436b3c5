"""Judging trajectories (stlctl.check): verdicts, collisions, workspace, bounds, eq. (23), files."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from stlctl.check import (
    CheckResult,
    check_trajectory,
    dynamics_residual,
    sample_period,
)
from stlctl.errors import StlctlError, StlctlWarning, TrajectoryError
from stlctl.geometry import Shape
from stlctl.mission import Mission, Robot
from stlctl.stl.parser import parse
from stlctl.trajio import load_trajectory

GOAL = [(6.0, 0.0), (9.0, 0.0), (9.0, 2.0), (7.5, 3.0), (6.0, 2.0)]  # a convex pentagon
SPEC = "F[0,3] goal & G[0,3] !hazard"


def make_mission(
    spec: str = SPEC,
    *,
    tau: float = 0.5,
    radius: float = 0.0,
    workspace: Shape | None = None,
    start: tuple[float, float, float] = (0.5, 1.0, 0.0),
) -> Mission:
    regions = {
        "goal": Shape.make_polygon(GOAL),
        "hazard": Shape.make_box(2.0, 4.0, 3.0, 5.0),
        "home": Shape.make_box(0.0, 0.0, 1.0, 2.0),
    }
    return Mission(
        name="unit",
        workspace=workspace or Shape.make_box(0, 0, 10, 6),
        tau=tau,
        robot=Robot(start=start, v=(-4.0, 4.0), omega=(-1.0, 1.0), radius=radius),
        obstacles=(Shape.make_box(4.0, 2.0, 5.0, 4.0), Shape.make_circle(8.0, 5.0, 0.5)),
        regions=regions,
        spec=spec,
        formula=parse(spec, regions=list(regions), tau=tau),
    )


def rollout(
    start: tuple[float, float, float], controls: np.ndarray, tau: float
) -> tuple[np.ndarray, np.ndarray]:
    """Integrate eq. (23) exactly: t (K+1,), states (K+1, 3)."""
    x = [np.asarray(start, dtype=float)]
    for v, w in controls:
        s = x[-1]
        x.append(s + tau * np.array([v * math.cos(s[2]), v * math.sin(s[2]), w]))
    return tau * np.arange(len(x)), np.asarray(x)


def straight(v: float = 2.0, steps: int = 6) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    u = np.tile([v, 0.0], (steps, 1))
    t, states = rollout((0.5, 1.0, 0.0), u, 0.5)
    return t, states, u


# -- verdicts -----------------------------------------------------------------------------------


def test_satisfying_trajectory() -> None:
    m = make_mission()
    t, states, u = straight()  # x = 0.5 .. 6.5 along y = 1, reaching the goal at t = 3
    r = check_trajectory(m, t, states, u)
    assert isinstance(r, CheckResult)
    assert r.satisfied and r.reasons == []
    # F[0,3] goal: the best sample is (6.5, 1): 0.5 inside the pentagon's left edge x = 6
    # G[0,3] !hazard: the closest sample to the box [2,3]x[4,5] is (2.5, 1): 3 below it
    assert r.subtasks == (("F[0,3] goal", pytest.approx(0.5)), ("G[0,3] !hazard", 3.0))
    assert r.robustness == pytest.approx(0.5, abs=1e-12)
    assert r.collisions == () and r.outside_workspace == () and r.bound_violations == ()
    assert r.dynamics_error == pytest.approx(0.0, abs=1e-12) and r.start_error == 0.0
    assert (r.tau, r.n_samples, r.duration, r.horizon) == (0.5, 7, 3.0, 3.0)


def test_violating_trajectory() -> None:
    m = make_mission()
    t, states, u = straight(v=1.0)  # ends at x = 3.5: never in the goal
    r = check_trajectory(m, t, states, u)
    assert not r.satisfied
    assert r.robustness == pytest.approx(3.5 - 6.0)
    assert r.subtasks[0][1] == pytest.approx(-2.5) and r.subtasks[1][1] >= 0
    assert any("spec violated" in s for s in r.reasons)


def test_polygon_robustness_by_hand() -> None:
    # the pentagon's slanted edges (9,2)-(7.5,3) and (7.5,3)-(6,2); positions only
    m = make_mission("F[0,1] goal")
    t = np.array([0.0, 0.5, 1.0])
    xy = np.array([[7.5, 3.5], [8.0, 2.5], [9.5, 1.0]])
    r = check_trajectory(m, t, xy)
    # (7.5, 3.5): 0.5 above the apex (7.5, 3) -> -0.5
    # (8.0, 2.5): inside; distance to the line through (9,2),(7.5,3):
    #   normal (1, 1.5)/sqrt(3.25), (8 - 9) * 1 + (2.5 - 2) * 1.5 = -0.25 -> 0.25 / sqrt(3.25)
    # (9.5, 1.0): 0.5 right of x = 9 -> -0.5
    want = 0.25 / math.sqrt(3.25)
    assert r.robustness == pytest.approx(want, abs=1e-6)
    assert r.subtasks == (("F[0,1] goal", pytest.approx(want, abs=1e-6)),)
    assert r.satisfied and r.dynamics_error is None and r.start_error is None


def test_subtasks_are_top_level_conjuncts() -> None:
    m = make_mission("(F[0,1] home | F[0,1] goal) & G[0,1] !hazard & true")
    t, states, u = straight(steps=2)
    r = check_trajectory(m, t, states, u)
    assert [s for s, _ in r.subtasks] == ["F[0,1] home | F[0,1] goal", "G[0,1] !hazard", "true"]
    assert r.subtasks[2][1] == math.inf
    assert r.robustness == min(v for _, v in r.subtasks)


# -- collisions -------------------------------------------------------------------------------


def _positions(m: Mission, pts: list[tuple[float, float]]) -> CheckResult:
    xy = np.asarray(pts, dtype=float)
    return check_trajectory(m, m.tau * np.arange(len(xy)), xy)


def test_segment_through_obstacle_with_both_ends_outside() -> None:
    m = make_mission("true")
    r = _positions(m, [(3.0, 3.0), (3.5, 3.0), (5.5, 3.0), (6.0, 3.0)])
    assert r.collisions == ({"segment": 1, "t": 0.5, "obstacle": 0},)
    assert not r.satisfied and "collide with obstacle(s) 0" in r.reasons[0]


def test_touching_an_obstacle_is_not_a_collision_with_radius_zero() -> None:
    m = make_mission("true")
    # along the bottom edge y = 2 of the box [4,5]x[2,4], through its corner (5, 2) only,
    # then ending on its left edge x = 4 and back
    path = [(3.0, 2.0), (6.0, 2.0), (6.0, 3.0), (4.0, 1.0), (3.0, 1.0), (3.0, 3.0), (4.0, 3.0)]
    r = _positions(m, [*path, (3.0, 3.0)])
    assert r.collisions == ()
    assert r.satisfied
    # ... but with a footprint, being closer than the radius collides
    m2 = make_mission("true", radius=0.1, start=(3.0, 2.0, 0.0))
    r2 = _positions(m2, [(3.0, 2.0), (6.0, 2.0), (6.0, 1.0)])
    assert [c["segment"] for c in r2.collisions] == [0]


def test_footprint_distance_threshold() -> None:
    m = make_mission("true", radius=0.3)
    near = _positions(m, [(3.0, 1.75), (6.0, 1.75)])  # 0.25 below the box: hit
    far = _positions(m, [(3.0, 1.65), (6.0, 1.65)])  # 0.35 below: clear
    assert near.collisions and not far.collisions


def test_circle_obstacle_is_exact() -> None:
    m = make_mission("true")
    # circle centre (8, 5), radius 0.5: passing 0.49 above the centre hits, 0.51 misses
    assert _positions(m, [(7.0, 5.49), (9.0, 5.49)]).collisions[0]["obstacle"] == 1
    assert _positions(m, [(7.0, 5.51), (9.0, 5.51)]).collisions == ()
    # tangent (distance exactly 0.5) touches: not a collision with radius 0
    assert _positions(m, [(7.0, 5.5), (9.0, 5.5)]).collisions == ()
    # with a 0.1 footprint the tangent path collides
    m2 = make_mission("true", radius=0.1)
    assert _positions(m2, [(7.0, 5.55), (9.0, 5.55)]).collisions != ()


def test_standing_still_inside_an_obstacle() -> None:
    m = make_mission("true")
    r = _positions(m, [(4.5, 3.0), (4.5, 3.0)])
    assert r.collisions == ({"segment": 0, "t": 0.0, "obstacle": 0},)
    one = check_trajectory(m, np.array([0.0]), np.array([[4.5, 3.0]]))
    assert one.collisions and one.n_samples == 1


# -- workspace -----------------------------------------------------------------------------------


def test_leaving_the_workspace() -> None:
    m = make_mission("true")
    r = _positions(m, [(9.0, 1.0), (10.5, 1.0), (9.0, 1.0)])
    assert r.outside_workspace == ({"segment": 0, "t": 0.0}, {"segment": 1, "t": 0.5})
    assert not r.satisfied
    on_edge = _positions(m, [(9.0, 0.0), (10.0, 0.0), (10.0, 6.0)])
    assert on_edge.outside_workspace == ()


def test_segment_cutting_a_non_convex_workspace_corner() -> None:
    ell = Shape.make_polygon([(0, 0), (10, 0), (10, 2), (2, 2), (2, 6), (0, 6)])
    m = make_mission("true", workspace=ell)
    # both ends inside the L, the segment crosses the missing corner
    r = _positions(m, [(1.0, 5.0), (9.0, 1.0)])
    assert r.outside_workspace == ({"segment": 0, "t": 0.0},)


# -- inputs, dynamics, start --------------------------------------------------------------------


def test_input_bound_violation() -> None:
    m = make_mission("true")
    u = np.array([[2.0, 0.0], [5.0, 0.0], [1.0, -1.5]])
    t, states = rollout(m.robot.start, u, m.tau)
    r = check_trajectory(m, t, states, u)
    assert [(b["step"], b["input"], b["value"]) for b in r.bound_violations] == [
        (1, "v", 5.0),
        (2, "omega", -1.5),
    ]
    assert r.bound_violations[0]["bounds"] == [-4.0, 4.0]
    assert r.dynamics_error == pytest.approx(0.0, abs=1e-12)
    assert not r.satisfied and any("input bound" in s for s in r.reasons)
    # within tolerance 1e-7 is fine
    u2 = np.array([[4.0 + 5e-8, 0.0]])
    t2, s2 = rollout(m.robot.start, u2, m.tau)
    assert check_trajectory(m, t2, s2, u2).bound_violations == ()


def test_states_not_following_eq23() -> None:
    m = make_mission("true")
    t, states, u = straight()
    states = states.copy()
    states[3, 1] += 1e-3  # a kink the controls cannot explain
    r = check_trajectory(m, t, states, u)
    assert r.dynamics_error == pytest.approx(1e-3, rel=1e-6)
    assert not r.satisfied and any("eq. (23)" in s for s in r.reasons)
    res = dynamics_residual(states, u, m.tau)
    assert res.shape == (6, 3) and np.argmax(np.abs(res[:, 1])) in (2, 3)


def test_heading_modulo_two_pi_follows_eq23() -> None:
    m = make_mission("true", start=(3.0, 1.0, 3.0))
    u = np.array([[0.5, 1.0]] * 4)
    t, states = rollout(m.robot.start, u, m.tau)
    assert states[-1, 2] > math.pi
    wrapped = states.copy()
    wrapped[:, 2] = np.mod(wrapped[:, 2] + math.pi, 2 * math.pi) - math.pi
    assert not np.allclose(wrapped, states)
    r = check_trajectory(m, t, wrapped, u)
    assert r.dynamics_error == pytest.approx(0.0, abs=1e-9) and r.start_error == 0.0
    assert r.satisfied


def test_start_mismatch() -> None:
    m = make_mission("true", start=(0.5, 1.2, 0.0))
    t, states, u = straight()
    r = check_trajectory(m, t, states, u)
    assert r.start_error == pytest.approx(0.2)
    assert not r.satisfied and any("start" in s for s in r.reasons)


def test_positions_only_with_controls_checks_bounds_but_not_dynamics() -> None:
    m = make_mission("true")
    t, states, u = straight()
    r = check_trajectory(m, t, states[:, :2], u)
    assert r.dynamics_error is None and r.start_error == 0.0
    assert any("no heading" in n for n in r.notes)


# -- sampling -------------------------------------------------------------------------------------


def test_monitor_uses_the_trajectory_period() -> None:
    m = make_mission("F[0,0.3] goal", tau=0.1)
    xy = np.array([[5.0, 1.0], [6.5, 1.0], [5.0, 1.0]])  # in the goal only at t = 0.2
    with pytest.warns(StlctlWarning, match=r"rounded to \[0,0.2\]"):
        r = check_trajectory(m, np.array([0.0, 0.2, 0.4]), xy)
    assert r.tau == 0.2 and r.spec == "F[0,0.2] goal"
    assert r.robustness == pytest.approx(0.5)
    assert any("differs from the mission's tau" in n for n in r.notes)


@pytest.mark.parametrize(
    ("t", "fragment"),
    [
        ([0.0, 0.5, 0.5, 1.5], "sample 2: t = 0.5 does not increase"),
        ([0.0, 0.5, 0.4], "sample 2"),
        ([0.0, 0.5, 1.1, 1.5], "sample 2: t = 1.1 breaks uniform sampling"),
        ([0.1, 0.6, 1.1], "sample 0: t must start at 0"),
        ([0.0, math.nan, 1.0], "sample 1"),
    ],
)
def test_bad_times_name_the_row(t: list[float], fragment: str) -> None:
    m = make_mission("true")
    with pytest.raises(TrajectoryError, match=fragment):
        check_trajectory(m, np.asarray(t), np.ones((len(t), 2)))


def test_sample_period_tolerance() -> None:
    assert sample_period(np.array([0.0, 0.1, 0.2, 0.30000000001])) == pytest.approx(0.1)
    assert sample_period(np.array([0.0])) is None


def test_bad_shapes() -> None:
    m = make_mission("true")
    t = np.array([0.0, 0.5, 1.0])
    with pytest.raises(TrajectoryError, match="states"):
        check_trajectory(m, t, np.ones((2, 2)))
    with pytest.raises(TrajectoryError, match="controls"):
        check_trajectory(m, t, np.ones((3, 3)), np.ones((3, 2)))
    with pytest.raises(TrajectoryError, match="sample 1: y"):
        check_trajectory(m, t, np.array([[1.0, 1.0], [1.0, np.inf], [1.0, 1.0]]))
    with pytest.raises(TrajectoryError, match="control 0: omega"):
        check_trajectory(m, t, np.ones((3, 3)), np.array([[1.0, np.nan], [0.0, 0.0]]))


def test_to_dict_is_strict_json() -> None:
    m = make_mission("F[0,1] goal & true")
    t, states, u = straight(v=1.0, steps=2)
    d = check_trajectory(m, t, states, u).to_dict()
    text = json.dumps(d, allow_nan=False)
    back = json.loads(text)
    assert back["satisfied"] is False
    assert back["subtasks"][1] == {
        "spec": "true",
        "robustness": "Infinity",
        "robustness_bounds": ["Infinity", "Infinity"],
        "verdict": "satisfied",
        "satisfied": True,
    }
    assert set(back) >= {"satisfied", "robustness", "subtasks", "collisions", "tau"}


# -- files ---------------------------------------------------------------------------------------


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_csv_any_column_order_extra_columns_warn(tmp_path: Path) -> None:
    m = make_mission("true")
    p = write(tmp_path, "traj.csv", "y, t ,X,speed\n1,0,0.5,3\n1,0.5,1.5,3\n\n1,1.0,2.5,3\n")
    with pytest.warns(StlctlWarning, match="ignoring extra columns 'speed'"):
        mm, t, states, controls = load_trajectory(p, m)
    assert mm is m and controls is None
    assert t.tolist() == [0.0, 0.5, 1.0]
    assert states.tolist() == [[0.5, 1.0], [1.5, 1.0], [2.5, 1.0]]


def test_csv_with_theta(tmp_path: Path) -> None:
    p = write(tmp_path, "traj.csv", "t,x,y,theta\n0,0.5,1,0\n0.5,1.5,1,0.1\n")
    _, _, states, _ = load_trajectory(p, make_mission("true"))
    assert states.shape == (2, 3)


def test_json_rows_dicts_and_lists(tmp_path: Path) -> None:
    m = make_mission()
    rows = [{"t": 0.5 * k, "x": 0.5 + k, "y": 1.0} for k in range(7)]
    p = write(tmp_path, "rows.json", json.dumps(rows))
    mm, t, states, controls = load_trajectory(p, m)
    r = check_trajectory(mm, t, states, controls)
    assert r.satisfied and r.robustness == pytest.approx(0.5)
    p2 = write(tmp_path, "lists.json", json.dumps([[0.5 * k, 0.5 + k, 1.0, 0.0] for k in range(7)]))
    _, t2, s2, _ = load_trajectory(p2, m)
    assert s2.shape == (7, 3) and np.array_equal(t2, t)


def _traj_object(**over: object) -> dict[str, object]:
    t, states, u = straight()
    d: dict[str, object] = {
        "format": "stlctl.trajectory/1",
        "tau": 0.5,
        "t": t.tolist(),
        "states": states.tolist(),
        "controls": u.tolist(),
    }
    d.update(over)
    return {k: v for k, v in d.items() if v is not None}


def test_trajectory_json_with_mission_given(tmp_path: Path) -> None:
    p = write(tmp_path, "trajectory.json", json.dumps(_traj_object()))
    mm, t, states, controls = load_trajectory(p, make_mission())
    assert states.shape == (7, 3) and controls is not None and controls.shape == (6, 2)
    assert check_trajectory(mm, t, states, controls).satisfied


BAD_FILES = [
    ("a.csv", "t,x\n0,1\n", "missing column 'y'"),
    ("a.csv", "t,x,y\n0,1,1\n0.5,abc,1\n", r"a.csv:3, column 'x': expected a number, got 'abc'"),
    ("a.csv", "t,x,y\n0,1,nan\n", r"a.csv:2, column 'y': expected a finite number"),
    ("a.csv", "t,x,y\n0,1,1\n0.5,1\n", r"a.csv:3: expected 3 fields"),
    ("a.csv", "t,x,y\n", "no data rows"),
    ("a.csv", "0,1,1\n0.5,1,1\n", "header"),
    ("a.csv", "t,x,y,x\n0,1,1,1\n", "column 'x' appears twice"),
    ("a.csv", "t,x,y\n0,1,1\n0.5,1,1\n1.5,1,1\n", r"a.csv:4: t = 1.5 breaks uniform sampling"),
    ("a.csv", "t,x,y\n0,1,1\n0.5,1,1\n0.5,1,1\n", r"a.csv:4: t = 0.5 does not increase"),
    ("a.csv", "", "empty"),
    ("r.json", '[{"t": 0, "x": 1}]', "row 0: missing key 'y'"),
    ("r.json", '[{"t": 0, "x": 1, "y": "2"}]', "row 0, key 'y': expected a number"),
    ("r.json", '[{"t": 0, "x": 1, "y": true}]', "row 0, key 'y': expected a number"),
    ("r.json", "[[0, 1, 1], [0.5, 1, 1, 0]]", "row 1: has 4 values"),
    ("r.json", "[[0, 1]]", "row 0: expected"),
    ("r.json", "[]", "empty"),
    ("r.json", "[0, 1]", "row 0: expected an object or a list"),
    ("r.json", '[{"t": 0, "x": 1, "y": NaN}]', "expected a finite number"),
    ("r.json", '{"t": [0], ', r"r.json:1:\d+: invalid JSON"),
    ("r.json", '"hello"', "expected a JSON object"),
    ("o.json", '{"tau": 0.5}', "missing key 'format'"),
    ("o.json", '{"format": "other/2"}', "unsupported"),
    ("o.json", '{"format": "stlctl.trajectory/1", "t": [0]}', "missing key 'tau'"),
]


@pytest.mark.parametrize(("name", "text", "fragment"), BAD_FILES)
def test_bad_files_raise_trajectory_error(
    tmp_path: Path, name: str, text: str, fragment: str
) -> None:
    p = write(tmp_path, name, text)
    with pytest.raises(TrajectoryError, match=fragment) as info:
        load_trajectory(p, make_mission("true"))
    assert str(p) in str(info.value)


@pytest.mark.parametrize(
    ("over", "fragment"),
    [
        ({"tau": -1}, "'tau': expected a positive number"),
        ({"tau": 0.25}, "does not match the period of 't'"),
        ({"t": [0.0, 0.5]}, "'states': expected 2 rows, got 7"),
        ({"t": []}, "'t': expected a non-empty list"),
        ({"states": [[0, 0, 0]] * 6 + [[0, 0]]}, r"'states\[6\]': expected 3 numbers"),
        ({"states": [[0, 0, 0, 0]] * 7}, r"'states\[0\]': expected 2 or 3 numbers"),
        ({"controls": [[0, 0]] * 7}, "'controls': expected 6 rows"),
        ({"controls": [[0, "fast"]] * 6}, r"'controls\[0\]\[1\]': expected a number"),
        ({"t": [0, 0.5, 1, 1.5, 2, 2.5, 2.75]}, r"'t\[6\]'"),
    ],
)
def test_bad_trajectory_objects(tmp_path: Path, over: dict[str, object], fragment: str) -> None:
    p = write(tmp_path, "trajectory.json", json.dumps(_traj_object(**over)))
    with pytest.raises(TrajectoryError, match=fragment):
        load_trajectory(p, make_mission())


def test_missing_mission_is_asked_for(tmp_path: Path) -> None:
    for name, text in [
        ("a.csv", "t,x,y\n0,1,1\n"),
        ("r.json", "[[0, 1, 1]]"),
        ("trajectory.json", json.dumps(_traj_object())),
    ]:
        with pytest.raises(TrajectoryError, match="--mission"):
            load_trajectory(write(tmp_path, name, text), None)


def test_unreadable_files(tmp_path: Path) -> None:
    with pytest.raises(TrajectoryError, match="no such file"):
        load_trajectory(tmp_path / "nope.json", None)
    with pytest.raises(TrajectoryError, match="is a directory"):
        load_trajectory(tmp_path, None)
    p = tmp_path / "bin.csv"
    p.write_bytes(b"t,x,y\n\xff\xfe\n")
    with pytest.raises(TrajectoryError, match="not UTF-8"):
        load_trajectory(p, None)


def test_embedded_mission(tmp_path: Path) -> None:
    embedded = {
        "name": "embedded",
        "workspace": {"box": [0, 0, 10, 6]},
        "tau": 0.5,
        "robot": {"start": [0.5, 1.0, 0.0], "v": [-4, 4], "omega": [-1, 1]},
        "regions": {"goal": {"polygon": [list(p) for p in GOAL]}},
        "spec": "F[0,3] goal",
    }
    p = write(tmp_path, "trajectory.json", json.dumps(_traj_object(mission=embedded)))
    m, t, states, controls = load_trajectory(p, None)
    assert m.name == "embedded"
    assert check_trajectory(m, t, states, controls).robustness == pytest.approx(0.5)
    # a broken embedded mission is a named error naming the file
    embedded["tau"] = "fast"
    p2 = write(tmp_path, "bad.json", json.dumps(_traj_object(mission=embedded)))
    with pytest.raises(StlctlError, match=r"bad\.json") as info:
        load_trajectory(p2, None)
    assert "tau" in str(info.value)
    # --mission overrides the embedded one
    other = make_mission("true")
    assert load_trajectory(p2, other)[0] is other
