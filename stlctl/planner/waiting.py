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
disc grown by :data:`ROOM_OTHERS` (:meth:`~stlctl.planner.reserve.SpaceTimeIndex.clear_steps`,
all points of a step at once), for arrivals up to :data:`WAIT_MAX` past the earliest.  The
first arrival that can hold to the window's start gives the path, held at the points where
it waits; every edge of it is checked as a tree edge is (free space and
:func:`~stlctl.planner.rrt.edge_ok`) before it is returned.  :func:`search_lanes` can also
step aside onto lanes beside the way (:data:`LANES`, off).

:func:`waiting_spot` is where a team robot waits for its next goal's window
(:func:`~stlctl.planner.reserve.staging_region`): points drawn in the region (spread over it,
as a tree's targets are) that are free of the others' reservations for the wait (with
:data:`ROOM_OTHERS` to spare), each reached by the waiting way.
"""

from __future__ import annotations

import itertools
import math
import weakref
from collections.abc import Sequence

import numpy as np
import shapely

from stlctl.planner.direct import cell_chain, pulled, roomy_free
from stlctl.planner.reserve import SpaceTimeIndex
from stlctl.planner.rrt import Constraint, Path, edge_ok
from stlctl.planner.space import PlanningSpace
from stlctl.regions import PlanRegion

SPOT_DRAWS = 64
"""Points of a waiting region :func:`waiting_spot` draws."""

SPOT_TRIES = 6
"""Of those free for the whole wait, how many (in the order drawn) it tries to reach."""

LANES = 0
"""Lanes either side of the way :func:`timed_with_waits` searches at most: none, the way
alone with its holds (side steps on 12 lanes, measured on Sequence-8 seed 0, cost 14 s of
CPU against 8 s: the lattice's moves, and plans IPOPT took longer on)."""

SIDE_LANES = 12
"""Lanes either side of the way :func:`waiting_way` searches when the way alone (with its
holds, :data:`LANES`) finds no arrival: a robot meeting another head-on on the same way
(Sun et al.'s wall-2, two pairs swapping through one gap) can only step aside, which a
tree otherwise spends seconds of failed attempts finding (wall-2: 9-15 s of CPU -> 0.5-0.8 s,
seeds 0-3).  Only tried before a tree, so a way that waiting alone finds is unchanged."""

WAIT_MAX = 5.0
"""s: the search for a way that waits gives up on arrivals this long after the earliest
step the way could end at (at the cap): a tree then."""

ROOM_OTHERS = 0.05
"""m: the waiting way keeps this much more than the required distance from the others'
plans (the optimiser's trajectories leave their plans by up to a margin; a plan that passes
right behind another robot makes the pair a repair)."""

_ROOMY_INDEX: weakref.WeakKeyDictionary[PlanningSpace, SpaceTimeIndex | None] = (
    weakref.WeakKeyDictionary()
)


def roomy_index(space: PlanningSpace) -> SpaceTimeIndex | None:
    """The others' plans indexed with their radii grown by :data:`ROOM_OTHERS` (None for
    none), once per space."""
    if not space.others:
        return None
    if space not in _ROOMY_INDEX:
        _ROOMY_INDEX[space] = SpaceTimeIndex(
            [d.positions for d in space.others], [d.radius + ROOM_OTHERS for d in space.others]
        )
    return _ROOMY_INDEX[space]


LANE_SPARE = 1.25
"""Lanes reach this many times the widest other robot's keep-out radius (:func:`lane_reach`)."""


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
    ways = []
    for free in (roomy, None) if roomy is not None else (None,):
        chain = cell_chain(space, p_start, target, free)
        way = None if chain is None else pulled(space, chain, free)
        if way is not None and len(way) >= 2:
            ways.append(way)
    for lanes in dict.fromkeys((LANES, SIDE_LANES)):  # holds alone first, then side steps
        for way in ways:
            path = timed_with_waits(
                space, way, k_start, k_early, k_late, cons, came_from, target, lanes
            )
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
    the earliest step the robot could be there to ``k_hold``, in the order drawn (at most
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
    order = range(len(pts))  # as drawn: spread over the region, as a tree's targets are
    chain: list[np.ndarray] | bool | None = False  # the way into ``spot``, once, when needed
    tried = 0
    for i in order:
        if tried >= SPOT_TRIES:
            break
        q = pts[i]
        k_there = min(k_hold, k_start + math.ceil(d[i] / vk - 1e-9))
        roomy = roomy_index(space)
        if roomy is not None and not roomy.clear(q, k_there, q, k_hold):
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
    target: PlanRegion | None = None,
    lanes: int = LANES,
) -> Path | None:
    """:func:`search_lanes` on the way with ``lanes`` lanes either side (at most as many as
    :func:`lane_reach` spans)."""
    if k_late <= k_start:
        return None
    P = way_points(space, way, k_start, came_from)
    lanes = min(lanes, math.ceil(lane_reach(space) / (space.v_cap * space.tau)))
    return search_lanes(space, P, k_start, k_early, k_late, cons, lanes, target)


def search_lanes(
    space: PlanningSpace,
    P: np.ndarray,
    k_start: int,
    k_early: int,
    k_late: int,
    cons: Sequence[Constraint],
    L: int,
    target: PlanRegion | None = None,
) -> Path | None:
    """The way's points ``P`` (:func:`way_points`) driven at the cap from ``k_start``,
    holding or stepping aside wherever the others' plans cross it, at its end (in
    ``target``, when given, on a lane beside it) by ``k_late`` and held there to ``k_early``;
    None when no such arrival is found by :data:`WAIT_MAX` after the earliest one, or an
    edge breaks a constraint or leaves the free space.

    A time-expanded search on a lattice of ``L`` lanes either side of the way (its points
    offset across it by multiples of a step's reach): ``R[k]`` holds the lattice points
    reachable at ``k_start + k``; each step, from every one of them, a hold, a move on along
    the way, or a step across to the next lane, kept when it is no longer than the cap
    allows, ends in free space and keeps clear of every other robot over the step
    (:meth:`~stlctl.planner.reserve.SpaceTimeIndex.clear_steps`, all of a step's moves at
    once)."""
    J = len(P) - 1
    if k_start + J > k_late:
        return None
    vk = space.v_cap * space.tau
    w = vk
    nl = 2 * L + 1
    offs = (np.arange(nl) - L) * w
    Q = P[:, None, :] + offs[None, :, None] * _normals(P)[:, None, :]  # (J + 1, nl, 2)
    flat = Q.reshape(-1, 2)
    free = shapely.intersects_xy(space.free, flat[:, 0], flat[:, 1]).reshape(J + 1, nl)
    free[:, L] = True  # the way itself (pulled tight through the free space)
    repeated = np.r_[np.all(P[1:] == P[:-1], axis=1), True]  # a turn in place: no side step
    moves: list[tuple[int, int, np.ndarray]] = []
    for dj in (0, 1):
        for dl in (-1, 0, 1):
            if dj == 0 and dl == 0:
                continue
            ok = np.zeros((J + 1, nl), dtype=bool)
            j1 = J + 1 - dj
            l0, l1 = max(0, -dl), nl - max(0, dl)
            src = Q[:j1, l0:l1]
            dst = Q[dj : j1 + dj, l0 + dl : l1 + dl]
            d = dst - src
            good = np.hypot(d[..., 0], d[..., 1]) <= vk * (1 + 1e-9)
            good &= free[dj : j1 + dj, l0 + dl : l1 + dl] & free[:j1, l0:l1]
            if dl:
                good &= ~repeated[:j1, None]
            ok[:j1, l0:l1] = good
            moves.append((dj, dl, ok))
    inside = np.zeros(nl, dtype=bool)
    inside[L] = True
    if target is not None:
        inside |= np.asarray(target.contains(Q[J]), dtype=bool)
    inside &= free[J]
    index = roomy_index(space)
    steps = min(k_late, k_start + J + math.ceil(WAIT_MAX / space.tau)) - k_start
    R = np.zeros((steps + 1, J + 1, nl), dtype=bool)
    R[0, 0, L] = True
    left = J - np.arange(J + 1)  # steps each point still needs to the end at the cap
    end, end_l, stay = -1, L, 0
    for k in range(steps):
        now = R[k]
        js, ls = np.nonzero(now)
        if not len(js):
            return None
        sj, sl, tj, tl = [js], [ls], [js], [ls]  # the holds
        for dj, dl, ok in moves:
            sel = ok[js, ls]
            if sel.any():
                sj.append(js[sel])
                sl.append(ls[sel])
                tj.append(js[sel] + dj)
                tl.append(ls[sel] + dl)
        a_j, a_l = np.concatenate(sj), np.concatenate(sl)
        b_j, b_l = np.concatenate(tj), np.concatenate(tl)
        if index is None:
            good = np.ones(len(a_j), dtype=bool)
        else:
            good = index.clear_steps(Q[a_j, a_l], Q[b_j, b_l], k_start + k)
        nxt = np.zeros((J + 1, nl), dtype=bool)
        nxt[b_j[good], b_l[good]] = True
        nxt &= (left <= steps - k - 1)[:, None]  # it can still be at the end by k_late
        R[k + 1] = nxt
        kk = k_start + k + 1
        for lane in np.flatnonzero(nxt[J] & inside & ~now[J]):  # arrived: held to k_early
            q = Q[J, lane]
            if kk >= k_early or edge_ok(space, cons, q, kk, q, k_early):
                end, end_l, stay = k + 1, int(lane), max(0, k_early - kk)
                break
        if end >= 0:
            break
    if end < 0:
        return None
    states = [(J, end_l)]
    for k in range(end, 0, -1):  # back to the start: a reachable predecessor, its move clear
        j, lane = states[-1]
        cand = [(j, lane)] + [
            (j - dj, lane - dl)
            for dj, dl, ok in moves
            if j - dj >= 0 and 0 <= lane - dl < nl and ok[j - dj, lane - dl]
        ]
        cand = [c for c in cand if R[k - 1, c[0], c[1]]]
        if index is not None and len(cand) > 1:
            frm = np.array([Q[c] for c in cand])
            to = np.repeat(Q[j, lane][None], len(cand), axis=0)
            fine = index.clear_steps(frm, to, k_start + k - 1)
            cand = [c for c, f in zip(cand, fine, strict=True) if f]
        if not cand:
            return None
        states.append(cand[0])
    states.reverse()
    pts = np.array([Q[c] for c in states] + [Q[J, end_l]] * stay)
    return _path(space, pts, k_start, cons)


def lane_reach(space: PlanningSpace) -> float:
    """How far either side of its way :func:`timed_with_waits` lets a robot step aside:
    :data:`LANE_SPARE` times the widest keep-out radius of the others (out of the way of a
    robot coming along it)."""
    return LANE_SPARE * max((d.radius for d in space.others), default=0.0)


def _normals(P: np.ndarray) -> np.ndarray:
    """Unit normals of the way at its points (central differences; a point repeated for a
    turn in place takes its neighbours')."""
    n = len(P)
    T = np.zeros_like(P)
    for j in range(n):
        a, b = max(j - 1, 0), min(j + 1, n - 1)
        while a > 0 and np.all(P[a] == P[j]):
            a -= 1
        while b < n - 1 and np.all(P[b] == P[j]):
            b += 1
        T[j] = P[b] - P[a]
    norm = np.hypot(T[:, 0], T[:, 1])
    norm[norm == 0.0] = 1.0
    T /= norm[:, None]
    return np.c_[-T[:, 1], T[:, 0]]


def _path(
    space: PlanningSpace, pts: np.ndarray, k_start: int, cons: Sequence[Constraint]
) -> Path | None:
    """The path of the positions ``pts`` at the steps from ``k_start``: runs of holds and of
    equal moves merged into edges, each checked as a tree edge is (free space, constraints,
    the others); None when one is not."""
    out: Path = []
    pa, ka = pts[0], k_start
    move = None  # the current edge's step: zero for a hold
    for t in range(1, len(pts)):
        q, pc = pts[t], pts[t - 1]
        d = q - pc
        if move is not None and np.abs(d - move).max() > 1e-9:
            kc = k_start + t - 1
            if not (space.edge_free(pa, pc) and edge_ok(space, cons, pa, ka, pc, kc)):
                return None
            out.append((pc.copy(), kc))
            pa, ka = pc, kc
        move = d
    kc = k_start + len(pts) - 1
    if kc > ka:
        pc = pts[-1]
        if not (space.edge_free(pa, pc) and edge_ok(space, cons, pa, ka, pc, kc)):
            return None
        out.append((pc.copy(), kc))
    return out


__all__ = [
    "LANES",
    "LANE_SPARE",
    "SPOT_DRAWS",
    "SPOT_TRIES",
    "WAIT_MAX",
    "lane_reach",
    "search_lanes",
    "timed_with_waits",
    "waiting_spot",
    "waiting_way",
    "way_points",
]
