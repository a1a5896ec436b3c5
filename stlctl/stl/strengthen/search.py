"""Candidates: the rules' alternatives combined over the user's conjuncts, each scheduled
(:func:`stlctl.stl.schedule.schedules`), cheapest first, with obvious contradictions dropped."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, replace

from stlctl.errors import FragmentError
from stlctl.stl.ast import And, Atom, Eventually, Formula, Not, format_formula
from stlctl.stl.fragment import Kind, SubTask, conjuncts, nnf, steps, subtasks
from stlctl.stl.lazy import Lazy, by_rank, diagonal
from stlctl.stl.schedule import Schedule, Unschedulable, schedules
from stlctl.stl.schedule.patrols import VisitOrder
from stlctl.stl.strengthen.base import Prefer, Stream, iterate
from stlctl.stl.strengthen.rules import Rules

MAX_TRIES = 200
"""Candidates examined at most while looking for the first usable one."""


@dataclass(frozen=True)
class Candidate:
    """One strengthening: ``formula`` (in the fragment) implies the spec.

    ``subtasks`` are its sub-tasks of eq. (4c), satisfying Assumption 2, each ``source`` the
    user's top-level conjunct it came from; ``exact`` when ``formula`` is the spec itself;
    ``requires`` state formulas whose regions must be non-empty for it to be plannable.
    """

    formula: Formula
    subtasks: tuple[SubTask, ...]
    description: str
    exact: bool
    requires: tuple[Formula, ...] = ()

    def to_dict(self) -> dict[str, object]:
        return {
            "formula": format_formula(self.formula),
            "description": self.description,
            "exact": self.exact,
            "subtasks": [str(s) for s in self.subtasks],
            "requires": [format_formula(r) for r in self.requires],
        }


def _literals(phi: Formula) -> set[tuple[str, bool]] | None:
    """A state formula's literals when it is a conjunction of literals, else ``None``."""
    f = nnf(phi)
    items = f.children if isinstance(f, And) else (f,)
    out: set[tuple[str, bool]] = set()
    for x in items:
        if isinstance(x, Atom):
            out.add((x.name, True))
        elif isinstance(x, Not) and isinstance(x.child, Atom):
            out.add((x.child.name, False))
        else:
            return None
    return out


def contradiction(subs: Sequence[SubTask]) -> str | None:
    """An obvious clash (``G_I !p`` with ``F_J p``, ``J ⊆ I``; or two ``G`` on one time with
    ``p`` and ``!p``), else ``None``: a cheap check that needs no geometry."""
    gs = [(s, _literals(s.phi)) for s in subs if s.kind == Kind.G]
    for s in subs:
        lits = _literals(s.phi)
        if lits is None:
            continue
        if any((n, not v) in lits for n, v in lits):
            return f"{s}, a region and its complement at once"
        neg = {(n, not v) for n, v in lits}
        for g, glits in gs:
            if g is s or not glits or not (neg & glits):
                continue
            (a, b), (c, d) = g.I, s.ati
            if s.kind == Kind.G and max(a, c) <= min(b, d):
                return f"both {g} and {s}"
            if s.kind in (Kind.F, Kind.FG) and a <= c and d <= b:
                return f"both {g} and {s}"
    return None


def _visits(s: SubTask) -> list[tuple[Formula, int, int]]:
    """Windows ``(ψ, a, b)`` (steps) in each of which ``s`` needs the robot in ``R(ψ)`` at
    least once: ``F_I ψ`` in ``I``; ``F_I G_J ψ`` in ``I ⊕ J.a``; ``G_I F_J ψ`` once in each
    of the disjoint windows ``[t + J.a, t + J.b]``, ``t = I.a, I.a + |J|, ...`` (each ``t`` of
    ``I`` needs a visit in its own); an until's φ2 in its window."""
    a, b = s.I
    match s.kind:
        case Kind.F:
            return [(s.phi, a, b)]
        case Kind.FG if s.I2 is not None:
            return [(s.phi, a + s.I2[0], b + s.I2[0])]
        case Kind.GF if s.I2 is not None:
            c, d = s.I2
            width = max(d - c, 1)
            return [(s.phi, t + c, t + d) for t in range(a, b + 1, width)]
        case Kind.U if s.I2 is not None:
            return [(s.phi, max(a, s.I2[0]), s.I2[1])]
    return []


