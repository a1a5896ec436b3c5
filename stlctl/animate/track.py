"""What an animation shows, read from a ``solve`` folder: the trajectory and the mission
(:class:`Track`), when each sub-task is active and when it is satisfied (:func:`satisfied_at`),
and the steps the frames show (:func:`frame_steps`)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from stlctl.errors import StlctlError
from stlctl.mission import Mission

MAX_FRAMES = 20_000


class AnimationError(StlctlError):
    """A bad animate request: no trajectory in the folder, an unknown format, no ffmpeg."""


@dataclass(frozen=True)
class Track:
    """What the animation shows: the mission, ``t`` ``(N,)``, ``states`` ``(N, 3)``, the
    planned positions Γ ``(M, 2)`` (or None) and one :class:`TaskState` per sub-task."""

    mission: Mission
    t: np.ndarray
    states: np.ndarray
    planned: np.ndarray | None
    tasks: tuple[TaskState, ...]


@dataclass(frozen=True)
class TaskState:
    """A sub-task of eq. (4c) for the animation: its text, the regions it names, its ATI
    ``[start, end]`` in steps, and the step from which it is satisfied (None: never)."""

    text: str
    regions: frozenset[str]
    start: int
    end: int
    done: int | None


def _atoms(f: Any) -> set[str]:
    from stlctl.stl.ast import Atom

    if isinstance(f, Atom):
        return {f.name}
    out: set[str] = set()
    for c in getattr(f, "children", ()) or ():
        out |= _atoms(c)
    for attr in ("child", "left", "right"):
        sub = getattr(f, attr, None)
        if sub is not None:
            out |= _atoms(sub)
    return out


def satisfied_at(sub: Any, rho_phi: np.ndarray) -> int | None:
    """The first step at which the trajectory settles sub-task ``sub`` (a
    :class:`stlctl.stl.fragment.SubTask`, times in steps), from its state formula's
    robustness ``rho_phi`` at every step; None if it does not.

    ``F[a,b] φ``: the first k in [a, b] with φ; ``G[a,b] φ``: b, if φ holds on all of
    [a, b]; ``F[a,b] G[c,d] φ``: k + d for the first k in [a, b] with φ on [k+c, k+d];
    ``G[a,b] F[c,d] φ``: b + d, if every k in [a, b] sees φ within [k+c, k+d];
    ``φ1 U[c,d] φ2``: the first k in [c, d] with φ2.
    """
    from stlctl.stl.fragment import Kind
    from stlctl.stl.robustness import sliding_max, sliding_min

    n = len(rho_phi)
    a, b = sub.I
    ok = rho_phi >= 0
    if sub.kind == Kind.F:
        ks = np.flatnonzero(ok[a : min(b, n - 1) + 1])
        return int(a + ks[0]) if len(ks) else None
    if sub.kind == Kind.G:
        return b if b < n and bool(ok[a : b + 1].all()) else None
    c, d = sub.I2
    if sub.kind == Kind.U:  # φ2 first met in the until window (φ1 is the planner's business)
        ks = np.flatnonzero(ok[c : min(d, n - 1) + 1])
        return int(c + ks[0]) if len(ks) else None
    if sub.kind == Kind.FG:
        held = sliding_min(rho_phi, c, d) >= 0
        ks = np.flatnonzero(held[a : min(b, n - 1) + 1])
        k = int(a + ks[0]) + d if len(ks) else None
        return k if k is not None and k < n else None
    seen = sliding_max(rho_phi, c, d) >= 0  # G F
    return b + d if b + d < n and bool(seen[a : b + 1].all()) else None


def _planned_subtasks(mission: Mission) -> list[Any]:
    """The sub-tasks ``solve`` plans first: the spec's own, or its first strengthening's."""
    from stlctl.errors import FragmentError
    from stlctl.stl.schedule import Unschedulable
    from stlctl.stl.strengthen import strengthenings

    try:
        return list(next(iter(strengthenings(mission.formula, mission.tau))).subtasks)
    except (FragmentError, Unschedulable, StopIteration):
        return []


def task_states(mission: Mission, states: np.ndarray) -> tuple[TaskState, ...]:
    """The sub-tasks of ``mission`` (the planning fragment, eq. 4) with their ATIs and the
    steps at which ``states`` satisfies them."""
    from stlctl.stl.robustness import atom_signals_from_regions, robustness_signal

    atom = atom_signals_from_regions(mission.regions, np.asarray(states)[:, :2])
    n = len(states)
    out = []
    for sub in _planned_subtasks(mission):
        rho = robustness_signal(sub.phi, atom, n, mission.tau)
        lo, hi = sub.ati
        out.append(
            TaskState(
                text=str(sub),
                regions=frozenset(_atoms(sub.phi)),
                start=int(lo),
                end=int(hi),
                done=satisfied_at(sub, rho),
            )
        )
    return tuple(out)


def load_track(folder: Path | str) -> Track:
    """Read a ``solve`` output folder into a :class:`Track` (named errors when it is not one)."""
    from stlctl.check import load_trajectory

    folder = Path(folder)
    if not folder.is_dir():
        raise AnimationError(f"{folder}: not a folder; expected the output folder of stlctl solve")
    traj = folder / "trajectory.json"
    if not traj.is_file():
        hint = (
            " (the run did not solve: only rejected-trajectory.json is there)"
            if (folder / "rejected-trajectory.json").is_file()
            else ""
        )
        raise AnimationError(
            f"{folder}: no trajectory.json{hint}; run 'stlctl solve MISSION -o {folder}' first"
        )
    mission, t, states, _ = load_trajectory(traj)
    if states.shape[1] < 3:
        states = np.c_[states, np.zeros(len(states))]
    planned = None
    plan = folder / "plan.json"
    if plan.is_file():
        try:
            wp = np.asarray(json.loads(plan.read_text()).get("waypoints", []), dtype=float)
            if wp.ndim == 2 and wp.shape[1] == 3:
                planned = wp[:, 1:3]
        except (OSError, ValueError, TypeError):
            planned = None  # the plan is decoration; the trajectory is what is shown
    return Track(mission, t, states, planned, task_states(mission, states))


def frame_steps(t: np.ndarray, fps: float, speed: float) -> np.ndarray:
    """The trajectory step shown by each frame: time runs ``speed`` x real, ``fps`` frames a
    second; the last frame shows the last step."""
    if fps <= 0 or speed <= 0:
        raise AnimationError(f"fps and speed must be positive, got fps={fps:g}, speed={speed:g}")
    duration = float(t[-1] - t[0])
    n = max(1, math.floor(duration / speed * fps) + 1)
    if n > MAX_FRAMES:
        raise AnimationError(
            f"{n} frames at fps={fps:g}, speed={speed:g}: at most {MAX_FRAMES}; "
            "lower --fps or raise --speed"
        )
    times = t[0] + np.arange(n) * speed / fps
    ks = np.clip(np.searchsorted(t, times - 1e-9), 0, len(t) - 1)
    if ks[-1] != len(t) - 1:
        ks = np.append(ks, len(t) - 1)
    return ks
