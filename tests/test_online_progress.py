"""The remaining task of a mission (issue 25: ``stlctl.online.remaining_formula``) against the
robustness monitor, on random prefixes of random missions (tests/randmission.py, in and beyond
the fragment: untils, responses, disjunctions): an executed prefix plus a continuation
satisfies the mission's spec exactly when the continuation satisfies the remaining task."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from stlctl.mission import Mission, load_mission
from stlctl.online import remaining_formula
from stlctl.stl.ast import Const, Formula
from stlctl.stl.robustness import atom_signals_from_regions, robustness
from tests.randmission import random_case


def _holds(mission: Mission, f: Formula, xy: np.ndarray) -> bool:
    if isinstance(f, Const):
        return f.value
    atom = atom_signals_from_regions(mission.regions, xy)
    return robustness(f, atom, len(xy), mission.tau) >= 0


def _continuations(rng: np.random.Generator, xy: np.ndarray, k: int) -> list[np.ndarray]:
    """The witness's own continuation, the witness delayed (the robot waits), hurried (it
    skips samples), pushed off by a random walk, and the robot standing still."""
    rest = xy[k:]
    n = len(rest)
    wait = rng.integers(1, max(2, n // 3))
    skip = rng.integers(1, 4)
    walk = rest + np.cumsum(rng.normal(0.0, 0.15, rest.shape), axis=0)
    return [
        rest,
        np.vstack([np.repeat(rest[:1], wait, axis=0), rest])[:n],
        np.vstack([rest[::skip], np.repeat(rest[-1:], n, axis=0)])[:n],
        walk,
        np.repeat(rest[:1], n, axis=0),
    ]


@pytest.mark.parametrize("seed", range(24))
def test_random_prefixes_of_random_missions(seed: int) -> None:
    case = random_case(seed, fragment_only=seed % 2 == 0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mission = load_mission(case.mission)
    xy = case.witness.states[:, :2]
    rng = np.random.default_rng(seed)
    assert _holds(mission, mission.formula, xy)  # the witness meets the spec
    K = len(xy) - 1
    for k in sorted({1, K, *rng.integers(1, K, size=6).tolist()}):
        rest = remaining_formula(mission, case.witness.states[:k])
        for cont in _continuations(rng, xy, k):
            whole = np.vstack([xy[:k], cont])
            assert _holds(mission, rest, cont) == _holds(mission, mission.formula, whole), (
                seed,
                k,
                mission.spec,
            )
