"""The NLP solvers of problem (22) side by side (issue 21): IPOPT and FATROP on the same problems.

For every one-robot mission in ``missions/`` (the two ``infeasible-*`` ones aside: no problem
(22) is ever built for them) and ``--seeds`` seeds, the pipeline runs up to the corridor
(``stop_after="corridor"``), and the one problem (22) it built is solved by
:func:`stlctl.optimise.optimise` once with each ``optimizer.solver``.  Same Γ, same corridor,
same pair rows: only the solver differs.  A solve counts as a success when ``optimise``
accepted it (converged, every constraint holds on the re-simulated states) and
:func:`stlctl.check.self_check` (what ``solve`` calls solved: the same judge as ``stlctl
check``, every moving obstacle included) says the spec holds.
Recorded per solver: successes, median iterations, median optimise seconds (wall,
``OptimiseResult.seconds``: building and solving, coarse-to-fine included) and median CPU
seconds of the same call (``time.process_time``, every thread of the process: on a shared
machine wall time measures the neighbours too).  The default is picked by the CPU seconds.

The first plan's problem (22) is not always one either solver can solve (car-uturn: a
three-point turn the first plan draws too tight, proved infeasible); ``stlctl solve`` then
plans again.  So where a solver fails the first problem, the whole pipeline is run with
``optimizer.solver`` set to it (same seed, no time limit: on a shared machine a wall-clock
limit measures the neighbours); ``solve_solved`` counts the seeds that ``solve`` solves with
that solver (the first problem's success, else the whole solve's), the count the target row
reads.  Where the first problem is solved, ``solve`` with the same seed solves it the same way
(same plan, same problem, same acceptance), so it is not run again.
The results are written after every mission (``meta.done`` lists the missions measured), so a
run stopped early keeps them.

Scenario 1 at tau = 0.1 (K = 600) and tau = 0.01 (K = 6000) adds the K rows (``--k-seeds``
seeds; FATROP's set-up in CasADi grows with K², so K = 6000 takes it about 3 minutes).

Run: ``.venv/bin/python benchmarks/run.py --only solvers`` or this file directly
(``--seeds 3 --k-seeds 1``; ``--k-only`` measures the K rows again and keeps the missions',
``--keep-k`` the missions again and keeps the K rows);
writes ``benchmarks/results/solvers.json``.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from bench_common import machine_info, median, mission_files, read_json, say, write_json

SOLVERS = ("ipopt", "fatrop")
K_TAUS = {600: 0.1, 6000: 0.01}  # Scenario 1's horizon is 60 s


def _problem(mission: Any, seed: int) -> Any:
    """Problem (22) of ``mission``'s first plan at ``seed`` (None when none was built)."""
    from stlctl.optimise import OptimiseProblem
    from stlctl.pipeline import solve

    res = solve(mission, seed=seed, stop_after="corridor", time_limit=0)
    if res.plan is None or res.corridor is None or res.pair_rows is None:
        return None
    return OptimiseProblem.for_mission(mission, res.plan.positions, res.corridor, res.pair_rows)


def solve_both(mission: Any, seed: int) -> dict[str, Any] | None:
    """One problem (22) solved by each solver: success, iterations, seconds, status."""
    import numpy as np

    from stlctl.check import self_check
    from stlctl.optimise import optimise

    problem = _problem(mission, seed)
    if problem is None:
        return None
    out: dict[str, Any] = {"seed": seed, "K": problem.K}
    for name in SOLVERS:
        t0, c0 = time.perf_counter(), time.process_time()
        r = optimise(dataclasses.replace(problem, solver=name))
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        ok = bool(r.success)
        if ok:
            t = np.round(np.arange(problem.K + 1) * mission.tau, 12)
            ok = bool(self_check(mission, t, r.states, r.controls).satisfied)
        whole = None if ok else _whole_solve(mission, seed, name)
        out[name] = {
            "success": ok,
            "status": str(r.status),
            "solver_status": r.return_status,
            "iterations": r.iterations,
            "seconds": round(r.seconds, 4),
            "build_seconds": round(r.build_seconds, 4),
            "wall": round(wall, 4),
            "cpu": round(cpu, 4),
            "cost": float(r.cost),
            "solve_solved": ok or bool(whole and whole["solved"]),
            "whole_solve": whole,
        }
    return out


def _whole_solve(mission: Any, seed: int, solver: str) -> dict[str, Any]:
    """``stlctl solve``'s pipeline with ``optimizer.solver = solver``, no time limit."""
    from stlctl.pipeline import solve

    m = dataclasses.replace(
        mission, optimizer=dataclasses.replace(mission.optimizer, solver=solver)
    )
    c0 = time.process_time()
    res = solve(m, seed=seed, time_limit=0)
    return {
        "solved": res.solved,
        "status": res.status.value,
        "reason": res.reason.value,
        "plans": res.attempts.get("plans"),
        "iterations": res.optimiser.get("iterations"),
        "cpu": round(time.process_time() - c0, 4),
    }


