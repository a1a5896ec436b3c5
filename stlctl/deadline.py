"""One time budget that every stage honours (decision 1, bounded search).

A :class:`Deadline` is a frozen value: the moment (on a monotonic clock) by which a solve must
end, plus the limit it was made from, for messages.  The pipeline makes one per solve and hands
it, or a share of it (:meth:`Deadline.share`), to each stage.  The clock is injectable, so
tests check the bookkeeping with a fake clock instead of timing a busy machine.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

Clock = Callable[[], float]


@dataclass(frozen=True)
class Deadline:
    """Ends at ``at`` on ``clock`` (``inf``: never); ``limit`` is the budget in seconds."""

    at: float
    limit: float
    clock: Clock = field(default=time.monotonic, repr=False, compare=False)

    @classmethod
    def after(cls, seconds: float | None, clock: Clock = time.monotonic) -> Deadline:
        """A deadline ``seconds`` from now; ``None``, ``0`` or ``inf`` mean no limit."""
        if seconds is None or seconds <= 0 or math.isinf(seconds):
            return cls(math.inf, math.inf, clock)
        return cls(clock() + float(seconds), float(seconds), clock)

    @property
    def unlimited(self) -> bool:
        return math.isinf(self.at)

    def remaining(self) -> float:
        """Seconds left (``inf`` without a limit; negative once passed)."""
        return math.inf if self.unlimited else self.at - self.clock()

    def expired(self) -> bool:
        return not self.unlimited and self.clock() > self.at

    def elapsed(self) -> float:
        """Seconds since the deadline was set (``nan`` without a limit)."""
        return math.nan if self.unlimited else self.clock() - (self.at - self.limit)

    def share(self, fraction: float = 1.0, reserve: float = 0.0) -> Deadline:
        """A deadline that ends after ``fraction`` of what is left, minus ``reserve`` seconds
        kept for later work (never later than this one)."""
        if self.unlimited:
            return self
        left = max(0.0, self.remaining() - reserve) * fraction
        return Deadline(self.clock() + left, self.limit, self.clock)


__all__ = ["Clock", "Deadline"]
