"""The knowledge base (thesis §3.2, §3.3.3, §3.4.3, §3.4.4): domain knowledge (taxonomy, synonyms,
typical sizes, default locations) and world knowledge (semantic map, instance signatures) in
SWI-Prolog, their maintenance, and grounding with qualitative spatial reasoning.

Every call crosses to Prolog as JSON data (see :mod:`knowbot.kb.engine`): labels and utterances are
never pasted into goals.
"""
from __future__ import annotations

import json
import math
import os
import re
import shutil
import tempfile
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any, Iterable, Sequence

import yaml

from knowbot.errors import KnowbotError
from knowbot.kb.engine import PROLOG_DIR, engine

DEFAULT_DOMAIN = PROLOG_DIR / "domain" / "default.pl"
FORMAT = "knowbot.world_knowledge"
FORMAT_VERSION = 1
_SPLIT = re.compile(r"[\s,.;:!?()\[\]{}\"/_]+")


def tokens(text: str) -> list[str]:
    """The words of a text as the knowledge base reads them: lower case, punctuation dropped."""
    if not isinstance(text, str):
        raise KnowbotError(f"a description must be text, not {type(text).__name__}", field="description")
    out = []
    for t in _SPLIT.split(text.lower()):
        t = t.strip("'")
        if t.endswith("'s"):
            t = t[:-2]
        if t:
            out.append(t)
    return out


@dataclass
class SpatialParams:
    """Thresholds of the qualitative spatial relations (metres, degrees), thesis §3.4.4.

    t_near: near / far.  t_next: next to / not next to (and "on", "under").
    t_direction: front / behind / left / right hold within this distance of the reference.
    cone_deg: half-angle of the direction cones.
    colocated_distance: without a map, objects closer than this share a place (memorize conflicts).
    """
    t_near: float = 2.5
    t_next: float = 1.0
    t_direction: float = 3.0
    cone_deg: float = 45.0
    colocated_distance: float = 0.3

    def __post_init__(self) -> None:
        for f in ("t_near", "t_next", "t_direction", "cone_deg", "colocated_distance"):
            v = getattr(self, f)
            if not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise KnowbotError(f"must be a positive number, not {v!r}", field=f)
        if self.cone_deg > 90:
            raise KnowbotError("must be at most 90 (the four cones would overlap)", field="cone_deg")


@dataclass
class Grounding:
    """The outcome of grounding a description: OK (one entity), NONE or MULTI (candidates)."""
    status: str
    entities: list[str]
    text: str
    concepts: list[str] = field(default_factory=list)
    relation: str | None = None
    reference: list[str] | None = None
    unknown_words: list[str] = field(default_factory=list)
    any: bool = False
    usual_location: dict | None = None
    span: tuple[int, int] | None = None
    phrase: str = ""

    @property
    def entity(self) -> str | None:
        return self.entities[0] if self.status == "OK" else None

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["span"] = list(self.span) if self.span else None
        return d


@dataclass
class MemorizeResult:
    """What memorize did: added, duplicate (nothing added), resolved (an existing object was
    recognised and perhaps specialised) or conflict (nothing added: other objects are there)."""
    status: str
    label: str | None
    message: str
    existing: list[str]
    warnings: list[str]


