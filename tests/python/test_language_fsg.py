"""The JSGF -> minimal word automaton compiler (knowbot.language.fsg): the same language as
pocketsphinx's own conversion, far fewer transitions (the search's speed on each: bench/bench_speech.py)."""
from __future__ import annotations

import random

import numpy as np
import pytest

from knowbot.errors import KnowbotError
from knowbot.language.fsg import _parse, compile_jsgf
from knowbot.language.jsgf import command_grammar
from knowbot.language.speech import Recognizer, espeak_available, synthesize

SMALL = """#JSGF V1.0;
grammar small;
public <cmd> = [<polite>] (<go> | <bring> | stop) [please];
<polite> = please | could you [please];
<go> = (go | move) to <np> | go home;
<bring> = bring <np> to (<np> | me);
<np> = the [big | red] (kitchen | cup | coffee machine | coffee table) | luca;
"""


def _expand(expr, rules, rng: random.Random) -> list[str]:
    """A random sentence of a parsed expression, expanded independently of the automaton."""
    kind = expr[0]
    if kind == "word":
        return [expr[1]]
    if kind == "seq":
        return [w for e in expr[1] for w in _expand(e, rules, rng)]
    if kind == "alt":
        return _expand(rng.choice(expr[1]), rules, rng)
    if kind == "opt":
        return _expand(expr[1], rules, rng) if rng.random() < 0.5 else []
    if kind == "ref":
        return _expand(rules[expr[1]], rules, rng) if expr[1] != "NULL" else []
    raise AssertionError(kind)


def _walk(graph, rng: random.Random) -> list[str]:
    """A random sentence of the automaton: a walk from the start that stops at a final state."""
    out, s = [], graph.start
    nxt: dict[int, list] = {}
    for a, b, w in graph.arcs:
        nxt.setdefault(a, []).append((w, b))
    while True:
        if s in graph.finals and (s not in nxt or rng.random() < 0.3):
            return out
        w, s = rng.choice(nxt[s])
        out.append(w)


def _mutate(words: list[str], vocab: list[str], rng: random.Random) -> list[str]:
    w = list(words)
    k = rng.randrange(len(w) + 1)
    op = rng.choice(("drop", "insert", "swap"))
    if op == "drop" and w:
        del w[min(k, len(w) - 1)]
    elif op == "insert":
        w.insert(k, rng.choice(vocab))
    elif len(w) >= 2:
        i = rng.randrange(len(w) - 1)
        w[i], w[i + 1] = w[i + 1], w[i]
    return w


@pytest.mark.parametrize("jsgf", [SMALL, command_grammar()], ids=["small", "command"])
def test_same_language_as_pocketsphinx(jsgf):
    graph = compile_jsgf(jsgf)
    assert graph is not None
    theirs = Recognizer()._decoder.parse_jsgf(jsgf)
    rules, top = _parse(jsgf)
    rng = random.Random(7)
    vocab = sorted(graph.words)
    for _ in range(300):
        a = _expand(rules[top], rules, rng)        # a sentence of the grammar
        assert graph.accepts(a), a
        b = _walk(graph, rng)                        # a sentence of the automaton
        assert theirs.accept(" ".join(b)), b
        c = _mutate(a, vocab, rng)                   # most are not sentences: both must agree
        assert graph.accepts(c) == bool(theirs.accept(" ".join(c))), c


def test_small_grammar_details():
    g = compile_jsgf(SMALL)
    assert g.accepts("could you please bring the big coffee machine to me please")
    assert g.accepts("go home") and g.accepts(["stop"])
    assert not g.accepts("go to the") and not g.accepts("go to luca luca") and not g.accepts("")
    # deterministic: one arc per state and word
    assert len({(a, w) for a, _, w in g.arcs}) == len(g.arcs)
    start, final, trans = g.transitions(shared=False)
    assert final == g.n_states and all(len(t) == 3 for t in trans if t[1] == final)
    words = [t for t in trans if len(t) == 4]
    assert len(words) == len(g.arcs)
    for s in range(g.n_states):  # "uniform": a state's ways on share its probability
        ways = [t[2] for t in trans if t[0] == s]
        assert not ways or abs(sum(ways) - 1.0) < 1e-9
    assert all(t[2] == 1.0 for t in g.transitions("flat", shared=False)[2])
    assert all(t[2] == 1.0 for t in g.transitions("flat")[2])
    with pytest.raises(KnowbotError, match="weighting"):
        g.transitions("zipf")


