"""Instructions pocketsphinx executes to recognise two command-grammar utterances, counted by valgrind's
callgrind, for one or more builds of it: exact counts, where timings on a shared machine vary by 15-30 %.

    .venv/bin/python bench/bench_pocketsphinx_instructions.py [--build NAME=DIR ...]
                                                             [--jobs 2] [--out bench/results/pocketsphinx_instructions.json]

``--build NAME=DIR``: a ``pip install --target DIR`` of a pocketsphinx build, or ``NAME=installed`` for
the one in this environment (the default: ``installed=installed``). Only the instructions inside
``ps_process_raw`` and ``ps_end_utt`` are counted (``--collect-atstart=no --toggle-collect=...``): the
recognition, not Python, the grammar's compilation or the synthesis. Each build recognises the same two
utterances (en-us, clean); their text, confidence and scores are recorded, and the script exits 1 when
they differ between builds. About 10 minutes a build (callgrind runs some 50 x slower); not in ``make
bench``. Needs valgrind (Debian's ``valgrind``).
"""
from __future__ import annotations

import argparse
import concurrent.futures
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def worker() -> int:
    """Recognises the two utterances and prints their outcomes as one JSON line."""
    import importlib.metadata

    import numpy as np

    sys.path.insert(0, str(ROOT))
    from knowbot.experiments.language import load_corpus
    from knowbot.experiments.speech import PAD_SECONDS, command_grammar
    from knowbot.language.speech import Recognizer, synthesize

    grammar, _ = command_grammar("commands")
    rec = Recognizer({"g": grammar})
    texts = [c["text"] for c in load_corpus() if c["context"] == "command" and rec.accepts(c["text"])][::40][:2]
    pad = np.zeros(int(PAD_SECONDS * 16000), np.int16)
    out = []
    for t in texts:
        r = rec.recognize(np.concatenate([pad, synthesize(t, voice="en-us"), pad]))
        out.append({"said": t, "heard": r.text, "confidence": r.confidence, "scores": r.scores})
    print(json.dumps({"pocketsphinx": importlib.metadata.version("pocketsphinx"), "utterances": out}))
    return 0


def count(name: str, where: str, tmp: Path) -> dict:
    env = dict(os.environ)
    if where != "installed":
        if not Path(where).is_dir():
            raise SystemExit(f"bench_pocketsphinx_instructions: --build {name}={where}: no such directory")
        env["PYTHONPATH"] = where + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    out = tmp / f"callgrind.{name}.out"
    p = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", "--collect-atstart=no",
                        "--toggle-collect=ps_process_raw", "--toggle-collect=ps_end_utt",
                        sys.executable, __file__, "--worker"], env=env, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"bench_pocketsphinx_instructions: {name} failed:\n{p.stderr[-2000:]}")
    doc = json.loads(p.stdout.strip().splitlines()[-1])
    a = subprocess.run(["callgrind_annotate", str(out)], capture_output=True, text=True, check=True).stdout
    total = re.search(r"^([\d,]+) \(100\.0%\)\s+PROGRAM TOTALS", a, re.M)
    if total is None:
        raise SystemExit(f"bench_pocketsphinx_instructions: {name}: no PROGRAM TOTALS in callgrind_annotate's output")
    rows = re.findall(r"^\s*([\d,]+) \(\s*([\d.]+)%\)\s+\S*?:(\w+) ", a, re.M)
    doc["instructions"] = int(total.group(1).replace(",", ""))
    doc["top"] = {f: float(pct) for _, pct, f in rows[:8]}
    return doc


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", action="append", metavar="NAME=DIR",
                    help="a pip install --target of a pocketsphinx build, or NAME=installed (repeatable)")
    ap.add_argument("--out", default="bench/results/pocketsphinx_instructions.json")
    ap.add_argument("--jobs", type=int, default=1, help="builds counted at once (default 1)")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        return worker()
    if shutil.which("valgrind") is None or shutil.which("callgrind_annotate") is None:
        print("bench_pocketsphinx_instructions: skipped: valgrind is not installed (apt-get install valgrind)",
              file=sys.stderr)
        return 0
    builds = []
    for b in args.build or ["installed=installed"]:
        name, sep, where = b.partition("=")
        if not sep or not name or not where:
            ap.error(f"--build takes NAME=DIR, not {b!r}")
        builds.append((name, where))
    if len({name for name, _ in builds}) != len(builds):
        ap.error("--build: each NAME once")
    results = {}
    with tempfile.TemporaryDirectory(prefix="knowbot-callgrind-") as tmp, \
            concurrent.futures.ThreadPoolExecutor(max(1, args.jobs)) as pool:
        print(f"counting {len(builds)} build(s), about 10 minutes each", file=sys.stderr, flush=True)
        jobs = {name: pool.submit(count, name, where, Path(tmp)) for name, where in builds}
        for name, job in jobs.items():
            results[name] = job.result()
            print(f"{name} ({results[name]['pocketsphinx']}): {results[name]['instructions']:,} instructions",
                  flush=True)
    ref = next(iter(results.values()))["utterances"]
    same = all(r["utterances"] == ref for r in results.values())
    print(f"outcomes {'equal' if same else 'DIFFERENT'} across the builds")
    doc = {"benchmark": "pocketsphinx: instructions to recognise two command-grammar utterances (callgrind)",
           "same_outcomes": same, "builds": results}
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(doc, indent=2) + "\n")
    print(f"-> {args.out}")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
