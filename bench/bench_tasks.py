#!/usr/bin/env python3
"""Benchmark: the task library (issue 8's targets).

* mining: a synthetic forest of 100,000 trees (about 7 vertices each, 100 labels; TreeGen-like, see
  ``knowbot.tasks.forests``) at 1 % support, embedded and induced (ordered); target under 1.5 s on one
  core (Zaki's C++ miners take 0.3-0.8 s on such a forest: they are not installed here, so that figure
  is the issue's, not measured);
* generalising the 30-task library S_r (``TaskLibrary.fit``, one mining of the whole forest); target
  under 50 ms;
* an autocomplete step with a library of at least 1,000 GIGs (synthetic Baxter tasks made of shared
  fragments), while teaching new tasks made of the same fragments (proposals are declined, so
  teaching goes on); target under 1 ms.

Each figure is the best of --repeat runs (after a garbage collection); wall time and CPU time
(``time.process_time``) are both kept, since the machine is shared. Run it on one core (``make bench``
uses ``taskset -c 0``).
"""
from __future__ import annotations

import argparse
import gc
import json
import os
import platform
import random
import statistics
import sys
import time
from pathlib import Path
from typing import Any, Callable

from knowbot.progress import Progress
from knowbot.tasks import Autocompleter, Catalogue, TaskBuilder, TaskLibrary, load_task_set
from knowbot.tasks.forests import treegen_forest
from knowbot.tasks.trees import mine


def timed(fn: Callable[[], Any], repeat: int) -> tuple[float, float, Any]:
    """Best wall and best CPU seconds over ``repeat`` calls, and the last result."""
    walls, cpus, out = [], [], None
    for _ in range(repeat):
        out = None
        gc.collect()
        w, c = time.perf_counter(), time.process_time()
        out = fn()
        walls.append(time.perf_counter() - w)
        cpus.append(time.process_time() - c)
    return min(walls), min(cpus), out


def synthetic_tasks(count: int, seed: int) -> list:
    """Baxter tasks of 6-14 steps built from a pool of 60 shared fragments and random single steps."""
    cat = Catalogue.load()
    rng = random.Random(seed)
    actions = [p for p in cat.primitives.values() if p.kind == "action"]

    def call(prim):
        params = {}
        for n, t in prim.params:
            ty = cat.types[t]
            if ty.values is not None:
                params[n] = rng.choice(ty.values)
            elif ty.text:
                params[n] = rng.choice(["Hello", "Done", "Watch me", "Bye"])
            else:
                params[n] = rng.randint(int(ty.minimum), int(ty.maximum))
        return prim.name, params

    fragments = [[call(rng.choice(actions)) for _ in range(rng.randint(2, 6))] for _ in range(60)]
    tasks = []
    for k in range(count):
        b = TaskBuilder(f"synthetic_{k}", "baxter")
        while len(b.order) < rng.randint(6, 14):
            if rng.random() < 0.6:
                for name, params in rng.choice(fragments):
                    b.step(name, dict(params))
            else:
                b.step(*call(rng.choice(actions)))
        tasks.append(b.finish())
    return tasks


def bench_mining(repeat: int, trees: int) -> dict[str, Any]:
    forest = treegen_forest(trees, seed=0)
    out: dict[str, Any] = {"trees": forest.trees, "nodes": forest.nodes, "avg_nodes": forest.nodes / forest.trees,
                           "labels": 100, "support": max(1, round(0.01 * forest.trees)), "runs": {}}
    for induced in (False, True):
        wall, cpu, res = timed(lambda: mine(forest, out["support"], induced=induced), repeat)
        out["runs"]["induced" if induced else "embedded"] = {
            "seconds": wall, "cpu_seconds": cpu, "patterns": len(res.patterns),
            "largest": max(p.size for p in res.patterns)}
    return out


def bench_generalize(repeat: int) -> dict[str, Any]:
    cat = Catalogue.load()
    tasks = load_task_set("s_r", cat)
    TaskLibrary(cat).fit(tasks)  # warm up (imports)
    # fit, and build every GIG (they are built lazily; here all of them)
    wall, cpu, lib = timed(lambda: (lambda lib: (lib.gigs_, lib)[1])(TaskLibrary(cat).fit(tasks)), repeat)
    lib_inc = TaskLibrary(cat)
    w0, c0 = time.perf_counter(), time.process_time()
    for t in tasks:
        lib_inc.add(t)
    inc_wall, inc_cpu = time.perf_counter() - w0, time.process_time() - c0
    gigs = lib.gigs_  # built (they are built lazily)
    return {"tasks": len(tasks), "gigs": len(gigs), "fit_ms": wall * 1e3, "fit_cpu_ms": cpu * 1e3,
            "incremental_30_adds_ms": inc_wall * 1e3, "incremental_30_adds_cpu_ms": inc_cpu * 1e3}


