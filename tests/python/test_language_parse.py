"""Grammars, frames, the lexicon from the taxonomy, contexts, JSGF, and ``knowbot parse``."""
from __future__ import annotations

import json

import pytest

from knowbot.errors import KnowbotError
from knowbot.language import Parser, active_grammars, command_grammar, default_parser, tokenize
from knowbot.language.lexicon import Lexicon


@pytest.fixture(scope="module")
def p():
    return default_parser()


def frames(p, text, contexts=()):
    return [(f.name, [(e.type, e.text) for e in f.elements]) for f in p.parse(text, active_grammars(contexts))]


@pytest.mark.parametrize("text, want", [
    ("go to the kitchen", [("Motion", [("Goal", "to the kitchen")])]),
    ("robot, could you please go to the socket near the emergency door",
     [("Motion", [("Goal", "to the socket near the emergency door")])]),
    ("bring me the bottle", [("Bringing", [("Beneficiary", "me"), ("Theme", "the bottle")])]),
    ("take the book to the bedroom", [("Bringing", [("Theme", "the book"), ("Goal", "to the bedroom")])]),
    ("take the bottle near the fridge", [("Taking", [("Theme", "the bottle near the fridge")])]),
    ("find a bottle in the kitchen", [("Locating", [("Sought_entity", "a bottle"), ("Ground", "in the kitchen")])]),
    ("look for my phone", [("Locating", [("Sought_entity", "for my phone")])]),
    ("put the book on the table in the dining room",
     [("Placing", [("Theme", "the book"), ("Goal", "on the table in the dining room")])]),
    ("follow me slowly", [("Cotheme", [("Cotheme", "me"), ("Manner", "slowly")])]),
    ("turn on the light", [("Change_operational_state", [("Operational_state", "on"), ("Device", "the light")])]),
    ("turn left", [("Change_direction", [("Direction", "left")])]),
    ("close the door", [("Closure", [("Container_portal", "the door")])]),
    ("open the box", [("Closure", [("Containing_object", "the box")])]),
    ("look at me", [("Perception_active", [("Phenomenon", "at me")])]),
    ("get the phone and take it to the bathroom",
     [("Taking", [("Theme", "the phone")]), ("Bringing", [("Theme", "it"), ("Goal", "to the bathroom")])]),
    ("memorize", [("Memorize", [])]),
    ("forget the cabinet near the desk", [("Forget", [("Theme", "the cabinet near the desk")])]),
    ("go home", [("Home", [])]),
    ("come closer", [("Get_closer", [])]),
    ("stop", [("Stop", [])]),
    ("the book is on the table", [("Being_located", [("Theme", "the book"), ("Location", "on the table")])]),
])
def test_frames(p, text, want):
    assert frames(p, text) == want


def test_spans_and_heads(p):
    (f,) = p.parse("please bring the red cup to the kitchen")
    assert f.lexical_unit == "bring" and f.lu_span == (1, 1)
    theme = f.element("Theme")
    assert (theme.first, theme.last, theme.head, theme.text) == (2, 4, 4, "the red cup")
    d = f.to_dict()
    assert d["elements"][1] == {"type": "Goal", "text": "to the kitchen", "tokens": [5, 7], "head": 7}


def test_contexts_choose_the_grammars(p):
    assert active_grammars(["CCategorize"]) == ["command", "categorize"]
    assert active_grammars(["ctx.CConfirm", "CWhichPlace"]) == ["command", "confirm", "which_place"]
    assert frames(p, "yes") == []  # not a command
    assert frames(p, "yes", ["CConfirm"]) == [("Yes", [])]
    assert frames(p, "no remove it", ["CConfirm"]) == [("No", [])]
    assert frames(p, "this is the fire extinguisher", ["CCategorize"]) == [
        ("Being_in_category", [("Item", "this"), ("Category", "the fire extinguisher")])]
    assert frames(p, "the one close to the emergency door", ["CWhichPlace"]) == [
        ("Specification", [("Description", "the one close to the emergency door")])]
    assert frames(p, "any", ["CWhichPlace"]) == [("Any", [])]
    with pytest.raises(KnowbotError, match="no grammar"):
        p.parse("yes", ["chit-chat"])


def test_roles_accept_only_fitting_classes(p):
    # a room cannot be brought; a person is not a Goal but a Beneficiary
    assert frames(p, "carry the laptop to daniele") == [
        ("Bringing", [("Theme", "the laptop"), ("Beneficiary", "to daniele")])]
    assert frames(p, "bring the kitchen") == []


