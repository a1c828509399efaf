"""The instance signature: what the robot memorises about a tagged object (thesis §3.3.1), ready for the
knowledge base."""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from knowbot.errors import KnowbotError


@dataclass
class InstanceSignature:
    """A tagged object instance.

    Attributes:
        label, concept: the name the user gave and its class, when known (``None`` until named).
        x, y: the object's centre in the map frame, metres.
        theta: its front's bearing (outward normal) in the map frame, radians.
        width, height, depth: W across the front, H vertical, D along the front's normal, metres, measured after
            rotating the cloud by pi/2 - theta about the vertical. D is the extent seen; when only the front is
            seen (``depth_observed`` false) it is the gap to the wall behind the object, else W (at most 1.2 m).
        colour: one of red, orange, yellow, green, blue, purple, brown, black, white, grey.
        mask: (H, W) bool, the object's pixels in the input frame.
        points: 3-D points in the object.
        dot: the laser dot's pixel (row, col), 0-based, sub-pixel.
        z: height of the centre above the floor, metres.
        colour_share: share of the object's pixels that have ``colour``.
        theta_source: ``"normal"`` (the surface at the dot), ``"view"`` (a top face: towards the robot) or
            ``"axis"`` (a cylinder: from its axis towards the dot).
        shape: ``"box"`` or ``"cylinder"`` (a circular horizontal profile: centre and D from the circle).
        depth_observed: whether D was seen (a side, or the curve of a cylinder) rather than assumed.
    """
    label: str | None
    concept: str | None
    x: float
    y: float
    theta: float
    width: float
    height: float
    depth: float
    colour: str
    mask: np.ndarray = field(repr=False)
    points: int
    dot: tuple[float, float]
    z: float = 0.0
    colour_share: float = 0.0
    theta_source: str = "normal"
    shape: str = "box"
    depth_observed: bool = True

    def to_dict(self, *, mask: bool = False) -> dict[str, Any]:
        """A JSON-ready dict; the mask as its pixel count and bounding box (or the full 0/1 rows with mask=True)."""
        rows, cols = np.nonzero(self.mask)
        d: dict[str, Any] = {
            "label": self.label, "concept": self.concept,
            "x": round(self.x, 4), "y": round(self.y, 4), "theta": round(self.theta, 4),
            "width": round(self.width, 4), "height": round(self.height, 4), "depth": round(self.depth, 4),
            "z": round(self.z, 4), "colour": self.colour, "colour_share": round(self.colour_share, 3),
            "theta_source": self.theta_source, "shape": self.shape, "depth_observed": self.depth_observed,
            "points": self.points,
            "dot": [round(self.dot[0], 2), round(self.dot[1], 2)],
            "mask": {"height": int(self.mask.shape[0]), "width": int(self.mask.shape[1]), "pixels": int(rows.size),
                     "bbox": ([int(rows.min()), int(cols.min()), int(rows.max()), int(cols.max())]
                              if rows.size else None)},
        }
        if mask:
            d["mask"]["rows"] = self.mask.astype(np.uint8).tolist()
        return d

    def named(self, label: str, concept: str | None = None) -> "InstanceSignature":
        """The same signature with a label (and class)."""
        if not isinstance(label, str) or not label.strip():
            raise KnowbotError("a label must be a non-empty string", field="label")
        return InstanceSignature(label, concept if concept is not None else self.concept, self.x, self.y, self.theta,
                                 self.width, self.height, self.depth, self.colour, self.mask, self.points, self.dot,
                                 self.z, self.colour_share, self.theta_source, self.shape, self.depth_observed)

    def with_typical_size(self, width: Sequence[float] | None, depth: Sequence[float] | None) -> "InstanceSignature":
        """The signature completed by its class's typical size ([min, max] of W and D, from the knowledge base).

        One view of an object often misses its depth: a top or side seen at a grazing angle gives too short a
        D, and an object seen only from the front has none (D is then the gap to a wall, or W: at most an
        upper bound). Once the user has named the object, its class says more: an unseen D is kept between
        Dmin and the class's mean depth (the middle of [Dmin, Dmax], the expected value when nothing else is
        known; a gap shorter than Dmin is another surface, not this object's back); a seen D shorter than
        Dmin (with a W that fits the class, so the face seen is the front) is extended to Dmin. The centre moves along the front's normal, away from the face
        seen, by half the change. Without a range (``None``) or when D already fits, the signature is
        returned unchanged.
        """
        if depth is None or len(depth) != 2 or depth[0] is None or depth[1] is None:
            return self
        dmin, dmax = float(depth[0]), float(depth[1])
        if self.shape != "box" or not 0 <= dmin <= dmax:
            return self
        if self.depth_observed:
            fits_w = (width is None or len(width) != 2 or width[0] is None
                      or 0.8 * float(width[0]) <= self.width <= 1.25 * float(width[1]))
            d = max(self.depth, dmin) if fits_w else self.depth
        else:
            d = min(max(self.depth, dmin), (dmin + dmax) / 2)
        return self.with_depth(d)

    def with_depth(self, depth: float) -> "InstanceSignature":
        """The same object with depth D, its front face where it was seen: the centre moves along the
        front's normal by half the change (the same signature when D does not change)."""
        d = float(depth)
        if not d >= 0 or abs(d - self.depth) < 1e-9:
            return self
        shift = (d - self.depth) / 2
        c, s = math.cos(self.theta), math.sin(self.theta)
        return dataclasses.replace(self, x=self.x - c * shift, y=self.y - s * shift, depth=d)

    def as_world_object(self):
        """The object as a :class:`knowbot.world.WorldObject` (the map layer's object entry).

        Raises:
            KnowbotError: the signature has no label or concept yet.
        """
        from knowbot.world import WorldObject

        if not self.label or not self.concept:
            raise KnowbotError("name the object first (label and concept) to place it in the world", field="label")
        return WorldObject(self.label, self.concept, self.x, self.y, self.theta, self.width, self.depth, self.height,
                           self.colour)
