"""Output files of design §4, written whole or not at all.

Everything goes into a hidden staging folder next to the destination, then one rename puts it
in place; a complete folder always holds ``report.json``.  An earlier *solved* result of the
same mission (:func:`same_mission_trajectory`) is never replaced by a failed run: the failure's
report is written beside it as ``last-failure.json``.  A solved result of another mission or
spec is replaced by the failure.  An interrupted run leaves the destination untouched.
"""

from __future__ import annotations

import contextvars
import functools
import json
import os
import shutil
import tempfile
import time
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from stlctl.deferred import deferred
from stlctl.errors import Status, StlctlError
from stlctl.interrupt import hold_sigint
from stlctl.mission import dump_yaml, load_mission, mission_to_dict
from stlctl.result import Result, report_dict
from stlctl.team.mission import is_team_mapping, load_team_mission, team_mission_to_dict
from stlctl.team.trajio import load_team_trajectory
from stlctl.trajio import load_trajectory, trajectory_csv

if TYPE_CHECKING:
    from stlctl.plot import FigureJob, FigureOptions, Painter

plot = deferred("stlctl.plot")  # the figures (and their drawing process) only when drawn

TRAJECTORY_FORMAT = "stlctl.trajectory/1"


def _json(obj: Any, *, compact: bool = False) -> str:
    """Indented JSON; ``compact``: one top-level key per line, each value on it (the long
    arrays of ``trajectory.json`` and ``plan.json``, fast at K = 6000)."""
    if not compact or not isinstance(obj, dict):
        return json.dumps(obj, indent=1, allow_nan=False) + "\n"
    body = ",\n".join(f" {json.dumps(k)}: {json.dumps(v, allow_nan=False)}" for k, v in obj.items())
    return "{\n" + body + "\n}\n"


def _rows(a: np.ndarray, nd: int = 9) -> list[list[float]]:
    return [[round(x, nd) for x in row] for row in np.asarray(a, dtype=float).tolist()]


def trajectory_dict(result: Result) -> dict[str, Any]:
    """``trajectory.json`` (design §4)."""

    assert result.states is not None and result.controls is not None and result.t is not None
    model = result.mission.robot.dynamics
    return {
        "format": TRAJECTORY_FORMAT,
        "tau": result.mission.tau,
        "t": [round(x, 12) for x in np.asarray(result.t, dtype=float).tolist()],
        "model": model.name,  # the robot model; states and controls follow its names
        "state_names": list(model.state_names),
        "control_names": list(model.control_names),
        "states": np.asarray(result.states, dtype=float).tolist(),
        "controls": np.asarray(result.controls, dtype=float).tolist(),
        "mission": mission_to_dict(result.mission),
    }


def plan_dict(result: Result) -> dict[str, Any]:
    """``plan.json``: Γ, Υ, the local tasks and the corridor cells."""
    return plan_fields(
        {"format": "stlctl.plan/1"},
        result.plan,
        result.decomposition,
        result.corridor,
        result.pair_rows,
    )


def plan_fields(out: dict[str, Any], plan: Any, decomp: Any, corridor: Any, rows: Any) -> dict:
    """``out`` with the ``plan.json`` fields of whichever stage results are not None: the
    global plan (Γ and Υ, eq. 21 and Definition 3.4), the local tasks, the corridor (Alg. 3)
    and the pair constraints (one robot's, in a team's ``plan-R.json`` too)."""
    if plan is not None:
        out["waypoints"] = _rows(plan.waypoints)
        out["pairs"] = [[p.k, p.label] for p in plan.pairs]
    if decomp is not None:
        out["local_tasks"] = decomp.to_dict()["local_tasks"]
    if corridor is not None:
        out["corridor"] = corridor.to_json()
    if rows is not None:
        out["pair_constraints"] = rows.to_json()
    return out


def files_for(
    result: Result, *, plots: bool = True, formats: Sequence[str] = ("png",)
) -> dict[str, str | bytes | None]:
    """File name -> contents (``None`` for a figure to draw, one per format) of one result."""

    files: dict[str, str | bytes | None] = {
        "mission.yaml": dump_yaml(mission_to_dict(result.mission)),
    }
    files.update(map_files(result.mission))
    if result.decomposition is not None:
        files["decomposition.json"] = _json(result.decomposition.to_dict())
    stems = figure_stems(result) if plots else []
    if result.plan is not None:
        files["plan.json"] = _json(plan_dict(result), compact=True)
        if "plan" in stems:
            files.update({f"plan.{f}": None for f in formats})
    if result.states is not None and result.controls is not None:
        # a trajectory that failed its self-check (decision 7) is kept for debugging, but
        # never under the name of a result
        rejected = result.status not in (Status.SOLVED, Status.STOPPED)
        name = "rejected-trajectory.json" if rejected else "trajectory.json"
        files[name] = _json(trajectory_dict(result), compact=True)
        files[name.replace(".json", ".csv")] = trajectory_csv(
            result.t, result.states, result.controls, result.mission.robot.dynamics
        )  # for other tools: t, the model's states and controls (stlctl.trajio)
        for stem in (s for s in stems if s != "plan"):
            files.update({f"{stem}.{f}": None for f in formats})
    files["report.json"] = _json(report_dict(result))
    return files


