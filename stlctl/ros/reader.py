"""Poses of a recorded run from a ROS 1 or ROS 2 bag (``rosbags.highlevel.AnyReader``: MCAP and
SQLite 3 rosbag2, a single storage file or a folder, and ROS 1 ``.bag``), for ``stlctl check``.

Decisions:

- **Messages read**: ``nav_msgs/Odometry`` and ``geometry_msgs/PoseWithCovarianceStamped``
  (``pose.pose``), ``geometry_msgs/PoseStamped`` (``pose``), and ``tf2_msgs/TFMessage`` on a
  tf topic: the transforms whose ``child_frame_id`` is ``--frame`` (default ``base_link``; a
  team robot ``<robot>/base_link``), taken as the robot's pose in their parent frame (tf
  chains are not composed: record the transform from the world frame, e.g. ground truth).
- **Time**: each message's ``header.stamp`` (the time of the pose, not of the recording);
  when every stamp of a topic is zero (a node that leaves it unset), the bag's receive times.
  Messages are ordered by stamp; a repeated stamp keeps the first message.  ``t = 0`` is the
  first message (``--t0 first``) or a stamp given in seconds (``--t0 1767225600.25``):
  earlier messages are dropped and the pose at that instant is interpolated.  A team's
  ``first`` is the latest of its robots' first messages, so that every robot has a pose then.
- **Heading**: the yaw of the orientation quaternion (:func:`stlctl.ros.build.yaw_of`).
- **Resampling**: as for CSV files (:mod:`stlctl.trajio`): uneven stamps are resampled onto
  the mission's tau.  A recorded run's speed is judged over those tau steps (sensor noise
  over 20 ms steps would read as speed).
- **Bad input** (a :class:`~stlctl.errors.TrajectoryError`, exit 2): a bag that cannot be read
  (corrupt or truncated storage), no such topic (the message lists the bag's topics and
  types), a type that is not a pose, a topic with no messages (or no transform for the
  frame), a team without a topic for every robot.
"""

from __future__ import annotations

import contextlib
import struct
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from stlctl.errors import TrajectoryError

POSE_TYPES = {
    "nav_msgs/msg/Odometry": "pose.pose",
    "geometry_msgs/msg/PoseWithCovarianceStamped": "pose.pose",
    "geometry_msgs/msg/PoseStamped": "pose",
    "tf2_msgs/msg/TFMessage": "transforms[child_frame_id == FRAME].transform",
}
"""The message types a run's poses are read from, and where the pose is in each."""
TF_TYPES = ("tf2_msgs/msg/TFMessage",)
DEFAULT_FRAME = "base_link"


@dataclass(frozen=True)
class Poses:
    """One topic's poses: ``stamps`` ns (increasing), ``xy (N, 2)``, ``yaw (N,)``."""

    topic: str
    msgtype: str
    stamps: np.ndarray
    xy: np.ndarray
    yaw: np.ndarray
    notes: tuple[str, ...] = ()


def _bag_error(name: str, exc: BaseException) -> TrajectoryError:
    text = " ".join(str(a) for a in exc.args) or type(exc).__name__
    return TrajectoryError(
        f"{name}: cannot be read as a ROS bag (corrupt or truncated?): {text}; expected a "
        "rosbag2 folder, a .mcap or .db3 file, or a ROS 1 .bag"
    )


def _salvage(path: Path) -> Any:
    """An MCAP file or a ROS 1 bag that ends early, read up to its cut
    (:mod:`stlctl.ros.salvage`), or ``None`` when it is not one (or nothing complete is left
    in it)."""
    if not path.is_file():
        return None
    from stlctl.ros.salvage import SalvagedMcap, SalvagedRos1

    kind = {".mcap": SalvagedMcap, ".bag": SalvagedRos1}.get(_storage_suffix(path))
    if kind is None:
        return None
    try:
        got = kind(path)
    except Exception:  # not such a file at all, or unreadable: the reader's own error stands
        return None
    return got if got.messages_ else None


def _storage_suffix(path: Path) -> str:
    """``.mcap``, ``.db3`` or ``.bag`` of a storage file; a recording still open (``ros2 bag``
    and ``rosbag record`` write ``NAME.bag.active`` / ``NAME.mcap.active`` until they stop)
    has the suffix before ``.active``."""
    p = path.with_suffix("") if path.suffix.lower() == ".active" else path
    return p.suffix.lower()


