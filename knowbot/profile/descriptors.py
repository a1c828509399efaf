"""Sensing descriptors (thesis §5.1.1): what the robot can sense, and the words that name it.

A sensing operation maps sensed data to an instance of a sensing descriptor, f_sensing: D -> SD (the
colour of an object's pixels -> ``red``). The knowledge base holds each descriptor the robot has and its
known values; a word of a command that is no known value of any descriptor is an *unknown instance*:
the robot cannot ground it with its own sensing, however well it parses the sentence.

:class:`SensingDescriptor` is one descriptor (its values, synonyms and how its value is sensed from an
instance signature); :data:`DESCRIPTOR_SETS` holds Table 5.1's descriptors of the blocks world and the
colour / size / position of the office and home worlds; :class:`DescriptorKB` declares them in a
:class:`~knowbot.kb.KnowledgeBase` (facts ``sd_descriptor/1``, ``sd_word/3``, ``sd_sensed/3`` of
``prolog/profile.pl``), senses the instances and keeps the users' ``sd_grounding`` counts.
"""
from __future__ import annotations

import math
import statistics
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Sequence

from knowbot.errors import KnowbotError

KINDS = ("property", "threshold", "ordinal", "size", "position")
ORDINALS = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth")


@dataclass(frozen=True)
class SensingDescriptor:
    """A sensing descriptor SD_i and its known instances sd_j (thesis §5.1.1, Table 5.1).

    Args:
        name: the descriptor ("colour", "shape", "block_id", ...).
        values: its known values, as words ("red", "cylindric").
        kind: how a value is sensed from an instance signature:
            ``property`` the instance property ``property`` holds the value (the colour a camera gave);
            ``threshold`` the number in ``property`` is below or above ``threshold`` (values[0], values[1]:
            "short" / "tall" from a measured height);
            ``ordinal`` the integer in ``property`` (1, 2, ...) read as "first", "second", ... (a QR code);
            ``size`` the footprint W x D (x H) against the others of the same concept: "big" / "small"
            (values[0], values[1]) beyond ``ratio`` of their median, nothing in between;
            ``position`` the bearing from the robot's pose: left / center / right (values[0..2]) outside
            or inside ±``cone_deg``.
        property: the instance property read (``property``, ``threshold``, ``ordinal``).
        synonyms: other words for a value ({"large": "big"}).
        threshold, ratio, cone_deg: the parameters of those kinds.
    """
    name: str
    values: tuple[str, ...]
    kind: str = "property"
    property: str | None = None
    synonyms: Mapping[str, str] = field(default_factory=dict)
    threshold: float | None = None
    ratio: float = 1.2
    cone_deg: float = 10.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise KnowbotError("a descriptor needs a name", field="name")
        if self.kind not in KINDS:
            raise KnowbotError(f"kind must be one of {', '.join(KINDS)}, not {self.kind!r}", field=f"{self.name}.kind")
        if not self.values or not all(isinstance(v, str) and v and v == v.lower() for v in self.values):
            raise KnowbotError("values are non-empty lower-case words", field=f"{self.name}.values")
        need = {"threshold": 2, "size": 2, "position": 3}.get(self.kind)
        if need and len(self.values) != need:
            raise KnowbotError(f"a {self.kind} descriptor has {need} values", field=f"{self.name}.values")
        if self.kind in ("property", "threshold", "ordinal") and not self.property:
            raise KnowbotError(f"a {self.kind} descriptor reads a property: give property=", field=f"{self.name}.property")
        if self.kind == "threshold" and not isinstance(self.threshold, (int, float)):
            raise KnowbotError("a threshold descriptor needs threshold=", field=f"{self.name}.threshold")
        for w, v in self.synonyms.items():
            if v not in self.values:
                raise KnowbotError(f"synonym {w!r} names {v!r}, which is not a value", field=f"{self.name}.synonyms")

    def words(self) -> list[tuple[str, str]]:
        """Every word that is an instance of this descriptor, with the value it names."""
        return [(v, v) for v in self.values] + [(w, v) for w, v in self.synonyms.items()]

    def value_of(self, word: str) -> str | None:
        """The value a word names, None when it is not an instance of this descriptor."""
        w = word.lower()
        return w if w in self.values else self.synonyms.get(w)

    def sense(self, instance: Mapping[str, Any], context: SensingContext) -> str | None:
        """f_sensing: the value of this descriptor for an instance signature (label, concept, x, y,
        props as :meth:`KnowledgeBase.instance` gives it), or None when it has none."""
        props = instance.get("props") or {}
        if self.kind == "property":
            v = props.get(self.property)
            return self.value_of(v) if isinstance(v, str) else None
        if self.kind == "threshold":
            v = props.get(self.property)
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                return None
            return self.values[0] if v < self.threshold else self.values[1]
        if self.kind == "ordinal":
            v = props.get(self.property)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or int(v) != v or not 1 <= v <= len(self.values):
                return None
            return self.values[int(v) - 1]
        if self.kind == "size":
            v = _volume(props)
            ref = context.size_reference(instance.get("concept"))
            if v is None or ref is None or ref <= 0:
                return None
            if v >= self.ratio * ref:
                return self.values[0]
            if v * self.ratio <= ref:
                return self.values[1]
            return None
        # position: the bearing from the robot, its left positive (the robot's own frame)
        if context.robot is None:
            return None
        rx, ry, rt = context.robot
        x, y = instance.get("x"), instance.get("y")
        if x is None or y is None or (abs(x - rx) < 1e-9 and abs(y - ry) < 1e-9):
            return None
        b = math.atan2(y - ry, x - rx) - rt
        b = (b + math.pi) % (2 * math.pi) - math.pi
        c = math.radians(self.cone_deg)
        return self.values[0] if b > c else self.values[2] if b < -c else self.values[1]

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "values": list(self.values), "kind": self.kind, "property": self.property,
                "synonyms": dict(self.synonyms), "threshold": self.threshold}


