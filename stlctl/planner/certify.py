"""Certificates of infeasibility: proofs, from the *original* spec, that no trajectory exists.

``infeasible`` is reported only with a :class:`Certificate` from :func:`certify`; every other
failure is ``unsolved``.  A certificate must hold for every trajectory ``stlctl check`` could
accept (sampled at the mission's ``tau``, from the robot's start, covering the horizon), so it
is derived from necessary conditions of the spec itself, never from one strengthening or
decomposition of it, and with the geometry ``check`` uses, never the planner's:

- obstacles grown by the robot's radius only (no ``optimizer.margin``), regions as drawn (not
  shrunk), the real largest ``|v|`` (not ``planner.speed_margin`` times it);
- every set is taken a little larger than exact (:data:`EPS`), and closed boundaries count as
  inside both ``p`` and ``!p`` (robustness 0 satisfies both), so rounding can only lose a
  certificate, never make a wrong one.

**Obligations.**  Each top-level conjunct gives "the robot is in region R at some sample time
``<= late``": ``F[a,b] s`` -> ``(R(s), b)``; ``G[a,b] s`` -> ``(R(s), a)``; nested operators
add up (``F[a,b] G[c,d] s`` -> ``(R(s), b + c)``, ``G[a,b] F[c,d] s`` -> ``(R(s), a + d)``);
``s1 U[a,b] s2`` -> ``(R(s1 & s2), b)`` with ``s1`` held from 0 on; a disjunction -> the union of
one obligation per branch at the later deadline; ``!`` is pushed through ``F``/``G`` and
gives nothing past an until; R of a state formula from the atoms by intersection, union and
complement (eq. 1).

**Walls.**  A top-level ``G[0,b] s`` of the original spec keeps every sample in R(s) up to
``b``; for an obligation due by ``late <= b`` the path runs in the free space within half a
step's travel (``v_max tau / 2``) of R(s) (samples inside, the segments between them at most
that far out), so the target must be in the start's connected part of that set.

**Tests** per obligation (in this order): the target meets no free point (``empty``); it lies
in another connected part of the free space, with or without the walls (``disconnected``);
it is further from the start than ``v_max * late``, straight or by a lower bound through the
free space (:mod:`.geodesic`) (``too_far``, or ``start_outside`` when ``late = 0``).

**Teams.**  An atom ``r.p`` constrains robot ``r`` only; a disjunction across robots (an
allocation ``F[0,9] (r1.s | r2.s)``) gives "some robot meets its part", proved only when
every robot's part fails.  Robots constrain each other only by separation, which can only
make a spec harder, so a proof per robot holds for the team.

What no obligation covers (an until past its first, a negated until, schedules that no
planner strengthening fits) gives no certificate: the result is then ``unsolved``.  In
particular :class:`~stlctl.stl.schedule.Unschedulable` is not a proof: it says that no
schedule of the planner's family (of bounded size) fits, not that no trajectory exists.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from stlctl.errors import StlNodeError
from stlctl.geometry import Shape
from stlctl.planner.geodesic import DistanceField, distance_field
from stlctl.planner.wording import apart
from stlctl.stl.ast import (
    Always,
    And,
    Atom,
    Const,
    Eventually,
    Formula,
    Implies,
    Not,
    Or,
    Until,
    atoms,
    fmt_time,
    format_formula,
    is_state_formula,
)
from stlctl.stl.fragment import conjuncts, nnf, push_negation

EPS = 1e-3
"""m: every set is grown (obstacles shrunk) by this much before a test, far more than the
tolerances of ``check`` (1e-6 - 1e-7 m) and shapely's rounding."""
SPEED_SLACK = 1e-3
"""Relative slack on ``v_max`` (``check`` allows 1e-4 on speeds from positions)."""
STEP_SLACK = 1e-5
"""m per step: more than ``check`` lets a step's eq. (23) residual add (1e-6 per coordinate)."""
GEODESIC_FROM = 0.25
"""The way through the free space is bounded (~0.05 s each) only for targets at least this
fraction of ``v_max * late`` away in a straight line."""
MAX_BRANCH_COMBOS = 16
"""Obligations of a disjunction: at most this many choices of one obligation per branch."""

