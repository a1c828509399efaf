"""The simulated world: built-in worlds (YAML scenarios on their own maps) for the simulator, the
knowledge base and the experiments.

``worlds_dir() / "office_world.yaml"`` is an office floor like the thesis's department (17 rooms along a
corridor, an emergency exit, 77 objects with repeated categories, 10 people); ``home_world.yaml`` a home.
Both maps are drawn by ``tools/make_worlds.py``.
"""
from __future__ import annotations

from pathlib import Path

WORLDS = ("office", "home")


def worlds_dir() -> Path:
    """The folder of the built-in worlds."""
    return Path(__file__).resolve().parent / "worlds"


def world_path(name: str) -> Path:
    """The world file of a built-in world ("office" or "home"), or a KnowbotError naming the choices."""
    from knowbot.errors import KnowbotError

    if name not in WORLDS:
        raise KnowbotError(f"no built-in world {name!r} (built-in: {', '.join(WORLDS)})", field="world")
    return worlds_dir() / f"{name}_world.yaml"
