"""Generalised Instruction Graphs and the task library (thesis §4.2.2, Algorithm 1, GeneralizeTasks).

A GIG is a task fragment whose parameters are either grounded (one value) or open, with a distribution
over the values seen. ``TaskLibrary`` keeps the taught tasks and their GIGs: every task added updates it
(incremental GeneralizeTasks, the library unioned with the previous one):

1. each task becomes a tree (``to_tree``) and the forest is mined for ordered *induced* subtrees contained
   in at least ``support`` tasks (induced, so that a pattern is a connected fragment that can be copied);
2. patterns that are not executable are dropped: a fragment is executable when it is entered only through
   its root and leaves to a single vertex (or the task's end), so no conditional or loop in it is
   incomplete and one Reference vertex can stand for it;
3. patterns shorter than ``min_length`` vertices are dropped; every full task is (re)added as a pattern;
   with ``closed`` (the default) a mined pattern is kept only when it is *closed*: no larger GIG of the
   library contains it in the same tasks (it would be proposed in its place wherever it was seen, so the
   smaller one only adds wrong proposals and memory; the thesis suggests filtering such subtrees);
4. each pattern's GIG copies the fragment from the first task containing it (the vertices and edges of
   the uGIG); its occurrences of the same shape give each parameter's values: a parameter is grounded
   when one value makes at least ``ground_threshold`` of at least ``min_observations`` observations,
   otherwise it stays open with the empirical distribution of its values.

Example::

    lib = TaskLibrary(Catalogue.load(), support=2, min_length=2)
    for task in load_task_set("s_d"):           # from knowbot.tasks
        lib.add(task)
    print(len(lib), lib.gigs_[0].name, [p.key for p in lib.gigs_[0].open_params])
"""
from __future__ import annotations

import itertools
import json
import random
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

from knowbot.errors import KnowbotError
from knowbot.tasks.catalogue import Catalogue
from knowbot.tasks.graph import EDGE_KINDS, Edge, InstructionGraph, InstructionType, Vertex, validate_tasks
from knowbot.tasks.trees import Forest, LabelIndex, TaskTree, induced_occurrences, mine, to_tree

END = -1  # the exit target "end of the task"


@dataclass(frozen=True)
class ParamDistribution:
    """An empirical distribution over the values a parameter took."""
    values: tuple[Any, ...]
    probs: tuple[float, ...]

    @classmethod
    def from_counts(cls, counts: Counter) -> "ParamDistribution":
        """From value counts: the values most frequent first (ties in the order they were first seen)."""
        items = counts.most_common()
        total = sum(c for _, c in items)
        return cls(tuple(v for v, _ in items), tuple(c / total for _, c in items))

    def sample(self, rng: random.Random) -> Any:
        return rng.choices(self.values, weights=self.probs)[0]

    def mode(self) -> Any:
        return self.values[0]

    def to_dict(self) -> list[list[Any]]:
        return [[v, round(p, 6)] for v, p in zip(self.values, self.probs)]


@dataclass(frozen=True, eq=False)
class GeneralParam:
    """One parameter of a GIG vertex: grounded to ``value``, or open with ``distribution`` (the values
    seen, from ``counts``: (value, how often) pairs)."""
    vertex: int
    name: str
    type: str
    grounded: bool
    value: Any
    counts: tuple[tuple[Any, int], ...]

    @property
    def key(self) -> str:
        """How a Reference binds it: ``"<vertex>.<parameter>"``."""
        return f"{self.vertex}.{self.name}"

    @property
    def distribution(self) -> ParamDistribution:
        return ParamDistribution.from_counts(Counter(dict(self.counts)))


