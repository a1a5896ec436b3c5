"""``stlctl check`` of recorded runs in ROS bags: synthetic robot runs written with ``rosbags``
(odometry, poses or tf at uneven 50 Hz stamps in epoch time, with noise) for a solved
mission, in MCAP, SQLite 3 and ROS 1 storage; a corner cut through an obstacle, a detour
into an avoided region, a run cut short, a team, and bad input."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from stlctl.cli import app

from .conftest import ROOT

pytest.importorskip("rosbags")
from .rosbag_synth import EPOCH, recorded, write_bag

runner = CliRunner()
S1 = ROOT / "missions" / "paper-scenario-1.yaml"
DOOR = ROOT / "missions" / "teams" / "door-swap.yaml"


def _solve(mission: Path, out: Path) -> dict[str, Any]:
    res = runner.invoke(app, ["solve", str(mission), "-o", str(out), "--no-plots", "-q"])
    assert res.exit_code == 0, res.output
    return json.loads((out / "trajectory.json").read_text())


@pytest.fixture(scope="module")
def plan(tmp_path_factory: pytest.TempPathFactory) -> tuple[np.ndarray, np.ndarray]:
    d = _solve(S1, tmp_path_factory.mktemp("s1") / "s1")
    return np.array(d["t"]), np.array(d["states"])


@pytest.fixture(scope="module")
def team_plan(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    return _solve(DOOR, tmp_path_factory.mktemp("door") / "door")


def check(bag: Path, *args: str, mission: Path = S1) -> tuple[int, dict[str, Any], str]:
    res = runner.invoke(app, ["check", str(bag), "--mission", str(mission), "--json", *args])
    try:
        out = json.loads(res.stdout)
    except json.JSONDecodeError:
        out = {}
    return res.exit_code, out, res.output


def bag_name(storage: str) -> str:
    return {"mcap": "run.mcap", "sqlite3": "run.db3", "ros1": "run.bag", "dir": "run"}[storage]


@pytest.mark.parametrize(
    ("storage", "kind", "topic", "extra"),
    [
        ("mcap", "odom", "/odom", ()),
        ("sqlite3", "odom", "/odom", ()),
        ("ros1", "odom", "/odom", ()),
        ("dir", "pose_cov", "/amcl_pose", ()),
        ("mcap", "pose", "/pose", ()),
        ("mcap", "tf", "/tf", ("--frame", "base_footprint")),
        ("ros1", "tf", "/tf", ("--frame", "base_footprint")),
        ("ros1", "pose", "/slam_pose", ()),
    ],
)
def test_recorded_run_is_satisfied(
    plan: tuple[np.ndarray, np.ndarray],
    tmp_path: Path,
    storage: str,
    kind: str,
    topic: str,
    extra: tuple[str, ...],
):
    ts, states = recorded(*plan, seed=1)
    assert np.ptp(np.diff(ts)) > 0.005  # uneven stamps
    path = tmp_path / bag_name(storage)
    frames = {topic: "base_footprint"} if kind == "tf" else None
    write_bag(
        path,
        {topic: (ts, states)},
        kind=kind,
        storage="mcap" if storage == "dir" else storage,
        frames=frames,
    )
    if storage == "dir":
        assert (path / "metadata.yaml").is_file()
    code, out, text = check(path, "--topic", topic, *extra)
    assert code == 0, text
    assert out["satisfied"] is True
    assert out["n_samples"] == len(plan[0]) and out["duration"] == pytest.approx(60.0)
    assert any("resampled onto the mission's tau" in n for n in out["notes"])
    assert any(f"of {topic}" in n and "2026-01-01T00:00:00.123" in n for n in out["notes"])
    # the headings came from the quaternions: the same robustness as the plan's own, to noise
    assert out["robustness"] == pytest.approx(0.05, abs=0.01)


def test_one_pose_topic_needs_no_topic_option(plan, tmp_path: Path):
    path = write_bag(tmp_path / "run.mcap", {"/odom": recorded(*plan)})
    code, out, text = check(path)
    assert code == 0, text
    assert any("of /odom" in n for n in out["notes"])


def _bump(
    plan: tuple[np.ndarray, np.ndarray], k: int, target: np.ndarray, half: float = 1.5
) -> tuple[np.ndarray, np.ndarray]:
    """The plan with a detour that reaches ``target`` at sample ``k`` (a tent of ``half`` s)."""
    t, s = plan
    w = np.clip(1.0 - np.abs(t - t[k]) / half, 0.0, None)
    out = s.copy()
    out[:, :2] += w[:, None] * (target - s[k, :2])
    return t, out


def test_corner_cut_through_an_obstacle_is_violated_at_the_right_time(plan, tmp_path: Path):
    import shapely

    from stlctl.mission import load_mission_file

    m = load_mission_file(S1)
    t, s = plan
    # the obstacle the plan passes closest to, and when
    dist = np.array([[o.geom.distance(shapely.Point(p)) for p in s[:, :2]] for o in m.obstacles])
    j, k = np.unravel_index(np.argmin(dist), dist.shape)
    centre = np.asarray(m.obstacles[j].geom.centroid.coords[0])
    truth = _bump(plan, int(k), centre)
    path = write_bag(tmp_path / "cut.mcap", {"/odom": recorded(*truth, seed=2)})
    code, out, text = check(path, "--plot", str(tmp_path / "cut.png"))
    assert code == 1, text
    assert out["satisfied"] is False
    hits = [c for c in out["collisions"] if c["obstacle"] == j]
    assert hits
    # the first segment that enters the obstacle (grown by the radius), from the noise-free run
    grown = m.obstacles[j].geom.buffer(m.robot.radius)
    inside = [bool(grown.contains(shapely.Point(p))) for p in truth[1][:, :2]]
    first_in = inside.index(True)
    assert t[first_in - 1] - 0.1 - 1e-9 <= hits[0]["t"] <= t[first_in] + 1e-9
    assert (tmp_path / "cut.png").stat().st_size > 0
    assert out["plot"] == str(tmp_path / "cut.png")


def test_detour_into_an_avoided_region_fails_when_it_enters(plan, tmp_path: Path):
    """``!p4 U[0,30] p3``: entering p4 before p3 makes it false at that sample."""
    import shapely

    from stlctl.mission import load_mission_file

    m = load_mission_file(S1)
    t, s = plan
    p3, p4 = m.regions["p3"].geom, m.regions["p4"].geom
    reach = next(i for i, p in enumerate(s[:, :2]) if p3.contains(shapely.Point(p)))
    d4 = [p4.distance(shapely.Point(p)) for p in s[:reach, :2]]
    k = int(np.argmin(d4[20:]) + 20)  # after the first 2 s, before p3 is reached
    truth = _bump(plan, k, np.asarray(p4.centroid.coords[0]), half=1.0)
    path = write_bag(tmp_path / "detour.mcap", {"/odom": recorded(*truth, seed=3)})
    code, out, text = check(path)
    assert code == 1, text
    sub = next(x for x in out["subtasks"] if x["spec"] == "!p4 U[0,30] p3")
    assert sub["satisfied"] is False
    enter = next(i for i, p in enumerate(truth[1][:, :2]) if p4.contains(shapely.Point(p)))
    assert abs(sub["fails_at"] - t[enter]) <= 0.1 + 1e-9


def test_plot_of_a_recorded_run_marks_when_the_table_says(
    plan, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
):
    """``check --plot`` of a bag that enters p4 early (between samples, by the noise) and
    cuts through an obstacle: the figure gets the collisions and each violated sub-task at
    the time the table gives (the crossing's, when it comes before the sample's)."""
    import shapely

    from stlctl.mission import load_mission_file
    from stlctl.plot import marks

    m = load_mission_file(S1)
    _, s = plan
    p3, p4 = m.regions["p3"].geom, m.regions["p4"].geom
    reach = next(i for i, p in enumerate(s[:, :2]) if p3.contains(shapely.Point(p)))
    d4 = [p4.distance(shapely.Point(p)) for p in s[:reach, :2]]
    k = int(np.argmin(d4[20:]) + 20)
    truth = _bump(plan, k, np.asarray(p4.centroid.coords[0]), half=1.0)
    path = write_bag(tmp_path / "detour.mcap", {"/odom": recorded(*truth, seed=3)})
    seen: dict[str, Any] = {}
    monkeypatch.setattr(marks, "plot_check", lambda *a, **kw: seen.update(kw))
    code, out, text = check(path, "--plot", str(tmp_path / "x.png"))
    assert code == 1, text
    sub = "!p4 U[0,30] p3"
    crossed = min(c["enters"] for c in out["avoidance"] if c["spec"] == sub)
    fails = next(x["fails_at"] for x in out["subtasks"] if x["spec"] == sub)
    want = min(crossed, fails)
    assert dict(seen["failures"])[sub] == pytest.approx(want, abs=1e-9)
    res = runner.invoke(app, ["check", str(path), "--mission", str(S1)])
    assert f"t = {want:g} s" in res.stdout.replace("\n", " ").replace("│", " ")


def test_a_run_cut_short_does_not_cover_the_horizon(plan, tmp_path: Path):
    path = write_bag(tmp_path / "short.mcap", {"/odom": recorded(*plan, until=40.0)})
    code, out, text = check(path)
    assert out["covers_horizon"] is False, text
    assert out["duration"] == pytest.approx(40.0, abs=0.1)
    assert any("before the spec's horizon" in n for n in out["notes"])
    assert out["verdict"] == "inconclusive" and code == 1, text


def test_t0_seconds_skips_a_wait_before_the_run(plan, tmp_path: Path):
    t, s = plan
    ts, states = recorded(t, s, seed=4)
    wait = np.arange(0.0, 5.0, 0.02)
    still = np.tile(states[0], (len(wait), 1))
    run = (np.concatenate([wait, ts + 5.0]), np.vstack([still, states]))
    path = write_bag(tmp_path / "wait.mcap", {"/odom": run})
    code, out, _ = check(path)  # t = 0 at the first message: every deadline 5 s late
    assert code == 1 and out["satisfied"] is False
    start = (EPOCH + 5 * 10**9) / 1e9
    code, out, text = check(path, "--t0", f"{start:.3f}")
    assert code == 0, text
    assert out["n_samples"] == len(t)


def test_t0_between_two_messages_interpolates_the_pose(plan, tmp_path: Path):
    t, s = plan
    ts, states = recorded(t, s, seed=5)
    path = write_bag(tmp_path / "run.mcap", {"/odom": (ts, states)})
    code, out, text = check(path, "--t0", f"{(EPOCH + 10**7) / 1e9:.3f}")  # 10 ms in
    assert code in (0, 1), text
    assert out["duration"] == pytest.approx(59.9, abs=0.05)
    code, _, text = check(path, "--t0", f"{(EPOCH - 10**9) / 1e9:.3f}")
    assert code == 2 and "starts 1 s after --t0" in text
    code, _, text = check(path, "--t0", "soon")
    assert code == 2 and "--t0: expected 'first'" in text


def test_team_bag_with_one_odometry_topic_per_robot(team_plan, tmp_path: Path):
    t = np.array(team_plan["t"])
    runs = {
        f"/{r}/odom": recorded(t, np.array(b["states"]), seed=i)
        for i, (r, b) in enumerate(team_plan["robots"].items())
    }
    for storage in ("mcap", "sqlite3"):
        path = write_bag(tmp_path / bag_name(storage), runs, storage=storage)
        code, out, text = check(
            path, "--topic", "r1=/r1/odom", "--topic", "r2=/r2/odom", mission=DOOR
        )
        assert code == 0, text
        assert out["satisfied"] is True and set(out["robots"]) == {"r1", "r2"}
        assert out["n_samples"] == len(t)
    code, _, text = check(path, "--topic", "r1=/r1/odom", mission=DOOR)
    assert code == 2 and "no --topic for robot(s) r2" in text
    code, _, text = check(path, "--topic", "/r1/odom", mission=DOOR)
    assert code == 2 and "give a topic per robot" in text
    three = ("--topic", "r1=/r1/odom", "--topic", "r2=/r2/odom", "--topic", "r3=/x")
    code, _, text = check(path, *three, mission=DOOR)
    assert code == 2 and "--topic for robot(s) r3 not in the team" in text


def test_team_crossing_too_close_is_violated(team_plan, tmp_path: Path):
    """r2 replays r1's run: the pair is never apart, every robot's own spec aside."""
    t = np.array(team_plan["t"])
    r1 = recorded(t, np.array(team_plan["robots"]["r1"]["states"]), seed=1)
    path = write_bag(tmp_path / "same.mcap", {"/a": r1, "/b": r1})
    code, out, text = check(path, "--topic", "r1=/a", "--topic", "r2=/b", mission=DOOR)
    assert code == 1, text
    assert out["satisfied"] is False
    assert out["pairs"][0]["distance"] < 0.01


def test_team_check_plot_marks_what_went_wrong(
    team_plan, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
):
    """``--plot`` of a team's bag (and of a team trajectory file) draws the figure with the
    pair too close and the violated sub-task's failure time; the table and ``--json`` say
    when each violated sub-task fails."""
    from stlctl.team import plot as team_plot

    t = np.array(team_plan["t"])
    r1 = recorded(t, np.array(team_plan["robots"]["r1"]["states"]), seed=1)
    path = write_bag(tmp_path / "same.mcap", {"/a": r1, "/b": r1})
    png = tmp_path / "same.png"
    args = ("--topic", "r1=/a", "--topic", "r2=/b", "--plot", str(png))
    code, out, text = check(path, *args, mission=DOOR)
    assert code == 1, text
    assert png.stat().st_size > 0 and out["plot"] == str(png)
    failed = [x for x in out["subtasks"] if x["fails_at"] is not None]
    assert [x["spec"] for x in failed] == ["F[10,35] G[0,5] r2.west"]
    assert failed[0]["fails_at"] == pytest.approx(35.0)  # the last start of its window
    assert out["fails_at"] == pytest.approx(35.0)
    seen: dict[str, Any] = {}
    monkeypatch.setattr(team_plot, "plot_check", lambda *a, **kw: seen.update(kw))
    res = runner.invoke(app, ["check", str(path), "--mission", str(DOOR), *args])
    assert res.exit_code == 1
    assert "fails at" in res.stdout and "t = 35 s" in res.stdout
    assert [(p.a, p.b, p.ok) for p in seen["pairs"]] == [("r1", "r2", False)]
    assert seen["failures"] == [("F[10,35] G[0,5] r2.west", 35.0, ["r2"])]
    # a team trajectory file takes --plot as well
    seen.clear()
    traj = tmp_path / "team.json"
    traj.write_text(json.dumps(team_plan))
    res = runner.invoke(app, ["check", str(traj), "--plot", str(tmp_path / "file.png")])
    assert res.exit_code == 0, res.output
    assert seen["failures"] == [] and not any(not p.ok for p in seen["pairs"])


@pytest.fixture
def run_bag(plan, tmp_path: Path) -> Path:
    return write_bag(
        tmp_path / "run.mcap", {"/odom": recorded(*plan, until=5.0)}, empty=("/empty",)
    )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["--topic", "/nope"],
            "no topic '/nope'; the bag's topics: /cmd_vel "
            "(geometry_msgs/msg/Twist, 1 messages); /empty (nav_msgs/msg/Odometry, 0 messages); "
            "/odom (nav_msgs/msg/Odometry, ",
        ),
        (["--topic", "/cmd_vel"], "topic '/cmd_vel' is geometry_msgs/msg/Twist, not a pose"),
        (["--topic", "/empty"], "topic '/empty' has no messages"),
        ([], "--topic is needed (2 pose topics)"),
        (["--topic", "/odom", "--topic", "/empty"], "--topic: given 2 times"),
        (["--topic", "r1=/odom"], "ROBOT=TOPIC is for a team"),
        (["--topic", "/odom", "--columns", "t=time"], "--columns"),
    ],
)
def test_bad_topics(run_bag: Path, args: list[str], message: str):
    code, _, text = check(run_bag, *args)
    assert code == 2, text
    assert message in " ".join(text.split())
    assert "Traceback" not in text


def test_tf_without_the_frame(plan, tmp_path: Path):
    path = write_bag(tmp_path / "tf.mcap", {"/tf": recorded(*plan, until=2.0)}, kind="tf")
    code, _, text = check(path, "--topic", "/tf", "--frame", "base_footprint")
    assert code == 2
    assert "no transform with child frame 'base_footprint'" in text


@pytest.mark.parametrize("cut", [0, 8, 100, 0.5])
def test_corrupt_or_truncated_storage_is_a_clear_error(run_bag: Path, tmp_path: Path, cut: float):
    raw = run_bag.read_bytes()
    bad = tmp_path / "bad.mcap"
    if cut == 0:
        bad.write_bytes(b"this is not a bag at all")
    else:
        bad.write_bytes(raw[: int(cut * len(raw)) if cut < 1 else int(cut)])
    code, _, text = check(bad, "--topic", "/odom")
    assert code == 2, text
    assert "cannot be read as a ROS bag" in text
    assert "Traceback" not in text and "internal error" not in text


def test_garbage_sqlite_and_ros1_files(tmp_path: Path):
    for name in ("x.db3", "x.bag"):
        p = tmp_path / name
        p.write_bytes(b"\x00garbage" * 50)
        code, _, text = check(p, "--topic", "/odom")
        assert code == 2, text
        assert "cannot be read as a ROS bag" in text


def test_missing_bag_and_missing_mission(run_bag: Path, tmp_path: Path):
    code, _, text = check(tmp_path / "none.mcap", "--topic", "/odom")
    assert code == 2 and "no such file" in text
    res = runner.invoke(app, ["check", str(run_bag), "--topic", "/odom"])
    assert res.exit_code == 2 and "--mission M.yaml is needed" in res.output


def test_bag_options_on_a_trajectory_file(tmp_path: Path):
    csv = tmp_path / "t.csv"
    csv.write_text("t,x,y\n0,0.5,0.5\n0.1,0.5,0.5\n")
    code, _, text = check(csv, "--topic", "/odom")
    assert code == 2 and "--topic is for ROS bags" in text
    code, _, text = check(csv, "--frame", "base_link")
    assert code == 2 and "--frame is for ROS bags" in text


def test_check_of_a_bag_without_rosbags(run_bag: Path, monkeypatch: pytest.MonkeyPatch):
    import sys

    for mod in [m for m in sys.modules if m == "rosbags" or m.startswith("rosbags.")]:
        monkeypatch.delitem(sys.modules, mod)
    monkeypatch.setitem(sys.modules, "rosbags", None)
    code, _, text = check(run_bag, "--topic", "/odom")
    assert code == 2
    assert "pip install 'stlctl[ros]'" in text


def test_exported_bag_checks_as_its_trajectory(tmp_path: Path, plan):
    """export then check: the plan's own verdict and robustness, through /pose and /tf."""
    out = tmp_path / "s1"
    _solve(S1, out)
    res = runner.invoke(app, ["export", str(out), "-o", str(tmp_path / "b.mcap"), "--t0", "5"])
    assert res.exit_code == 0, res.output
    code, direct, _ = check(out / "trajectory.json")
    for topic in ("/pose", "/tf"):
        code, got, text = check(tmp_path / "b.mcap", "--topic", topic)
        assert code == 0, text
        assert got["robustness"] == pytest.approx(direct["robustness"], abs=1e-9)
        assert [s["robustness"] for s in got["subtasks"]] == pytest.approx(
            [s["robustness"] for s in direct["subtasks"]], abs=1e-9
        )


