"""Re-timing a global plan for ``optimizer.objective: time``: every pair as early as it may be.

Problem (22) fixes the satisfaction pairs at the plan's steps (eq. 21, constraint 22d), and
the space-time RRT spreads the visits over the windows, so the cost alone cannot make the
robot finish early: the pairs themselves must move.  :func:`retime` moves them by a
monotone time warp of Γ (design §3, "objective"):

- consecutive pair steps form a *block*, moved rigidly (a ``G`` stay keeps its length);
- a block may move earlier only as far as its sub-tasks' windows allow: an ``F[a,b]`` pair
  not before ``a``, the stay of an ``F[a1,b1] G[a2,b2]`` not before ``a1 + a2``; pairs of
  ``G``, ``G F`` and until sub-tasks (or that match no sub-task) stay where they are;
- the stretch of Γ between two blocks is driven along the same polyline in the least time
  the robot allows (:func:`time_cap`, plus ``|Δθ| / ω_max`` at each corner), never longer than
  before; where the next window is not open yet the stretch is spread over the time left;
- after the last block the robot holds its position to the end of the horizon.

Blocks keep their order and every pair stays inside its window, so the re-timed plan meets
the same sub-tasks; the monitor's check of the optimised trajectory decides, as always.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from stlctl.pairs import SatisfactionPair
from stlctl.stitch import GlobalPlan
from stlctl.stl.fragment import Kind, SubTask

FIRST_SPEED = 1.0
"""Share of ``v_max`` a re-timed stretch uses on the first plan: the robot's own limit.  The
planner's cap ``speed_margin * v_max`` leaves room the sampler needs, not the robot; the
corridor lets the optimiser cut the plan's corners, which is the slack it needs (every
one-robot mission in ``missions/`` solved with ``time`` on its first plan at 1.0 as at 0.9;
``missions/deliveries.yaml`` ends 36 % earlier than ``smooth`` instead of 30 %)."""
TIME_SPEED = 0.9
"""Share of ``v_max`` on a re-plan after the optimiser could not follow (:func:`time_cap`)."""


LAST_RESORT = 0.6
"""Below this slow-down of a re-plan (``v_cap / nominal_cap``; the fourth plan with the
default ``planner.replans``), a re-timed stretch drives at the planner's own ``v_cap``: full
speed on the first plan, a little less on the next ones (with a slow-down in proportion,
seeds 2 and 5 of ``missions/deliveries.yaml`` finished no earlier than ``smooth``), the
planner's speed last, so that ``time`` gives up no more often than ``smooth``."""
GENTLE = 0.5
"""Largest corner angle (rad) a re-timed stretch turns through while driving on."""


def time_cap(v_cap: float, nominal_cap: float, v_max: float) -> float:
    """The speed of a re-timed stretch: ``FIRST_SPEED * v_max`` on the first plan (at the
    nominal cap), ``TIME_SPEED * v_max`` on a re-plan (never below ``v_cap``), or ``v_cap``
    itself once re-plans slowed the plan below :data:`LAST_RESORT`."""
    scale = v_cap / nominal_cap if nominal_cap > 0 else 1.0
    if scale < LAST_RESORT:
        return v_cap
    share = FIRST_SPEED if scale >= 1.0 - 1e-9 else TIME_SPEED
    return max(v_cap, share * v_max)


def _lower_bounds(pairs: tuple[SatisfactionPair, ...], subtasks: Iterable[SubTask]) -> np.ndarray:
    """The earliest step each pair may move to (its own step when it must stay)."""
    subs = list(subtasks)
    steps = {(p.k, p.label) for p in pairs}
    out = np.empty(len(pairs), dtype=np.int64)
    for i, p in enumerate(pairs):
        lb: int | None = None
        fixed = False
        for st in subs:
            lo, hi = st.ati
            if not lo <= p.k <= hi:
                continue
            if str(st.phi) != p.label and (st.phi1 is None or str(st.phi1) != p.label):
                continue
            if st.kind == Kind.F:
                cand = st.I[0]
            elif st.kind == Kind.FG and st.I2 is not None:
                first = p.k  # the first step of this pair's stay (its run of pairs)
                while (first - 1, p.label) in steps and p.k - (first - 1) <= st.I2[1] - st.I2[0]:
                    first -= 1
                cand = st.I[0] + st.I2[0] + (p.k - first)
            else:  # G, G F, until: the pair keeps its step
                fixed = True
                break
            lb = cand if lb is None else max(lb, cand)
        out[i] = p.k if fixed or lb is None else min(p.k, lb)
    return out


def _turn(a: np.ndarray, b: np.ndarray) -> float:
    """The angle between the directions ``a`` and ``b`` (0 when either is zero)."""
    if not (a.any() and b.any()):
        return 0.0
    return abs(math.atan2(a[0] * b[1] - a[1] * b[0], float(a @ b)))


