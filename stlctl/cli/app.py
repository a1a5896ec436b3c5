"""The Typer application, the consoles and the error guard shared by every command.

Commands live one module per command group and register themselves on :data:`app`.  Every
command body runs inside :func:`guarded`: a :class:`~stlctl.errors.StlctlError` becomes one
message on stderr and exit code 2, Ctrl-C becomes exit code 130, and warnings are printed as
``warning: ...`` lines — never a traceback for bad input.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable
from typing import Any, TypeVar

import typer
from rich.console import Console

from stlctl.errors import StlctlError, StlctlWarning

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
    stderr.print(f"[yellow]warning:[/yellow] {message}", markup=True, highlight=False)


def error(message: str) -> None:
    """Print one error message on stderr (no markup interpretation of the message)."""
    stderr.print("[bold red]error:[/bold red] ", end="", markup=True)
    stderr.print(message, markup=False, highlight=False)


def guarded(fn: F) -> F:
    """Run a command body with named errors -> exit 2 and Ctrl-C -> exit 130."""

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
            finally:
                warnings.showwarning = old

    return wrapper  # type: ignore[return-value]
