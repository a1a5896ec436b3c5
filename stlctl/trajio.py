"""Trajectory files: the readers ``stlctl check`` uses and the ``trajectory.csv`` writer.

Formats read (design §4): a ``trajectory.json`` (``format: "stlctl.trajectory/1"``, mission
embedded), a JSON list of ``t, x, y[, theta]`` rows, or a CSV with a header naming the columns
``t, x, y[, theta][, v, omega]`` (any order, matched without case).  ``-`` reads standard input
(the format is told from the text).

Decisions:

- **Other headers.** ``columns`` (``--columns t=time,x=px,y=py,theta=yaw``) names the file's
  column (CSV) or key (JSON rows) for each of ours; the others keep their own names.
- **Controls in a CSV.** With both ``v`` and ``omega`` columns, rows ``0..N-2`` hold the input
  applied from that sample to the next; the last row's are not used (:func:`trajectory_csv`
  leaves them empty).  ``check`` then judges bounds and eq. (23) as for JSON.
- **Non-uniform timestamps** (CSV and JSON rows, with :func:`read_trajectory`'s ``resample``):
  the samples are resampled onto the mission's ``tau`` at ``t = k*tau`` for ``k = 0 ..
  floor(t_end/tau)`` by linear interpolation of ``x`` and ``y`` and of the *unwrapped* heading
  (``numpy.unwrap``, kept unwrapped), and a note says so.  Controls do not resample and are
  dropped (with a note).  The spec, collisions and workspace are then judged on the resampled
  samples and their segments; the speed check below uses the file's own samples.
  ``stlctl.trajectory/1`` files must be uniform (their ``tau`` says so).
- **Speed from positions** (:func:`fast_steps`, files without controls): a step whose distance
  over its duration exceeds ``v_max = max |v bounds|`` by more than :data:`SPEED_RTOL`.
"""

from __future__ import annotations

import csv
import difflib
import io
import json
import math
import os
import stat
import sys
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from stlctl.check import COLUMNS, FORMAT, UNIFORM_RTOL, sample_period
from stlctl.errors import MissionError, StlctlWarning, TrajectoryError
from stlctl.mission import Mission
from stlctl.mission.values import what as describe

CSV_COLUMNS = (*COLUMNS, "v", "omega")
"""The CSV columns read: ``t, x, y`` required, ``theta`` and the pair ``v, omega`` optional."""
SPEED_RTOL = 1e-4
"""Relative slack of :func:`fast_steps` (files from other tools print rounded numbers)."""
STDIN = "-"

Loaded = tuple[Mission, np.ndarray, np.ndarray, np.ndarray | None]


@dataclass(frozen=True)
class TrajectoryFile:
    """A trajectory as read: ``t (N,)``, ``states (N, 2|3)``, ``controls (N-1, 2) | None``.

    ``raw_t`` and ``raw_xy`` are the file's own samples (the same as ``t`` and ``states[:, :2]``
    unless the file was resampled); ``notes`` say what was done to the file.
    """

    mission: Mission
    t: np.ndarray
    states: np.ndarray
    controls: np.ndarray | None
    raw_t: np.ndarray
    raw_xy: np.ndarray
    name: str
    notes: tuple[str, ...] = field(default_factory=tuple)

    @property
    def resampled(self) -> bool:
        return len(self.raw_t) != len(self.t) or not np.array_equal(self.raw_t, self.t)

    def loaded(self) -> Loaded:
        return self.mission, self.t, self.states, self.controls


def load_trajectory(
    path: Path | str,
    mission: Mission | None = None,
    *,
    columns: Mapping[str, str] | None = None,
) -> Loaded:
    """Read a trajectory file -> ``(mission, t (N,), states (N,2|3), controls (N-1,2) | None)``.

    Accepts ``trajectory.json`` (``format: "stlctl.trajectory/1"``, mission embedded unless
    ``mission`` is given, which overrides it), a JSON list of rows (``{"t", "x", "y"[,
    "theta"]}`` dicts or ``[t, x, y(, theta)]`` lists) or a CSV with a ``t,x,y[,theta]``
    header (any column order, extra columns ignored with a warning); those two need
    ``mission``.  Timestamps must be uniform (see :func:`read_trajectory` to resample).  Every
    malformed file raises :class:`TrajectoryError` naming the file, the row/key/column and
    what was expected.
    """
    return read_trajectory(path, mission, columns=columns, resample=False).loaded()


