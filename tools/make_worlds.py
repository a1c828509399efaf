#!/usr/bin/env python3
"""Draws the simulator's two floor plans as occupancy maps (ROS map_server YAML + PNG, 0.05 m/px).

    python tools/make_worlds.py [--out knowbot/sim/worlds]

Writes office.png/office.yaml (a university department floor like Sapienza's DIAG: a long corridor
with offices, two laboratories, a meeting room, a kitchenette, a restroom and a storage room on both
sides, and an emergency exit onto a stairwell at its east end) and home.png/home.yaml (hall, kitchen,
living room, bedroom, bathroom). Free space is grey 254, walls (0.15 m thick) 0, the unknown outside the
building (and inside a closed pipe shaft) 205. Deterministic: no randomness, so rerunning it rewrites the
files byte for byte. Wall thickness: the core's wall detection finds the wall directions of these clean
maps reliably with 3-px walls, not with 4-px ones (0.2 m).

The world files next to the maps (office_world.yaml, home_world.yaml) use the same coordinates: map
frame in metres, origin at the image's lower-left corner, x east, y north.
"""
from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

RES = 0.05  # metres per pixel
FREE, OCCUPIED, UNKNOWN = 254, 0, 205
WALL = 0.15  # wall thickness, metres (3 px)

Rect = tuple[float, float, float, float]  # x0, y0, x1, y1 in metres (map frame)


@dataclass(frozen=True)
class Plan:
    """A floor plan: map size, the building's outer shells (filled with wall), the free interiors
    carved out of them (rooms, corridors), the door openings carved through the walls and unknown
    pockets inside the walls."""
    name: str
    width: float
    height: float
    shells: tuple[Rect, ...]
    rooms: tuple[tuple[str, Rect], ...]
    openings: tuple[Rect, ...]
    unknown: tuple[Rect, ...] = ()  # unmapped pockets inside the walls (a shaft)

    def image(self) -> np.ndarray:
        h, w = _px(self.height), _px(self.width)
        a = np.full((h, w), UNKNOWN, np.uint8)
        for r in self.shells:
            _fill(a, r, OCCUPIED)
        for _, r in self.rooms:
            _fill(a, r, FREE)
        for r in self.openings:
            _fill(a, r, FREE)
        for r in self.unknown:
            _fill(a, r, UNKNOWN)
        return a


def _px(v: float) -> int:
    return int(round(v / RES))


def _fill(a: np.ndarray, r: Rect, value: int) -> None:
    x0, y0, x1, y1 = r
    h = a.shape[0]
    a[h - _px(y1):h - _px(y0), _px(x0):_px(x1)] = value


def door_h(x: float, wall_y0: float, width: float) -> Rect:
    """An opening of `width` centred at x through the horizontal wall starting at wall_y0."""
    return (x - width / 2, wall_y0, x + width / 2, wall_y0 + WALL)


def door_v(y: float, wall_x0: float, width: float) -> Rect:
    """An opening of `width` centred at y through the vertical wall starting at wall_x0."""
    return (wall_x0, y - width / 2, wall_x0 + WALL, y + width / 2)


# ---- office: a department floor ---------------------------------------------------------------------
# South rooms y 1.2-7.4, corridor wall 7.4-7.55, corridor 7.55-9.6 (2 m), corridor wall 9.6-9.75, north
# rooms 9.75-16.0; outer walls around x 1.05-42.15, y 1.05-16.15; each partition starts where the room
# west of it ends. The stairwell (x 42.15-44.8, y 6.0-11.2) sits outside the east wall, behind the
# emergency exit (the only opening in the building's outer walls).
S0, S1 = 1.2, 7.4      # south rooms
C0, C1 = S1 + WALL, 9.6  # corridor
N0, N1 = C1 + WALL, 16.0  # north rooms
EAST = 42.0            # inner face of the east wall
SOUTH_X = (1.2, 6.0, 11.0, 19.0, 26.0, 31.0, 38.0, EAST)  # west face of the first room, then east faces
# North side: west of a pipe shaft (x 18.5-19.15: two walls with 0.35 m of unknown between them, as a
# laser never sees inside it) and east of it. The shaft's walls, 0.5 m apart, are the closest parallel
# wall lines of the map, so they set the cell size along x to about 0.5 m (the cell grid splits every
# interval between wall lines into parts of at least the smallest spacing).
NORTH_WEST_X = (1.2, 6.0, 11.0, 16.0, 18.5)
NORTH_EAST_X = (19.0 + WALL, 24.0, 29.0, 35.0, EAST)
SHAFT = (18.5 + WALL, N0, 19.0, N1)


