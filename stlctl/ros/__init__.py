"""ROS bags without a ROS install (docs/design.md "ROS 2 bags"): ``stlctl export`` writes a
rosbag2 of a result folder, ``stlctl check`` reads a recorded run from a ROS 1 or ROS 2 bag.

Everything here goes through the pure-Python ``rosbags`` library, an optional extra
(``pip install 'stlctl[ros]'``) imported only when a bag is written or read.

Modules: :mod:`~stlctl.ros.deps` (the lazy import and its message), :mod:`~stlctl.ros.build`
(messages from arrays), :mod:`~stlctl.ros.controls` (a robot model's inputs as ``Twist``),
:mod:`~stlctl.ros.scene` (regions, obstacles and a map as ROS messages),
:mod:`~stlctl.ros.writer` (``export``), :mod:`~stlctl.ros.reader` (poses from a bag for
``check``).
"""

from __future__ import annotations

from pathlib import Path

BAG_SUFFIXES = (".mcap", ".db3", ".bag")
"""Storage files read as bags: MCAP and SQLite 3 (rosbag2), ``.bag`` (ROS 1)."""


def is_bag(path: str | Path) -> bool:
    """Whether ``check`` reads ``path`` as a bag: a ``.mcap``, ``.db3`` or ``.bag`` file (or
    one still named ``.active``, a recording never closed), or a rosbag2 folder (one with
    ``metadata.yaml``, or one storage file and no metadata: a recording cut off before
    ``ros2 bag record`` wrote it).  Never raises."""
    if str(path) == "-":
        return False
    p = Path(path)
    if p.suffix.lower() == ".active":  # a recording not closed: NAME.bag.active, NAME.mcap.active
        p = p.with_suffix("")
    if p.suffix.lower() in BAG_SUFFIXES:
        return True
    try:
        return p.is_dir() and ((p / "metadata.yaml").is_file() or lone_storage(p) is not None)
    except OSError:
        return False


def lone_storage(folder: Path) -> Path | None:
    """The one ``.mcap`` / ``.db3`` file of a folder without ``metadata.yaml`` (else None)."""
    if (folder / "metadata.yaml").exists():
        return None
    found = [f for f in folder.iterdir() if f.suffix.lower() in (".mcap", ".db3") and f.is_file()]
    return found[0] if len(found) == 1 else None


__all__ = ["BAG_SUFFIXES", "is_bag", "lone_storage"]
