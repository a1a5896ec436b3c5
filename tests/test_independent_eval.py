"""The independent evaluator (tests/independent_eval.py) on hand-made traces, and its agreement
with ``stlctl.check.check_trajectory`` on the Boolean verdict for random traces."""

from __future__ import annotations

import itertools
import math
import warnings
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from tests.independent_eval import ParseError, evaluate, parse_spec, spec_holds
from tests.randmission import random_case, random_mission

REGIONS: dict[str, Any] = {
    "p": {"box": [2, 2, 4, 4]},
    "q": {"circle": {"center": [7, 7], "radius": 1.0}},
    "r": {"polygon": [[5, 1], [9, 1], [7, 4]]},
}


def _mission(spec: str, tau: float = 1.0, **extra: Any) -> dict[str, Any]:
    m: dict[str, Any] = {
        "workspace": {"box": [0, 0, 10, 10]},
        "tau": tau,
        "robot": {"start": [0.5, 0.5, 0.0], "v": [-2, 2], "omega": [-1, 1]},
        "regions": REGIONS,
        "spec": spec,
    }
    m.update(extra)
    return m


def _holds(spec: str, pts: list[tuple[float, float]], tau: float = 1.0) -> bool:
    return spec_holds(spec, REGIONS, tau, np.array(pts, dtype=float))


P, Q, OUT = (3.0, 3.0), (7.0, 7.0), (0.5, 0.5)  # inside p, inside q, in neither


# --------------------------------------------------------------------------------------------
# the parser


@pytest.mark.parametrize(
    ("spec", "shape"),
    [
        ("G[0,10] F[0,10] (p1 & p2) & F[0,60] p6", "(G[0,10] F[0,10] (p1 & p2) & F[0,60] p6)"),
        ("a | b & c", "(a | (b & c))"),
        ("a & b U[0,1] c", "(a & (b U[0,1] c))"),
        ("!a U[0,2] b", "(!a U[0,2] b)"),
        ("a -> b -> c", "(a -> (b -> c))"),
        ("a | b -> c & d", "((a | b) -> (c & d))"),
        ("not a and eventually[1,2] b or always[0,1.5] c", "((!a & F[1,2] b) | G[0,1.5] c)"),
        ("a implies b until[0,3] c", "(a -> (b U[0,3] c))"),
        ("F[0,5] G[1,2] !(a | b)", "F[0,5] G[1,2] !(a | b)"),
        ("true & !false", "(true & !false)"),
    ],
)
def test_parser_precedence(spec: str, shape: str) -> None:
    assert str(parse_spec(spec)) == shape


@pytest.mark.parametrize("spec", ["F[0,1 a", "a &", "(a | b", "a b", "F a", "G[2,1] a", "a $ b"])
def test_parser_rejects_bad_specs(spec: str) -> None:
    with pytest.raises(ParseError):
        parse_spec(spec)


# --------------------------------------------------------------------------------------------
# the semantics on hand-made traces


def test_eventually_inside_and_outside_its_window() -> None:
    assert _holds("F[0,3] p", [OUT, OUT, OUT, P, OUT])
    assert not _holds("F[0,3] p", [OUT, OUT, OUT, OUT, P])
    assert not _holds("F[1,3] p", [P, OUT, OUT, OUT, OUT])


def test_boundary_counts_as_inside() -> None:
    assert _holds("F[0,1] p", [OUT, (2.0, 3.0)])  # on the box's edge
    assert _holds("F[0,1] p", [OUT, (4.0, 4.0)])  # on its corner
    assert _holds("F[0,1] q", [OUT, (8.0, 7.0)])  # on the circle
    assert not _holds("F[0,1] q", [OUT, (8.0 + 1e-9, 7.0)])
    assert _holds("F[0,1] r", [OUT, (7.0, 1.0)])  # on the triangle's base
    assert not _holds("G[0,1] !p", [OUT, (2.0, 3.0)])


def test_always_and_negation() -> None:
    assert _holds("G[0,2] !p", [OUT, Q, OUT, P])  # P at k = 3 is past the window
    assert not _holds("G[0,2] !p", [OUT, P, OUT, OUT])
    assert _holds("G[1,2] (p | q)", [OUT, P, Q, OUT])
    assert not _holds("G[1,2] (p & q)", [OUT, P, Q, OUT])


