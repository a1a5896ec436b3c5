"""A robot model's inputs as ``geometry_msgs/Twist`` for ``/cmd_vel``: the one place where a
model says how its controls map to what ROS velocity controllers take, or that they do not."""

from __future__ import annotations

import numpy as np

from stlctl.robots.base import Dynamics
from stlctl.robots.bicycle import Bicycle
from stlctl.robots.double_integrator import DoubleIntegrator


def twist_rows(
    model: str | Dynamics, controls: np.ndarray, states: np.ndarray | None = None
) -> np.ndarray | None:
    """``controls`` ``(K, m)`` of ``model`` (its name, or the model itself) as ``(K, 6)``
    Twist rows, or ``None`` when the model's inputs are not a body velocity (``/cmd_vel`` is
    then left out).

    - ``unicycle`` (eq. 23, ``u = (v, omega)``): ``linear.x = v``, ``angular.z = omega``, as
      a differential-drive base takes ``/cmd_vel`` (REP 103: x forward, z up).
    - ``bicycle`` (``u = (v, delta)``, needs the model for its wheelbase ``L``): ``linear.x =
      v``, ``angular.z = v tan(delta) / L``, the yaw rate the car turns at.
    - ``double_integrator`` (``u = (ax, ay)``, needs the model and its ``states`` ``(K+1,
      4)``): ``linear.x = vx``, ``linear.y = vy`` of the step's start state (its controls
      are accelerations, not a velocity; ``p+ = p + tau v``, so this velocity held for the
      step gives the next position exactly), the velocity a holonomic base takes; the bag
      publishes such a robot with ``base_link`` aligned with ``map``
      (:func:`stlctl.ros.writer.bag_poses`), so that this is its body-frame velocity.
    """
    name = model if isinstance(model, str) else model.name
    u = np.asarray(controls, dtype=float)
    rows = np.zeros((len(u), 6))
    if name == "unicycle":
        rows[:, 0] = u[:, 0]
        rows[:, 5] = u[:, 1]
        return rows
    if isinstance(model, Bicycle):
        rows[:, 0] = u[:, 0]
        rows[:, 5] = u[:, 0] * np.tan(u[:, 1]) / model.wheelbase
        return rows
    if isinstance(model, DoubleIntegrator) and states is not None:
        s = np.asarray(states, dtype=float)
        if s.ndim == 2 and s.shape[1] == 4 and len(s) >= len(u):
            rows[:, 0] = s[: len(u), 2]
            rows[:, 1] = s[: len(u), 3]
            return rows
    return None


def controls_of_twist(model: str, rows: np.ndarray) -> np.ndarray | None:
    """The inverse of :func:`twist_rows` (a recorded ``/cmd_vel`` back to the model's
    inputs), ``None`` for a model that has no mapping (only the unicycle's is one to one)."""
    r = np.asarray(rows, dtype=float)
    if model == "unicycle":
        return np.column_stack([r[:, 0], r[:, 5]])
    return None


__all__ = ["controls_of_twist", "twist_rows"]
