"""Issue 22, disjunctions: branches in order of free-space travel time, sharing the budget.

- missions/either-or-walled.yaml (a TurtleBot-like robot; the charger near as the crow flies
  is behind a partition) has a witness that ``stlctl check`` accepts (tests/data/walled/);
- the strengthenings order a disjunction's branches by a caller's cost (``prefer``, no
  geometry in the rules), spec order without one;
- :class:`~stlctl.planner.travel.TravelOrder` counts the partition, not the straight line;
- ``solve`` tries the open charger first, and each strengthening gets a fair share of the
  time left among those known to follow (a fake clock, no wall time).
"""

from __future__ import annotations

import itertools
import json
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from stlctl import pipeline
from stlctl.cli.app import app
from stlctl.errors import Reason, Status
from stlctl.mission import load_mission, load_mission_file
from stlctl.planner.travel import LATE_WEIGHT, TravelOrder, target
from stlctl.stl.ast import Formula, format_formula
from stlctl.stl.parser import parse
from stlctl.stl.strengthen import strengthenings

from .conftest import ROOT

WALLED = ROOT / "missions" / "either-or-walled.yaml"
WITNESS = Path(__file__).parent / "data" / "walled" / "either-or-walled.csv"
runner = CliRunner()


def test_the_witness_is_accepted_by_check() -> None:
    from tests.data.walled.witness import either_or_walled

    assert WITNESS.read_text() == either_or_walled()  # the committed file is the generator's
    res = runner.invoke(app, ["check", str(WITNESS), "-m", str(WALLED), "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["satisfied"] is True


# ----------------------------------------------------------------------------- the rules


def _first_formulas(spec: str, prefer: Any = None, n: int = 4) -> list[str]:
    f = parse(spec, tau=0.1)
    return [format_formula(c.formula) for c in itertools.islice(strengthenings(f, 0.1, prefer), n)]


def test_branches_come_in_spec_order_without_a_cost() -> None:
    got = _first_formulas("F[0,30] (G[0,3] a | G[0,3] b)")
    assert got == ["F[0,30] G[0,3] a", "F[0,30] G[0,3] b"]


def test_branches_come_cheapest_first_with_a_cost() -> None:
    def prefer(parts: Any) -> float:
        return 1.0 if any("a" in format_formula(p) for p in parts) else 0.0

    got = _first_formulas("F[0,30] (G[0,3] a | G[0,3] b)", prefer)
    assert got == ["F[0,30] G[0,3] b", "F[0,30] G[0,3] a"]


def test_a_cost_only_reorders_the_candidates() -> None:
    """The same strengthenings (each implies the spec), in another order."""
    spec = "F[0,20] (G[0,2] a | G[0,2] b | F[0,3] c) & G[0,25] !h"

    def prefer(parts: Any) -> float:
        text = " ".join(format_formula(p) for p in parts)
        return -float(sum(ord(ch) for ch in text))  # any order at all

    plain = _first_formulas(spec, None, 50)
    ordered = _first_formulas(spec, prefer, 50)
    assert sorted(plain) == sorted(ordered) and len(plain) >= 3
    assert plain != ordered


def test_a_nested_disjunction_is_ordered_too_and_ties_keep_spec_order() -> None:
    seen: list[str] = []

    def prefer(parts: Any) -> float:
        seen.append(" & ".join(format_formula(p) for p in parts))
        return 0.0

    spec = "F[0,10] home & F[10,40] (G[0,3] a | G[0,3] b | G[0,3] c)"
    got = _first_formulas(spec, prefer, 3)
    assert [g.split(" & ")[-1] for g in got] == [
        "F[10,40] G[0,3] a",
        "F[10,40] G[0,3] b",
        "F[10,40] G[0,3] c",
    ]
    assert "F[10,40] G[0,3] c" in seen  # the cost saw each branch's sub-tasks


# ----------------------------------------------------------------------------- the costs


def test_target_of_each_fragment_form() -> None:
    def t(spec: str) -> tuple[str, float] | None:
        got = target(parse(spec, tau=0.1))
        return None if got is None else (format_formula(got[0]), got[1])

    assert t("F[0,30] G[2,3] a") == ("a", 32.0)
    assert t("F[5,30] a") == ("a", 30.0)
    assert t("G[4,9] a") == ("a", 4.0)
    assert t("G[0,20] F[0,5] a") == ("a", 5.0)
    assert t("a") == ("a", 0.0)
    assert t("a U[0,5] b") is None


def _parts(spec: str) -> tuple[Formula, ...]:
    return (parse(spec, tau=0.1),)


def test_travel_order_counts_the_partition_not_the_straight_line() -> None:
    m = load_mission_file(WALLED)
    order = TravelOrder(m)
    c1, c2 = (order(_parts(f"F[0,30] G[0,3] charger{i}")) for i in (1, 2))
    start = m.robot.start[:2]
    straight = {n: m.regions[n].inner.distance(_point(start)) for n in ("charger1", "charger2")}
    assert straight["charger1"] < straight["charger2"]  # near as the crow flies ...
    assert c2 < c1  # ... but further through the free space
    assert c1 >= 10.0 / m.robot.v_max  # around the partition (~13 m), not ~3 m straight
    assert math.isfinite(c2) and c2 <= 5.0 / m.robot.v_max


def _point(p: Any) -> Any:
    from shapely.geometry import Point

    return Point(float(p[0]), float(p[1]))


def test_a_branch_late_even_at_v_max_costs_more_than_a_far_one_on_time() -> None:
    raw = {
        "workspace": {"box": [0, 0, 20, 4]},
        "tau": 0.1,
        "robot": {"start": [1, 2, 0], "v": [-1, 1], "omega": [-1, 1]},
        "regions": {"near": {"box": [4, 1, 5, 3]}, "far": {"box": [10, 1, 11, 3]}},
        "spec": "F[0,20] (near | far)",
    }
    order = TravelOrder(load_mission(raw))
    near_late = order(_parts("F[0,1] near"))  # > 2 m at 1 m/s: late by > 1 s
    far = order(_parts("F[0,20] far"))  # ~9 m: on time
    assert far < near_late
    assert near_late >= LATE_WEIGHT * 1.0
    assert order(_parts("G[0,5] !near")) == 0.0  # the start is in R(!near)


def test_travel_is_from_where_the_previous_sub_task_ends() -> None:
    """After F[0,20] home, the charger next to home is nearer than the one next to the start."""
    raw = {
        "workspace": {"box": [0, 0, 20, 4]},
        "tau": 0.1,
        "robot": {"start": [1, 2, 0], "v": [-1, 1], "omega": [-1, 1]},
        "regions": {
            "c1": {"box": [2, 1, 3, 3]},
            "home": {"box": [15, 1, 16, 3]},
            "c2": {"box": [17, 1, 18, 3]},
        },
        "spec": "F[0,20] home & F[20,60] (G[0,3] c1 | G[0,3] c2)",
    }
    m = load_mission(raw)
    order = TravelOrder(m)
    c1, c2 = (order(_parts(f"F[20,60] G[0,3] c{i}")) for i in (1, 2))
    assert c2 < c1 and c1 >= 10.0  # ~12 m from home at 1 m/s
    assert order.time_to(parse("c1", tau=0.1)) < 1.5  # from the start it is the near one
    first = next(iter(strengthenings(m.formula, m.tau, order)))
    assert "G[0,3] c2" in format_formula(first.formula), first.formula


def test_a_branch_on_the_way_to_the_next_reach_wins() -> None:
    """F[0,15] (t1 | t2) & F[0,40] goal: t1 a little nearer the start, t2 on the way."""
    raw = {
        "workspace": {"box": [0, 0, 20, 8]},
        "tau": 0.1,
        "robot": {"start": [5, 4, 0], "v": [-1, 1], "omega": [-1, 1]},
        "regions": {
            "t1": {"box": [1, 3.5, 2, 4.5]},
            "t2": {"box": [9, 3.5, 10, 4.5]},
            "goal": {"box": [18, 3.5, 19, 4.5]},
        },
        "spec": "F[0,15] (G[0,2] t1 | G[0,2] t2) & F[0,40] goal",
    }
    m = load_mission(raw)
    order = TravelOrder(m)
    t1, t2 = (parse(f"t{i}", tau=0.1) for i in (1, 2))
    assert order.time_to(t1) < order.time_to(t2)  # from the start t1 is nearer
    c1, c2 = (order(_parts(f"F[0,15] G[0,2] t{i}")) for i in (1, 2))
    assert c2 < c1  # but t2 is on the way to the goal
    first = next(iter(strengthenings(m.formula, m.tau, order)))
    assert "G[0,2] t2" in format_formula(first.formula), first.formula


def test_visit_order_goes_round_the_partition_not_in_written_order() -> None:
    """Sun et al.'s rover: o1..o4 in the corners, a wall down the middle.  From the start
    (upper left) the shortest open tour is o2, o1 (left side), then o3, o4 (right side, the
    bottom passage between them), not o1, o2, o3, o4 as written (which crosses twice)."""
    m = load_mission_file(ROOT / "benchmarks" / "field" / "sun-rover.yaml")
    order = TravelOrder(m)
    phis = [parse(f"o{i}", tau=0.1) for i in (1, 2, 3, 4)]
    assert order.visit_order(phis, 0.0) == [1, 0, 2, 3]
    assert order.visit_order(phis[:1], 0.0) == [0]
    first = next(iter(strengthenings(m.formula, m.tau, order)))
    assert "free visits spread" in first.description
    text = format_formula(first.formula)
    assert text.index("o1") < text.index("o2")  # the conjuncts keep spec order ...
    assert "F[0,7.5] o2" in text and "F[7.5,15] o1" in text  # ... the pieces the tour's


def test_visit_order_of_many_visits_follows_the_corridor() -> None:
    """Nine stations along a corridor, written scrambled: beyond EXACT_TOUR the nearest
    neighbour + or-opt tour still walks them left to right from the start at the left end."""
    xs = [7, 2, 9, 4, 1, 8, 3, 6, 5]
    raw = {
        "workspace": {"box": [0, 0, 22, 4]},
        "tau": 0.1,
        "robot": {"start": [0.5, 2, 0], "v": [-1, 1], "omega": [-1, 1]},
        "regions": {f"s{x}": {"box": [2 * x, 1.5, 2 * x + 0.5, 2.5]} for x in xs},
        "spec": " & ".join(f"F[0,60] s{x}" for x in xs),
    }
    order = TravelOrder(load_mission(raw))
    phis = [parse(f"s{x}", tau=0.1) for x in xs]
    got = order.visit_order(phis, 0.0)
    assert [xs[i] for i in got] == sorted(xs)


# ----------------------------------------------------------------------------- solve


@pytest.mark.parametrize("seed", [0, 1])
def test_solve_tries_the_open_charger_first(seed: int) -> None:
    res = pipeline.solve(WALLED, seed=seed)
    assert res.status == Status.SOLVED, res.message
    assert len(res.tried) == 1, res.tried  # the walled charger never took any time
    assert "charger2" in res.strengthening["formula"], res.strengthening


class _Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_each_strengthening_gets_a_fair_share_of_the_time_left(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Three branches that each use all the time they are given: each gets an equal share with
    those still untried (a third, then a half of what is left), the last what the others left,
    all three are tried, and the verdict is unsolved (never a branch's failure as the
    mission's).  Before: the first got half of the budget."""
    raw = {
        "workspace": {"box": [0, 0, 10, 4]},
        "tau": 0.1,
        "robot": {"start": [1, 2, 0], "v": [-1, 1], "omega": [-1, 1]},
        "regions": {n: {"box": [x, 1, x + 1, 3]} for n, x in (("a", 3), ("b", 5), ("c", 7))},
        "spec": "F[0,20] (G[0,2] a | G[0,2] b | G[0,2] c)",
    }
    clock = _Clock()
    given: list[tuple[float, float]] = []  # (share given, time left then)

    def slow_failure(run: Any, steps: Any, base: Any, cand: Any) -> Any:
        left = run.deadline.remaining()
        given.append((left, run.deadline.limit - (clock.now - 100.0)))
        clock.now += left  # fails slowly: uses all of its share
        return replace(base, status=Status.UNSOLVED, reason=Reason.PLANNER_BUDGET, message="x")

    monkeypatch.setattr(pipeline, "plan_candidate", slow_failure)
    res = pipeline.solve(load_mission(raw), time_limit=30.0, clock=clock)
    assert len(given) == 3, given
    for i, (share, left) in enumerate(given):
        assert share == pytest.approx(left / (3 - i)), given
    assert given[0][0] == pytest.approx(10.0)
    assert res.status == Status.UNSOLVED and res.certificate is None
