"""The Typer application, the consoles and the error guard shared by every command.

Commands live one module per command group and register themselves on :data:`app`.  Every
command body runs inside :func:`guarded`: a :class:`~stlctl.errors.StlctlError` becomes one
message on stderr and exit code 2, Ctrl-C becomes exit code 130, and warnings are printed as
``warning: ...`` lines — never a traceback for bad input.
"""

from __future__ import annotations

import functools
import os
import warnings
from collections.abc import Callable
from typing import Any, TypeVar

import click
import typer
from rich.console import Console

from stlctl.errors import FragmentError, StlctlError, StlctlWarning

app = typer.Typer(
    name="stlctl",
    help="Plan and control a unicycle robot under Signal Temporal Logic tasks.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

stdout = Console(highlight=False, soft_wrap=True)
stderr = Console(stderr=True, highlight=False, soft_wrap=True)

EXIT_OK, EXIT_FAIL, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130

F = TypeVar("F", bound=Callable[..., Any])


def _show_warning(message: Warning | str, category: type[Warning], *args: Any, **kw: Any) -> None:
    stderr.print("[yellow]warning:[/yellow] ", end="", markup=True)
    stderr.print(str(message), markup=False, highlight=False)


def error(message: str) -> None:
    """Print one error message on stderr (no markup interpretation of the message)."""
    stderr.print("[bold red]error:[/bold red] ", end="", markup=True)
    stderr.print(message, markup=False, highlight=False)


def fragment_check(mission: Any, file: Any) -> list[Any]:
    """The sub-tasks of eq. (4c); a :class:`FragmentError` gets the file and key in front."""
    from stlctl.stl.fragment import subtasks

    try:
        return subtasks(mission.formula, mission.tau)
    except FragmentError as exc:
        raise FragmentError(f"{file} at 'spec': {exc}") from None


def guarded(fn: F) -> F:
    """Run a command body with named errors -> exit 2 and Ctrl-C -> exit 130.

    Anything else is a bug in stlctl: one ``internal error`` line and exit 1, no traceback
    (``STLCTL_DEBUG=1`` re-raises it to show the traceback).
    """

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        with warnings.catch_warnings():
            warnings.simplefilter("always", StlctlWarning)
            old = warnings.showwarning
            warnings.showwarning = _show_warning  # type: ignore[assignment]
            try:
                return fn(*args, **kwargs)
            except StlctlError as exc:
                error(str(exc))
                raise typer.Exit(EXIT_BAD_INPUT) from None
            except KeyboardInterrupt:
                error("interrupted")
                raise typer.Exit(EXIT_INTERRUPTED) from None
            except (typer.Exit, typer.Abort, click.exceptions.Exit, click.exceptions.Abort):
                raise
            except click.ClickException:  # usage errors: click prints them, exit 2
                raise
            except Exception as exc:
                if os.environ.get("STLCTL_DEBUG"):
                    raise
                error(
                    f"internal error: {type(exc).__name__}: {exc}\n"
                    "this is a bug in stlctl; set STLCTL_DEBUG=1 to see the traceback"
                )
                raise typer.Exit(EXIT_FAIL) from None
            finally:
                warnings.showwarning = old

    return wrapper  # type: ignore[return-value]