@dataclass(eq=False)
class GIG:
    """A Generalised Instruction Graph: ⟨id, InstructionType, GeneralAction⟨f, P, Φ⟩⟩ vertices.

    Attributes:
        name: ``GIG_<n>`` in order of creation (stable while the library grows).
        pattern: the tree pattern's code with labels (its identity in the library).
        graph: the fragment, vertex ids 1..size in preorder; open parameters are left out of the
            vertices' params (``instantiate`` fills them).
        exits: the out-edges (vertex, kind) that leave the fragment: after a Reference to this GIG, they
            lead to the Reference's successor.
        params: every parameter of every vertex, grounded or open.
        order: per vertex in preorder: (vertex id, label, parent's preorder position or -1, edge kind).
        support: number of tasks containing the fragment; occurrences: those used for the parameters.
        tasks: names of the tasks it was found in; full: it is a whole task.
    """
    name: str
    pattern: str
    graph: InstructionGraph
    exits: tuple[tuple[int, str], ...]
    params: tuple[GeneralParam, ...]
    order: tuple[tuple[int, str, int, str], ...]
    support: int
    occurrences: int
    tasks: tuple[str, ...]
    full: bool = False
    _by_key: dict[str, GeneralParam] = field(default_factory=dict, init=False, repr=False, compare=False)
    size: int = field(default=0, init=False, compare=False)

    def __post_init__(self) -> None:
        self._by_key = {p.key: p for p in self.params}
        self.size = len(self.graph.vertices)

    @property
    def open_params(self) -> list[GeneralParam]:
        return [p for p in self.params if not p.grounded]

    def grounded_value(self, vertex: int, name: str) -> tuple[bool, Any]:
        p = self._by_key.get(f"{vertex}.{name}")
        return (True, p.value) if p is not None and p.grounded else (False, None)

    def references(self) -> set[str]:
        return set()

    def suggest(self, rng: random.Random) -> dict[str, Any]:
        """Initial values for the open parameters, sampled from their distributions."""
        return {p.key: p.distribution.sample(rng) for p in self.open_params}

    def check_bindings(self, params: Mapping[str, Any], catalogue: Catalogue | None) -> None:
        """A Reference binds exactly the open parameters, each to a value of its type."""
        want = {p.key: p for p in self.open_params}
        missing = sorted(set(want) - set(params))
        if missing:
            raise KnowbotError(f"the reference to {self.name} does not bind {', '.join(missing)}")
        extra = sorted(set(params) - set(want))
        if extra:
            raise KnowbotError(f"{self.name} has no open parameter {', '.join(extra)} (open: "
                               f"{', '.join(sorted(want)) or 'none'})")
        if catalogue is not None:
            for k, v in params.items():
                t = catalogue.types.get(want[k].type)
                prob = t.problem(v) if t is not None else None
                if prob:
                    raise KnowbotError(f"{self.name}: {k}: {prob}")

    def instantiate(self, bindings: Mapping[str, Any] | None = None, catalogue: Catalogue | None = None,
                    name: str | None = None) -> InstructionGraph:
        """An IG of this GIG with its open parameters bound. \\raises KnowbotError on missing or bad values."""
        bindings = dict(bindings or {})
        self.check_bindings(bindings, catalogue)
        verts = []
        for v in self.graph.vertices:
            params = dict(v.params)
            for p in self.params:
                if p.vertex == v.id and not p.grounded:
                    params[p.name] = bindings[p.key]
            verts.append(Vertex(v.id, v.type, v.action, params))
        return InstructionGraph(name or self.name, verts, list(self.graph.edges), self.graph.initial,
                                self.graph.robot)

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "pattern": self.pattern, "size": self.size, "support": self.support,
                "occurrences": self.occurrences, "full": self.full, "tasks": list(self.tasks),
                "graph": self.graph.to_dict(), "exits": [list(e) for e in self.exits],
                "params": [{"key": p.key, "type": p.type, "grounded": p.grounded,
                            **({"value": p.value} if p.grounded else {}),
                            "distribution": p.distribution.to_dict()} for p in self.params]}


# ---- fragments of tasks -----------------------------------------------------------------------------------
def task_exits(ig: InstructionGraph, vid: int) -> list[str]:
    """The out-slots of a vertex that end the task (a next-type vertex without a successor)."""
    v = ig.vertex(vid)
    if EDGE_KINDS[v.type] == ("next",) and not ig.successors(vid):
        return ["next"]
    return []


