"""Avoided regions between samples: ``check``'s segment test of the spec's forbiddings.

The STL verdict is discrete-time: it sees the samples only, so a robot that crosses a thin
avoided strip between two samples satisfies ``G[0,60] !wet`` on paper.  ``solve`` plans
such a ``G !p`` as a wall in continuous time (the planner's edges and the pairs of problem
(22) keep whole segments out of it, design decisions 2-4), and ``check`` judges it the same
way: every segment ``p_k -> p_{k+1}`` whose two samples lie in a window where the spec
forbids ``p`` must stay out of ``p``'s *interior* (touching the boundary is allowed, as
robustness ``>= 0`` allows a sample on it; depth :data:`AVOID_TOL` is tolerated).

**Forbiddings** (:func:`forbiddings`), from the top-level conjuncts of the spec (through
``&`` and nested ``G``):

- ``G[a,b] !p`` forbids ``p`` on the samples of ``[a, b]``; ``G[a,b] (!p & !q)``,
  ``G[a,b] !(p | q)``, ``G[a,b] (!p & ψ)`` forbid ``p`` (and ``q``) there too, and ``G[a,b]
  G[c,d] !p`` on ``[a + c, b + d]``;
- ``!p U[a,b] q`` (``!p`` or a forbidding as above on the left) forbids ``p`` from ``t = 0``
  up to the first sample of ``[a, b]`` where ``q`` holds (every later witness needs ``!p``
  for longer, so a crossing before the first one breaks them all); with no such sample, up
  to the window's end.

Forbiddings under ``|``, ``->``, ``F`` or inside an until's right side are not judged
between samples (whether they apply depends on the trajectory).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from stlctl.geometry import Shape, point_segment_distance, segments
from stlctl.stl.ast import Always, And, Atom, Eventually, Formula, Not, Or, Until, format_formula
from stlctl.stl.robustness import window_steps

AVOID_TOL = 1e-7
"""Depth (m) into an avoided region that a segment may reach without crossing it."""


@dataclass(frozen=True)
class Forbidding:
    """Region atom ``atom`` forbidden on samples ``k0..k1`` by the conjunct ``source``."""

    atom: str
    k0: int
    k1: int
    source: str


Signal = Callable[[Formula], np.ndarray]
"""``signal(f) -> (n,)`` robustness signal of a formula on the trajectory."""


def _held(g: Formula, lo: int, hi: int, tau: float) -> Iterable[tuple[str, int, int]]:
    """``(atom, k0, k1)``: atoms that ``g``, required at every sample ``lo..hi``, forbids."""
    match g:
        case Not(child=Atom(name=name)):
            yield name, lo, hi
        case Not(child=Or(children=cs)):
            for c in cs:
                yield from _held(Not(c), lo, hi, tau)
        case Not(child=Eventually(interval=i, child=c)):
            yield from _held(Always(i, Not(c)), lo, hi, tau)
        case And(children=cs):
            for c in cs:
                yield from _held(c, lo, hi, tau)
        case Always(interval=i, child=c):
            a, b = window_steps(i, tau)
            if a <= b:
                yield from _held(c, lo + a, hi + b, tau)


def forbiddings(conjuncts: Sequence[Formula], tau: float, signal: Signal) -> list[Forbidding]:
    """The forbiddings of the top-level ``conjuncts`` (module doc), in order."""
    out: list[Forbidding] = []
    for c in conjuncts:
        text = format_formula(c)
        if isinstance(c, Until):
            a, b = window_steps(c.interval, tau)
            rhs = signal(c.right)
            n = len(rhs)
            if a > b or a >= n:
                continue
            hits = np.flatnonzero(rhs[a : min(b, n - 1) + 1] >= 0)
            end = a + int(hits[0]) if len(hits) else min(b, n - 1)
            out.extend(Forbidding(p, k0, k1, text) for p, k0, k1 in _held(c.left, 0, end, tau))
        else:
            out.extend(Forbidding(p, k0, k1, text) for p, k0, k1 in _held(c, 0, 0, tau))
    return [f for f in out if f.k1 > f.k0]


def _entries(shape: Shape, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per segment ``a[i] -> b[i]``: the fraction ``s`` in [0, 1] where it first gets deeper
    than :data:`AVOID_TOL` into ``shape``, ``nan`` where it never does."""
    out = np.full(len(a), np.nan)
    if shape.kind == "circle":
        assert shape.center is not None and shape.radius is not None
        c = np.asarray(shape.center, dtype=float)
        r = float(shape.radius) - AVOID_TOL
        if r <= 0:
            return out
        hit = point_segment_distance(c, a, b) < r
        for i in np.flatnonzero(hit):
            d, f = b[i] - a[i], a[i] - c
            qa, qb, qc = float(d @ d), 2.0 * float(f @ d), float(f @ f) - r * r
            if qc <= 0 or qa == 0:
                out[i] = 0.0
                continue
            root = (-qb - np.sqrt(max(qb * qb - 4.0 * qa * qc, 0.0))) / (2.0 * qa)
            out[i] = float(np.clip(root, 0.0, 1.0))
        return out
    core = shape.geom.buffer(-AVOID_TOL, join_style="mitre")
    if core.is_empty:
        return out
    same = np.all(a == b, axis=1)
    hit = np.zeros(len(a), dtype=bool)
    if same.any():
        hit[same] = shapely.contains_xy(core, a[same, 0], a[same, 1])
        out[same & hit] = 0.0
    moving = np.flatnonzero(~same)
    if len(moving):
        lines = segments(a[moving], b[moving])
        touch = shapely.intersects(core, lines)
        moving, lines = moving[touch], lines[touch]
        for i, line, part in zip(moving, lines, shapely.intersection(core, lines), strict=True):
            pts = shapely.points(shapely.get_coordinates(part))
            out[i] = float(np.min(shapely.line_locate_point(line, pts, normalized=True)))
    return out


