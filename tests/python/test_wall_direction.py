"""The grid direction on clean maps with thick walls (the lines that cross a thick wall at a shallow
angle, or cross several walls, must not outvote the walls), and on the real maps whose direction is
known."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from knowbot.maps import MetricMap, build_semantic_map

RES = 0.05


def rooms_image(nx: int, ny: int, room: tuple[int, int], wall: int, deg: float, doors: bool) -> np.ndarray:
    """nx x ny rooms of room = (w, h) px with wall-px walls (0), free 254, unknown 205 outside, the layout
    turned deg counter-clockwise on the image; with doors, an 18-px opening in every inner wall."""
    rw, rh = room
    lw, lh = nx * (rw + wall) + wall, ny * (rh + wall) + wall
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    w = math.ceil(abs(lw * c) + abs(lh * s)) + 20
    h = math.ceil(abs(lw * s) + abs(lh * c)) + 20
    rows, cols = np.mgrid[0:h, 0:w]
    x, y = cols + 0.5 - w / 2, rows + 0.5 - h / 2
    ux, uy = c * x - s * y + lw / 2, s * x + c * y + lh / 2  # layout coordinates (rows down)
    inside = (ux >= 0) & (uy >= 0) & (ux < lw) & (uy < lh)
    mx, my = np.mod(ux, rw + wall), np.mod(uy, rh + wall)
    is_wall = (mx < wall) | (my < wall)
    if doors:
        inner = (ux >= wall) & (uy >= wall) & (ux < lw - wall) & (uy < lh - wall)
        opening = ((mx < wall) & (np.abs(my - wall - rh / 2) < 9)) | ((my < wall) & (np.abs(mx - wall - rw / 2) < 9))
        is_wall &= ~(inner & opening)
    img = np.full((h, w), 205, np.uint8)
    img[inside] = np.where(is_wall[inside], 0, 254)
    return img


def _load(tmp_path: Path, img: np.ndarray) -> MetricMap:
    png = tmp_path / "rooms.png"
    Image.fromarray(img).save(png)
    y = tmp_path / "rooms.yaml"
    y.write_text(f"image: rooms.png\nresolution: {RES}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return MetricMap.load(y)


@pytest.mark.parametrize("deg", [0.0, 17.0, -30.0])
@pytest.mark.parametrize("wall", [1, 3, 4, 5])
@pytest.mark.parametrize("layout", ["room", "3x2 rooms"])
def test_grid_follows_thick_walls(tmp_path: Path, layout: str, wall: int, deg: float):
    """A 5 m x 4 m room, or 3 x 2 rooms of 4.5 m x 3.5 m with doors, walls 0.05-0.25 m thick."""
    img = rooms_image(1, 1, (100, 80), wall, deg, False) if layout == "room" else \
        rooms_image(3, 2, (90, 70), wall, deg, True)
    sgm = build_semantic_map(_load(tmp_path, img), automatic=True)
    summary = sgm.summary()
    theta = summary["grid_theta_deg"]  # map frame: counter-clockwise on the image is positive
    assert abs(theta - deg) < 0.5, f"the walls are at {deg} deg, the grid at {theta} deg"
    # The reported wall directions (the Hough evidence, at half and quarter resolution: a degree or so on
    # walls of 4-5 m) are the walls' two directions.
    dirs = summary["wall_directions_deg"]
    assert len(dirs) == 2, dirs
    for d in dirs:
        assert min(abs((d - deg - k * 90 + 90) % 180 - 90) for k in (0, 1)) < 1.5, dirs
    if deg == 0.0:
        assert theta == 0.0
        if layout == "room":  # a wall line on each side wall, within the wall
            us = sorted(o for axis, o, _v, _s in sgm.walls if axis == 0)
            x0 = (img.shape[1] - (100 + 2 * wall)) / 2
            for centre in (x0 + wall / 2, x0 + 100 + 1.5 * wall):
                assert min(abs(u - centre) for u in us) <= wall / 2 + 1.0, (centre, us)


def test_home_walls_need_no_parameter(tmp_path: Path):
    """The home world's grid is axis-aligned with the default parameters (min_wall_length 1 m)."""
    m = MetricMap.load(Path(__file__).resolve().parents[2] / "knowbot" / "sim" / "worlds" / "home.yaml")
    assert build_semantic_map(m).summary()["grid_theta_deg"] == 0.0


@pytest.mark.parametrize("fname, theta", [
    ("thesis/dis-B1-2011-09-27.yaml", -0.950),   # a slightly rotated building
    ("thesis/peccioli.yaml", 0.995),
    ("thesis/intel.png", -0.434),
    ("ipa/Freiburg79_scan.png", -0.442),
    ("ipa/lab_a_scan.png", 0.0),     # thick walls: the grid was at 45 deg
    ("ipa/lab_ipa.png", 0.0),        # a large occupied outside: the grid was at 45 deg
])
def test_grid_direction_on_real_maps(shared_data: Path, fname: str, theta: float):
    p = shared_data / "maps" / fname
    if not p.is_file():
        pytest.skip(f"{p} not found (../shared/data/maps is needed for this test)")
    got = build_semantic_map(MetricMap.load(p), automatic=True).summary()["grid_theta_deg"]
    assert got == pytest.approx(theta, abs=0.02)
