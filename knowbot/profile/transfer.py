"""Transferring a preference model to a new room or user (thesis §5.2.1, Algorithm 4).

Three steps. **Choose** the model to start from: same task, same room type, the room with the most
objects in common with the new one (ties at random); none: the relation's default. **Abstract** it
(Algorithm 4): for every object the two rooms have in common and every relation (the distance to the
object, the angle from its front), the good feedback poses become that metric, an EM fit
(scikit-learn's ``GaussianMixture``, one component by default: "a single good position") models them,
and the relation is kept when it is meaningful — when the fitted classifier accepts less than
``threshold`` of the poses the default would have offered (a relation that any pose satisfies tells
nothing). **Re-project**: the qualitative relation graphs of both rooms (near/far and
front/behind/left/right between the objects) say whether the new room is the same layout or its mirror
image, and which objects moved (most of their edges disagree: they are left out); the kept relations are evaluated in the new room (a mirror turns the angles around: left is
right) and their product, times the relation's default, is the new model's default.
"""
from __future__ import annotations

import math
import random
from collections import Counter
from dataclasses import asdict, dataclass, field
from typing import Any, Iterable, Sequence

import numpy as np

from knowbot.errors import KnowbotError
from knowbot.profile.cdsr import PreferenceModel, Target, _wrap

METRICS = ("distance", "angle")
MIN_SPREAD = {"distance": 0.12, "angle": math.radians(8.0)}


@dataclass(frozen=True)
class LayoutObject:
    """An object of a room: label, concept, position, front (None without one), footprint."""
    label: str
    concept: str
    x: float
    y: float
    theta: float | None = None
    width: float = 0.0
    depth: float = 0.0


@dataclass
class RoomLayout:
    """A room: its label, its type (concept: Office, Kitchen, ...) and the objects in it."""
    label: str
    concept: str
    objects: list[LayoutObject] = field(default_factory=list)

    def object(self, label: str) -> LayoutObject:
        for o in self.objects:
            if o.label == label:
                return o
        raise KnowbotError(f"no object {label!r} in {self.label}", field="object")

    def to_doc(self) -> dict[str, Any]:
        return {"label": self.label, "concept": self.concept, "objects": [asdict(o) for o in self.objects]}

    @classmethod
    def from_doc(cls, d: dict[str, Any]) -> RoomLayout:
        try:
            return cls(d["label"], d["concept"], [LayoutObject(**o) for o in d["objects"]])
        except (KeyError, TypeError) as e:
            raise KnowbotError(f"not a room layout ({e})", field="room") from None

    @classmethod
    def from_kb(cls, kb: Any, area: str) -> RoomLayout:
        """The room of a knowledge base: an area instance and the objects and people in it."""
        a = kb.instance(area)
        objs = []
        for i in kb.instances():
            if i["label"] == area or i.get("area") != area:
                continue
            info = kb.concept(i["concept"])
            if info["top"] == "Area":
                continue
            p = i.get("props") or {}
            objs.append(LayoutObject(i["label"], i["concept"], float(i["x"]), float(i["y"]),
                                     None if i.get("theta") is None else float(i["theta"]),
                                     float(p.get("width") or 0.0), float(p.get("depth") or 0.0)))
        return cls(area, a["concept"], objs)


# ---- qualitative relation graphs ---------------------------------------------------------------------------
def direction(a: LayoutObject, x: float, y: float, cone_deg: float = 45.0) -> str | None:
    """Where (x, y) is from object a in a's intrinsic frame: front, behind, left or right (knowbot.kb's
    convention: left is theta - pi/2), None when a has no front."""
    if a.theta is None:
        return None
    phi = float(_wrap(math.atan2(y - a.y, x - a.x) - a.theta))
    c = math.radians(cone_deg)
    if abs(phi) <= c:
        return "front"
    if abs(phi) >= math.pi - c:
        return "behind"
    return "left" if phi < 0 else "right"


@dataclass
class RelationGraph:
    """Vertices: a room's objects with their types; edges (a, b): the qualitative relation of b from a,
    (near | far, front | behind | left | right | None)."""
    nodes: dict[str, str]
    edges: dict[tuple[str, str], tuple[str, str | None]]

    @classmethod
    def of(cls, room: RoomLayout, *, t_near: float = 2.5) -> RelationGraph:
        nodes = {o.label: o.concept for o in room.objects}
        edges = {}
        for a in room.objects:
            for b in room.objects:
                if a is b:
                    continue
                near = "near" if math.hypot(b.x - a.x, b.y - a.y) < t_near else "far"
                edges[(a.label, b.label)] = (near, direction(a, b.x, b.y))
        return cls(nodes, edges)


