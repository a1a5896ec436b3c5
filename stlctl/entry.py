"""The console-script entry point: Ctrl-C is exit 130 even while the commands import; a bug
anywhere (outside a command body too) is exit 3 with a short message."""

from __future__ import annotations

import os
import sys


def main() -> None:
    """Run the ``stlctl`` command line (design §5)."""
    # one BLAS thread: the arrays here are small, and thread start-up costs more than it saves
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    try:
        if sys.argv[1:2] == ["solve"] and not {"--no-plots", "--help", "-h"} & set(sys.argv):
            from stlctl.plot import Painter  # the figures' process loads while the CLI does

            Painter.start_early()
        from stlctl.cli import app

        app()
    except KeyboardInterrupt:  # outside a command body (a body turns it into exit 130 itself)
        sys.exit(130)
    except Exception as exc:  # a bug outside a command body (a body turns it into exit 3)
        if os.environ.get("STLCTL_DEBUG"):
            raise
        from stlctl.cli.app import EXIT_INTERNAL, internal_error

        internal_error(exc)
        sys.exit(EXIT_INTERNAL)
