"""The strengthening rules (module docstring of :mod:`stlctl.stl.strengthen`): "``f`` at time
``t``", "at some time of a window", "at every time of a window", and the response forms
``G (s | ψ)`` with the window split in pieces that take turns."""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Sequence

from stlctl.errors import FragmentError
from stlctl.stl.ast import (
    Always,
    And,
    Const,
    Eventually,
    Formula,
    Implies,
    Interval,
    Not,
    Or,
    Until,
    format_formula,
    is_state_formula,
)
from stlctl.stl.lazy import by_rank
from stlctl.stl.strengthen.base import (
    Alt,
    RuleBase,
    Stream,
    iterate,
    located,
    no_rule,
    state_groups,
    with_note,
)


def _absorbing(groups: Sequence[Formula]) -> Formula | None:
    """The branch ``F[0,e] s`` of ``s | F[0,e] s | ...`` when those are all the branches
    (``s`` implies ``F[0,e] s``, so the disjunction is that branch), else ``None``."""
    if len(groups) != 2 or not is_state_formula(groups[0]):
        return None
    s, f = groups
    if (
        isinstance(f, Eventually)
        and f.interval.a == 0
        and is_state_formula(f.child)
        and format_formula(f.child) == format_formula(s)
    ):
        return f
    return None


def merged_eventually(f: Or) -> Formula:
    """``F_I a | F_I b | ψ`` as ``F_I (a | b) | ψ`` (an equivalence: some time of ``I`` is in
    ``a`` or some time is in ``b`` iff some time is in ``a | b``), for state formulas ``a``,
    ``b`` under the same window; ``f`` itself when no two branches merge.  The planner then
    visits whichever piece of the union its tour reaches best, instead of trying the
    combinations of branches one strengthening at a time (stlpy's multitarget: five groups
    of two targets, 32 combinations)."""
    groups: dict[Interval, list[Formula]] = {}
    for c in f.children:
        if isinstance(c, Eventually) and is_state_formula(c.child):
            groups.setdefault(c.interval, []).append(c.child)
    if all(len(g) < 2 for g in groups.values()):
        return f
    out: list[Formula] = []
    done: set[Interval] = set()
    for c in f.children:
        if isinstance(c, Eventually) and is_state_formula(c.child) and len(groups[c.interval]) > 1:
            if c.interval not in done:
                done.add(c.interval)
                out.append(Eventually(c.interval, Or(tuple(groups[c.interval]), c.pos), c.pos))
        else:
            out.append(c)
    return out[0] if len(out) == 1 else Or(tuple(out), f.pos)


