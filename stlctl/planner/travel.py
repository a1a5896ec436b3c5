"""The order of a disjunction's branches: lower bounds on the travel time through the free space.

A branch of ``F_I (ψ1 | ψ2)`` is strengthened to fragment sub-tasks (``F_I G_J x``, ``F_I x``,
``G_I x``, ``G_I F_J x``); each asks the robot to be in ``R(x)`` by a time (``I.b + J.a``,
``I.b``, ``I.a``, ``I.a + J.b``).  :class:`TravelOrder` gives a branch the sum over its
sub-tasks of a lower bound on the time to get there, ``d / v_max`` with ``d`` the free-path
lower bound of :mod:`.geodesic` (a partition between the start and a region counts, the
straight line does not), plus :data:`LATE_WEIGHT` times what that time exceeds the deadline
by.  "There" is from the start, or from where the previous sub-task ends: the region of the
spec's top-level reach conjunct (``F_I x``, ``F_I G_J x``) with the latest deadline at or
before the sub-task's window opens, with the time until that deadline taken off.  For a
reach (``F``) the way on from its region to the region of the earliest reach conjunct due
after it is added, so that a branch on the way wins.  The
strengthenings try branches cheapest first (:func:`stlctl.stl.strengthen.strengthenings`,
``prefer``); the rules know no geometry.

:meth:`TravelOrder.visit_order` orders plain visits that share a window (the free visits a
patrols' cycle spreads over its cycles, :func:`stlctl.stl.schedule.patrols.spread`): the open
tour through their regions, from where the robot may be when the window opens, that is
shortest by the same free-space lower bounds (every order for up to :data:`EXACT_TOUR`
visits, else nearest neighbour then or-opt).  Written order, which the spread used before,
sent Sun et al.'s rover from one corner of the room to the far side of a partition and back.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from shapely.geometry import Point
from shapely.geometry.base import BaseGeometry

from stlctl.mission import Mission
from stlctl.planner.geodesic import Fields
from stlctl.regions import region_of
from stlctl.stl.ast import Always, Eventually, Formula, is_state_formula
from stlctl.stl.fragment import conjuncts

LATE_WEIGHT = 10.0
"""Cost per second by which a branch's lower-bound arrival misses its deadline: a branch that
cannot be on time even at ``v_max`` goes after every branch that can."""
UNREACHABLE = 1e9
"""The cost of a sub-task whose region the start's part of the free space does not reach."""
EXACT_TOUR = 7
"""Visits up to which :meth:`TravelOrder.visit_order` tries every order (7! = 5040 tours)."""


def target(f: Formula) -> tuple[Formula, float] | None:
    """The region formula a fragment sub-task needs the robot in, and by when (s); ``None``
    for a form without one (an until, say)."""
    match f:
        case _ if is_state_formula(f):
            return f, 0.0
        case Eventually(interval=i, child=Always(interval=j, child=x)) if is_state_formula(x):
            return x, i.b + j.a
        case Eventually(interval=i, child=x) if is_state_formula(x):
            return x, i.b
        case Always(interval=i, child=Eventually(interval=j, child=x)) if is_state_formula(x):
            return x, i.a + j.b
        case Always(interval=i, child=x) if is_state_formula(x):
            return x, i.a
    return None


def opens(f: Formula) -> float:
    """When a fragment sub-task's window opens (s): ``I.a`` of its outer operator."""
    return f.interval.a if isinstance(f, Eventually | Always) else 0.0


