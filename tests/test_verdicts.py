"""Issue 20, parts 2, 3 and ``--t0``: verdicts a user can trust.

- a trajectory that stops before the spec's horizon is ``inconclusive`` (exit 1) when the
  missing samples decide the spec, never ``satisfied``;
- an avoided region crossed between two samples is ``violated``, with its time;
- ``--t0 first|SECONDS`` shifts a file's times, a far first pose is warned about;
- ``solve`` holds the robot to the spec's horizon when the plan of a strengthening ends early.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner, Result

from stlctl.avoidance import AVOID_TOL, forbiddings
from stlctl.check import check_trajectory
from stlctl.cli import app
from stlctl.hold import hold_to
from stlctl.mission import load_mission, load_mission_file
from stlctl.stl.parser import parse
from stlctl.stl.prefix import failure_sample, padded, robustness_bounds, verdict_of
from stlctl.stl.robustness import robustness_signal

from .conftest import ROOT

runner = CliRunner()

STRIP = {
    "name": "strip",
    "workspace": {"box": [0, 0, 10, 6]},
    "tau": 0.5,
    "robot": {"start": [1.0, 3.0, 0.0], "v": [-2, 2], "omega": [-1, 1], "radius": 0.1},
    "regions": {
        "c": {"box": [4.95, 0, 5.05, 6]},  # a 10 cm strip across the map
        "home": {"box": [0, 0, 10, 6]},
        "goal": {"box": [8, 2, 9, 4]},
        "pond": {"circle": {"center": [5.0, 3.0], "radius": 0.3}},
    },
    "spec": "G[0,60] !c & G[0,60] home",
}


def mission_file(tmp_path: Path, spec: str | None = None, **over: object) -> Path:
    data = json.loads(json.dumps(STRIP))
    if spec is not None:
        data["spec"] = spec
    data.update(over)
    p = tmp_path / "m.yaml"
    p.write_text(yaml.safe_dump(data), encoding="utf-8")
    return p


def csv_file(tmp_path: Path, t: np.ndarray, xy: np.ndarray, name: str = "traj.csv") -> Path:
    p = tmp_path / name
    rows = [
        "t,x,y",
        *(f"{float(a)!r},{float(x)!r},{float(y)!r}" for a, (x, y) in zip(t, xy, strict=True)),
    ]
    p.write_text("\n".join(rows) + "\n", encoding="utf-8")
    return p


def run(*args: str | Path) -> Result:
    return runner.invoke(app, ["check", *map(str, args)])


def line_across(x0: float, step: float, n: int, y: float = 3.0) -> tuple[np.ndarray, np.ndarray]:
    """``n`` samples at tau 0.5 from ``(x0, y)`` moving ``step`` in x each, up to x = 9."""
    x = np.minimum(x0 + step * np.arange(n), 9.0)
    return 0.5 * np.arange(n), np.c_[x, np.full(n, y)]


# ------------------------------------------------------------------------------ inconclusive


def test_short_csv_is_inconclusive_not_satisfied(tmp_path: Path) -> None:
    """The issue's case: 0.2 s of samples for ``G[0,60] !c & G[0,60] home``."""
    m = mission_file(tmp_path)
    p = csv_file(tmp_path, np.array([0.0, 0.1, 0.2]), np.array([[1, 3], [1.01, 3], [1.02, 3]]))
    r = run(p, "--mission", m)
    assert r.exit_code == 1, r.output
    assert "inconclusive" in r.stdout and "\nsatisfied" not in r.stdout
    assert "ok" not in r.stdout.split("samples:")[0]  # no sub-task row says ok
    r = run(p, "--mission", m, "--json")
    assert r.exit_code == 1
    d = json.loads(r.stdout)
    assert d["verdict"] == "inconclusive" and d["satisfied"] is False
    assert [s["verdict"] for s in d["subtasks"]] == ["inconclusive", "inconclusive"]
    assert d["robustness_bounds"][0] == "-Infinity" and d["robustness_bounds"][1] == 1.0
    assert any("before the spec's horizon" in why for why in d["reasons"])


