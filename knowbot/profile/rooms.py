"""Small room layouts for the spatial-preference experiments, drawn in code (thesis §5.2.2, Fig. 5.7):
offices along a corridor, each with a desk, a chair (where the person sits), a cabinet and a door.

``office_a`` is the thesis's office "to the right"; ``office_b``, next to it, is its mirror image;
``office_c`` is a copy of ``office_a`` further along; ``office_d`` has the same furniture with the
cabinet moved to the other side. :func:`office_row` gives the occupancy grid (walls and furniture
occupied, 5 cm cells, areas per room) and the rooms; :class:`RegionUser` is a simulated user with a
hidden preferred region, placed by the same rule in every room.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from knowbot.profile.cdsr import Target
from knowbot.profile.grid import FREE, OCCUPIED, FloorGrid
from knowbot.profile.transfer import LayoutObject, RoomLayout

RES = 0.05
WALL = 0.2
ROOM_W, ROOM_H = 5.0, 4.0
CORRIDOR = 1.8
ROOMS = ("office_b", "office_a", "office_c", "office_d")


@dataclass
class OfficeRow:
    """The map of the experiments: the grid, each room's layout and the label of the person in it."""
    grid: FloorGrid
    rooms: dict[str, RoomLayout]
    people: dict[str, str]
    bounds: dict[str, tuple[float, float, float, float]] = field(default_factory=dict)

    def person(self, room: str) -> Target:
        o = self.rooms[room].object(self.people[room])
        return Target(o.label, o.x, o.y, o.theta)


def _office_a(x0: float, y0: float, tag: str, *, cabinet_moved: bool = False) -> list[LayoutObject]:
    """The furniture of office A in a room whose interior's lower-left corner is (x0, y0): the desk against
    the east wall facing west, the chair in front of it facing it, the cabinet against the north wall
    near the west corner (or, moved, against the south wall near the east corner), the door in the south
    wall, the person on the chair."""
    objs = [LayoutObject(f"desk_{tag}", "Desk", x0 + 4.6, y0 + 2.6, math.pi, 1.4, 0.7),
            LayoutObject(f"chair_{tag}", "Chair", x0 + 3.8, y0 + 2.6, 0.0, 0.5, 0.5),
            LayoutObject(f"door_{tag}", "Door", x0 + 1.6, y0 - WALL / 2, math.pi / 2, 0.9, WALL)]
    if cabinet_moved:
        objs.append(LayoutObject(f"cabinet_{tag}", "Cabinet", x0 + 3.9, y0 + 0.25, math.pi / 2, 1.0, 0.5))
    else:
        objs.append(LayoutObject(f"cabinet_{tag}", "Cabinet", x0 + 1.0, y0 + 3.75, -math.pi / 2, 1.0, 0.5))
    objs.append(LayoutObject(f"person_{tag}", "Person", x0 + 3.8, y0 + 2.6, None, 0.0, 0.0))
    return objs


def _mirror(objs: list[LayoutObject], axis_x: float, tag: str, old: str) -> list[LayoutObject]:
    out = []
    for o in objs:
        th = None if o.theta is None else math.atan2(math.sin(math.pi - o.theta), math.cos(math.pi - o.theta))
        out.append(LayoutObject(o.label.replace(old, tag), o.concept, 2 * axis_x - o.x, o.y, th, o.width, o.depth))
    return out


