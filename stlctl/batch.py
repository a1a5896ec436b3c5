"""``stlctl batch``: many missions x seeds on a process pool or a Dask cluster (design §5).

One *run* is one mission file and one seed.  The parent loads every mission file (a broken one
becomes that run's ``error``, the others still run), sends each run out as plain data (a *job*:
the normalised mission dict of :func:`~stlctl.mission.mission_to_dict`, the seed and the
options) to :func:`run_one`, and gets plain data back (every output file's contents, the
report).  The same :func:`run_one` runs in the local process pool and on Dask workers, so both
engines give byte-identical ``trajectory.json`` for the same mission and seed (decision 8).
The parent writes each run's folder ``OUT/<mission name>/seed-<n>/`` with the staging+rename
scheme of :mod:`stlctl.outputs`: a folder is there whole or not at all, also after Ctrl-C.

Decisions:

- Without ``seeds`` each mission runs once with its own ``planner.seed``.
- Plots are off by default (batch is for CI and sweeps; PNGs cost time and artifact space);
  with ``plots=True`` the worker draws them and sends the PNG bytes back.
- A mission file that does not load is one run (seed ``None``, whatever the seeds) and
  writes no folder (like ``solve``, which exits 2 before
  writing); its run has ``output: null``.  A run whose worker raised writes none either.
- ``resume`` skips a run whose folder holds a complete result: ``report.json`` says
  ``solved`` with the same seed, and ``trajectory.json``'s embedded mission is the current
  mission and passes ``check`` (:func:`completed`).
- Two mission files with the same ``name`` get distinct folders (``name-2``, ...), with a
  warning; the same file given twice runs once.
- Folder search skips hidden folders and the output folder itself (which holds
  ``mission.yaml`` files of earlier runs).
"""

from __future__ import annotations

import contextlib
import json
import multiprocessing
import os
import re
import signal
import tempfile
import time
import traceback
import uuid
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, Protocol

from stlctl.errors import (
    BatchError,
    FragmentError,
    Reason,
    Status,
    StlctlError,
    StlctlWarning,
)

JOB_FORMAT = "stlctl.batch.job/1"
RESULT_FORMAT = "stlctl.batch.result/1"
JSON_FORMAT = "stlctl.batch/1"
DEFAULT_OUT = Path("out/batch")
DASK_HINT = "pip install 'stlctl[dask]'"
# imported once in the forkserver, so each worker starts warm (a fork of a one-thread server)
_PRELOAD = [
    "stlctl.batch",
    "stlctl.pipeline",
    "stlctl.planner",
    "stlctl.corridor",
    "stlctl.optimise",
    "stlctl.check",
    "stlctl.outputs",
    "casadi",
]
_SEED_ITEM = re.compile(r"\s*(\d+)\s*(?:\.\.\s*(\d+)\s*)?\Z")


# --------------------------------------------------------------------------------------------
# planning the runs


