"""A team's plug-in of the one stage loop (:mod:`stlctl.pipeline`; docs/design.md "Teams").

The loop runs a team as it runs a lone robot; :class:`TeamSteps` adds what only a team has:

1. :func:`~stlctl.team.assign.assign` splits the team spec into per-robot formulas,
   allocations and joint tasks (with a common time), after :func:`certify_team`.
2. :func:`~stlctl.team.priority.plan_team` plans the robots one at a time; ``plan_one`` runs
   the one-robot planner (strengthening, decomposition §3.1, Algs. 1-2, eq. 21) on the
   robot's formula with the earlier robots' timed plans as moving discs
   (:class:`~stlctl.planner.space.MovingDisc`, radius ``r_i + r_j + separation`` plus
   :data:`PLAN_MARGIN`).  Every robot plans over the team's horizon: its last local task
   is stretched to the team's K, so its final stay is checked against the others too.
3. The separating rows (:func:`~stlctl.team.separation.team_rows`) from the plans join each
   robot's satisfaction-pair rows in its problem (22), lazily: first only at the steps where
   two plans come within :data:`FIRST_NEAR` of the required distance; then, while the refined
   trajectories of some pairs come near (:func:`~stlctl.team.separation.conflicts`), those
   pairs get lines at those steps (and :data:`REPAIR_WINDOW` around) and only their robots
   are solved again (:meth:`TeamSteps.check`).  Each robot keeps to its side of every line,
   so a pair with lines stays apart at and between samples there.
4. :func:`~stlctl.team.check.check_team` judges the whole team (every pair, every step: the
   verdict never rests on the lines), and the result is a
   :class:`~stlctl.team.result.TeamResult` with one :class:`RobotOutcome` per robot.
"""

from __future__ import annotations

import math
import time
from collections.abc import Collection, Iterator, Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from stlctl import pipeline
from stlctl.corridor import PairConstraints, corridor_space, pair_constraints
from stlctl.corridor.moving import with_moving_rows
from stlctl.deadline import Clock, Deadline
from stlctl.decompose import Decomposition, decompose
from stlctl.errors import Reason, Status
from stlctl.geometry import segment_approach
from stlctl.hold import hold_to
from stlctl.horizon import check_steps
from stlctl.interrupt import catch_sigint
from stlctl.mission import Mission
from stlctl.optimise import OptimiseProblem, OptimiseResult
from stlctl.optimise.pieces import optimise_pieces, optimise_window
from stlctl.optimise.rows import unique
from stlctl.optimise.status import SolveStatus
from stlctl.pipeline import CorridorSpace, Leg, Outcome, Run, optimise_problem, optimiser_info
from stlctl.planner import planning_space, sample
from stlctl.planner.certify import Certificate, certify_formula, mission_geometry
from stlctl.planner.geodesic import DistanceField, goal_field
from stlctl.planner.plan import plan_headings
from stlctl.planner.space import MovingDisc, PlanningSpace
from stlctl.progress import Decomposed, Progress, RobotSampling, TeamPlanned
from stlctl.stitch import GlobalPlan, stitch
from stlctl.stl.fragment import Kind
from stlctl.stl.schedule import Unschedulable
from stlctl.stl.strengthen import strengthenings
from stlctl.team.assign import Assignment, assign
from stlctl.team.atoms import split_atom
from stlctl.team.check import TeamCheckResult, check_team
from stlctl.team.mission import TeamMission, is_team_file, is_team_mapping, load_any
from stlctl.team.priority import RobotPlan, TimedDisc, plan_team
from stlctl.team.result import RobotOutcome, TeamResult
from stlctl.team.separation import conflicts, rows_for, separating_lines, stack, team_rows

PLAN_MARGIN = 0.15
"""Extra distance (m) the planner keeps from other robots' plans beyond the required one,
room for the separating lines (their endpoint projections lose up to a step's motion)."""

BEHIND_ATTEMPTS = 3
"""Alg. 2 attempts per local task for a robot planned behind others (the one-robot default
is larger): a failure there is cheaper to answer with a new round of plans."""

START_HOLD = 3.0
"""Seconds each robot's start is kept free for it by the robots planned before it (a start
reservation, :func:`~stlctl.team.priority.plan_team`), time to get away from it."""

