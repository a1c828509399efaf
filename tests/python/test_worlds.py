"""The simulator's worlds (knowbot/sim/worlds: office and home maps, drawn by tools/make_worlds.py, and
their world files) and the office grounding commands (knowbot/experiments/data/office_commands.yaml).

The gold of every command is re-derived here by a geometric checker of its own, written from the
definitions in the commands file's header (plain Python over the world file's poses), including the
margins that keep every decision clear of the thresholds.
"""
from __future__ import annotations

import math
import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

from knowbot.maps import MetricMap, SemanticGridMap, build_semantic_map
from knowbot.world import World, WorldObject

ROOT = Path(__file__).resolve().parents[2]
WORLDS = ROOT / "knowbot" / "sim" / "worlds"
COMMANDS = ROOT / "knowbot" / "experiments" / "data" / "office_commands.yaml"
TOOL = ROOT / "tools" / "make_worlds.py"
NAMES = ("office", "home")
MAP_FILES = ("office.png", "office.yaml", "home.png", "home.yaml")
FREE, OCCUPIED, UNKNOWN = 254, 0, 205

ROOM_CONCEPTS = {"Corridor", "Office", "Laboratory", "MeetingRoom", "Kitchen", "Kitchenette", "Bathroom", "Restroom",
                 "StorageRoom", "Stairwell", "LivingRoom", "Bedroom", "Hall", "DiningRoom"}
OBJECT_CONCEPTS = {"Socket", "Cabinet", "BookCabinet", "FireExtinguisher", "RecycleBin", "Desk", "Chair", "Table",
                   "Printer", "Whiteboard", "Plant", "CoffeeMachine", "Fridge", "Sofa", "Television", "Bed", "Sink",
                   "Toilet", "Bathtub", "Shower", "Lamp", "Oven", "Wardrobe", "Bookshelf", "Microwave", "Radiator",
                   "Computer"}
DOOR_CONCEPTS = {"Door", "EmergencyDoor", "Window"}  # structural elements: the world files' doors entries
WALL_MOUNTED = {"Socket"}  # on a wall under other things: their footprints may overlap

