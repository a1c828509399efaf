"""Autocompletion while teaching (thesis §4.2.2, Algorithm 2, Autocomplete).

After each step the user adds, the candidate proposals *props* are updated: those whose next vertex is
not the new step are deleted, and one is added for every GIG that starts with it. A candidate matches
the last steps of the partial task against the first vertices of a GIG in its preorder (same label,
same parent, same edge kind, and the GIG's grounded parameters equal to what the user gave). When at
least τ of one or more candidates' GIGs matches, the largest such GIG is proposed (ties broken by a
seeded random choice); a larger candidate below τ holds a smaller one back when it matched at least as
many steps (the candidate that has followed the user longest is the better hypothesis; see
``hold_back``). A rejected GIG is not proposed again while the same task is taught.

GIGs are kept in a trie of their preorder sequences, so a step costs time in the number of live
candidates (the depth of the trie), not in the size of the library.

Example::

    ac = Autocompleter(library, tau=0.3, random_state=0)
    builder = TaskBuilder("new")
    builder.step("display_message", {"text": "Hello"})
    proposal = ac.observe(builder)        # None, or a Proposal(gig, matched, ...)
    if proposal:
        ref = ac.accept(proposal, builder, proposal.suggestion)
"""
from __future__ import annotations

import bisect
import random
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

from knowbot.tasks.builder import TaskBuilder
from knowbot.tasks.generalize import GIG, TaskLibrary


HOLD_BACK = ("matched", "any", "none")


def _minus_size(entry: Any) -> int:
    return -entry.size


@dataclass
class _Node:
    children: dict[tuple[str, int, str], "_Node"] = field(default_factory=dict)
    gigs: list[Any] = field(default_factory=list)  # library entries through this node, largest first


@dataclass
class _Candidate:
    node: _Node
    vertices: list[int]  # partial-task vertices matched to the GIG's first len() positions


@dataclass(frozen=True)
class Proposal:
    """A proposed completion.

    Attributes:
        gig: the generalised task.
        vertices: the partial task's vertices that match its first ``matched`` vertices.
        similarity: matched / gig.size (>= τ).
        suggestion: initial values of the open parameters, sampled from their distributions (the user's
            values for those already taught).
    """
    gig: GIG
    vertices: tuple[int, ...]
    similarity: float
    suggestion: Mapping[str, Any]

    @property
    def matched(self) -> int:
        return len(self.vertices)

    @property
    def remaining(self) -> int:
        """The steps the proposal saves if it is accepted."""
        return self.gig.size - len(self.vertices)