def crossings(
    found: Sequence[Forbidding],
    t: np.ndarray,
    locate: Callable[[str], tuple[np.ndarray, Shape]],
) -> list[dict[str, Any]]:
    """``{region, segment, t, enters, spec}`` of every segment that enters a region where a
    forbidding forbids it (one row per region and segment, the first forbidding's ``spec``;
    ``t`` the segment's start, ``enters`` the time it gets into the region)."""
    n = len(t)
    first: dict[tuple[str, int], str] = {}
    for f in found:
        for k in range(max(f.k0, 0), min(f.k1, n - 1)):
            first.setdefault((f.atom, k), f.source)
    by_atom: dict[str, list[int]] = {}
    for atom, k in first:
        by_atom.setdefault(atom, []).append(k)
    rows: list[dict[str, Any]] = []
    for atom, ks in by_atom.items():
        xy, shape = locate(atom)
        idx = np.asarray(sorted(ks), dtype=int)
        s = _entries(shape, xy[idx], xy[idx + 1])
        for k, frac in zip(idx, s, strict=True):
            if np.isnan(frac):
                continue
            enters = float(t[k] + frac * (t[k + 1] - t[k]))
            rows.append(
                {
                    "region": atom,
                    "segment": int(k),
                    "t": float(t[k]),
                    "enters": round(enters, 9),
                    "spec": first[(atom, int(k))],
                }
            )
    rows.sort(key=lambda r: (r["segment"], r["region"]))
    return rows


def describe(rows: Sequence[dict[str, Any]]) -> str:
    """One reason for the crossings ``rows`` (not empty)."""
    names = ", ".join(sorted({r["region"] for r in rows}))
    r = rows[0]
    return (
        f"{len(rows)} segment(s) cross avoided region(s) {names} between samples (first: "
        f"segment {r['segment']} enters {r['region']} at t = {r['enters']:g} s, against "
        f"{r['spec']})"
    )


__all__ = ["AVOID_TOL", "Forbidding", "crossings", "describe", "forbiddings"]
