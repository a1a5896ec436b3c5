"""Strengthening to the fragment (docs/design.md, "Beyond the fragment").

The key property: on random traces, every candidate true ⇒ the spec true (the monitor of
stlctl.stl.robustness, at the period tau and at tau/2).  Traces are random ±1 atom signals,
and the same traces repaired towards satisfying the candidate (so that the premise is often
true); each test checks that the premise did hold on some traces.
"""

from __future__ import annotations

import itertools
import math
import random
from collections.abc import Callable

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stlctl.decompose import decompose
from stlctl.errors import FragmentError
from stlctl.stl.ast import Formula, atoms, horizon
from stlctl.stl.fragment import Kind, assumption_2_clash, subtasks
from stlctl.stl.parser import parse
from stlctl.stl.schedule import Unschedulable
from stlctl.stl.strengthen import Candidate, contradiction, disjoint_clash, strengthenings
from tests.stl.witness import monitor, random_trace, witness

TAU = 1.0


def cands(spec: str, n: int = 12, tau: float = TAU) -> list[Candidate]:
    return list(itertools.islice(strengthenings(parse(spec, tau=tau), tau), n))


def implication_holds(f: Formula, candidates: list[Candidate], seed: int, reps: int = 4) -> int:
    """Asserts candidate ⇒ spec on random and repaired traces; returns how often the
    candidate held."""
    rng = random.Random(seed)
    names = sorted(atoms(f) | {n for c in candidates for n in atoms(c.formula)}) or ["a"]
    h = max([horizon(f), *(horizon(c.formula) for c in candidates)])
    held = 0
    for per_step in (1, 2):
        period = TAU / per_step
        n = math.ceil(h / period) + 1 + per_step
        for cand in candidates:
            for rep in range(reps):
                sig = random_trace(names, n, rng)
                if rep:
                    witness(cand.subtasks, sig, rng, per_step)
                if monitor(cand.formula, sig, period) >= 0:
                    held += 1
                    assert monitor(f, sig, period) >= 0, (str(f), str(cand.formula), sig)
    return held


def check_candidates(spec: str, n: int = 12) -> list[Candidate]:
    f = parse(spec, tau=TAU)
    cs = cands(spec, n)
    for c in cs:
        subs = subtasks(c.formula, TAU)  # in the fragment and Assumption 2
        assert assumption_2_clash(subs) is None
        assert [str(s) for s in subs] == [str(s) for s in c.subtasks]
        assert c.description
    assert implication_holds(f, cs, seed=len(spec)) > 0
    return cs


# -- each class -------------------------------------------------------------------------------


def test_spec_in_fragment_is_first_and_exact() -> None:
    spec = "F[0,10] p & G[0,20] !q & F[0,10] G[0,5] r & G[20,30] F[0,4] p"
    first = cands(spec, 1)[0]
    assert first.exact and first.description == "the spec as written"
    assert first.formula == parse(spec, tau=TAU)
    assert [str(s) for s in first.subtasks] == [str(s) for s in subtasks(first.formula, TAU)]
    assert first.subtasks[0].source == "F[0,10] p"
    # as subtasks() plans it, negations and until included
    spec = "!F[0,5] p & (!door U[0,25] key) & !(F[0,4] G[0,2] q)"
    first, *rest = cands(spec, 5)
    assert first.exact and first.formula == parse(spec, tau=TAU)
    assert [str(s) for s in first.subtasks] == [str(s) for s in subtasks(first.formula, TAU)]
    assert not any(c.exact for c in rest)


def test_either_or_dwell_branches() -> None:
    cs = check_candidates("F[0,15] (G[0,5] t1 | G[0,5] t2)")
    assert [str(c.formula) for c in cs[:2]] == ["F[0,15] G[0,5] t1", "F[0,15] G[0,5] t2"]
    assert cs[1].description == "branch 2 of the disjunction at column 10: G[0,5] t2"
    assert not any(c.exact for c in cs)
    assert {c.subtasks[0].kind for c in cs} == {Kind.FG}


def test_disjunction_at_depth_distributes() -> None:
    cs = check_candidates("F[0,20] (F[0,5] G[0,2] a | G[1,3] b) & G[0,30] !c")
    texts = [str(c.formula) for c in cs]
    assert "F[0,25] G[0,2] a & G[0,30] !c" in texts
    assert "F[0,20] G[1,3] b & G[0,30] !c" in texts


