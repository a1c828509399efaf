"""Speech in and out, offline: recognition with pocketsphinx on JSGF grammars, synthesis with espeak-ng.

Recognition (:class:`Recognizer`) decodes an utterance on the active JSGF grammar, then measures how
well the grammar's path explains the audio: its acoustic scores per frame, which pocketsphinx gives
relative to the best of all the acoustic model's states in each frame, against an unconstrained loop of
phones over the same frames (run on the grammar pass's own senone scores:
:mod:`knowbot.language.phone_loop`), so an utterance outside the grammar
(which a grammar search always forces onto some sentence of the grammar) is *rejected* with a reason
instead of being taken for a command. Longer recordings and
streams are split into utterances by pocketsphinx's voice-activity endpointer
(:func:`split_utterances`, :meth:`Recognizer.recognize_stream`).

Audio comes as a WAV file or bytes (any sample rate, mono or multi-channel, 8/16/24/32-bit PCM or
float) or a numpy array; everything is converted to 16 kHz mono 16-bit (:func:`load_audio`).

Synthesis (:func:`synthesize`, :func:`speak`, :func:`voices`) runs the ``espeak-ng`` program.

Example::

    from knowbot.language.speech import Recognizer, synthesize
    jsgf = "#JSGF V1.0; grammar nav; public <cmd> = go to the (kitchen | office);"
    rec = Recognizer({"nav": jsgf})
    r = rec.recognize(synthesize("go to the kitchen"))
    r.text, r.rejected        # ('go to the kitchen', False)
"""
from __future__ import annotations

import io
import math
import os
import re
import shutil
import subprocess
import tempfile
import time
import wave
import weakref
from dataclasses import dataclass, field
from math import gcd
from pathlib import Path
from typing import Any, Iterable, Iterator, Mapping, Union

import numpy as np

from knowbot.errors import KnowbotError
from knowbot.language.fsg import WEIGHTINGS, WordGraph, compile_jsgf

SAMPLE_RATE = 16000
"""The recogniser's sample rate (Hz): every input is resampled to it."""

PHONE_LOOP = "_phone_loop"
"""Name of the recogniser's internal phone-loop search (names starting with ``_`` are reserved)."""

Audio = Union[str, os.PathLike, bytes, bytearray, np.ndarray]
"""A WAV file path, the bytes of a WAV file, or samples (numpy, 16 kHz unless a rate is given)."""


# ---------------------------------------------------------------------------------------------------
# Audio input and output


def load_audio(source: Audio, sample_rate: int | None = None) -> np.ndarray:
    """Reads audio and converts it to what the recogniser takes: 16 kHz, mono, int16.

    Args:
        source: a WAV file path, the bytes of a WAV file, or a numpy array of samples, shape
            ``(n,)`` or ``(n, channels)``: integers (int16 full scale; int32 and uint8 are
            rescaled) or floats in [-1, 1].
        sample_rate: the rate of a numpy array (default 16000); not used for WAV input, whose
            header gives it.

    Returns:
        int16 samples at 16 kHz (channels averaged; other rates resampled polyphase).

    Raises:
        KnowbotError: a missing or unreadable file, bytes that are not WAV, an array of the wrong
            shape or type, a non-positive sample rate, NaN or infinite samples.
    """
    path: str | None = None
    if isinstance(source, np.ndarray):
        data, rate = source, SAMPLE_RATE if sample_rate is None else int(sample_rate)
    elif isinstance(source, (bytes, bytearray)):
        data, rate = _read_wav(io.BytesIO(bytes(source)), "<bytes>")
    elif isinstance(source, (str, os.PathLike)):
        path = str(source)
        p = Path(path)
        if not p.is_file():
            raise KnowbotError("no such audio file", path=path)
        with open(p, "rb") as fh:
            data, rate = _read_wav(fh, path)
    else:
        raise KnowbotError(f"audio must be a WAV path, WAV bytes or a numpy array, not {type(source).__name__}")
    if rate <= 0:
        raise KnowbotError(f"sample rate must be positive, not {rate}", path=path, field="sample_rate")
    return _to_int16_mono_16k(np.asarray(data), rate, path)


def _read_wav(fh: Any, name: str) -> tuple[np.ndarray, int]:
    from scipy.io import wavfile

    head = fh.read(12)
    if len(head) == 0:
        raise KnowbotError("the audio is empty (0 bytes), not a WAV file", path=name)
    if len(head) < 12 or head[:4] not in (b"RIFF", b"RIFX", b"RF64") or head[8:12] != b"WAVE":
        raise KnowbotError("not a WAV file (no RIFF/WAVE header); convert it, e.g. "
                           "`sox in.mp3 -r 16000 -c 1 out.wav`", path=name)
    fh.seek(0)
    try:
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # chunks scipy does not know (LIST, ...) are skipped
            rate, data = wavfile.read(fh)
    except Exception as e:  # scipy raises ValueError and others for damaged files
        raise KnowbotError(f"cannot read this WAV file: {e}", path=name) from None
    return data, int(rate)


