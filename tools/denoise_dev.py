"""Does denoising the audio before pocketsphinx decodes it help in white noise?

Measures word error rate, exact-sentence rate and rejections on the corpus's development commands
(knowbot/language/data/commands.yaml, offsets 2 and 7 of every 10, as tools/word_penalty_dev.py; never
table-3.5's offsets 0 of every 5), espeak-ng voices en-us and en-gb, clean and with white noise at 10 dB
SNR (noise seeds as :func:`knowbot.experiments.speech.speech_run` gives them, per context as table-3.5
runs it), on table-3.5's contextual grammars, for each denoising method in ``METHODS`` applied to the
int16 samples before ``Recognizer.recognize`` sees them:

* unadapted: pocketsphinx's US English model;
* adapted: the model MAP-adapted to the voice on the enrollment prompts (clean for the clean rows,
  clean + one 10 dB copy for the noisy rows, as table-3.5 had it then), the enrollment audio denoised by the same method.

    .venv/bin/python tools/denoise_dev.py                  # none, wiener, noisereduce-0.8: all 52 dev commands
    .venv/bin/python tools/denoise_dev.py --methods none wiener --seeds 1 2 --noisy-only
    .venv/bin/python tools/denoise_dev.py --rejection --methods none wiener   # out-of-grammar rejection, 10 dB
    .venv/bin/python tools/denoise_dev.py --cost           # CPU time per second of audio only

Adapted models are cached in ``--models`` by method name (default /tmp/denoise/models; ``--rebuild``
after changing a method); the table is printed and written as JSON to ``--out`` (default
/tmp/denoise/results.json). The noisereduce methods need ``pip install noisereduce`` (not a knowbot
dependency; left out when missing).

Results (knowbot at 71e81ce; 52 dev commands; the 10 dB rows pool noise seeds 0, 1, 2: 156 utterances,
732 reference words; WER / exact sentences / rejected in-grammar commands):

    method           model    voice   clean                 10 dB
    none             base     en-us   0.139  0.558  0/52    0.523  0.192   1/156
    wiener           base     en-us   the same              0.392  0.250   1/156
    noisereduce-0.8  base     en-us   the same              0.395  0.269   0/156
    wiener-floor0.1  base     en-us   the same              0.393  0.218   7/156
    none             base     en-gb   0.344  0.288  5/52    0.705  0.109   4/156
    wiener           base     en-gb   the same              0.596  0.147   1/156
    noisereduce-0.8  base     en-gb   the same              0.613  0.154   1/156
    wiener-floor0.1  base     en-gb   the same              0.617  0.103  15/156
    none             adapted  en-us   0.045  0.923  3/52    0.127  0.654   6/156
    wiener           adapted  en-us   the same              0.135  0.641   7/156
    noisereduce-0.8  adapted  en-us   the same              0.145  0.615   4/156
    wiener-floor0.1  adapted  en-us   the same              0.133  0.673  21/156
    none             adapted  en-gb   0.078  0.923  5/52    0.157  0.622   3/156
    wiener           adapted  en-gb   the same              0.156  0.615   8/156
    noisereduce-0.8  adapted  en-gb   the same              0.153  0.628  12/156
    wiener-floor0.1  adapted  en-gb   the same              0.154  0.641  34/156

With seed 0 only (52 utterances), also: specsub 0.545 / 0.775 base, 0.156 / 0.172 adapted (en-us / en-gb);
noisereduce (prop_decrease 1.0) 0.348 / 0.598 base, 0.168 / 0.172 adapted. Clean rows are the same for
every method: each passes clean input through unchanged. On the rejection experiment's dev sentences
(sample grammar, 10 dB, seeds 0-2), ``wiener`` rejects more out-of-grammar utterances (base 52 -> 71 %
en-us, 57 -> 79 % en-gb; adapted 81 -> 89 %, 73 -> 85 %) and, adapted, more in-grammar ones (2.5 -> 10.8 %,
4.1 -> 14.2 %; base 2.5 -> 3.3 %, 6.7 -> 7.5 %): the rejection margins were calibrated without denoising.

So denoising cuts the unadapted model's WER at 10 dB by a quarter (en-us) and a sixth (en-gb), and does
nothing for a model adapted on one denoised copy of each prompt in one pass. (Later, with six copies and
two passes, a model adapted on denoised copies did gain: ``adapt(..., denoise=True)``, the default for
noisy enrollment; see :mod:`knowbot.language.denoise`.)

:func:`knowbot.language.denoise.denoise` is the recommended method (``wiener``); the recogniser applies it
with pocketsphinx's model and with models adapted on denoised recordings (``Recognizer(denoise=...)``).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np

from knowbot.language.denoise import NO_OP_DBFS, denoise

# ---------------------------------------------------------------------------------------------------
# Denoisers: int16 in, int16 out


def _stft_frame(sample_rate: int) -> int:
    """A power of two near 32 ms (512 at 16 kHz)."""
    return 1 << int(round(np.log2(0.032 * sample_rate)))


def _noise_psd(power: np.ndarray, fraction: float = 0.1, least: int = 5) -> np.ndarray:
    """The noise's power spectrum: per bin, the mean power of the quietest ``fraction`` of the frames
    (``power`` is bins x frames), at least ``least`` frames."""
    frames = power.shape[1]
    k = min(frames, max(least, int(round(fraction * frames))))
    quiet = np.argsort(power.sum(axis=0), kind="stable")[:k]
    return power[:, quiet].mean(axis=1)


def spectral_subtraction(x: np.ndarray, sample_rate: int = 16000, over: float = 2.0,
                         floor: float = 0.05) -> np.ndarray:
    """Power spectral subtraction (Berouti et al.): |S|^2 = max(|Y|^2 - over * N, floor * |Y|^2),
    the noisy phase kept, N the mean power of the quietest tenth of the frames; a no-op on clean input
    as :func:`denoise`."""
    from scipy.signal import istft, stft

    f = np.asarray(x).astype(np.float64)
    n = len(f)
    nperseg = _stft_frame(sample_rate)
    if n < nperseg:
        return np.asarray(x).astype(np.int16)
    hop = nperseg // 4
    _, _, spec = stft(f, fs=sample_rate, window="hann", nperseg=nperseg, noverlap=nperseg - hop)
    power = np.abs(spec) ** 2
    noise = _noise_psd(power)[:, None]
    if _quiet_level(f, nperseg) <= (32768.0 * 10 ** (-NO_OP_DBFS / 20)) ** 2:
        return np.clip(np.round(f), -32768, 32767).astype(np.int16)
    gain = np.sqrt(np.maximum(1.0 - over * noise / np.maximum(power, 1e-30), floor))
    _, y = istft(spec * gain, fs=sample_rate, window="hann", nperseg=nperseg, noverlap=nperseg - hop)
    y = y[:n] if len(y) >= n else np.concatenate([y, np.zeros(n - len(y))])
    return np.clip(np.round(y), -32768, 32767).astype(np.int16)


def _quiet_level(f: np.ndarray, frame: int, fraction: float = 0.1, least: int = 5) -> float:
    """Mean power of a sample in the quietest ``fraction`` of the ``frame``-long blocks."""
    k = len(f) // frame
    p = np.sort((f[:k * frame].reshape(k, frame) ** 2).mean(axis=1))
    return float(p[:min(k, max(least, int(round(fraction * k))))].mean()) if k else 0.0


def _quietest_blocks(f: np.ndarray, frame: int, fraction: float = 0.1, least: int = 5) -> np.ndarray:
    """The quietest ``fraction`` of the ``frame``-long blocks, joined in time order (a noise sample)."""
    k = len(f) // frame
    blocks = f[:k * frame].reshape(k, frame)
    m = min(k, max(least, int(round(fraction * k))))
    quiet = np.sort(np.argsort((blocks ** 2).mean(axis=1), kind="stable")[:m])
    return blocks[quiet].ravel()


def noisereduce_gate(x: np.ndarray, sample_rate: int = 16000, prop_decrease: float = 1.0,
                     n_std: float = 1.5) -> np.ndarray:
    """noisereduce's stationary spectral gate (``reduce_noise(stationary=True)``, 512-sample frames),
    its noise statistics from the quietest tenth of the signal's 32 ms blocks (by default it would take
    them from the whole utterance, speech included); a no-op on clean input as :func:`denoise`."""
    import noisereduce

    f = np.asarray(x).astype(np.float64)
    nperseg = _stft_frame(sample_rate)
    if len(f) < 4 * nperseg or _quiet_level(f, nperseg) <= (32768.0 * 10 ** (-NO_OP_DBFS / 20)) ** 2:
        return np.clip(np.round(f), -32768, 32767).astype(np.int16)
    noise = _quietest_blocks(f, nperseg)
    y = noisereduce.reduce_noise(y=f, sr=sample_rate, stationary=True, y_noise=noise, n_fft=nperseg,
                                 prop_decrease=prop_decrease, n_std_thresh_stationary=n_std,
                                 clip_noise_stationary=False, n_jobs=1)
    return np.clip(np.round(y), -32768, 32767).astype(np.int16)


def _none(x: np.ndarray) -> np.ndarray:
    return np.asarray(x)


METHODS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "none": _none,
    "wiener": denoise,                                             # the recommended one: gain floor 0.3
    "wiener-floor0.1": lambda x: denoise(x, gain_floor=0.1),
    "specsub": spectral_subtraction,
    "noisereduce": noisereduce_gate,
    "noisereduce-0.8": lambda x: noisereduce_gate(x, prop_decrease=0.8),
}
"""Name -> int16 -> int16 denoiser applied before recognition (and before adaptation)."""
DEFAULT_METHODS = ("none", "wiener", "noisereduce-0.8")


# ---------------------------------------------------------------------------------------------------
# The measurement


class Denoised:
    """A Recognizer whose ``recognize`` denoises its (int16, 16 kHz) samples first (all speech_run calls)."""

    def __init__(self, rec: Any, fn: Callable[[np.ndarray], np.ndarray]) -> None:
        self.rec, self.fn = rec, fn

    def recognize(self, x: np.ndarray, **kw: Any) -> Any:
        return self.rec.recognize(self.fn(np.asarray(x, np.int16)), **kw)

    def __getattr__(self, name: str) -> Any:  # accepts, activate, ...
        return getattr(self.rec, name)


def adapted_model(method: str, voice: str, noise_db: float | None, models: Path, rebuild: bool) -> Path:
    """The voice's model adapted on the enrollment prompts denoised by ``method`` (cached)."""
    from knowbot.experiments.speech import enrollment_recordings
    from knowbot.language.adapt import MANIFEST, adapt

    out = models / method / (voice + ("" if noise_db is None else f"-{noise_db:g}dB"))
    if (out / MANIFEST).is_file() and not rebuild:
        return out
    fn = METHODS[method]
    recs = [(fn(x), t) for x, t in enrollment_recordings(voice, None, noise_db, copies=1)]  # as measured
    adapt(recs, out, voice=voice, overwrite=True, progress=False)
    return out