def default_jobs() -> int:
    """The number of cores this process may use (the default ``-j``)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def parse_seeds(text: str) -> list[int]:
    """``"A..B"`` (inclusive), ``"N"`` or a comma list of those -> the seeds, in order, once."""
    seeds: list[int] = []
    for item in text.split(","):
        m = _SEED_ITEM.match(item)
        if m is None:
            raise BatchError(
                f"--seeds: cannot read {item.strip()!r} in {text!r}; expected A..B "
                "(e.g. 0..9), N, or a comma list like 0..4,7"
            )
        a = int(m.group(1))
        b = int(m.group(2)) if m.group(2) is not None else a
        if b < a:
            raise BatchError(f"--seeds: {a}..{b} is empty; expected A <= B")
        if b - a >= 1_000_000:
            raise BatchError(f"--seeds: {a}..{b} holds more than a million seeds")
        seeds.extend(s for s in range(a, b + 1) if s not in seeds)
    return seeds


def _is_within(path: Path, folder: Path) -> bool:
    try:
        path.relative_to(folder)
    except ValueError:
        return False
    return True


def find_missions(paths: Sequence[Path | str], *, exclude: Path | None = None) -> list[Path]:
    """Mission files: given files as they are, folders searched recursively for ``*.yaml``.

    Hidden folders, anything under ``exclude`` (the output folder) and the ``mission.yaml``
    copies inside earlier result folders are skipped; the same
    file is returned once.  A path that does not exist or a search that finds nothing raises
    :class:`BatchError`.
    """
    if not paths:
        raise BatchError("no mission files or folders given")
    skip = Path(exclude).resolve() if exclude is not None else None
    found: list[Path] = []
    seen: set[Path] = set()

    def add(p: Path) -> None:
        key = p.resolve()
        if key not in seen:
            seen.add(key)
            found.append(p)

    for raw in paths:
        p = Path(raw)
        if p.is_dir():
            hits = []
            for f in sorted(p.rglob("*.yaml")):
                rel = f.relative_to(p)
                if any(part.startswith(".") for part in rel.parts[:-1]):
                    continue
                if skip is not None and _is_within(f.resolve(), skip):
                    continue
                if (f.parent / "report.json").is_file() and f.name == "mission.yaml":
                    continue  # the copy inside an earlier result folder, not a mission
                if f.is_file():
                    hits.append(f)
            if not hits:
                raise BatchError(f"{p}: no mission files (*.yaml) in this folder")
            for f in hits:
                add(f)
        elif p.exists():
            add(p)
        else:
            raise BatchError(f"{p}: no such file or folder")
    return found


@dataclass(frozen=True)
class Run:
    """One mission file x one seed.  ``mission`` is the normalised mission dict (``None`` when
    the file did not load; ``error`` then says why); ``out_dir`` is ``None`` for such runs."""

    index: int
    file: Path
    name: str
    seed: int | None
    mission: dict[str, Any] | None
    error: str | None
    out_dir: Path | None
    warnings: tuple[str, ...] = ()

    @property
    def label(self) -> str:
        return self.name if self.seed is None else f"{self.name} seed {self.seed}"


def _load_file(path: Path) -> tuple[dict[str, Any] | None, str | None, str | None, list[str]]:
    """-> (mission dict, name, error message, warnings) for one mission file."""
    from stlctl.mission import mission_to_dict
    from stlctl.team.mission import TeamMission, load_any, team_mission_to_dict

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            m = load_any(path)  # a team mission (robots:) runs stlctl.team.solve
            dump = team_mission_to_dict if isinstance(m, TeamMission) else mission_to_dict
            data, name, err = dump(m), m.name, None  # type: ignore[arg-type]
        except StlctlError as exc:
            data, name, err = None, None, str(exc)
        except Exception as exc:  # a loader bug must not stop the other missions
            data, name, err = None, None, f"{path}: cannot load ({type(exc).__name__}: {exc})"
    return data, name, err, [str(w.message) for w in caught]


def plan_runs(
    files: Sequence[Path], seeds: Sequence[int] | None, out_dir: Path | str = DEFAULT_OUT
) -> list[Run]:
    """Load the mission files and make one :class:`Run` per file and seed (file order, then
    seed order); output folders ``out_dir/<name>/seed-<n>``."""
    out_dir = Path(out_dir)
    runs: list[Run] = []
    taken: dict[str, Path] = {}
    for path in files:
        data, name, err, warns = _load_file(Path(path))
        base = name or Path(path).stem
        unique, n = base, 1
        while unique in taken:
            n += 1
            unique = f"{base}-{n}"
        if unique != base and data is not None:
            msg = (
                f"{path}: mission name '{base}' is also used by {taken[base]}; "
                f"its results go to {out_dir / unique}"
            )
            warnings.warn(msg, StlctlWarning, stacklevel=2)
            warns.append(msg)
        taken[unique] = Path(path)
        run_seeds: list[int | None]
        if data is None:
            run_seeds = [None]  # one error per broken file, whatever the seeds
        else:
            run_seeds = list(seeds) if seeds else [int(data["planner"]["seed"])]
        for s in run_seeds:
            where = None if data is None else out_dir / unique / f"seed-{s}"
            runs.append(Run(len(runs), Path(path), unique, s, data, err, where, tuple(warns)))
    return runs


def make_job(run: Run, *, time_limit: float | None = None, plots: bool = False) -> dict[str, Any]:
    """The plain-data job :func:`run_one` takes (picklable, no stlctl objects)."""
    if run.mission is None:
        raise ValueError("a run without a mission has no job")
    return {
        "format": JOB_FORMAT,
        "mission": run.mission,
        "source": str(run.file),
        "seed": run.seed,
        "time_limit": time_limit,
        "plots": bool(plots),
    }


# --------------------------------------------------------------------------------------------
# the worker (process pool and Dask alike)


def _draw_png(result: Any, name: str) -> bytes:
    from stlctl.outputs import _draw

    with tempfile.TemporaryDirectory(prefix="stlctl-plot-") as tmp:
        path = Path(tmp) / name
        _draw(result, name, path)
        return path.read_bytes()


def _error_result(job: dict[str, Any], reason: Reason, message: str, seconds: float = 0.0) -> dict:
    return {
        "format": RESULT_FORMAT,
        "status": Status.ERROR.value,
        "reason": reason.value,
        "message": message,
        "seed": job.get("seed"),
        "seconds": round(seconds, 6),
        "length": None,
        "robustness": None,
        "failed_subtasks": [],
        "report": None,
        "files": {},
        "warnings": [],
    }


def run_one(job: dict[str, Any]) -> dict[str, Any]:
    """Solve one job (see :func:`make_job`) -> a plain dict: ``status``, ``reason``,
    ``message``, ``seconds``, ``length``, ``robustness``, ``report`` (the ``report.json``
    dict), ``files`` (file name -> text, or PNG bytes: the output folder), ``warnings``.

    The pipeline of design §3 (eqs. 6-23) through :func:`stlctl.pipeline.solve`; never raises
    for bad input or a crash of the pipeline (status ``error``, reason ``bad_input`` or
    ``crash``), so one run cannot stop a batch.
    """
    t0 = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            out = _run_one(job)
        except FragmentError as exc:  # the spec loaded but solve refuses it (eq. 4, Asm. 2)
            where = f"{job.get('source') or 'mission'} at 'spec': "
            out = _error_result(job, Reason.BAD_INPUT, where + str(exc))
        except StlctlError as exc:
            out = _error_result(job, Reason.BAD_INPUT, str(exc))
        except Exception as exc:
            tb = traceback.format_exception(exc)
            out = _error_result(
                job, Reason.CRASH, f"{type(exc).__name__}: {exc}\n" + "".join(tb[-6:])
            )
    out["seconds"] = round(time.perf_counter() - t0, 6)
    out["warnings"] = list(dict.fromkeys(str(w.message) for w in caught))
    return out


def _run_one(job: dict[str, Any]) -> dict[str, Any]:
    from stlctl.mission import load_mission
    from stlctl.outputs import files_for
    from stlctl.pipeline import solve

    if job.get("format") != JOB_FORMAT:
        raise StlctlError(f"batch job: expected format {JOB_FORMAT!r}, got {job.get('format')!r}")
    from stlctl.team.mission import is_team_mapping

    if is_team_mapping(job["mission"]):
        return _run_team(job)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StlctlWarning)  # the parent showed them when loading
        mission = load_mission(job["mission"], source=job.get("source"))
    result = solve(mission, seed=job.get("seed"), time_limit=job.get("time_limit"))
    files = files_for(result, plots=bool(job.get("plots")))
    for name, content in list(files.items()):
        if content is None:
            files[name] = _draw_png(result, name)
    report = result.report()
    length = result.path_length
    return {
        "format": RESULT_FORMAT,
        "status": result.status.value,
        "reason": result.reason.value,
        "message": result.message,
        "seed": result.seed,
        "length": None if length is None else round(length, 6),
        "robustness": report["robustness"],
        "failed_subtasks": list(result.failed_subtasks),
        "report": report,
        "files": files,
    }


def _run_team(job: dict[str, Any]) -> dict[str, Any]:
    """:func:`_run_one` for a team mission (stlctl.team.solve)."""
    from stlctl.team.mission import load_team_mission
    from stlctl.team.outputs import team_files
    from stlctl.team.solve import solve_team

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StlctlWarning)
        team = load_team_mission(job["mission"], source=job.get("source"))
    result = solve_team(team, seed=job.get("seed"), time_limit=job.get("time_limit"))
    files = team_files(result, plots=bool(job.get("plots")))
    report = result.report()
    return {
        "format": RESULT_FORMAT,
        "status": result.status.value,
        "reason": result.reason.value,
        "message": result.message,
        "seed": result.seed,
        "length": None,
        "robustness": report["robustness"],
        "failed_subtasks": [],
        "report": report,
        "files": files,
    }


def _worker_init() -> None:
    """Pool workers leave Ctrl-C to the parent, which shuts the pool down."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


