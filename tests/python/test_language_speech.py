"""Speech in and out: espeak-ng synthesis -> pocketsphinx recognition round trips, grammar switching,
run-time words, out-of-grammar rejection, endpointing, bad input, the CLI."""
from __future__ import annotations

import json
import wave
from pathlib import Path

import numpy as np
import pytest
from scipy.io import wavfile

from knowbot.cli import main
from knowbot.errors import KnowbotError
from knowbot.experiments.speech import add_noise, speech_run, wer
from knowbot.language.speech import (Recognizer, espeak_available, ipa_to_arpabet, jsgf_words, load_audio, pronounce,
                                     pronounce_many, sound_device_available, speak, split_utterances, synthesize, voices)

needs_espeak = pytest.mark.skipif(not espeak_available(),
                                  reason="espeak-ng is not installed (apt-get install espeak-ng): these tests "
                                         "synthesise the speech they recognise")

NAV = """#JSGF V1.0;
grammar nav;
public <cmd> = [please] (go | move) to the (kitchen | bathroom | office | corridor) | bring the (cup | book) to the (kitchen | office) | turn (left | right) | stop;
"""
ANSWER = """#JSGF V1.0;
grammar answer;
public <answer> = yes | no | (that is | it is) (right | wrong);
"""


@pytest.fixture(scope="module")
def rec() -> Recognizer:
    return Recognizer({"nav": NAV, "answer": ANSWER})


@pytest.fixture(scope="module")
def say():
    if not espeak_available():
        pytest.skip("espeak-ng is not installed (apt-get install espeak-ng)")
    cache: dict = {}

    def _say(text: str, voice: str = "en-us") -> np.ndarray:
        if (text, voice) not in cache:
            cache[text, voice] = synthesize(text, voice=voice)
        return cache[text, voice]
    return _say


# -- round trips and grammars --------------------------------------------------------------------

@needs_espeak
@pytest.mark.parametrize("voice", ["en-us", "en-gb"])
@pytest.mark.parametrize("text", ["go to the kitchen", "bring the cup to the office", "turn left"])
def test_round_trip(rec, say, text, voice):
    r = rec.recognize(say(text, voice), grammar="nav")
    assert (r.text, r.rejected) == (text, False), r.reason
    assert 0.5 <= r.confidence <= 1.0
    assert [w.text for w in r.words] == text.split()
    assert all(0 <= w.start < w.end <= r.seconds + 1e-6 for w in r.words)
    assert r.seconds == pytest.approx(len(say(text, voice)) / 16000)


@needs_espeak
def test_results_are_reproducible(rec, say):
    # a fresh front end for every utterance: the same audio scores the same whatever came before
    a, b = rec.recognize(say("go to the office"), grammar="nav"), rec.recognize(say("go to the office"), grammar="nav")
    assert (a.text, a.rejected) == (b.text, b.rejected)
    assert a.confidence == pytest.approx(b.confidence, abs=1e-9)
    assert Recognizer.margin(a.scores) == pytest.approx(Recognizer.margin(b.scores), abs=1e-9)


@needs_espeak
def test_grammar_switching(rec, say):
    rec.activate("answer")
    assert rec.active == "answer"
    assert rec.recognize(say("yes")).text == "yes"
    assert rec.recognize(say("that is wrong")).text == "that is wrong"
    # a grammar for one utterance does not change the active one
    assert rec.recognize(say("stop"), grammar="nav").text == "stop"
    assert rec.active == "answer"
    rec.activate("nav")
    assert rec.recognize(say("move to the bathroom")).text == "move to the bathroom"
    with pytest.raises(KnowbotError, match="no grammar 'nope'"):
        rec.activate("nope")


@needs_espeak
def test_add_word_at_run_time(say):
    r = Recognizer({"nav": NAV})
    assert r.pronunciation("quokka") is None
    phones = r.add_word("quokka")
    assert phones == r.pronunciation("quokka") and set(phones.split()) <= {"K", "W", "AA", "AO", "AH", "OW"}
    r.add_grammar("zoo", "#JSGF V1.0; grammar zoo; public <z> = (go | bring the cup) to the (quokka | kitchen);")
    assert r.active == "nav"  # adding does not switch
    out = r.recognize(say("go to the quokka"), grammar="zoo")
    assert (out.text, out.rejected) == ("go to the quokka", False)
    # a grammar's words missing from the dictionary are added with espeak-ng's pronunciation
    added = r.add_grammar("zoo2", "#JSGF V1.0; grammar zoo2; public <z> = go to the florbix;")
    assert added == ["florbix"] and r.added_words["florbix"]
    assert r.recognize(say("go to the florbix"), grammar="zoo2").text == "go to the florbix"