def measure(method: str, dev: list[dict], grammars: dict[str, str], voices: list[str], adapted: bool,
            models: Path, rebuild: bool, seeds: list[int] = [0],
            noises: tuple[float | None, ...] = (None, 10)) -> list[dict]:
    """Rows of WER, exact-sentence rate and rejections per model (base, adapted) x voice x noise; the
    noisy rows pool the noise seeds ``seeds`` (speech_run's ``seed``: 0 is table-3.5's)."""
    from knowbot.experiments.speech import speech_run, wer
    from knowbot.language.parse import tokenize
    from knowbot.language.speech import Recognizer

    contexts = sorted({c["context"] for c in dev})
    rows = []
    for model_kind in (("base", "adapted") if adapted else ("base",)):
        for voice in voices:
            for noise in noises:
                t0 = time.perf_counter()
                model = adapted_model(method, voice, noise, models, rebuild) if model_kind == "adapted" else None
                t_adapt = time.perf_counter() - t0
                rec = Recognizer(grammars, **({"model": str(model)} if model is not None else {}))
                wrapped = Denoised(rec, METHODS[method])
                refs, hyps, rejected = [], [], 0
                for seed in (seeds if noise is not None else [0]):
                    for ctx in contexts:
                        these = [c for c in dev if c["context"] == ctx]
                        if not these:
                            continue
                        rec.activate(ctx)
                        res = speech_run([c["text"] for c in these], "", voices=(voice,), noise_db=(noise,),
                                         seed=seed, recognizer=wrapped, progress=None)
                        refs += [" ".join(tokenize(c["text"])) for c in these]
                        hyps += [r.hypothesis for r in res]
                        rejected += sum(r.rejected for r in res)
                exact = sum(" ".join(tokenize(h)) == r for r, h in zip(refs, hyps)) if hyps else 0
                row = {"method": method, "model": model_kind, "voice": voice,
                       "noise": "clean" if noise is None else f"{noise} dB", "WER": round(wer(refs, hyps), 3),
                       "exact": round(exact / len(refs), 3), "rejected": rejected, "n": len(refs),
                       "seconds": round(time.perf_counter() - t0, 1), "adapt_seconds": round(t_adapt, 1),
                       "hypotheses": hyps}
                rows.append(row)
                print(f"{method:16s} {model_kind:8s} {voice:6s} {row['noise']:6s} WER {row['WER']:.3f} "
                      f"exact {row['exact']:.3f} rejected {rejected:2d}/{len(refs)}  ({row['seconds']:.0f} s)",
                      flush=True)
    return rows