def test_short_trajectory_already_decided_is_satisfied_or_violated(tmp_path: Path) -> None:
    """Samples that decide the spec give a verdict although the file stops short."""
    t, xy = line_across(7.0, 0.5, 5)  # reaches the goal (x >= 8) at t = 1 s, ends at 2 s
    reach = csv_file(tmp_path, t, xy)
    r = run(reach, "--mission", mission_file(tmp_path, "F[0,60] goal"), "--json")
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["verdict"] == "satisfied"
    t, xy = line_across(4.0, 0.5, 4)  # sample 2 at x = 5.0, inside the strip
    r = run(csv_file(tmp_path, t, xy), "--mission", mission_file(tmp_path), "--json")
    d = json.loads(r.stdout)
    assert r.exit_code == 1 and d["verdict"] == "violated"
    assert d["subtasks"][0]["verdict"] == "violated" and d["subtasks"][0]["fails_at"] == 1.0
    assert d["subtasks"][1]["verdict"] == "inconclusive"


def test_bounds_and_failure_sample_of_a_short_signal() -> None:
    """``robustness_bounds`` with the missing samples unknown; no failure before it is one."""
    f = parse("F[0,4] p", regions=["p"], tau=1.0)
    sig = {"p": np.array([-1.0, -2.0])}
    atom = padded(lambda name: sig[name], 2, 5)
    assert robustness_bounds(f, atom, 5, 1.0, 2) == (-1.0, math.inf)
    assert verdict_of(-1.0, math.inf) == "inconclusive"
    assert failure_sample(f, atom, 5, 1.0, 2) is None  # p may still come
    g = parse("G[0,4] p", regions=["p"], tau=1.0)
    assert robustness_bounds(g, atom, 5, 1.0, 2) == (-math.inf, -2.0)
    assert failure_sample(g, atom, 5, 1.0, 2) == 0


def test_implies_has_bounds_and_a_failure_time(tmp_path: Path) -> None:
    """A violated response used to crash the failure time (``->`` had no interval rule)."""
    spec = "G[0,4] (c -> F[0,1] goal)"
    f = parse(spec, regions=["c", "goal"], tau=1.0)
    sig = {"c": np.array([-1.0, 1.0, -1.0, -1.0, -1.0, -1.0]), "goal": np.full(6, -1.0)}
    assert failure_sample(f, lambda n: sig[n], 6, 1.0) == 2
    rho = float(robustness_signal(f, lambda n: sig[n], 6, 1.0)[0])
    assert robustness_bounds(f, lambda n: sig[n], 6, 1.0, 6) == (rho, rho)
    t, xy = line_across(4.5, 0.5, 13)  # at x = 5.0 (in c) at t = 0.5 s, never at the goal
    xy[:, 1] = 1.0
    r = run(csv_file(tmp_path, t, xy), "--mission", mission_file(tmp_path, spec), "--json")
    assert r.exit_code == 1, r.output
    assert json.loads(r.stdout)["subtasks"][0]["fails_at"] == 1.5


# ------------------------------------------------------------------- avoidance between samples


def test_strip_crossed_between_samples_is_violated(tmp_path: Path) -> None:
    """tau 0.5, 0.2 m per step: samples at x = 4.9 and 5.1, none in the 10 cm strip."""
    t, xy = line_across(0.9, 0.2, 121)
    assert not np.any((xy[:, 0] > 4.95) & (xy[:, 0] < 5.05))
    p, m = csv_file(tmp_path, t, xy), mission_file(tmp_path)
    r = run(p, "--mission", m, "--json")
    assert r.exit_code == 1, r.output
    d = json.loads(r.stdout)
    assert d["verdict"] == "violated" and d["spec_verdict"] == "satisfied"  # samples: fine
    (row,) = d["avoidance"]
    assert row["region"] == "c" and row["segment"] == 20 and row["spec"] == "G[0,60] !c"
    assert row["enters"] == pytest.approx(10.0 + 0.5 * 0.05 / 0.2, abs=1e-6)
    assert d["subtasks"][0]["verdict"] == "violated" and d["subtasks"][0]["crossed_at"]
    assert any("between samples" in why for why in d["reasons"])
    r = run(p, "--mission", m)
    assert r.exit_code == 1 and "between samples" in r.stdout and "violated" in r.stdout


