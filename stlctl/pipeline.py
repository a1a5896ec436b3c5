"""The one stage loop of design §3 -> one result, for one robot or a team of them.

parse (done when the mission loads) -> decompose (§3.1) -> sample (Algs. 1-2) -> stitch
(eq. 21) -> corridor (Alg. 3) -> optimise (problem 22) -> check (decision 7).  When a plan's
corridor, optimisation or self-check fails, :func:`retry_policy` decides whether and how to
plan again, up to ``planner.replans`` more plans.  One :class:`~stlctl.deadline.Deadline`
bounds the whole solve.  Search outcomes are statuses, never exceptions: ``solved``;
``infeasible`` only with a :class:`~stlctl.planner.certify.Certificate` for the original spec
(checked before planning); ``unsolved`` with a :class:`Reason` for every other failure (one
strengthening's failure is never the mission's).  Only bad input raises (a
:class:`~stlctl.errors.StlctlError`).

A lone robot is a team of one: :func:`stage_loop` runs every mission, and what differs is a
:class:`Steps` plug-in that the loop calls at fixed points (the candidates to plan, how one
plan is sampled, extra rows of problem (22), the check, the result type).
:class:`RobotSteps` is the lone robot's; :class:`stlctl.team.steps.TeamSteps` adds a team's
allocation, prioritised planning, separating rows and per-robot results.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, Generic, Protocol, TypeVar

import numpy as np

from stlctl.check import CheckResult, Verdict, self_check
from stlctl.corridor import build_corridor, corridor_space
from stlctl.corridor.moving import SOLVE_NEAR, with_moving_rows
from stlctl.deadline import Clock, Deadline
from stlctl.decompose import Decomposition, decompose
from stlctl.errors import Reason, Status
from stlctl.hold import hold_to
from stlctl.horizon import MAX_STEPS, check_steps
from stlctl.interrupt import catch_sigint
from stlctl.jsonnum import json_number
from stlctl.mission import Mission, load_mission, load_mission_file
from stlctl.optimise import OptimiseProblem, OptimiseResult, optimise
from stlctl.optimise.pieces import optimise_pieces
from stlctl.optimise.retime import retime, time_cap
from stlctl.optimise.robust import objective_info, pair_rows
from stlctl.optimise.status import SolveStatus
from stlctl.planner import planning_space, sample
from stlctl.planner.certify import certify
from stlctl.planner.plan import plan_headings
from stlctl.planner.travel import TravelOrder
from stlctl.progress import (
    Attempt,
    Certified,
    Checked,
    CorridorBuilt,
    Decomposed,
    Event,
    Optimised,
    PlanSampled,
    Progress,
    StageFinished,
    StageStarted,
    Stitched,
    ignore,
)
from stlctl.regions import region_of
from stlctl.result import Result, versions
from stlctl.stitch import GlobalPlan, stitch
from stlctl.stl.ast import format_formula
from stlctl.stl.schedule import Unschedulable
from stlctl.stl.strengthen import strengthenings

if TYPE_CHECKING:  # pragma: no cover - typing only
    from shapely.geometry.base import BaseGeometry

    from stlctl.corridor import Corridor, PairConstraints
    from stlctl.planner.space import PlanningSpace
    from stlctl.stl.strengthen import Strengthening

STAGES = ("parse", "decompose", "sample", "stitch", "corridor", "optimise", "check")

SLOWER = 0.8
"""Speed factor of each re-plan after IPOPT could not follow a plan.  Plans leave time to turn
at corners (:data:`TURN_TIME_ALWAYS`), so a small slow-down with a new tree is what helps:
measured on the 9 give-ups of a 1000-mission random sweep at 0.5, 8 solved at 0.8 (10 s each),
while at 0.5 the slowed plans missed their windows and used up the time."""
TURN_TIME_ALWAYS = True
"""Whether every plan leaves time to turn at corners (``PlanningSpace.turn_time``); else only
a re-plan after IPOPT could not follow a plan.  Measured on the random give-ups of K ~ 1000:
IPOPT found them infeasible after 150-200 iterations on plans that turn sharply
at full speed, and converged in ~30 iterations on the same missions with turn time; the paper
scenarios take the same iterations either way."""
PIECES_MIN_K = 2000
"""Steps from which one robot's problem (22) is solved in pieces between its plan's long
holds (:mod:`stlctl.optimise.pieces`, as a team robot's always is) before the whole
problem.  Long random plans wait most of their horizon (patrols at their period, windows
not open yet): wide random seeds 845 and 919 (K = 3109 and 2684, 8-16 % of the steps
moving) took about 15 and 45 s CPU in problem (22) over the whole horizon (919: three
plans, two of them 500 IPOPT iterations each), 0.9 and 1.5 s in pieces (on the first
plan); seeds 465 and 541 9.1 and 2.8 s, 0.5 and 1.4 s.  Below it (every mission in
``missions/``) the whole problem, as measured."""
SLOW_SAMPLE_SHARE = 0.5
"""Share of the time left that sampling a slowed-down plan may use: a slow cap can make a
feasible mission hard to sample, so that plan must leave time to go back to full speed."""
CorridorSpace = tuple["BaseGeometry | None", "BaseGeometry"]
""":func:`~stlctl.corridor.corridor_space`'s grown obstacles and shrunk workspace."""
FAIR_PEEK = 2
"""Untried strengthenings looked at ahead of the one planned, for its fair share of the time."""

R = TypeVar("R")  # the result type of a plug-in: Result, or a TeamResult


# ----------------------------------------------------------------------------- the policy


@dataclass(frozen=True)
class Outcome(Generic[R]):
    """How one plan's pass through sample -> ... -> check ended.

    ``ended`` is the stage it ended in (``"done"`` when the result is final: solved, stopped
    by ``--stop-after``, or out of time).
    """

    result: R
    ended: str
    reason: Reason = Reason.NONE
    message: str = ""


def retry_policy(ended: str, reason: Reason, speed: float) -> float | None:
    """The speed factor (of ``speed_margin * v_max``) for the next plan, or ``None`` to stop.

    - sampling failed at full speed, or ran out of time: stop (the planner's own budget,
      with backtracking, is spent);
    - sampling failed on a slowed-down plan: back to full speed;
    - IPOPT could not follow the plan: plan slower, leaving time to turn (decision 2);
    - a corridor without a safe cell, or a self-check failure: plan again at the same speed.
    """
    if ended == "sample":
        return 1.0 if speed < 1.0 and reason != Reason.TIME_LIMIT else None
    if ended == "optimise":
        return speed * SLOWER
    return speed


def candidate_share(untried: int) -> float:
    """Share of the time left that a strengthening gets with ``untried`` more known to follow
    (at most :data:`FAIR_PEEK`): an equal share with them, ``1 / (1 + untried)``; all of it for
    the last.  So no branch of a disjunction, tried first and failing slowly, takes the budget
    of the others: of three branches each gets a third of what is left when its turn comes,
    and the last what the others left."""
    return 1.0 / (1 + min(untried, FAIR_PEEK))


# ----------------------------------------------------------------------------- bookkeeping


@dataclass
class Run:
    """One solve's mutable bookkeeping (never shared with a returned result)."""

    seed: int
    deadline: Deadline
    stop_after: str | None
    say: Progress
    seconds: dict[str, float] = field(default_factory=lambda: {"parse": 0.0})
    sample_tries: list[int] = field(default_factory=list)
    tried: list[dict[str, Any]] = field(default_factory=list)  # strengthenings, in order
    backtracks: int = 0
    plans: int = 0

    @contextlib.contextmanager
    def stage(self, name: str) -> Iterator[None]:
        """Time the body as stage ``name`` (summed into ``seconds``) and tell its start and
        end: ``with run.stage("sample"): sres = sample(...)``."""
        self.say(StageStarted(name))
        t0 = time.perf_counter()
        try:
            yield
        finally:
            dt = time.perf_counter() - t0
            self.seconds[name] = self.seconds.get(name, 0.0) + dt
            self.say(StageFinished(name, dt))

    def attempts(self) -> dict[str, Any]:
        return {
            "plans": self.plans,
            "sample": list(self.sample_tries),
            "backtracks": self.backtracks,
        }

    def stops(self, stage: str) -> bool:
        return self.stop_after == stage

    def stopped(self, res: R, stage: str) -> R:
        return replace(
            res,
            status=Status.STOPPED,
            reason=Reason.STOPPED_EARLY,
            stopped_after=stage,
            message=f"stopped after stage '{stage}'",
        )

    def out_of_time(self, res: R, what: str) -> R:
        return replace(
            res,
            status=Status.UNSOLVED,
            reason=Reason.TIME_LIMIT,
            message=f"time limit of {self.deadline.limit:g} s {what}",
        )

    def failed(self, res: R, ended: str, reason: Reason, why: str) -> Outcome[R]:
        """A plan that ended in stage ``ended`` for ``reason`` (the policy may plan again)."""
        out = replace(res, status=Status.UNSOLVED, reason=reason, message=why)
        return Outcome(out, ended, reason, why)


@dataclass
class Leg:
    """One robot's way through the stages of one plan (a lone robot's ``robot`` is ``""``):
    its mission, decomposition, plan (eq. 21), corridor (Alg. 3) and rows of problem (22),
    and the refined trajectory held to the spec's horizon."""

    robot: str
    mission: Mission
    decomposition: Decomposition | None
    plan: GlobalPlan
    cspace: CorridorSpace
    corridor: Corridor | None = None
    pair_rows: PairConstraints | None = None
    t: np.ndarray | None = None
    states: np.ndarray | None = None
    controls: np.ndarray | None = None
    optimiser: dict[str, Any] = field(default_factory=dict)

    @property
    def who(self) -> str:
        """How a message names the robot: ``"robot 'r1': "``, nothing for a lone robot."""
        return f"robot '{self.robot}': " if self.robot else ""

    @property
    def of(self) -> str:
        return f" of robot '{self.robot}'" if self.robot else ""


class Steps(Protocol[R]):
    """What the stage loop asks of a mission kind at its fixed points (a plug-in).

    ``base`` is the result before any stage; ``begin`` the certificate check and the
    candidates to plan (or a final result); ``decompose`` readies one candidate (the result
    the loop stops at after ``decompose``); ``plan`` samples and stitches one plan into
    :class:`Leg` s; ``extra_rows`` and ``rows`` give each leg's rows of problem (22) and
    ``optimise`` solves it; ``with_legs`` folds the legs into the result; ``check`` judges
    it; ``after_plan``, ``unsolved`` and ``finish`` keep the kind's own bookkeeping.
    """

    K: int
    tau: float
    replans: int
    sample_rounds: int  # new rounds at full speed after a sampling failure, before the policy
    noun: str  # "trajectory" / "team trajectory", in the last message

    def base(self, run: Run) -> R: ...

    def begin(self, run: Run, base: R) -> R | Iterator[Any]: ...

    def decompose(self, run: Run, base: R, cand: Any) -> R: ...

    def plan(
        self, run: Run, res: R, speed: float, turn: bool, share: float
    ) -> Outcome[R] | tuple[R, list[Leg]]: ...

    def extra_rows(self, legs: list[Leg]) -> Mapping[str, PairConstraints]: ...

    def rows(self, leg: Leg, extra: Mapping[str, PairConstraints]) -> PairConstraints: ...

    def optimiser_info(self, leg: Leg, ores: OptimiseResult) -> dict[str, Any]: ...

    def optimise(self, problem: OptimiseProblem, deadline: Deadline) -> OptimiseResult: ...

    def with_legs(self, res: R, legs: list[Leg]) -> R: ...

    def check(self, run: Run, res: R, legs: list[Leg]) -> Verdict: ...

    def after_plan(self, run: Run, out: Outcome[R]) -> None: ...

    def unsolved(self, run: Run, res: R, deadline: Deadline) -> R: ...

    def finish(self, run: Run, res: R) -> R: ...


# ----------------------------------------------------------------------------- the loop


def run_solve(
    steps: Steps[R],
    *,
    seed: int,
    time_limit: float | None,
    stop_after: str | None,
    progress: Progress | None,
    clock: Clock,
) -> R:
    """:func:`stage_loop` under one deadline of ``time_limit`` s, with ``seconds`` filled in
    (every stage's and ``total``)."""
    if stop_after is not None and stop_after not in STAGES:
        raise ValueError(f"unknown stage {stop_after!r}")
    t0 = time.perf_counter()
    # Ctrl-C raises at once; should a C extension swallow it, the flag ends the deadline
    with catch_sigint(raise_at_once=True) as hit:
        run = Run(seed, Deadline.after(time_limit, clock, hit), stop_after, progress or ignore)
        res = stage_loop(run, steps)
    seconds = dict(run.seconds)
    seconds["total"] = time.perf_counter() - t0
    return steps.finish(run, replace(res, seconds=seconds))


def stage_loop(run: Run, steps: Steps[R]) -> R:
    """The certificate check on the original spec, then the candidates (strengthenings of
    the spec, design §3; a team's one assignment) in order, each decomposed and planned
    until one gives a trajectory that satisfies the *original* spec."""
    base = steps.base(run)
    if run.stops("parse"):
        return run.stopped(base, "parse")
    with run.stage("decompose"):
        begun = steps.begin(run, base)
    if not isinstance(begun, Iterator):
        return begun
    cands = begun
    with run.stage("decompose"):
        cand = next(cands, None)
    res = base
    deadline = run.deadline
    ahead: list[Any] = []  # untried candidates already pulled, in order
    more = True
    while cand is not None:
        while more and len(ahead) < FAIR_PEEK:
            with run.stage("decompose"):
                nxt = next(cands, None)
            if nxt is None:
                more = False
            else:
                ahead.append(nxt)
        run.deadline = deadline.share(candidate_share(len(ahead)))
        try:
            res = plan_candidate(run, steps, base, cand)
        finally:
            run.deadline = deadline
        entry = {**cand.to_dict(), "status": res.status.value, "reason": res.reason.value}
        run.tried.append({**entry, "message": res.message})
        if res.status != Status.UNSOLVED or deadline.expired():
            break
        cand = ahead.pop(0) if ahead else None
    if res.status == Status.UNSOLVED:
        res = steps.unsolved(run, res, deadline)
    return res


def plan_candidate(run: Run, steps: Steps[R], base: R, cand: Any) -> R:
    """Ready one candidate, then plans until one is verified or the policy gives up."""
    res = steps.decompose(run, base, cand)
    if res.status != Status.STOPPED:  # final: nothing of it can be planned
        return res
    if run.stops("decompose"):
        return run.stopped(res, "decompose")
    speed = 1.0
    last: Outcome[R] = Outcome(res, "none")
    sampled = 0
    for plans in range(1, steps.replans + 2 + steps.sample_rounds):
        run.plans = plans
        share = SLOW_SAMPLE_SHARE if speed < 1.0 else 1.0
        turn = TURN_TIME_ALWAYS or last.ended == "optimise"
        last = one_plan(run, steps, res, speed, turn, share)
        steps.after_plan(run, last)
        if last.ended == "done":
            return last.result
        res = last.result
        expired = run.deadline.expired()
        if last.ended == "sample" and sampled < steps.sample_rounds and not expired:
            sampled += 1  # other random plans of the robots before may leave room
            speed = 1.0
            continue
        nxt = retry_policy(last.ended, last.reason, speed)
        if nxt is None and last.ended == "sample" and speed < 1.0 and not expired:
            nxt = 1.0  # the slowed plan used up its share: back to full speed
        if last.ended == "sample" and nxt is None:
            return res
        if run.deadline.expired():
            return run.out_of_time(res, f"reached; last: {last.message}")
        if nxt is None:
            break
        speed = nxt
    return replace(
        res,
        status=Status.UNSOLVED,
        reason=last.reason,
        message=f"no verified {steps.noun} after {run.plans} plans; last: {last.message}",
    )


def one_plan(
    run: Run, steps: Steps[R], res: R, speed: float, turn: bool, share: float
) -> Outcome[R]:
    """sample -> stitch -> corridor -> optimise -> check for one plan, every robot's leg in
    each stage; sampling may use ``share`` of the time left."""
    planned = steps.plan(run, res, speed, turn, share)
    if isinstance(planned, Outcome):
        return planned
    res, legs = planned
    if run.stop_after in ("sample", "stitch"):
        return Outcome(run.stopped(res, run.stop_after), "done")

    with run.stage("corridor"):
        extra = steps.extra_rows(legs)
        for leg in legs:
            leg.corridor = build_corridor(leg.plan.positions, *leg.cspace)
            leg.pair_rows = steps.rows(leg, extra)
    for leg in legs:
        run.say(CorridorBuilt(leg.corridor.M, len(leg.pair_rows.rows_k), leg.robot))
    res = steps.with_legs(res, legs)
    if run.stops("corridor"):
        return Outcome(run.stopped(res, "corridor"), "done")
    for leg in legs:
        rows, corridor = leg.pair_rows, leg.corridor
        if rows.problems or corridor.unsafe_segments:
            why = (
                rows.problems[0].message
                if rows.problems
                else f"segment {corridor.unsafe_segments[0]} of the plan has no safe cell"
            )
            return run.failed(res, "corridor", Reason.PLANNER_BUDGET, leg.who + why)

    for leg in legs:
        problem = optimise_problem(leg)
        with catch_sigint(raise_at_once=True), run.stage("optimise"):
            ores = steps.optimise(problem, run.deadline)
        leg.optimiser = steps.optimiser_info(leg, ores)
        res = steps.with_legs(res, legs)
        if ores.reason == Reason.TIME_LIMIT:
            msg = f"reached in problem (22){leg.of}: {ores.message}"
            return Outcome(run.out_of_time(res, msg), "done", Reason.TIME_LIMIT)
        converged = ores.status == SolveStatus.CONVERGED
        run.say(Optimised(ores.solver, str(ores.status), ores.iterations, converged, leg.robot))
        if not ores.success:
            why = f"{leg.who}{ores.solver}: {ores.status}"
            why += f" ({ores.message})" if ores.message else ""
            return run.failed(res, "optimise", Reason.OPTIMISER_FAILED, why)
        # held to the spec's horizon (a strengthening's may be shorter)
        leg.t, leg.states, leg.controls = hold_to(ores.states, ores.controls, steps.K, steps.tau)
    res = steps.with_legs(res, legs)
    if run.stops("optimise"):
        return Outcome(run.stopped(res, "optimise"), "done")

    with run.stage("check"):
        chk = steps.check(run, res, legs)
    res = replace(steps.with_legs(res, legs), check=chk)  # a team's check may repair legs
    run.say(Checked(chk.robustness, chk.satisfied))
    if chk.satisfied:
        solved = replace(res, status=Status.SOLVED, reason=Reason.NONE, message="solved")
        return Outcome(replace(solved, stopped_after=run.stop_after), "done")
    why = "self-check failed: " + ("; ".join(chk.reasons) or "robustness < 0")
    return run.failed(res, "check", Reason.SELF_CHECK_FAILED, why)


def optimise_problem(leg: Leg) -> OptimiseProblem:
    """Problem (22) of one robot from the values it needs."""
    m = leg.mission
    robot = m.robot.dynamics  # the mission's robot model (stlctl.robots)
    assert leg.corridor is not None and leg.pair_rows is not None
    return OptimiseProblem.build(
        robot, m.tau, m.optimizer, leg.plan.positions, leg.corridor, leg.pair_rows,
        leg.plan.headings,
    )  # fmt: skip


def optimiser_info(ores: OptimiseResult) -> dict[str, Any]:
    """``report.json``'s ``optimiser`` for one run of problem (22)."""
    info: dict[str, Any] = {
        "solver": ores.solver,
        "status": str(ores.status),
        "return_status": ores.return_status,  # the solver's own word
        "iterations": ores.iterations,
        "cost": json_number(ores.cost, 9),
        "build_seconds": round(ores.build_seconds, 6),
        "solve_seconds": round(ores.solve_seconds, 6),
        "runs": ores.runs,
    }
    if ores.coarse:
        info["coarse"] = ores.coarse
    if ores.held_from is not None:
        info["held_from_step"] = ores.held_from
    if ores.runs > 1:
        info["history"] = list(ores.history)
    return info


# ----------------------------------------------------------------------------- a lone robot


class LazyGenerator:
    """``np.random.default_rng(seed)``, made on its first use: a plan whose every visit is a
    direct way draws nothing, and ``numpy.random`` (~20 ms of a whole process's imports) is
    then never imported.  The draws, when there are any, are the same: none came before."""

    def __init__(self, seed: int) -> None:
        self._seed = seed
        self._made: np.random.Generator | None = None

    def __getattr__(self, name: str) -> Any:
        if self._made is None:
            self._made = np.random.default_rng(self._seed)
        return getattr(self._made, name)


class RobotSteps:
    """The lone robot's plug-in: strengthenings of its spec as the candidates (each given
    its fair share of the time), Alg. 2 with a speed cap, eq. (21) retimed for the ``time``
    objective, the robust objective's pair rows, and :func:`~stlctl.check.self_check`."""

    sample_rounds = 0
    noun = "trajectory"

    def __init__(self, mission: Mission) -> None:
        self.mission = mission
        self.K, self.tau, self.replans = mission.K, mission.tau, mission.planner.replans
        self.space: PlanningSpace | None = None
        self.cspace: CorridorSpace | None = None
        self.rng: np.random.Generator | None = None

    def base(self, run: Run) -> Result:
        return Result(self.mission, Status.STOPPED, Reason.STOPPED_EARLY, "", run.seed)

    def begin(self, run: Run, base: Result) -> Result | Iterator[Strengthening]:
        """The certificate check, then the plannable strengthenings (or why there is none)."""
        mission = self.mission
        try:  # a disjunction's branches by travel time through the free space (planner.travel)
            prefer = TravelOrder(mission)
            cands = strengthenings(mission.formula, mission.tau, prefer)
        except Unschedulable as exc:
            return self._certified(run, base) or self._unschedulable(base, exc)
        proved = self._certified(run, base)
        if proved is not None:
            return proved
        plannable = self._plannable(run, cands)
        try:
            first = next(plannable, None)
        except Unschedulable as exc:
            return self._unschedulable(base, exc)
        if first is None:
            why = "; ".join(t["message"] for t in run.tried) or "no strengthening"
            return replace(
                base,
                status=Status.UNSOLVED,
                reason=Reason.UNSCHEDULABLE,
                message=f"no strengthening of the spec could be planned ({why})",
            )
        return self._following(first, plannable)

    @staticmethod
    def _following(first: Strengthening, rest: Iterator[Strengthening]) -> Iterator[Any]:
        yield first
        while True:
            try:
                nxt = next(rest, None)
            except Unschedulable:
                return
            if nxt is None:
                return
            yield nxt

    @staticmethod
    def _unschedulable(base: Result, exc: Unschedulable) -> Result:
        return replace(base, status=Status.UNSOLVED, reason=Reason.UNSCHEDULABLE,
                       message=exc.reason, failed_subtasks=exc.sources)  # fmt: skip

    def _certified(self, run: Run, base: Result) -> Result | None:
        """``infeasible`` with the certificate when :func:`~stlctl.planner.certify.certify`
        proves the original spec cannot be met, else ``None``."""
        cert = certify(self.mission)
        if cert is None:
            return None
        run.say(Certified(cert.message))
        return replace(
            base,
            status=Status.INFEASIBLE,
            reason=Reason.UNREACHABLE,
            message=f"{cert.subtask} cannot be met: {cert.message}",
            failed_subtasks=(cert.subtask,),
            certificate=cert,
        )

    def _plannable(self, run: Run, cands: Any) -> Iterator[Strengthening]:
        """The candidates whose ``requires`` regions are not empty (the others are noted)."""
        m = self.mission
        for cand in cands:
            geom = m.workspace.geom
            empty = [r for r in cand.requires if region_of(r, m.regions, geom).is_empty]
            if empty:
                run.tried.append(
                    {**cand.to_dict(), "status": "skipped",
                     "reason": Reason.UNSCHEDULABLE.value,
                     "message": f"needs {format_formula(empty[0])}, which is empty on this map"}
                )  # fmt: skip
                continue
            yield cand

    def decompose(self, run: Run, base: Result, cand: Strengthening) -> Result:
        """One strengthening decomposed (§3.1); the planning and corridor spaces."""
        mission = self.mission
        with run.stage("decompose"):
            decomp = decompose(cand.subtasks)
        if not run.stops("decompose"):
            check_steps(mission, decomp)
        what = "the spec" if cand.exact else cand.description
        run.say(Decomposed(what, len(decomp.local_tasks), decomp.K))
        res = replace(base, decomposition=decomp, strengthening=cand.to_dict())
        if run.stops("decompose"):
            return res
        with run.stage("sample"):
            self.space = planning_space(mission)
        clearance = mission.robot.radius + mission.optimizer.margin
        with run.stage("corridor"):
            self.cspace = corridor_space(
                mission.obstacles, mission.workspace.geom, clearance, mission.robot.radius
            )
        self.rng = LazyGenerator(run.seed)  # type: ignore[assignment]  # a Generator on use
        return res

    def plan(
        self, run: Run, res: Result, speed: float, turn: bool, share: float
    ) -> Outcome[Result] | tuple[Result, list[Leg]]:
        """Alg. 2 at ``speed`` times the cap, then eq. (21) (retimed for ``time``)."""
        mission = self.mission
        assert self.space is not None and self.cspace is not None and self.rng is not None
        assert res.decomposition is not None
        space = self.space.with_cap(self.space.v_cap * speed, turn_time=turn)

        def tell(i: int, n: int, attempt: int) -> None:
            run.say(Attempt(i, n, attempt))

        until = run.deadline if share >= 1.0 else run.deadline.share(share)
        with run.stage("sample"):
            sres = sample(space, res.decomposition, self.rng, deadline=until, progress=tell)
        run.sample_tries.append(sum(sres.attempts))
        run.backtracks += sres.backtracks
        if not sres.ok:
            failed = replace(res, failed_task=sres.failed_task,
                             failed_subtasks=sres.failed_subtasks)  # fmt: skip
            return run.failed(failed, "sample", sres.reason, sres.message)
        run.say(PlanSampled(len(sres.local)))
        start = np.asarray(mission.robot.start[:2], dtype=float)
        local = [(lr.points, lr.pairs) for lr in sres.local]
        with run.stage("stitch"):
            plan = stitch(start, mission.tau, local, plan_headings(sres, space.start[2]))
            if mission.optimizer.objective == "time":  # every pair as early as it may be
                plan = _retimed(mission, space, plan, res.decomposition)
        run.say(Stitched(plan.K + 1, len(plan.pairs)))
        res = replace(res, plan=plan, failed_task=None, failed_subtasks=())
        return res, [Leg("", mission, res.decomposition, plan, self.cspace)]

    def extra_rows(self, legs: list[Leg]) -> Mapping[str, PairConstraints]:
        return {}

    def rows(self, leg: Leg, extra: Mapping[str, PairConstraints]) -> PairConstraints:
        """``optimizer.margin``'s pair rows (22d), or the robust objective's, with the rows
        that keep clear of every moving obstacle of the mission, known or revealed
        (:mod:`stlctl.corridor.moving`; the same ones the self-check judges)."""
        m = leg.mission
        rows = pair_rows(m, leg.plan.pairs, leg.plan.positions)
        clearance = m.robot.radius + m.optimizer.margin
        moving = m.moving_obstacles
        return with_moving_rows(rows, leg.plan.positions, moving, m.tau, clearance, near=SOLVE_NEAR)

    def optimiser_info(self, leg: Leg, ores: OptimiseResult) -> dict[str, Any]:
        assert leg.pair_rows is not None
        return {**optimiser_info(ores), **objective_info(leg.mission, leg.plan, leg.pair_rows)}

    def optimise(self, problem: OptimiseProblem, deadline: Deadline) -> OptimiseResult:
        """Problem (22) over the whole horizon (:func:`stlctl.optimise.optimise`); from
        :data:`PIECES_MIN_K` steps on in pieces between the plan's long holds first
        (:func:`~stlctl.optimise.pieces.optimise_pieces`, each piece stopped once its cost
        settles; the whole problem when there are none or a piece fails)."""
        if problem.K >= PIECES_MIN_K:
            return optimise_pieces(problem, deadline, settle=True)
        return optimise(problem, deadline)

    def with_legs(self, res: Result, legs: list[Leg]) -> Result:
        """The leg's corridor and rows; its optimiser run and trajectory once it has them
        (until then an earlier plan's stay, as the report of the last one refined)."""
        (leg,) = legs
        res = replace(res, corridor=leg.corridor, pair_rows=leg.pair_rows)
        if leg.optimiser:
            res = replace(res, optimiser=leg.optimiser)
        if leg.states is not None:
            res = replace(res, t=leg.t, states=leg.states, controls=leg.controls)
        return res

    def check(self, run: Run, res: Result, legs: list[Leg]) -> CheckResult:
        assert res.t is not None and res.states is not None and res.controls is not None
        return self_check(self.mission, res.t, res.states, res.controls)

    def after_plan(self, run: Run, out: Outcome[Result]) -> None:
        return None

    def unsolved(self, run: Run, res: Result, deadline: Deadline) -> Result:
        """The ``unsolved`` verdict after the strengthenings tried: its reason and a message
        that says which strengthening failed how, never as if it were the mission's."""
        n = len(run.tried)
        planned = [t for t in run.tried if t.get("status") != "skipped"]
        last = planned[-1] if planned else {}
        exact = bool(last.get("exact")) and n == 1
        reason = res.reason
        if reason == Reason.UNREACHABLE:  # the planner's margins, not a proof: see certify
            reason = Reason.PLANNER_BUDGET
        if deadline.expired() and reason != Reason.TIME_LIMIT:
            reason = Reason.TIME_LIMIT
        elif not exact and reason != Reason.TIME_LIMIT:
            reason = Reason.UNSCHEDULABLE
        what = str(last.get("description") or "a strengthening")
        if exact:
            msg = f"no trajectory found for the spec as written: {res.message}"
        else:
            msg = (
                f"no trajectory found: none of {n} strengthening(s) of the spec planned (each "
                f"implies the spec; their failures are not the spec's); the last tried, {what}: "
                f"{res.message}"
            )
        return replace(res, reason=reason, message=msg)

    def finish(self, run: Run, res: Result) -> Result:
        attempts = run.attempts() if run.plans else res.attempts
        return replace(res, attempts=attempts, tried=tuple(run.tried))


def _retimed(
    mission: Mission, space: PlanningSpace, plan: GlobalPlan, decomp: Decomposition
) -> GlobalPlan:
    """The plan with every pair as early as its window allows (the ``time`` objective)."""
    cap = time_cap(space.v_cap, space.nominal_cap, space.v_max)
    return retime(plan, decomp.subtasks, tau=mission.tau, v_cap=cap,
                  omega_max=space.omega_max, heading=float(space.start[2]))  # fmt: skip


def as_mission(mission: Mission | str | Path | Mapping[str, Any]) -> Mission:
    """A :class:`Mission` from itself, a mission file's path or a mission mapping."""
    if isinstance(mission, Mission):
        return mission
    if isinstance(mission, str | Path):
        return load_mission_file(mission)
    return load_mission(mission)


def solve(
    mission: Mission | str | Path | Mapping[str, Any],
    *,
    seed: int | None = None,
    time_limit: float | None = None,
    stop_after: str | None = None,
    progress: Progress | None = None,
    clock: Clock = time.monotonic,
) -> Result:
    """The whole pipeline for one robot's mission (the Python API behind ``stlctl solve``):
    :func:`stage_loop` with :class:`RobotSteps`.

    ``mission`` is a :class:`Mission`, a mission file's path or a mission mapping;
    ``seed`` defaults to ``mission.planner.seed``; ``time_limit`` (s; ``0`` for none) to
    ``mission.planner.time_limit``; ``stop_after`` is one of :data:`STAGES`; ``progress``
    is called with every :class:`~stlctl.progress.Event`; ``clock`` is the monotonic clock
    the deadline is kept on (tests inject a fake one).
    """
    mission = as_mission(mission)
    return run_solve(
        RobotSteps(mission),
        seed=mission.planner.seed if seed is None else int(seed),
        time_limit=mission.planner.time_limit if time_limit is None else float(time_limit),
        stop_after=stop_after,
        progress=progress,
        clock=clock,
    )


__all__ = [
    "MAX_STEPS",
    "PIECES_MIN_K",
    "STAGES",
    "Event",
    "LazyGenerator",
    "Leg",
    "Outcome",
    "Result",
    "RobotSteps",
    "Run",
    "Steps",
    "check_steps",
    "retry_policy",
    "run_solve",
    "solve",
    "stage_loop",
    "versions",
]
