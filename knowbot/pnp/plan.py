"""A Petri Net Plan: places, transitions and arcs with PNP labels, and what those labels mean.

Labels follow the original PNP library and its JARP editor:

* places: ``A.exec`` (or ``A.ex``, or the old ``ex.A``) is the execution place of action ``A``; a token
  ``goal`` / ``goal(n)`` or ``fail`` / ``fail(n)`` makes a goal or fail place (reached with n tokens,
  default 1); ``ctx.NAME`` makes a context place (while marked, context NAME is visible to running
  actions); anything else (``init``, ``P1``, blank) is a plain place.
* transitions: ``A.start``, ``A.end``, ``A.interrupt``, ``A.fail``, ``A.resume`` call that function of
  action ``A``; a bare ``start``/``resume`` names the actions of its output execution places, a bare
  ``end``/``interrupt``/``fail`` those of its input execution places; one ``[guard]`` is the condition
  (see :mod:`knowbot.pnp.conditions`). An ``end`` without a guard waits for ``A.finished``, a ``fail``
  without a guard for ``A.failed`` (with several actions, for all of them). Other words (``T1``,
  ``fork``) are names without meaning.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from knowbot.errors import KnowbotError
from knowbot.pnp.conditions import Condition, atom, conjunction, parse_condition

if TYPE_CHECKING:  # pragma: no cover
    from knowbot.pnp.pnml import XmlElement

FUNCTIONS = {"start": "start", "resume": "resume", "res": "resume", "end": "end",
             "interrupt": "interrupt", "interr": "interrupt", "fail": "fail"}
_COUNTED = re.compile(r"^(goal|fail)(?:\((\d+)\))?$")


@dataclass
class Place:
    """A place. ``marking`` is the initial marking; ``position`` the editor's (x, y), if any."""
    id: str
    label: str = ""
    marking: int = 0
    position: tuple[float, float] | None = None
    xml: "XmlElement | None" = field(default=None, repr=False, compare=False)
    line: int | None = field(default=None, repr=False, compare=False)


@dataclass
class Transition:
    """A transition; its label carries the action functions and the guard."""
    id: str
    label: str = ""
    position: tuple[float, float] | None = None
    xml: "XmlElement | None" = field(default=None, repr=False, compare=False)
    line: int | None = field(default=None, repr=False, compare=False)


@dataclass
class Arc:
    """An arc from ``source`` to ``target`` (ids); an inhibitor arc goes from a place to a transition."""
    id: str
    source: str
    target: str
    weight: int = 1
    inhibitor: bool = False
    xml: "XmlElement | None" = field(default=None, repr=False, compare=False)
    line: int | None = field(default=None, repr=False, compare=False)


@dataclass
class Plan:
    """A Petri Net Plan as written in PNML (see :mod:`knowbot.pnp.pnml`) or built (see
    :class:`knowbot.pnp.builder.PlanBuilder`).

    Attributes:
        name: the plan's name (sub-plans are found by it); from a ``PLAN NAME:`` comment or the file name.
        places, transitions, arcs: the net, in document order (the order decides conflicts).
        title: the net's ``<name>``.
        comments: the texts of the net's ``<comment>`` elements.
        subplans: names of actions that must be sub-plans (an error when the library lacks one).
        path: the file it was read from, if any.
    """
    name: str
    places: list[Place] = field(default_factory=list)
    transitions: list[Transition] = field(default_factory=list)
    arcs: list[Arc] = field(default_factory=list)
    title: str = ""
    comments: list[str] = field(default_factory=list)
    subplans: list[str] = field(default_factory=list)
    path: str | None = None
    net_id: str = "n1"
    net_type: str = "PTNet"
    xml: "Any" = field(default=None, repr=False, compare=False)

    def structure(self) -> "Structure":
        """The plan checked and indexed: \\raises KnowbotError naming the element on a bad net."""
        return Structure(self)

    def place(self, key: str) -> Place:
        """The place with this id, or else the one place with this label. \\raises KnowbotError."""
        for p in self.places:
            if p.id == key:
                return p
        found = [p for p in self.places if p.label.strip() == key]
        if len(found) == 1:
            return found[0]
        raise KnowbotError(f"no place {key!r}" if not found else f"{len(found)} places are labelled {key!r}",
                           path=self.path, field=self.name)

    def summary(self) -> dict[str, Any]:
        """Counts of places, transitions, arcs, and the action names."""
        s = self.structure()
        return {"plan": self.name, "places": len(self.places), "transitions": len(self.transitions),
                "arcs": len(self.arcs), "actions": s.action_names(),
                "goal_places": [s.place_keys[p] for p, _ in s.goals],
                "fail_places": [s.place_keys[p] for p, _ in s.fails]}


