"""The direct way that waits for other robots (stlctl/planner/waiting.py, issue 23): it holds
where another robot's plan crosses it, keeps clear of every disc at and between steps, keeps
the constraints and the cap, and gives up (None) rather than return a way that does not."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np

from stlctl.geometry import segment_approach
from stlctl.mission import load_mission_file
from stlctl.planner import planning_space
from stlctl.planner.direct import direct_path
from stlctl.planner.rrt import Constraint, points_ok
from stlctl.planner.space import MovingDisc
from stlctl.planner.waiting import waiting_spot, waiting_way, way_points
from stlctl.regions import plan_region
from stlctl.stl.parser import parse

from .conftest import ROOT

FIELD = ROOT / "benchmarks" / "field"


def _space():
    m = load_mission_file(FIELD / "stlpy-reach-avoid.yaml")
    return planning_space(m).with_cap(1.0)


def _steps(sp, path, p0, k0) -> np.ndarray:
    """The path's position at every step from ``k0`` (linear over each edge)."""
    pts = [np.asarray(p0, dtype=float)]
    pa, ka = pts[0], k0
    for pb, kb in path:
        for k in range(ka + 1, kb + 1):
            pts.append(pa + (k - ka) / (kb - ka) * (pb - pa))
        pa, ka = pb, kb
    return np.array(pts)


def _crossing(sp, path, k_at: int, radius: float) -> MovingDisc:
    """A disc that sweeps across the direct way's position at step ``k_at``, at right angles
    to the way there, passing it at ``k_at`` and gone a few steps later."""
    pos = _steps(sp, path, sp.start_xy, 0)
    here = pos[k_at]
    d = pos[k_at + 1] - pos[k_at - 1]
    n = np.array([-d[1], d[0]]) / np.linalg.norm(d)
    ks = np.arange(0, 200)
    track = here + ((ks - k_at) * 0.15)[:, None] * n  # 0.15 m per step across the way
    return MovingDisc(track, radius)


def test_the_way_waits_for_a_robot_crossing_it_and_keeps_clear() -> None:
    sp = _space()
    goal = sp.plan_region(parse("goal"))
    direct = direct_path(sp, sp.start_xy, 0, goal, 0, 200, [])
    assert direct is not None
    disc = _crossing(sp, direct, 12, 0.45)
    blocked = replace(sp, others=(disc,))
    assert direct_path(blocked, sp.start_xy, 0, goal, 0, 200, []) is None  # it runs it down
    free = waiting_way(sp, sp.start_xy, 0, goal, 0, 200, [])  # nothing in the way
    assert free is not None
    path = waiting_way(blocked, sp.start_xy, 0, goal, 0, 200, [])
    assert path is not None
    assert goal.contains(path[-1][0])[0]
    assert path[-1][1] > free[-1][1]  # it waited
    pts = [sp.start_xy, *(p for p, _ in path)]
    ks = [0, *(k for _, k in path)]
    for (a, ka), (b, kb) in itertools.pairwise(zip(pts, ks, strict=True)):
        assert kb > ka
        assert sp.edge_free(a, b)
        assert math.dist(a, b) <= sp.v_cap * sp.tau * (kb - ka) + 1e-9
    mine = _steps(sp, path, sp.start_xy, 0)
    theirs = disc.positions[np.minimum(np.arange(len(mine)), len(disc.positions) - 1)]
    dist, _ = segment_approach(mine, theirs)
    assert dist.min() >= disc.radius - 1e-9  # at and between steps


def test_no_way_when_the_robot_cannot_wait_or_arrive_in_time() -> None:
    sp = _space()
    goal = sp.plan_region(parse("goal"))
    direct = direct_path(sp, sp.start_xy, 0, goal, 0, 200, [])
    assert direct is not None
    disc = _crossing(sp, direct, 12, 0.45)
    blocked = replace(sp, others=(disc,))
    free = waiting_way(sp, sp.start_xy, 0, goal, 0, 200, [])  # nothing in the way
    assert free is not None
    k_free = free[-1][1]  # the earliest arrival: waiting leaves no time by then
    assert waiting_way(blocked, sp.start_xy, 0, goal, 0, k_free, []) is None  # no time
    sitting = MovingDisc(np.repeat(sp.start_xy[None], 5, axis=0), 0.3)  # on its start
    assert waiting_way(replace(sp, others=(sitting,)), sp.start_xy, 0, goal, 0, 200, []) is None
    stay = sp.plan_region(parse("!goal"))  # the goal walled off for the window: None
    assert waiting_way(blocked, sp.start_xy, 0, goal, 0, 200, [Constraint(0, 200, stay)]) is None


