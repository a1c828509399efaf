"""Re-recognition of tagged objects (thesis §3.3.3, Fig. 3.7): "this is also a plug". The normalised front
views of the instances already known are matched with ORB descriptors and FLANN (LSH), verified by a RANSAC
similarity transform; the best instance of each class and a score come back."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from knowbot import _core
from knowbot.errors import KnowbotError


@dataclass(frozen=True)
class Match:
    """A known instance scored against a view."""
    label: str
    concept: str
    score: float       # geometrically consistent matches / keypoints of the smaller view, 0..1
    inliers: int
    matches: int


@dataclass(frozen=True)
class Recognition:
    """The outcome: the best match (None when no instance passes ``min_score``), the best per class."""
    best: Match | None
    by_concept: dict[str, Match]
    ranked: list[Match]

    @property
    def concept(self) -> str | None:
        return self.best.concept if self.best else None

    def to_dict(self) -> dict[str, Any]:
        return {"best": self.best.__dict__ if self.best else None,
                "by_concept": {k: v.__dict__ for k, v in self.by_concept.items()},
                "ranked": [m.__dict__ for m in self.ranked]}


class InstanceGallery:
    """Known instances and their normalised views.

    Args:
        min_score: a match below this is no recognition.
        features, ratio, min_inliers: ORB keypoints per view, Lowe's ratio, RANSAC inliers needed.

    Example::

        gallery = InstanceGallery()
        gallery.add("plug1", "Plug", first.view)          # TagResult.view of a tagged plug
        r = gallery.recognise(second.view)
        if r.best: print(f"this is also a {r.concept} ({r.best.score:.2f})")
    """

    def __init__(self, min_score: float = 0.08, features: int = 500, ratio: float = 0.8, min_inliers: int = 8) -> None:
        if not 0 <= min_score <= 1:
            raise KnowbotError("min_score must be in [0, 1]", field="min_score")
        self.min_score = min_score
        self._r = _core.perception.Recogniser(int(features), float(ratio), int(min_inliers))
        self.labels: list[tuple[str, str]] = []

    def __len__(self) -> int:
        return len(self.labels)

    @staticmethod
    def _view(view: dict[str, Any] | None) -> tuple[np.ndarray, np.ndarray | None, float]:
        if view is None:
            raise KnowbotError("no normalised view (the tagging did not succeed)", field="view")
        rgb = np.ascontiguousarray(view["rgb"], dtype=np.uint8)
        mask = view.get("mask")
        return rgb, (None if mask is None else np.ascontiguousarray(mask, dtype=np.uint8)), float(view.get("resolution", 0.003))

    def add(self, label: str, concept: str, view: dict[str, Any]) -> None:
        """Adds a known instance with its normalised view (``TagResult.view``)."""
        if not label or not concept:
            raise KnowbotError("a known instance needs a label and a concept", field="label")
        rgb, mask, res = self._view(view)
        self._r.add(label, concept, rgb, mask, res)
        self.labels.append((label, concept))

    def recognise(self, view: dict[str, Any]) -> Recognition:
        """Scores every known instance against the view."""
        rgb, mask, res = self._view(view)
        ranked = [Match(m["label"], m["concept"], float(m["score"]), int(m["inliers"]), int(m["matches"]))
                  for m in self._r.match(rgb, mask, res)]
        by: dict[str, Match] = {}
        for m in ranked:
            if m.concept not in by or m.score > by[m.concept].score:
                by[m.concept] = m
        best = ranked[0] if ranked and ranked[0].score >= self.min_score and ranked[0].score > 0 else None
        return Recognition(best, by, ranked)
