"""A simulated teacher for the autocompletion experiment (thesis Table 4.3).

The teacher gives a task's steps one by one in its tree's preorder (the TaskBuilder commands of
``teaching_script``). After every vertex the robot's Autocompleter may propose a GIG; the teacher accepts
a proposal exactly when it is right: the GIG, with its open parameters set to the teacher's values, is
the fragment of the task that starts at the matched steps (same vertices, edges, exits and grounded
values). Accepted, the fragment becomes one Reference vertex and the teacher skips the steps it covered;
rejected, the proposal cost the teacher one step. Parameter values are not counted as steps (the
suggestions sampled from the distributions are counted separately as right or wrong).

After the task, its graph with the References expanded must be the task itself, and the library learns
the task (GeneralizeTasks, incrementally).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from knowbot.errors import KnowbotError
from knowbot.tasks.autocomplete import Autocompleter, Proposal
from knowbot.tasks.builder import TaskBuilder
from knowbot.tasks.generalize import TaskLibrary, _fragment, _TaskInfo, copy_fragment, expand_references
from knowbot.tasks.graph import Edge, InstructionGraph


@dataclass(frozen=True)
class TaughtTask:
    """The outcome of teaching one task.

    Attributes:
        name: the task.
        vertices: n, its number of vertices.
        steps: the teacher's steps: vertices given plus proposals rejected.
        accepted, rejected: proposals.
        complete: one accepted proposal gave the whole task (it is a single Reference).
        covered: the task's vertices that accepted proposals stand for (each accepted GIG's size).
        suggestions_right, suggestions: sampled suggestions for open parameters that were the teacher's
            value, and all of them.
    """
    name: str
    vertices: int
    steps: int
    accepted: int
    rejected: int
    complete: bool
    suggestions_right: int
    suggestions: int
    covered: int = 0

    @property
    def saved(self) -> int:
        """Teaching steps saved: n minus the vertices given and the proposals rejected."""
        return self.vertices - self.steps

    @property
    def length(self) -> int:
        """The taught task's vertices, each Reference counting one."""
        return self.vertices - self.covered + self.accepted

    @property
    def length_saved(self) -> int:
        """Task steps saved: n minus the taught task's vertices (a Reference counting one) minus the
        proposals rejected (each cost the teacher a step). An accepted GIG of k vertices saves k - 1."""
        return self.vertices - self.length - self.rejected


def proposal_is_right(proposal: Proposal, task: _TaskInfo, start: int) -> dict | None:
    """The teacher's judgement: the bindings (the teacher's values of the open parameters) when the GIG is
    the fragment of ``task`` whose first vertex is preorder position ``start``, else None."""
    g = proposal.gig
    order = task.tree.vertices
    if start + g.size > len(order):
        return None
    vids = order[start:start + g.size]
    for k, (_vid, label, parent, kind) in enumerate(g.order):  # structure as in the tree
        t = start + k
        if task.tree.labels[t] != label:
            return None
        tp = task.tree.parents[t]
        if k and (tp - start != parent or task.tree.kinds[t] != kind):
            return None
    frag = _fragment(task, 0, vids)
    if not frag.executable or tuple((p + 1, k) for p, k in frag.exits) != g.exits:
        return None
    bindings = {}
    for p in g.open_params:
        bindings[p.key] = task.ig.vertex(vids[p.vertex - 1]).params[p.name]
    if g.instantiate(bindings).canonical() != copy_fragment(task.ig, frag, g.name).canonical():
        return None
    return bindings


def teach(task: InstructionGraph, library: TaskLibrary, completer: Autocompleter, *, learn: bool = True,
          oracle: bool = False) -> TaughtTask:
    """Teaches ``task`` to the robot with autocompletion; adds it to the library when ``learn``. With
    ``oracle`` the robot proposes only right completions (the largest right one): what the library could
    save on these tasks with a perfect choice among its GIGs."""
    info = _TaskInfo(task)
    tree = info.tree
    b = TaskBuilder(task.name, task.robot)
    completer.reset()
    mapped: dict[int, int] = {}   # task vertex -> builder vertex (the Reference for covered ones)
    covered: dict[int, int] = {}  # task vertex -> the Reference that covers it
    roots: set[int] = set()       # task vertices that are the first of a covered fragment
    steps = accepted = rejected = right = suggested = covered_n = 0
    complete = False

    def sync_edges() -> None:
        have = {(e.src, e.dst, e.kind) for e in b.edges}
        for e in task.edges:
            if e.src not in mapped or e.dst not in mapped:
                continue
            if e.dst in covered and e.dst not in roots:
                continue  # inside a fragment (or its entry from inside)
            src, kind = (covered[e.src], "next") if e.src in covered else (mapped[e.src], e.kind)
            dst = mapped[e.dst]
            if e.src in covered and e.dst in covered and covered[e.src] == covered[e.dst]:
                continue
            if (src, dst, kind) not in have:
                b.edges.append(Edge(src, dst, kind))
                have.add((src, dst, kind))

    pos = 0
    n = len(tree)
    while pos < n:
        vid = tree.vertices[pos]
        v = task.vertex(vid)
        tp = tree.parents[pos]
        if tp < 0:
            b.cursor = None
        else:
            pv = tree.vertices[tp]
            b.cursor = (covered[pv], "next") if pv in covered else (mapped[pv], tree.kinds[pos])
        mapped[vid] = b.add(v.type, v.action, v.params)
        sync_edges()
        steps += 1
        pos += 1
        here = pos
        prop = completer.observe(b, (lambda p: proposal_is_right(p, info, here - p.matched) is not None)
                                 if oracle else None)
        if prop is None:
            continue
        start = pos - prop.matched
        bindings = proposal_is_right(prop, info, start)
        if bindings is None:
            completer.reject(prop)
            steps += 1
            rejected += 1
            continue
        for k, val in bindings.items():
            suggested += 1
            right += prop.suggestion.get(k) == val
        rid = completer.accept(prop, b, bindings)
        accepted += 1
        covered_n += prop.gig.size
        complete = complete or (start == 0 and prop.gig.size == n)
        for u in tree.vertices[start:start + prop.gig.size]:
            covered[u] = rid
            mapped[u] = rid
        roots.add(tree.vertices[start])
        pos = start + prop.gig.size
        sync_edges()
    taught = b.graph()
    expanded = expand_references(taught, library.targets())
    if expanded.canonical() != task.canonical():
        raise KnowbotError(f"teaching {task.name!r} with autocompletion gave another task (an internal error)")
    if learn:
        library.add(task)
    return TaughtTask(task.name, len(task), steps, accepted, rejected, complete, right, suggested, covered_n)


def teach_all(tasks: Sequence[InstructionGraph], library: TaskLibrary, completer: Autocompleter, *,
              oracle: bool = False) -> list[TaughtTask]:
    """Teaches the tasks in order, the library learning each."""
    return [teach(t, library, completer, oracle=oracle) for t in tasks]