def _summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    s: dict[str, Any] = {"runs": len(rows)}
    for name in SOLVERS:
        mine = [r[name] for r in rows]
        s[name] = {
            "solved": sum(m["success"] for m in mine),
            "solve_solved": sum(m.get("solve_solved", m["success"]) for m in mine),
            "iterations": median(m["iterations"] for m in mine),
            "seconds": median(m["seconds"] for m in mine),
            "build_seconds": median(m["build_seconds"] for m in mine),
            "cpu": median(m["cpu"] for m in mine if "cpu" in m),
        }
    return s


def one_robot_missions() -> list[Path]:
    """The one-robot missions of ``missions/`` that have a problem (22)."""
    return [p for p in mission_files() if not p.stem.startswith("infeasible-")]


def k_rows(k_seeds: int) -> list[dict[str, Any]]:
    """Scenario 1 at K = 600 and K = 6000, ``k_seeds`` seeds each."""
    from bench_scaling import base_dict, with_tau

    from stlctl.mission import load_mission

    ks = []
    for K, tau in K_TAUS.items():
        m = load_mission(with_tau(base_dict(), tau))
        rows = [r for s in range(k_seeds) if (r := solve_both(m, s)) is not None]
        say(f"solvers K = {K}: " + ", ".join(f"{n} {_summary(rows)[n]}" for n in SOLVERS))
        ks.append({"K": K, "tau": tau, "rows": rows, **_summary(rows)})
    return ks


def run(
    seeds: int,
    k_seeds: int,
    only: list[str] | None = None,
    after_mission: Callable[[dict[str, Any]], None] | None = None,
) -> dict[str, Any]:
    """Every one-robot mission x ``seeds``, then Scenario 1 at K = 600 and 6000;
    ``after_mission`` is handed the results so far (no K rows yet) after every mission."""
    from stlctl.mission import load_mission_file

    def result(ks: list[dict[str, Any]]) -> dict[str, Any]:
        meta = machine_info(part="solvers", seeds=seeds, k_seeds=k_seeds)
        meta["done"] = [m["mission"] for m in missions]
        return {"meta": meta, "missions": missions, "k": ks, "winner": winner(missions)}

    missions: list[dict[str, Any]] = []
    for path in one_robot_missions():
        if only and path.stem not in only:
            continue
        m = load_mission_file(path)
        rows = [r for s in range(seeds) if (r := solve_both(m, s)) is not None]
        say(f"solvers {path.stem}: " + ", ".join(f"{n} {_summary(rows)[n]}" for n in SOLVERS))
        missions.append({"mission": path.stem, "K": rows[0]["K"] if rows else None,
                         "rows": rows, **_summary(rows)})  # fmt: skip
        if after_mission is not None:
            after_mission(result([]))
    return result(k_rows(k_seeds) if k_seeds else [])


def _cost(s: dict[str, Any]) -> float:
    """A solver's median optimise CPU seconds on a mission (wall seconds in results from
    before the CPU was recorded)."""
    return s["cpu"] if s.get("cpu") is not None else s["seconds"]


def winner(missions: list[dict[str, Any]]) -> dict[str, Any]:
    """The default the measurements pick: FATROP only if it solved as often as IPOPT on every
    mission and was faster (median optimise CPU seconds) on every one; else IPOPT."""
    equal = all(m["fatrop"]["solved"] >= m["ipopt"]["solved"] for m in missions)
    faster = [m["mission"] for m in missions if _cost(m["fatrop"]) < _cost(m["ipopt"])]
    pick = "fatrop" if missions and equal and len(faster) == len(missions) else "ipopt"
    return {"pick": pick, "fatrop_equal_success": equal, "fatrop_faster_on": faster}


def _cell(s: dict[str, Any], runs: int) -> list[str]:
    it, sec, cpu = s["iterations"], s["seconds"], s.get("cpu")
    return [
        f"{s['solved']}/{runs}",
        "–" if it is None else f"{it:g}",
        "–" if sec is None else f"{sec:.3f}",
        "–" if cpu is None else f"{cpu:.3f}",
    ]


def _replanned(missions: list[dict[str, Any]]) -> list[str]:
    """A sentence on the missions whose first plan's problem a solver failed on some seed
    (what the whole ``solve`` then did); none when every first problem was solved."""
    parts = []
    for m in missions:
        short = [n for n in SOLVERS if m[n]["solved"] < m["runs"]]
        if short:
            parts.append(
                f"{m['mission']}: "
                + ", ".join(
                    f"{n} {m[n]['solved']}/{m['runs']} first problems, whole `solve` "
                    f"{m[n].get('solve_solved', m[n]['solved'])}/{m['runs']}"
                    for n in short
                )
            )
    if not parts:
        return []
    return [
        "Where the first plan's problem failed, the whole `solve` with that solver (same "
        "seed, planning again, no wall-clock limit): " + "; ".join(parts) + ".",
        "",
    ]


