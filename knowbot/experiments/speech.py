"""Speech experiments: out-of-grammar rejection (``rejection``), and the speech half of Table 3.5
(:func:`speech_run`, :func:`wer`): commands synthesised by espeak-ng in two voices, clean and with
noise, recognised by pocketsphinx on a JSGF grammar.

All the speech is synthetic (espeak-ng); no recordings of people are used, so the figures say how the
recogniser does on clear synthetic voices, not on people in a noisy room. Three acoustic models are
compared: pocketsphinx's own (trained on people), one adapted to the test voice (:func:`enrolled_model`,
the user enrolled) and one adapted to other synthetic speakers that never heard the test voice
(:func:`speaker_independent_model`, the user did not enroll).
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Iterator, NamedTuple, Sequence

import numpy as np
import yaml

from knowbot.errors import KnowbotError
from knowbot.experiments import ExperimentResult, register
from knowbot.progress import Progress

DATA = Path(__file__).parent / "data" / "speech_rejection.yaml"
VOICES = ("en-us", "en-gb")
"""Two clearly different espeak-ng voices: American and British English (different vowels, rhythm)."""
PAD_SECONDS = 0.25
"""Silence (or noise) before and after each synthesised utterance, as a person pauses around a command."""


class SpeechTrial(NamedTuple):
    """One synthesised utterance recognised: what :func:`speech_run` returns per utterance."""
    reference: str
    voice: str
    noise_db: float | None
    hypothesis: str
    confidence: float
    rejected: bool


# ---------------------------------------------------------------------------------------------------
# Noise


def speech_level(x: np.ndarray) -> float:
    """Mean power of the active speech: 20 ms frames within 30 dB of the loudest frame."""
    f = x.astype(np.float64)
    n = 320
    k = len(f) // n
    if k == 0:
        return float(np.mean(f ** 2)) if len(f) else 0.0
    p = (f[:k * n].reshape(k, n) ** 2).mean(axis=1)
    active = p[p >= p.max() * 1e-3]
    return float(active.mean()) if len(active) else 0.0


def add_noise(x: np.ndarray, snr_db: float, *, kind: str = "white", seed: int = 0,
              babble: np.ndarray | None = None) -> np.ndarray:
    """Adds noise at ``snr_db`` (speech level over noise power) to int16 samples.

    Args:
        kind: ``"white"`` (Gaussian) or ``"babble"`` (other voices talking; pass ``babble`` samples
            or they are made by :func:`babble_noise`).
        seed: the noise's random seed.
    """
    rng = np.random.default_rng(seed)
    if kind == "white":
        noise = rng.standard_normal(len(x))
    elif kind == "babble":
        b = babble if babble is not None else babble_noise()
        start = int(rng.integers(0, max(1, len(b) - len(x))))
        noise = np.resize(b[start:].astype(np.float64), len(x))
    else:
        raise KnowbotError(f"noise kind must be 'white' or 'babble', not {kind!r}", field="noise")
    ps, pn = speech_level(x), float(np.mean(noise ** 2)) or 1.0
    noise *= np.sqrt(ps / (pn * 10.0 ** (snr_db / 10.0)))
    return np.clip(np.round(x.astype(np.float64) + noise), -32768, 32767).astype(np.int16)


_BABBLE = ("the meeting has been moved to thursday afternoon", "i told him to call back later",
           "we need more paper for the printer", "have you seen the new timetable",
           "it was raining all weekend", "she is working on the report")


def babble_noise(seconds: float = 12.0, talkers: int = 6) -> np.ndarray:
    """Babble: several espeak-ng voices saying unrelated sentences at once, ``seconds`` long."""
    from knowbot.language.speech import synthesize

    voices = ("en-us+m3", "en-gb+f2", "en-us+f4", "en-gb-scotland", "en-us+m7", "en-029")
    n = int(seconds * 16000)
    mix = np.zeros(n)
    for k in range(talkers):
        y = np.asarray(synthesize(" ".join(_BABBLE[k:] + _BABBLE[:k]), voice=voices[k % len(voices)]), float)
        mix += np.resize(np.roll(y, k * 4000), n)
    return np.clip(mix / np.sqrt(talkers), -32768, 32767).astype(np.int16)


# ---------------------------------------------------------------------------------------------------
# Word error rate


def _edits(ref: Sequence[str], hyp: Sequence[str]) -> int:
    prev = list(range(len(hyp) + 1))
    for i, r in enumerate(ref, 1):
        cur = [i] + [0] * len(hyp)
        for j, h in enumerate(hyp, 1):
            cur[j] = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (r != h))
        prev = cur
    return prev[-1]


def wer(refs: Sequence[str], hyps: Sequence[str]) -> float:
    """Word error rate over a corpus: (substitutions + deletions + insertions) / reference words,
    by edit distance on words (lower-cased, split on white space).

    Raises:
        KnowbotError: lists of different lengths, or no reference words.
    """
    if len(refs) != len(hyps):
        raise KnowbotError(f"wer: {len(refs)} references but {len(hyps)} hypotheses")
    errors = words = 0
    for r, h in zip(refs, hyps):
        rw, hw = r.lower().split(), h.lower().split()
        errors += _edits(rw, hw)
        words += len(rw)
    if words == 0:
        raise KnowbotError("wer: the references have no words")
    return errors / words


# ---------------------------------------------------------------------------------------------------
# Running speech through the recogniser


def _utterance_audio(text: str, voice: str) -> np.ndarray:
    from knowbot.language.speech import synthesize

    x = np.asarray(synthesize(text, voice=voice))
    pad = np.zeros(int(PAD_SECONDS * 16000), np.int16)
    return np.concatenate([pad, x, pad])


def speech_run(utterances: Sequence[str], jsgf: str, voices: Sequence[str] = VOICES,
               noise_db: Sequence[float | None] = (None, 10), seed: int = 0, *, noise: str = "white",
               recognizer: Any = None, progress: str | None = "speech") -> list[SpeechTrial]:
    """Synthesises each utterance in each voice, adds noise at each SNR, and recognises it.

    Args:
        utterances: the reference texts.
        jsgf: the grammar to recognise with (ignored when ``recognizer`` is given).
        voices: espeak-ng voices (default en-us and en-gb).
        noise_db: SNRs in dB; None is clean speech.
        seed: seeds the noise (each utterance gets its own stream from it).
        noise: ``"white"`` or ``"babble"``.
        recognizer: a :class:`~knowbot.language.speech.Recognizer` to use instead of a new one.
        progress: a title for the progress display, or None.

    Returns:
        one :class:`SpeechTrial` (reference, voice, noise_db, hypothesis, confidence, rejected) per
        utterance x voice x SNR, in that order; the hypothesis is the recogniser's text even when it
        rejected the utterance.
    """
    from knowbot.language.speech import Recognizer, espeak_available

    if not espeak_available():
        raise KnowbotError("espeak-ng is not installed: `apt-get install espeak-ng`")
    rec = recognizer if recognizer is not None else Recognizer({"commands": jsgf})
    babble = babble_noise() if noise == "babble" and any(s is not None for s in noise_db) else None
    out: list[SpeechTrial] = []
    prog = Progress(progress, total=len(utterances) * len(voices)) if progress else None
    for i, text in enumerate(utterances):
        for v in voices:
            clean = _utterance_audio(text, v)
            for snr in noise_db:
                x = clean if snr is None else add_noise(clean, float(snr), kind=noise, seed=seed * 100003 + i,
                                                        babble=babble)
                r = rec.recognize(x)
                out.append(SpeechTrial(text, v, snr, r.text, r.confidence, r.rejected))
            if prog:
                prog.step(f"{v}: {text}")
    return out


ENROLL_NOISE_SEED = 7_770_000
"""Seeds the noise of enrollment copies (:func:`enrolled_model`), apart from the test utterances'."""

