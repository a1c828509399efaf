"""Qualitative spatial reasoning and grounding (thesis §3.4.4): each relation against a brute-force
reading of its definition, the description grammar, "any", "the one", and bad descriptions."""
from __future__ import annotations

import math
import random

import pytest

from knowbot.errors import KnowbotError
from knowbot.kb import KnowledgeBase, SpatialParams

P = SpatialParams()
OFFSET = {"front": 0.0, "left": -math.pi / 2, "behind": math.pi, "right": math.pi / 2}


def brute(rel: str, a: tuple, b: tuple) -> bool:
    """The definitions of knowbot.kb's relations on (x, y, theta) tuples (no map: centroid = position)."""
    d = math.hypot(a[0] - b[0], a[1] - b[1])
    if rel == "near":
        return d < P.t_near
    if rel == "next_to":
        return d < P.t_next
    if rel == "far":
        return d >= P.t_near
    if rel == "not_next_to":
        return d >= P.t_next
    if rel in OFFSET:
        if not (1e-9 < d < P.t_direction):
            return False
        phi = math.atan2(a[1] - b[1], a[0] - b[0]) - (b[2] + OFFSET[rel])
        phi = math.atan2(math.sin(phi), math.cos(phi))
        return abs(phi) <= math.radians(P.cone_deg)
    raise ValueError(rel)


PHRASES = {"near": "near", "next_to": "next to", "far": "far from", "not_next_to": "not next to",
           "front": "in front of", "left": "on the left of", "behind": "behind", "right": "on the right of"}


def random_kb(n: int, seed: int, side: float):
    rng = random.Random(seed)
    objs = {}
    kb = KnowledgeBase()
    for k in range(n):
        c = ("Socket", "Cabinet", "Door")[k % 3]
        o = (rng.uniform(0, side), rng.uniform(0, side), rng.uniform(-math.pi, math.pi))
        label = f"{c.lower()}{k}"
        kb.add_instance(label, c, x=o[0], y=o[1], theta=o[2])
        objs[label] = (c, o)
    return kb, objs


@pytest.mark.parametrize("n, side", [(12, 6.0), (450, 40.0)])  # the direct and the bucketed evaluation
def test_relations_match_their_definitions(n, side):
    kb, objs = random_kb(n, seed=n, side=side)
    try:
        sockets = {k: v[1] for k, v in objs.items() if v[0] == "Socket"}
        cabinets = {k: v[1] for k, v in objs.items() if v[0] == "Cabinet"}
        for rel, phrase in PHRASES.items():
            want = sorted(s for s, so in sockets.items() if any(brute(rel, so, co) for co in cabinets.values()))
            g = kb.ground(f"the socket {phrase} the cabinet")
            assert g.relation == rel and g.reference == sorted(cabinets)
            assert sorted(g.entities) == want, rel
            assert g.status == {0: "NONE", 1: "OK"}.get(len(want), "MULTI")
        # nearest / furthest to one reference
        c0 = sorted(cabinets)[0]
        co = cabinets[c0]
        dist = {s: math.hypot(so[0] - co[0], so[1] - co[1]) for s, so in sockets.items()}
        assert kb.ground(f"the socket nearest to {c0}").entities == [min(dist, key=dist.get)]
        assert kb.ground(f"the furthest socket from {c0}").entities == [max(dist, key=dist.get)]
    finally:
        kb.close()


def test_directions_use_the_intrinsic_front():
    with KnowledgeBase() as kb:
        # a cabinet at the origin facing +y; a user in front of it faces -y, their left is +x
        kb.add_instance("cabinet1", "Cabinet", x=0.0, y=0.0, theta=math.pi / 2)
        for label, x, y in (("s_front", 0.0, 2.0), ("s_left", 2.0, 0.0), ("s_behind", 0.0, -2.0),
                            ("s_right", -2.0, 0.0), ("s_far", 0.0, 9.0)):
            kb.add_instance(label, "Socket", x=x, y=y)
        assert kb.ground("the socket in front of the cabinet").entities == ["s_front"]
        assert kb.ground("the socket on the left of the cabinet").entities == ["s_left"]
        assert kb.ground("the socket to the left of the cabinet").entities == ["s_left"]
        assert kb.ground("the socket behind the cabinet").entities == ["s_behind"]
        assert kb.ground("the socket at the right of the cabinet").entities == ["s_right"]
        assert kb.ground("the socket far from the cabinet").entities == ["s_far"]
        # a reference without a front: seen from the robot (deictic)
        kb.add_instance("bin1", "RecycleBin", x=10.0, y=0.0)
        kb.add_instance("plant1", "Plant", x=10.0, y=-2.0)
        kb.set_robot(10.0, 5.0, -math.pi / 2)  # north of the bin, looking at it: its right is -x... west
        assert kb.ground("the plant behind the bin").entities == ["plant1"]


def test_areas_chains_and_nesting(built_two_rooms):
    t, sgm, _ = built_two_rooms
    kb = KnowledgeBase.from_world(t.folder / "built_world.yaml", semantic_map=sgm)
    try:
        kb.memorize("socket", label="s_k", x=t.kitchen[0] - 1.0, y=t.kitchen[1], on_conflict="keep")
        kb.memorize("socket", label="s_o", x=t.office[0] + 1.2, y=t.office[1] + 0.3, on_conflict="keep")
        assert kb.ground("the socket in the office").entities == ["s_o"]
        assert kb.ground("the socket inside the kitchen").entities == ["s_k"]
        # nests to the right: socket near (desk in office)
        g = kb.ground("the socket near the desk in the office")
        assert g.entities == ["s_o"] and g.relation == "near" and g.reference == ["desk1"]
        assert kb.ground("the socket near the desk in the kitchen").status == "NONE"
        assert kb.ground("the office socket").entities == ["s_o"]  # an area name before the noun
    finally:
        kb.close()