class KnowledgeBase:
    """One robot's knowledge of one environment.

    Args:
        domain: extra domain files (Prolog facts ``c/3``, ``abstract/1``, ``size/4``, ``usually_in/2``
            as in ``prolog/domain/default.pl``, or YAML with the same entries) loaded after ours.
        default_domain: load knowbot's default home/office domain first.
        params: thresholds of the spatial relations.

    Example::

        kb = KnowledgeBase.from_world("office_world.yaml")
        kb.ground("the socket near the emergency door").entities   # ['socket3']
        kb.memorize("book cabinet", x=3.0, y=4.1, theta=0.0)
    """

    def __init__(self, domain: Iterable[str | Path] = (), *, default_domain: bool = True,
                 params: SpatialParams | None = None) -> None:
        self._engine = engine()
        self.params = params or SpatialParams()
        self.semantic_map = None
        self.domain_files: list[Path] = []
        self._kb = self._engine.call("new_kb")
        try:
            if default_domain:
                self._call("load_domain_file", file=str(DEFAULT_DOMAIN))
            for f in domain:
                self._add_domain_file(Path(f))
            self.n_concepts = self._call("finish_domain")
        except BaseException:
            self.close()
            raise

    # ---- plumbing ----------------------------------------------------------------------------------
    def _call(self, op: str, **args: Any) -> Any:
        return self._engine.call(op, kb=self._kb, **args)

    def close(self) -> None:
        """Frees the Prolog facts of this knowledge base."""
        if self._kb is not None:
            try:
                self._engine.call("drop_kb", kb=self._kb)
            finally:
                self._kb = None

    def __enter__(self) -> KnowledgeBase:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    # ---- domain knowledge --------------------------------------------------------------------------
    def _add_domain_file(self, path: Path) -> None:
        if not path.is_file():
            raise KnowbotError("the domain file does not exist", path=str(path))
        if path.suffix.lower() in (".yaml", ".yml"):
            self._call("add_domain", facts=_yaml_domain(path), source=str(path))
        else:
            self._call("load_domain_file", file=str(path.resolve()))
        self.domain_files.append(path)

    def concept(self, name: str) -> dict[str, Any]:
        """A concept's parent, ancestors, descendants, words, top class, typical size, usual areas."""
        return self._call("concept", concept=_text(name, "concept"))

    def concepts(self) -> list[str]:
        return self._call("concepts")

    def lookup(self, words: str) -> list[str]:
        """The concepts a word or phrase names ("plug" -> ['Socket']); [] when none."""
        return self._call("lookup", text=_text(words, "words"))

    def is_a(self, concept: str, ancestor: str) -> bool:
        return ancestor in self.concept(concept)["ancestors"] or concept == ancestor

    def more_specific(self, concept: str) -> list[str]:
        return self.concept(concept)["descendants"]

    def more_generic(self, concept: str) -> list[str]:
        return self.concept(concept)["ancestors"]

    def resolve_concept(self, what: str) -> str:
        """The one concept a word, phrase or concept name stands for. \\raises KnowbotError."""
        what = _text(what, "concept")
        if what in self._concept_set():
            return what
        cs = self.lookup(what)
        if not cs:
            raise KnowbotError(f"unknown concept {what!r} (no concept has that name)", field="concept")
        if len(cs) > 1:  # a chain of is-a: the most specific; otherwise ambiguous
            specific = [c for c in cs if all(c == o or o in self.concept(c)["ancestors"] for o in cs)]
            if len(specific) != 1:
                raise KnowbotError(f"{what!r} can name {', '.join(cs)}: say which", field="concept")
            return specific[0]
        return cs[0]

    def _concept_set(self) -> set[str]:
        if not hasattr(self, "_concepts_cache"):
            self._concepts_cache = set(self.concepts())
        return self._concepts_cache

    # ---- world knowledge ---------------------------------------------------------------------------
    @classmethod
    def from_world(cls, world: Any, *, domain: Iterable[str | Path] = (), params: SpatialParams | None = None,
                   semantic_map: Any = None, progress: Any = None) -> KnowledgeBase:
        """The knowledge of a world file: its map's semantic map (built unless given) and its rooms,
        doors, objects, people and robot as instances."""
        from knowbot.world import World

        if not isinstance(world, World):
            world = World.load(world)
        if semantic_map is None:
            from knowbot.maps import MetricMap, build_semantic_map

            m = MetricMap.load(world.map, resolution=world.resolution)
            semantic_map = build_semantic_map(m, world, progress=progress)
        kb = cls(domain, params=params)
        try:
            kb.load_semantic_map(semantic_map)
            kb.load_world(world)
        except BaseException:
            kb.close()
            raise
        return kb

    def load_semantic_map(self, sgm: Any) -> None:
        """Loads a semantic map (a SemanticGridMap, or the folder / semantic_map.json of one) through
        its Prolog export: cells, connect, areas, doors, graph. Its areas become instances."""
        from knowbot.maps import SemanticGridMap

        if not isinstance(sgm, SemanticGridMap):
            sgm = SemanticGridMap.load(sgm)
        self._call("load_map", text=sgm.to_prolog(), source=sgm.source)
        self.semantic_map = sgm
        specs = []
        for a in sgm.areas:
            cells = [f"c{c.id}" for c in sgm.cells if c.area == a.id]
            specs.append({"label": a.label, "concept": a.concept, "x": a.x, "y": a.y, "theta": None,
                          "cells": cells, "area": a.label, "props": {"size_m2": a.size_m2}})
        try:
            self._call("add_instances", specs=specs)
        except KnowbotError as e:
            raise KnowbotError(f"the map's areas: {e.problem}", path=sgm.source, field="areas") from None

    def load_world(self, world: Any) -> None:
        """Adds a world file's doors, objects and people as instances, and the robot's pose. The
        rooms are the semantic map's areas (load it first). Concepts must exist and fit their entry:
        rooms are areas, doors structural elements, objects objects, people persons."""
        from knowbot.world import World

        if not isinstance(world, World):
            world = World.load(world)
        path = str(world.path) if world.path else None
        placed = {o.label: o for o in self.semantic_map.objects} if self.semantic_map else {}
        specs = []

        def check(entry: str, k: int, label: str, concept: str, top: str) -> None:
            where = f"{entry}[{k}].concept"
            if concept not in self._concept_set():
                raise KnowbotError(f"unknown concept {concept!r} for {label}", path=path, field=where)
            info = self.concept(concept)
            if top == "Person":
                ok = concept == "Person" or "Person" in info["ancestors"]
            else:
                ok = info["top"] == top
            if not ok:
                raise KnowbotError(f"{label}: {concept} is not a kind of {top}, as the {entry} entries must be",
                                   path=path, field=where)

        for k, r in enumerate(world.rooms):
            check("rooms", k, r.label, r.concept, "Area")
        for k, d in enumerate(world.doors):
            check("doors", k, d.label, d.concept, "StructuralElement")
            specs.append({"label": d.label, "concept": d.concept, "x": d.x, "y": d.y, "theta": d.theta,
                          "cells": self._point_cells(d.x, d.y), "props": {"width": d.width}})
        for k, o in enumerate(world.objects):
            check("objects", k, o.label, o.concept, "Object")
            p = placed.get(o.label)
            cells = [f"c{c}" for c in p.cells] if p else self._footprint_cells(o.x, o.y, o.theta, o.width, o.depth)
            props: dict[str, Any] = {"width": o.width, "depth": o.depth}
            if o.height is not None:
                props["height"] = o.height
            if o.colour is not None:
                props["colour"] = o.colour
            specs.append({"label": o.label, "concept": o.concept, "x": o.x, "y": o.y, "theta": o.theta,
                          "cells": cells, "props": props})
        for k, pe in enumerate(world.people):
            check("people", k, pe.label, pe.concept, "Person")
            specs.append({"label": pe.label, "concept": pe.concept, "x": pe.x, "y": pe.y, "theta": None,
                          "cells": [], "area": self._area_at(pe.x, pe.y)})
        try:
            self._call("add_instances", specs=specs)
        except KnowbotError as e:
            raise KnowbotError(e.problem, path=path, field=e.field) from None
        if world.robot_pose is not None:
            self.set_robot(*world.robot_pose)

    def add_instance(self, label: str, concept: str, *, x: float, y: float, theta: float | None = None,
                     props: dict[str, Any] | None = None, words: Sequence[str] = ()) -> str:
        """Adds an instance as it is, without the checks of :meth:`memorize` (a known world: a file, a
        data set). ``words``: names of this instance the user may say ("telly", "daniele")."""
        p = dict(props or {})
        _check_props(p)
        concept = self.resolve_concept(concept)
        theta = None if theta is None else _num(theta, "theta")
        x, y = _num(x, "x"), _num(y, "y")
        spec = {"label": _label(label), "concept": concept, "x": x, "y": y, "theta": theta,
                "cells": self._point_cells(x, y), "props": p, "words": [_text(w, "words") for w in words]}
        return self._call("add_instances", specs=[spec])[0]

    def clear_instances(self) -> None:
        """Forgets every instance (the semantic map's areas too); the map and the domain stay."""
        self._call("clear_instances")

    def set_robot(self, x: float, y: float, theta: float = 0.0) -> None:
        """The robot's pose, used by "any" and "the nearest" without a reference."""
        self._call("set_robot", pose=[_num(x, "x"), _num(y, "y"), _num(theta, "theta")])

    def _point_cells(self, x: float, y: float) -> list[str]:
        if self.semantic_map is None:
            return []
        c = self.semantic_map.cell_at(x, y)
        return [] if c is None else [f"c{c}"]

    def _area_at(self, x: float, y: float) -> str | None:
        if self.semantic_map is None:
            return None
        c = self.semantic_map.cell_at(x, y)
        if c is None or not self.semantic_map.cells[c].area:
            return None
        return self.semantic_map.area(self.semantic_map.cells[c].area).label

    def _footprint_cells(self, x: float, y: float, theta: float | None, width: float | None,
                         depth: float | None) -> list[str]:
        if self.semantic_map is None:
            return []
        return [f"c{c}" for c in self.semantic_map.footprint_cells(x, y, theta or 0.0, width or 0.0, depth or 0.0)]

    # ---- maintenance -------------------------------------------------------------------------------
    def memorize(self, what: str, *, x: float, y: float, theta: float | None = None,
                 size: Sequence[float] | None = None, colour: str | None = None,
                 props: dict[str, Any] | None = None, label: str | None = None, concept: str | None = None,
                 on_conflict: str = "ask", replace: Sequence[str] | None = None) -> MemorizeResult:
        """Memorizes an object the user named (``what``: a label already known, or words naming a
        concept: "book cabinet") at a map-frame pose, with its signature.

        Outcomes (thesis §3.3.3): ``duplicate`` when the same object is already in that cell;
        ``resolved`` when a co-located object's concept is the same, a synonym or more generic/specific
        (the more specific is kept; ``message`` says so); ``conflict`` when other objects are there
        (nothing is added: call again with ``on_conflict="keep"`` to add it too, or ``"replace"``
        with ``replace=[labels]`` to remove them); ``added`` otherwise. Sizes outside the concept's
        typical range are ``warnings``. Transactional: on error nothing changes.
        """
        if on_conflict not in ("ask", "keep", "replace"):
            raise KnowbotError(f"must be ask, keep or replace, not {on_conflict!r}", field="on_conflict")
        what = _text(what, "what")
        if concept is None:
            known = self._label_concept(what)
            if known is not None:
                label, concept = label or what, known
            else:
                concept = self.resolve_concept(what)
        else:
            concept = self.resolve_concept(concept)
        if label is not None:
            label = _label(label)
        x, y = _num(x, "x"), _num(y, "y")
        theta = None if theta is None else _num(theta, "theta")
        p: dict[str, Any] = dict(props or {})
        sz = None
        if size is not None:
            if len(size) not in (2, 3):
                raise KnowbotError("must be [W, D] or [W, H, D] in metres", field="size")
            vals = [_num(v, "size") for v in size]
            sz = [vals[0], None, vals[1]] if len(vals) == 2 else vals
            p.update({"width": sz[0], "depth": sz[2]})
            if sz[1] is not None:
                p["height"] = sz[1]
        if colour is not None:
            p["colour"] = _text(colour, "colour")
        _check_props(p)
        cells = self._footprint_cells(x, y, theta, sz[0] if sz else None, sz[2] if sz else None)
        spec = {"label": label, "concept": concept, "x": x, "y": y, "theta": theta, "cells": cells,
                "props": p, "size": sz, "on_conflict": on_conflict,
                "replace": [_label(r) for r in (replace or [])],
                "colocated_distance": self.params.colocated_distance}
        r = self._call("memorize", spec=spec)
        return MemorizeResult(r["status"], r["label"], r["message"], r["existing"], r["warnings"])

    def _label_concept(self, what: str) -> str | None:
        try:
            return self.instance(what)["concept"]
        except KnowbotError:
            return None

    def forget(self, label: str) -> None:
        """Removes an instance. \\raises KnowbotError when no such label is known."""
        self._call("forget", label=_label(label))

    def update(self, label: str, *, x: float, y: float, theta: float | None = None) -> dict[str, Any]:
        """Moves an instance to a new pose (its cells follow); returns its signature."""
        old = self.instance(label)
        x, y = _num(x, "x"), _num(y, "y")
        theta = old["theta"] if theta is None else _num(theta, "theta")
        w, d = old["props"].get("width"), old["props"].get("depth")
        cells = self._footprint_cells(x, y, theta, w, d)
        return self._call("update", label=_label(label), spec={"x": x, "y": y, "theta": theta, "cells": cells})

    def instance(self, label: str) -> dict[str, Any]:
        """An instance signature: label, concept, x, y, theta, centroid, cells, props, area."""
        return self._call("instance", label=_label(label))

    def label_names(self, label: str) -> list[str]:
        """The names an instance is called by: its label's words ("lab1", "lab 1" and, spoken,
        "lab one") and the words it was memorised with. \\raises KnowbotError for an unknown label."""
        return self._call("label_names", label=_label(label))

    def instances(self, concept: str | None = None) -> list[dict[str, Any]]:
        """Every instance, or those of a concept and its descendants."""
        return self._call("instances", concept=None if concept is None else self.resolve_concept(concept))

    def stats(self) -> dict[str, int]:
        return self._call("stats")

    # ---- grounding ---------------------------------------------------------------------------------
    def ground(self, description: str | Sequence[str], *, robot: Sequence[float] | None = None,
               qsr: bool = True, among: Sequence[str] | None = None) -> Grounding:
        """Grounds a description or a whole command ("go to the socket near the emergency door").

        Returns OK (one entity), NONE (none; ``usual_location`` says where such a thing usually is)
        or MULTI (the candidates). "any ..." picks the candidate closest to the robot (``robot`` or
        the pose the knowledge base holds). ``qsr=False`` ignores the spatial relations (the
        baseline of the thesis's Fig. 3.18); ``among`` restricts the candidates (the answer to
        "which one?": "the one near the door").
        \\raises KnowbotError: no known name in the description, a relation word it cannot read.
        """
        if not isinstance(description, str) and not (
                isinstance(description, (list, tuple)) and all(isinstance(w, str) for w in description)):
            raise KnowbotError(f"a description is a text or a list of words, not {type(description).__name__}",
                               field="description")
        text = description if isinstance(description, str) else " ".join(description)
        toks = tokens(text) if isinstance(description, str) else [t.lower() for t in description]
        if not toks:
            raise KnowbotError("the description is empty", field="description")
        opts = {"t_near": self.params.t_near, "t_next": self.params.t_next,
                "t_direction": self.params.t_direction, "cone": math.radians(self.params.cone_deg),
                "qsr": bool(qsr), "robot": None if robot is None else [_num(v, "robot") for v in robot][:2],
                "among": None if among is None else [_label(a) for a in among]}
        r = self._call("ground", tokens=toks, opts=opts)
        if r is None:
            raise KnowbotError(f"no known name of a place, object or concept in {text!r}", field="description")
        s, e = r["span"]
        self._check_leftover(toks, s, e, text)
        return Grounding(status=r["status"].upper(), entities=r["entities"], text=text,
                         concepts=r["concepts"], relation=r["relation"], reference=r["reference"],
                         unknown_words=r["unknown_words"], any=r["any"], usual_location=r["usual_location"],
                         span=(s, e), phrase=" ".join(toks[s:e]))

    def _check_leftover(self, toks: list[str], s: int, e: int, text: str) -> None:
        """Words after the noun phrase that look like a relation we cannot read ("the socket
        diagonally from the door") are an error, not silently dropped."""
        rest = toks[e:]
        if not rest:
            return
        if self._call("relation_start", tokens=rest):
            raise KnowbotError(f"malformed description {text!r}: {' '.join(rest)!r} has no reference "
                               "that the knowledge base knows", field="description")
        r = self._call("parse", tokens=rest)
        if r is not None and r["span"][0] > 0 and r["span"][1] == len(rest):
            between = rest[: r["span"][0]]
            words = " ".join(between)
            if any(w not in _GOAL_WORDS for w in between):
                raise KnowbotError(f"unknown spatial relation {words!r} in {text!r} (known: "
                                   + ", ".join(self.relations()) + ")", field="relation")

    def relations(self) -> list[str]:
        return self._call("relations")

    def parse(self, description: str) -> dict[str, Any] | None:
        """The noun phrase the grounding reads in a description (quantifier, modifiers, head, relation)."""
        return self._call("parse", tokens=tokens(description))

    # ---- save and load -----------------------------------------------------------------------------
    def save(self, directory: str | Path) -> Path:
        """Saves the whole world knowledge (instances, robot, semantic map, user domain files, the users'
        profiles of :mod:`knowbot.profile`) to a
        directory, atomically: it is written beside and swapped in, so a failure leaves the old one."""
        directory = Path(directory)
        parent = directory.resolve().parent
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{directory.name}.", dir=parent))
        try:
            doc = {"format": FORMAT, "version": FORMAT_VERSION, "params": asdict(self.params),
                   "domain": [], "world": self._call("dump"), "semantic_map": None,
                   "profile": self._call("profile_dump")}  # user knowledge (knowbot.profile)
            for k, f in enumerate(self.domain_files):
                name = f"domain/{k}_{f.name}"
                (tmp / "domain").mkdir(exist_ok=True)
                shutil.copyfile(f, tmp / name)
                doc["domain"].append(name)
            if self.semantic_map is not None:
                self.semantic_map.save(tmp / "map", render=False)
                doc["semantic_map"] = "map"
            (tmp / "world.json").write_text(json.dumps(doc, indent=1, ensure_ascii=False), encoding="utf-8")
            old = None
            if directory.exists():
                old = Path(tempfile.mkdtemp(prefix=f".{directory.name}.old.", dir=parent))
                os.rename(directory, old / "x")
            os.rename(tmp, directory)
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
        except OSError as e:
            shutil.rmtree(tmp, ignore_errors=True)
            raise KnowbotError(f"cannot save the world knowledge ({e.strerror or e})", path=str(directory)) from None
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        return directory

    @classmethod
    def load(cls, directory: str | Path) -> KnowledgeBase:
        """Loads what :meth:`save` wrote. \\raises KnowbotError naming the file and the problem."""
        directory = Path(directory)
        f = directory / "world.json"
        try:
            doc = json.loads(f.read_text(encoding="utf-8"))
        except OSError as e:
            raise KnowbotError(f"cannot read the world knowledge ({e.strerror})", path=str(f)) from None
        except (ValueError, UnicodeDecodeError) as e:
            raise KnowbotError(f"not a world knowledge file ({e})", path=str(f)) from None
        if not isinstance(doc, dict) or doc.get("format") != FORMAT:
            raise KnowbotError(f"not a {FORMAT} file", path=str(f))
        if doc.get("version") != FORMAT_VERSION:
            raise KnowbotError(f"version {doc.get('version')} is not {FORMAT_VERSION}", path=str(f))
        try:
            params = SpatialParams(**doc.get("params", {}))
        except TypeError as e:
            raise KnowbotError(f"bad params ({e})", path=str(f), field="params") from None
        kb = cls([directory / d for d in doc.get("domain", [])], params=params)
        try:
            if doc.get("semantic_map"):
                from knowbot.maps import SemanticGridMap

                sgm = SemanticGridMap.load(directory / doc["semantic_map"])
                kb._call("load_map", text=sgm.to_prolog(), source=sgm.source)
                kb.semantic_map = sgm
            kb._call("restore", world=doc["world"])
            if doc.get("profile") is not None:  # absent in files saved before knowbot.profile
                kb._call("profile_restore", profile=doc["profile"])
        except KnowbotError as e:
            kb.close()
            raise KnowbotError(e.problem, path=str(f), field=e.field) from None
        except BaseException:
            kb.close()
            raise
        kb.domain_files = [directory / d for d in doc.get("domain", [])]
        return kb


