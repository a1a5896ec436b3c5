"""The schedules of a spec: clusters of nested sub-tasks that overlap in time, each cluster's
options in a fixed order of preference, combined cheapest first (:func:`schedules`)."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator, Sequence

from stlctl.stl.ast import Formula, fmt_time, format_formula
from stlctl.stl.fragment import Kind, overlap
from stlctl.stl.lazy import Lazy, diagonal
from stlctl.stl.schedule.items import (
    Item,
    Option,
    Schedule,
    Unschedulable,
    conjunct_subtasks,
    item_of,
    ivs,
    sec,
)
from stlctl.stl.schedule.patrols import Free, VisitOrder, keep_one_options, unroll_options
from stlctl.stl.schedule.pinned import pinned_options, pinned_together_options
from stlctl.stl.schedule.sequence import merge_options, sequence_options


def _cluster_options(
    items: Sequence[Item],
    tau: float,
    free: Sequence[Free] = (),
    order: VisitOrder | None = None,
) -> Iterator[Option]:
    makers: tuple[Callable[[Sequence[Item], float], Iterator[Option]], ...] = (
        sequence_options,
        lambda its, t: unroll_options(its, t, free, order),
        keep_one_options,
        pinned_options,
        merge_options,
        pinned_together_options,
    )
    seen: set[str] = set()
    for make in makers:
        for opt in make(items, tau):
            if opt.description not in seen:
                seen.add(opt.description)
                yield opt


def _why_not(items: Sequence[Item], tau: float) -> str:
    names = ", ".join(repr(it.source) for it in items)
    stays = [it for it in items if it.stay]
    patrols = [it for it in items if not it.stay]
    detail = ""
    if len(stays) > 1 and not patrols:
        need = sum(it.D for it in stays)
        lo = min(it.A for it in stays)
        hi = max(it.B + it.D for it in stays)
        detail = (
            f": the stays take {fmt_time(sec(need, tau))} s one after another but fit only in "
            f"{ivs(lo, hi, tau)}, and their windows do not meet for one stay in both regions"
        )
    elif stays and patrols:
        worst = max(stays, key=lambda it: it.D)
        short = min(patrols, key=lambda it: it.D)
        if worst.D > short.D:
            detail = (
                f": the stay of {fmt_time(sec(worst.D, tau))} s in {worst.source!r} is longer "
                f"than the {fmt_time(sec(short.D, tau))} s between visits that "
                f"{short.source!r} needs, and it cannot be placed outside the patrol"
            )
    return f"nested sub-tasks {names} overlap in time and no schedule fits them{detail}"


def _clusters(items: list[Item]) -> list[list[Item]]:
    parent = list(range(len(items)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i, j in itertools.combinations(range(len(items)), 2):
        if overlap(items[i].ati, items[j].ati):
            parent[find(i)] = find(j)
    groups: dict[int, list[Item]] = {}
    for i, it in enumerate(items):
        groups.setdefault(find(i), []).append(it)
    return [g for g in groups.values() if len(g) > 1]


def schedules(
    conjuncts: Sequence[Formula],
    tau: float,
    sources: Sequence[str] | None = None,
    order: VisitOrder | None = None,
) -> Iterator[Schedule]:
    """Lazily, cheapest first, conjunctions satisfying Assumption 2 that imply ``conjuncts``.

    ``conjuncts`` are sub-tasks in the fragment (eq. 4a-4b, one formula each); ``sources``
    the user's text each came from (default: the conjunct itself); ``order`` the order of
    plain visits that share a window when a patrols' cycle spreads them (default the
    spec's).  When the spec already
    satisfies Assumption 2 the only schedule is the spec, unchanged (``exact``).  Raises
    :class:`FragmentError` for a conjunct outside the fragment and :class:`Unschedulable`
    (eagerly, before the first schedule) when overlapping nested sub-tasks fit no schedule.
    """
    conj = tuple(conjuncts)
    srcs = tuple(sources) if sources is not None else tuple(format_formula(c) for c in conj)
    per = [conjunct_subtasks(c, tau) for c in conj]
    items = [
        item_of(i, subs[0], srcs[i])
        for i, subs in enumerate(per)
        if len(subs) == 1 and subs[0].nested
    ]
    clusters = _clusters(items)
    if not clusters:
        return iter([Schedule(conj, srcs, tau)])
    free = [
        Free(i, subs[0].phi, *subs[0].I)
        for i, subs in enumerate(per)
        if len(subs) == 1 and subs[0].kind == Kind.F and subs[0].I[1] > subs[0].I[0]
    ]
    options = [
        Lazy(_cluster_options(c, tau, _first_cluster(free, c, clusters), order)) for c in clusters
    ]
    for c, opts in zip(clusters, options, strict=True):
        if opts.get(0) is None:
            raise Unschedulable(_why_not(c, tau), tuple(it.source for it in c))
    return _combine(conj, srcs, tau, options)


def _first_cluster(
    free: Sequence[Free], cluster: Sequence[Item], clusters: Sequence[Sequence[Item]]
) -> list[Free]:
    """The free visits whose window first meets ``cluster``'s span (each visit goes to one
    cluster only, so that two clusters' options never replace it both)."""

    def span(c: Sequence[Item]) -> tuple[int, int]:
        return min(it.ati[0] for it in c), max(it.ati[1] for it in c)

    return [
        v
        for v in free
        if next((c for c in clusters if overlap((v.A, v.B), span(c))), None) is cluster
    ]


def _combine(
    conj: tuple[Formula, ...], srcs: tuple[str, ...], tau: float, options: list[Lazy[Option]]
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