def _holds(s: SubTask) -> list[tuple[Formula, int, int]]:
    """Windows ``(φ, a, b)`` throughout which ``s`` needs the robot in ``R(φ)``."""
    if s.kind == Kind.G:
        return [(s.phi, *s.I)]
    if s.kind == Kind.U and s.phi1 is not None:
        return [(s.phi1, s.I[0], s.I[0])]
    return []


def _covered(lo: int, hi: int, spans: Sequence[tuple[int, int]]) -> bool:
    """Whether the closed intervals ``spans`` cover ``[lo, hi]`` (as real intervals)."""
    at = lo
    for c, d in sorted(spans):
        if c > at:
            return False
        at = max(at, d)
        if at >= hi:
            return True
    return at >= hi


def disjoint_clash(subs: Sequence[SubTask], meets: Callable[[Formula], bool]) -> str | None:
    """A clash that needs the map, else ``None``: two ``G`` at one time whose regions do not
    meet, or a window in which a sub-task needs a visit of ``R(ψ)`` that ``G`` sub-tasks of
    regions disjoint from ``R(ψ)`` cover entirely (e.g. ``G[0,30] charger`` and ``F[0,30]
    spot`` with the spot outside the charger).  Sound: no trajectory (continuous or
    sampled) satisfies such a conjunction with positive robustness.  ``meets(φ)`` says
    whether ``R(φ)`` is non-empty; with the map's :func:`~stlctl.regions.region_of` (as for
    ``requires``) regions that share only an edge or a point count as apart, which the
    planner's margin inside regions could not use anyway."""
    seen: dict[str, bool] = {}

    def apart(x: Formula, y: Formula) -> bool:
        key = format_formula(And((x, y)))
        if key not in seen:
            seen[key] = not meets(And((x, y)))
        return seen[key]

    holds = [(g, h) for g in subs for h in _holds(g)]
    for i, (g, (x, a, b)) in enumerate(holds):
        for g2, (y, c, d) in holds[i + 1 :]:
            if max(a, c) <= min(b, d) and apart(x, y):
                return f"both {g} and {g2}, whose regions do not meet"
    for s in subs:
        for y, lo, hi in _visits(s):
            spans = [(a, b) for g, (x, a, b) in holds if g is not s and apart(x, y)]
            if spans and _covered(lo, hi, spans):
                return f"{s} while sub-tasks of regions apart from it hold throughout its window"
    return None


def strengthenings(
    formula: Formula,
    tau: float,
    prefer: Prefer | None = None,
    meets: Callable[[Formula], bool] | None = None,
) -> Iterator[Candidate]:
    """Lazily, cheapest first, conjunctions in the fragment that imply ``formula`` (see the
    module docstring for how to use them).  ``prefer`` orders a disjunction's branches (a
    cost of each branch's sub-tasks, e.g. :func:`stlctl.planner.travel.branch_cost`; default
    spec order).  ``meets(φ)`` says whether ``R(φ)`` is non-empty on the map (default
    ``prefer.meets`` when ``prefer`` has one): candidates whose sub-tasks clash there
    (:func:`disjoint_clash`) are dropped; ``prefer.visit_order``, when it has one, orders the
    plain visits a patrols' cycle spreads (:func:`stlctl.stl.schedule.patrols.spread`).
    Raises at once :class:`FragmentError` naming the sub-formula with no known
    strengthening, or :class:`Unschedulable`."""
    if meets is None:
        meets = getattr(prefer, "meets", None)
    order = getattr(prefer, "visit_order", None)
    user = conjuncts(formula)
    windows = [
        (steps(u.interval.a, tau), steps(u.interval.b, tau))
        for u in user
        if isinstance(u, Eventually) and u.interval.b > u.interval.a
    ]
    b = Rules(tau, windows, prefer)
    per = [b.stream(lambda u=u: b.at(0, u)) for u in user]
    sources = [format_formula(u) for u in user]
    try:  # in the fragment and Assumption 2 as written: that first, as subtasks() plans it
        exact = Candidate(formula, tuple(subtasks(formula, tau)), "the spec as written", True)
    except FragmentError:
        pass
    else:
        return _after_exact(exact, _candidates(b, formula, user, sources, per, meets, order))
    for s in per:
        s.get(0)  # FragmentError naming the sub-formula
    gen = _candidates(b, formula, user, sources, per, meets, order)
    first: Candidate | None = None
    failures: list[Exception] = []
    for item in itertools.islice(gen, MAX_TRIES):
        if isinstance(item, Candidate):
            first = item
            break
        failures.append(item)
    if first is None:
        frag = [e for e in failures if isinstance(e, FragmentError)]
        if frag and len(frag) == len(failures):
            raise frag[0]
        why = str(failures[0]) if failures else "no candidate"
        raise Unschedulable(f"no strengthening of the spec can be planned: {why}", tuple(sources))
    return _usable(first, gen)


