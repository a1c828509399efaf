"""Language benchmark: parsing speed over the command corpus and the HuRIC development set (issue #5's
target: under 1 ms an utterance). Results as JSON (``--out``)."""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

from knowbot.experiments import data_dir
from knowbot.experiments.language import load_corpus, read_huric_frames
from knowbot.language.grammar import active_grammars
from knowbot.language.parse import default_parser


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    p = default_parser()
    sets = {"corpus": [(c["text"], active_grammars([c["context"]] if c["context"] != "command" else []))
                       for c in load_corpus()]}
    try:
        files = sorted((data_dir() / "nlu" / "huric-dev" / "en").glob("*/*.hrc"))
        sets["huric-dev"] = [(read_huric_frames(f)[0], ["command"]) for f in files]
    except Exception as e:  # noqa: BLE001 - the shared data is optional here
        print(f"skipping HuRIC: {e}", file=sys.stderr)
    results = {}
    for name, items in sets.items():
        for u, g in items:  # warm up
            p.parse(u, g)
        per = []
        for _ in range(a.repeats):
            t = time.perf_counter()
            for u, g in items:
                p.parse(u, g)
            per.append((time.perf_counter() - t) / len(items))
        results[name] = {"utterances": len(items), "ms_per_utterance_median": 1e3 * statistics.median(per),
                         "ms_per_utterance_min": 1e3 * min(per)}
        print(f"{name:10s} {len(items):4d} utterances: {results[name]['ms_per_utterance_median']:.3f} ms each (median of {a.repeats})")
    doc = {"benchmark": "language-parse", "results": results, "target_ms": 1.0,
           "met": all(r["ms_per_utterance_median"] < 1.0 for r in results.values())}
    if a.out:
        Path(a.out).write_text(json.dumps(doc, indent=2))
    print("target met:", doc["met"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
