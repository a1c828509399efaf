"""Building an Instruction Graph step by step, the way a user teaches it.

``TaskBuilder`` keeps a partial task and a cursor (the vertex and edge kind the next step attaches to).
``step`` adds an action; ``begin_if`` / ``else_`` / ``end`` a Conditional whose branches join at a NoOp;
``begin_while`` / ``end`` a Loop whose body ends in a NoOp leading back to it (the step after the loop
takes its exit edge). The vertices are created in the preorder of the task's tree (``to_tree``), which
is what autocompletion matches against. ``replace`` swaps the last steps for one Reference vertex.

Example::

    b = TaskBuilder("greet")
    b.step("display_message", {"text": "Hello"})
    b.begin_if("detect_landmark", {"landmark": 1})
    b.step("point", {"arm": "right", "landmark": 1})
    b.else_()
    b.step("display_message", {"text": "I cannot see it"})
    b.end()
    ig = b.finish()
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

from knowbot.errors import KnowbotError
from knowbot.tasks.graph import Edge, InstructionGraph, InstructionType, Vertex

Slot = tuple[int, str]  # (vertex id, edge kind) a new vertex attaches to


@dataclass
class _Frame:
    kind: str  # "if" or "while"
    opener: int
    other: Slot | None = None  # for an if after else_: where the then-branch ended
    in_else: bool = False


@dataclass
class TaskBuilder:
    """A partial task under construction (see the module's docstring).

    Attributes:
        name, robot: of the task being built.
        order: vertex ids in the order they were added (the tree's preorder).
        attach: per vertex, the slot it hangs from in the tree (None for the first).
    """
    name: str = "task"
    robot: str = ""
    vertices: dict[int, Vertex] = field(default_factory=dict)
    edges: list[Edge] = field(default_factory=list)
    order: list[int] = field(default_factory=list)
    attach: dict[int, Slot | None] = field(default_factory=dict)
    cursor: Slot | None = None
    frames: list[_Frame] = field(default_factory=list)
    _ids: Any = field(default_factory=lambda: itertools.count(1), repr=False)

    # ---- adding ----------------------------------------------------------------------------------
    def add(self, vtype: InstructionType, action: str = "", params: Mapping[str, Any] | None = None) -> int:
        """Adds a vertex at the cursor; returns its id. The cursor moves to its ``next`` slot (a
        Conditional's ``true``, a Loop's ``body`` slot for those)."""
        if self.order and self.cursor is None:
            raise KnowbotError("the task has ended: nothing can follow its last step")
        vid = next(self._ids)
        self.vertices[vid] = Vertex(vid, vtype, action, dict(params or {}))
        self.order.append(vid)
        self.attach[vid] = self.cursor
        if self.cursor is not None:
            self.edges.append(Edge(self.cursor[0], vid, self.cursor[1]))
        if vtype is InstructionType.CONDITIONAL:
            self.frames.append(_Frame("if", vid))
            self.cursor = (vid, "true")
        elif vtype is InstructionType.LOOP:
            self.frames.append(_Frame("while", vid))
            self.cursor = (vid, "body")
        else:
            self.cursor = (vid, "next")
        return vid

    def step(self, action: str, params: Mapping[str, Any] | None = None, *, until: bool = False) -> int:
        """An action (``Do``, or ``DoUntil`` with ``until``)."""
        return self.add(InstructionType.DO_UNTIL if until else InstructionType.DO, action, params)

    def reference(self, name: str, bindings: Mapping[str, Any] | None = None) -> int:
        return self.add(InstructionType.REFERENCE, name, bindings)

    def begin_if(self, action: str, params: Mapping[str, Any] | None = None) -> int:
        """A Conditional on a sensing primitive; the next steps form its true branch."""
        return self.add(InstructionType.CONDITIONAL, action, params)

    def begin_while(self, action: str, params: Mapping[str, Any] | None = None) -> int:
        """A Loop on a sensing primitive; the next steps form its body."""
        return self.add(InstructionType.LOOP, action, params)

    def else_(self) -> None:
        """Switches the innermost open Conditional to its false branch."""
        f = self.frames[-1] if self.frames else None
        if f is None or f.kind != "if" or f.in_else:
            raise KnowbotError("'else' needs an open 'if' that has no 'else' yet")
        f.other = self.cursor
        f.in_else = True
        self.cursor = (f.opener, "false")

    def end(self) -> int:
        """Closes the innermost Conditional or Loop with a NoOp; returns the NoOp's id."""
        if not self.frames:
            raise KnowbotError("'end' needs an open 'if' or 'while'")
        f = self.frames[-1]
        if f.kind == "if":
            then_end = f.other if f.in_else else self.cursor
            if not f.in_else:
                self.cursor = (f.opener, "false")
            self.frames.pop()
            j = self.add(InstructionType.NOOP)
            if then_end is not None:
                self.edges.append(Edge(then_end[0], j, then_end[1]))
            return j
        self.frames.pop()
        n = self.add(InstructionType.NOOP)
        self.edges.append(Edge(n, f.opener, "next"))
        self.cursor = (f.opener, "exit")
        return n

    # ---- replacing ---------------------------------------------------------------------------------
    def can_replace(self, vids: Sequence[int]) -> bool:
        """The last ``len(vids)`` vertices, in order, form a fragment entered only through the first one."""
        k = len(vids)
        if k == 0 or list(vids) != self.order[-k:]:
            return False
        inside = set(vids)
        return all(e.src in inside for e in self.edges if e.dst in inside and e.dst != vids[0])

    def replace(self, vids: Sequence[int], name: str, bindings: Mapping[str, Any] | None = None) -> int:
        """Replaces the last vertices ``vids`` by one Reference to ``name``; open structures they began are
        closed by it. Returns the Reference's id. \\raises KnowbotError when they are not such a fragment."""
        if not self.can_replace(vids):
            raise KnowbotError("only the last steps, entered through their first one, can become a Reference")
        inside = set(vids)
        first = vids[0]
        first_attach = self.attach[first]
        rid = next(self._ids)
        ref = Vertex(rid, InstructionType.REFERENCE, name, dict(bindings or {}))
        self.edges = [Edge(e.src, rid if e.dst == first else e.dst, e.kind) for e in self.edges
                      if e.src not in inside and (e.dst not in inside or e.dst == first)]
        for v in vids:
            del self.vertices[v]
            del self.attach[v]
        self.order = self.order[:-len(vids)] + [rid]
        self.vertices[rid] = ref
        self.attach[rid] = first_attach
        self.frames = [f for f in self.frames if f.opener not in inside]
        for f in self.frames:
            if f.other is not None and f.other[0] in inside:
                f.other = (rid, "next")
        self.cursor = (rid, "next")
        return rid

    def finish(self) -> InstructionGraph:
        """Closes open structures, gives a Loop that ends the task an empty exit, returns the graph."""
        if not self.order:
            raise KnowbotError("the task has no steps")
        while self.frames:
            self.end()
        if self.cursor is not None and self.cursor[1] == "exit":
            self.add(InstructionType.NOOP)
        return InstructionGraph(self.name, [self.vertices[v] for v in self.order], list(self.edges),
                                self.order[0], self.robot)

    def graph(self) -> InstructionGraph:
        """The partial task as it is (structures may be open; not validated)."""
        return InstructionGraph(self.name, [self.vertices[v] for v in self.order], list(self.edges),
                                self.order[0] if self.order else 0, self.robot)

    def last(self) -> tuple[Vertex, Slot | None]:
        """The vertex added last and the slot it hangs from."""
        vid = self.order[-1]
        return self.vertices[vid], self.attach[vid]


@dataclass(frozen=True)
class Command:
    """One teaching command: ``do``, ``until``, ``ref``, ``if``, ``while`` (with an action and its
    parameters), ``else``, ``end`` and ``noop``. All but ``else`` add a vertex."""
    op: str
    action: str = ""
    params: Mapping[str, Any] = field(default_factory=dict)

    @property
    def adds_vertex(self) -> bool:
        return self.op != "else"

    def apply(self, b: TaskBuilder) -> int | None:
        """Performs the command on a builder; returns the vertex it added (None for ``else``)."""
        if self.op == "do":
            return b.step(self.action, self.params)
        if self.op == "until":
            return b.step(self.action, self.params, until=True)
        if self.op == "ref":
            return b.reference(self.action, self.params)
        if self.op == "if":
            return b.begin_if(self.action, self.params)
        if self.op == "while":
            return b.begin_while(self.action, self.params)
        if self.op == "else":
            b.else_()
            return None
        if self.op == "end":
            return b.end()
        if self.op == "noop":
            return b.add(InstructionType.NOOP)
        raise KnowbotError(f"unknown teaching command {self.op!r}")


def teaching_script(ig: InstructionGraph) -> list[Command]:
    """The commands that teach ``ig`` with a TaskBuilder (in its tree's preorder).
    \\raises KnowbotError when the graph is not structured as a builder makes it (branches that join at a
    NoOp, loop bodies that end in a NoOp leading back to the Loop)."""
    out: list[Command] = []
    ops = {InstructionType.DO: "do", InstructionType.DO_UNTIL: "until", InstructionType.REFERENCE: "ref"}

    def forward(start: int, loop_heads: set[int]) -> list[int]:
        seen, todo, order = set(), [start], []
        while todo:
            v = todo.pop()
            if v in seen or v in loop_heads:
                continue
            seen.add(v)
            order.append(v)
            todo.extend(e.dst for e in reversed(ig.successors(v)))
        return order

    def walk(v: int | None, stop: int | None, loops: set[int]) -> None:
        while v is not None and v != stop:
            vert = ig.vertex(v)
            if vert.type in ops:
                out.append(Command(ops[vert.type], vert.action, dict(vert.params)))
                v = ig.successor(v)
            elif vert.type is InstructionType.CONDITIONAL:
                out.append(Command("if", vert.action, dict(vert.params)))
                t, f = ig.successor(v, "true"), ig.successor(v, "false")
                reach_f = set(forward(f, loops | {v}))
                join = next((u for u in forward(t, loops | {v}) if u in reach_f), None)
                if join is None or ig.vertex(join).type is not InstructionType.NOOP:
                    raise KnowbotError(f"Conditional {v}: its branches do not join at a NoOp")
                walk(t, join, loops)
                if f != join:
                    out.append(Command("else"))
                    walk(f, join, loops)
                out.append(Command("end"))
                v = ig.successor(join)
            elif vert.type is InstructionType.LOOP:
                out.append(Command("while", vert.action, dict(vert.params)))
                walk(ig.successor(v, "body"), v, loops | {v})
                v = ig.successor(v, "exit")
            else:  # NoOp
                if v == stop:
                    return
                nxt = ig.successor(v)
                if nxt is not None and nxt in loops:
                    out.append(Command("end"))
                    if nxt != stop:
                        raise KnowbotError(f"NoOp {v} returns to an outer loop")
                    return
                out.append(Command("noop"))
                v = nxt

    walk(ig.initial, None, set())
    return out
