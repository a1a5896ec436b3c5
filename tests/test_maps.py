"""Occupancy-grid maps (ROS map_server / nav2 format) -> polygon obstacles (stlctl.maps)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from PIL import Image
from shapely.geometry import box

from stlctl.errors import MissionError
from stlctl.maps import grid_polygons, read_map, without_holes
from stlctl.mission import load_mission, load_mission_file, mission_to_dict

ROOT = Path(__file__).resolve().parents[1]


def cell_union(mask: np.ndarray, res: float, origin: tuple[float, float] = (0.0, 0.0)) -> object:
    """The exact union of the True cells (row 0 on top), one box per cell."""
    h = mask.shape[0]
    rows, cols = np.nonzero(mask)
    x0 = origin[0] + cols * res
    y0 = origin[1] + (h - 1 - rows) * res
    return shapely.union_all(shapely.box(x0, y0, x0 + res, y0 + res))


def test_one_cell_is_one_square_grown_by_the_tolerance() -> None:
    mask = np.zeros((5, 5), dtype=bool)
    mask[1, 3] = True  # row 1 from the top: y in [3, 4] at 1 m cells
    exact = grid_polygons(mask, 1.0, tolerance=0)
    assert len(exact) == 1 and exact[0].equals(box(3, 3, 4, 4))
    (grown,) = grid_polygons(mask, 1.0)  # default: half a cell
    assert grown.covers(box(3, 3, 4, 4)) and grown.area == pytest.approx(4.0)


def test_empty_grid_has_no_polygons() -> None:
    assert grid_polygons(np.zeros((4, 6), dtype=bool), 0.05) == []


def test_a_room_of_walls_has_no_holes_and_covers_the_walls() -> None:
    mask = np.zeros((40, 60), dtype=bool)
    mask[:2, :] = mask[-2:, :] = mask[:, :2] = mask[:, -2:] = True
    mask[:, 30] = True  # two rooms: two holes in one polygon
    polys = grid_polygons(mask, 0.1, tolerance=0)
    assert all(not p.interiors for p in polys) and len(polys) >= 3
    union = shapely.union_all(polys)
    assert union.symmetric_difference(cell_union(mask, 0.1)).area < 1e-9


def test_origin_and_yaw_place_the_grid() -> None:
    mask = np.zeros((2, 3), dtype=bool)
    mask[1, 0] = True  # the lower-left cell
    (p,) = grid_polygons(mask, 0.5, origin=(10.0, -2.0, 0.0), tolerance=0)
    assert p.equals(box(10, -2, 10.5, -1.5))
    (r,) = grid_polygons(mask, 0.5, origin=(10.0, -2.0, math.pi / 2), tolerance=0)
    assert r.symmetric_difference(box(9.5, -2, 10, -1.5)).area < 1e-12


def test_clip_keeps_only_what_lies_inside() -> None:
    mask = np.ones((10, 10), dtype=bool)
    polys = grid_polygons(mask, 1.0, clip=box(2, 2, 5, 4))
    assert shapely.union_all(polys).equals(box(2, 2, 5, 4))
    assert grid_polygons(mask, 1.0, clip=box(20, 20, 30, 30)) == []


def test_without_holes_keeps_the_area() -> None:
    ring = box(0, 0, 10, 10).difference(box(2, 2, 4, 4)).difference(box(6, 5, 8, 9))
    pieces = without_holes(ring)
    assert all(not p.interiors for p in pieces)
    assert shapely.union_all(pieces).symmetric_difference(ring).area < 1e-9


@settings(max_examples=60, deadline=None)
@given(arrays(bool, st.tuples(st.integers(1, 14), st.integers(1, 14))), st.sampled_from([0.05, 1]))
def test_polygons_cover_every_obstacle_cell_and_no_far_free_cell(
    mask: np.ndarray, res: float
) -> None:
    polys = grid_polygons(mask, res, tolerance=0)
    if not mask.any():
        assert polys == [] and grid_polygons(mask, res) == []
        return
    exact = cell_union(mask, res)
    assert all(p.is_valid and not p.interiors for p in polys)
    got = shapely.union_all(polys) if polys else shapely.Polygon()
    assert got.symmetric_difference(exact).area < 1e-9 * max(1.0, res * res * mask.size)
    simplified = grid_polygons(mask, res)  # default tolerance: half a cell, grown by it
    cover = shapely.union_all(simplified) if simplified else shapely.Polygon()
    assert cover.buffer(1e-9 * res).covers(exact)
    # nothing reaches much further: simplification error (~ the tolerance) plus a mitre corner
    # (at most twice the tolerance) stays within two cells
    assert cover.difference(exact.buffer(2.0 * res + 1e-9)).area < 1e-12


# --------------------------------------------------------------------------------------------
# map files


def write_map(
    folder: Path,
    pixels: np.ndarray,
    *,
    name: str = "map",
    ext: str = "pgm",
    **meta: object,
) -> Path:
    """A map_server YAML and its image in ``folder``; returns the YAML path."""
    image = folder / f"{name}.{ext}"
    Image.fromarray(pixels).save(image)
    fields = {"image": image.name, "resolution": 0.5, "origin": [0.0, 0.0, 0.0],
              "occupied_thresh": 0.65, "free_thresh": 0.196, "negate": 0, **meta}  # fmt: skip
    text = "".join(f"{k}: {v}\n" for k, v in fields.items())
    path = folder / f"{name}.yaml"
    path.write_text(text)
    return path


PIXELS = np.array(
    [[254, 254, 254, 254], [254, 0, 205, 254], [254, 254, 100, 254]], dtype=np.uint8
)  # free, occupied (0), unknown (205), in between (100, occ 0.61): all but free are obstacles


@pytest.mark.parametrize("ext", ["pgm", "png"])
def test_read_map_marks_occupied_unknown_and_in_between_cells(tmp_path: Path, ext: str) -> None:
    g = read_map(write_map(tmp_path, PIXELS, ext=ext))
    assert g.resolution == 0.5 and g.origin == (0.0, 0.0, 0.0)
    assert g.obstacle.tolist() == [
        [False, False, False, False],
        [False, True, True, False],
        [False, False, True, False],
    ]


def test_negate_swaps_black_and_white(tmp_path: Path) -> None:
    g = read_map(write_map(tmp_path, 254 - PIXELS, negate=1))
    assert g.obstacle[1, 1] and not g.obstacle[0, 0]


def test_rgb_is_averaged_and_scale_mode_reads_alpha_as_unknown(tmp_path: Path) -> None:
    rgba = np.zeros((1, 3, 4), dtype=np.uint8)
    rgba[..., :3] = 254
    rgba[..., 3] = 255
    rgba[0, 1, :3] = (0, 0, 0)
    rgba[0, 2, 3] = 0  # transparent: unknown in scale mode
    g = read_map(write_map(tmp_path, rgba, ext="png", mode="scale"))
    assert g.obstacle.tolist() == [[False, True, True]]
    t = read_map(write_map(tmp_path, rgba, ext="png", name="tri", mode="trinary"))
    assert t.obstacle.tolist() == [[False, True, False]]


def test_raw_mode_reads_values_as_percent(tmp_path: Path) -> None:
    raw = np.array([[0, 10, 50, 100, 255]], dtype=np.uint8)
    g = read_map(write_map(tmp_path, raw, mode="raw", free_thresh=0.2))
    assert g.obstacle.tolist() == [[False, False, True, True, True]]


@pytest.mark.parametrize(
    ("meta", "key", "phrase"),
    [
        ({"resolution": -1}, "resolution", "metres per cell > 0"),
        ({"resolution": "fine"}, "resolution", "finite number"),
        ({"origin": [0, 0, 0, 0]}, "origin", "[x, y, yaw]"),
        ({"free_thresh": 0.9}, "free_thresh", "free_thresh <= occupied_thresh"),
        ({"negate": 2}, "negate", "0 or 1"),
        ({"mode": "fancy"}, "mode", "trinary, scale, raw"),
        ({"image": "none.pgm"}, "image", "no such image file"),
    ],
)
def test_bad_map_files_name_the_file_and_key(
    tmp_path: Path, meta: dict[str, object], key: str, phrase: str
) -> None:
    path = write_map(tmp_path, PIXELS, **meta)
    with pytest.raises(MissionError) as info:
        read_map(path)
    assert info.value.file == str(path) and info.value.path == key
    assert phrase in str(info.value)


def test_a_broken_image_is_a_named_error(tmp_path: Path) -> None:
    path = write_map(tmp_path, PIXELS)
    (tmp_path / "map.pgm").write_bytes(b"not an image")
    with pytest.raises(MissionError, match="not a readable PGM/PNG image"):
        read_map(path)


# --------------------------------------------------------------------------------------------
# missions with an occupancy map


def mission_text(obstacle: str) -> str:
    return (
        "workspace: {box: [0, 0, 10, 6]}\ntau: 0.1\nrobot: {start: [0.5, 0.5, 0]}\n"
        f"obstacles:\n  - {obstacle}\n  - {{box: [8, 4, 9, 5]}}\n"
        "regions: {p1: {box: [8, 1, 9, 2]}}\nspec: F[0,10] p1\n"
    )


def test_mission_map_paths_are_relative_to_the_mission_file(tmp_path: Path) -> None:
    pixels = np.full((12, 20), 254, dtype=np.uint8)  # 10 m x 6 m at 0.5 m
    pixels[2:10, 8:10] = 0  # a wall x in [4, 5], y in [1, 5]
    (tmp_path / "maps").mkdir()
    write_map(tmp_path / "maps", pixels, name="floor")
    m_path = tmp_path / "m.yaml"
    m_path.write_text(mission_text("{occupancy: maps/floor.yaml, tolerance: 0}"))
    m = load_mission_file(m_path)
    assert [o.kind for o in m.obstacles] == ["polygon", "box"]
    assert m.obstacles[0].geom.equals(box(4, 1, 5, 5))
    d = mission_to_dict(m)  # the map written out as its polygons: stands on its own
    assert d["obstacles"][0]["polygon"] and mission_to_dict(load_mission(d)) == d


def test_mission_map_errors_name_the_mission_key_and_the_map(tmp_path: Path) -> None:
    write_map(tmp_path, PIXELS, resolution=0)
    m_path = tmp_path / "m.yaml"
    m_path.write_text(mission_text("{occupancy: map.yaml}"))
    with pytest.raises(MissionError) as info:
        load_mission_file(m_path)
    text = str(info.value)
    assert text.startswith(f"{m_path}:5 at 'obstacles[0].occupancy': map ")
    assert f"{tmp_path / 'map.yaml'} at 'resolution'" in text
    m_path.write_text(mission_text("{occupancy: nowhere.yaml}"))
    with pytest.raises(MissionError, match="no such map file"):
        load_mission_file(m_path)


@pytest.mark.parametrize(
    ("obstacle", "where", "phrase"),
    [
        ("{occupancy: 3}", "obstacles[0].occupancy", "expected a map YAML file name"),
        ("{occupancy: m.yaml, tolerance: -1}", "obstacles[0].tolerance", ">= 0"),
        ("{occupancy: m.yaml, box: [0, 0, 1, 1]}", "obstacles[0]", "exactly one shape key"),
        ("{box: [0, 0, 1, 1], tolerance: 1}", "obstacles[0].tolerance", "unknown key"),
    ],
)
def test_occupancy_key_errors(tmp_path: Path, obstacle: str, where: str, phrase: str) -> None:
    m_path = tmp_path / "m.yaml"
    m_path.write_text(mission_text(obstacle))
    with pytest.raises(MissionError) as info:
        load_mission_file(m_path)
    assert info.value.path == where and phrase in str(info.value)


def test_start_inside_a_map_wall_names_the_map_obstacle(tmp_path: Path) -> None:
    pixels = np.full((12, 20), 254, dtype=np.uint8)
    pixels[-2:, :2] = 0  # the lower-left metre: where the robot starts
    write_map(tmp_path, pixels)
    m_path = tmp_path / "m.yaml"
    m_path.write_text(mission_text("{occupancy: map.yaml}"))
    with pytest.raises(MissionError, match=r"inside obstacles\[0\]"):
        load_mission_file(m_path)


def test_shipped_office_map_is_walls_rooms_and_unknown_store() -> None:
    g = read_map(ROOT / "missions" / "maps" / "office.yml")
    assert g.obstacle.shape == (240, 400) and g.resolution == 0.05
    m = load_mission_file(ROOT / "missions" / "office-map.yaml")
    walls = shapely.union_all([o.geom for o in m.obstacles])
    assert walls.covers(box(0.2, 0.2, 1.9, 1.5))  # the unknown store room is an obstacle
    assert not walls.intersects(shapely.Point(m.robot.start[:2]).buffer(0.5))
    assert all(not o.geom.interiors for o in m.obstacles)


def test_a_map_file_given_as_a_mission_says_what_it_is() -> None:
    with pytest.raises(MissionError, match=r"occupancy-grid map \(map_server YAML\), not a missi"):
        load_mission_file(ROOT / "missions" / "maps" / "office.yml")