def test_add_word_errors(rec):
    with pytest.raises(KnowbotError, match="phones must be ARPAbet"):
        rec.add_word("blorp", "B L QQ P")
    with pytest.raises(KnowbotError, match="one token"):
        rec.add_word("two words", "T UW")
    with pytest.raises(KnowbotError, match="one token"):
        rec.add_word("", "T UW")
    assert rec.add_word("zorblat", "Z AO R B L AE T") == "Z AO R B L AE T"



def test_decoder_settings_are_the_ones_given():
    # pocketsphinx 5 reads the model's feat.params over the settings it is given (remove_noise, cmn...)
    g = {"a": "#JSGF V1.0; grammar a; public <a> = yes | no;"}
    r = Recognizer(g, remove_noise=False, cmn="live")
    assert r._decoder.config["remove_noise"] is False and r._decoder.config["cmn"] == "live"
    d = Recognizer(g)._decoder.config
    assert d["remove_noise"] is True and d["cmn"] == "batch"
    assert d["fsgusealtpron"] is False and abs(d["wip"] - 0.2) < 1e-9
    r2 = Recognizer(g, alt_pronunciations=True, word_penalty=0.65)
    assert r2._decoder.config["fsgusealtpron"] is True and abs(r2._decoder.config["wip"] - 0.65) < 1e-9
    with pytest.raises(KnowbotError, match="word_penalty"):
        Recognizer(g, word_penalty=0)
    # every senone scored (scores comparable across grammars), pip, topn, maxhmmpf as documented
    assert d["compallsen"] is True and abs(d["pip"] - 0.5) < 1e-9 and d["topn"] == 4 and d["maxhmmpf"] == 1500
    assert d["ds"] == 1
    # the phone loop: on the grammar pass's senone scores, written to a file of its own for each utterance
    r1 = Recognizer(g)
    here = Path(r1._decoder.config["senlogdir"])
    assert r1.loop_source == "scores" and r1._loop is None
    assert here.is_dir() and here.name.startswith("knowbot-senones-")
    del r1  # the directory goes with the recogniser
    import gc

    gc.collect()
    assert not here.exists()
    # or pocketsphinx's own, on its own decoder scoring only the senones it reaches (a speaker
    # adaptation's defaults: test_adapt.py)
    own = Recognizer(g, phone_loop="pocketsphinx")
    loop = own._loop.config
    assert own.loop_source == "pocketsphinx" and own._decoder.config["senlogdir"] is None
    assert loop["compallsen"] is False and loop["ds"] == 1 and loop["topn"] == 4 and loop["senlogdir"] is None
    r3 = Recognizer(g, phone_penalty=1.0, gaussians=8, max_hmms=10000, loop_downsampling=2)
    c3 = r3._decoder.config
    assert abs(c3["pip"] - 1.0) < 1e-9 and c3["topn"] == 8 and c3["maxhmmpf"] == 10000
    assert r3._loop.config["ds"] == 2 and r3._loop.config["topn"] == 8 and r3.loop_source == "pocketsphinx"
    assert r3.phone_loop is True and Recognizer(g, phone_loop=False).phone_loop is False
    assert Recognizer(g, phone_loop=False).loop_source is None
    with pytest.raises(KnowbotError, match="phone_penalty"):
        Recognizer(g, phone_penalty=2.0)
    with pytest.raises(KnowbotError, match="gaussians"):
        Recognizer(g, gaussians=0)
    for bad in ({"phone_penalty": "0.5"}, {"gaussians": "eight"}, {"max_hmms": 2.5}, {"max_hmms": 50},
                {"loop_downsampling": 0}, {"loop_downsampling": 5}, {"loop_downsampling": 1.5},
                {"phone_loop": "kaldi"}, {"phone_loop": 1.0}):
        with pytest.raises(KnowbotError, match=next(iter(bad))):
            Recognizer(g, **bad)

@needs_espeak
def test_pronounce_maps_espeak_to_arpabet():
    assert pronounce("kitchen") == "K IH CH AH N"
    assert pronounce("quokka") == "K W AA K AH"
    assert ipa_to_arpabet(["tʃ", "ˈɜː", "tʃ"]) == ["CH", "ER", "CH"]
    with pytest.raises(KnowbotError, match="no ARPAbet phone"):
        ipa_to_arpabet(["ǃ"])


