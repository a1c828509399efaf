"""The simulated RGB-D camera (``cpp/sim``): boxes and cylinders with colours (and optional front textures)
over a floor, rendered into 640 x 480 colour + depth with a laser dot where the simulated user points,
Kinect-like depth noise (sigma = 0.0012 + 0.0019 (z - 0.4)^2 m), missing depth beside depth edges and at
grazing angles. Deterministic for a seed. The experiments use it, and so will the simulated robot.

Example::

    from knowbot.perception.synthetic import SimScene, SimObject, SimCamera, LaserPointer

    scene = SimScene([SimObject.box("cabinet1", 2.7, 0.1, 3.1416, 1.0, 0.5, 1.2, colour="brown")])
    shot = scene.render(SimCamera(), robot_pose=(0, 0, 0),
                        laser=LaserPointer(origin=(0.3, -0.8, 1.3), target=(2.45, 0.1, 0.6)))
    shot.frame, shot.dot, shot.labels               # RGBDFrame, true dot pixel, object index per pixel
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Iterator, Sequence

import numpy as np

from knowbot import _core
from knowbot.errors import KnowbotError
from knowbot.perception.frames import Intrinsics, RGBDFrame

#: Canonical RGB of the ten colour names (each is named back as itself by the colour measure).
COLOURS: dict[str, tuple[int, int, int]] = {
    "red": (200, 30, 30), "orange": (240, 130, 20), "yellow": (230, 210, 40), "green": (40, 170, 60),
    "blue": (40, 80, 200), "purple": (130, 50, 170), "brown": (120, 70, 30), "black": (20, 20, 20),
    "white": (240, 240, 235), "grey": (128, 128, 128)}


def _rgb(colour: str | Sequence[int], field_name: str) -> list[int]:
    if isinstance(colour, str):
        if colour not in COLOURS:
            raise KnowbotError(f"unknown colour {colour!r} (known: {', '.join(COLOURS)})", field=field_name)
        return list(COLOURS[colour])
    c = [int(v) for v in colour]
    if len(c) != 3 or not all(0 <= v <= 255 for v in c):
        raise KnowbotError("a colour is a name or [r, g, b] in 0..255", field=field_name)
    return c


@dataclass
class SimObject:
    """A box or a cylinder standing in the world (map frame; theta = its front's outward normal).

    For a box, width is across the front, depth along theta; a cylinder's diameter is its width."""
    label: str
    shape: str
    x: float
    y: float
    theta: float = 0.0
    width: float = 0.5
    depth: float = 0.5
    height: float = 0.5
    z: float = 0.0
    colour: str | tuple[int, int, int] = "grey"
    concept: str | None = None
    texture: np.ndarray | None = field(default=None, repr=False)

    @classmethod
    def box(cls, label: str, x: float, y: float, theta: float, width: float, depth: float, height: float,
            **kw: Any) -> "SimObject":
        return cls(label, "box", x, y, theta, width, depth, height, **kw)

    @classmethod
    def cylinder(cls, label: str, x: float, y: float, diameter: float, height: float, **kw: Any) -> "SimObject":
        return cls(label, "cylinder", x, y, kw.pop("theta", 0.0), diameter, diameter, height, **kw)

    def front_point(self, u: float = 0.0, v: float = 0.5) -> np.ndarray:
        """A point on the front surface: u in [-1, 1] across it, v in [0, 1] up it (map frame)."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        r = self.depth / 2 if self.shape == "box" else self.width / 2
        lateral = u * self.width / 2 * (1 if self.shape == "box" else 0.9)
        if self.shape == "cylinder":  # on the curve, at the angle that puts it `lateral` across
            a = math.asin(max(-1.0, min(1.0, lateral / r)))
            fx, fy = r * math.cos(a), -r * math.sin(a)
            return np.array([self.x + c * fx - s * fy, self.y + s * fx + c * fy, self.z + v * self.height])
        return np.array([self.x + c * r + s * lateral, self.y + s * r - c * lateral, self.z + v * self.height])

    def to_core(self, k: int) -> dict[str, Any]:
        if self.shape not in ("box", "cylinder"):
            raise KnowbotError(f"shape must be box or cylinder, not {self.shape!r}", field=f"objects[{k}].shape")
        d = {"label": self.label, "shape": self.shape, "x": float(self.x), "y": float(self.y), "z": float(self.z),
             "theta": float(self.theta), "width": float(self.width), "depth": float(self.depth),
             "height": float(self.height), "colour": _rgb(self.colour, f"objects[{k}].colour")}
        if self.texture is not None:
            t = np.asarray(self.texture)
            if t.ndim != 3 or t.shape[2] != 3 or t.dtype != np.uint8:
                raise KnowbotError("texture must be an (h, w, 3) uint8 image", field=f"objects[{k}].texture")
            d["texture"] = np.ascontiguousarray(t)
        return d


@dataclass
class SimCamera:
    """The RGB-D camera: image size, intrinsics, mount (height, downward tilt, forward offset), range."""
    width: int = 640
    height: int = 480
    intrinsics: Intrinsics = field(default_factory=Intrinsics.kinect)
    mount_height: float = 1.0
    tilt: float = 0.25
    forward: float = 0.0
    min_range: float = 0.4
    max_range: float = 6.0

    @property
    def extrinsics(self) -> np.ndarray:
        """Sensor -> robot 4 x 4."""
        return _core.sim.optical_to_robot(self.mount_height, self.tilt, self.forward)

    def to_core(self) -> dict[str, Any]:
        K = self.intrinsics
        return {"width": self.width, "height": self.height, "fx": K.fx, "fy": K.fy, "cx": K.cx, "cy": K.cy,
                "min_range": self.min_range, "max_range": self.max_range, "extrinsics": self.extrinsics}


@dataclass
class LaserPointer:
    """The simulated user's pointer: a ray from ``origin`` (the hand) towards ``target`` (map frame)."""
    origin: Sequence[float]
    target: Sequence[float]
    colour: str = "red"
    radius: float = 2.0      # pixels: the spot's spread
    brightness: float = 2.0  # above 1 the core saturates to white

    def to_core(self) -> dict[str, Any]:
        return {"origin": [float(v) for v in self.origin], "target": [float(v) for v in self.target],
                "colour": self.colour, "radius": float(self.radius), "brightness": float(self.brightness)}


@dataclass
class DepthNoise:
    """Sensor noise; ``seed`` makes it repeatable."""
    seed: int = 1
    sigma0: float = 0.0012
    sigma2: float = 0.0019
    edge_missing: float = 0.6
    edge_band: int = 2
    edge_jump: float = 0.05
    grazing_deg: float = 80.0
    dropout: float = 0.002
    rgb_sigma: float = 2.0

    def to_core(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in ("seed", "sigma0", "sigma2", "edge_missing", "edge_band", "edge_jump",
                                              "grazing_deg", "dropout", "rgb_sigma")}


@dataclass
class SyntheticFrame:
    """A rendered frame and its truth."""
    frame: RGBDFrame
    labels: np.ndarray            # (H, W) object index, -2 floor, -1 nothing
    dot: tuple[float, float] | None   # the laser dot's true (row, col) when visible
    dot_point: np.ndarray | None  # where the laser hit (map frame)
    dot_object: int               # what it hit: object index, -2 floor, -1 nothing
    robot_pose: tuple[float, float, float]


@dataclass
class SimScene:
    """Objects over a floor, lit from above."""
    objects: list[SimObject] = field(default_factory=list)
    floor: bool = True
    floor_colour: tuple[int, int, int] = (150, 140, 130)
    ambient: float = 0.6
    light: tuple[float, float, float] = (0.3, 0.2, 1.0)

    @classmethod
    def from_world(cls, world, default_height: float = 0.8) -> "SimScene":
        """The objects of a world file (:class:`knowbot.world.World`) as boxes (height ``default_height`` when
        the file gives none, grey when it names no known colour)."""
        objs = []
        for o in world.objects:
            colour = o.colour if o.colour in COLOURS else "grey"
            objs.append(SimObject.box(o.label, o.x, o.y, o.theta, o.width, o.depth, o.height or default_height,
                                      colour=colour, concept=o.concept))
        return cls(objs)

    def _core(self) -> tuple[list[dict[str, Any]], dict[str, Any]]:
        objs = [o.to_core(k) for k, o in enumerate(self.objects)]
        if not 0 <= self.ambient <= 1:
            raise KnowbotError("ambient must be in [0, 1]", field="ambient")
        return objs, {"floor": bool(self.floor), "floor_colour": _rgb(self.floor_colour, "floor_colour"),
                      "ambient": float(self.ambient), "light": [float(v) for v in self.light]}

    def render(self, camera: SimCamera | None = None, robot_pose: Sequence[float] = (0.0, 0.0, 0.0),
               laser: LaserPointer | None = None, noise: DepthNoise | None = DepthNoise()) -> SyntheticFrame:
        """Renders the scene from a robot pose (noise None = a perfect sensor)."""
        camera = camera or SimCamera()
        objs, scene = self._core()
        pose = tuple(float(v) for v in robot_pose)
        if len(pose) != 3:
            raise KnowbotError("the robot pose is (x, y, theta)", field="robot_pose")
        r = _core.sim.render(objs, camera.to_core(), list(pose), laser.to_core() if laser else None,
                             noise.to_core() if noise else None, scene)
        K = camera.intrinsics
        xyz = _core.perception.depth_to_xyz(r["depth"], K.fx, K.fy, K.cx, K.cy)
        frame = RGBDFrame(r["rgb"], xyz, K, "synthetic", r["labels"].astype(np.int64))
        dot = tuple(r["dot"]) if r["dot"] is not None else None
        dp = np.asarray(r["dot_point"]) if r["dot_point"] is not None else None
        return SyntheticFrame(frame, r["labels"], dot, dp, int(r["dot_object"]), pose)

    def still_frames(self, camera: SimCamera | None = None, robot_pose: Sequence[float] = (0.0, 0.0, 0.0),
                     n: int = 10, seed: int = 100) -> Iterator[np.ndarray]:
        """n noisy colour frames of the robot standing still (for a background model)."""
        for k in range(n):
            yield self.render(camera, robot_pose, None, DepthNoise(seed=seed + k)).frame.rgb

    def cast_ray(self, origin: Sequence[float], direction: Sequence[float]) -> tuple[np.ndarray, int, np.ndarray] | None:
        """The first surface along a ray: (point, object index or -2 for the floor, normal), or None."""
        objs, scene = self._core()
        r = _core.sim.cast_ray(objs, [float(v) for v in origin], [float(v) for v in direction], scene)
        return None if r is None else (np.asarray(r[0]), int(r[1]), np.asarray(r[2]))


def draw_laser_dot(rgb: np.ndarray, row: float, col: float, colour: str = "red", radius: float = 2.0,
                   brightness: float = 2.0) -> np.ndarray:
    """A copy of an (H, W, 3) uint8 image with a laser dot at the sub-pixel (row, col): additive light, a core
    that saturates to white above brightness 1, a halo of the laser's colour."""
    a = np.asarray(rgb)
    if a.ndim != 3 or a.shape[2] != 3 or a.dtype != np.uint8:
        raise KnowbotError("expected an (H, W, 3) uint8 image", field="rgb")
    return _core.sim.draw_laser_dot(np.ascontiguousarray(a), float(row), float(col), colour, float(radius),
                                    float(brightness))
