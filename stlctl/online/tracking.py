"""Tracking a plan between replans: open loop or a pose-tracking feedback law.

- ``"plan"``: the optimiser's own controls, indexed by time (open loop; exact when there is
  no noise, as the plan follows the model's step, eq. 23).
- ``"feedback"`` (unicycle only): the pose-tracking law of Kanayama et al. (1990) on the
  planned states and controls.  With the error ``(e_x, e_y)`` of the planned position in the
  robot's frame and ``e_θ`` the heading error (wrapped),

      v = v_r cos e_θ + k_x e_x,      ω = ω_r + v_r k_y e_y + |v_r| k_θ sin e_θ,

  clipped to the robot's bounds.  The heading term takes ``|v_r|`` (Kanayama's ``v_r``
  assumes driving forward): with the Lyapunov function
  ``V = (e_x² + e_y²)/2 + (1 - cos e_θ)/k_y`` it gives
  ``dV/dt = -k_x e_x² - |v_r| k_θ sin² e_θ / k_y`` when reversing too (``v_r < 0``), where
  ``v_r k_θ sin e_θ`` turned the heading away from the plan.  The gains (:data:`GAINS`)
  suit ``tau = 0.1`` s.

Whichever law tracks, a :class:`Guard` may hold the control back from the static obstacles
and the workspace's walls (what ``check`` judges the executed segments against): the
straight segment from the measured position to the model's next position under the control
must keep ``distance`` (m) from them, or from where the robot already is when that is
nearer, and never newly touch them (so that ``distance = 0`` still refuses a step into an
obstacle).  Otherwise the control is scaled down, ``α u`` with the largest ``α`` of
:data:`GUARD_STEPS` that keeps it (a unicycle then follows the same arc, shorter), down to
``α = 0``: an honest stop, which holds the position of a model whose zero control stands
still (the unicycle, the bicycle).  A robot that noise has already pushed nearer than
``distance`` does not stay there (noise would walk it in): it *escapes*, with the control of
:data:`ESCAPES` (forward or back along its heading, slowest first) whose segment comes no
nearer and ends ``distance`` away (else farthest), and stops only when none gains.

With process noise ``n`` added after the step the executed segment lies within ``|n|`` of
the nominal one, so ``distance`` of a few noise σ keeps the executed run clear with that
probability, whatever plan (or none) is tracked.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import shapely
from shapely.geometry import box

from stlctl.geometry import Shape, shrink_polygon
from stlctl.moving import MovingObstacle, clearance
from stlctl.robots.base import Dynamics, wrap_angle

TRACKING = ("plan", "feedback")
GAINS = (3.0, 8.0, 3.0)
"""``(k_x [1/s], k_y [1/m²], k_θ [1/m])`` of the feedback law."""


def feedback_control(
    dyn: Dynamics,
    state: np.ndarray,
    ref_state: np.ndarray,
    ref_control: np.ndarray,
    gains: tuple[float, float, float] = GAINS,
) -> np.ndarray:
    """The unicycle's pose-tracking control ``[v, ω]`` toward ``ref_state`` (module doc)."""
    kx, ky, kt = gains
    x, y, th = (float(s) for s in state[:3])
    xr, yr, thr = (float(s) for s in ref_state[:3])
    vr, wr = (float(u) for u in ref_control[:2])
    c, s = np.cos(th), np.sin(th)
    ex = c * (xr - x) + s * (yr - y)
    ey = -s * (xr - x) + c * (yr - y)
    et = float(wrap_angle(np.asarray(thr - th)))
    v = vr * np.cos(et) + kx * ex
    w = wr + vr * ky * ey + abs(vr) * kt * np.sin(et)
    return dyn.clip(np.array([[v, w]]))[0]


GUARD_STEPS = (1.0, 0.75, 0.5, 0.25, 0.0)
"""The scalings ``α`` of the control the :class:`Guard` tries, in order."""
ESCAPES = tuple((s * f, turn) for f in (0.25, 0.5, 1.0) for s in (1.0, -1.0) for turn in (0.0, 1.0))
"""``(speed, turn)`` of an escape: the speed as a share of the bound (forward, negative:
back), the turn as a share of the wanted one."""
CLEAR_TOL = 1e-9
"""Clearances this close count as equal (a segment starting at ``x`` is never farther)."""


