"""A recorded run in a ROS 2 bag (issue 24): ``stlctl check`` of 10 minutes of odometry at
50 Hz (30,000 ``nav_msgs/Odometry`` messages, MCAP, uneven stamps, epoch time) against the
paper's Scenario 1, whole process (reading the bag, resampling, judging), target <= 3 s.

The run is what a robot's recorder would store of the mission carried out: Scenario 1 is
solved (``stlctl solve``), its trajectory recorded at about 50 Hz (each step off by up to a
quarter of it, 1 mm noise on the position, 0.1 mrad on the heading) and the robot then parked
at its last pose until the recording stops at 10 minutes.  It is written with ``rosbags``
itself.  The run satisfies the mission, and every timed ``check`` must say so (exit 0): a
benchmark of a run judged violated would time a different path (and hide a wrong verdict).

Run: ``.venv/bin/python benchmarks/bench_ros.py [--runs 5]``; writes
``benchmarks/results/ros.json``.  Part ``ros`` of ``run.py``.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
from bench_common import ROOT, child_env, machine_info, median, say, write_json

MESSAGES = 30_000
RATE = 50.0
CHECK_S = 3.0
EPOCH_NS = 1_767_225_600 * 10**9


def solved_run(tmp: Path, mission: Path) -> tuple[np.ndarray, np.ndarray]:
    """``(t, states (N, 3))`` of ``mission`` solved by ``stlctl solve`` in ``tmp``."""
    import json

    out = tmp / "solved"
    cmd = [str(Path(sys.executable).with_name("stlctl")), "solve", str(mission)]
    cmd += ["-o", str(out), "--no-plots", "-q"]
    proc = subprocess.run(cmd, capture_output=True, text=True, env=child_env())
    if proc.returncode != 0:
        raise SystemExit(f"bench ros: {mission.name} not solved: {proc.stderr.strip()[-500:]}")
    d = json.loads((out / "trajectory.json").read_text())
    return np.asarray(d["t"], dtype=float), np.asarray(d["states"], dtype=float)


def recording(
    t: np.ndarray, states: np.ndarray, n: int = MESSAGES, seed: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """``n`` poses about ``1 / RATE`` s apart (uneven): the trajectory ``(t, states)``
    interpolated (the heading unwrapped), then its last pose held; with sensor noise."""
    rng = np.random.default_rng(seed)
    ts = np.concatenate([[0.0], np.cumsum((1 + 0.25 * rng.uniform(-1, 1, n - 1)) / RATE)])
    th = np.unwrap(states[:, 2])
    x, y = np.interp(ts, t, states[:, 0]), np.interp(ts, t, states[:, 1])
    pose = np.column_stack([x, y, np.interp(ts, t, th)])
    pose[:, :2] += rng.normal(0, 1e-3, (n, 2))
    pose[:, 2] += rng.normal(0, 1e-4, n)
    return ts, pose


def write_run(path: Path, t: np.ndarray, states: np.ndarray) -> Path:
    """The poses ``(t, states)`` as ``nav_msgs/Odometry`` on ``/odom``, one MCAP file."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    from stlctl.ros.build import Messages, typestore

    store = typestore()
    msg = Messages(store)
    folder = path.with_suffix("")
    with Writer(folder, version=8, storage_plugin=StoragePlugin.MCAP) as writer:
        conn = writer.add_connection("/odom", "nav_msgs/msg/Odometry", typestore=store)
        for tk, (xk, yk, hk) in zip(t.tolist(), states.tolist(), strict=True):
            ns = EPOCH_NS + round(tk * 1e9)
            m = msg.make(
                "nav_msgs/msg/Odometry",
                header=msg.header(ns, "odom"),
                child_frame_id="base_link",
                pose=msg.make("geometry_msgs/msg/PoseWithCovariance", pose=msg.pose(xk, yk, hk)),
            )
            writer.write(conn, ns, store.serialize_cdr(m, "nav_msgs/msg/Odometry"))
    (folder / f"{folder.name}.mcap").rename(path)
    shutil.rmtree(folder)  # metadata.yaml: a single .mcap file, as `ros2 bag record` can leave
    return path


def run(runs: int) -> dict[str, Any]:
    """``runs`` whole ``stlctl check run.mcap --mission S1 --topic /odom --json`` processes."""
    mission = ROOT / "missions" / "paper-scenario-1.yaml"
    rows: list[dict[str, Any]] = []
    with tempfile.TemporaryDirectory(prefix="stlctl-bench-ros-") as tmp:
        ts, poses = recording(*solved_run(Path(tmp), mission))
        bag = write_run(Path(tmp) / "run.mcap", ts, poses)
        size = bag.stat().st_size
        cmd = [str(Path(sys.executable).with_name("stlctl")), "check", str(bag)]
        cmd += ["--mission", str(mission), "--topic", "/odom", "--json"]
        verdicts: list[str | None] = []
        for i in range(runs):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            proc = subprocess.run(cmd, capture_output=True, text=True, env=child_env())
            wall = time.perf_counter() - t0
            verdicts.append(_verdict(proc.stdout))
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
            rows.append(
                {
                    "run": i,
                    "exit": proc.returncode,
                    "verdict": verdicts[-1],
                    "wall_s": round(wall, 4),
                    "cpu_s": round(cpu, 4),
                    "load1": round(os.getloadavg()[0], 2),
                }
            )
            say(f"ros check {i + 1}/{runs}: {wall:.2f} s, {verdicts[-1]} (exit {proc.returncode})")
            if proc.returncode != 0:
                say(proc.stderr.strip()[-500:])
    ok = all(r["exit"] == 0 and r["verdict"] == "satisfied" for r in rows)
    return {
        "meta": machine_info(part="ros"),
        "mission": "missions/paper-scenario-1.yaml",
        "run": f"solved, recorded at ~{RATE:g} Hz, parked until {MESSAGES / RATE:g} s",
        "messages": MESSAGES,
        "bag_bytes": size,
        "runs": rows,
        "check_median_s": median(r["wall_s"] for r in rows),
        "check_cpu_median_s": median(r["cpu_s"] for r in rows),
        "satisfied": ok,
    }


def _verdict(stdout: str) -> str | None:
    """The ``verdict`` of ``check --json``'s output (``None``: not JSON)."""
    import json

    try:
        return str(json.loads(stdout)["verdict"])
    except (ValueError, KeyError, TypeError):
        return None


def targets(data: dict[str, Any] | None) -> list[tuple[str, str, bool | None]]:
    """``check`` of a 10-minute 50 Hz odometry bag <= 3 s whole process (median), every run
    judged satisfied (the recorded run satisfies the mission)."""
    if not data:
        return []
    s = data.get("check_median_s")
    n = len(data.get("runs") or [])
    return [
        (
            f"`check` of a 10-min 50 Hz odometry bag ({data.get('messages', MESSAGES):,} "
            f"messages, MCAP) ≤ {CHECK_S:g} s whole process",
            "-"
            if s is None
            else f"{s:.2f} s median of {n} ({data.get('check_cpu_median_s') or 0:.2f} s CPU, "
            f"load average {median(r.get('load1') for r in data['runs']) or 0:.1f})",
            None if s is None else bool(s <= CHECK_S and data.get("satisfied")),
        )
    ]


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(prog="bench_ros.py", description=__doc__.split("\n")[0])
    p.add_argument("--runs", type=int, default=5, help="whole check processes (5)")
    a = p.parse_args(argv)
    data = run(a.runs)
    say(f"wrote {write_json('ros', data)}: median {data['check_median_s']} s")


if __name__ == "__main__":
    main()
