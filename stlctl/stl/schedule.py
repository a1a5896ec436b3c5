"""Scheduling instead of Assumption 2: overlapping nested sub-tasks -> sub-tasks that imply them.

Assumption 2 (§2.2) asks the ATIs of the nested sub-tasks ``F_I1 G_I2 φ`` (stays) and
``G_I1 F_I2 φ`` (patrols) of eq. (4b) to have disjoint interiors.  Users write stays that share
one window and patrols over one window, so instead of refusing them :func:`schedules` lazily
produces conjunctions that *imply* the spec and do satisfy Assumption 2 (docs/design.md,
"Beyond the fragment"):

- **stays one after another**: an order of the stays (and of patrols, which keep their ATI)
  and a split of their ``F`` windows so that the ATIs follow each other.  Restricting the
  ``F`` window of ``F[a,b] G[c,d] φ`` to ``[a',b'] ⊆ [a,b]`` gives a formula that implies it;
- **patrols unrolled**: ``G[a,b] F[c,d] φ`` holds when visits ``F[l_i, l_i + W] φ`` cover it:
  every ``t`` in ``[a+c, b+c]`` has a visit window inside ``[t, t + d - c]``.  Chains of
  visits of several patrols are interleaved (phases), and stays inside a patrol window are
  pinned to a short window with visits right before and right after them ("holes");
- **stays pinned**: a stay started at one time is a plain ``G`` (``F[x,x] G[c,d] φ =
  G[x+c, x+d] φ``), free of Assumption 2; kept for stays inside patrols;
- **stays together**: stays that cannot follow each other, in the conjunction of their regions
  (merged into one stay, or pinned where they overlap), last.  Such a schedule lists in
  ``requires`` the state formulas whose regions must meet; when every schedule left needs an
  empty region, the spec is infeasible for that reason (a caller with the geometry says so).

All times are integer steps of ``tau``; the conditions used are the continuous-time ones, so a
schedule implies the spec whatever the sampling of the monitor (any divisor of ``tau``).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Generic, TypeVar

from stlctl.errors import FragmentError
from stlctl.stl.ast import (
    Always,
    And,
    Const,
    Eventually,
    Formula,
    Interval,
    fmt_time,
    format_formula,
)
from stlctl.stl.fragment import (
    Kind,
    SubTask,
    assumption_2_clash,
    overlap,
    push_negation,
    subtasks,
)

T = TypeVar("T")


class Unschedulable(Exception):
    """No schedule exists for nested sub-tasks that overlap in time (a search outcome: the
    caller reports ``infeasible`` with :attr:`reason`, not a bad-input error)."""

    def __init__(self, reason: str, sources: tuple[str, ...] = ()) -> None:
        super().__init__(reason)
        self.reason = reason
        self.sources = sources


# -- lazy enumeration ------------------------------------------------------------------------


class Lazy(Generic[T]):
    """A lazily pulled, cached sequence: ``get(i)`` is item ``i`` or ``None`` past the end."""

    def __init__(self, items: Iterable[T]) -> None:
        self._it: Iterator[T] | None = iter(items)
        self._cache: list[T] = []

    def get(self, i: int) -> T | None:
        while self._it is not None and len(self._cache) <= i:
            try:
                self._cache.append(next(self._it))
            except StopIteration:
                self._it = None
        return self._cache[i] if i < len(self._cache) else None

    def known_length(self) -> int | None:
        """The length when the sequence is exhausted, else ``None``."""
        return len(self._cache) if self._it is None else None


def diagonal(seqs: Sequence[Lazy[T]]) -> Iterator[tuple[T, ...]]:
    """Tuples of the product of ``seqs`` in order of increasing index sum (cheapest first).

    Every sequence is pulled only as far as needed; the enumeration stops at the first sum for
    which no tuple exists (sums are contiguous up to the largest).
    """
    if not seqs:
        yield ()
        return
    n = len(seqs)
    level = 0
    while True:
        found = False
        for combo in _compositions(seqs, 0, level, n):
            found = True
            yield combo
        if not found:
            return
        level += 1


def _compositions(seqs: Sequence[Lazy[T]], j: int, total: int, n: int) -> Iterator[tuple[T, ...]]:
    if j == n - 1:
        item = seqs[j].get(total)
        if item is not None:
            yield (item,)
        return
    for i in range(total + 1):
        item = seqs[j].get(i)
        if item is None:
            return
        for rest in _compositions(seqs, j + 1, total - i, n):
            yield (item, *rest)


# -- schedules ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Schedule:
    """A conjunction in the fragment satisfying Assumption 2 that implies the scheduled spec.

    ``conjuncts[i]`` came from the user's conjunct ``sources[i]``; ``description`` is empty
    when nothing was changed (then :attr:`exact`).
    """

    conjuncts: tuple[Formula, ...]
    sources: tuple[str, ...]
    tau: float
    description: str = ""
    requires: tuple[Formula, ...] = ()
    """State formulas whose regions must be non-empty for this schedule to be possible (stays
    overlapping in time, or a stay inside a patrol, planned in the intersection): a caller
    that finds one of them empty can skip the schedule."""

    @property
    def exact(self) -> bool:
        return not self.description

    @property
    def formula(self) -> Formula:
        if len(self.conjuncts) == 1:
            return self.conjuncts[0]
        return And(self.conjuncts)

    def subtasks(self) -> list[SubTask]:
        """The sub-tasks of eq. (4c), each ``source`` naming the user's conjunct."""
        out: list[SubTask] = []
        for c, src in zip(self.conjuncts, self.sources, strict=True):
            out.extend(replace(s, source=src) for s in conjunct_subtasks(c, self.tau))
        if not out:
            raise FragmentError("the spec has no sub-task to plan (it is 'true')")
        assert assumption_2_clash(out) is None, self
        return out