def test_exported_team_bag_checks_as_its_trajectory(tmp_path: Path, team_plan):
    """A team's export checked back: each robot from its /<robot>/pose topic, or all from
    the one /tf topic (child frames r1/base_link, r2/base_link), as its trajectory file."""
    traj = tmp_path / "team.json"
    traj.write_text(json.dumps(team_plan))
    folder = tmp_path / "door"
    folder.mkdir()
    (folder / "trajectory.json").write_text(json.dumps(team_plan))
    bag = tmp_path / "team.db3"
    res = runner.invoke(app, ["export", str(folder), "-o", str(bag), "--t0", "7"])
    assert res.exit_code == 0, res.output
    code, direct, text = check(traj, mission=DOOR)
    assert code == 0, text
    tf = ("--topic", "r1=/tf", "--topic", "r2=/tf")
    for args in (("--topic", "r1=/r1/pose", "--topic", "r2=/r2/pose"), tf):
        code, got, text = check(bag, *args, mission=DOOR)
        assert code == 0, text
        assert got["robustness"] == pytest.approx(direct["robustness"], abs=1e-9)
        assert got["pairs"][0]["distance"] == pytest.approx(
            direct["pairs"][0]["distance"], abs=1e-9
        )
    code, _, text = check(bag, *tf, "--frame", "r2=r1/base_link", mission=DOOR)
    assert code == 1, text  # r2 read from r1's frame: the pair never apart
    code, _, text = check(bag, *tf, "--frame", "r2=r9/base_link", mission=DOOR)
    assert code == 2 and "no transform with child frame 'r9/base_link'" in text


