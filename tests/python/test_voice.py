"""The robot's voice channel: speech to the dialogue through the grammars of the active contexts, the
robot's answers synthesised; silence and noise handled in the dialogue."""
from __future__ import annotations

import numpy as np
import pytest

from knowbot.behaviours.agent import Agent
from knowbot.kb import KnowledgeBase
from knowbot.language.speech import espeak_available
from knowbot.sim import world_path
from knowbot.sim.simulator import Simulation
from knowbot.sim.tour import _empty_world

pytestmark = pytest.mark.skipif(not espeak_available(), reason="espeak-ng is not installed (apt-get install espeak-ng)")


@pytest.fixture(scope="module")
def office():
    return Simulation(world_path("office"))


@pytest.fixture
def voiced(office, tmp_path):
    from knowbot.behaviours.voice import VoiceChannel

    office.robot.stop()
    office.robot.pose = (6.0, 8.6, 0.0)
    kb = KnowledgeBase()
    kb.load_semantic_map(office.sgm)
    kb.load_world(_empty_world(office.world))
    seen = {"now": None}
    agent = Agent(office.robot, kb, perceive=lambda purpose: seen["now"], tick=office.tick)
    v = VoiceChannel(agent, out_dir=tmp_path, threshold=0.3)
    v.seen = seen
    yield v
    kb.close()


def test_silence_is_silence_and_noise_is_not_understood(voiced):
    h = voiced.hear(np.zeros(16000, np.int16))
    assert h.rejected and h.replies == []  # the robot goes on listening
    noise = np.random.default_rng(0).normal(0, 3000, 16000).astype(np.int16)
    h = voiced.hear(noise)
    assert h.rejected and h.text == ""
    assert h.replies == ["Sorry, I did not understand."]
    assert h.reply_audio and all(p.endswith(".wav") for p in h.reply_audio)


def test_a_spoken_command_reaches_the_dialogue_and_is_answered_aloud(voiced, tmp_path):
    h = voiced.say_as_user("go home")
    assert h.text == "go home", h
    assert h.replies[0] == "OK. I am going home."
    assert (tmp_path / "001_user.wav").is_file() and (tmp_path / "001_robot_1.wav").is_file()


def test_the_grammar_follows_the_context_and_the_lexicon(voiced):
    from robot_fakes import Seen

    agent = voiced.agent
    assert voiced.grammar_sets() == ["command"]
    g0 = voiced._activate()
    assert voiced._activate() == g0  # nothing changed: the same grammar
    agent.hear("memorize")  # the robot waits for the dot and the name: the categorise grammar is on
    assert voiced.grammar_sets() == ["command", "categorize"]
    g1 = voiced._activate()
    assert g1 != g0 and voiced.recognizer.accepts("it is a plant", g1)
    assert not voiced.recognizer.accepts("it is a plant", g0)
    voiced.seen["now"] = Seen(15.0, 5.0)
    assert agent.hear("this is the plant")[-1] == "I have memorized a plant."
    assert voiced.grammar_sets() == ["command"]
    assert voiced._activate() != g0  # the label joined the lexicon: the command grammar is built again
    # a word the robot learns is in the next grammar (a label with digits is not: nobody says "plant1")
    agent.parser.learn("ficus", concept="Plant")
    g3 = voiced._activate()
    assert voiced.recognizer.accepts("go to the ficus", g3) and not voiced.recognizer.accepts("go to the ficus", g0)
    assert "plant1" not in voiced.recognizer.grammar(g3)


def test_silence_leaves_the_robot_doing_what_it_did(voiced):
    from robot_fakes import Seen

    agent = voiced.agent
    agent.hear("memorize")
    h = voiced.hear(np.zeros(16000, np.int16))  # the user says nothing while pointing
    assert h.rejected and h.replies == [] and agent.contexts() == ["CCategorize"]
    voiced.seen["now"] = Seen(15.0, 5.0)
    assert agent.hear("this is the plant")[-1] == "I have memorized a plant."
