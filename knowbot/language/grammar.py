"""The grammars: frame rules whose semantic output is a frame with typed frame elements (thesis §3.5.2).

A :class:`FrameRule` names a frame, the lexical units that evoke it (verbs, possibly with a particle:
"pick up") and its :class:`Role` s: each role is a frame element filled by a chunk of the utterance — a
noun phrase (``np``), a prepositional phrase (``pp``: the preposition is part of the element, as in
HuRIC), either (``np|pp``), a manner adverb (``adv``) or a particle (``part``: "on" in "turn on the
light"). Roles restrict the classes of their noun phrase's head (the Goal of Motion: areas, objects,
structural elements, people). The same rules are parsed by :mod:`knowbot.language.parse` and exported
to JSGF by :mod:`knowbot.language.jsgf`.

Grammars are grouped in sets that the PNP context places choose (§3.4.3): ``command`` (always),
``categorize`` (CCategorize: "this is the fire extinguisher"), ``confirm`` (CConfirm: yes / no) and
``which_place`` (CWhichPlace: "any", "the one near the door").
"""
from __future__ import annotations

from dataclasses import dataclass, field

from knowbot.language.lexicon import AREA, OBJECT, PERSON, STRUCTURE

PLACES = frozenset({AREA, OBJECT, STRUCTURE, PERSON})
THINGS = frozenset({OBJECT})
PEOPLE = frozenset({PERSON})

# prepositions (tuples of words) introducing the elements
GOAL_PREPS = ("to", "into", "towards", "toward", "near", "in", "inside", "in front of", "behind", "next to",
              "close to", "beside", "by", "at", "onto", "on", "up to", "over to", "back to", "near to",
              "closer to", "far from", "nearest to", "closest to", "to the left of", "to the right of", "on the left of",
              "on the right of", "at the left of", "at the right of", "under", "in the direction of")
DIRECTIONAL_PREPS = ("to", "into", "towards", "toward", "up to", "over to", "back to", "onto", "in the direction of")
PLACE_PREPS = ("on", "onto", "in", "into", "inside", "on top of", "near", "next to", "close to", "beside",
               "by", "at", "under", "behind", "in front of", "on the left of", "on the right of",
               "to the left of", "to the right of", "at the left of", "at the right of", "over", "above",
               "below", "underneath", "to")
GROUND_PREPS = ("in", "on", "at", "inside", "near", "next to", "close to", "by", "under", "behind",
                "in front of", "around", "on the left of", "on the right of", "beside", "within")
SOURCE_PREPS = ("from", "off", "out of", "off of")
PATH_PREPS = ("from", "through", "along", "via", "past", "across", "around")
MANNER = ("slowly", "quickly", "fast", "carefully", "gently", "slow", "quietly", "faster", "slower",
          "immediately", "straight")
PARTICLES = ("on", "off", "up", "down", "left", "right", "around", "back", "over")


_PREP_CACHE: dict[tuple[str, ...], frozenset[tuple[str, ...]]] = {}
_LU_CACHE: dict[tuple[str, ...], list[tuple[str, ...]]] = {}


@dataclass(frozen=True)
class Role:
    """A frame element the rule can fill."""
    name: str
    kind: str  # "np", "pp", "np|pp", "adv", "part"
    preps: tuple[str, ...] = ()
    classes: frozenset[str] | None = None  # head classes accepted (None: any)
    first: bool = False  # only as the first chunk after the lexical unit ("bring *me* the bottle")
    words: tuple[str, ...] = ()  # for "part": the particles
    slot: str | None = None  # roles sharing a slot exclude each other (Closure: portal or object)

    def prep_tuples(self) -> frozenset[tuple[str, ...]]:
        got = _PREP_CACHE.get(self.preps)
        if got is None:
            got = _PREP_CACHE[self.preps] = frozenset(tuple(p.split()) for p in self.preps)
        return got


@dataclass(frozen=True)
class FrameRule:
    """A frame, its lexical units and roles; ``needs``: at least one of these roles must be filled."""
    frame: str
    lus: tuple[str, ...]
    roles: tuple[Role, ...]
    needs: tuple[str, ...] = ()
    grammar: str = "command"
    copula: bool = False  # "X is Y": the first role is the subject before the lexical unit

    def lu_tuples(self) -> list[tuple[str, ...]]:
        got = _LU_CACHE.get(self.lus)
        if got is None:
            got = _LU_CACHE[self.lus] = [tuple(lu.split()) for lu in self.lus]
        return got


def R(name: str, kind: str, preps: tuple[str, ...] = (), classes: frozenset[str] | None = None, **kw) -> Role:
    return Role(name, kind, preps, classes, **kw)


AGENT = R("Agent", "agent")  # "could *you* bring ...": filled from the polite prefix
MANNER_ROLE = R("Manner", "adv", words=MANNER)

