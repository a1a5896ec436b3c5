"""Trajectory files (stlctl.trajio): CSV with controls, --columns, resampling, speed, stdin."""

from __future__ import annotations

import io
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from stlctl import check
from stlctl.check import check_trajectory
from stlctl.errors import Reason, Status, StlctlWarning, TrajectoryError
from stlctl.geometry import Shape
from stlctl.mission import Mission, Robot
from stlctl.pipeline import Result
from stlctl.stl.parser import parse
from stlctl.trajio import (
    fast_steps,
    load_trajectory,
    parse_columns,
    read_trajectory,
    trajectory_csv,
)


def make_mission(spec: str = "F[0,3] goal", tau: float = 0.5) -> Mission:
    regions = {"goal": Shape.make_box(6.0, 0.0, 9.0, 2.0)}
    return Mission(
        name="unit",
        workspace=Shape.make_box(0, 0, 10, 6),
        tau=tau,
        robot=Robot(start=(0.5, 1.0, 0.0), v=(-4.0, 4.0), omega=(-1.0, 1.0)),
        obstacles=(),
        regions=regions,
        spec=spec,
        formula=parse(spec, regions=list(regions), tau=tau),
    )


def rollout(controls: np.ndarray, tau: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
    x = [np.array([0.5, 1.0, 0.0])]
    for v, w in controls:
        s = x[-1]
        x.append(s + tau * np.array([v * math.cos(s[2]), v * math.sin(s[2]), w]))
    return np.round(np.arange(len(x)) * tau, 12), np.asarray(x)


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_the_readers_live_in_trajio_only_and_both_import_orders_work() -> None:
    # check judges arrays; the files are read by trajio, which imports check (one way only)
    assert not hasattr(check, "load_trajectory") and not hasattr(check, "Loaded")
    for first in ("stlctl.trajio", "stlctl.check"):
        code = f"import {first}; from stlctl.trajio import load_trajectory, Loaded; print('ok')"
        out = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        )
        assert out.stdout.strip() == "ok"


def test_csv_round_trip_with_controls(tmp_path: Path) -> None:
    u = np.array([[2.0, 0.3], [2.5, -0.2], [1.0, 0.0], [3.0, 0.1], [2.0, 0.0], [1.5, 0.0]])
    t, states = rollout(u)
    text = trajectory_csv(t, states, u)
    lines = text.splitlines()
    assert lines[0] == "t,x,y,theta,v,omega"
    assert len(lines) == len(t) + 1
    assert lines[-1].endswith(",,")  # the last sample has no input
    assert lines[1].split(",")[4:] == [repr(2.0), repr(0.3)]
    m = make_mission()
    tr = read_trajectory(write(tmp_path, "trajectory.csv", text), m)
    assert np.array_equal(tr.t, t) and np.array_equal(tr.states, states)
    assert tr.controls is not None and np.array_equal(tr.controls, u)
    assert not tr.resampled and tr.notes == ()
    r = check_trajectory(*tr.loaded())
    assert r.dynamics_error is not None and r.dynamics_error < 1e-12 and r.start_error == 0.0


def test_csv_controls_errors(tmp_path: Path) -> None:
    m = make_mission()
    with pytest.raises(TrajectoryError, match="column 'v' without 'omega'"):
        read_trajectory(write(tmp_path, "a.csv", "t,x,y,v\n0,1,1,1\n0.5,1.5,1,\n"), m)
    # the last row's input is not used (nothing follows it), whatever it holds
    tr = read_trajectory(write(tmp_path, "a.csv", "t,x,y,v,omega\n0,1,1,1,0\n0.5,1.5,1,x,\n"), m)
    assert tr.controls is not None and tr.controls.tolist() == [[1.0, 0.0]]
    with pytest.raises(TrajectoryError, match=r"a.csv:2, column 'omega': expected a number"):
        read_trajectory(write(tmp_path, "a.csv", "t,x,y,v,omega\n0,1,1,1,\n0.5,1.5,1,,\n"), m)


def test_positions_only_csv_has_empty_v_omega(tmp_path: Path) -> None:
    text = trajectory_csv(np.array([0.0, 0.5]), np.array([[0.0, 0.0], [1.0, 0.0]]), None)
    assert text == "t,x,y,theta,v,omega\n0.0,0.0,0.0,,,\n0.5,1.0,0.0,,,\n"