NOISE_COPIES = 6
"""Noisy copies of each enrollment prompt when a model is adapted for noise (``noise_db``): the prompts
are read once, and each reading is heard with this many draws of the noise. On the development commands
at 10 dB (``tools/noise_enrollment_dev.py``), word error rate en-us / en-gb with one copy 0.123 / 0.135,
three 0.090 / 0.123, six 0.078 / 0.123 (with the speech grammar before ``jsgf.ATTACH`` lost "of":
0.172 / 0.168, 0.115 / 0.148, 0.090 / 0.152); making the model takes 2 min with six against 40 s with one.
With everything as it is now (two passes, the accent's alignment, denoised recordings), six gave 0.020 /
0.012 and twelve 0.020 / 0.020 (``--copies 6 12 --passes 2``), in 6 to 7.5 min a model on a slow machine."""


NOISE_PASSES = 2
"""Alignment and re-estimation passes (:func:`knowbot.language.adapt.adapt`'s ``passes``) when a model is
adapted for noise: the base model aligns noisy recordings poorly, and a second pass aligns them with the
model the first made. On the development commands at 10 dB (``tools/noise_enrollment_dev.py --passes``),
with six copies, WER en-us / en-gb 0.078 / 0.123 with one pass, 0.049 / 0.098 with two, 0.053 / 0.102 with
three; on clean speech a model adapted on the clean prompts gained nothing from a second pass (0.041 /
0.082 with one, 0.041 / 0.090 with two), so clean adaptations make one. Making the model takes about
twice as long (3.5 min for six copies, on a slow machine)."""


