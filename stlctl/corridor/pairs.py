"""Satisfaction pairs of eq. (22d) as halfspace rows on Γ's positions (decisions 4-5)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon, box
from shapely.geometry.base import BaseGeometry

from stlctl.corridor.boxes import (
    IDENTITY,
    INSIDE_TOL,
    SEED,
    Blocked,
    grow_box,
    halfspace_rows,
)
from stlctl.geometry import covers_xy, halfspaces, shrink_polygon
from stlctl.pairs import SatisfactionPair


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
        """One entry per pair: ``k``, label and the convex set's corners (read once per
        polygon: the pairs of one region at consecutive steps share their box)."""
        out = []
        corners_of: dict[int, list[list[float]]] = {}
        for i, (k, label) in enumerate(zip(self.k, self.labels, strict=True)):
            poly = self.polygons[i] if i < len(self.polygons) else None
            corners: list[list[float]] = []
            if isinstance(poly, Polygon):
                if id(poly) not in corners_of:
                    corners_of[id(poly)] = _corners(poly)
                corners = corners_of[id(poly)]
            out.append({"k": int(k), "label": label, "polygon": corners})
        return out


def _corners(poly: Polygon) -> list[list[float]]:
    """A polygon's corners ``[[x, y], ...]`` (the closing point left out)."""
    if poly.is_empty:
        return []
    return shapely.get_coordinates(poly.exterior)[:-1].tolist()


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
        self._shrunk: dict[float, tuple[Blocked, BaseGeometry]] = {}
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
        lo, hi = grow_box(
            blocked,
            np.zeros(2),
            IDENTITY,
            lo,
            hi,
            np.array([x0, y0]),
            np.array([x1, y1]),
            max(size / 16.0, 1e-6),
        )
        A, b = halfspace_rows(np.zeros(2), IDENTITY, lo, hi)
        poly = box(lo[0], lo[1], hi[0], hi[1])
        self._boxes.setdefault(margin, []).append((A, b, poly))
        return A, b, poly

    def _blocked(self, margin: float) -> tuple[Blocked, BaseGeometry]:
        if margin not in self._shrunk:
            shrunk = _polygonal(shrink_polygon(self.region, margin))
            x0, y0, x1, y1 = self.region.union(self.workspace).bounds
            pad = max(x1 - x0, y1 - y0, 1.0)
            frame = box(x0 - pad, y0 - pad, x1 + pad, y1 + pad)
            self._shrunk[margin] = (Blocked(frame.difference(shrunk)), shrunk)
        return self._shrunk[margin]


def _rows_or_relaxed(
    entry: _RegionRows, p: np.ndarray, margin: float
) -> tuple[tuple[np.ndarray, np.ndarray, Polygon] | None, bool]:
    """Rows for ``p`` in R shrunk by ``margin``, else in R itself; and whether margin 0 was
    used."""
    got = entry.rows(p, margin) if margin > 0 else None
    if got is not None:
        return got, False
    return entry.rows(p, 0.0), True


def pair_constraints(
    pairs: tuple[SatisfactionPair, ...] | list[SatisfactionPair],
    positions: np.ndarray,
    workspace: BaseGeometry,
    margin: float,
) -> PairConstraints:
    """Satisfaction pairs ``(k, R)`` -> rows on ``p_k`` (eq. 22d; design decisions 4-5).

    A convex polygon R gives its own halfspaces with ``b`` reduced by ``margin`` (exactly R
    shrunk by the margin); any other R gives a box grown from ``Γ(k)`` inside R shrunk by the
    margin.  If ``Γ(k)`` is not inside R shrunk, margin 0 is tried; if it is not even in R the
    pair is reported in ``problems`` and left out.  Equal pairs (same k, same region) count once.
    Where pairs of one region hold at steps ``k`` and ``k+1`` with different boxes, the box
    of one that holds the other's ``Γ`` constrains both ends, so segment ``k`` stays in R as
    a whole (``check`` judges avoided regions between samples; :func:`_segment_rows`).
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
    boxes: dict[tuple[bytes, int], int] = {}  # (region, k) -> index of its pair in ks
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
        p = P[k]
        got, used_zero = _rows_or_relaxed(cache[key], p, margin)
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
        boxes[(key, k)] = len(ks)
        rk.append(np.full(len(b), k, dtype=np.int64))
        rA.append(A)
        rb.append(b)
        rp.append(np.full(len(b), len(ks), dtype=np.int64))
        ks.append(k)
        labels.append(label)
        polys.append(poly)
    for i, step in _segment_rows(boxes, rA, rb, P):
        rk.append(np.full(len(rb[i]), step, dtype=np.int64))
        rA.append(rA[i])
        rb.append(rb[i])
        rp.append(np.full(len(rb[i]), i, dtype=np.int64))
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


def _segment_rows(
    boxes: dict[tuple[bytes, int], int],
    rA: list[np.ndarray],
    rb: list[np.ndarray],
    P: np.ndarray,
) -> list[tuple[int, int]]:
    """``(i, step)``: the rows of pair ``i`` (at step k or k+1) also on the other ``step``,
    where steps k and k+1 have pairs of one region with rows that differ and ``Γ`` of that
    step lies in pair ``i``'s set (so the plan stays a feasible point)."""
    out: list[tuple[int, int]] = []
    for (key, k), i in boxes.items():
        j = boxes.get((key, k + 1))
        if j is None or (rb[i].shape == rb[j].shape and np.array_equal(rb[i], rb[j])
                         and np.array_equal(rA[i], rA[j])):  # fmt: skip
            continue
        if np.all(rA[i] @ P[k + 1] <= rb[i] + INSIDE_TOL):
            out.append((i, k + 1))
        elif np.all(rA[j] @ P[k] <= rb[j] + INSIDE_TOL):
            out.append((j, k))
    return out


__all__ = ["PairConstraints", "PairProblem", "pair_constraints"]
