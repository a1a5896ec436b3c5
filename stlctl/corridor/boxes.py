"""SafeCor box growth (Park et al. 2020 Alg. 1, Li et al. 2021 Alg. 2) for §3.3's cells.

:class:`Blocked` is the closed set a cell must not touch, its parts kept in a shapely
STRtree so that every test looks only at the parts near the box being grown (a map of
hundreds of walls costs what the few walls around the path cost).  :func:`grow_box` grows a
free box one side at a time until what it meets, a limit or its size stops each side.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

GAP = 1e-7  # a stopped side keeps this distance from what stopped it
SEED = 1e-7  # half-width given to a segment's (possibly flat) bounding box
INSIDE_TOL = 1e-9  # "p lies in the cell" for the reuse test of Alg. 3
IDENTITY = np.eye(2)


class Blocked:
    """A closed set a cell must not touch: the union of ``geoms`` (which may overlap), each
    part prepared and indexed by its bounding box."""

    def __init__(self, *geoms: BaseGeometry | None) -> None:
        parts = [
            p
            for g in geoms
            if g is not None and not g.is_empty
            for p in shapely.get_parts(g)
            if not p.is_empty
        ]
        self.parts = np.asarray(parts, dtype=object)
        shapely.prepare(self.parts)
        self.tree = shapely.STRtree(self.parts) if parts else None

    def near(self, poly: Polygon) -> np.ndarray:
        """The parts that meet ``poly``."""
        if self.tree is None:
            return self.parts[:0]
        return self.parts[self.tree.query(poly, predicate="intersects")]

    def hits(self, poly: Polygon) -> bool:
        return len(self.near(poly)) > 0

    def hit_coords(self, poly: Polygon) -> np.ndarray:
        """Vertices of ``blocked ∩ poly`` (the extreme points of the part that blocks)."""
        return _hit_coords(self.near(poly), poly)


class _Near:
    """The parts of a :class:`Blocked` that meet a region, tested without the tree: a box
    growing inside that region tests ~20 strips, each against these few parts at once."""

    def __init__(self, parts: np.ndarray) -> None:
        self.parts = parts

    def hits(self, poly: Polygon) -> bool:
        return len(self.parts) > 0 and bool(shapely.intersects(self.parts, poly).any())

    def hit_coords(self, poly: Polygon) -> np.ndarray:
        if len(self.parts) == 0:
            return np.empty((0, 2))
        return _hit_coords(self.parts[shapely.intersects(self.parts, poly)], poly)


def _hit_coords(near: np.ndarray, poly: Polygon) -> np.ndarray:
    if len(near) == 0:
        return np.empty((0, 2))
    return shapely.get_coordinates(shapely.intersection(near, poly))


def rect(origin: np.ndarray, frame: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """World corners ``(4, 2)`` of the local box ``[lo, hi]`` (counter-clockwise)."""
    local = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
    return origin + local @ frame.T


def _strip(origin: np.ndarray, frame: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> Polygon:
    """The local box ``[lo, hi]`` as a polygon (a plain box for an axis-aligned frame)."""
    if frame is IDENTITY and not origin.any():
        return shapely.box(lo[0], lo[1], hi[0], hi[1])
    return shapely.polygons(rect(origin, frame, lo, hi))


def grow_box(
    blocked: Blocked,
    origin: np.ndarray,
    frame: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    limit_lo: np.ndarray,
    limit_hi: np.ndarray,
    step: float,
) -> tuple[np.ndarray, np.ndarray]:
    """SafeCor: grow the local box ``[lo, hi]`` one side at a time by ``step``.

    ``frame`` has the box axes as columns (identity for axis-aligned cells).  A side stops at
    its limit or at the first blocked point (found exactly from ``blocked ∩ strip``, minus
    :data:`GAP`).  The box ``[lo, hi]`` must already be free.
    """
    lo = lo.astype(float).copy()
    hi = hi.astype(float).copy()
    # every strip lies in the box spanning [lo, hi] and the limits: the parts that meet it,
    # once, are all a strip can hit (the same tests as the tree's, on a few parts)
    reach_lo, reach_hi = np.minimum(lo, limit_lo), np.maximum(hi, limit_hi)
    near = _Near(blocked.near(_strip(origin, frame, reach_lo, reach_hi)))
    active = [True, True, True, True]  # +u, +n, -u, -n
    while any(active):
        for d in range(4):
            if not active[d]:
                continue
            axis, up = d % 2, d < 2
            cur = hi[axis] if up else lo[axis]
            lim = limit_hi[axis] if up else limit_lo[axis]
            new = min(cur + step, lim) if up else max(cur - step, lim)
            if (new <= cur) if up else (new >= cur):
                active[d] = False
                continue
            s_lo, s_hi = lo.copy(), hi.copy()
            if up:
                s_lo[axis], s_hi[axis] = cur, new
            else:
                s_lo[axis], s_hi[axis] = new, cur
            strip = _strip(origin, frame, s_lo, s_hi)
            if not near.hits(strip):
                if up:
                    hi[axis] = new
                else:
                    lo[axis] = new
                if new == lim:
                    active[d] = False
                continue
            coords = near.hit_coords(strip)
            active[d] = False
            if len(coords) == 0:  # pragma: no cover - intersects and intersection disagree
                continue
            along = (coords - origin) @ frame[:, axis]
            if up:
                hi[axis] = max(cur, float(along.min()) - GAP)
            else:
                lo[axis] = min(cur, float(along.max()) + GAP)
    return lo, hi


def halfspace_rows(
    origin: np.ndarray, frame: np.ndarray, lo: np.ndarray, hi: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The four unit-normal rows ``A p <= b`` of a local box (order +u, +n, -u, -n)."""
    eu, en = frame[:, 0], frame[:, 1]
    ou, on = float(eu @ origin), float(en @ origin)
    A = np.stack([eu, en, -eu, -en])
    b = np.array([hi[0] + ou, hi[1] + on, -(lo[0] + ou), -(lo[1] + on)])
    return A, b


__all__ = ["GAP", "IDENTITY", "INSIDE_TOL", "SEED", "Blocked", "grow_box", "halfspace_rows", "rect"]
