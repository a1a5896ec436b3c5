"""Lower bounds on the length of a path in the free space (for what no tree can change).

A grid over the free space's bounds marks every cell whose centre is within ``h / sqrt 2`` of
the free space ("possibly free": a superset of the cells any free path crosses); octile
distances from the source cell are relaxed over the 8 neighbours (by straight runs of 1, 2,
4, ... moves, :func:`_runs`) until nothing changes.  The
octile length of a cell chain is at most ``1.0824`` times the length of the path it follows,
up to a cell or two at the ends, so ``octile / 1.0824 - 3 h`` is a lower bound on any free path
— never more than the true shortest path, which is what an infeasibility claim needs.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

OCTILE = 1.0824  # max octile / Euclidean ratio (at 22.5 degrees)
CELLS = 120  # cells along the longer side of the bounds
MIN_CELL = 0.03  # m
EPS = 1e-12  # m, a change the relaxation counts (not a rounding of the same chain)


@dataclass(frozen=True, eq=False)
class DistanceField:
    """Lower bounds ``dist`` (m) from a source to the cell centres ``x0 + j h, y0 + i h``."""

    x0: float
    y0: float
    h: float
    dist: np.ndarray

    @cached_property
    def centres(self) -> np.ndarray:
        """Shapely points of the cells, row-major like ``dist`` (made on first use)."""
        ny, nx = self.dist.shape
        X, Y = np.meshgrid(self.x0 + self.h * np.arange(nx), self.y0 + self.h * np.arange(ny))
        return shapely.points(X.ravel(), Y.ravel())

    @cached_property
    def steps(self) -> tuple[np.ndarray, np.ndarray]:
        """Per cell, the least ``dist`` of a neighbour plus the move to it, and that neighbour
        (its row-major index; the first in row-major order on a tie), as :func:`descent`
        takes them, for all cells at once (flat arrays, made on first use)."""
        ny, nx = self.dist.shape
        padded = np.pad(self.dist, 1, constant_values=np.inf)
        cand = np.stack(
            [
                padded[1 + di : 1 + di + ny, 1 + dj : 1 + dj + nx] + self.h * math.hypot(di, dj)
                for di, dj in _NEIGHBOURS
            ]
        )
        k = np.argmin(cand, axis=0)  # the first least: row-major order of the neighbours
        best = np.take_along_axis(cand, k[None], axis=0)[0]
        off = np.array([di * nx + dj for di, dj in _NEIGHBOURS])
        return best.ravel(), off[k].ravel() + np.arange(ny * nx)

    def cell(self, p: np.ndarray) -> tuple[int, int]:
        """The row and column of the cell nearest ``p`` (clipped to the grid)."""
        ny, nx = self.dist.shape
        i = int(np.clip(round((p[1] - self.y0) / self.h), 0, ny - 1))
        j = int(np.clip(round((p[0] - self.x0) / self.h), 0, nx - 1))
        return i, j

    def to(self, region: BaseGeometry, *, lower: bool = True) -> float:
        """A lower bound on the free-path length from the source to ``region`` (inf: none);
        with ``lower=False`` the octile length itself, an estimate of the shortest path."""
        if region.is_empty:
            return math.inf
        reached = np.isfinite(self.dist.ravel())
        near = shapely.dwithin(region, self.centres[reached], self.h * 0.7072)
        d = self.dist.ravel()[reached][near]
        if len(d) == 0 or not np.isfinite(d).any():
            return math.inf
        if not lower:
            return float(d.min())
        return max(0.0, float(d.min()) / OCTILE - 3.0 * self.h)


Run = tuple[int, int, int, np.ndarray]
"""One move of the relaxation over the padded flat grid (:func:`_runs`): destinations
``flat[lo:hi]``, sources ``flat[lo - off:hi - off]``, the added cost at each destination."""


def _runs(ok: np.ndarray, h: float) -> list[Run]:
    """The relaxation's moves: for each of the 8 directions and each ``s = 1, 2, 4, ...``, a
    straight run of ``s`` neighbour moves, as (destination, source, added cost) with the cost
    ``s h |d|`` where the ``s`` cells the run enters are all ``ok`` and inf elsewhere.

    Applied in place in that order, one sweep carries a distance along a straight run of up
    to ``2 s_max - 1`` cells (not one), so the sweeps needed are about the turns of the
    longest shortest chain rather than its length in cells; the fixed point is the same
    (every run is a chain of single moves through ``ok`` cells, and single moves are runs).

    The moves are over the grid flattened row-major with one blocked column appended to each
    row (:func:`_padded`), so each is two contiguous slices of one flat array: a run that
    would leave the grid sideways enters that column and costs inf, and the slices' ends keep
    the rows' range.  The same moves, costs and order as over the 2-D grid (the same
    distances bit for bit), in a fraction of the time (strided 2-D slices were most of it)."""
    ny, nx = ok.shape
    w = nx + 1
    flat = _padded(ok, False)
    n = flat.size
    out: list[Run] = []
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if not (di or dj):
                continue
            o = di * w + dj
            run = flat.copy()  # run[p]: the s cells p, p - o, ..., p - (s-1) o are all ok
            s = 1
            while s < max(nx, ny):
                if abs(di) * s >= ny or abs(dj) * s >= nx:
                    break
                off = s * o
                lo, hi = max(off, 0), n + min(off, 0)
                cost = np.where(run[lo:hi], s * h * math.hypot(di, dj), np.inf)
                out.append((lo, hi, off, cost))
                nxt = np.zeros_like(run)  # run of 2s: this run, and the run of s before it
                nxt[lo:hi] = run[lo:hi] & run[lo - off : hi - off]
                run, s = nxt, 2 * s
    return out


def _padded(a: np.ndarray, fill: float | bool) -> np.ndarray:
    """``a`` (ny, nx) as a flat array of rows of ``nx + 1``, the last of each row ``fill``."""
    ny, nx = a.shape
    out = np.full((ny, nx + 1), fill, dtype=a.dtype)
    out[:, :nx] = a
    return out.ravel()


RUNS_KEPT = 4
"""Masks whose :func:`_runs` are kept (:func:`_cached_runs`), the least recently used dropped
first (each holds about 56 cost arrays of the grid's size)."""

_runs_kept: OrderedDict[tuple[bytes, tuple[int, ...], float], list[Run]] = OrderedDict()


def _cached_runs(ok: np.ndarray, h: float) -> list[Run]:
    """:func:`_runs` of ``ok`` and ``h``, made once per mask: the goal fields over one free
    space (one per target and depth, :func:`goal_field`) share the mask, and building the runs
    was a third of their relaxation (issue 22's door puzzle 1)."""
    key = (np.ascontiguousarray(ok, dtype=bool).tobytes(), ok.shape, float(h))
    if key in _runs_kept:
        _runs_kept.move_to_end(key)
        return _runs_kept[key]
    runs = _runs(ok, h)
    _runs_kept[key] = runs
    while len(_runs_kept) > RUNS_KEPT:
        _runs_kept.popitem(last=False)
    return runs


def _cut(d: int, n: int) -> tuple[slice, slice]:
    return slice(max(d, 0), n + min(d, 0)), slice(max(-d, 0), n + min(-d, 0))


def _relax(dist: np.ndarray, ok: np.ndarray, h: float, aim: np.ndarray | None = None) -> int:
    """Octile distances over the ``ok`` cells, relaxed in place from ``dist`` until nothing
    changes (:func:`_runs`); with ``aim``, until the nearest ``aim`` cell is final.  Returns
    the sweeps made."""
    runs = _cached_runs(ok, h)
    ny, nx = dist.shape
    flat = _padded(dist, np.inf)
    goal = None if aim is None else _padded(aim, False)
    tmp, before = np.empty_like(flat), np.empty_like(flat)
    sweeps = 0
    while True:
        sweeps += 1
        before[:] = flat
        for lo, hi, off, cost in runs:
            part = tmp[: hi - lo]
            np.add(flat[lo - off : hi - off], cost, out=part)
            np.minimum(flat[lo:hi], part, out=flat[lo:hi])
        changed = flat < before - EPS  # runs and chains of single moves differ in rounding
        if not changed.any():
            break
        if goal is not None and flat[changed].min() >= flat[goal].min():
            break  # the goal's nearest cell is final: nothing nearer changes any more
    dist[...] = flat.reshape(ny, nx + 1)[:, :nx]
    return sweeps


def distance_field(
    free: BaseGeometry,
    source: np.ndarray,
    cells: int = CELLS,
    *,
    strict: bool = False,
    goal: BaseGeometry | None = None,
) -> DistanceField | None:
    """Octile distances over the possibly-free cells from ``source`` (None: empty space);
    ``cells`` along the longer side.  ``strict``: over the cells whose centre is free (no
    longer a lower bound; a chain of such cells is a way, :mod:`stlctl.planner.direct`).
    ``goal``: relaxing stops once the nearest cell whose centre lies in it is final (every
    cell that changed is no nearer), so only the distances below that one are exact."""
    if free.is_empty:
        return None
    if strict:
        x0, y0, h, X, Y, ok = _strict_cells(free, shapely.to_wkb(free), int(cells))
    else:
        x0, y0, h, X, Y, ok, centres = _loose_cells(free, shapely.to_wkb(free), int(cells))
    ny, nx = X.shape
    ok = ok.copy()  # the source's own cell is made free below
    aim = None
    if goal is not None and not goal.is_empty:
        aim = shapely.intersects_xy(goal, X.ravel(), Y.ravel()).reshape(X.shape) & ok
        aim = aim if aim.any() else None
    dist = np.full(X.shape, np.inf)
    i = int(np.clip(round((source[1] - y0) / h), 0, ny - 1))
    j = int(np.clip(round((source[0] - x0) / h), 0, nx - 1))
    dist[i, j] = 0.0
    ok[i, j] = True
    _relax(dist, ok, h, aim)  # no move ends in a blocked cell
    out = DistanceField(x0, y0, h, dist)
    if not strict:
        out.__dict__["centres"] = centres  # made already (cached_property's slot)
    return out


def _grid(free: BaseGeometry, cells: int) -> tuple[float, float, float, int, int]:
    x0, y0, x1, y1 = free.bounds
    h = max(MIN_CELL, max(x1 - x0, y1 - y0) / cells)
    return x0, y0, h, math.ceil((x1 - x0) / h) + 1, math.ceil((y1 - y0) / h) + 1


GOAL_FIELDS = 64
"""Goal fields kept (:func:`goal_field`), the least recently used dropped first."""

_goal_fields: OrderedDict[tuple[bytes, bytes, int], DistanceField | None] = OrderedDict()


def goal_field(free: BaseGeometry, goal: BaseGeometry, cells: int = CELLS) -> DistanceField | None:
    """Octile distances to ``goal`` over the cells whose centre is free (``strict`` as in
    :func:`distance_field`): 0 on every free cell whose centre lies in ``goal``, relaxed over
    the 8 neighbours; None for an empty space or a goal on no free cell centre.

    Computed once per map and goal and shared (issue 23: a team's robots head for the same
    goals over the same free space): the cache is keyed by the geometries' WKB, so equal
    spaces built for different robots share their fields."""
    if free.is_empty or goal.is_empty:
        return None
    key = (shapely.to_wkb(free), shapely.to_wkb(goal), int(cells))
    if key in _goal_fields:
        _goal_fields.move_to_end(key)
        return _goal_fields[key]
    x0, y0, h, X, Y, ok = _strict_cells(free, key[0], int(cells))
    aim = shapely.intersects_xy(goal, X.ravel(), Y.ravel()).reshape(X.shape) & ok
    out: DistanceField | None = None
    if aim.any():
        dist = np.where(aim, 0.0, np.inf)
        _relax(dist, ok, h)
        out = DistanceField(x0, y0, h, dist)
    _goal_fields[key] = out
    while len(_goal_fields) > GOAL_FIELDS:
        _goal_fields.popitem(last=False)
    return out


_strict_kept: OrderedDict[
    tuple[bytes, int], tuple[float, float, float, np.ndarray, np.ndarray, np.ndarray]
] = OrderedDict()


def _strict_cells(
    free: BaseGeometry, wkb: bytes, cells: int
) -> tuple[float, float, float, np.ndarray, np.ndarray, np.ndarray]:
    """The grid over ``free`` (WKB ``wkb``): origin, cell, centres' coordinates and the mask
    of centres in ``free``; once per space, shared by its goal fields (read-only)."""
    key = (wkb, cells)
    if key in _strict_kept:
        _strict_kept.move_to_end(key)
        return _strict_kept[key]
    x0, y0, h, nx, ny = _grid(free, cells)
    X, Y = np.meshgrid(x0 + h * np.arange(nx), y0 + h * np.arange(ny))
    shapely.prepare(free)
    ok = shapely.intersects_xy(free, X.ravel(), Y.ravel()).reshape(X.shape)
    for a in (X, Y, ok):
        a.flags.writeable = False
    _strict_kept[key] = made = (x0, y0, h, X, Y, ok)
    while len(_strict_kept) > RUNS_KEPT:
        _strict_kept.popitem(last=False)
    return made


_loose_kept: OrderedDict[
    tuple[bytes, int],
    tuple[float, float, float, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
] = OrderedDict()


def _loose_cells(
    free: BaseGeometry, wkb: bytes, cells: int
) -> tuple[float, float, float, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The grid over ``free`` (WKB ``wkb``): origin, cell, centres' coordinates, the mask of
    possibly-free cells (centre within ``h / sqrt 2`` of ``free``) and the centres as shapely
    points; once per space (read-only), shared by its source and region fields (the points
    and the mask were half of a field's time: Sun et al.'s rover made 16 over two spaces)."""
    key = (wkb, cells)
    if key in _loose_kept:
        _loose_kept.move_to_end(key)
        return _loose_kept[key]
    x0, y0, h, nx, ny = _grid(free, cells)
    X, Y = np.meshgrid(x0 + h * np.arange(nx), y0 + h * np.arange(ny))
    shapely.prepare(free)  # often a fresh intersection: prepared, dwithin is several times faster
    centres = shapely.points(X.ravel(), Y.ravel())
    ok = shapely.dwithin(free, centres, h * 0.7072).reshape(X.shape)
    for a in (X, Y, ok, centres):
        a.flags.writeable = False
    _loose_kept[key] = made = (x0, y0, h, X, Y, ok, centres)
    while len(_loose_kept) > RUNS_KEPT:
        _loose_kept.popitem(last=False)
    return made


_NEIGHBOURS = [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj]


def descent(field: DistanceField, p: np.ndarray) -> list[tuple[int, int]] | None:
    """The cells ``(row, column)`` from ``p``'s cell down ``field`` (a :func:`goal_field`)
    to a cell of distance 0, each the next on a shortest octile chain; ``p``'s own cell
    first even when its centre is not free (then the chain leaves it for the best free
    neighbour).  None when ``p``'s cell reaches no goal cell."""
    dist = field.dist
    ny, nx = dist.shape
    i, j = field.cell(p)
    chain = [(i, j)]
    here = float(dist[i, j])
    if here <= 0.0:
        return chain
    best, nxt = field.steps
    flat, c = dist.ravel(), i * nx + j
    while here > 0.0:
        b = best.item(c)
        if not math.isfinite(b) or len(chain) > nx * ny:
            return None
        if math.isfinite(here) and not b <= here + 1e-9:
            return None
        c = nxt.item(c)
        here = flat.item(c)
        chain.append(divmod(c, nx))
    return chain


__all__ = ["GOAL_FIELDS", "DistanceField", "descent", "distance_field", "goal_field"]


class Fields:
    """Distance fields over one free space, computed once per source point, and once per
    target region (:meth:`way`)."""

    def __init__(self, free: BaseGeometry) -> None:
        self.free = free
        self._by: dict[tuple[float, float], DistanceField | None] = {}
        self._to: dict[bytes, tuple[DistanceField, np.ndarray] | None] = {}
        self._wkb = shapely.to_wkb(free)

    def source(self, p: np.ndarray) -> DistanceField | None:
        key = (round(float(p[0]), 6), round(float(p[1]), 6))
        if key not in self._by:
            self._by[key] = distance_field(self.free, p)
        return self._by[key]

    def way(self, p: np.ndarray, region: BaseGeometry, *, lower: bool = False) -> float:
        """``source(p).to(region, lower=lower)`` (the octile estimate of the shortest free way
        from ``p`` to ``region``, or with ``lower`` the lower bound on it; inf: none), read off
        one field per region instead of one per point: the possibly-free cells' graph is
        undirected, so the octile distance from ``p``'s cell to the cells near ``region`` is
        the distance from those cells to ``p``'s cell.  Falls back to :meth:`source` where
        ``p``'s cell is not possibly free (the source field counts it as free).  A plan's ends
        are many, its targets few.  0 for an empty free space (nothing to measure in)."""
        if self.free.is_empty:
            return 0.0
        if region.is_empty:
            return math.inf
        key = shapely.to_wkb(region)
        if key not in self._to:
            self._to[key] = self._region_field(region)
        made = self._to[key]
        if made is None:
            return math.inf
        field, ok = made
        i, j = field.cell(p)
        if not ok[i, j]:
            src = self.source(p)
            return math.inf if src is None else src.to(region, lower=lower)
        d = float(field.dist[i, j])
        if not lower or not math.isfinite(d):
            return d
        return max(0.0, d / OCTILE - 3.0 * field.h)  # as DistanceField.to

    def _region_field(self, region: BaseGeometry) -> tuple[DistanceField, np.ndarray] | None:
        return region_field(self.free, region)


BOUND_CELLS = CELLS // 2
"""Cells along the longer side of :func:`lower_bound`'s grid: a coarser grid's possibly-free
cells are a superset too, so its bound holds, ``3 h`` weaker, at a quarter of the cells."""


REGION_FIELDS = 32
"""Region fields kept (:func:`region_field`), the least recently used dropped first."""

_region_fields: OrderedDict[tuple[bytes, bytes, int], tuple[DistanceField, np.ndarray] | None] = (
    OrderedDict()
)


def region_field(
    free: BaseGeometry, region: BaseGeometry, cells: int = CELLS
) -> tuple[DistanceField, np.ndarray] | None:
    """Octile distances over the possibly-free cells of ``free`` (as :func:`distance_field`)
    to the possibly-free cells within ``h / sqrt 2`` of ``region`` (as
    :meth:`DistanceField.to`), and the possibly-free mask; None when no such cell is.  Once
    per space and region (keyed by their WKB), shared by every :class:`Fields` and
    :func:`lower_bound`."""
    key = (shapely.to_wkb(free), shapely.to_wkb(region), int(cells))
    if key in _region_fields:
        _region_fields.move_to_end(key)
        return _region_fields[key]
    x0, y0, h, X, _, ok, centres = _loose_cells(free, key[0], int(cells))
    aim = shapely.dwithin(region, centres, h * 0.7072).reshape(X.shape) & ok
    made: tuple[DistanceField, np.ndarray] | None = None
    if aim.any():
        dist = np.where(aim, 0.0, np.inf)
        _relax(dist, ok, h)
        out = DistanceField(x0, y0, h, dist)
        out.__dict__["centres"] = centres
        ok.flags.writeable = False
        made = (out, ok)
    _region_fields[key] = made
    while len(_region_fields) > REGION_FIELDS:
        _region_fields.popitem(last=False)
    return made


def lower_bound(free: BaseGeometry, p: np.ndarray, region: BaseGeometry) -> float:
    """A lower bound (m) on the length of every path from ``p`` to ``region`` inside
    ``free``: the octile distance from ``p``'s cell to the cells near ``region``
    (:func:`region_field` on a grid of :data:`BOUND_CELLS`) over ``OCTILE``, less ``3 h``
    (the module's bound); 0 where ``p``'s cell is not possibly free (no bound read there),
    inf where no possibly-free cell is near ``region`` or none reaches ``p``'s."""
    if free.is_empty or region.is_empty:
        return math.inf
    made = region_field(free, region, BOUND_CELLS)
    if made is None:
        return math.inf
    field, ok = made
    i, j = field.cell(p)
    if not ok[i, j]:
        return 0.0
    return max(0.0, float(field.dist[i, j]) / OCTILE - 3.0 * field.h)


__all__ += ["BOUND_CELLS", "REGION_FIELDS", "Fields", "lower_bound", "region_field"]