# ---- helpers -------------------------------------------------------------------------------------------
# words that may join two noun phrases of one command ("bring the cup to the kitchen")
_GOAL_WORDS = {"and", "then", "to", "bring", "take", "go", "put", "with", "for", "give", "from", "please",
               "it", "them", "me", "us", "here", "there", "back", "up", "down", "out", "off", "away", "into",
               "onto", "the", "a", "an", "this", "that", "my", "your", "of", "place", "leave", "carry",
               "move", "inside", "towards", "toward", "over", "through", "past", "along", "across"}


def _text(v: Any, fieldname: str) -> str:
    if not isinstance(v, str) or not v.strip():
        raise KnowbotError(f"must be a non-empty text, not {v!r}", field=fieldname)
    return v.strip()


def _label(v: Any) -> str:
    """A label is kept exactly as given (only an empty or blank one is refused)."""
    _text(v, "label")
    if len(v) > 200:
        raise KnowbotError("a label has at most 200 characters", field="label")
    return v


def _num(v: Any, fieldname: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise KnowbotError(f"must be a finite number, not {v!r}", field=fieldname)
    return float(v)


def _check_props(p: dict[str, Any]) -> None:
    for k, v in p.items():
        if not isinstance(k, str) or not k:
            raise KnowbotError(f"property names are texts, not {k!r}", field="props")
        if v is None or isinstance(v, bool) or isinstance(v, str):
            continue
        if isinstance(v, (int, float)):
            _num(v, f"props.{k}")
            continue
        raise KnowbotError(f"a property value is a text, a number or a boolean, not {type(v).__name__}",
                           field=f"props.{k}")


def _yaml_domain(path: Path) -> list[dict[str, Any]]:
    """A YAML domain file: ``concepts: [{name, is_a, words, abstract, size: {width: [a, b], ...},
    usually_in}]``, as facts for the knowledge base."""
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as e:
        raise KnowbotError(f"cannot read the domain file ({e})", path=str(path)) from None
    except yaml.YAMLError as e:
        line = getattr(getattr(e, "problem_mark", None), "line", None)
        where = f" at line {line + 1}" if line is not None else ""
        raise KnowbotError(f"not valid YAML{where}: {getattr(e, 'problem', e)}", path=str(path)) from None
    if not isinstance(data, dict) or not isinstance(data.get("concepts"), list) or set(data) - {"concepts"}:
        raise KnowbotError("a YAML domain file is a mapping with one key, concepts: a list", path=str(path))
    facts: list[dict[str, Any]] = []
    for k, e in enumerate(data["concepts"]):
        where = f"concepts[{k}]"
        if not isinstance(e, dict) or not isinstance(e.get("name"), str) or not isinstance(e.get("is_a"), str):
            raise KnowbotError("each concept needs a name and an is_a (texts)", path=str(path), field=where)
        unknown = set(e) - {"name", "is_a", "words", "abstract", "size", "usually_in"}
        if unknown:
            raise KnowbotError(f"unknown key {sorted(unknown)[0]!r}", path=str(path), field=where)
        words = e.get("words", [])
        if not isinstance(words, list) or not all(isinstance(w, str) for w in words):
            raise KnowbotError("words must be a list of texts", path=str(path), field=f"{where}.words")
        facts.append({"concept": e["name"], "parent": e["is_a"], "words": words})
        if e.get("abstract"):
            facts.append({"abstract": e["name"]})
        if "usually_in" in e:
            if not isinstance(e["usually_in"], str):
                raise KnowbotError("usually_in is an area concept", path=str(path), field=f"{where}.usually_in")
            facts.append({"usually_in": [e["name"], e["usually_in"]]})
        if "size" in e:
            s = e["size"]
            if not isinstance(s, dict) or set(s) - {"width", "height", "depth"}:
                raise KnowbotError("size is {width: [min, max], height: [...], depth: [...]}",
                                   path=str(path), field=f"{where}.size")
            rng = []
            for dim in ("width", "height", "depth"):
                r = s.get(dim)
                if r is not None and not (isinstance(r, list) and len(r) == 2
                                          and all(isinstance(v, (int, float)) for v in r)):
                    raise KnowbotError("a range is [min, max] in metres", path=str(path), field=f"{where}.size.{dim}")
                rng.append(r)
            facts.append({"size": [e["name"], *rng]})
    return facts
