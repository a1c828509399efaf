"""World knowledge: loading a world, memorize / forget / update with the thesis's outcomes, transactions,
save and load, and labels that try to become code."""
from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from conftest import write_world
from knowbot.errors import KnowbotError
from knowbot.kb import KnowledgeBase


@pytest.fixture
def kb(built_two_rooms):
    t, sgm, out = built_two_rooms
    world = t.folder / "built_world.yaml"
    k = KnowledgeBase.from_world(world, semantic_map=sgm)
    yield k
    k.close()


@pytest.fixture
def kb0():
    """No map: objects share a place when closer than colocated_distance (0.3 m)."""
    k = KnowledgeBase()
    k.add_instance("table1", "Table", x=0.0, y=0.0, theta=0.0, props={"width": 0.8})
    k.add_instance("kitchen", "Kitchen", x=0.0, y=0.0)
    yield k
    k.close()


def dump(kb):
    return json.dumps(kb._call("dump"), sort_keys=True)


def test_world_loaded_as_instances(kb, built_two_rooms):
    t, sgm, _ = built_two_rooms
    labels = {i["label"]: i for i in kb.instances()}
    assert {"kitchen", "office", "door1", "table1", "desk1"} <= set(labels)
    assert labels["table1"]["area"] == "kitchen" and labels["desk1"]["area"] == "office"
    assert labels["kitchen"]["concept"] == "Kitchen" and labels["kitchen"]["cells"]
    assert labels["table1"]["cells"] and labels["table1"]["props"]["width"] == 0.8
    assert kb.stats()["cells"] == len(sgm.cells)
    assert kb.ground("the table in the kitchen").entities == ["table1"]
    assert kb.ground("the desk in the kitchen").status == "NONE"
    assert kb.ground("go to the office").entities == ["office"]


@pytest.mark.parametrize("entry, field", [
    ({"objects": [{"label": "k", "concept": "Kitchen", "pose": [1.0, 1.0, 0.0], "size": [0.5, 0.5]}]}, "objects[0].concept"),
    ({"objects": [{"label": "f", "concept": "Flux", "pose": [1.0, 1.0, 0.0], "size": [0.5, 0.5]}]}, "objects[0].concept"),
    ({"doors": [{"label": "d", "concept": "Socket", "at": [1.0, 1.0], "theta": 0.0, "width": 0.8}]}, "doors[0].concept"),
    ({"people": [{"label": "p", "concept": "Socket", "at": [1.0, 1.0]}]}, "people[0].concept"),
])
def test_world_entries_that_contradict_the_domain(two_rooms, entry, field):
    t = two_rooms
    here = {"doors": list(t.door), "people": list(t.kitchen)}
    e = {k: [dict(v[0], **({"at": here[k]} if "at" in v[0] else {"pose": [*t.kitchen, 0.0]}))]
         for k, v in entry.items()}
    wp = write_world(t.folder, t.world(rooms=t.tags(), **e))
    with pytest.raises(KnowbotError) as ei:
        KnowledgeBase.from_world(wp)
    assert str(wp) in str(ei.value) and field in str(ei.value)


def test_memorize_outcomes(kb0):
    kb = kb0
    x, y = 3.0, 3.0
    r = kb.memorize("cabinet", x=x, y=y, theta=0.0, size=[1.0, 1.8, 0.5])
    assert r.status == "added" and r.label == "cabinet1" and r.warnings == []
    r = kb.memorize("cabinet", x=x, y=y)
    assert r.status == "duplicate" and r.label == "cabinet1"
    r = kb.memorize("book cabinet", x=x, y=y)
    assert r.status == "resolved"
    assert r.message == "I already know that a cabinet is here. Now I know that this is a book cabinet."
    assert kb.instance(r.label)["concept"] == "BookCabinet"
    assert kb.ground("the cabinet in the kitchen").entities == [r.label]  # more specific still a cabinet
    r2 = kb.memorize("cabinet", x=x, y=y)
    assert r2.status == "duplicate" and r2.message == "I already know that a book cabinet is here."
    before = dump(kb)
    r = kb.memorize("fire extinguisher", x=x, y=y)
    assert r.status == "conflict" and r.existing == [r2.label]
    assert "book cabinet" in r.message and r.message.endswith("Should I keep it in my memory?")
    assert dump(kb) == before  # nothing added
    r = kb.memorize("fire extinguisher", x=x, y=y, on_conflict="replace")
    assert r.status == "added" and r.existing == [r2.label]
    assert r2.label not in {i["label"] for i in kb.instances()}
    r = kb.memorize("socket", x=x, y=y, on_conflict="keep", size=[0.1, 0.1, 0.05])
    assert r.status == "added" and r.label == "socket1"


