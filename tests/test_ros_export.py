"""``stlctl export``: a solved mission (one robot and a team) written as a rosbag2 (MCAP and
SQLite 3) and read back with ``rosbags``' own reader, every message compared with
``trajectory.json``: positions, headings from quaternions, stamps, controls, markers."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from stlctl.cli import app

from .conftest import ROOT

pytest.importorskip("rosbags")
from rosbags.highlevel import AnyReader

runner = CliRunner()
T0 = 1_767_225_600  # 2026-01-01T00:00:00Z
T0_NS = T0 * 10**9


@pytest.fixture(scope="module")
def solved(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("s1") / "s1"
    res = runner.invoke(
        app,
        ["solve", str(ROOT / "missions" / "paper-scenario-1.yaml"), "-o", str(out), "--no-plots"],
    )
    assert res.exit_code == 0, res.output
    return out


@pytest.fixture(scope="module")
def team(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("door") / "door"
    res = runner.invoke(
        app,
        [
            "solve",
            str(ROOT / "missions" / "teams" / "door-swap.yaml"),
            "-o",
            str(out),
            "--no-plots",
        ],
    )
    assert res.exit_code == 0, res.output
    return out


def read_all(bag: Path) -> tuple[dict[str, str], dict[str, list[tuple[int, Any]]]]:
    """``(topic -> type, topic -> [(log time ns, message)])`` read by rosbags' AnyReader."""
    msgs: dict[str, list[tuple[int, Any]]] = {}
    with AnyReader([bag]) as r:
        types = {c.topic: c.msgtype for c in r.connections}
        for c, ns, raw in r.messages():
            msgs.setdefault(c.topic, []).append((ns, r.deserialize(raw, c.msgtype)))
    return types, msgs


def export(src: Path, out: Path, *extra: str) -> Any:
    return runner.invoke(app, ["export", str(src), "-o", str(out), "--t0", str(T0), *extra])


def stamp(m: Any) -> int:
    return m.header.stamp.sec * 10**9 + m.header.stamp.nanosec


def yaw(q: Any) -> float:
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y**2 + q.z**2))


def wrap(a: np.ndarray) -> np.ndarray:
    return np.pi - np.mod(np.pi - a, 2 * np.pi)


def compare_robot(
    msgs: dict[str, list[tuple[int, Any]]], ns: str, t: np.ndarray, s: np.ndarray, u: np.ndarray
) -> None:
    """Every message of one robot's topics against its trajectory."""
    want = [T0_NS + round(tk * 1e9) for tk in t]
    poses = msgs[f"{ns}/pose"]
    assert [n for n, _ in poses] == want
    assert [stamp(m) for _, m in poses] == want
    for topic_poses in ([m for _, m in poses], msgs[f"{ns}/plan"][0][1].poses):
        xy = np.array([[m.pose.position.x, m.pose.position.y] for m in topic_poses])
        th = np.array([yaw(m.pose.orientation) for m in topic_poses])
        assert all(m.header.frame_id == "map" for m in topic_poses)
        np.testing.assert_allclose(xy, s[:, :2], atol=1e-12)
        np.testing.assert_allclose(wrap(th - s[:, 2]), 0.0, atol=1e-9)
        assert [stamp(m) for m in topic_poses] == want
    assert len(msgs[f"{ns}/plan"]) == 1 and msgs[f"{ns}/plan"][0][0] == T0_NS
    cmd = msgs[f"{ns}/cmd_vel"]
    assert [n for n, _ in cmd] == want[:-1]
    got = np.array([[m.linear.x, m.angular.z] for _, m in cmd])
    np.testing.assert_array_equal(got, u)
    rest = np.array([[m.linear.y, m.linear.z, m.angular.x, m.angular.y] for _, m in cmd])
    assert not rest.any()


