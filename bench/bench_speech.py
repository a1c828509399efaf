"""Speech benchmark: recognition real-time factor (both passes: the JSGF grammar and the phone loop used
for rejection) and espeak-ng synthesis speed. Writes bench/results/speech.json.

    .venv/bin/python bench/bench_speech.py [--out bench/results/speech.json] [--repeats 3]

Run it on one core (``make bench`` pins it with taskset). The grammar is the sample grammar of the
rejection experiment; when the language package's command grammar is there, a few corpus commands are
also timed on it (``recognition_command_grammar``).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from knowbot.experiments.speech import PAD_SECONDS, command_grammar, load_sentences  # noqa: E402
from knowbot.language.speech import Recognizer, espeak_available, synthesize  # noqa: E402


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

    # recognition speed (CPU time of this process: pocketsphinx runs in it, single-threaded)
    cpu = wall = seconds = 0.0
    per = []
    for x in audio:
        for _ in range(args.repeats):
            w0, c0 = time.perf_counter(), time.process_time()
            r = rec.recognize(x)
            c = time.process_time() - c0
            wall += time.perf_counter() - w0
            cpu += c
            seconds += r.seconds
            per.append(c / r.seconds)
    doc = {
        "benchmark": "speech",
        "machine": {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
                    "cpus": os.cpu_count(), "affinity": sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
                    "python": platform.python_version()},
        "parameters": {"grammar": source, "grammar_bytes": len(jsgf), "utterances": len(audio),
                       "repeats": args.repeats, "padding_seconds": PAD_SECONDS, "voice": "en-us"},
        "recognizer_setup_seconds": round(setup, 3),
        "recognition": {"audio_seconds": round(seconds, 2), "cpu_seconds": round(cpu, 3), "wall_seconds": round(wall, 3),
                        "real_time_factor_cpu": round(cpu / seconds, 4), "real_time_factor_wall": round(wall / seconds, 4),
                        "real_time_factor_cpu_p95": round(float(np.percentile(per, 95)), 4),
                        "target": "< 0.1 x real time on one core"},
        "synthesis": {"audio_seconds": round(synth_audio, 2), "wall_seconds": round(synth_wall, 3),
                      "real_time_factor_wall": round(synth_wall / synth_audio, 4),
                      "x_faster_than_real_time": round(synth_audio / synth_wall, 1),
                      "note": "espeak-ng runs as a subprocess: wall time includes starting it"},
    }
    big, big_source = command_grammar("commands")
    if big_source != source:  # the language package's command grammar: a much larger network
        t0 = time.perf_counter()
        rec2 = Recognizer({"commands": big})
        setup2 = time.perf_counter() - t0
        from knowbot.experiments.language import load_corpus

        cmds = [c["text"] for c in load_corpus() if c["context"] == "command" and rec2.accepts(c["text"])]
        cmds = cmds[::max(1, len(cmds) // args.big)][:args.big]
        c2 = s2 = 0.0
        right = 0
        for t in cmds:
            x = np.concatenate([pad, synthesize(t), pad])
            c0 = time.process_time()
            r = rec2.recognize(x)
            c2 += time.process_time() - c0
            s2 += r.seconds
            right += r.text == t
        doc["recognition_command_grammar"] = {
            "grammar": big_source, "grammar_bytes": len(big), "setup_seconds": round(setup2, 2),
            "utterances": len(cmds), "audio_seconds": round(s2, 2), "cpu_seconds": round(c2, 3),
            "real_time_factor_cpu": round(c2 / s2, 4) if s2 else None, "exactly_right": right}
        print(f"command grammar: {c2 / s2:.3f} x real time on {len(cmds)} corpus commands, {right} exactly right")
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(doc, indent=2) + "\n")
    print(f"recognition: {cpu:.2f} s CPU for {seconds:.1f} s of audio = {cpu / seconds:.3f} x real time "
          f"(wall {wall / seconds:.3f}, p95 {doc['recognition']['real_time_factor_cpu_p95']:.3f}); "
          f"synthesis: {synth_audio / synth_wall:.0f} x faster than real time; -> {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
