"""Part ``team``: team missions (missions/teams/) -- whole-process time and success over seeds.

- **time**: ``stlctl solve M.yaml --no-plots -q`` in a fresh process, median of ``--repeat``
  runs (seed 0), against the targets of issue 14 (2 robots <= 1.5 s, 4 <= 3 s, 8 <= 8 s on
  2 cores, K = 600 per robot);
- **success**: ``stlctl.team.solve.solve_team`` in-process over ``--seeds`` seeds, each
  result re-judged by ``check_team`` (a solved result the check rejects is a bug).

``python benchmarks/bench_team.py [--seeds N] [--repeat R] [--time-limit S] [--only NAME]``
writes ``benchmarks/results/team.json`` and prints one line per mission.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MISSIONS = ROOT / "missions" / "teams"
TARGETS = {2: 1.5, 4: 3.0, 8: 8.0}


def whole_process(path: Path, repeat: int, time_limit: float) -> tuple[float, list[int]]:
    """Median wall time of ``stlctl solve --no-plots -q`` and the exit codes."""
    times, codes = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeat):
            cmd = [sys.executable, "-m", "stlctl", "solve", str(path), "--no-plots", "-q",
                   "--time-limit", str(time_limit), "-o", str(Path(tmp) / f"run-{i}")]  # fmt: skip
            t0 = time.perf_counter()
            proc = subprocess.run(cmd, capture_output=True, check=False)
            times.append(time.perf_counter() - t0)
            codes.append(proc.returncode)
    return statistics.median(times), codes


def success(path: Path, seeds: int, time_limit: float) -> dict[str, object]:
    from stlctl.errors import Status
    from stlctl.team.check import check_team
    from stlctl.team.mission import load_any
    from stlctl.team.solve import solve_team

    team = load_any(path)
    solved, rejected, secs, fails = 0, 0, [], []
    for s in range(seeds):
        res = solve_team(team, seed=s, time_limit=time_limit)
        secs.append(res.seconds.get("total", 0.0))
        if res.status == Status.SOLVED:
            assert res.t is not None and res.states is not None
            if check_team(team, res.t, res.states, res.controls).satisfied:
                solved += 1
            else:
                rejected += 1
        else:
            fails.append({"seed": s, "reason": res.reason.value, "message": res.message[:200]})
    return {
        "seeds": seeds,
        "solved": solved,
        "rejected": rejected,
        "median_seconds": statistics.median(secs),
        "max_seconds": max(secs),
        "failures": fails,
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--time-limit", type=float, default=60.0)
    ap.add_argument("--only", default=None)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "team.json")
    a = ap.parse_args(argv)
    from stlctl.team.mission import load_any

    rows = []
    for path in sorted(MISSIONS.glob("*.yaml")):
        if a.only and a.only not in path.stem:
            continue
        team = load_any(path)
        n = len(team.robots)
        med, codes = whole_process(path, a.repeat, a.time_limit)
        ok = success(path, a.seeds, a.time_limit) if a.seeds else {}
        target = TARGETS.get(n)
        row = {"mission": path.stem, "robots": n, "K": team.K, "whole_process_median": med,
               "exit_codes": codes, "target": target, **ok}  # fmt: skip
        rows.append(row)
        verdict = "" if target is None else (" <= target" if med <= target else " > target")
        print(
            f"{path.stem:<14} {n} robots K={team.K:<4} whole process {med:6.2f} s "
            f"(target {target} s{verdict}); solved {ok.get('solved', '-')}/{a.seeds} "
            f"(rejected {ok.get('rejected', '-')}), median in-process "
            f"{ok.get('median_seconds', float('nan')):.2f} s",
            flush=True,
        )
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps({"part": "team", "missions": rows}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