class _TaskInfo:
    """A task as the library uses it: its tree and, per vertex, predecessors, successors and end slots."""

    def __init__(self, ig: InstructionGraph) -> None:
        self.ig = ig
        self.tree = to_tree(ig)
        self.preds = {v.id: tuple(e.src for e in ig.predecessors(v.id)) for v in ig.vertices}
        self.succs = {v.id: tuple((e.dst, e.kind) for e in ig.successors(v.id)) for v in ig.vertices}
        self.ends = {v.id: tuple(task_exits(ig, v.id)) for v in ig.vertices}
        self.refs = {v.id for v in ig.vertices if v.type is InstructionType.REFERENCE}
        self.params = {v.id: tuple((n, _hashable(x)) for n, x in v.params.items()) for v in ig.vertices}


@dataclass(frozen=True)
class Fragment:
    """An occurrence of a pattern in a task: its vertices in pattern preorder, and how it connects.

    ``shape`` is the internal edges and the exits in preorder positions: occurrences of one shape are
    copies of the same graph. ``executable``: entered only through its first vertex and left towards a
    single target (one vertex, or the task's end), without References."""
    task: int
    vertices: tuple[int, ...]
    executable: bool
    shape: tuple
    exits: tuple[tuple[int, str], ...]  # (preorder position, kind)


def _fragment(info: _TaskInfo, task: int, vertices: Sequence[int]) -> Fragment:
    pos = {v: k for k, v in enumerate(vertices)}
    executable = not (info.refs and any(v in info.refs for v in vertices))
    internal = []
    exits = []
    targets: set[int] = set()
    preds = info.preds
    for k, v in enumerate(vertices):
        if k and executable:
            for u in preds[v]:
                if u not in pos:
                    executable = False  # entered from outside other than at the root
                    break
        for dst, kind in info.succs[v]:
            j = pos.get(dst)
            if j is None:
                exits.append((k, kind))
                targets.add(dst)
            else:
                internal.append((k, j, kind))
        for kind in info.ends[v]:
            exits.append((k, kind))
            targets.add(END)
    exits.sort()
    return Fragment(task, tuple(vertices), executable and len(targets) <= 1, (tuple(sorted(internal)), tuple(exits)),
                    tuple(exits))


def fragment(ig: InstructionGraph, vertices: Sequence[int]) -> Fragment:
    """Describes the fragment ``vertices`` (in pattern preorder) of ``ig``."""
    return _fragment(_TaskInfo(ig), 0, vertices)


def copy_fragment(ig: InstructionGraph, frag: Fragment, name: str) -> InstructionGraph:
    """The uGIG's graph: the fragment's vertices renumbered 1..n in pattern preorder, its internal edges."""
    new = {v: k + 1 for k, v in enumerate(frag.vertices)}
    verts = [ig.vertex(v).with_id(new[v]) for v in frag.vertices]
    edges = [Edge(new[e.src], new[e.dst], e.kind) for v in frag.vertices for e in ig.successors(v) if e.dst in new]
    return InstructionGraph(name, verts, edges, 1, ig.robot)


@dataclass
class _PatternState:
    """What the library knows of one tree pattern: its executable occurrences by shape, and per shape
    the values each parameter took."""
    key: str
    tree: TaskTree
    full: bool = False
    frags: dict[tuple, list[Fragment]] = field(default_factory=dict)
    counts: dict[tuple, dict[tuple[int, str], Counter]] = field(default_factory=dict)
    tasks: set[int] = field(default_factory=set)
    graphs: dict[tuple, Any] = field(default_factory=dict)  # shape -> (uGIG graph, order); skeletons
    gig: "GIG | None" = None   # the materialised GIG (valid while not dirty)
    name: str | None = None    # GIG_<n> once the pattern has an executable occurrence
    order: tuple = ()          # the GIG's preorder (what the autocompleter's trie holds)
    size: int = 0
    rev: int = 0               # changes when order changes
    dirty: bool = True


