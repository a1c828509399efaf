"""Does the tagged room segmentation generalise beyond the ipa maps its defaults were chosen on?

Scores tagged mode (one room tag per ground-truth room) on every map for each point of a grid over the
parameters of the tagged segmentation (max_opening, min_wall_piece, passage_side_weight, door_ratio), then
  - stability: the mean precision / recall over the grid (lowest, highest, and at the defaults);
  - leave-one-out: for each map, the grid point with the best mean (P + R) / 2 on the other maps, scored
    on the map left out; the mean of those held-out scores is what a new map of the same kind can expect
    if the parameters were chosen on the development set.

    .venv/bin/python tools/rooms_generalisation.py [--variants plain furniture] [--json OUT.json]
"""
from __future__ import annotations

import argparse
import dataclasses
import itertools
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from rooms_dev import load_maps, score  # noqa: E402

from knowbot.maps.semantic import MapParams  # noqa: E402
from knowbot.progress import Progress  # noqa: E402

GRID = {
    "max_opening": (2.0, 3.0, 4.0),
    "min_wall_piece": (0.3, 0.4, 0.5),
    "passage_side_weight": (0.3, 0.5, 0.7),
    "door_ratio": (0.7, 0.8, 0.9),
}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--variants", nargs="*", default=["plain"], choices=["plain", "furniture"])
    ap.add_argument("--json", type=Path, help="write the per-map scores and the summary here")
    a = ap.parse_args()
    entries = load_maps(None, tuple(a.variants))
    keys = list(GRID)
    points = list(itertools.product(*(GRID[k] for k in keys)))
    defaults = tuple(getattr(MapParams(), k) for k in keys)
    if defaults not in points:
        points.append(defaults)
    # scores[p][m] = (P, R) of grid point p on map m
    scores = np.zeros((len(points), len(entries), 2))
    prog = Progress("rooms-generalisation", total=len(points), delay=0.5)
    for i, pt in enumerate(points):
        params = dataclasses.replace(MapParams(), **dict(zip(keys, pt)))
        for j, e in enumerate(entries):
            p, r, _, _ = score(e, "tags", params)
            scores[i, j] = (p, r)
        prog.step(", ".join(f"{k}={v}" for k, v in zip(keys, pt)))
    names = [f"{e['name']} ({e['variant']})" for e in entries]
    d = points.index(defaults)
    mean = scores.mean(axis=1)  # per point: mean P, mean R
    print(f"{len(points)} grid points over {', '.join(keys)}; {len(entries)} maps")
    print(f"defaults {dict(zip(keys, defaults))}: mean P {mean[d, 0]:.3f} R {mean[d, 1]:.3f}")
    print(f"over the grid: mean P {mean[:, 0].min():.3f} .. {mean[:, 0].max():.3f}, "
          f"mean R {mean[:, 1].min():.3f} .. {mean[:, 1].max():.3f}")
    for k_i, k in enumerate(keys):
        row = []
        for v in GRID[k]:
            sel = [i for i, pt in enumerate(points) if pt[k_i] == v]
            row.append(f"{v}: P {mean[sel, 0].mean():.3f} R {mean[sel, 1].mean():.3f}")
        print(f"  {k:20s} (mean over the rest of the grid) " + "; ".join(row))
    objective = scores.mean(axis=2)  # (P + R) / 2 per point and map
    held = np.zeros((len(entries), 2))
    chosen = []
    for j in range(len(entries)):
        others = [m for m in range(len(entries)) if m != j]
        best = int(np.argmax(objective[:, others].mean(axis=1)))
        held[j] = scores[best, j]
        chosen.append(dict(zip(keys, points[best])))
        print(f"  leave out {names[j]:28s} chosen {chosen[-1]} -> P {held[j, 0]:.3f} R {held[j, 1]:.3f} "
              f"(defaults P {scores[d, j, 0]:.3f} R {scores[d, j, 1]:.3f})")
    print(f"leave-one-out mean P {held[:, 0].mean():.3f} R {held[:, 1].mean():.3f} "
          f"(defaults on all maps P {mean[d, 0]:.3f} R {mean[d, 1]:.3f})")
    if a.json:
        a.json.write_text(json.dumps({
            "grid": GRID, "defaults": dict(zip(keys, defaults)), "maps": names,
            "points": [dict(zip(keys, pt)) for pt in points], "scores": scores.tolist(),
            "leave_one_out": {"chosen": chosen, "held_out": held.tolist(),
                              "mean_precision": float(held[:, 0].mean()), "mean_recall": float(held[:, 1].mean())},
        }, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
