"""Simulated users (thesis §3.6): they drive the robot by text (or voice), point the laser at objects
with a personal pointing error, name objects with their own words, answer yes / no, and judge whether the
robot went where they meant, each with their own vicinity threshold and frame of reference."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

# the words people use for things besides the concept's own name (synonyms, more generic names)
OWN_WORDS = {
    "Socket": ["socket", "plug", "power socket"], "RecycleBin": ["recycle bin", "bin", "trash can"],
    "FireExtinguisher": ["fire extinguisher", "extinguisher"], "BookCabinet": ["book cabinet", "bookcase"],
    "Cabinet": ["cabinet"], "Desk": ["desk"], "Chair": ["chair"], "Printer": ["printer", "copier"],
    "Whiteboard": ["whiteboard", "board"], "Plant": ["plant"], "CoffeeMachine": ["coffee machine"],
    "Fridge": ["fridge", "refrigerator"], "Microwave": ["microwave"], "Sink": ["sink"], "Table": ["table"],
    "Toilet": ["toilet"], "Sofa": ["sofa", "couch"], "Television": ["television", "tv"], "Bed": ["bed"],
    "Lamp": ["lamp"], "Oven": ["oven"], "Wardrobe": ["wardrobe"], "Bookshelf": ["bookshelf"],
    "Bathtub": ["bathtub"], "Shower": ["shower"],
}


@dataclass
class UserProfile:
    """How one user behaves.

    pointing_error: standard deviation (m) of where the dot lands around the spot they aim at.
    vicinity: what this user calls "near" (m). frame: "intrinsic" (the object's front) or "deictic"
    (as seen from where they stand). generic: how often they use a more generic or another word.
    """
    name: str
    pointing_error: float = 0.03
    vicinity: float = 2.0
    frame: str = "intrinsic"
    generic: float = 0.3
    expert: bool = True


@dataclass
class PointingAct:
    """The user aims at a spot on an object's front face from where they stand (map frame)."""
    target: str
    origin: tuple[float, float, float]
    spot: tuple[float, float, float]


class SimUser:
    """A simulated user in a simulation: a person the robot can follow, who points and talks."""

    def __init__(self, sim: Any, profile: UserProfile, *, seed: int = 0, label: str = "user") -> None:
        from knowbot.sim.simulator import SimPerson

        self.sim, self.profile = sim, profile
        self.rng = np.random.default_rng(seed)
        x, y, _ = sim.robot.pose
        start = sim.standoff_pose(x, y, None, distance=1.0) or (x + 1.0, y, 0.0)
        self.person = SimPerson(label, start[0], start[1])
        sim.people[label] = self.person
        self.label = label
        sim.pointing = None

    @property
    def position(self) -> tuple[float, float]:
        return (self.person.x, self.person.y)

    def words_for(self, concept: str) -> str:
        """The words this user uses for a concept (sometimes a synonym)."""
        options = OWN_WORDS.get(concept, [concept.lower()])
        if len(options) > 1 and self.rng.random() < self.profile.generic:
            return options[int(self.rng.integers(1, len(options)))]
        return options[0]

    def walk_to(self, x: float, y: float) -> bool:
        """Plans a walk to (x, y) (the robot's planner, a person's size); False when there is no way."""
        r = self.sim.plan_path((self.person.x, self.person.y), (x, y))
        if not r.ok:
            return False
        self.person.path = list(r.path[1:])
        return True

    def stand_near(self, label: str, distance: float = 1.3) -> bool:
        """Walks to stand in front of a world object, facing it (where one points from)."""
        o = self.sim.object(label)
        p = self.sim.standoff_pose(o.x, o.y, o.theta, distance=distance)
        return p is not None and self.walk_to(p[0], p[1])

    def point_at(self, label: str) -> PointingAct:
        """Aims the laser at the object's front face, where they can see it (not behind a chair: as a
        person watches where the dot lands), with this user's error."""
        o = self.sim.object(label)
        h = (o.height or 0.8)
        c, s = math.cos(o.theta), math.sin(o.theta)
        hand = (self.person.x, self.person.y, 1.4)
        e = self.rng.normal(0.0, self.profile.pointing_error, 2)
        spot = None
        for fu, fv in ((0.0, 0.5), (0.0, 0.8), (0.3, 0.5), (-0.3, 0.5), (0.3, 0.85), (-0.3, 0.85), (0.0, 0.95)):
            u = max(-0.45 * o.width, min(0.45 * o.width, fu * o.width + e[0]))
            v = max(0.05 * h, min(0.97 * h, fv * h + e[1]))
            cand = (o.x + c * o.depth / 2 - s * u, o.y + s * o.depth / 2 + c * u, v)
            if _first_hit(self.sim.world.objects, hand, cand) == label:
                spot = cand
                break
        if spot is None:  # nothing visible from here: aim at the middle anyway
            spot = (o.x + c * o.depth / 2, o.y + s * o.depth / 2, 0.5 * h)
        act = PointingAct(label, hand, spot)
        self.sim.pointing = act
        return act

    def stop_pointing(self) -> None:
        self.sim.pointing = None

    def judge(self, robot_pose: Any, intended: str, grounded: str | None) -> bool:
        """Did the robot do what this user meant? (it went to, or picked, the object they meant)."""
        return grounded == intended


def _first_hit(objects: Any, origin: tuple, target: tuple) -> str | None:
    """The object a ray from ``origin`` through ``target`` meets first (oriented boxes W x D x H on the
    floor), or None."""
    ox, oy, oz = origin
    dx, dy, dz = target[0] - ox, target[1] - oy, target[2] - oz
    best, best_t = None, math.inf
    for o in objects:
        c, s = math.cos(o.theta), math.sin(o.theta)
        # into the box frame: a = along the front normal (depth), b = across (width), z up
        rx, ry = ox - o.x, oy - o.y
        pa, pb = c * rx + s * ry, -s * rx + c * ry
        da, db = c * dx + s * dy, -s * dx + c * dy
        lo, hi = 0.0, math.inf
        ok = True
        for p, d, half_lo, half_hi in ((pa, da, -o.depth / 2, o.depth / 2), (pb, db, -o.width / 2, o.width / 2),
                                       (oz, dz, 0.0, o.height or 0.8)):
            if abs(d) < 1e-12:
                if not half_lo <= p <= half_hi:
                    ok = False
                    break
                continue
            t1, t2 = (half_lo - p) / d, (half_hi - p) / d
            lo, hi = max(lo, min(t1, t2)), min(hi, max(t1, t2))
            if lo > hi:
                ok = False
                break
        if ok and lo < best_t:
            best, best_t = o.label, lo
    return best