# The room each object was placed in (tools/make_worlds.py's layout; the world files' comments say the same).
OFFICE_OBJECT_ROOMS = {
    "office1": ["desk1", "chair1", "socket1", "cabinet1"],
    "office2": ["desk2", "chair2"],
    "lab1": ["cabinet2", "socket2", "socket3", "desk3", "chair3", "socket4", "desk4", "chair4", "whiteboard1"],
    "meeting_room": ["table1", "chair5", "chair6", "chair7", "chair8", "whiteboard2", "socket5", "plant1"],
    "office3": ["desk5", "chair9", "socket6", "recycle_bin1", "cabinet3"],
    "lab2": ["printer1", "recycle_bin2", "socket7", "desk6", "chair10", "socket8", "fire_extinguisher1", "cabinet4"],
    "storage": ["cabinet5", "cabinet6"],
    "office4": ["desk7", "chair11", "plant2"],
    "office5": ["desk8", "chair12", "socket9"],
    "kitchenette": [
        "microwave1", "coffee_machine1", "socket10", "sink1", "fridge1", "table2", "chair13", "chair14",
        "recycle_bin3", "socket11",
    ],
    "restroom": ["toilet1", "sink2"],
    "office6": ["desk9", "chair15", "socket12", "recycle_bin4", "plant3"],
    "office7": ["desk10", "chair16"],
    "office8": ["desk11", "chair17"],
    "office9": ["desk12", "chair18", "book_cabinet1", "plant4"],
    "corridor": [
        "fire_extinguisher2", "plant5", "printer2", "recycle_bin5", "fire_extinguisher3", "recycle_bin6", "socket13",
        "fire_extinguisher4",
    ],
}
HOME_OBJECT_ROOMS = {
    "kitchen": ["fridge1", "oven1", "sink1", "microwave1", "socket1", "table1", "chair1", "chair2", "recycle_bin1"],
    "living_room": ["television1", "sofa1", "table2", "lamp1", "bookshelf1", "plant1", "socket2"],
    "bedroom": ["bed1", "wardrobe1", "lamp2", "chair3", "socket3"],
    "bathroom": ["toilet1", "sink2", "bathtub1"],
    "hall": ["plant2"],
}
PEOPLE_ROOMS = {
    "luca": "office1",
    "giulia": "lab1",
    "marco": "lab1",
    "sara": "meeting_room",
    "paolo": "corridor",
    "anna": "corridor",
    "davide": "kitchenette",
    "elena": "office6",
    "franco": "lab2",
    "chiara": "office9",
    "mario": "living_room",
    "lucia": "kitchen",
    "nonna": "bedroom",
}
# The logical form of each command, as its gold was written: Concept rel Concept rel ... [in ROOM], nesting
# to the right; rel is next, near, far, not_next, nearest, furthest, front, behind, left, right or in; a room
# is a room label or a room concept.
FORMS = {
    "go to the socket near the emergency door": "Socket near EmergencyDoor",
    "take me to the fire extinguisher close to the emergency exit": "FireExtinguisher near EmergencyDoor",
    "reach the plug nearest to the emergency door": "Socket nearest EmergencyDoor",
    "the extinguisher furthest from the emergency door": "FireExtinguisher furthest EmergencyDoor",
    "the socket on the left of the cabinet in lab 1": "Socket left Cabinet in lab1",
    "go to the plug to the right of the cabinet in lab1": "Socket right Cabinet in lab1",
    "move near the socket next to the desk in office 1": "Socket next Desk in office1",
    "go to the whiteboard in the lab": "Whiteboard in Laboratory",
    "the socket on the left of the whiteboard in the meeting room": "Socket left Whiteboard in meeting_room",
    "go to the chair behind the table in the meeting room": "Chair behind Table in meeting_room",
    "move to the chair in front of the table in the meeting room": "Chair front Table in meeting_room",
    "the chair on the left of the table in the meeting room": "Chair left Table in meeting_room",
    "reach the chair to the right of the meeting room table": "Chair right Table in meeting_room",
    "take me to the chair in front of the whiteboard in the meeting room":
        "Chair front Whiteboard in meeting_room",
    "the plant in the meeting room": "Plant in meeting_room",
    "the socket next to the coffee machine": "Socket next CoffeeMachine",
    "go to the sink beside the coffee machine": "Sink near CoffeeMachine",
    "take me to the trash can in the kitchenette": "RecycleBin in kitchenette",
    "the sink far from the coffee machine": "Sink far CoffeeMachine",
    "the recycle bin on the left of the desk next to the window": "RecycleBin left Desk next Window",
    "go to the desk next to the window": "Desk next Window",
    "the plug next to the desk beside the window": "Socket next Desk near Window",
    "reach the recycle bin next to the printer in lab 2": "RecycleBin next Printer in lab2",
    "go to the bin closest to the printer in the lab": "RecycleBin nearest Printer in Laboratory",
    "the socket on the left of the printer in lab 2": "Socket left Printer in lab2",
    "take me to the fire extinguisher in lab 2": "FireExtinguisher in lab2",
    "go to the cabinet closest to the emergency door": "Cabinet nearest EmergencyDoor",
    "the cabinet furthest from the emergency exit": "Cabinet furthest EmergencyDoor",
    "the cabinet near the window": "Cabinet near Window",
    "the extinguisher near the plant in the corridor": "FireExtinguisher near Plant in corridor",
    "move near the bin next to the printer in the corridor": "RecycleBin next Printer in corridor",
    "the bin to the right of the desk in office 6": "RecycleBin right Desk in office6",
    "go to the bookcase behind the desk in office 9": "BookCabinet behind Desk in office9",
    "the desk in front of the book cabinet": "Desk front BookCabinet",
    "the chair in front of the desk in front of the bookcase": "Chair front Desk front BookCabinet",
    "reach the plant close to the desk in office 4": "Plant near Desk in office4",
    "go to the printer that is not next to the bin in lab 2": "Printer not_next RecycleBin in lab2",
    "the plug next to the desk in office 5": "Socket next Desk in office5",
    "the chair behind the table in the kitchenette": "Chair behind Table in kitchenette",
    "take me to the chair in front of the desk next to the window": "Chair front Desk next Window",
    "the chair in front of the desk near the plant in office 4": "Chair front Desk near Plant in office4",
    "the plug furthest from the coffee machine": "Socket furthest CoffeeMachine",
    "go to the bin closest to the coffee machine": "RecycleBin nearest CoffeeMachine",
    "the fire extinguisher closest to the printer in lab 2": "FireExtinguisher nearest Printer in lab2",
    "reach the extinguisher nearest to the bookcase": "FireExtinguisher nearest BookCabinet",
    "the window near the desk in office 8": "Window near Desk in office8",
    "the sink next to the toilet": "Sink next Toilet",
    "go to the sink not next to the toilet": "Sink not_next Toilet",
    "the socket near the printer": "Socket near Printer",
    "the whiteboard near a socket": "Whiteboard near Socket",
    "go to the socket near the cabinet in lab 1": "Socket near Cabinet in lab1",
    "a plug close to a desk": "Socket near Desk",
    "take me to the cabinet in the storage room": "Cabinet in storage",
    "go to the desk in lab 1": "Desk in lab1",
    "the fire extinguisher in the corridor": "FireExtinguisher in corridor",
    "the plug in the kitchenette": "Socket in kitchenette",
    "the chair in front of a desk in lab 1": "Chair front Desk in lab1",
    "reach the extinguisher far from the emergency door": "FireExtinguisher far EmergencyDoor",
    "the chair close to the table in the meeting room": "Chair near Table in meeting_room",
    "the socket in lab 2": "Socket in lab2",
    "a socket in a laboratory": "Socket in Laboratory",
    "the desk next to a socket": "Desk next Socket",
    "move near the cabinet in the lab": "Cabinet in Laboratory",
    "the bin next to the printer": "RecycleBin next Printer",
    "the plant in an office": "Plant in Office",
    "the chair in front of a desk next to a socket": "Chair front Desk next Socket",
    "the recycle bin near a desk": "RecycleBin near Desk",
    "the window not next to the desk in office 3": "Window not_next Desk in office3",
    "the socket far from the coffee machine": "Socket far CoffeeMachine",
    "go to the printer near a bin": "Printer near RecycleBin",
    "the chair in the kitchenette": "Chair in kitchenette",
    "take me to the trash can in the corridor": "RecycleBin in corridor",
    "a plug beside a cabinet": "Socket near Cabinet",
    "the chair behind a table": "Chair behind Table",
    "the bin in an office": "RecycleBin in Office",
    "go to a chair in the meeting room": "Chair in meeting_room",
    "the socket next to a desk in an office": "Socket next Desk in Office",
    "the chair in front of a desk in an office": "Chair front Desk in Office",
}