def render_lines(data: dict[str, Any] | None) -> list[str]:
    """The README's table of both solvers (one row per mission, then the K rows)."""
    if not data:
        return []
    head = ["mission", "K"]
    for n in SOLVERS:
        head += [f"{n} solved", f"{n} iterations", f"{n} optimise s", f"{n} CPU s"]
    rows = [[m["mission"], str(m["K"]), *_cell(m["ipopt"], m["runs"]),
             *_cell(m["fatrop"], m["runs"])] for m in data["missions"]]  # fmt: skip
    rows += [[f"Scenario 1, tau = {k['tau']:g}", str(k["K"]), *_cell(k["ipopt"], k["runs"]),
              *_cell(k["fatrop"], k["runs"])] for k in data["k"]]  # fmt: skip
    meta = data["meta"]
    w = data["winner"]
    when = f"{meta.get('date', '')}, load average {(meta.get('load_average') or ['?'])[0]}"
    k_meta = meta.get("k_rows")
    if k_meta:  # the K rows measured again on their own (--k-only)
        dirty = (
            ", with " + ", ".join(k_meta["git"]["dirty_files"])
            if k_meta["git"].get("dirty_files")
            else ""
        )
        when += (
            f"; the K rows {k_meta.get('date', '')}, commit "
            f"`{k_meta['git']['commit'][:10]}`{dirty}, load average "
            f"{(k_meta.get('load_average') or ['?'])[0]}"
        )
    lines = [
        "",
        f"**NLP solvers** (`optimizer.solver`, `benchmarks/bench_solvers.py`): the same "
        f"problem (22) per mission and seed (seeds 0..{meta.get('seeds', 1) - 1}; the K rows "
        f"{meta.get('k_seeds', 1)} seed), solved by each; medians of iterations and of "
        "`optimise` seconds (build + solve; wall, on the shared 2-core machine) and of its "
        "CPU seconds (`time.process_time`; the default is picked by these). "
        f"Commit `{str(meta.get('git', {}).get('commit', ''))[:10]}`, {when}.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
        *("| " + " | ".join(r) + " |" for r in rows),
        "",
        *_replanned(data["missions"]),
        f"Default by the measurements: **{w['pick']}** (FATROP as often solved on every "
        f"mission: {'yes' if w['fatrop_equal_success'] else 'no'}; faster on "
        f"{len(w['fatrop_faster_on'])} of {len(data['missions'])} missions, by CPU seconds).",
    ]
    return lines


def targets(data: dict[str, Any] | None) -> list[tuple[str, str, bool | None]]:
    """One row of the targets table: both solvers solve every one-robot mission."""
    if not data:
        return []

    def solved(s: dict[str, Any]) -> int:
        return s.get("solve_solved", s["solved"])

    bad = [
        f"{m['mission']} ({n} {solved(m[n])}/{m['runs']})"
        for m in data["missions"]
        for n in SOLVERS
        if solved(m[n]) < m["runs"]
    ]
    total = sum(m["runs"] for m in data["missions"])
    got = {n: sum(solved(m[n]) for m in data["missions"]) for n in SOLVERS}
    return [
        (
            "`optimizer.solver: ipopt` and `fatrop` both solve every one-robot mission",
            f"whole `solve`: ipopt {got['ipopt']}/{total}, fatrop {got['fatrop']}/{total}"
            + (f"; short: {', '.join(bad)}" if bad else "")
            + f"; default: {data['winner']['pick']}",
            not bad,
        )
    ]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--k-seeds", type=int, default=1)
    p.add_argument("--mission", action="append")
    p.add_argument(
        "--k-only", action="store_true", help="only the K rows; keep the missions' last results"
    )
    p.add_argument("--keep-k", action="store_true", help="only the missions; keep the last K rows")
    a = p.parse_args(argv)
    if a.keep_k:
        old = read_json("solvers")
        if not old or not old.get("k"):
            raise SystemExit("no results/solvers.json to keep the K rows of")

        def keep(data: dict[str, Any]) -> None:
            data["k"] = old["k"]
            data["meta"]["k_seeds"] = old["meta"].get("k_seeds", 1)
            data["meta"]["k_rows"] = old["meta"].get("k_rows", old["meta"])
            write_json("solvers", data)

        data = run(a.seeds, 0, a.mission, keep)
        keep(data)
    elif a.k_only:
        data = read_json("solvers")
        if not data:
            raise SystemExit("no results/solvers.json to keep the missions of")
        data["k"] = k_rows(a.k_seeds)
        data["meta"]["k_rows"] = machine_info(part="solvers K rows", k_seeds=a.k_seeds)
    else:
        data = run(a.seeds, a.k_seeds, a.mission, lambda d: write_json("solvers", d))
    say(f"wrote {write_json('solvers', data)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