@pytest.mark.parametrize(
    ("name", "extra"),
    [("run.mcap", ()), ("run.db3", ()), ("folder", ("--format", "ros2-sqlite3"))],
)
def test_export_round_trip(solved: Path, tmp_path: Path, name: str, extra: tuple[str, ...]):
    out = tmp_path / name
    res = export(solved, out, *extra)
    assert res.exit_code == 0, res.output
    assert out.is_file() == (name != "folder")
    if name == "folder":
        assert (out / "metadata.yaml").is_file() and (out / "folder.db3").is_file()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".stlctl-export")]
    d = json.loads((solved / "trajectory.json").read_text())
    t, s, u = np.array(d["t"]), np.array(d["states"]), np.array(d["controls"])
    types, msgs = read_all(out)
    assert types["/plan"] == "nav_msgs/msg/Path"
    assert types["/pose"] == "geometry_msgs/msg/PoseStamped"
    assert types["/cmd_vel"] == "geometry_msgs/msg/Twist"
    assert types["/tf"] == "tf2_msgs/msg/TFMessage"
    assert types["/stl/regions"] == types["/stl/obstacles"] == "visualization_msgs/msg/MarkerArray"
    assert types["/stl/robustness"] == "std_msgs/msg/Float64"
    assert "/map" not in types
    compare_robot(msgs, "", t, s, u)
    tf = [m.transforms for _, m in msgs["/tf"]]
    assert all(len(x) == 1 and x[0].child_frame_id == "base_link" for x in tf)
    assert all(x[0].header.frame_id == "map" for x in tf)
    np.testing.assert_allclose(
        [[x[0].transform.translation.x, x[0].transform.translation.y] for x in tf], s[:, :2]
    )
    np.testing.assert_allclose(
        wrap(np.array([yaw(x[0].transform.rotation) for x in tf]) - s[:, 2]), 0, atol=1e-9
    )
    # the mission: 3 markers a region (fill, outline, name), 2 an obstacle, 1 the workspace
    m = d["mission"]
    regions = msgs["/stl/regions"][0][1].markers
    assert len(regions) == 3 * len(m["regions"])
    assert sorted(x.text for x in regions if x.type == 9) == sorted(m["regions"])
    fills = [x for x in regions if x.type == 11]
    for x, (_, box) in zip(fills, m["regions"].items(), strict=True):
        pts = np.array([[p.x, p.y] for p in x.points])
        x0, y0, x1, y1 = box["box"]
        assert len(pts) % 3 == 0 and pts[:, 0].min() == x0 and pts[:, 1].max() == y1
        tri = pts.reshape(-1, 3, 2)
        a, b = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
        area = np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]).sum() / 2
        assert area == pytest.approx((x1 - x0) * (y1 - y0))
    obstacles = msgs["/stl/obstacles"][0][1].markers
    assert len(obstacles) == 2 * len(m["obstacles"]) + 1
    # robustness: the whole spec's at t = 0 is what check (and report.json) says
    report = json.loads((solved / "report.json").read_text())
    rho = [x.data for _, x in msgs["/stl/robustness"]]
    assert len(rho) == len(t)
    assert rho[0] == pytest.approx(report["robustness"], abs=1e-9)
    subs = msgs["/stl/subtasks"][0][1].data.splitlines()
    assert len(subs) == len(report["subtasks"])
    for i, sub in enumerate(report["subtasks"]):
        assert subs[i] == f"{i}: {sub['subtask']}"
        first = msgs[f"/stl/robustness/{i}"][0][1].data
        assert first == pytest.approx(sub["robustness"], abs=1e-9)


