"""Chooses the out-of-grammar rejection margin (MARGIN_WEIGHTS, MARGIN_OFFSET in
knowbot/language/speech.py) on development sentences only.

It recognises, with voices en-us and en-gb, clean:
- on the sample grammar of knowbot/experiments/data/speech_rejection.yaml, its 'dev' sentences;
- on the language package's command grammar (the whole taxonomy's names: the grammar the robot hears
  with), the corpus's development commands (knowbot/language/data/commands.yaml, offsets 2 and 7 of
  every 10, command context; table-3.5 speaks offsets 0 of every 5) and the same 'dev' out-of-grammar
  sentences.
Then it searches a small grid of weights for the margin that rejects the most out-of-grammar
utterances (summed over the grammars) while rejecting at most --max-false of the in-grammar ones on
*each* grammar, and prints the weights and the offset to paste into speech.py. The held-out 'test'
sentences (`knowbot experiments run rejection`) and table-3.5's commands are not looked at.

    .venv/bin/python tools/calibrate_rejection.py [--max-false 0.04] [--grammars sample,commands] [--json cases.json]
    .venv/bin/python tools/calibrate_rejection.py --adapted /tmp/enrolled --max-false 0.02  # ADAPTED_MARGIN_*
    .venv/bin/python tools/calibrate_rejection.py --set loop_downsampling=2  # with other Recognizer settings
    .venv/bin/python tools/calibrate_rejection.py --set 'accent="voice"'  # each voice with its accent
    .venv/bin/python tools/calibrate_rejection.py --from-json cases.json [--adapted x]  # choose again, no recognition
    .venv/bin/python tools/calibrate_rejection.py --model /tmp/knowbot-si/si-clean-a3 --set 'accent="voice"' \
        --max-false 0.02   # one model for both voices (the speaker-independent model)

With --adapted, each voice is recognised with its speaker-adapted model (the enrollment prompts, clean:
knowbot.experiments.speech.enrolled_model), and the margin chosen is the adapted models' (ADAPTED_MARGIN_*).
With --adapted and --noise-db 10 the sample grammar's dev sentences are also heard with white noise at
that SNR (seeds of their own, apart from the rejection experiment's), each voice recognised with its model
adapted for that noise (the prompts clean plus NOISE_COPIES noisy copies in NOISE_PASSES passes, as the
experiment's noisy rows), and the margin of models adapted for noise (ADAPTED_NOISY_MARGIN_*) is chosen on
them alone; the tool also prints what the clean margin did there.

    .venv/bin/python tools/calibrate_rejection.py --adapted /tmp/enrolled --noise-db 10 --max-false 0.02 [--reuse]

With --base (and --noisy-base for --noise-db) each voice's models are adapted from those models instead of
pocketsphinx's: the speaker-independent ones, as the experiments' 'adapted from speaker-independent' rows
(the adapted models' margins serve them).

    .venv/bin/python tools/calibrate_rejection.py --adapted /tmp/enrolled --base DIR/speaker-independent \
        --noisy-base DIR/speaker-independent-10dB --noise-db 10 --max-false 0.02 [--reuse]

The adapted margins are chosen with --max-false 0.02: their out-of-grammar rejection is 100 % on the sample
grammar's dev at 4 % and at 2 %, and at 4 % (three of 80 dev commands) the held-out ones went over 5 %.

Without --adapted, --noise-db measures what a margin of its own would do for pocketsphinx's model on
noisy speech (``--grammars sample --noise-db 10``): on dev at 10 dB the best of the grid rejected 73.0 % of
the out-of-grammar sentences with 3.8 % of the in-grammar ones, where the shipped MARGIN_* rejected 74.0 %
with 10.0 %. No margin reaches the target there, so the recogniser has none for noise with that model.
"""
from __future__ import annotations

import argparse
import itertools
import json

import numpy as np

from knowbot.experiments.speech import VOICES, command_grammar, load_sentences, run_cases
from knowbot.language.speech import Recognizer

