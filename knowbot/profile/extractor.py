"""The sensing descriptor extractor ψ : FE -> {SD_1, ..., SD_n} (thesis §5.1.1).

The thesis's heuristic: the adjectives of a frame element are the instances of sensing descriptors it
contains ("the big red and cylindric block" -> big, red, cylindric, with or without "and"). Without a
POS tagger, an adjective here is a word standing between the determiner and the head name of the
element's noun phrase; the head is the first name the lexicon knows (a concept's word or an instance's
label; "one" in "the red one" stands for any object), or, when it knows none, the last content word before any preposition ("the shiny glorp": glorp).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

from knowbot.errors import KnowbotError

DETERMINERS = {"the", "a", "an", "some", "any", "this", "that", "these", "those", "my", "your", "his", "her", "our",
               "their", "its", "one", "another", "every", "each", "all"}
CONJUNCTIONS = {"and", "or", ",", "&"}
# words that end a noun phrase's modifiers going left: prepositions, possessives, copulas, pronouns
STOP = DETERMINERS | {"to", "into", "in", "on", "at", "from", "of", "near", "by", "with", "for", "onto", "under",
                      "behind", "next", "close", "inside", "'s", "is", "are", "that", "which", "please", "me", "you",
                      "it", "them", "up", "down", "over", "towards", "toward", "beside", "around", "off", "out"}
PRO_HEADS = ("one", "ones")  # "the red one": the head is some object
PREPOSITIONS = STOP - DETERMINERS - {"'s", "is", "are", "please", "me", "you", "it", "them"}


@dataclass(frozen=True)
class ExtractedDescriptors:
    """ψ of one frame element: its tokens, the sensing descriptor instances (the modifiers of its
    head, in order), the head's span [start, end) in the tokens (None without a head), whether the
    lexicon knows the head, and the description left without the modifiers (what the knowledge base
    grounds: "the block near the door")."""
    element: str
    tokens: tuple[str, ...]
    modifiers: tuple[str, ...]
    head: tuple[int, int] | None
    head_known: bool
    description: tuple[str, ...]

    @property
    def head_words(self) -> str:
        return "" if self.head is None else " ".join(self.tokens[self.head[0]:self.head[1]])

    def to_dict(self) -> dict[str, Any]:
        return {"element": self.element, "text": " ".join(self.tokens), "modifiers": list(self.modifiers),
                "head": self.head_words, "head_known": self.head_known, "description": " ".join(self.description)}


class DescriptorExtractor:
    """ψ over the words of a lexicon (:class:`knowbot.language.Lexicon`).

    Example::

        psi = DescriptorExtractor(Lexicon.from_kb(kb))
        psi.extract("the big red and cylindric block").modifiers   # ('big', 'red', 'cylindric')
        psi.extract("the big red cylindric block").modifiers       # the same
    """

    def __init__(self, lexicon: Any) -> None:
        self.lexicon = lexicon

    def extract(self, element: Any, *, element_type: str = "") -> ExtractedDescriptors:
        """ψ of a frame element (a :class:`~knowbot.language.FrameElement` with its tokens in the
        utterance given as ``element.tokens``-less text, a text, or a list of tokens).
        \\raises KnowbotError: an empty element."""
        from knowbot.language import tokenize

        if isinstance(element, str):
            toks = tokenize(element)
        elif isinstance(element, (list, tuple)) and all(isinstance(t, str) for t in element):
            toks = [t.lower() for t in element]
        elif hasattr(element, "text") and hasattr(element, "type"):
            toks = tokenize(element.text)
            element_type = element_type or element.type
        else:
            raise KnowbotError(f"a frame element is a text or a list of words, not {type(element).__name__}",
                               field="element")
        if not toks:
            raise KnowbotError("the frame element is empty", field="element")
        head, known = self._head(toks)
        mods: list[int] = []
        if head is not None:
            k = head[0] - 1
            while k >= 0 and toks[k] not in STOP:
                if toks[k] not in CONJUNCTIONS:
                    mods.append(k)
                k -= 1
            mods.reverse()
            # "and" between two modifiers, or between the last modifier and the head, goes with them
            drop = set(mods) | {j for j in range(mods[0], head[0]) if toks[j] in CONJUNCTIONS} if mods else set()
        else:
            drop = set()
        desc = tuple(("object" if head and j == head[0] and t in PRO_HEADS else t)
                     for j, t in enumerate(toks) if j not in drop)
        return ExtractedDescriptors(element_type, tuple(toks), tuple(toks[j] for j in mods), head, known, desc)

    def _head(self, toks: Sequence[str]) -> tuple[tuple[int, int] | None, bool]:
        lx = self.lexicon
        for i, t in enumerate(toks):
            if t in PRO_HEADS and i > 0 and (i + 1 == len(toks) or toks[i + 1] in STOP):
                return (i, i + 1), True  # "the tall one": some object
            if t in STOP or t in CONJUNCTIONS:
                continue
            m = lx.match(list(toks), i)
            if m:
                n = m[0][0]
                # "bathroom sink": names in a row are a compound, the last one is the head
                j = i + n
                while j < len(toks) and toks[j] not in STOP and lx.match(list(toks), j):
                    j += lx.match(list(toks), j)[0][0]
                return (i, j), True
        # no name the lexicon knows: the last content word before the first preposition after a word
        last = None
        for i, t in enumerate(toks):
            if t in PREPOSITIONS and last is not None:
                break
            if t not in STOP and t not in CONJUNCTIONS:
                last = i
        return ((last, last + 1), False) if last is not None else (None, False)
