"""Speaker adaptation: pocketsphinx's acoustic model adapted to one voice from a few read sentences.

The user reads enrollment prompts (:func:`enrollment_prompts`); the recordings and their texts go
through CMU Sphinx's own training tools, as in CMU Sphinx's adaptation tutorial: ``sphinx_fe`` computes
the features (with the model's ``feat.params``), ``bw`` aligns every recording with its text and
collects the statistics, and ``map_adapt`` (maximum a posteriori: every Gaussian that the recordings
reach moves towards them, weighted by how much it saw) or ``mllr_solve`` (one linear transform of all
the means) makes the model. The audio is prepared exactly as the recogniser prepares what it decodes
(:func:`knowbot.language.speech.prepare_audio`), so the model is adapted on what it will hear.

The result is a directory: a whole acoustic model for ``map``, a transform for ``mllr``; both carry
``knowbot-adaptation.json``, and :class:`knowbot.language.speech.Recognizer` loads either with
``model=DIR``.

Example::

    from knowbot.language.adapt import adapt, enrollment_prompts
    from knowbot.language.speech import Recognizer, synthesize
    texts = enrollment_prompts()
    model = adapt([(f"alice/{i:03d}.wav", t) for i, t in enumerate(texts)], "models/alice")
    rec = Recognizer({"nav": jsgf}, model="models/alice")

The tools come from Debian's ``sphinxtrain``, ``sphinxbase-utils`` and ``pocketsphinx`` packages
(``make deps`` installs them).
"""
from __future__ import annotations

import contextlib
import json
from collections import Counter
import os
import re
import shutil
import struct
import subprocess
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Iterable, Iterator, Sequence

import numpy as np

from knowbot.errors import KnowbotError
from knowbot.progress import Progress

MANIFEST = "knowbot-adaptation.json"
METHODS = ("map", "mllr")
PROMPTS = Path(__file__).parent / "data" / "enrollment.txt"

# program -> (Debian package, where Debian puts it when it is not on PATH)
_TOOLS = {
    "sphinx_fe": ("sphinxbase-utils", None),
    "pocketsphinx_mdef_convert": ("pocketsphinx", None),
    "bw": ("sphinxtrain", "/usr/lib/sphinxtrain/bw"),
    "map_adapt": ("sphinxtrain", "/usr/lib/sphinxtrain/map_adapt"),
    "mllr_solve": ("sphinxtrain", "/usr/lib/sphinxtrain/mllr_solve"),
}
_MODEL_FILES = ("means", "variances", "transition_matrices", "mdef", "feat.params", "noisedict")
MAX_FRAMES_PER_STATE = 8.0
"""A recording whose alignment gives more 10 ms frames per HMM state than this is taken for one whose
text was not what was said (about 2 for read prompts; 16 for a sentence given the text "yes")."""
MAX_PASSES = 5
"""Most alignment and re-estimation passes :func:`adapt` makes."""
_WORD = re.compile(r"[a-z](?:[a-z'\-]*[a-z])?|[a-z]")


@dataclass(frozen=True)
class AdaptedModel:
    """What :func:`adapt` made: ``path`` (the directory), ``method``, the ``base`` model it adapted,
    (``"default"``: pocketsphinx's US English model), the number of ``utterances`` given and
    ``aligned`` (those bw could align with their text), their ``seconds`` of audio, and those
    ``ignored`` (their ids, ``u000`` for the first): bw could not align them, or their alignment
    stretched the text over far too much audio (:data:`MAX_FRAMES_PER_STATE`); ``passes``, the
    alignment and re-estimation passes (MAP); ``noise_db``, the SNR of the noise the model was adapted
    for (None: clean); ``accent``, the speaker's accent as an espeak-ng voice (None: not given), which
    the recogniser takes pronunciations from (``Recognizer(accent=...)``); ``accent_words``, how many
    words of the recordings were aligned with the accent's pronunciation instead of the dictionary's
    (None: made before the alignment took the accent's, or no accent; with ``accents``, the words of
    the dictionary's accent plus the alternatives other accents were aligned on); ``denoised``, the recordings went
    through :func:`knowbot.language.denoise.denoise` first, and the recogniser denoises what it hears with
    the model too, with the filter's gain floor ``denoise_floor`` (None: the filter's default);
    ``accents``, the recordings' own accents (several speakers: ``(audio, text, accent)`` recordings),
    each aligned on its pronunciations, in the order first given."""

    path: str
    method: str
    base: str
    utterances: int
    aligned: int
    seconds: float
    ignored: tuple[str, ...] = ()
    created: str = ""
    passes: int = 1
    noise_db: float | None = None
    accent: str | None = None
    accent_words: int | None = None
    denoised: bool = False
    denoise_floor: float | None = None
    accents: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["ignored"] = list(self.ignored)
        d["accents"] = list(self.accents)
        return d


