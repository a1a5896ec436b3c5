"""The figures of a result folder (design §4): the paper's Fig. 3 and the robustness signals.

- :func:`plan_figure` — Fig. 3a: global waypoints Γ (eq. 21), satisfaction pairs Υ
  (Definition 3.4) with their times, and the safe corridor (Alg. 3) over the workspace.
- :func:`controls_figure` — Fig. 3b: the inputs ``u_k = (v_k, ω_k)`` of problem (22) with the
  input bounds of (5c).
- :func:`trajectory_figure` — Fig. 3c: the unicycle's trajectory (eq. 23) coloured by time.
- :func:`robustness_figure` — ``ρ(φ_i, x, t)`` over time for every top-level sub-task φ_i of
  eq. (4c), as an STL monitor (rtamt) plots it.

matplotlib is imported inside the functions and only through ``matplotlib.figure.Figure`` and
the Agg canvas, so no pyplot global state is touched and nothing needs a display.  The layout
is computed here (no constrained layout: it costs a second draw), and everything dense is one
collection, so K = 6000 costs about as much as K = 600.  :class:`Painter` draws in a separate,
pre-started process so that importing matplotlib overlaps the solve (``stlctl solve``).
"""

from __future__ import annotations

import atexit
import contextlib
import math
import os
import pickle
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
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
    from matplotlib.legend import Legend

DPI = 120  # PNG resolution: 900 px across a map figure
FORMATS = ("png", "pdf", "svg")
MAP_WIDTH = 5.75  # inches of map for a wide workspace
MAP_HEIGHT = 7.0  # inches of map for a tall one
MAX_CELLS = 1000  # corridor cells drawn at most (evenly spaced; more only saturate the band)
MAX_PAIR_RINGS = 40  # rings drawn per pair label; denser sets are thinned
MAX_TIME_STAMPS = 12  # "t = 12.3 s" labels per map at most
RASTER_ABOVE = 2000  # collections with more items are rasterised in PDF / SVG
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
_V_COLOUR, _W_COLOUR = "#1f77b4", "#d62728"
_LEGEND_FONT = 8


@dataclass(frozen=True)
class FigureOptions:
    """How figures are written: ``dpi`` of raster output, ``formats`` (each of
    :data:`FORMATS`), and whether a title names the mission."""

    dpi: int = DPI
    formats: tuple[str, ...] = ("png",)
    title: bool = True

    def __post_init__(self) -> None:
        bad = [f for f in self.formats if f not in FORMATS]
        if bad or not self.formats:
            raise StlctlError(
                f"figure format {', '.join(bad) or '(none)'}: expected a list of "
                f"{', '.join(FORMATS)} (for example png,pdf)"
            )
        if not 20 <= self.dpi <= 1200:
            raise StlctlError(f"figure dpi {self.dpi}: expected 20 .. 1200")


def parse_formats(text: str) -> tuple[str, ...]:
    """``"png,pdf"`` -> ``("png", "pdf")`` (case and spaces ignored, duplicates dropped);
    a :class:`StlctlError` names an unknown format."""
    out = tuple(dict.fromkeys(p.strip().lower().lstrip(".") for p in text.split(",") if p.strip()))
    FigureOptions(formats=out)  # validates
    return out


def ordinal(n: int) -> str:
    """English ordinal of a non-negative integer: 1st, 2nd, 3rd, 4th, 11th, 12th, 21st, 101st."""
    n = int(n)
    if n < 0:
        raise ValueError(f"ordinal of a negative number {n}")
    suffix = "th" if n % 100 in (11, 12, 13) else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"


# --------------------------------------------------------------------------- public API


def plot_plan(
    mission: Mission,
    waypoints: np.ndarray,
    pairs: Sequence[tuple[int, str]],
    cells: Sequence[BaseGeometry] | None,
    path: Path,
    *,
    dpi: int = DPI,
    title: bool = True,
) -> None:
    """Fig. 3a written to ``path`` (format from the suffix); see :func:`plan_figure`."""
    save(plan_figure(mission, waypoints, pairs, cells, title=title), path, dpi=dpi)


def plot_controls(
    mission: Mission,
    t: np.ndarray,
    controls: np.ndarray,
    path: Path,
    *,
    dpi: int = DPI,
    title: bool = True,
) -> None:
    """Fig. 3b written to ``path``; see :func:`controls_figure`."""
    save(controls_figure(mission, t, controls, title=title), path, dpi=dpi)


def plot_trajectory(
    mission: Mission,
    t: np.ndarray,
    states: np.ndarray,
    path: Path,
    *,
    pairs: Sequence[tuple[int, str]] = (),
    dpi: int = DPI,
    title: bool = True,
) -> None:
    """Fig. 3c written to ``path``; see :func:`trajectory_figure`."""
    save(trajectory_figure(mission, t, states, pairs=pairs, title=title), path, dpi=dpi)


def plot_robustness(
    mission: Mission,
    t: np.ndarray,
    states: np.ndarray,
    path: Path,
    *,
    dpi: int = DPI,
    title: bool = True,
) -> None:
    """The sub-tasks' robustness over time written to ``path``; see :func:`robustness_figure`."""
    save(robustness_figure(mission, t, states, title=title), path, dpi=dpi)


