"""Witnesses of the issue-22 missions (``tests/data/issue22/narrow-door.yaml``,
``missions/patrol-hazard.yaml``, ``missions/response-doorway.yaml``,
``missions/forward-only-30.yaml``): hand-written
stop-and-turn routes that ``stlctl check`` accepts, showing each mission is feasible.

A route is a list of legs: a point to drive to in a straight line (after turning in place
towards it at 0.9 ω_max), or a number, a time (s) to wait until.  The unicycle of eq. (23) is
stepped at the mission's tau with those inputs; rows ``t, x, y, theta``.  Run
``python -m tests.data.issue22.witness`` to write the CSV files.
"""

from __future__ import annotations

import math
from pathlib import Path

HERE = Path(__file__).parent
Leg = tuple[float, float] | float


def drive(
    start: tuple[float, float, float],
    legs: list[Leg],
    *,
    speed: float,
    omega: float,
    tau: float,
    end: float,
) -> list[tuple[float, float, float]]:
    """States ``(x, y, theta)`` at ``k tau`` for ``k = 0 .. end / tau`` along ``legs``."""
    x, y, th = start
    out = [(x, y, th)]
    n_end = round(end / tau)

    def step(v: float, w: float) -> None:
        nonlocal x, y, th
        x, y, th = x + tau * v * math.cos(th), y + tau * v * math.sin(th), th + tau * w
        out.append((x, y, th))

    for leg in legs:
        if isinstance(leg, float | int):
            while len(out) - 1 < round(leg / tau):
                step(0.0, 0.0)
            continue
        dx, dy = leg[0] - x, leg[1] - y
        L = math.hypot(dx, dy)
        if L < 1e-12:
            continue
        dth = math.remainder(math.atan2(dy, dx) - th, 2 * math.pi)
        n = math.ceil(abs(dth) / (0.9 * omega * tau) - 1e-9)
        for _ in range(n):
            step(0.0, dth / (n * tau))
        n = max(1, math.ceil(L / (speed * tau) - 1e-9))
        for _ in range(n):
            step(L / (n * tau), 0.0)
        x, y = leg  # no drift from rounding
        out[-1] = (x, y, th)
    if len(out) - 1 > n_end:
        raise ValueError(f"the route takes {(len(out) - 1) * tau:g} s, more than {end:g} s")
    while len(out) - 1 < n_end:
        step(0.0, 0.0)
    return out


def csv_text(states: list[tuple[float, float, float]], tau: float) -> str:
    lines = ["t,x,y,theta"]
    for k, (x, y, th) in enumerate(states):
        lines.append(f"{round(k * tau, 9):.9g},{x:.9f},{y:.9f},{th:.9f}")
    return "\n".join(lines) + "\n"


def narrow_door() -> str:
    """tests/data/issue22/narrow-door.yaml: below the spill, to the door, through it, to the lab."""
    legs: list[Leg] = [(3.5, 1.5), (3.5, 2.5), (4.5, 2.5), (7.0, 4.0)]
    st = drive((1.0, 1.0, 0.0), legs, speed=0.45, omega=1.5, tau=0.1, end=40.0)
    return csv_text(st, 0.1)


def patrol_hazard() -> str:
    """missions/patrol-hazard.yaml: back and forth between A and B below the hazard."""
    a, b = (3.4, 3.6), (5.1, 3.6)
    low = [(3.85, 3.3), (4.65, 3.3)]
    legs: list[Leg] = [a]
    for _ in range(8):
        legs += [*low, b, *reversed(low), a]
    legs = legs[:-4]  # ends at B
    st = drive((3.0, 2.0, math.pi / 2), legs, speed=0.45, omega=1.5, tau=0.1, end=120.0)
    return csv_text(st, 0.1)


def response_doorway() -> str:
    """missions/response-doorway.yaml: through the door, to the desk at once, to the printer,
    wait there past 60 s, back through the door and home."""
    legs: list[Leg] = [(5.5, 3.0), (6.2, 2.0), (8.5, 4.5), 61.0, (5.5, 3.0), (4.5, 3.0)]
    legs.append((1.5, 3.0))
    st = drive((1.5, 3.0, 0.0), legs, speed=0.45, omega=1.5, tau=0.1, end=90.0)
    return csv_text(st, 0.1)


def forward_only_30() -> str:
    """missions/forward-only-30.yaml (never reversing, 0.5 rad/s): turn in place towards the
    desk behind the start, then dock_a, dock_b and dock_c below and around the hazard, at half
    the speed limit (tests/test_planner_forward.py's waypoints)."""
    legs: list[Leg] = [(1.8, 0.8), (3.0, 2.5), (7.0, 2.5), (10.0, 1.5), (8.5, 4.0),
                       (10.0, 6.5), (6.0, 5.5), (2.0, 6.5)]  # fmt: skip
    st = drive((0.8, 0.8, 3.1416), legs, speed=0.25, omega=0.5, tau=0.2, end=140.0)
    return csv_text(st, 0.2)


WITNESSES = {
    "narrow-door": narrow_door,
    "patrol-hazard": patrol_hazard,
    "response-doorway": response_doorway,
    "forward-only-30": forward_only_30,
}


if __name__ == "__main__":
    for name, make in WITNESSES.items():
        (HERE / f"{name}.csv").write_text(make())