MIRROR = {"left": "right", "right": "left", "front": "front", "behind": "behind", None: None}


def match_objects(src: RoomLayout, dst: RoomLayout) -> dict[str, str]:
    """The objects the two rooms have in common: source label -> target label, by concept, for the
    concepts each room has exactly once."""
    cs, cd = Counter(o.concept for o in src.objects), Counter(o.concept for o in dst.objects)
    by_d = {o.concept: o.label for o in dst.objects if cd[o.concept] == 1}
    return {o.label: by_d[o.concept] for o in src.objects if cs[o.concept] == 1 and o.concept in by_d}


@dataclass
class LayoutComparison:
    """How the target room's layout relates to the source's: ``identity`` or ``mirror`` (the one more
    edges agree with), the edges compared and how many agree under each, and the objects that moved
    (source labels: most of their edges disagree under that transform)."""
    transform: str
    edges: int
    identity: int
    mirror: int
    moved: list[str] = field(default_factory=list)

    @property
    def agreement(self) -> float:
        return max(self.identity, self.mirror) / self.edges if self.edges else 0.0


def compare_layouts(src: RoomLayout, dst: RoomLayout, matching: dict[str, str], *, t_near: float = 2.5) -> LayoutComparison:
    """Detects mirror images: compares the relation graphs of the matched objects as they are and with
    left and right swapped."""
    gs, gd = RelationGraph.of(src, t_near=t_near), RelationGraph.of(dst, t_near=t_near)
    n = ident = mirr = 0
    pairs = []
    for (a, b), (near, d) in gs.edges.items():
        if a not in matching or b not in matching:
            continue
        other = gd.edges.get((matching[a], matching[b]))
        if other is None:
            continue
        n += 1
        ident += other == (near, d)
        mirr += other == (near, MIRROR[d])
        pairs.append((a, b, other == (near, d), other == (near, MIRROR[d])))
    transform = "mirror" if mirr > ident else "identity"
    k = 3 if transform == "mirror" else 2
    moved = []
    for o in matching:
        mine = [p[k] for p in pairs if o in (p[0], p[1])]
        if mine and sum(mine) < 0.5 * len(mine):
            moved.append(o)
    return LayoutComparison(transform, n, ident, mirr, moved)


# ---- Algorithm 4 -----------------------------------------------------------------------------------------
@dataclass
class AbstractRelation:
    """A meaningful relation of the good feedback to an object: the metric (``distance`` in metres or
    ``angle`` from the object's front in radians, measured from ``offset``), the fitted mixture (weights,
    means, standard deviations) and the share of the default's poses its classifier accepts."""
    object: str
    concept: str
    metric: str
    weights: list[float]
    means: list[float]
    stds: list[float]
    offset: float
    acceptance: float

    def pdf(self, values: np.ndarray) -> np.ndarray:
        v = values if self.metric == "distance" else _wrap(values - self.offset)
        out = np.zeros(np.shape(v))
        for w, m, s in zip(self.weights, self.means, self.stds):
            out = out + w * np.exp(-0.5 * ((v - m) / s) ** 2) / (s * math.sqrt(2 * math.pi))
        return out

    def peak(self) -> float:
        return float(sum(w / (s * math.sqrt(2 * math.pi)) for w, s in zip(self.weights, self.stds)))


def metric_of(obj: LayoutObject, metric: str, xs: np.ndarray, ys: np.ndarray, *, mirror: bool = False) -> np.ndarray:
    """toSpatialRelation of Algorithm 4: the distance to the object, or the angle of the pose from the
    object's front (negated in a mirror image)."""
    if metric == "distance":
        return np.hypot(xs - obj.x, ys - obj.y)
    if obj.theta is None:
        raise KnowbotError(f"{obj.label} has no front: no angle from it", field="metric")
    c, s = math.cos(obj.theta), math.sin(obj.theta)
    dx, dy = xs - obj.x, ys - obj.y
    a = np.arctan2(dy * c - dx * s, dx * c + dy * s)  # the angle from the front, in (-pi, pi]
    return -a if mirror else a