def conjunct_subtasks(c: Formula, tau: float) -> list[SubTask]:
    """``subtasks`` of one conjunct (``true`` gives none); no Assumption 2 check across."""
    if push_negation(c) == Const(True):
        return []
    return subtasks(c, tau)


@dataclass(frozen=True)
class _Item:
    """One nested sub-task in start-time coordinates (steps).

    A stay ``F[a,b] G[c,d] φ`` starts its stay at some ``x`` in ``[A, B] = [a+c, b+c]`` and
    stays ``D = d-c``; a patrol ``G[a,b] F[c,d] φ`` needs ``φ`` in ``[t, t+E]`` (``E = d-c``) for
    every ``t`` in ``[A, B] = [a+c, b+c]``.  Either way the ATI is ``[A, B + D]`` / ``[A, B + E]``.
    """

    index: int  # conjunct index
    st: SubTask
    source: str
    A: int
    B: int
    D: int  # stay length, or patrol period

    @property
    def stay(self) -> bool:
        return self.st.kind == Kind.FG

    @property
    def ati(self) -> tuple[int, int]:
        return self.st.ati


@dataclass(frozen=True)
class _Option:
    replacements: dict[int, tuple[Formula, ...]] = field(default_factory=dict)
    description: str = ""
    sources: dict[int, str] = field(default_factory=dict)
    requires: tuple[Formula, ...] = ()


def _item(index: int, st: SubTask, source: str) -> _Item:
    assert st.I2 is not None
    (a, b), (c, d) = st.I, st.I2
    return _Item(index, st, source, a + c, b + c, d - c)


def _sec(k: int, tau: float) -> float:
    return round(k * tau, 12)


def _iv(lo: int, hi: int, tau: float) -> Interval:
    return Interval(_sec(lo, tau), _sec(hi, tau))


def _ivs(lo: int, hi: int, tau: float) -> str:
    return f"[{fmt_time(_sec(lo, tau))},{fmt_time(_sec(hi, tau))}]"


def _stay_formula(it: _Item, x1: int, x2: int) -> Formula:
    """``F[x1-c, x2-c] G[c,d] φ``: the stay starting in ``[x1, x2]`` (start coordinates)."""
    st = it.st
    assert st.I2 is not None
    c, d = st.I2
    return Eventually(_iv(x1 - c, x2 - c, st.tau), Always(_iv(c, d, st.tau), st.phi))


