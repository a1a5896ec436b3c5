"""The order of visits within a local task (the ``select`` of Alg. 2, line 7).

Among targets whose windows allow any order, a short tour: nearest neighbour, then 2-opt (least
estimated lateness, then shortest), over straight-line travel (a lower bound on the time in
free space). A union target is visited at the piece that fits the tour best. The tour competes
with earliest-deadline-first and least-laxity-first orders on the estimated lateness (travel-
time estimates against windows), then on length.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import shapely

from stlctl.planner.space import PlanningSpace
from stlctl.regions import PlanRegion

TRAVEL_FACTOR = 1.25  # estimated path length / straight-line distance (shortcut, re-timed)
MAX_2OPT = 12  # visits beyond which 2-opt is skipped (nearest neighbour only)


@dataclass(frozen=True, eq=False)
class Visit:
    """A target to reach in ``[early, late]``, then ``stay`` steps spent there from step
    ``stay_from`` at the earliest (an ``F[a,b] G[c,d]`` stays from ``a + c``), and not left for
    good before step ``until`` (a held ``G``'s end, a patrol's last window).  A patrol
    (``period`` > 0, ``G F[0,e]`` with e = ``period``) may be left before ``until``: the robot
    comes back within ``period`` steps of each visit, so the visits after it are timed from
    when it leaves and each must leave time to return."""

    early: int
    late: int
    pieces: tuple[PlanRegion, ...]
    stay: int = 0
    until: int = 0
    stay_from: int = 0
    period: int = 0


def travel_steps(space: PlanningSpace, d: float) -> int:
    """Estimated steps to cover straight-line distance ``d`` at the planner's cap."""
    if d <= 0.0:
        return 0
    if not math.isfinite(d):
        return 10**9
    return math.ceil(TRAVEL_FACTOR * d / (space.v_cap * space.tau)) + space.dk


def _nearest(piece: PlanRegion, p: np.ndarray) -> tuple[float, np.ndarray]:
    """Distance from ``p`` to a piece and the piece's point nearest to ``p`` (``p`` itself
    when it lies in the piece, boundary included: GEOS's distance is then exactly 0)."""
    if piece.shrunk.is_empty:
        return math.inf, p
    line = shapely.shortest_line(piece.shrunk, shapely.points(p))
    q = shapely.get_coordinates(line)[0]
    d = float(np.hypot(*(q - p)))
    return (0.0, p) if d == 0.0 else (d, q)


Near = Callable[[PlanRegion, np.ndarray], tuple[float, np.ndarray]]


class _Near:
    """:func:`_nearest` for one :func:`tour` call, each (piece, point) computed once: the
    2-opt walks of a tour ask the same few hundred pairs tens of thousands of times
    (many-targets seed 1: 16,280 asks, 4 % of them distinct)."""

    def __init__(self) -> None:
        self._known: dict[tuple[int, float, float], tuple[PlanRegion, float, np.ndarray]] = {}

    def __call__(self, piece: PlanRegion, p: np.ndarray) -> tuple[float, np.ndarray]:
        key = (id(piece), float(p[0]), float(p[1]))
        hit = self._known.get(key)
        if hit is None:  # the piece is kept with its answer, so its id stays its own
            hit = (piece, *_nearest(piece, p))
            self._known[key] = hit
        return hit[1], hit[2]


def nearest_point(piece: PlanRegion, p: np.ndarray) -> tuple[float, np.ndarray]:
    """Distance from ``p`` to a region's shrunk set and its point nearest to ``p``."""
    return _nearest(piece, p)


def _walk(
    space: PlanningSpace,
    p: np.ndarray,
    now: int,
    visits: Sequence[Visit],
    order: Sequence[int],
    near: Near = _nearest,
    then: Sequence[tuple[PlanRegion, ...]] = (),
) -> tuple[float, int, list[PlanRegion]]:
    """Length, largest estimated lateness (steps past a deadline, 0 if none) and chosen pieces
    of visiting ``order`` from ``(p, now)``.

    Each union is entered at the piece minimising the way in plus the way on to the next
    visit's nearest piece; after the last visit, the way on to the furthest of ``then`` (the
    targets that come after the local task, each a union of pieces).  After a patrol
    (``period`` > 0) each later visit, up to the patrol's ``until``, is late by as much as
    getting back to the patrol misses ``period`` after its visit, unless a round trip from
    the patrol to it fits in ``period`` (the robot can go back in between: the patrol is
    visited again, by Alg. 2, until ``until``)."""
    length, t, late, chosen = 0.0, now, 0, []
    patrols: list[tuple[int, PlanRegion, int, int]] = []  # (back by, piece, until, period)
    for j, v in enumerate(order):
        nxt = visits[order[j + 1]] if j + 1 < len(order) else None
        best = (math.inf, visits[v].pieces[0])
        for piece in visits[v].pieces:
            d, q = near(piece, p)
            on = _way_on(near, q, nxt.pieces if nxt is not None else None, then)
            if d + on < best[0]:
                best = (d + on, piece)
        d, q = near(best[1], p)
        length += d
        t = max(t + travel_steps(space, d), visits[v].early)
        late = max(late, t - visits[v].late)
        arrived = t
        t = max(t, visits[v].stay_from) + visits[v].stay
        for back_by, piece, until, period in patrols:
            if t < until:  # still patrolling: back in time for its next window, or it could
                back = travel_steps(space, near(piece, q)[0])  # go back in between
                trip = 2 * back + visits[v].stay - period  # (a round trip fits a period)
                late = max(late, min(t + back - back_by, trip))
        if visits[v].period > 0:
            patrols.append((arrived + visits[v].period, best[1], visits[v].until, visits[v].period))
        else:
            t = max(t, visits[v].until)
        p = q
        chosen.append(best[1])
    return length, late, chosen


