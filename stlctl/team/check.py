"""Judging a team trajectory (docs/design.md "Teams"): per robot, the team formula, every pair.

- **Per robot**: :func:`stlctl.check.check_trajectory` on the robot's one-robot mission whose
  spec is the robot's own part (the top-level conjuncts naming only it), so obstacles, the
  moving obstacles (at and between samples), workspace, input bounds, dynamics (eq. 23) and
  start are judged exactly as for one robot.
- **Team formula**: the whole spec monitored with :func:`stlctl.stl.robustness.robustness_signal`,
  atom ``robot.region`` being the signed distance of that robot's position to the region.
- **Pairs**: both robots move along straight segments during a step with the same parameter
  ``s`` in ``[0, 1]``, so their difference is ``d(s) = Δp_k + s (Δp_{k+1} - Δp_k)`` and the
  closest approach over the step is ``|d(s*)|``, ``s* = clip(-Δp_k·w / |w|², 0, 1)`` (closed
  form).  A pair is violated when it is ``< r_i + r_j + separation`` (tolerance
  :data:`PAIR_TOL`) at any step; the worst approach is named with its time ``(k + s*) tau``.
- **Verdict**: as for one robot, ``satisfied``, ``violated`` or ``inconclusive`` (the team
  formula's robustness interval over the missing samples, or a robot's, holds both signs);
  avoided regions of the team conjuncts that name several robots are judged between samples
  too (:mod:`stlctl.avoidance`), the robots' own ones in their own checks.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from stlctl.avoidance import crossings, describe, forbiddings
from stlctl.check import (
    UNIFORM_RTOL,
    CheckResult,
    Verdict,
    check_trajectory,
    sample_period,
    spec_bounds,
    subtask_robustness,
)
from stlctl.errors import TrajectoryError
from stlctl.geometry import segment_approach
from stlctl.jsonnum import json_number
from stlctl.stl.ast import Formula, format_formula, horizon
from stlctl.stl.fragment import conjuncts
from stlctl.stl.robustness import AtomFn, atom_signals_from_regions, robustness_signal
from stlctl.team.assign import conjoin, split_by_robot
from stlctl.team.atoms import split_atom, strip_robot
from stlctl.team.mission import TeamMission

PAIR_TOL = 1e-9
"""A pair closer than the required distance by more than this is a violation (m)."""


@dataclass(frozen=True)
class Approach:
    """The closest approach of robots ``a`` and ``b``: ``distance`` at time ``t`` (step
    ``step``, fraction ``s`` of it), against ``required``; ``violations`` counts the steps
    closer than ``required``."""

    a: str
    b: str
    distance: float
    t: float
    step: int
    s: float
    required: float
    violations: int = 0

    @property
    def ok(self) -> bool:
        return self.distance >= self.required - PAIR_TOL

    def to_dict(self) -> dict[str, Any]:
        return {
            "pair": [self.a, self.b],
            "distance": json_number(self.distance),
            "t": self.t,
            "step": self.step,
            "s": self.s,
            "required": self.required,
            "violations": self.violations,
            "ok": self.ok,
        }


def pair_approaches(
    team: TeamMission, t: np.ndarray, positions: Mapping[str, np.ndarray]
) -> list[Approach]:
    """The worst approach of every pair of robots (in team order), at and between samples."""
    t = np.asarray(t, dtype=float)
    dt = float(t[1] - t[0]) if len(t) > 1 else team.tau
    out: list[Approach] = []
    for a, b in itertools.combinations(team.names, 2):
        dist, s = segment_approach(positions[a], positions[b])
        need = team.required_distance(a, b)
        k = int(np.argmin(dist))
        out.append(
            Approach(
                a=a,
                b=b,
                distance=float(dist[k]),
                t=round(float(t[k] + s[k] * dt), 12),
                step=k,
                s=round(float(s[k]), 12),
                required=need,
                violations=int(np.count_nonzero(dist < need - PAIR_TOL)),
            )
        )
    return out


def team_atoms(regions: Mapping[str, Any], positions: Mapping[str, np.ndarray]) -> AtomFn:
    """The ``atom`` callable of a team: ``robot.region`` -> signed distance of that robot."""
    per = {
        r: atom_signals_from_regions(regions, np.asarray(p)[:, :2]) for r, p in positions.items()
    }

    def atom(name: str) -> np.ndarray:
        robot, region = split_atom(name)
        if robot is None or robot not in per:
            raise TrajectoryError(f"atom '{name}' names no robot of the trajectory")
        return per[robot](region)

    return atom


@dataclass(frozen=True)
class TeamCheckResult(Verdict):
    """The verdict on a team trajectory: per-robot results, team formula robustness (at
    ``t = 0``, and per top-level sub-task), and the closest approach of every pair."""

    robots: Mapping[str, CheckResult]
    pairs: tuple[Approach, ...]
    avoidance: tuple[dict[str, Any], ...] = ()

    @property
    def closest(self) -> Approach | None:
        """The pair that comes closest relative to what it needs (most violated first)."""
        if not self.pairs:
            return None
        return min(self.pairs, key=lambda p: (p.distance - p.required, p.a, p.b))

    @property
    def pending(self) -> list[str]:
        """Why the verdict is inconclusive: the team formula's, else the robots' own."""
        own = super().pending
        if own:
            return own
        return [f"robot '{r}': {why}" for r, res in self.robots.items() for why in res.pending]

    @property
    def violations(self) -> list[str]:
        out: list[str] = self._spec_violated("team spec")
        if self.avoidance:
            out.append(describe(self.avoidance))
        for r, res in self.robots.items():
            out.extend(f"robot '{r}': {why}" for why in res.violations)
        for p in self.pairs:
            if not p.ok:
                out.append(
                    f"robots '{p.a}' and '{p.b}' come {p.distance:.4g} m apart at t = {p.t:g} "
                    f"(step {p.step}), closer than the required {p.required:.4g} m "
                    f"({p.violations} step(s) too close)"
                )
        return out

    def to_dict(self) -> dict[str, Any]:
        closest = self.closest
        return self._json(
            {
                "robots": {r: res.to_dict() for r, res in self.robots.items()},
                "pairs": [p.to_dict() for p in self.pairs],
                "avoidance": [dict(c) for c in self.avoidance],
                "closest": closest.to_dict() if closest is not None else None,
            },
            covers=False,
        )


def robot_spec(team: TeamMission, robot: str) -> str:
    """The robot's own part of the team spec, with bare region names (``"true"`` if none)."""
    own, _ = split_by_robot(team.formula)
    return conjoin([format_formula(strip_robot(c)) for c in own.get(robot, [])])


