"""Speaker adaptation (knowbot.language.adapt, ``knowbot adapt``): SphinxTrain's file formats, a MAP and an
MLLR adaptation on synthetic speakers (espeak-ng), recognition with the adapted model, bad input, the CLI.

The adaptations run SphinxTrain's real tools (``sphinx_fe``, ``bw``, ``map_adapt``, ``mllr_solve``) on few
prompts (20 to 40; ``knowbot adapt`` reads 150) to keep the file quick."""
from __future__ import annotations

import json
import re
import struct
from pathlib import Path

import numpy as np
import pytest

from knowbot.cli import main
from knowbot.errors import KnowbotError
from knowbot.experiments.speech import _utterance_audio
from knowbot.language.adapt import (MANIFEST, AdaptedModel, adapt, default_model, enrollment_prompts, load_adapted,
                                    model_settings, read_sendump, tools_missing, write_s3)
from knowbot.language.speech import Recognizer, espeak_available, write_wav

needs_espeak = pytest.mark.skipif(not espeak_available(),
                                  reason="espeak-ng is not installed (apt-get install espeak-ng): these tests "
                                         "synthesise the speakers they adapt to")
needs_tools = pytest.mark.skipif(bool(tools_missing()),
                                 reason=f"speaker adaptation needs Debian's {', '.join(tools_missing())} "
                                        "(make deps installs them)")

PROMPTS = enrollment_prompts()

# The sample grammar of the rejection experiment (knowbot/experiments/data/speech_rejection.yaml), fixed here.
GRAMMAR = """#JSGF V1.0;
grammar commands;
public <command> = [<polite>] (<motion> | <bringing> | <locating> | <control> | <answer> | <category>) [please];
<polite> = please | robot | could you [please] | can you [please];
<place> = the (kitchen | bathroom | corridor | office | lab | printer room | dining room);
<object> = the (cup | book | bottle | socket | fire extinguisher | emergency door | door | window | table | chair);
<thing> = <place> | <object>;
<motion> = (go | move | walk) to <thing> | (go | get) (near | close) to <object>;
<bringing> = (bring | take) <object> to (<place> | me);
<locating> = (find | look for | search for) <object>;
<control> = stop | come back home | turn (left | right | around) | follow me | memorize this | forget <object>;
<answer> = yes | no | (that is | it is) (right | wrong);
<category> = this is <object> | here is <place>;
"""
# Held-out commands (test and dev sentences of that experiment, none an enrollment prompt): the first six are
# all the in-grammar sentences of its first 60 that the unadapted model gets wrong in en-gb (54 of 60 right;
# adapted on 20 or 40 prompts, MAP: 60 of 60), the last six some it gets right.
HELD_OUT = ["can you go to the corridor", "robot take the fire extinguisher to the corridor", "search for the socket",
            "can you find the door", "walk to the corridor", "search for the window please",
            "go to the lab", "bring the book to the office", "turn right", "follow me please", "find the bottle",
            "take the bottle to the lab"]


@pytest.fixture(scope="module")
def speak():
    if not espeak_available():
        pytest.skip("espeak-ng is not installed (apt-get install espeak-ng)")
    cache: dict = {}

    def _speak(text: str, voice: str = "en-gb") -> np.ndarray:
        if (text, voice) not in cache:
            cache[text, voice] = _utterance_audio(text, voice)  # 0.25 s of silence either side, as the experiments
        return cache[text, voice]
    return _speak


@pytest.fixture(scope="module")
def gb_model(tmp_path_factory, speak) -> tuple[Path, AdaptedModel]:
    """MAP adaptation on the first 40 enrollment prompts read by espeak-ng's en-gb voice."""
    if tools_missing():
        pytest.skip(f"speaker adaptation needs Debian's {', '.join(tools_missing())} (make deps installs them)")
    out = tmp_path_factory.mktemp("adapt") / "en-gb"
    m = adapt([(speak(t), t) for t in PROMPTS[:40]], out, voice="en-gb", progress=False)
    return out, m


# -- Sphinx-III files -----------------------------------------------------------------------------------

def _checksum(words: np.ndarray) -> int:
    """SphinxTrain's checksum (sphinxbase bio.c): rotate left by 20 bits, add the next 32-bit word."""
    chk = 0
    for v in words.tolist():
        chk = (((chk << 20) | (chk >> 12)) + v) & 0xFFFFFFFF
    return chk


def _read_s3(path: Path) -> dict:
    """A Sphinx-III float file parsed independently of knowbot: the header up to 'endhdr\\n', the byte-order
    mark, the dimensions and element count, the floats, the checksum word."""
    data = path.read_bytes()
    end = data.index(b"endhdr\n") + len(b"endhdr\n")
    lines = data[:end].decode("ascii").split("\n")
    assert lines[0] == "s3"
    attrs = dict(ln.split(None, 1) for ln in lines[1:] if ln.strip() and ln.strip() != "endhdr")
    (magic,) = struct.unpack_from("<I", data, end)
    assert magic == 0x11223344  # little-endian, as written on this machine
    d1, d2, d3, n = struct.unpack_from("<4I", data, end + 4)  # mixture weights: 3 dimensions, then the count
    body = end + 4 + 16
    assert n == d1 * d2 * d3 and len(data) == body + 4 * n + 4, "size does not match the dimensions"
    floats = np.frombuffer(data, "<f4", n, body).reshape(d1, d2, d3)
    (stored,) = struct.unpack_from("<I", data, len(data) - 4)
    words = np.frombuffer(data, "<u4", 4 + n, end + 4)  # the checksum covers the dimensions, count and data
    return {"attrs": attrs, "header_bytes": end, "floats": floats, "checksum": stored,
            "computed": _checksum(words), "after_header": data[end:]}