RULES: tuple[FrameRule, ...] = (
    # ---- HuRIC / FrameNet frames ---------------------------------------------------------------
    FrameRule("Motion", ("go", "move", "walk", "come", "navigate", "head", "drive", "run", "proceed",
                         "return", "get", "go back", "come back", "travel", "step"),
              (R("Goal", "pp", GOAL_PREPS, PLACES), R("Path", "pp", PATH_PREPS), MANNER_ROLE,
               R("Direction", "part", first=True, words=("forward", "forwards", "backward", "backwards", "back",
                                                         "ahead", "straight", "left", "right"))),
              needs=("Goal", "Path", "Manner", "Direction")),
    FrameRule("Motion", ("reach", "approach", "join"),
              (R("Goal", "np", classes=PLACES), R("Path", "pp", PATH_PREPS), MANNER_ROLE), needs=("Goal",)),
    FrameRule("Bringing", ("bring", "carry", "fetch", "deliver", "bring back"),
              (AGENT, R("Beneficiary", "np", classes=PEOPLE, first=True), R("Theme", "np", classes=THINGS),
               R("Goal", "pp", GOAL_PREPS, PLACES - PEOPLE), R("Beneficiary", "pp", ("to", "for"), PEOPLE),
               R("Source", "pp", SOURCE_PREPS), MANNER_ROLE),
              needs=("Theme",)),
    # "take the bottle near the fridge" is Taking; "take the bottle to the fridge" Bringing
    FrameRule("Bringing", ("take", "get", "take back"),
              (AGENT, R("Beneficiary", "np", classes=PEOPLE, first=True), R("Theme", "np", classes=THINGS),
               R("Goal", "pp", DIRECTIONAL_PREPS, PLACES - PEOPLE), R("Beneficiary", "pp", ("to", "for"), PEOPLE),
               R("Source", "pp", SOURCE_PREPS), MANNER_ROLE),
              needs=("Goal", "Beneficiary")),
    FrameRule("Taking", ("take", "get", "grab", "catch", "pick up", "pick", "collect", "seize", "hold",
                         "lift"),
              (R("Theme", "np", classes=THINGS), R("Source", "pp", SOURCE_PREPS), MANNER_ROLE),
              needs=("Theme",)),
    FrameRule("Placing", ("put", "place", "set", "lay", "position", "stick", "put down", "set down"),
              (R("Theme", "np", classes=THINGS), R("Goal", "pp", PLACE_PREPS, PLACES)), needs=("Theme",)),
    FrameRule("Releasing", ("drop", "leave", "release", "let go", "let go of"),
              (R("Theme", "np", classes=THINGS), R("Goal", "pp", PLACE_PREPS, PLACES)), needs=("Theme",)),
    FrameRule("Giving", ("give", "hand", "pass", "offer", "hand over"),
              (R("Recipient", "np", classes=PEOPLE, first=True), R("Theme", "np", classes=THINGS),
               R("Recipient", "pp", ("to",), PEOPLE)), needs=("Theme",)),
    FrameRule("Locating", ("find", "look", "search", "locate", "seek", "look around", "search around",
                           "spot", "detect"),
              (R("Ground", "np", classes=frozenset({AREA, STRUCTURE}), first=True),  # "search the bedroom for ..."
               R("Sought_entity", "np|pp", ("for",), PLACES), R("Ground", "pp", GROUND_PREPS, PLACES)),
              needs=("Sought_entity",)),
    FrameRule("Inspecting", ("check", "inspect", "examine", "control", "verify", "monitor", "check on"),
              (R("Ground", "np", classes=PLACES),
               R("Desired_state", "part", words=("open", "closed", "on", "off", "empty", "clean", "locked",
                                                 "unlocked", "dirty", "full", "ready", "working", "broken"))),
              needs=("Ground",)),
    FrameRule("Change_operational_state", ("turn", "switch", "activate", "deactivate", "power", "start",
                                           "shut"),
              (R("Operational_state", "part", words=("on", "off", "up", "down")), R("Device", "np", classes=THINGS),
               R("Operational_state", "part", words=("on", "off", "up", "down"))),
              needs=("Device",)),
    FrameRule("Cotheme", ("follow", "accompany", "escort", "go with", "come with", "track", "chase"),
              (R("Cotheme", "np", classes=PEOPLE | THINGS), MANNER_ROLE, R("Goal", "pp", DIRECTIONAL_PREPS, PLACES)),
              needs=("Cotheme",)),
    FrameRule("Closure", ("open", "close", "shut", "lock", "unlock", "seal"),
              (R("Container_portal", "np", classes=frozenset({STRUCTURE}), slot="what"),
               R("Containing_object", "np", classes=THINGS, slot="what")),
              needs=("Container_portal", "Containing_object")),
    FrameRule("Arriving", ("enter", "arrive", "get into", "get in"),
              (R("Goal", "np|pp", ("at", "in", "into", "to"), PLACES),), needs=("Goal",)),
    FrameRule("Attaching", ("connect", "disconnect", "attach", "detach", "plug", "unplug", "hook",
                            "link", "plug in"),
              (R("Item", "np", classes=THINGS), R("Goal", "pp", ("to", "from", "into", "in", "with"), PLACES)),
              needs=("Item", "Goal")),
    FrameRule("Change_direction", ("turn", "rotate", "spin", "face"),
              (R("Direction", "part", words=("left", "right", "around", "back", "backwards")),
               R("Direction", "pp", ("to the", "towards the", "to your", "on your"),), MANNER_ROLE),
              needs=("Direction",)),
    FrameRule("Perception_active", ("look", "watch", "observe", "stare", "face", "see"),
              (R("Phenomenon", "np|pp", ("at", "toward", "towards"), PLACES),), needs=("Phenomenon",)),
    FrameRule("Manipulation", ("push", "pull", "press", "touch", "move", "shake", "squeeze", "rub",
                               "wipe", "clean"),
              (R("Entity", "np", classes=THINGS | frozenset({STRUCTURE})),), needs=("Entity",)),
    FrameRule("Being_located", ("is", "are", "'s"),
              (R("Theme", "np", classes=PLACES), R("Location", "pp", GROUND_PREPS, PLACES)),
              needs=("Location",), copula=True),
    # ---- the robot's own frames (the behaviours of §3.4) ----------------------------------------
    FrameRule("Memorize", ("memorize", "memorise", "remember", "learn", "store", "save", "record",
                           "tag", "note"),
              (R("Theme", "np", classes=PLACES), R("Ground", "pp", GROUND_PREPS, PLACES))),
    FrameRule("Forget", ("forget", "delete", "remove", "erase", "drop from memory", "cancel"),
              (R("Theme", "np", classes=PLACES),), needs=("Theme",)),
    FrameRule("Update", ("update", "correct", "change", "relocate", "refresh"),
              (R("Theme", "np", classes=PLACES), R("Location", "pp", GROUND_PREPS, PLACES)), needs=("Theme",)),
    FrameRule("Home", ("go home", "go back home", "return home", "come home", "go to your base",
                       "go back to your base", "go to base", "back home", "home", "go to the charging station",
                       "return to base"), ()),
    FrameRule("Get_closer", ("come closer", "get closer", "move closer", "come here", "come near",
                             "approach me", "come over here", "closer", "come to me"), (MANNER_ROLE,)),
    FrameRule("Identify", ("what is this", "what is that", "what's this", "what's that", "what is it",
                           "do you know this", "do you know what this is", "tell me what this is",
                           "what do you see", "recognize this", "recognise this"), ()),
    FrameRule("Stop", ("stop", "halt", "wait", "freeze", "stay", "stand still", "stop moving", "hold on",
                       "stay here", "wait here", "pause", "abort"), ()),
    # ---- context grammars -------------------------------------------------------------------------
    FrameRule("Being_in_category", ("is", "'s", "are"),
              (R("Item", "np", classes=None), R("Category", "np", classes=PLACES)), needs=("Category",),
              grammar="categorize", copula=True),
    FrameRule("Being_in_category", ("",), (R("Category", "np", classes=PLACES),), needs=("Category",),
              grammar="categorize"),
    FrameRule("Yes", ("yes", "yeah", "yep", "yes please", "sure", "correct", "right", "ok", "okay",
                      "exactly", "that is right", "that 's right", "that is correct", "of course",
                      "affirmative", "keep it", "yes keep it", "yes it is", "it is"), (), grammar="confirm"),
    FrameRule("No", ("no", "nope", "wrong", "not really", "that is wrong", "that 's wrong", "negative",
                     "no it is not", "it is not", "no way", "remove it", "no remove it", "do not keep it",
                     "don't keep it", "no thanks"), (), grammar="confirm"),
    FrameRule("Any", ("any", "any one", "anyone", "whichever", "whatever", "it does not matter",
                      "it doesn't matter", "doesn't matter", "does not matter", "any of them", "either",
                      "either one", "you choose", "the closest one", "the nearest one"), (),
              grammar="which_place"),
    FrameRule("Specification", ("",), (R("Description", "np", classes=PLACES),), needs=("Description",),
              grammar="which_place"),
)

