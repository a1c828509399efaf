"""Context-Dependent Spatial Regions (thesis §5.2.1): where a user likes the robot to be for a task.

A default probability density DPD(x | r) per spatial relation r (near, next to, far, in front of,
behind, left, right) around the task's reference, over the map frame; the user's Boolean feedback on
each pose reached; two Gaussian mixtures, GMM_good and GMM_bad, with one component per feedback at its
pose, a fixed covariance and weights 1/N (N: the feedback of that model); and their combination, eq. 5.3:

    p(x | r, λ_good, λ_bad) = DPD(x | r) · [GMM_good(x | λ_good) − GMM_bad(x | λ_bad)]

with the negative parts clipped to zero and the result renormalised over the free cells. Goal poses
are sampled from it, never in an occupied cell.

Before any good feedback GMM_good is empty, and eq. 5.3 as written would be zero everywhere: until the
first good feedback the good term is the constant height of one component (1 / (2πσ²N)), as if every
pose had been liked once, so each bad feedback carves a hole into the default where it was given
(the thesis's Fig. 5.8b: the default after two negative feedback). When the bracket is zero wherever
the default is not (bad feedback all over), the model falls back on that rule, then on the default
itself, and says so in ``status``.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any, Sequence

import numpy as np

from knowbot.errors import KnowbotError
from knowbot.profile.grid import FloorGrid

RELATIONS = ("near", "next_to", "far", "front", "behind", "left", "right")
# the direction of each directional relation from the reference's front (knowbot.kb spatial.pl: rotating
# clockwise, left is theta - pi/2: the left of a person standing in front of the object, facing it)
DIRECTION = {"front": 0.0, "left": -math.pi / 2, "behind": math.pi, "right": math.pi / 2}


@dataclass(frozen=True)
class DensityParams:
    """The default densities (metres, degrees). near: a ring at ``near_distance`` (spread
    ``near_spread``) within ``t_near``; next to: a ring at ``next_distance`` within ``t_next``; far: rising
    past ``t_near``; front / behind / left / right: the near ring within ``t_direction``, times a Gaussian
    in the angle around the direction (spread ``cone_deg`` / 2, nothing beyond ``cone_deg``)."""
    near_distance: float = 1.0
    near_spread: float = 0.45
    t_near: float = 2.5
    next_distance: float = 0.5
    next_spread: float = 0.25
    t_next: float = 1.0
    far_spread: float = 0.3
    t_direction: float = 3.0
    cone_deg: float = 45.0

    def reach(self, relation: str) -> float | None:
        """How far from the reference the default has mass (None: everywhere)."""
        return {"near": self.t_near, "next_to": self.t_next, "far": None}.get(relation, self.t_direction)


@dataclass(frozen=True)
class Target:
    """The reference of a task's spatial relation (the person to deliver to): label, position, front
    (None when it has none)."""
    label: str
    x: float
    y: float
    theta: float | None = None


@dataclass(frozen=True)
class Feedback:
    """A Boolean feedback on the pose (x, y) the robot reached."""
    x: float
    y: float
    good: bool


def default_density(relation: str, target: Target, xs: np.ndarray, ys: np.ndarray,
                    params: DensityParams = DensityParams()) -> np.ndarray:
    """DPD(x | r) at the cell centres (xs (1, n), ys (m, 1)), unnormalised.
    \\raises KnowbotError: an unknown relation, a directional one for a reference without a front."""
    if relation not in RELATIONS:
        raise KnowbotError(f"no default density for {relation!r} (relations: {', '.join(RELATIONS)})", field="relation")
    if relation == "far":  # 1 (to 1e-8) beyond t_near + 18 spreads: computed only inside that box
        r = params.t_near + 18 * params.far_spread
        out = np.ones((ys.shape[0], xs.shape[1]))
        ci = np.nonzero(np.abs(xs[0] - target.x) <= r)[0]
        ri = np.nonzero(np.abs(ys[:, 0] - target.y) <= r)[0]
        if ci.size and ri.size:
            sx, sy = xs[:, ci[0]:ci[-1] + 1], ys[ri[0]:ri[-1] + 1, :]
            d = np.hypot(sx - target.x, sy - target.y)
            out[ri[0]:ri[-1] + 1, ci[0]:ci[-1] + 1] = 1.0 / (1.0 + np.exp(np.minimum(-(d - params.t_near)
                                                                                  / params.far_spread, 50.0)))
        return out
    dx, dy = xs - target.x, ys - target.y
    d = np.hypot(dx, dy)
    if relation == "near":
        return np.where(d < params.t_near, np.exp(-0.5 * ((d - params.near_distance) / params.near_spread) ** 2), 0.0)
    if relation == "next_to":
        return np.where(d < params.t_next, np.exp(-0.5 * ((d - params.next_distance) / params.next_spread) ** 2), 0.0)
    if target.theta is None:
        raise KnowbotError(f"{target.label} has no front: '{relation}' needs one (use near)", field="relation")
    cone = math.radians(params.cone_deg)
    phi = _wrap(np.arctan2(dy, dx) - (target.theta + DIRECTION[relation]))
    ring = np.exp(-0.5 * ((d - params.near_distance) / params.near_spread) ** 2)
    ang = np.exp(-0.5 * (phi / (cone / 2)) ** 2)
    return np.where((d < params.t_direction) & (np.abs(phi) <= cone) & (d > 1e-9), ring * ang, 0.0)


def _wrap(a: Any) -> Any:
    """Angles to [-pi, pi)."""
    return a - (2 * np.pi) * np.floor((a + np.pi) / (2 * np.pi))


@dataclass
class DensityMap:
    """A model evaluated on a grid: the window (rows r0:r1, cols c0:c1) and the normalised
    probability of each of its cells (zero on occupied cells), and how it was made (``status``:
    ``default``, ``feedback``, ``no good feedback yet``, ``fallback``, ``exhausted``)."""
    grid: FloorGrid
    window: tuple[int, int, int, int]
    p: np.ndarray
    status: str
    _cdf: np.ndarray | None = field(default=None, repr=False)

    def sample(self, rng: np.random.Generator, n: int = 1, target: Target | None = None) -> np.ndarray:
        """n poses (x, y, theta) drawn from the density, each uniform inside its cell, facing the
        target when given (theta 0 otherwise)."""
        if self._cdf is None:
            self._cdf = np.cumsum(self.p.ravel())
        cdf = self._cdf
        k = np.searchsorted(cdf, rng.random(n) * cdf[-1], side="right")
        k = np.minimum(k, cdf.size - 1)
        w = self.p.shape[1]
        rows, cols = self.window[0] + k // w, self.window[2] + k % w
        res, h = self.grid.resolution, self.grid.shape[0]
        x = self.grid.origin[0] + (cols + rng.random(n)) * res
        y = self.grid.origin[1] + (h - rows - rng.random(n)) * res
        th = np.zeros(n) if target is None else np.arctan2(target.y - y, target.x - x)
        return np.stack([x, y, th], axis=1)

    def best(self) -> tuple[float, float]:
        """The centre of the most probable cell."""
        k = int(np.argmax(self.p))
        r, c = divmod(k, self.p.shape[1])
        return self.grid.centre(self.window[0] + r, self.window[2] + c)

    def mass(self, inside: Any) -> float:
        """The probability of the cells whose centres satisfy ``inside(xs, ys) -> bool array``."""
        xs, ys = self.grid.coords(self.window)
        return float(self.p[np.broadcast_to(inside(xs, ys), self.p.shape)].sum())

    def full(self) -> np.ndarray:
        """The density on the whole grid (H, W)."""
        out = np.zeros(self.grid.shape)
        r0, r1, c0, c1 = self.window
        out[r0:r1, c0:c1] = self.p
        return out


@dataclass
class PreferenceModel:
    """A user's Context-Dependent Spatial Region for one task and parameter (thesis §5.2.1).

    Args:
        relation: the spatial relation of the task ("near" the person).
        target: its reference.
        sigma: the fixed standard deviation (metres) of every feedback component (covariance σ²I).
        feedback: the Boolean feedback so far, in order.
        prior: the transferred default (a :class:`~knowbot.profile.transfer.TransferredPrior`): the
            model's default is then DPD(x | r) times it, mixed with ``prior.floor`` of DPD(x | r) itself;
            None for the relation's default.
        area: keep the model inside this area of the grid (the target's room), when the grid has areas.
        params: the default densities.
        clearance: keep sampled poses this far (metres) from anything not free.

    Example::

        m = PreferenceModel("near", Target("luca", 3.0, 2.0))
        pose = m.sample(grid, rng)[0]
        m.add_feedback(pose[0], pose[1], good=False)
    """
    relation: str
    target: Target
    sigma: float = 0.1
    feedback: list[Feedback] = field(default_factory=list)
    prior: Any = None
    area: str | None = None
    params: DensityParams = field(default_factory=DensityParams)
    clearance: float = 0.0

    def __post_init__(self) -> None:
        if self.relation not in RELATIONS:
            raise KnowbotError(f"no default density for {self.relation!r} (relations: {', '.join(RELATIONS)})",
                               field="relation")
        if not (isinstance(self.sigma, (int, float)) and self.sigma > 0 and math.isfinite(self.sigma)):
            raise KnowbotError(f"sigma must be a positive number of metres, not {self.sigma!r}", field="sigma")

    def add_feedback(self, x: float, y: float, good: bool) -> PreferenceModel:
        """Records one Boolean feedback on the pose reached; returns self."""
        for v, n in ((x, "x"), (y, "y")):
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)) or not math.isfinite(v):
                raise KnowbotError(f"must be a finite number, not {v!r}", field=n)
        self.feedback.append(Feedback(float(x), float(y), bool(good)))
        return self

    @property
    def n_good(self) -> int:
        return sum(f.good for f in self.feedback)

    @property
    def n_bad(self) -> int:
        return sum(not f.good for f in self.feedback)

    def window(self, grid: FloorGrid) -> tuple[int, int, int, int]:
        reach = self.params.reach(self.relation)
        if reach is None:
            h, w = grid.shape
            return 0, h, 0, w
        t = self.target
        return grid.window(t.x - reach, t.y - reach, t.x + reach, t.y + reach)

    def default(self, grid: FloorGrid, win: tuple[int, int, int, int] | None = None) -> np.ndarray:
        """The default of this model on a window: DPD(x | r), times the transferred prior if any."""
        win = win or self.window(grid)
        xs, ys = grid.coords(win)
        d = np.broadcast_to(default_density(self.relation, self.target, xs, ys, self.params),
                            (win[1] - win[0], win[3] - win[2]))
        if self.prior is not None:
            t = d * self.prior.factor(xs, ys)
            sd, st = d.sum(), t.sum()
            if st > 0 and sd > 0:
                d = (1 - self.prior.floor) * t / st + self.prior.floor * d / sd
        return d

    def density(self, grid: FloorGrid) -> DensityMap:
        """Eq. 5.3 on a grid. \raises KnowbotError: no free cell where the default has mass (a room
        with no free space)."""
        win = self.window(grid)
        n = len(self.feedback)
        goods = [f for f in self.feedback if f.good]
        bads = [f for f in self.feedback if not f.good]
        full = None
        if goods:
            # GMM_good is zero beyond 4 sigma of its poses: eq. 5.3 has no mass outside their box
            rad = 4 * self.sigma
            sub = grid.window(min(f.x for f in goods) - rad, min(f.y for f in goods) - rad,
                              max(f.x for f in goods) + rad, max(f.y for f in goods) + rad)
            sub = (max(sub[0], win[0]), min(sub[1], win[1]), max(sub[2], win[2]), min(sub[3], win[3]))
            if sub[0] < sub[1] and sub[2] < sub[3]:
                if self.prior is None:  # the default is local: only the box is needed
                    b = self.default(grid, sub) * grid.free(sub, area=self.area, clearance=self.clearance)
                else:  # the transferred default is normalised over the whole window
                    full = self.default(grid, win) * grid.free(win, area=self.area, clearance=self.clearance)
                    b = full[sub[0] - win[0]:sub[1] - win[0], sub[2] - win[2]:sub[3] - win[2]]
                xs, ys = grid.coords(sub)
                g = self._mixture(grid, sub, xs, ys, goods, n) - self._mixture(grid, sub, xs, ys, bads, n)
                p = b * np.clip(g, 0.0, None)
                s = p.sum()
                if s > 0:
                    return DensityMap(grid, sub, p / s, "feedback")
        base = full if full is not None else self.default(grid, win) * grid.free(win, area=self.area,
                                                                                 clearance=self.clearance)
        total = base.sum()
        if total <= 0:
            where = f" in {self.area}" if self.area else ""
            raise KnowbotError(f"no free cell{where} where the robot could be {self.relation.replace('_', ' ')} "
                               f"{self.target.label}: the room has no free space there", field="grid")
        if n == 0:
            return DensityMap(grid, win, base / total, "default")
        xs, ys = grid.coords(win)
        flat = 1.0 / (2 * math.pi * self.sigma ** 2 * n)  # one component's height, weight 1/N
        p = base * np.clip(flat - self._mixture(grid, win, xs, ys, bads, n), 0.0, None)
        s = p.sum()
        if s > 0:
            return DensityMap(grid, win, p / s, "fallback" if goods else "no good feedback yet")
        return DensityMap(grid, win, base / total, "exhausted")

    def _mixture(self, grid: FloorGrid, win: tuple[int, int, int, int], xs: np.ndarray, ys: np.ndarray,
                 fs: Sequence[Feedback], n: int) -> np.ndarray:
        """Σ_i (1/N) g(x | p_i, σ²I) on the window, each component within 4σ of its pose."""
        out = np.zeros((win[1] - win[0], win[3] - win[2]))
        if not fs:
            return out
        s2 = self.sigma ** 2
        c = 1.0 / (2 * math.pi * s2 * n)
        rad = 4 * self.sigma
        res = grid.resolution
        x0, y1 = xs[0, 0], ys[0, 0]
        for f in fs:
            ca = max(0, int(math.floor((f.x - rad - x0) / res)))
            cb = min(out.shape[1], int(math.ceil((f.x + rad - x0) / res)) + 1)
            ra = max(0, int(math.floor((y1 - (f.y + rad)) / res)))
            rb = min(out.shape[0], int(math.ceil((y1 - (f.y - rad)) / res)) + 1)
            if ca >= cb or ra >= rb:
                continue
            dx = xs[0, ca:cb][None, :] - f.x
            dy = ys[ra:rb, 0][:, None] - f.y
            out[ra:rb, ca:cb] += c * np.exp(-(dx * dx + dy * dy) / (2 * s2))
        return out

    def sample(self, grid: FloorGrid, rng: np.random.Generator | int | None = None, n: int = 1) -> np.ndarray:
        """n goal poses (x, y, theta facing the target) sampled from the model, none in an occupied
        cell. \\raises KnowbotError: a room with no free space."""
        if not isinstance(rng, np.random.Generator):
            rng = np.random.default_rng(rng)
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise KnowbotError(f"n must be a positive integer, not {n!r}", field="n")
        return self.density(grid).sample(rng, n, self.target)

    # ---- as data ------------------------------------------------------------------------------------
    def to_doc(self) -> dict[str, Any]:
        """The model as a JSON-able dict (without its feedback, stored apart)."""
        return {"relation": self.relation, "target": asdict(self.target), "sigma": self.sigma, "area": self.area,
                "params": asdict(self.params), "clearance": self.clearance,
                "prior": None if self.prior is None else self.prior.to_doc()}

    @classmethod
    def from_doc(cls, doc: dict[str, Any], feedback: Sequence[Sequence[Any]] = ()) -> PreferenceModel:
        from knowbot.profile.transfer import TransferredPrior

        try:
            t = doc["target"]
            return cls(doc["relation"], Target(t["label"], float(t["x"]), float(t["y"]),
                                               None if t.get("theta") is None else float(t["theta"])),
                       sigma=float(doc["sigma"]), feedback=[Feedback(float(x), float(y), bool(g)) for x, y, g in feedback],
                       prior=None if doc.get("prior") is None else TransferredPrior.from_doc(doc["prior"]),
                       area=doc.get("area"), params=DensityParams(**doc.get("params", {})),
                       clearance=float(doc.get("clearance", 0.0)))
        except (KeyError, TypeError, ValueError) as e:
            raise KnowbotError(f"not a preference model ({e})", field="model") from None