def test_memorize_in_a_cell_with_others(kb, built_two_rooms):
    """On the map, objects in one cell share a place (thesis §3.3.3): each room here is one cell."""
    t, _, _ = built_two_rooms
    r = kb.memorize("socket", x=t.kitchen[0] + 1.0, y=t.kitchen[1] + 1.0)
    assert r.status == "conflict" and r.existing == ["table1"]
    assert r.message == "I know that a table is also here. Should I keep it in my memory?"
    r = kb.memorize("table", x=t.kitchen[0] + 1.0, y=t.kitchen[1] + 1.0)
    assert r.status == "duplicate" and r.label == "table1"
    r = kb.memorize("dining table", x=t.kitchen[0] + 1.0, y=t.kitchen[1] + 1.0)
    assert r.status == "resolved" and kb.instance("table1")["concept"] == "DiningTable"
    assert r.message == "I already know that a table is here. Now I know that this is a dining table."


def test_memorize_explicit_labels_and_errors(kb0):
    kb = kb0
    kx, ky = 0.0, 0.0
    assert kb.memorize("fridge", label="fridge_big", x=kx + 1.2, y=ky + 1.2).label == "fridge_big"
    with pytest.raises(KnowbotError, match="already used for a table"):
        kb.memorize("socket", label="table1", x=kx, y=ky)
    with pytest.raises(KnowbotError, match="somewhere else"):
        kb.memorize("fridge", label="fridge_big", x=kx - 1.5, y=ky - 1.5)
    with pytest.raises(KnowbotError, match="unknown concept"):
        kb.memorize("flux capacitor", x=kx, y=ky)
    with pytest.raises(KnowbotError, match="is an area"):
        kb.memorize("kitchen", concept="Kitchen", x=kx, y=ky)
    with pytest.raises(KnowbotError, match="finite"):
        kb.memorize("socket", x=float("nan"), y=ky)
    r = kb.memorize("socket", x=kx + 0.5, y=ky - 1.6, size=[2.5, 0.1, 0.05], on_conflict="keep")
    assert r.status == "added" and any("implausible" in w and "width" in w for w in r.warnings)


def test_failed_updates_leave_the_kb_unchanged(kb0):
    kb = kb0
    kx, ky = 0.0, 0.0
    before = dump(kb)
    with pytest.raises(KnowbotError):  # replaces table1, then fails on a label nobody has: rolled back
        kb.memorize("sofa", x=kx, y=ky, on_conflict="replace", replace=["table1", "nobody"])
    assert dump(kb) == before
    with pytest.raises(KnowbotError, match="no instance"):
        kb.forget("nobody")
    with pytest.raises(KnowbotError, match="no instance"):
        kb.update("nobody", x=kx, y=ky)
    assert dump(kb) == before


def test_forget_and_update(kb, built_two_rooms):
    t, _, _ = built_two_rooms
    kb.forget("desk1")
    old = kb.instance("table1")
    new = kb.update("table1", x=t.office[0] - 1.0, y=t.office[1] + 1.0)
    assert new["area"] == "office" and set(new["cells"]) != set(old["cells"])
    assert new["props"] == old["props"] and new["theta"] == old["theta"]
    assert kb.ground("the table in the office").entities == ["table1"]
    kb.forget("table1")
    assert kb.ground("the table").status == "NONE"


def test_a_label_with_a_number_is_also_said_in_words(kb0):
    """A recogniser hears letters only: "office12" is also "office twelve", and grounds to it."""
    for label, spoken in (("office12", "office twelve"), ("desk07", "desk zero seven"), ("lab105", "lab one hundred five"),
                          ("room1234", "room one two three four"), ("shelf40", "shelf forty"), ("cup3", "cup three")):
        kb0.add_instance(label, "Table", x=10.0, y=float(len(label)))
        assert spoken in kb0.label_names(label)
        assert kb0.ground(f"the {spoken}").entities == [label]
    kb0.add_instance("office_12", "Office", x=20.0, y=0.0)
    assert kb0.label_names("office_12") == ["office 12", "office twelve"]
    assert kb0.label_names("table1") == ["table 1", "table one", "table1"]
    assert kb0.label_names("kitchen") == ["kitchen"]
    with pytest.raises(KnowbotError, match="no instance labelled nowhere1"):
        kb0.label_names("nowhere1")