def enrollment_recordings(voice: str, prompts: Sequence[str] | None = None,
                          noise_db: float | None = None, *, copies: int = NOISE_COPIES,
                          seed: int = ENROLL_NOISE_SEED) -> Iterator[tuple[np.ndarray, str]]:
    """A synthetic speaker reading the enrollment prompts (:func:`knowbot.language.adapt.enrollment_prompts`
    by default, none of them a corpus command or a rejection sentence): (samples, text) pairs, each
    prompt spoken by espeak-ng's ``voice`` and padded as every test utterance is; with ``noise_db``
    each prompt is followed by ``copies`` copies with white noise at that SNR, each its own draw
    (noise seeds apart from the tests')."""
    from knowbot.language.adapt import enrollment_prompts

    if noise_db is not None and (not isinstance(copies, int) or isinstance(copies, bool) or copies < 1):
        raise KnowbotError(f"noisy copies must be a whole number of at least 1, not {copies!r}", field="copies")
    texts = list(prompts) if prompts is not None else enrollment_prompts()
    stride = max(1000, len(texts))  # copy k of prompt i: its own seed
    for i, t in enumerate(texts):
        x = _utterance_audio(t, voice)
        yield x, t
        if noise_db is not None:
            for k in range(copies):
                yield add_noise(x, float(noise_db), seed=seed + i + stride * k), t


def enrolled_model(voice: str, out_dir: str | Path, *, noise_db: float | None = None,
                   prompts: Sequence[str] | None = None, copies: int = NOISE_COPIES,
                   passes: int | None = None, base: str | Path | None = None,
                   progress: bool | str = True) -> Path:
    """An acoustic model adapted (MAP) to espeak-ng's ``voice`` on :func:`enrollment_recordings`,
    written to ``out_dir`` (replaced), in ``passes`` passes (:data:`NOISE_PASSES` with ``noise_db``,
    else 1), with the voice as its accent (``Recognizer`` takes its pronunciations); with ``noise_db``
    the recordings are denoised (``adapt``'s default), and so is what a recogniser on it hears. ``base``:
    the model to adapt (pocketsphinx's by default; a :func:`speaker_independent_model` gives a model
    adapted to the voice from one adapted to synthetic speech). Returns the directory, for
    ``Recognizer(model=...)``."""
    from knowbot.language.adapt import adapt, check_base

    if passes is None:
        passes = NOISE_PASSES if noise_db is not None else 1
    check_base(base)  # before the prompts are spoken
    adapt(list(enrollment_recordings(voice, prompts, noise_db, copies=copies)), out_dir, voice=voice,
          overwrite=True, passes=passes, noise_db=noise_db, accent=voice, base=base, progress=progress)
    return Path(out_dir)


SI_ACCENTS = ("en-029", "en-gb-scotland", "en-gb-x-gbclan", "en-gb-x-gbcwmd", "en-gb-x-rp", "en-us-nyc")
"""espeak-ng's English accents other than the test voices' (en-us, en-gb): the speakers of the
speaker-independent model (:func:`speaker_independent_model`)."""

SI_VARIANTS = ("m2", "f2", "m4", "f4", "m6", "f1", "m3", "f5", "m7", "f3", "m5")
"""espeak-ng voice variants (pitch, formants) the speaker-independent model's speakers take, never the
default one the test voices speak with: accent k takes variants k, k+6, ... (mod the list) up to
:data:`SI_VOICES_PER_ACCENT`."""

SI_VOICES_PER_ACCENT = 3
"""Voice variants an accent for the speaker-independent model (18 speakers). On the dev commands
(``tools/speaker_independent_dev.py --per-accent 3|5``) five gave the same WER, clean en-us / en-gb 0.016 /
0.041, in 8 min instead of 5."""

SI_NOISE_COPIES = 1
"""Noisy copies of each reading for the speaker-independent model adapted for noise (many speakers
already give it 18 readings of each prompt): dev commands at 10 dB (``tools/speaker_independent_dev.py
--snr 10``) WER en-us / en-gb 0.012 / 0.074, the model made in 16 min."""

SI_NOISE_SEED = 8_880_000
"""Seeds the speaker-independent enrollment's noise (speaker k: this + 100,000 k)."""


def speaker_independent_voices(exclude: Sequence[str] = (), per_accent: int = SI_VOICES_PER_ACCENT) -> list[str]:
    """The synthetic speakers of the speaker-independent model: each accent of :data:`SI_ACCENTS` but
    ``exclude`` with ``per_accent`` variants (``en-029+m2``...); none is a test voice (the test voices
    speak with espeak-ng's default variant, in accents not among these)."""
    unknown = [a for a in exclude if a not in SI_ACCENTS]
    if unknown:
        raise KnowbotError(f"not an accent of the speaker-independent model: {unknown[0]!r} (they are "
                           f"{', '.join(SI_ACCENTS)})", field="exclude")
    accents = [a for a in SI_ACCENTS if a not in exclude]
    if not accents:
        raise KnowbotError("no accent left for the speaker-independent model", field="exclude")
    if not 1 <= per_accent <= len(SI_VARIANTS):
        raise KnowbotError(f"per_accent must be 1..{len(SI_VARIANTS)}, not {per_accent!r}", field="per_accent")
    return [f"{a}+{SI_VARIANTS[(k + j * len(SI_ACCENTS)) % len(SI_VARIANTS)]}"
            for k, a in enumerate(SI_ACCENTS) if a in accents for j in range(per_accent)]


