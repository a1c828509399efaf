"""pocketsphinx patched against the PyPI wheel: the same outcomes, and how much faster.

    .venv/bin/python bench/bench_pocketsphinx_patch.py [--out bench/results/pocketsphinx_patch.json]
                                                        [--rounds 3] [--plain DIR]

The installed pocketsphinx (``make`` installs the build of third_party/pocketsphinx) is compared with
the PyPI wheel of the same version, which this script downloads and installs in a temporary directory
(``--plain DIR``: a ``pip install --target`` of it made before). Both recognise the same utterances in
separate processes, taken alternately ``--rounds`` times: the sample grammar's in- and out-of-grammar
test sentences and corpus commands on the command grammar, said by both voices, clean and with 10 dB
of white noise. With ptm-avx2.patch (build knowbot.4 on) on an AVX2 processor, the installed build also
runs with ``POCKETSPHINX_PTM_SCALAR`` (``scalar``: the search's patches without the AVX2 evaluation), so
each patch's share is measured in the same rounds. The outcomes must be equal (text, rejection, confidence, every score behind the margin,
the words and their times); the exit status is 1 when they are not. Run it on one core (``make bench``
pins it with taskset): the speeds are CPU time per second of audio, and their ratio is taken within
each round.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def worker() -> int:
    """Recognises the utterances and prints one JSON document: outcomes and CPU time per grammar."""
    import importlib.metadata

    import numpy as np

    sys.path.insert(0, str(ROOT))
    from knowbot.experiments.language import load_corpus
    from knowbot.experiments.speech import PAD_SECONDS, add_noise, command_grammar, load_sentences
    from knowbot.language.speech import Recognizer, synthesize

    sentences = load_sentences()
    pad = np.zeros(int(PAD_SECONDS * 16000), np.int16)
    out: dict = {"pocketsphinx": importlib.metadata.version("pocketsphinx"), "grammars": {}}
    for key in ("sample", "commands"):
        grammar, _ = command_grammar(key)
        rec = Recognizer({"g": grammar})
        if key == "sample":
            texts = [s for s in sentences["test"]["in_grammar"] if rec.accepts(s)][:20]
            texts += [s for cat in sentences["test"]["out_of_grammar"].values() for s in cat][:20]
        else:
            texts = [c["text"] for c in load_corpus() if c["context"] == "command" and rec.accepts(c["text"])]
            texts = texts[::max(1, len(texts) // 12)][:12]
        audio = []
        for i, t in enumerate(texts):
            x = np.concatenate([pad, synthesize(t, voice=("en-gb", "en-us")[i % 2]), pad])
            audio += [x, add_noise(x, 10, seed=i)]
        outcomes = []
        cpu = seconds = 0.0
        for x in audio:
            c0 = time.process_time()
            r = rec.recognize(x)
            cpu += time.process_time() - c0
            seconds += r.seconds
            outcomes.append({"text": r.text, "rejected": r.rejected, "confidence": r.confidence,
                             "scores": r.scores, "words": [[w.text, w.start, w.end, w.score] for w in r.words]})
        out["grammars"][key] = {"utterances": len(audio), "audio_seconds": seconds, "cpu_seconds": cpu,
                                "outcomes": outcomes}
    print(json.dumps(out))
    return 0


def plain_wheel(version: str, where: Path) -> Path:
    """The PyPI wheel of pocketsphinx ``version`` installed (``pip install --target``) under ``where``."""
    target = where / "plain"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--only-binary", ":all:",
                    "--target", str(target), f"pocketsphinx=={version}"], check=True)
    return target


def run(plain: Path | None, scalar: bool = False) -> dict:
    """One worker's outcomes: on the wheel in ``plain``, or on the installed build (``scalar``: with
    ``POCKETSPHINX_PTM_SCALAR``, so that ptm-avx2.patch's evaluation is off and only the search's patches act)."""
    env = {k: v for k, v in os.environ.items() if k != "POCKETSPHINX_PTM_SCALAR"}
    if scalar:
        env["POCKETSPHINX_PTM_SCALAR"] = "1"
    if plain is not None:
        env["PYTHONPATH"] = str(plain) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    p = subprocess.run([sys.executable, __file__, "--worker"], env=env, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"bench_pocketsphinx_patch: the worker failed ({'plain' if plain else 'installed'}"
                         f"{', scalar' if scalar else ''}):\n"
                         + p.stderr[-2000:])
    return json.loads(p.stdout.strip().splitlines()[-1])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="bench/results/pocketsphinx_patch.json")
    ap.add_argument("--rounds", type=int, default=3, help="alternate runs of each build (default 3)")
    ap.add_argument("--plain", type=Path, help="a pip install --target of the PyPI wheel (default: download it)")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        return worker()
    import importlib.metadata

    from knowbot.language.speech import espeak_available

    if not espeak_available():
        print("bench_pocketsphinx_patch: skipped: espeak-ng is not installed", file=sys.stderr)
        return 0
    installed = importlib.metadata.version("pocketsphinx")
    if "+knowbot" not in installed:
        print(f"bench_pocketsphinx_patch: skipped: the installed pocketsphinx ({installed}) is not the patched "
              "build (make venv installs it: third_party/pocketsphinx/build.sh)", file=sys.stderr)
        return 0
    version = installed.split("+")[0]
    with tempfile.TemporaryDirectory(prefix="knowbot-pocketsphinx-") as tmp:
        plain = args.plain
        if plain is None:
            try:
                plain = plain_wheel(version, Path(tmp))
            except subprocess.CalledProcessError:
                print(f"bench_pocketsphinx_patch: skipped: could not install the PyPI wheel of pocketsphinx "
                      f"{version}", file=sys.stderr)
                return 0
        # the build with ptm-avx2.patch (knowbot.4 on) on an AVX2 processor also runs with the patch's
        # evaluation off: the search's patches alone
        avx2 = int(installed.split("+knowbot.")[1]) >= 4 and "avx2" in Path("/proc/cpuinfo").read_text()
        variants = [("plain", plain, False)] + ([("scalar", None, True)] if avx2 else []) + [("patched", None, False)]
        runs: dict[str, list[dict]] = {name: [] for name, _, _ in variants}
        for k in range(args.rounds):
            for name, path, scalar in variants:
                runs[name].append(run(path, scalar))
                print(f"round {k + 1}/{args.rounds}: {name} ({runs[name][-1]['pocketsphinx']}) done", file=sys.stderr)
    doc: dict = {"benchmark": "pocketsphinx: knowbot's patched build against the PyPI wheel (and, where "
                              "ptm-avx2.patch applies, against itself with its AVX2 evaluation off: scalar)",
                 "machine": {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
                             "cpus": os.cpu_count(),
                             "affinity": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
                             "python": platform.python_version()},
                 "plain": runs["plain"][0]["pocketsphinx"], "patched": runs["patched"][0]["pocketsphinx"],
                 "rounds": args.rounds, "grammars": {}}
    same_all = True
    for key in runs["plain"][0]["grammars"]:
        ref = runs["plain"][0]["grammars"][key]["outcomes"]
        same = all(r["grammars"][key]["outcomes"] == ref for rs in runs.values() for r in rs)
        same_all &= same
        rtf = {name: [r["grammars"][key]["cpu_seconds"] / r["grammars"][key]["audio_seconds"] for r in rs]
               for name, rs in runs.items()}
        ratio = [a / b for a, b in zip(rtf["plain"], rtf["patched"])]
        doc["grammars"][key] = {
            "utterances": runs["plain"][0]["grammars"][key]["utterances"],
            "audio_seconds": round(runs["plain"][0]["grammars"][key]["audio_seconds"], 2),
            "same_outcomes": same,
            **{f"real_time_factor_cpu_{name}": [round(v, 4) for v in rtf[name]] for name in runs},
            "x_faster_median": round(statistics.median(ratio), 3)}
        line = (f"{key} grammar: plain {statistics.median(rtf['plain']):.3f}, patched "
                f"{statistics.median(rtf['patched']):.3f} x real time (median of {args.rounds}; "
                f"{statistics.median(ratio):.2f} x faster)")
        if "scalar" in rtf:
            search = statistics.median(a / b for a, b in zip(rtf["plain"], rtf["scalar"]))
            simd = statistics.median(a / b for a, b in zip(rtf["scalar"], rtf["patched"]))
            doc["grammars"][key]["x_faster_median_search_patches"] = round(search, 3)
            doc["grammars"][key]["x_faster_median_avx2"] = round(simd, 3)
            line += (f"; the search's patches alone {statistics.median(rtf['scalar']):.3f} ({search:.2f} x), "
                     f"AVX2 on them {simd:.2f} x")
        print(line + f", outcomes {'equal' if same else 'DIFFERENT'} on {doc['grammars'][key]['utterances']} "
              "utterances")
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(doc, indent=2) + "\n")
    print(f"-> {args.out}")
    return 0 if same_all else 1


if __name__ == "__main__":
    raise SystemExit(main())
