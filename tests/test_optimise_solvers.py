"""The NLP solver seam (stlctl.optimise.solver): neutral statuses, the IPOPT and FATROP
adapters, FATROP's stage-wise problem (22), and both solvers on the shipped missions."""

from __future__ import annotations

import dataclasses
import math
import re
import signal
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from shapely.geometry import box

from stlctl.corridor import build_corridor, pair_constraints
from stlctl.deadline import Deadline
from stlctl.errors import MissionError, Reason, Status
from stlctl.mission import load_mission
from stlctl.optimise import (
    IpoptRun,
    OptimiseProblem,
    Program,
    SolveStatus,
    Start,
    coarse_grid,
    coarse_rows,
    cost_22a,
    fatrop,
    ipopt,
    optimise,
    solver_for,
    split_rows,
    warm_start,
)
from stlctl.pipeline import solve
from stlctl.robots.unicycle import Unicycle, defect
from stlctl.stitch import SatisfactionPair
from stlctl.stl.ast import Atom

from .conftest import ROOT
from .test_optimise import MARGIN, V, W, assert_valid, polyline, problem
from .test_optimise_paths import _detour

SOLVERS = ("ipopt", "fatrop")


# ------------------------------------------------------------------ the neutral statuses
@pytest.mark.parametrize(
    ("word", "status"),
    [
        ("Solve_Succeeded", SolveStatus.CONVERGED),
        ("Solved_To_Acceptable_Level", SolveStatus.CONVERGED),
        ("Infeasible_Problem_Detected", SolveStatus.INFEASIBLE),
        ("Maximum_WallTime_Exceeded", SolveStatus.TIME_LIMIT),
        ("Maximum_CpuTime_Exceeded", SolveStatus.TIME_LIMIT),
        ("Maximum_Iterations_Exceeded", SolveStatus.FAILED),
        ("Restoration_Failed", SolveStatus.FAILED),
        ("Invalid_Number_Detected", SolveStatus.FAILED),
        ("Exception", SolveStatus.FAILED),
        ("something IPOPT 4 might say", SolveStatus.FAILED),
    ],
)
def test_ipopt_statuses_map_to_neutral_ones(word: str, status: SolveStatus) -> None:
    assert ipopt.neutral_status(word) == status
    X, U = np.zeros((3, 3)), np.zeros((2, 2))
    run = IpoptRun(word, 4, X, U, start="coarse").neutral()
    assert run.status == status and run.solver_status == word and run.iterations == 4
    assert run.start == "coarse" and run.summary()["status"] == word  # the report keeps it
    assert run.converged == (status == SolveStatus.CONVERGED)
    assert (run.message == "") == (status == SolveStatus.CONVERGED)
    if run.message:
        assert word in run.message and run.message.startswith("IPOPT ended with")


def test_an_ipopt_run_with_an_error_is_failed_whatever_its_word() -> None:
    X, U = np.zeros((3, 3)), np.zeros((2, 2))
    run = IpoptRun("Solve_Succeeded", 0, X, U, message="CasADi/IPOPT raised: boom").neutral()
    assert run.status == SolveStatus.FAILED and not run.converged and "boom" in run.message


@pytest.mark.parametrize(
    ("flag", "status"),
    [(0, SolveStatus.CONVERGED), *((f, SolveStatus.FAILED) for f in (1, 2, -1, 7))],
)
def test_fatrop_flags_map_to_neutral_ones(flag: int, status: SolveStatus) -> None:
    assert fatrop.neutral_status(flag) == status


def test_solver_for_names_the_adapters() -> None:
    assert solver_for("ipopt").label == "IPOPT" and solver_for("fatrop").label == "FATROP"
    assert solver_for("ipopt").coarse_min_k == ipopt.COARSE_MIN_K
    with pytest.raises(ValueError, match="snopt"):
        solver_for("snopt")


