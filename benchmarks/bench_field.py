"""Part ``field`` (issue 22): the field's benchmark scenarios, translated into missions.

The missions are ``benchmarks/field/*.yaml``: stlpy's seven benchmark scenarios
(vincekurtz/stlpy, ``stlpy/benchmarks/`` with the parameters of its ``examples/``) and the
one-robot scenarios of Sun et al.'s STLPlanning (sundw2014/STLPlanning: stlcg-1, stlcg-2,
rover, door puzzles 1 and 2).  Each file's first comment names its source and what was
changed for a unicycle.  The multi-robot ones (wall-1, wall-2, rover-2) are team missions in
``benchmarks/field/teams/``, validated by the tests only.

Per scenario and seed ``0..seeds-1``: one whole ``stlctl solve M --no-plots -q --seed s
--time-limit L`` process (wall time by ``time.perf_counter`` around it), its ``report.json``
(status, reason, the planner's message), and for a ``solved`` result ``stlctl check --json``
of its trajectory in another process (``bench_random._check_process``).  A seed counts as
solved only when check accepts it.  ``budget`` caps the seconds spent on one scenario: once
its runs have used that much, its remaining seeds are skipped (and counted as not run).

The table puts stlctl beside the published figures (issue 22): STL-GCS (2026) and stlpy's
MICP as reported there, on their own hardware; the targets are issue 22's (>= 95 of 100
seeds solved and verified, <= 1 s whole-process median, door puzzle 2 <= 4 s).

``python benchmarks/bench_field.py [--seeds N] [--time-limit S] [--budget S] [--only STEM]``
writes ``benchmarks/results/field.json`` and prints the table; :func:`run` is the entry
``benchmarks/run.py`` calls.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_common import (
    ROOT,
    certificate_kind,
    child_env,
    machine_info,
    median,
    read_json,
    say,
    stlctl_exe,
    write_json,
)
from bench_random import _check_process as check_process

FIELD = ROOT / "benchmarks" / "field"
TEAMS = FIELD / "teams"
SUCCESS_TARGET = 0.95
DEFAULT_TIME_LIMIT = 60.0


@dataclass(frozen=True)
class Scenario:
    """One field scenario: its mission stem, where it comes from, the published figures
    (seconds, ``None`` where none is published) and issue 22's time target."""

    stem: str
    source: str
    stl_gcs: float | None = None
    stlpy_micp: float | None = None
    target_s: float = 1.0
    expect: str = "solved"  # "infeasible": the translation has no solution (see the file)


SCENARIOS: tuple[Scenario, ...] = (
    Scenario("stlpy-reach-avoid", "stlpy"),
    Scenario("stlpy-either-or", "stlpy"),
    Scenario("stlpy-multitarget", "stlpy"),
    Scenario("stlpy-narrow-passage", "stlpy"),
    Scenario("stlpy-door-puzzle", "stlpy"),
    Scenario("stlpy-stepping-stones", "stlpy", expect="infeasible"),
    Scenario("stlpy-nonlinear-reach-avoid", "stlpy"),
    # issue 22: "STL-GCS ... stlcg in 0.39 s" (which of the two is not said: both shown)
    Scenario("sun-stlcg-1", "STLPlanning", stl_gcs=0.39),
    Scenario("sun-stlcg-2", "STLPlanning", stl_gcs=0.39),
    Scenario("sun-rover", "STLPlanning", stl_gcs=3.86, stlpy_micp=866.0),
    Scenario("sun-door-puzzle-1", "STLPlanning", stl_gcs=4.5, stlpy_micp=3020.0),
    Scenario("sun-door-puzzle-2", "STLPlanning", target_s=4.0),
)
TEAM_SCENARIOS = ("sun-wall-1", "sun-wall-2", "sun-rover-2")
BY_STEM = {s.stem: s for s in SCENARIOS}


def mission_path(stem: str) -> Path:
    """``benchmarks/field/<stem>.yaml``."""
    return FIELD / f"{stem}.yaml"


def scenarios(only: Sequence[str] | None = None) -> list[Scenario]:
    """The scenarios, optionally only those whose stem contains one of ``only``."""
    return [s for s in SCENARIOS if not only or any(o in s.stem for o in only)]