def test_commands_quantifiers_and_the_one():
    with KnowledgeBase() as kb:
        for k, (x, y) in enumerate([(0, 0), (10, 0), (20, 0)]):
            kb.add_instance(f"socket{k + 1}", "Socket", x=float(x), y=float(y), theta=0.0)
        kb.add_instance("door1", "EmergencyDoor", x=19.5, y=0.3, theta=math.pi)
        g = kb.ground("robot, could you please go to the socket close to the emergency door")
        assert (g.status, g.entities, g.phrase) == ("OK", ["socket3"], "the socket close to the emergency door")
        assert kb.ground("take me to the plug near the fire exit").entities == ["socket3"]
        multi = kb.ground("go to the socket")
        assert multi.status == "MULTI" and multi.entities == ["socket1", "socket2", "socket3"]
        assert kb.ground("the one next to the emergency door", among=multi.entities).entities == ["socket3"]
        g = kb.ground("any socket", robot=(9.0, 1.0))
        assert (g.status, g.entities, g.any) == ("OK", ["socket2"], True)
        assert kb.ground("the nearest socket", robot=(1.0, 1.0)).entities == ["socket1"]
        assert kb.ground("the sockets", qsr=False).status == "MULTI"
        g = kb.ground("the socket near the emergency door", qsr=False)
        assert g.status == "MULTI"  # without the spatial reasoner the relation does not help
        g = kb.ground("the fridge")
        assert g.status == "NONE" and g.usual_location == {"concept": "Kitchen", "areas": []}
        g = kb.ground("the shiny socket near the emergency door")
        assert g.entities == ["socket3"] and g.unknown_words == ["shiny"]


def test_modifiers_filter_on_properties():
    with KnowledgeBase() as kb:
        kb.add_instance("c1", "Cabinet", x=0.0, y=0.0, props={"colour": "red"})
        kb.add_instance("c2", "Cabinet", x=5.0, y=0.0, props={"colour": "grey"})
        assert kb.ground("the red cabinet").entities == ["c1"]
        assert kb.ground("the grey cabinet").entities == ["c2"]


def test_thresholds_are_configurable():
    for t_near, want in ((2.5, "NONE"), (4.0, "OK")):
        with KnowledgeBase(params=SpatialParams(t_near=t_near)) as kb:
            kb.add_instance("s", "Socket", x=0.0, y=0.0)
            kb.add_instance("d", "Door", x=3.0, y=0.0)
            assert kb.ground("the socket near the door").status == want
    with pytest.raises(KnowbotError, match="t_near"):
        SpatialParams(t_near=-1)
    with pytest.raises(KnowbotError, match="cone_deg"):
        SpatialParams(cone_deg=120)


@pytest.mark.parametrize("text, match", [
    ("the flux capacitor", "no known name"),
    ("", "empty"),
    ("the socket diagonally from the door", "unknown spatial relation 'diagonally from'"),
    ("the one near the door", "previous question"),
    ("the nearest socket", "robot.s position"),
    ("the socket on your left", "robot.s position"),
])
def test_bad_descriptions(text, match):
    with KnowledgeBase() as kb:
        kb.add_instance("s", "Socket", x=0.0, y=0.0)
        kb.add_instance("d", "Door", x=3.0, y=0.0)
        with pytest.raises(KnowbotError, match=match):
            kb.ground(text)
        with pytest.raises(KnowbotError):
            kb.ground(None)  # type: ignore[arg-type]


def test_relation_without_reference_is_malformed():
    with KnowledgeBase() as kb:
        kb.add_instance("s", "Socket", x=0.0, y=0.0)
        with pytest.raises(KnowbotError, match="malformed"):
            kb.ground("the socket near")
        with pytest.raises(KnowbotError, match="malformed"):
            kb.ground("the socket on the left of the flux capacitor")


def test_world_may_contradict_the_domain():
    """A fridge in the living room (domain: fridges are in kitchens) breaks nothing."""
    with KnowledgeBase() as kb:
        kb.add_instance("living_room", "LivingRoom", x=0.0, y=0.0)
        kb.add_instance("kitchen", "Kitchen", x=20.0, y=0.0)
        kb.add_instance("fridge1", "Fridge", x=1.0, y=1.0)
        assert kb.ground("the fridge").entities == ["fridge1"]
        assert kb.ground("the fridge in the living room").entities == ["fridge1"]
        assert kb.ground("the fridge in the kitchen").status == "OK"  # no map: the nearest candidate


def test_kb_conditions():
    from knowbot.kb import KBConditions

    with KnowledgeBase() as kb:
        kb.add_instance("s1", "Socket", x=0.0, y=0.0)
        kb.add_instance("s2", "Socket", x=5.0, y=0.0)
        c = KBConditions(kb)
        assert c.holds("KB_OK") is False and c.holds("Yes") is None
        c.ground("the socket")
        assert (c.holds("KB_MULTI"), c.holds("KB_OK"), c.holds("KB_NONE")) == (True, False, False)
        c.ground("the fridge")
        assert c.holds("KB_NONE") is True
        c.memorize("cabinet", x=5.1, y=0.0)
        assert c.holds("KB_Conflict") is True and c.holds("KB_OK") is False
        c.memorize("cabinet", x=9.0, y=0.0)
        assert c.holds("KB_OK") is True