WAIT_BAND = 0.8
"""Metres next to its next goal within which a team robot waits for the goal's window (the
planner's ``stage``, :func:`~stlctl.planner.reserve.staging_region`), rather than inside it."""

BEHIND_BACKTRACKS = 1
"""Backtracks (Alg. 1) for a robot planned behind others: a robot failing behind many others
fails fast (each backtrack re-runs a local task's attempts), and the priority raising of
:func:`~stlctl.team.priority.plan_team` plans it first in the next round."""

FIRST_NEAR = 0.4
"""Extra distance (m) beyond the required one within which two plans get separating lines
before the first refinement (:func:`~stlctl.team.separation.team_rows`); the steps where
the refined trajectories then come near get theirs in a repair (:meth:`TeamSteps.check`)."""

REPAIR_ROUNDS = 4
"""Repairs of one plan's refinement: lines for the pairs that came near, those robots
re-solved, the team checked again (lazy separating rows)."""

REPAIR_NEAR = 0.1
"""Extra distance (m) beyond the required one under which refined trajectories count as a
conflict to repair (a little room, so that a repaired pair does not end on the bound)."""

REPAIR_WINDOW = 20
"""Steps either side of a conflicting step that get lines too (the robot's motion there
is what the line changes)."""

FIX_NEAR = 0.15
"""Extra distance (m) beyond the required one within which a robot solved again against the
others' fixed refined trajectories (:meth:`TeamSteps.fixed_rows`) gets lines against them."""

FIX_WINDOW = 10
"""Steps either side of such a near step that get lines against the fixed trajectory too."""

FIX_SPAN = 3.0
"""Seconds either side of the steps that got lines against fixed trajectories within which a
repaired robot's trajectory is solved again (:func:`~stlctl.optimise.pieces.optimise_window`,
the rest kept), before its whole problem (22) is."""

FIX_SHARE = 0.5
"""Longest window (share of the horizon) solved again so; a longer one is the whole problem."""

REPAIR_PAD = 0.005
"""Distance (m) a line against a fixed trajectory keeps beyond the required one on each side
(the re-simulated states may differ from the solver's by its tolerances)."""

SAMPLE_ROUNDS = 8
"""New rounds of prioritised planning (fresh random plans for every robot) after the
planner failed, while time is left."""


@dataclass(frozen=True, eq=False)
class _Prepared:
    mission: Mission
    decomposition: Decomposition | None
    space: PlanningSpace
    cspace: CorridorSpace


@dataclass(frozen=True, eq=False)
class _Allocation:
    """The team's one candidate: the assignment (``tried`` lists it like a strengthening)."""

    assignment: Assignment

    def to_dict(self) -> dict[str, Any]:
        return {"assignment": self.assignment.to_dict()}


def _stay(start: np.ndarray, tau: float, K: int) -> GlobalPlan:
    """The plan (eq. 21) of a robot with nothing to do: its start at every step."""
    t = np.round(np.arange(K + 1) * tau, 12)
    return GlobalPlan(np.c_[t, np.tile(start, (K + 1, 1))], ())


def _field_at(field_: DistanceField, p: np.ndarray) -> float:
    """The field's distance (m) at the free cell nearest ``p`` (within two cells; ``inf``
    when none is reached)."""
    j = round((float(p[0]) - field_.x0) / field_.h)
    i = round((float(p[1]) - field_.y0) / field_.h)
    win = field_.dist[max(0, i - 2) : max(0, i + 3), max(0, j - 2) : max(0, j + 3)]
    return float(win.min()) if win.size else math.inf


def _stretch(decomp: Decomposition, K: int) -> Decomposition:
    """The decomposition with its last local task ending at step ``K`` (the team's horizon):
    the robot then holds there, checked against the others' plans."""
    if decomp.K >= K:
        return decomp
    last = decomp.local_tasks[-1]
    tasks = (*decomp.local_tasks[:-1], replace(last, interval=(last.interval[0], K)))
    return replace(decomp, breakpoints=(*decomp.breakpoints[:-1], K), local_tasks=tasks)


