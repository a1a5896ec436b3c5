"""Shapes, the region algebra R(phi), signed distances and convex pieces (shapely 2).

A :class:`Shape` is a box, polygon or circle as a mission file gives it.  Circles are kept
exactly for distances and approximated by polygons for set algebra: ``inner`` (inscribed,
for regions that must be reached) and ``outer(grow)`` (circumscribed, for obstacles), so that
the approximations are always on the safe side.  Arrays of points have shape ``(N, 2)``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import shapely
from shapely.geometry import Polygon, box
from shapely.geometry.base import BaseGeometry

CIRCLE_SEGMENTS = 64  # polygon sides used for a circle in set algebra
_QUAD_SEGS = CIRCLE_SEGMENTS // 4


@dataclass(frozen=True, eq=False)
class Shape:
    """A box, polygon or circle; ``geom`` is the exact polygon (inscribed for a circle)."""

    kind: Literal["box", "polygon", "circle"]
    geom: Polygon
    center: tuple[float, float] | None = None
    radius: float | None = None

    @staticmethod
    def make_box(xmin: float, ymin: float, xmax: float, ymax: float) -> Shape:
        return Shape("box", box(xmin, ymin, xmax, ymax))

    @staticmethod
    def make_polygon(points: list[tuple[float, float]]) -> Shape:
        return Shape("polygon", shapely.normalize(Polygon(points)))

    @staticmethod
    def make_circle(cx: float, cy: float, r: float) -> Shape:
        return Shape("circle", circle_polygon(cx, cy, r, inscribed=True), (cx, cy), r)

    def to_dict(self) -> dict[str, object]:
        """The mission-file form of the shape."""
        if self.kind == "circle":
            assert self.center is not None
            return {"circle": {"center": list(self.center), "radius": self.radius}}
        if self.kind == "box":
            return {"box": list(self.geom.bounds)}
        coords = list(self.geom.exterior.coords)[:-1]
        return {"polygon": [list(c) for c in coords]}

    @property
    def inner(self) -> Polygon:
        """A polygon inside the shape (the shape itself, or an inscribed polygon)."""
        return self.geom

    def outer(self, grow: float = 0.0) -> BaseGeometry:
        """A polygon containing the shape grown by ``grow`` (Minkowski sum with a disc)."""
        if self.kind == "circle":
            assert self.center is not None and self.radius is not None
            return circle_polygon(*self.center, self.radius + grow, inscribed=False)
        return grow_polygon(self.geom, grow)

    def signed_distance(self, xy: np.ndarray) -> np.ndarray:
        """Signed distance of points ``(N, 2)`` to the boundary: positive inside, eq. (1)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        if self.kind == "circle":
            assert self.center is not None and self.radius is not None
            return self.radius - np.hypot(xy[:, 0] - self.center[0], xy[:, 1] - self.center[1])
        return polygon_signed_distance(self.geom, xy)

    def segment_distance(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Distance from segments ``a[i] -> b[i]`` (each ``(N, 2)``) to the shape (0 on contact)."""
        a = np.asarray(a, dtype=float).reshape(-1, 2)
        b = np.asarray(b, dtype=float).reshape(-1, 2)
        if self.kind == "circle":
            assert self.center is not None and self.radius is not None
            c = np.asarray(self.center, dtype=float)
            return np.maximum(point_segment_distance(c, a, b) - self.radius, 0.0)
        lines = segments(a, b)
        return shapely.distance(self.geom, lines)


def circle_polygon(cx: float, cy: float, r: float, *, inscribed: bool) -> Polygon:
    """A regular polygon inscribed in (or circumscribing) the circle."""
    n = CIRCLE_SEGMENTS
    rr = r if inscribed else r / math.cos(math.pi / n)
    ang = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    return Polygon(np.c_[cx + rr * np.cos(ang), cy + rr * np.sin(ang)])


def grow_polygon(geom: BaseGeometry, grow: float) -> BaseGeometry:
    """``geom`` grown by ``grow`` with rounded corners; the arcs' polygon lies outside the arc."""
    if grow <= 0.0:
        return geom
    factor = 1.0 / math.cos(math.pi / (4 * _QUAD_SEGS))
    return geom.buffer(grow * factor, quad_segs=_QUAD_SEGS)


@functools.lru_cache(maxsize=8)
def grown_union(obstacles: tuple[Shape, ...], grow: float) -> BaseGeometry:
    """The union of ``obstacles`` each grown by ``grow`` (:meth:`Shape.outer`), kept for the
    last few ``(obstacles, grow)``: the planner's reach space and the corridor (decision 5)
    grow the same obstacles by the same radius + margin.  Shapes compare by identity."""
    return shapely.union_all([o.outer(grow) for o in obstacles])


def shrink_polygon(geom: BaseGeometry, by: float) -> BaseGeometry:
    """``geom`` with every point within ``by`` of its boundary removed (may be empty)."""
    if by <= 0.0:
        return geom
    return geom.buffer(-by / math.cos(math.pi / (4 * _QUAD_SEGS)), quad_segs=_QUAD_SEGS)


def segments(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Shapely LineStrings for the segments ``a[i] -> b[i]``."""
    coords = np.stack([a, b], axis=1)
    return shapely.linestrings(coords)


def point_segment_distance(c: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from the point ``c`` to each segment ``a[i] -> b[i]`` (``(N, 2)`` each)."""
    d = b - a
    L2 = np.einsum("ij,ij->i", d, d)
    s = np.where(L2 > 0, np.einsum("ij,ij->i", c - a, d) / np.where(L2 > 0, L2, 1.0), 0.0)
    closest = a + np.clip(s, 0.0, 1.0)[:, None] * d
    return np.hypot(closest[:, 0] - c[0], closest[:, 1] - c[1])


def polygon_signed_distance(geom: BaseGeometry, xy: np.ndarray) -> np.ndarray:
    """Signed distance to the boundary of a (multi)polygon: positive inside, 0 on it."""
    pts = shapely.points(xy)
    d = shapely.distance(geom.boundary, pts)
    inside = shapely.intersects_xy(geom, xy[:, 0], xy[:, 1])
    return np.where(inside, d, -d)


def covers_xy(geom: BaseGeometry, xy: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """Points ``(N, 2)`` in the closed set ``geom`` (within ``tol``)."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    inside = shapely.intersects_xy(geom, xy[:, 0], xy[:, 1])
    if tol > 0 and not inside.all():
        near = shapely.distance(geom, shapely.points(xy[~inside])) <= tol
        inside = inside.copy()
        inside[~inside] = near
    return inside


def halfspaces(poly: Polygon) -> tuple[np.ndarray, np.ndarray]:
    """``(A, b)`` with ``A @ p <= b`` exactly for points of the convex polygon ``poly``.

    ``A`` has shape ``(m, 2)`` with unit rows, ``b`` shape ``(m,)``.
    """
    ring = shapely.normalize(poly.convex_hull).exterior  # clockwise after normalize
    pts = np.asarray(ring.coords)[:-1]
    if shapely.is_ccw(ring):
        pts = pts[::-1]
    # clockwise order: interior is on the right of each edge
    nxt = np.roll(pts, -1, axis=0)
    d = nxt - pts
    normal = np.c_[-d[:, 1], d[:, 0]]  # left normal; for clockwise rings it points outwards
    norm = np.hypot(normal[:, 0], normal[:, 1])
    keep = norm > 1e-12
    A = normal[keep] / norm[keep, None]
    b = np.einsum("ij,ij->i", A, pts[keep])
    return A, b


def segment_inside(region: BaseGeometry, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """For segments ``a[i] -> b[i]``: True where the whole segment lies in ``region``."""
    a = np.atleast_2d(a)
    b = np.atleast_2d(b)
    same = np.all(np.isclose(a, b, atol=0.0, rtol=0.0), axis=1)
    out = np.empty(len(a), dtype=bool)
    if (~same).any():
        out[~same] = shapely.covers(region, segments(a[~same], b[~same]))
    if same.any():
        out[same] = covers_xy(region, a[same], tol=0.0)
    return out


def segment_approach(pa: np.ndarray, pb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per step ``k``: the least distance between two points moving linearly from
    ``pa[k], pb[k]`` to ``pa[k+1], pb[k+1]`` over the same time, and the fraction ``s*``.

    ``pa``, ``pb``: ``(N, 2)``.  Returns ``(N-1,)`` distances and fractions (for ``N == 1``,
    the one distance at ``s = 0``).
    """
    pa = np.asarray(pa, dtype=float).reshape(-1, 2)
    pb = np.asarray(pb, dtype=float).reshape(-1, 2)
    d = pa - pb
    if len(d) == 1:
        return np.hypot(d[:, 0], d[:, 1]), np.zeros(1)
    d0, w = d[:-1], d[1:] - d[:-1]
    ww = np.einsum("ij,ij->i", w, w)
    dw = np.einsum("ij,ij->i", d0, w)
    s = np.where(ww > 0, -dw / np.where(ww > 0, ww, 1.0), 0.0)
    s = np.clip(s, 0.0, 1.0)
    closest = d0 + s[:, None] * w
    return np.hypot(closest[:, 0], closest[:, 1]), s


__all__ = [
    "Shape",
    "circle_polygon",
    "covers_xy",
    "grow_polygon",
    "grown_union",
    "halfspaces",
    "point_segment_distance",
    "polygon_signed_distance",
    "segment_approach",
    "segment_inside",
    "segments",
    "shrink_polygon",
]
