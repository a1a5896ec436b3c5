"""The data of problem (22) and its outcome: :class:`OptimiseProblem`, :class:`OptimiseResult`.

The robot is a :class:`~stlctl.robots.base.Dynamics` (the unicycle of eq. 23 and its input
bounds 5b-5e by default; any registered model); the cost is eq. (22a) with squared weighted
norms (docs/design.md, decision 6), ``R`` per state and ``Q`` per control of the model.
"""

from __future__ import annotations

import math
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
    robot that turns in place), read by the warm start only.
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

    def __post_init__(self) -> None:
        ns, nc = self.robot.n_state, self.robot.n_control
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
    solver's name, ``return_status`` its own status text (for the report only).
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


def warm_start(
    problem: OptimiseProblem, *, reverse: bool = False, steps: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """States ``(K+1, NS)`` and controls ``(K, NC)`` guessed from Γ and, for a car, the
    planned headings (the model's ``warm_start_planned``); ``steps`` ``(K,)`` are the steps'
    durations when they are not all tau (a coarse grid)."""
    tau = problem.tau if steps is None else np.asarray(steps, dtype=float)
    positions = problem.waypoints
    if steps is None and problem.headings is None:
        positions = spread_waits(problem, MIN_WAIT)
    return problem.robot.warm_start_planned(
        positions, tau, headings=problem.headings, reverse=reverse
    )


MIN_WAIT = 2.0
"""Seconds a stand of Γ lasts at least for :func:`spread_waits` to spread it (shorter ones
are the planner's turns in place at corners)."""


MIN_TURN = math.pi / 2
"""Radians the drive after a wait turns from the drive before it, more than which
:func:`spread_waits` spreads the wait (a wait before a drive straight on is left: measured on
``missions/paper-scenario-2.yaml``, spreading those took 29-34 iterations to 46-55 on two
seeds of five, to a dearer optimum)."""


def _turn(d0: np.ndarray, d1: np.ndarray) -> float:
    """The angle (rad, 0..pi) between two directions."""
    return abs(math.atan2(d0[0] * d1[1] - d0[1] * d1[0], d0[0] * d1[0] + d0[1] * d1[1]))


def spread_waits(problem: OptimiseProblem, min_wait: float = MIN_WAIT) -> np.ndarray:
    """Γ's positions ``(K+1, 2)`` with each wait spread into the drive after it: a stand of
    ``min_wait`` s or more (steps ``a..b-1`` that do not move) whose next drive turns back
    by more than ``MIN_TURN`` from the last (or that starts the plan) and the moving steps
    ``b..c-1`` after it become one drive along the same polyline at one speed over steps
    ``a..c`` — where every row of (22c)-(22d) at those steps still holds (else that stretch
    is kept).

    The cost (22a) sums squared steps, so its optimum never waits and then drives: it drives
    slowly through the wait.  From Γ's wait IPOPT must find that drive itself, a large move
    along an almost flat cost (issue 22: ``missions/response-doorway.yaml`` took 28-133
    iterations by seed, stalling in tiny steps while the turn after the printer's wait moved
    through it); from the spread start it took 21-24 (seeds 0-5)."""
    from stlctl.optimise.rows import linear_rows

    W = np.array(problem.waypoints, dtype=float)
    K = len(W) - 1
    if K < 2:
        return W
    L = np.hypot(*np.diff(W, axis=0).T)
    still = L <= 1e-12
    j, A, b = linear_rows(problem)
    order = np.argsort(j, kind="stable")
    j, A, b = j[order], A[order], b[order]
    k = 0
    while k < K:
        if not still[k]:
            k += 1
            continue
        a = k
        while k < K and still[k]:
            k += 1
        if k >= K or (k - a) * problem.tau < min_wait - 1e-9:
            continue
        c = k
        while c < K and not still[c]:
            c += 1
        if a > 0 and _turn(W[a] - W[a - 1], W[k + 1] - W[k]) <= MIN_TURN:
            k = c
            continue
        seg = W[k : c + 1]
        d = np.concatenate([[0.0], np.cumsum(L[k:c])])
        at = np.linspace(0.0, d[-1], c - a + 1)
        new = np.c_[np.interp(at, d, seg[:, 0]), np.interp(at, d, seg[:, 1])]
        lo, hi = np.searchsorted(j, a), np.searchsorted(j, c, side="right")
        rows = slice(lo, hi)
        if np.all(np.einsum("ij,ij->i", A[rows], new[j[rows] - a]) <= b[rows] + 1e-9):
            W[a : c + 1] = new
        k = c
    return W


__all__ = [
    "BUILD_SECONDS_PER_STEP",
    "FEAS_TOL",
    "RESIM_TOL",
    "OptimiseProblem",
    "OptimiseResult",
    "cost_22a",
    "spread_waits",
    "warm_start",
    "weights",
]
