"""Team figures (docs/design.md "Teams"): every robot in its own colour, start headings shown.

``plan.png`` (planned waypoints), ``trajectory.png`` (refined paths with time ticks coloured
by time, so one sees who passed where first; the robot's disc at the start and the end),
``controls.png`` (each control of every robot, overlaid, with the bounds of U dashed) and
``robustness.png`` (ρ(φ_i, t) of each top-level sub-task of the team formula, eq. 4c, in the
colour of the robot it names, and the closest pair's clearance beyond the required distance
over time).  Regions take muted colours and dashed outlines of their own, apart from the
robots' colours.  A legend goes below the map, in columns, so 32 robots still read.  The
map is drawn by :mod:`stlctl.plot`'s own helpers, so it looks as for one robot.
Matplotlib is imported lazily (at the edge).
"""

from __future__ import annotations

import colorsys
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from stlctl.team.mission import TeamMission

COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
           "#e377c2", "#bcbd22", "#17becf", "#7f7f7f")  # fmt: skip
"""Robot colours (tab10) for up to ten robots; more get evenly spaced hues (:func:`colour`)."""

REGION_COLOURS = ("#8a8a5c", "#7d8b99", "#a08276", "#6e8f83", "#93879e", "#a8945e", "#7a7a7a")
"""Muted region colours for team figures (low saturation: apart from the robots')."""

TIME_CMAP = "viridis"
LEGEND_COLS = 8
LABEL_ROBOTS = 4
"""Up to this many robots, each time tick on a path is labelled with its time."""
LABEL_GAP = 0.35


def colour(team: TeamMission, robot: str) -> str:
    """The robot's colour: tab10 for up to ten robots, else a hue of its own (alternating
    light and dark, so neighbours in the team order differ)."""
    i, n = team.names.index(robot), len(team.names)
    if n <= len(COLOURS):
        return COLOURS[i]
    h = (i * 0.618033988749895) % 1.0
    r, g, b = colorsys.hsv_to_rgb(h, 0.85, 0.95 if i % 2 else 0.62)
    return f"#{round(r * 255):02x}{round(g * 255):02x}{round(b * 255):02x}"


def region_colours(team: TeamMission) -> dict[str, str]:
    return {name: REGION_COLOURS[i % len(REGION_COLOURS)] for i, name in enumerate(team.regions)}


def _aspect(team: TeamMission) -> float:
    xmin, ymin, xmax, ymax = team.workspace.geom.bounds
    return min(1.4, max(0.4, (ymax - ymin) / max(xmax - xmin, 1e-9)))


def _legend_rows(n: int) -> int:
    return math.ceil(n / LEGEND_COLS)


def _map(
    team: TeamMission,
    title: str | None,
    avoid: np.ndarray,
    *,
    colourbar: bool = False,
    extra_rows: int = 0,
) -> tuple[Any, Any, Any]:
    """Figure, map axes and (with ``colourbar``) a colourbar axes on its right; room below
    the map for the robots' legend (and ``extra_rows`` more legend lines)."""
    from stlctl import plot

    W = 7.5
    map_w = 5.9 if colourbar else 6.4
    map_h = map_w * _aspect(team)
    legend_h = 0.22 * (_legend_rows(len(team.names)) + extra_rows) + 0.15
    top, bottom = (0.45 if title else 0.15), 0.55 + legend_h
    H = top + map_h + bottom
    fig = plot.new_figure(W, H)
    ax = fig.add_axes((0.75 / W, bottom / H, map_w / W, map_h / H))
    ax.set_aspect("equal", adjustable="box")
    first = team.robot_mission(team.names[0])  # the shared map, as one robot's mission
    size = 10.0 if len(team.regions) <= 10 else 7.0  # many goals: smaller names
    plot.draw_map(ax, first, avoid=avoid, colours=region_colours(team), edge_style="--",
                  fontsize=size)  # fmt: skip
    plot.frame_map(ax, first, title)
    cax = None
    if colourbar:
        cax = fig.add_axes(((0.75 + map_w + 0.15) / W, bottom / H, 0.14 / W, map_h / H))
    return fig, ax, cax


