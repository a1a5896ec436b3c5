"""One spelling of numbers in every JSON file: non-finite floats as strings.

JSON has no infinity; ``report.json``, ``check --json`` and the batch summary write
``"Infinity"``, ``"-Infinity"`` and ``"NaN"`` (what JavaScript's ``Number()`` and Python's
``float()`` both read back).
"""

from __future__ import annotations

import math

INFINITY = "Infinity"


def json_number(x: float, digits: int | None = None) -> float | str:
    """``x`` as a JSON value: a float (rounded to ``digits`` when given), or a string when
    it is not finite."""
    x = float(x)
    if math.isfinite(x):
        return round(x, digits) if digits is not None else x
    if math.isnan(x):
        return "NaN"
    return INFINITY if x > 0 else "-" + INFINITY


__all__ = ["INFINITY", "json_number"]