KEYS = ("score", "glob", "absorbed", "words", "worst")
# the raw per-frame score ("score") is left out (weight 0): it falls with the noise level, and a margin
# leaning on it, chosen on clean dev sentences, rejected every in-grammar command of the rejection
# experiment at 10 dB SNR; the others are measured against the phone loop over the same audio
TARGET = 0.9
"""The issue's target: at least 90 % of out-of-grammar utterances rejected (with at most 5 % of in-grammar
ones). With pocketsphinx's model only the sample grammar can reach it, and the rates' sum alone chose
88 % / 48 % (sample / command grammar) over 91 % / 43 %."""
DEV_NOISE_SEED = 31
"""run_cases' noise seed for the dev sentences (the rejection experiment's test sentences use 0)."""
GRID = ((0.0,), (0.0, 0.5, 1.0), (0.0, -50.0, -100.0, -200.0, -400.0), (0.0, 0.25, 0.5), (0.0, 0.1, 0.25, 0.5))


def dev_sets(which: str) -> tuple[str, dict]:
    """The grammar and its development sentences (``sample`` or ``commands``)."""
    sentences = load_sentences()
    if which == "sample":
        return command_grammar("sample")[0], sentences
    from knowbot.experiments.language import load_corpus

    dev = [c["text"] for i, c in enumerate(load_corpus()) if i % 10 in (2, 7) and c["context"] == "command"]
    return command_grammar("commands")[0], {"dev": {"in_grammar": dev,
                                                    "out_of_grammar": sentences["dev"]["out_of_grammar"]}}


