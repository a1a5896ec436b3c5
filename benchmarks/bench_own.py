"""Part ``own`` (issue 22): our own missions for each failure of issue 22, and the objectives.

Missions (``missions/``): ``patrol-hazard`` (a 0.5 m/s robot, two patrols of different
periods and a hazard), ``response-doorway`` (a response through a door), ``either-or-walled``
(an either-or whose near option is behind a partition), ``forward-only-30`` (a forward-only
robot at 0.5 rad/s among 30 obstacles).  Each has a witness ``stlctl check`` accepts in
``tests/`` (``tests/data/issue22/``, ``tests/data/walled/``).

Per mission and seed ``0..seeds-1``, one at a time: one whole ``stlctl solve M --no-plots -q
--seed s`` process (``bench_whole.run_one``: CPU user+sys of the process by ``/usr/bin/time``,
its report) and ``stlctl check --json`` of its trajectory in another process.  A seed counts
only when solved *and* accepted by that check.  Targets (issue 22): >= 95 of 100 seeds,
whole-process median <= 2 s (CPU user+sys: the machine is shared, wall time is load).

Objectives (``missions/deliveries.yaml``, seeds ``0..objective_seeds-1``, ``--time-limit 0``
so that a loaded machine changes nothing): ``smooth``, ``time`` and ``robust`` with
``optimizer.robustness: 0.2``, each verified by ``stlctl check`` in another process.  For
each run: when the last top-level sub-task is first met (its ``F`` child's robustness >= 0
from that step, plus the child's horizon) and every sub-task's robustness.  Targets: ``time``
ends >= 30 % earlier than ``smooth`` on the same seed; ``robust`` docks with robustness
>= 0.2 (the charger is 0.8 m deep, so it allows 0.4).

``python benchmarks/bench_own.py [--seeds N] [--objective-seeds N] [--only STEM]...
[--no-objective] [--no-missions]`` writes ``benchmarks/results/own.json``.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_common import (
    MISSIONS,
    certificate_kind,
    child_env,
    machine_info,
    median,
    percentile,
    read_json,
    say,
    stlctl_exe,
    write_json,
)

STEMS = ("patrol-hazard", "response-doorway", "either-or-walled", "forward-only-30")
SUCCESS_TARGET = 0.95
CPU_TARGET_S = 2.0
P90_TARGET_S = 10.0  # issue 22: no realistic mission in missions/ over 10 s at the 90th percentile
DELIVERIES = MISSIONS / "deliveries.yaml"


def realistic() -> tuple[str, ...]:
    """Every one-robot mission in ``missions/`` but the infeasible ones (``infeasible-*``)."""
    return tuple(
        sorted(m.stem for m in MISSIONS.glob("*.yaml") if not m.stem.startswith("infeasible-"))
    )


EARLIER_TARGET = 0.30
ROBUSTNESS = 0.2
DOCK = "F[0,150] G[0,8] charger"


def summarise(stem: str, rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Counts, CPU median / p90 and the failed seeds of one mission."""
    ok = [r for r in rows if r["status"] == "solved" and r["check_satisfied"]]
    cpu = [r["cpu_s"] for r in rows if r["cpu_s"] is not None]
    failed = [r for r in rows if r not in ok]
    return {
        "mission": stem,
        "seeds": len(rows),
        "verified": len(ok),
        "solved_rejected": sum(r["status"] == "solved" and not r["check_satisfied"] for r in rows),
        "cpu_median_s": median(cpu),
        "cpu_p90_s": percentile(cpu, 90),
        "cpu_max_s": max(cpu) if cpu else None,
        "wall_median_s": median(r["wall_s"] for r in rows),
        "load1_median": median(r["load1"] for r in rows),
        "plans_over_1": sum((r.get("plans") or 1) > 1 for r in rows),
        "failed": [
            {"seed": r["seed"], "status": r["status"], "reason": r["reason"]} for r in failed
        ],
    }