def test_two_stays_in_one_window_follow_each_other() -> None:
    cs = check_candidates("F[0,10] G[0,5] b2 & F[0,10] G[0,5] b3")
    first = cs[0]
    assert str(first.formula) == "F[0,3] G[0,5] b2 & F[8,10] G[0,5] b3"
    assert "one after another" in first.description
    orders = {tuple(str(s.phi) for s in sorted(c.subtasks, key=lambda s: s.ati)) for c in cs}
    assert {("b2", "b3"), ("b3", "b2")} <= orders  # both orders are offered
    together = [c for c in cs if len(c.subtasks) == 1]  # and, last, both at once
    assert together and [str(r) for r in together[0].requires] == ["b2 & b3"]
    assert cs.index(together[0]) > 4
    assert all(s.source in ("F[0,10] G[0,5] b2", "F[0,10] G[0,5] b3") for s in first.subtasks)


def test_three_stays_in_one_window() -> None:
    cs = check_candidates("F[0,20] G[0,4] s1 & F[0,20] G[0,4] s2 & F[0,20] G[0,4] s3", 20)
    a, b, c = sorted(cs[0].subtasks, key=lambda s: s.ati)
    assert a.ati[1] <= b.ati[0] and b.ati[1] <= c.ati[0]
    assert all(s.I[1] > s.I[0] for s in (a, b, c))  # every stay keeps some slack
    assert len({str(x.formula) for x in cs}) == len(cs)


def test_charger_or_reach_one_soon() -> None:
    cs = check_candidates("G[0,40] ((c1 | c2) | F[0,10] (c1 | c2))")
    texts = [str(c.formula) for c in cs]
    # s | F[0,e] s is F[0,e] s: the patrol is the spec itself, nothing stronger is tried
    assert texts == ["G[0,40] F[0,10] (c1 | c2)"]
    assert "F[0,10] (c1 | c2) throughout" in cs[0].description


def test_response_with_implication() -> None:
    cs = check_candidates("G[0,30] (p -> F[0,5] q)", 20)
    texts = [str(c.formula) for c in cs]
    assert texts[:2] == ["G[0,30] !p", "G[0,30] F[0,5] q"]
    assert "G[0,15] !p & G[15,30] F[0,5] q" in texts
    assert any(t.startswith("G[0,10] !p & G[10,20] F[0,5] q & G[20,30] !p") for t in texts)


def test_response_where_the_spec_visits_p() -> None:
    cs = check_candidates("G[0,30] (p -> F[0,5] q) & F[10,20] p")
    texts = [str(c.formula) for c in cs]
    assert "G[0,30] !p & F[10,20] p" not in texts  # contradicts itself: skipped
    # q for one deadline where p's window starts or ends (a brief visit to p), then throughout
    assert texts[0] == "G[0,10] !p & G[10,15] F[0,5] q & G[15,30] !p & F[10,20] p"
    assert texts[1] == "G[0,15] !p & G[15,20] F[0,5] q & G[20,30] !p & F[10,20] p"
    assert texts[2] == "G[0,30] F[0,5] q & F[10,20] p"
    # q is patrolled only while p may be visited
    assert texts[3] == "G[0,10] !p & G[10,20] F[0,5] q & G[20,30] !p & F[10,20] p"


def test_two_patrols_over_one_window() -> None:
    cs = check_candidates("G[5,45] F[0,12] west & G[5,45] F[0,12] east", 6)
    first = cs[0]
    assert all(s.kind == Kind.F for s in first.subtasks)
    west = sorted(s.I for s in first.subtasks if str(s.phi) == "west")
    east = sorted(s.I for s in first.subtasks if str(s.phi) == "east")
    assert west and east and west[0] != east[0]  # interleaved, not side by side
    assert "unrolled" in first.description
    assert any(
        sum(s.kind == Kind.GF for s in c.subtasks) == 1
        for c in cands("G[5,45] F[0,12] west & G[5,45] F[0,12] east", 60)
    )  # later: one patrol kept, the other unrolled


def test_stay_inside_a_patrol_window() -> None:
    cs = check_candidates("G[0,40] F[0,10] p & F[5,30] G[0,4] s")
    first = cs[0]
    stay = next(s for s in first.subtasks if s.kind == Kind.FG)
    visits = sorted(s.I for s in first.subtasks if s.kind == Kind.F)
    assert visits and stay.ati[0] >= 5
    # visits scheduled around the stay, none inside it
    assert all(hi <= stay.ati[0] or lo >= stay.ati[1] for lo, hi in visits)


def test_stay_longer_than_patrol_period_needs_the_intersection() -> None:
    cs = cands("G[0,40] F[0,4] p & F[5,30] G[0,6] s")
    assert cs and all(c.requires for c in cs)
    assert "s & p" in [str(r) for r in cs[0].requires]
    assert implication_holds(parse("G[0,40] F[0,4] p & F[5,30] G[0,6] s"), cs, 3) > 0