def test_no_solver_word_outside_its_adapter() -> None:
    """IPOPT's and FATROP's own words live in their adapters only (issue 21)."""
    words = re.compile(
        r"Solve_Succeeded|Solved_To_Acceptable|Infeasible_Problem_Detected|Maximum_WallTime"
        r"|Maximum_Iterations|expect_infeasible|succe\|solved|return flag"
    )
    own = {"ipopt.py", "fatrop.py"}
    leaks = [
        f"{p.relative_to(ROOT)}:{i}"
        for p in sorted((ROOT / "stlctl").rglob("*.py"))
        if p.name not in own or p.parent.name != "optimise"
        for i, line in enumerate(p.read_text().splitlines(), 1)
        if words.search(line)
    ]
    assert leaks == []


# ------------------------------------------------------------------ FATROP's stage-wise problem
def _coarse_program(K: int = 82) -> tuple[OptimiseProblem, Program]:
    """The detour's coarse grid: its pair rows hold between two points (the hard case)."""
    prob = _detour(K)
    grid = coarse_grid(K, 4)
    coarse = dataclasses.replace(prob, waypoints=np.asarray(prob.waypoints)[grid])
    rows, second = coarse_rows(prob, grid)
    split = split_rows(rows, coarse.K, second)
    assert np.any(split.A2 != 0.0)  # two-point rows are there
    return coarse, Program(coarse, split, np.diff(grid) * prob.tau)


def _numeric_jacobian(fn: Any, w: np.ndarray, m: int, h: float = 1e-6) -> np.ndarray:
    J = np.empty((m, len(w)))
    for i in range(len(w)):
        e = np.zeros_like(w)
        e[i] = h
        a, b = np.empty(m), np.empty(m)
        fn(w + e, a)
        fn(w - e, b)
        J[:, i] = (a - b) / (2 * h)
    return J


def test_the_stage_oracle_is_problem_22() -> None:
    coarse, prog = _coarse_program()
    o = fatrop.StageOracle(prog)
    K = coarse.K
    rng = np.random.default_rng(3)
    X, U = rng.normal(size=(K + 1, 3)), rng.normal(size=(K, 2))
    w = o.pack(X, U)
    Xo, Uo = o.parts(w)
    assert np.array_equal(Xo, X) and np.array_equal(Uo, U)
    # the lifted stage costs are eq. (22a) itself
    assert o.f(w) == pytest.approx(cost_22a(X, U, coarse.Q, coarse.R), rel=1e-12)
    g = np.empty(o.n_g)
    o.g(w, g)
    D = g[o.dyn_rows]
    assert np.allclose(D[:, :3], defect(X, U, prog.durations()))
    assert np.allclose(D[:, 3:], 0.0)  # the copies of the previous state and control hold
    s = prog.split
    rows = np.einsum("ij,ij->i", s.A, X[s.j, :2]) + np.einsum("ij,ij->i", s.A2, X[s.j2, :2])
    assert np.allclose(np.sort(g[o.grow]), np.sort(rows))
    assert o.n_g == 8 * K + len(s.j) and o.n_w == 10 * K + 3
    # every row of a stage reads that stage's variables only (what FATROP needs)
    stage_of = np.empty(o.n_w, dtype=int)
    stage_of[o.X] = np.arange(K + 1)[:, None]
    stage_of[o.XP] = stage_of[o.UP] = np.arange(1, K + 1)[:, None]
    stage_of[o.U] = np.arange(K)[:, None]
    row_stage = np.empty(o.n_g, dtype=int)
    row_stage[o.dyn_rows] = np.arange(K)[:, None]
    for k in range(K + 1):
        row_stage[o.row0[k] + (8 if k < K else 0) + np.arange(o.ng[k])] = k
    dyn = np.zeros(o.n_g, dtype=bool)
    dyn[o.dyn_rows] = True
    own = stage_of[o.jac_cols] == row_stage[o.jac_rows]
    nxt = dyn[o.jac_rows] & (stage_of[o.jac_cols] == row_stage[o.jac_rows] + 1)
    assert np.all(own | nxt)
    # derivatives against finite differences: the Jacobian, then the Lagrangian's Hessian
    J = np.zeros((o.n_g, o.n_w))
    J[o.jac_rows, o.jac_cols] = o.jac_values(w)
    assert np.allclose(J, _numeric_jacobian(o.g, w, o.n_g), atol=1e-6)
    lam = rng.normal(size=o.n_g)

    def grad_lagrangian(v: np.ndarray, out: np.ndarray) -> None:
        o.grad_f(v, out)
        out *= 0.7
        Jv = np.zeros((o.n_g, o.n_w))
        Jv[o.jac_rows, o.jac_cols] = o.jac_values(v)
        out += Jv.T @ lam

    H = np.zeros((o.n_w, o.n_w))
    H[o.hess_rows, o.hess_cols] = o.hess_values(w, 0.7, lam)
    assert np.allclose(H, H.T)
    assert np.allclose(H, _numeric_jacobian(grad_lagrangian, w, o.n_w), atol=1e-5)