def run_missions(seeds: int, stems: tuple[str, ...] = STEMS, out_name: str = "own") -> list[Any]:
    """Every mission x ``range(seeds)``, one process at a time; ``results/own.json`` is
    rewritten after each mission (the objective rows it holds are kept)."""
    import bench_whole

    lines: list[dict[str, Any]] = []
    prev = read_json(out_name) or {}
    with tempfile.TemporaryDirectory(prefix="stlctl-own-") as tmp:
        for stem in stems:
            rows = [
                bench_whole.run_one(MISSIONS / f"{stem}.yaml", s, Path(tmp)) for s in range(seeds)
            ]
            line = summarise(stem, rows)
            line["rows"] = [
                {k: r[k] for k in ("seed", "status", "reason", "certificate", "cpu_s", "wall_s",
                                   "load1", "plans", "check_satisfied", "K")}
                for r in rows
            ]  # fmt: skip
            lines.append(line)
            say(
                f"own {stem}: {line['verified']}/{seeds} verified, CPU median "
                f"{line['cpu_median_s']:.2f} s, p90 {line['cpu_p90_s']:.2f} s "
                f"(load {line['load1_median']})"
            )
            kept = [m for m in prev.get("missions", [])
                    if m["mission"] not in {ln["mission"] for ln in lines}]  # fmt: skip
            meta = machine_info(part="own", seeds=seeds)
            if kept:  # the other missions' rows keep the meta they were measured under
                meta["missions_run_here"] = [ln["mission"] for ln in lines]
                meta["earlier_meta"] = prev.get("meta", {})
            data = {
                **prev,
                "meta": meta,
                "missions": [*lines, *kept],
                "objective": prev.get("objective"),
                "success": prev.get("success", []),
            }
            write_json(out_name, data)
    return lines


CHECKER = """
import json, sys
from typer.testing import CliRunner
from stlctl.cli import app
runner = CliRunner()
extra = ["-m", sys.argv[1]] if sys.argv[1] else []
for path in sys.argv[2:]:
    r = runner.invoke(app, ["check", path, "--json", *extra])
    try:
        ok = r.exit_code == 0 and json.loads(r.stdout)["satisfied"] is True
    except (ValueError, KeyError):
        ok = False
    print(json.dumps({"path": path, "exit": r.exit_code, "satisfied": ok}), flush=True)
"""
"""``stlctl check --json`` of each trajectory named, in one process of its own (the command's
own code through its CLI, so that 100 checks do not pay 100 interpreter start-ups)."""


def check_many(paths: list[Path], mission: Path | None = None) -> dict[str, bool]:
    """Path -> accepted by ``stlctl check`` (exit 0, satisfied), judged in another process;
    ``mission``: ``-m`` for every file (else each file's embedded mission)."""
    if not paths:
        return {}
    proc = subprocess.run(
        [sys.executable, "-c", CHECKER, str(mission or ""), *map(str, paths)],
        capture_output=True, text=True, env=child_env(), timeout=3600,
    )  # fmt: skip
    out = {str(p): False for p in paths}
    for line in proc.stdout.splitlines():
        row = json.loads(line)
        out[row["path"]] = bool(row["satisfied"])
    return out


def success(stem: str, seeds: int, work: Path) -> list[dict[str, Any]]:
    """In-process solves of one mission over ``range(seeds)`` (the default time limit), each
    trajectory written and then judged by :func:`check_many` in another process."""
    import time
    import warnings

    from stlctl.mission import load_mission_file
    from stlctl.outputs import write_result
    from stlctl.pipeline import solve

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = load_mission_file(MISSIONS / f"{stem}.yaml")
    rows, trajs = [], []
    for seed in range(seeds):
        t0, c0 = time.perf_counter(), time.process_time()
        res = solve(m, seed=seed)
        row: dict[str, Any] = {
            "seed": seed,
            "status": res.status.value,
            "reason": res.reason.value,
            "certificate": certificate_kind(res),
            "solve_cpu_s": round(time.process_time() - c0, 3),
            "solve_wall_s": round(time.perf_counter() - t0, 3),
            "plans": res.attempts.get("plans"),
            "self_check": bool(res.check is not None and res.check.satisfied),
        }
        if res.solved:
            out = work / f"{stem}-{seed}"
            write_result(res, out, plots=False)
            row["trajectory"] = str(out / "trajectory.json")
            trajs.append(out / "trajectory.json")
        rows.append(row)
    verdict = check_many(trajs)
    for row in rows:
        row["check_satisfied"] = verdict.get(row.pop("trajectory", ""), False)
    return rows