def _round(x: Fraction) -> int:
    return math.floor(x + Fraction(1, 2))  # commutes with integer shifts (unlike round())


def _profiles(k: int) -> list[tuple[Fraction, ...]]:
    """Slack splits for ``k`` items in a row (``k - 1`` non-decreasing boundary fractions).

    Even shares first, then half to the first and last, then packed to the front, then to the
    back; the boundary ``i`` lies at its fraction of its feasible range.
    """
    even = tuple(Fraction(i + 1, k) for i in range(k - 1))
    out = [even]
    for lam in (Fraction(1, 2), Fraction(1, 4), Fraction(3, 4), Fraction(0), Fraction(1)):
        prof = (lam,) * (k - 1)
        if prof not in out:
            out.append(prof)
    return out


def _sequence(items: Sequence[_Item], lams: Sequence[Fraction]) -> list[tuple[int, int]] | None:
    """Start windows ``[x1, x2]`` placing ``items`` (in this order) one after another.

    Patrols are fixed blocks (``x1 = x2 = A``, length = their ATI).  The boundary between items
    ``i`` and ``i+1`` lies at the fraction ``lams[i]`` of its feasible range
    ``[e_i + D_i, l_{i+1}]`` (earliest / latest starts); non-decreasing fractions keep the
    boundaries ordered.  ``None`` when the order does not fit.
    """
    lens = [it.D if it.stay else it.ati[1] - it.ati[0] for it in items]
    lo = [it.A for it in items]
    hi = [it.B if it.stay else it.A for it in items]
    early: list[int] = []
    t = -math.inf
    for i in range(len(items)):
        e = max(lo[i], t)
        if e > hi[i]:
            return None
        early.append(int(e))
        t = e + lens[i]
    late = [0] * len(items)
    late[-1] = hi[-1]
    for i in range(len(items) - 2, -1, -1):
        late[i] = min(hi[i], late[i + 1] - lens[i])
    beta = [
        _round(early[i] + lens[i] + lams[i] * (late[i + 1] - early[i] - lens[i]))
        for i in range(len(items) - 1)
    ]
    out = []
    for i in range(len(items)):
        x1 = max(lo[i], beta[i - 1]) if i > 0 else lo[i]
        x2 = min(hi[i], beta[i] - lens[i]) if i < len(items) - 1 else hi[i]
        assert x1 <= x2, (items, lams)
        out.append((x1, x2))
    return out


def _edf(items: Sequence[_Item]) -> list[_Item]:
    return sorted(items, key=lambda it: (it.ati[1], it.A, it.index))


def _orders(items: Sequence[_Item]) -> Iterator[tuple[_Item, ...]]:
    """Permutations, the earliest-deadline-first one first."""
    return itertools.permutations(_edf(items))


def _sequence_options(items: Sequence[_Item], tau: float) -> Iterator[_Option]:
    """Every item placed one after another (patrols keep their ATI): orders x slack splits."""
    if not any(it.stay for it in items):
        return

    def per_order(order: tuple[_Item, ...]) -> Iterator[_Option]:
        seen: set[tuple[tuple[int, int], ...]] = set()
        for prof in _profiles(len(order)):
            wins = _sequence(order, prof)
            if wins is None:
                return
            key = tuple(wins)
            if key in seen:
                continue
            seen.add(key)
            repl: dict[int, tuple[Formula, ...]] = {}
            parts = []
            for it, (x1, x2) in zip(order, wins, strict=True):
                if it.stay:
                    f = _stay_formula(it, x1, x2)
                    repl[it.index] = (f,)
                    parts.append(format_formula(f))
                else:
                    parts.append(f"{format_formula(_formula_of(it.st))} (kept)")
            yield _Option(repl, "nested sub-tasks one after another: " + ", then ".join(parts))

    groups = [Lazy(per_order(o)) for o in itertools.islice(_orders(items), _MAX_ORDERS)]
    yield from by_rank(groups)


