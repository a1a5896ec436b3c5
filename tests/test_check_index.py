"""check's collision test through the obstacles' spatial index gives the verdict of testing
every segment against every obstacle (stlctl.check._collisions)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import shapely

from stlctl.check import check_trajectory
from stlctl.geometry import Shape
from stlctl.mission import Mission, Robot
from stlctl.stl.parser import parse


def brute_force(m: Mission, a: np.ndarray, b: np.ndarray) -> list[tuple[int, int]]:
    """Every (segment, obstacle) pair judged as the module doc says, with no index."""
    r = m.robot.radius
    out = []
    for k in range(len(a)):
        seg = shapely.Point(a[k]) if (a[k] == b[k]).all() else shapely.LineString([a[k], b[k]])
        for j, o in enumerate(m.obstacles):
            if o.kind == "circle":
                assert o.center is not None and o.radius is not None
                hit = seg.distance(shapely.Point(o.center)) < o.radius + r
            elif r > 0:
                hit = o.geom.distance(seg) < r
            elif seg.geom_type == "Point":
                hit = o.geom.contains(seg)
            else:
                hit = o.geom.intersects(seg) and not o.geom.touches(seg)
            if hit:
                out.append((k, j))
    return out


def scattered(rng: np.random.Generator, n: int) -> tuple[Shape, ...]:
    """``n`` small boxes, triangles and circles over a 20 x 20 m field."""
    out: list[Shape] = []
    for _ in range(n):
        x, y = rng.uniform(0, 19, 2)
        w, h = rng.uniform(0.1, 1.0, 2)
        kind = rng.integers(3)
        if kind == 0:
            out.append(Shape.make_box(x, y, x + w, y + h))
        elif kind == 1:
            out.append(Shape.make_polygon([(x, y), (x + w, y), (x, y + h)]))
        else:
            out.append(Shape.make_circle(x + w, y + w, w / 2))
    return tuple(out)


@pytest.mark.parametrize("radius", [0.0, 0.05, 0.3])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_indexed_collisions_match_every_pair(radius: float, seed: int) -> None:
    rng = np.random.default_rng(seed)
    obstacles = scattered(rng, 150)
    # a random walk that also holds still and runs along box edges (touching)
    steps = rng.normal(0, 0.6, (300, 2))
    steps[::7] = 0.0
    xy = np.clip(10 + np.cumsum(steps, axis=0), 0.0, 20.0)
    box0 = obstacles[0].geom.bounds if obstacles[0].kind == "box" else (1, 1, 2, 2)
    xy[50:53] = [(box0[0], box0[1]), (box0[2], box0[1]), (box0[2], box0[3])]
    m = Mission(
        name="index",
        workspace=Shape.make_box(-1, -1, 21, 21),
        tau=0.1,
        robot=Robot(start=(*xy[0], 0.0), v=(-9, 9), omega=(-9, 9), radius=radius),
        obstacles=obstacles,
        regions={"g": Shape.make_box(0, 0, 1, 1)},
        spec="F[0,1] g",
        formula=parse("F[0,1] g", regions=["g"], tau=0.1),
    )
    t = 0.1 * np.arange(len(xy))
    res = check_trajectory(m, t, xy)
    got = [(c["segment"], c["obstacle"]) for c in res.collisions]
    want = brute_force(m, xy[:-1], xy[1:])
    assert got == want
    assert len(want) > 10  # the walk does meet obstacles
    if radius == 0.0:  # running along an edge is not a collision, entering it is
        assert all(k not in (50, 51) or m.obstacles[j] is not obstacles[0] for k, j in got)
    # far-away obstacles do not change the verdict
    far = replace(m, obstacles=(*obstacles, Shape.make_box(100, 100, 101, 101)))
    res_far = check_trajectory(replace(far, workspace=Shape.make_box(-1, -1, 102, 102)), t, xy)
    assert [(c["segment"], c["obstacle"]) for c in res_far.collisions] == want
