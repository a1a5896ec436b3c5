"""Tests of the random-missions benchmark part (benchmarks/bench_random.py)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_random
import bench_report


def _row(seed: int, status: str, **kw: Any) -> dict[str, Any]:
    row: dict[str, Any] = {
        "seed": seed,
        "spec": f"F[0,{seed + 1}] p",
        "kinds": ["F", "G!"],
        "status": status,
        "reason": "none" if status == "solved" else "planner_exhausted",
        "message": "" if status == "solved" else "local task 0 failed",
        "seconds": 0.1 * (seed + 1),
    }
    if status == "solved":
        row["check"] = {"exit_code": 0, "satisfied": True, "reasons": []}
        row["independent"] = {"ok": True, "reasons": []}
        row["rejected"] = False
    else:
        row["witness_ok"] = True
    row.update(kw)
    return row


def test_summary_line_counts_and_lists() -> None:
    bad = {"ok": False, "reasons": ["segment 3 comes 0.1 m from obstacle 2"]}
    rows = [
        _row(0, "solved"),
        _row(1, "solved", independent=bad, rejected=True),
        _row(2, "unsolved"),
        _row(3, "exception", kinds=["FG"]),
        _row(4, "infeasible"),
    ]
    s = bench_random.summarise(rows)
    assert s["line"] == (
        "2 solved, 1 rejected by the independent check, 1 unsolved, 1 infeasible, 1 errors"
    )
    assert s["rejected"] == 1 and s["rejected_by_stlctl_check"] == 0
    assert [r["seed"] for r in s["rejections"]] == [1]
    assert [g["seed"] for g in s["give_ups"]] == [2, 3, 4]
    assert s["gave_up_with_witness"] == 2 and s["infeasible_with_witness"] == 1
    assert s["by_kind"]["F"] == {"missions": 4, "gave_up": 2, "errors": 0, "rejected": 1}
    assert s["by_kind"]["FG"] == {"missions": 1, "gave_up": 1, "errors": 1, "rejected": 0}


def test_report_shows_the_line_and_the_target() -> None:
    rows = [_row(0, "solved"), _row(1, "unsolved")]
    data = {
        "meta": {
            "date": "d",
            "cpu_count": 2,
            "cpu_model": "cpu",
            "python": "3.11",
            "versions": {},
            "git": {},
            "time_limit": 10.0,
        },
        "summary": bench_random.summarise(rows),
    }
    text = bench_report.render(None, None, None, None, random=data)
    line = "> 1 solved, 0 rejected by the independent check, 1 unsolved, 0 infeasible, 0 errors"
    assert line in text
    ((_target, measured, ok),) = bench_report.targets(None, None, None, random=data)
    assert ok is True and "0 of 1 solved rejected" in measured
    rows[0]["rejected"] = True
    data["summary"] = bench_random.summarise(rows)
    assert bench_random.target(data) is not None
    assert bench_random.target(data)[2] is False  # type: ignore[index]


def test_one_seed_end_to_end() -> None:
    row = bench_random.run_one(2, time_limit=20.0)
    assert row["status"] in ("solved", "unsolved")  # every random mission has a witness
    if row["status"] == "solved":
        assert not row["rejected"], row
    else:
        assert row["witness_ok"]


def test_wide_row_and_table_count_the_new_kinds() -> None:
    rows = [
        _row(0, "solved", kinds=["F", "G=", "forward-only"]),
        _row(1, "infeasible", kinds=["FG=", "door", "slow"]),
        *[_row(s, "solved", kinds=["GF~", "K>=2000"]) for s in range(2, 1000)],
    ]
    data = {"meta": {"time_limit": 10.0, "jobs": 2}, "summary": bench_random.summarise(rows)}
    ((target, measured, ok),) = bench_random.wide_targets(data)
    assert "0.5%" in target and measured.startswith("1/1000 = 0.1% gave up, 0 of 999")
    assert ok is True
    text = "\n".join(bench_random.render_wide_lines(data))
    assert "| `F[t,t] G[c,d] φ` (stay from an exact time) | 1 | 1 (100.0%) | 0 |" in text
    assert "| a door of the robot's width + 10 cm on the witness's path | 1 | 1 (100.0%) |" in text
    assert "| horizon K ≥ 2000 steps | 998 | 0 (0.0%) | 0 |" in text
    assert "Give-ups (seeds; specs and reasons in `random-wide.json`): 1." in text
    assert "1 give-ups on feasible missions (0 at the time limit, a wall-clock limit; 1 " in text
    # too many give-ups, or any rejection, fails; fewer than 1000 missions cannot pass
    data["summary"] = bench_random.summarise(rows[:2] + rows[2:5])
    assert bench_random.wide_targets(data)[0][2] is False
    data["summary"] = bench_random.summarise([_row(0, "solved")])
    assert bench_random.wide_targets(data)[0][2] is None
    # an unsolved run on a feasible mission is a give-up too (issue 20's status)
    data["summary"] = bench_random.summarise([_row(0, "solved"), _row(1, "unsolved")])
    assert bench_random.wide_targets(data)[0][1].startswith("1/2 = 50.0% gave up")
    timed = _row(2, "unsolved")
    timed["reason"] = "time_limit"
    data["summary"] = bench_random.summarise([_row(0, "solved"), _row(1, "unsolved"), timed])
    assert data["summary"]["gave_up_by_reason"]["time_limit"] == 1
    assert "(1 at the time limit, a wall-clock limit; 1 " in "\n".join(
        bench_random.render_wide_lines(data)
    )
    assert bench_random.wide_targets(None) == [] and bench_random.render_wide_lines(None) == []


def test_wide_paragraph_names_the_seeds_and_the_cpu_seconds() -> None:
    """A run from ``--first 200`` says seeds 200..; CPU seconds (a loaded machine's wall
    clock overstates solve times) are shown when the rows have them, not otherwise."""
    rows = [_row(200, "solved"), _row(201, "solved")]
    rows[0]["cpu_seconds"], rows[1]["cpu_seconds"] = 0.5, 1.5
    data = {
        "meta": {"time_limit": 120.0, "jobs": 2, "first_seed": 200},
        "summary": bench_random.summarise(rows),
    }
    assert data["summary"]["solve_cpu_seconds_median"] == 1.0
    text = "\n".join(bench_random.render_wide_lines(data))
    assert "seeds 200..201 of" in text and "(CPU seconds median 1.00, p90 " in text
    del rows[0]["cpu_seconds"], rows[1]["cpu_seconds"]
    data = {"meta": {"time_limit": 10.0}, "summary": bench_random.summarise(rows)}
    text = "\n".join(bench_random.render_wide_lines(data))
    assert "seeds 0..1 of" in text and "CPU seconds" not in text
