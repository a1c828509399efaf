"""The recogniser's phone loop on the grammar pass's own senone scores.

The rejection test (:class:`knowbot.language.speech.Recognizer`) measures the grammar's best path against
an unconstrained loop of phones over the same audio. The grammar pass already scores every senone of
every frame (pocketsphinx's ``compallsen``) and writes those scores to a file when asked (its
``senlogdir``), so the loop need not compute any acoustic score again: :class:`SharedPhoneLoop` reads
that file and runs pocketsphinx's allphone search (context-independent phones, no phone language model)
on it in the C++ core (``cpp/speech/phone_loop.cpp``), step for step as pocketsphinx does, each frame
renormalised to the best senone of the phones active in it as pocketsphinx does when it scores only
those. Its segments and their scores are those of pocketsphinx's own phone loop on the same audio
(``tests/python/test_phone_loop.py`` compares them), without scoring the audio again: pocketsphinx's loop
evaluates every Gaussian codebook of the model a second time.

The model's context-independent phones come from its ``mdef`` (binary, as pocketsphinx's models ship it,
or text) and ``transition_matrices`` (Sphinx-3 binary).
"""
from __future__ import annotations

import os
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from knowbot.errors import KnowbotError

_BYTE_ORDER_MAGIC = 0x11223344
_BIN_MDEF_MAGIC = 0x46444D42  # "BMDF" read little-endian


@dataclass(frozen=True)
class ModelPhones:
    """A model's context-independent phones: their names, three senone ids each (its emitting states),
    each one's transition matrix (3 x 4 probabilities, state 3 the exit), the silence phone's index and
    the model's senone count."""

    names: tuple[str, ...]
    senones: np.ndarray
    transitions: np.ndarray
    silence: int
    n_senones: int


def _s3_header(data: bytes, path: Path) -> tuple[dict[str, str], int, str]:
    """A Sphinx-3 file's header (``s3``, name-value lines, ``endhdr``, the byte-order word): the values,
    the offset after it and the byte order (``<`` or ``>``)."""
    if not data.startswith(b"s3\n"):
        raise KnowbotError("not a Sphinx-3 file (no 's3' header)", path=str(path))
    end = data.find(b"endhdr\n")
    if end < 0 or len(data) < end + 11:
        raise KnowbotError("a Sphinx-3 header without its end", path=str(path))
    values = {}
    for line in data[3:end].decode("ascii", "replace").splitlines():
        parts = line.split(None, 1)
        if len(parts) == 2:
            values[parts[0]] = parts[1].strip()
    pos = end + len(b"endhdr\n")
    (magic,) = struct.unpack("<I", data[pos:pos + 4])
    if magic == _BYTE_ORDER_MAGIC:
        order = "<"
    elif struct.unpack(">I", data[pos:pos + 4])[0] == _BYTE_ORDER_MAGIC:
        order = ">"
    else:
        raise KnowbotError("a Sphinx-3 file with a bad byte-order word", path=str(path))
    return values, pos + 4, order


def read_transitions(path: str | os.PathLike) -> np.ndarray:
    """A model's ``transition_matrices``: (matrices, states, states + 1) float32 probabilities."""
    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as e:
        raise KnowbotError(f"cannot read the transition matrices: {e.strerror}", path=str(p)) from None
    _, pos, order = _s3_header(data, p)
    if len(data) < pos + 16:
        raise KnowbotError("transition matrices cut short", path=str(p))
    n_tmat, n_src, n_dst, total = struct.unpack(order + "4i", data[pos:pos + 16])
    if n_tmat <= 0 or n_src <= 0 or n_dst != n_src + 1 or total != n_tmat * n_src * n_dst:
        raise KnowbotError(f"transition matrices of an unsupported shape ({n_tmat} x {n_src} x {n_dst})",
                           path=str(p))
    pos += 16
    if len(data) < pos + 4 * total:
        raise KnowbotError("transition matrices cut short", path=str(p))
    return np.frombuffer(data, order + "f4", total, pos).astype(np.float32).reshape(n_tmat, n_src, n_dst)


