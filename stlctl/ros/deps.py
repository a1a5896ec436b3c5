"""The optional ``rosbags`` dependency, imported on first use with a clear message."""

from __future__ import annotations

from types import ModuleType

from stlctl.errors import StlctlError

INSTALL_HINT = "pip install 'stlctl[ros]'  (or: pip install 'rosbags>=0.10')"


def require_rosbags(what: str) -> ModuleType:
    """The ``rosbags`` package, or a :class:`StlctlError` (exit 2) saying how to install it;
    ``what`` names the feature that needs it (``"stlctl export"``)."""
    try:
        import rosbags
        import rosbags.rosbag2
        import rosbags.typesys
    except ImportError:
        raise StlctlError(
            f"{what} needs the optional ROS support (the pure-Python 'rosbags' library, no ROS "
            f"install needed): {INSTALL_HINT}"
        ) from None
    return rosbags


__all__ = ["INSTALL_HINT", "require_rosbags"]
