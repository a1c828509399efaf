"""Trees of tasks and frequent subtree mining (thesis §4.2.2, Algorithm 1 lines 3-7).

``to_tree`` maps an Instruction Graph to a labelled ordered spanning tree: a depth-first traversal from
the initial vertex that drops back edges (the edges to a vertex on the traversal's stack: loop returns)
and enters a vertex with several predecessors (a conditional's join) only from the last of them, so that
the tree's preorder is the order a user teaches the steps in (condition, then-branch, else-branch, join,
what follows). Successors are visited in a fixed order (next; true, false; body, exit), so instances of
the same general task map to the same tree. Labels are InstructionType and function, without parameters.

``mine`` finds the frequent ordered subtrees of a forest with the semantics of Zaki's TreeMiner and
SLEUTH (``-O``): embedded (a pattern edge is an ancestor-descendant pair) or induced (a parent-child
edge); the support of a pattern is the number of trees containing it at least once. The kernel is C++
(``cpp/tasks/miner.cpp``). Forests read and write Zaki's text format: one tree a line,
``tid cid n code...`` with the preorder code of labels and -1 for a step back up.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Iterable, Sequence

import numpy as np

from knowbot.errors import KnowbotError

if TYPE_CHECKING:
    from knowbot.tasks.graph import InstructionGraph


def _core():
    from knowbot._core import tasks

    return tasks


# ---- task trees -----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TaskTree:
    """A labelled ordered tree in preorder.

    Attributes:
        labels: each node's label.
        parents: each node's parent (a preorder index), -1 for the root.
        kinds: the kind of the edge from the parent (``""`` for the root).
        vertices: the Instruction Graph vertex of each node (empty for a pattern).
    """
    labels: tuple[str, ...]
    parents: tuple[int, ...]
    kinds: tuple[str, ...] = ()
    vertices: tuple[int, ...] = ()

    def __len__(self) -> int:
        return len(self.labels)

    def children(self) -> list[list[int]]:
        ch: list[list[int]] = [[] for _ in self.labels]
        for v, p in enumerate(self.parents):
            if p >= 0:
                ch[p].append(v)
        return ch

    def code(self, index: "LabelIndex") -> list[int]:
        """The preorder code over ``index``'s label ids (-1 for a step back up, no trailing -1s)."""
        return preorder_code([index.add(l) for l in self.labels], self.parents)

    def text(self) -> str:
        """The preorder code with the labels themselves: ``Do:a Do:b -1 Do:c``."""
        return " ".join(str(x) for x in preorder_code(list(self.labels), self.parents))

    @classmethod
    def from_code(cls, code: Sequence, index: "LabelIndex | None" = None) -> "TaskTree":
        """A pattern tree from a preorder code (label ids mapped through ``index`` when given)."""
        labels: list[str] = []
        parents: list[int] = []
        stack: list[int] = []
        for tok in code:
            if tok == -1 or tok == "-1":
                if len(stack) <= 1:
                    raise KnowbotError("the code steps above its root")
                stack.pop()
                continue
            labels.append(index.label(int(tok)) if index is not None else str(tok))
            parents.append(stack[-1] if stack else -1)
            stack.append(len(labels) - 1)
        if not labels:
            raise KnowbotError("an empty tree code")
        return cls(tuple(labels), tuple(parents))


def preorder_code(labels: Sequence, parents: Sequence[int]) -> list:
    """The preorder code of a tree given in preorder (labels, parent indices)."""
    out: list = []
    stack: list[int] = []
    for v, p in enumerate(parents):
        while stack and stack[-1] != p:
            stack.pop()
            out.append(-1)
        out.append(labels[v])
        stack.append(v)
    return out


class LabelIndex:
    """Label strings <-> the integer labels the miner works on (ids in order of first use)."""

    def __init__(self, labels: Iterable[str] = ()) -> None:
        self._ids: dict[str, int] = {}
        self._labels: list[str] = []
        for l in labels:
            self.add(l)

    def add(self, label: str) -> int:
        i = self._ids.get(label)
        if i is None:
            i = self._ids[label] = len(self._labels)
            self._labels.append(label)
        return i

    def get(self, label: str) -> int | None:
        return self._ids.get(label)

    def label(self, i: int) -> str:
        return self._labels[i]

    def __len__(self) -> int:
        return len(self._labels)


