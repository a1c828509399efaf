"""Grounding commands with sensing descriptors and learning the user's referring expressions (thesis
§5.1.1, Algorithm 3).

GetExecutableAction(C, KB): the command is parsed into a frame and frame elements; ψ extracts the
sensing descriptor instances of each element; the words no descriptor has are the unknown instances.
Without unknown words the element is grounded with the robot's own sensing. With unknown words, the
robot uses what it learned before — a word used before for some object is grounded by Bayes' rule over
the ``sd_grounding`` counts — or, when it has never heard the word, it says which words it does not
understand and asks for another description, remembering the words tried. Once a description grounds
to an entity, ``sd_grounding(word, entity)`` is asserted (or its count raised) for every word tried;
the user's feedback on the action then raises or lowers the counts.

:class:`ReferringDialogue` runs this dialogue for one user; ``pipeline="two-step"`` is the baseline of
Fig. 5.4 (ground directly, a random pick among several matches). Grounding directly, a description with a
word the robot cannot sense matches nothing ("the cylindric block" when no shape is sensed: no block is
known to be cylindric), so the robot says it does not see it — without knowing why — and the user
describes the block another way (thesis §5.1.2: "when the robot wasn't able to understand an object
attribute, the property was changed ... carried out for both approaches"). ``unknown_words="ignore"``
is the other reading, a grounder that drops the words it cannot match and picks among the rest.
"""
from __future__ import annotations

import random
from dataclasses import asdict, dataclass, field
from typing import Any, Sequence

from knowbot.errors import KnowbotError
from knowbot.profile.descriptors import DescriptorKB, bayes_grounding
from knowbot.profile.extractor import DescriptorExtractor, ExtractedDescriptors

# the frame elements that refer to things in the world (the objects of the robot's actions)
REFERRING_ELEMENTS = ("Theme", "Entity", "Item", "Sought_entity", "Phenomenon", "Device", "Containing_object",
                      "Container_portal", "Cotheme", "Goal", "Ground", "Location", "Source", "Recipient",
                      "Beneficiary", "Description")
PIPELINES = ("descriptors", "two-step")
UNKNOWN_WORDS = ("fail", "ignore")  # the two-step pipeline's words no descriptor has: match nothing, or dropped


@dataclass
class ElementGrounding:
    """One frame element grounded: its descriptors (ψ), which words are known (word -> descriptor) and
    which are not, the outcome (OK, NONE, MULTI, ASK) with its entities, how it was decided
    (``descriptors``: the robot's own sensing; ``bayes``: past associations; ``choice``: a random pick
    among several), the posterior of the Bayes rule, and the words asked about."""
    element: str
    text: str
    head: str
    descriptors: list[str]
    known: dict[str, str]
    unknown: list[str]
    status: str
    entities: list[str]
    how: str = ""
    posterior: dict[str, float] = field(default_factory=dict)
    asked: list[str] = field(default_factory=list)

    @property
    def entity(self) -> str | None:
        return self.entities[0] if self.status == "OK" else None


@dataclass
class Outcome:
    """What the robot made of one utterance.

    status: ``ok`` (every referring element grounded to one entity: the action can run), ``ask`` (the
    robot needs another description: ``message`` names the words it does not understand), ``multi``
    (several match and the robot asks which), ``none`` (nothing matches), ``not_understood`` (no frame),
    ``confirmed`` / ``rejected`` (feedback taken). ``action`` is the lexical unit (touch, grab, ...);
    ``tried``: the unknown words tried in this episode; ``learned``: (word, entity, count) asserted.
    """
    status: str
    message: str
    frame: str | None = None
    action: str | None = None
    elements: list[ElementGrounding] = field(default_factory=list)
    tried: list[str] = field(default_factory=list)
    learned: list[tuple[str, str, int]] = field(default_factory=list)

    @property
    def entity(self) -> str | None:
        """The entity of the first referring element, when grounded."""
        for e in self.elements:
            if e.status == "OK":
                return e.entities[0]
        return None

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["entity"] = self.entity
        d["learned"] = [list(t) for t in self.learned]
        return d


