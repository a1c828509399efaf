"""The behaviours (Petri Net Plans) through their success and failure branches, on the simulated robot in
the office world; the dialogues of the thesis's tables; the tour end to end; chat sessions."""
from __future__ import annotations

import io
import math

import pytest

from knowbot.behaviours.agent import Agent
from knowbot.behaviours.plans import all_plans
from knowbot.kb import KnowledgeBase
from knowbot.sim import world_path
from knowbot.sim.simulator import Simulation
from knowbot.sim.tour import _empty_world

from robot_fakes import Seen




@pytest.fixture(scope="module")
def office():
    sim = Simulation(world_path("office"))
    return sim


@pytest.fixture
def agent(office):
    sim = office
    sim.robot.stop()
    sim.robot.pose = (6.0, 8.6, 0.0)
    kb = KnowledgeBase()
    kb.load_semantic_map(sim.sgm)
    kb.load_world(sim.world)  # the office's objects known
    seen: dict[str, Seen | None] = {"now": None}
    a = Agent(sim.robot, kb, perceive=lambda purpose: seen["now"], user_position=lambda: (7.0, 8.6), tick=sim.tick)
    a.seen = seen
    yield a
    kb.close()


def test_every_plan_builds_and_has_a_goal():
    plans = all_plans()
    assert {"Main", "Memorize", "GoToPlace", "Forget", "Update", "Home", "Follow", "Turn", "LookAt", "GetCloser",
            "TellObjectKnown", "StopRobot"} <= set(plans)
    for name, p in plans.items():
        if name != "Main":
            assert any("goal" in pl.label or pl.label == "goal" for pl in p.places) or p.goal_places, name


def test_gotoplace_branches(agent):
    r = agent.hear("go to the kitchenette")
    assert r == ["OK. I am going to the kitchenette.", "I have arrived."]
    assert agent.robot.sim.area_of(*agent.robot.pose[:2]) == "kitchenette"
    # the thesis's dialogue: many sockets, which one? the one close to the emergency door
    assert agent.hear("go to the socket") == ["There are many sockets in the environment. Which one do you mean?"]
    assert agent.contexts() == ["CWhichPlace"]
    r = agent.hear("the one close to the emergency door")
    assert r == ["OK. I am going to the socket.", "I have arrived."]
    i = agent.kb.instance("socket13")
    assert math.hypot(agent.robot.pose[0] - i["x"], agent.robot.pose[1] - i["y"]) < 1.5
    assert agent.hear("go to the socket")[0].startswith("There are many")
    assert agent.hear("any") == ["OK. I am going to the closest socket.", "I have arrived."]
    r = agent.hear("go to the sofa")
    assert r == ["I do not know where the sofa is. Usually it is in a living room."]
    assert agent.hear("go to the recycle bin")[0].startswith("There are many")
    assert agent.hear("hmm")[0].startswith("I do not know that")  # no known name in the answer
    assert agent.contexts() == []


def test_unreachable_goal(agent):
    agent.kb.add_instance("safe1", "Cabinet", x=0.05, y=0.05, theta=0.0)  # in the corner wall
    agent.parser.learn("safe1", label="safe1", concept="Cabinet")
    r = agent.hear("go to safe1")
    assert r[0] == "OK. I am going to the cabinet." and r[1].startswith("I cannot get there")


@pytest.fixture
def learner(office):
    """A robot that knows the map and the rooms only."""
    sim = office
    sim.robot.stop()
    sim.robot.pose = (6.0, 8.6, 0.0)
    kb = KnowledgeBase()
    kb.load_semantic_map(sim.sgm)
    kb.load_world(_empty_world(sim.world))
    seen: dict[str, Seen | None] = {"now": None}
    a = Agent(sim.robot, kb, perceive=lambda purpose: seen["now"], tick=sim.tick)
    a.seen = seen
    yield a
    kb.close()


