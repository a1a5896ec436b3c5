"""A team spec split into per-robot formulas, allocations and joint tasks (docs/design.md "Teams").

The top-level conjuncts of the team formula (eq. 4c) are classified by the robots their
atoms name:

- **own**: every atom names one robot -> the conjunct belongs to that robot, rewritten with
  bare region names (exactly, any STL form; the robot's own planner applies the fragment and
  Assumption 2 per robot).
- **allocation**: an eq.-(4) sub-task whose state formula is a disjunction across robots,
  ``F[0,60] (r1.s1 | r2.s1 | r3.s1)``.  One robot's branch implies the disjunction, so giving
  the whole sub-task to one robot is a strengthening (sound).  A robot's cost is its travel
  time at v_max from where it last is (its start, or the point of its last earlier target)
  through the free space: the straight line where that is free, else the map's octile
  distance field (:mod:`stlctl.planner.geodesic`, once per source point).  Allocations due
  one after another (no other task between, in deadline order) are given by a minimum-cost
  assignment (:mod:`stlctl.team.hungarian`) of the sum of arrival times (when the robot is
  free plus the travel), a missed deadline costing :data:`UNREACHABLE` more; each robot takes
  at most one per round of as many allocations as robots.  The assigned robot is the first
  option, the others follow reachable by the deadline first, then by arrival, then by
  travel; the planner tries the next when one fails.
- **split**: ``G_I (r1.a & r2.b)`` is exactly ``G_I r1.a & G_I r2.b`` (G distributes over &).
- **joint task**: ``F_I (r1.hall & r2.hall)`` or ``F_I1 G_I2 (...)``: the robots must be in
  their regions *at a common time*.  The current approximation fixes that time: a common
  step ``t0`` in ``I`` (``I1`` for ``F G``) chosen here, and every robot gets the one-robot
  sub-task ``G[t0, t0] phi_r`` (``G[t0+c, t0+d] phi_r`` for ``F[a,b] G[c,d]``), which implies
  the joint task (sound).  ``t0`` is the earliest time all robots can be there by
  straight-line travel at v_max, plus half the slack left to the window's end; alternatives
  (a quarter, three quarters, none, all of the slack) are listed to try next.
- **repeated rendezvous**: ``G[a,b] F[c,d] (r1.x & r2.x)`` becomes joint tasks at fixed
  times (:meth:`_Costs.meetings`): every window ``[t+c, t+d]`` holds one (sound).
- **until across robots**: ``phi1 U[a,b] phi2`` with a fixed witness time ``t1``
  (:meth:`_Costs.until`): ``G[0,t1]`` of each robot's part of φ1 and ``F[a,t1]`` of φ2 (sound).
- **crowded patrols** (Loop, issue 23): when :data:`PARK_CROWD` or more robots each patrol
  one region (``G[a,b] F[c,d] g0``), each such robot's patrols become chains of visits
  ``F[l, l+W] φ`` with the robots' phases staggered over the cycle (:func:`_unroll_patrols`),
  not the one-robot unrolling, which is the same for every robot (all 8 at g0 in one
  window, then all at g1); a strengthening (sound), then parking applies.
- **parking** (issue 23): when :data:`PARK_CROWD` or more robots each have own reach tasks
  in one region, a robot whose own tasks are all reach tasks would otherwise hold in
  its last goal to the end and block it for the robots after it (32 robots cannot all end in
  one 1 m box).  Its reach deadlines are cut by :data:`PARK_LEAD` and it gets
  ``G[T - PARK_HOLD, T] !(its goals)`` (``T`` the team horizon): it leaves its goals for free
  space before the end.  Both only narrow what the robot may do, so they are a strengthening
  (sound); the note names each robot parked.

Pure functions on values; :func:`assign` takes a :class:`~stlctl.team.mission.TeamMission`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely
from shapely.geometry import LineString, Point
from shapely.geometry.base import BaseGeometry
from shapely.ops import nearest_points

from stlctl.errors import FragmentError
from stlctl.geometry import Shape
from stlctl.planner.geodesic import Fields
from stlctl.regions import region_of
from stlctl.stl.ast import (
    Always,
    And,
    Const,
    Eventually,
    Formula,
    Interval,
    Not,
    Or,
    format_formula,
    horizon,
)
from stlctl.stl.fragment import Kind, SubTask, conjuncts, subtasks
from stlctl.team.atoms import robots_of, strip_robot
from stlctl.team.hungarian import assignment
from stlctl.team.tasks import Allocation, Assignment, JointTask, Option, conjoin, round_time

if TYPE_CHECKING:
    from stlctl.team.mission import TeamMission

PARK_CROWD = 3
"""Robots with own reach tasks in one region from which on they park (module doc)."""

PARK_HOLD = 2.0
"""Seconds a parked robot stays outside its goals at the end of the team horizon."""

PARK_LEAD = 3.0
"""Seconds before the park window by which a parked robot's reach tasks must be done."""

