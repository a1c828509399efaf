#!/usr/bin/env python3
"""Benchmark: Petri Net Plan execution, transitions per second with actions that finish at once.

Workloads: a loop of 4 actions; a fork/join loop of 2 branches; linear plans of 10, 100 and 1000
actions (run to the goal again and again); a plan of 3 sub-plans of 10 actions each. Engines, in the
same run:

* ``knowbot``: ``knowbot.pnp.Executor`` with unimplemented actions (they finish at once; the whole
  hierarchy runs in C++), through the public API (``reset()`` + ``run()`` per linear run).
* ``knowbot_python_actions``: the same plans with every action a registered Python ``Action`` that
  finishes at its first step (the Python stepping: one ``step()`` and the lifecycle calls per action).
* ``snakes``: SNAKES (PyPI) firing the same net along the same firing sequence (``modes()`` then
  ``fire()`` for each transition: SNAKES never has to search for an enabled transition, which favours it).
* ``py_trees``: py_trees (PyPI) ticking the equivalent behaviour tree (Sequence / Parallel of
  behaviours returning SUCCESS); its rate counts the PNP transitions the same work takes (2 per action,
  plus the fork, join and jump transitions of the plan).

A baseline that is not installed is skipped with a message. Run it on one core (``make bench`` uses
``taskset -c 0``). Each figure is the best of --repeat timings of at least --seconds each.
"""
from __future__ import annotations

import argparse
import io
import json
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any, Callable

from knowbot.pnp import Action, ActionRegistry, Executor, Plan, PlanLibrary, Status, compile_plan
from knowbot.progress import Progress


# ---- workloads --------------------------------------------------------------------------------------
def workloads() -> dict[str, dict[str, Any]]:
    def names(prefix: str, n: int) -> list[str]:
        return [f"{prefix}{i}" for i in range(n)]

    subs = [compile_plan("; ".join(names(f"s{k}a", 10)), f"sub{k}") for k in range(3)]
    return {
        "loop4": {"text": "LABEL_top; " + "; ".join(names("a", 4)) + "; GOTO LABEL_top", "loop": True,
                  "tree": ("seq", 4), "per_tick": 4 * 2 + 1},
        "forkjoin2": {"text": "LABEL_top; {a0} || {a1}; GOTO LABEL_top", "loop": True,
                      "tree": ("par", 2), "per_tick": 1 + 2 * 2 + 1 + 1},
        "linear10": {"text": "; ".join(names("a", 10)), "loop": False, "tree": ("seq", 10), "per_tick": 20},
        "linear100": {"text": "; ".join(names("a", 100)), "loop": False, "tree": ("seq", 100), "per_tick": 200},
        "linear1000": {"text": "; ".join(names("a", 1000)), "loop": False, "tree": ("seq", 1000),
                       "per_tick": 2000},
        "subplans3": {"text": "sub0; sub1; sub2", "loop": False, "tree": ("nested", 3, 10), "per_tick": 6 + 3 * 20,
                      "library": subs},
    }


def best(fn: Callable[[], tuple[int, float]], repeat: int) -> tuple[float, int]:
    """Best rate (transitions/s) over ``repeat`` timings of fn() -> (transitions, seconds)."""
    rates, n_last = [], 0
    for _ in range(repeat):
        n, dt = fn()
        rates.append(n / dt)
        n_last = n
    return max(rates), n_last


class Instant(Action):
    def step(self) -> Status:
        return Status.FINISHED


def knowbot_rate(w: dict[str, Any], seconds: float, repeat: int, python_actions: bool) -> tuple[float, int, bool]:
    plan = compile_plan(w["text"], "bench")
    lib = PlanLibrary(plans=w.get("library", []))
    reg = None
    if python_actions:
        reg = ActionRegistry()
        for name in {p.label[:-5] for pl in [plan] + w.get("library", []) for p in pl.places
                     if p.label.endswith(".exec")} - {"sub0", "sub1", "sub2"}:
            reg.register(name, lambda call: Instant())
    ex = Executor(plan, library=lib, registry=reg)
    fast = ex.fast

    def once() -> tuple[int, float]:
        fired = 0
        t0 = time.perf_counter()
        if w["loop"]:
            steps = 50000 if fast else 5000
            while True:
                ex.reset()
                fired += ex.run(steps, stop_when_idle=False).fired
                if time.perf_counter() - t0 > seconds:
                    break
        else:
            while True:
                ex.reset()
                r = ex.run(10 ** 7)
                assert r.status == "goal", r.status
                fired += r.fired
                if time.perf_counter() - t0 > seconds:
                    break
        return fired, time.perf_counter() - t0

    rate, _ = best(once, repeat)
    return rate, 0, fast


