"""``stlctl solve M.yaml``: the whole pipeline, outputs per design §4, exit 0/1/2/130.

On a terminal a live line on stderr shows the stage, the plan and local task, the attempts
and the elapsed time; elsewhere (a CI log) one line per finished stage.  The figures are drawn
by a process started before the solve (:class:`stlctl.plot.Painter`), so that importing
matplotlib overlaps the work.
"""

from __future__ import annotations

import contextlib
import time
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from stlctl.cli.app import EXIT_FAIL, EXIT_OK, app, guarded, stderr, stdout
from stlctl.cli.common import STAGES, Sets, TimeLimit, load_mission_arg, parse_overrides
from stlctl.cli.common import stage_option as _stage
from stlctl.deferred import deferred
from stlctl.errors import FragmentError, Reason, Status, StlctlError
from stlctl.progress import (
    Attempt,
    Checked,
    Decomposed,
    Event,
    Optimised,
    PlanSampled,
    StageFinished,
    StageStarted,
)

if TYPE_CHECKING:  # pragma: no cover - typing only
    from rich.console import Console
    from rich.text import Text

ms = deferred("stlctl.mission")
outputs = deferred("stlctl.outputs")
pipeline = deferred("stlctl.pipeline")
plot = deferred("stlctl.plot")
team_cli = deferred("stlctl.team.cli")
team_mission = deferred("stlctl.team.mission")
rich_markup = deferred("rich.markup")  # rich only for what is shown: none in a quiet solve
rich_text = deferred("rich.text")

# The stage that runs after the pipeline reported one (it reports a stage when it ends).
_AFTER = {
    "decompose": "sample",
    "sample": "stitch",
    "stitch": "corridor",
    "corridor": "optimise",
    "optimise": "check",
    "check": "plot",
}


class Progress:
    """What ``solve`` is doing, from the pipeline's typed events (:mod:`stlctl.progress`).

    A :class:`~stlctl.progress.Decomposed` event gives the number of local tasks, an
    :class:`~stlctl.progress.Attempt` the local task and attempt (the live line only); any
    other event but a stage's start or end is a stage's report: the display shows the stage
    that runs next, a :class:`~stlctl.progress.PlanSampled` starts a new plan, an
    :class:`~stlctl.progress.Optimised` that did not converge or a
    :class:`~stlctl.progress.Checked` not satisfied means a re-plan.  On a terminal
    (``live``) a spinner line is redrawn with the elapsed time; each report is also printed
    as one line (the only output off a terminal).
    """

    def __init__(self, console: Console, *, show: bool, live: bool | None = None) -> None:
        self.console = console
        self.show = show
        self._live = live
        self.t0 = time.perf_counter()
        self.stage = "decompose"
        self.plan = 1
        self.tasks: int | None = None
        self.task: int | None = None
        self.attempt: int | None = None
        self._status: Any = None

    # the pipeline's callback
    def __call__(self, event: Event) -> None:
        if isinstance(event, StageStarted | StageFinished):
            return
        if isinstance(event, Attempt):
            self.task, self.tasks, self.attempt = event.task, event.tasks, event.attempt
            self._refresh()
            return
        if isinstance(event, Decomposed) and not event.robots:
            self.tasks = event.local_tasks
        stage = event.stage
        if isinstance(event, PlanSampled) and self.stage != "sample":
            self.plan += 1  # a re-plan the display did not see coming (corridor)
        nxt = _AFTER.get(stage, stage)
        if isinstance(event, Optimised) and not event.converged:
            nxt = "sample"
        if isinstance(event, Checked) and not event.satisfied:
            nxt = "sample"
        if nxt == "sample" and stage != "decompose":
            self.plan += 1
        if nxt == "sample":
            self.task = self.attempt = None
        self.stage = nxt
        self._log(stage, event.text())
        self._refresh()

    def begin(self, stage: str, msg: str = "") -> None:
        """A stage of ``solve`` itself (``plot``, ``write``) starts."""
        self.stage = stage
        if msg:
            self._log(stage, msg)
        self._refresh()

    @property
    def live(self) -> bool:
        """On a terminal; the console is asked only when shown (a quiet solve makes none)."""
        return bool(self.console.is_terminal) if self._live is None else self._live

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.t0

    def line(self) -> Text:
        """The live line: elapsed, stage, plan, local task i/n, attempt."""
        parts = [self.stage]
        if self.plan > 1:
            parts.append(f"plan {self.plan}")
        if self.stage == "sample" and self.tasks:
            parts.append(
                f"local task {self.task}/{self.tasks}" if self.task else f"{self.tasks} local tasks"
            )
        if self.stage == "sample" and self.attempt:
            parts.append(f"attempt {self.attempt}")
        text = rich_text.Text(f"{self.elapsed:6.2f}s ", style="dim")
        text.append(parts[0], style="cyan")
        if len(parts) > 1:
            text.append("  " + " · ".join(parts[1:]))
        return text

    def __rich__(self) -> Text:
        return self.line()

    def _log(self, stage: str, msg: str) -> None:
        if self.show:
            said = rich_markup.escape(msg)
            self.console.print(
                f"[dim]{self.elapsed:6.2f}s[/dim] [cyan]{stage:<9}[/cyan] {said}",
                markup=True,
                highlight=False,
            )

    def _refresh(self) -> None:
        if self._status is not None:
            self._status.update(self)

    @contextlib.contextmanager
    def running(self) -> Any:
        """The live spinner line while the body runs (only when shown on a terminal)."""
        if not (self.show and self.live):
            yield self
            return
        with self.console.status(self, spinner="dots", refresh_per_second=10) as status:
            self._status = status
            try:
                yield self
            finally:
                self._status = None


