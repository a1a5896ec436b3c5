"""The closed loop of ``stlctl simulate``: the robot model stepped with noise and delay.

Per sample ``k = 0..K-1``: the moving obstacles whose disc edge is within their ``sensing``
range of the robot's centre are revealed (and stay known); the :class:`Replanner` gives the
control for the measured state ``x_k``; the robot applies the control commanded ``delay``
samples earlier (zero before the first) and moves by the model's step
(``Dynamics.step``) plus Gaussian process noise of ``noise`` (m, rad) on its position and
heading states.  The replanner's guard (:class:`~stlctl.online.tracking.Guard`) keeps each
step's segment :data:`NOISE_GUARD_SIGMAS` σ from the static obstacles and walls, down to a
stop.  Simulated time stands still while a replan runs (its wall seconds are in
:attr:`Simulation.replans`).

The executed trajectory becomes a :class:`~stlctl.result.Result` of the original mission,
judged by :func:`~stlctl.check.check_trajectory` and by the clearance from every moving
obstacle at and between samples; ``solved`` when both accept it, else the last failed
replan's verdict (``infeasible`` with its certificate, or ``unsolved``), else ``unsolved``
(``self_check_failed``) with what check found.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from stlctl.check import check_trajectory
from stlctl.errors import Reason, Status
from stlctl.mission import Mission
from stlctl.moving import MovingObstacle, clearance
from stlctl.online.replanner import BUDGET, TOLERANCE, Replan, Replanner
from stlctl.result import Result


@dataclass(frozen=True, eq=False)
class Simulation:
    """One closed-loop run: the executed ``t``, ``states``, applied ``controls``, the
    replanner (its plans and replans), when each moving obstacle was revealed, the least
    clearance from the moving obstacles, and the executed :class:`Result`."""

    mission: Mission
    seed: int
    noise: float
    delay: int
    t: np.ndarray
    states: np.ndarray
    controls: np.ndarray
    replanner: Replanner
    revealed: dict[str, float]
    moving_clearance: float | None
    result: Result
    options: dict[str, Any] = field(default_factory=dict)

    @property
    def replans(self) -> list[Replan]:
        return self.replanner.replans

    @property
    def accepted(self) -> bool:
        return self.result.status == Status.SOLVED

    def replans_dict(self) -> dict[str, Any]:
        """``replans.json``: the options, every (re)plan, the reveals, the applied controls."""
        return {
            "format": "stlctl.replans/1",
            "mission": self.mission.name,
            "seed": self.seed,
            "options": dict(self.options),
            "replans": [r.to_dict() for r in self.replans],
            "revealed": {k: round(v, 9) for k, v in self.revealed.items()},
            "moving_clearance": None
            if self.moving_clearance is None
            else round(self.moving_clearance, 9),
            "guarded": [[k, a] for k, a in self.replanner.guarded],
            "dodged": [[k, how] for k, how in self.replanner.dodged],
            "applied_controls": np.round(self.controls, 9).tolist(),
        }


def _noise_mask(mission: Mission) -> np.ndarray:
    dyn = mission.robot.dynamics
    mask = np.zeros(dyn.n_state, dtype=bool)
    mask[list(dyn.position)] = True
    if dyn.heading is not None:
        mask[dyn.heading] = True
    return mask


def _sees(m: MovingObstacle, t: float, xy: np.ndarray) -> bool:
    assert m.sensing is not None
    d = m.position(t)[0] - xy
    return float(np.hypot(*d)) - m.radius <= m.sensing


def least_clearance(mission: Mission, t: np.ndarray, xy: np.ndarray) -> float | None:
    """The least gap between the robot's footprint and any moving obstacle, at and between
    samples (None without moving obstacles)."""
    gaps = [
        float(clearance(m, t, xy, mission.robot.radius)[0].min()) for m in mission.moving_obstacles
    ]
    return min(gaps) if gaps else None


NOISE_MARGINS = 5.0
"""Default planning margin under noise: the drift tolerance plus this many noise σ."""


def noise_margin(mission: Mission, noise: float, tolerance: float) -> float:
    """The planning margin (m) ``simulate`` uses under ``noise`` unless told: room for the
    drift allowed before a replan plus :data:`NOISE_MARGINS` σ of one step's noise, never
    less than the mission's own ``optimizer.margin``."""
    return max(mission.optimizer.margin, tolerance + NOISE_MARGINS * noise)


NOISE_SPEED_SIGMAS = 3.0
"""Speed kept in reserve under noise: this many σ of the apparent speed one step's noise
adds (``√2 σ / tau``), so that the executed positions stay within the robot's speed bound
(``check`` judges a file without controls by its speeds)."""


