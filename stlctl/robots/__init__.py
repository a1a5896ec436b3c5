"""Robot models: the dynamics the optimiser enforces and ``check`` judges.

Only the unicycle of eq. (23) exists today (:mod:`stlctl.robots.unicycle`); a second model is
a second file with the same functions.
"""

from stlctl.robots.unicycle import Unicycle, residual, simulate, warm_start

__all__ = ["Unicycle", "residual", "simulate", "warm_start"]
