"""The distance fields of ``stlctl/planner/geodesic.py``: the relaxation by straight runs of
moves gives the octile shortest paths over the free cells (Dijkstra on the same 8-neighbour
graph), for a source field, an early-stopped one and a goal field."""

from __future__ import annotations

import heapq
import itertools
import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, box

from stlctl.planner.geodesic import Fields, _relax, distance_field, goal_field, lower_bound


def _dijkstra(ok: np.ndarray, sources: list[tuple[int, int]], h: float) -> np.ndarray:
    ny, nx = ok.shape
    dist = np.full(ok.shape, np.inf)
    heap = [(0.0, i, j) for i, j in sources]
    for _, i, j in heap:
        dist[i, j] = 0.0
    while heap:
        d, i, j = heapq.heappop(heap)
        if d > dist[i, j]:
            continue
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                a, b = i + di, j + dj
                if (di or dj) and 0 <= a < ny and 0 <= b < nx and ok[a, b]:
                    nd = d + h * math.hypot(di, dj)
                    if nd < dist[a, b]:
                        dist[a, b] = nd
                        heapq.heappush(heap, (nd, a, b))
    return dist


@pytest.mark.parametrize("seed", range(6))
def test_relaxation_is_dijkstra_on_random_mazes(seed: int) -> None:
    rng = np.random.default_rng(seed)
    ok = rng.random((23, 31)) > 0.35  # many turns, dead ends and islands
    src = (int(rng.integers(23)), int(rng.integers(31)))
    ok[src] = True
    dist = np.full(ok.shape, np.inf)
    dist[src] = 0.0
    got = dist.copy()
    sweeps = _relax(got, ok, 0.1)
    assert sweeps < 0.5 * ok.shape[1]  # straight runs: far fewer sweeps than cells
    want = _dijkstra(ok, [src], 0.1)
    assert (np.isfinite(got) == np.isfinite(want)).all()
    fin = np.isfinite(want)
    assert np.abs(got[fin] - want[fin]).max() < 1e-9


def test_a_partition_makes_the_way_around_it() -> None:
    free = box(0, 0, 10, 7).difference(box(0, 3, 8.4, 3.3))  # either-or-walled's partition
    f = distance_field(free, np.array([2.0, 1.0]))
    assert f is not None
    d = f.to(Point(2.0, 4.4).buffer(0.3), lower=False)
    assert 13.0 < d < 14.5  # around x = 8.4, not the 3.4 m straight through the wall


def test_the_lower_bound_is_below_a_way_around_the_partition() -> None:
    """Every path from below the partition to the region above it goes around x = 8.4: the
    bound is well above the straight line (3.1 m) and below the way by the wall's corners."""
    free = box(0, 0, 10, 7).difference(box(0, 3, 8.4, 3.3))
    p, region = np.array([2.0, 1.0]), Point(2.0, 4.4).buffer(0.3)
    way = [p, np.array([8.4, 3.0]), np.array([8.4, 3.3]), np.array([2.0, 4.1])]
    around = sum(math.dist(a, b) for a, b in itertools.pairwise(way))
    bound = lower_bound(free, p, region)
    assert 10.0 < bound <= around
    assert lower_bound(free, np.array([4.0, 3.15]), region) == 0.0  # in the wall: no bound
    assert lower_bound(free, p, Point(20.0, 20.0).buffer(0.3)) == math.inf  # never near


@pytest.mark.parametrize("seed", range(3))
def test_fields_way_is_the_source_fields_estimate(seed: int) -> None:
    """One field per region gives what one field per point gave (the graph is undirected)."""
    rng = np.random.default_rng(seed)
    free = box(0, 0, 12, 8)
    for _ in range(6):
        x, y = rng.uniform(0, 11, 2)
        free = free.difference(box(x, y, x + rng.uniform(0.2, 2), y + rng.uniform(0.2, 2)))
    regions = [box(x, y, x + 0.8, y + 0.6) for x, y in rng.uniform(0, 11, (4, 2))]
    fields, checked = Fields(free), 0
    for p in rng.uniform((0, 0), (12, 8), (25, 2)):
        if not free.contains(Point(p)):
            continue
        src = distance_field(free, p)
        assert src is not None
        for r in regions:
            want, got = src.to(r, lower=False), fields.way(p, r)
            assert got == pytest.approx(want, abs=1e-9) or (math.isinf(want) and math.isinf(got))
            low, got_low = src.to(r), fields.way(p, r, lower=True)  # the travel order's bound
            assert got_low == pytest.approx(low, abs=1e-9) or (
                math.isinf(low) and math.isinf(got_low)
            )
            assert got_low <= got or math.isinf(got)
            checked += 1
    assert checked >= 20
    assert len(fields._to) == len(regions)  # one field per region, not per point


def test_goal_field_and_early_stop_agree_with_the_full_field() -> None:
    free = box(0, 0, 6, 4).difference(box(2, 0.5, 2.3, 4)).difference(box(4, 0, 4.3, 3.5))
    goal = box(5, 3, 5.8, 3.8)
    g = goal_field(free, goal)
    assert g is not None
    full = distance_field(free, np.array([0.5, 0.5]), strict=True)
    early = distance_field(free, np.array([0.5, 0.5]), strict=True, goal=goal)
    assert full is not None and early is not None
    X, Y = np.meshgrid(full.x0 + full.h * np.arange(full.dist.shape[1]),
                       full.y0 + full.h * np.arange(full.dist.shape[0]))  # fmt: skip
    aim = shapely.intersects_xy(goal, X, Y) & np.isfinite(full.dist)
    assert full.dist[aim].min() == pytest.approx(early.dist[aim].min(), abs=1e-9)
    i = round((0.5 - g.y0) / g.h)
    j = round((0.5 - g.x0) / g.h)
    assert g.dist[i, j] == pytest.approx(full.dist[aim].min(), abs=1e-9)  # symmetric graph


def test_relaxation_stops_once_the_aim_is_final() -> None:
    rng = np.random.default_rng(7)
    ok = rng.random((40, 60)) > 0.3
    ok[0, 0] = ok[1, 1] = True
    start = np.full(ok.shape, np.inf)
    start[0, 0] = 0.0
    aim = np.zeros(ok.shape, dtype=bool)
    aim[1, 1] = True
    full, part = start.copy(), start.copy()
    n_full, n_part = _relax(full, ok, 0.1), _relax(part, ok, 0.1, aim)
    assert n_part < n_full
    below = full <= full[1, 1]
    assert np.allclose(part[below], full[below], rtol=0.0, atol=1e-9)
