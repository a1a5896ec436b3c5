"""A space-time grid search on the reservation table (teams, issue 23): the earliest way
into a target among other robots' timed plans, waiting and stepping aside wherever needed,
where a space-time RRT behind 20 or more robots fails (Cover-32: every round of prioritised
planning ended with a robot whose trees found no way into g0 past the others).

The free space is cut into square cells of side ``h = v_cap * tau / sqrt(2)`` (a diagonal
move between neighbouring cell centres is one step at the cap).  ``R[j]`` is the set of cells
the robot can be at, at step ``k_start + j``: each step it holds or moves to one of the eight
neighbours (a 3x3 dilation of ``R[j]``), kept where the cell centre lies in the free space,
meets the constraints standing at that step and is clear of every other robot's disc at that
step (the reservation table: per step, the cells within a disc's radius of its position).  A
robot moving at most ``h * sqrt(2)`` and a disc at most ``w_d`` per step that are ``R + pad``
apart at both ends of a step stay ``R`` apart between them when ``pad`` is
``sqrt(R^2 + (w/2)^2) - R``, ``w`` their summed motion (the closest point of the relative
motion is within ``w / 2`` of an end), so the cells are blocked that much wider.  The robot
leaves its start (not a cell centre) for the cells within a step's reach of it, each move
checked exactly; it may hold there first.  The first step at which ``R`` meets the target
(within the window) gives the path, traced back (straight on where it can), merged into edges
and each edge checked exactly as a tree edge is (:func:`~stlctl.planner.waiting._path`).

A search to a spot (:func:`grid_spot`) ends at one given step instead, in the cell of the
target that stays clear longest after it (a robot waiting there is not run over soon after).
Every run is a handful of boolean array operations per step (a 5 m area: ~14,000 cells).
"""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from stlctl.planner.reserve import SpaceTimeIndex
from stlctl.planner.rrt import Constraint, Path, shortcut
from stlctl.planner.space import PlanningSpace
from stlctl.regions import PlanRegion

MAX_CELLS = 60_000
"""Grids of more cells than this are not searched (a tree then): a large map at a fine step."""

ROOM = 0.05
"""m: the search keeps this much more than the required distance from the others' plans (as
:data:`~stlctl.planner.waiting.ROOM_OTHERS`: the optimiser's trajectories leave their plans)."""

CACHE = 8
"""Grids, reservation tables and region masks kept (the most recent ones)."""

LEAVE_TRIES = 8
"""Cells of the target first reached that are tested for a way on (:meth:`PlanningSpace.
can_leave`) before the search goes on to the next step."""


class _Lru(OrderedDict[Any, Any]):
    """A small cache keyed by object identities; the objects are kept alive with the value,
    so an id is not reused while its entry exists."""

    def get_or(self, key: Any, make: Any) -> Any:
        if key in self:
            self.move_to_end(key)
            return self[key][1]
        value = make()
        self[key] = (key, value)
        while len(self) > CACHE:
            self.popitem(last=False)
        return value


_GRIDS = _Lru()
_TABLES = _Lru()
_MASKS = _Lru()


@dataclass(frozen=True, eq=False)
class Grid:
    """Cell centres ``x0 + h * ix``, ``y0 + h * iy`` over the free space's bounds; ``free``
    (ny, nx): centre in the free space."""

    x0: float
    y0: float
    h: float
    nx: int
    ny: int
    free: np.ndarray

    def centre(self, iy: int, ix: int) -> np.ndarray:
        return np.array([self.x0 + self.h * ix, self.y0 + self.h * iy])

    def mask(self, geom: Any) -> np.ndarray:
        """Cells whose centre lies in ``geom`` (ny, nx)."""
        xs = self.x0 + self.h * np.arange(self.nx)
        ys = self.y0 + self.h * np.arange(self.ny)
        X, Y = np.meshgrid(xs, ys)
        return shapely.intersects_xy(geom, X.ravel(), Y.ravel()).reshape(self.ny, self.nx)


def grid_of(space: PlanningSpace) -> Grid | None:
    """The grid of ``space``'s free space at its cap (cached); None when too large."""
    h = space.v_cap * space.tau / math.sqrt(2.0)
    free = space.free

    def make() -> Grid | None:
        if free.is_empty or h <= 0:
            return None
        xmin, ymin, xmax, ymax = free.bounds
        nx = math.floor((xmax - xmin) / h) + 1
        ny = math.floor((ymax - ymin) / h) + 1
        if nx * ny > MAX_CELLS:
            return None
        g = Grid(xmin, ymin, h, nx, ny, np.zeros((ny, nx), dtype=bool))
        return Grid(xmin, ymin, h, nx, ny, g.mask(free))

    return _GRIDS.get_or((free, round(h, 12)), make)


