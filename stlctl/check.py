"""Judging a trajectory: STL robustness, collisions, workspace, input bounds, dynamics (eq. 23).

:func:`check_trajectory` works on arrays (the pipeline's self-check, design decision 7);
:func:`load_trajectory` (in :mod:`stlctl.trajio`) reads the files ``stlctl check`` accepts: a
``trajectory.json`` (``format: "stlctl.trajectory/1"``), a JSON list of ``t, x, y[, theta]``
rows, or a CSV with that header.

Decisions:

- **Sampling.** ``t`` must start at 0 and be uniform (relative tolerance 1e-6); the monitor uses
  the trajectory's own period.  When it differs from the mission's tau the spec is re-parsed
  with it, so bounds are rounded per Assumption 1.
- **Collision.** The robot moves in straight segments ``p_k -> p_{k+1}`` (design decision 3).
  With ``radius > 0`` a segment collides when its distance to an obstacle is ``< radius``
  (touching the grown obstacle is allowed); with ``radius == 0`` when it enters the obstacle's
  *interior* (running along or touching the boundary is not a collision).  Circles are exact.
- **Workspace.** Every segment must lie in the workspace (boundary included, tolerance
  :data:`WORKSPACE_TOL`), and with ``radius > 0`` so must the footprint: the segment's exact
  distance to the workspace boundary is at least the radius (a reflex corner is a point of the
  boundary, so passing it closer than the radius is a collision with the wall).
- **Moving obstacles** (:mod:`stlctl.moving`): the robot's footprint must keep clear of
  every moving disc (known or revealed) at and *between* samples, the closest approach of
  the two linear motions taken exactly per segment; an overlap is a violation naming the
  obstacle, the time of the deepest overlap and its depth.
- **Avoided regions between samples** (:mod:`stlctl.avoidance`): where the spec forbids a
  region over a window (``G[a,b] !p``, ``!p U q``), every segment in the window must stay
  out of the region's interior, as ``solve`` plans it; a crossing is a violation.
- **Three-valued verdict.** ``satisfied``, ``violated``, or ``inconclusive`` when the
  trajectory ends before the spec's horizon and the missing samples decide it: the spec's
  robustness interval over every continuation (:func:`stlctl.stl.prefix.robustness_bounds`,
  missing samples ±inf) holds values of both signs.  Inconclusive is not satisfied.
- **Inputs and dynamics** (only with controls): bounds within :data:`BOUND_TOL`, the residual
  of eq. (23) ``x+ - x - tau*[v cos th, v sin th, w]`` within :data:`DYNAMICS_TOL` (heading
  residual wrapped to (-pi, pi]), the first state within :data:`START_TOL` of the start.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import shapely

from stlctl.avoidance import crossings, describe, forbiddings
from stlctl.errors import TrajectoryError
from stlctl.geometry import point_segment_distance, segment_inside, segments
from stlctl.jsonnum import json_number
from stlctl.mission import Mission
from stlctl.moving import collisions as moving_hits
from stlctl.moving import describe_collisions
from stlctl.robots import unicycle
from stlctl.robots.base import Dynamics
from stlctl.stl.ast import And, Formula, format_formula, horizon
from stlctl.stl.prefix import padded, robustness_bounds, verdict_of
from stlctl.stl.robustness import AtomFn, atom_signals_from_regions, robustness_signal

FORMAT = "stlctl.trajectory/1"
BOUND_TOL = 1e-7
DYNAMICS_TOL = 1e-6
START_TOL = 1e-6
UNIFORM_RTOL = 1e-6
WORKSPACE_TOL = 1e-7
COLUMNS = ("t", "x", "y", "theta")
VERDICTS = ("satisfied", "violated", "inconclusive")

Bounds = tuple[float, float]


@dataclass(frozen=True, kw_only=True)
class Verdict:
    """What every verdict tells besides its findings (one robot's or a team's): whether it is
    ``satisfied``, the ``robustness`` at ``t = 0`` and per top-level sub-task, the period
    ``tau`` monitored at, ``n_samples``, the ``spec`` monitored, its ``horizon``, the
    trajectory's ``duration`` and ``notes``.

    ``bounds`` (whole spec) and ``subtask_bounds`` are the robustness intervals over every
    continuation of a trajectory that stops short (``(ρ, ρ)`` when it covers the horizon;
    ``None``/empty: the same).  ``satisfied`` means :attr:`verdict` is ``"satisfied"``.
    """

    satisfied: bool
    robustness: float
    subtasks: tuple[tuple[str, float], ...]
    tau: float
    n_samples: int
    spec: str = ""
    horizon: float = 0.0
    duration: float = 0.0
    notes: tuple[str, ...] = field(default_factory=tuple)
    bounds: Bounds | None = None
    subtask_bounds: tuple[Bounds, ...] = ()

    @property
    def spec_bounds(self) -> Bounds:
        """``(lo, hi)`` of the spec's robustness at ``t = 0`` over every continuation."""
        return self.bounds if self.bounds is not None else (self.robustness, self.robustness)

    @property
    def subtask_intervals(self) -> tuple[Bounds, ...]:
        """``(lo, hi)`` per sub-task (as :attr:`spec_bounds`)."""
        if len(self.subtask_bounds) == len(self.subtasks):
            return self.subtask_bounds
        return tuple((r, r) for _, r in self.subtasks)

    @property
    def spec_verdict(self) -> str:
        """The STL verdict alone: ``satisfied``, ``violated`` or ``inconclusive``."""
        return verdict_of(*self.spec_bounds)

    @property
    def violations(self) -> list[str]:
        """Why the trajectory is violating, whatever follows it (empty when it is not)."""
        return []

    @property
    def pending(self) -> list[str]:
        """Why the verdict is inconclusive (empty when the samples decide it)."""
        if self.spec_verdict != "inconclusive":
            return []
        lo, hi = self.spec_bounds
        return [
            f"the trajectory ends at t = {self.duration:g} s, before the spec's horizon "
            f"{self.horizon:g} s, and the missing samples decide the spec (robustness between "
            f"{_fmt(lo)} and {_fmt(hi)})"
        ]

    @property
    def verdict(self) -> str:
        """``"violated"`` (a finding), ``"inconclusive"`` (the samples that decide it are
        missing) or ``"satisfied"``."""
        if self.violations:
            return "violated"
        return "inconclusive" if self.pending else "satisfied"

    @property
    def covers_horizon(self) -> bool:
        """Whether the trajectory lasts as long as the spec looks ahead (else windows are cut)."""
        return self.duration >= self.horizon - 1e-9 * max(1.0, self.horizon)

    @property
    def reasons(self) -> list[str]:
        """Why the trajectory is not satisfying (empty when it is)."""
        return [*self.violations, *self.pending]

    def _spec_violated(self, what: str = "spec") -> list[str]:
        if self.spec_verdict != "violated":
            return []
        lo, hi = self.spec_bounds
        if lo == hi:
            return [f"{what} violated (robustness {self.robustness:.6g} < 0)"]
        return [f"{what} violated whatever follows the last sample (robustness <= {hi:.6g} < 0)"]

    def _json(self, findings: dict[str, Any], *, covers: bool = True) -> dict[str, Any]:
        """The JSON-ready dict: the common keys around a verdict's own ``findings``."""
        return {
            "verdict": self.verdict,
            "satisfied": self.satisfied,
            "robustness": json_number(self.robustness),
            "robustness_bounds": [json_number(x) for x in self.spec_bounds],
            "spec_verdict": self.spec_verdict,
            "spec": self.spec,
            "subtasks": [
                {
                    "spec": s,
                    "robustness": json_number(r),
                    "robustness_bounds": [json_number(lo), json_number(hi)],
                    "verdict": verdict_of(lo, hi),
                    "satisfied": verdict_of(lo, hi) == "satisfied",
                }
                for (s, r), (lo, hi) in zip(self.subtasks, self.subtask_intervals, strict=True)
            ],
            **findings,
            "tau": self.tau,
            "n_samples": self.n_samples,
            "duration": self.duration,
            "horizon": self.horizon,
            **({"covers_horizon": self.covers_horizon} if covers else {}),
            "reasons": self.reasons,
            "notes": list(self.notes),
        }


