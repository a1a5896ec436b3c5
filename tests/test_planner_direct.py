"""The direct way (stlctl/planner/direct.py), the cap raised for a chain of visits, and edges
of one step as long as the cap allows (issue 22's field set)."""

from __future__ import annotations

import itertools
import math
import time

import numpy as np
import pytest
import shapely

from stlctl.decompose import decompose
from stlctl.mission import load_mission_file
from stlctl.planner import planning_space, sample
from stlctl.planner.direct import ROOM, direct_path, direct_way, roomy_free
from stlctl.planner.rrt import Constraint, _extend, _Tree, points_ok
from stlctl.regions import PlanRegion
from stlctl.stl.parser import parse
from stlctl.stl.strengthen import strengthenings

from .conftest import ROOT

FIELD = ROOT / "benchmarks" / "field"


def _space(name: str, cap: float | None = None):
    m = load_mission_file(FIELD / f"{name}.yaml")
    sp = planning_space(m)
    return m, (sp if cap is None else sp.with_cap(cap))


def test_the_direct_way_passes_the_obstacle_corner_within_the_window() -> None:
    """stlpy's reach-avoid at the cap v_max = 1: the shortest way (~9.1 m) fits in 10 s, a
    path the tree rarely finds; every edge is free and no faster than the cap."""
    _, sp = _space("stlpy-reach-avoid", 1.0)
    goal = sp.plan_region(parse("goal"))
    path = direct_path(sp, sp.start_xy, 0, goal, 0, 100, [])
    assert path is not None
    pts = [sp.start_xy, *(p for p, _ in path)]
    ks = [0, *(k for _, k in path)]
    assert goal.contains(pts[-1])[0] and ks[-1] <= 100
    length = sum(math.dist(a, b) for a, b in itertools.pairwise(pts))
    assert length < 9.3  # the tree paths it replaces ran 10 m and more
    for (a, ka), (b, kb) in itertools.pairwise(zip(pts, ks, strict=True)):
        assert kb > ka and sp.edge_free(a, b)
        assert math.dist(a, b) <= sp.v_cap * sp.tau * (kb - ka) + 1e-9


def test_the_direct_way_says_when_the_cap_is_too_slow_and_keeps_constraints() -> None:
    _, sp = _space("stlpy-reach-avoid", 0.6)
    goal = sp.plan_region(parse("goal"))
    path, slow = direct_way(sp, sp.start_xy, 0, goal, 0, 100, [])
    assert path is None and slow  # 0.6 m/s x 10 s = 6 m < ~9.1 m
    _, sp = _space("stlpy-reach-avoid", 1.0)
    stay = sp.plan_region(parse("!goal"))  # G !goal over the window: the goal is walled off
    cons = [Constraint(0, 100, stay)]
    path, slow = direct_way(sp, sp.start_xy, 0, goal, 0, 100, cons)
    assert path is None and not slow
    ok = direct_path(sp, sp.start_xy, 0, goal, 0, 100, [Constraint(0, 30, stay)])
    assert ok is not None
    pts = [sp.start_xy, *(p for p, _ in ok)]
    ks = [0, *(k for _, k in ok)]
    cons = [Constraint(0, 30, stay)]
    assert all(
        points_ok(cons, a, ka, b, kb)
        for (a, ka), (b, kb) in itertools.pairwise(zip(pts, ks, strict=True))
    )


def test_a_way_far_too_long_for_the_cap_is_measured_once(monkeypatch) -> None:
    """At 0.3 m/s the goal (~9 m away) is 3 m of reach: once the first way is too long, the
    free space's lower bound says every other is too, and no other is sought."""
    from stlctl.planner import direct

    _, sp = _space("stlpy-reach-avoid", 0.3)
    goal = sp.plan_region(parse("goal"))
    tried = []
    way_to = direct._way_to
    monkeypatch.setattr(direct, "_way_to", lambda *a: tried.append(a[-2:]) or way_to(*a))
    assert direct_way(sp, sp.start_xy, 0, goal, 0, 100, []) == (None, True)
    assert len(tried) == 1
    _, sp = _space("stlpy-reach-avoid", 0.9)  # 9 m: every way (9.1-9.3 m) is too long, but
    tried.clear()  # the bound (8.3 m) does not say so: all four are tried
    assert direct_way(sp, sp.start_xy, 0, goal, 0, 100, []) == (None, True)
    assert len(tried) == 4


