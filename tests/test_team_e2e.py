"""The team split end to end with today's one-robot pipeline: each robot solved on its own
for its one-robot formula, the team judged by the team check.  Robots plan independently
here (no space-time avoidance yet), so only what the split promises is asserted: every
robot's formula solved => the whole team formula holds (the strengthening is sound)."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from stlctl import solve
from stlctl.errors import StlctlWarning
from stlctl.team.assign import assign
from stlctl.team.check import check_team
from stlctl.team.mission import TeamMission, load_any

ROOT = Path(__file__).resolve().parents[1]


def pad(states: np.ndarray, controls: np.ndarray, K: int) -> tuple[np.ndarray, np.ndarray]:
    """A robot that is done stays where it is (v = omega = 0) until the team's horizon."""
    n = len(states)
    if n < K + 1:
        states = np.vstack([states, np.tile(states[-1], (K + 1 - n, 1))])
        controls = np.vstack([controls, np.zeros((K + 1 - n, 2))])
    return states[: K + 1], controls[:K]


@pytest.mark.parametrize("name", ["cover-sites-3", "patrol-meet"])
def test_robots_solved_alone_satisfy_the_team_formula(name: str) -> None:
    m = load_any(ROOT / "missions" / "teams" / f"{name}.yaml")
    assert isinstance(m, TeamMission)
    a = assign(m)
    states, controls = {}, {}
    for r, spec in a.formulas().items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", StlctlWarning)
            res = solve(m.robot_mission(r, spec), seed=0, time_limit=60)
        assert res.solved, (r, spec, res.message)
        assert res.states is not None and res.controls is not None
        states[r], controls[r] = pad(res.states, res.controls, m.K)
    out = check_team(m, np.arange(m.K + 1) * m.tau, states, controls)
    assert all(rr.satisfied for rr in out.robots.values()), out.reasons
    assert out.robustness >= 0, out.subtasks  # allocations and the joint task are met
    print(f"\n{name}: team robustness {out.robustness:.3g}, closest pair {out.closest}")
