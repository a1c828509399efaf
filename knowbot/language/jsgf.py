"""JSGF export of the grammars, for the speech recogniser (pocketsphinx's JSGF search).

Each frame rule becomes a JSGF rule: its lexical units, then its roles in order (optional, except the
first role it needs); a noun phrase is ``determiner [adjective] noun`` or a proper name or pronoun, with the names of
the classes the role accepts, taken from the lexicon (singular names), and one attached phrase at the end
of the utterance ("the socket near the door"): pocketsphinx expands every rule reference, so the network
stays small. The recogniser's text is then parsed by the text parser, which
gives the frames.
"""
from __future__ import annotations

import re
from typing import Iterable

from knowbot.language.grammar import GRAMMARS, MANNER as MANNER_WORDS, FrameRule, Grammar, Role
from knowbot.language.lexicon import AREA, OBJECT, PERSON, STRUCTURE, Lexicon
from knowbot.language.parse import ADJECTIVES, COLOURS, POLITE as PARSER_POLITE, PRONOUNS

_WORD = re.compile(r"^[a-z][a-z0-9'-]*$")
# few determiners (no "these", "those", "some", ...): each one more lets the search swap short words;
# "this" and "that" are determiners too ("take this cup"), and pronouns on their own ("take this")
DETERMINERS = ("the", "a", "an", "my", "this", "that")
NOT_SPOKEN = ("these", "those")
"""Pronouns of the text parser left out of the speech grammar's noun phrases: plural, as the grammar's
names are singular (on espeak-ng speech they took the place of "this")."""
ATTACH = ("near", "next to", "close to", "in", "on", "at", "behind", "in front of", "on the left of",
          "on the right of", "to the left of", "to the right of", "beside", "under", "far from",
          "nearest to", "closest to")
"""Prepositions of the phrase attached at the end of an utterance ("the socket near the door"). Not
"of": the attached phrase follows any rule, so "of" let noisy speech turn "navigate to the living room"
into "navigate of the living room"."""
NOT_ALONE = ("this", "that", "it")
"""Pronouns a rule without a lexical unit does not take on their own: the answer "a plant" is a noun
phrase, "this" alone says nothing (in noise "this is the microwave" was heard as "this | in the
microwave", the pronoun and an attached phrase)."""
PREPOSITION_VERBS = ("look",)
"""Lexical units that take no bare noun phrase: their object needs its preposition ("look for the keys",
"look at the door", never "look the keys"; "look here" and "look there" still), where the rule's other
units take it without ("find the keys", "watch the door")."""
SPELLINGS = {"memorise": "memorize", "recognise": "recognize"}
"""Spellings of one word that the ear cannot tell apart: the speech grammar keeps only the dictionary's
(American) one, so the recogniser has no tie to break between them (with both, one spoken tour heard
every "memorize" as "memorise"); the text parser takes both."""
ADDRESS = ("hey robot", "robot", "hey", "ok", "okay", "so", "now", "please", "robot please", "please robot")
"""How an utterance may open before the request itself ("hey robot", "now"), each alone or before one
of :data:`REQUESTS` ("robot could you please ...")."""
REQUESTS = tuple(" ".join(p) for p in PARSER_POLITE if " ".join(p) not in ADDRESS)
"""The text parser's polite openings other than :data:`ADDRESS` ("could you please", "i want you to"):
the speech grammar hears what the parser understands."""


def _spelled(phrase: str) -> str:
    """The phrase in the speech grammar's spelling (:data:`SPELLINGS`)."""
    return " ".join(SPELLINGS.get(w, w) for w in phrase.split())


def _alt(items: Iterable[str], known: set[str] | None = None) -> str:
    items = sorted({i for i in items if i and all(_WORD.match(w) and (known is None or w in known)
                                                  for w in i.split())})
    return "(" + " | ".join(items) + ")" if items else "<VOID>"


