"""Scheduling instead of Assumption 2: orders, splits, visit chains, and soundness."""

from __future__ import annotations

import itertools
import random

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stlctl.stl.ast import atoms, horizon
from stlctl.stl.fragment import Kind, assumption_2_clash, conjuncts
from stlctl.stl.parser import parse
from stlctl.stl.schedule import Lazy, by_rank, chain, diagonal, schedules
from tests.stl.witness import monitor, random_trace, witness

TAU = 1.0


def scheds(spec: str, n: int = 10, tau: float = TAU):
    f = parse(spec, tau=tau)
    return list(itertools.islice(schedules(conjuncts(f), tau), n))


def test_lazy_products_cheapest_first() -> None:
    got = list(diagonal([Lazy("ab"), Lazy("xyz")]))
    assert got == [
        ("a", "x"),
        ("a", "y"),
        ("b", "x"),
        ("a", "z"),
        ("b", "y"),
        ("b", "z"),
    ]
    assert list(diagonal([])) == [()]
    assert list(diagonal([Lazy(""), Lazy("x")])) == []
    assert list(by_rank([Lazy("ab"), Lazy(""), Lazy("xyz")])) == ["a", "b", "x", "y", "z"]
    # lazy: an infinite group is fine as long as one asks for a finite prefix
    first = list(
        itertools.islice(by_rank(Lazy(Lazy(itertools.count(10 * g)) for g in itertools.count())), 6)
    )
    assert first == [0, 1, 10, 2, 11, 20]


def test_no_overlap_is_the_spec_itself() -> None:
    (only,) = scheds("F[0,10] G[0,5] p1 & G[15,20] F[0,4] p2 & F[0,30] p3", 5)
    assert only.exact and only.description == ""
    assert [str(c) for c in only.conjuncts] == [
        "F[0,10] G[0,5] p1",
        "G[15,20] F[0,4] p2",
        "F[0,30] p3",
    ]


def test_two_stays_split_the_window() -> None:
    first, second = scheds("F[0,10] G[0,5] b2 & F[0,10] G[0,5] b3", 2)
    assert [str(c) for c in first.conjuncts] == ["F[0,2.5] G[0,5] b2", "F[7.5,10] G[0,5] b3"] or [
        str(c) for c in first.conjuncts
    ] == ["F[0,3] G[0,5] b2", "F[8,10] G[0,5] b3"]
    subs = first.subtasks()
    assert assumption_2_clash(subs) is None
    assert [s.source for s in subs] == ["F[0,10] G[0,5] b2", "F[0,10] G[0,5] b3"]
    assert second.conjuncts != first.conjuncts


def test_three_stays_every_one_keeps_slack() -> None:
    first = scheds("F[0,20] G[0,4] s1 & F[0,20] G[0,4] s2 & F[0,20] G[0,4] s3", 1)[0]
    subs = sorted(first.subtasks(), key=lambda s: s.ati)
    assert [s.I[1] - s.I[0] for s in subs] == [4, 4, 4]  # slack 12 shared evenly
    assert subs[0].ati[1] <= subs[1].ati[0] and subs[1].ati[1] <= subs[2].ati[0]


def test_stays_that_cannot_follow_each_other_need_the_intersection() -> None:
    all_ = scheds("F[0,4] G[0,8] a & F[0,4] G[0,8] b", 50)
    assert all_ and all(s.requires for s in all_)
    assert str(all_[0].formula) == "F[0,4] G[0,8] (a & b)"


def test_patrol_with_zero_period_is_an_always() -> None:
    s = scheds("G[0,10] F[0,0] a & G[0,10] F[0,3] b", 10)
    assert "G[0,10] a" in [str(c) for c in s[0].conjuncts]
    # a stay cannot leave a zero-period patrol: it goes after it, or is "in both at once"
    found = scheds("G[0,10] F[0,0] a & F[0,10] G[0,3] b", 10)
    assert str(found[0].formula) == "G[0,10] F[0,0] a & F[10,10] G[0,3] b"
    assert str(found[1].formula) == "G[0,10] a & F[10,10] G[0,3] b"
    inside = scheds("G[0,20] F[0,0] a & F[0,10] G[0,3] b", 10)
    assert inside and all([str(r) for r in x.requires] == ["b & a"] for x in inside)


def test_patrol_kept_as_block_when_the_stay_fits_beside_it() -> None:
    first = scheds("G[0,10] F[0,2] a & F[0,20] G[0,3] b", 1)[0]
    assert str(first.conjuncts[0]) == "G[0,10] F[0,2] a"
    assert "kept" in first.description


@settings(max_examples=300, deadline=None)
@given(
    st.integers(0, 10),
    st.integers(0, 20),
    st.integers(1, 8),
    st.data(),
)
def test_chain_covers_the_patrol(A: int, span: int, E: int, data: st.DataObject) -> None:
    B = A + span
    W = data.draw(st.integers(0, E - 1))
    S = E - W
    offset = data.draw(st.integers(0, S))
    holes = []
    if data.draw(st.booleans()):
        h1 = data.draw(st.integers(A, B + E))
        holes.append((h1, h1 + data.draw(st.integers(0, E))))
    wins = chain(A, B, E, W, offset, holes)
    if wins is None:
        assert holes and holes[0][1] - holes[0][0] + W > S  # only a long hole stops it
        return
    for lo, hi in wins:
        assert hi - lo == W and lo >= A and hi <= B + E
        assert all(not (lo < h2 and hi > h1) for h1, h2 in holes)
    for t2 in range(2 * A, 2 * B + 1):  # every half step: continuous-time coverage
        t = t2 / 2
        assert any(t <= lo and hi <= t + E for lo, hi in wins), (t, wins)


