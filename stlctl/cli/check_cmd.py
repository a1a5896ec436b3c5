"""``stlctl check TRAJ [--mission M.yaml] [--columns ...] [--t0 first|S] [--plot PNG] [--json]``.

Exit 0 when the trajectory satisfies the mission (robustness >= 0, no collision, inside the
workspace, no avoided region crossed between samples, inputs/dynamics/start where given, and
no step faster than v_max for a file of positions only), 1 when it is violated or
inconclusive (it stops before the spec's horizon and the missing samples decide it), 2 for
bad input.  ``TRAJ`` may be ``-`` (stdin).  Design §5.

Each violated sub-task is told with the time it *fails at*: the end of the shortest prefix of
the trajectory that already makes it false whatever follows (:mod:`stlctl.stl.prefix`), e.g.
the first sample inside an avoided region for ``G !c``, the end of the window for an ``F``
never met.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path
from typing import Annotated, Any

import typer

from stlctl.cli.app import EXIT_FAIL, EXIT_OK, app, guarded, stdout
from stlctl.cli.common import load_mission_arg
from stlctl.cli.verdicts import final_line, fmt_bounds, verdict_mark
from stlctl.deferred import deferred
from stlctl.errors import StlctlWarning, TrajectoryError

checking = deferred("stlctl.check")
marks = deferred("stlctl.plot.marks")
np_ = deferred("numpy")
prefix = deferred("stlctl.stl.prefix")
rich_markup = deferred("rich.markup")
rich_table = deferred("rich.table")
rich_text = deferred("rich.text")
robustness = deferred("stlctl.stl.robustness")
ros = deferred("stlctl.ros")
ros_runs = deferred("stlctl.ros.runs")
trajio_shift = deferred("stlctl.trajio.shift")
team_cli = deferred("stlctl.team.cli")
trajio = deferred("stlctl.trajio")

T0_HELP = (
    "shift the file's times: 'first' makes the first sample t = 0, a number of seconds is "
    "subtracted from every t (e.g. the epoch timestamps of a ROS bag export)"
)
"""``--t0``'s help (parsed by :func:`stlctl.trajio.shift.parse_t0`, applied by the readers)."""

_SHOW = 5  # how many collisions / violations are listed by name


def _listing(items: list[dict[str, Any]], fmt: Any) -> str:
    shown = ", ".join(fmt(c) for c in items[:_SHOW])
    more = f", ... ({len(items) - _SHOW} more)" if len(items) > _SHOW else ""
    return shown + more


def _at(t: float | None, crossed: float | None = None) -> str:
    """``t = 3 s``, or the crossing between samples when it comes first."""
    if crossed is not None and (t is None or crossed < t):
        return f"t = {crossed:g} s (between samples)"
    return "" if t is None else f"t = {t:g} s"


def _print_table(result: Any, source: str, extra: dict[str, Any]) -> None:
    fails = extra["fails_at"]
    table = rich_table.Table(title=rich_text.Text(f"check {source}"), title_justify="left")
    table.add_column("sub-task", overflow="fold")
    table.add_column("robustness", justify="right")
    table.add_column("verdict")
    table.add_column("fails at", justify="right")

    rows = zip(result.subtasks, result.subtask_intervals, fails, strict=True)
    for (spec, rho), (lo, hi), at in rows:
        crossed = result.crossed_at(spec)
        word = "violated" if crossed is not None else prefix.verdict_of(lo, hi)
        table.add_row(
            rich_text.Text(spec), fmt_bounds(rho, lo, hi), verdict_mark(word), _at(at, crossed)
        )
    if len(result.subtasks) > 1:
        table.add_section()
        table.add_row(
            "[bold]whole spec (t = 0)[/bold]",
            fmt_bounds(result.robustness, *result.spec_bounds),
            verdict_mark("violated" if result.avoidance else result.spec_verdict),
            _at(extra["spec_fails_at"], extra["spec_crossed_at"]),
        )
    stdout.print(table)
    stdout.print(
        f"samples: {result.n_samples}, period {result.tau:g} s, duration {result.duration:g} s "
        f"(spec horizon {result.horizon:g} s)"
    )
    _print_geometry(result, extra.get("moving", 0))
    _print_inputs(result, extra["fast_steps"], extra["model"])
    stdout.print(final_line(extra["verdict"], extra["reasons"]))


