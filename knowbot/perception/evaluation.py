"""Measures and helpers for evaluating the perception pipeline (the experiments and the tests use them)."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from knowbot.errors import KnowbotError


@dataclass(frozen=True)
class SegmentationScore:
    """Thesis §3.6.1: DR = TP / (TP + FN), FAR = FP / (TP + FP), over pixels with depth."""
    dr: float
    far: float
    tp: int
    fn: int
    fp: int


def segmentation_score(mask: np.ndarray, truth: np.ndarray, valid: np.ndarray | None = None) -> SegmentationScore:
    """Scores a predicted object mask against the true one; ``valid`` (pixels with depth) limits both."""
    mask = np.asarray(mask, dtype=bool)
    truth = np.asarray(truth, dtype=bool)
    if mask.shape != truth.shape:
        raise KnowbotError(f"mask {mask.shape} and truth {truth.shape} differ in shape", field="mask")
    if valid is not None:
        valid = np.asarray(valid, dtype=bool)
        mask, truth = mask & valid, truth & valid
    tp = int((mask & truth).sum())
    fn = int((~mask & truth).sum())
    fp = int((mask & ~truth).sum())
    return SegmentationScore(tp / (tp + fn) if tp + fn else 0.0, fp / (tp + fp) if tp + fp else 0.0, tp, fn, fp)


def interior_pixel(mask: np.ndarray) -> tuple[int, int]:
    """The pixel of a mask farthest from its border: where a user would put the dot on the object."""
    m = np.asarray(mask, dtype=bool)
    if not m.any():
        raise KnowbotError("empty mask: no pixel to point at", field="mask")
    d = ndimage.distance_transform_edt(np.pad(m, 1))[1:-1, 1:-1]
    r, c = np.unravel_index(int(np.argmax(d)), d.shape)
    return int(r), int(c)


def jittered(rgb: np.ndarray, rng: np.random.Generator, shift: float = 1.0, sigma: float = 2.5,
             gain: float = 0.02) -> np.ndarray:
    """A noisy, slightly shifted copy of a frame: sub-pixel translation up to ``shift`` px, Gaussian noise,
    a global brightness change up to ``gain`` (a camera that is still but not perfectly so)."""
    dy, dx = rng.uniform(-shift, shift, 2)
    moved = _shift_bilinear(rgb.astype(np.float32), float(dy), float(dx))
    out = moved * (1 + rng.uniform(-gain, gain)) + rng.normal(0, sigma, rgb.shape).astype(np.float32)
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)


def _shift_bilinear(img: np.ndarray, dy: float, dx: float) -> np.ndarray:
    """The image moved by (dy, dx) pixels, bilinear, edges repeated (out[r, c] = img[r - dy, c - dx])."""
    h, w = img.shape[:2]
    pad = int(math.ceil(max(abs(dy), abs(dx)))) + 1
    p = np.pad(img, ((pad, pad), (pad, pad), (0, 0)), mode="edge")
    y, x = -dy, -dx
    iy, ix = int(math.floor(y)), int(math.floor(x))
    fy, fx = y - iy, x - ix

    def at(oy: int, ox: int) -> np.ndarray:
        return p[pad + oy:pad + oy + h, pad + ox:pad + ox + w]

    return ((1 - fy) * ((1 - fx) * at(iy, ix) + fx * at(iy, ix + 1))
            + fy * ((1 - fx) * at(iy + 1, ix) + fx * at(iy + 1, ix + 1)))


def random_dot_style(rng: np.random.Generator) -> dict:
    """A laser dot as cameras see them: red or green, 1.2-3 px spread, brightness 1-3 (the core saturates)."""
    return {"colour": "red" if rng.random() < 0.5 else "green", "radius": float(rng.uniform(1.2, 3.0)),
            "brightness": float(rng.uniform(1.0, 3.0))}


def distance_bins(errors: list[float], bins: tuple[float, ...] = (0.1, 0.2, 0.3, 0.4, 0.5)) -> dict[float, float]:
    """Share of errors within each threshold (errors of failed estimates are inf)."""
    n = len(errors)
    return {b: (sum(1 for e in errors if e <= b) / n if n else 0.0) for b in bins}


def angle_error(a: float, b: float) -> float:
    """|a - b| wrapped into [0, pi]."""
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi)
