"""``stlctl check --plot``: the trajectory figure (Fig. 3c) with what went wrong marked on it:
each collision (the segments that hit an obstacle, the first of each run labelled with its
time and obstacle) and, for each violated top-level sub-task, the robot's position at the
time the sub-task *fails at* (:func:`stlctl.stl.prefix.failure_sample`), labelled with the
sub-task and that time.  A satisfied trajectory's figure is Fig. 3c unchanged."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from stlctl.mission import Mission
from stlctl.plot.figures import trajectory_figure
from stlctl.plot.layout import save
from stlctl.plot.options import DPI, drawing_style

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.figure import Figure

_BAD = "#d62728"
_FAIL = "#9400d3"
_MAX_LABELS = 6  # labelled marks of each kind (the rest are marked without text)
_LABEL_CHARS = 32


def _runs(segments: Sequence[int]) -> list[list[int]]:
    """Consecutive segment indices grouped: ``[3, 4, 5, 9]`` -> ``[[3, 4, 5], [9]]``."""
    out: list[list[int]] = []
    for k in sorted(set(segments)):
        if out and k == out[-1][-1] + 1:
            out[-1].append(k)
        else:
            out.append([k])
    return out


def _short(text: str) -> str:
    return text if len(text) <= _LABEL_CHARS else text[: _LABEL_CHARS - 1] + "…"


def check_figure(
    mission: Mission,
    t: np.ndarray,
    states: np.ndarray,
    *,
    collisions: Sequence[Mapping[str, Any]] = (),
    failures: Sequence[tuple[str, float]] = (),
) -> Figure:
    """Fig. 3c of ``states`` with ``collisions`` (``{segment, t, obstacle}`` of
    :class:`~stlctl.check.CheckResult`) and ``failures`` (``(sub-task, fails at)`` of the
    violated sub-tasks) marked."""
    fig = trajectory_figure(mission, t, states)
    ax = fig.axes[0]
    tt = np.asarray(t, dtype=float)
    xy = np.asarray(states, dtype=float)[:, :2]
    box = {"boxstyle": "round,pad=0.2", "fc": "white", "alpha": 0.85, "lw": 0.6}
    by_segment: dict[int, set[int]] = {}
    for c in collisions:
        by_segment.setdefault(int(c["segment"]), set()).add(int(c["obstacle"]))
    for n, run in enumerate(_runs(list(by_segment))):
        pts = np.vstack([xy[run[0]], *(xy[min(k + 1, len(xy) - 1)] for k in run)])
        ax.plot(pts[:, 0], pts[:, 1], color=_BAD, linewidth=4.0, alpha=0.8, zorder=11)
        ax.plot(*xy[run[0]], marker="X", markersize=9, color=_BAD, mec="white", zorder=12)
        if n < _MAX_LABELS:
            obs = sorted(set().union(*(by_segment[k] for k in run)))
            ax.annotate(
                f"collision t = {tt[run[0]]:g} s (obstacle {', '.join(map(str, obs))})",
                xy[run[0]],
                xytext=(8, 8),
                textcoords="offset points",
                fontsize=7,
                color=_BAD,
                bbox={**box, "ec": _BAD},
                zorder=13,
            )
    for n, (spec, at) in enumerate(failures):
        k = int(np.clip(np.searchsorted(tt, at - 1e-9), 0, len(xy) - 1))
        ax.plot(*xy[k], marker="D", markersize=8, color=_FAIL, mec="white", zorder=12)
        if n < _MAX_LABELS:
            ax.annotate(
                f"{_short(spec)} fails, t = {at:g} s",
                xy[k],
                xytext=(8, -14 - 12 * (n % 3)),
                textcoords="offset points",
                fontsize=7,
                color=_FAIL,
                bbox={**box, "ec": _FAIL},
                zorder=13,
            )
    return fig


def plot_check(
    mission: Mission,
    t: np.ndarray,
    states: np.ndarray,
    path: Path,
    *,
    collisions: Sequence[Mapping[str, Any]] = (),
    failures: Sequence[tuple[str, float]] = (),
    dpi: int = DPI,
) -> None:
    """:func:`check_figure` written to ``path`` (format from the suffix)."""
    with drawing_style():
        save(
            check_figure(mission, t, states, collisions=collisions, failures=failures),
            path,
            dpi=dpi,
        )


__all__ = ["check_figure", "plot_check"]
