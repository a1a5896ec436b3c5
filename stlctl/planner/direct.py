"""The direct way to a target: the free space's shortest path, timed at the cap (GenTree's
first try).

A goal-biased RRT finds *a* path; a tight window needs a short one.  Where the planner's cap
leaves little slack (a reach 9 m away in 10 s at 1 m/s), the tree's detours and the time each
edge rounds up to whole steps make most trees arrive too late, and a solve spends seconds on
attempts (issue 22's field set: stlpy's reach-avoid).  :func:`direct_path` is what a
perfect tree would return: the octile chain of cells from the root to the nearest cell of the
target on the distance field (:mod:`stlctl.planner.geodesic`), pulled tight (each vertex joined
to the furthest later one its segment reaches through the free space), each segment driven at
the cap after the turn from the start heading (:meth:`PlanningSpace.start_reach`) and, with
``turn_time``, the turn at each corner.  Every segment is checked as a tree edge is (free
space, the constraints at its grid samples, other robots' plans); None when one fails or the
way arrives after the window: the tree then grows as before.

A shortest way bends at the obstacles' corners, so pulled tight in the planner's free space
its corners keep only :data:`~stlctl.planner.space.EXTRA_CLEARANCE` from them, and through a
door it zig-zags along the cells next to the walls.  IPOPT then follows a plan whose every
corner has its corridor row active from the start (issue 22's response through a door: ~100
iterations on that way, ~20-40 on a tree's).  The way is first sought in the free space eroded
by :data:`ROOM` (its corners that much further from the obstacles; a door narrower than that
is left to the tight way, tried next).

Likewise the target's nearest cell lies on its edge (the target shrunk by the margin), and a
stay held there starts IPOPT with the target's row active at every held step: each way first
aims :data:`ROOM` inside the target, then (none there, or that way fails) at its edge
(mixed-shapes: 31 IPOPT iterations on the edge, 19 aimed inside).
"""

from __future__ import annotations

import itertools
import math
import weakref
from collections import OrderedDict
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import shapely

from stlctl.planner.geodesic import descent, goal_field, lower_bound
from stlctl.planner.rrt import Constraint, Path, edge_ok, turned
from stlctl.planner.space import PlanningSpace
from stlctl.regions import PlanRegion

if TYPE_CHECKING:
    from shapely.geometry.base import BaseGeometry

ROOM = 0.1  # m: the way first keeps this much further from obstacles and target edges
_ROOMY: weakref.WeakKeyDictionary[PlanningSpace, BaseGeometry | None] = weakref.WeakKeyDictionary()


def roomy_free(space: PlanningSpace) -> BaseGeometry | None:
    """``space.free`` eroded by :data:`ROOM` (prepared; None when nothing is left), once per
    space."""
    if space not in _ROOMY:
        free = shapely.buffer(space.free, -ROOM)
        if free.is_empty:
            _ROOMY[space] = None
        else:
            shapely.prepare(free)
            _ROOMY[space] = free
    return _ROOMY[space]


def _goal(target: PlanRegion, depth: float) -> BaseGeometry | None:
    """The part of ``target`` a way aims at: ``depth`` or more inside it (None: nothing)."""
    goal = target.sampler.geom if target.sampler is not None else target.shrunk
    if depth > 0.0:
        goal = shapely.buffer(goal, -depth)
    return None if goal.is_empty else goal


def cell_chain(
    space: PlanningSpace,
    p0: np.ndarray,
    target: PlanRegion,
    free: BaseGeometry | None = None,
    depth: float = 0.0,
) -> list[np.ndarray] | None:
    """Points from ``p0`` to a point of ``target`` inside ``free`` (default the free space),
    ``depth`` or more inside the target, along the cells of the octile distance field to the
    target, shared by every robot (:func:`goal_field`; None: no reached cell lies in the
    target)."""
    free = space.free if free is None else free
    goal = _goal(target, depth)
    if goal is None:
        return None
    field = goal_field(free, goal)  # the map's and the target's, shared by every robot
    chain = None if field is None else descent(field, p0)
    if field is None or chain is None:
        return None
    pts = [np.array([field.x0 + field.h * b, field.y0 + field.h * a]) for a, b in chain[1:]]
    return [np.asarray(p0, dtype=float), *pts]


PULL_CHUNK = 32
"""Later points tested at once (one vectorised ``covers``) while pulling a chain tight."""

PULL_SAMPLES = np.arange(1, 5) / 5
"""Where along a segment :func:`pulled` first looks for a point outside the free space (one
vectorised point test for all later points): such a segment is not covered, and ``covers``
is asked only of the others."""