def _read_bin_mdef(data: bytes, p: Path) -> tuple[list[str], list[tuple[int, int, bool]], np.ndarray, int]:
    """pocketsphinx's binary mdef (bin_mdef.c): CI names, (ssid, tmat, filler) per CI phone, the senone
    sequences, the senone count."""
    order = "<" if struct.unpack("<I", data[:4])[0] == _BIN_MDEF_MAGIC else ">"
    version, desc = struct.unpack(order + "2i", data[4:12])
    if version > 1:
        raise KnowbotError(f"binary mdef version {version} (this reads 1)", path=str(p))
    pos = 12 + desc
    (n_ci, n_phone, n_emit, _n_ci_sen, n_sen, _n_tmat, n_sseq, _n_ctx, n_tree, _sil) = struct.unpack(
        order + "10i", data[pos:pos + 40])
    if n_emit != 3:
        raise KnowbotError(f"the phone loop needs three-state phones, this model has {n_emit}", path=str(p))
    pos += 40
    names = []
    start = pos
    for _ in range(n_ci):
        end = data.index(b"\0", pos)
        names.append(data[pos:end].decode("ascii"))
        pos = end + 1
    pos = start + ((pos - start + 3) & ~3)
    pos += 8 * n_tree  # the CD tree: int16 ctx, int16 n_down, int32 down/pid
    phones = []
    for i in range(n_phone):
        ssid, tmat, filler = struct.unpack(order + "iiB", data[pos + 12 * i:pos + 12 * i + 9])
        if i < n_ci:
            phones.append((ssid, tmat, bool(filler)))
    pos += 12 * n_phone
    (sseq_size,) = struct.unpack(order + "i", data[pos:pos + 4])
    if sseq_size != n_sseq * n_emit:
        raise KnowbotError("a binary mdef whose senone sequences do not add up", path=str(p))
    sseq = np.frombuffer(data, order + "u2", sseq_size, pos + 4).astype(np.int64).reshape(n_sseq, n_emit)
    return names, phones, sseq, n_sen


def _read_text_mdef(text: str, p: Path) -> tuple[list[str], list[np.ndarray], list[int], int]:
    """A text mdef (version 0.3): CI names, their senone ids, their tmat ids, the senone count."""
    header: dict[str, int] = {}
    names, senones, tmats = [], [], []
    for line in text.splitlines():
        f = line.split()
        if not f or f[0].startswith("#") or f[0] == "0.3":
            continue
        if len(f) == 2 and f[1] in ("n_base", "n_tri", "n_state_map", "n_tied_state", "n_tied_ci_state",
                                    "n_tied_tmat"):
            header[f[1]] = int(f[0])
            continue
        if len(f) >= 10 and f[1] == "-" and f[2] == "-" and f[3] == "-":
            names.append(f[0])
            tmats.append(int(f[5]))
            senones.append(np.array([int(v) for v in f[6:9]]))
    if "n_tied_state" not in header or not names:
        raise KnowbotError("not an mdef: neither pocketsphinx's binary format nor a text one", path=str(p))
    return names, senones, tmats, header["n_tied_state"]


def read_model_phones(mdef: str | os.PathLike, transitions: str | os.PathLike) -> ModelPhones:
    """The context-independent phones of the model whose ``mdef`` and ``transition_matrices`` these are.

    Raises:
        KnowbotError: a file that cannot be read or is not what it should be.
    """
    p = Path(mdef)
    try:
        data = p.read_bytes()
    except OSError as e:
        raise KnowbotError(f"cannot read the model definition: {e.strerror}", path=str(p)) from None
    try:
        if len(data) >= 4 and struct.unpack("<I", data[:4])[0] in (_BIN_MDEF_MAGIC, 0x424D4446):
            names, phones, sseq, n_sen = _read_bin_mdef(data, p)
            senones = np.array([sseq[ssid] for ssid, _, _ in phones], np.int32)
            tmat_ids = [tmat for _, tmat, _ in phones]
        else:
            names, sen, tmat_ids, n_sen = _read_text_mdef(data.decode("ascii", "replace"), p)
            senones = np.array(sen, np.int32)
    except (struct.error, ValueError, IndexError) as e:
        raise KnowbotError(f"a model definition that cannot be parsed ({e})", path=str(p)) from None
    if not names:
        raise KnowbotError("a model definition without phones", path=str(p))
    tm = read_transitions(transitions)
    if tm.shape[1:] != (3, 4):
        raise KnowbotError(f"transition matrices of {tm.shape[1]} states: the phone loop needs 3",
                           path=str(transitions))
    if max(tmat_ids) >= len(tm) or min(tmat_ids) < 0:
        raise KnowbotError("the model definition names a transition matrix the model does not have", path=str(p))
    if "SIL" not in names:
        raise KnowbotError("the model has no SIL phone", path=str(p))
    return ModelPhones(tuple(names), senones, tm[tmat_ids].copy(), names.index("SIL"), int(n_sen))


