"""Recorded runs for ``stlctl check``: a bag's poses as a :class:`~stlctl.trajio.TrajectoryFile`
(one robot) or as a team's shared samples, on check's time axis (:mod:`stlctl.ros.reader`)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from stlctl.errors import TrajectoryError
from stlctl.ros.reader import DEFAULT_FRAME, Poses, epoch_text, first_ns, parse_t0, shifted


def split_named(values: Sequence[str], option: str) -> tuple[str | None, dict[str, str]]:
    """``--topic /odom`` -> ``("/odom", {})``; ``--topic r1=/r1/odom --topic r2=...`` ->
    ``(None, {"r1": "/r1/odom", ...})`` (a robot named twice, or both forms, is an error)."""
    plain: list[str] = []
    named: dict[str, str] = {}
    for v in values:
        key, sep, val = v.partition("=")
        if sep:
            key, val = key.strip(), val.strip()
            if not key or not val:
                raise TrajectoryError(f"{option}: {v!r} is not ROBOT=VALUE")
            if key in named:
                raise TrajectoryError(f"{option}: robot {key!r} is given twice")
            named[key] = val
        else:
            plain.append(v.strip())
    if len(plain) > 1:
        raise TrajectoryError(
            f"{option}: given {len(plain)} times; one robot takes one (a team: ROBOT=VALUE each)"
        )
    if plain and named:
        raise TrajectoryError(f"{option}: give either one value or ROBOT=VALUE for every robot")
    return (plain[0] if plain else None), named


def refuse_bag_options(traj: Path, topic: Sequence[str], frame: Sequence[str]) -> None:
    """``--topic`` / ``--frame`` given for a trajectory file (not a bag): an error."""
    if topic or frame:
        opt = "--topic" if topic else "--frame"
        raise TrajectoryError(
            f"{traj}: {opt} is for ROS bags (.mcap, .db3, .bag or a rosbag2 folder); "
            "this is a trajectory file"
        )


def _need(mission: Any, traj: Path) -> None:
    if mission is None:
        raise TrajectoryError(f"{traj}: a ROS bag carries no mission; --mission M.yaml is needed")


def bag_trajectory(
    traj: Path,
    mission: Any,
    topic: Sequence[str],
    frame: Sequence[str],
    t0: str | None,
    *,
    columns: str | None = None,
) -> Any:
    """One robot's run in a bag as a :class:`~stlctl.trajio.TrajectoryFile`: shifted to
    ``t0``, resampled onto the mission's tau as CSV files are; speed judged over tau."""
    from dataclasses import replace

    from stlctl.ros.deps import require_rosbags
    from stlctl.ros.reader import read_topics
    from stlctl.trajio.read import _timed

    _need(mission, traj)
    if columns is not None:
        raise TrajectoryError(f"{traj}: --columns names CSV columns; a ROS bag has topics")
    one, named = split_named(topic, "--topic")
    f_one, f_named = split_named(frame, "--frame")
    if named or f_named:
        raise TrajectoryError(
            f"{traj}: ROBOT=TOPIC is for a team; {mission.name} has one robot (--topic /odom)"
        )
    t0s = parse_t0(t0)
    require_rosbags("stlctl check of a ROS bag")
    poses = read_topics(traj, {"": one}, {"": f_one or DEFAULT_FRAME})[""]
    start = first_ns([poses], t0s)
    t, states = shifted(poses, start, str(traj))
    name = str(traj)
    labels = [f"{name} {poses.topic} message {i}" for i in range(len(t))]
    tr = _timed(mission, t, states, None, name, labels, resample=True)
    notes = [_read_note(poses, len(t), start), *poses.notes, *tr.notes]
    # judged over tau: sensor noise over the bag's own short steps would read as speed
    return replace(tr, raw_t=tr.t, raw_xy=tr.states[:, :2], notes=tuple(notes))


def _read_note(p: Poses, n: int, start: int) -> str:
    return (
        f"read {n} poses of {p.topic} ({p.msgtype.replace('/msg/', '/')}), t = 0 at stamp "
        f"{start / 1e9:.9f} ({epoch_text(start)})"
    )