def test_lexicon_comes_from_the_taxonomy_and_grows(tmp_path):
    from knowbot.kb import KnowledgeBase

    dom = tmp_path / "d.yaml"
    dom.write_text("concepts:\n  - {name: Robotino, is_a: Robot, words: [festo robot]}\n")
    with KnowledgeBase([dom]) as kb:
        kb.add_instance("fridge_big", "Fridge", x=0.0, y=0.0)
        parser = Parser(Lexicon.from_kb(kb))
    assert frames(parser, "go to the festo robot") == [("Motion", [("Goal", "to the festo robot")])]
    assert frames(parser, "go to fridge big") == [("Motion", [("Goal", "to fridge big")])]
    assert parser.parse("follow the zorblax")[0].element("Cotheme").text == "the zorblax"  # unknown head
    assert parser.parse("go to the zorblax")[0].score < parser.parse("go to the kitchen")[0].score
    parser.learn("zorblax", concept="Fridge")
    assert parser.lexicon.match(["zorblax"], 0)[0][1].concepts == {"Fridge"}
    with pytest.raises(KnowbotError):
        parser.learn("", concept="Fridge")


def test_tokenize_and_bad_input(p):
    assert tokenize("Robot, go to John's desk!") == ["robot", "go", "to", "john", "'s", "desk"]
    assert p.parse("") == [] and p.parse("hello, how are you today") == []
    with pytest.raises(KnowbotError, match="at most"):
        p.parse("go " * 100)
    with pytest.raises(KnowbotError):
        p.parse(None)  # type: ignore[arg-type]


def test_jsgf_export(p):
    g = command_grammar()
    assert g.startswith("#JSGF V1.0;") and "public <utterance>" in g
    assert "socket" in g and "fire extinguisher" in g
    g2 = command_grammar(grammars=("command", "confirm"), known={"go", "to", "the", "kitchen", "yes"})
    assert "socket" not in g2 and "kitchen" in g2


def test_jsgf_loads_in_pocketsphinx():
    ps = pytest.importorskip("pocketsphinx", reason="pocketsphinx is not installed")
    import os

    dic = os.path.join(ps.get_model_path(), "en-us", "cmudict-en-us.dict")
    known = {line.split()[0] for line in open(dic, encoding="utf-8")}
    d = ps.Decoder(bestpath=False, logfn=os.devnull)
    d.add_jsgf_string("command", command_grammar(known=known))  # the whole lexicon: a few seconds
    small = Lexicon()
    for w, c in (("kitchen", "Area"), ("socket", "Object"), ("door", "StructuralElement"), ("luca", "Person")):
        small.add(w, concept=w.title(), classes={c} | ({"Object"} if c == "Person" else set()))
    for gs in (("command", "categorize"), ("command", "confirm"), ("command", "which_place")):
        d.add_jsgf_string("_".join(gs), command_grammar(small, grammars=gs, known=known))


def test_cli_parse(run_cli, tmp_path):
    rc, out, err = run_cli("parse", "go to the kitchen", "--json")
    assert rc == 0, err
    doc = json.loads(out)
    assert doc["frames"][0]["name"] == "Motion"
    assert doc["frames"][0]["elements"] == [{"type": "Goal", "text": "to the kitchen", "tokens": [1, 3], "head": 3}]
    rc, out, _ = run_cli("parse", "yes", "--context", "CConfirm")
    assert rc == 0 and out.strip() == "Yes(yes)"
    b = tmp_path / "b.txt"
    b.write_text("go to the kitchen\n\nbring me the cup\nhello there\n")
    rc, out, _ = run_cli("parse", "--batch", b, "--json")
    docs = [json.loads(line) for line in out.splitlines()]
    assert [len(d["frames"]) for d in docs] == [1, 1, 0] and rc == 0
    rc, _, err = run_cli("parse", "yes", "--context", "CNowhere")
    assert rc == 2 and "unknown context place" in err
    rc, _, err = run_cli("parse")
    assert rc == 2


def test_huric_experiment(shared_data):
    if not (shared_data / "nlu" / "huric-dev" / "en").is_dir():
        pytest.skip("../shared/data/nlu/huric-dev not found")
    from knowbot import experiments

    r = experiments.run("huric", data=shared_data)
    assert r.summary["frame F1"] >= 0.90 and r.summary["element F1"] >= 0.80


def test_table_3_5_text(tmp_path):
    from knowbot.experiments.language import load_corpus, table_3_5

    assert len(load_corpus()) >= 250
    r = table_3_5(tmp_path, None, speech=False)
    text = r.rows[0]
    assert text["input"] == "text" and text["action F1"] >= 95 and text["full command F1"] >= 85


