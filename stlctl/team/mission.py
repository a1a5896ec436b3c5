"""Team missions (mission version 2, docs/design.md "Teams"): ``robots:`` instead of ``robot:``.

A team mission has the keys of a version-1 mission, with ``robots`` (a mapping from robot
name to the version-1 robot fields) instead of ``robot``, an optional ``separation`` (m,
default 0: the clearance between any two robots beyond their radii) and atoms
``robot.region`` in the spec.  Each robot is validated by :func:`stlctl.mission.load_mission`
on a derived one-robot mapping, so every version-1 rule applies per robot and its errors
name the robot (key path ``robots.r1.start``).  On top: robots that start closer than
``r_i + r_j + separation``, a bare region atom ("write r1.p or r2.p"), an unknown robot or
region in an atom.  :func:`load_any` returns a :class:`~stlctl.mission.Mission` for a
one-robot file (exactly as version 1) and a :class:`TeamMission` for a team.
"""

from __future__ import annotations

import copy
import re
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from stlctl.errors import MissionError, StlctlWarning
from stlctl.mission import (
    STL_KEYWORDS,
    Mission,
    Robot,
    load_mission,
    load_mission_file,
    mission_schema,
    mission_to_dict,
)
from stlctl.mission.checks import check_windows
from stlctl.mission.files import parse_yaml
from stlctl.mission.model import Scene
from stlctl.mission.values import unknown, what
from stlctl.team.validate import check_overlap, for_robot, parse_team_spec, separation_value

TEAM_VERSION = 2
MAX_FILE_BYTES = 16 * 2**20
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")

_SHARED_KEYS = (
    "name", "workspace", "tau", "obstacles", "regions", "planner", "optimizer", "expect",
    "moving_obstacles",
)  # fmt: skip
_TEAM_KEYS: dict[str, str] = {
    "version": "the mission file format version (2 for a team)",
    "name": "the mission's name (default: the file's stem); used for the output folder",
    "workspace": "the workspace P: {box: [xmin, ymin, xmax, ymax]} or {polygon: [[x, y], ...]}",
    "tau": "the sampling period tau in seconds (> 0), eq. (23)",
    "robots": "a mapping from robot name to its unicycle (model, start, v, omega, radius)",
    "separation": "clearance between any two robots beyond their radii (m, >= 0, default 0)",
    "obstacles": "a list of shapes no robot may touch",
    "regions": "a mapping from region name to its shape; atoms are robot.region",
    "spec": "the STL task as a string, atoms robot.region (e.g. 'F[0,30] r1.hall')",
    "planner": "options of the sampling-based planner (§3.2)",
    "optimizer": "options of the trajectory optimiser, problem (22)",
    "expect": "the verdict batch expects: 'solved' or 'infeasible' (default: solved)",
    "moving_obstacles": "discs in motion no robot may touch (as for one robot)",
}
_REQUIRED = ("workspace", "tau", "robots", "regions", "spec")


@dataclass(frozen=True, kw_only=True)
class TeamMission(Scene):
    """A validated team mission: the shared :class:`~stlctl.mission.model.Scene` (workspace,
    obstacles, regions, tau, options; the team formula with atoms ``robot.region``), one robot
    value per name (in file order) and the separation."""

    robots: dict[str, Robot]
    separation: float
    shared: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)
    """The normalised shared keys (workspace, tau, obstacles, regions, options)."""
    _missions: dict[tuple[str, str], Mission] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )  # robot_mission's, per robot and spec (a replaced team starts with none)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.robots)

    def required_distance(self, a: str, b: str) -> float:
        """The least allowed distance between robots ``a`` and ``b``: radii plus separation."""
        return self.robots[a].radius + self.robots[b].radius + self.separation

    def robot_mission(self, robot: str, spec: str = "true") -> Mission:
        """The one-robot :class:`Mission` of ``robot`` with ``spec`` over bare region names,
        loaded by :func:`stlctl.mission.load_mission` (all version-1 validation applies),
        once per robot and spec (the missions are frozen)."""
        if robot not in self.robots:
            raise KeyError(f"no robot {robot!r} in team mission {self.name!r}")
        got = self._missions.get((robot, spec))
        if got is not None:  # check_team asks for every robot's at every judgement
            return got
        data = _one_robot_mapping(self.shared, _robot_dict(self.robots[robot]), spec)
        data["name"] = f"{self.name}.{robot}"
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", StlctlWarning)  # said once when the team loaded
            got = self._missions[(robot, spec)] = load_mission(data, source=self.source)
        return got


def _robot_dict(r: Robot) -> dict[str, Any]:
    return r.to_dict()  # model, start, its model's keys, radius


def _one_robot_mapping(shared: Mapping[str, Any], robot: Any, spec: str) -> dict[str, Any]:
    out = {k: copy.deepcopy(v) for k, v in shared.items() if k in _SHARED_KEYS}
    out["robot"] = copy.deepcopy(robot)
    out["spec"] = spec
    return out


