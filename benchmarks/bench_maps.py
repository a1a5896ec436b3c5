"""Occupancy-grid maps at scale (issue 15, point 7): a 50 m x 50 m floor at 0.05 m per cell.

The map (1000 x 1000 cells) is drawn in memory: outer walls, an 8 x 8 grid of rooms 6.25 m
wide joined by 1.2 m doors in the middle of every wall, and four cabinets in the corners of
every room (256 free-standing polygons besides the wall network).  Measured:

- ``grid``: :func:`stlctl.maps.grid_polygons` on the in-memory grid (best of ``--repeats``);
- ``load``: :func:`stlctl.mission.load_mission_file` of a mission naming the map written as
  PGM + YAML (reading the image included), best of ``--repeats``;
- ``solve``: whole-process ``stlctl solve --no-plots -q`` of a 5-sub-task mission on the map
  (4 visits in a chain of rooms and one room to avoid), each checked by ``stlctl check``,
  ``--seeds`` runs (median and p90 wall time, median CPU time: the steadier number on a
  loaded machine);
- with ``--profile``: one in-process solve under cProfile, the stages' cumulative seconds.

Run: ``.venv/bin/python benchmarks/bench_maps.py [--seeds 5] [--repeats 3] [--profile]``;
writes ``benchmarks/results/maps.json``.  Not part of ``run.py``'s aggregate yet.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
from bench_common import machine_info, median, percentile, say, write_json
from bench_whole import run_one

SIZE, RES = 50.0, 0.05
ROOMS, ROOM = 8, 50.0 / 8
WALL, DOOR = 0.15, 1.2


def draw_floor() -> np.ndarray:
    """The obstacle grid (row 0 on top), ``True`` = occupied."""
    n = round(SIZE / RES)
    occ = np.zeros((n, n), dtype=bool)

    def fill(x0: float, y0: float, x1: float, y1: float) -> None:
        occ[
            round((SIZE - y1) / RES) : round((SIZE - y0) / RES), round(x0 / RES) : round(x1 / RES)
        ] = True

    for w in (
        (0, 0, SIZE, 0.2),
        (0, SIZE - 0.2, SIZE, SIZE),
        (0, 0, 0.2, SIZE),
        (SIZE - 0.2, 0, SIZE, SIZE),
    ):
        fill(*w)
    for k in range(1, ROOMS):
        c = k * ROOM
        for j in range(ROOMS):  # a wall segment per room, a door in its middle
            lo, hi = j * ROOM, (j + 1) * ROOM
            mid = (lo + hi) / 2
            fill(c - WALL / 2, lo, c + WALL / 2, mid - DOOR / 2)
            fill(c - WALL / 2, mid + DOOR / 2, c + WALL / 2, hi)
            fill(lo, c - WALL / 2, mid - DOOR / 2, c + WALL / 2)
            fill(mid + DOOR / 2, c - WALL / 2, hi, c + WALL / 2)
    for i in range(ROOMS):
        for j in range(ROOMS):
            x, y = i * ROOM, j * ROOM
            for cx, cy in (
                (0.8, 0.8),
                (ROOM - 1.6, 0.8),
                (0.8, ROOM - 1.6),
                (ROOM - 1.6, ROOM - 1.6),
            ):
                fill(x + cx, y + cy, x + cx + 0.8, y + cy + 0.8)
    return occ


def room_box(i: int, j: int, half: float = 0.5) -> str:
    cx, cy = (i + 0.5) * ROOM, (j + 0.5) * ROOM
    return f"{{box: [{cx - half:.3f}, {cy - half:.3f}, {cx + half:.3f}, {cy + half:.3f}]}}"


def write_case(folder: Path, occ: np.ndarray) -> Path:
    """The map (PGM + YAML) and a 5-sub-task mission on it; returns the mission's path."""
    from PIL import Image

    Image.fromarray(np.where(occ, 0, 254).astype(np.uint8)).save(folder / "floor.pgm")
    (folder / "floor.yaml").write_text(
        "image: floor.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n"
    )
    start = ((0.5 * ROOM), (0.5 * ROOM))
    mission = folder / "big-floor.yaml"
    mission.write_text(
        "# bench_maps: 50 m x 50 m floor, 8 x 8 rooms\n"
        "workspace: {box: [0, 0, 50, 50]}\ntau: 0.1\n"
        f"robot: {{start: [{start[0]:.3f}, {start[1]:.3f}, 0.0], v: [-2, 2], radius: 0.2}}\n"
        "obstacles: [{occupancy: floor.yaml}]\n"
        f"regions:\n  a: {room_box(1, 0)}\n  b: {room_box(2, 1)}\n  c: {room_box(3, 1)}\n"
        f"  d: {room_box(3, 2)}\n  e: {room_box(0, 1)}\n"
        "spec: F[0,25] a & F[25,50] b & F[50,75] c & F[75,100] d & G[0,100] !e\n"
        "planner: {time_limit: 60}\n"
    )
    return mission


