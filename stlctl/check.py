"""Judging a trajectory: STL robustness, collisions, workspace, input bounds, dynamics (eq. 23).

:func:`check_trajectory` works on arrays (the pipeline's self-check, DESIGN decision 7);
:func:`load_trajectory` reads the files ``stlctl check`` accepts (DESIGN §4): a
``trajectory.json`` (``format: "stlctl.trajectory/1"``), a JSON list of ``t, x, y[, theta]``
rows, or a CSV with that header.

Decisions:

- **Sampling.** ``t`` must start at 0 and be uniform (relative tolerance 1e-6); the monitor uses
  the trajectory's own period.  When it differs from the mission's tau the spec is re-parsed
  with it, so bounds are rounded per Assumption 1.
- **Collision.** The robot moves in straight segments ``p_k -> p_{k+1}`` (DESIGN decision 3).
  With ``radius > 0`` a segment collides when its distance to an obstacle is ``< radius``
  (touching the grown obstacle is allowed); with ``radius == 0`` when it enters the obstacle's
  *interior* (running along or touching the boundary is not a collision).  Circles are exact.
- **Workspace.** Every segment must lie in the workspace (boundary included, tolerance
  :data:`WORKSPACE_TOL`), and with ``radius > 0`` so must the footprint: the segment's exact
  distance to the workspace boundary is at least the radius (a reflex corner is a point of the
  boundary, so passing it closer than the radius is a collision with the wall).
- **Inputs and dynamics** (only with controls): bounds within :data:`BOUND_TOL`, the residual
  of eq. (23) ``x+ - x - tau*[v cos th, v sin th, w]`` within :data:`DYNAMICS_TOL` (heading
  residual wrapped to (-pi, pi]), the first state within :data:`START_TOL` of the start.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import stat
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from stlctl.errors import MissionError, StlctlWarning, TrajectoryError
from stlctl.geometry import segment_inside, segments
from stlctl.jsonnum import json_number
from stlctl.mission import Mission
from stlctl.stl.ast import And, Formula, horizon
from stlctl.stl.robustness import atom_signals_from_regions, robustness_signal

FORMAT = "stlctl.trajectory/1"
BOUND_TOL = 1e-7
DYNAMICS_TOL = 1e-6
START_TOL = 1e-6
UNIFORM_RTOL = 1e-6
WORKSPACE_TOL = 1e-7
COLUMNS = ("t", "x", "y", "theta")


@dataclass(frozen=True)
class CheckResult:
    """The verdict on one trajectory (DESIGN §4/§5 ``check``).

    ``robustness`` is at ``t = 0``; ``subtasks`` are ``(spec, robustness)`` for the children of
    a top-level ``&`` (else the whole formula); ``collisions`` hold ``{segment, t, obstacle}``
    (segment ``k`` runs from sample ``k`` to ``k+1``, ``t`` its start time, ``obstacle`` the
    0-based index in the mission); ``outside_workspace`` ``{segment, t}``;
    ``bound_violations`` ``{step, t, input, value, bounds}``; ``dynamics_error`` the largest
    absolute residual of eq. (23) and ``start_error`` the largest deviation of the first
    state from the robot's start (both ``None`` without controls).
    """

    satisfied: bool
    robustness: float
    subtasks: tuple[tuple[str, float], ...]
    collisions: tuple[dict[str, Any], ...]
    outside_workspace: tuple[dict[str, Any], ...]
    bound_violations: tuple[dict[str, Any], ...]
    dynamics_error: float | None
    start_error: float | None
    tau: float
    n_samples: int
    spec: str = ""
    horizon: float = 0.0
    duration: float = 0.0
    notes: tuple[str, ...] = field(default_factory=tuple)

    @property
    def covers_horizon(self) -> bool:
        """Whether the trajectory lasts as long as the spec looks ahead (else windows are cut)."""
        return self.duration >= self.horizon - 1e-9 * max(1.0, self.horizon)

    @property
    def reasons(self) -> list[str]:
        """Why the trajectory is not satisfying (empty when it is)."""
        out: list[str] = []
        if not self.robustness >= 0:
            out.append(f"spec violated (robustness {self.robustness:.6g} < 0)")
        if self.collisions:
            obs = sorted({c["obstacle"] for c in self.collisions})
            out.append(
                f"{len(self.collisions)} segment(s) collide with obstacle(s) "
                + ", ".join(map(str, obs))
            )
        if self.outside_workspace:
            out.append(
                f"{len(self.outside_workspace)} segment(s) leave the workspace"
                + (" (the robot's footprint)" if "clearance" in self.outside_workspace[0] else "")
            )
        if self.bound_violations:
            out.append(f"{len(self.bound_violations)} input bound violation(s)")
        if self.dynamics_error is not None and self.dynamics_error > DYNAMICS_TOL:
            out.append(f"states do not follow eq. (23) (residual {self.dynamics_error:.3g})")
        if self.start_error is not None and self.start_error > START_TOL:
            out.append(f"first state is {self.start_error:.3g} away from the robot's start")
        return out

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (``±inf`` robustness as ``"Infinity"``/``"-Infinity"``)."""
        return {
            "satisfied": self.satisfied,
            "robustness": json_number(self.robustness),
            "spec": self.spec,
            "subtasks": [
                {"spec": s, "robustness": json_number(r), "satisfied": bool(r >= 0)}
                for s, r in self.subtasks
            ],
            "collisions": [dict(c) for c in self.collisions],
            "outside_workspace": [dict(c) for c in self.outside_workspace],
            "bound_violations": [dict(c) for c in self.bound_violations],
            "dynamics_error": self.dynamics_error,
            "start_error": self.start_error,
            "tau": self.tau,
            "n_samples": self.n_samples,
            "duration": self.duration,
            "horizon": self.horizon,
            "covers_horizon": self.covers_horizon,
            "reasons": self.reasons,
            "notes": list(self.notes),
        }


