"""The space-time index of other robots' plans (issue 23): the same verdict as measuring
every disc at every step, whatever the slices leave out."""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from stlctl.geometry import segment_approach
from stlctl.mission import Mission
from stlctl.planner.reserve import SLICE, SpaceTimeIndex


def brute_clear(
    plans: list[np.ndarray], radii: list[float], p0: np.ndarray, k0: int, p1: np.ndarray, k1: int
) -> bool:
    """The per-disc loop the index replaced (planner/space.py before issue 23)."""
    ks = np.arange(k0, max(k0, k1) + 1)
    s = (ks - k0) / (k1 - k0) if k1 > k0 else np.zeros(len(ks))
    pts = p0 + s[:, None] * (p1 - p0)
    for pos, r in zip(plans, radii, strict=True):
        other = pos[np.minimum(ks, len(pos) - 1)]
        dist, _ = segment_approach(pts, other)
        if (dist < r).any():
            return False
    return True


def _walk(rng: np.random.Generator, n: int) -> np.ndarray:
    return np.cumsum(rng.normal(0.0, 0.15, (n, 2)), axis=0) + rng.uniform(0, 4, 2)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_index_agrees_with_the_per_disc_check(seed: int) -> None:
    rng = np.random.default_rng(seed)
    m = int(rng.integers(1, 12))
    plans = [_walk(rng, int(rng.integers(1, 60))) for _ in range(m)]
    radii = [float(rng.uniform(0.1, 0.6)) for _ in range(m)]
    index = SpaceTimeIndex(plans, radii)
    for _ in range(40):
        k0 = int(rng.integers(0, 70))
        k1 = k0 + int(rng.integers(0, 3 * SLICE))
        p0 = rng.uniform(0, 4, 2)
        p1 = p0 if rng.random() < 0.3 else rng.uniform(0, 4, 2)
        assert index.clear(p0, k0, p1, k1) == brute_clear(plans, radii, p0, k0, p1, k1)


def _samples_clear(
    plans: list[np.ndarray], radii: list[float], p0: np.ndarray, k0: int, p1: np.ndarray, k1: int
) -> bool:
    """Every disc present at a step of the edge is far enough at that step (the per-disc
    loop skips a step whose other end is absent, NaN)."""
    ks = np.arange(k0, max(k0, k1) + 1)
    s = (ks - k0) / (k1 - k0) if k1 > k0 else np.zeros(len(ks))
    pts = p0 + s[:, None] * (p1 - p0)
    for pos, r in zip(plans, radii, strict=True):
        d = np.hypot(*(pts - pos[np.minimum(ks, len(pos) - 1)]).T)
        if (d < r).any():  # NaN: absent
            return False
    return True


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_long_edges_cut_to_the_discs_near_them_agree_with_the_per_disc_check(seed: int) -> None:
    """Edges long enough (many discs times many steps, over ``DENSE_MAX``) that the index
    first keeps the discs whose slice boxes meet them, and discs absent (NaN) at some steps:
    the same verdict as measuring every disc at every step."""
    import stlctl.planner.reserve as reserve

    rng = np.random.default_rng(seed)
    m = int(rng.integers(1, 12))
    plans = [_walk(rng, int(rng.integers(1, 60))) for _ in range(m)]
    for p in plans:
        if rng.random() < 0.3:
            p[int(rng.integers(0, len(p))) :] = np.nan  # absent from some step on
    radii = [float(rng.uniform(0.1, 0.6)) for _ in range(m)]
    index = SpaceTimeIndex(plans, radii)
    for dense_max in (0, reserve.DENSE_MAX):
        old, reserve.DENSE_MAX = reserve.DENSE_MAX, dense_max
        try:
            for _ in range(30):
                k0 = int(rng.integers(0, 70))
                k1 = k0 + int(rng.integers(0, 12 * SLICE))
                p0 = rng.uniform(0, 4, 2)
                p1 = p0 if rng.random() < 0.3 else rng.uniform(0, 4, 2)
                want = brute_clear(plans, radii, p0, k0, p1, k1)
                assert index.clear(p0, k0, p1, k1) == (
                    want and _samples_clear(plans, radii, p0, k0, p1, k1)
                )
        finally:
            reserve.DENSE_MAX = old


