"""The local planner (§3.2): STLSat against the monitor, feasible edges, Alg. 2, budgets."""

from __future__ import annotations

import itertools
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stlctl.decompose import decompose
from stlctl.errors import Reason
from stlctl.geometry import Shape
from stlctl.mission import load_mission_file
from stlctl.planner import planning_space, sample, stlsat
from stlctl.regions import plan_region, region_of
from stlctl.stitch import stitch
from stlctl.stl.fragment import Kind, SubTask
from stlctl.stl.parser import parse
from stlctl.stl.robustness import atom_signals_from_regions, robustness

from .conftest import DATA, MISSIONS

TAU = 1.0
BOX = Shape.make_box(0.0, 0.0, 1.0, 1.0)
WS = Shape.make_box(-5, -5, 5, 5).geom


@st.composite
def local_subtask(draw):
    kind = draw(st.sampled_from([k for k in Kind if k != Kind.U]))
    a = draw(st.integers(0, 6))
    b = draw(st.integers(a, 10))
    if kind in (Kind.F, Kind.G):
        return kind, (a, b), None
    a2 = draw(st.integers(0, 3))
    b2 = draw(st.integers(a2, 5))
    return kind, (a, b), (a2, b2)


def _text(kind, I, I2):  # noqa: E741
    if kind == Kind.F:
        return f"F[{I[0]},{I[1]}] r"
    if kind == Kind.G:
        return f"G[{I[0]},{I[1]}] r"
    o, i = ("F", "G") if kind == Kind.FG else ("G", "F")
    return f"{o}[{I[0]},{I[1]}] {i}[{I2[0]},{I2[1]}] r"


@settings(max_examples=300, deadline=None)
@given(local_subtask(), st.lists(st.booleans(), min_size=16, max_size=16), st.data())
def test_stlsat_agrees_with_the_monitor(sub, inside, data):
    """STLSat true <=> the sub-task's robustness on the same points is >= 0 (margin 0)."""
    kind, I, I2 = sub  # noqa: E741
    pts = np.array([[0.5, 0.5] if b else [2.0, 0.5] for b in inside])
    # some points exactly on the boundary count as inside (eq. 1)
    if data.draw(st.booleans()):
        pts[inside.index(True) if True in inside else 0] = [1.0, 0.3]
    task = SubTask(kind, I, parse("r", regions=["r"]), TAU, I2, "")
    if task.ati[1] >= len(pts):
        return
    region = plan_region("r", region_of(task.phi, {"r": BOX}, WS), 0.0)
    sat, ks = stlsat(pts, 0, task, region)
    rho = robustness(
        parse(_text(kind, I, I2), regions=["r"]),
        atom_signals_from_regions({"r": BOX}, pts),
        len(pts),
        TAU,
    )
    assert sat == (rho >= 0), (_text(kind, I, I2), inside, ks)
    if sat:  # every satisfaction pair lies in the region (Definition 3.4)
        assert all(region.contains(pts[k])[0] for k in ks)


@settings(max_examples=300, deadline=None)
@given(
    st.integers(0, 6),
    st.integers(0, 8),
    st.lists(st.sampled_from("-rsb"), min_size=16, max_size=16),
)
def test_until_stlsat_agrees_with_the_monitor(a, extra, labels):
    """``s U[a,b] r``: STLSat true <=> robustness >= 0; the pairs are s at every step up to
    the chosen k*, where r holds as well (§2.1: φ1 on [0, k*], k* included)."""
    b = a + extra
    if b >= len(labels):
        return
    where = {"-": [5.0, 0.5], "r": [0.25, 0.5], "s": [1.25, 0.5], "b": [0.75, 0.5]}
    pts = np.array([where[c] for c in labels])
    shapes = {"r": Shape.make_box(0.0, 0.0, 1.0, 1.0), "s": Shape.make_box(0.5, 0.0, 1.5, 1.0)}
    phi2, phi1 = parse("r", regions=["r"]), parse("s", regions=["s"])
    task = SubTask(Kind.U, (0, b), phi2, TAU, (a, b), "", phi1)
    r_reg = plan_region("r", region_of(phi2, shapes, WS), 0.0)
    s_reg = plan_region("s", region_of(phi1, shapes, WS), 0.0)
    sat, ks = stlsat(pts, 0, task, r_reg, s_reg)
    rho = robustness(
        parse(f"s U[{a},{b}] r", regions=["r", "s"]),
        atom_signals_from_regions(shapes, pts),
        len(pts),
        TAU,
    )
    assert sat == (rho >= 0), (a, b, labels, ks)
    if sat:
        assert ks == list(range(ks[-1] + 1)) and a <= ks[-1] <= b
        assert all(s_reg.contains(pts[k])[0] for k in ks) and r_reg.contains(pts[ks[-1]])[0]