def test_files_for_writes_trajectory_csv() -> None:
    from stlctl.outputs import files_for

    m = make_mission()
    u = np.array([[2.0, 0.0]] * 6)
    t, states = rollout(u)
    res = Result(m, Status.SOLVED, Reason.NONE, "", 0, t=t, states=states, controls=u)
    files = files_for(res, plots=False)
    assert files["trajectory.csv"] == trajectory_csv(t, states, u)
    bad = Result(
        m, Status.UNSOLVED, Reason.SELF_CHECK_FAILED, "", 0, t=t, states=states, controls=u
    )
    names = set(files_for(bad, plots=False))
    assert "rejected-trajectory.csv" in names and "trajectory.csv" not in names


# --------------------------------------------------------------------------------------------
# --columns


def test_parse_columns() -> None:
    assert parse_columns("t=time, x=px,y=py,theta=yaw") == {
        "t": "time",
        "x": "px",
        "y": "py",
        "theta": "yaw",
    }
    with pytest.raises(TrajectoryError, match=r"unknown name 'tehta'.*did you mean 'theta'"):
        parse_columns("tehta=yaw")
    with pytest.raises(TrajectoryError, match="'x' is not NAME=COLUMN"):
        parse_columns("t=time,x")
    with pytest.raises(TrajectoryError, match="'t' is given twice"):
        parse_columns("t=a,t=b")


def test_csv_and_json_rows_with_other_names(tmp_path: Path) -> None:
    m = make_mission()
    cols = parse_columns("t=time,x=px,y=py,theta=yaw")
    p = write(tmp_path, "a.csv", "Time,PX,py,yaw\n0,0.5,1,0\n0.5,1.5,1,0\n1.0,2.5,1,0\n")
    tr = read_trajectory(p, m, columns=cols)
    assert tr.states.tolist() == [[0.5, 1.0, 0.0], [1.5, 1.0, 0.0], [2.5, 1.0, 0.0]]
    rows = [{"time": 0.5 * k, "px": 0.5 + k, "py": 1.0} for k in range(3)]
    tr2 = read_trajectory(write(tmp_path, "r.json", json.dumps(rows)), m, columns=cols)
    assert tr2.states.shape == (3, 2) and tr2.t.tolist() == [0.0, 0.5, 1.0]
    # a name not in the file: the message says which of ours it stands for
    with pytest.raises(TrajectoryError, match=r"missing column 'px' \(for x, from --columns\)"):
        read_trajectory(write(tmp_path, "b.csv", "time,x,py\n0,1,1\n"), m, columns=cols)
    with pytest.raises(TrajectoryError, match=r"missing key 'time' \(for t, from --columns\)"):
        read_trajectory(write(tmp_path, "s.json", '[{"t": 0, "px": 1, "py": 1}]'), m, columns=cols)


def test_columns_refused_where_they_cannot_apply(tmp_path: Path) -> None:
    m = make_mission()
    obj = {"format": "stlctl.trajectory/1", "tau": 0.5, "t": [0.0], "states": [[0.5, 1.0, 0.0]]}
    p = write(tmp_path, "trajectory.json", json.dumps(obj))
    with pytest.raises(TrajectoryError, match="fixed keys"):
        read_trajectory(p, m, columns={"t": "time"})
    with pytest.raises(TrajectoryError, match="'x' is named for both t and x"):
        read_trajectory(write(tmp_path, "a.csv", "x,y\n0,1\n"), m, columns={"t": "x"})


def test_a_renamed_column_leaves_the_default_one_extra(tmp_path: Path) -> None:
    p = write(tmp_path, "a.csv", "t,time,x,y\n9,0,0.5,1\n9,0.5,1.5,1\n")
    with pytest.warns(StlctlWarning, match="ignoring extra columns 't'"):
        tr = read_trajectory(p, make_mission(), columns={"t": "time"})
    assert tr.t.tolist() == [0.0, 0.5]


# --------------------------------------------------------------------------------------------
# non-uniform timestamps


def test_non_uniform_csv_is_resampled_with_a_note(tmp_path: Path) -> None:
    m = make_mission(tau=0.5)
    # x = 2 t exactly (linear), y constant; steps 0.3, 0.5, 0.45, 0.35 -> ends at 1.6
    ts = [0.0, 0.3, 0.8, 1.25, 1.6]
    text = "t,x,y\n" + "".join(f"{t},{2 * t},1\n" for t in ts)
    tr = read_trajectory(write(tmp_path, "a.csv", text), m)
    assert tr.resampled
    assert tr.t.tolist() == [0.0, 0.5, 1.0, 1.5]
    assert np.allclose(tr.states[:, 0], 2 * tr.t) and np.allclose(tr.states[:, 1], 1.0)
    assert tr.raw_t.tolist() == ts and tr.raw_xy.shape == (5, 2)
    assert "not uniform (steps 0.3 to 0.5 s)" in tr.notes[0]
    assert "tau = 0.5 s (5 -> 4 samples, linear interpolation of x, y)" in tr.notes[0]
    assert "the last 0.1 s (after t = 1.5) were dropped" in tr.notes[1]
    # the strict reader still refuses it, naming the line
    with pytest.raises(TrajectoryError, match=r"a.csv:4: t = 0.8 breaks uniform sampling"):
        load_trajectory(tmp_path / "a.csv", m)