def test_plot_marks_collisions_and_failures(plan):
    from stlctl.mission import load_mission_file
    from stlctl.plot.marks import check_figure

    m = load_mission_file(S1)
    t, s = plan
    fig = check_figure(
        m,
        t,
        s,
        collisions=[
            {"segment": 100, "t": 10.0, "obstacle": 2},
            {"segment": 101, "t": 10.1, "obstacle": 2},
            {"segment": 300, "t": 30.0, "obstacle": 4},
        ],
        failures=[("!p4 U[0,30] p3", 12.5)],
    )
    stamps = [x.get_text() for x in fig.axes[0].texts]
    assert "10 s" in stamps and "30 s" in stamps and "10.1 s" not in stamps  # one per run
    assert "1" in stamps  # the failure's number beside its mark
    legend = [x.get_text() for x in fig.legends[0].get_texts()]
    assert len(fig.legends) == 1
    assert "collision (obstacle 2, 4), first time stamped" in legend
    assert "1: !p4 U[0,30] p3 fails, t = 12.5 s" in legend
    assert "trajectory" in legend  # Fig. 3c's own entries kept
    plain = check_figure(m, t, s)
    assert not any("collision" in x.get_text() for x in plain.legends[0].get_texts())


@pytest.mark.parametrize("kind", ["odom", "pose", "pose_cov"])
def test_cdr_fast_path_reads_what_rosbags_reads(kind: str):
    """The direct CDR read of a pose equals rosbags' deserialization, for frame names of every
    length mod 8 (the alignment of the strings and the doubles)."""
    from rosbags.typesys import Stores, get_typestore

    from stlctl.ros.build import Messages
    from stlctl.ros.reader import _cdr_pose, _poses_of

    from .rosbag_synth import TYPES, message

    store = get_typestore(Stores.ROS2_HUMBLE)
    msg = Messages(store)
    rng = np.random.default_rng(7)
    for n in range(17):
        row = rng.normal(0, 5, 3)
        m = message(msg, kind, 1_700_000_000_123_456_789 + n, row, "b" * n)
        m.header.frame_id = "f" * (16 - n)
        raw = bytes(store.serialize_cdr(m, TYPES[kind]))
        fast = _cdr_pose(raw, "odom" if kind == "odom" else "pose", 42)
        slow = _poses_of(store.deserialize_cdr(raw, TYPES[kind]), TYPES[kind], None, 42)
        assert fast == slow[0]
    assert _cdr_pose(b"\x00\x00\x00\x00" + raw[4:], "pose", 0) is None  # big-endian: rosbags
    assert _cdr_pose(raw[:30], "odom", 0) is None  # too short: rosbags says what is wrong