def region_mask(grid: Grid, region: PlanRegion) -> np.ndarray:
    """Free cells whose centre lies in the region (shrunk by the margin), cached."""
    return _MASKS.get_or((grid, region.shrunk), lambda: grid.mask(region.shrunk) & grid.free)


class Reservations:
    """Per step, the cells another robot's plan takes (its disc grown by :data:`ROOM` and
    the pad between steps), computed when first asked for."""

    def __init__(self, grid: Grid, space: PlanningSpace) -> None:
        self.grid = grid
        discs = space.others
        self.index = SpaceTimeIndex([d.positions for d in discs], [d.radius + ROOM for d in discs])
        P = self.index.P  # (m, n, 2), NaN where a disc is absent
        self.n = self.index.n
        if self.index.m and self.n > 1:
            moved = np.hypot(*np.moveaxis(np.diff(P, axis=1), -1, 0))  # (m, n - 1)
            w_disc = np.nan_to_num(np.nanmax(np.where(np.isnan(moved), -1.0, moved), axis=1))
        else:
            w_disc = np.zeros(self.index.m)
        w = np.maximum(w_disc, 0.0) + grid.h * math.sqrt(2.0)
        r = self.index.r
        self.reach = np.sqrt(r**2 + (w / 2.0) ** 2) + 1e-6  # (m,) blocked within this
        span = math.ceil(float(self.reach.max(initial=0.0)) / grid.h) + 1
        oy, ox = np.mgrid[-span : span + 1, -span : span + 1]
        self.oy, self.ox = oy.ravel(), ox.ravel()
        self.steps: dict[int, np.ndarray] = {}

    def blocked(self, k: int) -> np.ndarray:
        """Cells (ny, nx) within a disc's reach at step ``k`` (after the plans: their ends)."""
        k = min(max(k, 0), self.n - 1)
        if k in self.steps:
            return self.steps[k]
        g = self.grid
        out = np.zeros(g.ny * g.nx, dtype=bool)
        if self.index.m:
            px, py = self.index.Px[:, k], self.index.Py[:, k]
            ok = ~(np.isnan(px) | np.isnan(py))
            px, py, reach = px[ok], py[ok], self.reach[ok]
            cx = np.rint((px - g.x0) / g.h).astype(np.int64)
            cy = np.rint((py - g.y0) / g.h).astype(np.int64)
            ix = cx[:, None] + self.ox[None]
            iy = cy[:, None] + self.oy[None]
            dx = g.x0 + g.h * ix - px[:, None]
            dy = g.y0 + g.h * iy - py[:, None]
            hit = (dx * dx + dy * dy < (reach**2)[:, None]) & (ix >= 0) & (ix < g.nx)
            hit &= (iy >= 0) & (iy < g.ny)
            out[(iy[hit] * g.nx + ix[hit])] = True
        mask = out.reshape(g.ny, g.nx)
        self.steps[k] = mask
        return mask


def reservations(space: PlanningSpace, grid: Grid) -> Reservations:
    """The others' reservations on ``grid`` (cached per set of plans and grid)."""
    return _TABLES.get_or((space.others, grid), lambda: Reservations(grid, space))


def _dilate(cur: np.ndarray) -> np.ndarray:
    """Cells at most one cell (8-neighbourhood) from a cell of ``cur``, and those of it."""
    d = cur.copy()
    d[1:] |= cur[:-1]
    d[:-1] |= cur[1:]
    e = d.copy()
    e[:, 1:] |= d[:, :-1]
    e[:, :-1] |= d[:, 1:]
    return e


_MOVES = [(dy, dx) for dy in (-1, 0, 1) for dx in (-1, 0, 1) if dy or dx]


