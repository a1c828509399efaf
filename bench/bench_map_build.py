#!/usr/bin/env python3
"""Benchmark: the whole Semantic Grid Map build, per stage, on the thesis maps (Table 3.1's ten).

Writes one JSON document (parameters, machine, every figure) to --out and prints a table. Run it on one
core (``make bench`` uses ``taskset -c 0``); the figures are medians over --repeat runs.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

from knowbot.experiments import data_dir
from knowbot.experiments.maps import TABLE_3_1
from knowbot.maps import MapParams, MetricMap, build_semantic_map
from knowbot.maps.semantic import STAGES
from knowbot.progress import Progress


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--data", help="shared data folder (default ../shared/data)")
    ap.add_argument("--out", default="bench/results/map_build.json")
    args = ap.parse_args()
    try:
        thesis = data_dir(args.data) / "maps" / "thesis"
    except Exception as e:  # no data: say so, exit 0 so that `make bench` reports rather than fails
        print(f"skipping: {e}", file=sys.stderr)
        return 0
    results = []
    prog = Progress("bench map build", total=len(TABLE_3_1), delay=0.0)
    for name, (fname, _px, _cells) in TABLE_3_1.items():
        m = MetricMap.load(thesis / fname)
        runs = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            sgm = build_semantic_map(m, automatic=True)
            wall = time.perf_counter() - t0
            runs.append({**{s: sgm.seconds[s] for s in STAGES}, "core": sum(sgm.seconds[s] for s in STAGES),
                         "python_total": wall})
        med = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
        results.append({"map": name, "file": fname, "pixels": m.width * m.height, "cells": len(sgm.cells),
                        "areas": len(sgm.areas), "median_seconds": med,
                        "min_core_seconds": min(r["core"] for r in runs)})
        prog.step(name)
    doc = {"benchmark": "map_build", "repeat": args.repeat, "params": MapParams().__dict__,
           "machine": {"python": platform.python_version(), "platform": platform.platform(),
                       "cpus_allowed": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
                       "cpu_count": os.cpu_count()},
           "maps": results,
           "max_median_core_seconds": max(r["median_seconds"]["core"] for r in results),
           "max_median_python_seconds": max(r["median_seconds"]["python_total"] for r in results)}
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(doc, indent=2))
    print(f"{'map':18s} {'pixels':>9s} {'cells':>6s} " + " ".join(f"{s:>8s}" for s in STAGES) + f" {'core':>7s} {'python':>7s}")
    for r in results:
        s = r["median_seconds"]
        print(f"{r['map']:18s} {r['pixels']:9d} {r['cells']:6d} " + " ".join(f"{s[k]:8.4f}" for k in STAGES)
              + f" {s['core']:7.3f} {s['python_total']:7.3f}")
    print(f"written {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