class Guard:
    """Holds a control back from the static obstacles and the walls (module doc)."""

    def __init__(
        self,
        dyn: Dynamics,
        tau: float,
        obstacles: Sequence[Shape],
        workspace: shapely.Geometry,
        radius: float,
        distance: float,
    ) -> None:
        self.dyn, self.tau, self.distance = dyn, float(tau), float(distance)
        x0, y0, x1, y1 = workspace.bounds
        pad = 10.0 + float(radius)
        frame = box(x0 - pad, y0 - pad, x1 + pad, y1 + pad)
        walls = frame.difference(shrink_polygon(workspace, float(radius)))
        self.blocked = shapely.union_all([o.outer(float(radius)) for o in obstacles] + [walls])
        shapely.prepare(self.blocked)

    def clearance(self, a: np.ndarray, b: np.ndarray | None = None) -> float:
        """The distance from the point ``a`` (or the segment ``a -> b``) to what is blocked
        (0 on contact or inside)."""
        pa = np.asarray(a, dtype=float)[:2]
        if b is None or np.allclose(pa, np.asarray(b, dtype=float)[:2], rtol=0.0, atol=1e-12):
            geom: shapely.Geometry = shapely.points(pa)
        else:
            geom = shapely.linestrings([pa, np.asarray(b, dtype=float)[:2]])
        return float(shapely.distance(self.blocked, geom))

    def holds(self, x: np.ndarray) -> bool:
        """Whether the zero control holds the position at ``x`` (a stop is possible)."""
        z = np.zeros(self.dyn.n_control)
        nxt = self.dyn.step(np.asarray(x, dtype=float), z, self.tau)[0]
        return bool(np.allclose(nxt[:2], np.asarray(x, dtype=float)[:2], atol=1e-12))

    def __call__(self, x: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, float]:
        """The control to apply at ``x`` for the wanted ``u``, and its scaling ``α``
        (negative: an escape, module doc)."""
        x = np.asarray(x, dtype=float)
        u = np.asarray(u, dtype=float)
        if not self.holds(x):
            return u, 1.0  # no stop to fall back on: the control as it is
        c = self.clearance(x)
        need = min(self.distance, c) - CLEAR_TOL
        for alpha in GUARD_STEPS[:-1]:
            v = self.dyn.clip((alpha * u)[None])[0]
            gap = self.clearance(x, self.next(x, v))
            if gap >= need and (gap > 0.0 or c == 0.0):  # never newly onto an obstacle
                return v, alpha
        if c >= self.distance:
            return np.zeros_like(u), 0.0  # a stop keeps the distance
        return self.escape(x, u, c)

    def next(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The model's next state from ``x`` under ``u``."""
        return self.dyn.step(x, u, self.tau)[0]

    def escape(self, x: np.ndarray, u: np.ndarray, c: float) -> tuple[np.ndarray, float]:
        """Nearer than the distance already (noise pushed the robot in): the control of
        :data:`ESCAPES` (forward or back along the heading, the wanted turn or none) whose
        segment comes no nearer: the first that ends ``distance`` away, else the one that
        ends farthest, else a stop.  The first control is the speed (unicycle, bicycle); the
        scaling returned is ``-speed`` (a share of the bound)."""
        lo, hi = self.dyn.control_bounds()
        best, gain, tag = np.zeros_like(u), c, 0.0
        for speed, turn in ESCAPES:
            v = np.zeros_like(u)
            v[0] = speed * (hi[0] if speed > 0 else -lo[0])
            v[1:] = turn * u[1:]
            v = self.dyn.clip(v[None])[0]
            nxt = self.next(x, v)
            if self.clearance(x, nxt) < c - CLEAR_TOL:
                continue
            end = self.clearance(nxt)
            if end >= self.distance:  # the least escape that is clear again
                return v, -abs(speed)
            if end > gain + CLEAR_TOL:
                best, gain, tag = v, end, -abs(speed)
        return best, tag


LOOKAHEAD = 2.0
"""Seconds the :class:`Dodge` looks ahead (the discs' motion against the robot's)."""
DODGE_SPEEDS = (0.25, 0.5, 1.0, -0.25, -0.5, -1.0)
"""Speeds of a dodge, as a share of the bound (negative: back)."""
DODGE_TURNS = (0.0, 1.0, -1.0)
"""Turn rates of a dodge, as a share of the bound."""


class Dodge:
    """Keeps the robot's footprint off the moving obstacles its plan did not know.

    A replan that fails (a disc revealed on the plan ahead leaves the repair and the whole
    solve no way, or not within the budget) keeps the old plan, which runs into that disc.
    Per step, given the discs the plan does not know (absolute time), the wanted control
    ``u`` is kept when the step under ``u`` followed by the plan's own next ``n`` states
    keeps ``distance`` from every such disc over :data:`LOOKAHEAD` s, at and between samples
    (:func:`stlctl.moving.clearance`).  Else the first of ``α u`` (``α`` of
    :data:`GUARD_STEPS`) followed by a stop that keeps it is taken, else the control of
    :data:`DODGE_SPEEDS` x :data:`DODGE_TURNS` held for the look-ahead whose path keeps clear
    of the static obstacles (``static``, the :class:`Guard`'s judge) and farthest from the
    discs (ties: the nearer the wanted control, the stop).  Only the first step is applied;
    the next step judges again (receding)."""

    def __init__(self, dyn: Dynamics, tau: float, radius: float, distance: float, static: Guard):
        self.dyn, self.tau, self.radius = dyn, float(tau), float(radius)
        self.distance, self.static = float(distance), static
        self.n = max(1, round(LOOKAHEAD / self.tau))

    def _gap(self, discs: Sequence[MovingObstacle], t: np.ndarray, xy: np.ndarray) -> float:
        return min(float(clearance(m, t, xy, self.radius)[0].min()) for m in discs)

    def _rollout(self, x: np.ndarray, controls: Sequence[np.ndarray]) -> np.ndarray:
        out = [np.asarray(x, dtype=float)]
        for u in controls:
            out.append(self.dyn.step(out[-1], u, self.tau)[0])
        return np.asarray(out)

    def _clear_static(self, X: np.ndarray) -> bool:
        c0 = self.static.clearance(X[0])
        need = min(c0, self.static.distance) - CLEAR_TOL
        for i in range(len(X) - 1):
            gap = self.static.clearance(X[i], X[i + 1])
            if gap < need or (gap <= 0.0 and c0 > 0.0):
                return False
        return True

    def near(self, discs: Sequence[MovingObstacle], t: float, x: np.ndarray) -> list:
        """The discs that could come within ``distance`` of the robot over the look-ahead."""
        lo, hi = self.dyn.control_bounds()
        reach = float(max(abs(lo[0]), abs(hi[0]))) * (self.n + 1) * self.tau
        T = t + self.tau * np.arange(self.n + 2)
        xy = np.asarray(x, dtype=float)[:2]
        out = []
        for m in discs:
            d = np.hypot(*(m.position(T) - xy).T)
            if float(d.min()) - self.radius - m.radius - reach <= self.distance:
                out.append(m)
        return out

    def __call__(
        self,
        t: float,
        x: np.ndarray,
        u: np.ndarray,
        discs: Sequence[MovingObstacle],
        ahead: np.ndarray | None,
    ) -> tuple[np.ndarray, str]:
        """The control at time ``t`` from ``x`` for the wanted ``u`` and how it was chosen
        (``"track"``, ``"slow"``, ``"dodge"``); ``ahead``: the plan's next positions (its
        states from the next sample on), None without a plan."""
        x = np.asarray(x, dtype=float)
        u = np.asarray(u, dtype=float)
        discs = self.near(discs, t, x)
        if not discs:
            return u, "track"
        n = self.n
        T = t + self.tau * np.arange(n + 2)
        first = self.dyn.step(x, u, self.tau)[0]
        if ahead is not None and len(ahead) > 1:
            path = np.vstack([x[:2], first[:2], np.asarray(ahead)[1 : n + 1, :2]])
            if self._gap(discs, T[: len(path)], path) >= self.distance:
                return u, "track"
        zero = np.zeros_like(u)
        for alpha in GUARD_STEPS:
            v = self.dyn.clip((alpha * u)[None])[0]
            X = self._rollout(x, [v] + [zero] * n)
            if self._gap(discs, T, X[:, :2]) >= self.distance and self._clear_static(X[:2]):
                return v, "slow"
        lo, hi = self.dyn.control_bounds()
        best, score = zero, -np.inf
        for speed in DODGE_SPEEDS:
            for turn in DODGE_TURNS:
                v = zero.copy()
                v[0] = speed * (hi[0] if speed > 0 else -lo[0])
                v[1:] = turn * (hi[1:] if turn > 0 else -lo[1:])
                v = self.dyn.clip(v[None])[0]
                X = self._rollout(x, [v] * (n + 1))
                if not self._clear_static(X):
                    continue
                gap = self._gap(discs, T, X[:, :2])
                if gap > score + CLEAR_TOL:
                    best, score = v, gap
        return best, "dodge"


__all__ = [
    "CLEAR_TOL",
    "DODGE_SPEEDS",
    "DODGE_TURNS",
    "ESCAPES",
    "GAINS",
    "GUARD_STEPS",
    "LOOKAHEAD",
    "TRACKING",
    "Dodge",
    "Guard",
    "feedback_control",
]
