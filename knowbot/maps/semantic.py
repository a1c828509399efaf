"""The Semantic Grid Map (thesis §3.2.2, §3.3.2): variable-size cells aligned with the walls, the areas
(rooms), the tagged objects in their cells, and the Topological Graph; built by the C++ core."""
from __future__ import annotations

import json
import math
import os
import tempfile
import time
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any, Callable

import numpy as np

from knowbot import _core
from knowbot.errors import KnowbotError
from knowbot.maps.metric import MetricMap
from knowbot.maps.topology import Edge, Node, TopologicalGraph
from knowbot.world import World

FORMAT = "knowbot.semantic_map"
FORMAT_VERSION = 1
STAGES = ("classify", "walls", "cells", "objects", "areas", "graph")


@dataclass
class MapParams:
    """Parameters of the build, in metres (converted to pixels with the map's resolution).

    min_wall_length: a wall needs this many metres of occupied pixels on its line (Hough votes); the
        wall direction counts only straight runs of wall outline at least this long.
    min_line_spacing: parallel walls closer than this are one wall; the smallest cell side is at least this.
    door_ratio: automatic areas: two distance maxima are two rooms when the saddle between them is at
        most this fraction of the lower one (a door is much narrower than the rooms it joins).
    min_persistence: ... and the lower maximum rises at least this far above the saddle.
    min_area: segments smaller than this (m^2) join their neighbour (isolated ones are left out).
    min_width: so do segments too narrow to hold a free disk of this diameter (m).
    speck_area: obstacle blobs smaller than this (m^2) do not shape the distance transform the areas flood.
    furniture_size: nor do obstacle blobs not joined to the walls or the map's border that are at most this
        wide (m; largest width over four directions): tables, chairs, their legs, pillars. They stay
        outside every area (not free), but they no longer make maxima and saddles that split a room.
        0 turns it off.
    max_opening: with room tags, a gap of at most this length (m) between two wall pieces on a wall line (a
        door, the mouth of a cubicle or of a room open onto a corridor) closes the compartment a tag floods;
        0 turns it off.
    opening_band: a wall pixel is on a wall line when within this distance of it (m).
    min_wall_piece: a piece of wall along a line is at least this long (m); shorter runs of wall pixels
        support an opening only where a wall ends on the line (not where the line crosses a wall).
    passage_side_weight: with room tags, an elongated piece no tag reached (a corridor) joins a neighbour
        through its ends rather than its sides: a connection along its side counts this fraction of its
        openness (0 < w <= 1; 1: sides count as much as ends).
    """
    scales: tuple[int, ...] = (1, 2, 4)
    theta_step_deg: float = 0.5
    direction_tolerance_deg: float = 3.0
    min_wall_length: float = 1.0
    min_line_spacing: float = 0.45
    min_connect_width: float = 0.1
    min_overlap_fraction: float = 0.2
    door_ratio: float = 0.8
    min_persistence: float = 0.15
    min_area: float = 1.0
    min_width: float = 0.3
    speck_area: float = 0.04
    furniture_size: float = 1.0
    door_extension: float = 0.15
    max_opening: float = 3.0
    opening_band: float = 0.05
    min_wall_piece: float = 0.4
    passage_side_weight: float = 0.5
    entrance_offset: float = 0.6
    unknown_tolerance: int = 3

    def to_core(self, resolution: float) -> dict[str, Any]:
        r = resolution
        return {
            "classify.unknown_tolerance": int(self.unknown_tolerance),
            "walls.scales": [int(s) for s in self.scales],
            "walls.theta_step_deg": float(self.theta_step_deg),
            "walls.direction_tolerance_deg": float(self.direction_tolerance_deg),
            "walls.min_wall_length": self.min_wall_length / r,
            "walls.min_line_spacing": max(2.0, self.min_line_spacing / r),
            "cells.min_connect_pixels": max(1, round(self.min_connect_width / r)),
            "objects.min_overlap_fraction": float(self.min_overlap_fraction),
            "areas.door_ratio": float(self.door_ratio),
            "areas.min_persistence": self.min_persistence / r,
            "areas.min_area": self.min_area / (r * r),
            "areas.min_width": self.min_width / r,
            "areas.speck_area": self.speck_area / (r * r),
            "areas.furniture_size": self.furniture_size / r,
            "areas.door_extension": self.door_extension / r,
            "areas.max_opening": self.max_opening / r,
            "areas.opening_band": self.opening_band / r,
            "areas.min_wall_piece": self.min_wall_piece / r,
            "areas.passage_side_weight": float(self.passage_side_weight),
            "graph.entrance_offset": max(1.0, self.entrance_offset / r),
            "graph.door_search": max(2.0, self.entrance_offset / r),
        }