# --------------------------------------------------------------------------- figures


def plan_figure(
    mission: Mission,
    waypoints: np.ndarray,
    pairs: Sequence[tuple[int, str]],
    cells: Sequence[BaseGeometry] | None,
    *,
    title: bool = True,
) -> Figure:
    """Fig. 3a: workspace, obstacles, regions, Γ coloured by time, the pairs Υ and the corridor.

    ``waypoints``: ``(K+1, 3)`` rows ``[t, x, y]`` (eq. 21); ``pairs``: ``(k, label)`` with
    ``0 <= k <= K`` (Definition 3.4); ``cells``: the convex corridor cells ``S_k`` of (22c).
    """
    wp = _as_array(waypoints, "waypoints", cols=3)
    pairs = _check_pairs(pairs, len(wp) - 1, "waypoints")
    t, xy = wp[:, 0], wp[:, 1:3]
    fig, ax, cax = _map_figure()
    handles: list[Any] = _draw_map(
        ax, mission, avoid=_avoid_points(mission, xy), taken=_stamp_boxes(mission, xy, t, pairs)
    )

    if cells:
        handles.append(_draw_cells(ax, cells))

    sc = ax.scatter(
        xy[:, 0],
        xy[:, 1],
        c=t,
        cmap=CMAP,
        s=_dot_size(len(wp)),
        linewidths=0,
        zorder=5,
        label="global waypoints Γ",
        rasterized=len(wp) > RASTER_ABOVE,
    )
    handles.append(sc)
    handles.extend(_draw_pairs(ax, mission, xy, pairs))
    _draw_times(ax, mission, xy, t, pairs)
    handles.append(_draw_start(ax, mission, mission.robot.start))
    _colorbar(fig, cax, sc)
    _finish_map(fig, ax, cax, mission, handles, f"{mission.name}: plan" if title else None)
    return fig


def controls_figure(
    mission: Mission, t: np.ndarray, controls: np.ndarray, *, title: bool = True
) -> Figure:
    """Fig. 3b: ``v`` (m/s) and ``ω`` (rad/s) against time, zero-order hold as in eq. (23).

    ``t``: ``(K,)`` times of the inputs; ``controls``: ``(K, 2)`` rows ``[v, ω]``.  The bounds
    of the input set U (5c) are drawn dashed.
    """
    tt = _as_array(t, "t", cols=None)
    u = _as_array(controls, "controls", cols=2)
    if len(tt) != len(u):
        raise TrajectoryError(
            f"controls: t has {len(tt)} entries but controls has {len(u)} rows; they must match"
        )
    # Hold the last input for one period so that the last step is visible.
    t_edge = np.append(tt, tt[-1] + mission.tau) if len(tt) else tt
    W, H = 7.0, 4.2
    top = 0.4 if title else 0.15
    left, right, bottom, gap = 0.8, 1.45, 0.5, 0.12
    fig = _figure(W, H)
    h = (H - top - bottom - gap) / 2
    ax_v = fig.add_axes((left / W, (bottom + h + gap) / H, (W - left - right) / W, h / H))
    ax_w = fig.add_axes((left / W, bottom / H, (W - left - right) / W, h / H), sharex=ax_v)
    robot = mission.robot
    rows = (
        (ax_v, u[:, 0], robot.v, "v (m/s)", "v", _V_COLOUR),
        (ax_w, u[:, 1], robot.omega, "ω (rad/s)", "ω", _W_COLOUR),
    )
    for ax, vals, bounds, label, short, colour in rows:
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
            _proxy_line(f"{short} (input)", color=colour, linewidth=1.2),
            _proxy_line(f"{short} bounds (U)", color="0.35", linestyle="--", linewidth=0.9),
        ]
        ax.legend(
            handles=handles,
            loc="center left",
            bbox_to_anchor=(1.01, 0.5),
            frameon=False,
            fontsize=_LEGEND_FONT,
        )
    ax_v.tick_params(labelbottom=False)
    if len(t_edge):
        ax_w.set_xlim(float(t_edge[0]), float(max(t_edge[-1], t_edge[0] + 1e-9)))
    ax_w.set_xlabel("t (s)")
    if title:
        ax_v.set_title(f"{mission.name}: controls")
    return fig


