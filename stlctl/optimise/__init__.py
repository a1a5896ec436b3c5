"""Problem (22) in CasADi + IPOPT: the unicycle (23) through the corridor and the pairs.

Decision variables are the states ``x_k = (px, py, theta)``, ``k = 0..K``, and the controls
``u_k = (v, omega)``, ``k = 0..K-1`` (multiple shooting over the Euler unicycle, eq. 23).
The cost is eq. (22a) with squared weighted norms (docs/design.md, decision 6), the input
bounds of (5b)-(5e) are variable bounds, the heading is free.  The corridor (22c: both ends
of every segment in its cell, decision 3) and the pairs (22d) are linear rows on the
positions: axis-aligned rows become variable bounds, the others one constant sparse matrix.

One job a module:

- :mod:`~stlctl.optimise.problem`: the problem and result values, cost (22a), warm start;
- :mod:`~stlctl.optimise.rows`: the rows of (22c)-(22d), on the fine and a coarse grid;
- :mod:`~stlctl.optimise.oracle`: f, g and their derivatives in numpy, over all steps at once;
- :mod:`~stlctl.optimise.casadi_bridge`: the oracle as CasADi Functions;
- :mod:`~stlctl.optimise.ipopt`: IPOPT's options and one run of it;
- :mod:`~stlctl.optimise.coarse`: the coarse-to-fine start;
- :mod:`~stlctl.optimise.driver`: :func:`optimise`, which decides between runs and checks.

Eq. (23) itself lives in :mod:`stlctl.robots.unicycle`.  CasADi is imported lazily.
"""

from stlctl.optimise.casadi_bridge import nlp_functions
from stlctl.optimise.coarse import COARSE_MIN_K, COARSE_STRIDE, FINE_MU_INIT, refine
from stlctl.optimise.driver import ipopt_deadline, optimise
from stlctl.optimise.ipopt import IpoptRun, ipopt_options, run_ipopt
from stlctl.optimise.oracle import NLPOracle
from stlctl.optimise.problem import (
    BUILD_SECONDS_PER_STEP,
    FEAS_TOL,
    RESIM_TOL,
    SUCCESS_STATUSES,
    TIME_UP,
    OptimiseProblem,
    OptimiseResult,
    cost_22a,
    warm_start,
)
from stlctl.optimise.rows import Split, coarse_grid, coarse_rows, linear_rows, split_rows
from stlctl.robots.unicycle import Unicycle, simulate

__all__ = [
    "BUILD_SECONDS_PER_STEP",
    "COARSE_MIN_K",
    "COARSE_STRIDE",
    "FEAS_TOL",
    "FINE_MU_INIT",
    "RESIM_TOL",
    "SUCCESS_STATUSES",
    "TIME_UP",
    "IpoptRun",
    "NLPOracle",
    "OptimiseProblem",
    "OptimiseResult",
    "Split",
    "Unicycle",
    "coarse_grid",
    "coarse_rows",
    "cost_22a",
    "ipopt_deadline",
    "ipopt_options",
    "linear_rows",
    "nlp_functions",
    "optimise",
    "refine",
    "run_ipopt",
    "simulate",
    "split_rows",
    "warm_start",
]