def check_team(
    team: TeamMission,
    t: np.ndarray,
    states: Mapping[str, np.ndarray],
    controls: Mapping[str, np.ndarray] | None = None,
) -> TeamCheckResult:
    """Judge a team trajectory: ``t`` ``(N,)`` shared by all robots, ``states[r]`` ``(N, 2|3)``,
    ``controls[r]`` ``(N-1, 2)`` (or ``None``).  See the module doc for what is judged; each
    robot keeps clear of every moving obstacle, known or revealed, at and between samples
    (``solve``'s self-check is this same function: it plans around them all)."""
    t = np.asarray(t, dtype=float)
    missing = [r for r in team.names if r not in states]
    if missing:
        raise TrajectoryError(f"no states for robot(s) {', '.join(missing)} of the team")
    extra = [r for r in states if r not in team.robots]
    if extra:
        raise TrajectoryError(
            f"states for robot(s) {', '.join(extra)} not in the team ({', '.join(team.names)})"
        )
    results: dict[str, CheckResult] = {}
    for r in team.names:
        mission = team.robot_mission(r, robot_spec(team, r))
        u = None if controls is None else controls.get(r)
        results[r] = check_trajectory(mission, t, states[r], u)
    n = len(t)
    dt = sample_period(t) or team.tau
    formula = _monitored(team, dt)
    positions = {r: np.asarray(states[r], dtype=float)[:, :2] for r in team.names}
    atom = team_atoms(team.regions, positions)
    subs = tuple(conjuncts(formula))
    rho, subtasks = subtask_robustness(formula, subs, atom, n, dt)
    intervals = spec_bounds(formula, subs, atom, n, dt)
    avoid = _team_crossings(team, formula, atom, t, positions, dt) if n > 1 else []
    pairs = pair_approaches(team, t, positions)
    notes = sorted({note for res in results.values() for note in res.notes})
    result = TeamCheckResult(
        satisfied=False,
        robustness=rho,
        subtasks=subtasks,
        robots=results,
        pairs=tuple(pairs),
        tau=float(dt),
        n_samples=n,
        spec=format_formula(formula),
        horizon=float(horizon(formula)),
        duration=float(dt * (n - 1)),
        notes=tuple(notes),
        bounds=None if intervals is None else intervals[0],
        subtask_bounds=() if intervals is None else intervals[1],
        avoidance=tuple(avoid),
    )
    return replace(result, satisfied=result.verdict == "satisfied")


