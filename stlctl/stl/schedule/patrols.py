"""Patrols ``G[a,b] F[c,d] φ`` unrolled into chains of visits ``F[l, l+W] φ`` (phases of several
patrols interleaved), jumping the stays pinned inside them ("holes")."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction

from stlctl.stl.ast import Always, Eventually, Formula, fmt_time, format_formula
from stlctl.stl.fragment import overlap
from stlctl.stl.lazy import Lazy, diagonal
from stlctl.stl.schedule.items import (
    Item,
    Option,
    formula_of,
    iv,
    ivs,
    phi_text,
    round_half,
    sec,
    stay_formula,
)
from stlctl.stl.schedule.sequence import edf_orders, one_after_another, profiles


def chain(
    A: int, B: int, E: int, W: int, offset: int, holes: Sequence[tuple[int, int]]
) -> list[tuple[int, int]] | None:
    """Visit windows ``[l, l+W]`` covering the patrol "φ within ``[t, t+E]`` for all t in [A, B]".

    A window ``[l, l+W]`` serves every ``t`` in ``[l + W - E, l]``; consecutive windows must
    leave no gap (``l_next - S <= l`` with stride ``S = E - W``), the first must serve ``A``
    (``A <= l_0 <= A + S``; ``offset`` picks ``l_0 = A + offset``) and the last ``B``.  Each
    window is put as late as allowed, but not across a hole ``(h1, h2)`` (a stay elsewhere):
    then right before it, or else right after it.  ``None`` when a hole is too long to jump.
    """
    S = E - W
    assert S >= 1 and 0 <= offset <= S
    out: list[tuple[int, int]] = []
    low, high, target = A, A + S, A + offset
    while True:
        want = min(target, max(B, low))
        l = _hole_free(want, low, W, holes)  # noqa: E741
        if l is None:  # no room before the hole: right after it, if that is not too late
            l = _hole_free_after(want, high, W, holes)  # noqa: E741
        if l is None:
            return None
        out.append((l, l + W))
        if l >= B:
            return out
        low = l + 1
        high = target = l + S


def _hole_free_after(start: int, high: int, W: int, holes: Sequence[tuple[int, int]]) -> int | None:
    """The smallest ``l`` in ``[start, high]`` with ``[l, l+W]`` off every hole's interior."""
    return _off_holes(start, high, W, holes, later=True)


def _hole_free(target: int, low: int, W: int, holes: Sequence[tuple[int, int]]) -> int | None:
    """The largest ``l`` in ``[low, target]`` with ``[l, l+W]`` off every hole's interior."""
    return _off_holes(target, low, W, holes, later=False)


def _off_holes(
    l: int,  # noqa: E741
    bound: int,
    W: int,
    holes: Sequence[tuple[int, int]],
    *,
    later: bool,
) -> int | None:
    """From ``l``, move ``[l, l+W]`` past (``later``) or before every hole it cuts; ``None``
    once it passes ``bound``."""
    moved = True
    while moved:
        moved = False
        for h1, h2 in holes:
            if l < h2 and l + W > h1:
                l = h2 if later else h1 - W  # noqa: E741
                moved = True
        if (l > bound) if later else (l < bound):
            return None
    return l


CYCLE_FRACTIONS = (Fraction(3, 5), Fraction(1, 2), Fraction(3, 4), Fraction(9, 10))
"""Periods (of the shortest patrol period) of the cycles that patrols of different periods
share (:func:`unroll_options`), most likely first: a round trip must fit in one."""


