"""Part 3: scaling sweeps on Scenario 1 (paper §4, eq. 24), modified in memory.

- ``tau``: 0.1 -> 0.01 s, i.e. K = 600 -> 6000 (the spec's bounds stay in seconds);
- ``horizon``: every time bound inside ``[a,b]`` of the spec scaled by 1, 2, 4;
- ``obstacles``: Scenario 1's five obstacles replaced by N random small boxes;
- ``subtasks``: N generated ``F`` / ``F G`` sub-tasks (eq. 4) on Scenario 1's regions.

Each point is solved in-process (``stlctl.pipeline.solve``) after a warm-up solve, so the
seconds exclude interpreter start and imports; seeds are the outer loop, so load bursts on
a shared machine hit all points of a sweep alike.  The ``tau`` sweep is also run as whole
``stlctl solve`` processes (wall time and peak memory, as in part 1).  Last, every mission
of ``missions/`` is solved at tau / ``FINER`` (K x 10: what a user trying tau = 0.01 meets).
"""

from __future__ import annotations

import re
import tempfile
import time
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from bench_common import SCENARIO_1, certificate_kind, machine_info, median, say

_INTERVAL = re.compile(r"\[\s*([-+0-9.eE]+)\s*,\s*([-+0-9.eE]+)\s*\]")

# Scenario 1's regions in a visiting order whose consecutive regions are a few metres apart.
SUBTASK_REGIONS = ("p1", "p6", "p3", "p5", "p4", "p2")
FINER = 10  # every mission is also solved at tau / FINER


def _fmt(x: float) -> str:
    return f"{round(x, 9):g}"


def scale_spec_times(spec: str, factor: float) -> str:
    """Every interval ``[a,b]`` of an STL spec string with ``a`` and ``b`` multiplied."""
    return _INTERVAL.sub(
        lambda m: f"[{_fmt(float(m.group(1)) * factor)},{_fmt(float(m.group(2)) * factor)}]",
        spec,
    )


def subtask_spec(n: int, horizon: float = 60.0, regions: Sequence[str] = SUBTASK_REGIONS) -> str:
    """``n`` sub-tasks with consecutive windows spread over ``[0, horizon]``.

    Sub-task ``i`` has the window ``[round(i H / n), round((i+1) H / n)]`` (whole seconds) and
    region ``regions[i % len(regions)]``; every third one is a reach-and-stay ``F[a,b-2]
    G[0,2] r`` (its ATI is the window), the others are ``F[a,b] r``.
    """
    if n < 1:
        raise ValueError("need at least one sub-task")
    parts = []
    for i in range(n):
        a, b = round(i * horizon / n), round((i + 1) * horizon / n)
        r = regions[i % len(regions)]
        if i % 3 == 2 and b - a >= 4:
            parts.append(f"F[{a},{b - 2}] G[0,2] {r}")
        else:
            parts.append(f"F[{a},{b}] {r}")
    return " & ".join(parts)


def random_boxes(
    n: int,
    rng: np.random.Generator,
    workspace: tuple[float, float, float, float],
    keep_out: Sequence[Any],
    *,
    side: tuple[float, float] = (0.08, 0.2),
    gap: float = 0.2,
    tries: int = 20000,
) -> list[list[float]]:
    """Up to ``n`` random axis-aligned boxes ``[x0, y0, x1, y1]`` inside ``workspace``.

    A box is kept only when it stays ``gap`` away from every ``keep_out`` shapely geometry
    (regions, a disc around the start) and from every box already placed (so passages of at
    least ``gap`` remain); gives up after ``tries`` candidates (fewer boxes are returned).
    """
    import shapely

    x0, y0, x1, y1 = workspace
    placed: list[list[float]] = []
    geoms: list[Any] = []
    blocked = shapely.union_all([g.buffer(gap) for g in keep_out]) if keep_out else None
    for _ in range(tries):
        if len(placed) >= n:
            break
        w, h = rng.uniform(*side, size=2)
        cx = rng.uniform(x0 + gap + w / 2, x1 - gap - w / 2)
        cy = rng.uniform(y0 + gap + h / 2, y1 - gap - h / 2)
        box = [cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2]
        g = shapely.box(*box)
        if blocked is not None and g.intersects(blocked):
            continue
        if any(g.distance(o) < gap for o in geoms):
            continue
        placed.append([round(v, 4) for v in box])
        geoms.append(g)
    return placed


def base_dict() -> dict[str, Any]:
    """Scenario 1 as a plain mission dict (``mission_to_dict``)."""
    from stlctl.mission import load_mission_file, mission_to_dict

    return mission_to_dict(load_mission_file(SCENARIO_1))


