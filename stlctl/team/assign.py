"""A team spec split into per-robot formulas, allocations and joint tasks (docs/design.md "Teams").

The top-level conjuncts of the team formula (eq. 4c) are classified by the robots their
atoms name:

- **own**: every atom names one robot -> the conjunct belongs to that robot, rewritten with
  bare region names (exactly, any STL form; the robot's own planner applies the fragment and
  Assumption 2 per robot).
- **allocation**: an eq.-(4) sub-task whose state formula is a disjunction across robots,
  ``F[0,60] (r1.s1 | r2.s1 | r3.s1)``.  One robot's branch implies the disjunction, so giving
  the whole sub-task to one robot is a strengthening (sound).  Robots are ordered by a cheap
  cost: straight-line travel time ``|p - R(phi_r)| / v_max`` from where the robot last is
  (its start, or the point of its last earlier target); options are ordered reachable by
  the deadline first, then by arrival time (when the robot is free plus the travel, which
  spreads the work over the team), then by travel time.  The planner takes the first and
  tries the next when one fails.  Sub-tasks are taken in order of their deadlines.
- **split**: ``G_I (r1.a & r2.b)`` is exactly ``G_I r1.a & G_I r2.b`` (G distributes over &).
- **joint task**: ``F_I (r1.hall & r2.hall)`` or ``F_I1 G_I2 (...)``: the robots must be in
  their regions *at a common time*.  The current approximation fixes that time: a common
  step ``t0`` in ``I`` (``I1`` for ``F G``) chosen here, and every robot gets the one-robot
  sub-task ``G[t0, t0] phi_r`` (``G[t0+c, t0+d] phi_r`` for ``F[a,b] G[c,d]``), which implies
  the joint task (sound).  ``t0`` is the earliest time all robots can be there by
  straight-line travel at v_max, plus half the slack left to the window's end; alternatives
  (a quarter, three quarters, none, all of the slack) are listed to try next.
  ``G F`` over several robots (repeated rendezvous) is not supported yet and is refused.

Pure functions on values; :func:`assign` takes a :class:`~stlctl.team.mission.TeamMission`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import shapely
from shapely.geometry import Point
from shapely.geometry.base import BaseGeometry
from shapely.ops import nearest_points

from stlctl.errors import FragmentError
from stlctl.geometry import Shape
from stlctl.regions import region_of
from stlctl.stl.ast import (
    Always,
    And,
    Atom,
    Const,
    Eventually,
    Formula,
    Interval,
    Not,
    Or,
    Until,
    format_formula,
)
from stlctl.stl.fragment import Kind, SubTask, conjuncts, subtasks
from stlctl.team.atoms import robots_of, strip_robot

if TYPE_CHECKING:
    from stlctl.team.mission import TeamMission

SLACK_FRACTIONS = (0.5, 0.25, 0.75, 0.0, 1.0)
"""Where the common time of a joint task goes in the slack ``[earliest, end]``, in order."""


@dataclass(frozen=True)
class Option:
    """One robot for an allocation: its strengthened sub-task (bare region names), the
    straight-line travel time ``cost`` to the region from where it last is (s), the
    ``arrival`` time there (when it is free, plus the travel, not before the window opens)
    and whether that arrival is within the window."""

    robot: str
    formula: str
    cost: float
    arrival: float
    reachable: bool


@dataclass(frozen=True)
class Allocation:
    """A sub-task some robot must do (a disjunction across robots); options best first."""

    source: str
    kind: Kind
    options: tuple[Option, ...]


@dataclass(frozen=True)
class JointTask:
    """Robots in their regions at a common time (a rendezvous).

    ``window`` (s) is where the common time ``t0`` may lie (``I``, or ``I1`` for ``F G``);
    ``hold`` the offsets ``(c, d)`` around ``t0`` during which all stay (``(0, 0)`` for
    ``F``); ``phis`` each robot's state formula with bare names; ``times`` the candidate
    ``t0`` best first; ``reachable`` whether the first is reachable by straight-line travel.
    """

    source: str
    kind: Kind
    robots: tuple[str, ...]
    phis: tuple[tuple[str, str], ...]
    window: tuple[float, float]
    hold: tuple[float, float]
    times: tuple[float, ...]
    reachable: bool

    def formula_for(self, robot: str, t0: float) -> str:
        """Robot ``robot``'s one-robot sub-task for common time ``t0``: ``G[t0+c, t0+d] phi``."""
        from stlctl.stl.parser import parse

        phi = parse(dict(self.phis)[robot])
        return format_formula(Always(Interval(_r(t0 + self.hold[0]), _r(t0 + self.hold[1])), phi))


