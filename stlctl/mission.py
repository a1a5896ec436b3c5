"""The Mission value (DESIGN §1) and its loaders.

``load_mission(dict)`` validates a plain mapping (as ``yaml.safe_load`` gives it);
``load_mission_file(path)`` reads YAML, keeps line numbers for error messages and calls it.
Every problem raises :class:`stlctl.errors.MissionError` naming the file, the key path and
what was expected (spec problems keep their own class, :class:`~stlctl.errors.SpecSyntaxError`
or :class:`~stlctl.errors.SpecError`, with the file and key ``spec`` put in front of the
message).  ``mission_to_dict(m)`` is the normalised form that ``load_mission`` reads back, and
``mission_schema()`` the JSON Schema (draft 2020-12) of mission files.
"""

from __future__ import annotations

import dataclasses
import datetime
import difflib
import math
import re
import stat
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from stlctl.errors import MissionError, SpecError, SpecSyntaxError, StlctlWarning
from stlctl.geometry import Shape
from stlctl.stl.ast import Formula, horizon


@dataclass(frozen=True)
class Robot:
    """Unicycle (eq. 23): start pose ``(x, y, theta)``, input bounds, footprint radius."""

    start: tuple[float, float, float]
    v: tuple[float, float] = (-4.0, 4.0)
    omega: tuple[float, float] = (-1.0471975511965976, 1.0471975511965976)
    radius: float = 0.0
    model: str = "unicycle"

    @property
    def v_max(self) -> float:
        """Largest speed magnitude the robot can drive."""
        return max(abs(self.v[0]), abs(self.v[1]))


@dataclass(frozen=True)
class PlannerOptions:
    """Knobs of §3.2 (Algs. 1-2) and DESIGN decision 1; ``None`` means derived from the mission.

    - ``step``: RRT step size Δh (m); default ``0.5 * speed_margin * v_max * dt``-ish, see sample.py
    - ``dt``: δt, the largest time advance of one RRT edge (s)
    - ``lambda1``: λ1, how far past the local UATI's end sample times may go (s)
    - ``goal_bias``: δ_tar, probability of sampling inside the target region
    - ``speed_margin``: fraction of v_max an RRT edge may use (room for turning)
    - ``tree_budget``: vertices one GenTree may add before it gives up
    - ``attempts``: Alg. 2 outer-loop tries per local task
    - ``backtracks``: how many times a failing local task may send the search back one task
    - ``time_limit``: wall-clock seconds for the whole solve
    """

    seed: int = 0
    step: float | None = None
    dt: float | None = None
    lambda1: float = 0.0
    goal_bias: float = 0.3
    speed_margin: float = 0.6
    tree_budget: int = 3000
    attempts: int = 30
    backtracks: int = 10
    time_limit: float = 60.0


@dataclass(frozen=True)
class OptimizerOptions:
    """Knobs of problem (22): diagonal weights, margin (decision 5), IPOPT settings."""

    Q: tuple[float, float] = (1.0, 1.0)  # on (Δv, Δω), eq. (22a) first term
    R: tuple[float, float, float] = (10.0, 10.0, 0.1)  # on (Δx, Δy, Δθ), second term
    margin: float = 0.05
    max_iter: int = 500
    tol: float = 1e-6
    retries: int = 3
    ipopt: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Mission:
    """A validated mission: geometry as shapely shapes, the spec parsed (Assumption 1 applied)."""

    name: str
    workspace: Shape
    tau: float
    robot: Robot
    obstacles: tuple[Shape, ...]
    regions: dict[str, Shape]
    spec: str
    formula: Formula
    planner: PlannerOptions = field(default_factory=PlannerOptions)
    optimizer: OptimizerOptions = field(default_factory=OptimizerOptions)
    source: str | None = None

    @property
    def horizon(self) -> float:
        """The spec's time horizon in seconds (how far the task looks ahead)."""
        return horizon(self.formula)

    @property
    def K(self) -> int:
        """Number of steps ``K = horizon / tau`` (bounds are multiples of tau, Assumption 1)."""
        return max(0, math.ceil(self.horizon / self.tau - 1e-6))


# --------------------------------------------------------------------------------------------
# vocabulary

STL_KEYWORDS = frozenset(
    {"F", "G", "U", "eventually", "always", "until", "not", "and", "or", "implies", "true", "false"}
)
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\-]*\Z")
MISSION_VERSION = 1

_TOP_KEYS: dict[str, str] = {
    "version": "the mission file format version (1)",
    "name": "the mission's name (default: the file's stem); used for the output folder",
    "workspace": "the workspace P: {box: [xmin, ymin, xmax, ymax]} or {polygon: [[x, y], ...]}",
    "tau": "the sampling period tau in seconds (> 0), eq. (23)",
    "robot": "the unicycle: model, start [x, y, theta], v and omega bounds, radius",
    "obstacles": "a list of shapes the robot must not touch",
    "regions": "a mapping from region name (the STL atom) to its shape",
    "spec": "the STL task as a string (DESIGN §2 syntax)",
    "planner": "options of the sampling-based planner (§3.2)",
    "optimizer": "options of the trajectory optimiser, problem (22)",
}
_REQUIRED_TOP = ("workspace", "tau", "robot", "regions", "spec")

