"""The console-script entry point: Ctrl-C is exit 130 even while the commands import; a bug
anywhere (outside a command body too) is exit 3 with a short message."""

from __future__ import annotations

import atexit
import gc
import os
import sys
import threading
from pathlib import Path


def main() -> None:
    """Run the ``stlctl`` command line (design §5)."""
    # one BLAS thread: the arrays here are small, and thread start-up costs more than it saves
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    # The imports make ~10^5 long-lived objects, and every full collection walks them all: with
    # the collector off while the CLI imports, and those objects frozen out of its generations
    # after, a paper scenario's whole `solve` takes 0.03-0.05 s less (20 seeds each, measured).
    # Cycles made later are collected as usual.
    gc.disable()
    try:
        if sys.argv[1:2] == ["solve"] and not {"--no-plots", "--help", "-h"} & set(sys.argv):
            from stlctl.plot import Painter  # the figures' process loads while the CLI does

            Painter.start_early()
        from stlctl.cli import app

        gc.freeze()
        gc.enable()
        app()
    except SystemExit as done:  # how every command ends (Typer's standalone mode)
        _leave(done.code)
        raise
    except KeyboardInterrupt:  # outside a command body (a body turns it into exit 130 itself)
        sys.exit(130)
    except Exception as exc:  # a bug outside a command body (a body turns it into exit 3)
        if os.environ.get("STLCTL_DEBUG"):
            raise
        from stlctl.cli.app import EXIT_INTERNAL, internal_error

        internal_error(exc)
        sys.exit(EXIT_INTERNAL)


def _leave(code: object) -> None:
    """End the process now, with ``code``, when nothing else runs in it: stdout and stderr
    flushed, the atexit handlers run, but not the interpreter's teardown of every module and
    object, which takes 0.03-0.05 s after a ``solve`` (CasADi, IPOPT, numpy, shapely loaded;
    measured on the paper scenarios).  Returns, for the usual exit, when this is not the
    ``stlctl`` process itself (``main`` called from Python), another thread runs, the code
    is not an exit status, or flushing fails (a closed pipe: Python's own exit reports it)."""
    if not isinstance(code, int | None) or threading.active_count() != 1 or not _is_script():
        return
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except (OSError, ValueError):
        return
    atexit._run_exitfuncs()  # the drawing process's cleanup, multiprocessing's joins
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except (OSError, ValueError):
        pass
    os._exit(code or 0)


def _is_script() -> bool:
    """Whether this process is the ``stlctl`` console script or ``python -m stlctl``."""
    argv0 = Path(sys.argv[0]) if sys.argv and sys.argv[0] else None
    if argv0 is None:
        return False
    if argv0.name in ("stlctl", "stlctl.exe", "stlctl-script.py"):
        return True
    try:
        return argv0.resolve() == Path(__file__).with_name("__main__.py").resolve()
    except OSError:
        return False
