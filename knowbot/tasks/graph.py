"""Instruction Graphs (thesis §4.2.1; Meriçli et al.): vertices ⟨id, InstructionType, Action⟨f, P⟩⟩ and the
transitions between them.

The instruction types say how the output of a vertex's function chooses the next vertex:

- ``Do`` and ``DoUntil`` (actions): the output is ignored; one out-edge (``next``), or none at the end.
- ``Conditional``: a sensing function's boolean picks one of two out-edges, ``true`` and ``false``.
- ``Loop``: while the sensing function is true the ``body`` edge is taken (the body leads back to the
  Loop), then the ``exit`` edge.
- ``NoOp``: delimits the end of a loop body or of a conditional's branches; one ``next`` edge or none.
- ``Reference``: runs another task (its ``action`` is the task's name, its ``params`` the values of the
  other task's open parameters), then takes its ``next`` edge.

JSON form (``InstructionGraph.load`` / ``save``)::

    {"name": "place_block", "robot": "baxter", "initial": 1,
     "vertices": [{"id": 1, "type": "Do", "action": "open_gripper", "params": {"arm": "right"}},
                  {"id": 2, "type": "Conditional", "action": "detect_landmark", "params": {"landmark": 3}},
                  {"id": 3, "type": "NoOp"}],
     "edges": [{"from": 1, "to": 2}, {"from": 2, "to": 3, "kind": "true"}, [2, 3, "false"]]}

An edge is an object or a list ``[from, to]`` / ``[from, to, kind]``; ``kind`` defaults to ``next``; type
names are read case-insensitively (``do_until``, ``no-op`` too).
"""
from __future__ import annotations

import json
from collections import deque
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable, Iterator, Mapping, Protocol

from knowbot.errors import KnowbotError
from knowbot.tasks.catalogue import check_object

if TYPE_CHECKING:
    from knowbot.tasks.catalogue import Catalogue


class InstructionType(str, Enum):
    """How a vertex's function output selects the next vertex."""
    DO = "Do"
    DO_UNTIL = "DoUntil"
    CONDITIONAL = "Conditional"
    LOOP = "Loop"
    NOOP = "NoOp"
    REFERENCE = "Reference"

    @classmethod
    def parse(cls, text: Any) -> "InstructionType":
        key = str(text).replace("_", "").replace("-", "").replace(" ", "").lower()
        for t in cls:
            if t.value.lower() == key:
                return t
        raise KnowbotError(f"unknown instruction type {text!r} (one of {', '.join(t.value for t in cls)})")


#: The out-edge kinds each type has, in the order toTree visits them.
EDGE_KINDS: dict[InstructionType, tuple[str, ...]] = {
    InstructionType.DO: ("next",), InstructionType.DO_UNTIL: ("next",), InstructionType.NOOP: ("next",),
    InstructionType.REFERENCE: ("next",), InstructionType.CONDITIONAL: ("true", "false"),
    InstructionType.LOOP: ("body", "exit"),
}
KIND_RANK = {"next": 0, "true": 1, "false": 2, "body": 3, "exit": 4}
ACTIONS = (InstructionType.DO, InstructionType.DO_UNTIL)
SENSING = (InstructionType.CONDITIONAL, InstructionType.LOOP)


@dataclass(frozen=True)
class Vertex:
    """⟨id, InstructionType, Action⟨f, P⟩⟩: ``action`` is the function f (a primitive, or for a Reference
    the referenced task), ``params`` its parameters P by name."""
    id: int
    type: InstructionType
    action: str = ""
    params: Mapping[str, Any] = field(default_factory=dict)

    @property
    def label(self) -> str:
        """The tree label: InstructionType and function, without parameters (``Do:open_gripper``)."""
        return self.type.value if self.type is InstructionType.NOOP else f"{self.type.value}:{self.action}"

    def with_id(self, vid: int) -> "Vertex":
        return Vertex(vid, self.type, self.action, dict(self.params))

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"id": self.id, "type": self.type.value}
        if self.type is not InstructionType.NOOP:
            d["action"] = self.action
            if self.params:
                d["params"] = dict(self.params)
        return d


