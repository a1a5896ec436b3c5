"""``stlctl check`` for teams (the edge: rich output, exit codes); called from the check command.

:func:`check_team_command` takes the command's arguments and, when the trajectory is a team's
(format 2, rows with a ``robot`` column) or the ``--mission`` is a team mission, judges it and
ends the command (exit 0 satisfied, 1 not, 2 bad input); otherwise it returns ``False`` and
the one-robot check runs unchanged.
"""

from __future__ import annotations

import json
import warnings
from collections.abc import Mapping
from pathlib import Path

import typer

from stlctl.cli.verdicts import final_line, fmt_bounds
from stlctl.cli.verdicts import fmt_rho as _rho
from stlctl.cli.verdicts import verdict_mark as _verdict
from stlctl.deferred import deferred
from stlctl.errors import StlctlWarning, TrajectoryError
from stlctl.progress import Event, StageFinished, StageStarted
from stlctl.team.mission import TeamMission

# rich only for what is shown: a quiet solve that succeeds prints nothing (no rich loaded)
markup = deferred("rich.markup")
rich_table = deferred("rich.table")
rich_text = deferred("rich.text")


def check_team_command(
    traj: Path, mission: Path | None, as_json: bool, t0: object = None, plot: Path | None = None
) -> bool:
    """Judge a team trajectory and exit, or return ``False`` for a one-robot one; ``t0`` is a
    parsed ``--t0`` (:func:`stlctl.trajio.shift.parse_t0`); ``plot`` a PNG to draw."""
    from stlctl.team.mission import is_team_file, load_any
    from stlctl.team.trajio import read_team_trajectory, sniff_team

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
    from stlctl.team.check import check_team

    (team, t, states, controls), read_notes = read_team_trajectory(traj, m, t0)  # type: ignore[arg-type]
    result = check_team(team, t, states, controls)
    report(team, t, states, result, str(traj), list(read_notes), as_json=as_json, plot=plot)
    return True  # pragma: no cover - report exits


def report(
    team: TeamMission,
    t: object,
    states: object,
    result: object,
    source: str,
    notes: list[str],
    *,
    as_json: bool,
    plot: Path | None,
) -> None:
    """Print a team's verdict (the table, or ``--json``), draw ``--plot`` and exit (0 when
    satisfied, 1 otherwise): each violated sub-task with the time it fails at."""
    from stlctl.cli.app import EXIT_FAIL, EXIT_OK, stdout
    from stlctl.team.check import TeamCheckResult, failure_times

    assert isinstance(result, TeamCheckResult)
    assert isinstance(states, Mapping)
    for note in (*notes, *result.notes):
        warnings.warn(f"{source}: {note}", StlctlWarning, stacklevel=2)
    times, spec_at = failure_times(team, states, result)
    if plot is not None:
        from stlctl.stl.fragment import conjuncts
        from stlctl.team import plot as team_plot
        from stlctl.team.atoms import robots_of

        robots = [sorted(robots_of(f)) for f in conjuncts(team.formula)]
        failed = [
            (spec, at, who)
            for (spec, _), at, who in zip(result.subtasks, times, robots, strict=True)
            if at is not None
        ]
        team_plot.plot_check(
            team,
            t,  # type: ignore[arg-type]
            states,
            plot,
            collisions={r: res.collisions for r, res in result.robots.items()},
            pairs=result.pairs,
            failures=failed,
        )
    if as_json:
        d = result.to_dict()
        for sub, at in zip(d["subtasks"], times, strict=True):
            sub["fails_at"] = at
        d["fails_at"] = spec_at
        d["notes"] = [*notes, *d["notes"]]
        out = {"file": source, "mission": team.name, **d}
        if plot is not None:
            out["plot"] = str(plot)
        typer.echo(json.dumps(out, allow_nan=False))
    else:
        _print(result, source, times, spec_at)
        if plot is not None:
            stdout.print(f"plot: {plot}", markup=False, highlight=False)
    raise typer.Exit(EXIT_OK if result.satisfied else EXIT_FAIL)


