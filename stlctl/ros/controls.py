"""A robot model's inputs as ``geometry_msgs/Twist`` for ``/cmd_vel``: the one place where a
model says how its controls map to what ROS velocity controllers take, or that they do not."""

from __future__ import annotations

import numpy as np


def twist_rows(model: str, controls: np.ndarray) -> np.ndarray | None:
    """``controls`` ``(K, m)`` of ``model`` as ``(K, 6)`` Twist rows, or ``None`` when the
    model's inputs are not a body velocity (``/cmd_vel`` is then left out).

    - ``unicycle`` (eq. 23, ``u = (v, omega)``): ``linear.x = v``, ``angular.z = omega``, as
      a differential-drive base takes ``/cmd_vel`` (REP 103: x forward, z up).
    """
    u = np.asarray(controls, dtype=float)
    if model == "unicycle":
        rows = np.zeros((len(u), 6))
        rows[:, 0] = u[:, 0]
        rows[:, 5] = u[:, 1]
        return rows
    return None


def controls_of_twist(model: str, rows: np.ndarray) -> np.ndarray | None:
    """The inverse of :func:`twist_rows` (a recorded ``/cmd_vel`` back to the model's
    inputs), ``None`` for a model that has no mapping."""
    r = np.asarray(rows, dtype=float)
    if model == "unicycle":
        return np.column_stack([r[:, 0], r[:, 5]])
    return None


__all__ = ["controls_of_twist", "twist_rows"]
