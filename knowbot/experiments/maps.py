"""The map experiments: Table 3.1 (compactness), Table 3.2 (discretisation error), room segmentation."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy import ndimage

from knowbot.errors import KnowbotError
from knowbot.experiments import ExperimentResult, register
from knowbot.maps import MetricMap, build_semantic_map
from knowbot.maps.evaluation import ground_truth_rooms, room_tags, score_segmentation
from knowbot.maps.render import render_semantic_map
from knowbot.progress import Progress
from knowbot.world import RoomTag, World, WorldObject

# Table 3.1 of the thesis: map -> (file in maps/thesis, pixels, cells).
TABLE_3_1 = {
    "BelgioiosoCastle": ("BelgioiosoCastle.png", 768_792, 11_600),
    "dis-B1": ("dis-B1-2011-09-27.yaml", 1_080_700, 10_290),
    "dis-B1-part": ("DIAG_B1.png", 501_840, 7_372),
    "dis-Basement": ("dis-Basement-2011-11-07.yaml", 992_785, 13_455),
    "FortAPHill": ("FortAPHill.png", 534_520, 7_878),
    "Freiburg": ("freiburg.png", 335_248, 4_794),
    "HospitalPart": ("HospitalPart.png", 30_000, 285),
    "Intel": ("intel.png", 336_399, 4_473),
    "scheggia": ("scheggia.yaml", 92_984, 1_116),
    "UBremen": ("UBremen.png", 831_264, 10_962),
}

# Table 3.2 of the thesis: object -> (cells, e_W, e_D, e_area).
TABLE_3_2 = {
    "Cabinet1": (3, 0.31, 0.1, 0.18), "Cabinet2": (3, 0.31, 0.1, 0.18), "Cabinet3": (6, 0.32, 0.3, 0.71),
    "Cabinet4": (6, 0.32, 0.5, 0.97), "Cabinet5": (3, 0.31, 0.1, 0.18),
    "FireExt.1": (1, 0.8, 0.4, 1.52), "FireExt.2": (1, 1.4, 0.8, 3.32), "FireExt.3": (1, 1.2, 0.8, 2.96),
    "RecycleBin1": (4, 0.89, 0.88, 2.54), "RecycleBin2": (4, 0.34, 0.13, 0.5),
    "RecycleBin3": (4, 0.89, 1.13, 3.01), "RecycleBin4": (4, 0.45, 1.13, 2.06),
}
# Sizes (W, D) in metres: cabinets 1 m wide, fire extinguishers 0.15 m, recycle bins 0.38 m (issue #2).
SIZES = {"Cabinet": (1.0, 0.5), "FireExt.": (0.15, 0.15), "RecycleBin": (0.38, 0.38)}

PUBLISHED_ROOMS = {"MAORIS": (0.977, 0.946), "ROSE2": (0.933, 0.976), "ROSE2 (furniture)": (0.935, 0.910)}


def _thesis_maps(data: Path) -> Path:
    d = data / "maps" / "thesis"
    if not d.is_dir():
        raise KnowbotError(f"{d} not found: the thesis maps are needed for this experiment")
    return d


@register("table-3.1", "Table 3.1: pixels vs cells of the Semantic Grid Map on the thesis maps")
def table_3_1(data: Path, out: Path | None) -> ExperimentResult:
    d = _thesis_maps(data)
    rows = []
    prog = Progress("table-3.1", total=len(TABLE_3_1), delay=0.5)
    for name, (fname, px_thesis, cells_thesis) in TABLE_3_1.items():
        m = MetricMap.load(d / fname)
        sgm = build_semantic_map(m, automatic=True)
        pixels = m.width * m.height
        rows.append({"map": name, "pixels": pixels, "pixels_thesis": px_thesis, "cells": len(sgm.cells),
                     "cells_thesis": cells_thesis, "ratio": pixels / len(sgm.cells),
                     "ratio_thesis": px_thesis / cells_thesis,
                     "areas": len(sgm.areas), "seconds": sgm.seconds["total"]})
        if out:
            render_semantic_map(sgm).save(out / f"table-3.1_{name}.png")
        prog.step(name)
    worse = [r["map"] for r in rows if r["ratio"] < r["ratio_thesis"]]
    summary = {"mean ratio": float(np.mean([r["ratio"] for r in rows])),
               "mean ratio (thesis)": float(np.mean([r["ratio_thesis"] for r in rows])),
               "maps less compact than the thesis": ", ".join(worse) if worse else "none",
               "max seconds": max(r["seconds"] for r in rows)}
    return ExperimentResult("table-3.1", REGISTRY_TITLE["table-3.1"],
                            ["map", "pixels", "pixels_thesis", "cells", "cells_thesis", "ratio", "ratio_thesis",
                             "areas", "seconds"], rows, summary,
                            reference="thesis Table 3.1 (pixels and cells of each map)",
                            notes=["cells counts every cell of the grid over the whole image, as the thesis's "
                                   "pixels count every pixel; maps without a YAML are read at 0.05 m/px"])


def _place_against_walls(m: MetricMap, theta_grid: float, specs: list[tuple[str, str, float, float]],
                         seed: int) -> list[WorldObject]:
    """Objects standing against walls in free space, front facing away from the wall, aligned with the
    grid (as furniture is), at seeded random spots."""
    rng = np.random.default_rng(seed)
    free = m.states == 0
    dist = ndimage.distance_transform_edt(free) * m.resolution
    gy, gx = np.gradient(ndimage.gaussian_filter(dist, 1.0))
    placed: list[WorldObject] = []
    taken = np.zeros_like(free)
    for label, concept, w, dpt in specs:
        target = dpt / 2 + m.resolution
        cand = np.argwhere(np.abs(dist - target) <= m.resolution / 2)
        rng.shuffle(cand)
        for r, c in cand[:5000]:
            # Front: away from the wall (up the distance gradient), snapped to the grid's axes.
            ang_px = math.atan2(gy[r, c], gx[r, c])  # pixel frame (rows down)
            snapped = theta_grid + round((ang_px - theta_grid) / (math.pi / 2)) * (math.pi / 2)
            theta = -snapped + m.origin[2]  # map frame, y up
            fc, fr = math.cos(snapped), math.sin(snapped)
            lc, lr = -fr, fc
            hw, hd = w / 2 / m.resolution, dpt / 2 / m.resolution
            pts = [(c + 0.5 + fc * a * hd + lc * b * hw, r + 0.5 + fr * a * hd + lr * b * hw)
                   for a in np.linspace(-1, 1, 7) for b in np.linspace(-1, 1, 7)]
            inside = all(0 <= int(pc) < m.width and 0 <= int(pr) < m.height and free[int(pr), int(pc)]
                         and not taken[int(pr), int(pc)] for pc, pr in pts)
            if not inside:
                continue
            x, y = m.to_world(c + 0.5, r + 0.5)
            placed.append(WorldObject(label, concept, x, y, theta, w, dpt))
            rr, cc = int(r), int(c)
            rad = int(max(hw, hd) + 3)
            taken[max(0, rr - rad):rr + rad + 1, max(0, cc - rad):cc + rad + 1] = True
            break
        else:
            raise KnowbotError(f"no place found against a wall for {label}")
    return placed


@register("table-3.2", "Table 3.2: discretisation error of objects in the Semantic Grid Map")
def table_3_2(data: Path, out: Path | None) -> ExperimentResult:
    d = _thesis_maps(data)
    m = MetricMap.load(d / "dis-B1-2011-09-27.yaml")
    base = build_semantic_map(m, automatic=True)
    specs = [(name, name.rstrip("0123456789").rstrip("."), *SIZES[name.rstrip("0123456789")]) for name in TABLE_3_2]
    objects = _place_against_walls(m, base.theta, specs, seed=32)
    world = World(path=None, map=Path(m.source), objects=objects)
    sgm = build_semantic_map(m, world, automatic=True)
    rows = []
    for o in sgm.objects:
        t = TABLE_3_2[o.label]
        e_w = abs(o.width_sgm - o.width) / o.width
        e_d = abs(o.depth_sgm - o.depth) / o.depth
        e_a = abs(o.area_sgm - o.width * o.depth) / (o.width * o.depth)
        rows.append({"object": o.label, "W x D (m)": f"{o.width:.2f} x {o.depth:.2f}", "cells": len(o.cells),
                     "cells_thesis": t[0], "e_W": e_w, "e_W_thesis": t[1], "e_D": e_d, "e_D_thesis": t[2],
                     "e_area": e_a, "e_area_thesis": t[3]})
    summary: dict = {}
    for cat in SIZES:
        rs = [r for r in rows if r["object"].startswith(cat)]
        for key in ("e_W", "e_D", "e_area"):
            summary[f"{cat} mean {key}"] = float(np.mean([r[key] for r in rs]))
            summary[f"{cat} mean {key} (thesis)"] = float(np.mean([r[f"{key}_thesis"] for r in rs]))
    if out:
        render_semantic_map(sgm).save(out / "table-3.2_objects.png")
    return ExperimentResult("table-3.2", REGISTRY_TITLE["table-3.2"],
                            ["object", "W x D (m)", "cells", "cells_thesis", "e_W", "e_W_thesis", "e_D",
                             "e_D_thesis", "e_area", "e_area_thesis"], rows, summary,
                            reference="thesis Table 3.2 (11 objects measured in the DIAG department)",
                            notes=["objects are placed against walls of dis-B1-2011-09-27 at seeded random spots "
                                   "(seed 32), aligned with the grid; the thesis's objects were real ones, so rows "
                                   "pair by category, not by instance",
                                   "e = |SGM - GT| / GT with the SGM extent of the covered cells along the "
                                   "object's width and depth axes (thesis §3.6.1)"])


@register("rooms", "Room segmentation: precision and recall against the ipa ground truth")
def rooms(data: Path, out: Path | None) -> ExperimentResult:
    d = data / "maps" / "ipa"
    gts = sorted(d.glob("*_gt_segmentation.png")) if d.is_dir() else []
    if not gts:
        raise KnowbotError(f"{d} has no *_gt_segmentation.png: the ipa maps are needed for this experiment")
    rows = []
    prog = Progress("rooms", total=2 * len(gts), delay=0.5)
    for gt_path in gts:
        name = gt_path.name[: -len("_gt_segmentation.png")]
        truth = ground_truth_rooms(gt_path)
        for variant, fname in (("plain", f"{name}.png"), ("furniture", f"{name}_furnitures.png")):
            if not (d / fname).exists():
                continue
            m = MetricMap.load(d / fname)
            auto = build_semantic_map(m, automatic=True)
            sa = score_segmentation(auto.area_labels, truth)
            tags = room_tags(truth, m.states == 0)
            world = World(path=None, map=Path(m.source),
                          rooms=[RoomTag(f"room{k + 1}", "Room", *m.to_world(c, r)) for k, (c, r) in enumerate(tags)])
            tagged = build_semantic_map(m, world)
            st = score_segmentation(tagged.area_labels, truth)
            rows.append({"map": name, "variant": variant, "rooms": sa.rooms, "auto_segments": sa.segments,
                         "auto_P": sa.precision, "auto_R": sa.recall, "tags_P": st.precision, "tags_R": st.recall,
                         "seconds": auto.seconds["total"]})
            if out:
                render_semantic_map(auto, cells=False).save(out / f"rooms_{name}_{variant}_auto.png")
            prog.step(f"{name} {variant}")
    summary: dict = {}
    for variant in ("plain", "furniture"):
        rs = [r for r in rows if r["variant"] == variant]
        if not rs:
            continue
        for k in ("auto_P", "auto_R", "tags_P", "tags_R"):
            summary[f"{variant} mean {k}"] = float(np.mean([r[k] for r in rs]))
    summary["max seconds per map"] = max(r["seconds"] for r in rows)
    for algo, (p, r) in PUBLISHED_ROOMS.items():
        summary[f"published {algo} P / R"] = f"{p:.3f} / {r:.3f}"
    return ExperimentResult("rooms", REGISTRY_TITLE["rooms"],
                            ["map", "variant", "rooms", "auto_segments", "auto_P", "auto_R", "tags_P", "tags_R",
                             "seconds"], rows, summary,
                            reference="ipa_room_segmentation ground truth; MAORIS and ROSE2 as published "
                                      "(other hardware, 16-348 s per map)",
                            notes=["auto: automatic markers; tags: one room tag per ground-truth room at its most "
                                   "open point, as a person giving the tour would stand",
                                   "precision / recall as in the ipa evaluation, segments and rooms of 100 px or "
                                   "less dropped (shared/data/PROVENANCE.md)"])


REGISTRY_TITLE = {
    "table-3.1": "Table 3.1: pixels vs cells of the Semantic Grid Map on the thesis maps",
    "table-3.2": "Table 3.2: discretisation error of objects in the Semantic Grid Map",
    "rooms": "Room segmentation: precision and recall against the ipa ground truth",
}