def rejection(method: str, voices: list[str], adapted: bool, models: Path, rebuild: bool,
              seeds: list[int]) -> list[dict]:
    """The rejection experiment's dev sentences (knowbot/experiments/data/speech_rejection.yaml, ``dev``) on
    its sample grammar at 10 dB SNR: the share of out-of-grammar utterances rejected and of in-grammar
    ones rejected, with ``method`` denoising before recognition (and before adaptation)."""
    from knowbot.experiments.speech import command_grammar, load_sentences, run_cases
    from knowbot.language.speech import Recognizer

    sentences = load_sentences()
    jsgf, _ = command_grammar("sample")
    rows = []
    for model_kind in (("base", "adapted") if adapted else ("base",)):
        for voice in voices:
            t0 = time.perf_counter()
            model = adapted_model(method, voice, 10, models, rebuild) if model_kind == "adapted" else None
            rec = Recognizer({"sample": jsgf}, **({"model": str(model)} if model is not None else {}))
            cases = []
            for seed in seeds:
                cases += run_cases(Denoised(rec, METHODS[method]), sentences, "dev", (voice,), (10,), seed=seed)[0]
            ins = [c for c in cases if c.group == "in grammar"]
            oog = [c for c in cases if c.group != "in grammar"]
            row = {"method": method, "model": model_kind, "voice": voice, "noise": "10 dB",
                   "out of grammar rejected": round(sum(c.recognition.rejected for c in oog) / len(oog), 3),
                   "in grammar rejected": round(sum(c.recognition.rejected for c in ins) / len(ins), 3),
                   "n_oog": len(oog), "n_in": len(ins)}
            rows.append(row)
            print(f"{method:16s} {model_kind:8s} {voice:6s} 10 dB  out-of-grammar rejected "
                  f"{row['out of grammar rejected']:.3f} of {len(oog)}, in-grammar rejected "
                  f"{row['in grammar rejected']:.3f} of {len(ins)}  ({time.perf_counter() - t0:.0f} s)", flush=True)
    return rows