@dataclass
class Cell:
    """A cell: rectangle [u0, u1) x [v0, v1) in the grid frame (pixels), centre and size in metres,
    the fractions of its pixels that are free / occupied / unknown, its area and the objects in it."""
    id: int
    i: int
    j: int
    rect: tuple[float, float, float, float]
    x: float
    y: float
    width: float
    height: float
    pixels: int
    free: float
    occupied: float
    unknown: float
    area: int = 0
    objects: list[str] = field(default_factory=list)


@dataclass
class Area:
    """An area (room): id in areas.png, label and concept (from the room tag, or automatic)."""
    id: int
    label: str
    concept: str
    tagged: bool
    pixels: int
    size_m2: float
    x: float
    y: float


@dataclass
class PlacedObject:
    """An object and the cells it covers; *_sgm are the Semantic Grid Map's extents (metres, m^2)."""
    label: str
    concept: str
    x: float
    y: float
    theta: float
    width: float
    depth: float
    height: float | None
    colour: str | None
    cells: list[int]
    centre_cell: int
    area: int
    width_sgm: float
    depth_sgm: float
    area_sgm: float


@dataclass
class DoorInfo:
    label: str
    concept: str
    x: float
    y: float
    theta: float
    width: float


@dataclass
class SemanticGridMap:
    """Everything built from one metric map; ``save``/``load`` round-trip it with nothing lost."""
    source: str
    width: int
    height: int
    resolution: float
    origin: tuple[float, float, float]
    classification: dict
    theta: float
    wall_directions: list[float]
    walls: list[tuple[int, float, float, int]]
    us: list[float]
    vs: list[float]
    x_min: float
    y_min: float
    cells: list[Cell]
    connect: list[tuple[int, int, int]]
    areas: list[Area]
    objects: list[PlacedObject]
    doors: list[DoorInfo]
    graph: TopologicalGraph
    automatic: bool
    seconds: dict[str, float]
    states: np.ndarray = field(repr=False)
    area_labels: np.ndarray = field(repr=False)

    # ---- geometry ----------------------------------------------------------------------------------
    def to_world(self, col: float, row: float) -> tuple[float, float]:
        lx, ly = col * self.resolution, (self.height - row) * self.resolution
        c, s = math.cos(self.origin[2]), math.sin(self.origin[2])
        return self.origin[0] + c * lx - s * ly, self.origin[1] + s * lx + c * ly

    def to_pixel(self, x: float, y: float) -> tuple[float, float]:
        dx, dy = x - self.origin[0], y - self.origin[1]
        c, s = math.cos(self.origin[2]), math.sin(self.origin[2])
        return (c * dx + s * dy) / self.resolution, self.height - (-s * dx + c * dy) / self.resolution

    def cell_corners(self, cell: Cell | int) -> list[tuple[float, float]]:
        """The cell's four corners in pixel coordinates (col, row)."""
        c = self.cells[cell] if isinstance(cell, int) else cell
        u0, u1, v0, v1 = c.rect
        ct, st = math.cos(self.theta), math.sin(self.theta)
        return [(u * ct - v * st, u * st + v * ct) for u, v in ((u0, v0), (u1, v0), (u1, v1), (u0, v1))]

    def pixel_cells(self) -> np.ndarray:
        """Per pixel, the id of its cell (H, W) int32 (what the core computed, recomputed from the lines)."""
        rows, cols = np.mgrid[0:self.height, 0:self.width]
        pc, pr = cols + 0.5, rows + 0.5
        ct, st = math.cos(self.theta), math.sin(self.theta)
        u, v = pc * ct + pr * st, -pc * st + pr * ct
        ni, nj = len(self.us) - 1, len(self.vs) - 1
        i = np.clip(np.searchsorted(self.us, u, side="right") - 1, 0, ni - 1)
        j = np.clip(np.searchsorted(self.vs, v, side="right") - 1, 0, nj - 1)
        index = np.full(ni * nj, -1, dtype=np.int32)
        for c in self.cells:
            index[c.i * nj + c.j] = c.id
        return index[i * nj + j]

    def cell_at(self, x: float, y: float) -> int | None:
        """The id of the cell containing a map-frame point, None outside the grid."""
        col, row = self.to_pixel(x, y)
        ct, st = math.cos(self.theta), math.sin(self.theta)
        u, v = col * ct + row * st, -col * st + row * ct
        i = int(np.searchsorted(self.us, u, side="right")) - 1
        j = int(np.searchsorted(self.vs, v, side="right")) - 1
        if not (0 <= i < len(self.us) - 1 and 0 <= j < len(self.vs) - 1):
            return None
        index = self.__dict__.get("_ij_index")
        if index is None:
            index = {(c.i, c.j): c.id for c in self.cells}
            self.__dict__["_ij_index"] = index
        return index.get((i, j))

    def footprint_cells(self, x: float, y: float, theta: float, width: float, depth: float,
                        min_fraction: float | None = None) -> list[int]:
        """The cells an object's footprint covers (centre x, y; front normal theta; width along the
        front, depth along theta), as in the build: a cell holds the object when it holds
        ``min_fraction`` of the footprint (default MapParams.min_overlap_fraction), and the cell of
        the centre always does. The footprint is sampled on a 9 x 9 grid."""
        frac = MapParams().min_overlap_fraction if min_fraction is None else min_fraction
        centre = self.cell_at(x, y)
        counts: dict[int, int] = {}
        n = 0
        if width > 0 and depth > 0:
            ct, st = math.cos(theta), math.sin(theta)
            for a in np.linspace(-0.5, 0.5, 9):
                for b in np.linspace(-0.5, 0.5, 9):
                    # along theta (depth) and across it (width)
                    px = x + b * depth * ct - a * width * st
                    py = y + b * depth * st + a * width * ct
                    c = self.cell_at(px, py)
                    n += 1
                    if c is not None:
                        counts[c] = counts.get(c, 0) + 1
        out = {c for c, k in counts.items() if k >= frac * n}
        if centre is not None:
            out.add(centre)
        return sorted(out)

    def area(self, label_or_id: str | int) -> Area:
        for a in self.areas:
            if a.id == label_or_id or a.label == label_or_id:
                return a
        raise KnowbotError(f"no area {label_or_id!r}")

    def route(self, cell_a: int, cell_b: int):
        """Shortest route in the graph from one cell's area to another's (None when unreachable)."""
        for c in (cell_a, cell_b):
            if not 0 <= c < len(self.cells):
                raise KnowbotError(f"no cell {c} (the map has {len(self.cells)})")
        aa, ab = self.cells[cell_a].area, self.cells[cell_b].area
        if not aa or not ab:
            return None
        return self.graph.shortest_path(self.graph.area_node[aa], self.graph.area_node[ab])

    def summary(self) -> dict[str, Any]:
        """The figures the CLI prints."""
        free = int(self.classification["free"])
        return {"map": self.source, "pixels": self.width * self.height, "free_pixels": free,
                "cells": len(self.cells), "known_cells": sum(1 for c in self.cells if c.unknown < 1.0),
                "pixels_per_cell": round(self.width * self.height / max(1, len(self.cells)), 2),
                "areas": len(self.areas), "nodes": len(self.graph.nodes), "edges": len(self.graph.edges),
                "connect": len(self.connect), "objects": len(self.objects),
                "wall_lines": len(self.walls), "grid_theta_deg": round(-math.degrees(self.theta), 3),  # map frame (y up)
                # Hough angles are the lines' normals in the pixel frame (rows down): the walls run at -(a + 90 deg).
                "wall_directions_deg": [round(-math.degrees(a + math.pi / 2) % 180.0, 2) for a in self.wall_directions],
                "x_min_m": round(self.x_min * self.resolution, 4), "y_min_m": round(self.y_min * self.resolution, 4),
                "classification": self.classification, "seconds": self.seconds}

    # ---- JSON --------------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"format": FORMAT, "version": FORMAT_VERSION}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name in ("states", "area_labels"):
                d[f.name] = _rle_encode(v)
            elif f.name == "graph":
                d[f.name] = v.to_dict()
            elif isinstance(v, list) and v and hasattr(v[0], "__dataclass_fields__"):
                d[f.name] = [asdict(x) for x in v]
            else:
                d[f.name] = v
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any], source: str = "<dict>") -> SemanticGridMap:
        if not isinstance(d, dict):
            raise KnowbotError(f"not a knowbot semantic map (a JSON {type(d).__name__}, not an object)", path=source)
        if d.get("format") != FORMAT:
            raise KnowbotError(f"not a knowbot semantic map (format {d.get('format')!r})", path=source)
        if d.get("version") != FORMAT_VERSION:
            raise KnowbotError(f"unsupported version {d.get('version')!r} (this knowbot reads {FORMAT_VERSION})", path=source)
        try:
            h, w = int(d["height"]), int(d["width"])
            kw = dict(
                source=d["source"], width=w, height=h, resolution=float(d["resolution"]),
                origin=tuple(d["origin"]), classification=d["classification"], theta=float(d["theta"]),
                wall_directions=list(d["wall_directions"]), walls=[tuple(x) for x in d["walls"]],
                us=list(d["us"]), vs=list(d["vs"]), x_min=float(d["x_min"]), y_min=float(d["y_min"]),
                cells=[Cell(**{**c, "rect": tuple(c["rect"])}) for c in d["cells"]],
                connect=[tuple(x) for x in d["connect"]], areas=[Area(**a) for a in d["areas"]],
                objects=[PlacedObject(**o) for o in d["objects"]], doors=[DoorInfo(**x) for x in d["doors"]],
                graph=TopologicalGraph.from_dict(d["graph"]), automatic=bool(d["automatic"]),
                seconds=dict(d["seconds"]),
                states=_rle_decode(d["states"], (h, w), np.uint8),
                area_labels=_rle_decode(d["area_labels"], (h, w), np.uint16))
        except (KeyError, TypeError, ValueError, AttributeError, IndexError) as e:
            raise KnowbotError(f"malformed semantic map ({type(e).__name__}: {e})", path=source) from None
        return cls(**kw)

    def save(self, out_dir: str | Path, *, render: bool = True) -> dict[str, Path]:
        """Writes semantic_map.json, areas.png (16-bit labels), world.pl and (render=True)
        semantic_map.png into ``out_dir``; each file is written atomically."""
        out = Path(out_dir)
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise KnowbotError(f"cannot create the output folder ({e.strerror})", path=str(out)) from None
        paths = {"json": out / "semantic_map.json", "areas": out / "areas.png", "prolog": out / "world.pl"}
        writers: list[tuple[Path, Callable[[str], Any], str]] = [
            (paths["json"], lambda p: Path(p).write_text(json.dumps(self.to_dict()), encoding="utf-8"), ""),
            (paths["areas"], lambda p: _core.gridmap.write_png16(p, self.area_labels), ".png"),
            (paths["prolog"], lambda p: Path(p).write_text(self.to_prolog(), encoding="utf-8"), ""),
        ]
        if render:
            from knowbot.maps.render import render_semantic_map
            paths["png"] = out / "semantic_map.png"
            writers.append((paths["png"], lambda p: render_semantic_map(self).save(p, format="PNG"), ".png"))
        for target, write, suffix in writers:
            try:
                _atomic_write(target, write, suffix=suffix)
            except (OSError, ValueError) as e:
                raise KnowbotError(f"cannot write ({getattr(e, 'strerror', None) or e})", path=str(target)) from None
        return paths

    @classmethod
    def load(cls, path: str | Path) -> SemanticGridMap:
        """Reads a semantic_map.json (or the folder holding one)."""
        p = Path(path)
        if p.is_dir():
            p = p / "semantic_map.json"
        try:
            d = json.loads(p.read_text(encoding="utf-8"))
        except UnicodeDecodeError:
            raise KnowbotError("not a text file (not UTF-8)", path=str(p)) from None
        except OSError as e:
            raise KnowbotError(f"cannot read ({e.strerror})", path=str(p)) from None
        except json.JSONDecodeError as e:
            raise KnowbotError(f"not valid JSON ({e})", path=str(p)) from None
        return cls.from_dict(d, source=str(p))

    # ---- Prolog ------------------------------------------------------------------------------------
    def to_prolog(self) -> str:
        """The world facts for the knowledge base; every label is a quoted atom, never code."""
        from knowbot.maps.prolog import world_facts
        return world_facts(self)