def source_line(path: Path) -> str:
    """The first comment line of a field mission (it names the scenario's source)."""
    first = path.read_text().splitlines()[0] if path.exists() else ""
    return first.lstrip("# ").strip() if first.startswith("#") else ""


def _read_report(out: Path) -> dict[str, Any]:
    for name in ("report.json", "last-failure.json"):
        if (out / name).exists():
            return json.loads((out / name).read_text())
    return {}


def run_seed(path: Path, seed: int, time_limit: float, work: Path) -> dict[str, Any]:
    """One whole-process solve, its report and (when solved) ``stlctl check`` in another
    process.  A JSON-ready row."""
    out = work / f"{path.stem}-{seed}"
    cmd = [
        str(stlctl_exe()),
        "solve",
        str(path),
        "--no-plots",
        "-q",
        "-o",
        str(out),
        "--seed",
        str(seed),
        "--time-limit",
        f"{time_limit:g}",
    ]
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(
            cmd, capture_output=True, text=True, env=child_env(), timeout=time_limit + 120
        )
        code, err = proc.returncode, proc.stderr
    except subprocess.TimeoutExpired:
        code, err = -1, f"no exit {time_limit + 120:g} s after the start"
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)  # the solve process's user + sys
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    rep = _read_report(out)
    row: dict[str, Any] = {
        "seed": seed,
        "exit": code,
        "wall_s": round(wall, 3),
        "cpu_s": round(cpu, 3),
        "load1": round(os.getloadavg()[0], 2),
        "status": rep.get("status", "missing-report"),
        "reason": rep.get("reason"),
        "certificate": certificate_kind(rep),
        "K": rep.get("K"),
        "solve_s": (rep.get("seconds") or {}).get("total"),
        "stage_s": {
            k: round(v, 3)
            for k, v in (rep.get("seconds") or {}).items()
            if isinstance(v, int | float) and v
        },
        "plans": (rep.get("attempts") or {}).get("plans"),
        "strengthening": rep.get("strengthening"),
    }
    if row["status"] != "solved":
        msg = rep.get("message") or (err.strip().splitlines()[-1] if err.strip() else "")
        row["message"] = str(msg)[:400]
        row["verified"] = False
        return row
    traj = out / "trajectory.json"
    row["check"] = check_process(traj) if traj.exists() else {"exit_code": None}
    row["verified"] = bool(row["check"].get("satisfied")) and row["check"]["exit_code"] == 0
    return row


def run_seed_in_process(path: Path, seed: int, time_limit: float) -> dict[str, Any]:
    """One solve in this process (``stlctl.pipeline.solve``; CPU by ``time.process_time``)
    and, when solved, :func:`stlctl.check.check_trajectory` of its trajectory with its
    controls (the independent judge; the whole-process runs re-judge in another process).
    A JSON-ready row like :func:`run_seed`'s."""
    import warnings

    from stlctl.check import check_trajectory
    from stlctl.mission import load_mission_file
    from stlctl.pipeline import solve

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = load_mission_file(path)
    c0, t0 = time.process_time(), time.perf_counter()
    res = solve(m, seed=seed, time_limit=time_limit)
    cpu, wall = time.process_time() - c0, time.perf_counter() - t0
    row: dict[str, Any] = {
        "seed": seed,
        "in_process": True,
        "wall_s": round(wall, 3),
        "cpu_s": round(cpu, 3),
        "load1": round(os.getloadavg()[0], 2),
        "status": res.status.value,
        "reason": res.reason.value if res.reason is not None else None,
        "certificate": certificate_kind(res),
        "K": m.K,
    }
    if res.status.value != "solved" or res.states is None:
        row["message"] = str(res.message)[:400]
        row["verified"] = False
        return row
    t = m.tau * np.arange(len(res.states))
    chk = check_trajectory(m, t, res.states, res.controls)
    row["check"] = {"satisfied": bool(chk.satisfied), "robustness": float(chk.robustness)}
    row["verified"] = bool(chk.satisfied)
    return row


