"""Random boolean traces for property tests, and traces repaired to satisfy given sub-tasks.

Atoms are independent ±1 signals (inside / outside), so every combination of regions can
occur: an implication that holds on these traces holds whatever the geometry.  ``witness``
edits a random trace until it satisfies a list of sub-tasks (G, F, F G, G F; others are left
alone), which makes "candidate true" frequent enough for "candidate true ⇒ spec true" to be
tested on many traces, not only vacuously.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence

import numpy as np

from stlctl.stl.ast import And, Atom, Const, Formula, Not, Or
from stlctl.stl.fragment import Kind, SubTask
from stlctl.stl.robustness import robustness


def random_trace(
    names: Sequence[str], n: int, rng: random.Random, run: int = 4
) -> dict[str, np.ndarray]:
    """Piecewise-constant ±1 signals (runs of 1..``run`` samples), one per atom."""
    out: dict[str, np.ndarray] = {}
    for name in names:
        sig = np.empty(n)
        k = 0
        while k < n:
            length = rng.randint(1, run)
            sig[k : k + length] = rng.choice((-1.0, 1.0))
            k += length
        out[name] = sig
    return out


def _force(phi: Formula, sig: dict[str, np.ndarray], k: int, rng: random.Random) -> None:
    """Make the NNF state formula ``phi`` true at sample ``k``."""
    if k >= len(next(iter(sig.values()))):
        return
    match phi:
        case Atom(name=n):
            sig[n][k] = 1.0
        case Not(child=Atom(name=n)):
            sig[n][k] = -1.0
        case And(children=cs):
            for c in cs:
                _force(c, sig, k, rng)
        case Or(children=cs):
            _force(rng.choice(cs), sig, k, rng)
        case Const():
            pass


def witness(
    subs: Sequence[SubTask], sig: dict[str, np.ndarray], rng: random.Random, per_step: int
) -> None:
    """Edit ``sig`` (``per_step`` samples per tau) towards satisfying every sub-task."""
    r = per_step
    for s in subs:
        a, b = s.I
        if s.kind == Kind.G:
            for k in range(a * r, b * r + 1):
                _force(s.phi, sig, k, rng)
        elif s.kind == Kind.F:
            _force(s.phi, sig, rng.randint(a * r, b * r), rng)
        elif s.kind == Kind.FG:
            assert s.I2 is not None
            c, d = s.I2
            x = rng.randint(a * r, b * r)
            for k in range(x + c * r, x + d * r + 1):
                _force(s.phi, sig, k, rng)
        elif s.kind == Kind.GF:
            assert s.I2 is not None
            c, d = s.I2
            lo, hi, e = (a + c) * r, (b + c) * r, (d - c) * r
            pos = lo + rng.randint(0, e)
            _force(s.phi, sig, pos, rng)
            while pos < hi:
                pos += rng.randint(1, max(1, e)) if e > 0 else 1
                _force(s.phi, sig, pos, rng)


def monitor(f: Formula, sig: dict[str, np.ndarray], period: float) -> float:
    n = len(next(iter(sig.values())))
    atom: Callable[[str], np.ndarray] = lambda name: sig[name]  # noqa: E731
    return robustness(f, atom, n, period)


__all__ = ["monitor", "random_trace", "witness"]