@settings(max_examples=200, deadline=None)
@given(
    st.integers(0, 6),
    st.integers(0, 6),
    st.integers(1, 6),
    st.lists(st.sampled_from("-rsb"), min_size=16, max_size=16),
)
def test_until_piece_before_the_last_is_met_by_phi2_or_phi1_throughout(a, c, more, labels):
    """A piece ``[0, c]`` of ``s U[a,b] r`` (``c < b``) holds iff ``(s U[a,c] r) | G[0,c] s``."""
    b = c + more
    where = {"-": [5.0, 0.5], "r": [0.25, 0.5], "s": [1.25, 0.5], "b": [0.75, 0.5]}
    pts = np.array([where[x] for x in labels])
    shapes = {"r": Shape.make_box(0.0, 0.0, 1.0, 1.0), "s": Shape.make_box(0.5, 0.0, 1.5, 1.0)}
    phi2, phi1 = parse("r", regions=["r"]), parse("s", regions=["s"])
    task = SubTask(Kind.U, (0, c), phi2, TAU, (a, b), "", phi1)
    r_reg = plan_region("r", region_of(phi2, shapes, WS), 0.0)
    s_reg = plan_region("s", region_of(phi1, shapes, WS), 0.0)
    sat, ks = stlsat(pts, 0, task, r_reg, s_reg)
    spec = f"(s U[{a},{c}] r) | G[0,{c}] s" if a <= c else f"G[0,{c}] s"
    rho = robustness(
        parse(spec, regions=["r", "s"]), atom_signals_from_regions(shapes, pts), len(pts), TAU
    )
    assert sat == (rho >= 0), (a, b, c, labels, ks)


def test_patrol_pairs_are_a_thin_subset():
    task = SubTask(Kind.GF, (0, 10), parse("r", regions=["r"]), TAU, (0, 4), "")
    pts = np.tile([0.5, 0.5], (15, 1))
    region = plan_region("r", BOX.geom, 0.0)
    sat, ks = stlsat(pts, 0, task, region)
    assert sat and ks == [4, 9, 14]  # one hit in every window of 5 samples


@pytest.mark.parametrize("path", MISSIONS, ids=lambda p: p.stem)
def test_global_waypoints_satisfy_the_spec(path):
    """Issue 3: Γ satisfies the spec by the monitor, avoids obstacles, never exceeds v_max;
    beyond the fragment, Γ of the first strengthening that plans satisfies the ORIGINAL spec."""
    from stlctl.check import self_check
    from stlctl.stl.strengthen import strengthenings

    m = load_mission_file(path)
    space = planning_space(m)
    for seed in range(3):
        for cand in itertools.islice(strengthenings(m.formula, m.tau), 8):  # first that plans
            d = decompose(cand.subtasks)
            res = sample(space, d, np.random.default_rng(seed), deadline=time.monotonic() + 30)
            if res.ok:
                break
        assert res.ok, res.message
        plan = stitch(np.array(m.robot.start[:2]), m.tau, [(r.points, r.pairs) for r in res.local])
        assert plan.K == d.K and plan.waypoints[0, 0] == 0
        chk = self_check(m, plan.waypoints[:, 0], plan.positions)  # every moving obstacle
        assert chk.satisfied, (seed, chk.to_dict())
        speed = np.hypot(*np.diff(plan.positions, axis=0).T) / m.tau
        assert speed.max() <= m.robot.v_max
        assert all(0 <= p.k <= plan.K for p in plan.pairs)


def test_same_seed_same_waypoints(scenario1):
    from stlctl.stl.fragment import subtasks

    d = decompose(subtasks(scenario1.formula, scenario1.tau))
    space = planning_space(scenario1)
    runs = [
        sample(space, d, np.random.default_rng(7), deadline=time.monotonic() + 30) for _ in range(2)
    ]
    assert all(r.ok for r in runs)
    for a, b in zip(runs[0].local, runs[1].local, strict=True):
        assert np.array_equal(a.points, b.points)


def test_out_of_reach_is_unreachable_at_once_naming_the_task():
    from stlctl.stl.fragment import subtasks

    m = load_mission_file(DATA / "infeasible-out-of-reach.yaml")
    d = decompose(subtasks(m.formula, m.tau))
    res = sample(planning_space(m), d, np.random.default_rng(0), deadline=time.monotonic() + 5)
    assert not res.ok and res.reason == Reason.UNREACHABLE
    assert res.failed_task == 1 and res.failed_subtasks == ("F[0,2] goal",)
    assert res.attempts == ()  # no tree was grown
    assert "local task 1" in res.message and "F[0,2] goal" in res.message
    assert "further than v_max x 2 s" in res.message


