"""One time budget that every stage honours (decision 1, bounded search).

A :class:`Deadline` is a frozen value: the moment (on a monotonic clock) by which a solve must
end, plus the limit it was made from, for messages.  The pipeline makes one per solve and hands
it, or a share of it (:meth:`Deadline.share`), to each stage.  The clock is injectable, so
tests check the bookkeeping with a fake clock instead of timing a busy machine.  A deadline
may also carry the solve's Ctrl-C flag (:class:`stlctl.interrupt.Interrupt`): once it is set
the deadline has passed, so a stage whose loop swallowed the ``KeyboardInterrupt`` (a C
extension that checks signals and clears the error) still stops at its next check.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from stlctl.interrupt import Interrupt

Clock = Callable[[], float]


@dataclass(frozen=True)
class Deadline:
    """Ends at ``at`` on ``clock`` (``inf``: never) or when ``interrupt`` is set; ``limit``
    is the budget in seconds."""

    at: float
    limit: float
    clock: Clock = field(default=time.monotonic, repr=False, compare=False)
    interrupt: Interrupt | None = field(default=None, repr=False, compare=False)

    @classmethod
    def after(
        cls,
        seconds: float | None,
        clock: Clock = time.monotonic,
        interrupt: Interrupt | None = None,
    ) -> Deadline:
        """A deadline ``seconds`` from now; ``None``, ``0`` or ``inf`` mean no limit."""
        if seconds is None or seconds <= 0 or math.isinf(seconds):
            return cls(math.inf, math.inf, clock, interrupt)
        return cls(clock() + float(seconds), float(seconds), clock, interrupt)

    @property
    def unlimited(self) -> bool:
        return math.isinf(self.at)

    @property
    def interrupted(self) -> bool:
        """Whether the Ctrl-C flag this deadline carries is set."""
        return self.interrupt is not None and self.interrupt.requested

    def remaining(self) -> float:
        """Seconds left (``inf`` without a limit; negative once passed, or interrupted)."""
        if self.interrupted:
            return -1.0
        return math.inf if self.unlimited else self.at - self.clock()

    def expired(self) -> bool:
        return self.interrupted or (not self.unlimited and self.clock() > self.at)

    def elapsed(self) -> float:
        """Seconds since the deadline was set (``nan`` without a limit)."""
        return math.nan if self.unlimited else self.clock() - (self.at - self.limit)

    def share(self, fraction: float = 1.0, reserve: float = 0.0) -> Deadline:
        """A deadline that ends after ``fraction`` of what is left, minus ``reserve`` seconds
        kept for later work (never later than this one)."""
        if self.unlimited:
            return self
        left = max(0.0, self.remaining() - reserve) * fraction
        return Deadline(self.clock() + left, self.limit, self.clock, self.interrupt)


__all__ = ["Clock", "Deadline"]