# ---- fixtures ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module", params=NAMES)
def name(request: pytest.FixtureRequest) -> str:
    return request.param


def _world(name: str) -> World:
    return World.load(WORLDS / f"{name}_world.yaml")


def _map(name: str) -> MetricMap:
    return MetricMap.load(WORLDS / f"{name}.yaml")


@pytest.fixture(scope="module")
def built() -> dict[str, SemanticGridMap]:
    return {n: build_semantic_map(_map(n), _world(n)) for n in NAMES}


def _footprint(o: WorldObject, shrink: float = 0.0) -> list[tuple[float, float]]:
    """The object's W x D rectangle (front along theta), corners in order, each side shrunk by `shrink`."""
    fx, fy = math.cos(o.theta), math.sin(o.theta)
    lx, ly = -fy, fx
    hd, hw = o.depth / 2 - shrink, o.width / 2 - shrink
    return [(o.x + a * fx * hd + b * lx * hw, o.y + a * fy * hd + b * ly * hw)
            for a, b in ((1, 1), (1, -1), (-1, -1), (-1, 1))]


def _overlap(p: list[tuple[float, float]], q: list[tuple[float, float]]) -> bool:
    """Do two convex quadrilaterals overlap (separating axis theorem; touching is not overlapping)?"""
    for poly in (p, q):
        for i in range(4):
            (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % 4]
            nx, ny = y1 - y0, x0 - x1
            a = [nx * x + ny * y for x, y in p]
            b = [nx * x + ny * y for x, y in q]
            if max(a) <= min(b) + 1e-9 or max(b) <= min(a) + 1e-9:
                return False
    return True


def _inside(poly: list[tuple[float, float]], x: float, y: float) -> bool:
    signs = [(bx - ax) * (y - ay) - (by - ay) * (x - ax) for (ax, ay), (bx, by) in zip(poly, poly[1:] + poly[:1])]
    return all(s > 0 for s in signs) or all(s < 0 for s in signs)


def _expected_rooms(name: str) -> dict[str, str]:
    rooms = OFFICE_OBJECT_ROOMS if name == "office" else HOME_OBJECT_ROOMS
    return {label: room for room, labels in rooms.items() for label in labels}


