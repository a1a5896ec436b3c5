"""Stays one after another (orders x slack splits of their ``F`` windows), and stays whose
start windows meet merged into one stay in the conjunction of their regions."""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Sequence
from fractions import Fraction

from stlctl.stl.ast import Always, And, Eventually, Formula, format_formula
from stlctl.stl.lazy import Lazy, by_rank
from stlctl.stl.schedule.items import Item, Option, formula_of, iv, round_half, stay_formula


def profiles(k: int) -> list[tuple[Fraction, ...]]:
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


def one_after_another(
    items: Sequence[Item], lams: Sequence[Fraction]
) -> list[tuple[int, int]] | None:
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
        round_half(early[i] + lens[i] + lams[i] * (late[i + 1] - early[i] - lens[i]))
        for i in range(len(items) - 1)
    ]
    out = []
    for i in range(len(items)):
        x1 = max(lo[i], beta[i - 1]) if i > 0 else lo[i]
        x2 = min(hi[i], beta[i] - lens[i]) if i < len(items) - 1 else hi[i]
        assert x1 <= x2, (items, lams)
        out.append((x1, x2))
    return out


def edf(items: Sequence[Item]) -> list[Item]:
    return sorted(items, key=lambda it: (it.ati[1], it.A, it.index))


def edf_orders(items: Sequence[Item]) -> Iterator[tuple[Item, ...]]:
    """Permutations, the earliest-deadline-first one first."""
    return itertools.permutations(edf(items))


def sequence_options(items: Sequence[Item], tau: float) -> Iterator[Option]:
    """Every item placed one after another (patrols keep their ATI): orders x slack splits."""
    if not any(it.stay for it in items):
        return

    def per_order(order: tuple[Item, ...]) -> Iterator[Option]:
        seen: set[tuple[tuple[int, int], ...]] = set()
        for prof in profiles(len(order)):
            wins = one_after_another(order, prof)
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
                    f = stay_formula(it, x1, x2)
                    repl[it.index] = (f,)
                    parts.append(format_formula(f))
                else:
                    parts.append(f"{format_formula(formula_of(it.st))} (kept)")
            yield Option(repl, "nested sub-tasks one after another: " + ", then ".join(parts))

    groups = [Lazy(per_order(o)) for o in itertools.islice(edf_orders(items), _MAX_ORDERS)]
    yield from by_rank(groups)


_MAX_ORDERS = 120
"""Orders of one cluster tried at most (all of them up to 5 nested sub-tasks)."""


def merge_options(items: Sequence[Item], tau: float) -> Iterator[Option]:
    """Stays whose start windows meet, as one stay in the conjunction of their regions."""
    if any(not it.stay for it in items):
        return
    lo = max(it.A for it in items)
    hi = min(it.B for it in items)
    if lo > hi:
        return
    dmax = max(it.D for it in items)
    phis = tuple(it.st.phi for it in items)
    f = Eventually(iv(lo, hi, tau), Always(iv(0, dmax, tau), And(phis)))
    first = min(it.index for it in items)
    repl = {it.index: () for it in items}
    repl[first] = (f,)
    sources = {first: " & ".join(it.source for it in sorted(items, key=lambda it: it.index))}
    yield Option(
        repl,
        f"stays together (needs their regions to meet): {format_formula(f)}",
        sources,
        (And(phis),),
    )