FAILURE_KEYS = ("seed", "status", "reason", "certificate", "wall_s", "message", "check")
"""What a scenario's ``failures`` keep of each seed that is not as expected."""


def summarise(sc: Scenario, rows: list[dict[str, Any]], seeds: int) -> dict[str, Any]:
    """A scenario's line: counts, medians, failures (every seed that is not as expected)."""
    verified = [r for r in rows if r.get("verified")]
    rejected = [r for r in rows if r["status"] == "solved" and not r.get("verified")]
    infeasible = [r for r in rows if r["status"] == "infeasible"]
    certified = [r for r in infeasible if r.get("certificate")]  # proved (issue 20)
    as_expected = verified if sc.expect == "solved" else certified
    return {
        "mission": sc.stem,
        "source": sc.source,
        "expect": sc.expect,
        "K": next((r["K"] for r in rows if r.get("K")), None),
        "seeds": seeds,
        "seeds_run": len(rows),
        "verified": len(verified),
        "rejected": len(rejected),
        "infeasible": len(infeasible),
        "as_expected": len(as_expected),
        "median_s": median(r["wall_s"] for r in rows),
        "median_cpu_s": median(r.get("cpu_s") for r in rows),
        "in_process": any(r.get("in_process") for r in rows),
        "median_solved_s": median(r["wall_s"] for r in verified),
        "max_s": max((r["wall_s"] for r in rows), default=None),
        "target_s": sc.target_s,
        "stl_gcs_s": sc.stl_gcs,
        "stlpy_micp_s": sc.stlpy_micp,
        "failures": [{k: r.get(k) for k in FAILURE_KEYS} for r in rows if r not in as_expected],
        "runs": rows,
    }


def run(
    seeds: int = 100,
    time_limit: float = DEFAULT_TIME_LIMIT,
    budget: float | None = None,
    only: Sequence[str] | None = None,
    in_process: bool = False,
) -> dict[str, Any]:
    """Every scenario x seeds, one whole process at a time (``in_process``: one solve at a
    time in this process, for success counts over many seeds).  The ``field.json``
    (``field-success.json``) contents."""
    t0 = time.perf_counter()
    out = []
    with tempfile.TemporaryDirectory(prefix="stlctl-field-") as tmp:
        work = Path(tmp)
        subprocess.run(  # warm-up (byte-compiled files, page cache); not counted
            [str(stlctl_exe()), "validate", str(mission_path(SCENARIOS[0].stem))],
            capture_output=True,
            env=child_env(),
            check=False,
        )
        for sc in scenarios(only):
            rows: list[dict[str, Any]] = []
            spent = 0.0
            for s in range(seeds):
                if budget is not None and spent >= budget:
                    break
                if in_process:
                    row = run_seed_in_process(mission_path(sc.stem), s, time_limit)
                else:
                    row = run_seed(mission_path(sc.stem), s, time_limit, work)
                spent += row["wall_s"]
                rows.append(row)
            line = summarise(sc, rows, seeds)
            out.append(line)
            say(
                f"field {sc.stem}: {line['as_expected']}/{line['seeds_run']} "
                f"{'verified' if sc.expect == 'solved' else 'infeasible as expected'}"
                f" ({seeds - line['seeds_run']} not run), median {line['median_s']:.2f} s"
            )
    meta = machine_info(
        part="field", seeds=seeds, time_limit=time_limit, budget=budget, in_process=in_process
    )
    return {"meta": meta, "bench_seconds": round(time.perf_counter() - t0, 1), "scenarios": out}


def merge(previous: dict[str, Any] | None, data: dict[str, Any]) -> dict[str, Any]:
    """``data`` (a run over some scenarios, ``--only``) laid over ``previous``: its scenario
    lines replace theirs, the others are kept in their order, with the earlier meta under
    ``meta.earlier_meta``."""
    if not previous or not previous.get("scenarios"):
        return data
    here = {ln["mission"]: ln for ln in data["scenarios"]}
    lines = [here.pop(ln["mission"], ln) for ln in previous["scenarios"]] + list(here.values())
    meta = {**data["meta"], "scenarios_run_here": [ln["mission"] for ln in data["scenarios"]]}
    meta["earlier_meta"] = previous.get("meta", {})
    return {**data, "meta": meta, "scenarios": lines}


