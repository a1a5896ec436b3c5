"""The frozen mission values (design §1); their defaults are the table's (:mod:`.table`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

from stlctl.geometry import Shape
from stlctl.mission.table import OPTIMIZER, PLANNER, ROBOT
from stlctl.moving import MovingObstacle
from stlctl.robots import from_robot, model_class
from stlctl.robots.base import Dynamics
from stlctl.stl.ast import Formula, horizon

_R, _P, _O = ROBOT.keys, PLANNER.keys, OPTIMIZER.keys


@dataclass(frozen=True)
class Robot:
    """A mission's robot: its ``model`` (a name in :data:`stlctl.robots.MODELS`, the unicycle
    of eq. 23 by default), start state, bounds and footprint radius.  ``v`` and ``omega`` are
    the unicycle's bounds (``v`` also the bicycle's speed and the double integrator's velocity
    components), ``a`` the double integrator's acceleration per component, ``steer`` and
    ``wheelbase`` the bicycle's; a model reads only its own (:attr:`dynamics`)."""

    start: tuple[float, ...]
    v: tuple[float, float] = _R["v"].default
    omega: tuple[float, float] = _R["omega"].default
    radius: float = _R["radius"].default
    model: str = _R["model"].default
    a: tuple[float, float] | None = None
    steer: tuple[float, float] = _R["steer"].default
    wheelbase: float = _R["wheelbase"].default
    sensing: float | None = None  # m: reveals moving obstacles (None: none)

    @property
    def dynamics(self) -> Dynamics:
        """The robot model (:func:`stlctl.robots.from_robot`), built once."""
        got = self.__dict__.get("_dynamics")
        if got is None:
            got = from_robot(self)
            object.__setattr__(self, "_dynamics", got)
        return got

    @property
    def v_max(self) -> float:
        """The fastest straight-line speed of its model in every direction."""
        return self.dynamics.v_max

    def to_dict(self) -> dict[str, Any]:
        """``model``, ``start``, the keys its model reads, ``radius`` and ``sensing`` when set
        (normalised form)."""
        keys = ("model", "start", *model_class(self.model).mission_keys, "radius", "sensing")
        out: dict[str, Any] = {}
        for k in keys:
            value = getattr(self, k)
            if value is not None:
                out[k] = list(value) if isinstance(value, tuple) else value
        return out


@dataclass(frozen=True)
class PlannerOptions:
    """Knobs of §3.2 (Algs. 1-2) and design decision 1; ``None`` means derived from the mission.

    - ``step``: RRT step size Δh (m); default ``0.5 * speed_margin * v_max * dt``-ish, see sample.py
    - ``dt``: δt, the largest time advance of one RRT edge (s)
    - ``goal_bias``: δ_tar, probability of sampling inside the target region
    - ``speed_margin``: fraction of v_max an RRT edge may use (room for turning)
    - ``tree_budget``: vertices one GenTree may add before it gives up
    - ``attempts``: Alg. 2 outer-loop tries per local task
    - ``backtracks``: how many times a failing local task may send the search back one task
    - ``replans``: whole re-plans after the optimiser or the self-check failed
    - ``time_limit``: wall-clock seconds for the whole solve (0: no limit)
    """

    seed: int = _P["seed"].default
    step: float | None = _P["step"].default
    dt: float | None = _P["dt"].default
    goal_bias: float = _P["goal_bias"].default
    speed_margin: float = _P["speed_margin"].default
    tree_budget: int = _P["tree_budget"].default
    attempts: int = _P["attempts"].default
    backtracks: int = _P["backtracks"].default
    replans: int = _P["replans"].default
    time_limit: float = _P["time_limit"].default


@dataclass(frozen=True)
class OptimizerOptions:
    """Knobs of problem (22): diagonal weights, margin (decision 5), the NLP solver and its
    settings.

    ``retries`` is the old name of ``planner.replans``, kept read-only for old callers; a
    :class:`Mission` keeps it equal to its ``planner.replans``.
    """

    Q: tuple[float, ...] = _O["Q"].default  # per control (the unicycle's Δv, Δω), eq. (22a)
    R: tuple[float, ...] = _O["R"].default  # per state (the unicycle's Δx, Δy, Δθ)
    margin: float = _O["margin"].default
    max_iter: int = _O["max_iter"].default
    tol: float = _O["tol"].default
    ipopt: dict[str, Any] = field(default_factory=dict)
    solver: str = _O["solver"].default  # the NLP solver: "ipopt" or "fatrop"
    fatrop: dict[str, Any] = field(default_factory=dict)
    objective: str = _O["objective"].default  # "smooth" (eq. 22a), "time" or "robust"
    robustness: float | None = _O["robustness"].default  # m, for "robust" (None: up to a cap)
    _replans: int = field(default=_P["replans"].default, compare=False, repr=False)

    @property
    def retries(self) -> int:
        """Deprecated alias of ``planner.replans`` (whole re-plans)."""
        return self._replans


@dataclass(frozen=True, kw_only=True)
class Scene:
    """What a one-robot mission and a team mission share: the workspace, obstacles and
    regions as shapely shapes, tau, the spec parsed (Assumption 1 applied), the options."""

    name: str
    workspace: Shape
    tau: float
    obstacles: tuple[Shape, ...]
    regions: dict[str, Shape]
    spec: str
    formula: Formula
    planner: PlannerOptions = field(default_factory=PlannerOptions)
    optimizer: OptimizerOptions = field(default_factory=OptimizerOptions)
    source: str | None = None
    expect: str | None = None  # the verdict batch expects: "solved" or "infeasible" (None: solved)
    moving_obstacles: tuple[MovingObstacle, ...] = ()  # discs in motion (stlctl.moving)
    maps: tuple[str, ...] = field(default=(), compare=False)  # occupancy-map files it read

    @property
    def horizon(self) -> float:
        """The spec's time horizon in seconds (how far the task looks ahead)."""
        return horizon(self.formula)

    @property
    def K(self) -> int:
        """Number of steps ``K = horizon / tau`` (bounds are multiples of tau, Assumption 1)."""
        return max(0, math.ceil(self.horizon / self.tau - 1e-6))


@dataclass(frozen=True, kw_only=True)
class Mission(Scene):
    """A validated one-robot mission: the :class:`Scene` and its :class:`Robot`."""

    robot: Robot

    def __post_init__(self) -> None:
        if self.optimizer.retries != self.planner.replans:  # keep the old alias in step
            synced = replace(self.optimizer, _replans=self.planner.replans)
            object.__setattr__(self, "optimizer", synced)


__all__ = ["Mission", "OptimizerOptions", "PlannerOptions", "Robot", "Scene"]
