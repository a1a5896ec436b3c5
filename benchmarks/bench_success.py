"""Part 2: success over many seeds, in-process (``stlctl.pipeline.solve``), on a process pool.

(a) planner only (``stop_after="stitch"``): the global waypoints Γ (eq. 21), read as a
    trajectory of positions at ``t = k tau``, must satisfy the spec by the monitor, keep every
    segment off the obstacles and inside the workspace (``check_trajectory`` without controls),
    and never move faster than ``v_max`` between samples — issue 3's "99 of 100 seeds".
(b) full solve: status ``solved`` and the independent ``check_trajectory`` satisfied.
Timings here come from a loaded 2-worker pool and are informative only.

A mission named ``infeasible-*`` is infeasible by construction: a seed counts as a success
(for (a) and (b) alike) when ``solve`` says ``infeasible`` with reason ``unreachable`` within
``INFEASIBLE_SECONDS`` (issue 13: "answered fast, with the right reason").
"""

from __future__ import annotations

import multiprocessing
import time
import warnings
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
from bench_common import certificate_kind, machine_info, median, merge_missions, say

_MISSIONS: dict[str, Any] = {}

INFEASIBLE_SECONDS = 5.0
"""An ``infeasible-*`` mission must be answered within this many seconds (wall)."""


def expects_infeasible(path: str | Path) -> bool:
    """Missions named ``infeasible-*`` are infeasible on purpose (missions/ header comments)."""
    return Path(path).stem.startswith("infeasible-")


def _infeasible_verdict(res: Any, seconds: float) -> dict[str, Any]:
    cert = getattr(res, "certificate", None)
    ok = (
        res.status.value == "infeasible"
        and res.reason.value == "unreachable"
        and cert is not None
        and seconds < INFEASIBLE_SECONDS
    )
    out = {"ok": bool(ok), "status": res.status.value, "reason": res.reason.value}
    out["certificate"] = certificate_kind(res)
    return out


def _mission(path: str) -> Any:
    from stlctl.mission import load_mission_file

    if path not in _MISSIONS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            _MISSIONS[path] = load_mission_file(path)
    return _MISSIONS[path]


def check_waypoints(mission: Any, waypoints: np.ndarray) -> dict[str, Any]:
    """Judge Γ ``(K+1, 3)`` ``[t, x, y]`` as a trajectory: spec, segments, workspace, speed."""
    from stlctl.check import check_trajectory

    wp = np.asarray(waypoints, dtype=float)
    t, xy = wp[:, 0], wp[:, 1:3]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        chk = check_trajectory(mission, t, xy)
    dt = np.diff(t)
    speed = float(np.max(np.hypot(*np.diff(xy, axis=0).T) / dt)) if len(dt) else 0.0
    v_max = mission.robot.v_max
    res = {
        "spec_ok": bool(chk.robustness >= 0),
        "robustness": float(chk.robustness),
        "collisions": len(chk.collisions),
        "outside_workspace": len(chk.outside_workspace),
        "max_speed": speed,
        "speed_ok": bool(speed <= v_max * (1 + 1e-9)),
        "warnings": [str(w.message) for w in caught],
    }
    res["ok"] = bool(
        res["spec_ok"] and res["speed_ok"] and not res["collisions"] and not chk.outside_workspace
    )
    return res


def run_seed(path: str, seed: int, full: bool = True) -> dict[str, Any]:
    """One seed of one mission: planner-only judgement and (optionally) a full solve."""
    from stlctl.pipeline import solve

    m = _mission(path)
    row: dict[str, Any] = {"mission": Path(path).stem, "seed": seed}
    if expects_infeasible(path):
        t0 = time.perf_counter()
        res = solve(m, seed=seed)
        row["planner_s"] = row["solve_s"] = time.perf_counter() - t0
        row["planner"] = _infeasible_verdict(res, row["solve_s"])
        row["expect"] = "infeasible"
        if full:
            row["status"] = res.status.value
            row["reason"] = res.reason.value
            row["certificate"] = certificate_kind(res)
            row["check_satisfied"] = False
            row["full_ok"] = row["planner"]["ok"]
            row["plans"] = res.attempts.get("plans")
            row["path_length"] = None
        return row
    t0 = time.perf_counter()
    res = solve(m, seed=seed, stop_after="stitch")
    row["planner_s"] = time.perf_counter() - t0
    if res.plan is None:
        row["planner"] = {"ok": False, "status": res.status.value, "reason": res.reason.value}
    else:
        row["planner"] = check_waypoints(m, res.plan.waypoints)
    if full:
        t0 = time.perf_counter()
        res = solve(m, seed=seed)
        row["solve_s"] = time.perf_counter() - t0
        row["status"] = res.status.value
        row["reason"] = res.reason.value
        row["certificate"] = certificate_kind(res)
        row["check_satisfied"] = bool(res.check is not None and res.check.satisfied)
        row["full_ok"] = bool(res.solved and row["check_satisfied"])
        row["plans"] = res.attempts.get("plans")
        row["path_length"] = res.path_length
    return row