@dataclass
class _Episode:
    """One command being resolved: its frame, the words tried per element, what feedback adjusts."""
    frame: Any
    tried: dict[str, list[str]] = field(default_factory=dict)  # element type -> unknown words tried
    known: dict[str, list[str]] = field(default_factory=dict)  # element type -> known words said
    rejected: dict[str, set[str]] = field(default_factory=dict)  # element type -> entities the user said no to
    last: list[ExtractedDescriptors] = field(default_factory=list)
    pending: list[tuple[list[str], str, str]] = field(default_factory=list)  # (words, entity, kind)
    awaiting: str = "description"  # "description" | "feedback"
    acted: list[tuple[str, str]] = field(default_factory=list)  # (element type, entity) of the last action


class ReferringDialogue:
    """Algorithm 3 as a dialogue with one user, over a knowledge base with sensing descriptors.

    Args:
        kb: the knowledge base (instances, and the descriptors of ``descriptors``).
        descriptors: the :class:`DescriptorKB` (declared and sensed).
        user: whose referring expressions are learned (``sd_grounding`` counts are per user).
        parser: a :class:`knowbot.language.Parser` (the default one on the knowledge base's lexicon).
        pipeline: ``descriptors`` (the thesis's) or ``two-step`` (the baseline: no descriptor check,
            unknown words ignored, nothing learned).
        on_multi: several entities match: ``ask`` which one, or pick one at ``random`` (the baseline's
            rule, used by both pipelines in the Fig. 5.4 experiment).
        unknown_words: the two-step pipeline's words no descriptor of the robot has: ``fail`` (grounded
            directly, the description matches nothing: the robot does not see it) or ``ignore`` (left
            out; the other words ground). The descriptors pipeline asks about them instead.
        random_state: seed of the random picks (ties of the Bayes rule, ``on_multi="random"``).
        parse_cache: a dict to keep parses in, shared by dialogues on the same parser (the parser is
            deterministic; experiments parse the same commands many times).

    Example::

        d = ReferringDialogue(kb, dkb, user="ann")
        d.command("touch the cylindric block").message  # "I do not understand 'cylindric'. ..."
        d.redescribe("the red block").entity           # 'block5'; sd_grounding(cylindric, block5) = 1
        d.feedback(True)
        d.command("grab the cylindric block").entity   # 'block5', by Bayes' rule
    """

    def __init__(self, kb: Any, descriptors: DescriptorKB, *, user: str = "default", parser: Any = None,
                 pipeline: str = "descriptors", on_multi: str = "ask", random_state: int | None = None,
                 parse_cache: dict[Any, list[Any]] | None = None, unknown_words: str = "fail") -> None:
        if pipeline not in PIPELINES:
            raise KnowbotError(f"pipeline is one of {', '.join(PIPELINES)}, not {pipeline!r}", field="pipeline")
        if on_multi not in ("ask", "random"):
            raise KnowbotError(f"on_multi is ask or random, not {on_multi!r}", field="on_multi")
        if unknown_words not in UNKNOWN_WORDS:
            raise KnowbotError(f"unknown_words is fail or ignore, not {unknown_words!r}", field="unknown_words")
        if parser is None:
            from knowbot.language import Lexicon, Parser

            parser = Parser(Lexicon.from_kb(kb))
        self.kb, self.descriptors, self.user = kb, descriptors, user
        self.parser, self.pipeline, self.on_multi, self.unknown_words = parser, pipeline, on_multi, unknown_words
        self.psi = DescriptorExtractor(parser.lexicon)
        self.rng = random.Random(random_state)
        self._episode: _Episode | None = None
        self._counts: dict[tuple[str, str], int] = {}
        self._parse_cache: dict[Any, list[Any]] = {} if parse_cache is None else parse_cache

    # ---- the user's turns --------------------------------------------------------------------------
    def say(self, text: str) -> Outcome:
        """One utterance, whatever it is: "yes"/"no" after an action is feedback; after a question, a
        description (or a whole command) is another description of the same thing; otherwise a new
        command."""
        ep = self._episode
        if ep is not None and ep.awaiting == "feedback":
            frames = self._parse(text, ("confirm",))
            if frames and frames[0].name in ("Yes", "No") and frames[0].grammar == "confirm":
                return self.feedback(frames[0].name == "Yes")
        if ep is not None and ep.awaiting == "description":
            frames = self._parse(text, ("confirm",))
            if frames and frames[0].name in ("Yes", "No") and frames[0].grammar == "confirm":
                what = self._what(ep.last[0]) if ep.last else "it"
                return Outcome("ask", f"Please describe {what} in another way.", frame=getattr(ep.frame, "name", None),
                               tried=self._tried())
            return self.redescribe(text)
        return self.command(text)

    def command(self, text: str) -> Outcome:
        """A new command (an action still waiting for feedback is taken as right)."""
        self._close()
        frame = self._frame(text)
        if frame is None:
            return Outcome("not_understood", f"I did not understand {text!r} as a command.")
        self._episode = _Episode(frame)
        return self._resolve(self._elements(frame, text))

    def redescribe(self, text: str) -> Outcome:
        """Another description of what the last command referred to: a whole command ("grab the red
        block") or only the noun phrase ("the red block"). The unknown words tried stay remembered.
        \\raises KnowbotError: no command is waiting for a description."""
        ep = self._episode
        if ep is None:
            raise KnowbotError("no command is waiting for another description: give a command first", field="text")
        if ep.awaiting == "feedback":  # another description instead of a yes: the action was wrong
            self._reject()
        frame = self._frame(text)
        if frame is not None and self._elements(frame, text):
            ep.frame = frame
            return self._resolve(self._elements(frame, text))
        # a bare description: for the first element that is not grounded yet (or the first one)
        if not ep.last:
            return Outcome("not_understood", f"I did not understand {text!r}.")
        target = ep.last[0]
        from knowbot.language import tokenize

        toks = tokenize(text)
        head = list(target.tokens[target.head[0]:target.head[1]]) if target.head and target.head_known else []
        if head and any(t in ("one", "ones") for t in toks):  # "the red one", "the one on the left"
            k = next(i for i, t in enumerate(toks) if t in ("one", "ones"))
            toks = toks[:k] + head + toks[k + 1:]
        try:
            new = self.psi.extract(toks, element_type=target.element)
            if head and not new.head_known:  # "the red": the thing asked about
                new = self.psi.extract(toks + head, element_type=target.element)
        except KnowbotError:
            return Outcome("not_understood", f"I did not understand {text!r}.")
        els = [new if e is target else e for e in ep.last]
        return self._resolve(els)

    def feedback(self, correct: bool) -> Outcome:
        """The user's feedback on the action just done: right raises the counts of the words grounded by
        past associations, wrong lowers them (and takes back what this episode asserted) and the robot
        asks for another description. \\raises KnowbotError: no action is waiting for feedback."""
        ep = self._episode
        if ep is None or ep.awaiting != "feedback":
            raise KnowbotError("no action is waiting for feedback", field="feedback")
        if correct:
            learned = self._undo_pending(success=True)
            self._episode = None
            return Outcome("confirmed", "Good.", tried=[], learned=learned)
        learned = self._reject()
        what = self._what(ep.last[0]) if ep.last else "it"
        return Outcome("rejected", f"Sorry. Can you describe {what} in another way?",
                       frame=getattr(ep.frame, "name", None), tried=self._tried(), learned=learned)

    @property
    def waiting_for(self) -> str | None:
        """``description``, ``feedback`` or None (ready for a command)."""
        return None if self._episode is None else self._episode.awaiting

    # ---- Algorithm 3 -------------------------------------------------------------------------------
    def _resolve(self, elements: list[ExtractedDescriptors]) -> Outcome:
        ep = self._episode
        assert ep is not None
        ep.last = elements
        frame = ep.frame
        action = getattr(frame, "lexical_unit", None)
        if not elements:
            self._episode = None
            return Outcome("not_understood", "I understood the command but not what it refers to.",
                           frame=frame.name, action=action)
        grounded = [self._ground_element(e) for e in elements]
        counts = self._counts
        learned: list[tuple[str, str, int]] = []
        statuses = {g.status for g in grounded}
        if statuses == {"OK"}:
            ep.pending = []
            ep.acted = [(g.element, g.entities[0]) for g in grounded]
            for g in grounded:
                if self.pipeline != "descriptors":
                    continue
                ent = g.entities[0]
                # words used before for this entity: their counts follow the user's feedback
                bayes = [w for w in ep.tried.get(g.element, []) if counts_of(counts, w, ent) > 0]
                # the other words tried in this episode: sd_grounding(word, entity) asserted now
                fresh = [w for w in dict.fromkeys(ep.tried.get(g.element, [])) if w not in bayes]
                if fresh:
                    got = self.descriptors.add(fresh, ent, user=self.user, by=1)
                    learned += [(w, ent, got.get(w, 0)) for w in fresh]
                    ep.pending.append((fresh, ent, "asserted"))
                if bayes:
                    ep.pending.append((bayes, ent, "bayes"))
            ep.awaiting = "feedback"
            names = ", ".join(g.entities[0] for g in grounded)
            how = {g.how for g in grounded}
            msg = f"I {action} {names}." if action else f"I understood {names}."
            if "bayes" in how:
                msg += " (I used what you told me before.)"
            return Outcome("ok", msg, frame=frame.name, action=action, elements=grounded, tried=self._tried(),
                           learned=learned)
        ep.awaiting = "description"
        ask = [g for g in grounded if g.status == "ASK"]
        if ask:
            words = [w for g in ask for w in g.asked]
            msg = f"I do not understand {_quote(words)}. Can you describe {self._what(ask[0])} in another way?"
            return Outcome("ask", msg, frame=frame.name, action=action, elements=grounded, tried=self._tried())
        multi = [g for g in grounded if g.status == "MULTI"]
        if multi:
            g = multi[0]
            msg = f"I see {len(g.entities)} that fit ({', '.join(g.entities)}). Which one do you mean?"
            return Outcome("multi", msg, frame=frame.name, action=action, elements=grounded, tried=self._tried())
        g = next(g for g in grounded if g.status == "NONE")
        msg = f"I do not see {' '.join(['the'] + g.descriptors + [g.head or 'thing'])}. Can you describe it in another way?"
        return Outcome("none", msg, frame=frame.name, action=action, elements=grounded, tried=self._tried())

    def _ground_element(self, ex: ExtractedDescriptors) -> ElementGrounding:
        """Algorithm 3 for one frame element. The descriptions of one command all name the same thing:
        with the descriptors pipeline the known words said so far are combined (a contradiction falls
        back on the last description), the entities the user said no to are left out, and every
        unknown word tried counts as evidence for Bayes' rule."""
        ep = self._episode
        assert ep is not None
        # the head (and any spatial relation): the knowledge base's own grounding, without the modifiers
        try:
            base = self.kb.ground(list(ex.description)) if ex.head_known else None
        except KnowbotError:
            base = None
        two_step = self.pipeline == "two-step"
        said = ep.known.setdefault(ex.element, [])
        a = self.descriptors.analyse(list(ex.modifiers), base.entities if base else [], said=[] if two_step else said,
                                     user=None if two_step else self.user)
        self._counts = counts = a.counts
        known = {i.word: i.descriptor for i in a.words if i.known}
        unknown = [i.word for i in a.words if not i.known]
        g = ElementGrounding(ex.element, " ".join(ex.tokens), ex.head_words, list(ex.modifiers), known, unknown,
                             "NONE", [])
        if base is None:  # no name the robot knows: nothing to ground the descriptors on
            g.status = "ASK"
            g.asked = ([] if two_step else unknown) + [ex.head_words or " ".join(ex.tokens)]
            return g
        if two_step:  # grounded directly: a word it cannot sense matches no entity (or is dropped)
            return self._decide(g, [] if unknown and self.unknown_words == "fail" else a.now, [])
        said += [w for w in known if w not in said]
        tried = ep.tried.setdefault(ex.element, [])
        tried += [w for w in unknown if w not in tried]
        cands = a.all or a.now
        rejected = ep.rejected.get(ex.element, set())
        cands = [c for c in cands if c not in rejected] or cands
        assoc = [w for w in tried if any(counts_of(counts, w, c) > 0 for c in cands)]
        fresh = [w for w in unknown if w not in assoc]
        if len(cands) > 1 and assoc:
            post = bayes_grounding(counts, assoc, cands)
            if not post:  # no entity has every word: each word votes
                votes: dict[str, float] = {}
                for w in assoc:
                    for e, p in bayes_grounding(counts, [w], cands).items():
                        votes[e] = votes.get(e, 0.0) + p / len(assoc)
                post = votes
            if post:
                g.posterior = post
                best = max(post.values())
                top = sorted(e for e, p in post.items() if p == best)
                g.status, g.entities, g.how = "OK", [self.rng.choice(top)], "bayes"
                return g
        return self._decide(g, cands, fresh)

    def _decide(self, g: ElementGrounding, cands: list[str], fresh: list[str]) -> ElementGrounding:
        if len(cands) == 1:
            g.status, g.entities, g.how = "OK", cands, "descriptors"
        elif not cands:
            g.status = "NONE"
        elif fresh:
            g.status, g.entities, g.asked = "ASK", cands, list(fresh)
        elif self.on_multi == "random":
            g.status, g.entities, g.how = "OK", [self.rng.choice(sorted(cands))], "choice"
        else:
            g.status, g.entities = "MULTI", sorted(cands)
        return g

    # ---- helpers ------------------------------------------------------------------------------------
    def _undo_pending(self, *, success: bool) -> list[tuple[str, str, int]]:
        """Feedback on the last action: Bayes-grounded words +1 / -1; words asserted in this episode
        stay (right) or are taken back (wrong)."""
        ep = self._episode
        out: list[tuple[str, str, int]] = []
        if ep is None or ep.awaiting != "feedback":
            return out
        for words, ent, kind in ep.pending:
            if kind == "bayes":
                got = self.descriptors.add(words, ent, user=self.user, by=1 if success else -1)
            elif not success:
                got = self.descriptors.add(words, ent, user=self.user, by=-1)
            else:
                continue
            out += [(w, ent, got.get(w, 0)) for w in words]
        ep.pending = []
        if success:
            ep.tried = {}
        return out

    def _reject(self) -> list[tuple[str, str, int]]:
        ep = self._episode
        assert ep is not None
        for el, ent in ep.acted:
            ep.rejected.setdefault(el, set()).add(ent)
        learned = self._undo_pending(success=False)
        ep.awaiting = "description"
        return learned

    def _close(self) -> None:
        if self._episode is not None and self._episode.awaiting == "feedback":
            self._undo_pending(success=True)
        self._episode = None

    def _tried(self) -> list[str]:
        ep = self._episode
        return [] if ep is None else [w for ws in ep.tried.values() for w in ws]

    def _what(self, e: Any) -> str:
        head = getattr(e, "head_words", None) or getattr(e, "head", "")
        return f"the {head}" if head and head not in ("one", "ones") else "it"

    def _parse(self, text: str, grammars: tuple[str, ...] = ("command",)) -> list[Any]:
        key = (text, grammars, self.parser.lexicon.version)
        got = self._parse_cache.get(key)
        if got is None:
            from knowbot.language import tokenize

            toks = tokenize(text)
            # hyphenated words ("bridge-shaped") are one modifier: the parser sees them joined
            frames = self.parser.parse([t.replace("-", "") for t in toks], grammars) if toks else []
            got = [(f, toks) for f in frames]
            if len(self._parse_cache) < 10000:
                self._parse_cache[key] = got
        return [f for f, _ in got]

    def _frame(self, text: str) -> Any:
        if not isinstance(text, str):
            raise KnowbotError(f"an utterance is a text, not {type(text).__name__}", field="text")
        frames = self._parse(text)
        return next((f for f in frames if any(e.type in REFERRING_ELEMENTS for e in f.elements)), None)

    def _elements(self, frame: Any, text: str) -> list[ExtractedDescriptors]:
        from knowbot.language import tokenize

        toks = tokenize(text)
        out = []
        for e in frame.elements:
            if e.type not in REFERRING_ELEMENTS:
                continue
            last = e.last + 1 if e.last + 1 < len(toks) and toks[e.last + 1] in ("one", "ones") else e.last
            words = toks[e.first:last + 1]  # the parser leaves "one" out of "the tall one"
            if words in (["me"], ["you"], ["it"], ["here"], ["there"], ["us"], ["them"]):
                continue
            out.append(self.psi.extract(words, element_type=e.type))
        return out


def counts_of(counts: dict[tuple[str, str], int], word: str, entity: str) -> int:
    return counts.get((word, entity), 0)


def _quote(words: Sequence[str]) -> str:
    ws = [f"'{w}'" for w in dict.fromkeys(words)]
    return ws[0] if len(ws) == 1 else ", ".join(ws[:-1]) + " and " + ws[-1]