class _Search:
    """The time-expanded search from ``(p_start, k_start)`` (see the module doc)."""

    def __init__(
        self,
        space: PlanningSpace,
        grid: Grid,
        p_start: np.ndarray,
        k_start: int,
        cons: Sequence[Constraint],
    ) -> None:
        self.space, self.g = space, grid
        self.res = reservations(space, grid)
        self.p0 = np.asarray(p_start, dtype=float)
        self.k0 = k_start
        self.cons = cons
        self.cmask = [region_mask(grid, c.region) for c in cons]
        g, vk = grid, space.v_cap * space.tau
        cx, cy = (self.p0[0] - g.x0) / g.h, (self.p0[1] - g.y0) / g.h
        span = math.ceil(vk / g.h) + 1
        iy, ix = np.mgrid[
            math.floor(cy) - span : math.floor(cy) + span + 2,
            math.floor(cx) - span : math.floor(cx) + span + 2,
        ]
        iy, ix = iy.ravel(), ix.ravel()
        inside = (ix >= 0) & (ix < g.nx) & (iy >= 0) & (iy < g.ny)
        iy, ix = iy[inside], ix[inside]
        pts = np.c_[g.x0 + g.h * ix, g.y0 + g.h * iy]
        d = np.hypot(pts[:, 0] - self.p0[0], pts[:, 1] - self.p0[1])
        near = (d <= vk * (1 + 1e-9)) & g.free[iy, ix]
        self.entry_iy, self.entry_ix, self.entry_pts = iy[near], ix[near], pts[near]
        self.entry_d = d[near]
        self.R: list[np.ndarray] = [np.zeros((g.ny, g.nx), dtype=bool)]
        self.E: list[np.ndarray] = [np.zeros(0, dtype=np.int64)]  # entries from the start
        self.at_start = [True]

    def allowed(self, k: int) -> np.ndarray:
        """Cells the robot may be at, at step ``k``."""
        ok = self.g.free & ~self.res.blocked(k)
        for c, m in zip(self.cons, self.cmask, strict=True):
            if c.lo <= k <= c.hi:
                ok = ok & m
        return ok

    def _start_ok(self, pts: np.ndarray, k: int) -> np.ndarray:
        """Which one-step moves from the start to ``pts`` over ``k -> k + 1`` are clear."""
        ok = self.res.index.clear_steps(np.repeat(self.p0[None], len(pts), axis=0), pts, k)
        for c in self.cons:
            if c.lo <= k + 1 <= c.hi:
                ok &= np.asarray(c.region.contains(pts), dtype=bool)
        return ok

    def step(self) -> bool:
        """Extend ``R`` by one step; False when nothing can be reached any more."""
        j = len(self.R) - 1
        k = self.k0 + j
        nxt = _dilate(self.R[j]) & self.allowed(k + 1)
        entered = np.zeros(0, dtype=np.int64)
        if self.at_start[j] and len(self.entry_pts):
            reach = np.array(
                [self.space.start_reach(self.p0, q - self.p0, k + 1) for q in self.entry_pts]
            )
            sel = np.flatnonzero(self.entry_d <= reach + 1e-12)
            if len(sel):
                ok = self._start_ok(self.entry_pts[sel], k)
                sel = sel[ok]
                sel = sel[self.allowed(k + 1)[self.entry_iy[sel], self.entry_ix[sel]]]
                nxt[self.entry_iy[sel], self.entry_ix[sel]] = True
                entered = sel
        hold = self.at_start[j] and bool(self._start_ok(self.p0[None], k)[0])
        self.R.append(nxt)
        self.E.append(entered)
        self.at_start.append(hold)
        return bool(hold or nxt.any())

    def trace(self, j_end: int, iy: int, ix: int, prefer_hold: bool) -> np.ndarray:
        """Positions at the steps ``k0..k0 + j_end`` of a way to cell ``(iy, ix)`` at
        ``j_end``: back through ``R`` (straight on where it can; with ``prefer_hold``,
        holding where it can: early there, then waiting)."""
        cells = [(iy, ix)]
        move = (0, 0)
        j = j_end
        while j > 0:
            cy, cx = cells[-1]
            ent = self.E[j]
            from_start = bool(len(ent)) and bool(
                np.any((self.entry_iy[ent] == cy) & (self.entry_ix[ent] == cx))
            )
            if from_start and self.at_start[j - 1] and not prefer_hold:
                break
            order = [(0, 0), move] if prefer_hold else [move, (0, 0)]
            order += sorted(_MOVES, key=lambda m: -(m[0] * move[0] + m[1] * move[1]))
            prev = self.R[j - 1]
            for dy, dx in order:
                py, px = cy - dy, cx - dx
                if 0 <= py < self.g.ny and 0 <= px < self.g.nx and prev[py, px]:
                    cells.append((py, px))
                    move = (dy, dx)
                    break
            else:
                assert from_start  # every cell of R[j] came from R[j - 1] or the start
                break
            j -= 1
        cells.reverse()
        pts = [self.g.centre(cy, cx) for cy, cx in cells]
        return np.array([self.p0] * j + pts)