def test_resampling_interpolates_the_unwrapped_heading(tmp_path: Path) -> None:
    m = make_mission(tau=0.5)
    rows = [[0.0, 1.0, 1.0, 3.0], [0.7, 1.0, 1.0, -3.0], [1.0, 1.0, 1.0, -3.0]]
    tr = read_trajectory(write(tmp_path, "r.json", json.dumps(rows)), m)
    assert tr.t.tolist() == [0.0, 0.5, 1.0]
    # 3.0 -> -3.0 is a turn of 2*pi - 6 through pi, not of -6 through 0
    turn = 2 * math.pi - 6.0
    assert tr.states[1, 2] == pytest.approx(3.0 + turn * 0.5 / 0.7)
    assert "unwrapped theta" in tr.notes[0]


def test_resampling_drops_controls_with_a_note(tmp_path: Path) -> None:
    text = "t,x,y,theta,v,omega\n0,0.5,1,0,1,0\n0.2,0.7,1,0,1,0\n0.5,1,1,0,,\n"
    tr = read_trajectory(write(tmp_path, "a.csv", text), make_mission())
    assert tr.controls is None and any("controls dropped" in n for n in tr.notes)


def test_uniform_at_another_period_is_not_resampled(tmp_path: Path) -> None:
    text = "t,x,y\n0,0.5,1\n0.25,1,1\n0.5,1.5,1\n"
    tr = read_trajectory(write(tmp_path, "a.csv", text), make_mission(tau=0.5))
    assert not tr.resampled and tr.t.tolist() == [0.0, 0.25, 0.5]


@pytest.mark.parametrize(
    ("ts", "fragment"),
    [
        ([0.0, 0.5, 0.5], r"a.csv:4: t = 0.5 does not increase"),
        ([0.2, 0.5, 0.9], r"a.csv:2: t must start at 0"),
    ],
)
def test_resampling_still_refuses_broken_times(
    tmp_path: Path, ts: list[float], fragment: str
) -> None:
    text = "t,x,y\n" + "".join(f"{t},1,1\n" for t in ts)
    with pytest.raises(TrajectoryError, match=fragment):
        read_trajectory(write(tmp_path, "a.csv", text), make_mission())


def test_stlctl_trajectory_json_is_never_resampled(tmp_path: Path) -> None:
    obj = {
        "format": "stlctl.trajectory/1",
        "tau": 0.5,
        "t": [0.0, 0.5, 1.2],
        "states": [[0.5, 1.0, 0.0]] * 3,
    }
    with pytest.raises(TrajectoryError, match=r"'t\[2\]'.*breaks uniform sampling"):
        read_trajectory(write(tmp_path, "trajectory.json", json.dumps(obj)), make_mission())


# --------------------------------------------------------------------------------------------
# speed from positions, stdin


def test_fast_steps() -> None:
    m = make_mission()  # v in [-4, 4]
    t = np.array([0.0, 0.5, 1.0, 1.25])
    xy = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.5], [2.0, 2.5]])  # 4 m/s, 5 m/s, 0
    fast = fast_steps(m, t, xy)
    assert fast == [{"step": 1, "t": 0.5, "speed": 5.0, "v_max": 4.0}]
    assert fast_steps(m, t[:1], xy[:1]) == []
    # a hair above v_max (rounded numbers in a file) is not flagged; 1 % above is
    assert fast_steps(m, t[:2], np.array([[0.0, 0.0], [2.0000001, 0.0]])) == []
    assert len(fast_steps(m, t[:2], np.array([[0.0, 0.0], [2.02, 0.0]]))) == 1


def test_stdin(monkeypatch: pytest.MonkeyPatch) -> None:
    text = "t,x,y\n0,0.5,1\n0.5,1.5,1\n"
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(text.encode())))
    tr = read_trajectory("-", make_mission())
    assert tr.name == "<stdin>" and tr.states.tolist() == [[0.5, 1.0], [1.5, 1.0]]
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(b"")))
    with pytest.raises(TrajectoryError, match="<stdin>: the file is empty"):
        read_trajectory("-", make_mission())