def choose(sets: dict[str, tuple[list, list]], max_false: float) -> tuple[tuple, float, dict]:
    """The grid's best weights: the threshold is the lowest of the grammars' ``max_false`` quantiles of
    in-grammar margins; the most grammars on which ``TARGET`` of out-of-grammar utterances are rejected
    wins, then the most rejected (the rates summed over the grammars), then the smallest weights."""
    best = None
    for w in itertools.product(*GRID):
        if not any(w):
            continue
        thr = min(sorted(np.dot(w, f) if f else -1e9 for f in ig)[int(max_false * len(ig))]
                  for ig, _ in sets.values())
        rejected = {g: sum(1 for f in og if not f or np.dot(w, f) < thr) for g, (_, og) in sets.items()}
        rates = [r / len(sets[g][1]) for g, r in rejected.items()]
        key = (sum(x >= TARGET for x in rates), sum(rates), -sum(abs(x) for x in w))
        if best is None or key > best[0]:
            best = (key, w, thr, rejected)
    return best[1], best[2], best[3]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--max-false", type=float, default=0.04,
                    help="in-grammar rejection allowed on dev, on each grammar (default 0.04, under the 5 %% target)")
    ap.add_argument("--grammars", default="sample,commands", help="sample, commands or both (default)")
    ap.add_argument("--json", help="write the dev measurements here")
    ap.add_argument("--model", metavar="DIR",
                    help="recognise every voice with this adapted model (e.g. the speaker-independent model, "
                         "with --set 'accent=\"voice\"'); the margin chosen is the adapted models'")
    ap.add_argument("--noisy-model", metavar="DIR", help="with --model and --noise-db: the model for the noisy set")
    ap.add_argument("--adapted", metavar="DIR",
                    help="recognise with each voice's speaker-adapted model (enrollment prompts, clean; made in DIR) "
                         "and choose ADAPTED_MARGIN_WEIGHTS and ADAPTED_MARGIN_OFFSET")
    ap.add_argument("--base", metavar="MODEL",
                    help="with --adapted: adapt this model to each voice instead of pocketsphinx's (the clean "
                         "speaker-independent model: the experiments' 'adapted from speaker-independent' rows)")
    ap.add_argument("--noisy-base", metavar="MODEL",
                    help="with --adapted, --base and --noise-db: the base of the models adapted for noise")
    ap.add_argument("--reuse", action="store_true",
                    help="with --adapted: take the adaptations already in DIR (as the experiments leave them in "
                         "OUT/enrolled: VOICE, VOICE-10dB) instead of making them again")
    ap.add_argument("--noise-db", type=float, metavar="SNR",
                    help="also the sample grammar's dev sentences at this SNR, to choose the margin for noisy speech: "
                         "with --adapted, recognised with models adapted for it (ADAPTED_NOISY_MARGIN_*); without, "
                         "with pocketsphinx's model (printed as NOISY_MARGIN_*; the recogniser has none)")
    ap.add_argument("--from-json", metavar="FILE", help="choose from measurements written by --json (no recognition)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a Recognizer setting to calibrate with (a JSON value), e.g. --set gaussians=8")
    args = ap.parse_args()
    try:
        settings = {k: json.loads(v) for k, v in (a.split("=", 1) for a in args.set)}
    except ValueError:
        ap.error(f"--set takes KEY=VALUE with a JSON value, not {args.set}")
    sets, dump = {}, []
    models = {}
    if args.from_json:
        with open(args.from_json) as fh:
            dump = json.load(fh)
        args.adapted = args.adapted or None
        for which in dict.fromkeys(c["grammar"] for c in dump):
            feats = [(c["set"] == "in grammar", [c["scores"][k] for k in KEYS] if c["scores"] else None)
                     for c in dump if c["grammar"] == which]
            sets[which] = ([f for i, f in feats if i], [f for i, f in feats if not i])
        args.grammars = ""
        args.noise_db = None
    if args.adapted and not args.from_json:
        from pathlib import Path

        from knowbot.experiments.speech import enrolled_model

        from knowbot.experiments.speech import made_as_enrolled
        from knowbot.language.adapt import MANIFEST

        if (args.noisy_base is not None) != (args.base is not None and args.noise_db is not None):
            ap.error("--noisy-base goes with --base and --noise-db, and they with it")
        from knowbot.errors import KnowbotError
        from knowbot.language.adapt import check_base

        for b in (args.base, args.noisy_base):
            try:
                check_base(b)
            except KnowbotError as e:
                ap.error(str(e))

        def model(voice: str, d: Path, noise_db: float | None = None, base: str | None = None) -> Path:
            if args.reuse and (d / MANIFEST).is_file():  # only one made as the experiments make it
                if made_as_enrolled(d, voice, noise_db=noise_db, base=base):
                    return d
                print(f"{d}: adapted otherwise than the experiments adapt now: made again")
            return enrolled_model(voice, d, noise_db=noise_db, base=base)

        tag = "" if args.base is None else "-from-si"
        models = {v: model(v, Path(args.adapted) / f"{v}{tag}", base=args.base) for v in VOICES}
        if args.noise_db is not None:
            noisy_models = {v: model(v, Path(args.adapted) / f"{v}-{args.noise_db:g}dB{tag}", noise_db=args.noise_db,
                                     base=args.noisy_base) for v in VOICES}
    elif args.reuse or args.base or args.noisy_base:
        ap.error("--reuse, --base and --noisy-base go with --adapted")
    if args.model and args.adapted:
        ap.error("--model or --adapted, not both")
    if args.noisy_model and not args.model:
        ap.error("--noisy-model goes with --model")
    if args.model and not args.from_json:  # one model for every voice (the speaker-independent model)
        from pathlib import Path

        models = {v: Path(args.model) for v in VOICES}
        if args.noise_db is not None:
            if not args.noisy_model:
                ap.error("--model with --noise-db needs --noisy-model DIR")
            noisy_models = {v: Path(args.noisy_model) for v in VOICES}
    todo = [(w, None) for w in filter(None, args.grammars.split(","))]
    if args.noise_db is not None and not args.from_json:
        todo.append(("sample", args.noise_db))
    for which, snr in todo:
        jsgf, sentences = dev_sets(which)
        cases = []
        use = models if snr is None or not models else noisy_models
        # --set 'accent="voice"': each voice heard with itself as the accent, so one recogniser a voice
        apart = use or settings.get("accent") == "voice"
        for voices, kw in ([((v,), {"model": use[v]} if use else {}) for v in VOICES] if apart else [(VOICES, {})]):
            mine = {k: (voices[0] if k == "accent" and x == "voice" else x) for k, x in settings.items()}
            rec = Recognizer({"commands": jsgf}, **kw, **mine)
            cases += run_cases(rec, sentences, "dev", voices, (snr,), seed=DEV_NOISE_SEED,
                               progress=f"calibrate {which}{'' if snr is None else f' {snr:g} dB'}")[0]
        if snr is not None:
            which = f"{which} {snr:g} dB"
        feats = [(c.group == "in grammar", [c.recognition.scores[k] for k in KEYS] if c.recognition.scores else None)
                 for c in cases]
        sets[which] = ([f for i, f in feats if i], [f for i, f in feats if not i])
        dump += [{"grammar": which, "text": c.text, "set": c.group, "voice": c.voice, "scores": c.recognition.scores,
                  "hypothesis": c.recognition.text} for c in cases]
    if args.json and not args.from_json:
        with open(args.json, "w") as fh:
            json.dump(dump, fh, indent=1)
    prefix = "ADAPTED_" if models or args.adapted or args.model else ""
    # clean sets choose the clean margin, noisy ones ("sample 10 dB") the margin for models adapted for noise
    for noisy in (False, True):
        part = {g: v for g, v in sets.items() if ("dB" in g) == noisy}
        if not part:
            continue
        w, thr, rejected = choose(part, args.max_false)
        name = prefix + ("NOISY_" if noisy else "") + "MARGIN"  # noisy sets: the models adapted for noise
        if noisy and args.model:  # one model of several speakers, for noise: the speaker-independent one's
            name = "SI_NOISY_MARGIN"
        print(f"{name}_WEIGHTS =", dict(zip(KEYS, w)))
        print(f"{name}_OFFSET = {thr:.1f}   (in-grammar rejected <= {args.max_false:.1%} on dev, each grammar)")
        for g, (ig, og) in part.items():
            false = sum(1 for f in ig if not f or np.dot(w, f) < thr)
            print(f"{g}: dev {len(ig)} in-grammar, {len(og)} out-of-grammar recognitions; out of grammar rejected "
                  f"{rejected[g]}/{len(og)} = {100 * rejected[g] / len(og):.1f} %, in grammar {false}/{len(ig)} = "
                  f"{100 * false / len(ig):.1f} %")
            if prefix:  # what the shipped margin for such models does on them
                from knowbot.language import speech

                vec = [getattr(speech, name + "_WEIGHTS")[k] for k in KEYS]
                off = getattr(speech, name + "_OFFSET")
                r = sum(1 for f in og if not f or np.dot(vec, f) < off)
                fr = sum(1 for f in ig if not f or np.dot(vec, f) < off)
                print(f"  with the shipped {name}_*: out of grammar rejected {100 * r / len(og):.1f} %, "
                      f"in grammar {100 * fr / len(ig):.1f} %")
            if noisy:  # what the shipped clean margin did on them
                from knowbot.language import speech

                cw = getattr(speech, prefix + "MARGIN_WEIGHTS")
                co = getattr(speech, prefix + "MARGIN_OFFSET")
                vec = [cw[k] for k in KEYS]
                r = sum(1 for f in og if not f or np.dot(vec, f) < co)
                fr = sum(1 for f in ig if not f or np.dot(vec, f) < co)
                print(f"  with the shipped {prefix}MARGIN_*: out of grammar rejected {100 * r / len(og):.1f} %, "
                      f"in grammar {100 * fr / len(ig):.1f} %")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
