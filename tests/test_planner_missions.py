"""The planner on the missions of issues 11 and 13: footprint inside the workspace, until as
until, tours, the adaptive speed cap, and infeasibility seen before any tree grows."""

from __future__ import annotations

import dataclasses
import itertools
import math
import time

import numpy as np
import pytest
import shapely

from stlctl.decompose import decompose
from stlctl.errors import Reason
from stlctl.mission import load_mission, load_mission_file
from stlctl.pipeline import solve
from stlctl.planner import planning_space, sample
from stlctl.planner.geodesic import distance_field
from stlctl.planner.tour import Visit, tour
from stlctl.regions import plan_region
from stlctl.stitch import stitch
from stlctl.stl.ast import format_formula
from stlctl.stl.fragment import subtasks

from .conftest import INFEASIBLE, ROOT

L_SHAPE = [[0, 0], [14, 0], [14, 6], [8, 6], [8, 10], [0, 10]]
U_SHAPE = [[0, 0], [12, 0], [12, 10], [8, 10], [8, 3], [4, 3], [4, 10], [0, 10]]


def _plan(m, seed: int = 0):
    d = decompose(subtasks(m.formula, m.tau))
    res = sample(planning_space(m), d, np.random.default_rng(seed), deadline=time.monotonic() + 60)
    return d, res


@pytest.mark.parametrize(
    "ws, start, goal",
    [
        (L_SHAPE, [12.5, 1.5, math.pi], [1.0, 8.0, 2.5, 9.5]),  # round the corner (8, 6)
        (U_SHAPE, [2.0, 8.5, -math.pi / 2], [9.5, 8.0, 11.0, 9.5]),  # round (4, 3) and (8, 3)
    ],
    ids=["L", "U"],
)
def test_planned_segments_keep_the_radius_from_the_workspace_boundary(ws, start, goal):
    """Issue 11: the planner's free space is the workspace eroded by radius + margin."""
    m = load_mission(
        {
            "workspace": {"polygon": ws},
            "tau": 0.1,
            "robot": {"start": start, "v": [-2, 2], "omega": [-1, 1], "radius": 0.2},
            "regions": {"goal": {"box": goal}},
            "spec": "F[0,40] goal",
        }
    )
    boundary = m.workspace.geom.exterior
    for seed in range(4):
        _, res = _plan(m, seed)
        assert res.ok, res.message
        plan = stitch(np.array(start[:2]), m.tau, [(r.points, r.pairs) for r in res.local])
        xy = plan.positions
        segs = shapely.linestrings(np.stack([xy[:-1], xy[1:]], axis=1))
        gap = shapely.distance(boundary, segs)
        assert gap.min() >= m.robot.radius, (seed, float(gap.min()))
        assert m.workspace.geom.covers(shapely.points(xy)).all()


def test_key_and_door_crosses_the_door_only_after_the_key():
    """Issue 13: ``!door U[0,25] key``: !door until k*, the key at k*, free after."""
    m = load_mission_file(ROOT / "missions" / "key-and-door.yaml")
    res = solve(m, seed=0)
    assert res.solved, res.message
    door, key = m.regions["door"].geom, m.regions["key"].geom
    xy = res.states[:, :2]
    in_door = shapely.intersects_xy(door, xy[:, 0], xy[:, 1])
    in_key = shapely.intersects_xy(key, xy[:, 0], xy[:, 1])
    assert in_door.any() and in_key.any()  # the goal is only reachable through the door
    assert np.argmax(in_key) < np.argmax(in_door)
    k_star = max(p.k for p in res.plan.pairs if p.label == "key")
    assert all(p.k <= k_star for p in res.plan.pairs if p.label == "!door")
    assert {p.k for p in res.plan.pairs if p.label == "!door"} == set(range(k_star + 1))


