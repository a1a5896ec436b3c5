"""``stlctl solve M.yaml``: the whole pipeline, outputs per DESIGN §4, exit 0/1/2/130."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from stlctl.cli.app import EXIT_FAIL, EXIT_OK, app, fragment_check, guarded, stderr, stdout
from stlctl.cli.common import STAGES, Sets, TimeLimit, load_mission_arg, parse_overrides
from stlctl.cli.common import stage_option as _stage


@app.command("solve")
@guarded
def solve_cmd(
    mission_file: Annotated[Path, typer.Argument(help="Mission YAML file ('-': stdin).")],
    out: Annotated[
        Path | None, typer.Option("-o", "--out", help="Output folder (default out/<name>).")
    ] = None,
    seed: Annotated[
        int | None,
        typer.Option("--seed", min=0, help="Random seed (default: planner.seed, else 0)."),
    ] = None,
    time_limit: TimeLimit = None,
    sets: Sets = None,
    stop_after: Annotated[
        str | None,
        typer.Option(
            "--stop-after", callback=_stage, help=f"Stop after a stage: {', '.join(STAGES)}."
        ),
    ] = None,
    no_plots: Annotated[bool, typer.Option("--no-plots", help="Do not draw PNGs.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print report.json on stdout.")] = False,
    quiet: Annotated[
        bool,
        typer.Option(
            "-q",
            "--quiet",
            help="No progress display and no success line (failures still say why).",
        ),
    ] = False,
) -> None:
    """Plan, optimise and verify a trajectory for a mission (paper §3, DESIGN §3)."""
    from stlctl.errors import Reason, Status, StlctlError
    from stlctl.outputs import check_out_dir, write_result
    from stlctl.pipeline import Result, solve

    mission = load_mission_arg(mission_file, parse_overrides(sets))
    if stop_after != "parse":
        fragment_check(mission, mission_file)
    out_dir = out if out is not None else Path("out") / mission.name
    check_out_dir(out_dir)  # refuse before the work, not after
    show = not quiet and not as_json
    t0 = time.perf_counter()

    def progress(stage: str, msg: str) -> None:
        if show:
            stderr.print(
                f"[dim]{time.perf_counter() - t0:6.2f}s[/dim] [cyan]{stage:<9}[/cyan] {msg}",
                markup=True,
                highlight=False,
            )

    try:  # solve() re-raises a Ctrl-C that CasADi swallowed inside IPOPT
        result = solve(
            mission, seed=seed, time_limit=time_limit, stop_after=stop_after, progress=progress
        )
    except (StlctlError, KeyboardInterrupt):
        raise
    except Exception as exc:  # a bug: still leave report.json saying why (DESIGN §4)
        crashed = Result(
            mission,
            Status.ERROR,
            Reason.CRASH,
            f"internal error: {type(exc).__name__}: {exc}",
            mission.planner.seed if seed is None else seed,
        )
        write_result(crashed, out_dir, plots=False)
        raise
    where = write_result(result, out_dir, plots=not no_plots)
    report = result.report()
    if as_json:
        stdout.print_json(json.dumps(report))
    elif not quiet or result.status not in (Status.SOLVED, Status.STOPPED):
        if result.status == Status.SOLVED:
            stderr.print(
                f"[bold green]solved[/bold green] {escape(mission.name)}: robustness "
                f"{result.check.robustness:+.4f}, path {result.path_length:.2f} m, "
                f"{time.perf_counter() - t0:.2f} s -> {escape(str(out_dir))}/",
                markup=True,
                highlight=False,
            )
        elif result.status == Status.STOPPED:
            stderr.print(f"{result.message} -> {out_dir}/", markup=False, highlight=False)
        else:
            stderr.print(
                f"[bold red]{result.status.value}[/bold red] ({result.reason.value}): ",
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
    if result.status not in (Status.SOLVED, Status.STOPPED):
        raise typer.Exit(EXIT_FAIL)
    raise typer.Exit(EXIT_OK)
