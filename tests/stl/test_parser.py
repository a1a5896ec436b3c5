"""Parser (design §2): precedence, positions, errors with carets, Assumption 1, round trips."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stlctl.errors import SpecError, SpecSyntaxError, StlctlWarning
from stlctl.stl.ast import (
    Always,
    And,
    Atom,
    Const,
    Eventually,
    Formula,
    Implies,
    Interval,
    Not,
    Or,
    Until,
)
from stlctl.stl.parser import KEYWORDS, MAX_DEPTH, parse, tokenize

p, q, r = Atom("p"), Atom("q"), Atom("r")
I010 = Interval(0.0, 10.0)


def syntax_error(text: str, **kw: object) -> SpecSyntaxError:
    with pytest.raises(SpecSyntaxError) as info:
        parse(text, **kw)  # type: ignore[arg-type]
    return info.value


# -- structure -----------------------------------------------------------------------------


def test_paper_spec_precedence() -> None:
    f = parse("G[0,10] F[0,10] (p1 & p2) & (!p4 U[0,30] p3) & F[0,60] p6")
    assert f == And(
        (
            Always(I010, Eventually(I010, And((Atom("p1"), Atom("p2"))))),
            Until(Interval(0, 30), Not(Atom("p4")), Atom("p3")),
            Eventually(Interval(0, 60), Atom("p6")),
        )
    )


def test_design_example_unary_binds_tighter_than_and() -> None:
    f = parse("G[0,10] F[0,10] (p1 & p2) & F[0,60] p6")
    assert isinstance(f, And) and len(f.children) == 2
    assert isinstance(f.children[0], Always) and isinstance(f.children[1], Eventually)


def test_or_looser_than_and_and_until_tighter() -> None:
    assert parse("p & q | r") == Or((And((p, q)), r))
    assert parse("p | q & r") == Or((p, And((q, r))))
    assert parse("p & q U[0,1] r") == And((p, Until(Interval(0, 1), q, r)))
    assert parse("!p U[0,1] q") == Until(Interval(0, 1), Not(p), q)
    assert parse("F[0,1] p U[0,2] q") == Until(Interval(0, 2), Eventually(Interval(0, 1), p), q)


def test_implication_loosest_and_right_associative() -> None:
    assert parse("p -> q") == Implies(p, q)
    assert parse("p -> q -> r") == Implies(p, Implies(q, r))
    assert parse("(p -> q) -> r") == Implies(Implies(p, q), r)
    assert parse("p | q -> q & r") == Implies(Or((p, q)), And((q, r)))
    assert parse("p & q -> r | p") == Implies(And((p, q)), Or((r, p)))
    assert parse("!p -> q") == Implies(Not(p), q)
    assert parse("!(p -> q)") == Not(Implies(p, q))
    assert parse("F[0,1] p -> G[0,2] q U[0,3] r") == Implies(
        Eventually(Interval(0, 1), p), Until(Interval(0, 3), Always(Interval(0, 2), q), r)
    )
    assert parse("p implies q implies r") == parse("p -> q -> r")
    assert parse("G[0,30] (p -> F[0,5] q)") == Always(
        Interval(0, 30), Implies(p, Eventually(Interval(0, 5), q))
    )
    assert "implies" in KEYWORDS
    from stlctl.mission import STL_KEYWORDS

    assert STL_KEYWORDS == KEYWORDS  # a region may not be called 'implies' either


def test_implication_positions_and_printing() -> None:
    text = "G[0,9] (p1 -> q) -> (r & p)"
    f = parse(text)
    assert isinstance(f, Implies) and f.pos == 0
    assert isinstance(f.left, Always) and f.left.child.pos == text.index("p1")
    assert f.right.pos == text.index("r")
    assert str(f) == "G[0,9] (p1 -> q) -> r & p"
    assert str(parse("(p -> q) -> r")) == "(p -> q) -> r"
    assert str(parse("p -> (q -> r)")) == "p -> q -> r"
    assert str(parse("(p -> q) | r")) == "(p -> q) | r"
    assert str(parse("(p -> q) & r")) == "(p -> q) & r"
    assert str(parse("(p -> q) U[0,1] r")) == "(p -> q) U[0,1] r"


def test_word_forms_equal_symbols() -> None:
    words = parse("eventually[0,5] not p and always[1,2] q or (p until[0,3] q)")
    symbols = parse("F[0,5] !p & G[1,2] q | (p U[0,3] q)")
    assert words == symbols


def test_flattening_n_ary() -> None:
    assert parse("p & q & r") == And((p, q, r))
    assert parse("(p & q) & r") == And((p, q, r))
    assert parse("p | (q | r)") == Or((p, q, r))
    assert parse("p & (q | r)") == And((p, Or((q, r))))


def test_constants_and_parentheses() -> None:
    assert parse("true") == Const(True)
    assert parse("!(false)") == Not(Const(False))
    assert parse("((p))") == p


def test_maximal_munch_identifiers_and_space_before_interval() -> None:
    assert parse("F1 & Goal & G_2 & until_x") == And(
        (Atom("F1"), Atom("Goal"), Atom("G_2"), Atom("until_x"))
    )
    assert parse("F [0,1] p") == Eventually(Interval(0, 1), p)
    assert parse("G\t[ 0 , 1 ]\np") == Always(Interval(0, 1), p)


def test_numbers_int_decimal_exponent() -> None:
    assert parse("F[.5,1e1] p") == Eventually(Interval(0.5, 10.0), p)
    assert parse("F[0.25,2.E0] p") == Eventually(Interval(0.25, 2.0), p)
    assert parse("F[3,3] p") == Eventually(Interval(3, 3), p)


def test_positions() -> None:
    text = "G[0,10] F[0,10] (p1 & p2) & (!p4 U[0,30] p3)"
    f = parse(text)
    assert isinstance(f, And)
    g, u = f.children
    assert g.pos == 0
    assert isinstance(g, Always) and g.child.pos == text.index("F")
    assert isinstance(u, Until)
    assert u.pos == text.index("!")  # inside the parentheses
    assert u.left.pos == text.index("!") and u.right.pos == text.index("p3")
    assert isinstance(u.left, Not) and u.left.child.pos == text.index("p4")


def test_keywords_reserved() -> None:
    assert {"F", "G", "U", "until", "true"} <= KEYWORDS
    assert [t.kind for t in tokenize("F Fx")] == ["kw", "ident", "eof"]


# -- errors ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "offset", "fragment"),
    [
        ("", 0, "empty spec"),
        ("   ", 0, "empty spec"),
        ("F[0,1 p", 6, "expected ']'"),
        ("F p", 2, "expected an interval [a,b] after 'F'"),
        ("eventually p", 11, "expected an interval [a,b] after 'eventually'"),
        ("p U q", 2 + 2, "expected an interval [a,b] after 'U'"),
        ("p)", 1, "unexpected ')'"),
        (")", 0, "unexpected ')'"),
        ("p @ q", 2, "unknown character '@'"),
        ("F[0,1e999] p", 4, "numbers must be finite"),
        ("F[0,inf] p", 4, "numbers must be finite"),
        ("F[5,2] p", 2, "interval lower bound 5 > upper bound 2"),
        ("F[-1,2] p", 2, "negative time bound"),
        ("G[0,-2] p", 4, "negative time bound"),
        ("p &", 3, "expected a formula after '&'"),
        ("(p & q", 6, "expected ')'"),
        ("p q", 2, "unexpected 'q'"),
        ("F[0;1] p", 3, "unknown character ';'"),
        ("F[0 1] p", 4, "expected ','"),
        ("F[a,1] p", 2, "expected a number"),
        ("p & 3", 4, "unexpected number '3'"),
        ("1e p", 0, "malformed number '1e'"),
        ("p ->", 4, "expected a formula after '->'"),
        ("-> q", 0, "unexpected '->'"),
        ("p implies", 9, "expected a formula after 'implies'"),
        ("F[0:20] p", 3, "write [0,20]"),
        ("G[1.5:2] p", 5, "write [1.5,2]"),
        ("p : q", 2, "unexpected ':'"),
        ("p - q", 2, "unexpected '-'"),
        ("U[0,1] p", 0, "unexpected 'U'"),
    ],
)
def test_syntax_errors_offset_and_message(text: str, offset: int, fragment: str) -> None:
    err = syntax_error(text)
    assert fragment in err.message
    assert err.offset == offset
    assert err.column == offset + 1
    # the message shows the spec and a caret under the offending column
    lines = str(err).splitlines()
    assert lines[-1] == "  " + " " * offset + "^"


def test_until_not_associative() -> None:
    text = "a U[0,5] b U[0,5] c"
    err = syntax_error(text)
    assert "parentheses" in err.message
    assert err.offset == text.rindex("U")
    assert parse("(a U[0,5] b) U[0,5] c") != parse("a U[0,5] (b U[0,5] c)")


def test_unknown_region_did_you_mean_with_caret() -> None:
    text = "F[0,1] goal & G[0,2] !wall"
    with pytest.raises(SpecError) as info:
        parse(text, regions=["goal", "wal1", "home"])
    err = info.value
    assert not isinstance(err, SpecSyntaxError)
    assert "unknown region 'wall'" in str(err) and "did you mean 'wal1'" in str(err)
    assert err.offset == text.index("wall")
    assert str(err).splitlines()[-1] == "  " + " " * text.index("wall") + "^"
    assert parse("F[0,1] goal", regions={"goal"}) == Eventually(Interval(0, 1), Atom("goal"))


def test_deep_nesting_refused_without_recursion_error() -> None:
    for text in ("(" * 10_000 + "p" + ")" * 10_000, "!" * 10_000 + "p", "F[0,1] " * 5000 + "p"):
        err = syntax_error(text)
        assert "nesting too deep" in err.message
    # up to the limit is fine
    ok = "(" * (MAX_DEPTH - 1) + "p" + ")" * (MAX_DEPTH - 1)
    assert parse(ok) == p


def test_long_spec_error_caret_is_windowed() -> None:
    text = "p & " * 500 + "@"
    err = syntax_error(text)
    last = str(err).splitlines()
    assert len(last[-2]) < 120 and last[-2][last[-1].index("^")] == "@"


def test_non_string_spec() -> None:
    with pytest.raises(SpecError):
        parse(3)  # type: ignore[arg-type]


# -- Assumption 1 ----------------------------------------------------------------------------


def test_tau_rounding_inwards_warns() -> None:
    with pytest.warns(StlctlWarning, match=r"\[0.05,0.29\].*rounded to \[0.1,0.2\]"):
        f = parse("F[0.05,0.29] p", tau=0.1)
    assert f == Eventually(Interval(0.1, 0.2), p)


def test_tau_multiples_are_clean_and_silent() -> None:
    f = parse("G[0.3,0.7] F[0,60] p", tau=0.1)  # 0.3/0.1 = 2.9999999999999996
    assert isinstance(f, Always) and isinstance(f.child, Eventually)
    assert f.interval == Interval(0.3, 0.7) and str(f.interval) == "[0.3,0.7]"
    assert f.child.interval == Interval(0.0, 60.0)


def test_tau_empty_interval_is_error_with_caret() -> None:
    text = "p & F[0.05,0.08] q"
    with pytest.raises(SpecError) as info:
        parse(text, tau=0.1)
    assert info.value.offset == text.index("[")
    assert "no multiple of tau" in str(info.value)


def test_bad_tau() -> None:
    with pytest.raises(SpecError):
        parse("p", tau=0.0)


# -- round trip -----------------------------------------------------------------------------

_names = st.sampled_from(["p", "q", "r1", "F1", "Goal", "under_score"])
_bound = st.sampled_from([0, 0.5, 1, 2, 2.5, 10, 60])


@st.composite
def _intervals(draw: st.DrawFn) -> Interval:
    a, b = sorted((draw(_bound), draw(_bound)))
    return Interval(float(a), float(b))


formulas: st.SearchStrategy[Formula] = st.recursive(
    st.one_of(_names.map(Atom), st.booleans().map(Const)),
    lambda sub: st.one_of(
        sub.map(Not),
        st.lists(sub, min_size=2, max_size=3).map(lambda cs: And(tuple(cs))),
        st.lists(sub, min_size=2, max_size=3).map(lambda cs: Or(tuple(cs))),
        st.builds(Eventually, _intervals(), sub),
        st.builds(Always, _intervals(), sub),
        st.builds(Until, _intervals(), sub, sub),
        st.builds(Implies, sub, sub),
    ),
    max_leaves=12,
)


def _canonical(f: Formula) -> Formula:
    """The tree the parser builds: nested And/Or flattened."""
    match f:
        case Not(child=c):
            return Not(_canonical(c))
        case And(children=cs) | Or(children=cs):
            kind = type(f)
            out: list[Formula] = []
            for c in map(_canonical, cs):
                out.extend(c.children if isinstance(c, kind) else (c,))
            return kind(tuple(out))
        case Eventually(interval=i, child=c):
            return Eventually(i, _canonical(c))
        case Always(interval=i, child=c):
            return Always(i, _canonical(c))
        case Until(interval=i, left=lhs, right=rhs):
            return Until(i, _canonical(lhs), _canonical(rhs))
        case Implies(left=lhs, right=rhs):
            return Implies(_canonical(lhs), _canonical(rhs))
    return f


@settings(max_examples=200, deadline=None)
@given(formulas)
def test_round_trip_str_parse(f: Formula) -> None:
    g = parse(str(f))
    assert g == _canonical(f)
    assert parse(str(g)) == g


def _full(f: Formula) -> str:
    """Every binary node in its own parentheses: no precedence needed to read it."""
    match f:
        case Not(child=c):
            return f"!({_full(c)})"
        case And(children=cs):
            return "(" + " & ".join(_full(c) for c in cs) + ")"
        case Or(children=cs):
            return "(" + " | ".join(_full(c) for c in cs) + ")"
        case Eventually(interval=i, child=c):
            return f"F{i} ({_full(c)})"
        case Always(interval=i, child=c):
            return f"G{i} ({_full(c)})"
        case Until(interval=i, left=lhs, right=rhs):
            return f"(({_full(lhs)}) U{i} ({_full(rhs)}))"
        case Implies(left=lhs, right=rhs):
            return f"(({_full(lhs)}) -> ({_full(rhs)}))"
    return str(f)


@settings(max_examples=200, deadline=None)
@given(formulas)
def test_precedence_minimal_parentheses_mean_the_full_ones(f: Formula) -> None:
    # str() drops every parenthesis the precedence allows; reading it back must give the tree
    # that the fully parenthesised text gives
    assert parse(str(f)) == parse(_full(f)) == _canonical(f)


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet="pqFGU!&|()[],.0123456789 -<>:@", max_size=30))
def test_garbage_only_raises_named_errors(text: str) -> None:
    try:
        f = parse(text)
    except (SpecSyntaxError, SpecError):
        return
    assert parse(str(f)) == f