def test_recording_cut_off_mid_file_is_judged_on_what_it_holds(plan, tmp_path: Path):
    """An MCAP file without its summary (the recorder killed): the complete chunks are read,
    the run stops short of the horizon, and the notes say where the file was cut."""
    path = write_bag(tmp_path / "full.mcap", {"/odom": recorded(*plan, rate=100.0, seed=6)})
    raw = path.read_bytes()
    assert len(raw) > 2 * 2**20  # several 1 MiB chunks
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(raw[: int(0.7 * len(raw))])
    code, out, text = check(cut, "--topic", "/odom")
    assert code == 1 and out["verdict"] == "inconclusive", text  # judged on what it holds
    assert any("the MCAP file ends early" in n for n in out["notes"])
    assert out["covers_horizon"] is False
    assert 10.0 < out["duration"] < 50.0
    _, whole, _ = check(path, "--topic", "/odom")
    assert whole["covers_horizon"] is True
    assert out["n_samples"] < whole["n_samples"]


@pytest.mark.parametrize(("cut", "name"), [(0.7, "cut.bag"), (0.2, "rec.bag.active")])
def test_ros1_recording_cut_off_is_judged_on_what_it_holds(
    plan, tmp_path: Path, cut: float, name: str
):
    """A ROS 1 bag without its index (``rosbag record`` killed: the file cut short, or left
    as ``NAME.bag.active``): the complete messages are read, those of the chunk being
    recorded too (cut 0.2: inside the first 1 MiB chunk), and the run is inconclusive."""
    path = write_bag(tmp_path / "full.bag", {"/odom": recorded(*plan, rate=100.0, seed=6)},
                     storage="ros1")  # fmt: skip
    raw = path.read_bytes()
    assert len(raw) > 3 * 2**20  # several 1 MiB chunks
    bad = tmp_path / name
    bad.write_bytes(raw[: int(cut * len(raw))])
    code, out, text = check(bad, "--topic", "/odom")
    assert code == 1, text
    assert out["verdict"] == "inconclusive"
    assert any("the ROS 1 bag has no index" in n for n in out["notes"])
    assert out["covers_horizon"] is False
    _, whole, _ = check(path, "--topic", "/odom")
    assert whole["covers_horizon"] is True and whole["satisfied"] is True
    share = out["n_samples"] / whole["n_samples"]
    assert cut - 0.1 < share < cut + 0.02  # the messages up to the cut, not fewer