def _row(names: tuple[str, ...], xs: tuple[float, ...], y0: float, y1: float) -> tuple[tuple[str, Rect], ...]:
    """Rooms side by side from west to east: the first from xs[0] to xs[1], each next one from the end of
    the wall after the previous one to the next x."""
    return tuple((n, (xs[0] if k == 0 else xs[k] + WALL, y0, xs[k + 1], y1)) for k, n in enumerate(names))


OFFICE = Plan(
    name="office", width=46.0, height=17.2,
    shells=((1.2 - WALL, 1.2 - WALL, EAST + WALL, N1 + WALL), (EAST, 6.0 - WALL, 44.8 + WALL, 11.2 + WALL)),
    rooms=(
        ("corridor", (1.2, C0, EAST, C1)),
        ("stairwell", (EAST + WALL, 6.0, 44.8, 11.2)),
        *_row(("office1", "office2", "lab1", "meeting_room", "office3", "lab2", "storage"), SOUTH_X, S0, S1),
        *_row(("office4", "office5", "kitchenette", "restroom"), NORTH_WEST_X, N0, N1),
        *_row(("office6", "office7", "office8", "office9"), NORTH_EAST_X, N0, N1),
    ),
    unknown=(SHAFT,),
    openings=(
        # south doors (wall y 7.4-7.55)
        door_h(5.0, S1, 1.0), door_h(10.0, S1, 1.0), door_h(12.6, S1, 1.2), door_h(22.6, S1, 1.2),
        door_h(30.0, S1, 1.0), door_h(32.6, S1, 1.2), door_h(39.2, S1, 0.9),
        # north doors (wall y 9.6-9.75)
        door_h(5.0, C1, 1.0), door_h(10.0, C1, 1.0), door_h(12.6, C1, 1.0), door_h(17.6, C1, 0.9),
        door_h(20.2, C1, 1.0), door_h(25.2, C1, 1.0), door_h(30.2, C1, 1.0), door_h(36.4, C1, 1.0),
        # the emergency exit (east wall x 42.0-42.15), centred at y 8.6
        door_v(8.6, EAST, 1.2),
    ),
)

# ---- home: a flat -----------------------------------------------------------------------------------
# Inside the outer walls x 1.2-13.8, y 1.2-10.8. A hall runs north-south in the middle (x 6.15-8.2);
# west of it the living room (south, y 1.2-6.2) and the kitchen (north, y 6.35-10.8), joined by a door;
# east of it the bedroom (south, y 1.2-6.8) and the bathroom (north, y 6.95-10.8).
HOME = Plan(
    name="home", width=15.0, height=12.0,
    shells=((1.2 - WALL, 1.2 - WALL, 13.8 + WALL, 10.8 + WALL),),
    rooms=(
        ("hall", (6.0 + WALL, 1.2, 8.2, 10.8)),
        ("living_room", (1.2, 1.2, 6.0, 6.2)),
        ("kitchen", (1.2, 6.2 + WALL, 6.0, 10.8)),
        ("bedroom", (8.2 + WALL, 1.2, 13.8, 6.8)),
        ("bathroom", (8.2 + WALL, 6.8 + WALL, 13.8, 10.8)),
    ),
    openings=(
        door_v(4.2, 6.0, 1.0),    # hall - living room
        door_v(8.6, 6.0, 1.0),    # hall - kitchen
        door_h(3.0, 6.2, 0.9),    # kitchen - living room
        door_v(4.0, 8.2, 1.0),    # hall - bedroom
        door_v(8.6, 8.2, 0.9),    # hall - bathroom
    ),
)

PLANS = (OFFICE, HOME)


def write(plan: Plan, out: Path) -> tuple[Path, Path]:
    """Writes <name>.png and <name>.yaml into out; returns their paths."""
    out.mkdir(parents=True, exist_ok=True)
    png, yml = out / f"{plan.name}.png", out / f"{plan.name}.yaml"
    Image.fromarray(plan.image()).save(png, format="PNG", optimize=True)
    yml.write_text(f"image: {png.name}\nresolution: {RES}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n", encoding="utf-8")
    return png, yml


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=str(Path(__file__).resolve().parents[1] / "knowbot" / "sim" / "worlds"),
                    help="output folder (default knowbot/sim/worlds)")
    args = ap.parse_args(argv)
    for plan in PLANS:
        for p in write(plan, Path(args.out)):
            print(p)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
