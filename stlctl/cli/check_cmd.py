"""``stlctl check TRAJ [--mission M.yaml] [--json]`` (DESIGN §5): judge a trajectory file.

Exit 0 when the trajectory satisfies the mission (robustness >= 0, no collision, inside the
workspace, and inputs/dynamics/start where given), 1 when it does not, 2 for bad input.
"""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.markup import escape
from rich.table import Table
from rich.text import Text

from stlctl.cli.app import EXIT_FAIL, EXIT_OK, app, guarded, stdout
from stlctl.errors import StlctlWarning

_SHOW = 5  # how many collisions / violations are listed by name


def _fmt_rho(x: float) -> str:
    if math.isinf(x):
        return "+inf" if x > 0 else "-inf"
    return f"{x:.6g}"


def _verdict(ok: bool) -> str:
    return "[green]ok[/green]" if ok else "[bold red]violated[/bold red]"


def _listing(items: list[dict[str, Any]], fmt: Any) -> str:
    shown = ", ".join(fmt(c) for c in items[:_SHOW])
    more = f", ... ({len(items) - _SHOW} more)" if len(items) > _SHOW else ""
    return shown + more


def _print_table(result: Any, source: str) -> None:
    from stlctl.check import BOUND_TOL, DYNAMICS_TOL, START_TOL

    table = Table(title=Text(f"check {source}"), title_justify="left")
    table.add_column("sub-task", overflow="fold")
    table.add_column("robustness", justify="right")
    table.add_column("verdict")
    for spec, rho in result.subtasks:
        table.add_row(Text(spec), _fmt_rho(rho), _verdict(rho >= 0))
    if len(result.subtasks) > 1:
        table.add_section()
        table.add_row(
            "[bold]whole spec (t = 0)[/bold]",
            _fmt_rho(result.robustness),
            _verdict(result.robustness >= 0),
        )
    stdout.print(table)
    stdout.print(
        f"samples: {result.n_samples}, period {result.tau:g} s, duration {result.duration:g} s "
        f"(spec horizon {result.horizon:g} s)"
    )
    if result.collisions:
        listed = _listing(
            list(result.collisions),
            lambda c: f"segment {c['segment']} (t = {c['t']:g}) hits obstacle {c['obstacle']}",
        )
        stdout.print(f"[bold red]collisions:[/bold red] {listed}")
    else:
        stdout.print("collisions: [green]none[/green]")
    if result.outside_workspace:
        listed = _listing(
            list(result.outside_workspace), lambda c: f"segment {c['segment']} (t = {c['t']:g})"
        )
        stdout.print(f"[bold red]workspace:[/bold red] leaves it at {listed}")
    else:
        stdout.print("workspace: [green]inside[/green]")
    if result.dynamics_error is None and result.start_error is None:
        stdout.print("inputs and dynamics: not checked (no controls given)")
    else:
        if result.bound_violations:
            listed = _listing(
                list(result.bound_violations),
                lambda c: (
                    f"step {c['step']}: {c['input']} = {c['value']:.6g} outside "
                    f"[{c['bounds'][0]:g}, {c['bounds'][1]:g}]"
                ),
            )
            stdout.print(f"[bold red]input bounds:[/bold red] {listed}")
        else:
            stdout.print(f"input bounds: [green]within[/green] (tolerance {BOUND_TOL:g})")
        if result.dynamics_error is not None:
            ok = result.dynamics_error <= DYNAMICS_TOL
            tag = "[green]eq. (23) holds[/green]" if ok else "[bold red]eq. (23) broken[/bold red]"
            stdout.print(f"dynamics: {tag} (max residual {result.dynamics_error:.3g})")
        if result.start_error is not None:
            ok = result.start_error <= START_TOL
            tag = "[green]matches[/green]" if ok else "[bold red]differs[/bold red]"
            stdout.print(f"start: {tag} (error {result.start_error:.3g})")
    if result.satisfied:
        stdout.print("[bold green]satisfied[/bold green]")
    else:
        stdout.print("[bold red]NOT satisfied:[/bold red] " + escape("; ".join(result.reasons)))


@app.command()
@guarded
def check(
    traj: Annotated[
        Path, typer.Argument(help="trajectory.json, or a CSV / JSON list of t,x,y[,theta] rows")
    ],
    mission: Annotated[
        Path | None,
        typer.Option("--mission", "-m", help="mission YAML (overrides the embedded mission)"),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="print one JSON object")] = False,
) -> None:
    """Judge a trajectory: robustness per sub-task, collisions, workspace, bounds, dynamics."""
    from stlctl.check import check_trajectory, load_trajectory
    from stlctl.team.cli import check_team_command

    if check_team_command(traj, mission, as_json):  # a team (format 2 / robot column): exits
        return
    m = None
    if mission is not None:
        from stlctl.mission import load_mission_file

        m = load_mission_file(mission)
    loaded, t, states, controls = load_trajectory(traj, m)
    result = check_trajectory(loaded, t, states, controls)
    for note in result.notes:
        warnings.warn(f"{traj}: {note}", StlctlWarning, stacklevel=2)
    if as_json:
        out = {"file": str(traj), "mission": loaded.name, **result.to_dict()}
        typer.echo(json.dumps(out, allow_nan=False))
    else:
        _print_table(result, str(traj))
    raise typer.Exit(EXIT_OK if result.satisfied else EXIT_FAIL)
