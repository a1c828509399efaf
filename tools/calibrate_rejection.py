"""Chooses the out-of-grammar rejection margin (MARGIN_WEIGHTS, MARGIN_OFFSET in
knowbot/language/speech.py) on the 'dev' sentences of knowbot/experiments/data/speech_rejection.yaml.

It recognises the dev sentences (espeak-ng, voices en-us and en-gb, clean), then searches a small grid
of weights for the margin that rejects the most out-of-grammar utterances while rejecting at most
--max-false of the in-grammar ones, and prints the weights and the offset to paste into speech.py.
The held-out 'test' sentences (`knowbot experiments run rejection`) are not looked at.

    .venv/bin/python tools/calibrate_rejection.py [--max-false 0.025] [--json cases.json]
"""
from __future__ import annotations

import argparse
import itertools
import json

import numpy as np

from knowbot.experiments.speech import VOICES, command_grammar, load_sentences, run_cases
from knowbot.language.speech import Recognizer

KEYS = ("score", "glob", "absorbed", "words", "worst")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--max-false", type=float, default=0.025,
                    help="in-grammar rejection allowed on dev (default 0.025: half the 5 %% target, for headroom)")
    ap.add_argument("--json", help="write the dev measurements here")
    args = ap.parse_args()
    jsgf, source = command_grammar()
    rec = Recognizer({"commands": jsgf})
    cases, _ = run_cases(rec, load_sentences(), "dev", VOICES, (None,), progress="calibrate")
    feats = [(c.group == "in grammar", [c.recognition.scores[k] for k in KEYS] if c.recognition.scores else None)
             for c in cases]
    if args.json:
        with open(args.json, "w") as fh:
            json.dump([{"text": c.text, "set": c.group, "voice": c.voice, "scores": c.recognition.scores,
                        "hypothesis": c.recognition.text} for c in cases], fh, indent=1)
    ig = [f for i, f in feats if i]
    og = [f for i, f in feats if not i]
    best = None
    for w in itertools.product((0.0, 0.5, 1.0), (0.0, 0.5, 1.0), (0.0, -50.0, -100.0, -200.0, -400.0), (0.0, 0.25, 0.5), (0.0, 0.1, 0.25, 0.5)):
        if not any(w):
            continue
        m_ig = sorted(np.dot(w, f) if f else -1e9 for f in ig)
        k = int(args.max_false * len(m_ig))
        thr = m_ig[k]
        rejected = sum(1 for f in og if not f or np.dot(w, f) < thr)
        # ties: prefer the larger gap between the threshold and the out-of-grammar margins just below it
        key = (rejected, -sum(abs(x) for x in w))
        if best is None or key > best[0]:
            best = (key, w, thr, rejected)
    _, w, thr, rejected = best
    print(f"grammar: {source}")
    print(f"dev: {len(ig)} in-grammar, {len(og)} out-of-grammar recognitions")
    print("MARGIN_WEIGHTS =", dict(zip(KEYS, w)))
    print(f"MARGIN_OFFSET = {thr:.1f}   (in-grammar rejected <= {args.max_false:.1%} on dev)")
    print(f"out-of-grammar rejected on dev: {rejected}/{len(og)} = {100 * rejected / len(og):.1f} %")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