KINDS = ("empty", "disconnected", "too_far", "start_outside")
"""The certificate kinds (``report.json`` ``certificate.kind``)."""

Key = str | None
"""A robot's name in a team, ``None`` for the one robot of a mission."""
Locate = Callable[[str], tuple[Key, Shape] | None]
"""Atom name -> (the robot it is about, the region it names), or ``None`` (an atom that
constrains no robot: gives no obligation)."""


@dataclass(frozen=True)
class Certificate:
    """Why no trajectory meets the spec: ``kind`` (one of :data:`KINDS`), the top-level
    ``subtask`` of the original spec it is about, a ``message`` and, for teams, the robot."""

    kind: str
    subtask: str
    message: str
    robot: str | None = None

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"kind": self.kind, "subtask": self.subtask}
        if self.robot is not None:
            out["robot"] = self.robot
        out["message"] = self.message
        return out


@dataclass(frozen=True)
class RobotGeometry:
    """What a certificate may use about one robot: the mission's workspace, obstacles and
    regions, the robot's start, radius and largest ``|v|``, and ``tau``."""

    workspace: BaseGeometry
    obstacles: tuple[Shape, ...]
    regions: Mapping[str, Shape]
    start: tuple[float, float]
    radius: float
    v_max: float
    tau: float


@dataclass(frozen=True)
class _Ob:
    """Some robot ``k`` of ``parts`` is in ``parts[k]`` at a sample time ``<= late`` (s) (one
    part: that robot must), having stayed in its ``holds`` regions from t = 0 until then;
    ``what`` is the formula of the regions."""

    parts: Mapping[Key, BaseGeometry]
    late: float
    what: str
    holds: tuple[tuple[Key, BaseGeometry, str], ...] = ()


@dataclass(frozen=True)
class _Wall:
    region: BaseGeometry  # R(s), exact (a little grown)
    until: float
    what: str


class _Regions:
    """R(s) of state formulas for one robot, a little larger than exact (module doc)."""

    def __init__(self, workspace: BaseGeometry, locate: Locate, keys: Iterable[Key]) -> None:
        self.universe = workspace.buffer(EPS)
        self.locate = locate
        self.keys = tuple(keys)
        self.cache: dict[tuple[str, Key], BaseGeometry] = {}

    def robots(self, s: Formula) -> set[Key]:
        """The robots the atoms of state formula ``s`` constrain."""
        return {hit[0] for n in atoms(s) if (hit := self.locate(n)) is not None}

    def of(self, s: Formula, key: Key) -> BaseGeometry:
        """R(s) for robot ``key`` (atoms about other robots: the whole workspace)."""
        ck = (format_formula(s), key)
        if ck not in self.cache:
            self.cache[ck] = self._go(nnf(s), key)
        return self.cache[ck]

    def _shape(self, name: str, key: Key) -> Shape | None:
        hit = self.locate(name)
        return hit[1] if hit is not None and hit[0] == key else None

    def _go(self, g: Formula, key: Key) -> BaseGeometry:
        match g:
            case Const(value=v):
                return self.universe if v else Polygon()
            case Atom(name=n):
                shape = self._shape(n, key)
                return self.universe if shape is None else shape.outer(EPS)
            case Not(child=Atom(name=n)):
                shape = self._shape(n, key)
                if shape is None:
                    return self.universe
                return self.universe.difference(shape.inner.buffer(-EPS))
            case And(children=cs):
                out = self._go(cs[0], key)
                for c in cs[1:]:
                    out = out.intersection(self._go(c, key))
                return out
            case Or(children=cs):
                return shapely.union_all([self._go(c, key) for c in cs])
        raise StlNodeError(f"not a state formula in NNF: {g!r}")


