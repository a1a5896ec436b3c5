"""Tests of the field benchmark part (benchmarks/bench_field.py) and its missions
(benchmarks/field/): every mission validates and names its source, the random scenarios are
stlpy's draws, and the verdicts and table on fake results.  Nothing here solves a mission."""

from __future__ import annotations

import sys
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from shapely.geometry import Point, box
from shapely.ops import unary_union
from typer.testing import CliRunner

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_field


def _load(stem: str) -> Any:
    """A field mission, its expected warnings silenced (the sources' walls and doors reach
    past the workspace on purpose; ``validate`` shows them)."""
    from stlctl.errors import StlctlWarning
    from stlctl.mission.files import load_mission_file

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StlctlWarning)
        return load_mission_file(bench_field.mission_path(stem))


FILES = sorted(bench_field.FIELD.glob("*.yaml")) + sorted(bench_field.TEAMS.glob("*.yaml"))


def test_the_scenario_list_and_the_files_agree() -> None:
    assert {p.stem for p in bench_field.FIELD.glob("*.yaml")} == set(bench_field.BY_STEM)
    assert {p.stem for p in bench_field.TEAMS.glob("*.yaml")} == set(bench_field.TEAM_SCENARIOS)


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_every_field_mission_validates_and_names_its_source_first(path: Path) -> None:
    from stlctl.cli import app

    res = CliRunner().invoke(app, ["validate", str(path), "--json"])
    assert res.exit_code == 0, res.output
    first = bench_field.source_line(path)
    assert first.startswith("Source: ")
    assert ("vincekurtz/stlpy" in first) == path.stem.startswith("stlpy-")
    assert ("sundw2014/STLPlanning" in first) == path.stem.startswith("sun-")
    assert "Changed for" in path.read_text().split("\nname:")[0]


def _boxes(stem: str, prefix: str) -> list[tuple[float, float, float, float]]:
    m = _load(stem)
    names = sorted((n for n in m.regions if n.startswith(prefix)), key=lambda n: (len(n), n))
    return [m.regions[n].geom.bounds for n in names]


def _draws(seed: int, count: int, side: float) -> list[tuple[float, float, float, float]]:
    """stlpy's draws: np.random.seed(seed), then (x, y) = uniform(0, 9) twice per shape."""
    np.random.seed(seed)
    out = []
    for _ in range(count):
        x, y = np.random.uniform(0, 9), np.random.uniform(0, 9)
        out.append((x, y, x + side, y + side))
    return out


def test_random_scenarios_are_stlpys_draws() -> None:
    draws = _draws(0, 11, 1.0)  # multitarget: 1 obstacle (2 x 2), then 5 x 2 targets
    want = [(x0, y0, x0 + 1, y0 + 1) for x0, y0, *_ in draws[1:]]
    got = _boxes("stlpy-multitarget", "g")
    assert np.allclose(got, want, atol=1e-4)
    obs = _load("stlpy-multitarget").obstacles[0]
    assert np.allclose(obs.geom.bounds, (*draws[0][:2], draws[0][0] + 2, draws[0][1] + 2), 1e-4)
    assert np.allclose(_boxes("stlpy-stepping-stones", "s"), _draws(1, 15, 1.0), atol=1e-4)


def test_stepping_stones_has_no_continuous_path_so_infeasible_is_expected() -> None:
    stones = [box(*b) for b in _boxes("stlpy-stepping-stones", "s")]
    pieces = list(unary_union(stones).geoms)
    start = next(p for p in pieces if p.intersects(Point(2.0, 1.3)))
    assert not start.intersects(stones[-1])  # the target, s15, is in another piece
    assert bench_field.BY_STEM["stlpy-stepping-stones"].expect == "infeasible"


def _rows(n_ok: int, n_bad: int, wall: float, status: str = "infeasible") -> list[dict[str, Any]]:
    ok = [{"seed": i, "status": "solved", "verified": True, "wall_s": wall} for i in range(n_ok)]
    bad = [
        {"seed": n_ok + i, "status": status, "reason": "time_limit", "wall_s": 60.0, "message": "m"}
        for i in range(n_bad)
    ]
    for r in ok + bad:
        r["K"] = 300
    return ok + bad


