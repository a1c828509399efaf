"""A small line chart in PNG with Pillow (the experiments' plots; no plotting library needed)."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Sequence

from PIL import Image, ImageDraw, ImageFont

COLOURS = [(31, 119, 180), (214, 39, 40), (44, 160, 44), (255, 127, 14), (148, 103, 189), (140, 86, 75)]


def line_chart(path: str | Path, series: dict[str, tuple[Sequence[float], Sequence[float]]], *, title: str,
               xlabel: str, ylabel: str, size: tuple[int, int] = (900, 560),
               hlines: dict[str, float] | None = None) -> Path:
    """Draws named (x, y) series as lines with markers, optional labelled horizontal lines; writes PNG."""
    w, h = size
    left, right, top, bottom = 80, 230, 50, 60
    img = Image.new("RGB", size, "white")
    d = ImageDraw.Draw(img)
    font = ImageFont.load_default()
    xs = [x for s in series.values() for x in s[0]]
    ys = [y for s in series.values() for y in s[1]] + list((hlines or {}).values())
    x0, x1 = min(xs), max(xs)
    y0, y1 = 0.0, max(ys) * 1.08 if ys and max(ys) > 0 else 1.0
    x1 = x1 if x1 > x0 else x0 + 1

    def px(x: float, y: float) -> tuple[float, float]:
        return (left + (x - x0) / (x1 - x0) * (w - left - right), h - bottom - (y - y0) / (y1 - y0) * (h - top - bottom))

    d.rectangle([left, top, w - right, h - bottom], outline="black")
    step = _nice_step((y1 - y0) / 6)
    yv = 0.0
    while yv <= y1 + 1e-9:
        _, yy = px(x0, yv)
        d.line([left - 4, yy, left, yy], fill="black")
        d.text((left - 40, yy - 6), f"{yv:g}", fill="black", font=font)
        yv += step
    step = _nice_step((x1 - x0) / 6)
    xv = math.ceil(x0 / step) * step
    while xv <= x1 + 1e-9:
        xx, _ = px(xv, y0)
        d.line([xx, h - bottom, xx, h - bottom + 4], fill="black")
        d.text((xx - 8, h - bottom + 8), f"{xv:g}", fill="black", font=font)
        xv += step
    d.text((w / 2 - 3 * len(title), 15), title, fill="black", font=font)
    d.text(((left + w - right) / 2 - 3 * len(xlabel), h - 25), xlabel, fill="black", font=font)
    d.text((8, top - 25), ylabel, fill="black", font=font)
    for k, (name, (sx, sy)) in enumerate(series.items()):
        c = COLOURS[k % len(COLOURS)]
        pts = [px(x, y) for x, y in zip(sx, sy)]
        if len(pts) > 1:
            d.line(pts, fill=c, width=2)
        for p in pts:
            d.ellipse([p[0] - 2, p[1] - 2, p[0] + 2, p[1] + 2], fill=c)
        ly = top + 10 + 18 * k
        d.line([w - right + 12, ly + 6, w - right + 32, ly + 6], fill=c, width=3)
        d.text((w - right + 38, ly), name, fill="black", font=font)
    for name, yv in (hlines or {}).items():
        _, yy = px(x0, yv)
        for xx in range(left, w - right, 10):
            d.line([xx, yy, xx + 5, yy], fill=(120, 120, 120))
        d.text((left + 5, yy - 14), name, fill=(90, 90, 90), font=font)
    path = Path(path)
    img.save(path)
    return path


def _nice_step(raw: float) -> float:
    """1, 2 or 5 times a power of ten, at least raw."""
    if raw <= 0:
        return 1.0
    p = 10 ** math.floor(math.log10(raw))
    for m in (1, 2, 5, 10):
        if m * p >= raw:
            return m * p
    return 10 * p
