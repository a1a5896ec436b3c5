"""Keeping one robot clear of known moving obstacles with linear rows from its plan.

The team's separating lines (:mod:`stlctl.team.separation`) for an obstacle whose motion is
fixed: for a step ``k`` where the planned segment ``p_k -> p_{k+1}`` comes near the disc, the
line ``n·p = c`` has ``n`` the unit direction of the closest approach of the relative motion
over the step (from the obstacle to the robot) and ``c`` the obstacle's largest projection
on ``n`` over the step (at the step's ends and at any waypoint of its motion in between:
its centre moves piecewise linearly, so that is its largest projection over the whole
step).  The obstacle's trajectory is fixed, so the whole slack goes to the robot, which
keeps to its side shrunk by ``robot radius + margin + obstacle radius`` at both ends of the
step::

    -n·p_k <= -(c + shrink),   -n·p_{k+1} <= -(c + shrink)

Both ends on that side keep the whole segment there, so the robot's centre stays ``shrink``
from the disc's centre at and between samples.  The rows are linear in the robot's
positions, in the shape of the pair rows of problem (22d) (:class:`PairConstraints`), and
are stacked with them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from stlctl.corridor.pairs import PairConstraints
from stlctl.geometry import segment_approach
from stlctl.moving import MovingObstacle

NEAR = 1.0
"""Extra distance (m): a step gets a row when the plan comes closer to the disc than
required + NEAR (as :data:`stlctl.team.separation.NEAR`)."""
SOLVE_NEAR = 3.0
""":data:`NEAR` of a whole solve (``pipeline``): problem (22) moves the trajectory away from
the RRT's plan by more than 1 m within its corridor cells (retiming along the path at up to
v_max), so a step whose plan passed 1-3 m from a disc got no row and the trajectory met the
disc (the Scenario 3 crossing, seed 9: every whole solve of the remaining task failed its
self-check, "the robot hits disc1 ... 0.28 m deep", after 4 plans and 1-6 s CPU; with 3 m, 5
of 5 of those remaining tasks solved in 0.2-0.6 s CPU)."""


def _empty() -> PairConstraints:
    return PairConstraints(
        k=np.zeros(0, dtype=int),
        labels=(),
        rows_k=np.zeros(0, dtype=int),
        rows_A=np.zeros((0, 2)),
        rows_b=np.zeros(0),
        rows_pair=np.zeros(0, dtype=int),
    )


def obstacle_rows(
    plan: np.ndarray,
    obstacle: MovingObstacle,
    tau: float,
    clearance: float,
    *,
    near: float = NEAR,
) -> PairConstraints:
    """The rows that keep the robot's plan ``(K+1, 2)`` (sample ``k`` at ``k tau``) at least
    ``clearance + obstacle.radius`` from ``obstacle``'s centre at and between samples, on the
    steps where the plan comes within that plus ``near``."""
    p = np.asarray(plan, dtype=float).reshape(-1, 2)
    if len(p) < 2:
        return _empty()
    t = tau * np.arange(len(p))
    o = obstacle.position(t)
    shrink = clearance + obstacle.radius
    dist, s = segment_approach(p, o)
    steps = np.flatnonzero(dist < shrink + near)
    if not len(steps):
        return _empty()
    d = p - o
    rel = d[steps] + s[steps, None] * (d[steps + 1] - d[steps])
    norm = np.hypot(rel[:, 0], rel[:, 1])
    normals = np.zeros((len(steps), 2))
    ok = norm > 1e-12
    normals[ok] = rel[ok] / norm[ok, None]
    for j in np.flatnonzero(~ok):  # the plan meets the disc's centre: cross its motion
        w = d[steps[j] + 1] - d[steps[j]]
        cand = np.array([-w[1], w[0]]) if np.hypot(*w) > 1e-12 else np.array([1.0, 0.0])
        normals[j] = cand / np.hypot(*cand)
    bp = obstacle.breakpoints
    c = np.empty(len(steps))
    for j, k in enumerate(steps):
        inside = bp[(bp > t[k]) & (bp < t[k + 1])]
        pts = np.vstack([o[k : k + 2], obstacle.position(inside)])
        c[j] = float(np.max(pts @ normals[j]))
    b = -(c + shrink)
    S = len(steps)
    return PairConstraints(
        k=steps.astype(int),
        labels=tuple(f"clear of {obstacle.name} at step {int(k)}" for k in steps),
        rows_k=np.stack([steps, steps + 1], axis=1).reshape(-1).astype(int),
        rows_A=np.repeat(-normals, 2, axis=0).reshape(-1, 2),
        rows_b=np.repeat(b, 2),
        rows_pair=np.repeat(np.arange(S), 2),
    )


def with_moving_rows(
    rows: PairConstraints,
    plan: np.ndarray,
    obstacles: Sequence[MovingObstacle],
    tau: float,
    clearance: float,
    *,
    near: float = NEAR,
) -> PairConstraints:
    """``rows`` (a robot's pair rows, 22d) with every obstacle's :func:`obstacle_rows`
    (within ``near``) appended (pair indices renumbered; ``polygons``, ``relaxed`` and
    ``problems`` are the pair rows' own)."""
    parts = [obstacle_rows(plan, ob, tau, clearance, near=near) for ob in obstacles]
    parts = [q for q in parts if q.P]
    if not parts:
        return rows
    every = [rows, *parts]
    offsets = np.cumsum([0] + [q.P for q in every[:-1]])
    return PairConstraints(
        k=np.concatenate([q.k for q in every]).astype(int),
        labels=tuple(label for q in every for label in q.labels),
        rows_k=np.concatenate([q.rows_k for q in every]).astype(int),
        rows_A=np.concatenate([q.rows_A.reshape(-1, 2) for q in every]),
        rows_b=np.concatenate([q.rows_b for q in every]),
        rows_pair=np.concatenate(
            [q.rows_pair + off for q, off in zip(every, offsets, strict=True)]
        ).astype(int),
        polygons=rows.polygons,
        relaxed=rows.relaxed,
        problems=rows.problems,
    )


__all__ = ["NEAR", "SOLVE_NEAR", "obstacle_rows", "with_moving_rows"]
