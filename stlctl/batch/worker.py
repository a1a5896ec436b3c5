"""The worker of a batch: one job (plain data) in, one result (plain data) out.

The same :func:`run_one` runs in the local process pool and on Dask workers, so both engines
give byte-identical ``trajectory.json`` for the same mission and seed (decision 8).
"""

from __future__ import annotations

import signal
import tempfile
import time
import traceback
import warnings
from pathlib import Path
from typing import Any

from stlctl.batch.runs import JOB_FORMAT
from stlctl.errors import FragmentError, Reason, Status, StlctlError, StlctlWarning

RESULT_FORMAT = "stlctl.batch.result/1"


def _draw_png(result: Any, name: str) -> bytes:
    from stlctl.outputs import draw_figure

    with tempfile.TemporaryDirectory(prefix="stlctl-plot-") as tmp:
        path = Path(tmp) / name
        draw_figure(result, name, path)
        return path.read_bytes()


def error_result(job: dict[str, Any], reason: Reason, message: str, seconds: float = 0.0) -> dict:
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
            out = error_result(job, Reason.BAD_INPUT, where + str(exc))
        except StlctlError as exc:
            out = error_result(job, Reason.BAD_INPUT, str(exc))
        except Exception as exc:
            tb = traceback.format_exception(exc)
            out = error_result(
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

    if job.get("simulate") is not None:
        if is_team_mapping(job["mission"]):
            raise StlctlError(
                f"{job.get('source') or 'mission'}: --simulate takes a one-robot mission "
                "(robot:), not a team"
            )
        return _run_simulate(job)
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
    length = result.path_length
    return _result_dict(
        result,
        files,
        length=None if length is None else round(length, 6),
        failed_subtasks=list(result.failed_subtasks),
    )


def _run_simulate(job: dict[str, Any]) -> dict[str, Any]:
    """:func:`_run_one` for ``batch --simulate``: the closed loop of ``stlctl simulate``
    (:func:`stlctl.online.simulate`) with the job's ``simulate`` options, its folder as
    ``simulate`` writes it (:mod:`stlctl.online.files`); a ``time_limit`` is the first
    plan's (``planner.time_limit``), each replan has the ``budget``."""
    from dataclasses import replace

    from stlctl.mission import load_mission
    from stlctl.online import simulate
    from stlctl.online.files import resolve_tracking, simulation_files

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StlctlWarning)
        mission = load_mission(job["mission"], source=job.get("source"))
    if job.get("time_limit") is not None:
        limit = float(job["time_limit"])
        mission = replace(mission, planner=replace(mission.planner, time_limit=limit))
    opts = dict(job["simulate"])
    tracking = resolve_tracking(str(opts["tracking"]), mission.robot.dynamics.name)
    request = {**opts, "tracking": tracking}
    sim = simulate(mission, noise=float(opts["noise"]), delay=int(opts["delay"]),
                   rate=float(opts["rate"]), budget=opts["budget"], seed=job.get("seed") or 0,
                   tracking=tracking, margin=opts["margin"], guard=opts["guard"])  # fmt: skip
    files: dict[str, Any] = dict(
        simulation_files(sim, plots=bool(job.get("plots")), request=request)
    )
    for name, content in list(files.items()):
        if callable(content):
            files[name] = _draw_with(content, name)
    result = sim.result
    length = result.path_length
    return _result_dict(
        result,
        files,
        length=None if length is None else round(length, 6),
        failed_subtasks=list(result.failed_subtasks),
    )


def _draw_with(draw: Any, name: str) -> bytes:
    with tempfile.TemporaryDirectory(prefix="stlctl-plot-") as tmp:
        path = Path(tmp) / name
        draw(path)
        return path.read_bytes()


def _run_team(job: dict[str, Any]) -> dict[str, Any]:
    """:func:`_run_one` for a team mission (stlctl.team.steps)."""
    from stlctl.team.mission import load_team_mission
    from stlctl.team.outputs import team_files
    from stlctl.team.steps import solve_team

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StlctlWarning)
        team = load_team_mission(job["mission"], source=job.get("source"))
    result = solve_team(team, seed=job.get("seed"), time_limit=job.get("time_limit"))
    files = team_files(result, plots=bool(job.get("plots")))
    return _result_dict(result, files, length=None, failed_subtasks=[])


def _result_dict(
    result: Any, files: dict[str, Any], *, length: float | None, failed_subtasks: list[str]
) -> dict[str, Any]:
    """The plain result of a solved-or-not run (a ``pipeline`` or a team ``Result``)."""
    report = result.report()
    return {
        "format": RESULT_FORMAT,
        "status": result.status.value,
        "reason": result.reason.value,
        "message": result.message,
        "seed": result.seed,
        "length": length,
        "robustness": report["robustness"],
        "failed_subtasks": failed_subtasks,
        "report": report,
        "files": files,
    }


def worker_init() -> None:
    """Pool workers leave Ctrl-C to the parent, which shuts the pool down."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
