"""Tests for stlctl.corridor: Alg. 3 / SafeCor cells and satisfaction pairs as rows."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point, Polygon, box

from stlctl.corridor import Corridor, build_corridor, pair_constraints
from stlctl.corridor.boxes import Blocked
from stlctl.geometry import Shape, grow_polygon, shrink_polygon
from stlctl.stitch import SatisfactionPair
from stlctl.stl.ast import And, Atom, Not, Or

MARGIN = 0.05


def polyline(points: list[tuple[float, float]], n: int) -> np.ndarray:
    """``n + 1`` points evenly spaced along a polyline."""
    pts = np.asarray(points, dtype=float)
    s = np.r_[0.0, np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]
    t = np.linspace(0.0, s[-1], n + 1)
    return np.c_[np.interp(t, s, pts[:, 0]), np.interp(t, s, pts[:, 1])]


def check_cells(cor: Corridor, P: np.ndarray, obstacles, workspace) -> None:
    """Every cell is free and inside the workspace; both ends of segment k are in its cell."""
    K = len(P) - 1
    assert cor.segment_cell.shape == (K,)
    assert cor.A.shape == (cor.M, 4, 2) and cor.b.shape == (cor.M, 4)
    assert np.allclose(np.linalg.norm(cor.A, axis=2), 1.0)
    for c, poly in enumerate(cor.polygons):
        assert poly.area > 0
        if obstacles is not None:
            assert not poly.intersects(obstacles), f"cell {c} touches an obstacle"
        assert workspace.buffer(1e-9).covers(poly), f"cell {c} leaves the workspace"
    for k in range(K):
        c = cor.segment_cell[k]
        assert cor.contains(c, P[k : k + 2]).all(), f"segment {k} not in cell {c}"
        seg = LineString([P[k], P[k + 1]]) if np.any(P[k] != P[k + 1]) else Point(P[k])
        assert cor.polygons[c].buffer(1e-9).covers(seg)
    assert cor.violation(P) <= 1e-9


def test_cells_are_free_and_hold_their_segments() -> None:
    ws = box(0, 0, 10, 6)
    raw = [Shape.make_box(2, 1.5, 3, 4.5), Shape.make_circle(6, 3, 1.0)]
    obstacles = shapely.union_all([s.outer(MARGIN) for s in raw])
    P = polyline([(0.5, 0.5), (1.5, 5.0), (4.0, 5.0), (4.5, 1.0), (8.5, 1.0), (9, 5.5)], 300)
    assert not shapely.intersects(obstacles, LineString(P))
    cor = build_corridor(P, obstacles, ws)
    check_cells(cor, P, obstacles, ws)
    assert cor.unsafe_segments == ()
    # Alg. 3's reuse: far fewer cells than segments, used in contiguous runs
    assert cor.M < 300 / 5
    runs = np.flatnonzero(np.diff(cor.segment_cell)) + 1
    assert len(runs) == cor.M - 1
    assert (np.diff(cor.segment_cell) >= 0).all()


def test_cells_grow_to_obstacles_and_limits() -> None:
    ws = box(0, 0, 10, 4)
    obstacles = box(5, 0, 6, 4)  # a wall at x = 5
    P = polyline([(1, 2), (2, 2)], 10)
    cor = build_corridor(P, obstacles, ws, max_half_size=10.0, step=0.3)
    assert cor.M == 1
    xmin, ymin, xmax, ymax = cor.polygons[0].bounds
    assert xmax == pytest.approx(5.0, abs=1e-6)  # stopped by the wall, exactly
    assert xmax < 5.0
    assert xmin == pytest.approx(0.0, abs=1e-6) and ymin == pytest.approx(0.0, abs=1e-6)
    assert ymax == pytest.approx(4.0, abs=1e-6)
    small = build_corridor(P, obstacles, ws, max_half_size=0.5, step=0.2)
    xmin, ymin, xmax, ymax = small.polygons[0].bounds  # seed: segment 0, x in [1, 1.1]
    assert xmin == pytest.approx(0.5, abs=1e-6) and xmax == pytest.approx(1.6, abs=1e-6)
    assert ymax - ymin == pytest.approx(1.0, abs=1e-6)
    assert small.M == 2 and list(small.segment_cell) == [0] * 6 + [1] * 4


def test_reuse_counts_cells_not_steps() -> None:
    ws = box(0, 0, 20, 2)
    counts = []
    for K in (100, 1000):
        P = polyline([(0.5, 1.0), (19.5, 1.0)], K)
        cor = build_corridor(P, None, ws, max_half_size=2.0)
        check_cells(cor, P, None, ws)
        counts.append(cor.M)
    # each cell reaches 2 m past its seed: about one cell per 2 m of a 19 m run, whatever K
    assert max(counts) <= 11 and abs(counts[0] - counts[1]) <= 1


def test_oriented_fallback_near_a_corner() -> None:
    ws = box(-1, -1, 4, 4)
    obstacles = box(1, 0, 2, 1)
    P = np.array([[0.8, 0.9], [1.1, 1.2]])  # diagonal, passes 0.07 m above the corner (1, 1)
    aabb = box(*np.minimum(P[0], P[1]), *np.maximum(P[0], P[1]))
    assert aabb.intersects(obstacles) and not LineString(P).intersects(obstacles)
    cor = build_corridor(P, obstacles, ws)
    check_cells(cor, P, obstacles, ws)
    A = cor.A[0]
    assert np.all(np.abs(A).min(axis=1) > 0.5)  # rows at 45 degrees, not axis-aligned
    assert cor.polygons[0].area > 0.05  # grew beyond the segment


def test_zero_length_and_polygon_workspace() -> None:
    ws = Polygon([(0, 0), (6, 0), (6, 2), (2, 2), (2, 6), (0, 6)])  # an L
    P = np.vstack([polyline([(1, 5), (1, 1), (5, 1)], 40), np.repeat([[5.0, 1.0]], 5, axis=0)])
    cor = build_corridor(P, None, ws)
    check_cells(cor, P, None, ws)


def test_segment_through_obstacle_is_reported_not_raised() -> None:
    ws = box(0, 0, 4, 4)
    obstacles = box(1.5, 0, 2.5, 3)
    P = np.array([[1.0, 1.0], [3.0, 1.0], [3.0, 3.5]])
    cor = build_corridor(P, obstacles, ws)
    assert cor.unsafe_segments == (0,)
    assert cor.contains(cor.segment_cell[0], P[:2]).all()
    assert not cor.polygons[cor.segment_cell[1]].intersects(obstacles)


def test_to_json() -> None:
    ws = box(0, 0, 4, 4)
    P = polyline([(1, 1), (3, 3)], 8)
    data = build_corridor(P, box(2.5, 0, 3, 1), ws).to_json()
    assert len(data["segment_cell"]) == 8
    assert all(len(cell) == 4 and len(cell[0]) == 2 for cell in data["cells"])
    assert data["unsafe_segments"] == []


# --------------------------------------------------------------------------- pairs
WS = box(0, 0, 10, 6)


def grid(geom) -> np.ndarray:
    x0, y0, x1, y1 = geom.bounds
    xs, ys = np.meshgrid(np.linspace(x0 - 0.2, x1 + 0.2, 41), np.linspace(y0 - 0.2, y1 + 0.2, 41))
    return np.c_[xs.ravel(), ys.ravel()]


def rows_hold(pc, i: int, xy: np.ndarray, tol: float = 0.0) -> np.ndarray:
    sel = pc.rows_pair == i
    return np.all(xy @ pc.rows_A[sel].T <= pc.rows_b[sel] + tol, axis=1)


def assert_inside_shrunk(pc, i: int, region, margin: float) -> None:
    """The rows' set (sampled) lies in R shrunk by the margin."""
    shrunk = shrink_polygon(region, margin)
    pts = grid(region)
    inside = rows_hold(pc, i, pts, tol=-1e-9)
    assert inside.any()
    assert shapely.intersects_xy(shrunk.buffer(1e-9), pts[inside, 0], pts[inside, 1]).all()