def test_nested_reach_stay_and_patrol() -> None:
    stay = [OUT, P, P, P, OUT, OUT]
    assert _holds("F[0,2] G[0,2] p", stay)
    assert not _holds("F[0,2] G[0,3] p", stay)
    patrol = [P, OUT, P, OUT, P, OUT, OUT]
    assert _holds("G[0,3] F[0,1] p", patrol)
    assert not _holds("G[0,5] F[0,1] p", patrol)


def test_until_includes_t1() -> None:
    # a = !q, b = p: at k = 2 the robot is in p and not in q: holds
    assert _holds("!q U[0,3] p", [OUT, OUT, P, Q])
    assert not _holds("!q U[0,3] p", [OUT, Q, P, OUT])  # q before p
    # t1 included: phi must hold at t1 itself (p and q overlap nowhere, so use r & p-like sets)
    assert not _holds("!p U[0,3] p", [OUT, OUT, P])
    assert _holds("(p | q) U[0,3] q", [P, P, Q])
    assert not _holds("p U[0,3] q", [P, P, Q])  # at t1 = 2 the robot is not in p
    assert not _holds("!q U[1,3] p", [P, OUT, OUT, OUT])  # p only before the window


def test_implication() -> None:
    assert _holds("p -> F[0,2] q", [OUT, P, Q])
    assert _holds("p -> F[0,2] q", [P, OUT, Q])
    assert not _holds("p -> F[0,1] q", [P, OUT, Q])


def test_windows_are_cut_at_the_last_sample() -> None:
    assert not _holds("F[0,10] p", [OUT, OUT, OUT])
    assert _holds("F[0,10] p", [OUT, OUT, P])
    assert _holds("G[0,10] p", [P, P, P])
    assert not _holds("F[5,6] true", [OUT, OUT, OUT])  # the window is empty
    assert _holds("G[5,6] false", [OUT, OUT, OUT])


def test_bounds_round_inwards_to_tau() -> None:
    # F[0.3,1.2] with tau 0.5 is F[0.5,1.0]: samples 1 and 2
    pts = [[P, OUT, OUT, OUT], [OUT, P, OUT, OUT], [OUT, OUT, P, OUT], [OUT, OUT, OUT, P]]
    assert [_holds("F[0.3,1.2] p", x, tau=0.5) for x in pts] == [False, True, True, False]
    assert _holds("F[0.1,0.3] p", [P, OUT, P], tau=0.1)  # exact multiples stay put
    with pytest.raises(ParseError):
        _holds("F[0.2,0.3] p", [P, P], tau=0.5)  # no multiple of tau left


# --------------------------------------------------------------------------------------------
# the physical checks


def _straight(xy: list[tuple[float, float]], tau: float = 1.0) -> tuple[Any, Any, Any]:
    """States and controls that turn in place (one step), then drive straight (one step), from
    each point to the next, starting with heading 0."""
    X = [[*xy[0], 0.0]]
    U: list[list[float]] = []
    for a, b in itertools.pairwise(xy):
        th = math.atan2(b[1] - a[1], b[0] - a[0])
        length = math.hypot(b[0] - a[0], b[1] - a[1])
        U += [[0.0, (th - X[-1][2]) / tau], [length / tau, 0.0]]
        X += [[*a, th], [a[0] + length * math.cos(th), a[1] + length * math.sin(th), th]]
    return np.arange(len(X)) * tau, np.array(X), np.array(U)


def test_clean_trajectory_passes() -> None:
    t, X, U = _straight([(0.5, 0.5), (3.0, 3.0)], tau=1.0)
    m = _mission("F[0,2] p", robot={"start": [0.5, 0.5, 0.0], "v": [-4, 4], "omega": [-1, 1]})
    v = evaluate(m, t, X, U)
    assert v.ok, v.reasons
    assert v.spec_satisfied and v.subtasks == (("F[0,2] p", True),)


def test_segment_through_an_obstacle_is_caught_though_samples_are_clear() -> None:
    t, X, U = _straight([(0.5, 0.5), (9.5, 0.5)])
    m = _mission("G[0,2] true", obstacles=[{"box": [4, 0.2, 5, 0.8]}])
    m["robot"] = {"start": [0.5, 0.5, 0.0], "v": [-10, 10], "omega": [-1, 1]}
    v = evaluate(m, t, X, U)
    assert not v.ok and any("obstacle 0" in r for r in v.reasons)


