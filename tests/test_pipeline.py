"""The stage loop (stlctl/pipeline.py) with fake stages and a fake clock: the retry policy,
the deadline bookkeeping and ``seconds.total`` on every return path, without timing anything
and without IPOPT."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from stlctl.errors import MissionError, Reason, Status
from stlctl.mission import load_mission
from stlctl.optimise.pieces import holds, margin_steps
from stlctl.pipeline import STAGES, retry_policy, solve


def _mission(spec: str = "F[0,10] p1", **extra: Any) -> Any:
    data: dict[str, Any] = {
        "workspace": {"box": [0, 0, 10, 6]},
        "tau": 0.1,
        "robot": {"start": [0.5, 0.5, 0.0]},
        "regions": {"p1": {"box": [1, 4, 2, 5]}},
        "spec": spec,
    }
    data.update(extra)
    return load_mission(data)


@dataclass
class FakeClock:
    """A monotonic clock that only moves when told to, or by ``tick`` on every reading."""

    now: float = 0.0
    tick: float = 0.0

    def __call__(self) -> float:
        self.now += self.tick
        return self.now


@dataclass
class FakeOptimiser:
    """Stands in for ``stlctl.optimise.optimise``: fails (or succeeds with the warm start),
    may advance the clock, and records what it was asked."""

    clock: FakeClock
    succeed: bool = False
    advance: float = 0.0
    calls: list[dict[str, Any]] = field(default_factory=list)

    def __call__(self, problem: Any, deadline: Any = None, **kw: Any) -> Any:
        from stlctl.optimise import OptimiseResult, SolveStatus, simulate, warm_start

        left = None if deadline is None or deadline.unlimited else deadline.remaining()
        self.calls.append({"left": left, "K": problem.K})
        self.clock.now += self.advance
        X, U = warm_start(problem)
        X = simulate(problem.start, U, problem.tau)
        return OptimiseResult(
            success=self.succeed,
            return_status="Solve_Succeeded" if self.succeed else "Infeasible_Problem_Detected",
            states=X,
            controls=U,
            cost=0.0,
            iterations=1,
            seconds=0.0,
            status=SolveStatus.CONVERGED if self.succeed else SolveStatus.INFEASIBLE,
        )


@pytest.fixture
def clock() -> FakeClock:
    return FakeClock()


def _fake(monkeypatch: pytest.MonkeyPatch, opt: FakeOptimiser) -> None:
    import stlctl.pipeline

    monkeypatch.setattr(stlctl.pipeline, "optimise", opt)  # the loop's optimise stage
    monkeypatch.setattr(stlctl.pipeline, "optimise_pieces", opt)  # from PIECES_MIN_K steps


# ----------------------------------------------------------------------------- the policy


def test_retry_policy() -> None:
    assert retry_policy("sample", Reason.PLANNER_BUDGET, 1.0) is None
    assert retry_policy("sample", Reason.PLANNER_BUDGET, 0.5) == 1.0  # back to full speed
    assert retry_policy("sample", Reason.TIME_LIMIT, 0.5) is None
    assert retry_policy("optimise", Reason.OPTIMISER_FAILED, 1.0) == 0.8
    assert retry_policy("optimise", Reason.OPTIMISER_FAILED, 0.5) == 0.4
    assert retry_policy("corridor", Reason.PLANNER_BUDGET, 0.5) == 0.5
    assert retry_policy("check", Reason.SELF_CHECK_FAILED, 1.0) == 1.0


def test_failing_optimiser_replans_slower_then_gives_up(
    monkeypatch: pytest.MonkeyPatch, clock: FakeClock
) -> None:
    opt = FakeOptimiser(clock)
    _fake(monkeypatch, opt)
    caps: list[float] = []
    import stlctl.planner

    real = stlctl.planner.sample

    def spy(space: Any, *a: Any, **kw: Any) -> Any:
        caps.append(space.v_cap)
        return real(space, *a, **kw)

    monkeypatch.setattr(stlctl.pipeline, "sample", spy)
    m = _mission(planner={"replans": 2})
    res = solve(m, clock=clock, time_limit=10)
    assert res.status == Status.UNSOLVED and res.reason == Reason.OPTIMISER_FAILED
    assert res.attempts["plans"] == 3 and len(opt.calls) == 3
    assert caps == pytest.approx([caps[0], caps[0] * 0.8, caps[0] * 0.64])
    assert "after 3 plans" in res.message and "ipopt: infeasible" in res.message
    assert res.seconds["total"] >= 0 and "optimise" in res.seconds


def test_a_successful_fake_is_still_self_checked(
    monkeypatch: pytest.MonkeyPatch, clock: FakeClock
) -> None:
    """A 'successful' optimiser whose trajectory breaks the spec is not reported solved."""
    opt = FakeOptimiser(clock, succeed=True)
    _fake(monkeypatch, opt)
    res = solve(_mission(planner={"replans": 1}), clock=clock, time_limit=10)
    if res.status == Status.SOLVED:  # the warm start happened to satisfy the spec
        assert res.check.satisfied
    else:
        assert res.reason == Reason.SELF_CHECK_FAILED and len(opt.calls) == 2


# ----------------------------------------------------------------------------- the deadline


def test_the_deadline_passing_during_optimise_ends_the_solve(
    monkeypatch: pytest.MonkeyPatch, clock: FakeClock
) -> None:
    opt = FakeOptimiser(clock, advance=100.0)
    _fake(monkeypatch, opt)
    res = solve(_mission(planner={"replans": 5}), clock=clock, time_limit=10)
    assert res.reason == Reason.TIME_LIMIT and res.status == Status.UNSOLVED
    assert len(opt.calls) == 1  # no plan is started after the deadline
    assert "time limit of 10 s" in res.message and res.seconds["total"] >= 0


def test_ipopt_gets_what_is_left_of_the_deadline(
    monkeypatch: pytest.MonkeyPatch, clock: FakeClock
) -> None:
    """K = 10000 and a 1 s limit: IPOPT's wall-time option is what the deadline leaves after
    the sampler (each clock reading costs 1 ms here) and the build reserve."""
    clock.tick = 1e-4
    opt = FakeOptimiser(clock)
    _fake(monkeypatch, opt)
    res = solve(_mission("F[0,1000] p1", planner={"replans": 0}), clock=clock, time_limit=1.0)
    assert res.status == Status.UNSOLVED
    if res.reason == Reason.TIME_LIMIT and not opt.calls:
        return  # the sampler used the whole budget: no IPOPT run may start
    (call,) = opt.calls
    assert call["K"] == 10000
    assert 0.0 < call["left"] < 1.0


def test_no_time_left_for_problem_22_is_a_time_limit(
    monkeypatch: pytest.MonkeyPatch, clock: FakeClock
) -> None:
    """The real optimiser, handed a deadline with less left than building (22) costs."""
    import stlctl.planner

    real = stlctl.planner.sample

    def slow(*a: Any, **kw: Any) -> Any:
        out = real(*a, **kw)
        clock.now += 0.999  # the plan arrives with almost nothing left
        return out

    monkeypatch.setattr(stlctl.pipeline, "sample", slow)
    res = solve(_mission("F[0,100] p1"), clock=clock, time_limit=1.0)
    assert res.reason == Reason.TIME_LIMIT and res.states is None
    assert "no time to build and solve problem (22)" in res.message
    assert res.plan is not None and res.seconds["total"] >= 0


def test_an_expired_deadline_before_sampling(clock: FakeClock) -> None:
    clock.tick = 10.0  # every reading jumps past a 1 s limit
    res = solve(_mission(), clock=clock, time_limit=1.0)
    assert res.status == Status.UNSOLVED and res.reason == Reason.TIME_LIMIT
    assert res.failed_task == 1 and res.failed_subtasks == ("F[0,10] p1",)
    assert res.seconds["total"] >= 0


def test_time_limit_zero_means_no_limit(monkeypatch: pytest.MonkeyPatch, clock: FakeClock) -> None:
    clock.tick = 1e6  # any finite limit would have passed at once
    opt = FakeOptimiser(clock)
    _fake(monkeypatch, opt)
    res = solve(_mission(planner={"replans": 0}), clock=clock, time_limit=0)
    assert res.reason == Reason.OPTIMISER_FAILED  # it ran to the end of the plan
    assert opt.calls and opt.calls[0]["left"] is None


def test_planner_time_limit_zero_in_the_mission_means_no_limit(
    monkeypatch: pytest.MonkeyPatch, clock: FakeClock
) -> None:
    """issue 20, part 5: ``planner.time_limit: 0`` is accepted and means what
    ``--time-limit 0`` means, on the mission path (no ``time_limit`` argument)."""
    m = _mission(planner={"replans": 0, "time_limit": 0})
    assert m.planner.time_limit == 0
    clock.tick = 1e6
    opt = FakeOptimiser(clock)
    _fake(monkeypatch, opt)
    res = solve(m, clock=clock)
    assert res.reason == Reason.OPTIMISER_FAILED
    assert opt.calls and opt.calls[0]["left"] is None
    with pytest.raises(MissionError, match=r"planner\.time_limit.*>= 0"):
        _mission(planner={"time_limit": -1})


# ----------------------------------------------------------------------------- every path


@pytest.mark.parametrize("stage", STAGES)
def test_stop_after_each_stage_sets_total(stage: str) -> None:
    res = solve(_mission(), stop_after=stage, time_limit=20)
    assert res.stopped_after == stage
    assert res.seconds["total"] >= 0
    assert res.status in (Status.STOPPED, Status.SOLVED)


def test_planner_failure_sets_total_and_names_the_task(monkeypatch: pytest.MonkeyPatch) -> None:
    import stlctl.planner.local as local

    # the trees alone (the direct way, planner/direct.py, needs no tree and plans this one)
    monkeypatch.setattr(local, "direct_way", lambda *a, **k: (None, False))
    res = solve(_mission(planner={"tree_budget": 1, "attempts": 1, "backtracks": 0}))
    assert res.status == Status.UNSOLVED and res.reason == Reason.PLANNER_BUDGET
    assert res.failed_task == 1 and res.failed_subtasks == ("F[0,10] p1",)
    assert res.seconds["total"] >= 0 and res.attempts["plans"] == 1


def test_results_do_not_share_their_seconds() -> None:
    a = solve(_mission(), stop_after="decompose")
    b = solve(_mission(), stop_after="decompose")
    assert a.seconds is not b.seconds
    assert np.isfinite(a.seconds["total"])


# ----------------------------------------------------------------------------- one loop


def test_one_robot_and_a_team_run_the_same_loop(monkeypatch: pytest.MonkeyPatch) -> None:
    """A lone robot is a team of one: ``solve`` and ``solve_team`` both go through
    :func:`stlctl.pipeline.stage_loop` and its :func:`~stlctl.pipeline.one_plan`, each with
    its own plug-in (issue 21)."""
    import stlctl.pipeline as pipeline
    from stlctl.team.steps import solve_team

    loops: list[str] = []
    plans: list[str] = []
    real_loop, real_plan = pipeline.stage_loop, pipeline.one_plan

    def loop_spy(run: Any, steps: Any) -> Any:
        loops.append(type(steps).__name__)
        return real_loop(run, steps)

    def plan_spy(run: Any, steps: Any, *a: Any) -> Any:
        plans.append(type(steps).__name__)
        return real_plan(run, steps, *a)

    monkeypatch.setattr(pipeline, "stage_loop", loop_spy)
    monkeypatch.setattr(pipeline, "one_plan", plan_spy)
    lone = solve(_mission(), seed=0, time_limit=30)
    team_file = Path(__file__).resolve().parents[1] / "missions" / "teams" / "door-swap.yaml"
    team = solve_team(team_file, seed=0, time_limit=60)
    assert lone.status == Status.SOLVED and team.status == Status.SOLVED
    assert loops == ["RobotSteps", "TeamSteps"]
    assert plans[0] == "RobotSteps" and plans[-1] == "TeamSteps"
    assert set(plans) == {"RobotSteps", "TeamSteps"}


def test_progress_events_are_values() -> None:
    """``progress`` gets typed, frozen events: each stage's start and end (with its seconds
    summed in ``Result.seconds``), the decomposition, the optimiser's run and the verdict."""
    import dataclasses

    from stlctl import progress as ev

    seen: list[ev.Event] = []
    res = solve(_mission(), seed=0, time_limit=30, progress=seen.append)
    assert res.status == Status.SOLVED
    kinds = [type(e) for e in seen]
    for kind in (ev.Decomposed, ev.PlanSampled, ev.Stitched, ev.CorridorBuilt, ev.Optimised):
        assert kind in kinds
    verdict = [e for e in seen if isinstance(e, ev.Checked)][-1]
    assert verdict.satisfied and verdict.robustness == pytest.approx(res.check.robustness)
    opt = next(e for e in seen if isinstance(e, ev.Optimised))
    assert opt.converged and opt.iterations == res.optimiser["iterations"]
    with pytest.raises(dataclasses.FrozenInstanceError):
        opt.iterations = 0  # type: ignore[misc]
    started = [e.name for e in seen if isinstance(e, ev.StageStarted)]
    finished = [e for e in seen if isinstance(e, ev.StageFinished)]
    assert [e.name for e in finished] == started
    for stage in ("decompose", "sample", "stitch", "corridor", "optimise", "check"):
        total = sum(e.seconds for e in finished if e.name == stage)
        assert total == pytest.approx(res.seconds[stage])


