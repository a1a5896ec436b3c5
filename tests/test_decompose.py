"""Decomposition (§3.1, eqs. 6-18) of the paper's scenarios and of edge cases."""

from __future__ import annotations

import itertools

from stlctl.decompose import breakpoints, decompose
from stlctl.stl.fragment import subtasks
from stlctl.stl.parser import parse

REG = [f"p{i}" for i in range(1, 8)]


def dec(spec: str, tau: float = 0.1):
    return decompose(subtasks(parse(spec, regions=REG, tau=tau), tau))


def local(d):
    return [(lt["interval"], lt["subtasks"]) for lt in d.to_dict()["local_tasks"]]


def test_scenario_1_matches_section_4():
    d = dec("G[0,10] F[0,10] (p1 & p2) & (!p4 U[0,30] p3) & G[30,46] F[0,4] p5 & F[0,60] p6")
    js = d.to_dict()
    assert js["breakpoints"] == [0, 20, 30, 50, 60]
    assert js["horizon"] == 60 and js["K"] == 600
    assert local(d) == [
        ([0, 20], ["G[0,10] F[0,10] (p1 & p2)", "!p4 U[0,30] p3 on [0,20]"]),
        ([20, 30], ["!p4 U[0,30] p3 on [20,30]"]),
        ([30, 50], ["G[30,46] F[0,4] p5"]),
        ([50, 60], ["F[50,60] p6"]),
    ]
    assert [f["pieces"] for f in js["fsets"]] == [
        ["F[0,20] p6", "F[20,30] p6", "F[30,50] p6", "F[50,60] p6"],
    ]


def test_scenario_2():
    d = dec("(!p4 U[0,20] p1) & (!p5 U[20,40] p2) & F[0,60] p3")
    assert d.to_dict()["breakpoints"] == [0, 20, 40, 60]
    assert local(d) == [
        ([0, 20], ["!p4 U[0,20] p1", "!p5 U[20,40] p2 on [0,20]"]),
        ([20, 40], ["!p5 U[20,40] p2 on [20,40]"]),
        ([40, 60], ["F[40,60] p3"]),
    ]


def test_scenario_3():
    d = dec("F[0,10] G[0,5] p1 & F[0,25] p2 & F[30,40] G[0,5] p3 & F[30,50] p4")
    assert d.to_dict()["breakpoints"] == [0, 15, 25, 45, 50]
    assert local(d) == [
        ([0, 15], ["F[0,10] G[0,5] p1"]),
        ([15, 25], ["F[15,25] p2"]),
        ([25, 45], ["F[30,40] G[0,5] p3"]),
        ([45, 50], ["F[45,50] p4"]),
    ]


def test_nested_ati_interiors_are_not_breakpoints():
    # F[0,12] p2 ends inside the patrol's ATI (0, 20): 12 is no breakpoint (eq. 6)
    d = dec("G[0,10] F[0,10] p1 & F[0,12] p2 & F[0,30] p3")
    assert d.to_dict()["breakpoints"] == [0, 20, 30]
    assert local(d)[0] == ([0, 20], ["G[0,10] F[0,10] p1", "F[0,12] p2"])


def test_g_split_into_every_local_uati():
    d = dec("G[5,35] !p1 & F[0,10] p2 & F[0,20] p3")
    assert d.to_dict()["breakpoints"] == [0, 10, 20, 35]
    assert [lt[1] for lt in local(d)] == [
        ["G[5,10] !p1", "F[0,10] p2"],
        ["G[10,20] !p1", "F[10,20] p3"],
        ["G[20,35] !p1"],
    ]


def test_local_uatis_partition_the_uati():
    d = dec("F[3,7] p1 & G[2,9] p2 & F[1,4] G[0,2] p3 & G[10,12] F[0,1] p4", tau=0.5)
    bps = d.breakpoints
    assert bps[0] == 0 and bps[-1] == d.K
    assert [lt.interval for lt in d.local_tasks] == list(itertools.pairwise(bps))
    for lt in d.local_tasks:
        for s in lt.subtasks:
            assert lt.interval[0] <= s.ati[0] <= s.ati[1] <= lt.interval[1]
    assert breakpoints(d.subtasks) == bps


def test_until_is_one_subtask_split_into_g_pieces_and_the_until():
    """§2.1: φ1 U[a,b] φ2 is its own kind with ATI [0, b]; split at breakpoints, every piece is
    an until on its own ATI (φ2 in [max(a, lo), hi] or, before the last, φ1 throughout)."""
    d = dec("(!p1 U[5,25] p2) & F[0,10] p3 & F[0,25] p4")
    js = d.to_dict()
    assert js["subtasks"][0] == {
        "subtask": "!p1 U[5,25] p2",
        "kind": "U",
        "ati": [0, 25],
        "source": "!p1 U[5,25] p2",
    }
    assert js["breakpoints"] == [0, 10, 25]
    assert local(d) == [
        ([0, 10], ["!p1 U[5,25] p2 on [0,10]", "F[0,10] p3"]),
        ([10, 25], ["!p1 U[5,25] p2 on [10,25]", "F[10,25] p4"]),
    ]
    one = dec("!p1 U[0,25] p2 & F[0,25] p3")
    assert local(one) == [([0, 25], ["!p1 U[0,25] p2", "F[0,25] p3"])]
    u = one.local_tasks[0].subtasks[0]
    assert u.ati == (0, 250) and u.I2 == (0, 250) and str(u.phi1) == "!p1"
