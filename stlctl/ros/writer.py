"""``stlctl export``: a result folder as a rosbag2 (MCAP or SQLite 3), written with ``rosbags``.

Topics (frame ``map``; a team gets ``/<robot>/...`` for each robot's own, the mission's once):

- ``/plan`` ``nav_msgs/Path``, once at ``t0``: a ``PoseStamped`` per sample, stamped
  ``t0 + t_k``;
- ``/pose`` ``geometry_msgs/PoseStamped`` at every sample time;
- ``/cmd_vel`` ``geometry_msgs/Twist`` at ``t_k`` for ``k = 0 .. K-1``: the input applied from
  ``t_k`` to ``t_{k+1}`` (:mod:`stlctl.ros.controls` maps a model's inputs, or leaves the topic
  out);
- ``/tf`` ``tf2_msgs/TFMessage`` at every sample: ``map -> base_link`` (a team:
  ``map -> <robot>/base_link``, all robots in one message);
- ``/stl/regions`` and ``/stl/obstacles`` ``visualization_msgs/MarkerArray`` once
  (:mod:`stlctl.ros.scene`), ``/map`` ``nav_msgs/OccupancyGrid`` once for a mission
  on an occupancy map (the ``map.yaml`` that ``solve`` copies into the result folder, or
  ``--map``);
- ``/stl/robustness`` ``std_msgs/Float64`` at every sample: ``ρ(φ, x, t_k)`` of the whole spec;
  ``/stl/robustness/<i>`` the same for top-level sub-task ``i`` (0-based, the order of
  ``check``); ``/stl/subtasks`` ``std_msgs/String`` once, a line ``<i>: <sub-task>`` each.

The topics sent once are offered *transient local* (latched), so a viewer that joins a
``ros2 bag play`` late still gets them.  The bag is staged in a hidden folder beside the
destination and moved into place at the end: it is written whole or not at all.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from stlctl.errors import StlctlError, TrajectoryError
from stlctl.geometry import Shape
from stlctl.ros.build import Messages, stamp_ns, typestore
from stlctl.ros.controls import twist_rows

FORMATS = ("mcap", "ros2-sqlite3")
SUFFIX = {"mcap": ".mcap", "ros2-sqlite3": ".db3"}
BAG_VERSION = 8
"""rosbag2 metadata version written (8: Jazzy's; the storage files carry their own schemas)."""


@dataclass(frozen=True)
class RobotRun:
    """One robot's samples: ``states (N, 3)``, ``controls (N-1, 2) | None``, its model."""

    states: np.ndarray
    controls: np.ndarray | None
    model: str
    dynamics: Any = None  # the robot model (stlctl.robots), for /cmd_vel of its inputs
    raw_states: np.ndarray | None = None  # its own states (a double integrator's velocities)


@dataclass(frozen=True)
class Run:
    """What ``export`` writes: the mission's geometry and spec, the shared times, each robot's
    samples (one robot: the name ``""``, no namespace)."""

    name: str
    workspace: Shape
    obstacles: tuple[Shape, ...]
    regions: Mapping[str, Shape]
    t: np.ndarray
    robots: dict[str, RobotRun]
    signals: list[tuple[str, np.ndarray]] = field(default_factory=list)
    whole: np.ndarray | None = None

    @property
    def team(self) -> bool:
        return list(self.robots) != [""]


def trajectory_file(source: Path) -> Path:
    """``source``'s ``trajectory.json`` (a result folder), or ``source`` itself (a file)."""
    if source.is_dir():
        f = source / "trajectory.json"
        if not f.is_file():
            why = " (it failed: see report.json)" if (source / "report.json").is_file() else ""
            raise TrajectoryError(
                f"{source}: no trajectory.json in this folder{why}; expected a folder that "
                "'stlctl solve' wrote with a solved trajectory"
            )
        return f
    if not source.exists():
        raise TrajectoryError(f"{source}: no such file or folder; expected a result folder")
    return source


def load_run(source: Path) -> Run:
    """A result folder (or its ``trajectory.json``, format 1 or 2) as a :class:`Run`, with
    the robustness signals ``ρ(φ_i, x, t_k)`` of its top-level sub-tasks (eq. 4c)."""
    from stlctl.check import top_level_subtasks
    from stlctl.stl.robustness import atom_signals_from_regions, robustness_signal
    from stlctl.team.trajio import load_team_trajectory, sniff_team
    from stlctl.trajio import load_trajectory

    f = trajectory_file(source)
    if sniff_team(f):
        from stlctl.stl.fragment import conjuncts
        from stlctl.team.check import team_atoms

        team, t, states, controls = load_team_trajectory(f)
        robots = {}
        for r in team.names:
            dyn = team.robots[r].dynamics
            st = np.asarray(states[r], dtype=float)
            robots[r] = RobotRun(
                bag_poses(dyn, st),
                None if controls is None else controls.get(r),
                team.robots[r].model,
                dyn,
                st,
            )
        atom = team_atoms(team.regions, {r: states[r][:, :2] for r in team.names})
        formula, subs, tau = team.formula, tuple(conjuncts(team.formula)), team.tau
        geo: Any = team
    else:
        m, t, st, u = load_trajectory(f)
        dyn = m.robot.dynamics
        robots = {"": RobotRun(bag_poses(dyn, st), u, m.robot.model, dyn, st)}
        atom = atom_signals_from_regions(m.regions, st[:, :2])
        formula, subs, tau = m.formula, top_level_subtasks(m.formula), m.tau
        geo = m
    n = len(t)
    whole = robustness_signal(formula, atom, n, tau)
    signals = [(str(s), robustness_signal(s, atom, n, tau)) for s in subs]
    return Run(
        geo.name,
        geo.workspace,
        tuple(geo.obstacles),
        dict(geo.regions),
        np.asarray(t, dtype=float),
        robots,
        signals,
        whole,
    )


def bag_poses(dyn: Any, states: np.ndarray) -> np.ndarray:
    """``(N, 3)`` poses published for a robot: its heading state; a model without one (the
    double integrator, a holonomic base) keeps ``base_link`` aligned with ``map`` (yaw 0),
    so that its ``/cmd_vel`` ``(vx, vy)`` is its velocity in ``base_link`` as REP 103 reads
    a ``Twist`` (a direction-of-motion heading would flip at every reversal)."""
    s = np.asarray(states, dtype=float)
    if getattr(dyn, "heading", None) is None:
        return np.column_stack([s.reshape(len(s), -1)[:, :2], np.zeros(len(s))])
    return dyn.poses(s)


# --------------------------------------------------------------------------------------------
# messages


@dataclass
class _Topic:
    name: str
    msgtype: str
    latched: bool
    messages: list[tuple[int, Any]] = field(default_factory=list)


def topics(run: Run, t0_ns: int, grid: Any = None) -> tuple[list[_Topic], list[str]]:
    """The topics of ``run`` with their ``(stamp ns, message)``s, and notes (topics left out)."""
    from stlctl.ros.scene import FRAME, obstacle_markers, occupancy_grid, region_markers

    msg = Messages(typestore())
    stamps = [stamp_ns(t0_ns, tk) for tk in run.t]
    out: list[_Topic] = []
    notes: list[str] = []
    tf = _Topic("/tf", "tf2_msgs/msg/TFMessage", False)
    frames: dict[str, list[Any]] = {}
    for robot, rr in run.robots.items():
        ns = f"/{robot}" if robot else ""
        poses = [
            msg.make(
                "geometry_msgs/msg/PoseStamped",
                header=msg.header(s, FRAME),
                pose=msg.pose(*row),
            )
            for s, row in zip(stamps, rr.states.tolist(), strict=True)
        ]
        path = msg.make("nav_msgs/msg/Path", header=msg.header(stamps[0], FRAME), poses=poses)
        out.append(_Topic(f"{ns}/plan", "nav_msgs/msg/Path", True, [(stamps[0], path)]))
        out.append(
            _Topic(
                f"{ns}/pose",
                "geometry_msgs/msg/PoseStamped",
                False,
                list(zip(stamps, poses, strict=True)),
            )
        )
        if rr.controls is not None:
            rows = twist_rows(rr.dynamics or rr.model, rr.controls, rr.raw_states)
            if rows is None:
                notes.append(
                    f"{ns or 'the robot'}: no {ns}/cmd_vel: the {rr.model} model's inputs are "
                    "not a body velocity"
                )
            else:
                out.append(
                    _Topic(
                        f"{ns}/cmd_vel",
                        "geometry_msgs/msg/Twist",
                        False,
                        [
                            (s, _twist(msg, row))
                            for s, row in zip(stamps[: len(rows)], rows.tolist(), strict=True)
                        ],
                    )
                )
        child = f"{robot}/base_link" if robot else "base_link"
        frames[child] = [
            msg.make(
                "geometry_msgs/msg/TransformStamped",
                header=msg.header(s, FRAME),
                child_frame_id=child,
                transform=_transform(msg, row),
            )
            for s, row in zip(stamps, rr.states.tolist(), strict=True)
        ]
    tf.messages = [
        (s, msg.make("tf2_msgs/msg/TFMessage", transforms=[f[k] for f in frames.values()]))
        for k, s in enumerate(stamps)
    ]
    out.append(tf)
    out.append(
        _Topic(
            "/stl/regions",
            "visualization_msgs/msg/MarkerArray",
            True,
            [(stamps[0], region_markers(msg, run.regions, stamps[0]))],
        )
    )
    out.append(
        _Topic(
            "/stl/obstacles",
            "visualization_msgs/msg/MarkerArray",
            True,
            [(stamps[0], obstacle_markers(msg, run.obstacles, run.workspace, stamps[0]))],
        )
    )
    if grid is not None:
        out.append(
            _Topic(
                "/map",
                "nav_msgs/msg/OccupancyGrid",
                True,
                [(stamps[0], occupancy_grid(msg, grid, stamps[0]))],
            )
        )
    out.extend(_robustness_topics(msg, run, stamps))
    return out, notes


def _twist(msg: Messages, row: list[float]) -> Any:
    v3 = "geometry_msgs/msg/Vector3"
    return msg.make(
        "geometry_msgs/msg/Twist",
        linear=msg.make(v3, x=row[0], y=row[1], z=row[2]),
        angular=msg.make(v3, x=row[3], y=row[4], z=row[5]),
    )


def _transform(msg: Messages, row: list[float]) -> Any:
    p = msg.pose(*row)
    return msg.make(
        "geometry_msgs/msg/Transform",
        translation=msg.make("geometry_msgs/msg/Vector3", x=p.position.x, y=p.position.y, z=0.0),
        rotation=p.orientation,
    )


def _robustness_topics(msg: Messages, run: Run, stamps: list[int]) -> list[_Topic]:
    def series(name: str, rho: np.ndarray) -> _Topic:
        vals = [msg.make("std_msgs/msg/Float64", data=float(r)) for r in rho.tolist()]
        return _Topic(name, "std_msgs/msg/Float64", False, list(zip(stamps, vals, strict=True)))

    out: list[_Topic] = []
    if run.whole is not None:
        out.append(series("/stl/robustness", run.whole))
    for i, (_, rho) in enumerate(run.signals):
        out.append(series(f"/stl/robustness/{i}", rho))
    text = "\n".join(f"{i}: {s}" for i, (s, _) in enumerate(run.signals))
    out.append(
        _Topic(
            "/stl/subtasks",
            "std_msgs/msg/String",
            True,
            [(stamps[0], msg.make("std_msgs/msg/String", data=text))],
        )
    )
    return out


# --------------------------------------------------------------------------------------------
# writing


def _latched_qos() -> list[Any]:
    from rosbags.interfaces import (
        Qos,
        QosDurability,
        QosHistory,
        QosLiveliness,
        QosReliability,
        QosTime,
    )

    zero = QosTime(0, 0)
    return [
        Qos(
            QosHistory.KEEP_LAST,
            1,
            QosReliability.RELIABLE,
            QosDurability.TRANSIENT_LOCAL,
            zero,
            zero,
            QosLiveliness.AUTOMATIC,
            zero,
            False,
        )
    ]


def _messages(written: list[_Topic], conns: list[Any]) -> Iterator[tuple[int, Any, Any, str]]:
    """Every message in time order (stable: a topic's order kept at equal stamps)."""
    items = [(ns, i, j, m) for i, tp in enumerate(written) for j, (ns, m) in enumerate(tp.messages)]
    items.sort(key=lambda x: (x[0], x[1], x[2]))
    for ns, i, _, m in items:
        yield ns, conns[i], m, written[i].msgtype


def write_bag(out: Path, fmt: str, items: list[_Topic], *, force: bool = False) -> Path:
    """Write the topics as a rosbag2 at ``out``: a single storage file when ``out`` ends in
    the format's suffix (``.mcap`` / ``.db3``), else a rosbag2 folder (``metadata.yaml``
    beside the storage file).  Staged, then moved into place; an existing ``out`` is
    refused unless ``force`` (and then only a bag file or a rosbag2 folder is replaced)."""
    from rosbags.rosbag2 import StoragePlugin, Writer, WriterError

    single = out.suffix.lower() == SUFFIX[fmt]
    _check_destination(out, single, force)
    plugin = StoragePlugin.MCAP if fmt == "mcap" else StoragePlugin.SQLITE3
    store = typestore()
    parent = out.parent if str(out.parent) else Path(".")
    try:
        stage = Path(tempfile.mkdtemp(prefix=".stlctl-export-", dir=parent))
    except OSError as exc:
        raise StlctlError(f"{out}: cannot write here ({exc.strerror or exc})") from None
    try:
        bag = stage / (out.stem if single else out.name)
        try:
            with Writer(bag, version=BAG_VERSION, storage_plugin=plugin) as writer:
                conns = [
                    writer.add_connection(
                        tp.name,
                        tp.msgtype,
                        typestore=store,
                        offered_qos_profiles=_latched_qos() if tp.latched else (),
                    )
                    for tp in items
                ]
                for ns, conn, m, msgtype in _messages(items, conns):
                    writer.write(conn, ns, store.serialize_cdr(m, msgtype))
        except (WriterError, OSError) as exc:
            raise StlctlError(f"{out}: cannot write the bag ({exc})") from None
        made = bag / f"{bag.name}{SUFFIX[fmt]}" if single else bag
        if out.exists() or out.is_symlink():
            _remove(out)
        os.replace(made, out)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    return out


def _check_destination(out: Path, single: bool, force: bool) -> None:
    if not (out.exists() or out.is_symlink()):
        if not out.parent.is_dir() and str(out.parent):
            raise StlctlError(f"{out}: the folder {out.parent} does not exist")
        return
    if not force:
        raise StlctlError(f"{out} exists; choose another -o, or --force to replace it")
    is_bag_dir = out.is_dir() and (out / "metadata.yaml").is_file()
    is_bag_file = out.is_file() and out.suffix.lower() in (".mcap", ".db3")
    if not (is_bag_dir or is_bag_file):
        raise StlctlError(
            f"{out} exists and is not a bag (a .mcap / .db3 file or a folder with "
            "metadata.yaml); refusing to replace it"
        )


def _remove(p: Path) -> None:
    if p.is_dir() and not p.is_symlink():
        shutil.rmtree(p)
    else:
        p.unlink()


def export(
    source: Path,
    out: Path,
    *,
    fmt: str = "mcap",
    t0_ns: int,
    map_file: Path | None = None,
    force: bool = False,
) -> dict[str, Any]:
    """Write the bag of result folder ``source`` to ``out``; a summary (topics and counts)."""
    run = load_run(source)
    grid = None
    if map_file is None:  # the map `solve` copied beside the trajectory (outputs.map_files)
        beside = trajectory_file(source).parent / "map.yaml"
        map_file = beside if beside.is_file() else None
    if map_file is not None:
        from stlctl.maps import read_map

        grid = read_map(map_file)
    items, notes = topics(run, t0_ns, grid)
    write_bag(out, fmt, items, force=force)
    return {
        "bag": str(out),
        "format": fmt,
        "mission": run.name,
        "robots": [r for r in run.robots if r] or None,
        "t0_ns": int(t0_ns),
        "map": None if map_file is None else str(map_file),
        "duration": float(run.t[-1] - run.t[0]) if len(run.t) else 0.0,
        "topics": {tp.name: {"type": tp.msgtype, "count": len(tp.messages)} for tp in items},
        "notes": notes,
    }


__all__ = ["BAG_VERSION", "FORMATS", "Run", "export", "load_run", "topics", "write_bag"]
