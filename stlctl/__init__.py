"""stlctl: optimal planning and control under STL specifications (arXiv 2604.24107).

``stlctl.solve(mission, seed=...)`` runs the whole pipeline and returns a
:class:`stlctl.pipeline.Result`; ``stlctl.load_mission_file(path)`` loads a mission.
Heavy modules are imported on first use.
"""

from __future__ import annotations

from typing import Any

__version__ = "0.1.0"

_LAZY = {
    "solve": ("stlctl.pipeline", "solve"),
    "Result": ("stlctl.pipeline", "Result"),
    "load_mission": ("stlctl.mission", "load_mission"),
    "load_mission_file": ("stlctl.mission", "load_mission_file"),
    "check_trajectory": ("stlctl.check", "check_trajectory"),
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        mod, attr = _LAZY[name]
        return getattr(importlib.import_module(mod), attr)
    raise AttributeError(f"module 'stlctl' has no attribute {name!r}")


__all__ = ["__version__", "check_trajectory", "load_mission", "load_mission_file", "solve"]
