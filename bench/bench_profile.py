"""User-profile benchmark: choosing a goal pose from a preference model (issue #9's target: under 10 ms on
a 20 m x 20 m floor at 5 cm), and grounding a blocks-world command with sensing descriptors.

Each goal pose is computed from scratch (eq. 5.3 on the grid, then one sample): nothing is cached
between calls. Models: the near default; near with 20 feedback; a transferred model (the office_a ->
office_b transfer of the experiments, re-projected here) with 10 feedback; far (its default covers the
whole floor) with 20 feedback. Results as JSON (``--out``).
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

import numpy as np

from knowbot.profile import PreferenceModel, Target, empty_grid, office_row, transfer
from knowbot.profile.grid import OCCUPIED
from knowbot.progress import Progress


def floor(seed: int):
    """20 m x 20 m at 5 cm, walls around it, 60 pieces of furniture at random."""
    g = empty_grid(20.0, 20.0, 0.05)
    rng = random.Random(seed)
    for _ in range(60):
        w, d = rng.uniform(0.4, 1.6), rng.uniform(0.4, 0.9)
        x, y = rng.uniform(1, 19), rng.uniform(1, 19)
        if math.hypot(x - 10, y - 10) < 1.5:
            continue
        r0, r1, c0, c1 = g.window(x - w / 2, y - d / 2, x + w / 2, y + d / 2)
        g.states[r0:r1, c0:c1] = OCCUPIED
    return g


def models(seed: int) -> dict[str, PreferenceModel]:
    rng = np.random.default_rng(seed)
    t = Target("person", 10.0, 10.0, 0.0)
    out = {"near, no feedback": PreferenceModel("near", t)}
    m = PreferenceModel("near", t)
    for k in range(20):
        a, r = rng.uniform(-math.pi, math.pi), rng.uniform(0.5, 2.0)
        m.add_feedback(10 + r * math.cos(a), 10 + r * math.sin(a), good=k % 2 == 0)
    out["near, 20 feedback"] = m
    # a transferred prior: learned in office_a of the experiments' rooms, moved onto this floor
    row = office_row()
    src = PreferenceModel("near", row.person("office_a"), area="office_a")
    p = row.person("office_a")
    for k in range(6):
        src.add_feedback(p.x - 0.9 + 0.05 * k, p.y + 0.3, good=True)
    dx, dy = 10.0 - p.x, 10.0 - p.y
    room = row.rooms["office_a"]
    moved = type(room)("here", room.concept, [type(o)(o.label.replace("_a", "_h"), o.concept, o.x + dx, o.y + dy, o.theta,
                                                       o.width, o.depth) for o in room.objects])
    tm, rels, _, _ = transfer(src, room, moved, t, row.grid, row.grid, random_state=seed)
    for k in range(10):
        a = rng.uniform(-math.pi, math.pi)
        tm.add_feedback(10 + math.cos(a), 10 + math.sin(a), good=k % 3 == 0)
    out[f"transferred ({len(rels)} relations), 10 feedback"] = tm
    m = PreferenceModel("far", t)
    for k in range(20):
        m.add_feedback(rng.uniform(1, 19), rng.uniform(1, 19), good=k % 2 == 0)
    out["far (whole floor), 20 feedback"] = m
    return out


def bench_goal_poses(repeats: int, seed: int) -> list[dict]:
    g = floor(seed)
    rows = []
    for name, m in models(seed).items():
        rng = np.random.default_rng(seed)
        m.sample(g, rng)  # warm up
        times = []
        for _ in range(repeats):
            t = time.perf_counter()
            pose = m.sample(g, rng)[0]
            times.append(time.perf_counter() - t)
            assert g.states[g.cell(pose[0], pose[1])] == 0
        times.sort()
        rows.append({"model": name, "median_ms": 1e3 * statistics.median(times),
                     "p90_ms": 1e3 * times[int(0.9 * len(times))], "max_ms": 1e3 * times[-1], "repeats": repeats})
    return rows


def bench_blocks(repeats: int) -> dict:
    from knowbot.profile import BlocksWorld

    with BlocksWorld(["colour"]) as w:
        w.command("touch the cylindric block")
        w.redescribe("the red block")
        w.feedback(True)
        times = []
        for _ in range(repeats):
            t = time.perf_counter()
            r = w.command("grab the cylindric block")
            times.append(time.perf_counter() - t)
            assert r.outcome.entity == "block5"
            w.feedback(True)
    return {"command": "grab the cylindric block (Bayes over the counts)", "median_ms": 1e3 * statistics.median(times),
            "repeats": repeats}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=200)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--out", help="JSON results file")
    a = ap.parse_args(argv)
    prog = Progress("bench profile", total=2, delay=0.0)
    rows = bench_goal_poses(a.repeats, a.seed)
    prog.step("goal poses")
    for r in rows:
        print(f"goal pose, {r['model']:42s} median {r['median_ms']:.3f} ms, p90 {r['p90_ms']:.3f} ms, "
              f"max {r['max_ms']:.3f} ms")
    blocks = bench_blocks(max(20, a.repeats // 4))
    prog.step("blocks")
    print(f"blocks world: {blocks['command']}: median {blocks['median_ms']:.3f} ms")
    met = {"goal_pose_ms": all(r["median_ms"] < 10.0 for r in rows)}
    floor_doc = {"width_m": 20.0, "height_m": 20.0, "resolution_m": 0.05, "cells": 400 * 400, "furniture": 60}
    return finish("profile", {"floor": floor_doc, "goal_poses": rows, "blocks": blocks,
                              "targets": {"goal_pose_ms": 10.0}, "met": met}, a.out)


if __name__ == "__main__":
    sys.exit(main())
