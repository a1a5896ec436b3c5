"""Every return path of :func:`stlctl.optimise.optimise`, each forced deterministically.

IPOPT runs are replaced where a path needs an outcome IPOPT would only give by chance (a time
out, an infeasible coarse grid): ``stlctl.optimise.ipopt.run_ipopt`` is patched, and
the time budget is a :class:`~stlctl.deadline.Deadline` on a fake clock.  Ctrl-C is a real
SIGINT, raised from inside an oracle evaluation of the run under test.  Every failed path must
return an :class:`OptimiseResult` in the fine problem's shapes with a status and a reason.
"""

from __future__ import annotations

import dataclasses
import math
import signal
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from shapely.geometry import box

import stlctl.optimise.driver as driver
import stlctl.optimise.ipopt as ipopt
from stlctl.deadline import Deadline
from stlctl.errors import Reason
from stlctl.geometry import Shape
from stlctl.optimise import (
    BUILD_SECONDS_PER_STEP,
    IpoptRun,
    OptimiseProblem,
    OptimiseResult,
    SolveStatus,
    optimise,
)
from stlctl.optimise.oracle import NLPOracle
from stlctl.stitch import SatisfactionPair
from stlctl.stl.ast import Atom

from .test_optimise import MARGIN, assert_valid, polyline, problem

K_FINE = 300
K_COARSE = 30
TIME_UP = "Maximum_WallTime_Exceeded"  # IPOPT's word for a spent budget (its adapter maps it)


