"""Splitting a team spec: own sub-tasks, allocations (cost, alternatives), joint tasks."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from stlctl.errors import FragmentError
from stlctl.stl.fragment import subtasks
from stlctl.stl.parser import parse
from stlctl.stl.robustness import atom_signals_from_regions, robustness
from stlctl.team.assign import SLACK_FRACTIONS, Assignment, assign, conjoin
from stlctl.team.check import team_atoms
from stlctl.team.mission import TeamMission, load_any, load_team_mission

ROOT = Path(__file__).resolve().parents[1]
TEAMS = sorted((ROOT / "missions" / "teams").glob("*.yaml"))


def mission(spec: str, starts: dict[str, list[float]] | None = None) -> TeamMission:
    starts = starts or {"r1": [1, 1, 0], "r2": [19, 1, 0], "r3": [10, 9, 0]}
    return load_team_mission(
        {
            "workspace": {"box": [0, 0, 20, 10]},
            "tau": 0.5,
            "robots": {r: {"start": s, "v": [-1, 1], "omega": [-1, 1]} for r, s in starts.items()},
            "regions": {
                "w": {"box": [1, 4, 3, 6]},  # near r1
                "e": {"box": [17, 4, 19, 6]},  # near r2
                "n": {"box": [9, 7, 11, 8]},  # near r3
                "hall": {"box": [9, 2, 11, 4]},
                "h": {"box": [5, 0, 6, 10]},
            },
            "spec": spec,
        }
    )


def test_one_robot_sub_tasks_belong_to_that_robot_with_bare_names() -> None:
    a = assign(mission("F[0,10] r1.w & G[0,20] !r2.h & (r3.n U[0,9] r3.hall) & F[0,5] r1.w"))
    assert a.own == {
        "r1": ("F[0,10] w", "F[0,5] w"),
        "r2": ("G[0,20] !h",),
        "r3": ("n U[0,9] hall",),
    }
    assert a.formulas() == {
        "r1": "F[0,10] w & F[0,5] w",
        "r2": "G[0,20] !h",
        "r3": "n U[0,9] hall",
    }
    assert not a.allocations and not a.joints


def test_allocation_picks_the_nearest_robot_and_orders_the_rest() -> None:
    a = assign(mission("F[0,30] (r1.e | r2.e | r3.e)"))
    (alloc,) = a.allocations
    assert [o.robot for o in alloc.options] == ["r2", "r3", "r1"]
    assert alloc.options[0].cost == pytest.approx(3.0)  # (19, 1) -> e at (19, 4), v_max 1
    assert alloc.options[1].cost == pytest.approx(np.hypot(7, 3))
    assert a.formulas() == {"r1": "true", "r2": "F[0,30] e", "r3": "true"}
    assert a.allocated() == {"F[0,30] (r1.e | r2.e | r3.e)": "r2"}
    b = a.next_option(0)
    assert b is not None and b.formulas()["r3"] == "F[0,30] e" and b.formulas()["r2"] == "true"
    c = b.next_option(0)
    assert c is not None and c.formulas()["r1"] == "F[0,30] e"
    assert c.next_option(0) is None


def test_allocation_puts_robots_that_cannot_make_the_deadline_last() -> None:
    # r1 is 3 m from w, r2 is ~16.3 m away: with a 10 s window only r1 can make it
    a = assign(mission("F[0,10] (r2.w | r1.w)"))
    opts = a.allocations[0].options
    assert [(o.robot, o.reachable) for o in opts] == [("r1", True), ("r2", False)]
    # nobody reachable: still ordered, by arrival
    a = assign(mission("F[0,1] (r2.w | r1.w)"))
    assert [(o.robot, o.reachable) for o in a.allocations[0].options] == [
        ("r1", False),
        ("r2", False),
    ]


def test_allocation_starts_from_where_the_robot_last_is_and_spreads_the_work() -> None:
    # r1 starts next to w, but its own task sends it east first; from e it is 14 m back to
    # w, so r3 (7.6 m from its start) arrives first and gets the job.
    a = assign(mission("F[0,20] r1.e & F[20,60] (r1.w | r3.w)"))
    opts = a.allocations[0].options
    assert opts[0].robot == "r3", opts
    assert opts[1].cost == pytest.approx(14.0)  # r1 from the point of e nearest its start
    # several jobs by one deadline are spread by arrival time, not all to the nearest robot
    spec = " & ".join(f"F[0,60] (r1.{p} | r2.{p})" for p in ("w", "hall", "n"))
    a = assign(mission(spec, {"r1": [1, 1, 0], "r2": [12, 1, 0]}))
    assert set(a.allocated().values()) == {"r1", "r2"}


def test_allocation_with_branches_of_several_atoms_per_robot() -> None:
    a = assign(mission("F[0,30] (r1.w | r1.hall | (r2.e & !r2.h))"))
    forms = {o.robot: o.formula for o in a.allocations[0].options}
    assert forms == {"r1": "F[0,30] (w | hall)", "r2": "F[0,30] (e & !h)"}


def test_always_across_robots_is_split_exactly() -> None:
    a = assign(mission("G[0,40] !(r1.h | r2.h | r3.h)"))
    assert a.own == {"r1": ("G[0,40] !h",), "r2": ("G[0,40] !h",), "r3": ("G[0,40] !h",)}
    assert not a.joints and not a.allocations


def test_joint_task_fixes_one_common_time_in_the_window() -> None:
    m = mission("F[0,30] (r1.hall & r2.hall)")
    a = assign(m)
    (j,) = a.joints
    assert j.robots == ("r1", "r2") and j.window == (0.0, 30.0) and j.hold == (0.0, 0.0)
    # r2 is sqrt(8^2 + 1^2) = 8.06 m from hall, r1 8.06 m too: earliest 8.06 s
    earliest = np.hypot(8, 1)
    assert j.times[0] == pytest.approx(np.ceil((earliest + 0.5 * (30 - earliest)) / 0.5) * 0.5)
    assert all(earliest - 1e-9 <= t <= 30 for t in j.times)
    assert len(j.times) == len(set(j.times)) == len(SLACK_FRACTIONS)
    t0 = j.times[0]
    want = f"G[{t0:g},{t0:g}] hall"
    assert a.formulas() == {"r1": want, "r2": want, "r3": "true"}
    assert a.common_times() == {"F[0,30] (r1.hall & r2.hall)": t0}
    b = a.next_time(0)
    assert b is not None and b.common_times()[j.source] == j.times[1]
    _witness_satisfies_team(m, a)


def test_reach_and_stay_together_holds_the_stay_after_the_common_time() -> None:
    m = mission("F[10,30] G[0,4] (r1.hall & r2.hall & r3.n)")
    a = assign(m)
    (j,) = a.joints
    t0 = j.times[0]
    assert 10 <= t0 <= 30
    assert a.formulas()["r3"] == f"G[{t0:g},{t0 + 4:g}] n"
    _witness_satisfies_team(m, a)
    for b in _all_times(a):
        _witness_satisfies_team(m, b)


def _all_times(a: Assignment) -> list[Assignment]:
    out = []
    b: Assignment | None = a
    while b is not None:
        out.append(b)
        b = b.next_time(0)
    return out


def _witness_satisfies_team(m: TeamMission, a: Assignment) -> None:
    """Robots that meet exactly their one-robot formulas (teleporting into each region at the
    times the G sub-tasks ask) satisfy the team formula: the strengthening is sound here."""
    n = m.K + 1
    tau = m.tau
    pos: dict[str, np.ndarray] = {}
    for r in m.names:
        p = np.tile(np.asarray(m.robots[r].start[:2]), (n, 1))
        for s in (
            subtasks(parse(a.formulas()[r], tau=tau), tau) if a.formulas()[r] != "true" else []
        ):
            centre = np.asarray(_centre(m, s.phi))
            lo, hi = s.ati
            p[lo : hi + 1] = centre
        pos[r] = p
        one = m.robot_mission(r, a.formulas()[r])
        assert robustness(one.formula, atom_signals_from_regions(one.regions, p), n, tau) >= 0
    rho = robustness(m.formula, team_atoms(m.regions, pos), n, tau)
    assert rho >= 0, (a.formulas(), rho)


def _centre(m: TeamMission, phi: Any) -> tuple[float, float]:
    from stlctl.regions import region_of

    g = region_of(phi, m.regions, m.workspace.geom)
    q = g.representative_point()
    return (q.x, q.y)


@pytest.mark.parametrize(
    ("spec", "pattern"),
    [
        ("F[0,20] ((r1.hall & r2.hall) | r3.n)", "mixes robots inside one branch"),
        ("(r1.w | r2.w) U[0,10] r2.e", "not a conjunction of one part per robot"),
        ("r1.w U[0,10] (r2.e | r3.n)", "not a conjunction of one part per robot"),
        ("F[0,10] (r1.w | r2.e) | F[0,10] r3.n", "must be in the planning fragment"),
        ("F[0,10] true", "names no robot"),
    ],
)
def test_unsupported_cross_robot_forms_are_refused_naming_the_sub_task(
    spec: str, pattern: str
) -> None:
    with pytest.raises(FragmentError, match=pattern) as err:
        assign(mission(spec))
    assert "sub-task" in str(err.value)


def test_conjoin_parenthesises_only_where_needed() -> None:
    assert conjoin([]) == "true"
    assert conjoin(["F[0,1] a", "a | b", "c U[0,2] d"]) == "F[0,1] a & (a | b) & c U[0,2] d"


@pytest.mark.parametrize("path", TEAMS, ids=lambda p: p.stem)
def test_team_missions_decompose_and_each_robot_formula_is_plannable(path: Path) -> None:
    m = load_any(path)
    assert isinstance(m, TeamMission)
    a = assign(m)
    print(f"\n{path.name}:\n" + json.dumps(a.to_dict(), indent=2))
    for r, spec in a.formulas().items():
        one = m.robot_mission(r, spec)
        try:
            subtasks(one.formula, one.tau)  # in the fragment, Assumption 2 holds per robot
        except FragmentError:  # else the robot's planner schedules it (mastl-loop-8)
            from stlctl.stl.strengthen import strengthenings

            assert next(iter(strengthenings(one.formula, one.tau)), None) is not None, spec
    if path.stem == "cover-sites-3":
        assert len(a.allocations) == 5
        assert a.allocated() and set(a.allocated().values()) == {"r1", "r2", "r3"}
        assert all(a.allocations[i].options[0].reachable for i in range(5))
    if path.stem == "patrol-meet":
        (j,) = a.joints
        assert j.reachable and j.robots == ("r1", "r2")


# ------------------------------------------------------------------ soundness (property)


ROBOTS = ("r1", "r2", "r3")
PLACES = ("w", "e", "n", "hall")  # disjoint boxes of mission(); h is to be avoided
PARK = (14.0, 9.5)  # in no region


@st.composite
def _window(draw: st.DrawFn) -> tuple[int, int]:
    a = draw(st.integers(0, 12))
    return a, a + draw(st.integers(0, 8))


@st.composite
def _team_subtask(draw: st.DrawFn) -> str:
    kind = draw(st.sampled_from(["own", "alloc", "joint", "joint_fg", "avoid"]))
    a, b = draw(_window())
    rs = draw(st.lists(st.sampled_from(ROBOTS), min_size=2, max_size=3, unique=True))
    p = draw(st.sampled_from(PLACES))
    if kind == "own":
        return f"F[{a},{b}] {rs[0]}.{p}"
    if kind == "alloc":
        return f"F[{a},{b}] (" + " | ".join(f"{r}.{p}" for r in rs) + ")"
    if kind == "avoid":
        return f"G[{a},{b}] !(" + " | ".join(f"{r}.h" for r in rs) + ")"
    ps = [draw(st.sampled_from(PLACES)) for _ in rs]
    both = " & ".join(f"{r}.{q}" for r, q in zip(rs, ps, strict=True))
    if kind == "joint":
        return f"F[{a},{b}] ({both})"
    return f"F[{a},{b}] G[0,{draw(st.integers(0, 3))}] ({both})"


def _witness(m: TeamMission, formulas: dict[str, str]) -> dict[str, np.ndarray] | None:
    """Positions meeting each robot's one-robot formula by teleporting: a G sub-task claims
    its whole window, an F sub-task the earliest free step; ``None`` when claims clash."""
    n = m.K + 1
    out: dict[str, np.ndarray] = {}
    for r, spec in formulas.items():
        claim: dict[int, str] = {}
        subs = subtasks(parse(spec, tau=m.tau), m.tau) if spec != "true" else []
        positive = [s for s in subs if not str(s.phi).startswith("!")]
        for s in sorted(positive, key=lambda s: (s.kind.value != "G", s.ati)):
            label = str(s.phi)
            lo, hi = s.ati
            if s.kind.value == "G":
                if any(claim.get(k, label) != label for k in range(lo, hi + 1)):
                    return None
                claim.update({k: label for k in range(lo, hi + 1)})
            else:
                free = [k for k in range(lo, hi + 1) if claim.get(k, label) == label]
                if not free:
                    return None
                claim[free[0]] = label
        p = np.tile(np.asarray(PARK), (n, 1))
        for k, label in claim.items():
            p[k] = _centre(m, parse(label))
        out[r] = p
    return out


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(st.lists(_team_subtask(), min_size=1, max_size=5))
def test_robots_meeting_their_split_formulas_meet_the_team_formula(parts: list[str]) -> None:
    m = mission(" & ".join(parts))
    a = assign(m)
    formulas = a.formulas()
    pos = _witness(m, formulas)
    assume(pos is not None)
    assert pos is not None
    n, tau = m.K + 1, m.tau
    for r, spec in formulas.items():
        one = m.robot_mission(r, spec)
        if robustness(one.formula, atom_signals_from_regions(one.regions, pos[r]), n, tau) < 0:
            assume(False)  # the witness missed a one-robot formula: no claim to test
    rho = robustness(m.formula, team_atoms(m.regions, pos), n, tau)
    assert rho >= 0, (parts, formulas)


# ------------------------------------------------------------------ issue 23: crowds


def test_robots_crowding_a_goal_park_outside_it_before_the_end() -> None:
    spec = " & ".join(f"F[0,20] {r}.hall" for r in ("r1", "r2", "r3"))
    a = assign(mission(spec))
    for r in ("r1", "r2", "r3"):
        assert a.own[r] == ("F[0,15] hall", "G[18,20] !hall"), a.own[r]
    assert len(a.notes) == 3 and "parks outside its goals" in a.notes[0]
    two = assign(mission("F[0,20] r1.hall & F[0,20] r2.hall"))  # below PARK_CROWD
    assert two.own == {"r1": ("F[0,20] hall",), "r2": ("F[0,20] hall",), "r3": ()}


def test_a_robot_with_a_stay_task_is_not_parked() -> None:
    spec = "F[0,20] r1.hall & F[0,20] r2.hall & F[0,15] G[0,5] r3.hall"
    a = assign(mission(spec + " & F[0,20] r3.n & F[0,20] r1.n & F[0,20] r2.n"))
    assert a.own["r3"] == ("F[0,15] G[0,5] hall", "F[0,20] n")
    assert "G[18,20] !(hall | n)" in a.formulas()["r1"]


def test_a_branch_per_robot_is_strengthened_to_one_branch_spread_over_the_team() -> None:
    spec = " & ".join(
        f"((F[0,20] {r}.w & F[0,20] {r}.n) | (F[0,20] {r}.e & F[0,20] {r}.hall))"
        for r in ("r1", "r2", "r3")
    )
    a = assign(mission(spec))
    assert a.own["r1"] == ("F[0,20] w & F[0,20] n",)
    assert a.own["r2"] == ("F[0,20] e & F[0,20] hall",)
    assert a.own["r3"] == ("F[0,20] w & F[0,20] n",)
    assert sum("strengthened to its branch" in n for n in a.notes) == 3
    for f in a.formulas().values():
        subtasks(parse(f), 0.5)  # each in the planning fragment


def _allocations(spec: str, starts: dict[str, list[float]], **extra: Any) -> TeamMission:
    data: dict[str, Any] = {
        "workspace": {"box": [-2, -2, 14, 6]},
        "tau": 0.5,
        "robots": {r: {"start": s, "v": [-1, 1], "omega": [-1, 1]} for r, s in starts.items()},
        "regions": {"s1": {"box": [3.5, -0.5, 4.5, 0.5]}, "s2": {"box": [0.5, -0.5, 1.5, 0.5]}},
        "spec": spec,
    }
    data.update(extra)
    return load_team_mission(data)


def test_allocations_by_minimum_cost_assignment_not_greedy() -> None:
    # greedy by deadline gives s1 to r1 (3.5 m vs 5.5 m) and then s2 to r1 again (it is
    # free at 3.5 s plus 2 m: 5.5 s, r2 needs 8.5 s): the sum of arrivals is 9 s.  The
    # assignment gives s1 to r2 (5.5 s) and s2 to r1 (0.5 s): 6 s.
    m = _allocations(
        "F[0,20] (r1.s1 | r2.s1) & F[0,25] (r1.s2 | r2.s2)",
        {"r1": [0, 0, 0], "r2": [10, 0, 0]},
    )
    a = assign(m)
    assert a.allocated() == {
        "F[0,20] (r1.s1 | r2.s1)": "r2",
        "F[0,25] (r1.s2 | r2.s2)": "r1",
    }
    # the other robot stays each allocation's next option
    assert [[o.robot for o in al.options] for al in a.allocations] == [["r2", "r1"], ["r1", "r2"]]
    assert a.allocations[0].options[0].arrival == pytest.approx(5.5)


def test_allocation_costs_are_travel_around_obstacles() -> None:
    # r1 is 1.5 m from s2 in a straight line, but a wall (open at its ends 4 m away) lies
    # between; r2 is 3 m away in the open and gets s2.
    wall = {"box": [-2, 0.9, 4.0, 1.5]}
    starts = {"r1": [1, 2, 0], "r2": [4, -1, 0]}
    spec = "F[0,30] (r1.s2 | r2.s2)"
    assert assign(_allocations(spec, starts)).allocated()[spec] == "r1"  # no wall
    a = assign(_allocations(spec, starts, obstacles=[wall]))
    assert a.allocated()[spec] == "r2"
    r1 = next(o for o in a.allocations[0].options if o.robot == "r1")
    assert r1.cost > 5.0  # around the wall's end at x = 4, not 1.5 m through it


def _sat(m: TeamMission, spec: str, xy: dict[str, np.ndarray]) -> float:
    """Robustness of a team formula ``spec`` on positions ``xy`` (robot -> (K+1, 2))."""
    n = len(next(iter(xy.values())))
    return robustness(parse(spec), team_atoms(m.regions, xy), n, m.tau)


def test_repeated_rendezvous_is_a_schedule_of_meetings() -> None:
    src = "G[10,60] F[0,20] (r1.hall & r2.hall)"
    a = assign(mission(src))
    assert [j.times for j in a.joints] == [(30.0,), (50.0,), (70.0,)]
    assert all(j.source == src and j.robots == ("r1", "r2") for j in a.joints)
    assert a.formulas()["r1"] == "G[30,30] hall & G[50,50] hall & G[70,70] hall"
    assert any("meetings at fixed times" in n for n in a.notes)
    # G[a,b] F[c,c] is G[a+c,b+c]: split exactly
    b = assign(mission("G[10,60] F[5,5] (r1.hall & r2.n)"))
    assert not b.joints and b.formulas() == {
        "r1": "G[15,65] hall",
        "r2": "G[15,65] n",
        "r3": "true",
    }


@pytest.mark.parametrize(
    ("a", "b", "c", "d"), [(10, 60, 0, 20), (0, 7, 2, 5), (3, 3, 0, 4), (0, 9, 1, 2)]
)
def test_meeting_schedule_implies_the_repeated_rendezvous(a: int, b: int, c: int, d: int) -> None:
    """Both robots in the hall exactly at the scheduled meetings (and nowhere near it
    otherwise) satisfy the G F: the schedule is a sound strengthening; one meeting fewer
    would not."""
    src = f"G[{a},{b}] F[{c},{d}] (r1.hall & r2.hall)"
    m = mission(src)
    asg = assign(m)
    meets = [round(j.times[0] / m.tau) for j in asg.joints]
    K = round((b + d) / m.tau)
    inside, out = np.array([10.0, 3.0]), np.array([1.0, 9.0])

    def xy(ks: list[int]) -> dict[str, np.ndarray]:
        p = np.tile(out, (K + 1, 1))
        p[[k for k in ks if k <= K]] = inside
        return {"r1": p, "r2": p.copy(), "r3": np.tile(out, (K + 1, 1))}

    assert _sat(m, src, xy(meets)) > 0
    if len(meets) > 1:
        assert _sat(m, src, xy(meets[1:])) < 0


def test_until_across_robots_fixes_a_witness_time() -> None:
    src = "!r1.h U[0,40] r2.e"
    a = assign(mission(src))
    (j,) = a.joints
    t1 = j.times[0]
    # r2 needs 3 s to e; t1 is that plus a quarter of the slack, on the 0.5 s grid
    assert t1 == pytest.approx(12.5) and j.times[1:] == (21.5, 3.0, 31.0, 40.0)
    assert a.formulas() == {"r1": "G[0,12.5] !h", "r2": "F[0,12.5] e", "r3": "true"}
    assert any("until's time fixed" in n for n in a.notes)
    # several robots on the right: all there at t1; a conjunction on the left: split
    b = assign(mission("(!r1.h & !r3.hall) U[5,40] (r2.e & r3.n)"))
    assert b.formulas() == {
        "r1": f"G[0,{b.joints[0].times[0]:g}] !h",
        "r2": f"G[{b.joints[0].times[0]:g},{b.joints[0].times[0]:g}] e",
        "r3": f"G[0,{b.joints[0].times[0]:g}] !hall & "
        f"G[{b.joints[0].times[0]:g},{b.joints[0].times[0]:g}] n",
    }


def test_until_parts_imply_the_until() -> None:
    """r1 out of h on [0, t1] and r2 in e at some step by t1 satisfy the until; r1 entering
    h before r2 arrives does not."""
    src = "!r1.h U[0,40] r2.e"
    m = mission(src)
    t1 = round(assign(m).joints[0].times[0] / m.tau)
    K = round(40 / m.tau)
    r1 = np.tile([1.0, 9.0], (K + 1, 1))
    r2 = np.tile([19.0, 1.0], (K + 1, 1))
    r2[t1 - 3 :] = [18.0, 5.0]  # in e from 3 steps before t1
    r3 = np.tile([10.0, 9.0], (K + 1, 1))
    r1[t1 + 1 :] = [5.5, 5.0]  # into h just after
    assert _sat(m, src, {"r1": r1, "r2": r2, "r3": r3}) > 0
    r1[t1 - 5 :] = [5.5, 5.0]  # into h before r2 is in e
    assert _sat(m, src, {"r1": r1, "r2": r2, "r3": r3}) < 0


# ------------------------------------------------------------------ issue 23: Loop


@settings(max_examples=200, deadline=None)
@given(
    st.integers(0, 40),
    st.integers(0, 60),
    st.integers(2, 50),
    st.floats(0.05, 0.45),
    st.floats(0.0, 0.999),
)
def test_a_visit_chain_serves_every_time_of_its_patrol(
    A: int, span: int, E: int, w: float, phase: float
) -> None:
    from stlctl.team.assign import _visit_chain

    B = A + span
    W = max(0, min(E - 1, round(w * E)))
    wins = _visit_chain(A, B, E, W, phase)
    assert all(hi - lo == W and lo >= A and hi <= B + E for lo, hi in wins)
    for t in range(A, B + 1):  # some window lies inside [t, t+E]: any visit in it serves t
        assert any(t <= lo and hi <= t + E for lo, hi in wins), (t, wins)


def _loop_spec(robots: tuple[str, ...]) -> str:
    return " & ".join(f"G[0,20] F[0,12] {r}.w & G[0,20] F[0,12] {r}.n" for r in robots)


def test_crowded_patrols_become_visits_staggered_over_the_team() -> None:
    robots = ("r1", "r2", "r3")
    a = assign(mission(_loop_spec(robots)))
    firsts = set()
    for r in robots:
        own = a.own[r]
        assert all(p.startswith("F[") or p.endswith("!(w | n)") for p in own), own  # visits
        subs = subtasks(parse(a.formulas()[r]), 0.5)  # in the planning fragment
        firsts.add(min(s.I[0] for s in subs if "w" in str(s.phi)))
    assert len(firsts) == 3  # each robot's first visit of w opens at its own time
    assert sum("phases staggered" in n for n in a.notes) == 3
    two = assign(mission(_loop_spec(("r1", "r2"))))  # below PARK_CROWD: as written
    assert two.own["r1"] == ("G[0,20] F[0,12] w", "G[0,20] F[0,12] n")


@settings(max_examples=60, deadline=None)
@given(st.randoms(use_true_random=False))
def test_any_visit_in_each_window_meets_the_patrol(rnd: Any) -> None:
    """A signal in the region at one step of each visit window (anywhere in it) and nowhere
    else meets the crowded patrol it came from: the unrolling is a strengthening."""
    m = mission(_loop_spec(("r1", "r2", "r3")))
    a = assign(m)
    n, tau = m.K + 1, m.tau
    for r in ("r1", "r2", "r3"):
        for region in ("w", "n"):
            sig = -np.ones(n)
            for s in subtasks(parse(a.formulas()[r]), tau):
                if str(s.phi) == region and s.kind.value == "F":
                    sig[rnd.randint(s.I[0], s.I[1])] = 1.0
            atom = {region: sig}.__getitem__
            f = parse(f"G[0,20] F[0,12] {region}")
            assert robustness(f, atom, n, tau) >= 0, (r, region, a.formulas()[r])
