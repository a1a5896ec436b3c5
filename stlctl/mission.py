"""The Mission value (DESIGN §1) and its loaders.

``load_mission(dict)`` validates a plain mapping (as ``yaml.safe_load`` gives it);
``load_mission_file(path)`` reads YAML, keeps line numbers for error messages and calls it.
Every problem raises :class:`stlctl.errors.MissionError` naming the file, the key path and
what was expected.  ``mission_schema()`` is the JSON Schema of mission files.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from stlctl.geometry import Shape
from stlctl.stl.ast import Formula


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
