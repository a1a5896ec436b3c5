"""The team solve end to end (stlctl.team.steps) and the planner's moving-disc hook."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from stlctl.errors import Status
from stlctl.geometry import segment_approach
from stlctl.planner.space import MovingDisc
from stlctl.team.mission import load_any
from stlctl.team.outputs import write_team_result
from stlctl.team.steps import TeamResult, solve_team

MISSIONS = Path(__file__).resolve().parents[1] / "missions" / "teams"
FAST = (
    "door-swap",
    "room-cross-4",
    "cover-sites-3",
    "patrol-meet",
    "pillar-swap-8",
    "handover-rendezvous",
    "door-until",
    "corridor-3",
)


@pytest.fixture(scope="module")
def results() -> dict[str, TeamResult]:
    return {name: solve_team(MISSIONS / f"{name}.yaml", seed=0, time_limit=60) for name in FAST}


def _brute_min(a: np.ndarray, b: np.ndarray, n: int = 200) -> float:
    """Least distance of two piecewise-linear motions, sampled finely between steps."""
    s = np.linspace(0.0, 1.0, n)[:, None]
    out = np.inf
    for k in range(len(a) - 1):
        pa = a[k] + s * (a[k + 1] - a[k])
        pb = b[k] + s * (b[k + 1] - b[k])
        out = min(out, float(np.hypot(*(pa - pb).T).min()))
    return out


@pytest.mark.parametrize("name", FAST)
def test_each_team_mission_solves_and_passes_check_in_another_process(
    name: str, results: dict[str, TeamResult], tmp_path: Path
) -> None:
    res = results[name]
    assert res.status == Status.SOLVED, res.message
    assert res.check is not None and res.check.satisfied
    where = write_team_result(res, tmp_path / name, plots=False)
    report = json.loads(where.read_text())
    assert (
        report["status"] == "solved"
        and len(report["pairs"]) == len(res.mission.names) * (len(res.mission.names) - 1) // 2
    )
    proc = subprocess.run(
        [sys.executable, "-m", "stlctl", "check", str(tmp_path / name / "trajectory.json")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "satisfied" in proc.stdout


def test_the_api_saves_a_team_result_as_solve_does(
    results: dict[str, TeamResult], tmp_path: Path
) -> None:
    """``stlctl.save`` of what ``stlctl.solve`` returns for a team (it raised on a
    TeamResult, reading a lone robot's mission fields)."""
    import stlctl

    out = stlctl.save(results["door-swap"], tmp_path / "t")
    report = json.loads((out / "report.json").read_text())
    assert report["status"] == "solved" and (out / "trajectory.json").is_file()


@pytest.mark.parametrize("name", FAST)
def test_separating_rows_keep_every_refined_pair_apart(
    name: str, results: dict[str, TeamResult]
) -> None:
    res = results[name]
    team = res.mission
    states = res.states
    assert states is not None
    names = team.names
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            need = team.required_distance(a, b)
            got = _brute_min(states[a][:, :2], states[b][:, :2])
            assert got >= need - 1e-6, (a, b, got, need)
            # and the rows hold on the refined trajectory
            rows = res.robots[a].pair_rows
            xy = states[a][:, :2]
            lhs = np.einsum("ij,ij->i", rows.rows_A, xy[rows.rows_k])
            assert (lhs <= rows.rows_b + 1e-6).all()


def test_allocation_gives_each_site_to_a_robot_and_the_trajectory_visits_it(
    results: dict[str, TeamResult],
) -> None:
    res = results["cover-sites-3"]
    assert res.assignment is not None
    chosen = res.assignment.allocated()
    assert len(chosen) == 5 and set(chosen.values()) <= {"r1", "r2", "r3"}
    # s2 sits above r2's start: the cheapest robot for it is r2
    src = next(s for s in chosen if "s2" in s)
    assert chosen[src] == "r2"
    team = res.mission
    states = res.states
    assert states is not None
    for src, robot in chosen.items():
        site = src.split("r1.")[1].split(" ")[0]
        inside = team.regions[site].signed_distance(states[robot][:501, :2]) > 0
        assert inside.any(), (src, robot)


def test_joint_task_puts_both_robots_in_the_hall_at_the_common_time(
    results: dict[str, TeamResult],
) -> None:
    res = results["patrol-meet"]
    assert res.assignment is not None
    (t0,) = res.assignment.common_times().values()
    team = res.mission
    states = res.states
    assert states is not None
    k0, k1 = round(t0 / team.tau), round((t0 + 3) / team.tau)
    for r in ("r1", "r2"):
        d = team.regions["hall"].signed_distance(states[r][k0 : k1 + 1, :2])
        assert (d > 0).all(), r


def test_repeated_rendezvous_meets_at_the_dock_at_least_every_20_s(
    results: dict[str, TeamResult],
) -> None:
    """``G[10,50] F[0,20] (r1.dock & r2.dock)``: for every t in [10, 50] both robots are in
    the dock together at some step in [t, t + 20] (judged on the refined trajectory)."""
    res = results["handover-rendezvous"]
    team, states = res.mission, res.states
    assert states is not None
    dock = team.regions["dock"]
    both = (dock.signed_distance(states["r1"][:, :2]) >= 0) & (
        dock.signed_distance(states["r2"][:, :2]) >= 0
    )
    k = lambda s: round(s / team.tau)  # noqa: E731
    for t in range(k(10), k(50) + 1):
        assert both[t : t + k(20) + 1].any(), t * team.tau
    assert not both[: k(5)].any()  # not trivially: they start in their rooms


def test_until_across_robots_keeps_r1_out_of_the_door_until_r2_is_west(
    results: dict[str, TeamResult],
) -> None:
    res = results["door-until"]
    team, states = res.mission, res.states
    assert states is not None
    west = team.regions["west"].signed_distance(states["r2"][:, :2]) >= 0
    door = team.regions["door"].signed_distance(states["r1"][:, :2]) >= 0
    first = int(np.argmax(west))
    assert west.any() and first <= round(40 / team.tau)
    assert not door[: first + 1].any()
    assert door.any()  # r1 does go through the door afterwards, to the east room


def test_a_robot_with_nothing_to_do_stays_and_the_other_goes_round_it() -> None:
    data = {
        "version": 2,
        "workspace": {"box": [0, 0, 10, 4]},
        "tau": 0.1,
        "robots": {
            "a": {"start": [1, 2, 0], "v": [-1, 1], "omega": [-1, 1], "radius": 0.25},
            "b": {"start": [5, 2.2, 0], "v": [-1, 1], "omega": [-1, 1], "radius": 0.25},
        },
        "separation": 0.1,
        "regions": {"goal": {"box": [8.5, 1.5, 9.5, 2.5]}},
        "spec": "F[0,25] G[0,3] a.goal",
    }
    res = solve_team(load_any(data), seed=1)
    assert res.status == Status.SOLVED, res.message
    assert res.robots["b"].spec == "true"
    states = res.states
    assert states is not None
    assert np.allclose(states["b"][:, :2], [5, 2.2], atol=0.05)  # b stays (problem 22 may drift)
    assert res.check is not None and all(p.ok for p in res.check.pairs)


def test_moving_discs_reject_edges_that_pass_between_samples() -> None:
    team = load_any(MISSIONS / "room-cross-4.yaml")
    from stlctl.planner import planning_space

    space = planning_space(team.robot_mission("r1"))
    assert space.others == () and space.clear_of_others(np.zeros(2), 0, np.ones(2), 5)
    # the other robot crosses the edge head-on between two samples
    other = np.array([[2.0, 0.0], [0.0, 0.0]])
    crowded = space.with_others([MovingDisc(other, 0.5)])
    p0, p1 = np.array([0.0, 0.0]), np.array([2.0, 0.0])
    assert not crowded.clear_of_others(p0, 0, p1, 1)  # samples 2 m apart, they meet at s = 1/2
    d, _ = segment_approach(np.array([p0, p1]), other)
    assert d[0] < 0.5
    # after its plan ends the other robot stays: holding on its last point is refused
    assert not crowded.clear_of_others(np.array([0.2, 0.0]), 5, np.array([0.2, 0.0]), 9)
    assert crowded.clear_of_others(np.array([3.0, 3.0]), 5, np.array([3.0, 3.0]), 9)


def test_time_weighted_nearest_picks_the_vertex_that_waited_aside() -> None:
    from stlctl.planner.rrt import _Tree

    tree = _Tree(np.array([10.0, 3.0]), 0, 8)
    tree.add(np.array([7.0, 3.0]), 40, 0)  # early, in front of the door (blocked)
    tree.add(np.array([8.0, 5.0]), 100, 0)  # waited aside until t = 10 s
    sample, k_sample = np.array([4.0, 3.0]), 150
    assert tree.nearest(sample, k_sample)[0] == 1  # in space only: the blocked vertex
    assert tree.nearest(sample, k_sample, 0.06)[0] == 2  # space + v_cap * tau * gap
    assert tree.nearest(sample, 100, 0.06)[0] == 1  # a vertex not earlier is never nearest
    assert tree.nearest(sample, 0, 0.06)[1] == np.inf


@pytest.mark.parametrize("seed", range(6))
def test_door_swap_the_second_robot_waits_for_the_first_for_every_seed(seed: int) -> None:
    res = solve_team(MISSIONS / "door-swap.yaml", seed=seed, time_limit=60)
    assert res.status == Status.SOLVED, res.message
    states = res.states
    assert states is not None and res.order
    # both pass the door (the wall at x = 6), one after the other
    in_door = {r: np.flatnonzero(np.abs(states[r][:, 0] - 6.0) < 0.2) for r in states}
    assert all(len(k) for k in in_door.values())
    a, b = in_door.values()
    assert a[-1] < b[0] or b[-1] < a[0]
    assert res.check is not None and all(p.ok for p in res.check.pairs)


def test_python_api_dispatches_a_team_mission() -> None:
    import stlctl

    res = stlctl.solve(MISSIONS / "room-cross-4.yaml", stop_after="sample")
    assert isinstance(res, TeamResult) and res.stopped_after == "sample"
    assert all(o.plan is not None for o in res.robots.values())


def test_cli_solve_of_a_team_writes_the_folder_and_json(tmp_path: Path) -> None:
    out = tmp_path / "rc4"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "stlctl",
            "solve",
            str(MISSIONS / "room-cross-4.yaml"),
            "--no-plots",
            "--json",
            "-o",
            str(out),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout)
    assert report["status"] == "solved" and set(report["robots"]) == {"r1", "r2", "r3", "r4"}
    assert all(p["ok"] for p in report["pairs"])
    names = {p.name for p in out.iterdir()}
    assert {"mission.yaml", "trajectory.json", "report.json", "plan-r1.json"} <= names


