"""The NLP of problem (22) has the structure of the model and the mission, nothing more
(issue 21: no row or derivative nonzero the redesign added where the mission needs none)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from stlctl.optimise import casadi_bridge
from stlctl.pipeline import solve
from stlctl.robots.symbolic import NumpyAlgorithm
from stlctl.robots.unicycle import Unicycle

MISSIONS = Path(__file__).resolve().parent.parent / "missions"

# eq. (23)'s Jacobian dF/dz, z = (x, y, theta, v, omega): the diagonal of dF/dx and
# d(x, y)/d(theta, v), d theta/d omega; and the Hessian of lam . F: theta-theta, theta-v
UNICYCLE_JAC = {(0, 0), (1, 1), (2, 2), (0, 2), (1, 2), (0, 3), (1, 3), (2, 4)}
UNICYCLE_HESS = {(2, 2), (2, 3)}


def test_unicycle_derivatives_from_symbols_have_the_known_nonzeros() -> None:
    model = Unicycle((0.0, 0.0, 0.0))
    assert set(model.jac_pattern) == UNICYCLE_JAC
    assert len(model.jac_pattern) == len(UNICYCLE_JAC)
    assert set(model.hess_pattern) == UNICYCLE_HESS


def test_replay_leaves_inputs_alone_and_reuses_its_registers() -> None:
    """The replay writes its registers' own buffers: the inputs are unchanged, and a second
    call (same K, other values) and a call at another K give CasADi's numbers."""
    model = Unicycle((0.0, 0.0, 0.0))
    d = model.derivatives()
    assert isinstance(d.hess_all, NumpyAlgorithm)
    rng = np.random.default_rng(3)
    for K in (7, 7, 3):
        X, U, lam = rng.normal(size=(K, 3)), rng.normal(size=(K, 2)), rng.normal(size=(K, 3))
        tau = rng.uniform(0.05, 0.2, K)
        X0, U0, lam0 = X.copy(), U.copy(), lam.copy()
        H = model.hess_values(X, U, tau, lam)
        J = model.jac_values(X, U, tau)
        assert np.array_equal(X, X0) and np.array_equal(U, U0) and np.array_equal(lam, lam0)
        for k in range(K):
            z = np.r_[X[k], U[k]]
            ref_h = np.asarray(d.hess(z, tau[k], lam[k])).ravel()
            ref_j = np.asarray(d.jac(z, tau[k])).ravel()
            np.testing.assert_allclose(H[k], ref_h, rtol=1e-12, atol=1e-14)
            np.testing.assert_allclose(J[k], ref_j, rtol=1e-12, atol=1e-14)


def _captured_nlp(monkeypatch: pytest.MonkeyPatch) -> list[tuple[Any, Any, dict[str, Any]]]:
    got: list[tuple[Any, Any, dict[str, Any]]] = []
    real = casadi_bridge.nlp_functions

    def spy(problem: Any, split: Any, steps: Any = None) -> dict[str, Any]:
        fn = real(problem, split, steps)
        got.append((problem, split, fn))
        return fn

    monkeypatch.setattr(casadi_bridge, "nlp_functions", spy)
    return got


def test_mission_without_moving_obstacles_has_only_its_own_rows(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """charger (one unicycle, no moving obstacle, no narrow gap): the NLP's constraints are
    the step defects and the corridor's and the pairs' rows, and the derivatives' nonzeros
    are those of the model per step, of the general rows and of the cost (22a)."""
    got = _captured_nlp(monkeypatch)
    res = solve(MISSIONS / "charger.yaml", seed=1)
    assert str(res.status) == "solved"
    assert got
    for problem, split, fn in got:
        o = fn["oracle"]
        K, NS, NC = problem.K, problem.robot.n_state, problem.robot.n_control
        assert not any(label.startswith("clear of") for label in problem.pairs.labels)
        assert o.n_g == NS * K + len(split.j)
        general = int(np.count_nonzero(np.c_[split.A, split.A2]))
        assert len(o.jac_rows) == K * (NS + len(UNICYCLE_JAC)) + general
        # cost (22a): diagonals and first off-diagonals of x and u; the step adds theta-v
        cost = NS * (K + 1) + NS * K + NC * K + NC * (K - 1)
        assert len(o.hess_rows) == cost + K


def test_a_unicycle_solve_imports_neither_fatrop_nor_the_car_planner() -> None:
    """The FATROP adapter and the car's tree load when a mission asks for them (deferred),
    not with the pipeline: start-up cost every IPOPT unicycle solve paid (issue 21)."""
    import subprocess
    import sys

    code = (
        "import sys; import stlctl.cli.app, stlctl.pipeline; "
        "print(' '.join(m for m in ('stlctl.optimise.fatrop', 'stlctl.planner.car', "
        "'stlctl.planner.curves') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