def office_row() -> OfficeRow:
    """Four offices in a row on a corridor (the map is 20.8 m x 6.4 m at 5 cm): office_b | office_a |
    office_c | office_d, from west to east."""
    n = len(ROOMS)
    width = WALL + n * (ROOM_W + WALL)
    height = WALL + CORRIDOR + WALL + ROOM_H + WALL
    h, w = int(round(height / RES)), int(round(width / RES))
    st = np.full((h, w), OCCUPIED, np.uint8)
    areas = np.zeros((h, w), np.int32)

    def fill(x0: float, y0: float, x1: float, y1: float, value: int, target: np.ndarray) -> None:
        c0, c1 = int(round(x0 / RES)), int(round(x1 / RES))
        r0, r1 = h - int(round(y1 / RES)), h - int(round(y0 / RES))
        target[r0:r1, c0:c1] = value

    y_room = WALL + CORRIDOR + WALL
    fill(WALL, WALL, width - WALL, WALL + CORRIDOR, FREE, st)
    fill(WALL, WALL, width - WALL, WALL + CORRIDOR, 1, areas)
    rooms: dict[str, RoomLayout] = {}
    people: dict[str, str] = {}
    bounds = {}
    base_a = WALL + (ROOM_W + WALL)  # office_a is the second from the west
    furniture_a = _office_a(base_a, y_room, "a")
    for k, name in enumerate(ROOMS):
        x0 = WALL + k * (ROOM_W + WALL)
        fill(x0, y_room, x0 + ROOM_W, y_room + ROOM_H, FREE, st)
        fill(x0, y_room, x0 + ROOM_W, y_room + ROOM_H, k + 2, areas)
        tag = name.split("_")[1]
        if name == "office_b":  # the mirror image of office_a across their shared wall
            objs = _mirror(furniture_a, base_a - WALL / 2, f"_{tag}", "_a")
        else:
            objs = _office_a(x0, y_room, tag, cabinet_moved=name == "office_d")
        door = next(o for o in objs if o.concept == "Door")
        fill(door.x - door.width / 2, y_room - WALL, door.x + door.width / 2, y_room, FREE, st)
        fill(door.x - door.width / 2, y_room - WALL, door.x + door.width / 2, y_room, k + 2, areas)
        rooms[name] = RoomLayout(name, "Office", objs)
        people[name] = f"person_{tag}"
        bounds[name] = (x0, y_room, x0 + ROOM_W, y_room + ROOM_H)
    grid = FloorGrid(st, RES, (0.0, 0.0), areas, {"corridor": 1, **{r: k + 2 for k, r in enumerate(ROOMS)}})
    furniture = [o for r in rooms.values() for o in r.objects if o.concept not in ("Door", "Person")]
    return OfficeRow(grid.with_footprints(furniture), rooms, people, bounds)


def empty_grid(width: float = 20.0, height: float = 20.0, resolution: float = RES, *, walls: bool = True) -> FloorGrid:
    """A free floor (walls around it when ``walls``): 20 m x 20 m at 5 cm is the benchmark's."""
    h, w = int(round(height / resolution)), int(round(width / resolution))
    st = np.full((h, w), FREE, np.uint8)
    if walls:
        st[:4, :] = st[-4:, :] = OCCUPIED
        st[:, :4] = st[:, -4:] = OCCUPIED
    return FloorGrid(st, resolution)


@dataclass(frozen=True)
class RegionUser:
    """A simulated user whose preferred region is a disk: ``distance`` metres from the object of type
    ``start`` towards the object of type ``toward`` (so it follows the furniture, in a mirror image too),
    of radius ``radius``. Feedback: good inside the disk."""
    name: str
    start: str
    toward: str
    distance: float
    radius: float = 0.5

    def region(self, room: RoomLayout) -> tuple[float, float, float]:
        """(x, y, radius) of the preferred region in a room."""
        a = next(o for o in room.objects if o.concept == self.start)
        b = next(o for o in room.objects if o.concept == self.toward)
        d = math.hypot(b.x - a.x, b.y - a.y)
        return a.x + self.distance * (b.x - a.x) / d, a.y + self.distance * (b.y - a.y) / d, self.radius

    def likes(self, room: RoomLayout, x: float, y: float) -> bool:
        cx, cy, r = self.region(room)
        return math.hypot(x - cx, y - cy) <= r

    def inside(self, room: RoomLayout) -> Any:
        """For :meth:`DensityMap.mass`: which cell centres satisfy the user."""
        cx, cy, r = self.region(room)
        return lambda xs, ys: np.hypot(xs - cx, ys - cy) <= r


USERS = (RegionUser("ann", "Person", "Cabinet", 1.0, 0.6), RegionUser("bob", "Person", "Door", 1.0, 0.6),
         RegionUser("carla", "Cabinet", "Person", 1.3, 0.6), RegionUser("dan", "Door", "Person", 1.6, 0.6))
"""The experiment's users: ann likes the robot a metre from the person towards the cabinet; bob, towards
the door; carla, by the cabinet on the person's side; dan, on the way in from the door."""