GRAMMARS = ("command", "categorize", "confirm", "which_place")

# The PNP context places (thesis Figs 3.13, 3.14) and the grammar each one activates.
CONTEXT_GRAMMARS = {"CCategorize": "categorize", "CConfirm": "confirm", "CWhichPlace": "which_place",
                    "categorize": "categorize", "confirm": "confirm", "which_place": "which_place"}


def active_grammars(context_places: list[str] | tuple[str, ...] | set[str] = ()) -> list[str]:
    """The grammar sets active under the marked context places: ``command`` always, plus the one of each
    context place (its name or ``ctx.NAME``); unknown context places activate nothing."""
    out = ["command"]
    for c in context_places:
        g = CONTEXT_GRAMMARS.get(c.split(".", 1)[1] if c.startswith("ctx.") else c)
        if g and g not in out:
            out.append(g)
    return out


@dataclass
class Grammar:
    """A set of frame rules (all of them by default), restricted to some grammar sets."""
    rules: tuple[FrameRule, ...] = RULES
    enabled: tuple[str, ...] = GRAMMARS
    extra_fillers: tuple[str, ...] = field(default_factory=tuple)

    def active(self, grammars: list[str] | tuple[str, ...]) -> list[FrameRule]:
        return [r for r in self.rules if r.grammar in grammars and r.grammar in self.enabled]
