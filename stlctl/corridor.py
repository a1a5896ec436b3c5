"""The safe corridor (§3.3, Alg. 3) and satisfaction pairs as linear constraints.

``build_corridor`` implements Alg. 3 with SafeCor (Park et al. 2020 Alg. 1, Li et al. 2021
Alg. 2): a box seeded from the segment ``Γ(k) -> Γ(k+1)`` grows side by side until obstacles,
the workspace or a size limit stop each side, and is reused for the following segments while
they stay inside it.  Each cell is convex and obstacle-free and problem (22c) asks both ends
of segment k to lie in the cell of segment k, so every whole segment is safe (DESIGN
decision 3).  ``pair_constraints`` turns the satisfaction pairs of eq. (22d) into halfspace
rows (decisions 4-5).  Points are ``(N, 2)`` arrays; every cell is four unit-normal rows
``A @ p <= b``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon, box
from shapely.geometry.base import BaseGeometry

from stlctl.geometry import Shape, covers_xy, halfspaces, shrink_polygon
from stlctl.stitch import SatisfactionPair

GAP = 1e-7  # a stopped side keeps this distance from what stopped it
SEED = 1e-7  # half-width given to a segment's (possibly flat) bounding box
INSIDE_TOL = 1e-9  # "p lies in the cell" for the reuse test of Alg. 3
_IDENTITY = np.eye(2)


# --------------------------------------------------------------------------- box growth
class _Blocked:
    """A closed set a cell must not touch, prepared for fast repeated predicates."""

    def __init__(self, geom: BaseGeometry | None) -> None:
        self.geom = geom if geom is not None and not geom.is_empty else None
        if self.geom is not None:
            shapely.prepare(self.geom)

    def hits(self, poly: Polygon) -> bool:
        return self.geom is not None and bool(shapely.intersects(self.geom, poly))

    def hit_coords(self, poly: Polygon) -> np.ndarray:
        """Vertices of ``blocked ∩ poly`` (the extreme points of the part that blocks)."""
        if self.geom is None:
            return np.empty((0, 2))
        return shapely.get_coordinates(shapely.intersection(self.geom, poly))


def _rect(origin: np.ndarray, frame: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """World corners ``(4, 2)`` of the local box ``[lo, hi]`` (counter-clockwise)."""
    local = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
    return origin + local @ frame.T


def _grow_box(
    blocked: _Blocked,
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
            strip = shapely.polygons(_rect(origin, frame, s_lo, s_hi))
            if not blocked.hits(strip):
                if up:
                    hi[axis] = new
                else:
                    lo[axis] = new
                if new == lim:
                    active[d] = False
                continue
            coords = blocked.hit_coords(strip)
            active[d] = False
            if len(coords) == 0:  # pragma: no cover - intersects and intersection disagree
                continue
            along = (coords - origin) @ frame[:, axis]
            if up:
                hi[axis] = max(cur, float(along.min()) - GAP)
            else:
                lo[axis] = min(cur, float(along.max()) + GAP)
    return lo, hi


def _halfspace_rows(
    origin: np.ndarray, frame: np.ndarray, lo: np.ndarray, hi: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The four unit-normal rows ``A p <= b`` of a local box (order +u, +n, -u, -n)."""
    eu, en = frame[:, 0], frame[:, 1]
    ou, on = float(eu @ origin), float(en @ origin)
    A = np.stack([eu, en, -eu, -en])
    b = np.array([hi[0] + ou, hi[1] + on, -(lo[0] + ou), -(lo[1] + on)])
    return A, b