def _network(start: int, final: int, trans: list[tuple]):
    """The best probability of a sentence on a network of word and null transitions, following one null
    transition at a time as pocketsphinx does (0.0 when the network does not generate it)."""
    word_arcs: dict[tuple[int, str], list] = {}
    null_arcs: dict[int, list] = {}
    for t in trans:
        if len(t) == 4:
            word_arcs.setdefault((t[0], t[3]), []).append((t[1], t[2]))
        else:
            null_arcs.setdefault(t[0], []).append((t[1], t[2]))

    def one_null(states: dict[int, float]) -> dict[int, float]:
        out = dict(states)
        for s, p in states.items():
            for d, q in null_arcs.get(s, ()):
                out[d] = max(out.get(d, 0.0), p * q)
        return out

    def walk(words: list[str]) -> float:
        states = one_null({start: 1.0})
        for w in words:
            nxt: dict[int, float] = {}
            for s, p in states.items():
                for d, q in word_arcs.get((s, w), ()):
                    nxt[d] = max(nxt.get(d, 0.0), p * q)
            states = one_null(nxt)
        return states.get(final, 0.0)
    return walk


@pytest.mark.parametrize("jsgf", [SMALL, command_grammar()], ids=["small", "command"])
def test_shared_arcs_keep_the_language_and_the_probabilities(jsgf):
    g = compile_jsgf(jsgf)
    plain, shared = g.transitions(shared=False), g.transitions()
    n_words = sum(len(t) == 4 for t in shared[2])
    assert n_words < len(g.arcs)
    if jsgf is not SMALL:  # the nouns after "the" and after "the red" are one copy: 108,000 -> 44,000
        assert n_words < 0.5 * len(g.arcs)
    # the null transitions are closed: pocketsphinx follows one per frame
    nulls = {(t[0], t[1]) for t in shared[2] if len(t) == 3}
    assert all((a, c) in nulls for a, b in nulls for b2, c in nulls if b == b2)
    rng = random.Random(11)
    rules, top = _parse(jsgf)
    vocab = sorted(g.words)
    walk_plain, walk_shared = _network(*plain), _network(*shared)
    for _ in range(200):
        a = _expand(rules[top], rules, rng)
        c = _mutate(a, vocab, rng)
        for sentence in (a, c):
            p_plain, p_shared = walk_plain(sentence), walk_shared(sentence)
            assert (p_plain > 0) == g.accepts(sentence) == (p_shared > 0), sentence
            assert p_shared == pytest.approx(p_plain, rel=1e-9), sentence
    # pocketsphinx reads the shared network as the same grammar
    r = Recognizer({"g": jsgf})
    fsg = r._decoder.create_fsg("check", *shared)
    for _ in range(100):
        a = _expand(rules[top], rules, rng)
        c = _mutate(a, vocab, rng)
        assert fsg.accept(" ".join(a)) and bool(fsg.accept(" ".join(c))) == g.accepts(c), c


def test_repeats_void_and_what_is_left_to_pocketsphinx():
    g = compile_jsgf("#JSGF V1.0; grammar r; public <a> = go (left | right)+ [<VOID> now] | wait <NULL> here*;")
    assert g.accepts("go left right left") and not g.accepts("go") and not g.accepts("go left now")
    assert g.accepts("wait") and g.accepts("wait here here")
    assert compile_jsgf("#JSGF V1.0; grammar w; public <a> = /0.8/ yes | /0.2/ no;") is None       # weights
    assert compile_jsgf("#JSGF V1.0; grammar r; public <a> = go <a> | stop;") is None              # recursion
    assert compile_jsgf("#JSGF V1.0; grammar v; public <a> = <VOID>;") is None                     # nothing
    # the recogniser falls back on pocketsphinx's conversion for them
    r = Recognizer({"w": "#JSGF V1.0; grammar w; public <a> = /0.8/ yes | /0.2/ no;"})
    assert r.accepts("yes") and not r.accepts("maybe")


def test_grammars_beyond_the_bounds_are_left_to_pocketsphinx(monkeypatch):
    import knowbot.language.fsg as fsg

    # (a|b)* a (a|b)^n determinises to 2^(n+1) states: past MAX_STATES the compiler gives up (it would
    # take minutes and gigabytes at n = 20)
    blowup = "#JSGF V1.0; grammar x; public <a> = (a | b)* a " + " ".join(["(a | b)"] * 20) + ";"
    assert compile_jsgf(blowup) is None
    monkeypatch.setattr(fsg, "MAX_STATES", 10)
    assert compile_jsgf("#JSGF V1.0; grammar x; public <a> = (a | b)* a (a | b) (a | b) (a | b);") is None
    monkeypatch.setattr(fsg, "MAX_STATES", 50_000)
    monkeypatch.setattr(fsg, "MAX_REFINEMENT", 100)  # a long chain needs as many rounds as it has words
    chain = "#JSGF V1.0; grammar c; public <a> = " + " ".join(["(a | b)"] * 60) + ";"
    assert compile_jsgf(chain) is None
    monkeypatch.setattr(fsg, "MAX_REFINEMENT", 5_000_000)
    assert compile_jsgf(chain) is not None


