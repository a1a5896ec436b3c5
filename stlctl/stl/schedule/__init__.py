"""Scheduling instead of Assumption 2: overlapping nested sub-tasks -> sub-tasks that imply them.

Assumption 2 (§2.2) asks the ATIs of the nested sub-tasks ``F_I1 G_I2 φ`` (stays) and
``G_I1 F_I2 φ`` (patrols) of eq. (4b) to have disjoint interiors.  Users write stays that share
one window and patrols over one window, so instead of refusing them :func:`schedules` lazily
produces conjunctions that *imply* the spec and do satisfy Assumption 2 (docs/design.md,
"Beyond the fragment"):

- **stays one after another**: an order of the stays (and of patrols, which keep their ATI)
  and a split of their ``F`` windows so that the ATIs follow each other.  Restricting the
  ``F`` window of ``F[a,b] G[c,d] φ`` to ``[a',b'] ⊆ [a,b]`` gives a formula that implies it;
- **patrols unrolled**: ``G[a,b] F[c,d] φ`` holds when visits ``F[l_i, l_i + W] φ`` cover it:
  every ``t`` in ``[a+c, b+c]`` has a visit window inside ``[t, t + d - c]``.  Chains of
  visits of several patrols are interleaved (phases), and stays inside a patrol window are
  pinned to a short window with visits right before and right after them ("holes");
- **stays pinned**: a stay started at one time is a plain ``G`` (``F[x,x] G[c,d] φ =
  G[x+c, x+d] φ``), free of Assumption 2; kept for stays inside patrols;
- **stays together**: stays that cannot follow each other, in the conjunction of their regions
  (merged into one stay, or pinned where they overlap), last.  Such a schedule lists in
  ``requires`` the state formulas whose regions must meet; when every schedule left needs an
  empty region, no schedule of this family can be planned (the caller says ``unsolved``; a
  proof of infeasibility comes only from :mod:`stlctl.planner.certify`).

All times are integer steps of ``tau``; the conditions used are the continuous-time ones, so a
schedule implies the spec whatever the sampling of the monitor (any divisor of ``tau``).

Modules: ``items`` (schedules, items, options), ``sequence`` (stays one after another, merged),
``patrols`` (visit chains), ``pinned`` (stays pinned), ``search`` (clusters, :func:`schedules`);
the cheapest-first order is :mod:`stlctl.stl.lazy`.
"""

from stlctl.stl.lazy import Lazy, by_rank, diagonal
from stlctl.stl.schedule.items import Schedule, Unschedulable, conjunct_subtasks
from stlctl.stl.schedule.patrols import chain
from stlctl.stl.schedule.search import schedules

__all__ = [
    "Lazy",
    "Schedule",
    "Unschedulable",
    "by_rank",
    "chain",
    "conjunct_subtasks",
    "diagonal",
    "schedules",
]
