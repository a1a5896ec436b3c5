"""Part ``team`` (issue 14): team missions (missions/teams/), success and whole-process time.

- **success**: every team mission x ``seeds`` seeds, solved in-process
  (:func:`stlctl.team.steps.solve_team`) on ``jobs`` worker processes; every ``solved``
  result is written (:func:`stlctl.team.outputs.write_team_result`) and re-judged by
  ``stlctl check --json`` in a separate process (per robot and every pair's distance at and
  between samples).  A solved result that check rejects is a bug; the target is >= 99 %.
- **whole process**: ``stlctl solve M --no-plots -q --seed s`` in fresh processes, seeds
  ``0..repeat-1``, one at a time (nothing else of the benchmark running), median wall time
  and median CPU time (user + system of the child), the CPU median (or the wall median of
  results without it) against the targets of issue 14 (2 robots <= 1.5 s, 4 <= 3 s,
  8 <= 8 s on 2 cores).
- **robots**: the same map (a ring about a pillar, robots swapping to antipodal points) with
  2, 4 and 8 robots, whole-process median against the number of robots and the cost per robot.

``python benchmarks/bench_team.py [--seeds N] [--repeat R] [-j J] [--only NAME]`` writes
``benchmarks/results/team.json``; :func:`run` is the entry ``benchmarks/run.py`` calls.
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bench_common import ROOT, certificate_kind, child_env, machine_info, median, say, write_json
from bench_random import _check_process as check_process

MISSIONS = ROOT / "missions" / "teams"
TARGETS = {2: 1.5, 4: 3.0, 8: 8.0}
SUCCESS_TARGET = 0.99
RING_SIZES = (2, 4, 8)
DEFAULT_TIME_LIMIT = 30.0
SLOW = ("shift-32",)


def team_missions(only: Sequence[str] | None = None) -> list[Path]:
    """``missions/teams/*.yaml``, sorted, optionally only the stems containing a given name;
    not the ``mastl-*`` missions of 8-32 robots (part ``teamscale``, bench_teamscale.py) nor
    the 32-robot figure mission ``shift-32`` (minutes per solve today)."""
    files = sorted(
        f for f in MISSIONS.glob("*.yaml") if not f.stem.startswith("mastl-") and f.stem not in SLOW
    )
    return [f for f in files if not only or any(o in f.stem for o in only)]


def ring_mission(n: int) -> dict[str, Any]:
    """``n`` robots on a circle of radius 4.5 about a pillar, each to the antipodal point and
    staying there 5 s (the map of missions/teams/pillar-swap-8.yaml, any ``n``)."""
    c, rad = 6.0, 4.5
    robots, regions, spec = {}, {}, []
    for i in range(n):
        a = 2 * math.pi * i / n
        x, y = c + rad * math.cos(a), c + rad * math.sin(a)
        robots[f"r{i}"] = {
            "start": [
                round(x, 4),
                round(y, 4),
                round(math.remainder(a + math.pi / 2, 2 * math.pi), 6),
            ],
            "v": [-1, 1],
            "omega": [-1, 1],
            "radius": 0.2,
        }
        regions[f"p{i}"] = {
            "box": [round(x - 0.4, 4), round(y - 0.4, 4), round(x + 0.4, 4), round(y + 0.4, 4)]
        }
        spec.append(f"F[0,40] G[0,5] r{i}.p{(i + n // 2) % n}")
    return {
        "name": f"ring-{n}",
        "version": 2,
        "workspace": {"box": [0, 0, 12, 12]},
        "tau": 0.1,
        "robots": robots,
        "separation": 0.1,
        "obstacles": [{"circle": {"center": [c, c], "radius": 1.2}}],
        "regions": regions,
        "spec": " & ".join(spec),
    }


def solve_seed(path: str, seed: int, time_limit: float) -> dict[str, Any]:
    """One in-process solve of a team mission; a ``solved`` result judged by
    ``stlctl check --json`` in another process (bench_random).  A JSON-ready row."""
    from stlctl.team.mission import load_any
    from stlctl.team.outputs import write_team_result
    from stlctl.team.steps import solve_team

    team = load_any(Path(path))
    t0 = time.perf_counter()
    res = solve_team(team, seed=seed, time_limit=time_limit)
    row: dict[str, Any] = {
        "seed": seed,
        "status": res.status.value,
        "reason": res.reason.value,
        "certificate": certificate_kind(res),
        "seconds": round(time.perf_counter() - t0, 3),
        "order": list(res.order),
    }
    if not res.solved:
        row["message"] = res.message[:300]
        return row
    with tempfile.TemporaryDirectory() as tmp:
        write_team_result(res, Path(tmp) / "out", plots=False)
        row["check"] = check_process(Path(tmp) / "out" / "trajectory.json")
    row["rejected"] = not (row["check"]["satisfied"] and row["check"]["exit_code"] == 0)
    return row


def success(paths: Sequence[Path], seeds: int, jobs: int, time_limit: float) -> dict[str, Any]:
    """Seeds ``0..seeds-1`` of every mission on ``jobs`` spawned workers: stem -> summary."""
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx) as pool:
        futs = {
            p.stem: [pool.submit(solve_seed, str(p), s, time_limit) for s in range(seeds)]
            for p in paths
        }
        out: dict[str, Any] = {}
        for stem, fs in futs.items():
            rows = [f.result() for f in fs]
            solved = [r for r in rows if r["status"] == "solved"]
            rejected = [r for r in solved if r["rejected"]]
            secs = [r["seconds"] for r in rows]
            out[stem] = {
                "seeds": seeds,
                "solved": len(solved) - len(rejected),
                "rejected": len(rejected),
                "success": (len(solved) - len(rejected)) / seeds,
                "median_seconds": median(secs),
                "max_seconds": max(secs),
                "failures": [r for r in rows if r["status"] != "solved" or r.get("rejected")],
            }
            say(
                f"team {stem}: {out[stem]['solved']}/{seeds} solved and accepted by check "
                f"(rejected {len(rejected)}), in-process median "
                f"{out[stem]['median_seconds']:.2f} s, max {out[stem]['max_seconds']:.2f} s"
            )
    return out


def whole_process(path: Path, repeat: int, time_limit: float) -> dict[str, Any]:
    """``stlctl solve --no-plots -q --seed s`` in fresh processes, ``s = 0..repeat-1``."""
    times, cpu, codes = [], [], []
    load0 = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        for s in range(repeat):
            cmd = [
                sys.executable,
                "-m",
                "stlctl",
                "solve",
                str(path),
                "--no-plots",
                "-q",
                "--seed",
                str(s),
                "--time-limit",
                str(time_limit),
                "-o",
                str(Path(tmp) / f"run-{s}"),
            ]
            t0, c0 = time.perf_counter(), _children_cpu()
            proc = subprocess.run(cmd, capture_output=True, check=False, env=child_env())
            times.append(round(time.perf_counter() - t0, 3))
            cpu.append(round(_children_cpu() - c0, 3))
            codes.append(proc.returncode)
    return {
        "median": median(times),
        "max": max(times),
        "times": times,
        "cpu_median": median(cpu),
        "cpu_max": max(cpu),
        "cpu_times": cpu,
        "exit_codes": codes,
        "load_before": round(load0, 2),
        "load_after": round(os.getloadavg()[0], 2),
    }


def _children_cpu() -> float:
    """CPU seconds (user + system) of the waited-for child processes so far."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def robots_sweep(repeat: int, time_limit: float) -> list[dict[str, Any]]:
    """Whole-process time of the ring mission with 2, 4, 8 robots, and the cost per robot."""
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in RING_SIZES:
            p = Path(tmp) / f"ring-{n}.yaml"
            p.write_text(yaml.safe_dump(ring_mission(n), sort_keys=False))
            w = whole_process(p, repeat, time_limit)
            rows.append(
                {"robots": n, "target": TARGETS.get(n), **w, "per_robot": round(w["median"] / n, 3)}
            )
            say(
                f"team ring-{n}: whole process median {w['median']:.2f} s "
                f"({w['median'] / n:.2f} s per robot)"
            )
    return rows


def run(
    seeds: int = 100,
    repeat: int = 10,
    jobs: int = 2,
    time_limit: float = DEFAULT_TIME_LIMIT,
    only: Sequence[str] | None = None,
) -> dict[str, Any]:
    """The whole part: whole-process times first (alone on the machine), then the robots
    sweep, then the success runs on ``jobs`` workers.  The ``team.json`` contents."""
    from stlctl.team.mission import load_any

    t0 = time.perf_counter()
    paths = team_missions(only)
    rows = []
    for p in paths:
        team = load_any(p)
        n = len(team.robots)
        w = whole_process(p, repeat, time_limit) if repeat else {}
        rows.append(
            {
                "mission": p.stem,
                "robots": n,
                "K": team.K,
                "target": TARGETS.get(n),
                "whole_process": w,
            }
        )
        if w:
            say(
                f"team {p.stem}: {n} robots, whole process median {w['median']:.2f} s "
                f"(target {TARGETS.get(n)} s), load {w['load_before']}"
            )
    sweep = robots_sweep(repeat, time_limit) if repeat and not only else []
    ok = success(paths, seeds, jobs, time_limit) if seeds else {}
    for row in rows:
        row["success"] = ok.get(row["mission"], {})
    meta = machine_info(part="team", seeds=seeds, repeat=repeat, jobs=jobs, time_limit=time_limit)
    return {
        "meta": meta,
        "bench_seconds": round(time.perf_counter() - t0, 1),
        "missions": rows,
        "robots_sweep": sweep,
    }


def targets(data: dict[str, Any] | None) -> list[tuple[str, str, bool | None]]:
    """Rows ``(target, measured, ok)`` of the targets table for the team part."""
    if not data:
        return []
    out: list[tuple[str, str, bool | None]] = []
    for row in data["missions"]:
        s, w = row.get("success") or {}, row.get("whole_process") or {}
        if s:
            out.append(
                (
                    f"team {row['mission']}: >= 99 % of {s['seeds']} seeds solved and "
                    "accepted by `stlctl check` (another process)",
                    f"{s['solved']}/{s['seeds']}, {s['rejected']} rejected",
                    s["solved"] >= SUCCESS_TARGET * s["seeds"] and not s["rejected"],
                )
            )
        if w and row["target"] is not None:
            cpu = w.get("cpu_median")
            got = f"{w['median']:.2f} s median (load {w['load_before']})"
            if cpu is not None:
                got = f"{cpu:.2f} s CPU median, wall {got}"
            out.append(
                (
                    f"team {row['mission']} ({row['robots']} robots): whole process "
                    f"<= {row['target']} s",
                    got,
                    (w["median"] if cpu is None else cpu) <= row["target"],
                )
            )
    return out


def render_lines(data: dict[str, Any] | None) -> list[str]:
    """The README's paragraph on teams: a table per mission and the robots sweep."""
    if not data:
        return []
    lines = [
        "**Teams** (`benchmarks/bench_team.py`; success: in-process solves, every "
        "`solved` re-judged by `stlctl check --json` in another process, pairs included; "
        "time: whole `stlctl solve --no-plots -q` processes):",
        "",
        "| team mission | robots | K | solved / seeds | rejected | whole process median | target |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in data["missions"]:
        s, w = row.get("success") or {}, row.get("whole_process") or {}
        solved = f"{s['solved']}/{s['seeds']}" if s else "–"
        rej = str(s["rejected"]) if s else "–"
        med = f"{w['median']:.2f} s" if w else "–"
        tgt = "–" if row["target"] is None else f"<= {row['target']} s"
        lines.append(
            f"| {row['mission']} | {row['robots']} | {row['K']} | {solved} | {rej} "
            f"| {med} | {tgt} |"
        )
    if data.get("robots_sweep"):
        cells = ", ".join(
            f"{r['robots']} robots {r['median']:.2f} s ({r['per_robot']:.2f} s per robot)"
            for r in data["robots_sweep"]
        )
        lines += ["", f"Robots sweep (one ring map about a pillar, antipodal swaps): {cells}."]
    return [*lines, ""]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=100, help="success seeds per mission")
    ap.add_argument("--repeat", type=int, default=10, help="whole processes per mission")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT)
    ap.add_argument("--only", action="append", help="only missions whose stem contains this")
    ap.add_argument("--name", default="team", help="results/<name>.json (default team)")
    a = ap.parse_args(argv)
    data = run(a.seeds, a.repeat, a.jobs, a.time_limit, a.only)
    say(f"wrote {write_json(a.name, data)}")
    for target, measured, ok in targets(data):
        say(f"{'ok' if ok else 'MISSED':8} {target}: {measured}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