def team_mission_to_dict(m: TeamMission) -> dict[str, Any]:
    """The normalised team mission (defaults filled in); :func:`load_team_mission` reads it."""
    out: dict[str, Any] = {"version": TEAM_VERSION, "name": m.name}
    for k in _SHARED_KEYS:
        if k != "name" and k in m.shared:
            out[k] = copy.deepcopy(m.shared[k])
    out["robots"] = {n: _robot_dict(r) for n, r in m.robots.items()}
    out["separation"] = m.separation
    out["spec"] = m.spec
    return out


# --------------------------------------------------------------------------------------------
# loading


def is_team_mapping(data: Any) -> bool:
    """Whether a mission mapping is a team (it has ``robots:`` or says version 2)."""
    return isinstance(data, Mapping) and ("robots" in data or data.get("version") == TEAM_VERSION)


def is_team_file(path: str | Path) -> bool:
    """Whether a mission file is a team's (``robots:``); ``False`` when it cannot be read."""
    return is_team_mapping(_peek(_read(Path(path))))


def names_robots(path: str | Path) -> bool:
    """Whether a mission file has ``robots:`` (what sends ``solve`` and ``validate`` to the
    team code; a ``version: 2`` file with ``robot:`` gets the one-robot loader's message)."""
    data = _peek(_read(Path(path)))
    return isinstance(data, Mapping) and "robots" in data


def load_any(mission: str | Path | Mapping[str, Any]) -> Mission | TeamMission:
    """A mission file or mapping: :class:`Mission` for ``robot:`` (version 1, unchanged),
    :class:`TeamMission` for ``robots:``."""
    if isinstance(mission, Mapping):
        if is_team_mapping(mission):
            return load_team_mission(mission)
        return load_mission(mission)
    text = _read(Path(mission))
    peek = _peek(text)
    if not is_team_mapping(peek):
        return load_mission_file(mission)  # version 1 exactly as before, with its own errors
    name = str(mission)
    data, marks = parse_yaml(text, name)
    return build_team(data, name, marks)


def load_team_mission(data: Mapping[str, Any], *, source: str | None = None) -> TeamMission:
    """Validate a team mission mapping into a :class:`TeamMission` (errors name the robot)."""
    return build_team(data, source, {})


def _read(p: Path) -> str:
    name = str(p)
    try:
        if p.is_file() and p.stat().st_size > MAX_FILE_BYTES:
            raise MissionError(
                f"is larger than {MAX_FILE_BYTES // 2**20} MiB; expected a mission file", file=name
            )
        return p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return ""  # load_mission_file says what is wrong with it


def _peek(text: str) -> Any:
    """The file's data, only to route it: libyaml first (0.3 ms for a paper scenario, not
    2.7 ms), PyYAML's own parser when libyaml refuses the text or is missing."""
    fast = getattr(yaml, "CSafeLoader", None)
    if fast is not None:
        try:
            return yaml.load(text, Loader=fast)
        except (yaml.YAMLError, ValueError, TypeError, OverflowError, RecursionError):
            pass
    try:
        return yaml.safe_load(text)
    except (yaml.YAMLError, ValueError, TypeError, OverflowError, RecursionError):
        return None


def _line_for(marks: Mapping[str, tuple[int, int]], path: str) -> int | None:
    p = path
    while p:
        if p in marks:
            return marks[p][0]
        cut = p.rfind("[") if p.endswith("]") else p.rfind(".")
        p = p[: max(cut, 0)]
    return None


def build_team(data: Any, source: str | None, marks: Mapping[str, tuple[int, int]]) -> TeamMission:
    """A parsed team mission validated, errors located with ``marks`` (key path -> (line,
    column), as :func:`stlctl.mission.files.parse_yaml` gives): what a command's loader calls
    for a file, standard input or a mapping after ``--set`` (the team twin of
    :func:`stlctl.mission.load.build`)."""

    def warn(path: str, message: str) -> None:
        where = source or "mission"
        line = _line_for(marks, path)
        if line is not None:
            where += f":{line}"
        warnings.warn(f"{where}: {message}", StlctlWarning, stacklevel=4)

    try:
        return _build(data, source, warn, lambda p: _line_for(marks, p))
    except MissionError as exc:
        raise exc.located(source, _line_for(marks, exc.path)) from None