def _time(line: dict[str, Any]) -> float | None:
    """The scenario's measured time against its target: the median CPU seconds (user + sys)
    of the whole processes where they were recorded (the machine is shared: wall times
    there follow the load), else the median wall time."""
    cpu = line.get("median_cpu_s")
    return cpu if cpu is not None else line["median_s"]


def _success_lines(success: dict[str, Any] | None) -> dict[str, dict[str, Any]]:
    return {ln["mission"]: ln for ln in (success or {}).get("scenarios", [])}


def _read_success() -> dict[str, Any] | None:
    return read_json("field-success")


def _ok(line: dict[str, Any], many: dict[str, Any] | None = None) -> bool:
    """Issue 22's target for one scenario: >= 95 % of the seeds asked for as expected (seeds
    not run count as misses; the in-process run over many seeds, ``many``, when there is
    one, else the whole processes), none rejected by check, no verified solution of a
    scenario expected infeasible, median whole-process time within the target."""
    med = _time(line)
    counted = many if many is not None else line
    return (
        counted["as_expected"] >= SUCCESS_TARGET * counted["seeds"]
        and not line["rejected"]
        and not counted["rejected"]
        and not (line["expect"] != "solved" and line["verified"])  # a solution where none is
        and med is not None
        and med <= line["target_s"]
    )


def targets(
    data: dict[str, Any] | None, success: dict[str, Any] | None = None
) -> list[tuple[str, str, bool | None]]:
    """One row ``(target, measured, ok)`` of the README's targets table for this part: every
    scenario as :func:`_ok` asks (the table below it has the numbers); ``success`` defaults
    to ``results/field-success.json``."""
    if not data or not data["scenarios"]:
        return []
    many = _success_lines(success if success is not None else _read_success())
    lines = data["scenarios"]
    missed = [ln for ln in lines if not _ok(ln, many.get(ln["mission"]))]

    def cell(ln: dict[str, Any]) -> str:
        c = many.get(ln["mission"], ln)
        t = _time(ln)
        return f"{ln['mission']} {c['as_expected']}/{c['seeds']}" + (
            "" if t is None else f" {t:.2f} s"
        )

    cells = ", ".join(cell(ln) for ln in missed)
    return [
        (
            f"field's benchmark set ({len(lines)} scenarios): each >= 95 % of the seeds solved "
            "and verified (stepping stones: reported infeasible), whole-process median <= 1 s "
            "CPU (door puzzle 2 <= 4 s)",
            f"{len(lines) - len(missed)} of {len(lines)} met"
            + (f"; missed: {cells}" if missed else ""),
            not missed,
        )
    ]


def _s(x: float | None) -> str:
    return "–" if x is None else (f"{x:.2f} s" if x < 100 else f"{x:.0f} s")


def _fail_cell(line: dict[str, Any]) -> str:
    counts: dict[str, int] = {}
    for f in line["failures"]:
        key = f["status"] if not f.get("reason") or f["reason"] == "none" else f["reason"]
        counts[key] = counts.get(key, 0) + 1
    return ", ".join(f"{k}: {v}" for k, v in sorted(counts.items())) or "–"