def test_touching_the_boundary_is_not_a_crossing(tmp_path: Path) -> None:
    """A segment from the strip's edge along it, and a sample on the edge, are allowed."""
    mission = load_mission(json.loads(json.dumps(STRIP)))
    t = 0.5 * np.arange(121)
    xy = np.c_[np.full(121, 4.95), 3.0 + 0.01 * np.arange(121)]  # along the edge x = 4.95
    res = check_trajectory(mission, t, xy)
    assert res.avoidance == () and res.verdict == "satisfied", res.reasons
    xy = np.c_[np.full(121, 4.95 + AVOID_TOL / 2), np.full(121, 3.0)]  # a hair deep: robustness
    res = check_trajectory(mission, t, xy)  # < 0 at the samples, but not a crossing
    assert res.avoidance == () and res.spec_verdict == "violated"


def test_until_forbids_only_until_its_right_side_holds() -> None:
    mission = load_mission({**json.loads(json.dumps(STRIP)), "spec": "!c U[0,60] goal"})
    t = 0.5 * np.arange(121)
    there = np.r_[np.linspace(8.5, 8.5, 10), np.linspace(8.5, 1.0, 111)]  # goal first, back
    xy = np.c_[there, np.full(121, 3.0)]
    assert check_trajectory(mission, t, xy).verdict == "satisfied"
    back = np.c_[np.minimum(0.9 + 0.2 * np.arange(121), 8.5), np.full(121, 3.0)]
    res = check_trajectory(mission, t, back)  # crosses c at t = 10 s, before the goal
    assert res.verdict == "violated" and res.avoidance[0]["segment"] == 20


def test_circle_region_is_exact() -> None:
    """A chord 1 mm inside the exact circle crosses it (the polygon of the circle is not used)."""
    mission = load_mission({**json.loads(json.dumps(STRIP)), "spec": "G[0,10] !pond"})
    y = 3.0 + 0.3 - 1e-3
    xy = np.array([[4.0, y], [6.0, y]] + [[6.0, y]] * 19)
    assert check_trajectory(mission, 0.5 * np.arange(21), xy).verdict == "violated"
    xy[:, 1] = 3.0 + 0.3 + 1e-6
    assert check_trajectory(mission, 0.5 * np.arange(21), xy).verdict == "satisfied"


@pytest.mark.parametrize(
    ("spec", "want"),
    [
        ("G[0,10] !c", [("c", 0, 10)]),
        ("G[2,4] (!c & !pond & home)", [("c", 2, 4), ("pond", 2, 4)]),
        ("G[0,4] !(c | pond)", [("c", 0, 4), ("pond", 0, 4)]),
        ("G[1,3] G[0,2] !c", [("c", 1, 5)]),
        ("G[0,4] !F[0,2] c", [("c", 0, 6)]),
        ("F[0,4] G[0,2] !c | G[0,3] !pond", []),  # depends on the trajectory: not judged
        ("G[0,4] (c -> F[0,1] goal)", []),
    ],
)
def test_forbiddings(spec: str, want: list[tuple[str, int, int]]) -> None:
    f = parse(spec, regions=list(STRIP["regions"]), tau=1.0)  # type: ignore[arg-type]
    subs = f.children if type(f).__name__ == "And" else (f,)
    got = forbiddings(subs, 1.0, lambda g: np.zeros(20))
    assert [(x.atom, x.k0, x.k1) for x in got] == want


# ------------------------------------------------------------------------------------ --t0


def epoch_csv(tmp_path: Path, start: float = 1_734_000_000.0) -> Path:
    t, xy = line_across(1.0, 0.2, 121)
    return csv_file(tmp_path, start + t, xy, "bag.csv")


def test_epoch_times_are_refused_with_a_hint(tmp_path: Path) -> None:
    r = run(epoch_csv(tmp_path), "--mission", mission_file(tmp_path))
    assert r.exit_code == 2
    assert "t must start at 0" in r.output and "--t0 first" in r.output