def _classes(role: Role) -> tuple[str, ...]:
    cl = role.classes if role.classes is not None else {AREA, OBJECT, STRUCTURE, PERSON}
    return tuple(sorted(cl))


def to_jsgf(lexicon: Lexicon, grammars: Iterable[str] = ("command",), *, name: str | None = None,
            grammar: Grammar | None = None, known: set[str] | None = None) -> str:
    """One JSGF grammar for the rules of the given grammar sets; its public rule is ``<utterance>``.
    ``known``: the recogniser's words; names with other words are left out."""
    gs = tuple(grammars)
    for g in gs:
        if g not in GRAMMARS:
            from knowbot.errors import KnowbotError

            raise KnowbotError(f"no grammar {g!r} (grammars: {', '.join(GRAMMARS)})", field="grammar")
    rules = (grammar or Grammar()).active(gs)
    name = name or "_".join(gs)
    lines = ["#JSGF V1.0;", f"grammar {name};", ""]
    # common nouns take a determiner ("go to the kitchen", never "go to kitchen"); names and pronouns
    # take none: an optional determiner everywhere let "the" vanish or turn into an adjective
    nouns, names = {}, {}
    alone: dict[str, str] = {}
    for c in (AREA, OBJECT, STRUCTURE, PERSON):
        bare = [p for p in lexicon.phrases([c], plurals=False)
                if tuple(p.split()) in lexicon.proper or p in PRONOUNS]
        nouns[c] = _alt(set(lexicon.phrases([c], plurals=False)) - set(bare), known)
        spoken = set(bare) | {p for p, cl in PRONOUNS.items() if c in cl and p not in NOT_SPOKEN}
        names[c] = _alt(spoken, known)
        alone[c] = _alt(spoken - set(NOT_ALONE), known)
    for c in nouns:
        lines.append(f"<noun_{c.lower()}> = {nouns[c]};")
        if names[c] != "<VOID>":
            lines.append(f"<name_{c.lower()}> = {names[c]};")
        if alone[c] != "<VOID>":
            lines.append(f"<alone_{c.lower()}> = {alone[c]};")
    lines.append(f"<det> = {_alt(DETERMINERS, known)};")
    lines.append(f"<adj> = {_alt(sorted(set(COLOURS) | {'big', 'small', 'large', 'little', 'tall', 'nearest', 'closest'}), known)};")
    all_classes = (AREA, OBJECT, STRUCTURE, PERSON)
    lines.append(f"<attach> = {_alt(ATTACH, known)} {_np_body(all_classes, names)};")
    used_np: set[tuple[tuple[str, ...], bool]] = set()
    bodies = []
    variants = []
    for rule in rules:
        lus = [lu for lu in rule.lus if lu]
        lus = [lu for lu in lus if _spelled(lu) == lu or _spelled(lu) not in lus]
        strict = [lu for lu in lus if lu in PREPOSITION_VERBS] if any(r.kind == "np|pp" for r in rule.roles) else []
        if strict and len(strict) < len(lus):
            variants += [(rule, [lu for lu in lus if lu not in strict], False), (rule, strict, True)]
        else:
            variants.append((rule, lus, bool(strict)))
    for k, (rule, lus, needs_prep) in enumerate(variants):
        parts = [_alt(lus, known)] if lus else []
        # a rule without a lexical unit (the answer "a plant", "the one near the door") takes no NOT_ALONE
        pronouns = bool(lus) or rule.copula
        # one needed role is required; with several ("Goal" or "Beneficiary") any one will do, so none is
        needed = next((r for r in rule.roles if r.name in rule.needs and r.kind != "agent"), None) \
            if len(rule.needs) == 1 else None
        start_roles = [r for r in rule.roles if r.kind != "agent"]
        if rule.copula and start_roles:
            subj = start_roles[0]
            used_np.add((_classes(subj), True))
            parts = [f"(<np_{'_'.join(c.lower() for c in _classes(subj))}> | this | it)"] + parts
            start_roles = start_roles[1:]
        if any(r.kind == "adv" for r in start_roles):  # "walk slowly to the kitchen" and "walk to the kitchen slowly"
            parts.append(f"[{_alt(MANNER_WORDS, known)}]")
        if needs_prep:  # no bare object either ("look the kitchen for the cup")
            start_roles = [r for r in start_roles if r.kind != "np"]
        for role in start_roles:
            item = _role(role, used_np, known, pronouns=pronouns, needs_prep=needs_prep)
            parts.append(item if role is needed else f"[{item}]")
        rname = f"r{k}_{rule.frame.lower()}"
        lines.append(f"<{rname}> = {' '.join(parts) if parts else '<VOID>'};")
        bodies.append(f"<{rname}>")
    for cls, with_pronouns in sorted(used_np):
        key = "_".join(c.lower() for c in cls)
        if with_pronouns:
            lines.append(f"<np_{key}> = {_np_body(cls, names)};")
        else:
            lines.append(f"<npalone_{key}> = {_np_body(cls, alone, 'alone')};")
    address, requests = _alt(ADDRESS, known), _alt(REQUESTS, known)
    lines.append(f"<polite> = ({address} [{requests}]) | {requests};" if requests != "<VOID>" else
                 f"<polite> = {address};")
    # pocketsphinx expands every rule reference: one attached phrase at the end of the utterance keeps
    # the grammar's network small ("go to the socket | near the emergency door")
    lines.append("public <utterance> = [<polite>] (" + " | ".join(bodies) + ") [<attach>] [please];")
    return "\n".join(lines) + "\n"