def cpu_cost(methods: list[str], voices: list[str]) -> dict[str, float]:
    """CPU seconds (one core) per second of audio of each method, on utterances at 10 dB SNR."""
    from knowbot.experiments.speech import PAD_SECONDS, add_noise
    from knowbot.language.speech import synthesize

    texts = ["bring the red cup from the kitchen to the office", "go to the lab", "is the stapler in the office"]
    clips = []
    for v in voices:
        for i, t in enumerate(texts):
            x = np.asarray(synthesize(t, voice=v))
            pad = np.zeros(int(PAD_SECONDS * 16000), np.int16)
            x = np.concatenate([pad, x, pad])
            clips.append(add_noise(x, 10.0, seed=i))  # clean input is passed through: nothing to time
    seconds = sum(len(c) for c in clips) / 16000
    out = {}
    for m in methods:
        fn = METHODS[m]
        fn(clips[1])  # imports
        t0 = time.process_time()
        for _ in range(3):
            for c in clips:
                fn(c)
        out[m] = (time.process_time() - t0) / (3 * seconds)
    return out


def clean_change(methods: list[str], voices: list[str], dev: list[dict]) -> dict[str, float]:
    """How much each method changes clean speech: the lowest SNR (dB) of output against input over
    the dev utterances (inf: unchanged)."""
    from knowbot.experiments.speech import PAD_SECONDS
    from knowbot.language.speech import synthesize

    out = {}
    clips = []
    for v in voices:
        for c in dev[:10]:
            pad = np.zeros(int(PAD_SECONDS * 16000), np.int16)
            clips.append(np.concatenate([pad, np.asarray(synthesize(c["text"], voice=v)), pad]))
    for m in methods:
        worst = np.inf
        for x in clips:
            y = METHODS[m](x).astype(np.float64)
            err = float(np.sum((y - x) ** 2))
            worst = min(worst, np.inf if err == 0 else 10 * np.log10(float(np.sum(x.astype(float) ** 2)) / err))
        out[m] = worst
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--methods", nargs="+", default=list(DEFAULT_METHODS), choices=list(METHODS),
                    help=f"default: {' '.join(DEFAULT_METHODS)} (about 9 minutes); all: {' '.join(METHODS)}")
    ap.add_argument("--voices", nargs="+", default=["en-us", "en-gb"])
    ap.add_argument("--commands", type=int, default=0, help="use the first N dev commands (0: all 52)")
    ap.add_argument("--no-adapted", action="store_true", help="unadapted model only")
    ap.add_argument("--models", type=Path, default=Path("/tmp/denoise/models"))
    ap.add_argument("--rebuild", action="store_true", help="remake cached adapted models")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0],
                    help="noise seeds of the 10 dB rows, pooled (speech_run's seed; 0 is table-3.5's)")
    ap.add_argument("--noisy-only", action="store_true", help="only the 10 dB rows (clean ones are the same "
                    "for every method: they pass clean input through)")
    ap.add_argument("--out", type=Path, default=Path("/tmp/denoise/results.json"))
    ap.add_argument("--rejection", action="store_true", help="instead: the rejection experiment's dev "
                    "sentences at 10 dB (share of out-of-grammar and in-grammar utterances rejected)")
    ap.add_argument("--cost", action="store_true", help="only CPU cost and clean-input change")
    args = ap.parse_args(argv)
    try:
        import noisereduce  # noqa: F401  (pip install noisereduce: not a dependency of knowbot)
    except ImportError:
        left = [m for m in args.methods if m.startswith("noisereduce")]
        if left:
            print(f"left out {', '.join(left)}: noisereduce is not installed (pip install noisereduce)")
            args.methods = [m for m in args.methods if m not in left]

    sys.path.insert(0, str(Path(__file__).parent))
    from knowbot.experiments.language import corpus_lexicon

    from knowbot.experiments.language import load_corpus
    from knowbot.language.grammar import active_grammars
    from knowbot.language.jsgf import to_jsgf

    commands = load_corpus()
    dev = [c for i, c in enumerate(commands) if i % 10 in (2, 7)]
    if args.commands:
        dev = dev[:args.commands]
    print("CPU seconds per second of audio:", {m: round(v, 4) for m, v in cpu_cost(args.methods, args.voices).items()})
    print("clean input, worst output/input SNR (dB):",
          {m: round(v, 1) for m, v in clean_change(args.methods, args.voices, dev).items()}, flush=True)
    if args.cost:
        return 0
    if args.rejection:
        rows = [r for m in args.methods
                for r in rejection(m, args.voices, not args.no_adapted, args.models, args.rebuild, args.seeds)]
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(rows, indent=1))
        return 0
    lexicon = corpus_lexicon(commands)
    contexts = sorted({c["context"] for c in dev})
    grammars = {ctx: to_jsgf(lexicon, active_grammars([ctx] if ctx != "command" else []), name=ctx)
                for ctx in contexts}
    print(f"{len(dev)} development commands, voices {', '.join(args.voices)}, 10 dB noise seeds "
          f"{' '.join(map(str, args.seeds))}", flush=True)
    rows: list[dict] = []
    if args.out.is_file():
        try:
            rows = [r for r in json.loads(args.out.read_text()) if r["method"] not in args.methods]
        except (ValueError, KeyError, TypeError):
            rows = []
    for m in args.methods:
        rows += measure(m, dev, grammars, args.voices, not args.no_adapted, args.models, args.rebuild, args.seeds,
                        (10,) if args.noisy_only else (None, 10))
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(rows, indent=1))
    print("\nmethod            model    voice  noise   WER    exact  rejected")
    for r in rows:
        print(f"{r['method']:17s} {r['model']:8s} {r['voice']:6s} {r['noise']:6s} {r['WER']:.3f}  {r['exact']:.3f}  "
              f"{r['rejected']}/{r['n']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