def test_memorize_dialogues(learner):
    agent = learner
    kb = agent.kb

    def tag(spot, words):
        agent.seen["now"] = None
        assert agent.hear("memorize") == ["I am ready to memorize an object."]
        agent.seen["now"] = spot
        return agent.hear(f"this is the {words}")

    # nothing pointed
    assert agent.hear("memorize") == ["I am ready to memorize an object."]
    r = agent.hear("this is the cabinet")  # spoken without pointing: one answer, the naming is dropped
    assert r == ["I cannot see the laser dot. Please point at the object and try again."]
    assert tag(Seen(15.0, 5.0), "plant") == ["*beep*", "I have memorized a plant."]  # lab1
    # the thesis's tables: a cabinet is known here, the user says book cabinet
    assert tag(Seen(28.6, 4.3), "cabinet")[-1] == "I have memorized a cabinet."  # office3
    r = tag(Seen(28.6, 4.3), "book cabinet")
    assert r[-1] == "I already know that a cabinet is here. Now I know that this is a book cabinet."
    # a socket is known here; the user says fire extinguisher, then no
    assert tag(Seen(34.6, 4.3), "socket")[-1] == "I have memorized a socket."  # lab2
    r = tag(Seen(34.6, 4.3), "fire extinguisher")
    assert r[-1] == "I know that a socket is also here. Should I keep it in my memory?"
    assert agent.contexts() == ["CConfirm"]
    assert agent.hear("no") == ["Ok, I have removed the socket and I have memorized the fire extinguisher."]
    # keep
    tag(Seen(34.6, 4.3), "plug")
    assert agent.hear("yes")[-1].startswith("Ok, I have kept it and I have memorized the socket")
    # neither yes nor no
    tag(Seen(40.1, 4.3), "chair")  # storage
    assert tag(Seen(40.1, 4.3), "printer")[-1].endswith("Should I keep it in my memory?")
    assert agent.hear("maybe later") == ["I did not memorize anything."]
    # a label it cannot read, twice
    agent.seen["now"] = None
    agent.hear("memorize")
    agent.seen["now"] = Seen(3.6, 5.5)
    assert agent.hear("blah blah") == ["*beep*", "What is it?"]
    assert agent.hear("flibber") == ["I did not understand what it is."]
    assert kb.instance("fire_extinguisher1")["concept"] == "FireExtinguisher"
    assert {i["concept"] for i in kb.instances("Object")} >= {"Plant", "BookCabinet", "FireExtinguisher", "Socket",
                                                              "Chair"}


def test_other_behaviours(agent):
    kb = agent.kb
    assert agent.hear("turn left") == ["OK, I am turning."]
    assert abs(agent.robot.pose[2] - math.pi / 2) < 0.1
    assert agent.hear("look at me") == ["OK."]
    assert agent.hear("come closer") == ["I am coming."]
    assert math.hypot(agent.robot.pose[0] - 7.0, agent.robot.pose[1] - 8.6) < 1.0
    assert agent.hear("forget the coffee machine") == ["I have forgotten the coffee machine."]
    assert agent.hear("go to the coffee machine")[0].startswith("I do not know where the coffee machine is")
    assert agent.hear("forget the flux capacitor")[0].startswith("I do not know")
    assert agent.hear("forget the socket") == ["There are many sockets. Please tell me which one."]
    agent.seen["now"] = None
    assert agent.hear("update the fridge") == ["Please point at the fridge where it is now."]
    agent.seen["now"] = Seen(14.0, 15.0)
    r = agent.hear("there")
    assert r[-1] == "I have updated the position of the fridge."
    assert abs(kb.instance("fridge1")["x"] - 14.0) < 1e-6
    agent.seen["now"] = Seen(14.0, 15.0)
    assert agent.hear("what is this") == ["*beep*", "This is the fridge."]
    assert agent.hear("go home") == ["OK. I am going home.", "I have arrived."]
    assert agent.hear("stop") == ["OK, I stop."]
    assert agent.hear("") == []  # silence: the robot waits
    assert agent.hear("colourless green ideas sleep furiously") == ["Sorry, I did not understand."]


def test_follow_and_stop(office):
    from knowbot.sim.users import SimUser, UserProfile

    sim = office
    sim.robot.stop()
    sim.robot.pose = (6.0, 8.6, 0.0)
    with KnowledgeBase() as kb:
        kb.load_semantic_map(sim.sgm)
        user = SimUser(sim, UserProfile("u"), label="follow_user")
        user.person.x, user.person.y = 5.0, 8.6  # in front of the robot, which faces west
        sim.robot.pose = (6.0, 8.6, math.pi)
        a = Agent(sim.robot, kb, user_position=lambda: user.position, tick=sim.tick, user_label="follow_user")
        assert a.hear("follow me") == ["I am following you."]
        user.walk_to(2.0, 8.6)  # (paolo stands in the corridor to the east)
        for _ in range(400):
            sim.tick()
            a.run_until_waiting()
            if not user.person.path:
                break
        for _ in range(30):
            sim.tick()
            a.run_until_waiting()
        assert math.hypot(sim.robot.pose[0] - 2.0, sim.robot.pose[1] - 8.6) < 2.0
        assert a.hear("") == [] and sim.robot.following  # silence does not stop it
        assert a.hear("stop") == ["OK, I have stopped following you."]
        # the user walks out of view: the robot says it lost them
        a.hear("follow me")
        user.person.x, user.person.y = 40.0, 12.0  # gone, behind walls
        for _ in range(60):
            sim.tick()
            a.run_until_waiting()
        assert "I have lost you. I am stopping here." in a.said
        del sim.people["follow_user"]


@pytest.mark.parametrize("world", ["office", "home"])
def test_tour_end_to_end(world, tmp_path):
    from knowbot.sim.tour import run_tour

    r = run_tour(world, out=tmp_path)
    assert r.commands >= 30
    said = [x for t in r.turns for x in t.robot]
    assert "I am following you." in said and any(x.startswith("OK. I am going to") for x in said)
    assert "*beep*" in said and any(x.startswith("I have memorized") for x in said)
    assert len(r.learned) >= 2  # objects learned through perception and dialogue
    concepts = [x["concept"] for x in r.learned]
    if len(set(concepts)) < len(concepts):  # a concept learned twice: the robot asked which one
        assert any("Which one do you mean?" in x for x in said)
    assert all(x["error_m"] < 1.0 for x in r.learned)
    assert (tmp_path / "transcript.txt").is_file() and (tmp_path / "tour_map.png").is_file()
    assert (tmp_path / "knowledge" / "world.json").is_file()


