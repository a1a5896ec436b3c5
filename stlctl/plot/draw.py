"""The layers of a map: workspace, obstacles (grown by the robot's radius), regions, the safe
corridor cells (Alg. 3), the satisfaction pairs (Definition 3.4), start and headings."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

from stlctl.geometry import Shape, grow_polygon
from stlctl.mission import Mission
from stlctl.plot.labels import label_position
from stlctl.plot.layout import _extent, _proxy_line, _text_size
from stlctl.plot.moving import draw_moving
from stlctl.plot.options import (
    _OBSTACLE_EDGE,
    _OBSTACLE_FACE,
    _PAIR_COLOURS,
    MAX_CELLS,
    MAX_PAIR_RINGS,
    REGION_COLOURS,
    ordinal,
)

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.axes import Axes


def _region_colours(mission: Mission) -> dict[str, str]:
    return {name: REGION_COLOURS[i % len(REGION_COLOURS)] for i, name in enumerate(mission.regions)}


def _pair_colours(mission: Mission, labels: Sequence[str]) -> dict[str, str]:
    """A region's own colour for a single-region label, otherwise a colour of its own."""
    regions = _region_colours(mission)
    out: dict[str, str] = {}
    j = 0
    for label in sorted(set(labels)):
        if label in regions:
            out[label] = regions[label]
        else:
            out[label] = _PAIR_COLOURS[j % len(_PAIR_COLOURS)]
            j += 1
    return out


def _mpl_path(geom: BaseGeometry) -> Any:
    """A matplotlib Path for a (multi)polygon, holes included."""
    from matplotlib.path import Path as MplPath

    verts: list[np.ndarray] = []
    codes: list[np.ndarray] = []
    for poly in _polygons(geom):
        for ring in (poly.exterior, *poly.interiors):
            pts = np.asarray(ring.coords)[:, :2]
            if len(pts) < 3:
                continue
            c = np.full(len(pts), MplPath.LINETO, dtype=np.uint8)
            c[0] = MplPath.MOVETO
            c[-1] = MplPath.CLOSEPOLY
            verts.append(pts)
            codes.append(c)
    if not verts:
        return None
    return MplPath(np.concatenate(verts), np.concatenate(codes))


def _polygons(geom: BaseGeometry) -> list[Polygon]:
    if geom is None or geom.is_empty:
        return []
    if isinstance(geom, Polygon):
        return [geom]
    if isinstance(geom, MultiPolygon):
        return list(geom.geoms)
    return [g for g in getattr(geom, "geoms", []) if isinstance(g, Polygon) and not g.is_empty]


def _shape_patch(shape: Shape, grow: float = 0.0, **kw: Any) -> Any:
    """A matplotlib patch for a shape: a true Circle for circles, else the polygon."""
    from matplotlib.patches import Circle, PathPatch

    if shape.kind == "circle" and shape.center is not None and shape.radius is not None:
        return Circle(shape.center, shape.radius + grow, **kw)
    geom = grow_polygon(shape.geom, grow) if grow > 0 else shape.geom
    mpath = _mpl_path(geom)
    return PathPatch(mpath, **kw) if mpath is not None else None


def _avoid_points(mission: Mission, xy: np.ndarray) -> np.ndarray:
    """Points a region label should keep away from: the path and the start."""
    start = np.asarray(mission.robot.start[:2], dtype=float)[None, :]
    return np.vstack([xy.reshape(-1, 2), start])


def _draw_map(
    ax: Axes,
    mission: Mission,
    *,
    avoid: np.ndarray | None = None,
    taken: Sequence[tuple[float, float, float, float]] = (),
    colours: Mapping[str, str] | None = None,
    edge_style: str = "-",
    fontsize: float = 10.0,
) -> list[Any]:
    """Workspace outline, obstacles (and grown outlines), labelled regions, moving obstacles
    (:mod:`stlctl.plot.moving`); legend handles.

    Region names sit where the path and the start are not (:func:`label_position`), drawn
    under the path, so they never hide it.  ``colours`` (region -> colour) and
    ``edge_style`` replace the regions' own colours and solid outlines (a team's figures
    keep the robots' colours for the robots); ``fontsize`` the names' type size.
    """
    ws = _shape_patch(mission.workspace, facecolor="none", edgecolor="black", linewidth=1.3)
    if ws is not None:
        ax.add_patch(ws)
    _draw_regions(ax, mission, np.zeros((0, 2)) if avoid is None else avoid, list(taken),
                  colours, edge_style, fontsize)  # fmt: skip
    return [*_draw_obstacles(ax, mission), *draw_moving(ax, mission)]


