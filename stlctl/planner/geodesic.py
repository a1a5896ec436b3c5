"""Lower bounds on the length of a path in the free space (for what no tree can change).

A grid over the free space's bounds marks every cell whose centre is within ``h / sqrt 2`` of
the free space ("possibly free": a superset of the cells any free path crosses); octile
distances from the source cell are relaxed over the 8 neighbours until nothing changes (in
rounds of line sweeps, :func:`_relax`: within 1e-9 m of that fixed point, far inside the
``3 h`` below).  The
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


def _moves(
    ny: int, nx: int, h: float
) -> list[tuple[tuple[slice, slice], tuple[slice, slice], float]]:
    """(destination, source, cost) slices of the 8 neighbour moves on an ``ny x nx`` grid."""

    def cut(d: int, n: int) -> tuple[slice, slice]:
        return slice(max(d, 0), n + min(d, 0)), slice(max(-d, 0), n + min(-d, 0))

    out = []
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di or dj:
                (a, b), (c, d) = cut(di, ny), cut(dj, nx)
                out.append(((a, c), (b, d), h * math.hypot(di, dj)))
    return out


class _Lines:
    """The grid's straight lines (rows, columns, both diagonals) as padded flat indices, and
    what a sweep along them needs: a line sweep carries a distance along a run of free cells
    in one go (a segmented running minimum of ``d - s c``, ``s`` the position on the line, ``c``
    its move's cost; the runs kept apart by offsets of ``big`` per blocked cell), where one
    pass of the 8 neighbour moves carries it one cell.  The relaxation then takes about as
    many rounds as a shortest chain has bends, not cells."""

    def __init__(self, ok: np.ndarray, h: float) -> None:
        ny, nx = ok.shape
        n = ny * nx
        idx = np.arange(n).reshape(ny, nx)
        self.n = n
        self.sets: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
        okx = np.append(ok.ravel(), False)  # index n: a blocked sentinel (the padding)
        self.pos_max = 0.0
        self.runs = 1
        for lines, c in (
            (idx, h),
            (idx.T, h),
            (_diagonals(idx, n), h * math.sqrt(2.0)),
            (_diagonals(idx[:, ::-1], n), h * math.sqrt(2.0)),
        ):
            line_ok = okx[lines]
            pos = c * np.arange(lines.shape[1])
            fwd = np.cumsum(~line_ok, axis=1).astype(float)
            bwd = np.cumsum(~line_ok[:, ::-1], axis=1)[:, ::-1].astype(float)
            self.pos_max = max(self.pos_max, float(pos[-1]))
            self.runs = max(self.runs, int(fwd.max()) + 1)
            self.sets.append((lines, line_ok, pos, fwd, bwd))

    def sweep(self, ext: np.ndarray, tol: float) -> float:
        """Every line swept both ways, in place on ``ext`` (the distances, flat, then the
        sentinel's ``inf``); improvements below the offsets' rounding (``tol``, at least)
        are left out.  The tolerance used (the offsets' rounding bound) is returned."""
        fin = ext[np.isfinite(ext)]
        top = (float(fin.max()) if len(fin) else 0.0) + 2.0 * self.pos_max
        big = 2.0 ** math.ceil(math.log2(2.0 * top + 1.0))  # runs apart by more than any d
        tol = max(tol, 8.0 * big * self.runs * 2.0**-52)
        half = big / 2.0
        for lines, line_ok, pos, fwd, bwd in self.sets:
            v = ext[lines]
            a = v - pos - big * fwd
            np.minimum.accumulate(a, axis=1, out=a)
            a += pos + big * fwd
            b = (v + pos - big * bwd)[:, ::-1]
            np.minimum.accumulate(b, axis=1, out=b)
            b = b[:, ::-1] - pos + big * bwd
            best = np.minimum(a, b)
            best[(best >= half) | ~line_ok] = np.inf  # from another run of free cells: none
            better = best < v - tol
            ext[lines[better]] = best[better]
            ext[self.n] = np.inf
        return tol


def _diagonals(idx: np.ndarray, n: int) -> np.ndarray:
    """The diagonals (``i - j`` constant) of a 2-D index array, padded with ``n``."""
    ny, nx = idx.shape
    out = np.full((ny + nx - 1, min(ny, nx)), n)
    for k, off in enumerate(range(-(ny - 1), nx)):
        d = np.diagonal(idx, offset=off)
        out[k, : len(d)] = d
    return out


_LINES: OrderedDict[tuple[bytes, tuple[int, ...], float], _Lines] = OrderedDict()


def _lines_of(ok: np.ndarray, h: float) -> _Lines:
    """:class:`_Lines` of a grid, kept for the last few grids (every goal field of one map
    has the same grid)."""
    key = (ok.tobytes(), ok.shape, h)
    if key in _LINES:
        _LINES.move_to_end(key)
        return _LINES[key]
    out = _LINES[key] = _Lines(ok, h)
    while len(_LINES) > 8:
        _LINES.popitem(last=False)
    return out


def _relax(dist: np.ndarray, ok: np.ndarray, h: float, aim: np.ndarray | None = None) -> np.ndarray:
    """Octile distances over the cells ``ok`` from the finite cells of ``dist`` (the
    fixed point of the 8 neighbour moves, no move ending in a blocked cell, to within
    :data:`SLACK` of a cell): rounds of line sweeps (:class:`_Lines`) and one pass of the
    neighbour moves, until a round improves no cell by more than the sweeps' rounding.
    ``aim``: stop once every cell that changed is no nearer than ``aim``'s nearest (only the
    distances below that one are exact then)."""
    ny, nx = dist.shape
    ext = np.append(dist.ravel(), np.inf)
    d = ext[:-1].reshape(ny, nx)
    lines = _lines_of(ok, h)
    wall = np.where(ok, 0.0, np.inf)  # no move ends in a blocked cell
    moves = _moves(ny, nx, h)
    tol = 1e-12
    while True:
        before = d.copy()
        tol = lines.sweep(ext, tol)
        for dst, src, c in moves:
            np.minimum(d[dst], d[src] + (wall[dst] + c), out=d[dst])
        changed = d < before - tol
        if not changed.any():
            break
        if aim is not None and d[changed].min() >= d[aim].min():
            break  # the goal's nearest cell is final: nothing nearer changes any more
    return d.copy()


SLACK = 1e-6
"""A descent's step may rise by this much of a cell (the relaxation's rounding)."""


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
    shapely.prepare(free)  # often a fresh intersection: prepared, dwithin is several times faster
    x0, y0, x1, y1 = free.bounds
    h = max(MIN_CELL, max(x1 - x0, y1 - y0) / cells)
    nx, ny = math.ceil((x1 - x0) / h) + 1, math.ceil((y1 - y0) / h) + 1
    X, Y = np.meshgrid(x0 + h * np.arange(nx), y0 + h * np.arange(ny))
    if strict:
        ok = shapely.intersects_xy(free, X.ravel(), Y.ravel()).reshape(X.shape)
    else:
        centres = shapely.points(X.ravel(), Y.ravel())
        ok = shapely.dwithin(free, centres, h * 0.7072).reshape(X.shape)
    aim = None
    if goal is not None and not goal.is_empty:
        aim = shapely.intersects_xy(goal, X.ravel(), Y.ravel()).reshape(X.shape) & ok
        aim = aim if aim.any() else None
    dist = np.full(X.shape, np.inf)
    i = int(np.clip(round((source[1] - y0) / h), 0, ny - 1))
    j = int(np.clip(round((source[0] - x0) / h), 0, nx - 1))
    dist[i, j] = 0.0
    ok[i, j] = True
    out = DistanceField(x0, y0, h, _relax(dist, ok, h, aim))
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
    x0, y0, h, nx, ny = _grid(free, cells)
    X, Y = np.meshgrid(x0 + h * np.arange(nx), y0 + h * np.arange(ny))
    shapely.prepare(free)
    ok = shapely.intersects_xy(free, X.ravel(), Y.ravel()).reshape(X.shape)
    aim = shapely.intersects_xy(goal, X.ravel(), Y.ravel()).reshape(X.shape) & ok
    out: DistanceField | None = None
    if aim.any():
        out = DistanceField(x0, y0, h, _relax(np.where(aim, 0.0, np.inf), ok, h))
    _goal_fields[key] = out
    while len(_goal_fields) > GOAL_FIELDS:
        _goal_fields.popitem(last=False)
    return out


_NEIGHBOURS = [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj]


def descent(field: DistanceField, p: np.ndarray) -> list[tuple[int, int]] | None:
    """The cells ``(row, column)`` from ``p``'s cell down ``field`` (a :func:`goal_field`)
    to a cell of distance 0, each the next on a shortest octile chain; ``p``'s own cell
    first even when its centre is not free (then the chain leaves it for the best free
    neighbour).  None when ``p``'s cell reaches no goal cell."""
    dist, h = field.dist, field.h
    ny, nx = dist.shape
    i = int(np.clip(round((p[1] - field.y0) / h), 0, ny - 1))
    j = int(np.clip(round((p[0] - field.x0) / h), 0, nx - 1))
    chain = [(i, j)]
    here = float(dist[i, j])
    while here > 0.0:
        best = min(
            (
                (float(dist[i + di, j + dj]) + h * math.hypot(di, dj), i + di, j + dj)
                for di, dj in _NEIGHBOURS
                if 0 <= i + di < ny and 0 <= j + dj < nx
            ),
            default=None,
        )
        if best is None or not math.isfinite(best[0]) or len(chain) > nx * ny:
            return None
        if math.isfinite(here) and not best[0] <= here + SLACK * h:
            return None
        _, i, j = best
        here = float(dist[i, j])
        chain.append((i, j))
    return chain


__all__ = ["GOAL_FIELDS", "DistanceField", "descent", "distance_field", "goal_field"]


class Fields:
    """Distance fields over one free space, computed once per source point."""

    def __init__(self, free: BaseGeometry) -> None:
        self.free = free
        self._by: dict[tuple[float, float], DistanceField | None] = {}

    def source(self, p: np.ndarray) -> DistanceField | None:
        key = (round(float(p[0]), 6), round(float(p[1]), 6))
        if key not in self._by:
            self._by[key] = distance_field(self.free, p)
        return self._by[key]


__all__ += ["Fields"]
