"""The world file: a scenario the simulator, the knowledge base and the tests share (DESIGN.md).

Forgiving in form (``theta_deg`` instead of ``theta``, ``size`` as [W, D] or [W, H, D]), strict in
meaning: unknown keys, wrong types, missing fields, duplicate labels, points outside the map or inside
walls, overlapping doors and a map that does not exist are :class:`~knowbot.errors.KnowbotError`
naming the file, the entry and the field.

Example::

    map: office.yaml
    rooms:
      - {label: kitchen, concept: Kitchen, at: [4.2, 7.9]}
    doors:
      - {label: door1, at: [6.0, 3.5], theta_deg: 90, width: 0.9}
    objects:
      - {label: socket1, concept: Socket, pose: [3.1, 2.0, 0.0], size: [0.1, 0.1, 0.05], colour: white}
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from knowbot.errors import KnowbotError

TOP_KEYS = {"map", "resolution", "rooms", "doors", "objects", "people", "robot"}


@dataclass(frozen=True)
class RoomTag:
    """A point inside a room, as a user gives it on the tour (map frame, metres)."""
    label: str
    concept: str
    x: float
    y: float


@dataclass(frozen=True)
class Door:
    """A door: centre, direction of passage (radians, map frame) and opening width (metres)."""
    label: str
    concept: str
    x: float
    y: float
    theta: float
    width: float


@dataclass(frozen=True)
class WorldObject:
    """An object: pose (theta = its intrinsic front, outward normal), size W x H x D in metres."""
    label: str
    concept: str
    x: float
    y: float
    theta: float
    width: float
    depth: float
    height: float | None = None
    colour: str | None = None


@dataclass(frozen=True)
class Person:
    """A person standing at a point."""
    label: str
    concept: str
    x: float
    y: float


@dataclass
class World:
    """A parsed, validated world file."""
    path: Path | None
    map: Path
    resolution: float | None = None
    rooms: list[RoomTag] = field(default_factory=list)
    doors: list[Door] = field(default_factory=list)
    objects: list[WorldObject] = field(default_factory=list)
    people: list[Person] = field(default_factory=list)
    robot_pose: tuple[float, float, float] | None = None

    @classmethod
    def load(cls, path: str | Path) -> World:
        """Reads and validates a world file. \\raises KnowbotError naming the file and the field."""
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise KnowbotError("not a YAML text file (not UTF-8)", path=str(path)) from None
        except OSError as e:
            raise KnowbotError(f"cannot read the world file ({e.strerror})", path=str(path)) from None
        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as e:
            raise KnowbotError(f"not valid YAML: {e}", path=str(path)) from None
        return cls.from_dict(data, path=path)

    @classmethod
    def from_dict(cls, data: Any, *, path: Path | None = None, base: Path | None = None) -> World:
        """Validates a world given as a dict (``base``: the folder relative map paths start from)."""
        p = _Parser(str(path) if path else "<world>")
        if not isinstance(data, dict):
            raise p.error(None, "the world file must be a mapping with at least a 'map' key")
        unknown = sorted(set(map(str, data)) - TOP_KEYS)
        if unknown:
            raise p.error(unknown[0], f"unknown key (known: {', '.join(sorted(TOP_KEYS))})")
        if "map" not in data:
            raise p.error("map", "missing: the world file must name its map")
        mp = data["map"]
        if not isinstance(mp, str) or not mp:
            raise p.error("map", "must be a file name")
        base = base or (path.parent if path else Path.cwd())
        map_path = (base / mp) if not Path(mp).is_absolute() else Path(mp)
        if not map_path.exists():
            raise p.error("map", f"the map file {map_path} does not exist")
        res = data.get("resolution")
        if res is not None:
            res = p.number(res, "resolution")
            if res <= 0:
                raise p.error("resolution", "must be > 0")
        w = cls(path=path, map=map_path, resolution=res)
        labels: dict[str, str] = {}

        def claim(label: str, where: str) -> None:
            if label in labels:
                raise p.error(where, f"label '{label}' is already used by {labels[label]}")
            labels[label] = where

        for k, e in enumerate(p.entries(data, "rooms")):
            where = f"rooms[{k}]"
            p.keys(e, where, {"label", "concept", "at"}, {"label", "at"})
            x, y = p.point(e["at"], f"{where}.at")
            label = p.text(e["label"], f"{where}.label")
            claim(label, where)
            w.rooms.append(RoomTag(label, p.text(e.get("concept", "Room"), f"{where}.concept"), x, y))
        for k, e in enumerate(p.entries(data, "doors")):
            where = f"doors[{k}]"
            p.keys(e, where, {"label", "concept", "at", "theta", "theta_deg", "width"}, {"label", "at", "width"})
            x, y = p.point(e["at"], f"{where}.at")
            theta = p.angle(e, where)
            width = p.number(e["width"], f"{where}.width")
            if width <= 0:
                raise p.error(f"{where}.width", "must be > 0")
            label = p.text(e["label"], f"{where}.label")
            claim(label, where)
            w.doors.append(Door(label, p.text(e.get("concept", "Door"), f"{where}.concept"), x, y, theta, width))
        for k, e in enumerate(p.entries(data, "objects")):
            where = f"objects[{k}]"
            p.keys(e, where, {"label", "concept", "pose", "theta", "theta_deg", "size", "colour", "color"},
                   {"pose", "size"})
            pose = p.numbers(e["pose"], f"{where}.pose", (2, 3))
            if len(pose) == 3 and ("theta" in e or "theta_deg" in e):
                raise p.error(f"{where}.pose", "give theta either in pose or as theta/theta_deg, not both")
            theta = pose[2] if len(pose) == 3 else p.angle(e, where, default=0.0)
            size = p.numbers(e["size"], f"{where}.size", (2, 3))
            if any(s <= 0 for s in size):
                raise p.error(f"{where}.size", "every dimension must be > 0")
            wd, ht, dp = (size[0], None, size[1]) if len(size) == 2 else (size[0], size[1], size[2])
            if "label" not in e and "concept" not in e:
                raise p.error(where, "needs a label or a concept")
            concept = p.text(e.get("concept", "Object"), f"{where}.concept")
            label = p.text(e["label"], f"{where}.label") if "label" in e else _fresh(concept, labels)
            claim(label, where)
            colour = e.get("colour", e.get("color"))
            if colour is not None:
                colour = p.text(colour, f"{where}.colour")
            w.objects.append(WorldObject(label, concept, pose[0], pose[1], theta, wd, dp, ht, colour))
        for k, e in enumerate(p.entries(data, "people")):
            where = f"people[{k}]"
            p.keys(e, where, {"label", "concept", "at"}, {"label", "at"})
            x, y = p.point(e["at"], f"{where}.at")
            label = p.text(e["label"], f"{where}.label")
            claim(label, where)
            w.people.append(Person(label, p.text(e.get("concept", "Person"), f"{where}.concept"), x, y))
        if "robot" in data:
            r = data["robot"]
            if not isinstance(r, dict):
                raise p.error("robot", "must be a mapping with a pose")
            p.keys(r, "robot", {"pose", "theta_deg"}, {"pose"})
            pose = p.numbers(r["pose"], "robot.pose", (2, 3))
            if len(pose) == 3 and "theta_deg" in r:
                raise p.error("robot.pose", "give theta either in pose or as theta_deg, not both")
            w.robot_pose = (pose[0], pose[1], pose[2] if len(pose) == 3 else p.angle(r, "robot", default=0.0))
        for i, a in enumerate(w.doors):
            for j in range(i + 1, len(w.doors)):
                b = w.doors[j]
                if _segments_distance(_door_segment(a), _door_segment(b)) < 0.05:
                    raise p.error(f"doors[{j}]", f"door '{b.label}' overlaps door '{a.label}'")
        return w

    def validate_against(self, metric_map: Any) -> None:
        """Checks the points against a classified map: inside it, and room tags, people and the robot in
        free space. \\raises KnowbotError naming the entry."""
        p = _Parser(str(self.path) if self.path else "<world>")
        checks: list[tuple[str, float, float, bool | str]] = []
        checks += [(f"rooms[{k}].at", r.x, r.y, True) for k, r in enumerate(self.rooms)]
        checks += [(f"doors[{k}].at", d.x, d.y, False) for k, d in enumerate(self.doors)]
        # an object may stand on occupied pixels (furniture is in SLAM maps), not in unexplored space
        checks += [(f"objects[{k}].pose", o.x, o.y, "known") for k, o in enumerate(self.objects)]
        checks += [(f"people[{k}].at", q.x, q.y, True) for k, q in enumerate(self.people)]
        if self.robot_pose:
            checks.append(("robot.pose", self.robot_pose[0], self.robot_pose[1], True))
        for where, x, y, need_free in checks:
            state = metric_map.state_at(x, y)
            if state is None:
                raise p.error(where, f"({x:g}, {y:g}) is outside the map ({metric_map.extent_text()})")
            if need_free == "known":
                if state == "unknown":
                    raise p.error(where, f"({x:g}, {y:g}) is in unknown space: the map has not seen it "
                                         "(outside the building?)")
                continue
            if need_free and state != "free":
                raise p.error(where, f"({x:g}, {y:g}) is not in free space: the map has {state} space there "
                                     "(inside a wall?)")


def _fresh(concept: str, used: dict[str, str]) -> str:
    base = concept.lower()
    k = 1
    while f"{base}{k}" in used:
        k += 1
    return f"{base}{k}"


def _door_segment(d: Door) -> tuple[tuple[float, float], tuple[float, float]]:
    ax, ay = -math.sin(d.theta), math.cos(d.theta)  # across the opening
    h = d.width / 2
    return (d.x - ax * h, d.y - ay * h), (d.x + ax * h, d.y + ay * h)


def _segments_distance(s: tuple, t: tuple) -> float:
    def pt_seg(p: tuple, a: tuple, b: tuple) -> float:
        dx, dy = b[0] - a[0], b[1] - a[1]
        L = dx * dx + dy * dy
        u = 0.0 if L == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / L))
        return math.hypot(p[0] - a[0] - u * dx, p[1] - a[1] - u * dy)

    def cross(o: tuple, a: tuple, b: tuple) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    (a, b), (c, d) = s, t
    if cross(a, b, c) * cross(a, b, d) < 0 and cross(c, d, a) * cross(c, d, b) < 0:
        return 0.0
    return min(pt_seg(a, c, d), pt_seg(b, c, d), pt_seg(c, a, b), pt_seg(d, a, b))


class _Parser:
    """Type checks that name the file and the field."""

    def __init__(self, path: str) -> None:
        self.path = path

    def error(self, where: str | None, problem: str) -> KnowbotError:
        return KnowbotError(problem, path=self.path, field=where)

    def entries(self, data: dict, key: str) -> list[dict]:
        v = data.get(key)
        if v is None:
            return []
        if not isinstance(v, list):
            raise self.error(key, "must be a list of entries")
        for k, e in enumerate(v):
            if not isinstance(e, dict):
                raise self.error(f"{key}[{k}]", "must be a mapping such as {label: ..., at: [x, y]}")
        return v

    def keys(self, e: dict, where: str, allowed: set[str], required: set[str]) -> None:
        extra = sorted(set(map(str, e)) - allowed)
        if extra:
            raise self.error(f"{where}.{extra[0]}", f"unknown field (known: {', '.join(sorted(allowed))})")
        missing = sorted(required - set(e))
        if missing:
            raise self.error(f"{where}.{missing[0]}", "missing")

    def number(self, v: Any, where: str) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise self.error(where, f"must be a number, got {v!r}")
        return float(v)

    def numbers(self, v: Any, where: str, lengths: tuple[int, ...]) -> list[float]:
        if not isinstance(v, list) or len(v) not in lengths:
            want = " or ".join(str(n) for n in lengths)
            raise self.error(where, f"must be a list of {want} numbers, got {v!r}")
        return [self.number(x, f"{where}[{i}]") for i, x in enumerate(v)]

    def point(self, v: Any, where: str) -> tuple[float, float]:
        x, y = self.numbers(v, where, (2,))
        return x, y

    def text(self, v: Any, where: str) -> str:
        if isinstance(v, bool) or not isinstance(v, (str, int, float)) or str(v).strip() == "":
            raise self.error(where, f"must be a non-empty name, got {v!r}")
        return str(v).strip()

    def angle(self, e: dict, where: str, default: float | None = None) -> float:
        if "theta" in e and "theta_deg" in e:
            raise self.error(f"{where}.theta", "give theta (radians) or theta_deg, not both")
        if "theta" in e:
            return self.number(e["theta"], f"{where}.theta")
        if "theta_deg" in e:
            return math.radians(self.number(e["theta_deg"], f"{where}.theta_deg"))
        if default is None:
            raise self.error(f"{where}.theta", "missing (give theta in radians or theta_deg)")
        return default