def test_until_split_across_local_tasks_keeps_phi1_until_k_star_or_the_split():
    """``!p4 U[0,30] p3`` split at 20 s: an until piece on [0,20] and one on [20,30] (dropped
    when p3 already held in the first); the pairs ask !p4 up to k* only, wherever k* is."""
    m = load_mission_file(ROOT / "missions" / "paper-scenario-1.yaml")
    d, res = _plan(m)
    assert res.ok
    assert [s.kind.value for s in d.local_tasks[1].subtasks] == ["U"]
    assert "U" in [s.kind.value for s in d.local_tasks[0].subtasks]
    plan = stitch(np.array(m.robot.start[:2]), m.tau, [(r.points, r.pairs) for r in res.local])
    k_p3 = [p.k for p in plan.pairs if p.label == "p3"]
    assert len(k_p3) == 1 and k_p3[0] <= 300
    keep = {p.k for p in plan.pairs if p.label == "!p4"}
    assert keep == set(range(k_p3[0] + 1))


@pytest.mark.parametrize("path", INFEASIBLE, ids=lambda p: p.stem)
def test_infeasible_missions_are_answered_before_any_tree(path):
    """Proved from the original spec before any decomposition or tree (a certificate)."""
    m = load_mission_file(path)
    res = solve(m, seed=0)
    assert res.status.value == "infeasible" and res.reason == Reason.UNREACHABLE
    assert "sample" not in res.seconds and res.decomposition is None and res.plan is None
    assert res.certificate is not None and res.certificate.kind in ("disconnected", "too_far")
    assert res.failed_subtasks == (res.certificate.subtask,)
    assert res.failed_subtasks[0] in res.message
    tops = [m.formula, *getattr(m.formula, "children", ())]
    assert res.certificate.subtask in {format_formula(c) for c in tops}


def _walled(spec: str, wall_top: float = 8.0):
    return load_mission(
        {
            "workspace": {"box": [0, 0, 20, 10]},
            "tau": 0.1,
            "robot": {"start": [9.0, 1.0, 0.0], "v": [-1, 1], "omega": [-1, 1]},
            "obstacles": [{"box": [10.0, 0.0, 10.4, wall_top]}],
            "regions": {"goal": {"box": [11.0, 0.5, 12.0, 1.5]}, "fence": {"box": [8, 8, 12, 10]}},
            "spec": spec,
        }
    )


def test_too_far_round_a_wall_is_unreachable_through_the_free_space():
    """2 m in a straight line, ~15 m round the wall: F[0,10] cannot be met at v_max = 1."""
    _, res = _plan(_walled("F[0,10] goal"))
    assert res.reason == Reason.UNREACHABLE and "through the free space" in res.message
    _, fenced = _plan(_walled("F[0,40] goal & G[0,40] !fence"))
    assert fenced.reason == Reason.UNREACHABLE and "walled off" in fenced.message


def test_a_target_beyond_v_max_says_so_and_names_a_cap_halved_by_replans():
    m = _walled("F[0,13.5] goal")  # ~14.3 m round the wall in 13.5 s; its lower bound 12.7 m
    d = decompose(subtasks(m.formula, m.tau))
    space = planning_space(m)
    res = sample(space, d, np.random.default_rng(0), deadline=time.monotonic() + 30)
    assert res.reason == Reason.PLANNER_BUDGET and res.attempts == (0,)
    assert "more than v_max = 1 m/s" in res.message and "slowed" not in res.message
    slow = sample(space.with_cap(0.3), d, np.random.default_rng(0), deadline=time.monotonic() + 30)
    assert "re-plans after the optimiser failed had slowed the planner's speed cap to 0.30 m/s"
    assert "0.30 m/s (planner.speed_margin x v_max = 0.60 m/s)" in slow.message


def test_tight_window_raises_the_cap_and_solves():
    m = load_mission_file(ROOT / "missions" / "tight-window.yaml")
    _, res = _plan(m)
    assert res.ok and res.v_cap > m.planner.speed_margin * m.robot.v_max
    assert res.v_cap <= m.robot.v_max
    assert solve(m, seed=0).solved


def test_distance_field_is_a_lower_bound_and_sees_walls():
    free = shapely.box(0, 0, 20, 10).difference(shapely.box(10, 0, 10.4, 8))
    f = distance_field(free, np.array([9.0, 1.0]))
    assert f is not None
    true = 2 * math.hypot(1.0, 7.0) + 0.4  # over the wall's top corners
    lb = f.to(shapely.box(11, 0.5, 12, 1.5))
    assert 0.8 * true < lb <= true
    assert f.to(shapely.box(8, 0.5, 8.5, 1.5)) <= 0.5