@dataclass(frozen=True)
class Assignment:
    """The team spec split for planning: per-robot own sub-tasks, allocations (with the
    option chosen), joint tasks (with the common time chosen) and exact splits."""

    robots: tuple[str, ...]
    own: Mapping[str, tuple[str, ...]]
    allocations: tuple[Allocation, ...] = ()
    joints: tuple[JointTask, ...] = ()
    choice: tuple[int, ...] = ()
    joint_choice: tuple[int, ...] = ()
    notes: tuple[str, ...] = field(default_factory=tuple)

    def parts(self) -> dict[str, list[str]]:
        """Each robot's one-robot sub-tasks (bare names), own first, then allocated, joint."""
        out: dict[str, list[str]] = {r: list(self.own.get(r, ())) for r in self.robots}
        for alloc, i in zip(self.allocations, self.choice, strict=True):
            opt = alloc.options[i]
            out[opt.robot].append(opt.formula)
        for joint, i in zip(self.joints, self.joint_choice, strict=True):
            for r in joint.robots:
                out[r].append(joint.formula_for(r, joint.times[i]))
        return out

    def formulas(self) -> dict[str, str]:
        """Each robot's one-robot spec (``"true"`` for a robot with nothing to do)."""
        return {r: conjoin(ps) for r, ps in self.parts().items()}

    def allocated(self) -> dict[str, str]:
        """Allocation source -> the robot chosen for it."""
        return {
            a.source: a.options[i].robot for a, i in zip(self.allocations, self.choice, strict=True)
        }

    def common_times(self) -> dict[str, float]:
        """Joint task source -> the common time chosen for it (s)."""
        return {j.source: j.times[i] for j, i in zip(self.joints, self.joint_choice, strict=True)}

    def next_option(self, allocation: int) -> Assignment | None:
        """The same assignment with allocation ``allocation`` given to its next robot
        (``None`` when its options are used up)."""
        i = self.choice[allocation] + 1
        if i >= len(self.allocations[allocation].options):
            return None
        choice = list(self.choice)
        choice[allocation] = i
        return replace(self, choice=tuple(choice))

    def next_time(self, joint: int) -> Assignment | None:
        """The same assignment with joint task ``joint`` at its next candidate common time."""
        i = self.joint_choice[joint] + 1
        if i >= len(self.joints[joint].times):
            return None
        choice = list(self.joint_choice)
        choice[joint] = i
        return replace(self, joint_choice=tuple(choice))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: per-robot formulas, allocations with options, joint tasks."""
        return {
            "robots": {
                r: {"spec": f, "own": list(self.own.get(r, ()))} for r, f in self.formulas().items()
            },
            "allocations": [
                {
                    "source": a.source,
                    "kind": a.kind.value,
                    "chosen": a.options[i].robot,
                    "options": [
                        {
                            "robot": o.robot,
                            "formula": o.formula,
                            "cost": round(o.cost, 6),
                            "arrival": round(o.arrival, 6),
                            "reachable": o.reachable,
                        }
                        for o in a.options
                    ],
                }
                for a, i in zip(self.allocations, self.choice, strict=True)
            ],
            "joints": [
                {
                    "source": j.source,
                    "kind": j.kind.value,
                    "robots": list(j.robots),
                    "window": list(j.window),
                    "hold": list(j.hold),
                    "common_time": j.times[i],
                    "times": list(j.times),
                    "reachable": j.reachable,
                    "formulas": {r: j.formula_for(r, j.times[i]) for r in j.robots},
                }
                for j, i in zip(self.joints, self.joint_choice, strict=True)
            ],
            "notes": list(self.notes),
        }


# --------------------------------------------------------------------------------------------
# helpers


def _r(x: float) -> float:
    return round(x, 9)


def conjoin(parts: Sequence[str]) -> str:
    """Sub-task strings joined with ``&`` (parenthesised where needed); ``"true"`` for none."""
    return " & ".join(_paren(p) for p in parts) or "true"


def _paren(s: str) -> str:
    """Parenthesise a sub-task joined with ``&`` unless it binds at least as tightly."""
    from stlctl.stl.parser import parse

    f = parse(s)
    tight = (Atom, Const, Not, Eventually, Always, Until, And)
    return s if isinstance(f, tight) else f"({s})"


def _secs(k: int, tau: float) -> float:
    return _r(k * tau)


def _iv(lo: int, hi: int, tau: float) -> Interval:
    return Interval(_secs(lo, tau), _secs(hi, tau))


def _with_phi(sub: SubTask, phi: Formula) -> Formula:
    """The sub-task ``sub`` (F, G, F G or G F) over another state formula."""
    tau = sub.tau
    outer = _iv(*sub.I, tau)
    match sub.kind:
        case Kind.F:
            return Eventually(outer, phi)
        case Kind.G:
            return Always(outer, phi)
        case Kind.FG:
            assert sub.I2 is not None
            return Eventually(outer, Always(_iv(*sub.I2, tau), phi))
        case Kind.GF:
            assert sub.I2 is not None
            return Always(outer, Eventually(_iv(*sub.I2, tau), phi))
    raise AssertionError(sub.kind)  # pragma: no cover


def _group(children: Sequence[Formula], source: str, what: str) -> dict[str, Formula]:
    """Children of a cross-robot ``|``/``&`` grouped by robot (each child names one robot)."""
    groups: dict[str, list[Formula]] = {}
    for c in children:
        rs = robots_of(c)
        if len(rs) != 1:
            named = ", ".join(sorted(rs)) or "no robot"
            raise FragmentError(
                f"sub-task {source!r}: the {what} mixes robots inside one branch "
                f"({format_formula(c)!r} names {named}); not supported yet: write one "
                "branch per robot, or split the sub-task"
            )
        groups.setdefault(next(iter(rs)), []).append(c)
    kind = Or if what == "disjunction" else And
    return {r: (cs[0] if len(cs) == 1 else kind(tuple(cs))) for r, cs in groups.items()}


def split_by_robot(formula: Formula) -> tuple[dict[str, list[Formula]], list[Formula]]:
    """Top-level conjuncts: those naming one robot (per robot, team atoms kept) and the rest
    (naming several robots, or none)."""
    own: dict[str, list[Formula]] = {}
    team: list[Formula] = []
    for c in conjuncts(formula):
        rs = robots_of(c)
        if len(rs) == 1:
            own.setdefault(next(iter(rs)), []).append(c)
        else:
            team.append(c)
    return own, team


# --------------------------------------------------------------------------------------------
# positions for the cost


@dataclass
class _Where:
    """Where a robot last is in the cost model: time (s) and point."""

    t: float
    p: tuple[float, float]


def _target(phi: Formula, regions: Mapping[str, Shape], ws: BaseGeometry) -> BaseGeometry:
    return region_of(phi, dict(regions), ws)


def _nearest(geom: BaseGeometry, p: tuple[float, float]) -> tuple[float, tuple[float, float]]:
    """Distance from ``p`` to ``geom`` and the nearest point (``inf`` for an empty set)."""
    if geom.is_empty:
        return math.inf, p
    q = nearest_points(geom, Point(p))[0]
    return float(shapely.distance(geom, Point(p))), (float(q.x), float(q.y))


# --------------------------------------------------------------------------------------------
# the split


def decompose_team(
    formula: Formula,
    tau: float,
    *,
    starts: Mapping[str, tuple[float, float]],
    v_max: Mapping[str, float],
    regions: Mapping[str, Shape],
    workspace: BaseGeometry,
) -> Assignment:
    """Split a team formula (atoms ``robot.region``) for planning; see the module doc.

    ``starts`` and ``v_max`` per robot (in team order) feed the cost.  Raises
    :class:`FragmentError` naming the sub-task for a cross-robot sub-task outside what is
    supported (a mixed branch, ``G F`` rendezvous, an ``U`` across robots, no robot named).
    """
    names = tuple(starts)
    where = {r: _Where(0.0, (float(starts[r][0]), float(starts[r][1]))) for r in names}
    own: dict[str, list[str]] = {r: [] for r in names}
    items: list[tuple[int, int, int, str, Any]] = []  # (deadline, start, order, what, payload)
    notes: list[str] = []

    for order, raw in enumerate(conjuncts(formula)):
        src = format_formula(raw)
        rs = robots_of(raw)
        if not rs:
            if isinstance(raw, Const) and raw.value:
                continue
            raise FragmentError(f"sub-task {src!r} names no robot; atoms are robot.region")
        if len(rs) == 1:
            r = next(iter(rs))
            bare = strip_robot(raw)
            own[r].append(format_formula(bare))
            try:
                subs = subtasks(bare, tau)
            except FragmentError:
                subs = []  # beyond the fragment: the robot's own planner strengthens it
            for s in subs:
                items.append((s.ati[1], s.ati[0], order, "own", (r, s)))
            continue
        try:
            subs = subtasks(raw, tau)
        except FragmentError as exc:
            raise FragmentError(
                f"sub-task {src!r} names robots {', '.join(sorted(rs))}: a sub-task across "
                f"robots must be in the planning fragment ({exc})"
            ) from None
        if len(subs) != 1 or subs[0].kind == Kind.U:
            raise FragmentError(
                f"sub-task {src!r}: 'U' across robots is not supported yet; write each "
                "robot's part as its own sub-task"
            )
        sub = subs[0]
        phi = sub.phi
        if isinstance(phi, Or):
            branches = _group(phi.children, src, "disjunction")
            items.append((sub.ati[1], sub.ati[0], order, "alloc", (src, sub, branches)))
        elif isinstance(phi, And):
            parts = _group(phi.children, src, "conjunction")
            if sub.kind == Kind.G:
                for r, p in parts.items():
                    own[r].append(format_formula(strip_robot(_with_phi(sub, p))))
                notes.append(f"{src!r} split exactly into one G per robot")
            elif sub.kind == Kind.GF:
                raise FragmentError(
                    f"sub-task {src!r}: a repeated rendezvous (G F over several robots) is "
                    "not supported yet; write it as separate F[a,b] (r1.p & r2.p) meetings"
                )
            else:
                items.append((sub.ati[1], sub.ati[0], order, "joint", (src, sub, parts)))
        else:  # pragma: no cover - an atom or its negation names one robot
            raise FragmentError(f"sub-task {src!r} cannot be split by robot")

    allocations: list[Allocation] = []
    joints: list[JointTask] = []
    items.sort(key=lambda it: (it[0], it[1], it[2]))
    for _, _, _, what, payload in items:
        if what == "own":
            r, s = payload
            if s.kind != Kind.G:
                _move(where[r], s, strip_robot(s.phi), regions, workspace, v_max[r])
        elif what == "alloc":
            src, sub, branches = payload
            allocations.append(_allocate(src, sub, branches, where, regions, workspace, v_max))
        else:
            src, sub, parts = payload
            joints.append(_joint(src, sub, parts, where, regions, workspace, v_max))

    return Assignment(
        robots=names,
        own={r: tuple(v) for r, v in own.items()},
        allocations=tuple(allocations),
        joints=tuple(joints),
        choice=tuple(0 for _ in allocations),
        joint_choice=tuple(0 for _ in joints),
        notes=tuple(notes),
    )


def _move(
    w: _Where,
    sub: SubTask,
    phi: Formula,
    regions: Mapping[str, Shape],
    ws: BaseGeometry,
    v_max: float,
) -> None:
    """Advance a robot's cost position to the target of a reach/stay/patrol sub-task."""
    d, q = _nearest(_target(phi, regions, ws), w.p)
    if math.isinf(d):
        return
    lo = _secs(sub.ati[0], sub.tau)
    w.t, w.p = max(w.t + d / v_max, lo), q