def _build(
    data: Any,
    source: str | None,
    warn: Callable[[str, str], None],
    line_of: Callable[[str], int | None],
) -> TeamMission:
    _check_keys(data)
    separation = separation_value(data.get("separation", 0.0))
    shared = {k: data[k] for k in _SHARED_KEYS if k in data}
    robots, first = _robots(data["robots"], shared, source, warn)
    check_overlap(robots, separation)
    check_windows(data["spec"], first.tau)  # tau swallows no window (as for one robot)
    formula = parse_team_spec(data["spec"], robots, first.regions, first.tau, source, line_of, warn)
    normal = mission_to_dict(first)
    shared_norm = {k: normal[k] for k in _SHARED_KEYS if k in normal and k != "name"}
    name = str(data["name"]) if "name" in data else first.name
    return TeamMission(
        name=name,
        workspace=first.workspace,
        tau=first.tau,
        robots=robots,
        separation=separation,
        obstacles=first.obstacles,
        regions=first.regions,
        spec=data["spec"],
        formula=formula,
        planner=first.planner,
        optimizer=first.optimizer,
        source=source,
        expect=first.expect,
        moving_obstacles=first.moving_obstacles,
        shared=shared_norm,
        maps=first.maps,
    )


def _check_keys(data: Any) -> None:
    """The top level: a mapping of known keys, the required ones present, version 2."""
    if not isinstance(data, Mapping):
        raise MissionError(f"expected a mapping of mission keys, got {what(data)}")
    for key in data:
        if not isinstance(key, str):
            raise MissionError(f"keys must be strings, got {what(key)} as a key")
        if key == "robot":
            raise MissionError(
                "a team mission names its robots under 'robots:' (name -> robot fields); "
                "give either 'robot:' (one robot) or 'robots:' (a team), not both",
                path="robot",
            )
        if key not in _TEAM_KEYS:
            raise MissionError(unknown(key, list(_TEAM_KEYS)), path=key)
    for key in _REQUIRED:
        if key not in data:
            raise MissionError(f"missing required key '{key}' ({_TEAM_KEYS[key]})")
    if "version" in data:
        ver = data["version"]
        if isinstance(ver, bool) or ver != TEAM_VERSION:
            raise MissionError(
                f"expected version 2 for a team mission ('robots:'), got {what(ver)}",
                path="version",
            )


def _robots(
    raw: Any, shared: Mapping[str, Any], source: str | None, warn: Callable[[str, str], None]
) -> tuple[dict[str, Robot], Mission]:
    """Each robot validated by the version-1 loader on a one-robot mapping (errors re-pathed
    to ``robots.<name>``, each warning said once); the robots and the first one's mission."""
    if not isinstance(raw, Mapping) or not raw:
        raise MissionError(
            f"expected a non-empty mapping of robot names to robots, got {what(raw)}",
            path="robots",
        )
    robots: dict[str, Robot] = {}
    first: Mission | None = None
    seen: set[str] = set()
    for rname, body in raw.items():
        path = f"robots.{rname}"
        if not isinstance(rname, str) or not _IDENT.match(rname):
            shown = repr(rname) if isinstance(rname, str) else what(rname)
            raise MissionError(
                f"robot name {shown} is not an identifier "
                "(expected letters, digits and '_', not starting with a digit)",
                path=path,
            )
        if rname in STL_KEYWORDS:
            raise MissionError(f"robot name '{rname}' is an STL keyword", path=path)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                m = load_mission(_one_robot_mapping(shared, body, "true"), source=source)
            except MissionError as exc:
                raise for_robot(exc, rname) from None
        for w in caught:
            text = str(w.message)
            if issubclass(w.category, StlctlWarning) and text not in seen:
                seen.add(text)
                warn("", text.removeprefix(f"{source or 'mission'}: "))
        robots[rname] = m.robot
        first = first or m
    assert first is not None
    return robots, first


# --------------------------------------------------------------------------------------------
# schema


def team_mission_schema() -> dict[str, Any]:
    """The JSON Schema of team mission files (version 2), built from the version-1 schema."""
    v1 = mission_schema()
    props = dict(v1["properties"])
    robot = props.pop("robot")
    props["version"] = {"const": TEAM_VERSION, "description": _TEAM_KEYS["version"]}
    props["robots"] = {
        "type": "object",
        "description": _TEAM_KEYS["robots"],
        "propertyNames": {
            "pattern": "^" + _IDENT.pattern.removesuffix(r"\Z") + "$",
            "not": {"enum": sorted(STL_KEYWORDS)},
        },
        "additionalProperties": robot,
    }
    props["separation"] = {
        "type": "number",
        "minimum": 0,
        "default": 0.0,
        "description": _TEAM_KEYS["separation"],
    }
    props["spec"] = {**props["spec"], "description": _TEAM_KEYS["spec"]}
    return {
        **v1,
        "$id": "https://stlctl.example/schemas/mission-2.json",
        "title": "stlctl team mission",
        "required": list(_REQUIRED),
        "properties": props,
    }


__all__ = [
    "TEAM_VERSION",
    "TeamMission",
    "build_team",
    "is_team_file",
    "is_team_mapping",
    "load_any",
    "load_team_mission",
    "team_mission_schema",
    "team_mission_to_dict",
]
