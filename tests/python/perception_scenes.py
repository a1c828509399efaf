"""Rendered scenes shared by the perception tests (a helper module, not a test file)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from knowbot.perception.synthetic import DepthNoise, LaserPointer, SimCamera, SimObject, SimScene

DATA = Path(__file__).resolve().parents[2].parent / "shared" / "data"
CAMERA = SimCamera(tilt=0.2)
HAND = (0.3, -0.8, 1.3)


def need(sub: str) -> Path:
    p = DATA / sub
    if not p.exists():
        pytest.skip(f"{p} not found: the shared data set is absent")
    return p


def cabinet_scene() -> SimScene:
    """A 1 m brown cabinet against a 4 m wall, 2.45 m in front of the robot at the origin, facing it."""
    return SimScene([SimObject.box("wall", 3.0, 0.0, math.pi, 4.0, 0.1, 2.5, colour=(205, 205, 195)),
                     SimObject.box("cabinet1", 2.7, 0.1, math.pi, 1.0, 0.5, 1.2, colour="brown", concept="Cabinet")])


def texture(seed: int, w: int = 200, h: int = 200) -> np.ndarray:
    """Random dark rectangles on white: corners for ORB."""
    rng = np.random.default_rng(seed)
    t = np.full((h, w, 3), 235, np.uint8)
    for _ in range(60):
        x0, y0 = rng.integers(0, w), rng.integers(0, h)
        bw, bh = 4 + rng.integers(0, w // 6), 4 + rng.integers(0, h // 6)
        t[y0:y0 + bh, x0:x0 + bw] = rng.integers(0, 160, 3)
    return t


def point_at(scene: SimScene, target, robot=(0.0, 0.0, 0.0), seed: int = 1, colour: str = "red"):
    return scene.render(CAMERA, robot, LaserPointer(HAND, target, colour=colour), DepthNoise(seed=seed))