def default_model() -> Path:
    """pocketsphinx's US English acoustic model (shipped in its wheel)."""
    from pocketsphinx import get_model_path

    return Path(get_model_path()) / "en-us" / "en-us"


def default_dictionary() -> Path:
    from pocketsphinx import get_model_path

    return Path(get_model_path()) / "en-us" / "cmudict-en-us.dict"


def enrollment_prompts(path: str | os.PathLike | None = None) -> list[str]:
    """The sentences a user reads to adapt the recogniser: one a line, ``#`` lines are comments
    (``knowbot/language/data/enrollment.txt`` by default: 150 sentences written for this, none a
    command of the evaluation corpus)."""
    p = Path(path) if path is not None else PROMPTS
    try:
        lines = p.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as e:
        raise KnowbotError(f"cannot read the prompts: {e}", path=str(p)) from None
    prompts = [ln.strip() for ln in lines if ln.strip() and not ln.lstrip().startswith("#")]
    if not prompts:
        raise KnowbotError("no prompts in the file (one sentence a line)", path=str(p))
    return prompts


def tools_missing() -> list[str]:
    """The Debian packages whose programs adaptation needs and this machine lacks."""
    return sorted({pkg for name, (pkg, _) in _TOOLS.items() if _find(name) is None})


def _find(name: str) -> str | None:
    found = shutil.which(name)
    if found:
        return found
    fallback = _TOOLS[name][1]
    return fallback if fallback and os.access(fallback, os.X_OK) else None


def _tool(name: str) -> str:
    found = _find(name)
    if found is None:
        raise KnowbotError(f"speaker adaptation needs {name!r} from Debian's {_TOOLS[name][0]} package "
                           "(make deps installs it)", field="tools")
    return found


def _run(args: Sequence[str], what: str, log: Path) -> str:
    r = subprocess.run(list(args), capture_output=True, text=True, errors="replace")
    out = r.stdout + r.stderr
    log.write_text(out)
    if r.returncode != 0:
        last = [ln for ln in out.splitlines() if "ERROR" in ln or "FATAL" in ln][-3:]
        raise KnowbotError(f"{what} failed (exit {r.returncode}): {' / '.join(last) or out[-300:]}",
                           field="adaptation")
    return out


def feat_params(model: str | os.PathLike) -> dict[str, str]:
    """A model's ``feat.params`` as a dict (``{"-feat": "1s_c_d_dd", ...}``; empty when it has none)."""
    p = Path(model) / "feat.params"
    if not p.is_file():
        return {}
    toks = p.read_text().split()
    return {toks[i]: toks[i + 1] for i in range(0, len(toks) - 1, 2) if toks[i].startswith("-")}


def check_base(base: str | os.PathLike | None) -> Path:
    """The model directory :func:`adapt` would adapt for ``base`` (None: pocketsphinx's), checked.
    \raises KnowbotError naming the directory when it is not a model, or is an MLLR adaptation (a
    transform of another model, with no model of its own)."""
    base_dir = Path(base) if base is not None else default_model()
    if (base_dir / "mllr_matrix").is_file() and not (base_dir / "means").is_file():
        raise KnowbotError("an MLLR adaptation (a transform of another model, no model of its own) cannot be "
                           "adapted further: adapt its base model, or a MAP adaptation", path=str(base_dir))
    _check_model(base_dir)
    return base_dir


def _check_model(model: Path) -> None:
    if not model.is_dir():
        raise KnowbotError("not an acoustic model directory", path=str(model))
    missing = [f for f in ("means", "variances", "transition_matrices", "mdef") if not (model / f).is_file()]
    if not (model / "sendump").is_file() and not (model / "mixture_weights").is_file():
        missing.append("sendump or mixture_weights")
    if missing:
        raise KnowbotError(f"not an acoustic model: no {', '.join(missing)}", path=str(model))


