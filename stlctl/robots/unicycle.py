"""The unicycle of eq. (23), written once: ``x_{k+1} = x_k + tau f(x_k, u_k)``.

States are ``x = (px, py, theta)``, controls ``u = (v, omega)``, and
``f(x, u) = (v cos theta, v sin theta, omega)`` (eqs. 5a, 23).  The input bounds are
(5b)-(5e); the footprint is a disc of ``radius`` around ``(px, py)``.

:func:`increment` is the one place the formula is written.  It takes the trigonometric
functions as arguments, so the same text is evaluated by numpy (all steps at once), by
:mod:`math` (:func:`simulate`, sequential by nature) and by CasADi (symbolic, in the tests).
The step map's derivatives, which the optimiser's NLP needs (problem 22), are hand-derived
next to it, as nonzeros of fixed patterns (:data:`STEP_JAC`, :data:`STEP_HESS`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

N_STATE = 3  # (px, py, theta)
N_CONTROL = 2  # (v, omega)

# Nonzeros of the step map's Jacobian dF/dz, z = (px, py, theta, v, omega) of one step, as
# (row of F, index in z); F = x + increment(x, u), so the diagonal of dF/dx is included.
STEP_JAC: tuple[tuple[int, int], ...] = (
    (0, 0),
    (0, 2),
    (0, 3),
    (1, 1),
    (1, 2),
    (1, 3),
    (2, 2),
    (2, 4),
)
# Nonzeros of the upper triangle of ∇²_z (λ · F) for one step, as (i, j) with i <= j in z.
STEP_HESS: tuple[tuple[int, int], ...] = ((2, 2), (2, 3))


class RobotValue(Protocol):
    """What :meth:`Unicycle.from_robot` reads of a mission's robot."""

    start: Any
    v: Any
    omega: Any
    radius: float