def _legend(fig: Any, ax: Any, team: TeamMission, handles: list[Any]) -> None:
    """The robots' legend below the map, up to :data:`LEGEND_COLS` columns."""
    if not handles:
        return
    fig.legend(handles=handles, loc="lower center", ncol=min(LEGEND_COLS, len(handles)),
               frameon=False, fontsize=7.5 if len(handles) > 10 else 8.5, handlelength=1.6,
               columnspacing=1.2, bbox_to_anchor=(0.5, 0.01))  # fmt: skip


def _robot_handles(team: TeamMission) -> list[Any]:
    from matplotlib.lines import Line2D

    return [Line2D([], [], color=colour(team, r), linewidth=2.0, label=r) for r in team.names]


def _starts(ax: Any, team: TeamMission) -> None:
    from matplotlib.patches import Circle

    many = len(team.names) > 10
    for r, rb in team.robots.items():
        x, y, th = rb.dynamics.planner_start  # any robot model's (x, y, heading)
        c = colour(team, r)
        ax.add_patch(Circle((x, y), rb.radius, facecolor="none", edgecolor=c, linewidth=1.2))
        L = max(2.5 * rb.radius, 0.3)
        ax.annotate("", xy=(x + L * math.cos(th), y + L * math.sin(th)), xytext=(x, y),
                    arrowprops={"arrowstyle": "->", "color": c,
                                "linewidth": 1.0 if many else 1.5})  # fmt: skip
        if many:  # more robots than colours one can tell apart: each named at its start
            ax.annotate(r, (x, y), xytext=(-3, -3), textcoords="offset points", ha="right",
                        va="top", fontsize=6, color=c, zorder=7)  # fmt: skip


def _stack(paths: Mapping[str, np.ndarray]) -> np.ndarray:
    arrs = [np.asarray(p, dtype=float)[:, :2] for p in paths.values() if len(p)]
    return np.vstack(arrs) if arrs else np.zeros((0, 2))


def plan_figure(team: TeamMission, plans: Mapping[str, np.ndarray], *, title: bool = True) -> Any:
    """Planned waypoints (eq. 21) of every robot."""
    fig, ax, _ = _map(team, f"{team.name}: plans" if title else None, _stack(plans))
    for r, xy in plans.items():
        xy = np.asarray(xy)
        ax.plot(xy[:, 0], xy[:, 1], ".", markersize=2, color=colour(team, r), zorder=5)
    _starts(ax, team)
    _legend(fig, ax, team, _robot_handles(team))
    return fig


def tick_step(T: float, target: int = 16) -> float:
    """A round time step (1, 2 or 5 times a power of ten) giving about ``target`` ticks
    over ``T`` seconds."""
    if T <= 0:
        return 1.0
    raw = T / target
    p = 10.0 ** math.floor(math.log10(raw))
    return next(m * p for m in (1.0, 2.0, 5.0, 10.0) if m * p >= raw - 1e-12)


def time_ticks(n: int, tau: float, T: float) -> np.ndarray:
    """The sample indices ``0 < k < n`` at multiples of :func:`tick_step` of ``T``."""
    dt = tick_step(T)
    ks = np.round(np.arange(dt, T + 1e-9, dt) / tau).astype(int)
    return ks[(ks > 0) & (ks < n)]


def _tick_labels(ax: Any, xy: np.ndarray, ks: np.ndarray, tau: float, c: str) -> None:
    """The time of each tick dot next to it (``12 s``), skipped within :data:`LABEL_GAP` m of
    one of the robot's labels already placed (a robot waiting, or coming back)."""
    placed: list[np.ndarray] = []
    for k in ks:
        if any(float(np.hypot(*(xy[k] - p))) < LABEL_GAP for p in placed):
            continue
        placed.append(xy[k])
        ax.annotate(f"{k * tau:g}", (xy[k, 0], xy[k, 1]), xytext=(3, 3), textcoords="offset points",
                    fontsize=6.5, color=c, zorder=7)  # fmt: skip


