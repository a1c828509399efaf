"""Does a model adapted to many other synthetic speakers hear a speaker it has never heard?

Word error rate, exact sentences and rejections on the corpus's development commands (offsets 2 and 7 of
every 10 of knowbot/language/data/commands.yaml; table-3.5 speaks offsets 0 of every 5), espeak-ng voices
en-us and en-gb (the test voices, default variant), on table-3.5's contextual grammars (the corpus's
names), each voice recognised with its accent by pocketsphinx's own model and by the speaker-independent
model (:func:`knowbot.experiments.speech.speaker_independent_model`: MAP-adapted on the enrollment prompts
read by espeak-ng's other English accents in other variants, none a test voice). With ``--near-out`` each
test voice gets a model without the accent nearest its own too (en-us: en-us-nyc; en-gb: en-gb-x-rp).

    .venv/bin/python tools/speaker_independent_dev.py [--snr clean|10] [--near-out] [--per-accent 3] [--show]
    .venv/bin/python tools/speaker_independent_dev.py --snr 10 --copies 1 --set gaussians=8

Models are kept in ``--models`` (default /tmp/knowbot-si) and made again with ``--rebuild``.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from knowbot.experiments.language import corpus_lexicon, load_corpus
from knowbot.experiments.speech import (SI_NOISE_COPIES, _utterance_audio, add_noise, speaker_independent_model,
                                        speaker_independent_voices, wer)
from knowbot.language.adapt import MANIFEST, load_adapted
from knowbot.language.grammar import active_grammars
from knowbot.language.jsgf import to_jsgf
from knowbot.language.parse import tokenize
from knowbot.language.speech import Recognizer

TEST_NOISE_SEED = 55_555
"""The dev utterances' noise seeds (utterance i: this + i), as tools/noise_enrollment_dev.py's."""
NEAR = {"en-us": "en-us-nyc", "en-gb": "en-gb-x-rp"}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--voices", nargs="+", default=["en-us", "en-gb"])
    ap.add_argument("--snr", default="clean", help="the SNR in dB, or clean (the default)")
    ap.add_argument("--copies", type=int, default=SI_NOISE_COPIES, help="noisy copies of each reading (with --snr)")
    ap.add_argument("--passes", type=int, default=None)
    ap.add_argument("--per-accent", type=int, default=3)
    ap.add_argument("--near-out", action="store_true", help="also a model without the test voice's nearest accent")
    ap.add_argument("--no-base", action="store_true", help="leave out pocketsphinx's own model")
    ap.add_argument("--models", type=Path, default=Path("/tmp/knowbot-si"))
    ap.add_argument("--rebuild", action="store_true")
    ap.add_argument("--show", action="store_true", help="print every command not heard word for word")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a Recognizer setting to recognise with (a JSON value), e.g. --set gaussians=8")
    args = ap.parse_args()
    try:
        settings = {k: json.loads(v) for k, v in (a.split("=", 1) for a in args.set)}
        snr = None if args.snr == "clean" else float(args.snr)
    except ValueError:
        ap.error("--set takes KEY=VALUE with a JSON value, --snr a number of dB or clean")
    commands = load_corpus()
    lexicon = corpus_lexicon(commands)
    dev = [c for i, c in enumerate(commands) if i % 10 in (2, 7)]
    grammars = {ctx: to_jsgf(lexicon, active_grammars([ctx] if ctx != "command" else []), name=ctx)
                for ctx in sorted({c["context"] for c in dev})}
    refs = [" ".join(tokenize(c["text"])) for c in dev]
    tag = "clean" if snr is None else f"{snr:g}dB-x{args.copies}"

    def model(exclude: tuple[str, ...]) -> Path:
        voices = speaker_independent_voices(exclude, per_accent=args.per_accent)
        d = args.models / (f"si-{tag}-a{args.per_accent}" + ("" if not exclude else "-no-" + "-".join(exclude)))
        if args.rebuild or not (d / MANIFEST).is_file() or load_adapted(d).noise_db != snr \
                or (args.passes is not None and load_adapted(d).passes != args.passes):
            t0 = time.perf_counter()
            speaker_independent_model(d, voices=voices, noise_db=snr, copies=args.copies, passes=args.passes,
                                      progress=f"speaker-independent model, {len(voices)} voices")
            print(f"  model {d.name}: {len(voices)} voices ({', '.join(voices)}), made in "
                  f"{time.perf_counter() - t0:.0f} s", flush=True)
        return d

    print(f"{len(dev)} dev commands, " + ("clean" if snr is None else f"white noise at {snr:g} dB SNR")
          + "; WER, exact sentences, rejected")
    for v in args.voices:
        tests = [_utterance_audio(c["text"], v) for c in dev]
        if snr is not None:
            tests = [add_noise(x, snr, seed=TEST_NOISE_SEED + i) for i, x in enumerate(tests)]
        runs = ([("pocketsphinx's model", None)] if not args.no_base else []) + [("speaker-independent", model(()))]
        if args.near_out and v in NEAR:
            runs.append((f"speaker-independent without {NEAR[v]}", model((NEAR[v],))))
        for name, m in runs:
            rec = Recognizer(dict(grammars), **{"accent": v, **({"model": m} if m is not None else {}),
                                                **{k: (v if k == "accent" and x == "voice" else x)
                                                   for k, x in settings.items()}})
            hyps, rejected = [], 0
            for c, x in zip(dev, tests):
                rec.activate(c["context"])
                r = rec.recognize(x)
                hyps.append(r.text)
                rejected += r.rejected
            exact = sum(a == b for a, b in zip(refs, hyps))
            if args.show:
                for a, b in zip(refs, hyps):
                    if a != b:
                        print(f"    said  {a}\n    heard {b}")
            print(f"{v}  {name}:  WER {wer(refs, hyps):.3f}  exact {exact}/{len(dev)}  rejected {rejected}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
