"""Shapes of a mission file (box, polygon, circle; occupancy maps in load.py) -> :class:`Shape`.

The variants and their keys come from :data:`stlctl.mission.table.SHAPES`; this module adds the
rules a schema cannot say (ordered box corners, simple polygons) and the workspace tests.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

import numpy as np

from stlctl.geometry import Shape
from stlctl.mission.table import SHAPES, Key
from stlctl.mission.values import expected_of, fail, join, mapping, number, numbers, what


def shape_expected(key: Key) -> str:
    return "a shape (" + ", ".join(f"{{{k}: ...}}" for k in key.keys) + ")"


def variant(key: Key, v: Any, path: str) -> tuple[str, Mapping[str, Any]]:
    """Which variant of the ``shape`` key ``v`` is, with its keys checked."""
    kinds = tuple(key.keys)
    allowed: dict[str, Any] = {k: None for k in kinds}
    for body in key.keys.values():
        allowed.update(dict.fromkeys(body.keys))
    if not isinstance(v, Mapping):
        raise fail(path, f"expected {shape_expected(key)}, got {what(v)}")
    m = mapping(v, path, key, allowed=allowed)
    leads = [k for k in m if k in kinds]
    if len(leads) != 1:
        got = " and ".join(f"'{k}'" for k in leads) if leads else "none"
        raise fail(path, f"expected exactly one shape key ({', '.join(kinds)}), got {got}")
    kind = leads[0]
    mapping(m, path, key.keys[kind])  # extra keys must belong to this variant
    return kind, m


def shape(key: Key, v: Any, path: str) -> Shape:
    """A box, polygon or circle as the ``shape`` key ``key`` allows it."""
    kind, m = variant(key, v, path)
    body, sub = m[kind], join(path, kind)
    if kind == "box":
        return _box(body, sub)
    if kind == "polygon":
        return polygon(body, sub)
    if kind == "circle":
        return _circle(body, sub)
    raise fail(path, f"a {kind} is not allowed here; expected {shape_expected(key)}")


def _box(body: Any, path: str) -> Shape:
    k = SHAPES["box"].keys["box"]
    xmin, ymin, xmax, ymax = numbers(body, path, k.n, expected_of(k))
    if not (xmin < xmax and ymin < ymax):
        raise fail(
            path,
            f"expected xmin < xmax and ymin < ymax, got [{xmin:g}, {ymin:g}, {xmax:g}, "
            f"{ymax:g}] (swapped or empty box)",
        )
    return Shape.make_box(xmin, ymin, xmax, ymax)


def _circle(body: Any, path: str) -> Shape:
    k = SHAPES["circle"].keys["circle"]
    c = mapping(body, path, k)
    ck, rk = k.keys["center"], k.keys["radius"]
    cx, cy = numbers(c["center"], join(path, "center"), ck.n, expected_of(ck))
    rpath = join(path, "radius")
    r = number(c["radius"], rpath, expected_of(rk))
    if r <= 0:
        raise fail(rpath, f"expected {expected_of(rk)}, got {r:g}")
    return Shape.make_circle(cx, cy, r)


def polygon(v: Any, path: str) -> Shape:
    """A simple polygon with non-zero area from ``[[x, y], ...]`` (a closing point dropped)."""
    import shapely
    from shapely.geometry import Polygon

    k = SHAPES["polygon"].keys["polygon"]
    assert k.item is not None
    if not isinstance(v, list | tuple):
        raise fail(path, f"expected {expected_of(k)}, got {what(v)}")
    pts = [numbers(p, f"{path}[{i}]", 2, expected_of(k.item)) for i, p in enumerate(v)]
    if len(pts) >= 2 and pts[0] == pts[-1]:
        pts = pts[:-1]  # a closed ring written out: drop the repeated first point
    if len(pts) < k.min_items:
        n = len(pts)
        raise fail(path, f"expected {expected_of(k)}, got {n} point{'s' * (n != 1)}")
    rel = np.asarray(pts) - pts[0]
    cross = np.multiply.outer(rel[:, 0], rel[:, 1])
    cross -= np.multiply.outer(rel[:, 1], rel[:, 0])  # rel[i] x rel[j]: all 0 iff collinear
    scale = max(1.0, float(np.abs(rel).max()))
    if float(np.abs(cross).max()) <= 1e-12 * scale * scale:
        raise fail(path, "expected a polygon with non-zero area, got collinear points")
    poly = Polygon(pts)
    if not poly.is_valid:
        reason = shapely.is_valid_reason(poly)
        m = re.match(r"([^\[]+)\[([-\d.eE+]+) ([-\d.eE+]+)\]", reason)
        if m:
            where = f"{m.group(1).strip().lower()} at ({float(m.group(2)):g}, "
            where += f"{float(m.group(3)):g})"
        else:
            where = reason.lower()
        raise fail(
            path, f"expected a simple polygon (edges must not cross), got one with a {where}"
        )
    if poly.area <= 1e-12:
        raise fail(path, "expected a polygon with non-zero area, got collinear points")
    return Shape.make_polygon([(x, y) for x, y in pts])


__all__ = ["polygon", "shape", "shape_expected", "variant"]
