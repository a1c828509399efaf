"""The lexicon: the words of the knowledge base's taxonomy (classes, subclasses, synonyms), the labels of
the instances it knows, and people's names; it grows when the robot learns a label or a word."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable

# Classes a frame element can require: the three top classes of the taxonomy, and persons.
AREA, STRUCTURE, OBJECT, PERSON = "Area", "StructuralElement", "Object", "Person"

# Common first names (people are world knowledge; these let a command name someone not yet met).
NAMES = ("adam alex alice andrea anna ben bob carla carlo charlie chris daniel daniele david emma eva "
         "francesca francis frank george giulia giorgio grace hannah harry jack james jane jennifer john "
         "julia kate laura leo linda lisa luca lucy luigi marco maria mario mark martina mary matteo michael "
         "nick olivia paolo patricia paul peter robert robin roberto sara sarah skyler sofia steve tom "
         "vittorio william").split()


@dataclass
class Entry:
    """What a word sequence names: concepts with their classes, or instance labels."""
    concepts: set[str] = field(default_factory=set)
    classes: set[str] = field(default_factory=set)
    labels: set[str] = field(default_factory=set)


class Lexicon:
    """Word sequences (tuples of lower-case tokens) to what they name; the longest match wins.

    Build it from a knowledge base (:meth:`from_kb`); :meth:`add` adds a word the robot learned.
    The plural of every concept's name is an entry too (an instance's label names one thing: no plural).
    """

    def __init__(self) -> None:
        self.entries: dict[tuple[str, ...], Entry] = {}
        self.first: dict[str, int] = {}  # first word -> longest entry starting with it
        self.relations: dict[tuple[str, ...], str] = {}
        self.plural_forms: set[tuple[str, ...]] = set()
        self.proper: set[tuple[str, ...]] = set()
        """Proper names (people's first names, added with ``proper=True``): they take no determiner."""
        self.version = 0

    @classmethod
    def from_kb(cls, kb: Any, *, names: Iterable[str] = NAMES) -> Lexicon:
        lx = cls()
        doc = kb._call("lexicon")
        for word, concept, top, person in doc["names"]:
            classes = {top} if top else set()
            if person:
                classes.add(PERSON)
            lx.add(word, concept=concept, classes=classes)
        for word, label, concept in doc["labels"]:
            lx.add(word, label=label, concept=concept, classes=lx.classes_of_concept(concept))
        for name in names:
            lx.add(name, concept="Person", classes={OBJECT, PERSON}, proper=True)
        for words, rel in doc["relations"]:
            lx.relations[tuple(words.split())] = rel
        return lx

    def classes_of_concept(self, concept: str) -> set[str]:
        for e in self.entries.values():
            if concept in e.concepts and e.classes:
                return set(e.classes)
        return set()

    def add(self, words: str | Iterable[str], *, concept: str | None = None, label: str | None = None,
            classes: Iterable[str] = (), proper: bool = False) -> None:
        """Adds a name: of a concept (and its plural), or of an instance label (one thing: no plural);
        ``proper``: a proper name (a person's name: no plural, no determiner)."""
        toks = tuple(words.lower().split()) if isinstance(words, str) else tuple(words)
        if not toks:
            return
        forms = {toks}
        if proper:
            self.proper.add(toks)
        elif not toks[-1].endswith("s") and not label:
            plural = toks[:-1] + (_plural(toks[-1]),)
            forms.add(plural)
            if plural not in self.entries:
                self.plural_forms.add(plural)
        self.plural_forms.discard(toks)
        for t in forms:
            e = self.entries.setdefault(t, Entry())
            if concept:
                e.concepts.add(concept)
            if label:
                e.labels.add(label)
            e.classes.update(classes)
            self.first[t[0]] = max(self.first.get(t[0], 0), len(t))
        self.version += 1

    def match(self, tokens: list[str], i: int) -> list[tuple[int, Entry]]:
        """Entries starting at token i, longest first: (length, entry)."""
        if i >= len(tokens) or tokens[i] not in self.first:
            return []
        out = []
        for n in range(min(self.first[tokens[i]], len(tokens) - i), 0, -1):
            e = self.entries.get(tuple(tokens[i:i + n]))
            if e is not None:
                out.append((n, e))
        return out

    def words(self) -> set[str]:
        """Every single word of the lexicon (for the recogniser's dictionary)."""
        return {w for t in self.entries for w in t}

    def phrases(self, classes: Iterable[str] | None = None, *, plurals: bool = True) -> list[str]:
        """The names whose classes meet ``classes`` (all names without it), as texts; ``plurals=False``
        leaves out the plurals the lexicon made."""
        want = set(classes) if classes is not None else None
        return sorted(" ".join(t) for t, e in self.entries.items()
                      if (want is None or e.classes & want) and (plurals or t not in self.plural_forms))


    def spoken_names(self, label: str) -> list[str]:
        """The names of instance ``label`` a recogniser can hear (letters only: "lab one", not "lab1"
        or "lab 1"), plurals left out; the knowledge base spells a label's number
        (``number_words`` in prolog/world_knowledge.pl)."""
        return sorted(" ".join(t) for t, e in self.entries.items()
                      if label in e.labels and t not in self.plural_forms and is_speakable(t))


def is_speakable(tokens: Iterable[str]) -> bool:
    """Whether a name can be in a speech grammar: every word letters (with ' or -), no digits."""
    toks = tuple(tokens)
    return bool(toks) and all(any(c.isalpha() for c in w) and all(c.isalpha() or c in "'-" for c in w) for w in toks)


def _plural(w: str) -> str:
    if w.endswith(("s", "x", "z", "ch", "sh")):
        return w + "es"
    if w.endswith("y") and len(w) > 1 and w[-2] not in "aeiou":
        return w[:-1] + "ies"
    return w + "s"