# --------------------------------------------------------------------------- corridor
@dataclass(frozen=True, eq=False)
class Corridor:
    """The safe corridor SC of Alg. 3: ``M`` convex cells, one per run of segments.

    ``A`` ``(M, 4, 2)`` and ``b`` ``(M, 4)``: cell ``c`` is ``{p : A[c] @ p <= b[c]}`` with unit
    rows; ``segment_cell`` ``(K,)``: the cell that holds segment ``k`` (both of its ends, eq.
    22c); ``polygons``: the cells as shapely polygons; ``unsafe_segments``: segments whose own
    bounding box already met an obstacle (the planner broke its promise), given a flat cell.
    """

    A: np.ndarray
    b: np.ndarray
    segment_cell: np.ndarray
    polygons: tuple[Polygon, ...]
    unsafe_segments: tuple[int, ...] = field(default=())

    @property
    def M(self) -> int:
        return len(self.A)

    def contains(self, cell: int, xy: np.ndarray, tol: float = 1e-9) -> np.ndarray:
        """Which points ``(N, 2)`` lie in cell ``cell`` (within ``tol``)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        return np.all(xy @ self.A[cell].T <= self.b[cell] + tol, axis=1)

    def violation(self, xy: np.ndarray) -> float:
        """Largest violation of (22c) by positions ``(K+1, 2)`` (0 when all segments are in)."""
        xy = np.asarray(xy, dtype=float)
        K = len(self.segment_cell)
        if K == 0:
            return 0.0
        A = self.A[self.segment_cell]  # (K, 4, 2)
        b = self.b[self.segment_cell]
        start = np.einsum("kij,kj->ki", A, xy[:-1]) - b
        end = np.einsum("kij,kj->ki", A, xy[1:]) - b
        return float(max(start.max(), end.max(), 0.0))

    def to_json(self) -> dict[str, Any]:
        """Cells as corner lists and the segment -> cell index (for ``plan.json``)."""
        cells = [
            [[float(x), float(y)] for x, y in list(p.exterior.coords)[:-1]] for p in self.polygons
        ]
        return {
            "cells": cells,
            "segment_cell": [int(c) for c in self.segment_cell],
            "unsafe_segments": [int(k) for k in self.unsafe_segments],
        }


def _corners(poly: Polygon) -> list[list[float]]:
    """A polygon's corners ``[[x, y], ...]`` (the closing point left out)."""
    if poly.is_empty:
        return []
    return [[float(x), float(y)] for x, y in list(poly.exterior.coords)[:-1]]


def _obstacle_set(obstacles: BaseGeometry | None, workspace: BaseGeometry) -> _Blocked:
    """Obstacles plus everything outside the workspace (in a frame around its bounding box)."""
    xmin, ymin, xmax, ymax = workspace.bounds
    pad = max(xmax - xmin, ymax - ymin, 1.0)
    outside = box(xmin - pad, ymin - pad, xmax + pad, ymax + pad).difference(workspace)
    parts = [g for g in (obstacles, outside) if g is not None and not g.is_empty]
    if not parts:
        return _Blocked(None)
    return _Blocked(shapely.union_all(parts) if len(parts) > 1 else parts[0])


def corridor_space(
    obstacles: Sequence[Shape], workspace: BaseGeometry, clearance: float
) -> tuple[BaseGeometry | None, BaseGeometry]:
    """The inputs of :func:`build_corridor`: the obstacles grown by ``clearance`` (robot radius
    plus margin, decision 5) and the workspace shrunk by it, so that the footprint stays off the
    obstacles and inside the workspace's walls, reflex corners included."""
    grown = shapely.union_all([o.outer(clearance) for o in obstacles]) if obstacles else None
    if grown is not None and grown.is_empty:
        grown = None
    return grown, shrink_polygon(workspace, clearance)


