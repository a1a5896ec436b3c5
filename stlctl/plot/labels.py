"""Text on the maps: region names placed off the path (:func:`label_position`) and the
``t = 12.3 s`` stamps at the satisfaction pairs (Definition 3.4)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from stlctl.geometry import Shape
from stlctl.mission import Mission
from stlctl.plot.layout import _extent, _text_size
from stlctl.plot.options import MAX_TIME_STAMPS

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.axes import Axes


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


def _runs(ks: np.ndarray) -> list[tuple[int, int]]:
    """Maximal runs of consecutive integers in sorted ``ks`` as ``(first, last)``."""
    if len(ks) == 0:
        return []
    breaks = np.flatnonzero(np.diff(ks) != 1)
    starts = np.r_[0, breaks + 1]
    ends = np.r_[breaks, len(ks) - 1]
    return [(int(ks[a]), int(ks[b])) for a, b in zip(starts, ends, strict=True)]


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
