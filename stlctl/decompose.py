"""STL task decomposition along time (§3.1, eqs. 6-18).

All times are integer steps of ``tau``.  ``decompose(subtasks)`` computes the ATIs, the UATI,
the breakpoints ``ξ_0 < … < ξ_N`` (eqs. 6-7), the local UATIs (eq. 8), splits every sub-task at
the breakpoints inside its ATI (eqs. 9-11), and assigns the pieces to local tasks (eqs. 12-17):
``G`` pieces all, nested sub-tasks whole, and for a split ``F`` the set ``D_n`` of its pieces
(eq. 14), whose last piece is assigned tentatively — Algorithm 2 drops it when an earlier piece
is already satisfied by the waypoints planned before.

An until ``φ1 U[a,b] φ2`` (kind ``U``, ATI ``[0, b]``) split at breakpoints becomes one until
piece per local UATI: φ1 from the piece's start until the step ``k*`` where φ2 holds, if ``k*``
falls in the piece, else over the whole piece; only the last piece must reach φ2.
Algorithm 2 drops a piece when the waypoints planned before already met the until.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from typing import Any

from stlctl.stl.ast import fmt_time
from stlctl.stl.fragment import Kind, SubTask


@dataclass(frozen=True)
class FSet:
    """``D_n`` of eq. (14): the pieces of a split ``F`` sub-task, in time order."""

    pieces: tuple[SubTask, ...]
    local_tasks: tuple[int, ...]  # 0-based local task index of each piece

    @property
    def source(self) -> str:
        return self.pieces[0].source


@dataclass(frozen=True)
class LocalTask:
    """Ψ_ı of eq. (17): the local sub-tasks S_ı over the local UATI ``[ξ_{ı-1}, ξ_ı]``.

    ``fsets`` lists (indices into ``Decomposition.fsets``) the ``D_n`` whose last piece is
    among ``subtasks``.
    """

    index: int  # 0-based
    interval: tuple[int, int]
    subtasks: tuple[SubTask, ...]
    fsets: tuple[int, ...] = ()


@dataclass(frozen=True)
class Decomposition:
    """The result of §3.1 for one spec; ``breakpoints`` are ``ξ_0 … ξ_N`` in steps."""

    tau: float
    subtasks: tuple[SubTask, ...]
    breakpoints: tuple[int, ...]
    local_tasks: tuple[LocalTask, ...]
    fsets: tuple[FSet, ...]

    @property
    def K(self) -> int:
        """Number of steps, K = th(Ψ) / tau (eq. 5a)."""
        return self.breakpoints[-1]

    @property
    def horizon(self) -> float:
        return round(self.K * self.tau, 12)

    def seconds(self, k: int) -> float:
        return round(k * self.tau, 12)

    def to_dict(self) -> dict[str, Any]:
        """JSON form (``stlctl decompose --json``, ``decomposition.json``)."""
        sec = self.seconds
        return {
            "tau": self.tau,
            "horizon": self.horizon,
            "K": self.K,
            "breakpoints": [sec(x) for x in self.breakpoints],
            "subtasks": [
                {
                    "subtask": str(s),
                    "kind": s.kind.value,
                    "ati": [sec(s.ati[0]), sec(s.ati[1])],
                    "source": s.source,
                }
                for s in self.subtasks
            ],
            "local_tasks": [
                {
                    "index": lt.index + 1,
                    "interval": [sec(lt.interval[0]), sec(lt.interval[1])],
                    "subtasks": [str(s) for s in lt.subtasks],
                }
                for lt in self.local_tasks
            ],
            "fsets": [
                {
                    "source": d.source,
                    "pieces": [str(p) for p in d.pieces],
                    "local_tasks": [i + 1 for i in d.local_tasks],
                }
                for d in self.fsets
            ],
        }

    def describe_interval(self, iv: tuple[int, int]) -> str:
        return f"[{fmt_time(self.seconds(iv[0]))},{fmt_time(self.seconds(iv[1]))}]"


def breakpoints(subtasks: list[SubTask] | tuple[SubTask, ...]) -> tuple[int, ...]:
    """``ord({0} ∪ S_ξ)`` of eqs. (6)-(7)."""
    nested = [s.ati for s in subtasks if s.nested]
    s_xi = {s.ati[1] for s in subtasks if not any(lo < s.ati[1] < hi for lo, hi in nested)}
    return tuple(sorted({0} | s_xi))


def _containing(bps: tuple[int, ...], lo: int, hi: int) -> int:
    """The (first) local UATI index ı with ``[lo, hi] ⊆ [ξ_{ı-1}, ξ_ı]`` (bisection)."""
    i = max(1, bisect.bisect_left(bps, hi, lo=1))
    assert bps[i - 1] <= lo and hi <= bps[i], (lo, hi, bps)  # by eqs. (8), (11)
    return i - 1


def decompose(subtasks: list[SubTask] | tuple[SubTask, ...]) -> Decomposition:
    """Eqs. (6)-(18) for the sub-tasks of one spec (see module docstring)."""
    subtasks = tuple(subtasks)
    tau = subtasks[0].tau
    bps = breakpoints(subtasks)
    n_local = max(1, len(bps) - 1)
    if len(bps) == 1:  # every ATI is [0, 0]
        bps = (0, 0)
    buckets: list[list[SubTask]] = [[] for _ in range(n_local)]
    fset_of_task: list[list[int]] = [[] for _ in range(n_local)]
    fsets: list[FSet] = []
    for s in subtasks:
        lo, hi = s.ati
        if s.nested:
            buckets[_containing(bps, lo, hi)].append(s)
            continue
        inner = bps[bisect.bisect_right(bps, lo) : bisect.bisect_left(bps, hi)]
        eta = [lo, *inner, hi] if hi > lo else [lo]  # eqs. (9)-(10)
        pieces = [(eta[j - 1], eta[j]) for j in range(1, len(eta))] or [(lo, hi)]  # eq. (11)
        if len(pieces) == 1:
            buckets[_containing(bps, lo, hi)].append(s)
        elif s.kind == Kind.G or s.kind == Kind.U:  # eq. (12)
            for a, b in pieces:
                buckets[_containing(bps, a, b)].append(s.with_interval(a, b))
        else:  # F, eqs. (13)-(15)
            parts = tuple(s.with_interval(a, b) for a, b in pieces)
            where = tuple(_containing(bps, a, b) for a, b in pieces)
            fsets.append(FSet(parts, where))
            buckets[where[-1]].append(parts[-1])
            fset_of_task[where[-1]].append(len(fsets) - 1)
    local = tuple(
        LocalTask(i, (bps[i], bps[i + 1]), tuple(buckets[i]), tuple(fset_of_task[i]))
        for i in range(n_local)
    )
    return Decomposition(tau, subtasks, bps, local, tuple(fsets))


__all__ = ["Decomposition", "FSet", "LocalTask", "breakpoints", "decompose"]
