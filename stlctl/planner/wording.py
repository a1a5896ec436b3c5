"""Numbers in the planner's and the certifier's messages."""

from __future__ import annotations


def apart(a: float, b: float, digits: int = 2, style: str = "f") -> tuple[str, str]:
    """``a`` and ``b`` printed with ``digits`` (``f``: decimals, ``g``: significant digits),
    or with more, up to 4 more, where ``digits`` prints them alike: a target 10.02 m away
    is "10.02 m, further than v_max x 20 s = 10 m", not "10 m, further than ... = 10 m"."""
    for n in range(digits, digits + 5):
        sa, sb = f"{a:.{n}{style}}", f"{b:.{n}{style}}"
        if sa != sb:
            return sa, sb
    return f"{a:.{digits}{style}}", f"{b:.{digits}{style}}"


__all__ = ["apart"]