@needs_espeak
def test_pronounce_many_is_pronounce_in_one_run():
    words = ["corridor", "near", "kitchen", "fire-extinguisher", "let's", "quokka"]
    for voice in ("en-us", "en-gb"):
        assert pronounce_many(words + ["'s", "two words", ""], voice) == {w: pronounce(w, voice) for w in words}
    assert pronounce_many(["near"], "en-gb") == {"near": "N IY AH"}  # non-rhotic
    assert pronounce_many([], "en-gb") == {}
    with pytest.raises(KnowbotError, match="voice does not exist"):
        pronounce_many(["near"], "xx-nowhere")


@needs_espeak
def test_an_accent_adds_its_pronunciations_as_parallel_arcs(say):
    """The dictionary's pronunciation of "zibbo" is made that of "kitchen": without an accent, espeak-ng's
    "go to the zibbo" (Z IH B OW) is heard as the grammar's other name "zebra"; the accent gives "zibbo" the
    voice's own pronunciation beside the dictionary's, and it is heard, as "zibbo", not "zibbo(2)"."""
    grammar = "#JSGF V1.0; grammar g; public <c> = go to the (zibbo | zebra);"
    heard = {}
    for accent in (None, "en-us"):
        r = Recognizer(accent=accent, threshold=0.0)
        r.add_word("zibbo", "K IH CH AH N")
        r.add_grammar("g", grammar)
        assert r.accent == accent and r.pronunciation("zibbo") == "K IH CH AH N"  # the dictionary's stays
        out = r.recognize(say("go to the zibbo"))
        heard[accent] = out.text
        if accent:
            assert r.accent_variants["zibbo"] == pronounce("zibbo") != "K IH CH AH N"
            assert "go" not in r.accent_variants  # the same in the dictionary: no second arc
            assert [w.text for w in out.words] == ["go", "to", "the", "zibbo"]
        else:
            assert r.accent_variants == {}
    assert heard == {None: "go to the zebra", "en-us": "go to the zibbo"}


@needs_espeak
def test_accent_settings():
    assert Recognizer().accent is None  # pocketsphinx's model has none
    r = Recognizer({"nav": NAV}, accent="en-gb")
    assert r.accent_variants["corridor"] == pronounce("corridor", "en-gb")
    assert "kitchen" not in r.accent_variants  # K IH CH AH N in both
    for bad in ("", 3, "en gb", "en-gb;x"):
        with pytest.raises(KnowbotError, match="not a voice name") as e:
            Recognizer(accent=bad)
        assert e.value.field == "accent"
    with pytest.raises(KnowbotError, match="accent 'xx-nowhere': .*voice does not exist.*accent=None") as e:
        Recognizer(accent="xx-nowhere")
    assert e.value.field == "accent"
    assert Recognizer(accent="gmw/en-GB-x-rp").accent == "gmw/en-GB-x-rp"  # a voice file's name
    # pocketsphinx's own conversion (a weighted grammar) takes the accent with the dictionary's alternatives,
    # for that grammar only: en-gb's "go to the corridor" is rejected without the accent, heard with it
    heard = {}
    for accent in (None, "en-gb"):
        w = Recognizer(accent=accent)
        w.add_grammar("weighted", "#JSGF V1.0; grammar w; public <c> = go to the (/2/ corridor | /1/ kitchen);")
        assert w._decoder.config["fsgusealtpron"] is False
        out = w.recognize(synthesize("go to the corridor", voice="en-gb"))
        heard[accent] = (out.text, out.rejected)
    assert heard == {None: ("go to the corridor", True), "en-gb": ("go to the corridor", False)}


@needs_espeak
def test_cli_listen_accent(tmp_path, capsys):
    (tmp_path / "g.jsgf").write_text(NAV)
    synthesize("go to the corridor", tmp_path / "c.wav", voice="en-gb")
    # en-gb's "corridor" is far from the dictionary's K AO R AH D ER: rejected without the accent (exit 1)
    for accent, rc, rejected in (("en-gb", 0, False), ("none", 1, True)):
        assert main(["listen", str(tmp_path / "c.wav"), "--jsgf", str(tmp_path / "g.jsgf"), "--accent", accent,
                     "--json"]) == rc
        doc = json.loads(capsys.readouterr().out)
        assert (doc["text"], doc["rejected"]) == ("go to the corridor", rejected)
    assert main(["listen", str(tmp_path / "c.wav"), "--jsgf", str(tmp_path / "g.jsgf"), "--accent", "xx-no"]) == 2
    assert "voice does not exist" in capsys.readouterr().err


