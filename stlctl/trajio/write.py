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
    ts, ss, us = t.tolist(), s.tolist(), [] if u is None else u.tolist()
    pad = [""] if s.shape[1] == 2 else []
    for k, tk in enumerate(ts):
        row = [repr(round(tk, 12)), *map(repr, ss[k]), *pad]
        row += map(repr, us[k]) if k < len(us) else ["", ""]
        lines.append(",".join(row))
    return "\n".join(lines) + "\n"
