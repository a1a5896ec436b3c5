"""What schedules are made of: :class:`Schedule` (the result), nested sub-tasks as
:class:`Item` in start-time coordinates (steps), :class:`Option` (one way to schedule a
cluster) and the formulas written back from steps."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from fractions import Fraction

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
from stlctl.stl.fragment import Kind, SubTask, assumption_2_clash, push_negation, subtasks


class Unschedulable(Exception):
    """No schedule of the planner's family fits nested sub-tasks that overlap in time (a search
    outcome, not a proof that no trajectory exists: the caller reports ``unsolved`` with
    :attr:`reason`, not a bad-input error)."""

    def __init__(self, reason: str, sources: tuple[str, ...] = ()) -> None:
        super().__init__(reason)
        self.reason = reason
        self.sources = sources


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
class Item:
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
class Option:
    replacements: dict[int, tuple[Formula, ...]] = field(default_factory=dict)
    description: str = ""
    sources: dict[int, str] = field(default_factory=dict)
    requires: tuple[Formula, ...] = ()


def item_of(index: int, st: SubTask, source: str) -> Item:
    assert st.I2 is not None
    (a, b), (c, d) = st.I, st.I2
    return Item(index, st, source, a + c, b + c, d - c)


def sec(k: int, tau: float) -> float:
    return round(k * tau, 12)


def iv(lo: int, hi: int, tau: float) -> Interval:
    return Interval(sec(lo, tau), sec(hi, tau))


def ivs(lo: int, hi: int, tau: float) -> str:
    return f"[{fmt_time(sec(lo, tau))},{fmt_time(sec(hi, tau))}]"


def stay_formula(it: Item, x1: int, x2: int) -> Formula:
    """``F[x1-c, x2-c] G[c,d] φ``: the stay starting in ``[x1, x2]`` (start coordinates)."""
    st = it.st
    assert st.I2 is not None
    c, d = st.I2
    return Eventually(iv(x1 - c, x2 - c, st.tau), Always(iv(c, d, st.tau), st.phi))


def pin(it: Item, x: int, phi: Formula | None = None) -> Formula:
    """The stay started exactly at ``x``: ``F[x-c,x-c] G[c,d] φ = G[x, x+D] φ`` (non-nested)."""
    return Always(iv(x, x + it.D, it.st.tau), it.st.phi if phi is None else phi)


def formula_of(st: SubTask) -> Formula:
    tau = st.tau
    match st.kind:
        case Kind.F:
            return Eventually(iv(*st.I, tau), st.phi)
        case Kind.G:
            return Always(iv(*st.I, tau), st.phi)
        case Kind.FG:
            assert st.I2 is not None
            return Eventually(iv(*st.I, tau), Always(iv(*st.I2, tau), st.phi))
        case Kind.GF:
            assert st.I2 is not None
            return Always(iv(*st.I, tau), Eventually(iv(*st.I2, tau), st.phi))
    raise ValueError(st.kind)


def phi_text(phi: Formula) -> str:
    text = format_formula(phi)
    return text if text.replace("_", "").isalnum() or text.startswith("!") else f"({text})"


def round_half(x: Fraction) -> int:
    return math.floor(x + Fraction(1, 2))  # commutes with integer shifts (unlike round())
