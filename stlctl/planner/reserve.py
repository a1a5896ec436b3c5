"""A space-time index of other robots' timed plans (teams, issue 23): the check that a
space-time RRT edge keeps clear of every moving disc, at a cost that does not grow with
the number of discs far from the edge.

The plans are stacked once into one array ``(M, N, 2)`` (each padded with its last position:
after its plan a robot stays; a NaN position is a disc absent at that step, as a start
reservation is after it ends), and cut into time slices of :data:`SLICE` steps; per slice and
disc the bounding box of the disc's positions, grown by its radius.  An edge
``(p0, k0) -> (p1, k1)`` first keeps the discs whose boxes in the slices it spans meet its
own box, then measures only those exactly: the closest approach of two points moving
linearly over each step (the same test as :func:`stlctl.geometry.segment_approach`, at and
between the grid steps), all candidates in one array operation.

:func:`staging_region` is where a team robot waits for its next goal's window: a band of free
space next to the goal rather than the goal itself, so that robots waiting for one shared goal
(all of a Sequence team wait for g1's window) do not fill it for those inside the window.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import shapely
import shapely.ops
from shapely.geometry import Point
from shapely.geometry.base import BaseGeometry

from stlctl.regions import PlanRegion, plan_region

SLICE = 4
"""Steps per time slice of the index (a slice's box covers the disc's motion in it)."""

ESCAPE_STEPS = 5
"""Steps :meth:`SpaceTimeIndex.escapes` looks ahead: a robot that cannot keep clear of the
discs for this long from where it is has no way on, and a tree grown from there is wasted."""

ESCAPE_HEADINGS = 12
"""Directions of the moves :meth:`SpaceTimeIndex.escapes` tries each step (and a hold)."""

DENSE_MAX = 4096
"""Disc-steps an edge's check measures all at once; a longer one (a long hold among many
robots) first keeps only the discs whose slice boxes meet it (:meth:`SpaceTimeIndex.clear`)."""

ESCAPE_KEEP = 48
"""Positions :meth:`SpaceTimeIndex.escapes` keeps per step (the spread-out first ones)."""


class SpaceTimeIndex:
    """Moving discs (positions per step, keep-out radius) indexed by time slice."""

    def __init__(self, positions: Sequence[np.ndarray], radii: Sequence[float]) -> None:
        self.m = len(positions)
        n = max((len(p) for p in positions), default=1)
        P = np.empty((self.m, n, 2))
        for i, p in enumerate(positions):
            p = np.asarray(p, dtype=float).reshape(-1, 2)
            P[i, : len(p)] = p
            P[i, len(p) :] = p[-1]
        self.P = P
        self.n = n
        self.r = np.asarray(radii, dtype=float).reshape(self.m)
        nb = -(-n // SLICE)
        pad = nb * SLICE + 1 - n  # slice b covers steps b*SLICE .. (b+1)*SLICE inclusive
        Q = np.concatenate([P, np.repeat(P[:, -1:], pad, axis=1)], axis=1) if self.m else P
        lo = np.empty((self.m, nb, 2))
        hi = np.empty((self.m, nb, 2))
        for b in range(nb):
            seg = Q[:, b * SLICE : (b + 1) * SLICE + 1]
            lo[:, b] = np.fmin.reduce(seg, axis=1)  # NaN (absent) ignored, all-NaN: NaN
            hi[:, b] = np.fmax.reduce(seg, axis=1)
        g = self.r[:, None, None]
        self.lo, self.hi = lo - g, hi + g
        self.nb = nb
        self.Px = np.ascontiguousarray(P[..., 0])  # (m, n) each: the dense check's operands
        self.Py = np.ascontiguousarray(P[..., 1])
        self.r2 = self.r**2

    def _slice(self, k: int) -> int:
        return min(max(k, 0) // SLICE, self.nb - 1)

    def candidates(self, p0: np.ndarray, k0: int, p1: np.ndarray, k1: int) -> np.ndarray:
        """Indices of discs whose slice boxes over ``[k0, k1]`` meet the edge's box."""
        if self.m == 0:
            return np.zeros(0, dtype=np.int64)
        b0, b1 = self._slice(k0), self._slice(k1)
        elo = np.minimum(p0, p1)
        ehi = np.maximum(p0, p1)
        lo = self.lo[:, b0 : b1 + 1]
        hi = self.hi[:, b0 : b1 + 1]
        meet = (lo[..., 0] <= ehi[0]) & (hi[..., 0] >= elo[0])
        meet &= (lo[..., 1] <= ehi[1]) & (hi[..., 1] >= elo[1])
        return np.flatnonzero(meet.any(axis=1))

    def clear_steps(self, p0: np.ndarray, p1: np.ndarray, k: int) -> np.ndarray:
        """For ``n`` one-step moves ``p0[i] -> p1[i]`` over the step ``k -> k + 1`` (``(n, 2)``
        each), whether each keeps every disc's radius at and between the two steps."""
        p0 = np.asarray(p0, dtype=float).reshape(-1, 2)
        p1 = np.asarray(p1, dtype=float).reshape(-1, 2)
        if self.m == 0:
            return np.ones(len(p0), dtype=bool)
        last = self.n - 1
        ka, kb = min(max(k, 0), last), min(max(k + 1, 0), last)
        ax = p0[:, :1] - self.Px[None, :, ka]  # (n, m)
        ay = p0[:, 1:] - self.Py[None, :, ka]
        bx = p1[:, :1] - self.Px[None, :, kb]
        by = p1[:, 1:] - self.Py[None, :, kb]
        return ~_near(ax, ay, bx, by, self.r2[None]).any(axis=1)

    def escapes(self, p: np.ndarray, k: int, step: float, steps: int = ESCAPE_STEPS) -> bool:
        """Whether a robot at ``p`` at step ``k``, moving at most ``step`` m per step, can keep
        clear of the discs for ``steps`` steps: a beam search over holds and moves in
        :data:`ESCAPE_HEADINGS` directions at full and half ``step`` (free space is not
        looked at).  A necessary condition for any way on from ``(p, k)``; ``False`` means a
        disc runs the robot down whatever it does, up to the lattice's resolution."""
        if self.m == 0 or k >= self.n - 1 + steps:
            return bool(self.m == 0 or self.clear(p, k, p, k))
        ang = np.linspace(0.0, 2 * np.pi, ESCAPE_HEADINGS, endpoint=False)
        unit = np.c_[np.cos(ang), np.sin(ang)]
        moves = np.r_[np.zeros((1, 2)), step * unit, 0.5 * step * unit]  # (1 + 2H, 2)
        pos = np.asarray(p, dtype=float).reshape(1, 2)
        for j in range(steps):
            nxt = (pos[:, None, :] + moves[None]).reshape(-1, 2)
            src = np.repeat(pos, len(moves), axis=0)
            ok = self.clear_steps(src, nxt, k + j)
            if not ok.any():
                return False
            nxt = nxt[ok]
            cell = np.round(nxt / max(0.5 * step, 1e-9)).astype(np.int64)  # one per cell
            _, first = np.unique(cell, axis=0, return_index=True)
            pos = nxt[np.sort(first)[:ESCAPE_KEEP]]
        return True

    def clear(self, p0: np.ndarray, k0: int, p1: np.ndarray, k1: int) -> bool:
        """Whether the edge (linear over the steps ``k0..k1``, a hold when ``p0 == p1``) keeps
        each disc's radius from its robot at every step and between steps.

        Every disc is measured at every step of the edge at once (:func:`_near`); only for
        an edge long enough that this is more than :data:`DENSE_MAX` measurements are the
        discs first cut to those whose slice boxes meet the edge's own box in some slice
        of its steps (a long hold is measured only against the robots that come near it)."""
        if self.m == 0:
            return True
        x0, y0, x1, y1 = float(p0[0]), float(p0[1]), float(p1[0]), float(p1[1])
        last = self.n - 1
        if k1 <= k0:  # a point at one step
            k = min(max(k0, 0), last)
            dx, dy = x0 - self.Px[:, k], y0 - self.Py[:, k]
            return not bool((dx * dx + dy * dy < self.r2).any())
        a = max(k0, 0)
        rows = None if self.m * (k1 - a + 1) <= DENSE_MAX else self._meeting(p0, k0, p1, k1)
        if rows is not None and len(rows) == 0:
            return True
        Px = self.Px if rows is None else self.Px[rows]
        Py = self.Py if rows is None else self.Py[rows]
        r2 = self.r2 if rows is None else self.r2[rows]
        if k1 <= last:
            ox, oy = Px[:, a : k1 + 1], Py[:, a : k1 + 1]
        else:  # after its plan a disc stays at its last position
            ks = np.minimum(np.arange(a, k1 + 1), last)
            ox, oy = Px[:, ks], Py[:, ks]
        s = np.arange(a - k0, k1 - k0 + 1) / float(k1 - k0)
        dx = (x0 + s * (x1 - x0)) - ox  # (m, steps + 1)
        dy = (y0 + s * (y1 - y0)) - oy
        d2 = dx * dx + dy * dy
        r2 = r2[:, None]
        if (d2 < r2).any():  # at a step (most blocked edges end here)
            return False
        ax, ay, da = dx[:, :-1], dy[:, :-1], d2[:, :-1]
        wx, wy = dx[:, 1:] - ax, dy[:, 1:] - ay
        ww = wx * wx + wy * wy
        dw = ax * wx + ay * wy
        inner = (dw < 0.0) & (-dw < ww)  # closest strictly inside the step (NaN: never)
        if not inner.any():
            return True
        low = da - np.where(inner, dw * dw / np.where(inner, ww, 1.0), 0.0)
        return not bool((inner & (low < r2)).any())

    def _meeting(self, p0: np.ndarray, k0: int, p1: np.ndarray, k1: int) -> np.ndarray:
        """The discs whose slice box meets the edge's own box over that slice's steps in
        some slice of ``k0..k1``."""
        p0 = np.asarray(p0, dtype=float)
        p1 = np.asarray(p1, dtype=float)
        b0, b1 = self._slice(k0), self._slice(k1)
        bs = np.arange(b0, b1 + 1)
        ka = np.maximum(k0, bs * SLICE)
        kb = np.minimum(k1, (bs + 1) * SLICE)
        kb[-1] = k1  # the last slice holds the discs' last positions on to any later step
        span = float(k1 - k0)
        ea = p0 + ((ka - k0) / span)[:, None] * (p1 - p0)
        eb = p0 + ((kb - k0) / span)[:, None] * (p1 - p0)
        elo, ehi = np.minimum(ea, eb), np.maximum(ea, eb)  # (B, 2)
        lo, hi = self.lo[:, b0 : b1 + 1], self.hi[:, b0 : b1 + 1]  # (m, B, 2)
        meet = (lo[..., 0] <= ehi[:, 0]) & (hi[..., 0] >= elo[:, 0])
        meet &= (lo[..., 1] <= ehi[:, 1]) & (hi[..., 1] >= elo[:, 1])
        return np.flatnonzero(meet.any(axis=1))