def speaker_independent_recordings(voices: Sequence[str], noise_db: float | None = None, *,
                                   copies: int = SI_NOISE_COPIES, prompts: Sequence[str] | None = None
                                   ) -> Iterator[tuple[np.ndarray, str, str]]:
    """Each of ``voices`` reading the enrollment prompts (:func:`enrollment_recordings`, with its own
    noise seeds): (samples, text, accent) triples, the accent the voice's without its variant."""
    for k, v in enumerate(voices):
        for x, t in enrollment_recordings(v, prompts, noise_db, copies=copies, seed=SI_NOISE_SEED + 100_000 * k):
            yield x, t, v.split("+")[0]


def speaker_independent_model(out_dir: str | Path, *, voices: Sequence[str] | None = None,
                              noise_db: float | None = None, copies: int = SI_NOISE_COPIES,
                              passes: int | None = None, prompts: Sequence[str] | None = None,
                              progress: bool | str = True) -> Path:
    """pocketsphinx's model MAP-adapted to synthetic speech in general, on many espeak-ng speakers that
    are not the test voices (:func:`speaker_independent_voices`), each reading the enrollment prompts and
    aligned with its own accent's pronunciations: a model that has never heard the speaker it is tested
    on, where :func:`enrolled_model` is adapted to that speaker. With ``noise_db`` each reading is also
    heard with ``copies`` draws of noise, denoised, in ``passes`` passes (:data:`NOISE_PASSES`). The
    model has no accent of its own: a recogniser is given the user's (``Recognizer(accent=...)``)."""
    from knowbot.language.adapt import adapt

    if passes is None:
        passes = NOISE_PASSES if noise_db is not None else 1
    voices = list(voices) if voices is not None else speaker_independent_voices()
    adapt(list(speaker_independent_recordings(voices, noise_db, copies=copies, prompts=prompts)), out_dir,
          overwrite=True, passes=passes, noise_db=noise_db, progress=progress)
    return Path(out_dir)


EXPERIMENT_NOISE_DB = 10.0
"""The SNR (dB) of the experiments' noisy rows, and of the noise their models are adapted for."""

MODEL_KINDS = ("adapted", "speaker-independent", "adapted from speaker-independent")
"""The experiments' adapted models (:func:`experiment_models`): each test voice's own (pocketsphinx's model
adapted on its enrollment), the speaker-independent one (other synthetic speakers), and each voice's
adapted from the speaker-independent one (its enrollment on top of the many speakers)."""


def _made_as(model_dir: Path, base: Path | None = None, *, accent_aligned: bool = False, **want: Any) -> bool:
    """Whether ``model_dir`` holds a MAP adaptation whose manifest has the ``want`` fields, with
    ``accent_aligned`` aligned on its accent's pronunciations (``accent_words``: every adaptation since
    that alignment came), and, with ``base``, made from that model as it is now (after its means were
    last written: a base made again since makes it stale, whatever made the base again)."""
    from knowbot.language.adapt import MANIFEST, load_adapted

    if not (model_dir / MANIFEST).is_file():
        return False
    try:
        m = load_adapted(model_dir)
        if base is not None and (model_dir / MANIFEST).stat().st_mtime_ns <= (base / "means").stat().st_mtime_ns:
            return False
    except (KnowbotError, OSError):
        return False
    want = {"method": "map", "base": "default" if base is None else str(base.resolve()), **want}
    return all(getattr(m, k) == v for k, v in want.items()) and not (accent_aligned and m.accent_words is None)


