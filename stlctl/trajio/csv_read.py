"""CSV trajectories: a header naming the columns ``t, x, y[, theta][, v, omega]`` (any order,
matched without case, renamed by ``--columns``); the record scanner is shared with teams."""

from __future__ import annotations

import csv
import io
import warnings
from collections.abc import Mapping

import numpy as np

from stlctl.check import COLUMNS
from stlctl.errors import StlctlWarning, TrajectoryError
from stlctl.trajio.columns import CSV_COLUMNS, named
from stlctl.trajio.text import is_number, text_number

Records = list[tuple[int, list[str]]]


def csv_records(text: str, name: str, expect: str) -> tuple[list[str], int, Records]:
    """-> ``(header lowercased, its line, [(line, fields), ...])``; blank rows and ``#``
    comments skipped.  ``expect`` says what header is expected when there is none."""
    reader = csv.reader(io.StringIO(text))
    header: list[str] | None = None
    header_line = 0
    records: Records = []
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
        raise TrajectoryError(f"{name}: no header row; expected {expect}")
    return header, header_line, records


def header_index(header: list[str], name: str, line: int) -> dict[str, int]:
    """Column name -> its index (a name given twice is an error)."""
    index: dict[str, int] = {}
    for j, h in enumerate(header):
        if h in index:
            raise TrajectoryError(f"{name}:{line}: column '{h}' appears twice")
        index[h] = j
    return index


def read_csv(
    text: str, name: str, cols: Mapping[str, str]
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, list[str]]:
    """-> ``(t, states, controls | None, labels)``; controls when both ``v`` and ``omega`` are
    there (rows ``0..N-2``: the last row's input is not used)."""
    header, header_line, records = csv_records(
        text, name, "a CSV with a header t, x, y[, theta] and data rows"
    )
    if any(is_number(h) for h in header):
        raise TrajectoryError(
            f"{name}:{header_line}: expected a header row naming the columns t, x, y[, theta], "
            f"got numbers"
        )
    index = header_index(header, name, header_line)
    want = {c: cols[c].lower() for c in CSV_COLUMNS}
    used = _used_columns(header, index, want, cols, f"{name}:{header_line}", name)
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
            if col in ("v", "omega") and last:
                continue  # no step follows the last sample: its input (if any) is not used
            raw = fields[index[want[col]]].strip()
            data[r, c] = text_number(raw, f"{name}:{line}, column '{want[col]}'")
    labels = [f"{name}:{line}" for line, _ in records]
    n_state = len([c for c in used if c in COLUMNS])
    controls = data[:-1, n_state:] if "v" in used else None
    return data[:, 0], data[:, 1:n_state], controls, labels


def _used_columns(
    header: list[str],
    index: Mapping[str, int],
    want: Mapping[str, str],
    cols: Mapping[str, str],
    where: str,
    name: str,
) -> list[str]:
    """Our columns present in the header (``t, x, y`` required, ``v`` and ``omega`` both or
    neither); the file's other columns are ignored with a warning."""
    missing = [c for c in COLUMNS[:3] if want[c] not in index]
    if missing:
        raise TrajectoryError(
            f"{where}: missing column {named(cols, missing[0])} (header: "
            f"{','.join(header)}; expected t, x, y[, theta])"
        )
    has_u = [c for c in ("v", "omega") if want[c] in index]
    if len(has_u) == 1:
        other = "omega" if has_u[0] == "v" else "v"
        raise TrajectoryError(
            f"{where}: column {named(cols, has_u[0])} without {named(cols, other)}; "
            "the controls need both"
        )
    used = [c for c in CSV_COLUMNS if want[c] in index]
    extra = [h for h in header if h not in {want[c] for c in used}]
    if extra:
        warnings.warn(
            f"{name}: ignoring extra columns " + ", ".join(f"'{h}'" for h in extra),
            StlctlWarning,
            stacklevel=5,
        )
    return used