def _allocate(
    src: str,
    sub: SubTask,
    branches: Mapping[str, Formula],
    where: Mapping[str, _Where],
    regions: Mapping[str, Shape],
    ws: BaseGeometry,
    v_max: Mapping[str, float],
) -> Allocation:
    deadline = _secs(sub.ati[1], sub.tau)
    rank = {r: i for i, r in enumerate(where)}
    opts: list[tuple[Option, tuple[float, float]]] = []
    for r, branch in branches.items():
        bare = strip_robot(branch)
        d, q = _nearest(_target(bare, regions, ws), where[r].p)
        cost = d / v_max[r]
        arrival = max(where[r].t + cost, _secs(sub.ati[0], sub.tau))
        reachable = sub.kind == Kind.G or arrival <= deadline + 1e-9
        formula = format_formula(_with_phi(sub, bare))
        opts.append((Option(r, formula, cost, arrival, reachable), q))
    opts.sort(key=lambda o: (not o[0].reachable, o[0].arrival, o[0].cost, rank[o[0].robot]))
    best, q = opts[0]
    if sub.kind != Kind.G and math.isfinite(best.cost):
        w = where[best.robot]
        w.t, w.p = best.arrival, q
    return Allocation(src, sub.kind, tuple(o for o, _ in opts))