def test_the_pulled_way_is_kept_and_handed_out_fresh() -> None:
    from stlctl.planner.direct import cell_chain, pulled, pulled_way

    _, sp = _space("stlpy-reach-avoid")
    target = sp.plan_region(parse("goal"))
    p0 = sp.start_xy
    want = pulled(sp, cell_chain(sp, p0, target, roomy_free(sp), ROOM), roomy_free(sp))
    got = pulled_way(sp, p0, target, roomy_free(sp), ROOM)
    assert want is not None and got is not None and len(got) == len(want)
    assert all(np.array_equal(a, b) for a, b in zip(got, want, strict=True))
    got[1][:] = -1.0  # a caller's change is its own
    again = pulled_way(sp, p0, target, roomy_free(sp), ROOM)
    assert again is not None and np.array_equal(again[1], want[1])


def test_an_edge_of_one_step_covers_what_the_cap_allows() -> None:
    """stlpy's nonlinear reach-avoid: Δh = 0.57 m but 10 m/s x 0.1 s = 1 m per step; edges
    capped at Δh made 8.4 m in 1.5 s impossible at any cap."""
    _, sp = _space("stlpy-nonlinear-reach-avoid", 9.0)
    assert sp.dk == 1 and sp.step < sp.v_cap * sp.tau
    rng = np.random.default_rng(0)
    goal = sp.plan_region(parse("goal"))
    p0 = np.array([1.0, 2.0])
    tree = _Tree(p0, 5, 400)  # not at the start position: no turn from the start heading
    longest = 0.0
    for _ in range(300):
        i = _extend(sp, tree, goal, 5, 15, [], rng)
        if i is not None:
            j = int(tree.parent[i])
            d = math.dist(tree.P[i], tree.P[j])
            assert d <= sp.v_cap * sp.tau * (tree.Kt[i] - tree.Kt[j]) + 1e-9
            longest = max(longest, d)
    assert longest > sp.step + 0.1


@pytest.mark.parametrize("seed", [0, 1])
def test_a_stay_then_a_reach_raises_the_cap(seed: int) -> None:
    """Sun et al.'s stlcg-2: 5 s in b1, then ~2.4 m to the goal by 10 s; each target alone is
    near at the cap 0.6 m/s, the chain is not: the planner raises the cap and plans it."""
    m, sp = _space("sun-stlcg-2")
    cand = next(iter(strengthenings(m.formula, m.tau)))
    decomp = decompose(cand.subtasks)
    res = sample(sp, decomp, np.random.default_rng(seed), deadline=time.monotonic() + 60.0)
    assert res.ok, res.message
    assert res.v_cap > sp.v_cap


def test_a_robot_that_reverses_at_the_cap_turns_the_nearer_way_at_corners() -> None:
    """A U-turn is no turn for a robot that backs up as fast as it drives (Sun et al.'s door
    puzzle 1: every key behind a door is a way in and back, 1 s of turning each at 3 rad/s)."""
    from dataclasses import replace

    _, sp = _space("stlpy-reach-avoid")  # v in [-1, 1], omega in [-3, 3]
    sp = sp.with_cap(1.0, turn_time=True)
    back, side = np.array([-1.0, 0.0]), np.array([0.0, 1.0])
    assert sp.corner_steps(0.0, back) == 0
    assert sp.corner_steps(0.0, side) == math.ceil(math.pi / 2 / (3.0 * 0.1))
    slow_back = replace(sp, v_reverse=0.5)  # reverses slower than the cap: the whole turn
    assert slow_back.corner_steps(0.0, back) == math.ceil(math.pi / (3.0 * 0.1) - 1e-9)
    assert replace(sp, reverse=False, v_reverse=0.0).corner_steps(0.0, back) > 0


