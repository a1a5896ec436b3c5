"""The data of problem (22) and its outcome: :class:`OptimiseProblem`, :class:`OptimiseResult`.

The robot is a :class:`~stlctl.robots.base.Dynamics` (the unicycle of eq. 23 and its input
bounds 5b-5e by default; any registered model); the cost is eq. (22a) with squared weighted
norms (docs/design.md, decision 6), ``R`` per state and ``Q`` per control of the model.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from stlctl.corridor import Corridor, PairConstraints
from stlctl.errors import Reason
from stlctl.optimise.status import SolveStatus
from stlctl.robots import from_robot
from stlctl.robots.base import Dynamics
from stlctl.robots.unicycle import Unicycle

if TYPE_CHECKING:
    from stlctl.mission import Mission

FEAS_TOL = 1e-6  # constraint tolerance for the solver's own solution
RESIM_TOL = 1e-5  # corridor / pair tolerance on the re-simulated states
BUILD_SECONDS_PER_STEP = 2.0e-5  # building problem (22), coarse and fine: ~1e-5 s per step


class OptimizerValues(Protocol):
    """What :meth:`OptimiseProblem.build` reads of the mission's ``optimizer`` options."""

    Q: Any
    R: Any
    max_iter: int
    tol: float
    ipopt: Any  # and, optionally, ``solver`` (default "ipopt") and ``fatrop`` (options)


@dataclass(frozen=True, eq=False)
class OptimiseProblem:
    """The data of problem (22).

    ``robot`` (the model) gives ``x_0`` (its start), the step and the bounds; ``waypoints``
    ``(K+1, 2)`` are Γ's positions (the warm start); ``Q`` ``(NC,)`` weighs ``Δu`` and ``R``
    ``(NS,)`` weighs ``Δx`` in eq. (22a) (the unicycle's defaults below; another model's
    come from :meth:`build` or must be given); ``solver`` names the NLP solver (``"ipopt"``
    or ``"fatrop"``, :mod:`stlctl.optimise.solver`); ``ipopt_options`` and
    ``fatrop_options`` are that solver's options (``"mu_strategy"``) or, prefixed
    ``"casadi."``, options of CasADi's ``nlpsol``; they override the adapter's defaults;
    ``headings`` ``(K+1,)`` the planner's heading at every step of Γ for a car (None for a
    robot that turns in place), read by the warm start only; ``end`` ``(NS,)``, when given,
    fixes ``x_K`` as the start fixes ``x_0`` (a stretch of a trajectory solved again between
    two of its states, :func:`stlctl.optimise.pieces.optimise_window`; IPOPT only);
    ``settle`` says that the answer is one piece of a longer problem, joined and checked
    again whole, so that the solver may stop once the cost (22a) settles
    (:data:`stlctl.optimise.ipopt.SETTLE_ACCEPTABLE`).
    """

    robot: Dynamics
    tau: float
    waypoints: np.ndarray
    corridor: Corridor
    pairs: PairConstraints
    Q: tuple[float, ...] = Unicycle.default_Q
    R: tuple[float, ...] = Unicycle.default_R
    max_iter: int = 500
    tol: float = 1e-6
    ipopt_options: dict[str, Any] = field(default_factory=dict)
    solver: str = "ipopt"
    fatrop_options: dict[str, Any] = field(default_factory=dict)
    headings: np.ndarray | None = None
    end: np.ndarray | None = None
    settle: bool = False

    def __post_init__(self) -> None:
        ns, nc = self.robot.n_state, self.robot.n_control
        if self.end is not None and np.shape(self.end) != (ns,):
            raise ValueError(f"the end state has {np.size(self.end)} values, the model {ns}")
        if self.headings is not None and len(self.headings) != len(self.waypoints):
            raise ValueError(
                f"{len(self.headings)} planned headings for {len(self.waypoints)} waypoints"
            )
        if len(self.R) != ns or len(self.Q) != nc:
            raise ValueError(
                f"the {self.robot.name} has {ns} states and {nc} controls: R needs {ns} "
                f"weights, Q {nc} (got {len(self.R)} and {len(self.Q)})"
            )

    @property
    def K(self) -> int:
        return len(self.waypoints) - 1

    @property
    def start(self) -> np.ndarray:
        """``x_0`` ``(NS,)``."""
        return self.robot.x0

    @classmethod
    def build(
        cls,
        robot: Dynamics,
        tau: float,
        options: OptimizerValues,
        positions: np.ndarray,
        corridor: Corridor,
        pairs: PairConstraints,
        headings: np.ndarray | None = None,
    ) -> OptimiseProblem:
        """Problem (22) from its values: the robot, tau, the ``optimizer`` options, Γ's
        positions (``(K+1, 2)``, or rows ``[t, x, y]``), the corridor and the pair rows (and
        a car's planned headings, ``GlobalPlan.headings``).

        Weights of the unicycle's length left at their defaults on another model become that
        model's defaults (``mission.load`` already gives each model its own)."""
        Q, R = weights(robot, options.Q, options.R)
        return cls(
            robot=robot,
            tau=float(tau),
            waypoints=np.asarray(positions, dtype=float)[:, -2:],
            corridor=corridor,
            pairs=pairs,
            Q=Q,
            R=R,
            max_iter=int(options.max_iter),
            tol=float(options.tol),
            ipopt_options=dict(options.ipopt),
            solver=str(getattr(options, "solver", "ipopt")),  # values from before the seam
            fatrop_options=dict(getattr(options, "fatrop", {})),
            headings=None if headings is None else np.asarray(headings, dtype=float),
        )

    @classmethod
    def for_mission(
        cls, mission: Mission, waypoints: np.ndarray, corridor: Corridor, pairs: PairConstraints
    ) -> OptimiseProblem:
        """Problem (22) with the mission's robot, tau and optimizer options."""
        robot = from_robot(mission.robot)
        return cls.build(robot, mission.tau, mission.optimizer, waypoints, corridor, pairs)


