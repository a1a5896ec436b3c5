"""STLSat (Alg. 1): does a point sequence satisfy a local sub-task, and with which pairs.

Points ``q`` ``(N+1, 2)`` sit at steps ``k0 .. k0+N``.  Besides the paper's four cases there is
until (``φ1 U[a,b] φ2``, §2.1): φ2 at a step ``k*`` in ``[max(a, lo), b]`` and φ1 on
``[lo, k*]``, ``lo`` the start of the piece's ATI ``[lo, hi]``; a piece before the last
(``hi < b``) is also met by φ1 on the whole of it.  The pairs follow the chosen ``k*``.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from stlctl.decompose import Decomposition, LocalTask
from stlctl.geometry import polygon_signed_distance
from stlctl.pairs import SatisfactionPair
from stlctl.planner.space import RegionTable
from stlctl.regions import PlanRegion
from stlctl.stl.fragment import Kind, SubTask


def stlsat(
    q: np.ndarray, k0: int, st: SubTask, region: PlanRegion, hold: PlanRegion | None = None
) -> tuple[bool, list[int]]:
    """Algorithm 1 on points ``q`` at steps ``k0 .. k0+N`` (``hold``: R(φ1) of an until).

    Returns the verdict and the steps of the satisfaction pair set (Definition 3.4), all with
    region R(phi) — for until, R(φ1) at every step but the last, where both hold.  For ``F``
    one pair (the deepest hit); for ``G F`` a smallest subset of the hits that still has a hit
    in every patrol window, which leaves the optimiser free elsewhere.
    """
    n = len(q)
    lo, hi = st.ati
    a, b = max(lo, k0), min(hi, k0 + n - 1)
    if a > b or lo < k0 or hi > k0 + n - 1:
        return False, []
    idx = np.arange(a, b + 1)
    inside = region.contains(q[idx - k0])
    if st.kind == Kind.F:
        if not inside.any():
            return False, []
        hits = idx[inside]
        depth = polygon_signed_distance(region.exact, q[hits - k0]) if len(hits) > 1 else [0]
        return True, [int(hits[int(np.argmax(depth))])]
    if st.kind == Kind.G:
        return bool(inside.all()), [int(k) for k in idx] if inside.all() else []
    assert st.I2 is not None
    if st.kind == Kind.U:
        assert hold is not None
        held = hold.contains(q[idx - k0])
        ok, ks = _until(inside, held, idx, max(st.I2[0], lo))
        if not ok and hi < st.I2[1] and held.all():  # a piece before the last: φ1 throughout
            return True, [int(k) for k in idx]
        return ok, ks
    if st.kind == Kind.FG:
        return _stay(inside, st, a)
    return _patrol(inside, st, idx)


def _until(
    inside: np.ndarray, held: np.ndarray, idx: np.ndarray, first: int
) -> tuple[bool, list[int]]:
    """The earliest ``k* >= first`` with φ2 and φ1 on ``idx[0] .. k*`` (fewest φ1 pairs)."""
    broken = np.flatnonzero(~held)
    end = int(broken[0]) if len(broken) else len(idx)  # φ1 holds on idx[:end]
    ok = inside[:end] & (idx[:end] >= first)
    if not ok.any():
        return False, []
    j = int(np.argmax(ok))
    return True, [int(k) for k in idx[: j + 1]]


def _stay(inside: np.ndarray, st: SubTask, a: int) -> tuple[bool, list[int]]:
    assert st.I2 is not None
    a1, b1 = st.I
    a2, b2 = st.I2
    ok = np.r_[inside, False]
    for t1 in range(a1, b1 + 1):
        w = np.arange(t1 + a2, t1 + b2 + 1)
        if ok[w - a].all():
            return True, [int(k) for k in w]
    return False, []


def _patrol(inside: np.ndarray, st: SubTask, idx: np.ndarray) -> tuple[bool, list[int]]:
    """G F (Alg. 1, last case): every patrol window [s, s+e], s in [lo, hi-e], holds a hit.

    Windows hold e+1 samples, so consecutive hits may be e+1 steps apart (the paper's
    continuous-time "gap <= e" is one step stricter than the discrete semantics of §2.1)."""
    assert st.I2 is not None
    lo, hi = st.ati
    a = int(idx[0])
    e = st.I2[1] - st.I2[0]
    hits = idx[inside]
    if len(hits) == 0:
        return False, []
    count = np.r_[0, np.cumsum(inside)]  # hits in idx[:j] = count[j]
    starts = np.arange(lo, hi - e + 1) - a
    if (count[starts + e + 1] - count[starts] <= 0).any():
        return False, []
    chosen: list[int] = []
    limit = lo + e
    while True:
        h = int(hits[hits <= limit][-1])
        chosen.append(h)
        if h >= hi - e:
            break
        limit = h + e + 1
    return True, chosen


def pairs_of(
    q: np.ndarray, k0: int, st: SubTask, table: RegionTable
) -> tuple[bool, list[SatisfactionPair]]:
    """:func:`stlsat` with the satisfaction pairs themselves (until: φ1 at every step up to
    ``k*``, φ2 at ``k*``)."""
    region = table.of(st)
    if st.kind != Kind.U:
        ok, ks = stlsat(q, k0, st, region)
        return ok, [SatisfactionPair(k, st.phi, region.exact) for k in ks]
    hold = table.hold(st)
    assert st.phi1 is not None and st.I2 is not None
    ok, ks = stlsat(q, k0, st, region, hold)
    if not ok:
        return False, []
    pairs = [SatisfactionPair(k, st.phi1, hold.exact) for k in ks]
    k = ks[-1]
    if k >= max(st.I2[0], st.I[0]) and region.contains(q[k - k0])[0]:  # k* (see _until)
        pairs.append(SatisfactionPair(k, st.phi, region.exact))
    return True, pairs


def drops(
    decomp: Decomposition, task: LocalTask, table: RegionTable, gamma: np.ndarray
) -> tuple[set[int], list[SatisfactionPair]]:
    """Sub-tasks of ``task`` already met by the waypoints planned so far (``gamma``, steps
    ``0..k0``), as ids, and the pairs that meet them.

    Alg. 2's assignment rule for D_n: the last piece of a split F goes when an earlier piece is
    satisfied; likewise a later piece of a split until when φ2 held at a step ``k`` in
    ``[a, k0]`` with φ1 on ``[0, k]``.
    """
    out: set[int] = set()
    pairs: list[SatisfactionPair] = []
    for n in task.fsets:
        d = decomp.fsets[n]
        for piece in d.pieces[:-1]:
            ok, found = pairs_of(gamma, 0, piece, table)
            if ok:
                out.add(id(d.pieces[-1]))
                pairs.extend(found)
                break
    for st in _split_untils(task.subtasks):
        assert st.I2 is not None
        a, k0 = st.I2[0], len(gamma) - 1
        if a > k0:
            continue
        idx = np.arange(0, k0 + 1)
        region = table.of(st)
        ok, ks = _until(region.contains(gamma), table.hold(st).contains(gamma), idx, a)
        if ok:  # met before this piece: φ1 pairs are the earlier pieces'
            out.add(id(st))
            pairs.append(SatisfactionPair(ks[-1], st.phi, region.exact))
    return out, pairs


def _split_untils(subs: Iterable[SubTask]) -> Iterable[SubTask]:
    return (s for s in subs if s.kind == Kind.U and s.I[0] > 0)


__all__ = ["drops", "pairs_of", "stlsat"]
