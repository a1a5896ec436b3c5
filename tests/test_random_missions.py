"""Random missions (tests/randmission.py) through the whole pipeline, judged twice (issue 11).

Every run that says ``solved`` is re-judged by ``stlctl check --json`` in a separate process on
the trajectory ``write_result`` wrote, and by tests/independent_eval.py, which shares no code
with stlctl; any rejection fails.  The generator itself is tested here too: it is pure and
seeded, its missions load without warnings and are in the planning fragment, they cover every
sub-task kind, workspace and obstacle shape, and each comes with a witness that both judges
accept (so every random mission is feasible).
"""

from __future__ import annotations

import collections
import json
import re
import subprocess
import sys
import warnings
from pathlib import Path
from typing import Any

import pytest

from tests.independent_eval import evaluate, horizon_steps, parse_spec, shape_of
from tests.randmission import random_case, random_mission

SEEDS = range(30)
TIME_LIMIT = 3.0  # s per solve; the random missions solve in ~0.1-0.5 s on an idle machine
WITNESS_SEEDS = range(150)
_STATE_OPS = {"&": r"\(\w+ & !?\w+\)", "|": r"\w+ \| \w+", "!": r"!\w"}  # inside state formulas


def _load(m: dict[str, Any]) -> Any:
    from stlctl.mission import load_mission

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no shape outside the workspace, no rounded bound
        # a region that is one branch of a union may lie under an obstacle: said, not wrong
        warnings.filterwarnings("ignore", message=".*wholly inside obstacles")
        return load_mission(m)


# --------------------------------------------------------------------------------------------
# the generator


def test_generator_is_pure_and_seeded() -> None:
    assert random_mission(7) == random_mission(7)
    assert random_mission(7) != random_mission(8)
    a, b = random_case(3), random_case(3)
    assert (a.witness.states == b.witness.states).all()


@pytest.mark.parametrize("fragment_only", [True, False])
def test_witnesses_pass_check_and_the_independent_evaluator(fragment_only: bool) -> None:
    from stlctl.check import check_trajectory
    from stlctl.errors import FragmentError
    from stlctl.stl.fragment import subtasks

    outside = 0
    for seed in WITNESS_SEEDS:
        case = random_case(seed, fragment_only=fragment_only)
        m = _load(case.mission)
        try:
            subtasks(m.formula, m.tau)
        except FragmentError:
            assert not fragment_only, f"seed {seed}: {case.mission['spec']}"
            outside += 1
        w = case.witness
        assert len(w.t) == m.K + 1
        res = check_trajectory(m, w.t, w.states, w.controls)
        assert res.satisfied, (seed, case.mission["spec"], res.reasons)
        v = evaluate(case.mission, w.t, w.states, w.controls)
        assert v.ok, (seed, case.mission["spec"], v.reasons)
    if not fragment_only:
        assert outside > 0  # some nested sub-tasks overlap (Assumption 2 broken)


def test_generator_covers_kinds_shapes_and_ranges() -> None:
    kinds: collections.Counter[str] = collections.Counter()
    workspaces: set[str] = set()
    obstacle_kinds: set[str] = set()
    region_kinds: set[str] = set()
    n_obstacles, radii, taus, overlaps, ops = [], [], set(), 0, set()
    for seed in range(200):
        case = random_case(seed)
        m = case.mission
        kinds.update(case.kinds)
        workspaces.add(case.workspace_kind)
        obstacle_kinds |= {next(iter(o)) for o in m["obstacles"]}
        region_kinds |= {next(iter(r)) for r in m["regions"].values()}
        n_obstacles.append(len(m["obstacles"]))
        radii.append(m["robot"]["radius"])
        taus.add(m["tau"])
        ops |= {op for op, pat in _STATE_OPS.items() if re.search(pat, m["spec"])}
        geoms = [_geom(r) for r in m["regions"].values()]
        overlaps += any(
            g.intersection(h).area > 1e-6 for i, g in enumerate(geoms) for h in geoms[i + 1 :]
        )
    assert set(kinds) == {"F", "G", "G!", "U", "FG", "GF"}
    assert workspaces == {"box", "L", "U"}
    assert obstacle_kinds == region_kinds == {"box", "polygon", "circle"}
    assert max(n_obstacles) >= 30 and min(n_obstacles) == 0
    assert min(radii) == 0.0 and 0.25 <= max(radii) <= 0.3
    assert min(taus) == 0.05 and max(taus) == 0.2
    assert ops == {"&", "|", "!"}
    assert overlaps >= 20


