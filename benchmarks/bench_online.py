"""Online (issue 25): replan latency in process, and closed loops with two crossing discs.

**Latency.**  Median and p95 of one replan at about 600 remaining steps on the paper's three
scenarios, target median <= 100 ms and p95 <= 250 ms, wall and CPU (``time.process_time``)
seconds, the machine's load before and after.  One replan is what
:class:`stlctl.online.Replanner` does when its plan breaks (:meth:`Replanner.replan`): the
remaining task of the executed prefix (STL progression), the shifted mission, the repair of
the plan held (:mod:`stlctl.online.incremental`), and a whole solve only when the repair
fails.  Per scenario the first plan is made once by the replanner (tracked for 10 samples
without drift); each replan starts at a tick ``k`` early on (``K - k`` ~ 590 steps left)
from the planned state pushed 0.15 m off (a drift past the tolerance), seed ``k``.
``--whole`` measures the whole solve instead (``incremental=False``, the old way).

**Crossings** (``--crossings SEEDS``).  The paper's scenarios with two moving discs placed to
cross the robot's first plan (:func:`crossing_mission`: each disc's centre passes through the
plan's position at 30 % and 60 % of its horizon, moving across the plan at
:data:`DISC_SPEED`; revealed within ``robot.sensing`` = :data:`SENSING`), written to
``benchmarks/online/``, each run as ``stlctl simulate M --noise 0.02 --rate 5 --seeds N``
does (:func:`stlctl.online.simulate`, the CLI's defaults: feedback tracking, budget 2 s) and
judged as it judges: accepted when ``check`` accepts the executed trajectory, clearance from
the discs included at and between samples.  Per seed: the status, whether the discs crossed
*that seed's* first plan (the first plans differ by seed), the plans and how each was made.

Run: ``.venv/bin/python benchmarks/bench_online.py [--replans 20] [--crossings 20]``;
writes ``benchmarks/results/online.json`` (and ``online-crossings.json``).  Part ``online``
of ``run.py``.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from bench_common import ROOT, certificate_kind, machine_info, median, percentile, say, write_json

SCENARIOS = ("paper-scenario-1", "paper-scenario-2", "paper-scenario-3")
MEDIAN_S, P95_S = 0.100, 0.250
DRIFT = 0.15
CROSSINGS = ROOT / "benchmarks" / "online"
DISC_RADIUS = 0.3
DISC_SPEED = 0.5
SENSING = 3.0
CROSS_AT = (0.3, 0.6)
NOISE, RATE = 0.02, 5.0


def _load() -> list[float]:
    return [round(x, 2) for x in os.getloadavg()]


def one_scenario(name: str, replans: int, budget: float, incremental: bool) -> dict[str, Any]:
    """``replans`` timed replans of one scenario (module doc)."""
    from stlctl.mission import load_mission_file
    from stlctl.online import Replanner

    mission = load_mission_file(ROOT / "missions" / f"{name}.yaml")
    rp = Replanner(mission, budget=budget, seed=0, incremental=incremental)
    rp.step(0.0, np.asarray(mission.robot.dynamics.x0, dtype=float))
    base = rp.plan
    if base is None:
        return {"mission": name, "first": rp.replans[-1].status.value, "replans": []}
    for k in range(1, 11):
        rp.step(k * mission.tau, base.states[k])
    prefix = list(rp.executed)
    rows: list[dict[str, Any]] = []
    rng = np.random.default_rng(0)
    for i in range(replans):
        k = 2 * (1 + i % 5)  # ticks at 5 Hz: samples 2..10
        x = base.states[k].copy()
        angle = rng.uniform(0, 2 * np.pi)
        x[:2] += DRIFT * np.array([np.cos(angle), np.sin(angle)])
        rp.plan, rp.plans, rp.verdict = base, [base], None
        rp.executed = prefix[:k]
        rp.seed = i - len(rp.replans)  # the replan's seed is i
        rec = rp.replan(k, x, "drift")
        rows.append(
            {
                "k": k,
                "remaining_steps": mission.K - k,
                "status": rec.status.value,
                "how": rec.how,
                "seconds": round(rec.seconds, 6),
                "cpu_seconds": round(rec.cpu_seconds, 6),
                "stages": {s: round(v, 6) for s, v in rec.stages.items()},
                "repair": rec.repair,
            }
        )
    return {"mission": name, "first": "solved", "replans": rows}


def summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    secs = [r["seconds"] for r in rows]
    cpu = [r["cpu_seconds"] for r in rows]
    names = sorted({s for r in rows for s in r["stages"] if s != "total"})
    hows = sorted({r["how"] for r in rows})
    return {
        "n": len(rows),
        "solved": sum(r["status"] == "solved" for r in rows),
        "how": {h: sum(r["how"] == h for r in rows) for h in hows},
        "median_s": median(secs),
        "p95_s": percentile(secs, 95),
        "max_s": max(secs),
        "median_cpu_s": median(cpu),
        "p95_cpu_s": percentile(cpu, 95),
        "median_stage_s": {s: median(r["stages"].get(s, 0.0) for r in rows) for s in names},
        "remaining_steps": median(r["remaining_steps"] for r in rows),
    }


def run(replans: int = 20, budget: float = 2.0, incremental: bool = True) -> dict[str, Any]:
    """Every scenario's replans, each summarised, and all of them together."""
    before = _load()
    per = [one_scenario(n, replans, budget, incremental) for n in SCENARIOS]
    every = [r for p in per for r in p["replans"]]
    for p in per:
        p["summary"] = summary(p["replans"]) if p["replans"] else None
    total = summary(every) if every else None
    ok = total is not None and total["median_s"] <= MEDIAN_S and total["p95_s"] <= P95_S
    return {
        "meta": machine_info(
            replans=replans,
            budget=budget,
            drift=DRIFT,
            incremental=incremental,
            load_before=before,
            load_after=_load(),
        ),
        "targets": {"median_s": MEDIAN_S, "p95_s": P95_S},
        "scenarios": per,
        "summary": total,
        "met": ok,
    }