def run_success(seeds: int, stems: tuple[str, ...] = STEMS, out_name: str = "own") -> None:
    """:func:`success` for each mission; ``results/own.json``'s ``success`` rows, rewritten
    after each mission."""
    with tempfile.TemporaryDirectory(prefix="stlctl-own-ok-") as tmp:
        for stem in stems:
            rows = success(stem, seeds, Path(tmp))
            ok = [r for r in rows if r["status"] == "solved" and r["check_satisfied"]]
            line = {
                "mission": stem,
                "seeds": len(rows),
                "verified": len(ok),
                "solved_rejected": sum(
                    r["status"] == "solved" and not r["check_satisfied"] for r in rows
                ),
                "solve_cpu_median_s": median(r["solve_cpu_s"] for r in rows),
                "solve_cpu_p90_s": percentile([r["solve_cpu_s"] for r in rows], 90),
                "plans_over_1": sum((r.get("plans") or 1) > 1 for r in rows),
                "failed": [
                    {k: r[k] for k in ("seed", "status", "reason")} for r in rows if r not in ok
                ],
                "meta": machine_info(part="own-success", seeds=seeds),
                "rows": rows,
            }
            say(
                f"own success {stem}: {line['verified']}/{seeds} solved and accepted by check, "
                f"in-process CPU median {line['solve_cpu_median_s']:.2f} s"
            )
            data = read_json(out_name) or {"meta": machine_info(part="own")}
            keep = [x for x in data.get("success", []) if x["mission"] != stem]
            data["success"] = [*keep, line]
            write_json(out_name, data)


def _solve(out: Path, seed: int, sets: list[str]) -> dict[str, Any]:
    """One whole solve of the deliveries with ``--set``s, and ``check`` in another process."""
    args = [str(stlctl_exe()), "solve", str(DELIVERIES), "-o", str(out), "--no-plots", "-q"]
    args += ["--seed", str(seed), "--time-limit", "0"]
    for s in sets:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True, env=child_env(), timeout=600)
    traj = out / "trajectory.json"
    if r.returncode != 0 or not traj.exists():
        return {"status": "unsolved", "exit": r.returncode}
    chk = subprocess.run(
        [str(stlctl_exe()), "check", str(out / "trajectory.csv"), "-m", str(DELIVERIES), "--json"],
        capture_output=True, text=True, env=child_env(), timeout=600,
    )  # fmt: skip
    ok = chk.returncode == 0 and json.loads(chk.stdout)["satisfied"] is True
    end, rho = met(traj)
    return {"status": "solved", "verified": ok, "end_s": end, "robustness": rho}


def met(traj: Path) -> tuple[float, dict[str, float]]:
    """When the last top-level ``F`` sub-task of the deliveries is met (the first step its
    child's robustness is >= 0, plus the child's horizon), and each sub-task's robustness."""
    import numpy as np

    from stlctl.mission import load_mission_file
    from stlctl.stl.ast import horizon
    from stlctl.stl.robustness import atom_signals_from_regions, robustness_signal

    m = load_mission_file(DELIVERIES)
    xy = np.asarray(json.loads(traj.read_text())["states"])[:, :2]
    atom = atom_signals_from_regions(m.regions, xy)
    ends, rho = [], {}
    for f in m.formula.children:  # F[a,b] psi
        sig = robustness_signal(f.child, atom, len(xy), m.tau)
        ends.append(int(np.argmax(sig >= 0)) * m.tau + horizon(f.child))
        rho[str(f)] = float(sig.max())
    return max(ends), rho


