"""The order of visits within a local task (the ``select`` of Alg. 2, line 7).

Among targets whose windows allow any order, a short tour: nearest neighbour, then 2-opt, over
straight-line travel (a lower bound on the time in free space).  A union target is visited at
the piece that fits the tour best.  An order is kept only when the travel-time estimates meet
every window; else the earliest deadline first, else the least laxity (the caller's fallback).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely

from stlctl.planner.space import PlanningSpace
from stlctl.regions import PlanRegion

TRAVEL_FACTOR = 1.5  # estimated path length / straight-line distance, for deadlines
MAX_2OPT = 12  # visits beyond which 2-opt is skipped (nearest neighbour only)


@dataclass(frozen=True, eq=False)
class Visit:
    """A target to reach in ``[early, late]``, then ``stay`` steps spent there."""

    early: int
    late: int
    pieces: tuple[PlanRegion, ...]
    stay: int = 0


def travel_steps(space: PlanningSpace, d: float) -> int:
    """Estimated steps to cover straight-line distance ``d`` at the planner's cap."""
    if d <= 0.0:
        return 0
    if not math.isfinite(d):
        return 10**9
    return math.ceil(TRAVEL_FACTOR * d / (space.v_cap * space.tau)) + space.dk


def _nearest(piece: PlanRegion, p: np.ndarray) -> tuple[float, np.ndarray]:
    """Distance from ``p`` to a piece and the piece's point nearest to ``p``."""
    if piece.shrunk.is_empty:
        return math.inf, p
    if piece.contains(p)[0]:
        return 0.0, p
    line = shapely.shortest_line(piece.shrunk, shapely.points(p))
    q = np.asarray(line.coords[0])
    return float(np.hypot(*(q - p))), q


def _walk(
    space: PlanningSpace, p: np.ndarray, now: int, visits: Sequence[Visit], order: Sequence[int]
) -> tuple[float, bool, list[PlanRegion]]:
    """Length, window feasibility and chosen pieces of visiting ``order`` from ``(p, now)``.

    Each union is entered at the piece minimising the way in plus the way on to the next
    visit's nearest piece."""
    length, t, ok, chosen = 0.0, now, True, []
    for j, v in enumerate(order):
        nxt = visits[order[j + 1]] if j + 1 < len(order) else None
        best = (math.inf, p, visits[v].pieces[0])
        for piece in visits[v].pieces:
            d, q = _nearest(piece, p)
            on = 0.0 if nxt is None else min(_nearest(x, q)[0] for x in nxt.pieces)
            if d + on < best[0]:
                best = (d + on, q, piece)
        d, q = _nearest(best[2], p)
        length += d
        t = max(t + travel_steps(space, d), visits[v].early)
        ok = ok and t <= visits[v].late
        t += visits[v].stay
        p = q
        chosen.append(best[2])
    return length, ok, chosen


def _two_opt(
    space: PlanningSpace, p: np.ndarray, now: int, visits: Sequence[Visit], order: list[int]
) -> list[int]:
    best = _walk(space, p, now, visits, order)[0]
    improved = True
    while improved:
        improved = False
        for i in range(len(order) - 1):
            for j in range(i + 1, len(order)):
                cand = order[:i] + order[i : j + 1][::-1] + order[j + 1 :]
                c = _walk(space, p, now, visits, cand)[0]
                if c < best - 1e-9:
                    order, best, improved = cand, c, True
    return order


def tour(
    space: PlanningSpace, p: np.ndarray, now: int, visits: Sequence[Visit]
) -> list[tuple[int, PlanRegion]] | None:
    """A short order of ``visits`` from ``(p, now)`` that meets every window by the estimates,
    as (visit index, piece) pairs; None when neither the tour nor earliest-deadline-first
    meets them."""
    if not visits:
        return []
    left, order, q = set(range(len(visits))), [], p
    while left:  # nearest neighbour
        v = min(left, key=lambda i: (min(_nearest(x, q)[0] for x in visits[i].pieces), i))
        order.append(v)
        left.discard(v)
        q = min((_nearest(x, q) for x in visits[v].pieces), key=lambda r: r[0])[1]
    if len(order) <= MAX_2OPT:
        order = _two_opt(space, p, now, visits, order)
    pos = {v: i for i, v in enumerate(order)}
    edf = sorted(order, key=lambda i: (visits[i].late, pos[i]))
    for cand in (order, edf):
        _, ok, pieces = _walk(space, p, now, visits, cand)
        if ok:
            return list(zip(cand, pieces, strict=True))
    return None


__all__ = ["TRAVEL_FACTOR", "Visit", "tour", "travel_steps"]
