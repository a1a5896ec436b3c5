"""``stlctl simulate M.yaml -o DIR``: the closed loop (design "Online"), exit 0/1/2/130.

The robot model stepped with process noise and an optional actuation delay, replanning under
the remaining task (:mod:`stlctl.online`); writes a ``solve``-style folder for the *executed*
trajectory (``trajectory.json`` that ``stlctl check`` accepts, or ``rejected-trajectory.json``)
plus ``replans.json`` and the figures, whole or not at all.  ``--seeds N`` runs N seeds into
``DIR/seed-<n>/`` and prints how many ``check`` accepted.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from stlctl.cli.app import EXIT_FAIL, EXIT_OK, app, fragment_check, guarded, stderr
from stlctl.cli.common import Sets, load_mission_arg, parse_overrides
from stlctl.deferred import deferred
from stlctl.errors import StlctlError

ms = deferred("stlctl.mission")
online = deferred("stlctl.online")
team_mission = deferred("stlctl.team.mission")
outputs = deferred("stlctl.outputs")
online_files = deferred("stlctl.online.files")


def _write(sim: Any, out_dir: Path, plots: bool, request: dict[str, Any]) -> Path:
    """The folder of one simulation, whole or not at all (:mod:`stlctl.online.files`)."""
    files = online_files.simulation_files(sim, plots=plots, request=request)
    res = sim.result
    return outputs.write_folder(
        out_dir, files, solved=res.solved, mission=outputs._mission_dict(res)
    )


@app.command("simulate")
@guarded
def simulate_cmd(
    mission_file: Annotated[Path, typer.Argument(help="Mission YAML file ('-': stdin).")],
    out: Annotated[
        Path | None, typer.Option("-o", "--out", help="Output folder (default out/<name>-sim).")
    ] = None,
    noise: Annotated[
        float, typer.Option("--noise", min=0.0, help="Process noise σ per step (m and rad).")
    ] = 0.0,
    delay: Annotated[int, typer.Option("--delay", min=0, help="Actuation delay in steps.")] = 0,
    rate: Annotated[float, typer.Option("--rate", help="Replanning rate (Hz, > 0).")] = 5.0,
    budget: Annotated[
        float,
        typer.Option(
            "--budget", help="Seconds per replan (0: no wall-time limit, iteration caps only)."
        ),
    ] = 2.0,
    seed: Annotated[int, typer.Option("--seed", min=0, help="First random seed.")] = 0,
    seeds: Annotated[int, typer.Option("--seeds", min=1, help="Number of seeds to run.")] = 1,
    tracking: Annotated[
        str,
        typer.Option("--tracking", help="plan (open loop), feedback (unicycle) or auto."),
    ] = "auto",
    margin: Annotated[
        float | None,
        typer.Option("--margin", min=0.0, help="Planning margin (m; default: room for noise)."),
    ] = None,
    guard: Annotated[
        float | None,
        typer.Option(
            "--guard",
            min=0.0,
            help="Distance (m) each step keeps from the static "
            "obstacles and walls, down to a stop (default: 4σ).",
        ),
    ] = None,
    sets: Sets = None,
    no_plots: Annotated[bool, typer.Option("--no-plots", help="Do not draw figures.")] = False,
    quiet: Annotated[bool, typer.Option("-q", "--quiet", help="Only failures.")] = False,
) -> None:
    """Run the closed loop with replanning; write the executed trajectory (issue 25)."""
    if not rate > 0:  # also NaN
        raise StlctlError(f"--rate: expected a number > 0, got {rate:g}")
    if not budget >= 0:
        raise StlctlError(f"--budget: expected a number >= 0 (0: no limit), got {budget:g}")
    team = str(mission_file) != "-" and Path(mission_file).is_file()
    if team and team_mission.names_robots(mission_file):
        raise StlctlError(
            f"{mission_file}: simulate takes a one-robot mission (robot:), not a team"
        )
    mission = load_mission_arg(mission_file, parse_overrides(sets))
    if not isinstance(mission, ms.Mission):
        raise StlctlError(f"{mission_file}: simulate takes a one-robot mission (robot:)")
    fragment_check(mission, mission_file)
    tracking = online_files.resolve_tracking(tracking, mission.robot.dynamics.name)
    out_dir = out if out is not None else Path("out") / f"{mission.name}-sim"
    dirs = [out_dir] if seeds == 1 else [out_dir / f"seed-{s}" for s in range(seed, seed + seeds)]
    for d in dirs:
        outputs.check_out_dir(d)  # refuse before the work, not after
    accepted = 0
    for d, s in zip(dirs, range(seed, seed + seeds), strict=True):
        sim = online.simulate(mission, noise=noise, delay=delay, rate=rate,
                              budget=budget if budget > 0 else None,
                              seed=s, tracking=tracking, margin=margin,
                              guard=guard)  # fmt: skip
        request = online_files.simulate_request(
            noise=noise, delay=delay, rate=rate, budget=budget if budget > 0 else None,
            tracking=tracking, margin=margin, guard=guard,
        )  # fmt: skip
        _write(sim, d, plots=not no_plots, request=request)
        accepted += sim.accepted
        res = sim.result
        if not quiet or not sim.accepted:
            stderr.print(
                f"seed {s}: {res.status.value} ({len(sim.replans)} plans, "
                f"{sum(r.how == 'repair' for r in sim.replans)} repaired): {res.message} -> {d}/",
                markup=False,
                highlight=False,
            )
    if seeds > 1:
        stderr.print(f"{accepted}/{seeds} seeds accepted by check -> {out_dir}/", markup=False)
    raise typer.Exit(EXIT_OK if accepted == seeds else EXIT_FAIL)