# -- out-of-grammar rejection (its own test: a grammar search forces everything onto the grammar) ---

@needs_espeak
@pytest.mark.parametrize("voice", ["en-us", "en-gb"])
def test_out_of_grammar_speech_is_rejected(say, voice):
    r = Recognizer({"nav": NAV, "answer": ANSWER})
    for text in ("what is the weather like today", "tell me a joke", "the stock market fell sharply yesterday",
                 "i would like a cup of coffee"):
        out = r.recognize(say(text, voice))
        assert out.rejected, (text, out.text, out.confidence)
        assert out.reason.startswith("out of grammar")
        assert out.confidence < r.threshold


@needs_espeak
def test_threshold_is_the_users(say):
    lenient, strict = Recognizer({"nav": NAV}, threshold=0.0), Recognizer({"nav": NAV}, threshold=1.0)
    forced = lenient.recognize(say("bring the cup to the bathroom"))  # not a sentence of NAV
    assert not forced.rejected and forced.text  # forced onto the grammar
    assert strict.recognize(say("go to the kitchen")).rejected
    with pytest.raises(KnowbotError, match="threshold"):
        Recognizer({"nav": NAV}, threshold=2)


# -- endpointing ------------------------------------------------------------------------------------

@needs_espeak
def test_endpointing_two_utterances_in_one_file(tmp_path, say):
    gap = np.zeros(16000, np.int16)
    x = np.concatenate([gap[:4000], say("go to the kitchen"), gap, say("turn right", "en-gb"), gap[:8000]])
    path = tmp_path / "two.wav"
    wavfile.write(path, 16000, x)
    utts = split_utterances(path)
    assert len(utts) == 2
    assert utts[0].end < utts[1].start
    out = list(Recognizer({"nav": NAV}).recognize_stream(path))
    assert [o.text for o in out] == ["go to the kitchen", "turn right"]
    assert out[1].start == pytest.approx(utts[1].start)
    # the same as a live stream of small blocks
    blocks = (x[i:i + 1000] for i in range(0, len(x), 1000))
    assert [o.text for o in Recognizer({"nav": NAV}).recognize_stream(blocks)] == ["go to the kitchen", "turn right"]


def test_endpointing_silence_finds_nothing():
    assert split_utterances(np.zeros(32000, np.int16)) == []


# -- audio input and bad input ----------------------------------------------------------------------

@needs_espeak
@pytest.mark.parametrize("rate", [8000, 22050, 44100, 48000])
def test_other_sample_rates_are_resampled(tmp_path, say, rate):
    path = synthesize("go to the office", tmp_path / "a.wav", sample_rate=rate)
    with wave.open(str(path)) as w:
        assert w.getframerate() == rate
    r = Recognizer({"nav": NAV}).recognize(path)
    assert r.text == "go to the office" and not r.rejected


