"""The scripted guided tour (thesis §3.4-3.6) on any world: the user has the robot follow them, tags
objects with the laser pointer and names them (with a conflict kept, a conflict replaced and a
specialisation), then sends it to rooms and objects with spatial relations and a clarification.

The robot starts knowing only the map and the rooms and doors of the tour (its semantic map); every
object it knows at the end it learned by perception and dialogue.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from knowbot.errors import KnowbotError


@dataclass
class Turn:
    """One exchange of the transcript."""
    user: str
    robot: list[str]
    sim_time: float
    pose: tuple[float, float, float]
    note: str = ""
    heard: str | None = None   # with --voice: what the recogniser heard ("" rejected)
    confidence: float | None = None


@dataclass
class TourResult:
    world: str
    turns: list[Turn] = field(default_factory=list)
    learned: list[dict] = field(default_factory=list)   # label, concept, position error (m)
    wall_seconds: float = 0.0
    sim_seconds: float = 0.0
    outputs: dict[str, str] = field(default_factory=dict)
    enrollment: dict | None = None   # with --enroll: prompts read, what the robot said, the model, seconds

    @property
    def commands(self) -> int:
        return len(self.turns)

    @property
    def heard_as_said(self) -> int:
        """With voice: the utterances the recogniser heard word for word."""
        from knowbot.language.parse import tokenize

        return sum(t.heard is not None and tokenize(t.heard) == tokenize(t.user) for t in self.turns)

    def transcript(self) -> str:
        out = []
        e = self.enrollment
        if e is not None:
            out.append(f"[{0.0:6.1f} s] ENROLLMENT: the user reads {e['prompts']} sentences; the robot adapts its "
                       f"acoustic model to the voice ({e['aligned']} aligned, {e['audio_seconds']:.0f} s of speech, "
                       f"{e['seconds']:.0f} s of wall time)")
            for r in e["robot"]:
                out.append(f"{'':11s}ROBOT: {r}")
        for t in self.turns:
            out.append(f"[{t.sim_time:6.1f} s] USER:  {t.user}" + (f"   ({t.note})" if t.note else ""))
            if t.heard is not None:
                out.append(f"{'':11s}HEARD: " + (f"{t.heard}  (confidence {t.confidence:.2f})" if t.heard
                                                  else f"nothing understood (rejected, confidence {t.confidence:.2f})"))
            for r in t.robot:
                out.append(f"{'':11s}ROBOT: {r}")
        return "\n".join(out)


def _empty_world(world: Any) -> Any:
    from knowbot.world import World

    return World(path=world.path, map=world.map, resolution=world.resolution, rooms=world.rooms, doors=world.doors,
                 objects=[], people=world.people, robot_pose=world.robot_pose)


class Tour:
    """A robot, a knowledge base that knows only the map, and one simulated user, in a world."""

    def __init__(self, world: Any, *, seed: int = 0, profile: Any = None, kb_dir: str | Path | None = None,
                 voice: bool = False, voice_dir: str | Path | None = None,
                 voice_model: str | Path | None = None) -> None:
        from knowbot.behaviours.agent import Agent
        from knowbot.kb import KnowledgeBase
        from knowbot.sim.simulator import Simulation, perceive_pointed
        from knowbot.sim.users import SimUser, UserProfile

        self.sim = Simulation(world, seed=seed)
        if kb_dir is not None and (Path(kb_dir) / "world.json").is_file():
            self.kb = KnowledgeBase.load(kb_dir)
        else:
            self.kb = KnowledgeBase()
            self.kb.load_semantic_map(self.sim.sgm)
            self.kb.load_world(_empty_world(self.sim.world))
        self.user = SimUser(self.sim, profile or UserProfile("tour user"), seed=seed)
        self.agent = Agent(self.sim.robot, self.kb, perceive=lambda purpose: perceive_pointed(self.sim, purpose=purpose),
                           user_position=lambda: self.user.position, tick=self.sim.tick,
                           user_label=self.user.label,
                           view=lambda: getattr(getattr(self.sim, "last_tag", None), "view", None))
        self.result = TourResult(str(getattr(self.sim.world, "path", "")))
        self.voice = None
        if voice_model is not None and not voice:
            self.kb.close()
            raise KnowbotError("an acoustic model (voice_model) needs voice", field="voice_model")
        if voice:  # the user speaks (espeak-ng), the robot listens (pocketsphinx) and answers aloud
            from knowbot.behaviours.voice import VoiceChannel

            try:
                self.voice = VoiceChannel(self.agent, out_dir=voice_dir, model=voice_model)
            except BaseException:
                self.kb.close()
                raise

    def enroll(self, model_dir: str | Path, prompts: list[str] | None = None, *,
               progress: bool | str = True) -> dict:
        """The user reads the enrollment prompts and the robot adapts its recogniser to their voice
        (:meth:`knowbot.behaviours.voice.VoiceChannel.enroll`; the model goes to ``model_dir``); the
        transcript begins with it. \\raises KnowbotError without voice, or when adaptation fails."""
        if self.voice is None:
            raise KnowbotError("enrollment needs voice", field="enroll")
        e = self.voice.enroll(model_dir, prompts, progress=progress)
        self.result.enrollment = {"prompts": e.prompts, "aligned": e.model.aligned,
                                  "audio_seconds": e.model.seconds, "model": e.model.path,
                                  "method": e.model.method, "robot": list(e.robot), "seconds": e.seconds}
        return self.result.enrollment

    def say(self, text: str, note: str = "") -> list[str]:
        heard = conf = None
        if self.voice is not None:
            h = self.voice.say_as_user(text)
            r, heard, conf = h.replies, h.text, h.confidence
        else:
            r = self.agent.hear(text)
        self.result.turns.append(Turn(text, list(r), round(self.sim.time, 1), tuple(round(v, 2) for v in self.sim.robot.pose),
                                      note, heard, conf))
        return r

    def spoken(self, label: str) -> str:
        """What the user calls instance ``label`` ("office one" for office1, "meeting room" for
        meeting_room): a name the robot can hear as well as read."""
        plain = label.replace("_", " ")
        names = self.agent.parser.lexicon.spoken_names(label)
        return plain if plain in names or not names else names[0]

    def walk(self, label: str, *, follow: bool = True) -> None:
        """The user walks to stand in front of an object, the robot following them."""
        if follow:
            self.say("follow me")
        if not self.user.stand_near(label):
            raise KnowbotError(f"the user cannot reach {label}")
        for _ in range(3000):
            self.sim.tick()
            self.agent.run_until_waiting()
            if not self.user.person.path:
                break
        for _ in range(40):  # the robot catches up
            self.sim.tick()
            self.agent.run_until_waiting()
        if follow:
            self.say("stop")

    def tag(self, label: str, words: str, answer: str | None = None, note: str = "") -> list[str]:
        """The user says memorize, points at ``label`` and names it; answers a conflict question. When
        the robot does not see the dot, the user steps aside and tries again (twice at most)."""
        for attempt in range(3):
            self.say("memorize", note if attempt == 0 else "again, from another place")
            self.user.point_at(label)
            r = self.say(f"this is the {words}")
            self.user.stop_pointing()
            if not any("laser dot" in x for x in r):
                break
            self._step_aside(label, attempt)
        if answer is not None and any("keep" in x for x in r):
            r = r + self.say(answer)
        elif answer is not None and note and any("memorized" in x for x in r):  # the conflict meant did not arise
            self.result.turns[-1].note = "no conflict after all: the robot placed it in another cell"
        return r

    def ask_pointing(self, label: str, text: str, note: str = "") -> list[str]:
        """The user points at ``label`` and asks (``what is this``); when the robot does not see the dot,
        the user steps aside and asks again (twice at most)."""
        for attempt in range(3):
            self.user.point_at(label)
            r = self.say(text, note if attempt == 0 else "again, from another place")
            self.user.stop_pointing()
            if "*beep*" in r:
                break
            self._step_aside(label, attempt)
        return r

    def _step_aside(self, label: str, attempt: int) -> None:
        o = self.sim.object(label)
        side = math.pi / 3 * (1 if attempt == 0 else -1)
        p = self.sim.standoff_pose(o.x, o.y, o.theta + side, distance=1.2)
        if p is not None:
            self.user.walk_to(p[0], p[1])
            for _ in range(400):
                self.sim.tick()
                if not self.user.person.path:
                    break


def run_tour(world: Any = "office", *, seed: int = 0, out: str | Path | None = None,
             progress: Any = None, voice: bool = False, enroll: bool = False,
             voice_model: str | Path | None = None, enroll_prompts: list[str] | None = None) -> TourResult:
    """The scripted tour on a built-in world (office, home) or a world file. With ``out``, writes the
    transcript, the semantic map with what was learned, and the robot's path as PNGs. With ``voice``, the
    user's lines are spoken (espeak-ng) and recognised (pocketsphinx, on the grammars of the active
    contexts), and the robot's answers synthesised: the WAV files go to ``out/voice``.

    With ``enroll`` (and ``voice``) the user first reads the enrollment prompts (``enroll_prompts``, by
    default the 150 of :func:`knowbot.language.adapt.enrollment_prompts`) and the robot adapts its acoustic
    model to the voice; the adaptation is made again on every run, into ``out/voice_model`` (a temporary
    directory, removed when the tour ends, without ``out``). ``voice_model`` uses an adaptation made
    before (``knowbot adapt``) instead.

    Raises:
        KnowbotError: ``enroll`` or ``voice_model`` without ``voice``, or both; a ``voice_model`` that is
            not a model or an adaptation; adaptation failing.
    """
    import tempfile

    from knowbot.sim import WORLDS, world_path

    if enroll and not voice:
        raise KnowbotError("enrollment needs voice", field="enroll")
    if enroll and voice_model is not None:
        raise KnowbotError("enroll makes its own acoustic model: do not give voice_model too", field="enroll")
    t0 = time.perf_counter()
    if isinstance(world, str) and world in WORLDS and not Path(world).exists():
        world = world_path(world)
    tour = Tour(world, seed=seed, voice=voice, voice_dir=Path(out) / "voice" if (voice and out) else None,
                voice_model=voice_model)
    tmp = None
    if enroll:
        try:
            if not out:
                tmp = tempfile.TemporaryDirectory(prefix="knowbot-voice-model-")
            tour.enroll(Path(out or tmp.name) / "voice_model", enroll_prompts)
        except BaseException:
            tour.kb.close()
            raise
        if progress:
            progress("enrollment")
    sim, kb = tour.sim, tour.kb
    plan = _choose(tour)
    tour.say("hello robot", "small talk: not a command")
    for step in plan:
        kind = step[0]
        if kind == "tag":
            _, label, words, answer, note = step
            tour.walk(label)
            tour.tag(label, words, answer, note)
        elif kind == "say":
            tour.say(step[1], step[2] if len(step) > 2 else "")
        elif kind == "clarify":  # a concept the robot has learned at least twice: it must ask which one
            learned: dict[str, list[dict]] = {}
            for inst in kb.instances("Object"):
                if not kb.is_a(inst["concept"], "Person"):
                    learned.setdefault(inst["concept"], []).append(inst)
            rep = next((c for c, xs in sorted(learned.items(), key=lambda kv: -len(kv[1])) if len(xs) >= 2), None)
            if rep is not None:
                w = own_word(rep)
                tour.say(f"go to the {w}", "several known: the robot asks")
                tour.say("any", "the closest one")
                tour.say(f"go to the {w}", "again")
                room = next((i["area"] for i in learned[rep] if i["area"]), None)
                tour.say(f"the one in the {tour.spoken(room)}" if room else "any",
                         "a clarification with a spatial relation")
        elif kind == "identify":
            tour.walk(step[1])
            tour.ask_pointing(step[1], "what is this", "the user points at an object the robot learned")
        if progress:
            progress(kind)
    tour.say("go home")
    res = tour.result
    # what was learned, against the truth
    truth = {o.label: o for o in sim.world.objects}
    for inst in kb.instances():
        c = kb.concept(inst["concept"])
        if c["top"] != "Object" or inst["concept"] == "Person":
            continue
        near = min(truth.values(), key=lambda o: math.hypot(o.x - inst["x"], o.y - inst["y"]))
        res.learned.append({"label": inst["label"], "concept": inst["concept"], "true_object": near.label,
                            "error_m": round(math.hypot(near.x - inst["x"], near.y - inst["y"]), 3)})
    res.wall_seconds = time.perf_counter() - t0
    res.sim_seconds = sim.time
    if out:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "transcript.txt").write_text(res.transcript() + "\n")
        res.outputs["transcript"] = str(out / "transcript.txt")
        res.outputs.update(_pictures(tour, out))
        kb.save(out / "knowledge")
        res.outputs["knowledge"] = str(out / "knowledge")
    tour.kb.close()
    if tmp is not None:
        tmp.cleanup()
    return res


def _choose(tour: Tour) -> list[tuple]:
    """The tour's steps for this world: objects to tag (a co-located pair for a kept conflict, another
    for a replaced one, a specific concept first named generically), then go-to commands."""
    sim, kb, user = tour.sim, tour.kb, tour.user
    objs = sim.sgm.objects
    placed = {o.label: o for o in objs}
    world_objs = {o.label: o for o in sim.world.objects}
    pairs = [(a.label, b.label) for i, a in enumerate(objs) for b in objs[i + 1:] if set(a.cells) & set(b.cells)
             and a.concept != b.concept]
    # objects a user can point at from in front (not a small socket under a desk) first
    pairs.sort(key=lambda p: min(world_objs[p[0]].width, world_objs[p[1]].width) < 0.3)
    steps: list[tuple] = []
    used: set[str] = set()

    def name(label: str) -> str:
        return user.words_for(world_objs[label].concept)

    if pairs:
        a, b = pairs[0]
        steps.append(("tag", a, name(a), None, "first of two objects in one cell"))
        steps.append(("tag", b, name(b), "yes", "a conflict: the user keeps both"))
        used |= {a, b}
    if len(pairs) > 1:
        a, b = next(((x, y) for x, y in pairs[1:] if x not in used and y not in used), pairs[1])
        if a not in used and b not in used:
            steps.append(("tag", a, name(a), None, "first of two objects in one cell"))
            steps.append(("tag", b, name(b), "no", "a conflict: the user replaces the first"))
            used |= {a, b}
    # a specialisation: an object whose concept has a more generic, non-abstract parent
    for o in sim.world.objects:
        if o.label in used:
            continue
        info = kb.concept(o.concept)
        parent = info["parent"]
        if parent and not kb.concept(parent)["abstract"] and kb.concept(parent)["top"] == "Object":
            steps.append(("tag", o.label, kb.concept(parent)["name"], None, "named generically"))
            steps.append(("tag", o.label, info["name"], None, "the same object, specialised"))
            used.add(o.label)
            break
    # more objects, repeated categories first, until at least 8 tagged
    by_concept: dict[str, list[str]] = {}
    for o in sim.world.objects:
        by_concept.setdefault(o.concept, []).append(o.label)
    order = sorted(by_concept.items(), key=lambda kv: (-len(kv[1]) if world_objs[kv[1][0]].width >= 0.3 else 0))
    tagged = len(used)
    for concept, labels in order:
        for lab in labels[:3]:
            if tagged >= 9:
                break
            if lab not in used and lab in placed:
                steps.append(("tag", lab, name(lab), "yes", ""))
                used.add(lab)
                tagged += 1
    # go to rooms, then objects with relations and a clarification
    rooms = [r.label for r in sim.world.rooms][:3]
    for r in rooms:
        steps.append(("say", f"go to the {tour.spoken(r)}", "a room"))
    steps.append(("clarify",))
    steps.append(("say", "go to the sofa" if "Sofa" not in by_concept else "go to the fire extinguisher",
                  "an object it does not know"))
    steps.append(("say", "turn left"))
    last = next((s[1] for s in reversed(steps) if s[0] == "tag"), None)
    if last is not None:
        steps.append(("identify", last))
    return steps


def own_word(concept: str) -> str:
    """The usual word for a concept."""
    from knowbot.sim.users import OWN_WORDS

    return OWN_WORDS.get(concept, [concept.lower()])[0]


def _pictures(tour: Tour, out: Path) -> dict[str, str]:
    """The semantic map with the learned objects, and the robot's path over the map."""
    from PIL import Image, ImageDraw

    sim = tour.sim
    paths = {}
    try:
        from knowbot.maps.render import render_semantic_map

        img = render_semantic_map(sim.sgm).convert("RGB")
    except Exception:  # noqa: BLE001 - the picture is a convenience
        img = Image.fromarray((sim.metric.states == 0).astype("uint8") * 255).convert("RGB")
    sx = img.width / sim.metric.width
    d = ImageDraw.Draw(img)
    pts = [sim.metric.to_pixel(x, y) for x, y in sim.robot.trajectory]
    if len(pts) > 1:
        d.line([(c * sx, r * sx) for c, r in pts], fill=(220, 30, 30), width=2)
    for inst in tour.kb.instances():
        if tour.kb.concept(inst["concept"])["top"] == "Object":
            c, r = sim.metric.to_pixel(inst["x"], inst["y"])
            d.ellipse([c * sx - 4, r * sx - 4, c * sx + 4, r * sx + 4], outline=(0, 0, 200), width=2)
            d.text((c * sx + 5, r * sx - 5), inst["label"], fill=(0, 0, 150))
    p = out / "tour_map.png"
    img.save(p)
    paths["map"] = str(p)
    return paths