def build_corridor(
    positions: np.ndarray,
    obstacles: BaseGeometry | None,
    workspace: BaseGeometry,
    *,
    max_half_size: float = 2.5,
    step: float = 0.25,
) -> Corridor:
    """Alg. 3 with SafeCor: one convex, obstacle-free cell per run of segments of Γ.

    ``positions`` ``(K+1, 2)`` are Γ's positions; ``obstacles`` the union of obstacles already
    grown by radius + margin; ``workspace`` the set the centre must stay in.  A cell's side
    moves at most ``max_half_size`` beyond the seed segment's bounding box, in increments of
    ``step``.  A segment whose bounding box meets an obstacle gets a cell oriented along it.
    """
    P = np.asarray(positions, dtype=float).reshape(-1, 2)
    K = len(P) - 1
    blocked = _obstacle_set(obstacles, workspace)
    wx0, wy0, wx1, wy1 = workspace.bounds
    A_cells: list[np.ndarray] = []
    b_cells: list[np.ndarray] = []
    polys: list[Polygon] = []
    unsafe: list[int] = []
    seg_cell = np.full(max(K, 0), -1, dtype=np.int64)

    k = 0
    while k < K:
        a, c = P[k], P[k + 1]
        origin, frame, lo, hi, lim_lo, lim_hi, ok = _seed_axis(a, c, blocked, max_half_size)
        if ok:
            lim_lo = np.maximum(lim_lo, [wx0, wy0])
            lim_hi = np.minimum(lim_hi, [wx1, wy1])
        else:
            origin, frame, lo, hi, lim_lo, lim_hi, ok = _seed_oriented(a, c, blocked, max_half_size)
        if ok:
            lo, hi = _grow_box(blocked, origin, frame, lo, hi, lim_lo, lim_hi, step)
        else:
            unsafe.append(k)
        A, b = _halfspace_rows(origin, frame, lo, hi)
        cell = len(A_cells)
        A_cells.append(A)
        b_cells.append(b)
        polys.append(shapely.polygons(_rect(origin, frame, lo, hi)))
        # Alg. 3's reuse: the following segments keep this cell while both ends stay inside
        inside = np.all(P[k + 1 :] @ A.T <= b + INSIDE_TOL, axis=1)
        out = np.flatnonzero(~inside)
        last_point = K if len(out) == 0 else k + int(out[0])  # last index still inside
        end = max(last_point, k + 1)  # segments k .. end-1 are in (k itself always is)
        seg_cell[k:end] = cell
        k = end

    return Corridor(
        A=np.asarray(A_cells, dtype=float).reshape(-1, 4, 2),
        b=np.asarray(b_cells, dtype=float).reshape(-1, 4),
        segment_cell=seg_cell,
        polygons=tuple(polys),
        unsafe_segments=tuple(unsafe),
    )


_Seed = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, bool]


def _seed_axis(a: np.ndarray, c: np.ndarray, blocked: _Blocked, grow: float) -> _Seed:
    """The segment's axis-aligned bounding box (slightly thickened) and its growth limits."""
    lo = np.minimum(a, c) - SEED
    hi = np.maximum(a, c) + SEED
    ok = not blocked.hits(box(lo[0], lo[1], hi[0], hi[1]))
    origin = np.zeros(2)
    return origin, _IDENTITY, lo, hi, lo - grow, hi + grow, ok


def _seed_oriented(a: np.ndarray, c: np.ndarray, blocked: _Blocked, grow: float) -> _Seed:
    """The segment as a thin rectangle in its own frame (u along it, n to its left)."""
    d = c - a
    L = float(math.hypot(d[0], d[1]))
    if L <= 1e-12:
        frame = _IDENTITY
    else:
        u = d / L
        frame = np.array([[u[0], -u[1]], [u[1], u[0]]])
    lo = np.array([-SEED, -SEED])
    hi = np.array([L + SEED, SEED])
    ok = not blocked.hits(shapely.polygons(_rect(a, frame, lo, hi)))
    if not ok:  # the segment itself touches an obstacle: a flat cell that holds just it
        lo = np.array([-INSIDE_TOL, -INSIDE_TOL]) * 0.5
        hi = np.array([L + INSIDE_TOL * 0.5, INSIDE_TOL * 0.5])
    return a.copy(), frame, lo, hi, lo - grow, hi + grow, ok


# --------------------------------------------------------------------------- pairs
@dataclass(frozen=True)
class PairProblem:
    """A satisfaction pair that cannot become constraints: ``Γ(k)`` is outside its region."""

    index: int
    k: int
    label: str
    message: str


