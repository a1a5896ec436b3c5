"""Ctrl-C, one mechanism: record SIGINT during a block, act on it when the block ends.

Inside :func:`catch_sigint` a SIGINT sets a flag (:class:`Interrupt`) instead of raising at a
random bytecode.  Code that runs in the block — IPOPT's Python callbacks, say — asks
``if interrupt:`` to stop early.  When the block ends, ``KeyboardInterrupt`` is raised if a
SIGINT arrived, whether the block returned, raised, or swallowed a ``KeyboardInterrupt``
(CasADi turns one raised inside a callback into a solver status).  :func:`hold_sigint` is the
same for a short block that must not be cut in two (the renames that swap an output folder
in).  With ``raise_at_once`` the handler also raises ``KeyboardInterrupt`` immediately, for
code that should stop where it is; the flag still makes sure it reaches the caller.

Off the main thread, or when SIGINT is ignored (a background job), no handler is installed:
the block runs as is, and :meth:`Interrupt.set` still works.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from typing import Any


class Interrupt:
    """Whether a Ctrl-C arrived: true once :meth:`set` (the SIGINT handler calls it)."""

    __slots__ = ("_hit",)

    def __init__(self) -> None:
        self._hit = False

    def set(self) -> None:
        self._hit = True

    @property
    def requested(self) -> bool:
        return self._hit

    def __bool__(self) -> bool:
        return self._hit

    def __repr__(self) -> str:
        return f"Interrupt(requested={self._hit})"


def _current_handler() -> Any:
    """SIGINT's Python handler, or None where one cannot be installed."""
    if threading.current_thread() is not threading.main_thread():
        return None
    try:
        old = signal.getsignal(signal.SIGINT)
    except ValueError:  # pragma: no cover - embedded interpreters
        return None
    return None if old is None or old is signal.SIG_IGN else old


@contextlib.contextmanager
def catch_sigint(
    interrupt: Interrupt | None = None, *, raise_at_once: bool = False
) -> Iterator[Interrupt]:
    """Record SIGINT in the block; raise ``KeyboardInterrupt`` at its end if one arrived.

    ``interrupt`` lets a caller hand in the flag its callbacks already watch.  The previous
    handler is restored on the way out; nested blocks each re-raise in turn.
    """
    hit = interrupt if interrupt is not None else Interrupt()
    old = _current_handler()
    installed = False
    if old is not None:

        def handler(signum: int, frame: Any) -> None:
            hit.set()
            if raise_at_once:
                raise KeyboardInterrupt

        signal.signal(signal.SIGINT, handler)
        installed = True
    try:
        yield hit
    except BaseException as exc:
        if hit and not isinstance(exc, KeyboardInterrupt):
            raise KeyboardInterrupt from None
        raise
    finally:
        if installed:
            signal.signal(signal.SIGINT, old)
    if hit:
        raise KeyboardInterrupt


def hold_sigint() -> contextlib.AbstractContextManager[Interrupt]:
    """Hold Ctrl-C while a block that must not be cut in two runs; raise right after it."""
    return catch_sigint()


__all__ = ["Interrupt", "catch_sigint", "hold_sigint"]