def map_files(mission: Any) -> dict[str, str | bytes]:
    """The occupancy map(s) a mission's obstacles came from, copied into its result folder
    (``map.yaml`` and its image ``map.pgm`` / ``.png``; more maps ``map-2.yaml``, ...), so
    that ``stlctl export`` publishes ``/map`` without the mission file (``mission.yaml``
    holds the map's polygons only).  A map file gone since the mission was loaded is
    skipped."""
    import yaml

    out: dict[str, str | bytes] = {}
    for i, name in enumerate(getattr(mission, "maps", ()), start=1):
        stem = "map" if i == 1 else f"map-{i}"
        try:
            src = Path(name)
            data = yaml.safe_load(src.read_text(encoding="utf-8"))
            image = src.parent / str(data["image"])
            pixels = image.read_bytes()
        except (OSError, UnicodeDecodeError, yaml.YAMLError, KeyError, TypeError):
            continue
        data = {**data, "image": f"{stem}{image.suffix.lower()}"}
        out[f"{stem}.yaml"] = yaml.safe_dump(data, sort_keys=False)
        out[f"{stem}{image.suffix.lower()}"] = pixels
    return out


def figure_stems(result: Result) -> list[str]:
    """The figures ``result`` has the data for: ``plan`` with a plan, the others with a
    trajectory."""
    stems = ["plan"] if result.plan is not None else []
    if result.states is not None and result.controls is not None:
        stems += ["controls", "trajectory", "robustness"]
    return stems


def figure_job(result: Result, stem: str) -> FigureJob:
    """The :class:`stlctl.plot.FigureJob` that draws figure ``stem`` of ``result``."""
    m = result.mission
    pairs = [(p.k, p.label) for p in result.plan.pairs] if result.plan is not None else []
    if stem == "plan":
        assert result.plan is not None
        cells = list(result.corridor.polygons) if result.corridor is not None else None
        return plot.FigureJob(stem, (m, result.plan.waypoints, pairs, cells), {})
    assert result.t is not None and result.states is not None and result.controls is not None
    if stem == "controls":
        return plot.FigureJob(stem, (m, result.t[:-1], result.controls), {})
    if stem == "trajectory":
        return plot.FigureJob(stem, (m, result.t, result.states), {"pairs": pairs})
    if stem == "robustness":
        return plot.FigureJob(stem, (m, result.t, result.states), {})
    raise ValueError(f"unknown figure {stem!r}")


@dataclass
class _Drawing:
    """What :func:`draw_figure` needs beyond its arguments while one folder is written."""

    options: FigureOptions
    painter: Painter | None = None
    figures: dict[str, Any] = field(default_factory=dict)  # stem -> Figure drawn here


_DRAWING: contextvars.ContextVar[_Drawing | None] = contextvars.ContextVar(
    "stlctl_drawing", default=None
)


def draw_figure(result: Result, name: str, path: Path) -> None:
    """Write figure file ``name`` (``plan.png``) of ``result`` to ``path``: taken from the
    drawing process when one drew it, else drawn here (once per figure for all formats)."""

    ctx = _DRAWING.get() or _Drawing(plot.FigureOptions())
    if ctx.painter is not None and ctx.painter.fetch(name, path):
        return
    stem, _, fmt = name.rpartition(".")
    fig = ctx.figures.get(stem)
    with plot.drawing_style():
        if fig is None:
            fig = ctx.figures[stem] = figure_job(result, stem).figure(ctx.options)
        plot.save(fig, path, dpi=ctx.options.dpi, fmt=fmt)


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


def _canon(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True)


def same_mission_trajectory(traj: Path | str, mission: Mapping[str, Any]) -> tuple | None:
    """The trajectory in result file ``traj`` as its reader returns it (``(mission, t,
    states, controls)``; the team reader for a team ``mission``) when the mission embedded
    in it is ``mission``, else ``None``.  Both sides are normalised (loaded, then written
    back as a dict), so a mission file and the dict of the loaded mission compare equal.
    Raises what the readers raise for a missing or broken file (``batch --resume`` and
    :func:`write_folder` both ask this)."""

    if is_team_mapping(mission):
        loaded: tuple = load_team_trajectory(traj)
        then, now = (
            team_mission_to_dict(loaded[0]),
            team_mission_to_dict(load_team_mission(mission)),
        )
    else:
        loaded = load_trajectory(traj)
        then, now = mission_to_dict(loaded[0]), mission_to_dict(load_mission(mission))
    return loaded if _canon(then) == _canon(now) else None


def _holds_mission(folder: Path, mission: Mapping[str, Any] | None) -> bool:
    """Whether the solved result in ``folder`` is one of ``mission`` (``None``: unknown, no)."""

    if mission is None:
        return False
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # an old file's warnings are not this run's
        try:
            return same_mission_trajectory(folder / "trajectory.json", mission) is not None
        except (StlctlError, OSError, ValueError):
            return False