_MAX_ORDERS = 120
"""Orders of one cluster tried at most (all of them up to 5 nested sub-tasks)."""


def by_rank(groups: Sequence[Lazy[T]] | Lazy[Lazy[T]]) -> Iterator[T]:
    """Items of groups of items, by (group index + index in group): cheapest first.

    ``groups`` may itself be lazy; every group is pulled only as far as needed.
    """
    lazy: Lazy[Lazy[T]] = groups if isinstance(groups, Lazy) else Lazy(groups)
    level = 0
    while True:
        more = False
        for g in range(level + 1):
            grp = lazy.get(g)
            if grp is None:
                break
            item = grp.get(level - g)
            if item is not None:
                yield item
            n = grp.known_length()
            if n is None or g + n - 1 > level:
                more = True
        if not more and lazy.get(level + 1) is None:
            return
        level += 1


def _formula_of(st: SubTask) -> Formula:
    tau = st.tau
    match st.kind:
        case Kind.F:
            return Eventually(_iv(*st.I, tau), st.phi)
        case Kind.G:
            return Always(_iv(*st.I, tau), st.phi)
        case Kind.FG:
            assert st.I2 is not None
            return Eventually(_iv(*st.I, tau), Always(_iv(*st.I2, tau), st.phi))
        case Kind.GF:
            assert st.I2 is not None
            return Always(_iv(*st.I, tau), Eventually(_iv(*st.I2, tau), st.phi))
    raise ValueError(st.kind)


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
    l = start  # noqa: E741
    moved = True
    while moved:
        moved = False
        for h1, h2 in holes:
            if l < h2 and l + W > h1:
                l = h2  # noqa: E741
                moved = True
        if l > high:
            return None
    return l


def _hole_free(target: int, low: int, W: int, holes: Sequence[tuple[int, int]]) -> int | None:
    """The largest ``l`` in ``[low, target]`` with ``[l, l+W]`` off every hole's interior."""
    l = target  # noqa: E741
    moved = True
    while moved:
        moved = False
        for h1, h2 in holes:
            if l < h2 and l + W > h1:
                l = h1 - W  # noqa: E741
                moved = True
        if l < low:
            return None
    return l


