"""The witness of missions/either-or-walled.yaml (issue 22): a hand-written route that
``stlctl check`` accepts, showing the mission is feasible.

Straight to charger2 at 0.45 m/s (v_max is 0.5), ~10 s, then wait on it to the horizon
(33 s): ``G[0,3] charger2`` holds from ~10 s, inside ``F[0,30]``.  Rows ``t, x, y, theta`` at
the mission's tau; run ``python -m tests.data.walled.witness`` to write the CSV.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
SPEED = 0.45  # m/s
START = (2.0, 1.0, math.pi / 2)
SPOT = (6.5, 1.5)  # charger2's centre
TAU = 0.1
END = 33.0


def either_or_walled() -> str:
    """The CSV text of the witness."""
    x0, y0, th0 = START
    arrive = math.hypot(SPOT[0] - x0, SPOT[1] - y0) / SPEED
    n = round(END / TAU)
    ts = np.arange(n + 1) * TAU
    xs = np.interp(ts, [0.0, arrive], [x0, SPOT[0]])
    ys = np.interp(ts, [0.0, arrive], [y0, SPOT[1]])
    heading = math.atan2(SPOT[1] - y0, SPOT[0] - x0)
    lines = ["t,x,y,theta"]
    for k, (t, x, y) in enumerate(zip(ts, xs, ys, strict=True)):
        th = th0 if k == 0 else heading
        lines.append(f"{round(t, 9):.9g},{x:.9f},{y:.9f},{th:.9f}")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    (HERE / "either-or-walled.csv").write_text(either_or_walled())