# ---- (a) the maps and the world files ---------------------------------------------------------------
def test_worlds_load_and_validate(name: str):
    world = _world(name)
    assert world.map == WORLDS / f"{name}.yaml"
    world.validate_against(_map(name))  # tags, people, robot in free space; everything inside the map


def test_map_files(name: str):
    data = yaml.safe_load((WORLDS / f"{name}.yaml").read_text())
    assert data == {"image": f"{name}.png", "resolution": 0.05, "origin": [0.0, 0.0, 0.0], "negate": 0,
                    "occupied_thresh": 0.65, "free_thresh": 0.196}
    png = WORLDS / f"{name}.png"
    assert png.stat().st_size < 4096, "the PNG should stay small"
    a = np.asarray(Image.open(png))
    assert a.ndim == 2 and a.dtype == np.uint8
    assert set(np.unique(a).tolist()) == {FREE, OCCUPIED, UNKNOWN}
    # The building is closed: no free pixel touches the unknown outside (4-neighbourhood), and the
    # image border is unknown.
    free, unknown = a == FREE, a == UNKNOWN
    assert unknown[0].all() and unknown[-1].all() and unknown[:, 0].all() and unknown[:, -1].all()
    touch = ((free[1:] & unknown[:-1]).any() or (free[:-1] & unknown[1:]).any()
             or (free[:, 1:] & unknown[:, :-1]).any() or (free[:, :-1] & unknown[:, 1:]).any())
    assert not touch, "free space leaks into the unknown outside"
    m = _map(name)
    assert m.classification_report["mode"] in ("auto", "trinary")
    h, w = a.shape
    if name == "office":
        assert 40 <= w * 0.05 <= 50 and 15 <= h * 0.05 <= 20


def test_walls_are_thick(name: str):
    """Walls are 0.15-0.2 m thick (3-4 px): along every row and column, each run of wall pixels between
    two free pixels is 3 or 4 pixels long (across a wall), or at least 1 m long (along a wall, between two
    door openings)."""
    a = np.asarray(Image.open(WORLDS / f"{name}.png"))
    runs = Counter()
    for line in list(a) + list(a.T):
        s = "".join("f" if v == FREE else "o" if v == OCCUPIED else "u" for v in line)
        for m in re.finditer(r"(?<=f)o+(?=f)", s):
            runs[len(m.group())] += 1
    assert runs[3] + runs[4] > 100 and all(n in (3, 4) or n >= 20 for n in runs), runs


def test_doors_fit_their_openings(name: str):
    """Each door lies in a wall opening of its width (within 0.1 m), and its theta crosses the wall; each
    window lies in an outer wall, its theta pointing into the room."""
    m, world = _map(name), _world(name)
    for d in world.doors:
        ax, ay = -math.sin(d.theta), math.cos(d.theta)  # across the opening
        px, py = math.cos(d.theta), math.sin(d.theta)  # the direction of passage
        if d.concept == "Window":
            assert m.state_at(d.x, d.y) == "occupied", d.label
            for s in (-1, 1):
                assert m.state_at(d.x + s * ax * (d.width / 2), d.y + s * ay * (d.width / 2)) == "occupied", d.label
            assert m.state_at(d.x + px * 0.3, d.y + py * 0.3) == "free", d.label
            assert m.state_at(d.x - px * 0.3, d.y - py * 0.3) == "unknown", d.label
            continue
        assert 0.9 <= d.width <= 1.2, d.label
        assert m.state_at(d.x, d.y) == "free", d.label
        for s in (-1, 1):
            inner, outer = d.width / 2 - 0.05, d.width / 2 + 0.05
            assert m.state_at(d.x + s * ax * inner, d.y + s * ay * inner) == "free", d.label
            assert m.state_at(d.x + s * ax * outer, d.y + s * ay * outer) == "occupied", d.label
            assert m.state_at(d.x + s * px * 0.3, d.y + s * py * 0.3) == "free", d.label  # room on both sides


