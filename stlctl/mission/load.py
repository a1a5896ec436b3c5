"""Validating a mission mapping (design §1) into a :class:`~stlctl.mission.model.Mission`.

Keys, kinds and ranges come from :data:`stlctl.mission.table.MISSION`; this module adds the
rules that need several keys (the start is free, regions lie in the workspace, ...).  Errors
are :class:`MissionError` naming the file, line and key path; warnings are
:class:`StlctlWarning` with the file and line in front.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from stlctl.errors import MissionError, SpecError, SpecSyntaxError, StlctlWarning
from stlctl.geometry import Shape
from stlctl.mission.checks import check_shapes, check_start, check_windows
from stlctl.mission.model import Mission, OptimizerOptions, PlannerOptions, Robot
from stlctl.mission.moving import moving_obstacles, start_hits
from stlctl.mission.shapes import shape, variant
from stlctl.mission.table import (
    MISSION,
    MODEL_KEYS,
    NAME,
    OCCUPANCY,
    OPTIMIZER,
    PLANNER,
    REMOVED,
    ROBOT,
    Key,
)
from stlctl.mission.values import fail, join, mapping, numbers, options, scalar, what
from stlctl.robots import DEFAULT_MODEL, MODELS
from stlctl.robots.base import Dynamics
from stlctl.stl.ast import Formula, reached_atoms

_K = MISSION.keys


@dataclass(frozen=True)
class _Context:
    """Where the mission comes from: the file (for messages and relative map paths), lines."""

    source: str | None
    marks: Mapping[str, tuple[int, int]]

    def line_of(self, path: str) -> int | None:
        """The line of ``path`` or of its nearest ancestor (not the document root)."""
        p = path
        while p:
            if p in self.marks:
                return self.marks[p][0]
            cut = p.rfind("[") if p.endswith("]") else p.rfind(".")
            p = p[: max(cut, 0)]
        return None

    def warn(self, path: str, message: str) -> None:
        where = self.source or "mission"
        line = self.line_of(path)
        if line is not None:
            where += f":{line}"
        warnings.warn(f"{where}: {message}", StlctlWarning, stacklevel=5)

    @property
    def base_dir(self) -> Path:
        return Path(self.source).parent if self.source else Path.cwd()


def load_mission(data: Mapping[str, Any], *, source: str | None = None) -> Mission:
    """Validate a mission mapping (design §1) into a :class:`Mission`; ``source`` names the file.

    Raises :class:`MissionError` (or the parser's SpecSyntaxError/SpecError for ``spec``) with
    the file and key path; warns (:class:`StlctlWarning`) for shapes partly outside the
    workspace, regions inside obstacles, a start heading that looks like degrees, deprecated
    keys and time bounds rounded to multiples of tau (Assumption 1).
    """
    return build(data, source, {})


def build(data: Any, source: str | None, marks: Mapping[str, tuple[int, int]]) -> Mission:
    """:func:`load_mission` with the key paths' (line, column) marks of the YAML file."""
    ctx = _Context(source, marks)
    try:
        return _build(data, ctx)
    except MissionError as exc:
        raise exc.located(source, ctx.line_of(exc.path)) from None


def _build(data: Any, ctx: _Context) -> Mission:
    if data is None:
        required = ", ".join(MISSION.required_keys())
        raise fail("", f"the mission is empty; expected a mapping with keys {required}")
    if isinstance(data, Mapping) and {"image", "resolution"} <= set(data) and "spec" not in data:
        raise fail(
            "",
            "this is an occupancy-grid map (map_server YAML), not a mission; name it in a "
            "mission as obstacles: [{occupancy: FILE}]",
        )
    top = mapping(data, "", MISSION)
    if "version" in top:
        scalar(_K["version"], top["version"], "version")
    name = scalar(_K["name"], top["name"], "name") if "name" in top else _default(ctx.source)
    workspace = shape(_K["workspace"], top["workspace"], "workspace")
    tau = scalar(_K["tau"], top["tau"], "tau")
    robot = _robot(top["robot"], ctx)
    obstacles, origins = _obstacles(top.get("obstacles", []), workspace, ctx)
    regions = _regions(top["regions"])
    spec = scalar(_K["spec"], top["spec"], "spec")
    planner, optimizer = _options(top, ctx, type(robot.dynamics))
    dyn = robot.dynamics
    if optimizer.objective == "time" and not dyn.turns_in_place:  # docs/design.md §3
        why = (
            f"time is not available for model {dyn.name} (turning radius "
            f"{dyn.min_turn_radius:.3g} m): its re-timing drives straight stretches and turns "
            "in place at their corners; use 'smooth' or 'robust'"
        )
        raise fail("optimizer.objective", why)
    expect = scalar(_K["expect"], top["expect"], "expect") if "expect" in top else None
    moving = moving_obstacles(top.get("moving_obstacles", []), robot.sensing)
    check_start(robot, workspace, obstacles, origins)
    start_hits(moving, robot.start[:2], robot.radius)
    formula = _parse_spec(spec, regions, tau, ctx)
    reached = reached_atoms(formula)
    check_shapes(workspace, obstacles, origins, regions, robot, ctx.warn, reached)
    return Mission(
        name=name,
        workspace=workspace,
        tau=tau,
        robot=robot,
        obstacles=obstacles,
        regions=regions,
        spec=spec,
        formula=formula,
        planner=planner,
        optimizer=optimizer,
        source=ctx.source,
        expect=expect,
        moving_obstacles=moving,
        maps=_map_files(top.get("obstacles", []), ctx),
    )


def _map_files(raw: Any, ctx: _Context) -> tuple[str, ...]:
    """The occupancy-map YAML files named in ``obstacles`` (already validated), resolved
    against the mission file, so that a result folder can carry the map (``ros export``)."""
    out = []
    for o in raw if isinstance(raw, list | tuple) else ():
        if isinstance(o, Mapping) and isinstance(o.get("occupancy"), str):
            f = Path(o["occupancy"])
            out.append(str(f if f.is_absolute() else (ctx.base_dir / f).resolve()))
    return tuple(out)


def _default(source: str | None) -> str:
    """The default name: the file's stem, cleaned to a folder name."""
    if source:
        stem = Path(source).stem
        if re.fullmatch(NAME, stem):
            return stem
        cleaned = re.sub(r"[^A-Za-z0-9_.\-]+", "_", stem).strip("._-")
        if cleaned:
            return cleaned
    return "mission"


def _robot(v: Any, ctx: _Context) -> Robot:
    m = mapping(v, "robot", ROBOT)
    model = scalar(ROBOT.keys["model"], m.get("model", DEFAULT_MODEL), "robot.model")
    if model not in MODELS:
        known = ", ".join(f"'{k}'" for k in sorted(MODELS))
        raise fail("robot.model", f"expected one of {known}, got '{model}'")
    cls = MODELS[model]
    for k in m:
        if k in MODEL_KEYS and k not in cls.mission_keys:
            takes = ", ".join(cls.mission_keys) or "none"
            raise fail(
                join("robot", k),
                f"the {model} model has no '{k}' (its keys besides start and radius: {takes})",
            )
    for k in cls.required_keys:
        if k not in m:
            key = ROBOT.keys[k]
            raise fail(join("robot", k), f"the {model} model needs '{k}': {key.doc}")
    kw = {k: scalar(ROBOT.keys[k], val, join("robot", k)) for k, val in m.items() if k != "start"}
    kw["start"] = _start(m["start"], cls)
    kw["model"] = model
    if "v" in kw:
        kw["v"] = _bounds(kw["v"], "robot.v", "v", "the robot must be able to stop")
        if kw["v"][1] <= 0:
            raise fail("robot.v", f"expected v_max > 0, got {kw['v'][1]:g}")
    if "omega" in kw:
        why = "the robot must be able to drive straight"
        kw["omega"] = _bounds(kw["omega"], "robot.omega", "omega", why)
    if "a" in kw:
        kw["a"] = _bounds(kw["a"], "robot.a", "a", "the robot must be able to keep its speed")
        if not kw["a"][0] < 0 < kw["a"][1]:
            raise fail("robot.a", f"expected a_min < 0 < a_max, got {list(kw['a'])}")
    if "steer" in kw:
        kw["steer"] = _bounds(kw["steer"], "robot.steer", "delta", "it must drive straight")
        if max(abs(kw["steer"][0]), abs(kw["steer"][1])) >= math.pi / 2:
            raise fail("robot.steer", f"expected angles within (-pi/2, pi/2) rad, got "
                       f"{list(kw['steer'])} (degrees? in radians they are "
                       f"{[round(math.radians(d), 6) for d in kw['steer']]})")  # fmt: skip
    dyn = Robot(**kw).dynamics
    robot = Robot(**{**kw, "start": tuple(float(x) for x in dyn.x0)})  # the whole state
    if dyn.heading is not None:
        theta = robot.start[dyn.heading]
        if abs(theta) > 2 * math.pi:
            ctx.warn(
                "robot.start",
                f"the start heading {theta:g} rad is beyond ±2π (likely degrees; in radians "
                f"{math.radians(theta):.6g})",
            )
    if dyn.bound_violation(np.zeros((0, dyn.n_control)), dyn.x0[None, :]) > 0:
        lo, hi = dyn.state_bounds()
        bad = [
            f"{n} = {x:g} not in [{a:g}, {b:g}]"
            for n, x, a, b in zip(dyn.state_names, dyn.x0, lo, hi, strict=True)
            if not a <= x <= b
        ]
        raise fail("robot.start", f"the start state breaks the {model}'s bounds: {'; '.join(bad)}")
    return robot


def _start(v: Any, cls: type[Dynamics]) -> tuple[float, ...]:
    """``robot.start`` of one of the lengths the model takes (its state, or a short form)."""
    sizes = cls.start_sizes()
    full = f"[{', '.join(cls.state_names)}]"
    exp = f"a list of {len(cls.state_names)} numbers {full}"
    short = [n for n in sizes if n != len(cls.state_names)]
    if short:
        names = ", ".join(cls.state_names[: short[0]])
        exp += f" or of {short[0]} numbers [{names}] (at rest)"
    n = len(v) if isinstance(v, list | tuple) and len(v) in sizes else len(cls.state_names)
    return numbers(v, "robot.start", n, exp)


def _bounds(b: tuple[float, ...], path: str, what: str, zero: str) -> tuple[float, float]:
    """``[lo, hi]`` with ``lo < hi`` and ``lo <= 0 <= hi``; ``zero`` explains why 0 is needed."""
    lo, hi = b
    if lo >= hi:
        raise fail(
            path,
            f"expected [{what}_min, {what}_max] with {what}_min < {what}_max, "
            f"got [{lo:g}, {hi:g}] (swapped or empty bounds)",
        )
    if not lo <= 0.0 <= hi:
        raise fail(path, f"expected bounds containing 0 ({zero}), got [{lo:g}, {hi:g}]")
    return lo, hi


def _obstacles(
    raw: Any, workspace: Shape, ctx: _Context
) -> tuple[tuple[Shape, ...], tuple[str, ...]]:
    """The obstacles, an occupancy map expanded into its polygons, and each one's key path."""
    key = _K["obstacles"]
    assert key.item is not None
    if not isinstance(raw, list | tuple):
        raise fail("obstacles", f"expected {key.expected}, got {what(raw)}")
    shapes: list[Shape] = []
    origins: list[str] = []
    for i, o in enumerate(raw):
        path = f"obstacles[{i}]"
        kind, m = variant(key.item, o, path)
        got = (
            _occupancy(m, path, workspace, ctx)
            if kind == "occupancy"
            else [shape(key.item, o, path)]
        )
        shapes += got
        origins += [path] * len(got)
    return tuple(shapes), tuple(origins)


def _occupancy(m: Mapping[str, Any], path: str, workspace: Shape, ctx: _Context) -> list[Shape]:
    """The polygons of an occupancy-grid map (stlctl.maps), clipped to the workspace."""
    import shapely

    from stlctl.maps import read_map

    file = scalar(OCCUPANCY.keys["occupancy"], m["occupancy"], join(path, "occupancy"))
    tol = scalar(OCCUPANCY.keys["tolerance"], m.get("tolerance"), join(path, "tolerance"))
    where = Path(file) if Path(file).is_absolute() else ctx.base_dir / file
    try:
        polys = read_map(where).polygons(tol, clip=workspace.geom)
    except MissionError as exc:
        raise fail(join(path, "occupancy"), f"map {exc}") from None
    return [Shape("polygon", shapely.normalize(p)) for p in polys]


def _regions(raw: Any) -> dict[str, Shape]:
    key = _K["regions"]
    assert key.item is not None and key.pattern is not None
    if not isinstance(raw, Mapping):
        raise fail("regions", f"expected {key.expected}, got {what(raw)}")
    regions: dict[str, Shape] = {}
    for rname, body in raw.items():
        path = join("regions", rname)
        if not isinstance(rname, str) or not re.fullmatch(key.pattern, rname):
            shown = repr(rname) if isinstance(rname, str) else what(rname)
            raise fail(
                path,
                f"region name {shown} is not an identifier "
                "(expected letters, digits and '_', not starting with a digit)",
            )
        if rname in key.forbidden:
            raise fail(
                path,
                f"region name '{rname}' is an STL keyword (reserved: {', '.join(key.forbidden)})",
            )
        regions[rname] = shape(key.item, body, path)
    return regions


def optimizer_key(model: type[Dynamics]) -> Key:
    """The ``optimizer`` block's key for ``model``: ``R`` one weight per state and ``Q`` one
    per control, named and defaulted by the model."""
    keys = OPTIMIZER.keys
    R = replace(keys["R"], names=model.state_names, default=tuple(model.default_R))
    Q = replace(
        keys["Q"],
        names=model.control_names,
        default=tuple(model.default_Q),
        positive=len(model.control_names),
    )
    return replace(OPTIMIZER, keys=MappingProxyType({**keys, "R": R, "Q": Q}))


def _options(
    top: Mapping[str, Any], ctx: _Context, model: type[Dynamics]
) -> tuple[PlannerOptions, OptimizerOptions]:
    """``planner`` and ``optimizer`` (``R``/``Q`` sized by the robot ``model``, its defaults
    when absent); a deprecated key moves to its new place with a warning."""
    okey = optimizer_key(model)
    blocks = {
        "planner": options(PLANNER, top.get("planner", {}), "planner"),
        "optimizer": options(okey, top.get("optimizer", {}), "optimizer"),
    }
    for k in ("R", "Q"):
        blocks["optimizer"].setdefault(k, okey.keys[k].default)
    table: dict[str, Key] = {"planner": PLANNER, "optimizer": OPTIMIZER}
    for section, block in blocks.items():
        for k in [k for k in block if table[section].keys[k].deprecated]:
            old, new = f"{section}.{k}", table[section].keys[k].deprecated
            if new == REMOVED:  # no new place: dropped, and said so
                ctx.warn(old, f"{old} is ignored: {table[section].keys[k].doc}")
                del block[k]
                continue
            new_section, new_key = new.split(".")
            if new_key in blocks[new_section]:
                raise fail(old, f"give only {new} ({old} is its old name)")
            ctx.warn(old, f"{old} is deprecated (it counts whole re-plans); use {new}")
            blocks[new_section][new_key] = block.pop(k)
    return PlannerOptions(**blocks["planner"]), OptimizerOptions(**blocks["optimizer"])


def _parse_spec(text: str, regions: dict[str, Shape], tau: float, ctx: _Context) -> Formula:
    """Parse the spec against the regions and tau; errors and warnings name the file and key."""
    from stlctl.stl.parser import parse

    line = ctx.line_of("spec")
    where = (ctx.source or "mission") + (f":{line}" if line is not None else "")
    check_windows(text, tau)  # tau swallows no window (before the rounding warnings)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            formula = parse(text, regions=list(regions), tau=tau)
        except (SpecSyntaxError, SpecError) as exc:
            exc.args = (f"{where} at 'spec': {exc}",)
            exc.file = ctx.source  # type: ignore[attr-defined]
            exc.line = line  # type: ignore[attr-defined]
            exc.path = "spec"  # type: ignore[attr-defined]
            raise
    for w in caught:
        if issubclass(w.category, StlctlWarning):
            ctx.warn("spec", str(w.message))
        else:  # pragma: no cover - re-emit anything else unchanged
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return formula


__all__ = ["build", "load_mission"]