def _near(
    ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray, r2: np.ndarray
) -> np.ndarray:
    """Per step, whether two points moving linearly over it, their difference going from
    ``(ax, ay)`` to ``(bx, by)``, come closer than ``sqrt(r2)`` at either end or between (the
    closest approach of :func:`stlctl.geometry.segment_approach`).  A difference that is NaN
    at one end (a disc absent there) is measured at the other end only; NaN at both: apart."""
    da = ax * ax + ay * ay
    db = bx * bx + by * by
    near = (da < r2) | (db < r2)
    wx, wy = bx - ax, by - ay
    ww = wx * wx + wy * wy
    dw = ax * wx + ay * wy
    inner = (dw < 0.0) & (-dw < ww)  # the closest approach lies strictly inside the step
    if inner.any():
        low = da - np.where(inner, dw * dw / np.where(inner, ww, 1.0), 0.0)
        near |= inner & (low < r2)
    return near


def staging_region(
    goal: PlanRegion, p: np.ndarray, stage: float, body: float, margin: float, free: BaseGeometry
) -> PlanRegion | None:
    """Free space (``free``) within ``stage`` m of ``goal`` but more than ``body`` (the robot's
    radius plus the margin) outside it, on the side facing ``p`` (within ``2 * stage`` of the
    goal's point nearest ``p``), shrunk by ``margin``; ``None`` when that is empty.  Only where
    a robot waits changes: its target is still met inside ``goal`` in the target's window.

    A ``goal`` of most of the free space (a team's parking outside its goals, ``G !(g0 |
    g1)``) is no crowded goal: the spot is inside it, ``stage`` m clear of the rest (the goals),
    so that parked robots do not ring a goal others still have to reach."""
    exact = goal.exact
    if exact.is_empty or stage <= 0:
        return None
    if exact.area > 0.5 * free.area:  # most of the space (parking outside the goals): wait
        away = exact.intersection(free).difference(free.difference(exact).buffer(stage))
        if away.is_empty or away.area <= 1e-6:  # well inside it, out of the goals' way
            return None
        out = plan_region(f"{goal.label} (parking)", away, margin, free)
        return out if out.sampler is not None else None
    near = shapely.ops.nearest_points(exact, Point(float(p[0]), float(p[1])))[0]
    band = exact.buffer(stage).difference(exact.buffer(body))
    band = band.intersection(near.buffer(2 * stage)).intersection(free)
    if band.is_empty or band.area <= 1e-6:
        return None
    out = plan_region(f"{goal.label} (waiting)", band, margin, free)
    return out if out.sampler is not None else None


