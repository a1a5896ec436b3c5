"""Moving obstacles: discs that follow a constant velocity or timed waypoints.

A :class:`MovingObstacle` is a disc of ``radius`` whose centre moves piecewise linearly
through ``points`` at ``times`` (a constant velocity is two breakpoints, extrapolated; timed
waypoints hold at their first and last point).  ``sensing`` says when a robot learns of it:
``None`` means known from the start; a range means revealed the first time the robot's
centre comes within ``sensing`` of the disc's edge (:func:`revealed_at`).

:func:`clearance` is ``check``'s judge: the least distance between a robot's straight
segments ``p_k -> p_{k+1}`` (design decision 3) and the disc's centre, *exactly* between
samples — the two motions are merged on the union of the trajectory's sample times and the
obstacle's breakpoints, where both are linear, and the closest approach of two linearly
moving points is taken per piece (:func:`stlctl.geometry.segment_approach`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from stlctl.geometry import segment_approach


@dataclass(frozen=True, eq=False)
class MovingObstacle:
    """A disc of ``radius`` (m) through ``points`` ``(M, 2)`` at increasing ``times`` ``(M,)``.

    With ``extrapolate`` the last piece's velocity continues for ever in both directions (a
    constant velocity); otherwise the disc waits at its first point before ``times[0]`` and
    at its last after ``times[-1]``.
    """

    name: str
    radius: float
    times: np.ndarray
    points: np.ndarray
    extrapolate: bool = False
    sensing: float | None = None

    def __post_init__(self) -> None:
        t = np.asarray(self.times, dtype=float).reshape(-1)
        p = np.asarray(self.points, dtype=float).reshape(-1, 2)
        if len(t) != len(p) or len(t) == 0:
            raise ValueError("a moving obstacle needs as many times as points, at least one")
        if np.any(np.diff(t) <= 0):
            raise ValueError("a moving obstacle's times must increase")
        object.__setattr__(self, "times", t)
        object.__setattr__(self, "points", p)

    @classmethod
    def constant_velocity(
        cls,
        name: str,
        radius: float,
        start: tuple[float, float],
        velocity: tuple[float, float],
        sensing: float | None = None,
    ) -> MovingObstacle:
        """A disc at ``start`` at t = 0 moving with ``velocity`` (m/s) for ever."""
        p0 = np.asarray(start, dtype=float)
        p1 = p0 + np.asarray(velocity, dtype=float)
        return cls(name, float(radius), np.array([0.0, 1.0]), np.stack([p0, p1]), True, sensing)

    @property
    def breakpoints(self) -> np.ndarray:
        """The times where the motion may change direction (none beyond them if extrapolated)."""
        return self.times if len(self.times) > 2 or not self.extrapolate else self.times[:0]

    def position(self, t: np.ndarray | float) -> np.ndarray:
        """Centres ``(N, 2)`` at times ``t`` ``(N,)`` (a scalar gives ``(1, 2)``)."""
        tt = np.atleast_1d(np.asarray(t, dtype=float))
        if len(self.times) == 1:
            return np.repeat(self.points, len(tt), axis=0)
        if self.extrapolate and len(self.times) == 2:
            (t0, t1), (p0, p1) = self.times, self.points
            return p0 + ((tt - t0) / (t1 - t0))[:, None] * (p1 - p0)
        x = np.interp(tt, self.times, self.points[:, 0])
        y = np.interp(tt, self.times, self.points[:, 1])
        return np.c_[x, y]

    def steps(self, tau: float, n: int, t0: float = 0.0) -> np.ndarray:
        """Centres ``(n, 2)`` at ``t0 + k tau``, k = 0..n-1 (the planner's grid)."""
        return self.position(t0 + tau * np.arange(n))

    def seen(self) -> MovingObstacle:
        """The same obstacle once a sensor has revealed it: known (``sensing`` None)."""
        return MovingObstacle(self.name, self.radius, self.times, self.points, self.extrapolate)

    def shifted(self, dt: float) -> MovingObstacle:
        """The same motion seen from a clock that starts ``dt`` seconds later."""
        return MovingObstacle(
            self.name, self.radius, self.times - dt, self.points, self.extrapolate, self.sensing
        )


def known(obstacles: Sequence[MovingObstacle]) -> tuple[MovingObstacle, ...]:
    """The obstacles known from the start (``sensing`` None): what the online
    :class:`~stlctl.online.Replanner` knows before its sensor reveals any other.

    ``solve`` and ``check`` do not use this: ``solve`` is offline and the mission file says
    where every disc goes, so both take *all* of a mission's ``moving_obstacles`` (design
    §1); the Replanner hands ``solve`` a mission holding only the discs it knows."""
    return tuple(o for o in obstacles if o.sensing is None)


def _merged(t: np.ndarray, extra: np.ndarray) -> np.ndarray:
    inside = extra[(extra > t[0]) & (extra < t[-1])]
    m = np.sort(np.r_[t, inside])  # np.unique, without its numpy.ma import (~25 ms)
    return m[np.r_[True, m[1:] != m[:-1]]]


def approach(
    obstacle: MovingObstacle, t: np.ndarray, positions: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Per robot segment ``k`` (``t[k] -> t[k+1]``, straight, at constant speed): the least
    centre distance to ``obstacle`` over the segment and the time it is reached.

    ``t`` ``(N,)`` increasing, ``positions`` ``(N, 2)``.  For ``N == 1``, the distance at
    ``t[0]``.
    """
    t = np.asarray(t, dtype=float).reshape(-1)
    P = np.asarray(positions, dtype=float).reshape(-1, 2)
    if len(t) == 1:
        d = obstacle.position(t) - P
        return np.hypot(d[:, 0], d[:, 1]), t.copy()
    T = _merged(t, obstacle.breakpoints)
    robot = np.c_[np.interp(T, t, P[:, 0]), np.interp(T, t, P[:, 1])]
    dist, s = segment_approach(robot, obstacle.position(T))
    when = T[:-1] + s * np.diff(T)
    seg = np.searchsorted(t, T[:-1], side="right") - 1  # the robot segment of each piece
    seg = np.clip(seg, 0, len(t) - 2)
    out = np.full(len(t) - 1, math.inf)
    at = np.zeros(len(t) - 1)
    order = np.lexsort((dist, seg))  # per segment, its smallest piece first
    first = np.r_[True, seg[order][1:] != seg[order][:-1]]
    pick = order[first]
    out[seg[pick]] = dist[pick]
    at[seg[pick]] = when[pick]
    return out, at


def clearance(
    obstacle: MovingObstacle, t: np.ndarray, positions: np.ndarray, radius: float
) -> tuple[np.ndarray, np.ndarray]:
    """Per robot segment: the least gap between the robot's footprint (a disc of ``radius``)
    and the obstacle's disc, at and between samples (negative: they overlap), and when."""
    dist, at = approach(obstacle, t, positions)
    return dist - radius - obstacle.radius, at


def collisions(
    obstacles: tuple[MovingObstacle, ...] | list[MovingObstacle],
    t: np.ndarray,
    positions: np.ndarray,
    radius: float,
) -> list[dict[str, Any]]:
    """``check``'s findings: per obstacle, each run of consecutive segments whose exact
    clearance (:func:`clearance`) is negative, as ``{obstacle, segment, t, depth, segments}``:
    the obstacle's name, the segment of the deepest overlap, when it is deepest, how deep
    (m, > 0) and the run's first and last segment.  Touching (gap 0) is not a collision."""
    out: list[dict[str, Any]] = []
    for ob in obstacles:
        gap, at = clearance(ob, t, positions, radius)
        bad = np.flatnonzero(gap < 0)
        if not len(bad):
            continue
        runs = np.split(bad, np.flatnonzero(np.diff(bad) > 1) + 1)
        for run in runs:
            k = int(run[np.argmin(gap[run])])
            out.append(
                {
                    "obstacle": ob.name,
                    "segment": k,
                    "t": round(float(at[k]), 9),
                    "depth": round(float(-gap[k]), 9),
                    "segments": [int(run[0]), int(run[-1])],
                }
            )
    out.sort(key=lambda c: (c["t"], c["obstacle"]))
    return out


def describe_collisions(found: list[dict[str, Any]] | tuple[dict[str, Any], ...]) -> str:
    """One line for a verdict's reasons: which moving obstacles are hit, when, how deep."""
    parts = [f"{c['obstacle']} at t = {c['t']:.3g} s ({c['depth']:.3g} m deep)" for c in found]
    return "the robot hits moving obstacle(s): " + ", ".join(parts)


def revealed_at(obstacle: MovingObstacle, t: np.ndarray, positions: np.ndarray) -> float | None:
    """The first sample time at which a robot at ``positions`` sees ``obstacle``: its centre
    (the sensor) within ``obstacle.sensing`` of the disc's edge; ``t[0]`` when it is known
    from the start, ``None`` when it is never seen."""
    t = np.asarray(t, dtype=float).reshape(-1)
    if obstacle.sensing is None:
        return float(t[0])
    d = obstacle.position(t) - np.asarray(positions, dtype=float).reshape(-1, 2)
    seen = np.hypot(d[:, 0], d[:, 1]) - obstacle.radius <= obstacle.sensing
    if not seen.any():
        return None
    return float(t[int(np.argmax(seen))])


__all__ = [
    "MovingObstacle",
    "approach",
    "clearance",
    "collisions",
    "describe_collisions",
    "known",
    "revealed_at",
]