def test_sendump_to_s3_round_trip(tmp_path):
    w = read_sendump(default_model() / "sendump")
    assert w.shape == (5126, 3, 128)  # senones x feature streams (svspec 0-12/13-25/26-38) x codewords
    assert np.all(w > 0) and np.allclose(w.sum(axis=2), 1.0)
    write_s3(tmp_path / "mixture_weights", w)
    s3 = _read_s3(tmp_path / "mixture_weights")
    assert s3["attrs"] == {"version": "1.0", "chksum0": "yes"}
    assert s3["header_bytes"] % 4 == 0  # the data starts aligned
    assert s3["floats"].shape == w.shape
    np.testing.assert_array_equal(s3["floats"], w.astype(np.float32))
    assert s3["checksum"] == s3["computed"]


@needs_tools
def test_s3_files_are_sphinxtrains(gb_model, tmp_path):
    # map_adapt wrote the adapted mixture weights: the checksum above is SphinxTrain's, and write_s3 writes the
    # same bytes as SphinxTrain after the header (whose padding differs: SphinxTrain aligns to 8 bytes)
    out, _ = gb_model
    theirs = _read_s3(out / "mixture_weights")
    assert theirs["attrs"] == {"version": "1.0", "chksum0": "yes"}
    assert theirs["checksum"] == theirs["computed"]
    write_s3(tmp_path / "mine", theirs["floats"])
    assert _read_s3(tmp_path / "mine")["after_header"] == theirs["after_header"]


# -- adaptation -----------------------------------------------------------------------------------------

@needs_tools
def test_map_adaptation_writes_a_model(gb_model):
    out, m = gb_model
    files = {p.name for p in out.iterdir()}
    assert {"means", "variances", "mixture_weights", "transition_matrices", "mdef", "feat.params", "noisedict",
            MANIFEST} <= files
    assert not any(p.name.startswith("knowbot-adapt-") for p in out.parent.iterdir())  # no work directory left
    # every recording aligned: bw read the mixture weights write_s3 made from the sendump
    assert (m.method, m.utterances, m.aligned, m.ignored) == ("map", 40, 40, ())
    assert 90 < m.seconds < 160
    assert m.base == "default"  # pocketsphinx's model, wherever the venv is
    assert (m.passes, m.noise_db, m.accent) == (1, None, None)
    assert load_adapted(out) == m
    assert json.loads((out / MANIFEST).read_text()) == m.to_dict()
    assert model_settings(out) == {"hmm": str(out)}
    base_means, means = (default_model() / "means").read_bytes(), (out / "means").read_bytes()
    assert len(base_means) == len(means) and base_means != means  # the means moved towards the speaker


def test_an_adaptation_has_its_own_defaults(gb_model):
    from knowbot.language import speech

    out, _ = gb_model
    rec = Recognizer({"commands": GRAMMAR}, model=out)
    assert rec._decoder.config["topn"] == speech.GAUSSIANS == 4
    assert rec.loop_source == "scores" and speech.ADAPTED_LOOP_DOWNSAMPLING == 1
    two = Recognizer({"commands": GRAMMAR}, model=out, loop_downsampling=2)  # pocketsphinx's, every other frame
    assert two.loop_source == "pocketsphinx" and two._loop.config["ds"] == 2
    assert (rec.margin_offset, rec.denoise, rec.accent) == (speech.ADAPTED_MARGIN_OFFSET, False, None)
    assert rec.margin_weights == speech.ADAPTED_MARGIN_WEIGHTS  # adapted on clean prompts
    mine = Recognizer({"commands": GRAMMAR}, model=out, gaussians=8, loop_downsampling=1, denoise=True)
    assert mine.margin_offset == speech.ADAPTED_MARGIN_OFFSET
    assert (mine._decoder.config["topn"], mine.loop_source, mine.denoise) == (8, "scores", True)
    base = Recognizer({"commands": GRAMMAR})
    assert (base._decoder.config["topn"], base.loop_source, base.margin_offset, base.denoise) == \
        (speech.GAUSSIANS, "scores", speech.MARGIN_OFFSET, True)



def _exact(model: Path | None, speak) -> list[str]:
    """The held-out commands (en-gb) recognised exactly, with ``model`` or pocketsphinx's own."""
    rec = Recognizer({"commands": GRAMMAR}, model=model)
    return [s for s in HELD_OUT if rec.recognize(speak(s)).text == s]


@pytest.fixture(scope="module")
def base_exact(speak) -> list[str]:
    assert not set(HELD_OUT) & set(PROMPTS)
    return _exact(None, speak)


@needs_tools
def test_adapted_model_recognises_held_out_commands_better(gb_model, base_exact, speak):
    # measured: unadapted 6 of 12 exact, adapted (MAP, 40 prompts, en-gb) 12 of 12
    adapted = _exact(gb_model[0], speak)
    assert len(adapted) >= 10, adapted
    assert len(adapted) >= len(base_exact) + 3, (base_exact, adapted)


@needs_tools
def test_mllr_adaptation(tmp_path, speak, base_exact):
    out = tmp_path / "mllr"
    first = adapt([(speak(t), t) for t in PROMPTS[:2]], out, progress=False)  # a MAP adaptation, replaced below
    assert first.method == "map" and (out / "means").is_file()
    m = adapt([(speak(t), t) for t in PROMPTS[40:60]], out, method="mllr", voice="en-gb", overwrite=True,
              progress=False)
    assert (m.method, m.utterances, m.aligned) == ("mllr", 20, 20)
    assert {p.name for p in out.iterdir()} == {"mllr_matrix", MANIFEST}  # the whole directory was replaced
    toks = (out / "mllr_matrix").read_text().split()
    assert toks[:3] == ["1", "3", "13"]  # one class, three streams of 13 coefficients
    settings = model_settings(out)
    assert Path(settings["hmm"]) == default_model().resolve() and settings["mllr"] == str(out / "mllr_matrix")
    assert Recognizer(model=out)._decoder.config["mllr"] == str(out / "mllr_matrix")
    # measured: 10 of the 12 held-out commands exact (MLLR, 20 prompts, en-gb), unadapted 6
    adapted = _exact(out, speak)
    assert len(adapted) >= len(base_exact) + 2, (base_exact, adapted)