def read_trajectory(
    path: Path | str,
    mission: Mission | None = None,
    *,
    columns: Mapping[str, str] | None = None,
    resample: bool = True,
) -> TrajectoryFile:
    """Read a trajectory file (``"-"``: standard input) into a :class:`TrajectoryFile`.

    As :func:`load_trajectory`, and non-uniform timestamps of CSV / JSON rows are resampled
    onto the mission's ``tau`` (module docstring) when ``resample``.
    """
    cols = _columns(columns)
    stdin = str(path) == STDIN
    name = "<stdin>" if stdin else str(path)
    text = _read_stdin() if stdin else _read_text(Path(path))
    if not text.strip():
        raise TrajectoryError(f"{name}: the file is empty; expected a trajectory (JSON or CSV)")
    suffix = "" if stdin else Path(path).suffix.lower()
    is_json = suffix == ".json" or (suffix != ".csv" and text.lstrip()[:1] in ("{", "["))
    controls: np.ndarray | None = None
    if not is_json:
        t, states, controls, labels = _read_csv(text, name, cols)
        what = "a CSV file"
    else:
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise TrajectoryError(
                f"{name}:{exc.lineno}:{exc.colno}: invalid JSON: {exc.msg}"
            ) from None
        if isinstance(data, dict):
            if columns:
                raise TrajectoryError(
                    f"{name}: --columns names CSV columns or JSON row keys; a {FORMAT} file "
                    "has fixed keys"
                )
            m, t, states, controls = _read_trajectory_object(data, name, mission)
            return TrajectoryFile(m, t, states, controls, t, states[:, :2], name)
        if not isinstance(data, list):
            raise TrajectoryError(
                f"{name}: expected a JSON object (stlctl.trajectory/1) or a list of rows, "
                f"got {describe(data)}"
            )
        t, states, labels = _read_rows(data, name, cols)
        what = "a JSON list of rows"
    m = _need_mission(mission, name, what)
    return _timed(m, t, states, controls, name, labels, resample=resample)


def _timed(
    mission: Mission,
    t: np.ndarray,
    states: np.ndarray,
    controls: np.ndarray | None,
    name: str,
    labels: Sequence[str],
    *,
    resample: bool,
) -> TrajectoryFile:
    """Uniform ``t`` as it is; otherwise resampled onto ``mission.tau`` (or refused)."""

    def label(i: int) -> str:
        return labels[i]

    if not resample or _uniform(t, label):
        sample_period(t, label=label)
        return TrajectoryFile(mission, t, states, controls, t, states[:, :2], name)
    tau = float(mission.tau)
    kmax = math.floor(float(t[-1]) / tau + 1e-6)
    grid = np.round(np.arange(kmax + 1) * tau, 12)
    cols = [np.interp(grid, t, states[:, 0]), np.interp(grid, t, states[:, 1])]
    if states.shape[1] == 3:
        cols.append(np.interp(grid, t, np.unwrap(states[:, 2])))
    steps = np.diff(t)
    notes = [
        f"timestamps are not uniform (steps {steps.min():.6g} to {steps.max():.6g} s): "
        f"resampled onto the mission's tau = {tau:g} s ({len(t)} -> {len(grid)} samples, "
        "linear interpolation of x, y"
        + (" and of the unwrapped theta)" if states.shape[1] == 3 else ")")
    ]
    if grid[-1] < t[-1] - 1e-9:
        notes.append(f"the last {t[-1] - grid[-1]:.6g} s (after t = {grid[-1]:g}) were dropped")
    if controls is not None:
        notes.append("controls dropped: they do not resample (bounds and eq. (23) not checked)")
    return TrajectoryFile(
        mission, grid, np.column_stack(cols), None, t, states[:, :2], name, tuple(notes)
    )


