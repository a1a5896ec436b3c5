"""Runs the stages of DESIGN §3 with budgets, retries and timings -> one :class:`Result`.

parse (done when the mission loads) -> decompose (§3.1) -> sample (Algs. 1-2) -> stitch
(eq. 21) -> corridor (Alg. 3) -> optimise (problem 22) -> check (decision 7).  A failed
optimisation or self-check asks the sampler for a new plan, up to ``optimizer.retries`` times.
Search outcomes are statuses (``solved``, ``infeasible`` with a :class:`Reason`), never
exceptions; only bad input raises (a :class:`~stlctl.errors.StlctlError`).
"""

from __future__ import annotations

import contextlib
import platform
import signal
import threading
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from stlctl import __version__
from stlctl.decompose import Decomposition, decompose
from stlctl.errors import MissionError, Reason, Status
from stlctl.geometry import shrink_polygon
from stlctl.mission import Mission
from stlctl.stitch import GlobalPlan, stitch
from stlctl.stl.fragment import subtasks

STAGES = ("parse", "decompose", "sample", "stitch", "corridor", "optimise", "check")

Progress = Callable[[str, str], None]  # (stage, message)


@dataclass(frozen=True, eq=False)
class Result:
    """Everything one solve produced; arrays: ``t`` ``(K+1,)``, ``states`` ``(K+1, 3)``,
    ``controls`` ``(K, 2)``."""

    mission: Mission
    status: Status
    reason: Reason
    message: str
    seed: int
    decomposition: Decomposition | None = None
    plan: GlobalPlan | None = None
    corridor: Any = None  # stlctl.corridor.Corridor
    pair_rows: Any = None  # stlctl.corridor.PairConstraints
    t: np.ndarray | None = None
    states: np.ndarray | None = None
    controls: np.ndarray | None = None
    check: Any = None  # stlctl.check.CheckResult
    seconds: dict[str, float] = field(default_factory=dict)
    attempts: dict[str, Any] = field(default_factory=dict)
    failed_task: int | None = None
    failed_subtasks: tuple[str, ...] = ()
    stopped_after: str | None = None
    optimiser: dict[str, Any] = field(default_factory=dict)

    @property
    def solved(self) -> bool:
        return self.status == Status.SOLVED

    @property
    def path_length(self) -> float | None:
        xy = (
            self.states[:, :2]
            if self.states is not None
            else (self.plan.positions if self.plan is not None else None)
        )
        if xy is None:
            return None
        return float(np.hypot(*np.diff(xy, axis=0).T).sum())

    def report(self) -> dict[str, Any]:
        """``report.json`` (DESIGN §4)."""
        chk = self.check
        out: dict[str, Any] = {
            "format": "stlctl.report/1",
            "mission": self.mission.name,
            "status": self.status.value,
            "reason": self.reason.value,
            "message": self.message,
            "seed": self.seed,
            "stopped_after": self.stopped_after,
            "robustness": None if chk is None else _num(chk.robustness),
            "subtasks": []
            if chk is None
            else [{"subtask": s, "robustness": _num(r)} for s, r in chk.subtasks],
            "path_length": None if self.path_length is None else round(self.path_length, 6),
            "seconds": {k: round(v, 6) for k, v in self.seconds.items()},
            "attempts": self.attempts,
            "K": None if self.decomposition is None else self.decomposition.K,
            "tau": self.mission.tau,
            "failed_local_task": self.failed_task,
            "failed_subtasks": list(self.failed_subtasks),
            "optimiser": self.optimiser,
            "pairs_without_margin": (
                []
                if self.pair_rows is None
                else [int(self.pair_rows.k[i]) for i in self.pair_rows.relaxed]
            ),
            "versions": versions(),
        }
        if chk is not None:
            out["check"] = chk.to_dict()
        return out


def _num(x: float) -> float | str:
    x = float(x)
    if np.isfinite(x):
        return round(x, 9)
    return "inf" if x > 0 else "-inf"


def versions() -> dict[str, str]:
    import casadi

    return {
        "stlctl": __version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "shapely": shapely.__version__,
        "casadi": casadi.__version__,
    }


MAX_STEPS = 100_000
"""Largest K = horizon / tau that ``solve`` plans; beyond it memory and time explode."""

BUILD_SECONDS_PER_STEP = 2.0e-5  # building problem (22), coarse and fine: ~1e-5 s per step