def _shift(obs: Iterable[_Ob], by: float, keep_holds: bool) -> list[_Ob]:
    return [_Ob(o.parts, o.late + by, o.what, o.holds if keep_holds else ()) for o in obs]


def _either(per: Sequence[list[_Ob]]) -> list[_Ob]:
    """Obligations of a disjunction: one obligation of each branch, merged (some robot meets
    its part of some branch: per robot the union), at the latest deadline."""
    if not per or any(not p for p in per):
        return []
    out = []
    for combo in itertools.islice(itertools.product(*per), MAX_BRANCH_COMBOS):
        parts: dict[Key, list[BaseGeometry]] = {}
        for o in combo:
            for k, g in o.parts.items():
                parts.setdefault(k, []).append(g)
        merged = {k: shapely.union_all(gs) for k, gs in parts.items()}
        what = " | ".join(f"({o.what})" for o in combo)
        out.append(_Ob(merged, max(o.late for o in combo), what))
    return out


def obligations(f: Formula, regions: _Regions) -> list[_Ob]:
    """Necessary "in R by ``late``" conditions of ``f`` at t = 0 (module doc)."""
    if is_state_formula(f):
        keys = regions.robots(f)
        if not keys:
            if nnf(f) == Const(False):  # no robot can make false hold
                return [_Ob(dict.fromkeys(regions.keys, Polygon()), 0.0, "false")]
            return []
        if len(keys) == 1:
            (k,) = keys
            return [_Ob({k: regions.of(f, k)}, 0.0, format_formula(f))]
        f = nnf(f)  # several robots: split at & and | below
    match f:
        case And(children=cs):
            return [o for c in cs for o in obligations(c, regions)]
        case Or(children=cs):
            return _either([obligations(c, regions) for c in cs])
        case Implies(left=lhs, right=rhs):
            return obligations(Or((push_negation(Not(lhs)), rhs)), regions)
        case Not():
            pushed = push_negation(f)
            return [] if isinstance(pushed, Not) else obligations(pushed, regions)
        case Eventually(interval=iv, child=c):
            return _shift(obligations(c, regions), iv.b, keep_holds=False)
        case Always(interval=iv, child=c):
            return _shift(obligations(c, regions), iv.a, keep_holds=iv.a == 0)
        case Until(interval=iv, left=lhs, right=rhs):
            out = list(obligations(lhs, regions))  # lhs holds at t = 0
            keys = regions.robots(And((lhs, rhs))) if is_state_formula(And((lhs, rhs))) else None
            if keys is not None and len(keys) == 1:
                (k,) = keys
                hold = regions.of(lhs, k)
                both = regions.of(rhs, k).intersection(hold)
                what = format_formula(And((lhs, rhs)))
                out.append(_Ob({k: both}, iv.b, what, ((k, hold, format_formula(lhs)),)))
            else:
                out.extend(_shift(obligations(rhs, regions), iv.b, keep_holds=False))
            return out
    raise StlNodeError(f"obligations: not an STL node kind: {f!r}")


def _walls(formula: Formula, regions: _Regions) -> dict[Key, list[_Wall]]:
    """Top-level ``G[0,b] s`` conjuncts of the spec (``s`` split at ``&``): R(s) required of
    the one robot ``s`` names on ``[0, b]``."""
    out: dict[Key, list[_Wall]] = {}
    for c in conjuncts(formula):
        if not (isinstance(c, Always) and c.interval.a == 0 and is_state_formula(c.child)):
            continue
        body = nnf(c.child)
        for part in body.children if isinstance(body, And) else (body,):
            keys = regions.robots(part)
            if len(keys) == 1:
                (k,) = keys
                wall = _Wall(regions.of(part, k), c.interval.b, format_formula(part))
                out.setdefault(k, []).append(wall)
    return out