def _detour(K: int = K_FINE) -> OptimiseProblem:
    ws = box(0, 0, 6, 4)
    grown = Shape.make_box(2.5, 0, 3.5, 2.5).outer(MARGIN)
    P = polyline([(0.5, 0.5), (1.5, 3.2), (4.5, 3.2), (4.5, 1.0)], K)
    via = box(*(P[K // 2] - 0.3), *(P[K // 2] + 0.3))
    pairs = [SatisfactionPair(K // 2, Atom("via"), via)]
    pairs.append(SatisfactionPair(K, Atom("goal"), box(4.0, 0.5, 5.0, 1.5)))
    return problem(P, grown, ws, pairs, start_heading=math.pi / 2, tau=0.04)


@pytest.fixture(scope="module")
def detour() -> OptimiseProblem:
    return _detour()


@pytest.fixture
def coarse_on(monkeypatch: pytest.MonkeyPatch) -> None:
    """The coarse-to-fine start from 100 steps on (the detour has 300), on every 10th step
    (the detour's 4 m/s would cut the stride to 9: 1.5 m of travel)."""
    monkeypatch.setattr("stlctl.optimise.ipopt.COARSE_MIN_K", 100)
    monkeypatch.setattr("stlctl.optimise.coarse.COARSE_STEP_M", 1e9)


class FakeClock:
    """A monotonic clock that only moves when told to."""

    def __init__(self) -> None:
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now


Call = tuple[int, str, dict[str, Any]]  # (steps, run name, overrides)
Outcome = Callable[[IpoptRun, tuple[np.ndarray, np.ndarray]], IpoptRun | None]


def run_name(prob: OptimiseProblem, kw: dict[str, Any]) -> str:
    """``coarse`` (the coarse grid), ``fine`` (from the coarse solution) or ``plan`` (Γ)."""
    if prob.K in (K_COARSE, K_FINE // 5):
        return "coarse"
    return "fine" if kw.get("start") == "coarse" else "plan"


def script(monkeypatch: pytest.MonkeyPatch, **outcomes: Outcome) -> list[Call]:
    """Patch the IPOPT run: the run named ``coarse`` (the coarse grid), ``fine`` (from the
    coarse solution) or ``plan`` (from Γ) gives ``outcomes[name](real run, warm start)``;
    the outcome may ignore the real run (then given as None, and IPOPT is not run at all).
    Returns the calls made, in order."""
    real = ipopt.run_ipopt
    calls: list[Call] = []

    def run(prob: OptimiseProblem, split: Any, X0: np.ndarray, U0: np.ndarray, **kw: Any):
        name = run_name(prob, kw)
        calls.append((prob.K, name, dict(kw.get("overrides") or {})))
        fake = outcomes.get(name)
        if fake is None:
            return real(prob, split, X0, U0, **kw)
        needs_real = getattr(fake, "needs_real", False)
        r = real(prob, split, X0, U0, **kw) if needs_real else None
        out = fake(r, (X0, U0))  # type: ignore[arg-type]
        assert out is not None
        return out

    monkeypatch.setattr(ipopt, "run_ipopt", run)
    return calls


def status(name: str, iterations: int = 3) -> Outcome:
    """An IPOPT run that ends at once with ``name``, at its warm start."""
    return lambda _real, start: IpoptRun(name, iterations, *start)


def after_real(change: Callable[[IpoptRun], IpoptRun]) -> Outcome:
    """The real run, then ``change``d."""

    def out(real: IpoptRun, start: Any) -> IpoptRun:
        return change(real)

    out.needs_real = True  # type: ignore[attr-defined]
    return out


def assert_failed(res: OptimiseResult, prob: OptimiseProblem, status_: str, reason: Reason):
    """A failed result: a status, a reason, a message, and the fine problem's shapes."""
    assert not res.success and res.return_status == status_
    assert res.reason == reason and res.message
    assert (res.status == SolveStatus.TIME_LIMIT) == (reason == Reason.TIME_LIMIT)
    assert res.states.shape == (prob.K + 1, 3) and res.controls.shape == (prob.K, 2)
    assert np.isfinite(res.cost) and res.seconds >= 0.0


# --------------------------------------------------------------------- without a coarse start
def test_no_steps_is_the_start_itself() -> None:
    P = np.array([[1.0, 1.0]])
    prob = problem(P, None, box(0, 0, 2, 2))
    res = optimise(prob)
    assert res.success and res.runs == 0 and res.iterations == 0
    assert res.states.shape == (1, 3) and res.controls.shape == (0, 2)


def test_plain_success_below_the_coarse_threshold(detour: OptimiseProblem) -> None:
    res = optimise(detour)
    assert_valid(res, detour)
    assert res.runs == 1 and res.coarse == {} and res.reason == Reason.NONE
    assert [h["start"] for h in res.history] == ["plan"]


def test_plan_run_times_out(monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem) -> None:
    calls = script(monkeypatch, plan=status(TIME_UP))
    res = optimise(detour)
    assert_failed(res, detour, TIME_UP, Reason.TIME_LIMIT)
    assert [c[1] for c in calls] == ["plan"] and "IPOPT ended with" in res.message


def test_plan_run_that_breaks_a_constraint_is_refused(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    def off(r: IpoptRun) -> IpoptRun:  # converged, but off the corridor
        return dataclasses.replace(r, states=r.states + np.array([5.0, 5.0, 0.0]))

    script(monkeypatch, plan=after_real(off))
    res = optimise(detour)
    assert_failed(res, detour, "Solve_Succeeded", Reason.OPTIMISER_FAILED)
    assert "a constraint is off by" in res.message


def test_an_exception_inside_ipopt_is_a_status(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    class Raising:
        def __call__(self, **kw: Any) -> Any:
            raise RuntimeError("the solver broke")

    real_build = ipopt.build_solver

    def build(*args: Any, **kw: Any) -> Any:
        return dataclasses.replace(real_build(*args, **kw), nlpsol=Raising())

    monkeypatch.setattr(ipopt, "build_solver", build)
    res = optimise(detour)
    assert_failed(res, detour, "Exception", Reason.OPTIMISER_FAILED)
    assert "the solver broke" in res.message


def test_no_time_to_build_returns_before_ipopt(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    calls = script(monkeypatch, plan=status("Solve_Succeeded"))
    clock = FakeClock()
    deadline = Deadline.after(0.5 * BUILD_SECONDS_PER_STEP * detour.K, clock)
    res = optimise(detour, deadline)
    assert_failed(res, detour, "", Reason.TIME_LIMIT)  # no run: no solver's word
    assert calls == [] and res.runs == 0 and "no time" in res.message


def test_the_deadline_sets_ipopt_s_wall_time(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    calls = script(monkeypatch, plan=status(TIME_UP))
    clock = FakeClock()
    optimise(detour, Deadline.after(10.0, clock))
    reserve = BUILD_SECONDS_PER_STEP * detour.K
    assert calls[0][2]["ipopt.max_wall_time"] == pytest.approx(10.0 - reserve)
    # a max_wall_time of the mission's own still holds when it is the earlier end
    short = dataclasses.replace(detour, ipopt_options={"max_wall_time": 2.0})
    optimise(short, Deadline.after(10.0, clock))
    assert calls[1][2]["ipopt.max_wall_time"] == pytest.approx(2.0)
    optimise(short)  # the old way, without a Deadline
    assert calls[2][2]["ipopt.max_wall_time"] == pytest.approx(2.0, abs=0.5)


# --------------------------------------------------------------------- the coarse-to-fine start
@pytest.mark.usefixtures("coarse_on")
def test_plain_success_above_the_coarse_threshold(detour: OptimiseProblem) -> None:
    res = optimise(detour)
    assert_valid(res, detour)
    assert res.runs == 2 and [h["start"] for h in res.history] == ["plan", "coarse"]
    assert res.coarse["steps"] == K_COARSE and res.coarse["status"] == "Solve_Succeeded"
    assert res.coarse["iterations"] > 0
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr("stlctl.optimise.ipopt.COARSE_MIN_K", 10**9)
        direct = optimise(detour)
    assert_valid(direct, detour)
    assert direct.runs == 1
    assert res.cost <= 1.05 * direct.cost  # the same kind of optimum, not a worse one


@pytest.mark.usefixtures("coarse_on")
@pytest.mark.parametrize(
    "coarse_status", ["Maximum_Iterations_Exceeded", "Infeasible_Problem_Detected"]
)
def test_a_failed_coarse_run_falls_back_to_the_plan(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem, coarse_status: str
) -> None:
    calls = script(monkeypatch, coarse=status(coarse_status))
    res = optimise(detour)
    assert_valid(res, detour)
    assert [(k, n) for k, n, _ in calls] == [(K_COARSE, "coarse"), (K_FINE, "plan")]
    assert res.runs == 2
    assert res.coarse == {"steps": K_COARSE, "status": coarse_status, "iterations": 3}
    # from Γ, not from the failed coarse run; told to expect infeasibility when it said so
    expect = calls[1][2].get("ipopt.expect_infeasible_problem")
    assert expect == ("yes" if coarse_status == "Infeasible_Problem_Detected" else None)
    assert "ipopt.mu_init" not in calls[1][2]
    assert "ipopt.acceptable_tol" not in calls[1][2]  # the acceptable stop: fine runs only


@pytest.mark.usefixtures("coarse_on")
def test_coarse_infeasible_and_the_plan_too(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    bad = "Infeasible_Problem_Detected"
    script(monkeypatch, coarse=status(bad), plan=status(bad, 7))
    res = optimise(detour)
    assert_failed(res, detour, bad, Reason.OPTIMISER_FAILED)
    assert res.iterations == 7 and res.runs == 2 and res.coarse["status"] == bad


@pytest.mark.usefixtures("coarse_on")
def test_coarse_run_times_out(monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem) -> None:
    """Issue 11: the coarse states (31 rows) were judged against the fine corridor (301)."""
    calls = script(monkeypatch, coarse=status(TIME_UP))
    res = optimise(detour, Deadline.after(10.0, FakeClock()))
    assert_failed(res, detour, TIME_UP, Reason.TIME_LIMIT)
    assert [n for _, n, _ in calls] == ["coarse"]  # no run from the plan after a time out
    assert res.runs == 1 and res.history[0]["steps"] == K_COARSE
    assert "coarse grid" in res.message


@pytest.mark.usefixtures("coarse_on")
def test_coarse_run_fails_and_no_time_is_left(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    clock = FakeClock()

    def slow_failure(real: Any, start: Any) -> IpoptRun:
        clock.now += 100.0  # the coarse run used up the time and failed anyway
        return IpoptRun("Maximum_Iterations_Exceeded", 500, *start)

    calls = script(monkeypatch, coarse=slow_failure)
    res = optimise(detour, Deadline.after(10.0, clock))
    assert_failed(res, detour, "Maximum_Iterations_Exceeded", Reason.OPTIMISER_FAILED)
    assert [n for _, n, _ in calls] == ["coarse"]


@pytest.mark.usefixtures("coarse_on")
def test_coarse_rows_that_clash_go_straight_to_the_plan(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    import stlctl.optimise.coarse as coarse

    def clashing(prob: Any, grid: Any, rows: Any) -> Any:  # x <= 0 and x >= 1 at point 1
        A = np.array([[1.0, 0.0], [-1.0, 0.0]])
        return (np.array([1, 1]), A, np.array([0.0, -1.0])), (np.array([1, 1]), 0 * A)

    monkeypatch.setattr(coarse, "coarse_rows", clashing)
    calls = script(monkeypatch)
    res = optimise(detour)
    assert_valid(res, detour)
    assert [n for _, n, _ in calls] == ["plan"] and res.coarse == {} and res.runs == 1


@pytest.mark.usefixtures("coarse_on")
def test_the_coarse_run_gets_at_most_half_of_the_deadline(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    calls = script(monkeypatch, coarse=status(TIME_UP))
    optimise(detour, Deadline.after(10.0, FakeClock()))
    left = 10.0 - BUILD_SECONDS_PER_STEP * detour.K
    assert calls[0][2]["ipopt.max_wall_time"] == pytest.approx(0.5 * left)


@pytest.mark.usefixtures("coarse_on")
def test_a_fine_run_that_breaks_a_constraint_falls_back(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    def off(r: IpoptRun) -> IpoptRun:  # says it converged, but its states are off the corridor
        return dataclasses.replace(r, states=r.states + np.array([5.0, 5.0, 0.0]))

    calls = script(monkeypatch, fine=after_real(off))
    res = optimise(detour)
    assert_valid(res, detour)
    assert [(k, n) for k, n, _ in calls] == [(30, "coarse"), (300, "fine"), (300, "plan")]
    assert [h["start"] for h in res.history] == ["plan", "coarse", "plan"]
    assert [h["steps"] for h in res.history] == [30, 300, 300] and res.runs == 3
    assert calls[1][2]["ipopt.mu_init"] == 1e-5
    # the fine run may stop at IPOPT's acceptable level (FINE_ACCEPTABLE); the runs from Γ not
    assert calls[1][2]["ipopt.acceptable_tol"] == 1e-2
    assert calls[1][2]["ipopt.acceptable_iter"] == 5
    assert "ipopt.acceptable_tol" not in calls[0][2] and "ipopt.acceptable_tol" not in calls[2][2]
    # the coarse run (a warm start only) is cut at COARSE_MAX_ITER iterations, the others not
    assert calls[0][2]["ipopt.max_iter"] == min(detour.max_iter, ipopt.COARSE_MAX_ITER)
    assert "ipopt.max_iter" not in calls[1][2] and "ipopt.max_iter" not in calls[2][2]


@pytest.mark.usefixtures("coarse_on")
def test_a_fine_run_the_re_simulation_refuses_falls_back(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    """IPOPT's own iterate passes, the states re-simulated from its controls do not."""
    real_violation = driver._own_violation

    def blind(prob: Any, rows: Any, run: IpoptRun) -> float:
        return 0.0 if run.start == "coarse" else real_violation(prob, rows, run)

    def standing_still(r: IpoptRun) -> IpoptRun:
        return dataclasses.replace(r, controls=np.zeros_like(r.controls))

    monkeypatch.setattr(driver, "_own_violation", blind)
    calls = script(monkeypatch, fine=after_real(standing_still))
    res = optimise(detour)
    assert_valid(res, detour)
    assert [n for _, n, _ in calls] == ["coarse", "fine", "plan"]


@pytest.mark.usefixtures("coarse_on")
def test_a_refused_fine_run_and_no_time_left(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    clock = FakeClock()

    def late_and_off(r: IpoptRun) -> IpoptRun:
        clock.now += 100.0
        return dataclasses.replace(r, states=r.states + np.array([5.0, 5.0, 0.0]))

    calls = script(monkeypatch, fine=after_real(late_and_off))
    res = optimise(detour, Deadline.after(60.0, clock))
    assert_failed(res, detour, "Solve_Succeeded", Reason.OPTIMISER_FAILED)
    assert [n for _, n, _ in calls] == ["coarse", "fine"]
    assert "a constraint is off by" in res.message


@pytest.mark.usefixtures("coarse_on")
def test_no_fallback_once_the_fine_run_timed_out(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    calls = script(monkeypatch, fine=after_real(lambda r: dataclasses.replace(r, status=TIME_UP)))
    prob = dataclasses.replace(detour, ipopt_options={"max_wall_time": 30.0})
    res = optimise(prob)
    assert_failed(res, prob, TIME_UP, Reason.TIME_LIMIT)
    assert [n for _, n, _ in calls] == ["coarse", "fine"]  # no third run from the plan
    coarse_wall = calls[0][2]["ipopt.max_wall_time"]
    assert 0.05 <= coarse_wall <= 15.0  # the coarse run gets at most half of the budget
    assert calls[1][2]["ipopt.max_wall_time"] <= 30.0
    assert res.history[-1]["status"] == TIME_UP


@pytest.mark.usefixtures("coarse_on")
def test_the_fallback_run_times_out(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    calls = script(monkeypatch, coarse=status("Maximum_Iterations_Exceeded"), plan=status(TIME_UP))
    res = optimise(detour)
    assert_failed(res, detour, TIME_UP, Reason.TIME_LIMIT)
    assert [n for _, n, _ in calls] == ["coarse", "plan"] and res.runs == 2


# --------------------------------------------------------------------- Ctrl-C in every run


@pytest.mark.usefixtures("sigint_default")
@pytest.mark.parametrize(
    ("coarse", "target"),
    [(False, "plan"), (True, "coarse"), (True, "fine"), (True, "fallback")],
    ids=["below-threshold", "coarse-run", "fine-run", "fallback-run"],
)
def test_ctrl_c_in_each_run_raises_keyboard_interrupt(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem, coarse: bool, target: str
) -> None:
    """A SIGINT during the run under test: IPOPT stops at its next evaluation, optimise
    raises KeyboardInterrupt, and Python's handler is back."""
    if coarse:
        monkeypatch.setattr("stlctl.optimise.ipopt.COARSE_MIN_K", 100)
        monkeypatch.setattr("stlctl.optimise.coarse.COARSE_STEP_M", 1e9)
    armed: list[str] = []
    evaluations = [0]  # of the cost while the run under test is armed
    real_f = NLPOracle.f

    def f(self: NLPOracle, w: np.ndarray) -> float:
        if armed:
            evaluations[0] += 1
            if evaluations[0] == 3:
                signal.raise_signal(signal.SIGINT)
        return real_f(self, w)

    monkeypatch.setattr(NLPOracle, "f", f)
    real = ipopt.run_ipopt
    names: list[str] = []

    def run(prob: OptimiseProblem, *args: Any, **kw: Any) -> IpoptRun:
        name = run_name(prob, kw)
        name = "fallback" if coarse and name == "plan" else name
        names.append(name)
        if name == "coarse" and target == "fallback":  # the coarse run fails: go to Γ
            return IpoptRun("Maximum_Iterations_Exceeded", 1, *args[1:3])
        if name == target:
            armed.append(name)
        return real(prob, *args, **kw)

    monkeypatch.setattr(ipopt, "run_ipopt", run)
    with pytest.raises(KeyboardInterrupt):
        optimise(detour)
    assert names[-1] == target and armed == [target]
    assert evaluations == [3]  # no evaluation after the one that caught the signal
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_the_coarse_stride_keeps_a_coarse_step_short() -> None:
    """At most COARSE_STEP_M (1.5 m) of travel at full speed per coarse step, 2-10 steps."""
    from types import SimpleNamespace
    from typing import cast

    import stlctl.optimise.coarse as coarse

    def stride(v: float, tau: float) -> int:
        fake = SimpleNamespace(tau=tau, robot=SimpleNamespace(speed_max=v))
        return coarse.coarse_stride(cast(OptimiseProblem, fake))

    assert stride(1.0, 0.1) == 10  # the paper's robots: 1 m per 10 steps
    assert stride(3.0, 0.1) == 5  # door puzzle 2: 1.5 m, not 3 m per coarse step
    assert stride(2.25, 0.08) == 8
    assert stride(30.0, 0.1) == 2
    assert stride(0.0, 0.1) == 10


@pytest.mark.usefixtures("coarse_on")
def test_the_coarse_run_uses_the_cut_stride(
    monkeypatch: pytest.MonkeyPatch, detour: OptimiseProblem
) -> None:
    import stlctl.optimise.coarse as coarse

    step = detour.tau * detour.robot.speed_max
    monkeypatch.setattr(coarse, "COARSE_STEP_M", 5 * step)  # every 5th step, not every 10th
    calls = script(monkeypatch, coarse=status("Infeasible_Problem_Detected"))
    res = optimise(detour)
    assert [k for k, _, _ in calls] == [K_FINE // 5, K_FINE]
    assert res.coarse["steps"] == K_FINE // 5