def firing_sequence(w: dict[str, Any], cycles: int) -> tuple[Plan, list[str]]:
    """The plan flattened (sub-plans inlined, for SNAKES) and the ids of the transitions our executor
    fires, in order, for ``cycles`` loops or one run."""
    plan = compile_plan(w["text"], "bench")
    lib = PlanLibrary(plans=w.get("library", []))
    buf = io.StringIO()
    ex = Executor(plan, library=lib, trace=buf)
    ex.run(cycles * w["per_tick"] + 1 if w["loop"] else 10 ** 7, stop_when_idle=False)
    seq = []
    for line in buf.getvalue().splitlines():
        e = json.loads(line)
        if e["event"] == "fire":
            seq.append(f"{e['plan']}:{e['id']}")
    return plan, seq


def snakes_rate(w: dict[str, Any], seconds: float, repeat: int) -> float | None:
    try:
        import snakes.nets as sn  # type: ignore[import-not-found]
    except ImportError:
        return None
    cycles = 200
    plan, seq = firing_sequence(w, cycles)
    net = sn.PetriNet("bench")
    plans = [plan] + list(w.get("library", []))
    for pl in plans:
        for p in pl.places:
            net.add_place(sn.Place(f"{pl.name}:{p.id}", [sn.dot] * p.marking if pl is plan else []))
        for t in pl.transitions:
            net.add_transition(sn.Transition(f"{pl.name}:{t.id}"))
        for a in pl.arcs:
            src, dst = f"{pl.name}:{a.source}", f"{pl.name}:{a.target}"
            if net.has_place(src):
                net.add_input(src, dst, sn.Value(sn.dot))
            else:
                net.add_output(dst, src, sn.Value(sn.dot))
    # Sub-plans inlined: the parent's start marks the sub-plan's init, its goal feeds the parent's end.
    for k, sub in enumerate(w.get("library", [])):
        start = next(t for t in plan.transitions if t.label == f"{sub.name}.start")
        end = next(t for t in plan.transitions if t.label == f"{sub.name}.end")
        init = next(p for p in sub.places if p.label == "init")
        goal = next(p for p in sub.places if p.label == "goal")
        net.add_output(f"{sub.name}:{init.id}", f"bench:{start.id}", sn.Value(sn.dot))
        net.add_input(f"{sub.name}:{goal.id}", f"bench:{end.id}", sn.Value(sn.dot))
    initial = net.get_marking()
    trans = [net.transition(name) for name in seq]

    def once() -> tuple[int, float]:
        fired = 0
        t0 = time.perf_counter()
        while True:
            net.set_marking(initial)
            for t in trans:
                modes = t.modes()
                t.fire(modes[0])
            fired += len(trans)
            if time.perf_counter() - t0 > seconds:
                break
        return fired, time.perf_counter() - t0

    return best(once, repeat)[0]