def test_save_and_load_round_trip(kb, built_two_rooms, tmp_path):
    t, _, _ = built_two_rooms
    kb.memorize("socket", x=t.office[0], y=t.office[1] - 1.5, theta=1.0, colour="white", props={"voltage": 230},
                on_conflict="keep")
    kb.set_robot(1.0, 2.0, 0.5)
    d = kb.save(tmp_path / "wk")
    kb2 = KnowledgeBase.load(d)
    try:
        assert dump(kb2) == dump(kb)
        assert kb2.stats() == kb.stats()
        assert kb2.instance("socket1")["props"] == {"colour": "white", "voltage": 230}
        # generated labels continue from where they were
        assert kb2.memorize("socket", x=t.kitchen[0] + 1.5, y=t.kitchen[1], on_conflict="keep").label == "socket2"
        kb2.save(d)  # saving over an existing directory replaces it whole
        kb3 = KnowledgeBase.load(d)
        assert dump(kb3) == dump(kb2)
        kb3.close()
    finally:
        kb2.close()
    assert not [p for p in d.parent.iterdir() if p.name.startswith(".wk.")]


def test_load_errors(tmp_path):
    with pytest.raises(KnowbotError, match="cannot read"):
        KnowledgeBase.load(tmp_path / "none")
    (tmp_path / "w").mkdir()
    (tmp_path / "w" / "world.json").write_text("{not json")
    with pytest.raises(KnowbotError, match="not a world knowledge file"):
        KnowledgeBase.load(tmp_path / "w")
    (tmp_path / "w" / "world.json").write_text(json.dumps({"format": "other"}))
    with pytest.raises(KnowbotError, match="not a knowbot.world_knowledge"):
        KnowledgeBase.load(tmp_path / "w")


@pytest.mark.parametrize("label", ["x), halt, (y", "'; shell('touch /tmp/knowbot_pwned')", "a\"b\\c\n",
                                   "é ü 中", "halt.", "X", "_", "[]", "'"])
def test_labels_are_data_never_code(kb, built_two_rooms, label):
    t, _, _ = built_two_rooms
    marker = Path("/tmp/knowbot_pwned")
    if marker.exists():
        marker.unlink()
    r = kb.memorize("fridge", label=label, x=t.office[0] + 1.2, y=t.office[1] + 1.2, on_conflict="keep")
    assert r.label == label
    assert kb.instance(label)["label"] == label
    assert label in [i["label"] for i in kb.instances("Fridge")]
    assert kb.ground("the fridge").entities == [label]
    kb.update(label, x=t.office[0] + 1.0, y=t.office[1] + 1.3)
    kb.forget(label)
    assert not marker.exists()
    assert kb.stats()["instances"] >= 5  # the engine is alive and the KB intact


def test_words_are_data_never_code(kb):
    for text in ["the socket'), halt, ('", "shell('touch /tmp/knowbot_pwned')", "the fridge near X"]:
        try:
            kb.ground(text)
        except KnowbotError:
            pass
    with pytest.raises(KnowbotError, match="unknown concept"):
        kb.memorize("x), halt, (y", x=1.0, y=1.0)
    assert not Path("/tmp/knowbot_pwned").exists()
    assert kb.ground("the kitchen").entities == ["kitchen"]


def test_world_pl_is_read_as_data(built_two_rooms, tmp_path):
    t, sgm, _ = built_two_rooms
    with KnowledgeBase() as kb:
        with pytest.raises(KnowbotError, match=r"evil\.pl:3: not a semantic map fact"):
            kb._call("load_map", text=":- encoding(utf8).\nmap_info(resolution, 0.05).\n:- shell('touch /tmp/knowbot_pwned').\n",
                     source="evil.pl")
        assert not Path("/tmp/knowbot_pwned").exists()
        with pytest.raises(KnowbotError, match=r"evil\.pl:1: syntax error"):
            kb._call("load_map", text="cell(c0, 0, 0, 1.0\n", source="evil.pl")
        kb.load_semantic_map(sgm)
        assert kb.stats()["cells"] == len(sgm.cells)


def test_engine_serves_many_threads(kb):
    import threading

    errors, results = [], []

    def work():
        try:
            for _ in range(30):
                results.append(kb.ground("the table in the kitchen").entities == ["table1"])
        except Exception as e:  # noqa: BLE001
            errors.append(e)

    ts = [threading.Thread(target=work) for _ in range(4)]
    for th in ts:
        th.start()
    for th in ts:
        th.join()
    assert not errors and len(results) == 120 and all(results)


def test_object_in_unexplored_space_contradicts_the_map(two_rooms):
    t = two_rooms
    wp = write_world(t.folder, t.world(rooms=t.tags(), objects=[
        {"label": "s", "concept": "Socket", "pose": [*t.outside, 0.0], "size": [0.1, 0.1]}]))
    with pytest.raises(KnowbotError, match=r"objects\[0\]\.pose.*unknown space"):
        KnowledgeBase.from_world(wp)