WIDE_SEEDS = range(20)  # witnesses judged twice (K up to 5000: the judges take a while)
WIDE_SEEDS_KINDS = range(40)
WIDE_KINDS = {"forward-only", "slow", "turn<=0.6", "K>=2000", "door", "G=", "FG=", "GF~"}


def test_old_seeds_are_unchanged_by_the_wide_generator() -> None:
    """``wide=False`` (the default) draws the missions it drew before issue 22, so results on
    seeds 0..999 stay comparable; ``wide=True`` is a family of its own."""
    import hashlib

    blob = json.dumps([random_mission(s) for s in range(3)], sort_keys=True).encode()
    assert hashlib.sha256(blob).hexdigest()[:16] == "cacc32399329ced9"
    assert random_mission(3, wide=True) != random_mission(3)
    assert random_mission(3, wide=True) == random_mission(3, wide=True)


@pytest.mark.parametrize("fragment_only", [True, False])
def test_wide_witnesses_pass_check_and_the_independent_evaluator(fragment_only: bool) -> None:
    from stlctl.check import check_trajectory
    from stlctl.stl.fragment import subtasks

    for seed in WIDE_SEEDS:
        case = random_case(seed, fragment_only=fragment_only, wide=True)
        m = _load(case.mission)
        if fragment_only:
            subtasks(m.formula, m.tau)  # in the planning fragment (Assumption 2)
        w = case.witness
        assert len(w.t) == m.K + 1
        res = check_trajectory(m, w.t, w.states, w.controls)
        assert res.satisfied, (seed, case.mission["spec"], res.reasons)
        v = evaluate(case.mission, w.t, w.states, w.controls)
        assert v.ok, (seed, case.mission["spec"], v.reasons)


def test_wide_generator_draws_each_new_kind_as_it_says() -> None:
    from shapely.geometry import LineString

    seen: collections.Counter[str] = collections.Counter()
    for seed in WIDE_SEEDS_KINDS:
        case = random_case(seed, wide=True)
        m, w, kinds = case.mission, case.witness, set(case.kinds)
        seen.update(kinds & WIDE_KINDS)
        v_lo, v_hi = m["robot"]["v"]
        w_hi = m["robot"]["omega"][1]
        K = len(w.t) - 1
        assert ("forward-only" in kinds) == (v_lo == 0.0)
        if "forward-only" in kinds:
            assert (w.controls[:, 0] >= 0.0).all()  # the witness never reverses
        assert ("slow" in kinds) == (0.2 <= v_hi <= 0.5), v_hi
        assert ("turn<=0.6" in kinds) == (0.4 <= w_hi <= 0.6), w_hi
        assert ("K>=2000" in kinds) == (K >= 2000) and K <= 5000
        n_exact = len(re.findall(r"G\[([\d.]+),\1\] ", m["spec"]))
        n_exact += len(re.findall(r"F\[([\d.]+),\1\] G\[", m["spec"]))
        assert n_exact == sum(k in ("G=", "FG=") for k in case.kinds), m["spec"]
        if "door" in kinds:  # a wall whose door leaves radius + 5 cm to the witness's path
            path = LineString(w.states[:, :2])
            r = m["robot"]["radius"]
            gaps = sorted(_geom(o).distance(path) - r for o in m["obstacles"])
            assert 0.0 < gaps[0] < gaps[1] <= 0.051, gaps[:2]
    assert set(seen) == WIDE_KINDS and min(seen.values()) >= 3, seen


def _geom(body: dict[str, Any]) -> Any:
    from shapely.geometry import Point

    sh = shape_of(body)
    return Point(sh.center).buffer(sh.r) if sh.kind == "circle" else sh.poly


# --------------------------------------------------------------------------------------------
# the pipeline, judged twice