def _uniform(t: np.ndarray, label: Any) -> bool:
    """Whether ``t`` lies on ``i * (t[1] - t[0])`` (sample_period's test); errors for ``t``
    that is not finite, does not start at 0 or does not increase, resampled or not."""
    if len(t) < 2:
        return True
    d = np.diff(t)
    bad = np.flatnonzero(d <= 0)
    if len(bad):
        i = int(bad[0]) + 1
        raise TrajectoryError(
            f"{label(i)}: t = {t[i]:g} does not increase (previous t = {t[i - 1]:g})"
        )
    first = float(d[0])
    if abs(t[0]) > UNIFORM_RTOL * first:
        raise TrajectoryError(f"{label(0)}: t must start at 0, got {t[0]:g}")
    return bool(np.all(np.abs(t - first * np.arange(len(t))) <= UNIFORM_RTOL * first))


def fast_steps(mission: Mission, t: np.ndarray, xy: np.ndarray) -> list[dict[str, Any]]:
    """Steps ``k -> k+1`` faster than ``v_max`` (relative slack :data:`SPEED_RTOL`).

    ``{step, t, speed, v_max}`` each, ``speed = |p_{k+1} - p_k| / (t_{k+1} - t_k)``: what a
    file without controls shows of the input bound ``|v| <= v_max`` of eq. (5c).
    """
    t = np.asarray(t, dtype=float)
    xy = np.asarray(xy, dtype=float)[:, :2]
    if len(t) < 2:
        return []
    v_max = float(max(abs(mission.robot.v[0]), abs(mission.robot.v[1])))
    speed = np.hypot(*np.diff(xy, axis=0).T) / np.diff(t)
    return [
        {"step": int(k), "t": float(t[k]), "speed": float(speed[k]), "v_max": v_max}
        for k in np.flatnonzero(speed > v_max * (1.0 + SPEED_RTOL))
    ]


def trajectory_csv(t: np.ndarray, states: np.ndarray, controls: np.ndarray | None) -> str:
    """``trajectory.csv``: ``t,x,y,theta,v,omega``, one row per sample, numbers round-trip.

    Row ``k`` holds the state at ``t_k`` and the input applied from ``t_k`` to ``t_{k+1}``; the
    last row has no input, so its ``v`` and ``omega`` are empty.
    """
    t = np.asarray(t, dtype=float)
    s = np.asarray(states, dtype=float)
    u = None if controls is None else np.asarray(controls, dtype=float)
    lines = ["t,x,y,theta,v,omega"]
    for k in range(len(t)):
        row = [repr(round(float(t[k]), 12)), *(repr(float(x)) for x in s[k])]
        if s.shape[1] == 2:
            row.append("")
        row += ["", ""] if u is None or k >= len(u) else [repr(float(x)) for x in u[k]]
        lines.append(",".join(row))
    return "\n".join(lines) + "\n"


def parse_columns(text: str) -> dict[str, str]:
    """``"t=time,x=px,y=py"`` -> ``{"t": "time", ...}`` (TrajectoryError naming the item)."""
    out: dict[str, str] = {}
    for item in text.split(","):
        if not item.strip():
            continue
        ours, sep, theirs = item.partition("=")
        ours, theirs = ours.strip().lower(), theirs.strip()
        if not sep or not ours or not theirs:
            raise TrajectoryError(
                f"--columns: {item.strip()!r} is not NAME=COLUMN (e.g. t=time,x=px,y=py)"
            )
        if ours not in CSV_COLUMNS:
            close = difflib.get_close_matches(ours, CSV_COLUMNS, n=1)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            raise TrajectoryError(
                f"--columns: unknown name '{ours}' (expected {', '.join(CSV_COLUMNS)}){hint}"
            )
        if ours in out:
            raise TrajectoryError(f"--columns: '{ours}' is given twice")
        out[ours] = theirs
    return out


def _columns(columns: Mapping[str, str] | None) -> dict[str, str]:
    out = {c: c for c in CSV_COLUMNS}
    for k, v in (columns or {}).items():
        if k not in out:
            raise TrajectoryError(f"columns: unknown name '{k}' (expected {', '.join(out)})")
        out[k] = v
    taken: dict[str, str] = {}
    for ours, theirs in out.items():
        if theirs.lower() in taken:
            raise TrajectoryError(
                f"--columns: '{theirs}' is named for both {taken[theirs.lower()]} and {ours}"
            )
        taken[theirs.lower()] = ours
    return out


MAX_FILE_BYTES = 1 << 30
"""Largest trajectory file ``check`` reads (1 GiB): ``/dev/zero`` must not eat the memory."""