def build_semantic_map(metric_map: MetricMap, world: World | None = None, *, automatic: bool = False,
                       params: MapParams | None = None,
                       progress: Callable[[str], None] | None = None) -> SemanticGridMap:
    """Builds the Semantic Grid Map and the Topological Graph.

    Args:
        metric_map: the occupancy map.
        world: room tags, doors and objects of the tour (optional).
        automatic: segment areas with the automatic markers instead of the room tags (tags then only
            name the areas they fall in).
        params: the build parameters.
        progress: called with each stage's name when it finishes.

    Raises:
        KnowbotError: an all-unknown map, a map with no walls, tags outside the map or in a wall, ...
    """
    params = params or MapParams()
    world = world or World(path=None, map=Path(metric_map.source or "."))
    where = str(world.path) if world.path else metric_map.source
    world.validate_against(metric_map)
    res = metric_map.resolution
    tags = np.array([metric_map.to_pixel(r.x, r.y) for r in world.rooms], dtype=float).reshape(-1, 2)
    doors = np.array([[*metric_map.to_pixel(d.x, d.y), d.theta, d.width / res] for d in world.doors],
                     dtype=float).reshape(-1, 4)
    objs = np.array([[*metric_map.to_pixel(o.x, o.y), o.theta, o.width / res, o.depth / res] for o in world.objects],
                    dtype=float).reshape(-1, 5)
    core_params = {**metric_map.classify_params(), **params.to_core(res)}
    t0 = time.perf_counter()
    try:
        r = _core.gridmap.build(metric_map.image, metric_map.frame(), tags, doors, objs, automatic,
                                core_params, progress)
    except (ValueError, RuntimeError) as e:  # the core's errors: invalid input (ValueError) or OpenCV
        msg = str(e)
        if msg.startswith("room tag "):
            k = int(msg.split()[2])
            raise KnowbotError(msg, path=where, field=f"rooms[{k}]") from None
        raise KnowbotError(msg, path=metric_map.source) from None
    seconds = {name: float(s) for name, s in r["seconds"]}
    result = _assemble(metric_map, world, r, automatic, seconds)
    result.seconds["total"] = time.perf_counter() - t0
    return result