def in_a_passage(region: PlanRegion, free: BaseGeometry, half: float) -> bool:
    """Whether every point of ``region`` (a waiting band, :func:`staging_region`) lies in a
    passage of the free space narrower than ``2 * half`` (no point of it is ``half`` clear of
    the free space's edge): a robot waiting there blocks the way of any robot that has to pass
    (the band of a goal inside a corridor is the corridor itself: corridor-3's meeting)."""
    if half <= 0:
        return False
    core = shapely.buffer(free, -half)
    return bool(core.is_empty or not shapely.intersects(core, region.exact))


def room_region(p: np.ndarray, stage: float, free: BaseGeometry) -> PlanRegion | None:
    """Free space within ``stage`` m of ``p``: where a team robot that cannot wait at ``p``
    (another robot passes there) may wait instead; ``None`` when empty."""
    if stage <= 0:
        return None
    disc = Point(float(p[0]), float(p[1])).buffer(stage).intersection(free)
    if disc.is_empty or disc.area <= 1e-6:
        return None
    out = plan_region("room to wait", disc, 0.0, free)
    return out if out.sampler is not None else None


__all__ = [
    "DENSE_MAX",
    "ESCAPE_HEADINGS",
    "ESCAPE_KEEP",
    "ESCAPE_STEPS",
    "SLICE",
    "SpaceTimeIndex",
    "room_region",
    "staging_region",
]
