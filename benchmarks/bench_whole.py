"""Part 1: whole-process ``stlctl solve --no-plots -q`` runs, one subprocess per (mission, seed).

Wall time is measured around the subprocess with ``time.perf_counter`` (interpreter start,
imports, solve, output files).  Peak memory is the solve process's maximum resident set size
as reported by GNU ``/usr/bin/time -f %M`` (the kernel's ``ru_maxrss`` of that one child,
read by ``wait4``), or, without GNU time, by a ``python -c`` wrapper that runs the CLI
in-process and prints ``getrusage(RUSAGE_SELF).ru_maxrss`` at exit.  Every trajectory is then
judged by a separate ``stlctl check trajectory.json --json`` process; a run counts as verified
only when that exits 0.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path
from typing import Any

from bench_common import (
    TIME_TOOL,
    certificate_kind,
    child_env,
    machine_info,
    median,
    percentile,
    say,
    stlctl_exe,
)

# Runs the CLI in this process and writes "ru_maxrss(KiB) user_s sys_s" to the file in argv[1].
_RSS_WRAPPER = """
import resource, sys
out = sys.argv.pop(1)
sys.argv[0] = "stlctl"
from stlctl.cli import main
try:
    main()
finally:
    with open(out, "w") as fh:
        ru = resource.getrusage(resource.RUSAGE_SELF)
        fh.write(f"{ru.ru_maxrss} {ru.ru_utime} {ru.ru_stime}")
"""


def solve_command(mission: Path, out: Path, seed: int, rss_file: Path) -> list[str]:
    """The command line that runs one solve and leaves "peak RSS (KiB) user_s sys_s" of the
    solve process in ``rss_file``."""
    args = ["solve", str(mission), "--no-plots", "-q", "-o", str(out), "--seed", str(seed)]
    if shutil.which(TIME_TOOL):
        return [TIME_TOOL, "-f", "%M %U %S", "-o", str(rss_file), str(stlctl_exe()), *args]
    return [sys.executable, "-c", _RSS_WRAPPER, str(rss_file), *args]


def _read_report(out: Path) -> dict[str, Any] | None:
    for name in ("report.json", "last-failure.json"):
        path = out / name
        if path.exists():
            return json.loads(path.read_text())
    return None


def read_usage(path: Path) -> tuple[float | None, float | None]:
    """(peak RSS in MiB, user + system CPU seconds) from the file ``solve_command`` names."""
    try:
        text = path.read_text().strip().splitlines()
    except OSError:
        return None, None
    # GNU time puts "Command exited with non-zero status N" before its line when exit != 0
    for line in reversed(text):
        parts = line.split()
        try:
            kib, user, sys_s = int(parts[0]), float(parts[1]), float(parts[2])
        except (ValueError, IndexError):
            continue
        return kib / 1024.0, user + sys_s
    return None, None


def run_one(
    mission: Path, seed: int, work: Path, timeout: float = 300.0, bytecode_cache: bool = True
) -> dict[str, Any]:
    """One whole-process solve plus an independent ``stlctl check`` of its trajectory."""
    env = child_env(bytecode_cache)
    out = work / f"{mission.stem}-{seed}"
    rss_file = work / f"{mission.stem}-{seed}.rss"
    cmd = solve_command(mission, out, seed, rss_file)
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
        code, err = proc.returncode, proc.stderr
    except subprocess.TimeoutExpired:
        code, err = -1, f"timeout after {timeout:g} s"
    wall = time.perf_counter() - t0
    rep = _read_report(out) or {}
    peak_mb, cpu_s = read_usage(rss_file)
    row: dict[str, Any] = {
        "mission": mission.stem,
        "seed": seed,
        "exit": code,
        "wall_s": round(wall, 4),
        "load1": round(os.getloadavg()[0], 2),
        "cpu_s": cpu_s,
        "peak_mb": peak_mb,
        "status": rep.get("status", "missing-report"),
        "reason": rep.get("reason"),
        "certificate": certificate_kind(rep),
        "K": rep.get("K"),
        "path_length": rep.get("path_length"),
        "seconds": rep.get("seconds", {}),
        "optimiser": {
            k: rep.get("optimiser", {}).get(k)
            for k in ("iterations", "build_seconds", "solve_seconds", "return_status")
        },
        "plans": rep.get("attempts", {}).get("plans"),
        "check_exit": None,
        "check_satisfied": None,
    }
    if code not in (0, 1) and not rep:
        row["error"] = err.strip().splitlines()[-3:] if err else []
    traj = out / "trajectory.json"
    if traj.exists():
        chk = subprocess.run(
            [str(stlctl_exe()), "check", str(traj), "--json"],
            capture_output=True,
            text=True,
            timeout=timeout,
            env=env,
        )
        row["check_exit"] = chk.returncode
        try:
            row["check_satisfied"] = bool(json.loads(chk.stdout)["satisfied"])
        except (ValueError, KeyError, TypeError):
            row["check_satisfied"] = None
    shutil.rmtree(out, ignore_errors=True)
    rss_file.unlink(missing_ok=True)
    return row


def _failure(row: dict[str, Any]) -> str:
    """A short label for a run that did not end verified."""
    if row["status"] == "solved":
        return "solved but stlctl check failed" if row["exit"] == 0 else f"exit {row['exit']}"
    if row["status"] == "infeasible" and not row.get("certificate"):
        return "infeasible without a certificate"
    return f"{row['status']} ({row['reason']})" if row.get("reason") else str(row["status"])


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Medians / p90 / rates of one mission's runs."""
    n = len(rows)
    solved = [r for r in rows if r["status"] == "solved" and r["exit"] == 0]
    verified = [r for r in solved if r["check_exit"] == 0 and r["check_satisfied"]]
    stages = sorted({s for r in rows for s in r["seconds"]} - {"parse"})
    walls = [r["wall_s"] for r in rows]
    mems = [r["peak_mb"] for r in rows if r["peak_mb"] is not None]
    return {
        "runs": n,
        "K": next((r["K"] for r in rows if r["K"] is not None), None),
        "solved": len(solved),
        "check_passed": len(verified),
        "check_failed": len(solved) - len(verified),
        "wall_median_s": median(walls),
        "wall_p90_s": percentile(walls, 90),
        "wall_max_s": max(walls) if walls else None,
        "cpu_median_s": median(r["cpu_s"] for r in rows if r["cpu_s"] is not None),
        "load1_median": median(r.get("load1") for r in rows),
        "peak_mb_median": median(mems),
        "peak_mb_max": max(mems) if mems else None,
        "path_length_median": median(r["path_length"] for r in solved if r["path_length"]),
        "stage_median_s": {
            s: median(r["seconds"].get(s) for r in rows if s in r["seconds"]) for s in stages
        },
        "ipopt_build_median_s": median(
            r["optimiser"]["build_seconds"] for r in solved if r["optimiser"]["build_seconds"]
        ),
        "ipopt_solve_median_s": median(
            r["optimiser"]["solve_seconds"] for r in solved if r["optimiser"]["solve_seconds"]
        ),
        "ipopt_iterations_median": median(
            r["optimiser"]["iterations"] for r in solved if r["optimiser"]["iterations"]
        ),
        "failures": dict(Counter(_failure(r) for r in rows if r not in verified)),
    }


