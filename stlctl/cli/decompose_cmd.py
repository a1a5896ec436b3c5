"""``stlctl decompose M.yaml [--json]``: the breakpoints, local UATIs and local tasks (§3.1)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from stlctl.cli.app import app, fragment_check, guarded, stdout
from stlctl.cli.common import Sets, load_mission_arg, parse_overrides

SHOWN = 10
"""Strengthenings ``decompose --json`` lists (the first is the one decomposed)."""


def _strengthenings(mission: Any) -> list[dict[str, Any]]:
    """The first :data:`SHOWN` strengthenings ``solve`` would try, in order."""
    import itertools

    from stlctl.stl.schedule import Unschedulable
    from stlctl.stl.strengthen import strengthenings

    try:
        cands = strengthenings(mission.formula, mission.tau)
        return [c.to_dict() for c in itertools.islice(cands, SHOWN)]
    except Unschedulable as exc:
        return [{"unschedulable": exc.reason}]


@app.command("decompose")
@guarded
def decompose_cmd(
    mission_file: Annotated[Path, typer.Argument(help="Mission YAML file ('-': stdin).")],
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    sets: Sets = None,
) -> None:
    """Decompose the mission's STL task along time into local tasks (paper §3.1)."""
    from rich.table import Table

    from stlctl.decompose import decompose

    mission = load_mission_arg(mission_file, parse_overrides(sets))
    d = decompose(fragment_check(mission, mission_file))
    if as_json:
        out = {"mission": mission.name, "spec": str(mission.formula), **d.to_dict()}
        out["strengthenings"] = _strengthenings(mission)
        stdout.print_json(json.dumps(out))
        return
    sec = d.seconds
    stdout.print(f"[bold]{mission.name}[/bold]: {mission.formula}", markup=True)
    stdout.print(
        f"horizon {d.horizon:g} s, tau {d.tau:g} s, K = {d.K} steps; breakpoints "
        + "("
        + ", ".join(f"{sec(x):g}" for x in d.breakpoints)
        + ")"
    )
    sub = Table(title="sub-tasks and ATIs (eq. 4)", title_justify="left")
    sub.add_column("sub-task")
    sub.add_column("form")
    sub.add_column("ATI")
    sub.add_column("from")
    for s in d.subtasks:
        sub.add_row(str(s), s.kind.value, d.describe_interval(s.ati), s.source)
    stdout.print(sub)
    table = Table(title="local tasks (eqs. 8-17)", title_justify="left")
    table.add_column("Ψ")
    table.add_column("local UATI")
    table.add_column("local sub-tasks S_ı")
    for lt in d.local_tasks:
        table.add_row(
            str(lt.index + 1),
            d.describe_interval(lt.interval),
            "\n".join(str(s) for s in lt.subtasks) or "-",
        )
    stdout.print(table)
    if d.fsets:
        fs = Table(title="split eventually sub-tasks, the sets D_n (eq. 14)", title_justify="left")
        fs.add_column("n")
        fs.add_column("from")
        fs.add_column("pieces (the last one is planned unless an earlier one is met)")
        for i, f in enumerate(d.fsets, 1):
            fs.add_row(str(i), f.source, ", ".join(str(p) for p in f.pieces))
        stdout.print(fs)