def test_an_unreachable_task_is_infeasible_not_solved() -> None:
    data = {
        "version": 2,
        "workspace": {"box": [0, 0, 12, 4]},
        "tau": 0.1,
        "robots": {
            "a": {"start": [1, 2, 0], "v": [-1, 1], "omega": [-1, 1], "radius": 0.25},
            "b": {"start": [3, 2, 0], "v": [-1, 1], "omega": [-1, 1], "radius": 0.25},
        },
        "regions": {"far": {"box": [10, 1, 11, 3]}},
        "spec": "F[0,2] (a.far | b.far)",
    }
    res = solve_team(load_any(data), seed=0, time_limit=20)
    assert res.status == Status.INFEASIBLE and res.check is None  # neither robot gets there
    assert res.certificate is not None and res.certificate.kind == "too_far"
    assert res.report()["certificate"]["subtask"] == "F[0,2] (a.far | b.far)"
    assert res.assignment is not None and len(res.assignment.allocations[0].options) == 2


def test_a_repair_adds_lines_where_refined_paths_come_near_and_only_there() -> None:
    """Issue 23 (lazy separating rows): refined paths of r1 and r2 that cross where their
    plans are 1 m apart get lines at the crossing's steps (and the window), on both robots,
    from the plans; asked again, nothing new."""
    from stlctl.pipeline import Leg
    from stlctl.stitch import GlobalPlan
    from stlctl.team.separation import stack
    from stlctl.team.steps import REPAIR_WINDOW, TeamSteps

    team = load_any(MISSIONS / "door-swap.yaml")
    a, b = team.names[:2]
    n = 4 * REPAIR_WINDOW + 1
    mid = (n - 1) // 2
    t = np.arange(n) * team.tau
    x = np.linspace(0, 4, n)
    plan_a, plan_b = np.c_[x, np.zeros(n)], np.c_[x, np.ones(n)]
    path_a = np.c_[x, np.zeros(n), np.zeros(n)]
    path_b = np.c_[x[::-1], np.full(n, 0.05), np.zeros(n)]  # meets a at x = 2 (step mid)
    legs = [
        Leg(r, None, None, GlobalPlan(np.c_[t, p], ()), None, pair_rows=stack([]), states=s)  # type: ignore[arg-type]
        for r, p, s in ((a, plan_a, path_a), (b, plan_b, path_b))
    ]
    steps = TeamSteps(team)
    lined: dict[tuple[str, str], set[int]] = {}
    assert steps._add_lines(legs, lined) == {a, b}
    ks = sorted(lined[(a, b)])
    assert mid - REPAIR_WINDOW in ks and mid - 1 + REPAIR_WINDOW in ks
    assert 0 not in ks and n - 2 not in ks  # far apart there
    for leg, plan in zip(legs, (plan_a, plan_b), strict=True):
        rows = leg.pair_rows
        assert rows is not None and len(rows.rows_k) == 2 * len(ks)
        lhs = np.einsum("ij,ij->i", rows.rows_A, plan[rows.rows_k])
        assert (lhs <= rows.rows_b + 1e-9).all()  # the plans keep their lines
    assert steps._add_lines(legs, lined) == set()
    # paths that come near but keep the required distance get no lines (no conflict)
    legs[1].states = np.c_[x[::-1], np.full(n, team.required_distance(a, b) + 0.02), np.zeros(n)]
    assert steps._add_lines(legs, {}) == set()