def _after_exact(first: Candidate, gen: Iterator[Candidate | Exception]) -> Iterator[Candidate]:
    yield first
    seen = [str(x) for x in first.subtasks]
    try:
        for c in gen:
            if isinstance(c, Candidate) and [str(x) for x in c.subtasks] != seen:
                yield replace(c, exact=False)
    except FragmentError:
        return


def _usable(first: Candidate, gen: Iterator[Candidate | Exception]) -> Iterator[Candidate]:
    yield first
    for c in gen:
        if isinstance(c, Candidate):
            yield c


def _candidates(
    b: Rules,
    formula: Formula,
    user: list[Formula],
    sources: list[str],
    per: list[Stream],
    meets: Callable[[Formula], bool] | None = None,
    order: VisitOrder | None = None,
) -> Iterator[Candidate | Exception]:
    """Candidates, or the reason (an exception) for each alternative that gave none."""
    seen: set[str] = set()
    alts = Lazy(_with_sources(per, sources))

    def scheduled(item: tuple[tuple[Formula, ...], ...]) -> Iterator[Candidate | Exception]:
        parts, srcs, notes = item
        try:
            for sch in schedules(parts, b.tau, srcs, order):
                yield _candidate(sch, user, notes)
        except (Unschedulable, FragmentError) as exc:
            yield exc

    groups = Lazy(Lazy(scheduled(item)) for item in iterate(alts))
    for item in by_rank(groups):
        if isinstance(item, Candidate):
            key = format_formula(item.formula)
            if key in seen:
                continue
            seen.add(key)
            clash = None if item.exact else contradiction(item.subtasks)
            if clash is None and meets is not None and not item.exact:
                clash = disjoint_clash(item.subtasks, meets)
            if clash is not None:
                yield Unschedulable(f"it would need {clash} (an obvious contradiction)")
                continue
        yield item


def _with_sources(
    per: list[Stream], sources: list[str]
) -> Iterator[tuple[tuple[Formula, ...], tuple[str, ...], tuple[str, ...]]]:
    for combo in diagonal(per):
        parts: list[Formula] = []
        srcs: list[str] = []
        notes: list[str] = []
        for alt, src in zip(combo, sources, strict=True):
            parts.extend(alt.parts)
            srcs.extend([src] * len(alt.parts))
            notes.extend(alt.notes)
        yield tuple(parts), tuple(srcs), tuple(notes)


def _candidate(sch: Schedule, user: list[Formula], notes: tuple[str, ...]) -> Candidate:
    subs = tuple(sch.subtasks())
    exact = sch.exact and sch.conjuncts == tuple(user)
    desc = "; ".join([*notes, *([sch.description] if sch.description else [])])
    if exact:
        desc = "the spec as written"
    elif not desc:
        desc = "the spec, rewritten: " + format_formula(sch.formula)
    return Candidate(sch.formula, subs, desc, exact, sch.requires)