# --------------------------------------------------------------------------------------------
# sampling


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
    d = np.diff(t)
    bad = np.flatnonzero(d <= 0)
    if len(bad):
        i = int(bad[0]) + 1
        raise TrajectoryError(
            f"{label(i)}: t = {t[i]:g} does not increase (previous t = {t[i - 1]:g})"
        )
    first = float(t[1] - t[0])  # the first step sets the period, later rows are judged by it
    if abs(t[0]) > UNIFORM_RTOL * first:
        raise TrajectoryError(f"{label(0)}: t must start at 0, got {t[0]:g}")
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


def _monitored_formula(mission: Mission, dt: float) -> Formula:
    """The mission's formula at the trajectory's period (re-parsed when it differs from tau)."""
    if abs(dt - mission.tau) <= UNIFORM_RTOL * mission.tau:
        return mission.formula
    from stlctl.stl.parser import parse

    return parse(mission.spec, regions=list(mission.regions), tau=dt)


def _collisions(
    mission: Mission, t: np.ndarray, a: np.ndarray, b: np.ndarray
) -> list[dict[str, Any]]:
    r = float(mission.robot.radius)
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    same = np.all(a == b, axis=1)
    found: list[tuple[int, int]] = []
    for j, obs in enumerate(mission.obstacles):
        if obs.kind == "circle":
            assert obs.center is not None and obs.radius is not None
            dist = _point_segment_distance(np.asarray(obs.center, dtype=float), a, b)
            hit = dist < obs.radius + r
        elif r > 0:
            hit = shapely.distance(obs.geom, lines) < r
            if same.any():
                pts = shapely.points(a[same])
                hit[same] = shapely.distance(obs.geom, pts) < r
        else:
            hit = shapely.intersects(obs.geom, lines) & ~shapely.touches(obs.geom, lines)
            if same.any():
                hit[same] = shapely.contains_xy(obs.geom, a[same, 0], a[same, 1])
        found.extend((int(k), j) for k in np.flatnonzero(hit))
    found.sort()
    return [{"segment": k, "t": float(t[k]), "obstacle": j} for k, j in found]