def test_t0_first_and_seconds_shift_the_times(tmp_path: Path) -> None:
    p, m = epoch_csv(tmp_path), mission_file(tmp_path, "G[0,60] home & F[0,60] goal")
    r = run(p, "--mission", m, "--t0", "first", "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    assert d["duration"] == pytest.approx(60.0) and d["verdict"] == "satisfied"
    assert any("--t0 first" in n for n in d["notes"])
    r = run(p, "--mission", m, "--t0", "1733999999.5", "--json")  # 0.5 s before the file
    assert r.exit_code == 2 and "t must start at 0" in r.output
    r = run(p, "--mission", m, "--t0", "1734000000", "--json")
    assert r.exit_code == 0, r.output
    r = run(p, "--mission", m, "--t0", "soon")
    assert r.exit_code == 2 and "--t0" in r.output and "Traceback" not in r.output


def test_far_first_pose_is_warned_about(tmp_path: Path) -> None:
    """More than 2 x radius + 0.1 m from the start (0.3 m for radius 0.1): a warning."""
    t, xy = line_across(1.0, 0.2, 121)
    m = mission_file(tmp_path, "G[0,60] home")
    r = run(csv_file(tmp_path, t, xy), "--mission", m)
    assert r.exit_code == 0 and "first pose" not in r.output
    r = run(csv_file(tmp_path, t, xy + np.array([0.0, 0.5])), "--mission", m, "--json")
    assert r.exit_code == 0
    assert any("first pose" in n and "0.5 m" in n for n in json.loads(r.stdout)["notes"])


def test_t0_is_refused_for_a_trajectory_json(tmp_path: Path) -> None:
    data = {
        "format": "stlctl.trajectory/1",
        "tau": 0.5,
        "t": [0.0, 0.5],
        "states": [[1, 3, 0], [1, 3, 0]],
        "mission": json.loads(json.dumps(STRIP)),
    }
    p = tmp_path / "trajectory.json"
    p.write_text(json.dumps(data))
    r = run(p, "--t0", "first")
    assert r.exit_code == 2 and "--t0" in r.output


# -------------------------------------------------------------------------- solve: held tail


def test_hold_to_repeats_the_last_state_with_zero_inputs() -> None:
    states = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0]])
    t, s, u = hold_to(states, np.array([[1.0, 0.0]]), 4, 0.1)
    assert t.tolist() == [0.0, 0.1, 0.2, 0.3, 0.4]
    assert s.tolist() == [[0, 0, 0]] + [[0.1, 0, 0]] * 4 and u.tolist() == [[1, 0]] + [[0, 0]] * 3
    same = hold_to(s, u, 2, 0.1)  # never shortened
    assert len(same[0]) == 5


def test_solve_covers_the_spec_horizon_not_the_strengthening() -> None:
    """missions/response.yaml: ``G[0,30] (wet -> F[0,6] dryer)`` is planned as ``G[0,30]
    !wet`` (30 s), the spec looks 36 s ahead; the trajectory lasts 36 s, the tail held."""
    from stlctl.pipeline import solve

    mission = load_mission_file(ROOT / "missions" / "response.yaml")
    res = solve(mission, seed=0)
    assert res.solved, res.message
    assert res.decomposition is not None and res.decomposition.K < mission.K  # shorter plan
    assert res.t is not None and res.states is not None and res.controls is not None
    assert len(res.t) - 1 == mission.K == 360 and res.t[-1] == pytest.approx(36.0)
    K = res.decomposition.K
    assert np.all(res.controls[K:] == 0.0) and np.all(res.states[K:] == res.states[K])
    assert res.check.covers_horizon and res.check.verdict == "satisfied"


# ------------------------------------------------------------------------------------ teams

TEAM = {
    "name": "duo",
    "workspace": {"box": [0, 0, 10, 6]},
    "tau": 0.5,
    "robots": {
        "r1": {"start": [1, 2, 0], "v": [-2, 2], "omega": [-1, 1], "radius": 0.1},
        "r2": {"start": [1, 4, 0], "v": [-2, 2], "omega": [-1, 1], "radius": 0.1},
    },
    "separation": 0.1,
    "regions": {"c": {"box": [4.95, 0, 5.05, 6]}, "home": {"box": [0, 0, 10, 6]}},
    "spec": "G[0,10] !(r1.c | r2.c) & G[0,10] r1.home & G[0,10] r2.home",
}


