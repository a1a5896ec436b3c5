"""Tests for stlctl.animate and ``stlctl animate`` (a GIF / MP4 of a solved mission)."""

from __future__ import annotations

import os
import stat
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from stlctl.animate import (
    AnimationError,
    Animator,
    TaskState,
    Track,
    animate,
    frame_steps,
    load_track,
    satisfied_at,
)
from stlctl.cli import app
from stlctl.stl.ast import Atom
from stlctl.stl.fragment import Kind, SubTask

from .conftest import ROOT

runner = CliRunner()


@pytest.fixture(scope="module")
def solved(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("anim") / "s3"
    r = runner.invoke(
        app,
        ["solve", str(ROOT / "missions" / "paper-scenario-3.yaml"), "-o", str(out), "-q"],
    )
    assert r.exit_code == 0, r.output
    return out


def test_frame_steps() -> None:
    t = np.round(np.arange(601) * 0.1, 12)
    ks = frame_steps(t, 10, 1)
    assert len(ks) == 601 and (ks == np.arange(601)).all()
    ks = frame_steps(t, 10, 2)
    assert len(ks) == 301 and ks[1] == 2 and ks[-1] == 600
    ks = frame_steps(t, 4, 3)  # 0.75 s of mission a frame: the last step is always shown
    assert ks[0] == 0 and ks[-1] == 600 and np.all(np.diff(ks) > 0)
    with pytest.raises(AnimationError, match="frames"):
        frame_steps(np.arange(300_001) * 0.1, 60, 0.1)
    with pytest.raises(AnimationError, match="positive"):
        frame_steps(t, 0, 1)


def _sub(kind: Kind, i: tuple[int, int], i2: tuple[int, int] | None = None) -> SubTask:
    return SubTask(kind, i, Atom("a"), 0.1, i2)


def test_satisfied_at_each_kind() -> None:
    rho = -np.ones(100)
    rho[30:36] = 1.0  # phi holds on steps 30..35
    assert satisfied_at(_sub(Kind.F, (10, 50)), rho) == 30
    assert satisfied_at(_sub(Kind.F, (40, 50)), rho) is None
    assert satisfied_at(_sub(Kind.G, (31, 35)), rho) == 35
    assert satisfied_at(_sub(Kind.G, (29, 35)), rho) is None
    # F[20,40] G[0,3]: the first k with phi on k..k+3 is 30, settled at 33
    assert satisfied_at(_sub(Kind.FG, (20, 40), (0, 3)), rho) == 33
    assert satisfied_at(_sub(Kind.FG, (20, 40), (0, 8)), rho) is None
    # G[25,30] F[0,6]: every k in 25..30 sees phi within k..k+6, settled at 36
    assert satisfied_at(_sub(Kind.GF, (25, 30), (0, 6)), rho) == 36
    assert satisfied_at(_sub(Kind.GF, (20, 30), (0, 6)), rho) is None


def test_regions_are_lit_while_active_then_green(solved: Path) -> None:
    track = load_track(solved)
    m = track.mission
    name = next(iter(m.regions))
    tasks = (TaskState("F[10,20] " + name, frozenset({name}), 100, 200, 150),)
    anim = Animator(Track(m, track.t, track.states, None, tasks), width=320)
    dim, lit, done = anim._region_style(name, 50), anim._region_style(name, 120), None
    done = anim._region_style(name, 160)
    assert lit[1] > dim[1] and lit[2] > dim[2]  # brighter fill, thicker edge
    assert done[0] == "#2ca02c" and anim._region_style(name, 400)[0] == "#2ca02c"
    assert dim[0] == lit[0] != "#2ca02c"


def test_track_has_every_subtask_satisfied(solved: Path) -> None:
    from stlctl.stl.fragment import subtasks

    track = load_track(solved)
    subs = subtasks(track.mission.formula, track.mission.tau)
    assert len(track.tasks) == len(subs)
    assert all(s.done is not None and s.start <= s.done for s in track.tasks)
    assert all(s.regions for s in track.tasks)
    assert track.planned is not None and track.planned.shape[1] == 2


def test_incremental_frames_equal_a_full_redraw(solved: Path) -> None:
    track = load_track(solved)
    a = Animator(track, width=320)
    ks = frame_steps(track.t, 5, 2)
    frames = {int(k): a.draw(int(k)) for k in ks}
    k = int(ks[len(ks) // 2])
    fresh = Animator(track, width=320).draw(k)
    assert frames[k].shape == fresh.shape and frames[k].shape[2] == 3
    # the same picture; where the trail crosses itself, the order its antialiased pieces were
    # blended in may change a few edge pixels
    differ = (frames[k] != fresh).any(axis=2)
    assert differ.mean() < 1e-3, int(differ.sum())
    assert not np.array_equal(frames[int(ks[0])], frames[int(ks[-1])])  # the robot moved


def test_gif_from_the_cli(solved: Path, tmp_path: Path) -> None:
    from PIL import Image

    gif = tmp_path / "a.gif"
    r = runner.invoke(
        app,
        ["animate", str(solved), "-o", str(gif), "--fps", "5", "--speed", "5", "--width", "320"],
    )
    assert r.exit_code == 0, r.output
    assert "frames" in r.stderr and str(gif) in r.stderr
    track = load_track(solved)
    with Image.open(gif) as img:
        assert img.format == "GIF" and img.size[0] == 320
        assert img.n_frames == len(frame_steps(track.t, 5, 5))
        assert img.info["duration"] == 200
    assert not list(tmp_path.glob(".*partial*"))


def test_default_output_is_in_the_folder(solved: Path) -> None:
    path, n = animate(solved, fps=2, speed=10, width=200)
    assert path == solved / "animation.gif" and path.read_bytes()[:6] == b"GIF89a" and n > 2
    path.unlink()


def _fake_ffmpeg(folder: Path) -> Path:
    """An 'ffmpeg' that writes the number of bytes it read to its last argument."""
    exe = folder / "ffmpeg"
    exe.write_text(
        f"#!{sys.executable}\n"
        "import sys\n"
        "n = len(sys.stdin.buffer.read())\n"
        "open(sys.argv[-1], 'w').write(str(n) + ' ' + ' '.join(sys.argv[1:]))\n"
    )
    exe.chmod(exe.stat().st_mode | stat.S_IXUSR)
    return exe


def test_mp4_pipes_raw_frames_to_ffmpeg(
    solved: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    _fake_ffmpeg(bin_dir)
    monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}")
    out = tmp_path / "a.mp4"
    path, n = animate(solved, out, fps=5, speed=5, width=320)
    assert path == out
    nbytes, args = out.read_text().split(" ", 1)
    w, h = (int(v) for v in args.split("-s ")[1].split()[0].split("x"))
    assert w % 2 == 0 and h % 2 == 0
    assert int(nbytes) == n * w * h * 3
    assert "-pix_fmt yuv420p" in args and "libx264" in args


def test_mp4_without_ffmpeg_says_so(
    solved: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("PATH", str(tmp_path / "nothing-here"))
    r = runner.invoke(app, ["animate", str(solved), "-o", str(tmp_path / "a.mp4")])
    assert r.exit_code == 2
    assert "ffmpeg" in r.stderr and "not on the PATH" in r.stderr and "Traceback" not in r.output
    assert not (tmp_path / "a.mp4").exists()


def test_bad_requests_exit_2(solved: Path, tmp_path: Path) -> None:
    r = runner.invoke(app, ["animate", str(tmp_path / "missing")])
    assert r.exit_code == 2 and "not a folder" in r.stderr
    empty = tmp_path / "empty"
    empty.mkdir()
    r = runner.invoke(app, ["animate", str(empty)])
    assert r.exit_code == 2 and "no trajectory.json" in r.stderr and "stlctl solve" in r.stderr
    r = runner.invoke(app, ["animate", str(solved), "-o", str(tmp_path / "a.avi")])
    assert r.exit_code == 2 and ".gif or .mp4" in r.stderr
    r = runner.invoke(app, ["animate", str(solved), "-o", str(tmp_path / "no" / "a.gif")])
    assert r.exit_code == 2 and "does not exist" in r.stderr


def test_palette_holds_colours_that_appear_late(solved: Path) -> None:
    """The trail ends yellow (viridis at the last t) and regions turn green: the GIF palette
    must hold both, though the first frame has neither."""
    from stlctl.animate import palette_image

    track = load_track(solved)
    anim = Animator(track, width=320)
    ks = frame_steps(track.t, 5, 5)
    pal = np.asarray(palette_image(anim, ks).getpalette()[: 192 * 3]).reshape(-1, 3)

    def nearest(rgb: tuple[int, int, int]) -> float:
        return float(np.min(np.abs(pal - np.asarray(rgb)).sum(axis=1)))

    assert nearest((253, 231, 37)) < 40  # viridis(1.0)
    first = anim.draw(0)
    assert np.min(np.abs(first.reshape(-1, 3).astype(int) - [253, 231, 37]).sum(axis=1)) > 60


# ------------------------------------------------------------------------------ teams


@pytest.fixture(scope="module")
def solved_team(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("anim-team") / "door"
    mission = ROOT / "missions" / "teams" / "door-swap.yaml"
    r = runner.invoke(app, ["solve", str(mission), "-o", str(out), "-q", "--no-plots"])
    assert r.exit_code == 0, r.output
    return out


def _pixel(anim: Animator, x: float, y: float) -> tuple[int, int]:
    """The (row, column) of map point (x, y) in a frame."""
    px, py = anim.ax.transData.transform((x, y))
    h = anim.fig.canvas.get_width_height()[1]
    return round(float(h - py)), round(float(px))


def test_team_track_has_every_robot_and_the_team_tasks(solved_team: Path) -> None:
    """issue 20, part 5: animate refused team results (stlctl.trajectory/2)."""
    from stlctl.team.plot import colour
    from stlctl.team.trajio import load_team_trajectory

    team, t, states, _ = load_team_trajectory(solved_team / "trajectory.json")
    track = load_track(solved_team)
    assert [mv.name for mv in track.movers] == ["r1", "r2"] and track.team == track.movers
    assert [mv.colour for mv in track.movers] == [colour(team, "r1"), colour(team, "r2")]
    for mv in track.movers:
        assert np.array_equal(mv.states[:, :2], states[mv.name][:, :2])
        assert mv.radius == team.robots[mv.name].radius
        assert mv.planned is not None and mv.planned.shape[1] == 2  # from plan-<robot>.json
    assert np.array_equal(track.t, t) and track.mission.name == "door-swap"
    assert set(track.mission.regions) == set(team.regions)
    # the team formula's sub-tasks, each lighting its region, all met by the solved result
    assert {s.regions for s in track.tasks} == {frozenset({"east"}), frozenset({"west"})}
    assert all(s.done is not None for s in track.tasks)


def test_team_frames_draw_every_robot_in_its_colour(solved_team: Path) -> None:
    from matplotlib.colors import to_rgb

    track = load_track(solved_team)
    anim = Animator(track, width=480)
    k = len(track.t) // 2
    frame = anim.draw(k).astype(int)
    for mv in track.movers:
        row, col = _pixel(anim, *mv.states[k, :2])
        patch = frame[row - 3 : row + 4, col - 3 : col + 4].reshape(-1, 3)
        want = np.asarray(to_rgb(mv.colour)) * 255
        # the disc (0.85 opaque over white or a region) is near the robot's colour
        assert np.min(np.abs(patch - want).sum(axis=1)) < 60, (mv.name, patch.mean(axis=0))
    # incremental frames equal a full redraw for a team too
    for kk in (k // 2, k):
        anim.draw(kk)
    again = Animator(track, width=480).draw(k)
    differ = (anim.draw(k) != again).any(axis=2)
    assert differ.mean() < 1e-3, int(differ.sum())


def test_team_gif_from_the_cli(solved_team: Path, tmp_path: Path) -> None:
    from PIL import Image

    gif = tmp_path / "team.gif"
    args = ["animate", str(solved_team), "-o", str(gif), "--fps", "4", "--speed", "8"]
    r = runner.invoke(app, [*args, "--width", "320"])
    assert r.exit_code == 0, r.output
    track = load_track(solved_team)
    with Image.open(gif) as img:
        assert img.format == "GIF" and img.size[0] == 320
        assert img.n_frames == len(frame_steps(track.t, 4, 8))