class TravelOrder:
    """``prefer`` for :func:`~stlctl.stl.strengthen.strengthenings` on one mission's map
    (distance fields computed on first use, once per target region)."""

    def __init__(self, mission: Mission) -> None:
        self.mission = mission
        self._space: Any = None
        self._fields: Fields | None = None
        self._times: dict[tuple[str, tuple[float, float]], float] = {}
        self._anchors: list[tuple[float, Formula]] | None = None
        self._orders: dict[tuple[tuple[str, ...], float], list[int]] = {}

    def _free(self) -> BaseGeometry:
        if self._space is None:
            from stlctl.planner.space import planning_space

            self._space = planning_space(self.mission)
        return self._space.reach_free

    def _ways(self) -> Fields:
        """The free space's fields, one per target region (:meth:`Fields.way`: the sources
        are many, the regions few)."""
        if self._fields is None:
            self._fields = Fields(self._free())
        return self._fields

    def _region(self, phi: Formula) -> BaseGeometry:
        m = self.mission
        return region_of(phi, dict(m.regions), m.workspace.geom)

    def meets(self, phi: Formula) -> bool:
        """Whether ``R(phi)`` is non-empty (for the strengthenings' contradiction test)."""
        return not self._region(phi).is_empty

    def anchors(self) -> list[tuple[float, Formula]]:
        """``(deadline, x)`` of the spec's top-level reach conjuncts ``F_I x``, ``F_I G_J x``."""
        if self._anchors is None:
            out = []
            for c in conjuncts(self.mission.formula):
                got = target(c) if isinstance(c, Eventually) else None
                if got is not None and got[1] > 0.0:
                    out.append((got[1], got[0]))
            self._anchors = out
        return self._anchors

    def point_in(self, phi: Formula) -> tuple[float, float] | None:
        """A point of ``R(phi)`` in the free space (``None``: there is none)."""
        region = self._region(phi).intersection(self._free())
        if region.is_empty:
            return None
        p = region.representative_point()
        return round(p.x, 6), round(p.y, 6)

    def onward(self, goal: Formula, due: float) -> float:
        """A lower bound (s) on the way on from ``R(goal)`` to the region of the spec's
        earliest other reach conjunct due after ``due`` (0 without one), plus
        :data:`LATE_WEIGHT` times the lateness against that deadline."""
        after = [(d, x) for d, x in self.anchors() if d > due and repr(x) != repr(goal)]
        if not after:
            return 0.0
        nxt_due, nxt = min(after, key=lambda a: a[0])
        src = self.point_in(goal)
        if src is None:
            return 0.0
        t = self.time_to(nxt, src)
        return t + LATE_WEIGHT * max(0.0, t - (nxt_due - due))

    def source(self, f: Formula, goal: Formula) -> tuple[tuple[float, float], float]:
        """Where the robot may be when ``f``'s window opens (a point) and since when (s): the
        start at 0, or a point of the region of the latest other reach conjunct due by then."""
        before = [
            (due, x) for due, x in self.anchors() if due <= opens(f) and repr(x) != repr(goal)
        ]
        x0, y0 = self.mission.robot.start[:2]
        if before:
            due, phi = max(before, key=lambda a: a[0])
            p = self.point_in(phi)
            if p is not None:
                return p, due
        return (float(x0), float(y0)), 0.0

    def time_to(self, phi: Formula, src: tuple[float, float] | None = None) -> float:
        """A lower bound (s) on the time from ``src`` (default the start) to ``R(phi)``
        through the free space."""
        if src is None:
            src = (float(self.mission.robot.start[0]), float(self.mission.robot.start[1]))
        key = (repr(phi), src)
        if key not in self._times:
            region = self._region(phi)
            if region.is_empty:
                t = UNREACHABLE
            elif region.covers(Point(*src)):
                t = 0.0
            elif self._free().is_empty:
                t = UNREACHABLE
            else:
                d = self._ways().way(np.asarray(src, float), region, lower=True)
                t = d / self.mission.robot.v_max if math.isfinite(d) else UNREACHABLE
            self._times[key] = t
        return self._times[key]

    def _at(self, since: float, skip: Sequence[Formula]) -> tuple[float, float]:
        """Where the robot may be at ``since`` (s): the start at 0, else a point of the region
        of the latest reach conjunct due by then that is not one of ``skip``."""
        names = {repr(x) for x in skip}
        before = [(d, x) for d, x in self.anchors() if d <= since and repr(x) not in names]
        if since > 0.0 and before:
            p = self.point_in(max(before, key=lambda a: a[0])[1])
            if p is not None:
                return p
        x0, y0 = self.mission.robot.start[:2]
        return float(x0), float(y0)

    def visit_order(self, phis: Sequence[Formula], since: float) -> list[int]:
        """The order of visits to ``R(φ_j)`` from where the robot may be at ``since`` (s):
        the open tour of least lower-bound travel time (:meth:`time_to` from the start point,
        then from a point of each region to the next); ties and unreachable legs keep the
        written order (the stable choice)."""
        n = len(phis)
        if n < 2:
            return list(range(n))
        key = (tuple(repr(phi) for phi in phis), since)
        if key not in self._orders:
            self._orders[key] = self._tour(phis, since)
        return list(self._orders[key])

    def _tour(self, phis: Sequence[Formula], since: float) -> list[int]:
        n = len(phis)
        start = self._at(since, phis)
        points = [self.point_in(phi) for phi in phis]
        legs = np.array(  # row n: from the start; row i: from a point of R(φ_i)
            [
                [UNREACHABLE if src is None else self.time_to(phi, src) for phi in phis]
                for src in [*points, start]
            ]
        )

        def length(order: Sequence[int]) -> float:
            return float(legs[[n, *order[:-1]], list(order)].sum())

        if n <= EXACT_TOUR:
            return list(min(itertools.permutations(range(n)), key=length))
        order: list[int] = []
        left = list(range(n))
        while left:  # nearest neighbour, then move single visits while that shortens
            j = min(left, key=lambda k: legs[order[-1] if order else n, k])
            order.append(j)
            left.remove(j)
        best, improved = length(order), True
        while improved:
            improved = False
            for i, j in itertools.permutations(range(n), 2):
                rest = order[:i] + order[i + 1 :]
                cand = [*rest[:j], order[i], *rest[j:]]
                c = length(cand)
                if c < best - 1e-9:
                    order, best, improved = cand, c, True
                    break
        return order

    def __call__(self, parts: Sequence[Formula]) -> float:
        cost = 0.0
        for f in parts:
            got = target(f)
            if got is None:
                continue
            phi, due = got
            src, since = self.source(f, phi)
            t = self.time_to(phi, src)
            cost += t + LATE_WEIGHT * max(0.0, t - (due - since))
            if isinstance(f, Eventually):
                cost += self.onward(phi, due)
        return cost


__all__ = ["EXACT_TOUR", "LATE_WEIGHT", "UNREACHABLE", "TravelOrder", "opens", "target"]
