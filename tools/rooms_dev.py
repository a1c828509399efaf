"""Room segmentation on the ipa maps, per map, with build parameters set on the command line: the
figures of `knowbot experiments run rooms` without the rest of its table, for trying a parameter.

    .venv/bin/python tools/rooms_dev.py                          # shipped parameters, every map and mode
    .venv/bin/python tools/rooms_dev.py --set max_opening=2.5 --modes tags --variants plain
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

from knowbot.maps import MetricMap, build_semantic_map
from knowbot.maps.evaluation import ground_truth_rooms, room_tags, score_segmentation
from knowbot.maps.semantic import MapParams
from knowbot.world import RoomTag, World

DATA = Path(__file__).resolve().parent.parent.parent / "shared" / "data" / "maps" / "ipa"


def load_maps(names: list[str] | None = None, variants: tuple[str, ...] = ("plain", "furniture")) -> list[dict]:
    """The ipa maps with their ground truth and room tags: dicts name, variant, map, truth, tags."""
    if not DATA.is_dir():
        sys.exit(f"{DATA} not found: the ipa maps are needed")
    out = []
    for gt in sorted(DATA.glob("*_gt_segmentation.png")):
        name = gt.name[: -len("_gt_segmentation.png")]
        if names and name not in names:
            continue
        truth = ground_truth_rooms(gt)
        for variant in variants:
            f = DATA / (f"{name}.png" if variant == "plain" else f"{name}_furnitures.png")
            if not f.exists():
                continue
            m = MetricMap.load(f)
            tags = room_tags(truth, m.states == 0)
            world = World(path=None, map=Path(m.source),
                          rooms=[RoomTag(f"room{k + 1}", "Room", *m.to_world(c, r)) for k, (c, r) in enumerate(tags)])
            out.append({"name": name, "variant": variant, "map": m, "truth": truth, "world": world})
    return out


def score(entry: dict, mode: str, params: MapParams) -> tuple[float, float, int, float]:
    """(precision, recall, segments, seconds) of one map in one mode ('auto' or 'tags')."""
    if mode == "auto":
        sgm = build_semantic_map(entry["map"], automatic=True, params=params)
    else:
        sgm = build_semantic_map(entry["map"], entry["world"], params=params)
    s = score_segmentation(sgm.area_labels, entry["truth"])
    return s.precision, s.recall, s.segments, sgm.seconds["total"]


def parse_set(items: list[str]) -> dict:
    fields = {f.name: f for f in dataclasses.fields(MapParams)}
    out = {}
    for it in items:
        k, _, v = it.partition("=")
        if k not in fields:
            sys.exit(f"unknown parameter {k!r}; one of {', '.join(fields)}")
        out[k] = type(getattr(MapParams(), k))(v)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="a MapParams field")
    ap.add_argument("--maps", nargs="*", help="map names (default: all)")
    ap.add_argument("--modes", nargs="*", default=["auto", "tags"], choices=["auto", "tags"])
    ap.add_argument("--variants", nargs="*", default=["plain", "furniture"], choices=["plain", "furniture"])
    a = ap.parse_args()
    params = dataclasses.replace(MapParams(), **parse_set(a.set))
    entries = load_maps(a.maps, tuple(a.variants))
    means: dict[tuple[str, str], list[tuple[float, float]]] = {}
    for e in entries:
        for mode in a.modes:
            p, r, n, sec = score(e, mode, params)
            means.setdefault((e["variant"], mode), []).append((p, r))
            print(f"{e['name']:20s} {e['variant']:9s} {mode:4s} P {p:.3f} R {r:.3f} segments {n:3d} "
                  f"rooms {int(e['truth'].max()):3d} {sec:.2f} s", flush=True)
    for (variant, mode), v in means.items():
        arr = np.array(v)
        print(f"mean {variant:9s} {mode:4s} P {arr[:, 0].mean():.3f} R {arr[:, 1].mean():.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