# ---------------------------------------------------------------------------------------------------
# Sphinx-III files

def read_sendump(path: str | os.PathLike) -> np.ndarray:
    """Mixture weights from pocketsphinx's quantised ``sendump`` (8-bit negated logs, base 1.0001 after a
    ``mixw_shift``-bit shift) as an array [senone, feature stream, codeword] of probabilities, each
    senone's weights normalised to sum to 1 per stream (quantisation drops the smallest)."""
    data = Path(path).read_bytes()
    pos, header = 0, {}
    while True:
        if pos + 4 > len(data):
            raise KnowbotError("truncated sendump header", path=str(path))
        n = struct.unpack_from("<i", data, pos)[0]
        pos += 4
        if n == 0:
            break
        if not 0 < n < 4096:
            raise KnowbotError(f"not a sendump file (a header string of {n} bytes)", path=str(path))
        parts = data[pos:pos + n - 1].decode("ascii", "replace").split()
        pos += n
        if len(parts) == 2 and parts[1].isdigit():
            header[parts[0]] = int(parts[1])
    if header.get("cluster_count", 0) != 0:
        raise KnowbotError("clustered sendump files are not supported", path=str(path))
    n_cw, n_sen = struct.unpack_from("<ii", data, pos)
    pos += 8
    n_feat = header.get("feature_count", 1)
    if n_feat * n_cw * n_sen != len(data) - pos:
        raise KnowbotError(f"sendump size does not match {n_feat} x {n_cw} x {n_sen}", path=str(path))
    q = np.frombuffer(data, np.uint8, n_feat * n_cw * n_sen, pos).reshape(n_feat, n_cw, n_sen)
    w = np.power(1.0001, -(q.astype(np.float64) * (1 << header.get("mixw_shift", 10)))).transpose(2, 0, 1)
    return w / w.sum(axis=2, keepdims=True)


def write_s3(path: str | os.PathLike, array: np.ndarray) -> None:
    """Writes a Sphinx-III float parameter file: the header (padded so the data starts on a 4-byte
    boundary, as SphinxTrain's s3file.py pads it), byte-order mark, dimensions, data and the checksum
    SphinxTrain's readers verify (``bio.c``: over the dimensions and the data)."""
    a = np.ascontiguousarray(array, dtype="<f4")
    head = b"s3\nversion 1.0\nchksum0 yes\n"
    pad = (len(head) + len(b"endhdr\n")) & 3
    dims = [*a.shape, a.size]
    chk = 0
    for v in dims + a.ravel().view("<u4").tolist():
        chk = (((chk << 20) | (chk >> 12)) + v) & 0xFFFFFFFF
    with open(path, "wb") as f:
        f.write(head + b" " * ((4 - pad) if pad else 0) + b"endhdr\n")
        f.write(struct.pack("<i", 0x11223344))
        f.write(struct.pack("<" + "I" * len(dims), *dims))
        f.write(a.tobytes())
        f.write(struct.pack("<I", chk))


def _training_copy(base: Path, work: Path) -> Path:
    """The base model as SphinxTrain reads it: mixture weights as floats, the model definition as text."""
    d = work / "base"
    d.mkdir()
    for f in ("means", "variances", "transition_matrices", "feat.params", "noisedict"):
        if (base / f).is_file():
            shutil.copy(base / f, d / f)
    if (base / "mixture_weights").is_file():
        shutil.copy(base / "mixture_weights", d / "mixture_weights")
    else:
        write_s3(d / "mixture_weights", read_sendump(base / "sendump"))
    with open(base / "mdef", "rb") as fh:
        binary = fh.read(4) == b"BMDF"
    if binary:
        _run([_tool("pocketsphinx_mdef_convert"), "-text", str(base / "mdef"), str(d / "mdef.txt")],
             "pocketsphinx_mdef_convert", work / "mdef.log")
    else:
        shutil.copy(base / "mdef", d / "mdef.txt")
    return d


# ---------------------------------------------------------------------------------------------------
# Adaptation

def _words(text: str, index: int) -> list[str]:
    if not isinstance(text, str):
        raise KnowbotError(f"recording {index}: its text must be a string, not {type(text).__name__}",
                           field="text")
    words = text.lower().replace(",", " ").replace(".", " ").replace("?", " ").replace("!", " ").split()
    bad = [w for w in words if not _WORD.fullmatch(w)]
    if bad:
        raise KnowbotError(f"recording {index}: {bad[0]!r} is not a word (letters, apostrophes, hyphens)",
                           field="text")
    if not words:
        raise KnowbotError(f"recording {index}: empty text", field="text")
    return words