# --------------------------------------------------------------------------------------------
# writing a folder from data (the parent)


def write_files(out_dir: Path | str, files: dict[str, str | bytes], *, solved: bool) -> Path:
    """Write one run's folder from its file contents (:func:`stlctl.outputs.write_folder`)."""
    from stlctl.outputs import write_folder

    return write_folder(out_dir, files, solved=solved)


def completed(out_dir: Path | str, mission: dict[str, Any], seed: int | None) -> dict | None:
    """The ``report.json`` of a complete, verified result in ``out_dir``, else ``None``.

    Complete means: ``report.json`` says ``solved`` (with ``seed``), ``trajectory.json`` loads
    with its embedded mission, that mission is ``mission`` (normalised), and ``check`` finds
    the trajectory satisfying (robustness >= 0, no collision, bounds, eq. (23)).
    """
    from stlctl.check import check_trajectory, load_trajectory
    from stlctl.mission import load_mission, mission_to_dict

    folder = Path(out_dir)
    try:
        report = json.loads((folder / "report.json").read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(report, dict) or report.get("status") != Status.SOLVED.value:
        return None
    if seed is not None and report.get("seed") != seed:
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            emb, t, states, controls = load_trajectory(folder / "trajectory.json")
            current = mission_to_dict(load_mission(mission))
            if _canon(mission_to_dict(emb)) != _canon(current):
                return None
            verdict = check_trajectory(emb, t, states, controls)
        except (StlctlError, OSError, ValueError):
            return None
    return report if verdict.satisfied else None


def _canon(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True)


# --------------------------------------------------------------------------------------------
# engines: the same run_one on a local process pool or a Dask cluster


class Engine(Protocol):
    """Runs jobs and yields ``(job index, result dict)`` as they finish."""

    name: str

    def results(self, jobs: Sequence[dict[str, Any]]) -> Iterator[tuple[int, dict[str, Any]]]: ...

    def running(self) -> set[int]: ...

    def close(self, *, abort: bool) -> None: ...


def _mp_context() -> multiprocessing.context.BaseContext:
    """forkserver (fast worker start, no fork of a threaded parent) where there is one."""
    if "forkserver" in multiprocessing.get_all_start_methods():
        ctx = multiprocessing.get_context("forkserver")
        ctx.set_forkserver_preload(_PRELOAD)
        return ctx
    return multiprocessing.get_context("spawn")  # pragma: no cover - not POSIX


class LocalEngine:
    """``concurrent.futures.ProcessPoolExecutor`` with ``workers`` processes (forkserver or
    spawn, never fork: CasADi and threads)."""

    name = "local"

    def __init__(self, workers: int) -> None:
        if workers < 1:
            raise BatchError(f"-j must be at least 1, got {workers}")
        self.workers = workers
        self._pool: ProcessPoolExecutor | None = None
        self._futures: dict[Future, int] = {}

    def results(self, jobs: Sequence[dict[str, Any]]) -> Iterator[tuple[int, dict[str, Any]]]:
        if not jobs:
            return
        self._pool = ProcessPoolExecutor(
            max_workers=min(self.workers, len(jobs)),
            mp_context=_mp_context(),
            initializer=_worker_init,
        )
        self._futures = {self._pool.submit(run_one, job): i for i, job in enumerate(jobs)}
        for fut in as_completed(self._futures):
            i = self._futures[fut]
            exc = fut.exception()
            if exc is None:
                yield i, fut.result()
            else:
                yield i, _error_result(jobs[i], Reason.CRASH, f"worker crashed: {_exc_text(exc)}")

    def running(self) -> set[int]:
        return {i for f, i in list(self._futures.items()) if f.running()}

    def close(self, *, abort: bool) -> None:
        pool, self._pool = self._pool, None
        if pool is None:
            return
        if not abort:
            pool.shutdown(wait=True)
            return
        procs = list((pool._processes or {}).values())  # running solves are not waited for
        manager = pool._executor_manager_thread  # shutdown(wait=False) forgets both
        results = pool._result_queue
        pool.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            if p.is_alive():
                p.terminate()
        for p in procs:
            p.join(timeout=5)
        # A worker killed while sending its result leaves half a message in the result pipe,
        # and the pool's manager thread would wait in recv() for the rest for ever (a hang at
        # exit).  With every worker gone the parent holds the last write end: closing it turns
        # that wait into EOF, the pool counts as broken and its thread ends.
        with contextlib.suppress(AttributeError, OSError):
            results._writer.close()  # type: ignore[union-attr]
        if manager is not None:
            manager.join(timeout=10)
        _forget_finished_pools()


def _forget_finished_pools() -> None:
    """Drop finished pools from ``concurrent.futures``' exit hook.  On CPython 3.11 that hook
    wakes every pool it ever saw, and writing to the closed wake-up pipe of a pool shut down
    after an interrupt prints ``OSError: Bad file descriptor`` at exit (fixed in 3.12)."""
    from concurrent.futures import process

    wakeups = getattr(process, "_threads_wakeups", None)
    lock = getattr(process, "_global_shutdown_lock", None)
    if wakeups is None or lock is None:  # pragma: no cover - other Pythons
        return
    with lock:
        for thread in [t for t in list(wakeups) if not t.is_alive()]:
            wakeups.pop(thread, None)


class DaskEngine:
    """An existing ``dask.distributed`` cluster: jobs and results travel as plain data."""

    name = "dask"

    def __init__(self, address: str, *, timeout: float = 10.0) -> None:
        try:
            from distributed import Client
        except ImportError:
            raise BatchError(
                f"--scheduler needs Dask distributed, which is not installed: {DASK_HINT}"
            ) from None
        self.address = address
        try:
            self.client = Client(address, timeout=f"{timeout}s", set_as_default=False)
        except Exception as exc:
            raise BatchError(
                f"cannot connect to the Dask scheduler at {address!r}: {_exc_text(exc)}"
            ) from None
        self._futures: list[Any] = []

    def results(self, jobs: Sequence[dict[str, Any]]) -> Iterator[tuple[int, dict[str, Any]]]:
        from distributed import as_completed as dask_completed

        if not jobs:
            return
        tag = uuid.uuid4().hex[:12]
        index: dict[str, int] = {}
        for i, job in enumerate(jobs):
            key = f"stlctl-batch-{tag}-{i}"
            index[key] = i
            self._futures.append(self.client.submit(run_one, job, key=key, pure=False))
        for fut in dask_completed(self._futures, loop=self.client.loop):
            i = index[fut.key]
            if fut.status == "finished":
                yield i, fut.result()
            else:
                exc = fut.exception()
                yield i, _error_result(jobs[i], Reason.CRASH, f"worker failed: {_exc_text(exc)}")

    def running(self) -> set[int]:
        return set()

    def close(self, *, abort: bool) -> None:
        try:
            if abort and self._futures:
                self.client.cancel(self._futures)
        finally:
            self._futures = []
            self.client.close()


def _exc_text(exc: BaseException | None) -> str:
    if exc is None:
        return "unknown failure"
    text = str(exc)
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


# --------------------------------------------------------------------------------------------
# the batch


@dataclass
class Outcome:
    """How one run ended (one row of the table, one ``runs`` item of ``--json``, one JUnit
    testcase).  ``output`` is the run's folder, or its ``last-failure.json`` when a failed run
    kept an earlier solved result there; ``None`` when nothing was written."""

    run: Run
    status: Status
    reason: str
    message: str
    seconds: float | None = None
    length: float | None = None
    robustness: float | str | None = None
    output: Path | None = None
    resumed: bool = False
    failed_subtasks: tuple[str, ...] = ()
    warnings: tuple[str, ...] = field(default_factory=tuple)

    @property
    def solved(self) -> bool:
        return self.status == Status.SOLVED

    def to_dict(self) -> dict[str, Any]:
        return {
            "mission": self.run.name,
            "seed": self.run.seed,
            "status": self.status.value,
            "seconds": self.seconds,
            "length": self.length,
            "robustness": self.robustness,
            "output": None if self.output is None else str(self.output),
            "file": str(self.run.file),
            "reason": self.reason,
            "message": self.message,
            "failed_subtasks": list(self.failed_subtasks),
            "resumed": self.resumed,
            "warnings": list(self.warnings),
        }


def _from_result(run: Run, res: dict[str, Any]) -> Outcome:
    """Write the run's folder (parent side) and make its :class:`Outcome`."""
    output: Path | None = None
    status = Status(res["status"])
    if res.get("files") and run.out_dir is not None:
        output = write_files(run.out_dir, res["files"], solved=status == Status.SOLVED)
        output = output.parent if output.name == "report.json" else output
    return Outcome(
        run=run,
        status=status,
        reason=str(res.get("reason", Reason.NONE.value)),
        message=str(res.get("message", "")),
        seconds=res.get("seconds"),
        length=res.get("length"),
        robustness=res.get("robustness"),
        output=output,
        failed_subtasks=tuple(res.get("failed_subtasks") or ()),
        warnings=tuple(dict.fromkeys([*run.warnings, *(res.get("warnings") or ())])),
    )


def _resumed(run: Run, report: dict[str, Any]) -> Outcome:
    secs = report.get("seconds")
    return Outcome(
        run=run,
        status=Status.SOLVED,
        reason=Reason.NONE.value,
        message=f"resumed: complete result in {run.out_dir}",
        seconds=secs.get("total") if isinstance(secs, dict) else None,
        length=report.get("path_length"),
        robustness=report.get("robustness"),
        output=run.out_dir,
        resumed=True,
        warnings=run.warnings,
    )


def _load_failed(run: Run) -> Outcome:
    return Outcome(
        run=run,
        status=Status.ERROR,
        reason=Reason.BAD_INPUT.value,
        message=run.error or "cannot load the mission",
        warnings=run.warnings,
    )


class Batch:
    """Runs :class:`Run` s on an :class:`Engine`; ``outcomes[i]`` fills in as runs finish."""

    def __init__(
        self,
        runs: Sequence[Run],
        engine: Engine,
        *,
        time_limit: float | None = None,
        plots: bool = False,
        resume: bool = False,
    ) -> None:
        self.runs = list(runs)
        self.engine = engine
        self.time_limit = time_limit
        self.plots = plots
        self.resume = resume
        self.outcomes: list[Outcome | None] = [None] * len(self.runs)
        self._job_runs: list[int] = []
        self.started = time.monotonic()

    def running(self) -> set[int]:
        """Indices of the runs a worker is busy with (best effort; empty on Dask)."""
        return {self._job_runs[j] for j in self.engine.running() if j < len(self._job_runs)}

    def run(self, on_done: Callable[[Outcome], None] | None = None) -> list[Outcome]:
        """Everything: broken files and resumed runs first, then the engine.  Ctrl-C aborts
        the engine (pending runs cancelled, workers stopped) and re-raises."""
        done = on_done or (lambda o: None)
        self.started = time.monotonic()
        jobs: list[dict[str, Any]] = []
        self._job_runs = []
        ok = False
        try:
            for run in self.runs:
                if run.mission is None:
                    self._finish(_load_failed(run), done)
                    continue
                if self.resume and run.out_dir is not None:
                    report = completed(run.out_dir, run.mission, run.seed)
                    if report is not None:
                        self._finish(_resumed(run, report), done)
                        continue
                jobs.append(make_job(run, time_limit=self.time_limit, plots=self.plots))
                self._job_runs.append(run.index)
            for j, res in self.engine.results(jobs):
                run = self.runs[self._job_runs[j]]
                self._finish(_from_result(run, res), done)
            ok = True
        finally:
            self.engine.close(abort=not ok)
        return [o for o in self.outcomes if o is not None]

    def _finish(self, outcome: Outcome, done: Callable[[Outcome], None]) -> None:
        self.outcomes[outcome.run.index] = outcome
        done(outcome)

    @property
    def seconds(self) -> float:
        return time.monotonic() - self.started


def run_batch(
    paths: Sequence[Path | str],
    *,
    seeds: Sequence[int] | None = None,
    out_dir: Path | str = DEFAULT_OUT,
    jobs: int | None = None,
    scheduler: str | None = None,
    time_limit: float | None = None,
    plots: bool = False,
    resume: bool = False,
    on_done: Callable[[Outcome], None] | None = None,
) -> list[Outcome]:
    """The Python API behind ``stlctl batch``: find, load, run and write; outcomes in run order."""
    out_dir = Path(out_dir)
    runs = plan_runs(find_missions(paths, exclude=out_dir), seeds, out_dir)
    engine: Engine = DaskEngine(scheduler) if scheduler else LocalEngine(jobs or default_jobs())
    return Batch(runs, engine, time_limit=time_limit, plots=plots, resume=resume).run(on_done)


# --------------------------------------------------------------------------------------------
# reports: summary, JSON, JUnit XML, exit code


def summary(outcomes: Iterable[Outcome], seconds: float | None = None) -> dict[str, Any]:
    """Counts per status (plus ``resumed``) and the exit code."""
    outs = list(outcomes)
    counts = {s.value: 0 for s in (Status.SOLVED, Status.INFEASIBLE, Status.ERROR)}
    for o in outs:
        counts[o.status.value] = counts.get(o.status.value, 0) + 1
    out: dict[str, Any] = {"runs": len(outs), **counts}
    out["resumed"] = sum(o.resumed for o in outs)
    if seconds is not None:
        out["seconds"] = round(seconds, 3)
    out["exit_code"] = exit_code(outs)
    return out


def exit_code(outcomes: Iterable[Outcome]) -> int:
    """0 when every run is solved, else 1 (2 is for a bad command line, raised earlier)."""
    return 0 if all(o.solved for o in outcomes) else 1


def batch_json(
    outcomes: Sequence[Outcome], *, seconds: float | None = None, engine: str = "local"
) -> dict[str, Any]:
    """The ``--json`` object: ``{"runs": [...], "summary": {...}, ...}``."""
    return {
        "format": JSON_FORMAT,
        "engine": engine,
        "runs": [o.to_dict() for o in outcomes],
        "summary": summary(outcomes, seconds),
    }


_XML_BAD = re.compile("[^\t\n\r\x20-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def _xml_text(s: str) -> str:
    return _XML_BAD.sub("?", s)


def junit_xml(outcomes: Sequence[Outcome], *, seconds: float | None = None) -> str:
    """JUnit XML: one ``testcase`` per run (classname = mission, name = ``seed-<n>``); a
    ``failure`` for ``infeasible``, an ``error`` for bad input or a crash."""
    outs = list(outcomes)
    fails = sum(o.status == Status.INFEASIBLE for o in outs)
    errors = sum(o.status not in (Status.SOLVED, Status.INFEASIBLE) for o in outs)
    total = seconds if seconds is not None else sum(o.seconds or 0.0 for o in outs)
    attrs = {
        "name": "stlctl batch",
        "tests": str(len(outs)),
        "failures": str(fails),
        "errors": str(errors),
        "skipped": "0",
        "time": f"{total:.3f}",
    }
    root = ET.Element("testsuites", attrs)
    suite = ET.SubElement(
        root,
        "testsuite",
        {**attrs, "timestamp": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%S")},
    )
    for o in outs:
        case = ET.SubElement(
            suite,
            "testcase",
            {
                "classname": o.run.name,
                "name": "load" if o.run.seed is None else f"seed-{o.run.seed}",
                "file": str(o.run.file),
                "time": f"{o.seconds or 0.0:.3f}",
            },
        )
        detail = o.message
        if o.failed_subtasks:
            detail += "\nfailed sub-tasks: " + ", ".join(o.failed_subtasks)
        if o.output is not None:
            detail += f"\noutput: {o.output}"
        if o.status == Status.INFEASIBLE:
            el = ET.SubElement(
                case,
                "failure",
                {"type": f"infeasible.{o.reason}", "message": _xml_text(o.message.split("\n")[0])},
            )
            el.text = _xml_text(detail)
        elif o.status != Status.SOLVED:
            el = ET.SubElement(
                case,
                "error",
                {
                    "type": f"{o.status.value}.{o.reason}",
                    "message": _xml_text(o.message.split("\n")[0]),
                },
            )
            el.text = _xml_text(detail)
        notes = [*(["resumed: complete result kept"] if o.resumed else []), *o.warnings]
        if o.output is not None:
            notes.append(f"output: {o.output}")
        if notes:
            ET.SubElement(case, "system-out").text = _xml_text("\n".join(notes))
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_text_atomic(path: Path | str, text: str) -> None:
    """Write a report file (JUnit) aside and rename it into place."""
    from stlctl.outputs import _atomic_file

    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        _atomic_file(path, text)
    except OSError as exc:
        raise BatchError(f"cannot write {path}: {exc.strerror or exc}") from None


__all__ = [
    "DEFAULT_OUT",
    "Batch",
    "BatchError",
    "DaskEngine",
    "LocalEngine",
    "Outcome",
    "Run",
    "batch_json",
    "completed",
    "default_jobs",
    "exit_code",
    "find_missions",
    "junit_xml",
    "make_job",
    "parse_seeds",
    "plan_runs",
    "run_batch",
    "run_one",
    "summary",
    "write_files",
    "write_text_atomic",
]