@dataclass(frozen=True)
class CheckResult(Verdict):
    """The verdict on one trajectory (design §4/§5 ``check``).

    ``robustness`` is at ``t = 0``; ``subtasks`` are ``(spec, robustness)`` for the children of
    a top-level ``&`` (else the whole formula); ``collisions`` hold ``{segment, t, obstacle}``
    (segment ``k`` runs from sample ``k`` to ``k+1``, ``t`` its start time, ``obstacle`` the
    0-based index in the mission); ``outside_workspace`` ``{segment, t}``;
    ``bound_violations`` ``{step, t, input | state, value, bounds}`` (a control, or a bounded
    state such as a double integrator's velocity); ``dynamics_error`` the largest
    absolute residual of eq. (23) and ``start_error`` the largest deviation of the first
    state from the robot's start (both ``None`` without controls); ``avoidance`` the
    segments that cross a region the spec forbids there, ``{region, segment, t, enters,
    spec}`` (:func:`stlctl.avoidance.crossings`); ``moving_collisions`` the overlaps with
    the mission's moving obstacles at or between samples, ``{obstacle, segment, t, depth,
    segments}`` (:func:`stlctl.moving.collisions`, exact between samples).
    """

    collisions: tuple[dict[str, Any], ...]
    outside_workspace: tuple[dict[str, Any], ...]
    bound_violations: tuple[dict[str, Any], ...]
    dynamics_error: float | None
    start_error: float | None
    avoidance: tuple[dict[str, Any], ...] = ()
    moving_collisions: tuple[dict[str, Any], ...] = ()

    def crossed_at(self, spec: str) -> float | None:
        """When the first segment that crosses a region the sub-task ``spec`` forbids enters
        it (``None``: none does)."""
        times = [c["enters"] for c in self.avoidance if c["spec"] == spec]
        return min(times) if times else None

    @property
    def violations(self) -> list[str]:
        """Why the trajectory is violating whatever follows it (empty when it is not)."""
        out: list[str] = self._spec_violated()
        if self.avoidance:
            out.append(describe(self.avoidance))
        if self.collisions:
            obs = sorted({c["obstacle"] for c in self.collisions})
            out.append(
                f"{len(self.collisions)} segment(s) collide with obstacle(s) "
                + ", ".join(map(str, obs))
            )
        if self.moving_collisions:
            out.append(describe_collisions(self.moving_collisions))
        if self.outside_workspace:
            out.append(
                f"{len(self.outside_workspace)} segment(s) leave the workspace"
                + (" (the robot's footprint)" if "clearance" in self.outside_workspace[0] else "")
            )
        for kind in ("input", "state"):
            n = sum(1 for b in self.bound_violations if kind in b)
            if n:
                out.append(f"{n} {kind} bound violation(s)")
        if self.dynamics_error is not None and self.dynamics_error > DYNAMICS_TOL:
            out.append(
                f"states do not follow the robot model, eq. (23) for a unicycle "
                f"(residual {self.dynamics_error:.3g})"
            )
        if self.start_error is not None and self.start_error > START_TOL:
            out.append(f"first state is {self.start_error:.3g} away from the robot's start")
        return out

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (``±inf`` robustness as ``"Infinity"``/``"-Infinity"``); a
        sub-task whose forbidden region a segment crosses is ``violated`` with
        ``crossed_at``, the time the first one enters it."""
        d = self._json(
            {
                "collisions": [dict(c) for c in self.collisions],
                "moving_collisions": [dict(c) for c in self.moving_collisions],
                "avoidance": [dict(c) for c in self.avoidance],
                "outside_workspace": [dict(c) for c in self.outside_workspace],
                "bound_violations": [dict(c) for c in self.bound_violations],
                "dynamics_error": self.dynamics_error,
                "start_error": self.start_error,
            }
        )
        for sub in d["subtasks"]:
            at = self.crossed_at(sub["spec"])
            if at is not None:
                sub.update(verdict="violated", satisfied=False, crossed_at=at)
        return d


# --------------------------------------------------------------------------------------------
# sampling


def _fmt(x: float) -> str:
    return ("+inf" if x > 0 else "-inf") if math.isinf(x) else f"{x:.6g}"


def first_step(t: np.ndarray, label: Callable[[int], str]) -> float:
    """``t[1] - t[0]`` of times ``t`` (two or more) that increase and start at 0 (within
    :data:`UNIFORM_RTOL` of that step); TrajectoryError naming the first row that does not."""
    bad = np.flatnonzero(np.diff(t) <= 0)
    if len(bad):
        i = int(bad[0]) + 1
        raise TrajectoryError(
            f"{label(i)}: t = {t[i]:g} does not increase (previous t = {t[i - 1]:g})"
        )
    first = float(t[1] - t[0])
    if abs(t[0]) > UNIFORM_RTOL * first:
        raise TrajectoryError(f"{label(0)}: t must start at 0, got {t[0]:g}")
    return first


def sample_period(
    t: np.ndarray, *, label: Callable[[int], str] = lambda i: f"sample {i}"
) -> float | None:
    """The uniform period of ``t`` (``None`` for one sample); TrajectoryError naming the row.

    ``t`` must be finite, start at 0, increase, and lie on ``i * dt`` within 1e-6 * dt, where
    ``dt = t[1] - t[0]``; the period returned is the mean step.
    """
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or len(t) == 0:
        raise TrajectoryError("the trajectory has no samples (t is empty)")
    bad = np.flatnonzero(~np.isfinite(t))
    if len(bad):
        raise TrajectoryError(f"{label(int(bad[0]))}: t = {t[bad[0]]} is not a finite number")
    if len(t) == 1:
        if t[0] != 0.0:
            raise TrajectoryError(f"{label(0)}: t must start at 0, got {t[0]:g}")
        return None
    first = first_step(t, label)  # the first step sets the period, later rows are judged by it
    off = np.abs(t - first * np.arange(len(t)))
    bad = np.flatnonzero(off > UNIFORM_RTOL * first)
    if len(bad):
        i = int(bad[0])
        raise TrajectoryError(
            f"{label(i)}: t = {t[i]:g} breaks uniform sampling (period {first:g} from the first "
            f"step: expected t = {i * first:g})"
        )
    return round(float(t[-1] - t[0]) / (len(t) - 1), 12)


# --------------------------------------------------------------------------------------------
# judging


def top_level_subtasks(f: Formula) -> tuple[Formula, ...]:
    """The children of a top-level ``&`` (eq. 4c), else the formula itself."""
    return f.children if isinstance(f, And) else (f,)


def samples_needed(formula: Formula, dt: float) -> int:
    """How many samples at period ``dt`` the formula's value at ``t = 0`` depends on:
    ``K + 1`` with ``K = ceil(horizon / dt)`` (as :attr:`stlctl.mission.Mission.K`)."""
    return max(0, math.ceil(float(horizon(formula)) / dt - 1e-6)) + 1


def spec_bounds(
    formula: Formula, subs: tuple[Formula, ...], atom: AtomFn, n: int, dt: float
) -> tuple[Bounds, tuple[Bounds, ...]] | None:
    """Robustness intervals of ``formula`` and its sub-tasks ``subs`` over every
    continuation of ``n`` samples to the horizon (missing samples ±inf); ``None`` when the
    ``n`` samples cover it (the intervals are then the robustness itself)."""
    total = samples_needed(formula, dt)
    if n >= total:
        return None
    ext = padded(atom, n, total)
    whole = robustness_bounds(formula, ext, total, dt, n)
    if len(subs) == 1:
        return whole, (whole,)
    return whole, tuple(robustness_bounds(s, ext, total, dt, n) for s in subs)


def avoidance_crossings(
    subs: tuple[Formula, ...],
    atom: AtomFn,
    t: np.ndarray,
    xy: np.ndarray,
    regions: Any,
    dt: float,
) -> list[dict[str, Any]]:
    """Segments that cross a region the top-level sub-tasks ``subs`` forbid over a window
    (:mod:`stlctl.avoidance`)."""
    n = len(t)

    def signal(f: Formula) -> np.ndarray:
        return robustness_signal(f, atom, n, dt)

    found = forbiddings(subs, dt, signal)
    return crossings(found, t, lambda name: (xy, regions[name])) if found else []


def monitored_formula(mission: Mission, dt: float) -> Formula:
    """The mission's formula at the trajectory's period (re-parsed when it differs from tau)."""
    if abs(dt - mission.tau) <= UNIFORM_RTOL * mission.tau:
        return mission.formula
    from stlctl.stl.parser import parse

    return parse(mission.spec, regions=list(mission.regions), tau=dt)


def _collisions(
    mission: Mission, t: np.ndarray, a: np.ndarray, b: np.ndarray
) -> list[dict[str, Any]]:
    """``{segment, t, obstacle}`` of every segment that hits an obstacle (module doc).

    Circles are judged exactly against every segment; polygons only against the segments whose
    bounding box grown by the radius meets theirs (an STRtree of the polygons' boxes): no
    polygon farther than that can be within the radius, so the verdict is the same as testing
    every pair, at the cost of the pairs that are near."""
    r = float(mission.robot.radius)
    same = np.all(a == b, axis=1)
    found: list[tuple[int, int]] = []
    polys: list[int] = []
    for j, obs in enumerate(mission.obstacles):
        if obs.kind != "circle":
            polys.append(j)
            continue
        assert obs.center is not None and obs.radius is not None
        dist = point_segment_distance(np.asarray(obs.center, dtype=float), a, b)
        found.extend((int(k), j) for k in np.flatnonzero(dist < obs.radius + r))
    if polys:
        hits = _polygon_hits([mission.obstacles[j].geom for j in polys], a, b, same, r)
        found.extend((k, polys[i]) for k, i in hits)
    found.sort()
    return [{"segment": k, "t": float(t[k]), "obstacle": j} for k, j in found]


def _polygon_hits(
    geoms: list[Any], a: np.ndarray, b: np.ndarray, same: np.ndarray, r: float
) -> list[tuple[int, int]]:
    """``(segment, polygon)`` pairs that collide: with ``r > 0`` distance ``< r``, else the
    segment enters the polygon's interior (a held point: lies in it)."""
    paths = np.empty(len(a), dtype=object)
    if (~same).any():
        paths[~same] = segments(a[~same], b[~same])
    if same.any():
        paths[same] = shapely.points(a[same])
    lo, hi = np.minimum(a, b) - r, np.maximum(a, b) + r
    seg, poly = shapely.STRtree(geoms).query(shapely.box(lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1]))
    obs = np.asarray(geoms, dtype=object)[poly]
    if r > 0:
        hit = shapely.distance(obs, paths[seg]) < r
    else:
        point = same[seg]
        hit = np.empty(len(seg), dtype=bool)
        lines = paths[seg[~point]]
        hit[~point] = shapely.intersects(obs[~point], lines) & ~shapely.touches(obs[~point], lines)
        xy = a[seg[point]]
        hit[point] = shapely.contains_xy(obs[point], xy[:, 0], xy[:, 1])
    return [(int(k), int(i)) for k, i in zip(seg[hit], poly[hit], strict=True)]


