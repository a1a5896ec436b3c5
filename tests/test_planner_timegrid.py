"""The space-time grid search (stlctl/planner/timegrid.py, issue 23): it finds a way into a
target past other robots' plans where the straight way is blocked for good, keeps clear of
every disc at and between steps and keeps the cap, and gives up (None) when the robot is
boxed in."""

from __future__ import annotations

import math

import numpy as np
import shapely

from stlctl.geometry import segment_approach
from stlctl.mission import load_mission_file
from stlctl.planner import planning_space
from stlctl.planner.space import MovingDisc
from stlctl.planner.timegrid import grid_spot, grid_way
from stlctl.stl.parser import parse

from .conftest import ROOT

FIELD = ROOT / "benchmarks" / "field"


def _space():
    m = load_mission_file(FIELD / "stlpy-reach-avoid.yaml")
    return planning_space(m).with_cap(1.0)


def _steps(path, p0, k0) -> np.ndarray:
    """The path's position at every step from ``k0`` (linear over each edge)."""
    pts = [np.asarray(p0, dtype=float)]
    pa, ka = pts[0], k0
    for pb, kb in path:
        for k in range(ka + 1, kb + 1):
            pts.append(pa + (k - ka) / (kb - ka) * (pb - pa))
        pa, ka = pb, kb
    return np.array(pts)


def _clear(pos: np.ndarray, disc: MovingDisc) -> bool:
    n = len(pos)
    other = np.array([disc.positions[min(k, len(disc.positions) - 1)] for k in range(n)])
    d, _ = segment_approach(pos, other)
    return bool((np.isnan(d) | (d >= disc.radius - 1e-9)).all())


def _wall_across(sp, goal, radius: float) -> list[MovingDisc]:
    """Discs parked for good across the straight line from the start to the goal, halfway,
    leaving a gap at one end of the row: the straight way is blocked, a detour is not."""
    p0 = sp.start_xy
    q = np.array(goal.shrunk.centroid.coords[0])
    mid = 0.5 * (p0 + q)
    u = (q - p0) / np.linalg.norm(q - p0)
    n = np.array([-u[1], u[0]])
    return [MovingDisc(np.tile(mid + s * n, (400, 1)), radius) for s in np.arange(-2.0, 0.6, 0.4)]


def test_the_grid_finds_a_way_round_parked_robots_and_keeps_clear() -> None:
    sp = _space()
    goal = sp.plan_region(parse("goal"))
    discs = _wall_across(sp, goal, 0.3)
    spo = sp.with_others(discs)
    path = grid_way(spo, sp.start_xy, 0, goal, 0, 390, [])
    assert path is not None
    pos = _steps(path, sp.start_xy, 0)
    assert goal.contains(pos[-1:])[0]
    assert all(_clear(pos, d) for d in discs)
    vk = sp.v_cap * sp.tau
    assert (np.hypot(*np.diff(pos, axis=0).T) <= vk * (1 + 1e-6)).all()  # the cap
    assert all(sp.free.distance(shapely.Point(p)) < 1e-9 for p in pos)  # free space


def test_the_grid_waits_for_a_robot_passing_and_arrives_later_than_without_it() -> None:
    sp = _space()
    goal = sp.plan_region(parse("goal"))
    alone = grid_way(sp.with_others([MovingDisc(np.full((2, 2), 99.0), 0.1)]), sp.start_xy,
                     0, goal, 0, 390, [])  # fmt: skip
    assert alone is not None
    # robots standing round the start for 3 s, then absent (NaN, as a start reservation)
    p0 = sp.start_xy
    gone = np.full((370, 2), np.nan)
    ring = [
        MovingDisc(np.vstack([np.tile(p0 + 0.6 * np.array([math.cos(a), math.sin(a)]),
                                      (30, 1)), gone]), 0.4)
        for a in np.linspace(0.0, 2 * np.pi, 9, endpoint=False)
    ]  # fmt: skip
    path = grid_way(sp.with_others(ring), p0, 0, goal, 0, 390, [])
    assert path is not None
    pos = _steps(path, p0, 0)
    assert all(_clear(pos, d) for d in ring)
    assert path[-1][1] > alone[-1][1]  # it waited inside the ring


def test_the_grid_gives_up_when_the_robot_is_run_down() -> None:
    sp = _space()
    goal = sp.plan_region(parse("goal"))
    p0 = sp.start_xy
    # a ring closing in on the start: no way out within the steps it takes
    ks = np.arange(60)[:, None]
    ring = [
        MovingDisc(p0 + np.maximum(1.0 - 0.02 * ks, 0.0) * [math.cos(a), math.sin(a)], 0.35)
        for a in np.linspace(0.0, 2 * np.pi, 16, endpoint=False)
    ]
    assert grid_way(sp.with_others(ring), p0, 0, goal, 0, 390, []) is None


def test_a_grid_spot_is_held_to_the_step_and_clear() -> None:
    sp = _space()
    goal = sp.plan_region(parse("goal"))
    discs = _wall_across(sp, goal, 0.3)
    spo = sp.with_others(discs)
    path = grid_spot(spo, sp.start_xy, 0, goal, 380, [])
    assert path is not None and path[-1][1] == 380
    pos = _steps(path, sp.start_xy, 0)
    assert goal.contains(pos[-1:])[0]
    assert all(_clear(pos, d) for d in discs)
