"""Strengthening to the fragment: any STL spec -> conjunctions in eq. (4) that imply it.

**How to use it** (docs/design.md, "Beyond the fragment")::

    for cand in strengthenings(formula, tau):  # FragmentError at once if none is known
        if any region of cand.requires is empty: skip it (it cannot be planned)
        plan cand.subtasks                     # eq. (4) sub-tasks satisfying Assumption 2
        monitor the trajectory against the ORIGINAL ``formula`` (never ``cand.formula``)
        stop at the first candidate whose trajectory satisfies the original spec

    (report each one tried with ``cand.to_dict()`` and why it failed; when all candidates were
    skipped for an empty ``requires`` region, say ``infeasible`` naming that region.)

Candidates come lazily, cheapest first; the first is the spec itself (``exact``) when it is
already in the fragment and satisfies Assumption 2.  Each one *implies* the spec (a trace
satisfying ``cand.formula`` satisfies ``formula``, at any sampling whose period divides
``tau``), so the result is sound whichever candidate plans; monitoring the original spec is
the final guard.  ``cand.description`` says in a few words what was strengthened (for
``report.json`` and ``decompose --json``).  Raises :class:`FragmentError` naming the
sub-formula (and its column) when no strengthening is known, and
:class:`~stlctl.stl.schedule.Unschedulable` (a search outcome: ``infeasible``) when the
strengthenings exist but none can be scheduled.

The rules, all of them implications (``⇐``) or equivalences:

- ``φ -> ψ`` = ``!φ | ψ``; ``!`` pushed through ``F``, ``G``, ``&``, ``|``, ``->``;
- a disjunction at any depth: one branch (``F (a | b)`` = ``F a | F b``, ``G`` distributes
  over ``&``, ``F F`` and ``G G`` merge, windows add up);
- ``F_I ψ`` with ψ temporal: at one time of ``I`` (``ψ`` shifted); ``F_I (s & G_J x)``
  ⇐ ``F_I G[0, J.b] (s & x)``;
- ``G_I (s | ψ)`` (response forms ``G (p -> F q)``, ``G (p | F q)``): ``G_I s``, ``G_I ψ`` (a
  patrol), or the window split in two or three pieces that take turns;
- ``G_I F_J G_K x`` ⇐ ``G[I.a+J.a+K.a, I.b+J.a+K.b] x``; ``G_I (φ1 U_J φ2)`` ⇐
  ``G[I.a, I.b+J.b] φ1 & G_I F_J φ2``; ``φ1 U_J φ2`` at ``t > 0`` ⇐ ``G φ1 & F φ2``;
- then :func:`stlctl.stl.schedule.schedules` for overlapping nested sub-tasks.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, replace
from typing import TypeVar

from stlctl.errors import FragmentError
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
    fmt_time,
    format_formula,
    is_state_formula,
)
from stlctl.stl.fragment import Kind, SubTask, conjuncts, nnf, steps, subtasks
from stlctl.stl.lazy import Lazy, by_rank, diagonal
from stlctl.stl.schedule import Schedule, Unschedulable, schedules

T = TypeVar("T")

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


@dataclass(frozen=True)
class _Alt:
    """A conjunction of fragment sub-tasks (``parts``) and what was done to get it."""

    parts: tuple[Formula, ...]
    notes: tuple[str, ...] = ()


class _Stream(Lazy[_Alt]):
    """Lazy alternatives; a rule that fails after its first alternative just ends the stream."""

    def get(self, i: int) -> _Alt | None:
        if i == 0:
            return super().get(0)
        try:
            return super().get(i)
        except FragmentError:
            self._it = None
            return None


def _where(f: Formula) -> str:
    return f"{format_formula(f)!r} (column {f.pos + 1})"


def _no_rule(f: Formula, why: str = "") -> FragmentError:
    return FragmentError(
        f"no known strengthening of {_where(f)} into the planning fragment"
        + (f": {why}" if why else "")
        + "; solve plans conjunctions of F, G, U, F G and G F over region formulas, "
        "disjunctions, implications and response forms G (p -> F q); check can still monitor it"
    )


class _Builder:
    """The rules, with times in integer steps of ``tau``."""

    def __init__(self, tau: float, windows: Sequence[tuple[int, int]] = ()) -> None:
        self.tau = tau
        self.windows = tuple(windows)  # the spec's top-level F windows: where splits may cut

    # -- helpers --------------------------------------------------------------------------
    def k(self, x: float) -> int:
        return steps(x, self.tau)

    def iv(self, lo: int, hi: int) -> Interval:
        return Interval(round(lo * self.tau, 12), round(hi * self.tau, 12))

    def sec(self, t: int) -> str:
        return fmt_time(round(t * self.tau, 12))

    def ivs(self, lo: int, hi: int) -> str:
        return f"[{fmt_time(round(lo * self.tau, 12))},{fmt_time(round(hi * self.tau, 12))}]"

    def stream(self, make: Callable[[], Iterator[_Alt]]) -> _Stream:
        return _Stream(make())

    def all_of(self, streams: Sequence[_Stream]) -> Iterator[_Alt]:
        for s in streams:
            s.get(0)  # raises FragmentError when a conjunct has no alternative
        for combo in diagonal(streams):
            yield _Alt(
                tuple(p for a in combo for p in a.parts), tuple(n for a in combo for n in a.notes)
            )

    def any_of(self, node: Formula, branches: Sequence[tuple[str, _Stream]]) -> Iterator[_Alt]:
        """One branch at a time (round robin over branches' alternatives)."""
        ok: list[_Stream] = []
        labels: list[str] = []
        errors: list[FragmentError] = []
        for label, s in branches:
            try:
                first = s.get(0)
            except FragmentError as exc:
                errors.append(exc)
                continue
            if first is not None:
                ok.append(s)
                labels.append(label)
        if not ok:
            if errors:
                raise errors[0]
            raise _no_rule(node)
        tagged = [_tag(s, lab) for lab, s in zip(labels, ok, strict=True)]
        yield from by_rank(tagged)

    def negate(self, f: Formula) -> Formula:
        """``!f`` with the negation pushed inwards (state formulas keep a ``!`` on top)."""
        match f:
            case _ if is_state_formula(f):
                return Not(f, f.pos)
            case Not(child=c):
                return c
            case And(children=cs):
                return Or(tuple(self.negate(c) for c in cs), f.pos)
            case Or(children=cs):
                return And(tuple(self.negate(c) for c in cs), f.pos)
            case Implies(left=lhs, right=rhs):
                return And((lhs, self.negate(rhs)), f.pos)
            case Eventually(interval=i, child=c):
                return Always(i, self.negate(c), f.pos)
            case Always(interval=i, child=c):
                return Eventually(i, self.negate(c), f.pos)
        raise _no_rule(Not(f, f.pos), "a negated until (a release) is not planned")

    def times(self, lo: int, hi: int) -> list[int]:
        """Times to try for 'at one time of [lo, hi]': middle, end, start, quarters."""
        out: list[int] = []
        for t in (
            (lo + hi) // 2,
            hi,
            lo,
            lo + (hi - lo) // 4,
            lo + 3 * (hi - lo) // 4,
        ):
            if t not in out:
                out.append(t)
        return out

    # -- the rules ------------------------------------------------------------------------
    def at(self, t: int, f: Formula) -> Iterator[_Alt]:
        """Alternatives for "``f`` holds at time ``t``"."""
        match f:
            case Const(value=True):
                yield _Alt(())
                return
            case Const(value=False):
                raise _no_rule(f, "'false' can never hold")
            case _ if is_state_formula(f):
                yield _Alt((f,) if t == 0 else (Eventually(self.iv(t, t), f, f.pos),))
                return
            case And(children=cs):
                yield from self.all_of([self.stream(lambda c=c: self.at(t, c)) for c in cs])
                return
            case Or(children=cs):
                yield from self.any_of(f, self.branches(f, cs, lambda c: self.at(t, c)))
                return
            case Implies(left=lhs, right=rhs):
                yield from self.at(t, Or((self.negate(lhs), rhs), f.pos))
                return
            case Not(child=c):
                yield from self.at(t, self.negate(c))
                return
            case Eventually(interval=i, child=c):
                yield from self.ev(t + self.k(i.a), t + self.k(i.b), c, f)
                return
            case Always(interval=i, child=c):
                yield from self.al(t + self.k(i.a), t + self.k(i.b), c, f)
                return
            case Until(interval=i, left=lhs, right=rhs):
                if not (is_state_formula(lhs) and is_state_formula(rhs)):
                    raise _no_rule(f, "until between temporal formulas")
                if t == 0:
                    yield _Alt((f,))
                    return
                a, b = self.k(i.a), self.k(i.b)
                yield _Alt(
                    (Always(self.iv(t, t + b), lhs, f.pos), Eventually(self.iv(t + a, t + b), rhs)),
                    (f"until {_where(f)} at t = {self.sec(t)} as G & F",),
                )
                return
        raise _no_rule(f)

    def branches(
        self, node: Formula, cs: Sequence[Formula], rule: Callable[[Formula], Iterator[_Alt]]
    ) -> list[tuple[str, _Stream]]:
        """Branches of a disjunction, the state formulas among them kept together as one."""
        state = [c for c in cs if is_state_formula(c)]
        temporal = [c for c in cs if not is_state_formula(c)]
        groups: list[Formula] = []
        if state:
            groups.append(state[0] if len(state) == 1 else Or(tuple(state), state[0].pos))
        groups.extend(temporal)
        out = []
        for n, g in enumerate(groups, start=1):
            label = f"branch {n} of the disjunction at column {node.pos + 1}: {format_formula(g)}"
            out.append((label, self.stream(lambda g=g: rule(g))))
        return out

    def ev(self, lo: int, hi: int, c: Formula, node: Formula) -> Iterator[_Alt]:
        """Alternatives for "``c`` at some time of ``[lo, hi]``" (``node`` for messages)."""
        match c:
            case _ if is_state_formula(c):
                yield _Alt((Eventually(self.iv(lo, hi), c, node.pos),))
                return
            case Always(interval=j, child=x) if is_state_formula(x):
                yield _Alt((Eventually(self.iv(lo, hi), Always(j, x), node.pos),))
                return
            case Eventually(interval=j, child=x):
                yield from self.ev(lo + self.k(j.a), hi + self.k(j.b), x, node)
                return
            case Or(children=cs):
                yield from self.any_of(c, self.branches(c, cs, lambda x: self.ev(lo, hi, x, node)))
                return
            case Implies(left=lhs, right=rhs):
                yield from self.ev(lo, hi, Or((self.negate(lhs), rhs), c.pos), node)
                return
            case Not(child=x):
                yield from self.ev(lo, hi, self.negate(x), node)
                return
            case And(children=cs):
                stay = self._stay_of(cs)
                if stay is not None:
                    d, phi = stay
                    yield _Alt(
                        (Eventually(self.iv(lo, hi), Always(self.iv(0, d), phi), node.pos),),
                        (f"{_where(node)} as one stay in {format_formula(phi)}",),
                    )
        # at one time of the window
        pick = [
            self.stream(
                lambda t=t: (
                    _Alt(a.parts, (f"{_where(node)} at t = {self.sec(t)}", *a.notes))
                    for a in self.at(t, c)
                )
            )
            for t in self.times(lo, hi)
        ]
        ok = []
        err: FragmentError | None = None
        for s in pick:
            try:
                if s.get(0) is not None:
                    ok.append(s)
            except FragmentError as exc:
                err = err or exc
        if not ok:
            raise err or _no_rule(node)
        yield from by_rank(ok)

    def _stay_of(self, cs: Sequence[Formula]) -> tuple[int, Formula] | None:
        """``s & G_J x & ...`` as one stay ``G[0, max J.b] (s & x & ...)``, if of that shape."""
        parts: list[Formula] = []
        d = 0
        has_g = False
        for c in cs:
            if is_state_formula(c):
                parts.append(c)
            elif isinstance(c, Always) and is_state_formula(c.child):
                parts.append(c.child)
                d = max(d, self.k(c.interval.b))
                has_g = True
            else:
                return None
        return (d, And(tuple(parts))) if has_g else None

    def al(self, lo: int, hi: int, c: Formula, node: Formula) -> Iterator[_Alt]:
        """Alternatives for "``c`` at every time of ``[lo, hi]``"."""
        match c:
            case _ if is_state_formula(c):
                yield _Alt((Always(self.iv(lo, hi), c, node.pos),))
                return
            case Eventually(interval=j, child=x) if is_state_formula(x):
                yield _Alt((Always(self.iv(lo, hi), Eventually(j, x), node.pos),))
                return
            case Eventually(interval=j, child=Eventually(interval=j2, child=x)):
                merged = Eventually(
                    self.iv(self.k(j.a) + self.k(j2.a), self.k(j.b) + self.k(j2.b)), x, c.pos
                )
                yield from self.al(lo, hi, merged, node)
                return
            case Eventually(interval=j, child=Or(children=cs)):
                yield from self.al(
                    lo, hi, Or(tuple(Eventually(j, x, c.pos) for x in cs), c.pos), node
                )
                return
            case Eventually(interval=j, child=Always(interval=kk, child=x)) if is_state_formula(x):
                a = lo + self.k(j.a) + self.k(kk.a)
                b = hi + self.k(j.a) + self.k(kk.b)
                yield _Alt(
                    (Always(self.iv(a, b), x, node.pos),),
                    (f"{_where(node)} as one stay throughout {self.ivs(a, b)}",),
                )
                return
            case Always(interval=j, child=x):
                yield from self.al(lo + self.k(j.a), hi + self.k(j.b), x, node)
                return
            case And(children=cs):
                yield from self.all_of(
                    [self.stream(lambda x=x: self.al(lo, hi, x, node)) for x in cs]
                )
                return
            case Implies(left=lhs, right=rhs):
                yield from self.al(lo, hi, Or((self.negate(lhs), rhs), c.pos), node)
                return
            case Not(child=x):
                yield from self.al(lo, hi, self.negate(x), node)
                return
            case Until(interval=j, left=l1, right=r2) if is_state_formula(l1) and is_state_formula(
                r2
            ):
                b = self.k(j.b)
                yield _Alt(
                    (
                        Always(self.iv(lo, hi + b), l1, c.pos),
                        Always(self.iv(lo, hi), Eventually(j, r2), c.pos),
                    ),
                    (f"{_where(node)}: the until as G φ1 and a patrol of φ2",),
                )
                return
            case Or(children=cs):
                yield from self.response(lo, hi, c, cs, node)
                return
        raise _no_rule(node if c is node else c)

    def response(
        self, lo: int, hi: int, c: Formula, cs: Sequence[Formula], node: Formula
    ) -> Iterator[_Alt]:
        """``G[lo,hi] (s | ψ1 | ...)``: one branch throughout, or the window split in turns."""
        br = self.branches(c, cs, lambda x: self.al(lo, hi, x, node))
        groups: list[Formula] = []
        state = [x for x in cs if is_state_formula(x)]
        if state:
            groups.append(state[0] if len(state) == 1 else Or(tuple(state), state[0].pos))
        groups.extend(x for x in cs if not is_state_formula(x))
        whole = []
        for g, (_, s) in zip(groups, br, strict=True):
            if isinstance(g, Eventually) and is_state_formula(g.child):
                how = f"response as a patrol: {format_formula(g)} throughout"
            else:
                how = f"{format_formula(g)} throughout"
            whole.append(_tag(s, f"{_where(node)}: {how}"))
        splits = [self.stream(lambda: self.splits(lo, hi, groups, node))]
        streams: list[_Stream] = []
        errors: list[FragmentError] = []
        for s in [*whole, *splits]:
            try:
                if s.get(0) is not None:
                    streams.append(s)
            except FragmentError as exc:
                errors.append(exc)
        if not streams:
            raise errors[0] if errors else _no_rule(node)
        yield from by_rank(streams)

    def splits(self, lo: int, hi: int, groups: Sequence[Formula], node: Formula) -> Iterator[_Alt]:
        """The window cut in 2 or 3 pieces, each with another branch (pieces share ends)."""
        if hi - lo < 2 or len(groups) < 2:
            return
        # another branch during a window where the spec asks for something (an F elsewhere):
        # e.g. G (p -> F q) & F[10,20] p gives G[..,10] !p & G[10,20] F q & G[20,..] !p
        marked = [(max(lo, a), min(hi, b)) for a, b in self.windows if a < hi and b > lo]
        for m1, m2 in dict.fromkeys(marked):
            for x, y in itertools.permutations(groups, 2):
                if lo < m1 < m2 < hi:
                    yield from self._pieces(((lo, m1, x), (m1, m2, y), (m2, hi, x)), node)
                elif lo == m1 < m2 < hi:
                    yield from self._pieces(((lo, m2, y), (m2, hi, x)), node)
                elif lo < m1 < m2 == hi:
                    yield from self._pieces(((lo, m1, x), (m1, hi, y)), node)
        cuts2 = sorted({(lo + hi) // 2, lo + (hi - lo) // 3, lo + 2 * (hi - lo) // 3} - {lo, hi})
        cuts2.sort(key=lambda m: abs(2 * m - lo - hi))
        m1, m2 = lo + (hi - lo) // 3, lo + 2 * (hi - lo) // 3
        for m in cuts2:
            for x, y in itertools.permutations(groups, 2):
                yield from self._pieces(((lo, m, x), (m, hi, y)), node)
        if lo < m1 < m2 < hi:
            for x, y in itertools.permutations(groups, 2):
                yield from self._pieces(((lo, m1, x), (m1, m2, y), (m2, hi, x)), node)

    def _pieces(self, pieces: Sequence[tuple[int, int, Formula]], node: Formula) -> Iterator[_Alt]:
        try:
            streams = [
                self.stream(lambda a=a, b=b, x=x: self.al(a, b, x, node)) for a, b, x in pieces
            ]
            first = next(self.all_of(streams))
        except (FragmentError, StopIteration):
            return
        cut = ", ".join(f"{format_formula(x)} on {self.ivs(a, b)}" for a, b, x in pieces)
        yield _Alt(first.parts, (f"{_where(node)}: window split: {cut}", *first.notes))


def _tag(s: Lazy[_Alt], note: str) -> _Stream:
    """The alternatives of ``s`` with ``note`` in front of their notes."""
    return _Stream(_Alt(a.parts, (note, *a.notes)) for a in _iterate(s))


def _iterate(s: Lazy[T]) -> Iterator[T]:
    i = 0
    while (a := s.get(i)) is not None:
        yield a
        i += 1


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


def strengthenings(formula: Formula, tau: float) -> Iterator[Candidate]:
    """Lazily, cheapest first, conjunctions in the fragment that imply ``formula`` (see the
    module docstring for how to use them).  Raises at once :class:`FragmentError` naming the
    sub-formula with no known strengthening, or :class:`Unschedulable`."""
    user = conjuncts(formula)
    windows = [
        (steps(u.interval.a, tau), steps(u.interval.b, tau))
        for u in user
        if isinstance(u, Eventually) and u.interval.b > u.interval.a
    ]
    b = _Builder(tau, windows)
    per = [b.stream(lambda u=u: b.at(0, u)) for u in user]
    sources = [format_formula(u) for u in user]
    try:  # in the fragment and Assumption 2 as written: that first, as subtasks() plans it
        exact = Candidate(formula, tuple(subtasks(formula, tau)), "the spec as written", True)
    except FragmentError:
        pass
    else:
        return _after_exact(exact, _candidates(b, formula, user, sources, per))
    for s in per:
        s.get(0)  # FragmentError naming the sub-formula
    gen = _candidates(b, formula, user, sources, per)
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
    b: _Builder,
    formula: Formula,
    user: list[Formula],
    sources: list[str],
    per: list[_Stream],
) -> Iterator[Candidate | Exception]:
    """Candidates, or the reason (an exception) for each alternative that gave none."""
    seen: set[str] = set()
    alts = Lazy(_with_sources(per, sources))

    def scheduled(item: tuple[tuple[Formula, ...], ...]) -> Iterator[Candidate | Exception]:
        parts, srcs, notes = item
        try:
            for sch in schedules(parts, b.tau, srcs):
                yield _candidate(sch, user, notes)
        except (Unschedulable, FragmentError) as exc:
            yield exc

    groups = Lazy(Lazy(scheduled(item)) for item in _iterate(alts))
    for item in by_rank(groups):
        if isinstance(item, Candidate):
            key = format_formula(item.formula)
            if key in seen:
                continue
            seen.add(key)
            clash = None if item.exact else contradiction(item.subtasks)
            if clash is not None:
                yield Unschedulable(f"it would need {clash} (an obvious contradiction)")
                continue
        yield item


def _with_sources(
    per: list[_Stream], sources: list[str]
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


__all__ = ["MAX_TRIES", "Candidate", "contradiction", "strengthenings"]