def _point_segment_distance(c: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = b - a
    L2 = np.einsum("ij,ij->i", d, d)
    s = np.where(L2 > 0, np.einsum("ij,ij->i", c - a, d) / np.where(L2 > 0, L2, 1.0), 0.0)
    closest = a + np.clip(s, 0.0, 1.0)[:, None] * d
    return np.hypot(closest[:, 0] - c[0], closest[:, 1] - c[1])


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


def _bounds(mission: Mission, t: np.ndarray, u: np.ndarray) -> list[dict[str, Any]]:
    out: list[dict[str, Any]] = []
    for col, name, (lo, hi) in ((0, "v", mission.robot.v), (1, "omega", mission.robot.omega)):
        vals = u[:, col]
        for k in np.flatnonzero((vals < lo - BOUND_TOL) | (vals > hi + BOUND_TOL)):
            out.append(
                {
                    "step": int(k),
                    "t": float(t[k]),
                    "input": name,
                    "value": float(vals[k]),
                    "bounds": [float(lo), float(hi)],
                }
            )
    out.sort(key=lambda v: (v["step"], v["input"]))
    return out


def _wrap(x: np.ndarray) -> np.ndarray:
    """Angles wrapped to (-pi, pi]."""
    return np.pi - np.mod(np.pi - x, 2.0 * np.pi)


def dynamics_residual(states: np.ndarray, controls: np.ndarray, tau: float) -> np.ndarray:
    """``(N-1, 3)`` residual of eq. (23): ``x_{k+1} - x_k - tau*[v cos th, v sin th, w]``.

    The heading column is wrapped to (-pi, pi] so that headings written modulo 2*pi pass.
    """
    x, y, th = states[:-1, 0], states[:-1, 1], states[:-1, 2]
    v, w = controls[:, 0], controls[:, 1]
    pred = np.c_[x + tau * v * np.cos(th), y + tau * v * np.sin(th), th + tau * w]
    res = states[1:] - pred
    res[:, 2] = _wrap(res[:, 2])
    return res


def _as_array(x: Any, name: str, shapes: str) -> np.ndarray:
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise TrajectoryError(f"'{name}' must be numbers with shape {shapes}") from None
    return arr


def check_trajectory(
    mission: Mission,
    t: np.ndarray,
    states: np.ndarray,
    controls: np.ndarray | None = None,
) -> CheckResult:
    """Judge a trajectory against a mission (DESIGN §5 ``check``, decision 7 self-check).

    ``t``: ``(N,)`` uniform times from 0; ``states``: ``(N, 2)`` positions or ``(N, 3)``
    ``[x, y, theta]``; ``controls``: ``(N-1, 2)`` ``[v, omega]`` or ``None``.  Robustness is
    monitored at the trajectory's own period; satisfied means robustness >= 0, no collision,
    inside the workspace and, where given, inputs in bounds, eq. (23) followed and the start
    matched.
    """
    t = _as_array(t, "t", "(N,)")
    states = _as_array(states, "states", "(N, 2) or (N, 3)")
    if t.ndim != 1:
        raise TrajectoryError(f"'t' must have shape (N,), got {t.shape}")
    n = len(t)
    if states.ndim != 2 or states.shape[1] not in (2, 3) or len(states) != n:
        raise TrajectoryError(
            f"'states' must have shape ({n}, 2) or ({n}, 3) to match t, got {states.shape}"
        )
    bad = np.argwhere(~np.isfinite(states))
    if len(bad):
        i, j = (int(v) for v in bad[0])
        raise TrajectoryError(f"sample {i}: {COLUMNS[j + 1]} is not a finite number")
    u: np.ndarray | None = None
    if controls is not None:
        u = _as_array(controls, "controls", f"({n - 1}, 2)")
        if u.shape != (n - 1, 2) and not (n == 1 and u.size == 0):
            raise TrajectoryError(f"'controls' must have shape ({n - 1}, 2), got {u.shape}")
        u = u.reshape(n - 1, 2)
        bad = np.argwhere(~np.isfinite(u))
        if len(bad):
            i, j = (int(v) for v in bad[0])
            raise TrajectoryError(f"control {i}: {('v', 'omega')[j]} is not a finite number")
    dt = sample_period(t) or mission.tau
    notes: list[str] = []
    if abs(dt - mission.tau) > UNIFORM_RTOL * mission.tau:
        notes.append(
            f"trajectory period {dt:g} differs from the mission's tau {mission.tau:g}; "
            "the spec is monitored at the trajectory's period"
        )
    formula = _monitored_formula(mission, dt)

    xy = states[:, :2]
    atom = atom_signals_from_regions(mission.regions, xy)
    rho = float(robustness_signal(formula, atom, n, dt)[0])
    subs = top_level_subtasks(formula)
    if len(subs) == 1:
        subtasks = ((str(formula), rho),)
    else:
        subtasks = tuple((str(s), float(robustness_signal(s, atom, n, dt)[0])) for s in subs)

    a, b = (xy[:-1], xy[1:]) if n > 1 else (xy, xy)
    collisions = _collisions(mission, t, a, b)
    outside = _outside(mission, t, a, b)

    bounds: list[dict[str, Any]] = []
    dyn: float | None = None
    start: float | None = None
    if u is not None:
        bounds = _bounds(mission, t, u)
        s0 = np.asarray(mission.robot.start, dtype=float)
        diff = states[0] - s0[: states.shape[1]]
        if len(diff) == 3:
            diff[2] = _wrap(diff[2:3])[0]
        start = float(np.max(np.abs(diff)))
        if states.shape[1] == 3:
            dyn = float(np.max(np.abs(dynamics_residual(states, u, dt)))) if n > 1 else 0.0
        else:
            notes.append("dynamics not checked: the states have no heading (theta)")

    h = float(horizon(formula))
    duration = float(dt * (n - 1))
    if duration < h - 1e-9 * max(1.0, h):
        notes.append(
            f"the trajectory ends at t = {duration:g} s before the spec's horizon {h:g} s: "
            "windows past the end are cut"
        )
    result = CheckResult(
        satisfied=False,
        robustness=rho,
        subtasks=subtasks,
        collisions=tuple(collisions),
        outside_workspace=tuple(outside),
        bound_violations=tuple(bounds),
        dynamics_error=dyn,
        start_error=start,
        tau=float(dt),
        n_samples=n,
        spec=str(formula),
        horizon=h,
        duration=duration,
        notes=tuple(notes),
    )
    return replace(result, satisfied=not result.reasons)


# --------------------------------------------------------------------------------------------
# files


Loaded = tuple[Mission, np.ndarray, np.ndarray, np.ndarray | None]


def load_trajectory(path: Path | str, mission: Mission | None = None) -> Loaded:
    """Read a trajectory file -> ``(mission, t (N,), states (N,2|3), controls (N-1,2) | None)``.

    Accepts ``trajectory.json`` (``format: "stlctl.trajectory/1"``, mission embedded unless
    ``mission`` is given, which overrides it), a JSON list of rows (``{"t", "x", "y"[,
    "theta"]}`` dicts or ``[t, x, y(, theta)]`` lists) or a CSV with a ``t,x,y[,theta]``
    header (any column order, extra columns ignored with a warning); those two need
    ``mission``.  Every malformed file raises :class:`TrajectoryError` naming the file, the
    row/key/column and what was expected.
    """
    path = Path(path)
    name = str(path)
    text = _read_text(path)
    if not text.strip():
        raise TrajectoryError(f"{name}: the file is empty; expected a trajectory (JSON or CSV)")
    suffix = path.suffix.lower()
    is_json = suffix == ".json" or (suffix != ".csv" and text.lstrip()[:1] in ("{", "["))
    if not is_json:
        t, states = _read_csv(text, name)
        return _need_mission(mission, name, "a CSV file"), t, states, None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise TrajectoryError(f"{name}:{exc.lineno}:{exc.colno}: invalid JSON: {exc.msg}") from None
    if isinstance(data, list):
        t, states = _read_rows(data, name)
        return _need_mission(mission, name, "a JSON list of rows"), t, states, None
    if isinstance(data, dict):
        return _read_trajectory_object(data, name, mission)
    raise TrajectoryError(
        f"{name}: expected a JSON object (stlctl.trajectory/1) or a list of rows, got {_what(data)}"
    )


MAX_FILE_BYTES = 1 << 30
"""Largest trajectory file ``check`` reads (1 GiB): ``/dev/zero`` must not eat the memory."""


def _read_text(path: Path) -> str:
    name = str(path)
    try:
        with path.open("rb") as fh:
            mode = os.fstat(fh.fileno()).st_mode
            if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
                raise TrajectoryError(f"{name}: is a device; expected a trajectory file")
            raw = fh.read(MAX_FILE_BYTES + 1)
        if len(raw) > MAX_FILE_BYTES:
            raise TrajectoryError(
                f"{name}: larger than {MAX_FILE_BYTES >> 20} MiB; expected a trajectory file"
            )
    except FileNotFoundError:
        raise TrajectoryError(f"{name}: no such file; expected a trajectory file") from None
    except IsADirectoryError:
        raise TrajectoryError(f"{name}: is a directory; expected a trajectory file") from None
    except OSError as exc:
        raise TrajectoryError(f"{name}: cannot be read ({exc.strerror or exc})") from None
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise TrajectoryError(f"{name}: not UTF-8 text (bad byte at offset {exc.start})") from None


def _need_mission(mission: Mission | None, name: str, what: str) -> Mission:
    if mission is None:
        raise TrajectoryError(
            f"{name}: {what} carries no mission; --mission M.yaml is needed to judge it"
        )
    return mission


def _what(v: Any) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return f"a boolean ({str(v).lower()})"
    if isinstance(v, str):
        return f"a string ({v[:20]!r})"
    if isinstance(v, list):
        return f"a list of {len(v)}"
    if isinstance(v, dict):
        return "an object"
    return f"{type(v).__name__} {v!r}"


def _num(v: Any, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise TrajectoryError(f"{where}: expected a number, got {_what(v)}")
    x = float(v)
    if not math.isfinite(x):
        raise TrajectoryError(f"{where}: expected a finite number, got {v}")
    return x


def _matrix(v: Any, name: str, key: str, widths: Sequence[int], rows: int | None) -> np.ndarray:
    """``data[key]``: a list of equal-length numeric rows (length one of ``widths``)."""
    where = f"{name} at '{key}'"
    if not isinstance(v, list):
        raise TrajectoryError(f"{where}: expected a list of rows, got {_what(v)}")
    if rows is not None and len(v) != rows:
        raise TrajectoryError(f"{where}: expected {rows} rows, got {len(v)}")
    out: list[list[float]] = []
    width: int | None = None
    want = " or ".join(map(str, widths))
    for i, row in enumerate(v):
        if not isinstance(row, list):
            raise TrajectoryError(
                f"{name} at '{key}[{i}]': expected a list of {want} numbers, got {_what(row)}"
            )
        if width is None:
            if len(row) not in widths:
                raise TrajectoryError(
                    f"{name} at '{key}[{i}]': expected {want} numbers, got {len(row)}"
                )
            width = len(row)
        elif len(row) != width:
            raise TrajectoryError(
                f"{name} at '{key}[{i}]': expected {width} numbers like the rows before, "
                f"got {len(row)}"
            )
        out.append([_num(x, f"{name} at '{key}[{i}][{j}]'") for j, x in enumerate(row)])
    return np.asarray(out, dtype=float).reshape(len(out), width or widths[0])


def _read_trajectory_object(data: dict[str, Any], name: str, mission: Mission | None) -> Loaded:
    fmt = data.get("format")
    if "format" not in data:
        raise TrajectoryError(f"{name}: missing key 'format'; expected '{FORMAT}'")
    if fmt != FORMAT:
        raise TrajectoryError(f"{name} at 'format': unsupported {_what(fmt)}; expected '{FORMAT}'")
    for key in ("tau", "t", "states"):
        if key not in data:
            raise TrajectoryError(f"{name}: missing key '{key}'")
    tau = _num(data["tau"], f"{name} at 'tau'")
    if tau <= 0:
        raise TrajectoryError(f"{name} at 'tau': expected a positive number, got {tau:g}")
    tv = data["t"]
    if not isinstance(tv, list) or not tv:
        raise TrajectoryError(
            f"{name} at 't': expected a non-empty list of numbers, got {_what(tv)}"
        )
    t = np.asarray([_num(x, f"{name} at 't[{i}]'") for i, x in enumerate(tv)])
    n = len(t)
    states = _matrix(data["states"], name, "states", (2, 3), n)
    controls = None
    if data.get("controls") is not None:
        controls = _matrix(data["controls"], name, "controls", (2,), n - 1)
    dt = sample_period(t, label=lambda i: f"{name} at 't[{i}]'")
    if dt is not None and abs(dt - tau) > UNIFORM_RTOL * tau:
        raise TrajectoryError(f"{name} at 'tau': {tau:g} does not match the period of 't' ({dt:g})")
    if mission is None:
        if data.get("mission") is None:
            raise TrajectoryError(
                f"{name}: no embedded 'mission'; --mission M.yaml is needed to judge it"
            )
        mission = _embedded_mission(data["mission"], name)
    return mission, t, states, controls


def _embedded_mission(data: Any, name: str) -> Mission:
    where = f"{name} (embedded 'mission')"
    if not isinstance(data, dict):
        raise TrajectoryError(f"{name} at 'mission': expected a mission object, got {_what(data)}")
    from stlctl.mission import load_mission

    try:
        return load_mission(data, source=where)
    except MissionError as exc:
        raise exc.located(where) from None


def _read_rows(rows: list[Any], name: str) -> tuple[np.ndarray, np.ndarray]:
    if not rows:
        raise TrajectoryError(f"{name}: the list of rows is empty; expected t, x, y[, theta] rows")
    width: int | None = None
    out: list[list[float]] = []
    extra: set[str] = set()
    for i, row in enumerate(rows):
        where = f"{name} at row {i}"
        if isinstance(row, dict):
            missing = [c for c in COLUMNS[:3] if c not in row]
            if missing:
                raise TrajectoryError(
                    f"{where}: missing key '{missing[0]}' (expected t, x, y[, theta])"
                )
            cols = [c for c in COLUMNS if c in row]
            extra |= set(row) - set(COLUMNS)
            vals = [_num(row[c], f"{where}, key '{c}'") for c in cols]
        elif isinstance(row, list):
            if len(row) not in (3, 4):
                raise TrajectoryError(
                    f"{where}: expected [t, x, y] or [t, x, y, theta], got {len(row)} values"
                )
            vals = [_num(x, f"{where}, {COLUMNS[j]}") for j, x in enumerate(row)]
        else:
            raise TrajectoryError(f"{where}: expected an object or a list, got {_what(row)}")
        if width is None:
            width = len(vals)
        elif len(vals) != width:
            raise TrajectoryError(
                f"{where}: has {len(vals)} values but the rows before have {width} "
                "(theta given in some rows only?)"
            )
        out.append(vals)
    if extra:
        warnings.warn(
            f"{name}: ignoring unknown keys " + ", ".join(f"'{k}'" for k in sorted(extra)),
            StlctlWarning,
            stacklevel=3,
        )
    arr = np.asarray(out, dtype=float)
    t = arr[:, 0]
    sample_period(t, label=lambda i: f"{name} at row {i}")
    return t, arr[:, 1:]


def _read_csv(text: str, name: str) -> tuple[np.ndarray, np.ndarray]:
    reader = csv.reader(io.StringIO(text))
    header: list[str] | None = None
    header_line = 0
    records: list[tuple[int, list[str]]] = []
    try:
        for fields in reader:
            line = reader.line_num
            if not fields or all(not f.strip() for f in fields):
                continue
            if fields[0].lstrip().startswith("#"):
                continue
            if header is None:
                header, header_line = [f.strip().lower() for f in fields], line
            else:
                records.append((line, fields))
    except csv.Error as exc:
        raise TrajectoryError(f"{name}:{reader.line_num}: malformed CSV: {exc}") from None
    if header is None:  # only blank fields and comments
        raise TrajectoryError(
            f"{name}: no header row; expected a CSV with a header t, x, y[, theta] and data rows"
        )
    if any(_is_number(h) for h in header):
        raise TrajectoryError(
            f"{name}:{header_line}: expected a header row naming the columns t, x, y[, theta], "
            f"got numbers"
        )
    index: dict[str, int] = {}
    for j, h in enumerate(header):
        if h in index:
            raise TrajectoryError(f"{name}:{header_line}: column '{h}' appears twice")
        index[h] = j
    missing = [c for c in COLUMNS[:3] if c not in index]
    if missing:
        raise TrajectoryError(
            f"{name}:{header_line}: missing column '{missing[0]}' (header: {','.join(header)}; "
            "expected t, x, y[, theta])"
        )
    extra = [h for h in header if h not in COLUMNS]
    if extra:
        warnings.warn(
            f"{name}: ignoring extra columns " + ", ".join(f"'{h}'" for h in extra),
            StlctlWarning,
            stacklevel=3,
        )
    cols = [c for c in COLUMNS if c in index]
    if not records:
        raise TrajectoryError(f"{name}: no data rows after the header")
    data = np.empty((len(records), len(cols)))
    for r, (line, fields) in enumerate(records):
        if len(fields) != len(header):
            raise TrajectoryError(
                f"{name}:{line}: expected {len(header)} fields like the header, got {len(fields)}"
            )
        for c, col in enumerate(cols):
            raw = fields[index[col]].strip()
            try:
                x = float(raw)
            except ValueError:
                raise TrajectoryError(
                    f"{name}:{line}, column '{col}': expected a number, got {raw!r}"
                ) from None
            if not math.isfinite(x):
                raise TrajectoryError(
                    f"{name}:{line}, column '{col}': expected a finite number, got {raw!r}"
                )
            data[r, c] = x
    lines = [line for line, _ in records]
    t = data[:, 0]
    sample_period(t, label=lambda i: f"{name}:{lines[i]}")
    return t, data[:, 1:]


def _is_number(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


__all__ = [
    "BOUND_TOL",
    "DYNAMICS_TOL",
    "FORMAT",
    "START_TOL",
    "WORKSPACE_TOL",
    "CheckResult",
    "check_trajectory",
    "dynamics_residual",
    "load_trajectory",
    "sample_period",
    "top_level_subtasks",
]
