"""Text parsing: an utterance -> ranked frames with typed frame elements and their token spans.

For each clause ("get the phone and take it to the bathroom" has two), every rule whose lexical unit
occurs is tried: the words after it are cut into chunks (noun phrases, prepositional phrases, adverbs,
particles) and the chunks are given to the rule's roles by dynamic programming over (position, roles
filled), maximising: +3 per role filled, -1.5 per word left out (-0.2 for fillers such as "please"), -0.8
for a head word the lexicon does not know, and a small cost for prepositional phrases attached inside a
noun-phrase element (so "find my hat on the bed in the bedroom" gives Sought_entity "my hat" and Ground
"on the bed in the bedroom"). A rule whose required roles stay empty gives no frame. Politeness ("could
you please", "robot,") is skipped; "could *you*" fills an Agent role where the frame has one.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Iterable, Sequence

from knowbot.errors import KnowbotError
from knowbot.language.frames import Frame, FrameElement
from knowbot.language.grammar import GRAMMARS, MANNER, FrameRule, Grammar, Role
from knowbot.language.lexicon import AREA, OBJECT, PERSON, STRUCTURE, Lexicon

MAX_TOKENS = 60
SKIP = 3.5  # a word left out costs more than a role gains: no role is filled by jumping over words
_TOKEN = re.compile(r"[a-z0-9]+(?:[-'][a-z0-9]+)*|'s")

DETS = {"the", "a", "an", "some", "any", "this", "that", "these", "those", "my", "your", "his", "her", "our",
        "their", "its", "one", "another", "every", "each", "all"}
PRONOUNS = {"me": {PERSON}, "him": {PERSON}, "her": {PERSON}, "us": {PERSON}, "you": {PERSON},
            "yourself": {PERSON}, "myself": {PERSON}, "it": {OBJECT}, "them": {OBJECT}, "this": {OBJECT, STRUCTURE},
            "that": {OBJECT, STRUCTURE}, "these": {OBJECT}, "those": {OBJECT}, "here": {AREA}, "there": {AREA},
            "everything": {OBJECT}, "something": {OBJECT}, "this one": {OBJECT}, "that one": {OBJECT},
            "the one": {OBJECT, AREA, STRUCTURE}}
PLACE_WORDS = ("behind", "above", "below", "outside", "inside", "upstairs", "downstairs", "ahead", "left",
               "right", "front", "back", "home")
COLOURS = ("red", "orange", "yellow", "green", "blue", "purple", "brown", "black", "white", "grey", "gray",
           "pink", "silver", "golden")
ADJECTIVES = set(COLOURS) | {"big", "small", "large", "little", "tall", "short", "wide", "narrow", "long", "new",
                             "old", "empty", "full", "clean", "dirty", "open", "closed", "round", "square",
                             "wooden", "plastic", "metal", "glass", "heavy", "light", "first", "second", "third",
                             "last", "other", "same", "nearest", "closest", "furthest", "farthest", "biggest",
                             "smallest", "main", "left", "right", "middle", "central", "front", "back"}
POLITE = [tuple(p.split()) for p in (
    "hey robot", "robot", "hey", "ok", "okay", "so", "now", "please", "kindly", "excuse me",
    "could you please", "can you please", "would you please", "will you please", "could you", "can you",
    "would you", "will you", "would you mind", "i want you to", "i would like you to", "i'd like you to",
    "i need you to", "you should", "you have to", "you must", "i ask you to", "please could you",
    "go and", "go ahead and", "try to", "please try to", "be so kind to", "let's", "lets")]
FILLERS = {("please",), ("now",), ("then",), ("just",), ("also",), ("too",), ("and",), ("do", "it"),
           ("for", "me"), ("thanks",), ("thank", "you"), ("right", "now"), ("again",), ("a", "bit"),
           ("a", "little"), ("there",), ("immediately",), ("robot",), ("ok",), ("okay",), ("as", "well"),
           ("if",), ("whether",), ("is",), ("are",)}
CONJUNCTIONS = [("and", "then"), ("and",), ("then",), ("after", "that"), ("afterwards",), (",",)]
ROBOT_DIRECTION = [tuple(p.split()) for p in ("on the left", "on the right", "on your left", "on your right",
                                              "at your left", "at your right", "to your left", "to your right",
                                              "at the left", "at the right", "to the left", "to the right",
                                              "on the left side", "on the right side")]


def _index(phrases: Iterable[tuple[str, ...]]) -> dict[str, list[tuple[str, ...]]]:
    """Phrases by their first word, longest first."""
    out: dict[str, list[tuple[str, ...]]] = {}
    for ph in phrases:
        out.setdefault(ph[0], []).append(ph)
    for v in out.values():
        v.sort(key=len, reverse=True)
    return out


FILLER_INDEX = _index(FILLERS)
PRONOUN_LIST = sorted(((tuple(w.split()), frozenset(c)) for w, c in PRONOUNS.items()), key=lambda x: -len(x[0]))
POLITE_SORTED = sorted(POLITE, key=len, reverse=True)


def tokenize(text: str) -> list[str]:
    """Lower-case words; "vittorio's" is "vittorio 's" (as HuRIC tokenises)."""
    if not isinstance(text, str):
        raise KnowbotError(f"an utterance is text, not {type(text).__name__}", field="utterance")
    out: list[str] = []
    for t in _TOKEN.findall(text.lower().replace("’", "'")):
        if t.endswith("'s") and len(t) > 2:
            out += [t[:-2], "'s"]
        elif t == "don't":
            out += ["do", "not"]
        else:
            out.append(t)
    return out


@dataclass(frozen=True)
class NP:
    """A noun phrase chunk [start, end) with its head token, the head's classes, and how many of its
    tokens are attached prepositional phrases."""
    start: int
    end: int
    head: int
    classes: frozenset[str]
    unknown: bool
    attached: int
    place_word: bool = False  # "behind", "the left": only inside a prepositional phrase ("from behind")


@dataclass(frozen=True)
class Chunk:
    kind: str  # "np", "pp", "adv", "part"
    start: int
    end: int
    np: NP | None = None


class Parser:
    """Parses utterances with a grammar and a lexicon.

    Args:
        lexicon: the words (``Lexicon.from_kb(kb)``).
        grammar: the frame rules (all of them by default).
    """

    def __init__(self, lexicon: Lexicon, grammar: Grammar | None = None) -> None:
        self.lexicon = lexicon
        self.grammar = grammar or Grammar()
        preps: set[tuple[str, ...]] = set()
        for r in self.grammar.rules:
            for role in r.roles:
                preps.update(role.prep_tuples())
        self.role_preps = preps
        # prepositional phrases a noun phrase can hold ("the closet of the kitchen", "the phone on the
        # couch"); "with" attaches to the verb ("go there with the bottle")
        self.attach_preps = (set(lexicon.relations) - {("with",)}) | {("of",), ("from",), ("in",), ("on",), ("at",),
                                                                      ("near",), ("under",), ("inside",), ("by",)}
        self.prep_index = _index(self.role_preps)
        self.attach_index = _index(self.attach_preps)
        self.verbs = {lu[0] for r in self.grammar.rules for lu in r.lu_tuples() if lu and lu[0]}
        self._indices: dict[tuple[str, ...], tuple] = {}

    def index(self, grammars: tuple[str, ...]):
        """The active rules of some grammar sets, indexed by the first word of their lexical units
        (longest unit first), the rules with no lexical unit, the copulas, and the clause-starting words;
        built once per set of grammars."""
        got = self._indices.get(grammars)
        if got is not None:
            return got
        rules = self.grammar.active(grammars)
        lu_index: dict[str, list[tuple[tuple[str, ...], FrameRule]]] = {}
        empty, copulas = [], []
        for r in rules:
            for lu in r.lu_tuples():
                if r.copula:
                    copulas.append((lu, r))
                elif not lu or lu == ("",):
                    empty.append(r)
                else:
                    lu_index.setdefault(lu[0], []).append((lu, r))
        for v in lu_index.values():
            v.sort(key=lambda x: -len(x[0]))
        verbs = {lu[0] for r in rules for lu in r.lu_tuples() if lu and lu[0]}
        got = self._indices[grammars] = (rules, lu_index, empty, copulas, verbs)
        return got

    # ---- public ----------------------------------------------------------------------------------
    def learn(self, words: str, *, concept: str | None = None, label: str | None = None,
              classes: Iterable[str] | None = None) -> None:
        """A word or label the robot has just learned ("fridge_big", a user's word for a concept) joins
        the lexicon: the next utterance can use it. ``classes`` default to the concept's."""
        if not isinstance(words, str) or not tokenize(words):
            raise KnowbotError(f"a word to learn is a non-empty text, not {words!r}", field="words")
        cls = set(classes) if classes is not None else (self.lexicon.classes_of_concept(concept) if concept else set())
        self.lexicon.add(tokenize(words), concept=concept, label=label, classes=cls or {OBJECT})

    def parse(self, utterance: str | Sequence[str], grammars: Iterable[str] = ("command",)) -> list[Frame]:
        """The best interpretation: one frame per clause, in order ([] when nothing parses)."""
        return [alts[0] for alts in self.parse_ranked(utterance, grammars) if alts]

    def parse_ranked(self, utterance: str | Sequence[str], grammars: Iterable[str] = ("command",)) -> list[list[Frame]]:
        """For each clause, its frames, best first."""
        if isinstance(utterance, str):
            toks = tokenize(utterance)
        elif isinstance(utterance, (list, tuple)) and all(isinstance(t, str) for t in utterance):
            toks = [t.lower() for t in utterance]
        else:
            raise KnowbotError(f"an utterance is a text or a list of words, not {type(utterance).__name__}",
                               field="utterance")
        if len(toks) > MAX_TOKENS:
            raise KnowbotError(f"the utterance has {len(toks)} words; at most {MAX_TOKENS} are parsed",
                               field="utterance")
        gs = tuple(grammars)
        for g in gs:
            if g not in GRAMMARS:
                raise KnowbotError(f"no grammar {g!r} (grammars: {', '.join(GRAMMARS)})", field="grammar")
        if not toks:
            return []
        return _Run(self, toks, gs).clauses()


class _Run:
    """One utterance: memoised chunking and the per-rule dynamic programme."""

    def __init__(self, p: Parser, toks: list[str], grammars: tuple[str, ...]) -> None:
        self.p, self.t, self.n = p, toks, len(toks)
        self.rules, self.lu_index, self.empty_lu, self.copulas, self.verbs = p.index(grammars)
        self.np_cache: dict[int, list[NP]] = {}
        self.chunk_cache: dict[int, list[Chunk]] = {}

    # ---- clauses ---------------------------------------------------------------------------------
    def clauses(self) -> list[list[Frame]]:
        start, agent = self.prefix(0)
        out: list[list[Frame]] = []
        while start < self.n:
            best = self.best_clause(start, agent)
            if best is None:
                break
            frames, end = best
            out.append(frames)
            nxt = self.after_conjunction(end)
            if nxt is None:
                break
            start, agent = self.prefix(nxt)
        return out

    def prefix(self, i: int) -> tuple[int, int | None]:
        """Skips politeness; returns the next position and the token of "you" in "could you"."""
        agent = None
        moved = True
        while moved and i < self.n:
            moved = False
            for p in POLITE_SORTED:
                if tuple(self.t[i:i + len(p)]) == p:
                    if "you" in p and len(p) <= 3 and p[0] in ("could", "can", "would", "will"):
                        agent = i + p.index("you")
                    i += len(p)
                    moved = True
                    break
        return i, agent

    def after_conjunction(self, end: int) -> int | None:
        for c in CONJUNCTIONS:
            if tuple(self.t[end:end + len(c)]) == c:
                k, _ = self.prefix(end + len(c))
                if k < self.n:
                    return k
        return None

    def clause_ends(self, start: int) -> list[int]:
        """Where a clause starting at ``start`` may end: the end, or before a conjunction + verb."""
        ends = [self.n]
        for k in range(start + 1, self.n):
            for c in CONJUNCTIONS:
                if tuple(self.t[k:k + len(c)]) == c:
                    j, _ = self.prefix(k + len(c))
                    if j < self.n and self.t[j] in self.verbs:
                        ends.append(k)
        return sorted(set(ends))

    def best_clause(self, start: int, agent: int | None) -> tuple[list[Frame], int] | None:
        cands: list[tuple[float, int, Frame]] = []
        for end in self.clause_ends(start):
            for f in self.frames_in(start, end, agent):
                cands.append((f.score, end, f))
        if not cands:
            return None
        cands.sort(key=lambda c: (-c[0], c[1]))
        best_end = cands[0][1]
        frames = [f for _, e, f in cands if e == best_end]
        # keep the best frame of each name
        seen, ranked = set(), []
        for f in frames:
            if f.name not in seen:
                seen.add(f.name)
                ranked.append(f)
        return ranked, best_end

    def frames_in(self, start: int, end: int, agent: int | None) -> list[Frame]:
        out = []
        for rule in self.empty_lu:
            f = self.fill(rule, start, end, start, (start, start - 1), "", agent, skipped=0)
            if f:
                out.append(f)
        for lu, rule in self.copulas:
            out += self.copula_frames(rule, lu, start, end)
        # the lexical unit, after at most two skipped words ("go find the book")
        done: set[int] = set()  # a rule is tried where its lexical unit first occurs, with each unit there
        for k in range(start, min(start + 3, end)):
            here = set()
            for lu, rule in self.lu_index.get(self.t[k], ()):
                if id(rule) in done or tuple(self.t[k:k + len(lu)]) != lu:
                    continue
                here.add(id(rule))
                skipped = k - start
                f = self.fill(rule, k + len(lu), end, start, (k, k + len(lu) - 1), " ".join(lu), agent,
                              skipped=skipped)
                if f:
                    f.score += 1.0 * len(lu) - 1.0 * skipped
                    out.append(f)
            done |= here
        return out

    def copula_frames(self, rule: FrameRule, lu: tuple[str, ...], start: int, end: int) -> list[Frame]:
        out = []
        for k in range(start + 1, end):
            if tuple(self.t[k:k + len(lu)]) != lu:
                continue
            subj = [np for np in self.nps(start) if np.end == k] + self.pronoun(start, k)
            for np in subj[:1]:
                f = self.fill(rule, k + len(lu), end, start, (k, k + len(lu) - 1), " ".join(lu), None, skipped=0,
                              pre=(rule.roles[0], np))
                if f:
                    out.append(f)
        return out

    def pronoun(self, i: int, end: int) -> list[NP]:
        w = " ".join(self.t[i:end])
        if w in PRONOUNS:
            return [NP(i, end, end - 1, frozenset(PRONOUNS[w]), False, 0)]
        return []

    # ---- the dynamic programme over (position, roles filled) ------------------------------------
    def fill(self, rule: FrameRule, pos: int, end: int, clause_start: int, lu_span: tuple[int, int], lu: str,
             agent: int | None, *, skipped: int, pre: tuple[Role, NP] | None = None) -> Frame | None:
        roles = [r for r in rule.roles if r.kind != "agent"]
        names = sorted({r.slot or r.name for r in roles})
        first_pos = pos
        pre_score = 0.0
        pre_el: list[FrameElement] = []
        filled0 = 0
        if pre is not None:
            role, np = pre
            if not self.class_ok(role, np.classes):
                return None
            pre_el.append(self.element(role.name, np.start, np.end, np.head))
            filled0 = 1 << names.index(role.slot or role.name)
            pre_score = 3.0 - (0.8 if np.unknown else 0.0)
            roles = roles[1:]
        memo: dict[tuple[int, int], tuple[float, tuple]] = {}

        def best(k: int, filled: int) -> tuple[float, tuple]:
            if k >= end:
                got = {names[b] for b in range(len(names)) if filled >> b & 1}
                needs = {next((r.slot or r.name for r in rule.roles if r.name == nd), nd) for nd in rule.needs}
                if rule.needs and not got & needs:
                    return float("-inf"), ()
                return 0.0, ()
            key = (k, filled)
            if key in memo:
                return memo[key]
            res: tuple[float, tuple] = (float("-inf"), ())
            # leave out a word (fillers cost little)
            for fl in FILLER_INDEX.get(self.t[k], ()):
                if tuple(self.t[k:k + len(fl)]) == fl:
                    s, rest = best(k + len(fl), filled)
                    res = max(res, (s - 0.2 * len(fl), rest), key=lambda x: x[0])
            s, rest = best(k + 1, filled)
            res = max(res, (s - SKIP, rest), key=lambda x: x[0])
            for ch in self.chunks(k):
                if ch.end > end:
                    continue
                # the chunk to a role, or left out as a whole
                for role in roles:
                    bit = 1 << names.index(role.slot or role.name)
                    if filled & bit or not self.accepts(role, ch, first=k == first_pos):
                        continue
                    s, rest = best(ch.end, filled | bit)
                    gain = 3.0
                    if ch.np is not None:
                        gain -= 0.8 if ch.np.unknown else 0.0
                        if ch.kind == "np":
                            gain -= 0.02 * ch.np.attached
                    if s + gain > res[0]:
                        res = (s + gain, ((role.name, ch),) + rest)
            memo[key] = res
            return res

        score, picks = best(pos, filled0)
        if score == float("-inf"):
            return None
        els = list(pre_el)
        for name, ch in picks:
            head = ch.np.head if ch.np is not None else ch.start
            els.append(self.element(name, ch.start, ch.end, head))
        if agent is not None and any(r.kind == "agent" for r in rule.roles):
            els.append(self.element("Agent", agent, agent + 1, agent))
        els.sort(key=lambda e: e.first)
        bonus = 0.5 if rule.grammar != "command" else 0.0  # the grammar the context place asks for
        return Frame(rule.frame, lu, lu_span, els, score + pre_score + bonus, rule.grammar)

    def element(self, type_: str, start: int, end: int, head: int) -> FrameElement:
        return FrameElement(type_, " ".join(self.t[start:end]), start, end - 1, head)

    def class_ok(self, role: Role, classes: frozenset[str]) -> bool:
        if role.classes is None:
            return True
        if "unknown" in classes:  # an unknown word may name anything but the person something is for
            return not role.first
        if PERSON in classes and PERSON not in role.classes:
            return bool((classes - {PERSON, OBJECT}) & role.classes)
        return bool(classes & role.classes)

    def accepts(self, role: Role, ch: Chunk, *, first: bool) -> bool:
        if role.first and not first:
            return False
        if role.kind == "adv":
            return ch.kind == "adv" and self.t[ch.start] in role.words
        if role.kind == "part":
            return ch.kind == "part" and self.t[ch.start] in role.words
        if ch.kind == "np" and role.kind in ("np", "np|pp"):
            return not ch.np.place_word and self.class_ok(role, ch.np.classes)
        if ch.kind == "pp" and role.kind in ("pp", "np|pp"):
            prep = tuple(self.t[ch.start:ch.np.start])
            return prep in role.prep_tuples() and self.class_ok(role, ch.np.classes)
        return False

    # ---- chunks -------------------------------------------------------------------------------------
    def chunks(self, k: int) -> list[Chunk]:
        got = self.chunk_cache.get(k)
        if got is not None:
            return got
        out = []
        w = self.t[k]
        if w in MANNER:
            out.append(Chunk("adv", k, k + 1))
        if w.isalpha():
            out.append(Chunk("part", k, k + 1))
        for np in self.nps(k):
            out.append(Chunk("np", np.start, np.end, np))
        for prep in self.p.prep_index.get(w, ()):
            if tuple(self.t[k:k + len(prep)]) == prep:
                for np in self.nps(k + len(prep)):
                    out.append(Chunk("pp", k, np.end, np))
        self.chunk_cache[k] = out
        return out

    def nps(self, i: int) -> list[NP]:
        """Noun phrases starting at i, each end once (the shortest attachment wins)."""
        if i in self.np_cache:
            return self.np_cache[i]
        self.np_cache[i] = []  # guards against recursion through attachments
        base = self.base_nps(i)
        out: dict[int, NP] = {}
        for np in base:
            for end, attached in self.tails(np.end):
                cand = NP(np.start, end, np.head, np.classes, np.unknown, attached, np.place_word)
                old = out.get(end)
                if old is None or (old.unknown and not cand.unknown):
                    out[end] = cand
        res = sorted(out.values(), key=lambda x: x.end)
        self.np_cache[i] = res
        return res

    def tails(self, e: int, depth: int = 0) -> list[tuple[int, int]]:
        """Ends reachable by attaching prepositional phrases ("of the kitchen", "near the door",
        "on your left") and coordinated noun phrases at e: (end, attached words)."""
        res = [(e, 0)]
        if depth > 3 or e >= self.n:
            return res
        if self.t[e] in ("upstairs", "downstairs", "outside", "inside", "here", "there") and e > 0:
            res.append((e + 1, 1))  # "the bathroom upstairs"
        for d in ROBOT_DIRECTION:
            if tuple(self.t[e:e + len(d)]) == d and (e + len(d) >= self.n or self.t[e + len(d)] != "of"):
                res.append((e + len(d), len(d)))
        for prep in self.p.attach_index.get(self.t[e], ()):
            if tuple(self.t[e:e + len(prep)]) == prep:
                for np in self.base_nps(e + len(prep)):
                    for end, att in self.tails(np.end, depth + 1):
                        res.append((end, end - e))
        if self.t[e] == "and" and e + 1 < self.n and self.t[e + 1] not in self.verbs:
            for np in self.base_nps(e + 1):
                for end, att in self.tails(np.end, depth + 1):
                    res.append((end, end - e))
        return res

    @lru_cache(maxsize=None)
    def base_nps(self, i: int) -> list[NP]:
        """[det | possessive] adjectives* head (the longest name; nouns in a row are a compound: the last
        is the head), or a pronoun, or an unknown content word."""
        t, n, lx = self.t, self.n, self.p.lexicon
        out: list[NP] = []
        if i >= n:
            return out
        for ws, cls in PRONOUN_LIST:
            if t[i] == ws[0] and tuple(t[i:i + len(ws)]) == ws:
                out.append(NP(i, i + len(ws), i + len(ws) - 1, cls, False, 0))
        j = i
        if j < n and t[j] in DETS:
            j += 1
        if j + 1 < n and t[j + 1] == "'s":  # "vittorio 's phone"
            j += 2
        if j < n and t[j] in PLACE_WORDS and (j + 1 >= n or not lx.match(t, j + 1)):
            out.append(NP(i, j + 1, j, frozenset({AREA, OBJECT, STRUCTURE}), False, 0, True))
        starts = [j]
        k = j
        while k < n and (t[k] in ADJECTIVES or t[k].isdigit() or self.unknown_word(k)) and k - j < 3:
            k += 1
            starts.append(k)
        for s in starts:
            for length, entry in lx.match(t, s):
                h = s + length
                head = h - 1
                classes = set(entry.classes)
                while h < n and lx.match(t, h) and t[h] not in self.verbs:  # compound: "bathroom sink"
                    length2, entry2 = lx.match(t, h)[0]
                    h += length2
                    head = h - 1
                    classes = set(entry2.classes)
                out.append(NP(i, h, head, frozenset(classes or {"unknown"}), False, 0))
                break
        if not any(np.start == i and np.end > j for np in out):
            # an unknown content word as the head ("follow john"), the words before it as modifiers
            for s in starts:
                if s < n and self.unknown_word(s):
                    out.append(NP(i, s + 1, s, frozenset({"unknown"}), True, 0))
        return out

    def unknown_word(self, k: int) -> bool:
        w = self.t[k]
        return (w.isalpha() and w not in DETS and w not in PRONOUNS and w not in self.verbs and w not in MANNER
                and (w,) not in self.p.role_preps and (w,) not in self.p.attach_preps
                and w not in ("and", "or", "then", "please", "not", "'s", "is", "are", "to", "of", "for")
                and not self.p.lexicon.match(self.t, k))


def parse(utterance: str, *, kb: Any = None, grammars: Iterable[str] = ("command",)) -> list[Frame]:
    """Parses with the default domain's lexicon (or ``kb``'s). Convenience over :class:`Parser`."""
    return default_parser(kb).parse(utterance, grammars)


_PARSERS: dict[int, Parser] = {}


def default_parser(kb: Any = None) -> Parser:
    """A parser on ``kb``'s lexicon, or on the default domain's (built once)."""
    key = id(kb)
    if key not in _PARSERS:
        if kb is None:
            from knowbot.kb import KnowledgeBase

            kb = KnowledgeBase()
        _PARSERS[key] = Parser(Lexicon.from_kb(kb))
    return _PARSERS[key]
