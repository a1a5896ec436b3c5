"""Reachability in the free space: what no tree can change, seen before any tree grows.

- :func:`component`: the connected part of a free space that holds (or is nearest to) a point.
- :func:`unreachable`: a sub-task whose target lies in another connected component of the free
  space (obstacles grown by radius + margin, minus the regions that a ``G`` forbids over the
  whole window to the target), or further from the start than ``v_max`` times its window
  (straight, or a lower bound on the way through the free space, :mod:`.geodesic`).
  Either ends the plan of this decomposition at once (``Reason.UNREACHABLE``).  It is not a
  proof for the mission: the decomposition is of one strengthening, obstacles are grown by
  the margin too and walls may come from the strengthening; only :mod:`.certify`, on the
  original spec, makes a result ``infeasible``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from stlctl.decompose import Decomposition
from stlctl.planner.geodesic import DistanceField, distance_field
from stlctl.planner.space import PlanningSpace, RegionTable
from stlctl.planner.wording import apart
from stlctl.regions import PlanRegion
from stlctl.stl.fragment import Kind, SubTask

GEODESIC_FROM = 0.1  # the way through the free space is measured (~0.1 s) only for targets
# whose straight-line distance is at least this fraction of v_max x window


def component(free: BaseGeometry, p: np.ndarray) -> BaseGeometry:
    """The polygon of ``free`` containing ``p``, else the one nearest to it (empty if none)."""
    parts = [g for g in getattr(free, "geoms", [free]) if g.geom_type == "Polygon" and g.area > 0]
    if not parts:
        return Polygon()
    pt = shapely.points(p)
    return min(parts, key=lambda g: float(shapely.distance(g, pt)))


def first_deadline(st: SubTask) -> int:
    """The last step at which ``st``'s target can first be reached."""
    lo, hi = st.ati
    if st.kind in (Kind.F, Kind.U):
        return hi
    if st.kind == Kind.G:
        return lo
    assert st.I2 is not None
    if st.kind == Kind.FG:
        return st.I[1] + st.I2[0]
    return lo + (st.I2[1] - st.I2[0])  # G F: the first patrol window


@dataclass(frozen=True)
class Unreachable:
    """A sub-task that cannot be met, the local task holding it (0-based) and why."""

    subtask: SubTask
    task: int
    why: str


def _forbidding(
    subs: Sequence[SubTask], st: SubTask, late: int, table: RegionTable
) -> list[PlanRegion]:
    """R(phi) of every ``G`` holding over ``[0, late]``, and φ1 of ``st`` if an until."""
    out = [table.of(g) for g in subs if g.kind == Kind.G and g.I[0] == 0 and g.I[1] >= late]
    if st.kind == Kind.U and st.I[0] == 0:
        out.append(table.hold(st))
    return out


def unreachable(
    space: PlanningSpace, decomp: Decomposition, table: RegionTable
) -> Unreachable | None:
    """The first sub-task of ``decomp`` that no plan can meet from the start (see module)."""
    start = space.start_xy
    subs = decomp.subtasks
    cache: dict[tuple[str, ...], BaseGeometry] = {}
    fields: dict[tuple[str, ...], DistanceField | None] = {}

    def part(limits: list[PlanRegion]) -> BaseGeometry:
        key = tuple(sorted({g.label for g in limits}))
        if key not in cache:
            free = space.reach_free
            for g in limits:
                free = free.intersection(g.exact)
            cache[key] = component(free, start)
        return cache[key]

    for st in subs:
        late = first_deadline(st)
        limits = _forbidding(subs, st, late, table)
        target = table.of(st).exact
        for lim in ([], limits) if limits else ([],):
            inside = target.intersection(part(lim))
            if inside.is_empty or inside.area <= 0:
                why = (
                    "lies in another connected part of the planner's free space (obstacles "
                    "grown by radius + optimizer.margin) than the start"
                )
                if lim:
                    names = ", ".join(sorted({g.label for g in lim}))
                    why = (
                        f"is walled off from the start by G {names} (required until then in "
                        "the sub-tasks planned)"
                    )
                return Unreachable(st, _task_of(decomp, late), why)
        d = float(shapely.distance(inside, shapely.points(start)))
        reach = space.v_max * late * space.tau
        way = "from the start"
        if reach + 1e-9 >= d > GEODESIC_FROM * reach:  # the way round may be too long
            key = tuple(sorted({g.label for g in limits}))
            if key not in fields:
                fields[key] = distance_field(part(limits), start)
            field = fields[key]
            if field is not None and field.to(inside) > d:
                d, way = field.to(inside), "from the start through the free space (at least)"
        if d > reach + 1e-9 and late == 0:  # G[0,b] p with the robot outside p at t = 0
            why = (
                f"is {d:.2f} m from the start, but the robot must be inside it from t = 0 "
                "(start the window later, or move the start)"
            )
            return Unreachable(st, _task_of(decomp, late), why)
        if d > reach + 1e-9:
            far, near = apart(d, reach)
            why = f"is {far} m {way}, further than v_max x {late * space.tau:g} s = {near} m"
            if st.kind == Kind.G:
                why += f" (the robot must be inside it from t = {late * space.tau:g} s on)"
            return Unreachable(st, _task_of(decomp, late), why)
    return None


def _task_of(decomp: Decomposition, k: int) -> int:
    """The local task whose interval holds step ``k`` (the first one for ``k = 0``)."""
    for lt in decomp.local_tasks:
        if lt.interval[0] < k <= lt.interval[1]:
            return lt.index
    return 0


__all__ = ["Unreachable", "component", "first_deadline", "unreachable"]