def line(data: dict[str, Any]) -> str:
    s = data.get("summary")
    if not s:
        return "online: no replans measured"
    stages = ", ".join(f"{k} {v * 1000:.0f} ms" for k, v in s["median_stage_s"].items() if v)
    how = ", ".join(f"{n} {h}" for h, n in s["how"].items())
    return (
        f"online replan at ~{s['remaining_steps']:.0f} steps left: median "
        f"{s['median_s'] * 1000:.0f} ms, p95 {s['p95_s'] * 1000:.0f} ms wall "
        f"(CPU {s['median_cpu_s'] * 1000:.0f}/{s['p95_cpu_s'] * 1000:.0f} ms; target "
        f"{MEDIAN_S * 1000:.0f}/{P95_S * 1000:.0f} ms: {'met' if data['met'] else 'not met'}; "
        f"load {data['meta']['load_before']} -> {data['meta']['load_after']}); "
        f"{s['solved']}/{s['n']} solved ({how}); median per stage: {stages}"
    )


# ---------------------------------------------------------------------- crossings
def crossing_mission(name: str) -> Path:
    """``benchmarks/online/<name>-crossing.yaml``: the paper's mission ``name`` with two
    discs (radius :data:`DISC_RADIUS`, revealed within :data:`SENSING`) whose centres cross
    its first plan (``solve`` seed 0) at :data:`CROSS_AT` of the horizon, across the plan's
    direction there at :data:`DISC_SPEED` (from the left, then from the right)."""
    from stlctl.mission import load_mission_file
    from stlctl.pipeline import solve

    src = ROOT / "missions" / f"{name}.yaml"
    first = solve(load_mission_file(src), seed=0)
    assert first.states is not None and first.t is not None, f"{name}: no first plan"
    raw = yaml.safe_load(src.read_text())
    raw["name"] = f"{name}-crossing"
    raw["robot"]["sensing"] = SENSING
    discs = []
    K = len(first.t) - 1
    for i, frac in enumerate(CROSS_AT):
        k = round(frac * K)
        xy = first.states[:, :2]
        d = xy[min(k + 1, K)] - xy[max(k - 1, 0)]
        if np.hypot(*d) < 1e-6:  # the plan waits here: cross it along x
            d = np.array([1.0, 0.0])
        d = d / np.hypot(*d)
        n = np.array([-d[1], d[0]]) * (1 if i == 0 else -1)  # comes from that side
        v = -DISC_SPEED * n
        t = float(first.t[k])
        p0 = xy[k] - v * t  # at t = 0, so that it is at xy[k] at time t
        discs.append(
            {
                "name": f"disc{i + 1}",
                "radius": DISC_RADIUS,
                "start": [round(float(c), 4) for c in p0],
                "velocity": [round(float(c), 4) for c in v],
                "revealed": True,
            }
        )
    raw["moving_obstacles"] = discs
    CROSSINGS.mkdir(parents=True, exist_ok=True)
    out = CROSSINGS / f"{name}-crossing.yaml"
    head = (
        f"# {name} with two discs crossing its first plan (solve seed 0) at "
        f"{', '.join(f'{int(f * 100)} %' for f in CROSS_AT)} of the horizon, revealed within "
        f"{SENSING:g} m; written by benchmarks/bench_online.py (crossing_mission).\n"
    )
    out.write_text(head + yaml.safe_dump(raw, sort_keys=False))
    return out