# -- bad input ------------------------------------------------------------------------------------------

@needs_tools
@pytest.mark.parametrize("second, message", [
    ((None, "call 911 now"), "recording 1: '911' is not a word"),
    ((None, "... !?"), "recording 1: empty text"),
    ((np.zeros(32000, np.int16), None), "recording 1 ('the blue mug on the shelf belongs to my brother') "
                                        "holds no speech"),
    ((np.zeros(0, np.int16), None), "recording 1 ('the blue mug on the shelf belongs to my brother') "
                                    "holds no speech"),
    ((b"RIFF but not really a wav", None), "recording 1: <bytes>: not a WAV file"),
])
def test_bad_recordings(tmp_path, speak, second, message):
    audio, text = second
    recs = [(speak(PROMPTS[0]), PROMPTS[0]),
            (speak(PROMPTS[1]) if audio is None else audio, PROMPTS[1] if text is None else text)]
    out = tmp_path / "a" / "b" / "model"
    with pytest.raises(KnowbotError, match=re.escape(message)):
        adapt(recs, out, progress=False)
    assert list(tmp_path.iterdir()) == []  # not even the parent directories it made


@needs_tools
def test_bad_arguments(tmp_path, speak):
    with pytest.raises(KnowbotError, match="no recordings to adapt on"):
        adapt([], tmp_path / "m", progress=False)
    with pytest.raises(KnowbotError, match="method must be one of map, mllr, not 'foo'"):
        adapt([(speak(PROMPTS[0]), PROMPTS[0])], tmp_path / "m", method="foo", progress=False)
    with pytest.raises(KnowbotError, match="not an acoustic model"):
        adapt([(speak(PROMPTS[0]), PROMPTS[0])], tmp_path / "m", base=tmp_path, progress=False)
    assert not (tmp_path / "m").exists()
    # a directory that is not an adaptation is never replaced
    other = tmp_path / "notes"
    other.mkdir()
    (other / "todo.txt").write_text("keep me")
    for overwrite, message in ((False, "already exists"), (True, "is not an adaptation")):
        with pytest.raises(KnowbotError, match=message):
            adapt([(speak(PROMPTS[0]), PROMPTS[0])], other, overwrite=overwrite, progress=False)
        assert [p.name for p in other.iterdir()] == ["todo.txt"] and (other / "todo.txt").read_text() == "keep me"
    (tmp_path / "file").write_text("x")
    with pytest.raises(KnowbotError, match="already exists"):
        adapt([(speak(PROMPTS[0]), PROMPTS[0])], tmp_path / "file", overwrite=True, progress=False)
    for passes in (0, 6, True, 2.0, "2"):
        with pytest.raises(KnowbotError, match=re.escape(f"passes must be a whole number 1..5, not {passes!r}")):
            adapt([(speak(PROMPTS[0]), PROMPTS[0])], tmp_path / "m", passes=passes, progress=False)
    with pytest.raises(KnowbotError, match="2 passes: only MAP adaptation takes more than one"):
        adapt([(speak(PROMPTS[0]), PROMPTS[0])], tmp_path / "m", method="mllr", passes=2, progress=False)
    for noise in ("10", 100, True):
        with pytest.raises(KnowbotError, match=re.escape(f"noise_db must be an SNR in dB, -30..60, or None, not {noise!r}")):
            adapt([(speak(PROMPTS[0]), PROMPTS[0])], tmp_path / "m", noise_db=noise, progress=False)
    for denoise in ("yes", 1):
        with pytest.raises(KnowbotError, match=re.escape(f"denoise must be True, False or None, not {denoise!r}")) as e:
            adapt([(speak(PROMPTS[0]), PROMPTS[0])], tmp_path / "m", denoise=denoise, progress=False)
        assert e.value.field == "denoise"
    for accent in ("en gb", "", 3):
        with pytest.raises(KnowbotError, match="not a voice name") as e:
            adapt([(speak(PROMPTS[0]), PROMPTS[0])], tmp_path / "m", accent=accent, progress=False)
        assert e.value.field == "accent"
    with pytest.raises(KnowbotError, match="accent 'xx-nowhere': .*voice does not exist"):
        adapt([(speak(PROMPTS[0]), PROMPTS[0])], tmp_path / "m", accent="xx-nowhere", progress=False)
    assert not (tmp_path / "m").exists()


def test_a_manifest_without_an_accent_has_none(tmp_path):
    """Adaptations made before the accent was recorded load with none."""
    doc = AdaptedModel(str(tmp_path), "map", "default", 3, 3, 9.5, accent="en-gb", accent_words=4,
                       denoised=True, denoise_floor=0.2).to_dict()
    (tmp_path / MANIFEST).write_text(json.dumps(doc))
    m = load_adapted(tmp_path)
    assert (m.accent, m.accent_words, m.denoised, m.denoise_floor) == ("en-gb", 4, True, 0.2)
    for key in ("accent", "accent_words", "denoised", "denoise_floor"):
        del doc[key]
    (tmp_path / MANIFEST).write_text(json.dumps(doc))
    m = load_adapted(tmp_path)  # nor the words aligned with the accent, nor denoised recordings
    assert (m.accent, m.accent_words, m.denoised, m.denoise_floor) == (None, None, False, None)
    doc["denoised"] = "false"
    (tmp_path / MANIFEST).write_text(json.dumps(doc))
    with pytest.raises(KnowbotError, match="damaged .*denoised must be true or false"):
        load_adapted(tmp_path)
    doc["denoised"] = False
    for accents, ok in ((["en-029", "en-gb-scotland"], True), ("en-029", False), ([3], False)):
        doc["accents"] = accents
        (tmp_path / MANIFEST).write_text(json.dumps(doc))
        if ok:
            assert load_adapted(tmp_path).accents == ("en-029", "en-gb-scotland")
        else:
            with pytest.raises(KnowbotError, match="damaged .*accents must be a list of voices"):
                load_adapted(tmp_path)
    del doc["accents"]  # made before several speakers could be given: none
    (tmp_path / MANIFEST).write_text(json.dumps(doc))
    assert load_adapted(tmp_path).accents == ()