def _timeline(
    pts: np.ndarray, heading: np.ndarray | None, v_cap: float, omega_max: float
) -> tuple[np.ndarray, np.ndarray]:
    """Times ``(n,)`` and points ``(n, 2)`` of the fastest drive along the polyline ``pts``:
    each segment at ``v_cap``, each corner a turn in place at ``omega_max`` (a gentle one,
    up to :data:`GENTLE`, only for the part the shorter segment cannot drive through)."""
    d = np.diff(pts, axis=0)
    keep = np.r_[True, np.hypot(d[:, 0], d[:, 1]) > 1e-12] if len(pts) > 1 else np.ones(1, bool)
    P = pts[keep]
    times: list[float] = [0.0]
    nodes: list[np.ndarray] = [P[0]]
    t = 0.0
    prev = heading
    for j in range(1, len(P)):
        seg = P[j] - P[j - 1]
        if prev is not None:
            ang = _turn(prev, seg)
            drive = min(float(np.hypot(*seg)), float(np.hypot(*prev))) / v_cap
            dwell = ang / omega_max - (drive if ang <= GENTLE else 0.0)
            if dwell > 0:
                t += dwell
                times.append(t)
                nodes.append(P[j - 1])
        t += float(np.hypot(*seg)) / v_cap
        times.append(t)
        nodes.append(P[j])
        prev = seg
    return np.asarray(times), np.asarray(nodes)


def _along(times: np.ndarray, nodes: np.ndarray, n: int) -> np.ndarray:
    """``n + 1`` points at equal time steps over the timeline scaled to ``n`` steps."""
    if n <= 0:
        return nodes[-1:].copy()
    T = times[-1]
    if T <= 0:
        return np.repeat(nodes[-1:], n + 1, axis=0)
    s = np.linspace(0.0, T, n + 1)
    return np.c_[np.interp(s, times, nodes[:, 0]), np.interp(s, times, nodes[:, 1])]


def retime(
    plan: GlobalPlan,
    subtasks: Iterable[SubTask],
    *,
    tau: float,
    v_cap: float,
    omega_max: float,
    heading: float | None = None,
) -> GlobalPlan:
    """Γ and Υ with every block of pairs as early as its windows and the drive allow (module
    docstring); the same ``K``.  ``heading`` is the start heading (turn time before the first
    segment).  Returns ``plan`` itself when no pair can move."""
    pairs = plan.pairs
    if not pairs or v_cap <= 0 or omega_max <= 0:
        return plan
    P = plan.positions
    K = plan.K
    lbs = _lower_bounds(pairs, subtasks)
    ks = np.array(sorted({0} | {int(p.k) for p in pairs}), dtype=np.int64)
    run = np.r_[0, np.cumsum(np.diff(ks) > 1)]  # block id of each pair step
    starts = ks[np.r_[True, run[1:] != run[:-1]]]
    ends = ks[np.r_[run[1:] != run[:-1], True]]
    block_lb = np.zeros(len(starts), dtype=np.int64)
    block_of = {int(k): int(b) for k, b in zip(ks, run, strict=True)}
    for p, lb in zip(pairs, lbs, strict=True):
        b = block_of[int(p.k)]
        block_lb[b] = max(block_lb[b], int(lb) - (int(p.k) - int(starts[b])))
    block_lb[0] = starts[0]  # the block of step 0 stays at 0
    new_start = starts.copy()
    xy = np.empty_like(P)
    xy[starts[0] : ends[0] + 1] = P[starts[0] : ends[0] + 1]
    head = None if heading is None else np.array([math.cos(heading), math.sin(heading)])
    prev_end_new = int(ends[0])
    for b in range(1, len(starts)):
        s, e, pe = int(starts[b]), int(ends[b]), int(ends[b - 1])
        came = P[pe] - P[pe - 1] if pe > 0 else head
        times, nodes = _timeline(P[pe : s + 1], came, v_cap, omega_max)
        need = min(math.ceil(times[-1] / tau - 1e-9), s - pe)
        s_new = min(s, max(int(block_lb[b]), prev_end_new + need))
        xy[prev_end_new : s_new + 1] = _along(times, nodes, s_new - prev_end_new)
        xy[s_new : s_new + e - s + 1] = P[s : e + 1]
        new_start[b] = s_new
        prev_end_new = s_new + e - s
    xy[prev_end_new:] = P[int(ends[-1])]
    if np.array_equal(new_start, starts):
        return plan
    shift = {int(k): int(new_start[block_of[int(k)]] - starts[block_of[int(k)]]) for k in ks}
    moved = [SatisfactionPair(p.k + shift[int(p.k)], p.formula, p.region) for p in pairs]
    moved.sort(key=lambda p: (p.k, p.label))
    t = np.round(np.arange(K + 1) * tau, 12)
    return GlobalPlan(np.c_[t, xy], tuple(moved))


__all__ = ["FIRST_SPEED", "LAST_RESORT", "TIME_SPEED", "retime", "time_cap"]
