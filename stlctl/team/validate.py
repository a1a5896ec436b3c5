"""Team mission checks beyond version 1 (docs/design.md "Teams"): the separation, errors
re-pathed to ``robots.<name>``, robots that start overlapping, and the team spec's atoms
``robot.region`` (a bare region atom, an unknown robot or region)."""

from __future__ import annotations

import difflib
import math
import warnings
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from stlctl.errors import MissionError, SpecError, SpecSyntaxError, StlctlWarning
from stlctl.geometry import Shape
from stlctl.mission import Robot
from stlctl.mission.values import what
from stlctl.stl.ast import Formula
from stlctl.team.atoms import atom_nodes, split_atom


def separation_value(v: Any) -> float:
    """The ``separation:`` value, a distance >= 0 (m)."""
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(float(v)):
        raise MissionError(
            f"expected a distance in metres (a number >= 0), got {what(v)}", path="separation"
        )
    if v < 0:
        raise MissionError(f"expected a separation >= 0, got {float(v):g}", path="separation")
    return float(v)


def for_robot(exc: MissionError, robot: str) -> MissionError:
    """A version-1 error on the derived one-robot mission, re-pathed to ``robots.<robot>``."""
    path = exc.path
    if path == "robot" or path.startswith(("robot.", "robot[")):
        path = f"robots.{robot}" + path[len("robot") :]
        return MissionError(f"robot '{robot}': {exc.message}", path=path, file=exc.file)
    return MissionError(exc.message, path=path, file=exc.file)


def check_overlap(robots: Mapping[str, Robot], separation: float) -> None:
    """Refuse two robots whose starts are closer than their radii plus the separation."""
    names = list(robots)
    for i, a in enumerate(names):
        pa = np.asarray(robots[a].start[:2])
        for b in names[i + 1 :]:
            pb = np.asarray(robots[b].start[:2])
            d = float(np.hypot(*(pa - pb)))
            need = robots[a].radius + robots[b].radius + separation
            if d < need:
                raise MissionError(
                    f"robots '{a}' and '{b}' start {d:.4g} m apart, closer than radius "
                    f"{robots[a].radius:g} + radius {robots[b].radius:g} + separation "
                    f"{separation:g} = {need:.4g} m; expected starts that do not overlap",
                    path=f"robots.{b}.start",
                )


def parse_team_spec(
    text: Any,
    robots: Mapping[str, Robot],
    regions: Mapping[str, Shape],
    tau: float,
    source: str | None,
    line_of: Callable[[str], int | None],
    warn: Callable[[str, str], None],
) -> Formula:
    """Parse the team spec; atoms must be ``robot.region`` with a known robot and region."""
    from stlctl.stl.parser import parse

    if not isinstance(text, str) or not text.strip():
        raise MissionError(
            f"expected the STL task as a non-empty string, got {what(text)}", path="spec"
        )
    line = line_of("spec")
    where = (source or "mission") + (f":{line}" if line is not None else "")
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            formula = parse(text, tau=tau)
        for w in caught:
            if issubclass(w.category, StlctlWarning):
                warn("spec", str(w.message))
        for node in atom_nodes(formula):
            check_atom(node.name, node.pos, text, robots, regions)
    except (SpecSyntaxError, SpecError) as exc:
        exc.args = (f"{where} at 'spec': {exc}",)
        exc.file = source  # type: ignore[attr-defined]
        exc.line = line  # type: ignore[attr-defined]
        exc.path = "spec"  # type: ignore[attr-defined]
        raise
    return formula


def check_atom(
    name: str, pos: int, text: str, robots: Mapping[str, Robot], regions: Mapping[str, Shape]
) -> None:
    robot, region = split_atom(name)
    names = list(robots)
    if robot is None:
        if name in robots:
            raise SpecError(
                f"'{name}' is a robot, not a region: write {name}.<region> "
                f"(regions: {', '.join(sorted(regions)) or 'none'})",
                text,
                pos,
            )
        spelled = " or ".join(f"{r}.{name}" for r in names[:3]) + (" ..." if len(names) > 3 else "")
        known = "" if name in regions else f" (and '{name}' is not a region either)"
        raise SpecError(
            f"bare region atom '{name}' in a team mission: say which robot, write {spelled}"
            + known,
            text,
            pos,
        )
    if robot not in robots:
        close = difflib.get_close_matches(robot, names, n=1)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        raise SpecError(
            f"unknown robot '{robot}' in atom '{name}'{hint} (robots: {', '.join(names)})",
            text,
            pos,
        )
    if region not in regions:
        known = sorted(regions)
        close = difflib.get_close_matches(region, known, n=1)
        hint = f"; did you mean '{robot}.{close[0]}'?" if close else ""
        raise SpecError(
            f"unknown region '{region}' in atom '{name}'{hint} "
            f"(regions: {', '.join(known) or 'none'})",
            text,
            pos,
        )


__all__ = ["check_atom", "check_overlap", "for_robot", "parse_team_spec", "separation_value"]
