"""Synthetic forests for benchmarks and tests, in the manner of Zaki's TreeGen.

A master tree of ``master_nodes`` nodes is grown first: each node gets 2..``fanout`` + 1 children with
labels drawn uniformly from ``labels``, and each child grows children of its own with probability 1/2,
down to ``depth`` levels. Every tree of the forest then starts at a master node (a level chosen with
probability proportional to 1/(level + 1), a node of it uniformly: TreeGen's ``-b``) and keeps children
of the nodes it holds by scanning them left to right: a uniform draw is compared with the children's
cumulative weights (random, summing to ``inclusion`` per node), the child where it falls is kept, and the
scan goes on after it with a new draw. The tree sizes depend much on the master tree: with the defaults
seed 0 gives 7.07 nodes a tree on 100,000 trees (the benchmark's forest), other seeds 5 to 30.
"""
from __future__ import annotations

import random

import numpy as np

from knowbot.tasks.trees import Forest


def treegen_forest(trees: int, *, labels: int = 100, master_nodes: int = 10_000, depth: int = 10,
                   fanout: int = 10, inclusion: float = 1 / 0.6, seed: int = 0) -> Forest:
    """A forest of ``trees`` trees sampled from a random master tree (see the module's docstring)."""
    rng = random.Random(seed)
    lab = [rng.randrange(labels)]
    children: list[list[int]] = [[]]
    weights: list[list[float]] = [[]]
    level = [0]
    total = [1]

    def grow(node: int, d: int) -> None:
        k = rng.randrange(fanout) + 2
        raw = []
        for _ in range(k):
            c = len(lab)
            lab.append(rng.randrange(labels))
            children.append([])
            weights.append([])
            level.append(d)
            children[node].append(c)
            raw.append(rng.random())
            total[0] += 1
            if total[0] < master_nodes and rng.random() < 0.5 and d < depth:
                grow(c, d + 1)
            if total[0] >= master_nodes:
                break
        s = sum(raw) / inclusion
        weights[node] = [r / s for r in raw]

    grow(0, 1)
    by_level: dict[int, list[int]] = {}
    for v, lv in enumerate(level):
        by_level.setdefault(lv, []).append(v)
    levels = sorted(by_level)
    level_w = [1 / (i + 1) for i in range(len(levels))]
    out_lab: list[int] = []
    out_par: list[int] = []
    starts = [0]
    for _ in range(trees):
        root = rng.choice(by_level[rng.choices(levels, level_w)[0]])
        stack = [(root, -1)]
        while stack:
            node, parent = stack.pop()
            me = len(out_lab)
            out_lab.append(lab[node])
            out_par.append(parent)
            ch, w = children[node], weights[node]
            kept = []
            i = 0
            while i < len(ch):
                r, cum = rng.random(), 0.0
                while i < len(ch):
                    cum += w[i]
                    if cum >= r:
                        break
                    i += 1
                if i >= len(ch):
                    break
                kept.append(ch[i])
                i += 1
            stack.extend((c, me) for c in reversed(kept))  # preorder: the first child next
        starts.append(len(out_lab))
    return Forest.from_arrays(np.asarray(out_lab, dtype=np.int32), np.asarray(out_par, dtype=np.int32),
                              np.asarray(starts, dtype=np.int32))