def _outside(mission: Mission, t: np.ndarray, a: np.ndarray, b: np.ndarray) -> list[dict]:
    """Segments that leave the workspace, or whose footprint does: with ``radius > 0`` the
    segment's exact distance to the workspace boundary (reflex corners included) must be at
    least the radius."""
    ws = mission.workspace.geom
    grown = ws.buffer(WORKSPACE_TOL, join_style="mitre") if WORKSPACE_TOL > 0 else ws
    inside = segment_inside(grown, a, b)
    r = float(mission.robot.radius)
    clearance = np.full(len(a), np.inf)
    if r > 0:
        same = np.all(a == b, axis=1)
        geoms = np.empty(len(a), dtype=object)
        if (~same).any():
            geoms[~same] = segments(a[~same], b[~same])
        if same.any():
            geoms[same] = shapely.points(a[same])
        clearance = shapely.distance(ws.boundary, geoms)
        inside &= clearance >= r - WORKSPACE_TOL
    out = []
    for k in np.flatnonzero(~inside):
        row: dict[str, Any] = {"segment": int(k), "t": float(t[k])}
        if r > 0:
            row["clearance"] = round(float(clearance[k]), 9)
        out.append(row)
    return out


def _bounds(
    model: Dynamics, t: np.ndarray, states: np.ndarray, u: np.ndarray
) -> list[dict[str, Any]]:
    """Every sample outside the model's bounds: a control (``input``) or, with whole states,
    a bounded state (``state``: a double integrator's velocities)."""
    out: list[dict[str, Any]] = []
    lo, hi = model.control_bounds()
    cols: list[tuple[str, str, np.ndarray, float, float]] = [
        ("input", name, u[:, c], lo[c], hi[c]) for c, name in enumerate(model.control_names)
    ]
    if states.shape[1] == model.n_state:
        slo, shi = model.state_bounds()
        cols += [
            ("state", name, states[:, c], slo[c], shi[c])
            for c, name in enumerate(model.state_names)
            if np.isfinite(slo[c]) or np.isfinite(shi[c])
        ]
    for kind, name, vals, a, b in cols:
        for k in np.flatnonzero((vals < a - BOUND_TOL) | (vals > b + BOUND_TOL)):
            out.append(
                {
                    "step": int(k),
                    "t": float(t[k]),
                    kind: name,
                    "value": float(vals[k]),
                    "bounds": [float(a), float(b)],
                }
            )
    out.sort(key=lambda v: (v["step"], v.get("input", ""), v.get("state", "")))
    return out


