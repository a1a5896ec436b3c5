"""Part ``teamscale`` (issue 23): teams of 8, 16 and 32 robots on the mastl-gcbf missions
(``missions/teams/mastl-*.yaml``, written by ``benchmarks/make_mastl.py``), beside the
published MILP baseline of Eappen et al.

Per mission and seed: ``stlctl solve M --no-plots -q --seed s`` in a fresh process (wall
time), and every ``solved`` result re-judged by ``stlctl check`` in another process.  Prints
robots versus whole-process median time (and seconds per robot) for Cover and Sequence, and
the published rows: STLPY (multi-agent MILP, stlpy with Gurobi) in Table 1 of Eappen et al.,
"Scaling Safe Multi-Agent Control for Signal Temporal Logic Specifications", CoRL 2024
(arXiv 2501.05639v1), DubinsCar, 4 m area; their planning time (s) and success rate (%).
Their hardware is not stated in the text this benchmark could read; the rows are theirs, not
re-run here.

``python benchmarks/bench_teamscale.py [--seeds N] [--sizes 8 16 32] [--time-limit S]``
writes ``benchmarks/results/teamscale.json``; :func:`run` is the entry of ``benchmarks/run.py``.
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_common import ROOT, child_env, machine_info, median, say, write_json

MISSIONS = ROOT / "missions" / "teams"
FAMILIES = ("cover", "sequence")
SIZES = (8, 16, 32)
TARGETS = {8: 2.0, 16: 5.0, 32: 10.0}
DEFAULT_TIME_LIMIT = 60.0

PUBLISHED: dict[str, dict[int, tuple[float, float]]] = {
    # spec -> robots -> (STLPY planning time s, STLPY success %), Table 1 of arXiv 2501.05639v1
    "cover": {8: (10.40, 95.00), 16: (20.14, 76.25), 32: (40.19, 53.75)},
    "sequence": {8: (3.46, 97.50), 16: (6.96, 85.00), 32: (13.62, 59.38)},
    "loop": {8: (26.16, 80.00), 16: (52.79, 66.25), 32: (111.62, 38.75)},
    "branch": {8: (22.48, 85.00), 16: (43.80, 52.50), 32: (87.92, 18.12)},
}
PUBLISHED_SOURCE = (
    "Eappen et al., CoRL 2024 (arXiv 2501.05639v1), Table 1, STLPY (multi-agent MILP), "
    "DubinsCar; hardware not stated in the text read here"
)


def _children_cpu() -> float:
    """User + system seconds of this process's finished children so far."""
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def one_run(path: Path, seed: int, time_limit: float) -> dict[str, Any]:
    """A whole ``stlctl solve`` process, then ``stlctl check`` of its trajectory in another."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        cmd = [sys.executable, "-m", "stlctl", "solve", str(path), "--no-plots", "-q",
               "--seed", str(seed), "-o", str(out),
               "--set", f"planner.time_limit={time_limit:g}"]  # fmt: skip
        c0 = _children_cpu()
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True, check=False, env=child_env())
        secs = time.perf_counter() - t0
        cpu = _children_cpu() - c0
        row: dict[str, Any] = {"seed": seed, "seconds": round(secs, 3), "exit": proc.returncode}
        row["cpu_seconds"] = round(cpu, 3)  # user + sys of the solve process: on a loaded
        # machine the wall time is several times this
        row["solved"] = proc.returncode == 0
        if not row["solved"]:
            row["message"] = (proc.stdout + proc.stderr).strip()[-300:]
            return row
        chk = subprocess.run(
            [sys.executable, "-m", "stlctl", "check", str(out / "trajectory.json")],
            capture_output=True, text=True, check=False, env=child_env(),
        )  # fmt: skip
        row["accepted"] = chk.returncode == 0 and "satisfied" in chk.stdout
        return row


def measure(family: str, n: int, seeds: int, time_limit: float) -> dict[str, Any] | None:
    """Seeds ``0..seeds-1`` of ``mastl-<family>-<n>``; ``None`` when there is no such file."""
    path = MISSIONS / f"mastl-{family}-{n}.yaml"
    if not path.is_file():
        return None
    rows = [one_run(path, s, time_limit) for s in range(seeds)]
    ok = [r for r in rows if r["solved"] and r.get("accepted")]
    med = median(r["seconds"] for r in rows)
    out = {
        "mission": path.stem,
        "robots": n,
        "seeds": seeds,
        "solved_and_accepted": len(ok),
        "rejected": sum(1 for r in rows if r["solved"] and not r.get("accepted")),
        "median_seconds": med,
        "median_seconds_solved": median(r["seconds"] for r in ok),
        "median_cpu_seconds": median(r["cpu_seconds"] for r in rows),
        "seconds_per_robot": None if med is None else round(med / n, 3),
        "target_seconds": TARGETS.get(n),
        "time_limit": time_limit,
        "rows": rows,
    }
    say(
        f"teamscale {path.stem}: {len(ok)}/{seeds} solved and accepted, whole-process median "
        f"{med:.2f} s ({out['seconds_per_robot']:.3f} s per robot; target {TARGETS.get(n)} s), "
        f"CPU user+sys median {out['median_cpu_seconds']:.2f} s"
    )
    return out


def run(
    seeds: int = 3,
    sizes: Sequence[int] = SIZES,
    families: Sequence[str] = FAMILIES,
    time_limit: float = DEFAULT_TIME_LIMIT,
) -> dict[str, Any]:
    """Measure every (family, size) and return the results mapping (JSON-ready)."""
    results = []
    for fam in families:
        for n in sizes:
            got = measure(fam, n, seeds, time_limit)
            if got is not None:
                results.append({"family": fam, **got})
    return {
        "meta": machine_info(part="teamscale", seeds=seeds, time_limit=time_limit),
        "results": results,
        "published": {"source": PUBLISHED_SOURCE, "stlpy": PUBLISHED},
    }


def render_lines(data: dict[str, Any] | None) -> list[str]:
    """The robots-versus-time table beside the published MILP rows (markdown lines)."""
    if not data or not data.get("results"):
        return []
    lines = [
        "",
        "| spec | robots | stlctl solved+checked | stlctl median s (whole process) | s/robot "
        "| CPU user+sys s | target s | STLPY MILP s | STLPY success |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in data["results"]:
        pub = PUBLISHED.get(r["family"], {}).get(r["robots"])
        med = r["median_seconds"]
        cpu = r.get("median_cpu_seconds")
        lines.append(
            f"| {r['family']} | {r['robots']} | {r['solved_and_accepted']}/{r['seeds']} | "
            f"{'-' if med is None else f'{med:.2f}'} | "
            f"{'-' if r['seconds_per_robot'] is None else r['seconds_per_robot']} | "
            f"{'-' if cpu is None else f'{cpu:.2f}'} | {r['target_seconds']} | "
            f"{'-' if pub is None else pub[0]} | "
            f"{'-' if pub is None else f'{pub[1]:g} %'} |"
        )
    lines.append("")
    lines.append(
        f"stlctl: `--time-limit {data['meta'].get('time_limit')}` s per solve, "
        f"{data['meta'].get('seeds')} seeds, {data['meta'].get('cpu_count')} cores (load "
        f"average {data['meta'].get('load_average')}); "
        f"MILP rows: {PUBLISHED_SOURCE}."
    )
    return lines


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--seeds", type=int, default=3, help="seeds per mission (3)")
    p.add_argument("--sizes", type=int, nargs="+", default=list(SIZES), help="robots (8 16 32)")
    p.add_argument("--families", nargs="+", default=list(FAMILIES), help="cover sequence")
    p.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT, help="s per solve")
    a = p.parse_args(argv)
    if a.seeds < 1:
        p.error("--seeds must be at least 1")
    data = run(a.seeds, a.sizes, a.families, a.time_limit)
    print("\n".join(render_lines(data)))
    say(f"wrote {write_json('teamscale', data)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