def test_a_disc_far_away_in_space_or_time_is_not_a_candidate() -> None:
    near = np.zeros((5 * SLICE, 2))
    far = np.full((5 * SLICE, 2), 10.0)
    later = np.vstack([np.full((3 * SLICE, 2), 10.0), np.zeros((2 * SLICE, 2))])
    index = SpaceTimeIndex([near, far, later], [0.5, 0.5, 0.5])
    got = index.candidates(np.array([0.2, 0.0]), 0, np.array([0.4, 0.0]), 5)
    assert got.tolist() == [0]  # `later` comes to the origin only from step 30 on
    assert not index.clear(np.array([0.2, 0.0]), 0, np.array([0.4, 0.0]), 5)
    assert index.clear(np.array([3.0, 0.0]), 0, np.array([3.0, 0.0]), 100)  # off its jump


def test_a_finished_plan_stays_at_its_last_position() -> None:
    index = SpaceTimeIndex([np.array([[0.0, 0.0], [1.0, 0.0]])], [0.3])
    assert not index.clear(np.array([1.1, 0.0]), 500, np.array([1.1, 0.0]), 600)
    assert index.clear(np.array([1.5, 0.0]), 500, np.array([1.5, 0.0]), 600)


def _two_goal_mission():  # a robot that reaches a, then waits for b's window [15, 25]
    from stlctl.mission import load_mission

    return load_mission(
        {
            "name": "wait-for-b",
            "workspace": {"box": [0, 0, 6, 4]},
            "tau": 0.1,
            "robot": {"start": [0.5, 2, 0], "v": [-1, 1], "omega": [-1.5, 1.5], "radius": 0.1},
            "regions": {"a": {"box": [1, 1.5, 2, 2.5]}, "b": {"box": [4, 1.5, 5, 2.5]}},
            "spec": "F[0,10] a & F[15,25] b",
        }
    )


def test_the_waiting_band_is_next_to_the_goal_and_clear_of_it() -> None:

    from stlctl.planner import planning_space
    from stlctl.planner.reserve import staging_region
    from stlctl.stl.parser import parse

    space = planning_space(_two_goal_mission())
    goal = space.plan_region(parse("b"))
    body, p = space.radius + space.margin, np.array([1.0, 2.0])
    assert staging_region(goal, p, 0.0, body, space.margin, space.free) is None  # 0: inside
    band = staging_region(goal, p, 0.8, body, space.margin, space.free)
    assert band is not None
    pts = band.sampler.sample(np.random.default_rng(0), 200)
    body = goal.exact.buffer(space.radius)
    assert not any(body.contains(shapely.points(p)) for p in pts)  # the whole body outside
    d = shapely.distance(goal.exact, shapely.points(pts))
    assert (d <= 0.8 + 1e-9).all()
    near = np.hypot(pts[:, 0] - 4.0, pts[:, 1] - 2.0)  # b's point nearest the robot: (4, 2)
    assert (near <= 1.6 + 1e-9).all() and pts[:, 0].min() < 4.0  # the side facing the robot


def test_a_team_robot_waits_for_its_next_goal_outside_it() -> None:
    """Issue 23: with ``stage`` set, the robot ends the local task before b's window next to b,
    not inside it (before, all of a Sequence team waited inside g1 and jammed it); b is
    still met in its window."""
    from dataclasses import replace
    from time import monotonic

    from stlctl.decompose import decompose
    from stlctl.planner import planning_space, sample
    from stlctl.stl.fragment import subtasks
    from stlctl.stl.parser import parse

    m = _two_goal_mission()
    d = decompose(subtasks(m.formula, m.tau))
    space = planning_space(m)
    b = space.plan_region(parse("b"))
    ends = {}
    for stage in (0.0, 0.8):
        s = replace(space, stage=stage)
        res = sample(s, d, np.random.default_rng(1), deadline=monotonic() + 30)
        assert res.ok, res.message
        first = res.local[0].points
        ends[stage] = first[-1]
        pts = np.vstack([lr.points for lr in res.local[1:]])
        assert b.contains(pts).any()  # b is still visited (in the later local task)
    assert b.contains(ends[0.0])[0]  # the one-robot planner waits inside b
    end = ends[0.8]
    assert not b.exact.buffer(space.radius).contains(shapely.points(end))
    assert shapely.distance(b.exact, shapely.points(end)) <= 0.8 + 1e-9