def _topic_list(reader: Any) -> str:
    rows = [
        f"{name} ({info.msgtype or 'mixed types'}, {info.msgcount} messages)"
        for name, info in sorted(reader.topics.items())
    ]
    return "; ".join(rows) if rows else "none"


def read_topics(
    path: Path, topics: Mapping[str, str | None], frames: Mapping[str, str]
) -> dict[str, Poses]:
    """The poses of each ``key -> topic`` (``None``: the bag's one pose topic) in one pass
    over the bag; ``frames[key]`` is the tf child frame for a tf topic."""
    from rosbags.highlevel import AnyReader

    name = str(path)
    if not path.exists():
        raise TrajectoryError(f"{name}: no such file or folder; expected a ROS bag")
    from stlctl.ros import lone_storage

    if path.is_dir() and (lone := lone_storage(path)) is not None:
        path = lone  # a rosbag2 folder whose recording stopped before metadata.yaml
    notes: tuple[str, ...] = ()
    try:
        if path.suffix.lower() == ".active":  # rosbags reads by suffix: a recording still open
            raise ValueError("a recording that was not closed (.active)")
        reader: Any = AnyReader([path])
        reader.open()
    except FileNotFoundError as exc:
        raise TrajectoryError(f"{name}: {exc}") from None
    except Exception as exc:  # the library's errors for any broken storage (input, not a bug)
        reader = _salvage(path)
        if reader is None:
            raise _bag_error(name, exc) from None
        notes = (reader.note,)
    try:
        chosen = {k: _connections(reader, name, k, tp) for k, tp in topics.items()}
        got = _read(reader, name, chosen, frames)
        return {k: replace(p, notes=(*notes, *p.notes)) for k, p in got.items()}
    finally:
        with contextlib.suppress(Exception):  # closing a broken file after its error
            reader.close()


def _connections(reader: Any, name: str, key: str, topic: str | None) -> tuple[str, str, list]:
    """``(topic, msgtype, connections)`` of the topic wanted (checked)."""
    infos = reader.topics
    who = f" for robot {key}" if key else ""
    if topic is None:
        candidates = [
            t for t, i in infos.items() if i.msgtype in POSE_TYPES and i.msgtype not in TF_TYPES
        ]
        if len(candidates) != 1:
            raise TrajectoryError(
                f"{name}: --topic is needed{who} ("
                + (
                    f"{len(candidates)} pose topics"
                    if candidates
                    else "no Odometry / PoseStamped / PoseWithCovarianceStamped topic"
                )
                + f"); the bag's topics: {_topic_list(reader)}"
            )
        topic = candidates[0]
    if topic not in infos:
        raise TrajectoryError(
            f"{name}: no topic {topic!r}{who}; the bag's topics: {_topic_list(reader)}"
        )
    info = infos[topic]
    if info.msgtype not in POSE_TYPES:
        raise TrajectoryError(
            f"{name}: topic {topic!r} is {info.msgtype or 'of mixed types'}, not a pose; "
            "expected nav_msgs/Odometry, geometry_msgs/PoseStamped, "
            "geometry_msgs/PoseWithCovarianceStamped or tf2_msgs/TFMessage (with --frame)"
        )
    if info.msgcount == 0:
        raise TrajectoryError(f"{name}: topic {topic!r}{who} has no messages")
    return topic, info.msgtype, list(info.connections)


def _read(
    reader: Any, name: str, chosen: Mapping[str, tuple[str, str, list]], frames: Mapping[str, str]
) -> dict[str, Poses]:
    by_conn: dict[int, list[str]] = {}
    conns: list[Any] = []
    for key, (_, _, cs) in chosen.items():
        for c in cs:
            if id(c) not in by_conn:
                by_conn[id(c)] = []
                conns.append(c)
            by_conn[id(c)].append(key)
    rows: dict[str, list[tuple[int, int, float, float, float, float, float, float]]] = {
        k: [] for k in chosen
    }
    fast = {id(c): _fast_kind(reader, c) for c in conns}
    try:
        for conn, logtime, raw in reader.messages(connections=conns):
            kind = fast[id(conn)]
            got = _cdr_pose(raw, kind, logtime) if kind is not None else None
            if got is not None:
                for key in by_conn[id(conn)]:
                    rows[key].append(got)
                continue
            msg = reader.deserialize(raw, conn.msgtype)
            for key in by_conn[id(conn)]:
                rows[key].extend(_poses_of(msg, conn.msgtype, frames.get(key), logtime))
    except Exception as exc:  # a message the storage cannot give back (input, not a bug)
        raise _bag_error(name, exc) from None
    return {k: _poses(name, k, *chosen[k][:2], rows[k], frames.get(k)) for k in chosen}


