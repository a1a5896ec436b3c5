"""Tests of the solvers benchmark part (benchmarks/bench_solvers.py): the pick, the rows."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_solvers


def _mission(name: str, ipopt: tuple[int, float], fatrop: tuple[int, float]) -> dict[str, Any]:
    def one(solved: int, seconds: float) -> dict[str, Any]:
        return {"solved": solved, "iterations": 20, "seconds": seconds, "build_seconds": 0.1}

    return {"mission": name, "K": 500, "runs": 3, "ipopt": one(*ipopt), "fatrop": one(*fatrop)}


def _data(missions: list[dict[str, Any]]) -> dict[str, Any]:
    return {
        "meta": {"seeds": 3, "k_seeds": 1, "date": "today", "git": {"commit": "abc"}},
        "missions": missions,
        "k": [],
        "winner": bench_solvers.winner(missions),
    }


def test_fatrop_is_picked_only_when_as_successful_and_faster_everywhere() -> None:
    both = [_mission("a", (3, 0.2), (3, 0.1)), _mission("b", (3, 0.4), (3, 0.3))]
    assert bench_solvers.winner(both)["pick"] == "fatrop"
    slower_once = [_mission("a", (3, 0.2), (3, 0.1)), _mission("b", (3, 0.4), (3, 0.5))]
    assert bench_solvers.winner(slower_once)["pick"] == "ipopt"
    less_often = [_mission("a", (3, 0.2), (2, 0.1)), _mission("b", (3, 0.4), (3, 0.3))]
    w = bench_solvers.winner(less_often)
    assert w["pick"] == "ipopt" and not w["fatrop_equal_success"]
    assert bench_solvers.winner([])["pick"] == "ipopt"


def test_cpu_seconds_decide_where_recorded() -> None:
    a = _mission("a", (3, 0.2), (3, 0.1))  # FATROP faster by the wall...
    a["ipopt"]["cpu"], a["fatrop"]["cpu"] = 0.15, 0.4  # ... slower by the CPU
    assert bench_solvers.winner([a])["pick"] == "ipopt"
    a["fatrop"]["cpu"] = 0.1
    assert bench_solvers.winner([a])["pick"] == "fatrop"
    lines = bench_solvers.render_lines(_data([a]))
    assert "| a | 500 | 3/3 | 20 | 0.200 | 0.150 | 3/3 | 20 | 0.100 | 0.100 |" in lines


def test_rows_and_target() -> None:
    data = _data([_mission("a", (3, 0.2), (2, 0.9))])
    lines = bench_solvers.render_lines(data)
    assert "| a | 500 | 3/3 | 20 | 0.200 | – | 2/3 | 20 | 0.900 | – |" in lines
    assert any("Default by the measurements: **ipopt**" in ln for ln in lines)
    ((_, measured, ok),) = bench_solvers.targets(data)
    assert ok is False and "fatrop 2/3" in measured and "a (fatrop 2/3)" in measured
    assert bench_solvers.targets(None) == [] and bench_solvers.render_lines(None) == []


def test_target_counts_what_whole_solve_solves() -> None:
    m = _mission("u", (1, 0.2), (1, 0.3))  # the first plan's problem: 1 of 3 seeds
    m["ipopt"]["solve_solved"], m["fatrop"]["solve_solved"] = 3, 2  # after replanning
    ((_, measured, ok),) = bench_solvers.targets(_data([m]))
    assert ok is False and "ipopt 3/3, fatrop 2/3" in measured and "u (fatrop 2/3)" in measured
    lines = bench_solvers.render_lines(_data([m]))
    assert any("u: ipopt 1/3 first problems, whole `solve` 3/3, fatrop 1/3" in ln for ln in lines)
    m["fatrop"]["solve_solved"] = 3
    ((_, measured, ok),) = bench_solvers.targets(_data([m]))
    assert ok is True and "short" not in measured