def test_fatrop_solves_a_coarse_grid_with_two_point_rows() -> None:
    coarse, prog = _coarse_program()
    X0, U0 = warm_start(coarse, reverse=True, steps=prog.steps)
    run = fatrop.FATROP.solve(prog, Start(X0, U0), Deadline.after(None))
    assert run.status == SolveStatus.CONVERGED and run.converged and run.iterations > 0
    assert run.solver_status == "fatrop:0" and run.message == ""
    s, X = prog.split, run.states
    rows = np.einsum("ij,ij->i", s.A, X[s.j, :2]) + np.einsum("ij,ij->i", s.A2, X[s.j2, :2])
    assert np.all(rows <= s.b + 1e-6)
    assert np.abs(defect(X, run.controls, prog.durations())).max() <= 1e-6


def test_fatrop_solves_the_detour_like_ipopt() -> None:
    prob = _detour(150)
    got = {s: optimise(dataclasses.replace(prob, solver=s)) for s in SOLVERS}
    for s, res in got.items():
        p = dataclasses.replace(prob, solver=s)
        assert_valid(res, p)
        assert res.solver == s and res.runs == 1
    assert got["fatrop"].cost == pytest.approx(got["ipopt"].cost, rel=1e-3)  # the same optimum
    assert got["fatrop"].return_status == "fatrop:0"


def test_fatrop_far_away_pair_is_a_failure_with_its_words() -> None:
    ws = box(0, 0, 10, 10)
    P = polyline([(1, 1), (2, 1)], 20)
    fake = P.copy()
    fake[1] = (8.5, 8.5)
    pc = pair_constraints([SatisfactionPair(1, Atom("far"), box(8, 8, 9, 9))], fake, ws, MARGIN)
    cor = build_corridor(P, None, ws, max_half_size=20.0)
    prob = OptimiseProblem(Unicycle((1.0, 1.0, 0.0), V, W), 0.1, P, cor, pc, max_iter=100)
    res = optimise(dataclasses.replace(prob, solver="fatrop"))
    assert not res.success and res.status != SolveStatus.CONVERGED
    assert res.reason == Reason.OPTIMISER_FAILED and "FATROP ended with" in res.message
    assert res.states.shape == (21, 3) and res.controls.shape == (20, 2)


def test_fatrop_stops_at_the_deadline() -> None:
    class Clock:  # every reading is a second later
        now = 0.0

        def __call__(self) -> float:
            self.now += 1.0
            return self.now

    prob = dataclasses.replace(_detour(100), solver="fatrop")
    res = optimise(prob, Deadline.after(20.0, Clock()))
    assert not res.success and res.status == SolveStatus.TIME_LIMIT
    assert res.reason == Reason.TIME_LIMIT and "FATROP ran out of time" in res.message
    assert res.states.shape == (101, 3)