@dataclass(frozen=True)
class Unicycle:
    """One unicycle: start pose ``(x, y, theta)``, bounds ``v`` and ``omega`` (eqs. 5b-5e,
    as ``(lo, hi)``), footprint ``radius`` (m)."""

    start: tuple[float, float, float]
    v: tuple[float, float] = (-4.0, 4.0)
    omega: tuple[float, float] = (-math.pi / 3, math.pi / 3)
    radius: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", tuple(float(s) for s in np.ravel(self.start)))
        object.__setattr__(self, "v", (float(self.v[0]), float(self.v[1])))
        object.__setattr__(self, "omega", (float(self.omega[0]), float(self.omega[1])))
        object.__setattr__(self, "radius", float(self.radius))
        if len(self.start) != N_STATE:
            raise ValueError(f"a unicycle's start is (x, y, theta), got {self.start}")

    @classmethod
    def from_robot(cls, robot: RobotValue) -> Unicycle:
        """The model of a mission's ``robot`` (its ``start``, ``v``, ``omega``, ``radius``)."""
        return cls(
            start=tuple(robot.start),  # type: ignore[arg-type]
            v=tuple(robot.v),  # type: ignore[arg-type]
            omega=tuple(robot.omega),  # type: ignore[arg-type]
            radius=float(getattr(robot, "radius", 0.0)),
        )

    @property
    def v_max(self) -> float:
        """Largest speed magnitude the robot can drive."""
        return max(abs(self.v[0]), abs(self.v[1]))

    @property
    def omega_max(self) -> float:
        """Largest turn-rate magnitude."""
        return max(abs(self.omega[0]), abs(self.omega[1]))

    @property
    def can_reverse(self) -> bool:
        return self.v[0] < 0

    @property
    def x0(self) -> np.ndarray:
        """The start pose as an array ``(3,)``."""
        return np.asarray(self.start, dtype=float)

    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds ``(2,)`` on ``(v, omega)``."""
        return np.array([self.v[0], self.omega[0]]), np.array([self.v[1], self.omega[1]])

    def clip(self, controls: np.ndarray) -> np.ndarray:
        """Controls ``(K, 2)`` clipped into the bounds."""
        U = np.asarray(controls, dtype=float).reshape(-1, N_CONTROL)
        return np.c_[np.clip(U[:, 0], *self.v), np.clip(U[:, 1], *self.omega)].reshape(-1, 2)

    def bound_violation(self, controls: np.ndarray) -> float:
        """The largest breach of (5b)-(5e) by ``controls`` ``(K, 2)`` (0 when none)."""
        U = np.asarray(controls, dtype=float).reshape(-1, N_CONTROL)
        v, w = U[:, 0], U[:, 1]
        (vlo, vhi), (wlo, whi) = self.v, self.omega
        return float(np.max(np.r_[v - vhi, vlo - v, w - whi, wlo - w, 0.0]))


Trig = Callable[[Any], Any]


def increment(
    theta: Any, v: Any, omega: Any, tau: Any, cos: Trig = np.cos, sin: Trig = np.sin
) -> tuple[Any, Any, Any]:
    """``tau f(x, u)`` of eq. (23): ``(tau v cos theta, tau v sin theta, tau omega)``.

    Arrays, floats or CasADi symbols, with the matching ``cos``/``sin``; ``tau`` a scalar or
    one duration per step.
    """
    return tau * v * cos(theta), tau * v * sin(theta), tau * omega


def _columns(states: np.ndarray, controls: np.ndarray, tau: Any) -> tuple[np.ndarray, ...]:
    X = np.asarray(states, dtype=float).reshape(-1, N_STATE)
    U = np.asarray(controls, dtype=float).reshape(-1, N_CONTROL)
    return X[:, 2], U[:, 0], U[:, 1], np.asarray(tau, dtype=float)


def step(states: np.ndarray, controls: np.ndarray, tau: Any) -> np.ndarray:
    """The step map ``F(x_k, u_k) = x_k + tau f(x_k, u_k)`` over all rows at once."""
    X = np.asarray(states, dtype=float).reshape(-1, N_STATE)
    return X + np.stack(increment(*_columns(X, controls, tau)), axis=1)


def simulate(start: np.ndarray, controls: np.ndarray, tau: float) -> np.ndarray:
    """States ``(K+1, 3)`` of eq. (23) from ``start`` under ``controls`` ``(K, 2)``."""
    U = np.asarray(controls, dtype=float).reshape(-1, N_CONTROL)
    X = np.empty((len(U) + 1, N_STATE))
    X[0] = np.asarray(start, dtype=float).reshape(N_STATE)
    for k in range(len(U)):  # sequential by nature; K <= 10^5 steps
        x, y, th = X[k]
        dx, dy, dth = increment(th, U[k, 0], U[k, 1], tau, math.cos, math.sin)
        X[k + 1, 0] = x + dx
        X[k + 1, 1] = y + dy
        X[k + 1, 2] = th + dth
    return X


def wrap_angle(a: np.ndarray) -> np.ndarray:
    """Angles wrapped to (-pi, pi]."""
    return np.pi - np.mod(np.pi - a, 2.0 * np.pi)


def defect(states: np.ndarray, controls: np.ndarray, tau: Any) -> np.ndarray:
    """``(K, 3)``: ``x_{k+1} - x_k - tau f(x_k, u_k)`` as written (eq. 23's constraint, the
    NLP's g; no angle wrap, so that it is smooth)."""
    X = np.asarray(states, dtype=float).reshape(-1, N_STATE)
    out = X[1:] - X[:-1]
    dx, dy, dth = increment(*_columns(X[:-1], controls, tau))
    out[:, 0] -= dx
    out[:, 1] -= dy
    out[:, 2] -= dth
    return out


def residual(states: np.ndarray, controls: np.ndarray, tau: Any) -> np.ndarray:
    """``(K, 3)`` residual of eq. (23) per step, the heading column wrapped to (-pi, pi] so
    that headings written modulo 2 pi pass.  ``states`` ``(K+1, 3)``, ``controls``
    ``(K, 2)``."""
    res = defect(states, controls, tau)
    res[:, 2] = wrap_angle(res[:, 2])
    return res


def step_jacobian(states: np.ndarray, controls: np.ndarray, tau: Any) -> np.ndarray:
    """``(K, 8)``: the nonzeros of ``dF/dz`` per step, in :data:`STEP_JAC`'s order."""
    th, v, _, tau = _columns(states, controls, tau)
    c, s = np.cos(th), np.sin(th)
    one = np.ones(len(th))
    tau = np.broadcast_to(tau, th.shape)
    return np.stack([one, -tau * v * s, tau * c, one, tau * v * c, tau * s, one, tau], axis=1)


def step_hessian(
    states: np.ndarray, controls: np.ndarray, tau: Any, weights: np.ndarray
) -> np.ndarray:
    """``(K, 2)``: the nonzeros of the upper triangle of ``∇²_z (λ_k · F)`` per step, in
    :data:`STEP_HESS`'s order; ``weights`` ``(K, 3)`` are the ``λ_k``."""
    th, v, _, tau = _columns(states, controls, tau)
    c, s = np.cos(th), np.sin(th)
    lam = np.asarray(weights, dtype=float).reshape(-1, N_STATE)
    lx, ly = lam[:, 0], lam[:, 1]
    return np.stack([-tau * v * (lx * c + ly * s), -tau * (lx * s - ly * c)], axis=1)


def warm_start(
    robot: Unicycle,
    positions: np.ndarray,
    tau: float | np.ndarray,
    *,
    reverse: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """States ``(K+1, 3)`` and controls ``(K, 2)`` guessed from positions ``(K+1, 2)``.

        The heading of step k follows segment k (kept over zero-length steps, ``theta_0`` is the
        start's), unwrapped; speeds are the segment lengths over tau projected on the heading,
        turn rates the heading changes over tau, both clipped to the bounds.  With ``reverse``
        (and a negative speed bound) headings are unwrapped modulo pi instead: a turn sharper
        than 90 degrees becomes driving backwards, as a unicycle may, when no segment is faster
    than the robot reverses (``-v_min``).  ``tau`` may be one
        duration per step (a coarse grid).
    """
    P = np.asarray(positions, dtype=float)
    K = len(P) - 1
    x0 = robot.x0
    d = np.diff(P, axis=0)
    L = np.hypot(d[:, 0], d[:, 1])
    ang = np.arctan2(d[:, 1], d[:, 0])
    th = np.empty(K + 1)
    th[0] = x0[2]
    for k in range(1, K + 1):  # heading of x_k is the direction of segment k
        th[k] = ang[k] if k < K and L[k] > 1e-12 else th[k - 1]
    # backwards only where every segment can be driven backwards within v_min (a plan at a
    # speed the robot cannot reverse at turns in place at its corners: forward headings)
    reach = -robot.v[0] * np.asarray(tau) * (1 + 1e-9)  # farthest a step reverses
    back = robot.can_reverse and bool(np.all(reach >= L))
    period = math.pi if reverse and back else 2 * math.pi
    th = np.unwrap(th, period=period)  # keeps th[0], removes jumps after it
    X = np.c_[P, th]
    X[0] = x0
    v = np.clip((d[:, 0] * np.cos(th[:-1]) + d[:, 1] * np.sin(th[:-1])) / tau, *robot.v)
    w = np.clip(np.diff(th) / tau, *robot.omega)
    return X, np.c_[v, w]


__all__ = [
    "N_CONTROL",
    "N_STATE",
    "STEP_HESS",
    "STEP_JAC",
    "Unicycle",
    "defect",
    "increment",
    "residual",
    "simulate",
    "step",
    "step_hessian",
    "step_jacobian",
    "warm_start",
    "wrap_angle",
]
