"""stlctl: optimal planning and control under STL specifications (arXiv 2604.24107)."""

__version__ = "0.1.0"