def test_objects_stand_in_free_space(name: str):
    """Objects stand against walls or in rooms, never inside walls or inside each other; nobody stands
    inside an object."""
    m, world = _map(name), _world(name)
    for o in world.objects:
        for x, y in _footprint(o, shrink=0.01) + [(o.x, o.y)]:
            assert m.state_at(x, y) == "free", f"{o.label}: ({x:.2f}, {y:.2f}) is not free"
    polys = [(o, _footprint(o)) for o in world.objects]
    for i, (a, pa) in enumerate(polys):
        for b, pb in polys[i + 1:]:
            if a.concept in WALL_MOUNTED or b.concept in WALL_MOUNTED:
                continue
            assert not _overlap(pa, pb), f"{a.label} overlaps {b.label}"
    points = [(p.label, p.x, p.y) for p in world.people] + [(r.label, r.x, r.y) for r in world.rooms]
    if world.robot_pose:
        points.append(("robot", world.robot_pose[0], world.robot_pose[1]))
    for label, x, y in points:
        for o, poly in polys:
            assert not _inside(_footprint(o, shrink=-0.2), x, y), f"{label} stands in {o.label}"


def test_concepts_are_in_the_taxonomy(name: str):
    world = _world(name)
    assert {r.concept for r in world.rooms} <= ROOM_CONCEPTS
    assert {o.concept for o in world.objects} <= OBJECT_CONCEPTS
    assert {d.concept for d in world.doors} <= DOOR_CONCEPTS
    assert {p.concept for p in world.people} == {"Person"}
    assert sorted(_expected_rooms(name)) == sorted(o.label for o in world.objects)
    assert set(_expected_rooms(name).values()) <= {r.label for r in world.rooms}


# ---- (b) what the worlds contain --------------------------------------------------------------------
def test_office_contents():
    w = _world("office")
    rooms = Counter(r.concept for r in w.rooms)
    assert len(w.rooms) >= 10 and rooms["Corridor"] >= 1
    assert rooms["Laboratory"] == 2 and rooms["MeetingRoom"] and rooms["Kitchenette"] and rooms["Restroom"]
    assert rooms["StorageRoom"] and rooms["Stairwell"] and rooms["Office"] >= 5
    assert len(w.objects) >= 26
    c = Counter(o.concept for o in w.objects)
    assert c["Socket"] >= 5 and c["FireExtinguisher"] >= 3 and c["RecycleBin"] >= 3 and c["Desk"] >= 3
    assert c["Cabinet"] + c["BookCabinet"] >= 3 and c["BookCabinet"] >= 1
    for k in ("Printer", "Whiteboard", "Plant", "CoffeeMachine", "Chair", "Table"):
        assert c[k] >= 1, k
    emergency = [d for d in w.doors if d.concept == "EmergencyDoor"]
    assert [d.label for d in emergency] == ["emergency_door1"]
    assert {d.concept for d in w.doors if d not in emergency} == {"Door", "Window"}
    assert sum(d.concept == "Door" for d in w.doors) >= len(w.rooms) - 2  # a door per room off the corridor
    assert len(w.people) == 10
    m = _map("office")
    assert m.state_at(emergency[0].x + 0.5, emergency[0].y) == "free"  # the stairwell behind it


def test_home_contents():
    w = _world("home")
    assert {r.concept for r in w.rooms} >= {"Kitchen", "LivingRoom", "Bedroom", "Bathroom", "Hall"}
    assert len(w.objects) >= 15
    c = Counter(o.concept for o in w.objects)
    for k in ("Fridge", "Sofa", "Table", "Television", "Bed", "Toilet", "Chair", "Lamp", "Oven", "Wardrobe",
              "Bookshelf", "Plant", "Socket"):
        assert c[k] >= 1, k
    assert c["Sink"] >= 2 and c["Bathtub"] + c["Shower"] >= 1
    rooms = _expected_rooms("home")
    assert {rooms[o.label] for o in w.objects if o.concept == "Sink"} == {"kitchen", "bathroom"}
    assert 2 <= len(w.people) <= 3
    assert all(d.concept == "Door" for d in w.doors) and len(w.doors) >= 4


# ---- (c) the semantic maps ----------------------------------------------------------------------------
def test_one_area_per_room_tag(name: str, built: dict[str, SemanticGridMap]):
    sgm, world = built[name], _world(name)
    assert len(sgm.areas) == len(world.rooms)
    assert sorted(a.label for a in sgm.areas) == sorted(r.label for r in world.rooms)
    assert all(a.tagged for a in sgm.areas)
    for r in world.rooms:
        col, row = sgm.to_pixel(r.x, r.y)
        assert sgm.area(int(sgm.area_labels[math.floor(row), math.floor(col)])).label == r.label
        assert sgm.area(r.label).concept == r.concept