def trajectory_figure(
    team: TeamMission,
    states: Mapping[str, np.ndarray],
    *,
    title: bool = True,
    extra_rows: int = 0,
    tau: float | None = None,
) -> Any:
    """Refined paths of every robot, with dots every :func:`tick_step` seconds coloured by
    time (the colourbar; who passed where first), its disc at the end; ``extra_rows``
    legend lines left free below the robots' (:func:`check_figure`); ``tau`` the sample
    period (default the mission's)."""
    from matplotlib.colors import Normalize
    from matplotlib.patches import Circle

    dt = team.tau if tau is None else tau
    n = max((len(s) for s in states.values()), default=1)
    T = (n - 1) * dt
    fig, ax, cax = _map(
        team,
        f"{team.name}: trajectories" if title else None,
        _stack(states),
        colourbar=True,
        extra_rows=extra_rows,
    )
    many = len(team.names) > 10
    norm = Normalize(0.0, max(T, 1e-9))
    scat = None
    for r, s in states.items():
        s = np.asarray(s)
        c = colour(team, r)
        ax.plot(s[:, 0], s[:, 1], "-", linewidth=0.8 if many else 1.6, color=c, zorder=5,
                alpha=0.85 if many else 1.0)  # fmt: skip
        ks = time_ticks(len(s), dt, T)
        if len(team.names) <= LABEL_ROBOTS:
            _tick_labels(ax, s[:, :2], ks, dt, c)
        scat = ax.scatter(s[ks, 0], s[ks, 1], c=ks * dt, cmap=TIME_CMAP, norm=norm,
                          s=7 if many else 16, edgecolors="none" if many else c,
                          linewidths=0.9, zorder=6)  # fmt: skip
        rad = team.robots[r].radius
        ax.add_patch(Circle((s[-1, 0], s[-1, 1]), rad, facecolor=c, alpha=0.35, edgecolor=c,
                            zorder=4))  # fmt: skip
    _starts(ax, team)
    if scat is not None and cax is not None:
        bar = fig.colorbar(scat, cax=cax)
        bar.set_label(f"t (s), a dot every {tick_step(T):g} s")
    _legend(fig, ax, team, _robot_handles(team))
    return fig


_BAD = "#d62728"
_FAIL = "#9400d3"


def check_figure(
    team: TeamMission,
    t: np.ndarray,
    states: Mapping[str, np.ndarray],
    *,
    collisions: Mapping[str, Any] | None = None,
    pairs: Any = (),
    failures: Any = (),
) -> Any:
    """``stlctl check --plot`` of a team run: :func:`trajectory_figure` with what went wrong
    marked, as :func:`stlctl.plot.marks.check_figure` does for one robot: each robot's
    ``collisions`` (``{segment, t, obstacle}``: the segments in thick red, the first of each
    run crossed and stamped), each pair too close (``Approach``: both robots at that time,
    joined in red and stamped) and, for each violated sub-task ``(spec, fails at)``, a
    numbered diamond on every robot it names at that time (``failures``: ``(spec, fails at,
    robots)``)."""
    from matplotlib.lines import Line2D

    from stlctl.plot.marks import _runs, failure_label

    tt = np.asarray(t, dtype=float)
    xy = {r: np.asarray(s, dtype=float)[:, :2] for r, s in states.items()}
    bad_pairs = [p for p in pairs if not p.ok]
    hit = {r: list(cs) for r, cs in (collisions or {}).items() if cs}
    rows = len(failures) + (1 if hit else 0) + (1 if bad_pairs else 0)
    dt = float(tt[1] - tt[0]) if len(tt) > 1 else team.tau
    fig = trajectory_figure(team, states, extra_rows=rows, tau=dt)
    if not rows:
        return fig
    ax = fig.axes[0]
    marks: list[Any] = []

    def at(r: str, when: float) -> np.ndarray:
        return np.array([np.interp(when, tt, xy[r][:, 0]), np.interp(when, tt, xy[r][:, 1])])

    for r, cs in hit.items():
        p = xy[r]
        for n, run in enumerate(_runs([int(c["segment"]) for c in cs])):
            pts = np.vstack([p[run[0]], *(p[min(k + 1, len(p) - 1)] for k in run)])
            ax.plot(pts[:, 0], pts[:, 1], color=_BAD, linewidth=4.0, alpha=0.8, zorder=11)
            ax.plot(*p[run[0]], marker="X", markersize=9, color=_BAD, mec="white", zorder=12)
            if n < 6:
                ax.annotate(f"{r} {tt[run[0]]:g} s", p[run[0]], xytext=(6, 6),
                            textcoords="offset points", fontsize=7, color=_BAD,
                            zorder=13)  # fmt: skip
    if hit:
        label = f"collision ({', '.join(hit)}), first time stamped"
        marks.append(Line2D([], [], color=_BAD, linewidth=3.0, marker="X", markersize=8,
                            mec="white", label=label))  # fmt: skip
    for p in bad_pairs:
        a, b = at(p.a, p.t), at(p.b, p.t)
        ax.plot([a[0], b[0]], [a[1], b[1]], color=_BAD, linewidth=2.0, linestyle=":", zorder=12)
        for q in (a, b):
            ax.plot(*q, marker="o", markersize=7, color=_BAD, mec="white", zorder=12)
        ax.annotate(f"{p.a}-{p.b} {p.distance:.2g} m, {p.t:g} s", (a + b) / 2, xytext=(6, -12),
                    textcoords="offset points", fontsize=7, color=_BAD, zorder=13)  # fmt: skip
    if bad_pairs:
        marks.append(Line2D([], [], color=_BAD, linestyle=":", marker="o", markersize=6,
                            label="too close (the pair at its closest, stamped)"))  # fmt: skip
    placed: dict[tuple[str, int], list[int]] = {}
    for i, (spec, when, robots) in enumerate(failures, start=1):
        named = [r for r in robots if r in xy] or list(xy)
        k = int(np.clip(np.searchsorted(tt, when - 1e-9), 0, len(tt) - 1))
        for r in named:
            placed.setdefault((r, k), []).append(i)
        marks.append(Line2D([], [], color=_FAIL, linestyle="none", marker="D", markersize=6,
                            label=failure_label(i, spec, when)))  # fmt: skip
    for (r, k), numbers in placed.items():
        ax.plot(*xy[r][k], marker="D", markersize=8, color=_FAIL, mec="white", zorder=12)
        ax.annotate(", ".join(map(str, numbers)), xy[r][k], xytext=(5, -11),
                    textcoords="offset points", fontsize=8, fontweight="bold", color=_FAIL,
                    zorder=13)  # fmt: skip
    H = fig.get_size_inches()[1]
    if fig.legends:
        fig.legends[0].set_bbox_to_anchor((0.5, (0.01 * H + 0.22 * rows) / H))
    fig.legend(handles=marks, loc="lower center", ncol=1, frameon=False, fontsize=8,
               handlelength=1.6, bbox_to_anchor=(0.5, 0.01))  # fmt: skip
    return fig