def _decode(raw: bytes, name: str) -> str:
    if len(raw) > MAX_FILE_BYTES:
        raise TrajectoryError(
            f"{name}: larger than {MAX_FILE_BYTES >> 20} MiB; expected a trajectory file"
        )
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise TrajectoryError(f"{name}: not UTF-8 text (bad byte at offset {exc.start})") from None


def _read_stdin() -> str:
    stream = getattr(sys.stdin, "buffer", None)
    if stream is None:  # a text stream without bytes underneath
        return sys.stdin.read(MAX_FILE_BYTES + 1)
    return _decode(stream.read(MAX_FILE_BYTES + 1), "<stdin>")


def _read_text(path: Path) -> str:
    name = str(path)
    try:
        with path.open("rb") as fh:
            mode = os.fstat(fh.fileno()).st_mode
            if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
                raise TrajectoryError(f"{name}: is a device; expected a trajectory file")
            raw = fh.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise TrajectoryError(f"{name}: no such file; expected a trajectory file") from None
    except IsADirectoryError:
        raise TrajectoryError(f"{name}: is a directory; expected a trajectory file") from None
    except OSError as exc:
        raise TrajectoryError(f"{name}: cannot be read ({exc.strerror or exc})") from None
    return _decode(raw, name)


def _need_mission(mission: Mission | None, name: str, what: str) -> Mission:
    if mission is None:
        raise TrajectoryError(
            f"{name}: {what} carries no mission; --mission M.yaml is needed to judge it"
        )
    return mission


def number(v: Any, where: str) -> float:
    """``v`` as a finite float, or a :class:`TrajectoryError` naming ``where``."""
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise TrajectoryError(f"{where}: expected a number, got {describe(v)}")
    x = float(v)
    if not math.isfinite(x):
        raise TrajectoryError(f"{where}: expected a finite number, got {v}")
    return x


def _matrix(v: Any, name: str, key: str, widths: Sequence[int], rows: int | None) -> np.ndarray:
    """``data[key]``: a list of equal-length numeric rows (length one of ``widths``)."""
    where = f"{name} at '{key}'"
    if not isinstance(v, list):
        raise TrajectoryError(f"{where}: expected a list of rows, got {describe(v)}")
    if rows is not None and len(v) != rows:
        raise TrajectoryError(f"{where}: expected {rows} rows, got {len(v)}")
    out: list[list[float]] = []
    width: int | None = None
    want = " or ".join(map(str, widths))
    for i, row in enumerate(v):
        if not isinstance(row, list):
            raise TrajectoryError(
                f"{name} at '{key}[{i}]': expected a list of {want} numbers, got {describe(row)}"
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
        out.append([number(x, f"{name} at '{key}[{i}][{j}]'") for j, x in enumerate(row)])
    return np.asarray(out, dtype=float).reshape(len(out), width or widths[0])


def _read_trajectory_object(data: dict[str, Any], name: str, mission: Mission | None) -> Loaded:
    fmt = data.get("format")
    if "format" not in data:
        raise TrajectoryError(f"{name}: missing key 'format'; expected '{FORMAT}'")
    if fmt != FORMAT:
        raise TrajectoryError(
            f"{name} at 'format': unsupported {describe(fmt)}; expected '{FORMAT}'"
        )
    for key in ("tau", "t", "states"):
        if key not in data:
            raise TrajectoryError(f"{name}: missing key '{key}'")
    tau = number(data["tau"], f"{name} at 'tau'")
    if tau <= 0:
        raise TrajectoryError(f"{name} at 'tau': expected a positive number, got {tau:g}")
    tv = data["t"]
    if not isinstance(tv, list) or not tv:
        raise TrajectoryError(
            f"{name} at 't': expected a non-empty list of numbers, got {describe(tv)}"
        )
    t = np.asarray([number(x, f"{name} at 't[{i}]'") for i, x in enumerate(tv)])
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
        raise TrajectoryError(
            f"{name} at 'mission': expected a mission object, got {describe(data)}"
        )
    from stlctl.mission import load_mission

    try:
        return load_mission(data, source=where)
    except MissionError as exc:
        raise exc.located(where) from None


def _from(cols: Mapping[str, str], c: str) -> str:
    """How a column is named in messages: ``'px'`` or ``'px' (x)`` when renamed."""
    return f"'{cols[c]}'" if cols[c] == c else f"'{cols[c]}' (for {c}, from --columns)"


def _read_rows(
    rows: list[Any], name: str, cols: Mapping[str, str]
) -> tuple[np.ndarray, np.ndarray, list[str]]:
    if not rows:
        raise TrajectoryError(f"{name}: the list of rows is empty; expected t, x, y[, theta] rows")
    keys = {cols[c]: c for c in COLUMNS}  # the file's key -> ours
    width: int | None = None
    out: list[list[float]] = []
    extra: set[str] = set()
    for i, row in enumerate(rows):
        where = f"{name} at row {i}"
        if isinstance(row, dict):
            missing = [c for c in COLUMNS[:3] if cols[c] not in row]
            if missing:
                raise TrajectoryError(
                    f"{where}: missing key {_from(cols, missing[0])} (expected t, x, y[, theta])"
                )
            present = [c for c in COLUMNS if cols[c] in row]
            extra |= set(row) - set(keys)
            vals = [number(row[cols[c]], f"{where}, key '{cols[c]}'") for c in present]
        elif isinstance(row, list):
            if len(row) not in (3, 4):
                raise TrajectoryError(
                    f"{where}: expected [t, x, y] or [t, x, y, theta], got {len(row)} values"
                )
            vals = [number(x, f"{where}, {COLUMNS[j]}") for j, x in enumerate(row)]
        else:
            raise TrajectoryError(f"{where}: expected an object or a list, got {describe(row)}")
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
            stacklevel=4,
        )
    arr = np.asarray(out, dtype=float)
    return arr[:, 0], arr[:, 1:], [f"{name} at row {i}" for i in range(len(arr))]