def test_several_public_rules_are_left_to_pocketsphinx():
    # pocketsphinx searches one of them, chosen by its hash table's order, not the file's
    two = "#JSGF V1.0; grammar t; public <b> = alpha; public <a> = beta;"
    assert compile_jsgf(two) is None
    r = Recognizer({"t": two})
    assert r.accepts("alpha") != r.accepts("beta")  # one rule, whichever pocketsphinx takes


def test_every_state_leads_to_a_final_state():
    g = compile_jsgf("#JSGF V1.0; grammar d; public <a> = go (home | there <VOID> | back) | stop [<VOID>];")
    assert g.accepts("go home") and g.accepts("go back") and g.accepts("stop") and not g.accepts("go there")
    back: dict[int, set[int]] = {}
    for src, dst, _w in g.arcs:
        back.setdefault(dst, set()).add(src)
    live, todo = set(g.finals), list(g.finals)
    while todo:
        for p in back.get(todo.pop(), ()):
            if p not in live:
                live.add(p)
                todo.append(p)
    assert all(src in live and dst in live for src, dst, _w in g.arcs)


def test_the_command_grammar_network_is_small():
    big = command_grammar()
    g = compile_jsgf(big)
    # pocketsphinx's conversion: about 33,000 states, 31,000 word and 583,000 null transitions
    theirs = Recognizer()._decoder.parse_jsgf(big)
    assert g.n_states < 3000 and len(g.arcs) < 150_000 and len(g.finals) < g.n_states
    assert theirs.accept("go to the kitchen") and g.accepts("go to the kitchen")


def test_recognizer_network_setting():
    r = Recognizer({"s": SMALL})
    assert r.network == "minimal" and r.accepts("go to the red cup please") and not r.accepts("go to red cup")
    p = Recognizer({"s": SMALL}, network="pocketsphinx")
    assert p.accepts("go to the red cup please") and not p.accepts("go to red cup")
    with pytest.raises(KnowbotError, match="network"):
        Recognizer(network="fast")
    with pytest.raises(KnowbotError, match="arc_weighting"):
        Recognizer(arc_weighting="zipf")


@pytest.mark.skipif(not espeak_available(), reason="espeak-ng is not installed: the test synthesises speech")
def test_both_networks_hear_a_command_on_the_command_grammar():
    """The minimal network and pocketsphinx's own conversion search the same language: both hear the
    command. Which is faster is measured by bench/bench_speech.py (``recognition_command_grammar_networks``),
    not here."""
    big = command_grammar()
    x = synthesize("find the fire extinguisher near the emergency door")
    x = np.concatenate([np.zeros(4000, np.int16), x, np.zeros(4000, np.int16)])
    for net in ("minimal", "pocketsphinx"):
        out = Recognizer({"c": big}, network=net).recognize(x)
        assert (out.text, out.rejected) == ("find the fire extinguisher near the emergency door", False), net


def test_corpus_commands_are_in_the_speech_grammar():
    """table-3.5 hears each corpus command on its context's speech grammar: a command outside it can never
    be heard word for word. The grammar opens with what the text parser skips ("hey robot", "now", "i want
    you to"); the one left has a Ground before its Sought_entity, an order the speech grammar does not take."""
    from knowbot.experiments.language import corpus_lexicon, load_corpus
    from knowbot.language.grammar import active_grammars
    from knowbot.language.jsgf import to_jsgf
    from knowbot.language.parse import tokenize

    commands = load_corpus()
    lexicon = corpus_lexicon(commands)
    graphs = {ctx: compile_jsgf(to_jsgf(lexicon, active_grammars([ctx] if ctx != "command" else []), name=ctx))
              for ctx in {c["context"] for c in commands}}
    outside = [c["text"] for c in commands if not graphs[c["context"]].accepts(" ".join(tokenize(c["text"])))]
    assert outside == ["search in the office for the laptop"]


def test_the_speech_grammar_spells_a_word_one_way():
    """"memorise" and "memorize" sound the same: the speech grammar keeps the dictionary's spelling, so the
    recogniser has no tie to break between them; the text parser still takes both."""
    from knowbot.language.jsgf import SPELLINGS, command_grammar
    from knowbot.language.parse import default_parser

    g = compile_jsgf(command_grammar())
    assert g.accepts("memorize this") and g.accepts("recognize this")
    assert not g.accepts("memorise this") and not g.accepts("recognise this")
    assert not set(SPELLINGS) & g.words
    for said in ("memorise this", "memorize this"):
        assert [f.name for f in default_parser().parse(said)][:1] == ["Memorize"]