MissionFile = Annotated[Path, typer.Argument(help="Mission YAML file ('-': stdin).")]
Out = Annotated[
    Path | None, typer.Option("-o", "--out", help="Output folder (default out/<name>).")
]
Seed = Annotated[
    int | None,
    typer.Option("--seed", min=0, help="Random seed (default: planner.seed, else 0)."),
]
StopAfter = Annotated[
    str | None,
    typer.Option("--stop-after", callback=_stage, help=f"Stop after a stage: {', '.join(STAGES)}."),
]
NoPlots = Annotated[bool, typer.Option("--no-plots", help="Do not draw figures.")]
Formats = Annotated[
    str,
    typer.Option("--format", help="Figure formats, a comma list of png, pdf, svg (e.g. png,pdf)."),
]
Dpi = Annotated[int, typer.Option("--dpi", min=20, max=1200, help="Resolution of PNG figures.")]
NoTitle = Annotated[bool, typer.Option("--no-title", help="Figures without a title (for papers).")]
AsJson = Annotated[bool, typer.Option("--json", help="Print report.json on stdout.")]
Quiet = Annotated[
    bool,
    typer.Option(
        "-q", "--quiet", help="No progress display and no success line (failures still say why)."
    ),
]


@app.command("solve")
@guarded
def solve_cmd(
    mission_file: MissionFile,
    out: Out = None,
    seed: Seed = None,
    time_limit: TimeLimit = None,
    sets: Sets = None,
    stop_after: StopAfter = None,
    no_plots: NoPlots = False,
    formats: Formats = "png",
    dpi: Dpi = 120,
    no_title: NoTitle = False,
    as_json: AsJson = False,
    quiet: Quiet = False,
) -> None:
    """Plan, optimise and verify a trajectory for a mission (paper §3, design §3)."""
    # the figures package only for figures (or a --format to check): none for --no-plots
    plots = not no_plots and stop_after not in ("parse", "decompose")
    figures = _figure_options(formats, dpi, no_title) if plots or formats != "png" else None
    if _is_team_file(mission_file, sets):  # a team mission (robots:): stlctl.team
        raise typer.Exit(team_cli.solve_team_command(
            mission_file, out=out, seed=seed, time_limit=time_limit, stop_after=stop_after,
            plots=not no_plots, formats=figures.formats if figures is not None else ("png",),
            dpi=dpi, as_json=as_json, quiet=quiet,
        ))  # fmt: skip
    # started first: Python and matplotlib load in it while the mission loads and solves
    painter = plot.Painter.take() if plots else contextlib.nullcontext(None)
    with painter as p:
        mission = load_mission_arg(mission_file, parse_overrides(sets))
        if not isinstance(mission, ms.Mission):  # a team from stdin or after --set
            raise typer.Exit(team_cli.solve_team_command(
                mission, out=out, seed=seed, time_limit=time_limit, stop_after=stop_after,
                plots=not no_plots, formats=figures.formats if figures is not None else ("png",),
                dpi=dpi, as_json=as_json, quiet=quiet,
            ))  # fmt: skip
        out_dir = out if out is not None else Path("out") / mission.name
        outputs.check_out_dir(out_dir)  # refuse before the work, not after
        progress = Progress(stderr, show=not quiet and not as_json)
        with progress.running():
            try:  # the loop's strengthenings tell a spec with none (not fragment_check again)
                result = _solve(mission, out_dir, seed, time_limit, stop_after, progress)
            except FragmentError as exc:
                raise FragmentError(f"{mission_file} at 'spec': {exc}") from None
            where = outputs.write_result(
                result, out_dir, plots=plots, figures=figures, painter=p, progress=progress.begin
            )
    done = result.status in (Status.SOLVED, Status.STOPPED)
    if as_json:  # what was written, with the plot and write seconds
        stdout.print_json(Path(where).read_text())
    elif not quiet or not done:
        _say(result, mission.name, out_dir, where, progress.elapsed)
    raise typer.Exit(EXIT_OK if done else EXIT_FAIL)


