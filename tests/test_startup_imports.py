"""What a one-robot ``stlctl solve`` loads (issue 21: start-up is most of a small mission's
CPU): none of the code of features the mission does not use, checked in a whole process."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CHARGER = ROOT / "missions" / "charger.yaml"

NEVER = (
    "stlctl.online",  # replanning (simulate)
    "stlctl.ros",  # bags (export, check --ros)
    "stlctl.batch",  # batch
    "stlctl.animate",  # animate
    "stlctl.team.steps",  # a team's plug-in of the stage loop
    "stlctl.team.cli",
    "stlctl.team.assign",
    "stlctl.team.priority",
    "stlctl.team.separation",
    "stlctl.optimise.fatrop",  # optimizer.solver: fatrop
    "stlctl.planner.car",  # a car's tree (bicycle)
    "stlctl.planner.curves",
    "matplotlib",
    "hypothesis",
    "dask",
    "pydantic",  # Typer's coercion, not for plain values (entry._coerce_without_pydantic)
    # the other commands (cli.app.Commands imports the one named)
    *(f"stlctl.cli.{c}" for c in ("mission_cmds", "check_cmd", "decompose_cmd")),
    *(f"stlctl.cli.{c}" for c in ("simulate_cmd", "batch_cmd", "animate_cmd", "export_cmd")),
)
"""Modules a one-robot unicycle solve never loads."""

NO_PLOTS = ("stlctl.plot", "PIL")
"""... nor with ``--no-plots``: the figures package."""

QUIET = ("rich",)
"""... nor with ``-q`` and success: nothing is shown, so no rich."""


def _loaded(tmp_path: Path, *args: str, stderr: list[str] | None = None) -> set[str]:
    """The modules of a whole ``stlctl solve`` process when it ends (``os._exit`` included:
    the atexit handlers run before it)."""
    dump = tmp_path / "modules.txt"
    code = (
        "import atexit, sys\n"
        f"sys.argv = ['stlctl', *{list(args)!r}]\n"
        f"atexit.register(lambda: open({str(dump)!r}, 'w').write('\\n'.join(sys.modules)))\n"
        "from stlctl.entry import main\n"
        "main()\n"
    )
    r = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=600, cwd=ROOT
    )
    assert r.returncode == 0, r.stderr
    if stderr is not None:
        stderr.append(r.stderr)
    return set(dump.read_text().split("\n"))


def _under(mods: set[str], names: tuple[str, ...]) -> list[str]:
    return sorted(m for m in mods if any(m == n or m.startswith(n + ".") for n in names))


def test_a_quiet_one_robot_solve_without_figures_loads_only_what_it_uses(tmp_path: Path) -> None:
    mods = _loaded(tmp_path, "solve", str(CHARGER), "--no-plots", "-q", "-o", str(tmp_path / "o"))
    assert "stlctl.pipeline" in mods and "casadi" in mods  # it did solve
    assert _under(mods, NEVER + NO_PLOTS + QUIET) == []


def test_a_shown_solve_loads_rich_but_still_no_figures(tmp_path: Path) -> None:
    mods = _loaded(tmp_path, "solve", str(CHARGER), "--no-plots", "-o", str(tmp_path / "o"))
    assert "rich.console" in mods
    assert _under(mods, NEVER + NO_PLOTS) == []


def test_a_quiet_solve_that_warns_loads_no_rich(tmp_path: Path) -> None:
    """Warnings on a piped stderr are plain lines (cli.app's ``labelled``), without rich."""
    err: list[str] = []
    outside = "obstacles=[{box: [4.4, -1.0, 5.0, 1.8]}]"
    args = ("solve", str(CHARGER), "--no-plots", "-q", "-o", str(tmp_path / "o"), "--set", outside)
    mods = _loaded(tmp_path, *args, stderr=err)
    assert err == [f"warning: {CHARGER}: obstacle obstacles[0] lies partly outside the workspace\n"]
    assert _under(mods, NEVER + NO_PLOTS + QUIET) == []


def test_a_quiet_team_solve_without_figures_loads_no_figures_rich_or_numpy_ma(
    tmp_path: Path,
) -> None:
    """A team solve, too: no figures package, no rich (nothing shown), and no ``numpy.ma``
    (``np.unique`` imports it on its first call; :func:`stlctl.optimise.rows.unique`)."""
    team = ROOT / "missions" / "teams" / "patrol-meet.yaml"
    args = ("solve", str(team), "--no-plots", "-q", "--seed", "0", "-o", str(tmp_path / "o"))
    mods = _loaded(tmp_path, *args)
    assert "stlctl.team.steps" in mods and "casadi" in mods  # it did solve, as a team
    assert _under(mods, NO_PLOTS + QUIET + ("numpy.ma", "matplotlib", "pydantic")) == []
