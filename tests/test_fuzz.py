"""Fuzzing (issue 7, item 4): whatever comes in, only the named errors come out, quickly.

Random spec strings (token soup and arbitrary text) through the parser (§2.1), the planning
fragment (eq. 4), the decomposition (§3.1, eqs. 6-18) and the monitor; random mission
dictionaries built from scratch through the loader (design §1), the YAML round trip that
``mission.yaml`` relies on and the region algebra R(φ); random trajectory files through
``check``; a few random small missions through the whole pipeline, whose ``solved`` results
are verified independently.  Hypothesis deadlines turn a hang into a failure; the parser's
cost is measured to grow linearly with the input on pathological shapes.
"""

from __future__ import annotations

import itertools
import json
import math
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from stlctl.errors import (
    FragmentError,
    MissionError,
    SpecError,
    SpecSyntaxError,
    StlctlError,
    StlctlWarning,
    TrajectoryError,
)
from stlctl.stl.ast import Formula
from stlctl.stl.parser import parse

REGIONS = ("p1", "p2", "goal")
TOKENS = [
    *REGIONS, "p3", "Goal", "true", "false", "!", "not", "&", "and", "|", "or", "U", "until",
    "F", "G", "eventually", "always", "(", ")", "[", "]", ",", "-", "->", "0", "1", "2.5", ".5",
    "1e3", "10", "1e400", "0x10", "1.2.3", "inf", "nan", "NaN", " ", "\t", "\n", "@", "é",
    "\u00b9", "\u0663", "\u200b", "\x00", "\ufeff",
]  # fmt: skip

token_soup = st.lists(st.sampled_from(TOKENS), max_size=30).map(" ".join)
near_miss = st.lists(st.sampled_from(TOKENS), max_size=30).map("".join)
any_text = st.text(max_size=40)
spec_strings = token_soup | near_miss | any_text

_num = st.sampled_from(["0", "0.1", "0.25", "1", "2", "3.5", "5", "10", "12"])
_iv = st.tuples(_num, _num).map(lambda p: f"[{p[0]},{p[1]}]")
_state = st.sampled_from([*REGIONS, "!p1", "(p1 & p2)", "(p1 | !goal)", "true", "false"])