def experiment_models(where: str | Path, kinds: Sequence[str] = MODEL_KINDS, *,
                      voices: Sequence[str] = VOICES, noise_db: float = EXPERIMENT_NOISE_DB,
                      reuse: bool = True) -> tuple[dict[str, dict[tuple[str, float | None], Path]], list[str]]:
    """The adapted models the speech experiments compare, made in ``where``: for each of ``kinds``
    (:data:`MODEL_KINDS`) {(voice, None): the model for clean speech, (voice, noise_db): the model
    adapted for noise}, and the speaker-independent model's speakers (empty without it).

    - ``"adapted"``: :func:`enrolled_model` of each voice (``where/VOICE``, ``where/VOICE-10dB``);
    - ``"speaker-independent"``: :func:`speaker_independent_model`, one for every voice
      (``where/speaker-independent``, ``where/speaker-independent-10dB``);
    - ``"adapted from speaker-independent"``: :func:`enrolled_model` of each voice with the
      speaker-independent model as its base, the clean one for clean speech and the one for noise for
      noise (``where/VOICE-from-si``, ``where/VOICE-10dB-from-si``).

    With ``reuse`` a model already in ``where`` whose manifest says it was made so (its speakers'
    accents, utterances, noise, passes, denoising, base) is taken as it is, so a second experiment with
    the same ``--out`` does not make them again; a model adapted from one made again is made again."""
    from knowbot.language.adapt import enrollment_prompts
    from knowbot.language.denoise import ADAPTED_GAIN_FLOOR

    unknown = [k for k in kinds if k not in MODEL_KINDS]
    if unknown:
        raise KnowbotError(f"not a kind of model: {unknown[0]!r} (they are {', '.join(MODEL_KINDS)})", field="kinds")
    where = Path(where)
    n_prompts = len(enrollment_prompts())
    noises: tuple[float | None, ...] = (None, float(noise_db))
    tag = {None: "", float(noise_db): f"-{noise_db:g}dB"}

    def expected(noise: float | None, utterances: int, **more: Any) -> dict[str, Any]:
        return {"noise_db": noise, "passes": NOISE_PASSES if noise is not None else 1,
                "denoised": noise is not None, "denoise_floor": ADAPTED_GAIN_FLOOR if noise is not None else None,
                "utterances": utterances, **more}

    def enrolled(voice: str, noise: float | None, d: Path, base: Path | None) -> Path:
        copies = NOISE_COPIES if noise is not None else 0
        if reuse and _made_as(d, base, accent_aligned=True,
                              **expected(noise, n_prompts * (1 + copies), accent=voice, accents=())):
            return d
        what = f"enrollment {voice}" + ("" if base is None else " on the speaker-independent model") \
            + ("" if noise is None else f", clean + {NOISE_COPIES} x {noise:g} dB")
        return enrolled_model(voice, d, noise_db=noise, copies=NOISE_COPIES, base=base, progress=what)

    out: dict[str, dict[tuple[str, float | None], Path]] = {}
    si_voices: list[str] = []
    if "adapted" in kinds:
        out["adapted"] = {(v, n): enrolled(v, n, where / f"{v}{tag[n]}", None) for n in noises for v in voices}
    if "speaker-independent" in kinds or "adapted from speaker-independent" in kinds:
        si_voices = speaker_independent_voices()
        accents = tuple(dict.fromkeys(v.split("+")[0] for v in si_voices))
        title = f"speaker-independent model, {len(si_voices)} voices"
        si: dict[float | None, Path] = {}
        for n in noises:
            d = where / f"speaker-independent{tag[n]}"
            copies = SI_NOISE_COPIES if n is not None else 0
            if not (reuse and _made_as(d, **expected(n, len(si_voices) * n_prompts * (1 + copies), accent=None,
                                                     accents=accents))):
                speaker_independent_model(d, voices=si_voices, noise_db=n, copies=SI_NOISE_COPIES, progress=title + (
                    "" if n is None else f", clean + {SI_NOISE_COPIES} x {n:g} dB"))
            si[n] = d
        if "speaker-independent" in kinds:
            out["speaker-independent"] = {(v, n): si[n] for n in noises for v in voices}
        if "adapted from speaker-independent" in kinds:
            out["adapted from speaker-independent"] = {(v, n): enrolled(v, n, where / f"{v}{tag[n]}-from-si", si[n])
                                                       for n in noises for v in voices}
    return out, si_voices


def made_as_enrolled(model_dir: str | Path, voice: str, *, noise_db: float | None = None,
                     passes: int | None = None, base: str | Path | None = None) -> bool:
    """Whether ``model_dir`` holds a model :func:`enrolled_model` would make now for ``voice`` (its
    accent, aligned with it, denoised when noisy, its passes, from ``base`` as it is now): the dev
    tools reuse only such cached models (the number of noisy copies is theirs to say, in the name)."""
    from knowbot.language.denoise import ADAPTED_GAIN_FLOOR

    if passes is None:
        passes = NOISE_PASSES if noise_db is not None else 1
    noisy = noise_db is not None
    return _made_as(Path(model_dir), None if base is None else Path(base), accent_aligned=True, accent=voice,
                    noise_db=noise_db, passes=passes, denoised=noisy,
                    denoise_floor=ADAPTED_GAIN_FLOOR if noisy else None, accents=())


# ---------------------------------------------------------------------------------------------------
# The rejection experiment


@dataclass
class _Case:
    text: str
    group: str          # "in grammar" or an out-of-grammar category
    voice: str
    noise_db: float | None
    recognition: Any