def unroll(
    patrols: Sequence[Item],
    holes: Sequence[tuple[int, int]],
    frac: Fraction,
    tau: float,
    period: int | None = None,
) -> tuple[dict[int, tuple[Formula, ...]], list[str]] | None:
    """Every patrol as a chain of visits (phases interleaved), jumping the ``holes``.  With a
    ``period`` (steps, no holes) every chain strides by it: one cycle visits each patrol's
    region once, its windows ``D - period`` wide, the phases spread over the cycle."""
    holes = sorted(holes)
    repl: dict[int, tuple[Formula, ...]] = {}
    notes: list[str] = []
    m = len(patrols)
    for j, p in enumerate(patrols):
        if p.D == 0:  # G[a,b] F[c,c] φ = G[a+c, b+c] φ
            f = Always(iv(p.A, p.B, tau), p.st.phi)
            repl[p.index] = (f,)
            notes.append(format_formula(f))
            continue
        inside = [h for h in holes if overlap(h, (p.A, p.B + p.D))]
        longest = max((h2 - h1 for h1, h2 in inside), default=0)
        if period is not None:
            W = p.D - min(period, p.D - 1)
        elif inside:  # H + W <= S = E - W jumps a hole of length H
            wmax = max(0, (p.D - longest) // 2)
            W = min(wmax, round_half(2 * frac * wmax))
        else:
            W = round_half(frac * p.D)
        W = max(0, min(W, p.D - 1))
        S = p.D - W
        offset = S - (j * S) // m
        wins = chain(p.A, p.B, p.D, W, offset, inside)
        if wins is None:
            return None
        if len(wins) == 1 and not inside:  # one visit serves all: any time in [B, A + D] does
            wins = [(p.B, p.A + p.D)]
        visits = tuple(Eventually(iv(lo, hi, tau), p.st.phi) for lo, hi in wins)
        repl[p.index] = visits
        notes.append(
            f"{format_formula(formula_of(p.st))} as {len(visits)} visits "
            f"F{ivs(*wins[0], tau)} .. F{ivs(*wins[-1], tau)} {phi_text(p.st.phi)}"
        )
    return repl, notes


@dataclass(frozen=True)
class Free:
    """A plain visit ``F[A,B] φ`` of the spec (conjunct ``index``; steps), which a patrols'
    cycle may spread (:func:`spread`)."""

    index: int
    phi: Formula
    A: int
    B: int


VisitOrder = Callable[[Sequence[Formula], float], Sequence[int]]
"""An order of visits ``F[a,b] φ_j`` that share a window: given the ``φ_j`` and ``a`` (s), a
permutation of their indices (the way the robot goes, e.g. a short tour through the free
space: :meth:`stlctl.planner.travel.TravelOrder.visit_order`).  The rules know no geometry."""


def spread(
    free: Sequence[Free],
    span: tuple[int, int],
    period: int,
    tau: float,
    order: VisitOrder | None = None,
) -> tuple[dict[int, tuple[Formula, ...]], str] | None:
    """The free visits whose window meets the patrols' ``span`` and is at least two cycles
    long, in the order ``order`` gives (default the spec's), each given the next of ``n``
    consecutive equal pieces of the window the ``n`` visits of that window share:
    ``F[a_j, b_j] φ_j`` with ``[a_j, b_j] ⊆ [a, b]`` implies ``F[a,b] φ_j`` (in any order).
    The cycle's patrol visits then fall between them, and local tasks plan each visit in its
    own piece instead of all of them in the last one (the D_n rule of eq. 14).  ``None`` when
    no visit is spread (or a piece would be shorter than one step)."""
    groups: dict[tuple[int, int], list[Free]] = {}
    for v in free:
        if 2 * period <= v.B - v.A and overlap((v.A, v.B), span):
            groups.setdefault((v.A, v.B), []).append(v)
    repl: dict[int, tuple[Formula, ...]] = {}
    notes: list[str] = []
    for (a, b), vs in groups.items():
        n = len(vs)
        if n < 2 or (b - a) // n < 1:
            continue
        if order is not None:
            perm = list(order([v.phi for v in vs], sec(a, tau)))
            assert sorted(perm) == list(range(n)), perm
            vs = [vs[i] for i in perm]
        cuts = [a + round_half(Fraction(j * (b - a), n)) for j in range(n + 1)]
        for v, lo, hi in zip(vs, cuts, cuts[1:], strict=False):
            f = Eventually(iv(lo, hi, tau), v.phi)
            repl[v.index] = (f,)
            notes.append(format_formula(f))
    if not repl:
        return None
    return repl, "free visits spread over the cycles: " + ", ".join(notes)


def patrols_clash(patrols: Sequence[Item]) -> bool:
    return any(overlap(p.ati, q.ati) for p, q in itertools.combinations(patrols, 2))


def unroll_options(
    items: Sequence[Item],
    tau: float,
    free: Sequence[Free] = (),
    order: VisitOrder | None = None,
) -> Iterator[Option]:
    """Patrols unrolled into interleaved visit chains, stays pinned with visits around them.

    Varied lazily: the order of the stays and the split of their windows, the width of the
    visit windows, and where in its window a stay inside a patrol goes (middle, start, end).
    ``free``: the spec's plain visits ``F[a,b] φ`` (no patrol, no stay); on a shared cycle
    those whose window spans several cycles are also spread over it (:func:`spread`), in
    the order ``order`` gives.
    """
    stays = [it for it in items if it.stay]
    patrols = [it for it in items if not it.stay]
    if not patrols:
        return
    fractions = (Fraction(1, 2), Fraction(1, 3), Fraction(2, 3))

    def build(
        stay_order: tuple[Item, ...],
        prof: tuple[Fraction, ...],
        frac: Fraction,
        where: Fraction,
    ) -> Option | None:
        repl: dict[int, tuple[Formula, ...]] = {}
        holes: list[tuple[int, int]] = []
        notes: list[str] = []
        if stay_order:
            wins = (
                one_after_another(stay_order, prof)
                if len(stay_order) > 1
                else [(stay_order[0].A, stay_order[0].B)]
            )
            if wins is None:
                return None
            for it, (x1, x2) in zip(stay_order, wins, strict=True):
                if any(p.D < it.D and overlap(p.ati, (x1, x2 + it.D)) for p in patrols):
                    run = _avoid_short(it, x1, x2, patrols)
                    if run is None:
                        return None
                    x1, x2 = run
                near = [p for p in patrols if overlap(p.ati, (x1, x2 + it.D))]
                if near:
                    slack = min(p.D for p in near) - it.D
                    if slack < 0:
                        return None
                    width = min(x2 - x1, slack // 3)
                    x1 = x1 + round_half(where * (x2 - x1 - width))
                    x2 = x1 + width
                holes.append((x1, x2 + it.D))
                f = stay_formula(it, x1, x2)
                repl[it.index] = (f,)
                notes.append(format_formula(f))
        unrolled = unroll(patrols, holes, frac, tau)
        if unrolled is None:
            return None
        repl.update(unrolled[0])
        notes.extend(unrolled[1])
        what = "patrols unrolled into visits"
        if stays:
            what += " around the stays"
        return Option(repl, f"{what}: " + "; ".join(notes))

    def cycles() -> Iterator[Option]:
        """Patrols on one cycle (a fraction of the shortest period): patrols of different
        periods as they are, and (any periods) with the free visits spread over the cycles,
        so that each cycle's round trip has room for its detour (with the cycle's windows
        ``D - period`` wide, a visit there leaves ``period`` for the way to the next one)."""
        if stays or len(patrols) < 2:
            return
        shortest = min(p.D for p in patrols)
        fractions = sorted(CYCLE_FRACTIONS, reverse=True) if free else ()
        spreads = (
            (f, True) for f in fractions
        )  # long cycles first: the most room between visits for the free ones
        plain = ((f, False) for f in CYCLE_FRACTIONS if len({p.D for p in patrols}) > 1)
        for f, with_free in itertools.chain(spreads, plain):
            period = round_half(f * shortest)
            if not 1 <= period < shortest:
                continue
            unrolled = unroll(patrols, [], Fraction(1, 2), tau, period)
            if unrolled is None:
                continue
            repl, notes = unrolled
            if with_free:
                span = (min(p.A for p in patrols), max(p.B + p.D for p in patrols))
                spread_out = spread(free, span, period, tau, order)
                if spread_out is None:
                    continue
                repl = {**repl, **spread_out[0]}
                notes = [*notes, spread_out[1]]
            cyc = fmt_time(sec(period, tau))
            yield Option(repl, f"patrols on one {cyc} s cycle: " + "; ".join(notes))

    def gen() -> Iterator[Option]:
        seen: set[str] = set()
        for opt in cycles():
            if opt.description not in seen:
                seen.add(opt.description)
                yield opt
        orders = list(itertools.islice(edf_orders(stays), 24)) if stays else [()]
        profs = profiles(len(stays)) if stays else [()]
        wheres = (Fraction(1, 2), Fraction(0), Fraction(1)) if stays else (Fraction(1, 2),)
        for combo in diagonal(
            [Lazy(orders), Lazy(profs), Lazy(fractions), Lazy(wheres)]  # type: ignore[list-item]
        ):
            order, prof, frac, where = combo  # type: ignore[misc]
            opt = build(order, prof, frac, where)  # type: ignore[arg-type]
            if opt is None or opt.description in seen:
                continue
            seen.add(opt.description)
            yield opt

    yield from gen()


def _avoid_short(it: Item, x1: int, x2: int, patrols: Sequence[Item]) -> tuple[int, int] | None:
    """The widest run of starts in ``[x1, x2]`` whose stay avoids the patrols it cannot leave
    for a visit (period shorter than the stay), ``None`` if there is none."""
    short = [p.ati for p in patrols if p.D < it.D]
    best: tuple[int, int] | None = None
    run: int | None = None
    for x in range(x1, x2 + 2):
        ok = x <= x2 and not any(overlap((x, x + it.D), ati) for ati in short)
        if ok and run is None:
            run = x
        if not ok and run is not None:
            if best is None or x - 1 - run > best[1] - best[0]:
                best = (run, x - 1)
            run = None
    return best


def keep_one_options(items: Sequence[Item], tau: float) -> Iterator[Option]:
    """Patrols only: one kept as it is, the others unrolled into visits (their ATIs may overlap
    the kept one, visits being non-nested)."""
    if any(it.stay for it in items):
        return
    for keep in sorted(items, key=lambda it: -(it.B - it.A)):
        rest = [it for it in items if it is not keep]
        for opt in unroll_options(rest, tau) if len(rest) > 0 else ():
            yield Option(
                opt.replacements,
                f"{format_formula(formula_of(keep.st))} kept; " + opt.description,
            )