def test_objects_and_people_land_in_their_rooms(name: str, built: dict[str, SemanticGridMap]):
    sgm, world = built[name], _world(name)
    expected = _expected_rooms(name)
    label = {a.id: a.label for a in sgm.areas}
    wrong = [(o.label, label.get(o.area), expected[o.label]) for o in sgm.objects
             if label.get(o.area) != expected[o.label]]
    assert not wrong, wrong
    for p in world.people:
        col, row = sgm.to_pixel(p.x, p.y)
        assert label.get(int(sgm.area_labels[math.floor(row), math.floor(col)])) == PEOPLE_ROOMS[p.label], p.label


@pytest.mark.parametrize("which", ["office", "home"])
def test_cell_grid_follows_the_walls(which: str, built: dict[str, SemanticGridMap]):
    theta = built[which].summary()["grid_theta_deg"]
    assert abs(theta) < 1.0, f"the walls are axis-aligned but the grid is at {theta} deg"


def test_door_nodes_only_for_doors_that_join_two_areas(name: str, built: dict[str, SemanticGridMap]):
    """Every door (Door, EmergencyDoor) joins the two rooms on its sides: one door node, on the areas found
    0.4 m either side of it, with a cross_door edge to an entrance of each. A window (in an outer wall,
    unknown outside) is a structural element of the map but no node of the graph."""
    sgm, world = built[name], _world(name)
    g = sgm.graph
    if name == "office":
        assert sum(d.concept == "Window" for d in world.doors) == 3
    assert [d.label for d in sgm.doors] == [d.label for d in world.doors]  # all kept as structural elements
    for d in world.doors:
        nodes = [n for n in g.nodes if n.door == d.label]
        if d.concept == "Window":
            assert nodes == [], d.label
            continue
        assert len(nodes) == 1 and nodes[0].kind == "door" and nodes[0].name == d.label, d.label
        n = nodes[0]
        sides = []
        for s in (-1, 1):
            col, row = sgm.to_pixel(d.x + s * 0.4 * math.cos(d.theta), d.y + s * 0.4 * math.sin(d.theta))
            sides.append(int(sgm.area_labels[math.floor(row), math.floor(col)]))
        assert 0 not in sides and sides[0] != sides[1], (d.label, sides)
        assert sorted(n.areas) == sorted(sides), d.label
        incident = [e for e in g.edges if n.id in (e.a, e.b)]
        assert len(incident) == 2 and all(e.behaviour == "cross_door" for e in incident), d.label
        ends = [g.nodes[e.b if e.a == n.id else e.a] for e in incident]
        assert all(m.kind == "entrance" for m in ends)
        assert sorted(a for m in ends for a in m.areas) == sorted(sides), d.label
    # No node is left dangling: every node has an edge, and the graph is connected.
    linked = {e.a for e in g.edges} | {e.b for e in g.edges}
    assert linked == {n.id for n in g.nodes}
    first = g.nodes[0].name
    assert all(g.shortest_path(first, n.id) is not None for n in g.nodes)


# ---- (d) the commands file --------------------------------------------------------------------------
def _commands() -> list[dict]:
    data = yaml.safe_load(COMMANDS.read_text(encoding="utf-8"))
    assert set(data) == {"commands"}
    return data["commands"]


def test_commands_file():
    cmds = _commands()
    assert len(cmds) == 78  # 26 students x 3
    for c in cmds:
        assert set(c) == {"text", "gold", "ambiguous"}, c
        assert isinstance(c["text"], str) and isinstance(c["ambiguous"], bool), c
        assert isinstance(c["gold"], list) and all(isinstance(g, str) for g in c["gold"]), c
        assert len(set(c["gold"])) == len(c["gold"]), c
    unamb = [c for c in cmds if not c["ambiguous"]]
    amb = [c for c in cmds if c["ambiguous"]]
    assert len(unamb) == 50 and all(len(c["gold"]) == 1 for c in unamb)
    assert len(amb) == 28 and all(len(c["gold"]) >= 2 for c in amb)
    texts = [c["text"] for c in cmds]
    assert len(set(texts)) == len(texts), "duplicate commands"
    world = _world("office")
    labels = {o.label for o in world.objects} | {d.label for d in world.doors}
    assert {g for c in cmds for g in c["gold"]} <= labels
    assert sorted(FORMS) == sorted(texts), "every command needs its logical form in FORMS (and no more)"


