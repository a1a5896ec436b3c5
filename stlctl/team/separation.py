"""Keeping two robots apart with linear rows from their plans (docs/design.md "Teams").

For a step ``k`` where the planned segments of robots ``a`` and ``b`` come near each other, a
separating line ``n·p = c`` is taken from the plan: ``n`` is the unit direction of the closest
approach of their relative motion over the step (from ``b`` to ``a``; see
:func:`stlctl.team.check.segment_approach`), ``c`` splits the plan's slack between the two.
Each robot keeps to its side shrunk by its radius plus half the separation, at both ends of
the step::

    a:  -n·p_k <= -(c + r_a + sep/2),   -n·p_{k+1} <= -(c + r_a + sep/2)
    b:   n·p_k <=   c - r_b - sep/2,      n·p_{k+1} <=   c - r_b - sep/2

Both robots move linearly over the step with the same parameter ``s``, so these rows give
``n·(p_a(s) - p_b(s)) >= r_a + r_b + sep`` for every ``s`` in ``[0, 1]``: whole segments stay
apart, not only samples.  The rows are linear in each robot's own positions (convex, like the
corridor of Alg. 3), in the shape of the satisfaction-pair rows of problem (22d)
(:class:`stlctl.corridor.PairConstraints`: row ``i`` reads ``A[i] @ p_{k[i]} <= b[i]``), so a
per-robot problem (22) can stack them with its pairs.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Collection, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from stlctl.corridor import PairConstraints
from stlctl.optimise.rows import unique
from stlctl.team.check import segment_approach

NEAR = 1.0
"""Default extra distance (m): a step gets a line when the plans come closer than
required + NEAR; ``math.inf`` gives every step one."""


@dataclass(frozen=True, eq=False)
class SeparatingLines:
    """The lines between robots ``a`` and ``b``: per step in ``steps``, ``normals`` ``(S, 2)``
    (unit, from b towards a) and ``offsets`` ``(S,)`` (the line ``n·p = c``); ``shrink_a``,
    ``shrink_b`` how far each robot keeps from the line (its radius + separation / 2)."""

    a: str
    b: str
    steps: np.ndarray
    normals: np.ndarray
    offsets: np.ndarray
    shrink_a: float
    shrink_b: float

    @property
    def required(self) -> float:
        return self.shrink_a + self.shrink_b


def separating_lines(
    plan_a: np.ndarray,
    plan_b: np.ndarray,
    radius_a: float,
    radius_b: float,
    separation: float = 0.0,
    *,
    near: float = NEAR,
    share_a: float = 0.5,
    names: tuple[str, str] = ("a", "b"),
    steps: np.ndarray | None = None,
) -> SeparatingLines:
    """The separating line of every step where the plans come closer than ``required + near``
    (``required = radius_a + radius_b + separation``), or of exactly the steps ``steps``
    (``0..K-1``) when given (a repair's, :func:`conflicts`).

    ``plan_a``, ``plan_b``: ``(K+1, 2)`` planned positions.  ``share_a`` is the fraction of
    the plan's slack (``gap - required``) left to robot ``a`` (0.5 balanced; 1 when ``b`` is
    fixed, so that ``b``'s plan lies exactly on its bound).
    """
    pa = np.asarray(plan_a, dtype=float).reshape(-1, 2)
    pb = np.asarray(plan_b, dtype=float).reshape(-1, 2)
    if pa.shape != pb.shape or len(pa) < 2:
        raise ValueError(f"plans must both be (K+1, 2) with K >= 1, got {pa.shape}, {pb.shape}")
    shrink_a, shrink_b = radius_a + 0.5 * separation, radius_b + 0.5 * separation
    required = shrink_a + shrink_b
    dist, s = segment_approach(pa, pb)
    if steps is None:
        steps = np.flatnonzero(dist < required + near)
    else:
        steps = unique(np.asarray(steps, dtype=int))
        if len(steps) and (steps[0] < 0 or steps[-1] >= len(dist)):
            raise ValueError(f"steps must lie in 0..{len(dist) - 1}")
    d = pa - pb
    rel = d[steps] + s[steps, None] * (d[steps + 1] - d[steps])
    norm = np.hypot(rel[:, 0], rel[:, 1])
    normals = np.zeros((len(steps), 2))
    ok = norm > 1e-12
    normals[ok] = rel[ok] / norm[ok, None]
    if (~ok).any():  # the plans meet: fall back to the perpendicular of the relative motion
        w = d[steps + 1] - d[steps]
        mid_a = 0.5 * (pa[steps] + pa[steps + 1]) - 0.5 * (pb[steps] + pb[steps + 1])
        for j in np.flatnonzero(~ok):
            cand = np.array([-w[j, 1], w[j, 0]])
            if np.hypot(*cand) <= 1e-12:
                cand = mid_a[j] if np.hypot(*mid_a[j]) > 1e-12 else np.array([1.0, 0.0])
            normals[j] = cand / np.hypot(*cand)
    ka, kb = steps, steps + 1
    proj_a = np.minimum(
        np.einsum("ij,ij->i", normals, pa[ka]), np.einsum("ij,ij->i", normals, pa[kb])
    )
    proj_b = np.maximum(
        np.einsum("ij,ij->i", normals, pb[ka]), np.einsum("ij,ij->i", normals, pb[kb])
    )
    slack = proj_a - proj_b - required  # < 0 where the plans themselves are too close
    c = proj_a - shrink_a - share_a * slack
    return SeparatingLines(
        names[0], names[1], steps.astype(int), normals, c, float(shrink_a), float(shrink_b)
    )


def rows_for(lines: SeparatingLines, robot: str) -> PairConstraints:
    """The rows of ``lines`` that robot ``robot`` (``lines.a`` or ``lines.b``) must keep, as a
    :class:`~stlctl.corridor.PairConstraints` (one pair per step, rows on ``p_k``, ``p_{k+1}``)."""
    if robot == lines.a:
        A = -lines.normals
        b = -(lines.offsets + lines.shrink_a)
    elif robot == lines.b:
        A = lines.normals
        b = lines.offsets - lines.shrink_b
    else:
        raise KeyError(f"robot {robot!r} is neither {lines.a!r} nor {lines.b!r}")
    other = lines.b if robot == lines.a else lines.a
    S = len(lines.steps)
    return PairConstraints(
        k=lines.steps.copy(),
        labels=tuple(f"apart from {other} at step {int(k)}" for k in lines.steps),
        rows_k=np.stack([lines.steps, lines.steps + 1], axis=1).reshape(-1),
        rows_A=np.repeat(A, 2, axis=0).reshape(-1, 2),
        rows_b=np.repeat(b, 2),
        rows_pair=np.repeat(np.arange(S), 2),
    )


def stack(parts: Sequence[PairConstraints]) -> PairConstraints:
    """Several :class:`~stlctl.corridor.PairConstraints` as one (pair indices renumbered)."""
    parts = [p for p in parts if p.P or len(p.rows_k)]
    if not parts:
        return PairConstraints(
            k=np.zeros(0, dtype=int),
            labels=(),
            rows_k=np.zeros(0, dtype=int),
            rows_A=np.zeros((0, 2)),
            rows_b=np.zeros(0),
            rows_pair=np.zeros(0, dtype=int),
        )
    offsets = np.cumsum([0] + [p.P for p in parts[:-1]])
    return PairConstraints(
        k=np.concatenate([p.k for p in parts]).astype(int),
        labels=tuple(itertools.chain.from_iterable(p.labels for p in parts)),
        rows_k=np.concatenate([p.rows_k for p in parts]).astype(int),
        rows_A=np.concatenate([p.rows_A for p in parts]),
        rows_b=np.concatenate([p.rows_b for p in parts]),
        rows_pair=np.concatenate([p.rows_pair + o for p, o in zip(parts, offsets, strict=True)]),
        polygons=tuple(itertools.chain.from_iterable(p.polygons for p in parts)),
    )


def team_rows(
    plans: Mapping[str, np.ndarray],
    radii: Mapping[str, float],
    separation: float,
    *,
    near: float = NEAR,
    fixed: Collection[str] = (),
) -> dict[str, PairConstraints]:
    """Rows for every robot of a team against every other (robots in ``fixed`` are already
    final: the others get all the slack, and they get no rows)."""
    names = list(plans)
    per: dict[str, list[PairConstraints]] = {r: [] for r in names}
    for a, b in itertools.combinations(names, 2):
        if a in fixed and b in fixed:
            continue
        share = 1.0 if b in fixed else 0.0 if a in fixed else 0.5
        lines = separating_lines(
            plans[a],
            plans[b],
            radii[a],
            radii[b],
            separation,
            near=near,
            share_a=share,
            names=(a, b),
        )
        if a not in fixed:
            per[a].append(rows_for(lines, a))
        if b not in fixed:
            per[b].append(rows_for(lines, b))
    return {r: stack(ps) for r, ps in per.items() if r not in fixed}


def conflicts(
    paths: Mapping[str, np.ndarray],
    required: Callable[[str, str], float],
    near: float = 0.0,
    window: int = 0,
) -> dict[tuple[str, str], np.ndarray]:
    """Per pair ``(a, b)`` (in the order of ``paths``) whose refined paths come closer than
    ``required(a, b) + near`` over some step (at or between samples, as
    :func:`stlctl.team.check.pair_approaches` measures), those steps ``k`` (of ``k -> k+1``)
    grown by ``window`` steps either side: where a repair adds separating lines."""
    names = list(paths)
    pos = {r: np.asarray(paths[r], dtype=float)[:, :2] for r in names}
    out: dict[tuple[str, str], np.ndarray] = {}
    for a, b in itertools.combinations(names, 2):
        dist, _ = segment_approach(pos[a], pos[b])
        hit = np.flatnonzero(dist < required(a, b) + near)
        if not len(hit):
            continue
        if window > 0:
            hit = (hit[:, None] + np.arange(-window, window + 1)[None]).reshape(-1)
            hit = hit[(hit >= 0) & (hit < len(dist))]
        out[(a, b)] = unique(hit)
    return out


__all__ = [
    "NEAR",
    "SeparatingLines",
    "conflicts",
    "rows_for",
    "separating_lines",
    "stack",
    "team_rows",
]
