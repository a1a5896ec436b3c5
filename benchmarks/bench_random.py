"""Part ``random``: ~1000 seeded random missions (tests/randmission.py), solved and judged twice.

Each seed's mission is solved in-process (``stlctl.pipeline.solve``, a time limit per
mission) on a pool of worker processes.  Every run that says ``solved`` is written with
``stlctl.outputs.write_result`` and re-judged (a) by ``stlctl check --json`` in a separate
process and (b) by tests/independent_eval.py, which shares no code with stlctl.  Any rejection
is a bug (DESIGN §3 decision 7).  Every random mission comes with a witness, a stop-and-turn
trajectory at 0.5 v_max that ``check_trajectory`` accepts, so every give-up is a give-up on a
feasible mission; the witness is re-checked here to say so.

``python benchmarks/bench_random.py [--count N] [-j 2] [--time-limit S]`` writes
``benchmarks/results/random.json`` and prints the summary line and the give-ups.  With
``--wide`` the missions come from the widened generator (``random_case(seed, wide=True)``,
issue 22: forward-only, slow and slow-turning robots, long horizons, exact-time windows,
narrow doors, patrols at the witness's cycle time) and go to ``random-wide.json``.
"""

from __future__ import annotations

import argparse
import collections
import json
import multiprocessing
import signal
import subprocess
import sys
import tempfile
import time
import traceback
import warnings
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bench_common import certificate_kind, machine_info, median, percentile, say, write_json

DEFAULT_COUNT = 1000
DEFAULT_TIME_LIMIT = 10.0