# ---- labels -----------------------------------------------------------------------------------------
def split_label(label: str) -> list[str]:
    """Blank-separated tokens, brackets kept together: ``'a.end [and x y]'`` -> ``['a.end', '[and x y]']``."""
    toks: list[str] = []
    cur: list[str] = []
    depth = 0
    for c in label:
        if c in "([":
            depth += 1
        elif c in ")]":
            depth -= 1
        if c.isspace() and depth <= 0:
            if cur:
                toks.append("".join(cur))
                cur = []
            continue
        cur.append(c)
    if cur:
        toks.append("".join(cur))
    return toks


@dataclass(frozen=True)
class PlaceMeaning:
    """What a place label means: the action executed while marked, goal/fail tokens, context."""
    action: str | None = None
    goal: int | None = None
    fail: int | None = None
    context: str | None = None


def place_meaning(label: str) -> PlaceMeaning:
    """Reads a place label (see the module docstring)."""
    action = goal = fail = context = None
    for tok in split_label(label):
        m = _COUNTED.match(tok)
        if m:
            n = int(m.group(2)) if m.group(2) else 1
            if m.group(1) == "goal":
                goal = n
            else:
                fail = n
            continue
        if tok.startswith("ctx.") and len(tok) > 4:
            context = tok[4:]
            continue
        if tok.startswith("ex.") and len(tok) > 3 and "." not in tok[3:]:
            action = action or tok[3:]
            continue
        head, dot, fn = tok.rpartition(".")
        if dot and head and fn in ("ex", "exec"):
            action = action or head
    return PlaceMeaning(action, goal, fail, context)


@dataclass(frozen=True)
class LabelCalls:
    """A transition label read on its own: calls (action or None for a bare word, function) and guard text."""
    calls: tuple[tuple[str | None, str], ...]
    guard: str | None


def transition_calls(label: str) -> LabelCalls:
    """Reads a transition label. \\raises KnowbotError for two guards or ``A.unknownfunction``."""
    calls: list[tuple[str | None, str]] = []
    guard: str | None = None
    for tok in split_label(label):
        if tok in FUNCTIONS:
            calls.append((None, FUNCTIONS[tok]))
        elif tok.startswith("["):
            if guard is not None:
                raise KnowbotError(f"label {label!r} has more than one [guard]")
            if not tok.endswith("]"):
                raise KnowbotError(f"label {label!r}: the guard's '[' is not closed by ']'")
            guard = tok[1:-1]
        else:
            head, dot, fn = tok.rpartition(".")
            if not dot or not head:
                continue
            if fn not in FUNCTIONS:
                raise KnowbotError(f"label {label!r}: unknown action function {fn!r} in {tok!r} "
                                   f"(known: start, end, interrupt, fail, resume)")
            calls.append((head, FUNCTIONS[fn]))
    return LabelCalls(tuple(calls), guard)


@dataclass(frozen=True)
class TransitionMeaning:
    """What a transition does: the action functions it calls and the guard that must hold to fire it."""
    calls: tuple[tuple[str, str], ...]
    guard: Condition | None
    explicit_guard: bool


