"""``stlctl check`` for teams (the edge: rich output, exit codes); called from the check command.

:func:`check_team_command` takes the command's arguments and, when the trajectory is a team's
(format 2, rows with a ``robot`` column) or the ``--mission`` is a team mission, judges it and
ends the command (exit 0 satisfied, 1 not, 2 bad input); otherwise it returns ``False`` and
the one-robot check runs unchanged.
"""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import typer
from rich.markup import escape
from rich.table import Table
from rich.text import Text

from stlctl.errors import StlctlWarning, TrajectoryError


def _rho(x: float) -> str:
    if math.isinf(x):
        return "+inf" if x > 0 else "-inf"
    return f"{x:.6g}"


def _verdict(ok: bool) -> str:
    return "[green]ok[/green]" if ok else "[bold red]violated[/bold red]"


def check_team_command(traj: Path, mission: Path | None, as_json: bool) -> bool:
    """Judge a team trajectory and exit, or return ``False`` for a one-robot one."""
    from stlctl.team.mission import TeamMission, is_team_file, load_any
    from stlctl.team.trajio import load_team_trajectory, sniff_team

    team_traj = sniff_team(traj)
    team_mission = mission is not None and is_team_file(mission)
    if not (team_traj or team_mission):
        return False
    m: TeamMission | None = None
    if mission is not None:
        loaded = load_any(mission)
        if not isinstance(loaded, TeamMission):
            raise TrajectoryError(
                f"{traj}: a team trajectory needs a team mission ('robots:'), but {mission} "
                "has one robot"
            )
        m = loaded
    if not team_traj:
        raise TrajectoryError(
            f"{traj}: {mission} is a team mission; expected a team trajectory "
            "(stlctl.trajectory/2, or CSV rows t, robot, x, y[, theta])"
        )
    from stlctl.cli.app import EXIT_FAIL, EXIT_OK
    from stlctl.team.check import check_team

    team, t, states, controls = load_team_trajectory(traj, m)
    result = check_team(team, t, states, controls)
    for note in result.notes:
        warnings.warn(f"{traj}: {note}", StlctlWarning, stacklevel=2)
    if as_json:
        out = {"file": str(traj), "mission": team.name, **result.to_dict()}
        typer.echo(json.dumps(out, allow_nan=False))
    else:
        _print(result, str(traj))
    raise typer.Exit(EXIT_OK if result.satisfied else EXIT_FAIL)


def _print(result: object, source: str) -> None:
    from stlctl.cli.app import stdout
    from stlctl.team.check import TeamCheckResult

    assert isinstance(result, TeamCheckResult)
    table = Table(title=Text(f"check {source} (team)"), title_justify="left")
    table.add_column("sub-task", overflow="fold")
    table.add_column("robustness", justify="right")
    table.add_column("verdict")
    for spec, rho in result.subtasks:
        table.add_row(Text(spec), _rho(rho), _verdict(rho >= 0))
    if len(result.subtasks) > 1:
        table.add_section()
        table.add_row(
            "[bold]whole spec (t = 0)[/bold]",
            _rho(result.robustness),
            _verdict(result.robustness >= 0),
        )
    stdout.print(table)
    robots = Table(title="robots", title_justify="left")
    for col in ("robot", "own spec", "collisions", "workspace", "inputs", "dynamics", "verdict"):
        robots.add_column(col)
    for name, res in result.robots.items():
        dyn = "-" if res.dynamics_error is None else f"{res.dynamics_error:.2g}"
        robots.add_row(
            name,
            _rho(res.robustness),
            str(len(res.collisions)),
            "inside" if not res.outside_workspace else f"{len(res.outside_workspace)} out",
            "-" if res.dynamics_error is None else str(len(res.bound_violations)),
            dyn,
            _verdict(res.satisfied),
        )
    stdout.print(robots)
    pairs = Table(title="pairs (closest approach, at and between samples)", title_justify="left")
    for col in ("pair", "distance", "required", "t", "verdict"):
        pairs.add_column(col)
    for p in result.pairs:
        pairs.add_row(
            f"{p.a}-{p.b}", f"{p.distance:.4g}", f"{p.required:.4g}", f"{p.t:g}", _verdict(p.ok)
        )
    stdout.print(pairs)
    c = result.closest
    if c is not None:
        stdout.print(
            f"closest pair: {c.a}-{c.b}, {c.distance:.4g} m at t = {c.t:g} s "
            f"(needs {c.required:.4g} m)"
        )
    stdout.print(
        f"samples: {result.n_samples}, period {result.tau:g} s, duration {result.duration:g} s "
        f"(spec horizon {result.horizon:g} s)"
    )
    if result.satisfied:
        stdout.print("[bold green]satisfied[/bold green]")
    else:
        stdout.print("[bold red]NOT satisfied:[/bold red] " + escape("; ".join(result.reasons)))