@dataclass(frozen=True, eq=False)
class PairConstraints:
    """The satisfaction pairs of eq. (22d) as stacked halfspace rows.

    ``k`` ``(P,)`` and ``labels`` describe the pairs kept (after deduplication); row ``i`` reads
    ``rows_A[i] @ p_{rows_k[i]} <= rows_b[i]`` and belongs to pair ``rows_pair[i]``.
    ``polygons`` are the convex sets the rows describe (for plots); ``relaxed`` lists pairs that
    needed margin 0 because Γ(k) was closer than the margin to the boundary; ``problems`` the
    pairs left out because Γ(k) lies outside the region.
    """

    k: np.ndarray
    labels: tuple[str, ...]
    rows_k: np.ndarray
    rows_A: np.ndarray
    rows_b: np.ndarray
    rows_pair: np.ndarray
    polygons: tuple[Polygon, ...] = ()
    relaxed: tuple[int, ...] = ()
    problems: tuple[PairProblem, ...] = ()

    @property
    def P(self) -> int:
        return len(self.k)

    def violation(self, xy: np.ndarray) -> float:
        """Largest violation of (22d) by positions ``(K+1, 2)``."""
        if len(self.rows_k) == 0:
            return 0.0
        xy = np.asarray(xy, dtype=float)
        r = np.einsum("ij,ij->i", self.rows_A, xy[self.rows_k]) - self.rows_b
        return float(max(r.max(), 0.0))

    def to_json(self) -> list[dict[str, Any]]:
        """One entry per pair: ``k``, label and the convex set's corners."""
        out = []
        for i, (k, label) in enumerate(zip(self.k, self.labels, strict=True)):
            poly = self.polygons[i] if i < len(self.polygons) else None
            corners = _corners(poly) if isinstance(poly, Polygon) else []
            out.append({"k": int(k), "label": label, "polygon": corners})
        return out


def _polygonal(geom: BaseGeometry) -> BaseGeometry:
    """Only the areal part of a geometry (lines and points of a collection dropped)."""
    if isinstance(geom, Polygon | MultiPolygon):
        return geom
    parts = [g for g in getattr(geom, "geoms", []) if isinstance(g, Polygon | MultiPolygon)]
    return shapely.union_all(parts) if parts else Polygon()


def _as_convex(geom: BaseGeometry) -> Polygon | None:
    """``geom`` as a convex polygon (area == hull area within 1e-9 relative), else ``None``."""
    if isinstance(geom, MultiPolygon) and len(geom.geoms) == 1:
        geom = geom.geoms[0]
    if not isinstance(geom, Polygon) or geom.is_empty or len(geom.interiors) > 0:
        return None
    hull = geom.convex_hull
    if hull.area <= 0 or abs(hull.area - geom.area) > 1e-9 * hull.area:
        return None
    return geom


class _RegionRows:
    """Constraint rows for one region R, cached across the pairs that share it."""

    def __init__(self, region: BaseGeometry, workspace: BaseGeometry) -> None:
        self.region = _polygonal(region)
        self.convex = _as_convex(self.region)
        self.workspace = workspace
        self._convex_rows: tuple[np.ndarray, np.ndarray] | None = None
        self._shrunk: dict[float, tuple[_Blocked, BaseGeometry]] = {}
        self._boxes: dict[float, list[tuple[np.ndarray, np.ndarray, Polygon]]] = {}
        self._convex_polys: dict[float, Polygon] = {}

    def rows(self, p: np.ndarray, margin: float) -> tuple[np.ndarray, np.ndarray, Polygon] | None:
        """Rows ``A q <= b`` of a convex subset of R shrunk by ``margin`` holding ``p``."""
        if self.region.is_empty:
            return None
        if self.convex is not None:
            if self._convex_rows is None:
                self._convex_rows = halfspaces(self.convex)
            A, b = self._convex_rows
            b = b - margin
            if not np.all(A @ p <= b + INSIDE_TOL):
                return None
            if margin not in self._convex_polys:
                self._convex_polys[margin] = shrink_polygon(self.convex, margin)
            return A, b, self._convex_polys[margin]
        for A, b, poly in self._boxes.get(margin, []):  # reuse a box that already holds p
            if np.all(A @ p <= b + INSIDE_TOL):
                return A, b, poly
        blocked, shrunk = self._blocked(margin)
        if shrunk.is_empty or not covers_xy(shrunk, p[None, :], tol=0.0)[0]:
            return None
        lo, hi = p - SEED, p + SEED
        if blocked.hits(box(lo[0], lo[1], hi[0], hi[1])):
            return None  # p sits on the boundary of R shrunk: no box of positive size
        x0, y0, x1, y1 = shrunk.bounds
        size = max(x1 - x0, y1 - y0)
        lo, hi = _grow_box(
            blocked,
            np.zeros(2),
            _IDENTITY,
            lo,
            hi,
            np.array([x0, y0]),
            np.array([x1, y1]),
            max(size / 16.0, 1e-6),
        )
        A, b = _halfspace_rows(np.zeros(2), _IDENTITY, lo, hi)
        poly = box(lo[0], lo[1], hi[0], hi[1])
        self._boxes.setdefault(margin, []).append((A, b, poly))
        return A, b, poly

    def _blocked(self, margin: float) -> tuple[_Blocked, BaseGeometry]:
        if margin not in self._shrunk:
            shrunk = _polygonal(shrink_polygon(self.region, margin))
            x0, y0, x1, y1 = self.region.union(self.workspace).bounds
            pad = max(x1 - x0, y1 - y0, 1.0)
            frame = box(x0 - pad, y0 - pad, x1 + pad, y1 + pad)
            self._shrunk[margin] = (_Blocked(frame.difference(shrunk)), shrunk)
        return self._shrunk[margin]