def _way_on(
    near: Near,
    q: np.ndarray,
    nxt: tuple[PlanRegion, ...] | None,
    then: Sequence[tuple[PlanRegion, ...]],
) -> float:
    """The straight way on from ``q``: to the next visit's nearest piece, or after the last
    visit to the furthest target of ``then`` (each at its nearest piece; 0 for none)."""
    if nxt is not None:
        return min(near(x, q)[0] for x in nxt)
    return max((min(near(x, q)[0] for x in pieces) for pieces in then), default=0.0)


def _two_opt(
    space: PlanningSpace,
    p: np.ndarray,
    now: int,
    visits: Sequence[Visit],
    order: list[int],
    near: Near = _nearest,
    then: Sequence[tuple[PlanRegion, ...]] = (),
) -> list[int]:
    """2-opt (reverse a stretch) and or-opt (move one visit) until neither improves the walk:
    less estimated lateness first, then shorter; moving a union visit lets it change to the
    piece that fits."""
    best = _walk(space, p, now, visits, order, near, then)[1::-1]
    improved = True
    while improved:
        improved = False
        n = len(order)
        moves = [order[:i] + order[i : j + 1][::-1] + order[j + 1 :] for i in range(n - 1)
                 for j in range(i + 1, n)]  # fmt: skip
        for i in range(n):
            rest = order[:i] + order[i + 1 :]
            moves.extend([*rest[:j], order[i], *rest[j:]] for j in range(n) if j != i)
        for cand in moves:
            late, length = _walk(space, p, now, visits, cand, near, then)[1::-1]
            c = (late, length)
            if c[0] < best[0] or (c[0] == best[0] and c[1] < best[1] - 1e-9):
                order, best, improved = cand, c, True
                break
    return order


def tour(
    space: PlanningSpace,
    p: np.ndarray,
    now: int,
    visits: Sequence[Visit],
    then: Sequence[tuple[PlanRegion, ...]] = (),
) -> list[tuple[int, PlanRegion]]:
    """A short order of ``visits`` from ``(p, now)`` as (visit index, piece) pairs; ``then``:
    the targets after them (the next local task's), which the last visit's piece heads for.

    Candidates: the 2-opt tour, earliest deadline first and least laxity first; the one with
    the smallest estimated lateness wins, the shortest among those that meet every window."""
    if not visits:
        return []
    near = _Near()
    left, order, q = set(range(len(visits))), [], p
    while left:  # nearest neighbour
        v = min(left, key=lambda i: (min(near(x, q)[0] for x in visits[i].pieces), i))
        order.append(v)
        left.discard(v)
        q = min((near(x, q) for x in visits[v].pieces), key=lambda r: r[0])[1]
    if len(order) <= MAX_2OPT:
        order = _two_opt(space, p, now, visits, order, near, then)
    pos = {v: i for i, v in enumerate(order)}
    edf = sorted(order, key=lambda i: (visits[i].late, pos[i]))

    def laxity(i: int) -> float:
        d = min(near(x, p)[0] for x in visits[i].pieces)
        return visits[i].late - travel_steps(space, d)

    llf = sorted(order, key=lambda i: (laxity(i), pos[i]))
    best: tuple[tuple[int, float], list[int], list[PlanRegion]] | None = None
    for cand in (order, edf, llf):
        length, late, pieces = _walk(space, p, now, visits, cand, near, then)
        if best is None or (late, length) < best[0]:
            best = ((late, length), cand, pieces)
    assert best is not None
    return list(zip(best[1], best[2], strict=True))


__all__ = ["TRAVEL_FACTOR", "Visit", "nearest_point", "tour", "travel_steps"]
