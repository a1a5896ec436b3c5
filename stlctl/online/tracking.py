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
"""

from __future__ import annotations

import numpy as np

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


__all__ = ["GAINS", "TRACKING", "feedback_control"]
