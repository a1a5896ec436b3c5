"""stlctl: optimal planning and control under STL specifications (arXiv 2604.24107).

``stlctl.solve(mission, seed=...)`` runs the whole pipeline and returns a
:class:`stlctl.result.Result` (a :class:`stlctl.team.steps.TeamResult` for a team
mission, ``robots:``); ``stlctl.load_mission_file(path)`` loads a mission;
``stlctl.save(result, folder)`` writes the files of ``stlctl solve`` and
``stlctl.plot_result(result, folder)`` draws its figures (:mod:`stlctl.plot` is the figures
module); ``stlctl.check_trajectory`` and
``stlctl.load_trajectory`` judge and read trajectories.  Heavy modules are imported on first use.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover - typing only
    from stlctl.result import Result
    from stlctl.team.result import TeamResult

from stlctl._version import __version__
from stlctl.deferred import deferred

_outputs = deferred("stlctl.outputs")  # the output folder, imported when first written

_LAZY = {
    "solve": ("stlctl.team.steps", "solve_any"),
    "Result": ("stlctl.result", "Result"),
    "load_mission": ("stlctl.mission", "load_mission"),
    "load_mission_file": ("stlctl.mission", "load_mission_file"),
    "check_trajectory": ("stlctl.check", "check_trajectory"),
    "load_trajectory": ("stlctl.trajio", "load_trajectory"),
    "Status": ("stlctl.errors", "Status"),
    "Reason": ("stlctl.errors", "Reason"),
    "StlctlError": ("stlctl.errors", "StlctlError"),
    "Replanner": ("stlctl.online", "Replanner"),
}


def save(result: Result | TeamResult, folder: Path | str, *, plots: bool = False) -> Path:
    """Write ``result`` as ``stlctl solve`` does (design §4) into ``folder``, whole or not at
    all; figures only with ``plots`` (see :func:`plot_result`).  Returns the folder.

    A thin wrapper over :func:`stlctl.outputs.write_result` (it refuses to replace a folder
    stlctl did not write); a team's result (:class:`stlctl.team.result.TeamResult`, what
    :func:`solve` returns for a team mission) over
    :func:`stlctl.team.outputs.write_team_result`.
    """
    from stlctl.team.result import TeamResult as _TeamResult

    if isinstance(result, _TeamResult):
        from stlctl.team.outputs import write_team_result

        write_team_result(result, Path(folder), plots=plots)
    else:
        _outputs.write_result(result, Path(folder), plots=plots)
    return Path(folder)


def plot_result(result: Result, folder: Path | str) -> list[Path]:
    """Draw the figures of ``result`` (plan, controls, trajectory, robustness: those
    it has data for) into ``folder`` (created if missing), beside whatever is there.  Returns
    the files drawn.  The same drawings as ``stlctl solve`` (:mod:`stlctl.outputs`).
    """
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    drawn: list[Path] = []
    for name, content in _outputs.files_for(result, plots=True).items():
        if content is None:  # a figure to draw
            _outputs.draw_figure(result, name, out / name)
            drawn.append(out / name)
    return drawn


def __getattr__(name: str) -> Any:
    """The lazy API: a name of :data:`_LAZY` (or the figures module ``plot``) is imported on
    first use, so ``import stlctl`` loads nothing heavy."""
    if name == "plot":
        return importlib.import_module("stlctl.plot")
    if name in _LAZY:
        mod, attr = _LAZY[name]
        return getattr(importlib.import_module(mod), attr)
    raise AttributeError(f"module 'stlctl' has no attribute {name!r}")


def __dir__() -> list[str]:
    """The public API (what ``from stlctl import *`` gives) and the module's own names."""
    return sorted({*__all__, *(k for k in globals() if k.startswith("__"))})


__all__ = [
    "Reason",
    "Replanner",
    "Result",
    "Status",
    "StlctlError",
    "__version__",
    "check_trajectory",
    "load_mission",
    "load_mission_file",
    "load_trajectory",
    "plot",
    "plot_result",
    "save",
    "solve",
]