class TeamSteps:
    """The team's plug-in of :func:`stlctl.pipeline.stage_loop` (see the module doc)."""

    sample_rounds = SAMPLE_ROUNDS
    noun = "team trajectory"

    def __init__(self, team: TeamMission) -> None:
        self.team = team
        self.K, self.tau, self.replans = team.K, team.tau, team.planner.replans
        self.radii = {r: rb.radius for r, rb in team.robots.items()}
        self.prepared: dict[tuple[str, str], _Prepared | str] = {}
        self.rng = np.random.default_rng(0)
        self.speed = 1.0
        self.calls = 0
        self.fails: dict[str, str] = {}
        self.formulas: dict[str, str] = {}
        self.rounds: list[dict[str, Any]] = []
        self.decomposed: TeamResult | None = None
        self.run: Run | None = None
        self.order: tuple[str, ...] = ()

    # -- before the plans

    def base(self, run: Run) -> TeamResult:
        self.run = run
        self.rng = np.random.default_rng(run.seed)
        return TeamResult(self.team, Status.STOPPED, Reason.STOPPED_EARLY, "", run.seed)

    def begin(self, run: Run, base: TeamResult) -> TeamResult | Iterator[_Allocation]:
        """The assignment, and ``infeasible`` when :func:`certify_team` proves the spec
        cannot be met."""
        assignment = assign(self.team)
        cert = certify_team(self.team)
        if cert is not None:
            return replace(base, status=Status.INFEASIBLE, reason=Reason.UNREACHABLE,
                           message=f"{cert.subtask} cannot be met: {cert.message}",
                           assignment=assignment, certificate=cert)  # fmt: skip
        return iter([_Allocation(assignment)])

    def decompose(self, run: Run, base: TeamResult, cand: _Allocation) -> TeamResult:
        """Each robot's assigned spec decomposed (and its spaces), or why one cannot be."""
        assignment = cand.assignment
        formulas = assignment.formulas()
        outcomes: dict[str, RobotOutcome] = {}
        for r, spec in formulas.items():
            prep = self._prepare(run, r, spec)
            if isinstance(prep, str):
                return replace(base, status=Status.UNSOLVED, reason=Reason.UNSCHEDULABLE,
                               message=f"no strengthening of the assigned spec planned: {prep}",
                               assignment=assignment)  # fmt: skip
            outcomes[r] = RobotOutcome(r, spec, prep.mission, prep.decomposition)
        run.say(Decomposed("the team", 0, self.team.K, robots=len(self.team.robots)))
        self.decomposed = replace(base, assignment=assignment, robots=outcomes)
        return self.decomposed

    def _prepare(self, run: Run, robot: str, spec: str) -> _Prepared | str:
        """Robot mission, the first plannable strengthening's decomposition, the spaces
        (cached per robot and spec); a string saying why when there is none."""
        key = (robot, spec)
        if key in self.prepared:
            return self.prepared[key]
        team = self.team
        mission = team.robot_mission(robot, spec)
        clearance = mission.robot.radius + mission.optimizer.margin
        out: _Prepared | str
        if spec == "true":  # nothing to do: the robot stays at its start (kept clear below)
            with run.stage("sample"):
                space = planning_space(mission, steps=team.K + 1)
            with run.stage("corridor"):
                cspace = corridor_space(
                    mission.obstacles, mission.workspace.geom, clearance, mission.robot.radius
                )
            out = _Prepared(mission, None, space, cspace)
            self.prepared[key] = out
            return out
        try:
            cand = next(iter(strengthenings(mission.formula, team.tau)), None)
        except Unschedulable as exc:
            cand, why = None, exc.reason
        else:
            why = "no strengthening of its spec is in the planning fragment"
        if cand is None:
            out = f"robot '{robot}': {why}"
        else:
            with run.stage("decompose"):
                decomp = _stretch(decompose(cand.subtasks), team.K)
            check_steps(mission, decomp)
            with run.stage("sample"):
                space = planning_space(mission, steps=team.K + 1)
            with run.stage("corridor"):
                cspace = corridor_space(
                    mission.obstacles, mission.workspace.geom, clearance, mission.robot.radius
                )
            out = _Prepared(mission, decomp, space, cspace)
        self.prepared[key] = out
        return out

    # -- one plan

    def plan(
        self, run: Run, res: TeamResult, speed: float, turn: bool, share: float
    ) -> Outcome[TeamResult] | tuple[TeamResult, list[Leg]]:
        """Prioritised planning of the whole team at ``speed`` times each robot's cap; each
        round starts from the decomposed team (nothing of an earlier round's is kept)."""
        assert self.decomposed is not None
        res = self.decomposed
        assert res.assignment is not None
        self.speed = speed
        self.fails.clear()
        starts = {r: np.asarray(rb.start[:2], dtype=float) for r, rb in self.team.robots.items()}
        tp = plan_team(res.assignment, self.plan_one, self.radii, self.team.separation,
                       order=self.slack_order(run, res.assignment), max_calls=40,
                       starts=starts, hold_start=round(START_HOLD / self.tau))  # fmt: skip
        if tp.status != Status.SOLVED:
            why = "; ".join(self.fails.values()) or tp.message
            if run.deadline.expired():
                out = run.out_of_time(res, f"reached while planning: {why}")
                return Outcome(out, "done", Reason.TIME_LIMIT)
            msg = f"{tp.message} ({why})" if why != tp.message else why
            msg = (
                "no team plan found for the sub-tasks assigned (one way of meeting the team "
                f"spec; its failure is not the spec's): {msg}"
            )
            return run.failed(res, "sample", tp.reason, msg)
        self.formulas = tp.assignment.formulas()
        legs = []
        for r in self.team.names:
            prep, plan = tp.plans[r].payload
            legs.append(Leg(r, prep.mission, prep.decomposition, plan, prep.cspace))
        self.order = tuple(tp.order)
        res = replace(res, assignment=tp.assignment, order=tp.order)
        res = self.with_legs(res, legs)
        run.say(TeamPlanned(tuple(tp.order)))
        return res, legs

    def slack_order(self, run: Run, assignment: Assignment) -> tuple[str, ...]:
        """The planning order: the *tight* robots first, least slack first, then the others in
        team order.  A robot's slack is the least, over the reach sub-tasks (``F``) of its
        first local task, of the deadline less its travel time from its start at the
        planning speed (the goal's octile distance field through the free space,
        :func:`~stlctl.planner.geodesic.goal_field`, shared by all robots); it is tight when
        the slack is under that travel time (it needs more than half its window to drive).
        A tight robot is planned before the others fill its way (Sun et al.'s wall-1: r4,
        farthest from the gap); among robots with room to spare the order hardly matters and
        the team's is kept (corridor-3, the mastl-gcbf teams)."""
        key: dict[str, tuple[int, float]] = {}
        for i, (r, spec) in enumerate(assignment.formulas().items()):
            key[r] = (1, float(i))
            prep = self._prepare(run, r, spec)
            if isinstance(prep, str) or prep.decomposition is None:
                continue
            space, start = prep.space, np.asarray(prep.mission.robot.start[:2], dtype=float)
            v = space.v_cap * self.speed
            for st in prep.decomposition.local_tasks[0].subtasks:
                if st.kind != Kind.F or v <= 0:
                    continue
                region = space.plan_region(st.phi)
                goal = region.sampler.geom if region.sampler is not None else region.shrunk
                field_ = goal_field(space.free, goal)
                travel = (_field_at(field_, start) if field_ is not None else math.inf) / v
                slack = st.I[1] * self.tau - travel
                if slack < travel and (0, slack) < key[r]:
                    key[r] = (0, slack)
        return tuple(sorted(key, key=lambda r: key[r]))

    def plan_one(self, robot: str, spec: str, avoid: tuple[TimedDisc, ...]) -> RobotPlan | None:
        """The one-robot planner (Algs. 1-2, eq. 21) for ``robot`` among moving discs
        (``plan_team``'s callback)."""
        run = self.run
        assert run is not None
        self.calls += 1
        prep = self._prepare(run, robot, spec)
        if isinstance(prep, str):
            self.fails[robot] = prep
            return None
        space = prep.space.with_cap(prep.space.v_cap * self.speed).with_others(
            [*prep.space.others, *(MovingDisc(d.positions, d.radius + PLAN_MARGIN) for d in avoid)]
        )  # the mission's moving obstacles, then the robots planned before
        space = replace(space, stage=WAIT_BAND)
        start = np.asarray(prep.mission.robot.start[:2], dtype=float)
        if prep.decomposition is None:  # nothing to do: stay, if the others let it
            if not space.clear_of_others(start, 0, start, self.team.K):
                self.fails[robot] = f"robot '{robot}' (nothing to do) is in another's way"
                return None
            plan = _stay(start, self.team.tau, self.team.K)
            return RobotPlan(plan.positions, payload=(prep, plan))
        if avoid:  # behind others: give up sooner, a new round re-plans those before too
            space = replace(space, attempts=min(space.attempts, BEHIND_ATTEMPTS),
                            backtracks=min(space.backtracks, BEHIND_BACKTRACKS))  # fmt: skip
        run.say(RobotSampling(robot, sum(not d.reserved for d in avoid)))
        with run.stage("sample"):
            sres = sample(space, prep.decomposition, self.rng, deadline=run.deadline)
        if not sres.ok:
            self.fails[robot] = f"robot '{robot}': {sres.message}"
            return None
        local = [(lr.points, lr.pairs) for lr in sres.local]
        with run.stage("stitch"):
            plan = stitch(start, self.team.tau, local, plan_headings(sres, space.start[2]))
        return RobotPlan(plan.positions, payload=(prep, plan))

    def extra_rows(self, legs: list[Leg]) -> Mapping[str, PairConstraints]:
        """The first separating rows of every robot: where two plans come within
        :data:`FIRST_NEAR` of the required distance (the rest lazily, :meth:`check`)."""
        plans = {leg.robot: leg.plan.positions for leg in legs}
        return team_rows(plans, self.radii, self.team.separation, near=FIRST_NEAR)

    def rows(self, leg: Leg, extra: Mapping[str, PairConstraints]) -> PairConstraints:
        """The robot's satisfaction-pair rows (22d) with its separating rows."""
        m = leg.mission
        rows = pair_constraints(leg.plan.pairs, leg.plan.positions, m.workspace.geom,
                                m.optimizer.margin)  # fmt: skip
        both = replace(stack([rows, extra[leg.robot]]), problems=rows.problems)
        clearance = m.robot.radius + m.optimizer.margin  # and every moving obstacle's
        return with_moving_rows(both, leg.plan.positions, m.moving_obstacles, m.tau,
                                clearance)  # fmt: skip

    def optimiser_info(self, leg: Leg, ores: OptimiseResult) -> dict[str, Any]:
        return optimiser_info(ores)

    def optimise(
        self, problem: OptimiseProblem, deadline: Deadline, *, whole: bool = True
    ) -> OptimiseResult:
        """Problem (22) of one robot in pieces between its plan's long holds
        (:func:`~stlctl.optimise.pieces.optimise_pieces`; the whole problem when there are
        none, or, with ``whole``, when the pieces fail)."""
        return optimise_pieces(problem, deadline, whole=whole)

    def with_legs(self, res: TeamResult, legs: list[Leg]) -> TeamResult:
        robots = {leg.robot: self._outcome(leg) for leg in legs}
        t = res.t
        if all(leg.states is not None for leg in legs):
            t = np.round(np.arange(self.team.K + 1) * self.team.tau, 12)
        return replace(res, robots=robots, t=t)

    def _outcome(self, leg: Leg) -> RobotOutcome:
        return RobotOutcome(
            leg.robot, self.formulas[leg.robot], leg.mission, leg.decomposition, leg.plan,
            leg.corridor, leg.pair_rows, leg.states, leg.controls, leg.optimiser,
        )  # fmt: skip

    def check(self, run: Run, res: TeamResult, legs: list[Leg]) -> TeamCheckResult:
        """The team judged (:func:`check_team`); while it fails and refined trajectories of
        some pairs come too near, one robot of each such pair is solved again with the
        others held fixed (:meth:`_repair_fixed`); when that finds nothing to do, both robots
        of the pairs that come near get lines from their plans (:meth:`_add_lines`) and are
        solved again.  Up to :data:`REPAIR_ROUNDS`; the legs are updated in place, the verdict
        is always the full check's."""
        chk = self._judge(res)
        lined: dict[tuple[str, str], set[int]] = {}
        base = {leg.robot: leg.pair_rows for leg in legs}
        failed: set[str] = set()
        before = run.seconds.get("optimise", 0.0)
        for _ in range(REPAIR_ROUNDS):
            if chk.satisfied or run.deadline.expired():
                break
            if not self._repair_fixed(run, legs, base, failed):
                touched = self._add_lines(legs, lined)
                if not touched or not self._resolve(run, legs, touched):
                    break
                base = {leg.robot: leg.pair_rows for leg in legs}
            chk = self._judge(self.with_legs(res, legs))
        # the repairs' solves count as "optimise" only, not also as the enclosing "check"
        run.seconds["check"] = run.seconds.get("check", 0.0) - (
            run.seconds.get("optimise", 0.0) - before
        )
        return chk

    def repair_choice(
        self, found: Mapping[tuple[str, str], np.ndarray], failed: Collection[str] = ()
    ) -> list[str]:
        """The robots to solve again for the conflicting pairs ``found``: of each pair the
        one planned later (:attr:`order`), so that one solve per pair at most repairs it,
        or the earlier one when the later one's repair failed already (``failed``; a pair
        whose two robots both failed gets none), in the planning order."""
        rank = {r: i for i, r in enumerate(self.order or self.team.names)}
        pick: set[str] = set()
        for pair in found:
            later = sorted(pair, key=lambda r: rank.get(r, -1), reverse=True)
            pick.update([r for r in later if r not in failed][:1])
        return sorted(pick, key=lambda r: rank.get(r, -1))

    def fixed_rows(
        self, robot: str, legs: list[Leg], base: Mapping[str, PairConstraints | None]
    ) -> PairConstraints:
        """``robot``'s rows for a solve against the others' refined trajectories held fixed:
        its rows of the first solve (``base``) and a separating line against each other
        robot at every step its refined trajectory comes within :data:`FIX_NEAR` of theirs
        (and :data:`FIX_WINDOW` around), each line on the other's bound plus
        :data:`REPAIR_PAD` (the other does not move: all the slack is ``robot``'s)."""
        by = {leg.robot: leg for leg in legs}
        own = by[robot].states
        rows0 = base[robot]
        assert own is not None and rows0 is not None
        parts = [rows0]
        for o, leg in by.items():
            if o == robot or leg.states is None:
                continue
            need = self.team.required_distance(robot, o)
            near = np.flatnonzero(
                segment_approach(own[:, :2], leg.states[:, :2])[0] < need + FIX_NEAR
            )
            if not len(near):
                continue
            ks = (near[:, None] + np.arange(-FIX_WINDOW, FIX_WINDOW + 1)[None]).reshape(-1)
            ks = unique(ks[(ks >= 0) & (ks < len(own) - 1)])
            lines = separating_lines(own[:, :2], leg.states[:, :2], self.radii[robot],
                                     self.radii[o], self.team.separation + 2 * REPAIR_PAD,
                                     share_a=1.0, names=(robot, o), steps=ks)  # fmt: skip
            parts.append(rows_for(lines, robot))
        return replace(stack(parts), problems=rows0.problems)

    def _repair_fixed(
        self,
        run: Run,
        legs: list[Leg],
        base: Mapping[str, PairConstraints | None],
        failed: set[str] | None = None,
    ) -> bool:
        """One round of repair with the others fixed: the robots of :meth:`repair_choice`
        for the pairs whose refined trajectories come closer than required, each solved
        again in turn with :meth:`fixed_rows` against the others' current trajectories,
        warm-started from its own (a robot whose solve fails keeps its trajectory and joins
        ``failed``: it is not tried so again, the other robot of its pair is); False when
        there was nothing to repair so or no solve succeeded.  A piece that fails ends the
        solve (no whole problem (22) after it: Sequence-16 seed 0, 4 of 4 such whole
        problems failed too, ~2 s each)."""
        failed = set() if failed is None else failed
        paths = {leg.robot: leg.states for leg in legs if leg.states is not None}
        found = conflicts(paths, self.team.required_distance)
        if not found:
            return False
        by = {leg.robot: leg for leg in legs}
        fixed_any = False
        for r in self.repair_choice(found, failed):
            leg = by[r]
            kept = leg.pair_rows
            leg.pair_rows = self.fixed_rows(r, legs, base)
            hit = unique(np.concatenate([ks for pair, ks in found.items() if r in pair]))
            with catch_sigint(raise_at_once=True), run.stage("optimise"):
                ores = self._fixed_solve(leg, base[r], hit, run.deadline)
            if not ores.success:
                leg.pair_rows = kept
                failed.add(r)
                continue
            fixed_any = True
            leg.optimiser = self.optimiser_info(leg, ores)
            leg.t, leg.states, leg.controls = hold_to(ores.states, ores.controls, self.K, self.tau)
        return fixed_any

    def _fixed_solve(
        self, leg: Leg, rows0: PairConstraints | None, hit: np.ndarray, deadline: Deadline
    ) -> OptimiseResult:
        """A repaired robot's problem (22) with lines against the others' fixed trajectories
        (``leg.pair_rows``; ``rows0`` its rows before them, ``hit`` the steps where it is in
        conflict): first only the window of :data:`FIX_SPAN` around ``hit``, with the lines
        of the window's steps, its trajectory kept outside
        (:func:`~stlctl.optimise.pieces.optimise_window`; ``leg.pair_rows`` then holds only
        those lines); when that fails (but IPOPT found the window infeasible: the whole
        problem was then too, Cover-8 seed 2 and Sequence-8 seed 5, 3 of 3 robots), the whole
        problem in pieces, warm-started from its trajectory (Sequence-8 seeds 3-5: 46-70 IPOPT
        iterations over its pieces, ~0.45 s CPU, against 11-21 in a window, ~0.07 s).
        Outside the window the trajectory is the one that kept clear there before."""
        rows, X, U = leg.pair_rows, leg.states, leg.controls
        K = leg.plan.K
        span = round(FIX_SPAN / self.tau)
        lo, hi = int(hit.min()) - span, int(hit.max()) + 1 + span
        lo, hi = max(lo, 0), min(hi, K)
        usable = rows is not None and rows0 is not None and X is not None and U is not None
        ipopt = getattr(leg.mission.optimizer, "solver", "ipopt") == "ipopt"
        if usable and ipopt and hi - lo <= FIX_SHARE * K:
            assert rows is not None and rows0 is not None
            n0 = len(rows0.rows_k)
            k = np.asarray(rows.rows_k)
            keep = np.r_[np.ones(n0, dtype=bool), (k[n0:] >= lo) & (k[n0:] <= hi)]
            leg.pair_rows = replace(rows, rows_k=k[keep], rows_A=np.asarray(rows.rows_A)[keep],
                                    rows_b=np.asarray(rows.rows_b)[keep],
                                    rows_pair=np.asarray(rows.rows_pair)[keep])  # fmt: skip
            ores = optimise_window(resolve_problem(leg), X, U, lo, hi, deadline)
            if ores.success or ores.status in (SolveStatus.TIME_LIMIT, SolveStatus.INFEASIBLE):
                return ores  # infeasible: so was the whole problem, 3 of 3 times measured
            leg.pair_rows = rows
        return self.optimise(resolve_problem(leg), deadline, whole=False)

    def _judge(self, res: TeamResult) -> TeamCheckResult:
        assert res.t is not None and res.states is not None and res.controls is not None
        return check_team(self.team, res.t, res.states, res.controls)

    def _add_lines(self, legs: list[Leg], lined: dict[tuple[str, str], set[int]]) -> set[str]:
        """Separating rows for the conflicts of the refined trajectories at the steps that
        have none yet, added to both robots' rows; the robots that got some.  Only pairs
        that come closer than required get lines (at the steps within :data:`REPAIR_NEAR`
        of it, and the window): after repairs with the others fixed many pairs end within
        that room of their bound (:data:`REPAIR_PAD`), and lines for all of them re-solved
        every robot (Sequence-16 seed 0: 16 re-solves for 3 robots in conflict)."""
        by = {leg.robot: leg for leg in legs}
        paths = {leg.robot: leg.states for leg in legs if leg.states is not None}
        hit = conflicts(paths, self.team.required_distance)
        found = conflicts(paths, self.team.required_distance, REPAIR_NEAR, REPAIR_WINDOW)
        add: dict[str, list[PairConstraints]] = {}
        for (a, b), ks in found.items():
            if (a, b) not in hit:
                continue
            pa, pb = by[a].plan.positions, by[b].plan.positions
            need = self.team.required_distance(a, b)
            first = set(np.flatnonzero(segment_approach(pa, pb)[0] < need + FIRST_NEAR).tolist())
            done = lined.setdefault((a, b), first)
            new = np.array(sorted(set(ks.tolist()) - done), dtype=int)
            if not len(new):
                continue
            done.update(new.tolist())
            lines = separating_lines(pa, pb, self.radii[a], self.radii[b],
                                     self.team.separation, names=(a, b), steps=new)  # fmt: skip
            add.setdefault(a, []).append(rows_for(lines, a))
            add.setdefault(b, []).append(rows_for(lines, b))
        for r, parts in add.items():
            rows = by[r].pair_rows
            assert rows is not None
            by[r].pair_rows = replace(stack([rows, *parts]), problems=rows.problems)
        return set(add)

    def _resolve(self, run: Run, legs: list[Leg], robots: set[str]) -> bool:
        """Problem (22) solved again for ``robots`` (their legs updated); False when one
        fails (its leg keeps the last result; the check then says what is wrong)."""
        for leg in legs:
            if leg.robot not in robots:
                continue
            with catch_sigint(raise_at_once=True), run.stage("optimise"):
                ores = self.optimise(optimise_problem(leg), run.deadline)
            if not ores.success:
                return False
            leg.optimiser = self.optimiser_info(leg, ores)
            leg.t, leg.states, leg.controls = hold_to(ores.states, ores.controls, self.K, self.tau)
        return True

    # -- bookkeeping

    def after_plan(self, run: Run, out: Outcome[TeamResult]) -> None:
        self.rounds.append(
            {"ended": out.ended, "reason": out.reason.value, "planner_calls": self.calls}
        )

    def unsolved(self, run: Run, res: TeamResult, deadline: Deadline) -> TeamResult:
        return res

    def finish(self, run: Run, res: TeamResult) -> TeamResult:
        return replace(res, attempts={"rounds": list(self.rounds)}) if self.rounds else res


