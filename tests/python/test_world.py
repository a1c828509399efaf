"""The world file (DESIGN.md "The world file"): parsing, errors naming the file and the field, and what the
room tags, doors and objects do to a Semantic Grid Map built on small synthetic maps."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from conftest import RES, TwoRooms, write_two_rooms, write_world
from knowbot.errors import KnowbotError
from knowbot.maps import MetricMap, SemanticGridMap, build_semantic_map
from knowbot.world import World


def _load_error(t: TwoRooms, data: dict[str, Any] | str, field: str | None) -> KnowbotError:
    """World.load must raise a KnowbotError naming the world file and the field."""
    wp = write_world(t.folder, data)
    with pytest.raises(KnowbotError) as ei:
        World.load(wp)
    e = ei.value
    assert e.path == str(wp) and str(wp) in str(e), str(e)
    assert e.field == field, f"field {e.field!r}, expected {field!r}: {e}"
    if field:
        assert f"{field}:" in str(e)
    return e


def _build_error(t: TwoRooms, data: dict[str, Any], field: str) -> KnowbotError:
    """World.load succeeds but building on the map must raise a KnowbotError naming the file and the field."""
    wp = write_world(t.folder, data)
    world = World.load(wp)
    with pytest.raises(KnowbotError) as ei:
        build_semantic_map(MetricMap.load(t.yaml), world)
    e = ei.value
    assert str(wp) in str(e), str(e)
    assert e.field == field, f"field {e.field!r}, expected {field!r}: {e}"
    assert f"{field}:" in str(e)
    return e


def _build(t: TwoRooms, data: dict[str, Any], *, automatic: bool = False, name: str = "world.yaml") -> SemanticGridMap:
    return build_semantic_map(MetricMap.load(t.yaml), World.load(write_world(t.folder, data, name=name)),
                              automatic=automatic)


def _area_at(sgm: SemanticGridMap, xy: tuple[float, float]) -> int:
    col, row = sgm.to_pixel(*xy)
    return int(sgm.area_labels[math.floor(row), math.floor(col)])


# ---- parsing ----------------------------------------------------------------------------------------
def test_world_load_full(two_rooms: TwoRooms):
    t = two_rooms
    data = {
        "map": t.yaml.name,
        "rooms": [{"label": "kitchen", "concept": "Kitchen", "at": list(t.kitchen)}, {"label": "office", "at": list(t.office)}],
        "doors": [{"label": "door1", "at": list(t.door), "theta_deg": 90, "width": 0.8}],
        "objects": [
            {"label": "socket1", "concept": "Socket", "pose": [3.1, 2.0, 0.25], "size": [0.1, 0.1, 0.05], "colour": "white"},
            {"concept": "Chair", "pose": [3.0, 3.0], "theta_deg": 180, "size": [0.5, 0.4], "color": "red"},
            {"concept": "Chair", "pose": [3.5, 3.0], "size": [0.5, 0.4]},
        ],
        "people": [{"label": "luca", "at": list(t.office)}],
        "robot": {"pose": [t.kitchen[0], t.kitchen[1]], "theta_deg": -90},
    }
    w = World.load(write_world(t.folder, data))
    assert w.path == t.folder / "world.yaml"
    assert w.map == t.folder / t.yaml.name  # relative to the world file
    assert [(r.label, r.concept, r.x, r.y) for r in w.rooms] == [("kitchen", "Kitchen", *t.kitchen), ("office", "Room", *t.office)]
    (d,) = w.doors
    assert (d.label, d.concept, d.width) == ("door1", "Door", 0.8)
    assert d.theta == pytest.approx(math.pi / 2)
    s, c1, c2 = w.objects
    assert (s.label, s.concept, s.x, s.y, s.theta) == ("socket1", "Socket", 3.1, 2.0, 0.25)
    assert (s.width, s.height, s.depth, s.colour) == (0.1, 0.1, 0.05, "white")  # size is W x H x D
    assert (c1.label, c1.theta, c1.width, c1.depth, c1.height, c1.colour) == ("chair1", math.pi, 0.5, 0.4, None, "red")
    assert (c2.label, c2.theta, c2.colour) == ("chair2", 0.0, None)
    assert [(p.label, p.concept) for p in w.people] == [("luca", "Person")]
    assert w.robot_pose == pytest.approx((t.kitchen[0], t.kitchen[1], -math.pi / 2))
    assert w.resolution is None


def test_world_from_dict_base(two_rooms: TwoRooms):
    w = World.from_dict({"map": two_rooms.yaml.name, "resolution": 0.05}, base=two_rooms.folder)
    assert w.path is None and w.map == two_rooms.yaml and w.resolution == 0.05
    assert w.rooms == [] and w.doors == [] and w.objects == [] and w.robot_pose is None
    w = World.from_dict({"map": str(two_rooms.yaml)}, base=Path("/nonexistent"))  # absolute map paths stay
    assert w.map == two_rooms.yaml


# ---- errors found when reading ----------------------------------------------------------------------
def test_world_map_does_not_exist(two_rooms: TwoRooms):
    e = _load_error(two_rooms, {"map": "no_such_map.yaml"}, "map")
    assert str(two_rooms.folder / "no_such_map.yaml") in str(e) and "does not exist" in str(e)


def test_world_missing_map_key(two_rooms: TwoRooms):
    _load_error(two_rooms, {"rooms": []}, "map")


def test_world_unknown_top_level_key(two_rooms: TwoRooms):
    e = _load_error(two_rooms, two_rooms.world(room=[]), "room")
    assert "unknown key" in str(e) and "rooms" in str(e)  # lists what is known


def test_world_unknown_field_in_entry(two_rooms: TwoRooms):
    t = two_rooms
    e = _load_error(t, t.world(rooms=[{"label": "kitchen", "at": list(t.kitchen), "colour": "red"}]), "rooms[0].colour")
    assert "unknown field" in str(e)
    _load_error(t, t.world(doors=[t.door_entry(), t.door_entry(label="door2", at=[1, 1], heigth=2)]), "doors[1].heigth")
    _load_error(t, t.world(robot={"pose": [1, 1], "speed": 2}), "robot.speed")


@pytest.mark.parametrize("entries,field,shown", [
    ({"doors": [{"label": "d", "at": [4.65, 2.6], "theta": 0, "width": "wide"}]}, "doors[0].width", "'wide'"),
    ({"doors": [{"label": "d", "at": [4.65, 2.6], "theta": "north", "width": 0.8}]}, "doors[0].theta", "'north'"),
    ({"doors": [{"label": "d", "at": [4.65, 2.6], "theta": 0, "width": True}]}, "doors[0].width", "True"),
    ({"rooms": [{"label": "k", "at": "here"}]}, "rooms[0].at", "'here'"),
    ({"rooms": [{"label": "k", "at": [1, 2, 3]}]}, "rooms[0].at", "[1, 2, 3]"),
    ({"rooms": [{"label": "k", "at": [1, "y"]}]}, "rooms[0].at[1]", "'y'"),
    ({"rooms": [{"label": ["k"], "at": [1, 2]}]}, "rooms[0].label", "['k']"),
    ({"rooms": [{"label": " ", "at": [1, 2]}]}, "rooms[0].label", "' '"),
    ({"rooms": {"label": "k", "at": [1, 2]}}, "rooms", "list"),
    ({"rooms": ["kitchen"]}, "rooms[0]", "mapping"),
    ({"objects": [{"label": "o", "pose": [1, 2, 3, 4], "size": [1, 1]}]}, "objects[0].pose", "[1, 2, 3, 4]"),
    ({"objects": [{"label": "o", "pose": [1, 2], "size": [1]}]}, "objects[0].size", "[1]"),
    ({"objects": [{"label": "o", "pose": [1, 2], "size": [1, -1]}]}, "objects[0].size", "> 0"),
    ({"objects": [{"label": "o", "pose": [1, 2], "size": [1, 1], "colour": ["red"]}]}, "objects[0].colour", "['red']"),
    ({"resolution": "fine"}, "resolution", "'fine'"),
    ({"robot": [1, 2]}, "robot", "mapping"),
])
def test_world_wrong_types(two_rooms: TwoRooms, entries, field, shown):
    e = _load_error(two_rooms, two_rooms.world(**entries), field)
    assert shown in str(e)


def test_world_missing_fields(two_rooms: TwoRooms):
    t = two_rooms
    _load_error(t, t.world(rooms=[{"label": "k"}]), "rooms[0].at")
    _load_error(t, t.world(doors=[{"label": "d", "at": list(t.door), "theta": 0}]), "doors[0].width")
    _load_error(t, t.world(doors=[{"label": "d", "at": list(t.door), "width": 0.8}]), "doors[0].theta")
    _load_error(t, t.world(objects=[{"pose": [1, 1], "size": [1, 1]}]), "objects[0]")


def test_world_theta_and_theta_deg_both_given(two_rooms: TwoRooms):
    t = two_rooms
    e = _load_error(t, t.world(doors=[t.door_entry(theta_deg=0)]), "doors[0].theta")
    assert "not both" in str(e)
    _load_error(t, t.world(objects=[{"label": "o", "pose": [1, 1], "theta": 0, "theta_deg": 0, "size": [1, 1]}]),
                "objects[0].theta")
    _load_error(t, t.world(objects=[{"label": "o", "pose": [1, 1, 0], "theta_deg": 0, "size": [1, 1]}]),
                "objects[0].pose")


def test_world_robot_pose_theta_and_theta_deg(two_rooms: TwoRooms):
    t = two_rooms
    _load_error(t, t.world(robot={"pose": [t.kitchen[0], t.kitchen[1], 0.0], "theta_deg": 90}), "robot.pose")


def test_world_duplicate_labels(two_rooms: TwoRooms):
    t = two_rooms
    e = _load_error(t, t.world(rooms=[{"label": "k", "at": list(t.kitchen)}, {"label": "k", "at": list(t.office)}]),
                    "rooms[1]")
    assert "'k'" in str(e) and "rooms[0]" in str(e)
    # Labels are one namespace across rooms, doors, objects and people; names are stripped.
    _load_error(t, t.world(rooms=[{"label": "k", "at": list(t.kitchen)}],
                           objects=[{"label": " k ", "pose": [1, 1], "size": [1, 1]}]), "objects[0]")
    _load_error(t, t.world(doors=[t.door_entry()], people=[{"label": "door1", "at": list(t.office)}]), "people[0]")
    _load_error(t, t.world(objects=[{"concept": "Chair", "pose": [1, 1], "size": [1, 1]},
                                    {"label": "chair1", "pose": [2, 2], "size": [1, 1]}]), "objects[1]")


def test_world_overlapping_doors(two_rooms: TwoRooms):
    t = two_rooms
    x, y = t.door
    e = _load_error(t, t.world(doors=[t.door_entry(), t.door_entry(label="door2", at=[x, y + 0.3])]), "doors[1]")
    assert "door2" in str(e) and "door1" in str(e) and "overlaps" in str(e)
    # Crossing openings overlap too.
    _load_error(t, t.world(doors=[t.door_entry(), t.door_entry(label="door2", theta=math.pi / 2)]), "doors[1]")
    # Two doors 1 m apart along the same wall do not.
    w = World.load(write_world(t.folder, t.world(doors=[t.door_entry(), t.door_entry(label="door2", at=[x, y + 1.0])])))
    assert [d.label for d in w.doors] == ["door1", "door2"]


def test_world_not_a_mapping(two_rooms: TwoRooms):
    for text in ("- a\n- b\n", "", "map: [\n"):
        _load_error(two_rooms, text, None)


def test_world_file_missing(tmp_path: Path):
    p = tmp_path / "nothere.yaml"
    with pytest.raises(KnowbotError, match="cannot read") as ei:
        World.load(p)
    assert str(p) in str(ei.value)


def test_world_file_not_text(two_rooms: TwoRooms):
    with pytest.raises(KnowbotError) as ei:
        World.load(two_rooms.png)
    assert str(two_rooms.png) in str(ei.value)


# ---- errors found against the map -------------------------------------------------------------------
def test_room_tag_outside_the_map(two_rooms: TwoRooms):
    t = two_rooms
    e = _build_error(t, t.world(rooms=[{"label": "garden", "at": [50.0, 50.0]}]), "rooms[0].at")
    assert "outside the map" in str(e) and "x 0.00..9.30 m, y 0.00..5.20 m" in str(e)
    _build_error(t, t.world(rooms=[{"label": "garden", "at": [-0.01, 2.0]}]), "rooms[0].at")


def test_room_tag_inside_a_wall(two_rooms: TwoRooms):
    t = two_rooms
    e = _build_error(t, t.world(rooms=t.tags() + [{"label": "wall", "at": list(t.left_wall)}]), "rooms[2].at")
    assert "not in free space" in str(e) and "occupied" in str(e)
    e = _build_error(t, t.world(rooms=[{"label": "void", "at": list(t.outside)}]), "rooms[0].at")
    assert "unknown" in str(e)


def test_room_tag_on_a_door(two_rooms: TwoRooms):
    t = two_rooms
    e = _build_error(t, t.world(rooms=[{"label": "hall", "at": list(t.door)}], doors=[t.door_entry()]), "rooms[0]")
    assert "door" in str(e)


def test_other_points_checked_against_the_map(two_rooms: TwoRooms):
    t = two_rooms
    _build_error(t, t.world(objects=[{"label": "o", "pose": [60.0, 1.0], "size": [1, 1]}]), "objects[0].pose")
    _build_error(t, t.world(doors=[t.door_entry(at=[60.0, 1.0])]), "doors[0].at")
    _build_error(t, t.world(people=[{"label": "luca", "at": list(t.left_wall)}]), "people[0].at")
    _build_error(t, t.world(robot={"pose": list(t.left_wall)}), "robot.pose")
    # Objects and doors may touch walls: an object centred on the left wall is fine.
    sgm = _build(t, t.world(objects=[{"label": "shelf", "pose": list(t.left_wall), "size": [0.3, 1.0]}]))
    assert [o.label for o in sgm.objects] == ["shelf"]


# ---- synthetic maps ---------------------------------------------------------------------------------
def test_automatic_two_areas(two_rooms_ro: TwoRooms):
    t = two_rooms_ro
    sgm = build_semantic_map(MetricMap.load(t.yaml))
    assert len(sgm.areas) == 2
    assert all(not a.tagged and a.concept == "Area" for a in sgm.areas)
    assert [a.label for a in sgm.areas] == ["area1", "area2"]
    ka, oa = _area_at(sgm, t.kitchen), _area_at(sgm, t.office)
    assert {ka, oa} == {1, 2}
    for a in sgm.areas:
        assert abs(a.pixels - 80 * 80) < 0.05 * 6400  # one room each, give or take the opening
        assert a.size_m2 == pytest.approx(a.pixels * RES * RES)
        assert int((sgm.area_labels == a.id).sum()) == a.pixels
    # The opening with no door in the world file: a passage node between the two areas.
    kinds = sorted(n.kind for n in sgm.graph.nodes)
    assert kinds.count("area") == 2 and kinds.count("passage") == 1
    (p,) = [n for n in sgm.graph.nodes if n.kind == "passage"]
    assert sorted(p.areas) == [1, 2]
    assert p.x == pytest.approx(t.door[0], abs=0.15) and p.y == pytest.approx(t.door[1], abs=0.3)
    assert {e.behaviour for e in sgm.graph.edges if p.id in (e.a, e.b)} == {"cross_passage"}
    assert "cross_door" not in {e.behaviour for e in sgm.graph.edges}
    assert sgm.automatic is False  # no tags: automatic markers anyway
    assert sgm.summary()["areas"] == 2


def test_room_tags_name_the_areas(built_two_rooms):
    t, sgm, _ = built_two_rooms
    assert [(a.id, a.label, a.concept, a.tagged) for a in sgm.areas] == [
        (1, "kitchen", "Kitchen", True), (2, "office", "Office", True)]
    assert _area_at(sgm, t.kitchen) == 1 and _area_at(sgm, t.office) == 2
    assert sgm.area("kitchen").id == 1 and sgm.area(2).label == "office"
    with pytest.raises(KnowbotError):
        sgm.area("garage")
    # The areas' variable locations sit inside their rooms.
    kitchen_node = sgm.graph.node("kitchen")
    assert kitchen_node.kind == "area" and kitchen_node.areas == [1]
    assert _area_at(sgm, (kitchen_node.x, kitchen_node.y)) == 1
    assert sgm.graph.area_node == {1: sgm.graph.node("kitchen").id, 2: sgm.graph.node("office").id}
    for a in sgm.areas:
        assert abs(a.pixels - 6400) < 0.05 * 6400
        assert _area_at(sgm, (a.x, a.y)) == a.id


def test_room_tags_in_automatic_mode_name_the_areas(two_rooms: TwoRooms):
    t = two_rooms
    sgm = _build(t, t.world(rooms=t.tags()), automatic=True)
    assert sgm.automatic is True
    assert sorted((a.label, a.tagged) for a in sgm.areas) == [("kitchen", True), ("office", True)]
    assert sgm.areas[_area_at(sgm, t.kitchen) - 1].label == "kitchen"
    assert sgm.areas[_area_at(sgm, t.office) - 1].label == "office"


def test_door_gives_door_node_and_cross_door_edges(built_two_rooms):
    t, sgm, _ = built_two_rooms
    doors = [n for n in sgm.graph.nodes if n.kind == "door"]
    assert len(doors) == 1
    d = doors[0]
    assert d.name == "door1" and d.door == "door1"
    assert sorted(d.areas) == [1, 2]
    assert (d.x, d.y) == pytest.approx(t.door, abs=0.1)
    assert not [n for n in sgm.graph.nodes if n.kind == "passage"]  # the door replaced the passage
    touching = [e for e in sgm.graph.edges if d.id in (e.a, e.b)]
    assert len(touching) == 2 and {e.behaviour for e in touching} == {"cross_door"}
    assert all(e.length > 0 for e in sgm.graph.edges)
    assert {e.behaviour for e in sgm.graph.edges} == {"cross_door", "navigate"}
    assert [(x.label, x.width) for x in sgm.doors] == [("door1", 0.8)]


def test_object_lands_in_its_room(built_two_rooms):
    t, sgm, _ = built_two_rooms
    table, desk = sgm.objects
    assert table.label == "table1" and table.area == 1
    assert desk.label == "desk1" and desk.area == 2
    for obj, area in ((table, 1), (desk, 2)):
        assert obj.cells, obj
        assert obj.centre_cell in obj.cells
        assert sgm.cell_at(obj.x, obj.y) == obj.centre_cell
        for c in obj.cells:
            assert sgm.cells[c].area == area
            assert obj.label in sgm.cells[c].objects
        assert obj.width_sgm >= obj.width - 1e-9 and obj.depth_sgm >= obj.depth - 1e-9
    # No cell lists an object that does not cover it.
    for c in sgm.cells:
        for label in c.objects:
            assert c.id in next(o.cells for o in sgm.objects if o.label == label)
    assert (table.width, table.height, table.depth) == (0.8, 0.7, 0.6)
    assert (desk.width, desk.height, desk.depth) == (1.2, None, 0.6)


def test_object_across_the_door_covers_both_rooms(two_rooms: TwoRooms):
    t = two_rooms
    sgm = _build(t, t.world(rooms=t.tags(), objects=[{"label": "bench", "pose": list(t.door), "size": [3.0, 0.5]}]))
    (o,) = sgm.objects
    assert {sgm.cells[c].area for c in o.cells} == {1, 2}


def test_route_between_rooms_goes_through_the_door(built_two_rooms):
    t, sgm, _ = built_two_rooms
    ca, cb = sgm.cell_at(*t.kitchen), sgm.cell_at(*t.office)
    assert ca is not None and cb is not None
    assert sgm.cells[ca].area == 1 and sgm.cells[cb].area == 2
    r = sgm.route(ca, cb)
    assert r is not None
    names = [sgm.graph.nodes[n].name for n in r.nodes]
    assert names[0] == "kitchen" and names[-1] == "office"
    assert "door1" in names
    assert "cross_door" in r.behaviours and r.behaviours[0] == "navigate" and r.behaviours[-1] == "navigate"
    assert len(r.behaviours) == len(r.nodes) - 1
    lengths = {frozenset((e.a, e.b)): e.length for e in sgm.graph.edges}
    assert r.length == pytest.approx(sum(lengths[frozenset(p)] for p in zip(r.nodes, r.nodes[1:])))
    assert r.length >= math.dist(t.kitchen, t.office) - 0.2  # no shortcut through the wall
    back = sgm.route(cb, ca)
    assert back.nodes == r.nodes[::-1] and back.length == pytest.approx(r.length)
    same = sgm.route(ca, ca)
    assert same.nodes == [sgm.graph.area_node[1]] and same.length == 0


def test_route_edge_cases(built_two_rooms):
    t, sgm, _ = built_two_rooms
    assert sgm.cell_at(50.0, 50.0) is None
    with pytest.raises(KnowbotError):
        sgm.route(0, len(sgm.cells))
    with pytest.raises(KnowbotError):
        sgm.route(-1, 0)
    outside = sgm.cell_at(*t.outside)
    assert outside is not None and sgm.cells[outside].area == 0
    assert sgm.route(outside, sgm.cell_at(*t.office)) is None


def test_no_route_between_closed_rooms(tmp_path: Path):
    t = write_two_rooms(tmp_path, gap=False)
    sgm = build_semantic_map(MetricMap.load(t.yaml), World.load(write_world(t.folder, t.world(rooms=t.tags()))))
    assert [a.label for a in sgm.areas] == ["kitchen", "office"]
    assert sgm.route(sgm.cell_at(*t.kitchen), sgm.cell_at(*t.office)) is None


def test_theta_deg_is_the_same_as_theta(two_rooms: TwoRooms):
    t = two_rooms
    obj = {"label": "tv", "pose": [t.office[0], t.office[1]], "size": [1.0, 0.2]}
    rad = t.world(rooms=t.tags(), doors=[t.door_entry(theta=math.pi)], objects=[{**obj, "theta": math.pi / 2}])
    deg = t.world(rooms=t.tags(), doors=[{k: v for k, v in t.door_entry().items() if k != "theta"} | {"theta_deg": 180}],
                  objects=[{**obj, "theta_deg": 90}])
    a, b = _build(t, rad, name="rad.yaml"), _build(t, deg, name="deg.yaml")
    assert a.doors[0].theta == pytest.approx(math.pi) and b.doors[0].theta == pytest.approx(math.pi)
    assert a.objects[0].theta == pytest.approx(math.pi / 2) and b.objects[0].theta == pytest.approx(math.pi / 2)
    da, db = a.to_dict(), b.to_dict()
    da.pop("seconds"), db.pop("seconds")
    assert da == db
    assert "door1" in [n.name for n in b.graph.nodes]


def test_rotated_origin(tmp_path: Path):
    """The same map placed with origin yaw 0.5 rad: tags given in the rotated frame name the same rooms."""
    t = write_two_rooms(tmp_path)
    y = tmp_path / "rot.yaml"
    y.write_text(f"image: {t.png.name}\nresolution: 0.05\norigin: [1.0, -2.0, 0.5]\n")
    m = MetricMap.load(y)

    def rotated(xy: tuple[float, float]) -> tuple[float, float]:  # the same pixel, in the rotated map's frame
        return m.to_world(xy[0] / RES, t.height - xy[1] / RES)

    k, o, d = rotated(t.kitchen), rotated(t.office), rotated(t.door)
    assert math.dist(k, o) == pytest.approx(math.dist(t.kitchen, t.office))
    assert k != pytest.approx(t.kitchen, abs=0.5)
    w = World.from_dict({"map": y.name, "rooms": [{"label": "kitchen", "at": list(k)}, {"label": "office", "at": list(o)}],
                         "doors": [{"label": "door1", "at": list(d), "theta": 0.5, "width": 0.8}]}, base=tmp_path)
    sgm = build_semantic_map(m, w)
    assert [a.label for a in sgm.areas] == ["kitchen", "office"]
    assert _area_at(sgm, k) == 1 and _area_at(sgm, o) == 2
    assert "door" in [n.kind for n in sgm.graph.nodes]
    r = sgm.route(sgm.cell_at(*k), sgm.cell_at(*o))
    assert r is not None and "cross_door" in r.behaviours


def test_every_tag_names_its_area(two_rooms: TwoRooms):
    t = two_rooms
    pantry = [t.kitchen[0] + 1.0, t.kitchen[1] + 1.0]
    sgm = _build(t, t.world(rooms=[t.tags()[0], {"label": "pantry", "at": pantry}]))
    labels = [a.label for a in sgm.areas]
    assert labels[0] == "kitchen"
    assert "pantry" in labels, labels
    assert all(a.tagged for a in sgm.areas if a.label in ("kitchen", "pantry"))


def test_axis_aligned_walls_give_an_axis_aligned_grid(two_rooms_ro: TwoRooms):
    sgm = build_semantic_map(MetricMap.load(two_rooms_ro.yaml))
    assert abs(sgm.theta) < 0.005  # rad; tests/cpp uses the same tolerance


def test_walls_and_cells_of_the_synthetic_map(two_rooms_ro: TwoRooms):
    t = two_rooms_ro
    sgm = build_semantic_map(MetricMap.load(t.yaml))
    # Wall lines on the three vertical and two horizontal walls (pixel centres 11, 93, 175 and 11, 93).
    us = sorted(o for axis, o, _v, _s in sgm.walls if axis == 0)
    vs = sorted(o for axis, o, _v, _s in sgm.walls if axis == 1)
    assert us == pytest.approx([11, 93, 175], abs=1.5)
    assert vs == pytest.approx([11, 93], abs=1.5)
    # Each room's interior is one known cell, mostly free.
    for xy, area in ((t.kitchen, 1), (t.office, 2)):
        c = sgm.cells[sgm.cell_at(*xy)]
        assert c.free > 0.9 and c.unknown == 0.0
        assert c.free + c.occupied + c.unknown == pytest.approx(1.0)
    assert sum(c.pixels for c in sgm.cells) == t.width * t.height
    pc = sgm.pixel_cells()
    assert pc.shape == (t.height, t.width) and pc.min() >= 0
    for c in sgm.cells:
        assert int((pc == c.id).sum()) == c.pixels
