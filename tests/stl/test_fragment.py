"""The planning fragment (eq. 4): sub-tasks, negation pushing, until, Assumption 2."""

from __future__ import annotations

import pytest

from stlctl.errors import FragmentError
from stlctl.stl.fragment import Kind, push_negation, subtasks
from stlctl.stl.parser import parse

REG = ["p1", "p2", "p3", "p4", "p5", "p6"]


def subs(spec: str, tau: float = 0.1):
    return subtasks(parse(spec, regions=REG, tau=tau), tau)


def test_four_forms_and_ati():
    s = subs("F[0,10] p1 & G[5,20] !p2 & F[0,10] G[0,5] p3 & G[30,46] F[0,4] (p4 | p5)")
    assert [x.kind for x in s] == [Kind.F, Kind.G, Kind.FG, Kind.GF]
    assert [x.ati for x in s] == [(0, 100), (50, 200), (0, 150), (300, 500)]
    assert str(s[3]) == "G[30,46] F[0,4] (p4 | p5)"
    assert str(s[1]) == "G[5,20] !p2"


def test_until_is_its_own_kind():
    s = subs("!p4 U[0,30] p3 & !p5 U[20,40] p2")
    assert [(x.kind, x.I, x.I2, x.ati) for x in s] == [
        (Kind.U, (0, 300), (0, 300), (0, 300)),
        (Kind.U, (0, 400), (200, 400), (0, 400)),  # ATI from 0: phi1 on all of [0, k*]
    ]
    assert [str(x) for x in s] == ["!p4 U[0,30] p3", "!p5 U[20,40] p2"]
    assert str(s[0].phi1) == "!p4" and str(s[0].phi) == "p3"
    assert s[0].source == "!p4 U[0,30] p3"


def test_negation_pushed_through_temporal_operators():
    s = subs("!F[0,5] p1 & !G[0,5] !p2 & !(F[0,4] G[0,2] p3)")
    assert [(x.kind, str(x)) for x in s] == [
        (Kind.G, "G[0,5] !p1"),
        (Kind.F, "F[0,5] p2"),
        (Kind.GF, "G[0,4] F[0,2] !p3"),
    ]
    f = parse("!!F[0,1] p1", regions=REG)
    assert str(push_negation(f)) == "F[0,1] p1"


def test_state_formula_in_nnf():
    s = subs("G[0,5] !(p1 & !p2)")
    assert str(s[0]) == "G[0,5] (!p1 | p2)"


@pytest.mark.parametrize(
    "spec, name",
    [
        ("F[0,5] (p1 & G[0,2] p2)", "F[0,5] (p1 & G[0,2] p2)"),
        ("F[0,5] p1 | G[0,5] p2", "F[0,5] p1 | G[0,5] p2"),
        ("F[0,5] F[0,5] p1", "F[0,5] F[0,5] p1"),
        ("(F[0,1] p1) U[0,5] p2", "F[0,1] p1 U[0,5] p2"),
        ("G[0,5] G[0,5] F[0,1] p1", "G[0,5] G[0,5] F[0,1] p1"),
    ],
)
def test_outside_fragment_names_the_subtask(spec, name):
    with pytest.raises(FragmentError, match="outside the planning fragment") as e:
        subs(f"F[0,60] p6 & {spec}" if "|" not in spec else spec)
    assert name in str(e.value)


def test_assumption_2_names_both_subtasks():
    with pytest.raises(FragmentError, match="Assumption 2") as e:
        subs("F[0,10] G[0,5] p1 & G[10,20] F[0,4] p2")
    assert "F[0,10] G[0,5] p1" in str(e.value) and "G[10,20] F[0,4] p2" in str(e.value)
    # touching ATIs are fine (interiors disjoint)
    assert len(subs("F[0,10] G[0,5] p1 & G[15,20] F[0,4] p2")) == 2


def test_false_and_true():
    with pytest.raises(FragmentError, match="never be satisfied"):
        subs("F[0,5] p1 & false")
    assert len(subs("F[0,5] p1 & true")) == 1
    with pytest.raises(FragmentError):
        subs("true")


def test_plain_state_formula_holds_at_start():
    s = subs("p1 & (p2 | p3)")
    assert [(x.kind, x.I, str(x)) for x in s] == [
        (Kind.G, (0, 0), "G[0,0] p1"),
        (Kind.G, (0, 0), "G[0,0] (p2 | p3)"),
    ]
