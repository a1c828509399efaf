"""Stand-ins for the tests of the robot's dialogue."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass
class Seen:
    """What perception would report (the plan logic is under test, not the camera)."""
    x: float
    y: float
    theta: float = 0.0
    width: float = 0.3
    height: float = 0.5
    depth: float = 0.3
    colour: str = "grey"