def run_objective(seeds: int, out_name: str = "own") -> dict[str, Any]:
    """``smooth``, ``time`` and ``robust`` (0.2) on the deliveries over ``range(seeds)``."""
    kinds = {
        "smooth": [],
        "time": ["optimizer.objective=time"],
        "robust": ["optimizer.objective=robust", f"optimizer.robustness={ROBUSTNESS:g}"],
    }
    rows = []
    with tempfile.TemporaryDirectory(prefix="stlctl-objective-") as tmp:
        for seed in range(seeds):
            row: dict[str, Any] = {"seed": seed}
            for name, sets in kinds.items():
                row[name] = _solve(Path(tmp) / f"{name}-{seed}", seed, sets)
            s, t = row["smooth"].get("end_s"), row["time"].get("end_s")
            row["earlier"] = None if s is None or t is None else 1.0 - t / s
            dock = row["robust"].get("robustness", {}).get(DOCK)
            row["robust_dock"] = dock
            say(f"objective seed {seed}: smooth {s}, time {t}, earlier {row['earlier']}, "
                f"robust dock {dock}")  # fmt: skip
            rows.append(row)
    earlier = [r["earlier"] for r in rows if r["earlier"] is not None]
    docks = [r["robust_dock"] for r in rows if r["robust_dock"] is not None]
    every = [min(r["robust"]["robustness"].values()) for r in rows if r["robust"].get("robustness")]
    summary = {
        "seeds": seeds,
        "all_verified": all(r[k].get("verified") for r in rows for k in kinds),
        "unsolved": {k: [r["seed"] for r in rows if r[k]["status"] != "solved"] for k in kinds},
        "earlier_min": min(earlier) if earlier else None,
        "earlier_median": median(earlier),
        "earlier_ok": sum(e >= EARLIER_TARGET for e in earlier),
        "robust_dock_min": min(docks) if docks else None,
        "robust_dock_ok": sum(d >= ROBUSTNESS - 1e-6 for d in docks),
        "robust_every_min": min(every) if every else None,
        "smooth_dock_median": median(
            r["smooth"]["robustness"][DOCK] for r in rows if r["smooth"].get("robustness")
        ),
    }
    prev = read_json(out_name) or {}
    data = {
        "meta": prev.get("meta") or machine_info(part="own"),
        "missions": prev.get("missions", []),
        "success": prev.get("success", []),
        "objective": {"meta": machine_info(part="own-objective", seeds=seeds), "summary": summary,
                      "rows": rows},
    }  # fmt: skip
    write_json(out_name, data)
    return summary


def _merged(data: dict[str, Any]) -> list[dict[str, Any]]:
    """One line per mission: success (in-process, 100 seeds) and whole-process CPU (if run)."""
    whole = {ln["mission"]: ln for ln in data.get("missions") or []}
    out = []
    for ln in data.get("success") or []:
        w = whole.get(ln["mission"], {})
        out.append({**ln, "cpu_median_s": w.get("cpu_median_s"), "cpu_p90_s": w.get("cpu_p90_s"),
                    "whole_seeds": w.get("seeds"), "whole_verified": w.get("verified"),
                    "load1_median": w.get("load1_median")})  # fmt: skip
    return out


def _cpu_ok(line: dict[str, Any]) -> bool:
    return line["cpu_median_s"] is not None and line["cpu_median_s"] <= CPU_TARGET_S