def _np_body(classes: Iterable[str], names: dict[str, str], rule: str = "name") -> str:
    """A noun phrase of these classes: a determiner, an optional adjective and a common noun, or a name
    (``rule``: ``name``, names and pronouns; ``alone``, without :data:`NOT_ALONE`)."""
    cls = tuple(classes)
    common = "<det> [<adj>] (" + " | ".join(f"<noun_{c.lower()}>" for c in cls) + ")"
    proper = [f"<{rule}_{c.lower()}>" for c in cls if names.get(c, "<VOID>") != "<VOID>"]
    return f"(({common}) | " + " | ".join(proper) + ")" if proper else f"({common})"


def _role(role: Role, used_np: set, known: set[str] | None, *, pronouns: bool = True,
          needs_prep: bool = False) -> str:
    """A role's words: ``pronouns``: its noun phrase may be a pronoun; ``needs_prep``: an ``np|pp``
    role takes its preposition (after :data:`PREPOSITION_VERBS`)."""
    if role.kind in ("adv", "part"):
        return _alt(role.words, known)
    cls = _classes(role)
    used_np.add((cls, pronouns))
    np = f"<{'np' if pronouns else 'npalone'}_{'_'.join(c.lower() for c in cls)}>"
    if role.kind == "np":
        return np if role.name not in ("Beneficiary", "Recipient") else f"(me | us | him | her | {np})"
    preps = _alt(role.preps, known)
    if role.kind == "np|pp" and not needs_prep:
        return f"([{preps}] {np})"
    if role.kind == "np|pp" and AREA in cls and _alt(("here", "there"), known) != "<VOID>":
        return f"(({preps} {np}) | {_alt(('here', 'there'), known)})"  # "look here"
    return f"({preps} {np})"


def command_grammar(lexicon: Lexicon | None = None, grammars: Iterable[str] = ("command",),
                    known: set[str] | None = None) -> str:
    """The JSGF of the command grammar (and any context grammars), on the default domain's lexicon;
    ``known``: only names made of these words (the recogniser's dictionary)."""
    if lexicon is None:
        from knowbot.language.parse import default_parser

        lexicon = default_parser().lexicon
    return to_jsgf(lexicon, grammars, known=known)
