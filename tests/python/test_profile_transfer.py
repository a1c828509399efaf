"""Transfer of preference models (thesis §5.2.1, Algorithm 4): choosing the model, abstracting it with
EM (scikit-learn), the qualitative relation graphs, mirror detection, re-projection; a model with one
feedback point; the CLI on a saved knowledge base."""
from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from knowbot.errors import KnowbotError
from knowbot.kb import KnowledgeBase
from knowbot.profile import (USERS, Candidate, LayoutObject, PreferenceModel, Preferences, RelationGraph, RoomLayout,
                             abstract_model, choose_model, compare_layouts, match_objects, office_row, transfer)
from knowbot.profile.transfer import direction


@pytest.fixture(scope="module")
def row():
    return office_row()


def test_office_row_layouts(row):
    a, b = row.rooms["office_a"], row.rooms["office_b"]
    assert [o.concept for o in a.objects] == ["Desk", "Chair", "Door", "Cabinet", "Person"]
    axis = 5.3  # office_b is office_a mirrored across their shared wall
    for oa, ob in zip(a.objects, b.objects):
        assert ob.x == pytest.approx(2 * axis - oa.x) and ob.y == pytest.approx(oa.y)
    g = row.grid
    for r in ("office_a", "office_b", "office_c", "office_d"):
        p = row.person(r)
        assert g.area_of(p.x + 0.6, p.y) == r
    desk = a.object("desk_a")
    assert g.states[g.cell(desk.x, desk.y)] == 1  # furniture is occupied


def test_relation_graph_and_mirror_detection(row):
    a, b, c, d = (row.rooms[r] for r in ("office_a", "office_b", "office_c", "office_d"))
    ga = RelationGraph.of(a)
    assert ga.edges[("desk_a", "chair_a")] == ("near", "front")  # the chair stands in front of the desk
    assert ga.edges[("cabinet_a", "door_a")][0] == "far"
    m = match_objects(a, b)
    assert m == {"desk_a": "desk_b", "chair_a": "chair_b", "door_a": "door_b", "cabinet_a": "cabinet_b",
                 "person_a": "person_b"}
    mirror = compare_layouts(a, b, m)
    assert mirror.transform == "mirror" and mirror.mirror > mirror.identity and mirror.moved == []
    same = compare_layouts(a, c, match_objects(a, c))
    assert same.transform == "identity" and same.identity == same.edges
    moved = compare_layouts(a, d, match_objects(a, d))
    assert moved.moved == ["cabinet_a"]
    f = LayoutObject("f", "Desk", 0.0, 0.0, 0.0)
    # knowbot.kb's convention: left is theta - pi/2 (the left of someone standing in front, facing it)
    assert [direction(f, 1, 0), direction(f, 0, -1), direction(f, -1, 0), direction(f, 0, 1)] == \
        ["front", "left", "behind", "right"]


def test_algorithm_4_keeps_the_meaningful_relations():
    near = LayoutObject("desk", "Desk", 0.0, 0.0, 0.0)
    other = LayoutObject("plant", "Plant", 10.0, 0.0, None)
    rng = np.random.default_rng(0)
    # good poses 1 m in front of the desk; the default offers poses all around within 3 m
    a = rng.normal(0.0, 0.08, 8)
    good = np.stack([np.cos(a), np.sin(a)], axis=1) * rng.normal(1.0, 0.05, (8, 1))
    ang = rng.uniform(-math.pi, math.pi, 400)
    rad = rng.uniform(0.3, 3.0, 400)
    ref = np.stack([rad * np.cos(ang), rad * np.sin(ang)], axis=1)
    rels = {(r.object, r.metric): r for r in abstract_model([near, other], good, ref)}
    assert ("desk", "distance") in rels and ("desk", "angle") in rels
    assert rels[("desk", "distance")].means[0] == pytest.approx(1.0, abs=0.05)
    assert abs(rels[("desk", "angle")].means[0] + rels[("desk", "angle")].offset) < 0.1
    assert ("plant", "angle") not in rels  # no front
    with pytest.raises(KnowbotError, match="1 good feedback pose; abstracting it needs at least 2"):
        abstract_model([near], good[:1], ref)


def _learned(row, user, room="office_a", seed=0):
    rng = np.random.default_rng(seed)
    m = PreferenceModel("near", row.person(room), area=room)
    r = row.rooms[room]
    while m.n_good < 4:
        x, y, _ = m.sample(row.grid, rng)[0]
        m.add_feedback(x, y, user.likes(r, x, y))
        assert len(m.feedback) < 300
    return m


def test_transfer_to_the_mirror_image_puts_the_region_where_the_user_wants_it(row):
    ann = USERS[0]  # a metre from the person towards the cabinet
    src = _learned(row, ann)
    a, b = row.rooms["office_a"], row.rooms["office_b"]
    model, rels, matching, layout = transfer(src, a, b, row.person("office_b"), row.grid, area="office_b")
    assert layout.transform == "mirror" and rels and model.prior.mirror
    dm = model.density(row.grid)
    inside = dm.mass(ann.inside(b))
    assert inside > 0.6
    # without turning the angles around, the region lands on the wrong side
    model.prior.mirror = False
    assert model.density(row.grid).mass(ann.inside(b)) < inside / 2
    # the same layout elsewhere: identity
    m2, _, _, lay2 = transfer(src, a, row.rooms["office_c"], row.person("office_c"), row.grid, area="office_c")
    assert lay2.transform == "identity" and m2.density(row.grid).mass(ann.inside(row.rooms["office_c"])) > 0.6


