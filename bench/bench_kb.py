"""Knowledge-base benchmark: grounding a description with two spatial relations and memorizing,
in worlds of 1,000 and 10,000 objects (issue #3's targets: grounding median < 1 ms at 1,000 and
< 10 ms at 10,000; memorize < 1 ms). Results as JSON (``--out``).

The worlds are random: objects of 20 office concepts at a constant density (one object per 3.6 m^2),
fronts at random; every call goes through the Python API and the Prolog engine thread, as an
application's would.
"""
from __future__ import annotations

import argparse
import math
import random
import statistics
import sys
import time
from pathlib import Path

from _results import finish

from knowbot.kb import KnowledgeBase
from knowbot.progress import Progress

CONCEPTS = ["Socket", "Cabinet", "FireExtinguisher", "RecycleBin", "Desk", "Chair", "Printer", "Plant",
            "Whiteboard", "CoffeeMachine", "Lamp", "Table", "Sofa", "Fridge", "Television", "Bookshelf",
            "Radiator", "Computer", "Monitor", "Door"]
QUERIES = ["the socket near the cabinet next to the fire extinguisher",
           "go to the recycle bin in front of the desk near the printer",
           "the chair on the left of the desk close to the whiteboard",
           "the plant next to the door near the lamp"]


def build(n: int, seed: int) -> KnowledgeBase:
    rng = random.Random(seed)
    side = math.sqrt(n * 3.6)
    kb = KnowledgeBase()
    for k in range(n):
        c = CONCEPTS[k % len(CONCEPTS)]
        kb.add_instance(f"{c.lower()}_{k}", c, x=rng.uniform(0, side), y=rng.uniform(0, side),
                        theta=rng.uniform(-math.pi, math.pi))
    return kb


def measure(kb: KnowledgeBase, n: int, repeats: int, seed: int) -> dict:
    rng = random.Random(seed + 1)
    side = math.sqrt(n * 3.6)
    for q in QUERIES:  # warm up
        kb.ground(q)
    times = []
    statuses: dict[str, int] = {}
    for r in range(repeats):
        q = QUERIES[r % len(QUERIES)]
        t = time.perf_counter()
        g = kb.ground(q)
        times.append(time.perf_counter() - t)
        statuses[g.status] = statuses.get(g.status, 0) + 1
    mem = []
    for r in range(repeats):
        x, y = rng.uniform(0, side), rng.uniform(0, side)
        t = time.perf_counter()
        res = kb.memorize("socket", x=x, y=y, theta=0.0, on_conflict="keep")
        mem.append(time.perf_counter() - t)
        kb.forget(res.label)
    return {"objects": n, "ground_median_ms": 1e3 * statistics.median(times),
            "ground_p90_ms": 1e3 * sorted(times)[int(0.9 * len(times))],
            "memorize_median_ms": 1e3 * statistics.median(mem), "repeats": repeats, "statuses": statuses}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="1000,10000")
    ap.add_argument("--repeats", type=int, default=200)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--out", help="JSON results file")
    a = ap.parse_args(argv)
    sizes = [int(s) for s in a.sizes.split(",")]
    prog = Progress("bench kb", total=len(sizes), delay=0.0)
    rows = []
    for n in sizes:
        t = time.perf_counter()
        kb = build(n, a.seed)
        load_s = time.perf_counter() - t
        row = measure(kb, n, a.repeats, a.seed)
        row["load_s"] = load_s
        kb.close()
        rows.append(row)
        prog.step(f"{n} objects")
        print(f"{n:6d} objects: ground median {row['ground_median_ms']:.3f} ms (p90 {row['ground_p90_ms']:.3f}), "
              f"memorize median {row['memorize_median_ms']:.3f} ms, load {load_s:.1f} s, {row['statuses']}")
    targets = {"ground_1000_ms": 1.0, "ground_10000_ms": 10.0, "memorize_ms": 1.0}
    met = {}
    for r in rows:
        if r["objects"] == 1000:
            met["ground_1000_ms"] = r["ground_median_ms"] < 1.0
        if r["objects"] == 10000:
            met["ground_10000_ms"] = r["ground_median_ms"] < 10.0
    met["memorize_ms"] = all(r["memorize_median_ms"] < 1.0 for r in rows)
    return finish("kb", {"queries": QUERIES, "results": rows, "targets": targets, "met": met}, a.out)


if __name__ == "__main__":
    sys.exit(main())