def _unroll(
    patrols: Sequence[_Item], holes: Sequence[tuple[int, int]], frac: Fraction, tau: float
) -> tuple[dict[int, tuple[Formula, ...]], list[str]] | None:
    """Every patrol as a chain of visits (phases interleaved), jumping the ``holes``."""
    holes = sorted(holes)
    repl: dict[int, tuple[Formula, ...]] = {}
    notes: list[str] = []
    m = len(patrols)
    for j, p in enumerate(patrols):
        if p.D == 0:  # G[a,b] F[c,c] φ = G[a+c, b+c] φ
            f = Always(_iv(p.A, p.B, tau), p.st.phi)
            repl[p.index] = (f,)
            notes.append(format_formula(f))
            continue
        inside = [h for h in holes if overlap(h, (p.A, p.B + p.D))]
        longest = max((h2 - h1 for h1, h2 in inside), default=0)
        if inside:  # H + W <= S = E - W jumps a hole of length H
            wmax = max(0, (p.D - longest) // 2)
            W = min(wmax, _round(2 * frac * wmax))
        else:
            W = _round(frac * p.D)
        W = max(0, min(W, p.D - 1))
        S = p.D - W
        offset = S - (j * S) // m
        wins = chain(p.A, p.B, p.D, W, offset, inside)
        if wins is None:
            return None
        visits = tuple(Eventually(_iv(lo, hi, tau), p.st.phi) for lo, hi in wins)
        repl[p.index] = visits
        notes.append(
            f"{format_formula(_formula_of(p.st))} as {len(visits)} visits "
            f"F{_ivs(*wins[0], tau)} .. F{_ivs(*wins[-1], tau)} {_phi_text(p.st.phi)}"
        )
    return repl, notes


def _patrols_clash(patrols: Sequence[_Item]) -> bool:
    return any(overlap(p.ati, q.ati) for p, q in itertools.combinations(patrols, 2))


def _unroll_options(items: Sequence[_Item], tau: float) -> Iterator[_Option]:
    """Patrols unrolled into interleaved visit chains, stays pinned with visits around them.

    Varied lazily: the order of the stays and the split of their windows, the width of the
    visit windows, and where in its window a stay inside a patrol goes (middle, start, end).
    """
    stays = [it for it in items if it.stay]
    patrols = [it for it in items if not it.stay]
    if not patrols:
        return
    fractions = (Fraction(1, 2), Fraction(1, 3), Fraction(2, 3))

    def build(
        stay_order: tuple[_Item, ...],
        prof: tuple[Fraction, ...],
        frac: Fraction,
        where: Fraction,
    ) -> _Option | None:
        repl: dict[int, tuple[Formula, ...]] = {}
        holes: list[tuple[int, int]] = []
        notes: list[str] = []
        if stay_order:
            wins = (
                _sequence(stay_order, prof)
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
                    x1 = x1 + _round(where * (x2 - x1 - width))
                    x2 = x1 + width
                holes.append((x1, x2 + it.D))
                f = _stay_formula(it, x1, x2)
                repl[it.index] = (f,)
                notes.append(format_formula(f))
        unrolled = _unroll(patrols, holes, frac, tau)
        if unrolled is None:
            return None
        repl.update(unrolled[0])
        notes.extend(unrolled[1])
        what = "patrols unrolled into visits"
        if stays:
            what += " around the stays"
        return _Option(repl, f"{what}: " + "; ".join(notes))

    def gen() -> Iterator[_Option]:
        seen: set[str] = set()
        orders = list(itertools.islice(_orders(stays), 24)) if stays else [()]
        profs = _profiles(len(stays)) if stays else [()]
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


def _phi_text(phi: Formula) -> str:
    text = format_formula(phi)
    return text if text.replace("_", "").isalnum() or text.startswith("!") else f"({text})"


def _keep_one_options(items: Sequence[_Item], tau: float) -> Iterator[_Option]:
    """Patrols only: one kept as it is, the others unrolled into visits (their ATIs may overlap
    the kept one, visits being non-nested)."""
    if any(it.stay for it in items):
        return
    for keep in sorted(items, key=lambda it: -(it.B - it.A)):
        rest = [it for it in items if it is not keep]
        for opt in _unroll_options(rest, tau) if len(rest) > 0 else ():
            yield _Option(
                opt.replacements,
                f"{format_formula(_formula_of(keep.st))} kept; " + opt.description,
            )


def _merge_options(items: Sequence[_Item], tau: float) -> Iterator[_Option]:
    """Stays whose start windows meet, as one stay in the conjunction of their regions."""
    if any(not it.stay for it in items):
        return
    lo = max(it.A for it in items)
    hi = min(it.B for it in items)
    if lo > hi:
        return
    dmax = max(it.D for it in items)
    phis = tuple(it.st.phi for it in items)
    f = Eventually(_iv(lo, hi, tau), Always(_iv(0, dmax, tau), And(phis)))
    first = min(it.index for it in items)
    repl = {it.index: () for it in items}
    repl[first] = (f,)
    sources = {first: " & ".join(it.source for it in sorted(items, key=lambda it: it.index))}
    yield _Option(
        repl,
        f"stays together (needs their regions to meet): {format_formula(f)}",
        sources,
        (And(phis),),
    )


def _pin(it: _Item, x: int, phi: Formula | None = None) -> Formula:
    """The stay started exactly at ``x``: ``F[x-c,x-c] G[c,d] φ = G[x, x+D] φ`` (non-nested)."""
    return Always(_iv(x, x + it.D, it.st.tau), it.st.phi if phi is None else phi)


def _stay_windows(stays: Sequence[_Item]) -> list[tuple[_Item, int, int]] | None:
    """Start windows of the stays one after another (EDF order, even split), if they fit."""
    order = _edf(stays)
    if len(order) == 1:
        return [(order[0], order[0].A, order[0].B)]
    wins = _sequence(order, _profiles(len(order))[0])
    if wins is None:
        return None
    return [(it, x1, x2) for it, (x1, x2) in zip(order, wins, strict=True)]


def _pinned_options(items: Sequence[_Item], tau: float) -> Iterator[_Option]:
    """Stays inside patrols pinned to one start (plain ``G``), the patrols kept as they are."""
    stays = [it for it in items if it.stay]
    patrols = [it for it in items if not it.stay]
    if not stays or not patrols or _patrols_clash(patrols):
        return  # (clashing patrols: unrolled by _unroll_options)
    wins = _stay_windows(stays)
    if wins is None:
        return
    repl: dict[int, tuple[Formula, ...]] = {}
    for it, x1, x2 in wins:
        if any(p.D < it.D for p in patrols if overlap(p.ati, (x1, x2 + it.D))):
            return  # no visit possible during the stay: see _pinned_together_options
        repl[it.index] = (_pin(it, (x1 + x2) // 2),)
    notes = ", ".join(format_formula(f[0]) for f in repl.values())
    yield _Option(repl, f"stays pinned inside the patrols: {notes}")


def _pin_at(it: _Item, x1: int, x2: int, patrols: Sequence[_Item]) -> int:
    """A start in ``[x1, x2]``, the middle unless that puts the stay inside a patrol it
    cannot leave for a visit (period shorter than the stay); then the nearest start outside."""
    short = [p.ati for p in patrols if p.D < it.D]
    mid = (x1 + x2) // 2
    free = [x for x in range(x1, x2 + 1) if not any(overlap((x, x + it.D), ati) for ati in short)]
    return min(free, key=lambda x: abs(x - mid)) if free else mid


def _avoid_short(it: _Item, x1: int, x2: int, patrols: Sequence[_Item]) -> tuple[int, int] | None:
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


def _pinned_together_options(items: Sequence[_Item], tau: float) -> Iterator[_Option]:
    """Last resort: stays pinned where they can start, planned in the intersection with the
    regions they overlap in time (other stays, patrols); ``requires`` names those."""
    stays = [it for it in items if it.stay]
    patrols = [it for it in items if not it.stay]
    if not stays:
        return
    placed: list[tuple[_Item, int]] = []
    wins = _stay_windows(stays)
    if wins is not None:
        placed = [(it, _pin_at(it, x1, x2, patrols)) for it, x1, x2 in wins]
    else:
        t = -math.inf
        for it in _edf(stays):
            x = int(min(max(it.A, t), it.B))
            placed.append((it, x))
            t = x + it.D
    repl: dict[int, tuple[Formula, ...]] = {}
    requires: list[Formula] = []
    for it, x in placed:
        span = (x, x + it.D)
        others = [o.st.phi for o, y in placed if o is not it and overlap(span, (y, y + o.D))]
        others += [p.st.phi for p in patrols if p.D < it.D and overlap(span, p.ati)]
        phi = And((it.st.phi, *others)) if others else it.st.phi
        if others:
            requires.append(phi)
        repl[it.index] = (_pin(it, x, phi),)
    if _patrols_clash(patrols):  # unrolled, jumping the stays that are not in their regions
        holes = [(x, x + it.D) for it, x in placed if not any(p.D < it.D for p in patrols)]
        unrolled = _unroll(patrols, holes, Fraction(1, 2), tau)
        if unrolled is None:
            return
        repl.update(unrolled[0])
    notes = ", ".join(format_formula(f[0]) for f in repl.values())
    what = (
        "stays pinned, in the intersection where they overlap (needs the regions to meet)"
        if requires
        else "stays pinned"
    )
    yield _Option(repl, f"{what}: {notes}", requires=tuple(requires))


def _cluster_options(items: Sequence[_Item], tau: float) -> Iterator[_Option]:
    makers: tuple[Callable[[Sequence[_Item], float], Iterator[_Option]], ...] = (
        _sequence_options,
        _unroll_options,
        _keep_one_options,
        _pinned_options,
        _merge_options,
        _pinned_together_options,
    )
    seen: set[str] = set()
    for make in makers:
        for opt in make(items, tau):
            if opt.description not in seen:
                seen.add(opt.description)
                yield opt


def _why_not(items: Sequence[_Item], tau: float) -> str:
    names = ", ".join(repr(it.source) for it in items)
    stays = [it for it in items if it.stay]
    patrols = [it for it in items if not it.stay]
    detail = ""
    if len(stays) > 1 and not patrols:
        need = sum(it.D for it in stays)
        lo = min(it.A for it in stays)
        hi = max(it.B + it.D for it in stays)
        detail = (
            f": the stays take {fmt_time(_sec(need, tau))} s one after another but fit only in "
            f"{_ivs(lo, hi, tau)}, and their windows do not meet for one stay in both regions"
        )
    elif stays and patrols:
        worst = max(stays, key=lambda it: it.D)
        short = min(patrols, key=lambda it: it.D)
        if worst.D > short.D:
            detail = (
                f": the stay of {fmt_time(_sec(worst.D, tau))} s in {worst.source!r} is longer "
                f"than the {fmt_time(_sec(short.D, tau))} s between visits that "
                f"{short.source!r} needs, and it cannot be placed outside the patrol"
            )
    return f"nested sub-tasks {names} overlap in time and no schedule fits them{detail}"


def _clusters(items: list[_Item]) -> list[list[_Item]]:
    parent = list(range(len(items)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i, j in itertools.combinations(range(len(items)), 2):
        if overlap(items[i].ati, items[j].ati):
            parent[find(i)] = find(j)
    groups: dict[int, list[_Item]] = {}
    for i, it in enumerate(items):
        groups.setdefault(find(i), []).append(it)
    return [g for g in groups.values() if len(g) > 1]


def schedules(
    conjuncts: Sequence[Formula], tau: float, sources: Sequence[str] | None = None
) -> Iterator[Schedule]:
    """Lazily, cheapest first, conjunctions satisfying Assumption 2 that imply ``conjuncts``.

    ``conjuncts`` are sub-tasks in the fragment (eq. 4a-4b, one formula each); ``sources``
    the user's text each came from (default: the conjunct itself).  When the spec already
    satisfies Assumption 2 the only schedule is the spec, unchanged (``exact``).  Raises
    :class:`FragmentError` for a conjunct outside the fragment and :class:`Unschedulable`
    (eagerly, before the first schedule) when overlapping nested sub-tasks fit no schedule.
    """
    conj = tuple(conjuncts)
    srcs = tuple(sources) if sources is not None else tuple(format_formula(c) for c in conj)
    per = [conjunct_subtasks(c, tau) for c in conj]
    items = [
        _item(i, subs[0], srcs[i])
        for i, subs in enumerate(per)
        if len(subs) == 1 and subs[0].nested
    ]
    clusters = _clusters(items)
    if not clusters:
        return iter([Schedule(conj, srcs, tau)])
    options = [Lazy(_cluster_options(c, tau)) for c in clusters]
    for c, opts in zip(clusters, options, strict=True):
        if opts.get(0) is None:
            raise Unschedulable(_why_not(c, tau), tuple(it.source for it in c))
    return _combine(conj, srcs, tau, options)


def _combine(
    conj: tuple[Formula, ...], srcs: tuple[str, ...], tau: float, options: list[Lazy[_Option]]
) -> Iterator[Schedule]:
    for combo in diagonal(options):
        repl: dict[int, tuple[Formula, ...]] = {}
        new_src: dict[int, str] = {}
        for opt in combo:
            repl.update(opt.replacements)
            new_src.update(opt.sources)
        out: list[Formula] = []
        out_src: list[str] = []
        for i, c in enumerate(conj):
            fs = repl.get(i, (c,))
            out.extend(fs)
            out_src.extend([new_src.get(i, srcs[i])] * len(fs))
        yield Schedule(
            tuple(out),
            tuple(out_src),
            tau,
            "; ".join(o.description for o in combo),
            tuple(r for o in combo for r in o.requires),
        )


__all__ = [
    "Lazy",
    "Schedule",
    "Unschedulable",
    "chain",
    "conjunct_subtasks",
    "diagonal",
    "schedules",
]