def _check_accent(accent: Any, field: str) -> None:
    from knowbot.language.speech import check_voice, pronounce_many

    check_voice(accent, field)
    try:  # a voice espeak-ng lacks: an error before the long work
        pronounce_many(["a"], accent)
    except KnowbotError as e:
        raise KnowbotError(f"accent {accent!r}: {e.problem}", field=field) from None


def _recording_accents(items: list[Any], accent: str | None) -> list[str | None]:
    """Each recording's accent: ``accent`` for (audio, text) pairs, the third item of (audio, text,
    accent) triples (all of one kind), each new accent checked before the long work."""
    shape = [len(r) if isinstance(r, (tuple, list)) else 0 for r in items]
    for i, n in enumerate(shape):
        if n not in (2, 3) or n != shape[0]:
            raise KnowbotError(f"recording {i} has {n} items: recordings must all be (audio, text) pairs or all "
                               "(audio, text, accent) triples", field="recordings")
    if shape[0] == 2:
        return [accent] * len(items)
    own = [accent if r[2] is None else r[2] for r in items]
    seen: set[str | None] = {accent}
    for i, a in enumerate(own):
        if not isinstance(a, str) or a not in seen:
            _check_accent(a, f"recordings[{i}].accent")
            seen.add(a)
    return own


def _dictionary(words: set[str], voice: str, extra: dict[str, str],
                accent: str | None = None) -> tuple[dict[str, str], int]:
    """The training dictionary: each word's phones. A word of the dictionary takes its pronunciation in
    the speaker's ``accent`` (espeak-ng's, where it has one in ARPAbet phones), or else the
    dictionary's first; a word it lacks takes ``extra``'s, or the accent's, or ``voice``'s letter-to-sound
    rules. Also returns how many words took the accent's pronunciation where the dictionary has another."""
    from knowbot.language.speech import ARPABET, pronounce, pronounce_many

    known: dict[str, str] = {}
    with open(default_dictionary(), encoding="utf-8") as fh:
        for line in fh:
            w, _, phones = line.partition(" ")
            if w in words and w not in known:
                known[w] = phones.strip()
    changed = 0
    if accent is not None:
        for w, p in pronounce_many(sorted(words - (extra.keys() - known.keys())), accent).items():
            if all(ph in ARPABET for ph in p.split()):
                changed += w in known and known[w] != p
                known[w] = p
    for w in sorted(words - known.keys()):
        known[w] = extra.get(w) or pronounce(w, voice)
    return known, changed


def _transcripts(texts: Sequence[list[str]], accents: Sequence[str | None], ids: Sequence[str], voice: str,
                 words: dict[str, str], accent: str | None) -> tuple[list[str], list[tuple[str, str]], int, int]:
    """bw's transcript lines and dictionary entries for recordings of ``texts`` (their words) by
    speakers of ``accents`` (one a recording). The dictionary is :func:`_dictionary`'s with ``accent``; a
    recording of another accent says a word whose pronunciation in that accent differs on an alternative,
    ``word(2)``, ``word(3)``..., as SphinxTrain's force-aligned transcripts do. Also returns how many words
    took an accent's pronunciation (:func:`_dictionary`'s count plus the alternatives) and how many
    alternatives there are."""
    from knowbot.language.speech import ARPABET, pronounce_many

    extra = {k.lower(): v for k, v in words.items()}
    pron, changed = _dictionary(set().union(*texts), voice, extra, accent)
    own = {w for w, p in extra.items() if pron.get(w) == p}  # the speaker's pronunciations of unknown words
    variant: dict[tuple[str, str], str] = {}
    alternatives: Counter[str] = Counter()
    token: dict[str | None, dict[str, str]] = {accent: {}}
    for a in dict.fromkeys(x for x in accents if x != accent):
        said = set().union(*(texts[k] for k, x in enumerate(accents) if x == a))
        token[a] = {}
        for w, p in pronounce_many(sorted(said - own), a).items():
            if p == pron[w] or not all(ph in ARPABET for ph in p.split()):
                continue
            if (w, p) not in variant:
                alternatives[w] += 1
                variant[(w, p)] = f"{w}({alternatives[w] + 1})"
            token[a][w] = variant[(w, p)]
    lines = [f"<s> {' '.join(token[a].get(w, w) for w in ws)} </s> ({u})" for ws, a, u in zip(texts, accents, ids)]
    entries = sorted([*pron.items(), *((t, p) for (_, p), t in variant.items())])
    return lines, entries, changed + len(variant), len(variant)