Content = str | bytes | Callable[[Path], None]
"""A file's text, its bytes, or a function that writes it (a figure) to the given path."""


def write_folder(
    out_dir: Path | str,
    files: Mapping[str, Content],
    *,
    solved: bool,
    mission: Mapping[str, Any] | None,
) -> Path:
    """Write one result folder from its files, whole or not at all (design §4).

    A staging folder beside ``out_dir`` receives every file, ``report.json`` last, then one
    rename puts it in place.  When this run did not solve and ``out_dir`` holds an earlier
    solved result whose ``trajectory.json`` embeds ``mission`` (this run's mission, as a dict;
    :func:`same_mission_trajectory`), that result is kept and this run's report goes to
    ``last-failure.json`` beside it; a solved result of another mission (or ``mission`` None)
    is replaced by this run's folder.  Returns where the report went.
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
    if not solved and _complete_solved(out_dir) and _holds_mission(out_dir, mission):
        target = out_dir / "last-failure.json"
        atomic_file(target, report)
        return target

    stage: Path | None = None
    try:
        with hold_sigint():  # a Ctrl-C here would leave the staging folder behind
            stage = Path(
                tempfile.mkdtemp(prefix=f".{out_dir.name}.", suffix=".partial", dir=parent)
            )
            stage.chmod(0o777 & ~_umask())  # mkdtemp's 0o700 -> what mkdir would give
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
        if stage is not None:
            shutil.rmtree(stage, ignore_errors=True)
        raise
    return out_dir / "report.json"


def _umask() -> int:
    try:  # Linux says it without changing it (no window for other threads)
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)  # elsewhere reading the umask means setting it: put it straight back
    os.umask(mask)
    return mask


def write_result(
    result: Result,
    out_dir: Path,
    *,
    plots: bool = True,
    figures: FigureOptions | None = None,
    painter: Painter | None = None,
    progress: Callable[[str, str], None] | None = None,
) -> Path:
    """Write ``result`` to ``out_dir`` atomically; returns where the report went.

    ``figures`` is a :class:`stlctl.plot.FigureOptions` (formats, dpi, title; default PNG);
    ``painter`` a started :class:`stlctl.plot.Painter` that draws them in its own process
    while the other files are serialised.  The figures are drawn first, into a private
    folder, and ``report.json``'s ``seconds`` gains ``write`` (serialising the other files)
    and ``plot`` (the rest: drawing, or waiting for the drawing process); ``progress`` is
    told when each of the two begins.  Refuses (:func:`check_out_dir`) to replace a file or a
    folder stlctl did not write.
    """

    out_dir = check_out_dir(out_dir)
    say = progress or (lambda stage, msg: None)
    t0 = time.perf_counter()
    stems = figure_stems(result) if plots else []
    # the figures package only when figures are drawn (a --no-plots solve loads none of it)
    options = figures if figures is not None or not stems else plot.FigureOptions()
    names = [f"{s}.{f}" for s in stems for f in options.formats] if options else []
    say("write", "")
    if painter is not None and stems:
        painter.submit([figure_job(result, s) for s in stems], options)
    t_submit = time.perf_counter()
    files: dict[str, Content] = dict.fromkeys(names, b"")
    files.update(files_for(result, plots=False))  # the text files (report rewritten below)
    t_text = time.perf_counter() - t_submit
    token = _DRAWING.set(_Drawing(options, painter) if options else None)
    drawn = Path(tempfile.mkdtemp(prefix="stlctl-drawn-")) if names else None
    try:
        if names:
            say("plot", f"{len(names)} figure files: {', '.join(names)}")
        for name in names:
            assert drawn is not None
            draw_figure(result, name, drawn / name)
            files[name] = functools.partial(_move, drawn / name)
        plot_s = time.perf_counter() - t0 - t_text if names else 0.0
        timed = replace(result, seconds={**result.seconds, "plot": plot_s, "write": t_text})
        files["report.json"] = _json(report_dict(timed))
        say("write", "")
        return write_folder(out_dir, files, solved=result.solved, mission=_mission_dict(result))
    finally:
        _DRAWING.reset(token)
        if drawn is not None:
            shutil.rmtree(drawn, ignore_errors=True)


def _mission_dict(result: Result) -> dict[str, Any]:

    return mission_to_dict(result.mission)


def _move(src: Path, path: Path) -> None:
    shutil.move(str(src), str(path))


def _swap_in(stage: Path, out_dir: Path) -> None:
    """Replace ``out_dir`` by ``stage`` with renames (old folder removed only after)."""

    with hold_sigint():  # a SIGINT between the two renames would leave nothing in place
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


def atomic_file(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp's 0o600 -> an ordinary file's mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


__all__ = [
    "TRAJECTORY_FORMAT",
    "check_out_dir",
    "files_for",
    "plan_dict",
    "plan_fields",
    "report_dict",
    "same_mission_trajectory",
    "trajectory_dict",
    "write_result",
]
