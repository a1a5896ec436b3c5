"""The order a team is planned in (issue 23): least slack first (:meth:`TeamSteps.slack_order`)."""

from __future__ import annotations

import contextlib
import warnings
from pathlib import Path

import pytest

from stlctl.errors import StlctlWarning
from stlctl.team.assign import assign
from stlctl.team.mission import TeamMission, load_any, load_team_mission
from stlctl.team.steps import TeamSteps

ROOT = Path(__file__).resolve().parents[1]


class _Run:
    """What :meth:`TeamSteps.slack_order` needs of a run: its stages."""

    def stage(self, name: str) -> contextlib.AbstractContextManager[None]:
        return contextlib.nullcontext()


def _order(team: TeamMission) -> tuple[str, ...]:
    return TeamSteps(team).slack_order(_Run(), assign(team))  # type: ignore[arg-type]


def _load(path: Path) -> TeamMission:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StlctlWarning)
        m = load_any(path)
    assert isinstance(m, TeamMission)
    return m


def test_the_robot_farthest_from_the_gap_is_planned_first() -> None:
    """Sun et al.'s wall-1: four robots in a row below a wall with one gap at x in [4, 5],
    each to the box above its start within 5 s.  r4 (from x = 8, ~7 m through the gap) has
    the least slack, then r1 (x = 2): both need more than half their window to drive, so
    they go first; r2 and r3, next to the gap, keep the team's order."""
    order = _order(_load(ROOT / "benchmarks" / "field" / "teams" / "sun-wall-1.yaml"))
    assert order == ("r4", "r1", "r2", "r3")


def test_robots_with_room_to_spare_keep_the_team_order() -> None:
    order = _order(_load(ROOT / "missions" / "teams" / "corridor-3.yaml"))
    assert order == ("r1", "r2", "r3")


def _two(deadline_r1: float, deadline_r2: float) -> TeamMission:
    return load_team_mission(
        {
            "workspace": {"box": [0, 0, 20, 4]},
            "tau": 0.5,
            "robots": {
                "r1": {"start": [1, 2, 0], "v": [-1, 1], "omega": [-1, 1]},
                "r2": {"start": [10, 2, 0], "v": [-1, 1], "omega": [-1, 1]},
                "r3": {"start": [5, 3, 0], "v": [-1, 1], "omega": [-1, 1]},
            },
            "obstacles": [{"box": [14, 0, 15, 3]}],
            "regions": {"goal": {"box": [17, 0.5, 19, 1.5]}},
            "spec": f"F[0,{deadline_r1:g}] r1.goal & F[0,{deadline_r2:g}] r2.goal",
        }
    )


@pytest.mark.parametrize(("d1", "d2", "first"), [(40, 40, "r1"), (40, 15, "r2"), (35, 40, "r1")])
def test_slack_is_the_deadline_less_the_way_round(d1: float, d2: float, first: str) -> None:
    """r1 is 16 m from the goal, r2 7 m, both round the wall at x = 14 (the planning speed a
    fraction of v_max): with equal deadlines only r1 is tight; a tight deadline for r2 puts
    it first.  r3 has nothing to do: last."""
    order = _order(_two(d1, d2))
    assert order[0] == first and order[-1] == "r3"