def test_convex_box_is_exactly_shrunk() -> None:
    R = box(1, 1, 3, 2)
    P = np.array([[0.0, 0.0], [2.0, 1.5]])
    pc = pair_constraints([SatisfactionPair(1, Atom("p1"), R)], P, WS, MARGIN)
    assert pc.problems == () and pc.relaxed == ()
    assert list(pc.k) == [1] and pc.labels == ("p1",)
    assert len(pc.rows_k) == 4 and set(pc.rows_k) == {1}
    assert np.allclose(np.linalg.norm(pc.rows_A, axis=1), 1.0)
    pts = grid(R)
    expect = shapely.intersects_xy(box(1.05, 1.05, 2.95, 1.95), pts[:, 0], pts[:, 1])
    assert (rows_hold(pc, 0, pts, tol=1e-12) == expect).all()
    assert pc.violation(P) == 0.0
    assert pc.violation(np.array([[0.0, 0.0], [1.0, 1.0]])) == pytest.approx(MARGIN)


def test_circle_polygon_is_exactly_shrunk() -> None:
    R = Shape.make_circle(5, 3, 1.0).geom
    P = np.array([[5.2, 3.1]])
    pc = pair_constraints([SatisfactionPair(0, Atom("c"), R)], P, WS, MARGIN)
    assert len(pc.rows_k) == 64
    pts = grid(R)
    shrunk = shrink_polygon(R, MARGIN)
    far = np.abs(shapely.distance(shrunk.boundary, shapely.points(pts))) > 1e-6
    held = rows_hold(pc, 0, pts)
    assert (held[far] == shapely.intersects_xy(shrunk, pts[far, 0], pts[far, 1])).all()
    assert rows_hold(pc, 0, P).all()