def targets(
    data: dict[str, Any] | None, every: dict[str, Any] | None = None
) -> list[tuple[str, str, bool | None]]:
    """The README's target rows of this part: the four missions, every realistic mission's
    p90 (``every``: ``results/own-missions.json``), and the objectives."""
    if not data:
        return []
    out: list[tuple[str, str, bool | None]] = []
    lines = _merged(data)
    if lines:
        cells = "; ".join(f"{ln['mission']} {ln['verified']}/{ln['seeds']}" for ln in lines)
        out.append(
            (
                "issue 22's own missions (patrol-hazard, response-doorway, either-or-walled, "
                "forward-only-30): each solved and accepted by `stlctl check` (another "
                "process) on >= 95 of 100 seeds",
                cells,
                len(lines) == len(STEMS)
                and all(ln["verified"] >= SUCCESS_TARGET * ln["seeds"] and ln["seeds"] >= 100
                        for ln in lines),
            )
        )  # fmt: skip
        timed = [ln for ln in lines if ln["cpu_median_s"] is not None]
        if timed:
            cells = "; ".join(
                f"{ln['mission']} {ln['cpu_median_s']:.2f} s (p90 {ln['cpu_p90_s']:.2f} s, "
                f"{ln['whole_seeds']} seeds, load {ln['load1_median']:.1f})"
                for ln in timed
            )
            out.append(
                (
                    "those missions: whole `stlctl solve --no-plots -q` process, CPU user+sys "
                    "median <= 2 s",
                    cells,
                    len(timed) == len(STEMS) and all(_cpu_ok(ln) for ln in timed),
                )
            )
    p90 = p90_line(every)
    if p90 is not None:
        out.append(p90)
    obj = (data.get("objective") or {}).get("summary")
    if obj:
        n = obj["seeds"]
        out.append(
            (
                "deliveries: `optimizer.objective: time` ends >= 30 % earlier than `smooth` on "
                "the same plan (every seed); `robust` with `optimizer.robustness: 0.2` docks "
                "with robustness >= 0.2",
                f"time: {obj['earlier_ok']}/{n} seeds >= 30 % (min {100 * obj['earlier_min']:.1f} "
                f"%, median {100 * obj['earlier_median']:.1f} %); robust: dock >= 0.2 on "
                f"{obj['robust_dock_ok']}/{n} (min {obj['robust_dock_min']:.3f}; smooth's median "
                f"{obj['smooth_dock_median']:.3f}); every run verified by `check`: "
                f"{'yes' if obj['all_verified'] else 'no'}",
                obj["earlier_ok"] == n and obj["robust_dock_ok"] == n and obj["all_verified"],
            )
        )
    return out


def p90_line(every: dict[str, Any] | None) -> tuple[str, str, bool | None] | None:
    """The target row "no realistic mission in missions/ over 10 s at the 90th percentile"
    from ``results/own-missions.json`` (``--all-missions``); None before it was run."""
    lines = (every or {}).get("missions") or []
    if not lines:
        return None
    worst = sorted(lines, key=lambda ln: -(ln["cpu_p90_s"] or 0.0))
    seeds = min(ln["seeds"] for ln in lines)
    cells = (
        f"{len(lines)} missions x {seeds}+ seeds; highest p90: "
        + ", ".join(f"{ln['mission']} {ln['cpu_p90_s']:.2f} s" for ln in worst[:4])
        + f"; verified {sum(ln['verified'] for ln in lines)}/{sum(ln['seeds'] for ln in lines)}"
        f" (load {median(ln['load1_median'] for ln in lines):.1f})"
    )
    ok = len(lines) == len(realistic()) and all(
        ln["cpu_p90_s"] is not None and ln["cpu_p90_s"] <= P90_TARGET_S for ln in lines
    )
    return (
        "every one-robot mission in `missions/` but `infeasible-*`: whole-process CPU p90 "
        "<= 10 s (`bench_own.py --all-missions`)",
        cells,
        ok,
    )