def _print_geometry(result: Any, moving: int = 0) -> None:
    """Collisions with obstacles, the workspace boundary (footprint included) and avoided
    regions crossed between samples."""

    if result.collisions:
        listed = _listing(
            list(result.collisions),
            lambda c: f"segment {c['segment']} (t = {c['t']:g}) hits obstacle {c['obstacle']}",
        )
        stdout.print(f"[bold red]collisions:[/bold red] {listed}")
    else:
        stdout.print("collisions: [green]none[/green]")
    if result.moving_collisions:
        listed = _listing(
            list(result.moving_collisions),
            lambda c: f"{c['obstacle']} at t = {c['t']:.4g} s ({c['depth']:.3g} m deep)",
        )
        stdout.print(f"[bold red]moving obstacles (at and between samples):[/bold red] {listed}")
    elif moving:
        stdout.print("moving obstacles: [green]clear[/green]")
    if result.outside_workspace:
        listed = _listing(
            list(result.outside_workspace), lambda c: f"segment {c['segment']} (t = {c['t']:g})"
        )
        stdout.print(f"[bold red]workspace:[/bold red] leaves it at {listed}")
    else:
        stdout.print("workspace: [green]inside[/green]")
    if result.avoidance:
        listed = _listing(
            list(result.avoidance),
            lambda c: (
                f"segment {c['segment']} (t = {c['t']:g}) enters {c['region']} at "
                f"t = {c['enters']:g} s"
            ),
        )
        stdout.print(
            f"[bold red]avoided regions (between samples):[/bold red] {rich_markup.escape(listed)}"
        )


def dynamics_words(model: str, ok: bool) -> str:
    """The dynamics line's verdict naming the robot ``model`` (the unicycle's is eq. 23)."""
    eq = " (eq. 23)" if model == "unicycle" else ""
    return f"dynamics of the {model}{eq} " + ("hold" if ok else "do not hold")


def _print_inputs(result: Any, fast: list[dict[str, Any]], model: str) -> None:
    """Input bounds, the ``model``'s step (eq. 23 for the unicycle) and the start; without
    controls, speeds from positions."""

    if result.dynamics_error is None and result.start_error is None:
        stdout.print("inputs and dynamics: not checked (no controls given)")
        if fast:
            listed = _listing(
                fast, lambda c: f"step {c['step']} (t = {c['t']:g}) at {c['speed']:.4g} m/s"
            )
            stdout.print(
                f"[bold red]speed:[/bold red] faster than v_max = {fast[0]['v_max']:g} m/s at "
                + rich_markup.escape(listed)
            )
        else:
            stdout.print("speed (from positions): [green]within v_max[/green]")
    else:
        if result.bound_violations:
            listed = _listing(
                list(result.bound_violations),
                lambda c: (
                    f"step {c['step']}: {c.get('input') or c.get('state')} = {c['value']:.6g} "
                    "outside "
                    f"[{c['bounds'][0]:g}, {c['bounds'][1]:g}]"
                ),
            )
            stdout.print(f"[bold red]input bounds:[/bold red] {listed}")
        else:
            stdout.print(f"input bounds: [green]within[/green] (tolerance {checking.BOUND_TOL:g})")
        if result.dynamics_error is not None:
            ok = result.dynamics_error <= checking.DYNAMICS_TOL
            words = dynamics_words(model, ok)
            tag = f"[green]{words}[/green]" if ok else f"[bold red]{words}[/bold red]"
            stdout.print(f"{tag} (max residual {result.dynamics_error:.3g})")
        if result.start_error is not None:
            ok = result.start_error <= checking.START_TOL
            tag = "[green]matches[/green]" if ok else "[bold red]differs[/bold red]"
            stdout.print(f"start: {tag} (error {result.start_error:.3g})")


def failure_times(traj: Any, result: Any) -> tuple[list[float | None], float | None]:
    """When each violated top-level sub-task (and the whole spec) fails, in seconds
    (``None``: it is not violated); see :func:`stlctl.stl.prefix.failure_sample`.  A
    trajectory that stops short is judged with the missing samples unknown."""

    dt, n = result.tau, result.n_samples
    formula = checking.monitored_formula(traj.mission, dt)
    total = max(n, checking.samples_needed(formula, dt))
    atom = prefix.padded(
        robustness.atom_signals_from_regions(traj.mission.regions, traj.states[:, :2]), n, total
    )
    subs = checking.top_level_subtasks(formula) if len(result.subtasks) > 1 else (formula,)
    times: list[float | None] = []
    for sub, bounds in zip(subs, result.subtask_intervals, strict=True):
        k = (
            prefix.failure_sample(sub, atom, total, dt, n)
            if prefix.verdict_of(*bounds) == "violated"
            else None
        )
        times.append(None if k is None else round(k * dt, 12))
    failed = [t for t in times if t is not None]
    return times, (min(failed) if failed and result.spec_verdict == "violated" else None)


def _heading_along_path(states: Any) -> Any:
    """``(N, 3)`` states for drawing: a missing heading is taken along the path."""

    if states.shape[1] == 3:
        return states
    d = np_.diff(states, axis=0)
    th = np_.arctan2(d[:, 1], d[:, 0]) if len(d) else np_.zeros(0)
    th = np_.concatenate([th, th[-1:] if len(th) else [0.0]])
    return np_.column_stack([states, th])