def test_union_l_shape_gives_a_box_inside() -> None:
    R = box(0, 0, 4, 1).union(box(0, 0, 1, 4))
    P = np.array([[3.0, 0.5], [0.5, 3.0]])
    pairs = [SatisfactionPair(k, Or((Atom("a"), Atom("b"))), R) for k in (0, 1)]
    pc = pair_constraints(pairs, P, WS, MARGIN)
    assert pc.problems == () and len(pc.rows_k) == 8
    for i in (0, 1):
        assert rows_hold(pc, i, P[i : i + 1]).all()
        assert_inside_shrunk(pc, i, R, MARGIN)
    assert pc.polygons[0].area > 3.0  # the whole lower arm (3.9 x 0.9)
    assert shrink_polygon(R, MARGIN).buffer(1e-9).covers(pc.polygons[0])


def test_complement_gives_a_box_inside() -> None:
    hole = box(4, 2, 6, 4)
    R = WS.difference(hole)
    P = np.array([[5.0, 1.0], [3.9, 3.0]])
    pairs = [SatisfactionPair(k, Not(Atom("p4")), R) for k in (0, 1)]
    pc = pair_constraints(pairs, P, WS, MARGIN)
    assert pc.problems == ()
    assert pc.relaxed == ()
    for i in (0, 1):
        assert rows_hold(pc, i, P[i : i + 1]).all()
        assert_inside_shrunk(pc, i, R, MARGIN)
        assert not pc.polygons[i].intersects(grow_polygon(hole, MARGIN * 0.99))


def test_close_to_boundary_relaxes_and_outside_is_a_problem() -> None:
    R = box(0, 0, 4, 1).union(box(0, 0, 1, 4))
    Rc = box(6, 1, 8, 3)
    P = np.array([[3.0, 0.98], [7.0, 1.01], [9.0, 5.0], [2.0, 2.0]])
    pairs = [
        SatisfactionPair(0, Atom("u"), R),  # inside R, but within the margin of its edge
        SatisfactionPair(1, Atom("c"), Rc),  # same for a convex region
        SatisfactionPair(2, Atom("c"), Rc),  # outside
        SatisfactionPair(3, And((Atom("u"), Atom("u"))), R),  # outside the L
        SatisfactionPair(9, Atom("c"), Rc),  # no such step
    ]
    pc = pair_constraints(pairs, P, WS, MARGIN)
    assert list(pc.k) == [0, 1]
    assert pc.relaxed == (0, 1)
    for i in (0, 1):
        assert rows_hold(pc, i, P[i : i + 1]).all()
    assert [(p.index, p.k) for p in pc.problems] == [(2, 2), (3, 3), (4, 9)]
    assert "c" in pc.problems[0].message and "Γ(2)" in pc.problems[0].message


def test_duplicates_count_once_and_boxes_are_reused() -> None:
    R = WS.difference(box(4, 2, 6, 4))
    P = polyline([(1, 1), (3, 1)], 20)
    pairs = [SatisfactionPair(k, Not(Atom("p4")), R) for k in range(21)]
    pairs.append(SatisfactionPair(5, Not(Atom("p4")), shapely.normalize(R)))
    pc = pair_constraints(pairs, P, WS, MARGIN)
    assert len(pc.k) == 21
    assert len({p.wkb for p in pc.polygons}) == 1  # one box serves every step
    assert pc.violation(P) == 0.0
    data = pc.to_json()
    assert data[0]["k"] == 0 and data[0]["label"] == "!p4" and len(data[0]["polygon"]) == 4