def _joint(
    src: str,
    sub: SubTask,
    parts: Mapping[str, Formula],
    where: Mapping[str, _Where],
    regions: Mapping[str, Shape],
    ws: BaseGeometry,
    v_max: Mapping[str, float],
) -> JointTask:
    tau = sub.tau
    a, b = _secs(sub.I[0], tau), _secs(sub.I[1], tau)
    c, d = (0.0, 0.0) if sub.I2 is None else (_secs(sub.I2[0], tau), _secs(sub.I2[1], tau))
    arrive: dict[str, tuple[float, tuple[float, float]]] = {}
    phis: list[tuple[str, str]] = []
    for r, part in parts.items():
        bare = strip_robot(part)
        phis.append((r, format_formula(bare)))
        dist, q = _nearest(_target(bare, regions, ws), where[r].p)
        arrive[r] = (where[r].t + dist / v_max[r], q)
    earliest = max(a, max(t for t, _ in arrive.values()) - c)
    reachable = earliest <= b + 1e-9
    times: list[float] = []
    if reachable:
        for f in SLACK_FRACTIONS:
            t0 = earliest + f * (b - earliest)
            k = min(math.ceil(t0 / tau - 1e-9), sub.I[1])
            t = _secs(k, tau)
            if t not in times:
                times.append(t)
    else:
        times.append(b)
    for r, (_, q) in arrive.items():
        where[r].t, where[r].p = times[0] + d, q
    return JointTask(
        source=src,
        kind=sub.kind,
        robots=tuple(parts),
        phis=tuple(phis),
        window=(a, b),
        hold=(c, d),
        times=tuple(times),
        reachable=reachable,
    )


def assign(team: TeamMission) -> Assignment:
    """:func:`decompose_team` for a :class:`~stlctl.team.mission.TeamMission`."""
    return decompose_team(
        team.formula,
        team.tau,
        starts={r: (rb.start[0], rb.start[1]) for r, rb in team.robots.items()},
        v_max={r: rb.v_max for r, rb in team.robots.items()},
        regions=team.regions,
        workspace=team.workspace.geom,
    )


__all__ = [
    "SLACK_FRACTIONS",
    "Allocation",
    "Assignment",
    "JointTask",
    "Option",
    "assign",
    "conjoin",
    "decompose_team",
    "split_by_robot",
]
