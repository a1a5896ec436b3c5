"""The order of a disjunction's branches: lower bounds on the travel time through the free space.

A branch of ``F_I (ψ1 | ψ2)`` is strengthened to fragment sub-tasks (``F_I G_J x``, ``F_I x``,
``G_I x``, ``G_I F_J x``); each asks the robot to be in ``R(x)`` by a time (``I.b + J.a``,
``I.b``, ``I.a``, ``I.a + J.b``).  :class:`TravelOrder` gives a branch the sum over its
sub-tasks of a lower bound on the time to get there from the start, ``d / v_max`` with ``d``
the free-path lower bound of :mod:`.geodesic` (a partition between the start and a region
counts, the straight line does not), plus :data:`LATE_WEIGHT` times what that time exceeds
the deadline by.  The strengthenings try branches cheapest first
(:func:`stlctl.stl.strengthen.strengthenings`, ``prefer``); the rules know no geometry.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from shapely.geometry import Point

from stlctl.mission import Mission
from stlctl.planner.geodesic import DistanceField, distance_field
from stlctl.regions import region_of
from stlctl.stl.ast import Always, Eventually, Formula, is_state_formula

LATE_WEIGHT = 10.0
"""Cost per second by which a branch's lower-bound arrival misses its deadline: a branch that
cannot be on time even at ``v_max`` goes after every branch that can."""
UNREACHABLE = 1e9
"""The cost of a sub-task whose region the start's part of the free space does not reach."""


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


class TravelOrder:
    """``prefer`` for :func:`~stlctl.stl.strengthen.strengthenings` on one mission's map (the
    distance field from the start is computed on the first call, once)."""

    def __init__(self, mission: Mission) -> None:
        self.mission = mission
        self._field: DistanceField | None = None
        self._built = False
        self._times: dict[str, float] = {}

    def _distances(self) -> DistanceField | None:
        if not self._built:
            from stlctl.planner.space import planning_space

            space = planning_space(self.mission)
            self._field = distance_field(space.reach_free, np.asarray(space.start[:2], float))
            self._built = True
        return self._field

    def time_to(self, phi: Formula) -> float:
        """A lower bound (s) on the time from the start to ``R(phi)`` through the free space."""
        key = repr(phi)
        if key not in self._times:
            m = self.mission
            region = region_of(phi, dict(m.regions), m.workspace.geom)
            x, y = m.robot.start[:2]
            if region.is_empty:
                t = UNREACHABLE
            elif region.covers(Point(x, y)):
                t = 0.0
            else:
                field = self._distances()
                d = math.inf if field is None else field.to(region)
                t = d / m.robot.v_max if math.isfinite(d) else UNREACHABLE
            self._times[key] = t
        return self._times[key]

    def __call__(self, parts: Sequence[Formula]) -> float:
        cost = 0.0
        for f in parts:
            got = target(f)
            if got is None:
                continue
            phi, due = got
            t = self.time_to(phi)
            cost += t + LATE_WEIGHT * max(0.0, t - due)
        return cost


__all__ = ["LATE_WEIGHT", "UNREACHABLE", "TravelOrder", "target"]
