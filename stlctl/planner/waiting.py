"""The direct way that waits for other robots to pass (teams, issue 23): the free space's
shortest way (:mod:`stlctl.planner.direct`), driven step by step, holding wherever another
robot's reserved space-time path (:mod:`stlctl.planner.reserve`) crosses it until it is clear.

A team robot planned behind many others finds its direct way blocked at some step by one of
them, and a tree then searches the space-time for a way around (a few tenths of a second
each, most of a 16-robot team's planning).  A way that only waits needs no tree: as a safe
interval path planner does on a reservation table, the way's points at each step it can be
driven in (the pulled-tight chain, every segment cut into the steps it takes at the cap, and
the turn at each corner as that many holds) are the states, and a time-expanded search over
them keeps, per step, the set of points the robot can be at: from ``j`` at ``k`` it holds at
``j`` or moves on to ``j + 1`` at ``k + 1`` when that one-step motion keeps clear of every
disc (:meth:`~stlctl.planner.reserve.SpaceTimeIndex.clear_steps`, all points of a step at
once).  The earliest step in the window at which the way's end is reachable gives the path,
held at the points where it waits; every edge of it is checked as a tree edge is
(:func:`~stlctl.planner.rrt.edge_ok`) before it is returned.

:func:`waiting_spot` is where a team robot waits for its next goal's window
(:func:`~stlctl.planner.reserve.staging_region`): points of the region, nearest first, that are
free of the others' reservations for the wait, each reached by the waiting way.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np
import shapely

from stlctl.planner.direct import cell_chain, pulled, roomy_free
from stlctl.planner.rrt import Constraint, Path, edge_ok
from stlctl.planner.space import PlanningSpace
from stlctl.regions import PlanRegion

SPOT_DRAWS = 64
"""Points of a waiting region :func:`waiting_spot` draws."""

SPOT_TRIES = 6
"""Of those free for the whole wait, how many (nearest first) it tries to reach."""


def waiting_way(
    space: PlanningSpace,
    p_start: np.ndarray,
    k_start: int,
    target: PlanRegion,
    k_early: int,
    k_late: int,
    cons: Sequence[Constraint],
    came_from: np.ndarray | None = None,
) -> Path | None:
    """The shortest way from ``(p_start, k_start)`` into ``target`` at the cap, waiting where
    the other robots' plans cross it, in ``target`` at a step of ``[k_early, k_late]``, as
    :func:`~stlctl.planner.rrt.gen_tree` returns paths; None when there is no such way along
    it (a tree then).  Only for robots turning in place whose edges do not steer turns."""
    if space.turn_radius > 0.0 or space.steer_turns or k_late <= k_start:
        return None
    roomy = roomy_free(space)
    for free in (roomy, None) if roomy is not None else (None,):
        chain = cell_chain(space, p_start, target, free)
        way = None if chain is None else pulled(space, chain, free)
        if way is None or len(way) < 2:
            continue
        path = timed_with_waits(space, way, k_start, k_early, k_late, cons, came_from)
        if path is not None:
            return path
    return None


def waiting_spot(
    space: PlanningSpace,
    p_start: np.ndarray,
    k_start: int,
    spot: PlanRegion,
    k_hold: int,
    cons: Sequence[Constraint],
    rng: np.random.Generator,
    came_from: np.ndarray | None = None,
) -> Path | None:
    """A way from ``(p_start, k_start)`` to a point of ``spot`` held there to ``k_hold``: of
    :data:`SPOT_DRAWS` points drawn in it, those that no other robot's plan comes near from
    the earliest step the robot could be there to ``k_hold``, nearest first (at most
    :data:`SPOT_TRIES`), each reached straight or along the shortest way into ``spot`` and
    then straight, waiting for the others (:func:`timed_with_waits`); None when none is."""
    if space.turn_radius > 0.0 or space.steer_turns or spot.sampler is None:
        return None
    if k_hold <= k_start:
        return None
    vk = space.v_cap * space.tau
    pts = spot.sampler.sample(rng, SPOT_DRAWS)
    pts = pts[shapely.intersects_xy(space.free, pts[:, 0], pts[:, 1])]
    if not len(pts):
        return None
    d = np.hypot(pts[:, 0] - p_start[0], pts[:, 1] - p_start[1])
    order = np.argsort(d)
    chain: list[np.ndarray] | bool | None = False  # the way into ``spot``, once, when needed
    tried = 0
    for i in order:
        if tried >= SPOT_TRIES:
            break
        q = pts[i]
        k_there = min(k_hold, k_start + math.ceil(d[i] / vk - 1e-9))
        if space.others and not space.clear_of_others(q, k_there, q, k_hold):
            continue
        if not edge_ok(space, cons, q, k_hold, q, k_hold):
            continue
        tried += 1
        if space.edge_free(p_start, q):
            way = [np.asarray(p_start, dtype=float), q]
        else:
            if chain is False:
                found = cell_chain(space, p_start, spot)
                chain = None if found is None else pulled(space, found)
            if not chain or not space.edge_free(chain[-1], q):
                continue
            way = [*chain, q] if math.dist(chain[-1], q) > 1e-9 else list(chain)
        if len(way) < 2:
            continue
        path = timed_with_waits(space, way, k_start, k_hold, k_hold, cons, came_from)
        if path is not None:
            return path
    return None


def way_points(
    space: PlanningSpace, way: Sequence[np.ndarray], k_start: int, came_from: np.ndarray | None
) -> np.ndarray:
    """The way's positions step by step at the cap, without waits (``(J + 1, 2)``): each
    segment cut into the whole steps it takes (as :func:`~stlctl.planner.direct.direct_path`
    times it), preceded by the turn at its start (``turn_time``) as repeated points, and
    the first one by the turn from the start heading (:meth:`PlanningSpace.start_reach`)."""
    vk = space.v_cap * space.tau
    out = [np.asarray(way[0], dtype=float)]
    k = k_start
    prev = came_from
    for pa, pb in itertools.pairwise(way):
        pa, pb = np.asarray(pa, dtype=float), np.asarray(pb, dtype=float)
        d = math.dist(pa, pb)
        turn = space.turn_steps(prev, pa, pb)
        out.extend(pa.copy() for _ in range(turn))
        k += turn
        n = max(1, math.ceil(d / vk - 1e-9))
        if space.start_reach(pa, pb - pa, k + n) < d:  # leaving the start: its heading
            extra = 0
            while d > space.start_reach(pa, pb - pa, k + n + extra) and extra < 10_000:
                extra += 1
            out.extend(pa.copy() for _ in range(extra))  # the turn, in place
            k += extra
        s = np.arange(1, n + 1)[:, None] / n
        out.extend(pa + s * (pb - pa))
        k += n
        if d > 0.0:
            prev = pa
    return np.array(out)


def timed_with_waits(
    space: PlanningSpace,
    way: Sequence[np.ndarray],
    k_start: int,
    k_early: int,
    k_late: int,
    cons: Sequence[Constraint],
    came_from: np.ndarray | None,
) -> Path | None:
    """``way`` driven at the cap from ``k_start`` with holds wherever the others' plans
    cross it, at its end at the first step of ``[k_early, k_late]`` it can be (held there
    from its arrival); None when it cannot be by ``k_late`` or an edge breaks a constraint.

    A time-expanded search over :func:`way_points`: ``R[k]`` the points reachable at
    ``k_start + k``; a point stays reachable when holding there over the step keeps clear of
    the others, the next one becomes reachable when the move does."""
    P = way_points(space, way, k_start, came_from)
    J = len(P) - 1
    if k_start + J > k_late:
        return None
    if not space.others:  # nothing to wait for: the way as it is
        R = None
    else:
        index = space._others_index
        R = np.zeros((k_late - k_start + 1, J + 1), dtype=bool)
        R[0, 0] = True
        end = -1
        for k in range(k_late - k_start):
            now = R[k]
            if not now.any():
                return None
            lo, hi = int(np.argmax(now)), J - int(np.argmax(now[::-1]))
            idx = np.arange(lo, hi + 1)
            nxt = np.zeros(J + 1, dtype=bool)
            held = index.clear_steps(P[idx], P[idx], k_start + k)
            nxt[idx] = now[idx] & held
            mv = idx[idx < J]
            if len(mv):
                ok = index.clear_steps(P[mv], P[mv + 1], k_start + k)
                nxt[mv + 1] |= now[mv] & ok
            R[k + 1] = nxt
            if nxt[J] and k_start + k + 1 >= k_early:
                end = k + 1
                break
        if end < 0:
            return None
    if R is None:
        js = list(range(J + 1))
        stay = max(0, k_early - (k_start + J))
        js += [J] * stay
    else:
        js = [J]
        for k in range(end, 0, -1):  # back: hold when it was reachable, else the move
            j = js[-1]
            js.append(j if R[k - 1, j] else j - 1)
        js.reverse()
    return _path(space, P, js, k_start, cons)


def _path(
    space: PlanningSpace, P: np.ndarray, js: Sequence[int], k_start: int, cons: Sequence[Constraint]
) -> Path | None:
    """The path of the way's point indices ``js`` per step from ``k_start``: runs of holds,
    and runs of equal moves (one segment's steps), merged into edges, each checked as a tree
    edge is; None when one is not."""
    out: Path = []
    pa, ka = P[js[0]], k_start
    move = None  # the current edge's step: zero for a hold
    for t in range(1, len(js)):
        q, pc = P[js[t]], P[js[t - 1]]
        d = q - pc
        if move is not None and np.abs(d - move).max() > 1e-9:
            kc = k_start + t - 1
            if not edge_ok(space, cons, pa, ka, pc, kc):
                return None
            out.append((pc.copy(), kc))
            pa, ka = pc, kc
        move = d
    kc = k_start + len(js) - 1
    if kc > ka:
        pc = P[js[-1]]
        if not edge_ok(space, cons, pa, ka, pc, kc):
            return None
        out.append((pc.copy(), kc))
    return out


__all__ = [
    "SPOT_DRAWS",
    "SPOT_TRIES",
    "timed_with_waits",
    "waiting_spot",
    "waiting_way",
    "way_points",
]