def with_tau(d: dict[str, Any], tau: float) -> dict[str, Any]:
    """Scenario 1 sampled at ``tau`` (K = 60 / tau)."""
    return {**d, "tau": tau, "name": f"{d['name']}-tau{_fmt(tau)}"}


def with_horizon(d: dict[str, Any], factor: float) -> dict[str, Any]:
    """Scenario 1 with every time bound of the spec scaled by ``factor``."""
    return {**d, "spec": scale_spec_times(d["spec"], factor), "name": f"{d['name']}-h{factor:g}"}


def with_obstacles(d: dict[str, Any], n: int, seed: int) -> dict[str, Any]:
    """Scenario 1 with ``n`` random boxes (layout from ``seed``) instead of its obstacles."""
    import shapely

    from stlctl.mission import load_mission

    m = load_mission(d)
    ws = m.workspace.geom.bounds
    keep = [r.geom for r in m.regions.values()]
    keep.append(shapely.Point(m.robot.start[:2]).buffer(0.5))
    boxes = random_boxes(n, np.random.default_rng(10_000 + seed), ws, keep)
    return {**d, "obstacles": [{"box": b} for b in boxes], "name": f"{d['name']}-obs{n}"}


def with_subtasks(d: dict[str, Any], n: int) -> dict[str, Any]:
    """Scenario 1's map with ``n`` generated sub-tasks over 60 s (K stays 600)."""
    return {**d, "spec": subtask_spec(n), "name": f"{d['name']}-sub{n}"}


def solve_point(d: dict[str, Any], seed: int, time_limit: float) -> dict[str, Any]:
    """Load and solve one mission dict in-process; seconds, status, K, verified."""
    from stlctl.mission import load_mission
    from stlctl.pipeline import solve

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = load_mission(d)
    t0, c0 = time.perf_counter(), time.process_time()
    r = solve(m, seed=seed, time_limit=time_limit)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return {
        "seed": seed,
        "K": m.K,
        "obstacles": len(m.obstacles),
        "seconds": round(wall, 4),
        "cpu_s": round(cpu, 4),
        "stages": {k: round(v, 4) for k, v in r.seconds.items()},
        "status": r.status.value,
        "reason": r.reason.value,
        "certificate": certificate_kind(r),
        "verified": bool(r.solved and r.check is not None and r.check.satisfied),
        "plans": r.attempts.get("plans"),
        "iterations": r.optimiser.get("iterations"),
        "coarse": (r.optimiser.get("coarse") or {}).get("status"),
        "path_length": r.path_length,
    }


def _why(row: dict[str, Any]) -> str:
    return "check failed" if row["status"] == "solved" else f"{row['status']} ({row['reason']})"


def _point_summary(value: float, rows: list[dict[str, Any]]) -> dict[str, Any]:
    ok = [r for r in rows if r["verified"]]
    stages = sorted({s for r in rows for s in r["stages"]} - {"parse", "total"})
    return {
        "value": value,
        "K": rows[0]["K"],
        "obstacles": median(r["obstacles"] for r in rows),
        "seeds": len(rows),
        "verified": len(ok),
        "seconds_median": median(r["seconds"] for r in rows),
        "cpu_median_s": median(r["cpu_s"] for r in rows),
        "seconds_median_verified": median(r["seconds"] for r in ok),
        "stage_median_s": {s: median(r["stages"].get(s) for r in rows) for s in stages},
        "failures": [
            f"{why}: seed(s) " + ", ".join(str(r["seed"]) for r in rows if _why(r) == why)
            for why in sorted({_why(r) for r in rows if not r["verified"]})
        ],
        "runs": rows,
    }


def sweep(
    name: str,
    values: Sequence[float],
    make: Callable[[float, int], dict[str, Any]],
    seeds: int,
    time_limit: float,
) -> list[dict[str, Any]]:
    """Solve ``make(value, seed)`` for every value and seed; one summary per value.

    Seeds run in the outer loop and values in the inner one, so a burst of load on the
    (shared) machine hits every value alike instead of one point of the sweep.
    """
    rows: dict[float, list[dict[str, Any]]] = {v: [] for v in values}
    for s in range(seeds):
        for v in values:
            rows[v].append(solve_point(make(v, s), s, time_limit))
    out = []
    for v in values:
        p = _point_summary(v, rows[v])
        say(
            f"scaling {name}={v:g}: K={p['K']} median {p['seconds_median']:.2f}s "
            f"verified {p['verified']}/{seeds}"
        )
        out.append(p)
    return out


