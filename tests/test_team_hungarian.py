"""The minimum-cost assignment of team allocations (stlctl/team/hungarian.py)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from stlctl.team.hungarian import assignment


def _brute(cost: np.ndarray) -> float:
    n, m = cost.shape
    return min(
        sum(cost[i, c] for i, c in enumerate(cols)) for cols in itertools.permutations(range(m), n)
    )


@pytest.mark.parametrize("seed", range(40))
def test_matches_brute_force(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 6))
    m = int(rng.integers(n, 7))
    cost = rng.integers(0, 20, size=(n, m)).astype(float) if seed % 2 else rng.random((n, m))
    cols = assignment(cost.tolist())
    assert len(set(cols)) == n and all(0 <= c < m for c in cols)
    assert sum(cost[i, c] for i, c in enumerate(cols)) == pytest.approx(_brute(cost))


def test_not_greedy() -> None:
    # row 0 takes column 0 greedily (1 < 2), leaving row 1 the cost 100; the optimum swaps.
    assert assignment([[1.0, 2.0], [1.0, 100.0]]) == [1, 0]


def test_empty_and_bad_input() -> None:
    assert assignment([]) == []
    with pytest.raises(ValueError, match="rows but"):
        assignment([[1.0], [2.0]])
    with pytest.raises(ValueError, match="non-finite"):
        assignment([[float("inf"), 1.0]])
    with pytest.raises(ValueError, match="differ"):
        assignment([[1.0, 2.0], [1.0]])
