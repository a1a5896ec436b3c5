"""Reading a trajectory file's text (a path or standard input) and its numbers, with the
limits and messages every reader shares (one robot and teams)."""

from __future__ import annotations

import math
import os
import stat
import sys
from pathlib import Path
from typing import Any

from stlctl.errors import TrajectoryError
from stlctl.mission.values import what as describe

STDIN = "-"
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


def read_stdin() -> str:
    """Standard input as text (at most :data:`MAX_FILE_BYTES`)."""
    stream = getattr(sys.stdin, "buffer", None)
    if stream is None:  # a text stream without bytes underneath
        return sys.stdin.read(MAX_FILE_BYTES + 1)
    return _decode(stream.read(MAX_FILE_BYTES + 1), "<stdin>")


def read_text(path: Path) -> str:
    """A file's text: UTF-8 (BOM allowed), no device, at most :data:`MAX_FILE_BYTES`."""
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


def number(v: Any, where: str) -> float:
    """``v`` as a finite float, or a :class:`TrajectoryError` naming ``where``."""
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise TrajectoryError(f"{where}: expected a number, got {describe(v)}")
    x = float(v)
    if not math.isfinite(x):
        raise TrajectoryError(f"{where}: expected a finite number, got {v}")
    return x


def text_number(raw: str, where: str) -> float:
    """A CSV field as a finite float, or a :class:`TrajectoryError` naming ``where``."""
    try:
        x = float(raw)
    except ValueError:
        raise TrajectoryError(f"{where}: expected a number, got {raw!r}") from None
    if not math.isfinite(x):
        raise TrajectoryError(f"{where}: expected a finite number, got {raw!r}")
    return x


def is_number(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True
