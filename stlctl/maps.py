"""Occupancy-grid maps (ROS map_server / nav2 format) -> polygon obstacles.

A map is a YAML file (``image``, ``resolution``, ``origin`` [x, y, yaw], ``occupied_thresh``,
``free_thresh``, ``negate``, ``mode``) naming a PGM or PNG image; the image path is relative to
the YAML file.  Each pixel gets an occupancy ``occ`` in [0, 1] as map_server computes it
(``1 - lightness``, or ``lightness`` with ``negate``; ``raw`` mode: the value / 100).  A cell is
**free only when it is known and** ``occ <= free_thresh``; occupied cells, cells in between
and unknown cells (trinary in-between values, transparent pixels in ``scale`` mode, raw values
above 100) are all obstacles: the planner never enters space the map does not know is free.

:func:`grid_polygons` turns the obstacle cells into few polygons without holes: runs of cells in
each row become boxes, boxes on consecutive rows with the same columns merge, ``union_all``
joins them, Douglas-Peucker simplifies to ``tolerance`` (default half a cell) and the result is
grown by the same tolerance (and united with the cells, should GEOS's simplification have cut a
corner by more), so every obstacle cell stays covered.  Holes (rooms enclosed by
walls) are cut open, so each obstacle is a simple polygon like the ones a mission file gives.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Polygon, box
from shapely.geometry.base import BaseGeometry

from stlctl.errors import MissionError

MODES = ("trinary", "scale", "raw")
DEFAULT_OCCUPIED_THRESH = 0.65  # nav2's defaults
DEFAULT_FREE_THRESH = 0.25
MAX_CELLS = 100_000_000  # refuses runaway images (a 10 km map at 1 mm)


@dataclass(frozen=True)
class OccupancyGrid:
    """An obstacle mask (``True`` = not known free), rows from the top of the image down."""

    obstacle: np.ndarray
    resolution: float
    origin: tuple[float, float, float]
    source: str = ""

    def polygons(
        self, tolerance: float | None = None, clip: BaseGeometry | None = None
    ) -> list[Polygon]:
        """The obstacle cells as simple polygons in world coordinates (see the module)."""
        return grid_polygons(self.obstacle, self.resolution, self.origin, tolerance, clip)


def _bad(file: str, key: str, message: str) -> MissionError:
    return MissionError(message, path=key, file=file)


def _num(data: Mapping[str, Any], key: str, file: str, default: float | None = None) -> float:
    v = data.get(key, default)
    if v is None:
        raise _bad(file, "", f"missing required key '{key}'")
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise _bad(file, key, f"expected a finite number, got {v!r}")
    return float(v)


def _meta(data: Any, file: str) -> dict[str, Any]:
    """The map YAML's values checked (unknown keys are ignored: other tools add their own)."""
    if not isinstance(data, Mapping):
        raise _bad(file, "", "expected a map_server YAML mapping (image, resolution, origin)")
    image = data.get("image")
    if not isinstance(image, str) or not image.strip():
        raise _bad(file, "image", f"expected the image file name (PGM or PNG), got {image!r}")
    res = _num(data, "resolution", file)
    if res <= 0:
        raise _bad(file, "resolution", f"expected metres per cell > 0, got {res:g}")
    origin = data.get("origin")
    if not isinstance(origin, list | tuple) or len(origin) not in (2, 3):
        raise _bad(file, "origin", f"expected [x, y, yaw] of the lower-left cell, got {origin!r}")
    o = [_num({"origin": x}, "origin", file) for x in origin]
    occ = _num(data, "occupied_thresh", file, DEFAULT_OCCUPIED_THRESH)
    free = _num(data, "free_thresh", file, DEFAULT_FREE_THRESH)
    if not 0 <= free <= occ <= 1:
        raise _bad(
            file,
            "free_thresh",
            f"expected 0 <= free_thresh <= occupied_thresh <= 1, got {free:g} and {occ:g}",
        )
    negate = data.get("negate", 0)
    if negate not in (0, 1) or isinstance(negate, float):
        raise _bad(file, "negate", f"expected 0 or 1 (or false/true), got {negate!r}")
    mode = data.get("mode", "trinary")
    if mode not in MODES:
        raise _bad(file, "mode", f"expected one of {', '.join(MODES)}, got {mode!r}")
    yaw = o[2] if len(o) == 3 else 0.0
    return {"image": image, "resolution": res, "origin": (o[0], o[1], yaw), "free": free,
            "negate": bool(negate), "mode": mode}  # fmt: skip