def back_edges(ig: "InstructionGraph") -> set[tuple[int, int, str]]:
    """The edges a depth-first traversal from the initial vertex meets as edges to a vertex on its stack."""
    back: set[tuple[int, int, str]] = set()
    on_stack: set[int] = {ig.initial}
    done: set[int] = set()
    stack = [(ig.initial, iter(ig.successors(ig.initial)))]
    while stack:
        v, it = stack[-1]
        e = next(it, None)
        if e is None:
            stack.pop()
            on_stack.discard(v)
            done.add(v)
            continue
        if e.dst in on_stack:
            back.add((e.src, e.dst, e.kind))
        elif e.dst not in done:
            on_stack.add(e.dst)
            stack.append((e.dst, iter(ig.successors(e.dst))))
    return back


def to_tree(ig: "InstructionGraph") -> TaskTree:
    """toTree: the labelled spanning tree of a task, deterministic (see the module's docstring).
    Vertices not reachable from the initial vertex are left out (validation rejects them)."""
    back = back_edges(ig)
    reach: set[int] = set()
    todo = [ig.initial]
    while todo:
        v = todo.pop()
        if v in reach:
            continue
        reach.add(v)
        todo.extend(e.dst for e in ig.successors(v))
    need = {v: 0 for v in reach}
    for v in reach:
        for e in ig.successors(v):
            if (e.src, e.dst, e.kind) not in back:
                need[e.dst] += 1
    got = dict.fromkeys(reach, 0)
    order: list[int] = []
    parent: dict[int, int] = {}
    kind: dict[int, str] = {ig.initial: ""}
    stack: list = []  # iterators over the forward edges of the vertices on the path

    def enter(v: int) -> None:
        order.append(v)
        stack.append(iter([e for e in ig.successors(v) if (e.src, e.dst, e.kind) not in back]))

    enter(ig.initial)
    while stack:
        e = next(stack[-1], None)
        if e is None:
            stack.pop()
            continue
        got[e.dst] += 1
        if got[e.dst] == need[e.dst]:
            parent[e.dst] = e.src
            kind[e.dst] = e.kind
            enter(e.dst)
    pos = {v: k for k, v in enumerate(order)}
    return TaskTree(tuple(ig.vertex(v).label for v in order),
                    tuple(pos[parent[v]] if v in parent else -1 for v in order),
                    tuple(kind[v] for v in order), tuple(order))


def induced_occurrences(pattern: TaskTree, tree: TaskTree) -> list[tuple[int, ...]]:
    """Every occurrence of ``pattern`` as an ordered induced subtree of ``tree``: tuples of tree nodes,
    the images of the pattern's nodes in its preorder. (A direct matcher for small trees.)"""
    pch, tch = pattern.children(), tree.children()
    out: list[tuple[int, ...]] = []

    def match(p: int, t: int) -> list[dict[int, int]]:
        if pattern.labels[p] != tree.labels[t]:
            return []
        results: list[dict[int, int]] = []

        def place(i: int, start: int, acc: dict[int, int]) -> None:
            if i == len(pch[p]):
                results.append({**acc, p: t})
                return
            for j in range(start, len(tch[t])):
                for sub in match(pch[p][i], tch[t][j]):
                    place(i + 1, j + 1, {**acc, **sub})

        place(0, 0, {})
        return results

    for t in range(len(tree)):
        for m in match(0, t):
            out.append(tuple(m[k] for k in range(len(pattern))))
    return out