def _print(
    result: object,
    source: str,
    times: list[float | None] | None = None,
    spec_at: float | None = None,
) -> None:
    from stlctl.cli.app import stdout
    from stlctl.team.check import TeamCheckResult

    assert isinstance(result, TeamCheckResult)
    table = rich_table.Table(title=rich_text.Text(f"check {source} (team)"), title_justify="left")
    table.add_column("sub-task", overflow="fold")
    table.add_column("robustness", justify="right")
    table.add_column("verdict")
    table.add_column("fails at")
    from stlctl.stl.prefix import verdict_of

    crossed = {c["spec"] for c in result.avoidance}
    at = times if times is not None else [None] * len(result.subtasks)
    for (spec, rho), (lo, hi), when in zip(
        result.subtasks, result.subtask_intervals, at, strict=True
    ):
        word = "violated" if spec in crossed else verdict_of(lo, hi)
        table.add_row(rich_text.Text(spec), fmt_bounds(rho, lo, hi), _verdict(word), _when(when))
    if len(result.subtasks) > 1:
        table.add_section()
        table.add_row(
            "[bold]whole spec (t = 0)[/bold]",
            fmt_bounds(result.robustness, *result.spec_bounds),
            _verdict("violated" if crossed else result.spec_verdict),
            _when(spec_at),
        )
    stdout.print(table)
    robots = rich_table.Table(title="robots", title_justify="left")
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
            _verdict(res.verdict),
        )
    stdout.print(robots)
    pairs = rich_table.Table(
        title="pairs (closest approach, at and between samples)", title_justify="left"
    )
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
    if result.avoidance:
        first = result.avoidance[0]
        stdout.print(
            f"[bold red]avoided regions (between samples):[/bold red] {len(result.avoidance)} "
            f"segment(s), first {markup.escape(first['region'])} entered at "
            f"t = {first['enters']:g} s"
        )
    stdout.print(final_line(result.verdict, result.reasons))


def _when(t: float | None) -> str:
    return "" if t is None else f"t = {t:g} s"


# ------------------------------------------------------------------------------ validate


def team_summary(m: object) -> dict[str, object]:
    """The facts ``validate`` shows for a team, one JSON-friendly object (with the split)."""
    from stlctl.team.assign import assign
    from stlctl.team.mission import team_mission_to_dict

    assert isinstance(m, TeamMission)
    return {
        "valid": True,
        "file": m.source,
        "name": m.name,
        "tau": m.tau,
        "horizon": m.horizon,
        "K": m.K,
        "robots": {
            r: {"start": list(rb.start), "v_max": rb.v_max, "radius": rb.radius}
            for r, rb in m.robots.items()
        },
        "separation": m.separation,
        "obstacles": len(m.obstacles),
        "regions": list(m.regions),
        "spec": str(m.formula),
        "split": assign(m).to_dict(),
        "mission": team_mission_to_dict(m),
    }