def trajectory_figure(
    mission: Mission,
    t: np.ndarray,
    states: np.ndarray,
    *,
    pairs: Sequence[tuple[int, str]] = (),
    title: bool = True,
) -> Figure:
    """Fig. 3c: the position trajectory of (23) coloured by time, with start, end, headings
    and the pair steps with their times.

    ``t``: ``(K+1,)``; ``states``: ``(K+1, 3)`` rows ``[x, y, θ]``; ``pairs``: optional
    ``(k, label)`` steps to mark (Definition 3.4).
    """
    from matplotlib.collections import LineCollection

    tt, x = _trajectory_arrays(t, states)
    pairs = _check_pairs(pairs, len(x) - 1, "states")
    fig, ax, cax = _map_figure()
    xy = x[:, :2]
    handles: list[Any] = _draw_map(
        ax, mission, avoid=_avoid_points(mission, xy), taken=_stamp_boxes(mission, xy, tt, pairs)
    )

    if len(xy) >= 2:
        segs = np.stack([xy[:-1], xy[1:]], axis=1)
        lc = LineCollection(
            segs,
            cmap=CMAP,
            linewidths=2.0,
            zorder=5,
            capstyle="round",
            rasterized=len(segs) > RASTER_ABOVE,
        )
        lc.set_array(0.5 * (tt[:-1] + tt[1:]))
        lc.set_clim(float(tt[0]), float(max(tt[-1], tt[0] + 1e-9)))
        ax.add_collection(lc)
        _colorbar(fig, cax, lc)
        handles.append(_proxy_line("trajectory"))
        _draw_headings(ax, mission, x)
        handles.append(
            _proxy_line("heading θ", color="0.15", linewidth=1.0, marker=">", markersize=5)
        )
    else:
        cax.set_visible(False)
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
    _draw_times(ax, mission, xy, tt, pairs)
    _finish_map(fig, ax, cax, mission, handles, f"{mission.name}: trajectory" if title else None)
    return fig


def subtask_signals(
    mission: Mission, t: np.ndarray, states: np.ndarray
) -> list[tuple[str, np.ndarray]]:
    """``(sub-task, ρ(φ_i, x, t_k) for every k)`` of each top-level sub-task of eq. (4c), by the
    monitor of :mod:`stlctl.stl.robustness` at the mission's tau (as ``check`` judges them)."""
    from stlctl.check import top_level_subtasks
    from stlctl.stl.robustness import atom_signals_from_regions, robustness_signal

    tt, x = _trajectory_arrays(t, states)
    atom = atom_signals_from_regions(mission.regions, x[:, :2])
    return [
        (str(s), robustness_signal(s, atom, len(tt), mission.tau))
        for s in top_level_subtasks(mission.formula)
    ]


def robustness_figure(
    mission: Mission, t: np.ndarray, states: np.ndarray, *, title: bool = True
) -> Figure:
    """``ρ(φ_i, x, t)`` against t for each top-level sub-task φ_i (eq. 4c), with its value at
    t = 0 (what ``check`` reports) marked; ``±inf`` (a window past the end of the signal) is
    left out."""
    tt, _ = _trajectory_arrays(t, states)
    signals = subtask_signals(mission, tt, states)
    W, H = 7.0, 3.6
    fig = _figure(W, H)
    ax = fig.add_axes((0.1, 0.2, 0.8, 0.7))
    ax.axhline(0.0, color="0.3", linewidth=0.8, zorder=1)
    handles = []
    finite_all: list[np.ndarray] = []
    for i, (name, rho) in enumerate(signals):
        colour = (
            _PAIR_COLOURS[i % len(_PAIR_COLOURS)]
            if i >= len(_REGION_COLOURS)
            else (_REGION_COLOURS[i])
        )
        y = np.where(np.isfinite(rho), rho, np.nan)
        finite_all.append(rho[np.isfinite(rho)])
        (line,) = ax.plot(tt, y, color=colour, linewidth=1.3, zorder=3)
        r0 = float(rho[0])
        if np.isfinite(r0):
            ax.plot([tt[0]], [r0], marker="o", markersize=4.5, color=colour, zorder=4)
        line.set_label(f"{name}:  ρ(0) = {_fmt_rho(r0)}")
        handles.append(line)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("robustness ρ (m)")
    ax.grid(True, color="0.9", linewidth=0.6)
    ax.tick_params(direction="in", top=True, right=True)
    if len(tt) > 1:
        ax.set_xlim(float(tt[0]), float(tt[-1]))
    vals = np.concatenate(finite_all) if finite_all else np.zeros(0)
    if vals.size:
        lo, hi = min(float(vals.min()), 0.0), max(float(vals.max()), 0.0)
        pad = 0.06 * max(hi - lo, 1e-6)
        ax.set_ylim(lo - pad, hi + pad)
    left, right, bottom = 0.8, 0.25, 0.5
    top = 0.4 if title else 0.15
    leg, leg_w, leg_h = _fit_legend(fig, handles, W - 0.3, max_cols=2)
    W = max(W, leg_w + 0.3)  # a sub-task too long for the width widens the figure
    H = top + 2.6 + bottom + leg_h + 0.1
    fig.set_size_inches(W, H)
    ax.set_position((left / W, (bottom + leg_h + 0.1) / H, (W - left - right) / W, 2.6 / H))
    if leg is not None:
        leg.set_bbox_to_anchor((0.5, (leg_h + 0.08) / H), transform=fig.transFigure)
    if title:
        ax.set_title(f"{mission.name}: robustness of the sub-tasks")
    return fig


def _fmt_rho(r: float) -> str:
    return f"{r:+.3f}" if np.isfinite(r) else ("+inf" if r > 0 else "-inf")


# --------------------------------------------------------------------------- saving