def test_until_kept_at_time_zero_and_negation_pushed() -> None:
    first = cands("(!door U[0,25] key) & F[0,25] goal", 1)[0]
    assert first.exact
    cs = check_candidates("!F[0,3] (a -> G[0,2] b)")
    assert str(cs[0].formula) == "G[0,3] a & G[0,3] F[0,2] !b"


def test_plain_implication_top_level() -> None:
    cs = check_candidates("F[0,5] p -> F[0,10] q")
    assert [str(c.formula) for c in cs[:2]] == ["G[0,5] !p", "F[0,10] q"]


def test_no_known_strengthening_names_the_subformula() -> None:
    with pytest.raises(FragmentError) as e:
        cands("F[0,10] p & G[0,5] F[0,3] (a & F[0,1] b)")
    msg = str(e.value)
    assert "'F[0,3] (a & F[0,1] b)' (column 20)" in msg and "no known strengthening" in msg
    with pytest.raises(FragmentError, match=r"negated until.*|release"):
        cands("!(a U[0,3] b)")
    with pytest.raises(FragmentError, match="until between temporal formulas"):
        cands("F[0,1] a U[0,3] b")


def test_contradictions_are_skipped_but_not_the_spec_itself() -> None:
    assert cands("G[0,10] !p & F[0,5] p", 2)[0].exact  # the planner says infeasible, not us
    for c in cands("G[0,10] (p -> F[0,5] q) & F[2,4] p", 30):
        assert contradiction(c.subtasks) is None
    with pytest.raises(Unschedulable):
        cands("F[0,5] (p & !p & G[0,1] q) & G[0,10] !q")


def _apart_meets(*pairs: tuple[str, str]) -> Callable[[Formula], bool]:
    """``meets`` of a map where the named pairs of regions do not meet (all else does)."""
    apart = {frozenset(p) for p in pairs}

    def meets(phi: Formula) -> bool:
        names = sorted(atoms(phi))
        return not any(frozenset(p) in apart for p in itertools.combinations(names, 2))

    return meets


def test_disjoint_clash_needs_regions_apart_over_the_whole_window() -> None:
    meets = _apart_meets(("c", "o"), ("c", "d"))

    def clash(spec: str) -> str | None:
        return disjoint_clash(subtasks(parse(spec, tau=TAU), TAU), meets)

    assert clash("G[0,30] c & F[0,30] o") is not None  # always in the charger, visit o
    assert clash("G[0,10] c & G[10,30] c & F[0,30] o") is not None  # two G cover the window
    assert clash("G[0,10] c & G[12,30] c & F[0,30] o") is None  # o in (10, 12)
    assert clash("G[0,20] c & F[0,30] o") is None
    assert clash("G[0,30] c & F[0,30] q") is None  # q meets c
    assert clash("G[0,5] c & G[5,9] d") is not None  # both at t = 5
    assert clash("G[0,5] c & G[6,9] d") is None
    assert clash("G[0,30] c & G[0,20] F[0,5] o") is not None  # the patrol's first visit
    assert clash("G[0,16] c & G[10,30] F[0,5] o") is not None  # its first visit, [10,15]
    assert clash("G[14,21] c & G[10,30] F[0,5] o") is not None  # a later one, [15,20]
    assert clash("G[0,14] c & G[10,30] F[0,5] o") is None
    assert clash("G[0,9] c & G[10,30] F[0,5] o") is None
    assert clash("G[0,30] c & F[0,30] G[0,2] o") is not None  # a stay


def test_candidates_whose_regions_clash_on_the_map_are_dropped() -> None:
    spec = "G[0,30] (c | F[0,10] d) & F[0,30] o"  # (c | F c would be the patrol alone)
    plain = cands(spec, 6)
    assert any("G[0,30] c" in [str(s) for s in c.subtasks] for c in plain)
    meets = _apart_meets(("c", "o"))
    got = list(itertools.islice(strengthenings(parse(spec, tau=TAU), TAU, meets=meets), 6))
    assert got and all(disjoint_clash(c.subtasks, meets) is None for c in got)
    assert not any("G[0,30] c" in [str(s) for s in c.subtasks] for c in got)
    # the same through ``prefer.meets``, as the pipeline's TravelOrder gives it
    order = type("Order", (), {"__call__": lambda self, parts: 0.0, "meets": staticmethod(meets)})
    via = list(itertools.islice(strengthenings(parse(spec, tau=TAU), TAU, order()), 6))
    assert [c.formula for c in via] == [c.formula for c in got]


# -- the key property ------------------------------------------------------------------------