def print_team_summary(m: object) -> None:
    """``validate``'s human output for a team: one line per fact, one per robot."""
    from stlctl.cli.app import stdout
    from stlctl.team.assign import assign

    assert isinstance(m, TeamMission)
    head = rich_text.Text.assemble(("ok ", "bold green"), (m.name, "bold"), (" (team)", ""))
    if m.source:
        head.append(f"  ({m.source})", style="dim")
    stdout.print(head)
    rows = [
        ("tau", f"{m.tau:g} s"),
        ("horizon", f"{m.horizon:g} s, K = {m.K} steps"),
        ("robots", f"{len(m.robots)}: {', '.join(m.names)}, separation {m.separation:g} m"),
    ]
    for r, rb in m.robots.items():
        s = rb.start
        rows.append(
            (
                f"  {r}",
                f"start ({s[0]:g}, {s[1]:g}, {s[2]:.4g}), v_max {rb.v_max:g}, radius {rb.radius:g}",
            )
        )
    rows += [
        ("obstacles", str(len(m.obstacles))),
        ("regions", ", ".join(m.regions) or "none"),
        ("spec", str(m.formula)),
    ]
    a = assign(m)
    for r, f in a.formulas().items():
        rows.append((f"task {r}", f))
    for alloc, i in zip(a.allocations, a.choice, strict=True):
        others = ", ".join(o.robot for o in alloc.options[i + 1 :]) or "none"
        rows.append(("allocate", f"{alloc.source} -> {alloc.options[i].robot} (then {others})"))
    for joint, i in zip(a.joints, a.joint_choice, strict=True):
        what = "until time" if joint.kind.value == "U" else "common time"
        rows.append(("joint", f"{joint.source}: {what} {joint.times[i]:g} s"))
    for key, value in rows:
        stdout.print(rich_text.Text.assemble((f"  {key:<10} ", "bold"), value))


def solve_team_command(
    mission_file: Path | TeamMission,
    *,
    out: Path | None,
    seed: int | None,
    time_limit: float | None,
    stop_after: str | None,
    plots: bool,
    formats: tuple[str, ...],
    dpi: int,
    as_json: bool,
    quiet: bool,
) -> int:
    """``stlctl solve`` of a team mission (a file, or one already loaded, e.g. from stdin
    with ``--set``): solve, write the folder, print; the exit code."""
    import time

    from stlctl.cli.app import EXIT_FAIL, EXIT_OK, stderr, stdout
    from stlctl.errors import Status
    from stlctl.team.mission import load_any
    from stlctl.team.outputs import write_team_result
    from stlctl.team.steps import solve_team

    team = mission_file if isinstance(mission_file, TeamMission) else load_any(mission_file)
    assert isinstance(team, TeamMission)
    out_dir = out if out is not None else Path("out") / team.name
    from stlctl.outputs import check_out_dir

    check_out_dir(out_dir)
    t0 = time.perf_counter()
    show = not quiet and not as_json

    def say(event: Event) -> None:
        if show and not isinstance(event, StageStarted | StageFinished):
            stderr.print(
                f"[dim]{time.perf_counter() - t0:6.2f}s[/dim] [cyan]{event.stage:<9}[/cyan] "
                f"{markup.escape(event.text())}",
                markup=True,
                highlight=False,
            )

    res = solve_team(team, seed=seed, time_limit=time_limit, stop_after=stop_after, progress=say)
    plots = plots and stop_after not in ("parse", "decompose")
    where = write_team_result(res, out_dir, plots=plots, formats=formats, dpi=dpi)
    report = res.report()
    ok = res.status in (Status.SOLVED, Status.STOPPED)
    if as_json:
        stdout.print_json(json.dumps(report))
    elif res.status == Status.SOLVED and not quiet:
        closest = res.check.closest if res.check is not None else None
        gap = (
            ""
            if closest is None
            else (f", closest pair {closest.a}-{closest.b} {closest.distance:.3f} m")
        )
        stderr.print(
            f"[bold green]solved[/bold green] {markup.escape(team.name)} "
            f"({len(team.robots)} robots): "
            f"robustness {res.check.robustness:+.4f}{gap}, "  # type: ignore[union-attr]
            f"{time.perf_counter() - t0:.2f} s -> {markup.escape(str(out_dir))}/",
            markup=True,
            highlight=False,
        )
    elif res.status == Status.STOPPED and not quiet:
        stderr.print(f"{res.message} -> {out_dir}/", markup=False, highlight=False)
    elif not ok:
        why = f"certificate: {res.certificate.kind}" if res.certificate else res.reason.value
        stderr.print(f"[bold red]{res.status.value}[/bold red] ({why}): ", end="", markup=True)
        stderr.print(f"{res.message} -> {where}", markup=False, highlight=False)
    return EXIT_OK if ok else EXIT_FAIL
