"""The values of a team split (docs/design.md "Teams"): allocations with their options, joint
tasks with their candidate common times, and the :class:`Assignment` the prioritised planner
walks through (:mod:`stlctl.team.assign` builds it)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from stlctl.stl.ast import (
    Always,
    And,
    Atom,
    Const,
    Eventually,
    Formula,
    Interval,
    Not,
    Until,
    format_formula,
)
from stlctl.stl.fragment import Kind


@dataclass(frozen=True)
class Option:
    """One robot for an allocation: its strengthened sub-task (bare region names), the
    straight-line travel time ``cost`` to the region from where it last is (s), the
    ``arrival`` time there (when it is free, plus the travel, not before the window opens)
    and whether that arrival is within the window."""

    robot: str
    formula: str
    cost: float
    arrival: float
    reachable: bool


@dataclass(frozen=True)
class Allocation:
    """A sub-task some robot must do (a disjunction across robots); options best first."""

    source: str
    kind: Kind
    options: tuple[Option, ...]


@dataclass(frozen=True)
class JointTask:
    """Robots in their regions at a common time (a rendezvous).

    ``window`` (s) is where the common time ``t0`` may lie (``I``, or ``I1`` for ``F G``);
    ``hold`` the offsets ``(c, d)`` around ``t0`` during which all stay (``(0, 0)`` for
    ``F``); ``phis`` each robot's state formula with bare names; ``times`` the candidate
    ``t0`` best first; ``reachable`` whether the first is reachable by the cost model.

    ``shapes`` (an until across robots, issue 23) replaces the one shape per robot: each
    ``(robot, shape, phi)`` gives the robot ``G[0, t0] phi`` (``"before"``: φ1 of the until),
    ``F[window[0], t0] phi`` (``"reach"``: φ2 by one robot) or ``G[t0, t0] phi`` (``"at"``: φ2
    by several robots at the common time).
    """

    source: str
    kind: Kind
    robots: tuple[str, ...]
    phis: tuple[tuple[str, str], ...]
    window: tuple[float, float]
    hold: tuple[float, float]
    times: tuple[float, ...]
    reachable: bool
    shapes: tuple[tuple[str, str, str], ...] = ()

    def formula_for(self, robot: str, t0: float) -> str:
        """Robot ``robot``'s one-robot sub-task for common time ``t0``: ``G[t0+c, t0+d] phi``
        (for an until, its parts by ``shapes``, joined with ``&``)."""
        from stlctl.stl.parser import parse

        t = round_time(t0)
        if self.shapes:
            parts: list[str] = []
            for r, shape, text in self.shapes:
                if r != robot:
                    continue
                phi = parse(text)
                f: Formula
                if shape == "before":
                    f = Always(Interval(0.0, t), phi)
                elif shape == "reach":
                    f = Eventually(Interval(round_time(self.window[0]), t), phi)
                else:
                    f = Always(Interval(t, t), phi)
                parts.append(format_formula(f))
            return conjoin(parts)
        phi = parse(dict(self.phis)[robot])
        return format_formula(
            Always(Interval(round_time(t0 + self.hold[0]), round_time(t0 + self.hold[1])), phi)
        )


@dataclass(frozen=True)
class Assignment:
    """The team spec split for planning: per-robot own sub-tasks, allocations (with the
    option chosen), joint tasks (with the common time chosen) and exact splits."""

    robots: tuple[str, ...]
    own: Mapping[str, tuple[str, ...]]
    allocations: tuple[Allocation, ...] = ()
    joints: tuple[JointTask, ...] = ()
    choice: tuple[int, ...] = ()
    joint_choice: tuple[int, ...] = ()
    notes: tuple[str, ...] = field(default_factory=tuple)

    def parts(self) -> dict[str, list[str]]:
        """Each robot's one-robot sub-tasks (bare names), own first, then allocated, joint."""
        out: dict[str, list[str]] = {r: list(self.own.get(r, ())) for r in self.robots}
        for alloc, i in zip(self.allocations, self.choice, strict=True):
            opt = alloc.options[i]
            out[opt.robot].append(opt.formula)
        for joint, i in zip(self.joints, self.joint_choice, strict=True):
            for r in joint.robots:
                out[r].append(joint.formula_for(r, joint.times[i]))
        return out

    def formulas(self) -> dict[str, str]:
        """Each robot's one-robot spec (``"true"`` for a robot with nothing to do)."""
        return {r: conjoin(ps) for r, ps in self.parts().items()}

    def allocated(self) -> dict[str, str]:
        """Allocation source -> the robot chosen for it."""
        return {
            a.source: a.options[i].robot for a, i in zip(self.allocations, self.choice, strict=True)
        }

    def common_times(self) -> dict[str, float]:
        """Joint task source -> the common time chosen for it (s)."""
        return {j.source: j.times[i] for j, i in zip(self.joints, self.joint_choice, strict=True)}

    def next_option(self, allocation: int) -> Assignment | None:
        """The same assignment with allocation ``allocation`` given to its next robot
        (``None`` when its options are used up)."""
        i = self.choice[allocation] + 1
        if i >= len(self.allocations[allocation].options):
            return None
        choice = list(self.choice)
        choice[allocation] = i
        return replace(self, choice=tuple(choice))

    def next_time(self, joint: int) -> Assignment | None:
        """The same assignment with joint task ``joint`` at its next candidate common time."""
        i = self.joint_choice[joint] + 1
        if i >= len(self.joints[joint].times):
            return None
        choice = list(self.joint_choice)
        choice[joint] = i
        return replace(self, joint_choice=tuple(choice))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: per-robot formulas, allocations with options, joint tasks."""
        return {
            "robots": {
                r: {"spec": f, "own": list(self.own.get(r, ()))} for r, f in self.formulas().items()
            },
            "allocations": [
                {
                    "source": a.source,
                    "kind": a.kind.value,
                    "chosen": a.options[i].robot,
                    "options": [
                        {
                            "robot": o.robot,
                            "formula": o.formula,
                            "cost": round(o.cost, 6),
                            "arrival": round(o.arrival, 6),
                            "reachable": o.reachable,
                        }
                        for o in a.options
                    ],
                }
                for a, i in zip(self.allocations, self.choice, strict=True)
            ],
            "joints": [
                {
                    "source": j.source,
                    "kind": j.kind.value,
                    "robots": list(j.robots),
                    "window": list(j.window),
                    "hold": list(j.hold),
                    "common_time": j.times[i],
                    "times": list(j.times),
                    "reachable": j.reachable,
                    "formulas": {r: j.formula_for(r, j.times[i]) for r in j.robots},
                }
                for j, i in zip(self.joints, self.joint_choice, strict=True)
            ],
            "notes": list(self.notes),
        }


def round_time(x: float) -> float:
    """A time in seconds rounded to 1e-9 s (so sums of steps print as the user wrote them)."""
    return round(x, 9)


def conjoin(parts: Sequence[str]) -> str:
    """Sub-task strings joined with ``&`` (parenthesised where needed); ``"true"`` for none."""
    return " & ".join(_paren(p) for p in parts) or "true"


def _paren(s: str) -> str:
    """Parenthesise a sub-task joined with ``&`` unless it binds at least as tightly."""
    from stlctl.stl.parser import parse

    f = parse(s)
    tight = (Atom, Const, Not, Eventually, Always, Until, And)
    return s if isinstance(f, tight) else f"({s})"


__all__ = ["Allocation", "Assignment", "JointTask", "Option", "conjoin", "round_time"]
