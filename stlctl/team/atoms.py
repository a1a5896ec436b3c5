"""Team atoms ``robot.region``: splitting names, the robots a formula names, renaming atoms."""

from __future__ import annotations

from collections.abc import Callable

from stlctl.stl.ast import (
    Always,
    And,
    Atom,
    Const,
    Eventually,
    Formula,
    Not,
    Or,
    Until,
)


def split_atom(name: str) -> tuple[str | None, str]:
    """``"r1.hall"`` -> ``("r1", "hall")``; a bare ``"hall"`` -> ``(None, "hall")``."""
    robot, dot, region = name.partition(".")
    return (robot, region) if dot else (None, name)


def atom_nodes(f: Formula) -> list[Atom]:
    """Every atom node of ``f`` in source order (with its position)."""
    out: list[Atom] = []

    def go(g: Formula) -> None:
        match g:
            case Atom():
                out.append(g)
            case Const():
                pass
            case Not(child=c) | Eventually(child=c) | Always(child=c):
                go(c)
            case And(children=cs) | Or(children=cs):
                for c in cs:
                    go(c)
            case Until(left=lhs, right=rhs):
                go(lhs)
                go(rhs)
            case _:
                raise TypeError(f"not an STL node: {g!r}")

    go(f)
    return out


def robots_of(f: Formula) -> set[str]:
    """The robots a team formula names (atoms ``robot.region``)."""
    return {r for r, _ in (split_atom(a.name) for a in atom_nodes(f)) if r is not None}


def rename(f: Formula, fn: Callable[[str], str]) -> Formula:
    """``f`` with every atom name ``n`` replaced by ``fn(n)`` (positions kept)."""
    match f:
        case Atom(name=n):
            return Atom(fn(n), f.pos)
        case Const():
            return f
        case Not(child=c):
            return Not(rename(c, fn), f.pos)
        case And(children=cs):
            return And(tuple(rename(c, fn) for c in cs), f.pos)
        case Or(children=cs):
            return Or(tuple(rename(c, fn) for c in cs), f.pos)
        case Eventually(interval=i, child=c):
            return Eventually(i, rename(c, fn), f.pos)
        case Always(interval=i, child=c):
            return Always(i, rename(c, fn), f.pos)
        case Until(interval=i, left=lhs, right=rhs):
            return Until(i, rename(lhs, fn), rename(rhs, fn), f.pos)
    raise TypeError(f"not an STL node: {f!r}")


def strip_robot(f: Formula) -> Formula:
    """A formula naming one robot with bare region names (``r1.hall`` -> ``hall``)."""
    return rename(f, lambda n: split_atom(n)[1])


def prefix_robot(f: Formula, robot: str) -> Formula:
    """A one-robot formula with team atoms (``hall`` -> ``robot.hall``)."""
    return rename(f, lambda n: f"{robot}.{n}")


__all__ = ["atom_nodes", "prefix_robot", "rename", "robots_of", "split_atom", "strip_robot"]
