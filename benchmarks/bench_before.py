"""Part ``before``: this checkout against an earlier version, whole processes interleaved.

Every mission file that the earlier version has in its own ``missions/`` (what it solved
then) and this checkout has too is solved by both, ``stlctl solve MISSION --no-plots -q
--seed s`` for s = 1..``seeds`` after one warm-up round, the two run by run in turn, so that
a busier moment of the machine costs both alike.  Each uses its own ``.venv`` and its own
``PYTHONPYCACHEPREFIX``.  Recorded per mission and version: median wall and CPU time, how
many solved, median path length, the IPOPT iterations per seed.  The ratio (now / before) is
of the CPU medians (user + system): on a machine other work shares, wall time measures the
neighbours too.  ``--mission NAME`` (repeatable) measures only those missions; ``--dir
benchmarks/field`` takes the missions of that folder instead of ``missions/`` (the field's
scenarios: ``--seeds 5 --dir benchmarks/field --name startup-field`` measured issue 22's
start-up work, ``results/startup-field.json``).  The results
are written after every round (``meta.rounds`` says how many of the planned ones are done),
so a run stopped early keeps its complete rounds.

Each seed's plan may differ between the versions (their planners draw differently), so a
seed's solve may take another number of IPOPT iterations: a few seeds make a noisy median
(against d9716ca, mixed-shapes' direct way now takes 19 iterations on every seed, 17-33
before; 31 while the direct way ended on the targets' edges);
the default 20 seeds average that out.

The earlier version is ``--checkout PATH`` (a checkout with a ``.venv`` holding its
``stlctl``), or ``--ref REF`` (default: ``aa0c940``, version 1): a ``git worktree`` of that
commit under ``benchmarks/.before/REF`` with its own ``.venv``, made on first use.

    .venv/bin/python benchmarks/bench_before.py            # version 1 vs now
    .venv/bin/python benchmarks/bench_before.py --ref v1.2 --seeds 10
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_common import PYCACHE, ROOT, TIME_TOOL, machine_info, median, say, write_json
from bench_whole import read_usage

DEFAULT_REF = "aa0c940"  # version 1: the paper's pipeline, before version 2's work
REDESIGN_REF = "d9716ca"  # the last commit before issue 21's redesign (one core, two seams)
RATIO_TARGET = 1.05  # now / before, whole-process CPU median: issue 21, "not slower than 5 %"


def _venv_stlctl(tree: Path) -> Path:
    return tree / ".venv" / "bin" / "stlctl"


def prepare(ref: str) -> Path:
    """A worktree of ``ref`` with its own ``.venv`` (made once, under benchmarks/.before)."""
    tree = ROOT / "benchmarks" / ".before" / ref
    if not tree.exists():
        tree.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(tree), ref],
                       check=True)  # fmt: skip
    if not _venv_stlctl(tree).exists():
        say(f"installing {ref} into {tree}/.venv (about a minute)")
        subprocess.run([sys.executable, "-m", "venv", str(tree / ".venv")], check=True)
        pip = tree / ".venv" / "bin" / "pip"
        # click too: commits before 2cd556a import it, and Typer 0.2x no longer installs it
        subprocess.run([str(pip), "install", "-q", "-e", str(tree), "click"], check=True)
    return tree


def missions_of(before: Path, only: list[str] | None = None, folder: str = "missions") -> list[str]:
    """File names of ``FOLDER/*.yaml`` in both checkouts (only the stems in ``only``, when
    given; a name that is not in both is an error)."""
    old = {p.name for p in (before / folder).glob("*.yaml")}
    both = sorted(n for n in old if (ROOT / folder / n).exists())
    if not only:
        return both
    names = [Path(m).name if m.endswith(".yaml") else f"{Path(m).name}.yaml" for m in only]
    missing = [n for n in names if n not in both]
    if missing:
        raise ValueError(f"not a mission of both checkouts: {', '.join(missing)}")
    return names


def run_one(tree: Path, mission: Path, seed: int, cache: str) -> dict[str, Any]:
    """One whole ``stlctl solve`` of ``tree``: wall and CPU seconds, status, length, its."""
    env = dict(os.environ, PYTHONPYCACHEPREFIX=str(PYCACHE) + "-" + cache)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    with tempfile.TemporaryDirectory() as tmp:
        out, usage = Path(tmp) / "o", Path(tmp) / "usage"
        args = [str(_venv_stlctl(tree)), "solve", str(mission), "--no-plots", "-q", "-o",
                str(out), "--seed", str(seed)]  # fmt: skip
        if shutil.which(TIME_TOOL) is not None:
            args = [TIME_TOOL, "-f", "%M %U %S", "-o", str(usage), *args]
        t0 = time.perf_counter()
        proc = subprocess.run(args, capture_output=True, text=True, cwd=tree, env=env)
        wall = time.perf_counter() - t0
        _, cpu = read_usage(usage)
        rep = (
            json.loads((out / "report.json").read_text()) if (out / "report.json").exists() else {}
        )
    return {
        "wall_s": wall,
        "cpu_s": cpu,
        "exit": proc.returncode,
        "status": rep.get("status"),
        "path_length": rep.get("path_length"),
        "iterations": (rep.get("optimiser") or {}).get("iterations"),
    }


def _med(xs: list[float | None]) -> float | None:
    m = median(x for x in xs if x is not None)
    return None if m is None else round(m, 3)


def run(
    before: Path,
    ref: str,
    seeds: int,
    only: list[str] | None = None,
    after_round: Callable[[dict[str, Any]], None] | None = None,
    folder: str = "missions",
) -> dict[str, Any]:
    """The interleaved runs and their summary (see the module docstring); ``after_round``
    is handed the summary of the rounds done so far after every round (the results of a run
    stopped early are those of its complete rounds)."""
    names = missions_of(before, only, folder)
    trees = {"before": before, "now": ROOT}
    runs: dict[str, dict[str, list[dict[str, Any]]]] = {n: {t: [] for t in trees} for n in names}
    data: dict[str, Any] = {}
    loads: list[float] = []  # the 1-minute load average at the end of each round
    for rep in range(seeds + 1):  # round 0 warms the caches and is not kept
        for name in names:
            for label, tree in trees.items():
                mission = tree / folder / name if label == "before" else ROOT / folder / name
                r = run_one(tree, mission, rep, label)
                if rep:
                    runs[name][label].append(r)
        if rep:
            loads.append(round(os.getloadavg()[0], 2))
            say(f"before: round {rep}/{seeds} (load average {loads[-1]})")
            data = summary(runs, before, ref, rep, seeds, folder)
            data["meta"]["load_per_round"] = loads
            if after_round is not None:
                after_round(data)
    return data


def summary(
    runs: dict[str, dict[str, list[dict[str, Any]]]], before: Path, ref: str, done: int,
    seeds: int, folder: str = "missions",
) -> dict[str, Any]:  # fmt: skip
    """Medians, success counts and ratios of the ``done`` rounds run so far (of ``seeds``)."""
    table: dict[str, Any] = {}
    for name, by in runs.items():
        row: dict[str, Any] = {}
        for label, rs in by.items():
            row[label] = {
                "wall_median_s": _med([r["wall_s"] for r in rs]),
                "cpu_median_s": _med([r["cpu_s"] for r in rs]),
                "solved": sum(r["status"] == "solved" for r in rs),
                "runs": len(rs),
                "path_length_median_m": _med([r["path_length"] for r in rs]),
                "iterations": [r["iterations"] for r in rs],
                "cpu_s": [r["cpu_s"] for r in rs],
            }
        b, n = row["before"]["cpu_median_s"], row["now"]["cpu_median_s"]
        row["ratio"] = round(n / b, 3) if b and n else None
        bw, nw = row["before"]["wall_median_s"], row["now"]["wall_median_s"]
        row["wall_ratio"] = round(nw / bw, 3) if bw and nw else None
        table[name.removesuffix(".yaml")] = row
    meta = machine_info(part="before")
    meta["before"] = {"ref": ref, "checkout": str(before), "commit": _commit(before)}
    meta["rounds"] = {"done": done, "planned": seeds}
    meta["missions_dir"] = folder
    return {
        "meta": meta,
        "method": (
            f"whole `stlctl solve MISSION --no-plots -q --seed s` processes, s = 1..{done} "
            "after one warm-up round, the two checkouts interleaved run by run, each with its "
            "own .venv and PYTHONPYCACHEPREFIX; the earlier version solves its own copy of "
            "each mission file; ratio = now / before of the CPU (user + system) medians, "
            "wall_ratio the same of the wall medians"
        ),
        "missions": table,
    }


def _commit(tree: Path) -> str | None:
    try:
        out = subprocess.run(["git", "-C", str(tree), "rev-parse", "HEAD"], capture_output=True,
                             text=True, check=True)  # fmt: skip
    except (OSError, subprocess.CalledProcessError):
        return None
    return out.stdout.strip()


def result_name(ref: str) -> str:
    """``before`` for :data:`DEFAULT_REF`, ``before-REF`` for any other earlier commit."""
    return "before" if ref == DEFAULT_REF else f"before-{ref}"


def targets(data: dict[str, Any] | None) -> list[tuple[str, str, bool | None]]:
    """One README target row: every mission within :data:`RATIO_TARGET` of the earlier
    version's CPU time, and as often solved."""
    if not data or not data.get("missions"):
        return []
    rows = data["missions"]
    ref = (data.get("meta") or {}).get("before", {}).get("ref", "?")
    worst = max(rows, key=lambda k: rows[k]["ratio"] or 0.0)
    parts = ", ".join(
        f"{k.replace('paper-scenario-', 'S')} {v['before']['cpu_median_s']:.2f}→"
        f"{v['now']['cpu_median_s']:.2f} s"
        for k, v in rows.items()
    )
    ok = all(
        (v["ratio"] or 9.0) <= RATIO_TARGET and v["now"]["solved"] >= v["before"]["solved"]
        for v in rows.values()
    )
    return [
        (
            f"every mission {ref} solves: whole `solve` CPU time at most "
            f"{100 * (RATIO_TARGET - 1):.0f} % above {ref}'s, as many solved",
            f"{parts} (worst ratio {rows[worst]['ratio']:.2f}, {worst})",
            ok,
        )
    ]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="benchmarks/bench_before.py", description=__doc__.split("\n")[0]
    )
    p.add_argument("--ref", default=DEFAULT_REF, help=f"earlier commit (default {DEFAULT_REF})")
    p.add_argument("--checkout", type=Path, help="an existing checkout of it, with its .venv")
    p.add_argument("--seeds", type=int, default=20, help="seeds per mission (20)")
    p.add_argument(
        "--mission",
        action="append",
        metavar="NAME",
        help="only this mission (its stem, e.g. office-map; repeatable; default: all)",
    )
    p.add_argument("--dir", default="missions", help="the missions' folder (default missions)")
    p.add_argument("--name", help="result file name (default before or before-REF)")
    a = p.parse_args(argv)
    if a.seeds < 1:
        p.error("--seeds must be at least 1")
    before = a.checkout.resolve() if a.checkout else prepare(a.ref)
    if not _venv_stlctl(before).exists():
        p.error(f"{before} has no .venv/bin/stlctl")
    try:
        missions_of(before, a.mission, a.dir)
    except ValueError as exc:
        p.error(str(exc))
    name = a.name or result_name(a.ref)
    data = run(before, a.ref, a.seeds, a.mission, lambda d: write_json(name, d), a.dir)
    say(f"wrote {write_json(name, data)}")
    for row in targets(data):
        say(" | ".join(str(x) for x in row))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
