"""Uniform sampling in planar sets (stlctl.regions.PointSampler): triangles and grid cells."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon, box

from stlctl.regions import BOUNDS_MIN_VERTICES, TRIANGULATE_MAX_VERTICES, PointSampler


def comb(teeth: int) -> Polygon:
    """A comb: a 10 x 1 spine with ``teeth`` 0.1-wide teeth 4 long (many vertices, holes in
    its bounding box)."""
    spine = box(0, 0, 10, 1)
    w = 10 / teeth
    return shapely.union_all([spine, *(box(i * w, 1, i * w + w / 2, 5) for i in range(teeth))])


def ring(n: int) -> Polygon:
    """An annulus with ``n`` vertices on each circle (radius 1 to 3)."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return Polygon(np.c_[3 * np.cos(a), 3 * np.sin(a)], [np.c_[np.cos(a), np.sin(a)][::-1]])


@pytest.mark.parametrize("geom", [comb(4), comb(800), ring(16), ring(1500)])
def test_samples_lie_in_the_set_and_are_uniform(geom: Polygon) -> None:
    s = PointSampler.of(geom)
    big = shapely.get_num_coordinates(geom) > TRIANGULATE_MAX_VERTICES
    assert (s.corners is not None) == big  # the large sets take the cell sampler
    rng = np.random.default_rng(3)
    p = s.sample(rng, 20000)
    assert p.shape == (20000, 2)
    assert shapely.intersects_xy(geom, p[:, 0], p[:, 1]).all()
    # the share of points in each quarter of the bounds matches its share of the area
    x0, y0, x1, y1 = geom.bounds
    xm, ym = (x0 + x1) / 2, (y0 + y1) / 2
    for q in (box(x0, y0, xm, ym), box(xm, y0, x1, ym), box(x0, ym, xm, y1), box(xm, ym, x1, y1)):
        share = geom.intersection(q).area / geom.area
        got = shapely.intersects_xy(q, p[:, 0], p[:, 1]).mean()
        assert abs(got - share) < 0.015, (share, got)


def test_cell_sampler_draws_one_point_at_a_time_deterministically() -> None:
    s = PointSampler.of(comb(800))
    a = [s.sample(np.random.default_rng(7))[0] for _ in range(3)]
    b = [s.sample(np.random.default_rng(7))[0] for _ in range(3)]
    assert np.array_equal(a, b)
    rng = np.random.default_rng(1)
    pts = np.concatenate([s.sample(rng) for _ in range(200)])
    assert pts.shape == (200, 2)
    assert shapely.intersects_xy(comb(800), pts[:, 0], pts[:, 1]).all()


def test_cells_cover_the_set() -> None:
    geom = ring(1500)
    s = PointSampler.of(geom)
    assert s.corners is not None
    cw, ch = s.cell
    cells = shapely.union_all(
        shapely.box(s.corners[:, 0], s.corners[:, 1], s.corners[:, 0] + cw, s.corners[:, 1] + ch)
    )
    assert cells.buffer(1e-9).covers(geom)


def test_a_sliver_with_many_vertices_is_triangulated() -> None:
    """A set far smaller than its bounds (rejection would rarely hit it) keeps the triangles."""
    x = np.linspace(0, 100, 1500)
    sliver = Polygon(np.r_[np.c_[x, x], np.c_[x[::-1], x[::-1] + 1e-3]])
    s = PointSampler.of(sliver)
    assert s.corners is None
    p = s.sample(np.random.default_rng(0), 50)
    assert (shapely.distance(sliver, shapely.points(p)) < 1e-9).all()


def test_triangles_of_a_multipolygon_weigh_parts_by_area() -> None:
    geom = shapely.MultiPolygon([box(0, 0, 1, 1), box(5, 0, 8, 1)])
    p = PointSampler.of(geom).sample(np.random.default_rng(2), 8000)
    assert abs((p[:, 0] > 2).mean() - 0.75) < 0.02


def test_a_dense_set_of_many_vertices_is_sampled_from_its_bounds() -> None:
    """A free space with rounded corners (here a box with a round hole, 100-odd vertices) fills
    most of its bounds: one cell, the bounds, and the points still uniform in the set."""
    geom = box(0, 0, 10, 6).difference(shapely.Point(5, 3).buffer(1.5, quad_segs=32))
    assert BOUNDS_MIN_VERTICES <= shapely.get_num_coordinates(geom) <= TRIANGULATE_MAX_VERTICES
    s = PointSampler.of(geom)
    assert s.corners is not None and len(s.corners) == 1
    assert s.cell == pytest.approx((10.0, 6.0))
    p = s.sample(np.random.default_rng(5), 20000)
    assert shapely.intersects_xy(geom, p[:, 0], p[:, 1]).all()
    left = box(0, 0, 5, 6)
    assert abs(shapely.intersects_xy(left, p[:, 0], p[:, 1]).mean() - 0.5) < 0.015


def test_a_sampler_is_built_on_its_first_draw() -> None:
    s = PointSampler.of(ring(16))
    assert s._draw is None
    a = s.sample(np.random.default_rng(0), 3)
    assert s._draw is not None
    assert np.array_equal(a, PointSampler.of(ring(16)).sample(np.random.default_rng(0), 3))