def _draw_regions(
    ax: Axes,
    mission: Mission,
    avoid: np.ndarray,
    taken: list[tuple[float, float, float, float]],
    colours: Mapping[str, str] | None = None,
    edge_style: str = "-",
    fontsize: float = 10.0,
) -> None:
    """Each region filled and outlined in its colour, its name placed by
    :func:`label_position` (``taken`` grows by each name's box)."""
    colours = _region_colours(mission) if colours is None else colours
    for name, shape in mission.regions.items():
        colour = colours[name]
        fill = _shape_patch(shape, facecolor=colour, edgecolor=colour, alpha=0.22, zorder=1)
        edge = _shape_patch(shape, facecolor="none", edgecolor=colour, linewidth=1.1, zorder=2,
                            linestyle=edge_style)  # fmt: skip
        for p in (fill, edge):
            if p is not None:
                ax.add_patch(p)
        fs = fontsize
        size = _text_size(mission, name, fs)
        room = 0.9 * (mission.workspace.geom.bounds[2] - mission.workspace.geom.bounds[0])
        if size[0] > room:  # a name wider than the map: smaller type
            fs = max(4.0, fs * room / size[0])
            size = _text_size(mission, name, fs)
        lx, ly = label_position(shape, avoid, taken, size, mission.workspace.geom.bounds)
        taken.append((lx, ly, *size))
        ax.text(
            lx,
            ly,
            name,
            ha="center",
            va="center",
            fontsize=fs,
            fontweight="bold",
            color=colour,
            zorder=4.5,
            clip_on=True,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.6},
        )


def _draw_obstacles(ax: Axes, mission: Mission) -> list[Any]:
    """The obstacles as one collection, and their outlines grown by the robot's radius
    (what the planner keeps the robot's centre out of); their legend handles."""
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Patch

    handles: list[Any] = []
    radius = float(mission.robot.radius)
    patches = [_shape_patch(s) for s in mission.obstacles]
    patches = [p for p in patches if p is not None]
    if patches:
        ax.add_collection(
            PatchCollection(
                patches,
                facecolor=_OBSTACLE_FACE,
                edgecolor=_OBSTACLE_EDGE,
                linewidth=0.8,
                zorder=3,
            )
        )
    if radius > 0:
        grown = [_shape_patch(s, grow=radius) for s in mission.obstacles]
        grown = [p for p in grown if p is not None]
        if grown:
            ax.add_collection(
                PatchCollection(
                    grown,
                    facecolor="none",
                    edgecolor=_OBSTACLE_EDGE,
                    linewidth=0.8,
                    linestyle="--",
                    zorder=3,
                )
            )
    if mission.obstacles:
        handles.append(Patch(facecolor=_OBSTACLE_FACE, edgecolor=_OBSTACLE_EDGE, label="obstacle"))
        if radius > 0:
            handles.append(
                _proxy_line(
                    f"obstacle grown by radius {radius:g} m", color=_OBSTACLE_EDGE, linestyle="--"
                )
            )
    return handles