def test_no_pairs() -> None:
    pc = pair_constraints([], np.zeros((3, 2)), WS, MARGIN)
    assert pc.P == 0 and pc.rows_A.shape == (0, 2) and pc.violation(np.zeros((3, 2))) == 0.0


@pytest.mark.parametrize("seed", range(8))
def test_random_layouts(seed: int) -> None:
    """Random paths with random boxes and circles packed up to them: every cell is still free,
    inside the workspace, and holds both ends of its segments."""
    rng = np.random.default_rng(seed)
    ws = box(0, 0, 10, 6)
    P = polyline([tuple(p) for p in rng.uniform([0.5, 0.5], [9.5, 5.5], size=(6, 2))], 150)
    keep_off = LineString(P).buffer(0.01)
    shapes = []
    for _ in range(40):
        c = rng.uniform([0, 0], [10, 6])
        s = rng.uniform(0.1, 0.8)
        shape = Point(c).buffer(s, quad_segs=16) if rng.random() < 0.5 else box(*(c - s), *(c + s))
        if not shape.intersects(keep_off):
            shapes.append(shape)
    obstacles = shapely.union_all(shapes) if shapes else None
    cor = build_corridor(P, obstacles, ws)
    assert cor.unsafe_segments == ()
    check_cells(cor, P, obstacles, ws)


# ---- obstacles through an STRtree of their parts: overlapping parts, many far-away walls


def test_blocked_is_the_union_of_overlapping_parts() -> None:
    a, b = box(0, 0, 2, 2), box(1, 1, 3, 3)
    blocked = Blocked(shapely.GeometryCollection([a, b]), None)
    union = shapely.union_all([a, b])
    for probe in (
        box(2.5, 0, 4, 0.9),
        box(2.5, 2.5, 4, 4),
        box(-1, -1, -0.5, 5),
        box(0, 2.1, 0.9, 3),
    ):
        assert blocked.hits(probe) == union.intersects(probe)
        if blocked.hits(probe):
            got = shapely.get_coordinates(shapely.intersection(union, probe))
            mine = blocked.hit_coords(probe)
            assert np.isclose(mine.min(axis=0), got.min(axis=0)).all()
            assert np.isclose(mine.max(axis=0), got.max(axis=0)).all()
    empty = Blocked(None, shapely.Polygon())
    assert not empty.hits(box(0, 0, 1, 1)) and empty.hit_coords(box(0, 0, 1, 1)).shape == (0, 2)


def walls(n: int, rng: np.random.Generator) -> list[shapely.Polygon]:
    """``n`` thin walls scattered over a 40 x 40 m floor, away from the corridor's strip."""
    out = []
    while len(out) < n:
        x, y = rng.uniform(0, 39, 2)
        if 1.0 < y < 6.5:
            continue
        horizontal = rng.random() < 0.5
        out.append(box(x, y, x + 1.0, y + 0.1) if horizontal else box(x, y, x + 0.1, y + 1.0))
    return out


def test_cells_match_the_union_and_ignore_far_polygons() -> None:
    rng = np.random.default_rng(4)
    ws = box(0, 0, 40, 40)
    near = [box(5, 0, 5.2, 2.0), box(9, 2.6, 9.2, 6.4), box(14, 0.0, 14.3, 2.2)]
    P = polyline([(1, 2.3), (12, 2.4), (20, 3.5)], 200)
    overlapping = shapely.GeometryCollection([*near, *(p.buffer(0.05) for p in near)])
    union = shapely.union_all(list(overlapping.geoms))
    ref = build_corridor(P, union, ws)
    check_cells(ref, P, union, ws)
    same = build_corridor(P, overlapping, ws)  # parts that overlap: the same cells
    assert np.array_equal(ref.segment_cell, same.segment_cell)
    assert np.allclose(ref.b, same.b, atol=1e-9)
    # hundreds of walls far from the path (beyond the cells' reach) change nothing
    far = [w for w in walls(400, rng) if w.distance(shapely.LineString(P)) > 3.0]
    assert len(far) > 300
    crowded = shapely.union_all([union, *far])
    many = build_corridor(P, crowded, ws)
    check_cells(many, P, crowded, ws)
    assert np.array_equal(ref.segment_cell, many.segment_cell)
    assert np.allclose(ref.b, many.b, atol=1e-9)
