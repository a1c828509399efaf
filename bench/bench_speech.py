"""Speech benchmark: recognition real-time factor (both passes: the JSGF grammar and the phone loop used
for rejection, which runs on the grammar pass's senone scores; pocketsphinx's own loop alongside for
comparison) and espeak-ng synthesis speed. Writes bench/results/speech.json.

    .venv/bin/python bench/bench_speech.py [--out bench/results/speech.json] [--repeats 3]

Run it on one core (``make bench`` pins it with taskset). The grammar is the sample grammar of the
rejection experiment; a few corpus commands are also timed on the language package's grammars
(``recognition_corpus_grammar``: table-3.5's, the corpus's names; ``recognition_command_grammar``: the
whole taxonomy's names), with pocketsphinx's model and with one adapted to the voice (``*_adapted``),
and the command grammar on its minimal network against pocketsphinx's own conversion of the JSGF
(``recognition_command_grammar_networks``).
"""
from __future__ import annotations

import argparse
import importlib.metadata
import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from knowbot.experiments.speech import PAD_SECONDS, command_grammar, load_sentences  # noqa: E402
from knowbot.language.fsg import compile_jsgf  # noqa: E402
from knowbot.language.speech import MARGIN_SCALE, Recognizer, espeak_available, synthesize  # noqa: E402