@app.command()
@guarded
def check(
    traj: Annotated[
        Path,
        typer.Argument(
            help="trajectory.json, or a CSV / JSON list of t,x,y[,theta] rows ('-': stdin)"
        ),
    ],
    mission: Annotated[
        Path | None,
        typer.Option("--mission", "-m", help="mission YAML (overrides the embedded mission)"),
    ] = None,
    columns: Annotated[
        str | None,
        typer.Option(
            "--columns",
            metavar="t=COL,x=COL,...",
            help="the file's names of the columns (CSV) or keys (JSON rows), e.g. "
            "t=time,x=px,y=py,theta=yaw",
        ),
    ] = None,
    t0: Annotated[
        str | None,
        typer.Option("--t0", metavar="first|SECONDS", help=T0_HELP),
    ] = None,
    plot: Annotated[
        Path | None,
        typer.Option("--plot", metavar="PNG", help="draw the trajectory over the map here"),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="print one JSON object")] = False,
    topic: Annotated[
        list[str],
        typer.Option(
            "--topic",
            metavar="TOPIC|ROBOT=TOPIC",
            help="a ROS bag's pose topic (Odometry, PoseStamped, PoseWithCovarianceStamped, "
            "tf); a team: ROBOT=TOPIC for each robot",
        ),
    ] = [],  # noqa: B006 - Typer's repeatable option
    frame: Annotated[
        list[str],
        typer.Option(
            "--frame",
            metavar="FRAME|ROBOT=FRAME",
            help="the robot's tf child frame for a tf topic (default base_link, ROBOT/base_link)",
        ),
    ] = [],  # noqa: B006 - Typer's repeatable option
) -> None:
    """Judge a trajectory: robustness per sub-task and when it fails, collisions, speed, inputs.

    The verdict is satisfied, violated or inconclusive (the trajectory stops before the
    spec's horizon and the missing samples decide it); only satisfied exits 0."""

    if mission is not None and str(mission) == "-" and str(traj) == "-":
        raise TrajectoryError("only one of the trajectory and --mission can be read from stdin")

    bag = ros.is_bag(traj)
    if bag and ros_runs.check_team_bag(traj, mission, topic, frame, t0, as_json, plot):  # exits
        return
    if not bag:
        ros_runs.refuse_bag_options(traj, topic, frame)
    shift = trajio_shift.parse_t0(t0) if t0 is not None else None
    if not bag and team_cli.check_team_command(traj, mission, as_json, shift, plot):  # exits
        return
    cols = trajio.parse_columns(columns) if columns is not None else None
    m = None
    if mission is not None:
        m = load_mission_arg(mission)
    if bag:
        tr = ros_runs.bag_trajectory(traj, m, topic, frame, t0, columns=columns)
    else:
        tr = trajio.read_trajectory(traj, m, columns=cols, t0=shift)
    result = checking.check_trajectory(*tr.loaded())
    fast = trajio.fast_steps(tr.mission, tr.raw_t, tr.raw_xy) if tr.controls is None else []
    times, spec_at = failure_times(tr, result)
    reasons = list(result.reasons)
    if fast:
        reasons.append(f"{len(fast)} step(s) faster than v_max = {fast[0]['v_max']:g} m/s")
    verdict = "violated" if fast else result.verdict
    satisfied = verdict == "satisfied"
    for note in (*tr.notes, *result.notes):
        warnings.warn(f"{tr.name}: {note}", StlctlWarning, stacklevel=2)
    if plot is not None:
        failed = [  # the time the table says: a crossing between samples when it comes first
            (s, min(x for x in (at, result.crossed_at(s)) if x is not None))
            for (s, _), at in zip(result.subtasks, times, strict=True)
            if at is not None or result.crossed_at(s) is not None
        ]
        states = _heading_along_path(tr.states)
        marks.plot_check(
            tr.mission,
            tr.t,
            states,
            plot,
            collisions=result.collisions,
            failures=failed,
            moving=result.moving_collisions,
        )
    extra = {
        "verdict": verdict,
        "satisfied": satisfied,
        "reasons": reasons,
        "fails_at": times,
        "spec_fails_at": spec_at,
        "spec_crossed_at": min((c["enters"] for c in result.avoidance), default=None),
        "fast_steps": fast,
        "model": tr.mission.robot.dynamics.name,
        "moving": len(tr.mission.moving_obstacles),
    }
    if as_json:
        d = result.to_dict()
        for sub, at in zip(d["subtasks"], times, strict=True):
            sub["fails_at"] = at
        d.update(
            verdict=verdict, satisfied=satisfied, reasons=reasons, fails_at=spec_at, fast_steps=fast
        )
        d["notes"] = [*tr.notes, *d["notes"]]
        out = {"file": tr.name, "mission": tr.mission.name, **d}
        if plot is not None:
            out["plot"] = str(plot)
        typer.echo(json.dumps(out, allow_nan=False))
    else:
        _print_table(result, tr.name, extra)
        if plot is not None:
            stdout.print(f"plot: {plot}", markup=False, highlight=False)
    raise typer.Exit(EXIT_OK if satisfied else EXIT_FAIL)
