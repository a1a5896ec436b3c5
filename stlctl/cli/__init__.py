"""Command line: ``stlctl solve|check|decompose|batch|validate|schema|animate|export``."""

from __future__ import annotations

from stlctl.cli.app import app

# each module registers its commands on `app`; missing ones are added as they are built
for _mod in (
    "mission_cmds",
    "check_cmd",
    "decompose_cmd",
    "solve_cmd",
    "batch_cmd",
    "animate_cmd",
    "export_cmd",
):
    try:
        __import__(f"stlctl.cli.{_mod}")
    except ModuleNotFoundError as _exc:  # pragma: no cover - only while a module is absent
        if _exc.name != f"stlctl.cli.{_mod}":
            raise


def main() -> None:
    """Console-script entry point (the same as :func:`stlctl.entry.main`)."""
    from stlctl.entry import main as entry_main

    entry_main()


__all__ = ["app", "main"]
