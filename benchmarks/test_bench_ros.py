"""Tests of ``bench_ros.py``: the recorded run it times satisfies the mission, and its target
only passes when every timed ``check`` said so."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

sys.path.insert(0, str(Path(__file__).resolve().parent))

pytest.importorskip("rosbags")

import bench_ros

from stlctl.cli import app

ROOT = Path(__file__).resolve().parents[1]
MISSION = ROOT / "missions" / "paper-scenario-1.yaml"
runner = CliRunner()


@pytest.fixture(scope="module")
def solved(tmp_path_factory: pytest.TempPathFactory) -> tuple[np.ndarray, np.ndarray]:
    out = tmp_path_factory.mktemp("bench-ros") / "s1"
    res = runner.invoke(app, ["solve", str(MISSION), "-o", str(out), "--no-plots", "-q"])
    assert res.exit_code == 0, res.output
    d = json.loads((out / "trajectory.json").read_text())
    return np.asarray(d["t"]), np.asarray(d["states"])


def test_recording_follows_the_plan_then_parks(solved: tuple[np.ndarray, np.ndarray]) -> None:
    t, s = solved
    ts, poses = bench_ros.recording(t, s, n=4000, seed=3)
    assert len(ts) == 4000 and np.all(np.diff(ts) > 0)
    steps = np.diff(ts) * bench_ros.RATE
    assert steps.min() >= 0.75 - 1e-12 and steps.max() <= 1.25 + 1e-12
    assert ts[-1] > t[-1]  # it goes on after the plan ends
    inside = ts <= t[-1]
    want = np.interp(ts[inside], t, s[:, 0])
    assert np.abs(poses[inside, 0] - want).max() < 0.01  # 1 mm noise, no more
    after = ~inside
    np.testing.assert_allclose(poses[after, :2], np.tile(s[-1, :2], (after.sum(), 1)), atol=0.01)


def test_the_benchmarked_run_is_satisfied(
    solved: tuple[np.ndarray, np.ndarray], tmp_path: Path
) -> None:
    """The bag the benchmark times (here 6,000 messages, 2 minutes) is judged satisfied."""
    bag = bench_ros.write_run(tmp_path / "run.mcap", *bench_ros.recording(*solved, n=6000))
    res = runner.invoke(
        app, ["check", str(bag), "--mission", str(MISSION), "--topic", "/odom", "--json"]
    )
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["verdict"] == "satisfied"


def test_target_needs_every_run_satisfied() -> None:
    runs = [
        {"run": i, "exit": 0, "verdict": "satisfied", "wall_s": 1.0, "load1": 1.0} for i in (0, 1)
    ]
    data = {"runs": runs, "check_median_s": 1.0, "check_cpu_median_s": 0.9, "satisfied": True}
    assert bench_ros.targets(data)[0][2] is True
    assert bench_ros.targets({**data, "check_median_s": 3.5})[0][2] is False
    assert bench_ros.targets({**data, "satisfied": False})[0][2] is False
    assert bench_ros._verdict('{"verdict": "violated"}') == "violated"
    assert bench_ros._verdict("not json") is None