def _free(geo: RobotGeometry) -> BaseGeometry:
    """The workspace eroded by the radius minus the obstacles grown by it, both by ``EPS``
    less (a superset of the points ``check`` lets the robot's centre be at)."""
    grow = geo.radius - EPS
    ws = geo.workspace.buffer(-grow) if grow > 0 else geo.workspace.buffer(EPS)
    if geo.obstacles:
        grown = shapely.union_all([o.inner.buffer(grow) for o in geo.obstacles])
        if not grown.is_empty:
            ws = ws.difference(grown)
    return ws


def _start_part(space: BaseGeometry, start: np.ndarray) -> BaseGeometry | None:
    """The connected parts of ``space`` within ``EPS`` of ``start`` (``None``: none is)."""
    pt = shapely.points(start)
    parts = [
        g
        for g in getattr(space, "geoms", [space])
        if not g.is_empty and float(shapely.distance(g, pt)) <= EPS
    ]
    if not parts:
        return None
    return shapely.union_all(parts)


class _Robot:
    """The tests of one robot's parts of obligations (its free space, walls, distances)."""

    def __init__(self, geo: RobotGeometry, walls: list[_Wall]) -> None:
        self.geo = geo
        self.free = _free(geo)
        self.start = np.asarray(geo.start, dtype=float)
        self.hop = geo.v_max * (1 + SPEED_SLACK) * geo.tau + STEP_SLACK
        self.walls = walls
        self.parts: dict[tuple[str, ...], BaseGeometry | None] = {}
        self.fields: dict[tuple[str, ...], DistanceField | None] = {}

    def field(self, limits: Sequence[tuple[BaseGeometry, str]]) -> DistanceField | None:
        key = tuple(sorted({w for _, w in limits}))
        if key not in self.fields:
            part = self.part(limits)
            self.fields[key] = None if part is None else distance_field(part, self.start)
        return self.fields[key]

    def part(self, limits: Sequence[tuple[BaseGeometry, str]]) -> BaseGeometry | None:
        """The start's connected part of the free space within half a step of every limit."""
        key = tuple(sorted({w for _, w in limits}))
        if key not in self.parts:
            space = self.free
            for region, _ in limits:
                space = space.intersection(region.buffer(self.hop / 2 + EPS))
            self.parts[key] = _start_part(space, self.start)
        return self.parts[key]

    def reach(self, late: float) -> float:
        """The furthest a sample at ``late`` can be from the start (with ``check``'s
        tolerances: speed, eq. (23) residual per step, start)."""
        steps = late / self.geo.tau
        return self.geo.v_max * (1 + SPEED_SLACK) * late + STEP_SLACK * (steps + 1) + EPS

    def test(
        self,
        region: BaseGeometry,
        late: float,
        what: str,
        holds: Sequence[tuple[BaseGeometry, str]],
    ) -> tuple[str, str] | None:
        """``(kind, why)`` when this robot cannot be in ``region`` by ``late``, else ``None``."""
        limits = [(w.region, w.what) for w in self.walls if w.until >= late - 1e-9]
        limits += list(holds)
        target = region.intersection(self.free)
        when = f"by t = {fmt_time(late)} s" if late > 0 else "at t = 0"
        if target.is_empty:
            return "empty", f"the robot must be in {what} {when}, but no free point is in it"
        for lim, _ in limits:
            target = target.intersection(lim)
        names = ", ".join(sorted({w for _, w in limits}))
        if target.is_empty:
            return "empty", (
                f"the robot must be in {what} {when} and, until then, in {names} "
                "(G from t = 0), but no free point is in both"
            )
        chosen: list[tuple[BaseGeometry, str]] = []
        for lim in ([], limits) if limits else ([],):
            part = self.part(lim)
            if part is None:
                break  # the start is outside a wall: the distance test below says so
            if target.intersection(part).is_empty:
                if lim:
                    return "disconnected", (
                        f"{what} (required {when}) is walled off from the start by G {names}, "
                        "which the spec requires from t = 0 until then"
                    )
                return "disconnected", (
                    f"{what} (required {when}) lies in another connected part of the free "
                    "space than the start"
                )
            chosen = lim
        part = self.part(chosen)
        if part is None:
            return None  # the start is not in the free space: no proof from here
        inside = target.intersection(part)
        d = float(shapely.distance(inside, shapely.points(self.start)))
        reach = self.reach(late)
        way = "from the start"
        if GEODESIC_FROM * reach < d <= reach:  # the way round may be too long
            field = self.field(chosen)
            if field is not None:
                lower = field.to(inside)
                if lower > d:
                    d, way = lower, "from the start through the free space (at least)"
        if d <= reach:
            return None
        if late <= 0:
            return "start_outside", (
                f"the robot must be in {what} from t = 0, but the start is {d:.3g} m from it"
            )
        far, near = apart(d, self.geo.v_max * late, 3, "g")
        return "too_far", (
            f"the robot must be in {what} {when}, but it is {far} m {way}, further than "
            f"v_max x {fmt_time(late)} s = {near} m"
        )


