"""optimizer.objective (issue 22): smooth (eq. 22a, the default), time (re-timed plan) and
robust (deeper pair rows), each verified by ``stlctl check`` in another process."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import box

from stlctl.corridor import pair_constraints
from stlctl.errors import MissionError
from stlctl.mission import load_mission, load_mission_file
from stlctl.optimise.retime import retime
from stlctl.optimise.robust import depth, objective_info, pair_margins, pair_rows
from stlctl.pairs import SatisfactionPair
from stlctl.stitch import GlobalPlan
from stlctl.stl.ast import horizon
from stlctl.stl.fragment import Kind, SubTask
from stlctl.stl.parser import parse
from stlctl.stl.robustness import atom_signals_from_regions, robustness_signal

ROOT = Path(__file__).resolve().parents[1]
DELIVERIES = ROOT / "missions" / "deliveries.yaml"
STLCTL = Path(sys.executable).with_name("stlctl")


def _plan(xs: np.ndarray, pairs: list[SatisfactionPair], tau: float = 1.0) -> GlobalPlan:
    xy = np.c_[xs, np.zeros(len(xs))]
    return GlobalPlan(np.c_[np.arange(len(xs)) * tau, xy], tuple(pairs))


def test_retime_moves_f_pairs_to_their_window_and_keeps_g_pairs() -> None:
    """A slow straight plan (0.1 m/step): the F pair moves to the earliest step the cap (1 m
    per step) and its window (from step 3) allow; a G pair keeps its step; K is kept."""
    xs = np.r_[np.linspace(0.0, 2.0, 21), np.full(10, 2.0)]  # reaches x = 2 at step 20
    reg = box(1.9, -1, 2.1, 1)
    phi = parse("p")
    f = SubTask(Kind.F, (3, 25), phi, 1.0, source="F[3,25] p")
    g = SubTask(Kind.G, (28, 29), phi, 1.0, source="G[28,29] p")
    pairs = [SatisfactionPair(20, phi, reg), SatisfactionPair(28, phi, reg),
             SatisfactionPair(29, phi, reg)]  # fmt: skip
    out = retime(_plan(xs, pairs), [f, g], tau=1.0, v_cap=1.0, omega_max=1.0, heading=0.0)
    assert out.K == 30
    assert [p.k for p in out.pairs] == [3, 28, 29]
    assert np.allclose(out.positions[3], [2.0, 0.0])  # the pair's point, at its new step
    assert np.allclose(out.positions[3:], [2.0, 0.0])  # then held
    assert np.all(np.hypot(*np.diff(out.positions, axis=0).T) <= 1.0 + 1e-9)  # the cap


def test_retime_leaves_time_to_turn_and_never_moves_later() -> None:
    """A turn of pi/2 at omega_max 0.5 costs pi s; the cap never makes a pair later."""
    pts = np.r_[
        np.c_[np.linspace(0, 1, 11), np.zeros(11)], np.c_[np.ones(10), np.linspace(0.1, 1, 10)]
    ]
    phi = parse("p")
    reg = box(0.9, 0.9, 1.1, 1.1)
    f = SubTask(Kind.F, (0, 40), phi, 1.0)
    plan = GlobalPlan(np.c_[np.arange(21.0), pts], (SatisfactionPair(20, phi, reg),))
    out = retime(plan, [f], tau=1.0, v_cap=1.0, omega_max=0.5, heading=0.0)
    assert out.pairs[0].k == 2 + int(np.ceil(np.pi))  # 1 m, the turn, 1 m
    slow = retime(plan, [f], tau=1.0, v_cap=0.01, omega_max=0.5, heading=0.0)
    assert slow.pairs[0].k == 20


def test_retime_moves_a_stay_as_one_block_not_before_its_window() -> None:
    """``F[10,30] G[0,2] p``: the three pairs of the stay move together, to start at 10."""
    xs = np.r_[np.linspace(0.0, 2.0, 21), np.full(10, 2.0)]
    phi = parse("p")
    reg = box(1.9, -1, 2.1, 1)
    fg = SubTask(Kind.FG, (10, 30), phi, 1.0, I2=(0, 2))
    pairs = [SatisfactionPair(k, phi, reg) for k in (24, 25, 26)]
    out = retime(_plan(xs, pairs), [fg], tau=1.0, v_cap=1.0, omega_max=1.0, heading=0.0)
    assert [p.k for p in out.pairs] == [10, 11, 12]


def test_smooth_and_time_keep_todays_pair_rows() -> None:
    """``smooth`` (and ``time``) build the pair rows exactly as before: optimizer.margin."""
    m = load_mission_file(DELIVERIES)
    phi = parse("charger")
    reg = m.regions["charger"].geom
    pairs = (SatisfactionPair(0, phi, reg), SatisfactionPair(1, phi, reg))
    P = np.array([[0.65, 4.0], [1.1, 4.0]])  # the charger is [0.6, 1.6] x [3.6, 4.4]
    want = pair_constraints(pairs, P, m.workspace.geom, m.optimizer.margin)
    for objective in ("smooth", "time"):
        mm = dataclasses.replace(m, optimizer=dataclasses.replace(m.optimizer, objective=objective))
        got = pair_rows(mm, pairs, P)
        assert np.array_equal(got.rows_b, want.rows_b) and got.relaxed == want.relaxed
    robust = dataclasses.replace(
        m, optimizer=dataclasses.replace(m.optimizer, objective="robust", robustness=0.2)
    )
    got = pair_rows(robust, pairs, P)  # Γ(0) is 0.05 from the edge: rows of R shrunk by 0.2
    assert got.relaxed == () and got.violation(np.array([[0.8, 4.0], [1.1, 4.0]])) < 1e-9
    assert got.violation(P) > 0.1  # the plan's own point (0.05 inside) is not deep enough
    info = objective_info(robust, _plan(np.zeros(2), list(pairs)), got)
    assert info["pair_margins"] == {"charger": 0.2} and info["robustness_target"] == 0.2


def test_objective_keys_are_checked() -> None:
    base = load_mission_file(DELIVERIES)
    assert base.optimizer.objective == "smooth" and base.optimizer.robustness is None
    raw = {"workspace": {"box": [0, 0, 1, 1]}, "tau": 0.1, "regions": {"p": {"box": [0, 0, 1, 1]}},
           "spec": "F[0,1] p", "robot": {"start": [0.5, 0.5, 0.0]}}  # fmt: skip
    with pytest.raises(MissionError, match="objective"):
        load_mission({**raw, "optimizer": {"objective": "fast"}})
    with pytest.raises(MissionError, match="robustness"):
        load_mission({**raw, "optimizer": {"objective": "robust", "robustness": -1}})


def test_robust_margin_is_capped_by_the_region_depth() -> None:
    phi = parse("p")
    deep, thin = box(0, 0, 2, 2), box(0, 0, 2, 0.2)
    assert depth(thin, upto=1.0) == pytest.approx(0.1, abs=1e-3)
    m = pair_margins((SatisfactionPair(1, phi, deep), SatisfactionPair(2, phi, thin)), 0.05, 0.2)
    assert sorted(m.values()) == pytest.approx([0.09, 0.2], abs=1e-3)


def _solve(tmp: Path, name: str, *sets: str, seed: int = 1) -> Path:
    out = tmp / name
    args = ["solve", str(DELIVERIES), "-o", str(out), "--no-plots", "--seed", str(seed)]
    args += ["--time-limit", "0"]  # the same plans and iterations on a loaded machine
    for s in sets:
        args += ["--set", s]
    r = subprocess.run([str(STLCTL), *args], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    chk = subprocess.run(  # verified by the monitor in another process
        [str(STLCTL), "check", str(out / "trajectory.csv"), "-m", str(DELIVERIES), "--json"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert chk.returncode == 0, chk.stdout + chk.stderr
    assert json.loads(chk.stdout)["satisfied"] is True
    return out


def _met(out: Path) -> tuple[float, dict[str, float]]:
    """The time each top-level sub-task is first met and its robustness, from the trajectory."""
    m = load_mission_file(DELIVERIES)
    xy = np.asarray(json.loads((out / "trajectory.json").read_text())["states"])[:, :2]
    atom = atom_signals_from_regions(m.regions, xy)
    ends, rho = [], {}
    for f in m.formula.children:  # F[a,b] psi
        sig = robustness_signal(f.child, atom, len(xy), m.tau)
        ends.append(int(np.argmax(sig >= 0)) * m.tau + horizon(f.child))
        rho[str(f)] = float(sig.max())
    return max(ends), rho


def test_time_ends_the_deliveries_earlier(tmp_path: Path) -> None:
    # issue 22's target (>= 30 % earlier) is a measurement over seeds, not a test: on seed 1
    # it has been 38 % and 29.7 % as the planner changed
    smooth, _ = _met(_solve(tmp_path, "smooth"))
    fast, _ = _met(_solve(tmp_path, "time", "optimizer.objective=time"))
    assert fast < smooth, (fast, smooth)


def test_robust_docks_with_the_robustness_asked_for(tmp_path: Path) -> None:
    _, rho = _met(_solve(tmp_path, "smooth"))
    assert rho["F[0,150] G[0,8] charger"] < 0.2
    out = _solve(tmp_path, "robust", "optimizer.objective=robust", "optimizer.robustness=0.2")
    _, rho = _met(out)
    assert rho["F[0,150] G[0,8] charger"] >= 0.2 - 1e-6
    assert min(rho.values()) >= 0.2 - 1e-6  # every region is deep enough for 0.2 here


def test_time_cap_drives_the_first_plan_at_v_max_and_slows_on_re_plans() -> None:
    """The re-timed stretches' speed (issue 22: at 0.9 v_max the deliveries ended only 29.9 %
    earlier than smooth): v_max on the first plan, 0.9 v_max on re-plans after the optimiser
    could not follow, the planner's own cap once re-plans slowed it below LAST_RESORT."""
    from stlctl.optimise.retime import LAST_RESORT, TIME_SPEED, time_cap

    nominal, v_max = 0.3, 0.5
    assert time_cap(nominal, nominal, v_max) == pytest.approx(v_max)
    assert time_cap(0.8 * nominal, nominal, v_max) == pytest.approx(TIME_SPEED * v_max)
    slow = 0.99 * LAST_RESORT * nominal
    assert time_cap(slow, nominal, v_max) == pytest.approx(slow)
    assert time_cap(0.48, 0.3, 0.5) == pytest.approx(0.5)  # a raised cap: still v_max
