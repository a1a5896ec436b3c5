"""Ctrl-C (issue 7, item 2): exit 130, no half-written folder, an earlier result untouched.

The real console script is started with ``subprocess.Popen`` on missions slow enough to be
caught in the act — the sampler (Alg. 2 with huge budgets on an unreachable goal) and IPOPT
(problem (22) with a limited-memory Hessian, which converges slowly) — and sent SIGINT once
its output shows it has reached that stage.  CasADi turns a ``KeyboardInterrupt`` raised in
IPOPT's callbacks into a solver status; the run must still end with 130, not retry or
report ``infeasible``.  The write itself (design §4: aside, then rename) is interrupted in
process.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner

from stlctl.cli import app
from stlctl.mission import load_mission

from .conftest import DATA, ROOT

STLCTL = Path(sys.executable).with_name("stlctl")
runner = CliRunner()

NAME = "hx-slow"  # every mission here writes to the same batch folder OUT/hx-slow/seed-0


def _named(text: str) -> str:
    lines = [ln for ln in text.splitlines() if not ln.startswith(("name:", "planner:"))]
    return f"name: {NAME}\n" + "\n".join(lines) + "\n"


def fast_mission() -> str:
    """Scenario 3 (well under a second) under the shared name."""
    return _named((ROOT / "missions" / "paper-scenario-3.yaml").read_text())


def sampling_mission() -> str:
    """Two targets no plan meets together, budgets that take minutes to spend: the sampler
    keeps going (an unreachable target would be answered before any tree grows)."""
    return _named((DATA / "infeasible-two-ways.yaml").read_text()) + (
        "planner: {attempts: 100000000, tree_budget: 100000, backtracks: 0, time_limit: 600}\n"
    )


def ipopt_mission() -> str:
    """The warehouse at tau = 0.05 (K = 2400) with a limited-memory Hessian: IPOPT runs for
    minutes, printing its iterations (print_level 5) so the test sees it is iterating."""
    text = (ROOT / "missions" / "warehouse-large.yaml").read_text().replace("tau: 0.1", "tau: 0.05")
    return _named(text) + (
        "planner: {time_limit: 600, replans: 0}\n"
        "optimizer: {max_iter: 100000,"
        " ipopt: {hessian_approximation: limited-memory, print_level: 5}}\n"
    )


class Run:
    """The console script in its own session, stdout and stderr collected line by line."""

    def __init__(self, *args: str | Path, cwd: Path) -> None:
        env = dict(os.environ, PYTHONUNBUFFERED="1", NO_COLOR="1", TERM="dumb")
        env.pop("STLCTL_DEBUG", None)
        self.lines: list[str] = []
        self.t0 = time.monotonic()
        self.proc = subprocess.Popen(
            [str(STLCTL), *map(str, args)],
            cwd=cwd,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            start_new_session=True,
            # an ignored SIGINT is inherited (e.g. from a background shell job): restore it
            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
        )
        self.out: list[str] = []
        self.err: list[str] = []
        self._readers = [
            threading.Thread(target=self._read, args=(self.proc.stdout, self.out), daemon=True),
            threading.Thread(target=self._read, args=(self.proc.stderr, self.err), daemon=True),
        ]
        for t in self._readers:
            t.start()

    def _read(self, stream: Any, into: list[str]) -> None:
        for line in stream:
            into.append(line)
            self.lines.append(line)

    def wait_for(self, phrase: str, timeout: float = 60) -> None:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if any(phrase in ln for ln in list(self.lines)):
                return
            if self.proc.poll() is not None:
                break
            time.sleep(0.02)
        self.kill()
        pytest.fail(f"never saw {phrase!r}; output:\n{''.join(self.lines)[-3000:]}")

    def interrupt(self, *, group: bool = False) -> int:
        """SIGINT to the process (``kill -INT``) or its whole group (a terminal's Ctrl-C)."""
        if group:
            os.killpg(self.proc.pid, signal.SIGINT)
        else:
            self.proc.send_signal(signal.SIGINT)
        try:
            code = self.proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            stacks = self.stacks()
            self.kill()
            pytest.fail(
                "still running 60 s after SIGINT; where each process of the run was:\n"
                f"{stacks}\noutput:\n{''.join(self.lines)[-3000:]}"
            )
        self.close()
        return code

    def stacks(self) -> str:
        """The Python stacks of every process in the run's group (py-spy where installed,
        else only the process list), to say where a run that ignored SIGINT was stuck."""
        ps = subprocess.run(
            ["ps", "-o", "pid=,stat=,etime=,args=", "-g", str(self.proc.pid)],
            capture_output=True,
            text=True,
        ).stdout
        spy = shutil.which("py-spy") or str(Path(sys.executable).with_name("py-spy"))
        dumps = [ps]
        for line in ps.splitlines():
            pid = line.split()[0]
            with contextlib.suppress(OSError):  # SigIgn / SigCgt: is SIGINT (bit 2) caught?
                status = Path(f"/proc/{pid}/status").read_text().splitlines()
                dumps.append(" ".join(ln for ln in status if ln.startswith(("SigIgn", "SigCgt"))))
            if not Path(spy).exists():
                continue
            try:
                r = subprocess.run(
                    [spy, "dump", "--pid", pid], capture_output=True, text=True, timeout=20
                )
                dumps.append(f"--- {pid}\n{r.stdout}{r.stderr}")
            except subprocess.TimeoutExpired:
                dumps.append(f"--- {pid}: py-spy timed out")
        return "\n".join(dumps)

    def kill(self) -> None:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(self.proc.pid, signal.SIGKILL)
        self.proc.wait()
        self.close()

    def close(self) -> None:
        for t in self._readers:
            t.join(timeout=10)
        for stream in (self.proc.stdout, self.proc.stderr):
            if stream is not None:
                stream.close()

    def group_gone(self, timeout: float = 15) -> bool:
        """Whether every process of the run (workers too) has ended."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            try:
                os.killpg(self.proc.pid, 0)
            except ProcessLookupError:
                return True
            time.sleep(0.1)
        self.kill()
        return False

    @property
    def stderr(self) -> str:
        return "".join(self.err)


def snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def leftovers(folder: Path) -> list[str]:
    """Staging / set-aside folders (``.NAME.*.partial``, ``.NAME.old-*``) under ``folder``."""
    return [str(p) for p in folder.rglob(".*") if p.name.endswith(".partial") or ".old-" in p.name]


@pytest.fixture(scope="module")
def earlier(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A complete solved result of the fast mission, to be copied where a test needs it."""
    d = tmp_path_factory.mktemp("earlier")
    (d / "fast.yaml").write_text(fast_mission())
    r = runner.invoke(app, ["solve", str(d / "fast.yaml"), "-o", str(d / "out"), "--no-plots"])
    assert r.exit_code == 0, r.output
    assert json.loads((d / "out" / "report.json").read_text())["status"] == "solved"
    return d / "out"


@pytest.fixture
def work(tmp_path: Path) -> Iterator[Path]:
    for name, text in (
        ("sampling.yaml", sampling_mission()),
        ("ipopt.yaml", ipopt_mission()),
        ("fast.yaml", fast_mission()),
    ):
        (tmp_path / name).write_text(text)
    yield tmp_path


def test_the_slow_missions_are_valid() -> None:
    for text in (fast_mission(), sampling_mission(), ipopt_mission()):
        assert load_mission(yaml.safe_load(text)).name == NAME


# --------------------------------------------------------------------------------------------
# solve, through the console script

MOMENTS = [
    # (mission, the output line that shows the stage is running, extra wait)
    pytest.param("sampling.yaml", "decompose", 0.5, id="during-sampling"),
    pytest.param("ipopt.yaml", "corridor", 0.0, id="right-after-the-corridor"),
    pytest.param("ipopt.yaml", "iter    objective", 0.3, id="during-ipopt"),
]


@pytest.mark.parametrize(("mission", "phrase", "wait"), MOMENTS)
def test_solve_sigint_keeps_the_earlier_result(
    work: Path, earlier: Path, mission: str, phrase: str, wait: float
) -> None:
    out = work / "out"
    shutil.copytree(earlier, out)
    before = snapshot(out)
    run = Run("solve", mission, "-o", "out", "--no-plots", cwd=work)
    run.wait_for(phrase)
    time.sleep(wait)
    code = run.interrupt()
    assert code == 130, run.stderr[-3000:]
    assert "interrupted" in run.stderr and "Traceback" not in run.stderr
    assert "infeasible" not in run.stderr and "solved" not in run.stderr
    assert snapshot(out) == before  # byte for byte, nothing added
    assert leftovers(work) == []


def test_solve_sigint_without_earlier_result_leaves_no_folder(work: Path) -> None:
    run = Run("solve", "ipopt.yaml", "-o", "out", cwd=work)
    run.wait_for("iter    objective")
    code = run.interrupt(group=True)
    assert code == 130 and "Traceback" not in run.stderr
    assert not (work / "out").exists()
    assert leftovers(work) == [] and sorted(p.name for p in work.iterdir()) == [
        "fast.yaml",
        "ipopt.yaml",
        "sampling.yaml",
    ]


def test_solve_after_an_interrupt_still_works(work: Path, earlier: Path) -> None:
    """Nothing stale blocks the next run into the same folder."""
    out = work / "out"
    shutil.copytree(earlier, out)
    run = Run("solve", "sampling.yaml", "-o", "out", cwd=work)
    run.wait_for("decompose")
    assert run.interrupt() == 130
    r = runner.invoke(app, ["solve", str(work / "fast.yaml"), "-o", str(out), "--no-plots", "-q"])
    assert r.exit_code == 0
    assert json.loads((out / "report.json").read_text())["status"] == "solved"
    assert leftovers(work) == []


# --------------------------------------------------------------------------------------------
# batch, through the console script


def _has_batch() -> bool:
    r = subprocess.run([str(STLCTL), "batch", "--help"], capture_output=True, text=True)
    return r.returncode == 0


@pytest.mark.parametrize("group", [False, True], ids=["kill-INT", "ctrl-c-to-the-group"])
def test_batch_sigint_exit_130_keeps_earlier_runs(work: Path, earlier: Path, group: bool) -> None:
    if not _has_batch():
        pytest.skip("stlctl batch does not exist yet")
    out = work / "bout"
    seed_dir = out / NAME / "seed-0"
    seed_dir.parent.mkdir(parents=True)
    shutil.copytree(earlier, seed_dir)
    before = snapshot(out)
    run = Run("batch", "ipopt.yaml", "-o", "bout", "-j", "1", "--seeds", "0", cwd=work)
    run.wait_for("iter    objective")
    time.sleep(0.3)
    code = run.interrupt(group=group)
    assert code == 130, run.stderr[-3000:]
    assert "interrupted" in run.stderr and "Traceback" not in run.stderr
    assert run.group_gone(), "worker processes outlived the interrupted batch"
    assert snapshot(out) == before
    assert leftovers(work) == []


# --------------------------------------------------------------------------------------------
# in process: deterministic interruptions at the awkward moments


def test_interrupt_while_writing_the_folder_keeps_the_earlier_one(
    tmp_path: Path, earlier: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Ctrl-C while the figures are drawn (the slowest part of the write)."""
    import stlctl.outputs as outputs

    out = tmp_path / "out"
    shutil.copytree(earlier, out)
    before = snapshot(out)
    drawn: list[str] = []

    def draw(result: Any, name: str, path: Path) -> None:
        drawn.append(name)
        path.write_bytes(b"half a png")
        if len(drawn) == 2:
            raise KeyboardInterrupt

    monkeypatch.setattr(outputs, "draw_figure", draw)
    (tmp_path / "fast.yaml").write_text(fast_mission())
    r = runner.invoke(app, ["solve", str(tmp_path / "fast.yaml"), "-o", str(out)])
    assert r.exit_code == 130 and "interrupted" in r.output
    assert len(drawn) == 2
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []


@pytest.mark.usefixtures("sigint_default")
def test_sigint_between_the_renames_is_held(tmp_path: Path, earlier: Path) -> None:
    """A SIGINT that lands while the new folder is swapped in waits for the swap to finish:
    the folder is then whole (the new one) and nothing is left aside."""
    import stlctl.outputs as outputs

    out = tmp_path / "out"
    shutil.copytree(earlier, out)
    stage = tmp_path / ".out.x.partial"
    shutil.copytree(earlier, stage)
    (stage / "new").write_text("the new result\n")
    real_rename = os.rename
    calls: list[tuple[str, str]] = []

    def rename(a: Any, b: Any) -> None:
        calls.append((str(a), str(b)))
        real_rename(a, b)
        if len(calls) == 1:  # between 'old aside' and 'new in place'
            signal.raise_signal(signal.SIGINT)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(outputs.os, "rename", rename)
        with pytest.raises(KeyboardInterrupt):
            outputs._swap_in(stage, out)
    assert len(calls) == 2
    assert (out / "new").read_text() == "the new result\n"
    assert (out / "report.json").is_file()
    assert leftovers(tmp_path) == []


@pytest.mark.usefixtures("sigint_default")
def test_swallowed_interrupt_still_ends_with_130(
    tmp_path: Path, earlier: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """What CasADi does with Ctrl-C inside IPOPT — catch the KeyboardInterrupt and return a
    failure status — must not turn into a retry, an ``infeasible`` report or a new folder."""
    import stlctl.optimise as optimise_mod
    import stlctl.pipeline

    real = optimise_mod.optimise
    calls: list[str] = []

    def swallowing(problem: Any, deadline: Any = None) -> Any:
        calls.append("optimise")
        try:
            signal.raise_signal(signal.SIGINT)
        except KeyboardInterrupt:
            res = real(problem, deadline)  # (a real result, as if IPOPT had stopped)
            import dataclasses

            return dataclasses.replace(
                res, success=False, return_status="NonIpopt_Exception_Thrown"
            )
        raise AssertionError("SIGINT did not raise KeyboardInterrupt")

    monkeypatch.setattr(stlctl.pipeline, "optimise", swallowing)
    out = tmp_path / "out"
    shutil.copytree(earlier, out)
    before = snapshot(out)
    (tmp_path / "fast.yaml").write_text(fast_mission())
    r = runner.invoke(app, ["solve", str(tmp_path / "fast.yaml"), "-o", str(out), "--no-plots"])
    assert r.exit_code == 130, r.output
    assert calls == ["optimise"]  # no retry
    assert snapshot(out) == before and leftovers(tmp_path) == []
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # handler restored


@pytest.mark.usefixtures("sigint_default")
def test_interrupt_swallowed_while_planning_still_stops_the_solve(tmp_path: Path) -> None:
    """A Ctrl-C that something inside the planner swallows (a C extension that checks
    signals, then clears the error; seen once in ~12 interrupted runs under load) still ends
    the solve: the flag ends the deadline, the planner stops at its next check, and the
    solve raises ``KeyboardInterrupt`` instead of sampling on to its 60 s limit."""
    from stlctl.pipeline import solve
    from stlctl.progress import Decomposed, Event

    text = sampling_mission().replace("time_limit: 600", "time_limit: 60")
    mission = load_mission(yaml.safe_load(text))
    swallowed: list[str] = []

    def progress(event: Event) -> None:
        if not swallowed and isinstance(event, Decomposed):
            try:
                signal.raise_signal(signal.SIGINT)
            except KeyboardInterrupt:
                swallowed.append(type(event).__name__)

    with pytest.raises(KeyboardInterrupt):  # (without the flag: "unsolved" after 60 s)
        solve(mission, progress=progress)
    assert swallowed == ["Decomposed"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_python_api_solve_reraises_ctrl_c_during_ipopt(work: Path) -> None:
    script = (
        "import sys, yaml\n"
        "from stlctl.mission import load_mission\n"
        "from stlctl.pipeline import solve\n"
        "m = load_mission(yaml.safe_load(open('ipopt.yaml')))\n"
        "try:\n"
        "    r = solve(m)\n"
        "except KeyboardInterrupt:\n"
        "    print('CAUGHT-CTRL-C', flush=True)\n"
        "    sys.exit(130)\n"
        "print('returned', r.status.value, r.reason.value, flush=True)\n"
    )
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen(
        [sys.executable, "-c", script],
        cwd=work,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    assert proc.stdout is not None
    seen = []
    for line in proc.stdout:
        seen.append(line)
        if "iter    objective" in line:
            break
    time.sleep(0.3)
    proc.send_signal(signal.SIGINT)
    rest, _ = proc.communicate(timeout=60)
    proc.stdout.close()
    assert "CAUGHT-CTRL-C" in rest and proc.returncode == 130, rest[-500:]


# --------------------------------------------------------------------------------------------
# the one mechanism (stlctl.interrupt), in process


@pytest.mark.usefixtures("sigint_default")
def test_catch_sigint_records_and_raises_at_the_end() -> None:
    from stlctl.interrupt import catch_sigint

    done: list[str] = []
    with pytest.raises(KeyboardInterrupt), catch_sigint() as hit:
        assert not hit
        signal.raise_signal(signal.SIGINT)  # recorded, not raised here
        assert hit and hit.requested
        done.append("the rest of the block ran")
    assert done == ["the rest of the block ran"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    with catch_sigint() as hit:  # nothing arrives: nothing raised
        pass
    assert not hit


@pytest.mark.usefixtures("sigint_default")
def test_catch_sigint_survives_a_swallowed_interrupt_and_other_errors() -> None:
    from stlctl.interrupt import Interrupt, catch_sigint

    swallowed = contextlib.suppress(KeyboardInterrupt)  # what CasADi does inside a callback
    with pytest.raises(KeyboardInterrupt), catch_sigint(raise_at_once=True), swallowed:
        signal.raise_signal(signal.SIGINT)
    with pytest.raises(KeyboardInterrupt), catch_sigint():
        signal.raise_signal(signal.SIGINT)
        raise RuntimeError("IPOPT stopped")  # the stop shows as an error: Ctrl-C wins
    with pytest.raises(RuntimeError), catch_sigint():
        raise RuntimeError("a plain error passes through")
    flag = Interrupt()
    with pytest.raises(KeyboardInterrupt), catch_sigint(flag) as hit:
        assert hit is flag
        flag.set()  # a callback that caught KeyboardInterrupt itself
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


@pytest.mark.usefixtures("sigint_default")
def test_nested_catch_sigint_raise_in_turn() -> None:
    from stlctl.interrupt import catch_sigint, hold_sigint

    seen: list[str] = []
    with pytest.raises(KeyboardInterrupt), catch_sigint() as outer:
        try:
            with hold_sigint() as inner:
                signal.raise_signal(signal.SIGINT)
                seen.append("inner block finished")
        except KeyboardInterrupt:
            seen.append("inner raised")
            assert inner and not outer
            raise
    assert seen == ["inner block finished", "inner raised"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_catch_sigint_off_the_main_thread_and_when_ignored() -> None:
    from stlctl.interrupt import catch_sigint

    out: list[object] = []

    def work() -> None:
        try:
            with catch_sigint() as hit:
                hit.set()
        except KeyboardInterrupt:
            out.append("raised")

    t = threading.Thread(target=work)
    t.start()
    t.join(timeout=10)
    assert out == ["raised"]
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with catch_sigint() as hit:
            assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN  # left alone
        assert not hit
    finally:
        signal.signal(signal.SIGINT, old)