_STANDARD: dict[str, Any] = {}


def _fast_kind(reader: Any, conn: Any) -> str | None:
    """``"odom"`` or ``"pose"`` when a ROS 2 connection's type is the standard definition of
    Odometry / PoseStamped / PoseWithCovarianceStamped (read by :func:`_cdr_pose`), else
    ``None`` (deserialized by ``rosbags``: ROS 1, tf, another definition of the name)."""
    if not reader.is2 or conn.msgtype not in POSE_TYPES or conn.msgtype in TF_TYPES:
        return None
    if not _STANDARD:
        from stlctl.ros.build import typestore

        _STANDARD["store"] = typestore()
    std, own = _STANDARD["store"], reader.typestore
    for typ in (conn.msgtype, "std_msgs/msg/Header", "geometry_msgs/msg/Pose"):
        if typ not in own.fielddefs or own.fielddefs[typ] != std.fielddefs.get(typ):
            return None
    return "odom" if conn.msgtype == "nav_msgs/msg/Odometry" else "pose"


def _cdr_pose(raw: bytes | memoryview, kind: str, logtime: int) -> tuple | None:
    """The stamp and pose of a little-endian CDR Odometry (``kind`` ``"odom"``) or PoseStamped
    / PoseWithCovarianceStamped (``"pose"``, the pose comes first in both) without building the
    message: header (stamp, frame_id), for Odometry child_frame_id, then the Pose's seven
    doubles (8-aligned from the payload's start).  ``None`` for big-endian data or a message
    too short (then ``rosbags`` deserializes it and says what is wrong)."""
    if len(raw) < 16 or raw[1] != 1:  # encapsulation CDR_LE
        return None
    try:
        sec, nsec, n = _HEAD.unpack_from(raw, 4)
        off = 16 + n  # payload offsets count from byte 4
        if kind == "odom":
            off += -(off - 4) % 4
            (n2,) = _U32.unpack_from(raw, off)
            off += 4 + n2
        off += -(off - 4) % 8
        x, y, _z, qx, qy, qz, qw = _POSE.unpack_from(raw, off)
    except struct.error:
        return None
    return (sec * 1_000_000_000 + nsec, logtime, x, y, qx, qy, qz, qw)


_HEAD = struct.Struct("<iII")
_U32 = struct.Struct("<I")
_POSE = struct.Struct("<7d")


def _poses_of(msg: Any, msgtype: str, frame: str | None, logtime: int) -> list[tuple]:
    """``(stamp ns, log ns, x, y, qx, qy, qz, qw)`` of the pose(s) in one message."""
    if msgtype in TF_TYPES:
        out = []
        for tr in msg.transforms:
            if tr.child_frame_id.lstrip("/") == (frame or DEFAULT_FRAME).lstrip("/"):
                s, p, q = tr.header.stamp, tr.transform.translation, tr.transform.rotation
                out.append((_ns(s), logtime, p.x, p.y, q.x, q.y, q.z, q.w))
        return out
    pose = msg.pose.pose if POSE_TYPES[msgtype] == "pose.pose" else msg.pose
    p, q = pose.position, pose.orientation
    return [(_ns(msg.header.stamp), logtime, p.x, p.y, q.x, q.y, q.z, q.w)]


def _ns(stamp: Any) -> int:
    sec = getattr(stamp, "sec", None)
    if sec is None:  # ROS 1 time
        return int(stamp.secs) * 1_000_000_000 + int(stamp.nsecs)
    return int(sec) * 1_000_000_000 + int(stamp.nanosec)