def _check_in_another_process(traj: Path) -> dict[str, Any]:
    proc = subprocess.run(
        [sys.executable, "-m", "stlctl", "check", str(traj), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    out = json.loads(proc.stdout)
    out["exit_code"] = proc.returncode
    return out


def _solve(seed: int) -> Any:
    from stlctl.pipeline import solve

    return solve(_load(random_mission(seed)), time_limit=TIME_LIMIT)


@pytest.mark.parametrize("seed", SEEDS)
def test_random_mission_solved_means_verified(seed: int, tmp_path: Path) -> None:
    from stlctl.errors import Status
    from stlctl.outputs import write_result

    mission = random_mission(seed)
    res = _solve(seed)
    assert res.status in (Status.SOLVED, Status.UNSOLVED), (res.status, res.message)  # a witness
    assert res.message or res.solved
    if not res.solved:
        return
    write_result(res, tmp_path / "out", plots=False)
    traj_file = tmp_path / "out" / "trajectory.json"
    chk = _check_in_another_process(traj_file)
    assert chk["exit_code"] == 0 and chk["satisfied"], (mission["spec"], chk["reasons"])
    traj = json.loads(traj_file.read_text())
    states, controls = traj["states"], traj["controls"]
    assert len(states) - 1 >= horizon_steps(parse_spec(mission["spec"]), mission["tau"])
    verdict = evaluate(mission, traj["t"], states, controls)  # the generator's own mapping
    assert verdict.ok, (seed, mission["spec"], verdict.reasons)


FORMER_GIVE_UPS = {
    85: "IPOPT infeasible on a plan that turns sharply at full speed (turn time)",
    553: "a G's start out of reach from where the previous tasks ended (end within reach)",
    624: "IPOPT infeasible on a plan that turns sharply at full speed (turn time)",
    867: "a split F's last piece out of reach; pulling it earlier broke a stay (end near)",
}
"""Seeds of the 1000-mission sweep that once gave up (all feasible), and what fixed them."""


@pytest.mark.parametrize("seed", sorted(FORMER_GIVE_UPS))
def test_former_random_give_ups_solve_and_verify(seed: int, tmp_path: Path) -> None:
    from stlctl.outputs import write_result
    from stlctl.pipeline import solve

    mission = random_mission(seed)
    res = solve(_load(mission), time_limit=0)  # no limit: a loaded machine cannot fail it
    assert res.solved, (seed, FORMER_GIVE_UPS[seed], res.message)
    write_result(res, tmp_path / "out", plots=False)
    traj = json.loads((tmp_path / "out" / "trajectory.json").read_text())
    verdict = evaluate(mission, traj["t"], traj["states"], traj["controls"])
    assert verdict.ok, (seed, mission["spec"], verdict.reasons)


def test_random_sweep_is_not_vacuous() -> None:
    """Most random missions solve (they all have a witness), so the judging above is used."""
    solved = sum(_solve(seed).solved for seed in range(10))
    assert solved >= 6


REGRESSIONS = sorted((Path(__file__).parent / "data" / "regressions").glob("*.yaml"))


@pytest.mark.parametrize("path", REGRESSIONS, ids=[p.stem for p in REGRESSIONS])
def test_regression_missions_solved_means_verified(path: Path, tmp_path: Path) -> None:
    """Missions kept from the random sweep (hard ones, or ones that once fooled a judge): when
    they solve, both judges must accept the result."""
    import yaml

    from stlctl.errors import Status
    from stlctl.outputs import write_result
    from stlctl.pipeline import solve

    mission = yaml.safe_load(path.read_text())
    res = solve(_load(mission), time_limit=TIME_LIMIT)
    assert res.status in (Status.SOLVED, Status.UNSOLVED), (res.status, res.message)  # a witness
    if not res.solved:
        return
    write_result(res, tmp_path / "out", plots=False)
    chk = _check_in_another_process(tmp_path / "out" / "trajectory.json")
    assert chk["exit_code"] == 0 and chk["satisfied"], chk["reasons"]
    verdict = evaluate(mission, res.t, res.states, res.controls)
    assert verdict.ok, verdict.reasons


WITNESSES = sorted((Path(__file__).parent / "data" / "regressions").glob("*.witness.json"))


@pytest.mark.parametrize("path", WITNESSES, ids=[p.stem for p in WITNESSES])
def test_regression_witnesses_prove_feasibility(path: Path) -> None:
    """The kept give-ups are feasible: their witness passes both judges, on the mission file."""
    import yaml

    from stlctl.check import check_trajectory

    traj = json.loads(path.read_text())
    mission = yaml.safe_load(
        path.with_name(path.name.replace(".witness.json", ".yaml")).read_text()
    )
    assert traj["mission"] == mission
    chk = check_trajectory(_load(mission), traj["t"], traj["states"], traj["controls"])
    assert chk.satisfied, chk.reasons
    assert evaluate(mission, traj["t"], traj["states"], traj["controls"]).ok