def _team_crossings(
    team: TeamMission,
    formula: Formula,
    atom: AtomFn,
    t: np.ndarray,
    positions: Mapping[str, np.ndarray],
    dt: float,
) -> list[dict[str, Any]]:
    """Avoided regions crossed between samples, for the conjuncts naming several robots (a
    robot's own ones are judged by its own check)."""
    _, shared = split_by_robot(formula)
    n = len(t)

    def signal(f: Formula) -> np.ndarray:
        return robustness_signal(f, atom, n, dt)

    def locate(name: str) -> tuple[np.ndarray, Any]:
        robot, region = split_atom(name)
        if robot is None or robot not in positions:
            raise TrajectoryError(f"atom '{name}' names no robot of the trajectory")
        return positions[robot], team.regions[region]

    found = forbiddings(tuple(shared), dt, signal)
    return crossings(found, t, locate) if found else []


def failure_times(
    team: TeamMission, states: Mapping[str, np.ndarray], result: TeamCheckResult
) -> tuple[list[float | None], float | None]:
    """When each violated top-level sub-task of the team formula (and the whole spec) fails,
    in seconds (``None``: not violated), as :func:`stlctl.cli.check_cmd.failure_times` for
    one robot (:func:`stlctl.stl.prefix.failure_sample`; a run that stops short is judged
    with the missing samples unknown).  A sub-task violated only by a crossing between
    samples (``avoidance``) fails when it is entered."""
    from stlctl.check import samples_needed
    from stlctl.stl import prefix

    n, dt = result.n_samples, result.tau
    formula = _monitored(team, dt)
    total = max(n, samples_needed(formula, dt))
    positions = {r: np.asarray(states[r], dtype=float)[:, :2] for r in team.names}
    atom = prefix.padded(team_atoms(team.regions, positions), n, total)
    entered: dict[str, float] = {}
    for c in result.avoidance:
        entered[c["spec"]] = min(float(c["enters"]), entered.get(c["spec"], math.inf))
    times: list[float | None] = []
    for sub, (spec, _), bounds in zip(
        conjuncts(formula), result.subtasks, result.subtask_intervals, strict=True
    ):
        k = (
            prefix.failure_sample(sub, atom, total, dt, n)
            if prefix.verdict_of(*bounds) == "violated"
            else None
        )
        at = None if k is None else round(k * dt, 12)
        if spec in entered:
            at = entered[spec] if at is None else min(at, entered[spec])
        times.append(at)
    failed = [x for x in times if x is not None]
    spec_failed = result.spec_verdict == "violated" or bool(result.avoidance)
    return times, (min(failed) if failed and spec_failed else None)


def _monitored(team: TeamMission, dt: float) -> Formula:
    if abs(dt - team.tau) <= UNIFORM_RTOL * team.tau:
        return team.formula
    import warnings

    from stlctl.stl.parser import parse

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the per-robot check already notes the period
        return parse(team.spec, tau=dt)


__all__ = [
    "PAIR_TOL",
    "Approach",
    "TeamCheckResult",
    "check_team",
    "failure_times",
    "pair_approaches",
    "robot_spec",
    "segment_approach",
    "team_atoms",
]
