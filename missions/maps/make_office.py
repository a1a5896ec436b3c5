"""Draw missions/maps/office.pgm: a 20 m x 12 m office floor at 0.05 m per cell.

Run from the repository root: ``python missions/maps/make_office.py``.  The map uses the ROS
map_server colours (0 occupied, 254 free, 205 unknown): outer walls, a corridor along the
middle, four rooms north and three south with 1.2 m doors, desks and a pillar, and one
unmapped corner (unknown, so an obstacle to stlctl).  It writes a binary PGM (P5) with numpy
only, so the map can be regenerated without Pillow.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

RES = 0.05  # metres per cell
W, H = 20.0, 12.0
OCCUPIED, FREE, UNKNOWN = 0, 254, 205


def cells(v: float) -> int:
    return round(v / RES)


def draw() -> np.ndarray:
    """The image, row 0 at the top (y = 12 m), as map_server reads it."""
    img = np.full((cells(H), cells(W)), FREE, dtype=np.uint8)

    def fill(x0: float, y0: float, x1: float, y1: float, value: int = OCCUPIED) -> None:
        """World box [x0, y0, x1, y1] (metres, y up) -> pixels."""
        img[cells(H - y1) : cells(H - y0), cells(x0) : cells(x1)] = value

    t = 0.15  # wall thickness
    for wall in ((0, 0, W, t), (0, H - t, W, H), (0, 0, t, H), (W - t, 0, W, H)):
        fill(*wall)
    # corridor between y = 4.8 and y = 7.2: walls along it, with doors 1.2 m wide
    north_doors = [(2.0, 3.2), (7.0, 8.2), (12.0, 13.2), (16.4, 17.6)]
    south_doors = [(3.0, 4.2), (10.4, 11.6), (16.0, 17.2)]
    for y0, doors in ((7.2, north_doors), (4.8 - t, south_doors)):
        x = 0.0
        for d0, d1 in doors:
            fill(x, y0, d0, y0 + t)
            x = d1
        fill(x, y0, W, y0 + t)
    for x in (5.0, 10.0, 15.0):  # north rooms
        fill(x, 7.2, x + t, H)
    for x in (7.0, 14.0):  # south rooms
        fill(x, 0, x + t, 4.8)
    # furniture: a desk row on the north-west office's wall, a meeting table, a pillar on the
    # corridor's north wall, a diagonal cabinet row (a staircase of cells) in the south-east room;
    # every gap between things is at least 1.05 m (0.6 m for a 0.2 m robot, DESIGN §6)
    fill(t, 9.6, 3.5, 10.3)
    fill(11.4, 9.0, 13.8, 10.4)
    fill(8.9, 6.6, 9.4, 7.2)
    for i in range(40):
        fill(15.5 + i * 0.05, 1.4 + i * 0.05, 15.9 + i * 0.05, 1.5 + i * 0.05)
    # an unmapped store room in the south-west corner: unknown cells
    fill(t, t, 2.0, 1.6, UNKNOWN)
    return img


def main() -> None:
    img = draw()
    out = Path(__file__).with_name("office.pgm")
    h, w = img.shape
    head = f"P5\n# office floor, {RES} m per cell\n{w} {h}\n255\n"
    out.write_bytes(head.encode() + img.tobytes())
    print(f"wrote {out} ({w} x {h} cells)")


if __name__ == "__main__":
    main()