@dataclass(frozen=True)
class Edge:
    """A transition from ``src`` to ``dst``, taken on ``kind`` (next, true, false, body, exit)."""
    src: int
    dst: int
    kind: str = "next"


class ReferenceTarget(Protocol):
    """What a Reference may point at: a task (bindings must be empty) or a generalised task."""
    name: str

    def check_bindings(self, params: Mapping[str, Any], catalogue: "Catalogue | None") -> None: ...


@dataclass
class InstructionGraph:
    """A task: vertices, edges and the initial vertex.

    Example::

        ig = InstructionGraph("hello", [Vertex(1, InstructionType.DO, "display_message", {"text": "Hi"})], [], 1)
        ig.validate(Catalogue.load())
    """
    name: str
    vertices: list[Vertex]
    edges: list[Edge]
    initial: int
    robot: str = ""
    _by_id: dict[int, Vertex] = field(default_factory=dict, init=False, repr=False, compare=False)
    _out: dict[int, list[Edge]] = field(default_factory=dict, init=False, repr=False, compare=False)
    _in: dict[int, list[Edge]] = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self._index()

    def _index(self) -> None:
        self._by_id = {v.id: v for v in self.vertices}
        self._out = {v.id: [] for v in self.vertices}
        self._in = {v.id: [] for v in self.vertices}
        for e in self.edges:
            if e.src in self._out:
                self._out[e.src].append(e)
            if e.dst in self._in:
                self._in[e.dst].append(e)
        for lst in self._out.values():
            lst.sort(key=lambda e: (KIND_RANK.get(e.kind, 9), e.dst))

    # ---- access ------------------------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.vertices)

    def __iter__(self) -> Iterator[Vertex]:
        return iter(self.vertices)

    def vertex(self, vid: int) -> Vertex:
        """The vertex with id ``vid``. \\raises KnowbotError when there is none."""
        v = self._by_id.get(vid)
        if v is None:
            raise KnowbotError(f"task {self.name!r} has no vertex {vid}")
        return v

    def successors(self, vid: int) -> list[Edge]:
        """Out-edges of ``vid`` in toTree's visiting order (next; true, false; body, exit)."""
        return self._out.get(vid, [])

    def predecessors(self, vid: int) -> list[Edge]:
        return self._in.get(vid, [])

    def successor(self, vid: int, kind: str = "next") -> int | None:
        for e in self._out.get(vid, []):
            if e.kind == kind:
                return e.dst
        return None

    def references(self) -> set[str]:
        """Names of the tasks this one references."""
        return {v.action for v in self.vertices if v.type is InstructionType.REFERENCE}

    # ---- validation --------------------------------------------------------------------------------
    def validate(self, catalogue: "Catalogue | None" = None,
                 references: Mapping[str, ReferenceTarget] | None = None, *, path: str | None = None
                 ) -> "InstructionGraph":
        """Checks the graph; returns it.

        Raises KnowbotError (naming the vertex or edge) for: duplicate ids, a dangling edge, an edge kind
        its source type does not have, a Do/NoOp/Reference with two successors, a Conditional without its
        true and false successors, a Loop without its body or exit, a Loop body that never returns, a vertex
        not reachable from the initial one, and, with a catalogue, an unknown function, a sensing function
        in an action (or the reverse) and parameter values outside their type; with ``references``, a
        Reference to an unknown task or with bindings the task does not take.
        """
        seen: set[int] = set()
        for k, v in enumerate(self.vertices):
            fld = f"vertices[{k}] (id {v.id})"
            if v.id in seen:
                raise KnowbotError(f"vertex id {v.id} is used twice", path=path, field=fld)
            seen.add(v.id)
            if v.type is InstructionType.NOOP:
                if v.action or v.params:
                    raise KnowbotError("a NoOp has no action or parameters", path=path, field=fld)
                continue
            if not v.action:
                raise KnowbotError(f"a {v.type.value} vertex needs an action", path=path, field=fld)
            if v.type is InstructionType.REFERENCE:
                if references is not None:
                    target = references.get(v.action)
                    if target is None:
                        raise KnowbotError(f"references an unknown task {v.action!r}", path=path, field=fld)
                    try:
                        target.check_bindings(v.params, catalogue)
                    except KnowbotError as e:
                        raise KnowbotError(e.problem, path=path, field=fld) from None
                continue
            if catalogue is not None:
                try:
                    prim = catalogue.primitive(v.action)
                    want = "sensing" if v.type in SENSING else "action"
                    if prim.kind != want:
                        raise KnowbotError(f"{v.action} is a{'n' if prim.kind == 'action' else ''} {prim.kind} "
                                           f"primitive: a {v.type.value} needs a{'n' if want == 'action' else ''} "
                                           f"{want} one")
                    catalogue.check_params(v.action, v.params)
                except KnowbotError as e:
                    raise KnowbotError(e.problem, path=path, field=fld) from None
        if self.initial not in seen:
            raise KnowbotError(f"the initial vertex {self.initial} is not a vertex", path=path, field="initial")
        outs: dict[int, list[Edge]] = {vid: [] for vid in seen}
        for k, e in enumerate(self.edges):
            fld = f"edges[{k}] ({e.src} -> {e.dst})"
            for end in (e.src, e.dst):
                if end not in seen:
                    raise KnowbotError(f"dangling edge: there is no vertex {end}", path=path, field=fld)
            src = self._by_id[e.src]
            if e.kind not in EDGE_KINDS[src.type]:
                raise KnowbotError(f"a {src.type.value} has no {e.kind!r} edge (its kinds: "
                                   f"{', '.join(EDGE_KINDS[src.type])})", path=path, field=fld)
            if any(o.kind == e.kind for o in outs[e.src]):
                raise KnowbotError(f"vertex {e.src} has two {e.kind!r} edges", path=path, field=fld)
            outs[e.src].append(e)
        for v in self.vertices:
            kinds = {e.kind for e in outs[v.id]}
            fld = f"vertex {v.id}"
            if v.type is InstructionType.CONDITIONAL and kinds != {"true", "false"}:
                raise KnowbotError(f"a Conditional needs two successors (true and false), it has "
                                   f"{len(kinds)}" + (f" ({', '.join(sorted(kinds))})" if kinds else ""),
                                   path=path, field=fld)
            if v.type is InstructionType.LOOP:
                if "exit" not in kinds:
                    raise KnowbotError("a Loop needs an exit successor (the vertex after the loop)",
                                       path=path, field=fld)
                if "body" not in kinds:
                    raise KnowbotError("a Loop needs a body successor", path=path, field=fld)
                body = next(e.dst for e in outs[v.id] if e.kind == "body")
                if v.id not in self._reach(body, outs):
                    raise KnowbotError(f"the body of Loop {v.id} never returns to it", path=path, field=fld)
        unreachable = seen - self._reach(self.initial, outs)
        if unreachable:
            raise KnowbotError(f"vertices {sorted(unreachable)} cannot be reached from the initial vertex "
                               f"{self.initial}", path=path, field="edges")
        return self

    @staticmethod
    def _reach(start: int, outs: Mapping[int, list[Edge]]) -> set[int]:
        seen = {start}
        todo = deque([start])
        while todo:
            v = todo.popleft()
            for e in outs.get(v, []):
                if e.dst not in seen:
                    seen.add(e.dst)
                    todo.append(e.dst)
        return seen

    # ---- identity ----------------------------------------------------------------------------------
    def canonical(self) -> tuple:
        """The graph up to vertex ids: vertices in toTree's preorder (type, action, parameters) and the
        edges between preorder positions. Two graphs are the same task iff their canonical forms are equal."""
        from knowbot.tasks.trees import to_tree

        t = to_tree(self)
        pos = {vid: k for k, vid in enumerate(t.vertices)}
        verts = tuple((self.vertex(vid).type.value, self.vertex(vid).action,
                       tuple(sorted((k, _freeze(v)) for k, v in self.vertex(vid).params.items())))
                      for vid in t.vertices)
        edges = tuple(sorted((pos[e.src], pos[e.dst], e.kind) for e in self.edges))
        return verts, edges

    def renumbered(self, start: int = 1) -> "InstructionGraph":
        """A copy whose vertex ids are start, start + 1, ... in toTree's preorder."""
        from knowbot.tasks.trees import to_tree

        order = to_tree(self).vertices
        new = {vid: start + k for k, vid in enumerate(order)}
        return InstructionGraph(self.name, [self.vertex(v).with_id(new[v]) for v in order],
                                [Edge(new[e.src], new[e.dst], e.kind) for e in self.edges],
                                new[self.initial], self.robot)

    # ---- JSON --------------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"name": self.name}
        if self.robot:
            d["robot"] = self.robot
        d["initial"] = self.initial
        d["vertices"] = [v.to_dict() for v in self.vertices]
        d["edges"] = [[e.src, e.dst] if e.kind == "next" else [e.src, e.dst, e.kind] for e in self.edges]
        return d

    @classmethod
    def from_dict(cls, doc: Any, *, path: str | None = None, where: str = "") -> "InstructionGraph":
        """Reads the JSON form (not validated: call ``validate``). \\raises KnowbotError on a malformed entry."""
        pre = f"{where}." if where else ""
        check_object(doc, ("name", "robot", "initial", "vertices", "edges", "description"),
                     "a task (with 'vertices' and 'edges')", path=path, field=where or None)
        raw_v = doc.get("vertices")
        if not isinstance(raw_v, list) or not raw_v:
            raise KnowbotError("'vertices' is a non-empty list", path=path, field=f"{pre}vertices")
        vertices = []
        for k, rv in enumerate(raw_v):
            fld = f"{pre}vertices[{k}]"
            check_object(rv, ("id", "type", "action", "params"), "a vertex (with 'id' and 'type')", path=path,
                         field=fld)
            vid = rv.get("id")
            if not isinstance(vid, int) or isinstance(vid, bool):
                raise KnowbotError(f"a vertex id is an integer, not {vid!r}", path=path, field=fld)
            try:
                vt = InstructionType.parse(rv.get("type", ""))
            except KnowbotError as e:
                raise KnowbotError(e.problem, path=path, field=fld) from None
            action = rv.get("action", "")
            if not isinstance(action, str):
                raise KnowbotError("'action' is a name", path=path, field=fld)
            params = rv.get("params", {})
            if not isinstance(params, dict):
                raise KnowbotError("'params' is an object: parameter name -> value", path=path, field=fld)
            vertices.append(Vertex(vid, vt, action, dict(params)))
        edges = []
        for k, re_ in enumerate(doc.get("edges", []) or []):
            fld = f"{pre}edges[{k}]"
            if isinstance(re_, dict):
                check_object(re_, ("from", "to", "kind"), "an edge", path=path, field=fld)
                src, dst, kind = re_.get("from"), re_.get("to"), re_.get("kind", "next")
            elif isinstance(re_, list) and len(re_) in (2, 3):
                src, dst = re_[0], re_[1]
                kind = re_[2] if len(re_) == 3 else "next"
            else:
                raise KnowbotError("an edge is {from, to, kind} or [from, to] / [from, to, kind]",
                                   path=path, field=fld)
            if not all(isinstance(x, int) and not isinstance(x, bool) for x in (src, dst)):
                raise KnowbotError("an edge's ends are vertex ids (integers)", path=path, field=fld)
            if kind not in KIND_RANK:
                raise KnowbotError(f"unknown edge kind {kind!r} (one of {', '.join(KIND_RANK)})", path=path,
                                   field=fld)
            edges.append(Edge(src, dst, kind))
        initial = doc.get("initial", vertices[0].id)
        if not isinstance(initial, int) or isinstance(initial, bool):
            raise KnowbotError("'initial' is a vertex id", path=path, field=f"{pre}initial")
        name = doc.get("name", Path(path).stem if path else "task")
        if not isinstance(name, str) or not name:
            raise KnowbotError("'name' is a non-empty string", path=path, field=f"{pre}name")
        return cls(name, vertices, edges, initial, str(doc.get("robot", "")))

    @classmethod
    def load(cls, path: str | Path, catalogue: "Catalogue | None" = None) -> "InstructionGraph":
        """Reads and validates a task file. \\raises KnowbotError naming the file and the entry."""
        p = Path(path)
        try:
            doc = json.loads(p.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as e:
            raise KnowbotError(f"cannot read the task ({e})", path=str(p)) from None
        return cls.from_dict(doc, path=str(p)).validate(catalogue, path=str(p))

    def save(self, path: str | Path) -> Path:
        p = Path(path)
        p.write_text(json.dumps(self.to_dict(), indent=1) + "\n", encoding="utf-8")
        return p

    def check_bindings(self, params: Mapping[str, Any], catalogue: "Catalogue | None") -> None:
        """A task has no open parameters: a Reference to it binds none."""
        if params:
            raise KnowbotError(f"task {self.name!r} has no open parameters, the reference binds "
                               f"{', '.join(map(str, params))}")


def _freeze(v: Any) -> Any:
    if isinstance(v, float) and v.is_integer():
        return int(v)
    if isinstance(v, list):
        return tuple(_freeze(x) for x in v)
    return v


def check_reference_cycles(tasks: Mapping[str, Any]) -> None:
    """Raises KnowbotError when References form a cycle (a task that, through References, runs itself).
    ``tasks`` maps names to objects with ``references() -> set[str]``; unknown names are ignored here."""
    state: dict[str, int] = {}  # 1 on the path, 2 done
    path: list[str] = []

    def visit(name: str) -> None:
        state[name] = 1
        path.append(name)
        for ref in sorted(tasks[name].references()):
            if ref not in tasks:
                continue
            if state.get(ref) == 1:
                cycle = path[path.index(ref):] + [ref]
                raise KnowbotError("References form a cycle: " + " -> ".join(cycle), field=name)
            if ref not in state:
                visit(ref)
        path.pop()
        state[name] = 2

    for n in sorted(tasks):
        if n not in state:
            visit(n)


def load_tasks(path: str | Path, catalogue: "Catalogue | None" = None,
               extra: Mapping[str, ReferenceTarget] | None = None) -> list[InstructionGraph]:
    """Reads a JSON file holding one task or ``{"tasks": [...]}``; validates each task, their References
    (to each other and to ``extra``) and that they form no cycle. \\raises KnowbotError naming the task and
    the entry."""
    p = Path(path)
    try:
        doc = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError, UnicodeDecodeError) as e:
        raise KnowbotError(f"cannot read the tasks ({e})", path=str(p)) from None
    many = isinstance(doc, dict) and "tasks" in doc
    raw = doc["tasks"] if many else [doc]
    if not isinstance(raw, list):
        raise KnowbotError("'tasks' is a list", path=str(p), field="tasks")
    tasks = [InstructionGraph.from_dict(d, path=str(p), where=f"tasks[{k}]" if many else "")
             for k, d in enumerate(raw)]
    return validate_tasks(tasks, catalogue, extra, path=str(p))