def test_a_first_task_that_ends_out_of_reach_of_the_next_gives_way_to_a_higher_cap(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Sun et al.'s stlcg-1: after 5 s in b2, b3 is ~2 m away with 2.5 s left, out of reach
    at the cap 0.6 m/s from anywhere in b2.  The first local task stops looking for an end
    nearer b3 after a few attempts (it used all 30 before), and the raised cap plans it."""
    import stlctl.planner.local as local

    runs = []
    run = local.Attempt.run

    def counted(self, *a, **k):
        runs.append(self.space.v_cap)
        return run(self, *a, **k)

    monkeypatch.setattr(local.Attempt, "run", counted)
    m, sp = _space("sun-stlcg-1")
    decomp = decompose(next(iter(strengthenings(m.formula, m.tau))).subtasks)
    res = sample(sp, decomp, np.random.default_rng(0), deadline=time.monotonic() + 60.0)
    assert res.ok, res.message
    assert res.v_cap > sp.v_cap
    assert sum(1 for c in runs if c == sp.v_cap) <= 10


def test_a_field_aimed_at_a_goal_stops_early_with_the_same_way() -> None:
    """The direct way's field stops relaxing once the goal's nearest cell is final: the
    distances below it (the chain's cells) are those of the whole field."""
    from stlctl.planner.geodesic import distance_field

    _, sp = _space("stlpy-reach-avoid", 1.0)
    near = sp.plan_region(parse("goal")).shrunk.buffer(-0.2)  # any set works as a goal
    p0 = np.array([6.0, 6.5])  # near the goal: few relaxations
    full = distance_field(sp.free, p0, strict=True)
    part = distance_field(sp.free, p0, strict=True, goal=near)
    assert full is not None and part is not None
    best = min(
        full.dist.ravel()[i]
        for i in np.flatnonzero(np.isfinite(full.dist.ravel()))
        if near.contains(full.centres[i])
    )
    below = full.dist <= best
    assert np.allclose(part.dist[below], full.dist[below], rtol=0.0, atol=1e-9)
    assert (part.dist >= full.dist - 1e-9).all()  # never below the whole field's distances


def test_corner_holds_give_way_when_the_window_is_short() -> None:
    """tests/data/batch/reach.yaml (omega 1.05 rad/s, F[0,4] goal around an obstacle): at
    the cap 1.8 m/s the way fits in 4 s, but not with a turn held at every corner; as a
    tree's re-timing, the way then drops the holds (it was called too slow, and the cap rose
    to v_max, where IPOPT could not follow the plan at that turn rate)."""
    m = load_mission_file(ROOT / "tests" / "data" / "batch" / "reach.yaml")
    sp = planning_space(m).with_cap(1.8, turn_time=True)
    goal = sp.plan_region(parse("goal"))
    path, slow = direct_way(sp, sp.start_xy, 0, goal, 0, 20, [])
    assert path is not None and not slow and path[-1][1] <= 20
    _, slow = direct_way(sp.with_cap(1.0), sp.start_xy, 0, goal, 0, 20, [])
    assert slow  # 1 m/s x 4 s = 4 m: shorter than the way


def _corner_clearance(sp, pts: list[np.ndarray]) -> float:
    """The least distance from a way's corners (not its ends) to the planner's free space's
    boundary, inside it."""
    edge = sp.free.boundary
    return min(float(shapely.distance(edge, shapely.points(p))) for p in pts[1:-1])


def test_the_direct_way_keeps_room_at_its_corners_through_a_door() -> None:
    """issue 22's response through a door: pulled tight in the planner's free space the way
    zig-zagged along the door's walls with its corners ~0.02-0.03 m from them (IPOPT then
    took ~100 iterations to follow it); sought first with ROOM more, its corners keep it."""
    m = load_mission_file(ROOT / "missions" / "response-doorway.yaml")
    sp = planning_space(m)
    desk = sp.plan_region(parse("desk"))
    p0 = np.array([4.2, 2.0])  # south-west of the door, the wall's corner in between
    path = direct_path(sp, p0, 0, desk, 0, 600, [])
    assert path is not None
    pts = [p0, *(p for p, _ in path)]
    pts = [p for i, p in enumerate(pts) if i == 0 or not np.array_equal(p, pts[i - 1])]
    assert len(pts) >= 3  # it bends at the door
    assert _corner_clearance(sp, pts) >= ROOM - 0.01
    for a, b in itertools.pairwise(pts):
        assert sp.edge_free(a, b)


def test_a_door_without_the_room_still_gets_the_tight_way() -> None:
    """A door 2r + 10 cm wide leaves no room ROOM wide: the tight way is returned."""
    m = load_mission_file(ROOT / "tests" / "data" / "issue22" / "narrow-door.yaml")
    sp = planning_space(m)
    lab = sp.plan_region(parse("lab"))
    roomy = roomy_free(sp)
    gap = shapely.points(4.0, 2.5)
    assert roomy is None or not shapely.intersects(roomy, gap.buffer(0.05))
    path = direct_path(sp, sp.start_xy, 0, lab, 0, 400, [])
    assert path is not None
    pts = [sp.start_xy, *(p for p, _ in path)]
    assert lab.contains(pts[-1])[0]
    for a, b in itertools.pairwise(pts):
        assert sp.edge_free(a, b)


def test_the_goal_field_is_shared_and_its_descent_is_as_short_as_the_source_field() -> None:
    """Issue 23 (geodesics shared): the field to a goal is computed once per map and goal,
    also for an equal free space built anew (another robot's), and the chain down it from
    a point is as long (octile) as the way the point's own field finds to the goal."""
    from stlctl.planner.geodesic import descent, distance_field, goal_field

    _, sp = _space("stlpy-reach-avoid", 1.0)
    _, other = _space("stlpy-reach-avoid", 1.0)  # loaded again: equal, not the same object
    assert other.free is not sp.free
    goal = sp.plan_region(parse("goal")).sampler.geom
    field = goal_field(sp.free, goal)
    assert field is not None and goal_field(other.free, goal) is field
    for p0 in (sp.start_xy, np.array([1.0, 8.0]), np.array([6.0, 2.0])):
        chain = descent(field, p0)
        assert chain is not None and field.dist[chain[-1]] == 0.0
        steps = sum(
            field.h * math.hypot(a - c, b - d) for (a, b), (c, d) in itertools.pairwise(chain)
        )
        own = distance_field(sp.free, p0, strict=True)
        assert own is not None
        reached = np.flatnonzero(np.isfinite(own.dist.ravel()))
        inside = [i for i in reached if goal.intersects(own.centres[i])]
        assert steps == pytest.approx(min(own.dist.ravel()[inside]), abs=1e-9)


def test_the_runs_relaxation_gives_the_neighbour_relaxations_distances() -> None:
    """geodesic._relax (straight runs of 1, 2, 4, ... moves) has the fixed point of the
    8 neighbour moves alone, on a map with walls and from a few sources: the same reached
    cells, distances within 1e-9."""
    from stlctl.planner import geodesic

    _, sp = _space("stlpy-reach-avoid", 1.0)
    x0, y0, h, nx, ny = geodesic._grid(sp.free, geodesic.CELLS)
    X, Y = np.meshgrid(x0 + h * np.arange(nx), y0 + h * np.arange(ny))
    ok = shapely.intersects_xy(sp.free, X.ravel(), Y.ravel()).reshape(X.shape)
    assert not ok.all()  # walls to go round
    cells = np.argwhere(ok)
    for a, b in cells[:: max(1, len(cells) // 3)][:3]:
        d0 = np.full(ok.shape, np.inf)
        d0[a, b] = 0.0
        ref = d0.copy()
        wall = np.where(ok, 0.0, np.inf)
        while True:  # the plain relaxation over the 8 neighbours
            before = ref.copy()
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    if di or dj:
                        dst = (
                            slice(max(di, 0), ny + min(di, 0)),
                            slice(max(dj, 0), nx + min(dj, 0)),
                        )
                        src = (
                            slice(max(-di, 0), ny + min(-di, 0)),
                            slice(max(-dj, 0), nx + min(-dj, 0)),
                        )
                        c = h * math.hypot(di, dj)
                        np.minimum(ref[dst], ref[src] + (wall[dst] + c), out=ref[dst])
            if (before == ref).all():
                break
        got = d0.copy()
        geodesic._relax(got, ok, h)
        assert (np.isfinite(got) == np.isfinite(ref)).all()
        fin = np.isfinite(ref)
        assert np.abs(got[fin] - ref[fin]).max() < 1e-9


def test_the_direct_way_ends_room_inside_the_target_and_at_its_edge_when_thin() -> None:
    """mixed-shapes' well: aimed at the target's nearest cell the way ended on its edge (the
    well shrunk by the margin, 0.065 m in) and the 3 s stay held there started IPOPT with the
    well's row active (31 iterations); it now ends ROOM inside the shrunk well.  A target
    thinner than 2 ROOM has no such part: the way still reaches its edge."""
    m = load_mission_file(ROOT / "missions" / "mixed-shapes.yaml")
    sp = planning_space(m)
    well = sp.plan_region(parse("well"))
    path = direct_path(sp, sp.start_xy, 0, well, 0, 150, [])
    assert path is not None
    end = path[-1][0]
    assert well.contains(end)[0]
    inside = float(shapely.distance(well.shrunk.boundary, shapely.points(end)))
    assert inside >= ROOM - 1e-9
    radius = well.shrunk.length / (2 * math.pi)
    thin = PlanRegion("well", well.exact, shapely.buffer(well.shrunk, -(radius - 0.05)))
    assert shapely.buffer(thin.shrunk, -ROOM).is_empty
    path = direct_path(sp, sp.start_xy, 0, thin, 0, 300, [])
    assert path is not None and thin.contains(path[-1][0])[0]