def save(fig: Figure, path: Path | str, *, dpi: int = DPI, fmt: str | None = None) -> None:
    """Write ``fig`` to ``path`` as ``fmt`` (default: the suffix, else PNG); an unwritable
    path is a named error.  PDF and SVG carry no date, so equal inputs give equal files."""
    p = Path(path)
    fmt = (fmt or p.suffix.lstrip(".") or "png").lower()
    if fmt not in FORMATS:
        raise StlctlError(f"cannot write plot '{p}': format {fmt!r} is not one of png, pdf, svg")
    meta: dict[str, Any] = {
        "png": {"Software": "stlctl"},
        "pdf": {"Creator": "stlctl", "CreationDate": None},
        "svg": {"Creator": "stlctl", "Date": None},
    }[fmt]
    kw: dict[str, Any] = {"pil_kwargs": {"compress_level": 1}} if fmt == "png" else {}
    for ax in fig.axes:  # a fixed title height: skips a tight-bbox search on every draw
        ax.set_title(ax.get_title(), y=1.0)
    import matplotlib

    try:
        with matplotlib.rc_context({"svg.hashsalt": "stlctl"}):  # stable SVG ids
            fig.savefig(p, dpi=dpi, format=fmt, metadata=meta, **kw)
    except OSError as exc:
        raise StlctlError(f"cannot write plot '{p}': {exc.strerror or exc}") from None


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


def _trajectory_arrays(t: Any, states: Any) -> tuple[np.ndarray, np.ndarray]:
    tt = _as_array(t, "t", cols=None)
    x = _as_array(states, "states", cols=3)
    if len(tt) != len(x):
        raise TrajectoryError(
            f"trajectory: t has {len(tt)} entries but states has {len(x)} rows; they must match"
        )
    if len(x) == 0:
        raise TrajectoryError("trajectory: states is empty; need at least the start state")
    return tt, x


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


# --------------------------------------------------------------------------- layout