def _run_one(mission: Any, s: int) -> dict[str, Any]:
    """One closed loop of a crossing mission, as ``stlctl simulate`` runs it."""
    from stlctl.moving import clearance
    from stlctl.online import simulate

    t0, c0 = time.perf_counter(), time.process_time()
    sim = simulate(mission, noise=NOISE, rate=RATE, seed=s, tracking="feedback")
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    plans = sim.replanner.plans
    crossed = False
    if plans:
        p = plans[0]
        for m in mission.moving_obstacles:
            gap, _ = clearance(m, p.t, p.states[:, :2], mission.robot.radius)
            crossed = crossed or bool(len(gap) and float(gap.min()) < 0)
    reps = sim.replans
    return {
        "seed": s,
        "status": sim.result.status.value,
        "reason": sim.result.reason.value,
        "certificate": certificate_kind(sim.result),
        "accepted": sim.accepted,
        "first_plan_crossed": crossed,
        "moving_clearance": sim.moving_clearance,
        "plans": len(plans),
        "replans": len(reps),
        "how": {h: sum(r.how == h for r in reps) for h in sorted({r.how for r in reps})},
        "why": {w: sum(r.why == w for r in reps) for w in sorted({r.why for r in reps})},
        "guarded": len(sim.replanner.guarded),  # samples the guard held back
        "dodged": len(sim.replanner.dodged),  # samples the dodge changed the control
        "replan_median_s": median(r.seconds for r in reps[1:]),
        "repair_median_s": median(r.seconds for r in reps if r.how == "repair"),
        "seconds": round(wall, 3),
        "cpu_seconds": round(cpu, 3),
        "message": sim.result.message,
    }


def crossings(
    seeds: int,
    first_seed: int = 0,
    build: bool = True,
    name: str = "online-crossings",
    only: tuple[str, ...] = SCENARIOS,
) -> dict[str, Any]:
    """Every crossing mission run for ``seeds`` seeds as ``stlctl simulate`` runs it, seed by
    seed across the scenarios; ``benchmarks/results/<name>.json`` is rewritten whole after
    every run (a stopped run keeps what it measured; ``complete`` says whether it ended)."""
    from stlctl.mission import load_mission_file

    before = _load()
    paths = [crossing_mission(n) if build else CROSSINGS / f"{n}-crossing.yaml" for n in only]
    missions = [load_mission_file(p) for p in paths]
    per: list[dict[str, Any]] = [
        {"mission": str(p.relative_to(ROOT)), "runs": [], "accepted": 0, "crossed": 0, "n": 0}
        for p in paths
    ]
    data: dict[str, Any] = {}
    for s in range(first_seed, first_seed + seeds):
        for entry, mission in zip(per, missions, strict=True):
            row = _run_one(mission, s)
            entry["runs"].append(row)
            entry["n"] += 1
            entry["accepted"] += row["accepted"]
            entry["crossed"] += row["first_plan_crossed"]
            say(f"{mission.name} seed {s}: {row['status']} ({row['replans']} plans, "
                f"{row['seconds']:.1f} s)")  # fmt: skip
            data = {
                "meta": machine_info(
                    seeds=seeds,
                    first_seed=first_seed,
                    noise=NOISE,
                    rate=RATE,
                    tracking="feedback",
                    budget=2.0,
                    disc_radius=DISC_RADIUS,
                    disc_speed=DISC_SPEED,
                    sensing=SENSING,
                    cross_at=list(CROSS_AT),
                    load_before=before,
                    load_now=_load(),
                ),
                "complete": False,
                "scenarios": per,
                "accepted": sum(p["accepted"] for p in per),
                "n": sum(p["n"] for p in per),
            }
            write_json(name, data)
    data["complete"] = True
    write_json(name, data)
    return data


def crossings_line(data: dict[str, Any]) -> str:
    per = "; ".join(
        f"{Path(p['mission']).stem}: {p['accepted']}/{p['n']} accepted "
        f"(discs crossed {p['crossed']} first plans)"
        for p in data["scenarios"]
    )
    return f"online crossings (noise 0.02, 5 Hz): {data['accepted']}/{data['n']} accepted; {per}"


CROSSING_SEEDS, CROSSING_ACCEPTED = 100, 95


def crossing_files() -> list[dict[str, Any]]:
    """Every ``benchmarks/results/online-crossings*.json``."""
    import json

    from bench_common import RESULTS

    return [json.loads(p.read_text()) for p in sorted(RESULTS.glob("online-crossings*.json"))]