def resolve_problem(leg: Leg) -> OptimiseProblem:
    """Problem (22) of a leg solved before, warm-started from its refined positions rather
    than from its plan Γ (only the warm start changes; a model with planned headings, a car,
    keeps Γ's)."""
    problem = optimise_problem(leg)
    if leg.states is None or problem.headings is not None:
        return problem
    return replace(problem, waypoints=np.asarray(leg.states, dtype=float)[: problem.K + 1, :2])


def certify_team(team: TeamMission) -> Certificate | None:
    """A :class:`~stlctl.planner.certify.Certificate` that the original team spec cannot be
    met, else ``None``: what the team formula requires of one robot alone, or of some robot
    of a cross-robot disjunction (an allocation), no robot can meet."""

    def locate(atom: str) -> Any:
        robot, region = split_atom(atom)
        if robot is None or robot not in team.robots or region not in team.regions:
            return None
        return robot, team.regions[region]

    robots = {name: mission_geometry(team, rb) for name, rb in team.robots.items()}
    return certify_formula(team.formula, robots, locate)


def solve_team(
    team: TeamMission | str | Path | Mapping[str, Any],
    *,
    seed: int | None = None,
    time_limit: float | None = None,
    stop_after: str | None = None,
    progress: Progress | None = None,
    clock: Clock = time.monotonic,
) -> TeamResult:
    """A team mission through the one stage loop with :class:`TeamSteps` (the Python API
    behind ``stlctl solve`` for ``robots:``).  Statuses as for one robot; bad input raises
    a StlctlError."""
    if not isinstance(team, TeamMission):
        loaded = load_any(team)
        if not isinstance(loaded, TeamMission):
            raise TypeError("solve_team needs a team mission (robots:)")
        team = loaded
    return pipeline.run_solve(
        TeamSteps(team),
        seed=team.planner.seed if seed is None else int(seed),
        time_limit=team.planner.time_limit if time_limit is None else float(time_limit),
        stop_after=stop_after,
        progress=progress,
        clock=clock,
    )


def solve_any(mission: Any, **kw: Any) -> Any:
    """``stlctl.solve``: :func:`solve_team` for a team mission (``robots:``), else the
    one-robot :func:`stlctl.pipeline.solve`; both run the same stage loop."""
    if isinstance(mission, TeamMission):
        return solve_team(mission, **kw)
    if isinstance(mission, Mapping) and is_team_mapping(mission):
        return solve_team(mission, **kw)
    if isinstance(mission, str | Path) and Path(mission).is_file() and is_team_file(mission):
        return solve_team(mission, **kw)
    return pipeline.solve(mission, **kw)


__all__ = [
    "PLAN_MARGIN",
    "RobotOutcome",
    "TeamResult",
    "TeamSteps",
    "certify_team",
    "solve_any",
    "solve_team",
]