# ---- the indexed, checked plan ------------------------------------------------------------------------
class Structure:
    """A plan checked and indexed for execution, analysis and rendering.

    Attributes:
        place_index, transition_index: id -> index.
        arcs: (place, transition, weight, kind) with kind 0 input, 1 output, 2 inhibitor.
        inputs, outputs: per transition, (place, weight) lists; inhibitors likewise.
        places: PlaceMeaning per place; transitions: TransitionMeaning per transition.
        initial: the initial marking; goals, fails: (place, tokens needed).
        place_keys: a unique, readable name per place (its label, or label@id when blank or repeated).

    Raises:
        KnowbotError: duplicate ids, arcs between two places or two transitions or naming unknown
            nodes, weights below 1, negative markings, label errors, condition syntax errors; each
            message names the element, its label and its line when read from a file.
    """

    def __init__(self, plan: Plan) -> None:
        self.plan = plan
        path = plan.path

        def where(kind: str, node: Any) -> str:
            lab = getattr(node, "label", None)
            s = f"{kind} {node.id}"
            if lab and lab.strip():
                s += f" {lab.strip()!r}"
            if node.line:
                s += f" (line {node.line})"
            return s

        self.place_index: dict[str, int] = {}
        for i, p in enumerate(plan.places):
            if p.id in self.place_index:
                raise KnowbotError(f"duplicate place id {p.id!r}", path=path, field=where("place", p))
            if p.marking < 0:
                raise KnowbotError(f"negative initial marking {p.marking}", path=path, field=where("place", p))
            self.place_index[p.id] = i
        self.transition_index: dict[str, int] = {}
        for i, t in enumerate(plan.transitions):
            if t.id in self.transition_index or t.id in self.place_index:
                raise KnowbotError(f"duplicate id {t.id!r}", path=path, field=where("transition", t))
            self.transition_index[t.id] = i
        P, T = len(plan.places), len(plan.transitions)
        self.inputs: list[list[tuple[int, int]]] = [[] for _ in range(T)]
        self.outputs: list[list[tuple[int, int]]] = [[] for _ in range(T)]
        self.inhibitors: list[list[tuple[int, int]]] = [[] for _ in range(T)]
        self.arcs: list[tuple[int, int, int, int]] = []
        seen_arcs: set[str] = set()
        for a in plan.arcs:
            w = where("arc", a)
            if a.id in seen_arcs:
                raise KnowbotError(f"duplicate arc id {a.id!r}", path=path, field=w)
            seen_arcs.add(a.id)
            if a.weight < 1:
                raise KnowbotError(f"weight {a.weight} is below 1", path=path, field=w)
            for end in (a.source, a.target):
                if end not in self.place_index and end not in self.transition_index:
                    raise KnowbotError(f"{'source' if end == a.source else 'target'} {end!r} is no place or "
                                       f"transition of the net", path=path, field=w)
            if a.source in self.place_index and a.target in self.transition_index:
                p, t = self.place_index[a.source], self.transition_index[a.target]
                kind = 2 if a.inhibitor else 0
                (self.inhibitors if a.inhibitor else self.inputs)[t].append((p, a.weight))
            elif a.source in self.transition_index and a.target in self.place_index:
                if a.inhibitor:
                    raise KnowbotError("an inhibitor arc must go from a place to a transition", path=path, field=w)
                p, t = self.place_index[a.target], self.transition_index[a.source]
                kind = 1
                self.outputs[t].append((p, a.weight))
            else:
                both = "places" if a.source in self.place_index else "transitions"
                raise KnowbotError(f"connects two {both} ({a.source} -> {a.target})", path=path, field=w)
            self.arcs.append((p, t, a.weight, kind))
        self.initial = [p.marking for p in plan.places]
        self.places = [place_meaning(p.label) for p in plan.places]
        self.goals = [(i, m.goal) for i, m in enumerate(self.places) if m.goal is not None]
        self.fails = [(i, m.fail) for i, m in enumerate(self.places) if m.fail is not None]
        labels = [p.label.strip() for p in plan.places]
        counts: dict[str, int] = {}
        for lab in labels:
            counts[lab] = counts.get(lab, 0) + 1
        self.place_keys = [lab if lab and counts[lab] == 1 else f"{lab or '_'}@{p.id}"
                           for lab, p in zip(labels, plan.places)]
        self.transitions: list[TransitionMeaning] = []
        for i, t in enumerate(plan.transitions):
            w = where("transition", t)
            try:
                lc = transition_calls(t.label)
            except KnowbotError as e:
                raise KnowbotError(e.problem, path=path, field=w) from None
            calls: list[tuple[str, str]] = []
            for act, fn in lc.calls:
                if act is not None:
                    calls.append((act, fn))
                    continue
                side = self.outputs[i] if fn in ("start", "resume") else self.inputs[i]
                names = [self.places[p].action for p, _ in side if self.places[p].action]
                if not names:
                    raise KnowbotError(f"bare {fn!r} but no execution place among its "
                                       f"{'outputs' if fn in ('start', 'resume') else 'inputs'} names the action",
                                       path=path, field=w)
                calls.extend((n, fn) for n in names)
            guard = parse_condition(lc.guard, where=w, path=path) if lc.guard is not None else None
            explicit = guard is not None
            if guard is None:
                implicit = [atom(f"{a}.finished") for a, fn in calls if fn == "end"]
                implicit += [atom(f"{a}.failed") for a, fn in calls if fn == "fail"]
                if implicit:
                    guard = conjunction(implicit)
            self.transitions.append(TransitionMeaning(tuple(calls), guard, explicit))
        self.exec_places: dict[str, list[int]] = {}
        for i, m in enumerate(self.places):
            if m.action:
                self.exec_places.setdefault(m.action, []).append(i)

    def action_names(self) -> list[str]:
        """Names of the actions (execution places), in place order, once each."""
        return list(self.exec_places)

    def transition_key(self, t: int) -> str:
        """A readable name of transition t: its label, or its id when blank."""
        tr = self.plan.transitions[t]
        return tr.label.strip() or tr.id

    def net(self) -> Any:
        """The C++ net (knowbot._core.petri._Net)."""
        from knowbot._core import petri as core

        return core._Net(len(self.plan.places), len(self.plan.transitions), self.arcs)