def best(fn: Any, repeats: int) -> tuple[float, Any]:
    out, t_best = None, float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        t_best = min(t_best, time.perf_counter() - t0)
    return t_best, out


def profile_solve(mission: Path) -> dict[str, float]:
    """Cumulative seconds of the pipeline's stage functions in one in-process solve."""
    from stlctl.pipeline import solve

    prof = cProfile.Profile()
    prof.enable()
    res = solve(mission)
    prof.disable()
    stats = pstats.Stats(prof)
    out: dict[str, float] = {"status": res.status.value}  # type: ignore[dict-item]
    for (file, _line, func), row in stats.stats.items():  # type: ignore[attr-defined]
        key = f"{Path(file).name}:{func}"
        if "stlctl" in file and row[3] > 0.05:
            out[key] = round(max(out.get(key, 0.0), row[3]), 3)
    say("profile (cumulative s, stlctl functions over 0.05 s):")
    for k, v in sorted(out.items(), key=lambda kv: -kv[1] if isinstance(kv[1], float) else 0)[:25]:
        say(f"  {v!s:>8}  {k}")
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=5, help="whole-process solves (5)")
    ap.add_argument("--repeats", type=int, default=3, help="repeats of the load timings (3)")
    ap.add_argument("--profile", action="store_true", help="profile one in-process solve")
    args = ap.parse_args(argv)

    from stlctl.maps import grid_polygons
    from stlctl.mission import load_mission_file

    occ = draw_floor()
    t_grid, polys = best(lambda: grid_polygons(occ, RES), args.repeats)
    say(f"grid {occ.shape[0]} x {occ.shape[1]} cells -> {len(polys)} polygons in {t_grid:.3f} s")
    result: dict[str, Any] = {"cells": int(occ.size), "polygons": len(polys), "grid_s": t_grid}
    with tempfile.TemporaryDirectory(prefix="stlctl-bench-maps-") as tmp:
        work = Path(tmp)
        mission = write_case(work, occ)
        t_load, m = best(lambda: load_mission_file(mission), args.repeats)
        say(f"load_mission_file with the map: {t_load:.3f} s, {len(m.obstacles)} obstacles")
        result.update(load_s=t_load, obstacles=len(m.obstacles))
        run_one(mission, 0, work)  # warm-up (byte code, page cache), not counted
        rows = [run_one(mission, seed, work) for seed in range(args.seeds)]
        walls = [r["wall_s"] for r in rows]
        cpus = [r["cpu_s"] for r in rows if r.get("cpu_s") is not None]
        ok = sum(1 for r in rows if r.get("check_exit") == 0 and r.get("check_satisfied"))
        cpu = median(cpus) if cpus else None
        say(
            f"solve (whole process, {args.seeds} seeds): median {median(walls):.2f} s, "
            f"p90 {percentile(walls, 90):.2f} s, CPU median "
            f"{'n/a' if cpu is None else f'{cpu:.2f} s'}, {ok}/{len(rows)} verified"
        )
        result.update(
            solve_runs=rows, solve_median_s=median(walls), solve_cpu_median_s=cpu, verified=ok
        )
        if args.profile:
            result["profile"] = profile_solve(mission)
    path = write_json("maps", {"meta": machine_info(part="maps"), **result})
    say(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