_TEMPLATES = (
    "F[0,{w}] (G[0,{d}] a | G[0,{e}] b)",
    "F[0,{w}] G[0,{d}] a & F[0,{w}] G[0,{e}] b",
    "F[0,{w}] G[0,{d}] a & F[{s},{w}] G[0,{e}] b & F[0,{w}] G[0,{d}] c",
    "G[0,{w}] ((a | b) | F[0,{e}] (a | b))",
    "G[{s},{w}] (a -> F[0,{e}] b)",
    "G[{s},{w}] F[0,{e}] a & G[{s},{w}] F[0,{e}] b",
    "G[0,{w}] F[0,{e}] a & F[{s},{w}] G[0,{d}] b",
    "G[0,{w}] F[{s},{e2}] a & F[0,{w}] G[0,{d}] b & G[0,{w}] !c",
    "F[0,{w}] (a & G[0,{d}] b) | G[0,{e}] c",
    "!F[0,{w}] (a -> G[0,{d}] b)",
    "G[0,{w}] (a U[0,{e}] b)",
    "G[0,{w}] F[0,{e}] G[0,{d}] a & F[0,{s}] b",
    "F[0,{w}] F[0,{e}] a -> G[{s},{w}] (b | F[0,{d}] c)",
    "G[0,{w}] (a | F[0,{e}] b | G[0,{d}] c)",
)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.sampled_from(_TEMPLATES),
    st.integers(1, 20),
    st.integers(0, 6),
    st.integers(0, 8),
    st.integers(0, 8),
    st.integers(0, 2**16),
)
def test_every_candidate_implies_the_spec(
    template: str, w: int, d: int, e: int, s: int, seed: int
) -> None:
    spec = template.format(w=w + s, d=d, e=e, s=s, e2=e + s)
    f = parse(spec, tau=TAU)
    try:
        cs = list(itertools.islice(strengthenings(f, TAU), 10))
    except Unschedulable:
        return
    for c in cs:
        assert assumption_2_clash(subtasks(c.formula, TAU)) is None
        d = decompose(c.subtasks)  # what the planner runs next (eqs. 6-18)
        assert d.breakpoints[-1] == round(horizon(c.formula) / TAU)
    implication_holds(f, cs, seed, reps=3)


def _random_formulas() -> st.SearchStrategy[str]:
    iv = st.tuples(st.integers(0, 6), st.integers(0, 6)).map(lambda t: f"[{min(t)},{max(t)}]")
    leaf = st.sampled_from(["a", "b", "c", "!a", "true"])

    def grow(sub: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
        return st.one_of(
            st.tuples(iv, sub).map(lambda t: f"F{t[0]} ({t[1]})"),
            st.tuples(iv, sub).map(lambda t: f"G{t[0]} ({t[1]})"),
            st.tuples(sub, sub).map(lambda t: f"({t[0]}) & ({t[1]})"),
            st.tuples(sub, sub).map(lambda t: f"({t[0]}) | ({t[1]})"),
            st.tuples(sub, sub).map(lambda t: f"({t[0]}) -> ({t[1]})"),
            sub.map(lambda x: f"!({x})"),
        )

    return st.recursive(leaf, grow, max_leaves=6)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_random_formulas(), st.integers(0, 2**16))
def test_random_formulas_candidates_imply_the_spec(spec: str, seed: int) -> None:
    f = parse(spec, tau=TAU)
    try:
        cs = list(itertools.islice(strengthenings(f, TAU), 6))
    except (FragmentError, Unschedulable) as exc:
        assert str(exc)
        return
    implication_holds(f, cs, seed, reps=3)


def test_eventually_branches_of_one_window_merge_into_a_union() -> None:
    """``F_I a | F_I b`` is ``F_I (a | b)`` (an equivalence): one candidate whose tour picks
    the piece, not one candidate per combination of branches (stlpy's multitarget)."""
    spec = "(F[0,25] a | F[0,25] b) & (F[0,25] c | F[0,25] d | F[0,9] e)"
    cs = check_candidates(spec, 4)
    first = cs[0]
    assert str(first.formula) == "F[0,25] (a | b) & (F[0,25] (c | d) | F[0,9] e)" or any(
        str(s) == "F[0,25] (a | b)" for s in first.subtasks
    )
    assert [str(s) for s in first.subtasks][:1] == ["F[0,25] (a | b)"]
    assert any("F[0,25] (c | d)" in str(c.formula) for c in cs)
    assert any("F[0,9] e" in str(c.formula) for c in cs)
    nested = check_candidates("F[0,5] (F[0,10] a | F[0,10] b)", 2)
    assert str(nested[0].formula) == "F[0,15] (a | b)"