def test_a_team_robot_makes_room_for_one_passing_where_it_waits() -> None:
    """Issue 23: a robot done with its goal that cannot wait where it is (another robot's plan
    comes there later) moves aside (``make_room``) instead of failing the attempt."""
    from dataclasses import replace
    from time import monotonic

    from stlctl.decompose import decompose
    from stlctl.mission import load_mission
    from stlctl.planner import planning_space, sample
    from stlctl.planner.space import MovingDisc
    from stlctl.stl.fragment import subtasks

    m = load_mission(
        {
            "name": "make-room",
            "workspace": {"box": [0, 0, 4, 4]},
            "tau": 0.1,
            "robot": {"start": [0.5, 2, 0], "v": [-1, 1], "omega": [-1.5, 1.5], "radius": 0.1},
            "regions": {"a": {"box": [1, 1.5, 2, 2.5]}},
            "spec": "F[0,5] a",
        }
    )
    d = decompose(subtasks(m.formula, m.tau))
    ys = np.r_[np.linspace(3.9, 2.0, 41), np.full(10, 2.0)]  # comes down onto a's centre
    other = MovingDisc(np.c_[np.full(51, 1.5), ys], 0.75)
    space = planning_space(m).with_others([other])
    got = {}
    for stage in (0.0, 0.8):
        s = replace(space, stage=stage)
        got[stage] = sample(s, d, np.random.default_rng(0), deadline=monotonic() + 30)
    assert not got[0.0].ok  # it waits in a and is run over: every attempt fails
    res = got[0.8]
    assert res.ok, res.message
    pts = res.local[-1].points
    for k in range(len(pts) - 1):
        assert space.clear_of_others(pts[k], k, pts[k + 1], k + 1)


def test_a_nan_position_is_a_disc_absent_at_that_step() -> None:
    """A start reservation (issue 23): the disc is there for steps 0..4, absent (NaN) after."""
    held = np.vstack([np.zeros((5, 2)), np.full((1, 2), np.nan)])
    index = SpaceTimeIndex([held], [0.5])
    p = np.array([0.1, 0.0])
    assert not index.clear(p, 0, p, 3)
    assert not index.clear(p, 4, p, 4)
    assert not index.clear(p, 4, p, 6)  # there at step 4, the hold's first
    assert index.clear(p, 5, p, 60)  # absent from step 5 on, for good
    assert index.clear(p, 30, p, 30)
    assert index.clear(np.array([3.0, 0.0]), 0, np.array([3.0, 1.0]), 4)


def test_one_step_moves_agree_with_the_edge_check() -> None:
    rng = np.random.default_rng(3)
    plans = [rng.uniform(0, 3, size=(20, 2)) for _ in range(4)]
    index = SpaceTimeIndex(plans, [0.4, 0.3, 0.5, 0.2])
    p0 = rng.uniform(0, 3, size=(200, 2))
    p1 = p0 + rng.uniform(-0.1, 0.1, size=(200, 2))
    k = 7
    got = index.clear_steps(p0, p1, k)
    want = [index.clear(a, k, b, k + 1) for a, b in zip(p0, p1, strict=True)]
    assert got.tolist() == want