@pytest.mark.parametrize(("radius", "ok"), [(0.0, True), (0.2, True), (0.3, False)])
def test_footprint_against_a_circle(radius: float, ok: bool) -> None:
    # the segment passes 0.25 m from the circle's edge
    t, X, U = _straight([(0.5, 2.25), (9.5, 2.25)])
    m = _mission("G[0,2] true", obstacles=[{"circle": {"center": [5, 1], "radius": 1.0}}])
    m["robot"] = {"start": [0.5, 2.25, 0.0], "v": [-10, 10], "omega": [-1, 1], "radius": radius}
    assert evaluate(m, t, X, U).ok is ok


L_SHAPE = {"polygon": [[0, 0], [14, 0], [14, 6], [8, 6], [8, 10], [0, 10]]}


def test_reflex_corner_of_an_l_shaped_workspace() -> None:
    # both ends inside, the segment cuts across the inner corner (8, 6)
    t, X, U = _straight([(7.0, 9.0), (13.0, 5.0)])
    m = _mission("G[0,2] true", workspace=L_SHAPE)
    m["robot"] = {"start": [7.0, 9.0, 0.0], "v": [-10, 10], "omega": [-4, 4]}
    v = evaluate(m, t, X, U)
    assert not v.ok and any("leaves the workspace" in r for r in v.reasons)
    # issue 11's case: the centre passes 0.07 m inside the corner, a 0.2 m robot pokes through;
    # the line x + y = 14 - c is c / sqrt(2) from (8, 6)
    d = 0.07 * math.sqrt(2)
    a, b = (7.0, 7.0 - d), (9.0, 5.0 - d)
    t, X, U = _straight([a, b])
    m["robot"] = {"start": [*a, 0.0], "v": [-10, 10], "omega": [-4, 4], "radius": 0.2}
    v = evaluate(m, t, X, U)
    assert not v.ok and any("leaves the workspace" in r for r in v.reasons), v.reasons
    m["robot"]["radius"] = 0.05
    assert evaluate(m, t, X, U).ok


def test_inputs_dynamics_and_start() -> None:
    t, X, U = _straight([(0.5, 0.5), (3.0, 3.0)])
    m = _mission("F[0,2] p", robot={"start": [0.5, 0.5, 0.0], "v": [-4, 4], "omega": [-1, 1]})
    assert evaluate(m, t, X, U).ok
    m["robot"]["v"] = [-3, 3]  # the drive needs 3.54 m/s
    assert any(r.startswith("v = ") for r in evaluate(m, t, X, U).reasons)
    m["robot"]["v"] = [-4, 4]
    X2 = X.copy()
    X2[2, 0] += 1e-4
    assert any("unicycle" in r for r in evaluate(m, t, X2, U).reasons)
    m["robot"]["start"] = [0.6, 0.5, 0.0]
    assert any("start" in r for r in evaluate(m, t, X, U).reasons)


# --------------------------------------------------------------------------------------------
# agreement with stlctl's check on the Boolean verdict


def _boundary_distance(xy: np.ndarray, regions: dict[str, Any]) -> float:
    """The smallest distance of any sample to any region's boundary (exact circles)."""
    import shapely

    from tests.independent_eval import shape_of

    best = math.inf
    for body in regions.values():
        sh = shape_of(body)
        if sh.kind == "circle":
            d = np.abs(np.hypot(*(xy - np.array(sh.center)).T) - sh.r)
        else:
            d = shapely.distance(sh.poly.exterior, shapely.points(xy))  # type: ignore[union-attr]
        best = min(best, float(np.min(d)))
    return best


def _stlctl_satisfied(mission: dict[str, Any], t: np.ndarray, xy: np.ndarray) -> bool:
    from stlctl.check import check_trajectory
    from stlctl.mission import load_mission

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = load_mission(mission)
    return bool(check_trajectory(m, t, xy).robustness >= 0)