def _box(label: str, x: float, y: float):
    g = shapely.box(x - 0.3, y - 0.3, x + 0.3, y + 0.3)
    return plan_region(label, g, 0.0)


def test_nearest_point_of_a_piece_inside_on_the_edge_and_outside():
    from stlctl.planner.tour import _Near, _nearest

    piece = _box("b", 2.0, 2.0)  # [1.7, 2.3]^2
    inside, edge, out = np.array([2.1, 1.9]), np.array([2.3, 2.0]), np.array([3.3, 2.0])
    d, q = _nearest(piece, inside)
    assert d == 0.0 and q is inside
    assert _nearest(piece, edge)[0] == 0.0
    d, q = _nearest(piece, out)
    assert d == pytest.approx(1.0) and q == pytest.approx([2.3, 2.0])
    near = _Near()  # one tour's memo: the same answers, each pair computed once
    for p in (inside, out, out.copy(), inside):
        assert near(piece, p)[0] == _nearest(piece, p)[0]
        assert np.array_equal(near(piece, p)[1], _nearest(piece, p)[1])
    assert len(near._known) == 2


def test_tour_visits_a_ring_in_order_and_enters_a_union_at_the_piece_on_the_way():
    m = load_mission_file(ROOT / "missions" / "many-targets.yaml")
    space = planning_space(m)
    ring = [(6 + 4 * math.cos(a), 6 + 4 * math.sin(a)) for a in np.linspace(0, 2 * math.pi, 9)[:-1]]
    shuffled = [ring[i] for i in (4, 0, 6, 2, 7, 3, 5, 1)]
    visits = [Visit(0, 450, (_box(f"t{i}", *c),)) for i, c in enumerate(shuffled)]
    far, near = _box("u", 11.5, 11.5), _box("u", ring[1][0] + 0.8, ring[1][1] + 0.8)
    union = plan_region("u", far.exact.union(near.exact), 0.0)
    visits.append(Visit(0, 450, union.pieces()))
    order = tour(space, np.array([10.5, 6.0]), 0, visits)
    labels = [visits[i].pieces[0].label for i, _ in order]
    assert sorted(labels) == sorted({v.pieces[0].label for v in visits})
    pts = [shuffled[i] if i < 8 else None for i, _ in order]
    ring_order = [ring.index(p) for p in pts if p is not None]
    steps = {(b - a) % 8 for a, b in itertools.pairwise(ring_order)}
    assert steps in ({1}, {7})  # around the ring, one way
    piece = next(p for i, p in order if i == 8)
    assert piece.shrunk.distance(near.shrunk) < 1e-9


def test_many_targets_solves():
    m = load_mission_file(ROOT / "missions" / "many-targets.yaml")
    assert len(subtasks(m.formula, m.tau)) >= 9
    assert solve(m, seed=0).solved


def test_tour_puts_a_stay_before_a_held_g_when_the_nearer_g_first_would_be_late():
    """A ``G`` visit holds the robot to its end: the near G first (shortest, earliest deadline
    and least laxity alike) leaves the stay's deadline behind; the tour sees the lateness."""
    m = load_mission_file(ROOT / "missions" / "tight-window.yaml")  # v_cap 0.6 m/s, tau 0.1
    space = planning_space(m)
    p = np.array([6.0, 1.5])
    g = Visit(0, 300, (_box("pad", 7.0, 1.5),), until=500)  # a G[30,50] pad
    stay = Visit(0, 400, (_box("hall", 3.0, 1.5),), stay=40)  # F[0,40] G[0,4] hall
    order = tour(space, p, 0, [g, stay])
    assert [i for i, _ in order] == [1, 0]


REGRESSIONS = sorted((ROOT / "tests" / "data" / "regressions").glob("giveup-seed-*.yaml"))