def test_targets_need_95_of_the_seeds_asked_and_the_median() -> None:
    sc = bench_field.BY_STEM["sun-door-puzzle-1"]
    assert bench_field._ok(bench_field.summarise(sc, _rows(95, 5, 0.9), 100))
    assert not bench_field._ok(bench_field.summarise(sc, _rows(94, 6, 0.9), 100))
    assert not bench_field._ok(bench_field.summarise(sc, _rows(100, 0, 1.2), 100))
    assert not bench_field._ok(bench_field.summarise(sc, _rows(5, 0, 0.5), 100))  # 95 not run
    rejected = [*_rows(99, 0, 0.5), {"seed": 99, "status": "solved", "verified": False}]
    rejected[-1]["wall_s"] = 0.5
    assert not bench_field._ok(bench_field.summarise(sc, rejected, 100))
    dp2 = bench_field.BY_STEM["sun-door-puzzle-2"]
    assert bench_field._ok(bench_field.summarise(dp2, _rows(100, 0, 3.5), 100))
    assert not bench_field._ok(bench_field.summarise(dp2, _rows(100, 0, 4.5), 100))


def test_an_expected_infeasible_scenario_counts_infeasible_answers() -> None:
    sc = bench_field.BY_STEM["stlpy-stepping-stones"]
    rows = _rows(0, 100, 0.0)
    for r in rows:
        r["wall_s"] = 0.6
    line = bench_field.summarise(sc, rows, 100)  # no certificate: not a proof (issue 20)
    assert line["as_expected"] == 0 and len(line["failures"]) == 100
    for r in rows:
        r["reason"], r["certificate"] = "unreachable", "disconnected"
    line = bench_field.summarise(sc, rows, 100)
    assert line["as_expected"] == 100 and not line["failures"] and bench_field._ok(line)
    [(_, measured, ok)] = bench_field.targets({"scenarios": [line]}, success={})
    assert ok and measured == "1 of 1 met"
    assert not bench_field._ok(bench_field.summarise(sc, _rows(1, 99, 0.6), 100))


def test_table_shows_stlctl_beside_the_published_figures(capsys: pytest.CaptureFixture) -> None:
    meta = {
        "date": "2026-12-22T00:00:00+00:00",
        "cpu_count": 2,
        "cpu_model": "Test CPU",
        "python": "3.11",
        "versions": {"casadi": "3.8"},
        "git": {"commit": "abc"},
        "seeds": 5,
        "time_limit": 60.0,
        "budget": 100.0,
    }
    lines = [
        bench_field.summarise(bench_field.BY_STEM["sun-door-puzzle-1"], _rows(3, 2, 0.8), 5),
        bench_field.summarise(bench_field.BY_STEM["sun-rover"], _rows(2, 0, 0.7), 5),
    ]
    data = {"meta": meta, "scenarios": lines}
    text = "\n".join(bench_field.render_lines(data, success={}))
    assert "2 × Test CPU" in text and "**Hardware.**" in text
    assert (
        "| sun-door-puzzle-1 | STLPlanning | 300 | 3/5 | – | 0.80 s | <= 1 s | – | 4.50 s "
        "| 3020 s" in text
    )
    assert "| time_limit: 2 |" in text
    assert (
        "| sun-rover | STLPlanning | 300 | 2/2 (of 5) | – | 0.70 s | <= 1 s | – | 3.86 s | 866 s"
        in text
    )
    bench_field.print_table(data)
    out = capsys.readouterr().out
    assert "sun-door-puzzle-1 seed 3: infeasible (time_limit) after 60.0 s: m" in out
    [(_, measured, ok)] = bench_field.targets(data, success={})
    assert not ok and measured.startswith("0 of 2 met; missed: sun-door-puzzle-1 3/5 0.80 s")
    assert bench_field.targets(None) == [] and bench_field.render_lines(None) == []


def _stop_and_turn(
    start: tuple[float, float, float],
    waypoints: list[tuple[float, float]],
    v: tuple[float, float],
    omega: float,
    tau: float,
    k: int,
) -> tuple[np.ndarray, np.ndarray]:
    """A witness by eq. (23): at each waypoint turn on the spot at <= omega, then drive
    straight to it at <= v_max (backwards when that needs the smaller turn and v_min < 0);
    then stand still up to step ``k``.  States ``(k+1, 3)``, controls ``(k, 2)``."""
    s = np.array(start, dtype=float)
    states, controls = [s.copy()], []

    def step(vv: float, ww: float) -> None:
        nonlocal s
        s = s + tau * np.array([vv * np.cos(s[2]), vv * np.sin(s[2]), ww])
        states.append(s.copy())
        controls.append((vv, ww))

    def wrap(a: float) -> float:
        return float(np.remainder(a + np.pi, 2 * np.pi) - np.pi)

    for wx, wy in waypoints:
        want, sign = float(np.arctan2(wy - s[1], wx - s[0])), 1.0
        if abs(wrap(want - s[2])) > np.pi / 2 and v[0] < 0:
            want, sign = want + np.pi, -1.0
        while abs(wrap(want - s[2])) > 1e-9:
            step(0.0, float(np.clip(wrap(want - s[2]) / tau, -omega, omega)))
        while (dist := float(np.hypot(wx - s[0], wy - s[1]))) > 1e-9:
            step(sign * min(v[1], -v[0] if sign < 0 else v[1], dist / tau), 0.0)
    assert len(controls) <= k, f"the witness needs {len(controls)} steps, the mission has {k}"
    while len(controls) < k:
        step(0.0, 0.0)
    return np.array(states), np.array(controls)


