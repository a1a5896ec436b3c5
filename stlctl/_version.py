"""The version of stlctl (the same as ``pyproject.toml``'s), below every module that reports it."""

__version__ = "0.1.0"