def _figure(width: float, height: float) -> Figure:
    """A figure on its own Agg canvas (no pyplot, no layout engine)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    return fig


def _map_figure() -> tuple[Figure, Axes, Axes]:
    """A figure with one equal-aspect map axes and a colourbar axes (placed by _finish_map)."""
    fig = _figure(7.5, 5.5)
    ax = fig.add_axes((0.1, 0.2, 0.7, 0.7))
    ax.set_aspect("equal", adjustable="box")
    cax = fig.add_axes((0.85, 0.2, 0.03, 0.7))
    return fig, ax, cax


def _fit_legend(
    fig: Figure, handles: list[Any], width: float, *, max_cols: int = 4
) -> tuple[Legend | None, float, float]:
    """A legend (upper centre, figure coordinates) with the most columns, up to ``max_cols``,
    whose measured width fits ``width`` inches; returns it with its width and height in
    inches (one column when nothing narrower fits: the caller widens the figure)."""
    if not handles:
        return None, 0.0, 0.0
    renderer = fig.canvas.get_renderer()
    for ncol in range(min(max_cols, len(handles)), 0, -1):
        leg = fig.legend(
            handles=handles,
            loc="upper center",
            ncol=ncol,
            frameon=False,
            fontsize=_LEGEND_FONT,
            handletextpad=0.5,
            columnspacing=1.4,
            borderaxespad=0.0,
        )
        box = leg.get_window_extent(renderer)
        w, h = box.width / fig.dpi, box.height / fig.dpi
        if w <= width or ncol == 1:
            return leg, w, h
        leg.remove()
    raise AssertionError("unreachable")  # pragma: no cover


def _tick_chars(lo: float, hi: float) -> int:
    """Characters of the longest tick label between ``lo`` and ``hi`` (a layout estimate)."""
    span = max(hi - lo, 1e-9)
    decimals = max(0, -math.floor(math.log10(span / 5.0))) if span < 5 else 0
    return max(len(f"{v:.{decimals}f}") for v in (lo, hi, (lo + hi) / 2))


def _finish_map(
    fig: Figure,
    ax: Axes,
    cax: Axes,
    mission: Mission,
    handles: list[Any],
    title: str | None,
) -> None:
    """Limits to the workspace, labels, title; size the figure to the map's aspect ratio plus
    tick labels, colourbar and the measured legend below, so that nothing is clipped."""
    xmin, ymin, xmax, ymax = mission.workspace.geom.bounds
    pad = 0.02 * _extent(mission)
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if title:
        ax.set_title(title)
    ax.tick_params(direction="in", top=True, right=True)
    map_w, map_h = _map_inches(mission)
    # inches around the map: y tick labels + label, colourbar + its labels, title, x labels
    left = 0.42 + 0.085 * _tick_chars(ymin - pad, ymax + pad)
    cb_gap, cb_w = 0.12, 0.13
    right = cb_gap + cb_w + 0.45 + 0.085 * 4 if cax.get_visible() else 0.25
    top = 0.38 if title else 0.14
    below = 0.5
    body = left + map_w + right
    width = max(body, 6.0)
    leg, leg_w, leg_h = _fit_legend(fig, handles, width - 0.2)
    width = max(width, leg_w + 0.2)
    height = top + map_h + below + (leg_h + 0.12 if leg is not None else 0.0)
    fig.set_size_inches(width, height)
    x0 = (width - body) / 2 + left
    y0 = height - top - map_h
    ax.set_position((x0 / width, y0 / height, map_w / width, map_h / height))
    cax.set_position(
        (
            (x0 + map_w + cb_gap) / width,
            (y0 + 0.075 * map_h) / height,
            cb_w / width,
            0.85 * map_h / height,
        )
    )
    if leg is not None:
        leg.set_bbox_to_anchor((0.5, (y0 - below) / height), transform=fig.transFigure)


def _colorbar(fig: Figure, cax: Axes, mappable: Any) -> None:
    cb = fig.colorbar(mappable, cax=cax)
    cb.set_label("t (s)")
    cax.tick_params(direction="in")


# --------------------------------------------------------------------------- drawing helpers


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


def _avoid_points(mission: Mission, xy: np.ndarray) -> np.ndarray:
    """Points a region label should keep away from: the path and the start."""
    start = np.asarray(mission.robot.start[:2], dtype=float)[None, :]
    return np.vstack([xy.reshape(-1, 2), start])


def label_position(
    shape: Shape,
    avoid: np.ndarray,
    taken: Sequence[tuple[float, float, float, float]] = (),
    size: tuple[float, float] = (0.0, 0.0),
    within: tuple[float, float, float, float] | None = None,
) -> tuple[float, float]:
    """Where to centre a region's name of ``size`` (width, height in data units).

    Inside the region when the name fits (a grid of points inset by half the name's size),
    else just outside it (above, below, left, right); of those, the place whose box is
    farthest from the ``avoid`` points (the path, the start, the time stamps) and from the
    boxes ``(x, y, w, h)`` already ``taken``.  Distance is measured in half-sizes of the box,
    so "far" means "not under the text"; a box leaving the bounds ``within`` (the map) counts
    as close.
    """
    import shapely

    geom = shape.geom
    xmin, ymin, xmax, ymax = geom.bounds
    w, h = max(size[0], 1e-9), max(size[1], 1e-9)
    cand = np.zeros((0, 2))
    if xmax - xmin > w * 1.1 and ymax - ymin > h * 1.1:
        gx, gy = np.meshgrid(
            np.linspace(xmin + 0.55 * w, xmax - 0.55 * w, 7),
            np.linspace(ymin + 0.55 * h, ymax - 0.55 * h, 7),
        )
        grid = np.c_[gx.ravel(), gy.ravel()]
        inner = geom.buffer(-0.5 * min(w, h))
        if not inner.is_empty:
            cand = grid[shapely.contains_xy(inner, grid[:, 0], grid[:, 1])]
    if len(cand) == 0:  # does not fit: beside the region
        cx, cy = 0.5 * (xmin + xmax), 0.5 * (ymin + ymax)
        gap = 0.15 * h
        cand = np.array(
            [
                [cx, ymax + 0.5 * h + gap],
                [cx, ymin - 0.5 * h - gap],
                [xmax + 0.5 * w + gap, cy],
                [xmin - 0.5 * w - gap, cy],
            ]
        )
    if within is not None:  # slide boxes that stick out of the map back onto it
        bx0, by0, bx1, by1 = within
        if bx1 - bx0 > w:
            cand[:, 0] = np.clip(cand[:, 0], bx0 + 0.5 * w, bx1 - 0.5 * w)
        if by1 - by0 > h:
            cand[:, 1] = np.clip(cand[:, 1], by0 + 0.5 * h, by1 - 0.5 * h)
    pts = avoid.reshape(-1, 2)
    score = np.full(len(cand), np.inf)
    if len(pts):
        dx = np.abs(cand[:, None, 0] - pts[None, :, 0]) / (0.5 * w)
        dy = np.abs(cand[:, None, 1] - pts[None, :, 1]) / (0.5 * h)
        score = np.maximum(dx, dy).min(axis=1)
    for ox, oy, ow, oh in taken:
        dx = np.abs(cand[:, 0] - ox) / (0.5 * (w + ow))
        dy = np.abs(cand[:, 1] - oy) / (0.5 * (h + oh))
        score = np.minimum(score, np.maximum(dx, dy))
    score = np.minimum(score, 3.0)
    if within is not None:
        bx0, by0, bx1, by1 = within
        out = (
            (cand[:, 0] - 0.5 * w < bx0)
            | (cand[:, 0] + 0.5 * w > bx1)
            | (cand[:, 1] - 0.5 * h < by0)
            | (cand[:, 1] + 0.5 * h > by1)
        )
        score = np.where(out, np.minimum(score, 0.5), score)
    best = int(np.argmax(score - 1e-3 * np.arange(len(cand))))
    return float(cand[best, 0]), float(cand[best, 1])


def _map_inches(mission: Mission) -> tuple[float, float]:
    """Width and height in inches of the map axes (the workspace's aspect ratio)."""
    xmin, ymin, xmax, ymax = mission.workspace.geom.bounds
    pad = 0.02 * _extent(mission)
    w = max(xmax - xmin + 2 * pad, 1e-9)
    h = max(ymax - ymin + 2 * pad, 1e-9)
    map_w, map_h = MAP_WIDTH, MAP_WIDTH * h / w
    if map_h > MAP_HEIGHT:
        map_w, map_h = MAP_HEIGHT * w / h, MAP_HEIGHT
    return map_w, map_h


def _text_size(mission: Mission, text: str, fontsize: float) -> tuple[float, float]:
    """Approximate width and height in data units of ``text`` on the map (bold DejaVu Sans
    is about 0.68 em a character)."""
    xmin, _, xmax, _ = mission.workspace.geom.bounds
    per_inch = (xmax - xmin + 0.04 * _extent(mission)) / _map_inches(mission)[0]
    em = fontsize / 72.0 * per_inch
    return (0.68 * len(text) + 0.4) * em, 1.5 * em


def _draw_map(
    ax: Axes,
    mission: Mission,
    *,
    avoid: np.ndarray | None = None,
    taken: Sequence[tuple[float, float, float, float]] = (),
) -> list[Any]:
    """Workspace outline, obstacles (and grown outlines), labelled regions; legend handles.

    Region names sit where the path and the start are not (:func:`label_position`), drawn
    under the path, so they never hide it.
    """
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Patch

    handles: list[Any] = []
    ws = _shape_patch(mission.workspace, facecolor="none", edgecolor="black", linewidth=1.3)
    if ws is not None:
        ax.add_patch(ws)

    colours = _region_colours(mission)
    avoid = np.zeros((0, 2)) if avoid is None else avoid
    taken = list(taken)
    for name, shape in mission.regions.items():
        colour = colours[name]
        fill = _shape_patch(shape, facecolor=colour, edgecolor=colour, alpha=0.22, zorder=1)
        edge = _shape_patch(shape, facecolor="none", edgecolor=colour, linewidth=1.1, zorder=2)
        for p in (fill, edge):
            if p is not None:
                ax.add_patch(p)
        fontsize = 10.0
        size = _text_size(mission, name, fontsize)
        room = 0.9 * (mission.workspace.geom.bounds[2] - mission.workspace.geom.bounds[0])
        if size[0] > room:  # a name wider than the map: smaller type
            fontsize = max(4.0, fontsize * room / size[0])
            size = _text_size(mission, name, fontsize)
        lx, ly = label_position(shape, avoid, taken, size, mission.workspace.geom.bounds)
        taken.append((lx, ly, *size))
        ax.text(
            lx,
            ly,
            name,
            ha="center",
            va="center",
            fontsize=fontsize,
            fontweight="bold",
            color=colour,
            zorder=4.5,
            clip_on=True,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.6},
        )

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


def _runs(ks: np.ndarray) -> list[tuple[int, int]]:
    """Maximal runs of consecutive integers in sorted ``ks`` as ``(first, last)``."""
    if len(ks) == 0:
        return []
    breaks = np.flatnonzero(np.diff(ks) != 1)
    starts = np.r_[0, breaks + 1]
    ends = np.r_[breaks, len(ks) - 1]
    return [(int(ks[a]), int(ks[b])) for a, b in zip(starts, ends, strict=True)]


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


def time_stamps(
    xy: np.ndarray,
    t: np.ndarray,
    pairs: Sequence[tuple[int, str]],
    min_distance: float,
    limit: int = MAX_TIME_STAMPS,
) -> list[int]:
    """The pair steps that get a ``t = ...`` label, in time order.

    Candidates are the single steps of a label and the first and last step of each run of
    consecutive steps (a ``G`` window), never step 0 (the start marks it); single steps come
    first.  A candidate is kept only if it is at least ``min_distance`` from every stamp
    already kept, so they do not pile up; at most ``limit``.
    """
    by_label: dict[str, list[int]] = {}
    for k, label in pairs:
        by_label.setdefault(label, []).append(int(k))
    single: set[int] = set()
    ends: set[int] = set()
    for ks in by_label.values():
        for a, b in _runs(np.unique(np.asarray(ks, dtype=int))):
            (single if b - a < 3 else ends).update((a, b))
    ends -= single
    kept: list[int] = []
    for group in (single, ends):
        for k in sorted(group, key=lambda k: (t[k], k)):
            if len(kept) >= limit:
                break
            if k == 0:
                continue
            if all(np.hypot(*(xy[k] - xy[j])) >= min_distance for j in kept):
                kept.append(k)
    return sorted(kept, key=lambda k: (t[k], k))


def _stamp_offset(xy: np.ndarray, k: int) -> np.ndarray:
    """Unit vector from ``xy[k]`` to its time stamp: the path's left normal there."""
    a, b = xy[max(k - 1, 0)], xy[min(k + 1, len(xy) - 1)]
    d = b - a
    norm = float(np.hypot(*d))
    return np.array([-d[1], d[0]]) / norm if norm > 1e-12 else np.array([0.0, 1.0])


def _stamp_align(n: np.ndarray) -> tuple[str, str]:
    """Horizontal and vertical alignment of a time stamp offset along ``n``."""
    ha = "left" if n[0] > 0.38 else ("right" if n[0] < -0.38 else "center")
    va = "bottom" if n[1] > 0.38 else ("top" if n[1] < -0.38 else "center")
    return ha, va


def _stamp_boxes(
    mission: Mission, xy: np.ndarray, t: np.ndarray, pairs: Sequence[tuple[int, str]]
) -> list[tuple[float, float, float, float]]:
    """The boxes ``(x, y, w, h)`` the time stamps' text will cover, in data units."""
    if not pairs or len(xy) == 0:
        return []
    per_point = _text_size(mission, "", 1.0)[1] / 1.5  # data units per typographic point
    out = []
    for k in time_stamps(xy, t, pairs, 0.07 * _extent(mission)):
        n = _stamp_offset(xy, k)
        w, h = _text_size(mission, f"t = {t[k]:.1f} s", 7)
        ax_, ay = xy[k] + 7 * per_point * n
        ha, va = _stamp_align(n)
        cx = ax_ + {"left": 0.5, "right": -0.5, "center": 0.0}[ha] * w
        cy = ay + {"bottom": 0.5, "top": -0.5, "center": 0.0}[va] * h
        out.append((float(cx), float(cy), w, h))
    return out


def _draw_times(
    ax: Axes, mission: Mission, xy: np.ndarray, t: np.ndarray, pairs: Sequence[tuple[int, str]]
) -> None:
    """``t = 12.3 s`` beside the pair steps of :func:`time_stamps`, on the path's left."""
    if not pairs or len(xy) == 0:
        return
    for k in time_stamps(xy, t, pairs, 0.07 * _extent(mission)):
        n = _stamp_offset(xy, k)
        ax.annotate(
            f"t = {t[k]:.1f} s",
            xy=(float(xy[k, 0]), float(xy[k, 1])),
            xytext=(7 * n[0], 7 * n[1]),
            textcoords="offset points",
            ha=_stamp_align(n)[0],
            va=_stamp_align(n)[1],
            fontsize=7,
            color="0.1",
            zorder=8,
            bbox={"boxstyle": "round,pad=0.12", "fc": "white", "ec": "none", "alpha": 0.75},
        )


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


# --------------------------------------------------------------------------- figure jobs

BUILDERS: dict[str, Callable[..., Figure]] = {
    "plan": plan_figure,
    "controls": controls_figure,
    "trajectory": trajectory_figure,
    "robustness": robustness_figure,
}
"""Figure stem -> the function that draws it (the stem names the file: ``plan.png``)."""


@dataclass(frozen=True)
class FigureJob:
    """One figure to draw: ``BUILDERS[stem](*args, **kwargs, title=...)`` (picklable)."""

    stem: str
    args: tuple[Any, ...]
    kwargs: dict[str, Any]

    def figure(self, options: FigureOptions) -> Figure:
        return BUILDERS[self.stem](*self.args, **self.kwargs, title=options.title)


def render(job: FigureJob, folder: Path, options: FigureOptions) -> list[Path]:
    """Draw ``job`` once and write it in every format of ``options`` into ``folder``."""
    fig = job.figure(options)
    out = []
    for fmt in options.formats:
        path = Path(folder) / f"{job.stem}.{fmt}"
        save(fig, path, dpi=options.dpi, fmt=fmt)
        out.append(path)
    return out


_WORKER_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
WORKER_TIMEOUT = 300.0  # seconds a drawing process may take before it is killed


class Painter:
    """A drawing process started before the solve, so that starting Python and importing
    matplotlib (~0.4 s) overlap the solve; :meth:`submit` hands it the figures, which it draws
    (split over two forked processes where ``os.fork`` exists) into a private folder, and
    :meth:`fetch` moves a finished file into place.

    Every failure of the process (it did not start, died, timed out, or a figure raised)
    makes :meth:`fetch` return False, and the caller draws that figure itself, so the files
    written never depend on the process.  Use as a context manager: leaving it kills the
    process if it still runs and removes the private folder.
    """

    def __init__(self, proc: subprocess.Popen[bytes] | None) -> None:
        self._proc = proc
        self._folder: Path | None = None
        self._done: dict[str, str | None] | None = None
        self._submitted = False

    @classmethod
    def start_early(cls) -> None:
        """Start the process now, for a later :meth:`take` (the console script calls this
        before the command line loads, when it is a ``solve`` with figures); stopped at exit
        if nobody takes it."""
        global _EARLY
        if _EARLY is None:
            _EARLY = cls.start()
            atexit.register(_close_early)

    @classmethod
    def take(cls) -> Painter:
        """The process :meth:`start_early` started, else a new one."""
        global _EARLY
        early, _EARLY = _EARLY, None
        return early if early is not None else cls.start()

    @classmethod
    def start(cls) -> Painter:
        """Start the drawing process (a :class:`Painter` that draws nothing if it cannot)."""
        root = str(Path(__file__).resolve().parent.parent)
        code = f"import sys; sys.path.insert(0, {root!r}); from stlctl.plot import _serve; _serve()"
        if not sys.executable:
            return cls(None)
        try:
            proc = subprocess.Popen(
                [sys.executable, "-c", code],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                env={**os.environ, **_WORKER_ENV},
            )
        except OSError:
            return cls(None)
        return cls(proc)

    def __enter__(self) -> Painter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def alive(self) -> bool:
        return self._proc is not None and self._done is None

    def submit(self, jobs: Iterable[FigureJob], options: FigureOptions) -> None:
        """Send the figures to draw (once); later calls and a dead process are ignored."""
        if self._proc is None or self._submitted:
            return
        self._submitted = True
        self._folder = Path(tempfile.mkdtemp(prefix="stlctl-figures-"))
        payload = pickle.dumps((str(self._folder), list(jobs), options), protocol=5)
        try:
            assert self._proc.stdin is not None
            self._proc.stdin.write(payload)
            self._proc.stdin.close()
            self._proc.stdin = None  # communicate() must not flush it again
        except (OSError, ValueError):
            self._fail()

    def fetch(self, name: str, path: Path) -> bool:
        """Move the drawn file ``name`` (``plan.png``) to ``path``; False when the process
        did not draw it (the caller then draws it)."""
        if self._proc is None or not self._submitted or self._folder is None:
            return False
        if self._done is None:
            try:
                out, _ = self._proc.communicate(timeout=WORKER_TIMEOUT)
                done = pickle.loads(out) if out else None
            except (subprocess.TimeoutExpired, pickle.UnpicklingError, EOFError, ValueError):
                done = None
            if not isinstance(done, dict) or self._proc.returncode != 0:
                self._fail()
                return False
            self._done = done
        stem = name.rsplit(".", 1)[0]
        src = self._folder / name
        if stem not in self._done or self._done[stem] is not None or not src.is_file():
            return False
        shutil.move(str(src), str(path))
        return True

    def _fail(self) -> None:
        self._done = {}
        self._kill()

    def _kill(self) -> None:
        proc = self._proc
        if proc is None:
            return
        if proc.poll() is None:
            proc.kill()
        for stream in (proc.stdin, proc.stdout):
            if stream is not None:
                with contextlib.suppress(OSError):
                    stream.close()
        proc.wait()

    def close(self) -> None:
        """Stop the process (if it still runs) and remove the private folder."""
        self._kill()
        self._proc = None
        if self._folder is not None:
            shutil.rmtree(self._folder, ignore_errors=True)
            self._folder = None


_EARLY: Painter | None = None


def _close_early() -> None:
    global _EARLY
    if _EARLY is not None:
        _EARLY.close()
        _EARLY = None


def _warm_up() -> None:
    """Import what drawing needs and load the font before the work arrives (no drawing: in
    a whole ``solve`` the work usually arrives first, so anything more would be waited for)."""
    import matplotlib.backends.backend_agg
    import matplotlib.collections
    import matplotlib.colorbar
    import matplotlib.figure
    import matplotlib.legend
    import matplotlib.patches
    import matplotlib.quiver  # noqa: F401
    from matplotlib.font_manager import FontProperties, findfont, get_font

    get_font(findfont(FontProperties()))


_WEIGHT = {"plan": 2.0, "trajectory": 2.0}  # map figures cost about twice the others


def _split(jobs: list[FigureJob]) -> tuple[list[FigureJob], list[FigureJob]]:
    """Two groups of about equal drawing cost (greedy, heaviest first)."""
    a: list[FigureJob] = []
    b: list[FigureJob] = []
    wa = wb = 0.0
    for job in sorted(jobs, key=lambda j: -_WEIGHT.get(j.stem, 1.0)):
        w = _WEIGHT.get(job.stem, 1.0)
        if wa <= wb:
            a.append(job)
            wa += w
        else:
            b.append(job)
            wb += w
    return a, b


def _draw_jobs(jobs: list[FigureJob], folder: Path, options: FigureOptions) -> dict[str, Any]:
    done: dict[str, Any] = {}
    for job in jobs:
        try:
            render(job, folder, options)
            done[job.stem] = None
        except Exception as exc:  # reported; the parent draws this one itself
            done[job.stem] = f"{type(exc).__name__}: {exc}"
    return done


def _serve() -> None:
    """The drawing process of :class:`Painter`: warm up, read one pickled
    ``(folder, jobs, options)`` from stdin, draw, print the pickled outcome per figure."""
    try:
        _warm_up()
        data = sys.stdin.buffer.read()
        if not data:
            return
        folder_s, jobs, options = pickle.loads(data)
        folder = Path(folder_s)
        mine, theirs = jobs, []
        pid = -1
        if hasattr(os, "fork") and len(jobs) > 1:
            mine, theirs = _split(jobs)
            r, w = os.pipe()
            pid = os.fork()
            if pid == 0:  # the second drawer: its outcome goes back through the pipe
                os.close(r)
                code = 0
                try:
                    with os.fdopen(w, "wb") as fh:
                        pickle.dump(_draw_jobs(theirs, folder, options), fh)
                except BaseException:
                    code = 1
                os._exit(code)
            os.close(w)
        done = _draw_jobs(mine, folder, options)
        if pid > 0:
            with os.fdopen(r, "rb") as fh:
                raw = fh.read()
            os.waitpid(pid, 0)
            try:
                done.update(pickle.loads(raw))
            except (pickle.UnpicklingError, EOFError):
                done.update({j.stem: "the second drawing process failed" for j in theirs})
        sys.stdout.buffer.write(pickle.dumps(done))
        sys.stdout.buffer.flush()
    except KeyboardInterrupt:
        os._exit(130)


__all__ = [
    "BUILDERS",
    "DPI",
    "FORMATS",
    "FigureJob",
    "FigureOptions",
    "Painter",
    "controls_figure",
    "label_position",
    "ordinal",
    "parse_formats",
    "plan_figure",
    "plot_controls",
    "plot_plan",
    "plot_robustness",
    "plot_trajectory",
    "render",
    "robustness_figure",
    "save",
    "subtask_signals",
    "time_stamps",
    "trajectory_figure",
]
