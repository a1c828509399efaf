"""The blocks world of thesis §5.1.2: a manipulator (Baxter) in front of a table with five blocks,
primitives touch, grab, move, point and push, commands in text.

The five blocks (numbered one to five, a QR code each): a short wide triangular blue block, a short
narrow cubic brown one, a short wide bridge-shaped yellow one, a tall narrow rectangular green one and a
tall narrow cylindric red one, in a row from the robot's left to its right. The robot senses only the
descriptors it is given (Table 5.1: colour, shape, block id, height, width, location); the others'
words are unknown to it, and it learns them from the user (:class:`ReferringDialogue`).

Example::

    w = BlocksWorld(known=["colour"])
    w.say("touch the cylindric block").message   # "I do not understand 'cylindric'. Can you describe ..."
    w.say("touch the red block").message         # "I touch block5." (and sd_grounding(cylindric, block5))
    w.say("yes")
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, Sequence

from knowbot.errors import KnowbotError
from knowbot.profile.descriptors import BLOCKS_DESCRIPTORS, DescriptorKB, SensingContext, descriptor_set
from knowbot.profile.referring import Outcome, ReferringDialogue

PRIMITIVES = ("touch", "grab", "move", "point", "push")
# the verbs of each primitive (the lexical units of the frames they evoke)
VERBS = {"touch": "touch", "tap": "touch", "grab": "grab", "take": "grab", "pick up": "grab", "pick": "grab",
         "get": "grab", "hold": "grab", "lift": "grab", "catch": "grab", "seize": "grab", "collect": "grab",
         "move": "move", "shift": "move", "point": "point", "point at": "point", "point to": "point",
         "indicate": "point", "push": "push", "press": "push", "shove": "push"}
# the verb a simulated user says for each primitive
SAY = {"touch": "touch", "grab": "grab", "move": "move", "point": "point at", "push": "push"}
ROBOT_POSE = (0.5, -0.3, math.pi / 2)  # in front of the table, facing it


@dataclass
class Block:
    """A block on the table: its number (QR code), colour, shape, size (metres) and position."""
    label: str
    number: int
    colour: str
    shape: str
    width: float
    height: float
    depth: float
    x: float
    y: float

    def props(self) -> dict[str, Any]:
        return {"colour": self.colour, "shape": self.shape, "qr": self.number, "width": self.width,
                "height": self.height, "depth": self.depth}


def default_blocks() -> list[Block]:
    """The five blocks of §5.1.2, left to right as the robot sees them."""
    spec = [("blue", "triangular", 0.12, 0.05), ("brown", "cubic", 0.05, 0.05), ("yellow", "bridge-shaped", 0.12, 0.05),
            ("green", "rectangular", 0.05, 0.15), ("red", "cylindric", 0.05, 0.15)]
    return [Block(f"block{k}", k, c, s, w, h, 0.05, 0.1 + 0.2 * (k - 1), 0.3)
            for k, (c, s, w, h) in enumerate(spec, 1)]


@dataclass(frozen=True)
class Command:
    """A command of the experiment: the text, the primitive, the block meant and the descriptor used."""
    text: str
    primitive: str
    target: str
    descriptor: str
    value: str


@dataclass
class Reply:
    """The robot's answer to one utterance: the dialogue's outcome and the primitive it executed."""
    outcome: Outcome
    executed: tuple[str, str] | None = None
    effect: str = ""

    @property
    def message(self) -> str:
        return self.outcome.message if not self.effect else f"{self.outcome.message} {self.effect}"

    def to_dict(self) -> dict[str, Any]:
        d = self.outcome.to_dict()
        d["executed"] = list(self.executed) if self.executed else None
        d["effect"] = self.effect
        d["said"] = self.message
        return d


def blocks_grammar() -> Any:
    """The command grammar with a Pointing frame ("point at the red block")."""
    from knowbot.language import RULES, Grammar
    from knowbot.language.grammar import THINGS, FrameRule, R

    pointing = FrameRule("Pointing", ("point at", "point to", "point", "indicate"),
                         (R("Theme", "np", classes=THINGS),), needs=("Theme",))
    return Grammar(rules=RULES + (pointing,))


class BlocksWorld:
    """The table, its blocks and the robot's knowledge of them.

    Args:
        known: the descriptors the robot senses (names of Table 5.1's: colour, shape, block_id, height,
            width, location); all of them by default.
        user: whose referring expressions the robot learns.
        pipeline, on_multi, random_state, unknown_words: as :class:`ReferringDialogue`.
        blocks: the blocks (the five of §5.1.2 by default).
        effects: the primitives move the blocks (push, move); False keeps the table as it is (the
            experiment, whose commands describe the blocks where they first are).
    """

    def __init__(self, known: Sequence[str] | None = None, *, user: str = "default", pipeline: str = "descriptors",
                 on_multi: str = "ask", random_state: int | None = None, blocks: Sequence[Block] | None = None,
                 effects: bool = True, unknown_words: str = "fail") -> None:
        from knowbot.kb import KnowledgeBase
        from knowbot.kb.engine import PROLOG_DIR
        from knowbot.language import Lexicon, Parser

        self.blocks = [replace(b) for b in (blocks or default_blocks())]
        self._initial = [replace(b) for b in self.blocks]
        self.kb = KnowledgeBase([PROLOG_DIR / "domain" / "blocks.pl"])
        try:
            self.kb.add_instance("table", "Table", x=0.5, y=0.3, theta=-math.pi / 2,
                                 props={"width": 1.2, "depth": 0.6, "height": 0.75})
            for b in self.blocks:
                self.kb.add_instance(b.label, "Block", x=b.x, y=b.y, props=b.props())
            self.kb.set_robot(*ROBOT_POSE)
            self.parser = Parser(Lexicon.from_kb(self.kb), blocks_grammar())
            self.held: str | None = None
            self.log: list[tuple[str, str]] = []
            self.user, self.pipeline, self.on_multi, self.effects = user, pipeline, on_multi, effects
            self.unknown_words = unknown_words
            self._parse_cache: dict[Any, list[Any]] = {}
            self.reset(known, random_state=random_state)
        except BaseException:
            self.kb.close()
            raise

    def reset(self, known: Sequence[str] | None = None, *, random_state: int | None = None,
              forget: bool = True) -> None:
        """Puts the blocks back, declares the ``known`` descriptors, senses, and (``forget``) forgets what
        the user taught; a new dialogue."""
        moved = [b.label for b, b0 in zip(self.blocks, self._initial) if (b.x, b.y) != (b0.x, b0.y)]
        self.blocks = [replace(b) for b in self._initial]
        for b in self.blocks:
            if b.label in moved:
                self.kb.update(b.label, x=b.x, y=b.y)
        self.held = None
        self.log = []
        self.known = [d.name for d in descriptor_set("blocks", known)] if known is not None else \
            [d.name for d in BLOCKS_DESCRIPTORS]
        self.descriptors = DescriptorKB(self.kb, descriptor_set("blocks", self.known))
        self.descriptors.sense(ROBOT_POSE)
        if forget:
            self.descriptors.forget(self.user)
        self.dialogue = ReferringDialogue(self.kb, self.descriptors, user=self.user, parser=self.parser,
                                          pipeline=self.pipeline, on_multi=self.on_multi, random_state=random_state,
                                          parse_cache=self._parse_cache, unknown_words=self.unknown_words)

    def close(self) -> None:
        self.kb.close()

    def __enter__(self) -> BlocksWorld:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    # ---- the user's words ---------------------------------------------------------------------------
    def say(self, text: str) -> Reply:
        """One utterance of the user (a command, another description, yes / no); runs the primitive
        when the command grounds."""
        return self._act(self.dialogue.say(text))

    def command(self, text: str) -> Reply:
        return self._act(self.dialogue.command(text))

    def redescribe(self, text: str) -> Reply:
        return self._act(self.dialogue.redescribe(text))

    def feedback(self, correct: bool) -> Reply:
        return Reply(self.dialogue.feedback(correct))

    def _act(self, out: Outcome) -> Reply:
        if out.status != "ok" or out.entity is None:
            return Reply(out)
        prim = VERBS.get(out.action or "")
        if prim is None:
            return Reply(out, effect=f"I cannot {out.action} with my arms (primitives: {', '.join(PRIMITIVES)}).")
        effect = self.execute(prim, out.entity)
        return Reply(out, (prim, out.entity), effect + " Is that right?")

    # ---- primitives ---------------------------------------------------------------------------------
    def block(self, label: str) -> Block:
        for b in self.blocks:
            if b.label == label:
                return b
        raise KnowbotError(f"no block {label!r} (blocks: {', '.join(b.label for b in self.blocks)})", field="block")

    def execute(self, primitive: str, label: str) -> str:
        """Runs a primitive on a block: touch and point change nothing; grab holds it (the block held
        before is put down where it was); push slides it 10 cm away from the robot; move lifts it and
        puts it down 10 cm nearer. Returns what happened. \\raises KnowbotError: an unknown primitive
        or block."""
        if primitive not in PRIMITIVES:
            raise KnowbotError(f"no primitive {primitive!r} (primitives: {', '.join(PRIMITIVES)})", field="primitive")
        b = self.block(label)
        self.log.append((primitive, label))
        if primitive == "grab":
            self.held = label
            return f"(holding {label})"
        if primitive in ("push", "move") and not self.effects:
            return f"({primitive}ed {label})"
        if primitive in ("push", "move"):
            b.y += 0.1 if primitive == "push" else -0.1
            self.kb.update(label, x=b.x, y=b.y)
            if self.held == label:
                self.held = None
            self.descriptors.sense(ROBOT_POSE)
            return f"({label} now at x {b.x:.2f}, y {b.y:.2f} m)"
        return f"({primitive}ed {label})" if primitive == "touch" else f"(pointing at {label})"

    # ---- the user's side (the experiment) ------------------------------------------------------------
    def truth(self) -> dict[str, dict[str, str]]:
        """Every block's value of every Table 5.1 descriptor: what a user can say about it."""
        ctx = SensingContext(robot=ROBOT_POSE)
        out: dict[str, dict[str, str]] = {}
        for b in self.blocks:
            inst = {"label": b.label, "concept": "Block", "x": b.x, "y": b.y, "props": b.props()}
            out[b.label] = {d.name: v for d in BLOCKS_DESCRIPTORS if (v := d.sense(inst, ctx)) is not None}
        return out

    def all_commands(self) -> list[Command]:
        """Every command of the setting: each primitive on each block with each of its descriptors
        ("grab the yellow block", "point at the left block", "touch the narrow block": some match
        several blocks). 5 x 5 x 6 = 150."""
        truth = self.truth()
        return [Command(f"{SAY[p]} the {v} block", p, label, d, v)
                for p in PRIMITIVES for label, vals in truth.items() for d, v in vals.items()]