_ROBOT_KEYS: dict[str, str] = {
    "model": "the robot model; only 'unicycle' (eq. 23)",
    "start": "the start pose [x, y, theta] (m, m, rad)",
    "v": "speed bounds [v_min, v_max] (m/s), with v_min <= 0 < v_max",
    "omega": "turn-rate bounds [omega_min, omega_max] (rad/s), with omega_min <= 0 <= omega_max",
    "radius": "the robot's footprint radius (m, >= 0); obstacles are grown by it",
}
_SHAPE_KEYS: dict[str, str] = {
    "box": "an axis-aligned box [xmin, ymin, xmax, ymax]",
    "polygon": "a simple polygon [[x, y], ...] with at least 3 corners",
    "circle": "a disc {center: [x, y], radius: r}",
}
_CIRCLE_KEYS: dict[str, str] = {
    "center": "the centre [x, y]",
    "radius": "the radius (> 0)",
}


@dataclass(frozen=True)
class _Opt:
    """One option of ``planner``/``optimizer``: its kind, bounds and description (schema too)."""

    kind: str  # "int", "float", "weights", "ipopt"
    desc: str
    ge: float | None = None
    gt: float | None = None
    le: float | None = None
    nullable: bool = False
    n: int = 0  # for weights: how many numbers
    positive: int = 0  # for weights: how many leading entries must be > 0


_PLANNER_OPTS: dict[str, _Opt] = {
    "seed": _Opt("int", "random seed of the sampler (DESIGN decision 8)", ge=0),
    "step": _Opt(
        "float",
        "RRT step size Δh in metres (null: derived from v_max and dt)",
        gt=0,
        nullable=True,
    ),
    "dt": _Opt(
        "float",
        "δt, the largest time advance of one RRT edge in seconds (null: derived)",
        gt=0,
        nullable=True,
    ),
    "lambda1": _Opt("float", "λ1, how far past a local UATI's end sample times may go (s)", ge=0),
    "goal_bias": _Opt(
        "float", "δ_tar, probability of sampling inside the target region", ge=0, le=1
    ),
    "speed_margin": _Opt(
        "float", "fraction of v_max one RRT edge may use (room for turning)", gt=0, le=1
    ),
    "tree_budget": _Opt("int", "vertices one GenTree may add before it gives up", ge=1),
    "attempts": _Opt("int", "Alg. 2 outer-loop tries per local task", ge=1),
    "backtracks": _Opt("int", "how often a failing local task may send the search back", ge=0),
    "time_limit": _Opt("float", "wall-clock limit of the whole solve in seconds", gt=0),
}
_OPTIMIZER_OPTS: dict[str, _Opt] = {
    "Q": _Opt("weights", "eq. (22a) weights on (Δv, Δω), both > 0", n=2, positive=2),
    "R": _Opt(
        "weights",
        "eq. (22a) weights on (Δx, Δy, Δθ): x and y > 0, theta >= 0",
        n=3,
        positive=2,
    ),
    "margin": _Opt("float", "robustness margin in metres (DESIGN decision 5)", ge=0),
    "max_iter": _Opt("int", "IPOPT iteration limit", ge=1),
    "tol": _Opt("float", "IPOPT convergence tolerance", gt=0),
    "retries": _Opt("int", "re-solves with another warm start when IPOPT fails", ge=0),
    "ipopt": _Opt("ipopt", "extra IPOPT options, name -> string or number"),
}


# --------------------------------------------------------------------------------------------
# describing and checking values


