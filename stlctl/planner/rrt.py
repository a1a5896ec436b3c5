"""GenTree (§3.2): a goal-biased space-time RRT, and shortcutting of its paths.

Time is in integer steps of ``tau``: vertices ``q = (p, k)`` sit on the sampling grid, so Con
(linear interpolation at ``tau``) reproduces every vertex exactly.

- ``Sample``: ``p`` uniform in the target region with probability δ_tar, else uniform in free
  space; ``k`` uniform in ``(k_start, k_late]``.
- ``Nearest``: the vertex closest in space among those earlier than the sample.
- ``Steer``: at most Δh in space and δt in time, and never faster than the planner's speed cap
  (``docs/design.md``, decision 2); a short edge takes the fewest steps the cap allows rather
  than the whole δt (the paper's ``min(t_near + δt, t_samp)`` wastes time a tight window
  lacks); the edge must lie in free space as a segment, and every
  grid sample on it must satisfy the constraints active at its time (a region to avoid is a
  space-time obstacle).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from stlctl.deadline import Deadline
from stlctl.planner.space import PlanningSpace
from stlctl.regions import PlanRegion

Path = list[tuple[np.ndarray, int]]

SLOW_SHARE = 0.5
"""Share of edges that keep the sampled time (not the fastest) when other robots' plans are
moving obstacles (teams); never used for one robot."""

SPACE_TIME_SHARE = 0.5
"""Share of Nearest calls among other robots' plans (teams) that weigh the time gap too
(space + v_cap * gap): a vertex that waited aside is then chosen over an earlier, blocked one
nearer in space; never used for one robot."""

FALLBACK_SEARCH = 0.5
"""Iterations (times the tree budget) a tree goes on looking for a path that leaves time to
turn (:func:`turned`) after its first one that does not, before it returns that one."""

CREEP = 0.1
"""Share of a blocked edge a waiting vertex still moves (teams): ties in space would make
Nearest pick the earlier, blocked vertex."""


STALL_AFTER = 400
"""Iterations after which a tree among other robots' plans (teams) that grew fewer than one
vertex per :data:`STALL_RATIO` iterations gives up: the robot is boxed in, and the budget
is better spent on a new attempt (a tree that grows normally adds one most iterations)."""

STALL_RATIO = 20


@dataclass(frozen=True)
class Constraint:
    """Positions at steps ``lo..hi`` must lie in ``region`` (an active G, or an until's φ1)."""

    lo: int
    hi: int
    region: PlanRegion


def points_ok(cons: Sequence[Constraint], p0: np.ndarray, k0: int, p1: np.ndarray, k1: int) -> bool:
    """Grid samples on the edge ``(p0, k0) -> (p1, k1)`` (times in (k0, k1]) meet ``cons``."""
    for c in cons:
        a, b = max(c.lo, k0 + 1), min(c.hi, k1)
        if a > b:
            continue
        s = (np.arange(a, b + 1) - k0) / (k1 - k0)
        pts = p0 + s[:, None] * (p1 - p0)
        if not c.region.contains(pts).all():
            return False
    return True


def edge_ok(
    space: PlanningSpace,
    cons: Sequence[Constraint],
    p0: np.ndarray,
    k0: int,
    p1: np.ndarray,
    k1: int,
) -> bool:
    """:func:`points_ok`, and clear of other robots' timed plans (teams; free when none)."""
    return points_ok(cons, p0, k0, p1, k1) and (
        not space.others or space.clear_of_others(p0, k0, p1, k1)
    )


class _Tree:
    """Vertices ``P`` (positions), ``Kt`` (steps) and parents, preallocated."""

    def __init__(self, root: np.ndarray, k_root: int, cap: int) -> None:
        self.P = np.empty((cap, 2))
        self.Kt = np.empty(cap, dtype=np.int64)
        self.parent = np.empty(cap, dtype=np.int64)
        self.P[0], self.Kt[0], self.parent[0] = root, k_root, -1
        self.n = 1
        self.cap = cap

    def add(self, p: np.ndarray, k: int, parent: int) -> int:
        self.P[self.n], self.Kt[self.n], self.parent[self.n] = p, k, parent
        self.n += 1
        return self.n - 1

    def nearest(self, ps: np.ndarray, ks: int, time_weight: float = 0.0) -> tuple[int, float]:
        """Nearest vertex in space among those earlier than ``ks`` (index, squared distance);
        with ``time_weight`` (m per step) the cost is distance + time_weight * (ks - k)."""
        d2 = ((self.P[: self.n] - ps) ** 2).sum(axis=1)
        d2[self.Kt[: self.n] >= ks] = np.inf
        cost = d2 if not time_weight else np.sqrt(d2) + time_weight * (ks - self.Kt[: self.n])
        i = int(np.argmin(cost))
        return i, float(d2[i])

    def path_to(self, j: int) -> Path:
        out: Path = []
        while j > 0:
            out.append((self.P[j].copy(), int(self.Kt[j])))
            j = int(self.parent[j])
        out.reverse()
        return out


def gen_tree(
    space: PlanningSpace,
    p_start: np.ndarray,
    k_start: int,
    target: PlanRegion,
    k_early: int,
    k_late: int,
    cons: Sequence[Constraint],
    rng: np.random.Generator,
    deadline: Deadline,
    *,
    best_effort: bool = False,
    came_from: np.ndarray | None = None,
) -> Path | None:
    """GenTree: grow a goal-biased space-time RRT from ``(p_start, k_start)`` until a vertex is
    in ``target`` at a step in ``[k_early, k_late]`` (arriving early and holding is allowed).

    Returns the path's vertices after the root, or None when the budget or the deadline runs
    out.  With ``best_effort`` the budget is a quarter and, when no vertex reaches the target,
    the path to the vertex closest to it that can hold until ``k_late`` is returned instead.
    ``came_from``: the point before ``p_start`` (for the turn there, :func:`retime`).  When
    edges steer turns (:attr:`PlanningSpace.steer_turns`) a path is :func:`turned`; one that
    then misses the window is kept only as the answer when no other reaches the target.
    """
    if k_late <= k_start or target.sampler is None:
        return None
    if not space.can_leave(p_start, k_start):  # teams: another robot runs it down here
        return None
    budget = space.tree_budget // 4 if best_effort else space.tree_budget
    tree = _Tree(p_start, k_start, budget + 1)
    best_d, best_i = (target.distance(p_start), 0) if best_effort else (np.inf, -1)
    heading = space.root_heading(p_start, came_from)

    fallback: Path | None = None  # a path that turns faster than the robot, if no other
    # ... never for a best-effort tree whose edges steer turns: it only heads for the next
    # target, and the prefix that leaves time to turn (:func:`turned`) is as good a start,
    # where the unturned path was a plan IPOPT could not follow (wide seed 179: the three
    # lookaheads of four local tasks cut 32-173 degree corners at 0.58 rad/s; two plans
    # found infeasible, the third ran out of time)
    unturned = best_effort and space.turned_paths

    def finish(j: int, hold_to: int, turns: bool = True) -> Path | None:
        out = shortcut(space, (p_start, k_start), tree.path_to(j), cons)
        if turns and space.turned_paths:  # re-timed with a turn before each edge, or None
            return turned(space, (p_start, k_start), out, cons, heading, k_early, k_late,
                          best_effort)  # fmt: skip
        fast = retime(space, (p_start, k_start), out, cons, came_from)
        p_end, arrive = fast[-1]
        new_hold = k_late if best_effort else max(arrive, k_early)
        if arrive < out[-1][1] and edge_ok(space, cons, p_end, arrive, p_end, new_hold):
            out, hold_to = fast, new_hold
        if hold_to > out[-1][1]:
            out.append((out[-1][0].copy(), hold_to))
        return out

    stop_at = budget * 4
    for it in range(budget * 4):
        if tree.n >= tree.cap or it >= stop_at:
            break
        if it % 64 == 0 and deadline.expired():
            break
        new = _extend(space, tree, target, k_start, k_late, cons, rng)
        if new is None:
            if space.others and it >= STALL_AFTER and tree.n * STALL_RATIO < it:
                break  # teams: boxed in by other robots, the tree hardly grows
            continue
        p_new, k_new = tree.P[new], int(tree.Kt[new])
        if target.contains(p_new)[0]:
            hold_to = max(k_new, k_early)
            if (
                hold_to <= k_late
                and edge_ok(space, cons, p_new, k_new, p_new, hold_to)
                and space.can_leave(p_new, hold_to)  # teams: no dead end for the next tree
            ):
                found = finish(new, hold_to)
                if found is not None:
                    return found
                if fallback is None and not unturned:  # kept in case no path leaves time
                    fallback = finish(new, hold_to, turns=False)  # to turn, which is looked
                    stop_at = it + FALLBACK_SEARCH * budget  # for a while more
        elif best_effort:
            d = target.distance(p_new)
            if d < best_d and edge_ok(space, cons, p_new, k_new, p_new, k_late):
                best_d, best_i = d, new
    if best_i > 0:
        found = finish(best_i, k_late)
        return found if found or unturned else finish(best_i, k_late, turns=False)
    return fallback


def _extend(
    space: PlanningSpace,
    tree: _Tree,
    target: PlanRegion,
    k_start: int,
    k_late: int,
    cons: Sequence[Constraint],
    rng: np.random.Generator,
) -> int | None:
    """One Sample / Nearest / Steer step; the new vertex's index, or None."""
    assert target.sampler is not None
    if rng.random() < space.goal_bias:
        ps = target.sampler.sample(rng)[0]
    else:
        ps = space.free_sampler.sample(rng)[0]
    ks = int(rng.integers(k_start + 1, k_late + 1))
    timed = bool(space.others) and rng.random() < SPACE_TIME_SHARE
    i, d2 = tree.nearest(ps, ks, space.v_cap * space.tau if timed else 0.0)
    if not math.isfinite(d2):
        return None
    pn, kn = tree.P[i], int(tree.Kt[i])
    k_new = kn + min(space.dk, ks - kn)
    # an edge of one step may cover what the cap allows in it, even where Δh is shorter
    reach = min(max(space.step, space.v_cap * space.tau), space.v_cap * (k_new - kn) * space.tau)
    reach = min(reach, space.start_reach(pn, ps - pn, k_new))
    if reach <= 0.0:
        return None
    dist = math.sqrt(d2)
    p_new = ps if dist <= reach else pn + (ps - pn) * (reach / dist)
    # arrive as early as the cap allows: a short edge does not spend the whole δt
    length = min(dist, reach)
    k_fast = kn + max(1, math.ceil(length / (space.v_cap * space.tau) - 1e-9))
    # among other robots' plans (teams) half the edges keep the slower time: waiting for
    # another robot to pass needs slow edges
    slow = bool(space.others) and rng.random() < SLOW_SHARE
    if not slow and k_fast < k_new and length <= space.start_reach(pn, ps - pn, k_fast):
        k_new = k_fast
    if not space.edge_free(pn, p_new):
        return None
    if not edge_ok(space, cons, pn, kn, p_new, k_new):
        if not space.others or not points_ok(cons, pn, kn, p_new, k_new):
            return None
        # blocked by another robot (teams): wait, creeping a little towards the sample, until
        # the sample's time, else half of it, else one δt
        p_new = pn + CREEP * (p_new - pn)
        for k_wait in (ks, kn + (ks - kn) // 2, kn + min(space.dk, ks - kn)):
            if k_wait > kn and edge_ok(space, cons, pn, kn, p_new, k_wait):
                k_new = k_wait
                break
        else:
            return None
    return tree.add(p_new, k_new, i)


def shortcut(
    space: PlanningSpace, root: tuple[np.ndarray, int], path: Path, cons: Sequence[Constraint]
) -> Path:
    """Greedy shortcutting of a tree path, keeping the vertices' times.

    A direct edge between two vertices of a path is never faster than the path between them
    (triangle inequality), so only free space and the active constraints need checking.
    """
    pts = [root, *path]
    out: Path = []
    i = 0
    while i < len(pts) - 1:
        j = len(pts) - 1
        while j > i + 1:
            (pa, ka), (pb, kb) = pts[i], pts[j]
            if (
                space.edge_free(pa, pb)
                and edge_ok(space, cons, pa, ka, pb, kb)
                and math.dist(pa, pb) <= space.start_reach(pa, pb - pa, kb)
            ):
                break
            j -= 1
        out.append(pts[j])
        i = j
    return out


def turned(
    space: PlanningSpace,
    root: tuple[np.ndarray, int],
    path: Path,
    cons: Sequence[Constraint],
    heading: float,
    k_early: int,
    k_late: int,
    best_effort: bool = False,
) -> Path | None:
    """``path`` re-timed for a robot that must turn towards each edge before it drives it
    (:attr:`PlanningSpace.steer_turns`): at each vertex it holds while turning in place at
    ω_max from the heading it arrived with (``heading`` at the root, NaN: none needed), then
    drives the edge at the cap; a vertex where that breaks a constraint is left when the
    tree's path left it, if that is later.  Then it holds to ``k_early`` (``k_late`` with
    ``best_effort``).  None when the path arrives after ``k_late`` or no timing holds: the
    tree's own edges may turn faster than the robot can.  With ``best_effort`` (a tree that
    only heads for a target) the path is cut instead where ``k_late`` finds it: on the edge
    it is driving then (:func:`_part_edge`), else after the last vertex it reaches by
    ``k_late`` that can hold there until then (None when that is the root)."""
    out: Path = []
    pa, ka = root
    h = heading
    k_prev = ka  # the tree's time of the vertex before
    cuts: list[int] = []  # best effort: len(out) after each vertex reached by k_late
    for pb, kb in path:
        d = math.dist(pa, pb)
        move_k = 0  # steps of driving the edge (after its turn)
        if d == 0.0:  # a wait of the tree's path (teams): to its time, at least one step
            k = max(kb, ka + 1)
            if not edge_ok(space, cons, pa, ka, pb, k):
                return _cut(space, cons, out, cuts, k_late) if best_effort else None
        else:
            move = max(1, math.ceil(d / (space.v_cap * space.tau) - 1e-9))
            at_start = not out and pa[0] == space.start[0] and pa[1] == space.start[1]
            turn = space.path_corner_steps(h, pb - pa, at_start)
            for s in dict.fromkeys((ka + turn, max(ka + turn, k_prev, kb - move))):
                if (s == ka or edge_ok(space, cons, pa, ka, pa, s)) and edge_ok(
                    space, cons, pa, s, pb, s + move
                ):
                    break
            else:
                return _cut(space, cons, out, cuts, k_late) if best_effort else None
            if s > ka and not (best_effort and s + move > k_late):
                out.append((pa.copy(), s))
            k, move_k = s + move, move
            h = math.atan2(pb[1] - pa[1], pb[0] - pa[0])
        if best_effort and k > k_late:
            part = _part_edge(space, cons, pa, ka, pb, k - move_k, k, k_late)
            return out + part if part else _cut(space, cons, out, cuts, k_late)
        out.append((pb, k))
        cuts.append(len(out))
        pa, ka, k_prev = pb, k, kb
    if ka > k_late:
        return None
    hold_to = k_late if best_effort else max(ka, k_early)
    if hold_to > ka:
        if not edge_ok(space, cons, pa, ka, pa, hold_to):
            return None
        out.append((pa.copy(), hold_to))
    return out


def _part_edge(
    space: PlanningSpace,
    cons: Sequence[Constraint],
    pa: np.ndarray,
    ka: int,
    pb: np.ndarray,
    s: int,
    k: int,
    k_late: int,
) -> Path | None:
    """The part of the edge ``pa -> pb`` (held at ``pa`` from ``ka`` to ``s`` to turn, then
    driven from ``s`` to ``k``) that ``k_late`` leaves time for, held there: the hold, then
    the point the drive reaches at ``k_late`` (a part of a free segment is free); None when
    the turn takes all the time, or the part breaks a constraint.  A best-effort path whose
    one long edge misses its end by a turn otherwise stood still (wide seed 562: 2.3 m in
    10.5 s at 0.25 m/s after a 3.7-s turn)."""
    if s >= k_late or k <= k_late:
        return None
    pm = pa + (pb - pa) * ((k_late - s) / (k - s))
    if s > ka and not edge_ok(space, cons, pa, ka, pa, s):
        return None
    if not edge_ok(space, cons, pa, s, pm, k_late):
        return None
    return ([(pa.copy(), s)] if s > ka else []) + [(pm, k_late)]


def _cut(
    space: PlanningSpace, cons: Sequence[Constraint], out: Path, cuts: list[int], k_late: int
) -> Path | None:
    """The longest prefix ``out[:n]`` (``n`` in ``cuts``) whose last vertex can hold until
    ``k_late``, held there; None when there is none."""
    for n in reversed(cuts):
        p, k = out[n - 1]
        if k <= k_late and edge_ok(space, cons, p, k, p, k_late):
            return out[:n] + ([(p.copy(), k_late)] if k_late > k else [])
    return None


def retime(
    space: PlanningSpace,
    root: tuple[np.ndarray, int],
    path: Path,
    cons: Sequence[Constraint],
    came_from: np.ndarray | None = None,
) -> Path:
    """The same vertices, each reached as early as the speed cap allows (never later than
    before) where the constraints still hold: a tree path spends δt on many edges, and
    shortcutting keeps those times.  With ``space.turn_time`` an edge first holds at its
    corner as long as turning there takes (what time allows; ``came_from`` is the point before
    the root), so that the plan is one a unicycle can follow by stopping and turning."""
    out: Path = []
    pa, ka = root
    prev = came_from
    for pb, kb in path:
        d = math.dist(pa, pb)
        move = max(1, math.ceil(d / (space.v_cap * space.tau) - 1e-9))
        k = ka + move
        hold = min(space.turn_steps(prev, pa, pb), max(0, kb - k)) if d > 0 else 0
        turn_ok = hold and edge_ok(space, cons, pa, ka, pa, ka + hold)
        if turn_ok and edge_ok(space, cons, pa, ka + hold, pb, k + hold):
            out.append((pa.copy(), ka + hold))
            ka, k = ka + hold, k + hold
        if (
            k >= kb
            or d > space.start_reach(pa, pb - pa, k)
            or not edge_ok(space, cons, pa, ka, pb, k)
        ):
            k = kb
            if not edge_ok(space, cons, pa, ka, pb, kb):
                return path  # the original times are the only ones known to hold
        out.append((pb, k))
        if d > 0:
            prev = pa
        pa, ka = pb, k
    return out


__all__ = [
    "Constraint",
    "Path",
    "edge_ok",
    "gen_tree",
    "points_ok",
    "retime",
    "shortcut",
    "turned",
]