def test_transfer_needs_two_good_poses_and_common_objects(row):
    m = PreferenceModel("near", row.person("office_a"), area="office_a")
    m.add_feedback(row.person("office_a").x - 1.0, row.person("office_a").y, good=True)
    with pytest.raises(KnowbotError, match="at least 2"):
        transfer(m, row.rooms["office_a"], row.rooms["office_b"], row.person("office_b"), row.grid)
    kitchen = RoomLayout("kitchen", "Kitchen", [LayoutObject("fridge", "Fridge", 1.0, 1.0, 0.0)])
    with pytest.raises(KnowbotError, match="no object in common"):
        transfer(m, row.rooms["office_a"], kitchen, row.person("office_b"), row.grid)


def test_choosing_the_model(row):
    a, c = row.rooms["office_a"], row.rooms["office_c"]
    bare = RoomLayout("office_x", "Office", a.objects[:2])
    kitchen = RoomLayout("k", "Kitchen", a.objects)
    cands = [Candidate("ann", "fetch", "p", a, 5), Candidate("ann", "deliver", "k", kitchen, 5),
             Candidate("ann", "deliver", "x", bare, 5), Candidate("ann", "deliver", "a", a, 5),
             Candidate("ann", "deliver", "one", a, 1), Candidate("bob", "deliver", "a", a, 9)]
    ch = choose_model(cands, user="ann", task="deliver", room=c)
    assert (ch.chosen.user, ch.chosen.parameter, ch.common) == ("ann", "a", 5)
    why = {(x["user"], x["parameter"]): x["rejected"] for x in ch.considered}
    assert why[("ann", "p")].startswith("another task") and why[("ann", "k")].startswith("another room type")
    assert why[("ann", "one")].startswith("1 good feedback pose")
    assert choose_model(cands[5:], user="zoe", task="deliver", room=c).chosen.user == "bob"  # a new user
    none = choose_model(cands[:2], user="ann", task="deliver", room=c)
    assert none.chosen is None and "default" in none.reason


def test_store_transfer_and_its_report(row):
    ann = USERS[0]
    with KnowledgeBase() as kb:
        prefs = Preferences(kb)
        src = _learned(row, ann)
        prefs.create("ann", "deliver", "person_a", target=row.person("office_a"), room=row.rooms["office_a"],
                     model=src)
        rep = prefs.transfer("ann", "deliver", "person_b", target=row.person("office_b"), room=row.rooms["office_b"],
                             grid=row.grid, area="office_b")
        d = rep.to_dict()
        assert d["chosen"] == ["ann", "deliver", "person_a"] and d["layout"]["transform"] == "mirror"
        back = prefs.model("ann", "deliver", "person_b")
        assert back.prior is not None and back.prior.mirror and back.prior.source == ["ann", "deliver", "person_a"]
        assert back.density(row.grid).mass(ann.inside(row.rooms["office_b"])) == pytest.approx(
            rep.model.density(row.grid).mass(ann.inside(row.rooms["office_b"])))
        # a room type with no model: the default, said so
        rep2 = prefs.transfer("ann", "deliver", "x", target=row.person("office_b"),
                              room=RoomLayout("k", "Kitchen", row.rooms["office_b"].objects), grid=row.grid)
        assert rep2.choice.chosen is None and rep2.model.prior is None


def run(*args, stdin=""):
    return subprocess.run([sys.executable, "-m", "knowbot", *args], input=stdin, capture_output=True, text=True,
                          timeout=180)


def test_cdsr_cli_on_a_saved_knowledge_base(tmp_path):
    kb = str(tmp_path / "kb")
    p = run("cdsr", "new", "--kb", kb, "--world", "home", "--user", "ann", "--task", "deliver", "--target", "mario",
            "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["room"] == "living_room"
    p = run("cdsr", "sample", "--kb", kb, "--user", "ann", "--task", "deliver", "-n", "5", "--seed", "1", "--json")
    assert p.returncode == 0, p.stderr
    poses = json.loads(p.stdout)["poses"]
    assert len(poses) == 5
    x, y = poses[0][:2]
    p = run("cdsr", "feedback", "--kb", kb, "--user", "ann", "--task", "deliver", "--pose", str(x), str(y), "--bad")
    assert p.returncode == 0 and "1 bad" in p.stdout
    p = run("cdsr", "feedback", "--kb", kb, "--user", "bob", "--task", "deliver", "--param", "mario",
            "--pose", "1", "1", "--good")
    assert p.returncode == 2 and "no preference model for user bob" in p.stderr
    p = run("cdsr", "list", "--kb", kb, "--json")
    assert [(m["user"], m["good"], m["bad"]) for m in json.loads(p.stdout)] == [("ann", 0, 1)]
    p = run("cdsr", "render", "--kb", kb, "--user", "ann", "--task", "deliver", "--out", str(tmp_path / "m.png"))
    assert p.returncode == 0 and (tmp_path / "m.png").stat().st_size > 1000
    p = run("cdsr", "sample", "--kb", str(tmp_path / "none"), "--user", "ann", "--task", "deliver")
    assert p.returncode == 2 and "world.json missing" in p.stderr
