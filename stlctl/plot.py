"""The three figures of the paper's Fig. 3 (DESIGN §4): ``plan.png``, ``controls.png``,
``trajectory.png``.

- :func:`plot_plan` — Fig. 3a: global waypoints Γ (eq. 21), satisfaction pairs Υ
  (Definition 3.4) and the safe corridor (Alg. 3) over the workspace.
- :func:`plot_controls` — Fig. 3b: the inputs ``u_k = (v_k, ω_k)`` of problem (22) with the
  input bounds of (5c).
- :func:`plot_trajectory` — Fig. 3c: the unicycle's trajectory (eq. 23) coloured by time.

matplotlib is imported inside the functions and only through ``matplotlib.figure.Figure``
(drawn by the Agg canvas on save), so no pyplot global state is touched and nothing needs a
display.  Everything is drawn with collections (scatter, LineCollection, PatchCollection), so
K = 6000 costs about as much as K = 600.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

from stlctl.errors import StlctlError, TrajectoryError
from stlctl.geometry import Shape, grow_polygon
from stlctl.mission import Mission

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

DPI = 150
MAP_WIDTH = 5.75  # inches of map for a wide workspace
MAP_HEIGHT = 7.0  # inches of map for a tall one
MAX_CELLS = 1000  # corridor cells drawn at most (evenly spaced; more only saturate the band)
CMAP = "viridis"
# Region fills (tab10 without grey) and pair-marker colours for compound labels (Dark2).
_REGION_COLOURS = (
    "#1f77b4",
    "#ff7f0e",
    "#2ca02c",
    "#d62728",
    "#9467bd",
    "#8c564b",
    "#e377c2",
    "#bcbd22",
    "#17becf",
)
_PAIR_COLOURS = ("#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d")
_OBSTACLE_FACE = "0.55"
_OBSTACLE_EDGE = "0.25"


# --------------------------------------------------------------------------- public API


def plot_plan(
    mission: Mission,
    waypoints: np.ndarray,
    pairs: Sequence[tuple[int, str]],
    cells: Sequence[BaseGeometry] | None,
    path: Path,
) -> None:
    """Fig. 3a as a PNG at ``path``; see :func:`plan_figure`."""
    _save(plan_figure(mission, waypoints, pairs, cells), path)


def plot_controls(mission: Mission, t: np.ndarray, controls: np.ndarray, path: Path) -> None:
    """Fig. 3b as a PNG at ``path``; see :func:`controls_figure`."""
    _save(controls_figure(mission, t, controls), path)


def plot_trajectory(
    mission: Mission,
    t: np.ndarray,
    states: np.ndarray,
    path: Path,
    *,
    pairs: Sequence[tuple[int, str]] = (),
) -> None:
    """Fig. 3c as a PNG at ``path``; see :func:`trajectory_figure`."""
    _save(trajectory_figure(mission, t, states, pairs=pairs), path)


# --------------------------------------------------------------------------- figures


def plan_figure(
    mission: Mission,
    waypoints: np.ndarray,
    pairs: Sequence[tuple[int, str]],
    cells: Sequence[BaseGeometry] | None,
) -> Figure:
    """Fig. 3a: workspace, obstacles, regions, Γ coloured by time, the pairs Υ and the corridor.

    ``waypoints``: ``(K+1, 3)`` rows ``[t, x, y]`` (eq. 21); ``pairs``: ``(k, label)`` with
    ``0 <= k <= K`` (Definition 3.4); ``cells``: the convex corridor cells ``S_k`` of (22c).
    """
    wp = _as_array(waypoints, "waypoints", cols=3)
    pairs = _check_pairs(pairs, len(wp) - 1, "waypoints")
    fig, ax = _map_figure(mission)
    handles: list[Any] = _draw_map(ax, mission)

    if cells:
        handles.append(_draw_cells(ax, cells))

    t, xy = wp[:, 0], wp[:, 1:3]
    sc = ax.scatter(
        xy[:, 0],
        xy[:, 1],
        c=t,
        cmap=CMAP,
        s=_dot_size(len(wp)),
        linewidths=0,
        zorder=5,
        label="global waypoints Γ",
    )
    handles.append(sc)
    handles.extend(_draw_pairs(ax, mission, xy, pairs))
    handles.append(_draw_start(ax, mission, mission.robot.start))
    _colorbar(fig, ax, sc)
    _finish_map(fig, ax, mission, handles, f"{mission.name}: plan")
    return fig


def controls_figure(mission: Mission, t: np.ndarray, controls: np.ndarray) -> Figure:
    """Fig. 3b: ``v`` (m/s) and ``ω`` (rad/s) against time, zero-order hold as in eq. (23).

    ``t``: ``(K,)`` times of the inputs; ``controls``: ``(K, 2)`` rows ``[v, ω]``.  The bounds
    of the input set U (5c) are drawn dashed.
    """
    from matplotlib.figure import Figure

    tt = _as_array(t, "t", cols=None)
    u = _as_array(controls, "controls", cols=2)
    if len(tt) != len(u):
        raise TrajectoryError(
            f"controls: t has {len(tt)} entries but controls has {len(u)} rows; they must match"
        )
    # Hold the last input for one period so that the last step is visible.
    t_edge = np.append(tt, tt[-1] + mission.tau) if len(tt) else tt
    fig = Figure(figsize=(7.0, 4.2), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    robot = mission.robot
    rows = (
        (u[:, 0], robot.v, "v (m/s)", "#1f77b4"),
        (u[:, 1], robot.omega, "ω (rad/s)", "#d62728"),
    )
    for ax, (vals, bounds, label, colour) in zip(axes, rows, strict=True):
        if len(vals):  # a steps-post line: as stairs() draws it, ~100x faster at K = 6000
            ax.plot(
                t_edge,
                np.append(vals, vals[-1]),
                drawstyle="steps-post",
                color=colour,
                linewidth=1.2,
                label="input",
            )
        lo, hi = float(bounds[0]), float(bounds[1])
        for b in (lo, hi):
            ax.axhline(b, color="0.35", linestyle="--", linewidth=0.9)
        ax.axhline(0.0, color="0.75", linewidth=0.6, zorder=0)
        span = max(hi - lo, 1e-9)
        data_lo = min(lo, float(vals.min())) if len(vals) else lo
        data_hi = max(hi, float(vals.max())) if len(vals) else hi
        ax.set_ylim(data_lo - 0.08 * span, data_hi + 0.08 * span)
        ax.set_ylabel(label)
        ax.grid(True, color="0.9", linewidth=0.6)
        ax.tick_params(direction="in", top=True, right=True)
    handles = [
        _proxy_line("input", color="0.2", linewidth=1.2),
        _proxy_line("bounds (U)", color="0.35", linestyle="--", linewidth=0.9),
    ]
    axes[0].legend(
        handles=handles, loc="lower left", bbox_to_anchor=(1.01, 0.0), frameon=False, fontsize=8
    )
    if len(t_edge):
        axes[1].set_xlim(float(t_edge[0]), float(t_edge[-1]))
    axes[1].set_xlabel("t (s)")
    axes[0].set_title(f"{mission.name}: controls")
    return fig


def trajectory_figure(
    mission: Mission,
    t: np.ndarray,
    states: np.ndarray,
    *,
    pairs: Sequence[tuple[int, str]] = (),
) -> Figure:
    """Fig. 3c: the position trajectory of (23) coloured by time, with start, end and headings.

    ``t``: ``(K+1,)``; ``states``: ``(K+1, 3)`` rows ``[x, y, θ]``; ``pairs``: optional
    ``(k, label)`` steps to mark (Definition 3.4).
    """
    from matplotlib.collections import LineCollection

    tt = _as_array(t, "t", cols=None)
    x = _as_array(states, "states", cols=3)
    if len(tt) != len(x):
        raise TrajectoryError(
            f"trajectory: t has {len(tt)} entries but states has {len(x)} rows; they must match"
        )
    if len(x) == 0:
        raise TrajectoryError("trajectory: states is empty; need at least the start state")
    pairs = _check_pairs(pairs, len(x) - 1, "states")
    fig, ax = _map_figure(mission)
    handles: list[Any] = _draw_map(ax, mission)

    xy = x[:, :2]
    if len(xy) >= 2:
        segs = np.stack([xy[:-1], xy[1:]], axis=1)
        lc = LineCollection(segs, cmap=CMAP, linewidths=2.0, zorder=5, capstyle="round")
        lc.set_array(0.5 * (tt[:-1] + tt[1:]))
        lc.set_clim(float(tt[0]), float(max(tt[-1], tt[0] + 1e-9)))
        ax.add_collection(lc)
        _colorbar(fig, ax, lc)
        handles.append(_proxy_line("trajectory"))
        _draw_headings(ax, mission, x)
        handles.append(
            _proxy_line(
                "heading θ",
                color="0.15",
                linestyle="none",
                marker=r"$\rightarrow$",
                markersize=11,
            )
        )
    handles.append(_draw_start(ax, mission, x[0]))
    (end,) = ax.plot(
        [xy[-1, 0]],
        [xy[-1, 1]],
        marker="s",
        markersize=7,
        color="black",
        markerfacecolor="white",
        markeredgewidth=1.5,
        linestyle="none",
        zorder=10,
        label="end",
    )
    handles.append(end)
    handles.extend(_draw_pairs(ax, mission, xy, pairs))
    _finish_map(fig, ax, mission, handles, f"{mission.name}: trajectory")
    return fig


# --------------------------------------------------------------------------- validation


def _as_array(a: Any, name: str, *, cols: int | None) -> np.ndarray:
    """``a`` as a finite float array of shape ``(N, cols)`` (or ``(N,)`` when ``cols`` is None)."""
    try:
        arr = np.asarray(a, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TrajectoryError(f"{name}: expected an array of numbers ({exc})") from None
    want = "(N,)" if cols is None else f"(N, {cols})"
    if cols is not None and arr.size == 0:
        arr = arr.reshape(0, cols)
    ok = arr.ndim == 1 if cols is None else arr.ndim == 2 and arr.shape[1] == cols
    if not ok:
        raise TrajectoryError(f"{name}: expected shape {want}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise TrajectoryError(f"{name}: non-finite value at index {tuple(int(i) for i in bad)}")
    return arr


def _check_pairs(pairs: Sequence[tuple[int, str]], K: int, against: str) -> list[tuple[int, str]]:
    """The pairs as ``(int k, str label)`` with ``0 <= k <= K``."""
    out: list[tuple[int, str]] = []
    for i, pair in enumerate(pairs):
        try:
            k, label = pair
        except (TypeError, ValueError):
            raise TrajectoryError(f"pairs[{i}]: expected (k, label), got {pair!r}") from None
        if isinstance(k, bool) or not float(k).is_integer():
            raise TrajectoryError(f"pairs[{i}]: step k must be an integer, got {k!r}")
        k = int(k)
        if not 0 <= k <= K:
            raise TrajectoryError(
                f"pairs[{i}]: step k={k} is outside 0..{K} (the rows of {against})"
            )
        out.append((k, str(label)))
    return out


# --------------------------------------------------------------------------- drawing helpers


def _map_figure(mission: Mission) -> tuple[Figure, Axes]:
    """A figure sized to the workspace's aspect ratio with one equal-aspect axes."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.5, 5.5), layout="constrained")  # resized in _finish_map
    ax = fig.add_subplot()
    ax.set_aspect("equal", adjustable="box")
    return fig, ax