def _to_int16_mono_16k(data: np.ndarray, rate: int, path: str | None) -> np.ndarray:
    if data.ndim == 2:
        channels_last = data.shape[1] <= data.shape[0] or data.shape[1] <= 8
        data = data if channels_last else data.T
    elif data.ndim != 1:
        raise KnowbotError(f"audio samples must have shape (n,) or (n, channels), not {data.shape}", path=path)
    if data.dtype.kind == "f":
        x = data.astype(np.float64)
        if not np.all(np.isfinite(x)):
            raise KnowbotError("the audio has NaN or infinite samples", path=path)
        x = x * 32767.0
    elif data.dtype == np.uint8:  # 8-bit WAV is unsigned, centred on 128
        x = (data.astype(np.float64) - 128.0) * 256.0
    elif data.dtype.kind in "iu":
        bits = data.dtype.itemsize * 8
        x = data.astype(np.float64) * (32768.0 / 2.0 ** (bits - 1)) if bits != 16 else data.astype(np.float64)
    else:
        raise KnowbotError(f"audio samples must be integers or floats, not {data.dtype}", path=path)
    if x.ndim == 2:
        x = x.mean(axis=1)
    if rate != SAMPLE_RATE and len(x):
        from scipy.signal import resample_poly

        g = gcd(SAMPLE_RATE, rate)
        x = resample_poly(x, SAMPLE_RATE // g, rate // g)
    return np.clip(np.round(x), -32768, 32767).astype(np.int16)


def write_wav(path: str | os.PathLike, samples: np.ndarray, sample_rate: int = SAMPLE_RATE) -> Path:
    """Writes int16 (or float in [-1, 1]) mono samples as a 16-bit PCM WAV file; returns the path."""
    x = np.asarray(samples)
    if x.dtype.kind == "f":
        x = np.clip(np.round(x * 32767.0), -32768, 32767)
    x = x.astype("<i2")
    p = Path(path)
    try:
        with open(p, "wb") as fh, wave.open(fh, "wb") as w:
            w.setnchannels(1)
            w.setsampwidth(2)
            w.setframerate(int(sample_rate))
            w.writeframes(x.tobytes())
    except OSError as e:
        raise KnowbotError(f"cannot write the WAV file: {e.strerror or e}", path=str(p)) from None
    return p


# ---------------------------------------------------------------------------------------------------
# Synthesis with espeak-ng


@dataclass(frozen=True)
class Voice:
    """An espeak-ng voice: ``name`` is what ``voice=`` takes (a language such as ``en-us``, or a
    voice file such as ``gmw/en-US``); add a variant with ``+``: ``en-us+f3``."""
    name: str
    language: str
    gender: str
    file: str
    description: str


def espeak_available() -> bool:
    """Whether the ``espeak-ng`` program is on the PATH."""
    return shutil.which("espeak-ng") is not None


def _espeak() -> str:
    exe = shutil.which("espeak-ng")
    if exe is None:
        raise KnowbotError("espeak-ng is not installed: `apt-get install espeak-ng` (Debian), "
                           "or `make deps`")
    return exe


def voices(language: str | None = None, variants: bool = False) -> list[Voice]:
    """The installed espeak-ng voices, optionally those of one language (``"en"``), or with
    ``variants=True`` the variants (``f3``, ``m2``, ...) that ``voice+variant`` takes.

    Raises:
        KnowbotError: espeak-ng is not installed.
    """
    arg = "--voices=variant" if variants else (f"--voices={language}" if language else "--voices")
    out = subprocess.run([_espeak(), arg], capture_output=True, text=True, timeout=30).stdout
    found: list[Voice] = []
    for line in out.splitlines()[1:]:
        parts = line.split()
        if len(parts) < 5:
            continue
        lang, gender, desc, vfile = parts[1], parts[2].split("/")[-1], parts[3], parts[4]
        name = vfile.split("/")[-1] if variants else lang
        found.append(Voice(name=name, language=lang, gender={"M": "male", "F": "female"}.get(gender, "-"),
                           file=vfile, description=desc.replace("_", " ")))
    return found


def check_voice(voice: Any, field: str = "voice") -> str:
    """``voice`` if it has the form of an espeak-ng voice name (``en-gb``, ``en-us+f3``, ``gmw/en-GB-x-rp``),
    else KnowbotError naming ``field``. Whether espeak-ng has the voice is for espeak-ng to say."""
    if not isinstance(voice, str) or not re.fullmatch(r"[A-Za-z0-9_\-/]+(\+[A-Za-z0-9_\-]+)?", voice):
        raise KnowbotError(f"not a voice name: {voice!r} (e.g. en-us, en-gb, en-us+f3; see `knowbot say "
                           "--list-voices`)", field=field)
    return voice


def _espeak_args(voice: str, speed: int, pitch: int | None) -> list[str]:
    check_voice(voice)
    if not 80 <= int(speed) <= 450:
        raise KnowbotError(f"speed must be 80..450 words per minute, not {speed}", field="speed")
    args = ["-v", voice, "-s", str(int(speed))]
    if pitch is not None:
        if not 0 <= int(pitch) <= 99:
            raise KnowbotError(f"pitch must be 0..99, not {pitch}", field="pitch")
        args += ["-p", str(int(pitch))]
    return args


def _run_espeak(args: list[str], text: str) -> subprocess.CompletedProcess:
    if not isinstance(text, str) or not text.strip():
        raise KnowbotError("nothing to say: the text is empty", field="text")
    # The text goes on stdin, so a text beginning with '-' is never taken for an option.
    r = subprocess.run([_espeak(), *args, "--stdin"], input=text.encode("utf-8"), capture_output=True,
                       timeout=max(30.0, len(text) / 5.0))
    if r.returncode != 0:
        msg = r.stderr.decode("utf-8", "replace").strip() or f"exit status {r.returncode}"
        field_ = "voice" if "voice" in msg.lower() else None
        raise KnowbotError(f"espeak-ng failed: {msg}", field=field_)
    return r


def synthesize(text: str, path: str | os.PathLike | None = None, voice: str = "en-us", speed: int = 175,
               sample_rate: int = SAMPLE_RATE, pitch: int | None = None) -> Path | np.ndarray:
    """Speaks ``text`` with espeak-ng, into a WAV file or into memory.

    Args:
        text: what to say (plain text).
        path: the WAV file to write; without it the samples are returned.
        voice: an espeak-ng voice (``en-us``, ``en-gb``, ``en-us+f3`` ...; see :func:`voices`).
        speed: words per minute, 80..450 (espeak-ng's default is 175).
        sample_rate: the output rate (espeak-ng speaks at 22050 Hz; this resamples).
        pitch: 0..99 (espeak-ng's default 50).

    Returns:
        the path written, or int16 mono samples at ``sample_rate``.

    Raises:
        KnowbotError: espeak-ng missing, an unknown voice, empty text, a speed or pitch out of range,
            a path that cannot be written.

    To play on the sound device use :func:`speak`.
    """
    args = _espeak_args(voice, speed, pitch)
    if int(sample_rate) <= 0:
        raise KnowbotError(f"sample_rate must be positive, not {sample_rate}", field="sample_rate")
    with tempfile.TemporaryDirectory(prefix="knowbot-say-") as tmp:
        raw = Path(tmp) / "say.wav"
        _run_espeak([*args, "-w", str(raw)], text)
        from scipy.io import wavfile

        rate, data = wavfile.read(raw)
    x = np.asarray(data, dtype=np.float64)
    if x.ndim == 2:
        x = x.mean(axis=1)
    if rate != sample_rate and len(x):
        from scipy.signal import resample_poly

        g = gcd(int(sample_rate), int(rate))
        x = resample_poly(x, int(sample_rate) // g, int(rate) // g)
    samples = np.clip(np.round(x), -32768, 32767).astype(np.int16)
    if path is None:
        return samples
    return write_wav(path, samples, sample_rate)


def sound_device_available() -> bool:
    """Whether there is somewhere to play sound: an ALSA device or a PulseAudio/PipeWire server."""
    if os.environ.get("PULSE_SERVER"):
        return True
    runtime = os.environ.get("XDG_RUNTIME_DIR", f"/run/user/{os.getuid()}")
    if Path(runtime, "pulse", "native").exists() or Path(runtime, "pipewire-0").exists():
        return True
    snd = Path("/dev/snd")
    return snd.is_dir() and any(p.name.startswith("pcm") for p in snd.iterdir())


def speak(text: str, voice: str = "en-us", speed: int = 175, pitch: int | None = None) -> None:
    """Says ``text`` on the sound device with espeak-ng.

    Raises:
        KnowbotError: no sound device (write a file with :func:`synthesize` instead), espeak-ng
            missing or failing, bad arguments as for :func:`synthesize`.
    """
    args = _espeak_args(voice, speed, pitch)
    if not sound_device_available():
        raise KnowbotError("no sound device (no /dev/snd PCM device, no PulseAudio or PipeWire server): "
                           "write a WAV file instead (`knowbot say TEXT -o out.wav`)")
    _run_espeak(args, text)


# ---------------------------------------------------------------------------------------------------
# Pronunciations: espeak-ng's IPA mapped to the acoustic model's ARPAbet phones

ARPABET = frozenset("AA AE AH AO AW AY B CH D DH EH ER EY F G HH IH IY JH K L M N NG OW OY P R S SH T TH "
                    "UH UW V W Y Z ZH".split())
"""The phones of pocketsphinx's US English model (plus SIL, which words never use)."""

_IPA: dict[str, str] = {
    # vowels and diphthongs
    "ɪ": "IH", "ᵻ": "IH", "i": "IY", "iː": "IY", "ɛ": "EH", "e": "EH", "eɪ": "EY", "æ": "AE", "a": "AE",
    "aɪ": "AY", "aʊ": "AW", "ɑ": "AA", "ɑː": "AA", "ɒ": "AA", "ɔ": "AO", "ɔː": "AO", "ɔɪ": "OY",
    "oʊ": "OW", "əʊ": "OW", "o": "OW", "oː": "AO", "ʊ": "UH", "u": "UW", "uː": "UW", "ʌ": "AH", "ə": "AH",
    "ɐ": "AH", "ɚ": "ER", "ɜ": "ER", "ɜː": "ER", "ɝ": "ER", "aɪɚ": "AY ER", "aɪə": "AY ER", "aʊɚ": "AW ER",
    "aʊə": "AW ER", "ɪɹ": "IH R", "ɪə": "IH R", "iə": "IY AH", "ɛɹ": "EH R", "ɛə": "EH R", "eə": "EH R",
    "ʊɹ": "UH R", "ʊə": "UH R", "oːɹ": "AO R", "ɔːɹ": "AO R", "ɑːɹ": "AA R", "əl": "AH L", "ɔːl": "AO L",
    # consonants
    "p": "P", "b": "B", "t": "T", "d": "D", "k": "K", "ɡ": "G", "g": "G", "f": "F", "v": "V", "θ": "TH",
    "ð": "DH", "s": "S", "z": "Z", "ʃ": "SH", "ʒ": "ZH", "h": "HH", "m": "M", "n": "N", "ŋ": "NG",
    "l": "L", "ɫ": "L", "ɹ": "R", "r": "R", "ɾ": "T", "ʔ": "T", "j": "Y", "w": "W", "ʍ": "W", "tʃ": "CH",
    "dʒ": "JH", "x": "K", "ç": "HH", "n̩": "AH N", "l̩": "AH L", "m̩": "AH M", "ɬ": "L", "ʲ": "",
}
_IPA_IGNORED = "ˈˌ\u200d\u0361-‿|"  # stress, zero-width joiner, tie bars, syllable marks


def ipa_to_arpabet(segments: Iterable[str]) -> list[str]:
    """Maps espeak-ng's IPA phoneme segments (``espeak-ng -q --ipa --sep=_`` output split on ``_``)
    to ARPAbet phones. \\raises KnowbotError for a segment with no mapping."""
    phones: list[str] = []
    for seg in segments:
        s = "".join(ch for ch in seg if ch not in _IPA_IGNORED)
        if not s:
            continue
        mapped = _IPA.get(s)
        if mapped is None:
            mapped = _IPA.get(s.replace("ː", ""))
        if mapped is None:  # greedy longest match inside an unusual segment
            out, k = [], 0
            while k < len(s):
                for n in range(min(4, len(s) - k), 0, -1):
                    m = _IPA.get(s[k:k + n])
                    if m is not None:
                        out.append(m)
                        k += n
                        break
                else:
                    if s[k] == "ː":
                        k += 1
                        continue
                    raise KnowbotError(f"no ARPAbet phone for espeak-ng's IPA {s[k]!r} (in {seg!r})",
                                       field="phones")
            mapped = " ".join(o for o in out if o)
        phones += mapped.split()
    return phones


def pronounce(word: str, voice: str = "en-us") -> str:
    """An ARPAbet pronunciation of ``word`` from espeak-ng's letter-to-sound rules and lexicon.

    Returns:
        space-separated phones, e.g. ``pronounce("quokka") == "K W AA K AH"``.

    Raises:
        KnowbotError: espeak-ng missing, a word that is not a single token of letters (digits,
            apostrophes and hyphens allowed), or espeak-ng output that does not map to phones.
    """
    _check_word(word)
    r = _run_espeak(["-v", voice, "-q", "--ipa", "--sep=_"], word.replace("-", " "))
    ipa = r.stdout.decode("utf-8", "replace").split()
    phones = ipa_to_arpabet(s for tok in ipa for s in tok.split("_"))
    if not phones:
        raise KnowbotError(f"espeak-ng gives no pronunciation for {word!r}", field="word")
    return " ".join(phones)


def pronounce_many(words: Iterable[str], voice: str = "en-us") -> dict[str, str]:
    """:func:`pronounce` for many words in one espeak-ng run (one word a line): word -> ARPAbet phones.
    Words espeak-ng gives no phones for, or that are not words (:func:`pronounce`), are left out.

    Raises:
        KnowbotError: espeak-ng missing, or a voice it does not have.
    """
    todo = []
    for w in dict.fromkeys(words):
        try:
            _check_word(w)
        except KnowbotError:
            continue
        todo.append(w)
    if not todo:
        return {}
    # espeak-ng reading its standard input without --stdin speaks it a line at a time: one output line a word
    try:
        r = subprocess.run([_espeak(), "-v", voice, "-q", "--ipa", "--sep=_"],
                           input="\n".join(w.replace("-", " ") for w in todo).encode("utf-8"),
                           capture_output=True, timeout=max(30.0, len(todo) / 20.0))
    except subprocess.TimeoutExpired:
        raise KnowbotError(f"espeak-ng took too long to pronounce {len(todo)} words", field="voice") from None
    if r.returncode != 0:
        msg = r.stderr.decode("utf-8", "replace").strip() or f"exit status {r.returncode}"
        raise KnowbotError(f"espeak-ng failed: {msg}", field="voice" if "voice" in msg.lower() else None)
    lines = [ln for ln in r.stdout.decode("utf-8", "replace").splitlines() if ln.strip()]
    out: dict[str, str] = {}
    if len(lines) != len(todo):  # the lines did not come out one a word: one run each
        for w in todo:
            try:
                out[w] = pronounce(w, voice)
            except KnowbotError:
                pass
        return out
    for w, ln in zip(todo, lines):
        try:
            phones = ipa_to_arpabet(seg for tok in ln.split() for seg in tok.split("_"))
        except KnowbotError:
            continue
        if phones:
            out[w] = " ".join(phones)
    return out


_WORD_RE = re.compile(r"[^\W_](?:[\w'\-.]*[^\W_])?", re.UNICODE)


def _check_word(word: str) -> None:
    if not isinstance(word, str) or not _WORD_RE.fullmatch(word):
        raise KnowbotError(f"cannot add {word!r}: a word is one token of letters or digits "
                           "(apostrophes, dots and hyphens inside allowed)", field="word")


# ---------------------------------------------------------------------------------------------------
# JSGF checking (pocketsphinx aborts the process on some malformed grammars, so they are checked first)

_JSGF_TOKEN = re.compile(r"""
    (?P<space>\s+)
  | (?P<rule><[^<>\s]+>)
  | (?P<weight>/[^/]*/)
  | (?P<tag>\{[^}]*\})
  | (?P<quote>"[^"]*")
  | (?P<op>[()\[\]|*+=;])
  | (?P<word>[^\s<>/{}"()\[\]|*+=;]+)
""", re.VERBOSE)


def jsgf_words(jsgf: str, name: str = "grammar") -> list[str]:
    """Checks a JSGF grammar the way the recogniser needs it and returns its words (first use order).

    Checks: a ``grammar NAME;`` header, rules ``[public] <name> = expansion;`` with balanced
    ``()`` and ``[]``, at least one public rule, every referenced rule defined, weights ``/w/`` only
    at the start of alternatives and on all alternatives of a choice. Imports are not supported.

    Raises:
        KnowbotError: the problem, with ``field`` = the grammar's name.
    """
    if not isinstance(jsgf, str) or not jsgf.strip():
        raise KnowbotError("the grammar is empty", field=name)
    text = re.sub(r"/\*.*?\*/", " ", jsgf, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    text = re.sub(r"^\s*#JSGF[^;]*;", " ", text)
    m = re.match(r"\s*grammar\s+([\w.]+)\s*;", text)
    if not m:
        raise KnowbotError("a JSGF grammar starts with '#JSGF V1.0;' and 'grammar NAME;'", field=name)
    body = text[m.end():]
    if re.search(r"(^|;)\s*import\b", body):
        raise KnowbotError("JSGF imports are not supported: put the rules in one grammar", field=name)
    rules: dict[str, list[tuple[str, str]]] = {}
    public = 0
    for raw in _split_rules(body, name):
        mm = re.match(r"\s*(public\s+)?<([^<>\s]+)>\s*=(.*)$", raw, flags=re.S)
        if not mm:
            raise KnowbotError(f"not a rule definition: {raw.strip()[:60]!r}", field=name)
        rname = mm.group(2)
        if rname in rules:
            raise KnowbotError(f"rule <{rname}> is defined twice", field=name)
        rules[rname] = _tokens(mm.group(3), name, rname)
        public += bool(mm.group(1))
    if not public:
        raise KnowbotError("the grammar has no public rule", field=name)
    words: list[str] = []
    seen: set[str] = set()
    for rname, toks in rules.items():
        _check_expansion(toks, name, rname)
        for kind, val in toks:
            if kind == "rule":
                ref = val[1:-1].split(".")[-1]
                if ref not in rules and ref not in ("NULL", "VOID", "GARBAGE"):
                    raise KnowbotError(f"rule <{rname}> uses <{ref}>, which is not defined", field=name)
            elif kind == "word" and val not in seen:
                seen.add(val)
                words.append(val)
    return words


def _split_rules(body: str, name: str) -> list[str]:
    out, cur, depth = [], [], 0
    for tok in _JSGF_TOKEN.finditer(body):
        kind, val = tok.lastgroup, tok.group()
        if kind == "op" and val == ";":
            out.append("".join(cur))
            cur = []
        else:
            cur.append(val)
    pos = sum(len(t.group()) for t in _JSGF_TOKEN.finditer(body))
    if pos != len(body):
        raise KnowbotError(f"unexpected text in the grammar near {body[pos:pos + 30]!r}", field=name)
    if "".join(cur).strip():
        raise KnowbotError(f"the last rule does not end with ';': {''.join(cur).strip()[:60]!r}", field=name)
    return [r for r in out if r.strip()]


def _tokens(expansion: str, name: str, rname: str) -> list[tuple[str, str]]:
    toks = []
    for t in _JSGF_TOKEN.finditer(expansion):
        kind = t.lastgroup or ""
        if kind == "space":
            continue
        if kind == "quote":
            raise KnowbotError(f"rule <{rname}>: quoted tokens are not supported ({t.group()})", field=name)
        if kind == "op" and t.group() == "=":
            raise KnowbotError(f"rule <{rname}>: '=' inside a rule (a missing ';' before it?)", field=name)
        toks.append((kind, t.group()))
    if not any(k in ("word", "rule") for k, _ in toks):
        raise KnowbotError(f"rule <{rname}> is empty", field=name)
    return toks


def _check_expansion(toks: list[tuple[str, str]], name: str, rname: str) -> None:
    # A stack of choices; each choice records, per alternative, whether it began with a weight.
    stack: list[tuple[str, list[bool], list[bool]]] = [("", [], [False])]  # (closer, weights, empty)
    at_start = True
    for kind, val in toks:
        closer, weighted, empty = stack[-1]
        if kind == "weight":
            if not at_start:
                raise KnowbotError(f"rule <{rname}>: a weight {val} must begin an alternative", field=name)
            try:
                w = float(val[1:-1])
            except ValueError:
                raise KnowbotError(f"rule <{rname}>: weight {val} is not a number", field=name) from None
            if not (w >= 0 and math.isfinite(w)):
                raise KnowbotError(f"rule <{rname}>: weight {val} must be a non-negative number", field=name)
            weighted.append(True)
            at_start = False
            continue
        if kind == "op" and val in "([":
            if at_start:
                weighted.append(False)
            empty[-1] = False
            stack.append((")" if val == "(" else "]", [], [True]))
            at_start = True
            continue
        if kind == "op" and val in ")]":
            if closer != val:
                raise KnowbotError(f"rule <{rname}>: unbalanced {val!r}", field=name)
            _close_choice(weighted, empty, name, rname)
            stack.pop()
            at_start = False
            continue
        if kind == "op" and val == "|":
            if empty[-1]:
                raise KnowbotError(f"rule <{rname}>: an empty alternative before '|'", field=name)
            empty.append(True)
            at_start = True
            continue
        if kind == "op" and val in "*+":
            if at_start:
                raise KnowbotError(f"rule <{rname}>: {val!r} follows nothing", field=name)
            continue
        if kind in ("word", "rule"):
            if at_start:
                weighted.append(False)
            empty[-1] = False
            at_start = False
        # tags are free
    closer, weighted, empty = stack[-1]
    if len(stack) != 1:
        raise KnowbotError(f"rule <{rname}>: a '{stack[-1][0] == ')' and '(' or '['}' is not closed", field=name)
    _close_choice(weighted, empty, name, rname)


def _close_choice(weighted: list[bool], empty: list[bool], name: str, rname: str) -> None:
    if empty and empty[-1] and len(empty) > 1:
        raise KnowbotError(f"rule <{rname}>: an empty alternative after '|'", field=name)
    if any(weighted) and not all(weighted):
        raise KnowbotError(f"rule <{rname}>: when one alternative has a weight, all must", field=name)


# ---------------------------------------------------------------------------------------------------
# Endpointing


@dataclass(frozen=True)
class Utterance:
    """A stretch of speech found in a longer recording: times in seconds from its start."""
    start: float
    end: float
    samples: np.ndarray = field(repr=False)


def split_utterances(audio: Audio, sample_rate: int | None = None, *, window: float = 0.3,
                     ratio: float = 0.9, vad_mode: int = 0) -> list[Utterance]:
    """Splits a recording into utterances with pocketsphinx's voice-activity endpointer.

    Args:
        audio: as for :func:`load_audio`.
        window: seconds of audio over which speech/non-speech is decided (0.3).
        ratio: fraction of the window that must be speech (or silence) to switch (0.9).
        vad_mode: 0 (loose) .. 3 (strict) voice-activity detection.

    Returns:
        the utterances in order (none for silence).
    """
    x = load_audio(audio, sample_rate)
    return list(_endpoint_blocks([x], window=window, ratio=ratio, vad_mode=vad_mode))


def _speech_seconds(x: np.ndarray) -> float:
    """Seconds of voiced frames by pocketsphinx's VAD (loose)."""
    from pocketsphinx import Vad

    vad = Vad(Vad.LOOSE, SAMPLE_RATE)
    n = vad.frame_bytes // 2
    voiced = sum(vad.is_speech(x[i:i + n].tobytes()) for i in range(0, len(x) - n + 1, n))
    return voiced * n / SAMPLE_RATE


# ---------------------------------------------------------------------------------------------------
# Recognition


@dataclass(frozen=True)
class Word:
    """A recognised word: times in seconds from the start of the utterance, and its acoustic score
    per frame relative to each frame's best senone (minus the phone loop's over the same frames when
    the recogniser runs one; 0 = as good as the unconstrained reference)."""
    text: str
    start: float
    end: float
    score: float


@dataclass(frozen=True)
class Recognition:
    """The outcome of recognising one utterance.

    Attributes:
        text: the best sentence of the grammar ("" when nothing was decoded).
        confidence: 0..1, how well the grammar's sentence explains the audio against unconstrained
            phones; below the recogniser's threshold the utterance is rejected.
        rejected: True when the text is not to be acted on; ``reason`` says why.
        words: the words with their times.
        seconds: the duration of the utterance's audio.
        reason: why it was rejected (None when accepted).
        grammar: the grammar (search) used.
        start: where the utterance starts in a longer recording (seconds), 0 for a single one.
        decode_seconds: processing time (wall clock).
        scores: the measurements behind the confidence (per-frame scores, see :meth:`Recognizer.margin`).
    """
    text: str
    confidence: float
    rejected: bool
    words: tuple[Word, ...]
    seconds: float
    reason: str | None = None
    grammar: str = ""
    start: float = 0.0
    decode_seconds: float = 0.0
    scores: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"text": self.text, "confidence": round(self.confidence, 4), "rejected": self.rejected,
                "reason": self.reason, "grammar": self.grammar, "start": round(self.start, 3),
                "seconds": round(self.seconds, 3),
                "words": [{"text": w.text, "start": round(w.start, 3), "end": round(w.end, 3),
                           "score": round(w.score, 2)} for w in self.words]}


_FILLER = re.compile(r"^(<.*>|\[.*\]|\+\+.*\+\+|\(NULL\))$")

# The rejection margin: a weighted sum of per-frame measurements over the speech (pocketsphinx's
# log-score units, base 1.0001 after its 10-bit shift). The grammar pass scores every senone in every
# frame (``compallsen``), so its scores are relative to each frame's best senone whatever the grammar's
# size; the phone loop runs on its own decoder, scoring only the senones its (fixed) search reaches.
# ``score``: the grammar path's acoustic score per frame; ``glob``: the same minus the phone loop's
# (equal to ``score`` without the phone loop); ``absorbed``: the fraction of loud frames
# the grammar path spends in silence or fillers; ``words``: the mean over words of the word's score
# per frame (minus the phone loop's over the same frames); ``worst``: the lowest of those among words
# of 80 ms or more. Chosen by tools/calibrate_rejection.py on development sentences only, on both the
# sample grammar and the command grammar (in-grammar rejected at most 4 % on each), with the phone
# loop and without the raw ``score`` (it falls with the noise level): on dev, 90.0 % of
# out-of-grammar utterances rejected with 3.8 % of in-grammar ones (sample grammar), 40.0 % with
# 3.6 % (command grammar); with 8 Gaussians the same weights, offset -62.7: 91.0 % / 3.8 %, 43.3 % / 3.6 %.
# With the speech grammar as it is now (one spelling per word, ``jsgf.SPELLINGS``) the tool chooses the
# same weights and offset, and the command grammar's dev rates are 36.7 % with 3.5 %. With the phone loop on
# the grammar pass's senone scores (``Recognizer(phone_loop=...)``) it chooses them again, with the same
# rates: 90.0 % / 3.8 % and 36.7 % / 3.5 %.
MARGIN_WEIGHTS: dict[str, float] = {"score": 0.0, "glob": 0.5, "absorbed": -100.0, "words": 0.5, "worst": 0.0}
MARGIN_OFFSET = -65.7
"""The margin at which the confidence is 0.5 (the default threshold)."""
MARGIN_SCALE = 3.0
"""Margin units per logit of confidence."""

# The margin for a speaker-adapted model (``Recognizer(model=...)`` on an adaptation made by
# knowbot.language.adapt): its in-grammar paths score much closer to the phone loop, so the measurements
# separate differently. Chosen by ``tools/calibrate_rejection.py --adapted`` on the same development
# sentences, each voice recognised with its model adapted on the enrollment prompts (clean), with
# GAUSSIANS, MAX_HMMS and the phone loop on every frame, on the grammar pass's scores
# (ADAPTED_LOOP_DOWNSAMPLING), allowing 2 % of in-grammar ones rejected on each grammar
# (``--max-false 0.02``; pocketsphinx's model takes 4 %, below which it rejects too few): 100.0 % of
# out-of-grammar utterances rejected with 1.2 % of in-grammar ones on the sample grammar's dev, 95.0 % with
# 1.2 % on the command grammar's. With 4 % the tool chose words 0.25 alone, offset -12.2: 100.0 % / 3.8 %
# and 96.7 % / 3.5 % on dev, but 5.0 % of the rejection experiment's in-grammar utterances rejected (and
# the noisy margin chosen so, 7.5 % at 10 dB, over the target): on 80 dev commands 4 % is three, and the
# edge of the quantile moved on held-out ones (measured before the loop's insertion penalty was made
# pocketsphinx's exactly; with it the tool chooses the same margins with --max-false 0.02). With the loop
# on every other frame, on a decoder of its own, it had chosen absorbed -200, words 0.25, offset -13.7:
# 94.0 % / 3.8 % and 88.3 % / 0.0 %.
ADAPTED_MARGIN_WEIGHTS: dict[str, float] = {"score": 0.0, "glob": 0.5, "absorbed": 0.0, "words": 0.25,
                                            "worst": 0.0}
ADAPTED_MARGIN_OFFSET = -36.5

# A model adapted for noise (knowbot.language.adapt with ``noise_db``: the enrollment prompts clean plus
# noisy copies) hears noisy speech, where the measurements separate differently again: the grammar path and
# the phone loop both fall, and near misses score like commands. Chosen by
# ``tools/calibrate_rejection.py --adapted DIR --noise-db 10`` on the sample grammar's dev sentences with
# white noise at 10 dB, each voice recognised with its model adapted for that noise (NOISE_COPIES copies,
# NOISE_PASSES passes), the phone loop and ``--max-false 0.02`` as for ADAPTED_MARGIN_*: 100.0 % of
# out-of-grammar utterances rejected with 1.2 % of in-grammar ones. (With 4 %: glob 0.5 alone, offset
# -20.2, 100.0 % / 3.8 % on dev. With the loop on every other frame the tool had chosen glob 0.5, absorbed
# -50, worst 0.5, offset -56.0: 98.0 % / 3.8 %.)
ADAPTED_NOISY_MARGIN_WEIGHTS: dict[str, float] = {"score": 0.0, "glob": 0.5, "absorbed": 0.0, "words": 0.0,
                                                  "worst": 0.1}
ADAPTED_NOISY_MARGIN_OFFSET = -28.6

# The speaker-independent model adapted for noise (several speakers: the manifest's ``accents``;
# knowbot.experiments.speech.speaker_independent_model with ``noise_db``) has never heard the voice, and its
# in-grammar commands score further from the phone loop than a speaker's own model's: on the sample
# grammar's dev sentences at 10 dB, ADAPTED_NOISY_MARGIN_* rejected 98.0 % of the out-of-grammar ones with
# 5.0 % of the in-grammar ones (and 8.8 % of the rejection experiment's held-out in-grammar ones). Chosen
# by ``tools/calibrate_rejection.py --model SI --noisy-model SI-10dB --noise-db 10 --grammars sample --set
# 'accent="voice"' --max-false 0.02`` on those dev sentences, each voice with its accent: 96.0 % / 1.2 %
# (on the held-out ones, ``knowbot experiments run rejection``: 95.8 % / 3.8 %).
# Clean, the adapted margin serves it (99.0 % / 1.2 % and 91.7 % / 2.3 % on the two grammars' dev).
SI_NOISY_MARGIN_WEIGHTS: dict[str, float] = {"score": 0.0, "glob": 0.5, "absorbed": 0.0, "words": 0.0,
                                             "worst": 0.5}
SI_NOISY_MARGIN_OFFSET = -63.2


NOISE_FLOOR = 30.0
"""RMS (int16 units, -61 dBFS) of a fixed Gaussian noise floor added to the audio before decoding.
The acoustic model was trained on microphone recordings, which are never silent: stretches of digital
silence (synthetic speech, edited files) before or after an utterance make it lose words (on espeak-ng
commands with 0.25 s of silence around them, 29 of 40 right without the floor, 39 of 40 with it)."""


WORD_PENALTY = 0.2
"""pocketsphinx's word insertion probability (its default is 0.65). Chosen with ``alt_pronunciations``
off on development commands of the corpus (``commands.yaml``, offsets 2 and 7 of every 10; the
experiment speaks offsets 0 of every 5): on espeak-ng speech the grammar search inserted short words
("look for the" heard as "look at the", "the cup at a keys"), and the dictionary's alternative
pronunciations of function words ("the" as DH IY, "a" as EY) let it swap them. Word error rate on those
52 development commands with the speech grammar as shipped, en-us / en-gb (``tools/word_penalty_dev.py``):
0.254 / 0.492 with pocketsphinx's defaults, 0.152 / 0.406 with these (then; for the settings shipped now
see ``PHONE_PENALTY``)."""


PHONE_PENALTY = 0.5
"""pocketsphinx's phone insertion probability (its default is 1.0). With 8 Gaussians, chosen on the
same development commands as ``WORD_PENALTY`` (the grammar of tools/word_penalty_dev.py; table-3.5's
commands are not among them), with the minimal network and ``compallsen`` but before the front end was
reset for every utterance: WER en-us / en-gb 0.131 / 0.414 with pip 1.0 and topn 4, 0.135 / 0.344 with
pip 0.5, 0.131 / 0.316 with pip 0.5 and topn 8 (pip 0.25: 0.160 / 0.344, 0.7: 0.127 / 0.357). With
everything as shipped, ``tools/word_penalty_dev.py``: 0.139 / 0.344."""

GAUSSIANS = 4
"""Gaussians scored per codebook in each frame (pocketsphinx's ``topn``, its default 4). The grammar pass
scores every senone (``compallsen``), at a cost in proportion to this. ``tools/search_settings_dev.py``
with ``MAX_HMMS`` 1500, dev WER on table-3.5's grammars / on the command grammar, en-us and en-gb, with
pocketsphinx's model: 0.143 / 0.201 and 0.340 / 0.450 with 4, 0.131 / 0.196 and 0.324 / 0.445 with 8; with
an adapted one, 0.041 / 0.048 and 0.082 / 0.072 with 4, 0.037 / 0.048 and 0.082 / 0.072 with 8. The
rejection margin chosen on dev (``tools/calibrate_rejection.py``) rejected 90 % / 40 % of the
out-of-grammar dev sentences (sample / command grammar) with 4 and 91 % / 43 % with 8. On the command
grammar the whole recognition took 0.113 x real time with 8 and pocketsphinx's model against 0.095 with 4
(``bench/bench_speech.py``), and with an adapted one 0.095 against 0.073 - 0.075 (one run of
``tools/search_settings_dev.py``). 8 was the setting before (see ``PHONE_PENALTY``). Fewer are faster but
lose words (``tools/search_settings_dev.py '{"t4": {}, "t2": {"gaussians": 2}, "t3": {"gaussians": 3}}'``,
table-3.5's grammars, en-us / en-gb): with pocketsphinx's model 0.152 / 0.340 with 4, 0.184 / 0.365 with 2,
0.156 / 0.344 with 3; adapted 0.000 / 0.004 with 4, 0.016 / 0.004 with 2 or 3; and with 2, 3 of the 52 dev
commands at 10 dB rejected, none with 4 (``tools/noise_enrollment_dev.py --copies 6 --passes 2 --set
gaussians=2``)."""

MAX_HMMS = 1500
"""Most HMMs the grammar search keeps active per frame (pocketsphinx's ``maxhmmpf``). The command
grammar's search filled 3000 in every frame; with 1500 the words it got right were the same on the
development commands (``tools/search_settings_dev.py``: 23 and 22 of 42 exactly right with pocketsphinx's
model and 8 Gaussians, en-us; 38 of 42 adapted with either), at 0.089 instead of 0.094 x real time on
table-3.5's grammars and 0.111 instead of 0.126 on the command grammar (one run on a shared machine)."""


LOOP_DOWNSAMPLING = 1
"""The phone loop scores Gaussians every this many frames with pocketsphinx's model (its ``ds``): every
frame, and then the loop runs on the grammar pass's own senone scores (``Recognizer(phone_loop=...)``),
which costs it nearly nothing. The figures below are of pocketsphinx's loop on a decoder of its own: on
every other frame it cost half (0.024 -> 0.014 x real time on dev commands), but the margin chosen on dev
rejected fewer out-of-grammar sentences (90 % / 40 % on the sample / command grammar against 91 % / 43 %,
``tools/calibrate_rejection.py --set loop_downsampling=2``, with 8 Gaussians; with 4, 83.0 % / 45.0 %
against 90.0 % / 36.7 %, below the target on the sample grammar)."""

ADAPTED_LOOP_DOWNSAMPLING = 1
"""With a speaker adaptation too the phone loop takes every frame, on the grammar pass's senone scores.
On a decoder of its own it scored Gaussians on every other frame (2) to save time; the loop on every frame
costs nothing now, and the margins chosen with it reject more on dev (``ADAPTED_MARGIN_OFFSET``,
``ADAPTED_NOISY_MARGIN_OFFSET``)."""


def _apply_feature_settings(decoder: Any, settings: Mapping[str, Any]) -> None:
    """pocketsphinx 5 reads the acoustic model's ``feat.params`` over the settings it is given, so a
    feature setting such as ``remove_noise=False`` or ``cmn="live"`` was silently dropped: set again
    what differs and rebuild the front end."""
    changed = False
    for k, v in settings.items():
        if k in ("hmm", "dict", "lm", "loglevel"):
            continue
        try:
            now = decoder.config[k]
        except KeyError:
            continue
        if v is not None and now != v and not (isinstance(v, float) and isinstance(now, float)
                                                and math.isclose(v, now, rel_tol=1e-6)):
            decoder.config[k] = v
            changed = True
    if changed:
        decoder.reinit_feat()


def _trim(x: np.ndarray, margin: float) -> tuple[np.ndarray, float]:
    """Cuts the audio to its loud frames (:func:`_loud_frames`) with ``margin`` seconds either side,
    so that the decoder sees the same amount of silence around an utterance whatever the input has
    (batch cepstral normalisation and the scores depend on it). Returns the cut and its start (s)."""
    hop = SAMPLE_RATE // 100
    loud = np.flatnonzero(_loud_frames(x, len(x) // hop + 1))
    if len(loud) == 0:
        return x, 0.0
    m = int(margin * SAMPLE_RATE)
    a = max(0, int(loud[0]) * hop - m)
    b = min(len(x), int(loud[-1]) * hop + 400 + m)
    return x[a:b], a / SAMPLE_RATE


def prepare_audio(x: np.ndarray, noise_floor: float = NOISE_FLOOR,
                  margin_seconds: float = 0.25) -> tuple[np.ndarray, float] | None:
    """What the decoder is given for 16 kHz int16 samples ``x``: the loud part (:func:`_loud_frames`) with
    ``margin_seconds`` of silence either side (added under the noise floor where the input has less, as a
    file cut at its first and last word; cut where it has more) and the Gaussian noise floor. Returns the
    samples and the time (s) of their first sample in ``x`` (negative when silence was added before), or
    None when nothing rises 6 dB above the rest (steady noise). The recogniser and speaker adaptation
    (:mod:`knowbot.language.adapt`) both use it, so a model is adapted on what it will hear."""
    hop = SAMPLE_RATE // 100
    loud = np.flatnonzero(_loud_frames(_with_noise_floor(x, noise_floor), len(x) // hop + 1))
    if len(loud) == 0:
        return None
    # 400 samples: the 25 ms analysis window of a frame
    m = int(margin_seconds * SAMPLE_RATE)
    before = max(0, m - int(loud[0]) * hop)
    after = max(0, m - (len(x) - min(len(x), int(loud[-1]) * hop + 400)))
    y = _with_noise_floor(np.concatenate([np.zeros(before, np.int16), x, np.zeros(after, np.int16)]), noise_floor)
    y, offset = _trim(y, margin_seconds)
    return y, offset - before / SAMPLE_RATE


def _with_noise_floor(x: np.ndarray, rms: float) -> np.ndarray:
    if rms <= 0:
        return x
    rng = np.random.default_rng(12345)  # the same floor for the same input: results are reproducible
    y = x.astype(np.float64) + rng.standard_normal(len(x)) * rms
    return np.clip(np.round(y), -32768, 32767).astype(np.int16)


class Recognizer:
    """Offline speech recognition on JSGF grammars with out-of-grammar rejection.

    Args:
        grammars: name -> JSGF text, added in order; the first becomes active.
        threshold: confidence below which an utterance is rejected (0..1, default 0.5).
        max_seconds: longest utterance decoded; a longer one is rejected (use
            :meth:`recognize_stream` for recordings).
        beam: pocketsphinx's HMM beam (1e-60; wider than its 1e-48 default, which loses sentences).
        word_beam: pocketsphinx's word-exit beam (1e-40).
        word_penalty: pocketsphinx's word insertion probability ``wip`` (``WORD_PENALTY``).
        alt_pronunciations: let grammar words take the dictionary's other pronunciations too
            (pocketsphinx's ``fsgusealtpron``; off by default, see ``WORD_PENALTY``).
        noise_floor: RMS of the Gaussian noise added before decoding (int16 units, default
            ``NOISE_FLOOR``; 0 for none).
        margin_seconds: silence kept before the first and after the last loud frame (0.25 s);
            the rest is cut before decoding.
        voice: the espeak-ng voice used to derive pronunciations of new words.
        accent: the speaker's accent, an espeak-ng voice (``"en-gb"``): each grammar word also takes
            that voice's pronunciation where it differs from the dictionary's, which is General
            American (CMUdict): "near" as N IY AH, "corridor" as K AA R IH D AO. The pronunciation is a
            parallel arc of the grammar network, not a pocketsphinx alternative pronunciation, which
            would bring the dictionary's others too ("the" as DH IY; see ``WORD_PENALTY``).
            ``"model"`` (default): the accent recorded with the speaker adaptation in ``model``
            (:func:`knowbot.language.adapt.adapt`), none for pocketsphinx's model; ``None``: none.
        network: how a JSGF grammar becomes the search's network: ``"minimal"`` (default), compiled
            by :func:`knowbot.language.fsg.compile_jsgf` into a minimal automaton without null
            transitions (grammars with weights or recursion fall back on pocketsphinx's conversion);
            ``"pocketsphinx"``, pocketsphinx's own conversion (``add_jsgf_string``), several times
            slower on large grammars.
        arc_weighting: the minimal network's arc probabilities (``knowbot.language.fsg.WEIGHTINGS``).
        phone_penalty: pocketsphinx's phone insertion probability ``pip`` (``PHONE_PENALTY``).
        gaussians: Gaussians scored per codebook and frame, pocketsphinx's ``topn`` (``GAUSSIANS``).
        max_hmms: most HMMs kept active per frame, pocketsphinx's ``maxhmmpf`` (``MAX_HMMS``).
        loop_downsampling: the phone loop scores Gaussians every this many frames, pocketsphinx's ``ds``
            (``LOOP_DOWNSAMPLING``, ``ADAPTED_LOOP_DOWNSAMPLING`` with a speaker adaptation); the grammar
            pass scores every frame. Above 1 the loop is pocketsphinx's own, on a decoder of its own.
        denoise: take steady background noise out of the audio first
            (:func:`knowbot.language.denoise.denoise`; clean audio passes unchanged). Default: with
            pocketsphinx's model, and with a speaker adaptation made on denoised recordings (its
            manifest's ``denoised``: ``adapt(..., denoise=True)``, the default for noisy ones), not with
            other adaptations.
        phone_loop: also decode each utterance with an unconstrained phone loop and measure the
            grammar's words against it (default). ``True`` (or ``"scores"``): the loop runs on the senone
            scores the grammar pass computed (:mod:`knowbot.language.phone_loop`: pocketsphinx's allphone
            search in the C++ core: the same path and scores as pocketsphinx's own loop, without scoring
            the audio again); ``"pocketsphinx"``: pocketsphinx's allphone search on
            a decoder of its own, which scores the audio again (as with ``loop_downsampling`` above 1, or
            ``compallsen`` off). ``False``: no loop; the scores are relative to each frame's best senone
            only, as good on clean development sentences, but
            in noise nearly every command is rejected (at 10 dB SNR 93.8 % of the rejection
            experiment's in-grammar utterances), as the margin is calibrated with the phone loop.
        model: an acoustic model directory, or a speaker adaptation made by
            :func:`knowbot.language.adapt.adapt` (``knowbot adapt``); pocketsphinx's US English model
            by default.
        config: further pocketsphinx settings by name (``hmm``, ``dict``, ...).

    The rejection margin's weights and offset are the attributes ``margin_weights`` and ``margin_offset``:
    the model's (``MARGIN_*``; with a speaker adaptation ``ADAPTED_MARGIN_*``, or ``ADAPTED_NOISY_MARGIN_*``
    when it was adapted for noise, ``SI_NOISY_MARGIN_*`` when it was adapted for noise on several speakers)
    unless set.

    Raises:
        KnowbotError: a bad grammar, a word that cannot be pronounced, bad settings.
    """

    def __init__(self, grammars: Mapping[str, str] | None = None, *, threshold: float = 0.5,
                 max_seconds: float = 60.0, beam: float = 1e-60, word_beam: float = 1e-40,
                 noise_floor: float = NOISE_FLOOR, margin_seconds: float = 0.25, voice: str = "en-us",
                 word_penalty: float = WORD_PENALTY, alt_pronunciations: bool = False,
                 network: str = "minimal", arc_weighting: str = "uniform", phone_penalty: float = PHONE_PENALTY,
                 gaussians: int = GAUSSIANS, max_hmms: int = MAX_HMMS, phone_loop: bool | str = True,
                 loop_downsampling: int | None = None, denoise: bool | None = None,
                 model: str | os.PathLike | None = None, accent: str | None = "model", **config: Any) -> None:
        from pocketsphinx import Decoder

        if network not in ("minimal", "pocketsphinx"):
            raise KnowbotError(f"network must be 'minimal' or 'pocketsphinx', not {network!r}", field="network")
        if arc_weighting not in WEIGHTINGS:
            raise KnowbotError(f"arc_weighting must be one of {', '.join(WEIGHTINGS)}, not {arc_weighting!r}",
                               field="arc_weighting")
        self.network = network
        self.arc_weighting = arc_weighting
        if not (isinstance(phone_loop, bool)
                or isinstance(phone_loop, str) and phone_loop in ("scores", "pocketsphinx")):
            raise KnowbotError(f"phone_loop must be True, False, 'scores' or 'pocketsphinx', not {phone_loop!r}",
                               field="phone_loop")
        self.phone_loop = phone_loop is not False
        self.model = None if model is None else str(model)
        from knowbot.language.adapt import MANIFEST

        # a speaker adaptation (knowbot.language.adapt) has its own defaults: ADAPTED_*
        adapted = model is not None and (Path(model) / MANIFEST).is_file()
        if loop_downsampling is None:
            loop_downsampling = ADAPTED_LOOP_DOWNSAMPLING if adapted else LOOP_DOWNSAMPLING
        if isinstance(phone_penalty, bool) or not isinstance(phone_penalty, (int, float)) \
                or not 0 < phone_penalty <= 1:
            raise KnowbotError(f"phone_penalty must be a number in (0, 1], not {phone_penalty!r}",
                               field="phone_penalty")
        for name, value, low, high in (("gaussians", gaussians, 1, 64), ("max_hmms", max_hmms, 100, None),
                                       ("loop_downsampling", loop_downsampling, 1, 4)):
            if isinstance(value, bool) or not isinstance(value, int) or value < low \
                    or (high is not None and value > high):
                raise KnowbotError(f"{name} must be an integer {low}..{high if high else ''}, not {value!r}",
                                   field=name)

        if not 0.0 <= threshold <= 1.0:
            raise KnowbotError(f"threshold must be 0..1, not {threshold}", field="threshold")
        if not max_seconds > 0:
            raise KnowbotError(f"max_seconds must be positive, not {max_seconds}", field="max_seconds")
        self.threshold = float(threshold)
        self.max_seconds = float(max_seconds)
        self.voice = voice
        if not noise_floor >= 0:
            raise KnowbotError(f"noise_floor must be >= 0, not {noise_floor}", field="noise_floor")
        self.noise_floor = float(noise_floor)
        if not 0.05 <= margin_seconds <= 5.0:
            raise KnowbotError(f"margin_seconds must be 0.05..5, not {margin_seconds}", field="margin_seconds")
        self.margin_seconds = float(margin_seconds)
        if not word_penalty > 0:
            raise KnowbotError(f"word_penalty must be positive, not {word_penalty}", field="word_penalty")
        # compallsen: every senone scored in every frame. pocketsphinx scales each frame's acoustic scores
        # by the best senone it computed, and without this it computes only the active ones, so a word's
        # score depended on how large the grammar was ("kitchen" on the same frames: -1307 on the sample
        # grammar, -2762 on the command grammar; -3006 and -2947 with it) and the phone loop's on its own
        # active set: the rejection margin compares the two, and now means the same on any grammar.
        settings = dict(lm=None, bestpath=False, loglevel="FATAL", dither=False, cmn="batch", beam=beam,
                        pbeam=beam, wbeam=word_beam, samprate=SAMPLE_RATE, wip=float(word_penalty),
                        fsgusealtpron=bool(alt_pronunciations), compallsen=True, pip=float(phone_penalty),
                        topn=int(gaussians), maxhmmpf=int(max_hmms))
        self.margin_weights, self.margin_offset = dict(MARGIN_WEIGHTS), MARGIN_OFFSET
        if model is not None:
            from knowbot.language.adapt import model_settings

            settings.update(model_settings(model))
        manifest = None
        if adapted:
            from knowbot.language.adapt import load_adapted

            manifest = load_adapted(model)
            if manifest.noise_db is None:
                self.margin_weights, self.margin_offset = dict(ADAPTED_MARGIN_WEIGHTS), ADAPTED_MARGIN_OFFSET
            elif len(manifest.accents) > 1:  # many speakers, for noise: the speaker-independent model
                self.margin_weights, self.margin_offset = dict(SI_NOISY_MARGIN_WEIGHTS), SI_NOISY_MARGIN_OFFSET
            else:  # adapted for noise: it will hear noise
                self.margin_weights = dict(ADAPTED_NOISY_MARGIN_WEIGHTS)
                self.margin_offset = ADAPTED_NOISY_MARGIN_OFFSET
        if denoise is None:  # pocketsphinx's model, or an adaptation made on denoised recordings
            denoise = manifest is None or manifest.denoised
        self.denoise = bool(denoise)
        # the filter as the adaptation learnt it (None: the filter's own gain floor)
        self.denoise_floor = manifest.denoise_floor if manifest is not None and manifest.denoised else None
        where = ""
        if accent == "model":
            accent = manifest.accent if manifest is not None else None
            where = " (the speaker adaptation's accent)"
        if accent is not None:
            check_voice(accent, "accent")
            try:  # a voice espeak-ng lacks is an error now, not at the first grammar
                pronounce_many(["a"], accent)
            except KnowbotError as e:
                raise KnowbotError(f"accent {accent!r}{where}: {e.problem}; accent=None hears without one",
                                   field="accent") from None
        self._accent = accent
        self._variants: dict[str, tuple[str, ...]] = {}
        settings.update(config)
        # the phone loop on the grammar pass's senone scores (every senone of every frame: compallsen),
        # which pocketsphinx writes to a file for each utterance; in memory where there is a RAM disk
        shared = self.phone_loop and phone_loop != "pocketsphinx" and int(loop_downsampling) == 1 \
            and bool(settings.get("compallsen")) and "senlogdir" not in config
        #: where the phone loop's input comes from: "scores" (the grammar pass's), "pocketsphinx" (a decoder
        #: of its own) or None (no loop)
        self.loop_source = None if not self.phone_loop else "scores" if shared else "pocketsphinx"
        self._senone_dir: str | None = None
        self._shared_loop = None
        self._senones: np.ndarray | None = None
        if shared:
            parent = _senone_parent(self.max_seconds)
            _remove_orphans(parent)
            self._senone_dir = tempfile.mkdtemp(prefix=f"knowbot-senones-{os.getpid()}-", dir=parent)
            self._owner = os.getpid()
            weakref.finalize(self, shutil.rmtree, self._senone_dir, True)
            settings["senlogdir"] = self._senone_dir
        try:
            self._decoder = Decoder(**settings)
            _apply_feature_settings(self._decoder, settings)
            # pocketsphinx's phone loop on its own decoder, scoring only the senones its search reaches: its
            # search is the same whatever the grammar, so its scores need no compallsen to mean the same
            self._loop = None
            if shared:
                from knowbot.language.phone_loop import SharedPhoneLoop

                try:
                    self._shared_loop = SharedPhoneLoop(self._decoder.config, self._decoder.get_logmath())
                except KnowbotError:  # a model the loop cannot read (not three-state phones): pocketsphinx's
                    settings["senlogdir"] = None
                    self._decoder = Decoder(**settings)
                    _apply_feature_settings(self._decoder, settings)
                    self._senone_dir, self.loop_source = None, "pocketsphinx"
            if self.phone_loop and self._shared_loop is None:
                loop_settings = dict(settings, compallsen=False, ds=int(loop_downsampling), senlogdir=None)
                self._loop = Decoder(**loop_settings)
                _apply_feature_settings(self._loop, loop_settings)
                self._loop.add_allphone_file(PHONE_LOOP)
                self._loop.activate_search(PHONE_LOOP)
        except (RuntimeError, ValueError, KeyError) as e:
            raise KnowbotError(f"pocketsphinx cannot start with these settings: {e}") from None
        self._frate = int(self._decoder.config["frate"])
        self._grammars: dict[str, str] = {}
        self._fsgs: dict[str, Any] = {}
        self._active: str | None = None
        self._added_words: dict[str, str] = {}
        for gname, text in (grammars or {}).items():
            self.add_grammar(gname, text)

    # -- grammars -----------------------------------------------------------------------------------

    @property
    def grammars(self) -> list[str]:
        """The grammar names, in the order added."""
        return list(self._grammars)

    @property
    def active(self) -> str | None:
        """The active grammar's name."""
        return self._active

    def grammar(self, name: str) -> str:
        """The JSGF text of a grammar. \\raises KnowbotError for an unknown name."""
        self._known(name)
        return self._grammars[name]

    def add_grammar(self, name: str, jsgf: str, *, activate: bool | None = None) -> list[str]:
        """Adds (or replaces) a grammar from JSGF text.

        Words the dictionary lacks are added with pronunciations from espeak-ng (:meth:`add_word`).

        Args:
            name: the grammar's name (letters, digits, ``_ - .``; not starting with ``_``).
            jsgf: the JSGF text.
            activate: make it the active grammar (default: when it is the first, or replaces the
                active one).

        Returns:
            the words that were added to the dictionary for it.

        Raises:
            KnowbotError: a bad name, a malformed grammar, a word that cannot be pronounced.
        """
        if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9][\w.\-]*", name):
            raise KnowbotError(f"bad grammar name {name!r}: letters, digits, '_', '-', '.', not starting "
                               "with '_'", field="grammar")
        words = jsgf_words(jsgf, name)
        missing = [w for w in words if self._decoder.lookup_word(w) is None]
        added = []
        for w in missing:
            try:
                self.add_word(w)
            except KnowbotError as e:
                raise KnowbotError(f"grammar {name!r} uses the word {w!r}, which has no pronunciation: "
                                   f"{e.problem}; add it with add_word(word, phones)", field=name) from None
            added.append(w)
        self._add_accent(words)
        graph = compile_jsgf(jsgf) if self.network == "minimal" else None
        try:
            if graph is not None:  # the grammar as a minimal automaton (see knowbot.language.fsg)
                start, final, trans = graph.transitions(self.arc_weighting)
                if any(self._variants.get(w) for w in words):  # the accent's pronunciations: parallel arcs
                    trans = trans + [(a, b, p, v) for a, b, p, *w in trans if w for v in self._variants.get(w[0], ())]
                self._decoder.add_fsg(name, self._decoder.create_fsg(name, start, final, trans))
            else:  # pocketsphinx's own conversion (weights, recursion, network="pocketsphinx")
                # it takes alternative pronunciations only all together: the accent's with the dictionary's
                alt = any(self._variants.get(w) for w in words)
                before = self._decoder.config["fsgusealtpron"]
                if alt:
                    self._decoder.config["fsgusealtpron"] = True
                try:
                    self._decoder.add_jsgf_string(name, jsgf)
                finally:
                    self._decoder.config["fsgusealtpron"] = before
        except (ValueError, RuntimeError) as e:
            raise KnowbotError(f"pocketsphinx rejects the grammar: {e}", field=name) from None
        self._grammars[name] = jsgf
        self._fsgs.pop(name, None)
        if graph is not None:
            self._fsgs[name] = graph
        if activate or (activate is None and (self._active is None or self._active == name)):
            self.activate(name)
        return added

    def accepts(self, sentence: str, grammar: str | None = None) -> bool:
        """Whether the grammar (default the active one) generates ``sentence`` (words split on
        spaces, as spoken)."""
        name = grammar if grammar is not None else self._active
        if name is None:
            raise KnowbotError("no grammar: add one with add_grammar(name, jsgf)", field="grammar")
        self._known(name)
        if name not in self._fsgs:
            self._fsgs[name] = self._decoder.parse_jsgf(self._grammars[name])
        fsg = self._fsgs[name]
        if isinstance(fsg, WordGraph):
            return fsg.accepts(sentence)
        return bool(fsg.accept(" ".join(sentence.split())))

    def activate(self, name: str) -> None:
        """Makes ``name`` the grammar used by the next utterances. \\raises KnowbotError if unknown."""
        self._known(name)
        self._decoder.activate_search(name)
        self._active = name

    def remove_grammar(self, name: str) -> None:
        """Removes a grammar (the active one too: then no grammar is active)."""
        self._known(name)
        self._decoder.remove_search(name)
        del self._grammars[name]
        self._fsgs.pop(name, None)
        if self._active == name:
            self._active = None

    def _known(self, name: str) -> None:
        if name not in self._grammars:
            known = ", ".join(self._grammars) or "none yet"
            raise KnowbotError(f"no grammar {name!r} (known: {known})", field="grammar")

    # -- words --------------------------------------------------------------------------------------

    def _add_accent(self, words: Iterable[str]) -> None:
        """Gives each of ``words`` the accent's pronunciation (espeak-ng's, in :attr:`accent`) as a
        dictionary alternative ``word(N)`` where it differs from the word's own; the grammar networks
        then carry it as a parallel arc (:attr:`accent_variants`)."""
        if self._accent is None:
            return
        todo = [w for w in dict.fromkeys(words) if w not in self._variants]
        if not todo:
            return
        prons = pronounce_many(todo, self._accent)
        for w in todo:
            names: list[str] = []
            p = prons.get(w)
            have: list[str] = []
            while p is not None and all(ph in ARPABET for ph in p.split()):
                q = self._decoder.lookup_word(w if not have else f"{w}({len(have) + 1})")
                if q is None:
                    break
                have.append(q)
            if have and p != have[0]:
                if p in have:  # one of the dictionary's own alternatives
                    names.append(f"{w}({have.index(p) + 1})")
                else:
                    alt = f"{w}({len(have) + 1})"
                    try:
                        self._decoder.add_word(alt, p, False)
                        names.append(alt)
                    except RuntimeError:
                        pass
            self._variants[w] = tuple(names)

    @property
    def accent(self) -> str | None:
        """The speaker's accent (an espeak-ng voice), or None; fixed when the recogniser is made."""
        return self._accent

    @property
    def accent_variants(self) -> dict[str, str]:
        """The accent's pronunciations given so far: word -> phones, for the words whose pronunciation
        in the accent differs from the one the grammars use (the dictionary's first; it may be another of
        the dictionary's, as "garage" G ER AA ZH's second). Empty without an :attr:`accent`."""
        return {w: self._decoder.lookup_word(names[0]) for w, names in self._variants.items() if names}

    def pronunciation(self, word: str) -> str | None:
        """The word's phones in the dictionary, or None."""
        return self._decoder.lookup_word(word)

    def add_word(self, word: str, phones: str | None = None) -> str:
        """Adds a word to the dictionary, so grammars added afterwards can use it.

        Args:
            word: one token (as it appears in the grammar).
            phones: ARPAbet phones (``"K W AA K AH"``); derived when omitted: the lower-case
                word's dictionary entry, or espeak-ng's pronunciation mapped to ARPAbet.

        Returns:
            the phones used.

        Raises:
            KnowbotError: a word that is not one token, phones outside the model's set, no
                pronunciation to be had (espeak-ng missing and no phones given).
        """
        _check_word(word)
        if phones is None:
            known = self._decoder.lookup_word(word)
            if known is not None:
                return known
            phones = self._decoder.lookup_word(word.lower()) or pronounce(word, self.voice)
        plist = phones.split() if isinstance(phones, str) else []
        bad = [p for p in plist if p not in ARPABET]
        if not plist or bad:
            raise KnowbotError(f"cannot add {word!r}: phones must be ARPAbet ({' '.join(sorted(ARPABET))})"
                               + (f"; not {' '.join(bad)}" if bad else "; none given"), field="phones")
        try:
            self._decoder.add_word(word, " ".join(plist), True)
        except RuntimeError as e:
            raise KnowbotError(f"pocketsphinx cannot add {word!r} /{' '.join(plist)}/: {e}", field="word") from None
        self._added_words[word] = " ".join(plist)
        return " ".join(plist)

    @property
    def added_words(self) -> dict[str, str]:
        """Words added at run time, with their phones."""
        return dict(self._added_words)

    # -- recognition --------------------------------------------------------------------------------

    def recognize(self, audio: Audio, *, grammar: str | None = None, sample_rate: int | None = None,
                  start: float = 0.0) -> Recognition:
        """Recognises one utterance.

        Args:
            audio: a WAV path, WAV bytes or samples (see :func:`load_audio`).
            grammar: the grammar to use for this utterance (default: the active one; this does not
                change the active grammar).
            sample_rate: the rate of a numpy array (default 16000).
            start: reported as the utterance's start (for utterances cut from a recording).

        Returns:
            a :class:`Recognition`; empty, silent, too long and out-of-grammar audio come back
            ``rejected`` with a ``reason``.

        Raises:
            KnowbotError: unreadable audio (see :func:`load_audio`), no grammar.
        """
        x = load_audio(audio, sample_rate)
        return self._recognize(x, grammar, start)

    def recognize_stream(self, audio: Audio | Iterable[np.ndarray], *, grammar: str | None = None,
                         sample_rate: int | None = None, window: float = 0.3, ratio: float = 0.9,
                         vad_mode: int = 0) -> Iterator[Recognition]:
        """Splits a recording or a stream into utterances (:func:`split_utterances`) and recognises
        each, yielding as each utterance ends.

        Args:
            audio: as for :meth:`recognize`, or an iterable of int16 16 kHz blocks (a live stream).
            grammar: the grammar for all the utterances (default: the active one at each).
            window, ratio, vad_mode: the endpointer's settings.
        """
        if isinstance(audio, (str, os.PathLike, bytes, bytearray, np.ndarray)):
            blocks: Iterable[np.ndarray] = [load_audio(audio, sample_rate)]
        else:
            blocks = (_block(b) for b in audio)
        for utt in _endpoint_blocks(blocks, window=window, ratio=ratio, vad_mode=vad_mode):
            yield self._recognize(utt.samples, grammar, utt.start)

    def _recognize(self, x: np.ndarray, grammar: str | None, start: float) -> Recognition:
        t0 = time.perf_counter()
        name = grammar if grammar is not None else self._active
        if name is None:
            raise KnowbotError("no grammar: add one with add_grammar(name, jsgf)", field="grammar")
        self._known(name)
        seconds = len(x) / SAMPLE_RATE

        def reject(reason: str, text: str = "", words: tuple[Word, ...] = (), conf: float = 0.0,
                   scores: dict[str, float] | None = None) -> Recognition:
            return Recognition(text, conf, True, words, seconds, reason, name, start,
                               time.perf_counter() - t0, scores or {})

        if len(x) == 0:
            return reject("empty audio (no samples)")
        if seconds < 0.1:
            return reject(f"too short ({seconds * 1000:.0f} ms) to hold a word")
        if seconds > self.max_seconds:
            return reject(f"too long ({seconds:.0f} s > {self.max_seconds:.0f} s) for one utterance: "
                          "split the recording (recognize_stream, `knowbot listen --stream`)")
        if int(np.abs(x.astype(np.int32)).max()) < 64 or _speech_seconds(x) < 0.1:
            return reject("no speech (silence)")
        if self.denoise:
            from knowbot.language.denoise import denoise

            x = denoise(x, gain_floor=self.denoise_floor)
        prepared = prepare_audio(x, self.noise_floor, self.margin_seconds)
        if prepared is None:
            # steady noise (a fan, white noise): the margin is measured where sound rises over the noise,
            # and here nothing does; the grammar path would be all filler around a forced short word
            return reject("out of grammar: steady noise, nothing rises 6 dB above it")
        x, offset = prepared
        hyp, nfr, segs = self._decode(x, name)
        if hyp is None:
            return reject("out of grammar: no sentence of the grammar fits the audio")
        words = tuple(Word(_strip_alt(w), min(seconds, max(0.0, offset + s / self._frate)),
                           min(seconds, max(0.0, offset + (e + 1) / self._frate)), 0.0)
                      for w, s, e, _ in segs if not _FILLER.match(w))
        if not words:
            return reject("no speech: the grammar path is all silence")
        if self._active is not None and name != self._active:
            self._decoder.activate_search(self._active)
        if self._shared_loop is not None:
            phone_segs = self._shared_loop.decode(self._senones)
            self._senones = None
        elif self._loop is not None:
            phone_segs = self._decode(x, PHONE_LOOP)[2]
        else:
            phone_segs = []
        scores, word_scores = _measure(hyp[1], nfr, segs, phone_segs, _loud_frames(x, nfr))
        words = tuple(Word(w.text, w.start, w.end, round(s, 2)) for w, s in zip(words, word_scores))
        conf = self.confidence(scores)
        if conf < self.threshold:
            return reject(f"out of grammar: confidence {conf:.2f} < {self.threshold:.2f}", hyp[0], words, conf,
                          scores)
        return Recognition(hyp[0], conf, False, words, seconds, None, name, start, time.perf_counter() - t0,
                           scores)

    def _decode(self, x: np.ndarray, search: str) -> tuple[tuple[str, float] | None, int, list]:
        d = self._loop if search == PHONE_LOOP else self._decoder
        d.activate_search(search)
        # a fresh front end for every utterance: its noise estimate carried over from the previous one, so
        # the same audio scored differently as the first utterance and later (margin -67.4, then -65.8)
        d.reinit_feat()
        shared = self._senone_dir is not None and d is self._decoder
        if shared:
            self._check_senone_room(len(x))
        try:
            d.start_utt()
            d.process_raw(x.tobytes(), False, True)
            d.end_utt()
        except RuntimeError as e:
            raise KnowbotError(f"pocketsphinx could not decode the utterance: {e}") from None
        if shared:
            self._senones = self._read_senones()
        h = d.hyp()
        nfr = d.n_frames()
        if h is None or not h.hypstr and search != PHONE_LOOP:
            return None, nfr, []
        lm = d.get_logmath()
        score = lm.log(h.score) if h.score > 0 else -(2 ** 31)
        segs = [(s.word, s.start_frame, s.end_frame, lm.log(s.ascore) if s.ascore > 0 else -(2 ** 31))
                for s in d.seg()]
        return (h.hypstr, float(score)), nfr, segs

    def _check_senone_room(self, samples: int) -> None:
        """Before the grammar pass: its senone file must fit (pocketsphinx does not survive a failed write)
        and be this process's own (a forked copy would share the directory and the file names)."""
        if os.getpid() != self._owner:
            raise KnowbotError("this recogniser was made in another process (before a fork): make one in each "
                               "process", field="recognizer")
        os.makedirs(self._senone_dir, mode=0o700, exist_ok=True)  # a temporary-file cleaner may have removed it
        need = (samples // (SAMPLE_RATE // self._frate) + 16) * 2 * (self._shared_loop.phones.n_senones + 1) + 4096
        st = os.statvfs(self._senone_dir)
        if st.f_bavail * st.f_frsize < need:
            raise KnowbotError(f"no room for this utterance's senone scores ({need // 1024} kB): free some space, "
                               "or use phone_loop='pocketsphinx'", path=self._senone_dir)

    def _read_senones(self) -> np.ndarray:
        """The senone scores the grammar pass just wrote (one file per utterance; removed once read)."""
        from knowbot.language.phone_loop import read_senone_scores

        files = sorted(Path(self._senone_dir).glob("*.sen"))
        if not files:
            raise KnowbotError("pocketsphinx wrote no senone scores for the phone loop", path=self._senone_dir)
        try:
            return read_senone_scores(files[-1], self._shared_loop.phones.n_senones)
        finally:
            for f in files:
                f.unlink(missing_ok=True)

    @staticmethod
    def margin(scores: Mapping[str, float], weights: Mapping[str, float] | None = None) -> float:
        """The rejection margin: ``weights`` (``MARGIN_WEIGHTS`` by default) applied to the measurements
        of :func:`_measure`."""
        w = MARGIN_WEIGHTS if weights is None else weights
        return float(sum(w[k] * scores[k] for k in w))

    def confidence(self, scores: Mapping[str, float]) -> float:
        """Confidence 0..1 from the measurements: a logistic of the margin around the offset, with the
        weights and offset of this recogniser's model (``margin_weights``, ``margin_offset``: the base
        model's ``MARGIN_*``, a speaker adaptation's ``ADAPTED_MARGIN_*``, one for noise's
        ``ADAPTED_NOISY_MARGIN_*``)."""
        z = (self.margin(scores, self.margin_weights) - self.margin_offset) / MARGIN_SCALE
        return 1.0 / (1.0 + math.exp(-max(-50.0, min(50.0, z))))


def _remove_orphans(parent: str | None) -> None:
    """Removes the senone directories of recognisers whose process is gone (killed before its
    finaliser ran): they are named ``knowbot-senones-PID-...``."""
    where = Path(parent or tempfile.gettempdir())
    try:
        dirs = list(where.glob("knowbot-senones-*-*"))
    except OSError:
        return
    for d in dirs:
        pid = d.name.split("-")[2]
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            os.kill(int(pid), 0)
        except ProcessLookupError:
            shutil.rmtree(d, ignore_errors=True)
        except OSError:  # alive, someone else's
            pass


def _senone_parent(max_seconds: float) -> str | None:
    """Where the grammar pass writes its senone scores: the RAM disk when it has room for the longest
    utterance (2 bytes a senone, about 10 kB a frame with pocketsphinx's model; a container's /dev/shm
    can be as small as 64 MB), else the temporary directory."""
    shm = "/dev/shm"
    need = 2 * int(max_seconds * 100 * 2 * 16384)  # twice the file of a 16384-senone model
    try:
        st = os.statvfs(shm)
        if os.path.isdir(shm) and os.access(shm, os.W_OK) and st.f_bavail * st.f_frsize >= need:
            return shm
    except OSError:
        pass
    return None


def _strip_alt(word: str) -> str:
    return re.sub(r"\(\d+\)$", "", word)


def _loud_frames(x: np.ndarray, n: int) -> np.ndarray:
    """Which of the decoder's ``n`` frames (10 ms hop, 25 ms window) hold speech by energy: 6 dB over
    the noise (the 10th percentile of frame powers) and within 40 dB of the loudest frames."""
    hop, win = SAMPLE_RATE // 100, 400
    # each frame's mean square from running sums: int16 squares sum exactly in int64
    total = np.concatenate([[0], np.cumsum(x.astype(np.int64) ** 2)])
    starts = np.minimum(np.arange(n) * hop, len(x))
    ends = np.minimum(starts + win, len(x))
    power = np.zeros(n)
    inside = ends > starts
    power[inside] = (total[ends[inside]] - total[starts[inside]]) / (ends[inside] - starts[inside])
    if not power.any():
        return np.zeros(n, bool)
    floor = np.percentile(power, 10)
    return (power > 4.0 * floor) & (power > np.percentile(power, 95) * 1e-4)


def _measure(score: float, nfr: int, segs: list, phone_segs: list,
             loud: np.ndarray) -> tuple[dict[str, float], list[float]]:
    """Per-frame measurements of the grammar path, against the phone loop when there is one
    (``phone_segs``; see ``MARGIN_WEIGHTS``),
    over the speech region: from the first loud frame to the last (:func:`_loud_frames`), so that
    silence before and after the utterance (however much the endpointer or the file leaves) does
    not dilute them."""
    n = max(nfr, 1)
    phone = np.zeros(n)
    for w, s, e, a in phone_segs:
        if 0 <= s <= e < n:
            phone[s:e + 1] = a / (e - s + 1)
    phone_speech = loud[:n] if len(loud) >= n else np.concatenate([loud, np.zeros(n - len(loud), bool)])
    grammar = np.zeros(n)
    absorbed = np.zeros(n, bool)
    spans: list[tuple[int, int, float]] = []
    for w, s, e, a in segs:
        if w == "(NULL)" or not 0 <= s <= e < n:
            continue
        grammar[s:e + 1] = a / (e - s + 1)
        if _FILLER.match(w):
            absorbed[s:e + 1] = True
        else:
            spans.append((s, e, a))
    absorbed &= phone_speech
    voiced = np.flatnonzero(phone_speech)
    lo, hi = (int(voiced[0]), int(voiced[-1]) + 1) if len(voiced) else (0, n)
    m = hi - lo
    word_scores = [(a - phone[s:e + 1].sum()) / (e - s + 1) for s, e, a in spans]
    long_words = [w for w, (s, e, _) in zip(word_scores, spans) if e - s + 1 >= 8] or word_scores
    scores = {"score": float(grammar[lo:hi].sum()) / m, "glob": float((grammar[lo:hi] - phone[lo:hi]).sum()) / m,
              "absorbed": float(absorbed[lo:hi].sum()) / m,
              "words": float(np.mean(word_scores)) if word_scores else 0.0,
              "worst": float(min(long_words)) if long_words else 0.0}
    return scores, word_scores


def _block(b: Any) -> np.ndarray:
    a = np.asarray(b)
    if a.ndim != 1 or a.dtype != np.int16:
        raise KnowbotError(f"stream blocks must be 1-D int16 arrays at 16 kHz, not {a.dtype} {a.shape}")
    return a


def _endpoint_blocks(blocks: Iterable[np.ndarray], *, window: float, ratio: float,
                     vad_mode: int) -> Iterator[Utterance]:
    """The endpointer over a sequence of blocks: re-frames them and yields utterances as they end."""
    from pocketsphinx import Endpointer

    if not 0 <= int(vad_mode) <= 3:
        raise KnowbotError(f"vad_mode must be 0..3, not {vad_mode}", field="vad_mode")
    try:
        ep = Endpointer(window=window, ratio=ratio, vad_mode=int(vad_mode), sample_rate=SAMPLE_RATE)
    except ValueError as e:
        raise KnowbotError(f"bad endpointer settings (window {window}, ratio {ratio}): {e}") from None
    n = ep.frame_bytes // 2
    pending = np.zeros(0, np.int16)
    chunks: list[bytes] = []
    total = 0
    for b in blocks:
        pending = np.concatenate([pending, b]) if len(pending) else b
        k = 0
        while k + n <= len(pending):
            speech = ep.process(pending[k:k + n].tobytes())
            k += n
            total += n
            if speech is not None:
                chunks.append(speech)
                if not ep.in_speech:
                    yield Utterance(ep.speech_start, ep.speech_end, np.frombuffer(b"".join(chunks), np.int16).copy())
                    chunks = []
        pending = pending[k:]
    speech = ep.end_stream(pending.tobytes()) if ep.in_speech else None
    total += len(pending)
    if speech is not None:
        chunks.append(speech)
    if chunks:
        yield Utterance(ep.speech_start, total / SAMPLE_RATE, np.frombuffer(b"".join(chunks), np.int16).copy())