def pair_constraints(
    pairs: tuple[SatisfactionPair, ...] | list[SatisfactionPair],
    positions: np.ndarray,
    workspace: BaseGeometry,
    margin: float,
) -> PairConstraints:
    """Satisfaction pairs ``(k, R)`` -> rows on ``p_k`` (eq. 22d; DESIGN decisions 4-5).

    A convex polygon R gives its own halfspaces with ``b`` reduced by ``margin`` (exactly R
    shrunk by the margin); any other R gives a box grown from ``Γ(k)`` inside R shrunk by the
    margin.  If ``Γ(k)`` is not inside R shrunk, margin 0 is tried; if it is not even in R the
    pair is reported in ``problems`` and left out.  Equal pairs (same k, same region) count once.
    """
    P = np.asarray(positions, dtype=float).reshape(-1, 2)
    cache: dict[bytes, _RegionRows] = {}
    keys: dict[int, bytes] = {}  # id(region) -> normalised WKB (pairs often share one region)
    seen: set[tuple[int, bytes]] = set()
    ks: list[int] = []
    labels: list[str] = []
    polys: list[Polygon] = []
    rk: list[np.ndarray] = []
    rA: list[np.ndarray] = []
    rb: list[np.ndarray] = []
    rp: list[np.ndarray] = []
    relaxed: list[int] = []
    problems: list[PairProblem] = []
    for index, pair in enumerate(pairs):
        k = int(pair.k)
        label = pair.label
        if not 0 <= k < len(P):
            problems.append(
                PairProblem(index, k, label, f"step {k} is outside Γ (0..{len(P) - 1})")
            )
            continue
        key = keys.get(id(pair.region))
        if key is None:
            key = keys[id(pair.region)] = shapely.to_wkb(shapely.normalize(pair.region))
        if (k, key) in seen:
            continue
        seen.add((k, key))
        if key not in cache:
            cache[key] = _RegionRows(pair.region, workspace)
        entry = cache[key]
        p = P[k]
        got = entry.rows(p, margin) if margin > 0 else None
        used_zero = got is None
        if got is None:
            got = entry.rows(p, 0.0)
        if got is None:
            problems.append(
                PairProblem(
                    index,
                    k,
                    label,
                    f"Γ({k}) = ({p[0]:.4g}, {p[1]:.4g}) is not inside the region of '{label}'",
                )
            )
            continue
        if used_zero and margin > 0:
            relaxed.append(len(ks))
        A, b, poly = got
        rk.append(np.full(len(b), k, dtype=np.int64))
        rA.append(A)
        rb.append(b)
        rp.append(np.full(len(b), len(ks), dtype=np.int64))
        ks.append(k)
        labels.append(label)
        polys.append(poly)
    return PairConstraints(
        k=np.asarray(ks, dtype=np.int64),
        labels=tuple(labels),
        rows_k=np.concatenate(rk) if rk else np.empty(0, dtype=np.int64),
        rows_A=np.concatenate(rA) if rA else np.empty((0, 2)),
        rows_b=np.concatenate(rb) if rb else np.empty(0),
        rows_pair=np.concatenate(rp) if rp else np.empty(0, dtype=np.int64),
        polygons=tuple(polys),
        relaxed=tuple(relaxed),
        problems=tuple(problems),
    )


__all__ = [
    "Corridor",
    "PairConstraints",
    "PairProblem",
    "build_corridor",
    "pair_constraints",
]