def render_lines(data: dict[str, Any] | None, every: dict[str, Any] | None = None) -> list[str]:
    """The README's paragraph and table of this part (``every``: as in :func:`targets`)."""
    if not data or not (data.get("success") or data.get("objective")):
        return []
    from bench_report import _meta_line

    lines = _merged(data)
    out = [
        "**Issue 22's own missions** (`benchmarks/bench_own.py`; a TurtleBot-like robot, "
        "radius 0.18 m, 0.5 m/s; witnesses that `stlctl check` accepts in `tests/data/`): "
        "success over 100 seeds from in-process solves (default time limit), every trajectory "
        "judged by `stlctl check --json` in another process; seconds: CPU user+sys of whole "
        "`stlctl solve --no-plots -q` processes (wall time on this shared machine is load).",
    ]
    if lines:
        meta = lines[0].get("meta") or data["meta"]
        out += [
            f"Success measured {_meta_line(meta)}; whole processes over seeds "
            f"0-{(lines[0]['whole_seeds'] or 1) - 1}, each also checked in another process.",
            "",
            "| mission | solved + accepted by check | needed > 1 plan | in-process CPU median s "
            "| whole-process CPU median s | p90 s | load (1 min) | not solved |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for ln in lines:
            fails = ", ".join(f"{f['seed']} {f['status']} ({f['reason']})" for f in ln["failed"])
            out.append(
                f"| {ln['mission']} | {ln['verified']}/{ln['seeds']} | {ln['plans_over_1']} | "
                f"{ln['solve_cpu_median_s']:.2f} | "
                + ("–" if ln["cpu_median_s"] is None else f"{ln['cpu_median_s']:.2f}")
                + " | "
                + ("–" if ln["cpu_p90_s"] is None else f"{ln['cpu_p90_s']:.2f}")
                + " | "
                + ("–" if ln["load1_median"] is None else f"{ln['load1_median']:.1f}")
                + " | "
                f"{fails or '–'} |"
            )
    p90 = p90_line(every)
    if p90 is not None:
        out += [
            "",
            "**Every realistic mission** (every one-robot mission in `missions/` but "
            "`infeasible-*`; whole `stlctl solve --no-plots -q` processes, CPU user+sys, each "
            f"checked in another process, `results/own-missions.json`): {p90[1]}.",
        ]
        rejected = [
            f"{ln['mission']} {ln['solved_rejected']}/{ln['seeds']}"
            for ln in (every or {}).get("missions", [])
            if ln.get("solved_rejected")
        ]
        if rejected:
            out[-1] += " Solved but rejected by that check: " + ", ".join(rejected) + "."
    obj = (data.get("objective") or {}).get("summary")
    if obj:
        out += [
            "",
            f"**Objectives** on `missions/deliveries.yaml`, seeds 0-{obj['seeds'] - 1} "
            "(`--time-limit 0`; each run checked by `stlctl check` in another process): the "
            f"last sub-task is met {100 * obj['earlier_median']:.1f} % earlier with `time` than "
            f"with `smooth` (median; least {100 * obj['earlier_min']:.1f} %); `robust` with "
            f"`optimizer.robustness: 0.2` docks at robustness {obj['robust_dock_min']:.3f} "
            f"or more (`smooth`: {obj['smooth_dock_median']:.3f}), every sub-task at "
            f"{obj['robust_every_min']:.3f} or more.",
        ]
    return [*out, ""]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="benchmarks/bench_own.py", description=__doc__.split("\n")[0])
    p.add_argument("--seeds", type=int, default=100)
    p.add_argument("--objective-seeds", type=int, default=20)
    p.add_argument("--only", action="append", choices=STEMS)
    p.add_argument("--no-missions", action="store_true", help="no whole-process runs")
    p.add_argument("--success-seeds", type=int, default=0, help="in-process seeds (0: none)")
    p.add_argument("--no-objective", action="store_true")
    p.add_argument(
        "--all-missions",
        type=int,
        default=0,
        metavar="N",
        help="whole processes of every one-robot mission in missions/ (but infeasible-*) over "
        "N seeds, to results/own-missions.json (0: none)",
    )
    a = p.parse_args(argv)
    if a.all_missions:
        run_missions(a.all_missions, realistic(), out_name="own-missions")
        data = read_json("own-missions") or {}
        worst = max(data.get("missions", []), key=lambda ln: ln["cpu_p90_s"] or 0.0)
        say(f"worst p90 {worst['mission']} {worst['cpu_p90_s']:.2f} s (target <= {P90_TARGET_S:g})")
    stems = tuple(a.only) if a.only else STEMS
    if a.success_seeds:
        run_success(a.success_seeds, stems)
    if not a.no_missions:
        run_missions(a.seeds, stems)
    if not a.no_objective:
        say(json.dumps(run_objective(a.objective_seeds)))
    for row in targets(read_json("own"), read_json("own-missions")):
        say(" | ".join(str(c) for c in row))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
