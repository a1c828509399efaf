"""The floor the preference models live on: an occupancy grid in the map frame (thesis §5.2.1: goal
poses are sampled from a model "removing the points occupied by obstacles")."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Iterable

import numpy as np

from knowbot.errors import KnowbotError

FREE, OCCUPIED, UNKNOWN = 0, 1, 2


@dataclass
class FloorGrid:
    """An occupancy grid: per cell 0 free, 1 occupied, 2 unknown; row 0 at the top (image order).

    Attributes:
        states: (H, W) uint8.
        resolution: metres per cell.
        origin: the map-frame (x, y) of the grid's lower-left corner.
        areas: optional (H, W) integer area id per cell (0: none), with ``area_ids`` naming them
            ({"office_a": 3}); a model can then stay inside its target's room.
    """
    states: np.ndarray
    resolution: float
    origin: tuple[float, float] = (0.0, 0.0)
    areas: np.ndarray | None = None
    area_ids: dict[str, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        a = np.asarray(self.states)
        if a.ndim != 2 or a.size == 0:
            raise KnowbotError(f"an occupancy grid is a non-empty 2-D array, not shape {a.shape}", field="states")
        if not (isinstance(self.resolution, (int, float)) and self.resolution > 0 and math.isfinite(self.resolution)):
            raise KnowbotError(f"resolution must be a positive number, not {self.resolution!r}", field="resolution")
        self.states = np.ascontiguousarray(a, dtype=np.uint8)
        if self.areas is not None and np.asarray(self.areas).shape != a.shape:
            raise KnowbotError(f"areas has shape {np.asarray(self.areas).shape}, the grid {a.shape}", field="areas")

    # ---- construction -------------------------------------------------------------------------------
    @classmethod
    def from_metric_map(cls, m: Any) -> FloorGrid:
        """The classified pixels of a :class:`knowbot.maps.MetricMap` (its origin's yaw must be 0)."""
        if abs(m.origin[2]) > 1e-9:
            raise KnowbotError("preference models need a map whose origin has no rotation (yaw 0)", path=m.source,
                               field="origin")
        return cls(m.states, m.resolution, (m.origin[0], m.origin[1]))

    @classmethod
    def from_semantic_map(cls, sgm: Any) -> FloorGrid:
        """A :class:`knowbot.maps.SemanticGridMap`'s pixels and its areas."""
        if abs(sgm.origin[2]) > 1e-9:
            raise KnowbotError("preference models need a map whose origin has no rotation (yaw 0)", path=sgm.source,
                               field="origin")
        return cls(sgm.states, sgm.resolution, (sgm.origin[0], sgm.origin[1]), areas=np.asarray(sgm.area_labels),
                   area_ids={a.label: a.id for a in sgm.areas})

    @property
    def shape(self) -> tuple[int, int]:
        return self.states.shape  # type: ignore[return-value]

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """x0, y0, x1, y1 in metres."""
        h, w = self.shape
        return self.origin[0], self.origin[1], self.origin[0] + w * self.resolution, self.origin[1] + h * self.resolution

    # ---- geometry -------------------------------------------------------------------------------------
    def cell(self, x: float, y: float) -> tuple[int, int] | None:
        """(row, col) of the cell holding a map-frame point, None outside."""
        h, w = self.shape
        c = math.floor((x - self.origin[0]) / self.resolution)
        r = h - 1 - math.floor((y - self.origin[1]) / self.resolution)
        return (r, c) if 0 <= r < h and 0 <= c < w else None

    def centre(self, row: int, col: int) -> tuple[float, float]:
        h = self.shape[0]
        return self.origin[0] + (col + 0.5) * self.resolution, self.origin[1] + (h - row - 0.5) * self.resolution

    def window(self, x0: float, y0: float, x1: float, y1: float) -> tuple[int, int, int, int]:
        """Rows r0:r1 and columns c0:c1 of the cells whose centres may lie in [x0, x1] x [y0, y1],
        clipped to the grid (possibly empty)."""
        h, w = self.shape
        res = self.resolution
        c0 = max(0, math.floor((x0 - self.origin[0]) / res))
        c1 = min(w, math.ceil((x1 - self.origin[0]) / res) + 1)
        r0 = max(0, h - math.ceil((y1 - self.origin[1]) / res) - 1)
        r1 = min(h, h - math.floor((y0 - self.origin[1]) / res))
        return r0, max(r0, r1), c0, max(c0, c1)

    def coords(self, win: tuple[int, int, int, int]) -> tuple[np.ndarray, np.ndarray]:
        """The x (1, n) and y (m, 1) of the cell centres of a window, for broadcasting."""
        r0, r1, c0, c1 = win
        h, res = self.shape[0], self.resolution
        xs = self.origin[0] + (np.arange(c0, c1) + 0.5) * res
        ys = self.origin[1] + (h - np.arange(r0, r1) - 0.5) * res
        return xs[None, :], ys[:, None]

    def free(self, win: tuple[int, int, int, int], *, area: str | None = None, clearance: float = 0.0) -> np.ndarray:
        """Which cells of a window are free (and in ``area`` when the grid has areas, and at least
        ``clearance`` metres from anything not free)."""
        r0, r1, c0, c1 = win
        m = self.states[r0:r1, c0:c1] == FREE
        if area is not None and self.areas is not None and area in self.area_ids:
            m &= self.areas[r0:r1, c0:c1] == self.area_ids[area]
        if clearance > 0:
            from scipy.ndimage import distance_transform_edt

            k = int(math.ceil(clearance / self.resolution)) + 1
            R0, R1 = max(0, r0 - k), min(self.shape[0], r1 + k)
            C0, C1 = max(0, c0 - k), min(self.shape[1], c1 + k)
            d = distance_transform_edt(self.states[R0:R1, C0:C1] == FREE) * self.resolution
            m &= d[r0 - R0:r1 - R0, c0 - C0:c1 - C0] >= clearance
        return m

    def area_of(self, x: float, y: float) -> str | None:
        """The area holding a point, when the grid has areas."""
        rc = self.cell(x, y)
        if rc is None or self.areas is None:
            return None
        aid = int(self.areas[rc])
        return next((n for n, i in self.area_ids.items() if i == aid), None)

    def with_footprints(self, objects: Iterable[Any]) -> FloorGrid:
        """A copy with the footprints of objects (x, y, theta, width, depth; ``theta`` their front)
        marked occupied: the robot cannot stand in a desk."""
        st = self.states.copy()
        for o in objects:
            w, d = getattr(o, "width", None), getattr(o, "depth", None)
            if not w or not d:
                continue
            th = o.theta or 0.0
            half = 0.5 * math.hypot(w, d)
            win = self.window(o.x - half, o.y - half, o.x + half, o.y + half)
            xs, ys = self.coords(win)
            dx, dy = xs - o.x, ys - o.y
            along = dx * math.cos(th) + dy * math.sin(th)  # depth: along the front normal
            across = -dx * math.sin(th) + dy * math.cos(th)
            inside = (np.abs(along) <= d / 2) & (np.abs(across) <= w / 2)
            r0, r1, c0, c1 = win
            st[r0:r1, c0:c1][inside] = OCCUPIED
        return FloorGrid(st, self.resolution, self.origin, self.areas, dict(self.area_ids))
