"""Command line: ``stlctl solve|simulate|check|decompose|batch|validate|schema|animate|export``."""

from __future__ import annotations

from stlctl.cli.app import Commands, app
from stlctl.entry import main as entry_main

# the module that registers each command, in the order of --help: imported when the command
# is first named (cli.app.Commands), so that `stlctl solve` imports only cli/solve_cmd
Commands.modules.update({
    "validate": "stlctl.cli.mission_cmds",
    "schema": "stlctl.cli.mission_cmds",
    "check": "stlctl.cli.check_cmd",
    "decompose": "stlctl.cli.decompose_cmd",
    "solve": "stlctl.cli.solve_cmd",
    "simulate": "stlctl.cli.simulate_cmd",
    "batch": "stlctl.cli.batch_cmd",
    "animate": "stlctl.cli.animate_cmd",
    "export": "stlctl.cli.export_cmd",
})  # fmt: skip


def main() -> None:
    """Console-script entry point (the same as :func:`stlctl.entry.main`)."""
    entry_main()


__all__ = ["app", "main"]