def _read_csv(
    text: str, name: str, cols: Mapping[str, str]
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, list[str]]:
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
    want = {c: cols[c].lower() for c in CSV_COLUMNS}
    missing = [c for c in COLUMNS[:3] if want[c] not in index]
    if missing:
        raise TrajectoryError(
            f"{name}:{header_line}: missing column {_from(cols, missing[0])} (header: "
            f"{','.join(header)}; expected t, x, y[, theta])"
        )
    has_u = [c for c in ("v", "omega") if want[c] in index]
    if len(has_u) == 1:
        other = "omega" if has_u[0] == "v" else "v"
        raise TrajectoryError(
            f"{name}:{header_line}: column {_from(cols, has_u[0])} without {_from(cols, other)}; "
            "the controls need both"
        )
    used = [c for c in CSV_COLUMNS if want[c] in index]
    extra = [h for h in header if h not in {want[c] for c in used}]
    if extra:
        warnings.warn(
            f"{name}: ignoring extra columns " + ", ".join(f"'{h}'" for h in extra),
            StlctlWarning,
            stacklevel=4,
        )
    if not records:
        raise TrajectoryError(f"{name}: no data rows after the header")
    data = np.full((len(records), len(used)), np.nan)
    for r, (line, fields) in enumerate(records):
        if len(fields) != len(header):
            raise TrajectoryError(
                f"{name}:{line}: expected {len(header)} fields like the header, got {len(fields)}"
            )
        last = r == len(records) - 1
        for c, col in enumerate(used):
            raw = fields[index[want[col]]].strip()
            if col in ("v", "omega") and last:
                continue  # no step follows the last sample: its input (if any) is not used
            try:
                x = float(raw)
            except ValueError:
                raise TrajectoryError(
                    f"{name}:{line}, column '{want[col]}': expected a number, got {raw!r}"
                ) from None
            if not math.isfinite(x):
                raise TrajectoryError(
                    f"{name}:{line}, column '{want[col]}': expected a finite number, got {raw!r}"
                )
            data[r, c] = x
    labels = [f"{name}:{line}" for line, _ in records]
    t = data[:, 0]
    n_state = len([c for c in used if c in COLUMNS])
    states = data[:, 1:n_state]
    controls = data[:-1, n_state:] if has_u else None
    return t, states, controls, labels


def _is_number(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


__all__ = [
    "CSV_COLUMNS",
    "SPEED_RTOL",
    "Loaded",
    "TrajectoryFile",
    "fast_steps",
    "load_trajectory",
    "parse_columns",
    "read_trajectory",
    "trajectory_csv",
]