def team_csv(tmp_path: Path, t: np.ndarray, x: np.ndarray, t_offset: float = 0.0) -> Path:
    lines = ["t,robot,x,y"] + [
        f"{float(t[k] + t_offset)!r},{r},{float(x[k])!r},{y}"
        for r, y in (("r1", 2.0), ("r2", 4.0))
        for k in range(len(t))
    ]
    p = tmp_path / "team.csv"
    p.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return p


def team_mission(tmp_path: Path) -> Path:
    p = tmp_path / "duo.yaml"
    p.write_text(yaml.safe_dump(TEAM), encoding="utf-8")
    return p


def test_team_short_trajectory_is_inconclusive(tmp_path: Path) -> None:
    p = team_csv(tmp_path, np.array([0.0, 0.5]), np.array([1.0, 1.0]))
    r = run(p, "--mission", team_mission(tmp_path), "--json")
    assert r.exit_code == 1, r.output
    d = json.loads(r.stdout)
    assert d["verdict"] == "inconclusive" and d["satisfied"] is False
    assert {s["verdict"] for s in d["subtasks"]} == {"inconclusive"}
    r = run(p, "--mission", team_mission(tmp_path))
    assert r.exit_code == 1 and "inconclusive" in r.stdout


def test_team_strip_crossed_between_samples_is_violated(tmp_path: Path) -> None:
    """Both robots cross the strip between samples (4.9 -> 5.1); the shared conjunct says so."""
    t = 0.5 * np.arange(21)
    x = np.minimum(1.1 + 0.2 * np.arange(21), 8.0)
    r = run(team_csv(tmp_path, t, x), "--mission", team_mission(tmp_path), "--json")
    assert r.exit_code == 1, r.output
    d = json.loads(r.stdout)
    assert d["verdict"] == "violated" and d["spec_verdict"] == "satisfied"
    assert {(c["region"], c["segment"]) for c in d["avoidance"]} == {("r1.c", 19), ("r2.c", 19)}


def test_team_t0_first(tmp_path: Path) -> None:
    t = 0.5 * np.arange(21)
    p = team_csv(tmp_path, t, np.full(21, 1.0), t_offset=1_734_000_000.0)
    r = run(p, "--mission", team_mission(tmp_path))
    assert r.exit_code == 2 and "t must start at 0" in r.output
    r = run(p, "--mission", team_mission(tmp_path), "--t0", "first", "--json")
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["verdict"] == "satisfied"


def test_pairs_of_one_region_at_consecutive_steps_share_a_box() -> None:
    """paper-scenario-2, seed 1, before: the boxes of ``!p4`` at steps 9 and 10 (below p4,
    right of it) let segment 9 cut p4's corner 2.9 cm deep; now both ends share one box."""
    from shapely.geometry import box

    from stlctl.corridor import pair_constraints
    from stlctl.pairs import SatisfactionPair

    ws = box(0, 0, 10, 6)
    free = ws.difference(box(0.0, 2.6, 1.8, 3.3))
    f = parse("!p4", regions=["p4"], tau=0.1)
    gamma = np.array([[1.7995, 2.3651], [1.9302, 2.5276], [2.0609, 2.6901], [2.1916, 2.8526]])
    pairs = [SatisfactionPair(k, f, free) for k in range(4)]
    rows = pair_constraints(pairs, gamma, ws, 0.05)
    at = {k: {rows.polygons[i].wkt for i in rows.rows_pair[rows.rows_k == k]} for k in range(4)}
    for k in range(3):
        assert at[k] & at[k + 1], (k, at)  # one box holds both ends of segment k
    assert len(set.union(*at.values())) > 1  # the boxes differ (below p4, right of it)
    assert rows.violation(gamma) == 0.0  # the plan is still a feasible point
