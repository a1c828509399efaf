"""Preference models as heat-map PNGs, like the thesis's Figs. 5.8 and 5.9 (Pillow)."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from knowbot.profile.grid import FREE, OCCUPIED, FloorGrid

# a heat scale: white (nothing) -> yellow -> orange -> red -> dark red
_STOPS = np.array([[255, 255, 255], [255, 237, 160], [254, 178, 76], [240, 59, 32], [128, 0, 38]], dtype=float)


def _heat(v: np.ndarray) -> np.ndarray:
    v = np.clip(v, 0.0, 1.0) * (len(_STOPS) - 1)
    i = np.minimum(v.astype(int), len(_STOPS) - 2)
    f = (v - i)[..., None]
    return _STOPS[i] * (1 - f) + _STOPS[i + 1] * f


def heat_map(grid: FloorGrid, density: np.ndarray | None, *, crop: tuple[float, float, float, float] | None = None,
             objects: Sequence[Any] = (), feedback: Sequence[Any] = (), region: tuple[float, float, float] | None = None,
             target: Any = None, scale: int = 3, title: str = "") -> Image.Image:
    """One panel: the grid (occupied dark, free white), the density over it (a heat scale, normalised to
    its maximum), objects' footprints, feedback poses (green good, red bad), the preferred region (a blue
    circle) and the target (a blue dot). ``crop``: x0, y0, x1, y1 in metres."""
    h, w = grid.shape
    if crop is not None:
        r0, r1, c0, c1 = grid.window(*crop)
    else:
        r0, r1, c0, c1 = 0, h, 0, w
    st = grid.states[r0:r1, c0:c1]
    rgb = np.empty(st.shape + (3,), float)
    rgb[:] = 200.0
    rgb[st == FREE] = 255.0
    rgb[st == OCCUPIED] = 70.0
    if density is not None:
        d = density[r0:r1, c0:c1]
        top = float(d.max())
        if top > 0:
            v = d / top
            hm = _heat(np.sqrt(v))
            m = (v > 1e-3) & (st == FREE)
            rgb[m] = hm[m]
    img = Image.fromarray(rgb.astype(np.uint8), "RGB").resize(((c1 - c0) * scale, (r1 - r0) * scale), Image.NEAREST)
    top_pad = 18 if title else 0
    canvas = Image.new("RGB", (img.width, img.height + top_pad), "white")
    canvas.paste(img, (0, top_pad))
    dr = ImageDraw.Draw(canvas)
    font = ImageFont.load_default()
    res = grid.resolution

    def px(x: float, y: float) -> tuple[float, float]:
        col = (x - grid.origin[0]) / res - c0
        row = h - (y - grid.origin[1]) / res - r0
        return col * scale, row * scale + top_pad

    for o in objects:
        wd, dp = getattr(o, "width", 0.0), getattr(o, "depth", 0.0)
        if wd and dp:
            th = o.theta or 0.0
            ct, s = math.cos(th), math.sin(th)
            pts = [px(o.x + a * dp / 2 * ct - b * wd / 2 * s, o.y + a * dp / 2 * s + b * wd / 2 * ct)
                   for a, b in ((1, 1), (1, -1), (-1, -1), (-1, 1))]
            dr.polygon(pts, outline=(0, 0, 0))
        cx, cy = px(o.x, o.y)
        dr.text((cx + 3, cy + 3), o.concept.lower(), fill=(40, 40, 40), font=font)
    if region is not None:
        cx, cy = px(region[0], region[1])
        r = region[2] / res * scale
        dr.ellipse([cx - r, cy - r, cx + r, cy + r], outline=(30, 90, 220), width=2)
    for f in feedback:
        cx, cy = px(f.x, f.y)
        if f.good:
            dr.ellipse([cx - 3, cy - 3, cx + 3, cy + 3], fill=(20, 160, 40))
        else:
            dr.line([cx - 3, cy - 3, cx + 3, cy + 3], fill=(200, 0, 0), width=2)
            dr.line([cx - 3, cy + 3, cx + 3, cy - 3], fill=(200, 0, 0), width=2)
    if target is not None:
        cx, cy = px(target.x, target.y)
        dr.ellipse([cx - 4, cy - 4, cx + 4, cy + 4], fill=(30, 90, 220))
    if title:
        dr.text((4, 3), title, fill=(0, 0, 0), font=font)
    return canvas


def side_by_side(path: str | Path, panels: Sequence[Image.Image], *, gap: int = 8) -> Path:
    """Writes panels next to each other as one PNG."""
    w = sum(p.width for p in panels) + gap * (len(panels) - 1)
    h = max(p.height for p in panels)
    out = Image.new("RGB", (w, h), "white")
    x = 0
    for p in panels:
        out.paste(p, (x, 0))
        x += p.width + gap
    path = Path(path)
    out.save(path)
    return path
