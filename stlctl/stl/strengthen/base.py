"""The frame of the strengthening rules: alternatives (:class:`Alt`), lazy streams of them,
conjunction (all of) and disjunction (one branch at a time) of streams, negation pushed in."""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import TypeVar

from stlctl.errors import FragmentError
from stlctl.stl.ast import (
    Always,
    And,
    Eventually,
    Formula,
    Implies,
    Interval,
    Not,
    Or,
    fmt_time,
    format_formula,
    is_state_formula,
)
from stlctl.stl.fragment import steps
from stlctl.stl.lazy import Lazy, by_rank, diagonal

T = TypeVar("T")

Prefer = Callable[[Sequence[Formula]], float]
"""An estimated cost (e.g. a lower bound on the travel time, s) of a disjunction's branch from
the fragment sub-tasks of its first alternative; branches are tried cheapest first (ties in
spec order).  Supplied by the caller that knows the map; the rules themselves know no geometry."""


@dataclass(frozen=True)
class Alt:
    """A conjunction of fragment sub-tasks (``parts``) and what was done to get it."""

    parts: tuple[Formula, ...]
    notes: tuple[str, ...] = ()


class Stream(Lazy[Alt]):
    """Lazy alternatives; a rule that fails after its first alternative just ends the stream."""

    def get(self, i: int) -> Alt | None:
        if i == 0:
            return super().get(0)
        try:
            return super().get(i)
        except FragmentError:
            self._it = None
            return None


def located(f: Formula) -> str:
    return f"{format_formula(f)!r} (column {f.pos + 1})"


def no_rule(f: Formula, why: str = "") -> FragmentError:
    return FragmentError(
        f"no known strengthening of {located(f)} into the planning fragment"
        + (f": {why}" if why else "")
        + "; solve plans conjunctions of F, G, U, F G and G F over region formulas, "
        "disjunctions, implications and response forms G (p -> F q); check can still monitor it"
    )


def with_note(s: Lazy[Alt], note: str) -> Stream:
    """The alternatives of ``s`` with ``note`` in front of their notes."""
    return Stream(Alt(a.parts, (note, *a.notes)) for a in iterate(s))


def iterate(s: Lazy[T]) -> Iterator[T]:
    i = 0
    while (a := s.get(i)) is not None:
        yield a
        i += 1


def state_groups(cs: Sequence[Formula]) -> list[Formula]:
    """The branches of a disjunction, its state formulas kept together as one."""
    state = [c for c in cs if is_state_formula(c)]
    groups: list[Formula] = []
    if state:
        groups.append(state[0] if len(state) == 1 else Or(tuple(state), state[0].pos))
    groups.extend(c for c in cs if not is_state_formula(c))
    return groups


class RuleBase:
    """Times in integer steps of ``tau``, and the combinators the rules are written with."""

    def __init__(
        self, tau: float, windows: Sequence[tuple[int, int]] = (), prefer: Prefer | None = None
    ) -> None:
        self.tau = tau
        self.windows = tuple(windows)  # the spec's top-level F windows: where splits may cut
        self.prefer = prefer  # the order of a disjunction's branches (None: spec order)

    # -- helpers --------------------------------------------------------------------------
    def k(self, x: float) -> int:
        return steps(x, self.tau)

    def iv(self, lo: int, hi: int) -> Interval:
        return Interval(round(lo * self.tau, 12), round(hi * self.tau, 12))

    def sec(self, t: int) -> str:
        return fmt_time(round(t * self.tau, 12))

    def ivs(self, lo: int, hi: int) -> str:
        return f"[{fmt_time(round(lo * self.tau, 12))},{fmt_time(round(hi * self.tau, 12))}]"

    def stream(self, make: Callable[[], Iterator[Alt]]) -> Stream:
        return Stream(make())

    def all_of(self, streams: Sequence[Stream]) -> Iterator[Alt]:
        for s in streams:
            s.get(0)  # raises FragmentError when a conjunct has no alternative
        for combo in diagonal(streams):
            yield Alt(
                tuple(p for a in combo for p in a.parts), tuple(n for a in combo for n in a.notes)
            )

    def any_of(self, node: Formula, branches: Sequence[tuple[str, Stream]]) -> Iterator[Alt]:
        """One branch at a time (round robin over branches' alternatives), the branches in
        order of :attr:`prefer` (cheapest first) when it is given, else in spec order."""
        ok: list[Stream] = []
        labels: list[str] = []
        costs: list[float] = []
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
                costs.append(self.prefer(first.parts) if self.prefer is not None else 0.0)
        if not ok:
            if errors:
                raise errors[0]
            raise no_rule(node)
        order = sorted(range(len(ok)), key=lambda i: costs[i])  # stable: ties in spec order
        ok, labels = [ok[i] for i in order], [labels[i] for i in order]
        tagged = [with_note(s, lab) for lab, s in zip(labels, ok, strict=True)]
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
        raise no_rule(Not(f, f.pos), "a negated until (a release) is not planned")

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

    def branches(
        self, node: Formula, cs: Sequence[Formula], rule: Callable[[Formula], Iterator[Alt]]
    ) -> list[tuple[str, Stream]]:
        """Branches of a disjunction, the state formulas among them kept together as one."""
        out = []
        for n, g in enumerate(state_groups(cs), start=1):
            label = f"branch {n} of the disjunction at column {node.pos + 1}: {format_formula(g)}"
            out.append((label, self.stream(lambda g=g: rule(g))))
        return out