def plot_check(team: TeamMission, t: np.ndarray, states: Mapping[str, np.ndarray],
               path: Path, **marks: Any) -> None:  # fmt: skip
    """:func:`check_figure` written to ``path`` (format from the suffix)."""
    from stlctl.plot.layout import save
    from stlctl.plot.options import drawing_style

    with drawing_style():
        save(check_figure(team, t, states, **marks), path)


def _bounds(team: TeamMission) -> list[tuple[float, float] | None]:
    """The bounds of each control shared by every robot (``None`` where they differ)."""
    per = [rb.dynamics.control_bounds() for rb in team.robots.values()]
    out: list[tuple[float, float] | None] = []
    for i in range(2):
        pairs = {(float(lo[i]), float(hi[i])) for lo, hi in per}
        out.append(next(iter(pairs)) if len(pairs) == 1 else None)
    return out


def controls_figure(
    team: TeamMission,
    t: np.ndarray,
    controls: Mapping[str, np.ndarray],
    *,
    title: bool = True,
) -> Any:
    """Each control of every robot over time, overlaid (one colour per robot), zero-order
    hold as in eq. (23); the bounds of the input set U (5c) dashed (in the robot's colour
    where the robots' bounds differ)."""
    from matplotlib.lines import Line2D

    from stlctl import plot
    from stlctl.plot.figures import symbol

    legend_h = 0.22 * _legend_rows(len(team.names) + 1) + 0.15  # the robots and the bounds
    W, H = 8.0, 5.6 + legend_h
    fig = plot.new_figure(W, H)
    bottom = 0.5 + legend_h
    ax_v = fig.add_axes((0.8 / W, (bottom + 2.35) / H, 6.9 / W, 2.05 / H))
    ax_w = fig.add_axes((0.8 / W, bottom / H, 6.9 / W, 2.05 / H), sharex=ax_v)
    tt = np.asarray(t)[:-1]
    t_edge = np.append(tt, tt[-1] + team.tau) if len(tt) else tt
    many = len(team.names) > 10
    shared = _bounds(team)
    for r, u in controls.items():
        u = np.asarray(u)
        c = colour(team, r)
        lo, hi = team.robots[r].dynamics.control_bounds()
        for i, ax in enumerate((ax_v, ax_w)):
            if len(u):
                ax.plot(t_edge, np.append(u[:, i], u[-1, i]), drawstyle="steps-post", color=c,
                        linewidth=0.8 if many else 1.0, alpha=0.8 if many else 1.0)  # fmt: skip
            if shared[i] is None:
                for b in (lo[i], hi[i]):
                    ax.axhline(float(b), color=c, linestyle="--", linewidth=0.8)
    for i, ax in enumerate((ax_v, ax_w)):
        b = shared[i]
        if b is not None:
            for v in b:
                ax.axhline(v, color="0.3", linestyle="--", linewidth=0.9)
        ax.axhline(0.0, color="0.75", linewidth=0.6, zorder=0)
        ax.grid(True, color="0.92", linewidth=0.6)
        ax.tick_params(direction="in", top=True, right=True)
    models = {rb.dynamics.name: rb.dynamics for rb in team.robots.values()}
    first = next(iter(models.values()))
    names = first.control_names if len(models) == 1 else ("u[0]", "u[1]")
    units = first.control_units if len(models) == 1 else ("", "")
    ax_v.set_ylabel(f"{symbol(names[0])} ({units[0]})" if units[0] else names[0])
    ax_w.set_ylabel(f"{symbol(names[1])} ({units[1]})" if units[1] else names[1])
    ax_w.set_xlabel("t (s)")
    ax_v.tick_params(labelbottom=False)
    if len(t_edge):
        ax_w.set_xlim(float(t_edge[0]), float(max(t_edge[-1], t_edge[0] + 1e-9)))
    if title:
        ax_v.set_title(f"{team.name}: controls")
    handles = _robot_handles(team)
    handles.append(Line2D([], [], color="0.3", linestyle="--", linewidth=0.9, label="bounds (U)"))
    _legend(fig, ax_w, team, handles)
    return fig