def test_export_team_namespaces(team: Path, tmp_path: Path):
    out = tmp_path / "team.mcap"
    res = export(team, out, "--json")
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    assert summary["robots"] == ["r1", "r2"]
    d = json.loads((team / "trajectory.json").read_text())
    t = np.array(d["t"])
    types, msgs = read_all(out)
    for r, body in d["robots"].items():
        compare_robot(msgs, f"/{r}", t, np.array(body["states"]), np.array(body["controls"]))
    assert "/plan" not in types and "/pose" not in types
    assert sum(1 for k in types if k.startswith("/stl/regions")) == 1
    frames = [sorted(x.child_frame_id for x in m.transforms) for _, m in msgs["/tf"]]
    assert all(f == ["r1/base_link", "r2/base_link"] for f in frames)
    assert summary["topics"]["/r1/pose"]["count"] == len(t)


def test_export_map(tmp_path: Path, solved: Path):
    from stlctl.maps import read_map

    map_file = ROOT / "missions" / "maps" / "office.yml"
    out = tmp_path / "m.mcap"
    res = export(solved, out, "--map", str(map_file))
    assert res.exit_code == 0, res.output
    types, msgs = read_all(out)
    assert types["/map"] == "nav_msgs/msg/OccupancyGrid"
    grid = msgs["/map"][0][1]
    want = read_map(map_file)
    h, w = want.obstacle.shape
    assert (grid.info.width, grid.info.height) == (w, h)
    assert grid.info.resolution == pytest.approx(want.resolution)
    assert grid.info.origin.position.x == pytest.approx(want.origin[0])
    data = np.asarray(grid.data).reshape(h, w)
    # row 0 of the grid is the bottom of the image (ROS: rows from the origin up)
    np.testing.assert_array_equal(data == 100, want.obstacle[::-1])
    assert set(np.unique(data)) <= {0, 100}


def test_export_of_a_mission_on_an_occupancy_map_publishes_it(tmp_path: Path):
    """``solve`` copies the mission's occupancy map into its folder (``map.yaml`` and its
    image); ``export`` then publishes ``/map`` with no ``--map``, cell for cell the map."""
    from stlctl.maps import read_map

    out = tmp_path / "office"
    mission = ROOT / "missions" / "office-map.yaml"
    res = runner.invoke(app, ["solve", str(mission), "-o", str(out), "--no-plots", "-q"])
    assert res.exit_code == 0, res.output
    assert (out / "map.yaml").is_file() and (out / "map.pgm").is_file()
    want = read_map(ROOT / "missions" / "maps" / "office.yml")
    copied = read_map(out / "map.yaml")
    np.testing.assert_array_equal(copied.obstacle, want.obstacle)
    assert (copied.resolution, copied.origin) == (want.resolution, want.origin)
    bag = tmp_path / "office.mcap"
    res = export(out, bag, "--json")
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["map"] == str(out / "map.yaml")
    types, msgs = read_all(bag)
    assert types["/map"] == "nav_msgs/msg/OccupancyGrid"
    grid = msgs["/map"][0][1]
    h, w = want.obstacle.shape
    assert (grid.info.width, grid.info.height) == (w, h)
    np.testing.assert_array_equal(np.asarray(grid.data).reshape(h, w) == 100, want.obstacle[::-1])
    # the mission loaded back from the folder holds the map's polygons, not the map
    assert "occupancy" not in (out / "mission.yaml").read_text()


def test_export_of_a_team_on_an_occupancy_map_publishes_it(tmp_path: Path):
    import shutil

    for f in ("office.yml", "office.pgm"):
        shutil.copy(ROOT / "missions" / "maps" / f, tmp_path / f)
    mission = tmp_path / "team.yaml"
    mission.write_text(
        "version: 2\nworkspace: {box: [0.0, 0.0, 20.0, 12.0]}\ntau: 0.1\n"
        "obstacles: [{occupancy: office.yml}]\nrobots:\n"
        "  r1: {start: [1.0, 6.0, 0.0], v: [-1.5, 1.5], omega: [-1.0, 1.0], radius: 0.2}\n"
        "  r2: {start: [1.0, 4.0, 0.0], v: [-1.5, 1.5], omega: [-1.0, 1.0], radius: 0.2}\n"
        "regions: {a: {box: [2.5, 5.5, 3.5, 6.5]}, b: {box: [2.5, 3.5, 3.5, 4.5]}}\n"
        'spec: "F[0,10] r1.a & F[0,10] r2.b"\n'
    )
    out = tmp_path / "solved"
    res = runner.invoke(app, ["solve", str(mission), "-o", str(out), "--no-plots", "-q"])
    assert res.exit_code == 0, res.output
    assert (out / "map.yaml").is_file()
    res = export(out, tmp_path / "team.mcap")
    assert res.exit_code == 0, res.output
    types, msgs = read_all(tmp_path / "team.mcap")
    assert types["/map"] == "nav_msgs/msg/OccupancyGrid" and "/r2/pose" in types
    assert msgs["/map"][0][1].info.width == 400