def _temporal(inner: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    return (
        st.tuples(st.sampled_from(["F", "G", "!F", "!G", "eventually", "always"]), _iv, inner).map(
            lambda t: f"{t[0]}{t[1]} {t[2]}"
        )
        | st.tuples(inner, _iv, inner).map(lambda t: f"({t[0]} U{t[1]} {t[2]})")
        | st.tuples(inner, inner).map(lambda t: f"({t[0]} & {t[1]})")
        | st.tuples(inner, inner).map(lambda t: f"({t[0]} | {t[1]})")
        | inner.map(lambda x: f"!({x})")
    )


structured_specs = st.lists(st.recursive(_state, _temporal, max_leaves=5), min_size=1, max_size=4)
structured_specs = structured_specs.map(" & ".join)


def _quiet(fn: Callable[[], Any]) -> Any:
    """Run ``fn`` with StlctlWarnings silenced (rounding, shapes outside the workspace)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StlctlWarning)
        return fn()


# --------------------------------------------------------------------------------------------
# spec strings


def _monitor(f: Formula, n: int, tau: float, seed: int) -> float:
    from stlctl.stl.robustness import robustness

    rng = np.random.default_rng(seed)
    sig = {r: rng.normal(size=n) for r in (*REGIONS, "p3", "Goal")}
    return robustness(f, lambda a: sig[a], n, tau)


@settings(max_examples=400, deadline=1000, suppress_health_check=[HealthCheck.too_slow])
@given(text=spec_strings, tau=st.sampled_from([None, 0.1, 0.25, 1.0]), seed=st.integers(0, 9))
def test_random_spec_strings_raise_only_spec_errors(
    text: str, tau: float | None, seed: int
) -> None:
    try:
        f = _quiet(lambda: parse(text, regions=REGIONS, tau=tau))
    except (SpecSyntaxError, SpecError) as exc:
        msg = str(exc)
        assert msg and "Traceback" not in msg
        if isinstance(exc, SpecSyntaxError):
            assert 1 <= exc.column <= len(text) + 1 and "^" in msg
        return
    assert _quiet(lambda: parse(str(f), regions=REGIONS, tau=tau)) == f  # printing round-trips
    rho = _monitor(f, 25, tau or 0.5, seed)
    assert isinstance(rho, float) and not math.isnan(rho)


@settings(max_examples=400, deadline=1000, suppress_health_check=[HealthCheck.too_slow])
@given(text=structured_specs, tau=st.sampled_from([0.1, 0.25, 0.5, 1.0]))
def test_random_formulas_through_fragment_and_decomposition(text: str, tau: float) -> None:
    from stlctl.decompose import decompose
    from stlctl.stl.fragment import subtasks

    try:
        f = _quiet(lambda: parse(text, regions=REGIONS, tau=tau))
        subs = subtasks(f, tau)
    except (SpecSyntaxError, SpecError, FragmentError) as exc:
        assert str(exc)
        return
    d = decompose(subs)
    out = d.to_dict()
    json.dumps(out, allow_nan=False)
    assert d.K >= 0 and len(d.local_tasks) >= 1
    # the local UATIs tile [0, K] in order (eqs. 8-10)
    ivs = [lt.interval for lt in d.local_tasks]
    assert ivs[0][0] == 0 and ivs[-1][1] == d.K
    assert all(a[1] == b[0] for a, b in itertools.pairwise(ivs))
    assert all(lo <= hi for lo, hi in ivs)


# --------------------------------------------------------------------------------------------
# the parser is linear in its input


def _parse(make: Callable[[int], str], n: int, expect_error: bool) -> None:
    try:
        parse(make(n), regions=("p", "q"))
        assert not expect_error, "expected an error"
    except (SpecSyntaxError, SpecError) as exc:
        assert expect_error, str(exc)[:200]


SHAPES = [
    ("long-disjunction-of-negations", lambda n: " | ".join(["!p"] * n), False),
    ("untils-in-parentheses", lambda n: " & ".join(["(p U[0,1] q)"] * n), False),
    ("nested-to-the-limit-repeated", lambda n: " & ".join(["((((((p))))))"] * n), False),
    ("long-identifier-unknown", lambda n: "F[0,1] " + "x" * (20 * n), True),
    ("whitespace", lambda n: " " * (20 * n) + "p", False),
    ("error-at-the-very-end", lambda n: "p & " * n + "@", True),
    ("unclosed-parentheses-at-the-end", lambda n: "p & " * n + "(" * 60, True),
    ("malformed-long-number", lambda n: "F[0," + "1." * (5 * n) + "] p", True),
    ("long-number", lambda n: "F[0," + "1" * 200 + "." + "0" * (10 * n) + "] p", False),
]


@pytest.mark.parametrize(("make", "error"), [s[1:] for s in SHAPES], ids=[s[0] for s in SHAPES])
def test_parser_takes_long_inputs(make: Callable[[int], str], error: bool) -> None:
    """Long specs parse (or fail with a short message); that the cost is linear is measured by
    ``benchmarks/bench_complexity.py``, not timed here."""
    _parse(make, 8000, error)


# --------------------------------------------------------------------------------------------
# random mission dictionaries, built from scratch

_coord = st.floats(-2, 12, allow_nan=False) | st.sampled_from([math.nan, math.inf, -math.inf])
_pos = st.floats(0.05, 3, allow_nan=False) | st.sampled_from([0, -1, math.nan, math.inf, 1e300])
_point = st.lists(_coord, min_size=2, max_size=2) | st.just([1, 2, 3]) | st.just("here")


def maybe(valid: st.SearchStrategy[Any], broken: st.SearchStrategy[Any]) -> Any:
    """Mostly ``valid`` (11 in 12), else ``broken``: many missions load, each key can break."""
    return st.integers(0, 11).flatmap(lambda i: broken if i == 7 else valid)  # 0 is favoured


@st.composite
def good_box(draw: st.DrawFn, xmin: float = 0) -> dict[str, Any]:
    x, y = draw(st.floats(xmin, 9)), draw(st.floats(0, 5))
    w, h = draw(st.floats(0.2, 3)), draw(st.floats(0.2, 3))
    return {"box": [round(x, 3), round(y, 3), round(x + w, 3), round(y + h, 3)]}


@st.composite
def good_polygon(draw: st.DrawFn) -> dict[str, Any]:
    cx, cy, r = draw(st.floats(1, 9)), draw(st.floats(1, 5)), draw(st.floats(0.2, 1.5))
    n = draw(st.integers(3, 7))
    return {
        "polygon": [
            [round(cx + r * math.cos(2 * math.pi * i / n), 4),
             round(cy + r * math.sin(2 * math.pi * i / n), 4)]
            for i in range(n)
        ]
    }  # fmt: skip


good_circle = st.builds(
    lambda x, y, r: {"circle": {"center": [x, y], "radius": r}},
    st.floats(0, 10),
    st.floats(0, 6),
    st.floats(0.1, 2),
)
good_shape = good_box() | good_polygon() | good_circle
broken_shape = (
    st.builds(lambda c: {"box": c}, st.lists(_coord, max_size=5))
    | st.lists(_point, max_size=6).map(lambda pts: {"polygon": pts})
    | st.fixed_dictionaries({"center": _point, "radius": _pos}).map(lambda c: {"circle": c})
    | st.sampled_from(
        [{}, {"box": [0, 0, 1, 1], "circle": 1}, {"polygon": [[0, 0], [1, 1], [1, 0], [0, 1]]}]
    )
)
_shape = maybe(good_shape, broken_shape)
_obstacle = maybe(good_box(1.0) | good_polygon(), broken_shape)  # clear of the start, mostly
_workspaces = st.sampled_from(
    [{"box": [0, 0, 10, 6]}, {"polygon": [[0, 0], [10, 0], [10, 6], [3, 6], [0, 3]]}]
)
_bounds = maybe(
    st.tuples(st.floats(-5, -0.1), st.floats(0.1, 5)).map(list),
    st.lists(st.floats(-5, 5, allow_nan=False) | st.sampled_from([math.nan]), max_size=3),
)
_region_name = maybe(st.sampled_from(REGIONS), st.sampled_from(["2p", "F", "p-1", "ok_name"]))


@st.composite
def missions(draw: st.DrawFn) -> dict[str, Any]:
    names = list(REGIONS) + draw(st.lists(_region_name, max_size=1))
    d: dict[str, Any] = {
        "workspace": draw(maybe(_workspaces, broken_shape)),
        "tau": draw(
            maybe(
                st.sampled_from([0.1, 0.25, 0.5, 1]),
                st.sampled_from([0, -0.1, math.nan, "0.1", 1e-300, True]),
            )
        ),
        "robot": {
            "start": draw(
                maybe(
                    st.tuples(st.floats(0, 0.9), st.floats(0, 0.9), st.floats(-7, 7)).map(list),
                    st.lists(_coord, max_size=4) | _point,
                )
            ),
        },
        "obstacles": draw(st.lists(_obstacle, max_size=3)),
        "regions": {n: draw(_shape) for n in names},
        "spec": draw(maybe(structured_specs, spec_strings)),
    }
    if draw(st.booleans()):
        d["robot"]["v"] = draw(_bounds)
    if draw(st.booleans()):
        d["robot"]["omega"] = draw(_bounds)
    if draw(st.booleans()):
        d["robot"]["radius"] = draw(maybe(st.floats(0, 0.5), _pos))
    if draw(st.booleans()):
        d["planner"] = draw(
            maybe(
                st.fixed_dictionaries(
                    {}, optional={"seed": st.integers(0, 9), "goal_bias": st.floats(0, 1)}
                ),
                st.dictionaries(
                    st.sampled_from(["seed", "goal_bias", "sed", "tree_budget"]),
                    st.integers(-3, 5) | _pos,
                    max_size=2,
                ),
            )
        )
    if draw(st.booleans()):
        d["optimizer"] = draw(
            maybe(
                st.fixed_dictionaries(
                    {}, optional={"margin": st.floats(0, 0.2), "Q": st.just([1, 2])}
                ),
                st.dictionaries(
                    st.sampled_from(["Q", "R", "margin", "max_iter", "ipopt", "tol"]),
                    _bounds | _pos | st.just({"print_level": 0}) | st.just({"x": [1]}),
                    max_size=2,
                ),
            )
        )
    return d


@settings(max_examples=300, deadline=2000, suppress_health_check=[HealthCheck.too_slow])
@given(missions())
def test_random_missions_raise_only_named_errors(data: dict[str, Any]) -> None:
    from stlctl.cli.mission_cmds import summary
    from stlctl.decompose import decompose
    from stlctl.mission import load_mission, mission_to_dict
    from stlctl.regions import region_of
    from stlctl.stl.fragment import subtasks

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            m = load_mission(data, source="fuzz.yaml")
        except StlctlError as exc:
            assert isinstance(exc, MissionError | SpecError | SpecSyntaxError)
            assert str(exc).startswith("fuzz.yaml")
            return
    assert all(issubclass(w.category, StlctlWarning) for w in caught), [
        str(w.message) for w in caught
    ]
    # what `validate --json` prints and what `solve` writes as mission.yaml both work
    json.dumps(summary(m), allow_nan=False)
    text = yaml.safe_dump(mission_to_dict(m), sort_keys=False)
    again = _quiet(lambda: load_mission(yaml.safe_load(text)))
    assert mission_to_dict(again) == mission_to_dict(m)
    try:
        subs = subtasks(m.formula, m.tau)
    except FragmentError:
        return
    decompose(subs)
    for s in subs:  # R(phi) of every sub-task is computable (shapely, design §2)
        region_of(s.phi, m.regions, m.workspace.geom)


# --------------------------------------------------------------------------------------------
# random trajectory files for `check`

MISSION = {
    "name": "fuzz",
    "workspace": {"box": [0, 0, 10, 6]},
    "tau": 0.5,
    "robot": {"start": [0.5, 1.0, 0.0], "v": [-4, 4], "omega": [-1, 1]},
    "obstacles": [{"box": [4.0, 2.0, 5.0, 4.0]}],
    "regions": {"goal": {"box": [6, 0, 9, 2]}, "hazard": {"box": [2, 4, 3, 5]}},
    "spec": "F[0,3] goal & G[0,3] !hazard",
}

_cell = (
    st.floats(-20, 20, allow_nan=False)
    | st.sampled_from([math.nan, math.inf, "x", "", None, True, 1e308])
    | st.integers(-3, 10)
)
_rows = st.lists(st.lists(_cell, max_size=5), max_size=8)
_headers = st.lists(st.sampled_from(["t", "x", "y", "theta", "v", "T", " x", ""]), max_size=5)


@st.composite
def trajectory_texts(draw: st.DrawFn) -> tuple[str, str]:
    kind = draw(st.sampled_from(["object", "rows", "dicts", "csv", "garbage"]))
    if kind == "object":
        obj: dict[str, Any] = {
            "format": draw(st.sampled_from(["stlctl.trajectory/1", "stlctl.trajectory/2", 1])),
            "tau": draw(_cell),
            "t": draw(st.lists(_cell, max_size=8) | st.just([0, 0.5, 1.0, 1.5])),
            "states": draw(_rows),
        }
        if draw(st.booleans()):
            obj["controls"] = draw(_rows)
        if draw(st.booleans()):
            obj["mission"] = draw(st.sampled_from([MISSION, {}, "m", {**MISSION, "tau": -1}]))
        for k in draw(st.lists(st.sampled_from(list(obj)), max_size=2)):
            obj.pop(k, None)
        return "t.json", json.dumps(obj)
    if kind == "rows":
        return "t.json", json.dumps(draw(_rows))
    if kind == "dicts":
        keys = draw(_headers)
        return "t.json", json.dumps([{k: draw(_cell) for k in keys} for _ in range(3)])
    if kind == "csv":
        head = ",".join(draw(_headers))
        body = "\n".join(",".join(map(str, r)) for r in draw(_rows))
        return "t.csv", head + "\n" + body + "\n"
    return draw(st.sampled_from(["t.json", "t.csv", "t.txt"])), draw(st.text(max_size=60))


@settings(max_examples=300, deadline=2000, suppress_health_check=[HealthCheck.too_slow])
@given(trajectory_texts(), st.booleans())
@example(("t.csv", ",\n\n"), False)  # only empty fields: was an AssertionError in check.py
@example(("t.csv", "# a comment\n"), True)
def test_random_trajectory_files_raise_only_named_errors(
    tmp_path_factory: pytest.TempPathFactory, file: tuple[str, str], with_mission: bool
) -> None:
    from stlctl.check import check_trajectory
    from stlctl.mission import load_mission
    from stlctl.trajio import load_trajectory

    name, text = file
    path = Path(tmp_path_factory.mktemp("traj")) / name
    path.write_text(text, encoding="utf-8")
    mission = _quiet(lambda: load_mission(MISSION)) if with_mission else None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StlctlWarning)
        try:
            m, t, states, controls = load_trajectory(path, mission)
        except StlctlError as exc:
            assert isinstance(exc, TrajectoryError | MissionError | SpecError | SpecSyntaxError)
            assert str(exc)
            return
        res = check_trajectory(m, t, states, controls)
    assert not math.isnan(res.robustness)
    json.dumps(res.to_dict(), allow_nan=False)
    assert res.satisfied == (not res.reasons)
    if res.satisfied:
        assert res.robustness >= 0 and not res.collisions and not res.outside_workspace


# --------------------------------------------------------------------------------------------
# a few random small missions through the whole pipeline


@st.composite
def small_missions(draw: st.DrawFn) -> dict[str, Any]:
    """A 6 m x 4 m room, a goal box and maybe an obstacle and a zone to avoid; short tasks."""
    gx, gy = draw(st.floats(1, 4.5)), draw(st.floats(0.5, 2.5))
    obstacles = []
    if draw(st.booleans()):
        ox, oy = draw(st.floats(0.8, 4.5)), draw(st.floats(0.2, 3))
        obstacles.append({"box": [ox, oy, ox + 0.6, oy + 0.6]})
    zone_x = draw(st.floats(0.8, 5))
    task = draw(
        st.sampled_from(
            [
                "F[0,{b}] goal",
                "F[0,{b}] goal & G[0,{b}] !zone",
                "!zone U[0,{b}] goal",
                "F[0,{b}] G[0,1] goal",
                "G[0,1] F[0,{b}] (goal | zone)",
            ]
        )
    )
    return {
        "name": "small",
        "workspace": {"box": [0, 0, 6, 4]},
        "tau": draw(st.sampled_from([0.1, 0.2, 0.25])),
        "robot": {"start": [0.3, 0.3, draw(st.floats(-3.1, 3.1))], "v": [-2, 2], "omega": [-1, 1]},
        "obstacles": obstacles,
        "regions": {
            "goal": {"box": [gx, gy, gx + 0.8, gy + 0.8]},
            "zone": {"box": [zone_x, 3.2, zone_x + 0.6, 3.8]},
        },
        "spec": task.format(b=draw(st.sampled_from([2, 4, 6]))),
        "planner": {"seed": draw(st.integers(0, 1000)), "time_limit": 5},
    }


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_missions())
def test_random_small_missions_end_in_a_status_and_solved_is_verified(data: dict) -> None:
    from stlctl.errors import Status
    from stlctl.geometry import covers_xy
    from stlctl.mission import load_mission
    from stlctl.optimise import simulate
    from stlctl.pipeline import solve
    from stlctl.stl.robustness import atom_signals_from_regions, robustness

    try:
        m = _quiet(lambda: load_mission(data))
    except MissionError:  # e.g. the start inside the random obstacle
        return
    try:
        res = solve(m, time_limit=2)
    except FragmentError:
        return
    assert res.seconds["total"] > 0
    assert res.status in (Status.SOLVED, Status.UNSOLVED, Status.INFEASIBLE), res.message
    assert (res.status == Status.INFEASIBLE) == (res.certificate is not None)
    json.dumps(res.report(), allow_nan=False)
    if res.status != Status.SOLVED:
        assert res.reason.value != "none" and res.message
        return
    # independent of the self-check: eq. (23), input bounds, workspace, the monitor
    X, U = res.states, res.controls
    assert np.allclose(simulate(np.asarray(m.robot.start), U, m.tau), X, atol=1e-6)
    assert np.all(U[:, 0] >= m.robot.v[0] - 1e-7) and np.all(U[:, 0] <= m.robot.v[1] + 1e-7)
    assert np.all(np.abs(U[:, 1]) <= 1 + 1e-7)
    assert covers_xy(m.workspace.geom, X[:, :2]).all()
    for o in m.obstacles:
        assert (o.signed_distance(X[:, :2]) <= 1e-9).all()
    atom = atom_signals_from_regions(m.regions, X[:, :2])
    assert robustness(m.formula, atom, len(X), m.tau) >= 0


def test_decomposition_of_many_subtasks() -> None:
    """400 sub-tasks decompose into local tasks that tile [0, K] (its cost is measured by
    ``benchmarks/bench_complexity.py``)."""
    from stlctl.decompose import decompose
    from stlctl.stl.fragment import subtasks

    subs = subtasks(parse(" & ".join(f"F[0,{i + 1}] p" for i in range(400)), tau=1.0), 1.0)
    d = decompose(subs)
    ivs = [lt.interval for lt in d.local_tasks]
    assert ivs[0][0] == 0 and ivs[-1][1] == d.K == 400
    assert all(a[1] == b[0] for a, b in itertools.pairwise(ivs))