class Autocompleter:
    """Algorithm 2 over a task library.

    Args:
        library: the GIGs (re-indexed whenever the library changes).
        tau: τ, the share of a GIG that must match before it is proposed (0 < τ <= 1).
        random_state: seed (or ``random.Random``) for tie breaks and parameter suggestions.
        hold_back: which larger candidate GIGs below τ keep a smaller one from being proposed:
            ``"matched"`` (default) those of candidates that matched at least as many of the last steps
            (the largest GIG wins, but a candidate that has just started cannot hold back one that
            matched more); ``"any"`` every candidate (a new candidate after every step can hold back a
            GIG whose match grows); ``"none"`` none (the largest GIG among those τ of which matches).
        rejected: a rejected GIG is not proposed again for the rest of the task (``"task"``, default)
            or only not from the same first step (``"steps"``).
    """

    def __init__(self, library: TaskLibrary, *, tau: float = 0.3, random_state: int | random.Random | None = None,
                 hold_back: str = "matched", rejected: str = "task") -> None:
        if not 0 < tau <= 1:
            raise ValueError(f"tau is in (0, 1], not {tau}")
        if hold_back not in HOLD_BACK:
            raise ValueError(f"hold_back is one of {', '.join(HOLD_BACK)}, not {hold_back!r}")
        if rejected not in ("task", "steps"):
            raise ValueError(f"rejected is 'task' or 'steps', not {rejected!r}")
        self.hold_back = hold_back
        self.rejected = rejected
        self.library = library
        self.tau = tau
        self.rng = random_state if isinstance(random_state, random.Random) else random.Random(random_state)
        self._version = -1
        self._root = _Node()
        self._paths: dict[str, tuple[Any, int, list[_Node]]] = {}
        self.reset()

    def reset(self) -> None:
        """Starts a new partial task: no candidates, nothing rejected."""
        self.props: list[_Candidate] = []
        self._rejected: set[tuple[int, str]] = set()
        self._rejected_names: set[str] = set()
        self._seen = 0

    def _index(self) -> None:
        """Brings the trie up to date with the library: GIGs whose preorder changed are moved, new ones
        inserted (the trie holds the library's entries; a GIG is built only when it is considered)."""
        if self._version == self.library.version:
            return
        present = set()
        for e in self.library.index_entries():
            present.add(e.name)
            old = self._paths.get(e.name)
            if old is not None and old[0] is e and old[1] == e.rev:
                continue
            if old is not None:
                self._remove(old[0], old[2])
            nodes = []
            node = self._root
            for _vid, label, parent, kind in e.order:
                node = node.children.setdefault((label, parent, kind), _Node())
                bisect.insort(node.gigs, e, key=_minus_size)
                nodes.append(node)
            self._paths[e.name] = (e, e.rev, nodes)
        for name in [n for n in self._paths if n not in present]:
            old = self._paths.pop(name)
            self._remove(old[0], old[2])
        self._version = self.library.version

    @staticmethod
    def _remove(entry: Any, nodes: list[_Node]) -> None:
        for node in nodes:
            for i, h in enumerate(node.gigs):
                if h is entry:
                    del node.gigs[i]
                    break

    def observe(self, partial: TaskBuilder, admissible: Callable[[Proposal], bool] | None = None
                ) -> Proposal | None:
        """To call after each step added to ``partial``: updates the candidates with its last vertex and
        returns the proposal to make, if any. ``admissible`` (for experiments: an oracle that knows the
        task) restricts the candidates that may be proposed."""
        self._index()
        if not partial.order or len(partial.order) == self._seen:
            return None
        self._seen = len(partial.order)
        vertex, slot = partial.last()
        parent = slot[0] if slot else None
        kind = slot[1] if slot else ""
        kept = []
        for c in self.props:  # deleteNotMatching
            pos = c.vertices.index(parent) if parent in c.vertices else None
            child = c.node.children.get((vertex.label, pos, kind)) if pos is not None else None
            if child is not None:
                c.node = child
                c.vertices.append(vertex.id)
                kept.append(c)
        start = self._root.children.get((vertex.label, -1, ""))  # addNewMatching
        if start is not None:
            kept.append(_Candidate(start, [vertex.id]))
        self.props = kept
        return self._best(partial, admissible)

    def _valid(self, c: _Candidate, e: Any, partial: TaskBuilder,
               admissible: Callable[[Proposal], bool] | None) -> GIG | None:
        """The GIG of entry ``e`` when candidate ``c`` may propose it: larger than the matched part, not
        rejected, its grounded values those the user gave, the matched steps replaceable."""
        k = len(c.vertices)
        if e.size <= k or self._is_rejected(c, e.name):
            return None
        g = self.library.gig(e.name)
        if not self._consistent(g, c.vertices, partial) or not partial.can_replace(c.vertices):
            return None
        if admissible is not None and not (k >= self.tau * g.size - 1e-9 and admissible(
                Proposal(g, tuple(c.vertices), k / g.size, {}))):
            return None
        return g

    def _is_rejected(self, c: _Candidate, name: str) -> bool:
        if self.rejected == "task":
            return name in self._rejected_names
        return (c.vertices[0], name) in self._rejected

    def _best(self, partial: TaskBuilder, admissible: Callable[[Proposal], bool] | None = None
              ) -> Proposal | None:
        """bestMatch: the largest GIG among the candidates, ties broken at random; proposed when at least
        τ of it matches. ``hold_back`` says which larger candidates below τ hold a smaller one back;
        with ``"matched"`` the candidates are taken from the longest match down, and one can only propose
        a GIG larger than all of the longer matches' GIGs."""
        best: list[tuple[_Candidate, GIG]] = []
        if self.hold_back == "none":  # the largest GIG among those τ of which matches
            top = 0
            for c in self.props:
                k = len(c.vertices)
                for e in c.node.gigs:
                    if e.size < top:
                        break
                    if k < self.tau * e.size - 1e-9:
                        continue
                    g = self._valid(c, e, partial, admissible)
                    if g is None:
                        continue
                    if g.size > top:
                        best, top = [], g.size
                    best.append((c, g))
        elif self.hold_back == "matched":
            # candidates by decreasing matched length; one is held back by a larger GIG of a candidate that
            # matched at least as many steps
            top = 0
            for c in sorted(self.props, key=lambda c: -len(c.vertices)):
                k = len(c.vertices)
                here: list[GIG] = []
                for e in c.node.gigs:  # largest first
                    if e.size <= top or (here and e.size < here[0].size):
                        break
                    g = self._valid(c, e, partial, admissible)
                    if g is not None:
                        here.append(g)
                if not here:
                    continue
                top = here[0].size  # larger than every GIG of the candidates that matched more
                if k >= self.tau * top - 1e-9:
                    best = [(c, g) for g in here]
        else:  # "any": every candidate's largest GIG competes, the furthest matched among equal sizes
            topk = (0, 0)
            for c in self.props:
                k = len(c.vertices)
                for e in c.node.gigs:  # largest first
                    if (e.size, k) < topk:
                        break
                    g = self._valid(c, e, partial, admissible)
                    if g is None:
                        continue
                    if (g.size, k) > topk:
                        best, topk = [], (g.size, k)
                    best.append((c, g))
            if best and len(best[0][0].vertices) < self.tau * best[0][1].size - 1e-9:
                return None
        if not best:
            return None
        c, g = best[0] if len(best) == 1 else self.rng.choice(best)
        suggestion = g.suggest(self.rng)
        for j, vid in enumerate(c.vertices):  # already taught: the user's own values
            v = partial.vertices[vid]
            for p in g.open_params:
                if p.vertex == j + 1 and p.name in v.params:
                    suggestion[p.key] = v.params[p.name]
        return Proposal(g, tuple(c.vertices), len(c.vertices) / g.size, suggestion)

    @staticmethod
    def _consistent(g: GIG, vertices: list[int], partial: TaskBuilder) -> bool:
        for j, vid in enumerate(vertices):
            v = partial.vertices[vid]
            for name, value in v.params.items():
                grounded, gv = g.grounded_value(j + 1, name)
                if grounded and gv != value:
                    return False
        return True

    def reject(self, proposal: Proposal) -> None:
        """The user declined: the same GIG is not proposed again for this task (or, with
        ``rejected="steps"``, from the same first step)."""
        self._rejected.add((proposal.vertices[0], proposal.gig.name))
        self._rejected_names.add(proposal.gig.name)

    def accept(self, proposal: Proposal, partial: TaskBuilder, bindings: Mapping[str, Any]) -> int:
        """Replaces the matched steps by one Reference to the GIG with ``bindings`` (its open parameters);
        returns the Reference's vertex id. The candidates start afresh."""
        g = proposal.gig
        g.check_bindings(bindings, self.library.catalogue)
        rid = partial.replace(list(proposal.vertices), g.name, dict(bindings))
        self.props = []
        self._seen = len(partial.order)
        return rid
