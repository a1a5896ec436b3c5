"""The folder of one closed-loop run (``stlctl simulate``, ``stlctl batch --simulate``).

A ``solve``-style folder for the *executed* trajectory: ``trajectory.json`` that ``check``
accepts (``rejected-trajectory.json`` otherwise; ``controls: null`` under noise, whose states
do not follow the model's step), ``replans.json`` (every plan, why and how it was made, the
applied controls), the figures (``online.png``: the executed path over every plan) and
``report.json`` with the number of replans and the options asked (``simulate``).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from stlctl.online.simulate import Simulation

FIGURES = ("trajectory", "controls", "robustness")


def resolve_tracking(tracking: str, model: str) -> str:
    """``auto`` -> ``feedback`` for the unicycle, ``plan`` for the other models; a tracking
    the model cannot take is bad input (:class:`~stlctl.errors.StlctlError`)."""
    from stlctl.errors import StlctlError

    if tracking == "auto":
        tracking = "feedback" if model == "unicycle" else "plan"
    if tracking not in ("plan", "feedback"):
        raise StlctlError(f"--tracking: expected plan, feedback or auto, not {tracking!r}")
    if tracking == "feedback" and model != "unicycle":
        raise StlctlError("--tracking feedback: the feedback law is for the unicycle only")
    return tracking


def simulate_request(
    *,
    noise: float = 0.0,
    delay: int = 0,
    rate: float = 5.0,
    budget: float | None = 2.0,
    tracking: str = "auto",
    margin: float | None = None,
    guard: float | None = None,
) -> dict[str, Any]:
    """The options of a closed-loop run as asked (``report.json``'s ``simulate``; a batch's
    ``--resume`` keeps a folder only when they are the same)."""
    return {
        "noise": float(noise),
        "delay": int(delay),
        "rate": float(rate),
        "budget": None if budget is None else float(budget),
        "tracking": str(tracking),
        "margin": None if margin is None else float(margin),
        "guard": None if guard is None else float(guard),
    }


def simulation_files(
    sim: Simulation, *, plots: bool, request: dict[str, Any] | None = None
) -> dict[str, str | bytes | Callable[[Path], None]]:
    """File name -> contents (a callable draws a figure to the path it is given)."""
    from stlctl import outputs

    res = sim.result
    files: dict[str, Any] = dict(outputs.files_for(res, plots=False))
    if sim.noise > 0:  # noisy states do not follow the model's step: positions and states only
        name = "trajectory.json" if res.solved else "rejected-trajectory.json"
        traj = outputs.trajectory_dict(res)
        traj["controls"] = None
        files[name] = outputs._json(traj, compact=True)
        files[name.replace(".json", ".csv")] = outputs.trajectory_csv(
            res.t, res.states, None, res.mission.robot.dynamics
        )
    files["replans.json"] = json.dumps(sim.replans_dict(), indent=1, allow_nan=False) + "\n"
    if plots:

        def figure(stem: str) -> Callable[[Path], None]:
            def draw(path: Path) -> None:
                outputs.draw_figure(res, f"{stem}.png", path)

            return draw

        for stem in FIGURES:
            files[f"{stem}.png"] = figure(stem)
        plans = [(p.k0, p.states) for p in sim.replanner.plans]

        def draw_online(path: Path) -> None:
            from stlctl import plot
            from stlctl.plot.online import online_figure

            with plot.drawing_style():
                plot.save(online_figure(res.mission, res.t, res.states, plans), path)

        files["online.png"] = draw_online
    report: dict[str, Any] = {**res.report(), "replans": len(sim.replans)}
    if request is not None:
        report["simulate"] = request
    files["report.json"] = outputs._json(report)
    return files


__all__ = ["FIGURES", "resolve_tracking", "simulate_request", "simulation_files"]
