"""Synthetic robot runs written as ROS bags with ``rosbags`` itself (what a robot's recorder
would store): odometry, poses or tf at uneven stamps, in epoch time, with noise."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from stlctl.ros.build import Messages

EPOCH = 1_767_225_600_123_000_000  # 2026-01-01T00:00:00.123Z in ns


def recorded(
    t: np.ndarray,
    states: np.ndarray,
    *,
    rate: float = 50.0,
    jitter: float = 0.25,
    noise: float = 0.001,
    seed: int = 0,
    until: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """A robot's recording of a trajectory: stamps about ``1/rate`` apart (each step off by up
    to ``jitter`` of it), poses interpolated from ``states`` plus Gaussian noise (``noise``
    m, a tenth of it in rad on the heading) -> ``(t (M,), states (M, 3))`` from 0."""
    rng = np.random.default_rng(seed)
    end = float(t[-1] if until is None else until)
    dt = 1.0 / rate
    steps = dt * (1.0 + jitter * rng.uniform(-1.0, 1.0, int(end / dt * 1.5) + 10))
    ts = np.concatenate([[0.0], np.cumsum(steps)])
    ts = np.concatenate([ts[ts < end - 0.25 * dt], [end]])  # the last pose at the end
    th = np.unwrap(states[:, 2])
    out = np.column_stack(
        [np.interp(ts, t, states[:, 0]), np.interp(ts, t, states[:, 1]), np.interp(ts, t, th)]
    )
    out[:, :2] += rng.normal(0.0, noise, (len(ts), 2))
    out[:, 2] += rng.normal(0.0, noise / 10, len(ts))
    return ts, out


def _store(ros1: bool) -> Any:
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
    if ros1 and "tf2_msgs/msg/TFMessage" not in store.types:  # not in rosbags' Noetic set
        store.register(
            get_types_from_msg(
                "geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"
            )
        )
    return store


def _quat(msg: Messages, th: float) -> Any:
    return msg.make(
        "geometry_msgs/msg/Quaternion", x=0.0, y=0.0, z=math.sin(th / 2), w=math.cos(th / 2)
    )


def message(msg: Messages, kind: str, ns: int, row: np.ndarray, frame: str) -> Any:
    """One message of ``kind`` (odom, pose, pose_cov, tf) at stamp ``ns`` for pose ``row``."""
    sec, nsec = divmod(int(ns), 10**9)
    stamp = msg.make("builtin_interfaces/msg/Time", sec=sec, nanosec=nsec)
    header = msg.make("std_msgs/msg/Header", stamp=stamp, frame_id="map")
    pose = msg.make(
        "geometry_msgs/msg/Pose",
        position=msg.make("geometry_msgs/msg/Point", x=float(row[0]), y=float(row[1]), z=0.0),
        orientation=_quat(msg, float(row[2])),
    )
    if kind == "odom":
        return msg.make(
            "nav_msgs/msg/Odometry",
            header=header,
            child_frame_id=frame,
            pose=msg.make("geometry_msgs/msg/PoseWithCovariance", pose=pose),
        )
    if kind == "pose":
        return msg.make("geometry_msgs/msg/PoseStamped", header=header, pose=pose)
    if kind == "pose_cov":
        return msg.make(
            "geometry_msgs/msg/PoseWithCovarianceStamped",
            header=header,
            pose=msg.make("geometry_msgs/msg/PoseWithCovariance", pose=pose),
        )
    assert kind == "tf"
    tr = msg.make(
        "geometry_msgs/msg/TransformStamped",
        header=header,
        child_frame_id=frame,
        transform=msg.make(
            "geometry_msgs/msg/Transform",
            translation=msg.make(
                "geometry_msgs/msg/Vector3", x=float(row[0]), y=float(row[1]), z=0.0
            ),
            rotation=_quat(msg, float(row[2])),
        ),
    )
    odom = msg.make(
        "geometry_msgs/msg/TransformStamped", header=header, child_frame_id="odom_noise"
    )
    return msg.make("tf2_msgs/msg/TFMessage", transforms=[odom, tr])


TYPES = {
    "odom": "nav_msgs/msg/Odometry",
    "pose": "geometry_msgs/msg/PoseStamped",
    "pose_cov": "geometry_msgs/msg/PoseWithCovarianceStamped",
    "tf": "tf2_msgs/msg/TFMessage",
}


def write_bag(
    path: Path,
    runs: dict[str, tuple[np.ndarray, np.ndarray]],
    *,
    kind: str = "odom",
    storage: str = "mcap",
    epoch: int = EPOCH,
    frames: dict[str, str] | None = None,
    empty: tuple[str, ...] = (),
    extra: bool = True,
) -> Path:
    """A bag at ``path`` with topic -> ``(t, states)`` runs (``storage``: mcap, sqlite3 or
    ros1); ``empty`` topics get a connection and no message; ``extra`` adds a ``/cmd_vel``."""
    ros1 = storage == "ros1"
    store = _store(ros1)
    msg = Messages(store)
    if ros1:
        from rosbags.rosbag1 import Writer as W1

        writer: Any = W1(path)
    else:
        from rosbags.rosbag2 import StoragePlugin, Writer

        plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
        folder = path.with_suffix("") if path.suffix in (".mcap", ".db3") else path
        writer = Writer(folder, version=8, storage_plugin=plugin)
    ser = store.serialize_ros1 if ros1 else store.serialize_cdr
    with writer:
        items = []
        for topic, (t, states) in runs.items():
            conn = writer.add_connection(topic, TYPES[kind], typestore=store)
            frame = (frames or {}).get(topic, "base_link")
            for tk, row in zip(t, states, strict=True):
                ns = epoch + round(float(tk) * 1e9)
                items.append((ns, conn, ser(message(msg, kind, ns, row, frame), TYPES[kind])))
        for topic in empty:
            writer.add_connection(topic, TYPES[kind], typestore=store)
        if extra:
            conn = writer.add_connection("/cmd_vel", "geometry_msgs/msg/Twist", typestore=store)
            tw = msg.make("geometry_msgs/msg/Twist")
            items.append((epoch, conn, ser(tw, "geometry_msgs/msg/Twist")))
        items.sort(key=lambda x: x[0])
        for ns, conn, data in items:
            writer.write(conn, ns, data)
    if not ros1 and folder != path:  # a single storage file, as `ros2 bag record` leaves one
        import shutil

        (folder / f"{folder.name}{path.suffix}").rename(path)
        shutil.rmtree(folder)
    return path
