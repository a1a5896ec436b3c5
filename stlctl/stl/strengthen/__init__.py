"""Strengthening to the fragment: any STL spec -> conjunctions in eq. (4) that imply it.

**How to use it** (docs/design.md, "Beyond the fragment")::

    for cand in strengthenings(formula, tau):  # FragmentError at once if none is known
        if any region of cand.requires is empty: skip it (it cannot be planned)
        plan cand.subtasks                     # eq. (4) sub-tasks satisfying Assumption 2
        monitor the trajectory against the ORIGINAL ``formula`` (never ``cand.formula``)
        stop at the first candidate whose trajectory satisfies the original spec

    (report each one tried with ``cand.to_dict()`` and why it failed; when all candidates were
    skipped for an empty ``requires`` region, say ``unsolved`` naming that region.)

Candidates come lazily, cheapest first; the first is the spec itself (``exact``) when it is
already in the fragment and satisfies Assumption 2.  Each one *implies* the spec (a trace
satisfying ``cand.formula`` satisfies ``formula``, at any sampling whose period divides
``tau``), so the result is sound whichever candidate plans; monitoring the original spec is
the final guard.  ``cand.description`` says in a few words what was strengthened (for
``report.json`` and ``decompose --json``).  Raises :class:`FragmentError` naming the
sub-formula (and its column) when no strengthening is known, and
:class:`~stlctl.stl.schedule.Unschedulable` (a search outcome: ``unsolved``) when the
strengthenings exist but none can be scheduled.

The rules, all of them implications (``⇐``) or equivalences:

- ``φ -> ψ`` = ``!φ | ψ``; ``!`` pushed through ``F``, ``G``, ``&``, ``|``, ``->``;
- ``F_I a | F_I b`` = ``F_I (a | b)`` for state formulas under one window (merged first);
- a disjunction at any depth: one branch (``F (a | b)`` = ``F a | F b``, ``G`` distributes
  over ``&``, ``F F`` and ``G G`` merge, windows add up);
- ``F_I ψ`` with ψ temporal: at one time of ``I`` (``ψ`` shifted); ``F_I (s & G_J x)``
  ⇐ ``F_I G[0, J.b] (s & x)``;
- ``G_I (s | ψ)`` (response forms ``G (p -> F q)``, ``G (p | F q)``): ``G_I s``, ``G_I ψ`` (a
  patrol), or the window split in two or three pieces that take turns;
- ``G_I F_J G_K x`` ⇐ ``G[I.a+J.a+K.a, I.b+J.a+K.b] x``; ``G_I (φ1 U_J φ2)`` ⇐
  ``G[I.a, I.b+J.b] φ1 & G_I F_J φ2``; ``φ1 U_J φ2`` at ``t > 0`` ⇐ ``G φ1 & F φ2``;
- then :func:`stlctl.stl.schedule.schedules` for overlapping nested sub-tasks;
- candidates with an obvious contradiction are dropped: ``G_I !p`` with ``F_J p`` (no map
  needed, :func:`contradiction`), and, given ``meets`` (the map's "is ``R(φ)`` non-empty"),
  ``G`` sub-tasks whose regions miss a visit's region over its whole window, or two ``G`` of
  regions apart at one time (:func:`disjoint_clash`).

Modules: ``base`` (alternatives and their combinators), ``rules`` (the rules above),
``search`` (candidates, :func:`strengthenings`); the order is :mod:`stlctl.stl.lazy`.
"""

from stlctl.stl.strengthen.search import (
    MAX_TRIES,
    Candidate,
    contradiction,
    disjoint_clash,
    strengthenings,
)

__all__ = ["MAX_TRIES", "Candidate", "contradiction", "disjoint_clash", "strengthenings"]
