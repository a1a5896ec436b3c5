"""Output files of DESIGN §4, written whole or not at all.

Everything goes into a hidden staging folder next to the destination, then one rename puts it
in place; a complete folder always holds ``report.json``.  An earlier *solved* result is never
replaced by a failed run: the failure's report is written beside it as ``last-failure.json``.
An interrupted run leaves the destination untouched.
"""

from __future__ import annotations

import contextlib
import functools
import json
import os
import shutil
import signal
import tempfile
import threading
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from stlctl.errors import Status, StlctlError
from stlctl.jsonnum import json_number
from stlctl.pipeline import Result

TRAJECTORY_FORMAT = "stlctl.trajectory/1"


def _json(obj: Any, *, compact: bool = False) -> str:
    """Indented JSON; ``compact``: one top-level key per line, each value on it (the long
    arrays of ``trajectory.json`` and ``plan.json``, fast at K = 6000)."""
    if not compact or not isinstance(obj, dict):
        return json.dumps(obj, indent=1, allow_nan=False) + "\n"
    body = ",\n".join(f" {json.dumps(k)}: {json.dumps(v, allow_nan=False)}" for k, v in obj.items())
    return "{\n" + body + "\n}\n"


def _rows(a: np.ndarray, nd: int = 9) -> list[list[float]]:
    return [[round(float(x), nd) for x in row] for row in np.asarray(a)]


def trajectory_dict(result: Result) -> dict[str, Any]:
    """``trajectory.json`` (DESIGN §4)."""
    from stlctl.mission import mission_to_dict

    assert result.states is not None and result.controls is not None and result.t is not None
    return {
        "format": TRAJECTORY_FORMAT,
        "tau": result.mission.tau,
        "t": [round(float(x), 12) for x in result.t],
        "states": [[float(x) for x in row] for row in result.states],
        "controls": [[float(x) for x in row] for row in result.controls],
        "mission": mission_to_dict(result.mission),
    }


def plan_dict(result: Result) -> dict[str, Any]:
    """``plan.json``: Γ, Υ, the local tasks and the corridor cells."""
    out: dict[str, Any] = {"format": "stlctl.plan/1"}
    plan = result.plan
    if plan is not None:
        out["waypoints"] = _rows(plan.waypoints)
        out["pairs"] = [[p.k, p.label] for p in plan.pairs]
    if result.decomposition is not None:
        out["local_tasks"] = result.decomposition.to_dict()["local_tasks"]
    if result.corridor is not None:
        out["corridor"] = result.corridor.to_json()
    if result.pair_rows is not None:
        out["pair_constraints"] = result.pair_rows.to_json()
    return out


def files_for(result: Result, *, plots: bool = True) -> dict[str, str | bytes | None]:
    """File name -> contents (``None`` for a figure to draw) of one result."""
    from stlctl.mission import mission_to_dict

    files: dict[str, str | bytes | None] = {
        "mission.yaml": yaml.safe_dump(
            mission_to_dict(result.mission), sort_keys=False, default_flow_style=None
        ),
    }
    if result.decomposition is not None:
        files["decomposition.json"] = _json(result.decomposition.to_dict())
    if result.plan is not None:
        files["plan.json"] = _json(plan_dict(result), compact=True)
        if plots:
            files["plan.png"] = None
    if result.states is not None and result.controls is not None:
        # a trajectory that failed its self-check (decision 7) is kept for debugging, but
        # never under the name of a result
        rejected = result.status not in (Status.SOLVED, Status.STOPPED)
        name = "rejected-trajectory.json" if rejected else "trajectory.json"
        files[name] = _json(trajectory_dict(result), compact=True)
        if plots:
            files["controls.png"] = None
            files["trajectory.png"] = None
    files["report.json"] = _json(report_dict(result))
    return files


def report_dict(result: Result) -> dict[str, Any]:
    """``report.json`` (docs/design.md §4); non-finite numbers spelt as :mod:`stlctl.jsonnum`
    says.  ``path_length`` only when there is a trajectory."""
    from stlctl.pipeline import versions

    chk = result.check
    rows = result.pair_rows
    out: dict[str, Any] = {
        "format": "stlctl.report/1",
        "mission": result.mission.name,
        "status": result.status.value,
        "reason": result.reason.value,
        "message": result.message,
        "seed": result.seed,
        "stopped_after": result.stopped_after,
        "robustness": None if chk is None else json_number(chk.robustness, 9),
        "subtasks": []
        if chk is None
        else [{"subtask": s, "robustness": json_number(r, 9)} for s, r in chk.subtasks],
        "path_length": None
        if result.states is None or result.path_length is None
        else round(result.path_length, 6),
        "seconds": {k: round(v, 6) for k, v in result.seconds.items()},
        "attempts": dict(result.attempts),
        "K": None if result.decomposition is None else result.decomposition.K,
        "tau": result.mission.tau,
        "failed_local_task": result.failed_task,
        "failed_subtasks": list(result.failed_subtasks),
        "optimiser": dict(result.optimiser),
        "pairs_without_margin": [] if rows is None else [int(rows.k[i]) for i in rows.relaxed],
        "versions": versions(),
    }
    if chk is not None:
        out["check"] = chk.to_dict()
    return out