PATROL_WINDOW = 0.25
"""A crowded patrol's visit windows, as a fraction of its period (:func:`_unroll_patrols`)."""

SLACK_FRACTIONS = (0.5, 0.25, 0.75, 0.0, 1.0)
"""Where the common time of a joint task goes in the slack ``[earliest, end]``, in order."""

UNTIL_FRACTIONS = (0.25, 0.5, 0.0, 0.75, 1.0)
"""Where the witness time of an until across robots goes in its slack, in order: early, so
the robots held by φ1 are free soon, with room for the robot reaching φ2 to be late."""


def _secs(k: int, tau: float) -> float:
    return round_time(k * tau)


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
# the cost model


@dataclass
class _Where:
    """Where a robot last is in the cost model: time (s) and point."""

    t: float
    p: tuple[float, float]


UNREACHABLE = 1.0e6
"""Seconds added to the cost of an option whose arrival misses its deadline (assignment)."""

NOT_AN_OPTION = 1.0e9
"""The cost of a robot an allocation does not name (the assignment never picks it)."""


@dataclass
class _Costs:
    """Travel at v_max from where each robot last is: the free-space geodesic (octile
    distance field of :mod:`stlctl.planner.geodesic`, computed once per source point and
    shared by all robots) when ``free`` is given, else the straight line."""

    where: dict[str, _Where]
    regions: Mapping[str, Shape]
    ws: BaseGeometry
    v_max: Mapping[str, float]
    free: BaseGeometry | None = None
    _fields: Fields | None = None

    def distance(self, p: tuple[float, float], geom: BaseGeometry) -> float:
        """Metres from ``p`` to ``geom`` through the free space (``inf``: not reachable)."""
        straight = float(shapely.distance(geom, Point(p)))
        if self.free is None or straight == 0.0:
            return straight
        q = nearest_points(geom, Point(p))[0]
        if self.free.covers(LineString([p, (q.x, q.y)])):
            return straight  # in the open: the straight line is the geodesic
        if self._fields is None:
            self._fields = Fields(self.free)
        field_ = self._fields.source(np.asarray(p, dtype=float))
        if field_ is None:
            return straight
        return max(straight, field_.to(geom, lower=False))

    def travel(self, robot: str, phi: Formula) -> tuple[float, tuple[float, float]]:
        """Seconds from where ``robot`` last is to R(phi) (bare names; ``inf`` when empty or
        cut off), and the nearest point of R(phi)."""
        geom = region_of(phi, dict(self.regions), self.ws)
        p = self.where[robot].p
        if geom.is_empty:
            return math.inf, p
        q = nearest_points(geom, Point(p))[0]
        return self.distance(p, geom) / self.v_max[robot], (float(q.x), float(q.y))

    def move(self, robot: str, sub: SubTask, phi: Formula) -> None:
        """Advance a robot's cost position to the target of a reach/stay/patrol sub-task."""
        secs, q = self.travel(robot, phi)
        if math.isinf(secs):
            return
        w = self.where[robot]
        w.t, w.p = max(w.t + secs, _secs(sub.ati[0], sub.tau)), q

    def _options(
        self, sub: SubTask, branches: Mapping[str, Formula]
    ) -> list[tuple[Option, tuple[float, float]]]:
        """Every robot's option for an allocation (with the point it reaches), best first by
        (reachable, arrival, travel, team order)."""
        deadline = _secs(sub.ati[1], sub.tau)
        rank = {r: i for i, r in enumerate(self.where)}
        opts: list[tuple[Option, tuple[float, float]]] = []
        for r, branch in branches.items():
            bare = strip_robot(branch)
            cost, q = self.travel(r, bare)
            arrival = max(self.where[r].t + cost, _secs(sub.ati[0], sub.tau))
            reachable = sub.kind == Kind.G or arrival <= deadline + 1e-9
            formula = format_formula(_with_phi(sub, bare))
            opts.append((Option(r, formula, cost, arrival, reachable), q))
        opts.sort(key=lambda o: (not o[0].reachable, o[0].arrival, o[0].cost, rank[o[0].robot]))
        return opts

    def _take(self, opt: Option, q: tuple[float, float], kind: Kind) -> None:
        if kind != Kind.G and math.isfinite(opt.cost):
            w = self.where[opt.robot]
            w.t, w.p = opt.arrival, q

    def allocate(self, src: str, sub: SubTask, branches: Mapping[str, Formula]) -> Allocation:
        """The options of one allocation, best first; the best robot's position advances."""
        opts = self._options(sub, branches)
        self._take(*opts[0], sub.kind)
        return Allocation(src, sub.kind, tuple(o for o, _ in opts))

    def allocate_batch(
        self, batch: Sequence[tuple[str, SubTask, Mapping[str, Formula]]]
    ) -> list[Allocation]:
        """Allocations due one after the other with no other task between, given by a
        minimum-cost assignment (:func:`~stlctl.team.hungarian.assignment`) of the sum of
        arrival times, a missed deadline costing :data:`UNREACHABLE` more: each robot takes
        at most one of them per round of ``len(robots)`` allocations.  The assigned robot is
        each allocation's first option, the others follow best first; positions advance."""
        out: list[Allocation] = []
        robots = list(self.where)
        for lo in range(0, len(batch), len(robots)):
            chunk = batch[lo : lo + len(robots)]
            ranked = [self._options(sub, branches) for _, sub, branches in chunk]
            cost = [[NOT_AN_OPTION] * len(robots) for _ in chunk]
            for i, opts in enumerate(ranked):
                for o, _ in opts:
                    arrival = o.arrival if math.isfinite(o.arrival) else NOT_AN_OPTION / 2
                    cost[i][robots.index(o.robot)] = arrival + (0.0 if o.reachable else UNREACHABLE)
            cols = assignment(cost)
            for (src, sub, _), opts, j in zip(chunk, ranked, cols, strict=True):
                first = next((k for k, (o, _) in enumerate(opts) if o.robot == robots[j]), 0)
                opts.insert(0, opts.pop(first))
                self._take(*opts[0], sub.kind)
                out.append(Allocation(src, sub.kind, tuple(o for o, _ in opts)))
        return out

    def joint(self, src: str, sub: SubTask, parts: Mapping[str, Formula]) -> JointTask:
        """A joint task with its candidate common times (module doc); positions advance."""
        tau = sub.tau
        a, b = _secs(sub.I[0], tau), _secs(sub.I[1], tau)
        c, d = (0.0, 0.0) if sub.I2 is None else (_secs(sub.I2[0], tau), _secs(sub.I2[1], tau))
        arrive: dict[str, tuple[float, tuple[float, float]]] = {}
        phis: list[tuple[str, str]] = []
        for r, part in parts.items():
            bare = strip_robot(part)
            phis.append((r, format_formula(bare)))
            secs, q = self.travel(r, bare)
            arrive[r] = (self.where[r].t + secs, q)
        earliest = max(a, max(t for t, _ in arrive.values()) - c)
        reachable = earliest <= b + 1e-9
        times: list[float] = []
        for f in SLACK_FRACTIONS if reachable else ():
            k = min(math.ceil((earliest + f * (b - earliest)) / tau - 1e-9), sub.I[1])
            if _secs(k, tau) not in times:
                times.append(_secs(k, tau))
        times = times or [b]
        for r, (_, q) in arrive.items():
            self.where[r].t, self.where[r].p = times[0] + d, q
        return JointTask(src, sub.kind, tuple(parts), tuple(phis), (a, b), (c, d),
                         tuple(times), reachable)  # fmt: skip

    def meetings(self, src: str, sub: SubTask, parts: Mapping[str, Formula]) -> list[JointTask]:
        """A repeated rendezvous ``G[a,b] F[c,d] (r1.x & r2.x)`` as a schedule of meetings:
        all robots in their regions at ``m_1 = a + d`` and every ``d - c`` after, up to the
        first ``m_n >= b + c``.  Each ``t`` in ``[a, b]`` then has a meeting in ``[t + c,
        t + d]``, so the meetings imply the sub-task (a strengthening, sound); each is a joint
        task at its one common time."""
        assert sub.I2 is not None
        (a, b), (c, d) = sub.I, sub.I2
        tau = sub.tau
        steps = [a + d]
        while steps[-1] - c < b:
            steps.append(steps[-1] + (d - c))
        phis = tuple((r, format_formula(strip_robot(p))) for r, p in parts.items())
        arrive = {r: self.travel(r, strip_robot(p)) for r, p in parts.items()}
        first = _secs(steps[0], tau)
        reachable = all(self.where[r].t + s <= first + 1e-9 for r, (s, _) in arrive.items())
        out = [
            JointTask(src, sub.kind, tuple(parts), phis, (_secs(k, tau), _secs(k, tau)),
                      (0.0, 0.0), (_secs(k, tau),), reachable)
            for k in steps
        ]  # fmt: skip
        for r, (_, q) in arrive.items():
            self.where[r].t, self.where[r].p = _secs(steps[-1], tau), q
        return out

    def until(
        self,
        src: str,
        sub: SubTask,
        before: Mapping[str, Formula],
        reach: Mapping[str, Formula],
    ) -> JointTask:
        """An until across robots ``phi1 U[a,b] phi2`` with a fixed witness time ``t1``: the
        robots of φ1 keep their parts on ``[0, t1]`` (``G[0,t1]``), the robot of φ2 reaches
        it by ``t1`` (``F[a,t1]``; several robots: all at ``t1``, ``G[t1,t1]``).  φ1 holds up
        to the moment φ2 does, so the parts imply the until (a strengthening, sound).
        ``t1`` is the earliest arrival of φ2's robots plus part of the slack to ``b``
        (:data:`UNTIL_FRACTIONS`)."""
        assert sub.I2 is not None
        tau = sub.tau
        a, b = _secs(sub.I2[0], tau), _secs(sub.I2[1], tau)
        arrive = {r: self.travel(r, strip_robot(p)) for r, p in reach.items()}
        earliest = max([a] + [self.where[r].t + s for r, (s, _) in arrive.items()])
        reachable = earliest <= b + 1e-9
        times: list[float] = []
        for f in UNTIL_FRACTIONS if reachable else ():
            k = min(math.ceil((earliest + f * (b - earliest)) / tau - 1e-9), sub.I2[1])
            if _secs(k, tau) not in times:
                times.append(_secs(k, tau))
        times = times or [b]
        shape = "reach" if len(reach) == 1 else "at"
        shapes = tuple((r, "before", format_formula(strip_robot(p))) for r, p in before.items())
        shapes += tuple((r, shape, format_formula(strip_robot(p))) for r, p in reach.items())
        robots = tuple(dict.fromkeys([*before, *reach]))
        phis = tuple((r, text) for r, _, text in shapes)
        for r, (_, q) in arrive.items():
            self.where[r].t, self.where[r].p = times[0], q
        return JointTask(src, sub.kind, robots, phis, (a, b), (0.0, 0.0), tuple(times),
                         reachable, shapes)  # fmt: skip


