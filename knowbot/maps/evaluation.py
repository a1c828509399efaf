"""Room segmentation quality against a ground truth, as in the ipa room segmentation evaluation.

Ground truth: a ``*_gt_segmentation.png`` whose rooms are the connected components (8-connectivity) of
pixels brighter than 250, components of ``min_size`` pixels or less dropped. Precision is the mean over
predicted segments of |segment ∩ best room| / |segment| (best room: the one it overlaps most); recall is
the mean over rooms of |room ∩ best segment| / |room|. Segments of ``min_size`` pixels or less are dropped.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import ndimage

from knowbot import _core
from knowbot.errors import KnowbotError


@dataclass(frozen=True)
class SegmentationScore:
    precision: float
    recall: float
    segments: int
    rooms: int


def ground_truth_rooms(path: str | Path, min_size: int = 100) -> np.ndarray:
    """Room labels (H, W) int32 of a ground-truth image: 0 outside rooms, 1..N rooms."""
    try:
        grey, _ = _core.gridmap.read_gray_image(str(path))
    except ValueError as e:
        raise KnowbotError(str(e), path=str(path)) from None
    labels, n = ndimage.label(grey > 250, structure=np.ones((3, 3), dtype=bool))
    sizes = np.bincount(labels.ravel(), minlength=n + 1)
    keep = sizes > min_size
    keep[0] = False
    remap = np.zeros(n + 1, dtype=np.int32)
    remap[keep] = np.arange(1, int(keep.sum()) + 1, dtype=np.int32)
    return remap[labels]


def score_segmentation(predicted: np.ndarray, truth: np.ndarray, min_size: int = 100) -> SegmentationScore:
    """Precision and recall of a label image (0 = no segment) against ground-truth room labels."""
    if predicted.shape != truth.shape:
        raise KnowbotError(f"segmentation {predicted.shape} and ground truth {truth.shape} differ in size")
    p = predicted.astype(np.int64).ravel()
    t = truth.astype(np.int64).ravel()
    np_, nt = int(p.max()) + 1, int(t.max()) + 1
    psize = np.bincount(p, minlength=np_)
    tsize = np.bincount(t, minlength=nt)
    both = (p > 0) & (t > 0)
    inter = np.bincount(p[both] * nt + t[both], minlength=np_ * nt).reshape(np_, nt)
    segs = [k for k in range(1, np_) if psize[k] > min_size]
    rooms = [k for k in range(1, nt) if tsize[k] > min_size]
    prec = [inter[k, 1:].max() / psize[k] if nt > 1 else 0.0 for k in segs]
    rec = [inter[1:, k].max() / tsize[k] if np_ > 1 else 0.0 for k in rooms]
    return SegmentationScore(float(np.mean(prec)) if prec else 0.0, float(np.mean(rec)) if rec else 0.0,
                             len(segs), len(rooms))


def room_tags(truth: np.ndarray, free: np.ndarray) -> list[tuple[float, float]]:
    """One tag per ground-truth room, (col, row) pixel coordinates: the room's most open free pixel, where
    a person giving the tour would stand to name it."""
    tags = []
    for k in range(1, int(truth.max()) + 1):
        room = (truth == k) & free
        if not room.any():
            continue
        d = ndimage.distance_transform_edt(room)
        r, c = np.unravel_index(int(np.argmax(d)), d.shape)
        tags.append((c + 0.5, r + 0.5))
    return tags
