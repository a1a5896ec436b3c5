"""Witnesses of team missions (issue 23): hand-written stop-and-turn routes, one per robot,
that ``stlctl check`` accepts, showing the mission is feasible.

Each robot drives :func:`tests.data.issue22.witness.drive` legs (turn in place at 0.9
ω_max, then straight at ``SPEED``; a number waits until that time), stepped at the
mission's tau as the unicycle of eq. (23); rows ``t, robot, x, y, theta``.  Run
``python -m tests.data.teams.witness`` to write the CSV files.
"""

from __future__ import annotations

import math
from pathlib import Path

from tests.data.issue22.witness import Leg, drive

HERE = Path(__file__).parent
SPEED = 0.9  # m/s; the robots' v_max is 1
OMEGA = 1.5  # rad/s, the robots' omega_max


def team_csv(routes: dict[str, list[tuple[float, float, float]]], tau: float) -> str:
    """One CSV of every robot's states, robot by robot at each sample."""
    lines = ["t,robot,x,y,theta"]
    n = {len(st) for st in routes.values()}
    assert len(n) == 1, n
    for k in range(n.pop()):
        for r, st in routes.items():
            x, y, th = st[k]
            lines.append(f"{round(k * tau, 9):.9g},{r},{x:.9f},{y:.9f},{th:.9f}")
    return "\n".join(lines) + "\n"


def corridor_3() -> str:
    """missions/teams/corridor-3.yaml: r1 through the corridor first while r2 waits north of
    its east mouth, then r2 through; r3 to the corner; after 40 s r1 and r3 into the meet box
    from either end (x 7.5 and 6.5)."""
    tau, end = 0.1, 90.0
    r1: list[Leg] = [(4.8, 2.5), (9.2, 2.5), (11.5, 2.5), 40.0, (9.2, 2.5), (7.5, 2.5)]
    r2: list[Leg] = [(10.5, 4.0), 12.5, (9.3, 2.5), (4.7, 2.5), (2.5, 2.5)]
    r3: list[Leg] = [(1.0, 0.8), 40.0, (4.7, 2.5), (6.5, 2.5)]
    kw = {"speed": SPEED, "omega": OMEGA, "tau": tau, "end": end}
    routes = {
        "r1": drive((1.5, 2.5, 0.0), r1, **kw),
        "r2": drive((12.5, 2.5, math.pi), r2, **kw),
        "r3": drive((3.5, 4.2, math.pi), r3, **kw),
    }
    return team_csv(routes, tau)


WITNESSES = {"corridor-3": corridor_3}


if __name__ == "__main__":
    for name, make in WITNESSES.items():
        (HERE / f"{name}.csv").write_text(make())
