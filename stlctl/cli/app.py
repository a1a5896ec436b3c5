"""The Typer application, the consoles and the error guard shared by every command.

Commands live one module per command group and register themselves on :data:`app`.  Every
command body runs inside :func:`guarded`: a :class:`~stlctl.errors.StlctlError` becomes one
message on stderr and exit code 2, Ctrl-C becomes exit code 130, any other exception (a bug)
exit code 3, and warnings are printed as ``warning: ...`` lines — never a traceback unless
``STLCTL_DEBUG=1``.  Nothing heavy is imported here (``stlctl --help`` stays fast): the rich
consoles are made on first use.
"""

from __future__ import annotations

import functools
import importlib
import os
import sys
import warnings
from collections.abc import Callable
from typing import TYPE_CHECKING, Annotated, Any, ClassVar, TypeVar

import typer
import typer.core
import typer.main

from stlctl._version import __version__
from stlctl.deferred import deferred
from stlctl.errors import FragmentError, StlctlError, StlctlWarning

if TYPE_CHECKING:  # pragma: no cover - typing only
    from rich.console import Console

rich_console = deferred("rich.console")
travel = deferred("stlctl.planner.travel")
schedule = deferred("stlctl.stl.schedule")
strengthen = deferred("stlctl.stl.strengthen")


class Commands(typer.core.TyperGroup):
    """The commands of :data:`app`, each module imported when its command is first named.

    :data:`modules` maps every command to the module that registers it, in the order of
    ``--help`` (filled by ``stlctl/cli/__init__.py``): ``stlctl solve`` imports only
    ``cli/solve_cmd`` (the other eight commands' modules and Typer's building of their
    parameters are ~35 ms CPU of every command); ``--help`` and a name that is no command
    (for "did you mean") import them all."""

    modules: ClassVar[dict[str, str]] = {}

    def list_commands(self, ctx: Any) -> list[str]:
        return list(self.modules) or super().list_commands(ctx)

    def get_command(self, ctx: Any, cmd_name: str) -> Any:
        if cmd_name not in self.commands:
            known = cmd_name in self.modules
            wanted = [self.modules[cmd_name]] if known else list(self.modules.values())
            for module in dict.fromkeys(wanted):
                importlib.import_module(module)
            for info in app.registered_commands:  # what those modules registered
                name = info.name or typer.main.get_command_name(info.callback.__name__)
                if name not in self.commands:
                    self.commands[name] = typer.main.get_command_from_info(
                        info,
                        pretty_exceptions_short=app.pretty_exceptions_short,
                        rich_markup_mode=app.rich_markup_mode,
                    )
        return self.commands.get(cmd_name)


app = typer.Typer(
    name="stlctl",
    help="Plan and control a unicycle robot under Signal Temporal Logic tasks.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    cls=Commands,
)


class _LazyConsole:
    """A rich ``Console`` made on first use (importing rich costs ~40 ms of ``--help``)."""

    def __init__(self, **kw: Any) -> None:
        self._kw = kw
        self._console: Console | None = None

    @property
    def real(self) -> Console:
        if self._console is None:
            self._console = rich_console.Console(**self._kw)
        return self._console

    def __getattr__(self, name: str) -> Any:
        return getattr(self.real, name)

    def labelled(self, label: str, style: str, message: str) -> None:
        """``label message`` as one line, the label in ``style`` and the message as it is (no
        markup, highlighting or emoji codes).  While no rich console of this stream is made and
        the stream is not a terminal, it is written as plain text, the bytes rich would write
        there (no colour, no wrapping, tabs expanded, its control codes dropped): a warning in
        a quiet run, piped, then imports no rich (~40 ms CPU of a ``solve -q``)."""
        stream = sys.stderr if self._kw.get("stderr") else sys.stdout
        plain = self._console is None and not _terminal(stream)
        if not plain:
            self.real.print(f"[{style}]{label}[/{style}] ", end="", markup=True)
            self.real.print(message, markup=False, highlight=False, emoji=False)
            return
        stream.write(f"{label} {message.translate(_RICH_DROPS).expandtabs(8)}\n")
        stream.flush()

    def __enter__(self) -> Console:  # special methods are looked up on the type (rich.live)
        return self.real.__enter__()

    def __exit__(self, *exc: Any) -> None:
        self.real.__exit__(*exc)