def _volume(props: Mapping[str, Any]) -> float | None:
    w, d = props.get("width"), props.get("depth")
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0 for v in (w, d)):
        return None
    h = props.get("height")
    return float(w) * float(d) * (float(h) if isinstance(h, (int, float)) and not isinstance(h, bool) and h > 0 else 1.0)


@dataclass
class SensingContext:
    """What sensing one instance may look at besides it: the robot's pose (x, y, theta) and the sizes
    of the instances of each concept (the reference a "big" cabinet is big against)."""
    robot: tuple[float, float, float] | None = None
    sizes: dict[str, list[float]] = field(default_factory=dict)

    def size_reference(self, concept: str | None) -> float | None:
        vs = self.sizes.get(concept or "", [])
        return statistics.median(vs) if len(vs) >= 2 else None


# ---- the descriptor sets --------------------------------------------------------------------------------
BLOCKS_DESCRIPTORS: tuple[SensingDescriptor, ...] = (
    SensingDescriptor("colour", ("blue", "brown", "yellow", "green", "red", "orange", "purple"), property="colour"),
    SensingDescriptor("shape", ("triangular", "cubic", "bridge-shaped", "rectangular", "cylindric"), property="shape",
                      synonyms={"cylindrical": "cylindric", "triangle": "triangular", "cube": "cubic",
                                "bridge": "bridge-shaped"}),
    SensingDescriptor("block_id", ORDINALS[:5], kind="ordinal", property="qr"),
    SensingDescriptor("height", ("short", "tall"), kind="threshold", property="height", threshold=0.1,
                      synonyms={"low": "short", "high": "tall"}),
    SensingDescriptor("width", ("narrow", "wide"), kind="threshold", property="width", threshold=0.08,
                      synonyms={"thin": "narrow"}),
    SensingDescriptor("location", ("left", "center", "right"), kind="position",
                      synonyms={"centre": "center", "middle": "center", "central": "center"}),
)
"""Table 5.1: colour, shape, block id, height, width, spatial location (the block id is read from a QR
code as a number; height and width are measured; the location is the bearing from the robot)."""

COLOURS = ("red", "orange", "yellow", "green", "blue", "purple", "brown", "black", "white", "grey", "pink", "silver",
           "golden", "beige")
WORLD_DESCRIPTORS: tuple[SensingDescriptor, ...] = (
    SensingDescriptor("colour", COLOURS, property="colour", synonyms={"gray": "grey", "gold": "golden"}),
    SensingDescriptor("size", ("big", "small"), kind="size", synonyms={"large": "big", "little": "small"}),
    SensingDescriptor("position", ("left", "center", "right"), kind="position",
                      synonyms={"centre": "center", "middle": "center", "central": "center"}),
)
"""The office and home worlds: colour (the signature's colour), size (against the others of the same
concept) and position (left / center / right of the robot)."""

DESCRIPTOR_SETS: dict[str, tuple[SensingDescriptor, ...]] = {
    "blocks": BLOCKS_DESCRIPTORS, "office": WORLD_DESCRIPTORS, "home": WORLD_DESCRIPTORS}


def descriptor_set(name: str, only: Iterable[str] | None = None) -> tuple[SensingDescriptor, ...]:
    """A built-in descriptor set ("blocks", "office", "home"), optionally only the named descriptors.
    \\raises KnowbotError: an unknown set or descriptor name."""
    if name not in DESCRIPTOR_SETS:
        raise KnowbotError(f"no descriptor set {name!r} (sets: {', '.join(DESCRIPTOR_SETS)})", field="descriptors")
    ds = DESCRIPTOR_SETS[name]
    if only is None:
        return ds
    names = [n.strip() for n in only if n.strip()]
    byname = {d.name: d for d in ds}
    for n in names:
        if n not in byname:
            raise KnowbotError(f"no descriptor {n!r} in the {name} set (descriptors: {', '.join(byname)})",
                               field="descriptors")
    return tuple(d for d in ds if d.name in names)


