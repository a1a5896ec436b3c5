"""The NLP oracle's hand-derived derivatives (stlctl.optimise.oracle) against CasADi's AD of
problem (22) written once more, scalar by scalar, as CasADi SX."""

from __future__ import annotations

import numpy as np
import pytest
from shapely.geometry import box

from stlctl.geometry import Shape
from stlctl.optimise import OptimiseProblem, Split, linear_rows, nlp_functions, split_rows
from stlctl.stitch import SatisfactionPair
from stlctl.stl.ast import Atom

from .test_optimise import polyline, problem


def _reference_sx(prob: OptimiseProblem, split, steps: np.ndarray):
    """Problem (22)'s f and g written once more as CasADi SX, scalar by scalar (an oracle)."""
    import casadi as ca

    K = prob.K
    nX = 3 * (K + 1)
    x = ca.SX.sym("w", nX + 2 * K)
    X = [x[3 * k : 3 * k + 3] for k in range(K + 1)]
    U = [x[nX + 2 * k : nX + 2 * k + 2] for k in range(K)]
    f = 0
    for k in range(K):
        d = X[k + 1] - X[k]
        f += sum(prob.R[i] * d[i] ** 2 for i in range(3))
    for k in range(K - 1):
        d = U[k + 1] - U[k]
        f += sum(prob.Q[i] * d[i] ** 2 for i in range(2))
    g = []
    for k in range(K):
        v, om, th = U[k][0], U[k][1], X[k][2]
        step = np.array([v * ca.cos(th), v * ca.sin(th), om], dtype=object) * steps[k]
        g += [X[k + 1][i] - X[k][i] - step[i] for i in range(3)]
    for j, A, j2, A2 in zip(split.j, split.A, split.j2, split.A2, strict=True):
        g.append(A[0] * X[j][0] + A[1] * X[j][1] + A2[0] * X[j2][0] + A2[1] * X[j2][1])
    return x, f, ca.vertcat(*g)


@pytest.mark.parametrize("uneven", [False, True])
def test_hand_derivatives_match_casadi_ad(uneven: bool) -> None:
    import casadi as ca

    ws = box(0, 0, 6, 4)
    P = polyline([(0.5, 0.5), (1.5, 3.2), (4.5, 3.2)], 12)
    R = Shape.make_circle(*P[6], 0.5).geom  # a 64-gon: general (not axis-aligned) rows
    prob = problem(P, None, ws, [SatisfactionPair(6, Atom("c"), R)], Q=(0.7, 1.3), R=(2, 3, 4))
    split = split_rows(linear_rows(prob), prob.K)
    assert len(split.j) == 64
    steps = np.full(prob.K, prob.tau)
    if uneven:  # a coarse grid's steps differ (the last one is short)
        steps = np.random.default_rng(1).uniform(0.05, 0.4, prob.K)
    fn = nlp_functions(prob, split, steps)
    x, f, g = _reference_sx(prob, split, steps)
    lam_f = ca.SX.sym("lf")
    lam_g = ca.SX.sym("lg", g.shape[0])
    ref_fg = ca.Function("fg", [x], [f, g])
    ref_J = ca.Function("J", [x], [ca.jacobian(g, x)])
    ref_H = ca.Function(
        "H", [x, lam_f, lam_g], [ca.triu(ca.hessian(lam_f * f + ca.dot(lam_g, g), x)[0])]
    )
    ref_gf = ca.Function("gf", [x], [ca.gradient(f, x)])
    ref_adj = ca.Function("adj", [x, lam_f, lam_g], [ca.gradient(lam_f * f + ca.dot(lam_g, g), x)])
    # the reverse derivative of the fg callback, as nlpsol asks for it
    xm, lfm, lgm = ca.MX.sym("x", x.shape[0]), ca.MX.sym("lf"), ca.MX.sym("lg", g.shape[0])
    fm, gm = fn["fg"](xm)
    adj = ca.Function("adj", [xm, lfm, lgm], [ca.gradient(lfm * fm + ca.dot(lgm, gm), xm)])
    # one output asked at a time, as IPOPT asks (the other reaches the callback as None)
    only_f, only_g = ca.Function("f", [xm], [fm]), ca.Function("g", [xm], [gm])
    _, gfm = fn["grad_f"](xm, ca.MX(0, 1))
    only_grad = ca.Function("gf", [xm], [gfm])
    rng = np.random.default_rng(3)
    for _ in range(3):
        xv = rng.normal(size=x.shape[0])
        lg = rng.normal(size=g.shape[0])
        fv, gv = fn["fg"](xv)
        rf, rg = ref_fg(xv)
        assert float(fv) == pytest.approx(float(rf), rel=1e-12)
        assert np.allclose(np.array(gv), np.array(rg), atol=1e-12)
        _, J = fn["jac_g"](xv, [])
        assert J.sparsity().nnz() == ref_J.sparsity_out(0).nnz()
        assert np.allclose(np.array(ca.densify(J)), np.array(ca.densify(ref_J(xv))), atol=1e-12)
        H = fn["hess_lag"](xv, [], 0.8, lg)
        assert np.allclose(
            np.array(ca.densify(H)), np.array(ca.densify(ref_H(xv, 0.8, lg))), atol=1e-12
        )
        fv2, gf = fn["grad_f"](xv, [])
        assert float(fv2) == pytest.approx(float(rf), rel=1e-12)
        assert np.allclose(np.array(gf), np.array(ref_gf(xv)), atol=1e-12)
        assert np.allclose(np.array(adj(xv, 0.8, lg)), np.array(ref_adj(xv, 0.8, lg)), atol=1e-11)
        assert float(only_f(xv)) == pytest.approx(float(rf), rel=1e-12)
        assert np.allclose(np.array(only_g(xv)), np.array(rg), atol=1e-12)
        for _ in range(2):  # ∇f at the point asked before is the one kept, not stale
            assert np.allclose(np.array(only_grad(xv)), np.array(ref_gf(xv)), atol=1e-12)