def validate_tasks(tasks: Iterable[InstructionGraph], catalogue: "Catalogue | None" = None,
                   extra: Mapping[str, ReferenceTarget] | None = None, *, path: str | None = None
                   ) -> list[InstructionGraph]:
    """Validates tasks that may reference each other and ``extra`` targets (e.g. a library's tasks and
    generalised tasks, taken as valid and free of References): unique names, each graph, no reference
    cycles among the tasks. Returns the tasks."""
    tasks = list(tasks)
    own: dict[str, InstructionGraph] = {}
    for t in tasks:
        if t.name in own or (extra is not None and t.name in extra):
            raise KnowbotError(f"two tasks are called {t.name!r}", path=path)
        own[t.name] = t
    lookup = _Lookup(own, extra)
    for t in tasks:
        try:
            t.validate(catalogue, lookup)
        except KnowbotError as e:
            raise KnowbotError(e.problem, path=path, field=f"task {t.name}" + (f": {e.field}" if e.field else "")
                               ) from None
    check_reference_cycles(own)
    return tasks


class _Lookup(Mapping):
    """Names in ``own`` first, then in ``extra``, without copying ``extra``."""

    def __init__(self, own: Mapping[str, Any], extra: Mapping[str, Any] | None) -> None:
        self._own, self._extra = own, extra or {}

    def __getitem__(self, name: str) -> Any:
        return self._own[name] if name in self._own else self._extra[name]

    def __contains__(self, name: object) -> bool:
        return name in self._own or name in self._extra

    def __iter__(self):
        yield from self._own
        yield from (n for n in self._extra if n not in self._own)

    def __len__(self) -> int:
        return sum(1 for _ in self)