def baseline_seconds(repeats: int = 5) -> dict[str, float | None]:
    """Wall time of ``python -c pass`` and ``stlctl --help`` (start-up floor of every solve),
    the latter also without a bytecode cache."""
    out: dict[str, float | None] = {}
    for name, cmd, cache in (
        ("python_startup_s", [sys.executable, "-c", "pass"], True),
        ("stlctl_help_s", [str(stlctl_exe()), "--help"], True),
        ("stlctl_help_no_pyc_s", [str(stlctl_exe()), "--help"], False),
    ):
        env = child_env(cache)
        ts = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            subprocess.run(cmd, capture_output=True, check=False, env=env)
            ts.append(time.perf_counter() - t0)
        out[name] = median(ts)
    return out


def run(missions: list[Path], seeds: int) -> dict[str, Any]:
    """Part 1 over ``missions`` x ``range(seeds)``, seeds interleaved across missions."""
    rows: dict[str, list[dict[str, Any]]] = {m.stem: [] for m in missions}
    with tempfile.TemporaryDirectory(prefix="stlctl-bench-") as tmp:
        work = Path(tmp)
        say("whole-process: warm-up (byte-compile, page cache)")
        for m in missions:
            run_one(m, 0, work)
        base = baseline_seconds()
        t_all = time.perf_counter()
        for seed in range(seeds):
            for m in missions:
                row = run_one(m, seed, work)
                rows[m.stem].append(row)
            last = [rows[m.stem][-1] for m in missions]
            say(
                f"whole-process seed {seed + 1}/{seeds}: "
                + " ".join(f"{r['mission']}={r['wall_s']:.2f}s/{r['status']}" for r in last)
            )
        total = time.perf_counter() - t_all
        no_pyc = [
            run_one(m, s, work, bytecode_cache=False)
            for s in range(min(5, seeds))
            for m in missions
            if m.stem == "paper-scenario-1"
        ]
    return {
        "meta": machine_info(part="whole-process", seeds=seeds),
        "baseline": base,
        "bench_seconds": round(total, 1),
        "summary": {name: summarise(rs) for name, rs in rows.items()},
        "no_bytecode_cache": summarise(no_pyc) if no_pyc else None,
        "runs": rows,
    }
