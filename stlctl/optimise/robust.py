"""Pair rows for ``optimizer.objective: robust``: pairs deeper inside their regions.

The robustness of a reached region is the distance of the robot inside it, so raising the
margin of the pair rows (22d) raises it (design decision 5).  With ``optimizer.robustness``
``r`` every pair's region is shrunk by ``r`` where the region is deep enough, else by the
largest margin it allows (:data:`DEPTH_SHARE` of its depth, the radius of the largest disc
inside it); without ``r`` the target is :data:`ROBUST_CAP`, capped the same way.  Never less
than ``optimizer.margin``.  Where the plan's point ``Γ(k)`` is nearer the boundary than the
margin, the rows are built around the nearest point of the shrunk region instead, so the
optimiser is asked to reach deeper than the plan went (the warm start then breaks the pair
rows there; problem (22) decides, and the monitor checks the result as always).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import shapely
import shapely.ops
from shapely.geometry.base import BaseGeometry

from stlctl.corridor import PairConstraints, pair_constraints
from stlctl.geometry import shrink_polygon
from stlctl.pairs import SatisfactionPair
from stlctl.stitch import GlobalPlan

if TYPE_CHECKING:
    from stlctl.mission import Mission

ROBUST_CAP = 0.5
"""Robustness (m) that ``robust`` aims for when ``optimizer.robustness`` is not given."""
DEPTH_SHARE = 0.9
"""Share of a region's depth a pair margin may use (a set of positive size stays)."""
OBJECTIVES = ("smooth", "time", "robust")


def depth(region: BaseGeometry, *, upto: float, tol: float = 1e-4) -> float:
    """The largest ``m <= upto`` with the region shrunk by ``m`` non-empty (bisection)."""
    if region.is_empty:
        return 0.0
    if not shrink_polygon(region, upto).is_empty:
        return upto
    lo, hi = 0.0, upto
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if shrink_polygon(region, mid).is_empty:
            hi = mid
        else:
            lo = mid
    return lo


def pair_margins(
    pairs: tuple[SatisfactionPair, ...], margin: float, target: float
) -> dict[bytes, float]:
    """The margin of each pair region (normalised WKB -> metres): ``target`` where the region
    is deep enough, else :data:`DEPTH_SHARE` of its depth, never below ``margin``."""
    out: dict[bytes, float] = {}
    for p in pairs:
        key = shapely.to_wkb(shapely.normalize(p.region))
        if key not in out:
            d = depth(p.region, upto=target / DEPTH_SHARE)
            out[key] = max(margin, min(target, DEPTH_SHARE * d))
    return out


def _deeper(P: np.ndarray, pairs: list[SatisfactionPair], region: BaseGeometry, m: float) -> None:
    """Move ``P[k]`` of each pair onto the region shrunk by ``m`` (slightly more) if outside."""
    inner = shrink_polygon(region, m * 1.02 + 1e-6)
    if inner.is_empty:
        inner = shrink_polygon(region, m)
    if inner.is_empty:
        return
    for p in pairs:
        q = shapely.Point(P[p.k])
        if not inner.covers(q):
            near = shapely.ops.nearest_points(inner, q)[0]
            P[p.k] = (near.x, near.y)


def _merge(parts: list[tuple[list[int], PairConstraints]]) -> PairConstraints:
    """One :class:`PairConstraints` from per-region ones (``index`` maps back to the input)."""
    ks, labels, rk, rA, rb, rp, polys, relaxed, problems = [], [], [], [], [], [], [], [], []
    n = 0
    for index, pc in parts:
        ks.append(pc.k)
        labels.extend(pc.labels)
        rk.append(pc.rows_k)
        rA.append(pc.rows_A.reshape(-1, 2))
        rb.append(pc.rows_b)
        rp.append(pc.rows_pair + n)
        polys.extend(pc.polygons)
        relaxed.extend(i + n for i in pc.relaxed)
        problems.extend(type(pr)(index[pr.index], pr.k, pr.label, pr.message) for pr in pc.problems)
        n += pc.P
    cat = np.concatenate
    return PairConstraints(
        k=cat(ks) if ks else np.empty(0, dtype=np.int64),
        labels=tuple(labels),
        rows_k=cat(rk) if rk else np.empty(0, dtype=np.int64),
        rows_A=cat(rA) if rA else np.empty((0, 2)),
        rows_b=cat(rb) if rb else np.empty(0),
        rows_pair=cat(rp) if rp else np.empty(0, dtype=np.int64),
        polygons=tuple(polys),
        relaxed=tuple(relaxed),
        problems=tuple(problems),
    )


def robust_target(mission: Mission) -> float:
    """The robustness ``robust`` aims for: ``optimizer.robustness``, else :data:`ROBUST_CAP`."""
    r = mission.optimizer.robustness
    return ROBUST_CAP if r is None else float(r)


def pair_rows(
    mission: Mission, pairs: tuple[SatisfactionPair, ...], positions: np.ndarray
) -> PairConstraints:
    """The pair rows (22d) for the mission's objective: ``optimizer.margin`` for ``smooth``
    and ``time`` (:func:`~stlctl.corridor.pair_constraints` as always); per-region margins
    towards the target for ``robust`` (module docstring)."""
    margin = float(mission.optimizer.margin)
    geom = mission.workspace.geom
    if getattr(mission.optimizer, "objective", "smooth") != "robust" or not pairs:
        return pair_constraints(pairs, positions, geom, margin)
    margins = pair_margins(pairs, margin, max(margin, robust_target(mission)))
    groups: dict[bytes, list[int]] = {}
    for i, p in enumerate(pairs):
        groups.setdefault(shapely.to_wkb(shapely.normalize(p.region)), []).append(i)
    parts = []
    for key, index in groups.items():
        sub = [pairs[i] for i in index]
        P = np.array(positions, dtype=float, copy=True)
        _deeper(P, sub, sub[0].region, margins[key])
        parts.append((index, pair_constraints(sub, P, geom, margins[key])))
    return _merge(parts)


def objective_info(mission: Mission, plan: GlobalPlan, rows: PairConstraints) -> dict[str, Any]:
    """``report.json``'s ``optimiser.objective``; for ``time`` the plan's last pair time (s);
    for ``robust`` the robustness asked for and the margin of each region's pair rows (the
    pairs that had to fall back to margin 0 are in ``pairs_without_margin`` as always)."""
    objective = getattr(mission.optimizer, "objective", "smooth")
    out: dict[str, Any] = {"objective": objective}
    if objective == "time" and plan.pairs:
        out["last_pair_time"] = round(max(p.k for p in plan.pairs) * mission.tau, 9)
    if objective == "robust":
        margin = float(mission.optimizer.margin)
        target = max(margin, robust_target(mission))
        out["robustness_target"] = target
        by_key = pair_margins(plan.pairs, margin, target)
        out["pair_margins"] = {
            p.label: round(by_key[shapely.to_wkb(shapely.normalize(p.region))], 6)
            for p in plan.pairs
        }
    return out


__all__ = [
    "DEPTH_SHARE",
    "OBJECTIVES",
    "ROBUST_CAP",
    "depth",
    "objective_info",
    "pair_margins",
    "pair_rows",
    "robust_target",
]