@contextlib.contextmanager
def _parent_made(out: Path) -> Iterator[None]:
    """Makes ``out``'s missing parent directories for the block, and removes them again (when still
    empty) if it fails, so a failed adaptation leaves no directory behind."""
    made = [d for d in (out.parent, *out.parent.parents) if not d.exists()]  # deepest first
    out.parent.mkdir(parents=True, exist_ok=True)
    try:
        yield
    except BaseException:
        for d in made:
            try:
                d.rmdir()
            except OSError:
                break
        raise


def adapt(recordings: Iterable[tuple[Any, str]], out: str | os.PathLike, *, method: str = "map",
          base: str | os.PathLike | None = None, voice: str = "en-us", words: dict[str, str] | None = None,
          overwrite: bool = False, passes: int = 1, noise_db: float | None = None,
          accent: str | None = None, denoise: bool | None = None,
          progress: bool | str = True) -> AdaptedModel:
    """Adapts an acoustic model to the speaker of ``recordings``.

    Args:
        recordings: (audio, text) pairs; audio as :func:`knowbot.language.speech.load_audio` takes it
            (a WAV path, WAV bytes, samples), text what was said; or (audio, text, accent) triples
            for recordings of several speakers, each aligned with its own accent's pronunciations
            (an espeak-ng voice; None: ``accent``): a model adapted on many speakers (``accents`` in
            the manifest).
        out: the directory to write (it must not exist unless ``overwrite``).
        method: ``"map"`` (a whole adapted model) or ``"mllr"`` (a transform of the base model).
        base: the model to adapt (pocketsphinx's US English model by default): a model directory, e.g. a
            MAP adaptation (the speaker-independent model,
            :func:`knowbot.experiments.speech.speaker_independent_model`, adapted further to one speaker);
            not an MLLR adaptation (a transform, no model of its own).
        voice: espeak-ng voice whose letter-to-sound rules pronounce words the dictionary lacks.
        passes: MAP only: alignment and re-estimation passes. The first aligns the recordings with the
            base model; each further pass aligns them again with the model the pass before made, and
            re-estimates from the base model's prior, as an EM iteration of MAP. It pays on noisy
            recordings, which the base model aligns poorly (:data:`knowbot.experiments.speech.NOISE_PASSES`);
            each pass costs about as much as the first alignment.
        noise_db: the recordings hold noise at about this SNR (dB; the noisy copies of
            :func:`knowbot.experiments.speech.enrollment_recordings`), and the model will hear such noise.
            Recorded in the manifest; the recogniser then judges out-of-grammar speech with the margin
            chosen for noise (``ADAPTED_NOISY_MARGIN_*`` in :mod:`knowbot.language.speech`).
        accent: the speaker's accent, an espeak-ng voice (``"en-gb"``), recorded in the manifest: a
            recogniser on the model gives grammar words that accent's pronunciations too
            (``Recognizer(accent=...)``). The alignment uses them too: each word is aligned with its
            pronunciation in the accent where espeak-ng has one, so the model learns the speaker's sounds
            on the phones the speaker says (without an accent: the dictionary's, ``voice``'s for words it
            lacks).
        denoise: take steady noise out of the recordings first (:func:`knowbot.language.denoise.denoise`,
            the Wiener filter the recogniser puts before pocketsphinx's own model), recorded in the
            manifest: a recogniser on the model then denoises what it hears too, so the model learns
            what it will hear. None (the default): when ``noise_db`` is given. On the dev commands at
            10 dB (``tools/noise_enrollment_dev.py --copies 6 --passes 2``) it took the WER en-us /
            en-gb from 0.041 / 0.025 to 0.020 / 0.012, with the filter's gain floor at
            :data:`knowbot.language.denoise.ADAPTED_GAIN_FLOOR` (0.037 / 0.012 with its default);
            clean recordings pass through it unchanged.
        words: pronunciations (ARPAbet) of words the dictionary lacks, overriding espeak-ng's.
        overwrite: replace an adaptation already in ``out``.
        progress: show progress on stderr for long runs (a string gives the title).

    Returns:
        the :class:`AdaptedModel`; ``knowbot-adaptation.json`` in ``out`` says the same.

    Raises:
        KnowbotError: no recordings, a recording that cannot be read or holds no speech (named by its
            index), a text that is not words, the tools missing, ``out`` already an adaptation, no
            recording aligned with its text. Nothing is left in ``out`` when it fails.
    """
    from knowbot.language.denoise import ADAPTED_GAIN_FLOOR, denoise as denoise_audio
    from knowbot.language.speech import SAMPLE_RATE, load_audio, prepare_audio, write_wav

    if method not in METHODS:
        raise KnowbotError(f"method must be one of {', '.join(METHODS)}, not {method!r}", field="method")
    if isinstance(passes, bool) or not isinstance(passes, int) or not 1 <= passes <= MAX_PASSES:
        raise KnowbotError(f"passes must be a whole number 1..{MAX_PASSES}, not {passes!r}", field="passes")
    if passes > 1 and method != "map":
        raise KnowbotError(f"{passes} passes: only MAP adaptation takes more than one", field="passes")
    if noise_db is not None and (isinstance(noise_db, bool) or not isinstance(noise_db, (int, float))
                                 or not -30.0 <= noise_db <= 60.0):
        raise KnowbotError(f"noise_db must be an SNR in dB, -30..60, or None, not {noise_db!r}", field="noise_db")
    if denoise is None:
        denoise = noise_db is not None
    elif not isinstance(denoise, bool):
        raise KnowbotError(f"denoise must be True, False or None, not {denoise!r}", field="denoise")
    if accent is not None:
        _check_accent(accent, "accent")
    base_dir = check_base(base)
    out_dir = Path(out)
    if out_dir.exists() and out_dir.resolve() == base_dir.resolve():
        raise KnowbotError("is the base model too: write the adaptation to another directory", path=str(out_dir))
    if out_dir.exists() and not (out_dir.is_dir() and (overwrite or not any(out_dir.iterdir()))):
        raise KnowbotError("already exists: choose another directory or overwrite", path=str(out_dir))
    if out_dir.is_dir() and overwrite and any(out_dir.iterdir()) and not (out_dir / MANIFEST).is_file():
        raise KnowbotError(f"exists and is not an adaptation (no {MANIFEST}): not overwritten", path=str(out_dir))
    tools = {name: _tool(name) for name in ("sphinx_fe", "bw", "map_adapt" if method == "map" else "mllr_solve")}
    items = list(recordings)
    if not items:
        raise KnowbotError("no recordings to adapt on", field="recordings")
    own = _recording_accents(items, accent)
    title = progress if isinstance(progress, str) else "adapt"
    prog = Progress(title, total=len(items) + 1 + passes) if progress else None

    with _parent_made(out_dir), tempfile.TemporaryDirectory(prefix="knowbot-adapt-", dir=out_dir.parent) as tmp:
        work = Path(tmp)
        train = _training_copy(base_dir, work)
        audio_dir = work / "audio"
        audio_dir.mkdir()
        ids, lines, seconds = [], [], 0.0
        for i, (audio, text, *_) in enumerate(items):
            ws = _words(text, i)
            try:
                x = load_audio(audio)
            except KnowbotError as e:
                raise KnowbotError(f"recording {i}: {e}", field="recordings") from None
            if denoise and len(x):
                x = denoise_audio(x, gain_floor=ADAPTED_GAIN_FLOOR)
            prepared = prepare_audio(x) if len(x) else None
            if prepared is None or not int(np.abs(prepared[0].astype(np.int32)).max()) >= 64:
                raise KnowbotError(f"recording {i} ({text!r}) holds no speech", field="recordings")
            uid = f"u{i:03d}"
            write_wav(audio_dir / f"{uid}.wav", prepared[0])
            seconds += len(prepared[0]) / SAMPLE_RATE
            ids.append(uid)
            lines.append(ws)
            if prog:
                prog.step(uid)
        lines, entries, accent_words, variants = _transcripts(lines, own, ids, voice, words or {}, accent)
        (work / "train.fileids").write_text("\n".join(ids) + "\n")
        (work / "train.transcription").write_text("\n".join(lines) + "\n")
        (work / "train.dict").write_text("".join(f"{w} {p}\n" for w, p in entries))

        params = feat_params(base_dir)
        _run([tools["sphinx_fe"], *(["-argfile", str(base_dir / "feat.params")] if params else []),
              "-samprate", str(SAMPLE_RATE), "-c", str(work / "train.fileids"), "-di", str(audio_dir),
              "-do", str(audio_dir), "-ei", "wav", "-eo", "mfc", "-mswav", "yes"], "sphinx_fe", work / "fe.log")
        # bw waits 300 s for a feature file that is not there: every one must exist first
        lost = [u for u in ids if not (audio_dir / f"{u}.mfc").is_file()]
        if lost:
            raise KnowbotError(f"sphinx_fe wrote no features for recording {int(lost[0][1:])}", field="recordings")
        kind = params.get("-model", "cont")
        ts2cb = {"ptm": ".ptm.", "semi": ".semi.", "cont": ".cont."}.get(kind, ".cont.")
        feat = [a for k in ("-feat", "-svspec", "-agc", "-varnorm", "-lda", "-ldadim") if k in params
                for a in (k, params[k] if k != "-lda" else str(base_dir / params[k]))]
        def align(fileids: Path, transcription: Path, accum: Path, hmm: Path = train) -> str:
            accum.mkdir()
            return _run([tools["bw"], "-hmmdir", str(hmm), "-moddeffn", str(train / "mdef.txt"), "-ts2cbfn", ts2cb,
                         *feat, "-cmn", params.get("-cmn", "batch"), "-dictfn", str(work / "train.dict"),
                         "-fdictfn", str(train / "noisedict"), "-ctlfn", str(fileids), "-lsnfn", str(transcription),
                         "-cepdir", str(audio_dir), "-cepext", "mfc", "-accumdir", str(accum)],
                        "bw (alignment)", work / f"{accum.name}.log")

        accum = work / "accum"
        log = align(work / "train.fileids", work / "train.transcription", accum)
        # bw ignores a text it cannot reach the end of (longer than the audio), but aligns a short text
        # with long audio by stretching its states: a recording of a sentence with the text "yes" gives
        # 16 frames a state, a text that was said about 2. Those are taken out and the rest aligned again.
        stretched = {u for u, frames, states in re.findall(r"utt>\s+\d+\s+(u\d{3,})\s+(\d+)\s+\d+\s+(\d+)", log)
                     if int(states) > 0 and int(frames) / int(states) > MAX_FRAMES_PER_STATE}
        ignored = tuple(sorted(set(re.findall(r"(u\d{3,}) ignored", log)) | stretched))
        if len(ignored) == len(ids):
            raise KnowbotError("no recording could be aligned with its text: are the texts what was said?",
                               field="recordings")
        fileids, transcription = work / "train.fileids", work / "train.transcription"
        if stretched:
            keep = [k for k, u in enumerate(ids) if u not in ignored]
            fileids, transcription = work / "kept.fileids", work / "kept.transcription"
            fileids.write_text("".join(ids[k] + "\n" for k in keep))
            transcription.write_text("".join(lines[k] + "\n" for k in keep))
            accum = work / "accum_kept"
            align(fileids, transcription, accum)
        elif ignored and passes > 1:  # later passes align only what the first could
            keep = [k for k, u in enumerate(ids) if u not in ignored]
            fileids, transcription = work / "kept.fileids", work / "kept.transcription"
            fileids.write_text("".join(ids[k] + "\n" for k in keep))
            transcription.write_text("".join(lines[k] + "\n" for k in keep))
        if prog:
            prog.step("alignment")

        result = work / "model"
        result.mkdir()
        if method == "map":
            for f in ("mdef", "feat.params", "noisedict"):
                if (base_dir / f).is_file():
                    shutil.copy(base_dir / f, result / f)
            for k in range(1, passes + 1):
                if k > 1:
                    # the next pass aligns with this pass's model (sharper state posteriors, above all on
                    # noisy recordings) and re-estimates from the base model's prior again
                    hmm = work / f"pass{k}"
                    hmm.mkdir()
                    for f in ("means", "variances", "mixture_weights", "transition_matrices"):
                        shutil.copy(result / f, hmm / f)
                    for f in ("mdef.txt", "feat.params", "noisedict"):
                        if (train / f).is_file():
                            shutil.copy(train / f, hmm / f)
                    accum = work / f"accum_pass{k}"
                    more = set(re.findall(r"(u\d{3,}) ignored", align(fileids, transcription, accum, hmm)))
                    ignored = tuple(sorted(set(ignored) | more))
                    if prog:
                        prog.step(f"alignment, pass {k}")
                _run([tools["map_adapt"], "-moddeffn", str(train / "mdef.txt"), "-ts2cbfn", ts2cb,
                      "-meanfn", str(train / "means"), "-varfn", str(train / "variances"),
                      "-mixwfn", str(train / "mixture_weights"), "-tmatfn", str(train / "transition_matrices"),
                      "-accumdir", str(accum), "-mapmeanfn", str(result / "means"),
                      "-mapvarfn", str(result / "variances"), "-mapmixwfn", str(result / "mixture_weights"),
                      "-maptmatfn", str(result / "transition_matrices")], "map_adapt", work / f"map{k}.log")
        else:
            _run([tools["mllr_solve"], "-meanfn", str(train / "means"), "-varfn", str(train / "variances"),
                  "-outmllrfn", str(result / "mllr_matrix"), "-accumdir", str(accum)], "mllr_solve",
                 work / "mllr.log")
        base_name = "default" if base is None else str(base_dir.resolve())
        model = AdaptedModel(str(out_dir), method, base_name, len(ids), len(ids) - len(ignored),
                             round(seconds, 2), ignored, time.strftime("%Y-%m-%dT%H:%M:%S"), passes,
                             None if noise_db is None else float(noise_db), accent,
                             None if accent is None and not variants else accent_words, bool(denoise),
                             ADAPTED_GAIN_FLOOR if denoise else None,
                             tuple(a for a in dict.fromkeys(own) if a is not None) if len(items[0]) == 3 else ())
        (result / MANIFEST).write_text(json.dumps(model.to_dict(), indent=1) + "\n")
        if out_dir.exists():
            shutil.rmtree(out_dir)
        os.replace(result, out_dir)
        if prog:
            prog.step(method)
    return model


