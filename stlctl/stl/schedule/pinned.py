"""Stays pinned to one start (``F[x,x] G[c,d] φ = G[x+c, x+d] φ``, free of Assumption 2): inside
patrols kept as they are, or as a last resort in the intersection of the regions they overlap."""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from fractions import Fraction

from stlctl.stl.ast import And, Formula, format_formula
from stlctl.stl.fragment import overlap
from stlctl.stl.schedule.items import Item, Option, pin
from stlctl.stl.schedule.patrols import patrols_clash, unroll
from stlctl.stl.schedule.sequence import edf, one_after_another, profiles


def _stay_windows(stays: Sequence[Item]) -> list[tuple[Item, int, int]] | None:
    """Start windows of the stays one after another (EDF order, even split), if they fit."""
    order = edf(stays)
    if len(order) == 1:
        return [(order[0], order[0].A, order[0].B)]
    wins = one_after_another(order, profiles(len(order))[0])
    if wins is None:
        return None
    return [(it, x1, x2) for it, (x1, x2) in zip(order, wins, strict=True)]


def pinned_options(items: Sequence[Item], tau: float) -> Iterator[Option]:
    """Stays inside patrols pinned to one start (plain ``G``), the patrols kept as they are."""
    stays = [it for it in items if it.stay]
    patrols = [it for it in items if not it.stay]
    if not stays or not patrols or patrols_clash(patrols):
        return  # (clashing patrols: unrolled by unroll_options)
    wins = _stay_windows(stays)
    if wins is None:
        return
    repl: dict[int, tuple[Formula, ...]] = {}
    for it, x1, x2 in wins:
        if any(p.D < it.D for p in patrols if overlap(p.ati, (x1, x2 + it.D))):
            return  # no visit possible during the stay: see pinned_together_options
        repl[it.index] = (pin(it, (x1 + x2) // 2),)
    notes = ", ".join(format_formula(f[0]) for f in repl.values())
    yield Option(repl, f"stays pinned inside the patrols: {notes}")


def _pin_at(it: Item, x1: int, x2: int, patrols: Sequence[Item]) -> int:
    """A start in ``[x1, x2]``, the middle unless that puts the stay inside a patrol it
    cannot leave for a visit (period shorter than the stay); then the nearest start outside."""
    short = [p.ati for p in patrols if p.D < it.D]
    mid = (x1 + x2) // 2
    free = [x for x in range(x1, x2 + 1) if not any(overlap((x, x + it.D), ati) for ati in short)]
    return min(free, key=lambda x: abs(x - mid)) if free else mid


def pinned_together_options(items: Sequence[Item], tau: float) -> Iterator[Option]:
    """Last resort: stays pinned where they can start, planned in the intersection with the
    regions they overlap in time (other stays, patrols); ``requires`` names those."""
    stays = [it for it in items if it.stay]
    patrols = [it for it in items if not it.stay]
    if not stays:
        return
    placed: list[tuple[Item, int]] = []
    wins = _stay_windows(stays)
    if wins is not None:
        placed = [(it, _pin_at(it, x1, x2, patrols)) for it, x1, x2 in wins]
    else:
        t = -math.inf
        for it in edf(stays):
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
        repl[it.index] = (pin(it, x, phi),)
    if patrols_clash(patrols):  # unrolled, jumping the stays that are not in their regions
        holes = [(x, x + it.D) for it, x in placed if not any(p.D < it.D for p in patrols)]
        unrolled = unroll(patrols, holes, Fraction(1, 2), tau)
        if unrolled is None:
            return
        repl.update(unrolled[0])
    notes = ", ".join(format_formula(f[0]) for f in repl.values())
    what = (
        "stays pinned, in the intersection where they overlap (needs the regions to meet)"
        if requires
        else "stays pinned"
    )
    yield Option(repl, f"{what}: {notes}", requires=tuple(requires))