def py_trees_rate(w: dict[str, Any], seconds: float, repeat: int) -> float | None:
    try:
        import py_trees  # type: ignore[import-not-found]
        from py_trees.common import Status as S  # type: ignore[import-not-found]
    except ImportError:
        return None

    class Ok(py_trees.behaviour.Behaviour):
        def update(self) -> Any:
            return S.SUCCESS

    kind = w["tree"]
    if kind[0] == "seq":
        root = py_trees.composites.Sequence("root", memory=True, children=[Ok(f"a{i}") for i in range(kind[1])])
    elif kind[0] == "par":
        root = py_trees.composites.Parallel("root", policy=py_trees.common.ParallelPolicy.SuccessOnAll(),
                                            children=[Ok(f"a{i}") for i in range(kind[1])])
    else:
        root = py_trees.composites.Sequence("root", memory=True, children=[
            py_trees.composites.Sequence(f"s{k}", memory=True, children=[Ok(f"s{k}a{i}") for i in range(kind[2])])
            for k in range(kind[1])])
    py_trees.trees.BehaviourTree(root)
    per_tick = w["per_tick"]

    def once() -> tuple[int, float]:
        ticks = 0
        t0 = time.perf_counter()
        while True:
            for _ in range(50):
                root.tick_once()
            ticks += 50
            if time.perf_counter() - t0 > seconds:
                break
        assert root.status == S.SUCCESS
        return ticks * per_tick, time.perf_counter() - t0

    return best(once, repeat)[0]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--seconds", type=float, default=0.5, help="minimum length of one timing (default 0.5)")
    ap.add_argument("--out", default="bench/results/pnp.json")
    args = ap.parse_args()
    ws = workloads()
    prog = Progress("bench pnp", total=len(ws), delay=0.0)
    rows = []
    notes = []
    for name, w in ws.items():
        ours, _, fast = knowbot_rate(w, args.seconds, args.repeat, python_actions=False)
        ours_py, _, _ = knowbot_rate(w, args.seconds, args.repeat, python_actions=True)
        sn = snakes_rate(w, args.seconds, args.repeat)
        pt = py_trees_rate(w, args.seconds, args.repeat)
        row = {"workload": name, "knowbot": ours, "knowbot_in_cpp": fast, "knowbot_python_actions": ours_py,
               "snakes": sn, "py_trees": pt, "ns_per_transition": 1e9 / ours,
               "ns_per_transition_python_actions": 1e9 / ours_py,
               "vs_snakes": ours / sn if sn else None, "vs_py_trees": ours / pt if pt else None,
               "python_actions_vs_snakes": ours_py / sn if sn else None,
               "python_actions_vs_py_trees": ours_py / pt if pt else None}
        rows.append(row)
        prog.step(name)
    for base in ("snakes", "py_trees"):
        if all(r[base] is None for r in rows):
            notes.append(f"{base} is not installed: its baseline was skipped (pip install {base.replace('_', '-')})")
            print(f"skipping the {base} baseline: not installed (make bench installs it)", file=sys.stderr)
    by = {r["workload"]: r for r in rows}
    flat = by["linear1000"]["ns_per_transition"] / by["linear10"]["ns_per_transition"]
    flat_py = by["linear1000"]["ns_per_transition_python_actions"] / by["linear10"]["ns_per_transition_python_actions"]
    targets = {
        "10x_snakes_every_workload": all(r["vs_snakes"] is not None and r["vs_snakes"] >= 10 for r in rows),
        "10x_py_trees_every_workload": all(r["vs_py_trees"] is not None and r["vs_py_trees"] >= 10 for r in rows),
        "linear1000_per_transition_within_2x_of_linear10": flat <= 2.0,
        "python_actions_10x_snakes_every_workload": all(
            r["python_actions_vs_snakes"] is not None and r["python_actions_vs_snakes"] >= 10 for r in rows),
        "python_actions_10x_py_trees_every_workload": all(
            r["python_actions_vs_py_trees"] is not None and r["python_actions_vs_py_trees"] >= 10 for r in rows),
        "python_actions_linear1000_within_2x_of_linear10": flat_py <= 2.0,
    }
    doc = {
        "benchmark": "pnp",
        "parameters": {"repeat": args.repeat, "seconds": args.seconds},
        "machine": {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
                    "python": sys.version.split()[0], "cpu_affinity": sorted(os.sched_getaffinity(0))
                    if hasattr(os, "sched_getaffinity") else None},
        "versions": _versions(),
        "rows": rows,
        "linear1000_over_linear10_per_transition": flat,
        "linear1000_over_linear10_per_transition_python_actions": flat_py,
        "targets": targets,
        "notes": notes,
    }
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(doc, indent=2))

    def f(v: float | None) -> str:
        return "-" if v is None else f"{v:,.0f}"

    print(f"{'workload':12s} {'knowbot':>12s} {'py actions':>12s} {'SNAKES':>10s} {'py_trees':>10s} "
          f"{'x SNAKES':>9s} {'x py_trees':>10s} {'ns/tr':>7s}")
    for r in rows:
        print(f"{r['workload']:12s} {f(r['knowbot']):>12s} {f(r['knowbot_python_actions']):>12s} {f(r['snakes']):>10s} "
              f"{f(r['py_trees']):>10s} {'-' if r['vs_snakes'] is None else format(r['vs_snakes'], '.0f'):>9s} "
              f"{'-' if r['vs_py_trees'] is None else format(r['vs_py_trees'], '.1f'):>10s} "
              f"{r['ns_per_transition']:7.1f}")
    print(f"per transition, linear1000 / linear10: {flat:.2f} (python actions {flat_py:.2f})")
    for k, v in targets.items():
        print(f"target {k}: {'met' if v else 'MISSED'}")
    print(f"wrote {out}")
    return 0


def _versions() -> dict[str, str | None]:
    out: dict[str, str | None] = {}
    for mod in ("snakes", "py_trees"):
        try:
            from importlib.metadata import version

            out[mod] = version("SNAKES" if mod == "snakes" else "py_trees")
        except Exception:
            out[mod] = None
    return out


if __name__ == "__main__":
    sys.exit(main())