def _flag(value: Any, name: str) -> bool:
    if not isinstance(value, bool):
        raise ValueError(f"{name} must be true or false, not {value!r}")
    return value


def _accents(value: Any) -> tuple[str, ...]:
    if not isinstance(value, list) or not all(isinstance(a, str) for a in value):
        raise ValueError(f"accents must be a list of voices, not {value!r}")
    return tuple(value)


def load_adapted(path: str | os.PathLike) -> AdaptedModel:
    """The manifest of an adaptation directory. \\raises KnowbotError when it is not one."""
    p = Path(path)
    try:
        d = json.loads((p / MANIFEST).read_text())
        return AdaptedModel(str(p), d["method"], d["base"], int(d["utterances"]), int(d["aligned"]),
                            float(d["seconds"]), tuple(d.get("ignored", ())), d.get("created", ""),
                            int(d.get("passes", 1)), None if d.get("noise_db") is None else float(d["noise_db"]),
                            None if d.get("accent") is None else str(d["accent"]),
                            None if d.get("accent_words") is None else int(d["accent_words"]),
                            _flag(d.get("denoised", False), "denoised"),
                            None if d.get("denoise_floor") is None else float(d["denoise_floor"]),
                            _accents(d.get("accents", [])))
    except FileNotFoundError:
        raise KnowbotError(f"not an adaptation (no {MANIFEST})", path=str(p)) from None
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise KnowbotError(f"damaged {MANIFEST}: {e}", path=str(p)) from None


def model_settings(model: str | os.PathLike) -> dict[str, str]:
    """pocketsphinx settings that load ``model``: an acoustic model directory (``hmm``) or an
    adaptation made by :func:`adapt` (``hmm``, and ``mllr`` for a transform).
    \\raises KnowbotError when it is neither."""
    p = Path(model)
    if not p.is_dir():
        raise KnowbotError("no such acoustic model or adaptation directory", path=str(p))
    if (p / MANIFEST).is_file():
        m = load_adapted(p)
        if m.method == "mllr":
            if not (p / "mllr_matrix").is_file():
                raise KnowbotError("an MLLR adaptation without its mllr_matrix", path=str(p))
            base = default_model() if m.base == "default" else Path(m.base)
            _check_model(base)
            return {"hmm": str(base), "mllr": str(p / "mllr_matrix")}
    _check_model(p)
    return {"hmm": str(p)}