def _usable(space: PlanningSpace, target: PlanRegion, k_start: int, k_late: int) -> bool:
    return not (
        space.turn_radius > 0.0
        or space.turned_paths
        or target.sampler is None
        or k_late <= k_start
        or not space.others
    )


def grid_way(
    space: PlanningSpace,
    p_start: np.ndarray,
    k_start: int,
    target: PlanRegion,
    k_early: int,
    k_late: int,
    cons: Sequence[Constraint],
) -> Path | None:
    """The earliest way from ``(p_start, k_start)`` into ``target`` at a step of ``[k_early,
    k_late]`` among the other robots' plans on the space-time grid, as
    :func:`~stlctl.planner.rrt.gen_tree` returns paths (the vertices after the root); None when
    there is none on the grid by ``k_late`` (or the space is not one it searches: a car, a
    robot that turns before every edge, no other robots)."""
    from stlctl.planner.waiting import _path

    if not _usable(space, target, k_start, k_late):
        return None
    grid = grid_of(space)
    if grid is None:
        return None
    goal = region_mask(grid, target)
    if not goal.any():
        return None
    s = _Search(space, grid, p_start, k_start, cons)
    for j in range(k_late - k_start):
        if not s.step():
            return None
        k = k_start + j + 1
        if k < k_early:
            continue
        hit = s.R[-1] & goal
        if not hit.any():
            continue
        iys, ixs = np.nonzero(hit)
        for i in range(min(LEAVE_TRIES, len(iys))):
            q = grid.centre(int(iys[i]), int(ixs[i]))
            if not space.can_leave(q, k):
                continue
            pts = s.trace(j + 1, int(iys[i]), int(ixs[i]), prefer_hold=False)
            path = _path(space, pts, k_start, cons)
            if path is not None:
                return _smoothed(space, p_start, k_start, path, cons)
    return None


def grid_spot(
    space: PlanningSpace,
    p_start: np.ndarray,
    k_start: int,
    spot: PlanRegion,
    k_hold: int,
    cons: Sequence[Constraint],
) -> Path | None:
    """A way from ``(p_start, k_start)`` to a cell of ``spot`` at step ``k_hold`` among the
    other robots' plans (held there as soon as it is there and the others let it): of the
    cells reachable then, the one that stays clear longest after ``k_hold`` (to the end of
    the others' plans), nearest the start among those; None when none is reachable."""
    from stlctl.planner.waiting import _path

    if not _usable(space, spot, k_start, k_hold):
        return None
    grid = grid_of(space)
    if grid is None:
        return None
    goal = region_mask(grid, spot)
    if not goal.any():
        return None
    s = _Search(space, grid, p_start, k_start, cons)
    for _ in range(k_hold - k_start):
        if not s.step():
            return None
    alive = s.R[-1] & goal
    if not alive.any():
        return None
    for k in range(k_hold + 1, max(k_hold + 1, s.res.n)):
        nxt = alive & s.allowed(k)
        if not nxt.any():
            break
        alive = nxt
    iys, ixs = np.nonzero(alive)
    d = np.hypot(grid.x0 + grid.h * ixs - p_start[0], grid.y0 + grid.h * iys - p_start[1])
    best = int(np.argmin(d))
    pts = s.trace(k_hold - k_start, int(iys[best]), int(ixs[best]), prefer_hold=True)
    path = _path(space, pts, k_start, cons)
    if path is None:
        return None
    held = len(path) > 1 and np.array_equal(path[-1][0], path[-2][0])
    if not held:
        return _smoothed(space, p_start, k_start, path, cons)
    return [*_smoothed(space, p_start, k_start, path[:-1], cons), path[-1]]


def _smoothed(
    space: PlanningSpace, p_start: np.ndarray, k_start: int, path: Path, cons: Sequence[Constraint]
) -> Path:
    """The grid's path shortcut as a tree's is (:func:`~stlctl.planner.rrt.shortcut`: its
    vertices' times kept, each shortcut checked exactly): fewer and gentler corners than the
    cells' 45-degree moves, for the optimiser to follow."""
    if len(path) < 2:
        return path
    return shortcut(space, (np.asarray(p_start, dtype=float), k_start), path, cons)


__all__ = ["MAX_CELLS", "ROOM", "Grid", "Reservations", "grid_of", "grid_spot", "grid_way"]