# ---- forests and mining -----------------------------------------------------------------------------------
class Forest:
    """Ordered labelled trees with integer labels (the miner's input), kept in C++.

    Build one with ``Forest.read(path)`` (Zaki's format), ``Forest.from_codes(codes)`` or
    ``Forest.from_arrays(labels, parents, starts)``.
    """

    def __init__(self, core: object) -> None:
        self._f = core

    @classmethod
    def read(cls, path: str | Path) -> "Forest":
        """Reads Zaki's format. \\raises KnowbotError naming the file and the line."""
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as e:
            raise KnowbotError(f"cannot read the forest ({e})", path=str(p)) from None
        return cls.parse(text, path=str(p))

    @classmethod
    def parse(cls, text: str, *, path: str | None = None) -> "Forest":
        core = _core()
        try:
            return cls(core.parse_zaki(text))
        except core.FormatError as e:
            msg = str(e)
            line, _, problem = msg.partition(": ")
            raise KnowbotError(problem or msg, path=path, field=line or None) from None

    @classmethod
    def from_codes(cls, codes: Iterable[Sequence[int]]) -> "Forest":
        """Trees from preorder codes (labels >= 0, -1 for a step back up). \\raises KnowbotError on a bad code."""
        f = _core()._Forest()
        for k, c in enumerate(codes):
            try:
                f.add_code([int(x) for x in c], k)
            except (ValueError, TypeError) as e:
                raise KnowbotError(str(e), field=f"tree {k}") from None
        return cls(f)

    @classmethod
    def from_arrays(cls, labels: np.ndarray, parents: np.ndarray, starts: np.ndarray) -> "Forest":
        """Trees from flat arrays: per node its label and its parent's global index (-1 for roots), nodes of
        each tree contiguous in preorder, ``starts`` the first node of each tree plus the node count."""
        return cls(_core()._Forest.from_arrays(labels, parents, starts))

    @property
    def trees(self) -> int:
        return int(self._f.trees)

    @property
    def nodes(self) -> int:
        return int(self._f.nodes)

    @property
    def ids(self) -> list[int]:
        return list(self._f.ids)

    @property
    def starts(self) -> np.ndarray:
        return self._f.starts

    def code(self, tree: int) -> list[int]:
        return list(self._f.code(tree))

    def write(self, path: str | Path) -> Path:
        """Writes Zaki's format (``tid tid n code``)."""
        p = Path(path)
        p.write_text(self._f.write_zaki(), encoding="utf-8")
        return p


@dataclass(frozen=True)
class FrequentPattern:
    """A frequent ordered subtree.

    Attributes:
        code: preorder code (labels, -1 for a step back up, no trailing -1s).
        size: number of nodes.
        support: number of trees containing it.
        trees: the indices of those trees (with ``trees=True``).
        embeddings: every embedding as rows of global node indices, one column per pattern node in
            preorder (with ``embeddings=True``).
    """
    code: tuple[int, ...]
    size: int
    support: int
    trees: tuple[int, ...] | None = None
    embeddings: np.ndarray | None = field(default=None, compare=False)

    def text(self) -> str:
        """Zaki's pattern form: ``1 2 -1 3 - 4`` (the code, then the support)."""
        return " ".join(map(str, self.code)) + f" - {self.support}"


@dataclass(frozen=True)
class MiningResult:
    patterns: list[FrequentPattern]
    truncated: bool = False


def mine(forest: Forest, support: int, *, induced: bool = False, max_size: int = 0, max_patterns: int = 0,
         trees: bool = False, embeddings: bool = False) -> MiningResult:
    """The frequent ordered subtrees of a forest: every pattern contained in at least ``support`` trees.

    Args:
        forest: the trees.
        support: minimum number of trees (an absolute count, >= 1).
        induced: induced subtrees (parent-child edges) instead of embedded ones (ancestor-descendant).
        max_size: largest pattern in nodes (0: no limit).
        max_patterns: stop after this many patterns, with ``truncated`` set (0: no limit).
        trees, embeddings: also return the trees / every embedding of each pattern.

    Patterns come in depth-first order of rightmost extension, single nodes by ascending label.
    \\raises KnowbotError on a support below 1 or a negative limit.
    """
    if not isinstance(support, (int, np.integer)) or support < 1:
        raise KnowbotError(f"the support is a number of trees >= 1, not {support!r}")
    if max_size < 0 or max_patterns < 0:
        raise KnowbotError("max_size and max_patterns are >= 0")
    try:
        raw, truncated = _core().mine(forest._f, int(support), bool(induced), int(max_size), int(max_patterns),
                                      bool(trees), bool(embeddings))
    except ValueError as e:
        raise KnowbotError(str(e)) from None
    out = []
    for code, size, sup, tr, emb in raw:
        out.append(FrequentPattern(tuple(code), int(size), int(sup),
                                   tuple(int(x) for x in tr) if tr is not None else None,
                                   emb.reshape(-1, size) if emb is not None else None))
    return MiningResult(out, bool(truncated))