def test_time_limit_is_a_status(scenario1):
    from stlctl.stl.fragment import subtasks

    d = decompose(subtasks(scenario1.formula, scenario1.tau))
    res = sample(planning_space(scenario1), d, np.random.default_rng(0), deadline=0.0)
    assert not res.ok and res.reason == Reason.TIME_LIMIT


@pytest.mark.parametrize("path", sorted((DATA / "planner").glob("*.yaml")), ids=lambda p: p.stem)
def test_regression_missions_plan_and_solve(path):
    from stlctl.pipeline import solve

    m = load_mission_file(path)
    for seed in range(2):
        r = solve(m, seed=seed)
        assert r.solved, (seed, r.message)
        assert r.check.robustness >= m.optimizer.margin - 1e-6


def test_a_target_only_the_speed_cap_keeps_out_of_reach_is_planned_faster() -> None:
    """The cap 0.6 x 3 = 1.8 m/s is too slow for ~36.5 m in 20 s; the planner raises it."""
    from stlctl.pipeline import solve

    mission = {
        "workspace": {"box": [0, 0, 40, 3]},
        "tau": 0.1,
        "robot": {"start": [1.0, 1.5, 0.0], "v": [-3, 3], "omega": [-1, 1]},
        "regions": {"goal": {"box": [37.5, 0.8, 39.5, 2.2]}},
        "spec": "F[0,20] goal",
    }
    res = solve(mission, seed=0)
    assert res.solved, res.message
    far = solve({**mission, "spec": "F[0,10] goal"}, seed=0)  # beyond v_max: at once
    assert far.reason.value == "unreachable" and "speed_margin" not in far.message


def test_unreachable_prints_the_distance_and_the_reach_apart() -> None:
    """A goal 10.002 m away with 10 m of reach said "10.00 m ..., further than v_max x
    20 s = 10.00 m": the planner's message must show the gap."""
    from stlctl.mission import load_mission
    from stlctl.stl.fragment import subtasks

    m = load_mission(
        {
            "workspace": {"box": [0, 0, 12, 2]},
            "tau": 0.1,
            "robot": {"start": [0.5, 1.0, 0.0], "v": [-0.5, 0.5], "omega": [-1, 1]},
            "regions": {"goal": {"box": [10.502, 0.5, 11.9, 1.5]}},
            "spec": "F[0,20] goal",
        }
    )
    d = decompose(subtasks(m.formula, m.tau))
    res = sample(planning_space(m), d, np.random.default_rng(0), deadline=time.monotonic() + 30)
    assert not res.ok and res.reason == Reason.UNREACHABLE
    assert "is 10.002 m from the start, further than v_max x 20 s = 10.000 m" in res.message


def test_a_speed_beyond_v_max_names_the_planners_margin() -> None:
    """A goal 9.99 m away in 20 s at v_max = 0.5 m/s (0.4995 m/s needed) said "needs about
    0.51 m/s, more than v_max = 0.5 m/s", as if the spec were infeasible: that speed is to the
    planner's target, kept optimizer.margin inside the region."""
    from stlctl.mission import load_mission
    from stlctl.stl.fragment import subtasks

    m = load_mission(
        {
            "workspace": {"box": [0, 0, 12, 2]},
            "tau": 0.1,
            "robot": {"start": [0.5, 1.0, 0.0], "v": [-0.5, 0.5], "omega": [-1, 1]},
            "regions": {"goal": {"box": [10.49, 0.5, 11.9, 1.5]}},
            "spec": "F[0,20] goal",
        }
    )
    d = decompose(subtasks(m.formula, m.tau))
    res = sample(planning_space(m), d, np.random.default_rng(0), deadline=time.monotonic() + 30)
    assert not res.ok and res.reason == Reason.PLANNER_BUDGET
    assert "more than v_max = 0.5 m/s" in res.message
    assert "kept optimizer.margin = 0.05 m inside" in res.message
    assert "may still be feasible" in res.message


@pytest.mark.parametrize(
    ("spec", "words"),
    [
        ("G[0,10] a", "from the start, but the robot must be inside it from t = 0"),
        ("G[2,10] a", "further than v_max x 2 s = 2.00 m (the robot must be inside it from t = 2"),
    ],
)
def test_always_with_the_robot_outside_at_its_start_says_so(spec: str, words: str) -> None:
    from stlctl.mission import load_mission
    from stlctl.stl.fragment import subtasks

    m = load_mission(
        {
            "name": "g-outside",
            "workspace": {"box": [0, 0, 10, 10]},
            "tau": 0.1,
            "robot": {"start": [1, 1, 0], "v": [-1, 1], "omega": [-1, 1]},
            "regions": {"a": {"box": [6, 6, 8, 8]}},
            "spec": spec,
        }
    )
    d = decompose(subtasks(m.formula, m.tau))
    res = sample(planning_space(m), d, np.random.default_rng(0), deadline=time.monotonic() + 60)
    assert not res.ok and res.reason == Reason.UNREACHABLE
    assert res.attempts == () and words in res.message