def render_lines(data: dict[str, Any] | None, success: dict[str, Any] | None = None) -> list[str]:
    """The README's paragraph on the field's scenarios: stlctl beside STL-GCS and stlpy
    (``success``: the in-process run over many seeds, default ``results/field-success.json``)."""
    if not data:
        return []
    from bench_report import _meta_line

    succ = success if success is not None else _read_success()
    many = _success_lines(succ)
    meta = data["meta"]
    lines = [
        "**The field's benchmark set** (`benchmarks/bench_field.py`, missions in "
        "`benchmarks/field/`, each translated for a unicycle as its header says; whole "
        "`stlctl solve --no-plots -q` processes, every `solved` re-judged by `stlctl check "
        "--json` in another process).",
        f"**Hardware.** stlctl: whole processes measured {_meta_line(meta)}; "
        f"{meta['seeds']} seeds asked per scenario, `--time-limit {meta['time_limit']:g}`"
        + (f", at most {meta['budget']:g} s (wall) per scenario" if meta.get("budget") else "")
        + ". The machine is shared (about 6 engineers on 2 cores), so the time compared with "
        "the target is the median CPU time (user + sys) of the whole process; the wall "
        "median is shown beside it."
        + (
            f" Success over many seeds: in-process solves (`bench_field.py --in-process`, "
            f"`stlctl.pipeline.solve`, then `check_trajectory` with the controls), "
            f"{_meta_line(succ['meta'])}; {succ['meta']['seeds']} seeds asked"
            + (
                f", at most {succ['meta']['budget']:g} s (wall) per scenario"
                if succ["meta"].get("budget")
                else ""
            )
            + "."
            if succ
            else ""
        )
        + " STL-GCS and stlpy MICP: the figures published for them (issue 22), on their "
        "authors' hardware (not stated there), not re-measured here.",
        "",
        "| scenario | source | K | stlctl whole processes solved / seeds | stlctl CPU median "
        "| wall median | target | stlctl in-process solved / seeds | STL-GCS | stlpy MICP "
        "| not as expected |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for line in data["scenarios"]:
        got = f"{line['as_expected']}/{line['seeds_run']}"
        if line["expect"] != "solved":
            got += " infeasible (expected)"
        if line["seeds_run"] < line["seeds"]:
            got += f" (of {line['seeds']})"
        m = many.get(line["mission"])
        if m is None:
            inproc = "–"
        else:
            inproc = f"{m['as_expected']}/{m['seeds_run']}" + (
                f" (of {m['seeds']})" if m["seeds_run"] < m["seeds"] else ""
            )
        fails = (
            _fail_cell(line)
            if m is None
            else _fail_cell({"failures": line["failures"] + m["failures"]})
        )
        lines.append(
            f"| {line['mission']} | {line['source']} | {line['K'] or '–'} | {got} "
            f"| {_s(line.get('median_cpu_s'))} | {_s(line['median_s'])} "
            f"| <= {line['target_s']:g} s | {inproc} | {_s(line['stl_gcs_s'])} "
            f"| {_s(line['stlpy_micp_s'])} | {fails} |"
        )
    lines += [
        "",
        "stlpy's stepping stones have no continuous-time solution (the stones' union is "
        "not connected; stlpy's discrete time lets the robot jump between samples), so the "
        'right answer there is `infeasible`. STL-GCS\'s 0.39 s is for "stlcg" (issue 22 '
        "does not say which of the two). The multi-robot STLPlanning scenarios (wall-1, "
        "wall-2, rover-2) are team missions in `benchmarks/field/teams/`, not measured here.",
        "",
    ]
    return lines


def print_table(data: dict[str, Any]) -> None:
    """The table, then each failure with the planner's message, on stdout."""
    for ln in render_lines(data):
        print(ln)
    for line in data["scenarios"]:
        for f in line["failures"]:
            msg = f.get("message") or "; ".join((f.get("check") or {}).get("reasons", []))
            print(
                f"{line['mission']} seed {f['seed']}: {f['status']} ({f['reason']}) "
                f"after {f['wall_s']:.1f} s: {msg}"
            )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=100, help="seeds per scenario (100)")
    ap.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT, help="s per solve")
    ap.add_argument("--budget", type=float, default=None, help="s per scenario at most")
    ap.add_argument("--only", action="append", help="only scenarios whose stem contains this")
    ap.add_argument("--name", default=None, help="results/<name>.json (field, field-success)")
    ap.add_argument(
        "--in-process",
        action="store_true",
        help="solve in this process (success counts; results/field-success.json)",
    )
    a = ap.parse_args(argv)
    if a.seeds < 1 or a.time_limit < 0:
        ap.error("--seeds must be at least 1 and --time-limit at least 0")
    data = run(a.seeds, a.time_limit, a.budget, a.only, in_process=a.in_process)
    name = a.name or ("field-success" if a.in_process else "field")
    if a.only:  # only those scenarios: keep the others of the results file
        data = merge(read_json(name), data)
    say(f"wrote {write_json(name, data)}")
    print_table(data)
    return 0


if __name__ == "__main__":
    sys.exit(main())