def _planner_failure(p: dict[str, Any]) -> str:
    if p.get("status") in ("infeasible",) and p.get("reason") == "unreachable":
        if "certificate" in p and not p["certificate"]:
            return "infeasible (unreachable) without a certificate"
        return f"infeasible (unreachable) but not within {INFEASIBLE_SECONDS:g} s"
    if "status" in p:
        return f"{p['status']} ({p['reason']})"
    bad = [
        name
        for name, ok in (
            ("spec", p["spec_ok"]),
            ("speed", p["speed_ok"]),
            ("collision", not p["collisions"]),
            ("workspace", not p["outside_workspace"]),
        )
        if not ok
    ]
    return "+".join(bad)


def _full_failure(r: dict[str, Any]) -> str:
    if r.get("expect") == "infeasible":
        return _planner_failure(r["planner"])
    return f"{r['status']} ({r['reason']})" if r["status"] != "solved" else "check failed"


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Counts and reasons of one mission's seeds."""
    full = [r for r in rows if "full_ok" in r]
    return {
        "expect": "infeasible" if any(r.get("expect") == "infeasible" for r in rows) else "solved",
        "seeds": len(rows),
        "planner_ok": sum(r["planner"]["ok"] for r in rows),
        "planner_failures": dict(
            Counter(_planner_failure(r["planner"]) for r in rows if not r["planner"]["ok"])
        ),
        "planner_max_speed": max(
            (r["planner"]["max_speed"] for r in rows if "max_speed" in r["planner"]), default=None
        ),
        "planner_median_s": median(r["planner_s"] for r in rows),
        "full_seeds": len(full),
        "full_ok": sum(r["full_ok"] for r in full),
        "full_failures": dict(Counter(_full_failure(r) for r in full if not r["full_ok"])),
        "planner_failed_seeds": [r["seed"] for r in rows if not r["planner"]["ok"]],
        "full_failed_seeds": [r["seed"] for r in full if not r["full_ok"]],
        "retried_plans": sum(1 for r in full if (r.get("plans") or 1) > 1),
        "solve_median_s": median(r["solve_s"] for r in full),
    }


def run(missions: list[Path], seeds: int, jobs: int, full: bool = True) -> dict[str, Any]:
    """Part 2 over ``missions`` x ``range(seeds)`` on ``jobs`` worker processes."""
    rows: dict[str, list[dict[str, Any]]] = {m.stem: [] for m in missions}
    ctx = multiprocessing.get_context("spawn")
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx) as pool:
        futs = [(m, pool.submit(run_seed, str(m), s, full)) for m in missions for s in range(seeds)]
        done_per: Counter[str] = Counter()
        for m, fut in futs:
            rows[m.stem].append(fut.result())
            done_per[m.stem] += 1
            if done_per[m.stem] == seeds:
                s = summarise(rows[m.stem])
                say(
                    f"success {m.stem}: planner {s['planner_ok']}/{seeds}, "
                    f"full {s['full_ok']}/{s['full_seeds']}"
                )
    return {
        "meta": machine_info(part="success", seeds=seeds, jobs=jobs),
        "bench_seconds": round(time.perf_counter() - t0, 1),
        "summary": {name: summarise(rs) for name, rs in rows.items()},
        "runs": rows,
    }


def merge(previous: dict[str, Any] | None, data: dict[str, Any]) -> dict[str, Any]:
    """``data`` (a run over some missions) laid over ``previous`` (results/success.json), so
    ``--mission`` updates only those rows (:func:`bench_common.merge_missions`)."""
    return merge_missions(previous, data)