def read_senone_scores(path: str | os.PathLike, n_senones: int) -> np.ndarray:
    """A senone score file pocketsphinx wrote (``senlogdir``) with every senone of every frame scored:
    (frames, senones) int16 costs, 0 for each frame's best.

    Raises:
        KnowbotError: not such a file, another model's, or frames with only some senones (pocketsphinx
            writes those without ``compallsen``).
    """
    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as e:
        raise KnowbotError(f"cannot read the senone scores: {e.strerror}", path=str(p)) from None
    values, pos, order = _s3_header(data, p)
    if values.get("n_sen") != str(n_senones):
        raise KnowbotError(f"senone scores of a model with {values.get('n_sen')} senones, not {n_senones}",
                           path=str(p))
    row = 1 + n_senones
    if (len(data) - pos) % (2 * row):
        raise KnowbotError("senone scores that are not whole frames of every senone: the file is cut short, "
                           "or pocketsphinx wrote only the active senones (compallsen off)", path=str(p))
    frames = np.frombuffer(data, order + "i2", (len(data) - pos) // 2, pos).reshape(-1, row)
    if len(frames) and not (frames[:, 0] == n_senones).all():
        raise KnowbotError("senone scores with only the active senones (compallsen off)", path=str(p))
    return np.ascontiguousarray(frames[:, 1:]).astype(np.int16, copy=False)


class SharedPhoneLoop:
    """pocketsphinx's phone loop for a decoder, run on the senone scores its grammar pass wrote.

    Args:
        config: the decoder's pocketsphinx configuration (``Decoder.config``): its model (``hmm``,
            ``mdef``, ``tmat``) and the loop's settings (``beam``, ``pbeam``, ``pip``, ``lw``,
            ``tmatfloor``, ``logbase``).
        logmath: the decoder's ``LogMath``: segment scores go through it as pocketsphinx's own
            segments' do (``Segment.ascore`` is a probability, its log an integer again).
    """

    def __init__(self, config: Any, logmath: Any) -> None:
        from knowbot._core import speech as core

        if not config["hmm"] and not (config["mdef"] and config["tmat"]):
            raise KnowbotError("the decoder names no acoustic model (hmm) for the phone loop", field="hmm")
        hmm = Path(config["hmm"] or ".")
        mdef = Path(config["mdef"] or hmm / "mdef")
        tmat = Path(config["tmat"] or hmm / "transition_matrices")
        self.phones = read_model_phones(mdef, tmat)
        self._logmath = logmath
        try:
            self._loop = core.PhoneLoop(self.phones.senones, self.phones.transitions, self.phones.silence,
                                        self.phones.n_senones, beam=float(config["beam"]),
                                        phone_beam=float(config["pbeam"]), insertion=float(config["pip"]),
                                        language_weight=float(config["lw"]),
                                        transition_floor=float(config["tmatfloor"]),
                                        log_base=float(config["logbase"]))
        except ValueError as e:
            raise KnowbotError(f"the phone loop cannot use this model: {e}", path=str(mdef)) from None

    def decode(self, scores: np.ndarray) -> list[tuple[str, int, int, float]]:
        """The loop's best path on (frames, senones) scores: (phone, first frame, last frame, acoustic
        score) per phone, as the recogniser takes pocketsphinx's segments."""
        segs, _ = self._loop.decode(scores)
        lm = self._logmath
        names = self.phones.names
        out = []
        for ci, s, e, a in segs.tolist():
            p = lm.exp(int(a))
            out.append((names[ci], s, e, float(lm.log(p)) if p > 0 else float(-(2 ** 31))))
        return out

    def decode_file(self, path: str | os.PathLike) -> list[tuple[str, int, int, float]]:
        """:meth:`decode` on a senone score file pocketsphinx wrote."""
        return self.decode(read_senone_scores(path, self.phones.n_senones))