def test_salvage_ros1_reads_every_message_of_a_complete_bag(plan, tmp_path: Path):
    from rosbags.highlevel import AnyReader

    from stlctl.ros.salvage import SalvagedRos1

    runs = {"/odom": recorded(*plan, seed=6), "/amcl": recorded(*plan, seed=7, until=9.0)}
    path = write_bag(tmp_path / "full.bag", runs, storage="ros1")
    got = SalvagedRos1(path)
    with AnyReader([path]) as r:
        want = [(c.topic, ns, bytes(raw)) for c, ns, raw in r.messages()]
        first = r.deserialize(want[0][2], "nav_msgs/msg/Odometry")
    mine = [(c.topic, ns, raw) for c, ns, raw in got.messages(list(got.channels.values()))]
    assert sorted(mine) == sorted(want)
    assert got.topics["/odom"].msgtype == "nav_msgs/msg/Odometry"
    assert got.topics["/cmd_vel"].msgcount == 1
    mine0 = got.deserialize(mine[0][2], "nav_msgs/msg/Odometry")
    assert mine0.pose.pose.position.x == first.pose.pose.position.x  # type: ignore[attr-defined]


def test_salvage_reads_every_message_of_a_complete_file(plan, tmp_path: Path):
    from rosbags.highlevel import AnyReader

    from stlctl.ros.salvage import SalvagedMcap

    path = write_bag(tmp_path / "full.mcap", {"/odom": recorded(*plan, rate=100.0, seed=6)})
    got = SalvagedMcap(path)
    with AnyReader([path]) as r:
        want = [(c.topic, ns, bytes(raw)) for c, ns, raw in r.messages()]
    mine = [(c.topic, ns, raw) for c, ns, raw in got.messages(list(got.channels.values()))]
    assert mine == want
    assert got.topics["/odom"].msgtype == "nav_msgs/msg/Odometry"


def test_folder_of_a_recording_cut_off_before_its_metadata(plan, tmp_path: Path):
    """``ros2 bag record`` killed: the folder holds the storage file, no metadata.yaml."""
    folder = tmp_path / "rosbag2_2026_01_01"
    write_bag(folder, {"/odom": recorded(*plan, seed=8)})
    (folder / "metadata.yaml").unlink()
    code, out, text = check(folder, "--topic", "/odom")
    assert code == 0, text
    assert out["satisfied"] is True
