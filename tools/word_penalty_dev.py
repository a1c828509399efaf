"""Word error rate of the speech grammar on the corpus's development commands (offsets 2 and 7 of every
10 of knowbot/language/data/commands.yaml; table-3.5 speaks offsets 0 of every 5), with the shipped
recogniser settings (WORD_PENALTY, PHONE_PENALTY, GAUSSIANS, no alternative pronunciations) and with
pocketsphinx's defaults for those (word insertion probability 0.65, phone insertion probability 1,
4 Gaussians, alternative pronunciations): the figures in WORD_PENALTY's and PHONE_PENALTY's docstrings.

    .venv/bin/python tools/word_penalty_dev.py
"""
from __future__ import annotations

from knowbot.experiments.language import corpus_lexicon, load_corpus
from knowbot.experiments.speech import speech_run, wer
from knowbot.language.grammar import active_grammars
from knowbot.language.jsgf import to_jsgf
from knowbot.language.parse import tokenize
from knowbot.language.speech import Recognizer


def main() -> int:
    commands = load_corpus()
    lexicon = corpus_lexicon(commands)
    dev = [c for i, c in enumerate(commands) if i % 10 in (2, 7)]
    contexts = sorted({c["context"] for c in dev})
    for label, kw in (("shipped", {}), ("pocketsphinx defaults", dict(word_penalty=0.65, alt_pronunciations=True,
                                                                        phone_penalty=1.0, gaussians=4))):
        rec = Recognizer({ctx: to_jsgf(lexicon, active_grammars([ctx] if ctx != "command" else []), name=ctx)
                          for ctx in contexts}, **kw)
        for voice in ("en-us", "en-gb"):
            refs, hyps = [], []
            for ctx in contexts:
                these = [c for c in dev if c["context"] == ctx]
                rec.activate(ctx)
                res = speech_run([c["text"] for c in these], "", voices=(voice,), noise_db=(None,), recognizer=rec,
                                 progress=None)
                refs += [" ".join(tokenize(c["text"])) for c in these]
                hyps += [r[3] for r in res]
            print(f"{len(dev)} development commands, {label}, {voice}: WER {wer(refs, hyps):.3f}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
