"""The safe corridor (§3.3, Alg. 3) and satisfaction pairs as linear constraints.

``build_corridor`` (:mod:`.cells`) implements Alg. 3 with SafeCor (:mod:`.boxes`: Park et al.
2020 Alg. 1, Li et al. 2021 Alg. 2); ``pair_constraints`` (:mod:`.pairs`) turns the
satisfaction pairs of eq. (22d) into halfspace rows (decisions 4-5).  Points are ``(N, 2)``
arrays; every cell is four unit-normal rows ``A @ p <= b``.  Obstacles are looked up through
an STRtree of their parts, so a cell costs what the obstacles near it cost.
"""

from stlctl.corridor.boxes import GAP, INSIDE_TOL, SEED
from stlctl.corridor.cells import Corridor, build_corridor, corridor_space
from stlctl.corridor.pairs import PairConstraints, PairProblem, pair_constraints

__all__ = [
    "GAP",
    "INSIDE_TOL",
    "SEED",
    "Corridor",
    "PairConstraints",
    "PairProblem",
    "build_corridor",
    "corridor_space",
    "pair_constraints",
]