@dataclass(frozen=True, eq=False)
class OptimiseResult:
    """The outcome of problem (22).

    ``states`` ``(K+1, NS)`` and ``controls`` ``(K, NC)`` always have the fine problem's
    shape.  On success the states follow the model's step from the start under the controls
    exactly, the solver converged and every constraint holds (``violation`` is the largest
    breach found); otherwise they are the last iterate and ``message`` says why (``reason``
    sorts it).
    ``status`` is the last run's neutral status (:class:`SolveStatus`), ``solver`` the
    solver's name, ``return_status`` its own status text (for the report only);
    ``held_from`` the step from which the inputs are zero when problem (22) was solved up
    to Γ's rest only (:mod:`stlctl.optimise.held`), else ``None``.
    """

    success: bool
    return_status: str
    states: np.ndarray
    controls: np.ndarray
    cost: float
    iterations: int
    seconds: float
    build_seconds: float = 0.0
    solve_seconds: float = 0.0
    violation: float = 0.0
    message: str = ""
    runs: int = 1
    coarse: dict[str, Any] = field(default_factory=dict)
    history: tuple[dict[str, Any], ...] = ()
    status: SolveStatus = SolveStatus.FAILED
    solver: str = "ipopt"
    held_from: int | None = None  # the step from which the inputs were held at zero

    @property
    def reason(self) -> Reason:
        """``none`` on success, ``time_limit`` when the budget ran out, else
        ``optimiser_failed``."""
        if self.success:
            return Reason.NONE
        if self.status == SolveStatus.TIME_LIMIT:
            return Reason.TIME_LIMIT
        return Reason.OPTIMISER_FAILED


def weights(robot: Dynamics, Q: Any, R: Any) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """``(Q, R)`` for ``robot``: as given, except the unicycle's defaults on a model of other
    sizes, which become that model's own defaults."""
    q, r = tuple(float(x) for x in Q), tuple(float(x) for x in R)
    if q == Unicycle.default_Q and len(q) != robot.n_control:
        q = tuple(robot.default_Q)
    if r == Unicycle.default_R and len(r) != robot.n_state:
        r = tuple(robot.default_R)
    return q, r


def cost_22a(
    states: np.ndarray, controls: np.ndarray, Q: tuple[float, ...], R: tuple[float, ...]
) -> float:
    """Eq. (22a) with squared norms: ``Σ ||u_{k+1}-u_k||²_Q + Σ ||x_{k+1}-x_k||²_R``."""
    dU = np.diff(np.asarray(controls, dtype=float), axis=0)
    dX = np.diff(np.asarray(states, dtype=float), axis=0)
    return float((dU**2 @ np.asarray(Q, dtype=float)).sum() + (dX**2 @ np.asarray(R)).sum())


__all__ = [
    "BUILD_SECONDS_PER_STEP",
    "FEAS_TOL",
    "RESIM_TOL",
    "OptimiseProblem",
    "OptimiseResult",
    "cost_22a",
    "weights",
]