def read_map(path: str | Path) -> OccupancyGrid:
    """Read a map_server YAML file and its image (Pillow) into an :class:`OccupancyGrid`."""
    import yaml

    file = str(path)
    try:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise _bad(file, "", "no such map file; expected a map_server YAML file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise _bad(file, "", f"cannot be read ({exc})") from None
    except yaml.YAMLError as exc:
        raise _bad(file, "", f"invalid YAML: {exc}") from None
    meta = _meta(data, file)
    image = Path(path).parent / meta["image"]
    occ, known = _occupancy(image, file, meta["negate"], meta["mode"])
    obstacle = ~known | (occ > meta["free"])
    return OccupancyGrid(obstacle, meta["resolution"], meta["origin"], file)


def _occupancy(image: Path, file: str, negate: bool, mode: str) -> tuple[np.ndarray, np.ndarray]:
    """Per cell: the occupancy in [0, 1] and whether the cell is known (map_server's rules)."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(image) as img:
            w, h = img.size
            if w * h > MAX_CELLS:
                raise _bad(file, "image", f"{image} has {w} x {h} cells; at most {MAX_CELLS:,}")
            if img.mode in ("I", "I;16", "I;16B", "F"):
                raw = np.asarray(img, dtype=float)
                light, alpha = raw / (65535.0 if raw.max() > 255 else 255.0), None
            else:
                rgba = np.asarray(img.convert("RGBA"), dtype=float) / 255.0
                light = rgba[..., :3].mean(axis=2)  # colours averaged, as map_server does
                alpha = rgba[..., 3] if "A" in img.mode or "transparency" in img.info else None
    except FileNotFoundError:
        raise _bad(file, "image", f"no such image file {image}") from None
    except (UnidentifiedImageError, OSError, ValueError) as exc:
        raise _bad(file, "image", f"{image} is not a readable PGM/PNG image ({exc})") from None
    known = np.ones(light.shape, dtype=bool)
    if mode == "raw":
        value = np.rint(light * 255.0)
        known = value <= 100
        return np.minimum(value, 100.0) / 100.0, known
    occ = light if negate else 1.0 - light
    if mode == "scale" and alpha is not None:
        known = alpha >= 1.0
    return occ, known


def grid_polygons(
    obstacle: np.ndarray,
    resolution: float,
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0),
    tolerance: float | None = None,
    clip: BaseGeometry | None = None,
) -> list[Polygon]:
    """Obstacle cells -> simple polygons (no holes) covering them, in world coordinates.

    ``obstacle[r, c]`` is the cell in image row ``r`` (top first) and column ``c``; the
    lower-left corner of the lower-left cell is at ``origin[:2]``, rotated by ``origin[2]``.
    ``tolerance`` (m, default half a cell) bounds the simplification; the polygons are grown by
    it.  ``clip`` (e.g. the workspace) keeps only what lies in it.
    """
    cells = _merged_cells(np.asarray(obstacle, dtype=bool))
    if cells.is_empty:
        return []
    tol = 0.5 * resolution if tolerance is None else float(tolerance)
    t = tol / resolution  # in cell units: the union works on exact integer coordinates
    if t > 0:  # simplified, grown, and the cells added back where simplification cut more
        simple = shapely.simplify(cells, t, preserve_topology=True)  # than t (GEOS may)
        cells = shapely.union(simple.buffer(t, join_style="mitre", mitre_limit=2.0), cells)
    x0, y0, yaw = origin
    c, s = math.cos(yaw), math.sin(yaw)
    m = np.array([[c * resolution, -s * resolution], [s * resolution, c * resolution]])
    world = shapely.transform(cells, lambda xy: xy @ m.T + (x0, y0))
    if clip is not None:
        world = shapely.intersection(world, clip)
    return [p for g in _polygons(world) for p in without_holes(g)]


def _merged_cells(mask: np.ndarray) -> BaseGeometry:
    """The union of the obstacle cells, in cell units with y up (row 0 of ``mask`` on top)."""
    if mask.ndim != 2:
        raise ValueError(f"expected a 2-D grid, got shape {mask.shape}")
    up = mask[::-1]  # row i now spans y in [i, i + 1]
    pad = np.zeros((up.shape[0], up.shape[1] + 2), dtype=np.int8)
    pad[:, 1:-1] = up
    step = np.diff(pad, axis=1)
    rows, c0 = np.nonzero(step == 1)  # run starts (row-major: they pair with the ends)
    _, c1 = np.nonzero(step == -1)
    if len(rows) == 0:
        return Polygon()
    order = np.lexsort((rows, c1, c0))  # same columns together, rows ascending
    rows, c0, c1 = rows[order], c0[order], c1[order]
    new = np.ones(len(rows), dtype=bool)
    new[1:] = (c0[1:] != c0[:-1]) | (c1[1:] != c1[:-1]) | (rows[1:] != rows[:-1] + 1)
    first = np.flatnonzero(new)
    top = np.maximum.reduceat(rows, first) + 1
    boxes = shapely.box(c0[first], rows[first], c1[first], top)
    return shapely.union_all(boxes)


def _polygons(g: BaseGeometry) -> list[Polygon]:
    """The polygons of any geometry (collections flattened, lines and points dropped)."""
    if g.is_empty:
        return []
    if isinstance(g, Polygon):
        return [g]
    return [p for part in getattr(g, "geoms", ()) for p in _polygons(part)]


def without_holes(poly: Polygon) -> list[Polygon]:
    """``poly`` cut into polygons without holes.

    A piece with holes is cut by a vertical line through its median hole (so both sides keep
    about half the holes); a hole a line passes through is opened.
    """
    out: list[Polygon] = []
    todo = [poly]
    while todo:
        p = todo.pop()
        if not p.interiors:
            if p.area > 0:
                out.append(p)
            continue
        xs = sorted(Polygon(h).representative_point().x for h in p.interiors)
        x = xs[len(xs) // 2]
        xmin, ymin, xmax, ymax = p.bounds
        for side in (
            box(xmin - 1.0, ymin - 1.0, x, ymax + 1.0),
            box(x, ymin - 1.0, xmax + 1.0, ymax + 1.0),
        ):
            todo.extend(_polygons(p.intersection(side)))
    return out


__all__ = ["MODES", "OccupancyGrid", "grid_polygons", "read_map", "without_holes"]