def crossing_runs(files: list[dict[str, Any]]) -> dict[str, dict[int, dict[str, Any]]]:
    """Per crossing mission (its stem), seed -> run, each seed's run from the newest results
    file that holds it (``meta.date``; seeds split over files, e.g. 0-49 and 50-99, add up)."""
    out: dict[str, dict[int, dict[str, Any]]] = {}
    for data in sorted(files, key=lambda d: str(d.get("meta", {}).get("date", ""))):
        commit = str(data.get("meta", {}).get("git", {}).get("commit", ""))[:7]
        for p in data.get("scenarios", []):
            runs = out.setdefault(Path(p["mission"]).stem, {})
            for r in p["runs"]:
                runs[int(r["seed"])] = {**r, "commit": commit}
    return out


def honest(run: dict[str, Any]) -> bool:
    """A run that was not accepted ended with a verdict: ``infeasible`` or ``unsolved`` with a
    reason and a message (never ``solved`` for a rejected trajectory, never silent)."""
    if run["accepted"]:
        return run["status"] == "solved"
    return run["status"] in ("infeasible", "unsolved") and bool(run.get("message"))


def targets(
    latency: dict[str, Any] | None, files: list[dict[str, Any]]
) -> list[tuple[str, str, bool | None]]:
    """Issue 25's rows: replan latency (median <= 100 ms, p95 <= 250 ms wall at ~600 steps
    left), and per crossing mission >= 95 of 100 seeds accepted, every other run an honest
    verdict."""
    rows: list[tuple[str, str, bool | None]] = []
    s = (latency or {}).get("summary")
    if s:
        load = latency["meta"].get("load_before", ["?"])[0]  # type: ignore[index]
        commit = str(latency["meta"].get("git", {}).get("commit", ""))[:7]  # type: ignore[index]
        rows.append(
            (
                f"online replan at ~600 steps left (`Replanner.replan`): median <= "
                f"{MEDIAN_S * 1000:.0f} ms, p95 <= {P95_S * 1000:.0f} ms wall, 2 cores",
                f"{s['median_s'] * 1000:.0f} ms median, {s['p95_s'] * 1000:.0f} ms p95 wall; "
                f"CPU {s['median_cpu_s'] * 1000:.0f}/{s['p95_cpu_s'] * 1000:.0f} ms "
                f"({s['n']} replans, load {load}, commit {commit})",
                bool(latency["met"]),  # type: ignore[index]
            )
        )
    for stem, runs in sorted(crossing_runs(files).items()):
        n = len(runs)
        ok = sum(bool(r["accepted"]) for r in runs.values())
        bad = [k for k, r in sorted(runs.items()) if not honest(r)]
        others = sorted(k for k, r in runs.items() if not r["accepted"])
        commits = ", ".join(sorted({r["commit"] for r in runs.values()}))
        said = ", ".join(f"seed {k}: {runs[k]['status']} ({runs[k]['reason']})" for k in others)
        rows.append(
            (
                f"online {stem} (noise 0.02, 5 Hz, two crossing discs): >= {CROSSING_ACCEPTED} "
                f"of {CROSSING_SEEDS} seeds accepted by `check`, the rest an honest verdict",
                f"{ok}/{n} accepted" + (f"; {said}" if said else "")
                + (f"; {len(bad)} without a verdict" if bad else "") + f" (commit {commits})",
                n >= CROSSING_SEEDS and ok >= CROSSING_ACCEPTED and not bad,
            )
        )  # fmt: skip
    return rows


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--replans", type=int, default=20)
    p.add_argument("--budget", type=float, default=2.0)
    p.add_argument("--whole", action="store_true", help="no repair: whole solves (the old way)")
    p.add_argument("--crossings", type=int, default=0, help="seeds per crossing mission")
    p.add_argument("--first-seed", type=int, default=0)
    p.add_argument("--no-build", action="store_true", help="run benchmarks/online/ as it is")
    p.add_argument("--scenario", action="append", choices=SCENARIOS, help="only these (repeat)")
    p.add_argument("--tag", default="", help="results file: online-crossings<tag>.json")
    a = p.parse_args(argv)
    if a.replans > 0:
        data = run(a.replans, a.budget, incremental=not a.whole)
        say(f"wrote {write_json('online-whole' if a.whole else 'online', data)}")
        say(line(data))
    if a.crossings > 0:
        tag = a.tag or ("" if a.first_seed == 0 else f"-from-{a.first_seed}")
        only = tuple(a.scenario) if a.scenario else SCENARIOS
        cdata = crossings(a.crossings, a.first_seed, not a.no_build, "online-crossings" + tag, only)
        say(f"wrote benchmarks/results/online-crossings{tag}.json")
        say(crossings_line(cdata))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
