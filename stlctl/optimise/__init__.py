"""Problem (22) in CasADi + IPOPT or FATROP: a robot model through the corridor and pairs.

Decision variables are the states ``x_k``, ``k = 0..K``, and the controls ``u_k``, ``k =
0..K-1``, of the mission's robot model (:class:`stlctl.robots.base.Dynamics`: the unicycle's
``(px, py, theta)`` and ``(v, omega)`` of eq. 23 by default; multiple shooting over its
Euler step).  The cost is eq. (22a) with squared weighted norms, ``R`` per state and ``Q``
per control (docs/design.md, decision 6); the model's input bounds (5b)-(5e) and state
bounds (a double integrator's velocities) are variable bounds, a heading is free.  The
corridor (22c: both ends of every segment in its cell, decision 3) and the pairs (22d) are
linear rows on the positions (the first two states of every model): axis-aligned rows become
variable bounds, the others one constant sparse matrix.

One job a module:

- :mod:`~stlctl.optimise.problem`: the problem and result values, cost (22a), warm start;
- :mod:`~stlctl.optimise.rows`: the rows of (22c)-(22d), on the fine and a coarse grid;
- :mod:`~stlctl.optimise.oracle`: f, g and their derivatives in numpy, over all steps at once;
- :mod:`~stlctl.optimise.casadi_bridge`: the oracle as CasADi Functions;
- :mod:`~stlctl.optimise.solver`: the solver seam, ``solve(program, start, deadline)`` with
  a neutral :class:`SolveStatus`;
- :mod:`~stlctl.optimise.ipopt`: the IPOPT adapter, its options and one run of it;
- :mod:`~stlctl.optimise.fatrop`: the FATROP adapter, problem (22) stage by stage;
- :mod:`~stlctl.optimise.coarse`: the coarse-to-fine start, with any solver;
- :mod:`~stlctl.optimise.driver`: :func:`optimise`, which decides between runs and checks.

The models live in :mod:`stlctl.robots` (eq. 23 in :mod:`stlctl.robots.unicycle`).  CasADi
is imported lazily.
"""

from stlctl.optimise.casadi_bridge import nlp_functions
from stlctl.optimise.coarse import COARSE_STRIDE, refine
from stlctl.optimise.driver import ipopt_deadline, optimise, solver_deadline, solver_for
from stlctl.optimise.ipopt import COARSE_MIN_K, FINE_MU_INIT, IpoptRun, ipopt_options, run_ipopt
from stlctl.optimise.oracle import NLPOracle
from stlctl.optimise.problem import (
    BUILD_SECONDS_PER_STEP,
    FEAS_TOL,
    RESIM_TOL,
    OptimiseProblem,
    OptimiseResult,
    cost_22a,
)
from stlctl.optimise.rows import Split, coarse_grid, coarse_rows, linear_rows, split_rows
from stlctl.optimise.solver import NLPSolver, Program, SolverRun, SolveStatus, Start
from stlctl.optimise.warm import warm_start
from stlctl.robots.unicycle import Unicycle, simulate

__all__ = [
    "BUILD_SECONDS_PER_STEP",
    "COARSE_MIN_K",
    "COARSE_STRIDE",
    "FEAS_TOL",
    "FINE_MU_INIT",
    "RESIM_TOL",
    "IpoptRun",
    "NLPOracle",
    "NLPSolver",
    "OptimiseProblem",
    "OptimiseResult",
    "Program",
    "SolveStatus",
    "SolverRun",
    "Split",
    "Start",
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
    "solver_deadline",
    "solver_for",
    "split_rows",
    "warm_start",
]