def _what(v: Any) -> str:
    """A short description of a value for 'expected ..., got ...' messages."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return f"a boolean ({str(v).lower()})"
    if isinstance(v, int):
        return f"the integer {v}" if abs(v) < 10**15 else "a huge integer"
    if isinstance(v, float):
        return f"the number {v:g}"
    if isinstance(v, str):
        s = v if len(v) <= 40 else v[:37] + "..."
        return f"a string {s!r}"
    if isinstance(v, list | tuple):
        return f"a list of {len(v)} item{'s' if len(v) != 1 else ''}"
    if isinstance(v, Mapping):
        return "a mapping"
    if isinstance(v, datetime.date):
        return "a date"
    if isinstance(v, bytes):
        return "binary data"
    return f"a {type(v).__name__}"


def _join(path: str, key: object) -> str:
    return f"{path}.{key}" if path else str(key)


def _fail(path: str, message: str) -> MissionError:
    return MissionError(message, path=path)


_SCIENTIFIC = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+$")


def _number(v: Any, path: str, expected: str = "a number") -> float:
    """A finite float from an int or float (never a bool).

    YAML 1.1 reads ``1e-3`` (no dot) as a string; such scientific notation is accepted.
    """
    if isinstance(v, str) and _SCIENTIFIC.match(v.strip()):
        v = float(v)
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise _fail(path, f"expected {expected}, got {_what(v)}")
    try:
        x = float(v)
    except OverflowError:
        raise _fail(path, f"expected {expected}, got an integer too large for a float") from None
    if not math.isfinite(x):
        raise _fail(path, f"expected {expected} (finite), got {x}")
    return x


def _integer(v: Any, path: str, expected: str = "an integer") -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise _fail(path, f"expected {expected}, got {_what(v)}")
    return int(v)


def _numbers(v: Any, path: str, n: int, expected: str) -> tuple[float, ...]:
    """A list of exactly ``n`` numbers; ``expected`` reads like 'a list of 3 numbers [x, y, t]'."""
    if not isinstance(v, list | tuple):
        raise _fail(path, f"expected {expected}, got {_what(v)}")
    if len(v) != n:
        raise _fail(path, f"expected {expected}, got {_what(v)}")
    return tuple(_number(x, f"{path}[{i}]", f"a number in {expected}") for i, x in enumerate(v))


def _mapping(
    v: Any,
    path: str,
    allowed: Mapping[str, str],
    *,
    required: tuple[str, ...] = (),
    expected: str = "a mapping",
) -> Mapping[str, Any]:
    """Check ``v`` is a mapping with string keys from ``allowed`` and all ``required`` keys."""
    if not isinstance(v, Mapping):
        raise _fail(path, f"expected {expected}, got {_what(v)}")
    for key in v:
        if not isinstance(key, str):
            raise _fail(path, f"keys must be strings, got {_what(key)} as a key")
        if key not in allowed:
            raise _fail(_join(path, key), _unknown(key, allowed))
    for key in required:
        if key not in v:
            raise _fail(path, f"missing required key '{key}' ({allowed[key]})")
    return v


def _unknown(key: str, allowed: Mapping[str, str] | list[str]) -> str:
    names = list(allowed)
    close = difflib.get_close_matches(key, names, n=1, cutoff=0.6)
    hint = f"; did you mean '{close[0]}'?" if close else ""
    return f"unknown key '{key}'{hint} (expected one of: {', '.join(names)})"


def _bounds(v: Any, path: str, what: str, *, zero: str) -> tuple[float, float]:
    """``[lo, hi]`` with ``lo < hi`` and ``lo <= 0 <= hi``; ``zero`` explains why 0 is needed."""
    lo, hi = _numbers(v, path, 2, f"a list of 2 numbers [{what}_min, {what}_max]")
    if lo >= hi:
        raise _fail(
            path,
            f"expected [{what}_min, {what}_max] with {what}_min < {what}_max, "
            f"got [{lo:g}, {hi:g}] (swapped or empty bounds)",
        )
    if not lo <= 0.0 <= hi:
        raise _fail(path, f"expected bounds containing 0 ({zero}), got [{lo:g}, {hi:g}]")
    return lo, hi


# --------------------------------------------------------------------------------------------
# shapes


def _point(v: Any, path: str) -> tuple[float, float]:
    x, y = _numbers(v, path, 2, "a point [x, y]")
    return x, y


def _shape(v: Any, path: str, *, kinds: tuple[str, ...] = ("box", "polygon", "circle")) -> Shape:
    """A shape mapping with exactly one of the keys ``kinds``."""
    allowed = {k: _SHAPE_KEYS[k] for k in kinds}
    one_of = ", ".join(f"{{{k}: ...}}" for k in kinds)
    m = _mapping(v, path, allowed, expected=f"a shape ({one_of})")
    if len(m) != 1:
        got = " and ".join(f"'{k}'" for k in m) if m else "none"
        raise _fail(path, f"expected exactly one shape key ({', '.join(kinds)}), got {got}")
    ((kind, body),) = m.items()
    sub = _join(path, kind)
    if kind == "box":
        xmin, ymin, xmax, ymax = _numbers(
            body, sub, 4, "a list of 4 numbers [xmin, ymin, xmax, ymax]"
        )
        if not (xmin < xmax and ymin < ymax):
            raise _fail(
                sub,
                f"expected xmin < xmax and ymin < ymax, got [{xmin:g}, {ymin:g}, "
                f"{xmax:g}, {ymax:g}] (swapped or empty box)",
            )
        return Shape.make_box(xmin, ymin, xmax, ymax)
    if kind == "polygon":
        return _polygon(body, sub)
    c = _mapping(
        body,
        sub,
        _CIRCLE_KEYS,
        required=("center", "radius"),
        expected="a mapping {center: [x, y], radius: r}",
    )
    cx, cy = _point(c["center"], _join(sub, "center"))
    r = _number(c["radius"], _join(sub, "radius"), "a radius (a number > 0)")
    if r <= 0:
        raise _fail(_join(sub, "radius"), f"expected a radius > 0, got {r:g}")
    return Shape.make_circle(cx, cy, r)


def _polygon(v: Any, path: str) -> Shape:
    import shapely
    from shapely.geometry import Polygon

    expected = "a list of at least 3 points [[x, y], ...]"
    if not isinstance(v, list | tuple):
        raise _fail(path, f"expected {expected}, got {_what(v)}")
    pts = [_point(p, f"{path}[{i}]") for i, p in enumerate(v)]
    if len(pts) >= 2 and pts[0] == pts[-1]:
        pts = pts[:-1]  # a closed ring written out: drop the repeated first point
    if len(pts) < 3:
        raise _fail(path, f"expected {expected}, got {len(pts)} point{'s' * (len(pts) != 1)}")
    rel = np.asarray(pts) - pts[0]
    cross = np.multiply.outer(rel[:, 0], rel[:, 1])
    cross -= np.multiply.outer(rel[:, 1], rel[:, 0])  # rel[i] x rel[j]: all 0 iff collinear
    scale = max(1.0, float(np.abs(rel).max()))
    if float(np.abs(cross).max()) <= 1e-12 * scale * scale:
        raise _fail(path, "expected a polygon with non-zero area, got collinear points")
    poly = Polygon(pts)
    if not poly.is_valid:
        reason = shapely.is_valid_reason(poly)
        m = re.match(r"([^\[]+)\[([-\d.eE+]+) ([-\d.eE+]+)\]", reason)
        if m:
            where = f"{m.group(1).strip().lower()} at ({float(m.group(2)):g}, "
            where += f"{float(m.group(3)):g})"
        else:
            where = reason.lower()
        raise _fail(
            path, f"expected a simple polygon (edges must not cross), got one with a {where}"
        )
    if poly.area <= 1e-12:
        raise _fail(path, "expected a polygon with non-zero area, got collinear points")
    return Shape.make_polygon(pts)


def _outside_workspace(shape: Shape, ws: Shape) -> str | None:
    """'partly' / 'entirely' when ``shape`` pokes out of / misses the workspace, else None."""
    from shapely.geometry import Point

    if shape.kind == "circle":
        assert shape.center is not None and shape.radius is not None
        c = Point(shape.center)
        if ws.geom.distance(c) >= shape.radius:
            return "entirely"
        if ws.geom.covers(c) and ws.geom.boundary.distance(c) >= shape.radius - 1e-9:
            return None
        return "partly"
    g = shape.geom
    inter = ws.geom.intersection(g).area
    if inter <= 1e-12:
        return "entirely"
    if inter < g.area - 1e-9 * max(1.0, g.area):
        return "partly"
    return None


# --------------------------------------------------------------------------------------------
# options


def _option(o: _Opt, v: Any, path: str) -> Any:
    if o.nullable and v is None:
        return None
    if o.kind == "int":
        x: Any = _integer(v, path, f"an integer{_range_text(o)}")
    elif o.kind == "float":
        x = _number(v, path, f"a number{_range_text(o)}" + (" or null" if o.nullable else ""))
    elif o.kind == "weights":
        names = ("x", "y", "theta") if o.n == 3 else ("v", "omega")
        w = _numbers(v, path, o.n, f"a list of {o.n} numbers [{', '.join(names)}]")
        for i, wi in enumerate(w):
            if i < o.positive and wi <= 0:
                raise _fail(f"{path}[{i}]", f"expected a weight > 0 on {names[i]}, got {wi:g}")
            if wi < 0:
                raise _fail(f"{path}[{i}]", f"expected a weight >= 0 on {names[i]}, got {wi:g}")
        return w
    else:
        if not isinstance(v, Mapping):
            raise _fail(path, f"expected a mapping of IPOPT option names to values, got {_what(v)}")
        out: dict[str, Any] = {}
        for k, val in v.items():
            if not isinstance(k, str):
                raise _fail(path, f"IPOPT option names must be strings, got {_what(k)}")
            sub = _join(path, k)
            if isinstance(val, str):
                out[k] = val
            elif isinstance(val, bool) or not isinstance(val, int | float):
                raise _fail(
                    sub,
                    f"expected a string or a number (IPOPT takes 'yes'/'no' for "
                    f"switches), got {_what(val)}",
                )
            elif isinstance(val, int):
                out[k] = int(val)
            else:
                out[k] = _number(val, sub)
        return out
    if o.ge is not None and x < o.ge:
        raise _fail(path, f"expected a value >= {o.ge:g}, got {x:g}")
    if o.gt is not None and x <= o.gt:
        raise _fail(path, f"expected a value > {o.gt:g}, got {x:g}")
    if o.le is not None and x > o.le:
        raise _fail(path, f"expected a value <= {o.le:g}, got {x:g}")
    return x


def _range_text(o: _Opt) -> str:
    parts = []
    if o.ge is not None:
        parts.append(f">= {o.ge:g}")
    if o.gt is not None:
        parts.append(f"> {o.gt:g}")
    if o.le is not None:
        parts.append(f"<= {o.le:g}")
    return f" {' and '.join(parts)}" if parts else ""


def _options(v: Any, path: str, spec: dict[str, _Opt], cls: type) -> Any:
    m = _mapping(v, path, {k: o.desc for k, o in spec.items()})
    return cls(**{k: _option(spec[k], val, _join(path, k)) for k, val in m.items()})


# --------------------------------------------------------------------------------------------
# the mission


def load_mission(data: Mapping[str, Any], *, source: str | None = None) -> Mission:
    """Validate a mission mapping (DESIGN §1) into a :class:`Mission`; ``source`` names the file.

    Raises :class:`MissionError` (or the parser's SpecSyntaxError/SpecError for ``spec``) with
    the file and key path; warns (:class:`StlctlWarning`) for shapes outside the workspace and
    for time bounds rounded to multiples of tau (Assumption 1).
    """
    return _load(data, source, {})


def _load(data: Any, source: str | None, marks: dict[str, tuple[int, int]]) -> Mission:
    def line_of(path: str) -> int | None:
        return _line_for(marks, path)

    def warn(path: str, message: str) -> None:
        where = source or "mission"
        line = line_of(path)
        if line is not None:
            where += f":{line}"
        warnings.warn(f"{where}: {message}", StlctlWarning, stacklevel=4)

    try:
        return _build(data, source, warn, line_of)
    except MissionError as exc:
        raise exc.located(source, line_of(exc.path)) from None


def _line_for(marks: dict[str, tuple[int, int]], path: str) -> int | None:
    """The line of ``path`` or of its nearest ancestor (not the document root)."""
    p = path
    while p:
        if p in marks:
            return marks[p][0]
        cut = p.rfind("[") if p.endswith("]") else p.rfind(".")
        p = p[: max(cut, 0)]
    return None


def _build(
    data: Any,
    source: str | None,
    warn: Callable[[str, str], None],
    line_of: Callable[[str], int | None],
) -> Mission:
    if data is None:
        raise _fail(
            "", "the mission is empty; expected a mapping with keys " + ", ".join(_REQUIRED_TOP)
        )
    top = _mapping(
        data,
        "",
        _TOP_KEYS,
        required=_REQUIRED_TOP,
        expected="a mapping of mission keys (workspace, tau, robot, regions, spec)",
    )

    if "version" in top:
        ver = _integer(top["version"], "version", "the format version 1")
        if ver != MISSION_VERSION:
            raise _fail("version", f"expected mission format version 1, got {ver}")

    if "name" in top:
        name = top["name"]
        if not isinstance(name, str) or not _NAME.match(name):
            raise _fail(
                "name",
                "expected a name of letters, digits, '_', '-' and '.' (it names "
                f"the output folder), got {_what(name)}",
            )
    else:
        name = _default_name(source)

    workspace = _shape(top["workspace"], "workspace", kinds=("box", "polygon"))
    tau = _number(top["tau"], "tau", "the sampling period in seconds (a number > 0)")
    if tau <= 0:
        raise _fail("tau", f"expected a sampling period > 0, got {tau:g}")

    robot = _robot(top["robot"])

    raw_obs = top.get("obstacles", [])
    if not isinstance(raw_obs, list | tuple):
        raise _fail(
            "obstacles", f"expected a list of shapes (use [] for none), got {_what(raw_obs)}"
        )
    obstacles = tuple(_shape(o, f"obstacles[{i}]") for i, o in enumerate(raw_obs))

    raw_regions = top["regions"]
    if not isinstance(raw_regions, Mapping):
        raise _fail(
            "regions", f"expected a mapping of region names to shapes, got {_what(raw_regions)}"
        )
    regions: dict[str, Shape] = {}
    for rname, body in raw_regions.items():
        if not isinstance(rname, str) or not _IDENT.match(rname):
            shown = repr(rname) if isinstance(rname, str) else _what(rname)
            raise _fail(
                _join("regions", rname),
                f"region name {shown} is not an identifier "
                "(expected letters, digits and '_', not starting with a digit)",
            )
        if rname in STL_KEYWORDS:
            raise _fail(
                _join("regions", rname),
                f"region name '{rname}' is an STL keyword "
                f"(reserved: {', '.join(sorted(STL_KEYWORDS))})",
            )
        regions[rname] = _shape(body, _join("regions", rname))

    spec_text = top["spec"]
    if not isinstance(spec_text, str) or not spec_text.strip():
        raise _fail("spec", f"expected the STL task as a non-empty string, got {_what(spec_text)}")

    planner = _options(top.get("planner", {}), "planner", _PLANNER_OPTS, PlannerOptions)
    optimizer = _options(top.get("optimizer", {}), "optimizer", _OPTIMIZER_OPTS, OptimizerOptions)

    # geometry checks that need several keys
    for i, o in enumerate(obstacles):
        out = _outside_workspace(o, workspace)
        if out:
            warn(f"obstacles[{i}]", f"obstacle obstacles[{i}] lies {out} outside the workspace")
    for rname, r in regions.items():
        out = _outside_workspace(r, workspace)
        if out:
            warn(_join("regions", rname), f"region '{rname}' lies {out} outside the workspace")
    _check_start(robot, workspace, obstacles)

    formula = _parse_spec(spec_text, regions, tau, source, line_of("spec"), warn)
    return Mission(
        name=name,
        workspace=workspace,
        tau=tau,
        robot=robot,
        obstacles=obstacles,
        regions=regions,
        spec=spec_text,
        formula=formula,
        planner=planner,
        optimizer=optimizer,
        source=source,
    )


def _default_name(source: str | None) -> str:
    if source:
        stem = Path(source).stem
        if _NAME.match(stem):
            return stem
        cleaned = re.sub(r"[^A-Za-z0-9_.\-]+", "_", stem).strip("._-")
        if cleaned:
            return cleaned
    return "mission"


def _robot(v: Any) -> Robot:
    m = _mapping(
        v,
        "robot",
        _ROBOT_KEYS,
        required=("start",),
        expected="a mapping {model, start, v, omega, radius}",
    )
    model = m.get("model", "unicycle")
    if model != "unicycle":
        raise _fail(
            "robot.model", f"expected 'unicycle' (the only model, eq. 23), got {_what(model)}"
        )
    x, y, theta = _numbers(m["start"], "robot.start", 3, "a list of 3 numbers [x, y, theta]")
    kw: dict[str, Any] = {"start": (x, y, theta)}
    if "v" in m:
        kw["v"] = _bounds(m["v"], "robot.v", "v", zero="the robot must be able to stop")
        if kw["v"][1] <= 0:
            raise _fail("robot.v", f"expected v_max > 0, got {kw['v'][1]:g}")
    if "omega" in m:
        kw["omega"] = _bounds(
            m["omega"], "robot.omega", "omega", zero="the robot must be able to drive straight"
        )
    if "radius" in m:
        r = _number(m["radius"], "robot.radius", "a radius (a number >= 0)")
        if r < 0:
            raise _fail("robot.radius", f"expected a radius >= 0, got {r:g}")
        kw["radius"] = r
    return Robot(**kw)


def _check_start(robot: Robot, workspace: Shape, obstacles: tuple[Shape, ...]) -> None:
    from stlctl.geometry import covers_xy

    xy = np.array([robot.start[:2]])
    shown = f"({robot.start[0]:g}, {robot.start[1]:g})"
    if not covers_xy(workspace.geom, xy)[0]:
        lo = workspace.geom.bounds
        raise _fail(
            "robot.start",
            f"start {shown} is outside the workspace "
            f"(bounds [{lo[0]:g}, {lo[1]:g}, {lo[2]:g}, {lo[3]:g}])",
        )
    for i, o in enumerate(obstacles):
        if o.signed_distance(xy)[0] >= -robot.radius:
            grown = f" grown by the robot radius {robot.radius:g}" if robot.radius > 0 else ""
            raise _fail(
                "robot.start",
                f"start {shown} is inside obstacles[{i}]{grown}; expected a free start",
            )


def _parse_spec(
    text: str,
    regions: dict[str, Shape],
    tau: float,
    source: str | None,
    line: int | None,
    warn: Callable[[str, str], None],
) -> Formula:
    """Parse the spec against the regions and tau; errors and warnings name the file and key."""
    from stlctl.stl.parser import parse

    where = (source or "mission") + (f":{line}" if line is not None else "")
    prefix = f"{where} at 'spec': "
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            formula = parse(text, regions=list(regions), tau=tau)
        except (SpecSyntaxError, SpecError) as exc:
            exc.args = (prefix + str(exc),)
            exc.file = source  # type: ignore[attr-defined]
            exc.line = line  # type: ignore[attr-defined]
            exc.path = "spec"  # type: ignore[attr-defined]
            raise
    for w in caught:
        if issubclass(w.category, StlctlWarning):
            warn("spec", str(w.message))
        else:  # pragma: no cover - re-emit anything else unchanged
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return formula


# --------------------------------------------------------------------------------------------
# files


MAX_FILE_BYTES = 16 * 2**20  # far beyond any real mission; refuses runaway inputs


def load_mission_file(path: str | Path) -> Mission:
    """Read a YAML mission file (``yaml.safe_load`` semantics) with ``file:line`` in errors."""
    name = str(path)
    p = Path(path)
    try:
        if p.exists() and not p.is_dir():
            st = p.stat()
            if not stat.S_ISREG(st.st_mode):
                raise MissionError("is not a regular file; expected a mission YAML file", file=name)
            if st.st_size > MAX_FILE_BYTES:
                raise MissionError(
                    f"is {st.st_size / 2**20:.0f} MiB; a mission file is at most "
                    f"{MAX_FILE_BYTES // 2**20} MiB",
                    file=name,
                )
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MissionError("no such file; expected a mission YAML file", file=name) from None
    except IsADirectoryError:
        raise MissionError("is a directory; expected a mission YAML file", file=name) from None
    except UnicodeDecodeError:
        raise MissionError("is not UTF-8 text; expected a mission YAML file", file=name) from None
    except OSError as exc:
        raise MissionError(f"cannot be read ({exc.strerror or exc})", file=name) from None
    data, marks = _parse_yaml(text, name)
    return _load(data, name, marks)


def _parse_yaml(text: str, name: str) -> tuple[Any, dict[str, tuple[int, int]]]:
    """``yaml.safe_load`` plus the (line, column) of every key path, both 1-based."""
    loader: yaml.SafeLoader | None = None
    try:
        loader = yaml.SafeLoader(text)  # the reader checks for unprintable characters here
        node = loader.get_single_node()
        marks: dict[str, tuple[int, int]] = {}
        if node is not None:
            _record_marks(node, "", marks, set())
        data = loader.construct_document(node) if node is not None else None
    except MissionError as exc:
        raise exc.located(name) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        what = ": ".join(s for s in (exc.context, exc.problem) if s) or "cannot be parsed"
        raise MissionError(
            f"invalid YAML: {what}",
            file=name,
            line=mark.line + 1 if mark else None,
            column=mark.column + 1 if mark else None,
        ) from None
    except yaml.YAMLError as exc:
        raise MissionError(f"invalid YAML: {exc}", file=name) from None
    except RecursionError:
        raise MissionError("invalid YAML: nested too deeply", file=name) from None
    except (ValueError, TypeError, OverflowError) as exc:
        raise MissionError(f"invalid YAML value: {exc}", file=name) from None
    finally:
        if loader is not None:
            loader.dispose()
    return data, marks


def _record_marks(
    node: yaml.Node, path: str, marks: dict[str, tuple[int, int]], seen: set[int]
) -> None:
    marks.setdefault(path, (node.start_mark.line + 1, node.start_mark.column + 1))
    if id(node) in seen:
        return
    seen.add(id(node))
    if isinstance(node, yaml.MappingNode):
        keys: dict[str, int] = {}
        for k, v in node.value:
            if not isinstance(k, yaml.ScalarNode) or k.tag == "tag:yaml.org,2002:merge":
                continue
            key = str(k.value)
            child = _join(path, key)
            line = k.start_mark.line + 1
            if key in keys:
                raise MissionError(
                    f"duplicate key '{key}' (first given on line {keys[key]})",
                    path=child,
                    line=line,
                )
            keys[key] = line
            marks.setdefault(child, (line, k.start_mark.column + 1))
            _record_marks(v, child, marks, seen)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _record_marks(item, f"{path}[{i}]", marks, seen)


# --------------------------------------------------------------------------------------------
# normalised form and schema


def _plain(v: Any) -> Any:
    """Tuples -> lists, numpy scalars -> Python numbers (JSON/YAML friendly)."""
    if isinstance(v, Mapping):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_plain(x) for x in v]
    if isinstance(v, np.generic):
        return v.item()
    return v


def mission_to_dict(m: Mission) -> dict[str, Any]:
    """The normalised mission, all defaults filled in; ``load_mission`` accepts it back."""
    return {
        "version": MISSION_VERSION,
        "name": m.name,
        "workspace": _plain(m.workspace.to_dict()),
        "tau": m.tau,
        "robot": {
            "model": m.robot.model,
            "start": list(m.robot.start),
            "v": list(m.robot.v),
            "omega": list(m.robot.omega),
            "radius": m.robot.radius,
        },
        "obstacles": [_plain(o.to_dict()) for o in m.obstacles],
        "regions": {k: _plain(r.to_dict()) for k, r in m.regions.items()},
        "spec": m.spec,
        "planner": _plain(dataclasses.asdict(m.planner)),
        "optimizer": _plain(dataclasses.asdict(m.optimizer)),
    }


def _schema_option(o: _Opt, default: Any) -> dict[str, Any]:
    s: dict[str, Any] = {"description": o.desc}
    if o.kind == "int":
        s["type"] = "integer"
    elif o.kind == "float":
        s["type"] = ["number", "null"] if o.nullable else "number"
    elif o.kind == "weights":
        items: list[dict[str, Any]] = [
            {"type": "number", "exclusiveMinimum": 0}
            if i < o.positive
            else {"type": "number", "minimum": 0}
            for i in range(o.n)
        ]
        s.update(type="array", prefixItems=items, items=False, minItems=o.n, maxItems=o.n)
    else:
        s.update(type="object", additionalProperties={"type": ["string", "number"]})
    if o.ge is not None:
        s["minimum"] = o.ge
    if o.gt is not None:
        s["exclusiveMinimum"] = o.gt
    if o.le is not None:
        s["maximum"] = o.le
    s["default"] = _plain(default)
    return s


def _schema_options(spec: dict[str, _Opt], cls: type, desc: str) -> dict[str, Any]:
    defaults = _plain(dataclasses.asdict(cls()))
    return {
        "type": "object",
        "description": desc,
        "additionalProperties": False,
        "properties": {k: _schema_option(o, defaults[k]) for k, o in spec.items()},
        "default": {},
    }


def _nums(n: int, desc: str) -> dict[str, Any]:
    return {
        "type": "array",
        "items": {"type": "number"},
        "minItems": n,
        "maxItems": n,
        "description": desc,
    }


def mission_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of mission files (DESIGN §1), for editors and CI."""
    robot_defaults = Robot(start=(0.0, 0.0, 0.0))
    shape_defs = {
        "box": {
            "type": "object",
            "description": _SHAPE_KEYS["box"] + ", xmin < xmax and ymin < ymax",
            "properties": {"box": _nums(4, "[xmin, ymin, xmax, ymax] in metres")},
            "required": ["box"],
            "additionalProperties": False,
        },
        "polygon": {
            "type": "object",
            "description": _SHAPE_KEYS["polygon"] + " (edges must not cross)",
            "properties": {
                "polygon": {
                    "type": "array",
                    "items": {"$ref": "#/$defs/point"},
                    "minItems": 3,
                    "description": "the corners [[x, y], ...] in order",
                }
            },
            "required": ["polygon"],
            "additionalProperties": False,
        },
        "circle": {
            "type": "object",
            "description": _SHAPE_KEYS["circle"],
            "properties": {
                "circle": {
                    "type": "object",
                    "description": "the disc's centre and radius",
                    "properties": {
                        "center": {"$ref": "#/$defs/point", "description": "the centre [x, y]"},
                        "radius": {
                            "type": "number",
                            "exclusiveMinimum": 0,
                            "description": "the radius in metres (> 0)",
                        },
                    },
                    "required": ["center", "radius"],
                    "additionalProperties": False,
                }
            },
            "required": ["circle"],
            "additionalProperties": False,
        },
    }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://stlctl.example/schemas/mission-1.json",
        "title": "stlctl mission",
        "description": "A planning mission for stlctl (DESIGN §1): workspace, unicycle, "
        "obstacles, regions and an STL task (Pan, Fang & Ren, arXiv 2604.24107).",
        "type": "object",
        "additionalProperties": False,
        "required": list(_REQUIRED_TOP),
        "properties": {
            "version": {
                "const": MISSION_VERSION,
                "description": _TOP_KEYS["version"],
                "default": MISSION_VERSION,
            },
            "name": {
                "type": "string",
                "pattern": "^" + _NAME.pattern.removesuffix(r"\Z") + "$",
                "description": _TOP_KEYS["name"],
            },
            "workspace": {
                "description": _TOP_KEYS["workspace"],
                "oneOf": [{"$ref": "#/$defs/box"}, {"$ref": "#/$defs/polygon"}],
            },
            "tau": {"type": "number", "exclusiveMinimum": 0, "description": _TOP_KEYS["tau"]},
            "robot": {
                "type": "object",
                "description": _TOP_KEYS["robot"],
                "additionalProperties": False,
                "required": ["start"],
                "properties": {
                    "model": {
                        "const": "unicycle",
                        "default": "unicycle",
                        "description": _ROBOT_KEYS["model"],
                    },
                    "start": _nums(3, _ROBOT_KEYS["start"]),
                    "v": {**_nums(2, _ROBOT_KEYS["v"]), "default": list(robot_defaults.v)},
                    "omega": {
                        **_nums(2, _ROBOT_KEYS["omega"]),
                        "default": list(robot_defaults.omega),
                    },
                    "radius": {
                        "type": "number",
                        "minimum": 0,
                        "default": 0.0,
                        "description": _ROBOT_KEYS["radius"],
                    },
                },
            },
            "obstacles": {
                "type": "array",
                "items": {"$ref": "#/$defs/shape"},
                "default": [],
                "description": _TOP_KEYS["obstacles"],
            },
            "regions": {
                "type": "object",
                "description": _TOP_KEYS["regions"] + "; names are identifiers, not STL keywords",
                "propertyNames": {
                    "pattern": "^" + _IDENT.pattern.removesuffix(r"\Z") + "$",
                    "not": {"enum": sorted(STL_KEYWORDS)},
                },
                "additionalProperties": {"$ref": "#/$defs/shape"},
            },
            "spec": {
                "type": "string",
                "minLength": 1,
                "description": _TOP_KEYS["spec"]
                + ", e.g. 'G[0,10] F[0,10] (p1 & p2) & F[0,60] p6'",
            },
            "planner": _schema_options(_PLANNER_OPTS, PlannerOptions, _TOP_KEYS["planner"]),
            "optimizer": _schema_options(_OPTIMIZER_OPTS, OptimizerOptions, _TOP_KEYS["optimizer"]),
        },
        "$defs": {
            "point": _nums(2, "a point [x, y] in metres"),
            **shape_defs,
            "shape": {
                "description": "a box, polygon or circle (exactly one key)",
                "oneOf": [
                    {"$ref": "#/$defs/box"},
                    {"$ref": "#/$defs/polygon"},
                    {"$ref": "#/$defs/circle"},
                ],
            },
        },
    }


__all__ = [
    "STL_KEYWORDS",
    "Mission",
    "OptimizerOptions",
    "PlannerOptions",
    "Robot",
    "load_mission",
    "load_mission_file",
    "mission_schema",
    "mission_to_dict",
]