def pulled(
    space: PlanningSpace, pts: Sequence[np.ndarray], free: BaseGeometry | None = None
) -> list[np.ndarray] | None:
    """``pts`` pulled tight: from each kept point to the furthest later point its segment
    reaches through ``free`` (default the free space; the first segment, from a start that
    may lie outside it, through the free space) (None: two consecutive points are not
    joined).  Segments with a point of :data:`PULL_SAMPLES` outside are out at once; the
    others are tested furthest first, :data:`PULL_CHUNK` at a time in one vectorised
    ``covers`` (the same answer as one test each, far fewer calls)."""
    arr = np.asarray(pts, dtype=float)
    n = len(arr)

    def furthest(i: int) -> int:
        geom = space.free if free is None or i == 0 else free
        if i >= n - 1:
            return i
        later = arr[i + 1 :]
        same = (later == arr[i]).all(axis=1)
        d = later - arr[i]
        xs = arr[i, 0] + d[:, :1] * PULL_SAMPLES
        ys = arr[i, 1] + d[:, 1:] * PULL_SAMPLES
        inside = shapely.intersects_xy(geom, xs.ravel(), ys.ravel()).reshape(xs.shape)
        cand = np.flatnonzero(inside.all(axis=1) | same)  # the only ones that may be covered
        hi = len(cand)
        while hi > 0:
            lo = max(0, hi - PULL_CHUNK)
            part = cand[lo:hi]
            sm = same[part]
            ok = np.zeros(len(part), dtype=bool)
            if not sm.all():
                segs = np.empty((int((~sm).sum()), 2, 2))
                segs[:, 0] = arr[i]
                segs[:, 1] = later[part[~sm]]
                ok[~sm] = shapely.covers(geom, shapely.linestrings(segs))
            if sm.any():
                ends = later[part[sm]]
                ok[sm] = shapely.intersects_xy(geom, ends[:, 0], ends[:, 1])
            hit = np.flatnonzero(ok)
            if len(hit):
                return i + 1 + int(part[hit[-1]])
            hi = lo
        return i

    out = [pts[0]]
    i = 0
    while i < n - 1:
        j = furthest(i)
        if j == i:
            return None
        out.append(pts[j])
        i = j
    return out


WAYS_KEPT = 256
"""Pulled-tight ways kept (:func:`pulled_way`), the least recently used dropped first."""

_ways: OrderedDict[tuple[bytes, bytes, bytes, float, bytes], tuple[np.ndarray, ...] | None] = (
    OrderedDict()
)


def pulled_way(
    space: PlanningSpace,
    p0: np.ndarray,
    target: PlanRegion,
    free: BaseGeometry | None = None,
    depth: float = 0.0,
) -> list[np.ndarray] | None:
    """``pulled(space, cell_chain(space, p0, target, free, depth), free)``, once per free
    space, target part and start point (keyed by their WKB and bytes): the attempts of a
    local task, and the plans again at a higher cap, head for the same targets from the same
    points (issue 22's door puzzle 1: every way three times).  Fresh arrays each call."""
    goal = _goal(target, depth)
    if goal is None:
        return None
    p = np.asarray(p0, dtype=float)
    key = (
        shapely.to_wkb(space.free),
        b"" if free is None else shapely.to_wkb(free),
        shapely.to_wkb(goal),
        float(depth),
        p.tobytes(),
    )
    if key in _ways:
        _ways.move_to_end(key)
        made = _ways[key]
    else:
        chain = cell_chain(space, p, target, free, depth)
        way = None if chain is None else pulled(space, chain, free)
        made = None if way is None else tuple(np.array(q, dtype=float) for q in way)
        _ways[key] = made
        while len(_ways) > WAYS_KEPT:
            _ways.popitem(last=False)
    return None if made is None else [q.copy() for q in made]


def direct_path(
    space: PlanningSpace,
    p_start: np.ndarray,
    k_start: int,
    target: PlanRegion,
    k_early: int,
    k_late: int,
    cons: Sequence[Constraint],
    came_from: np.ndarray | None = None,
) -> Path | None:
    """The shortest way from ``(p_start, k_start)`` into ``target`` timed at the cap and held
    to ``k_early``, as :func:`~stlctl.planner.rrt.gen_tree` returns paths; None when it breaks
    a constraint, leaves the free space or arrives after ``k_late``."""
    return direct_way(space, p_start, k_start, target, k_early, k_late, cons, came_from)[0]


