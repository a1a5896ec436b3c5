"""Checking a team: closest approach at and between samples, team formula, per-robot checks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stlctl.errors import TrajectoryError
from stlctl.team.check import check_team, robot_spec, segment_approach
from stlctl.team.mission import TeamMission, load_team_mission


def duo(spec: str = "F[0,4] r1.east & F[0,4] r2.west", **kw: object) -> TeamMission:
    data = {
        "workspace": {"box": [0, 0, 10, 6]},
        "tau": 1.0,
        "robots": {
            "r1": {"start": [1, 3, 0], "v": [-3, 3], "omega": [-1, 1], "radius": 0.2},
            "r2": {"start": [9, 3, math.pi], "v": [-3, 3], "omega": [-1, 1], "radius": 0.3},
        },
        "separation": 0.1,
        "obstacles": [{"box": [4.5, 5, 5.5, 6]}],
        "regions": {
            "east": {"box": [8, 0, 10, 6]},
            "west": {"box": [0, 0, 2, 6]},
            "mid": {"box": [4, 2, 6, 4]},
        },
        "spec": spec,
    }
    data.update(kw)
    return load_team_mission(data)


finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
point = st.tuples(finite, finite)


@settings(max_examples=300, deadline=None)
@given(point, point, point, point)
def test_closest_approach_matches_a_brute_force_sampled_reference(
    a0: tuple[float, float],
    a1: tuple[float, float],
    b0: tuple[float, float],
    b1: tuple[float, float],
) -> None:
    pa, pb = np.array([a0, a1]), np.array([b0, b1])
    d, s = segment_approach(pa, pb)
    ss = np.linspace(0.0, 1.0, 2001)
    ref = np.hypot(*((pa[0] - pb[0]) + ss[:, None] * ((pa[1] - pb[1]) - (pa[0] - pb[0]))).T)
    # the closed form is never above the sampled minimum and at most one grid step below it
    w = np.hypot(*((pa[1] - pb[1]) - (pa[0] - pb[0])))
    assert d[0] <= ref.min() + 1e-9
    assert d[0] >= ref.min() - w / 2000 - 1e-9
    assert 0.0 <= s[0] <= 1.0
    at = (pa[0] - pb[0]) + s[0] * ((pa[1] - pb[1]) - (pa[0] - pb[0]))
    assert np.hypot(*at) == pytest.approx(d[0], abs=1e-9)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(point, point), min_size=2, max_size=12))
def test_closest_approach_per_step_over_a_whole_trajectory(rows: list) -> None:
    pa = np.array([r[0] for r in rows], dtype=float)
    pb = np.array([r[1] for r in rows], dtype=float)
    d, _ = segment_approach(pa, pb)
    assert d.shape == (len(rows) - 1,)
    at_samples = np.hypot(*(pa - pb).T)
    assert np.all(d <= np.minimum(at_samples[:-1], at_samples[1:]) + 1e-12)


def test_a_crossing_in_the_middle_of_a_step_is_caught_that_samples_miss() -> None:
    m = duo("true")
    t = np.arange(3.0)
    # r1 and r2 swap places within step 1: 3 m apart at every sample, 0 m at t = 1.5
    s1 = np.array([[3.5, 3.0], [3.5, 3.0], [6.5, 3.0]])
    s2 = np.array([[6.5, 3.0], [6.5, 3.0], [3.5, 3.0]])
    at_samples = np.hypot(*(s1 - s2).T)
    assert at_samples.min() == pytest.approx(3.0)
    res = check_team(m, t, {"r1": s1, "r2": s2})
    assert not res.satisfied
    (p,) = res.pairs
    assert (p.a, p.b, p.step, p.t) == ("r1", "r2", 1, 1.5)
    assert p.distance == pytest.approx(0.0) and p.required == pytest.approx(0.6)
    assert p.violations == 1 and not p.ok
    assert any("'r1' and 'r2' come 0 m apart at t = 1.5" in r for r in res.reasons)
    # passing side by side 0.7 m apart (0.6 needed) is fine
    s2b = s2 + np.array([0.0, 0.7])
    res = check_team(m, t, {"r1": s1, "r2": s2b})
    assert res.satisfied, res.reasons
    assert res.closest is not None and res.closest.distance == pytest.approx(0.7)


def test_team_formula_is_monitored_on_robot_dot_region_signals() -> None:
    m = duo("F[0,2] (r1.mid & r2.mid) & F[1,2] (r1.east | r2.east)")
    t = np.arange(3.0)
    s1 = np.array([[1.0, 3.0], [4.5, 2.5], [4.5, 2.5]])
    s2 = np.array([[9.0, 3.0], [5.5, 3.5], [5.5, 3.5]])
    res = check_team(m, t, {"r1": s1, "r2": s2})
    assert res.robustness < 0  # nobody in east: the allocation sub-task fails
    assert [r >= 0 for _, r in res.subtasks] == [True, False]
    assert res.subtasks[0][1] == pytest.approx(0.5)
    assert not res.satisfied and "team spec violated" in res.reasons[0]
    s2 = np.array([[9.0, 3.0], [5.5, 3.5], [8.5, 3.5]])
    res = check_team(m, t, {"r1": s1, "r2": s2})
    assert res.robustness == pytest.approx(0.5) and res.satisfied


def test_per_robot_checks_name_the_robot() -> None:
    m = duo()
    assert robot_spec(m, "r1") == "F[0,4] east" and robot_spec(m, "r2") == "F[0,4] west"
    t = np.arange(5.0)
    s1 = np.c_[np.linspace(1, 9, 5), np.full(5, 5.5)]  # through the obstacle at the top
    s2 = np.c_[np.linspace(9, 1, 5), np.full(5, 1.0)]
    s1[0] = [1, 3]
    s2[0] = [9, 3]
    res = check_team(m, t, {"r1": s1, "r2": s2})
    assert not res.robots["r1"].satisfied and res.robots["r2"].satisfied
    assert any(r.startswith("robot 'r1': ") and "collide" in r for r in res.reasons)
    d = res.to_dict()
    assert set(d["robots"]) == {"r1", "r2"} and d["closest"]["pair"] == ["r1", "r2"]


def test_controls_are_judged_per_robot() -> None:
    m = duo("true")
    t = np.arange(3.0)
    states = {
        "r1": np.array([[1, 3, 0], [2, 3, 0], [3, 3, 0]], dtype=float),
        "r2": np.array([[9, 3, math.pi], [8, 3, math.pi], [7, 3, math.pi]], dtype=float),
    }
    controls = {"r1": np.array([[1.0, 0], [1.0, 0]]), "r2": np.array([[1.0, 0], [1.0, 0]])}
    res = check_team(m, t, states, controls)
    assert res.satisfied, res.reasons
    controls["r2"] = np.array([[1.0, 0], [5.0, 0]])
    res = check_team(m, t, states, controls)
    assert not res.satisfied
    assert any("robot 'r2'" in r and "bound" in r for r in res.reasons)
    assert any("robot 'r2'" in r and "eq. (23)" in r for r in res.reasons)


def test_missing_or_unknown_robots_are_errors() -> None:
    m = duo()
    t = np.arange(2.0)
    s = np.array([[1.0, 3.0], [1.0, 3.0]])
    with pytest.raises(TrajectoryError, match="no states for robot"):
        check_team(m, t, {"r1": s})
    with pytest.raises(TrajectoryError, match="not in the team"):
        check_team(m, t, {"r1": s, "r2": s + 5, "r9": s})
