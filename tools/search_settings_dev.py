"""Word error rate and speed of recogniser settings on the corpus's development commands (offsets 2 and 7
of every 10 of knowbot/language/data/commands.yaml; table-3.5 speaks offsets 0 of every 5), voices en-us
and en-gb, clean: on table-3.5's grammars (the corpus's names, one grammar per context) and on the
language package's command grammar (the whole taxonomy's names: what the robot hears commands with),
with pocketsphinx's model and with each voice's adapted model (knowbot.experiments.speech.enrolled_model,
made once under --models). The figures in the docstrings of GAUSSIANS and MAX_HMMS in
knowbot/language/speech.py come from it; its speeds are CPU time over audio time on a shared machine, so
compare them within one run (bench/bench_speech.py is the benchmark).

    .venv/bin/python tools/search_settings_dev.py '{"shipped": {}, "t8": {"gaussians": 8}}' [--models DIR]
    .venv/bin/python tools/search_settings_dev.py '{"no accent": {"accent": null}, "accent": {"accent": "voice"}}'

``"accent": "voice"`` recognises each voice with itself as the accent (``Recognizer(accent=...)``).
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from knowbot.experiments.language import load_corpus
from knowbot.experiments.speech import PAD_SECONDS, command_grammar, enrolled_model, made_as_enrolled, wer
from knowbot.language.grammar import active_grammars
from knowbot.language.jsgf import to_jsgf
from knowbot.language.parse import tokenize
from knowbot.language.speech import Recognizer, jsgf_words, synthesize
from knowbot.experiments.language import corpus_lexicon

VOICES = ("en-us", "en-gb")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("settings", help='JSON: label -> Recognizer keyword arguments, e.g. \'{"shipped": {}}\'')
    ap.add_argument("--models", default="/tmp/knowbot-search-settings", help="where the adapted models are kept")
    ap.add_argument("--which", default="base,adapted", help="base, adapted or both (default)")
    args = ap.parse_args()
    settings = json.loads(args.settings)
    commands = load_corpus()
    lexicon = corpus_lexicon(commands)
    dev = [c for i, c in enumerate(commands) if i % 10 in (2, 7)]
    contexts = sorted({c["context"] for c in dev})
    small = {ctx: to_jsgf(lexicon, active_grammars([ctx] if ctx != "command" else []), name=ctx) for ctx in contexts}
    big, _ = command_grammar("commands")
    pad = np.zeros(int(PAD_SECONDS * 16000), np.int16)
    audio = {(v, c["text"]): np.concatenate([pad, synthesize(c["text"], voice=v), pad]) for v in VOICES for c in dev}
    models = {}
    if "adapted" in args.which:
        for v in VOICES:
            d = Path(args.models) / v
            # a model made otherwise than the experiments make it now is made again
            models[v] = d if made_as_enrolled(d, v) else enrolled_model(v, d, progress=False)
    for label, kw in settings.items():
        for which in args.which.split(","):
            for v in VOICES:
                extra = {} if which == "base" else {"model": models[v]}
                mine = {k: (v if k == "accent" and x == "voice" else x) for k, x in kw.items()}
                rec = Recognizer(dict(small), **mine, **extra)
                if rec.accent:
                    words = set().union(*(jsgf_words(j, n) for n, j in small.items()))
                    print(f"{label:12s} {which:7s} {v}: the accent {rec.accent} gave {len(rec.accent_variants)} of the "
                          f"{len(words)} words of table-3.5's grammars another pronunciation", flush=True)
                refs, hyps, cpu, secs = [], [], 0.0, 0.0
                for c in dev:
                    rec.activate(c["context"])
                    c0 = time.process_time()
                    r = rec.recognize(audio[(v, c["text"])])
                    cpu += time.process_time() - c0
                    secs += r.seconds
                    refs.append(" ".join(tokenize(c["text"])))
                    hyps.append(r.text)
                rec = Recognizer({"commands": big}, **mine, **extra)
                on_big = [c for c in dev if c["context"] == "command" and rec.accepts(c["text"])]
                right = rejected = 0
                cpu2 = secs2 = 0.0
                refs2, hyps2 = [], []
                for c in on_big:
                    c0 = time.process_time()
                    r = rec.recognize(audio[(v, c["text"])])
                    cpu2 += time.process_time() - c0
                    secs2 += r.seconds
                    right += r.text == c["text"]
                    rejected += r.rejected
                    refs2.append(" ".join(tokenize(c["text"])))
                    hyps2.append(r.text)
                print(f"{label:12s} {which:7s} {v}: corpus grammars WER {wer(refs, hyps):.3f} ({cpu / secs:.3f} x rt)"
                      f" | command grammar WER {wer(refs2, hyps2):.3f}, {right}/{len(on_big)} exactly right, "
                      f"{rejected} rejected ({cpu2 / secs2:.3f} x rt)", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
