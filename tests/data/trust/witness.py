"""Witness trajectories of the missions in this folder (issue 20, "infeasible means proved").

Each witness is a hand-written route: straight legs at a safe speed (below v_max) and waits,
sampled at the mission's tau, theta along the path (kept while waiting).  ``stlctl check``
judges a CSV of ``t, x, y, theta`` rows on speed from positions, collisions between samples,
the workspace and the spec.  Run ``python tests/data/trust/witness.py`` to write the CSVs.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
SPEED = 0.45  # m/s; the robots' v_max is 0.5

Leg = tuple[str, float, float] | tuple[str, float]
"""``("go", x, y)``: drive straight there at :data:`SPEED`; ``("until", t)``: wait to ``t``."""


def route(start: tuple[float, float, float], legs: list[Leg], tau: float, end: float) -> np.ndarray:
    """``(N, 4)`` rows ``t, x, y, theta`` at ``t = k tau`` up to ``end`` (waiting at the end)."""
    knots = [(0.0, start[0], start[1])]
    for leg in legs:
        t, x, y = knots[-1]
        if leg[0] == "go":
            nx, ny = float(leg[1]), float(leg[2])  # type: ignore[misc]
            knots.append((t + math.hypot(nx - x, ny - y) / SPEED, nx, ny))
        else:
            knots.append((max(t, float(leg[1])), x, y))
    n = round(end / tau)
    ts = np.arange(n + 1) * tau
    kt = np.array([k[0] for k in knots])
    xs = np.interp(ts, kt, [k[1] for k in knots])
    ys = np.interp(ts, kt, [k[2] for k in knots])
    theta = np.empty(n + 1)
    theta[0] = start[2]
    for i in range(1, n + 1):
        dx, dy = xs[i] - xs[i - 1], ys[i] - ys[i - 1]
        theta[i] = math.atan2(dy, dx) if math.hypot(dx, dy) > 1e-12 else theta[i - 1]
    return np.c_[np.round(ts, 9), xs, ys, theta]


def _csv(rows: np.ndarray, robot: str | None = None) -> list[str]:
    out = []
    for t, x, y, th in rows:
        who = f"{robot}," if robot is not None else ""
        out.append(f"{t:.9g},{who}{x:.9f},{y:.9f},{th:.9f}")
    return out


def response_doorway() -> str:
    legs: list[Leg] = [
        ("go", 4.0, 3.0),
        ("go", 6.0, 3.0),  # through the door at ~10 s
        ("go", 7.0, 1.3),  # the desk, ~17 s
        ("go", 8.7, 4.5),  # the printer, ~25 s
        ("until", 58.0),
        ("go", 6.0, 3.0),
        ("go", 4.0, 3.0),  # back through the door after t = 60
        ("go", 1.3, 4.5),  # home, ~76 s
    ]
    rows = route((1.0, 1.0, 0.0), legs, 0.1, 90.0)
    return "\n".join(["t,x,y,theta", *_csv(rows)]) + "\n"


def _charger(start: tuple[float, float], spot: tuple[float, float]) -> list[Leg]:
    return [("go", *spot), ("until", 5.0), ("go", *start)]  # type: ignore[list-item]


def charger_one() -> str:
    rows = route((1.0, 1.0, math.pi / 2), _charger((1.0, 1.0), (1.5, 2.8)), 0.1, 18.0)
    return "\n".join(["t,x,y,theta", *_csv(rows)]) + "\n"


def charger_team() -> str:
    r1 = route((1.0, 1.0, math.pi / 2), _charger((1.0, 1.0), (1.5, 2.8)), 0.1, 18.0)
    r2 = route((7.0, 1.0, math.pi / 2), _charger((7.0, 1.0), (6.5, 2.8)), 0.1, 18.0)
    lines = ["t,robot,x,y,theta"]
    for a, b in zip(_csv(r1, "r1"), _csv(r2, "r2"), strict=True):
        lines += [a, b]
    return "\n".join(lines) + "\n"


WITNESSES = {
    "response-doorway": response_doorway,
    "charger-one": charger_one,
    "charger-team": charger_team,
}


if __name__ == "__main__":
    for name, make in WITNESSES.items():
        (HERE / f"{name}.csv").write_text(make())
