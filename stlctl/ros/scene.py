"""The mission as ROS messages: regions and obstacles as ``visualization_msgs/MarkerArray``
(what RViz and Foxglove draw) and an occupancy map as ``nav_msgs/OccupancyGrid``.

Every shape is a flat filled marker at ``z = 0`` in frame ``map`` (a polygon as a
``TRIANGLE_LIST`` of its constrained Delaunay triangles, a circle as a thin ``CYLINDER`` of
its exact radius) with its outline as a ``LINE_STRIP``; regions get their name as a
``TEXT_VIEW_FACING`` label and the colours of stlctl's figures.  Marker ``ns`` is
``regions``, ``obstacles`` or ``workspace``; ids count from 0 in each.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import shapely

from stlctl.geometry import Shape
from stlctl.plot.options import REGION_COLOURS  # the figures' colours (no matplotlib)
from stlctl.ros.build import Messages

FRAME = "map"
_OBSTACLE_RGBA = (0.45, 0.45, 0.45, 0.85)
_WORKSPACE_RGBA = (0.1, 0.1, 0.1, 1.0)
_LINE_WIDTH = 0.03  # m
_TEXT_HEIGHT = 0.4  # m
_CIRCLE_HEIGHT = 0.01  # m: a disc


def _rgb(hex_colour: str, alpha: float) -> tuple[float, float, float, float]:
    h = hex_colour.lstrip("#")
    return (int(h[0:2], 16) / 255, int(h[2:4], 16) / 255, int(h[4:6], 16) / 255, alpha)


def _marker(msg: Messages, ns: str, mid: int, kind: int, ns_stamp: int, **fields: Any) -> Any:
    return msg.make(
        "visualization_msgs/msg/Marker",
        header=msg.header(ns_stamp, FRAME),
        ns=ns,
        id=mid,
        type=kind,
        action=0,  # ADD
        frame_locked=False,
        **fields,
    )


def _identity(msg: Messages, z: float = 0.0) -> Any:
    p = msg.pose(0.0, 0.0, 0.0)
    p.position.z = z
    return p


def _triangles(poly: Any) -> np.ndarray:
    """``(T, 3, 2)`` triangles covering a polygon (constrained Delaunay, GEOS)."""
    tri = shapely.constrained_delaunay_triangles(poly)
    parts = shapely.get_parts(tri)
    if len(parts) == 0:
        return np.zeros((0, 3, 2))
    coords = [np.asarray(p.exterior.coords)[:3, :2] for p in parts]
    return np.stack(coords)


def shape_markers(
    msg: Messages,
    shape: Shape,
    ns: str,
    first_id: int,
    rgba: tuple[float, float, float, float],
    stamp: int,
    *,
    outline: tuple[float, float, float, float] | None = None,
) -> list[Any]:
    """A filled marker and its outline for one shape (ids ``first_id``, ``first_id + 1``)."""
    out: list[Any] = []
    if shape.kind == "circle":
        assert shape.center is not None and shape.radius is not None
        cx, cy = shape.center
        d = 2.0 * float(shape.radius)
        out.append(
            _marker(
                msg,
                ns,
                first_id,
                3,  # CYLINDER
                stamp,
                pose=msg.pose(cx, cy, 0.0),
                scale=msg.make("geometry_msgs/msg/Vector3", x=d, y=d, z=_CIRCLE_HEIGHT),
                color=msg.color(rgba),
            )
        )
    else:
        tris = _triangles(shape.geom)
        out.append(
            _marker(
                msg,
                ns,
                first_id,
                11,  # TRIANGLE_LIST
                stamp,
                pose=_identity(msg),
                scale=msg.make("geometry_msgs/msg/Vector3", x=1.0, y=1.0, z=1.0),
                color=msg.color(rgba),
                points=[msg.point(x, y) for x, y in tris.reshape(-1, 2)],
            )
        )
    ring = np.asarray(shape.geom.exterior.coords)[:, :2]
    line = outline if outline is not None else (*rgba[:3], 1.0)
    out.append(
        _marker(
            msg,
            ns,
            first_id + 1,
            4,  # LINE_STRIP
            stamp,
            pose=_identity(msg, 0.005),
            scale=msg.make("geometry_msgs/msg/Vector3", x=_LINE_WIDTH, y=0.0, z=0.0),
            color=msg.color(line),
            points=[msg.point(x, y) for x, y in ring],
        )
    )
    return out


def region_markers(msg: Messages, regions: Mapping[str, Shape], stamp: int) -> Any:
    """``/stl/regions``: each region filled in its figure colour, outlined and named."""
    markers: list[Any] = []
    for i, (name, shape) in enumerate(regions.items()):
        colour = REGION_COLOURS[i % len(REGION_COLOURS)]
        markers += shape_markers(msg, shape, "regions", 3 * i, _rgb(colour, 0.35), stamp)
        c = shape.geom.centroid if shape.center is None else shapely.Point(shape.center)
        text_pose = msg.pose(c.x, c.y, 0.0)
        text_pose.position.z = 0.2
        markers.append(
            _marker(
                msg,
                "regions",
                3 * i + 2,
                9,  # TEXT_VIEW_FACING
                stamp,
                pose=text_pose,
                scale=msg.make("geometry_msgs/msg/Vector3", x=0.0, y=0.0, z=_TEXT_HEIGHT),
                color=msg.color(_rgb(colour, 1.0)),
                text=name,
            )
        )
    return msg.make("visualization_msgs/msg/MarkerArray", markers=markers)


def obstacle_markers(
    msg: Messages, obstacles: Sequence[Shape], workspace: Shape, stamp: int
) -> Any:
    """``/stl/obstacles``: each obstacle filled grey, and the workspace's outline."""
    markers: list[Any] = []
    for j, shape in enumerate(obstacles):
        markers += shape_markers(
            msg, shape, "obstacles", 2 * j, _OBSTACLE_RGBA, stamp, outline=(0.2, 0.2, 0.2, 1.0)
        )
    ring = np.asarray(workspace.geom.exterior.coords)[:, :2]
    markers.append(
        _marker(
            msg,
            "workspace",
            0,
            4,  # LINE_STRIP
            stamp,
            pose=_identity(msg),
            scale=msg.make("geometry_msgs/msg/Vector3", x=2 * _LINE_WIDTH, y=0.0, z=0.0),
            color=msg.color(_WORKSPACE_RGBA),
            points=[msg.point(x, y) for x, y in ring],
        )
    )
    return msg.make("visualization_msgs/msg/MarkerArray", markers=markers)


def occupancy_grid(msg: Messages, grid: Any, stamp: int) -> Any:
    """``/map`` of a :class:`stlctl.maps.OccupancyGrid`: the cells stlctl treats as obstacles
    (occupied, in between and unknown) are 100, the known free ones 0; rows from the origin
    up (the image's rows run from the top down), the origin pose from the map's YAML."""
    obstacle = np.flipud(np.asarray(grid.obstacle, dtype=bool))
    h, w = obstacle.shape
    ox, oy, oyaw = grid.origin
    info = msg.make(
        "nav_msgs/msg/MapMetaData",
        map_load_time=msg.time(stamp),
        resolution=float(grid.resolution),
        width=int(w),
        height=int(h),
        origin=msg.pose(ox, oy, oyaw),
    )
    data = np.where(obstacle, 100, 0).astype(np.int8).ravel()
    return msg.make(
        "nav_msgs/msg/OccupancyGrid", header=msg.header(stamp, FRAME), info=info, data=data
    )


__all__ = ["FRAME", "obstacle_markers", "occupancy_grid", "region_markers", "shape_markers"]