def load_sentences(path: Path = DATA) -> dict[str, Any]:
    """The experiment's sentences and fallback grammar (``knowbot/experiments/data/speech_rejection.yaml``)."""
    with open(path, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def command_grammar(which: str = "sample") -> tuple[str, str]:
    """The grammar to test, with where it came from: ``"sample"``, the small grammar of the data file
    (the rejection margin was calibrated on it), or ``"commands"``, the language package's command
    grammar (``knowbot.language.jsgf.command_grammar()``; the sample one when it is not there)."""
    if which == "commands":
        try:
            from knowbot.language.jsgf import command_grammar as lead_grammar
        except ImportError:
            pass
        else:
            return lead_grammar(), "knowbot.language.jsgf.command_grammar()"
    elif which != "sample":
        raise KnowbotError(f"grammar must be 'sample' or 'commands', not {which!r}", field="grammar")
    return load_sentences()["grammar"], "the sample grammar of knowbot/experiments/data/speech_rejection.yaml"


def run_cases(rec: Any, sentences: dict[str, Any], part: str, voices: Sequence[str],
              noise_db: Sequence[float | None], seed: int = 0, progress: str | None = None) -> tuple[list[_Case], dict]:
    """Recognises the in-grammar and out-of-grammar sentences of ``part`` (``dev`` or ``test``)
    that the recogniser's active grammar does (resp. does not) accept."""
    groups: list[tuple[str, str]] = []
    dropped = {"in grammar, not accepted": [], "out of grammar, accepted": []}
    for s in sentences[part]["in_grammar"]:
        (groups.append((s, "in grammar")) if rec.accepts(s) else dropped["in grammar, not accepted"].append(s))
    oog = sentences[part]["out_of_grammar"]
    for cat, items in (oog.items() if isinstance(oog, dict) else [("out of grammar", oog)]):
        for s in items:
            (dropped["out of grammar, accepted"].append(s) if rec.accepts(s) else groups.append((s, cat)))
    cases: list[_Case] = []
    prog = Progress(progress, total=len(groups)) if progress else None
    for i, (s, g) in enumerate(groups):
        for v in voices:
            clean = _utterance_audio(s, v)
            for snr in noise_db:
                x = clean if snr is None else add_noise(clean, float(snr), seed=seed * 100003 + i)
                cases.append(_Case(s, g, v, snr, rec.recognize(x)))
        if prog:
            prog.step(s)
    return cases, dropped


def _pct(k: int, n: int) -> float | None:
    return None if n == 0 else round(100.0 * k / n, 1)


def oracle_threshold(cases: Iterable[_Case], max_false_rejection: float = 0.05,
                     weights: dict[str, float] | None = None) -> tuple[float | None, float | None]:
    """The margin threshold that rejects at most ``max_false_rejection`` of the in-grammar cases,
    and the % of out-of-grammar cases it rejects (cases rejected before the margin count as rejected);
    the margin with ``weights`` (the base model's by default)."""
    from knowbot.language.speech import Recognizer

    cs = list(cases)
    ig = sorted(Recognizer.margin(c.recognition.scores, weights) if c.recognition.scores else -1e9
                for c in cs if c.group == "in grammar")
    og = [Recognizer.margin(c.recognition.scores, weights) if c.recognition.scores else -1e9
          for c in cs if c.group != "in grammar"]
    if not ig or not og:
        return None, None
    k = int(max_false_rejection * len(ig))
    thr = ig[k]
    return round(thr, 2), _pct(sum(m < thr for m in og), len(og))


def _block(cases: list[_Case], grammar: str, model: str, rows: list[dict[str, Any]], summary: dict[str, Any],
           prefix: str, weights: dict[str, float] | None, noisy_weights: dict[str, float] | None = None) -> None:
    """Rows (per noise, set and voice) and summary figures (per noise) of one grammar x model block; the
    oracle thresholds are of the margin with ``weights`` (clean) and ``noisy_weights`` (noisy rows)."""
    groups = ["in grammar"] + sorted({c.group for c in cases if c.group != "in grammar"})
    for snr in sorted({c.noise_db for c in cases}, key=lambda n: -1 if n is None else n):
        for g in groups:
            for v in VOICES:
                cs = [c for c in cases if c.group == g and c.voice == v and c.noise_db == snr]
                if not cs:
                    continue
                row = {"grammar": grammar, "model": model, "noise": "clean" if snr is None else f"white {snr:g} dB",
                       "set": g, "voice": v, "utterances": len(cs),
                       "rejected %": _pct(sum(c.recognition.rejected for c in cs), len(cs))}
                if g == "in grammar":
                    row["correct %"] = _pct(sum(c.recognition.text == c.text and not c.recognition.rejected
                                                for c in cs), len(cs))
                rows.append(row)
        tag = "clean" if snr is None else f"{snr:g} dB"
        cs = [c for c in cases if c.noise_db == snr]
        ig = [c for c in cs if c.group == "in grammar"]
        og = [c for c in cs if c.group != "in grammar"]
        summary[f"{prefix}OOG rejected % ({tag})"] = _pct(sum(c.recognition.rejected for c in og), len(og))
        summary[f"{prefix}in-grammar wrongly rejected % ({tag})"] = _pct(sum(c.recognition.rejected for c in ig),
                                                                         len(ig))
        summary[f"{prefix}in-grammar WER ({tag})"] = round(wer([c.text for c in ig], [c.recognition.text for c in ig]), 4)
        thr, oog_at = oracle_threshold(cs, weights=weights if snr is None else noisy_weights)
        summary[f"{prefix}OOG rejected % at the oracle threshold ({tag}; 5 % in-grammar rejected)"] = oog_at
        if snr is None:
            oog, igr = summary[f"{prefix}OOG rejected % (clean)"] or 0.0, summary[f"{prefix}in-grammar wrongly rejected % (clean)"]
            summary[f"{prefix}target met (clean)"] = "yes" if oog >= 90.0 and igr is not None and igr <= 5.0 else "no"


@register("rejection", "Out-of-grammar rejection on espeak-ng speech: OOG rejected vs in-grammar wrongly rejected")
def rejection(data: Path, out: Path | None, *, adapted: bool = True,
              speaker_independent: bool = True, adapted_from_si: bool = True) -> ExperimentResult:
    """The held-out sentences of ``speech_rejection.yaml`` on its sample grammar (clean and 10 dB) and
    on the language package's command grammar (clean), with pocketsphinx's model, with ``adapted``
    with each voice's speaker-adapted model (:func:`enrolled_model`: the enrollment prompts read clean,
    for clean speech; clean plus ``NOISE_COPIES`` copies at 10 dB in ``NOISE_PASSES`` passes, for noisy
    speech), and with ``speaker_independent`` with the model adapted to other synthetic speakers
    (:func:`speaker_independent_model`, clean and for noise), which never heard the test voices, and
    with ``adapted_from_si`` with that model adapted to each voice on its enrollment
    (:func:`experiment_models`, which reuses the models a run with the same ``out`` left in
    ``out/enrolled``)."""
    import tempfile

    from knowbot.language.adapt import tools_missing
    from knowbot.language.speech import (ADAPTED_MARGIN_OFFSET, ADAPTED_MARGIN_WEIGHTS, ADAPTED_NOISY_MARGIN_OFFSET,
                                         ADAPTED_NOISY_MARGIN_WEIGHTS, MARGIN_OFFSET, SI_NOISY_MARGIN_OFFSET,
                                         SI_NOISY_MARGIN_WEIGHTS,
                                         Recognizer, espeak_available)

    if not espeak_available():
        raise KnowbotError("the rejection experiment needs espeak-ng: `apt-get install espeak-ng`")
    sentences = load_sentences()
    jsgf, source = command_grammar()
    big, big_source = command_grammar("commands")
    from knowbot.experiments.language import load_corpus

    spoken = [c["text"] for c in load_corpus()[::5] if c["context"] == "command"]
    big_sentences = {"test": {"in_grammar": spoken, "out_of_grammar": sentences["test"]["out_of_grammar"]}}
    rows: list[dict[str, Any]] = []
    summary: dict[str, Any] = {"grammar": source, "command grammar": big_source,
                               "target": ">= 90 % OOG rejected, <= 5 % in-grammar rejected (clean)"}
    notes = [f"{len(sentences['test']['in_grammar'])} in-grammar and the out-of-grammar held-out sentences (the 'test' "
             "part of speech_rejection.yaml); the margin's weights and offset were chosen on the separate 'dev' part",
             "speech is espeak-ng's, voices en-us and en-gb, padded with 0.25 s of silence; noisy rows add white "
             "noise at 10 dB SNR (speech level over noise power)",
             f"command grammar ({len(big)} bytes of JSGF): the spoken corpus commands of the command context (every "
             "5th of commands.yaml, as table-3.5 speaks them) and the same out-of-grammar sentences, clean",
             "each voice is recognised with its accent (Recognizer(accent=voice): the grammar words also take "
             "espeak-ng's pronunciations in that voice)"]
    models: list[tuple[str, dict[tuple[str, float | None], dict[str, Any]]]] = [
        ("pocketsphinx", {(v, n): {"accent": v} for v in VOICES for n in (None, EXPERIMENT_NOISE_DB)})]
    missing = tools_missing()
    tmp = tempfile.TemporaryDirectory(prefix="knowbot-enrolled-")
    where = Path(out) / "enrolled" if out is not None else Path(tmp.name)
    kinds = [k for k, on in (("adapted", adapted), ("speaker-independent", speaker_independent),
                             ("adapted from speaker-independent", adapted_from_si)) if on]
    if kinds and missing:
        notes.append("adapted rows left out: no " + ", ".join(missing) + " (Debian packages)")
    elif kinds:
        made, si_voices = experiment_models(where, kinds)
        for kind in kinds:  # every voice with its accent (an enrolled model has it already)
            models.append((kind, {(v, n): {"model": made[kind][(v, n)], "accent": v} for v in VOICES
                                  for n in (None, EXPERIMENT_NOISE_DB)}))
        enrollment = ("the 150 enrollment prompts (knowbot/language/data/enrollment.txt), read clean for the clean "
                      f"rows; for the noisy rows each reading also heard with {NOISE_COPIES} draws of noise at 10 dB "
                      f"(other seeds than the tests'), adapted in {NOISE_PASSES} passes, the noisy readings denoised "
                      "(knowbot.language.denoise), as is what that model hears; each reading aligned with the "
                      "voice's own pronunciations")
        if adapted:
            notes.append("adapted: MAP adaptation of pocketsphinx's model to each voice on " + enrollment + "; the "
                         "margin is the adapted models' (ADAPTED_MARGIN_WEIGHTS, ADAPTED_MARGIN_OFFSET; for the "
                         "models adapted for noise ADAPTED_NOISY_MARGIN_*)")
        if si_voices:
            notes.append(f"speaker-independent: pocketsphinx's model MAP-adapted on the enrollment prompts read by "
                         f"{len(si_voices)} other espeak-ng speakers ({', '.join(si_voices)}; never a test voice), "
                         "each reading aligned with its accent's pronunciations; for noise each reading also heard "
                         f"with {SI_NOISE_COPIES} draw(s) at 10 dB, denoised, in {NOISE_PASSES} passes; each test "
                         "voice is recognised with its accent, with the adapted models' clean margin "
                         "(ADAPTED_MARGIN_*) and, for noise, a margin of its own (SI_NOISY_MARGIN_*)")
        if adapted_from_si:
            notes.append("adapted from speaker-independent: the speaker-independent model (clean, or the one for "
                         "noise) MAP-adapted to each voice on " + enrollment + "; the adapted models' margins")
    t_cpu = {"sample": 0.0, "command": 0.0}
    t_audio = {"sample": 0.0, "command": 0.0}
    dropped_all: dict[str, list[str]] = {}
    with tmp:
        for model, kws in models:
            weights = ADAPTED_MARGIN_WEIGHTS if model != "pocketsphinx" else None
            noisy_weights = {"pocketsphinx": None, "speaker-independent": SI_NOISY_MARGIN_WEIGHTS}.get(
                model, ADAPTED_NOISY_MARGIN_WEIGHTS)
            for grammar, g_jsgf, sents, noises in (("sample", jsgf, sentences, (None, EXPERIMENT_NOISE_DB)),
                                                   ("command", big, big_sentences, (None,))):
                cases: list[_Case] = []
                for v in VOICES:
                    for snr in noises:
                        rec = Recognizer({"commands": g_jsgf}, **kws[(v, snr)])
                        t0 = time.process_time()
                        cs, dropped = run_cases(rec, sents, "test", (v,), (snr,),
                                                progress=f"rejection, {grammar} grammar, {model}, {v}, "
                                                         f"{'clean' if snr is None else f'{snr:g} dB'}")
                        t_cpu[grammar] += time.process_time() - t0
                        t_audio[grammar] += sum(c.recognition.seconds for c in cs)
                        cases += cs
                        for k, items in dropped.items():
                            dropped_all.setdefault(f"{k} by the {grammar} grammar", items)
                prefix = ("" if grammar == "sample" else "command grammar: ") + (f"{model}: " if model != "pocketsphinx" else "")
                _block(cases, grammar, model, rows, summary, prefix, weights, noisy_weights)
                if model == "pocketsphinx" and grammar == "sample" and out is not None:
                    import json

                    (out / "rejection_cases.json").write_text(json.dumps(
                        [{"text": c.text, "set": c.group, "voice": c.voice, "noise_db": c.noise_db,
                          **c.recognition.to_dict(), "scores": c.recognition.scores} for c in cases], indent=1))
    summary["margin offset (shipped)"] = MARGIN_OFFSET
    if len(models) > 1:
        summary["adapted margin offsets (shipped: clean, adapted for noise)"] = [ADAPTED_MARGIN_OFFSET,
                                                                                ADAPTED_NOISY_MARGIN_OFFSET]
    if any(m == "speaker-independent" for m, _ in models):
        summary["speaker-independent margin offsets (shipped: clean, for noise)"] = [ADAPTED_MARGIN_OFFSET,
                                                                                    SI_NOISY_MARGIN_OFFSET]
    for g in ("sample", "command"):
        summary[f"recognition CPU x real time, {g} grammar (both passes)"] = \
            round(t_cpu[g] / t_audio[g], 4) if t_audio[g] else None
    for k, v in dropped_all.items():
        if v:
            notes.append(f"left out ({k}): " + "; ".join(v))
    return ExperimentResult("rejection", "Out-of-grammar rejection (espeak-ng speech, pocketsphinx JSGF + phone loop)",
                            ["grammar", "model", "noise", "set", "voice", "utterances", "rejected %", "correct %"], rows,
                            summary,
                            reference="issue 5 targets: >= 90 % of out-of-grammar utterances rejected with <= 5 % "
                                      "of in-grammar ones rejected (the thesis reports no rejection figure)",
                            notes=notes)