def _assemble(m: MetricMap, world: World, r: dict, automatic: bool, seconds: dict[str, float]) -> SemanticGridMap:
    res = m.resolution
    theta = float(r["walls"]["theta"])
    ct, st = math.cos(theta), math.sin(theta)
    cell_area = list(r["cells"]["cell_area"])
    cells: list[Cell] = []
    for row, ca in zip(r["cells"]["cells"], cell_area):
        cid, i, j, u0, u1, v0, v1, npx, nf, no, nu = row
        uc, vc = (u0 + u1) / 2, (v0 + v1) / 2
        x, y = m.to_world(uc * ct - vc * st, uc * st + vc * ct)
        n = max(1.0, npx)
        cells.append(Cell(int(cid), int(i), int(j), (float(u0), float(u1), float(v0), float(v1)), x, y,
                          (u1 - u0) * res, (v1 - v0) * res, int(npx), nf / n, no / n, nu / n, int(ca)))
    labels = r["areas"]["labels"]
    areas: list[Area] = []
    tag_areas: dict[int, int] = {}
    for k, t in enumerate(world.rooms):
        c, rw = m.to_pixel(t.x, t.y)
        tag_areas[k] = int(labels[math.floor(rw), math.floor(c)])
    named: dict[int, tuple[str, str]] = {}
    for a in r["areas"]["areas"]:  # areas seeded by a tag carry its name
        if int(a["tag"]) >= 0:
            t = world.rooms[int(a["tag"])]
            named[int(a["id"])] = (t.label, t.concept)
    for k, a_id in tag_areas.items():  # other tags (automatic mode) name the area they fall in
        if a_id and a_id not in named and k not in {int(a["tag"]) for a in r["areas"]["areas"]}:
            named[a_id] = (world.rooms[k].label, world.rooms[k].concept)
    for a in r["areas"]["areas"]:
        aid = int(a["id"])
        label, concept = named.get(aid, (f"area{aid}", "Area"))
        x, y = m.to_world(*a["peak"])
        areas.append(Area(aid, label, concept, aid in named, int(a["pixels"]), a["pixels"] * res * res, x, y))
    objects: list[PlacedObject] = []
    for o, pl in zip(world.objects, r["objects"]):
        cc = int(pl["centre_cell"])
        objects.append(PlacedObject(o.label, o.concept, o.x, o.y, o.theta, o.width, o.depth, o.height, o.colour,
                                    [int(c) for c in pl["cells"]], cc, cells[cc].area if cc >= 0 else 0,
                                    pl["width_sgm"] * res, pl["depth_sgm"] * res, pl["area_sgm"] * res * res))
        for c in pl["cells"]:
            cells[int(c)].objects.append(o.label)
    doors = [DoorInfo(d.label, d.concept, d.x, d.y, d.theta, d.width) for d in world.doors]
    nodes: list[Node] = []
    area_label = {a.id: a.label for a in areas}
    counters: dict[str, int] = {}
    for n in r["graph"]["nodes"]:
        kind = n["kind"]
        x, y = m.to_world(*n["pixel"])
        ids = [a for a in (int(n["area"]), int(n["area_b"])) if a]
        door = world.doors[n["door"]].label if n["door"] >= 0 else None
        if kind == "area":
            name = f"{area_label[ids[0]]}"
        elif kind == "door":
            name = str(door)
        else:
            counters[kind] = counters.get(kind, 0) + 1
            name = f"{kind}{counters[kind]}"
        nodes.append(Node(int(n["id"]), name, kind, x, y, int(n["cell"]), ids, door))
    edges = [Edge(int(e["a"]), int(e["b"]), e["behaviour"], e["length"] * res) for e in r["graph"]["edges"]]
    graph = TopologicalGraph(nodes, edges, {n.areas[0]: n.id for n in nodes if n.kind == "area"})
    w = r["walls"]
    return SemanticGridMap(
        source=m.source, width=m.width, height=m.height, resolution=res, origin=tuple(m.origin),
        classification=dict(r["classification"]), theta=theta, wall_directions=[float(x) for x in w["directions"]],
        walls=[(int(a), float(o), float(v), int(s)) for a, o, v, s in w["lines"]],
        us=[float(x) for x in r["cells"]["us"]], vs=[float(x) for x in r["cells"]["vs"]],
        x_min=float(r["cells"]["x_min"]), y_min=float(r["cells"]["y_min"]), cells=cells,
        connect=[(int(a), int(b), int(wd)) for a, b, wd in r["cells"]["connect"]], areas=areas, objects=objects,
        doors=doors, graph=graph, automatic=automatic, seconds=seconds,
        states=np.ascontiguousarray(r["state"], dtype=np.uint8),
        area_labels=np.ascontiguousarray(labels, dtype=np.uint16))


def _rle_encode(a: np.ndarray) -> dict[str, Any]:
    flat = np.ascontiguousarray(a).ravel()
    if flat.size == 0:
        return {"dtype": str(a.dtype), "runs": []}
    change = np.flatnonzero(np.diff(flat)) + 1
    starts = np.concatenate(([0], change))
    lengths = np.diff(np.concatenate((starts, [flat.size])))
    runs = np.stack([flat[starts].astype(np.int64), lengths]).T.ravel()
    return {"dtype": str(a.dtype), "runs": runs.tolist()}


def _rle_decode(d: dict[str, Any], shape: tuple[int, int], dtype: Any) -> np.ndarray:
    runs = np.asarray(d["runs"], dtype=np.int64).reshape(-1, 2)
    if runs[:, 1].sum() != shape[0] * shape[1]:
        raise ValueError(f"run lengths add up to {runs[:, 1].sum()}, not {shape[0] * shape[1]}")
    return np.repeat(runs[:, 0], runs[:, 1]).astype(dtype).reshape(shape)


def _atomic_write(path: Path, write: Callable[[str], Any], suffix: str = "") -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix)
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, path)
    except Exception:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
