"""How figures look and are written: sizes, limits, colours, :class:`FigureOptions`."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from dataclasses import dataclass

from stlctl.errors import StlctlError

DPI = 120  # PNG resolution: 900 px across a map figure
FORMATS = ("png", "pdf", "svg")
MAP_WIDTH = 5.75  # inches of map for a wide workspace
MAP_HEIGHT = 7.0  # inches of map for a tall one
MAX_CELLS = 1000  # corridor cells drawn at most (evenly spaced; more only saturate the band)
MAX_PAIR_RINGS = 40  # rings drawn per pair label; denser sets are thinned
MAX_TIME_STAMPS = 12  # "t = 12.3 s" labels per map at most
RASTER_ABOVE = 2000  # collections with more items are rasterised in PDF / SVG
CMAP = "viridis"
# Region fills (tab10 without grey) and pair-marker colours for compound labels (Dark2).
REGION_COLOURS = (
    "#1f77b4",
    "#ff7f0e",
    "#2ca02c",
    "#d62728",
    "#9467bd",
    "#8c564b",
    "#e377c2",
    "#bcbd22",
    "#17becf",
)
_PAIR_COLOURS = ("#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d")
_OBSTACLE_FACE = "0.55"
_OBSTACLE_EDGE = "0.25"
_V_COLOUR, _W_COLOUR = "#1f77b4", "#d62728"
_LEGEND_FONT = 8
_DEFAULT_COLOUR_KEYS = ("lines.color", "patch.facecolor")


@contextlib.contextmanager
def drawing_style() -> Iterator[None]:
    """matplotlib's default line and patch colours spelt out rather than as ``"C0"``: every
    line and patch matplotlib makes (each tick mark too) otherwise looks ``"C0"`` up in the
    property cycle, about 15 % of drawing a figure.  The colour stays the same."""
    import matplotlib
    from matplotlib.colors import to_hex

    with matplotlib.rc_context({k: to_hex(matplotlib.rcParams[k]) for k in _DEFAULT_COLOUR_KEYS}):
        yield


@dataclass(frozen=True)
class FigureOptions:
    """How figures are written: ``dpi`` of raster output, ``formats`` (each of
    :data:`FORMATS`), and whether a title names the mission."""

    dpi: int = DPI
    formats: tuple[str, ...] = ("png",)
    title: bool = True

    def __post_init__(self) -> None:
        bad = [f for f in self.formats if f not in FORMATS]
        if bad or not self.formats:
            raise StlctlError(
                f"figure format {', '.join(bad) or '(none)'}: expected a list of "
                f"{', '.join(FORMATS)} (for example png,pdf)"
            )
        if not 20 <= self.dpi <= 1200:
            raise StlctlError(f"figure dpi {self.dpi}: expected 20 .. 1200")


def parse_formats(text: str) -> tuple[str, ...]:
    """``"png,pdf"`` -> ``("png", "pdf")`` (case and spaces ignored, duplicates dropped);
    a :class:`StlctlError` names an unknown format."""
    out = tuple(dict.fromkeys(p.strip().lower().lstrip(".") for p in text.split(",") if p.strip()))
    FigureOptions(formats=out)  # validates
    return out


def ordinal(n: int) -> str:
    """English ordinal of a non-negative integer: 1st, 2nd, 3rd, 4th, 11th, 12th, 21st, 101st."""
    n = int(n)
    if n < 0:
        raise ValueError(f"ordinal of a negative number {n}")
    suffix = "th" if n % 100 in (11, 12, 13) else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"
