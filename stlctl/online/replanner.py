"""Receding-horizon replanning under the remaining task (issue 25, design "Online").

:class:`Replanner` holds a plan (a solved :class:`~stlctl.result.Result` of the remaining
mission, :mod:`stlctl.online.remaining`) and tracks it (:mod:`stlctl.online.tracking`).  At
``rate`` Hz it asks whether the plan is broken, and re-solves from the current state and
time only when it is:

- ``"drift"``: the robot is more than ``tolerance`` (m) from the planned position, or its
  heading more than ``heading_tolerance`` (rad) from the planned one;
- ``"corridor"``: the robot is outside both corridor cells of its planned position (Alg. 3;
  ``Result.corridor.segment_cell`` holds the cell of each plan segment);
- ``"obstacle"``: a moving obstacle the plan did not know (revealed since) comes closer than
  the robot's footprint to the plan ahead, at or between samples
  (:func:`stlctl.moving.clearance`).

A replan is incremental first (:mod:`stlctl.online.incremental`): the plan held is
repaired from the measured state on its own corridor and pair rows, shifted in time (no
decomposition, no RRT, no corridor build), warm-started from the plan and with a capped
IPOPT run over a window that rejoins the plan's tail.  Only when the repair fails (or
``incremental`` is off) is the remaining mission solved whole (the RRT re-plans the path),
with its own seed and the replan's time budget less what the repair spent.

Between replans the control tracks the plan held, held back by a :class:`~stlctl.online.
tracking.Guard` (``guard`` m from the static obstacles and walls, down to an honest stop):
when the drift is such that neither the repair nor the whole solve finds a way, the robot
stops rather than follow the old plan into an obstacle, and the next tick tries again from
where it stands.  The same guard distance keeps the robot off the moving obstacles the plan
held did not know (a :class:`~stlctl.online.tracking.Dodge`): a replan that fails after a disc
was revealed on the plan ahead no longer lets the old plan carry the robot into the disc.

A replan that fails keeps the old plan (if any) and says so: its status is the pipeline's
verdict (``infeasible`` only with a certificate, ``unsolved`` otherwise) in
:attr:`Replanner.replans` and :attr:`Replanner.verdict`; an ``unsolved`` one is tried again at
the next tick.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from stlctl.errors import Reason, Status, StlctlError
from stlctl.mission import Mission
from stlctl.moving import MovingObstacle, clearance, known
from stlctl.online.incremental import Repair, repair, shifted_corridor, shifted_pairs
from stlctl.online.remaining import remaining_formula, remaining_mission
from stlctl.online.tracking import TRACKING, Dodge, Guard, feedback_control
from stlctl.result import Result
from stlctl.robots.base import wrap_angle
from stlctl.stl.ast import Const, format_formula

Solver = Callable[..., Result]

TOLERANCE = 0.1
"""Default drift tolerance (m) from the planned position before a replan."""
HEADING_TOLERANCE = 0.5
"""Default heading tolerance (rad) before a replan."""
BUDGET = 2.0
"""Default seconds one replan may take (the solve's ``time_limit``); ``budget=None`` sets no
wall-time limit at all, only the iteration caps (the repair's :data:`MAX_ITER`, the solve's
own), so that a replan's outcome does not depend on how fast the machine runs (tests)."""
REPAIR_SHARE = 0.25
"""The share of ``budget`` IPOPT may take in a repair (0.5 s of the default 2 s); the whole
solve after a failed repair gets the rest."""


@dataclass(frozen=True)
class Plan:
    """One plan held: made at absolute sample ``k0`` for the moving obstacles ``known``."""

    k0: int
    result: Result
    known: frozenset[str]

    @property
    def states(self) -> np.ndarray:
        assert self.result.states is not None
        return self.result.states

    @property
    def controls(self) -> np.ndarray:
        assert self.result.controls is not None
        return self.result.controls

    @property
    def t(self) -> np.ndarray:
        """Absolute times of the planned states."""
        assert self.result.t is not None
        return self.result.t + self.k0 * self.result.mission.tau


@dataclass(frozen=True)
class Replan:
    """One (re)plan: at sample ``k`` (time ``t``), ``why``, its ``status``/``reason``/
    ``message``, wall ``seconds`` and the pipeline's stage seconds, the remaining ``spec``."""

    k: int
    t: float
    why: str
    status: Status
    reason: Reason
    message: str
    seconds: float
    stages: dict[str, float]
    spec: str
    seed: int
    how: str = "solve"  # "repair" (incremental), "solve" (whole), "progress" (decided)
    cpu_seconds: float = 0.0
    repair: str = ""  # what the repair said when it failed before a whole solve

    def to_dict(self) -> dict[str, Any]:
        return {
            "k": self.k,
            "t": round(self.t, 9),
            "why": self.why,
            "status": self.status.value,
            "reason": self.reason.value,
            "message": self.message,
            "seconds": round(self.seconds, 6),
            "stages": {k: round(v, 6) for k, v in self.stages.items()},
            "spec": self.spec,
            "seed": self.seed,
            "how": self.how,
            "cpu_seconds": round(self.cpu_seconds, 6),
            "repair": self.repair,
        }


class Replanner:
    """Follow a mission's plan and replan from the current state when it breaks.

    ``step(t, state, obstacles)`` takes the time (a multiple of ``tau``, one call per sample,
    in order from 0), the measured state and the moving obstacles known now (absolute time;
    those of the mission with ``sensing`` None are always known) and returns the control to
    apply.  ``rate`` (Hz) is how often the plan is checked, ``budget`` the seconds one replan
    may take (the first plan takes the mission's own ``planner.time_limit``), ``tracking``
    ``"plan"`` (open loop) or ``"feedback"`` (unicycle, :mod:`stlctl.online.tracking`).
    ``margin`` (m) replaces ``optimizer.margin`` in what is solved (room for noise; the
    executed trajectory is still judged on the mission as given).  ``solve`` is
    :func:`stlctl.pipeline.solve` unless given (a team's later).  ``incremental`` repairs
    the plan held before solving the remaining task whole (module doc).  ``guard`` (m)
    is the distance the step's segment keeps from the static obstacles and walls
    (:class:`~stlctl.online.tracking.Guard`; ``None``: no guard); the samples where it held
    the control back are in :attr:`guarded` (sample, scaling); with the guard, the dodge keeps
    the robot that distance off the moving obstacles the plan did not know, the samples where
    it changed the control in :attr:`dodged` (sample, ``"slow"`` or ``"dodge"``).
    """

    def __init__(
        self,
        mission: Mission,
        *,
        rate: float = 5.0,
        budget: float | None = BUDGET,
        tracking: str = "plan",
        tolerance: float = TOLERANCE,
        heading_tolerance: float = HEADING_TOLERANCE,
        seed: int = 0,
        margin: float | None = None,
        solve: Solver | None = None,
        incremental: bool = True,
        guard: float | None = None,
    ) -> None:
        if tracking not in TRACKING:
            raise ValueError(f"tracking must be one of {', '.join(TRACKING)}, not {tracking!r}")
        dyn = mission.robot.dynamics
        if tracking == "feedback" and dyn.name != "unicycle":
            raise ValueError(f"feedback tracking is for the unicycle, not the {dyn.name}")
        if budget is not None and not budget > 0:
            raise ValueError("budget must be > 0 (or None: no wall-time limit)")
        if not rate > 0 or not tolerance > 0 or not heading_tolerance > 0:
            raise ValueError("rate and the tolerances must be > 0")
        if guard is not None and not guard >= 0:
            raise ValueError("guard must be >= 0 (or None: no guard)")
        if solve is None:
            from stlctl.pipeline import solve as pipeline_solve

            solve = pipeline_solve
        self.mission = mission
        self.planned = (  # what is solved: the mission, with a wider margin if asked
            mission
            if margin is None
            else replace(mission, optimizer=replace(mission.optimizer, margin=float(margin)))
        )
        self.tau = mission.tau
        self.K = mission.K
        self.rate, self.tracking = float(rate), tracking
        self.budget = None if budget is None else float(budget)
        self.tolerance, self.heading_tolerance = float(tolerance), float(heading_tolerance)
        self.seed = int(seed)
        self.incremental = bool(incremental)
        self.period = max(1, round(1.0 / (self.rate * self.tau)))  # samples between checks
        self._solve = solve
        self._dyn = dyn
        self.executed: list[np.ndarray] = []
        self.plan: Plan | None = None
        self.plans: list[Plan] = []
        self.replans: list[Replan] = []
        self.verdict: Replan | None = None  # the last failed (re)plan, while it stands
        self.last_failure: Result | None = None  # its result (an infeasible one's certificate)
        self.done = False  # the remaining task is decided true: nothing left to plan
        self.lost = False  # the remaining task is decided false
        self.guard = (
            None
            if guard is None
            else Guard(
                dyn,
                mission.tau,
                mission.obstacles,
                mission.workspace.geom,
                mission.robot.radius,
                guard,
            )
        )
        self.guarded: list[tuple[int, float]] = []
        self.dodge = (
            None
            if self.guard is None
            else Dodge(dyn, mission.tau, mission.robot.radius, guard or 0.0, self.guard)
        )
        self.dodged: list[tuple[int, str]] = []  # samples where the dodge changed the control
        self._known: dict[str, MovingObstacle] = {
            m.name: m for m in known(mission.moving_obstacles)
        }

    # ------------------------------------------------------------------ the loop
    def step(
        self, t: float, state: Sequence[float], obstacles: Sequence[MovingObstacle] = ()
    ) -> np.ndarray:
        """The control ``(NC,)`` to apply from ``state`` at time ``t`` (class doc)."""
        k = round(t / self.tau)
        if k != len(self.executed):
            raise ValueError(
                f"step at sample {k}: the replanner expects sample {len(self.executed)}"
            )
        x = np.asarray(state, dtype=float).reshape(self._dyn.n_state)
        new = [m for m in obstacles if m.name not in self._known]
        for m in new:  # seen now: known to every plan from here on (solve plans around
            self._known[m.name] = m.seen()  # the known ones only)
        if not (self.done or self.lost):
            why = self.broken(k, x) if (new or k % self.period == 0) else None
            if why is not None:
                self.replan(k, x, why)
        self.executed.append(x)
        return self.control(k, x)

    def broken(self, k: int, x: np.ndarray) -> str | None:
        """Why the plan held is broken at sample ``k`` with the robot at ``x``, or None."""
        plan = self.plan
        if self.verdict is not None and self.verdict.status == Status.INFEASIBLE:
            return None  # proved: trying again cannot help
        if plan is None:
            return "start" if not self.replans else "retry"
        if self.verdict is not None and self.verdict.status == Status.UNSOLVED:
            return "retry"
        j = k - plan.k0
        if j >= len(plan.states):
            return None
        ref = plan.states[j]
        if float(np.hypot(*(x[:2] - ref[:2]))) > self.tolerance:
            return "drift"
        h = self._dyn.heading
        if (
            h is not None
            and abs(float(wrap_angle(np.asarray(x[h] - ref[h])))) > self.heading_tolerance
        ):
            return "drift"
        if not self.in_corridor(plan, j, x[:2]):
            return "corridor"
        if self.obstacle_ahead(plan, j) is not None:
            return "obstacle"
        return None

    @staticmethod
    def in_corridor(plan: Plan, j: int, xy: np.ndarray) -> bool:
        """Whether ``xy`` lies in a corridor cell of planned sample ``j`` (the cells of the
        segments ``j-1`` and ``j``); True past the corridor's end or without one."""
        cor = plan.result.corridor
        if cor is None or len(cor.segment_cell) == 0 or j > len(cor.segment_cell):
            return True
        segs = {min(j, len(cor.segment_cell) - 1), max(j - 1, 0)}
        return any(bool(cor.contains(int(cor.segment_cell[s]), xy, 1e-6)[0]) for s in segs)

    def obstacle_ahead(self, plan: Plan, j: int) -> str | None:
        """The first known moving obstacle the plan did not know that meets the plan's
        footprint from sample ``j`` on, at or between samples."""
        ahead_t, ahead = plan.t[j:], plan.states[j:, :2]
        if len(ahead) == 0:
            return None
        r = self.mission.robot.radius
        for name, m in self._known.items():
            if name in plan.known:
                continue
            gap, _ = clearance(m, ahead_t, ahead, r)
            if len(gap) and float(gap.min()) < 0.0:
                return name
        return None

    def control(self, k: int, x: np.ndarray) -> np.ndarray:
        """The tracking control at sample ``k`` (zero once the plan or the task has ended),
        kept off the moving obstacles the plan did not know (the dodge) and held back by
        the guard."""
        u = self.tracked(k, x)
        if self.dodge is not None:
            plan = self.plan
            discs = [m for n, m in self._known.items() if plan is None or n not in plan.known]
            if discs:
                ahead = None
                if plan is not None and k - plan.k0 + 1 < len(plan.states):
                    ahead = plan.states[k - plan.k0 + 1 :]
                v, how = self.dodge(k * self.tau, x, u, discs, ahead)
                if how != "track" and not np.array_equal(v, u):
                    self.dodged.append((k, how))
                u = v
        if self.guard is None or not np.any(u):
            return u
        held, alpha = self.guard(x, u)
        if alpha < 1.0:
            self.guarded.append((k, alpha))
        return held

    def tracked(self, k: int, x: np.ndarray) -> np.ndarray:
        """The tracking law's control at sample ``k`` (zero without a plan ahead)."""
        plan = self.plan
        zero = np.zeros(self._dyn.n_control)
        if plan is None:
            return zero
        j = k - plan.k0
        if j >= len(plan.controls):
            return zero
        u = plan.controls[j]
        if self.tracking == "feedback":
            return feedback_control(self._dyn, x, plan.states[j], u)
        return np.asarray(u, dtype=float).copy()

    # ------------------------------------------------------------------ replanning
    def remaining(self, k: int, x: np.ndarray) -> Mission | Const:
        """The mission left at sample ``k`` (robot at ``x``), or the decided task."""
        formula = remaining_formula(self.mission, np.asarray(self.executed))
        if isinstance(formula, Const):
            return formula
        return remaining_mission(self.planned, formula, x, k, tuple(self._known.values()))

    def replan(self, k: int, x: np.ndarray, why: str) -> Replan:
        """(Re)plan at sample ``k`` from ``x`` (the executed samples ``0..k-1`` are
        :attr:`executed`): the repair of the plan held, else a whole solve (module doc)."""
        t0, c0 = time.perf_counter(), time.process_time()
        left = self.remaining(k, x) if k > 0 else None
        seed = self.seed + len(self.replans)
        if isinstance(left, Const):
            self.done, self.lost = bool(left.value), not left.value
            status = Status.SOLVED if left.value else Status.UNSOLVED
            msg = (
                "the executed prefix meets the spec: nothing left to plan"
                if left.value
                else "the executed prefix violates the spec (the remaining task is false)"
            )
            rec = Replan(k, k * self.tau, why, status,
                         Reason.NONE if left.value else Reason.SELF_CHECK_FAILED, msg,
                         time.perf_counter() - t0, {}, format_formula(left), seed,
                         "progress", time.process_time() - c0)  # fmt: skip
            self.replans.append(rec)
            self.plan = None
            self.verdict = None if left.value else rec
            return rec
        mission = (
            left
            if left is not None
            else replace(self.planned, moving_obstacles=tuple(self._known.values()))
        )
        fixed = self._repair(k, mission, seed) if left is not None else None
        said = ""
        if fixed is not None and fixed.result is not None:
            res, how = fixed.result, "repair"
        else:
            said = "" if fixed is None else fixed.message
            spent = time.perf_counter() - t0
            limit: float | None = None  # the first plan: the mission's own time_limit
            if k > 0:  # 0: no limit (budget None)
                limit = 0.0 if self.budget is None else max(self.budget - spent, 0.2)
            how = "solve"
            try:
                res = self._solve(mission, seed=seed, time_limit=limit)
            except StlctlError as exc:  # a remaining task the planner cannot take
                if k == 0:
                    raise
                res = Result(mission, Status.UNSOLVED, Reason.UNSCHEDULABLE,
                             f"the remaining task cannot be planned: {exc}", seed)  # fmt: skip
        stages = dict(res.seconds)
        if fixed is not None and how == "solve":
            stages["repair"] = fixed.seconds
        rec = Replan(k, k * self.tau, why, res.status, res.reason, res.message,
                     time.perf_counter() - t0, stages, mission.spec, seed, how,
                     time.process_time() - c0, said)  # fmt: skip
        self.replans.append(rec)
        if res.status == Status.SOLVED and res.states is not None:
            self.plan = Plan(k, res, frozenset(self._known))
            self.plans.append(self.plan)
            self.verdict = None
        else:
            self.verdict, self.last_failure = rec, res
        return rec

    def _repair(self, k: int, left: Mission, seed: int) -> Repair | None:
        """The incremental replan of the plan held (None when there is none to repair)."""
        plan = self.plan
        if not self.incremental or plan is None or plan.result.corridor is None:
            return None
        rows = plan.result.pair_rows
        j = k - plan.k0
        if rows is None or j >= len(plan.controls):
            return None
        dt = k * self.tau
        new = tuple(m.shifted(dt) for name, m in self._known.items() if name not in plan.known)
        return repair(
            left,
            plan.states[j:],
            plan.controls[j:],
            shifted_corridor(plan.result.corridor, j),
            shifted_pairs(rows, j),
            new,
            seed=seed,
            wall=None if self.budget is None else self.budget * REPAIR_SHARE,
        )


__all__ = [
    "BUDGET",
    "HEADING_TOLERANCE",
    "REPAIR_SHARE",
    "TOLERANCE",
    "Plan",
    "Replan",
    "Replanner",
]