def abstract_model(objects: Sequence[LayoutObject], good: np.ndarray, reference: np.ndarray, *,
                   metrics: Sequence[str] = METRICS, threshold: float = 0.5, max_components: int = 1,
                   random_state: int = 0) -> list[AbstractRelation]:
    """Algorithm 4 (AbstractModel): the meaningful relations of the good feedback poses ``good``
    (n, 2) to each object, judged against ``reference`` poses (m, 2) drawn from the default.

    \\raises KnowbotError: fewer than two good feedback poses (EM cannot estimate a spread from one
    point: give more feedback, or start from the default).
    """
    from sklearn.mixture import GaussianMixture

    good = np.asarray(good, dtype=float).reshape(-1, 2)
    reference = np.asarray(reference, dtype=float).reshape(-1, 2)
    if len(good) < 2:
        raise KnowbotError(f"the model has {len(good)} good feedback pose{'s' if len(good) != 1 else ''}; abstracting "
                           "it needs at least 2 (EM cannot estimate a spread from one point): give more feedback, "
                           "or start from the default", field="feedback")
    if len(reference) < 2:
        raise KnowbotError("the default offers fewer than two poses to compare with", field="reference")
    for m in metrics:
        if m not in METRICS:
            raise KnowbotError(f"no metric {m!r} (metrics: {', '.join(METRICS)})", field="metrics")
    out = []
    for obj in objects:                      # for commonObject in room
        for m in metrics:                    # for relation in relations
            if m == "angle" and obj.theta is None:
                continue
            g = metric_of(obj, m, good[:, 0], good[:, 1])
            r = metric_of(obj, m, reference[:, 0], reference[:, 1])
            offset = 0.0
            if m == "angle":  # measured from the good poses' circular mean, so no wrap splits them
                offset = float(math.atan2(np.sin(g).mean(), np.cos(g).mean()))
                g, r = _wrap(g - offset), _wrap(r - offset)
            k = max(1, min(max_components, len(g) // 3))
            best = None
            for n in range(1, k + 1):
                gm = GaussianMixture(n_components=n, covariance_type="full", reg_covar=MIN_SPREAD[m] ** 2 / 4,
                                     random_state=random_state).fit(g.reshape(-1, 1))
                bic = gm.bic(g.reshape(-1, 1))
                if best is None or bic < best[0]:
                    best = (bic, gm)
            gm = best[1]
            stds = [max(float(math.sqrt(c.ravel()[0])), MIN_SPREAD[m]) for c in gm.covariances_]
            rel = AbstractRelation(obj.label, obj.concept, m, [float(w) for w in gm.weights_],
                                   [float(v) for v in gm.means_.ravel()], stds, offset, 0.0)
            # the classifier accepts a pose when its density is at least the least of the good poses'
            level = float(rel.pdf(g + offset if m == "angle" else g).min())
            rel.acceptance = float((rel.pdf(r + offset if m == "angle" else r) >= level).mean())
            if rel.acceptance < threshold:  # meaningful: most default poses are rejected
                out.append(rel)
    return out


@dataclass
class TransferredPrior:
    """The abstract model re-projected into a new room: for each kept relation the object it refers to
    there, and whether the room is the mirror image of the source. Its factor at a pose is
    Π (density / peak) over the relations; the model's default is the mixture (1 - floor) · DPD · factor
    + floor · DPD (each normalised): the relation's plain default keeps ``floor`` of the probability, so a
    transfer that is wrong in the new room can still be corrected by the user's feedback."""
    relations: list[AbstractRelation]
    objects: dict[str, LayoutObject]  # relation's source object label -> the object in the new room
    mirror: bool = False
    floor: float = 0.05
    source: list[str] = field(default_factory=list)  # [user, task, parameter] of the model it came from

    def factor(self, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        out = np.ones(np.broadcast_shapes(np.shape(xs), np.shape(ys)))
        for r in self.relations:
            obj = self.objects.get(r.object)
            if obj is None:
                continue
            out = out * (r.pdf(metric_of(obj, r.metric, xs, ys, mirror=self.mirror)) / r.peak())
        return out

    def to_doc(self) -> dict[str, Any]:
        return {"relations": [asdict(r) for r in self.relations],
                "objects": {k: asdict(o) for k, o in self.objects.items()}, "mirror": self.mirror,
                "floor": self.floor, "source": list(self.source)}

    @classmethod
    def from_doc(cls, d: dict[str, Any]) -> TransferredPrior:
        try:
            return cls([AbstractRelation(**r) for r in d["relations"]],
                       {k: LayoutObject(**o) for k, o in d["objects"].items()}, bool(d["mirror"]),
                       float(d.get("floor", 0.05)), list(d.get("source", [])))
        except (KeyError, TypeError) as e:
            raise KnowbotError(f"not a transferred prior ({e})", field="prior") from None


# ---- choosing the model -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Candidate:
    """A stored model that a transfer could start from."""
    user: str
    task: str
    parameter: str
    room: RoomLayout | None
    good: int


@dataclass
class Choice:
    """The model chosen (None: the default) and why; ``considered``: each candidate with its reason."""
    chosen: Candidate | None
    reason: str
    common: int = 0
    considered: list[dict[str, Any]] = field(default_factory=list)


def choose_model(candidates: Iterable[Candidate], *, user: str, task: str, room: RoomLayout,
                 exclude: tuple[str, str, str] | None = None, random_state: Any = None) -> Choice:
    """Chooses the model to transfer from (thesis §5.2.1): the same task; the same room type; the most
    objects in common with the new room (by type); ties broken at random. The user's own models come
    first; another user's only when this user has none that fits. Models with fewer than two good
    feedback poses cannot be abstracted and are passed over."""
    rng = random_state if isinstance(random_state, random.Random) else random.Random(random_state)
    considered, fit = [], []
    want = Counter(o.concept for o in room.objects)
    for c in candidates:
        key = (c.user, c.task, c.parameter)
        why = None
        if exclude is not None and key == exclude:
            why = "the model being made"
        elif c.task != task:
            why = f"another task ({c.task})"
        elif c.room is None:
            why = "no room recorded"
        elif c.room.concept != room.concept:
            why = f"another room type ({c.room.concept})"
        elif c.good < 2:
            why = f"{c.good} good feedback pose{'s' if c.good != 1 else ''} (2 needed to abstract it)"
        common = sum((Counter(o.concept for o in c.room.objects) & want).values()) if c.room else 0
        considered.append({"user": c.user, "task": c.task, "parameter": c.parameter, "common": common,
                           "rejected": why})
        if why is None:
            fit.append((c.user == user, common, c))
    if not fit:
        return Choice(None, "no stored model of this task in a room of this type: the default", 0, considered)
    best = max((own, common) for own, common, _ in fit)
    top = [c for own, common, c in fit if (own, common) == best]
    c = rng.choice(sorted(top, key=lambda t: (t.user, t.task, t.parameter)))
    who = "the user's own" if best[0] else f"{c.user}'s (this user has none)"
    return Choice(c, f"{who} model in {c.room.label}, {best[1]} objects in common", best[1], considered)


@dataclass
class TransferReport:
    """What a transfer did: the choice, the objects matched, the layout comparison, the relations kept
    (object, metric, mean), and the new model (the relation's default when no model fitted)."""
    choice: Choice
    matching: dict[str, str]
    layout: LayoutComparison | None
    relations: list[AbstractRelation]
    model: PreferenceModel | None

    def to_dict(self) -> dict[str, Any]:
        c = self.choice
        return {"chosen": None if c.chosen is None else [c.chosen.user, c.chosen.task, c.chosen.parameter],
                "reason": c.reason, "considered": c.considered, "matching": self.matching,
                "layout": None if self.layout is None else asdict(self.layout) | {"agreement": self.layout.agreement},
                "relations": [{"object": r.object, "concept": r.concept, "metric": r.metric,
                               "mean": r.means[0] + (r.offset if r.metric == "angle" else 0.0), "std": r.stds[0],
                               "acceptance": r.acceptance} for r in self.relations]}


def transfer(source: PreferenceModel, source_room: RoomLayout, target_room: RoomLayout, target: Target,
             grid: Any, source_grid: Any = None, *, relation: str | None = None, area: str | None = None,
             reference_samples: int = 400, threshold: float = 0.5, max_components: int = 1,
             random_state: int = 0) -> tuple[PreferenceModel, list[AbstractRelation], dict[str, str], LayoutComparison]:
    """Abstracts ``source`` (Algorithm 4) and re-projects it into ``target_room``: a new model (no
    feedback yet) whose default is the relation's default times the transferred prior.

    ``grid`` is the target room's floor; ``source_grid`` the source's (the same grid by default), where
    the reference poses of Algorithm 4 are drawn from the source's default.
    \\raises KnowbotError: fewer than two good feedback poses; no object in common.
    """
    matching = match_objects(source_room, target_room)
    if not matching:
        raise KnowbotError(f"{source_room.label} and {target_room.label} have no object in common to transfer by",
                           field="room")
    layout = compare_layouts(source_room, target_room, matching)
    good = np.array([[f.x, f.y] for f in source.feedback if f.good]).reshape(-1, 2)
    base = PreferenceModel(source.relation, source.target, sigma=source.sigma, area=source.area,
                           params=source.params, clearance=source.clearance)
    ref = base.sample(source_grid if source_grid is not None else grid, np.random.default_rng(random_state),
                      reference_samples)[:, :2]
    objs = [source_room.object(lbl) for lbl in matching if lbl not in layout.moved]  # moved objects tell nothing
    rels = abstract_model(objs, good, ref, threshold=threshold, max_components=max_components,
                          random_state=random_state)
    prior = TransferredPrior(rels, {s: target_room.object(d) for s, d in matching.items()},
                             mirror=layout.transform == "mirror")
    model = PreferenceModel(relation or source.relation, target, sigma=source.sigma, prior=prior, area=area,
                            params=source.params, clearance=source.clearance)
    return model, rels, matching, layout