# ---- in the knowledge base --------------------------------------------------------------------------------
@dataclass(frozen=True)
class WordInfo:
    """A word checked against the descriptors: its descriptor and value, or None (an unknown instance)."""
    word: str
    descriptor: str | None
    value: str | None

    @property
    def known(self) -> bool:
        return self.descriptor is not None


@dataclass
class Analysis:
    """What :meth:`DescriptorKB.analyse` found."""
    words: list[WordInfo]
    now: list[str]
    all: list[str]
    counts: dict[tuple[str, str], int]


class DescriptorKB:
    """The sensing descriptors and the users' referring-expression counts in a knowledge base.

    Args:
        kb: the :class:`~knowbot.kb.KnowledgeBase` that holds them (its facts, saved with it).
        descriptors: declare these (replacing those the knowledge base has); None keeps what it has.

    Example::

        dkb = DescriptorKB(kb, descriptor_set("blocks", ["colour"]))
        dkb.sense()                              # sd_sensed facts for every instance
        dkb.classify(["red", "cylindric"])       # red: colour; cylindric: unknown
        dkb.add("cylindric", "block5", user="ann")
    """

    def __init__(self, kb: Any, descriptors: Sequence[SensingDescriptor] | None = None) -> None:
        self.kb = kb
        self._descriptors: dict[str, SensingDescriptor] = {}
        if descriptors is not None:
            self.declare(descriptors)
        else:
            self._descriptors = {d.name: d for d in _rebuild(self.declared())}

    # ---- descriptors ---------------------------------------------------------------------------------
    def declare(self, descriptors: Sequence[SensingDescriptor]) -> None:
        """Replaces the robot's descriptors (what was sensed with others is forgotten; counts stay).
        \\raises KnowbotError: a word that two descriptors share."""
        ds = list(descriptors)
        names = [d.name for d in ds]
        if len(set(names)) != len(names):
            raise KnowbotError("two descriptors have the same name", field="descriptors")
        self.kb._call("sd_declare", descriptors=[{"name": d.name, "words": [list(p) for p in d.words()]} for d in ds])
        self._descriptors = {d.name: d for d in ds}

    @property
    def descriptors(self) -> list[SensingDescriptor]:
        return list(self._descriptors.values())

    def declared(self) -> list[dict[str, Any]]:
        """What the knowledge base holds: [{name, values, words, pairs: [[word, value], ...]}]."""
        return self.kb._call("sd_descriptors")

    def sense(self, robot: Sequence[float] | None = None) -> int:
        """Senses every instance with every descriptor (f_sensing) and stores the values
        (``sd_sensed``), replacing the previous ones. ``robot``: the viewpoint (x, y, theta) of the
        position descriptor; the knowledge base's robot pose by default. Returns the facts stored."""
        world = self.kb._call("dump")
        if robot is None and world.get("robot"):
            robot = world["robot"]
        sizes: dict[str, list[float]] = {}
        for inst in world["instances"]:
            v = _volume(inst.get("props") or {})
            if v is not None:
                sizes.setdefault(inst["concept"], []).append(v)
        ctx = SensingContext(robot=None if robot is None else (float(robot[0]), float(robot[1]),
                                                               float(robot[2]) if len(robot) > 2 else 0.0),
                             sizes=sizes)
        facts = []
        for inst in world["instances"]:
            for d in self._descriptors.values():
                v = d.sense(inst, ctx)
                if v is not None:
                    facts.append([inst["label"], d.name, v])
        return self.kb._call("sd_sense", facts=facts, replace=True)

    def sensed(self, entity: str | None = None) -> dict[str, dict[str, str]]:
        """entity -> {descriptor: value} as sensed."""
        out: dict[str, dict[str, str]] = {}
        for e, d, v in self.kb._call("sd_sensed", entity=entity):
            out.setdefault(e, {})[d] = v
        return out

    def classify(self, words: Sequence[str]) -> list[WordInfo]:
        """selectUnknownInstances (Algorithm 3, line 7): each word with its descriptor, or unknown."""
        if not words:
            return []
        return [WordInfo(r["word"], r["descriptor"], r["value"])
                for r in self.kb._call("sd_classify", words=[_word(w) for w in words])]

    def filter(self, entities: Sequence[str], words: Sequence[str]) -> list[str]:
        """The entities that have, for every known word, the value it names (sensed)."""
        if not words or not entities:
            return list(entities)
        return self.kb._call("sd_filter", entities=list(entities), words=[_word(w) for w in words])

    def analyse(self, words: Sequence[str], entities: Sequence[str], *, said: Sequence[str] = (),
                user: str | None = None) -> Analysis:
        """One step of Algorithm 3 in one request: the words classified; the entities that have the
        values of the known words (``now``) and of those with the known words ``said`` before
        (``all``); the user's counts (when ``user`` is given)."""
        r = self.kb._call("sd_analyse", words=[_word(w) for w in words], said=[_word(w) for w in said],
                          entities=list(entities), user=None if user is None else _user(user))
        return Analysis([WordInfo(c["word"], c["descriptor"], c["value"]) for c in r["classified"]],
                        r["now"], r["all"], {(w, e): n for w, e, n in r["counts"]})

    # ---- sd_grounding counts -------------------------------------------------------------------------
    def counts(self, user: str = "default") -> dict[tuple[str, str], int]:
        """count(association(R, G)) of one user: (word, entity) -> times used."""
        return {(w, e): n for w, e, n in self.kb._call("sd_counts", user=_user(user))}

    def add(self, words: str | Sequence[str], entity: str, *, user: str = "default", by: int = 1) -> dict[str, int]:
        """Asserts sd_grounding(word, entity) or adds ``by`` (negative: feedback that it was wrong) to its
        count; a count that reaches 0 is removed. Returns the new counts of the words.
        \\raises KnowbotError: an entity the knowledge base does not know."""
        ws = [words] if isinstance(words, str) else list(words)
        if isinstance(by, bool) or not isinstance(by, int):
            raise KnowbotError(f"by is an integer, not {by!r}", field="by")
        rows = self.kb._call("sd_add", user=_user(user), words=[_word(w) for w in ws], entity=entity, by=by)
        return {w: n for w, _, n in rows}

    def forget(self, user: str) -> int:
        """Forgets a user's counts; returns how many associations there were."""
        return self.kb._call("sd_forget", user=_user(user))