def test_long_horizons_are_optimised_in_pieces_first(monkeypatch: pytest.MonkeyPatch) -> None:
    """From PIECES_MIN_K steps one robot's problem (22) goes to optimise_pieces (the plan's
    long waits cut out; the whole problem only when a piece fails), below it to optimise;
    either answer is self-checked."""
    import stlctl.pipeline

    calls: list[tuple[str, int]] = []
    real_pieces, real_whole = stlctl.pipeline.optimise_pieces, stlctl.pipeline.optimise

    def pieces(problem: Any, deadline: Any = None, **kw: Any) -> Any:
        assert kw == {"settle": True}
        calls.append(("pieces", problem.K))
        return real_pieces(problem, deadline, **kw)

    def whole(problem: Any, deadline: Any = None) -> Any:
        calls.append(("whole", problem.K))
        return real_whole(problem, deadline)

    monkeypatch.setattr(stlctl.pipeline, "optimise_pieces", pieces)
    monkeypatch.setattr(stlctl.pipeline, "optimise", whole)
    regions = {"p1": {"box": [1, 4, 2, 5]}, "p2": {"box": [7, 1, 8, 2]}}
    m = _mission("F[0,10] p1 & F[40,45] p2 & F[60,70] p1", regions=regions)
    monkeypatch.setattr(stlctl.pipeline, "PIECES_MIN_K", m.K)
    res = solve(m, time_limit=60)
    assert res.status == Status.SOLVED and res.check is not None and res.check.satisfied
    assert calls and all(c == ("pieces", m.K) for c in calls)
    assert res.optimiser["runs"] >= 2  # pieces: cut at the wait in p2 for its window
    assert res.plan is not None and res.controls is not None
    W = res.plan.positions[:, -2:]
    (a, b), *_ = holds(W, margin_steps(m.robot.dynamics, m.tau))
    assert np.all(res.controls[a:b] == 0.0)  # held still there
    calls.clear()
    monkeypatch.setattr(stlctl.pipeline, "PIECES_MIN_K", m.K + 1)
    res = solve(m, time_limit=60)
    assert res.status == Status.SOLVED and calls and all(c == ("whole", m.K) for c in calls)


def test_the_lazy_generator_draws_what_default_rng_draws_once_used() -> None:
    from stlctl.pipeline import LazyGenerator

    lazy = LazyGenerator(7)
    assert lazy._made is None  # nothing made (numpy.random not needed) until a draw
    want = np.random.default_rng(7)
    assert lazy.random() == want.random()
    assert int(lazy.integers(3, 90)) == int(want.integers(3, 90))
    assert np.array_equal(lazy.uniform(-1, 1, 5), want.uniform(-1, 1, 5))
