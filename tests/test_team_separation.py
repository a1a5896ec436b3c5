"""Separating-line rows between two robots: rows satisfied => whole segments stay apart."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stlctl.corridor import PairConstraints
from stlctl.team.check import segment_approach
from stlctl.team.separation import rows_for, separating_lines, stack, team_rows

coord = st.floats(-5, 5, allow_nan=False, allow_infinity=False)
radius = st.floats(0.0, 0.5, allow_nan=False)


def line_plan(p0: tuple[float, float], p1: tuple[float, float], K: int) -> np.ndarray:
    s = np.linspace(0.0, 1.0, K + 1)[:, None]
    return (1 - s) * np.asarray(p0) + s * np.asarray(p1)


@settings(max_examples=200, deadline=None)
@given(
    coord, coord, coord, coord, coord, coord, coord, coord,
    radius, radius, st.floats(0.0, 0.3), st.integers(1, 12),
    st.integers(0, 2**31 - 1), st.floats(0.0, 1.0),
)  # fmt: skip
def test_rows_satisfied_imply_the_closest_approach_is_at_least_the_required_distance(
    ax: float, ay: float, bx: float, by: float,
    cx: float, cy: float, dx: float, dy: float,
    ra: float, rb: float, sep: float, K: int, seed: int, share: float,
) -> None:  # fmt: skip
    plan_a = line_plan((ax, ay), (bx, by), K)
    plan_b = line_plan((cx, cy), (dx, dy), K)
    lines = separating_lines(plan_a, plan_b, ra, rb, sep, near=math.inf, share_a=share)
    assert list(lines.steps) == list(range(K))
    rows_a, rows_b = rows_for(lines, "a"), rows_for(lines, "b")
    need = ra + rb + sep
    rng = np.random.default_rng(seed)
    candidates = [(plan_a, plan_b)]
    for scale in (0.01, 0.1, 0.5):
        candidates.append(
            (
                plan_a + rng.normal(0, scale, plan_a.shape),
                plan_b + rng.normal(0, scale, plan_b.shape),
            )
        )
    for qa, qb in candidates:
        if rows_a.violation(qa) <= 0 and rows_b.violation(qb) <= 0:
            d, _ = segment_approach(qa, qb)
            assert d.min() >= need - 1e-9, (d.min(), need)


def test_parallel_plans_with_room_satisfy_their_own_rows_and_split_the_slack() -> None:
    K = 20
    a = line_plan((0, 0), (10, 0), K)
    b = line_plan((0, 1.0), (10, 1.0), K)  # side by side, 1 m apart
    lines = separating_lines(a, b, 0.2, 0.2, 0.1, near=math.inf)
    assert np.allclose(lines.normals, [[0.0, -1.0]] * K)  # from b (above) towards a
    head_on = separating_lines(a, b[::-1], 0.2, 0.2, 0.1, near=math.inf)
    assert np.allclose(head_on.normals[10], [0.0, -1.0])  # where they pass each other
    assert (
        rows_for(head_on, "a").violation(a) == 0 and rows_for(head_on, "b").violation(b[::-1]) == 0
    )
    rows_a, rows_b = rows_for(lines, "a"), rows_for(lines, "b")
    assert rows_a.violation(a) == 0 and rows_b.violation(b) == 0
    # the line is halfway: a may move up by (1 - 0.5) / 2 = 0.25, not more
    assert rows_a.violation(a + np.array([0, 0.25])) <= 1e-12
    assert rows_a.violation(a + np.array([0, 0.26])) == pytest.approx(0.01)
    # with b fixed (share_a = 1), b sits on its bound and a gets all 0.5 m
    lines = separating_lines(a, b, 0.2, 0.2, 0.1, near=math.inf, share_a=1.0)
    assert rows_for(lines, "b").violation(b) == pytest.approx(0.0, abs=1e-12)
    assert rows_for(lines, "a").violation(a + np.array([0, 0.5])) <= 1e-12
    assert rows_for(lines, "b").violation(b + np.array([0, 1e-3])) == 0  # away from a
    assert rows_for(lines, "b").violation(b - np.array([0, 1e-3])) > 0  # towards a


def test_rows_are_in_the_pair_constraints_shape() -> None:
    a = line_plan((0, 0), (4, 0), 4)
    b = line_plan((4, 0.5), (0, 0.5), 4)
    pc = rows_for(separating_lines(a, b, 0.1, 0.1, near=0.5), "a")
    assert isinstance(pc, PairConstraints)
    # only the steps where they come within 0.2 + 0.5 m get a line (they meet in step 1-2)
    assert list(pc.k) == [1, 2]
    assert list(pc.rows_k) == [1, 2, 2, 3] and list(pc.rows_pair) == [0, 0, 1, 1]
    assert pc.rows_A.shape == (4, 2) and pc.rows_b.shape == (4,)
    assert pc.labels[0] == "apart from b at step 1"
    both = stack([pc, pc])
    assert both.P == 4 and list(both.rows_pair) == [0, 0, 1, 1, 2, 2, 3, 3]
    assert stack([]).P == 0


def test_plans_that_meet_still_get_a_line() -> None:
    a = line_plan((0, 0), (2, 0), 2)
    b = line_plan((2, 0), (0, 0), 2)  # they pass through each other at the middle sample
    lines = separating_lines(a, b, 0.1, 0.1)
    assert np.all(np.isfinite(lines.normals)) and np.allclose(np.hypot(*lines.normals.T), 1)


def test_team_rows_for_prioritised_planning() -> None:
    K = 10
    plans = {
        "r1": line_plan((0, 0), (5, 0), K),
        "r2": line_plan((0, 0.8), (5, 0.8), K),
        "r3": line_plan((0, 5), (5, 5), K),
    }
    radii = {"r1": 0.2, "r2": 0.2, "r3": 0.2}
    rows = team_rows(plans, radii, 0.1, fixed={"r1"})
    assert set(rows) == {"r2", "r3"}
    assert rows["r2"].P == K  # near r1 at every step; r3 is far from both
    assert rows["r3"].P == 0
    assert rows["r2"].violation(plans["r2"]) == 0
    assert (
        rows["r2"].violation(plans["r2"] - np.array([0, 0.31])) > 0
    )  # r1 fixed: r2 keeps 0.5 away


def test_lines_at_given_steps_only() -> None:
    pa = np.c_[np.linspace(0, 4, 41), np.zeros(41)]
    pb = np.c_[np.linspace(0, 4, 41), np.full(41, 3.0)]  # 3 m apart: no line by `near`
    assert len(separating_lines(pa, pb, 0.1, 0.1, 0.05).steps) == 0
    lines = separating_lines(pa, pb, 0.1, 0.1, 0.05, steps=np.array([5, 3, 5]))
    assert lines.steps.tolist() == [3, 5]
    assert np.allclose(lines.normals, [[0.0, -1.0], [0.0, -1.0]])  # from b towards a
    with pytest.raises(ValueError, match="steps must lie"):
        separating_lines(pa, pb, 0.1, 0.1, steps=np.array([40]))


def test_conflicts_are_the_steps_where_paths_come_near_grown_by_the_window() -> None:
    from stlctl.team.separation import conflicts

    n = 30
    a = np.c_[np.linspace(0, 3, n), np.zeros(n)]
    b = np.c_[np.linspace(3, 0, n), np.full(n, 0.2)]  # cross at the middle, 0.2 m apart
    c = np.c_[np.zeros(n), np.full(n, 5.0)]  # far from both
    paths = {"a": a, "b": b, "c": c}
    dist, _ = segment_approach(a, b)
    near = set(np.flatnonzero(dist < 0.25).tolist())
    found = conflicts(paths, lambda x, y: 0.25)
    assert set(found) == {("a", "b")}
    assert set(found[("a", "b")].tolist()) == near
    grown = conflicts(paths, lambda x, y: 0.25, window=2)[("a", "b")]
    assert set(grown.tolist()) == {k + j for k in near for j in range(-2, 3) if 0 <= k + j < n - 1}
    assert conflicts(paths, lambda x, y: 0.1) == {}