def tau_cli(base: dict[str, Any], taus: Sequence[float], seeds: int) -> list[dict[str, Any]]:
    """The tau sweep as whole ``stlctl solve`` processes (wall time, peak memory)."""
    from bench_whole import run_one

    out = []
    with tempfile.TemporaryDirectory(prefix="stlctl-bench-tau-") as tmp:
        work = Path(tmp)
        paths = {}
        for tau in taus:
            d = with_tau(base, tau)
            paths[tau] = work / f"{d['name']}.yaml"
            paths[tau].write_text(yaml.safe_dump(d, sort_keys=False))
        runs: dict[float, list[dict[str, Any]]] = {tau: [] for tau in taus}
        for s in range(seeds):  # seeds outer, as in sweep()
            for tau in taus:
                runs[tau].append(run_one(paths[tau], s, work))
        for tau in taus:
            rows = runs[tau]
            ok = [r for r in rows if r["check_exit"] == 0]
            out.append(
                {
                    "value": tau,
                    "K": rows[0]["K"],
                    "seeds": seeds,
                    "verified": len(ok),
                    "wall_median_s": median(r["wall_s"] for r in rows),
                    "cpu_median_s": median(r["cpu_s"] for r in rows if r["cpu_s"]),
                    "peak_mb_median": median(r["peak_mb"] for r in rows if r["peak_mb"]),
                    "peak_mb_max": max((r["peak_mb"] or 0.0) for r in rows),
                }
            )
            say(f"scaling tau (CLI) {tau:g}: {out[-1]['wall_median_s']:.2f}s")
    return out


def finer(path: Path, factor: int) -> dict[str, Any]:
    """A mission file sampled ``factor`` times finer (tau / factor, K x factor)."""
    from stlctl.mission import load_mission_file, mission_to_dict

    d = mission_to_dict(load_mission_file(path))
    return {**d, "tau": d["tau"] / factor, "name": f"{d['name']}-tau-over-{factor}"}


def every_mission_finer(
    factor: int, seeds: int, time_limit: float, missions: Sequence[Path] | None = None
) -> list[dict[str, Any]]:
    """Every ``missions/*.yaml`` at tau / ``factor`` (in-process, seeds outer)."""
    from bench_common import mission_files

    files = list(missions) if missions is not None else mission_files()
    rows: dict[str, list[dict[str, Any]]] = {f.stem: [] for f in files}
    dicts = {f.stem: finer(f, factor) for f in files}
    for s in range(seeds):
        for stem, d in dicts.items():
            rows[stem].append(solve_point(d, s, time_limit))
    out = []
    for stem, rs in rows.items():
        p = _point_summary(factor, rs)
        p["mission"] = stem
        p["seconds_max"] = max(r["seconds"] for r in rs)
        p["coarse_converged"] = sum(r.get("coarse") == "Solve_Succeeded" for r in rs)
        say(
            f"scaling {stem} at tau/{factor}: K={p['K']} median {p['seconds_median']:.2f}s "
            f"verified {p['verified']}/{len(rs)}"
        )
        out.append(p)
    return out


def run(quick: bool, seeds: int, time_limit: float = 60.0) -> dict[str, Any]:
    """All four sweeps (smaller ones with ``quick``)."""
    base = base_dict()
    taus = (0.1, 0.01) if quick else (0.1, 0.05, 0.02, 0.01)
    factors = (1, 2) if quick else (1, 2, 4)
    n_obs = (5, 50) if quick else (5, 20, 50, 100, 200)
    n_sub = (2, 6) if quick else (2, 4, 6, 8, 10, 12)
    say("scaling: warm-up solve")
    solve_point(base, 0, time_limit)
    t0 = time.perf_counter()
    res = {
        "tau": sweep("tau", taus, lambda v, s: with_tau(base, v), seeds, time_limit),
        "horizon": sweep("horizon", factors, lambda v, s: with_horizon(base, v), seeds, time_limit),
        "obstacles": sweep(
            "obstacles", n_obs, lambda v, s: with_obstacles(base, int(v), s), seeds, time_limit
        ),
        "subtasks": sweep(
            "subtasks", n_sub, lambda v, s: with_subtasks(base, int(v)), seeds, time_limit
        ),
    }
    cli = tau_cli(base, taus, seeds)
    fine = every_mission_finer(FINER, seeds, time_limit)
    return {
        "meta": machine_info(part="scaling", seeds=seeds, quick=quick, time_limit=time_limit),
        "bench_seconds": round(time.perf_counter() - t0, 1),
        "sweeps": res,
        "tau_cli": cli,
        "finer": {"factor": FINER, "missions": fine},
        "specs": {
            "horizon": {f"x{f:g}": scale_spec_times(base["spec"], f) for f in factors},
            "subtasks": {str(n): subtask_spec(n) for n in n_sub},
        },
    }