def test_chat_keeps_the_knowledge_between_sessions(run_cli, monkeypatch, tmp_path):
    kb = tmp_path / "kb"
    monkeypatch.setattr("sys.stdin", io.StringIO("go to the kitchenette\nmemorize\n/point fridge1\n"
                                                 "this is the fridge\n/quit\n"))
    rc, out, err = run_cli("chat", "--kb", kb)
    assert rc == 0, err
    assert "ROBOT: I have memorized a fridge." in out
    assert (kb / "world.json").is_file()
    monkeypatch.setattr("sys.stdin", io.StringIO("go home\ngo to the fridge\n/quit\n"))
    rc, out, err = run_cli("chat", "--kb", kb)
    assert rc == 0, err
    assert "ROBOT: OK. I am going to the fridge." in out  # learned in the first session


def test_recognize_object_by_the_views_of_what_was_memorized(office):
    """TellObjectKnown -> RecognizeObject (thesis Fig. 3.7): nothing is known where the user points, so the
    robot matches the object's view against the views of the objects it memorized."""
    from knowbot.perception import Tagger, camera_extrinsics
    from knowbot.perception.synthetic import DepthNoise, LaserPointer, SimObject, SimScene

    from perception_scenes import CAMERA, texture

    tagger = Tagger(extrinsics=camera_extrinsics(CAMERA.mount_height, CAMERA.tilt))

    def tagged(tex_seed, x, y, theta, robot, seed):
        scene = SimScene([SimObject.box("o", x, y, theta, 0.5, 0.3, 0.5, texture=texture(tex_seed))])
        th = robot[2]
        hand = (robot[0] + 0.3 * math.cos(th) + 0.8 * math.sin(th), robot[1] + 0.3 * math.sin(th) - 0.8 * math.cos(th), 1.3)
        shot = scene.render(CAMERA, robot, LaserPointer(hand, scene.objects[0].front_point(0.0, 0.6)), DepthNoise(seed=seed))
        r = tagger.tag(shot.frame, shot.dot, robot_pose=robot)
        assert r.tagged
        return r

    sim = office
    sim.robot.stop()
    kb = KnowledgeBase()
    kb.load_semantic_map(sim.sgm)
    kb.load_world(_empty_world(sim.world))
    last = {"r": None}
    a = Agent(sim.robot, kb, perceive=lambda purpose: last["r"].signature if last["r"] else None, tick=sim.tick,
              view=lambda: last["r"].view if last["r"] else None)
    base = (15.0, 5.0)  # lab1
    try:
        a.hear("memorize")
        last["r"] = tagged(1, base[0] + 1.6, base[1], math.pi, (base[0], base[1], 0.0), 50)
        assert a.hear("this is the plug")[-1] == "I have memorized a socket."
        assert len(a.gallery) == 1
        # another plug, elsewhere, seen from another pose: nothing is known there
        robot = (base[0] + 0.5, base[1] + 0.3, 0.2)
        last["r"] = tagged(1, base[0] + 2.3, base[1] + 0.9, math.pi + 0.5, robot, 52)
        assert math.hypot(last["r"].signature.x - (base[0] + 1.6), last["r"].signature.y - base[1]) > 0.5
        r = a.hear("what is this")
        assert r[-1] == "I do not know this object, but it looks like a socket, like the socket."
        # an object that looks like nothing memorized
        last["r"] = tagged(7, base[0] + 2.3, base[1] + 0.9, math.pi + 0.5, robot, 53)
        assert a.hear("what is this")[-1] == "I do not know this object."
        # the known one: it is named
        last["r"] = tagged(1, base[0] + 1.6, base[1], math.pi, (base[0], base[1], 0.0), 54)
        assert a.hear("what is this")[-1] == "This is the socket."
        # forgotten, it is no model any more
        assert a.hear("forget the socket")[-1].startswith("I have forgotten")
        last["r"] = tagged(1, base[0] + 2.3, base[1] + 0.9, math.pi + 0.5, robot, 55)
        assert a.hear("what is this")[-1] == "I do not know this object."
    finally:
        kb.close()


def test_silence_and_a_very_long_utterance_while_waiting_for_the_dot(learner):
    agent = learner
    assert agent.hear("memorize") == ["I am ready to memorize an object."]
    assert agent.hear("") == []  # silence: still waiting for the dot
    assert agent.contexts() == ["CCategorize"]
    r = agent.hear("word " * 500)
    assert not any(x.startswith("Something went wrong") for x in r)
    assert r == ["I cannot see the laser dot. Please point at the object and try again.",
                 "Sorry, I did not understand."]
