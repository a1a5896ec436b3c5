"""Draw docs/ros/check-recorded-run.png: ``stlctl check --plot`` of a recorded run in a ROS 2
bag that cuts a corner through an obstacle (the paper's Scenario 1, solved with seed 0, then
"driven" at uneven 50 Hz stamps with 1 mm noise and a detour, written with ``rosbags``).

Run from the repository root: ``.venv/bin/python docs/ros/make_figure.py``.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import shapely

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from stlctl.mission import load_mission_file  # noqa: E402
from tests.rosbag_synth import recorded, write_bag  # noqa: E402


def main() -> None:
    mission = ROOT / "missions" / "paper-scenario-1.yaml"
    stlctl = str(Path(sys.executable).with_name("stlctl"))
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "s1"
        subprocess.run(
            [stlctl, "solve", str(mission), "-o", str(out), "--no-plots", "-q"], check=True
        )
        d = json.loads((out / "trajectory.json").read_text())
        t, s = np.array(d["t"]), np.array(d["states"])
        m = load_mission_file(mission)
        cut = s.copy()
        # a corner cut through obstacle 3, and a detour into p4 (to be avoided until p3)
        p3 = m.regions["p3"].geom
        reach = next(i for i, p in enumerate(s[:, :2]) if p3.contains(shapely.Point(p)))
        windows = ((m.obstacles[3].geom, reach, len(s)), (m.regions["p4"].geom, 20, reach))
        for shape, lo, hi in windows:
            dist = [shape.distance(shapely.Point(p)) for p in s[lo:hi, :2]]
            k = lo + int(np.argmin(dist))
            print(f"detour at t = {t[k]:g} s")
            w = np.clip(1.0 - np.abs(t - t[k]) / 1.5, 0.0, None)
            cut[:, :2] += w[:, None] * (np.asarray(shape.centroid.coords[0]) - s[k, :2])
        bag = write_bag(Path(tmp) / "run.mcap", {"/odom": recorded(t, cut, seed=2)})
        png = ROOT / "docs" / "ros" / "check-recorded-run.png"
        code = subprocess.run(
            [
                stlctl,
                "check",
                str(bag),
                "--mission",
                str(mission),
                "--topic",
                "/odom",
                "--plot",
                png,
            ]
        ).returncode
        print(f"check exit {code}; wrote {png}")


if __name__ == "__main__":
    main()