def test_export_t0_default_is_now_and_iso(solved: Path, tmp_path: Path):
    import time

    before = time.time_ns()
    res = runner.invoke(app, ["export", str(solved), "-o", str(tmp_path / "a.mcap"), "-q"])
    assert res.exit_code == 0, res.output
    _, msgs = read_all(tmp_path / "a.mcap")
    first = msgs["/pose"][0][0]
    after = time.time_ns()
    assert before <= first <= after  # stamped "now": between the clock read before and after
    res = runner.invoke(
        app,
        ["export", str(solved), "-o", str(tmp_path / "b.mcap"), "--t0", "2026-01-01T00:00:00Z"],
    )
    assert res.exit_code == 0, res.output
    assert read_all(tmp_path / "b.mcap")[1]["/pose"][0][0] == T0_NS


def test_export_refuses_to_overwrite_unless_forced(solved: Path, tmp_path: Path):
    out = tmp_path / "run.mcap"
    assert export(solved, out).exit_code == 0
    res = export(solved, out)
    assert res.exit_code == 2 and "exists" in res.output and "--force" in res.output
    assert export(solved, out, "--force").exit_code == 0
    other = tmp_path / "notes"
    other.mkdir()
    (other / "keep.txt").write_text("mine")
    res = export(solved, other, "--force")
    assert res.exit_code == 2 and "not a bag" in res.output
    assert (other / "keep.txt").read_text() == "mine"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--t0", "yesterday"], "--t0: expected 'now'"),
        (["--format", "ros1"], "--format: expected one of mcap, ros2-sqlite3"),
        (["--format", "mcap", "-o", "x.db3"], "a .db3 file is ros2-sqlite3"),
    ],
)
def test_export_bad_options(solved: Path, tmp_path: Path, args: list[str], message: str):
    if "-o" not in args:
        args = [*args, "-o", str(tmp_path / "x.mcap")]
    else:
        args = [a if a != "x.db3" else str(tmp_path / "x.db3") for a in args]
    res = runner.invoke(app, ["export", str(solved), *args])
    assert res.exit_code == 2, res.output
    assert message in res.output
    assert not list(tmp_path.iterdir())


def test_export_of_a_folder_without_a_trajectory(tmp_path: Path):
    res = runner.invoke(app, ["export", str(tmp_path), "-o", str(tmp_path / "x.mcap")])
    assert res.exit_code == 2
    assert "no trajectory.json" in res.output


def test_export_without_rosbags_says_how_to_install(
    solved: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
):
    import sys

    for mod in [m for m in sys.modules if m == "rosbags" or m.startswith("rosbags.")]:
        monkeypatch.delitem(sys.modules, mod)
    monkeypatch.setitem(sys.modules, "rosbags", None)  # import rosbags -> ImportError
    res = export(solved, tmp_path / "x.mcap")
    assert res.exit_code == 2
    assert "pip install 'stlctl[ros]'" in res.output
    assert not (tmp_path / "x.mcap").exists()