def _pair_margin(team: TeamMission, states: Mapping[str, np.ndarray]) -> tuple[
    np.ndarray, tuple[str, str], int
]:  # fmt: skip
    """Per step, the least distance of any pair (at and between samples, as the team check
    measures) beyond the distance required of it; the closest pair and its step."""
    from stlctl.geometry import segment_approach

    names = [r for r in team.names if r in states]
    n = min(len(states[r]) for r in names)
    margin = np.full(max(n - 1, 1), np.inf)
    worst, where, pair = math.inf, 0, (names[0], names[0])
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            d, _ = segment_approach(states[a][:n, :2], states[b][:n, :2])
            m = d - team.required_distance(a, b)
            np.minimum(margin, m, out=margin)
            k = int(np.argmin(m))
            if m[k] < worst:
                worst, where, pair = float(m[k]), k, (a, b)
    return margin, pair, where


def robustness_figure(
    team: TeamMission, t: np.ndarray, states: Mapping[str, np.ndarray], *, title: bool = True
) -> Any:
    """``ρ(φ_i, t)`` of each top-level sub-task φ_i of the team formula (eq. 4c) in the colour
    of the robot it names (black: a sub-task across robots), ρ(0) of the worst marked; below,
    the closest pair's distance beyond the required one (radii plus separation) per step."""
    from matplotlib.lines import Line2D

    from stlctl import plot
    from stlctl.stl.ast import format_formula
    from stlctl.stl.fragment import conjuncts
    from stlctl.stl.robustness import robustness_signal
    from stlctl.team.atoms import robots_of
    from stlctl.team.check import team_atoms

    xy = {r: np.asarray(s, dtype=float)[:, :2] for r, s in states.items()}
    n = min(len(p) for p in xy.values())
    tt = np.asarray(t, dtype=float)[:n]
    atom = team_atoms(team.regions, {r: p[:n] for r, p in xy.items()})
    subs = [(format_formula(c), c) for c in conjuncts(team.formula)]
    few = len(subs) <= 8
    cols = 2 if few and len(subs) > 4 else 1
    legend_h = (0.17 * math.ceil(len(subs) / cols) if few else 0.2) + 0.1
    bottom = 0.6 + legend_h
    W, H = 8.0, bottom + 2.05 + 2.6 + (0.45 if title else 0.15)
    fig = plot.new_figure(W, H)
    ax_r = fig.add_axes((0.9 / W, (bottom + 2.05) / H, 6.8 / W, 2.6 / H))
    ax_p = fig.add_axes((0.9 / W, bottom / H, 6.8 / W, 1.75 / H), sharex=ax_r)
    ax_r.axhline(0.0, color="0.3", linewidth=0.8, zorder=1)
    handles: list[Any] = []
    worst: tuple[float, str, str] | None = None
    for text, f in subs:
        rho = robustness_signal(f, atom, n, team.tau)
        rs = robots_of(f)
        c = colour(team, next(iter(rs))) if len(rs) == 1 else "black"
        y = np.where(np.isfinite(rho), rho, np.nan)
        (line,) = ax_r.plot(tt, y, color=c, linewidth=1.2 if few else 0.7,
                            linestyle="-" if len(rs) == 1 else "--", zorder=3)  # fmt: skip
        r0 = float(rho[0])
        if few:
            line.set_label(f"{text}:  ρ(0) = {r0:+.3g}")
            handles.append(line)
        if np.isfinite(r0) and (worst is None or r0 < worst[0]):
            worst = (r0, text, c)
    if worst is not None:
        ax_r.plot([tt[0]], [worst[0]], "o", color=worst[2], markersize=5, zorder=5)
        ax_r.text(0.99, 0.03, f"worst at t = 0: {worst[1]}  ρ(0) = {worst[0]:+.3g}",
                  transform=ax_r.transAxes, ha="right", va="bottom", fontsize=7.5,
                  color="0.1", bbox={"fc": "white", "ec": "none", "alpha": 0.8})  # fmt: skip
    ax_r.set_ylabel("robustness ρ (m)")
    ax_r.tick_params(labelbottom=False, direction="in", top=True, right=True)
    ax_r.grid(True, color="0.92", linewidth=0.6)
    if len(team.names) > 1:
        margin, pair, k = _pair_margin(team, states)
        ax_p.plot(tt[: len(margin)], margin, color="0.15", linewidth=1.1)
        ax_p.axhline(0.0, color="#d62728", linestyle="--", linewidth=0.9)
        ax_p.plot([tt[k]], [margin[k]], "o", color="#d62728", markersize=4)
        late = tt[k] > tt[0] + 0.6 * (tt[-1] - tt[0])  # the text to the left, inside the axes
        ax_p.annotate(f"closest: {pair[0]}-{pair[1]} at t = {tt[k]:.3g} s, {margin[k]:+.3g} m",
                      (tt[k], margin[k]), xytext=(-6 if late else 6, 6),
                      textcoords="offset points", ha="right" if late else "left",
                      fontsize=7.5)  # fmt: skip
        ax_p.set_ylim(min(-0.05, float(margin.min()) - 0.05), float(np.nanmax(margin)) * 1.1)
    ax_p.set_ylabel("closest pair\nbeyond required (m)")
    ax_p.set_xlabel("t (s)")
    ax_p.tick_params(direction="in", top=True, right=True)
    ax_p.grid(True, color="0.92", linewidth=0.6)
    if len(tt) > 1:
        ax_p.set_xlim(float(tt[0]), float(tt[-1]))
    if not few:
        handles = [
            Line2D([], [], color="0.4", linewidth=1.2,
                   label=f"{len(subs)} sub-tasks, each in the colour of its robot"),
            Line2D([], [], color="black", linestyle="--", linewidth=1.2,
                   label="a sub-task across robots"),
        ]  # fmt: skip
    fig.legend(handles=handles, loc="lower center", ncol=cols if few else 2, frameon=False,
               fontsize=7.5, bbox_to_anchor=(0.5, 0.01))  # fmt: skip
    if title:
        ax_r.set_title(f"{team.name}: robustness of the sub-tasks")
    return fig


def save(fig: Any, path: Path | str, dpi: int = 120, fmt: str | None = None) -> None:
    """:func:`stlctl.plot.save` (named error for an unwritable path)."""
    from stlctl import plot

    plot.save(fig, path, dpi=dpi, fmt=fmt)


__all__ = [
    "COLOURS",
    "REGION_COLOURS",
    "check_figure",
    "colour",
    "controls_figure",
    "plan_figure",
    "plot_check",
    "region_colours",
    "robustness_figure",
    "save",
    "tick_step",
    "time_ticks",
    "trajectory_figure",
]
