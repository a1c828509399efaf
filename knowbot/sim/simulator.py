"""The simulated robot in a simulated world (thesis §3.4, §3.5.1): a pose and odometry, navigation
(across areas along the Topological Graph through doors, then an OMPL path inside the room; simulated
time), a laser range finder, person following, and the robot interface the behaviours drive.

Everything advances in simulated time: ``Simulation.tick()`` moves the robot and the people by ``dt``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from scipy import ndimage

from knowbot import _core
from knowbot.errors import KnowbotError


@dataclass
class SimPerson:
    """A person: position, heading, and a path they walk along (map frame)."""
    label: str
    x: float
    y: float
    theta: float = 0.0
    radius: float = 0.22
    speed: float = 0.8
    path: list[tuple[float, float]] = field(default_factory=list)

    def step(self, dt: float) -> None:
        budget = self.speed * dt
        while self.path and budget > 0:
            tx, ty = self.path[0]
            d = math.hypot(tx - self.x, ty - self.y)
            if d <= budget:
                self.x, self.y = tx, ty
                self.path.pop(0)
                budget -= d
            else:
                self.theta = math.atan2(ty - self.y, tx - self.x)
                self.x += budget * (tx - self.x) / d
                self.y += budget * (ty - self.y) / d
                budget = 0


@dataclass
class Scan:
    """A laser scan: angles (robot frame, radians) and ranges (metres; max_range where nothing is hit)."""
    angles: np.ndarray
    ranges: np.ndarray
    pose: tuple[float, float, float]
    max_range: float

    def points(self) -> np.ndarray:
        """Map-frame end points (n, 2) of the beams that hit something."""
        hit = self.ranges < self.max_range
        a = self.angles[hit] + self.pose[2]
        r = self.ranges[hit]
        return np.stack([self.pose[0] + r * np.cos(a), self.pose[1] + r * np.sin(a)], axis=1)


@dataclass
class NavResult:
    ok: bool
    reason: str = ""
    path: list[tuple[float, float]] = field(default_factory=list)
    length: float = 0.0


class Simulation:
    """A world file brought to life: the map, its semantic map, the obstacles (walls and objects), the
    people and the robot.

    Args:
        world: a world file (or a parsed :class:`knowbot.world.World`).
        dt: simulated seconds per tick.
        robot_radius: the robot's disc (metres).
        seed: for the planner and the sensors' noise.
    """

    def __init__(self, world: Any, *, dt: float = 0.2, robot_radius: float = 0.25, seed: int = 0,
                 semantic_map: Any = None) -> None:
        from knowbot.maps import MetricMap, build_semantic_map
        from knowbot.world import World

        self.world = world if isinstance(world, World) else World.load(world)
        self.metric = MetricMap.load(self.world.map, resolution=self.world.resolution)
        if abs(self.metric.origin[2]) > 1e-9:
            raise KnowbotError("the simulator needs a map without a rotated origin", path=str(self.world.map),
                               field="origin")
        self.sgm = semantic_map if semantic_map is not None else build_semantic_map(self.metric, self.world)
        self.dt = float(dt)
        self.time = 0.0
        self.rng = np.random.default_rng(seed)
        self.seed = seed
        self.robot_radius = robot_radius
        free = self.metric.states == 0
        self.walls = ~free  # what the laser sees as the map (occupied or unknown)
        self.obstacles = self.walls | self._object_mask()
        self.planner = _core.planning.Planner(np.ascontiguousarray((~self.obstacles).astype(np.uint8)),
                                              self.metric.resolution, self.metric.origin[0], self.metric.origin[1])
        # the distance map of the metric map (thesis §3.5.1): metres to the nearest mapped obstacle
        self.distance_map = ndimage.distance_transform_edt(~self.walls) * self.metric.resolution
        self.people = {p.label: SimPerson(p.label, p.x, p.y) for p in self.world.people}
        pose = self.world.robot_pose or self._free_pose()
        self.robot = SimRobot(self, pose)
        self.events: list[tuple[float, str, str]] = []

    # ---- geometry ------------------------------------------------------------------------------------
    def _object_mask(self) -> np.ndarray:
        """Object footprints (W x D rectangles at their poses) rasterised onto the grid."""
        m = np.zeros_like(self.walls)
        h, w = m.shape
        rows, cols = np.mgrid[0:h, 0:w]
        xs, ys = self.metric.to_world(cols + 0.5, rows + 0.5)
        for o in self.world.objects:
            c, s = math.cos(o.theta), math.sin(o.theta)
            dx, dy = xs - o.x, ys - o.y
            along, across = c * dx + s * dy, -s * dx + c * dy  # along the front normal: depth
            m |= (np.abs(along) <= o.depth / 2 + 1e-9) & (np.abs(across) <= o.width / 2 + 1e-9)
        return m

    def _free_pose(self) -> tuple[float, float, float]:
        for a in self.sgm.areas:
            if self.planner.clearance(a.x, a.y) > self.robot_radius:
                return (a.x, a.y, 0.0)
        raise KnowbotError("the map has no free space for the robot", path=str(self.world.map))

    def clearance(self, x: float, y: float) -> float:
        return float(self.planner.clearance(x, y))

    def area_of(self, x: float, y: float) -> str | None:
        c = self.sgm.cell_at(x, y)
        if c is None or not self.sgm.cells[c].area:
            return None
        return self.sgm.area(self.sgm.cells[c].area).label

    def object(self, label: str):
        for o in self.world.objects:
            if o.label == label:
                return o
        raise KnowbotError(f"no object {label!r} in the world", field="object")

    # ---- time ---------------------------------------------------------------------------------------
    def tick(self, n: int = 1) -> None:
        for _ in range(n):
            for p in self.people.values():
                p.step(self.dt)
            self.robot._step(self.dt)
            self.time += self.dt

    def log(self, kind: str, text: str) -> None:
        self.events.append((round(self.time, 2), kind, text))

    # ---- sensors ------------------------------------------------------------------------------------
    def scan(self, pose: Sequence[float] | None = None, *, fov: float = math.radians(270), beams: int = 271,
             max_range: float = 8.0, noise: float = 0.01) -> Scan:
        """A laser scan from ``pose`` (the robot's by default): the walls of the map and the people
        (discs). Objects are below the scan plane (the thesis's tables and cabinets are not in the map)."""
        x, y, th = pose if pose is not None else self.robot.pose
        angles = np.linspace(-fov / 2, fov / 2, beams)
        step = self.metric.resolution / 2
        ts = np.arange(step, max_range, step)
        a = angles[:, None] + th
        px, py = x + ts[None, :] * np.cos(a), y + ts[None, :] * np.sin(a)
        col, row = self.metric.to_pixel(px, py)
        c, r = np.floor(col).astype(int), np.floor(row).astype(int)
        h, w = self.walls.shape
        inside = (c >= 0) & (r >= 0) & (c < w) & (r < h)
        hit = np.ones_like(inside)
        hit[inside] = self.walls[r[inside], c[inside]]
        first = np.where(hit.any(axis=1), hit.argmax(axis=1), len(ts) - 1)
        ranges = np.where(hit.any(axis=1), ts[first], max_range)
        for p in self.people.values():  # ray-disc intersections
            ox, oy = p.x - x, p.y - y
            d = np.cos(a[:, 0]) * ox + np.sin(a[:, 0]) * oy
            perp2 = ox * ox + oy * oy - d * d
            inter = (d > 0) & (perp2 <= p.radius ** 2)
            rr = d - np.sqrt(np.maximum(p.radius ** 2 - perp2, 0.0))
            ranges = np.where(inter & (rr < ranges), rr, ranges)
        ranges = ranges + self.rng.normal(0.0, noise, ranges.shape) * (ranges < max_range)
        return Scan(angles, np.clip(ranges, 0.0, max_range), (x, y, th), max_range)

    def detect_people(self, scan: Scan, *, map_margin: float = 0.15, gap: float = 0.2,
                      min_width: float = 0.1, max_width: float = 0.8) -> list[tuple[float, float, float]]:
        """Person detection as in §3.5.1: beam end points near the map's obstacles (low values in the
        distance map) are the map; the rest is clustered (a gap larger than ``gap`` separates clusters),
        and clusters of a person's width are people. Returns (x, y, distance) sorted by distance."""
        pts = scan.points()
        if not len(pts):
            return []
        col, row = self.metric.to_pixel(pts[:, 0], pts[:, 1])
        c = np.clip(np.floor(col).astype(int), 0, self.walls.shape[1] - 1)
        r = np.clip(np.floor(row).astype(int), 0, self.walls.shape[0] - 1)
        keep = self.distance_map[r, c] > map_margin
        pts = pts[keep]
        if not len(pts):
            return []
        clusters, cur = [], [pts[0]]
        for p in pts[1:]:
            if np.hypot(*(p - cur[-1])) > gap:
                clusters.append(cur)
                cur = [p]
            else:
                cur.append(p)
        clusters.append(cur)
        out = []
        for cl in clusters:
            arr = np.array(cl)
            width = float(np.hypot(*(arr[-1] - arr[0])))
            if min_width <= width <= max_width or (len(arr) <= 2 and width < max_width):
                cx, cy = arr.mean(axis=0)
                out.append((float(cx), float(cy), float(np.hypot(cx - scan.pose[0], cy - scan.pose[1]))))
        return sorted(out, key=lambda t: t[2])

    # ---- navigation ---------------------------------------------------------------------------------
    def plan_path(self, start: Sequence[float], goal: Sequence[float], *, time_limit: float = 0.5) -> NavResult:
        """A path from start to goal: straight inside one area, otherwise along the Topological Graph to
        the entrance of the goal's area (through its doors), each leg planned by OMPL on the grid."""
        sx, sy, gx, gy = float(start[0]), float(start[1]), float(goal[0]), float(goal[1])
        if self.clearance(gx, gy) <= self.robot_radius:
            return NavResult(False, "the goal is not free space the robot fits in")
        waypoints = [(sx, sy)]
        ca, cb = self.sgm.cell_at(sx, sy), self.sgm.cell_at(gx, gy)
        if ca is not None and cb is not None and self.sgm.cells[ca].area and self.sgm.cells[cb].area \
                and self.sgm.cells[ca].area != self.sgm.cells[cb].area:
            route = self.sgm.route(ca, cb)
            if route is None:
                return NavResult(False, "the two areas are not connected")
            for nid in route.nodes[1:-1]:
                n = self.sgm.graph.nodes[nid]
                if n.kind != "area" and self.clearance(n.x, n.y) > self.robot_radius:
                    waypoints.append((n.x, n.y))
        waypoints.append((gx, gy))
        path: list[tuple[float, float]] = [(sx, sy)]
        for (ax, ay), (bx, by) in zip(waypoints, waypoints[1:]):
            r = self.planner.plan(ax, ay, bx, by, robot_radius=self.robot_radius, time_limit=time_limit,
                                  seed=self.seed + 1)
            if not r["solved"]:
                if r["status"] == "start_invalid" and len(path) == 1:
                    return NavResult(False, "the robot is too close to an obstacle to move")
                if r["status"] == "goal_invalid":  # a graph node too close to a wall: skip it
                    continue
                return NavResult(False, f"no path ({r['status']})")
            path += [tuple(p) for p in r["path"][1:]]
        length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(path, path[1:]))
        return NavResult(True, "", path, length)

    def standoff_pose(self, x: float, y: float, theta: float | None, *, distance: float = 0.8,
                      from_xy: Sequence[float] | None = None) -> tuple[float, float, float] | None:
        """A free pose facing a target: in front of it (its intrinsic front) at ``distance`` when it has
        one, else on the side towards ``from_xy``; the nearest free alternative around it otherwise."""
        bases = []
        if theta is not None:
            bases.append(theta)
        if from_xy is not None:
            bases.append(math.atan2(from_xy[1] - y, from_xy[0] - x))
        bases.append(0.0)
        for base in bases:
            for k in range(16):
                off = (k + 1) // 2 * (1 if k % 2 else -1) * math.pi / 8
                for d in (distance, distance + 0.3, distance + 0.6):
                    a = base + off
                    px, py = x + d * math.cos(a), y + d * math.sin(a)
                    if self.clearance(px, py) > self.robot_radius + 0.02:
                        return (px, py, math.atan2(y - py, x - px))
        return None


class SimRobot:
    """The simulated robot: the primitives a real robot adapter would implement (goTo, turn, lookAt,
    say, follow, getCloser, scan, camera)."""

    def __init__(self, sim: Simulation, pose: Sequence[float], *, speed: float = 0.7,
                 turn_speed: float = 1.5) -> None:
        self.sim = sim
        self.pose = (float(pose[0]), float(pose[1]), float(pose[2]) if len(pose) > 2 else 0.0)
        self.speed, self.turn_speed = speed, turn_speed
        self.odometry = 0.0
        self.trajectory: list[tuple[float, float]] = [self.pose[:2]]
        self._path: list[tuple[float, float]] = []
        self._face: float | None = None
        self.said: list[str] = []
        self.following: str | None = None
        self.follow_distance = 1.0
        self.lost_person = False
        self._last_seen: tuple[float, float] | None = None
        self._track: tuple[float, float, float, float] | None = None

    # ---- primitives ----------------------------------------------------------------------------------
    def say(self, text: str) -> None:
        self.said.append(text)
        self.sim.log("robot", text)

    def go_to(self, x: float, y: float, theta: float | None = None) -> NavResult:
        """Starts moving to (x, y); returns the plan (``ok`` False with the reason when there is none)."""
        r = self.sim.plan_path(self.pose, (x, y))
        if r.ok:
            self._path = list(r.path[1:])
            self._face = theta
        return r

    def turn(self, angle: float) -> None:
        self._face = _wrap(self.pose[2] + angle)

    def look_at(self, x: float, y: float) -> None:
        self._face = math.atan2(y - self.pose[1], x - self.pose[0])

    def stop(self) -> None:
        self._path = []
        self._face = None
        self.following = None
        self._last_seen = None
        self._track = None

    def follow(self, person: str | None = None, distance: float = 1.0) -> None:
        """Follows the closest person-sized cluster the laser sees (the named person's, when given)."""
        self.following = person or "closest"
        self.follow_distance = distance
        self.lost_person = False
        self._track = None

    @property
    def moving(self) -> bool:
        return bool(self._path) or self._face is not None

    # ---- time ------------------------------------------------------------------------------------------
    def _step(self, dt: float) -> None:
        x, y, th = self.pose
        if self.following:
            self._follow_step()
        budget = self.speed * dt
        while self._path and budget > 1e-9:
            tx, ty = self._path[0]
            d = math.hypot(tx - x, ty - y)
            th = math.atan2(ty - y, tx - x) if d > 1e-6 else th
            if d <= budget:
                x, y = tx, ty
                self._path.pop(0)
                budget -= d
                self.odometry += d
            else:
                x += budget * (tx - x) / d
                y += budget * (ty - y) / d
                self.odometry += budget
                budget = 0.0
        if not self._path and self._face is not None:
            diff = _wrap(self._face - th)
            turn = max(-self.turn_speed * dt, min(self.turn_speed * dt, diff))
            th = _wrap(th + turn)
            if abs(diff) <= self.turn_speed * dt:
                self._face = None
        self.pose = (x, y, th)
        if math.hypot(x - self.trajectory[-1][0], y - self.trajectory[-1][1]) > 0.05:
            self.trajectory.append((x, y))

    def _follow_step(self) -> None:
        """One step of person following (§3.5.1): the closest person-sized cluster of the laser scan that is
        not in the map; when it is lost (a wall between), go to where it was last seen."""
        scan = self.sim.scan()
        people = self.sim.detect_people(scan)
        if self.following != "closest" and self.following in self.sim.people:
            p = self.sim.people[self.following]
            people = [q for q in people if math.hypot(q[0] - p.x, q[1] - p.y) < 0.5]
        elif self._track is not None:  # keep tracking the same person: the cluster nearest to where it
            # should be now (its last position moved by its last velocity), within a person's step
            tx, ty, vx, vy = self._track
            ex, ey = tx + vx, ty + vy
            people = sorted((q for q in people if math.hypot(q[0] - ex, q[1] - ey) < 0.45),
                            key=lambda q: math.hypot(q[0] - ex, q[1] - ey))
        if people:
            px0, py0 = people[0][0], people[0][1]
            if self._track is not None:
                vx, vy = 0.5 * (px0 - self._track[0]) + 0.5 * self._track[2], 0.5 * (py0 - self._track[1]) + 0.5 * self._track[3]
            else:
                vx = vy = 0.0
            self._track = (px0, py0, vx, vy)
        if not people:
            self.lost_person = True
            if self._last_seen is not None and not self._path:
                lx, ly = self._last_seen
                self._last_seen = None
                r = self.sim.plan_path(self.pose, (lx, ly), time_limit=0.1)
                if r.ok:
                    self._path = list(r.path[1:])
            return
        self.lost_person = False
        px, py, d = people[0]
        self._last_seen = (px, py)
        self._replan = getattr(self, "_replan", 0) + 1
        if d > self.follow_distance + 0.3:
            if self._path and self._replan % 5:  # replan every fifth step (once a second)
                return
            gx = px - self.follow_distance * (px - self.pose[0]) / d
            gy = py - self.follow_distance * (py - self.pose[1]) / d
            if self.sim.clearance(gx, gy) <= self.sim.robot_radius:
                gx, gy = px, py
                for k in range(1, 8):  # a free spot between the robot and the person
                    fx = px - k * 0.2 * (px - self.pose[0]) / d
                    fy = py - k * 0.2 * (py - self.pose[1]) / d
                    if self.sim.clearance(fx, fy) > self.sim.robot_radius:
                        gx, gy = fx, fy
                        break
            r = self.sim.plan_path(self.pose, (gx, gy), time_limit=0.1)
            if r.ok:
                self._path = list(r.path[1:])
        else:
            self._path = []
            self._face = math.atan2(py - self.pose[1], px - self.pose[0])


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


def perceive_pointed(sim: Simulation, *, frames: int = 5, purpose: str = "memorize") -> Any:
    """What the robot sees the user point at: the robot faces the spot, gathers a background model while
    still, then renders the scene with the laser dot and runs the tagging pipeline (knowbot.perception).
    Returns the InstanceSignature, or None (no pointing, no dot, nothing segmented)."""
    from knowbot.perception import BackgroundModel, Tagger
    from knowbot.perception.synthetic import DepthNoise, LaserPointer, SimCamera, SimScene

    act = getattr(sim, "pointing", None)
    if act is None:
        return None
    x, y, _ = sim.robot.pose
    d = math.hypot(act.spot[0] - x, act.spot[1] - y)
    # The robot sees the spot whole from 1.7-2.6 m (camera tilted down), and sees the dot from the side the
    # user points from (the user sees it): from within 30 degrees of the user's bearing from the spot.
    towards_user = math.atan2(act.origin[1] - act.spot[1], act.origin[0] - act.spot[0])
    off = _wrap(math.atan2(y - act.spot[1], x - act.spot[0]) - towards_user)
    if d < 1.7 or d > 2.6 or abs(off) > math.pi / 6:
        for k in range(5):  # on the user's bearing, then 15 and 30 degrees to each side (next to the user)
            a = towards_user + (k + 1) // 2 * (1 if k % 2 else -1) * math.pi / 12
            vx, vy = act.spot[0] + 2.1 * math.cos(a), act.spot[1] + 2.1 * math.sin(a)
            if sim.clearance(vx, vy) > sim.robot_radius + 0.05:
                r = sim.plan_path((x, y), (vx, vy), time_limit=0.2)
                if r.ok:
                    sim.time += r.length / sim.robot.speed
                    sim.robot.odometry += r.length
                    sim.robot.trajectory += r.path[1:]
                    x, y = vx, vy
                    break
    theta = math.atan2(act.spot[1] - y, act.spot[0] - x)
    sim.robot.pose = (x, y, theta)  # the robot turns to the user's pointing
    if not hasattr(sim, "_scene"):
        sim._scene = SimScene.from_world(sim.world)
    cam = SimCamera()
    seed = int(sim.rng.integers(1, 1_000_000))
    bg = [sim._scene.render(cam, sim.robot.pose, None, DepthNoise(seed=seed + k)).frame.rgb for k in range(frames)]
    model = BackgroundModel.gather(bg)
    origin, spot = act.origin, act.spot
    far = (origin[0] + 3 * (spot[0] - origin[0]), origin[1] + 3 * (spot[1] - origin[1]),
           origin[2] + 3 * (spot[2] - origin[2]))
    shot = sim._scene.render(cam, sim.robot.pose, LaserPointer(origin, far), DepthNoise(seed=seed + frames))
    try:
        r = Tagger(extrinsics=cam.extrinsics).tag(shot.frame, None, robot_pose=sim.robot.pose, background=model)
    except KnowbotError as e:  # the robot did not see the dot: it says so, the dialogue goes on
        sim.log("perception", str(e))
        sim.last_tag = None
        return None
    sim.last_tag = r
    return r.signature if r.signature is not None else None
