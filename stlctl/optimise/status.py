"""How an NLP solver run of problem (22) ended, in no solver's words (design §7).

Below both :mod:`~stlctl.optimise.problem` (whose result carries it) and
:mod:`~stlctl.optimise.solver` (the seam whose adapters map their own words to it).
"""

from __future__ import annotations

from enum import StrEnum


class SolveStatus(StrEnum):
    """How a solver run ended, in no solver's words."""

    CONVERGED = "converged"  # a (locally) optimal point to the solver's tolerance
    INFEASIBLE = "infeasible"  # the solver found no point that meets the constraints
    TIME_LIMIT = "time_limit"  # the time budget ran out first
    FAILED = "failed"  # anything else: iteration limit, numerical trouble, an exception


__all__ = ["SolveStatus"]
