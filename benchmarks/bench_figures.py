"""Part ``figures``: what the figures and the animation cost (issue 15, points 1 and 3).

- Whole ``stlctl solve`` processes of Scenario 1, with the default figures (four PNGs, drawn
  by the drawing process forked before the solve) and with ``--no-plots``, interleaved run by
  run after one uncounted warm-up of each; wall time around the process, CPU from GNU time, and the
  ``plot`` / ``write`` seconds of ``report.json``.
- In-process: each figure built and saved as PNG by :func:`stlctl.plot.render` (after one
  warm-up render), and the same with every format (PNG, PDF, SVG).
- ``stlctl animate`` of the Scenario 1 result (a 60 s mission): GIF at 10 fps in real time.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from bench_common import (
    SCENARIO_1,
    TIME_TOOL,
    child_env,
    machine_info,
    median,
    percentile,
    say,
    stlctl_exe,
)

TARGET_WALL_S = 1.0
START, END = "<!-- figures:start -->", "<!-- figures:end -->"


def _timed(cmd: list[str], usage: Path, timeout: float = 300.0) -> tuple[int, float, float | None]:
    """(exit code, wall seconds, user + system CPU seconds) of one subprocess."""
    full = [TIME_TOOL, "-f", "%U %S", "-o", str(usage), *cmd] if shutil.which(TIME_TOOL) else cmd
    t0 = time.perf_counter()
    proc = subprocess.run(full, capture_output=True, timeout=timeout, env=child_env())
    wall = time.perf_counter() - t0
    cpu = None
    try:
        for line in reversed(usage.read_text().strip().splitlines()):
            parts = line.split()
            try:
                cpu = float(parts[0]) + float(parts[1])
                break
            except (ValueError, IndexError):
                continue
    except OSError:
        pass
    return proc.returncode, wall, cpu


def solve_runs(runs: int, mission: Path = SCENARIO_1) -> dict[str, Any]:
    """``runs`` whole processes each with and without figures, interleaved."""
    rows: dict[str, list[dict[str, Any]]] = {"figures": [], "no_plots": []}
    with tempfile.TemporaryDirectory(prefix="stlctl-bench-fig-") as tmp:
        work = Path(tmp)
        for i in range(runs + 1):  # run 0 warms up and is not counted
            for mode in ("figures", "no_plots"):
                out = work / f"{mode}-{i}"
                cmd = [str(stlctl_exe()), "solve", str(mission), "-q", "-o", str(out)]
                if mode == "no_plots":
                    cmd.append("--no-plots")
                code, wall, cpu = _timed(cmd, work / "usage")
                try:
                    rep = json.loads((out / "report.json").read_text())
                except (OSError, ValueError):
                    rep = {}
                pngs = sorted(p.name for p in out.glob("*.png")) if out.exists() else []
                if i:
                    rows[mode].append(
                        {
                            "exit": code,
                            "wall_s": round(wall, 4),
                            "cpu_s": cpu,
                            "status": rep.get("status"),
                            "seconds": rep.get("seconds", {}),
                            "pngs": pngs,
                        }
                    )
                shutil.rmtree(out, ignore_errors=True)
            if i:
                f, n = rows["figures"][-1], rows["no_plots"][-1]
                say(
                    f"figures run {i}/{runs}: with {f['wall_s']:.2f} s, without {n['wall_s']:.2f} s"
                )
    return {mode: _summary(rs) for mode, rs in rows.items()} | {"runs": rows}


def _summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    walls = [r["wall_s"] for r in rows]
    return {
        "runs": len(rows),
        "solved": sum(r["status"] == "solved" and r["exit"] == 0 for r in rows),
        "wall_median_s": median(walls),
        "wall_p90_s": percentile(walls, 90),
        "cpu_median_s": median(r["cpu_s"] for r in rows),
        "plot_median_s": median(r["seconds"].get("plot") for r in rows),
        "write_median_s": median(r["seconds"].get("write") for r in rows),
        "pngs": rows[0]["pngs"] if rows else [],
    }


def render_times(repeats: int = 3) -> dict[str, Any]:
    """Seconds per figure in-process (PNG only and all formats), medians of ``repeats``."""
    from stlctl import outputs
    from stlctl.pipeline import solve
    from stlctl.plot import FigureOptions, render

    result = solve(SCENARIO_1)
    out: dict[str, Any] = {}
    with tempfile.TemporaryDirectory(prefix="stlctl-bench-render-") as tmp:
        folder = Path(tmp)
        t0 = time.perf_counter()
        from stlctl.plot.painter import _warm_up

        _warm_up()
        out["import_and_warm_up_s"] = round(time.perf_counter() - t0, 4)
        for label, opts in (
            ("png", FigureOptions()),
            ("png_pdf_svg", FigureOptions(formats=("png", "pdf", "svg"))),
        ):
            per: dict[str, float | None] = {}
            for stem in outputs.figure_stems(result):
                job = outputs.figure_job(result, stem)
                render(job, folder, opts)  # warm-up
                ts = []
                for _ in range(repeats):
                    t = time.perf_counter()
                    render(job, folder, opts)
                    ts.append(time.perf_counter() - t)
                per[stem] = median(ts)
            out[label] = per
    return out


def animate_runs(repeats: int = 2) -> dict[str, Any]:
    """Whole ``stlctl animate`` processes on a Scenario 1 result (60 s mission, GIF)."""
    with tempfile.TemporaryDirectory(prefix="stlctl-bench-anim-") as tmp:
        work = Path(tmp)
        folder = work / "s1"
        subprocess.run(
            [str(stlctl_exe()), "solve", str(SCENARIO_1), "-q", "--no-plots", "-o", str(folder)],
            check=True,
            capture_output=True,
            env=child_env(),
        )
        rows = []
        for _ in range(repeats):
            gif = work / "a.gif"
            code, wall, cpu = _timed(
                [str(stlctl_exe()), "animate", str(folder), "-o", str(gif), "-q"], work / "usage"
            )
            rows.append(
                {
                    "exit": code,
                    "wall_s": round(wall, 3),
                    "cpu_s": cpu,
                    "bytes": gif.stat().st_size if gif.exists() else None,
                }
            )
    return {
        "mission_seconds": 60.0,
        "fps": 10,
        "frames": 601,
        "wall_median_s": median(r["wall_s"] for r in rows),
        "cpu_median_s": median(r["cpu_s"] for r in rows),
        "gif_mb": (rows[0]["bytes"] or 0) / 1e6,
        "runs": rows,
    }


def run(runs: int = 10) -> dict[str, Any]:
    """The whole part: ``runs`` solve pairs, the in-process renders, the animation."""
    say(f"figures: {runs} whole solves with and without figures")
    solves = solve_runs(runs)
    say("figures: in-process render times")
    renders = render_times()
    say("figures: stlctl animate of Scenario 1")
    anim = animate_runs()
    return {
        "meta": machine_info(part="figures", runs=runs),
        "solve": solves,
        "render": renders,
        "animate": anim,
    }


def _s(x: float | None, nd: int = 2) -> str:
    return "-" if x is None else f"{x:.{nd}f}"


def targets(data: dict[str, Any] | None) -> list[tuple[str, str, bool | None]]:
    """(target, measured, pass?) of issue 15 point 1."""
    if not data:
        return []
    f, n = data["solve"]["figures"], data["solve"]["no_plots"]
    w = f["wall_median_s"]
    return [
        (
            f"Scenario 1: whole `stlctl solve` with its figures ≤ {TARGET_WALL_S:g} s median",
            f"{_s(w)} s median ({f['runs']} runs; {_s(f['cpu_median_s'])} s CPU), "
            f"--no-plots {_s(n['wall_median_s'])} s",
            None if w is None else w <= TARGET_WALL_S,
        )
    ]


def render(data: dict[str, Any] | None) -> str:
    """The markdown between the figures markers of benchmarks/README.md."""
    if not data:
        return "(`benchmarks/run.py --only figures` fills this part.)\n"
    meta = data["meta"]
    f, n = data["solve"]["figures"], data["solve"]["no_plots"]
    load = meta.get("load_average", [None])[0]
    lines = [
        f"Measured {meta['date']} on {meta['cpu_count']} cores ({meta['cpu_model']}), "
        f"load average {load} at the end; commit {meta['git']['commit'][:10]}.",
        "",
        "| `stlctl solve paper-scenario-1.yaml -q` | runs | solved | wall median (s) | "
        "wall p90 (s) | CPU median (s) | `plot` (s) | `write` (s) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for label, s in ((f"with figures ({', '.join(f['pngs'])})", f), ("`--no-plots`", n)):
        lines.append(
            f"| {label} | {s['runs']} | {s['solved']} | {_s(s['wall_median_s'])} | "
            f"{_s(s['wall_p90_s'])} | {_s(s['cpu_median_s'])} | {_s(s['plot_median_s'], 3)} | "
            f"{_s(s['write_median_s'], 3)} |"
        )
    r = data["render"]
    extra = (f["cpu_median_s"] or 0.0) - (n["cpu_median_s"] or 0.0)
    lines += [
        "",
        f"The figures add {extra:.2f} s of CPU (matplotlib's import in the drawing process, "
        "forked from the CLI process before the solve, and the drawing, split over two "
        "processes). Wall times depend on the machine's load "
        f"(load average {load} here): with other jobs on both cores the processes share them, "
        "and the wall time follows the total CPU rather than the critical path.",
        "",
        "`plot` and `write` are `report.json` seconds: `write` serialises the JSON/YAML files, "
        "`plot` is the wait for the figures beyond it (they are drawn by a process started "
        "before the solve, so most of matplotlib's import and the drawing overlap the solve).",
        "",
        f"In-process, per figure (matplotlib import and warm-up "
        f"{_s(r['import_and_warm_up_s'], 3)} s once):",
        "",
        "| figure | PNG (s) | PNG + PDF + SVG (s) |",
        "|---|---|---|",
    ]
    for stem, t in r["png"].items():
        lines.append(f"| {stem} | {_s(t, 3)} | {_s(r['png_pdf_svg'].get(stem), 3)} |")
    a = data["animate"]
    lines += [
        "",
        f"`stlctl animate` of the Scenario 1 result ({a['mission_seconds']:g} s mission, "
        f"{a['frames']} frames at {a['fps']} fps, 640 px GIF): {_s(a['wall_median_s'])} s wall, "
        f"{_s(a['cpu_median_s'])} s CPU, {a['gif_mb']:.1f} MB.",
        "",
    ]
    return "\n".join(lines)


if __name__ == "__main__":  # pragma: no cover - run by benchmarks/run.py
    sys.exit("run: .venv/bin/python benchmarks/run.py --only figures")