def certify_formula(
    formula: Formula, robots: Mapping[Key, RobotGeometry], locate: Locate
) -> Certificate | None:
    """The first top-level conjunct of ``formula`` that no trajectory (of the robots:
    ``{None: geometry}`` for one) meets, as a :class:`Certificate`, else ``None`` (no proof
    found: the spec may still be infeasible)."""
    any_geo = next(iter(robots.values()))
    regions = _Regions(any_geo.workspace, locate, robots)
    walls = _walls(formula, regions)
    tests = {k: _Robot(g, walls.get(k, [])) for k, g in robots.items()}
    for c in conjuncts(formula):
        for ob in obligations(c, regions):
            found = _test(ob, tests)
            if found is not None:
                kind, why, robot = found
                return Certificate(kind, format_formula(c), why, robot)
    return None


def _test(ob: _Ob, tests: Mapping[Key, _Robot]) -> tuple[str, str, Key] | None:
    """(kind, why, robot) when no robot of ``ob`` can meet its part, else ``None``."""
    found: list[tuple[Key, str, str]] = []
    for k, region in ob.parts.items():
        if k not in tests:
            return None
        holds = [(g, w) for hk, g, w in ob.holds if hk == k]
        res = tests[k].test(region, ob.late, ob.what, holds)
        if res is None:
            return None
        found.append((k, *res))
    if not found:
        return None
    if len(found) == 1:
        k, kind, why = found[0]
        return kind, (why if k is None else f"robot '{k}': {why}"), k
    kinds = {kind for _, kind, _ in found}
    kind = (
        kinds.pop() if len(kinds) == 1 else "disconnected" if "disconnected" in kinds else "too_far"
    )
    whys = "; ".join(f"robot '{k}': {why}" for k, _, why in found)
    return kind, f"no robot can: {whys}", None


def mission_geometry(mission: Any, robot: Any = None) -> RobotGeometry:
    """The :class:`RobotGeometry` of a one-robot mission (or of ``robot`` in a team)."""
    rb = mission.robot if robot is None else robot
    return RobotGeometry(
        workspace=mission.workspace.geom,
        obstacles=tuple(mission.obstacles),
        regions=dict(mission.regions),
        start=(float(rb.start[0]), float(rb.start[1])),
        radius=float(rb.radius),
        v_max=float(rb.v_max),
        tau=float(mission.tau),
    )


def certify(mission: Any) -> Certificate | None:
    """:func:`certify_formula` for a one-robot :class:`~stlctl.mission.Mission` (its
    original ``formula``)."""

    def locate(name: str) -> tuple[Key, Shape] | None:
        shape = mission.regions.get(name)
        return None if shape is None else (None, shape)

    return certify_formula(mission.formula, {None: mission_geometry(mission)}, locate)


__all__ = [
    "EPS",
    "KINDS",
    "Certificate",
    "RobotGeometry",
    "certify",
    "certify_formula",
    "mission_geometry",
    "obligations",
]