def test_table_3_5_speech_lists_what_it_misheard(tmp_path):
    import json

    from knowbot.experiments.language import table_3_5
    from knowbot.language.speech import espeak_available

    if not espeak_available():
        pytest.skip("espeak-ng is not installed (apt-get install espeak-ng)")
    r = table_3_5(tmp_path, tmp_path, limit=30, speech_every=10, adapted=False,
                  speaker_independent=False, adapted_from_si=False)  # 3 commands, 4 conditions
    speech = {row["input"]: row["WER"] for row in r.rows if row["input"].startswith("speech")}
    assert len(speech) == 4
    path = tmp_path / "table-3.5-misheard.json"
    misheard = json.loads(path.read_text()) if path.exists() else []
    for m in misheard:
        assert m["input"] in speech and m["said"] != m["heard"]
    for row, w in speech.items():  # a row has misheard commands exactly when its WER is not 0
        assert (w > 0) == any(m["input"] == row for m in misheard), (row, w, misheard)


def test_table_3_5_speaker_independent_rows(tmp_path, monkeypatch):
    """The speaker-independent rows: a model adapted on other voices (here two, on 8 prompts, one noisy
    copy, to keep it quick), clean and for noise, each test voice heard with it and its accent; then the
    rows of that model adapted to each voice; a second run with the same ``out`` reuses every model,
    and makes again only what a changed model was the base of."""
    import knowbot.experiments.speech as sp
    import knowbot.language.adapt as ad
    from knowbot.experiments.language import table_3_5
    from knowbot.language.speech import espeak_available

    if not espeak_available() or ad.tools_missing():
        pytest.skip("needs espeak-ng and SphinxTrain's tools (make deps)")
    prompts = ad.enrollment_prompts()[:8]
    monkeypatch.setattr(ad, "enrollment_prompts", lambda path=None: prompts)
    monkeypatch.setattr(sp, "speaker_independent_voices", lambda *a, **k: ["en-029+m2", "en-gb-scotland+f2"])
    monkeypatch.setattr(sp, "NOISE_COPIES", 1)
    r = table_3_5(tmp_path, tmp_path, limit=20, speech_every=10, adapted=False)  # 2 commands
    rows = [row["input"] for row in r.rows if row["input"].startswith("speech")]
    assert rows[4:] == [f"speech {v} {n}, {kind}" for kind in ("speaker-independent", "adapted from speaker-independent")
                        for n in ("clean", "10 dB SNR") for v in ("en-us", "en-gb")]
    where = tmp_path / "enrolled"
    for noise, d in ((None, "speaker-independent"), (10.0, "speaker-independent-10dB")):
        m = ad.load_adapted(where / d)
        assert (m.accent, m.accents, m.noise_db, m.utterances) == \
            (None, ("en-029", "en-gb-scotland"), noise, 16 if noise is None else 32)
        for v in ("en-us", "en-gb"):  # each voice's enrollment on top of it
            a = ad.load_adapted(where / f"{v}{'' if noise is None else '-10dB'}-from-si")
            assert (a.base, a.accent, a.accents, a.noise_db, a.utterances) == \
                (str((where / d).resolve()), v, (), noise, 8 if noise is None else 16)
    assert not (where / "en-us").exists()  # adapted=False: no model adapted from pocketsphinx's
    assert any("en-029+m2, en-gb-scotland+f2" in n and "never en-us or en-gb" in n for n in r.notes)
    assert any(n.startswith("adapted from speaker-independent: ") for n in r.notes)

    def stamps() -> dict[str, int]:
        return {p.name: (p / ad.MANIFEST).stat().st_mtime_ns for p in where.iterdir()}

    import shutil

    before = stamps()
    shutil.rmtree(where / "speaker-independent")
    # made again by itself (as by `knowbot adapt --speaker-independent`): what was adapted from it is stale
    sp.experiment_models(where, ["speaker-independent"])
    after = stamps()
    assert {k for k in after if after[k] != before[k]} == {"speaker-independent"}
    r2 = table_3_5(tmp_path, tmp_path, limit=20, speech_every=10, adapted=False)
    again = stamps()
    assert {k for k in again if again[k] != after[k]} == {"en-us-from-si", "en-gb-from-si"}
    assert [row["input"] for row in r2.rows] == [row["input"] for row in r.rows]
    r3 = table_3_5(tmp_path, tmp_path, limit=20, speech_every=10, adapted=False)  # nothing to make again
    assert stamps() == again and r3.rows == r2.rows


def test_generalises_to_blind_commands(p):
    """80 HuRIC-style commands annotated without looking at the grammar (tests/python/data)."""
    from collections import Counter
    from pathlib import Path

    import yaml

    from knowbot.experiments.language import prf

    doc = yaml.safe_load((Path(__file__).parent / "data" / "huric_style_blind.yaml").read_text())
    F, E = Counter(), Counter()
    for c in doc["commands"]:
        pred = p.parse(c["text"].split())
        gn = Counter(f["name"] for f in c["frames"])
        pn = Counter(f.name for f in pred)
        tp = sum((gn & pn).values())
        F.update(tp=tp, fp=sum(pn.values()) - tp, fn=sum(gn.values()) - tp)
        ge = Counter((f["name"], e["type"], e["text"]) for f in c["frames"] for e in f["elements"])
        pe = Counter((f.name, e.type, e.text) for f in pred for e in f.elements)
        tp = sum((ge & pe).values())
        E.update(tp=tp, fp=sum(pe.values()) - tp, fn=sum(ge.values()) - tp)
    assert len(doc["commands"]) == 80
    assert prf(F["tp"], F["fp"], F["fn"])[2] >= 0.95
    assert prf(E["tp"], E["fp"], E["fn"])[2] >= 0.90


