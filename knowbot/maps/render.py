"""A picture of the semantic map: occupancy, area colours, cell borders, objects and the graph."""
from __future__ import annotations

import colorsys
from typing import TYPE_CHECKING

import numpy as np
from PIL import Image, ImageDraw, ImageFont

if TYPE_CHECKING:
    from knowbot.maps.semantic import SemanticGridMap

NODE_COLOURS = {"area": (30, 90, 220), "door": (200, 30, 30), "passage": (230, 130, 0), "entrance": (20, 150, 60)}


def area_palette(n: int) -> np.ndarray:
    """n + 1 RGB colours (index 0 unused), well spread in hue, pastel."""
    pal = np.zeros((n + 1, 3), dtype=np.uint8)
    for k in range(1, n + 1):
        h = (k * 0.618033988749895) % 1.0
        pal[k] = [int(255 * v) for v in colorsys.hsv_to_rgb(h, 0.35, 0.98)]
    return pal


def render_semantic_map(m: SemanticGridMap, *, min_width: int = 1200, cells: bool = True,
                        graph: bool = True) -> Image.Image:
    """Renders the map; small maps are scaled up (nearest) to at least ``min_width`` pixels."""
    scale = max(1, int(np.ceil(min_width / max(1, m.width))))
    rgb = np.empty((m.height, m.width, 3), dtype=np.uint8)
    rgb[m.states == 0] = (255, 255, 255)
    rgb[m.states == 1] = (20, 20, 20)
    rgb[m.states == 2] = (185, 185, 195)
    labels = m.area_labels.astype(np.int64)
    pal = area_palette(int(labels.max()) if labels.size else 0)
    inside = labels > 0
    rgb[inside] = pal[labels[inside]]
    img = np.repeat(np.repeat(rgb, scale, axis=0), scale, axis=1)
    if cells:
        pc = m.pixel_cells()
        edge = np.zeros_like(pc, dtype=bool)
        edge[:, 1:] |= pc[:, 1:] != pc[:, :-1]
        edge[1:, :] |= pc[1:, :] != pc[:-1, :]
        big = np.repeat(np.repeat(edge, scale, axis=0), scale, axis=1)
        if scale > 1:  # a thin line on the cell border rather than a whole magnified pixel
            mask = np.zeros_like(big)
            mask[::scale, :] = True
            mask[:, ::scale] = True
            big &= mask
        img[big] = (img[big] * 0.55).astype(np.uint8)
    out = Image.fromarray(img, "RGB")
    draw = ImageDraw.Draw(out)
    font = ImageFont.load_default()

    def px(x: float, y: float) -> tuple[float, float]:
        c, r = m.to_pixel(x, y)
        return c * scale, r * scale

    for o in m.objects:
        for cid in o.cells:
            pts = [(c * scale, r * scale) for c, r in m.cell_corners(cid)]
            draw.polygon(pts, outline=(160, 0, 160))
        x, y = px(o.x, o.y)
        draw.ellipse([x - 3, y - 3, x + 3, y + 3], fill=(160, 0, 160))
        draw.text((x + 4, y - 6), o.label, fill=(110, 0, 110), font=font)
    if graph:
        for e in m.graph.edges:
            a, b = m.graph.nodes[e.a], m.graph.nodes[e.b]
            draw.line([px(a.x, a.y), px(b.x, b.y)], fill=(60, 60, 60), width=1)
        for n in m.graph.nodes:
            x, y = px(n.x, n.y)
            r = 5 if n.kind == "area" else 3
            draw.ellipse([x - r, y - r, x + r, y + r], fill=NODE_COLOURS.get(n.kind, (0, 0, 0)))
    for a in m.areas:
        x, y = px(a.x, a.y)
        draw.text((x + 6, y + 2), a.label, fill=(0, 0, 0), font=font)
    return out