def _wrap(x: np.ndarray) -> np.ndarray:
    """Angles wrapped to (-pi, pi]."""
    return np.pi - np.mod(np.pi - x, 2.0 * np.pi)


def dynamics_residual(
    states: np.ndarray, controls: np.ndarray, tau: float, model: Dynamics | None = None
) -> np.ndarray:
    """``(N-1, NS)`` residual of the model's step (the unicycle's eq. 23 by default:
    ``x_{k+1} - x_k - tau*[v cos th, v sin th, w]``).

    A heading column is wrapped to (-pi, pi] so that headings written modulo 2*pi pass
    (:meth:`stlctl.robots.base.Dynamics.residual`).
    """
    if model is None:
        return unicycle.residual(states, controls, tau)
    return model.residual(states, controls, tau)


def _as_array(x: Any, name: str, shapes: str) -> np.ndarray:
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise TrajectoryError(f"'{name}' must be numbers with shape {shapes}") from None
    return arr


def _arrays(
    t: Any, states: Any, controls: Any, model: Dynamics
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """``t`` ``(N,)``, ``states`` ``(N, 2|NS)`` and ``controls`` ``(N-1, NC)`` (or ``None``) as
    finite float arrays; TrajectoryError naming the array, the sample and the column."""
    ns, nc = model.n_state, model.n_control
    widths = sorted({2, ns})
    shapes = " or ".join(f"(N, {w})" for w in widths)
    t = _as_array(t, "t", "(N,)")
    states = _as_array(states, "states", shapes)
    if t.ndim != 1:
        raise TrajectoryError(f"'t' must have shape (N,), got {t.shape}")
    n = len(t)
    if states.ndim != 2 or states.shape[1] not in widths or len(states) != n:
        want = " or ".join(f"({n}, {w})" for w in widths)
        raise TrajectoryError(
            f"'states' must have shape {want} to match t (the {model.name}'s "
            f"[{', '.join(model.state_names)}] or positions), got {states.shape}"
        )
    bad = np.argwhere(~np.isfinite(states))
    if len(bad):
        i, j = (int(v) for v in bad[0])
        raise TrajectoryError(f"sample {i}: {model.state_names[j]} is not a finite number")
    if controls is None:
        return t, states, None
    u = _as_array(controls, "controls", f"({n - 1}, {nc})")
    if u.shape != (n - 1, nc) and not (n == 1 and u.size == 0):
        raise TrajectoryError(
            f"'controls' must have shape ({n - 1}, {nc}) (the {model.name}'s "
            f"[{', '.join(model.control_names)}]), got {u.shape}"
        )
    u = u.reshape(n - 1, nc)
    bad = np.argwhere(~np.isfinite(u))
    if len(bad):
        i, j = (int(v) for v in bad[0])
        raise TrajectoryError(f"control {i}: {model.control_names[j]} is not a finite number")
    return t, states, u


def subtask_robustness(
    formula: Formula, subs: tuple[Formula, ...], atom: AtomFn, n: int, dt: float
) -> tuple[float, tuple[tuple[str, float], ...]]:
    """Robustness at ``t = 0`` of ``formula`` and ``(text, robustness)`` of its top-level
    sub-tasks ``subs`` (the formula itself when it has one)."""
    rho = float(robustness_signal(formula, atom, n, dt)[0])
    if len(subs) == 1:
        return rho, ((format_formula(formula), rho),)
    return rho, tuple(
        (format_formula(s), float(robustness_signal(s, atom, n, dt)[0])) for s in subs
    )


def _control_findings(
    mission: Mission, t: np.ndarray, states: np.ndarray, u: np.ndarray, dt: float
) -> tuple[list[dict[str, Any]], float | None, float, list[str]]:
    """Bound violations, the model's step residual (``None`` with positions only), the start
    error and the notes they call for."""
    model = mission.robot.dynamics
    s0 = model.x0
    diff = states[0] - s0[: states.shape[1]]
    full = states.shape[1] == model.n_state
    if full and model.heading is not None:
        diff[model.heading] = _wrap(diff[model.heading : model.heading + 1])[0]
    start = float(np.max(np.abs(diff)))
    found = _bounds(model, t, states, u)
    if not full:
        return found, None, start, [_no_state(model)]
    dyn = float(np.max(np.abs(model.residual(states, u, dt)))) if len(t) > 1 else 0.0
    return found, dyn, start, []


_NO_HEADING = "dynamics not checked: the states have no heading (theta)"


def _no_state(model: Dynamics) -> str:
    """The note for a trajectory of positions only."""
    if model.heading is not None and model.n_state == 3:
        return _NO_HEADING
    rest = ", ".join(model.state_names[2:])
    return f"dynamics not checked: the states have positions only (no {rest})"


def check_trajectory(
    mission: Mission,
    t: np.ndarray,
    states: np.ndarray,
    controls: np.ndarray | None = None,
) -> CheckResult:
    """Judge a trajectory against a mission (design §5 ``check``, decision 7 self-check).

    ``t``: ``(N,)`` uniform times from 0; ``states``: ``(N, 2)`` positions or ``(N, NS)``
    the robot model's states (the unicycle's ``[x, y, theta]``); ``controls``: ``(N-1, NC)``
    its controls (``[v, omega]``) or ``None``.  Robustness is monitored at the trajectory's
    own period; satisfied means robustness >= 0, no collision, inside the workspace, no
    avoided region crossed between samples and, where given, controls (and bounded states)
    in bounds, the model's step followed (eq. 23 for the unicycle) and the start matched; a
    trajectory that stops before the horizon is ``inconclusive`` when the missing samples
    decide the spec (module doc).
    """
    t, states, u = _arrays(t, states, controls, mission.robot.dynamics)
    n = len(t)
    dt = sample_period(t) or mission.tau
    notes: list[str] = []
    if abs(dt - mission.tau) > UNIFORM_RTOL * mission.tau:
        notes.append(
            f"trajectory period {dt:g} differs from the mission's tau {mission.tau:g}; "
            "the spec is monitored at the trajectory's period"
        )
    formula = monitored_formula(mission, dt)
    xy = states[:, :2]
    atom = atom_signals_from_regions(mission.regions, xy)
    subs = top_level_subtasks(formula)
    rho, subtasks = subtask_robustness(formula, subs, atom, n, dt)
    intervals = spec_bounds(formula, subs, atom, n, dt)
    avoid = avoidance_crossings(subs, atom, t, xy, mission.regions, dt) if n > 1 else []
    a, b = (xy[:-1], xy[1:]) if n > 1 else (xy, xy)
    bounds: list[dict[str, Any]] = []
    dyn: float | None = None
    start: float | None = None
    if u is not None:
        bounds, dyn, start, more = _control_findings(mission, t, states, u, dt)
        notes.extend(more)
    h = float(horizon(formula))
    duration = float(dt * (n - 1))
    if duration < h - 1e-9 * max(1.0, h):
        notes.append(
            f"the trajectory ends at t = {duration:g} s before the spec's horizon {h:g} s: "
            "the verdict counts the missing samples as unknown"
        )
    result = CheckResult(
        satisfied=False,
        robustness=rho,
        subtasks=subtasks,
        collisions=tuple(_collisions(mission, t, a, b)),
        moving_collisions=tuple(
            moving_hits(mission.moving_obstacles, t, xy, float(mission.robot.radius))
        ),
        avoidance=tuple(avoid),
        outside_workspace=tuple(_outside(mission, t, a, b)),
        bound_violations=tuple(bounds),
        dynamics_error=dyn,
        start_error=start,
        tau=float(dt),
        n_samples=n,
        spec=str(formula),
        horizon=h,
        duration=duration,
        notes=tuple(notes),
        bounds=None if intervals is None else intervals[0],
        subtask_bounds=() if intervals is None else intervals[1],
    )
    return replace(result, satisfied=result.verdict == "satisfied")


def self_check(
    mission: Mission, t: np.ndarray, states: np.ndarray, controls: np.ndarray | None = None
) -> CheckResult:
    """``solve``'s self-check (design decision 7): exactly :func:`check_trajectory` on the
    same mission, so ``solve`` judges what ``stlctl check`` judges, every moving obstacle of
    the mission included, known or revealed (``solve`` plans around them all, design §1)."""
    return check_trajectory(mission, t, states, controls)


__all__ = [
    "BOUND_TOL",
    "DYNAMICS_TOL",
    "FORMAT",
    "START_TOL",
    "VERDICTS",
    "WORKSPACE_TOL",
    "CheckResult",
    "Verdict",
    "check_trajectory",
    "dynamics_residual",
    "first_step",
    "sample_period",
    "samples_needed",
    "self_check",
    "spec_bounds",
    "subtask_robustness",
    "top_level_subtasks",
]
