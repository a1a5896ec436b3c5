"""Tests of the field benchmark part (benchmarks/bench_field.py) and its missions
(benchmarks/field/): every mission validates and names its source, the random scenarios are
stlpy's draws, and the verdicts and table on fake results.  Nothing here solves a mission."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from shapely.geometry import Point, box
from shapely.ops import unary_union
from typer.testing import CliRunner

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_field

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
    from stlctl.mission.files import load_mission_file

    m = load_mission_file(bench_field.mission_path(stem))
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
    from stlctl.mission.files import load_mission_file

    obs = load_mission_file(bench_field.mission_path("stlpy-multitarget")).obstacles[0]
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
    line = bench_field.summarise(sc, rows, 100)
    assert line["as_expected"] == 100 and not line["failures"] and bench_field._ok(line)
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
    text = "\n".join(bench_field.render_lines(data))
    assert "2 × Test CPU" in text
    assert (
        "| sun-door-puzzle-1 | STLPlanning | 300 | 3/5 | 0.80 s | <= 1 s | 4.50 s | 3020 s" in text
    )
    assert "| time_limit: 2 |" in text
    assert "| sun-rover | STLPlanning | 300 | 2/2 (of 5) | 0.70 s | <= 1 s | 3.86 s | 866 s" in text
    bench_field.print_table(data)
    out = capsys.readouterr().out
    assert "sun-door-puzzle-1 seed 3: infeasible (time_limit) after 60.0 s: m" in out
    rows = bench_field.targets(data)
    assert [ok for *_, ok in rows] == [False, False]
    assert bench_field.targets(None) == [] and bench_field.render_lines(None) == []
