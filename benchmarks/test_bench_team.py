"""Tests of the team benchmark part (benchmarks/bench_team.py): the ring map, the verdicts."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_team


@pytest.mark.parametrize("n", bench_team.RING_SIZES)
def test_ring_mission_loads_with_every_robot_sent_to_the_antipodal_point(n: int) -> None:
    from stlctl.team.mission import TeamMission, load_any

    team = load_any(bench_team.ring_mission(n))
    assert isinstance(team, TeamMission) and len(team.robots) == n and team.K == 450
    for i, name in enumerate(team.names):
        goal = team.regions[f"p{(i + n // 2) % n}"].geom.centroid
        start = np.array(team.robots[name].start[:2])
        assert np.hypot(goal.x - 6 + start[0] - 6, goal.y - 6 + start[1] - 6) < 1e-3


def _data(solved: int, rejected: int, median: float) -> dict[str, Any]:
    row = {
        "mission": "door-swap",
        "robots": 2,
        "K": 400,
        "target": 1.5,
        "whole_process": {"median": median, "load_before": 1.0},
        "success": {"seeds": 100, "solved": solved, "rejected": rejected},
    }
    return {"missions": [row], "robots_sweep": []}


def test_targets_need_99_of_100_accepted_none_rejected_and_the_time() -> None:
    assert [ok for *_, ok in bench_team.targets(_data(99, 0, 1.4))] == [True, True]
    assert [ok for *_, ok in bench_team.targets(_data(98, 0, 1.6))] == [False, False]
    assert not bench_team.targets(_data(99, 1, 1.0))[0][2]  # one rejected is a bug
    assert bench_team.targets(None) == []


def test_render_lines_show_each_mission() -> None:
    text = "\n".join(bench_team.render_lines(_data(100, 0, 1.2)))
    assert "| door-swap | 2 | 400 | 100/100 | 0 | 1.20 s | <= 1.5 s |" in text