def test_a_robot_run_down_from_all_sides_cannot_escape() -> None:
    """Issue 23: twelve robots closing in on the spot leave no way on (a tree from there is
    wasted); one passing by leaves one."""
    ang = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    ring = [
        np.outer(np.linspace(1.0, 0.0, 8), [np.cos(a), np.sin(a)]) for a in ang
    ]  # from 1 m onto the origin in 7 steps
    closing = SpaceTimeIndex(ring, [0.45] * 12)
    origin = np.zeros(2)
    assert closing.clear(origin, 0, origin, 0)  # clear now
    assert not closing.escapes(origin, 0, 0.1)
    passing = SpaceTimeIndex([np.c_[np.linspace(-2, 2, 20), np.full(20, 0.3)]], [0.4])
    assert passing.escapes(origin, 0, 0.1)
    assert SpaceTimeIndex([], []).escapes(origin, 0, 0.1)


def test_parking_outside_the_goals_is_away_from_them_not_in_them() -> None:
    """Issue 23: the spot for ``G !(a | b)`` (parking) lies outside both goals and ``stage``
    clear of them; before, the waiting band of that region lay deep inside the goals, so
    parked robots filled the goals the others still had to reach."""
    from stlctl.planner import planning_space
    from stlctl.planner.reserve import staging_region
    from stlctl.stl.parser import parse

    space = planning_space(_two_goal_mission())
    park = space.plan_region(parse("!a & !b"))
    body = space.radius + space.margin
    spot = staging_region(park, np.array([1.5, 2.0]), 0.8, body, space.margin, space.free)
    assert spot is not None
    pts = spot.sampler.sample(np.random.default_rng(0), 300)
    goals = shapely.union(space.plan_region(parse("a")).exact, space.plan_region(parse("b")).exact)
    d = shapely.distance(goals, shapely.points(pts))
    assert (d >= 0.8 - 1e-9).all()


def _corridor_mission(spec: str) -> Mission:
    from stlctl.mission import load_mission

    return load_mission(
        {
            "name": "corridor",
            "workspace": {"box": [0, 0, 14, 5]},
            "tau": 0.1,
            "robot": {
                "start": [11.5, 2.5, 3.1416],
                "v": [-1, 1],
                "omega": [-1.5, 1.5],
                "radius": 0.2,
            },
            "obstacles": [{"box": [5, 0, 9, 2.1]}, {"box": [5, 2.9, 9, 5]}],
            "regions": {"east": {"box": [11, 1.5, 13, 3.5]}, "meet": {"box": [6.2, 2.1, 7.8, 2.9]}},
            "spec": spec,
        }
    )


def test_a_waiting_band_inside_a_corridor_is_a_passage() -> None:
    """Issue 23 (corridor-3): the band next to a goal in a 0.8 m corridor is the corridor
    itself, narrower than two bodies; the band of a goal in a room is not."""
    from stlctl.planner import planning_space
    from stlctl.planner.reserve import in_a_passage, staging_region
    from stlctl.stl.parser import parse

    space = planning_space(_corridor_mission("F[0,10] east"))
    body = space.radius + space.margin
    p = np.array([11.5, 2.5])
    for name, narrow in (("meet", True), ("east", False)):
        goal = space.plan_region(parse(name))
        band = staging_region(goal, p, 0.8, body, space.margin, space.free)
        assert band is not None
        assert in_a_passage(band, space.free, body) is narrow
        assert not in_a_passage(band, space.free, 0.0)  # no width asked: never


def test_a_team_robot_waits_where_it_is_rather_than_in_a_passage() -> None:
    """Its next goal inside the corridor, a team robot done early holds where it is until the
    goal's window (before, it drove into the corridor at once and held there for 20 s)."""
    from dataclasses import replace
    from time import monotonic

    from stlctl.decompose import decompose
    from stlctl.planner import planning_space, sample
    from stlctl.stl.fragment import subtasks

    m = _corridor_mission("F[0,30] east & F[30,40] meet")
    d = decompose(subtasks(m.formula, m.tau))
    s = replace(planning_space(m), stage=0.8)
    res = sample(s, d, np.random.default_rng(0), deadline=monotonic() + 30)
    assert res.ok, res.message
    first = res.local[0].points
    assert (first[:, 0] >= 9.0).all()  # the first local task ([0, 30]) keeps out of it