@pytest.mark.parametrize("K", [1, 2, 9])
def test_two_point_rows_have_the_right_derivatives(K: int) -> None:
    """Rows on two points (coarse grids): the same point twice, coefficients that cancel,
    zero coefficients, a row on p_0; the Jacobian has no duplicate entries."""
    import casadi as ca

    rng = np.random.default_rng(K)
    prob = problem(polyline([(1, 1), (4, 1.5)], K), None, box(0, 0, 6, 4), Q=(0.7, 1.3))
    n = 6
    j, j2 = rng.integers(0, K + 1, n), rng.integers(0, K + 1, n)
    j2[:2] = j[:2]  # two rows whose two points coincide
    A, A2 = rng.normal(size=(n, 2)), rng.normal(size=(n, 2))
    A2[1] = -A[1]  # ... and cancel exactly
    A2[2] = 0.0  # a one-point row
    A[3] = (0.0, 1.5)
    j[4] = 0  # on the fixed start point
    inf = np.full((K + 1, 2), np.inf)
    split = Split(lo=-inf, hi=inf, j=j, A=A, b=np.ones(n), j2=j2, A2=A2)
    steps = rng.uniform(0.05, 0.4, K)
    fn = nlp_functions(prob, split, steps)
    x, f, g = _reference_sx(prob, split, steps)
    ref_fg = ca.Function("fg", [x], [f, g])
    ref_J = ca.Function("J", [x], [ca.jacobian(g, x)])
    o = fn["oracle"]
    key = o.jac_cols * o.n_g + o.jac_rows
    assert len(np.unique(key)) == len(key)
    xm, lgm = ca.MX.sym("x", x.shape[0]), ca.MX.sym("lg", g.shape[0])
    _, gm = fn["fg"](xm)
    adj = ca.Function("adj", [xm, lgm], [ca.gradient(ca.dot(lgm, gm), xm)])
    lgs = ca.SX.sym("lg", g.shape[0])
    ref_adj = ca.Function("adj", [x, lgs], [ca.gradient(ca.dot(lgs, g), x)])
    for _ in range(3):
        xv, lg = rng.normal(size=x.shape[0]), rng.normal(size=g.shape[0])
        assert np.allclose(np.array(fn["fg"](xv)[1]), np.array(ref_fg(xv)[1]), atol=1e-12)
        _, J = fn["jac_g"](xv, [])
        assert np.allclose(np.array(ca.densify(J)), np.array(ca.densify(ref_J(xv))), atol=1e-12)
        assert np.allclose(np.array(adj(xv, lg)), np.array(ref_adj(xv, lg)), atol=1e-11)
