"""Does the room segmentation generalise beyond the ipa maps its defaults were chosen on?

Scores one mode (tags: one room tag per ground-truth room; auto: automatic markers) on every map for each
point of a grid over that mode's parameters (tags: max_opening, min_wall_piece, passage_side_weight,
door_ratio; auto: furniture_size, door_ratio, min_area; --grid picks another), then
  - stability: the mean precision / recall over the grid (lowest, highest, and at the defaults);
  - leave-one-out: for each map (in every variant), the grid point with the best mean (P + R) / 2 on the other maps, scored
    on the map left out; the mean of those held-out scores is what a new map of the same kind can expect
    if the parameters were chosen on the development set.

    .venv/bin/python tools/rooms_generalisation.py [--mode tags|auto] [--variants plain furniture] [--json OUT.json]
    .venv/bin/python tools/rooms_generalisation.py --mode tags --grid furniture_size=0.5,1,1.5 max_opening=2,3,4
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

GRIDS = {
    "tags": {
        "max_opening": (2.0, 3.0, 4.0),
        "min_wall_piece": (0.3, 0.4, 0.5),
        "passage_side_weight": (0.3, 0.5, 0.7),
        "door_ratio": (0.7, 0.8, 0.9),
    },
    "auto": {
        "furniture_size": (0.5, 1.0, 1.5),
        "door_ratio": (0.7, 0.8, 0.9),
        "min_area": (0.5, 1.0, 2.0),
    },
}


def parse_grid(items: list[str]) -> dict[str, tuple[float, ...]]:
    """NAME=V1,V2,... items as a grid."""
    fields = {f.name for f in dataclasses.fields(MapParams)}
    grid = {}
    for it in items:
        k, _, v = it.partition("=")
        if k not in fields or not v:
            sys.exit(f"--grid {it!r}: expected NAME=V1,V2,... with NAME one of {', '.join(sorted(fields))}")
        grid[k] = tuple(float(x) for x in v.split(","))
    return grid


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mode", default="tags", choices=sorted(GRIDS))
    ap.add_argument("--grid", nargs="*", metavar="NAME=V1,V2", help="the grid (default: the mode's own)")
    ap.add_argument("--variants", nargs="*", default=["plain"], choices=["plain", "furniture"])
    ap.add_argument("--json", type=Path, help="write the per-map scores and the summary here")
    a = ap.parse_args()
    GRID = parse_grid(a.grid) if a.grid else GRIDS[a.mode]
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
            p, r, _, _ = score(e, a.mode, params)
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
        # Leave out the map in every variant (its furniture variant is the same building).
        others = [m for m in range(len(entries)) if entries[m]["name"] != entries[j]["name"]]
        best = int(np.argmax(objective[:, others].mean(axis=1)))
        held[j] = scores[best, j]
        chosen.append(dict(zip(keys, points[best])))
        print(f"  leave out {names[j]:28s} chosen {chosen[-1]} -> P {held[j, 0]:.3f} R {held[j, 1]:.3f} "
              f"(defaults P {scores[d, j, 0]:.3f} R {scores[d, j, 1]:.3f})")
    print(f"leave-one-out mean P {held[:, 0].mean():.3f} R {held[:, 1].mean():.3f} "
          f"(defaults on all maps P {mean[d, 0]:.3f} R {mean[d, 1]:.3f})")
    for variant in a.variants:
        sel = [j for j, e in enumerate(entries) if e["variant"] == variant]
        if sel:
            print(f"  {variant}: defaults P {scores[d, sel, 0].mean():.3f} R {scores[d, sel, 1].mean():.3f}; "
                  f"grid R {scores[:, sel, 1].mean(axis=1).min():.3f} .. {scores[:, sel, 1].mean(axis=1).max():.3f}; "
                  f"leave-one-out P {held[sel, 0].mean():.3f} R {held[sel, 1].mean():.3f}")
    if a.json:
        a.json.write_text(json.dumps({
            "mode": a.mode, "grid": GRID, "defaults": dict(zip(keys, defaults)), "maps": names,
            "points": [dict(zip(keys, pt)) for pt in points], "scores": scores.tolist(),
            "leave_one_out": {"chosen": chosen, "held_out": held.tolist(),
                              "mean_precision": float(held[:, 0].mean()), "mean_recall": float(held[:, 1].mean())},
        }, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