def direct_way(
    space: PlanningSpace,
    p_start: np.ndarray,
    k_start: int,
    target: PlanRegion,
    k_early: int,
    k_late: int,
    cons: Sequence[Constraint],
    came_from: np.ndarray | None = None,
) -> tuple[Path | None, bool]:
    """:func:`direct_path`, and whether the way (pulled tight, driven at the cap) is too long
    for the time to ``k_late`` (an estimate: the speed cap, not the geometry, is short)."""
    if space.turn_radius > 0.0 or k_late <= k_start:
        return None, False
    roomy = roomy_free(space)
    frees = (roomy, None) if roomy is not None else (None,)  # first with room at the corners
    tries = [(free, depth) for free in frees for depth in (ROOM, 0.0)]  # then to the edge
    path, slow = None, False
    for n, (free, depth) in enumerate(tries):
        path, slow = _way_to(space, p_start, k_start, target, k_early, k_late, cons, came_from,
                             free, depth)  # fmt: skip
        if path is not None:
            break
        if slow and n < len(tries) - 1 and _too_far(space, p_start, target, k_start, k_late):
            return None, True  # the ways left are too long as well
    return path, slow


def _too_far(
    space: PlanningSpace, p_start: np.ndarray, target: PlanRegion, k_start: int, k_late: int
) -> bool:
    """Whether every way from ``p_start`` (in the free space) to ``target`` through the free
    space is longer than the cap covers by ``k_late``: a lower bound on their length
    (:func:`~stlctl.planner.geodesic.lower_bound`) says so.  Every way :func:`direct_way`
    tries lies in the free space and ends in ``target``'s goal (:func:`_goal` at depth 0), so
    when one is too long and this holds, the others are too (issue 22's door puzzle 1: a
    way 19 m long for 9 m at the cap, tried four times)."""
    goal = _goal(target, 0.0)
    if goal is None or not shapely.intersects_xy(space.free, p_start[0], p_start[1]):
        return False
    bound = lower_bound(space.free, p_start, goal)
    return math.isfinite(bound) and bound > space.v_cap * space.tau * (k_late - k_start)


def _way_to(
    space: PlanningSpace,
    p_start: np.ndarray,
    k_start: int,
    target: PlanRegion,
    k_early: int,
    k_late: int,
    cons: Sequence[Constraint],
    came_from: np.ndarray | None,
    free: BaseGeometry | None,
    depth: float,
) -> tuple[Path | None, bool]:
    """:func:`_way` to the part of ``target`` ``depth`` inside it."""
    way = pulled_way(space, p_start, target, free, depth)
    if way is None or len(way) < 2:
        return None, False
    vk = space.v_cap * space.tau
    length = sum(math.dist(a, b) for a, b in itertools.pairwise(way))
    if length > vk * (k_late - k_start):
        return None, True
    if space.turned_paths:  # turn in place before each edge (slow, forward-only robots)
        rough: Path = [(p, k_late) for p in way[1:]]
        heading = space.root_heading(p_start, came_from)
        return turned(space, (p_start, k_start), rough, cons, heading, k_early, k_late), False
    path, late = _timed(space, way, k_start, k_early, k_late, cons, came_from)
    if late and space.turn_time:  # as a tree's re-timing does: no corner holds when short
        path, late = _timed(space, way, k_start, k_early, k_late, cons, came_from, holds=False)
    return path, late


def _timed(
    space: PlanningSpace,
    way: Sequence[np.ndarray],
    k_start: int,
    k_early: int,
    k_late: int,
    cons: Sequence[Constraint],
    came_from: np.ndarray | None,
    holds: bool = True,
) -> tuple[Path | None, bool]:
    """``way`` driven at the cap (turning from the start heading, and at the corners with
    ``turn_time`` and ``holds``), held to ``k_early``; None past ``k_late`` (then True) or
    against a constraint."""
    vk = space.v_cap * space.tau
    out: Path = []
    pa, ka, prev = way[0], k_start, came_from
    for pb in way[1:]:
        d = math.dist(pa, pb)
        hold = space.turn_steps(prev, pa, pb) if holds else 0
        if hold:
            if not edge_ok(space, cons, pa, ka, pa, ka + hold):
                return None, False
            out.append((pa.copy(), ka + hold))
            ka += hold
        k = ka + max(1, math.ceil(d / vk - 1e-9))
        while d > space.start_reach(pa, pb - pa, k):  # the turn from the start heading
            k += 1
            if k > k_late:
                return None, True
        if k > k_late:
            return None, True
        if not edge_ok(space, cons, pa, ka, pb, k):
            return None, False
        out.append((pb, k))
        pa, ka, prev = pb, k, pa
    hold_to = max(ka, k_early)
    if hold_to > ka:
        if not edge_ok(space, cons, pa, ka, pa, hold_to):
            return None, False
        out.append((pa.copy(), hold_to))
    return out, False


__all__ = [
    "PULL_CHUNK",
    "PULL_SAMPLES",
    "ROOM",
    "WAYS_KEPT",
    "cell_chain",
    "direct_path",
    "direct_way",
    "pulled",
    "pulled_way",
    "roomy_free",
]
