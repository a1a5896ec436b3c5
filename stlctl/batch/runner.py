"""Running a batch (the parent): resume, jobs out to an engine, folders written from the
results, one :class:`Outcome` per run.

The parent writes each run's folder ``OUT/<mission name>/seed-<n>/`` with the staging+rename
scheme of :mod:`stlctl.outputs`: a folder is there whole or not at all, also after Ctrl-C.
``resume`` skips a run whose folder holds a complete result (:func:`completed`).
"""

from __future__ import annotations

import json
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from stlctl.batch.engines import DaskEngine, Engine, LocalEngine
from stlctl.batch.runs import DEFAULT_OUT, Run, default_jobs, find_missions, make_job, plan_runs
from stlctl.errors import Reason, Status, StlctlError


def write_files(
    out_dir: Path | str,
    files: dict[str, str | bytes],
    *,
    solved: bool,
    mission: dict[str, Any] | None,
) -> Path:
    """Write one run's folder from its file contents (:func:`stlctl.outputs.write_folder`:
    a failure keeps an earlier solved result only when it is one of ``mission``)."""
    from stlctl.outputs import write_folder

    return write_folder(out_dir, files, solved=solved, mission=mission)


def completed(
    out_dir: Path | str,
    mission: dict[str, Any],
    seed: int | None,
    simulate: dict[str, Any] | None = None,
) -> dict | None:
    """The ``report.json`` of a complete, verified result in ``out_dir``, else ``None``.

    Complete means: ``report.json`` says ``solved`` (with ``seed``), ``trajectory.json`` loads
    with its embedded mission, that mission is ``mission`` (normalised), and ``check`` finds
    the trajectory satisfying (robustness >= 0, no collision, bounds, eq. (23)); and the run
    was of the same kind: a closed loop with the same options (``report.json``'s
    ``simulate``: ``simulate``, its tracking resolved for the mission's model) or a solve
    (no ``simulate``).
    """
    folder = Path(out_dir)
    try:
        report = json.loads((folder / "report.json").read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(report, dict) or report.get("status") != Status.SOLVED.value:
        return None
    if seed is not None and report.get("seed") != seed:
        return None
    if report.get("simulate") != _asked(simulate, mission):
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            verdict = _verdict(folder / "trajectory.json", mission)
        except (StlctlError, OSError, ValueError):
            return None
    return report if verdict else None


def _asked(simulate: dict[str, Any] | None, mission: dict[str, Any]) -> dict[str, Any] | None:
    """The closed loop's options as its ``report.json`` records them (tracking resolved)."""
    if simulate is None:
        return None
    from stlctl.online.files import resolve_tracking

    model = str((mission.get("robot") or {}).get("model", ""))
    try:
        return {**simulate, "tracking": resolve_tracking(str(simulate["tracking"]), model)}
    except StlctlError:
        return {**simulate}  # a tracking the model cannot take: never resumed (it errs)


def _verdict(traj: Path, mission: dict[str, Any]) -> bool:
    """Whether ``traj`` embeds ``mission`` (normalised;
    :func:`stlctl.outputs.same_mission_trajectory`) and ``check`` (the team check for a
    team) accepts it."""
    from stlctl.outputs import same_mission_trajectory
    from stlctl.team.mission import is_team_mapping

    loaded = same_mission_trajectory(traj, mission)
    if loaded is None:
        return False
    emb, t, states, controls = loaded
    if is_team_mapping(mission):
        from stlctl.team.check import check_team

        return bool(check_team(emb, t, states, controls).satisfied)
    from stlctl.check import check_trajectory

    return bool(check_trajectory(emb, t, states, controls).satisfied)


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
        solved = status == Status.SOLVED
        output = write_files(run.out_dir, res["files"], solved=solved, mission=run.mission)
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
        simulate: dict[str, Any] | None = None,
    ) -> None:
        self.runs = list(runs)
        self.simulate = simulate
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
                    report = completed(run.out_dir, run.mission, run.seed, self.simulate)
                    if report is not None:
                        self._finish(_resumed(run, report), done)
                        continue
                jobs.append(
                    make_job(
                        run, time_limit=self.time_limit, plots=self.plots, simulate=self.simulate
                    )
                )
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
    simulate: dict[str, Any] | None = None,
) -> list[Outcome]:
    """The Python API behind ``stlctl batch``: find, load, run and write; outcomes in run order.
    ``simulate``: run each as ``stlctl simulate`` does with these options
    (:func:`stlctl.online.files.simulate_request`) instead of solving it."""
    out_dir = Path(out_dir)
    runs = plan_runs(find_missions(paths, exclude=out_dir), seeds, out_dir)
    engine: Engine = DaskEngine(scheduler) if scheduler else LocalEngine(jobs or default_jobs())
    batch = Batch(
        runs, engine, time_limit=time_limit, plots=plots, resume=resume, simulate=simulate
    )
    return batch.run(on_done)
