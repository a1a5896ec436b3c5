"""ROS messages from arrays: a message of any type with its unset fields at their defaults,
stamps, planar poses and headings as quaternions (yaw about z) and back.

The message classes come from a ``rosbags`` typestore (ROS 2 Humble definitions, which every
later distribution reads for the types used here)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

TYPESTORE = "ROS2_HUMBLE"
"""The ``rosbags.typesys.Stores`` member whose message definitions ``export`` writes."""

_NUMPY = {
    "bool": np.bool_,
    "byte": np.uint8,
    "char": np.uint8,
    "int8": np.int8,
    "uint8": np.uint8,
    "int16": np.int16,
    "uint16": np.uint16,
    "int32": np.int32,
    "uint32": np.uint32,
    "int64": np.int64,
    "uint64": np.uint64,
    "float32": np.float32,
    "float64": np.float64,
}


def typestore() -> Any:
    """The typestore ``export`` writes with (``rosbags`` imported here, on first use)."""
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(getattr(Stores, TYPESTORE))


class Messages:
    """Builds messages of a typestore: ``make("geometry_msgs/msg/Point", x=1.0)`` fills every
    field not given with its default (0, ``""``, empty sequences, nested defaults)."""

    def __init__(self, store: Any) -> None:
        self.store = store
        self._defaults: dict[str, dict[str, Any]] = {}

    def make(self, typename: str, **fields: Any) -> Any:
        """A ``typename`` message; ``fields`` set, the others at their defaults."""
        cls = self.store.types[typename]
        values = {k: self._default(d) for k, d in self._fields(typename).items() if k not in fields}
        return cls(**values, **fields)

    def _fields(self, typename: str) -> dict[str, Any]:
        if typename not in self._defaults:
            self._defaults[typename] = dict(self.store.fielddefs[typename][1])
        return self._defaults[typename]

    def _default(self, desc: tuple[Any, Any]) -> Any:
        from rosbags.typesys.base import Nodetype

        kind, sub = desc
        if kind == Nodetype.BASE:
            base = sub[0]
            if base == "string":
                return ""
            if base == "bool":
                return False
            return 0.0 if base.startswith("float") else 0
        if kind == Nodetype.NAME:
            return self.make(sub)
        (ekind, esub), length = sub
        if ekind == Nodetype.BASE and esub[0] in _NUMPY:
            n = length if kind == Nodetype.ARRAY else 0
            return np.zeros(n, dtype=_NUMPY[esub[0]])
        if kind == Nodetype.ARRAY:
            return [self._default((ekind, esub)) for _ in range(length)]
        return []

    # ---------------------------------------------------------------- common pieces

    def time(self, ns: int) -> Any:
        """``builtin_interfaces/Time`` of ``ns`` nanoseconds since the epoch."""
        sec, nanosec = divmod(int(ns), 1_000_000_000)
        return self.make("builtin_interfaces/msg/Time", sec=sec, nanosec=nanosec)

    def header(self, ns: int, frame: str) -> Any:
        return self.make("std_msgs/msg/Header", stamp=self.time(ns), frame_id=frame)

    def pose(self, x: float, y: float, theta: float) -> Any:
        """A ``geometry_msgs/Pose`` at ``(x, y, 0)`` heading ``theta`` (yaw about z)."""
        qz, qw = math.sin(theta / 2.0), math.cos(theta / 2.0)
        return self.make(
            "geometry_msgs/msg/Pose",
            position=self.make("geometry_msgs/msg/Point", x=float(x), y=float(y), z=0.0),
            orientation=self.make(
                "geometry_msgs/msg/Quaternion", x=0.0, y=0.0, z=float(qz), w=float(qw)
            ),
        )

    def point(self, x: float, y: float, z: float = 0.0) -> Any:
        return self.make("geometry_msgs/msg/Point", x=float(x), y=float(y), z=float(z))

    def color(self, rgba: tuple[float, float, float, float]) -> Any:
        r, g, b, a = rgba
        return self.make("std_msgs/msg/ColorRGBA", r=float(r), g=float(g), b=float(b), a=float(a))


def yaw_of(qx: np.ndarray, qy: np.ndarray, qz: np.ndarray, qw: np.ndarray) -> np.ndarray:
    """The heading (rotation about z, in (-pi, pi]) of unit quaternions ``(x, y, z, w)``: the
    yaw of the ZYX Euler angles, ``atan2(2(wz + xy), 1 - 2(y^2 + z^2))``; a robot tilted by
    a slope keeps the heading of its x axis projected on the ground."""
    return np.arctan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))


def stamp_ns(t0_ns: int, t: float) -> int:
    """The stamp of sample time ``t`` (s) after ``t0_ns``, to the nanosecond."""
    return int(t0_ns) + round(float(t) * 1e9)


__all__ = ["TYPESTORE", "Messages", "stamp_ns", "typestore", "yaw_of"]