def test_a_gap_only_the_optimiser_fits_through_is_no_infinite_speed():
    """issue 20, part 5: with ``optimizer.margin: 0`` two circles 0.02 m apart leave a way for
    the optimiser (the quick test passes) but none for the planner, whose obstacles are grown
    a little more; the message said "needs about inf m/s"."""
    from stlctl.mission import load_mission
    from stlctl.stl.fragment import subtasks

    m = load_mission(
        {
            "workspace": {"box": [0, 0, 10, 8]},
            "tau": 0.1,
            "robot": {"start": [1.0, 4.0, 0.0], "v": [-2, 2]},
            "obstacles": [
                {"circle": {"center": [5.0, 2.49], "radius": 1.5}},
                {"circle": {"center": [5.0, 5.51], "radius": 1.5}},
                {"box": [4.9, 0.0, 5.1, 1.2]},
                {"box": [4.9, 6.8, 5.1, 8.0]},
            ],
            "regions": {"goal": {"box": [8.5, 3.5, 9.5, 4.5]}},
            "spec": "F[0,10] goal",
            "optimizer": {"margin": 0},
        }
    )
    d = decompose(subtasks(m.formula, m.tau))
    res = sample(planning_space(m), d, np.random.default_rng(0), deadline=time.monotonic() + 30)
    assert not res.ok and res.reason == Reason.PLANNER_BUDGET
    assert "inf" not in res.message and "nan" not in res.message, res.message
    assert "from (1.00, 4.00) no way through the planner's free space" in res.message
    assert "cannot pass a gap narrower than 0.04 m" in res.message


def _open_space():
    from stlctl.mission import load_mission

    m = load_mission(
        {
            "name": "open",
            "workspace": {"box": [0, 0, 6, 4]},
            "tau": 0.1,
            "robot": {"start": [1, 2, 0], "v": [-1, 1], "omega": [-1.5, 1.5], "radius": 0.1},
            "regions": {"b": {"box": [4, 1.5, 5, 2.5]}},
            "spec": "F[0,30] b",
        }
    )
    return planning_space(m)


def _counting(monkeypatch: pytest.MonkeyPatch, module: object, name: str) -> list[int]:
    calls = [0]
    orig = getattr(module, name)

    def counted(*a: object, **kw: object) -> object:
        calls[0] += 1
        return orig(*a, **kw)

    monkeypatch.setattr(module, name, counted)
    return calls


def test_a_tree_from_where_other_robots_run_the_robot_down_is_not_grown(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Issue 23: a root no move keeps clear of the others for a few steps gives no tree at
    all (before, the whole budget of edges was checked: 4 x 3000 iterations)."""
    from stlctl.deadline import Deadline
    from stlctl.planner import reserve, rrt
    from stlctl.planner.space import MovingDisc

    space = _open_space()
    p = np.array([1.0, 2.0])
    ang = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    ring = [p + np.outer(np.linspace(1.0, 0.0, 8), [np.cos(a), np.sin(a)]) for a in ang]
    space = space.with_others([MovingDisc(r, 0.45) for r in ring])
    calls = _counting(monkeypatch, reserve.SpaceTimeIndex, "clear")
    target = space.plan_region(parse("b"))
    rng = np.random.default_rng(0)
    got = rrt.gen_tree(space, p, 0, target, 0, 300, (), rng, Deadline.after(60))
    assert got is None
    assert calls[0] <= 2


def test_a_boxed_in_tree_gives_up_early(monkeypatch: pytest.MonkeyPatch) -> None:
    """Issue 23: among other robots' plans a tree that hardly grows (every extension blocked,
    as for a robot boxed in by others passing) stops after STALL_AFTER iterations, not the
    budget's 4x; a lone robot's tree keeps its whole budget."""
    from stlctl.deadline import Deadline
    from stlctl.planner import rrt
    from stlctl.planner.space import MovingDisc

    lone = _open_space()
    far = np.tile([5.5, 0.5], (400, 1))
    team = lone.with_others([MovingDisc(far, 0.3)])
    p = np.array([1.0, 2.0])
    target = lone.plan_region(parse("b"))
    calls = [0]

    def blocked(*a: object, **kw: object) -> None:
        calls[0] += 1

    monkeypatch.setattr(rrt, "_extend", blocked)
    for space, most in ((team, rrt.STALL_AFTER + 1), (lone, 4 * lone.tree_budget)):
        calls[0] = 0
        rng = np.random.default_rng(0)
        assert rrt.gen_tree(space, p, 0, target, 0, 300, (), rng, Deadline.after(60)) is None
        assert calls[0] == most