def bench_autocomplete(min_gigs: int, sessions: int) -> dict[str, Any]:
    cat = Catalogue.load()
    lib = TaskLibrary(cat)
    pool = synthetic_tasks(2000 + sessions, seed=1)
    probe, pool = pool[-sessions:], pool[:-sessions]  # new tasks made of the same fragments
    used = 0
    for t in pool:
        lib.add(t)
        used += 1
        if len(lib) >= min_gigs:
            break
    w0 = time.perf_counter()
    lib.gigs_  # GIGs are built lazily; a library in use has them built
    build_ms = (time.perf_counter() - w0) * 1e3
    ac = Autocompleter(lib, tau=0.3, random_state=0)
    gc.collect()  # the garbage of the benchmarks before is not this one's to pay for
    w0 = time.perf_counter()
    ac._index()
    index_ms = (time.perf_counter() - w0) * 1e3
    steps, cpu, proposals = [], [], 0
    for t in probe:
        ac.reset()
        b = TaskBuilder(t.name, "baxter")
        for v in t.vertices:
            b.step(v.action, dict(v.params))
            c = time.thread_time()
            w = time.perf_counter()
            p = ac.observe(b)
            steps.append(time.perf_counter() - w)
            cpu.append(time.thread_time() - c)
            if p is not None:
                proposals += 1
                ac.reject(p)
    steps_us = sorted(s * 1e6 for s in steps)
    cpu_us = sorted(s * 1e6 for s in cpu)
    return {"library_tasks": used, "gigs": len(lib), "gig_build_ms": build_ms, "index_build_ms": index_ms,
            "steps": len(steps),
            "proposals": proposals, "step_median_us": statistics.median(steps_us),
            "step_p99_us": steps_us[int(0.99 * (len(steps_us) - 1))], "step_max_us": steps_us[-1],
            "step_cpu_max_us": cpu_us[-1]}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="bench/results/tasks.json")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--trees", type=int, default=100_000)
    ap.add_argument("--gigs", type=int, default=1000)
    ap.add_argument("--sessions", type=int, default=50)
    args = ap.parse_args(argv)
    prog = Progress("bench tasks", total=3, delay=0.0)
    mining = bench_mining(args.repeat, args.trees)
    prog.step("mining")
    gen = bench_generalize(max(5, args.repeat))
    prog.step("generalize")
    auto = bench_autocomplete(args.gigs, args.sessions)
    prog.step("autocomplete")
    emb = mining["runs"]["embedded"]
    doc = {"benchmark": "tasks", "python": platform.python_version(), "machine": platform.machine(),
           "cpus": os.cpu_count(), "affinity": sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
           else None, "mining": mining, "generalize": gen, "autocomplete": auto,
           "targets": {"mining_embedded_under_1.5s": emb["seconds"] < 1.5,
                       "mining_embedded_cpu_under_1.5s": emb["cpu_seconds"] < 1.5,
                       "generalize_under_50ms": gen["fit_ms"] < 50,
                       "autocomplete_step_under_1ms": auto["step_max_us"] < 1000,
                       "autocomplete_step_cpu_under_1ms": auto["step_cpu_max_us"] < 1000}}
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(doc, indent=2) + "\n")
    print(f"mining {mining['trees']:,} trees ({mining['avg_nodes']:.2f} nodes each), support {mining['support']}:")
    for k, r in mining["runs"].items():
        print(f"  {k:9s} {r['patterns']:6d} patterns  {r['seconds']:.3f} s  (cpu {r['cpu_seconds']:.3f} s)")
    print(f"generalize S_r ({gen['tasks']} tasks -> {gen['gigs']} GIGs): {gen['fit_ms']:.1f} ms "
          f"(cpu {gen['fit_cpu_ms']:.1f} ms); 30 incremental adds {gen['incremental_30_adds_ms']:.1f} ms")
    print(f"autocomplete with {auto['gigs']} GIGs ({auto['library_tasks']} tasks): step median "
          f"{auto['step_median_us']:.1f} us, p99 {auto['step_p99_us']:.1f} us, max {auto['step_max_us']:.1f} us "
          f"(cpu max {auto['step_cpu_max_us']:.1f} us) "
          f"over {auto['steps']} steps; building the GIGs {auto['gig_build_ms']:.1f} ms, the trie "
          f"{auto['index_build_ms']:.1f} ms")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
