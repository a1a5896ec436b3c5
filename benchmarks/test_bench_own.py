"""Tests of the ``own`` benchmark part (benchmarks/bench_own.py): the checker process accepts a
witness and rejects a trajectory that misses the spec, and the verdicts and table on fake
results.  One small solve (either-or-walled) runs the success path end to end."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_own

ROOT = Path(__file__).resolve().parents[1]


def _csv(tmp: Path, shift: float) -> Path:
    """tests/data/walled's witness moved by ``shift`` metres in x (far enough, and it misses
    both chargers)."""
    lines = (ROOT / "tests/data/walled/either-or-walled.csv").read_text().splitlines()
    rows = [lines[0]]
    for r in lines[1:]:
        t, x, *rest = r.split(",")
        rows.append(",".join([t, f"{float(x) + shift:.9f}", *rest]))
    out = tmp / f"t{shift:g}.csv"
    out.write_text("\n".join(rows) + "\n")
    return out


def test_the_checker_process_accepts_the_witness_and_rejects_a_miss(tmp_path: Path) -> None:
    good, bad = _csv(tmp_path, 0.0), _csv(tmp_path, -1.0)
    verdict = bench_own.check_many([good, bad], ROOT / "missions/either-or-walled.yaml")
    assert verdict == {str(good): True, str(bad): False}


def test_success_solves_and_checks_in_another_process(tmp_path: Path) -> None:
    rows = bench_own.success("either-or-walled", 1, tmp_path)
    assert rows[0]["status"] == "solved" and rows[0]["check_satisfied"] is True


def _line(stem: str, verified: int, seeds: int = 100) -> dict[str, Any]:
    return {"mission": stem, "seeds": seeds, "verified": verified, "solved_rejected": 0,
            "solve_cpu_median_s": 1.0, "solve_cpu_p90_s": 1.5, "plans_over_1": 0,
            "failed": [{"seed": 3, "status": "unsolved", "reason": "time_limit"}]}  # fmt: skip


def test_targets_need_every_mission_at_95_of_100_and_the_cpu_median() -> None:
    data = {
        "meta": {},
        "success": [_line(s, 95) for s in bench_own.STEMS],
        "missions": [{"mission": s, "cpu_median_s": 1.9, "cpu_p90_s": 2.5, "seeds": 20,
                      "verified": 20, "load1_median": 8.0} for s in bench_own.STEMS],
    }  # fmt: skip
    (ok_rate, ok_cpu) = bench_own.targets(data)
    assert ok_rate[2] is True and ok_cpu[2] is True
    data["success"][1] = _line(bench_own.STEMS[1], 94)
    data["missions"][2]["cpu_median_s"] = 2.1
    (ok_rate, ok_cpu) = bench_own.targets(data)
    assert ok_rate[2] is False and ok_cpu[2] is False
    data["success"] = [_line(s, 20, 20) for s in bench_own.STEMS]  # too few seeds
    assert bench_own.targets(data)[0][2] is False


def test_the_table_names_the_failed_seeds() -> None:
    data = {"meta": {}, "success": [_line("patrol-hazard", 99)], "missions": []}
    from bench_common import machine_info

    data["success"][0]["meta"] = machine_info(part="own-success")
    text = "\n".join(bench_own.render_lines(data))
    assert "| patrol-hazard | 99/100 | 0 | 1.00 | – | – | – | 3 unsolved (time_limit) |" in text


def test_the_p90_row_needs_every_realistic_mission_at_10_s() -> None:
    stems = bench_own.realistic()
    assert "patrol-hazard" in stems and not any(s.startswith("infeasible-") for s in stems)
    every = {"missions": [{"mission": s, "cpu_p90_s": 3.0, "seeds": 10, "verified": 10,
                           "load1_median": 7.0} for s in stems]}  # fmt: skip
    row = bench_own.p90_line(every)
    assert row is not None and row[2] is True
    every["missions"][0]["cpu_p90_s"] = 10.5
    row = bench_own.p90_line(every)
    assert row is not None and row[2] is False and f"{stems[0]} 10.50 s" in row[1]
    assert bench_own.p90_line({"missions": every["missions"][1:]})[2] is False  # one missing
    assert bench_own.p90_line(None) is None