def _poses(
    name: str, key: str, topic: str, msgtype: str, rows: list[tuple], frame: str | None
) -> Poses:
    from stlctl.ros.build import yaw_of

    who = f" (robot {key})" if key else ""
    if not rows:
        child = frame or DEFAULT_FRAME
        raise TrajectoryError(
            f"{name}: topic {topic!r}{who} has no transform with child frame {child!r}; "
            "name the robot's frame with --frame"
        )
    a = np.asarray(rows, dtype=float)
    stamps = np.asarray([r[0] for r in rows], dtype=np.int64)
    notes: list[str] = []
    if not stamps.any():
        stamps = np.asarray([r[1] for r in rows], dtype=np.int64)
        notes.append(f"{topic}: every header stamp is zero; the bag's receive times are used")
    order = np.argsort(stamps, kind="stable")
    stamps, a = stamps[order], a[order]
    keep = np.concatenate([[True], np.diff(stamps) > 0])
    if not keep.all():
        notes.append(f"{topic}: {int((~keep).sum())} message(s) repeat a stamp; the first kept")
    stamps, a = stamps[keep], a[keep]
    norm = np.sqrt((a[:, 4:8] ** 2).sum(axis=1))
    bad = np.flatnonzero(~np.isfinite(a[:, 2:8]).all(axis=1) | (norm < 1e-9))
    if len(bad):
        raise TrajectoryError(
            f"{name}: topic {topic!r}{who}, message at stamp {stamps[bad[0]] / 1e9:.9f} s: "
            "the pose is not finite or its quaternion is zero"
        )
    q = a[:, 4:8] / norm[:, None]
    yaw = yaw_of(q[:, 0], q[:, 1], q[:, 2], q[:, 3])
    return Poses(topic, msgtype, stamps, a[:, 2:4], yaw, tuple(notes))


# --------------------------------------------------------------------------------------------
# onto check's time axis


def parse_t0(text: str | None) -> float | None:
    """``--t0`` for a bag (:func:`stlctl.trajio.shift.parse_t0`): ``first`` or not given ->
    ``None``; else the stamp in seconds (the bag's clock, e.g. epoch seconds) that is ``t = 0``."""
    from stlctl.trajio.shift import parse_t0 as parse_shift

    t0 = None if text is None else parse_shift(text)
    return None if t0 is None or t0 == "first" else float(t0)


def shifted(poses: Poses, t0_ns: int, name: str) -> tuple[np.ndarray, np.ndarray]:
    """``(t (N,) s from t0, states (N, 3))``; samples before ``t0`` dropped, the pose at
    ``t0`` interpolated (the heading unwrapped) when it falls between two messages."""
    t = (poses.stamps - int(t0_ns)) / 1e9
    th = np.unwrap(poses.yaw)
    states = np.column_stack([poses.xy, th])
    if t[0] > 1e-9:
        raise TrajectoryError(
            f"{name}: topic {poses.topic!r} starts {t[0]:.6g} s after --t0; expected "
            "--t0 at or after its first message"
        )
    after = np.flatnonzero(t >= -1e-9)
    if len(after) == 0:
        raise TrajectoryError(
            f"{name}: topic {poses.topic!r} ends {-t[-1]:.6g} s before --t0; nothing to judge"
        )
    i = int(after[0])
    if abs(t[i]) <= 1e-9:
        t_out, s_out = t[i:].copy(), states[i:].copy()
        t_out[0] = 0.0
    else:
        w = -t[i - 1] / (t[i] - t[i - 1])
        s0 = states[i - 1] + w * (states[i] - states[i - 1])
        t_out, s_out = np.concatenate([[0.0], t[i:]]), np.vstack([s0, states[i:]])
    return t_out, s_out


def first_ns(poses: Sequence[Poses], t0: float | None) -> int:
    """The stamp of ``t = 0``: ``t0`` seconds, or the latest first message of ``poses``."""
    if t0 is not None:
        return round(t0 * 1e9)
    return max(int(p.stamps[0]) for p in poses)


def epoch_text(ns: int) -> str:
    """A stamp for notes: ISO UTC when it looks like wall time, else seconds."""
    from datetime import UTC, datetime

    if ns > 946_684_800 * 10**9:  # after 2000: wall-clock time
        return datetime.fromtimestamp(ns / 1e9, tz=UTC).isoformat(timespec="milliseconds")
    return f"{ns / 1e9:.9g} s"


__all__ = [
    "DEFAULT_FRAME",
    "POSE_TYPES",
    "Poses",
    "epoch_text",
    "first_ns",
    "parse_t0",
    "read_topics",
    "shifted",
]