def _draw(result: Result, name: str, path: Path) -> None:
    from stlctl import plot

    m = result.mission
    pairs = [(p.k, p.label) for p in result.plan.pairs] if result.plan is not None else []
    if name == "plan.png":
        assert result.plan is not None
        cells = list(result.corridor.polygons) if result.corridor is not None else None
        plot.plot_plan(m, result.plan.waypoints, pairs, cells, path)
    elif name == "controls.png":
        assert result.t is not None and result.controls is not None
        plot.plot_controls(m, result.t[:-1], result.controls, path)
    elif name == "trajectory.png":
        assert result.t is not None and result.states is not None
        plot.plot_trajectory(m, result.t, result.states, path, pairs=pairs)


def _is_result(folder: Path) -> bool:
    """Whether ``folder`` is a result folder stlctl wrote (it holds an stlctl ``report.json``)."""
    try:
        rep = json.loads((folder / "report.json").read_text())
    except (OSError, ValueError):
        return False
    return isinstance(rep, dict) and str(rep.get("format", "")).startswith("stlctl.report/")


def check_out_dir(out_dir: Path | str) -> Path:
    """The output folder to write, refused (:class:`StlctlError`) when replacing it would
    destroy something stlctl did not write: a file, or a non-empty folder without an stlctl
    ``report.json``.  ``.`` and ``..`` become absolute paths; ``/`` is refused."""
    p = Path(out_dir)
    if p.name in ("", ".", ".."):
        p = Path(os.path.abspath(p))
    if not p.name:
        raise StlctlError(f"cannot write a result folder at {out_dir}; choose a folder below it")
    if p.exists() or p.is_symlink():
        if not p.is_dir():
            raise StlctlError(f"output path {out_dir} exists and is not a folder")
        try:
            empty = not any(p.iterdir())
        except OSError as exc:
            raise StlctlError(f"cannot read output folder {out_dir}: {exc.strerror}") from None
        if not empty and not _is_result(p):
            raise StlctlError(
                f"output folder {out_dir} already holds files that stlctl did not write "
                "(no stlctl report.json); refusing to replace it: choose another -o or empty it"
            )
    return p


def _complete_solved(folder: Path) -> bool:
    try:
        rep = json.loads((folder / "report.json").read_text())
    except (OSError, ValueError):
        return False
    return isinstance(rep, dict) and rep.get("status") == "solved"


Content = str | bytes | Callable[[Path], None]
"""A file's text, its bytes, or a function that writes it (a figure) to the given path."""


def write_folder(out_dir: Path | str, files: Mapping[str, Content], *, solved: bool) -> Path:
    """Write one result folder from its files, whole or not at all (DESIGN §4).

    A staging folder beside ``out_dir`` receives every file, ``report.json`` last, then one
    rename puts it in place.  When this run did not solve and ``out_dir`` holds an earlier
    solved result, that result is kept and this run's report goes to ``last-failure.json``
    beside it.  Returns where the report went.
    """
    out_dir = Path(out_dir)
    if "report.json" not in files:
        raise ValueError("a result folder needs report.json")
    parent = out_dir.parent if str(out_dir.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise StlctlError(f"cannot create output folder {parent}: {exc.strerror}") from None
    report = files["report.json"]
    assert isinstance(report, str)
    if not solved and _complete_solved(out_dir):
        target = out_dir / "last-failure.json"
        _atomic_file(target, report)
        return target
    stage = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.", suffix=".partial", dir=parent))
    try:
        for name, content in files.items():
            if name == "report.json":
                continue
            if "/" in name or name.startswith("."):
                raise ValueError(f"bad output file name {name!r}")
            path = stage / name
            if isinstance(content, bytes):
                path.write_bytes(content)
            elif isinstance(content, str):
                path.write_text(content)
            else:
                content(path)
        (stage / "report.json").write_text(report)
        _swap_in(stage, out_dir)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    return out_dir / "report.json"


def write_result(result: Result, out_dir: Path, *, plots: bool = True) -> Path:
    """Write ``result`` to ``out_dir`` atomically; returns where the report went.

    Refuses (:func:`check_out_dir`) to replace a file or a folder stlctl did not write.
    """
    out_dir = check_out_dir(out_dir)
    files: dict[str, Content] = {
        name: (functools.partial(_draw, result, name) if content is None else content)
        for name, content in files_for(result, plots=plots).items()
    }
    return write_folder(out_dir, files, solved=result.solved)


@contextlib.contextmanager
def _sigint_held() -> Iterator[None]:
    """Hold Ctrl-C during the renames that swap a folder in; raise it right after.

    Without this a SIGINT between the two renames of :func:`_swap_in` could leave the
    earlier result renamed aside and nothing in its place.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.getsignal(signal.SIGINT)
    if old is None or old is signal.SIG_IGN:
        yield
        return
    hit: list[int] = []
    signal.signal(signal.SIGINT, lambda signum, frame: hit.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)
    if hit:
        raise KeyboardInterrupt


def _swap_in(stage: Path, out_dir: Path) -> None:
    """Replace ``out_dir`` by ``stage`` with renames (old folder removed only after)."""
    with _sigint_held():
        _swap(stage, out_dir)


def _swap(stage: Path, out_dir: Path) -> None:
    old: Path | None = None
    if out_dir.exists():
        if not out_dir.is_dir():
            raise StlctlError(f"output path {out_dir} exists and is not a folder")
        old = out_dir.with_name(f".{out_dir.name}.old-{os.getpid()}")
        if old.exists():
            shutil.rmtree(old)
        os.rename(out_dir, old)
    try:
        os.rename(stage, out_dir)
    except BaseException:
        if old is not None and not out_dir.exists():
            os.rename(old, out_dir)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def _atomic_file(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


__all__ = [
    "TRAJECTORY_FORMAT",
    "check_out_dir",
    "files_for",
    "plan_dict",
    "trajectory_dict",
    "write_result",
]