_PHRASES = [  # relation words in the commands, longest first
    ("not next to", "not_next"), ("next to", "next"), ("nearest to", "nearest"), ("closest to", "nearest"),
    ("furthest from", "furthest"), ("far from", "far"), ("close to", "near"), ("near", "near"), ("beside", "near"),
    ("in front of", "front"), ("behind", "behind"), ("on the left of", "left"), ("to the left of", "left"),
    ("on the right of", "right"), ("to the right of", "right"), ("in", "in")]
_PHRASE_RE = re.compile(r"\b(" + "|".join(re.escape(p) for p, _ in _PHRASES) + r")\b")


_VERBS = re.compile(r"^(go to|take me to|move near|move to|reach) ")


def _relations_in_text(text: str) -> list[str]:
    words = dict(_PHRASES)
    return [words[m.group(1)] for m in _PHRASE_RE.finditer(_VERBS.sub("", text))]


def test_commands_say_what_their_forms_mean():
    """The relation words of each command, in order, are its logical form's relations (a room may also be
    named as a modifier, "the meeting room table")."""
    for c in _commands():
        form = FORMS[c["text"]].split()
        rels = form[1::2]
        said = _relations_in_text(c["text"])
        assert [r for r in said if r != "in"] == [r for r in rels if r != "in"], (c["text"], rels, said)
        assert ("in" in rels) <= ("in" in said or "room" in c["text"]), c["text"]


# ---- (e) an independent geometric checker -----------------------------------------------------------
NEXT, NEAR, DIRECTION_RANGE = 1.0, 2.5, 3.0  # metres
CONE = 45.0  # degrees either side of a direction
MARGIN_M, MARGIN_DEG = 0.4, 12.0
QUANTUM = 0.3  # metres: how far the cells may move a position; a direction's margin grows at short range
DIRECTIONS = {"front": 0.0, "left": -90.0, "behind": 180.0, "right": 90.0}  # added to the reference's front
# The gold must not depend on the taxonomy: with or without these subclasses counted in.
TAXONOMIES = ({}, {"Cabinet": {"BookCabinet"}, "Table": {"Desk"}, "Door": {"EmergencyDoor"},
                   "Bookshelf": {"BookCabinet"}})


class Unclear(AssertionError):
    """A decision that matters for the gold is within the margins of a threshold."""


def _decide(rel: str, t: dict, r: dict) -> bool | None:
    """rel(t, r): True or False when clear of every border by the margins, None otherwise."""
    d = math.hypot(t["x"] - r["x"], t["y"] - r["y"])

    def below(limit: float) -> bool | None:
        return True if d <= limit - MARGIN_M else False if d >= limit + MARGIN_M else None

    if rel == "next":
        return below(NEXT)
    if rel == "near":
        return below(NEAR)
    if rel in ("far", "not_next"):
        v = below(NEAR if rel == "far" else NEXT)
        return None if v is None else not v
    if rel in DIRECTIONS:
        if d >= DIRECTION_RANGE + MARGIN_M:
            return False
        bearing = math.degrees(math.atan2(t["y"] - r["y"], t["x"] - r["x"]))
        off = abs((bearing - math.degrees(r["theta"]) - DIRECTIONS[rel] + 180.0) % 360.0 - 180.0)
        # 12 deg, plus the angle a displacement of QUANTUM turns the bearing by at this distance
        margin = MARGIN_DEG + (math.degrees(math.asin(min(1.0, QUANTUM / d))) if d > 0 else 90.0)
        if off >= CONE + margin:
            return False
        if off <= CONE - margin and d <= DIRECTION_RANGE - MARGIN_M:
            return True
        return None
    raise ValueError(f"unknown relation {rel}")