@needs_tools
def test_noisy_recordings_are_denoised_and_so_is_what_the_model_hears(tmp_path, speak, monkeypatch):
    """A model adapted for noise learns the denoised recordings (the Wiener filter the recogniser puts
    before pocketsphinx's own model), and a recogniser on it denoises what it hears; denoise=False keeps
    the noise in both."""
    import knowbot.language.denoise as dn
    from knowbot.experiments.speech import add_noise

    seen = []
    real = dn.denoise
    monkeypatch.setattr(dn, "denoise", lambda x, *a, **k: seen.append(k.get("gain_floor")) or real(x, *a, **k))
    texts = PROMPTS[:12]
    noisy = [(add_noise(speak(t, "en-us"), 10, seed=i), t) for i, t in enumerate(texts)]
    m = adapt(noisy, tmp_path / "noisy", noise_db=10, progress=False)
    assert (m.denoised, m.denoise_floor) == (True, dn.ADAPTED_GAIN_FLOOR) != (False, dn.GAIN_FLOOR)
    assert load_adapted(tmp_path / "noisy").denoise_floor == dn.ADAPTED_GAIN_FLOOR
    assert seen == [dn.ADAPTED_GAIN_FLOOR] * len(texts)  # every recording, with the adaptation's floor
    rec = Recognizer({"g": GRAMMAR}, model=tmp_path / "noisy")
    assert (rec.denoise, rec.denoise_floor) == (True, dn.ADAPTED_GAIN_FLOOR)
    seen.clear()
    rec.recognize(noisy[0][0])
    assert seen == [dn.ADAPTED_GAIN_FLOOR]  # and it hears with the filter it learnt
    seen.clear()
    m = adapt(noisy, tmp_path / "raw", noise_db=10, denoise=False, progress=False)
    assert (m.denoised, m.denoise_floor, seen) == (False, None, [])
    assert Recognizer(model=tmp_path / "raw").denoise is False
    rec = Recognizer({"g": GRAMMAR}, model=tmp_path / "raw", denoise=True)
    assert (rec.denoise, rec.denoise_floor) == (True, None)  # the filter's own floor
    assert (Recognizer().denoise, Recognizer().denoise_floor) == (True, None)  # pocketsphinx's model


@needs_espeak
def test_the_alignment_takes_the_accents_pronunciations():
    """With an accent, a word is aligned with its pronunciation in the accent (espeak-ng's), where the
    dictionary's first is another; the speaker's own pronunciations of words the dictionary lacks stay."""
    from knowbot.language.adapt import _dictionary
    from knowbot.language.speech import pronounce

    words = {"corridor", "near", "office", "the", "zibbo"}
    own = {"zibbo": "Z IH B OW", "office": "OW F IH S"}  # "office" is in the dictionary: the speaker's is unused
    plain, none = _dictionary(words, "en-us", own)
    assert (plain["corridor"], plain["near"], plain["office"], plain["zibbo"], none) == \
        ("K AO R AH D ER", "N IH R", "AO F IH S", "Z IH B OW", 0)
    gb, changed = _dictionary(words, "en-us", own, accent="en-gb")
    assert gb["corridor"] == pronounce("corridor", "en-gb") != plain["corridor"]  # non-rhotic
    assert gb["near"] == pronounce("near", "en-gb") != plain["near"]
    assert gb["office"] == pronounce("office", "en-gb")  # a dictionary word: the speaker's own is unused
    assert gb["zibbo"] == "Z IH B OW"
    assert changed == sum(gb[w] != plain[w] for w in words) >= 2


@needs_tools
def test_a_second_pass_aligns_with_the_first_passes_model(tmp_path, speak):
    from knowbot.experiments.speech import add_noise

    recs = [(x, t) for i, t in enumerate(PROMPTS[:20]) for x in (speak(t), add_noise(speak(t), 10, seed=900 + i))]
    one = adapt(recs, tmp_path / "one", voice="en-gb", progress=False)
    two = adapt(recs, tmp_path / "two", voice="en-gb", passes=2, progress=False)
    assert (one.passes, two.passes, two.utterances, two.aligned) == (1, 2, 40, 40)
    assert load_adapted(tmp_path / "two") == two and json.loads((tmp_path / "two" / MANIFEST).read_text())["passes"] == 2
    means = {k: (tmp_path / k / "means").read_bytes() for k in ("one", "two")}
    assert means["one"] != means["two"]  # the second pass re-estimated from other alignments
    # the prior stays the base model's: not the same as adapting the first pass's model once more
    chained = adapt(recs, tmp_path / "chained", voice="en-gb", base=tmp_path / "one", progress=False)
    assert chained.base == str((tmp_path / "one").resolve())
    assert (tmp_path / "chained" / "means").read_bytes() != means["two"]
    rec = Recognizer({"commands": GRAMMAR}, model=tmp_path / "two")
    assert rec.recognize(speak("bring the book to the office")).text == "bring the book to the office"


@needs_tools
def test_texts_that_were_not_said(tmp_path, speak):
    # bw cannot align a text far longer than its audio; when no recording aligns, adapt fails and leaves nothing
    # (a wrong text that fits the audio's length is aligned by bw all the same: the texts must be right)
    recs = [(speak("yes"), " ".join(PROMPTS[10:13])), (speak("stop"), " ".join(PROMPTS[20:23]))]
    out = tmp_path / "deep" / "model"
    with pytest.raises(KnowbotError, match="no recording could be aligned with its text"):
        adapt(recs, out, progress=False)
    assert list(tmp_path.iterdir()) == []
    # one of them said: that one is used, the other reported
    m = adapt([recs[0], (speak(PROMPTS[0]), PROMPTS[0])], out, progress=False)
    assert (m.utterances, m.aligned, m.ignored) == (2, 1, ("u000",))


