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
collection, so K = 6000 costs about as much as K = 600.  :class:`Painter` draws in a process
forked before the solve (``stlctl solve``), so that importing matplotlib overlaps the solve,
and splits the figures over two processes.

Modules: :mod:`~stlctl.plot.options` (sizes, colours, :class:`FigureOptions`),
:mod:`~stlctl.plot.layout` (frames, legends, :func:`save`), :mod:`~stlctl.plot.draw` (map
layers), :mod:`~stlctl.plot.labels` (names and time stamps), :mod:`~stlctl.plot.figures` (the
figures, :class:`FigureJob`), :mod:`~stlctl.plot.painter` (the drawing process).
"""

from __future__ import annotations

# the drawing helpers other packages draw with (stlctl.team.plot, stlctl.animate)
from stlctl.plot.draw import _draw_map as draw_map
from stlctl.plot.draw import _region_colours as region_colours
from stlctl.plot.draw import _shape_patch as shape_patch
from stlctl.plot.figures import (
    BUILDERS,
    FigureJob,
    controls_figure,
    plan_figure,
    plot_controls,
    plot_plan,
    plot_robustness,
    plot_trajectory,
    render,
    robustness_figure,
    subtask_signals,
    trajectory_figure,
)
from stlctl.plot.labels import label_position, time_stamps
from stlctl.plot.layout import _figure as new_figure
from stlctl.plot.layout import _frame_map as frame_map
from stlctl.plot.layout import save
from stlctl.plot.options import (
    CMAP,
    DPI,
    FORMATS,
    MAP_HEIGHT,
    MAP_WIDTH,
    MAX_CELLS,
    MAX_PAIR_RINGS,
    MAX_TIME_STAMPS,
    RASTER_ABOVE,
    FigureOptions,
    drawing_style,
    ordinal,
    parse_formats,
)
from stlctl.plot.painter import WORKER_TIMEOUT, Painter

__all__ = [
    "BUILDERS",
    "CMAP",
    "DPI",
    "FORMATS",
    "MAP_HEIGHT",
    "MAP_WIDTH",
    "MAX_CELLS",
    "MAX_PAIR_RINGS",
    "MAX_TIME_STAMPS",
    "RASTER_ABOVE",
    "WORKER_TIMEOUT",
    "FigureJob",
    "FigureOptions",
    "Painter",
    "controls_figure",
    "draw_map",
    "drawing_style",
    "frame_map",
    "label_position",
    "new_figure",
    "ordinal",
    "parse_formats",
    "plan_figure",
    "plot_controls",
    "plot_plan",
    "plot_robustness",
    "plot_trajectory",
    "region_colours",
    "render",
    "robustness_figure",
    "save",
    "shape_patch",
    "subtask_signals",
    "time_stamps",
    "trajectory_figure",
]
