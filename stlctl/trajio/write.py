"""Writing ``trajectory.csv`` (the JSON trajectory is written by :mod:`stlctl.outputs`)."""

from __future__ import annotations

import numpy as np


def trajectory_csv(t: np.ndarray, states: np.ndarray, controls: np.ndarray | None) -> str:
    """``trajectory.csv``: ``t,x,y,theta,v,omega``, one row per sample, numbers round-trip.

    Row ``k`` holds the state at ``t_k`` and the input applied from ``t_k`` to ``t_{k+1}``; the
    last row has no input, so its ``v`` and ``omega`` are empty.
    """
    t = np.asarray(t, dtype=float)
    s = np.asarray(states, dtype=float)
    u = None if controls is None else np.asarray(controls, dtype=float)
    lines = ["t,x,y,theta,v,omega"]
    for k in range(len(t)):
        row = [repr(round(float(t[k]), 12)), *(repr(float(x)) for x in s[k])]
        if s.shape[1] == 2:
            row.append("")
        row += ["", ""] if u is None or k >= len(u) else [repr(float(x)) for x in u[k]]
        lines.append(",".join(row))
    return "\n".join(lines) + "\n"
