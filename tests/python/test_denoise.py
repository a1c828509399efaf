"""Steady noise taken out before recognition (knowbot.language.denoise): clean audio passes unchanged,
white noise is lowered, pocketsphinx's model hears noisy commands better with it, bad input is named."""
from __future__ import annotations

import numpy as np
import pytest

from knowbot.cli import main
from knowbot.errors import KnowbotError
from knowbot.experiments.speech import PAD_SECONDS, add_noise, wer
from knowbot.language.denoise import denoise
from knowbot.language.speech import Recognizer, espeak_available, synthesize

needs_espeak = pytest.mark.skipif(not espeak_available(),
                                  reason="espeak-ng is not installed (apt-get install espeak-ng): these tests "
                                         "synthesise the speech they denoise")
PAD = np.zeros(int(PAD_SECONDS * 16000), np.int16)


def _snr(reference: np.ndarray, x: np.ndarray) -> float:
    r = reference.astype(np.float64)
    return float(10 * np.log10(np.sum(r ** 2) / np.sum((x.astype(np.float64) - r) ** 2)))


@needs_espeak
def test_clean_speech_passes_unchanged_and_white_noise_is_lowered():
    x = np.concatenate([PAD, synthesize("bring the cup to the kitchen"), PAD])
    assert np.array_equal(denoise(x), x)          # digital silence around it: nothing to take out
    y = add_noise(x, 10.0, seed=3)
    d = denoise(y)
    assert d.dtype == np.int16 and len(d) == len(y)
    # measured: 7.4 dB -> 13.8 dB against the clean speech
    assert _snr(x, d) > _snr(x, y) + 4.0
    # a quiet room's noise floor (-70 dBFS) is below the pass-through level too
    quiet = add_noise(x, 60.0, seed=1)
    assert np.array_equal(denoise(quiet), quiet)


def test_odd_input():
    assert len(denoise(np.zeros(0, np.int16))) == 0
    short = np.arange(100, dtype=np.int16)
    assert np.array_equal(denoise(short), short)   # shorter than one 32 ms frame
    noise = np.random.default_rng(0).normal(0, 3000, 16000)
    out = denoise(noise)                           # floats in int16 units; steady noise alone is lowered
    assert out.dtype == np.int16 and np.std(out) < np.std(noise)
    with pytest.raises(KnowbotError, match="mono"):
        denoise(np.zeros((1000, 2), np.int16))


@needs_espeak
def test_pocketsphinx_model_hears_noisy_commands_better():
    from knowbot.experiments.language import load_corpus

    commands = load_corpus()
    # development commands (table-3.5 speaks others), on the grammar of the command context
    dev = [c["text"] for i, c in enumerate(commands) if i % 10 in (2, 7) and c["context"] == "command"][:10]
    from knowbot.experiments.language import corpus_lexicon
    from knowbot.language.grammar import active_grammars
    from knowbot.language.jsgf import to_jsgf

    jsgf = to_jsgf(corpus_lexicon(commands), active_grammars([]), name="command")
    on, off = Recognizer({"c": jsgf}), Recognizer({"c": jsgf}, denoise=False)
    assert on.denoise and not off.denoise
    noisy = [add_noise(np.concatenate([PAD, synthesize(t), PAD]), 10.0, seed=i) for i, t in enumerate(dev)]
    with_it = wer(dev, [on.recognize(x).text for x in noisy])
    without = wer(dev, [off.recognize(x).text for x in noisy])
    assert with_it < without - 0.05, (with_it, without)  # measured on the corpus grammar: 0.35 against 0.49
    clean = np.concatenate([PAD, synthesize(dev[0]), PAD])
    assert on.recognize(clean).text == off.recognize(clean).text


def test_listen_cli_takes_no_denoise(tmp_path, capsys):
    from scipy.io import wavfile

    wav, grammar = tmp_path / "n.wav", tmp_path / "g.jsgf"
    grammar.write_text("#JSGF V1.0; grammar g; public <a> = yes | no;")
    wavfile.write(wav, 16000, np.random.default_rng(0).normal(0, 2000, 16000).astype(np.int16))
    assert main(["listen", str(wav), "--jsgf", str(grammar), "--no-denoise", "--json"]) == 1   # noise: rejected
    assert '"rejected": true' in capsys.readouterr().out
