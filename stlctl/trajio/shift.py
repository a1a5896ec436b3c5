"""``--t0 first|SECONDS``: where a file's time 0 is, and whether its first pose is the start.

A file from another tool (a ROS bag export) stamps its samples with epoch times; the
mission's time 0 is the robot's start.  ``--t0 first`` shifts the times so that the first
sample is ``t = 0``; ``--t0 SECONDS`` subtracts that number (the mission's start in the
file's clock; the shifted times must then start at 0).  The readers apply it before any
other check of the times (:func:`shift_times`), so every reader that takes ``t0`` (CSV,
JSON rows, team rows, ROS bags) means the same by it.

A file in another frame than the mission's is the next surprise: :func:`far_start` says so
when the first position is more than :data:`START_SLACK` ``= 2 * radius + 0.1`` m from the
mission's start (a robot cannot start further from its start than its own footprint,
allowing for localisation noise).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from stlctl.errors import TrajectoryError

T0 = float | Literal["first"]
"""A parsed ``--t0``: ``"first"`` or the seconds to subtract."""

START_SLACK_RADII = 2.0
START_SLACK_M = 0.1


def parse_t0(text: str) -> T0:
    """``"first"`` or a finite number of seconds; TrajectoryError (exit 2) otherwise."""
    word = text.strip()
    if word.lower() == "first":
        return "first"
    try:
        value = float(word)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise TrajectoryError(
            f"--t0: expected 'first' or a number of seconds (the file's time of the "
            f"mission's t = 0), got {text!r}"
        )
    return value


def origin_of(t: np.ndarray, t0: T0 | None) -> float:
    """The file's time of the mission's ``t = 0``: the earliest of ``t`` for ``"first"``,
    ``t0`` itself for a number, 0 without ``--t0``."""
    if t0 is None or len(t) == 0:
        return 0.0
    return float(np.min(t)) if t0 == "first" else float(t0)


def shift_note(origin: float, t0: T0 | None) -> list[str]:
    """The note saying the times were shifted (none for a zero shift)."""
    if t0 is None or origin == 0.0:
        return []
    how = "--t0 first" if t0 == "first" else f"--t0 {origin:g}"
    return [
        f"times shifted by {-origin:+.9g} s ({how}): the file's t = {origin:.9g} is the "
        "mission's t = 0"
    ]


def shift_times(t: np.ndarray, t0: T0 | None) -> tuple[np.ndarray, list[str]]:
    """``t`` shifted by ``--t0`` and the note saying so (none for ``None`` or a zero shift)."""
    t = np.asarray(t, dtype=float)
    origin = origin_of(t, t0)
    return (t - origin if origin else t), shift_note(origin, t0)


def start_slack(radius: float) -> float:
    """How far (m) the first position may be from the mission's start without a warning."""
    return START_SLACK_RADII * float(radius) + START_SLACK_M


def far_start(xy0: np.ndarray, start: tuple[float, ...] | np.ndarray, radius: float) -> str | None:
    """A note when the first position ``xy0`` is further than :func:`start_slack` from the
    mission's ``start``; ``None`` otherwise."""
    s = np.asarray(start, dtype=float)[:2]
    p = np.asarray(xy0, dtype=float)[:2]
    d = float(np.hypot(*(p - s)))
    slack = start_slack(radius)
    if d <= slack:
        return None
    return (
        f"the first pose ({p[0]:g}, {p[1]:g}) is {d:.3g} m from the mission's start "
        f"({s[0]:g}, {s[1]:g}), more than 2 x radius + 0.1 = {slack:.3g} m: is the file in "
        "the mission's frame, and does it start when the mission does (--t0)?"
    )


__all__ = [
    "T0",
    "far_start",
    "origin_of",
    "parse_t0",
    "shift_note",
    "shift_times",
    "start_slack",
]