def _integrate(poses: list[Any], cmd: list[Any], dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Each ``/cmd_vel`` held for a step from the ``/pose`` at its stamp, in ``base_link``
    (REP 103: ``linear`` along the robot's x/y, ``angular.z`` its yaw rate), one Euler step:
    ``(predicted, published)`` next poses ``(K, 3)``."""
    p = np.array([[m.pose.position.x, m.pose.position.y, yaw(m.pose.orientation)] for m in poses])
    c = np.array([[m.linear.x, m.linear.y, m.angular.z] for m in cmd])
    th = p[:-1, 2]
    step = np.column_stack(
        [
            dt * (c[:, 0] * np.cos(th) - c[:, 1] * np.sin(th)),
            dt * (c[:, 0] * np.sin(th) + c[:, 1] * np.cos(th)),
            dt * c[:, 2],
        ]
    )
    return p[:-1] + step, p[1:]


@pytest.mark.parametrize(
    ("mission", "robots"),
    [
        ("di-scenario-1.yaml", [""]),
        ("car-parking.yaml", [""]),
        ("teams/di-patrol-meet.yaml", ["r1", "r2"]),
        ("teams/car-swap-2.yaml", ["r1", "r2"]),
    ],
)
def test_cmd_vel_of_every_model_drives_the_published_poses(
    tmp_path: Path, mission: str, robots: list[str]
):
    """The double integrator and the car (one robot and a team): ``/cmd_vel`` is the
    model's mapping of its inputs, and held from each ``/pose`` in ``base_link`` it gives
    the next ``/pose`` (both models step by Euler, so exactly); the double integrator,
    without a heading, is published with ``base_link`` aligned with ``map``."""
    from stlctl.ros.controls import twist_rows
    from stlctl.team.mission import load_any

    out = tmp_path / "solved"
    res = runner.invoke(
        app, ["solve", str(ROOT / "missions" / mission), "-o", str(out), "--no-plots", "-q"]
    )
    assert res.exit_code == 0, res.output
    bag = tmp_path / "run.mcap"
    res = export(out, bag)
    assert res.exit_code == 0, res.output
    assert "note:" not in res.output  # no topic left out
    d = json.loads((out / "trajectory.json").read_text())
    m = load_any(ROOT / "missions" / mission)
    _, msgs = read_all(bag)
    for r in robots:
        ns = f"/{r}" if r else ""
        body = d["robots"][r] if r else d
        dyn = m.robots[r].dynamics if r else m.robot.dynamics  # type: ignore[union-attr]
        s, u = np.array(body["states"]), np.array(body["controls"])
        cmd = [x for _, x in msgs[f"{ns}/cmd_vel"]]
        poses = [x for _, x in msgs[f"{ns}/pose"]]
        want = twist_rows(dyn, u, s)
        assert want is not None
        got = np.array(
            [
                [x.linear.x, x.linear.y, x.linear.z, x.angular.x, x.angular.y, x.angular.z]
                for x in cmd
            ]
        )
        np.testing.assert_allclose(got, want, atol=1e-12)
        predicted, published = _integrate(poses, cmd, m.tau)
        np.testing.assert_allclose(predicted[:, :2], published[:, :2], atol=1e-9)
        np.testing.assert_allclose(wrap(predicted[:, 2] - published[:, 2]), 0.0, atol=1e-9)
        if dyn.name == "double_integrator":
            assert all(yaw(x.pose.orientation) == 0.0 for x in poses)
            np.testing.assert_allclose(got[:, :2], s[:-1, 2:4], atol=1e-12)
        else:
            np.testing.assert_allclose(got[:, 0], u[:, 0], atol=1e-12)


def test_twist_mapping_is_the_models():
    from stlctl.ros.controls import controls_of_twist, twist_rows

    u = np.array([[0.5, -0.2], [1.0, 0.3]])
    rows = twist_rows("unicycle", u)
    assert rows is not None
    np.testing.assert_array_equal(rows[:, [0, 5]], u)
    np.testing.assert_array_equal(controls_of_twist("unicycle", rows), u)
    assert twist_rows("ackermann", u) is None