@contextlib.contextmanager
def _ctrl_c_survives() -> Iterator[list[int]]:
    """Record SIGINT while IPOPT runs, so the caller re-raises when the list is not empty
    even if IPOPT swallowed the ``KeyboardInterrupt`` (``optimise`` itself stops IPOPT and
    raises it; this is the second line of defence)."""
    hit: list[int] = []
    try:
        old = signal.getsignal(signal.SIGINT)
    except ValueError:  # pragma: no cover - not the main thread
        old = None
    if (
        old is None
        or old is signal.SIG_IGN
        or threading.current_thread() is not (threading.main_thread())
    ):
        yield hit
        return

    def handler(signum: int, frame: Any) -> None:
        hit.append(signum)
        if callable(old) and old is not signal.default_int_handler:
            old(signum, frame)
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, handler)
    try:
        yield hit
    finally:
        signal.signal(signal.SIGINT, old)


def slower(space: Any, factor: float = 0.5) -> Any:
    """The same planning space with RRT edges limited to ``factor`` of the speed (decision 2)."""
    return replace(space, v_cap=space.v_cap * factor)


def solve(
    mission: Mission | str | Path | Mapping[str, Any],
    *,
    seed: int | None = None,
    time_limit: float | None = None,
    stop_after: str | None = None,
    progress: Progress | None = None,
) -> Result:
    """The whole pipeline for one mission (the Python API behind ``stlctl solve``).

    ``mission`` is a :class:`Mission`, a mission file's path or a mission mapping;
    ``seed`` defaults to ``mission.planner.seed``; ``time_limit`` (s) to
    ``mission.planner.time_limit``; ``stop_after`` is one of :data:`STAGES`.
    """
    if not isinstance(mission, Mission):
        from stlctl.mission import load_mission, load_mission_file

        if isinstance(mission, str | Path):
            mission = load_mission_file(mission)
        else:
            mission = load_mission(mission)
    from stlctl.check import check_trajectory
    from stlctl.corridor import build_corridor, pair_constraints
    from stlctl.optimise import OptimiseProblem, optimise
    from stlctl.sample import planning_space, sample

    if stop_after is not None and stop_after not in STAGES:
        raise ValueError(f"unknown stage {stop_after!r}")
    seed = mission.planner.seed if seed is None else int(seed)
    limit = mission.planner.time_limit if time_limit is None else float(time_limit)
    t_start = time.monotonic()
    deadline = t_start + limit
    say = progress or (lambda stage, msg: None)
    secs: dict[str, float] = {"parse": 0.0}
    rng = np.random.default_rng(seed)
    base = Result(mission, Status.STOPPED, Reason.STOPPED_EARLY, "", seed, seconds=secs)

    def tick(stage: str, t0: float) -> None:
        secs[stage] = secs.get(stage, 0.0) + time.perf_counter() - t0

    def out_of_time(res: Result, what: str) -> Result:
        return replace(
            res,
            status=Status.INFEASIBLE,
            reason=Reason.TIME_LIMIT,
            message=f"time limit of {limit:g} s {what}",
        )

    def stopped(res: Result, stage: str) -> Result:
        return replace(res, stopped_after=stage, message=f"stopped after stage '{stage}'")

    if stop_after == "parse":
        return stopped(base, "parse")

    t0 = time.perf_counter()
    decomp = decompose(subtasks(mission.formula, mission.tau))
    tick("decompose", t0)
    if decomp.K > MAX_STEPS and stop_after != "decompose":
        raise MissionError(
            f"the spec's horizon {decomp.horizon:g} s at tau = {mission.tau:g} s gives "
            f"K = {decomp.K} steps; solve plans at most {MAX_STEPS} (use a larger tau or "
            "shorter intervals)",
            path="spec",
            file=mission.source,
        )
    say("decompose", f"{len(decomp.local_tasks)} local tasks, K = {decomp.K}")
    res = replace(base, decomposition=decomp)
    if stop_after == "decompose":
        return stopped(res, "decompose")

    space = planning_space(mission)
    margin = mission.optimizer.margin
    corridor_obstacles = shapely.union_all(
        [o.outer(mission.robot.radius + margin) for o in mission.obstacles]
    )
    corridor_ws = shrink_polygon(mission.workspace.geom, margin)
    plans = 0
    tries_sample: list[int] = []
    last_reason, last_msg = Reason.NONE, ""
    opt_info: dict[str, Any] = {}
    last_failed: dict[str, Any] = {}  # the planner's failure named in last_msg, if the last one
    full_speed = space
    for plans in range(1, mission.optimizer.retries + 2):
        t0 = time.perf_counter()
        sres = sample(space, decomp, rng, deadline=deadline)
        tick("sample", t0)
        tries_sample.append(sum(sres.attempts))
        attempts = {"plans": plans, "sample": tries_sample, "backtracks": sres.backtracks}
        if not sres.ok and space is not full_speed and sres.reason != Reason.TIME_LIMIT:
            space = full_speed  # the slower plan did not fit the deadlines: back to full speed
            last_reason, last_msg = sres.reason, sres.message
            last_failed = {"failed_task": sres.failed_task, "failed_subtasks": sres.failed_subtasks}
            continue
        if not sres.ok:
            return replace(
                res,
                status=Status.INFEASIBLE,
                reason=sres.reason,
                message=sres.message,
                attempts=attempts,
                failed_task=sres.failed_task,
                failed_subtasks=sres.failed_subtasks,
            )
        last_failed = {}
        say("sample", f"local waypoints for {len(sres.local)} local tasks")
        t0 = time.perf_counter()
        plan = stitch(
            np.asarray(mission.robot.start[:2], dtype=float),
            mission.tau,
            [(lr.points, lr.pairs) for lr in sres.local],
        )
        tick("stitch", t0)
        say("stitch", f"{plan.K + 1} global waypoints, {len(plan.pairs)} satisfaction pairs")
        res = replace(res, plan=plan, attempts=attempts)
        if stop_after in ("sample", "stitch"):
            return stopped(res, stop_after)

        t0 = time.perf_counter()
        corridor = build_corridor(plan.positions, corridor_obstacles, corridor_ws)
        rows = pair_constraints(plan.pairs, plan.positions, mission.workspace.geom, margin)
        tick("corridor", t0)
        say("corridor", f"{corridor.M} cells, {len(rows.rows_k)} pair rows")
        res = replace(res, corridor=corridor, pair_rows=rows)
        if stop_after == "corridor":
            return stopped(res, "corridor")
        if rows.problems or corridor.unsafe_segments:
            last_reason = Reason.PLANNER_BUDGET
            last_msg = (
                rows.problems[0].message
                if rows.problems
                else f"segment {corridor.unsafe_segments[0]} of the plan has no safe cell"
            )
            continue

        remaining = deadline - time.monotonic() - BUILD_SECONDS_PER_STEP * plan.K
        if remaining <= 0.0:
            return out_of_time(res, f"too short to build and solve problem (22) with K = {plan.K}")
        t0 = time.perf_counter()
        problem = OptimiseProblem.for_mission(mission, plan.positions, corridor, rows)
        opts = dict(problem.ipopt_options)
        opts.setdefault("max_wall_time", max(0.05, remaining))
        problem = replace(problem, ipopt_options=opts)
        with _ctrl_c_survives() as hit:
            ores = optimise(problem)
        if hit:
            raise KeyboardInterrupt
        tick("optimise", t0)
        opt_info = {
            "return_status": ores.return_status,
            "iterations": ores.iterations,
            "cost": _num(ores.cost),
            "build_seconds": round(ores.build_seconds, 6),
            "solve_seconds": round(ores.solve_seconds, 6),
            "runs": ores.runs,
        }
        if ores.coarse:
            opt_info["coarse"] = ores.coarse
        if ores.runs > 1:
            opt_info["history"] = list(ores.history)
        say("optimise", f"IPOPT {ores.return_status} in {ores.iterations} iterations")
        res = replace(res, optimiser=opt_info)
        if not ores.success:
            # the unicycle could not follow the plan in time: plan slower, leaving time to turn
            space = slower(space)
            last_reason = Reason.OPTIMISER_FAILED
            last_msg = f"IPOPT: {ores.return_status}" + (
                f" ({ores.message})" if ores.message else ""
            )
            if time.monotonic() > deadline:
                return out_of_time(res, f"reached; last: {last_msg}")
            continue
        t = np.round(np.arange(plan.K + 1) * mission.tau, 12)
        res = replace(res, t=t, states=ores.states, controls=ores.controls)
        if stop_after == "optimise":
            return stopped(res, "optimise")

        t0 = time.perf_counter()
        chk = check_trajectory(mission, t, ores.states, ores.controls)
        tick("check", t0)
        res = replace(res, check=chk)
        say(
            "check",
            f"robustness {chk.robustness:+.4f}, "
            + ("satisfied" if chk.satisfied else "NOT satisfied"),
        )
        if chk.satisfied:
            secs["total"] = time.monotonic() - t_start
            return replace(
                res,
                status=Status.SOLVED,
                reason=Reason.NONE,
                message="solved",
                stopped_after=stop_after,
            )
        last_reason, last_msg = (
            Reason.SELF_CHECK_FAILED,
            "self-check failed: " + ("; ".join(chk.reasons) or "robustness < 0"),
        )
    secs["total"] = time.monotonic() - t_start
    return replace(
        res,
        status=Status.INFEASIBLE,
        reason=last_reason,
        message=f"no verified trajectory after {plans} plans; last: {last_msg}",
        **last_failed,
    )


__all__ = ["STAGES", "Result", "solve", "versions"]