def _draw_cells(ax: Axes, cells: Sequence[BaseGeometry]) -> Any:
    """The corridor cells (Alg. 3) as red translucent outlines, one collection.

    At most :data:`MAX_CELLS` evenly spaced cells are drawn: consecutive cells of a fine
    discretisation nearly coincide, and thousands of overlapping outlines only saturate.  The
    more cells, the thinner and fainter each outline.
    """
    from matplotlib.collections import PathCollection

    cells = list(cells)
    if len(cells) > MAX_CELLS:
        keep = np.unique(np.linspace(0, len(cells) - 1, MAX_CELLS).round().astype(int))
        cells = [cells[i] for i in keep]
    paths = [p for p in (_mpl_path(c) for c in cells) if p is not None]
    n = max(len(paths), 1)
    alpha = float(np.clip(4.0 / math.sqrt(n), 0.06, 0.6))
    width = float(np.clip(3.0 / math.sqrt(n), 0.25, 0.8))
    coll = PathCollection(
        paths,
        facecolors="none",
        edgecolors=(0.85, 0.1, 0.1, alpha),
        linewidths=width,
        zorder=4,
        label="corridor cells",
        rasterized=n > 300,
    )
    ax.add_collection(coll)
    return _proxy_line(
        f"corridor cells ({len(cells)})" if n > 1 else "corridor cell",
        color=(0.85, 0.1, 0.1, 0.8),
        linewidth=1.0,
    )


def _draw_pairs(
    ax: Axes, mission: Mission, xy: np.ndarray, pairs: Sequence[tuple[int, str]]
) -> list[Any]:
    """Hollow circles at the pair steps, one colour and one legend entry per label."""
    if not pairs:
        return []
    colours = _pair_colours(mission, [label for _, label in pairs])
    by_label: dict[str, list[int]] = {}
    for k, label in pairs:
        by_label.setdefault(label, []).append(k)
    handles = []
    for label in sorted(by_label):
        ks = np.unique(np.asarray(by_label[label], dtype=int))
        dense = len(ks) > MAX_PAIR_RINGS  # a G sub-task pins every step: draw a thinned run
        every = int(np.ceil(len(ks) / MAX_PAIR_RINGS)) if dense else 1
        shown = ks[::every]
        h = ax.scatter(
            xy[shown, 0],
            xy[shown, 1],
            s=60 if not dense else 14,
            facecolors="none",
            edgecolors=colours[label],
            linewidths=1.6 if not dense else 0.9,
            zorder=7,
            label=f"pair: {label}"
            + (f" ({len(ks)} steps, every {ordinal(every)} shown)" if dense else ""),
        )
        handles.append(h)
    return handles


def _draw_start(ax: Axes, mission: Mission, pose: Sequence[float]) -> Any:
    """The start as a triangle in data coordinates pointing along the heading θ."""
    from matplotlib.patches import Polygon as MplPolygon

    x0, y0 = float(pose[0]), float(pose[1])
    th = float(pose[2]) if len(pose) > 2 else 0.0
    size = 0.025 * _extent(mission)
    c, s = math.cos(th), math.sin(th)
    local = np.array([[1.0, 0.0], [-0.6, 0.55], [-0.6, -0.55]]) * size
    rot = np.array([[c, -s], [s, c]])
    tri = local @ rot.T + np.array([x0, y0])
    patch = MplPolygon(
        tri,
        closed=True,
        facecolor="black",
        edgecolor="white",
        linewidth=0.8,
        zorder=10,
        label="start",
    )
    ax.add_patch(patch)
    return _proxy_line("start (heading)", color="black", linestyle="none", marker=">", markersize=7)


def _draw_headings(ax: Axes, mission: Mission, states: np.ndarray, n: int = 10) -> Any:
    """A few heading arrows (cos θ, sin θ) spaced evenly along the path's arc length."""
    xy = states[:, :2]
    seg = np.hypot(*np.diff(xy, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] > 0:
        targets = np.linspace(0.0, s[-1], n + 2)[1:-1]
        idx = np.unique(np.clip(np.searchsorted(s, targets), 0, len(xy) - 1))
    else:
        idx = np.array([0])
    L = 0.045 * _extent(mission)
    th = states[idx, 2]
    return ax.quiver(
        xy[idx, 0],
        xy[idx, 1],
        L * np.cos(th),
        L * np.sin(th),
        angles="xy",
        scale_units="xy",
        scale=1.0,
        width=0.004,
        headwidth=4,
        headlength=4.5,
        color="0.15",
        zorder=6,
        label="heading θ",
    )