@dataclass
class SimulatedUser:
    """A user of the Fig. 5.4 experiment, who knows the blocks and insists until the robot acts on the
    block meant. When the robot cannot understand the description, or acts on another block (the user
    says no), the user describes the block again with a descriptor not used yet in this command (all of
    them again once every one has been used; thesis §5.1.2).

    ``adaptive``: the user also learns how to talk to this robot (the point of §5.1: "the user is able
    to understand over time what a robot can and cannot ground"): among the descriptors not used yet,
    one that worked before comes first, one the robot said it did not understand last. With the
    two-step baseline the robot never says what it did not understand, so only the successes teach.
    """
    rng: Any
    adaptive: bool = True
    worked: set[str] = field(default_factory=set)
    not_understood: set[str] = field(default_factory=set)
    answers: int = 0

    def next_descriptor(self, names: Sequence[str], used: Sequence[str]) -> str:
        left = [d for d in names if d not in used]
        if not self.adaptive:
            return self.rng.choice(left)
        for group in ([d for d in left if d in self.worked],
                      [d for d in left if d not in self.worked and d not in self.not_understood], left):
            if group:
                return self.rng.choice(group)
        raise AssertionError("no descriptor left")

    def run(self, world: BlocksWorld, cmd: Command, *, cap: int = 40) -> tuple[int, bool]:
        """Gives one command until it succeeds; returns the interactions (descriptions given) and
        whether it succeeded within ``cap``. ``self.answers`` counts the yes / no answers given to the
        robot's actions."""
        truth = world.truth()[cmd.target]
        names = list(truth)
        used = [cmd.descriptor]
        reply = world.command(cmd.text)
        n = 1
        while True:
            out = reply.outcome
            d = used[-1]
            if out.status == "ok":
                self.answers += 1
                if out.entity == cmd.target:
                    world.feedback(True)
                    self.worked.add(d)
                    self.not_understood.discard(d)
                    return n, True
                world.feedback(False)
                self.worked.discard(d)
            elif out.status == "ask" and truth[d] in " ".join(w for e in out.elements for w in e.asked).split():
                self.not_understood.add(d)
                self.worked.discard(d)
            if n >= cap:
                world.dialogue._close()
                return n, False
            if len(used) == len(names):
                used = []
            d = self.next_descriptor(names, used)
            used.append(d)
            reply = world.redescribe(f"{SAY[cmd.primitive]} the {truth[d]} block")
            n += 1