def test_a_repair_solves_the_later_robot_of_each_pair_against_the_others_fixed() -> None:
    """Issue 23 (repair with the others fixed): of each conflicting pair the robot planned
    later is the one solved again, once per round; its lines keep it off the fixed robot's
    refined path (plus the pad) at the near steps and the window around, and nowhere else."""
    from stlctl.pipeline import Leg
    from stlctl.stitch import GlobalPlan
    from stlctl.team.separation import stack
    from stlctl.team.steps import FIX_NEAR, FIX_WINDOW, REPAIR_PAD, TeamSteps

    team = load_any(MISSIONS / "door-swap.yaml")
    a, b = team.names[:2]
    steps = TeamSteps(team)
    steps.order = (b, a)  # b planned first: a is the later robot of the pair
    assert steps.repair_choice({(a, b): np.array([3])}) == [a]
    assert steps.repair_choice({(b, a): np.array([3])}) == [a]
    # a's repair failed before: the earlier robot of the pair is tried; both failed: none
    assert steps.repair_choice({(a, b): np.array([3])}, failed={a}) == [b]
    assert steps.repair_choice({(a, b): np.array([3])}, failed={a, b}) == []
    n = 4 * FIX_WINDOW + 1
    mid = (n - 1) // 2
    t = np.arange(n) * team.tau
    x = np.linspace(0, 4, n)
    path_a = np.c_[x, np.zeros(n), np.zeros(n)]
    path_b = np.c_[x[::-1], np.full(n, 0.05), np.zeros(n)]  # meets a at x = 2 (step mid)
    legs = [
        Leg(r, None, None, GlobalPlan(np.c_[t, s[:, :2]], ()), None, pair_rows=stack([]), states=s)  # type: ignore[arg-type]
        for r, s in ((a, path_a), (b, path_b))
    ]
    base = {leg.robot: leg.pair_rows for leg in legs}
    rows = steps.fixed_rows(a, legs, base)
    need = team.required_distance(a, b)
    near = np.flatnonzero(segment_approach(path_a[:, :2], path_b[:, :2])[0] < need + FIX_NEAR)
    lined = set(rows.rows_k.tolist())
    assert mid in lined and int(near.min()) - FIX_WINDOW in lined
    assert 0 not in lined and n - 1 not in lined  # far apart there: no lines
    lhs = np.einsum("ij,ij->i", rows.rows_A, path_a[rows.rows_k, :2])
    assert (lhs > rows.rows_b + 1e-9).any()  # a's path breaks them where it meets b
    # b's fixed positions lie the required distance and both pads beyond each of a's lines
    gap = np.einsum("ij,ij->i", rows.rows_A, path_b[rows.rows_k, :2]) - rows.rows_b
    assert np.allclose(np.hypot(*rows.rows_A.T), 1.0)
    assert (gap >= need + 2 * REPAIR_PAD - 1e-9).all()