class Rules(RuleBase):
    """The rules, with times in integer steps of ``tau``."""

    def at(self, t: int, f: Formula) -> Iterator[Alt]:
        """Alternatives for "``f`` holds at time ``t``"."""
        match f:
            case Const(value=True):
                yield Alt(())
                return
            case Const(value=False):
                raise no_rule(f, "'false' can never hold")
            case _ if is_state_formula(f):
                yield Alt((f,) if t == 0 else (Eventually(self.iv(t, t), f, f.pos),))
                return
            case And(children=cs):
                yield from self.all_of([self.stream(lambda c=c: self.at(t, c)) for c in cs])
                return
            case Or(children=cs) if (m := merged_eventually(f)) is not f:
                yield from self.at(t, m)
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
                    raise no_rule(f, "until between temporal formulas")
                if t == 0:
                    yield Alt((f,))
                    return
                a, b = self.k(i.a), self.k(i.b)
                yield Alt(
                    (Always(self.iv(t, t + b), lhs, f.pos), Eventually(self.iv(t + a, t + b), rhs)),
                    (f"until {located(f)} at t = {self.sec(t)} as G & F",),
                )
                return
        raise no_rule(f)

    def ev(self, lo: int, hi: int, c: Formula, node: Formula) -> Iterator[Alt]:
        """Alternatives for "``c`` at some time of ``[lo, hi]``" (``node`` for messages)."""
        match c:
            case _ if is_state_formula(c):
                yield Alt((Eventually(self.iv(lo, hi), c, node.pos),))
                return
            case Always(interval=j, child=x) if is_state_formula(x):
                yield Alt((Eventually(self.iv(lo, hi), Always(j, x), node.pos),))
                return
            case Eventually(interval=j, child=x):
                yield from self.ev(lo + self.k(j.a), hi + self.k(j.b), x, node)
                return
            case Or(children=cs) if (m := merged_eventually(c)) is not c:
                yield from self.ev(lo, hi, m, node)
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
                    yield Alt(
                        (Eventually(self.iv(lo, hi), Always(self.iv(0, d), phi), node.pos),),
                        (f"{located(node)} as one stay in {format_formula(phi)}",),
                    )
        # at one time of the window
        pick = [
            self.stream(
                lambda t=t: (
                    Alt(a.parts, (f"{located(node)} at t = {self.sec(t)}", *a.notes))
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
            raise err or no_rule(node)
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

    def al(self, lo: int, hi: int, c: Formula, node: Formula) -> Iterator[Alt]:
        """Alternatives for "``c`` at every time of ``[lo, hi]``"."""
        match c:
            case _ if is_state_formula(c):
                yield Alt((Always(self.iv(lo, hi), c, node.pos),))
                return
            case Eventually(interval=j, child=x) if is_state_formula(x):
                yield Alt((Always(self.iv(lo, hi), Eventually(j, x), node.pos),))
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
                yield Alt(
                    (Always(self.iv(a, b), x, node.pos),),
                    (f"{located(node)} as one stay throughout {self.ivs(a, b)}",),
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
                yield Alt(
                    (
                        Always(self.iv(lo, hi + b), l1, c.pos),
                        Always(self.iv(lo, hi), Eventually(j, r2), c.pos),
                    ),
                    (f"{located(node)}: the until as G φ1 and a patrol of φ2",),
                )
                return
            case Or(children=cs):
                yield from self.response(lo, hi, c, cs, node)
                return
        raise no_rule(node if c is node else c)

    def response(
        self, lo: int, hi: int, c: Formula, cs: Sequence[Formula], node: Formula
    ) -> Iterator[Alt]:
        """``G[lo,hi] (s | ψ1 | ...)``: one branch throughout, or the window split in turns.
        ``G (s | F[0,e] s)`` is the patrol ``G F[0,e] s`` exactly (``s`` now is ``s`` within
        ``[0, e]``): that alone (``G s`` and the splits imply it; tried before it, they only
        took the budget from the patrol's own chains, as on the rover)."""
        groups = state_groups(cs)
        absorbed = _absorbing(groups)
        if absorbed is not None:
            note = f"{located(node)}: response as a patrol: {format_formula(absorbed)} throughout"
            patrol = self.stream(lambda: self.al(lo, hi, absorbed, node))
            yield from iterate(with_note(patrol, note))
            return
        br = self.branches(c, cs, lambda x: self.al(lo, hi, x, node))
        whole = []
        for g, (_, s) in zip(groups, br, strict=True):
            if isinstance(g, Eventually) and is_state_formula(g.child):
                how = f"response as a patrol: {format_formula(g)} throughout"
            else:
                how = f"{format_formula(g)} throughout"
            whole.append(with_note(s, f"{located(node)}: {how}"))
        brief = [self.stream(lambda: self.briefs(lo, hi, groups, node))]
        splits = [self.stream(lambda: self.splits(lo, hi, groups, node))]
        n_state = sum(1 for g in groups if is_state_formula(g))  # "keep out of p" throughout
        streams: list[Stream] = []
        errors: list[FragmentError] = []
        for s in [*whole[:n_state], *brief, *whole[n_state:], *splits]:
            try:
                if s.get(0) is not None:
                    streams.append(s)
            except FragmentError as exc:
                errors.append(exc)
        if not streams:
            raise errors[0] if errors else no_rule(node)
        yield from by_rank(streams)

    def splits(self, lo: int, hi: int, groups: Sequence[Formula], node: Formula) -> Iterator[Alt]:
        """The window cut in 2 or 3 pieces, each with another branch (pieces share ends)."""
        if hi - lo < 2 or len(groups) < 2:
            return
        # another branch during a window where the spec asks for something (an F elsewhere):
        # e.g. G (p -> F q) & F[10,20] p gives G[..,10] !p & G[10,20] F q & G[20,..] !p
        for m1, m2 in self._marked(lo, hi):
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

    def _marked(self, lo: int, hi: int) -> list[tuple[int, int]]:
        """The spec's top-level ``F`` windows that meet ``[lo, hi]``, cut to it."""
        marked = [(max(lo, a), min(hi, b)) for a, b in self.windows if a < hi and b > lo]
        return list(dict.fromkeys(marked))

    def briefs(self, lo: int, hi: int, groups: Sequence[Formula], node: Formula) -> Iterator[Alt]:
        """A response ``G (!p | F[0,d] q)``'s ``F`` branch for one deadline ``d`` only, at the
        start or the end of a window where the spec asks for something, the other branch
        elsewhere: the robot passes through ``p`` then (on its way to that window's target),
        reaches ``q`` within ``d`` and keeps out of ``p`` before and after.  Tried before the
        ``F`` branch throughout (a patrol of ``q`` over the whole window)."""
        if hi - lo < 2 or len(groups) < 2:
            return
        for (m1, m2), (x, y) in itertools.product(
            self._marked(lo, hi), itertools.permutations(groups, 2)
        ):
            if not (isinstance(y, Eventually) and self.k(y.interval.b) > 0):
                continue
            d = self.k(y.interval.b)
            for a, b in ((m1, m1 + d), (m2 - d, m2)):
                if lo < a < b < hi:
                    yield from self._pieces(((lo, a, x), (a, b, y), (b, hi, x)), node)
                elif lo == a < b < hi:
                    yield from self._pieces(((lo, b, y), (b, hi, x)), node)
                elif lo < a < b == hi:
                    yield from self._pieces(((lo, a, x), (a, hi, y)), node)

    def _pieces(self, pieces: Sequence[tuple[int, int, Formula]], node: Formula) -> Iterator[Alt]:
        try:
            streams = [
                self.stream(lambda a=a, b=b, x=x: self.al(a, b, x, node)) for a, b, x in pieces
            ]
            first = next(self.all_of(streams))
        except (FragmentError, StopIteration):
            return
        cut = ", ".join(f"{format_formula(x)} on {self.ivs(a, b)}" for a, b, x in pieces)
        yield Alt(first.parts, (f"{located(node)}: window split: {cut}", *first.notes))