def _check_process(traj: Path) -> dict[str, Any]:
    """``stlctl check --json`` in its own process."""
    proc = subprocess.run(
        [sys.executable, "-m", "stlctl", "check", str(traj), "--json"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    try:
        out = json.loads(proc.stdout)
    except json.JSONDecodeError:
        out = {"satisfied": False, "reasons": [f"no JSON on stdout: {proc.stderr[-300:]}"]}
    return {
        "exit_code": proc.returncode,
        "satisfied": bool(out.get("satisfied")),
        "reasons": out.get("reasons", []),
    }


def run_one(
    seed: int, time_limit: float, fragment_only: bool = True, wide: bool = False
) -> dict[str, Any]:
    """Solve random mission ``seed`` and judge the result; a JSON-ready row.  With
    ``fragment_only=False`` the missions go beyond today's fragment; a spec ``solve`` refuses
    (exit 2 on the command line) gets status ``refused``.  ``wide`` picks the widened
    generator."""
    from stlctl.check import check_trajectory
    from stlctl.errors import StlctlError
    from stlctl.mission import load_mission
    from stlctl.outputs import write_result
    from stlctl.pipeline import solve
    from tests.independent_eval import evaluate
    from tests.randmission import random_case

    try:
        case = random_case(seed, fragment_only=fragment_only, wide=wide)
    except Exception as exc:  # a generator bug: say so, do not stop the benchmark
        return {
            "seed": seed,
            "spec": "",
            "kinds": [],
            "status": "exception",
            "reason": "generator",
            "message": f"random_case: {exc!r}"[:500],
            "seconds": 0.0,
        }
    m = case.mission
    row: dict[str, Any] = {
        "seed": seed,
        "spec": m["spec"],
        "kinds": list(case.kinds),
        "workspace": case.workspace_kind,
        "obstacles": len(m["obstacles"]),
        "radius": m["robot"]["radius"],
        "tau": m["tau"],
        "v_max": m["robot"]["v"][1],
        "v_min": m["robot"]["v"][0],
        "omega_max": m["robot"]["omega"][1],
    }
    t0 = time.perf_counter()
    c0 = time.process_time()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            mission = load_mission(m)
            row["K"] = mission.K
            res = solve(mission, time_limit=time_limit)
    except StlctlError as exc:  # refused as input (outside the fragment): not a crash
        row.update(
            status="refused",
            reason=type(exc).__name__,
            message=str(exc)[:500],
            seconds=round(time.perf_counter() - t0, 3),
        )
        return row
    except Exception as exc:  # a crash is a finding, not the end of the benchmark
        row.update(
            status="exception",
            reason=type(exc).__name__,
            message=str(exc)[:500],
            traceback=traceback.format_exc()[-2000:],
            seconds=round(time.perf_counter() - t0, 3),
        )
        return row
    row.update(
        status=res.status.value,
        reason=res.reason.value,
        certificate=certificate_kind(res),
        message=res.message[:500],
        seconds=round(time.perf_counter() - t0, 3),
        cpu_seconds=round(time.process_time() - c0, 3),
    )
    if res.solved:
        with tempfile.TemporaryDirectory(prefix="stlctl-random-") as tmp:
            out = Path(tmp) / "out"
            write_result(res, out, plots=False)
            traj = json.loads((out / "trajectory.json").read_text())
            row["check"] = _check_process(out / "trajectory.json")
        v = evaluate(m, traj["t"], traj["states"], traj["controls"])
        row["independent"] = {"ok": v.ok, "reasons": list(v.reasons)}
        row["rejected"] = not (v.ok and row["check"]["satisfied"])
    else:
        w = case.witness
        chk = check_trajectory(mission, w.t, w.states, w.controls)
        row["witness_ok"] = bool(chk.satisfied)
    return row


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Counts, the summary line, give-ups and rejections."""
    st = collections.Counter(r["status"] for r in rows)
    solved = [r for r in rows if r["status"] == "solved"]
    rejected = [r for r in solved if r["rejected"]]
    rejected_indep = [r for r in solved if not r["independent"]["ok"]]
    rejected_check = [r for r in solved if not r["check"]["satisfied"]]
    infeasible = [r for r in rows if r["status"] == "infeasible"]  # proved: wrong if witnessed
    gave_up = [r for r in rows if r["status"] in ("infeasible", "unsolved")]
    refused = [r for r in rows if r["status"] == "refused"]
    ended = ("solved", "infeasible", "unsolved", "refused")
    errors = [r for r in rows if r["status"] not in ended]
    feasible_giveups = [r for r in gave_up if r.get("witness_ok")]
    by_kind: dict[str, dict[str, int]] = {}
    for r in rows:
        for k in set(r["kinds"]):
            d = by_kind.setdefault(k, {"missions": 0, "gave_up": 0, "errors": 0, "rejected": 0})
            d["missions"] += 1
            d["gave_up"] += r["status"] != "solved"
            d["errors"] += r["status"] not in ended
            d["rejected"] += bool(r.get("rejected"))
    secs = [r["seconds"] for r in solved]
    line = (
        f"{len(solved)} solved, {len(rejected_indep)} rejected by the independent check, "
        f"{len(gave_up) - len(infeasible)} unsolved, {len(infeasible)} infeasible, "
        f"{len(errors)} errors"
    ) + (f" ({len(refused)} refused as outside the fragment)" if refused else "")
    return {
        "line": line,
        "missions": len(rows),
        "solved": len(solved),
        "rejected": len(rejected),
        "rejected_by_independent_check": len(rejected_indep),
        "rejected_by_stlctl_check": len(rejected_check),
        "infeasible": len(infeasible),
        "unsolved": len(gave_up) - len(infeasible),
        "gave_up": len(gave_up),
        "gave_up_with_witness": len(feasible_giveups),
        "infeasible_with_witness": sum(bool(r.get("witness_ok")) for r in infeasible),
        "errors": len(errors),
        "refused": len(refused),
        "statuses": dict(st),
        "solve_seconds_median": median(secs),
        "solve_seconds_p90": percentile(secs, 90),
        "solve_cpu_seconds_median": median(cpu) if (cpu := _cpu(solved)) else None,
        "solve_cpu_seconds_p90": percentile(cpu, 90) if cpu else None,
        "by_kind": by_kind,
        "gave_up_by_reason": dict(
            collections.Counter(r.get("reason", "") for r in gave_up + errors)
        ),
        "rejections": [
            {
                "seed": r["seed"],
                "spec": r["spec"],
                "independent": r["independent"]["reasons"],
                "check": r["check"]["reasons"],
            }
            for r in rejected
        ],
        "give_ups": [
            {
                "seed": r["seed"],
                "spec": r["spec"],
                "status": r["status"],
                "reason": r["reason"],
                "message": r["message"],
                "witness_ok": r.get("witness_ok"),
            }
            for r in rows
            if r["status"] not in ("solved", "refused")
        ],
    }


def _cpu(rows: list[dict[str, Any]]) -> list[float]:
    """The CPU seconds of the rows that have them (runs from before they were kept have not)."""
    return [r["cpu_seconds"] for r in rows if "cpu_seconds" in r]


def _raise_interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def run(
    count: int,
    jobs: int,
    time_limit: float = DEFAULT_TIME_LIMIT,
    checkpoint: Callable[[dict[str, Any]], Any] | None = None,
    fragment_only: bool = True,
    wide: bool = False,
    first: int = 0,
) -> dict[str, Any]:
    """Seeds ``first..first+count-1`` on ``jobs`` worker processes; stops cleanly on Ctrl-C or
    SIGTERM (what is done is kept); ``checkpoint`` gets the partial results every 100 missions."""
    rows: list[dict[str, Any]] = []
    # a shell starts background jobs with SIGINT ignored: make Ctrl-C / kill -INT work anyway
    old = {sig: signal.signal(sig, _raise_interrupt) for sig in (signal.SIGINT, signal.SIGTERM)}
    ctx = multiprocessing.get_context("spawn")
    t0 = time.perf_counter()
    interrupted = False
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=ctx)
    try:
        pending: set[Future[dict[str, Any]]] = {
            pool.submit(run_one, s, time_limit, fragment_only, wide)
            for s in range(first, first + count)
        }
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for fut in done:
                rows.append(fut.result())
                r = rows[-1]
                if r["status"] != "solved" or r.get("rejected"):
                    bad = "REJECTED " if r.get("rejected") else ""
                    say(f"random seed {r['seed']}: {bad}{r['status']}: {r['message'][:160]}")
                if len(rows) % 50 == 0:
                    say(f"random: {len(rows)}/{count} in {time.perf_counter() - t0:.0f} s")
                if checkpoint is not None and len(rows) % 100 == 0:
                    part = _result(
                        rows, count, jobs, time_limit, t0, True, fragment_only, wide, first
                    )
                    checkpoint(part)
    except KeyboardInterrupt:
        interrupted = True
        say("random: interrupted; writing what is done")
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
        for sig, handler in old.items():
            signal.signal(sig, handler)
    return _result(rows, count, jobs, time_limit, t0, interrupted, fragment_only, wide, first)


def _result(
    rows: list[dict[str, Any]],
    count: int,
    jobs: int,
    time_limit: float,
    t0: float,
    partial: bool,
    fragment_only: bool,
    wide: bool = False,
    first: int = 0,
) -> dict[str, Any]:
    rows = sorted(rows, key=lambda r: r["seed"])
    meta = machine_info(
        part="random-wide" if wide else "random",
        count=count,
        first_seed=first,
        jobs=jobs,
        time_limit=time_limit,
        fragment_only=fragment_only,
        wide=wide,
    )
    return {
        "meta": meta,
        "bench_seconds": round(time.perf_counter() - t0, 1),
        "interrupted": partial,
        "summary": summarise(rows),
        "runs": rows,
    }


def target(data: dict[str, Any] | None) -> tuple[str, str, bool | None] | None:
    """DESIGN §6's "zero trajectories reported solved that check or an independent monitor
    rejects", as a row of the targets table."""
    if not data:
        return None
    s = data["summary"]
    return (
        "random missions: zero `solved` results that `check` (another process) or the "
        "independent evaluator rejects",
        f"{s['rejected']} of {s['solved']} solved rejected ({s['missions']} missions)",
        s["rejected"] == 0,
    )


def render_lines(data: dict[str, Any] | None) -> list[str]:
    """The README's paragraph on random missions."""
    if not data:
        return []
    s = data["summary"]
    meta = data["meta"]
    lines = [
        f"**Random missions** (`benchmarks/bench_random.py`, seeds 0..{s['missions'] - 1} of "
        "tests/randmission.py: box, L and U workspaces, up to 40 obstacles of every shape, "
        "overlapping regions, every sub-task kind of the fragment; in-process solve with a "
        f"{meta['time_limit']:g} s limit; every `solved` re-judged by `stlctl check --json` in "
        "another process and by tests/independent_eval.py):",
        "",
        f"> {s['line']}",
        "",
        f"Every random mission has a witness (a stop-and-turn trajectory at 0.5 v_max that "
        f"`check` accepts), so all {s.get('gave_up', s['infeasible'])} give-ups are on "
        f"feasible missions ({s.get('gave_up_with_witness', s['infeasible_with_witness'])} "
        "witnesses re-checked; "
        f"{s['infeasible_with_witness']} said infeasible, which must be 0); "
        f"{s['rejected_by_stlctl_check']} solved runs rejected by `stlctl check`; solve "
        f"seconds median {_fmt(s['solve_seconds_median'])}, p90 "
        f"{_fmt(s['solve_seconds_p90'])} (2 workers on a shared machine).",
        "",
    ]
    rows = [
        f"| {_KINDS.get(k, k)} | {d['missions']} | {d['gave_up']} "
        f"({d['gave_up'] / max(1, d['missions']):.1%}) |"
        for k, d in sorted(s["by_kind"].items())
    ]
    lines += ["| sub-task kind | missions with one | gave up |", "|---|---|---|", *rows, ""]
    lines += _give_up_seeds(s, "random.json")
    return lines


def _give_up_seeds(s: dict[str, Any], name: str) -> list[str]:
    if not s["give_ups"]:
        return []
    shown = ", ".join(str(g["seed"]) for g in s["give_ups"][:20])
    more = f", … ({len(s['give_ups'])})" if len(s["give_ups"]) > 20 else ""
    return [f"Give-ups (seeds; specs and reasons in `{name}`): {shown}{more}.", ""]


WIDE_GIVE_UP = 0.005
"""Issue 22: at most 0.5 % of the widened generator's missions give up, none rejected."""


def _wide_gave_up(s: dict[str, Any]) -> int:
    """Give-ups on missions with a witness (``unsolved`` and ``infeasible``; results from
    before ``unsolved`` existed counted them all as ``infeasible``), plus errors."""
    return int(s.get("gave_up_with_witness", s["infeasible_with_witness"]) + s["errors"])


def wide_targets(data: dict[str, Any] | None) -> list[tuple[str, str, bool | None]]:
    """Issue 22's "the widened random generator: <= 0.5 % give-ups over 1000 missions, 0
    rejected", as a row of the targets table (``None``: fewer than 1000 missions measured)."""
    if not data or not data.get("summary"):
        return []
    s = data["summary"]
    n = s["missions"]
    if not n:
        return []
    g = _wide_gave_up(s)
    ok = g / n <= WIDE_GIVE_UP and s["rejected"] == 0
    return [
        (
            f"wide random missions (forward-only, slow, slow-turning robots, K ≤ 5000, "
            f"exact-time windows, narrow doors): ≤ {WIDE_GIVE_UP:.1%} give up over 1000, "
            "0 rejected",
            f"{g}/{n} = {g / n:.1%} gave up, {s['rejected']} of {s['solved']} solved rejected"
            + ("" if n >= 1000 else f" (only {n} missions)"),
            ok if n >= 1000 or not ok else None,
        )
    ]


def render_wide_lines(data: dict[str, Any] | None) -> list[str]:
    """The README's paragraph and kind table on the widened generator (issue 22)."""
    if not data or not data.get("summary"):
        return []
    s = data["summary"]
    meta = data["meta"]
    rows = [
        f"| {_KINDS.get(k, k)} | {d['missions']} | {d['gave_up']} "
        f"({d['gave_up'] / max(1, d['missions']):.1%}) | {d.get('rejected', 0)} |"
        for k, d in sorted(s["by_kind"].items())
    ]
    return [
        f"**Wide random missions** (`benchmarks/bench_random.py --wide`, seeds "
        f"{(f0 := meta.get('first_seed', 0))}..{f0 + s['missions'] - 1} of "
        "`random_case(seed, wide=True)` in tests/randmission.py, "
        "a seed family of its own: besides every kind above, forward-only robots (v ≥ 0), "
        "slow robots (0.2–0.5 m/s), turn rates 0.4–0.6 rad/s, horizons of 2000–5000 steps, "
        "exact-time windows `G[t,t] p` and `F[t,t] G[0,d] p`, walls with a door of the "
        "robot's diameter + 10 cm on the witness's path, patrols whose period is close to "
        f"the witness's cycle; in-process solve with a {meta['time_limit']:g} s limit, "
        f"{meta.get('jobs', 2)} workers on a shared machine; judged as above; every mission "
        "has a witness that `check` accepts):",
        "",
        f"> {s['line']}",
        "",
        *_before_the_split(s),
        f"{_wide_gave_up(s)} give-ups on feasible missions{_by_reason(s)}, {s['rejected']} "
        f"solved runs rejected; solve seconds median {_fmt(s['solve_seconds_median'])}, p90 "
        f"{_fmt(s['solve_seconds_p90'])}"
        + (
            f" (CPU seconds median {_fmt(c)}, p90 {_fmt(s.get('solve_cpu_seconds_p90'))})"
            if (c := s.get("solve_cpu_seconds_median")) is not None
            else ""
        )
        + f"; run {meta.get('date', '?')}, commit "
        f"`{(meta.get('git', {}).get('commit') or '?')[:10]}`"
        + (f", load average at the end {la[0]:.1f}" if (la := meta.get("load_average")) else "")
        + ".",
        "",
        "| kind (sub-task or mission) | missions with one | gave up | rejected |",
        "|---|---|---|---|",
        *rows,
        "",
        *_give_up_seeds(s, "random-wide.json"),
    ]


def _by_reason(s: dict[str, Any]) -> str:
    """How many give-ups ended at the time limit (wall clock: inflated on a loaded machine)
    and for which other reasons, as a parenthesis (nothing for results without the count)."""
    by = s.get("gave_up_by_reason")
    if not by:
        return ""
    n = by.get("time_limit", 0)
    rest = ", ".join(f"{v} {k}" for k, v in sorted(by.items()) if k != "time_limit")
    return f" ({n} at the time limit, a wall-clock limit{'; ' + rest if rest else ''})"


def _before_the_split(s: dict[str, Any]) -> list[str]:
    """A note for results measured before ``unsolved`` existed: their ``infeasible`` are
    give-ups on feasible missions, not proofs (issue 20)."""
    st = s.get("statuses", {})
    if "unsolved" in st or not st.get("infeasible") or not s.get("infeasible_with_witness", 1):
        return []
    return [
        "Measured before `solve` told `unsolved` from `infeasible` (issue 20): the "
        f"{st['infeasible']} `infeasible` above are give-ups on missions with a witness, "
        "today's `unsolved`, not proofs.",
        "",
    ]


_KINDS = {
    "F": "`F φ` (reach)",
    "G": "`G φ` (be in φ at given times)",
    "G!": "`G !p` (avoid)",
    "U": "`φ1 U φ2`",
    "FG": "`F G φ` (reach and stay)",
    "GF": "`G F φ` (patrol)",
    "G=": "`G[t,t] φ` (exact time)",
    "FG=": "`F[t,t] G[c,d] φ` (stay from an exact time)",
    "GF~": "`G F φ` with a period close to the witness's cycle time",
    "forward-only": "robot: forward only (v ≥ 0)",
    "slow": "robot: slow (v_max 0.2–0.5 m/s)",
    "turn<=0.6": "robot: slow turns (ω_max 0.4–0.6 rad/s)",
    "K>=2000": "horizon K ≥ 2000 steps",
    "door": "a door of the robot's width + 10 cm on the witness's path",
}


def _fmt(x: float | None) -> str:
    return "–" if x is None else f"{x:.2f}"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="benchmarks/bench_random.py", description=__doc__)
    p.add_argument("--count", type=int, default=DEFAULT_COUNT, help="seeds 0..N-1 (1000)")
    p.add_argument(
        "--first", type=int, default=0, help="the first seed (0): seeds FIRST..FIRST+N-1"
    )
    p.add_argument("-j", "--jobs", type=int, default=2, help="worker processes (2)")
    p.add_argument(
        "--time-limit", type=float, default=DEFAULT_TIME_LIMIT, help="seconds per solve (10)"
    )
    p.add_argument(
        "--beyond-fragment",
        action="store_true",
        help="missions beyond today's fragment (overlaps, disjunctions, door until, responses); "
        "results go to random-beyond.json",
    )
    p.add_argument(
        "--wide",
        action="store_true",
        help="the widened generator (issue 22: forward-only, slow, slow-turning robots, "
        "K up to 5000, exact-time windows, narrow doors); results go to random-wide.json "
        "(random-wide-beyond.json with --beyond-fragment)",
    )
    a = p.parse_args(argv)
    if a.count < 1 or a.jobs < 1 or a.time_limit <= 0 or a.first < 0:
        p.error("--count and --jobs must be at least 1, --time-limit > 0, --first >= 0")
    name = "random" + ("-wide" if a.wide else "") + ("-beyond" if a.beyond_fragment else "")
    data = run(
        a.count,
        a.jobs,
        a.time_limit,
        checkpoint=lambda d: write_json(name, d),
        fragment_only=not a.beyond_fragment,
        wide=a.wide,
        first=a.first,
    )
    say(f"wrote {write_json(name, data)}")
    s = data["summary"]
    for g in s["give_ups"]:
        w = "feasible (witness ok)" if g["witness_ok"] else "witness not accepted"
        say(f"  give-up seed {g['seed']} [{w}]: {g['spec']}\n      {g['message'][:300]}")
    for r in s["rejections"]:
        say(f"  REJECTED seed {r['seed']}: {r['spec']}\n      {r['independent']} {r['check']}")
    print(s["line"])
    return 1 if s["rejected"] else 0


if __name__ == "__main__":
    sys.exit(main())