@needs_tools
def test_a_short_text_for_long_audio_is_left_out(tmp_path, speak):
    # bw aligns "yes" with a whole sentence's audio by stretching its states (about 16 frames a state, a
    # text that was said about 2): adapt takes such recordings out and aligns the others again
    recs = [(speak(PROMPTS[k]), PROMPTS[k]) for k in range(3)] + [(speak(PROMPTS[3]), "yes")]
    m = adapt(recs, tmp_path / "m", progress=False)
    assert (m.utterances, m.aligned, m.ignored) == (4, 3, ("u003",))
    # a second pass aligns only what the first could
    recs[3] = (speak(PROMPTS[3]), " ".join(PROMPTS[10:13]))  # far too long: bw ignores it
    two = adapt(recs, tmp_path / "two", passes=2, progress=False)
    assert (two.utterances, two.aligned, two.ignored, two.passes) == (4, 3, ("u003",), 2)


def test_model_settings_bad_directories(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(KnowbotError, match="no such acoustic model or adaptation directory"):
        model_settings(tmp_path / "file")
    with pytest.raises(KnowbotError, match="no such acoustic model or adaptation directory"):
        model_settings(tmp_path / "missing")
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(KnowbotError, match="not an acoustic model: no means, variances, transition_matrices, mdef"):
        model_settings(empty)
    with pytest.raises(KnowbotError, match="not an acoustic model"):
        Recognizer({"commands": GRAMMAR}, model=empty)
    damaged = tmp_path / "damaged"
    damaged.mkdir()
    for text in ("{not json", '{"method": "map"}', "[1, 2]"):
        (damaged / MANIFEST).write_text(text)
        with pytest.raises(KnowbotError, match=f"damaged {MANIFEST}"):
            model_settings(damaged)
    (damaged / MANIFEST).write_text(json.dumps({"method": "mllr", "base": str(default_model()), "utterances": 3,
                                                "aligned": 3, "seconds": 9.0}))
    with pytest.raises(KnowbotError, match="an MLLR adaptation without its mllr_matrix"):
        model_settings(damaged)
    with pytest.raises(KnowbotError, match=f"not an adaptation \\(no {MANIFEST}\\)"):
        load_adapted(empty)
    # pocketsphinx's own model directory is a model too
    assert model_settings(default_model()) == {"hmm": str(default_model())}


# -- the CLI --------------------------------------------------------------------------------------------

def test_cli_prompts_list(tmp_path, capsys):
    assert main(["adapt", "--prompts-list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[:len(PROMPTS)] == [f"{i:03d}  {t}" for i, t in enumerate(PROMPTS, 1)]
    assert len(lines) == len(PROMPTS) + 1
    assert "NNN.wav" in lines[-1] and "NNN.txt" in lines[-1] and "--write-texts" in lines[-1]
    assert "knowbot adapt -o DIR --recordings" in lines[-1]
    # custom prompts, the texts written for the recordings
    (tmp_path / "p.txt").write_text("# mine\nturn the light on\n\nwhere is my phone\n")
    rdir = tmp_path / "rec"
    assert main(["adapt", "--prompts-list", "--prompts", str(tmp_path / "p.txt"), "--write-texts", str(rdir)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("001  turn the light on\n002  where is my phone\n") and f"{rdir}/NNN.wav" in out
    assert sorted(p.name for p in rdir.iterdir()) == ["001.txt", "002.txt"]
    assert (rdir / "002.txt").read_text() == "where is my phone\n"
    (rdir / "001.txt").write_text("something else\n")  # another speaker's texts are not overwritten
    assert main(["adapt", "--prompts-list", "--prompts", str(tmp_path / "p.txt"), "--write-texts", str(rdir)]) == 2
    assert "001.txt already says something else" in capsys.readouterr().err
    assert (rdir / "001.txt").read_text() == "something else\n"
    assert main(["adapt", "--prompts-list", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["prompts"][0] == {"name": "001", "text": PROMPTS[0]} and len(doc["prompts"]) == len(PROMPTS)


def test_cli_bad_input(tmp_path, capsys):
    rdir = tmp_path / "rec"
    rdir.mkdir()
    out = tmp_path / "model"
    assert main(["adapt", "-o", str(out), "--recordings", str(rdir)]) == 2
    assert "no recordings" in capsys.readouterr().err
    write_wav(rdir / "a.wav", np.zeros(1600, np.int16))
    (rdir / "a.txt").write_text("hello\n")
    write_wav(rdir / "b.wav", np.zeros(1600, np.int16))
    assert main(["adapt", "-o", str(out), "--recordings", str(rdir)]) == 2
    assert "b.wav has no b.txt" in capsys.readouterr().err
    (rdir / "b.txt").write_text("hello\n")
    (rdir / "c.txt").write_text("hello\n")
    assert main(["adapt", "-o", str(out), "--recordings", str(rdir)]) == 2
    assert "c.txt has no recording c.wav" in capsys.readouterr().err
    assert main(["adapt", "-o", str(out), "--recordings", str(tmp_path / "none")]) == 2
    assert "no such recordings directory" in capsys.readouterr().err
    assert main(["adapt", "-o", str(out)]) == 2
    assert "adapt to whom?" in capsys.readouterr().err
    assert main(["adapt", "--voice", "en-us"]) == 2
    assert "-o DIR" in capsys.readouterr().err
    assert main(["adapt", "-o", str(out), "--recordings", str(rdir), "--noise-db", "10"]) == 2
    assert "--noise-db is for --voice" in capsys.readouterr().err
    assert main(["adapt", "--prompts-list", "--passes", "2"]) == 2
    assert "--passes is not for --prompts-list" in capsys.readouterr().err
    assert main(["adapt", "--prompts-list", "--accent", "en-gb"]) == 2
    assert "--accent is not for --prompts-list" in capsys.readouterr().err
    assert main(["adapt", "--prompts-list", "--denoise"]) == 2
    assert "--denoise is not for --prompts-list" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        main(["adapt", "-o", str(out), "--voice", "en-us", "--method", "foo"])
    assert e.value.code == 2
    with pytest.raises(SystemExit) as e:
        main(["adapt", "-o", str(out), "--voice", "en-us", "--recordings", str(rdir)])
    assert e.value.code == 2
    capsys.readouterr()
    assert not out.exists()


@needs_tools
def test_cli_recordings(tmp_path, capsys, speak):
    rdir = tmp_path / "rec"
    rdir.mkdir()
    for i, t in enumerate(PROMPTS[60:64], 1):
        write_wav(rdir / f"{i:03d}.wav", speak(t, "en-us"))
        (rdir / f"{i:03d}.txt").write_text(t + "\n")
    write_wav(rdir / "005.wav", speak("yes", "en-us"))
    (rdir / "005.txt").write_text(" ".join(PROMPTS[10:13]) + "\n")  # far too long to be what was said
    out = tmp_path / "model"
    (rdir / "003.txt").write_text("at 4 o'clock\n")
    assert main(["adapt", "-o", str(out), "--recordings", str(rdir)]) == 2
    assert "003.wav: '4' is not a word" in capsys.readouterr().err  # named by its file, not its index
    (rdir / "003.txt").write_text(PROMPTS[62] + "\n")
    assert main(["adapt", "-o", str(out), "--recordings", str(rdir)]) == 0
    line = capsys.readouterr().out
    assert line.count("\n") == 1
    assert "on 4 of 5 utterances aligned" in line and "not aligned: 005.wav" in line
    assert f"knowbot listen X.wav --model {out}" in line
    assert load_adapted(out).ignored == ("u004",)
    assert load_adapted(out).accent is None  # recordings have an accent only when the user gives one


@needs_tools
def test_cli_adapt_and_listen(tmp_path, capsys, speak):
    prompts = tmp_path / "prompts.txt"
    prompts.write_text("\n".join(PROMPTS[80:95]) + "\n")
    out = tmp_path / "en-us"
    for bad, problem in ((["--noise-copies", "2"], "--noise-copies goes with --noise-db"),
                         (["--noise-db", "10", "--noise-copies", "0"], "--noise-copies must be 1..20, not 0"),
                         (["--passes", "0"], "--passes must be 1..5, not 0"),
                         (["--passes", "2", "--method", "mllr"], "--passes above 1 is for --method map")):
        assert main(["adapt", "-o", str(out), "--voice", "en-us", "--prompts", str(prompts), *bad]) == 2
        assert problem in capsys.readouterr().err
    assert not out.exists()
    assert main(["adapt", "-o", str(out), "--voice", "en-us", "--prompts", str(prompts), "--noise-db", "10",
                 "--noise-copies", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc == load_adapted(out).to_dict()
    assert (doc["method"], doc["utterances"], doc["aligned"]) == ("map", 45, 45)  # 15 clean, 2 x 15 at 10 dB
    assert (doc["passes"], doc["noise_db"]) == (2, 10.0)  # NOISE_PASSES: adapted for noise
    assert doc["accent"] == "en-us" == Recognizer(model=out).accent  # a synthetic speaker's accent is its voice
    assert Recognizer(model=out, accent=None).accent is None
    from knowbot.language import speech

    # a model adapted for noise judges what it hears with the margin chosen for noise
    assert (Recognizer(model=out).margin_weights, Recognizer(model=out).margin_offset) == \
        (speech.ADAPTED_NOISY_MARGIN_WEIGHTS, speech.ADAPTED_NOISY_MARGIN_OFFSET)
    mllr = tmp_path / "mllr"  # MLLR makes one pass whatever the noise
    assert main(["adapt", "-o", str(mllr), "--voice", "en-us", "--prompts", str(prompts), "--noise-db", "10",
                 "--noise-copies", "1", "--method", "mllr", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert (doc["method"], doc["passes"], doc["noise_db"], doc["aligned"]) == ("mllr", 1, 10.0, 30)
    assert doc["denoised"] is True  # noisy recordings are denoised unless --no-denoise
    assert main(["adapt", "-o", str(mllr), "--voice", "en-us", "--prompts", str(prompts), "--noise-db", "10",
                 "--noise-copies", "1", "--method", "mllr", "--no-denoise", "--overwrite", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["denoised"] is False
    gb = tmp_path / "accent"  # the accent the user gives, or none
    for accent, recorded in (("en-gb", "en-gb"), ("none", None)):
        assert main(["adapt", "-o", str(gb), "--voice", "en-us", "--prompts", str(prompts), "--method", "mllr",
                     "--accent", accent, "--overwrite", "--json"]) == 0
        doc = json.loads(capsys.readouterr().out)
        assert doc["accent"] == recorded == load_adapted(gb).accent
        # the prompts' words aligned with the accent's pronunciations: some of them differ from the dictionary's
        assert (doc["accent_words"] > 0) if recorded else doc["accent_words"] is None
    assert main(["adapt", "-o", str(out), "--voice", "en-us", "--prompts", str(prompts)]) == 2
    assert "already exists" in capsys.readouterr().err
    grammar, wav = tmp_path / "nav.jsgf", tmp_path / "cmd.wav"
    grammar.write_text(GRAMMAR)
    write_wav(wav, speak("bring the book to the office", "en-us"))
    assert main(["listen", str(wav), "--model", str(out), "--jsgf", str(grammar), "--threshold", "0", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert (doc["text"], doc["rejected"]) == ("bring the book to the office", False)
    assert main(["listen", str(wav), "--model", str(tmp_path / "none"), "--jsgf", str(grammar)]) == 2
    assert "no such acoustic model or adaptation directory" in capsys.readouterr().err


@needs_tools
def test_cli_adapt_on_another_base(tmp_path, capsys, gb_model):
    """--base: one speaker's enrollment on top of another adaptation (as on the speaker-independent model);
    an MLLR adaptation or the output directory itself is no base."""
    prompts = tmp_path / "prompts.txt"
    prompts.write_text("\n".join(PROMPTS[80:86]) + "\n")
    base, _ = gb_model
    out = tmp_path / "on-base"
    assert main(["adapt", "-o", str(out), "--voice", "en-us", "--prompts", str(prompts), "--base", str(base),
                 "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert (doc["base"], doc["accent"], doc["aligned"]) == (str(base.resolve()), "en-us", 6)
    # the prior is the base's: the result differs from the base and from pocketsphinx's model adapted so
    plain = tmp_path / "plain"
    assert main(["adapt", "-o", str(plain), "--voice", "en-us", "--prompts", str(prompts)]) == 0
    capsys.readouterr()
    means = {d: (d / "means").read_bytes() for d in (base, out, plain)}
    assert len(set(means.values())) == 3
    mllr = tmp_path / "mllr"
    mllr.mkdir()
    (mllr / "mllr_matrix").write_text("1\n")
    for b, problem in ((mllr, "an MLLR adaptation (a transform of another model, no model of its own) cannot be "
                              "adapted further"),
                       (out, "is the base model too"),
                       (tmp_path / "none", "not an acoustic model directory")):
        assert main(["adapt", "-o", str(out), "--voice", "en-us", "--prompts", str(prompts), "--base", str(b),
                     "--overwrite"]) == 2
        err = capsys.readouterr().err
        assert problem in err and str(b) in err, err
    assert json.loads((out / MANIFEST).read_text()) == doc  # the failed runs left it as it was
    assert main(["adapt", "--prompts-list", "--base", str(base)]) == 2
    assert "--base is not for --prompts-list" in capsys.readouterr().err


@needs_espeak
def test_noisy_enrollment_hears_each_reading_with_several_noises():
    from knowbot.experiments.speech import NOISE_COPIES, enrollment_recordings, speech_level

    texts = PROMPTS[:2]
    assert [t for _, t in enrollment_recordings("en-us", texts)] == texts
    got = list(enrollment_recordings("en-us", texts, 10, copies=3))
    assert [t for _, t in got] == [texts[0]] * 4 + [texts[1]] * 4
    clean, noisy = got[0][0], [x for x, _ in got[1:4]]
    for x in noisy:  # the same reading at 10 dB, each copy its own draw of the noise
        n = x.astype(float) - clean
        assert 9.0 < 10 * np.log10(speech_level(clean) / np.mean(n ** 2)) < 11.0
    assert not np.array_equal(noisy[0], noisy[1]) and not np.array_equal(noisy[1], noisy[2])
    assert len(list(enrollment_recordings("en-us", texts[:1], 10))) == 1 + NOISE_COPIES
    with pytest.raises(KnowbotError, match="noisy copies must be a whole number of at least 1, not 0"):
        list(enrollment_recordings("en-us", texts, 10, copies=0))


# -- several speakers: the speaker-independent model ---------------------------------------------------

@needs_espeak
def test_each_speaker_is_aligned_on_its_own_accents_pronunciations():
    """Recordings of several accents: a word said in an accent that pronounces it otherwise than the
    dictionary is aligned on an alternative, word(2)..., the other recordings on the dictionary's."""
    from knowbot.language.adapt import _transcripts
    from knowbot.language.speech import pronounce

    texts = [["the", "corridor"], ["the", "corridor"], ["near", "the", "corridor"], ["zibbo"]]
    lines, entries, changed, alternatives = _transcripts(
        texts, [None, "en-gb", "en-gb-scotland", "en-gb"], ["u000", "u001", "u002", "u003"], "en-us",
        {"zibbo": "Z IH B OW"}, None)
    pron = dict(entries)
    assert lines[0] == "<s> the corridor </s> (u000)" and pron["corridor"] == "K AO R AH D ER"
    gb, scot = pronounce("corridor", "en-gb"), pronounce("corridor", "en-gb-scotland")
    assert gb != pron["corridor"] and gb != scot  # non-rhotic and rhotic, both unlike the dictionary's
    words1, words2 = lines[1].split()[1:-2], lines[2].split()[1:-2]
    assert pron[words1[1]] == gb and pron[words2[2]] == scot
    assert re.fullmatch(r"corridor\([23]\)", words1[1]) and {words1[1], words2[2]} == {"corridor(2)", "corridor(3)"}
    assert lines[3] == "<s> zibbo </s> (u003)"  # the speaker's own pronunciation, in every accent
    assert pron["zibbo"] == "Z IH B OW"
    assert {w for line in lines for w in line.split()[1:-2]} <= pron.keys()  # every word said has its entry
    assert alternatives == sum("(" in w for w, _ in entries) == changed >= 2
    # a pronunciation given for a dictionary word is unused (as _dictionary does): the accents still get theirs
    lines2, entries2, _, _ = _transcripts(texts[:2], [None, "en-gb"], ["u0", "u1"], "en-us",
                                          {"corridor": "K AO R IH D AO R"}, None)
    assert dict(entries2)["corridor(2)"] == gb and lines2[1] == "<s> the corridor(2) </s> (u1)"
    # two accents that say a word alike share its alternative
    lines3, entries3, _, alternatives3 = _transcripts([["corridor"]] * 2, ["en-gb", "en-gb-x-rp"], ["u0", "u1"],
                                                      "en-us", {}, None)
    if pronounce("corridor", "en-gb-x-rp") == gb:
        assert alternatives3 == 1 and lines3[0].split()[1] == lines3[1].split()[1] == "corridor(2)"
    # the model's own accent: its recordings on the dictionary of that accent, no alternative for them
    lines, entries, changed, alternatives = _transcripts(texts[:2], ["en-gb", "en-gb"], ["u0", "u1"], "en-us", {},
                                                         "en-gb")
    assert alternatives == 0 and dict(entries)["corridor"] == gb and changed >= 1


@needs_tools
@needs_espeak
def test_an_adaptation_on_several_speakers(tmp_path):
    from knowbot.experiments.speech import speaker_independent_recordings, speaker_independent_voices

    voices = speaker_independent_voices(per_accent=1)[:2]
    recs = list(speaker_independent_recordings(voices, prompts=PROMPTS[:8]))
    assert [a for _, _, a in recs] == [v.split("+")[0] for v in voices for _ in range(8)]
    m = adapt(recs, tmp_path / "si", progress=False)
    assert (m.utterances, m.aligned, m.accent) == (16, 16, None)
    assert m.accents == tuple(v.split("+")[0] for v in voices) == load_adapted(tmp_path / "si").accents
    assert m.accent_words > 0  # words those accents say otherwise than the dictionary
    assert Recognizer(model=tmp_path / "si").accent is None  # the user's accent is the user's to give
    from knowbot.language import speech

    # clean, the adapted models' margin serves it
    assert Recognizer(model=tmp_path / "si").margin_offset == speech.ADAPTED_MARGIN_OFFSET
    # one speaker given as triples, for noise: a speaker's model, with the margin of those
    one = adapt([(x, t, "en-gb") for x, t, _ in recs[:6]], tmp_path / "one", noise_db=10, progress=False)
    assert one.accents == ("en-gb",)
    assert Recognizer(model=tmp_path / "one").margin_offset == speech.ADAPTED_NOISY_MARGIN_OFFSET


@needs_tools
@needs_espeak
def test_bad_recordings_of_several_speakers(tmp_path, speak):
    a = speak(PROMPTS[0])
    with pytest.raises(KnowbotError, match="recording 1 has 3 items: recordings must all be .audio, text. pairs "
                                           "or all .audio, text, accent. triples") as e:
        adapt([(a, PROMPTS[0]), (a, PROMPTS[0], "en-gb")], tmp_path / "m", progress=False)
    assert e.value.field == "recordings"
    with pytest.raises(KnowbotError, match="not a voice name") as e:  # not even hashable
        adapt([(a, PROMPTS[0], ["en-gb"])], tmp_path / "m", progress=False)
    assert e.value.field == "recordings[0].accent"
    with pytest.raises(KnowbotError, match="accent 'xx-nowhere': .*voice does not exist") as e:
        adapt([(a, PROMPTS[0], "en-gb"), (a, PROMPTS[0], "xx-nowhere")], tmp_path / "m", progress=False)
    assert e.value.field == "recordings[1].accent"
    with pytest.raises(KnowbotError, match="not a voice name") as e:
        adapt([(a, PROMPTS[0], "en gb")], tmp_path / "m", progress=False)
    assert not (tmp_path / "m").exists()


def test_the_speaker_independent_speakers_are_not_the_test_voices():
    from knowbot.experiments.speech import SI_ACCENTS, VOICES, speaker_independent_voices

    voices = speaker_independent_voices()
    assert len(voices) == len(set(voices)) == 3 * len(SI_ACCENTS)
    assert all("+" in v and v.split("+")[0] not in VOICES for v in voices)  # another accent, another variant
    assert {v.split("+")[0] for v in voices} == set(SI_ACCENTS)
    assert not any(v.startswith("en-us-nyc") for v in speaker_independent_voices(("en-us-nyc",)))
    with pytest.raises(KnowbotError, match="no accent left"):
        speaker_independent_voices(SI_ACCENTS)
    with pytest.raises(KnowbotError, match="per_accent must be 1..11, not 0"):
        speaker_independent_voices(per_accent=0)
    with pytest.raises(KnowbotError, match="not an accent of the speaker-independent model: 'en-us'"):
        speaker_independent_voices(("en-us",))


@needs_tools
@needs_espeak
def test_cli_adapt_on_several_voices(tmp_path, capsys):
    prompts = tmp_path / "prompts.txt"
    prompts.write_text("\n".join(PROMPTS[100:106]) + "\n")
    out = tmp_path / "si"
    for bad, problem in ((["--voices", "en-029+m2", "en-029+m2"], "--voices: a voice given twice"),
                         (["--voices", "en-029+m2", "en gb"], "not a voice name: 'en gb'"),
                         (["--voices", "en-029+m2", "xx-nowhere"], "voice 'xx-nowhere': ")):
        assert main(["adapt", "-o", str(out), "--prompts", str(prompts), *bad]) == 2
        assert problem in capsys.readouterr().err
    assert not out.exists()
    assert main(["adapt", "-o", str(out), "--prompts", str(prompts), "--voices", "en-029+m2", "en-gb-scotland+f2",
                 "--noise-db", "10", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    # each voice reads the 6 prompts, each reading also heard once (SI_NOISE_COPIES) with noise
    assert (doc["utterances"], doc["aligned"], doc["passes"], doc["noise_db"]) == (24, 24, 2, 10.0)
    assert (doc["accent"], doc["accents"]) == (None, ["en-029", "en-gb-scotland"])
    from knowbot.language import speech

    # the speaker-independent model adapted for noise has a margin of its own
    assert (Recognizer(model=out).margin_weights, Recognizer(model=out).margin_offset) == \
        (speech.SI_NOISY_MARGIN_WEIGHTS, speech.SI_NOISY_MARGIN_OFFSET)
    with pytest.raises(SystemExit):  # one source of recordings
        main(["adapt", "-o", str(out), "--voices", "en-029+m2", "--voice", "en-us"])
    capsys.readouterr()
    assert main(["adapt", "-o", str(tmp_path / "x"), "--prompts", str(prompts), "--voices", "en-029+m2",
                 "en-gb-scotland+f2", "--accent", "en-gb"]) == 2
    assert "--accent is for one speaker" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