# ---- the library ----------------------------------------------------------------------------------------
class TaskLibrary:
    """The taught tasks and their generalisations (GIGs), updated incrementally.

    Args:
        catalogue: the robot's primitives (tasks are validated against it; parameter types come from it).
        support: σ, the number of tasks a fragment must occur in (>= 1; the thesis uses 2).
        min_length: L, the fewest vertices a mined fragment may have (full tasks are kept whatever their size).
        ground_threshold: a parameter is grounded when one value makes at least this share of its
            observations (0 < threshold <= 1) ...
        min_observations: ... and there are at least this many observations (a single task grounds nothing;
            two do, as in the thesis's Fig. 4.9).
        closed: keep only closed mined patterns (see the module's docstring); full tasks are always kept.
        max_patterns: a bound on the mined patterns (a library whose mining exceeds it raises KnowbotError).

    Learned state (scikit-learn style): ``tasks_`` (the tasks as added, References expanded),
    ``gigs_`` (in order of creation).
    """

    def __init__(self, catalogue: Catalogue | None = None, *, support: int = 2, min_length: int = 2,
                 ground_threshold: float = 0.8, min_observations: int = 2, closed: bool = True,
                 max_patterns: int = 200_000) -> None:
        if support < 1:
            raise KnowbotError(f"the support σ is >= 1, not {support}")
        if min_length < 1:
            raise KnowbotError(f"the minimum length L is >= 1, not {min_length}")
        if not 0 < ground_threshold <= 1:
            raise KnowbotError(f"the grounding threshold is in (0, 1], not {ground_threshold}")
        self.catalogue = catalogue
        self.support = support
        self.min_length = min_length
        self.ground_threshold = ground_threshold
        self.min_observations = min_observations
        self.closed = closed
        self.max_patterns = max_patterns
        self._reset()

    def _reset(self) -> None:
        self.tasks_: list[InstructionGraph] = []
        self._named: list[_PatternState] = []  # states with a GIG, in order of creation
        self._info: list[_TaskInfo] = []
        self._labels = LabelIndex()
        self._forest = Forest.from_codes([])
        self._states: dict[str, _PatternState] = {}
        self._by_name: dict[str, _PatternState] = {}
        self._counter = itertools.count(1)
        self._ptypes: dict[tuple[str, str], str] = {}
        self.version = 0
        self._shown: tuple[int, list[_PatternState]] = (-1, [])

    # ---- access ----------------------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self._visible())

    @property
    def gigs_(self) -> list[GIG]:
        """The GIGs in order of creation (with ``closed``, the closed ones)."""
        return [self._materialize(st) for st in self._visible()]

    def pattern_count(self) -> int:
        """The GIGs before the closed filter: every executable frequent pattern and full task."""
        return len(self._named)

    def _visible(self) -> list[_PatternState]:
        """The library's GIGs: all named patterns, or with ``closed`` those that no larger one contains in
        the same tasks (computed once per version from the occurrences: P is inside Q when an occurrence
        of P in one of their tasks is a subset of an occurrence of Q there)."""
        return self._closed_states() if self.closed else self._named

    def _closed_states(self) -> list[_PatternState]:
        if self._shown[0] == self.version:
            return self._shown[1]
        groups: dict[frozenset, list[_PatternState]] = {}
        for st in self._named:
            groups.setdefault(frozenset(st.tasks), []).append(st)
        hidden: set[int] = set()
        for group in groups.values():
            if len(group) < 2:
                continue
            t = min(group[0].tasks)
            occ = {id(st): [frozenset(f.vertices) for fr in st.frags.values() for f in fr if f.task == t]
                   for st in group}
            for st in group:
                if st.full:
                    continue
                n = len(st.tree)
                mine = occ[id(st)]
                for q in group:
                    if len(q.tree) > n and any(a <= b for a in mine for b in occ[id(q)]):
                        hidden.add(id(st))
                        break
        shown = [st for st in self._named if id(st) not in hidden]
        self._shown = (self.version, shown)
        return shown

    def gig(self, name: str) -> GIG:
        """The GIG called ``name``. \raises KnowbotError when there is none."""
        st = self._by_name.get(name)
        if st is None:
            raise KnowbotError(f"the library has no GIG {name!r}")
        return self._materialize(st)

    def index_entries(self) -> list[_PatternState]:
        """For the autocompleter: every GIG's name, preorder (``order``), ``size`` and revision ``rev``
        without building the GIGs (``gig(name)`` builds one)."""
        return self._visible()

    def task(self, name: str) -> InstructionGraph:
        for t in self.tasks_:
            if t.name == name:
                return t
        raise KnowbotError(f"the library has no task {name!r}")

    def targets(self) -> Mapping[str, Any]:
        """Every name a Reference may use: the GIGs and the tasks (GIGs are built when looked up)."""
        return _Targets(self)

    # ---- learning --------------------------------------------------------------------------------
    def fit(self, tasks: Iterable[InstructionGraph]) -> "TaskLibrary":
        """GeneralizeTasks over ``tasks`` from an empty library (one mining of the whole forest); returns self.
        \raises KnowbotError when a task is invalid."""
        self._reset()
        for t in tasks:
            self._append(t)
        self._rebuild()
        return self

    def _rebuild(self) -> None:
        """Mines the whole forest once and creates every GIG (batch GeneralizeTasks)."""
        if self.tasks_:
            self._mine(None)
            for tid in range(len(self.tasks_)):
                self._add_full(tid)
            self._publish()

    def add(self, task: InstructionGraph) -> list[str]:
        """Adds a taught task (its References expanded first) and updates the library: the patterns that
        occur in the new task are mined again, and their GIGs updated or created. Returns their names.
        \raises KnowbotError when the task is invalid or its name is taken."""
        tid = self._append(task)
        changed = self._mine(tid)
        changed |= self._add_full(tid)
        return self._publish(changed)

    def _append(self, task: InstructionGraph) -> int:
        if any(t.name == task.name for t in self.tasks_):
            raise KnowbotError(f"the library already has a task called {task.name!r}")
        validate_tasks([task], self.catalogue, self.targets())
        inst = task
        if task.references():
            inst = expand_references(task, self.targets())
            inst.validate(self.catalogue)
        info = _TaskInfo(inst)
        tid = len(self.tasks_)
        self.tasks_.append(inst)
        self._info.append(info)
        self._forest._f.add_code(info.tree.code(self._labels), tid)
        return tid

    def _mine(self, focus: int | None) -> set[str]:
        """Mines the forest (only the patterns occurring in tree ``focus`` when given) and folds the new
        occurrences into the pattern states. Returns the keys that changed."""
        try:
            raw, truncated = _core_mine(self._forest, self.support, self.max_patterns,
                                        -1 if focus is None else focus, self.min_length)
        except ValueError as e:
            raise KnowbotError(str(e)) from None
        if truncated:
            raise KnowbotError(f"mining the library found more than {self.max_patterns} patterns: raise the "
                               "support or max_patterns")
        starts = self._forest.starts
        start_of = starts.tolist()
        label = self._labels.label
        changed: set[str] = set()
        for code, size, _sup, _trees, emb in raw:
            if size < self.min_length:
                continue
            key = " ".join(label(x) if x >= 0 else "-1" for x in code)
            st = self._states.get(key)
            rows = emb.reshape(-1, size).tolist()
            tids = starts.searchsorted([r[0] for r in rows], side="right").tolist()
            if st is None:
                st = self._states[key] = _PatternState(key, TaskTree.from_code(code, self._labels))
                pick = range(len(rows))
            else:
                pick = [i for i in range(len(rows)) if tids[i] - 1 == focus]
            occ = []
            for i in pick:
                t = tids[i] - 1
                base = start_of[t]
                occ.append((t, [x - base for x in rows[i]]))
            if self._fold(st, occ):
                changed.add(key)
        return changed

    def _add_full(self, tid: int) -> set[str]:
        """add_full_igs: the whole task ``tid`` is a pattern whatever its support and length; and the
        whole earlier tasks it contains gain an occurrence (when mining did not already count it)."""
        changed: set[str] = set()
        new = self._info[tid].tree
        key = new.text()
        st = self._states.get(key)
        if st is None:
            st = self._states[key] = _PatternState(key, TaskTree(new.labels, new.parents))
            occ = [(t, list(o)) for t, info in enumerate(self._info) if len(info.tree) >= len(new)
                   for o in induced_occurrences(st.tree, info.tree)]
            self._fold(st, occ)
        st.full = True
        changed.add(key)
        if self.support > 2:  # with σ <= 2 mining already found every earlier task the new one contains
            for okey, ost in self._states.items():
                if ost.full and okey != key and len(ost.tree) <= len(new) and tid not in ost.tasks:
                    occ = [(tid, list(o)) for o in induced_occurrences(ost.tree, new)]
                    if occ and self._fold(ost, occ):
                        changed.add(okey)
        return changed

    def _fold(self, st: _PatternState, occ: list[tuple[int, list[int]]]) -> bool:
        """Adds occurrences (task, tree nodes) to a pattern state; True when an executable one was added."""
        added = False
        for t, nodes in occ:
            info = self._info[t]
            tv = info.tree.vertices
            f = _fragment(info, t, [tv[n] for n in nodes])
            if not f.executable:
                continue
            added = True
            frags = st.frags.get(f.shape)
            if frags is None:
                frags = st.frags[f.shape] = []
                st.counts[f.shape] = {}
            frags.append(f)
            st.tasks.add(t)
            counts = st.counts[f.shape]
            params = info.params
            for k, vid in enumerate(f.vertices):
                for pname, value in params[vid]:
                    c = counts.get((k, pname))
                    if c is None:
                        c = counts[(k, pname)] = Counter()
                    c[value] += 1
        return added

    def _publish(self, keys: Iterable[str] | None = None) -> list[str]:
        """Marks the GIGs of the given pattern keys (all when None) as changed, naming new ones in a
        deterministic order; they are built when needed. Returns their names."""
        todo = sorted(self._states) if keys is None else sorted(keys)
        out = []
        for key in todo:
            st = self._states[key]
            if not st.frags:
                continue
            graph, order = self._skeleton(st)
            if st.name is None:
                st.name = f"GIG_{next(self._counter)}"
                self._named.append(st)
                self._by_name[st.name] = st
            if order != st.order:
                st.order, st.size, st.rev = order, len(order), st.rev + 1
            st.dirty = True
            out.append(st.name)
        self.version += 1
        return out

    def _best_shape(self, st: _PatternState) -> tuple:
        best = max(len(v) for v in st.frags.values())
        return next(sh for sh, fr in st.frags.items() if len(fr) == best)

    def _skeleton(self, st: _PatternState) -> tuple[InstructionGraph, tuple]:
        shape = self._best_shape(st)
        made = st.graphs.get(shape)
        if made is None:
            made = st.graphs[shape] = self._ugig(st, st.frags[shape][0])
        return made

    def _materialize(self, st: _PatternState) -> GIG:
        if st.gig is not None and not st.dirty:
            return st.gig
        shape = self._best_shape(st)
        same = st.frags[shape]
        rep = same[0]
        graph, order = self._skeleton(st)
        name = st.name or "GIG"
        params = []
        open_keys = []
        counts = st.counts[shape]
        total = len(same)
        ground = total >= self.min_observations
        need = self.ground_threshold * total - 1e-9
        for k, v in enumerate(graph.vertices):
            for pname in sorted(v.params):
                c = counts[(k, pname)]
                if len(c) == 1:
                    (value, top), = c.items()
                else:
                    value, top = max(c.items(), key=_second)
                grounded = ground and top >= need
                if not grounded:
                    open_keys.append((v.id, pname))
                params.append(GeneralParam(v.id, pname, self._ptype(v, pname), grounded,
                                           value if grounded else None, tuple(c.items())))
        okey = (shape, tuple(open_keys), name)
        skeleton = st.graphs.get(okey)
        if skeleton is None:
            drop = set(open_keys)
            skeleton = st.graphs[okey] = InstructionGraph(
                name, [Vertex(v.id, v.type, v.action, {n: x for n, x in v.params.items() if (v.id, n) not in drop})
                       for v in graph.vertices], graph.edges, 1, graph.robot)
        g = GIG(name, st.key, skeleton,
                tuple((p + 1, kind) for p, kind in rep.exits), tuple(params), order, len(st.tasks), len(same),
                tuple(dict.fromkeys(self.tasks_[f.task].name for fr in st.frags.values() for f in fr)), st.full)
        st.gig = g
        st.dirty = False
        return g

    def _ugig(self, st: _PatternState, rep: Fragment) -> tuple[InstructionGraph, tuple]:
        """The uGIG of a representative fragment and its preorder: (vertex, label, parent position, kind)
        with the kinds of the task tree's edges."""
        info = self._info[rep.task]
        graph = copy_fragment(info.ig, rep, "uGIG")
        node = {v: k for k, v in enumerate(info.tree.vertices)}
        order = tuple((k + 1, st.tree.labels[k], st.tree.parents[k], info.tree.kinds[node[v]] if k else "")
                      for k, v in enumerate(rep.vertices))
        return graph, order

    def _ptype(self, v: Vertex, pname: str) -> str:
        key = (v.action, pname)
        t = self._ptypes.get(key)
        if t is None:
            t = self.catalogue.param_type(v.action, pname).name if self.catalogue is not None else ""
            self._ptypes[key] = t
        return t

    # ---- summaries -------------------------------------------------------------------------------------
    def closed_count(self) -> int:
        """How many GIGs are closed (no larger GIG contains them in the same tasks), whatever ``closed``."""
        return len(self._closed_states())

    # ---- files -----------------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        return {"format": "knowbot-task-library/1",
                "robot": self.catalogue.robot if self.catalogue else "",
                "settings": {"support": self.support, "min_length": self.min_length,
                             "ground_threshold": self.ground_threshold, "min_observations": self.min_observations,
                             "closed": self.closed},
                "tasks": [t.to_dict() for t in self.tasks_],
                "gigs": [g.to_dict() for g in self.gigs_]}

    def save(self, path: str | Path) -> Path:
        """Writes the library (tasks and GIGs) as JSON."""
        p = Path(path)
        p.write_text(json.dumps(self.to_dict(), indent=1, default=str) + "\n", encoding="utf-8")
        return p

    @classmethod
    def load(cls, path: str | Path, catalogue: Catalogue | None = None) -> "TaskLibrary":
        """Reads a library: its settings and tasks; the GIGs are regenerated from the tasks (same names).
        \\raises KnowbotError on a malformed file or an invalid task."""
        p = Path(path)
        try:
            doc = json.loads(p.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as e:
            raise KnowbotError(f"cannot read the task library ({e})", path=str(p)) from None
        if not isinstance(doc, dict) or not isinstance(doc.get("tasks", []), list):
            raise KnowbotError("a task library is an object with 'tasks' (and 'settings', 'gigs')", path=str(p))
        s = doc.get("settings", {}) or {}
        bad = set(s) - {"support", "min_length", "ground_threshold", "min_observations", "closed"}
        if bad:
            raise KnowbotError(f"unknown settings {sorted(bad)}", path=str(p), field="settings")
        lib = cls(catalogue, **s)
        tasks = [InstructionGraph.from_dict(d, path=str(p), where=f"tasks[{k}]") for k, d in
                 enumerate(doc.get("tasks", []))]
        for k, t in enumerate(tasks):
            try:
                lib._append(t)
            except KnowbotError as e:
                raise KnowbotError(e.problem, path=str(p), field=f"tasks[{k}] ({t.name})"
                                   + (f": {e.field}" if e.field else "")) from None
        lib._rebuild()
        saved = {g["pattern"]: g["name"] for g in doc.get("gigs", []) if isinstance(g, dict)
                 and isinstance(g.get("pattern"), str) and isinstance(g.get("name"), str)}
        if saved:
            lib._rename(saved)
        return lib

    def _rename(self, names: Mapping[str, str]) -> None:
        """Gives the GIGs of the saved patterns their saved names (the others keep fresh, unused ones)."""
        taken = set(names.values())
        numbers = [int(n[4:]) for n in taken if n.startswith("GIG_") and n[4:].isdigit()]
        fresh = itertools.count(max(numbers, default=0) + 1)
        for st in self._named:
            want = names.get(st.key) or (st.name if st.name not in taken else f"GIG_{next(fresh)}")
            if want != st.name:
                st.name = want
                st.dirty = True
        self._by_name = {st.name: st for st in self._named}
        numbers = [int(n[4:]) for n in self._by_name if n.startswith("GIG_") and n[4:].isdigit()]
        self._counter = itertools.count(max(numbers, default=0) + 1)
        self.version += 1


class _Targets(Mapping):
    """The names a Reference may use in a library: its tasks, then its GIGs (built on lookup)."""

    def __init__(self, lib: TaskLibrary) -> None:
        self._lib = lib
        self._tasks = {t.name: t for t in lib.tasks_}

    def __getitem__(self, name: str) -> Any:
        if name in self._lib._by_name:
            return self._lib.gig(name)
        return self._tasks[name]

    def __contains__(self, name: object) -> bool:
        return name in self._lib._by_name or name in self._tasks

    def __iter__(self):
        yield from self._tasks
        yield from (n for n in self._lib._by_name if n not in self._tasks)

    def __len__(self) -> int:
        return len(set(self._tasks) | set(self._lib._by_name))


def _core_mine(forest: Forest, support: int, max_patterns: int, focus: int, min_size: int):
    """The induced patterns of at least ``min_size`` nodes with every embedding (the miner's raw output)."""
    from knowbot._core import tasks

    return tasks.mine(forest._f, support, True, 0, max_patterns, False, True, focus, min_size)


def generalize_tasks(tasks: Iterable[InstructionGraph], catalogue: Catalogue | None = None, *, support: int = 2,
                     min_length: int = 2, ground_threshold: float = 0.8) -> list[GIG]:
    """GeneralizeTasks(IGs, σ, L): the GIGs of a set of tasks (Algorithm 1)."""
    return TaskLibrary(catalogue, support=support, min_length=min_length,
                       ground_threshold=ground_threshold).fit(tasks).gigs_


def expand_references(ig: InstructionGraph, targets: Mapping[str, Any], *, _path: tuple[str, ...] = ()
                      ) -> InstructionGraph:
    """The task with every Reference replaced by the referenced task or instantiated GIG (recursively).
    \raises KnowbotError on an unknown name, bad bindings or References that form a cycle."""
    if not ig.references():
        return ig
    path = _path + (ig.name,)
    next_id = itertools.count(max(v.id for v in ig.vertices) + 1)
    verts: list[Vertex] = []
    edges: list[Edge] = []
    entry: dict[int, int] = {}   # reference vertex -> the first vertex of its expansion
    exits: dict[int, list[tuple[int, str]]] = {}  # reference vertex -> out-slots of its expansion
    for v in ig.vertices:
        if v.type is not InstructionType.REFERENCE:
            verts.append(v)
            continue
        if v.action in path:
            raise KnowbotError("References form a cycle: " + " -> ".join(path[path.index(v.action):] + (v.action,)))
        target = targets.get(v.action)
        if target is None:
            raise KnowbotError(f"vertex {v.id} references an unknown task {v.action!r}")
        if isinstance(target, GIG):
            sub = target.instantiate(v.params)
            slots = list(target.exits)
        else:
            target.check_bindings(v.params, None)
            sub = expand_references(target, targets, _path=path)
            slots = [(u.id, k) for u in sub.vertices for k in task_exits(sub, u.id)]
        ren = {u.id: next(next_id) for u in sub.vertices}
        verts += [u.with_id(ren[u.id]) for u in sub.vertices]
        edges += [Edge(ren[e.src], ren[e.dst], e.kind) for e in sub.edges]
        entry[v.id] = ren[sub.initial]
        exits[v.id] = [(ren[u], k) for u, k in slots]
    for e in ig.edges:
        dst = entry.get(e.dst, e.dst)
        if e.src in exits:
            edges += [Edge(u, dst, k) for u, k in exits[e.src]]
        else:
            edges.append(Edge(e.src, dst, e.kind))
    return InstructionGraph(ig.name, verts, edges, entry.get(ig.initial, ig.initial), ig.robot)


def _second(kv: tuple[Any, int]) -> int:
    return kv[1]


def _hashable(v: Any) -> Any:
    if isinstance(v, list):
        return tuple(_hashable(x) for x in v)
    if isinstance(v, float) and v.is_integer():
        return int(v)
    return v