def networks(grammar: str, texts: list[str], pad: np.ndarray, repeats: int) -> dict:
    """The command grammar searched on its minimal network (the default) and on pocketsphinx's own
    conversion of the JSGF (``network="pocketsphinx"``), interleaved on the same commands."""
    recs = {net: Recognizer({"commands": grammar}, network=net) for net in ("minimal", "pocketsphinx")}
    cpu = dict.fromkeys(recs, 0.0)
    seconds, same = 0.0, 0
    for t in texts:
        x = np.concatenate([pad, synthesize(t), pad])
        heard = {}
        for _ in range(repeats):
            for net, rec in recs.items():
                c0 = time.process_time()
                r = rec.recognize(x)
                cpu[net] += time.process_time() - c0
                heard[net] = r.text
            seconds += r.seconds
        same += heard["minimal"] == heard["pocketsphinx"]
    return {"note": "the command grammar's commands, pocketsphinx's model, the two networks interleaved",
            "utterances": len(texts), "repeats": repeats, "audio_seconds": round(seconds, 2),
            "real_time_factor_cpu_minimal": round(cpu["minimal"] / seconds, 4),
            "real_time_factor_cpu_pocketsphinx": round(cpu["pocketsphinx"] / seconds, 4),
            "x_slower": round(cpu["pocketsphinx"] / cpu["minimal"], 2),
            "same_text": f"{same} of {len(texts)} utterances"}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="bench/results/speech.json")
    ap.add_argument("--repeats", type=int, default=3, help="recognitions of each utterance (default 3)")
    ap.add_argument("--big", type=int, default=8, help="corpus commands on the command grammar (default 8)")
    args = ap.parse_args()
    if not espeak_available():
        print("bench_speech: skipped: espeak-ng is not installed (apt-get install espeak-ng)", file=sys.stderr)
        return 0
    sentences = load_sentences()
    jsgf, source = command_grammar()
    t0 = time.perf_counter()
    rec = Recognizer({"commands": jsgf})
    setup = time.perf_counter() - t0
    texts = [s for s in sentences["test"]["in_grammar"] if rec.accepts(s)] or sentences["test"]["in_grammar"]
    texts = texts[:20]
    oog = [s for cat in sentences["test"]["out_of_grammar"].values() for s in cat][:20]
    pad = np.zeros(int(PAD_SECONDS * 16000), np.int16)

    # synthesis speed
    synth_cpu = synth_wall = synth_audio = 0.0
    audio = []
    for t in texts + oog:
        w0, c0 = time.perf_counter(), time.process_time()
        x = synthesize(t)
        synth_wall += time.perf_counter() - w0
        synth_cpu += time.process_time() - c0
        synth_audio += len(x) / 16000
        audio.append(np.concatenate([pad, x, pad]))

    # recognition speed (CPU time of this process: pocketsphinx runs in it, single-threaded), interleaved
    # with the same recogniser on pocketsphinx's own phone loop (a decoder of its own that scores the audio
    # again), so that the two are compared within one run on this shared machine
    own = Recognizer({"commands": jsgf}, phone_loop="pocketsphinx")
    cpu = wall = seconds = own_cpu = 0.0
    per = []
    same = 0
    moved = []  # how far the rejection margin moved between the two loops
    for x in audio:
        for _ in range(args.repeats):
            w0, c0 = time.perf_counter(), time.process_time()
            r = rec.recognize(x)
            c = time.process_time() - c0
            wall += time.perf_counter() - w0
            cpu += c
            seconds += r.seconds
            per.append(c / r.seconds)
            c0 = time.process_time()
            r2 = own.recognize(x)
            own_cpu += time.process_time() - c0
        same += (r.text, r.rejected) == (r2.text, r2.rejected)
        if r.scores and r2.scores:
            moved.append(abs(rec.margin(r.scores, rec.margin_weights) - own.margin(r2.scores, own.margin_weights)))
    doc = {
        "benchmark": "speech",
        "machine": {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
                    "cpus": os.cpu_count(), "affinity": sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
                    "python": platform.python_version()},
        # knowbot's build of it (third_party/pocketsphinx) or the PyPI wheel; the AVX2 evaluation off or on
        "pocketsphinx": {"version": importlib.metadata.version("pocketsphinx"),
                         "ptm_scalar": bool(os.environ.get("POCKETSPHINX_PTM_SCALAR", "") not in ("", "0"))},
        "parameters": {"grammar": source, "grammar_bytes": len(jsgf), "utterances": len(audio),
                       "repeats": args.repeats, "padding_seconds": PAD_SECONDS, "voice": "en-us"},
        "recognizer_setup_seconds": round(setup, 3),
        "recognition": {"audio_seconds": round(seconds, 2), "cpu_seconds": round(cpu, 3), "wall_seconds": round(wall, 3),
                        "real_time_factor_cpu": round(cpu / seconds, 4), "real_time_factor_wall": round(wall / seconds, 4),
                        "real_time_factor_cpu_p95": round(float(np.percentile(per, 95)), 4),
                        "target": "< 0.1 x real time on one core", "phone_loop": rec.loop_source},
        "recognition_pocketsphinx_loop": {
            "note": "the same utterances, interleaved, with Recognizer(phone_loop='pocketsphinx')",
            "cpu_seconds": round(own_cpu, 3), "real_time_factor_cpu": round(own_cpu / seconds, 4),
            "x_slower_than_the_shared_loop": round(own_cpu / cpu, 2),
            "same_outcome": f"{same} of {len(audio)} utterances (text and rejection)",
            "margin_moved_mean": round(float(np.mean(moved)), 3) if moved else None,
            "margin_moved_max": round(float(np.max(moved)), 3) if moved else None,
            "margin_scale": MARGIN_SCALE},
        "synthesis": {"audio_seconds": round(synth_audio, 2), "wall_seconds": round(synth_wall, 3),
                      "real_time_factor_wall": round(synth_wall / synth_audio, 4),
                      "x_faster_than_real_time": round(synth_audio / synth_wall, 1),
                      "note": "espeak-ng runs as a subprocess: wall time includes starting it"},
    }
    # the language package's grammars, with pocketsphinx's model and with one adapted to the voice
    # (knowbot.language.adapt on the enrollment prompts, as table-3.5's adapted rows): the corpus grammar
    # (table-3.5's: the rules with the 94 names of the corpus's world, command context) and the command
    # grammar (the whole taxonomy's names, about 700)
    from knowbot.experiments.language import load_corpus
    from knowbot.language.adapt import tools_missing

    big, big_source = command_grammar("commands")
    if big_source != source:
        import tempfile

        from knowbot.experiments.speech import enrolled_model
        from knowbot.language.grammar import active_grammars
        from knowbot.language.jsgf import to_jsgf

        from knowbot.experiments.language import corpus_lexicon

        corpus = load_corpus()
        small = to_jsgf(corpus_lexicon(corpus), active_grammars([]), name="command")
        tmp = tempfile.TemporaryDirectory(prefix="knowbot-bench-")
        models = {"pocketsphinx": None}
        if not tools_missing():
            models["adapted"] = enrolled_model("en-us", Path(tmp.name) / "en-us", progress=False)
        with tmp:
            for key, grammar in (("corpus_grammar", small), ("command_grammar", big)):
                for mname, model in models.items():
                    t0 = time.perf_counter()
                    rec2 = Recognizer({"commands": grammar}, **({"model": model} if model else {}))
                    setup2 = time.perf_counter() - t0
                    cmds = [c["text"] for c in corpus if c["context"] == "command" and rec2.accepts(c["text"])]
                    cmds = cmds[::max(1, len(cmds) // args.big)][:args.big]
                    c2 = s2 = 0.0
                    right = 0
                    per2 = []
                    for t in cmds:
                        x = np.concatenate([pad, synthesize(t), pad])
                        for _ in range(args.repeats):
                            c0 = time.process_time()
                            r = rec2.recognize(x)
                            c = time.process_time() - c0
                            c2 += c
                            s2 += r.seconds
                            per2.append(c / r.seconds)
                        right += r.text == t
                    name = f"recognition_{key}" + ("" if model is None else "_adapted")
                    net = compile_jsgf(grammar)
                    doc[name] = {
                        "grammar": big_source if key == "command_grammar" else
                        "table-3.5's: the command rules with the corpus's names (knowbot.experiments.language.corpus_lexicon)",
                        "grammar_bytes": len(grammar), "network_states": net.n_states, "network_arcs": len(net.arcs),
                        "model": mname, "setup_seconds": round(setup2, 2),
                        "utterances": len(cmds), "repeats": args.repeats, "audio_seconds": round(s2, 2),
                        "cpu_seconds": round(c2, 3), "real_time_factor_cpu": round(c2 / s2, 4) if s2 else None,
                        "real_time_factor_cpu_p95": round(float(np.percentile(per2, 95)), 4) if per2 else None,
                        "exactly_right": right}
                    print(f"{key} ({mname}): {c2 / s2:.3f} x real time on {len(cmds)} corpus commands, "
                          f"{right} exactly right")
            # cmds: the command grammar's commands (its loop ran last)
            doc["recognition_command_grammar_networks"] = networks(big, cmds, pad, args.repeats)
            n = doc["recognition_command_grammar_networks"]
            print(f"command_grammar, pocketsphinx's network: {n['real_time_factor_cpu_pocketsphinx']:.3f} x real time "
                  f"against {n['real_time_factor_cpu_minimal']:.3f} on the minimal one ({n['x_slower']:.2f} x), "
                  f"the same text on {n['same_text']}")
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(doc, indent=2) + "\n")
    print(f"recognition: {cpu:.2f} s CPU for {seconds:.1f} s of audio = {cpu / seconds:.3f} x real time "
          f"(wall {wall / seconds:.3f}, p95 {doc['recognition']['real_time_factor_cpu_p95']:.3f}; with pocketsphinx's "
          f"phone loop {own_cpu / seconds:.3f}, the same outcome on {same} of {len(audio)}); "
          f"synthesis: {synth_audio / synth_wall:.0f} x faster than real time; -> {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
