"""Command line: ``stlctl solve|check|decompose|batch|validate|schema`` (DESIGN §5)."""

from __future__ import annotations

import sys

from stlctl.cli.app import app

# each module registers its commands on `app`; missing ones are added as they are built
for _mod in ("mission_cmds", "check_cmd", "decompose_cmd", "solve_cmd", "batch_cmd", "animate_cmd"):
    try:
        __import__(f"stlctl.cli.{_mod}")
    except ModuleNotFoundError as _exc:  # pragma: no cover - only while a module is absent
        if _exc.name != f"stlctl.cli.{_mod}":
            raise


def main() -> None:
    """Console-script entry point."""
    try:
        app()
    except KeyboardInterrupt:  # pragma: no cover - Ctrl-C outside a command body
        sys.exit(130)


__all__ = ["app", "main"]