def _region_colours(mission: Mission) -> dict[str, str]:
    return {
        name: _REGION_COLOURS[i % len(_REGION_COLOURS)] for i, name in enumerate(mission.regions)
    }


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


def _draw_map(ax: Axes, mission: Mission) -> list[Any]:
    """Workspace outline, obstacles (and grown outlines), labelled regions; legend handles."""
    from matplotlib.patches import Patch

    handles: list[Any] = []
    ws = _shape_patch(mission.workspace, facecolor="none", edgecolor="black", linewidth=1.3)
    if ws is not None:
        ax.add_patch(ws)

    for name, shape in mission.regions.items():
        colour = _region_colours(mission)[name]
        fill = _shape_patch(shape, facecolor=colour, edgecolor="none", alpha=0.22, zorder=1)
        edge = _shape_patch(shape, facecolor="none", edgecolor=colour, linewidth=1.1, zorder=2)
        for p in (fill, edge):
            if p is not None:
                ax.add_patch(p)
        if shape.kind == "circle" and shape.center is not None:
            lx, ly = shape.center
        else:
            rp = shape.geom.representative_point()
            lx, ly = rp.x, rp.y
        ax.text(
            lx,
            ly,
            name,
            ha="center",
            va="center",
            fontsize=10,
            fontweight="bold",
            color=colour,
            zorder=9,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.7},
        )

    radius = float(mission.robot.radius)
    for shape in mission.obstacles:
        p = _shape_patch(
            shape, facecolor=_OBSTACLE_FACE, edgecolor=_OBSTACLE_EDGE, linewidth=0.8, zorder=3
        )
        if p is not None:
            ax.add_patch(p)
        if radius > 0:
            g = _shape_patch(
                shape,
                grow=radius,
                facecolor="none",
                edgecolor=_OBSTACLE_EDGE,
                linewidth=0.8,
                linestyle="--",
                zorder=3,
            )
            if g is not None:
                ax.add_patch(g)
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
    discretisation nearly coincide, and thousands of overlapping outlines only saturate.
    """
    from matplotlib.collections import PathCollection

    cells = list(cells)
    if len(cells) > MAX_CELLS:
        keep = np.unique(np.linspace(0, len(cells) - 1, MAX_CELLS).round().astype(int))
        cells = [cells[i] for i in keep]
    paths = [p for p in (_mpl_path(c) for c in cells) if p is not None]
    n = max(len(paths), 1)
    alpha = float(np.clip(4.0 / math.sqrt(n), 0.06, 0.6))
    coll = PathCollection(
        paths,
        facecolors="none",
        edgecolors=(0.85, 0.1, 0.1, alpha),
        linewidths=0.8 if n < 100 else 0.45,
        zorder=4,
        label="corridor cells",
    )
    ax.add_collection(coll)
    return _proxy_line("corridor cells", color=(0.85, 0.1, 0.1, 0.8), linewidth=1.0)


MAX_PAIR_RINGS = 40  # rings drawn per pair label; denser sets are thinned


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
        ks = np.asarray(by_label[label], dtype=int)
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
            + (f" ({len(ks)} steps, every {every}th shown)" if dense else ""),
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


def _proxy_line(label: str, **kw: Any) -> Any:
    from matplotlib.lines import Line2D

    kw.setdefault("color", "#21918c")
    kw.setdefault("linewidth", 2.0)
    return Line2D([], [], label=label, **kw)


def _extent(mission: Mission) -> float:
    xmin, ymin, xmax, ymax = mission.workspace.geom.bounds
    return max(xmax - xmin, ymax - ymin, 1e-9)


def _dot_size(n: int) -> float:
    return float(np.clip(4000.0 / max(n, 1), 1.0, 9.0))


def _colorbar(fig: Figure, ax: Axes, mappable: Any) -> None:
    cb = fig.colorbar(mappable, ax=ax, shrink=0.85, pad=0.02, fraction=0.04)
    cb.set_label("t (s)")


def _finish_map(fig: Figure, ax: Axes, mission: Mission, handles: list[Any], title: str) -> None:
    """Limits to the workspace, labels, title, and the legend below the map."""
    xmin, ymin, xmax, ymax = mission.workspace.geom.bounds
    pad = 0.02 * _extent(mission)
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    ax.tick_params(direction="in", top=True, right=True)
    # Size the figure to the map: equal aspect leaves no slack, so fit the figure to the map's
    # aspect (at most 5.75 in wide, 7 in tall) plus colourbar, labels and legend rows.
    w = max(xmax - xmin + 2 * pad, 1e-9)
    h = max(ymax - ymin + 2 * pad, 1e-9)
    map_w, map_h = MAP_WIDTH, MAP_WIDTH * h / w
    if map_h > MAP_HEIGHT:
        map_w, map_h = MAP_HEIGHT * w / h, MAP_HEIGHT
    width = max(map_w + 1.75, 6.0)
    ncol = max(1, min(len(handles), 4, int(width // 1.9)))
    rows = math.ceil(len(handles) / ncol) if handles else 0
    fig.set_size_inches(width, max(map_h + 1.0 + 0.2 * rows, 3.0))
    if handles:
        fig.legend(
            handles=handles,
            loc="outside lower center",
            ncol=ncol,
            frameon=False,
            fontsize=8,
            handletextpad=0.5,
            columnspacing=1.4,
        )


def _save(fig: Figure, path: Path) -> None:
    """Write ``fig`` as PNG at :data:`DPI`; an unwritable path is a named error."""
    p = Path(path)
    try:
        fig.savefig(p, dpi=DPI, format="png")
    except OSError as exc:
        raise StlctlError(f"cannot write plot '{p}': {exc.strerror or exc}") from None


__all__ = [
    "controls_figure",
    "plan_figure",
    "plot_controls",
    "plot_plan",
    "plot_trajectory",
    "trajectory_figure",
]