@needs_espeak
@pytest.mark.parametrize("kind", ["stereo", "uint8", "int32", "float32", "float-array", "bytes"])
def test_wav_formats(tmp_path, say, kind):
    x = say("turn left")
    path = tmp_path / "f.wav"
    f = x.astype(np.float32) / 32768.0
    data = {"stereo": np.stack([x, x], axis=1), "uint8": (x // 256 + 128).astype(np.uint8),
            "int32": x.astype(np.int32) << 16, "float32": f}.get(kind)
    if data is not None:
        wavfile.write(path, 16000, data)
        source = path
    elif kind == "float-array":
        source = f
    else:
        wavfile.write(path, 16000, x)
        source = path.read_bytes()
    r = Recognizer({"nav": NAV}).recognize(source)
    assert r.text == "turn left", kind


def test_numpy_input_needs_its_rate():
    x = (np.sin(np.arange(8000) / 5.0) * 8000).astype(np.int16)
    assert len(load_audio(x, sample_rate=8000)) == 16000
    with pytest.raises(KnowbotError, match="shape"):
        load_audio(np.zeros((2, 3, 4)))
    with pytest.raises(KnowbotError, match="NaN"):
        load_audio(np.array([0.0, np.nan]))
    with pytest.raises(KnowbotError, match="positive"):
        load_audio(x, sample_rate=0)


def test_bad_audio(tmp_path, rec):
    with pytest.raises(KnowbotError, match="empty"):
        rec.recognize(b"")
    with pytest.raises(KnowbotError, match="not a WAV file"):
        rec.recognize(b"ID3\x03 this is an mp3, honest")
    (tmp_path / "t.wav").write_text("hello, I am text")
    with pytest.raises(KnowbotError, match="not a WAV file") as e:
        rec.recognize(tmp_path / "t.wav")
    assert e.value.path == str(tmp_path / "t.wav")
    with pytest.raises(KnowbotError, match="no such audio file"):
        rec.recognize(tmp_path / "missing.wav")
    (tmp_path / "cut.wav").write_bytes(b"RIFF\x24\x00\x00\x00WAVEfmt ")
    with pytest.raises(KnowbotError, match="cannot read this WAV file"):
        rec.recognize(tmp_path / "cut.wav")
    with pytest.raises(KnowbotError, match="numpy array"):
        rec.recognize(12345)  # type: ignore[arg-type]


def test_empty_silent_short_and_long_audio_are_rejected(tmp_path, rec):
    wavfile.write(tmp_path / "empty.wav", 16000, np.zeros(0, np.int16))
    assert rec.recognize(tmp_path / "empty.wav").reason == "empty audio (no samples)"
    silent = rec.recognize(np.zeros(3 * 16000, np.int16))
    assert silent.rejected and silent.reason == "no speech (silence)" and silent.text == ""
    hiss = np.random.default_rng(0).normal(0, 20, 16000).astype(np.int16)
    assert rec.recognize(hiss).rejected
    assert "too short" in rec.recognize(np.ones(800, np.int16)).reason
    long = Recognizer({"nav": NAV}, max_seconds=5).recognize(np.zeros(6 * 16000, np.int16) + 1)
    assert long.rejected and "too long" in long.reason and "recognize_stream" in long.reason


def test_long_recording_is_streamed():
    # 90 s, longer than one utterance may be: the stream API goes through it in blocks
    rng = np.random.default_rng(1)
    x = np.zeros(90 * 16000, np.int16)
    x[40 * 16000:40 * 16000 + 8000] = (rng.normal(0, 3000, 8000)).astype(np.int16)
    out = list(Recognizer({"nav": NAV}).recognize_stream(x))
    assert len(out) <= 1 and all(o.start > 39 for o in out)


# -- JSGF checks (pocketsphinx aborts the process on some malformed grammars) -------------------------

@pytest.mark.parametrize("body, message", [
    ("public <a> = go to the kitchen | florbix /2/ (yes | no);", "must begin an alternative"),
    ("public <a> = /2/ go | stop;", "all must"),
    ("public <a> = go <b>;", "not defined"),
    ("public <a> = (go | stop;", "not closed"),
    ("<a> = go;", "no public rule"),
    ("public <a> = go;; stop;", "not a rule definition"),
    ("public <a> = go | ;", "empty alternative"),
    ('public <a> = "go there";', "quoted"),
    ("import <other.*>; public <a> = go;", "imports"),
    ("public <a> = go", "does not end with ';'"),
])
def test_bad_jsgf(rec, body, message):
    with pytest.raises(KnowbotError, match=message):
        rec.add_grammar("bad", f"#JSGF V1.0; grammar g; {body}")
    assert "bad" not in rec.grammars


def test_jsgf_words_and_weights():
    words = jsgf_words("#JSGF V1.0; grammar g; /* c */ public <a> = /3/ go [to] <b> {tag} | /1/ stop; <b> = the (x | y)+;")
    assert words == ["go", "to", "stop", "the", "x", "y"]
    r = Recognizer()
    r.add_grammar("w", "#JSGF V1.0; grammar g; public <a> = /0.7/ go to the kitchen | /0.3/ stop;")
    assert r.accepts("go to the kitchen") and not r.accepts("go to the garden")
    with pytest.raises(KnowbotError, match="no grammar"):
        Recognizer().recognize(np.zeros(16000, np.int16))
    with pytest.raises(KnowbotError, match="bad grammar name"):
        r.add_grammar("_phone_loop", NAV)


# -- synthesis -------------------------------------------------------------------------------------

@needs_espeak
def test_synthesize(tmp_path):
    p = synthesize("hello there", tmp_path / "h.wav", voice="en-us+f3", speed=200)
    rate, data = wavfile.read(p)
    assert rate == 16000 and data.dtype == np.int16 and len(data) > 8000
    x = synthesize("hello there", voice="en-gb")
    assert isinstance(x, np.ndarray) and x.dtype == np.int16
    assert {"en-us", "en-gb"} <= {v.name for v in voices("en")}
    assert "f3" in {v.name for v in voices(variants=True)}
    with pytest.raises(KnowbotError, match="voice"):
        synthesize("hello", voice="xx-nothing")
    with pytest.raises(KnowbotError, match="not a voice name"):
        synthesize("hello", voice="en; rm -rf /")
    with pytest.raises(KnowbotError, match="empty"):
        synthesize("   ")
    with pytest.raises(KnowbotError, match="speed"):
        synthesize("hello", speed=5)
    with pytest.raises(KnowbotError, match="cannot write"):
        synthesize("hello", tmp_path / "no" / "such" / "dir.wav")
    # text that looks like an option is spoken, not parsed
    assert len(synthesize("--help")) > 1000


@needs_espeak
@pytest.mark.skipif(sound_device_available(), reason="a sound device exists here")
def test_speak_without_a_device_says_so():
    with pytest.raises(KnowbotError, match="no sound device"):
        speak("hello")


# -- experiments' helpers ----------------------------------------------------------------------------

def test_wer():
    assert wer(["go to the kitchen"], ["go to the kitchen"]) == 0.0
    assert wer(["go to the kitchen", "stop"], ["go to kitchen now", ""]) == pytest.approx(3 / 5)
    with pytest.raises(KnowbotError):
        wer(["a"], [])
    with pytest.raises(KnowbotError):
        wer([""], [""])


def test_add_noise_snr():
    x = (np.sin(np.arange(16000) / 3.0) * 10000).astype(np.int16)
    y = add_noise(x, 10.0, seed=3)
    n = y.astype(float) - x
    assert 10 * np.log10(np.mean(x.astype(float) ** 2) / np.mean(n ** 2)) == pytest.approx(10.0, abs=0.3)
    assert np.array_equal(y, add_noise(x, 10.0, seed=3))


@needs_espeak
def test_speech_run():
    res = speech_run(["go to the kitchen", "turn left"], NAV, voices=("en-us",), noise_db=(None, 10), progress=None)
    assert [(r.reference, r.voice, r.noise_db) for r in res] == [
        ("go to the kitchen", "en-us", None), ("go to the kitchen", "en-us", 10),
        ("turn left", "en-us", None), ("turn left", "en-us", 10)]
    ref, voice, noise, hyp, conf, rejected = res[0]
    assert hyp == ref and not rejected and 0 <= conf <= 1
    assert wer([r.reference for r in res], [r.hypothesis for r in res]) <= 0.25


# -- the CLI ----------------------------------------------------------------------------------------

@needs_espeak
def test_cli_say_and_listen(tmp_path, capsys):
    wav, grammar = tmp_path / "cmd.wav", tmp_path / "nav.jsgf"
    grammar.write_text(NAV)
    assert main(["say", "bring the book to the kitchen", "-o", str(wav), "--voice", "en-gb", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["path"] == str(wav) and doc["seconds"] > 1
    assert main(["listen", str(wav), "--jsgf", str(grammar), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert {"text", "confidence", "rejected", "frames"} <= set(doc)
    assert (doc["text"], doc["rejected"]) == ("bring the book to the kitchen", False)
    assert isinstance(doc["frames"], list)
    assert main(["say", "what a lovely day it is", "-o", str(wav)]) == 0
    capsys.readouterr()
    assert main(["listen", str(wav), "--jsgf", str(grammar), "--json"]) == 1  # rejected
    doc = json.loads(capsys.readouterr().out)
    assert doc["rejected"] and doc["frames"] == [] and doc["reason"].startswith("out of grammar")
    assert main(["listen", str(wav), "--jsgf", str(grammar)]) == 1
    assert "rejected" in capsys.readouterr().out


def test_cli_bad_input(tmp_path, capsys):
    (tmp_path / "x.wav").write_text("not audio")
    (tmp_path / "g.jsgf").write_text(NAV)
    assert main(["listen", str(tmp_path / "x.wav"), "--jsgf", str(tmp_path / "g.jsgf")]) == 2
    assert "not a WAV file" in capsys.readouterr().err
    assert main(["listen", str(tmp_path / "x.wav"), "--jsgf", str(tmp_path / "none.jsgf")]) == 2
    assert main(["say"]) == 2


@needs_espeak
def test_a_feature_setting_changes_the_decoding():
    """The setting reaches the front end (the front end is rebuilt), not only the decoder's config."""
    g = {"a": "#JSGF V1.0; grammar a; public <a> = go to the kitchen | go to the office | go home;"}
    audio = synthesize("go to the kitchen")
    default = Recognizer(g).recognize(audio)
    other = Recognizer(g, remove_noise=False).recognize(audio)
    assert default.text == other.text == "go to the kitchen"
    assert abs(default.scores["score"] - other.scores["score"]) > 0.1  # without the rebuild: identical


@needs_espeak
def test_scores_do_not_depend_on_the_grammar_size(say):
    """The rejection margin is built on the grammar path's acoustic scores: the same words on the same
    audio must score the same on a one-sentence grammar and on the command grammar (they did not while
    pocketsphinx scaled each frame by the best of only the senones it had computed: glob -10 on the
    small grammar, -47 on the command grammar)."""
    from knowbot.language.jsgf import command_grammar

    x = say("find the fire extinguisher near the emergency door")
    big = Recognizer({"commands": command_grammar()}).recognize(x)
    assert big.text
    one = f"#JSGF V1.0; grammar one; public <s> = {big.text} | stop;"
    small = Recognizer({"one": one}).recognize(x)
    assert small.text == big.text
    assert abs(small.scores["glob"] - big.scores["glob"]) < 3.0, (small.scores, big.scores)
    assert abs(small.confidence - big.confidence) < 0.15


def test_steady_noise_is_rejected_on_the_command_grammar():
    """White noise has no frame above its own level: it is not heard as a command (on the command
    grammar it was "move" at confidence 0.99 once the margin weighed the per-frame score)."""
    from knowbot.language.jsgf import command_grammar

    r = Recognizer({"commands": command_grammar()})
    noise = np.random.default_rng(0).normal(0, 3000, 16000).astype(np.int16)
    out = r.recognize(noise)
    assert out.rejected and out.reason.startswith("out of grammar") and "noise" in out.reason


@needs_espeak
def test_without_the_phone_loop_scores_are_the_paths_own(say):
    with_loop = Recognizer({"nav": NAV}).recognize(say("turn left"))
    alone = Recognizer({"nav": NAV}, phone_loop=False).recognize(say("turn left"))
    assert with_loop.text == alone.text == "turn left"
    assert alone.scores["glob"] == alone.scores["score"]          # nothing subtracted
    assert with_loop.scores["glob"] > with_loop.scores["score"]   # the phone loop scores below zero
    assert with_loop.scores["score"] == pytest.approx(alone.scores["score"])


def test_rejection_summary_takes_the_noisy_rows_margin_for_their_oracle():
    # the rejection experiment's summary of one grammar x model block, on made-up measurements: the clean
    # rows' oracle threshold is of the clean margin, the noisy rows' of the margin for noise
    from knowbot.experiments.speech import _block, _Case
    from knowbot.language.speech import Recognition

    def case(group, snr, glob, words, rejected=False):
        scores = {"score": 0.0, "glob": glob, "absorbed": 0.0, "words": words, "worst": 0.0}
        return _Case("go to the kitchen", group, "en-us", snr,
                     Recognition("go to the kitchen", 0.9, rejected, (), 1.0, scores=scores))

    clean_w = {"glob": 0.0, "words": 1.0}   # separates by "words"
    noisy_w = {"glob": 1.0, "words": 0.0}   # separates by "glob"
    cases = [case("in grammar", snr, g, w) for snr in (None, 10) for g, w in ((0, 10), (10, 0))] * 10
    cases += [case("chit-chat", None, 10, -10, rejected=True)] * 10   # words low, glob high: clean margin rejects
    cases += [case("chit-chat", 10, -10, 10)] * 10                    # glob low, words high: noisy margin rejects
    summary: dict = {}
    _block(cases, "sample", "adapted", [], summary, "", clean_w, noisy_w)
    key = "OOG rejected % at the oracle threshold ({}; 5 % in-grammar rejected)"
    assert summary[key.format("clean")] == 100.0 and summary[key.format("10 dB")] == 100.0
    assert summary["OOG rejected % (clean)"] == 100.0 and summary["OOG rejected % (10 dB)"] == 0.0
    summary = {}
    _block(cases, "sample", "adapted", [], summary, "", clean_w, clean_w)  # the clean margin on the noisy rows
    assert summary[key.format("10 dB")] == 0.0


def test_loud_frames_follow_each_frames_mean_square():
    """_loud_frames computes every frame's power from running sums: the same decisions as the mean square
    of each 25 ms window, a short last window and frames past the end (power 0) included."""
    from knowbot.language.speech import _loud_frames

    def by_frame(x: np.ndarray, n: int) -> np.ndarray:
        f = x.astype(np.float64)
        power = np.array([np.mean(f[k * 160:k * 160 + 400] ** 2) if k * 160 < len(f) else 0.0 for k in range(n)])
        if not power.any():
            return np.zeros(n, bool)
        return (power > 4.0 * np.percentile(power, 10)) & (power > np.percentile(power, 95) * 1e-4)

    rng = np.random.default_rng(7)
    burst = np.zeros(16000, np.int16)
    burst[5000:9000] = (rng.standard_normal(4000) * 8000).astype(np.int16)
    burst[:5000] = (rng.standard_normal(5000) * 20).astype(np.int16)
    full = np.full(1000, 32767, np.int16)
    for x in (burst, burst[:4555], full, np.zeros(800, np.int16), np.zeros(0, np.int16)):
        for n in (len(x) // 160 + 1, len(x) // 160 + 4, max(1, len(x) // 160 - 2)):
            assert np.array_equal(_loud_frames(x, n), by_frame(x, n)), (len(x), n)
    assert _loud_frames(burst, 101)[40:50].all() and not _loud_frames(burst, 101)[:20].any()


@needs_espeak
def test_rejection_experiment_has_a_block_for_every_model(tmp_path, monkeypatch):
    """The rejection experiment on a few sentences with small adaptations (8 prompts, two speakers for
    the speaker-independent model, one noisy copy): rows for pocketsphinx's model and for each adapted
    one, clean and at 10 dB on the sample grammar, clean on the command grammar; the models adapted from
    the speaker-independent one have it as their base."""
    import knowbot.experiments.language as lang
    import knowbot.experiments.speech as sp
    import knowbot.language.adapt as ad

    if ad.tools_missing():
        pytest.skip("needs SphinxTrain's tools (make deps)")
    sentences = sp.load_sentences()
    small = {"grammar": sentences["grammar"],
             "test": {"in_grammar": sentences["test"]["in_grammar"][:2],
                      "out_of_grammar": {k: v[:1] for k, v in sentences["test"]["out_of_grammar"].items()}}}
    monkeypatch.setattr(sp, "load_sentences", lambda path=None: small)
    corpus = lang.load_corpus()
    monkeypatch.setattr(lang, "load_corpus", lambda path=None: [c for c in corpus if c["context"] == "command"][:2])
    prompts = ad.enrollment_prompts()[:8]
    monkeypatch.setattr(ad, "enrollment_prompts", lambda path=None: prompts)
    monkeypatch.setattr(sp, "speaker_independent_voices", lambda *a, **k: ["en-029+m2", "en-gb-scotland+f2"])
    monkeypatch.setattr(sp, "NOISE_COPIES", 1)
    r = sp.rejection(tmp_path, tmp_path)
    blocks = {(row["grammar"], row["model"], row["noise"]) for row in r.rows}
    assert blocks == {(g, m, n) for m in ("pocketsphinx", *sp.MODEL_KINDS)
                      for g, n in (("sample", "clean"), ("sample", "white 10 dB"), ("command", "clean"))}
    for kind in sp.MODEL_KINDS:
        assert f"{kind}: OOG rejected % (clean)" in r.summary
        assert f"command grammar: {kind}: OOG rejected % (clean)" in r.summary
    where = tmp_path / "enrolled"
    for v in sp.VOICES:
        assert ad.load_adapted(where / f"{v}-10dB-from-si").base == str((where / "speaker-independent-10dB").resolve())
        assert ad.load_adapted(where / f"{v}-from-si").base == str((where / "speaker-independent").resolve())
    assert any(n.startswith("adapted from speaker-independent: ") for n in r.notes)
    # one speaker's enrollment on a model of many: the adapted models' margins, as the experiment judged it
    from knowbot.language import speech

    for d, offset in ((f"{sp.VOICES[0]}-from-si", speech.ADAPTED_MARGIN_OFFSET),
                      (f"{sp.VOICES[0]}-10dB-from-si", speech.ADAPTED_NOISY_MARGIN_OFFSET),
                      ("speaker-independent-10dB", speech.SI_NOISY_MARGIN_OFFSET)):
        assert speech.Recognizer(model=where / d).margin_offset == offset, d