def _accepts(grammar: str):
    ps = pytest.importorskip("pocketsphinx", reason="pocketsphinx is not installed")
    import os

    fsg = ps.Decoder(lm=None, logfn=os.devnull).parse_jsgf(grammar)
    return lambda s: bool(fsg.accept(s))


def _small_lexicon() -> Lexicon:
    small = Lexicon()
    for w, c in (("kitchen", "Area"), ("cup", "Object"), ("door", "StructuralElement"), ("person", "Person")):
        small.add(w, concept=w.title(), classes={c} | ({"Object"} if c == "Person" else set()))
    small.add("luca", concept="Person", classes={"Object", "Person"}, proper=True)
    return small


def test_a_label_names_one_thing_and_speakable_names_are_letters():
    from knowbot.language.lexicon import is_speakable

    lx = _small_lexicon()
    lx.add("plant1", label="plant1", concept="Plant", classes={"Object"})
    lx.add("telly", label="tv1", concept="Television", classes={"Object"})
    assert ("plant1s",) not in lx.entries and ("tellies",) not in lx.entries and ("cups",) in lx.entries
    assert lx.spoken_names("plant1") == [] and lx.spoken_names("tv1") == ["telly"]
    assert all(is_speakable(t) for t in (("office", "one"), ("o'clock",), ("t-shirt",)))
    assert not any(is_speakable(t) for t in (("office1",), ("a", "1"), ("-",), ("'",), ("a+b",), ()))


def test_lexicon_proper_names_have_no_plural():
    lx = _small_lexicon()
    assert ("luca",) in lx.proper and ("lucas",) not in lx.entries
    assert ("cups",) in lx.entries and ("cup",) not in lx.proper
    assert ("maria",) in default_parser().lexicon.proper


def test_jsgf_noun_phrases_follow_english_determiners():
    # a common noun takes a determiner, a name or a pronoun none: an optional determiner everywhere let
    # the recogniser drop "the" or hear it as an adjective ("go to blue kitchen")
    accepts = _accepts(command_grammar(_small_lexicon(), grammars=("command",)))
    for s in ("go to the kitchen", "go to the big kitchen", "follow luca", "follow me", "follow that person",
              "bring the cup to luca", "bring it to the kitchen", "open the door"):
        assert accepts(s), s
    for s in ("go to kitchen", "go to blue kitchen", "follow the luca", "bring cup to the kitchen", "open door",
              "follow these"):
        assert not accepts(s), s


def test_jsgf_rule_needing_one_of_several_roles():
    # "take" is Bringing when it has a Goal or a Beneficiary: either one will do
    accepts = _accepts(command_grammar(_small_lexicon(), grammars=("command",)))
    for s in ("take the cup to the kitchen", "take luca the cup", "take the cup", "remember this"):
        assert accepts(s), s


def test_jsgf_takes_no_sentence_noise_makes_of_a_command():
    # in noise the search heard short words as others the grammar allowed: "navigate of the kitchen"
    # (an attached "of" phrase after a Motion with no Goal), "look the cup" ("look" without its "for"),
    # "this in the kitchen" (a bare pronoun as the answer to "what is this?", then an attached phrase)
    command = _accepts(command_grammar(_small_lexicon(), grammars=("command",)))
    categorize = _accepts(command_grammar(_small_lexicon(), grammars=("command", "categorize")))
    which = _accepts(command_grammar(_small_lexicon(), grammars=("command", "which_place")))
    for s in ("go to the kitchen", "go to the cup in the kitchen", "look for the cup", "look for the cup in the kitchen",
              "find the cup", "search the kitchen for the cup", "look at the door", "go to the cup near the door"):
        assert command(s), s
    for s in ("look here", "look around the kitchen", "watch the door", "search the kitchen"):
        assert command(s), s
    for s in ("go of the kitchen", "go to the cup of the kitchen", "look the cup", "look the cup in the kitchen",
              "look the kitchen for the cup", "look the door"):
        assert not command(s), s
    for s in ("this is the cup", "it is a cup", "a cup", "the cup", "luca", "the cup in the kitchen"):
        assert categorize(s), s
    for s in ("this", "it", "this in the kitchen", "it in the kitchen"):
        assert not categorize(s), s
    assert which("the one near the door") and which("the one in the kitchen")