def test_the_way_keeps_a_constraint_it_could_break_while_waiting() -> None:
    sp = _space()
    goal = sp.plan_region(parse("goal"))
    direct = direct_path(sp, sp.start_xy, 0, goal, 0, 200, [])
    assert direct is not None
    disc = _crossing(sp, direct, 12, 0.45)
    blocked = replace(sp, others=(disc,))
    cons = [Constraint(0, 20, sp.plan_region(parse("!goal")))]
    path = waiting_way(blocked, sp.start_xy, 0, goal, 0, 200, cons)
    assert path is not None
    pts = [sp.start_xy, *(p for p, _ in path)]
    ks = [0, *(k for _, k in path)]
    assert all(
        points_ok(cons, a, ka, b, kb)
        for (a, ka), (b, kb) in itertools.pairwise(zip(pts, ks, strict=True))
    )


def test_way_points_take_the_cap_and_the_turns() -> None:
    sp = replace(_space(), turn_time=True)
    way = [np.array([1.0, 1.0]), np.array([2.0, 1.0]), np.array([2.0, 2.0])]
    P = way_points(sp, way, 10, np.array([0.0, 1.0]))
    vk = sp.v_cap * sp.tau
    steps = np.hypot(*np.diff(P, axis=0).T)
    assert (steps <= vk + 1e-9).all()
    assert np.allclose(P[-1], way[-1]) and np.allclose(P[0], way[0])
    turn = sp.turn_steps(way[0], way[1], way[2])
    assert turn > 0 and int((steps == 0.0).sum()) == turn  # the corner's turn as holds


def test_a_waiting_spot_is_free_of_the_others_for_the_whole_wait() -> None:
    sp = _space()
    goal = sp.plan_region(parse("goal"))
    band = goal.exact.buffer(0.6).difference(goal.exact.buffer(0.2)).intersection(sp.free)
    spot = plan_region("waiting", band, sp.margin, sp.free)
    rng = np.random.default_rng(0)
    path = waiting_spot(sp, sp.start_xy, 0, spot, 150, [], rng)
    assert path is not None and path[-1][1] == 150
    q = path[-1][0]
    assert spot.contains(q)[0]
    # a robot parked on that spot for the whole wait: the spot found is another one, clear of it
    parked = MovingDisc(np.repeat(q[None], 200, axis=0), 0.45)
    other = waiting_spot(replace(sp, others=(parked,)), sp.start_xy, 0, spot, 150, [], rng)
    if other is not None:
        mine = _steps(sp, other, sp.start_xy, 0)
        assert np.hypot(*(mine - q).T).min() >= 0.45 - 1e-9
        assert spot.contains(other[-1][0])[0]


def test_lanes_step_aside_for_a_robot_coming_along_the_way() -> None:
    """A robot driving the way head-on: on the way alone the robot is run down (no way),
    with lanes either side it steps aside and lets it pass, clear at and between steps."""
    from stlctl.planner.waiting import search_lanes

    sp = _space()
    goal = sp.plan_region(parse("goal"))
    direct = direct_path(sp, sp.start_xy, 0, goal, 0, 200, [])
    assert direct is not None
    mine = _steps(sp, direct, sp.start_xy, 0)
    oncoming = MovingDisc(mine[::-1][: len(mine) - 3].copy(), 0.25)  # from the goal to here
    blocked = replace(sp, others=(oncoming,))
    way = [sp.start_xy, *(p for p, _ in direct)]
    P = way_points(blocked, way, 0, None)
    assert search_lanes(blocked, P, 0, 0, 200, [], 0, goal) is None
    path = search_lanes(blocked, P, 0, 0, 200, [], 8, goal)
    assert path is not None
    assert goal.contains(path[-1][0])[0]
    steps = _steps(blocked, path, sp.start_xy, 0)
    theirs = oncoming.positions[np.minimum(np.arange(len(steps)), len(oncoming.positions) - 1)]
    dist, _ = segment_approach(steps, theirs)
    assert dist.min() >= oncoming.radius - 1e-9


def test_timed_with_waits_steps_aside_only_with_side_lanes() -> None:
    """The way ``waiting_way`` tries twice: with :data:`LANES` (holds alone) the robot coming
    head-on along it runs it down (None); with :data:`SIDE_LANES` it steps aside, into the
    goal, clear at and between steps."""
    from stlctl.planner.waiting import LANES, SIDE_LANES, timed_with_waits

    sp = _space()
    goal = sp.plan_region(parse("goal"))
    direct = direct_path(sp, sp.start_xy, 0, goal, 0, 200, [])
    assert direct is not None
    mine = _steps(sp, direct, sp.start_xy, 0)
    oncoming = MovingDisc(mine[::-1][: len(mine) - 3].copy(), 0.25)
    blocked = replace(sp, others=(oncoming,))
    way = [sp.start_xy, *(p for p, _ in direct)]
    assert timed_with_waits(blocked, way, 0, 0, 200, [], None, goal, LANES) is None
    path = timed_with_waits(blocked, way, 0, 0, 200, [], None, goal, SIDE_LANES)
    assert path is not None
    assert goal.contains(path[-1][0])[0]
    steps = _steps(blocked, path, sp.start_xy, 0)
    theirs = oncoming.positions[np.minimum(np.arange(len(steps)), len(oncoming.positions) - 1)]
    dist, _ = segment_approach(steps, theirs)
    assert dist.min() >= oncoming.radius - 1e-9