# --------------------------------------------------------------------------------------------
# the split


@dataclass
class _Split:
    """The conjuncts classified: per-robot own texts, the items for the cost model in the
    order of their deadlines, notes."""

    own: dict[str, list[str]]
    items: list[tuple[int, int, int, str, Any]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    tau: float = 0.1

    def add(self, sub: SubTask, order: int, what: str, payload: Any) -> None:
        self.items.append((sub.ati[1], sub.ati[0], order, what, payload))


def decompose_team(
    formula: Formula,
    tau: float,
    *,
    starts: Mapping[str, tuple[float, float]],
    v_max: Mapping[str, float],
    regions: Mapping[str, Shape],
    workspace: BaseGeometry,
    obstacles: Sequence[Shape] = (),
) -> Assignment:
    """Split a team formula (atoms ``robot.region``) for planning; see the module doc.

    ``starts`` and ``v_max`` per robot (in team order) feed the cost: travel through the
    free space (``workspace`` less ``obstacles``: the straight line where it is free, else
    the octile distance field's estimate) when the spec has an allocation or a
    joint task, whose choices it ranks.  Raises
    :class:`FragmentError` naming the sub-task for a cross-robot sub-task outside what is
    supported (a mixed branch, an until side that is a disjunction across robots, no
    robot named).
    """
    names = tuple(starts)
    split = _Split({r: [] for r in names})
    for order, raw in enumerate(conjuncts(formula)):
        _classify(raw, order, tau, split)
    _unroll_patrols(split, tau)
    _park(split, horizon(formula), tau)
    where = {r: _Where(0.0, (float(starts[r][0]), float(starts[r][1]))) for r in names}
    ranked = any(what != "own" for *_, what, _ in split.items)
    free = _free_space(workspace, obstacles) if ranked else None
    costs = _Costs(where, regions, workspace, v_max, free)
    allocations: list[Allocation] = []
    joints: list[JointTask] = []
    batch: list[tuple[str, SubTask, Mapping[str, Formula]]] = []
    for _, _, _, what, payload in sorted(split.items, key=lambda it: it[:3]):
        if what == "alloc":
            batch.append(payload)
            continue
        allocations.extend(costs.allocate_batch(batch))
        batch = []
        if what == "own":
            r, s = payload
            if s.kind != Kind.G:
                costs.move(r, s, strip_robot(s.phi))
        elif what == "joint":
            joints.append(costs.joint(*payload))
        elif what == "meet":
            joints.extend(costs.meetings(*payload))
        else:
            joints.append(costs.until(*payload))
    allocations.extend(costs.allocate_batch(batch))
    return Assignment(
        robots=names,
        own={r: tuple(v) for r, v in split.own.items()},
        allocations=tuple(allocations),
        joints=tuple(joints),
        choice=tuple(0 for _ in allocations),
        joint_choice=tuple(0 for _ in joints),
        notes=tuple(split.notes),
    )


def _free_space(workspace: BaseGeometry, obstacles: Sequence[Shape]) -> BaseGeometry:
    """The workspace less the obstacles (the robots' radii left out: a cost, not a bound)."""
    free = workspace
    if obstacles:
        free = workspace.difference(shapely.union_all([o.geom for o in obstacles]))
    shapely.prepare(free)
    return free


def _reach_only(split: _Split, robot: str) -> list[SubTask] | None:
    """The robot's own sub-tasks when every one is a reach task (``F``), else ``None``."""
    from stlctl.stl.parser import parse

    subs: list[SubTask] = []
    for text in split.own[robot]:
        try:
            got = subtasks(parse(text), split.tau)
        except FragmentError:
            return None
        if any(g.kind != Kind.F for g in got):
            return None
        subs.extend(got)
    return subs or None


def _patrol_of(text: str, tau: float) -> SubTask | None:
    """The one patrol ``G[a,b] F[c,d] φ`` (``c < d``) a robot's own sub-task is, else ``None``."""
    from stlctl.stl.parser import parse

    try:
        got = subtasks(parse(text), tau)
    except FragmentError:
        return None
    if len(got) != 1 or got[0].kind != Kind.GF or got[0].I2 is None:
        return None
    return got[0] if got[0].I2[0] < got[0].I2[1] else None


def _unroll_patrols(split: _Split, tau: float) -> None:
    """Crowded patrols (Loop, issue 23) unrolled into visits, the team's phases staggered.

    When :data:`PARK_CROWD` or more robots each patrol one region, ``G[a,b] F[c,d] φ`` of
    each such robot becomes a chain of visits ``F[l, l+W] φ`` (:func:`_visit_chain`:
    consecutive windows ``S = (d-c) - W`` apart, the first serving ``a``, the last ``b``;
    every ``t`` in ``[a, b]`` has a window inside ``[t+c, t+d]``, so the visits imply the
    patrol: a strengthening, sound), ``W`` = :data:`PATROL_WINDOW` of the period.
    The robot's ``m`` patrols take turns on its cycle (phase ``i/m``) and the ``n`` robots'
    cycles are shifted by ``j/n`` of ``S``: instead of every robot at the same goal in the
    same window (the one-robot unrolling is the same for all), about ``n W / S`` are due at a
    goal at a time.  Visits only, so parking (:func:`_park`) applies after."""
    pats = {r: [_patrol_of(t, tau) for t in texts] for r, texts in split.own.items()}
    crowd: dict[str, int] = {}
    for ps in pats.values():
        for key in {format_formula(p.phi) for p in ps if p is not None}:
            crowd[key] = crowd.get(key, 0) + 1
    robots = [
        r
        for r, ps in pats.items()
        if any(p is not None and crowd[format_formula(p.phi)] >= PARK_CROWD for p in ps)
    ]
    n = len(robots)
    for j, r in enumerate(robots):
        mine = [i for i, p in enumerate(pats[r]) if p is not None]
        texts = list(split.own[r])
        done: list[str] = []
        for i_m, i in enumerate(mine):
            p = pats[r][i]
            assert p is not None and p.I2 is not None
            (a, b), (c, d) = p.I, p.I2
            E = d - c
            W = max(0, min(E - 1, round(PATROL_WINDOW * E)))
            phase = (i_m / len(mine) + j / n) % 1.0
            wins = _visit_chain(a + c, b + c, E, W, phase)
            visits = [format_formula(Eventually(_iv(lo, hi, tau), p.phi)) for lo, hi in wins]
            texts[i] = conjoin(visits)
            done.append(f"{split.own[r][i]} as {len(visits)} visits {', '.join(visits)}")
        if done:
            split.own[r] = [t for text in texts for t in _conjuncts_text(text)]
            split.notes.append(
                f"robot {r}: " + "; ".join(done) + f" ({PARK_CROWD}+ robots patrol a goal: "
                "the team's phases staggered, a strengthening)"
            )


def _visit_chain(A: int, B: int, E: int, W: int, phase: float) -> list[tuple[int, int]]:
    """Visit windows ``[l_k, l_k + W]``, ``l_{k+1} = l_k + S`` (``S = E - W``) up to the first
    ``l_n >= B``, for the patrol "φ within ``[t, t+E]`` for every t in ``[A, B]``" (steps).

    A window ``[l, l+W]`` serves every ``t`` in ``[l + W - E, l]``, so windows ``S`` apart
    leave no gap, ``A <= l_0 <= A + S`` serves ``A`` and ``l_n >= B`` serves ``B`` (sound).
    ``l_0 = A + lo + phase (S - lo)`` with ``lo = B - A - S`` when that is in ``[0, S]``: then
    two windows do whatever the phase (``l_1 >= B``), fewer visits than an early phase needs.
    Unlike :func:`~stlctl.stl.schedule.patrols.chain` the last window is not pulled back to
    ``B``: the phase is kept to the end, so robots of different phases stay apart there too."""
    S = E - W
    lo = B - A - S if 0 <= B - A - S <= S else 0
    l = A + lo + round(phase * (S - lo))  # noqa: E741
    out = [(l, l + W)]
    while l < B:
        l += S  # noqa: E741
        out.append((l, l + W))
    return out


def _conjuncts_text(text: str) -> list[str]:
    """A sub-task text's top-level conjuncts, each as text."""
    from stlctl.stl.parser import parse

    return [format_formula(c) for c in conjuncts(parse(text))]


def _park(split: _Split, T: float, tau: float) -> None:
    """Parking (module doc): rewrite the own tasks of robots in a crowded region."""
    split.tau = tau
    from stlctl.stl.parser import parse

    reach = {r: _reach_only(split, r) for r in split.own}
    crowd: dict[str, int] = {}
    for texts in split.own.values():
        seen: set[str] = set()
        for text in texts:
            try:
                seen |= {format_formula(s.phi) for s in subtasks(parse(text), tau)}
            except FragmentError:
                continue
        for key in seen:
            crowd[key] = crowd.get(key, 0) + 1
    k_T = round(T / tau)
    k_hold = k_T - max(1, round(PARK_HOLD / tau))
    k_cut = k_hold - max(1, round(PARK_LEAD / tau))
    for r, subs in reach.items():
        if not subs or max(crowd[format_formula(s.phi)] for s in subs) < PARK_CROWD:
            continue
        if any(s.I[0] > k_cut for s in subs) or k_cut <= 0:
            continue  # no room before the park window: leave the robot as it is
        goals: list[Formula] = []
        texts: list[str] = []
        for s in subs:
            hi = min(s.I[1], k_cut)
            texts.append(format_formula(Eventually(_iv(s.I[0], hi, tau), s.phi)))
            if all(format_formula(g) != format_formula(s.phi) for g in goals):
                goals.append(s.phi)
        away = goals[0] if len(goals) == 1 else Or(tuple(goals))
        park = Always(_iv(k_hold, k_T, tau), Not(away))
        texts.append(format_formula(park))
        split.own[r] = texts
        split.notes.append(
            f"robot {r}: reach tasks by {_secs(k_cut, tau):g} s, then parks outside its goals "
            f"({format_formula(park)}): {PARK_CROWD}+ robots share a goal (a strengthening)"
        )


def _branch(f: Formula, index: int, tau: float, src: str, robot: str, split: _Split) -> Formula:
    """A robot's own disjunction of sub-task conjunctions (Branch, issue 23) strengthened to
    one branch, the ``index``-th robot's taking branch ``index mod n`` so that a team under
    one spec spreads over the branches; ``f`` itself when it is in the fragment already or
    a branch is not."""
    if not isinstance(f, Or):
        return f
    try:
        subtasks(f, tau)
        return f
    except FragmentError:
        pass
    for c in f.children:
        try:
            subtasks(c, tau)
        except FragmentError:
            return f
    pick = f.children[index % len(f.children)]
    split.notes.append(
        f"robot {robot}: {src!r} strengthened to its branch {format_formula(pick)!r} "
        "(branches spread over the team)"
    )
    return pick


def _classify(raw: Formula, order: int, tau: float, split: _Split) -> None:
    """One top-level conjunct: a robot's own, an allocation, an exact split or a joint task."""
    src = format_formula(raw)
    rs = robots_of(raw)
    if not rs:
        if isinstance(raw, Const) and raw.value:
            return
        raise FragmentError(f"sub-task {src!r} names no robot; atoms are robot.region")
    if len(rs) == 1:
        r = next(iter(rs))
        bare = _branch(strip_robot(raw), list(split.own).index(r), tau, src, r, split)
        split.own[r].append(format_formula(bare))
        try:
            subs = subtasks(bare, tau)
        except FragmentError:
            subs = []  # beyond the fragment: the robot's own planner strengthens it
        for s in subs:
            split.add(s, order, "own", (r, s))
        return
    try:
        subs = subtasks(raw, tau)
    except FragmentError as exc:
        raise FragmentError(
            f"sub-task {src!r} names robots {', '.join(sorted(rs))}: a sub-task across "
            f"robots must be in the planning fragment ({exc})"
        ) from None
    if len(subs) != 1:  # pragma: no cover - one top-level conjunct is one sub-task
        raise FragmentError(f"sub-task {src!r} cannot be split by robot")
    sub = subs[0]
    if sub.kind == Kind.U:
        split.add(sub, order, "until", (src, sub, *_until_parts(sub, src)))
        split.notes.append(
            f"{src!r}: the until's time fixed (its left side held by its robots up to it, "
            "its right side reached by then; a strengthening)"
        )
        return
    if isinstance(sub.phi, Or):
        split.add(sub, order, "alloc", (src, sub, _group(sub.phi.children, src, "disjunction")))
        return
    if not isinstance(sub.phi, And):  # pragma: no cover - an atom or its negation names one
        raise FragmentError(f"sub-task {src!r} cannot be split by robot")
    parts = _group(sub.phi.children, src, "conjunction")
    if sub.kind == Kind.G:
        for r, p in parts.items():
            split.own[r].append(format_formula(strip_robot(_with_phi(sub, p))))
        split.notes.append(f"{src!r} split exactly into one G per robot")
    elif sub.kind == Kind.GF:
        assert sub.I2 is not None
        if sub.I2[0] == sub.I2[1]:  # G[a,b] F[c,c] is G[a+c,b+c]: exactly one G per robot
            lo, hi = sub.ati
            for r, p in parts.items():
                split.own[r].append(format_formula(Always(_iv(lo, hi, tau), strip_robot(p))))
            split.notes.append(f"{src!r} split exactly into one G per robot")
        else:
            split.add(sub, order, "meet", (src, sub, parts))
            first, every = _secs(sub.I[0] + sub.I2[1], tau), _secs(sub.I2[1] - sub.I2[0], tau)
            split.notes.append(
                f"{src!r}: meetings at fixed times, the first at {first:g} s and every "
                f"{every:g} s after (a strengthening)"
            )
    else:
        split.add(sub, order, "joint", (src, sub, parts))


def _per_robot(f: Formula, src: str, what: str) -> dict[str, Formula]:
    """A state formula of an until split by robot: one robot's, or a conjunction of parts
    naming one robot each (``{}`` for a formula naming none, such as ``true``)."""
    rs = robots_of(f)
    if len(rs) <= 1:
        return {next(iter(rs)): f} if rs else {}
    if not isinstance(f, And):
        raise FragmentError(
            f"sub-task {src!r}: the until's {what} names robots {', '.join(sorted(rs))} "
            "but is not a conjunction of one part per robot; not supported yet"
        )
    return _group(f.children, src, "conjunction")


def _until_parts(sub: SubTask, src: str) -> tuple[dict[str, Formula], dict[str, Formula]]:
    """The until's φ1 (held before) and φ2 (reached) split by robot (module doc)."""
    assert sub.phi1 is not None
    before = _per_robot(sub.phi1, src, "left side")
    reach = _per_robot(sub.phi, src, "right side")
    if not reach:
        raise FragmentError(f"sub-task {src!r}: the until's right side names no robot")
    return before, reach


def assign(team: TeamMission) -> Assignment:
    """:func:`decompose_team` for a :class:`~stlctl.team.mission.TeamMission`."""
    return decompose_team(
        team.formula,
        team.tau,
        starts={r: (rb.start[0], rb.start[1]) for r, rb in team.robots.items()},
        v_max={r: rb.v_max for r, rb in team.robots.items()},
        regions=team.regions,
        workspace=team.workspace.geom,
        obstacles=team.obstacles,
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