def test_fatrop_does_not_start_a_set_up_that_cannot_fit() -> None:
    prob = dataclasses.replace(_detour(1000), solver="fatrop")
    clock = [0.0]
    res = optimise(prob, Deadline.after(1.0, lambda: clock[0]))  # needs 2.5 s or more
    assert not res.success and res.status == SolveStatus.TIME_LIMIT and res.iterations == 0
    assert res.reason == Reason.TIME_LIMIT and "set-up for K = 1000" in res.message
    assert res.return_status == "fatrop:not-started"


@pytest.mark.parametrize(
    ("options", "says"),
    [({"no_such_option": 1}, "no_such_option"), ({"casadi.no_such": 1}, "no_such")],
)
def test_bad_fatrop_option_is_a_mission_error(options: dict[str, Any], says: str) -> None:
    P = polyline([(1, 1), (2, 1)], 10)
    prob = problem(P, None, box(0, 0, 6, 2), solver="fatrop", fatrop_options=options)
    with pytest.raises(MissionError, match=rf"optimizer\.fatrop.*{says}"):
        optimise(prob)


def test_fatrop_options_pass_through() -> None:
    prob = problem(polyline([(1, 1), (4, 1)], 40), None, box(0, 0, 6, 2), solver="fatrop")
    res = optimise(dataclasses.replace(prob, fatrop_options={"max_iter": 1}))
    assert not res.success and res.status == SolveStatus.FAILED and res.iterations <= 2
    assert res.reason == Reason.OPTIMISER_FAILED


@pytest.mark.usefixtures("sigint_default")
def test_ctrl_c_during_fatrop_raises_keyboard_interrupt(monkeypatch: pytest.MonkeyPatch) -> None:
    calls = [0]
    real = fatrop.StageOracle.f

    def f(self: fatrop.StageOracle, w: np.ndarray) -> float:
        calls[0] += 1
        if calls[0] == 3:
            signal.raise_signal(signal.SIGINT)
        return real(self, w)

    monkeypatch.setattr(fatrop.StageOracle, "f", f)
    with pytest.raises(KeyboardInterrupt):
        optimise(dataclasses.replace(_detour(60), solver="fatrop"))
    assert calls[0] == 3  # no evaluation after the one that caught the signal
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


# ------------------------------------------------------------------ the mission key
def test_optimizer_solver_key() -> None:
    base = yaml.safe_load((ROOT / "missions" / "tight-window.yaml").read_text())
    assert load_mission(base).optimizer.solver == "ipopt"  # the default
    m = load_mission({**base, "optimizer": {"solver": "fatrop", "fatrop": {"max_iter": 50}}})
    assert m.optimizer.solver == "fatrop" and m.optimizer.fatrop == {"max_iter": 50}
    with pytest.raises(MissionError, match=r"optimizer\.solver.*'ipopt' or 'fatrop'"):
        load_mission({**base, "optimizer": {"solver": "snopt"}})


# ------------------------------------------------------------------ both solvers, shipped missions
# Every one-robot mission solves with IPOPT in tests/test_pipeline.py and friends; FATROP's
# set-up in CasADi grows with K² (~1 s at K = 600 here), so the suite solves a subset with both
# and benchmarks/bench_solvers.py (make bench) every one-robot mission with both.
SUBSET = ("tight-window", "either-or-dwell", "key-and-door", "mixed-shapes", "paper-scenario-1")


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("name", SUBSET)
def test_both_solvers_solve_the_missions(name: str, solver: str) -> None:
    path: Path = ROOT / "missions" / f"{name}.yaml"
    d = yaml.safe_load(path.read_text())
    d["optimizer"] = {**(d.get("optimizer") or {}), "solver": solver}
    d.setdefault("name", name)
    res = solve(load_mission(d), seed=0, time_limit=120)
    assert res.status == Status.SOLVED, res.message
    assert res.optimiser["solver"] == solver and res.optimiser["status"] == "converged"
    assert res.check is not None and res.check.satisfied
    assert math.isfinite(res.optimiser["cost"])
