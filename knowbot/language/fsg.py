"""JSGF grammars compiled to a minimal word automaton, for pocketsphinx's finite-state grammar search.

pocketsphinx turns a JSGF grammar into a finite-state grammar itself (``add_jsgf_string``), but it
expands every rule reference into a copy of the rule, links the pieces with null (epsilon) transitions
and then takes the null transitions' transitive closure: on the command grammar (53 noun-phrase
references, each several hundred names) that is 33,000 states, 31,000 word and 583,000 null
transitions, and recognition on it ran at 0.6-0.9 x real time (the same audio: 0.12-0.15 on this
module's network). :func:`compile_jsgf` builds
the same language as a deterministic automaton without null transitions and merges the states whose
continuations are the same (Moore's partition refinement), so noun-phrase copies that lead to the same
rest of the sentence are one copy; :meth:`WordGraph.transitions` gives what
``pocketsphinx.Decoder.create_fsg`` takes.

Example::

    g = compile_jsgf("#JSGF V1.0; grammar g; public <c> = go to the (kitchen | office) [please];")
    g.accepts("go to the kitchen please")   # True
    len(g.arcs)                             # 6 words on 6 arcs
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Iterable, Optional

from knowbot.errors import KnowbotError

WEIGHTINGS = ("uniform", "flat")
"""How :meth:`WordGraph.transitions` gives arcs their probability: ``uniform``, each of a state's ways
on (its words, and stopping when it is final) equally likely, as pocketsphinx's own JSGF conversion
shares a choice's probability among its alternatives; ``flat``, every arc probability 1 (the search
then chooses on acoustics and the word insertion penalty alone)."""
# Bounds past which a grammar is left to pocketsphinx's own conversion: determinisation can grow
# exponentially ((a|b)* a (a|b)^n has 2^n states) and Moore's refinement costs states x rounds.
MAX_STATES = 50_000
MAX_REFINEMENT = 5_000_000  # states x refinement rounds


class _Unsupported(Exception):
    """The grammar uses something this compiler leaves to pocketsphinx (weights, recursion)."""


@dataclass(frozen=True)
class WordGraph:
    """A deterministic word automaton: states ``0..n_states-1``, one start, final states, word arcs.

    Attributes:
        n_states: how many states.
        start: the start state.
        finals: the states where a sentence may end.
        arcs: ``(from, to, word)``; at most one arc per state and word (deterministic).
    """
    n_states: int
    start: int
    finals: frozenset[int]
    arcs: tuple[tuple[int, int, str], ...]
    _next: dict[tuple[int, str], int] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        for s, d, w in self.arcs:
            self._next[s, w] = d

    @property
    def words(self) -> set[str]:
        """The words on the arcs."""
        return {w for _, _, w in self.arcs}

    def accepts(self, sentence: str | Iterable[str]) -> bool:
        """Whether the automaton generates ``sentence`` (a text split on white space, or words)."""
        s = self.start
        for w in (sentence.split() if isinstance(sentence, str) else sentence):
            nxt = self._next.get((s, w))
            if nxt is None:
                return False
            s = nxt
        return s in self.finals

    def transitions(self, weighting: str = "uniform", *, shared: bool = True) -> tuple[int, int, list[tuple]]:
        """``(start, final, transitions)`` for ``pocketsphinx.Decoder.create_fsg``: word transitions
        ``(from, to, probability, word)`` and null transitions ``(from, to, probability)``, among them
        one from each final state to an added end state (pocketsphinx's grammars have a single final
        state).

        Args:
            weighting: see ``WEIGHTINGS``.
            shared: where all of a state's arcs are also arcs of another state (the same word to the
                same state: the nouns after "the" and after "the red"), the other state reaches them
                through a null transition instead of a copy (:meth:`shared_arcs`). The language and every
                sentence's probability stay the same; on the command grammar the word transitions fall
                from 108,000 to 44,000 and pocketsphinx's search tree with them.

        Raises:
            KnowbotError: an unknown ``weighting`` (see ``WEIGHTINGS``).
        """
        if weighting not in WEIGHTINGS:
            raise KnowbotError(f"weighting must be one of {', '.join(WEIGHTINGS)}, not {weighting!r}",
                               field="weighting")
        ways = [0] * self.n_states  # a state's ways on: its words, and stopping when it is final
        for s, _, _ in self.arcs:
            ways[s] += 1
        for s in self.finals:
            ways[s] += 1
        end = self.n_states

        def p(s: int) -> float:
            return 1.0 if weighting == "flat" else 1.0 / ways[s]

        if shared:
            kept, nulls = self.shared_arcs()
        else:
            kept, nulls = {}, {}
            for s, d, w in self.arcs:
                kept.setdefault(s, set()).add((w, d))
        # a null transition p -> q stands for q's ways, each with p's probability: q's take theirs on
        eps: dict[int, dict[int, float]] = {s: {q: (1.0 if weighting == "flat" else min(1.0, ways[q] / ways[s]))
                                                for q in qs} for s, qs in nulls.items()}
        for s in self.finals:
            eps.setdefault(s, {})[end] = p(s)
        # pocketsphinx follows one null transition per frame: give each state a direct one to every state
        # its chain of null transitions reaches. A null transition goes to a state with fewer ways on (or
        # as many and not final), so taking states in that order finds each chain's rest done already.
        closed: dict[int, dict[int, float]] = {}
        for s in sorted(eps, key=lambda s: (ways[s], s in self.finals)):
            reach: dict[int, float] = {}
            for q, pq in eps[s].items():
                reach[q] = max(reach.get(q, 0.0), pq)
                for r, pr in closed.get(q, {}).items():
                    reach[r] = max(reach.get(r, 0.0), pq * pr)
            closed[s] = reach
        trans: list[tuple] = [(s, d, p(s), w) for s in range(self.n_states) for w, d in sorted(kept.get(s, ()))]
        trans += [(s, q, pq) for s in sorted(closed) for q, pq in sorted(closed[s].items())]
        return self.start, end, trans

    def shared_arcs(self) -> tuple[dict[int, set[tuple[str, int]]], dict[int, list[int]]]:
        """Factors out arcs that states share: ``(kept, nulls)``, where ``kept[s]`` are the arcs
        ``(word, to)`` state ``s`` keeps and ``nulls[s]`` the states whose arcs it reaches through a null
        transition instead. State ``q`` can stand in for arcs of ``p`` when every arc of ``q`` is an arc of
        ``p`` and ``p`` is final if ``q`` is: then ``p``'s language is unchanged. States are taken
        largest first, each choosing the largest such ``q`` among its arcs left, again until none fits;
        ``q`` has fewer arcs than ``p`` (or as many, with ``p`` final and ``q`` not), so no chain of null
        transitions returns to where it started."""
        out: dict[int, set[tuple[str, int]]] = {}
        for s, d, w in self.arcs:
            out.setdefault(s, set()).add((w, d))
        holders: dict[tuple[str, int], list[int]] = {}
        for s, arcs in out.items():
            for a in arcs:
                holders.setdefault(a, []).append(s)
        kept = {s: set(arcs) for s, arcs in out.items()}
        nulls: dict[int, list[int]] = {}
        rank = {s: (len(a), s in self.finals) for s, a in out.items()}
        for s in sorted(out, key=lambda s: (-len(out[s]), s)):
            while len(kept[s]) >= 2:
                count: dict[int, int] = {}
                for a in kept[s]:
                    for q in holders[a]:
                        if q != s:
                            count[q] = count.get(q, 0) + 1
                fits = [q for q, c in count.items() if c == len(out[q]) >= 2 and rank[q] < rank[s]
                        and (q not in self.finals or s in self.finals)]
                if not fits:
                    break
                q = max(fits, key=lambda q: (len(out[q]), -q))
                kept[s] -= out[q]
                nulls.setdefault(s, []).append(q)
        return kept, nulls


# ---------------------------------------------------------------------------------------------------
# Parsing JSGF into expressions: ("seq", [...]), ("alt", [...]), ("opt", e), ("star", e), ("plus", e),
# ("word", w), ("ref", name)

def _parse(jsgf: str) -> tuple[dict[str, tuple], str]:
    from knowbot.language.speech import _split_rules, _tokens  # speech imports this module

    text = re.sub(r"/\*.*?\*/", " ", jsgf, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    text = re.sub(r"^\s*#JSGF[^;]*;", " ", text)
    m = re.match(r"\s*grammar\s+([\w.]+)\s*;", text)
    if not m:
        raise _Unsupported("no grammar header")
    rules: dict[str, tuple] = {}
    top: str | None = None
    for raw in _split_rules(text[m.end():], "grammar"):
        mm = re.match(r"\s*(public\s+)?<([^<>\s]+)>\s*=(.*)$", raw, flags=re.S)
        if not mm:
            raise _Unsupported("not a rule")
        toks = [t for t in _tokens(mm.group(3), "grammar", mm.group(2)) if t[0] != "tag"]
        if any(k == "weight" for k, _ in toks):
            raise _Unsupported("weights")
        expr, k = _expansion(toks, 0)
        if k != len(toks):
            raise _Unsupported("trailing tokens")
        rules[mm.group(2)] = expr
        if mm.group(1):
            if top is not None:  # pocketsphinx picks one in its hash table's order: leave it to it
                raise _Unsupported("several public rules")
            top = mm.group(2)
    if top is None:
        raise _Unsupported("no public rule")
    return rules, top


def _expansion(toks: list[tuple[str, str]], k: int) -> tuple[tuple, int]:
    alts = []
    seq: list[tuple] = []
    while k < len(toks):
        kind, val = toks[k]
        if kind == "op" and val in ")]":
            break
        if kind == "op" and val == "|":
            alts.append(("seq", seq))
            seq = []
            k += 1
            continue
        if kind == "op" and val in "([":
            inner, k = _expansion(toks, k + 1)
            k += 1  # the closing bracket (balanced: checked by jsgf_words)
            item = inner if val == "(" else ("opt", inner)
        elif kind == "word":
            item, k = ("word", val), k + 1
        elif kind == "rule":
            item, k = ("ref", val[1:-1].split(".")[-1]), k + 1
        else:
            raise _Unsupported(f"token {val!r}")
        while k < len(toks) and toks[k] in (("op", "*"), ("op", "+")):
            item = ("star" if toks[k][1] == "*" else "plus", item)
            k += 1
        seq.append(item)
    alts.append(("seq", seq))
    return (alts[0] if len(alts) == 1 else ("alt", alts)), k


# ---------------------------------------------------------------------------------------------------
# Thompson construction (an automaton with null arcs), then subset construction and minimisation


class _Nfa:
    def __init__(self) -> None:
        self.arcs: list[list[tuple[Optional[str], int]]] = []

    def state(self) -> int:
        self.arcs.append([])
        return len(self.arcs) - 1

    def arc(self, a: int, b: int, word: Optional[str] = None) -> None:
        self.arcs[a].append((word, b))


def _build(nfa: _Nfa, expr: tuple, a: int, b: int, rules: dict[str, tuple], stack: tuple[str, ...]) -> None:
    """Adds ``expr`` between states ``a`` and ``b``; null arcs only where a part may be skipped or
    repeated, so the null closures the subset construction takes stay small."""
    kind = expr[0]
    if kind == "word":
        nfa.arc(a, b, expr[1])
    elif kind == "seq":
        items = expr[1]
        if not items:
            nfa.arc(a, b)
        cur = a
        for k, e in enumerate(items):
            nxt = b if k == len(items) - 1 else nfa.state()
            _build(nfa, e, cur, nxt, rules, stack)
            cur = nxt
    elif kind == "alt":
        for e in expr[1]:
            _build(nfa, e, a, b, rules, stack)
    elif kind == "opt":
        s, t = nfa.state(), nfa.state()  # fresh states: a and b may have other arcs
        nfa.arc(a, s)
        _build(nfa, expr[1], s, t, rules, stack)
        nfa.arc(t, b)
        nfa.arc(a, b)
    elif kind in ("star", "plus"):
        s, t = nfa.state(), nfa.state()
        nfa.arc(a, s)
        _build(nfa, expr[1], s, t, rules, stack)
        nfa.arc(t, s)
        nfa.arc(t, b)
        if kind == "star":
            nfa.arc(a, b)
    elif kind == "ref":
        name = expr[1]
        if name == "NULL":
            nfa.arc(a, b)
        elif name in ("VOID", "GARBAGE"):
            pass  # <VOID> matches nothing; <GARBAGE> is not supported by pocketsphinx's grammars either
        else:
            if name in stack:
                raise _Unsupported(f"recursive rule <{name}>")
            _build(nfa, rules[name], a, b, rules, stack + (name,))
    else:
        raise _Unsupported(kind)


def _closure(nfa: _Nfa, states: Iterable[int]) -> frozenset[int]:
    seen = set(states)
    todo = list(seen)
    while todo:
        s = todo.pop()
        for w, d in nfa.arcs[s]:
            if w is None and d not in seen:
                seen.add(d)
                todo.append(d)
    return frozenset(seen)


def _determinize(nfa: _Nfa, start: int, final: int) -> tuple[int, set[int], list[dict[str, int]]]:
    first = _closure(nfa, [start])
    ids = {first: 0}
    order = [first]
    delta: list[dict[str, int]] = []
    finals: set[int] = set()
    k = 0
    while k < len(order):
        cur = order[k]
        if final in cur:
            finals.add(k)
        moves: dict[str, set[int]] = {}
        for s in cur:
            for w, d in nfa.arcs[s]:
                if w is not None:
                    moves.setdefault(w, set()).add(d)
        row = {}
        for w, ds in moves.items():
            tgt = _closure(nfa, ds)
            if tgt not in ids:
                if len(order) >= MAX_STATES:
                    raise _Unsupported(f"more than {MAX_STATES} states")
                ids[tgt] = len(order)
                order.append(tgt)
            row[w] = ids[tgt]
        delta.append(row)
        k += 1
    return 0, finals, delta


def _trim_dead(finals: set[int], delta: list[dict[str, int]]) -> None:
    """Removes the arcs into states from which no final state can be reached (<VOID> leaves some)."""
    back: list[list[int]] = [[] for _ in delta]
    for s, row in enumerate(delta):
        for d in row.values():
            back[d].append(s)
    live = set(finals)
    todo = list(finals)
    while todo:
        for p in back[todo.pop()]:
            if p not in live:
                live.add(p)
                todo.append(p)
    for row in delta:
        for w in [w for w, d in row.items() if d not in live]:
            del row[w]


def _minimize(start: int, finals: set[int], delta: list[dict[str, int]]) -> WordGraph:
    """Moore's partition refinement: states with the same continuations become one."""
    n = len(delta)
    cls = [int(s in finals) for s in range(n)]
    n_cls = len(set(cls))
    work = 0
    while True:
        work += n
        if work > MAX_REFINEMENT:
            raise _Unsupported(f"minimisation beyond {MAX_REFINEMENT} steps")
        sigs: dict[tuple, int] = {}
        new = []
        for s in range(n):
            sig = (cls[s], tuple(sorted((w, cls[d]) for w, d in delta[s].items())))
            new.append(sigs.setdefault(sig, len(sigs)))
        if len(sigs) == n_cls:
            cls = new
            break
        cls, n_cls = new, len(sigs)
    # renumber from the start state, breadth first, so the numbering does not depend on set order
    order = {cls[start]: 0}
    queue = [start]
    rep: dict[int, int] = {cls[start]: start}
    k = 0
    while k < len(queue):
        s = queue[k]
        k += 1
        for w in sorted(delta[s]):
            c = cls[delta[s][w]]
            if c not in order:
                order[c] = len(order)
                rep[c] = delta[s][w]
                queue.append(delta[s][w])
    arcs = tuple((order[c], order[cls[d]], w) for c, s in sorted(rep.items(), key=lambda kv: order[kv[0]])
                 for w, d in sorted(delta[s].items()))
    finals_ = frozenset(order[c] for c in rep if rep[c] in finals)
    return WordGraph(len(order), 0, finals_, arcs)


def compile_jsgf(jsgf: str) -> WordGraph | None:
    """The language of a JSGF grammar's public rule as a minimal deterministic word automaton.

    The grammar must be well formed (:func:`knowbot.language.speech.jsgf_words` checks it). Returns
    None for what is left to pocketsphinx's own conversion: weights (``/0.5/``), recursive rules, several
    public rules (pocketsphinx picks one by its hash order), automata beyond ``MAX_STATES`` states or
    ``MAX_REFINEMENT`` minimisation steps, and grammars that generate no sentence.
    """
    try:
        rules, top = _parse(jsgf)
        nfa = _Nfa()
        s, t = nfa.state(), nfa.state()
        _build(nfa, ("ref", top), s, t, rules, ())
    except (_Unsupported, KnowbotError, KeyError, RecursionError):
        return None
    try:
        start, finals, delta = _determinize(nfa, s, t)
        if not finals:
            return None
        _trim_dead(finals, delta)
        return _minimize(start, finals, delta)
    except _Unsupported:
        return None

