"""The robot's mind: the behaviours' Petri Net Plans run by the PNP executor, their actions on the robot
interface, the knowledge base and the language layer, and the dialogue with the user (thesis §3.4, §3.5).

``Agent.hear(text)`` gives the robot an utterance and runs its plans (and the simulation) until the robot
waits for the user again; it returns what the robot said meanwhile.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable

from knowbot.behaviours.plans import DISPATCH, all_plans
from knowbot.errors import KnowbotError
from knowbot.language import Frame, Lexicon, Parser, active_grammars
from knowbot.pnp import Action, ActionRegistry, Executor, Status
from knowbot.pnp.library import PlanLibrary

DETS = ("the ", "a ", "an ", "this ", "that ", "my ", "some ")
TURNS = {"left": math.pi / 2, "right": -math.pi / 2, "around": math.pi, "back": math.pi,
         "backwards": math.pi}


@dataclass
class DialogueState:
    """What the behaviours share: the utterances not yet heard, the last frames, the knowledge base's
    last answer, the tagged object, the candidates of a clarification."""
    inbox: list[str] = field(default_factory=list)
    frames: list[Frame] = field(default_factory=list)   # frames of the utterance being handled
    pending: list[Frame] = field(default_factory=list)  # further clauses of the last command
    command: Frame | None = None
    heard: bool = False
    waiting: bool = False
    grounding: Any = None
    memorize: Any = None
    signature: Any = None
    label_words: str | None = None
    reached: bool = False
    heard_stop: bool = False
    silence: bool = False
    noun: str = "it"
    message: str = ""
    view: Any = None          # the normalised front view of the object pointed at (re-recognition)
    known_here: bool = False  # a known object is where the user points
    recognition: Any = None   # the gallery's best match for an object not known there


#: What :meth:`Agent.hear` gets for speech the recogniser rejected: something was said (not silence), and
#: nothing in it was understood.
UNINTELLIGIBLE = "\u2047"


class Agent:
    """A robot: its plans, its knowledge, its words.

    Args:
        robot: the robot interface (``knowbot.sim.SimRobot`` or a real robot adapter).
        kb: the knowledge base (world knowledge of this building).
        parser: the language parser (default: on the knowledge base's lexicon).
        perceive: ``perceive(purpose) -> InstanceSignature | None``: what the robot sees the user point at.
        user_position: ``() -> (x, y)`` of the user (for "look at me", "come closer").
        user_label: the user the robot follows: of the people its laser sees, the one it re-identifies as
            the user (in the simulation, by the person's identity); None follows the closest person.
        view: ``() -> dict | None``: the normalised front view of the last object perceived
            (``TagResult.view``); the robot keeps the views of what it memorizes to recognise the class of
            an object it has not been told about (RecognizeObject, thesis Fig. 3.7).
        max_ticks: a safety bound on one ``hear()`` (simulated steps).
    """

    def __init__(self, robot: Any, kb: Any, *, parser: Parser | None = None,
                 perceive: Callable[[str], Any] | None = None, user_position: Callable[[], Any] | None = None,
                 tick: Callable[[], None] | None = None, max_ticks: int = 20000, trace: Any = None,
                 user_label: str | None = None, view: Callable[[], Any] | None = None) -> None:
        self.robot, self.kb = robot, kb
        self.parser = parser or Parser(Lexicon.from_kb(kb))
        self.perceive = perceive or (lambda purpose: None)
        self.view = view
        self._gallery: Any = None
        self.user_position = user_position
        self.tick = tick or (lambda: None)
        self.max_ticks = max_ticks
        self.user_label = user_label  # the person the robot follows (re-identified by appearance)
        self.state = DialogueState()
        self.home = tuple(robot.pose)
        self.said: list[str] = []
        plans = all_plans()
        self.plans = plans
        library = PlanLibrary(plans=[p for n, p in plans.items() if n != "Main"])
        sim = getattr(robot, "sim", None)
        clock = (lambda: sim.time) if sim is not None else None  # simulated time when there is a simulation
        self.executor = Executor(plans["Main"], library=library, registry=self._registry(), conditions=self,
                                 unknown="false", trace=trace, fast=False, clock=clock)

    # ---- the dialogue -------------------------------------------------------------------------------
    def hear(self, text: str) -> list[str]:
        """The user says ``text``; returns what the robot says until it waits for the user again."""
        if not isinstance(text, str):
            raise KnowbotError(f"an utterance is text, not {type(text).__name__}", field="utterance")
        start = len(self.said)
        self.state.inbox.append(text)
        self.run_until_waiting()
        return self.said[start:]

    def run_until_waiting(self) -> None:
        """Steps the plans and the world until a listening action has nothing to hear and the robot is
        still (or the safety bound)."""
        for _ in range(self.max_ticks):
            self.state.waiting = False
            try:
                self.executor.step()
            except KnowbotError as e:  # a behaviour failed on bad input: say so, start listening again
                self.robot.stop()
                self.say(f"Something went wrong: {e.problem}")
                self.executor.reset()
                self.state = DialogueState(inbox=self.state.inbox)
                continue
            self.tick()
            if self.state.waiting and not self.state.inbox and (
                    not getattr(self.robot, "moving", False) or getattr(self.robot, "following", None)):
                return  # the robot waits for the user (while following, it listens as it moves)
        self.say("I am stopping: this is taking too long.")
        self.robot.stop()

    def say(self, text: str) -> None:
        self.said.append(text)
        self.robot.say(text)

    def contexts(self) -> list[str]:
        return sorted(c.split(".", 1)[1] if c.startswith("ctx.") else c for c in self.executor.contexts())

    # ---- conditions ---------------------------------------------------------------------------------
    def holds(self, atom: str) -> bool | None:
        s = self.state
        if atom.startswith("cmd_"):
            name = atom[4:]
            if name == "none":
                return s.command is None or s.command.name not in DISPATCH
            return s.command is not None and s.command.name == name
        g = s.grounding
        if atom in ("KB_OK", "KB_NONE", "KB_MULTI"):
            if s.memorize is not None and atom == "KB_OK" and g is None:
                return s.memorize.status != "conflict"
            if g is None:  # nothing could be grounded (no known name): the knowledge base knows none
                return atom == "KB_NONE"
            return g.status == atom[3:]
        if atom == "KB_Conflict":
            return s.memorize is not None and s.memorize.status == "conflict"
        if atom == "UserRequest":
            return bool(s.frames)
        if atom == "Silence":
            return s.silence
        if atom == "UserLabel":
            return s.label_words is not None
        if atom in ("Yes", "No"):
            return bool(s.frames) and s.frames[0].name == atom
        if atom == "UserSpecification_ANY":
            return bool(s.frames) and s.frames[0].name == "Any"
        if atom == "UserSpecification_DETAILS":
            return bool(s.frames) and s.frames[0].name != "Any" and self._description(s.frames[0]) is not None
        if atom == "DotDetected":
            return s.signature is not None
        if atom == "Reached":
            return s.reached
        if atom == "HeardStop":
            return s.heard_stop
        if atom == "KnownHere":
            return s.known_here
        if atom == "Recognized":
            return s.recognition is not None
        return None

    # ---- helpers for the actions ----------------------------------------------------------------------
    def _parse_quietly(self, text: str, grammars: Any = ("command",)) -> list[Frame]:
        """The frames of an utterance, [] for one the parser refuses (too long, not text)."""
        try:
            return self.parser.parse(text, grammars)
        except KnowbotError:
            return []

    def _description(self, frame: Frame) -> str | None:
        """The noun phrase a frame talks about (its goal, theme, category ...)."""
        for t in ("Goal", "Theme", "Description", "Category", "Sought_entity", "Phenomenon", "Cotheme", "Ground",
                  "Entity", "Device"):
            e = frame.element(t)
            if e is not None:
                return e.text
        return None

    def _names_a_concept(self, words: str) -> bool:
        for d in DETS:
            if words.startswith(d):
                words = words[len(d):]
        try:
            return bool(self.kb.lookup(words)) or bool(self.kb.instance(words))
        except KnowbotError:
            return False

    def _ground(self, text: str, among: list[str] | None = None) -> Any:
        try:
            g = self.kb.ground(text, robot=self.robot.pose[:2], among=among)
        except KnowbotError as e:
            self.state.message = str(e.problem)
            return None
        self.state.noun = self._noun(g)
        return g

    def _target_pose(self, label: str) -> tuple[float, float, float] | None:
        inst = self.kb.instance(label)
        sim = getattr(self.robot, "sim", None)
        concept = self.kb.concept(inst["concept"])
        x, y = inst["x"], inst["y"]
        if sim is None:
            return (x, y, 0.0)
        if concept["top"] == "Area":  # an area: its most open point
            for a in sim.sgm.areas:
                if a.label == label:
                    return (a.x, a.y, self.robot.pose[2])
        return sim.standoff_pose(x, y, inst["theta"], from_xy=self.robot.pose[:2])

    def _name(self, label: str) -> str:
        try:
            return self.kb.concept(self.kb.instance(label)["concept"])["name"]
        except KnowbotError:
            return label

    # ---- the actions -------------------------------------------------------------------------------------
    def _registry(self) -> ActionRegistry:
        agent = self

        class Instant(Action):
            def __init__(self, fn: Callable[[], Any]) -> None:
                self.fn = fn

            def step(self) -> Status:
                self.fn()
                return Status.FINISHED

        class Listen(Action):
            """Waits for the user's next utterance and parses it with the grammars of the marked context
            places; ``command`` takes pending clauses first."""

            def __init__(self, purpose: str) -> None:
                self.purpose = purpose

            def step(self) -> Status:
                s = agent.state
                if self.purpose == "command" and s.pending:
                    s.command = s.pending.pop(0)
                    s.frames = [s.command]
                    s.grounding = s.memorize = None
                    return Status.FINISHED
                if not s.inbox:
                    s.waiting = True
                    return Status.RUNNING
                text = s.inbox.pop(0)
                s.silence = not text.strip()
                grammars = active_grammars(self.ctx.contexts() if self.ctx else [])
                try:
                    frames = agent.parser.parse(text, grammars)
                except KnowbotError:
                    frames = []
                s.frames = frames
                if self.purpose == "command":
                    s.command = frames[0] if frames else None
                    s.pending = frames[1:]
                    s.grounding = s.memorize = s.signature = None
                    s.label_words = None
                elif self.purpose == "label":
                    f = next((f for f in frames if f.name in ("Being_in_category", "Memorize", "Specification")), None)
                    words = agent._description(f) if f else None
                    s.label_words = words if words and agent._names_a_concept(words) else None
                return Status.FINISHED

        class GoTo(Action):
            def __init__(self, where: str) -> None:
                self.where = where
                self.started = False

            def step(self) -> Status:
                s = agent.state
                if not self.started:
                    self.started = True
                    if self.where == "home":
                        pose = agent.home
                    else:
                        g = s.grounding
                        pose = agent._target_pose(g.entities[0]) if g is not None and g.entities else None
                    if pose is None:
                        s.reached = False
                        s.message = "there is no free place near it"
                        return Status.FINISHED
                    r = agent.robot.go_to(pose[0], pose[1], pose[2])
                    if not r.ok:
                        s.reached = False
                        s.message = r.reason
                        return Status.FINISHED
                    return Status.RUNNING
                if getattr(agent.robot, "moving", False):
                    return Status.RUNNING
                s.reached = True
                return Status.FINISHED

            def interrupt(self) -> None:
                agent.robot.stop()

        class WaitDot(Action):
            """Waits for the user to point (thesis: "the user points at the object until an auditory
            feedback is received"): done when the dot is seen, or when the user speaks without pointing,
            or after ``timeout`` seconds."""

            timeout = 20.0

            def __init__(self, purpose: str) -> None:
                self.purpose = purpose
                self.t0: float | None = None

            def step(self) -> Status:
                s = agent.state
                now = self.ctx.now() if self.ctx else 0.0
                self.t0 = now if self.t0 is None else self.t0
                while s.inbox and not s.inbox[0].strip():  # silence: the robot goes on waiting for the dot
                    s.inbox.pop(0)
                s.signature = agent.perceive(self.purpose)
                s.view = agent.view() if (s.signature is not None and agent.view is not None) else None
                if s.signature is not None:
                    agent.say("*beep*")
                    # "here", "there it is": words that came with the pointing, not a command
                    if self.purpose != "memorize" and s.inbox:
                        said = agent._parse_quietly(s.inbox[0])
                        if not said or (self.purpose == "identify" and said[0].name == "Identify"):
                            s.inbox.pop(0)  # or the question asked again as the user points once more
                    return Status.FINISHED
                if s.inbox:
                    # "this is the ..." said with no dot seen: the naming goes with the failed pointing (the
                    # robot says it cannot see the dot); anything else is a new command, handled next
                    grammars = active_grammars(self.ctx.contexts() if self.ctx else [])
                    frames = agent._parse_quietly(s.inbox[0], grammars) if self.purpose == "memorize" else []
                    if frames and frames[0].name == "Being_in_category":
                        s.inbox.pop(0)
                    return Status.FINISHED
                if now - self.t0 > self.timeout:
                    return Status.FINISHED
                s.waiting = True
                return Status.RUNNING

        class Follow(Action):
            def start(self, ctx: Any) -> None:
                super().start(ctx)
                agent.state.heard_stop = False
                agent.robot.follow(agent.user_label)
                self.lost_since: float | None = None

            def step(self) -> Status:
                s = agent.state
                while s.inbox and not s.inbox[0].strip():  # silence: the robot goes on following
                    s.inbox.pop(0)
                if s.inbox:  # anything said while following ends it; a new command is handled next
                    frames = agent._parse_quietly(s.inbox[0])
                    if frames and frames[0].name == "Stop":
                        s.inbox.pop(0)
                    s.heard_stop = True
                    agent.robot.stop()
                    return Status.FINISHED
                if getattr(agent.robot, "lost_person", False):
                    now = self.ctx.now() if self.ctx else 0.0
                    self.lost_since = now if self.lost_since is None else self.lost_since
                    if now - self.lost_since > 3.0:
                        agent.robot.stop()
                        s.heard_stop = False
                        return Status.FINISHED
                else:
                    self.lost_since = None
                s.waiting = True  # following: the user may speak at any time
                return Status.RUNNING

            def interrupt(self) -> None:
                agent.robot.stop()

        class Wait(Action):
            """Waits until the robot stops moving (after a turn, a look, getting closer)."""

            def __init__(self, fn: Callable[[], Any]) -> None:
                self.fn, self.done = fn, False

            def step(self) -> Status:
                if not self.done:
                    self.done = True
                    self.fn()
                    return Status.RUNNING
                return Status.RUNNING if getattr(agent.robot, "moving", False) else Status.FINISHED

        def say_factory(call: Any) -> Action:
            what = call.params[0] if call.params else ""
            return Instant(lambda: agent._say(what))

        def factories() -> dict[str, Callable[[Any], Action]]:
            return {
                "say": say_factory,
                "listen": lambda c: Listen(c.params[0] if c.params else "command"),
                "ground": lambda c: Instant(lambda: agent._ground_action(c.params[0])),
                "choose": lambda c: Instant(agent._choose_closest),
                "goto": lambda c: GoTo(c.params[0] if c.params else "target"),
                "waitdot": lambda c: WaitDot(c.params[0] if c.params else "memorize"),
                "addobject": lambda c: Instant(lambda: agent._add_object(c.params[0])),
                "askforhelp": lambda c: Instant(lambda: agent.say(agent.state.memorize.message)),
                "forget": lambda c: Instant(agent._forget),
                "update": lambda c: Instant(agent._update),
                "follow": lambda c: Follow(),
                "turn": lambda c: Wait(agent._turn),
                "lookat": lambda c: Wait(agent._look_at),
                "getcloser": lambda c: Wait(agent._get_closer),
                "recognize": lambda c: Instant(agent._recognize),
                "match": lambda c: Instant(agent._match_view),
                "stop": lambda c: Instant(agent.robot.stop),
            }

        return ActionRegistry(factories())

    # ---- what the actions do ---------------------------------------------------------------------------
    def _say(self, what: str) -> None:
        s = self.state
        g = s.grounding
        noun = s.noun if g is not None else "it"
        text = {
            "notunderstood": "Sorry, I did not understand.",
            "ready": "I am ready to memorize an object.",
            "nodot": "I cannot see the laser dot. Please point at the object and try again.",
            "whatisit": "What is it?",
            "nolabel": "I did not understand what it is.",
            "memorized": s.memorize.message if s.memorize is not None else "",
            "notmemorized": "I did not memorize anything.",
            "unknownplace": self._unknown_text(g),
            "unknownobject": self._unknown_text(g),
            "whichone": f"There are many {_plural(noun)} in the environment. Which one do you mean?",
            "going": (f"OK. I am going to the closest {noun}." if getattr(g, "any", False) else
                      f"OK. I am going to the {noun}."),
            "arrived": "I have arrived.",
            "cannotreach": f"I cannot get there: {s.message}.",
            "goinghome": "OK. I am going home.",
            "forgotten": f"I have forgotten the {noun}.",
            "toomany": f"There are many {_plural(noun)}. Please tell me which one.",
            "showme": f"Please point at the {noun} where it is now.",
            "updated": f"I have updated the position of the {noun}.",
            "following": "I am following you.",
            "stopped": "OK, I have stopped following you.",
            "lostyou": "I have lost you. I am stopping here.",
            "whatitis": s.message,
            "stopping": "OK, I stop.",
            "turning": "OK, I am turning.",
            "looking": "OK.",
            "comingcloser": "I am coming.",
        }.get(what, what.replace("-", " "))
        if text:
            self.say(text)

    def _noun(self, g: Any) -> str:
        if g is None:
            return "it"
        if g.entities:
            return self._name(g.entities[0])
        if g.concepts:
            try:
                return self.kb.concept(g.concepts[0])["name"]
            except KnowbotError:
                pass
        return g.phrase.split(" ", 1)[-1] if g.phrase else "it"

    def _unknown_text(self, g: Any) -> str:
        if g is None:
            return f"I do not know that: {self.state.message}." if self.state.message else "I do not know that."
        noun = self._noun(g)
        if g.usual_location:
            u = g.usual_location
            where = self.kb.concept(u["concept"])["name"]
            if u["areas"]:
                return f"I do not know where the {noun} is. Usually it is in the {where}: try the {self._name(u['areas'][0])}."
            return f"I do not know where the {noun} is. Usually it is in a {where}."
        return f"I do not know any {noun} here."

    def _ground_action(self, what: str) -> None:
        s = self.state
        if what == "specification":
            cands = s.grounding.entities if s.grounding is not None else None
            desc = self._description(s.frames[0]) if s.frames else None
            s.grounding = self._ground(desc, among=cands) if desc else None
            return
        desc = self._description(s.command) if s.command is not None else None
        s.grounding = self._ground(desc) if desc else None

    def _choose_closest(self) -> None:
        g = self.state.grounding
        x, y = self.robot.pose[:2]

        def dist(label: str) -> float:
            i = self.kb.instance(label)
            return math.hypot(i["centroid"][0] - x, i["centroid"][1] - y)

        best = min(g.entities, key=dist)
        g.entities, g.status, g.any = [best], "OK", True
        self.state.noun = self._noun(g)

    def _add_object(self, how: str) -> None:
        s = self.state
        sig = s.signature
        words = s.label_words or ""
        for d in DETS:
            if words.startswith(d):
                words = words[len(d):]
        sig = self._sized(sig, words)
        kw: dict[str, Any] = dict(x=sig.x, y=sig.y, theta=sig.theta, size=[sig.width, sig.height, sig.depth],
                                  colour=sig.colour)
        try:
            if how == "new":
                s.memorize = self.kb.memorize(words, **kw)
            else:
                s.memorize = self.kb.memorize(words, on_conflict="keep" if how == "keep" else "replace", **kw)
                if how == "keep":
                    s.memorize.message = f"Ok, I have kept it and I have memorized the {self.kb.concept(self.kb.instance(s.memorize.label)['concept'])['name']}."
            if s.memorize.label:
                concept = self.kb.instance(s.memorize.label)["concept"]
                for name in self.kb.label_names(s.memorize.label):  # "plant1", "plant 1", "plant one"
                    self.parser.learn(name, label=s.memorize.label, concept=concept)
                self._remember_view(s.memorize.label, concept)
        except KnowbotError as e:
            s.memorize = _Failed(f"I cannot memorize it: {e.problem}")

    def _sized(self, sig: Any, words: str) -> Any:
        """The signature completed by the typical size of the class the user named (its depth, mostly):
        the class of a label the user used, else of the words."""
        try:
            try:
                concept = self.kb.instance(words.strip().replace(" ", "_"))["concept"]
            except KnowbotError:
                concept = self.kb.resolve_concept(words)
            size = self.kb.concept(concept).get("size")
        except KnowbotError:
            return sig
        if not size or len(size) != 3 or not hasattr(sig, "with_typical_size"):
            return sig
        return sig.with_typical_size(size[0], size[2])

    def _forget(self) -> None:
        g = self.state.grounding
        self.kb.forget(g.entities[0])

    def _update(self) -> None:
        s = self.state
        label = s.grounding.entities[0]
        inst = self.kb.instance(label)
        depth = (inst.get("props") or {}).get("depth")
        sig = s.signature
        if isinstance(depth, (int, float)) and depth > 0 and hasattr(sig, "with_depth"):
            sig = sig.with_depth(float(depth))  # the depth it knows: the front face where it is seen now
        else:
            sig = self._sized(sig, inst["concept"])
        self.kb.update(label, x=sig.x, y=sig.y, theta=sig.theta)

    def _turn(self) -> None:
        f = self.state.command
        e = f.element("Direction") if f is not None else None
        word = e.text.split()[-1] if e is not None else "around"
        self.robot.turn(TURNS.get(word, math.pi))

    def _look_at(self) -> None:
        f = self.state.command
        e = f.element("Phenomenon") if f is not None else None
        text = e.text if e is not None else "me"
        if text.split()[-1] in ("me", "us") and self.user_position is not None:
            self.robot.look_at(*self.user_position())
            return
        g = self._ground(text)
        if g is not None and g.status == "OK":
            i = self.kb.instance(g.entities[0])
            self.robot.look_at(i["x"], i["y"])
        else:
            self.say("I do not know what to look at.")

    def _get_closer(self) -> None:
        if self.user_position is None:
            self.say("I do not know where you are.")
            return
        ux, uy = self.user_position()
        x, y = self.robot.pose[:2]
        d = math.hypot(ux - x, uy - y)
        if d > 0.8:
            self.robot.go_to(ux - 0.7 * (ux - x) / d, uy - 0.7 * (uy - y) / d)

    def _recognize(self) -> None:
        """TellObjectKnown: the known object where the user points (within 0.5 m of the dot's object)."""
        s = self.state
        sig = s.signature
        near = []
        for inst in self.kb.instances():
            if self.kb.concept(inst["concept"])["top"] == "Object" and math.hypot(inst["x"] - sig.x, inst["y"] - sig.y) < 0.5:
                near.append(inst)
        s.known_here = bool(near)
        if near:
            best = min(near, key=lambda i: math.hypot(i["x"] - sig.x, i["y"] - sig.y))
            s.message = f"This is the {self._name(best['label'])}."
        else:
            s.message = "I do not know this object."

    # ---- re-recognition (RecognizeObject) -------------------------------------------------------------
    @property
    def gallery(self) -> Any:
        """The normalised views of the objects memorized (:class:`knowbot.perception.InstanceGallery`)."""
        if self._gallery is None:
            from knowbot.perception import InstanceGallery

            self._gallery = InstanceGallery()
        return self._gallery

    def _remember_view(self, label: str, concept: str) -> None:
        view = self.state.view
        if view is None:
            return
        try:
            self.gallery.add(label, concept, view)
        except KnowbotError:  # a view without features: nothing to recognise it by later
            pass

    def _match_view(self) -> None:
        """RecognizeObject: the class of an object nobody named, from the views of those memorized."""
        s = self.state
        s.recognition = None
        if s.view is not None and self._gallery is not None and len(self._gallery):
            try:
                r = self._gallery.recognise(s.view)
            except KnowbotError:
                r = None
            for m in (r.ranked if r is not None else []):  # the best that is still known (not forgotten)
                if m.score < self._gallery.min_score or m.score <= 0:
                    break
                try:
                    self.kb.instance(m.label)
                except KnowbotError:
                    continue
                s.recognition = m
                break
        if s.recognition is not None:
            m = s.recognition
            name = self.kb.concept(m.concept)["name"]
            s.message = (f"I do not know this object, but it looks like {_article(name)} {name}, "
                         f"like the {self._name(m.label)}.")
        else:
            s.message = "I do not know this object."


@dataclass
class _Failed:
    message: str
    status: str = "failed"
    label: str | None = None


def _plural(noun: str) -> str:
    if noun.endswith(("s", "x", "ch", "sh")):
        return noun + "es"
    if noun.endswith("y") and noun[-2:-1] not in "aeiou":
        return noun[:-1] + "ies"
    return noun + "s"


def _article(noun: str) -> str:
    return "an" if noun[:1].lower() in "aeiou" else "a"