@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(
    seed=st.integers(0, 10**6),
    noise=st.floats(0.0, 1.5),
    shift=st.integers(-30, 30),
    rs=st.integers(0, 2**31 - 1),
)
def test_agrees_with_check_on_perturbed_witnesses(
    seed: int, noise: float, shift: int, rs: int
) -> None:
    """Random missions' witnesses, shifted in time and shaken: satisfied sometimes, not always."""
    case = random_case(seed)
    m = case.mission
    xy = case.witness.states[:, :2].copy()
    idx = np.clip(np.arange(len(xy)) - shift, 0, len(xy) - 1)
    xy = xy[idx] + noise * np.random.default_rng(rs).standard_normal(xy.shape).cumsum(0) * 0.05
    assume(_boundary_distance(xy, m["regions"]) > 1e-3)
    ours = spec_holds(m["spec"], m["regions"], m["tau"], xy)
    assert ours == _stlctl_satisfied(m, case.witness.t, xy)


_ATOMS = st.sampled_from(["p", "q", "r", "true", "false"])
_IV = st.tuples(st.integers(0, 4), st.integers(0, 4)).map(lambda ab: (min(ab), max(ab)))


def _compound(kids: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    iv = _IV.map(lambda ab: f"[{ab[0]},{ab[1]}]")
    return st.one_of(
        kids.map(lambda a: f"!({a})"),
        st.tuples(kids, kids).map(lambda ab: f"({ab[0]}) & ({ab[1]})"),
        st.tuples(kids, kids).map(lambda ab: f"({ab[0]}) | ({ab[1]})"),
        st.tuples(iv, kids).map(lambda x: f"F{x[0]} ({x[1]})"),
        st.tuples(iv, kids).map(lambda x: f"G{x[0]} ({x[1]})"),
        st.tuples(kids, iv, kids).map(lambda x: f"({x[0]}) U{x[1]} ({x[2]})"),
    )


_FORMULAS = st.recursive(_ATOMS, _compound, max_leaves=8)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(
    spec=_FORMULAS,
    pts=st.lists(st.tuples(st.floats(0.0, 10.0), st.floats(0.0, 10.0)), min_size=1, max_size=14),
)
def test_agrees_with_check_on_random_formulas_and_traces(
    spec: str, pts: list[tuple[float, float]]
) -> None:
    """Any nesting of ! & | F G U (beyond the fragment), random positions, tau = 1."""
    xy = np.array(pts, dtype=float)
    assume(_boundary_distance(xy, REGIONS) > 1e-6)
    m = _mission(spec)
    t = np.arange(len(xy), dtype=float)
    assert spec_holds(spec, REGIONS, 1.0, xy) == _stlctl_satisfied(m, t, xy)


def _footprint_margin(m: dict[str, Any], xy: np.ndarray) -> float:
    """How close any segment comes to deciding a collision or an exit differently: the
    smallest |distance - radius| over obstacles and the workspace boundary."""
    import shapely

    from tests.independent_eval import shape_of

    r = float(m["robot"].get("radius", 0.0))
    segs = shapely.linestrings(np.stack([xy[:-1], xy[1:]], axis=1))
    ws = shape_of(m["workspace"])
    gaps = [np.abs(shapely.distance(ws.poly.exterior, segs) - r)]  # type: ignore[union-attr]
    gaps += [np.abs(shape_of(o).distance(segs) - r) for o in m["obstacles"]]
    return float(min(np.min(g) for g in gaps)) if len(segs) else math.inf


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(seed=st.integers(0, 10**6), step=st.floats(0.05, 1.0), rs=st.integers(0, 2**31 - 1))
def test_footprint_verdict_agrees_with_check(seed: int, step: float, rs: int) -> None:
    """Random walks through random missions: collisions and exits found by both or neither."""
    from stlctl.check import check_trajectory
    from stlctl.mission import load_mission

    m = random_mission(seed)
    n = 40
    xy = np.array(m["robot"]["start"][:2]) + np.cumsum(
        step * np.random.default_rng(rs).standard_normal((n, 2)), axis=0
    )
    xy[0] = m["robot"]["start"][:2]
    assume(_footprint_margin(m, xy) > 1e-6)
    v = evaluate(m, np.arange(n) * m["tau"], xy)
    ours_hit = any("obstacle" in r for r in v.reasons)
    ours_out = any("workspace" in r for r in v.reasons)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        chk = check_trajectory(load_mission(m), np.arange(n) * m["tau"], xy)
    assert ours_hit == bool(chk.collisions)
    assert ours_out == bool(chk.outside_workspace)
