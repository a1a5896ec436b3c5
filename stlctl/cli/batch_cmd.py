"""``stlctl batch PATHS...``: many missions x seeds for CI and sweeps (design §5).

A process pool (``-j N``) or an existing Dask cluster (``--scheduler ADDRESS``) runs the
pipeline of design §3 once per mission and seed; a live table on stderr while it runs, a
summary at the end, one ``solve``-style folder per run (``OUT/<mission>/seed-<n>/``), JUnit XML
(``--junit``) and one JSON object on stdout (``--json``).  Exit 0 when every run ends as its
mission expects (``solved``, or ``infeasible`` for ``expect: infeasible``), 1 when any does
not, 2 for a bad command line, 130 on Ctrl-C.  Plots are off unless ``--plots``.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from stlctl.cli.app import EXIT_FAIL, EXIT_INTERNAL, EXIT_OK, app, guarded, stderr, stdout
from stlctl.cli.common import Sets, TimeLimit, override_runs, parse_overrides
from stlctl.deferred import deferred
from stlctl.errors import Status

if TYPE_CHECKING:  # pragma: no cover - typing only
    from rich.table import Table
    from rich.text import Text

    from stlctl.batch import Batch, Outcome, Run

batches = deferred("stlctl.batch")
batch_report = deferred("stlctl.batch.report")
rich_live = deferred("rich.live")
rich_table = deferred("rich.table")  # rich's table only for a batch's display
rich_text = deferred("rich.text")

LIVE_ROWS = 20  # rows of the live table (running runs first, then the latest finished)
SUMMARY_ROWS = 50  # a final table longer than this lists only the runs that did not solve

_STYLE = {
    Status.SOLVED: "green",
    Status.INFEASIBLE: "magenta",
    Status.UNSOLVED: "yellow",
    Status.ERROR: "bold red",
}


def _num(x: float | str | None, fmt: str) -> str:
    if x is None:
        return "-"
    if isinstance(x, str):
        return x
    return format(x, fmt)


def _status_text(o: Outcome) -> Text:
    expected, passed = batch_report.expected, batch_report.passed
    label = o.status.value + (" (resumed)" if o.resumed else "")
    if expected(o) != Status.SOLVED:
        label += " (expected)" if passed(o) else f" (expected {expected(o).value})"
    style = "green" if passed(o) else _STYLE.get(o.status, "")
    return rich_text.Text(label, style=style)


def _note(o: Outcome, *, whole: bool = False) -> str:
    """Where a solved run went, or why a run did not solve (its first line; ``whole``: every
    line, continuation lines indented)."""
    if o.solved:
        return str(o.output) if o.output is not None else ""
    text = o.message.rstrip("\n") if whole else o.message.split("\n")[0]
    text = text.replace("\n", "\n    ")
    return f"{o.reason}: {text}" if o.reason not in ("none", "") else text


def _passed(o: Outcome) -> bool:
    return batch_report.passed(o)


def _table(rows: list[tuple[int, Outcome | None]], batch: Batch, running: set[int]) -> Table:
    table = rich_table.Table(
        box=None, pad_edge=False, show_edge=False, header_style="bold", expand=True
    )
    table.add_column("mission", no_wrap=True)
    for col in ("seed", "status", "time", "length", "robustness"):
        table.add_column(col, justify="left" if col == "status" else "right", no_wrap=True)
    table.add_column("", no_wrap=True, overflow="ellipsis", ratio=1)  # output or why not
    for i, o in rows:
        run = batch.runs[i]
        seed = "-" if run.seed is None else str(run.seed)
        if o is None:
            state = (
                rich_text.Text("running", style="cyan")
                if i in running
                else rich_text.Text("queued", style="dim")
            )
            table.add_row(run.name, seed, state, "", "", "", "")
            continue
        table.add_row(
            run.name,
            seed,
            _status_text(o),
            _num(o.seconds, ".2f") + (" s" if o.seconds is not None else ""),
            _num(o.length, ".2f"),
            _num(o.robustness, "+.4f"),
            rich_text.Text(_note(o), style="dim" if o.solved else ""),
        )
    return table


def _counts(outcomes: list[Outcome]) -> str:
    parts = []
    for status in (Status.SOLVED, Status.INFEASIBLE, Status.UNSOLVED, Status.ERROR):
        n = sum(o.status == status for o in outcomes)
        if n or status == Status.SOLVED:
            parts.append(f"[{_STYLE[status]}]{n} {status.value}[/{_STYLE[status]}]")
    unmet = sum(not _passed(o) for o in outcomes)
    expect = sum(_passed(o) and not o.solved for o in outcomes)
    if expect:
        parts.append(f"{expect} as expected")
    if unmet:
        parts.append(f"[bold]{unmet} failed[/bold]")
    resumed = sum(o.resumed for o in outcomes)
    if resumed:
        parts.append(f"{resumed} resumed")
    return ", ".join(parts)


class _Board:
    """The live view: a progress line and the running and latest runs (rich renderable)."""

    def __init__(self, batch: Batch, engine: str) -> None:
        self.batch = batch
        self.engine = engine
        self.finished: list[int] = []

    def done(self, o: Outcome) -> None:
        self.finished.append(o.run.index)

    def __rich__(self) -> Table:
        b = self.batch
        running = b.running()
        outs = [o for o in b.outcomes if o is not None]
        pending = [i for i, o in enumerate(b.outcomes) if o is None]
        pending.sort(key=lambda i: i not in running)
        show = pending[: LIVE_ROWS // 2]
        latest = self.finished[-(LIVE_ROWS - len(show)) :]
        rows = [(i, b.outcomes[i]) for i in latest] + [(i, None) for i in show]
        grid = rich_table.Table.grid()
        grid.add_row(
            rich_text.Text.from_markup(
                f"[bold]batch[/bold] {len(outs)}/{len(b.runs)} done on {self.engine}: "
                f"{_counts(outs)}  [dim]{b.seconds:.1f} s[/dim]"
            )
        )
        grid.add_row(_table(rows, b, running))
        if len(pending) > len(show):
            grid.add_row(
                rich_text.Text(f"... and {len(pending) - len(show)} more to run", style="dim")
            )
        return grid


def _line(o: Outcome) -> None:
    """One finished run as one line, its reason whole (stderr is not a terminal: CI logs)."""
    stderr.print(_status_text(o), end=" ")
    secs = "" if o.seconds is None else f" {o.seconds:.2f} s"
    stderr.print(f"{o.run.label}{secs}: {_note(o, whole=True)}", markup=False, highlight=False)


def _summary(
    batch: Batch, outcomes: list[Outcome], engine: str, out: Path, *, details: bool
) -> None:
    """The end of a batch: on a terminal (``details``) a table, then every run that did not
    end as expected with its reason; off a terminal (a CI log) no table, which the log's width
    would cut, but those runs, each on one line with its reason whole."""
    if details:
        rows = [(o.run.index, o) for o in outcomes]
        if len(rows) > SUMMARY_ROWS:
            rows = [(i, o) for i, o in rows if not _passed(o)]
        if rows:
            stderr.print(_table(rows, batch, set()))
    failed = [o for o in outcomes if not _passed(o)]
    if failed and not details:
        stderr.print(
            f"{len(failed)} of {len(outcomes)} runs did not end as expected:", markup=False
        )
    for o in failed:
        stderr.print(_status_text(o), end=" ")
        stderr.print(f"{o.run.label}: {_note(o, whole=True)}", markup=False, highlight=False)
    stderr.print(
        f"[bold]{len(outcomes)} runs[/bold]: {_counts(outcomes)} in {batch.seconds:.1f} s "
        f"({engine})",
        markup=True,
        highlight=False,
        end="",
    )
    stderr.print(f" -> {out}/", markup=False, highlight=False)


Paths = Annotated[
    list[Path], typer.Argument(help="Mission files and folders (searched recursively for *.yaml).")
]
Jobs = Annotated[
    int | None,
    typer.Option("-j", "--jobs", min=1, help="Worker processes (default: the number of cores)."),
]
Out = Annotated[Path, typer.Option("-o", "--out", help="Output folder: OUT/<mission>/seed-<n>/.")]
Junit = Annotated[
    Path | None, typer.Option("--junit", help="Write JUnit XML here (one testcase per run).")
]
AsJson = Annotated[
    bool, typer.Option("--json", help="Print one JSON object (runs, summary) on stdout.")
]
Seeds = Annotated[
    str | None,
    typer.Option(
        "--seeds", help="Seeds A..B (inclusive), N or a comma list; default: planner.seed."
    ),
]
Resume = Annotated[
    bool, typer.Option("--resume", help="Skip runs whose folder holds a verified solved result.")
]
Plots = Annotated[
    bool, typer.Option("--plots/--no-plots", help="Draw the PNG figures (default: off).")
]
Scheduler = Annotated[
    str | None,
    typer.Option(
        "--scheduler",
        help="Run on an existing Dask cluster at ADDRESS (tcp://host:port); -j is ignored.",
    ),
]
Quiet = Annotated[bool, typer.Option("-q", "--quiet", help="No table or summary.")]
Simulate = Annotated[
    bool,
    typer.Option(
        "--simulate",
        help="Run each mission x seed as `stlctl simulate` does (the closed loop) "
        "instead of solving it; the options below are simulate's.",
    ),
]
SIM = "Closed loop (--simulate)"
Noise = Annotated[
    float | None,
    typer.Option("--noise", min=0.0, help="Process noise σ per step (m and rad).",
                 rich_help_panel=SIM),
]  # fmt: skip
Delay = Annotated[
    int | None,
    typer.Option("--delay", min=0, help="Actuation delay in steps.", rich_help_panel=SIM),
]
Rate = Annotated[
    float | None,
    typer.Option("--rate", help="Replanning rate (Hz, > 0; default 5).", rich_help_panel=SIM),
]
Budget = Annotated[
    float | None,
    typer.Option("--budget", help="Seconds per replan (default 2; 0: iteration caps only).",
                 rich_help_panel=SIM),
]  # fmt: skip
Tracking = Annotated[
    str | None,
    typer.Option("--tracking", help="plan, feedback (unicycle) or auto (default).",
                 rich_help_panel=SIM),
]  # fmt: skip
Margin = Annotated[
    float | None,
    typer.Option("--margin", min=0.0, help="Planning margin (m; default: room for noise).",
                 rich_help_panel=SIM),
]  # fmt: skip
Guard = Annotated[
    float | None,
    typer.Option("--guard", min=0.0, help="Distance (m) each step keeps from the obstacles "
                 "(default: 4σ).", rich_help_panel=SIM),
]  # fmt: skip


def simulate_options(
    simulate: bool,
    *,
    noise: float | None,
    delay: int | None,
    rate: float | None,
    budget: float | None,
    tracking: str | None,
    margin: float | None,
    guard: float | None,
) -> dict[str, object] | None:
    """``--simulate``'s options (:func:`stlctl.online.files.simulate_request`), or None for a
    solve; a closed-loop option without ``--simulate`` is a bad command line."""
    from stlctl.online.files import simulate_request

    given = {"--noise": noise, "--delay": delay, "--rate": rate, "--budget": budget,
             "--tracking": tracking, "--margin": margin, "--guard": guard}  # fmt: skip
    if not simulate:
        stray = [k for k, v in given.items() if v is not None]
        if stray:
            raise batches.BatchError(f"{', '.join(stray)}: only with --simulate")
        return None
    if rate is not None and not rate > 0:
        raise batches.BatchError(f"--rate: expected a number > 0, got {rate:g}")
    if budget is not None and not budget >= 0:
        raise batches.BatchError(f"--budget: expected a number >= 0 (0: no limit), got {budget:g}")
    if tracking is not None and tracking not in ("plan", "feedback", "auto"):
        raise batches.BatchError(f"--tracking: expected plan, feedback or auto, not {tracking!r}")
    b = 2.0 if budget is None else budget
    return simulate_request(
        noise=noise or 0.0, delay=delay or 0, rate=5.0 if rate is None else rate,
        budget=b if b > 0 else None, tracking=tracking or "auto", margin=margin, guard=guard,
    )  # fmt: skip


@app.command("batch")
@guarded
def batch_cmd(
    paths: Paths,
    jobs: Jobs = None,
    out: Out = Path("out/batch"),
    junit: Junit = None,
    as_json: AsJson = False,
    seeds: Seeds = None,
    resume: Resume = False,
    time_limit: TimeLimit = None,
    sets: Sets = None,
    plots: Plots = False,
    scheduler: Scheduler = None,
    quiet: Quiet = False,
    simulate: Simulate = False,
    noise: Noise = None,
    delay: Delay = None,
    rate: Rate = None,
    budget: Budget = None,
    tracking: Tracking = None,
    margin: Margin = None,
    guard: Guard = None,
) -> None:
    """Solve (or --simulate) many missions x seeds in parallel; summary table, JUnit XML,
    JSON (design §5)."""
    sim = simulate_options(simulate, noise=noise, delay=delay, rate=rate, budget=budget,
                           tracking=tracking, margin=margin, guard=guard)  # fmt: skip
    seed_list = batches.parse_seeds(seeds) if seeds is not None else None
    files = batches.find_missions(paths, exclude=out)
    if junit is not None and junit.is_dir():
        raise batches.BatchError(f"--junit: {junit} is a folder; expected a file name")
    runs = override_runs(batches.plan_runs(files, seed_list, out), parse_overrides(sets))
    _print_warnings(runs)
    workers = jobs or batches.default_jobs()
    engine = batches.DaskEngine(scheduler) if scheduler else batches.LocalEngine(workers)
    engine_label = f"Dask at {scheduler}" if scheduler else f"{workers} local workers"
    batch = batches.Batch(
        runs, engine, time_limit=time_limit, plots=plots, resume=resume, simulate=sim
    )
    live_mode = not quiet and stderr.is_terminal
    t0 = time.perf_counter()
    outcomes = _run(batch, _Board(batch, engine_label), out, show=not quiet, live=live_mode)
    seconds = time.perf_counter() - t0
    if junit is not None:
        batches.write_text_atomic(junit, batches.junit_xml(outcomes, seconds=seconds))
    if as_json:
        obj = batches.batch_json(outcomes, seconds=seconds, engine=engine.name)
        obj["output"] = str(out)
        stdout.print_json(json.dumps(obj, allow_nan=False))
    if not quiet:
        _summary(batch, outcomes, engine_label, out, details=live_mode)
    if any(o.reason == "crash" for o in outcomes):  # a bug in a run: scripts tell it apart
        raise typer.Exit(EXIT_INTERNAL)
    raise typer.Exit(EXIT_OK if batches.exit_code(outcomes) == 0 else EXIT_FAIL)


def _print_warnings(runs: list[Run]) -> None:
    """The loading warnings of the runs, each once."""
    shown: set[str] = set()
    for run in runs:
        for w in run.warnings:
            if w not in shown:
                shown.add(w)
                stderr.print("[yellow]warning:[/yellow] ", end="", markup=True)
                stderr.print(w, markup=False, highlight=False)


def _run(batch: Batch, board: _Board, out: Path, *, show: bool, live: bool) -> list[Outcome]:
    """The batch with the live board (``live``) or one line per finished run (``show``); on
    Ctrl-C says how far it got and re-raises."""

    def on_done(o: Outcome) -> None:
        board.done(o)
        if show and not live:
            _line(o)

    try:
        if live:
            with rich_live.Live(board, console=stderr, refresh_per_second=4, transient=True):
                return batch.run(on_done)
        return batch.run(on_done)
    except KeyboardInterrupt:
        done = sum(o is not None for o in batch.outcomes)
        stderr.print(
            f"interrupted after {done} of {len(batch.runs)} runs; finished runs are in {out}/ "
            "(run again with --resume to skip them)",
            markup=False,
            highlight=False,
        )
        raise