# -- soundness on random clusters of nested sub-tasks ----------------------------------------


@st.composite
def nested_specs(draw: st.DrawFn) -> str:
    parts = []
    for name in draw(st.lists(st.sampled_from("abcd"), min_size=2, max_size=4)):
        a = draw(st.integers(0, 8))
        b = a + draw(st.integers(0, 10))
        d = draw(st.integers(0, 5))
        c = draw(st.integers(0, 2))
        if draw(st.booleans()):
            parts.append(f"F[{a},{b}] G[{c},{c + d}] {name}")
        else:
            parts.append(f"G[{a},{b}] F[{c},{c + d}] {name}")
    for name in draw(st.lists(st.sampled_from("pq"), max_size=3)):  # free visits to spread
        a = draw(st.integers(0, 6))
        parts.append(f"F[{a},{a + draw(st.integers(0, 24))}] {name}")
    return " & ".join(parts)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(nested_specs(), st.integers(0, 2**16))
def test_schedules_satisfy_assumption_2_and_imply_the_spec(spec: str, seed: int) -> None:
    f = parse(spec, tau=TAU)
    rng = random.Random(seed)
    found = scheds(spec, 8)
    assert found
    if assumption_2_clash([s for c in conjuncts(f) for s in _subs(c)]) is None:
        assert found[0].exact
    names = sorted(atoms(f))
    for sch in found:
        subs = sch.subtasks()  # asserts Assumption 2
        assert assumption_2_clash(subs) is None
        h = max(horizon(f), horizon(sch.formula))
        for per_step in (1, 2):
            n = int(h * per_step) + 1 + per_step
            for rep in range(3):
                sig = random_trace(names, n, rng)
                if rep:
                    witness(subs, sig, rng, per_step)
                if monitor(sch.formula, sig, TAU / per_step) >= 0:
                    assert monitor(f, sig, TAU / per_step) >= 0, (spec, str(sch.formula))


def _subs(c):
    from stlctl.stl.fragment import subtasks

    return subtasks(c, TAU)


def test_free_visits_spread_over_the_patrols_cycle() -> None:
    """Two patrols of one period and four visits in one window: a long shared cycle first, each
    visit in its own quarter of the window (in the spec's order), the patrols as visit chains."""
    spec = (
        "G[0,30] F[0,10] c & G[0,30] F[0,10] t & F[0,30] o1 & F[0,30] o2 & F[0,30] o3 & F[0,30] o4"
    )
    first = scheds(spec, 1)[0]
    assert "9 s cycle" in first.description and "free visits spread" in first.description
    text = [str(c) for c in first.conjuncts]
    assert [t for t in text if " o" in t] == [
        "F[0,8] o1",
        "F[8,15] o2",
        "F[15,23] o3",
        "F[23,30] o4",
    ]  # fmt: skip (tau = 1 s: the cuts round to steps)
    assert {s.kind for s in first.subtasks()} == {Kind.F}
    # a visit window shorter than two cycles is left as it is
    short = scheds("G[0,30] F[0,10] c & G[0,30] F[0,10] t & F[0,9] o1 & F[0,9] o2", 3)
    assert all("free visits spread" not in s.description for s in short)


def test_spread_visits_go_in_the_order_given() -> None:
    """An ``order`` (the caller's geometry) decides which visit gets which piece; each visit
    still lies in its own window's piece, so the schedule implies the spec whatever it says."""
    spec = (
        "G[0,30] F[0,10] c & G[0,30] F[0,10] t & F[0,30] o1 & F[0,30] o2 & F[0,30] o3 & F[0,30] o4"
    )
    asked: list[tuple[list[str], float]] = []

    def order(phis, since):  # type: ignore[no-untyped-def]
        asked.append(([str(p) for p in phis], since))
        return [1, 0, 3, 2]

    f = parse(spec, tau=TAU)
    first = next(iter(schedules(conjuncts(f), TAU, order=order)))
    assert asked[0] == (["o1", "o2", "o3", "o4"], 0.0)  # the visits, in spec order, and a
    text = [str(c) for c in first.conjuncts]
    assert [t for t in text if " o" in t] == [
        "F[8,15] o1",
        "F[0,8] o2",
        "F[23,30] o3",
        "F[15,23] o4",
    ]  # fmt: skip (conjuncts stay in spec order; the pieces follow the order given)
    assert {s.kind for s in first.subtasks()} == {Kind.F}


def test_kinds_after_unrolling_are_visits() -> None:
    first = scheds("G[5,45] F[0,12] west & G[5,45] F[0,12] east", 1)[0]
    assert {s.kind for s in first.subtasks()} == {Kind.F}


def test_a_patrol_one_visit_serves_gets_its_widest_window() -> None:
    """G[9,10] F[0,9] a: any visit in [10, 18] serves every t of [9, 10], so the one visit
    has that whole window, not a share of the period (seed 413 of the random missions beyond
    the fragment gave up with F[10.35,15.15] and solves with F[10.35,18.6])."""
    s = scheds("G[9,10] F[0,9] a & G[0,30] F[0,2] b", 3)
    assert str(s[0].conjuncts[0]) == "F[10,18] a"
    assert all("F[10,18] a" in str(x.formula) for x in s[:2])