def bayes_grounding(counts: Mapping[tuple[str, str], int], words: Sequence[str],
                    candidates: Sequence[str]) -> dict[str, float]:
    """The thesis's Bayes rule over the sd_grounding counts: p(G | R; KB) for each candidate G.

    p(G; KB) = the counts of G over all the associations; p(R | G; KB) = count(association(R, G)) /
    sum over R' of count(association(R', G)). Several words multiply (each word's evidence). The
    posterior is normalised over the candidates; {} when no candidate has been associated with every
    word (the words have not been used for any of them).

    Example: counts {("cylindric", "b5"): 3, ("cylindric", "b2"): 1, ("tall", "b5"): 1} give for
    "cylindric" over [b2, b5]: p(b5) = 3/4, p(b2) = 1/4.
    """
    total = sum(counts.values())
    if total <= 0 or not words:
        return {}
    per_g: dict[str, int] = {}
    for (_, g), n in counts.items():
        per_g[g] = per_g.get(g, 0) + n
    scores: dict[str, float] = {}
    for g in dict.fromkeys(candidates):
        ng = per_g.get(g, 0)
        if ng <= 0:
            continue
        s = ng / total  # p(G)
        for r in words:
            s *= counts.get((r, g), 0) / ng  # p(R|G)
        if s > 0:
            scores[g] = s
    z = sum(scores.values())
    return {g: s / z for g, s in scores.items()} if z > 0 else {}


def _rebuild(declared: list[dict[str, Any]]) -> list[SensingDescriptor]:
    """The descriptors a knowledge base holds (a saved one): the built-in descriptor with the same name
    and words, else a ``property`` descriptor reading the property of that name."""
    out = []
    for doc in declared:
        words = set(doc["words"])
        match = next((d for ds in DESCRIPTOR_SETS.values() for d in ds
                      if d.name == doc["name"] and {w for w, _ in d.words()} == words), None)
        if match is None:
            values = tuple(doc["values"])
            match = SensingDescriptor(doc["name"], values, property=doc["name"],
                                      synonyms={w: v for w, v in _pairs(doc) if w not in values})
        out.append(match)
    return out


def _pairs(doc: dict[str, Any]) -> list[tuple[str, str]]:
    return [(p[0], p[1]) for p in doc.get("pairs", [])]


def _word(w: Any) -> str:
    if not isinstance(w, str) or not w.strip():
        raise KnowbotError(f"a word is a non-empty text, not {w!r}", field="words")
    return w.strip().lower()


def _user(u: Any) -> str:
    if not isinstance(u, str) or not u.strip():
        raise KnowbotError(f"a user is named by a non-empty text, not {u!r}", field="user")
    return u.strip()