def _figure_options(formats: str, dpi: int, no_title: bool) -> Any:
    """The :class:`stlctl.plot.FigureOptions` of ``--format``, ``--dpi`` and ``--no-title``
    (a bad format is an error)."""
    return plot.FigureOptions(dpi=dpi, formats=plot.parse_formats(formats), title=not no_title)


def _is_team_file(mission_file: Path, sets: list[str] | None) -> bool:
    """A team mission file (``robots:``), read as one only without ``--set``."""
    return (
        str(mission_file) != "-"
        and not sets
        and Path(mission_file).is_file()
        and team_mission.names_robots(mission_file)
    )


def _solve(
    mission: Any,
    out_dir: Path,
    seed: int | None,
    time_limit: float | None,
    stop_after: str | None,
    progress: Progress,
) -> Any:
    """:func:`stlctl.pipeline.solve`; a crash still leaves ``report.json`` saying why
    (design §4), then re-raises."""
    try:  # solve() re-raises a Ctrl-C that CasADi swallowed inside IPOPT
        return pipeline.solve(
            mission, seed=seed, time_limit=time_limit, stop_after=stop_after, progress=progress
        )
    except (StlctlError, KeyboardInterrupt):
        raise
    except Exception as exc:  # a bug: still leave report.json saying why (design §4)
        crashed = pipeline.Result(
            mission,
            Status.ERROR,
            Reason.CRASH,
            f"internal error: {type(exc).__name__}: {exc}",
            mission.planner.seed if seed is None else seed,
        )
        outputs.write_result(crashed, out_dir, plots=False)
        raise


def _say(result: Any, name: str, out_dir: Path, where: Path | str, elapsed: float) -> None:
    """The last line(s) on stderr: solved (robustness, length, time), stopped, or why not."""
    if result.status == Status.SOLVED:
        stderr.print(
            f"[bold green]solved[/bold green] {rich_markup.escape(name)}: robustness "
            f"{result.check.robustness:+.4f}, path {result.path_length:.2f} m, "
            f"{elapsed:.2f} s -> {rich_markup.escape(str(out_dir))}/",
            markup=True,
            highlight=False,
        )
    elif result.status == Status.STOPPED:
        stderr.print(f"{result.message} -> {out_dir}/", markup=False, highlight=False)
    else:
        cert = getattr(result, "certificate", None)
        why = f"certificate: {cert.kind}" if cert is not None else result.reason.value
        stderr.print(
            f"[bold red]{result.status.value}[/bold red] ({why}): ",
            end="",
            markup=True,
        )
        stderr.print(f"{result.message} -> {where}", markup=False, highlight=False)
        if result.failed_subtasks:
            stderr.print(
                "failed sub-tasks: " + ", ".join(result.failed_subtasks),
                markup=False,
                highlight=False,
            )
