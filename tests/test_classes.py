"""Each class of issue 13 solved end to end on its mission in missions/.

A class mission solves, and its trajectory passes both judges: ``check_trajectory`` and
tests/independent_eval.py (which shares no code with stlctl).  Missions beyond the paper's
fragment must be planned through the strengthening their class calls for (a schedule, a
branch, a response form), so the test fails if another route quietly took over.  The
``infeasible-*`` missions say ``infeasible``, reason ``unreachable``, naming the sub-task.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from stlctl.check import check_trajectory
from stlctl.errors import Reason, Status
from stlctl.mission import load_mission_file
from stlctl.pipeline import solve
from tests.independent_eval import evaluate

from .conftest import INFEASIBLE, ROOT

MISSIONS = ROOT / "missions"

# mission stem -> words the solved strengthening's description must contain ("" for the
# spec itself, planned as written)
CLASSES: dict[str, str] = {
    "key-and-door": "",  # true until, planned as until
    "many-targets": "",  # 8+ targets, one deadline: tour order
    "tight-window": "",  # 0.9 v_max: adaptive speed cap
    "three-stays": "one after another",  # split window
    "two-patrols": "patrols unrolled into visits",  # interleaved chains of visits
    "stay-in-patrol": "around the stays",  # patrol visits scheduled around the stay
    "either-or-dwell": "branch",  # one branch of the disjunction
    "response": "wet -> F[0,6] dryer",  # response form G (p -> F q)
    "charger": "response",  # be at a charger or reach one soon: G (s | F q)
}
SEEDS = (0, 1)


def _result(stem: str, seed: int):
    path = MISSIONS / f"{stem}.yaml"
    return load_mission_file(path), yaml.safe_load(path.read_text()), solve(path, seed=seed)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("stem", sorted(CLASSES))
def test_class_mission_solves_and_both_judges_accept(stem: str, seed: int) -> None:
    mission, raw, res = _result(stem, seed)
    assert res.status == Status.SOLVED, (stem, res.message, res.tried)
    chk = check_trajectory(mission, res.t, res.states, res.controls)
    assert chk.satisfied, (stem, chk)
    verdict = evaluate(raw, res.t, res.states, res.controls)
    assert verdict.ok, (stem, verdict.reasons)

    sol = dict(res.strengthening)
    if CLASSES[stem]:  # beyond the fragment or Assumption 2 as written
        assert sol and not sol["exact"], (stem, sol)  # not the spec as written
        assert CLASSES[stem] in sol["description"], (stem, sol["description"])
    else:
        assert sol.get("exact", True), (stem, sol)
    assert res.tried and res.tried[-1]["status"] == "solved"
    assert all(t["status"] != "solved" for t in res.tried[:-1])


def test_stay_in_patrol_keeps_the_stay_and_patrol_visits_around_it() -> None:
    """The solved strengthening still holds the 4 s stay on the scale and base visits."""
    _, _, res = _result("stay-in-patrol", 0)
    subs = res.strengthening["subtasks"]
    assert any("G[0,4] scale" in s for s in subs), subs
    assert sum("base" in s for s in subs) >= 2, subs  # the patrol unrolled into visits


def test_either_or_dwell_plans_one_branch() -> None:
    _, _, res = _result("either-or-dwell", 0)
    formula = res.strengthening["formula"]
    assert ("G[0,5] t1" in formula) != ("G[0,5] t2" in formula), formula
    assert "|" not in formula


@pytest.mark.parametrize("path", INFEASIBLE, ids=lambda p: p.stem)
def test_infeasible_class_missions_say_unreachable_naming_the_subtask(path: Path) -> None:
    res = solve(path, seed=0)
    assert res.status == Status.INFEASIBLE and res.reason == Reason.UNREACHABLE, res.message
    assert res.failed_subtasks and res.failed_subtasks[0] in res.message
    region = path.read_text()
    assert any(name in res.failed_subtasks[0] for name in yaml.safe_load(region)["regions"])
