"""The result folder of a team solve (docs/design.md "Teams"), written like one robot's:
``mission.yaml``, ``trajectory.json`` (``stlctl.trajectory/2``), ``plan-<robot>.json``,
``report.json`` and the figures, staged then renamed in one go
(:func:`stlctl.outputs.write_folder`)."""

from __future__ import annotations

import json
import shutil
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from stlctl.deferred import deferred
from stlctl.errors import Status
from stlctl.mission import dump_yaml
from stlctl.outputs import check_out_dir, map_files, plan_fields, write_folder
from stlctl.team.mission import team_mission_to_dict
from stlctl.team.result import TeamResult, team_report
from stlctl.team.trajio import team_trajectory_dict

if TYPE_CHECKING:
    from stlctl.plot import FigureJob, Painter

plot = deferred("stlctl.plot")  # the figures (and their drawing process) only when drawn
team_plot = deferred("stlctl.team.plot")

FIGURES = ("plan", "trajectory", "controls", "robustness")


def _json(obj: Any) -> str:
    return json.dumps(obj, allow_nan=False, separators=(",", ":")) + "\n"


def plan_dict(res: TeamResult, robot: str) -> dict[str, Any]:

    o = res.robots[robot]
    head: dict[str, Any] = {"format": "stlctl.plan/1", "robot": robot, "spec": o.spec}
    return plan_fields(head, o.plan, o.decomposition, o.corridor, o.pair_rows)


def figure_stems(res: TeamResult) -> list[str]:
    stems = ["plan"] if all(o.plan is not None for o in res.robots.values()) and res.robots else []
    if res.states is not None and res.controls is not None:
        stems += ["trajectory", "controls", "robustness"]
    return stems


def figure_job(res: TeamResult, stem: str) -> FigureJob:
    """The :class:`stlctl.plot.FigureJob` that draws figure ``stem`` of a team result."""

    if stem == "plan":
        plans = {r: o.plan.positions for r, o in res.robots.items()}
        return plot.FigureJob(stem, (res.mission, plans), {}, build=team_plot.plan_figure)
    assert res.t is not None and res.states is not None and res.controls is not None
    if stem == "trajectory":
        build = team_plot.trajectory_figure
        return plot.FigureJob(stem, (res.mission, res.states), {}, build=build)
    if stem == "robustness":
        build = team_plot.robustness_figure
        return plot.FigureJob(stem, (res.mission, res.t, res.states), {}, build=build)
    build = team_plot.controls_figure
    return plot.FigureJob(stem, (res.mission, res.t, res.controls), {}, build=build)


def draw(res: TeamResult, stem: str) -> Any:
    """The figure ``stem`` of a team result."""

    return figure_job(res, stem).figure(plot.FigureOptions())


def team_files(
    res: TeamResult,
    *,
    plots: bool = True,
    formats: Sequence[str] = ("png",),
    dpi: int = 120,
    painter: Painter | None = None,
) -> dict[str, str | bytes]:
    """File name -> contents (figures drawn, as bytes) of a team result's folder; ``painter``
    (a started :class:`stlctl.plot.Painter`) draws the figures in its own processes while
    the other files are serialised (what it does not draw is drawn here)."""

    jobs = [figure_job(res, s) for s in figure_stems(res)] if plots else []
    if painter is not None and jobs:
        painter.submit(jobs, plot.FigureOptions(dpi=dpi, formats=tuple(formats)))
    files: dict[str, str | bytes] = {"mission.yaml": dump_yaml(team_mission_to_dict(res.mission))}
    files.update(map_files(res.mission))  # an occupancy map, for `stlctl export`'s /map
    for r, o in res.robots.items():
        if o.plan is not None or o.decomposition is not None:
            files[f"plan-{r}.json"] = _json(plan_dict(res, r))
    if res.t is not None and res.states is not None:
        rejected = res.status not in (Status.SOLVED, Status.STOPPED)
        name = "rejected-trajectory.json" if rejected else "trajectory.json"
        files[name] = _json(team_trajectory_dict(res.mission, res.t, res.states, res.controls))
    if jobs:
        files.update(_figure_files(jobs, formats, dpi, painter))
    files["report.json"] = _json(res.report())
    return files


def _figure_files(
    jobs: Sequence[FigureJob], formats: Sequence[str], dpi: int, painter: Painter | None
) -> dict[str, bytes]:
    """Each job's figure in each format, as bytes: fetched from ``painter`` when it drew
    it, else drawn here (once per figure for all its formats)."""

    out: dict[str, bytes] = {}
    drawn = Path(tempfile.mkdtemp(prefix="stlctl-drawn-"))
    try:
        with plot.drawing_style():
            for job in jobs:
                fig = None
                for fmt in formats:
                    p = drawn / f"{job.stem}.{fmt}"
                    if painter is None or not painter.fetch(p.name, p):
                        fig = fig if fig is not None else job.figure(plot.FigureOptions())
                        team_plot.save(fig, p, dpi=dpi, fmt=fmt)
                    out[p.name] = p.read_bytes()
    finally:
        shutil.rmtree(drawn, ignore_errors=True)
    return out


def write_team_result(
    res: TeamResult,
    out_dir: Path | str,
    *,
    plots: bool = True,
    formats: Sequence[str] = ("png",),
    dpi: int = 120,
) -> Path:
    """Write a team result folder atomically (:func:`stlctl.outputs.write_folder`); returns
    where the report went."""

    out_dir = check_out_dir(out_dir)
    t0 = time.perf_counter()
    if not plots and "stlctl.plot.painter" not in sys.modules:  # no figures, none started:
        files = team_files(res, plots=False, formats=formats, dpi=dpi)  # no stlctl.plot import
    else:
        with plot.Painter.take_early() or plot.Painter(None) as painter:  # stlctl.entry's
            files = team_files(res, plots=plots, formats=formats, dpi=dpi, painter=painter)
    res.seconds["write"] = time.perf_counter() - t0
    files["report.json"] = _json(res.report())

    mission = team_mission_to_dict(res.mission)
    return write_folder(out_dir, dict(files), solved=res.solved, mission=mission)


__all__ = ["FIGURES", "figure_stems", "plan_dict", "team_files", "team_report", "write_team_result"]
