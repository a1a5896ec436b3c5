"""Typed STL syntax tree (paper eq. 2) with source positions.

Nodes are frozen dataclasses; ``pos`` is the 0-based offset of the node's first character in
the spec string and is ignored by ``==`` so that trees compare by structure.  ``str(node)``
prints the formula back in the spec's syntax with the fewest parentheses design §2's
precedence allows (``!``/``F``/``G`` tightest, then ``U``, ``&``, ``|``, ``->``; ``->`` is
right-associative).
"""

from __future__ import annotations

from dataclasses import dataclass, field


def fmt_time(x: float) -> str:
    """A time bound as written in specs: ``10`` rather than ``10.0``, ``0.5`` as is."""
    if float(x).is_integer():
        return str(int(x))
    return f"{x:.10g}"


@dataclass(frozen=True)
class Interval:
    """A compact time interval ``[a, b]`` in seconds, ``0 <= a <= b``."""

    a: float
    b: float

    def __str__(self) -> str:
        return f"[{fmt_time(self.a)},{fmt_time(self.b)}]"

    def shift(self, other: Interval) -> Interval:
        """Minkowski sum ``self ⊕ other`` (paper §2 notation)."""
        return Interval(self.a + other.a, self.b + other.b)


@dataclass(frozen=True)
class Formula:
    """Base of all nodes."""

    def __str__(self) -> str:
        # kept on the node once made: nodes are immutable, and the planner labels every
        # satisfaction pair with its formula (thousands of times a solve)
        text = self.__dict__.get("_text")
        if text is None:
            text = format_formula(self)
            object.__setattr__(self, "_text", text)
        return text


@dataclass(frozen=True)
class Const(Formula):
    value: bool
    pos: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Atom(Formula):
    """A region name: true when the position lies in the region (boundary included)."""

    name: str
    pos: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Not(Formula):
    child: Formula
    pos: int = field(default=0, compare=False)


@dataclass(frozen=True)
class And(Formula):
    """n-ary conjunction (n >= 2), flattened by the parser."""

    children: tuple[Formula, ...]
    pos: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Or(Formula):
    """n-ary disjunction (n >= 2), flattened by the parser."""

    children: tuple[Formula, ...]
    pos: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Eventually(Formula):
    interval: Interval
    child: Formula
    pos: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Always(Formula):
    interval: Interval
    child: Formula
    pos: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Until(Formula):
    interval: Interval
    left: Formula
    right: Formula
    pos: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Implies(Formula):
    """``left -> right`` (design §2): the loosest operator, right-associative; ``!left | right``."""

    left: Formula
    right: Formula
    pos: int = field(default=0, compare=False)


# precedence levels, loosest first
_IMPLIES, _OR, _AND, _UNTIL, _UNARY = -1, 0, 1, 2, 3


def _level(f: Formula) -> int:
    if isinstance(f, Implies):
        return _IMPLIES
    if isinstance(f, Or):
        return _OR
    if isinstance(f, And):
        return _AND
    if isinstance(f, Until):
        return _UNTIL
    return _UNARY


def _wrap(f: Formula, min_level: int) -> str:
    s = format_formula(f)
    return f"({s})" if _level(f) < min_level else s


def format_formula(f: Formula) -> str:
    """The formula in spec syntax (parses back to an equal tree)."""
    match f:
        case Const(value=v):
            return "true" if v else "false"
        case Atom(name=n):
            return n
        case Not(child=c):
            return "!" + _wrap(c, _UNARY)
        case And(children=cs):
            return " & ".join(
                _wrap(c, _AND + 1) if isinstance(c, And) else _wrap(c, _AND) for c in cs
            )
        case Or(children=cs):
            return " | ".join(_wrap(c, _OR + 1) if isinstance(c, Or) else _wrap(c, _OR) for c in cs)
        case Eventually(interval=i, child=c):
            return f"F{i} " + _wrap(c, _UNARY)
        case Always(interval=i, child=c):
            return f"G{i} " + _wrap(c, _UNARY)
        case Until(interval=i, left=lhs, right=rhs):
            return f"{_wrap(lhs, _UNARY)} U{i} {_wrap(rhs, _UNARY)}"
        case Implies(left=lhs, right=rhs):
            return f"{_wrap(lhs, _OR)} -> {_wrap(rhs, _IMPLIES)}"
    raise TypeError(f"not an STL node: {f!r}")


def atoms(f: Formula) -> set[str]:
    """The region names a formula mentions."""
    match f:
        case Atom(name=n):
            return {n}
        case Const():
            return set()
        case Not(child=c) | Eventually(child=c) | Always(child=c):
            return atoms(c)
        case And(children=cs) | Or(children=cs):
            out: set[str] = set()
            for c in cs:
                out |= atoms(c)
            return out
        case Until(left=lhs, right=rhs) | Implies(left=lhs, right=rhs):
            return atoms(lhs) | atoms(rhs)
    raise TypeError(f"not an STL node: {f!r}")


def is_state_formula(f: Formula) -> bool:
    """True when ``f`` has no temporal operator (a ``! & |`` combination of atoms)."""
    match f:
        case Atom() | Const():
            return True
        case Not(child=c):
            return is_state_formula(c)
        case And(children=cs) | Or(children=cs):
            return all(is_state_formula(c) for c in cs)
        case Implies(left=lhs, right=rhs):
            return is_state_formula(lhs) and is_state_formula(rhs)
    return False


def horizon(f: Formula) -> float:
    """The formula's time horizon in seconds (how far into the future it looks)."""
    match f:
        case Atom() | Const():
            return 0.0
        case Not(child=c):
            return horizon(c)
        case And(children=cs) | Or(children=cs):
            return max(horizon(c) for c in cs)
        case Eventually(interval=i, child=c) | Always(interval=i, child=c):
            return i.b + horizon(c)
        case Until(interval=i, left=lhs, right=rhs):
            return i.b + max(horizon(lhs), horizon(rhs))
        case Implies(left=lhs, right=rhs):
            return max(horizon(lhs), horizon(rhs))
    raise TypeError(f"not an STL node: {f!r}")


def reached_atoms(f: Formula, positive: bool = True) -> set[str]:
    """The atoms the robot may have to be *in* to satisfy ``f``: those under an even number of
    negations (``a -> b`` negates ``a``).  A region only avoided (``G !p``) is not among them."""
    match f:
        case Atom(name=n):
            return {n} if positive else set()
        case Not(child=c):
            return reached_atoms(c, not positive)
        case And(children=cs) | Or(children=cs):
            return set().union(*(reached_atoms(c, positive) for c in cs))
        case Eventually(child=c) | Always(child=c):
            return reached_atoms(c, positive)
        case Until(left=lhs, right=rhs):
            return reached_atoms(lhs, positive) | reached_atoms(rhs, positive)
        case Implies(left=lhs, right=rhs):
            return reached_atoms(lhs, not positive) | reached_atoms(rhs, positive)
    return set()
