"""Tests of the teamscale benchmark part (benchmarks/bench_teamscale.py) and of the mission
generator (benchmarks/make_mastl.py): the committed files are what the generator writes."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_teamscale
import make_mastl


@pytest.mark.parametrize(("family", "n"), make_mastl.SET)
def test_committed_mastl_missions_are_what_the_generator_writes(family: str, n: int) -> None:
    path = make_mastl.OUT / f"mastl-{family}-{n}.yaml"
    assert path.read_text() == make_mastl.mission_text(family, n)


@pytest.mark.parametrize("n", (8, 16, 32))
def test_starts_are_in_the_area_and_far_enough_apart(n: int) -> None:
    pts = make_mastl.starts(n)
    assert len(pts) == n
    for i, (x, y, _) in enumerate(pts):
        assert 0 <= x <= make_mastl.AREA and 0 <= y <= make_mastl.AREA
        for a, b, _ in pts[i + 1 :]:
            assert math.hypot(x - a, y - b) >= make_mastl.MIN_START_GAP


def test_render_lines_puts_the_published_milp_row_beside_each_measurement() -> None:
    row = {
        "family": "cover", "robots": 16, "seeds": 3, "solved_and_accepted": 2,
        "median_seconds": 4.5, "seconds_per_robot": 0.281, "target_seconds": 5.0,
    }  # fmt: skip
    data = {"meta": {"time_limit": 30, "seeds": 3, "cpu_count": 2}, "results": [row]}
    lines = bench_teamscale.render_lines(data)
    assert any(
        "| cover | 16 | 2/3 | 4.50 | 0.281 | - | 5.0 | 20.14 | 76.25 % |" in x for x in lines
    )
    assert "Table 1" in lines[-1]
    row["median_cpu_seconds"] = 1.25  # user + sys, beside the wall time of a loaded machine
    lines = bench_teamscale.render_lines(data)
    assert any("| 0.281 | 1.25 | 5.0 |" in x for x in lines)
    assert bench_teamscale.render_lines(None) == []
