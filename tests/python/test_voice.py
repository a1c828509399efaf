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
    # a word the robot learns is in the next grammar; a label with digits is, spelled ("plant one")
    agent.parser.learn("ficus", concept="Plant")
    g3 = voiced._activate()
    assert voiced.recognizer.accepts("go to the ficus", g3) and not voiced.recognizer.accepts("go to the ficus", g0)
    assert "plant1" not in voiced.recognizer.grammar(g3)
    assert voiced.recognizer.accepts("go to the plant one", g3) and not voiced.recognizer.accepts("go to the plant one", g0)
    assert agent.parser.parse("go to the plant one")[0].elements[0].text == "to the plant one"


def test_silence_leaves_the_robot_doing_what_it_did(voiced):
    from robot_fakes import Seen

    agent = voiced.agent
    agent.hear("memorize")
    h = voiced.hear(np.zeros(16000, np.int16))  # the user says nothing while pointing
    assert h.rejected and h.replies == [] and agent.contexts() == ["CCategorize"]
    voiced.seen["now"] = Seen(15.0, 5.0)
    assert agent.hear("this is the plant")[-1] == "I have memorized a plant."


# ---- enrollment: the robot adapts its recogniser to the user's voice ---------------------------------
def _adaptation_missing() -> list[str]:
    from knowbot.language.adapt import tools_missing

    return tools_missing()


# measured with the 25 first prompts (espeak-ng en-us), on the office's command grammar: the plain model
# hears "go from a kitchen" (0.93), "open a desk" (0.94), "open a printer" (0.88), "open under you" (0.93);
# the adapted one all four word for word, 0.67-0.72 (the channel of the fixture rejects below 0.3)
GO_TO = ["go to the kitchen", "go to the desk", "go to the printer", "go to the bin"]


@pytest.mark.skipif(bool(_adaptation_missing()), reason="speaker adaptation needs SphinxTrain's tools (make deps)")
def test_enrollment_adapts_the_recogniser_and_keeps_its_grammars(voiced, tmp_path):
    from knowbot.behaviours.voice import ENROLL_DONE, ENROLL_REQUEST, VoiceChannel
    from knowbot.experiments.speech import _utterance_audio
    from knowbot.language.adapt import enrollment_prompts, load_adapted

    g0 = voiced._activate()
    audio = {c: _utterance_audio(c, "en-us") for c in GO_TO}

    def heard() -> list[str]:
        return [voiced.recognizer.recognize(audio[c], grammar=g0).text for c in GO_TO]

    plain = heard()
    assert voiced.recognizer.model is None
    e = voiced.enroll(tmp_path / "model", enrollment_prompts()[:25], progress=False)
    assert voiced.recognizer.model == str(tmp_path / "model") == e.model.path
    assert load_adapted(tmp_path / "model").aligned == 25 == e.prompts
    # the simulated user's voice is its accent, as `knowbot adapt --voice` records it
    assert load_adapted(tmp_path / "model").accent == voiced.user_voice == voiced.recognizer.accent
    assert e.robot == [ENROLL_REQUEST, ENROLL_DONE]
    assert (tmp_path / "enroll_request_1.wav").is_file() and (tmp_path / "enroll_done_1.wav").is_file()
    # the grammars it had are still there, and still cached by their names
    assert g0 in voiced.recognizer.grammars and voiced.recognizer.active == g0 and voiced._activate() == g0
    adapted = heard()
    assert adapted == GO_TO, (plain, adapted)
    assert sum(a == b for a, b in zip(plain, GO_TO)) < len(GO_TO), plain
    # a channel can start with an adaptation made before
    assert VoiceChannel(voiced.agent, model=tmp_path / "model").recognizer.model == str(tmp_path / "model")


def test_voice_options_need_voice(run_cli, tmp_path):
    for command in ("demo", "chat"):
        rc, out, err = run_cli(command, "--enroll", "--out" if command == "demo" else "--kb", tmp_path / command)
        assert rc == 2 and "--enroll" in err and "needs --voice" in err, err
        rc, out, err = run_cli(command, "--voice-model", tmp_path, "--kb" if command == "chat" else "--out",
                               tmp_path / command)
        assert rc == 2 and "--voice-model" in err and "needs --voice" in err, err
        rc, out, err = run_cli(command, "--voice", "--enroll", "--voice-model", tmp_path)
        assert rc == 2 and "not allowed with" in err, err
    assert not (tmp_path / "demo").exists() and not (tmp_path / "chat").exists()


def test_a_bad_voice_model_is_an_error(run_cli, tmp_path):
    (tmp_path / "empty").mkdir()
    for command in ("demo", "chat"):
        rc, out, err = run_cli(command, "--voice", "--voice-model", tmp_path / "nope")
        assert rc == 2 and err.strip() == f"knowbot: error: {tmp_path / 'nope'}: no such acoustic model or " \
                                           "adaptation directory", err
        rc, out, err = run_cli(command, "--voice", "--voice-model", tmp_path / "empty")
        assert rc == 2 and "not an acoustic model" in err and str(tmp_path / "empty") in err, err
