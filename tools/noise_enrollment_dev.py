"""How many noisy copies of each enrollment prompt should a model adapted for noise hear?

Word error rate, exact sentences and rejections on the corpus's development commands (offsets 2 and 7 of
every 10 of knowbot/language/data/commands.yaml; table-3.5 speaks offsets 0 of every 5), espeak-ng voices
en-us and en-gb, with white noise at 10 dB SNR (noise seeds of their own, apart from the enrollment's and
table-3.5's), on table-3.5's contextual grammars (the corpus's names), each voice recognised with its model
MAP-adapted on the 150 enrollment prompts read clean plus N noisy copies of each, in P alignment and
re-estimation passes (:func:`knowbot.experiments.speech.enrolled_model` with ``copies=N, passes=P``). The
figures in the docstrings of ``NOISE_COPIES`` and ``NOISE_PASSES`` in knowbot/experiments/speech.py come
from it; with ``--snr clean`` the test commands and the enrollment are clean (``NOISE_PASSES``' clean figures).

    .venv/bin/python tools/noise_enrollment_dev.py [--copies 1 3 6] [--passes 1] [--voices en-us en-gb] [--models DIR]
    .venv/bin/python tools/noise_enrollment_dev.py --copies 6 --passes 1 2 3
    .venv/bin/python tools/noise_enrollment_dev.py --snr clean --passes 1 2
    .venv/bin/python tools/noise_enrollment_dev.py --copies 6 --passes 2 --set gaussians=8   # other decoder settings
    .venv/bin/python tools/noise_enrollment_dev.py --copies 6 --passes 2 --set accent=null   # no accent
    .venv/bin/python tools/noise_enrollment_dev.py --copies 6 --passes 2 --set 'accent="voice"'   # each voice's own

With ``--base MODEL`` each voice's model is adapted from MODEL instead of pocketsphinx's (the
speaker-independent model, clean or for noise: the experiments' "adapted from speaker-independent" rows);
``--dev all`` speaks every command but table-3.5's (offsets 1-4 and 6-9 of every 10: 209 commands, four
times the default set), for differences the small set cannot show:

    .venv/bin/python tools/noise_enrollment_dev.py --copies 6 --passes 2 --dev all [--base DIR/speaker-independent-10dB]
    .venv/bin/python tools/noise_enrollment_dev.py --snr clean --dev all [--base DIR/speaker-independent]

Models are kept in ``--models`` (default /tmp/knowbot-noise-enrollment) and made again with ``--rebuild``.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from knowbot.errors import KnowbotError
from knowbot.experiments.language import corpus_lexicon, load_corpus
from knowbot.experiments.speech import _utterance_audio, add_noise, enrolled_model, made_as_enrolled, wer
from knowbot.language.adapt import check_base
from knowbot.language.grammar import active_grammars
from knowbot.language.jsgf import to_jsgf
from knowbot.language.parse import tokenize
from knowbot.language.speech import Recognizer

TEST_NOISE_SEED = 55_555
"""Seeds the dev utterances' noise (utterance i: this + i), apart from the enrollment copies' and the tests'."""


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--copies", type=int, nargs="+", default=[1, 3, 6])
    ap.add_argument("--voices", nargs="+", default=["en-us", "en-gb"])
    ap.add_argument("--passes", type=int, nargs="+", default=[1])
    ap.add_argument("--snr", default="10", help="the SNR in dB (default 10), or clean")
    ap.add_argument("--models", type=Path, default=Path("/tmp/knowbot-noise-enrollment"))
    ap.add_argument("--rebuild", action="store_true")
    ap.add_argument("--base", type=Path, default=None,
                    help="adapt this model (e.g. a speaker-independent model) instead of pocketsphinx's")
    ap.add_argument("--dev", choices=("2,7", "all"), default="2,7",
                    help="the dev commands: offsets 2 and 7 of every 10 (the default), or all but table-3.5's 0 and 5")
    ap.add_argument("--show", action="store_true", help="print every command not heard word for word")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a Recognizer setting to recognise with (a JSON value), e.g. --set word_penalty=0.05")
    args = ap.parse_args()
    try:
        settings = {k: json.loads(v) for k, v in (a.split("=", 1) for a in args.set)}
    except ValueError:
        ap.error(f"--set takes KEY=VALUE with a JSON value, not {args.set}")
    commands = load_corpus()
    lexicon = corpus_lexicon(commands)
    offsets = (2, 7) if args.dev == "2,7" else (1, 2, 3, 4, 6, 7, 8, 9)
    dev = [c for i, c in enumerate(commands) if i % 10 in offsets]
    grammars = {ctx: to_jsgf(lexicon, active_grammars([ctx] if ctx != "command" else []), name=ctx)
                for ctx in sorted({c["context"] for c in dev})}
    refs = [" ".join(tokenize(c["text"])) for c in dev]
    try:
        snr = None if args.snr == "clean" else float(args.snr)
    except ValueError:
        ap.error(f"--snr takes a number of dB or clean, not {args.snr!r}")
    try:
        check_base(args.base)
    except KnowbotError as e:
        ap.error(str(e))
    runs = [(n, p) for n in (args.copies if snr is not None else [0]) for p in args.passes]
    print(f"{len(dev)} dev commands, " + ("clean" if snr is None else f"white noise at {snr:g} dB SNR")
          + "; WER, exact sentences, rejected")
    for v in args.voices:
        tests = [_utterance_audio(c["text"], v) for c in dev]
        if snr is not None:
            tests = [add_noise(x, snr, seed=TEST_NOISE_SEED + i) for i, x in enumerate(tests)]
        for n, p in runs:
            d = args.models / ((f"{v}-clean" if snr is None else f"{v}-{snr:g}dB-x{n}") + ("" if p == 1 else f"-p{p}")
                               + ("" if args.base is None else f"-from-{args.base.name}"))
            t0 = time.perf_counter()
            # a model made otherwise than the experiments make it now is made again
            if args.rebuild or not made_as_enrolled(d, v, noise_db=snr, passes=p, base=args.base):
                enrolled_model(v, d, noise_db=snr, copies=max(n, 1), passes=p, base=args.base, progress=False)
            made = time.perf_counter() - t0
            rec = Recognizer(dict(grammars), model=d,
                             **{k: (v if k == "accent" and x == "voice" else x) for k, x in settings.items()})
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
            what = "clean" if snr is None else f"{n} noisy cop{'y' if n == 1 else 'ies'}"
            print(f"{v}  {what}, {p} pass{'' if p == 1 else 'es'}:  WER {wer(refs, hyps):.3f}  exact {exact}/{len(dev)}"
                  f"  rejected {rejected}  (model made in {made:.0f} s)", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
