"""Sensing descriptors (thesis §5.1.1, Table 5.1): the descriptor sets, sensing, the knowledge-base facts,
the sd_grounding counts, Bayes' rule, and the extractor psi."""
from __future__ import annotations

import pytest

from knowbot.errors import KnowbotError
from knowbot.kb import KnowledgeBase
from knowbot.language import Lexicon
from knowbot.profile import (BLOCKS_DESCRIPTORS, DESCRIPTOR_SETS, DescriptorExtractor, DescriptorKB, SensingDescriptor,
                             bayes_grounding, descriptor_set)
from knowbot.profile.descriptors import SensingContext


def test_table_5_1_descriptors_and_values():
    d = {x.name: x.values for x in BLOCKS_DESCRIPTORS}
    assert d == {"colour": ("blue", "brown", "yellow", "green", "red", "orange", "purple"),
                 "shape": ("triangular", "cubic", "bridge-shaped", "rectangular", "cylindric"),
                 "block_id": ("first", "second", "third", "fourth", "fifth"),
                 "height": ("short", "tall"), "width": ("narrow", "wide"), "location": ("left", "center", "right")}
    for world in ("office", "home"):
        assert [x.name for x in DESCRIPTOR_SETS[world]] == ["colour", "size", "position"]
    assert [x.name for x in descriptor_set("blocks", ["shape", "colour"])] == ["colour", "shape"]
    with pytest.raises(KnowbotError, match="no descriptor 'smell'"):
        descriptor_set("blocks", ["smell"])
    with pytest.raises(KnowbotError, match="no descriptor set"):
        descriptor_set("garden")


def test_descriptor_definitions_are_checked():
    with pytest.raises(KnowbotError, match="kind"):
        SensingDescriptor("x", ("a",), kind="smell", property="x")
    with pytest.raises(KnowbotError, match="2 values"):
        SensingDescriptor("h", ("short", "medium", "tall"), kind="threshold", property="height", threshold=1)
    with pytest.raises(KnowbotError, match="not a value"):
        SensingDescriptor("c", ("red",), property="colour", synonyms={"crimson": "scarlet"})


def test_sensing_each_kind():
    ctx = SensingContext(robot=(0.0, 0.0, 0.0), sizes={"Cabinet": [1.0, 1.0, 2.0, 4.0]})
    by = {d.name: d for d in BLOCKS_DESCRIPTORS}
    inst = {"label": "b", "concept": "Block", "x": 1.0, "y": 0.5,
            "props": {"colour": "Red", "shape": "cylindric", "qr": 5, "height": 0.15, "width": 0.05}}
    assert [by[n].sense(inst, ctx) for n in ("colour", "shape", "block_id", "height", "width", "location")] == \
        ["red", "cylindric", "fifth", "tall", "narrow", "left"]  # 26.6 deg to the robot's left
    assert by["location"].sense({**inst, "y": -0.5}, ctx) == "right"
    assert by["location"].sense({**inst, "y": 0.05}, ctx) == "center"
    assert by["block_id"].sense({**inst, "props": {"qr": 7}}, ctx) is None
    size = DESCRIPTOR_SETS["office"][1]
    cab = {"concept": "Cabinet", "props": {"width": 2.0, "depth": 2.0}}  # 4 m^2 against a median of 1.5
    assert size.sense(cab, ctx) == "big"
    assert size.sense({"concept": "Cabinet", "props": {"width": 1.0, "depth": 1.0}}, ctx) == "small"
    assert size.sense({"concept": "Cabinet", "props": {"width": 1.5, "depth": 1.0}}, ctx) is None  # in between
    assert size.sense({"concept": "Sofa", "props": {"width": 2.0, "depth": 1.0}}, ctx) is None  # nothing to compare


@pytest.fixture()
def kb():
    with KnowledgeBase() as k:
        k.add_instance("cab1", "Cabinet", x=1.0, y=2.0, props={"colour": "grey", "width": 1.0, "depth": 0.5})
        k.add_instance("cab2", "Cabinet", x=3.0, y=2.0, props={"colour": "brown", "width": 2.0, "depth": 0.6})
        k.add_instance("cab3", "Cabinet", x=5.0, y=2.0, props={"colour": "grey", "width": 0.5, "depth": 0.4})
        k.set_robot(3.0, 0.0, 1.5707963)
        yield k


def test_descriptor_facts_in_the_knowledge_base(kb):
    dkb = DescriptorKB(kb, DESCRIPTOR_SETS["office"])
    assert {d["name"] for d in dkb.declared()} == {"colour", "size", "position"}
    assert dkb.sense() > 0
    got = dkb.sensed()
    assert got["cab2"] == {"colour": "brown", "size": "big", "position": "center"}
    assert got["cab1"]["position"] == "left" and got["cab3"]["position"] == "right"
    assert got["cab3"]["size"] == "small"
    info = {i.word: i.descriptor for i in dkb.classify(["grey", "gray", "large", "cylindric"])}
    assert info == {"grey": "colour", "gray": "colour", "large": "size", "cylindric": None}
    assert dkb.filter(["cab1", "cab2", "cab3"], ["grey"]) == ["cab1", "cab3"]
    assert dkb.filter(["cab1", "cab2", "cab3"], ["grey", "little"]) == ["cab3"]
    # a saved knowledge base knows its descriptors again
    dkb2 = DescriptorKB(kb)
    assert [d.name for d in dkb2.descriptors] == ["colour", "size", "position"]
    assert dkb2.descriptors[1].kind == "size"