def team_bag(
    traj: Path, team: Any, topic: Sequence[str], frame: Sequence[str], t0: str | None
) -> tuple[np.ndarray, dict[str, np.ndarray], list[str]]:
    """A team's run in a bag: ``(t, states per robot, notes)``, every robot's topic
    (``--topic r1=/r1/odom``) resampled onto the team's tau and cut to the shortest."""
    from stlctl.ros.deps import require_rosbags
    from stlctl.ros.reader import read_topics
    from stlctl.trajio.read import _timed

    one, named = split_named(topic, "--topic")
    f_one, f_named = split_named(frame, "--frame")
    robots = ", ".join(team.names)
    if one is not None or not named:
        raise TrajectoryError(
            f"{traj}: {team.name} is a team ({robots}); give a topic per robot: "
            + " ".join(f"--topic {r}=/{r}/odom" for r in team.names)
        )
    missing = [r for r in team.names if r not in named]
    extra = [r for r in named if r not in team.robots]
    if missing or extra:
        what = (
            f"no --topic for robot(s) {', '.join(missing)}"
            if missing
            else f"--topic for robot(s) {', '.join(extra)} not in the team"
        )
        raise TrajectoryError(f"{traj}: {what} (the team: {robots})")
    if f_one is not None:
        raise TrajectoryError(f"{traj}: a team takes --frame ROBOT=FRAME for each tf topic")
    frames = {r: f_named.get(r, f"{r}/{DEFAULT_FRAME}") for r in team.names}
    t0s = parse_t0(t0)
    require_rosbags("stlctl check of a ROS bag")
    poses = read_topics(traj, {r: named[r] for r in team.names}, frames)
    start = first_ns(list(poses.values()), t0s)
    name = str(traj)
    mission = team.robot_mission(team.names[0])
    grids: dict[str, Any] = {}
    notes: list[str] = []
    for r in team.names:
        t, states = shifted(poses[r], start, f"{name} (robot {r})")
        labels = [f"{name} {poses[r].topic} message {i}" for i in range(len(t))]
        grids[r] = _timed(mission, t, states, None, f"{name} (robot {r})", labels, resample=True)
        notes += [f"robot {r}: " + _read_note(poses[r], len(t), start), *poses[r].notes]
        notes += [f"robot {r}: {n}" for n in grids[r].notes]
    periods = {round(float(g.t[1] - g.t[0]), 9) for g in grids.values() if len(g.t) > 1}
    if len(periods) > 1:
        raise TrajectoryError(
            f"{name}: the robots' topics are sampled at different uniform periods "
            f"({', '.join(f'{p:g}' for p in sorted(periods))} s); expected one"
        )
    n = min(len(g.t) for g in grids.values())
    if any(len(g.t) != n for g in grids.values()):
        notes.append(f"cut to the shortest robot's run: {n} samples")
    t = grids[team.names[0]].t[:n]
    return t, {r: g.states[:n] for r, g in grids.items()}, notes


def check_team_bag(
    traj: Path,
    mission: Path | None,
    topic: Sequence[str],
    frame: Sequence[str],
    t0: str | None,
    as_json: bool,
    plot: Path | None = None,
) -> bool:
    """Judge a team's bag and exit when ``--mission`` is a team mission; ``False`` else
    (the same table, ``--json`` and ``--plot`` as a team trajectory file)."""
    if mission is None or str(mission) == "-":
        return False
    from stlctl.team.mission import TeamMission, is_team_file, load_any

    if not is_team_file(mission):
        return False
    team = load_any(mission)
    assert isinstance(team, TeamMission)
    from stlctl.team.check import check_team
    from stlctl.team.cli import report

    t, states, notes = team_bag(traj, team, topic, frame, t0)
    result = check_team(team, t, states, None)
    report(team, t, states, result, str(traj), notes, as_json=as_json, plot=plot)
    return True  # pragma: no cover - report exits


__all__ = ["bag_trajectory", "check_team_bag", "refuse_bag_options", "split_named", "team_bag"]