def speed_reserved(mission: Mission, noise: float) -> Mission:
    """``mission`` with its speed bounds ``robot.v`` pulled in by :data:`NOISE_SPEED_SIGMAS`
    σ of the noise's apparent speed (never below half of each bound): what the replanner
    plans and tracks with, while the executed run is judged against the mission's own."""
    if noise <= 0:
        return mission
    reserve = NOISE_SPEED_SIGMAS * math.sqrt(2.0) * noise / mission.tau
    lo, hi = mission.robot.v
    lo2 = min(lo + reserve, lo / 2) if lo < 0 else lo
    hi2 = max(hi - reserve, hi / 2) if hi > 0 else hi
    return replace(mission, robot=replace(mission.robot, v=(lo2, hi2)))


NOISE_GUARD_SIGMAS = 4.0
"""The guard's distance under noise, in σ of one step's noise: the executed segment lies
within the noise's displacement ``|n|`` of the nominal one, and ``P(|n| > 4σ) = e^-8``."""


def simulate(
    mission: Mission,
    *,
    noise: float = 0.0,
    delay: int = 0,
    rate: float = 5.0,
    budget: float | None = BUDGET,
    seed: int = 0,
    tracking: str = "plan",
    tolerance: float = TOLERANCE,
    margin: float | None = None,
    guard: float | None = None,
) -> Simulation:
    """Run the closed loop of ``mission`` for its ``K`` samples (module doc); ``guard`` (m)
    defaults to :data:`NOISE_GUARD_SIGMAS` σ of the noise."""
    if noise < 0 or delay < 0:
        raise ValueError("noise and delay must be >= 0")
    dyn = mission.robot.dynamics
    tau, K = mission.tau, mission.K
    if margin is None and noise > 0:
        margin = noise_margin(mission, noise, tolerance)
    if guard is None:
        guard = NOISE_GUARD_SIGMAS * noise
    rng = np.random.default_rng(seed)
    mask = _noise_mask(mission)
    planner = Replanner(speed_reserved(mission, noise), rate=rate, budget=budget,
                        tracking=tracking, seed=seed, tolerance=tolerance,
                        margin=margin, guard=guard)  # fmt: skip
    X = np.empty((K + 1, dyn.n_state))
    U = np.zeros((K, dyn.n_control))
    X[0] = np.asarray(dyn.x0, dtype=float)
    pending: deque[np.ndarray] = deque(np.zeros(dyn.n_control) for _ in range(delay))
    revealed: dict[str, float] = {}
    hidden = [m for m in mission.moving_obstacles if m.sensing is not None]
    for k in range(K):
        t = k * tau
        for m in hidden:
            if m.name not in revealed and _sees(m, t, X[k, :2]):
                revealed[m.name] = t
        seen = tuple(m for m in hidden if m.name in revealed)
        pending.append(planner.step(t, X[k], seen))
        U[k] = pending.popleft()
        X[k + 1] = dyn.step(X[k], U[k], tau)[0]
        if noise > 0:
            X[k + 1, mask] += rng.normal(0.0, noise, int(mask.sum()))
    T = tau * np.arange(K + 1)
    gap = least_clearance(mission, T, X[:, :2])
    exact = noise == 0  # with noise the states do not follow the model's step: no controls
    chk = check_trajectory(mission, T, X, U if exact else None)
    status, reason, msg = Status.SOLVED, Reason.NONE, "executed trajectory accepted"
    if not chk.satisfied or (gap is not None and gap < 0):
        why = list(chk.reasons) or ([] if chk.satisfied else ["robustness < 0"])
        if gap is not None and gap < 0:
            why.append(f"a moving obstacle comes {-gap:.3g} m into the robot's footprint")
        failed = planner.verdict
        if failed is not None and failed.status in (Status.INFEASIBLE, Status.UNSOLVED):
            status, reason = failed.status, failed.reason
            msg = f"replan at t = {failed.t:g} s: {failed.message}; executed: {'; '.join(why)}"
        else:
            status, reason = Status.UNSOLVED, Reason.SELF_CHECK_FAILED
            msg = "executed trajectory rejected: " + "; ".join(why)
    cert = None
    if status == Status.INFEASIBLE and planner.last_failure is not None:
        cert = planner.last_failure.certificate
    result = Result(
        mission, status, reason, msg, seed, t=T, states=X, controls=U, check=chk,
        seconds={"replan": sum(r.seconds for r in planner.replans)}, certificate=cert,
    )  # fmt: skip
    options = {"noise": noise, "delay": delay, "rate": rate, "budget": budget}
    options.update(tracking=tracking, tolerance=tolerance, margin=margin, guard=guard)
    return Simulation(mission, seed, noise, delay, T, X, U, planner, revealed, gap, result, options)


__all__ = [
    "NOISE_GUARD_SIGMAS",
    "NOISE_MARGINS",
    "NOISE_SPEED_SIGMAS",
    "Simulation",
    "least_clearance",
    "noise_margin",
    "simulate",
    "speed_reserved",
]
