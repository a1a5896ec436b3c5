"""The one table of mission keys (design §1): kind, default, range and doc of every key.

The validator (:mod:`stlctl.mission.load`, :mod:`stlctl.mission.shapes`), the frozen values'
defaults (:mod:`stlctl.mission.model`) and the JSON Schema (:mod:`stlctl.mission.schema`) all
read this table, so they cannot disagree.  A :class:`Key` describes one value; ``object`` keys
list their children in ``keys``, ``shape`` keys their variants (each an ``object`` whose first
key names it).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any, Literal

from stlctl.stl.parser import KEYWORDS

Kind = Literal[
    "int", "number", "string", "const", "numbers", "weights", "options", "object", "shape",
    "list", "map", "bool",
]  # fmt: skip


class _Missing:
    def __repr__(self) -> str:
        return "MISSING"


MISSING: Any = _Missing()  # no default: the key is required or the default is derived
REMOVED = "(removed)"  # a ``deprecated`` key with no new place: ignored, with a warning


@dataclass(frozen=True)
class Key:
    """One key of a mission file: what it holds, its default and its bounds, and what it means.

    - ``numbers``: exactly ``len(names)`` finite numbers named ``names``;
    - ``weights``: like ``numbers``, the first ``positive`` > 0 and the others >= 0;
    - ``list``/``map``: ``item`` is the key of every element (``map``: names match
      ``pattern`` and are not in ``forbidden``); ``min_items`` bounds a list's length;
    - ``options``: a mapping of names to strings or numbers (passed through, e.g. IPOPT's);
    - ``deprecated``: the key that replaces this one (still accepted, with a warning), or
      :data:`REMOVED` for one that is no longer used (accepted, ignored, with a warning).
    """

    kind: Kind
    doc: str
    default: Any = MISSING
    required: bool = False
    ge: float | None = None
    gt: float | None = None
    le: float | None = None
    nullable: bool = False
    names: tuple[str, ...] = ()
    positive: int = 0
    pattern: str | None = None
    forbidden: tuple[str, ...] = ()
    const: Any = None
    keys: Mapping[str, Key] = field(default_factory=lambda: MappingProxyType({}))
    item: Key | None = None
    min_items: int = 0
    expected: str = ""
    deprecated: str = ""

    @property
    def n(self) -> int:
        return len(self.names)

    def range_text(self) -> str:
        """' >= 0 and <= 1' style text of the bounds ('' when unbounded)."""
        bounds = ((">=", self.ge), (">", self.gt), ("<=", self.le))
        parts = [f"{op} {b:g}" for op, b in bounds if b is not None]
        return f" {' and '.join(parts)}" if parts else ""

    def required_keys(self) -> tuple[str, ...]:
        return tuple(k for k, sub in self.keys.items() if sub.required)


def _obj(doc: str, keys: dict[str, Key], **kw: Any) -> Key:
    return Key("object", doc, keys=MappingProxyType(keys), **kw)


MISSION_VERSION = 1
IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
NAME = r"[A-Za-z0-9_][A-Za-z0-9_.\-]*"
STL_KEYWORDS = KEYWORDS
"""The spec's reserved words (:data:`stlctl.stl.parser.KEYWORDS`): never region names."""
PI_3 = 1.0471975511965976

# --------------------------------------------------------------------------------------------
# shapes

POINT = Key("numbers", "a point [x, y] in metres", names=("x", "y"), expected="a point [x, y]")
BOX = _obj(
    "an axis-aligned box [xmin, ymin, xmax, ymax], xmin < xmax and ymin < ymax",
    {"box": Key("numbers", "[xmin, ymin, xmax, ymax] in metres", required=True,
                names=("xmin", "ymin", "xmax", "ymax"))},
)  # fmt: skip
POLYGON = _obj(
    "a simple polygon [[x, y], ...] with at least 3 corners (edges must not cross)",
    {"polygon": Key("list", "the corners [[x, y], ...] in order", required=True, item=POINT,
                    min_items=3, expected="a list of at least 3 points [[x, y], ...]")},
)  # fmt: skip
CIRCLE_BODY = _obj(
    "the disc's centre and radius",
    {
        "center": Key("numbers", "the centre [x, y]", required=True, names=("x", "y"),
                      expected="a point [x, y]"),
        "radius": Key("number", "the radius in metres (> 0)", required=True, gt=0,
                      expected="a radius > 0"),
    },
    expected="a mapping {center: [x, y], radius: r}",
)  # fmt: skip
CIRCLE = _obj("a disc {center: [x, y], radius: r}", {"circle": replace(CIRCLE_BODY, required=True)})
OCCUPANCY = _obj(
    "an occupancy-grid map (ROS map_server / nav2 YAML, PGM or PNG image); occupied and "
    "unknown cells become polygon obstacles",
    {
        "occupancy": Key("string", "the map's YAML file, relative to the mission file",
                         required=True, pattern=r".*\S.*", expected="a map YAML file name"),
        "tolerance": Key("number", "simplification tolerance in metres (null: half a cell); "
                         "the polygons are grown by it so every occupied cell stays covered",
                         default=None, ge=0, nullable=True),
    },
)  # fmt: skip
SHAPES: Mapping[str, Key] = MappingProxyType(
    {"box": BOX, "polygon": POLYGON, "circle": CIRCLE, "occupancy": OCCUPANCY}
)


def shape_key(doc: str, *kinds: str, required: bool = False) -> Key:
    """A shape that is one of the variants ``kinds`` of :data:`SHAPES`."""
    variants = MappingProxyType({k: SHAPES[k] for k in kinds})
    return Key("shape", doc, keys=variants, required=required)


# --------------------------------------------------------------------------------------------
# robot, planner, optimiser

ROBOT = _obj(
    "the robot: model, start state, bounds, radius (each model reads its own keys)",
    {
        "model": Key("string", "the robot model: 'unicycle' (eq. 23), 'double_integrator' or "
                     "'bicycle'", default="unicycle", pattern=IDENT,
                     expected="a robot model name ('unicycle', 'double_integrator', 'bicycle')"),
        "start": Key("numbers", "the start state: [x, y, theta] (m, m, rad) for a unicycle or "
                     "bicycle, [x, y, vx, vy] (or [x, y], at rest) for a double integrator",
                     required=True, names=("x", "y", "theta")),
        "v": Key("numbers", "speed bounds [v_min, v_max] (m/s), with v_min <= 0 < v_max; a "
                 "double integrator's bounds on each velocity component", default=(-4.0, 4.0),
                 names=("v_min", "v_max")),
        "omega": Key("numbers", "unicycle: turn-rate bounds [omega_min, omega_max] (rad/s), "
                     "with omega_min <= 0 <= omega_max", default=(-PI_3, PI_3),
                     names=("omega_min", "omega_max")),
        "a": Key("numbers", "double integrator (required): bounds [a_min, a_max] on each "
                 "acceleration component (m/s²), a_min < 0 < a_max",
                 names=("a_min", "a_max")),
        "steer": Key("numbers", "bicycle: steering-angle bounds [delta_min, delta_max] (rad), "
                     "within (-pi/2, pi/2) and containing 0", default=(-0.5, 0.5),
                     names=("delta_min", "delta_max")),
        "wheelbase": Key("number", "bicycle: the wheelbase L in metres (> 0)", default=0.5,
                         gt=0, expected="a wheelbase > 0 (m)"),
        "radius": Key("number", "the robot's footprint radius (m, >= 0); obstacles are grown "
                      "by it", default=0.0, ge=0, expected="a radius >= 0"),
        "sensing": Key("number", "the sensing range in metres (> 0): a moving obstacle with "
                       "'revealed: true' is seen when its edge comes this close to the robot's "
                       "centre (required when one is revealed)", gt=0, nullable=True,
                       expected="a sensing range > 0 (m)"),
    },
    required=True,
    expected="a mapping {model, start, v, omega | a | steer, wheelbase, radius}",
)  # fmt: skip

MODEL_KEYS = ("v", "omega", "a", "steer", "wheelbase")
"""The robot keys that belong to some models only (each model lists its own, ``mission_keys``)."""

PLANNER = _obj(
    "options of the sampling-based planner (§3.2)",
    {
        "seed": Key("int", "random seed of the sampler (design decision 8)", default=0, ge=0),
        "step": Key("number", "RRT step size Δh in metres (null: derived from v_max and dt)",
                    default=None, gt=0, nullable=True),
        "dt": Key("number", "δt, the largest time advance of one RRT edge in seconds "
                  "(null: derived)", default=None, gt=0, nullable=True),
        "lambda1": Key("number", "λ1 of §3.2, removed: sample times run to each target's "
                       "deadline, not λ1 past a local UATI's end", ge=0,
                       deprecated=REMOVED),
        "goal_bias": Key("number", "δ_tar, probability of sampling inside the target region",
                         default=0.3, ge=0, le=1),
        "speed_margin": Key("number", "fraction of v_max one RRT edge may use (room for "
                            "turning)", default=0.6, gt=0, le=1),
        "tree_budget": Key("int", "vertices one GenTree may add before it gives up",
                           default=3000, ge=1),
        "attempts": Key("int", "Alg. 2 outer-loop tries per local task", default=30, ge=1),
        "backtracks": Key("int", "how often a failing local task may send the search back",
                          default=10, ge=0),
        "replans": Key("int", "whole re-plans when the optimiser or the self-check fails "
                       "(formerly optimizer.retries)", default=3, ge=0),
        "time_limit": Key("number", "wall-clock limit of the whole solve in seconds (0: no "
                          "limit, as --time-limit 0)", default=60.0, ge=0),
    },
    default={},
)  # fmt: skip

OPTIMIZER = _obj(
    "options of the trajectory optimiser, problem (22)",
    {
        "Q": Key("weights", "eq. (22a) weights per control, all > 0 (unicycle: on (Δv, Δω); "
                 "default per model)", default=(1.0, 1.0), names=("v", "omega"), positive=2),
        "R": Key("weights", "eq. (22a) weights per state: x and y > 0, the others >= 0 "
                 "(unicycle: on (Δx, Δy, Δθ); default per model)", default=(10.0, 10.0, 0.1),
                 names=("x", "y", "theta"), positive=2),
        "margin": Key("number", "robustness margin in metres (design decision 5)",
                      default=0.05, ge=0),
        "objective": Key("string", "what problem (22) optimises: 'smooth' (eq. 22a), 'time' "
                         "(each sub-task as early as its window allows) or 'robust' (pairs "
                         "deeper in their regions)", default="smooth",
                         pattern="smooth|time|robust",
                         expected="'smooth', 'time' or 'robust'"),
        "robustness": Key("number", "for objective 'robust': the robustness in metres the pairs "
                          "should reach (null: as deep as the regions allow, up to a cap)",
                          default=None, ge=0, nullable=True),
        "max_iter": Key("int", "the NLP solver's iteration limit", default=500, ge=1),
        "tol": Key("number", "the NLP solver's convergence tolerance", default=1e-6, gt=0),
        "solver": Key("string", "the NLP solver of problem (22): 'ipopt' or 'fatrop'",
                      default="ipopt", pattern="ipopt|fatrop", expected="'ipopt' or 'fatrop'"),
        "ipopt": Key("options", "extra IPOPT options, name -> string or number", default={}),
        "fatrop": Key("options", "extra FATROP options, name -> string or number", default={}),
        "retries": Key("int", "deprecated: whole re-plans; use planner.replans", ge=0,
                       deprecated="planner.replans"),
    },
    default={},
)  # fmt: skip

# --------------------------------------------------------------------------------------------
# moving obstacles (stlctl.moving)

WAYPOINT = Key("numbers", "a timed waypoint [t, x, y] (s, m, m)", names=("t", "x", "y"),
               expected="a waypoint [t, x, y]")  # fmt: skip
MOVING = _obj(
    "a disc in motion: a radius and either 'velocity' with 'start' (constant velocity from "
    "t = 0) or 'waypoints' (timed, held before the first and after the last)",
    {
        "name": Key("string", "its name in findings and figures (default: m1, m2, ...)",
                    pattern=NAME, expected="a name of letters, digits, '_', '-' and '.'"),
        "radius": Key("number", "the disc's radius in metres (> 0)", required=True, gt=0,
                      expected="a radius > 0"),
        "start": Key("numbers", "with 'velocity': the centre [x, y] at t = 0", names=("x", "y"),
                     expected="a point [x, y]"),
        "velocity": Key("numbers", "a constant velocity [vx, vy] in m/s (with 'start')",
                        names=("vx", "vy"), expected="a velocity [vx, vy]"),
        "waypoints": Key("list", "timed centres [[t, x, y], ...] with increasing t (instead of "
                         "'velocity')", item=WAYPOINT, min_items=1,
                         expected="a list of waypoints [[t, x, y], ...]"),
        "revealed": Key("bool", "false: known from the start; true: seen only within "
                        "robot.sensing, by simulate's replanner (solve, offline, plans around "
                        "every moving obstacle; check judges every one)", default=False,
                        expected="true or false"),
    },
    expected="a mapping {radius, velocity + start | waypoints, name, revealed}",
)  # fmt: skip

# --------------------------------------------------------------------------------------------
# the mission file

MISSION = _obj(
    "A planning mission for stlctl (design §1): workspace, unicycle, obstacles, regions and "
    "an STL task (Pan, Fang & Ren, arXiv 2604.24107).",
    {
        "version": Key("const", "the mission file format version (1)", default=MISSION_VERSION,
                       const=MISSION_VERSION, expected="the format version 1"),
        "name": Key("string", "the mission's name (default: the file's stem); used for the "
                    "output folder", pattern=NAME,
                    expected="a name of letters, digits, '_', '-' and '.' (it names the output "
                    "folder)"),
        "workspace": shape_key("the workspace P: {box: [xmin, ymin, xmax, ymax]} or "
                               "{polygon: [[x, y], ...]}", "box", "polygon", required=True),
        "tau": Key("number", "the sampling period tau in seconds (> 0), eq. (23)", required=True,
                   gt=0, expected="a sampling period > 0 (seconds)"),
        "robot": ROBOT,
        "obstacles": Key("list", "a list of shapes the robot must not touch (an occupancy map "
                         "adds its polygons)", default=(),
                         item=shape_key("an obstacle", "box", "polygon", "circle", "occupancy"),
                         expected="a list of shapes (use [] for none)"),
        "regions": Key("map", "a mapping from region name (the STL atom) to its shape; names "
                       "are identifiers, not STL keywords", required=True,
                       item=shape_key("a region", "box", "polygon", "circle"), pattern=IDENT,
                       forbidden=tuple(sorted(STL_KEYWORDS)),
                       expected="a mapping of region names to shapes"),
        "spec": Key("string", "the STL task as a string (design §2 syntax), e.g. "
                    "'G[0,10] F[0,10] (p1 & p2) & F[0,60] p6'", required=True,
                    pattern=r"[\s\S]*\S[\s\S]*",
                    expected="the STL task as a non-empty string"),
        "moving_obstacles": Key("list", "discs in motion the robot must keep clear of, at and "
                                "between samples (stlctl.moving)", default=(), item=MOVING,
                                expected="a list of moving obstacles (use [] for none)"),
        "planner": PLANNER,
        "optimizer": OPTIMIZER,
        "expect": Key("string", "the verdict this mission should get, for batch and CI: "
                      "'solved' or 'infeasible' (proved); a run that ends otherwise fails "
                      "(default: solved)", pattern="solved|infeasible",
                      expected="'solved' or 'infeasible'"),
    },
    expected="a mapping of mission keys (workspace, tau, robot, regions, spec)",
)  # fmt: skip


__all__ = [
    "IDENT",
    "MISSING",
    "MISSION",
    "MISSION_VERSION",
    "MOVING",
    "NAME",
    "OPTIMIZER",
    "PLANNER",
    "ROBOT",
    "SHAPES",
    "STL_KEYWORDS",
    "Key",
    "shape_key",
]