_RICH_DROPS = dict.fromkeys((7, 8, 11, 12, 13))
"""The control codes rich drops from text (``rich.control.strip_control_codes``)."""


def _terminal(stream: Any) -> bool:
    """Whether rich would treat ``stream`` as a terminal (colour, width): a tty, or
    ``FORCE_COLOR`` / ``TTY_COMPATIBLE=1`` set."""
    if os.environ.get("FORCE_COLOR") or os.environ.get("TTY_COMPATIBLE") == "1":
        return True
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


stdout: Console = _LazyConsole(highlight=False, soft_wrap=True)  # type: ignore[assignment]
stderr: Console = _LazyConsole(stderr=True, highlight=False, soft_wrap=True)  # type: ignore[assignment]

EXIT_OK, EXIT_FAIL, EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_INTERRUPTED = 0, 1, 2, 3, 130
INTERNAL_HINT = (
    "this is a bug in stlctl: please report it with the command and the input; "
    "STLCTL_DEBUG=1 shows the traceback"
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"stlctl {__version__}")
        raise typer.Exit(EXIT_OK)


@app.callback()
def _main(
    version: Annotated[
        bool,
        typer.Option(
            "--version", callback=_version, is_eager=True, help="Print the version and exit."
        ),
    ] = False,
) -> None:
    """Plan and control a unicycle robot under Signal Temporal Logic tasks."""


def internal_error(exc: BaseException) -> None:
    """The message of an unexpected exception (a bug): one line and the hint, no traceback."""
    error(f"internal error: {type(exc).__name__}: {exc}\n{INTERNAL_HINT}")


F = TypeVar("F", bound=Callable[..., Any])


def _pass_through() -> tuple[type[BaseException], ...]:
    """What a command body lets through to Typer: its Exit and Abort, and its usage errors.
    Typer from 0.2x carries its own copy of click (usage errors derive from
    ``typer.TyperException``) and no longer installs click; older Typer uses click itself."""
    own: tuple[type[BaseException], ...] = (typer.Exit, typer.Abort)
    base = getattr(typer, "TyperException", None)
    if base is not None:
        return (*own, base)
    click = deferred("click")  # older Typer: its dependency
    return (*own, click.exceptions.Exit, click.exceptions.Abort, click.ClickException)


_PASS_THROUGH = _pass_through()


def _show_warning(message: Warning | str, category: type[Warning], *args: Any, **kw: Any) -> None:
    stderr.labelled("warning:", "yellow", str(message))  # type: ignore[attr-defined]


def error(message: str) -> None:
    """Print one error message on stderr (no markup interpretation of the message)."""
    stderr.labelled("error:", "bold red", message)  # type: ignore[attr-defined]


def fragment_check(mission: Any, file: Any) -> list[Any]:
    """The sub-tasks of eq. (4c) that ``solve`` plans first: the spec's own, or those of its
    first strengthening (design §2).  A spec with no known strengthening is a
    :class:`FragmentError` with the file and key in front; one whose strengthenings cannot
    be scheduled at all gives a warning and no sub-tasks (``solve`` says ``unsolved``)."""
    try:
        cands = strengthen.strengthenings(mission.formula, mission.tau, travel.TravelOrder(mission))
        return list(next(iter(cands)).subtasks)
    except FragmentError as exc:
        raise FragmentError(f"{file} at 'spec': {exc}") from None
    except schedule.Unschedulable as exc:
        warnings.warn(f"{file} at 'spec': {exc.reason}", StlctlWarning, stacklevel=2)
        return []


def guarded(fn: F) -> F:
    """Run a command body with named errors -> exit 2 and Ctrl-C -> exit 130.

    Anything else is a bug in stlctl: one ``internal error`` line and exit 3, no traceback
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
            except _PASS_THROUGH:  # Exit/Abort, and usage errors (printed for us, exit 2)
                raise
            except Exception as exc:
                if os.environ.get("STLCTL_DEBUG"):
                    raise
                internal_error(exc)
                raise typer.Exit(EXIT_INTERNAL) from None
            finally:
                warnings.showwarning = old

    return wrapper  # type: ignore[return-value]