class Checker:
    def __init__(self, world: World, rooms_of: dict[str, str], taxonomy: dict[str, set[str]]):
        self.things = [{"label": o.label, "concept": o.concept, "x": o.x, "y": o.y, "theta": o.theta}
                       for o in world.objects]
        self.things += [{"label": d.label, "concept": d.concept, "x": d.x, "y": d.y, "theta": d.theta}
                        for d in world.doors]
        self.room_of = rooms_of
        self.room_concept = {r.label: r.concept for r in world.rooms}
        self.taxonomy = taxonomy

    def members(self, concept: str) -> list[dict]:
        concepts = {concept} | self.taxonomy.get(concept, set())
        return [t for t in self.things if t["concept"] in concepts]

    def evaluate(self, tokens: list[str]) -> list[dict]:
        cands = self.members(tokens[0])
        if len(tokens) == 1:
            return cands
        rel, rest = tokens[1], tokens[2:]
        if rel == "in":
            assert len(rest) == 1 and (rest[0] in self.room_concept or rest[0] in self.room_concept.values()), rest
            return [t for t in cands if self.room_of.get(t["label"]) is not None
                    and rest[0] in (self.room_of[t["label"]], self.room_concept[self.room_of[t["label"]]])]
        refs = self.evaluate(rest)
        if not refs:
            raise Unclear(f"nothing is {' '.join(rest)}")
        if rel in ("nearest", "furthest"):
            if len(refs) != 1:
                raise Unclear(f"'{rel}' to several references {[r['label'] for r in refs]}")
            r = refs[0]
            ds = sorted((math.hypot(t["x"] - r["x"], t["y"] - r["y"]), t["label"]) for t in cands if t is not r)
            if rel == "furthest":
                ds.reverse()
            if len(ds) > 1 and abs(ds[0][0] - ds[1][0]) < MARGIN_M:
                raise Unclear(f"'{rel}': {ds[0][1]} {ds[0][0]:.2f} m vs {ds[1][1]} {ds[1][0]:.2f} m")
            return [t for t in cands if t["label"] == ds[0][1]]
        if rel in ("far", "not_next") and len(refs) != 1:
            raise Unclear(f"'{rel}' to several references {[r['label'] for r in refs]}")
        out = []
        for t in cands:
            vals = [_decide(rel, t, r) for r in refs if r is not t]
            if any(v is True for v in vals):
                out.append(t)
            elif not all(v is False for v in vals):
                unclear = [r["label"] for r in refs if r is not t and _decide(rel, t, r) is None]
                raise Unclear(f"{t['label']} {rel} {unclear} is within the margins")
        return out


def test_gold_follows_the_geometry():
    world = _world("office")
    rooms = _expected_rooms("office")
    problems = []
    for taxonomy in TAXONOMIES:
        checker = Checker(world, rooms, taxonomy)
        for c in _commands():
            form = FORMS[c["text"]]
            try:
                got = sorted(t["label"] for t in checker.evaluate(form.split()))
            except Unclear as e:
                problems.append(f"{c['text']!r} ({form}): {e}")
                continue
            if got != sorted(c["gold"]):
                problems.append(f"{c['text']!r} ({form}): the geometry gives {got}, the gold says {sorted(c['gold'])}")
    assert not problems, "\n".join(problems)


def test_checker_sees_the_borders():
    """The checker itself: clear decisions, unclear ones near each threshold and cone border."""
    r = {"x": 0.0, "y": 0.0, "theta": 0.0}
    at = lambda x, y: {"x": x, "y": y}  # noqa: E731
    assert _decide("next", at(0.55, 0), r) is True and _decide("next", at(1.45, 0), r) is False
    assert _decide("next", at(0.9, 0), r) is None and _decide("not_next", at(1.2, 0), r) is None
    assert _decide("near", at(2.0, 0), r) is True and _decide("far", at(3.0, 0), r) is True
    assert _decide("near", at(2.3, 0), r) is None
    assert _decide("front", at(2.0, 0.5), r) is True and _decide("behind", at(-2.0, 0), r) is True
    assert _decide("left", at(0, -2.0), r) is True and _decide("right", at(0, 2.0), r) is True
    assert _decide("front", at(2.0, 2.0), r) is None  # 45 deg: the cone's border
    assert _decide("front", at(2.8, 0), r) is None and _decide("front", at(3.5, 0), r) is False
    assert _decide("left", at(0, 2.0), r) is False
    assert _decide("behind", at(-0.4, 0), r) is None  # too close for the cells to keep the side


# ---- 5. the generator is deterministic --------------------------------------------------------------
def test_make_worlds_is_deterministic(tmp_path: Path):
    outs = []
    for k in range(2):
        out = tmp_path / f"run{k}"
        subprocess.run([sys.executable, str(TOOL), "--out", str(out)], check=True, capture_output=True, text=True)
        outs.append(out)
    for f in MAP_FILES:
        a, b = (outs[0] / f).read_bytes(), (outs[1] / f).read_bytes()
        assert a == b, f"{f} differs between two runs"
        assert a == (WORLDS / f).read_bytes(), f"{f} differs from knowbot/sim/worlds/{f}: rerun tools/make_worlds.py"
