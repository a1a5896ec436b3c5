"""Give-ups of the widened random generator (issue 22, ``bench_random.py --wide``) and the
planner fixes they led to; the missions themselves are kept under tests/data/regressions
(``giveup-seed-w*.yaml`` with their witnesses, solved by test_planner_missions.py)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import shapely
import yaml

from stlctl.mission import load_mission
from stlctl.pipeline import solve
from stlctl.planner import planning_space
from stlctl.planner.tour import Visit, tour
from stlctl.regions import plan_region

from .conftest import ROOT

REGRESSIONS = ROOT / "tests" / "data" / "regressions"


def _box(label: str, x: float, y: float) -> Any:
    return plan_region(label, shapely.box(x - 0.3, y - 0.3, x + 0.3, y + 0.3), 0.0)


def _tight_window(**robot: Any) -> Any:
    m = yaml.safe_load((ROOT / "missions" / "tight-window.yaml").read_text())
    m["robot"].update(robot)
    return load_mission(m)


def test_tour_leaves_a_patrol_for_a_later_window_and_comes_back() -> None:
    """A patrol ``G F[0,e]`` may be left before its last window: the robot at cove, whose
    next window opens at step 700, visits the patrol's mill (due by step 300) first.  Held
    to the patrol's last window (step 2000), the tour went the other way: it waited at cove
    for step 700 and missed the patrol (wide seed 48)."""
    space = planning_space(_tight_window())  # v_cap 0.6 m/s, tau 0.1
    patrol = Visit(0, 300, (_box("mill", 3.0, 1.5),), until=2000, period=600)
    later = Visit(700, 900, (_box("cove", 6.0, 1.5),))
    order = tour(space, np.array([6.0, 1.5]), 0, [later, patrol])
    assert [i for i, _ in order] == [1, 0]


def test_tour_counts_a_patrol_left_too_long() -> None:
    """Leaving a patrol for a visit whose round trip exceeds its period is late: with a
    period of 50 steps (3 m each way take ~70) the patrol goes after the visit."""
    space = planning_space(_tight_window())
    patrol = Visit(0, 300, (_box("mill", 3.0, 1.5),), until=2000, period=50)
    later = Visit(0, 900, (_box("cove", 6.0, 1.5),))
    order = tour(space, np.array([4.5, 1.5]), 0, [patrol, later])
    assert [i for i, _ in order] == [1, 0]


def test_wide_seed_48_solves_and_its_witness_proves_it_feasible() -> None:
    """Forward-only at 0.52 rad/s, a patrol of mill and three windows at cove (K = 4277)."""
    from stlctl.check import check_trajectory

    from .independent_eval import evaluate

    body = yaml.safe_load((REGRESSIONS / "giveup-seed-w48.yaml").read_text())
    mission = load_mission(body)
    res = solve(mission, seed=0)
    assert res.solved, res.message
    assert evaluate(body, res.t, res.states, res.controls).ok
    import json

    w = json.loads((REGRESSIONS / "giveup-seed-w48.witness.json").read_text())
    assert check_trajectory(mission, w["t"], w["states"], w["controls"]).satisfied


def test_a_start_closer_than_the_planners_clearance_gets_a_way_out() -> None:
    """Wide seeds 100 and 191 start 2 mm and 1 cm closer to an obstacle than the planner's
    free space (radius + margin + 2 cm) allows, where ``check`` accepts them: no RRT edge left
    the start and the planner gave up after 30 attempts.  The start's way out joins it to the
    free space, within the space ``check`` allows, and both plan; a start already free gets
    none."""
    import time

    from stlctl.decompose import decompose
    from stlctl.planner import sample
    from stlctl.planner.space import START_EXIT, start_exit
    from stlctl.stl.fragment import subtasks

    for name in ("giveup-seed-w100", "hard-seed-w191"):
        mission = load_mission(yaml.safe_load((REGRESSIONS / f"{name}.yaml").read_text()))
        space = planning_space(mission)
        x, y = space.start[:2]
        assert shapely.intersects_xy(space.free, x, y), name
        legal = shapely.buffer(shapely.Point(x, y), START_EXIT + 0.05)
        way = space.free.intersection(legal)
        # the way out keeps the robot's radius from every obstacle
        assert all(
            o.outer(0.0).distance(way) >= mission.robot.radius - 1e-6 for o in mission.obstacles
        )
        d = decompose(subtasks(mission.formula, mission.tau))
        res = sample(space, d, np.random.default_rng(0), deadline=time.monotonic() + 60)
        assert res.ok, (name, res.message)
    free = planning_space(_tight_window()).free
    ws = _tight_window().workspace.geom
    assert shapely.intersects_xy(free, 6.0, 1.5)
    assert start_exit(free, ws, (), (6.0, 1.5), 0.2) is None  # free already


def test_an_edge_from_the_start_holds_to_turn_from_the_start_heading() -> None:
    """With turn time, the first edge of a plan holds at the start while the robot turns from
    its start heading, as every later corner does: before, only ``came_from`` gave a turn, so
    a forward-only robot at 1.26 rad/s facing north had to leave south-east at once and IPOPT
    found all 4 plans infeasible at step 14 (wide seed 131)."""
    from stlctl.planner.rrt import retime

    space = planning_space(_tight_window(v=[0.0, 1.0])).with_cap(0.5, turn_time=True)
    start = np.array(space.start[:2])  # (1, 1.5), heading east (0 rad)
    north = [(start + np.array([0.0, 1.0]), 200)]  # 1 m north, slowly
    quarter = space.turn_steps(None, start, north[0][0])
    assert quarter == math.ceil(math.pi / 2 / (space.omega_max * space.tau) - 1e-9)
    out = retime(space, (start, 0), north, [])
    assert [k for _, k in out] == [quarter, quarter + 20]  # 1 m at 0.05 m a step
    assert np.array_equal(out[0][0], start)
    assert space.turn_steps(None, start + 0.5, north[0][0]) == 0  # not the start: unknown
    east = [(start + np.array([1.0, 0.0]), 200)]
    assert [k for _, k in retime(space, (start, 0), east, [])] == [20]  # straight on


def test_wide_seed_131_plans_a_turn_at_the_start() -> None:
    """Forward-only at 1.26 rad/s, facing north, its first target south-east: the plan holds
    at the start for the turn (about 1.8 s) before it drives."""
    import time

    from stlctl.decompose import decompose
    from stlctl.planner import sample
    from stlctl.stitch import stitch
    from stlctl.stl.fragment import subtasks

    mission = load_mission(yaml.safe_load((REGRESSIONS / "giveup-seed-w131.yaml").read_text()))
    space = planning_space(mission).with_cap(planning_space(mission).v_cap, turn_time=True)
    d = decompose(subtasks(mission.formula, mission.tau))
    res = sample(space, d, np.random.default_rng(0), deadline=time.monotonic() + 60)
    assert res.ok, res.message
    start = np.asarray(mission.robot.start[:2])
    plan = stitch(start, mission.tau, [(lr.points, lr.pairs) for lr in res.local])
    moved = np.flatnonzero(np.linalg.norm(plan.positions - start, axis=1) > 1e-9)
    first = plan.positions[moved[0]] - start
    turn = space.corner_steps(float(mission.robot.start[2]), first)
    assert turn > 10 and moved[0] > turn  # it holds for the turn, then moves


def test_a_best_effort_path_that_turns_too_late_is_cut_not_left_unturned() -> None:
    """A forward-only robot slow to turn (edges steer turns): a best-effort path whose turns
    do not fit before ``k_late`` is cut after the last vertex reached in time and held there;
    without ``best_effort`` it is None, as before (wide seed 179 kept unturned lookaheads)."""
    from stlctl.planner.rrt import turned

    space = planning_space(_tight_window(v=[0.0, 1.0], omega=[-0.5, 0.5]))
    space = space.with_cap(0.5, turn_time=True)  # tau 0.1: 0.05 m a step, 0.05 rad a step
    assert space.steer_turns
    root = (np.array([1.0, 1.5]), 0)  # heading east
    a, b = np.array([2.0, 1.5]), np.array([2.0, 2.5])  # 1 m east, then 1 m north
    path = [(a, 20), (b, 40)]
    quarter = space.corner_steps(0.0, b - a)
    assert quarter == math.ceil(math.pi / 2 / 0.05 - 1e-9)  # 32 steps
    full = turned(space, root, path, [], 0.0, 0, 200)
    assert full is not None and [k for _, k in full] == [20, 20 + quarter, 40 + quarter]
    late = 50  # the corner's turn leaves b out of reach by step 50
    assert turned(space, root, path, [], 0.0, 0, late) is None
    cut = turned(space, root, path, [], 0.0, 0, late, best_effort=True)
    assert cut is not None and [k for _, k in cut] == [20, late]
    assert all(np.array_equal(p, a) for p, _ in cut)
    assert turned(space, root, [(b, 5)], [], 0.0, 0, 10, best_effort=True) is None  # no vertex


def test_wide_seed_179_plans_no_corner_faster_than_the_robot_turns() -> None:
    """Forward-only at 0.58 rad/s over four local tasks: every corner of the stitched plan
    holds long enough to turn in place (the lookaheads' paths are cut, not left unturned)."""
    mission = load_mission(yaml.safe_load((REGRESSIONS / "giveup-seed-w179.yaml").read_text()))
    res = solve(mission, seed=0, stop_after="stitch")
    assert res.plan is not None, res.message
    pos, tau, om = res.plan.positions, mission.tau, mission.robot.omega[1]
    heading, held, corners = float(mission.robot.start[2]), 0, 0
    for d in np.diff(pos, axis=0):
        if not d.any():
            held += 1
            continue
        h = math.atan2(d[1], d[0])
        turn = abs(math.remainder(h - heading, 2 * math.pi))
        corners += turn > om * tau
        assert turn <= om * tau * (held + 1) + 1e-6  # the turn fits the hold and one step
        heading, held = h, 0
    assert corners > 0


def test_a_patrol_hit_now_is_not_the_next_target_again() -> None:
    """Wide seed 175: inside its patrol's region with another target's deadline (by the
    estimate) passed, the patrol stays no longer and the tour, as late either way, chose it
    again one step later, 670 times.  Now the visit after it goes next: local task 2 plans
    with a few dozen selections."""
    from stlctl.planner import local

    mission = load_mission(yaml.safe_load((REGRESSIONS / "giveup-seed-w175.yaml").read_text()))
    calls = 0
    select = local.Attempt.select

    def counted(self: Any, pending: Any) -> Any:
        nonlocal calls
        calls += 1
        return select(self, pending)

    local.Attempt.select = counted  # type: ignore[method-assign]
    try:
        res = solve(mission, seed=0, stop_after="sample")
    finally:
        local.Attempt.select = select  # type: ignore[method-assign]
    assert res.plan is not None, res.message
    assert calls < 60, calls


def test_a_slow_turner_turns_at_every_corner_even_where_it_reverses_at_the_cap() -> None:
    """Below ``SLOW_TURN_REVERSING`` (0.7 rad/s) a robot turns in place before every edge
    even when it backs up at the cap: reversing halves a corner at most, and at 0.53 rad/s the
    trees' edges at the cap left no time to turn (wide seed 223).  A faster turner that
    reverses at the cap keeps plain corners; a slow one that reverses slowly turned already."""
    from stlctl.planner.space import SLOW_TURN_RATE, SLOW_TURN_REVERSING

    assert SLOW_TURN_REVERSING < SLOW_TURN_RATE
    slow = planning_space(_tight_window(v=[-0.6, 0.6], omega=[-0.5, 0.5]))
    assert slow.v_reverse >= slow.v_cap
    assert not slow.steer_turns  # only with turn time (every plan has it)
    assert slow.with_cap(slow.v_cap, turn_time=True).steer_turns
    fast = planning_space(_tight_window(v=[-0.6, 0.6], omega=[-0.8, 0.8]))
    assert not fast.with_cap(fast.v_cap, turn_time=True).steer_turns
    back_slowly = planning_space(_tight_window(v=[-0.1, 0.6], omega=[-0.8, 0.8]))
    assert back_slowly.with_cap(back_slowly.v_cap, turn_time=True).steer_turns


def test_wide_seed_223_solves_on_its_first_plan() -> None:
    """0.53 rad/s, reversing at 1.74 m/s, a 1.5 rad corner right after the start inside an
    until's φ1: with a turn before every edge the first plan is one IPOPT follows (before:
    4 plans, each infeasible in the first steps, and a give-up)."""
    mission = load_mission(yaml.safe_load((REGRESSIONS / "giveup-seed-w223.yaml").read_text()))
    res = solve(mission, seed=0, time_limit=0)
    assert res.solved, res.message
    assert res.attempts["plans"] == 1


def test_a_forward_only_fast_turner_holds_before_sharp_corners_only() -> None:
    """A robot that cannot reverse (v >= 0) but turns at 1 rad/s or faster rounds plain
    corners while driving; before a corner sharper than ``SHARP_CORNER`` (a U-turn) its tree
    paths hold as long as turning there takes, and from the start it turns as before (wide
    seeds 216 and 280: U-turns driven at the cap, first plans IPOPT called infeasible)."""
    from stlctl.planner.rrt import turned
    from stlctl.planner.space import SHARP_CORNER

    plain = planning_space(_tight_window(v=[0.0, 1.0], omega=[-1.5, 1.5]))
    space = plain.with_cap(0.5, turn_time=True)
    assert space.sharp_turns and not space.steer_turns and space.turned_paths
    assert not plain.sharp_turns  # only with turn time
    assert (
        not planning_space(_tight_window(v=[-1.0, 1.0], omega=[-1.5, 1.5]))
        .with_cap(0.5, turn_time=True)
        .turned_paths
    )  # reverses at the cap: a U-turn is backing up
    east = 0.0
    a = np.array([4.0, 1.5])
    u_turn = space.path_corner_steps(east, np.array([-1.0, 0.1]), at_start=False)
    assert u_turn == space.corner_steps(east, np.array([-1.0, 0.1])) > 0
    assert space.path_corner_steps(east, np.array([0.0, 1.0]), at_start=False) == 0  # 90 deg
    assert space.path_corner_steps(east, np.array([0.0, 1.0]), at_start=True) > 0
    assert math.pi / 2 < SHARP_CORNER < math.pi
    # a path east then back west holds at the corner; east then north does not
    back = [(a + np.array([1.0, 0.0]), 400), (a + np.array([0.0, 0.05]), 400)]
    out = turned(space, (a, 0), back, [], east, 0, 400)
    assert out is not None
    ks = [k for _, k in out]
    assert np.array_equal(out[1][0], out[0][0]) and ks[1] - ks[0] == u_turn
    north = [(a + np.array([1.0, 0.0]), 400), (a + np.array([1.0, 1.0]), 400)]
    out = turned(space, (a, 0), north, [], east, 0, 400)
    assert out is not None and not np.array_equal(out[1][0], out[0][0])


def test_wide_seed_280_solves_on_its_first_plan() -> None:
    """Forward-only at 1.44 rad/s facing east, its first way west inside an until's !hall
    (K = 3239): with a hold before the U-turn the first plan is one IPOPT follows (before:
    infeasible, 5.6 s CPU, then a slower plan; a give-up at the 60 s wall limit under load)."""
    mission = load_mission(yaml.safe_load((REGRESSIONS / "giveup-seed-w280.yaml").read_text()))
    res = solve(mission, seed=0, time_limit=0)
    assert res.solved, res.message
    assert res.attempts["plans"] == 1


def test_the_last_union_of_a_task_is_entered_at_the_piece_towards_what_follows() -> None:
    """A union visited last in a local task is entered at the piece that also heads for the
    targets after the task (``tour(..., then=...)``), not the one nearer as the crow flies:
    wide seed 340 stayed in a pocket 1.4 m away instead of the piece next to its next
    target, and the next local task ran out of time."""
    space = planning_space(_tight_window())
    near, on_the_way = _box("cliff", 6.0, 1.5), _box("well", 3.5, 1.5)
    union = Visit(0, 400, (near, on_the_way), stay=20)
    p = np.array([5.0, 1.5])
    assert tour(space, p, 0, [union])[0][1] is near
    after = (_box("bay", 2.5, 1.5),)
    assert tour(space, p, 0, [union], then=[after])[0][1] is on_the_way
    far_side = (_box("dock", 7.5, 1.5),)  # what follows lies beyond the near piece: it stays
    assert tour(space, p, 0, [union], then=[far_side])[0][1] is near


def test_a_best_effort_path_is_cut_on_the_edge_it_drives_when_time_runs_out() -> None:
    """A slow turner's best-effort path of one long edge that its turn leaves no time to
    finish drives the part of the edge that ``k_late`` leaves time for (after the turn, at
    the cap) and holds there, instead of standing still (wide seed 562: 2.3 m in 10.5 s at
    0.25 m/s after a 3.7-s turn, the lookahead never left the robot's spot)."""
    from stlctl.planner.rrt import Constraint, turned

    space = planning_space(_tight_window(v=[0.0, 1.0], omega=[-0.5, 0.5]))
    space = space.with_cap(0.5, turn_time=True)  # tau 0.1: 0.05 m a step, 0.05 rad a step
    root = (np.array([1.0, 1.5]), 0)  # heading east
    east = [(np.array([3.0, 1.5]), 40)]  # 2 m: 40 steps at the cap, no turn
    part = turned(space, root, east, [], 0.0, 0, 20, best_effort=True)
    assert part is not None and [k for _, k in part] == [20]
    assert np.allclose(part[0][0], [2.0, 1.5])
    assert turned(space, root, east, [], 0.0, 0, 20) is None  # a whole path or none
    north = [(np.array([1.0, 2.5]), 60)]  # a quarter turn (32 steps), then 20 steps
    quarter = space.corner_steps(0.0, north[0][0] - root[0])
    part = turned(space, root, north, [], 0.0, 0, quarter + 10, best_effort=True)
    assert part is not None and [k for _, k in part] == [quarter, quarter + 10]
    assert np.array_equal(part[0][0], root[0]) and np.allclose(part[1][0], [1.0, 2.0])
    assert turned(space, root, north, [], 0.0, 0, quarter, best_effort=True) is None  # all turn
    # a part that breaks a constraint is not driven: the cut falls back to the vertices
    low = plan_region("low", shapely.box(0.0, 0.0, 12.0, 1.9), 0.0)
    cons = [Constraint(0, 100, low)]
    assert turned(space, root, north, cons, 0.0, 0, quarter + 10, best_effort=True) is None


def test_a_split_until_is_met_earlier_before_the_cap_is_raised() -> None:
    """Wide seed 687: an until's last piece shares local task 3 with a patrol whose window
    leaves no time for both.  Meeting the until's φ2 in an earlier piece (Alg. 2's rule for
    a split F / until) is tried before the speed cap is raised, whichever of the task's
    targets failed: the plan keeps the nominal cap (before: raised to v_max, then failing
    on the patrol, which pulled nothing, and a give-up)."""
    import time

    from stlctl.decompose import decompose
    from stlctl.planner import sample
    from stlctl.stl.fragment import subtasks

    mission = load_mission(yaml.safe_load((REGRESSIONS / "giveup-seed-w687.yaml").read_text()))
    space = planning_space(mission)
    space = space.with_cap(space.v_cap, turn_time=True)
    d = decompose(subtasks(mission.formula, mission.tau))
    assert any(s.kind.value == "U" for s in d.local_tasks[2].subtasks)  # the until's last piece
    res = sample(space, d, np.random.default_rng(0), deadline=time.monotonic() + 60)
    assert res.ok, res.message
    assert res.v_cap == space.v_cap  # not raised


def test_a_patrol_stays_only_as_long_as_the_way_round_a_wall_to_the_next_target_allows() -> None:
    """A patrol's stay ends when the way to another pending target still fits its window:
    that way measured through the free space (the distance fields), not as the crow flies.
    Here b is 1.75 m from the patrol's a straight, 10 m round a wall; by the straight line
    the robot stayed until step 255 of b's deadline 300 (wide seed 474: 12 m straight, 17 m
    round a U-shaped room, every attempt late for the next window)."""
    import time

    from stlctl.deadline import Deadline
    from stlctl.decompose import decompose
    from stlctl.planner.geodesic import Fields
    from stlctl.planner.local import Attempt
    from stlctl.planner.space import region_table
    from stlctl.planner.tour import travel_steps
    from stlctl.stl.fragment import subtasks

    mission = load_mission(
        {
            "name": "wall",
            "workspace": {"box": [0, 0, 10, 6]},
            "tau": 0.1,
            "robot": {
                "model": "unicycle",
                "start": [4.0, 0.5, 0.0],
                "v": [-1, 1],
                "omega": [-2, 2],
                "radius": 0.1,
            },
            "obstacles": [{"box": [4.9, 0.0, 5.1, 5.0]}],
            "regions": {"a": {"box": [3.5, 0.2, 4.3, 0.8]}, "b": {"box": [5.7, 0.2, 6.5, 0.8]}},
            "spec": "G[0,60] F[0,30] a & F[20,30] b",
        }
    )
    space = planning_space(mission)
    d = decompose(subtasks(mission.formula, mission.tau))
    (task,) = d.local_tasks
    table = region_table(space, d.subtasks)

    def stay(fields: Fields | None) -> tuple[int, float]:
        att = Attempt(space, table, task, task.subtasks, np.array([4.0, 0.5]),
                      np.random.default_rng(0), Deadline.after(None, time.monotonic),
                      fields=fields)  # fmt: skip
        patrol, visit = att.reqs
        assert patrol.period() > 0 and visit.window()[1] == 300
        att.patrol(patrol, att.reqs)
        return att.now, att.way_to(visit.region)

    straight_until, straight = stay(None)
    round_until, way = stay(Fields(space.free))
    assert straight < 2.0 < 9.0 < way
    assert straight_until == 300 - travel_steps(space, straight)
    assert round_until == 300 - travel_steps(space, way) < straight_until


def test_a_slow_turner_leaves_a_patrol_in_time_for_the_chain_of_targets_after_it() -> None:
    """A robot that turns in place before its edges leaves a patrol when the tour of the other
    targets, each way after its turn, is still on time: here b (2 m north, by 25 s) and then
    c (2 m south of the patrol, by 32 s), a U-turn at b.  By each target's own deadline the
    stay lasted until b still fitted (step 203), and c's window then left no time for the
    U-turn (wide seed 511: a forward-only robot at 0.55 rad/s, a 175-degree turn at the pier,
    four plans IPOPT could not follow).  A robot that backs up at the cap needs no U-turn and
    may stay longer than a forward-only one."""
    import time

    from stlctl.deadline import Deadline
    from stlctl.decompose import decompose
    from stlctl.planner.local import Attempt
    from stlctl.planner.space import region_table
    from stlctl.planner.tour import travel_steps
    from stlctl.stl.fragment import subtasks

    def stay(v_min: float) -> tuple[int, int]:
        mission = load_mission(
            {
                "name": "chain",
                "workspace": {"box": [0, 0, 10, 8]},
                "tau": 0.1,
                "robot": {
                    "model": "unicycle",
                    "start": [5.0, 3.0, math.pi / 2],
                    "v": [v_min, 1],
                    "omega": [-0.55, 0.55],
                    "radius": 0.1,
                },
                "regions": {
                    "a": {"box": [4.6, 2.6, 5.4, 3.4]},
                    "b": {"box": [4.6, 5.2, 5.4, 6.0]},
                    "c": {"box": [4.6, 0.0, 5.4, 0.8]},
                },
                "spec": "G[0,60] F[0,30] a & F[0,25] b & F[20,32] c",
            }
        )
        space = planning_space(mission)
        space = space.with_cap(space.v_cap, turn_time=True)
        assert space.turned_paths
        d = decompose(subtasks(mission.formula, mission.tau))
        (task,) = d.local_tasks
        att = Attempt(space, region_table(space, d.subtasks), task, task.subtasks,
                      np.array([5.0, 3.0]), np.random.default_rng(0),
                      Deadline.after(None, time.monotonic))  # fmt: skip
        patrol, b, c = att.reqs
        assert patrol.period() > 0 and b.window()[1] == 250 and c.window()[1] == 320
        own = min(r.window()[1] - travel_steps(space, att.way_to(r.region)) for r in (b, c))
        att.patrol(patrol, att.reqs)
        return att.now, own

    forward, own = stay(0.0)
    backing, own_too = stay(-1.0)
    assert own == own_too  # step 194
    assert 0 < forward < backing < own
