"""Algorithm 3 as a dialogue in the blocks world of §5.1.2: unknown words named, another description
asked for, the words tried remembered, sd_grounding asserted with counts, Bayes' rule for a word used
before, feedback; the two-step baseline; the primitives; the CLI."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from knowbot.errors import KnowbotError
from knowbot.kb import KnowledgeBase
from knowbot.profile import BlocksWorld, DescriptorKB, ReferringDialogue, descriptor_set
from knowbot.profile.blocks import SimulatedUser


@pytest.fixture(scope="module")
def world():
    with BlocksWorld(["colour"], user="ann", random_state=1) as w:
        yield w


@pytest.fixture()
def w(world):
    world.reset(["colour"], random_state=1)
    return world


def test_the_five_blocks_and_every_command(w):
    t = w.truth()
    assert t["block1"] == {"colour": "blue", "shape": "triangular", "block_id": "first", "height": "short",
                           "width": "wide", "location": "left"}
    assert t["block2"]["shape"] == "cubic" and t["block2"]["width"] == "narrow"
    assert t["block3"]["shape"] == "bridge-shaped" and t["block3"]["location"] == "center"
    assert t["block4"] == {"colour": "green", "shape": "rectangular", "block_id": "fourth", "height": "tall",
                           "width": "narrow", "location": "right"}
    assert t["block5"]["shape"] == "cylindric" and t["block5"]["colour"] == "red"
    cmds = w.all_commands()
    assert len(cmds) == 150 and len({c.text for c in cmds}) == 5 * 22  # 22 distinct words: some are shared
    assert {c.primitive for c in cmds} == {"touch", "grab", "move", "point", "push"}


def test_unknown_word_is_named_then_learned_then_grounded_by_bayes(w):
    r = w.say("touch the cylindric block")
    assert r.outcome.status == "ask" and "'cylindric'" in r.message and r.executed is None
    r = w.say("the tall block")                       # height is unknown too: both remembered
    assert r.outcome.status == "ask" and "'tall'" in r.message and r.outcome.tried == ["cylindric", "tall"]
    assert w.descriptors.counts("ann") == {}
    r = w.say("touch the red block")                  # grounds: every word tried is associated
    assert r.outcome.status == "ok" and r.executed == ("touch", "block5")
    assert sorted(r.outcome.learned) == [("cylindric", "block5", 1), ("tall", "block5", 1)]
    assert w.say("yes").outcome.status == "confirmed"
    r = w.say("grab the cylindric block")             # used before: Bayes' rule over the counts
    assert r.executed == ("grab", "block5") and r.outcome.elements[0].how == "bayes"
    assert r.outcome.elements[0].posterior == pytest.approx({"block5": 1.0})
    w.feedback(True)
    assert w.descriptors.counts("ann")[("cylindric", "block5")] == 2
    r = w.say("push the cylindric block")
    assert r.executed == ("push", "block5")
    w.feedback(False)                                 # wrong: the count goes down
    assert w.descriptors.counts("ann")[("cylindric", "block5")] == 1
    assert w.dialogue.waiting_for == "description"


def test_rejected_entity_is_left_out_and_descriptions_combine(w):
    w.reset(["width"], random_state=3)
    r = w.say("touch the narrow block")               # blocks 2, 4, 5: the robot asks which
    assert r.outcome.status == "multi" and r.outcome.elements[0].entities == ["block2", "block4", "block5"]
    r = w.say("the fifth block")                      # unknown word, still several: asks about it
    assert r.outcome.status == "ask" and "'fifth'" in r.message


def test_a_description_made_only_of_unknown_words(w):
    before = w.kb.stats()
    r = w.say("grab the shiny glorp")
    assert r.outcome.status == "ask" and "'shiny'" in r.message and "'glorp'" in r.message
    assert r.executed is None and w.descriptors.counts("ann") == {} and w.kb.stats() == before
    r = w.say("grab the red block")                  # the dialogue goes on; the unknown head is not learned
    assert r.executed == ("grab", "block5")
    assert ("glorp", "block5") not in w.descriptors.counts("ann")


def test_bad_turns(w):
    with pytest.raises(KnowbotError, match="waiting for feedback"):
        w.feedback(True)
    with pytest.raises(KnowbotError, match="give a command first"):
        w.redescribe("the red block")
    assert w.say("the weather is nice").outcome.status == "not_understood"
    w.say("touch the cylindric block")
    assert w.say("yes").outcome.status == "ask"     # a yes is no description
    with pytest.raises(KnowbotError, match="no primitive"):
        w.execute("kick", "block1")
    with pytest.raises(KnowbotError, match="no block"):
        w.execute("touch", "block9")


def test_primitives_change_the_table(w):
    y = w.block("block3").y
    assert "holding block3" in w.execute("grab", "block3") and w.held == "block3"
    w.execute("push", "block3")
    assert w.block("block3").y == pytest.approx(y + 0.1)
    assert w.kb.instance("block3")["y"] == pytest.approx(y + 0.1)
    w.execute("move", "block3")
    assert w.block("block3").y == pytest.approx(y)
    w.reset(["colour"])
    assert w.log == [] and w.held is None


def test_two_step_baseline_grounds_directly_so_a_word_it_cannot_sense_matches_nothing():
    import random

    with BlocksWorld(["colour"], pipeline="two-step", on_multi="random", random_state=0) as b:
        r = b.say("touch the cylindric block")  # no block is known to be cylindric: the robot does not see it
        assert r.outcome.status == "none" and r.executed is None and "cylindric" in r.message
        assert "understand" not in r.message  # it cannot tell which word it lacks (ours names it)
        assert b.say("touch the red block").executed == ("touch", "block5")
        b.feedback(True)
        assert b.descriptors.counts() == {}  # nothing learned
        r = b.say("touch the cylindric block")
        assert r.outcome.status == "none"  # not even after the user said what it meant
        # the user changes the property until it grounds: never a wrong block with colour unique
        b.reset(["colour"], random_state=0)
        cmd = next(c for c in b.all_commands() if c.text == "grab the cylindric block")
        for seed in range(5):
            n, ok = SimulatedUser(random.Random(seed), adaptive=False).run(b, cmd)
            assert ok and n >= 2
        assert b.log == [("grab", "block5")] * 5
    # the other reading: the words it cannot sense dropped, a random block among all five
    with BlocksWorld(["colour"], pipeline="two-step", on_multi="random", random_state=0,
                     unknown_words="ignore") as b:
        r = b.say("touch the cylindric block")
        assert r.outcome.status == "ok" and r.outcome.elements[0].how == "choice"
        assert r.outcome.elements[0].entities[0] in {f"block{k}" for k in range(1, 6)}
    with pytest.raises(KnowbotError, match="unknown_words"):
        BlocksWorld(["colour"], pipeline="two-step", unknown_words="drop")


def test_simulated_user_insists_until_the_block_meant(w):
    import random

    cmd = next(c for c in w.all_commands() if c.text == "grab the cylindric block")
    n, ok = SimulatedUser(random.Random(0)).run(w, cmd)
    assert ok and n >= 2  # cylindric is unknown: at least one more description
    n2, ok2 = SimulatedUser(random.Random(0)).run(w, cmd)
    assert ok2 and n2 == 1  # learned


def test_referring_in_a_world_with_size_colour_position():
    with KnowledgeBase() as kb:
        kb.add_instance("cab1", "Cabinet", x=1.0, y=3.0, props={"colour": "grey", "width": 1.0, "depth": 0.5})
        kb.add_instance("cab2", "Cabinet", x=3.0, y=3.0, props={"colour": "grey", "width": 2.0, "depth": 0.6})
        kb.add_instance("cab3", "Cabinet", x=5.0, y=3.0, props={"colour": "white", "width": 0.5, "depth": 0.4})
        kb.set_robot(3.0, 2.0, 1.5707963)  # facing the cabinets: cab1 on its left, cab3 on its right
        dkb = DescriptorKB(kb, descriptor_set("office"))
        dkb.sense()
        assert {e: v["position"] for e, v in dkb.sensed().items()} == {"cab1": "left", "cab2": "center",
                                                                       "cab3": "right"}
        d = ReferringDialogue(kb, dkb, user="luca")
        assert d.command("bring me the big grey cabinet").entity == "cab2"
        d.feedback(True)
        o = d.command("go to the wooden cabinet")
        assert o.status == "ask" and "'wooden'" in o.message
        o = d.redescribe("the one on the left")  # a relation the knowledge base grounds (robot-relative)
        assert o.entity == "cab1" and o.learned == [("wooden", "cab1", 1)]
        d.feedback(True)
        assert d.command("go to the left cabinet").entity == "cab1"  # the position descriptor
        d.feedback(True)
        assert d.command("go to the wooden cabinet").entity == "cab1"


def test_blocks_cli(tmp_path):
    lines = "touch the cylindric block\nthe red one\nyes\ngrab the cylindric block\nyes\n"
    p = subprocess.run([sys.executable, "-m", "knowbot", "blocks", "--known", "colour", "--json", "--save",
                        str(tmp_path / "kb")], input=lines, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    docs = [json.loads(x) for x in p.stdout.splitlines()]
    assert [d["status"] for d in docs] == ["ask", "ok", "confirmed", "ok", "confirmed"]
    assert docs[3]["executed"] == ["grab", "block5"]
    with KnowledgeBase.load(tmp_path / "kb") as kb:
        assert DescriptorKB(kb).counts() == {("cylindric", "block5"): 2}
    p = subprocess.run([sys.executable, "-m", "knowbot", "blocks", "--known", "smell"], input="", capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 2 and "no descriptor 'smell'" in p.stderr