@pytest.mark.parametrize("path", REGRESSIONS, ids=lambda p: p.stem)
def test_former_random_give_ups_solve(path):
    """Random missions the planner once gave up on (each has a witness): a split F whose last
    piece is short is met in an earlier piece, a standing G is waited out before a tree leaves
    it.  No wall limit (``time_limit=0``): the iteration budgets decide, not the machine's
    load (seed w48 takes ~18 s CPU)."""
    res = solve(load_mission_file(path), seed=0, time_limit=0)
    assert res.solved, res.message


def test_turn_steps_count_the_corner_at_omega_max() -> None:
    m = load_mission_file(ROOT / "missions" / "tight-window.yaml")
    space = planning_space(m)
    a, b = np.array([0.0, 0.0]), np.array([1.0, 0.0])
    assert space.turn_steps(a, b, np.array([2.0, 1.0])) == 0  # turn_time is off by default
    turn = space.with_cap(space.v_cap, turn_time=True)
    assert turn.turn_steps(a, b, np.array([2.0, 0.0])) == 0  # straight on
    assert turn.turn_steps(None, b, np.array([2.0, 1.0])) == 0  # no heading known
    quarter = math.ceil(math.pi / 2 / (space.omega_max * space.tau) - 1e-9)
    assert turn.turn_steps(a, b, np.array([1.0, 1.0])) == quarter
    assert turn.turn_steps(a, b, np.array([1.0, -3.0])) == quarter  # either side
    # a U-turn: the robot backs up at the cap (v_reverse 1 >= 0.6), no turn; one that reverses
    # slower than the cap turns round (issue 22, Sun et al.'s door puzzle 1)
    assert turn.v_reverse >= turn.v_cap and turn.turn_steps(a, b, np.array([0.0, 0.0])) == 0
    slow_back = dataclasses.replace(turn, v_reverse=0.5 * turn.v_cap)
    assert slow_back.turn_steps(a, b, np.array([0.0, 0.0])) > quarter


def test_retime_with_turn_time_holds_at_the_corner_then_drives_at_the_cap() -> None:
    from stlctl.planner.rrt import retime

    m = load_mission_file(ROOT / "missions" / "tight-window.yaml")
    space = planning_space(m).with_cap(0.5, turn_time=True)  # tau 0.1: 0.05 m a step
    root = (np.array([2.0, 1.5]), 0)
    path = [(np.array([2.0, 2.5]), 200)]  # 1 m north, slowly; the robot came heading east
    came = np.array([1.0, 1.5])
    out = retime(space, root, path, [], came_from=came)
    turn = space.turn_steps(came, root[0], path[0][0])
    assert turn > 0
    assert len(out) == 2 and np.array_equal(out[0][0], root[0]) and out[0][1] == turn
    assert np.array_equal(out[1][0], path[0][0]) and out[1][1] == turn + 20  # 1 m at 0.05 m/step
    plain = retime(space.with_cap(0.5, turn_time=False), root, path, [], came_from=came)
    assert [k for _, k in plain] == [20]  # without turn time: straight away at the cap
    tight = [(np.array([2.0, 2.5]), 25)]  # only 5 steps to spare: the hold is what is left
    assert [k for _, k in retime(space, root, tight, [], came_from=came)] == [5, 25]


def test_tour_counts_a_stay_from_its_earliest_start() -> None:
    """``F[10,20] G[0,4] hall`` cannot stay before step 100: going there first makes the other
    target late, though the stay's window opens at once."""
    m = load_mission_file(ROOT / "missions" / "tight-window.yaml")  # v_cap 0.6 m/s, tau 0.1
    space = planning_space(m)
    p = np.array([6.0, 1.5])
    stay = Visit(0, 200, (_box("hall", 6.5, 1.5),), stay=40, stay_from=100)
    other = Visit(0, 120, (_box("pad", 9.0, 1.5),))
    assert [i for i, _ in tour(space, p, 0, [stay, other])] == [1, 0]
    early = Visit(0, 200, (_box("hall", 6.5, 1.5),), stay=40)  # the stay may start at once
    assert [i for i, _ in tour(space, p, 0, [early, other])] == [0, 1]