def test_a_word_of_two_descriptors_is_refused_and_nothing_changes(kb):
    dkb = DescriptorKB(kb, DESCRIPTOR_SETS["office"])
    bad = [SensingDescriptor("colour", ("red",), property="colour"),
           SensingDescriptor("mood", ("red",), property="mood")]
    with pytest.raises(KnowbotError, match="already an instance of colour"):
        dkb.declare(bad)
    assert {d["name"] for d in dkb.declared()} == {"colour", "size", "position"}


def test_sd_grounding_counts_per_user(kb):
    dkb = DescriptorKB(kb, DESCRIPTOR_SETS["office"])
    assert dkb.add(["shiny", "old"], "cab1", user="ann") == {"shiny": 1, "old": 1}
    assert dkb.add("shiny", "cab1", user="ann", by=2) == {"shiny": 3}
    assert dkb.add("shiny", "cab1", user="bob") == {"shiny": 1}
    assert dkb.add("old", "cab1", user="ann", by=-1) == {}  # reaches 0: removed
    assert dkb.counts("ann") == {("shiny", "cab1"): 3}
    with pytest.raises(KnowbotError, match="no instance labelled nothing"):
        dkb.add("shiny", "nothing", user="ann")
    assert dkb.counts("ann") == {("shiny", "cab1"): 3}
    with pytest.raises(KnowbotError, match="user"):
        dkb.counts("")
    assert dkb.forget("bob") == 1 and dkb.counts("bob") == {}


def test_counts_and_descriptors_are_saved_with_the_world_knowledge(kb, tmp_path):
    dkb = DescriptorKB(kb, DESCRIPTOR_SETS["office"])
    dkb.sense()
    dkb.add("shiny", "cab2", user="ann", by=4)
    kb.save(tmp_path / "kb")
    with KnowledgeBase.load(tmp_path / "kb") as k2:
        d2 = DescriptorKB(k2)
        assert d2.counts("ann") == {("shiny", "cab2"): 4}
        assert d2.sensed() == dkb.sensed()
        assert d2.classify(["large"])[0].value == "big"


def test_bayes_rule_over_counts():
    counts = {("cylindric", "b5"): 3, ("cylindric", "b2"): 1, ("tall", "b5"): 1}
    # p(b5) = 4/5, p(cylindric|b5) = 3/4; p(b2) = 1/5, p(cylindric|b2) = 1: 0.6 against 0.2
    assert bayes_grounding(counts, ["cylindric"], ["b2", "b5"]) == pytest.approx({"b5": 0.75, "b2": 0.25})
    assert bayes_grounding(counts, ["cylindric", "tall"], ["b2", "b5"]) == pytest.approx({"b5": 1.0})
    assert bayes_grounding(counts, ["cylindric"], ["b2"]) == pytest.approx({"b2": 1.0})
    assert bayes_grounding(counts, ["wooden"], ["b2", "b5"]) == {}
    assert bayes_grounding({}, ["cylindric"], ["b5"]) == {}


@pytest.fixture(scope="module")
def psi():
    from knowbot.kb.engine import PROLOG_DIR

    with KnowledgeBase([PROLOG_DIR / "domain" / "blocks.pl"]) as k:
        yield DescriptorExtractor(Lexicon.from_kb(k))


@pytest.mark.parametrize("text, mods, head, desc", [
    ("the big red and cylindric block", ("big", "red", "cylindric"), "block", "the block"),
    ("the big red cylindric block", ("big", "red", "cylindric"), "block", "the block"),
    ("the big, red or cylindric block", ("big", "red", "cylindric"), "block", "the block"),
    ("the block", (), "block", "the block"),
    ("a bridge-shaped block near the door", ("bridge-shaped",), "block", "a block near the door"),
    ("the tall one", ("tall",), "one", "the object"),
    ("the shiny glorp", ("shiny",), "glorp", "the glorp"),
])
def test_psi_takes_the_modifiers_with_or_without_and(psi, text, mods, head, desc):
    ex = psi.extract(text)
    assert ex.modifiers == mods and ex.head_words == head and " ".join(ex.description) == desc


def test_psi_bad_input(psi):
    with pytest.raises(KnowbotError, match="empty"):
        psi.extract("   ")
    with pytest.raises(KnowbotError, match="a frame element"):
        psi.extract(42)
    assert not psi.extract("the shiny glorp").head_known


def test_updates_are_transactions(kb):
    dkb = DescriptorKB(kb, DESCRIPTOR_SETS["office"])
    dkb.sense()
    before = dkb.sensed()
    with pytest.raises(KnowbotError, match="no instance labelled ghost"):
        kb._call("sd_sense", facts=[["cab1", "colour", "red"], ["ghost", "colour", "red"]], replace=True)
    assert dkb.sensed() == before  # the first fact was taken back with the rest
    with pytest.raises(KnowbotError, match="not a sensing descriptor"):
        kb._call("sd_sense", facts=[["cab1", "smell", "pine"]])
    assert dkb.sensed() == before
    dkb.add("shiny", "cab1", user="ann")
    with pytest.raises(KnowbotError, match="no instance labelled ghost"):
        dkb.add(["shiny", "old"], "ghost", user="ann")
    assert dkb.counts("ann") == {("shiny", "cab1"): 1}