WITNESSES = {
    # forward only, 1.5 s: under the obstacle disc, then into the goal disc (done by 1.3 s)
    "stlpy-nonlinear-reach-avoid": [(5.6, 3.9), (7.4, 8.2)],
    # k1, d1 to k3, k2, d2, d3 to k4, back, d1, d4 to k5, back, d2, d5 to the goal (29.7 s)
    "sun-door-puzzle-1": [
        *[(4.6, 1.4), (3.0, 0.55), (1.4, 0.55), (2.5, 0.55), (3.0, 2.6), (4.6, 3.9)],
        *[(5.0, 5.45), (6.6, 5.45), (7.0, 1.45), (6.6, 5.45), (5.0, 5.45), (4.6, 3.9)],
        *[(2.5, 0.55), (1.3, 0.8), (1.0, 4.6), (2.6, 4.9), (1.0, 4.6), (1.3, 0.8)],
        *[(2.5, 0.55), (4.6, 3.9), (5.0, 5.45), (7.45, 5.45), (7.45, 6.6), (1.4, 7.0)],
    ],
    # west spots and transmitter, back to c1, over the middle wall to c2, east side, stay
    "sun-rover": [
        *[(2.0, 9.2), (1.5, 5.5), (1.5, 1.5), (1.5, 5.2), (4.5, 5.0), (4.6, 9.4), (7.4, 9.4)],
        *[(7.0, 5.0), (8.4, 8.6), (10.0, 9.2), (10.5, 5.5), (10.5, 2.0), (10.5, 5.2), (7.0, 5.0)],
    ],
}


@pytest.mark.parametrize("stem", sorted(WITNESSES))
def test_scenarios_stlctl_fails_on_are_feasible_as_translated(stem: str) -> None:
    """A stop-and-turn witness for each scenario the recorded run did not solve: `check`
    accepts it with its controls (inputs, eq. (23) and the start judged too)."""
    from stlctl.check import check_trajectory

    m = _load(stem)
    states, controls = _stop_and_turn(
        m.robot.start, WITNESSES[stem], m.robot.v, m.robot.omega[1], m.tau, m.K
    )
    r = check_trajectory(m, m.tau * np.arange(m.K + 1), states, controls)
    assert r.satisfied, r.reasons
    assert r.robustness >= 0.09


def test_cpu_medians_and_in_process_counts_decide_the_target() -> None:
    """The whole processes' CPU median is what meets the time target (their wall median
    follows the load); the success count is the in-process run's when there is one."""
    sc = bench_field.BY_STEM["sun-door-puzzle-1"]
    rows = _rows(10, 0, 3.0)  # wall 3 s under load ...
    for r in rows:
        r["cpu_s"] = 0.9  # ... but 0.9 s CPU
    line = bench_field.summarise(sc, rows, 10)
    assert line["median_cpu_s"] == 0.9 and bench_field._ok(line)
    many = bench_field.summarise(sc, _rows(90, 10, 0.5), 100)
    assert not bench_field._ok(line, many)  # 90 of 100 in process: missed
    assert bench_field._ok(line, bench_field.summarise(sc, _rows(96, 4, 0.5), 100))
    meta = {"date": "d", "cpu_count": 2, "cpu_model": "C", "python": "3.11",
            "versions": {}, "git": {}, "seeds": 10, "time_limit": 60.0}  # fmt: skip
    succ = {"meta": {**meta, "seeds": 100}, "scenarios": [many]}
    text = "\n".join(bench_field.render_lines({"meta": meta, "scenarios": [line]}, succ))
    assert "| 10/10 | 0.90 s | 3.00 s | <= 1 s | 90/100 |" in text and "in-process" in text
    [(_, measured, ok)] = bench_field.targets({"scenarios": [line]}, succ)
    assert not ok and "sun-door-puzzle-1 90/100 0.90 s" in measured
